//! The three drivers of a quasi-static specimen and what a driven run leaves in its outcome.

use crate::scene::quasi_static::{DriverKind, Loading, METHOD, QuasiStaticParams, VELOCITY};
use crate::scene::sampler::Sampler;
use crate::scene::{ParamError, Profile, RunOutcome, SetupError, SnapshotAt, Status};
use crate::solver::PdSystem;
use crate::solver::explicit::{Ramp, RampStop};
use crate::solver::quasi_static::{Control, Event, QuasiStatic, StopReason};

/// What any driver leaves for the outcome.
pub(crate) struct Driven {
    status: Status,
    message: Option<String>,
    stop_reason: String,
    curve: Vec<(f64, f64)>,
    /// (displacement m, force N) of the peak: for the quasi-static drivers the one they kept
    /// (the largest force of a converged equilibrium); for the explicit ramp its largest
    /// sample, the first of equal ones.
    peak: Option<(f64, f64)>,
    steps: u64,
    increments: u64,
    time: f64,
    /// (W, U, D, damped) in J, when the driver measured them.
    energies: Option<(f64, f64, f64, f64)>,
    energy_error: Option<f64>,
    used_relaxation: bool,
}

/// Runs the driver of `qs` on `sys` under `loading`, the sampler serving snapshots, the crack
/// sample of the stop rule and the deadline.
pub(crate) fn drive(
    sys: &mut PdSystem,
    loading: &Loading,
    qs: &QuasiStaticParams,
    sampler: &mut Sampler,
) -> Result<Driven, SetupError> {
    match qs.driver {
        DriverKind::Newton | DriverKind::Adr => drive_equilibria(sys, loading, qs, sampler),
        DriverKind::Explicit => drive_explicit(sys, loading, qs, sampler),
    }
}

/// A snapshot request a driver cannot serve: the equilibrium drivers have increments, not
/// times.
pub(crate) fn check_snapshots(
    qs: &QuasiStaticParams,
    snapshots: &[SnapshotAt],
) -> Result<(), SetupError> {
    let timed = snapshots.iter().any(|s| matches!(s, SnapshotAt::Time(_)));
    if timed && !qs.is_explicit() {
        return Err(ParamError::new(
            "output.snapshots",
            "a quasi-static run takes snapshots at load increments (numbers) or `final`, not at times",
        )
        .into());
    }
    Ok(())
}

fn stop(reason: Option<&str>) -> Control {
    match reason {
        Some(r) => Control::Stop(r.to_string()),
        None => Control::Continue,
    }
}

/// Each increment to equilibrium (Newton, or ADR for comparison), bonds broken only between
/// equilibria, the crack sampled at every converged increment.
fn drive_equilibria(
    sys: &mut PdSystem,
    loading: &Loading,
    qs: &QuasiStaticParams,
    sampler: &mut Sampler,
) -> Result<Driven, SetupError> {
    let solver = QuasiStatic::new(
        sys,
        &loading.fixed,
        loading.load_points,
        qs.settings.clone(),
    )
    .map_err(|e| ParamError::new(METHOD.name(), e.to_string()))?;
    let run = solver.run(sys, &qs.schedule(loading.direction), |sys, inc| {
        stop(sampler.at(sys, inc.index, 0.0, Some((inc.displacement, inc.force))))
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
        used_relaxation: true,
    })
}

/// The load points moved at `loading.velocity` in velocity Verlet (damping `solver.damping`),
/// the force their reaction, the crack sampled every `solver.sample_every` steps.
fn drive_explicit(
    sys: &mut PdSystem,
    loading: &Loading,
    qs: &QuasiStaticParams,
    sampler: &mut Sampler,
) -> Result<Driven, SetupError> {
    let ramp = Ramp {
        velocity: qs.velocity,
        direction: loading.direction,
        max_displacement: qs.max_displacement,
        stop_force_fraction: qs.stop_force_fraction,
        sample_every: qs.sample_every,
        thickness: qs.settings.thickness,
    };
    let run = sys
        .run_ramp(&loading.fixed, loading.load_points, &ramp, |sys, s| {
            stop(sampler.at(sys, s.step, s.time, None))
        })
        .map_err(|e| ParamError::new(VELOCITY.name(), e.to_string()))?;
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
        used_relaxation: false,
    })
}

impl Driven {
    /// Writes what the driver measured into the outcome (the fields `outcome` filled from the
    /// final state stay where the driver measured nothing).
    pub fn into_outcome(
        self,
        out: &mut RunOutcome,
        explicit: bool,
        sampler: Sampler,
        setup_s: f64,
    ) {
        let wall_s = out.wall_s;
        if let Some((w, u, dis, damped)) = self.energies {
            out.energies.external_work = w;
            out.energies.elastic = u;
            out.energies.dissipated = dis;
            out.energies.kinetic = if explicit { out.energies.kinetic } else { 0.0 };
            out.damped_energy = Some(damped);
        }
        out.energy_error = self.energy_error.unwrap_or(f64::NAN);
        out.steps = self.steps;
        out.increments = self.increments;
        out.time = self.time;
        out.bond_updates_per_s = if wall_s > 0.0 {
            out.bonds as f64 * self.steps as f64 / wall_s
        } else {
            0.0
        };
        out.status = self.status;
        out.message = self.message;
        out.stop_reason = self.stop_reason;
        out.peak_load = self.peak.map(|p| p.1).filter(|f| *f > 0.0);
        out.displacement_at_peak = self.peak.filter(|p| p.1 > 0.0).map(|p| p.0);
        out.curve = self.curve;
        out.damage_evaluations = sampler.evaluations;
        out.used_relaxation = self.used_relaxation;
        out.profile = Profile {
            setup_s,
            solver_s: (wall_s - sampler.sampling_s - sampler.snapshot_s).max(0.0),
            sampling_s: sampler.sampling_s,
            snapshot_s: sampler.snapshot_s,
        };
        out.snapshots = sampler.taken;
    }
}
