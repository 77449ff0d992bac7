//! Proportions (e.g. the fraction of runs that `branched`) with a Wilson score interval.

use super::dist::{finite, z_critical};

/// k successes out of n trials with a Wilson score interval.
#[derive(Debug, Clone, PartialEq)]
pub struct Proportion {
    /// Successes.
    pub k: u64,
    /// Trials (valid, non-null observations).
    pub n: u64,
    /// Point estimate k/n (`None` when n = 0 or k > n).
    pub p_hat: Option<f64>,
    /// Lower end of the Wilson interval.
    pub ci_low: Option<f64>,
    /// Upper end of the Wilson interval.
    pub ci_high: Option<f64>,
    /// Confidence level.
    pub level: f64,
}

/// Wilson score interval (no continuity correction) for k successes in n trials:
/// centre = (k + z²/2)/(n + z²), half = z/(n + z²)·√(k(n−k)/n + z²/4), z = Φ⁻¹((1+level)/2);
/// the ends are clamped to [0, 1] and set to exactly 0 when k = 0 and 1 when k = n (as
/// `scipy.stats.binomtest(k, n).proportion_ci(level, method='wilson')`).
/// n = 0, k > n or an invalid level → `None` (p_hat is still given when n > 0, k ≤ n).
pub fn wilson(k: u64, n: u64, level: f64) -> Proportion {
    let mut out = Proportion {
        k,
        n,
        p_hat: None,
        ci_low: None,
        ci_high: None,
        level,
    };
    if n == 0 || k > n {
        return out;
    }
    let nf = n as f64;
    let kf = k as f64;
    out.p_hat = finite(kf / nf);
    let Some(z) = z_critical(level) else {
        return out;
    };
    let z2 = z * z;
    let denom = nf + z2;
    let centre = (kf + 0.5 * z2) / denom;
    let half = z / denom * (kf * (nf - kf) / nf + 0.25 * z2).sqrt();
    let lo = if k == 0 {
        0.0
    } else {
        (centre - half).clamp(0.0, 1.0)
    };
    let hi = if k == n {
        1.0
    } else {
        (centre + half).clamp(0.0, 1.0)
    };
    out.ci_low = finite(lo);
    out.ci_high = finite(hi);
    out
}

/// Proportion of `true` among the non-null flags, with a Wilson interval; returns the
/// number of entries (including nulls) alongside.
pub fn proportion_of(flags: &[Option<bool>], level: f64) -> (usize, Proportion) {
    let n = flags.iter().flatten().count() as u64;
    let k = flags.iter().flatten().filter(|&&b| b).count() as u64;
    (flags.len(), wilson(k, n, level))
}
