//! Descriptive statistics of one sample: n, mean, std, sem, t-based CI, median, min, max.

use super::dist::{finite, t_critical, valid_level};

/// Default confidence level of every interval in this module (95 %).
pub const DEFAULT_LEVEL: f64 = 0.95;

/// The finite values of a column together with how many entries it had.
#[derive(Debug, Clone, PartialEq)]
pub struct Cleaned {
    /// The finite values, in input order.
    pub values: Vec<f64>,
    /// Number of entries in the input (including nulls and non-finite values).
    pub n: usize,
    /// Number of finite values kept (`values.len()`).
    pub n_valid: usize,
}

/// Keep the finite values of `xs` (drops NaN and ±∞).
pub fn clean(xs: &[f64]) -> Cleaned {
    let values: Vec<f64> = xs.iter().copied().filter(|x| x.is_finite()).collect();
    Cleaned {
        n: xs.len(),
        n_valid: values.len(),
        values,
    }
}

/// Keep the finite, non-null values of `xs` (drops `None`, NaN and ±∞).
pub fn clean_options(xs: &[Option<f64>]) -> Cleaned {
    let values: Vec<f64> = xs
        .iter()
        .flatten()
        .copied()
        .filter(|x| x.is_finite())
        .collect();
    Cleaned {
        n: xs.len(),
        n_valid: values.len(),
        values,
    }
}

/// Keep the pairs whose two members are both present and finite (for paired tests and
/// Spearman ρ); a pair with either member missing is dropped.
pub fn complete_pairs(pairs: &[(Option<f64>, Option<f64>)]) -> Vec<(f64, f64)> {
    pairs
        .iter()
        .filter_map(|&(a, b)| match (a, b) {
            (Some(a), Some(b)) if a.is_finite() && b.is_finite() => Some((a, b)),
            _ => None,
        })
        .collect()
}

/// Summary of one sample. Every statistic is `None` where it is undefined, never NaN.
#[derive(Debug, Clone, PartialEq)]
pub struct Describe {
    /// Number of finite values used.
    pub n: usize,
    /// Arithmetic mean (n ≥ 1).
    pub mean: Option<f64>,
    /// Sample standard deviation with the n − 1 denominator (n ≥ 2).
    pub std: Option<f64>,
    /// Standard error of the mean, std/√n (n ≥ 2).
    pub sem: Option<f64>,
    /// Lower end of the t interval mean ± t_{(1+level)/2, n−1}·sem (n ≥ 2).
    pub ci_low: Option<f64>,
    /// Upper end of the t interval (n ≥ 2).
    pub ci_high: Option<f64>,
    /// Median (mean of the two middle values when n is even; n ≥ 1).
    pub median: Option<f64>,
    /// Smallest value (n ≥ 1).
    pub min: Option<f64>,
    /// Largest value (n ≥ 1).
    pub max: Option<f64>,
    /// Confidence level of the interval.
    pub level: f64,
}

impl Describe {
    /// Half-width of the confidence interval (t·sem), when defined.
    pub fn half_width(&self) -> Option<f64> {
        match (self.ci_low, self.ci_high) {
            (Some(lo), Some(hi)) => finite(0.5 * (hi - lo)),
            _ => None,
        }
    }
}

/// Mean and sample variance (n − 1) by Welford's algorithm; `None` for an empty slice,
/// variance `None` when n < 2. Values are assumed finite.
pub(crate) fn mean_var(xs: &[f64]) -> (Option<f64>, Option<f64>) {
    if xs.is_empty() {
        return (None, None);
    }
    let mut mean = 0.0;
    let mut m2 = 0.0;
    for (i, &x) in xs.iter().enumerate() {
        let d = x - mean;
        mean += d / (i as f64 + 1.0);
        m2 += d * (x - mean);
    }
    if !(mean.is_finite() && m2.is_finite()) {
        return (None, None); // overflow (values near ±f64::MAX)
    }
    let var = if xs.len() >= 2 {
        finite((m2 / (xs.len() as f64 - 1.0)).max(0.0))
    } else {
        None
    };
    (Some(mean), var)
}

/// [`describe_at`] with the default 95 % level.
pub fn describe(xs: &[f64]) -> Describe {
    describe_at(xs, DEFAULT_LEVEL)
}

/// Describe a sample at confidence `level` (in (0, 1); otherwise the CI is `None`).
///
/// Non-finite values are ignored (the caller is expected to drop them first; see
/// [`clean`]). n = 0 → every statistic `None`; n = 1 → std, sem and CI `None`;
/// all values equal → std = 0 and a CI of zero width at the mean.
pub fn describe_at(xs: &[f64], level: f64) -> Describe {
    let mut v: Vec<f64> = xs.iter().copied().filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    let (mean, var) = mean_var(&v);
    let std = var.and_then(|s2| finite(s2.sqrt()));
    let sem = std.and_then(|s| finite(s / (n as f64).sqrt()));
    let (ci_low, ci_high) = match (mean, sem) {
        (Some(m), Some(se)) if valid_level(level) => {
            match t_critical(level, n as f64 - 1.0).map(|t| t * se) {
                Some(h) => (finite(m - h), finite(m + h)),
                None => (None, None),
            }
        }
        _ => (None, None),
    };
    let median = if n == 0 {
        None
    } else if n % 2 == 1 {
        Some(v[n / 2])
    } else {
        finite(0.5 * (v[n / 2 - 1] + v[n / 2]))
    };
    Describe {
        n,
        mean,
        std,
        sem,
        ci_low,
        ci_high,
        median,
        min: v.first().copied(),
        max: v.last().copied(),
        level,
    }
}
