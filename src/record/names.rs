//! The metrics a study can ask for, by column name ([`METRICS`]), and what they need from a
//! run.

use crate::record::{METRICS, MetricDef, MetricKind};
use crate::scene::params::nearest;

/// The metric called `name`, if there is one.
pub fn metric(name: &str) -> Option<&'static MetricDef> {
    METRICS.iter().find(|m| m.name == name)
}

/// The metric holding `metric`'s run-by-run resolution, if it has one (SPEC §3 revision 2):
/// requesting the metric requests its resolution too.
pub fn resolution_metric(metric: &str) -> Option<&'static str> {
    self::metric(metric)?.resolution.carrier()
}

/// The table type of a metric (a number for a name that is none).
pub fn metric_kind(name: &str) -> MetricKind {
    metric(name).map_or(MetricKind::Float, |m| m.kind)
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
            names: METRICS.iter().map(|m| m.name).collect(),
        }
    }

    /// Parses metric names (duplicates dropped; each metric's resolution metric added after
    /// the names given, see [`resolution_metric`]); an unknown one is an error naming the
    /// nearest valid name.
    pub fn parse<'a>(names: impl IntoIterator<Item = &'a str>) -> Result<MetricSet, UnknownMetric> {
        let mut out = Vec::new();
        for n in names {
            let n = n.trim();
            match metric(n) {
                Some(m) => {
                    if !out.contains(&m.name) {
                        out.push(m.name)
                    }
                }
                None => {
                    let hint = nearest(n, METRICS.iter().map(|m| m.name))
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
        self.names
            .iter()
            .any(|n| metric(n).is_some_and(|m| m.needs_history))
    }
}
