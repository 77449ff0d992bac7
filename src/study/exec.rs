//! Executes the runs of a plan that are not stored yet: in parallel over a rayon pool (outer
//! parallelism across runs; each run's solver also splits its own work over the same pool, so
//! when runs are fewer than threads the spare threads work inside the runs), each finished run
//! stored at once. A failed, unstable or timed-out run is recorded with its status; the study
//! goes on. A panic inside a run is caught and recorded as `failed` with its message.
//!
//! What happens to a run's fields (snapshot figures) is the caller's business: [`run_plan`]
//! hands every outcome to a callback, so this layer writes records and nothing else.

use crate::record::{Cost, CrackHistory, RunMetrics, RunRecord, Store, StoreError};
use crate::scene::{Observer, RunOutcome, RunRequest, Status};
use crate::study::plan::{Plan, PlannedRun};
use crate::study::progress::Progress;
use crate::study::{Shard, StudyFile};
use rayon::prelude::*;
use std::time::{Duration, Instant};

/// Called with every run that produced an outcome (e.g. to draw its snapshots); it must not
/// fail the study: report its own errors.
pub type OnOutcome<'a> = dyn Fn(&PlannedRun, &RunOutcome) + Sync + 'a;

/// One run, start to record. Never panics: a panic is caught and recorded.
pub fn execute(
    study: &StudyFile,
    plan: &Plan,
    run: &PlannedRun,
    shard: Option<Shard>,
    on_outcome: Option<&OnOutcome>,
) -> RunRecord {
    let start = Instant::now();
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        execute_inner(study, plan, run, on_outcome)
    }));
    let mut rec = match result {
        Ok(r) => r,
        Err(p) => {
            let msg = p
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "panic".into());
            failed(
                study,
                plan,
                run,
                format!("internal error: {msg}"),
                start.elapsed().as_secs_f64(),
            )
        }
    };
    rec.shard = shard.map(|s| s.label());
    rec
}

fn base_record(study: &StudyFile, plan: &Plan, run: &PlannedRun) -> RunRecord {
    RunRecord {
        key: run.key.clone(),
        study: study.name.clone(),
        index: run.index as u64,
        point: run.point as u64,
        grid: plan.point_of(run).values.clone(),
        seed_index: run.seed_index,
        base_seed: run.seed.base_seed,
        status: Status::Ok,
        message: None,
        stop_reason: String::new(),
        metrics: study
            .metrics
            .names()
            .iter()
            .map(|n| (n.to_string(), None))
            .collect(),
        cost: Cost::none(rayon::current_num_threads() as u64),
        curve: Vec::new(),
        version: env!("CARGO_PKG_VERSION").to_string(),
        shard: None,
        copy_of: None,
    }
}

fn failed(
    study: &StudyFile,
    plan: &Plan,
    run: &PlannedRun,
    message: String,
    wall_s: f64,
) -> RunRecord {
    let mut r = base_record(study, plan, run);
    r.status = Status::Failed;
    r.message = Some(message);
    r.cost.wall_s = wall_s;
    r
}

fn execute_inner(
    study: &StudyFile,
    plan: &Plan,
    run: &PlannedRun,
    on_outcome: Option<&OnOutcome>,
) -> RunRecord {
    let start = Instant::now();
    let point = plan.point_of(run);
    let mut history = study.metrics.needs_history().then(CrackHistory::new);
    let req = RunRequest {
        params: &point.params,
        seed: run.seed,
        // Field snapshots are taken by the pipeline's figure runs of chosen seeds, not by every
        // run (a run's record does not depend on them).
        snapshots: Vec::new(),
        deadline: study
            .run_timeout
            .map(|t| start + Duration::from_secs_f64(t)),
        observer: history.as_mut().map(|o| o as &mut dyn Observer),
    };
    let out = match study.scene.run(req) {
        Ok(o) => o,
        Err(e) => {
            return failed(
                study,
                plan,
                run,
                e.to_string(),
                start.elapsed().as_secs_f64(),
            );
        }
    };
    if let Some(f) = on_outcome {
        f(run, &out);
    }
    let m = RunMetrics::of(&out, history.as_ref());
    let mut r = base_record(study, plan, run);
    r.status = out.status;
    r.message = out.message.clone();
    r.stop_reason = out.stop_reason.clone();
    r.metrics = study
        .metrics
        .names()
        .iter()
        .map(|n| (n.to_string(), crate::record::metric_value(&m, n)))
        .collect();
    r.cost = Cost {
        wall_s: out.wall_s,
        setup_s: out.profile.setup_s,
        solver_s: out.profile.solver_s,
        sampling_s: out.profile.sampling_s,
        snapshot_s: out.profile.snapshot_s,
        steps: out.steps,
        increments: out.increments,
        points: out.points as u64,
        bonds: out.bonds,
        dt: out.dt,
        dt_critical: out.dt_critical,
        dt_wave: out.dt_wave,
        bond_updates_per_s: out.bond_updates_per_s,
        threads: out.threads as u64,
    };
    r.curve = out.curve;
    r
}

/// What a call of [`run_plan`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct Executed {
    /// Runs of the plan in this shard.
    pub in_shard: usize,
    /// Of those, already stored.
    pub already_done: usize,
    /// Runs done now.
    pub ran: usize,
    /// Of those, not `ok`.
    pub failed: usize,
}

/// The runs of `runs` that still need running: no stored record (or only a `timeout` one), one
/// per key (the seeds of a deterministic point share theirs).
pub fn to_do<'a>(
    runs: impl IntoIterator<Item = &'a PlannedRun>,
    stored: &std::collections::HashMap<String, RunRecord>,
) -> Vec<&'a PlannedRun> {
    let mut keys = std::collections::HashSet::new();
    runs.into_iter()
        .filter(|r| {
            stored
                .get(&r.key)
                .is_none_or(|d| d.status == Status::Timeout)
        })
        .filter(|r| keys.insert(r.key.as_str()))
        .collect()
}

/// Runs every run of the shard that has no stored record (or only a `timeout` one).
pub fn run_plan(
    study: &StudyFile,
    plan: &Plan,
    store: &Store,
    shard: Option<Shard>,
    on_outcome: Option<&OnOutcome>,
) -> Result<Executed, StoreError> {
    let (done, _) = store.all();
    let mine: Vec<&PlannedRun> = plan
        .runs
        .iter()
        .filter(|r| shard.is_none_or(|s| r.shard(s.count) == s.index))
        .collect();
    let todo = to_do(mine.iter().copied(), &done);
    let label = match shard {
        Some(s) => format!("{} shard {}", study.name, s.label()),
        None => study.name.clone(),
    };
    let progress = Progress::new(todo.len() as u64, &label);
    let results: Vec<Result<bool, StoreError>> = todo
        .par_iter()
        .map(|run| {
            let rec = execute(study, plan, run, shard, on_outcome);
            let bad = !rec.is_ok();
            let res = store.put(&rec).map(|()| bad);
            progress.done(bad);
            res
        })
        .collect();
    progress.finish();
    let mut failed = 0;
    for r in results {
        failed += usize::from(r?);
    }
    Ok(Executed {
        in_shard: mine.len(),
        already_done: mine
            .iter()
            .filter(|r| {
                done.get(&r.key)
                    .is_some_and(|d| d.status != Status::Timeout)
            })
            .count(),
        ran: todo.len(),
        failed,
    })
}
