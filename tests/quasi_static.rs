//! The quasi-static driver (issue 15, SPEC §1.7 revision 2) on a half-size beam: the paper's
//! beam scaled by ½ (0.3 m × 0.05 m, span 0.25 m, notch 20 mm × 4 mm) at Δx = 2 mm, m = 6
//! (150 × 25 points): the same lattice spacing and horizon as the judged Δx = 2 mm run, a
//! quarter of its points. Loaded by 2 µm increments of the load patch. The bonds across the
//! notch slot are kept (`scene.cut_slot_bonds = false`): the bond set of the measurements of
//! issue 15 that the numbers below quote.

use pdstudy::model::HeterogeneitySeed;
use pdstudy::scene::beam::{Beam, ThreePointBending, build};
use pdstudy::scene::{Params, RunOutcome, RunRequest, Scene};
use pdstudy::solver::Isa;
use pdstudy::solver::adr::Relaxation;
use pdstudy::solver::explicit::{Ramp, RampStop};
use pdstudy::solver::quasi_static::{
    Control, Event, QsError, QuasiStatic, Run, Schedule, Settings,
};
use pdstudy::solver::{ForceLoop, PdSystem};

const DX: f64 = 2e-3;

fn small_params(heterogeneity: f64) -> Params {
    let mut p = ThreePointBending.defaults();
    for (k, v) in [
        ("scene.spacing", "2e-3"),
        ("scene.length", "0.3"),
        ("scene.height", "0.05"),
        ("scene.span", "0.25"),
        ("scene.notch_length", "0.02"),
        ("scene.cut_slot_bonds", "false"),
    ] {
        p.set_text(k, v).unwrap();
    }
    p.set_text("heterogeneity", &heterogeneity.to_string())
        .unwrap();
    p
}

/// A run of `params` with seed index 0 of `base_seed`, no snapshots, no deadline.
fn request(params: &Params, base_seed: u64) -> RunRequest<'_> {
    RunRequest {
        params,
        seed: HeterogeneitySeed {
            base_seed,
            seed_index: 0,
        },
        snapshots: vec![],
        deadline: None,
        observer: None,
    }
}

fn small_beam(heterogeneity: f64) -> Beam {
    let p = small_params(heterogeneity);
    build(&request(&p, 7)).unwrap()
}

fn schedule(max: f64) -> Schedule {
    Schedule {
        step: 2e-6,
        max_displacement: max,
        stop_force_fraction: 0.0,
        direction: (0.0, -1.0),
    }
}

/// Runs `settings` on a fresh beam until `after` increments past the first force drop of more
/// than 10 % (the unstable growth after the peak), or `max` metres.
fn run_past_peak(beam: &mut Beam, settings: Settings, after: u64, max: f64) -> Run {
    let qs = QuasiStatic::new(&beam.system, &beam.fixed, beam.load_points, settings).unwrap();
    let (mut peak, mut dropped) = (0.0f64, None);
    qs.run(&mut beam.system, &schedule(max), |_, inc| {
        peak = peak.max(inc.force);
        if dropped.is_none() && inc.force < 0.9 * peak {
            dropped = Some(inc.index);
        }
        match dropped {
            Some(n) if inc.index >= n + after => Control::Stop("past the peak".into()),
            _ => Control::Continue,
        }
    })
    .unwrap()
}

fn bond_states(sys: &PdSystem) -> Vec<u8> {
    let l = &sys.lattice;
    let mut v = Vec::new();
    for k in 0..sys.horizon.half.len() {
        for j in 0..l.ny {
            for i in 0..l.nx {
                v.push(sys.bond_state(k, i, j) as u8);
            }
        }
    }
    v
}

// Equilibrium of one linear elastic increment (d = 2 µm, no bond near s0) against an
// independent, accurately relaxed reference: the ADR driver at ‖F_free‖₂ ≤ 1e-10 ‖R‖₂ from zero.
// The driver's criterion ‖r_free‖₁ ≤ tol |F_load| bounds the relative force error by tol
// (solver::quasi_static::newton), so at tol = 1e-3 the force must agree to 1e-3.
#[test]
fn a_linear_increment_matches_an_accurately_relaxed_reference() {
    let mut a = small_beam(0.0);
    let mut b = small_beam(0.0);
    let run = {
        let qs = QuasiStatic::new(&a.system, &a.fixed, a.load_points, Settings::new(DX)).unwrap();
        qs.run(&mut a.system, &schedule(2e-6), |_, _| Control::Continue)
            .unwrap()
    };
    let f = run.increments[0].force;
    let lp = b.load_points;
    let mut relax = Relaxation::new(&b.system, &b.fixed);
    relax.prescribe(
        &mut b.system,
        |k| (k < lp).then_some(0.0),
        |k| Some(if k < lp { -2e-6 } else { 0.0 }),
    );
    let r = relax.relax(&mut b.system, 1e-10, 2_000_000);
    assert!(r.converged, "{r:?}");
    let f_ref = relax.force_y(&b.system, |k| k < lp) * DX * DX * DX;
    println!(
        "force {f} N, reference {f_ref} N ({} ADR iterations), {} force evaluations",
        r.iterations, run.force_evaluations
    );
    assert!((f / f_ref - 1.0).abs() < 1e-3, "{f} vs {f_ref}");
    // No bond broke: the increment is linear elastic.
    assert_eq!(a.system.broken_by_load(), 0);
}

