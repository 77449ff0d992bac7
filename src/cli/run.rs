//! `pdstudy run STUDY.toml | SUITE.toml` and `pdstudy collect FOLDER`: what they print.

use crate::cli::Failure;
use crate::cli::args::RunArgs;
use crate::cli::progress::Shown;
use pdstudy::pipeline::{self, Notice};
use pdstudy::study::suite::{Suite, SuiteKind};
use pdstudy::study::{Plan, Shard, StudyFile};
use std::path::Path;

fn print_notice(n: Notice) {
    match n {
        Notice::Note(t) => eprintln!("note: {t}"),
        Notice::Warning(t) => eprintln!("warning: {t}"),
    }
}

/// `pdstudy run`.
pub fn run_file(args: &RunArgs, command_line: &str) -> Result<(), Failure> {
    if pipeline::is_suite(&args.study) {
        return run_suite(args, command_line);
    }
    let study = StudyFile::load(&args.study).map_err(pipeline::Error::from)?;
    if args.dry_run {
        let stored = pipeline::stored_runs(&study.output);
        let plan = Plan::resolve(&study, &stored).map_err(pipeline::Error::from)?;
        print_dry_run(&study, &plan, &stored);
        return Ok(());
    }
    let plan = Plan::expand(&study).map_err(pipeline::Error::from)?;
    for w in pipeline::plan_warnings(&study, &plan) {
        eprintln!("warning: {w}");
    }
    let shard = match &args.shard {
        Some(s) => Some(Shard::parse(s).map_err(|e| Failure::User(format!("--shard: {e}")))?),
        None => Shard::from_slurm(|k| std::env::var(k).ok())
            .map_err(|e| Failure::User(format!("Slurm array: {e}")))?,
    };
    let done = pipeline::run_study(
        &args.study,
        &study,
        shard,
        command_line,
        args.other_physics(),
        &Shown::default(),
        &print_notice,
    )?;
    let e = &done.executed;
    eprintln!(
        "{}: {} runs in this {}: {} already stored, {} run now ({} not ok)",
        match shard {
            Some(s) => format!("{} shard {}", study.name, s.label()),
            None => study.name.clone(),
        },
        e.in_shard,
        if shard.is_some() { "shard" } else { "study" },
        e.already_done,
        e.ran,
        e.failed
    );
    if let Some(s) = shard
        && (done.other_shards_missing > 0 || !done.waiting.is_empty())
    {
        eprintln!(
            "shard {}: {} run(s) of other shards are not stored yet; this shard planned what the \
             stored runs decide and ran its part of it",
            s.label(),
            done.other_shards_missing
        );
        for w in &done.waiting {
            eprintln!(
                "  {w}: rerun the shards (or one unsharded `pdstudy run`) once they are stored"
            );
        }
    } else {
        for w in &done.waiting {
            eprintln!("note: {w}");
        }
    }
    match &done.collected {
        Some(c) => {
            println!(
                "wrote {} ({} of {} runs, {} not ok)",
                c.path.display(),
                c.stored,
                c.planned,
                c.failed
            );
            where_to_read(c);
            other_physics_note(c);
        }
        None => println!(
            "shard done; merge with `pdstudy collect {}`",
            done.output.display()
        ),
    }
    Ok(())
}

/// Axis values printed in full up to this many; longer lists are elided in the middle.
const AXIS_VALUES: usize = 12;

