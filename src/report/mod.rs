//! From stored runs to publishable statistics (SPEC §4–5): `summary.parquet` (one row per grid
//! point and metric), `comparisons.parquet` (heterogeneity levels against each other, and a
//! trend test against M), and `report.md`. Built by `pdstudy collect` (and at the end of an
//! unsharded `pdstudy run`) from the stored records only, so it never reruns anything.

pub mod comparisons;
pub mod figures;
pub mod groups;
pub mod markdown;
pub mod snapshots;
pub mod suite;
pub mod summary;
