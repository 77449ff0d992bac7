//! `pdstudy run STUDY.toml` and `pdstudy collect FOLDER`.

use crate::study::collect::{collect, kept_study};
use crate::study::exec::{Shard, run_plan};
use crate::study::store::Store;
use crate::study::suite::Suite;
use crate::study::{Plan, StudyFile};
use std::path::{Path, PathBuf};

pub struct RunArgs {
    pub study: PathBuf,
    pub dry_run: bool,
    pub shard: Option<String>,
    pub command_line: String,
}

/// Outcome of a CLI call: user errors exit with 2.
pub enum CliError {
    User(String),
    Failed(String),
}

impl<E: std::fmt::Display> From<E> for CliError {
    fn from(e: E) -> CliError {
        CliError::User(e.to_string())
    }
}

fn dry_run(study: &StudyFile, plan: &Plan) {
    println!(
        "study {}: scene {}, {} grid point(s) × {} seed(s) = {} runs, output {}",
        study.name,
        study.scene,
        plan.points,
        study.seeds,
        plan.runs.len(),
        study.output.display()
    );
    for (k, v) in &study.grid {
        let vals: Vec<String> = v.iter().map(|x| x.to_string()).collect();
        println!("  grid {k}: {}", vals.join(", "));
    }
    let mut total = 0.0;
    warn_plan(study, plan);
    for r in plan.runs.iter().filter(|r| r.seed_index == 0) {
        let label: Vec<String> = r
            .grid_values
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        match crate::scene::run::estimate(study.scene, &r.params) {
            Ok(e) => {
                let work = e.bonds as f64 * e.steps as f64;
                // Distinct runs of the point: the seeds of an M = 0 point share one.
                let distinct: std::collections::HashSet<&str> = plan
                    .runs
                    .iter()
                    .filter(|x| x.point == r.point)
                    .map(|x| x.key.as_str())
                    .collect();
                total += work * distinct.len() as f64;
                println!(
                    "  [{}] {} points, {} bonds, dt {:.3e} s, ≈ {} {}, ≈ {:.2e} bond updates per run",
                    label.join(", "),
                    e.points,
                    e.bonds,
                    e.dt,
                    e.steps,
                    e.unit,
                    work
                );
            }
            Err(err) => println!("  [{}] cannot be set up: {err}", label.join(", ")),
        }
    }
    // 1e9 bond updates/s per thread is what `pdstudy bench` measures on the reference machine.
    if let Some(w) = crate::scene::warnings::cost_warning(total, rayon::current_num_threads(), HUGE)
    {
        println!("warning: {w}");
    }
    let threads = rayon::current_num_threads() as f64;
    println!(
        "estimated cost: {:.2e} bond updates ≈ {:.1} min on {} threads at 1e9 bond updates/s per thread (`pdstudy bench` measures this machine)",
        total,
        total / (1e9 * threads) / 60.0,
        threads
    );
}

/// More bond updates than this (≈ 14 h on 2 threads) earn a warning.
const HUGE: f64 = 1e14;

/// The scene warnings of every grid point, once each.
fn warn_plan(study: &StudyFile, plan: &Plan) {
    let mut seen = std::collections::HashSet::new();
    for r in plan.runs.iter().filter(|r| r.seed_index == 0) {
        for w in crate::scene::warnings::warnings(study.scene, &r.params) {
            if seen.insert(w.clone()) {
                eprintln!("warning: {w}");
            }
        }
    }
}

pub fn run(args: &RunArgs) -> Result<(), CliError> {
    if crate::study::suite::is_suite(&args.study) {
        return run_suite(args);
    }
    let study = StudyFile::load(&args.study)?;
    let plan = Plan::expand(&study)?;
    if !args.dry_run {
        warn_plan(&study, &plan);
    }
    if args.dry_run {
        dry_run(&study, &plan);
        return Ok(());
    }
    let shard = match &args.shard {
        Some(s) => Some(Shard::parse(s).map_err(|e| format!("--shard: {e}"))?),
        None => {
            Shard::from_slurm(|k| std::env::var(k).ok()).map_err(|e| format!("Slurm array: {e}"))?
        }
    };
    let store = Store::open(&study.output)?;
    keep_study_file(&args.study, &study.output)?;
    let done = run_plan(&study, &plan, &store, shard).map_err(CliError::Failed)?;
    eprintln!(
        "{}: {} runs in this {}: {} already stored, {} run now ({} not ok)",
        study.name,
        done.in_shard,
        if shard.is_some() { "shard" } else { "study" },
        done.already_done,
        done.ran,
        done.failed
    );
    if shard.is_none() {
        let (_, _, c) = collect(&study.output, &args.command_line).map_err(CliError::Failed)?;
        println!(
            "wrote {} ({} of {} runs, {} not ok)",
            c.path.display(),
            c.stored,
            c.planned,
            c.failed
        );
    } else {
        println!(
            "shard done; merge with `pdstudy collect {}`",
            study.output.display()
        );
    }
    Ok(())
}

/// Keeps the study file beside the results, for `collect`. A different study under the same
/// folder replaces it: its runs have other keys, so old records are then ignored, not mixed.
fn keep_study_file(src: &Path, output: &Path) -> Result<(), CliError> {
    keep_file(src, &kept_study(output), "study")
}

