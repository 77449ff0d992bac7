//! What every driver does at its sample points, written once: the requested snapshots, the
//! crack sample that serves the scene's stop rule (the crack reaching its arrival region), and
//! the wall-clock deadline. The dynamic driver calls it at its steps, the quasi-static drivers
//! at their converged increments and the explicit ramp at its samples; each keeps its own
//! cadence, the sampler keeps the books (fields taken, damage evaluations, time spent).

use crate::scene::crack::CrackWatch;
use crate::scene::snapshot::Pending;
use crate::scene::{Snapshot, SnapshotAt};
use crate::solver::PdSystem;
use std::time::Instant;

/// Snapshots, crack samples and the deadline of one run.
pub(crate) struct Sampler<'w, 'a> {
    pending: Pending,
    /// The snapshots taken, in order.
    pub taken: Vec<Snapshot>,
    /// Damage-field evaluations (snapshots and crack samples).
    pub evaluations: u64,
    /// Wall time spent in crack samples, s.
    pub sampling_s: f64,
    /// Wall time spent in snapshots, s.
    pub snapshot_s: f64,
    /// Whether a check found the deadline passed.
    pub timed_out: bool,
    watch: Option<&'w mut CrackWatch<'a>>,
    deadline: Option<Instant>,
}

impl<'w, 'a> Sampler<'w, 'a> {
    /// A sampler of these snapshots, crack watch (none: no crack sampling) and deadline.
    pub fn new(
        snapshots: &[SnapshotAt],
        watch: Option<&'w mut CrackWatch<'a>>,
        deadline: Option<Instant>,
    ) -> Self {
        Sampler {
            pending: Pending::new(snapshots),
            taken: Vec::new(),
            evaluations: 0,
            sampling_s: 0.0,
            snapshot_s: 0.0,
            timed_out: false,
            watch,
            deadline,
        }
    }

    /// Whether any snapshot but the final one is still to come (a driver may skip
    /// [`Sampler::snapshot_if_due`] otherwise).
    pub fn expects_snapshots(&self) -> bool {
        !self.pending.is_empty()
    }

    /// Takes the snapshot of this step or time if one is due.
    pub fn snapshot_if_due(&mut self, sys: &PdSystem, step: u64, time: f64) {
        if self.pending.due(step, time) {
            self.take(sys, step, time);
        }
    }

    /// A crack sample; true when the crack has reached the scene's arrival region.
    pub fn sample_crack(
        &mut self,
        sys: &PdSystem,
        step: u64,
        time: f64,
        load_point: Option<(f64, f64)>,
    ) -> bool {
        let Some(w) = self.watch.as_deref_mut() else {
            return false;
        };
        self.evaluations += 1;
        let t0 = Instant::now();
        let arrived = w.sample(sys, step, time, load_point);
        self.sampling_s += t0.elapsed().as_secs_f64();
        arrived
    }

    /// Whether the deadline has passed (and remembers it).
    pub fn past_deadline(&mut self) -> bool {
        if self.deadline.is_some_and(|t| Instant::now() >= t) {
            self.timed_out = true;
        }
        self.timed_out
    }

    /// At a converged increment or a sample: the snapshot if due, the crack sample, the
    /// deadline. `Some(reason)` when the run must stop.
    pub fn at(
        &mut self,
        sys: &PdSystem,
        step: u64,
        time: f64,
        load_point: Option<(f64, f64)>,
    ) -> Option<&'static str> {
        self.snapshot_if_due(sys, step, time);
        if self.sample_crack(sys, step, time, load_point) {
            return Some(ARRIVED);
        }
        self.past_deadline().then_some("timeout")
    }

    /// The final snapshot, if requested.
    pub fn finish(&mut self, sys: &PdSystem, step: u64, time: f64) {
        if self.pending.want_final {
            self.take(sys, step, time);
        }
    }

    fn take(&mut self, sys: &PdSystem, step: u64, time: f64) {
        let t0 = Instant::now();
        self.taken.push(Snapshot::take(sys, step, time));
        self.snapshot_s += t0.elapsed().as_secs_f64();
        self.evaluations += 1;
    }
}

/// The stop reason of a run whose crack reached the arrival region.
pub(crate) const ARRIVED: &str = "crack reached the boundary";
