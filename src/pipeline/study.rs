//! `pdstudy run STUDY.toml` (plan, run what is missing, store, then the tables, figures and
//! report), `--dry-run`, and `pdstudy collect FOLDER` of a study.

use crate::common::Value;
use crate::pipeline::keep::{keep_file, kept_study};
use crate::pipeline::{Error, Notice};
use crate::record::{Store, StoredRuns};
use crate::report::Collected;
use crate::report::present;
use crate::scene::{Estimate, Params};
use crate::study::{
    Executed, GridPoint, OtherPhysics, Plan, Progress, RunOptions, SeedRule, Shard, StudyError,
    StudyFile, Wait, records, records_of,
};
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

/// More bond updates than this (≈ 14 h on 2 threads) earn a warning.
const HUGE: f64 = 1e14;

/// The scene warnings of every grid point, once each. Points with the same parameters but
/// for the load and M (a design over them) are checked once.
pub fn plan_warnings(study: &StudyFile, plan: &Plan) -> Vec<String> {
    let mut seen = HashSet::new();
    let mut classes = HashSet::new();
    let mut out = Vec::new();
    for p in &plan.points {
        if !classes.insert(class_key(&p.params)) {
            continue;
        }
        for w in crate::scene::warnings(study.scene, &p.params) {
            if seen.insert(w.clone()) {
                out.push(w);
            }
        }
    }
    out
}

/// The parameters that decide a run's size and step count: all but M and the load, which
/// change neither the lattice, the bonds nor the time step (tested in `tests/designs_plan.rs`
/// for every scene). Grid points of one class share one estimate, so a dry run builds one
/// lattice per distinct geometry and material, not one per grid point.
fn class_key(params: &Params) -> String {
    let mut text = String::new();
    for (k, v) in params.iter() {
        if k == "heterogeneity" || k.starts_with("heterogeneity.") || k == "loading.load" {
            continue;
        }
        text.push_str(k);
        text.push('=');
        text.push_str(&v.to_string());
        text.push('\n');
    }
    text
}

/// Grid points that share one estimate (same lattice, material and end time).
#[derive(Debug, Clone)]
pub struct PointEstimate {
    /// The values of the axes that set the class, as a reader writes them (`Δx = 2 mm, m = 3`;
    /// empty: every grid point).
    pub label: String,
    /// Grid points in this class.
    pub points: usize,
    /// Distinct runs planned in this class (the seeds of a deterministic point share one).
    pub runs: usize,
    /// Its size, or why it cannot be set up.
    pub estimate: Result<Estimate, String>,
    /// Bond updates of one run.
    pub work: f64,
}

/// What `--dry-run` prints: the plan and its estimated cost.
#[derive(Debug, Clone)]
pub struct DryRun {
    /// Grid points planned now.
    pub points: usize,
    /// Runs planned now.
    pub runs: usize,
    /// Of those, distinct (the seeds of a deterministic point share one run).
    pub distinct: usize,
    /// Of the distinct runs, already stored (resume).
    pub stored: usize,
    /// Axes with their values as text (a design's ranges as `[low, high]`).
    pub axes: Vec<(String, Vec<String>)>,
    /// The seeds per grid point, in words.
    pub seeds: String,
    /// The design, in words.
    pub design: String,
    /// The most runs the study can grow to (Stein's `max`, bisection), when it can grow.
    pub at_most: Option<usize>,
    /// What the stored runs do not decide yet.
    pub waiting: Vec<String>,
    /// Per class of grid points with the same lattice and step count.
    pub estimates: Vec<PointEstimate>,
    /// Bond updates of all distinct runs planned now.
    pub total: f64,
    /// Their run time on one thread, s, from the steps timed on each class's lattice (`None`
    /// when a class has no timing).
    pub seconds: Option<f64>,
    /// A warning when the total is huge.
    pub cost_warning: Option<String>,
}

/// Distinct run keys per grid point, in one pass over the runs.
fn distinct_per_point(plan: &Plan) -> Vec<usize> {
    let mut out = vec![0; plan.points.len()];
    let mut seen: HashSet<&str> = HashSet::new();
    for r in &plan.runs {
        if seen.insert(r.key.as_str()) {
            out[r.point] += 1;
        }
    }
    out
}

