//! The stored record of one run: what was run (key, grid values, seed), how it ended, its
//! metric values, its cost and, for quasi-static runs, its force–displacement curve.

use crate::common::Value;
use crate::record::Provenance;
use crate::scene::Status;
use serde::{Deserialize, Serialize};

/// A metric value as stored: typed, null where undefined. Written as the bare JSON value
/// (`true`, `3`, `0.25`).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum MetricValue {
    /// A yes/no.
    Bool(bool),
    /// A count.
    Int(i64),
    /// A number.
    Float(f64),
}

/// Read as serde's untagged enum read it (a bool, then an integer that fits i64, then any
/// number), through [`Value`]'s reader: serde's untagged reader buffers every value and
/// builds an error message for each variant it rejects, which was most of `pdstudy
/// collect`'s parsing time at 10⁶ records of 16 metrics.
impl<'de> Deserialize<'de> for MetricValue {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        match Value::deserialize(d)? {
            Value::Bool(b) => Ok(MetricValue::Bool(b)),
            Value::Int(i) => Ok(MetricValue::Int(i)),
            Value::Float(x) => Ok(MetricValue::Float(x)),
            Value::Text(t) => Err(serde::de::Error::invalid_type(
                serde::de::Unexpected::Str(&t),
                &"a yes/no, a count or a number",
            )),
        }
    }
}

impl MetricValue {
    /// The value as a number for statistics: finite numbers as they are, counts as numbers,
    /// yes/no as 1/0; a non-finite number is none.
    pub fn statistic(&self) -> Option<f64> {
        match *self {
            MetricValue::Float(x) if x.is_finite() => Some(x),
            MetricValue::Int(i) => Some(i as f64),
            MetricValue::Bool(b) => Some(if b { 1.0 } else { 0.0 }),
            MetricValue::Float(_) => None,
        }
    }
}

/// What a run cost and how big it was (SPEC §3 "Cost").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Cost {
    /// Wall time without setup, s.
    pub wall_s: f64,
    /// Building the system, s (scene::Profile).
    #[serde(default)]
    pub setup_s: f64,
    /// Time stepping or relaxation, s.
    #[serde(default)]
    pub solver_s: f64,
    /// Crack sampling, s.
    #[serde(default)]
    pub sampling_s: f64,
    /// Snapshots, s.
    #[serde(default)]
    pub snapshot_s: f64,
    /// Steps (dynamic) or relaxation iterations (quasi-static).
    pub steps: u64,
    /// Load increments (quasi-static).
    pub increments: u64,
    /// Lattice points.
    pub points: u64,
    /// Directed bonds.
    pub bonds: u64,
    /// Time step, s.
    pub dt: f64,
    /// Critical time step, s.
    pub dt_critical: f64,
    /// Δx/c_L, s.
    pub dt_wave: f64,
    /// Directed bonds × steps / wall time.
    pub bond_updates_per_s: f64,
    /// Threads of the pool.
    pub threads: u64,
    /// Instruction set of the force loop (empty in records written before it was kept).
    #[serde(default)]
    pub isa: String,
}

impl Cost {
    /// The cost of a run that did not run (refused, or a copy).
    pub fn none(threads: u64) -> Cost {
        Cost {
            wall_s: 0.0,
            setup_s: 0.0,
            solver_s: 0.0,
            sampling_s: 0.0,
            snapshot_s: 0.0,
            steps: 0,
            increments: 0,
            points: 0,
            bonds: 0,
            dt: 0.0,
            dt_critical: 0.0,
            dt_wave: 0.0,
            bond_updates_per_s: 0.0,
            threads,
            isa: String::new(),
        }
    }

    /// Zeroes the time fields (a copy of a shared run costs nothing).
    pub fn clear_times(&mut self) {
        self.wall_s = 0.0;
        self.setup_s = 0.0;
        self.solver_s = 0.0;
        self.sampling_s = 0.0;
        self.snapshot_s = 0.0;
    }
}

