//! The quasi-static driver: load increments of a prescribed displacement to a stop rule.
//! (Longer than 500 lines: the increment loop, step cutting and the stop rules share the
//! loop's state; one equilibrium, the linear solver and breaking are in their own files.)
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
//! [`Method::Adr`] runs today's adaptive dynamic relaxation ([`crate::solver::adr`]) through
//! the same increments, records and callback, for comparison: its bonds break during the
//! fictitious iterations.

use crate::solver::PdSystem;
use crate::solver::adr::{Prescribed, Relaxation};
use crate::solver::quasi_static::breaking::{BrokenPair, break_flagged, restore_bonds};
use crate::solver::quasi_static::constraints::Constraints;
use crate::solver::quasi_static::newton::{Equilibrium, Limits, Newton};
use crate::solver::quasi_static::predictor::Predictor;
use crate::solver::quasi_static::record::{Control, Event, Increment, Run, StopReason};

/// How each increment's equilibrium is found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Frozen-bond Newton–PCG equilibria, bonds broken between them (the default).
    Newton,
    /// Today's ADR: `tolerance` on ‖F_free‖₂/‖reactions‖₂, at most `max_iterations` per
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

/// The Newton method's state between increments.
struct NewtonState {
    c: Constraints,
    newton: Option<Newton>,
    predictor: Predictor,
    d_prev: f64,
    f_prev: f64,
    work: f64,
    damped: f64,
}

/// An attempt that did not converge: what it cost and what it broke.
struct Failed {
    force_evaluations: u64,
    iterations: u64,
    broken: Vec<BrokenPair>,
}

impl Failed {
    fn of(inc: Increment, broken: Vec<BrokenPair>) -> Failed {
        Failed {
            force_evaluations: inc.force_evaluations,
            iterations: inc.iterations,
            broken,
        }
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
    fn prescribed_at(&self, d: f64, dir: (f64, f64)) -> Vec<Prescribed> {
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
            Method::Newton => self.run_newton(sys, schedule, &mut callback),
            Method::Adr {
                tolerance,
                max_iterations,
                extrapolate,
            } => self.run_adr(
                sys,
                schedule,
                (tolerance, max_iterations, extrapolate),
                &mut callback,
            ),
        }
    }

    /// N (or J) per unit of the per-thickness internal quantities.
    fn force_of(&self, sys: &PdSystem, f: (f64, f64), dir: (f64, f64)) -> f64 {
        let a = sys.lattice.dx * sys.lattice.dx * self.settings.thickness;
        -(f.0 * dir.0 + f.1 * dir.1) * a
    }