// SPEC §1.7 revision 2: the peak load changes by less than 0.5 % when the tolerance is
// tightened tenfold (1e-3 → 1e-4); so does the force right after the unstable growth that
// follows the peak (which tests where the crack arrests, not only the elastic branch).
#[test]
fn the_peak_changes_less_than_half_a_percent_when_the_tolerance_is_tightened_tenfold() {
    let run = |tol: f64| {
        let mut s = Settings::new(DX);
        s.tolerance = tol;
        run_past_peak(&mut small_beam(0.0), s, 2, 1e-3)
    };
    let (loose, tight) = (run(1e-3), run(1e-4));
    let (p1, p2) = (loose.peak.unwrap().0, tight.peak.unwrap().0);
    println!("peak {p1} N at 1e-3, {p2} N at 1e-4");
    assert!((p1 / p2 - 1.0).abs() < 5e-3, "{p1} vs {p2}");
    let n = loose.increments.len().min(tight.increments.len());
    assert!(n > 3);
    for (a, b) in loose.increments[..n].iter().zip(&tight.increments[..n]) {
        assert!((a.force / b.force - 1.0).abs() < 5e-3, "{a:?}\n{b:?}");
    }
}

// Bonds break only at converged states: every equilibrium met the tolerance (no Unconverged
// event), and the broken-bond set after the peak is the same whether each increment starts
// from the extrapolated equilibria or from the last equilibrium unchanged (a starting guess
// 2 µm off at the load patch): the crack path does not depend on the starting guess.
#[test]
fn bonds_break_at_equilibrium_and_the_crack_does_not_depend_on_the_start() {
    let run = |extrapolate: bool| {
        let mut beam = small_beam(0.0);
        let mut s = Settings::new(DX);
        s.extrapolate = extrapolate;
        let r = run_past_peak(&mut beam, s, 6, 1e-3);
        (r, bond_states(&beam.system), beam.system.broken_by_load())
    };
    let ((ra, sa, na), (rb, sb, nb)) = (run(true), run(false));
    println!(
        "broken {na} and {nb}; {} and {} force evaluations",
        ra.force_evaluations, rb.force_evaluations
    );
    assert!(na > 100, "the crack grew: {na} bonds");
    assert_eq!(na, nb);
    assert!(sa == sb, "the broken-bond sets differ");
    for inc in ra.increments.iter().chain(&rb.increments) {
        assert!(inc.residual <= 1e-3, "{inc:?}");
        assert!(
            !inc.events
                .iter()
                .any(|e| matches!(e, Event::Unconverged { .. })),
            "{inc:?}"
        );
    }
    // The extrapolated start saves work.
    assert!(ra.force_evaluations < rb.force_evaluations);
}

// Fewer force evaluations than the ADR driver (tolerance 1e-3, extrapolating while the force
// rises), both from the first increment through the peak to complete fracture (the scene's
// stop: the crack reaches the region under the load patch), on the same bond set; and the same
// first peak to 2 % (ADR at 1e-3 is itself 1.5 % low on the Δx = 2 mm beam). ADR's iterations
// per increment grow with L/δ (a disturbance must diffuse across the beam), the driver's barely
// (the coarse space carries the long waves): on this half beam (L/δ = 25) the ratio is ≥ 5
// (measured 5.6), on the paper beam at Δx = 2 mm (L/δ = 50) it is 11.2 (109 676 / 9 774, see
// the report of issue 15), so the half beam must show at least 5.
#[test]
fn fewer_force_evaluations_than_adr_to_complete_fracture() {
    // The scene run: its driver, its stop rule, its cost (`steps` = force evaluations).
    let go = |method: &str| -> RunOutcome {
        let mut p = small_params(0.0);
        p.set_text("solver.method", method).unwrap();
        ThreePointBending.run(request(&p, 7)).unwrap()
    };
    let (newton, adr) = (go("newton"), go("adr"));
    // The first peak: the largest force before the first drop by 10 % (after it the cracked beam
    // re-stiffens as an arch under the load patch's no-fail zone).
    let first_peak = |o: &RunOutcome| {
        let mut peak = 0.0f64;
        for (_, f) in &o.curve {
            if *f < 0.9 * peak {
                break;
            }
            peak = peak.max(*f);
        }
        peak
    };
    let (pn, pa) = (first_peak(&newton), first_peak(&adr));
    // Every equilibrium of these runs converges, so the reported peak is the curve's largest
    // force and its displacement, under both drivers.
    for o in [&newton, &adr] {
        let top = o
            .curve
            .iter()
            .copied()
            .fold((0.0, f64::MIN), |m, p| if p.1 > m.1 { p } else { m });
        assert_eq!(
            (o.displacement_at_peak, o.peak_load),
            (Some(top.0), Some(top.1))
        );
    }
    println!(
        "Newton: {} increments, {} force evaluations, peak {pn} N ({}); ADR: {} increments, {} \
         iterations, peak {pa} N ({})",
        newton.increments,
        newton.steps,
        newton.stop_reason,
        adr.increments,
        adr.steps,
        adr.stop_reason
    );
    assert_eq!(newton.stop_reason, "crack reached the boundary");
    assert_eq!(adr.stop_reason, "crack reached the boundary");
    assert!(
        5 * newton.steps <= adr.steps,
        "{} vs {}",
        newton.steps,
        adr.steps
    );
    assert!((pn / pa - 1.0).abs() < 0.02, "{pn} vs {pa}");
    // The balance error is the balance only: ADR cannot tell its damping from its error (NaN,
    // null in the tables); Newton measures the energy released between equilibria apart.
    assert!(adr.energy_error.is_nan());
    assert!(newton.energy_error < 1e-3, "{}", newton.energy_error);
    assert!(newton.damped_energy.is_some_and(|d| d > 0.0));
}