/// One finished run as stored in `<output>/runs/<key>.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// The run key (SHA-256 of everything that determines the run).
    pub key: String,
    /// The study's name.
    pub study: String,
    /// Position in the plan.
    pub index: u64,
    /// Grid point index.
    pub point: u64,
    /// (axis key, value) of the grid point.
    pub grid: Vec<(String, Value)>,
    /// Seed index.
    pub seed_index: u64,
    /// Base seed of the study.
    pub base_seed: u64,
    /// How the run ended.
    pub status: Status,
    /// The error or warning message.
    pub message: Option<String>,
    /// Why the run ended.
    pub stop_reason: String,
    /// The requested metrics, in the study's order (null where undefined).
    pub metrics: Vec<(String, Option<MetricValue>)>,
    /// The run's cost.
    pub cost: Cost,
    /// Quasi-static runs: (displacement m, force N).
    pub curve: Vec<(f64, f64)>,
    /// pdstudy version that ran it.
    pub version: String,
    /// The code that ran it: commit, tree state, physics fingerprint (empty in records
    /// written before it was recorded).
    #[serde(default)]
    pub provenance: Provenance,
    /// The shard that ran it (`i/N`), if sharded.
    pub shard: Option<String>,
    /// Set on the copies of a shared run (the seeds of a deterministic grid point, study::plan):
    /// the plan index of the run that was done. Copies carry no compute time and never count
    /// as replicates.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub copy_of: Option<u64>,
}

impl RunRecord {
    /// The stored value of a metric, if defined.
    pub fn metric(&self, name: &str) -> Option<&MetricValue> {
        self.metrics
            .iter()
            .find(|(n, _)| n == name)
            .and_then(|(_, v)| v.as_ref())
    }

    /// Whether the run ended `ok`.
    pub fn is_ok(&self) -> bool {
        self.status == Status::Ok
    }

    /// A metric's value usable in statistics: from `ok` runs only, finite; counts as numbers,
    /// yes/no as 1/0.
    pub fn value(&self, metric: &str) -> Option<f64> {
        if !self.is_ok() {
            return None;
        }
        self.metric(metric)?.statistic()
    }

    /// A yes/no metric of an `ok` run.
    pub fn flag(&self, metric: &str) -> Option<bool> {
        if !self.is_ok() {
            return None;
        }
        match self.metric(metric)? {
            MetricValue::Bool(b) => Some(*b),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::MetricValue::{self, *};

    /// The values the untagged reader gave, kind and bits, and its refusals.
    #[test]
    fn metric_values_read_as_the_untagged_enum_did() {
        let read = |s: &str| serde_json::from_str::<Option<MetricValue>>(s).ok();
        assert_eq!(read("true"), Some(Some(Bool(true))));
        assert_eq!(read("3"), Some(Some(Int(3))));
        assert_eq!(read("-9223372036854775808"), Some(Some(Int(i64::MIN))));
        assert_eq!(
            read("9223372036854775808"),
            Some(Some(Float(2f64.powi(63))))
        );
        assert_eq!(read("3.0"), Some(Some(Float(3.0))));
        assert_eq!(
            read("-0.0").map(|v| v.map(|v| match v {
                Float(x) => x.to_bits(),
                _ => 0,
            })),
            Some(Some((-0.0f64).to_bits()))
        );
        assert_eq!(read("1e-310"), Some(Some(Float(1e-310))));
        assert_eq!(read("null"), Some(None));
        assert_eq!(read("\"3\""), None);
        assert_eq!(read("[1]"), None);
        for v in [Bool(false), Int(-7), Float(0.1), Float(1e300)] {
            let text = serde_json::to_string(&v).unwrap();
            assert_eq!(
                serde_json::from_str::<MetricValue>(&text).unwrap(),
                v,
                "{text}"
            );
        }
    }
}
