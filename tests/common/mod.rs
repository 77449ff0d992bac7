//! Small systems shared by the solver tests.
#![allow(dead_code)]

use pdstudy::model::{BondRules, Lattice, Material};
use pdstudy::solver::{BodyLoad, ForceLoop, PdSystem, SystemSpec};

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

/// A step traction σ on the three outermost rows at the top and bottom of an n × n plate of
/// 1 mm spacing, pulling outward (σ/(3 mm) on each row).
pub fn pull(n: usize, sigma: f64) -> Vec<BodyLoad> {
    let b = sigma / 3e-3;
    let mut loads = Vec::new();
    for i in 0..n {
        for j in 0..3 {
            loads.push(BodyLoad {
                i,
                j,
                bx: 0.0,
                by: -b,
            });
            loads.push(BodyLoad {
                i,
                j: n - 1 - j,
                bx: 0.0,
                by: b,
            });
        }
    }
    loads
}

/// The largest relative drift of K + U over `steps` undamped, undamaged steps of a 60 × 60
/// plate (m = 3) started from one smooth velocity bump, at Δt = dt_factor · Δt_c, sampled every
/// 100 steps, with the force loop `floop`.
pub fn energy_drift(floop: ForceLoop, dt_factor: f64, steps: u64) -> f64 {
    let n = 60;
    let mut sys = plate(n, 3.0, homogeneous(), vec![]);
    sys.set_force_loop(floop);
    // One smooth bump, zero at the edges, over 60 points.
    let k = std::f64::consts::PI / (n as f64 * 1e-3);
    sys.set_velocity(|x, y| {
        let e = (k * x).sin().powi(2) * (k * y).sin().powi(2);
        (0.1 * e, 0.05 * e)
    });
    let dt = dt_factor * sys.critical_time_step();
    sys.set_time_step(dt, false).unwrap();
    let e0 = sys.kinetic_energy() + sys.elastic_energy();
    let mut worst: f64 = 0.0;
    for _ in 0..steps / 100 {
        sys.run(100).unwrap();
        let e = sys.energies();
        assert_eq!(e.dissipated, 0.0);
        worst = worst.max(((e.kinetic + e.elastic) / e0 - 1.0).abs());
    }
    worst
}