/// The plan of a study and its estimated cost, without running anything. The estimate of a
/// class of grid points (same lattice and steps, see [`class_key`]) is made once.
pub fn dry_run(study: &StudyFile, plan: &Plan, stored: &StoredRuns) -> DryRun {
    let threads = rayon::current_num_threads();
    let per_point = distinct_per_point(plan);
    let mut order: Vec<String> = Vec::new();
    let mut classes: HashMap<String, (usize, usize, &GridPoint)> = HashMap::new();
    for (p, n) in plan.points.iter().zip(&per_point) {
        let key = class_key(&p.params);
        match classes.get_mut(&key) {
            Some(c) => {
                c.0 += 1;
                c.1 += n;
            }
            None => {
                order.push(key.clone());
                classes.insert(key, (1, *n, p));
            }
        }
    }
    let varying: Vec<&str> = study
        .grid
        .iter()
        .map(|(k, _)| k.as_str())
        .chain(study.design.ranges.iter().map(|r| r.key.as_str()))
        .filter(|k| *k != "heterogeneity" && *k != "loading.load")
        .collect();
    let mut total = 0.0;
    let mut seconds = Some(0.0);
    let mut estimates = Vec::new();
    for key in &order {
        let (points, runs, p) = classes[key];
        let label: Vec<String> = p
            .values
            .iter()
            .filter(|(k, _)| varying.contains(&k.as_str()))
            .map(|(k, v)| present::grid_value(k, v))
            .collect();
        let (estimate, work) = match study.scene.estimate(&p.params) {
            Ok(e) => {
                let work = e.bonds as f64 * e.steps as f64;
                total += work * runs as f64;
                seconds = seconds.zip(e.seconds).map(|(a, b)| a + b * runs as f64);
                (Ok(e), work)
            }
            Err(err) => {
                seconds = None;
                (Err(err.to_string()), 0.0)
            }
        };
        estimates.push(PointEstimate {
            label: label.join(", "),
            points,
            runs,
            estimate,
            work,
        });
    }
    let keys: HashSet<&str> = plan.runs.iter().map(|r| r.key.as_str()).collect();
    let mut axes: Vec<(String, Vec<String>)> = study
        .grid
        .iter()
        .map(|(k, v)| {
            let shown = v.iter().map(|x| present::axis_value(k, x)).collect();
            (axis_name(k), shown)
        })
        .collect();
    axes.extend(study.design.ranges.iter().map(|r| {
        let spacing = match r.scale {
            crate::study::RangeScale::Linear => "",
            crate::study::RangeScale::Log => " (log)",
        };
        let (_, scale, _, unit) = present::axis(&r.key);
        (
            axis_name(&r.key),
            vec![format!(
                "[{}, {}]{unit}{spacing}",
                present::number(r.low * scale),
                present::number(r.high * scale)
            )],
        )
    }));
    DryRun {
        points: plan.points.len(),
        runs: plan.runs.len(),
        distinct: keys.len(),
        stored: keys.iter().filter(|k| stored.contains_key(k)).count(),
        axes,
        seeds: seeds_text(study),
        design: design_text(study),
        at_most: at_most(study, plan),
        waiting: waiting_text(plan),
        estimates,
        total,
        seconds,
        cost_warning: crate::scene::cost_warning(total, threads, HUGE),
    }
}

fn seeds_text(study: &StudyFile) -> String {
    let d = &study.design;
    if d.kind == crate::study::DesignKind::Saltelli {
        return if d.seed_input {
            "one seed per design row: the seed is an input, index ⌊u·2²³⌋ of its Sobol \
             coordinate u"
                .into()
        } else {
            "seed index 0 at every design row (seed_input = false: the seed is no input)".into()
        };
    }
    match study.seed_rule {
        SeedRule::Fixed(n) => format!("{n} seed(s) per grid point"),
        SeedRule::ToTarget { pilot, max } => {
            let targets: Vec<String> = study
                .output_options
                .target_ci
                .iter()
                .map(|(m, h)| format!("{m} ± {h}"))
                .collect();
            format!(
                "Stein's two-stage procedure: a pilot of {pilot} seeds per grid point, then up \
                 to {max} for a {:.0} % CI half-width of {} (one run where M = 0)",
                100.0 * study.output_options.confidence_level,
                targets.join(", ")
            )
        }
    }
}

