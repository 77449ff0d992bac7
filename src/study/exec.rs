//! Executes the runs of a study that are not stored yet ([`run_study`]: the plan's, then the
//! second stages and bisection points the new records decide): in parallel over a rayon pool (outer
//! parallelism across runs; each run's solver also splits its own work over the same pool, so
//! when runs are fewer than threads the spare threads work inside the runs), each finished run
//! stored at once. A failed, unstable or timed-out run is recorded with its status; the study
//! goes on. A panic inside a run is caught and recorded as `failed` with its message.
//!
//! What happens to a run's fields (snapshot figures) is the caller's business: [`run_study`]
//! hands every outcome to a callback, so this layer writes records and nothing else.

use crate::record::{
    Cost, CrackHistory, Provenance, RunMetrics, RunRecord, Store, StoreError, StoredRuns,
};
use crate::scene::{Observer, RunOutcome, RunRequest, Status};
use crate::study::physics::{OtherPhysics, PhysicsCheck, drop_other_physics};
use crate::study::plan::{GridPoint, Plan, PlannedRun};
use crate::study::progress::{Progress, Silent};
use crate::study::{Shard, StudyError, StudyFile};
use rayon::prelude::*;
use std::collections::HashSet;
use std::time::{Duration, Instant};

/// Called with every run that produced an outcome and its grid point (e.g. to draw its
/// snapshots); it must not fail the study: report its own errors.
pub type OnOutcome<'a> = dyn Fn(&PlannedRun, &GridPoint, &RunOutcome) + Sync + 'a;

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
        provenance: Provenance::current(),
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
        f(run, point, &out);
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
        isa: out.isa.to_string(),
    };
    r.curve = out.curve;
    r
}

/// What a call of [`run_study`] did.
#[derive(Debug, Clone, PartialEq, Default)]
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
    stored: &StoredRuns,
) -> Vec<&'a PlannedRun> {
    let mut keys = HashSet::new();
    runs.into_iter()
        .filter(|r| {
            stored
                .get(&r.key)
                .is_none_or(|d| d.status == Status::Timeout)
        })
        .filter(|r| keys.insert(r.key.as_str()))
        .collect()
}

/// The runs of `plan` in `shard` (all without one).
fn in_shard(plan: &Plan, shard: Option<Shard>) -> Vec<&PlannedRun> {
    plan.runs
        .iter()
        .filter(|r| shard.is_none_or(|s| r.shard(s.count) == s.index))
        .collect()
}

/// How a study's runs are run.
#[derive(Clone, Copy)]
pub struct RunOptions<'a> {
    /// Run only this shard's runs (all without one).
    pub shard: Option<Shard>,
    /// What to do with stored runs of other physics than this binary's.
    pub physics: OtherPhysics,
    /// Who hears how far the runs are.
    pub progress: &'a dyn Progress,
    /// Who sees each run's outcome (e.g. to draw its snapshots).
    pub on_outcome: Option<&'a OnOutcome<'a>>,
}

impl RunOptions<'_> {
    /// The whole study, refusing runs of other physics, silently.
    pub fn new() -> RunOptions<'static> {
        RunOptions {
            shard: None,
            physics: OtherPhysics::Refuse,
            progress: &Silent,
            on_outcome: None,
        }
    }
}

impl Default for RunOptions<'static> {
    fn default() -> Self {
        RunOptions::new()
    }
}

/// Runs `todo` in parallel, storing each record at once; returns the records written.
fn execute_all(
    study: &StudyFile,
    plan: &Plan,
    todo: &[&PlannedRun],
    store: &Store,
    opt: &RunOptions,
) -> Result<Vec<RunRecord>, StoreError> {
    let label = match opt.shard {
        Some(s) => format!("{} shard {}", study.name, s.label()),
        None => study.name.clone(),
    };
    opt.progress.started(&label, todo.len() as u64);
    let results: Vec<Result<RunRecord, StoreError>> = todo
        .par_iter()
        .map(|run| {
            let rec = execute(study, plan, run, opt.shard, opt.on_outcome);
            let res = store.put(&rec).map(|()| rec);
            if res.is_ok() {
                abort_after_records_hook();
            }
            opt.progress
                .finished(res.as_ref().map_or(true, |r| !r.is_ok()));
            res
        })
        .collect();
    opt.progress.done();
    results.into_iter().collect()
}

