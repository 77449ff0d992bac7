//! Quasi-static drivers (SPEC §1.7, revision 2; issue 15): a displacement-controlled load
//! schedule, each increment brought to equilibrium, bonds broken only between equilibria.
//!
//! API: [`QuasiStatic::new`]`(&sys, &fixed, load_points, `[`Settings`]`)` then
//! [`QuasiStatic::run`]`(&mut sys, &`[`Schedule`]`, callback)` → [`Run`]. The callback sees each
//! converged increment ([`Increment`]: displacement, force, force evaluations, iterations,
//! break rounds, energies, [`Event`]s) with the system, and returns [`Control`] (the scene
//! takes its snapshots and samples the crack there, and stops the run when the crack reaches
//! the load patch region). [`Method::Newton`] is the default; [`Method::Adr`] is ADR through the
//! same loop, for comparison.
//!
//! Files: [`driver`] (the increment loop: step cutting, the peak, stop rules), `newton_steps`
//! and `adr_steps` (each method's increment), [`record`] (what is recorded), `newton` (one
//! equilibrium, its convergence test), `pcg` (the linear solver), `coarse`,
//! `banded` and `recycle` (its preconditioner, the coarse matrix's Cholesky, and its starting
//! space), `predictor` (the starting guess), `breaking` (bonds broken at equilibrium), `kernel` (the bond sweeps: frozen residual,
//! stiffness product, diagonal), `constraints` (prescribed points and the free set),
//! `fragments` (pieces held by nothing, taken out of the free set), `mechanisms` (points held
//! by collinear bonds, balanced across them on their own), `vector` (reductions).
//!
//! Cost unit: a force evaluation is one residual sweep, one stiffness product, or (while some
//! point is held by collinear bonds) one refresh of the diagonal blocks at a Newton step; each
//! is one pass of the stencil over all bonds (the product has no square root and costs a little
//! less). The blocks' sweeps at a bond-set change are not counted.

pub(crate) mod adr_steps;
pub(crate) mod banded;
pub(crate) mod breaking;
pub(crate) mod coarse;
pub(crate) mod constraints;
pub mod driver;
pub(crate) mod fragments;
pub(crate) mod kernel;
#[cfg(test)]
mod kernel_isa_tests;
pub(crate) mod mechanisms;
pub(crate) mod newton;
pub(crate) mod newton_steps;
pub(crate) mod pcg;
pub(crate) mod predictor;
pub mod record;
pub(crate) mod recycle;
pub(crate) mod vector;

pub use driver::{Method, QsError, QuasiStatic, Schedule, Settings};
pub use record::{Control, Event, Increment, Run, StopReason};

/// The stiffness product of a system's intact bonds at the current displacement field,
/// y = K(u) u, with its own scratch: for benchmarks and checks (one product is the same
/// stencil as a force pass).
pub struct Stiffness {
    sw: kernel::Sweeps,
    y: vector::Field,
}

impl Stiffness {
    /// Scratch for `sys`'s lattice and bond layout.
    pub fn new(sys: &crate::solver::PdSystem) -> Stiffness {
        Stiffness {
            sw: kernel::Sweeps::new(sys),
            y: vector::Field::zeros(sys.lattice.cells()),
        }
    }

    /// uᵀ K(u) u (at small strain twice the elastic energy per unit thickness, J/m).
    pub fn energy_norm(&mut self, sys: &crate::solver::PdSystem) -> f64 {
        self.sw.product(sys, [&sys.ux, &sys.uy], self.y.w());
        vector::dot([&sys.ux, &sys.uy], self.y.r())
    }
}