fn design_text(study: &StudyFile) -> String {
    let d = &study.design;
    let mut s = match d.kind {
        crate::study::DesignKind::Grid => "full factorial of [grid]".to_string(),
        crate::study::DesignKind::Saltelli => {
            let k = d.inputs();
            let (per, formula) = if d.second_order {
                (2 * k + 2, "N(2d + 2)")
            } else {
                (k + 2, "N(d + 2)")
            };
            format!(
                "saltelli: N = {} base points (Sobol, 2d = {} dimensions, scramble seed {}), d = {k} \
                 inputs ({} range(s){}): {formula} = {} runs{}",
                d.points,
                2 * k,
                d.seed,
                d.ranges.len(),
                if d.seed_input { " and the seed" } else { "" },
                d.points * per,
                if d.second_order {
                    ", with the B_A rows for second-order indices"
                } else {
                    ""
                }
            )
        }
        k => format!(
            "{} {} points over {} range(s) (seed {}){}",
            d.points,
            k.name(),
            d.ranges.len(),
            d.seed,
            if study.grid.is_empty() {
                String::new()
            } else {
                " × the [grid] factorial".into()
            }
        ),
    };
    if let Some(b) = &d.bisection {
        s += &format!(
            "; bisection of {} on {} to {} ({} groups)",
            b.metric,
            b.key,
            b.tolerance,
            match b.groups {
                crate::study::BisectGroups::Deterministic => "deterministic",
                crate::study::BisectGroups::Separated => "deterministic and separated",
            }
        );
    }
    s
}

/// The most runs the plan can grow to: Stein's `max` at every random point, and per
/// bisection group ⌈log₂(width/tolerance)⌉ points (each with the pilot seeds).
fn at_most(study: &StudyFile, plan: &Plan) -> Option<usize> {
    let grows =
        matches!(study.seed_rule, SeedRule::ToTarget { .. }) || study.design.bisection.is_some();
    if !grows {
        return None;
    }
    let max = study.seed_rule.max() as usize;
    let per_point = |p: &GridPoint| {
        if p.deterministic {
            study.seeds as usize
        } else {
            max
        }
    };
    let mut n: usize = plan
        .points
        .iter()
        .filter(|p| !p.bisection)
        .map(per_point)
        .sum();
    if let Some(b) = &study.design.bisection {
        let (lo, hi) = match study.grid.iter().find(|(k, _)| *k == b.key) {
            Some((_, v)) => v
                .iter()
                .filter_map(Value::as_f64)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, c), x| {
                    (a.min(x), c.max(x))
                }),
            None => study
                .design
                .ranges
                .iter()
                .find(|r| r.key == b.key)
                .map_or((0.0, 0.0), |r| (r.low, r.high)),
        };
        let steps = ((hi - lo) / b.tolerance).log2().ceil().max(0.0) as usize;
        let groups: HashSet<String> = plan
            .points
            .iter()
            .map(|p| {
                p.values
                    .iter()
                    .filter(|(k, _)| *k != b.key)
                    .map(|(k, v)| format!("{k}={v};"))
                    .collect()
            })
            .collect();
        n += groups.len() * steps * max;
    }
    Some(n)
}