// The force–displacement curve rises monotonically to the peak, with pre-broken bonds too
// (M = 5 %, seed 7), where the ADR driver jitters.
#[test]
fn the_curve_rises_monotonically_to_the_peak() {
    for m in [0.0, 0.05] {
        let r = run_past_peak(&mut small_beam(m), Settings::new(DX), 1, 1e-3);
        let (peak, d_peak) = r.peak.unwrap();
        let rising: Vec<f64> = r
            .increments
            .iter()
            .take_while(|i| i.displacement <= d_peak)
            .map(|i| i.force)
            .collect();
        assert!(rising.len() > 10, "M = {m}: {}", rising.len());
        for w in rising.windows(2) {
            assert!(w[1] > w[0], "M = {m}: {} then {}", w[0], w[1]);
        }
        println!("M = {m}: peak {peak} N at {d_peak} m");
    }
}

// Determinism: the same numbers, bit for bit, on 1 and 2 threads.
#[test]
fn the_same_numbers_on_one_and_two_threads() {
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| run_past_peak(&mut small_beam(0.05), Settings::new(DX), 1, 1e-3))
    };
    let (a, b) = (on(1), on(2));
    assert_eq!(a, b);
}

// The fast arithmetic (`solver.force_loop = "fast"`, issue 19) in the driver's sweeps: each
// equilibrium meets ‖r_free‖₁ ≤ tol |F_load| under either arithmetic, so the two forces are
// each within tol = 1e-3 of the exact equilibrium's and within 2e-3 of each other, up to and
// past the peak (0.5 % asserted, the tolerance test's bound); the same crack; 1 and 2 threads
// give the same numbers with the fast arithmetic too.
#[test]
fn the_fast_arithmetic_gives_the_same_beam() {
    let on = |threads: usize, floop: ForceLoop| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                let mut beam = small_beam(0.05);
                beam.system.set_force_loop(floop);
                let run = run_past_peak(&mut beam, Settings::new(DX), 1, 1e-3);
                (run, bond_states(&beam.system))
            })
    };
    let (exact, exact_bonds) = on(2, ForceLoop::Exact);
    let (fast, fast_bonds) = on(2, ForceLoop::Fast);
    let (fast1, _) = on(1, ForceLoop::Fast);
    assert_eq!(fast, fast1, "fast arithmetic, 1 vs 2 threads");
    let (p1, p2) = (exact.peak.unwrap().0, fast.peak.unwrap().0);
    println!("peak {p1} N exact, {p2} N fast");
    assert!((p1 / p2 - 1.0).abs() < 5e-3, "{p1} vs {p2}");
    let n = exact.increments.len().min(fast.increments.len());
    assert!(n > 3);
    for (a, b) in exact.increments[..n].iter().zip(&fast.increments[..n]) {
        assert!((a.force / b.force - 1.0).abs() < 5e-3, "{a:?}\n{b:?}");
    }
    let differ = exact_bonds
        .iter()
        .zip(&fast_bonds)
        .filter(|(a, b)| a != b)
        .count();
    println!("bond states that differ: {differ} of {}", exact_bonds.len());
    assert_eq!(differ, 0, "the same crack");
}

