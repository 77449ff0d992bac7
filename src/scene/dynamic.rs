//! The dynamic driver shared by the plate and the wave scenes: velocity Verlet to an absolute
//! simulated time, serving snapshots and the crack watch, stopping early on instability, the
//! scene's stop rule (the crack crossed the specimen) or the deadline.

use crate::scene::crack::CrackWatch;
use crate::scene::snapshot::Pending;
use crate::scene::{Profile, Snapshot, SnapshotAt, Status};
use crate::solver::PdSystem;
use std::time::Instant;

/// What a dynamic segment did.
pub(crate) struct Dynamic {
    pub status: Status,
    pub message: Option<String>,
    pub stop_reason: String,
    pub snapshots: Vec<Snapshot>,
    pub damage_evaluations: u64,
    pub wall_s: f64,
    pub profile: Profile,
}

/// The crack watch of a dynamic run and its interval in seconds.
pub(crate) struct Sampling<'w, 'a> {
    pub watch: &'w mut CrackWatch<'a>,
    pub interval: f64,
}

/// Steps `sys` to the simulated time `end_time` (absolute), taking the requested snapshots and,
/// with `sampling`, a crack sample every `interval` seconds (rounded to whole steps, at least
/// one); stops when a sample finds the crack across the specimen.
pub(crate) fn drive(
    sys: &mut PdSystem,
    end_time: f64,
    snapshots: &[SnapshotAt],
    deadline: Option<Instant>,
    mut sampling: Option<Sampling>,
) -> Dynamic {
    let start = Instant::now();
    let dt = sys.time_step();
    let total = (end_time / dt).ceil() as u64;
    let first = sys.steps() + 1;
    let interval = sampling
        .as_ref()
        .map_or(0, |s| ((s.interval / dt).round() as u64).max(1));
    let mut pending = Pending::new(snapshots);
    let mut out = Dynamic {
        status: Status::Ok,
        message: None,
        stop_reason: "end time".to_string(),
        snapshots: Vec::new(),
        damage_evaluations: 0,
        wall_s: 0.0,
        profile: Profile::default(),
    };
    if first == 1 && pending.due(0, 0.0) {
        let t = Instant::now();
        out.snapshots.push(Snapshot::take(sys, 0, 0.0));
        out.profile.snapshot_s += t.elapsed().as_secs_f64();
        out.damage_evaluations += 1;
    }
    for n in first..=total {
        let t0 = Instant::now();
        let stepped = sys.step();
        out.profile.solver_s += t0.elapsed().as_secs_f64();
        if let Err(e) = stepped {
            out.status = Status::Unstable;
            out.message = Some(e.to_string());
            out.stop_reason = "unstable".into();
            break;
        }
        let t = sys.time();
        if !pending.is_empty() && pending.due(n, t) {
            let t0 = Instant::now();
            out.snapshots.push(Snapshot::take(sys, n, t));
            out.profile.snapshot_s += t0.elapsed().as_secs_f64();
            out.damage_evaluations += 1;
        }
        if interval > 0
            && n.is_multiple_of(interval)
            && let Some(s) = sampling.as_mut()
        {
            out.damage_evaluations += 1;
            let t0 = Instant::now();
            let arrived = s.watch.sample(sys, n, t, None);
            out.profile.sampling_s += t0.elapsed().as_secs_f64();
            if arrived {
                out.stop_reason = "crack reached the boundary".into();
                break;
            }
        }
        if n % 64 == 0 && deadline.is_some_and(|d| Instant::now() >= d) {
            out.status = Status::Timeout;
            out.message = Some(format!("wall-time limit reached at step {n} of {total}"));
            out.stop_reason = "timeout".into();
            break;
        }
    }
    if pending.want_final && out.status != Status::Unstable {
        out.snapshots
            .push(Snapshot::take(sys, sys.steps(), sys.time()));
        out.damage_evaluations += 1;
    }
    out.wall_s = start.elapsed().as_secs_f64();
    out
}
