//! `pdstudy run STUDY.toml | SUITE.toml` and `pdstudy collect FOLDER`: what they print.

use crate::cli::Failure;
use crate::cli::args::RunArgs;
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
    let plan = Plan::expand(&study).map_err(pipeline::Error::from)?;
    if args.dry_run {
        print_dry_run(&study, &plan);
        return Ok(());
    }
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
        &plan,
        shard,
        command_line,
        &print_notice,
    )?;
    let e = &done.executed;
    eprintln!(
        "{}: {} runs in this {}: {} already stored, {} run now ({} not ok)",
        study.name,
        e.in_shard,
        if shard.is_some() { "shard" } else { "study" },
        e.already_done,
        e.ran,
        e.failed
    );
    match &done.collected {
        Some(c) => println!(
            "wrote {} ({} of {} runs, {} not ok)",
            c.path.display(),
            c.stored,
            c.planned,
            c.failed
        ),
        None => println!(
            "shard done; merge with `pdstudy collect {}`",
            done.output.display()
        ),
    }
    Ok(())
}

fn print_dry_run(study: &StudyFile, plan: &Plan) {
    let d = pipeline::dry_run(study, plan);
    println!(
        "study {}: scene {}, {} grid point(s) × {} seed(s) = {} runs, output {}",
        study.name,
        study.scene,
        d.points,
        study.seeds,
        d.runs,
        study.output.display()
    );
    for (k, v) in &d.axes {
        println!("  grid {k}: {}", v.join(", "));
    }
    for w in pipeline::plan_warnings(study, plan) {
        eprintln!("warning: {w}");
    }
    for p in &d.estimates {
        match &p.estimate {
            Ok(e) => println!(
                "  [{}] {} points, {} bonds, dt {:.3e} s, ≈ {} {}, ≈ {:.2e} bond updates per run",
                p.label, e.points, e.bonds, e.dt, e.steps, e.unit, p.work
            ),
            Err(err) => println!("  [{}] cannot be set up: {err}", p.label),
        }
    }
    if let Some(w) = &d.cost_warning {
        println!("warning: {w}");
    }
    let threads = rayon::current_num_threads() as f64;
    println!(
        "estimated cost: {:.2e} bond updates ≈ {:.1} min on {} threads at 1e9 bond updates/s per thread (`pdstudy bench` measures this machine)",
        d.total,
        d.total / (1e9 * threads) / 60.0,
        threads
    );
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
    let done = pipeline::run_suite(&args.study, &suite, command_line, &print_notice)?;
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
    Ok(())
}