// Energy: the work ∫F dd of the elastic segments equals U + D + the damped energy (what left
// at fixed displacement when the crack ran), to the force accuracy (tol = 1e-3 bounds the
// force, hence the work, relatively); the damped energy is zero before any bond broke and
// positive after the unstable growth, and is not part of the balance error.
#[test]
fn the_energy_balance_closes_with_the_damped_energy_apart() {
    let r = run_past_peak(&mut small_beam(0.0), Settings::new(DX), 2, 1e-3);
    let last = r.increments.last().unwrap();
    for inc in &r.increments {
        assert!(inc.balance_error().unwrap() < 1e-3, "{inc:?}");
        if inc.dissipated_energy == 0.0 {
            assert_eq!(inc.damped_energy, 0.0);
        }
    }
    assert!(last.damped_energy > 0.0 && last.dissipated_energy > 0.0);
    assert!(r.increments.iter().any(|i| {
        i.events
            .iter()
            .any(|e| matches!(e, Event::UnstableGrowth { .. }))
    }));
    println!(
        "W {:.4e} J, U {:.4e}, D {:.4e}, damped {:.4e}, balance error {:.2e}",
        last.external_work,
        last.elastic_energy,
        last.dissipated_energy,
        last.damped_energy,
        last.balance_error().unwrap()
    );
}

// Bad input is an error, never a panic.
#[test]
fn bad_input_is_refused() {
    let b = small_beam(0.0);
    let mut s = Settings::new(DX);
    s.tolerance = 0.0;
    assert!(matches!(
        QuasiStatic::new(&b.system, &b.fixed, b.load_points, s),
        Err(QsError::Invalid { .. })
    ));
    let s = Settings::new(f64::NAN);
    assert!(QuasiStatic::new(&b.system, &b.fixed, b.load_points, s).is_err());
    assert_eq!(
        QuasiStatic::new(&b.system, &b.fixed, 0, Settings::new(DX)).err(),
        Some(QsError::NoLoadPoints)
    );
    let mut far = b.fixed.clone();
    far[0].i = 10_000;
    assert!(matches!(
        QuasiStatic::new(&b.system, &far, b.load_points, Settings::new(DX)),
        Err(QsError::BadPoint { .. })
    ));
    let mut b = small_beam(0.0);
    let qs = QuasiStatic::new(&b.system, &b.fixed, b.load_points, Settings::new(DX)).unwrap();
    let mut bad = schedule(1e-3);
    bad.direction = (0.0, -2.0);
    assert!(
        qs.run(&mut b.system, &bad, |_, _| Control::Continue)
            .is_err()
    );
    bad = schedule(f64::INFINITY);
    assert!(
        qs.run(&mut b.system, &bad, |_, _| Control::Continue)
            .is_err()
    );
}

// The explicit driver: a ramp slow against the beam's first bending period T₁ follows the
// static response. The half beam (span 0.25 m, H = 0.05 m) has T₁ ≈ 2π/((π/l)² √(EH²/(12ρ)))
// ≈ 1.6 ms (Euler–Bernoulli, simply supported). A ramp of duration t_r = 10 T₁ leaves an
// oscillation about the static response of relative amplitude ≤ T₁/(π t_r) ≈ 3 % for a single
// mode (measured here: up to 7.8 %: the deep beam's shear and the patch indentation lengthen
// T₁ and add modes); averaged over the last T₁ of the ramp the secant stiffness F/d must equal
// the static one within 2 % (what is left of an 8 % oscillation averaged over a window of about
// one period; measured 0.2 %).
#[test]
fn a_slow_explicit_ramp_follows_the_static_force() {
    let d = 10e-6;
    let qs_force = {
        let mut b = small_beam(0.0);
        let qs = QuasiStatic::new(&b.system, &b.fixed, b.load_points, Settings::new(DX)).unwrap();
        let mut s = schedule(d);
        s.step = d;
        qs.run(&mut b.system, &s, |_, _| Control::Continue)
            .unwrap()
            .increments[0]
            .force
    };
    let (e, rho, l, h) = (7.2e9f64, 2483.0f64, 0.25f64, 0.05f64);
    let t1 = 2.0 * std::f64::consts::PI
        / ((std::f64::consts::PI / l).powi(2) * (e * h * h / (12.0 * rho)).sqrt());
    let mut b = small_beam(0.0);
    let ramp = Ramp {
        velocity: d / (10.0 * t1),
        direction: (0.0, -1.0),
        max_displacement: d,
        stop_force_fraction: 0.0,
        sample_every: 1,
        thickness: DX,
    };
    let (fixed, lp) = (b.fixed.clone(), b.load_points);
    let run = b
        .system
        .run_ramp(&fixed, lp, &ramp, |_, _| Control::Continue)
        .unwrap();
    assert_eq!(run.stop, RampStop::MaxDisplacement);
    let t_end = run.samples.last().unwrap().time;
    let window: Vec<f64> = run
        .samples
        .iter()
        .filter(|s| s.time >= t_end - t1)
        .map(|s| s.force / s.displacement)
        .collect();
    let k_static = qs_force / d;
    let k_mean = window.iter().sum::<f64>() / window.len() as f64;
    let k_spread = window
        .iter()
        .fold(0.0f64, |m, k| m.max((k / k_static - 1.0).abs()));
    println!(
        "T1 {t1:.3e} s, {} steps: secant over the last T1 {k_mean:.4e} N/m (largest deviation \
         {k_spread:.3}), quasi-static {k_static:.4e} N/m",
        run.steps
    );
    assert!(
        (k_mean / k_static - 1.0).abs() < 0.02,
        "{k_mean} vs {k_static}"
    );
    assert_eq!(b.system.broken_by_load(), 0);
}

