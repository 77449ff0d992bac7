//! Tables, figures and report of a suite (SPEC §7, issue 7), from its stored runs only.
//!
//! Convergence: one row per series level and quantity (Δx, m, points, bonds, steps, wall s,
//! value, reference, error) in `convergence.parquet`; per series and quantity the observed
//! order (least-squares slope of log error against log of the refined parameter, and against
//! log wall time) and the recommendation — the cheapest level (bonds × steps) that meets the
//! target (the series' `target_error`, else the suite's), with every costlier level meeting it
//! too — in `orders.parquet`; the log–log figures; `report.md`.
//!
//! Stability: one row per case and seed in `stability.parquet` with its status, Δt/Δt_c,
//! energy error, max displacement, the non-finite flag, and whether the case has the outcome
//! it must have (`verdict`), with the reason.

mod convergence;
mod stability;

use crate::common::write_atomic;
use crate::record::{MetricValue, RunRecord};
use crate::report::ReportError;
use crate::study::suite::{CaseResult, Suite, SuiteKind};
use crate::table::{Table, write_parquet};
use std::fmt::Write as _;
use std::path::PathBuf;

pub(super) fn float(r: &RunRecord, name: &str) -> Option<f64> {
    match r.metric(name)? {
        MetricValue::Float(x) => Some(*x),
        MetricValue::Int(i) => Some(*i as f64),
        MetricValue::Bool(_) => None,
    }
}

pub(super) fn flag(r: &RunRecord, name: &str) -> Option<bool> {
    match r.metric(name)? {
        MetricValue::Bool(b) => Some(*b),
        _ => None,
    }
}

/// Table metadata, as the study tables carry it.
fn metadata(suite: &Suite, command: &str) -> Vec<(String, String)> {
    crate::report::table_metadata(
        [
            ("suite", suite.name.as_str().into()),
            ("suite_file_sha256", suite.file_hash.as_str().into()),
        ],
        command,
    )
}

/// The head of a suite's report: title, description, provenance, compute, one more line.
pub(super) fn header(
    s: &mut String,
    kind: &str,
    suite: &Suite,
    command: &str,
    wall: f64,
    last: &str,
) {
    let _ = writeln!(s, "# {kind} suite `{}`\n", suite.name);
    if !suite.description.is_empty() {
        let _ = writeln!(s, "{}\n", suite.description);
    }
    let _ = writeln!(
        s,
        "- suite file: `{}` (sha256 {})\n- command: `{command}`\n- pdstudy {} ({})\n- compute: {wall:.1} s of run wall time in all\n- {last}\n",
        suite.path.display(),
        &suite.file_hash[..suite.file_hash.len().min(12)],
        env!("CARGO_PKG_VERSION"),
        env!("PDSTUDY_GIT_COMMIT"),
    );
}

pub(super) fn fmt(x: Option<f64>) -> String {
    match x {
        Some(v) if v.is_finite() => {
            if v != 0.0 && (v.abs() < 1e-3 || v.abs() >= 1e5) {
                format!("{v:.3e}")
            } else {
                format!("{v:.4}")
            }
        }
        _ => "–".into(),
    }
}

/// What [`write`] produced.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    /// The Parquet tables written.
    pub tables: Vec<PathBuf>,
    /// The report written.
    pub report: PathBuf,
    /// Stability: rows without the required outcome; convergence: 0.
    pub failed_checks: usize,
    /// Rows of the main table.
    pub rows: usize,
}

/// Writes the suite's tables, figures and report into its output folder.
pub fn write(suite: &Suite, results: &[CaseResult], command: &str) -> Result<Written, ReportError> {
    let folder = &suite.output;
    crate::report::create_dir(folder)?;
    let meta = metadata(suite, command);
    let put = |t: &Table, name: &str| -> Result<PathBuf, ReportError> {
        let p = folder.join(name);
        write_parquet(t, &meta, &p)?;
        Ok(p)
    };
    let (tables, text, failed, n) = match suite.kind {
        SuiteKind::Convergence => {
            let rows = convergence::convergence_rows(suite, results);
            let orders = convergence::order_rows(suite, &rows);
            let a = put(&convergence::table(&rows)?, "convergence.parquet")?;
            let b = put(&convergence::orders_table(&orders)?, "orders.parquet")?;
            let figs = convergence::figures(folder, suite, &rows, &orders)?;
            let text = convergence::report(suite, &rows, &orders, &figs, folder, command);
            (vec![a, b], text, 0, rows.len())
        }
        SuiteKind::Stability => {
            let rows = stability::stability_rows(suite, results);
            let a = put(&stability::table(&rows)?, "stability.parquet")?;
            let failed = rows.iter().filter(|r| !r.pass).count();
            (
                vec![a],
                stability::report(suite, &rows, command),
                failed,
                rows.len(),
            )
        }
    };
    let report = folder.join("report.md");
    write_atomic(&report, text.as_bytes())?;
    Ok(Written {
        tables,
        report,
        failed_checks: failed,
        rows: n,
    })
}
