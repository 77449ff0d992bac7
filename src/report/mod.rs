//! From stored runs to publishable statistics (SPEC §4–5): `runs.parquet` (one row per run),
//! `summary.parquet` (one row per grid point and metric), `comparisons.parquet`
//! (heterogeneity levels against each other, and a trend test against M), the study figures,
//! `sensitivity.parquet` of a Saltelli design ([`sensitivity`]), and `report.md`; for suites, their own tables and reports ([`suite_tables`]). Built from stored
//! records only, so it never reruns anything. Drawing is [`crate::figures`]'; this layer
//! decides what is drawn.

mod charts;
mod comparison_rows;
pub mod comparisons;
mod designs;
mod doc_table;
pub mod groups;
mod markdown;
mod metadata;
mod metrics_doc;
pub mod paper_figures;
mod paper_values;
pub(crate) mod present;
mod reference;
mod regression;
mod resolution;
mod runs_table;
mod seeds_table;
pub mod sensitivity;
mod sensitivity_chart;
mod sensitivity_md;
pub mod snapshots;
pub mod suite_tables;
pub mod summary;
mod threshold_chart;
mod thresholds;

pub use metadata::{metadata, table_metadata};
pub use metrics_doc::metrics_markdown;
pub use reference::reference_markdown;

/// The generated documentation, as (file name under `docs/`, Markdown): the key reference
/// and the metrics. `pdstudy docs` writes them; `tests/docs_reference.rs` compares them with
/// the committed files.
pub fn generated_docs() -> [(&'static str, String); 2] {
    [
        ("reference.md", reference_markdown()),
        ("metrics.md", metrics_markdown()),
    ]
}

use crate::common::{IoError, write_atomic};
use crate::figures::FigureError;
use crate::study::{PlacedRecord, Plan, StudyFile};
use crate::table::{TableError, write_parquet, write_parquet_rows};
use std::path::{Path, PathBuf};

/// A report that could not be written: an I/O or encoding failure, never a user error.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A Parquet table could not be built or written.
    #[error(transparent)]
    Table(#[from] TableError),
    /// A figure could not be drawn or written.
    #[error(transparent)]
    Figure(#[from] FigureError),
    /// A file or folder could not be written.
    #[error(transparent)]
    Io(#[from] IoError),
}

/// Creates a folder (and its parents).
pub(crate) fn create_dir(dir: &Path) -> Result<(), IoError> {
    std::fs::create_dir_all(dir).map_err(|e| IoError::new("create the folder", dir, e))
}

/// What a study's tables were built from.
#[derive(Debug, Clone, PartialEq)]
pub struct Collected {
    /// Runs in the plan.
    pub planned: usize,
    /// Of those, stored.
    pub stored: usize,
    /// Of those, not stored yet.
    pub missing: usize,
    /// Stored records that belong to no planned run (an older study), left out.
    pub stale: usize,
    /// Stored runs not `ok`.
    pub failed: usize,
    /// Distinct stored runs made by other physics than this binary's (kept: `--keep-stale`,
    /// or `pdstudy collect` of an older folder); the tables' metadata say which.
    pub other_physics: usize,
    /// `runs.parquet`.
    pub path: PathBuf,
}

/// The field figures under `figures/snapshots/`, relative to the study folder, sorted.
fn snapshot_figures(folder: &Path) -> Vec<String> {
    let root = folder.join("figures").join("snapshots");
    let mut out = Vec::new();
    for d in std::fs::read_dir(&root).into_iter().flatten().flatten() {
        for f in std::fs::read_dir(d.path()).into_iter().flatten().flatten() {
            let p = f.path();
            if p.extension().is_some_and(|e| e == "png" || e == "svg")
                && let Ok(rel) = p.strip_prefix(folder)
            {
                out.push(rel.display().to_string());
            }
        }
    }
    out.sort();
    out
}

/// Writes every table, the figures and `report.md` of a study into `folder` from its records
/// (in plan order, None where missing).
pub fn write_study(
    folder: &Path,
    study: &StudyFile,
    plan: &Plan,
    recs: &[Option<PlacedRecord>],
    stale: usize,
    command: &str,
) -> Result<Collected, ReportError> {
    let present: Vec<PlacedRecord> = recs.iter().flatten().copied().collect();
    let (provenance, other_physics) = metadata::runs_provenance(&present);
    let meta = metadata(study, command, None, &provenance);
    let path = folder.join("runs.parquet");
    write_parquet_rows(
        present.len(),
        &|rows| runs_table::table(study, plan, &present[rows]),
        &meta,
        &path,
    )?;
    let c = Collected {
        planned: plan.runs.len(),
        stored: present.len(),
        missing: plan.runs.len() - present.len(),
        stale,
        failed: present.iter().filter(|r| !r.is_ok()).count(),
        other_physics,
        path,
    };
    let groups = groups::groups(plan, recs);
    let srows = summary::rows(study, &groups);
    let st = summary::table(study, &groups, &srows)?;
    write_parquet(&st, &meta, &folder.join("summary.parquet"))?;
    let crows = comparisons::rows(study, &groups);
    let ct = comparisons::table(study, &crows)?;
    write_parquet(&ct, &meta, &folder.join("comparisons.parquet"))?;
    let mut statuses: Vec<(String, usize)> = Vec::new();
    for r in &present {
        let name = r.status().name();
        match statuses.iter_mut().find(|(s, _)| s == name) {
            Some(x) => x.1 += 1,
            None => statuses.push((name.to_string(), 1)),
        }
    }
    let wall_total = present.iter().map(|r| r.cost().wall_s).sum();
    // A Saltelli design's points are single runs across the input space: charts against M or
    // the load would draw one series of n = 1 per point; its figures are the indices'.
    let figures = if study.output_options.figures
        && study.design.kind != crate::study::DesignKind::Saltelli
    {
        charts::write(folder, study, &groups, &srows)?
    } else {
        Vec::new()
    };
    let designs = designs::write(folder, study, plan, &groups, &meta)?;
    let sens = write_sensitivity(folder, study, plan, recs, &meta)?;
    let snapshots = snapshot_figures(folder);
    let mut text = markdown::render(&markdown::ReportInput {
        study,
        collected: &c,
        groups: &groups,
        summary: &srows,
        comparisons: &crows,
        statuses,
        wall_total,
        figures,
        snapshots,
        command,
    });
    text.push_str(&designs.markdown);
    text.push_str(&sens);
    write_atomic(&folder.join("report.md"), text.as_bytes())?;
    Ok(c)
}

/// `sensitivity.parquet` and its figures for a Saltelli design; returns the report's
/// section (empty for other designs).
fn write_sensitivity(
    folder: &Path,
    study: &StudyFile,
    plan: &Plan,
    recs: &[Option<PlacedRecord>],
    meta: &[(String, String)],
) -> Result<String, ReportError> {
    let rows = sensitivity::rows(study, plan, recs);
    if rows.is_empty() {
        return Ok(String::new());
    }
    write_parquet(
        &sensitivity::table(&rows)?,
        meta,
        &folder.join("sensitivity.parquet"),
    )?;
    let mut figures = Vec::new();
    if study.output_options.figures {
        let dir = folder.join("figures");
        create_dir(&dir)?;
        figures = sensitivity_chart::write(
            &dir,
            &study.output_options.figure_format,
            &rows,
            &present::scene_line(study),
        )?;
    }
    Ok(sensitivity_md::section(study, &rows, &figures))
}
