//! Monte-Carlo error of a mean against the number of seeds and run time.
//!
//! The CI half-width of a mean is h(n) = t_{(1+level)/2, n−1}·s/√n. Treating the sample
//! SD s as fixed, reaching a target h* needs about n·(h/h*)² seeds, and halving h about
//! 4n. That ignores the t quantile shrinking with n, so [`mc_error`] refines it: it returns
//! the smallest N ≥ 2 with t_{(1+level)/2, N−1}·s/√N ≤ h* (bisection upwards from the
//! normal-quantile bound (z·s/h*)²). For small n this is far fewer than 4n: at 95 %,
//! halving needs 5 seeds from n = 3, 13 from 5, 33 from 10, 73 from 20, 193 from 50.
//! s itself is an estimate, so these are expectations, not guarantees.

use super::describe::mean_var;
use super::dist::{finite, t_critical, valid_level, z_critical};

/// Current Monte-Carlo error of a mean and the seeds needed to shrink it.
#[derive(Debug, Clone, PartialEq)]
pub struct McError {
    /// Runs given (including those with a missing value).
    pub runs: usize,
    /// Finite values used.
    pub n: usize,
    /// Sample SD of the values (n ≥ 2).
    pub std: Option<f64>,
    /// Current CI half-width t·s/√n (n ≥ 2).
    pub half_width: Option<f64>,
    /// Mean wall time per run (s), over runs with a finite, non-negative wall time.
    pub mean_wall_s: Option<f64>,
    /// Target half-width asked for (if any).
    pub target_half_width: Option<f64>,
    /// Smallest number of seeds whose half-width is ≤ the target (t-refined); may be ≤ n.
    pub seeds_for_target: Option<u64>,
    /// Smallest number of seeds whose half-width is ≤ half the current one (t-refined).
    pub seeds_to_halve: Option<u64>,
    /// Additional seeds to halve the half-width: seeds_to_halve − n.
    pub more_seeds_to_halve: Option<u64>,
    /// Estimated wall time (s) of those additional seeds: more_seeds_to_halve·mean_wall_s
    /// (scaled by runs/n, since runs with a missing value also cost time).
    pub more_wall_s_to_halve: Option<f64>,
    /// Confidence level.
    pub level: f64,
}

/// Above this the seed count is reported as `None` (unreachable in practice).
const MAX_SEEDS: f64 = 1e12;

