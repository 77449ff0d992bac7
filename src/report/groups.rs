//! Runs grouped by grid point, with per-metric values in seed order.

use crate::common::Value;
use crate::study::StudyFile;
use crate::study::plan::Plan;
use crate::study::store::{MetricValue, RunRecord, metric_kind};

/// The runs of one grid point.
pub struct Group<'a> {
    pub point: usize,
    /// (axis key, value) of the grid point.
    pub grid: Vec<(String, Value)>,
    /// Stored records of this grid point in seed order (missing runs left out).
    pub runs: Vec<&'a RunRecord>,
    /// Planned runs of this grid point.
    pub planned: usize,
}

pub fn numeric(v: &Value) -> Option<f64> {
    match v {
        Value::Float(x) => Some(*x),
        Value::Int(i) => Some(*i as f64),
        _ => None,
    }
}

pub fn label(grid: &[(String, Value)]) -> String {
    if grid.is_empty() {
        return "all runs".into();
    }
    grid.iter()
        .map(|(k, v)| {
            let short = k.rsplit('.').next().unwrap_or(k);
            let val = match v {
                Value::Float(x) => format!("{x}"),
                Value::Int(i) => i.to_string(),
                Value::Bool(b) => b.to_string(),
                Value::Text(t) => t.clone(),
            };
            format!("{short}={val}")
        })
        .collect::<Vec<_>>()
        .join(", ")
}

pub fn groups<'a>(plan: &Plan, recs: &'a [Option<RunRecord>]) -> Vec<Group<'a>> {
    let mut out: Vec<Group> = Vec::new();
    for (run, rec) in plan.runs.iter().zip(recs) {
        if out.last().is_none_or(|g| g.point != run.point) {
            out.push(Group {
                point: run.point,
                grid: run
                    .grid_values
                    .iter()
                    .map(|(k, v)| (k.clone(), v.clone()))
                    .collect(),
                runs: Vec::new(),
                planned: 0,
            });
        }
        let g = out.last_mut().expect("pushed above");
        g.planned += 1;
        if let Some(r) = rec {
            g.runs.push(r);
        }
    }
    out
}

/// A metric's value of a run usable in statistics: from `ok` runs only, finite.
pub fn value(r: &RunRecord, metric: &str) -> Option<f64> {
    if r.status != "ok" {
        return None;
    }
    match r.metric(metric)? {
        MetricValue::Float(x) if x.is_finite() => Some(*x),
        MetricValue::Int(i) => Some(*i as f64),
        MetricValue::Bool(b) => Some(if *b { 1.0 } else { 0.0 }),
        _ => None,
    }
}

pub fn flag(r: &RunRecord, metric: &str) -> Option<bool> {
    if r.status != "ok" {
        return None;
    }
    match r.metric(metric)? {
        MetricValue::Bool(b) => Some(*b),
        _ => None,
    }
}

/// Metrics of the study that are summarised as numbers (booleans as proportions).
pub fn summarised(study: &StudyFile) -> Vec<(&'static str, bool)> {
    study
        .metrics
        .names()
        .iter()
        .filter(|m| **m != "rayleigh_speed")
        .map(|m| (*m, metric_kind(m) == "bool"))
        .collect()
}
