//! One-sample comparisons against an exact value (SPEC §5: the random runs of a level
//! against the deterministic run): one-sample t and the Wilcoxon signed-rank test.
//!
//! Reference values: SciPy 1.17.1, the exact call beside each number. Tolerance 1e-9
//! relative unless noted: the Rust code evaluates the same closed forms (t and normal
//! tails to ~1e-13, see `stats_reference.rs`), so only summation order and special-function
//! rounding separate the two. Exact signed-rank p-values are multiples of 2⁻ⁿ summed from
//! positive terms, good to ~1e-15.

use pdstudy::stats::*;

const REL: f64 = 1e-9;

fn close(actual: Option<f64>, expected: f64, rel: f64, what: &str) {
    let a = actual.unwrap_or_else(|| panic!("{what}: got None, expected {expected}"));
    let tol = rel * expected.abs().max(1e-300);
    assert!(
        (a - expected).abs() <= tol,
        "{what}: got {a:e}, expected {expected:e} (rel err {:e})",
        ((a - expected) / expected).abs()
    );
}

const X: [f64; 7] = [2.1, 3.4, 1.9, 5.6, 4.2, 3.3, 2.8];

// ---------------------------------------------------------------- one-sample t

#[test]
fn one_sample_t_matches_scipy() {
    let r = one_sample_t(&X, 2.5, 0.95);
    assert_eq!(r.n, 7);
    assert_eq!(r.df, Some(6.0));
    // r = scipy.stats.ttest_1samp(X, 2.5): statistic, pvalue
    close(r.t, 1.7193205835133816, REL, "t");
    close(r.p, 0.13635235891365857, REL, "p");
    close(r.mean, 3.3285714285714287, REL, "mean"); // numpy.mean(X)
    close(r.diff, 3.3285714285714287 - 2.5, REL, "diff");
    // r.confidence_interval(0.95) = (2.149360717356341, 4.507782139786516), minus 2.5
    close(r.ci_low, 2.149360717356341 - 2.5, REL, "ci_low");
    close(r.ci_high, 4.507782139786516 - 2.5, REL, "ci_high");
    // r.confidence_interval(0.90) = (2.3921179966534103, 4.265024860489446)
    let r90 = one_sample_t(&X, 2.5, 0.90);
    close(r90.ci_low, 2.3921179966534103 - 2.5, REL, "ci_low 90");
    close(r90.ci_high, 4.265024860489446 - 2.5, REL, "ci_high 90");
    // the sign follows mean − μ₀
    let below = one_sample_t(&X, 4.0, 0.95);
    assert!(below.t.is_some_and(|t| t < 0.0) && below.diff.is_some_and(|d| d < 0.0));
}

#[test]
fn one_sample_t_degenerate_inputs() {
    // n < 2: a mean and a difference, nothing else
    let one = one_sample_t(&[3.0, f64::NAN], 2.0, 0.95);
    assert_eq!((one.n, one.diff), (1, Some(1.0)));
    assert_eq!(
        (one.se, one.t, one.p, one.ci_low, one.df),
        (None, None, None, None, None)
    );
    // every value equal to μ₀: se = 0 → no t, no p; zero-width CI at 0
    let same = one_sample_t(&[2.0, 2.0, 2.0], 2.0, 0.95);
    assert_eq!((same.t, same.p), (None, None));
    assert_eq!((same.ci_low, same.ci_high), (Some(0.0), Some(0.0)));
    // every value equal but not to μ₀: t would be ±∞
    let off = one_sample_t(&[3.0, 3.0], 2.0, 0.95);
    assert_eq!((off.t, off.p, off.diff), (None, None, Some(1.0)));
    // a non-finite reference gives nothing
    let bad = one_sample_t(&X, f64::NAN, 0.95);
    assert_eq!((bad.n, bad.mean, bad.t), (0, None, None));
    // empty
    assert_eq!(one_sample_t(&[], 1.0, 0.95).mean, None);
    // invalid level: no interval, the test itself stands
    let lv = one_sample_t(&X, 2.5, 1.0);
    assert_eq!(lv.ci_low, None);
    close(lv.p, 0.13635235891365857, REL, "p at invalid level");
}

