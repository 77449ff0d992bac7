//! The quasi-static sweeps on every instruction set of this CPU against the best one, bit for
//! bit (the sweeps are one scalar loop compiled per instruction set, `solver/isa.rs`): the
//! frozen residual (forces, elastic energy, flagged rows), the tangent product y = K(u) x, and
//! the diagonal blocks at u and at rest; both arithmetics, per-offset and per-pair critical
//! stretch, 1 and 2 threads.

use super::kernel::Sweeps;
use crate::solver::isa::each_for_tests;
use crate::solver::isa_tests::{stretch, system};
use crate::solver::{ForceLoop, Isa};

/// Every output of the four sweeps, as bits, and the flagged rows of the residual.
#[derive(PartialEq, Debug)]
struct Sweeps4 {
    bits: Vec<u64>,
    flagged: Vec<Vec<(u32, u32)>>,
}

fn sweeps(isa: Isa, floop: ForceLoop, per_pair: bool, threads: usize) -> Sweeps4 {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut sys = system(per_pair);
        sys.force_isa(isa);
        sys.set_force_loop(floop);
        // Bonds up to 1.3 s0 (flagged by the residual), and compressed ones (where the
        // stiffness drops its geometric term).
        stretch(&mut sys, 1.3);
        let mut sw = Sweeps::new(&sys);
        let n = sys.lattice.cells();
        let zeros = || vec![0.0; n];
        let (mut fx, mut fy) = (zeros(), zeros());
        let energy = sw.residual(&sys, [&mut fx, &mut fy]);
        let flagged = sw.bands.iter().map(|b| b.flagged.clone()).collect();
        // A swept vector unlike u, finite on the ghost frame too.
        let x: Vec<f64> = (0..n).map(|p| 1e-6 * (0.37 * p as f64).sin()).collect();
        let xy: Vec<f64> = (0..n).map(|p| 1e-6 * (0.11 * p as f64).cos()).collect();
        let (mut yx, mut yy) = (zeros(), zeros());
        sw.product(&sys, [&x, &xy], [&mut yx, &mut yy]);
        let (mut d0, mut d1, mut d2) = (zeros(), zeros(), zeros());
        sw.diagonal(&sys, [&mut d0, &mut d1, &mut d2]);
        let (mut r0, mut r1, mut r2) = (zeros(), zeros(), zeros());
        sw.rest_diagonal(&sys, [&mut r0, &mut r1, &mut r2]);
        let mut bits = vec![energy.to_bits()];
        for v in [&fx, &fy, &yx, &yy, &d0, &d1, &d2, &r0, &r1, &r2] {
            bits.extend(v.iter().map(|f| f.to_bits()));
        }
        Sweeps4 { bits, flagged }
    })
}

#[test]
fn every_instruction_set_gives_the_sweeps_of_the_best_to_the_bit() {
    let isas = each_for_tests();
    assert!(
        isas.len() >= 2,
        "only the portable loop here: nothing to compare"
    );
    for floop in [ForceLoop::Exact, ForceLoop::Fast] {
        for per_pair in [false, true] {
            let reference = sweeps(isas[0], floop, per_pair, 1);
            let rows: usize = reference.flagged.iter().map(|f| f.len()).sum();
            let nonzero = reference.bits.iter().filter(|&&b| b != 0).count();
            // Not vacuous: rows flagged (every row with per-pair lengths), outputs not zero.
            assert!(rows > 0, "{floop:?}, per pair {per_pair}: no row flagged");
            assert!(nonzero > 10_000, "{nonzero} nonzero outputs");
            for &isa in &isas {
                for threads in [1, 2] {
                    assert!(
                        sweeps(isa, floop, per_pair, threads) == reference,
                        "{floop:?}, per pair {per_pair}: {} on {threads} threads differs from {} \
                         on 1",
                        isa.name(),
                        isas[0].name()
                    );
                }
            }
            println!(
                "{floop:?}, per pair {per_pair}: {rows} rows flagged; {} on 1 and 2 threads \
                 bit-identical",
                isas.iter().map(|i| i.name()).collect::<Vec<_>>().join(", ")
            );
        }
    }
}
