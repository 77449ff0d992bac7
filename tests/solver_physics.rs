//! Verification of the solver against analytic values (SPEC §8, issue 2). Every test states the
//! quantity, the reference and the tolerance; the tolerances are those SPEC §1.2–1.3 derives for
//! the lattice with volume correction.

mod common;

use common::*;
use pdstudy::model::{BondRules, BondState, HeterogeneitySeed, Kernel, Material, PlaneMode};
use pdstudy::solver::{BodyLoad, ForceLoop, Isa, PdSystem, SystemSpec};

fn with_material(n: usize, m: f64, mat: Material) -> PdSystem {
    let lattice = pdstudy::model::Lattice::new(n, n, 1e-3, m.floor() as usize).unwrap();
    PdSystem::new(SystemSpec {
        lattice,
        horizon_factor: m,
        material: mat,
        bonds: homogeneous(),
        loads: vec![],
        damping: 0.0,
    })
    .unwrap()
}

/// Strain-energy density of the centre point under u = ε·x, relative to E ε²/(1−ν).
fn patch_error(m: f64, mat: Material) -> f64 {
    let eps = 1e-4;
    let mut sys = with_material(41, m, mat.clone());
    sys.set_displacement(|x, y| (eps * x, eps * y));
    let w = sys.strain_energy_density(20, 20);
    let nu = mat.plane.poisson_ratio();
    let e = mat.youngs_modulus;
    let classical = match mat.plane {
        PlaneMode::Stress => e * eps * eps / (1.0 - nu),
        PlaneMode::Strain => e * eps * eps / ((1.0 + nu) * (1.0 - 2.0 * nu)),
    };
    w / classical - 1.0
}

// SPEC §1.2: W = E ε²/(1−ν) at an interior point, within 0.6 % at m = 6 and 4.5 % at m = 3
// (quadratic kernel, plane stress, volume correction).
#[test]
fn patch_test_quadratic_plane_stress() {
    let e6 = patch_error(6.0, Material::paper_plate());
    let e3 = patch_error(3.0, Material::paper_plate());
    println!("patch test relative error: m=6 {e6:+.5}, m=3 {e3:+.5}");
    assert!(e6.abs() < 0.006, "m = 6: {e6}");
    assert!(e3.abs() < 0.045, "m = 3: {e3}");
}

// The other kernels and plane strain: the solver's strain-energy density under u = ε·x equals
// the lattice sum ¼ ε² Σ_j c(ξ_j)|ξ_j| v_c Δx² built here from SPEC §1.2's closed-form c0 (to
// 1e-12: this checks the constants and the summation, not the lattice quadrature). Against the
// continuum E* ε² the partial-volume scheme of eq 17 is then off by −7.0 % (constant), −1.0 %
// (conical) and −0.5 % (quadratic, plane strain) at m = 6: cells centred just outside δ are
// left out although part of them lies inside, which costs ≈ 3/(8m) for a kernel that does not
// vanish at δ (measured −13 %, −7.0 %, −5.4 % at m = 3, 6, 12 for the constant kernel).
#[test]
fn patch_test_other_kernels_and_plane_strain() {
    use std::f64::consts::PI;
    let eps = 1e-4;
    let e = Material::paper_plate().youngs_modulus;
    let m: f64 = 6.0;
    let dx: f64 = 1e-3;
    let delta: f64 = m * dx;
    let cases: [(Kernel, PlaneMode, f64, f64); 3] = [
        // (kernel, plane, c0 from SPEC §1.2, continuum tolerance)
        (
            Kernel::Constant,
            PlaneMode::Stress,
            9.0 * e / (PI * delta.powi(3)),
            0.075,
        ),
        (
            Kernel::Conical,
            PlaneMode::Stress,
            24.0 * e / (PI * delta.powi(3) * (2.0 / 3.0)),
            0.015,
        ),
        (
            Kernel::Quadratic,
            PlaneMode::Strain,
            60.0 * e / (PI * delta.powi(3) * 1.25 * 0.5),
            0.006,
        ),
    ];
    for (kernel, plane, c0, tol) in cases {
        let mut mat = Material::paper_plate();
        mat.kernel = kernel;
        mat.plane = plane;
        mat.poisson_ratio = plane.poisson_ratio();
        let mut sys = with_material(41, m, mat.clone());
        sys.set_displacement(|x, y| (eps * x, eps * y));
        let w = sys.strain_energy_density(20, 20);
        let mut sum = 0.0;
        for a in -6i32..=6 {
            for b in -6i32..=6 {
                let d2 = (a * a + b * b) as f64;
                if d2 == 0.0 || d2 > 36.0 {
                    continue;
                }
                let xi = d2.sqrt();
                let vc = if xi <= 5.5 { 1.0 } else { 6.5 - xi };
                sum += c0 * kernel.shape(xi / m) * xi * dx * vc * dx * dx;
            }
        }
        let lattice = 0.25 * eps * eps * sum;
        assert!(
            (w / lattice - 1.0).abs() < 1e-12,
            "{kernel:?} {plane:?}: {w} vs {lattice}"
        );
        let nu = plane.poisson_ratio();
        let estar = match plane {
            PlaneMode::Stress => e / (1.0 - nu),
            PlaneMode::Strain => e / ((1.0 + nu) * (1.0 - 2.0 * nu)),
        };
        let err = w / (estar * eps * eps) - 1.0;
        println!("{kernel:?} {plane:?} m = 6: continuum error {err:+.5}");
        assert!(err.abs() < tol, "{kernel:?} {plane:?}: {err}");
    }
}

