//! Two-sample Welch t and paired t comparisons.
//!
//! Sign convention: every difference is **b − a** (second group minus first), so a
//! positive difference / t means group b has the larger mean. In pdstudy, a is the lower
//! heterogeneity level and b the higher one.

use super::describe::mean_var;
use super::dist::{finite, t_critical, t_two_sided_p};

/// Welch (unequal-variance) two-sample comparison of b against a.
#[derive(Debug, Clone, PartialEq)]
pub struct Welch {
    /// Finite values in a.
    pub n_a: usize,
    /// Finite values in b.
    pub n_b: usize,
    /// Mean of a (n_a ≥ 1).
    pub mean_a: Option<f64>,
    /// Mean of b (n_b ≥ 1).
    pub mean_b: Option<f64>,
    /// mean_b − mean_a (both n ≥ 1).
    pub diff: Option<f64>,
    /// Standard error √(s_a²/n_a + s_b²/n_b) (both n ≥ 2).
    pub se: Option<f64>,
    /// Lower end of diff ± t_{(1+level)/2, df}·se.
    pub ci_low: Option<f64>,
    /// Upper end of the interval.
    pub ci_high: Option<f64>,
    /// Welch t = diff/se (`None` when se = 0, whether or not the means differ).
    pub t: Option<f64>,
    /// Welch–Satterthwaite degrees of freedom (`None` when se = 0: 0/0).
    pub df: Option<f64>,
    /// Two-sided p-value of t with df degrees of freedom.
    pub p: Option<f64>,
    /// Confidence level of the interval.
    pub level: f64,
}

/// Welch's t-test of b against a (as `scipy.stats.ttest_ind(b, a, equal_var=False)`; note
/// the argument order for the sign), with a Welch–Satterthwaite CI for mean_b − mean_a.
///
/// Non-finite values are ignored. Degenerate cases: either group with n < 2 → se, CI, t,
/// df, p `None` (diff is still given when both n ≥ 1); both groups with zero variance →
/// se = 0, df is 0/0 and t is ±∞ or 0/0, so CI, t, df and p are all `None` (a table cannot
/// hold an infinite t). One zero-variance group is fine (df = n_other − 1).
pub fn welch(a: &[f64], b: &[f64], level: f64) -> Welch {
    let a: Vec<f64> = a.iter().copied().filter(|x| x.is_finite()).collect();
    let b: Vec<f64> = b.iter().copied().filter(|x| x.is_finite()).collect();
    let (mean_a, var_a) = mean_var(&a);
    let (mean_b, var_b) = mean_var(&b);
    let diff = match (mean_a, mean_b) {
        (Some(ma), Some(mb)) => finite(mb - ma),
        _ => None,
    };
    let mut out = Welch {
        n_a: a.len(),
        n_b: b.len(),
        mean_a,
        mean_b,
        diff,
        se: None,
        ci_low: None,
        ci_high: None,
        t: None,
        df: None,
        p: None,
        level,
    };
    let (Some(d), Some(va), Some(vb)) = (diff, var_a, var_b) else {
        return out;
    };
    let na = a.len() as f64;
    let nb = b.len() as f64;
    let qa = va / na;
    let qb = vb / nb;
    let se2 = qa + qb;
    out.se = finite(se2.sqrt());
    if !(se2 > 0.0 && se2.is_finite()) {
        return out;
    }
    let se = se2.sqrt();
    let df = finite(se2 * se2 / (qa * qa / (na - 1.0) + qb * qb / (nb - 1.0)));
    out.df = df;
    out.t = finite(d / se);
    if let Some(df) = df {
        out.p = out.t.and_then(|t| t_two_sided_p(t, df));
        // t_critical is None for an invalid level
        if let Some(h) = t_critical(level, df).and_then(|c| finite(c * se)) {
            out.ci_low = finite(d - h);
            out.ci_high = finite(d + h);
        }
    }
    out
}

/// Paired t comparison on aligned pairs (a_i, b_i), differences d_i = b_i − a_i.
#[derive(Debug, Clone, PartialEq)]
pub struct Paired {
    /// Complete (both finite) pairs used.
    pub n_pairs: usize,
    /// Mean of b_i − a_i (n ≥ 1).
    pub mean_diff: Option<f64>,
    /// Sample standard deviation of the differences (n ≥ 2).
    pub std_diff: Option<f64>,
    /// Standard error std_diff/√n (n ≥ 2).
    pub se: Option<f64>,
    /// Lower end of mean_diff ± t_{(1+level)/2, n−1}·se (zero width when all d_i equal).
    pub ci_low: Option<f64>,
    /// Upper end of the interval.
    pub ci_high: Option<f64>,
    /// t = mean_diff/se (`None` when se = 0).
    pub t: Option<f64>,
    /// n − 1 (n ≥ 2).
    pub df: Option<f64>,
    /// Two-sided p-value (`None` when se = 0).
    pub p: Option<f64>,
    /// Confidence level of the interval.
    pub level: f64,
}

