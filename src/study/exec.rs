//! Executes the runs of a plan that are not stored yet: in parallel over a rayon pool (outer
//! parallelism across runs; each run's solver also splits its own work over the same pool, so
//! when runs are fewer than threads the spare threads work inside the runs), each finished run
//! stored at once. A failed, unstable or timed-out run is recorded with its status; the study
//! goes on. A panic inside a run is caught and recorded as `failed` with its message.

use crate::measure::{CrackObserver, RunMetrics};
use crate::scene::run::run as run_scene;
use crate::scene::{Observer, RunRequest, SceneKind};
use crate::study::StudyFile;
use crate::study::plan::{Plan, PlannedRun};
use crate::study::progress::Progress;
use crate::study::store::{Cost, RunRecord, Store, metric_value};
use rayon::prelude::*;
use std::time::{Duration, Instant};

/// Which slice of the plan this process runs: shard `index` of `count` (1-based).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: u64,
    pub count: u64,
}

impl Shard {
    /// Parses `i/N`.
    pub fn parse(text: &str) -> Result<Shard, String> {
        let (a, b) = text
            .split_once('/')
            .ok_or_else(|| format!("`{text}` is not of the form i/N"))?;
        let index: u64 = a
            .trim()
            .parse()
            .map_err(|_| format!("`{a}` is not a shard number"))?;
        let count: u64 = b
            .trim()
            .parse()
            .map_err(|_| format!("`{b}` is not a shard count"))?;
        if count == 0 || index == 0 || index > count {
            return Err(format!("shard {index}/{count}: need 1 ≤ i ≤ N"));
        }
        Ok(Shard { index, count })
    }

    /// From Slurm's array variables, when set: i = ID − MIN + 1, N = COUNT.
    pub fn from_slurm(env: impl Fn(&str) -> Option<String>) -> Result<Option<Shard>, String> {
        let (Some(id), Some(count)) = (env("SLURM_ARRAY_TASK_ID"), env("SLURM_ARRAY_TASK_COUNT"))
        else {
            return Ok(None);
        };
        let min = env("SLURM_ARRAY_TASK_MIN").unwrap_or_else(|| "0".into());
        let p = |name: &str, v: &str| {
            v.trim()
                .parse::<u64>()
                .map_err(|_| format!("{name}={v} is not a number"))
        };
        let (id, count, min) = (
            p("SLURM_ARRAY_TASK_ID", &id)?,
            p("SLURM_ARRAY_TASK_COUNT", &count)?,
            p("SLURM_ARRAY_TASK_MIN", &min)?,
        );
        if id < min {
            return Err(format!(
                "SLURM_ARRAY_TASK_ID={id} is below SLURM_ARRAY_TASK_MIN={min}"
            ));
        }
        Shard::parse(&format!("{}/{}", id - min + 1, count)).map(Some)
    }

    pub fn label(&self) -> String {
        format!("{}/{}", self.index, self.count)
    }
}

/// One run, start to record. Never panics: a panic is caught and recorded.
pub fn execute(study: &StudyFile, run: &PlannedRun, shard: Option<Shard>) -> RunRecord {
    let start = Instant::now();
    let result =
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| execute_inner(study, run)));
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
                run,
                format!("internal error: {msg}"),
                start.elapsed().as_secs_f64(),
            )
        }
    };
    rec.shard = shard.map(|s| s.label());
    rec
}

fn base_record(study: &StudyFile, run: &PlannedRun) -> RunRecord {
    RunRecord {
        key: run.key.clone(),
        study: study.name.clone(),
        index: run.index as u64,
        point: run.point as u64,
        grid: run
            .grid_values
            .iter()
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect(),
        seed_index: run.seed_index,
        base_seed: run.seed.base_seed,
        status: "ok".into(),
        message: None,
        stop_reason: String::new(),
        metrics: study
            .metrics
            .names()
            .iter()
            .map(|n| (n.to_string(), None))
            .collect(),
        cost: Cost {
            wall_s: 0.0,
            setup_s: 0.0,
            solver_s: 0.0,
            sampling_s: 0.0,
            snapshot_s: 0.0,
            steps: 0,
            increments: 0,
            points: 0,
            bonds: 0,
            dt: 0.0,
            dt_critical: 0.0,
            dt_wave: 0.0,
            bond_updates_per_s: 0.0,
            threads: rayon::current_num_threads() as u64,
        },
        curve: Vec::new(),
        version: env!("CARGO_PKG_VERSION").to_string(),
        shard: None,
        copy_of: None,
    }
}

