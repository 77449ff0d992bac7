//! ADR's way through an increment ([`super::driver::Stepper`]), for comparison with Newton:
//! adaptive dynamic relaxation ([`crate::solver::adr`]) at the prescribed displacement, bonds
//! breaking during its fictitious iterations. An increment is never cut: an unconverged one
//! is kept and marked.

use crate::solver::PdSystem;
use crate::solver::adr::Relaxation;
use crate::solver::quasi_static::driver::{Failed, QuasiStatic, Stepper};
use crate::solver::quasi_static::record::{Event, Increment};

/// ADR equilibria of one run.
pub(crate) struct AdrSteps<'q> {
    qs: &'q QuasiStatic,
    direction: (f64, f64),
    relax: Relaxation,
    tolerance: f64,
    max_iterations: u64,
    extrapolate: bool,
    d_prev: f64,
    f_prev: f64,
    work: f64,
    /// Whether the force rose to a new peak at the last increment: then the next starts from
    /// the extrapolation of the last two equilibria.
    rising: bool,
}

impl<'q> AdrSteps<'q> {
    /// From the system at rest; `(tolerance, max_iterations, extrapolate)` of [`super::Method::Adr`].
    pub fn new(
        qs: &'q QuasiStatic,
        sys: &PdSystem,
        direction: (f64, f64),
        (tolerance, max_iterations, extrapolate): (f64, u64, bool),
    ) -> AdrSteps<'q> {
        AdrSteps {
            qs,
            direction,
            relax: Relaxation::new(sys, qs.fixed()),
            tolerance,
            max_iterations,
            extrapolate,
            d_prev: 0.0,
            f_prev: 0.0,
            work: 0.0,
            rising: true,
        }
    }
}

impl Stepper for AdrSteps<'_> {
    fn displacement(&self) -> f64 {
        self.d_prev
    }

    fn attempt(
        &mut self,
        sys: &mut PdSystem,
        index: u64,
        h: f64,
        _peak: Option<(f64, f64)>,
        _last: bool,
    ) -> Result<Increment, Failed> {
        let (qs, dir) = (self.qs, self.direction);
        let t = qs.settings().thickness;
        let lp = qs.load_points();
        let d = self.d_prev + h;
        if self.extrapolate {
            self.relax.predict(sys, self.rising);
        }
        let at = qs.prescribed_at(d, dir);
        self.relax.prescribe(sys, |k| at[k].ux, |k| at[k].uy);
        let before = sys.broken_by_load();
        let r = self.relax.relax(sys, self.tolerance, self.max_iterations);
        let fy = self.relax.force_y(sys, |k| k < lp);
        let fx = self.relax.force_x(sys, |k| k < lp);
        let force = qs.force_of(sys, (fx, fy), dir);
        self.work += 0.5 * (self.f_prev + force) * (d - self.d_prev);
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
            external_work: self.work,
            // ADR cannot tell its damping from its error: the remainder is the damped energy,
            // and its balance error is not measured.
            damped_energy: self.work - elastic - dissipated,
            balance_measured: false,
            events: Vec::new(),
        };
        if !r.converged {
            inc.events.push(Event::Unconverged {
                residual: r.residual,
            });
        }
        Ok(inc)
    }

    fn undo(&mut self, _sys: &mut PdSystem, _failed: &Failed) {
        // `attempt` never fails: there is nothing to undo.
    }

    fn kept(&mut self, inc: &Increment, peak: Option<(f64, f64)>) {
        self.rising = inc.force > self.f_prev && peak.is_some_and(|p| p.1 == inc.displacement);
        self.d_prev = inc.displacement;
        self.f_prev = inc.force;
    }
}