// ---------------------------------------------------------------- signed rank

fn sr(xs: &[f64], mu0: f64, zero: ZeroMethod, correction: bool, method: SrMethod) -> SignedRank {
    wilcoxon_signed_rank(
        xs,
        mu0,
        SignedRankOptions {
            zero_method: zero,
            correction,
            method,
        },
    )
}

/// Integer outcomes around an exact value 2 (like branch counts against the deterministic
/// run): three zeros and heavy ties.
const B2: [f64; 12] = [3., 3., 2., 4., 3., 2., 5., 3., 1., 4., 3., 2.];

#[test]
fn signed_rank_exact_without_ties_matches_scipy() {
    // d = X − 2.5 has 7 distinct |d|: scipy's auto is the exact distribution
    let r = wilcoxon_signed_rank(&X, 2.5, SignedRankOptions::default());
    assert_eq!((r.method, r.ties, r.n_zero), (SrMethod::Exact, false, 0));
    // scipy.stats.wilcoxon(X - 2.5) = (statistic=5.0, pvalue=0.15625 = 20/128)
    assert_eq!(r.statistic, Some(5.0));
    close(r.p, 0.15625, 1e-14, "p exact n=7");
    assert_eq!(r.r_plus.zip(r.r_minus).map(|(a, b)| a + b), Some(28.0));
    // E (20 values) = numpy.round(default_rng(1) draws, 6) after the 60 of D
    let r = wilcoxon_signed_rank(&E, 0.0, SignedRankOptions::default());
    assert_eq!(r.method, SrMethod::Exact);
    // scipy.stats.wilcoxon(E) = (52.0, 0.04844093322753906)
    assert_eq!(r.statistic, Some(52.0));
    close(r.p, 0.04844093322753906, 1e-12, "p exact n=20");
    // scipy.stats.wilcoxon(E, method='asymptotic') = (52.0, 0.04785751139622271),
    // zstatistic = -1.9786314913083771 (scipy reports −|z| for two-sided)
    let a = sr(&E, 0.0, ZeroMethod::Wilcox, false, SrMethod::Asymptotic);
    close(a.p, 0.04785751139622271, REL, "p asym n=20");
    close(a.z.map(f64::abs), 1.9786314913083771, REL, "|z| n=20");
}

#[test]
fn signed_rank_large_n_is_asymptotic_unless_forced() {
    // D: 60 values, no ties; auto switches to the normal approximation above n = 50
    let r = wilcoxon_signed_rank(&D, 0.0, SignedRankOptions::default());
    assert_eq!(r.method, SrMethod::Asymptotic);
    // scipy.stats.wilcoxon(D) = (585.0, 0.015126799117971637)
    assert_eq!(r.statistic, Some(585.0));
    close(r.p, 0.015126799117971637, REL, "p auto n=60");
    // scipy.stats.wilcoxon(D, method='exact') = (585.0, 0.014524220542576405)
    let e = sr(&D, 0.0, ZeroMethod::Wilcox, false, SrMethod::Exact);
    assert_eq!(e.method, SrMethod::Exact);
    close(e.p, 0.014524220542576405, 1e-12, "p exact n=60");
}

