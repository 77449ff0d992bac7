//! Statistics checked against independent reference values.
//!
//! Every expected number was computed with SciPy 1.17.1 (and statsmodels 0.15.0 for Holm)
//! in Python; the exact call is in the comment beside it. Unless noted, the tolerance is
//! 1e-9 relative: the Rust code evaluates the same closed forms (or the same special
//! functions, to ~1e-13), so anything above ~1e-12 would be a real discrepancy; 1e-9 leaves
//! room for summation-order and special-function rounding only.

use pdstudy::stats::*;

const REL: f64 = 1e-9;

fn close(actual: Option<f64>, expected: f64, rel: f64, what: &str) {
    let a = actual.unwrap_or_else(|| panic!("{what}: got None, expected {expected}"));
    let tol = rel * expected.abs().max(1e-300);
    assert!(
        (a - expected).abs() <= tol || (expected == 0.0 && a.abs() <= rel),
        "{what}: got {a:e}, expected {expected:e} (rel err {:e})",
        ((a - expected) / expected).abs()
    );
}

// ---------------------------------------------------------------- t quantiles

#[test]
fn t_quantiles_match_scipy() {
    let cases = [
        (0.975, 1.0, 12.706204736174694),    // scipy.stats.t.ppf(0.975, 1)
        (0.975, 2.0, 4.302652729749462),     // scipy.stats.t.ppf(0.975, 2)
        (0.975, 4.0, 2.7764451051977934),    // scipy.stats.t.ppf(0.975, 4)
        (0.975, 9.0, 2.262157162798205),     // scipy.stats.t.ppf(0.975, 9)
        (0.975, 29.0, 2.045229642132703),    // scipy.stats.t.ppf(0.975, 29)
        (0.975, 1000.0, 1.9623390808264083), // scipy.stats.t.ppf(0.975, 1000)
        (0.95, 10.0, 1.8124611228116756),    // scipy.stats.t.ppf(0.95, 10)
        (0.995, 3.0, 5.840909309733355),     // scipy.stats.t.ppf(0.995, 3)
        (0.025, 4.0, -2.7764451051977943),   // scipy.stats.t.ppf(0.025, 4)
        (0.975, 7.5, 2.333039626864974),     // scipy.stats.t.ppf(0.975, 7.5)
        (0.9995, 2.0, 31.599054576445365),   // scipy.stats.t.ppf(0.9995, 2)
    ];
    for (p, df, want) in cases {
        close(t_quantile(p, df), want, REL, &format!("t.ppf({p}, {df})"));
    }
    // level form: t_critical(0.99, 3) = t.ppf(0.995, 3)
    close(t_critical(0.99, 3.0), 5.840909309733355, REL, "t_critical");
    // scipy.stats.norm.ppf(0.975) = 1.959963984540054
    close(z_critical(0.95), 1.959963984540054, REL, "z_critical");
    // infinite df is the normal quantile
    close(
        t_quantile(0.975, f64::INFINITY),
        1.959963984540054,
        REL,
        "t inf df",
    );
}

#[test]
fn t_two_sided_p_matches_scipy() {
    // 2*scipy.stats.t.sf(2.1, 7.3) = 0.0722467134248534
    close(
        t_two_sided_p(2.1, 7.3),
        0.0722467134248534,
        REL,
        "p(2.1, 7.3)",
    );
    close(
        t_two_sided_p(-2.1, 7.3),
        0.0722467134248534,
        REL,
        "p(-2.1, 7.3)",
    );
    // 2*scipy.stats.t.sf(8.0, 3) = 0.004076577587785466
    close(
        t_two_sided_p(8.0, 3.0),
        0.004076577587785466,
        REL,
        "p(8, 3)",
    );
    assert_eq!(t_two_sided_p(0.0, 5.0), Some(1.0));
}

