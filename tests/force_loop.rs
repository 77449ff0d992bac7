//! The fast force loop (`solver.force_loop = "fast"`, issue 19) against the exact one and the
//! verification tests of `solver_physics.rs` at their tolerances: determinism, K + U drift
//! (≤ 1e-3 and ∝ Δt²), energy balance with breaking, mirror symmetry (1e-12).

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

// Determinism (SPEC §8) of the fast loop through crack growth: 1 and 2 threads, a rerun and
// the portable loop give the same bits.
#[test]
fn the_fast_loop_is_bit_identical_across_threads_and_isa() {
    let (one, broken) = run(ForceLoop::Fast, 1, None, 400);
    assert!(broken > 0, "the run must break bonds");
    let (two, _) = run(ForceLoop::Fast, 2, None, 400);
    let (again, _) = run(ForceLoop::Fast, 2, None, 400);
    let (portable, _) = run(ForceLoop::Fast, 1, Some(Isa::Portable), 400);
    let bits = |v: &[(f64, f64)]| {
        v.iter()
            .map(|(a, b)| (a.to_bits(), b.to_bits()))
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&one), bits(&two), "1 vs 2 threads");
    assert_eq!(bits(&two), bits(&again), "rerun");
    assert_eq!(bits(&one), bits(&portable), "vectorised vs portable loop");
}

// SPEC §1.8 with the fast loop: K + U drifts by less than 1e-3 over 5000 undamped steps, and
// halving Δt divides the drift by 4 (3 to 5), as in `solver_physics::energy_is_conserved`.
#[test]
fn the_fast_loop_conserves_energy() {
    let full = energy_drift(ForceLoop::Fast, 0.7, 5000);
    let half = energy_drift(ForceLoop::Fast, 0.35, 10000);
    println!("fast loop: max relative drift of K + U {full:.3e} at 0.7 Δt_c, {half:.3e} at 0.35");
    assert!(full < 1e-3, "{full}");
    let ratio = full / half;
    assert!((3.0..5.0).contains(&ratio), "error ratio {ratio}");
}

// K + U + D = W_ext within 1e-3 with the fast loop while the plate breaks: the bonds the force
// pass drops are the ones the settling pass books (the same break test, |ξ+η|² ≥ rc²).
#[test]
fn the_fast_loop_balances_energy_through_breaking() {
    let mut sys = plate(40, 3.0, homogeneous(), pull(40, 30.0e6));
    sys.set_force_loop(ForceLoop::Fast);
    sys.run(3000).unwrap();
    let e = sys.energies();
    let err = e.balance_error(0.0);
    println!(
        "fast loop: balance error {err:.3e}, broken {}",
        sys.broken_by_load()
    );
    assert!(sys.broken_by_load() > 0 && e.dissipated > 0.0);
    assert!(err < 1e-3, "{err}");
}

// A mirror-symmetric notched plate stays mirror-symmetric to 1e-12 of max |u| through crack
// growth with the fast loop (mirror pairs have the same |ξ+η|², so the same rounding).
#[test]
fn the_fast_loop_keeps_mirror_symmetry() {
    let n = 48;
    let mut sys = plate(n, 3.0, notched(0.0), pull(n, 2.0e6));
    sys.set_force_loop(ForceLoop::Fast);
    sys.run(600).unwrap();
    assert!(sys.broken_by_load() > 0);
    let (mut umax, mut worst) = (0.0f64, 0.0f64);
    for j in 0..n {
        for i in 0..n {
            let (ax, ay) = sys.displacement(i, j);
            let (bx, by) = sys.displacement(i, n - 1 - j);
            umax = umax.max(ax.abs()).max(ay.abs());
            worst = worst.max((ax - bx).abs()).max((ay + by).abs());
        }
    }
    println!("fast loop: mirror asymmetry {:.3e}", worst / umax);
    assert!(worst <= 1e-12 * umax, "{}", worst / umax);
}
