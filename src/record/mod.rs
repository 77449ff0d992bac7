//! What one run produced, as it is kept: the metric names a study can ask for ([`MetricSet`]),
//! the crack histories a run's observer keeps ([`CrackHistory`]), one value per metric
//! ([`RunMetrics`]), the stored record ([`RunRecord`]), the folder of records ([`Store`]) and
//! the records as read from it, compact ([`StoredRuns`], [`CompactRecord`]), and which code
//! made each run ([`Provenance`], [`fingerprint`]).
//!
//! This layer turns a [`crate::scene::RunOutcome`] into data; it knows nothing of grids,
//! statistics or files other than its own records.

mod compact;
pub mod fingerprint;
mod history;
mod names;
mod provenance;
mod run;
mod store;
mod stored;
mod values;

pub use compact::{CompactRecord, Text, Texts};
pub use history::CrackHistory;
pub use names::{
    METRICS, MetricKind, MetricSet, RESOLVED_BY, UnknownMetric, metric_kind, resolution_metric,
};
pub use provenance::{Provenance, TOOLCHAIN};
pub use run::{Cost, MetricValue, RunRecord};
pub use store::{Store, StoreError};
pub use stored::StoredRuns;
pub use values::{RunMetrics, metric_value};