/// Inputs where statrs 0.19.1's own `StudentsT::inverse_cdf` panics (p = 1e-300), never
/// returns (ν = 1e8) or is 5 % off (ν = 1e7, p = 0.9), the large-ν Cornish–Fisher branch
/// (ν > 1e4) and the incomplete-beta branch on either side of the switch. Tolerance 1e-9
/// relative: a scan of ν ∈ [0.5, 1e15] against SciPy found at most ~1e-10.
#[test]
fn t_distribution_wide_range() {
    let q = [
        (0.9, 1e7, 1.2815516502030833),        // scipy.stats.t.ppf(0.9, 1e7)
        (0.975, 1e8, 1.9599640082627663),      // scipy.stats.t.ppf(0.975, 1e8)
        (0.975, 2e4, 1.9600826051581348),      // scipy.stats.t.ppf(0.975, 2e4)
        (0.975, 1e4, 1.960201239890626),       // scipy.stats.t.ppf(0.975, 1e4)
        (0.975, 10001.0, 1.960201216164641),   // scipy.stats.t.ppf(0.975, 10001)
        (1e-300, 1.0, -3.183098861837907e299), // scipy.stats.t.ppf(1e-300, 1)
        (0.995, 0.5, 4113.964588804174),       // scipy.stats.t.ppf(0.995, 0.5)
    ];
    for (p, df, want) in q {
        close(t_quantile(p, df), want, REL, &format!("t.ppf({p}, {df})"));
    }
    let pv = [
        (2.5, 1e6, 0.012419489502163254),  // 2*scipy.stats.t.sf(2.5, 1e6)
        (1e-6, 30.0, 0.9999992087356302),  // 2*scipy.stats.t.sf(1e-6, 30)
        (3.0, 5e4, 0.0027011257919540414), // 2*scipy.stats.t.sf(3.0, 5e4)
    ];
    for (t, df, want) in pv {
        close(t_two_sided_p(t, df), want, REL, &format!("p({t}, {df})"));
    }
    // Cauchy (ν = 1): P(|T| ≥ t) = 1 − (2/π)·atan(t), exact; near t = 0 scipy's
    // 2*t.sf(1e-8, 1) = 0.9999999905136262 is itself off by 3e-9, so use the closed form
    let t = 1e-8_f64;
    close(
        t_two_sided_p(t, 1.0),
        1.0 - 2.0 / std::f64::consts::PI * t.atan(),
        1e-14,
        "cauchy",
    );
    let normal = [
        (1.0, 0.15865525393145707),   // scipy.stats.norm.sf(1.0)
        (-2.0, 0.9772498680518208),   // scipy.stats.norm.sf(-2.0)
        (5.0, 2.866515718791933e-07), // scipy.stats.norm.sf(5.0)
        (0.3, 0.3820885778110474),    // scipy.stats.norm.sf(0.3)
    ];
    for (z, want) in normal {
        close(normal_sf(z), want, REL, &format!("norm.sf({z})"));
    }
    // scipy.stats.norm.ppf(1e-10) = -6.361340902404056
    close(
        normal_quantile(1e-10),
        -6.361340902404056,
        REL,
        "norm.ppf(1e-10)",
    );
}

#[test]
fn distribution_helpers_reject_bad_input() {
    assert_eq!(t_quantile(0.0, 3.0), None);
    assert_eq!(t_quantile(1.0, 3.0), None);
    assert_eq!(t_quantile(f64::NAN, 3.0), None);
    assert_eq!(t_quantile(0.5, 0.0), None);
    assert_eq!(t_quantile(0.5, -1.0), None);
    assert_eq!(t_critical(1.0, 3.0), None);
    assert_eq!(t_critical(0.0, 3.0), None);
    assert_eq!(t_two_sided_p(f64::INFINITY, 3.0), None);
    assert_eq!(t_two_sided_p(1.0, f64::NAN), None);
    assert_eq!(normal_quantile(1.5), None);
}

// ---------------------------------------------------------------- describe

const X: [f64; 7] = [2.1, 3.4, 1.9, 5.6, 4.2, 3.3, 2.8];

#[test]
fn describe_matches_scipy() {
    let d = describe(&X);
    assert_eq!(d.n, 7);
    close(d.mean, 3.3285714285714287, REL, "mean"); // numpy.mean(x)
    close(d.std, 1.2750350135248387, REL, "std"); // numpy.std(x, ddof=1)
    close(d.sem, 0.48191793695522855, REL, "sem"); // scipy.stats.sem(x)
    // scipy.stats.t.interval(0.95, 6, loc=numpy.mean(x), scale=scipy.stats.sem(x))
    close(d.ci_low, 2.149360717356341, REL, "ci_low");
    close(d.ci_high, 4.507782139786516, REL, "ci_high");
    close(d.median, 3.3, REL, "median"); // numpy.median(x)
    assert_eq!(d.min, Some(1.9));
    assert_eq!(d.max, Some(5.6));
    assert_eq!(d.level, 0.95);

    // scipy.stats.t.interval(0.90, 6, loc=numpy.mean(x), scale=scipy.stats.sem(x))
    let d90 = describe_at(&X, 0.90);
    close(d90.ci_low, 2.3921179966534103, REL, "ci_low 90");
    close(d90.ci_high, 4.265024860489446, REL, "ci_high 90");

    // numpy.median([2.1, 3.4, 1.9, 5.6]) = 2.75 (even n: mean of the middle two)
    close(describe(&X[..4]).median, 2.75, REL, "even median");
}

