//! `pdstudy run SUITE.toml` and `pdstudy collect` of a suite folder: every case, then the
//! suite's tables and report.

use crate::pipeline::keep::{keep_file, kept_suite};
use crate::pipeline::{Error, Notice};
use crate::report::suite_tables::Written;
use crate::study::suite::{Suite, SuiteKind};
use crate::study::{OtherPhysics, Progress};
use std::path::Path;

/// What a suite run (or collect) did.
#[derive(Debug, Clone)]
pub struct SuiteDone {
    /// Runs done now (0 for collect).
    pub ran: usize,
    /// Of those, not `ok`.
    pub failed: usize,
    /// The tables and report written.
    pub written: Written,
    /// Convergence or stability.
    pub kind: SuiteKind,
}

/// The scene warnings of every case, once each, with the case's name.
pub fn suite_warnings(suite: &Suite) -> Vec<String> {
    let mut seen = std::collections::HashSet::new();
    let mut out = Vec::new();
    for case in &suite.cases {
        if let Ok((study, plan)) = &case.planned {
            for p in &plan.points {
                for w in crate::scene::warnings(study.scene, &p.params) {
                    if seen.insert(w.clone()) {
                        out.push(format!("{}: {w}", case.name));
                    }
                }
            }
        }
    }
    out
}

/// One line per case for `--dry-run`: its scene, level, runs and size, or why it is refused.
pub fn suite_dry_run(suite: &Suite) -> Vec<String> {
    let mut out = Vec::new();
    for case in &suite.cases {
        match &case.planned {
            Ok((study, plan)) => {
                let est = plan
                    .points
                    .first()
                    .and_then(|p| study.scene.estimate(&p.params).ok());
                let what = est.map_or(String::new(), |e| {
                    if e.points > 0 {
                        format!(", {} points, ≈ {} {}", e.points, e.steps, e.unit)
                    } else {
                        String::new()
                    }
                });
                let level = case.level.as_ref().map_or(String::new(), |(k, v)| {
                    let value = crate::common::Value::Float(*v);
                    format!(" {}", crate::report::present::grid_value(k, &value))
                });
                out.push(format!(
                    "  {}: {}{level}, {} run(s){what}",
                    case.name,
                    case.scene,
                    plan.runs.len()
                ));
            }
            Err(e) => out.push(format!("  {}: refused before running: {e}", case.name)),
        }
    }
    out
}

/// Runs every case's missing runs, then writes the suite's tables and report.
pub fn run_suite(
    path: &Path,
    suite: &Suite,
    command: &str,
    physics: OtherPhysics,
    progress: &dyn Progress,
    notify: &dyn Fn(Notice),
) -> Result<SuiteDone, Error> {
    crate::report::create_dir(&suite.output)?;
    if let Some(n) = keep_file(path, &kept_suite(&suite.output), "suite")? {
        notify(Notice::Note(n));
    }
    let (ran, failed) = suite.execute(physics, progress)?;
    let results = suite.results()?;
    let written = crate::report::suite_tables::write(suite, &results, command)?;
    Ok(SuiteDone {
        ran,
        failed,
        written,
        kind: suite.kind,
    })
}

/// `pdstudy collect FOLDER` of a suite folder, if the folder holds a kept suite file.
pub fn collect_suite(folder: &Path, command: &str) -> Result<Option<SuiteDone>, Error> {
    let kept = kept_suite(folder);
    if !kept.exists() {
        return Ok(None);
    }
    // The folder is where the results are, wherever the suite file said.
    let suite = Suite::load_at(&kept, Some(folder))?;
    let results = suite.results()?;
    let written = crate::report::suite_tables::write(&suite, &results, command)?;
    Ok(Some(SuiteDone {
        ran: 0,
        failed: 0,
        written,
        kind: suite.kind,
    }))
}
