//! Stein's two-stage procedure (seeds until a target CI half-width, issue 17 item 1):
//! the plan against SciPy's t quantile, and the coverage by simulation against the exact
//! coverage computed in SciPy.

use pdstudy::stats::*;
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};

fn close(actual: f64, expected: f64, rel: f64, what: &str) {
    assert!(
        (actual - expected).abs() <= rel * expected.abs(),
        "{what}: got {actual:e}, expected {expected:e}"
    );
}

/// A pilot of n₀ = 10 values.
const PILOT: [f64; 10] = [10.2, 9.1, 11.5, 10.8, 9.7, 10.4, 12.0, 8.9, 10.1, 11.2];

#[test]
fn stein_plan_matches_scipy() {
    // s0 = numpy.std(PILOT, ddof=1) = 1.0071411685227316,
    // t = scipy.stats.t.ppf(0.975, 9) = 2.262157162798205; n = max(10, ⌈(t·s0/h)²⌉).
    // Tolerance 1e-12: the same closed form; the counts are exact integers.
    let p = stein_plan(&PILOT, 0.3, 0.95).unwrap();
    close(p.s0, 1.0071411685227316, 1e-12, "s0");
    close(p.t, 2.262157162798205, 1e-12, "t");
    assert_eq!((p.n0, p.n_total, p.additional), (10, 58, 48)); // (t·s0/0.3)² = 57.674…
    assert_eq!(stein_plan(&PILOT, 0.5, 0.95).unwrap().n_total, 21); // 20.763…
    // (t·s0/1.0)² = 5.19 < n₀: the pilot is already enough
    let done = stein_plan(&PILOT, 1.0, 0.95).unwrap();
    assert_eq!((done.n_total, done.additional), (10, 0));
    // 90 %: scipy.stats.t.ppf(0.95, 9) = 1.833112932656237, (t·s0/0.3)² = 37.87…
    assert_eq!(stein_plan(&PILOT, 0.3, 0.90).unwrap().n_total, 38);
    // half-width reached by n = 50: t·s0/√50 = 0.32220191758019523
    let h = stein_half_width(p.s0, 10, 50, 0.95).unwrap();
    close(h, 0.32220191758019523, 1e-12, "half-width at 50");
    // the interval over all values (pilot + 5 more) keeps the pilot's s0:
    // mean = 10.38, half-width t·s0/√15 = 0.5882575277669776
    let mut all = PILOT.to_vec();
    all.extend([10.0, 10.6, 9.8, 11.1, 10.3]);
    let ci = stein_interval(&all, p.s0, 10, 0.95).unwrap();
    close(ci.mean, 10.38, 1e-12, "mean");
    close(
        ci.half_width,
        0.5882575277669776,
        1e-12,
        "interval half-width",
    );
    close(
        ci.ci_high - ci.ci_low,
        2.0 * 0.5882575277669776,
        1e-12,
        "width",
    );
}

#[test]
fn stein_degenerate_inputs() {
    assert_eq!(stein_plan(&[1.0], 0.1, 0.95), None); // n₀ < 2
    assert_eq!(stein_plan(&PILOT, 0.0, 0.95), None);
    assert_eq!(stein_plan(&PILOT, f64::NAN, 0.95), None);
    assert_eq!(stein_plan(&PILOT, 0.1, 1.0), None);
    assert_eq!(stein_plan(&PILOT, 1e-300, 0.95), None); // beyond 10¹² runs
    // a constant pilot needs no more runs
    let c = stein_plan(&[2.0, 2.0, 2.0], 0.1, 0.95).unwrap();
    assert_eq!((c.s0, c.n_total), (0.0, 3));
    assert_eq!(stein_half_width(1.0, 1, 10, 0.95), None);
    assert_eq!(stein_half_width(1.0, 10, 0, 0.95), None);
    assert_eq!(stein_half_width(f64::INFINITY, 10, 10, 0.95), None);
    // fewer values than the pilot: the pilot must be part of the values
    assert_eq!(stein_interval(&PILOT[..5], 1.0, 10, 0.95), None);
}