    fn run_newton(
        &self,
        sys: &mut PdSystem,
        schedule: &Schedule,
        callback: &mut dyn FnMut(&PdSystem, &Increment) -> Control,
    ) -> Result<Run, QsError> {
        let s = &self.settings;
        let dir = schedule.direction;
        let mut st = NewtonState {
            c: Constraints::new(sys, &self.prescribed_at(0.0, dir), self.load_points),
            newton: None,
            predictor: Predictor::new(),
            d_prev: 0.0,
            f_prev: 0.0,
            work: 0.0,
            damped: 0.0,
        };
        st.newton = Some(Newton::new(sys, &st.c, s.coarse_spacing, s.recycled));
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
            if st.d_prev + schedule.step > schedule.max_displacement * (1.0 + 1e-12) {
                run.stop = StopReason::MaxDisplacement;
                break;
            }
            index += 1;
            let mut h = schedule.step;
            let mut cuts = Vec::new();
            let mut spent = (0, 0);
            let mut inc = loop {
                let last = h < 2.0 * s.min_step_fraction * schedule.step * (1.0 - 1e-9);
                match self.increment(sys, &mut st, &run, index, h, dir, last) {
                    Ok(inc) => break inc,
                    Err(failed) => {
                        spent.0 += failed.force_evaluations;
                        spent.1 += failed.iterations;
                        self.undo(sys, &mut st, &failed);
                        let from = st.d_prev + h;
                        h *= 0.5;
                        cuts.push(Event::StepCut {
                            from,
                            to: st.d_prev + h,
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
            // The force of an equilibrium kept unconverged is not a force of the beam: it does
            // not set the peak (a diverging state once reported 10¹⁴³ N).
            if inc.converged() && run.peak.is_none_or(|p| inc.force > p.0) {
                run.peak = Some((inc.force, d));
            }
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
        run.held_points = st.c.held;
        Ok(run)
    }

    /// One increment of `h` from the last equilibrium. `Err` carries what was spent and the
    /// bonds it broke, for [`QuasiStatic::undo`]; with `last` an unconverged equilibrium is
    /// kept (marked) instead, and no bond breaks from it.
    #[allow(clippy::too_many_arguments)]
    fn increment(
        &self,
        sys: &mut PdSystem,
        st: &mut NewtonState,
        run: &Run,
        index: u64,
        h: f64,
        dir: (f64, f64),
        last: bool,
    ) -> Result<Increment, Failed> {
        let s = &self.settings;
        let t = s.thickness;
        let area = sys.lattice.dx * sys.lattice.dx;
        let d = st.d_prev + h;
        let mut inc = Increment {
            index,
            displacement: d,
            force: 0.0,
            force_elastic: 0.0,
            force_evaluations: 0,
            iterations: 0,
            rounds: 0,
            bonds_broken: 0,
            residual: 0.0,
            elastic_energy: 0.0,
            dissipated_energy: 0.0,
            external_work: 0.0,
            damped_energy: 0.0,
            balance_measured: true,
            events: Vec::new(),
        };
        let newton = st
            .newton
            .as_mut()
            .expect("built before the first increment");
        if s.extrapolate {
            st.predictor.predict(sys, d);
        } else {
            st.predictor.restore(sys);
        }
        newton.displacements_changed();
        st.c.set_prescribed(&self.prescribed_at(d, dir));
        let peak_force = run.peak.map_or(0.0, |p| p.0);
        let lim = Limits {
            tolerance: s.tolerance,
            reference_floor: 0.05 * peak_force / (area * t),
            max_iterations: s.max_iterations,
            max_newton_steps: s.max_newton_steps,
        };
        let mut broken_here = Vec::new();
        let mut damped = 0.0;
        let mut eq = newton.solve(sys, &st.c, &lim);
        self.account(&mut inc, &eq);
        let failed = |eq: &Equilibrium| !eq.converged || eq.breakdown;
        if failed(&eq) && !last {
            return Err(Failed::of(inc, broken_here));
        }
        inc.force_elastic = self.force_of(sys, eq.load_force, dir);
        let mut e_prev = eq.elastic + sys.dissipated;
        while !failed(&eq) && newton.sw.any_flagged() && inc.rounds < s.max_rounds {
            let (broken, energy) = break_flagged(sys, &newton.sw);
            if broken.is_empty() {
                break;
            }
            inc.bonds_broken += broken.len() as u64;
            inc.rounds += 1;
            let held = st.c.held;
            let free_changed = st.c.hold_fragments(sys);
            if st.c.held > held {
                inc.events.push(Event::Fragments { points: st.c.held });
            }
            newton.bonds_changed(sys, &st.c, &broken, (eq.elastic, energy), free_changed);
            broken_here.extend_from_slice(&broken);
            eq = newton.solve(sys, &st.c, &lim);
            self.account(&mut inc, &eq);
            if failed(&eq) && !last {
                return Err(Failed::of(inc, broken_here));
            }
            let e = eq.elastic + sys.dissipated;
            damped += (e_prev - e) * t;
            e_prev = e;
        }
        inc.force = self.force_of(sys, eq.load_force, dir);
        inc.residual = eq.residual;
        if inc.rounds > 1 {
            inc.events.push(Event::UnstableGrowth {
                rounds: inc.rounds,
                bonds: inc.bonds_broken,
                force_before: inc.force_elastic,
                force_after: inc.force,
            });
        }
        st.work += 0.5 * (st.f_prev + inc.force_elastic) * h;
        st.damped += damped;
        inc.external_work = st.work;
        inc.elastic_energy = eq.elastic * t;
        inc.dissipated_energy = sys.dissipated * t;
        inc.damped_energy = st.damped;
        st.predictor.record(sys, d, inc.bonds_broken == 0);
        st.d_prev = d;
        st.f_prev = inc.force;
        Ok(inc)
    }

    /// Back to the last equilibrium: the bonds of a failed attempt restored, its displacements
    /// dropped, the preconditioner rebuilt.
    fn undo(&self, sys: &mut PdSystem, st: &mut NewtonState, f: &Failed) {
        restore_bonds(sys, &f.broken);
        st.c.hold_fragments(sys);
        st.predictor.restore(sys);
        let s = &self.settings;
        st.newton = Some(Newton::new(sys, &st.c, s.coarse_spacing, s.recycled));
    }

    fn account(&self, inc: &mut Increment, eq: &Equilibrium) {
        inc.force_evaluations += eq.evaluations + eq.iterations;
        inc.iterations += eq.iterations;
        if !eq.converged {
            inc.events.push(Event::Unconverged {
                residual: eq.residual,
            });
        }
        if eq.breakdown {
            inc.events.push(Event::Singular);
        }
    }

    fn run_adr(
        &self,
        sys: &mut PdSystem,
        schedule: &Schedule,
        (tol, max_it, extrapolate): (f64, u64, bool),
        callback: &mut dyn FnMut(&PdSystem, &Increment) -> Control,
    ) -> Result<Run, QsError> {
        let dir = schedule.direction;
        let t = self.settings.thickness;
        let mut relax = Relaxation::new(sys, &self.fixed);
        let mut run = Run {
            increments: Vec::new(),
            stop: StopReason::MaxDisplacement,
            force_evaluations: 0,
            iterations: 0,
            peak: None,
            held_points: 0,
        };
        let (mut d_prev, mut f_prev, mut work) = (0.0, 0.0, 0.0);
        let mut rising = true;
        let mut index = 0;
        let lp = self.load_points;
        loop {
            let d = d_prev + schedule.step;
            if d > schedule.max_displacement * (1.0 + 1e-12) {
                run.stop = StopReason::MaxDisplacement;
                break;
            }
            index += 1;
            if extrapolate {
                relax.predict(sys, rising);
            }
            let at = self.prescribed_at(d, dir);
            relax.prescribe(sys, |k| at[k].ux, |k| at[k].uy);
            let before = sys.broken_by_load();
            let r = relax.relax(sys, tol, max_it);
            let fy = relax.force_y(sys, |k| k < lp);
            let fx = relax.force_x(sys, |k| k < lp);
            let force = self.force_of(sys, (fx, fy), dir);
            work += 0.5 * (f_prev + force) * (d - d_prev);
            let elastic = sys.elastic_energy() * t;
            let dissipated = sys.dissipated * t;
            let mut inc = Increment {
                index,
                displacement: d,
                force,
                force_elastic: force,
                force_evaluations: r.iterations,
                iterations: r.iterations,
                rounds: 0,
                bonds_broken: sys.broken_by_load() - before,
                residual: r.residual,
                elastic_energy: elastic,
                dissipated_energy: dissipated,
                external_work: work,
                // ADR cannot tell its damping from its error: the remainder is the damped
                // energy, and its balance error is not measured.
                damped_energy: work - elastic - dissipated,
                balance_measured: false,
                events: Vec::new(),
            };
            if !r.converged {
                inc.events.push(Event::Unconverged {
                    residual: r.residual,
                });
            }
            run.force_evaluations += r.iterations;
            run.iterations += r.iterations;
            if !r.residual.is_finite() {
                run.stop = StopReason::NonFinite;
                run.increments.push(inc);
                break;
            }
            if run.peak.is_none_or(|p| force > p.0) {
                run.peak = Some((force, d));
            }
            rising = force > f_prev && run.peak.is_some_and(|p| p.1 == d);
            d_prev = d;
            f_prev = force;
            let control = callback(sys, &inc);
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
        Ok(run)
    }
}
