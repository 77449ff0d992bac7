//! The beam's two drivers: the quasi-static one (each increment to equilibrium) and the
//! explicit one (the load patch moved in time), with what both do at each increment or sample
//! (snapshots, the crack sample of the stop rule, the deadline).

use crate::scene::crack::CrackWatch;
use crate::scene::params::Params;
use crate::scene::snapshot::Pending;
use crate::scene::{ParamError, SetupError, Snapshot, SnapshotAt, Status};
use crate::solver::PdSystem;
use crate::solver::adr::Prescribed;
use crate::solver::explicit::{Ramp, RampStop};
use crate::solver::quasi_static::{
    Control, Event, Method, QuasiStatic, Schedule, Settings, StopReason,
};
use std::time::Instant;

/// What either driver leaves for the outcome.
pub(super) struct Driven {
    pub(super) status: Status,
    pub(super) message: Option<String>,
    pub(super) stop_reason: String,
    pub(super) curve: Vec<(f64, f64)>,
    /// (displacement m, force N) of the peak: for the quasi-static drivers the one they kept,
    /// the largest force of an equilibrium (Newton leaves out equilibria kept unconverged, whose
    /// force is not the beam's); for the explicit ramp its largest sample, the first of equal
    /// ones (the curve is what the record keeps).
    pub(super) peak: Option<(f64, f64)>,
    pub(super) steps: u64,
    pub(super) increments: u64,
    pub(super) time: f64,
    /// (W, U, D, damped) in J, when the driver measured them.
    pub(super) energies: Option<(f64, f64, f64, f64)>,
    pub(super) energy_error: Option<f64>,
    pub(super) snapshots: Vec<Snapshot>,
    pub(super) damage_evaluations: u64,
    pub(super) sampling_s: f64,
    pub(super) snapshot_s: f64,
    pub(super) used_relaxation: bool,
}

/// What both drivers do at each converged increment or sample: the requested snapshots, the
/// crack sample (the stop rule), the deadline.
struct Sampler<'w, 'a> {
    pending: Pending,
    taken: Vec<Snapshot>,
    evaluations: u64,
    sampling_s: f64,
    snapshot_s: f64,
    timed_out: bool,
    watch: &'w mut CrackWatch<'a>,
    deadline: Option<Instant>,
}

