//! `runs.parquet` (SPEC §4): one row per stored run of the plan — grid values, seed, status,
//! the requested metrics (null where undefined) and the cost.

use crate::common::Value;
use crate::record::{MetricKind, MetricValue, RunRecord, metric_kind};
use crate::study::StudyFile;
use crate::table::{Column, Table, TableError};

fn float(v: Option<&MetricValue>) -> Option<f64> {
    match v? {
        MetricValue::Float(x) => Some(*x),
        MetricValue::Int(i) => Some(*i as f64),
        MetricValue::Bool(_) => None,
    }
}

/// The runs table (SPEC §4): one row per stored run of the plan.
pub fn table(study: &StudyFile, recs: &[&RunRecord]) -> Result<Table, TableError> {
    let mut t = Table::new();
    let strs =
        |f: &dyn Fn(&RunRecord) -> Option<String>| Column::Str(recs.iter().map(|r| f(r)).collect());
    t.push("study", strs(&|r| Some(r.study.clone())))?;
    t.push("run_key", strs(&|r| Some(r.key.clone())))?;
    t.push(
        "grid_point",
        Column::I64(recs.iter().map(|r| Some(r.point as i64)).collect()),
    )?;
    for (gi, (key, values)) in study.grid.iter().enumerate() {
        let col = match values.first() {
            Some(Value::Text(_)) => strs(&|r| match &r.grid[gi].1 {
                Value::Text(s) => Some(s.clone()),
                _ => None,
            }),
            Some(Value::Bool(_)) => Column::Bool(
                recs.iter()
                    .map(|r| match r.grid[gi].1 {
                        Value::Bool(b) => Some(b),
                        _ => None,
                    })
                    .collect(),
            ),
            // Numbers are parameters in SI units: one float column.
            _ => Column::F64(
                recs.iter()
                    .map(|r| match r.grid[gi].1 {
                        Value::Float(x) => Some(x),
                        Value::Int(i) => Some(i as f64),
                        _ => None,
                    })
                    .collect(),
            ),
        };
        t.push(key, col)?;
    }
    t.push(
        "seed_index",
        Column::I64(recs.iter().map(|r| Some(r.seed_index as i64)).collect()),
    )?;
    t.push(
        "seed",
        Column::I64(recs.iter().map(|r| Some(r.base_seed as i64)).collect()),
    )?;
    t.push("status", strs(&|r| Some(r.status.name().to_string())))?;
    t.push("message", strs(&|r| r.message.clone()))?;
    t.push("stop_reason", strs(&|r| Some(r.stop_reason.clone())))?;
    for name in study.metrics.names() {
        let col = match metric_kind(name) {
            MetricKind::Int => Column::I64(
                recs.iter()
                    .map(|r| match r.metric(name) {
                        Some(MetricValue::Int(i)) => Some(*i),
                        _ => None,
                    })
                    .collect(),
            ),
            MetricKind::Bool => Column::Bool(
                recs.iter()
                    .map(|r| match r.metric(name) {
                        Some(MetricValue::Bool(b)) => Some(*b),
                        _ => None,
                    })
                    .collect(),
            ),
            MetricKind::Float => Column::F64(recs.iter().map(|r| float(r.metric(name))).collect()),
        };
        t.push(name, col)?;
    }
    let fl = |f: &dyn Fn(&RunRecord) -> f64| Column::F64(recs.iter().map(|r| Some(f(r))).collect());
    let int = |f: &dyn Fn(&RunRecord) -> u64| {
        Column::I64(recs.iter().map(|r| Some(f(r) as i64)).collect())
    };
    t.push("wall_s", fl(&|r| r.cost.wall_s))?;
    t.push("setup_s", fl(&|r| r.cost.setup_s))?;
    t.push("solver_s", fl(&|r| r.cost.solver_s))?;
    t.push("sampling_s", fl(&|r| r.cost.sampling_s))?;
    t.push("snapshot_s", fl(&|r| r.cost.snapshot_s))?;
    t.push("steps", int(&|r| r.cost.steps))?;
    t.push("increments", int(&|r| r.cost.increments))?;
    t.push("points", int(&|r| r.cost.points))?;
    t.push("bonds", int(&|r| r.cost.bonds))?;
    t.push("dt", fl(&|r| r.cost.dt))?;
    t.push("dt_critical", fl(&|r| r.cost.dt_critical))?;
    t.push("dt_wave", fl(&|r| r.cost.dt_wave))?;
    t.push("bond_updates_per_s", fl(&|r| r.cost.bond_updates_per_s))?;
    t.push("threads", int(&|r| r.cost.threads))?;
    t.push("version", strs(&|r| Some(r.version.clone())))?;
    t.push("shard", strs(&|r| r.shard.clone()))?;
    t.push(
        "copy_of",
        Column::I64(recs.iter().map(|r| r.copy_of.map(|i| i as i64)).collect()),
    )?;
    Ok(t)
}
