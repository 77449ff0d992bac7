//! `pdstudy run STUDY.toml` and `pdstudy collect FOLDER`.

use crate::study::collect::{collect, kept_study};
use crate::study::exec::{Shard, run_plan};
use crate::study::store::Store;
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
                total += work * study.seeds as f64;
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
    let bytes = std::fs::read(src).map_err(|e| format!("{}: {e}", src.display()))?;
    let dst = kept_study(output);
    let previous = std::fs::read(&dst).ok();
    if previous.as_deref() == Some(&bytes[..]) {
        return Ok(());
    }
    // Keep the study file the folder's earlier runs belong to, so its tables can still be
    // rebuilt (`pdstudy collect` on a copy with it as study.toml); nothing is lost.
    if let Some(old) = previous {
        let hash = crate::study::plan::sha256_hex(&old);
        let keep = output.join(format!("study-{}.toml", &hash[..12]));
        std::fs::write(&keep, &old).map_err(|e| format!("{}: {e}", keep.display()))?;
        eprintln!(
            "note: {} holds runs of a different version of this study file; its study file is kept as {}",
            output.display(),
            keep.display()
        );
    }
    let tmp = dst.with_extension(format!("toml.{}.tmp", std::process::id()));
    std::fs::write(&tmp, &bytes).map_err(|e| format!("{}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, &dst).map_err(|e| format!("{}: {e}", dst.display()))?;
    Ok(())
}

pub fn collect_cmd(folder: &Path, command_line: &str) -> Result<(), CliError> {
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