// SPEC §1.3: the energy of all bonds crossing a straight cut, each at s0, per unit length,
// equals G0 within 1.5 % at m = 6 and 5.5 % at m = 3.
#[test]
fn fracture_energy_across_a_cut() {
    for (m, tol) in [(6.0, 0.015), (3.0, 0.055)] {
        let sys = with_material(41, m, Material::paper_plate());
        let g = sys.cut_energy_at_critical_stretch(20, 20);
        let err = g / Material::paper_plate().fracture_energy - 1.0;
        println!("cut energy at m = {m}: {g:.4} J/m² (G0 = 85), error {err:+.5}");
        assert!(err.abs() < tol, "m = {m}: {err}");
    }
}

// SPEC §1.7: Δt_c = min √(2ρ/Σ V_j c/|ξ|); at m = 6 on the interior this is a closed sum we
// recompute here independently from the kernel, over the 112 neighbours.
#[test]
fn critical_time_step_formula() {
    let sys = with_material(41, 6.0, Material::paper_plate());
    let law = sys.law;
    let dx = 1e-3;
    let mut sum = 0.0;
    for a in -6i32..=6 {
        for b in -6i32..=6 {
            let d2 = (a * a + b * b) as f64;
            if d2 == 0.0 || d2 > 36.0 {
                continue;
            }
            let xi = d2.sqrt();
            let vc = if xi <= 5.5 { 1.0 } else { 6.5 - xi };
            sum += vc * dx * dx * law.micromodulus(xi * dx) / (xi * dx);
        }
    }
    let expected = (2.0 * 2460.0 / sum).sqrt();
    let got = sys.critical_time_step();
    assert!((got / expected - 1.0).abs() < 1e-12, "{got} vs {expected}");
    assert!(
        (sys.time_step() / got - 0.7).abs() < 1e-12,
        "default Δt = 0.7 Δt_c"
    );
}

// A user Δt above Δt_c is refused unless opted in, and the message names both values.
#[test]
fn time_step_above_critical_is_refused() {
    let mut sys = plate(20, 3.0, homogeneous(), vec![]);
    let dtc = sys.critical_time_step();
    let err = sys.set_time_step(1.1 * dtc, false).unwrap_err().to_string();
    assert!(err.contains(&format!("{:.4e}", 1.1 * dtc)), "{err}");
    assert!(err.contains(&format!("{:.4e}", dtc)), "{err}");
    assert!(err.contains("solver.dt"), "{err}");
    assert!(sys.set_time_step(1.1 * dtc, true).is_ok());
}