/// Smallest N ≥ 2 with t_{(1+level)/2, N−1}·std/√N ≤ target; `None` if not finite/too big.
pub fn seeds_for_half_width(std: f64, target: f64, level: f64) -> Option<u64> {
    if !(std.is_finite() && std >= 0.0 && target.is_finite() && target > 0.0) {
        return None;
    }
    if !valid_level(level) {
        return None;
    }
    let h = |n: u64| -> Option<f64> {
        t_critical(level, n as f64 - 1.0).map(|t| t * std / (n as f64).sqrt())
    };
    if h(2)? <= target {
        return Some(2);
    }
    // For N ≤ (z·s/target)², h(N) > z·s/√N ≥ target since t > z: a valid lower bound.
    let z = z_critical(level)?;
    let lo_f = (z * std / target).powi(2).floor();
    if !(lo_f.is_finite() && lo_f <= MAX_SEEDS) {
        return None;
    }
    let mut lo = (lo_f as u64).max(2);
    let mut hi = lo.saturating_mul(2);
    while h(hi)? > target {
        if hi as f64 > MAX_SEEDS {
            return None;
        }
        lo = hi;
        hi = hi.saturating_mul(2);
    }
    // invariant: h(lo) > target ≥ h(hi); h decreases with N
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if h(mid)? <= target {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    if hi as f64 > MAX_SEEDS {
        None
    } else {
        Some(hi)
    }
}

/// Monte-Carlo error of the mean of `runs` = (value, wall_s) pairs in seed order.
///
/// Non-finite values count as runs without a value (their wall time still counts); a
/// non-finite or negative wall time is left out of the mean wall time. `target` is an
/// optional absolute half-width to reach.
pub fn mc_error(runs: &[(f64, f64)], target: Option<f64>, level: f64) -> McError {
    let values: Vec<f64> = runs.iter().map(|r| r.0).filter(|x| x.is_finite()).collect();
    let walls: Vec<f64> = runs
        .iter()
        .map(|r| r.1)
        .filter(|w| w.is_finite() && *w >= 0.0)
        .collect();
    let n = values.len();
    let std = mean_var(&values).1.and_then(|v| finite(v.sqrt()));
    let half_width = match std {
        Some(s) if valid_level(level) => {
            t_critical(level, n as f64 - 1.0).and_then(|t| finite(t * s / (n as f64).sqrt()))
        }
        _ => None,
    };
    let mean_wall_s = mean_var(&walls).0;
    let target_half_width = target.filter(|t| t.is_finite() && *t > 0.0);
    let seeds_for_target = match (std, target_half_width) {
        (Some(s), Some(t)) => seeds_for_half_width(s, t, level),
        _ => None,
    };
    let seeds_to_halve = match (std, half_width) {
        // zero spread: the half-width is already 0, halving needs no more seeds
        (Some(s), Some(h)) if h > 0.0 => seeds_for_half_width(s, 0.5 * h, level),
        (Some(_), Some(_)) => Some(n as u64),
        _ => None,
    };
    let more = seeds_to_halve.map(|k| k.saturating_sub(n as u64));
    let more_wall_s_to_halve = match (more, mean_wall_s) {
        (Some(k), Some(w)) if n > 0 => finite(k as f64 * w * runs.len() as f64 / n as f64),
        _ => None,
    };
    McError {
        runs: runs.len(),
        n,
        std,
        half_width,
        mean_wall_s,
        target_half_width,
        seeds_for_target,
        seeds_to_halve,
        more_seeds_to_halve: more,
        more_wall_s_to_halve,
        level,
    }
}

/// One point of the half-width-against-cost curve.
#[derive(Debug, Clone, PartialEq)]
pub struct McPoint {
    /// Runs so far (seed order).
    pub runs: usize,
    /// Finite values so far.
    pub n: usize,
    /// Cumulative wall time of the runs so far (s; non-finite/negative times count 0).
    pub cum_wall_s: f64,
    /// Mean of the values so far.
    pub mean: Option<f64>,
    /// CI half-width of the values so far (`None` until n ≥ 2).
    pub half_width: Option<f64>,
}

/// Cumulative series of CI half-width against cumulative wall time as seeds accumulate in
/// the given order (one point per run), for the "error against run time" figure.
pub fn half_width_series(runs: &[(f64, f64)], level: f64) -> Vec<McPoint> {
    let mut out = Vec::with_capacity(runs.len());
    let (mut n, mut mean, mut m2, mut wall) = (0usize, 0.0f64, 0.0f64, 0.0f64);
    for (i, &(x, w)) in runs.iter().enumerate() {
        if w.is_finite() && w >= 0.0 {
            wall += w;
        }
        if x.is_finite() {
            n += 1;
            let d = x - mean;
            mean += d / n as f64;
            m2 += d * (x - mean);
        }
        let half_width = if n >= 2 && valid_level(level) && m2.is_finite() && mean.is_finite() {
            let s = (m2 / (n as f64 - 1.0)).max(0.0).sqrt();
            t_critical(level, n as f64 - 1.0).and_then(|t| finite(t * s / (n as f64).sqrt()))
        } else {
            None
        };
        out.push(McPoint {
            runs: i + 1,
            n,
            cum_wall_s: wall,
            mean: if n > 0 && m2.is_finite() {
                finite(mean)
            } else {
                None
            },
            half_width,
        });
    }
    out
}