#[test]
fn signed_rank_with_ties_and_zeros_matches_scipy() {
    // n = 12 ≤ 13 with ties and zeros: scipy's auto runs its permutation test, which
    // enumerates all 2¹² sign flips; ours is the same distribution computed by convolution
    let r = wilcoxon_signed_rank(&B2, 2.0, SignedRankOptions::default());
    assert_eq!(
        (r.method, r.ties, r.n_zero, r.n),
        (SrMethod::Exact, true, 3, 12)
    );
    // scipy.stats.wilcoxon(B2 - 2) = (statistic=3.5, pvalue=0.02734375)
    assert_eq!(r.statistic, Some(3.5));
    close(r.p, 0.02734375, 1e-14, "p permutation wilcox");
    // scipy.stats.wilcoxon(B2 - 2, zero_method='pratt') = (6.5, 0.02734375)
    let p = sr(&B2, 2.0, ZeroMethod::Pratt, false, SrMethod::Auto);
    assert_eq!(p.statistic, Some(6.5));
    close(p.p, 0.02734375, 1e-14, "p permutation pratt");
    // scipy.stats.wilcoxon(B2 - 2, method='asymptotic') = (3.5, 0.020041916312799814),
    // zstatistic = -2.3255622331759973
    let a = sr(&B2, 2.0, ZeroMethod::Wilcox, false, SrMethod::Asymptotic);
    close(a.p, 0.020041916312799814, REL, "p asym wilcox");
    close(
        a.z.map(f64::abs),
        2.3255622331759973,
        REL,
        "|z| asym wilcox",
    );
    // scipy.stats.wilcoxon(B2 - 2, method='asymptotic', zero_method='pratt',
    //   correction=True) = (6.5, 0.019642784054125135), z = -2.3331021614564764
    let c = sr(&B2, 2.0, ZeroMethod::Pratt, true, SrMethod::Asymptotic);
    close(c.p, 0.019642784054125135, REL, "p asym pratt corrected");
    close(
        c.z.map(f64::abs),
        2.3331021614564764,
        REL,
        "|z| asym pratt corrected",
    );
    // ties without zeros (half-integer average ranks), n = 8:
    // scipy.stats.wilcoxon([0.5,1,1,1.5,-0.5,1,2,1.5]) = (1.5, 0.0234375)
    let t = wilcoxon_signed_rank(
        &[0.5, 1.0, 1.0, 1.5, -0.5, 1.0, 2.0, 1.5],
        0.0,
        SignedRankOptions::default(),
    );
    assert_eq!((t.method, t.statistic), (SrMethod::Exact, Some(1.5)));
    close(t.p, 0.0234375, 1e-14, "p ties no zeros");
}

#[test]
fn signed_rank_many_ties_is_asymptotic_with_tie_correction() {
    // 30 integer outcomes against 2: ties and zeros, n > 13 → normal approximation
    let c: [f64; 30] = [
        3., 1., 2., 2., 4., 5., 3., 2., 1., 3., 3., 4., 2., 5., 6., 3., 2., 3., 4., 4., 1., 3., 5.,
        2., 3., 4., 3., 6., 2., 4.,
    ];
    let r = wilcoxon_signed_rank(&c, 2.0, SignedRankOptions::default());
    assert_eq!(r.method, SrMethod::Asymptotic);
    // scipy.stats.wilcoxon(C - 2) = (19.5, 0.00023870098368257642)
    assert_eq!(r.statistic, Some(19.5));
    close(r.p, 0.00023870098368257642, REL, "p ties n=30");
    // scipy.stats.wilcoxon(C - 2, correction=True) = (19.5, 0.0002536116655721616)
    let k = sr(&c, 2.0, ZeroMethod::Wilcox, true, SrMethod::Auto);
    close(k.p, 0.0002536116655721616, REL, "p ties n=30 corrected");
    // scipy.stats.wilcoxon(C - 2, zero_method='pratt') = (40.5, 0.00019821790650689704)
    let p = sr(&c, 2.0, ZeroMethod::Pratt, false, SrMethod::Auto);
    assert_eq!(p.statistic, Some(40.5));
    close(p.p, 0.00019821790650689704, REL, "p pratt n=30");
    // B = [2,1,1,3,2,2,1,4,2,3] − 2, asymptotic: scipy gives (9.0, 0.7388826803635273),
    // z = -0.3333333333333333; with correction=True 0.8241408957418852, z = -0.2222…
    let b = [2., 1., 1., 3., 2., 2., 1., 4., 2., 3.];
    let a = sr(&b, 2.0, ZeroMethod::Wilcox, false, SrMethod::Asymptotic);
    close(a.p, 0.7388826803635273, REL, "p B asym");
    close(a.z.map(f64::abs), 1.0 / 3.0, REL, "|z| B asym");
    let ac = sr(&b, 2.0, ZeroMethod::Wilcox, true, SrMethod::Asymptotic);
    close(ac.p, 0.8241408957418852, REL, "p B asym corrected");
    // scipy.stats.wilcoxon(B - 2, method='asymptotic', zero_method='pratt')
    //   = (21.0, 0.8716881363270294)
    let ap = sr(&b, 2.0, ZeroMethod::Pratt, false, SrMethod::Asymptotic);
    close(ap.p, 0.8716881363270294, REL, "p B asym pratt");
}