#[test]
fn describe_edge_cases() {
    // n = 0: everything None
    let d = describe(&[]);
    assert_eq!(d.n, 0);
    for v in [
        d.mean, d.std, d.sem, d.ci_low, d.ci_high, d.median, d.min, d.max,
    ] {
        assert_eq!(v, None);
    }
    // n = 1: mean/median/min/max defined, spread and CI None (not NaN)
    let d = describe(&[4.5]);
    assert_eq!(
        (d.n, d.mean, d.median, d.min, d.max),
        (1, Some(4.5), Some(4.5), Some(4.5), Some(4.5))
    );
    assert_eq!(
        (d.std, d.sem, d.ci_low, d.ci_high),
        (None, None, None, None)
    );
    // n = 2: scipy.stats.t.interval(0.95, 1, loc=1.5, scale=scipy.stats.sem([1.0, 2.0]))
    let d = describe(&[1.0, 2.0]);
    close(d.ci_low, -4.853102368087347, REL, "n=2 ci_low");
    close(d.ci_high, 7.853102368087347, REL, "n=2 ci_high");
    // all equal: std 0 and a zero-width CI at the mean
    let d = describe(&[3.25; 5]);
    assert_eq!((d.std, d.sem), (Some(0.0), Some(0.0)));
    assert_eq!((d.ci_low, d.ci_high), (Some(3.25), Some(3.25)));
    assert_eq!(d.half_width(), Some(0.0));
    // all null / non-finite: behaves as n = 0
    let c = clean_options(&[None, Some(f64::NAN), None, Some(f64::INFINITY)]);
    assert_eq!((c.n, c.n_valid), (4, 0));
    assert_eq!(describe(&c.values).mean, None);
    // non-finite values slipping through are ignored
    let d = describe(&[1.0, f64::NAN, 2.0, f64::NEG_INFINITY]);
    assert_eq!(d.n, 2);
    close(d.mean, 1.5, REL, "mean ignoring NaN");
    // invalid level: CI None, the rest defined
    let d = describe_at(&X, 1.5);
    assert_eq!((d.ci_low, d.ci_high), (None, None));
    assert!(d.std.is_some());
}

#[test]
fn clean_helpers() {
    let c = clean_options(&[Some(1.0), None, Some(f64::NAN), Some(3.0)]);
    assert_eq!((c.n, c.n_valid, c.values.clone()), (4, 2, vec![1.0, 3.0]));
    let c = clean(&[1.0, f64::NAN, 2.0]);
    assert_eq!((c.n, c.n_valid), (3, 2));
    let p = complete_pairs(&[
        (Some(1.0), Some(2.0)),
        (None, Some(1.0)),
        (Some(3.0), Some(f64::NAN)),
        (Some(4.0), Some(5.0)),
    ]);
    assert_eq!(p, vec![(1.0, 2.0), (4.0, 5.0)]);
}

// ---------------------------------------------------------------- proportions

#[test]
fn wilson_matches_scipy() {
    let cases = [
        // scipy.stats.binomtest(7, 20).proportion_ci(0.95, method='wilson')
        (7, 20, 0.95, 0.1811918241010821, 0.5671457233147637),
        // scipy.stats.binomtest(0, 10).proportion_ci(0.95, method='wilson')
        (0, 10, 0.95, 0.0, 0.27753279986288926),
        // scipy.stats.binomtest(10, 10).proportion_ci(0.95, method='wilson')
        (10, 10, 0.95, 0.7224672001371109, 1.0),
        // scipy.stats.binomtest(3, 50).proportion_ci(0.90, method='wilson')
        (3, 50, 0.90, 0.024231257031218402, 0.1409419464606993),
        // scipy.stats.binomtest(1, 1).proportion_ci(0.99, method='wilson')
        (1, 1, 0.99, 0.13097754328018596, 1.0),
    ];
    for (k, n, lvl, lo, hi) in cases {
        let w = wilson(k, n, lvl);
        close(w.ci_low, lo, REL, &format!("wilson lo {k}/{n}"));
        close(w.ci_high, hi, REL, &format!("wilson hi {k}/{n}"));
        close(w.p_hat, k as f64 / n as f64, REL, "p_hat");
    }
    let w = wilson(0, 0, 0.95);
    assert_eq!((w.p_hat, w.ci_low, w.ci_high), (None, None, None));
    let w = wilson(5, 3, 0.95);
    assert_eq!((w.p_hat, w.ci_low, w.ci_high), (None, None, None));
    let (n, p) = proportion_of(&[Some(true), None, Some(false), Some(true)], 0.95);
    assert_eq!((n, p.k, p.n), (4, 2, 3));
}

// ---------------------------------------------------------------- Welch and paired t

const A: [f64; 6] = [12.1, 14.3, 11.8, 13.5, 12.9, 15.2];
const B: [f64; 8] = [15.8, 19.2, 13.1, 21.4, 17.7, 16.3, 22.5, 18.0];

