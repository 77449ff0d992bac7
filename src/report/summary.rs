//! `summary.parquet`: tidy, one row per grid point and metric (SPEC §4–5): n, n_valid, mean,
//! std, sem, t-based CI at the study's level (for a metric bounded in [0, 1], the t interval
//! on the logit scale, `stats::bounded`), median, min, max; proportions (`branched`) with a
//! Wilson interval; the compute time spent and the seeds needed for a target half-width; the
//! metric's resolution there.
//!
//! Only distinct runs count: a deterministic grid point (M = 0: every seed is the same run) is
//! one observation, n = 1, its exact value with no interval, flagged `deterministic`; its
//! proportion is 0 or 1 exactly (SPEC §5). Copies never count as replicates.

use crate::common::Value;
use crate::record::Statistic;
use crate::report::groups::{Group, summarised};
use crate::report::resolution::resolution;
use crate::stats::{bounded_mean_ci, describe_at, mc_error, wilson};
use crate::study::StudyFile;
use crate::table::{Column, Table, TableError};

/// One summary row.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Grid point.
    pub point: usize,
    /// Metric.
    pub metric: &'static str,
    /// How it is summarised: a mean or a proportion.
    pub kind: Statistic,
    /// Distinct stored runs.
    pub n: usize,
    /// Of those, with a usable value.
    pub n_valid: usize,
    /// One run stands for every seed: its value is exact, with no interval.
    pub deterministic: bool,
    /// The metric's resolution at this point (`resolution.rs`).
    pub resolution: Option<f64>,
    pub mean: Option<f64>,
    pub std: Option<f64>,
    pub sem: Option<f64>,
    pub ci_low: Option<f64>,
    pub ci_high: Option<f64>,
    pub median: Option<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub half_width: Option<f64>,
    pub wall_s: f64,
    pub target_half_width: Option<f64>,
    pub seeds_for_target: Option<u64>,
    pub seeds_to_halve: Option<u64>,
}

pub fn rows(study: &StudyFile, groups: &[Group]) -> Vec<Row> {
    let level = study.output_options.confidence_level;
    let mut out = Vec::new();
    for g in groups {
        let wall: f64 = g.distinct().map(|r| r.cost().wall_s).sum();
        let n = g.distinct().count();
        for m in summarised(study) {
            let metric = m.name;
            let target = study
                .output_options
                .target_ci
                .iter()
                .find(|(m, _)| m == metric)
                .map(|(_, h)| *h);
            if m.statistic == Statistic::Proportion {
                let flags = g.flags(metric);
                let k = flags.iter().filter(|b| **b).count() as u64;
                let mut p = wilson(k, flags.len() as u64, level);
                if g.deterministic {
                    // 0 or 1 exactly: no sampling, no interval.
                    p.ci_low = None;
                    p.ci_high = None;
                }
                let hw = match (p.ci_low, p.ci_high) {
                    (Some(a), Some(b)) => Some(0.5 * (b - a)),
                    _ => None,
                };
                out.push(Row {
                    point: g.point,
                    metric,
                    kind: Statistic::Proportion,
                    n,
                    n_valid: flags.len(),
                    deterministic: g.deterministic,
                    resolution: None,
                    mean: p.p_hat,
                    std: None,
                    sem: None,
                    ci_low: p.ci_low,
                    ci_high: p.ci_high,
                    median: None,
                    min: None,
                    max: None,
                    half_width: hw,
                    wall_s: wall,
                    target_half_width: target,
                    seeds_for_target: None,
                    seeds_to_halve: None,
                });
                continue;
            }
            let vals = g.values(metric);
            let mut d = describe_at(&vals, level);
            // An index or fraction bounded in [lo, hi]: its mean's interval stays inside.
            if let Some(b) = m.bounds {
                let ci = bounded_mean_ci(&d, b);
                (d.ci_low, d.ci_high) = (ci.map(|c| c.0), ci.map(|c| c.1));
            }
            let runs: Vec<(f64, f64)> = g
                .distinct()
                .map(|r| (r.value(metric).unwrap_or(f64::NAN), r.cost().wall_s))
                .collect();
            // More seeds cannot narrow the interval of a deterministic point: it has none.
            let mc = (!g.deterministic).then(|| mc_error(&runs, target, level));
            out.push(Row {
                point: g.point,
                metric,
                kind: Statistic::Mean,
                n,
                n_valid: vals.len(),
                deterministic: g.deterministic,
                resolution: resolution(metric, g),
                mean: d.mean,
                std: d.std,
                sem: d.sem,
                ci_low: d.ci_low,
                ci_high: d.ci_high,
                median: d.median,
                min: d.min,
                max: d.max,
                half_width: d.half_width(),
                wall_s: wall,
                target_half_width: target,
                seeds_for_target: mc.as_ref().and_then(|m| m.seeds_for_target),
                seeds_to_halve: mc.as_ref().and_then(|m| m.seeds_to_halve),
            });
        }
    }
    out
}