/// The plan's waits in words.
pub(crate) fn waiting_text(plan: &Plan) -> Vec<String> {
    let pilots: Vec<usize> = plan
        .waiting
        .iter()
        .filter_map(|w| match w {
            Wait::Pilot { missing, .. } => Some(*missing),
            _ => None,
        })
        .collect();
    let mut out = Vec::new();
    if !pilots.is_empty() {
        out.push(format!(
            "the second stage of {} grid point(s) waits for their pilots ({} pilot run(s) not \
             stored yet)",
            pilots.len(),
            pilots.iter().sum::<usize>()
        ));
    }
    for w in &plan.waiting {
        if let Wait::Bisection { group, missing } = w {
            out.push(format!(
                "the next bisection point of [{group}] waits for {missing} run(s)"
            ));
        }
    }
    out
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
    /// What the stored runs do not decide yet: for a shard, what waits for the others.
    pub waiting: Vec<String>,
    /// Runs of the plan in other shards not stored yet (a shard cannot decide what depends
    /// on them).
    pub other_shards_missing: usize,
}

/// Runs the study's missing runs (of one shard, when given), then the second stages and
/// bisection points they decide, and, unsharded, builds its tables.
///
/// Stored runs of other physics than this binary's stop the command before anything runs
/// unless `physics` says to rerun or keep them ([`OtherPhysics`]); `progress` hears the runs.
pub fn run_study(
    path: &Path,
    study: &StudyFile,
    shard: Option<Shard>,
    command: &str,
    physics: OtherPhysics,
    progress: &dyn Progress,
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
    let opt = RunOptions {
        shard,
        physics,
        progress,
        on_outcome: None,
    };
    let done = crate::study::run_study(study, &store, &opt)?;
    let other_shards_missing = match shard {
        Some(s) => {
            let mut seen = HashSet::new();
            done.plan
                .runs
                .iter()
                .filter(|r| r.shard(s.count) != s.index && seen.insert(r.key.as_str()))
                .filter(|r| !done.stored.contains_key(&r.key))
                .count()
        }
        None => 0,
    };
    // Unsharded: the field figures of chosen seeds, then the tables exactly as
    // `pdstudy collect` builds them, from the kept file.
    let collected = match shard {
        None => {
            let (recs, _) = records(&done.plan, &store);
            crate::pipeline::snapshot_runs::draw_snapshots(study, &done.plan, &recs, notify);
            Some(collect(&study.output, command)?)
        }
        Some(_) => None,
    };
    Ok(StudyDone {
        executed: done.executed,
        shard,
        collected,
        output: study.output.clone(),
        waiting: waiting_text(&done.plan),
        other_shards_missing,
    })
}

/// The runs stored in a study's output folder, by key (none when the folder does not exist;
/// nothing is created).
pub fn stored_runs(output: &Path) -> StoredRuns {
    Store::existing(output)
        .map(|s| s.all().0)
        .unwrap_or_default()
}

/// The study kept in a results folder (`pdstudy run` keeps it), with the folder as its
/// output wherever the kept file says.
pub(crate) fn kept(folder: &Path) -> Result<StudyFile, Error> {
    let kept = kept_study(folder);
    let mut study = StudyFile::load(&kept).map_err(|mut e| {
        e.reason = format!("{} (the study file kept by `pdstudy run`)", e.reason);
        e
    })?;
    study.output = folder.to_path_buf();
    Ok(study)
}

/// `pdstudy collect FOLDER` of a study: its tables, figures and report from the stored runs,
/// with the study file kept in the folder telling which runs belong to it (and, for Stein's
/// seeds and bisection, which runs the stored ones decided).
///
/// The records are read once, compact ([`StoredRuns`]), and placed in plan order without
/// being copied: 10⁶ runs are collected in well under a GB (README, "Scale").
pub fn collect(folder: &Path, command: &str) -> Result<Collected, Error> {
    let study = kept(folder)?;
    let store = Store::open(folder)?;
    let (all, _) = store.all();
    let plan = Plan::resolve(&study, &all)?;
    let (recs, stale) = records_of(&plan, &all);
    let for_report = study.with_axes(plan.axes(&study));
    Ok(crate::report::write_study(
        folder,
        &for_report,
        &plan,
        &recs,
        stale,
        command,
    )?)
}

/// A grid axis as the dry run names it: its symbol and its key, `σ (loading.load)`.
fn axis_name(key: &str) -> String {
    let (_, _, symbol, _) = present::axis(key);
    if symbol == key {
        key.to_string()
    } else {
        format!("{symbol} ({key})")
    }
}
