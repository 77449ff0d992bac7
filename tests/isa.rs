//! The instruction sets of the force loop (`solver::isa`): `PDSTUDY_ISA` as the process and the
//! binary see it, and whole dynamic runs on every instruction set of this CPU against the best
//! one, bit for bit. The force pass and the quasi-static sweeps are compared pass by pass in the
//! solver's unit tests (`solver/isa_tests.rs`, `solver/quasi_static/kernel_isa_tests.rs`), the
//! beam in `quasi_static.rs`.

mod common;

use common::*;
use pdstudy::model::{
    BondRules, HeterogeneityModel, HeterogeneitySeed, Segment, StrengthSupport, WeibullStrength,
};
use pdstudy::solver::isa::{ISA_VAR, IsaEnvReason};
use pdstudy::solver::{ForceLoop, Isa};
use std::process::Command;

/// Every instruction set of this CPU, best first, printing why each other one is skipped.
fn available() -> Vec<Isa> {
    let mut out = Vec::new();
    for name in Isa::NAMES {
        match Isa::check(name) {
            Ok(isa) => out.push(isa),
            Err(e) => println!("{name} skipped: {}", e.reason),
        }
    }
    assert_eq!(out, Isa::available());
    out
}

// The suite runs on the instruction set PDSTUDY_ISA asks for (`PDSTUDY_ISA=avx2 cargo test`),
// and fails here when the value is not one this CPU runs, instead of running on another.
#[test]
fn the_variable_is_valid_and_every_new_system_runs_on_it() {
    let cap = Isa::from_env().unwrap_or_else(|e| panic!("{e}"));
    let sys = plate(20, 3.0, homogeneous(), Vec::new());
    let want = cap.unwrap_or(Isa::best());
    println!(
        "{ISA_VAR} = {:?}: systems run on {}",
        std::env::var(ISA_VAR).ok(),
        sys.isa().name()
    );
    assert_eq!(sys.isa(), want);
    assert_eq!(Isa::selected(), want);
}

fn pdstudy(isa: &str, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_pdstudy"))
        .env(ISA_VAR, isa)
        .args(args)
        .output()
        .unwrap()
}

// The binary validates PDSTUDY_ISA before anything else: an unknown word, or an instruction set
// this CPU lacks, is refused with exit 2 and the library's message (which names the variable,
// the value and the reason); a valid one is what `bench` runs on and reports.
#[test]
fn the_binary_refuses_a_bad_value_and_reports_the_one_it_runs() {
    for bad in ["avx3", "AVX2", ""] {
        let out = pdstudy(bad, &["status", "/nonexistent/pdstudy-isa-test"]);
        let e = Isa::check(bad).unwrap_err();
        assert_eq!(e.reason, IsaEnvReason::Unknown);
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(stderr.trim_end(), format!("error: {e}"), "{bad:?}");
    }
    let tiny = [
        "bench", "--nx", "24", "--ny", "24", "--m", "3", "--steps", "2", "--rounds", "1", "--json",
    ];
    for name in Isa::NAMES {
        let out = pdstudy(name, &tiny);
        match Isa::check(name) {
            Ok(_) => {
                assert!(out.status.success(), "{name}: {out:?}");
                let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
                assert_eq!(v["isa"], name);
                assert_eq!(v["isa_best"], Isa::best().name());
            }
            Err(e) => {
                assert!(matches!(e.reason, IsaEnvReason::Lacks { .. }));
                assert_eq!(out.status.code(), Some(2), "{name}");
                let stderr = String::from_utf8_lossy(&out.stderr);
                assert_eq!(stderr.trim_end(), format!("error: {e}"));
            }
        }
    }
}

/// The notched 48 × 48 plate pulled at top and bottom of `solver_physics.rs`: 5 % pre-broken
/// bonds (one s0 per offset), or Weibull strengths (one per pair, shape 1.5) with 2 %.
fn rules(per_pair: bool) -> BondRules {
    BondRules {
        heterogeneity: if per_pair { 0.02 } else { 0.05 },
        seed: HeterogeneitySeed {
            base_seed: 7,
            seed_index: 3,
        },
        cuts: vec![Segment {
            a: (0.0, 0.024),
            b: (0.024, 0.024),
        }],
        model: match per_pair {
            true => HeterogeneityModel::Weibull(WeibullStrength {
                shape: 1.5,
                support: StrengthSupport::Bond,
            }),
            false => HeterogeneityModel::Bonds,
        },
        ..homogeneous()
    }
}

/// Displacements and velocities (as bits), the bonds broken, and K, W and D (as bits) after
/// 400 steps on `threads` threads.
fn run(isa: Isa, floop: ForceLoop, per_pair: bool, threads: usize) -> (Vec<u64>, u64, [u64; 3]) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let n = 48;
        let mut sys = plate(n, 3.0, rules(per_pair), pull(n, 2.0e6));
        sys.set_force_loop(floop);
        sys.force_isa(isa);
        sys.run(400).unwrap();
        let mut bits = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let (u, v) = (sys.displacement(i, j), sys.velocity(i, j));
                bits.extend([u.0, u.1, v.0, v.1].map(f64::to_bits));
            }
        }
        let e = sys.energies();
        let energies = [e.kinetic, e.external_work, e.dissipated].map(f64::to_bits);
        (bits, sys.broken_by_load(), energies)
    })
}

// A whole dynamic run through crack growth, on every instruction set of this CPU, 1 and 2
// threads, both force loops, per-offset and per-pair critical stretch: bit-identical to the
// best instruction set's on one thread (the kernels are one scalar loop compiled per
// instruction set; `solver/isa.rs` says why that gives the same bits).
#[test]
fn a_whole_plate_run_is_the_same_on_every_instruction_set() {
    let isas = available();
    assert!(
        isas.len() >= 2,
        "only the portable loop here: nothing to compare"
    );
    for floop in [ForceLoop::Exact, ForceLoop::Fast] {
        for per_pair in [false, true] {
            let reference = run(isas[0], floop, per_pair, 1);
            assert!(
                reference.1 > 0,
                "{floop:?}, per pair {per_pair}: no bond broke"
            );
            for &isa in &isas {
                for threads in [1, 2] {
                    let got = run(isa, floop, per_pair, threads);
                    assert!(
                        got == reference,
                        "{floop:?}, per pair {per_pair}: {} on {threads} threads differs from {} \
                         on 1 ({} vs {} bonds broken)",
                        isa.name(),
                        isas[0].name(),
                        got.1,
                        reference.1
                    );
                }
            }
            println!(
                "{floop:?}, per pair {per_pair}: {} bonds broken; {} on 1 and 2 threads \
                 bit-identical",
                reference.1,
                isas.iter().map(|i| i.name()).collect::<Vec<_>>().join(", ")
            );
        }
    }
}