/// The grid columns of rows that refer to grid points.
pub fn grid_columns(
    study: &StudyFile,
    groups: &[Group],
    points: &[usize],
) -> Vec<(String, Column)> {
    study
        .grid
        .iter()
        .enumerate()
        .map(|(gi, (key, _))| {
            let vals = points.iter().map(|&p| {
                groups
                    .iter()
                    .find(|g| g.point == p)
                    .map(|g| g.grid[gi].1.clone())
            });
            let col = match groups.first().map(|g| &g.grid[gi].1) {
                Some(Value::Text(_)) => Column::Str(
                    vals.map(|v| match v {
                        Some(Value::Text(t)) => Some(t),
                        _ => None,
                    })
                    .collect(),
                ),
                Some(Value::Bool(_)) => Column::Bool(
                    vals.map(|v| match v {
                        Some(Value::Bool(b)) => Some(b),
                        _ => None,
                    })
                    .collect(),
                ),
                _ => Column::F64(vals.map(|v| v.as_ref().and_then(Value::as_f64)).collect()),
            };
            (key.clone(), col)
        })
        .collect()
}

pub fn table(study: &StudyFile, groups: &[Group], rows: &[Row]) -> Result<Table, TableError> {
    let mut t = Table::new();
    let points: Vec<usize> = rows.iter().map(|r| r.point).collect();
    t.push(
        "grid_point",
        Column::I64(points.iter().map(|p| Some(*p as i64)).collect()),
    )?;
    for (k, c) in grid_columns(study, groups, &points) {
        t.push(&k, c)?;
    }
    let f = |g: &dyn Fn(&Row) -> Option<f64>| Column::F64(rows.iter().map(g).collect());
    let i = |g: &dyn Fn(&Row) -> Option<u64>| {
        Column::I64(rows.iter().map(|r| g(r).map(|x| x as i64)).collect())
    };
    t.push(
        "metric",
        Column::Str(rows.iter().map(|r| Some(r.metric.to_string())).collect()),
    )?;
    t.push(
        "kind",
        Column::Str(
            rows.iter()
                .map(|r| Some(r.kind.name().to_string()))
                .collect(),
        ),
    )?;
    t.push("n", i(&|r| Some(r.n as u64)))?;
    t.push("n_valid", i(&|r| Some(r.n_valid as u64)))?;
    t.push(
        "deterministic",
        Column::Bool(rows.iter().map(|r| Some(r.deterministic)).collect()),
    )?;
    t.push("mean", f(&|r| r.mean))?;
    t.push("std", f(&|r| r.std))?;
    t.push("sem", f(&|r| r.sem))?;
    t.push("ci_low", f(&|r| r.ci_low))?;
    t.push("ci_high", f(&|r| r.ci_high))?;
    t.push(
        "confidence_level",
        f(&|_| Some(study.output_options.confidence_level)),
    )?;
    t.push("median", f(&|r| r.median))?;
    t.push("min", f(&|r| r.min))?;
    t.push("max", f(&|r| r.max))?;
    t.push("ci_half_width", f(&|r| r.half_width))?;
    t.push("resolution", f(&|r| r.resolution))?;
    t.push("wall_s", f(&|r| Some(r.wall_s)))?;
    t.push("target_half_width", f(&|r| r.target_half_width))?;
    t.push("seeds_for_target", i(&|r| r.seeds_for_target))?;
    t.push("seeds_to_halve", i(&|r| r.seeds_to_halve))?;
    Ok(t)
}