/// Copies `src` to `dst` (atomically); a different file already at `dst` is kept as
/// `<stem>-<hash>.toml` beside it, so the tables of the runs it made can still be rebuilt.
fn keep_file(src: &Path, dst: &Path, stem: &str) -> Result<(), CliError> {
    let output = dst.parent().unwrap_or(Path::new("."));
    let bytes = std::fs::read(src).map_err(|e| format!("{}: {e}", src.display()))?;
    let previous = std::fs::read(dst).ok();
    if previous.as_deref() == Some(&bytes[..]) {
        return Ok(());
    }
    // Keep the file the folder's earlier runs belong to, so its tables can still be rebuilt
    // (`pdstudy collect` on a copy with it as <stem>.toml); nothing is lost.
    if let Some(old) = previous {
        let hash = crate::common::sha256_hex(&old);
        let keep = output.join(format!("{stem}-{}.toml", &hash[..12]));
        std::fs::write(&keep, &old).map_err(|e| format!("{}: {e}", keep.display()))?;
        eprintln!(
            "note: {} holds runs of a different version of this {stem} file; that file is kept as {}",
            output.display(),
            keep.display()
        );
    }
    let tmp = dst.with_extension(format!("toml.{}.tmp", std::process::id()));
    std::fs::write(&tmp, &bytes).map_err(|e| format!("{}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, dst).map_err(|e| format!("{}: {e}", dst.display()))?;
    Ok(())
}

/// The copy of a suite file kept beside its results.
fn kept_suite(folder: &Path) -> PathBuf {
    folder.join("suite.toml")
}

/// `pdstudy run` on a suite file (study::suite): every case, then its tables and report.
fn run_suite(args: &RunArgs) -> Result<(), CliError> {
    let suite = Suite::load(&args.study)?;
    if args.shard.is_some() {
        return Err(CliError::User(format!(
            "{}: --shard: a suite runs on one machine; shard its cases as separate studies",
            args.study.display()
        )));
    }
    let mut seen = std::collections::HashSet::new();
    for case in &suite.cases {
        if let Ok((study, plan)) = &case.planned {
            for r in plan.runs.iter().filter(|r| r.seed_index == 0) {
                for w in crate::scene::warnings::warnings(study.scene, &r.params) {
                    if seen.insert(w.clone()) {
                        eprintln!("warning: {}: {w}", case.name);
                    }
                }
            }
        }
    }
    if args.dry_run {
        println!(
            "suite {} ({}): {} cases, output {}",
            suite.name,
            match suite.kind {
                crate::study::suite::SuiteKind::Convergence => "convergence",
                crate::study::suite::SuiteKind::Stability => "stability",
            },
            suite.cases.len(),
            suite.output.display()
        );
        for case in &suite.cases {
            match &case.planned {
                Ok((study, plan)) => {
                    let est = plan
                        .runs
                        .first()
                        .and_then(|r| crate::scene::run::estimate(study.scene, &r.params).ok());
                    let what = est.map_or(String::new(), |e| {
                        if e.points > 0 {
                            format!(", {} points, ≈ {} {}", e.points, e.steps, e.unit)
                        } else {
                            String::new()
                        }
                    });
                    let level = case
                        .level
                        .as_ref()
                        .map_or(String::new(), |(k, v)| format!(" {k} = {v}"));
                    println!(
                        "  {}: {}{level}, {} run(s){what}",
                        case.name,
                        case.scene,
                        plan.runs.len()
                    );
                }
                Err(e) => println!("  {}: refused before running: {e}", case.name),
            }
        }
        return Ok(());
    }
    std::fs::create_dir_all(&suite.output)
        .map_err(|e| format!("{}: cannot create the folder: {e}", suite.output.display()))?;
    keep_file(&args.study, &kept_suite(&suite.output), "suite")?;
    let (ran, failed) = suite.execute().map_err(CliError::Failed)?;
    eprintln!("{}: {ran} runs run now ({failed} not ok)", suite.name);
    write_suite(&suite, &args.command_line)
}

fn write_suite(suite: &Suite, command_line: &str) -> Result<(), CliError> {
    let results = suite.results().map_err(CliError::Failed)?;
    let w = crate::report::suite::write(suite, &results, command_line).map_err(CliError::Failed)?;
    for t in &w.tables {
        println!("wrote {}", t.display());
    }
    println!("wrote {}", w.report.display());
    if suite.kind == crate::study::suite::SuiteKind::Stability {
        println!(
            "{} of {} rows have the outcome their case requires",
            w.rows - w.failed_checks,
            w.rows
        );
    }
    Ok(())
}

pub fn collect_cmd(folder: &Path, command_line: &str) -> Result<(), CliError> {
    let kept = kept_suite(folder);
    if kept.exists() {
        // The folder is where the results are, wherever the suite file said.
        let suite = Suite::load_at(&kept, Some(folder))?;
        return write_suite(&suite, command_line);
    }
    let (_, _, c) = collect(folder, command_line).map_err(CliError::User)?;
    println!(
        "wrote {}: {} of {} planned runs ({} missing, {} not ok, {} stale records of an older study left out)",
        c.path.display(),
        c.stored,
        c.planned,
        c.missing,
        c.failed,
        c.stale
    );
    Ok(())
}
