//! Newton's way through an increment ([`super::driver::Stepper`]): the predictor, the
//! frozen-bond equilibrium, then rounds of breaking the over-stretched bonds and
//! re-equilibrating at the same displacement until none is over-stretched; a failed attempt
//! is undone bond for bond so the loop can cut the step.

use crate::solver::PdSystem;
use crate::solver::quasi_static::breaking::{break_flagged, restore_bonds};
use crate::solver::quasi_static::constraints::Constraints;
use crate::solver::quasi_static::driver::{Failed, QuasiStatic, Stepper};
use crate::solver::quasi_static::newton::{Equilibrium, Limits, Newton};
use crate::solver::quasi_static::predictor::Predictor;
use crate::solver::quasi_static::record::{Event, Increment};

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

/// Newton equilibria of one run.
pub(crate) struct NewtonSteps<'q> {
    qs: &'q QuasiStatic,
    direction: (f64, f64),
    st: NewtonState,
}

impl<'q> NewtonSteps<'q> {
    /// From the system at rest, the load points at 0.
    pub fn new(qs: &'q QuasiStatic, sys: &PdSystem, direction: (f64, f64)) -> NewtonSteps<'q> {
        let s = qs.settings();
        let c = Constraints::new(sys, &qs.prescribed_at(0.0, direction), qs.load_points());
        let newton = Newton::new(sys, &c, s.coarse_spacing, s.recycled);
        NewtonSteps {
            qs,
            direction,
            st: NewtonState {
                c,
                newton: Some(newton),
                predictor: Predictor::new(),
                d_prev: 0.0,
                f_prev: 0.0,
                work: 0.0,
                damped: 0.0,
            },
        }
    }
}

impl Stepper for NewtonSteps<'_> {
    fn displacement(&self) -> f64 {
        self.st.d_prev
    }

    /// One increment of `h` from the last equilibrium. `Err` carries what was spent and the
    /// bonds it broke, for [`QuasiStatic::undo`]; with `last` an unconverged equilibrium is
    /// kept (marked) instead, and no bond breaks from it.
    fn attempt(
        &mut self,
        sys: &mut PdSystem,
        index: u64,
        h: f64,
        peak: Option<(f64, f64)>,
        last: bool,
    ) -> Result<Increment, Failed> {
        let qs = self.qs;
        let dir = self.direction;
        let st = &mut self.st;
        let s = qs.settings();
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
        st.c.set_prescribed(&qs.prescribed_at(d, dir));
        let peak_force = peak.map_or(0.0, |p| p.0);
        let lim = Limits {
            tolerance: s.tolerance,
            reference_floor: 0.05 * peak_force / (area * t),
            max_iterations: s.max_iterations,
            max_newton_steps: s.max_newton_steps,
        };
        let mut broken_here = Vec::new();
        let mut damped = 0.0;
        let mut eq = newton.solve(sys, &st.c, &lim);
        account(&mut inc, &eq);
        let failed = |eq: &Equilibrium| !eq.converged || eq.breakdown;
        if failed(&eq) && !last {
            return Err(Failed::of(inc, broken_here));
        }
        inc.force_elastic = qs.force_of(sys, eq.load_force, dir);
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
            account(&mut inc, &eq);
            if failed(&eq) && !last {
                return Err(Failed::of(inc, broken_here));
            }
            let e = eq.elastic + sys.dissipated;
            damped += (e_prev - e) * t;
            e_prev = e;
        }
        inc.force = qs.force_of(sys, eq.load_force, dir);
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
    fn undo(&mut self, sys: &mut PdSystem, f: &Failed) {
        let st = &mut self.st;
        restore_bonds(sys, &f.broken);
        st.c.hold_fragments(sys);
        st.predictor.restore(sys);
        let s = self.qs.settings();
        st.newton = Some(Newton::new(sys, &st.c, s.coarse_spacing, s.recycled));
    }

    fn held_points(&self) -> usize {
        self.st.c.held
    }
}

fn account(inc: &mut Increment, eq: &Equilibrium) {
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
