//! The quasi-static driver: load increments of a prescribed displacement to a stop rule, one
//! loop for both methods. The loop owns the schedule, step cutting, the peak, the callback and
//! the stop rules; a method ([`Stepper`]) brings one increment to equilibrium: Newton in
//! `newton_steps`, ADR in `adr_steps`.
//!
//! Per increment (method [`Method::Newton`]):
//! 1. predictor: the last equilibrium scaled by d_{n+1}/d_n. For a fixed bond set the
//!    small-strain response is linear in the prescribed displacement (the supports are at 0),
//!    so the scaled field is the new equilibrium up to the geometric nonlinearity (≈ strain);
//! 2. equilibrium with the bond set frozen ([`super::newton`]);
//! 3. bonds at or beyond s0 at that equilibrium break, all at once, and the state is
//!    re-equilibrated at the same displacement; repeated until an equilibrium has no
//!    over-stretched bond. Bonds therefore break only between converged states, and the crack
//!    path does not depend on the starting guess or on the iteration path. A piece that the
//!    breaking (or the initial bond set) leaves connected to no support and not to the load
//!    patch is held where it is ([`super::fragments`], [`Event::Fragments`]);
//! 4. the callback sees the converged state and may stop the run.
//!
//! Where no equilibrium with the shorter crack exists at the prescribed displacement (a
//! snap-back), step 3 follows the crack at fixed displacement until it arrests; the increment
//! records it as [`Event::UnstableGrowth`], and the elastic energy released beyond the broken
//! bonds' own is the damped energy. An equilibrium that does not converge within the limits
//! is retried from the last equilibrium with the step halved (down to `min_step_fraction` of
//! the schedule's step; [`Event::StepCut`]); if it still does not converge, the increment is
//! kept and marked [`Event::Unconverged`].
//!
//! [`Method::Adr`] runs adaptive dynamic relaxation ([`crate::solver::adr`]) through the same
//! increments, records and callback, for comparison: its bonds break during the fictitious
//! iterations, and its increments are never cut (an unconverged one is kept and marked).
//!
//! The peak is the largest force of a converged increment, for both methods: the force of an
//! equilibrium kept unconverged is not a force of the specimen (a diverging Newton state once
//! reported 10¹⁴³ N).

use crate::solver::PdSystem;
use crate::solver::adr::Prescribed;
use crate::solver::quasi_static::adr_steps::AdrSteps;
use crate::solver::quasi_static::breaking::BrokenPair;
use crate::solver::quasi_static::newton_steps::NewtonSteps;
use crate::solver::quasi_static::record::{Control, Event, Increment, Run, StopReason};

/// How each increment's equilibrium is found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Frozen-bond Newton–PCG equilibria, bonds broken between them (the default).
    Newton,
    /// ADR: `tolerance` on ‖F_free‖₂/‖reactions‖₂, at most `max_iterations` per
    /// increment, starting from the extrapolation of the last two equilibria while the force
    /// rises when `extrapolate`.
    Adr {
        /// ADR residual tolerance (its own norm, `solver::adr`).
        tolerance: f64,
        /// ADR iterations allowed per increment.
        max_iterations: u64,
        /// Start from the extrapolated equilibrium while the force rises.
        extrapolate: bool,
    },
}

/// Solver settings (the scene's `solver.*` parameters).
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// How equilibria are found (default [`Method::Newton`]).
    pub method: Method,
    /// Newton: ‖r_free‖₁ ≤ tolerance · |F_load| (bounds the relative force error).
    pub tolerance: f64,
    /// PCG iterations allowed per equilibrium.
    pub max_iterations: u64,
    /// Newton steps allowed per equilibrium.
    pub max_newton_steps: u32,
    /// Break rounds allowed per increment.
    pub max_rounds: u32,
    /// Smallest step after cutting, as a fraction of the schedule's step.
    pub min_step_fraction: f64,
    /// Out-of-plane thickness (m), to report forces in N and energies in J.
    pub thickness: f64,
    /// Spacing of the coarse grid of the preconditioner, in lattice cells (0: none).
    pub coarse_spacing: usize,
    /// Newton corrections kept to start each solve from their span (0: none, the default;
    /// why in the `recycle` module).
    pub recycled: usize,
    /// Start each increment from the extrapolated equilibria ([`super::predictor`]); false:
    /// from the last equilibrium as it is (a worse guess, for checking that the result does
    /// not depend on it).
    pub extrapolate: bool,
}

impl Settings {
    /// The defaults for a given thickness.
    pub fn new(thickness: f64) -> Settings {
        Settings {
            method: Method::Newton,
            tolerance: 1e-3,
            max_iterations: 20_000,
            max_newton_steps: 20,
            max_rounds: 100_000,
            min_step_fraction: 1.0 / 16.0,
            thickness,
            coarse_spacing: 3,
            recycled: 0,
            extrapolate: true,
        }
    }
}