// An equilibrium that cannot converge within its limits (here 3 PCG iterations from rest) is
// retried with the step halved down to the smallest step, then kept and marked unconverged;
// no bond breaks from an unconverged state, and nothing panics.
#[test]
fn an_unconverged_increment_is_cut_then_marked() {
    let mut b = small_beam(0.0);
    let mut s = Settings::new(DX);
    s.max_iterations = 3;
    s.min_step_fraction = 0.25;
    let qs = QuasiStatic::new(&b.system, &b.fixed, b.load_points, s).unwrap();
    let run = qs
        .run(&mut b.system, &schedule(2e-6), |_, _| Control::Continue)
        .unwrap();
    let inc = &run.increments[0];
    let cuts: Vec<_> = inc
        .events
        .iter()
        .filter_map(|e| match e {
            Event::StepCut { from, to } => Some((*from, *to)),
            _ => None,
        })
        .collect();
    assert_eq!(cuts, vec![(2e-6, 1e-6), (1e-6, 0.5e-6)], "{inc:?}");
    assert!((inc.displacement - 0.5e-6).abs() < 1e-18);
    assert!(
        inc.events
            .iter()
            .any(|e| matches!(e, Event::Unconverged { .. })),
        "{inc:?}"
    );
    assert_eq!(inc.bonds_broken, 0);
    // The peak the driver keeps, which the beam scene reports as peak_load, is the largest force
    // of a converged equilibrium only (an unconverged one's is not the beam's).
    let converged = run
        .increments
        .iter()
        .filter(|i| i.converged())
        .map(|i| i.force)
        .fold(None, |m: Option<f64>, f| Some(m.map_or(f, |m| m.max(f))));
    // Here the one increment is unconverged: no peak, where its force (0.19 N) is the curve's
    // largest.
    assert_eq!(run.increments.len(), 1);
    assert!(run.increments[0].force > 0.0);
    assert_eq!(run.peak.map(|p| p.0), converged);
    assert_eq!(run.peak, None);
}

/// Three points in a row, Δx apart, nearest neighbours only (m = 1.2), no bond may break.
fn chain_of_three(dx: f64) -> PdSystem {
    use pdstudy::model::{BondRules, Lattice, Material};
    use pdstudy::solver::SystemSpec;
    let lattice = Lattice::new(3, 1, dx, 1).unwrap();
    let mut bonds = BondRules::homogeneous();
    bonds.no_fail = vec![true; lattice.cells()];
    PdSystem::new(SystemSpec {
        lattice,
        horizon_factor: 1.2,
        material: Material::paper_plate(),
        bonds,
        loads: vec![],
        damping: 0.0,
    })
    .unwrap()
}

// A point held by a single bond is a mechanism: it may swing freely about the other end, and
// its equilibrium is the circle of zero stretch. Its residual lies along the bond's *current*
// direction, so a stiffness on the reference directions ξ̂ cannot represent it (CG grows the
// swing, Newton oscillates; 2 mm beams at m = 3 with pre-broken bonds hung and diverged this
// way). The chain A — Q — P (Δx = 1 mm, m = 1.2: nearest neighbours only, no bond may break):
// A fixed, Q the load point pushed down by d = 0.05 Δx in one increment, P free. The bond QP
// then starts rotated by θ = d/Δx = 0.05 rad and stretched by √(1 + θ²) − 1 = 1.25e-3, and so
// does QA, which carries the load. At equilibrium the criterion ‖r_free‖₁ ≤ tol |F_load|
// reads c|ξ| |s_QP| ≤ tol c|ξ| s_QA (the two bonds have the same micromodulus): |s_QP| ≤
// 1e-3 · 1.25e-3, without a step cut, in a few Newton steps.
#[test]
fn a_point_held_by_one_bond_swings_to_zero_stretch() {
    use pdstudy::solver::adr::Prescribed;
    let dx = 1e-3;
    let mut sys = chain_of_three(dx);
    let fixed = [
        Prescribed {
            i: 1,
            j: 0,
            ux: Some(0.0),
            uy: Some(0.0),
        },
        Prescribed {
            i: 0,
            j: 0,
            ux: Some(0.0),
            uy: Some(0.0),
        },
    ];
    let d = 0.05 * dx;
    let qs = QuasiStatic::new(&sys, &fixed, 1, Settings::new(dx)).unwrap();
    let run = qs
        .run(&mut sys, &schedule(d), |_, _| Control::Continue)
        .unwrap();
    let inc = &run.increments[0];
    assert!(inc.converged(), "{inc:?}");
    assert!(
        !inc.events
            .iter()
            .any(|e| matches!(e, Event::StepCut { .. })),
        "{inc:?}"
    );
    let s_qa = (1.0f64 + 0.05 * 0.05).sqrt() - 1.0;
    let (q, p) = (sys.displacement(1, 0), sys.displacement(2, 0));
    let s_qp = (dx + p.0 - q.0).hypot(p.1 - q.1) / dx - 1.0;
    assert!((q.1 + d).abs() < 1e-15, "Q at {q:?}");
    assert!(
        s_qp.abs() <= 1e-3 * s_qa * 1.01,
        "stretch of QP {s_qp:.3e} against the bound {:.3e}",
        1e-3 * s_qa
    );
    assert!(inc.force_evaluations <= 20, "{inc:?}");
}