#[test]
fn welch_matches_scipy() {
    // r = scipy.stats.ttest_ind(B, A, equal_var=False)   (b − a sign)
    let w = welch(&A, &B, 0.95);
    close(w.diff, 4.6999999999999975, REL, "diff"); // numpy.mean(B) - numpy.mean(A)
    close(w.t, 3.9092404753000616, REL, "t"); // r.statistic
    close(w.df, 9.997375759110007, REL, "df"); // r.df
    close(w.p, 0.0029183327259071213, REL, "p"); // r.pvalue
    // r.confidence_interval(0.95)
    close(w.ci_low, 2.021058837205876, REL, "ci_low");
    close(w.ci_high, 7.378941162794119, REL, "ci_high");
    // r.confidence_interval(0.99)
    let w99 = welch(&A, &B, 0.99);
    close(w99.ci_low, 0.8894240782563676, REL, "ci99 low");
    close(w99.ci_high, 8.510575921743627, REL, "ci99 high");
    // swapping the groups flips the sign, keeps p
    let r = welch(&B, &A, 0.95);
    close(r.t, -3.9092404753000616, REL, "swapped t");
    close(r.p, 0.0029183327259071213, REL, "swapped p");
}

#[test]
fn welch_degenerate_cases() {
    // n < 2 in one group: diff defined, inference None
    let w = welch(&[1.0], &[2.0, 3.0], 0.95);
    assert_eq!(w.diff, Some(1.5));
    assert_eq!(
        (w.se, w.t, w.df, w.p, w.ci_low, w.ci_high),
        (None, None, None, None, None, None)
    );
    // empty group
    let w = welch(&[], &[2.0, 3.0], 0.95);
    assert_eq!((w.diff, w.t), (None, None));
    // zero variance in both groups, different means: t would be infinite → None
    let w = welch(&[1.0, 1.0, 1.0], &[2.0, 2.0], 0.95);
    assert_eq!(w.diff, Some(1.0));
    assert_eq!(w.se, Some(0.0));
    assert_eq!(
        (w.t, w.df, w.p, w.ci_low, w.ci_high),
        (None, None, None, None, None)
    );
    // zero variance, equal means: 0/0 → None
    let w = welch(&[2.0, 2.0], &[2.0, 2.0, 2.0], 0.95);
    assert_eq!((w.diff, w.t, w.p), (Some(0.0), None, None));
    // zero variance in one group only: df = n_other − 1, everything defined
    let w = welch(&[1.0, 1.0, 1.0], &[2.0, 3.0, 4.0], 0.95);
    close(w.df, 2.0, REL, "df one-sided zero var");
    // scipy.stats.ttest_ind([2, 3, 4], [1, 1, 1], equal_var=False).pvalue = 0.07417990022744854
    close(w.p, 0.07417990022744854, REL, "p one-sided zero var");
}

const PA: [f64; 8] = [10.2, 11.5, 9.8, 12.0, 10.9, 11.1, 10.4, 12.3];
const PB: [f64; 8] = [10.9, 11.9, 10.6, 12.1, 11.8, 11.0, 11.3, 13.0];

#[test]
fn paired_matches_scipy() {
    let pairs: Vec<(f64, f64)> = PA.iter().copied().zip(PB.iter().copied()).collect();
    // r = scipy.stats.ttest_rel(PB, PA)
    let p = paired(&pairs, 0.95);
    assert_eq!(p.n_pairs, 8);
    close(p.mean_diff, 0.55, REL, "mean diff"); // numpy.mean(PB - PA)
    close(p.t, 4.115823125451336, REL, "t"); // r.statistic
    close(p.df, 7.0, REL, "df"); // r.df
    close(p.p, 0.004483006340349031, REL, "p"); // r.pvalue
    // r.confidence_interval(0.95)
    close(p.ci_low, 0.23401379293153785, REL, "ci_low");
    close(p.ci_high, 0.8659862070684623, REL, "ci_high");
    // pairs with a missing member are dropped: same result with extra incomplete pairs
    let mut with_gaps: Vec<(Option<f64>, Option<f64>)> =
        pairs.iter().map(|&(a, b)| (Some(a), Some(b))).collect();
    with_gaps.push((None, Some(100.0)));
    with_gaps.push((Some(-5.0), None));
    let q = paired(&complete_pairs(&with_gaps), 0.95);
    assert_eq!(q.n_pairs, 8);
    close(q.t, 4.115823125451336, REL, "t with gaps");
    let r = paired(&[(1.0, 2.0), (f64::NAN, 3.0), (2.0, 4.0), (3.0, 5.5)], 0.95);
    assert_eq!(r.n_pairs, 3);
}

#[test]
fn paired_degenerate_cases() {
    let p = paired(&[], 0.95);
    assert_eq!((p.n_pairs, p.mean_diff, p.t), (0, None, None));
    let p = paired(&[(1.0, 3.0)], 0.95);
    assert_eq!(
        (p.mean_diff, p.std_diff, p.t, p.df, p.ci_low),
        (Some(2.0), None, None, None, None)
    );
    // all differences equal: zero-width CI, t and p None (t infinite)
    let p = paired(&[(1.0, 2.0), (3.0, 4.0), (5.0, 6.0)], 0.95);
    assert_eq!((p.mean_diff, p.std_diff), (Some(1.0), Some(0.0)));
    assert_eq!((p.ci_low, p.ci_high), (Some(1.0), Some(1.0)));
    assert_eq!((p.t, p.p), (None, None));
}

