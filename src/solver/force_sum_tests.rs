//! The force pass against a plain sum over bonds (test only): every point gets the force of each
//! of its bonds (eq 7, 9) and its body load, whichever band computes the pair and however many
//! threads run the bands.

use crate::model::{BondRules, BondState, HeterogeneitySeed, Lattice, Material, Segment};
use crate::solver::pair_arith::{Arith, Exact};
use crate::solver::{BodyLoad, Isa, PdSystem, SystemSpec};

/// A 30 × 70 notched plate, m = 3, 10 % pre-broken bonds, a body load on the top and
/// bottom rows, and a displacement field that stretches bonds of every offset by up to ~10⁻⁴,
/// well below s0 (the reference checks that no bond reaches its critical length); and its
/// loads.
fn system() -> (PdSystem, Vec<BodyLoad>) {
    let (nx, ny, dx) = (30, 70, 1e-3);
    let lattice = Lattice::new(nx, ny, dx, 3).unwrap();
    let loads: Vec<BodyLoad> = (0..nx)
        .flat_map(|i| [(i, 0, -1e8), (i, ny - 1, 1e8)])
        .map(|(i, j, by)| BodyLoad { i, j, bx: 3e7, by })
        .collect();
    let bonds = BondRules {
        heterogeneity: 0.1,
        seed: HeterogeneitySeed {
            base_seed: 5,
            seed_index: 1,
        },
        cuts: vec![Segment {
            a: (0.0, 0.035),
            b: (0.012, 0.035),
        }],
        ..BondRules::homogeneous()
    };
    let mut sys = PdSystem::new(SystemSpec {
        lattice,
        horizon_factor: 3.0,
        material: Material::paper_plate(),
        bonds,
        loads: loads.clone(),
        damping: 0.0,
    })
    .unwrap();
    sys.set_displacement(|x, y| {
        (
            1e-7 * (900.0 * x).sin() * (310.0 * y).cos(),
            1e-7 * (700.0 * y + 1.0).sin(),
        )
    });
    (sys, loads)
}

/// F at every point as a plain sum over its bonds (eq 7, 9) plus its load (from the loads as
/// given, by cell), in another order than the force pass's, and the sum of the terms'
/// magnitudes (the scale of its round-off). Each pair force is computed with the loop's own
/// operations (ξ + (u_q − u_p), then the exact arithmetic): (r − |ξ|) cancels to the stretch,
/// so any other rounding of ξ + η would differ by ~10⁻¹² of a term, far above the round-off of
/// the sum.
fn direct_forces(sys: &PdSystem, loads: &[BodyLoad]) -> (Vec<(f64, f64)>, Vec<f64>) {
    let l = &sys.lattice;
    let mut f = vec![(0.0, 0.0); l.nx * l.ny];
    let mut scale = vec![0.0; l.nx * l.ny];
    for j in 0..l.ny {
        for i in 0..l.nx {
            for (k, c) in sys.pairs.iter().enumerate() {
                let (qi, qj) = (i as isize + c.a, j + c.b);
                if qi < 0 || qi as usize >= l.nx || qj >= l.ny {
                    continue;
                }
                if sys.bond_state(k, i, j) == BondState::Broken {
                    continue;
                }
                let (up, uq) = (sys.displacement(i, j), sys.displacement(qi as usize, qj));
                let (ex, ey) = (c.ax + (uq.0 - up.0), c.ay + (uq.1 - up.1));
                let r = Exact::measure(ex, ey);
                assert!(r < c.rcrit, "no bond may break in this test");
                let g = Exact::factor(r, c);
                let (p, q) = (j * l.nx + i, qj * l.nx + qi as usize);
                f[p].0 += g * ex;
                f[p].1 += g * ey;
                f[q].0 -= g * ex;
                f[q].1 -= g * ey;
                let size = (g * ex).abs() + (g * ey).abs();
                scale[p] += size;
                scale[q] += size;
            }
        }
    }
    for b in loads {
        let p = b.j * l.nx + b.i;
        f[p].0 += b.bx;
        f[p].1 += b.by;
        scale[p] += b.bx.abs() + b.by.abs();
    }
    (f, scale)
}

// A pair whose ends lie in two bands is computed by the lower band, which keeps the upper
// end's reaction in its halo until the upper band adds it; a lost, doubled or misplaced halo
// row, or a load on the wrong band, changes whole pair forces (~10⁻³ of the largest |F| and
// more). Correct, each point's force is the direct sum's up to the order of its terms: any
// order of n terms is within (n − 1)·2⁻⁵³ of the sum of their magnitudes of the exact sum, so
// two orders differ by at most 2(n − 1)·2⁻⁵³ of it; with n ≤ 29 terms (28 bonds at m = 3 and
// a load) that is 6.2·10⁻¹⁵; the test allows 10⁻¹³. On 1 and 2 threads, and with the portable
// loop.
#[test]
fn each_point_gets_every_bond_and_its_load_on_one_and_two_threads() {
    let (sys, loads) = system();
    assert_eq!(sys.pairs.len(), 14, "m = 3: 14 offsets of the half stencil");
    let (reference, scale) = direct_forces(&sys, &loads);
    // Pair forces of ~10⁸ N/m³ here: the test is not vacuous.
    assert!(scale.iter().all(|&s| s > 1e7), "a point without force");
    for (threads, isa) in [(1, None), (2, None), (1, Some(Isa::portable()))] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let (mut sys, _) = system();
        if let Some(isa) = isa {
            sys.force_isa(isa);
        }
        assert!(sys.bands.len() >= 3, "{} bands", sys.bands.len());
        pool.install(|| sys.compute_forces());
        let l = sys.lattice.clone();
        let mut worst = 0.0f64;
        for j in 0..l.ny {
            for i in 0..l.nx {
                let p = l.index(i, j);
                let (want, s) = (reference[j * l.nx + i], scale[j * l.nx + i]);
                let diff = (sys.fx[p] - want.0).abs().max((sys.fy[p] - want.1).abs());
                worst = worst.max(diff / s);
            }
        }
        assert!(
            worst <= 1e-13,
            "{threads} threads, {isa:?}: worst |ΔF| {worst:e} of the sum of the terms' magnitudes"
        );
    }
}