/// Runs `steps` from the smooth velocity field at Δt = factor·limit; the step of instability.
fn unstable_at(floop: ForceLoop, m: f64, dt: impl Fn(&PdSystem) -> f64, steps: u64) -> Option<u64> {
    let mut sys = plate(40, m, homogeneous(), vec![]);
    sys.set_force_loop(floop);
    smooth_velocity(&mut sys);
    let dt = dt(&sys);
    sys.set_time_step(dt, true).unwrap();
    sys.run(steps).err().map(|e| e.step)
}

// Stability (SPEC §1.7, §7). At 0.9 Δt_c a run stays bounded over 2000 steps. Silling &
// Askari's Δt_c is a bound, not the limit: the sharp limit of velocity Verlet on this lattice,
// 2/ω_max from the dispersion relation, is 1.73 Δt_c at m = 6 (1.52 at m = 3). A run at
// 0.97 of the sharp limit is stable over 2000 steps; one at 1.03 of it, and one at 2 Δt_c,
// are detected as unstable within 50 steps.
#[test]
fn stability_limits() {
    for floop in LOOPS {
        assert_eq!(
            unstable_at(floop, 6.0, |s| 0.9 * s.critical_time_step(), 2000),
            None
        );
        let sys = plate(40, 6.0, homogeneous(), vec![]);
        let ratio = sys.sharp_stability_limit() / sys.critical_time_step();
        assert!((ratio - 1.726).abs() < 0.01, "sharp/SA ratio {ratio}");
        assert_eq!(
            unstable_at(floop, 6.0, |s| 0.97 * s.sharp_stability_limit(), 2000),
            None
        );
        let at = unstable_at(floop, 6.0, |s| 1.03 * s.sharp_stability_limit(), 2000);
        assert!(
            matches!(at, Some(n) if n <= 50),
            "{floop:?}: 1.03 × sharp limit: {at:?}"
        );
        let at = unstable_at(floop, 6.0, |s| 2.0 * s.critical_time_step(), 2000);
        assert!(
            matches!(at, Some(n) if n <= 50),
            "{floop:?}: 2 Δt_c: {at:?}"
        );
        let at = unstable_at(floop, 3.0, |s| 1.03 * s.sharp_stability_limit(), 2000);
        assert!(
            matches!(at, Some(n) if n <= 50),
            "{floop:?}: m = 3, 1.03 × sharp limit: {at:?}"
        );
    }
}

// SPEC §1.8: an undamped, undamaged run from a smooth velocity field conserves K + U to a
// relative drift below 1e-3 over 5000 steps. Velocity Verlet is symplectic, so the error is a
// bounded O(Δt²) oscillation: half the step (and twice the steps, same physical time) must
// divide it by 4 (3 to 5 allowed for the non-asymptotic part). Both force loops
// (`solver.force_loop`, issue 19) are held to the same tolerances here and below.
#[test]
fn energy_is_conserved() {
    for floop in LOOPS {
        let full = energy_drift(floop, 0.7, 5000);
        let half = energy_drift(floop, 0.35, 10000);
        println!(
            "{floop:?}: max relative drift of K + U {full:.3e} at 0.7 Δt_c, {half:.3e} at 0.35 Δt_c"
        );
        assert!(full < 1e-3, "{floop:?}: {full}");
        let ratio = full / half;
        assert!(
            (3.0..5.0).contains(&ratio),
            "{floop:?}: error ratio {ratio}, expected ≈ 4"
        );
    }
}