// ---------------------------------------------------------------- Mann–Whitney

#[test]
fn mann_whitney_asymptotic_without_ties() {
    let a = [1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30, 2.01];
    let b = [
        0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.07, 3.17, 1.31, 0.42, 0.71,
    ];
    // r = scipy.stats.mannwhitneyu(a, b, method='asymptotic')
    let m = mann_whitney_with(&a, &b, MwMethod::Asymptotic);
    assert!(!m.ties);
    close(m.u_a, 83.0, REL, "U"); // r.statistic
    close(m.u_b, 110.0 - 83.0, REL, "U_b");
    close(m.p, 0.05280751141611358, REL, "p"); // r.pvalue
    // both n > 8: auto is asymptotic, as scipy.stats.mannwhitneyu(a, b)
    let auto = mann_whitney(&a, &b);
    assert_eq!(auto.method, MwMethod::Asymptotic);
    close(auto.p, 0.05280751141611358, REL, "auto p");
    // scipy.stats.mannwhitneyu(a, b, method='exact').pvalue = 0.0513444244094399
    let ex = mann_whitney_with(&a, &b, MwMethod::Exact);
    assert_eq!(ex.method, MwMethod::Exact);
    close(ex.p, 0.0513444244094399, REL, "exact p 10x11");
}

#[test]
fn mann_whitney_with_ties() {
    let a = [3.0, 5.0, 5.0, 6.0, 7.0, 7.0, 7.0, 9.0, 10.0, 12.0];
    let b = [1.0, 2.0, 3.0, 3.0, 5.0, 6.0, 6.0, 8.0, 2.0, 4.0, 5.0, 7.0];
    // r = scipy.stats.mannwhitneyu(a, b, method='asymptotic')
    let m = mann_whitney(&a, &b);
    assert!(m.ties);
    assert_eq!(m.method, MwMethod::Asymptotic);
    close(m.u_a, 94.5, REL, "U ties"); // r.statistic
    close(m.p, 0.02379162625645289, REL, "p ties"); // r.pvalue
    // Exact is refused with ties and falls back to the asymptotic p
    let e = mann_whitney_with(&a, &b, MwMethod::Exact);
    assert_eq!(e.method, MwMethod::Asymptotic);
    close(e.p, 0.02379162625645289, REL, "p ties exact fallback");
}

#[test]
fn mann_whitney_exact_small_samples() {
    let a = [1.1, 3.4, 2.2, 5.0, 4.1];
    let b = [6.3, 2.9, 7.7, 8.1, 5.5, 9.0, 4.6];
    // r = scipy.stats.mannwhitneyu(a, b)   (auto → exact: n_a ≤ 8, no ties)
    let m = mann_whitney(&a, &b);
    assert_eq!(m.method, MwMethod::Exact);
    close(m.u_a, 4.0, REL, "U small"); // r.statistic
    // r.pvalue = 0.030303030303030304; exact rational, so 1e-12
    close(m.p, 0.030303030303030304, 1e-12, "p small exact");
    // scipy.stats.mannwhitneyu(a, b, method='asymptotic').pvalue = 0.03475558435961616
    let s = mann_whitney_with(&a, &b, MwMethod::Asymptotic);
    close(s.p, 0.03475558435961616, REL, "p small asymptotic");
    // swapping the samples: U becomes n_a·n_b − U, p unchanged
    let r = mann_whitney(&b, &a);
    close(r.u_a, 31.0, REL, "U swapped");
    close(r.p, 0.030303030303030304, 1e-12, "p swapped");

    // one small, one large sample: scipy.stats.mannwhitneyu(la, lb, method='exact')
    let la = [0.5, 1.7, 2.2];
    let lb: Vec<f64> = (0..40)
        .map(|i| ((0.1 + 30.0 * i as f64 / 39.0 + 0.013) * 1e4).round() / 1e4)
        .collect();
    let m = mann_whitney(&la, &lb);
    assert_eq!(m.method, MwMethod::Exact);
    close(m.u_a, 7.0, REL, "U 3x40"); // r.statistic
    close(m.p, 0.005023904059638603, 1e-12, "p 3x40"); // r.pvalue

    // larger forced exact: ea = round(sin(1..=20)*10, 6), eb = round(cos(1..=23)*10 + 1, 6)
    // r = scipy.stats.mannwhitneyu(ea, eb, method='exact')
    let ea: Vec<f64> = (1..=20)
        .map(|i| ((i as f64).sin() * 10.0 * 1e6).round() / 1e6)
        .collect();
    let eb: Vec<f64> = (1..=23)
        .map(|i| (((i as f64).cos() * 10.0 + 1.0) * 1e6).round() / 1e6)
        .collect();
    let m = mann_whitney_with(&ea, &eb, MwMethod::Exact);
    assert_eq!(m.method, MwMethod::Exact);
    close(m.u_a, 228.0, REL, "U 20x23"); // r.statistic
    close(m.p, 0.9711745180676126, 1e-12, "p 20x23"); // r.pvalue
}