// A point held by two collinear bonds (a link of a chain) has no stiffness across them at rest.
// Three points in a row (Δx = 1 mm, nearest neighbours only), the left one clamped and the
// right one moved by (−a, h) = (−0.02, 0.05) Δx: both links are compressed and turn, and the
// only equilibrium of the middle point is on the line between the ends, at the middle by
// symmetry: u = (−a/2, h/2). (It is unstable across, the links being compressed: a static
// solver must find it all the same.) On K alone the point cannot move across, and a residual
// T·sin θ stays there; held where it is, it stays at u_y = 0. Tolerance 10⁻¹⁰ of the force:
// the position to 10⁻⁹ Δx.
#[test]
fn a_point_between_collinear_bonds_is_balanced_across_them() {
    use pdstudy::solver::adr::Prescribed;
    let dx = 1e-3;
    let mut sys = chain_of_three(dx);
    let clamp = |i| Prescribed {
        i,
        j: 0,
        ux: Some(0.0),
        uy: Some(0.0),
    };
    let fixed = [clamp(2), clamp(0)];
    let (a, h) = (0.02 * dx, 0.05 * dx);
    let d = a.hypot(h);
    let mut settings = Settings::new(dx);
    settings.tolerance = 1e-10;
    let qs = QuasiStatic::new(&sys, &fixed, 1, settings).unwrap();
    let schedule = Schedule {
        step: d,
        max_displacement: d,
        stop_force_fraction: 0.0,
        direction: (-a / d, h / d),
    };
    let run = qs
        .run(&mut sys, &schedule, |_, _| Control::Continue)
        .unwrap();
    let inc = &run.increments[0];
    assert!(inc.converged(), "{inc:?}");
    assert!(
        !inc.events
            .iter()
            .any(|e| matches!(e, Event::StepCut { .. })),
        "{inc:?}"
    );
    let (ux, uy) = sys.displacement(1, 0);
    assert!(
        (ux + 0.5 * a).abs() <= 1e-9 * dx && (uy - 0.5 * h).abs() <= 1e-9 * dx,
        "middle point at ({ux:.6e}, {uy:.6e}), expected ({:.6e}, {:.6e})",
        -0.5 * a,
        0.5 * h
    );
    assert!(inc.force > 0.0, "the compressed links push back: {inc:?}");
    assert!(inc.force_evaluations <= 40, "{inc:?}");
}