/// The displacement schedule and its stop rules.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    /// Load-point displacement per increment (m).
    pub step: f64,
    /// Stop at this displacement (m).
    pub max_displacement: f64,
    /// Stop once, past the peak, the force falls below this fraction of it (0: never).
    pub stop_force_fraction: f64,
    /// Unit direction of the load points' motion (the beam: (0, −1), pushed down). Each
    /// prescribed component of a load point is d times its component; the force is the
    /// internal force on the load points against this direction.
    pub direction: (f64, f64),
}

/// Bad input to the driver.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum QsError {
    #[error("{name} must be {what}, got {value}")]
    /// A setting or schedule value outside its range.
    Invalid {
        /// Which value.
        name: &'static str,
        /// What it must be.
        what: &'static str,
        /// What it was.
        value: f64,
    },
    #[error("no load points (the first `load_points` prescribed points), or more than given")]
    /// No prescribed point is a load point.
    NoLoadPoints,
    /// A prescribed point outside the lattice, or deleted.
    #[error("prescribed point ({i}, {j}) is outside the lattice or not a present point")]
    BadPoint {
        /// Column.
        i: usize,
        /// Row.
        j: usize,
    },
}

fn check(name: &'static str, what: &'static str, value: f64, ok: bool) -> Result<(), QsError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(QsError::Invalid { name, what, value })
    }
}

/// A quasi-static run of one system.
pub struct QuasiStatic {
    settings: Settings,
    fixed: Vec<Prescribed>,
    load_points: usize,
}

impl QuasiStatic {
    /// `fixed`: the prescribed points, the first `load_points` of them the load patch (their
    /// prescribed components follow the schedule); the others keep their given values.
    pub fn new(
        sys: &PdSystem,
        fixed: &[Prescribed],
        load_points: usize,
        settings: Settings,
    ) -> Result<QuasiStatic, QsError> {
        let s = &settings;
        check(
            "tolerance",
            "a positive number",
            s.tolerance,
            s.tolerance > 0.0,
        )?;
        check(
            "thickness",
            "a positive length",
            s.thickness,
            s.thickness > 0.0,
        )?;
        check(
            "min_step_fraction",
            "in (0, 1]",
            s.min_step_fraction,
            s.min_step_fraction > 0.0 && s.min_step_fraction <= 1.0,
        )?;
        if let Method::Adr { tolerance, .. } = s.method {
            check(
                "adr tolerance",
                "a positive number",
                tolerance,
                tolerance > 0.0,
            )?;
        }
        if load_points == 0 || load_points > fixed.len() {
            return Err(QsError::NoLoadPoints);
        }
        let l = &sys.lattice;
        for p in fixed {
            if p.i >= l.nx || p.j >= l.ny || !l.is_present(l.index(p.i, p.j)) {
                return Err(QsError::BadPoint { i: p.i, j: p.j });
            }
        }
        Ok(QuasiStatic {
            settings,
            fixed: fixed.to_vec(),
            load_points,
        })
    }

    fn check_schedule(s: &Schedule) -> Result<(), QsError> {
        check("step", "a positive displacement", s.step, s.step > 0.0)?;
        check(
            "max_displacement",
            "a positive displacement",
            s.max_displacement,
            s.max_displacement > 0.0,
        )?;
        check(
            "stop_force_fraction",
            "in [0, 1)",
            s.stop_force_fraction,
            (0.0..1.0).contains(&s.stop_force_fraction),
        )?;
        let (x, y) = s.direction;
        check(
            "direction",
            "a unit vector",
            x.hypot(y),
            (x.hypot(y) - 1.0).abs() < 1e-9,
        )
    }

    /// The prescribed points with the load points at displacement d.
    pub(crate) fn prescribed_at(&self, d: f64, dir: (f64, f64)) -> Vec<Prescribed> {
        self.fixed
            .iter()
            .enumerate()
            .map(|(k, p)| {
                if k < self.load_points {
                    Prescribed {
                        ux: p.ux.map(|_| d * dir.0),
                        uy: p.uy.map(|_| d * dir.1),
                        ..*p
                    }
                } else {
                    *p
                }
            })
            .collect()
    }

    /// Runs the schedule from the system's current state (at rest, load-point displacement 0),
    /// calling `callback` after every increment with the converged state.
    pub fn run(
        &self,
        sys: &mut PdSystem,
        schedule: &Schedule,
        mut callback: impl FnMut(&PdSystem, &Increment) -> Control,
    ) -> Result<Run, QsError> {
        Self::check_schedule(schedule)?;
        match self.settings.method {
            Method::Newton => {
                let mut steps = NewtonSteps::new(self, sys, schedule.direction);
                Ok(self.run_with(sys, schedule, &mut steps, &mut callback))
            }
            Method::Adr {
                tolerance,
                max_iterations,
                extrapolate,
            } => {
                let mut steps = AdrSteps::new(
                    self,
                    sys,
                    schedule.direction,
                    (tolerance, max_iterations, extrapolate),
                );
                Ok(self.run_with(sys, schedule, &mut steps, &mut callback))
            }
        }
    }