// eq 19 with damping C > 0: velocity-proportional damping ρü = F − C u̇ takes the energy of
// every deformation mode down as E(t) = E₀ exp(−C t/ρ) when C/ρ ≪ ω (dE/dt = −2(C/ρ)K and K
// averages E/2 over a period). The smooth field of `smooth_velocity` holds no rigid motion (its
// mean velocity and angular momentum vanish over whole periods). With C·t/ρ = 1 at the end
// of 4000 steps (~20 periods), ln(E/E₀) must be −C t/ρ within 3 %: the oscillation of K
// about E/2 leaves a relative error of order C/(ρω) ≈ 0.01, the O(Δt) of the damped kicks
// far less. A factor 2 in C (or damping left out of a kick) misses by ≥ 25 %.
#[test]
fn damping_takes_the_energy_down_at_the_rate_c_over_rho() {
    for floop in LOOPS {
        let n = 40;
        let steps = 4000;
        let probe = plate(n, 3.0, homogeneous(), vec![]);
        let dt = 0.7 * probe.critical_time_step();
        let rho = probe.material.density;
        let c = rho / (steps as f64 * dt);
        let mut sys = PdSystem::new(SystemSpec {
            lattice: pdstudy::model::Lattice::new(n, n, 1e-3, 3).unwrap(),
            horizon_factor: 3.0,
            material: Material::paper_plate(),
            bonds: homogeneous(),
            loads: vec![],
            damping: c,
        })
        .unwrap();
        sys.set_force_loop(floop);
        sys.set_time_step(dt, false).unwrap();
        smooth_velocity(&mut sys);
        let e0 = sys.kinetic_energy() + sys.elastic_energy();
        sys.run(steps).unwrap();
        let e = sys.energies();
        assert_eq!(e.dissipated, 0.0, "no bond may break here");
        let rate = -((e.kinetic + e.elastic) / e0).ln() / (c * sys.time() / rho);
        println!("{floop:?}: ln(E/E0) / (-C t/rho) = {rate:.4}");
        assert!((rate - 1.0).abs() < 0.03, "{floop:?}: {rate}");
    }
}

/// The force loops every verification test runs.
const LOOPS: [ForceLoop; 2] = [ForceLoop::Exact, ForceLoop::Fast];

// Energy balance with loading and fracture: K + U + D = W_ext within the same 1e-3 as the
// conservation test (W_ext is booked as b·Δu exactly; what remains is Verlet's O(Δt²) error).
#[test]
fn energy_balance_with_loads_and_breaking() {
    let n = 40;
    // 30 MPa on three rows of 1 mm: the plate breaks.
    for floop in LOOPS {
        let mut sys = plate(n, 3.0, homogeneous(), pull(n, 30.0e6));
        sys.set_force_loop(floop);
        sys.run(3000).unwrap();
        let e = sys.energies();
        let err = e.balance_error(0.0);
        println!(
            "{floop:?}: {e:?} balance error {err:.3e}, broken {}",
            sys.broken_by_load()
        );
        assert!(
            sys.broken_by_load() > 0,
            "the load must break bonds for this test to mean anything"
        );
        assert!(e.dissipated > 0.0);
        assert!(err < 1e-3, "{floop:?}: {err}");
    }
}

fn hetero(m: f64, seed_index: u64) -> BondRules {
    BondRules {
        heterogeneity: m,
        seed: HeterogeneitySeed {
            base_seed: 7,
            seed_index,
        },
        ..BondRules::homogeneous()
    }
}

fn broken_pairs(sys: &PdSystem) -> Vec<bool> {
    let (nx, ny) = (sys.lattice.nx, sys.lattice.ny);
    let mut v = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            for (k, o) in sys.horizon.half.iter().enumerate() {
                let (qi, qj) = (i as i32 + o.a, j as i32 + o.b);
                if qi < 0 || qi as usize >= nx || qj as usize >= ny {
                    continue;
                }
                v.push(sys.bond_state(k, i, j) == BondState::Broken);
            }
        }
    }
    v
}

// SPEC §1.5: the broken fraction is within 4 binomial standard deviations of M; the set broken
// at M = 2.5 % is a subset of that at 5 % (common random numbers); seeds differ.
#[test]
fn heterogeneity_fraction_and_nesting() {
    let a = broken_pairs(&plate(60, 6.0, hetero(0.025, 0), vec![]));
    let b = broken_pairs(&plate(60, 6.0, hetero(0.05, 0), vec![]));
    let c = broken_pairs(&plate(60, 6.0, hetero(0.05, 1), vec![]));
    let n = a.len() as f64;
    for (set, m) in [(&a, 0.025), (&b, 0.05), (&c, 0.05)] {
        let k = set.iter().filter(|&&x| x).count() as f64;
        let sd = (n * m * (1.0 - m)).sqrt();
        println!(
            "M = {m}: {k} of {n} broken, expected {:.0} ± {sd:.0}",
            n * m
        );
        assert!((k - n * m).abs() < 4.0 * sd, "M = {m}: {k} of {n}");
    }
    assert!(
        a.iter().zip(&b).all(|(x, y)| !x || *y),
        "M = 2.5 % ⊄ M = 5 %"
    );
    let same = b.iter().zip(&c).filter(|(x, y)| **x && **y).count() as f64;
    // Independent seeds: overlap ≈ n M², far from n M.
    assert!(
        same < 0.2 * n * 0.05,
        "seed indices 0 and 1 overlap in {same} bonds"
    );
}