#[test]
fn mann_whitney_degenerate_cases() {
    let m = mann_whitney(&[], &[1.0, 2.0]);
    assert_eq!((m.u_a, m.p), (None, None));
    // every value tied: scipy.stats.mannwhitneyu([1, 1, 1], [1, 1]).pvalue = 1.0
    let m = mann_whitney(&[1.0, 1.0, 1.0], &[1.0, 1.0]);
    assert_eq!((m.u_a, m.z, m.p), (Some(3.0), None, Some(1.0)));
    // single values
    let m = mann_whitney(&[1.0], &[2.0]);
    assert_eq!(m.u_a, Some(0.0));
    // exact: P(U ≥ 1) = 1/2 for 1×1, doubled → 1
    assert_eq!(m.p, Some(1.0));
    let m = mann_whitney(&[f64::NAN, 1.0], &[2.0, f64::INFINITY]);
    assert_eq!((m.n_a, m.n_b), (1, 1));
}

#[test]
fn average_ranks_match_scipy() {
    // scipy.stats.rankdata([3, 1, 3, 2, 3]) = [4, 1, 4, 2, 4]
    let (r, ties) = average_ranks(&[3.0, 1.0, 3.0, 2.0, 3.0]);
    assert_eq!(r, vec![4.0, 1.0, 4.0, 2.0, 4.0]);
    assert_eq!(ties, vec![3]);
}

// ---------------------------------------------------------------- Holm

#[test]
fn holm_matches_statsmodels() {
    let pv = [0.01, 0.04, 0.03, 0.005, 0.2, 0.04];
    // statsmodels.stats.multitest.multipletests(pv, method='holm')[1]
    //   = [0.05, 0.12, 0.12, 0.03, 0.2, 0.12]
    let want = [0.05, 0.12, 0.12, 0.03, 0.2, 0.12];
    let got = holm(&pv.map(Some));
    for (g, w) in got.iter().zip(want) {
        close(*g, w, REL, "holm");
    }
    // multipletests([0.5, 0.9, 0.8], method='holm')[1] = [1.0, 1.0, 1.0] (capped)
    assert_eq!(holm(&[Some(0.5), Some(0.9), Some(0.8)]), vec![Some(1.0); 3]);
    // None / NaN pass through and are not counted in m:
    // multipletests([0.01, 0.04, 0.03], method='holm')[1] = [0.03, 0.06, 0.06]
    let got = holm(&[Some(0.01), None, Some(0.04), Some(f64::NAN), Some(0.03)]);
    assert_eq!(got[1], None);
    assert_eq!(got[3], None);
    close(got[0], 0.03, REL, "holm gap 0");
    close(got[2], 0.06, REL, "holm gap 2");
    close(got[4], 0.06, REL, "holm gap 4");
    assert!(holm(&[]).is_empty());
}

// ---------------------------------------------------------------- Spearman

#[test]
fn spearman_matches_scipy() {
    let sx = [
        0.0, 0.0, 0.0, 0.025, 0.025, 0.025, 0.05, 0.05, 0.05, 0.1, 0.1, 0.1,
    ];
    let sy = [1.2, 1.5, 1.2, 1.9, 1.4, 2.2, 2.0, 2.6, 1.9, 2.4, 3.1, 2.2];
    let pairs: Vec<(f64, f64)> = sx.iter().copied().zip(sy.iter().copied()).collect();
    // r = scipy.stats.spearmanr(sx, sy)
    let s = spearman(&pairs);
    close(s.rho, 0.835673980196737, REL, "rho ties"); // r.statistic
    close(s.p, 0.0007111761453970515, REL, "p ties"); // r.pvalue
    // r = scipy.stats.spearmanr([1, 2, 3, 4, 5], [5, 6, 7, 8, 7])
    let s = spearman(&[(1.0, 5.0), (2.0, 6.0), (3.0, 7.0), (4.0, 8.0), (5.0, 7.0)]);
    close(s.rho, 0.8207826816681233, REL, "rho2");
    close(s.p, 0.08858700531354384, REL, "p2");
    // scipy.stats.spearmanr([1, 2, 3], [1, 2, 3]) = (1.0, 0.0)
    let s = spearman(&[(1.0, 1.0), (2.0, 2.0), (3.0, 3.0)]);
    assert_eq!((s.rho, s.p), (Some(1.0), Some(0.0)));
}

