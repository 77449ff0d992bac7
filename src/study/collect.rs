//! `pdstudy collect <folder>`: merges the stored runs of every shard into `runs.parquet`,
//! using the study file kept in the folder to know which runs belong to the study. Records
//! whose keys are not in the plan (an older version of the study) are counted and left out,
//! never mixed in.

use crate::common::Value;
use crate::study::StudyFile;
use crate::study::plan::Plan;
use crate::study::store::{MetricValue, RunRecord, Store, metric_kind};
use crate::table::{Column, Table, write_parquet};
use std::path::{Path, PathBuf};

/// The copy of the study file kept beside the results.
pub fn kept_study(folder: &Path) -> PathBuf {
    folder.join("study.toml")
}

/// What `collect` found.
#[derive(Debug, Clone, PartialEq)]
pub struct Collected {
    pub planned: usize,
    pub stored: usize,
    pub missing: usize,
    pub stale: usize,
    pub failed: usize,
    pub path: PathBuf,
}

/// Records of the plan, in plan order (None where a run is missing).
pub fn records(plan: &Plan, store: &Store) -> (Vec<Option<RunRecord>>, usize) {
    let (all, _) = store.all();
    let keys: std::collections::HashSet<&str> = plan.runs.iter().map(|r| r.key.as_str()).collect();
    let stale = all.keys().filter(|k| !keys.contains(k.as_str())).count();
    // Runs that share a key (every seed of an M = 0 grid point, plan.rs) share its record: the
    // first planned run with the key owns it, the others are copies without compute time.
    let mut first: std::collections::HashMap<&str, u64> = std::collections::HashMap::new();
    let recs = plan
        .runs
        .iter()
        .map(|r| {
            all.get(&r.key).cloned().map(|mut rec| {
                rec.index = r.index as u64;
                rec.point = r.point as u64;
                rec.seed_index = r.seed_index;
                rec.grid = r
                    .grid_values
                    .iter()
                    .map(|(k, v)| (k.clone(), v.clone()))
                    .collect();
                let owner = *first.entry(r.key.as_str()).or_insert(r.index as u64);
                if owner != r.index as u64 {
                    rec.copy_of = Some(owner);
                    rec.cost.wall_s = 0.0;
                    rec.cost.setup_s = 0.0;
                    rec.cost.solver_s = 0.0;
                    rec.cost.sampling_s = 0.0;
                    rec.cost.snapshot_s = 0.0;
                }
                rec
            })
        })
        .collect();
    (recs, stale)
}

fn float(v: Option<&MetricValue>) -> Option<f64> {
    match v? {
        MetricValue::Float(x) => Some(*x),
        MetricValue::Int(i) => Some(*i as f64),
        MetricValue::Bool(_) => None,
    }
}