fn print_dry_run(study: &StudyFile, plan: &Plan, stored: &pdstudy::record::StoredRuns) {
    let d = pipeline::dry_run(study, plan, stored);
    println!(
        "study {}: scene {}, {} grid point(s), {} runs planned now ({} distinct, {} stored), output {}",
        study.name,
        study.scene,
        d.points,
        d.runs,
        d.distinct,
        d.stored,
        study.output.display()
    );
    println!("  design: {}", d.design);
    println!("  seeds: {}", d.seeds);
    if let Some(n) = d.at_most {
        println!("  the plan grows from the stored runs: at most {n} runs");
    }
    for w in &d.waiting {
        println!("  {w}");
    }
    for (k, v) in &d.axes {
        let shown = if v.len() > AXIS_VALUES {
            let (a, b) = (&v[..AXIS_VALUES / 2], &v[v.len() - AXIS_VALUES / 2..]);
            format!("{}, … ({} values), {}", a.join(", "), v.len(), b.join(", "))
        } else {
            v.join(", ")
        };
        println!("  axis {k}: {shown}");
    }
    for w in pipeline::plan_warnings(study, plan) {
        eprintln!("warning: {w}");
    }
    for p in &d.estimates {
        let label = if p.label.is_empty() {
            "every grid point".to_string()
        } else {
            p.label.clone()
        };
        let size = format!("{} grid point(s), {} distinct run(s)", p.points, p.runs);
        match &p.estimate {
            Ok(e) => println!(
                "  [{label}] {size}: {} points, {} bonds, dt {:.3e} s, ≈ {} {}, ≈ {:.2e} bond updates per run{}",
                e.points,
                e.bonds,
                e.dt,
                e.steps,
                e.unit,
                p.work,
                e.seconds.map_or(String::new(), |s| format!(
                    ", ≈ {s:.1} s per run on one thread"
                ))
            ),
            Err(err) => println!("  [{label}] {size}: cannot be set up: {err}"),
        }
    }
    if let Some(w) = &d.cost_warning {
        println!("warning: {w}");
    }
    let threads = rayon::current_num_threads() as f64;
    match d.seconds {
        Some(s) => println!(
            "estimated cost: {:.2e} bond updates ≈ {:.1} min on {threads} threads (a step or force evaluation of each lattice timed on one thread just now, times the steps; runs share the threads)",
            d.total,
            s / threads / 60.0
        ),
        None => println!(
            "estimated cost: {:.2e} bond updates ≈ {:.1} min on {} threads at 1e9 bond updates/s per thread (`pdstudy bench` measures this machine)",
            d.total,
            d.total / (1e9 * threads) / 60.0,
            threads
        ),
    }
}

fn run_suite(args: &RunArgs, command_line: &str) -> Result<(), Failure> {
    let suite = Suite::load(&args.study).map_err(pipeline::Error::from)?;
    if args.shard.is_some() {
        return Err(Failure::User(format!(
            "{}: --shard: a suite runs on one machine; shard its cases as separate studies",
            args.study.display()
        )));
    }
    for w in pipeline::suite_warnings(&suite) {
        eprintln!("warning: {w}");
    }
    if args.dry_run {
        println!(
            "suite {} ({}): {} cases, output {}",
            suite.name,
            match suite.kind {
                SuiteKind::Convergence => "convergence",
                SuiteKind::Stability => "stability",
            },
            suite.cases.len(),
            suite.output.display()
        );
        for line in pipeline::suite_dry_run(&suite) {
            println!("{line}");
        }
        return Ok(());
    }
    let done = pipeline::run_suite(
        &args.study,
        &suite,
        command_line,
        args.other_physics(),
        &Shown::default(),
        &print_notice,
    )?;
    eprintln!(
        "{}: {} runs run now ({} not ok)",
        suite.name, done.ran, done.failed
    );
    print_suite(&done);
    Ok(())
}

fn print_suite(done: &pipeline::SuiteDone) {
    let w = &done.written;
    for t in &w.tables {
        println!("wrote {}", t.display());
    }
    println!("wrote {}", w.report.display());
    if done.kind == SuiteKind::Stability {
        println!(
            "{} of {} rows have the outcome their case requires",
            w.rows - w.failed_checks,
            w.rows
        );
    }
}

/// `pdstudy collect FOLDER`.
pub fn collect(folder: &Path, command_line: &str) -> Result<(), Failure> {
    if let Some(done) = pipeline::collect_suite(folder, command_line)? {
        print_suite(&done);
        return Ok(());
    }
    let c = pipeline::collect(folder, command_line)?;
    println!(
        "wrote {}: {} of {} planned runs ({} missing, {} not ok, {} stale records of an older study left out)",
        c.path.display(),
        c.stored,
        c.planned,
        c.missing,
        c.failed,
        c.stale
    );
    where_to_read(&c);
    other_physics_note(&c);
    Ok(())
}

/// Where a reader finds the report and the figures beside the tables.
fn where_to_read(c: &pipeline::Collected) {
    let Some(folder) = c.path.parent() else {
        return;
    };
    let report = folder.join("report.md");
    if report.is_file() {
        println!("report: {}", report.display());
    }
    let figures = folder.join("figures");
    if figures.is_dir() {
        println!("figures: {}", figures.display());
    }
}

/// Says so when the tables hold runs of other physics than this binary's.
fn other_physics_note(c: &pipeline::Collected) {
    if c.other_physics > 0 {
        eprintln!(
            "note: {} of the runs in these tables were made by other physics than this binary's \
             (kept; `runs.parquet` columns commit and physics, and the tables' metadata \
             `runs_provenance`, say which)",
            c.other_physics
        );
    }
}
