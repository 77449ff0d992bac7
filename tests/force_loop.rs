//! The fast force loop (`solver.force_loop = "fast"`, issue 19) against the exact one. The
//! verification tests of `solver_physics.rs` (determinism, K + U drift, energy balance with
//! breaking, mirror symmetry) run both loops at their tolerances; the quasi-static driver's
//! sweeps with the fast arithmetic are tested in `quasi_static.rs`.

mod common;

use common::*;
use pdstudy::model::{BondRules, HeterogeneitySeed, Segment};
use pdstudy::solver::{ForceLoop, Isa, PdSystem};

/// The notched 48 × 48 plate of the determinism tests, 5 % pre-broken bonds.
fn notched(heterogeneity: f64) -> BondRules {
    BondRules {
        heterogeneity,
        seed: HeterogeneitySeed {
            base_seed: 7,
            seed_index: 3,
        },
        cuts: vec![Segment {
            a: (0.0, 0.024),
            b: (0.024, 0.024),
        }],
        ..homogeneous()
    }
}

fn displacements(sys: &PdSystem, n: usize) -> Vec<(f64, f64)> {
    (0..n * n).map(|p| sys.displacement(p % n, p / n)).collect()
}

fn run(floop: ForceLoop, threads: usize, isa: Option<Isa>, steps: u64) -> (Vec<(f64, f64)>, u64) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut sys = plate(48, 3.0, notched(0.05), pull(48, 2.0e6));
        sys.set_force_loop(floop);
        if let Some(isa) = isa {
            sys.force_isa(isa);
        }
        sys.run(steps).unwrap();
        (displacements(&sys, 48), sys.broken_by_load())
    })
}

// Before any bond breaks the two loops integrate the same equations and differ by round-off
// only. The fast factor 1 − |ξ|·(1/|ξ+η|) is within ~4 ulp of 1 of the exact (r − |ξ|)/r, so a
// pair force differs by ≲ 1e-15 of cfl·|ξ| (not of itself: both cancel to the stretch); the
// difference is carried linearly by the integration, so after 150 steps it stays below 1e-9 of
// max |u| (150 × 1e-15 / s with s ≳ 1e-6 where the strain front has arrived). Not zero: the
// fast loop must be the one that ran.
#[test]
fn the_fast_loop_agrees_with_the_exact_one_to_round_off() {
    let (exact, b0) = run(ForceLoop::Exact, 2, None, 150);
    let (fast, b1) = run(ForceLoop::Fast, 2, None, 150);
    assert_eq!((b0, b1), (0, 0), "no bond may break for this comparison");
    let umax = exact
        .iter()
        .fold(0.0f64, |m, (a, b)| m.max(a.abs()).max(b.abs()));
    let diff = exact.iter().zip(&fast).fold(0.0f64, |m, (a, b)| {
        m.max((a.0 - b.0).abs()).max((a.1 - b.1).abs())
    });
    println!(
        "max |u_fast − u_exact| = {:.3e} of max |u| {umax:.3e}",
        diff / umax
    );
    assert!(umax > 0.0);
    assert!(diff > 0.0, "the fast loop gave the exact loop's bits");
    assert!(diff <= 1e-9 * umax, "{}", diff / umax);
}
