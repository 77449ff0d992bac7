//! Quasi-static drivers (SPEC §1.7, revision 2; issue 15).

pub(crate) mod breaking;
pub(crate) mod coarse;
pub(crate) mod constraints;
pub mod driver;
pub(crate) mod kernel;
pub(crate) mod newton;
pub(crate) mod pcg;
pub(crate) mod predictor;
pub mod record;
pub(crate) mod recycle;
pub(crate) mod vector;

pub use driver::{Method, QsError, QuasiStatic, Schedule, Settings};
pub use record::{Control, Event, Increment, Run, StopReason};

/// The small-strain stiffness product of a system's intact bonds on the current displacement
/// field, y = K u, with its own scratch: for benchmarks and checks (one product is the same
/// stencil as a force pass).
pub struct Stiffness {
    sw: kernel::Sweeps,
    y: vector::Field,
}

impl Stiffness {
    pub fn new(sys: &crate::solver::PdSystem) -> Stiffness {
        Stiffness {
            sw: kernel::Sweeps::new(sys),
            y: vector::Field::zeros(sys.lattice.cells()),
        }
    }

    /// uᵀ K u (twice the small-strain elastic energy per unit thickness, J/m).
    pub fn energy_norm(&mut self, sys: &crate::solver::PdSystem) -> f64 {
        self.sw.product(sys, [&sys.ux, &sys.uy], self.y.w());
        vector::dot([&sys.ux, &sys.uy], self.y.r())
    }
}