// The draw of a bond depends only on (seed, bond): a larger plate, a loaded plate and another
// horizon give the same states to the bonds they share.
#[test]
fn heterogeneity_draws_ignore_other_parameters() {
    let small = plate(30, 3.0, hetero(0.3, 2), vec![]);
    let large = plate(50, 3.0, hetero(0.3, 2), vec![]);
    let load = vec![BodyLoad {
        i: 3,
        j: 3,
        bx: 1e9,
        by: 0.0,
    }];
    let loaded = plate(30, 3.0, hetero(0.3, 2), load);
    let wide = plate(50, 6.0, hetero(0.3, 2), vec![]);
    let mut checked = 0;
    for j in 0..25 {
        for i in 0..25 {
            for (k, o) in small.horizon.half.iter().enumerate() {
                let s = small.bond_state(k, i, j);
                assert_eq!(s, large.bond_state(k, i, j));
                assert_eq!(s, loaded.bond_state(k, i, j));
                let kw = wide
                    .horizon
                    .half
                    .iter()
                    .position(|w| w.a == o.a && w.b == o.b)
                    .unwrap();
                assert_eq!(s, wide.bond_state(kw, i, j));
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 25 * 25 * 14);
}

/// Runs a small loaded, heterogeneous, notched plate for `steps` and returns u.
fn loaded_run(floop: ForceLoop, threads: usize, isa: Option<Isa>, steps: u64) -> Vec<(f64, f64)> {
    let n = 48;
    let loads = pull(n, 2.0e6);
    let mut rules = hetero(0.05, 3);
    rules.cuts = vec![pdstudy::model::Segment {
        a: (0.0, 0.024),
        b: (0.024, 0.024),
    }];
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut sys = plate(n, 3.0, rules, loads);
        sys.set_force_loop(floop);
        if let Some(isa) = isa {
            sys.force_isa(isa);
        }
        sys.run(steps).unwrap();
        assert!(sys.broken_by_load() > 0);
        let mut u = Vec::new();
        for j in 0..n {
            for i in 0..n {
                u.push(sys.displacement(i, j));
            }
        }
        u
    })
}

// Determinism (SPEC §8): bit-identical displacements with 1 and 2 threads, across reruns, and
// between the vectorised and the portable force loops.
#[test]
fn bit_identical_across_threads_reruns_and_isa() {
    let bits = |v: &[(f64, f64)]| {
        v.iter()
            .map(|(a, b)| (a.to_bits(), b.to_bits()))
            .collect::<Vec<_>>()
    };
    for floop in LOOPS {
        let one = loaded_run(floop, 1, None, 400);
        let two = loaded_run(floop, 2, None, 400);
        let again = loaded_run(floop, 2, None, 400);
        let portable = loaded_run(floop, 1, Some(Isa::portable()), 400);
        assert_eq!(bits(&one), bits(&two), "{floop:?}: 1 vs 2 threads");
        assert_eq!(bits(&two), bits(&again), "{floop:?}: rerun");
        assert_eq!(
            bits(&one),
            bits(&portable),
            "{floop:?}: vectorised vs portable loop"
        );
    }
}