#[test]
fn spearman_degenerate_cases() {
    assert_eq!(spearman(&[(1.0, 2.0), (2.0, 3.0)]).rho, None); // n < 3
    let s = spearman(&[(1.0, 2.0), (1.0, 3.0), (1.0, 4.0)]); // constant x
    assert_eq!((s.rho, s.p), (None, None));
    let s = spearman(&[(1.0, 2.0), (2.0, 2.0), (3.0, 2.0)]); // constant y
    assert_eq!((s.rho, s.p), (None, None));
    let s = spearman(&[(1.0, 2.0), (f64::NAN, 2.0), (2.0, 3.0)]);
    assert_eq!((s.n, s.rho), (2, None));
}

// ---------------------------------------------------------------- Hedges' g

#[test]
fn hedges_g_matches_hand_formula() {
    // Python: n1, n2 = 6, 8; dfp = 12
    //   sp = sqrt(((n1-1)*var(A, ddof=1) + (n2-1)*var(B, ddof=1)) / dfp) = 2.4762202379163822
    //   d = (mean(B) - mean(A)) / sp = 1.8980541100636577
    //   J = exp(gammaln(dfp/2) - gammaln((dfp-1)/2)) / sqrt(dfp/2) = 0.9359418229064747
    //   g = J*d = 1.7764682237481062
    let h = hedges_g(&A, &B);
    close(h.pooled_sd, 2.4762202379163822, REL, "pooled sd");
    close(h.d, 1.8980541100636577, REL, "d");
    close(h.j, 0.9359418229064747, REL, "J");
    close(h.g, 1.7764682237481062, REL, "g");
    // the approximation 1 - 3/(4*(n1+n2) - 9) = 0.9361702127659575 is within 3e-4
    close(h.j, 0.9361702127659575, 3e-4, "J approx");
    // sign: a vs b swapped flips g
    close(hedges_g(&B, &A).g, -1.7764682237481062, REL, "g swapped");
}

#[test]
fn hedges_g_degenerate_cases() {
    let h = hedges_g(&[1.0, 1.0], &[2.0, 2.0]); // zero pooled SD, different means
    assert_eq!((h.pooled_sd, h.d, h.g), (Some(0.0), None, None));
    let h = hedges_g(&[1.0], &[2.0]);
    assert_eq!((h.d, h.g), (None, None));
    let h = hedges_g(&[1.0], &[2.0, 3.0]); // ν = 1: d defined, J(1) = 0 is not a correction
    assert!(h.d.is_some());
    assert_eq!((h.j, h.g), (None, None));
    assert_eq!(hedges_g(&[], &[1.0, 2.0, 3.0]).d, None);
}

// ---------------------------------------------------------------- Monte-Carlo error

#[test]
fn mc_error_matches_scipy() {
    let walls = [10.0, 12.0, 11.0, 9.0, 10.0, 13.0, 11.0];
    let runs: Vec<(f64, f64)> = X.iter().copied().zip(walls).collect();
    let e = mc_error(&runs, Some(0.25), 0.95);
    assert_eq!((e.runs, e.n), (7, 7));
    // scipy.stats.t.ppf(0.975, 6) * scipy.stats.sem(x) = 1.1792107112150874
    close(e.half_width, 1.1792107112150874, REL, "half width");
    // s = numpy.std(x, ddof=1); h(N) = scipy.stats.t.ppf(0.975, N-1)*s/sqrt(N)
    // smallest N with h(N) <= 1.1792107112150874/2 is 21 (the plain 4n rule says 28)
    assert_eq!(e.seeds_to_halve, Some(21));
    assert_eq!(e.more_seeds_to_halve, Some(14));
    close(e.mean_wall_s, 76.0 / 7.0, REL, "mean wall");
    close(e.more_wall_s_to_halve, 14.0 * 76.0 / 7.0, REL, "more wall");
    // smallest N with h(N) <= 0.25 is 103
    assert_eq!(e.seeds_for_target, Some(103));
    assert_eq!(
        seeds_for_half_width(1.2750350135248387, 0.25, 0.95),
        Some(103)
    );
    // a target already met: fewer seeds than we have
    assert!(mc_error(&runs, Some(10.0), 0.95).seeds_for_target.unwrap() <= 7);

    let series = half_width_series(&runs, 0.95);
    assert_eq!(series.len(), 7);
    assert_eq!(series[0].half_width, None);
    close(Some(series[0].cum_wall_s), 10.0, REL, "cum wall 0");
    // scipy.stats.t.ppf(0.975, 2) * scipy.stats.sem(x[:3]) = 2.023212869025479
    close(series[2].half_width, 2.023212869025479, REL, "series hw 3");
    close(Some(series[2].cum_wall_s), 33.0, REL, "cum wall 3");
    close(series[6].half_width, 1.1792107112150874, REL, "series hw 7");
    close(Some(series[6].cum_wall_s), 76.0, REL, "cum wall 7");
}