/// Paired t-test of b against a on aligned pairs `(a_i, b_i)` (as
/// `scipy.stats.ttest_rel(b, a)`); pairs with a non-finite member are dropped (see
/// [`super::describe::complete_pairs`] for `Option` columns).
///
/// n < 2 → std, se, CI, t, df, p `None`. All differences equal (se = 0) → t and p `None`
/// (t would be ±∞ or 0/0), while the CI is the zero-width interval at mean_diff, as for
/// [`super::describe::describe_at`] of the differences.
pub fn paired(pairs: &[(f64, f64)], level: f64) -> Paired {
    let d: Vec<f64> = pairs
        .iter()
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(a, b)| b - a)
        .filter(|x| x.is_finite())
        .collect();
    let n = d.len();
    let (mean, var) = mean_var(&d);
    let std = var.and_then(|v| finite(v.sqrt()));
    let se = std.and_then(|s| finite(s / (n as f64).sqrt()));
    let mut out = Paired {
        n_pairs: n,
        mean_diff: mean,
        std_diff: std,
        se,
        ci_low: None,
        ci_high: None,
        t: None,
        df: None,
        p: None,
        level,
    };
    let (Some(m), Some(se)) = (mean, se) else {
        return out;
    };
    let df = n as f64 - 1.0;
    out.df = Some(df);
    // t_critical is None for an invalid level
    if let Some(h) = t_critical(level, df).and_then(|c| finite(c * se)) {
        out.ci_low = finite(m - h);
        out.ci_high = finite(m + h);
    }
    if se > 0.0 {
        out.t = finite(m / se);
        out.p = out.t.and_then(|t| t_two_sided_p(t, df));
    }
    out
}

/// One-sample t comparison of a sample against an exact reference value μ₀ (e.g. the
/// random runs of a heterogeneity level against the one deterministic run at M = 0,
/// SPEC §5), on the differences d_i = x_i − μ₀.
#[derive(Debug, Clone, PartialEq)]
pub struct OneSampleT {
    /// Finite values used.
    pub n: usize,
    /// Mean of the sample (n ≥ 1).
    pub mean: Option<f64>,
    /// mean − μ₀ (n ≥ 1).
    pub diff: Option<f64>,
    /// Sample standard deviation (n ≥ 2).
    pub std: Option<f64>,
    /// Standard error std/√n (n ≥ 2).
    pub se: Option<f64>,
    /// Lower end of diff ± t_{(1+level)/2, n−1}·se (zero width when all values are equal).
    pub ci_low: Option<f64>,
    /// Upper end of the interval.
    pub ci_high: Option<f64>,
    /// t = diff/se (`None` when se = 0).
    pub t: Option<f64>,
    /// n − 1 (n ≥ 2).
    pub df: Option<f64>,
    /// Two-sided p-value (`None` when se = 0).
    pub p: Option<f64>,
    /// Confidence level of the interval.
    pub level: f64,
}

/// One-sample t-test of `xs` against the exact value `mu0` (as
/// `scipy.stats.ttest_1samp(xs, mu0)`; the interval is its `confidence_interval(level)`
/// shifted by −μ₀, i.e. a CI for mean − μ₀).
///
/// Non-finite values in `xs` are ignored; a non-finite `mu0` gives every statistic
/// `None`. n < 2 → std, se, CI, t, df, p `None`. All values equal (se = 0) → t and p
/// `None` (t would be ±∞ or 0/0) and a zero-width CI at diff, as for [`paired`], which
/// this equals on the pairs (μ₀, x_i).
pub fn one_sample_t(xs: &[f64], mu0: f64, level: f64) -> OneSampleT {
    let x: Vec<f64> = if mu0.is_finite() {
        xs.iter().copied().filter(|x| x.is_finite()).collect()
    } else {
        Vec::new()
    };
    let pairs: Vec<(f64, f64)> = x.iter().map(|&v| (mu0, v)).collect();
    let d = paired(&pairs, level);
    let mean = if d.n_pairs == x.len() {
        super::describe::mean_var(&x).0
    } else {
        None // a difference overflowed: the sample is not usable as given
    };
    OneSampleT {
        n: d.n_pairs,
        mean,
        diff: d.mean_diff,
        std: d.std_diff,
        se: d.se,
        ci_low: d.ci_low,
        ci_high: d.ci_high,
        t: d.t,
        df: d.df,
        p: d.p,
        level,
    }
}