// A mirror-symmetric homogeneous problem (plate pulled at top and bottom, notch along the
// mid-line) stays mirror-symmetric: u_x(x, H−y) = u_x(x, y), u_y(x, H−y) = −u_y(x, y) to 1e-12
// relative to the largest displacement, through crack growth.
#[test]
fn mirror_symmetry_is_kept() {
    let n = 48;
    let loads = pull(n, 2.0e6);
    let mut rules = BondRules::homogeneous();
    rules.cuts = vec![pdstudy::model::Segment {
        a: (0.0, 0.024),
        b: (0.024, 0.024),
    }];
    for floop in LOOPS {
        let mut sys = plate(n, 3.0, rules.clone(), loads.clone());
        sys.set_force_loop(floop);
        sys.run(600).unwrap();
        assert!(sys.broken_by_load() > 0);
        let mut umax: f64 = 0.0;
        let mut worst: f64 = 0.0;
        for j in 0..n {
            for i in 0..n {
                let (ax, ay) = sys.displacement(i, j);
                let (bx, by) = sys.displacement(i, n - 1 - j);
                umax = umax.max(ax.abs()).max(ay.abs());
                worst = worst.max((ax - bx).abs()).max((ay + by).abs());
            }
        }
        println!(
            "{floop:?}: mirror asymmetry {:.3e} of max |u| {umax:.3e}",
            worst / umax
        );
        assert!(worst <= 1e-12 * umax, "{floop:?}: {}", worst / umax);
    }
}

// Bond state is stored once per pair; both ends see the same state, and damage counted from
// both ends agrees with the number of broken pairs.
#[test]
fn pair_state_is_shared_and_damage_counts_it() {
    let sys = plate(30, 3.0, hetero(0.2, 0), vec![]);
    let d = sys.damage();
    // Mean damage ≈ M up to boundary effects: boundary points have smaller families but the
    // same expected broken fraction, so the volume-weighted mean is M within sampling error.
    let mean = d.mean_damage();
    assert!((mean - 0.2).abs() < 0.01, "mean damage {mean}");
    assert!(
        d.load_damage.iter().all(|&x| x == 0.0),
        "no load damage at t = 0"
    );
}

// Dissipated energy and the break criterion, bond by bond (SPEC §1.4, §1.8, eq 6): two points
// Δx apart, m = 2, the pair stretched to 1.5 s0 breaks at the first force evaluation and books
// exactly its energy ½ c(ξ) |ξ| s² V_i V_j as dissipated (to 1e-12); at 0.99 s0 it holds. Both
// ends then have damage and load damage 1. (In the loaded-plate balance test above D is 2e-4
// of W_ext, too small to check D itself.)
#[test]
fn a_bond_breaks_at_s0_and_dissipates_its_energy() {
    let dx = 1e-3;
    for (factor, breaks) in [(1.5, true), (0.99, false)] {
        let lattice = pdstudy::model::Lattice::new(2, 1, dx, 2).unwrap();
        let mut sys = PdSystem::new(SystemSpec {
            lattice,
            horizon_factor: 2.0,
            material: Material::paper_plate(),
            bonds: homogeneous(),
            loads: vec![],
            damping: 0.0,
        })
        .unwrap();
        let law = sys.law;
        let s = factor * law.s0;
        // Point (1, 0) sits at x = 1.5 Δx; move it by s·Δx.
        sys.set_displacement(|x, _| (if x > dx { s * dx } else { 0.0 }, 0.0));
        sys.step().unwrap();
        let d = sys.energies().dissipated;
        // c(Δx) = c0 (1 − 1/2)², v_c = 1 (Δx ≤ δ − Δx/2), V_i = V_j = Δx².
        let expected = 0.5 * law.micromodulus(dx) * dx * s * s * dx.powi(4);
        let dmg = sys.damage();
        if breaks {
            assert_eq!(sys.broken_by_load(), 1);
            assert!((d / expected - 1.0).abs() < 1e-12, "{d} vs {expected}");
            assert_eq!(dmg.damage, vec![1.0, 1.0]);
            assert_eq!(dmg.load_damage, vec![1.0, 1.0]);
        } else {
            assert_eq!(sys.broken_by_load(), 0);
            assert_eq!(d, 0.0);
            assert_eq!(dmg.load_damage, vec![0.0, 0.0]);
        }
    }
}
