//! The force pass on every instruction set of this CPU against the best one (AVX-512 on the
//! machines of this project), bit for bit: the kernels are one scalar loop compiled per
//! instruction set, with no reassociated sums and only single-rounding operations (`isa.rs`,
//! "Why the three give the same bits"), so any difference at all is a bug of the dispatch or of
//! the compiler's vectorisation. Both force loops, per-offset and per-pair (Weibull) critical
//! stretch, 1 and 2 threads, and a pass in which bonds break (the state flips, the dissipated
//! energy and the damage weights are compared too).

use crate::model::{
    BondRules, HeterogeneityModel, HeterogeneitySeed, Lattice, Material, Segment, StrengthSupport,
    WeibullStrength,
};
use crate::solver::isa::each_for_tests;
use crate::solver::{ForceLoop, Isa, PdSystem, SystemSpec};

/// A 30 × 70 notched plate, m = 3: 10 % pre-broken bonds with one s0 per offset, or Weibull
/// strengths (one critical stretch per pair, shape 3) with 2 % pre-broken.
pub(crate) fn system(per_pair: bool) -> PdSystem {
    let (nx, ny, dx) = (30, 70, 1e-3);
    let lattice = Lattice::new(nx, ny, dx, 3).unwrap();
    let bonds = BondRules {
        heterogeneity: if per_pair { 0.02 } else { 0.1 },
        seed: HeterogeneitySeed {
            base_seed: 5,
            seed_index: 1,
        },
        cuts: vec![Segment {
            a: (0.0, 0.035),
            b: (0.012, 0.035),
        }],
        model: match per_pair {
            true => HeterogeneityModel::Weibull(WeibullStrength {
                shape: 3.0,
                support: StrengthSupport::Bond,
            }),
            false => HeterogeneityModel::Bonds,
        },
        ..BondRules::homogeneous()
    };
    PdSystem::new(SystemSpec {
        lattice,
        horizon_factor: 3.0,
        material: Material::paper_plate(),
        bonds,
        loads: Vec::new(),
        damping: 0.0,
    })
    .unwrap()
}

/// u_y = a sin(k y) with a k = `peak` · s0 (wavelength 20 Δx), and a smaller shear u_x: bonds
/// along y are stretched up to `peak` · s0 in bands across the plate.
pub(crate) fn stretch(sys: &mut PdSystem, peak: f64) {
    let k = 2.0 * std::f64::consts::PI / 0.02;
    let a = peak * sys.law.s0 / k;
    sys.set_displacement(|x, y| (0.2 * a * (900.0 * x).sin(), a * (k * y).sin()));
}

/// What two force passes leave (the second after stretching further, so that it also sees the
/// bonds the first one broke): F of both passes and the bond states, as bits, the bonds broken,
/// the dissipated energy and the intact weight of each point.
#[derive(PartialEq, Debug)]
struct Passes {
    forces: Vec<u64>,
    states: Vec<u8>,
    broken: u64,
    dissipated: u64,
    intact: Vec<u64>,
}

fn passes(isa: Isa, floop: ForceLoop, per_pair: bool, threads: usize) -> Passes {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut sys = system(per_pair);
        sys.force_isa(isa);
        sys.set_force_loop(floop);
        assert_eq!(sys.isa(), isa);
        assert_eq!(sys.bands.iter().any(|b| !b.rcrit.is_empty()), per_pair);
        let mut forces = Vec::new();
        for peak in [1.3, 1.6] {
            stretch(&mut sys, peak);
            sys.compute_forces();
            forces.extend(sys.fx.iter().chain(&sys.fy).map(|f| f.to_bits()));
        }
        let l = &sys.lattice;
        let mut states = Vec::new();
        for k in 0..sys.pairs.len() {
            for j in 0..l.ny {
                for i in 0..l.nx {
                    states.push(sys.bond_state(k, i, j) as u8);
                }
            }
        }
        Passes {
            forces,
            states,
            broken: sys.broken_by_load(),
            dissipated: sys.dissipated.to_bits(),
            intact: sys.intact.iter().map(|w| w.to_bits()).collect(),
        }
    })
}

#[test]
fn every_instruction_set_gives_the_force_pass_of_the_best_to_the_bit() {
    let isas = each_for_tests();
    assert!(
        isas.len() >= 2,
        "only the portable loop here: nothing to compare"
    );
    for floop in [ForceLoop::Exact, ForceLoop::Fast] {
        for per_pair in [false, true] {
            let reference = passes(isas[0], floop, per_pair, 1);
            // Not vacuous: bonds broke, but not most of them, and the forces are not zero.
            let pairs = reference.states.iter().filter(|&&s| s != 0).count() as u64;
            assert!(
                reference.broken > 50 && reference.broken < pairs,
                "{floop:?}, per pair {per_pair}: {} broken of {pairs}",
                reference.broken
            );
            assert!(reference.forces.iter().filter(|&&f| f != 0).count() > 1000);
            for &isa in &isas {
                for threads in [1, 2] {
                    let got = passes(isa, floop, per_pair, threads);
                    assert!(
                        got == reference,
                        "{floop:?}, per pair {per_pair}: {} on {threads} threads differs from {} \
                         on 1 (broken {} vs {})",
                        isa.name(),
                        isas[0].name(),
                        got.broken,
                        reference.broken
                    );
                }
            }
            println!(
                "{floop:?}, per pair {per_pair}: {} bonds broken; {} on 1 and 2 threads \
                 bit-identical",
                reference.broken,
                isas.iter().map(|i| i.name()).collect::<Vec<_>>().join(", ")
            );
        }
    }
}