// A correlated field (M = 5 %) pre-breaks bonds in clusters, which leaves points held by one
// bond or by collinear ones beside the crack, and at λ ≥ 2δ cuts small fragments off the beam.
// Three beams (Δx = 2 mm, m = 3, base seed 2024 of the correlation-beam study) that stalled
// before a fix:
// - λ = 3 mm, seed 0, before the preconditioner kept its coarse correction off such points:
//   PCG solves of 20 000 iterations with one point swung by 1 mm, and the study hung;
// - λ = 12 mm, seed 0, while that correction was kept off them on one side only (an
//   unsymmetric preconditioner): PCG at its 20 000-iteration limit in the first increment, 23
//   step cuts, a `timeout` after 15 min and 15 increments;
// - λ = 24 mm, seed 2, before the points held by collinear bonds were balanced across them on
//   their own (`solver::quasi_static::mechanisms`): from the second increment on, every
//   increment ran PCG to its 20 000-iteration limit against their residual across the bonds
//   (≈ 10⁷ force evaluations to the end), and the run did not finish in 45 min.
// Now all three reach complete fracture (the scene's stop: the crack at the region under the
// load patch) and their energy balance closes. λ = 3 and 12 mm do so with no step cut and no
// equilibrium kept unconverged, at a cost of the order of the homogeneous beam's (≈ 10⁴ force
// evaluations, measured 9 069 and 24 571; bound 5·10⁴, the larger doubled: less than three
// stalled solves). λ = 24 mm seed 2 is the hard one: its crack runs through clusters with
// snap-backs that the driver meets by cutting the load step (7 cuts, one equilibrium kept
// unconverged at the smallest step, measured), in 92 401 evaluations; bound 1.5·10⁵, a
// hundredth of the stall's.
fn correlated_beam_reaches_complete_fracture(lambda: &str, seed_index: u64, hard: bool) {
    let mut p = ThreePointBending.defaults();
    for (k, v) in [
        ("scene.spacing", "2e-3"),
        ("scene.horizon_factor", "3"),
        ("heterogeneity", "0.05"),
        ("heterogeneity.model", "\"correlated\""),
        ("heterogeneity.correlation_length", lambda),
    ] {
        p.set_text(k, v).unwrap();
    }
    let mut req = request(&p, 2024);
    req.seed.seed_index = seed_index;
    let o = ThreePointBending.run(req).unwrap();
    let message = o.message.clone().unwrap_or_default();
    // The reported peak (the driver's: converged equilibria only) is a point of the curve, as
    // (displacement, force); at four horizons one equilibrium is kept unconverged.
    let (d, f) = (o.displacement_at_peak.unwrap(), o.peak_load.unwrap());
    assert!(
        o.curve.iter().any(|&(x, y)| x == d && y == f),
        "λ = {lambda}: peak ({d}, {f}) is not on the curve"
    );
    assert_eq!(
        o.stop_reason, "crack reached the boundary",
        "λ = {lambda}: {message}"
    );
    assert!(
        hard || (!message.contains("cut") && !message.contains("unconverged")),
        "λ = {lambda}: {message}"
    );
    assert!(
        o.steps <= if hard { 150_000 } else { 50_000 },
        "λ = {lambda}: {} force evaluations",
        o.steps
    );
    // The equilibria are equilibria: W = U + D + damped closes to the tolerance the
    // homogeneous beam's balance test uses (measured 8.8·10⁻⁷, 4.1·10⁻⁵ and 2.5·10⁻⁴, the
    // last with its unconverged equilibrium).
    assert!(
        o.energy_error < 1e-3,
        "λ = {lambda}: energy balance error {}",
        o.energy_error
    );
}

#[test]
fn a_correlated_beam_at_half_a_horizon_reaches_complete_fracture_without_stalling() {
    correlated_beam_reaches_complete_fracture("3e-3", 0, false);
}

#[test]
fn a_correlated_beam_at_two_horizons_reaches_complete_fracture_without_stalling() {
    correlated_beam_reaches_complete_fracture("12e-3", 0, false);
}

#[test]
fn a_correlated_beam_at_four_horizons_reaches_complete_fracture_without_stalling() {
    correlated_beam_reaches_complete_fracture("24e-3", 2, true);
}

/// A bar 24 × 12 points (Δx = 1 mm, m = 3) clamped on its left column and pulled on its right
/// one, with a block of 6 × 4 points inside it cut off by notches on the four sides of a square
/// (every bond from the block to the rest crosses one), or that block deleted.
fn bar_with_island(delete_block: bool) -> (PdSystem, Vec<pdstudy::solver::adr::Prescribed>) {
    use pdstudy::model::{BondRules, Lattice, Material, Segment};
    use pdstudy::solver::SystemSpec;
    use pdstudy::solver::adr::Prescribed;
    let dx = 1e-3;
    let (nx, ny) = (24, 12);
    let mut lattice = Lattice::new(nx, ny, dx, 3).unwrap();
    // Point (i, j) is at ((i + ½)Δx, (j + ½)Δx): the block is i = 9..=14, j = 4..=7.
    let (x0, x1, y0, y1) = (9.0 * dx, 15.0 * dx, 4.0 * dx, 8.0 * dx);
    if delete_block {
        lattice.delete_where(|x, y| x > x0 && x < x1 && y > y0 && y < y1);
    }
    let mut bonds = BondRules::homogeneous();
    // Each side runs 0.3 Δx past the corners, so that a diagonal bond through a corner
    // crosses a side inside it.
    let e = 0.3 * dx;
    bonds.cuts = vec![
        Segment {
            a: (x0 - e, y0),
            b: (x1 + e, y0),
        },
        Segment {
            a: (x1, y0 - e),
            b: (x1, y1 + e),
        },
        Segment {
            a: (x1 + e, y1),
            b: (x0 - e, y1),
        },
        Segment {
            a: (x0, y1 + e),
            b: (x0, y0 - e),
        },
    ];
    let sys = PdSystem::new(SystemSpec {
        lattice,
        horizon_factor: 3.0,
        material: Material::paper_plate(),
        bonds,
        loads: vec![],
        damping: 0.0,
    })
    .unwrap();
    // The load patch first (the right column, moved along +x), then the clamp.
    let column = |i: usize| {
        (0..ny).map(move |j| Prescribed {
            i,
            j,
            ux: Some(0.0),
            uy: Some(0.0),
        })
    };
    (sys, column(nx - 1).chain(column(0)).collect())
}

