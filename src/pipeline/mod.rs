//! The commands a user runs, from input to files: a study (`pdstudy run STUDY.toml`), a suite
//! (`pdstudy run SUITE.toml`), `pdstudy collect FOLDER`, `pdstudy status FOLDER`, `pdstudy provenance ROOT` and one scene
//! (`pdstudy scene`). This
//! is the only module that joins the study layer (plans, runs, records) and the report layer
//! (tables, figures, report). It returns what it did as data; the CLI prints it.

mod error;
mod keep;
mod paper_figures;
mod provenance;
mod scene;
mod snapshot_runs;
mod status;
mod study;
mod suite;

pub use crate::report::suite_tables::Written;
pub use crate::report::{Collected, ReportError, generated_docs};
pub use error::Error;
pub use paper_figures::{PaperFigureArgs, paper_figures, readme};
pub use provenance::{CodeRuns, ProvenanceReport, provenance, provenance_markdown};
pub use scene::{
    PreparedScene, SceneOutputs, SceneRequest, SceneResult, prepare_scene, run_scene, scene_outputs,
};
pub use status::{Counts, StudyStatus, status};
pub use study::{
    DryRun, PointEstimate, StudyDone, collect, dry_run, plan_warnings, run_study, stored_runs,
};
pub use suite::{SuiteDone, collect_suite, run_suite, suite_dry_run, suite_warnings};

use std::path::Path;

/// Something the user should hear about while a command runs, in order.
#[derive(Debug, Clone, PartialEq)]
pub enum Notice {
    /// Information (e.g. an older study file kept beside its runs).
    Note(String),
    /// Something went wrong without failing the command (e.g. a snapshot figure).
    Warning(String),
}

/// Whether a TOML file is a suite (has a `[suite]` table) rather than a study.
pub fn is_suite(path: &Path) -> bool {
    crate::study::suite::is_suite(path)
}