#[test]
fn mc_error_edge_cases() {
    let e = mc_error(&[], Some(1.0), 0.95);
    assert_eq!(
        (e.n, e.half_width, e.seeds_to_halve, e.mean_wall_s),
        (0, None, None, None)
    );
    let e = mc_error(&[(1.0, 5.0)], None, 0.95);
    assert_eq!((e.half_width, e.seeds_to_halve), (None, None));
    // all equal: half-width 0, nothing more needed
    let e = mc_error(&[(2.0, 1.0), (2.0, 1.0), (2.0, 1.0)], Some(0.1), 0.95);
    assert_eq!(
        (e.half_width, e.seeds_to_halve, e.more_seeds_to_halve),
        (Some(0.0), Some(3), Some(0))
    );
    assert_eq!(e.seeds_for_target, Some(2));
    // a missing value still costs wall time
    let s = half_width_series(&[(1.0, 2.0), (f64::NAN, 3.0), (2.0, f64::NAN)], 0.95);
    assert_eq!((s[1].n, s[1].cum_wall_s), (1, 5.0));
    assert_eq!((s[2].n, s[2].cum_wall_s), (2, 5.0));
    // absurd targets give None, not a hang or overflow
    assert_eq!(seeds_for_half_width(1.0, 1e-300, 0.95), None);
    assert_eq!(seeds_for_half_width(1.0, 0.0, 0.95), None);
    assert_eq!(seeds_for_half_width(f64::NAN, 0.1, 0.95), None);
}

// ---------------------------------------------------------------- robustness

fn ok(v: Option<f64>) -> bool {
    v.is_none_or(f64::is_finite)
}

#[test]
fn extreme_inputs_give_finite_or_none() {
    let big = [1e308, -1e308, 1e308];
    let d = describe(&big);
    assert!(
        [d.mean, d.std, d.sem, d.ci_low, d.ci_high, d.median]
            .into_iter()
            .all(ok)
    );
    assert_eq!(d.std, None); // the variance overflows: None, not a bogus 0
    let w = welch(&[1e308, -1e308], &[1e308, 0.0], 0.95);
    assert!(
        [w.diff, w.se, w.t, w.df, w.p, w.ci_low, w.ci_high]
            .into_iter()
            .all(ok)
    );
    let h = hedges_g(&[1e308, -1e308], &[1.0, 2.0]);
    assert!([h.pooled_sd, h.d, h.g].into_iter().all(ok));
    let e = mc_error(&[(1.0, 1.0), (1e308, 1.0), (-1e308, 1.0)], Some(1.0), 0.95);
    assert_eq!(e.half_width, None);
    assert!(
        half_width_series(&[(1e308, 1.0), (-1e308, 1.0), (1e308, 1.0)], 0.95)
            .iter()
            .all(|p| ok(p.half_width) && ok(p.mean))
    );
    let s = spearman(&[(1.0, 1e308), (2.0, -1e308), (3.0, 0.0)]);
    assert!(ok(s.rho) && ok(s.p));
    let w = wilson(u64::MAX, u64::MAX, 0.95);
    assert!(ok(w.ci_low) && ok(w.ci_high));
    // huge and tiny t and df
    for (t, df) in [
        (1e300, 1e-3),
        (1e-300, 1e10),
        (50.0, 1e9),
        (3.0, 0.01),
        (1e200, 1.0),
    ] {
        let p = t_two_sided_p(t, df);
        assert!(
            p.is_some_and(|p| (0.0..=1.0).contains(&p)),
            "p({t}, {df}) = {p:?}"
        );
    }
    for (p, df) in [
        (1e-300, 0.5),
        (1.0 - 1e-16, 0.5),
        (0.975, 1e-3),
        (0.975, 1e300),
        (1e-10, 2.0),
    ] {
        assert!(ok(t_quantile(p, df)), "q({p}, {df})");
    }
    // one small and one large sample: exact would need > 1e6 cells → asymptotic
    let big_b: Vec<f64> = (0..400_000).map(|i| i as f64 + 0.5).collect();
    let m = mann_whitney(&[1.0, 2.0, 3.0], &big_b);
    assert_eq!(m.method, MwMethod::Asymptotic);
    assert!(m.p.is_some_and(|p| p > 0.0 && p <= 1.0));
    // an invalid level gives no intervals anywhere, and no panic
    for level in [0.0, 1.0, -0.5, f64::NAN, 2.0] {
        assert_eq!(describe_at(&X, level).ci_low, None);
        assert_eq!(welch(&A, &B, level).ci_low, None);
        assert_eq!(wilson(3, 10, level).ci_low, None);
        assert_eq!(
            mc_error(&[(1.0, 1.0), (2.0, 1.0)], None, level).half_width,
            None
        );
    }
}