// A piece of the body that no chain of intact bonds connects to a support or the load patch
// has the rigid motions of the piece in the stiffness's null space. The driver holds such
// pieces where they are (solver::quasi_static::fragments): the block inside the bar does not
// move, the increment converges at the first try (no step cut, no singular direction), and
// the bar's force is that of the same bar with the block deleted — the same bonds carry the
// load — to within the two solves' tolerances (each bounds the force's relative error by its
// tolerance 10⁻⁸: the difference by 2·10⁻⁸).
#[test]
fn a_piece_cut_off_the_body_is_held_and_carries_no_load() {
    let d = 1e-7; // a strain of 4·10⁻⁶, far below the critical stretch: no bond breaks
    let schedule = Schedule {
        step: d,
        max_displacement: d,
        stop_force_fraction: 0.0,
        direction: (1.0, 0.0),
    };
    let mut settings = Settings::new(1e-3);
    settings.tolerance = 1e-8;
    let mut force = Vec::new();
    for delete in [false, true] {
        let (mut sys, fixed) = bar_with_island(delete);
        let qs = QuasiStatic::new(&sys, &fixed, 12, settings.clone()).unwrap();
        let run = qs
            .run(&mut sys, &schedule, |_, _| Control::Continue)
            .unwrap();
        let inc = &run.increments[0];
        assert!(inc.converged(), "{inc:?}");
        assert!(
            !inc.events
                .iter()
                .any(|e| matches!(e, Event::StepCut { .. } | Event::Singular)),
            "{inc:?}"
        );
        if !delete {
            assert_eq!(run.held_points, 24, "the 6 × 4 block");
            for j in 4..8 {
                for i in 9..15 {
                    assert_eq!(sys.displacement(i, j), (0.0, 0.0), "block point ({i}, {j})");
                }
            }
        } else {
            assert_eq!(run.held_points, 0);
        }
        force.push(inc.force);
    }
    let rel = (force[0] - force[1]).abs() / force[1].abs();
    assert!(force[1] > 0.0, "the bar pulls back: {force:?}");
    assert!(
        rel <= 2e-8,
        "force with the block cut off {force:?}: {rel:.2e} apart"
    );
}

// Every instruction set of this CPU gives the beam of the best one, bit for bit, through the
// peak and the bonds it breaks: the sweeps are one scalar loop compiled per instruction set,
// with no reassociated sums and single-rounding operations only (`solver/isa.rs`), so the runs
// are the same whichever kernels the driver calls. Both arithmetics. Skipped only for the
// instruction sets this CPU lacks (printed).
#[test]
fn every_instruction_set_gives_the_same_beam() {
    let mut isas = Vec::new();
    for name in Isa::NAMES {
        match Isa::check(name) {
            Ok(isa) => isas.push(isa),
            Err(e) => println!("{name} skipped: {}", e.reason),
        }
    }
    assert!(
        isas.len() >= 2,
        "only the portable loop here: nothing to compare"
    );
    for floop in [ForceLoop::Exact, ForceLoop::Fast] {
        let on = |isa: Isa| {
            let mut beam = small_beam(0.05);
            beam.system.set_force_loop(floop);
            beam.system.force_isa(isa);
            let run = run_past_peak(&mut beam, Settings::new(DX), 2, 1e-3);
            // Debug prints each f64 as the shortest decimal that reads back to its bits (and
            // −0.0 as such): equal text is equal bits.
            let u: Vec<u64> = (0..beam.system.lattice.ny)
                .flat_map(|j| (0..beam.system.lattice.nx).map(move |i| (i, j)))
                .flat_map(|(i, j)| {
                    let (a, b) = beam.system.displacement(i, j);
                    [a.to_bits(), b.to_bits()]
                })
                .collect();
            (format!("{run:?}"), bond_states(&beam.system), u, run)
        };
        let reference = on(isas[0]);
        let broken: u64 = reference.3.increments.iter().map(|i| i.bonds_broken).sum();
        assert!(broken > 0, "{floop:?}: no bond broke");
        for &isa in &isas[1..] {
            assert!(
                on(isa) == reference,
                "{floop:?}: {} and {} differ",
                isa.name(),
                isas[0].name()
            );
        }
        println!(
            "{floop:?}: {} increments, {broken} bonds broken, the same on {}",
            reference.3.increments.len(),
            isas.iter().map(|i| i.name()).collect::<Vec<_>>().join(", ")
        );
    }
}