/// A standard normal draw by Box–Muller (exact transform of two uniforms on (0, 1]).
fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u = |r: &mut ChaCha8Rng| 1.0 - (r.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    let (u1, u2) = (u(rng), u(rng));
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Share of R two-stage experiments (normal data, mean μ = 3, SD σ, pilot n₀ = 10,
/// target h, 95 %) whose interval covers μ: (for the target ±h, for the reported ±h').
fn coverage(sigma: f64, h: f64, reps: usize, seed: u64) -> (f64, f64) {
    let mu = 3.0;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut cover_h, mut cover_reached) = (0usize, 0usize);
    for _ in 0..reps {
        let pilot: Vec<f64> = (0..10).map(|_| mu + sigma * normal(&mut rng)).collect();
        let plan = stein_plan(&pilot, h, 0.95).unwrap();
        let mut all = pilot;
        all.extend((0..plan.additional).map(|_| mu + sigma * normal(&mut rng)));
        let ci = stein_interval(&all, plan.s0, plan.n0, 0.95).unwrap();
        assert!(ci.half_width <= h * (1.0 + 1e-12));
        if (ci.mean - mu).abs() <= h {
            cover_h += 1;
        }
        if ci.ci_low <= mu && mu <= ci.ci_high {
            cover_reached += 1;
        }
    }
    (
        cover_h as f64 / reps as f64,
        cover_reached as f64 / reps as f64,
    )
}

/// Coverage by simulation. Given s₀, x̄ₙ ~ N(μ, σ²/n), so the interval x̄ₙ ± h' with the
/// reached h' = t·s₀/√n covers with probability exactly 0.95 for every σ, and x̄ₙ ± h with
/// E[2Φ(h√n(s₀)/σ) − 1] ≥ 0.95, computed exactly in SciPy by summing over the values of n:
/// P(n = m) from `scipy.stats.chi2(9).cdf` at s₀² = (m − 1)/c, m/c with c = (t/h)²:
///
/// ```text
/// t = st.t.ppf(0.975, 9); c = (t/h)**2; F = lambda s2: st.chi2(9).cdf(s2*9/sigma**2)
/// cov = F(10/c)*(2*st.norm.cdf(h*sqrt(10)/sigma) - 1)
///     + sum((F(m/c) - F((m-1)/c))*(2*st.norm.cdf(h*sqrt(m)/sigma) - 1) for m in 11..)
/// ```
///
/// Each observed share is compared with its
/// reference within 4.5 binomial SDs √(p(1 − p)/R) (false alarm < 1e-5 per check); at
/// R = 20 000 that is ±0.007 around 0.95, while a z quantile in place of t would give
/// P(|t₉| ≤ 1.96) = 0.918 for h' — far outside.
#[test]
fn stein_coverage_by_simulation() {
    const R: usize = 20_000;
    let tol = |p: f64| 4.5 * (p * (1.0 - p) / R as f64).sqrt();
    // (σ, h, exact coverage of ±h): typical n ≈ 25, ≈ 82, and mostly n = n₀
    let cases = [
        (1.0, 0.5, 0.9597337897988751),
        (2.0, 0.5, 0.9510141177208042),
        (0.5, 0.5, 0.9984733401723473),
    ];
    for (i, (sigma, h, exact_h)) in cases.into_iter().enumerate() {
        let (cov_h, cov_reached) = coverage(sigma, h, R, 17 + i as u64);
        eprintln!("σ = {sigma}, h = {h}: ±h covers {cov_h} (exact {exact_h}), ±h' {cov_reached}");
        assert!(
            (cov_h - exact_h).abs() <= tol(exact_h),
            "σ = {sigma}: coverage of ±h {cov_h} vs exact {exact_h} ± {}",
            tol(exact_h)
        );
        assert!(
            (cov_reached - 0.95).abs() <= tol(0.95),
            "σ = {sigma}: coverage of ±h' {cov_reached} vs 0.95 ± {}",
            tol(0.95)
        );
    }
}