/// Test hook for fault injection by an event, not a timer: with the environment variable
/// `PDSTUDY_ABORT_AFTER_RECORDS=k` set, the process calls [`std::process::abort`] right after
/// the k-th record it stores (as abrupt as `kill -9`: no destructors, no flush), so the
/// kill-and-rerun tests (`tests/study_run.rs`, `tests/designs_run.rs`) interrupt a study at
/// exactly k records. Not for users; unset or unparsable, it does nothing.
fn abort_after_records_hook() {
    use std::sync::OnceLock;
    use std::sync::atomic::{AtomicU64, Ordering};
    static LIMIT: OnceLock<Option<u64>> = OnceLock::new();
    static STORED: AtomicU64 = AtomicU64::new(0);
    let limit = LIMIT.get_or_init(|| {
        std::env::var("PDSTUDY_ABORT_AFTER_RECORDS")
            .ok()
            .and_then(|v| v.parse().ok())
    });
    if let Some(k) = *limit
        && STORED.fetch_add(1, Ordering::SeqCst) + 1 == k
    {
        std::process::abort();
    }
}

/// What [`run_study`] leaves: the plan as the stored runs now decide it, and the records.
pub struct StudyRuns {
    /// What this process ran.
    pub executed: Executed,
    /// The plan after the last run (what `pdstudy collect` would read).
    pub plan: Plan,
    /// Every stored record, by key (this shard's and whatever other shards stored).
    pub stored: StoredRuns,
}

/// Runs a study to the end of what this process can decide: the runs of its plan (of its
/// shard) that are not stored, then the second stages and bisection points the new records
/// decide, and so on, until nothing is left to run here. Each run is tried at most once per
/// call (a run that times out again is not retried in a loop).
///
/// Unsharded, that is the whole study. A shard plans from every stored run, its own and
/// the other shards' (re-read from the folder before every round), so all shards plan the
/// same runs; what waits for another shard's pilot is left in [`Plan::waiting`].
///
/// Stored runs of other physics than this binary's are refused, rerun or kept as
/// `opt.physics` says ([`OtherPhysics`]); a refusal comes before anything runs.
pub fn run_study(
    study: &StudyFile,
    store: &Store,
    opt: &RunOptions,
) -> Result<StudyRuns, RunError> {
    let (shard, physics) = (opt.shard, opt.physics);
    let read = || {
        let (mut stored, _) = store.all();
        if physics == OtherPhysics::Rerun {
            drop_other_physics(&mut stored);
        }
        stored
    };
    let mut stored = read();
    if physics == OtherPhysics::Refuse {
        let plan = Plan::resolve(study, &stored)?;
        let check = PhysicsCheck::of(&plan, &stored, &study.output.display().to_string());
        if check.other > 0 {
            return Err(RunError::OtherPhysics(check));
        }
    }
    let before: HashSet<String> = stored
        .iter()
        .filter(|(_, r)| r.status != Status::Timeout)
        .map(|(k, _)| k)
        .collect();
    let mut tried: HashSet<String> = HashSet::new();
    let mut ran = 0;
    let mut failed = 0;
    loop {
        let plan = Plan::resolve(study, &stored)?;
        let mine = in_shard(&plan, shard);
        let todo: Vec<&PlannedRun> = to_do(mine.iter().copied(), &stored)
            .into_iter()
            .filter(|r| !tried.contains(&r.key))
            .collect();
        if todo.is_empty() {
            let already_done = mine.iter().filter(|r| before.contains(&r.key)).count();
            return Ok(StudyRuns {
                executed: Executed {
                    in_shard: mine.len(),
                    already_done,
                    ran,
                    failed,
                },
                plan,
                stored,
            });
        }
        let recs = execute_all(study, &plan, &todo, store, opt)?;
        ran += recs.len();
        failed += recs.iter().filter(|r| !r.is_ok()).count();
        tried.extend(recs.iter().map(|r| r.key.clone()));
        if shard.is_some() {
            // Other shards may have stored pilot runs meanwhile.
            stored = read();
        }
        for r in recs {
            stored.insert(r);
        }
    }
}

/// Why [`run_study`] stopped.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// A record could not be written.
    #[error(transparent)]
    Store(#[from] StoreError),
    /// A grid point added by the stored runs (a bisection point) has a refused parameter.
    #[error(transparent)]
    Study(#[from] StudyError),
    /// Stored runs of other physics, and no choice made of what to do with them.
    #[error("{0}")]
    OtherPhysics(PhysicsCheck),
}
