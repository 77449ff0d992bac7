//! `pdstudy run STUDY.toml` (plan, run what is missing, store, then the tables, figures and
//! report), `--dry-run`, and `pdstudy collect FOLDER` of a study.

use crate::pipeline::keep::{keep_file, kept_study};
use crate::pipeline::{Error, Notice};
use crate::record::Store;
use crate::report::Collected;
use crate::scene::Estimate;
use crate::study::{Executed, Plan, Shard, StudyError, StudyFile, records, run_plan};
use std::path::{Path, PathBuf};

/// More bond updates than this (≈ 14 h on 2 threads) earn a warning.
const HUGE: f64 = 1e14;

/// The scene warnings of every grid point, once each.
pub fn plan_warnings(study: &StudyFile, plan: &Plan) -> Vec<String> {
    let mut seen = std::collections::HashSet::new();
    let mut out = Vec::new();
    for p in &plan.points {
        for w in crate::scene::warnings(study.scene, &p.params) {
            if seen.insert(w.clone()) {
                out.push(w);
            }
        }
    }
    out
}

/// One grid point of a dry run.
#[derive(Debug, Clone)]
pub struct PointEstimate {
    /// `key=value, ...` of the grid point.
    pub label: String,
    /// Its size, or why it cannot be set up.
    pub estimate: Result<Estimate, String>,
    /// Bond updates of one run.
    pub work: f64,
}

/// What `--dry-run` prints: the plan and its estimated cost.
#[derive(Debug, Clone)]
pub struct DryRun {
    /// Grid points.
    pub points: usize,
    /// Planned runs.
    pub runs: usize,
    /// Grid axes with their values as text.
    pub axes: Vec<(String, Vec<String>)>,
    /// Per grid point.
    pub estimates: Vec<PointEstimate>,
    /// Bond updates of all distinct runs.
    pub total: f64,
    /// A warning when the total is huge.
    pub cost_warning: Option<String>,
}

/// The plan of a study and its estimated cost, without running anything.
pub fn dry_run(study: &StudyFile, plan: &Plan) -> DryRun {
    let threads = rayon::current_num_threads();
    let mut total = 0.0;
    let mut estimates = Vec::new();
    for p in &plan.points {
        let label: Vec<String> = p.values.iter().map(|(k, v)| format!("{k}={v}")).collect();
        let label = label.join(", ");
        match study.scene.estimate(&p.params) {
            Ok(e) => {
                let work = e.bonds as f64 * e.steps as f64;
                // Distinct runs of the point: the seeds of a deterministic point share one.
                let distinct: std::collections::HashSet<&str> = plan
                    .runs
                    .iter()
                    .filter(|x| x.point == p.index)
                    .map(|x| x.key.as_str())
                    .collect();
                total += work * distinct.len() as f64;
                estimates.push(PointEstimate {
                    label,
                    estimate: Ok(e),
                    work,
                });
            }
            Err(err) => estimates.push(PointEstimate {
                label,
                estimate: Err(err.to_string()),
                work: 0.0,
            }),
        }
    }
    DryRun {
        points: plan.points.len(),
        runs: plan.runs.len(),
        axes: study
            .grid
            .iter()
            .map(|(k, v)| (k.clone(), v.iter().map(|x| x.to_string()).collect()))
            .collect(),
        estimates,
        total,
        cost_warning: crate::scene::cost_warning(total, threads, HUGE),
    }
}

/// What `pdstudy run STUDY.toml` did.
#[derive(Debug, Clone)]
pub struct StudyDone {
    /// The runs of this process.
    pub executed: Executed,
    /// The shard it ran, if sharded (then nothing was collected).
    pub shard: Option<Shard>,
    /// The tables built at the end (unsharded runs).
    pub collected: Option<Collected>,
    /// The output folder.
    pub output: PathBuf,
}

/// Runs the study's missing runs (of one shard, when given) and, unsharded, builds its tables.
pub fn run_study(
    path: &Path,
    study: &StudyFile,
    plan: &Plan,
    shard: Option<Shard>,
    command: &str,
    notify: &(dyn Fn(Notice) + Sync),
) -> Result<StudyDone, Error> {
    // A folder that cannot be made is a bad `output` value, refused before anything runs.
    let store = Store::open(&study.output).map_err(|e| StudyError {
        file: study.path.display().to_string(),
        key: "study.output".into(),
        reason: e.to_string(),
    })?;
    if let Some(n) = keep_file(path, &kept_study(&study.output), "study")? {
        notify(Notice::Note(n));
    }
    let executed = run_plan(study, plan, &store, shard, None)?;
    // Unsharded: the field figures of chosen seeds, then the tables exactly as
    // `pdstudy collect` builds them, from the kept file.
    let collected = match shard {
        None => {
            let (recs, _) = records(plan, &store);
            crate::pipeline::snapshot_runs::draw_snapshots(study, plan, &recs, notify);
            Some(collect(&study.output, command)?)
        }
        Some(_) => None,
    };
    Ok(StudyDone {
        executed,
        shard,
        collected,
        output: study.output.clone(),
    })
}

fn write_tables(
    study: &StudyFile,
    plan: &Plan,
    store: &Store,
    command: &str,
) -> Result<Collected, Error> {
    let (recs, stale) = records(plan, store);
    Ok(crate::report::write_study(
        &study.output,
        study,
        plan,
        &recs,
        stale,
        command,
    )?)
}

/// `pdstudy collect FOLDER` of a study: its tables, figures and report from the stored runs,
/// with the study file kept in the folder telling which runs belong to it.
pub fn collect(folder: &Path, command: &str) -> Result<Collected, Error> {
    let kept = kept_study(folder);
    let mut study = StudyFile::load(&kept).map_err(|mut e| {
        e.reason = format!("{} (the study file kept by `pdstudy run`)", e.reason);
        e
    })?;
    // The folder is where the results are, wherever the kept file says.
    study.output = folder.to_path_buf();
    let plan = Plan::expand(&study)?;
    let store = Store::open(folder)?;
    write_tables(&study, &plan, &store, command)
}
