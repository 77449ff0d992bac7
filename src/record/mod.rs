//! What one run produced, as it is kept: the metrics a study can ask for, one table entry each
//! ([`METRICS`], [`MetricDef`]), the names a study asks for ([`MetricSet`]), the crack
//! histories a run's observer keeps ([`CrackHistory`]), one value per metric
//! ([`MetricValues`], [`RunMetrics`]), the stored record ([`RunRecord`]), the folder of
//! records ([`Store`]) and the records as read from it, compact ([`StoredRuns`],
//! [`CompactRecord`]), and which code made each run ([`Provenance`], [`fingerprint`]).
//!
//! This layer turns a [`crate::scene::RunOutcome`] into data; it knows nothing of grids,
//! statistics or files other than its own records.

mod compact;
pub mod fingerprint;
mod finished;
mod history;
mod metric_def;
mod metric_table;
mod names;
mod provenance;
mod run;
mod store;
mod stored;
mod values;

pub use compact::{CompactRecord, Text, Texts};
pub use finished::{BranchAngles, Finished};
pub use history::CrackHistory;
pub use metric_def::{
    ChartRule, MetricClass, MetricDef, MetricKind, Resolution, Statistic, Unit, ValueFn,
};
pub use metric_table::METRICS;
pub use names::{MetricSet, UnknownMetric, metric, metric_kind, resolution_metric};
pub use provenance::{Provenance, TOOLCHAIN};
pub use run::{Cost, MetricValue, RunRecord};
pub use store::{Store, StoreError};
pub use stored::StoredRuns;
pub use values::{MetricValues, RunMetrics, metric_value};
