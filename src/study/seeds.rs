//! Seeds per grid point (SPEC §5 revision 2, issue 17 item 1): a fixed number, or Stein's
//! two-stage procedure to a target CI half-width per metric.
//!
//! `[study] seeds = { pilot = 10, max = 200 }` with `[output] target_ci = { metric = h }`:
//! every grid point first runs the pilot seeds 0..n₀; once they are all stored, the second
//! stage is n = max(n₀, ⌈(t·s₀/h)²⌉) (`crate::stats::stein_plan`, t = t_{(1+level)/2, n₀−1},
//! s₀ the pilot's SD), the largest n over the target metrics, capped at `max`. The decision
//! reads the pilot's stored values only, never the second stage's, so it is the same
//! whoever plans it (1 or 2 threads, any shard, a rerun after a kill), and Stein's interval
//! x̄ₙ ± t·s₀/√n covers with the stated confidence exactly for normal data.
//!
//! A grid point whose runs cannot depend on the seed needs one run whatever the target: its
//! pilot seeds share one key and no second stage is planned.

use crate::stats::stein_plan;

/// How many seeds each grid point gets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeedRule {
    /// `seeds = N`: seed indices 0..N at every grid point.
    Fixed(u64),
    /// `seeds = { pilot, max }`: Stein's two-stage procedure to `[output] target_ci`.
    ToTarget {
        /// Pilot seeds n₀ (at least 2: the pilot's SD needs two values).
        pilot: u64,
        /// Most seeds a grid point may get.
        max: u64,
    },
}

impl SeedRule {
    /// Seeds planned at a grid point before anything is stored (the pilot, or all).
    pub fn initial(&self) -> u64 {
        match *self {
            SeedRule::Fixed(n) => n,
            SeedRule::ToTarget { pilot, .. } => pilot,
        }
    }

    /// Most seeds a grid point can get.
    pub fn max(&self) -> u64 {
        match *self {
            SeedRule::Fixed(n) => n,
            SeedRule::ToTarget { max, .. } => max,
        }
    }
}

/// The second stage of one target metric at one grid point.
#[derive(Debug, Clone, PartialEq)]
pub struct MetricStage {
    /// The metric.
    pub metric: String,
    /// Target half-width h.
    pub target: f64,
    /// Usable pilot values (ok runs, finite).
    pub pilot_valid: usize,
    /// Pilot SD s₀ (`None` with fewer than two values).
    pub s0: Option<f64>,
    /// Stein's t quantile t_{(1+level)/2, n₀−1}.
    pub t: Option<f64>,
    /// Seeds Stein asks for, uncapped (`None`: fewer than two pilot values, or beyond 10¹²).
    pub needed: Option<u64>,
}

/// The seeds of one grid point after its pilot.
#[derive(Debug, Clone, PartialEq)]
pub struct SeedDecision {
    /// Seeds to run in all (pilot included), at most `max`.
    pub seeds: u64,
    /// The largest uncapped need over the metrics (`None` when no metric could be planned).
    pub needed: Option<u64>,
    /// Whether `max` stopped short of a metric's need.
    pub capped: bool,
    /// Per target metric.
    pub metrics: Vec<MetricStage>,
}

/// Stein's second stage from the pilot: `pilot_values(metric)` gives the metric's values in
/// the pilot runs (any non-finite value is ignored). A metric with fewer than two usable
/// values cannot be planned and asks for nothing beyond the pilot; a target out of reach
/// (more than 10¹² seeds) asks for `max`.
pub fn decide(
    pilot: u64,
    max: u64,
    targets: &[(String, f64)],
    level: f64,
    pilot_values: impl Fn(&str) -> Vec<f64>,
) -> SeedDecision {
    let mut seeds = pilot;
    let mut needed: Option<u64> = None;
    let mut capped = false;
    let mut metrics = Vec::with_capacity(targets.len());
    for (metric, h) in targets {
        let values: Vec<f64> = pilot_values(metric)
            .into_iter()
            .filter(|v| v.is_finite())
            .collect();
        let plan = stein_plan(&values, *h, level);
        let s0 = crate::stats::describe(&values).std;
        let (t, need) = match &plan {
            Some(p) => (Some(p.t), Some(p.n_total)),
            None => (
                crate::stats::t_critical(level, values.len() as f64 - 1.0),
                None,
            ),
        };
        let wanted = match (need, s0) {
            (Some(n), _) => n,
            // Two or more values and still no plan: the target is out of reach.
            (None, Some(_)) => u64::MAX,
            (None, None) => pilot,
        };
        if wanted > max {
            capped = true;
        }
        seeds = seeds.max(wanted.min(max));
        needed = match (needed, need) {
            (Some(a), Some(b)) => Some(a.max(b)),
            (a, b) => a.or(b),
        };
        metrics.push(MetricStage {
            metric: metric.clone(),
            target: *h,
            pilot_valid: values.len(),
            s0,
            t: t.filter(|_| values.len() >= 2),
            needed: need,
        });
    }
    SeedDecision {
        seeds: seeds.max(pilot),
        needed,
        capped,
        metrics,
    }
}
