//! The resolution of each metric at a grid point (SPEC §3 revision 2): the smallest effect the
//! lattice and the sampling can tell apart. A difference below it is "below resolution", never
//! a finding.
//!
//! - angles and speeds: their resolution depends on the run (the fitted length, the sampling),
//!   so it is a metric of its own ([`crate::record::resolution_metric`]); a grid point's
//!   resolution is the mean over its runs;
//! - lengths, positions and lateral offsets: the lattice spacing Δx;
//! - branching times: the crack sampling interval.
//!
//! Counts, proportions, indices, energies and loads have no lattice resolution here (None).

use crate::record::resolution_metric;
use crate::report::groups::Group;

/// Metrics measured in lattice positions: resolution Δx.
const LENGTHS: [&str; 7] = [
    "crack_length",
    "crack_tip_x",
    "crack_tip_y",
    "branch_point_x",
    "branch_point_y",
    "lateral_offset",
    "abs_lateral_offset",
];

/// The resolution of `metric` at grid point `g`, in the metric's unit, if it has one.
pub fn resolution(metric: &str, g: &Group) -> Option<f64> {
    if let Some(r) = resolution_metric(metric) {
        let v = g.values(r);
        return (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
    }
    if LENGTHS.contains(&metric) {
        return Some(g.spacing);
    }
    if metric == "branching_time" {
        return g.sample_interval;
    }
    None
}

/// The resolution of a comparison of two grid points, from theirs: the coarser of the two
/// (an effect must exceed both to be resolved).
pub fn coarser(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(x), Some(y)) => Some(x.max(y)),
        (x, y) => x.or(y),
    }
}