impl<'w, 'a> Sampler<'w, 'a> {
    fn new(
        snapshots: &[SnapshotAt],
        watch: &'w mut CrackWatch<'a>,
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

    /// Snapshot if due, crack sample, stop if the crack crossed or the deadline passed.
    fn at(&mut self, sys: &PdSystem, step: u64, time: f64, load_point: Option<(f64, f64)>) -> Control {
        if self.pending.due(step, time) {
            let t0 = Instant::now();
            self.taken.push(Snapshot::take(sys, step, time));
            self.snapshot_s += t0.elapsed().as_secs_f64();
            self.evaluations += 1;
        }
        self.evaluations += 1;
        let t0 = Instant::now();
        let arrived = self.watch.sample(sys, step, time, load_point);
        self.sampling_s += t0.elapsed().as_secs_f64();
        if arrived {
            return Control::Stop("crack reached the boundary".into());
        }
        if self.deadline.is_some_and(|t| Instant::now() >= t) {
            self.timed_out = true;
            return Control::Stop("timeout".into());
        }
        Control::Continue
    }

    /// The final snapshot, if requested.
    fn finish(&mut self, sys: &PdSystem, step: u64, time: f64) {
        if self.pending.want_final {
            let t0 = Instant::now();
            self.taken.push(Snapshot::take(sys, step, time));
            self.snapshot_s += t0.elapsed().as_secs_f64();
            self.evaluations += 1;
        }
    }
}

/// The quasi-static driver's settings from the study keys.
pub(super) fn settings(p: &Params, thickness: f64) -> Settings {
    let mut settings = Settings::new(thickness);
    settings.tolerance = p.f64("solver.tolerance");
    settings.max_iterations = p.int("solver.max_iterations") as u64;
    settings.coarse_spacing = p.int("solver.coarse_spacing") as usize;
    settings.recycled = p.int("solver.recycled") as usize;
    if p.text("solver.method") == "adr" {
        settings.method = Method::Adr {
            tolerance: p.f64("solver.adr_tolerance"),
            max_iterations: p.int("solver.adr_max_iterations") as u64,
            extrapolate: p.bool("solver.adr_extrapolate"),
        };
    }
    settings
}

/// The quasi-static driver (solver::quasi_static): each load increment brought to equilibrium
/// (Newton with CG, or ADR for comparison), bonds broken only between equilibria, the crack
/// sampled at every converged increment (the stop rule: the crack reaches the region under the
/// load patch).
#[allow(clippy::too_many_arguments)]
pub(super) fn drive_quasi_static(
    sys: &mut PdSystem,
    fixed: &[Prescribed],
    load_points: usize,
    p: &Params,
    thickness: f64,
    snapshots: &[SnapshotAt],
    deadline: Option<Instant>,
    watch: &mut CrackWatch,
) -> Result<Driven, SetupError> {
    let qs = QuasiStatic::new(sys, fixed, load_points, settings(p, thickness))
        .map_err(|e| ParamError::new("solver.method", e.to_string()))?;
    let schedule = Schedule {
        step: p.f64("loading.displacement_increment"),
        max_displacement: p.f64("loading.max_displacement"),
        stop_force_fraction: p.f64("loading.stop_force_fraction"),
        direction: (0.0, -1.0),
    };
    let mut sampler = Sampler::new(snapshots, watch, deadline);
    let run = qs.run(sys, &schedule, |sys, inc| {
        sampler.at(sys, inc.index, 0.0, Some((inc.displacement, inc.force)))
    });
    let run = match run {
        Ok(r) => r,
        Err(e) => {
            return Ok(Driven {
                status: Status::Unstable,
                message: Some(e.to_string()),
                stop_reason: "unstable".into(),
                curve: Vec::new(),
                peak: None,
                steps: 0,
                increments: 0,
                time: 0.0,
                energies: None,
                energy_error: None,
                snapshots: sampler.taken,
                damage_evaluations: sampler.evaluations,
                sampling_s: sampler.sampling_s,
                snapshot_s: sampler.snapshot_s,
                used_relaxation: true,
            });
        }
    };
    let last = run.increments.last();
    sampler.finish(sys, last.map_or(0, |i| i.index), 0.0);
    // Events a reader must know of: crack jumps followed at fixed displacement, step cuts,
    // equilibria kept unconverged.
    let count = |f: &dyn Fn(&Event) -> bool| {
        run.increments
            .iter()
            .flat_map(|i| &i.events)
            .filter(|e| f(e))
            .count()
    };
    let jumps = count(&|e| matches!(e, Event::UnstableGrowth { .. }));
    let cuts = count(&|e| matches!(e, Event::StepCut { .. }));
    let unconverged = count(&|e| matches!(e, Event::Unconverged { .. }));
    let mut notes = Vec::new();
    if jumps > 0 {
        notes.push(format!(
            "{jumps} unstable crack jumps followed at fixed displacement"
        ));
    }
    if cuts > 0 {
        notes.push(format!("{cuts} load-step cuts"));
    }
    if unconverged > 0 {
        notes.push(format!(
            "{unconverged} equilibria kept unconverged at the smallest step"
        ));
    }
    if run.held_points > 0 {
        notes.push(format!(
            "{} points on fragments held by nothing, held where they were",
            run.held_points
        ));
    }
    let (status, stop_reason) = match &run.stop {
        _ if sampler.timed_out => (Status::Timeout, "timeout".to_string()),
        StopReason::Callback(r) => (Status::Ok, r.clone()),
        StopReason::ForceDrop(f) => (Status::Ok, format!("force below {f} × peak")),
        StopReason::MaxDisplacement => (Status::Ok, "maximum displacement".to_string()),
        StopReason::NonFinite => (Status::Unstable, "unstable".to_string()),
    };
    Ok(Driven {
        status,
        message: (!notes.is_empty()).then(|| notes.join("; ")),
        stop_reason,
        curve: run
            .increments
            .iter()
            .map(|i| (i.displacement, i.force))
            .collect(),
        peak: run.peak.map(|(f, d)| (d, f)),
        steps: run.force_evaluations,
        increments: run.increments.len() as u64,
        time: 0.0,
        energies: last.map(|i| {
            (
                i.external_work,
                i.elastic_energy,
                i.dissipated_energy,
                i.damped_energy,
            )
        }),
        energy_error: last.and_then(|i| i.balance_error()),
        snapshots: sampler.taken,
        damage_evaluations: sampler.evaluations,
        sampling_s: sampler.sampling_s,
        snapshot_s: sampler.snapshot_s,
        used_relaxation: true,
    })
}

/// The explicit driver (solver::explicit): the load patch moved at `loading.velocity` in
/// velocity Verlet (damping `solver.damping`, 0 by default), the force the patch's reaction,
/// the crack sampled every `metrics.sample_every` steps.
#[allow(clippy::too_many_arguments)]
pub(super) fn drive_explicit(
    sys: &mut PdSystem,
    fixed: &[Prescribed],
    load_points: usize,
    p: &Params,
    thickness: f64,
    snapshots: &[SnapshotAt],
    deadline: Option<Instant>,
    watch: &mut CrackWatch,
) -> Result<Driven, SetupError> {
    let every = p.int("solver.sample_every") as u64;
    let ramp = Ramp {
        velocity: p.f64("loading.velocity"),
        direction: (0.0, -1.0),
        max_displacement: p.f64("loading.max_displacement"),
        stop_force_fraction: p.f64("loading.stop_force_fraction"),
        sample_every: every,
        thickness,
    };
    let mut sampler = Sampler::new(snapshots, watch, deadline);
    let run = sys
        .run_ramp(fixed, load_points, &ramp, |sys, s| {
            sampler.at(sys, s.step, s.time, None)
        })
        .map_err(|e| ParamError::new("loading.velocity", e.to_string()))?;
    sampler.finish(sys, sys.steps(), sys.time());
    let last = run.samples.last();
    let (status, stop_reason) = match &run.stop {
        _ if sampler.timed_out => (Status::Timeout, "timeout".to_string()),
        RampStop::Callback(r) => (Status::Ok, r.clone()),
        RampStop::ForceDrop(f) => (Status::Ok, format!("force below {f} × peak")),
        RampStop::MaxDisplacement => (Status::Ok, "maximum displacement".to_string()),
        RampStop::Unstable { step } => (Status::Unstable, format!("unstable at step {step}")),
    };
    let curve: Vec<(f64, f64)> = run
        .samples
        .iter()
        .map(|s| (s.displacement, s.force))
        .collect();
    let peak = curve
        .iter()
        .copied()
        .fold(None, |m: Option<(f64, f64)>, (x, f)| match m {
            Some((_, pf)) if pf >= f => m,
            _ => Some((x, f)),
        });
    Ok(Driven {
        status,
        message: None,
        stop_reason,
        curve,
        peak,
        steps: run.steps,
        increments: 0,
        time: last.map_or(0.0, |s| s.time),
        energies: None,
        energy_error: None,
        snapshots: sampler.taken,
        damage_evaluations: sampler.evaluations,
        sampling_s: sampler.sampling_s,
        snapshot_s: sampler.snapshot_s,
        used_relaxation: false,
    })
}