fn failed(study: &StudyFile, run: &PlannedRun, message: String, wall_s: f64) -> RunRecord {
    let mut r = base_record(study, run);
    r.status = "failed".into();
    r.message = Some(message);
    r.cost.wall_s = wall_s;
    r
}

fn execute_inner(study: &StudyFile, run: &PlannedRun) -> RunRecord {
    let start = Instant::now();
    let p = &run.params;
    let has_crack = matches!(
        study.scene,
        SceneKind::NotchedPlate | SceneKind::ThreePointBending
    );
    let mut observer = CrackObserver::for_run(study.scene, p, &study.metrics);
    let req = RunRequest {
        scene: study.scene,
        params: p,
        seed: run.seed,
        snapshots: study.output_options.snapshots.clone(),
        deadline: study
            .run_timeout
            .map(|t| start + Duration::from_secs_f64(t)),
        observer: observer.as_mut().map(|o| o as &mut dyn Observer),
    };
    let out = match run_scene(req) {
        Ok(o) => o,
        Err(e) => return failed(study, run, e.to_string(), start.elapsed().as_secs_f64()),
    };
    // Field figures of the first seed of every grid point (the paper's nephogram sequences).
    let o = &study.output_options;
    if !out.snapshots.is_empty() && run.seed_index == 0 && (o.figures || o.vtk) {
        let label = crate::report::groups::label(
            &run.grid_values
                .iter()
                .map(|(k, v)| (k.clone(), v.clone()))
                .collect::<Vec<_>>(),
        );
        let dir = study
            .output
            .join("figures")
            .join("snapshots")
            .join(label.replace(", ", "_").replace('=', "-"));
        if let Err(e) = crate::report::snapshots::write(&dir, study.scene.name(), &out, o.vtk) {
            eprintln!("warning: snapshot figures of run {}: {e}", run.key);
        }
    }
    let threshold = if has_crack {
        crate::measure::crack_threshold(p)
    } else {
        0.4
    };
    let m = RunMetrics::of(&out, observer.as_ref(), threshold);
    let mut r = base_record(study, run);
    r.status = out.status.name().into();
    r.message = out.message.clone();
    r.stop_reason = out.stop_reason.clone();
    r.metrics = study
        .metrics
        .names()
        .iter()
        .map(|n| (n.to_string(), metric_value(&m, n)))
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
    r.curve = out.curve.clone();
    r
}

/// What a call of [`run_plan`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct Executed {
    pub in_shard: usize,
    pub already_done: usize,
    pub ran: usize,
    pub failed: usize,
}

/// Runs every run of the shard that has no stored record (or only a `timeout` one).
pub fn run_plan(
    study: &StudyFile,
    plan: &Plan,
    store: &Store,
    shard: Option<Shard>,
) -> Result<Executed, String> {
    let (done, _) = store.all();
    let mine: Vec<&PlannedRun> = plan
        .runs
        .iter()
        .filter(|r| shard.is_none_or(|s| r.shard(s.count) == s.index))
        .collect();
    // One run per key: the seeds of an M = 0 grid point share theirs (plan.rs).
    let mut keys = std::collections::HashSet::new();
    let todo: Vec<&PlannedRun> = mine
        .iter()
        .copied()
        .filter(|r| done.get(&r.key).is_none_or(|d| d.status == "timeout"))
        .filter(|r| keys.insert(r.key.as_str()))
        .collect();
    let label = match shard {
        Some(s) => format!("{} shard {}", study.name, s.label()),
        None => study.name.clone(),
    };
    let progress = Progress::new(todo.len() as u64, &label);
    let errors: Vec<String> = todo
        .par_iter()
        .filter_map(|run| {
            let rec = execute(study, run, shard);
            let bad = rec.status != "ok";
            let res = store.put(&rec).err();
            progress.done(bad);
            res
        })
        .collect();
    progress.finish();
    if let Some(e) = errors.first() {
        return Err(e.clone());
    }
    let (after, _) = store.all();
    let failed = todo
        .iter()
        .filter(|r| after.get(&r.key).is_some_and(|x| x.status != "ok"))
        .count();
    Ok(Executed {
        in_shard: mine.len(),
        already_done: mine
            .iter()
            .filter(|r| done.get(&r.key).is_some_and(|d| d.status != "timeout"))
            .count(),
        ran: todo.len(),
        failed,
    })
}
