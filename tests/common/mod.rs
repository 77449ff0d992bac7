//! Small systems shared by the solver tests.
#![allow(dead_code)]

use pdstudy::model::{BondRules, Lattice, Material};
use pdstudy::solver::{BodyLoad, PdSystem, SystemSpec};

/// A free square plate of n × n points, spacing 1 mm, the paper's plate material.
pub fn plate(n: usize, m: f64, bonds: BondRules, loads: Vec<BodyLoad>) -> PdSystem {
    let lattice = Lattice::new(n, n, 1e-3, m.floor() as usize).unwrap();
    PdSystem::new(SystemSpec {
        lattice,
        horizon_factor: m,
        material: Material::paper_plate(),
        bonds,
        loads,
        damping: 0.0,
    })
    .unwrap()
}

/// A smooth velocity field (one sine period over the plate in each direction), 0.1 m/s.
pub fn smooth_velocity(sys: &mut PdSystem) {
    let l = sys.lattice.nx as f64 * sys.lattice.dx;
    let k = 2.0 * std::f64::consts::PI / l;
    sys.set_velocity(|x, y| (0.1 * (k * x).sin() * (k * y).cos(), 0.1 * (k * y).sin()));
}

pub fn homogeneous() -> BondRules {
    BondRules::homogeneous()
}
