//! The metrics a study can ask for, by column name, and what they need from a run.

use crate::scene::params::nearest;

/// Every metric a study can ask for (SPEC §3), by its column name.
pub const METRICS: [&str; 35] = [
    "crack_length",
    "crack_tip_x",
    "crack_tip_y",
    "deflection_angle",
    "abs_deflection",
    "deflection_resolution",
    "lateral_offset",
    "abs_lateral_offset",
    "branch_count",
    "branched",
    "branching_time",
    "branch_point_x",
    "branch_point_y",
    "branch_angle_high",
    "branch_angle_low",
    "branch_angle_resolution",
    "asymmetry_index",
    "max_crack_speed",
    "mean_crack_speed",
    "max_speed_resolution",
    "mean_speed_resolution",
    "max_speed_ratio",
    "mean_speed_ratio",
    "peak_load",
    "displacement_at_peak",
    "dissipated_energy",
    "energy_error",
    "damped_energy",
    "initial_damage",
    "final_damage",
    "rayleigh_speed",
    "max_displacement",
    "non_finite",
    "validation_value",
    "validation_error",
];

/// Metrics that need the crack's history (the samples during the run), not just its end.
const HISTORY: [&str; 8] = [
    "branched",
    "branching_time",
    "max_crack_speed",
    "mean_crack_speed",
    "max_speed_ratio",
    "mean_speed_ratio",
    "max_speed_resolution",
    "mean_speed_resolution",
];

/// The metric that carries a metric's resolution run by run (SPEC §3 revision 2), where the
/// resolution depends on the run (the fitted length of an angle, the sampling of a speed);
/// requesting the metric requests its resolution too. Lengths and positions have the lattice
/// spacing as their resolution and branching times the sample interval: those come from the
/// parameters and need no column.
pub const RESOLVED_BY: [(&str, &str); 8] = [
    ("deflection_angle", "deflection_resolution"),
    ("abs_deflection", "deflection_resolution"),
    ("branch_angle_high", "branch_angle_resolution"),
    ("branch_angle_low", "branch_angle_resolution"),
    ("max_crack_speed", "max_speed_resolution"),
    ("max_speed_ratio", "max_speed_resolution"),
    ("mean_crack_speed", "mean_speed_resolution"),
    ("mean_speed_ratio", "mean_speed_resolution"),
];

/// The metric holding `metric`'s run-by-run resolution, if it has one.
pub fn resolution_metric(metric: &str) -> Option<&'static str> {
    RESOLVED_BY
        .iter()
        .find(|(m, _)| *m == metric)
        .map(|(_, r)| *r)
}

/// How a metric is typed in the tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MetricKind {
    /// A number (f64).
    Float,
    /// A count (i64).
    Int,
    /// A yes/no, summarised as a proportion.
    Bool,
}

/// The table type of a metric.
pub fn metric_kind(name: &str) -> MetricKind {
    match name {
        "branch_count" => MetricKind::Int,
        "branched" | "non_finite" => MetricKind::Bool,
        _ => MetricKind::Float,
    }
}

/// A metric name that is not one of [`METRICS`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("unknown metric `{name}`{hint}")]
pub struct UnknownMetric {
    /// The name as given.
    pub name: String,
    /// "; did you mean `x`?" or empty.
    pub hint: String,
}

/// The metrics requested for a run; what they need decides what the run keeps.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MetricSet {
    names: Vec<&'static str>,
}

impl MetricSet {
    /// Every metric.
    pub fn all() -> MetricSet {
        MetricSet {
            names: METRICS.to_vec(),
        }
    }

    /// Parses metric names (duplicates dropped; each metric's resolution metric added after
    /// the names given, see [`RESOLVED_BY`]); an unknown one is an error naming the nearest
    /// valid name.
    pub fn parse<'a>(names: impl IntoIterator<Item = &'a str>) -> Result<MetricSet, UnknownMetric> {
        let mut out = Vec::new();
        for n in names {
            let n = n.trim();
            match METRICS.iter().find(|m| **m == n) {
                Some(m) => {
                    if !out.contains(m) {
                        out.push(*m)
                    }
                }
                None => {
                    let hint = nearest(n, METRICS.iter().copied())
                        .map(|h| format!("; did you mean `{h}`?"))
                        .unwrap_or_default();
                    return Err(UnknownMetric {
                        name: n.to_string(),
                        hint,
                    });
                }
            }
        }
        let resolutions: Vec<&'static str> =
            out.iter().filter_map(|m| resolution_metric(m)).collect();
        for r in resolutions {
            if !out.contains(&r) {
                out.push(r);
            }
        }
        Ok(MetricSet { names: out })
    }

    /// The names, in the order given.
    pub fn names(&self) -> &[&'static str] {
        &self.names
    }

    /// Whether `name` is requested.
    pub fn contains(&self, name: &str) -> bool {
        self.names.contains(&name)
    }

    /// Whether the run must keep the crack's history (a [`crate::record::CrackHistory`]); the
    /// other crack metrics come from the final crack alone.
    pub fn needs_history(&self) -> bool {
        self.names.iter().any(|n| HISTORY.contains(n))
    }
}