#[test]
fn signed_rank_degenerate_inputs() {
    let none = |r: &SignedRank| r.p.is_none() && r.statistic.is_none() && r.z.is_none();
    // all differences zero
    let z = wilcoxon_signed_rank(&[2.0, 2.0, 2.0], 2.0, SignedRankOptions::default());
    assert!(none(&z) && z.n_zero == 3);
    let zp = sr(
        &[2.0, 2.0],
        2.0,
        ZeroMethod::Pratt,
        true,
        SrMethod::Asymptotic,
    );
    assert!(none(&zp));
    // n < 2
    assert!(none(&wilcoxon_signed_rank(
        &[3.0],
        2.0,
        SignedRankOptions::default()
    )));
    assert!(none(&wilcoxon_signed_rank(
        &[],
        2.0,
        SignedRankOptions::default()
    )));
    // non-finite values are ignored, a non-finite reference gives nothing
    let nan = wilcoxon_signed_rank(&[f64::NAN, 3.0, f64::INFINITY], 2.0, Default::default());
    assert!(none(&nan) && nan.n == 1);
    assert!(none(&wilcoxon_signed_rank(
        &X,
        f64::NAN,
        Default::default()
    )));
    // every p in [0, 1] on extreme values
    let big = wilcoxon_signed_rank(&[1e308, -1e308, 1e308, 5.0], 0.0, Default::default());
    assert!(big.p.is_some_and(|p| (0.0..=1.0).contains(&p)));
    // forced exact at the limit: d_i = sin(0.37 i) + 0.05, i < 400 (distinct |d_i|):
    // scipy.stats.wilcoxon(d, method='exact') = (35355.0, 0.04021680209098277);
    // the normal approximation would give 0.040286386701786046
    let d400: Vec<f64> = (0..400).map(|i| (i as f64 * 0.37).sin() + 0.05).collect();
    let e = sr(&d400, 0.0, ZeroMethod::Wilcox, false, SrMethod::Exact);
    assert_eq!((e.method, e.statistic), (SrMethod::Exact, Some(35355.0)));
    close(e.p, 0.04021680209098277, 1e-10, "p exact n=400");
    // long input: forced exact beyond MAX_EXACT_N falls back to the approximation
    let long: Vec<f64> = (0..2500).map(|i| (i as f64 * 0.37).sin() + 0.01).collect();
    let l = sr(&long, 0.0, ZeroMethod::Wilcox, false, SrMethod::Exact);
    assert_eq!(l.method, SrMethod::Asymptotic);
    assert!(l.p.is_some_and(|p| (0.0..=1.0).contains(&p)));
}

/// numpy.round(numpy.random.default_rng(1).normal(0.3, 1.0, 60), 6)
const D: [f64; 60] = [
    0.645584, 1.121618, 0.630437, -1.003157, 1.205356, 0.746375, -0.236953, 0.881118, 0.664572,
    0.594132, 0.328422, 0.846713, -0.436454, 0.13709, -0.182119, 0.898846, 0.339722, 0.007543,
    -0.481908, 0.042808, 0.308142, 0.024397, 1.594064, 1.306724, -2.411162, -1.589013, 0.125228,
    -0.12219, 0.513643, 0.517322, 2.417839, -0.812021, -0.077605, 2.342772, 0.946703, 0.963063,
    -0.214006, -1.348075, 0.467465, 0.409014, -0.927352, -0.383227, 0.227956, -0.644752, 0.20173,
    0.395483, 0.335586, -0.206292, 0.893748, 1.191167, 0.620848, -0.51823, 1.031652, -0.20144,
    1.179161, -0.771787, 1.214467, 0.279937, -0.948749, -0.013899,
];

/// numpy.round(rng.normal(0.5, 1.0, 20), 6), the same generator after D
const E: [f64; 20] = [
    0.554102, 0.772791, -0.482188, -0.607373, 0.699585, 0.03325, 0.735506, 1.25952, -1.148787,
    0.754388, 1.724647, 0.202473, -0.310815, 1.252244, 0.753447, 1.395883, 0.154784, -0.981818,
    0.389989, 0.054172,
];