    /// The increment loop: the schedule, step cutting, the peak, the callback, the stop rules.
    fn run_with(
        &self,
        sys: &mut PdSystem,
        schedule: &Schedule,
        steps: &mut dyn Stepper,
        callback: &mut dyn FnMut(&PdSystem, &Increment) -> Control,
    ) -> Run {
        let s = &self.settings;
        let mut run = Run {
            increments: Vec::new(),
            stop: StopReason::MaxDisplacement,
            force_evaluations: 0,
            iterations: 0,
            peak: None,
            held_points: 0,
        };
        let mut index = 0;
        loop {
            if steps.displacement() + schedule.step > schedule.max_displacement * (1.0 + 1e-12) {
                run.stop = StopReason::MaxDisplacement;
                break;
            }
            index += 1;
            let mut h = schedule.step;
            let mut cuts = Vec::new();
            let mut spent = (0, 0);
            let mut inc = loop {
                let last = h < 2.0 * s.min_step_fraction * schedule.step * (1.0 - 1e-9);
                match steps.attempt(sys, index, h, run.peak, last) {
                    Ok(inc) => break inc,
                    Err(failed) => {
                        spent.0 += failed.force_evaluations;
                        spent.1 += failed.iterations;
                        steps.undo(sys, &failed);
                        let from = steps.displacement() + h;
                        h *= 0.5;
                        cuts.push(Event::StepCut {
                            from,
                            to: steps.displacement() + h,
                        });
                    }
                }
            };
            inc.force_evaluations += spent.0;
            inc.iterations += spent.1;
            cuts.append(&mut inc.events);
            inc.events = cuts;
            run.force_evaluations += inc.force_evaluations;
            run.iterations += inc.iterations;
            if !inc.residual.is_finite() {
                run.stop = StopReason::NonFinite;
                run.increments.push(inc);
                break;
            }
            let d = inc.displacement;
            // The force of an equilibrium kept unconverged is not a force of the specimen: it
            // does not set the peak.
            if inc.converged() && run.peak.is_none_or(|p| inc.force > p.0) {
                run.peak = Some((inc.force, d));
            }
            steps.kept(&inc, run.peak);
            let control = callback(sys, &inc);
            let force = inc.force;
            run.increments.push(inc);
            if let Control::Stop(reason) = control {
                run.stop = StopReason::Callback(reason);
                break;
            }
            if let Some((peak, d_peak)) = run.peak
                && d > d_peak
                && schedule.stop_force_fraction > 0.0
                && force < schedule.stop_force_fraction * peak
            {
                run.stop = StopReason::ForceDrop(schedule.stop_force_fraction);
                break;
            }
        }
        run.held_points = steps.held_points();
        run
    }

    /// The settings.
    pub(crate) fn settings(&self) -> &Settings {
        &self.settings
    }

    /// How many of the prescribed points are load points.
    pub(crate) fn load_points(&self) -> usize {
        self.load_points
    }

    /// The prescribed points as given.
    pub(crate) fn fixed(&self) -> &[Prescribed] {
        &self.fixed
    }

    /// N (or J) per unit of the per-thickness internal quantities.
    pub(crate) fn force_of(&self, sys: &PdSystem, f: (f64, f64), dir: (f64, f64)) -> f64 {
        let a = sys.lattice.dx * sys.lattice.dx * self.settings.thickness;
        -(f.0 * dir.0 + f.1 * dir.1) * a
    }
}

/// What failed to converge in an attempt at an increment: what it cost and what it broke,
/// for [`Stepper::undo`].
pub(crate) struct Failed {
    pub force_evaluations: u64,
    pub iterations: u64,
    pub broken: Vec<BrokenPair>,
}

impl Failed {
    pub(crate) fn of(inc: Increment, broken: Vec<BrokenPair>) -> Failed {
        Failed {
            force_evaluations: inc.force_evaluations,
            iterations: inc.iterations,
            broken,
        }
    }
}

/// One method of bringing an increment to equilibrium, for the shared loop.
pub(crate) trait Stepper {
    /// The load-point displacement of the last equilibrium, m.
    fn displacement(&self) -> f64;

    /// An increment of `h` from the last equilibrium. `Err` when it did not converge and the
    /// loop should cut the step; with `last` (the smallest step) an unconverged equilibrium is
    /// kept, marked, instead. `peak` is the run's (force N, displacement m) so far.
    fn attempt(
        &mut self,
        sys: &mut PdSystem,
        index: u64,
        h: f64,
        peak: Option<(f64, f64)>,
        last: bool,
    ) -> Result<Increment, Failed>;

    /// Back to the last equilibrium after a failed attempt.
    fn undo(&mut self, sys: &mut PdSystem, failed: &Failed);

    /// The increment was kept and the run's peak updated.
    fn kept(&mut self, _inc: &Increment, _peak: Option<(f64, f64)>) {}

    /// Points held where they were because they lie on fragments held by nothing.
    fn held_points(&self) -> usize {
        0
    }
}
