//! `runs.parquet` (SPEC §4): one row per stored run of the plan — grid values, seed, status,
//! the requested metrics (null where undefined) and the cost.

use crate::common::Value;
use crate::record::{Cost, MetricKind, MetricValue, metric_kind};
use crate::study::{PlacedRecord, Plan, StudyFile};
use crate::table::{Column, Table, TableError};

fn float(v: Option<MetricValue>) -> Option<f64> {
    match v? {
        MetricValue::Float(x) => Some(x),
        MetricValue::Int(i) => Some(i as f64),
        MetricValue::Bool(_) => None,
    }
}

/// The runs table (SPEC §4): one row per stored run of the plan, for the stored runs `recs`
/// (`write_parquet_rows` asks for it a row group at a time).
pub fn table(study: &StudyFile, plan: &Plan, recs: &[PlacedRecord]) -> Result<Table, TableError> {
    let mut t = Table::new();
    let strs =
        |f: &dyn Fn(&PlacedRecord) -> Option<String>| Column::Str(recs.iter().map(f).collect());
    let text =
        |f: &dyn for<'r> Fn(&'r PlacedRecord<'r>) -> &'r str| strs(&|r| Some(f(r).to_string()));
    let grid = |r: &PlacedRecord, gi: usize| &plan.points[r.point()].values[gi].1;
    t.push("study", text(&|r| r.study()))?;
    t.push("run_key", text(&|r| r.key()))?;
    t.push(
        "grid_point",
        Column::I64(recs.iter().map(|r| Some(r.point() as i64)).collect()),
    )?;
    for (gi, (key, values)) in study.grid.iter().enumerate() {
        let col = match values.first() {
            Some(Value::Text(_)) => strs(&|r| match grid(r, gi) {
                Value::Text(s) => Some(s.clone()),
                _ => None,
            }),
            Some(Value::Bool(_)) => Column::Bool(
                recs.iter()
                    .map(|r| match grid(r, gi) {
                        Value::Bool(b) => Some(*b),
                        _ => None,
                    })
                    .collect(),
            ),
            // Numbers are parameters in SI units: one float column.
            _ => Column::F64(
                recs.iter()
                    .map(|r| match grid(r, gi) {
                        Value::Float(x) => Some(*x),
                        Value::Int(i) => Some(*i as f64),
                        _ => None,
                    })
                    .collect(),
            ),
        };
        t.push(key, col)?;
    }
    t.push(
        "seed_index",
        Column::I64(recs.iter().map(|r| Some(r.seed_index() as i64)).collect()),
    )?;
    t.push(
        "seed",
        Column::I64(
            recs.iter()
                .map(|r| Some(r.record.base_seed as i64))
                .collect(),
        ),
    )?;
    t.push("status", text(&|r| r.status().name()))?;
    t.push("message", strs(&|r| r.message().map(str::to_string)))?;
    t.push("stop_reason", text(&|r| r.stop_reason()))?;
    for name in study.metrics.names() {
        let col = match metric_kind(name) {
            MetricKind::Int => Column::I64(
                recs.iter()
                    .map(|r| match r.metric(name) {
                        Some(MetricValue::Int(i)) => Some(i),
                        _ => None,
                    })
                    .collect(),
            ),
            MetricKind::Bool => Column::Bool(
                recs.iter()
                    .map(|r| match r.metric(name) {
                        Some(MetricValue::Bool(b)) => Some(b),
                        _ => None,
                    })
                    .collect(),
            ),
            MetricKind::Float => Column::F64(recs.iter().map(|r| float(r.metric(name))).collect()),
        };
        t.push(name, col)?;
    }
    let costs: Vec<Cost> = recs.iter().map(PlacedRecord::cost).collect();
    let fl = |f: &dyn Fn(&Cost) -> f64| Column::F64(costs.iter().map(|c| Some(f(c))).collect());
    let int =
        |f: &dyn Fn(&Cost) -> u64| Column::I64(costs.iter().map(|c| Some(f(c) as i64)).collect());
    t.push("wall_s", fl(&|c| c.wall_s))?;
    t.push("setup_s", fl(&|c| c.setup_s))?;
    t.push("solver_s", fl(&|c| c.solver_s))?;
    t.push("sampling_s", fl(&|c| c.sampling_s))?;
    t.push("snapshot_s", fl(&|c| c.snapshot_s))?;
    t.push("steps", int(&|c| c.steps))?;
    t.push("increments", int(&|c| c.increments))?;
    t.push("points", int(&|c| c.points))?;
    t.push("bonds", int(&|c| c.bonds))?;
    t.push("dt", fl(&|c| c.dt))?;
    t.push("dt_critical", fl(&|c| c.dt_critical))?;
    t.push("dt_wave", fl(&|c| c.dt_wave))?;
    t.push("bond_updates_per_s", fl(&|c| c.bond_updates_per_s))?;
    t.push("threads", int(&|c| c.threads))?;
    t.push(
        "isa",
        Column::Str(
            costs
                .iter()
                .map(|c| (!c.isa.is_empty()).then(|| c.isa.clone()))
                .collect(),
        ),
    )?;
    t.push("version", text(&|r| r.version()))?;
    // Which code made the run (null in records written before provenance was recorded).
    let known = |r: &PlacedRecord| !r.provenance().is_unrecorded();
    t.push(
        "commit",
        strs(&|r| known(r).then(|| r.provenance().commit.clone())),
    )?;
    t.push(
        "tree",
        strs(&|r| known(r).then(|| r.provenance().tree.clone())),
    )?;
    t.push(
        "physics",
        strs(&|r| known(r).then(|| r.provenance().physics.clone())),
    )?;
    t.push("shard", strs(&|r| r.shard().map(str::to_string)))?;
    t.push(
        "copy_of",
        Column::I64(recs.iter().map(|r| r.copy_of.map(|i| i as i64)).collect()),
    )?;
    Ok(t)
}