/// The runs table (SPEC §4): one row per stored run of the plan.
pub fn runs_table(study: &StudyFile, recs: &[&RunRecord]) -> Result<Table, String> {
    let mut t = Table::new();
    let e = |e: crate::table::TableError| e.to_string();
    let strs =
        |f: &dyn Fn(&RunRecord) -> Option<String>| Column::Str(recs.iter().map(|r| f(r)).collect());
    t.push("study", strs(&|r| Some(r.study.clone())))
        .map_err(e)?;
    t.push("run_key", strs(&|r| Some(r.key.clone())))
        .map_err(e)?;
    t.push(
        "grid_point",
        Column::I64(recs.iter().map(|r| Some(r.point as i64)).collect()),
    )
    .map_err(e)?;
    for (gi, (key, values)) in study.grid.iter().enumerate() {
        let col = match values.first() {
            Some(crate::scene::Value::Text(_)) => strs(&|r| match &r.grid[gi].1 {
                Value::Text(s) => Some(s.clone()),
                _ => None,
            }),
            Some(crate::scene::Value::Bool(_)) => Column::Bool(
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
        t.push(key, col).map_err(e)?;
    }
    t.push(
        "seed_index",
        Column::I64(recs.iter().map(|r| Some(r.seed_index as i64)).collect()),
    )
    .map_err(e)?;
    t.push(
        "seed",
        Column::I64(recs.iter().map(|r| Some(r.base_seed as i64)).collect()),
    )
    .map_err(e)?;
    t.push("status", strs(&|r| Some(r.status.clone())))
        .map_err(e)?;
    t.push("message", strs(&|r| r.message.clone())).map_err(e)?;
    t.push("stop_reason", strs(&|r| Some(r.stop_reason.clone())))
        .map_err(e)?;
    for name in study.metrics.names() {
        let col = match metric_kind(name) {
            "int" => Column::I64(
                recs.iter()
                    .map(|r| match r.metric(name) {
                        Some(MetricValue::Int(i)) => Some(*i),
                        _ => None,
                    })
                    .collect(),
            ),
            "bool" => Column::Bool(
                recs.iter()
                    .map(|r| match r.metric(name) {
                        Some(MetricValue::Bool(b)) => Some(*b),
                        _ => None,
                    })
                    .collect(),
            ),
            _ => Column::F64(recs.iter().map(|r| float(r.metric(name))).collect()),
        };
        t.push(name, col).map_err(e)?;
    }
    let fl = |f: &dyn Fn(&RunRecord) -> f64| Column::F64(recs.iter().map(|r| Some(f(r))).collect());
    let int = |f: &dyn Fn(&RunRecord) -> u64| {
        Column::I64(recs.iter().map(|r| Some(f(r) as i64)).collect())
    };
    t.push("wall_s", fl(&|r| r.cost.wall_s)).map_err(e)?;
    t.push("setup_s", fl(&|r| r.cost.setup_s)).map_err(e)?;
    t.push("solver_s", fl(&|r| r.cost.solver_s)).map_err(e)?;
    t.push("sampling_s", fl(&|r| r.cost.sampling_s))
        .map_err(e)?;
    t.push("snapshot_s", fl(&|r| r.cost.snapshot_s))
        .map_err(e)?;
    t.push("steps", int(&|r| r.cost.steps)).map_err(e)?;
    t.push("increments", int(&|r| r.cost.increments))
        .map_err(e)?;
    t.push("points", int(&|r| r.cost.points)).map_err(e)?;
    t.push("bonds", int(&|r| r.cost.bonds)).map_err(e)?;
    t.push("dt", fl(&|r| r.cost.dt)).map_err(e)?;
    t.push("dt_critical", fl(&|r| r.cost.dt_critical))
        .map_err(e)?;
    t.push("dt_wave", fl(&|r| r.cost.dt_wave)).map_err(e)?;
    t.push("bond_updates_per_s", fl(&|r| r.cost.bond_updates_per_s))
        .map_err(e)?;
    t.push("threads", int(&|r| r.cost.threads)).map_err(e)?;
    t.push("version", strs(&|r| Some(r.version.clone())))
        .map_err(e)?;
    t.push("shard", strs(&|r| r.shard.clone())).map_err(e)?;
    t.push(
        "copy_of",
        Column::I64(recs.iter().map(|r| r.copy_of.map(|i| i as i64)).collect()),
    )
    .map_err(e)?;
    Ok(t)
}

/// The `pdstudy` metadata of every table (SPEC §4, issue 5).
pub fn metadata(study: &StudyFile, command: &str, shard: Option<&str>) -> Vec<(String, String)> {
    table_metadata(
        [
            ("study", study.name.as_str().into()),
            ("study_file_sha256", study.file_hash.as_str().into()),
            ("shard", shard.into()),
        ],
        command,
    )
}

/// The `pdstudy` key–value metadata: version, commit, command line and time, plus `what`
/// (which study or suite, its file's hash).
pub fn table_metadata<const N: usize>(
    what: [(&str, serde_json::Value); N],
    command: &str,
) -> Vec<(String, String)> {
    let created = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    let mut json = serde_json::json!({
        "schema_version": 1,
        "pdstudy_version": env!("CARGO_PKG_VERSION"),
        "git_commit": env!("PDSTUDY_GIT_COMMIT"),
        "command_line": command,
        "created_unix_s": created,
    });
    for (k, v) in what {
        json[k] = v;
    }
    vec![("pdstudy".to_string(), json.to_string())]
}

/// Builds `runs.parquet` in `folder` from the stored runs.
pub fn collect(folder: &Path, command: &str) -> Result<(StudyFile, Plan, Collected), String> {
    let kept = kept_study(folder);
    let study = StudyFile::load(&kept)
        .map_err(|e| format!("{e} (the study file kept by `pdstudy run`)"))?;
    let plan = Plan::expand(&study).map_err(|e| e.to_string())?;
    let store = Store::open(folder)?;
    let (recs, stale) = records(&plan, &store);
    let present: Vec<&RunRecord> = recs.iter().flatten().collect();
    let table = runs_table(&study, &present)?;
    let path = folder.join("runs.parquet");
    write_parquet(&table, &metadata(&study, command, None), &path).map_err(|e| e.to_string())?;
    let failed = present.iter().filter(|r| r.status != "ok").count();
    let mut c = Collected {
        planned: plan.runs.len(),
        stored: present.len(),
        missing: plan.runs.len() - present.len(),
        stale,
        failed,
        path: path.clone(),
    };
    c.path = path;
    write_statistics(folder, &study, &plan, &recs, &c, command)?;
    Ok((study, plan, c))
}

/// `summary.parquet`, `comparisons.parquet` and `report.md` from the stored runs.
fn write_statistics(
    folder: &Path,
    study: &StudyFile,
    plan: &Plan,
    recs: &[Option<RunRecord>],
    c: &Collected,
    command: &str,
) -> Result<(), String> {
    use crate::report::{comparisons, groups, markdown, summary};
    let groups = groups::groups(plan, recs);
    let meta = metadata(study, command, None);
    let srows = summary::rows(study, &groups);
    let st = summary::table(study, &groups, &srows).map_err(|e| e.to_string())?;
    write_parquet(&st, &meta, &folder.join("summary.parquet")).map_err(|e| e.to_string())?;
    let crows = comparisons::rows(study, &groups);
    let ct = comparisons::table(study, &crows).map_err(|e| e.to_string())?;
    write_parquet(&ct, &meta, &folder.join("comparisons.parquet")).map_err(|e| e.to_string())?;
    let mut statuses: Vec<(String, usize)> = Vec::new();
    for r in recs.iter().flatten() {
        match statuses.iter_mut().find(|(s, _)| *s == r.status) {
            Some(x) => x.1 += 1,
            None => statuses.push((r.status.clone(), 1)),
        }
    }
    let wall_total = recs.iter().flatten().map(|r| r.cost.wall_s).sum();
    let figures = if study.output_options.figures {
        crate::report::figures::write(folder, study, &groups, &srows)?
    } else {
        Vec::new()
    };
    let text = markdown::render(&markdown::ReportInput {
        study,
        collected: c,
        groups: &groups,
        summary: &srows,
        comparisons: &crows,
        statuses,
        wall_total,
        figures,
        command,
    });
    crate::cli::scene::write_atomic(&folder.join("report.md"), text.as_bytes())
        .map_err(|e| e.to_string())
}
