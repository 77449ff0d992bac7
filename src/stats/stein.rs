//! Stein's two-stage procedure: seeds until a target CI half-width (SPEC §5 revision 2,
//! issue 17 item 1).
//!
//! Stage 1: a pilot of n₀ runs gives the sample SD s₀. Stage 2: run up to
//! n = max(n₀, ⌈(t·s₀/h)²⌉) in all, t = t_{1−α/2, n₀−1}, and report
//! x̄ₙ ± h' with h' = t·s₀/√n ≤ h, the mean of all n values (pilot included) and the
//! pilot's s₀ (Stein 1945). For normal data x̄ₙ is independent of s₀ given n (n depends on
//! s₀ only, and the pilot mean is independent of s₀), so √n(x̄ₙ − μ)/s₀ ~ t_{n₀−1} exactly
//! and P(|x̄ₙ − μ| ≤ h') = 1 − α for every σ: the coverage is exact at the reported h'
//! and at least 1 − α for the target h. Using the SD of all n values instead would break
//! this (n then depends on that SD).

use super::describe::mean_var;
use super::dist::{finite, t_critical, valid_level};

/// The second-stage plan from a pilot sample.
#[derive(Debug, Clone, PartialEq)]
pub struct SteinPlan {
    /// Finite pilot values n₀.
    pub n0: usize,
    /// Pilot sample SD s₀.
    pub s0: f64,
    /// t_{(1+level)/2, n₀−1}.
    pub t: f64,
    /// Target half-width h.
    pub target: f64,
    /// Total runs n = max(n₀, ⌈(t·s₀/h)²⌉) (pilot included).
    pub n_total: u64,
    /// Runs still to do: n − n₀.
    pub additional: u64,
    /// Confidence level.
    pub level: f64,
}

/// Above this total the plan is refused (`None`): the target is unreachable in practice.
const MAX_TOTAL: f64 = 1e12;

/// Stage-two plan for a target half-width `target` at confidence `level` from the
/// `pilot` values (non-finite values ignored). `None` when n₀ < 2, the target is not
/// finite and positive, the level is invalid, or the total would exceed 10¹².
/// A pilot with s₀ = 0 needs no further runs (n = n₀).
pub fn stein_plan(pilot: &[f64], target: f64, level: f64) -> Option<SteinPlan> {
    if !(target.is_finite() && target > 0.0 && valid_level(level)) {
        return None;
    }
    let x: Vec<f64> = pilot.iter().copied().filter(|v| v.is_finite()).collect();
    let n0 = x.len();
    let s0 = mean_var(&x).1.and_then(|v| finite(v.sqrt()))?;
    let t = t_critical(level, n0 as f64 - 1.0)?;
    let need = (t * s0 / target).powi(2);
    if !(need.is_finite() && need <= MAX_TOTAL) {
        return None;
    }
    // ⌈need⌉, guarding against need being an integer plus rounding noise
    let mut n = need.ceil().max(1.0) as u64;
    if n > 1 && t * s0 / ((n - 1) as f64).sqrt() <= target {
        n -= 1;
    }
    let n_total = n.max(n0 as u64);
    Some(SteinPlan {
        n0,
        s0,
        t,
        target,
        n_total,
        additional: n_total - n0 as u64,
        level,
    })
}

/// Half-width t_{(1+level)/2, n₀−1}·s₀/√n that a total of `n` runs reaches with a pilot
/// of `n0` runs and SD `s0` (e.g. when a `max` seed cap stops short of the plan, or runs
/// failed). `None` for n₀ < 2, n = 0, s₀ not finite and ≥ 0, or an invalid level.
pub fn stein_half_width(s0: f64, n0: usize, n: u64, level: f64) -> Option<f64> {
    if !(s0.is_finite() && s0 >= 0.0 && n0 >= 2 && n >= 1) {
        return None;
    }
    let t = t_critical(level, n0 as f64 - 1.0)?;
    finite(t * s0 / (n as f64).sqrt())
}

/// Stein's interval from the pilot's SD and all values (pilot first, then stage two).
#[derive(Debug, Clone, PartialEq)]
pub struct SteinInterval {
    /// Values used (all finite values given).
    pub n: usize,
    /// Mean of all values.
    pub mean: f64,
    /// Half-width t_{n₀−1}·s₀/√n.
    pub half_width: f64,
    /// mean − half_width.
    pub ci_low: f64,
    /// mean + half_width.
    pub ci_high: f64,
    /// Confidence level.
    pub level: f64,
}

/// The two-stage interval x̄ₙ ± t_{(1+level)/2, n₀−1}·s₀/√n over `all` values (the pilot's
/// included; non-finite ignored), with the pilot's `s0` and `n0` (from [`SteinPlan`]).
/// `None` when fewer than n₀ finite values are given (the pilot must be part of them) or
/// the inputs are invalid as for [`stein_half_width`].
pub fn stein_interval(all: &[f64], s0: f64, n0: usize, level: f64) -> Option<SteinInterval> {
    let x: Vec<f64> = all.iter().copied().filter(|v| v.is_finite()).collect();
    if x.len() < n0 {
        return None;
    }
    let mean = mean_var(&x).0?;
    let h = stein_half_width(s0, n0, x.len() as u64, level)?;
    Some(SteinInterval {
        n: x.len(),
        mean,
        half_width: h,
        ci_low: finite(mean - h)?,
        ci_high: finite(mean + h)?,
        level,
    })
}
