//! `seeds.parquet` (issue 17 item 1): for a study with `seeds = { pilot, max }`, one row per
//! grid point and target metric: the pilot, what Stein's procedure asked for, the seeds
//! planned and run, the half-width reached (Stein's interval x̄ₙ ± t_{n₀−1}·s₀/√n over all
//! n values, pilot included, with the pilot's s₀: `crate::stats::stein_interval`), whether
//! it meets the target and whether `max` capped it. A deterministic point is one run with
//! an exact value: no interval, the target met by definition.

use crate::report::groups::Group;
use crate::stats::{stein_half_width, stein_interval};
use crate::study::{Plan, SeedRule, SeedStage, StudyFile};
use crate::table::{Column, Table, TableError};

/// One grid point and target metric.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Grid point.
    pub point: usize,
    /// The target metric.
    pub metric: String,
    /// Target half-width.
    pub target: f64,
    /// Pilot seeds n₀ planned.
    pub pilot: u64,
    /// Usable pilot values.
    pub pilot_valid: Option<usize>,
    /// Pilot SD s₀.
    pub s0: Option<f64>,
    /// Seeds Stein's procedure asks for (uncapped).
    pub needed: Option<u64>,
    /// `max`.
    pub max: u64,
    /// Seeds planned now.
    pub planned: u64,
    /// Distinct runs stored.
    pub stored: usize,
    /// Usable values of the metric.
    pub n_valid: usize,
    /// Mean of all usable values.
    pub mean: Option<f64>,
    /// Stein's half-width reached.
    pub half_width: Option<f64>,
    /// Mean − half-width.
    pub ci_low: Option<f64>,
    /// Mean + half-width.
    pub ci_high: Option<f64>,
    /// Half-width ≤ target (or exact).
    pub reached: bool,
    /// `max` stopped short of the need.
    pub capped: bool,
    /// One run stands for every seed.
    pub deterministic: bool,
    /// "pilot" (waiting for the pilot), "second stage" (runs missing) or "complete".
    pub stage: &'static str,
}

/// The rows of a Stein study (empty for a fixed number of seeds).
pub fn rows(study: &StudyFile, plan: &Plan, groups: &[Group]) -> Vec<Row> {
    let SeedRule::ToTarget { pilot, max } = study.seed_rule else {
        return Vec::new();
    };
    let level = study.output_options.confidence_level;
    let mut out = Vec::new();
    for g in groups {
        let Some(point) = plan.points.get(g.point) else {
            continue;
        };
        let stored = g.distinct().count();
        let distinct_planned = if g.deterministic {
            1
        } else {
            point.seeds as usize
        };
        for (metric, target) in &study.output_options.target_ci {
            let values = g.values(metric);
            let mean = crate::stats::describe(&values).mean;
            let mut r = Row {
                point: g.point,
                metric: metric.clone(),
                target: *target,
                pilot,
                pilot_valid: None,
                s0: None,
                needed: None,
                max,
                planned: point.seeds,
                stored,
                n_valid: values.len(),
                mean,
                half_width: None,
                ci_low: None,
                ci_high: None,
                reached: false,
                capped: false,
                deterministic: g.deterministic,
                stage: if stored >= distinct_planned {
                    "complete"
                } else {
                    "second stage"
                },
            };
            match &point.stage {
                SeedStage::Fixed => {
                    // Deterministic: one exact value.
                    r.reached = g.deterministic && !values.is_empty();
                }
                SeedStage::Pilot => r.stage = "pilot",
                SeedStage::Decided(d) => {
                    r.capped = d.capped;
                    if let Some(m) = d.metrics.iter().find(|m| m.metric == *metric) {
                        r.pilot_valid = Some(m.pilot_valid);
                        r.s0 = m.s0;
                        r.needed = m.needed;
                        r.capped = m.needed.is_none_or(|n| n > max) && m.s0.is_some();
                        if let Some(s0) = m.s0 {
                            match stein_interval(&values, s0, m.pilot_valid, level) {
                                Some(i) => {
                                    r.half_width = Some(i.half_width);
                                    r.ci_low = Some(i.ci_low);
                                    r.ci_high = Some(i.ci_high);
                                }
                                None => {
                                    r.half_width = stein_half_width(
                                        s0,
                                        m.pilot_valid,
                                        values.len() as u64,
                                        level,
                                    )
                                }
                            }
                            r.reached = r.half_width.is_some_and(|h| h <= *target * (1.0 + 1e-12));
                        }
                    }
                }
            }
            out.push(r);
        }
    }
    out
}

/// The table: grid point, the axes, metric, target, pilot, pilot_valid, s0, seeds_needed,
/// seeds_max, seeds_planned, seeds_run, n_valid, mean, half_width, ci_low, ci_high,
/// reached, capped, deterministic, stage.
pub fn table(study: &StudyFile, groups: &[Group], rows: &[Row]) -> Result<Table, TableError> {
    let mut t = Table::new();
    let points: Vec<usize> = rows.iter().map(|r| r.point).collect();
    let i = |g: &dyn Fn(&Row) -> Option<i64>| Column::I64(rows.iter().map(g).collect());
    let f = |g: &dyn Fn(&Row) -> Option<f64>| Column::F64(rows.iter().map(g).collect());
    let b = |g: &dyn Fn(&Row) -> bool| Column::Bool(rows.iter().map(|r| Some(g(r))).collect());
    t.push("grid_point", i(&|r| Some(r.point as i64)))?;
    for (k, c) in crate::report::summary::grid_columns(study, groups, &points) {
        t.push(&k, c)?;
    }
    t.push(
        "metric",
        Column::Str(rows.iter().map(|r| Some(r.metric.clone())).collect()),
    )?;
    t.push("target_half_width", f(&|r| Some(r.target)))?;
    t.push("pilot_seeds", i(&|r| Some(r.pilot as i64)))?;
    t.push("pilot_valid", i(&|r| r.pilot_valid.map(|n| n as i64)))?;
    t.push("pilot_std", f(&|r| r.s0))?;
    t.push(
        "seeds_needed",
        i(&|r| r.needed.and_then(|n| i64::try_from(n).ok())),
    )?;
    t.push("seeds_max", i(&|r| Some(r.max as i64)))?;
    t.push("seeds_planned", i(&|r| Some(r.planned as i64)))?;
    t.push("seeds_run", i(&|r| Some(r.stored as i64)))?;
    t.push("n_valid", i(&|r| Some(r.n_valid as i64)))?;
    t.push("mean", f(&|r| r.mean))?;
    t.push("half_width", f(&|r| r.half_width))?;
    t.push("ci_low", f(&|r| r.ci_low))?;
    t.push("ci_high", f(&|r| r.ci_high))?;
    t.push(
        "confidence_level",
        f(&|_| Some(study.output_options.confidence_level)),
    )?;
    t.push("reached", b(&|r| r.reached))?;
    t.push("capped", b(&|r| r.capped))?;
    t.push("deterministic", b(&|r| r.deterministic))?;
    t.push(
        "stage",
        Column::Str(rows.iter().map(|r| Some(r.stage.to_string())).collect()),
    )?;
    Ok(t)
}
