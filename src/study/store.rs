//! Finished runs on disk: one JSON file per run, `<output>/runs/<key>.json`, written through a
//! temporary file and a rename, so a crash, Ctrl-C or `kill -9` loses at most the runs in
//! flight and never leaves a half-written record. A rerun reads what is there and skips it.

use crate::common::Value;
use crate::measure::RunMetrics;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::fs;
use std::path::{Path, PathBuf};

/// A metric value as stored: typed, null where undefined.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum MetricValue {
    Bool(bool),
    Int(i64),
    Float(f64),
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Cost {
    pub wall_s: f64,
    /// Where the time went (scene::run::Profile).
    #[serde(default)]
    pub setup_s: f64,
    #[serde(default)]
    pub solver_s: f64,
    #[serde(default)]
    pub sampling_s: f64,
    #[serde(default)]
    pub snapshot_s: f64,
    pub steps: u64,
    pub increments: u64,
    pub points: u64,
    pub bonds: u64,
    pub dt: f64,
    pub dt_critical: f64,
    pub dt_wave: f64,
    pub bond_updates_per_s: f64,
    pub threads: u64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    pub key: String,
    pub study: String,
    pub index: u64,
    pub point: u64,
    pub grid: Vec<(String, Value)>,
    pub seed_index: u64,
    pub base_seed: u64,
    pub status: String,
    pub message: Option<String>,
    pub stop_reason: String,
    pub metrics: Vec<(String, Option<MetricValue>)>,
    pub cost: Cost,
    /// Quasi-static runs: (displacement m, force N).
    pub curve: Vec<(f64, f64)>,
    pub version: String,
    pub shard: Option<String>,
    /// Set on the copies of a shared run (the seeds of an M = 0 grid point, study::plan): the
    /// plan index of the run that was done. Copies carry no compute time.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub copy_of: Option<u64>,
}

impl RunRecord {
    pub fn metric(&self, name: &str) -> Option<&MetricValue> {
        self.metrics
            .iter()
            .find(|(n, _)| n == name)
            .and_then(|(_, v)| v.as_ref())
    }
}

fn f(v: Option<f64>) -> Option<MetricValue> {
    v.filter(|x| x.is_finite()).map(MetricValue::Float)
}

/// The value of a named metric (crate::measure::METRICS).
pub fn metric_value(m: &RunMetrics, name: &str) -> Option<MetricValue> {
    match name {
        "crack_length" => f(m.crack_length),
        "crack_tip_x" => f(m.crack_tip.map(|p| p.0)),
        "crack_tip_y" => f(m.crack_tip.map(|p| p.1)),
        "deflection_angle" => f(m.deflection_angle),
        "abs_deflection" => f(m.abs_deflection),
        "branch_count" => m.branch_count.map(MetricValue::Int),
        "branched" => m.branched.map(MetricValue::Bool),
        "branching_time" => f(m.branching_time),
        "branch_point_x" => f(m.branch_point.map(|p| p.0)),
        "branch_point_y" => f(m.branch_point.map(|p| p.1)),
        "asymmetry_index" => f(m.asymmetry_index),
        "max_crack_speed" => f(m.max_crack_speed),
        "mean_crack_speed" => f(m.mean_crack_speed),
        "max_speed_ratio" => f(m.max_speed_ratio),
        "mean_speed_ratio" => f(m.mean_speed_ratio),
        "peak_load" => f(m.peak_load),
        "displacement_at_peak" => f(m.displacement_at_peak),
        "dissipated_energy" => f(Some(m.dissipated_energy)),
        "energy_error" => f(m.energy_error),
        "initial_damage" => f(Some(m.initial_damage)),
        "final_damage" => f(m.final_damage),
        "rayleigh_speed" => f(m.rayleigh_speed),
        "max_displacement" => f(Some(m.max_displacement)),
        "non_finite" => Some(MetricValue::Bool(m.non_finite)),
        "validation_value" => f(m.validation_value),
        "validation_error" => f(m.validation_error),
        _ => None,
    }
}

/// Whether a metric is an integer count or a yes/no (for the table's column types).
pub fn metric_kind(name: &str) -> &'static str {
    match name {
        "branch_count" => "int",
        "branched" | "non_finite" => "bool",
        _ => "float",
    }
}

pub struct Store {
    dir: PathBuf,
}

impl Store {
    /// Opens (creating) `<output>/runs`; fails with a message naming the folder if it cannot be
    /// written.
    pub fn open(output: &Path) -> Result<Store, String> {
        let dir = output.join("runs");
        fs::create_dir_all(&dir)
            .map_err(|e| format!("{}: cannot create the folder: {e}", dir.display()))?;
        let probe = dir.join(".write-test");
        fs::write(&probe, b"ok")
            .map_err(|e| format!("{}: cannot write in the folder: {e}", dir.display()))?;
        let _ = fs::remove_file(&probe);
        Ok(Store { dir })
    }

    fn path(&self, key: &str) -> PathBuf {
        self.dir.join(format!("{key}.json"))
    }

    /// Writes a record atomically (temporary file in the same folder, fsync, rename).
    pub fn put(&self, r: &RunRecord) -> Result<(), String> {
        let path = self.path(&r.key);
        let tmp = self
            .dir
            .join(format!(".{}.{}.tmp", r.key, std::process::id()));
        let text = serde_json::to_vec_pretty(r).map_err(|e| e.to_string())?;
        let write = || -> std::io::Result<()> {
            use std::io::Write;
            let mut f = fs::File::create(&tmp)?;
            f.write_all(&text)?;
            f.sync_all()?;
            fs::rename(&tmp, &path)
        };
        write().map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Every readable record, by key. Unreadable files (none are expected: writes are atomic)
    /// are reported in the second value.
    pub fn all(&self) -> (HashMap<String, RunRecord>, Vec<String>) {
        let mut out = HashMap::new();
        let mut bad = Vec::new();
        let Ok(entries) = fs::read_dir(&self.dir) else {
            return (out, bad);
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.extension().is_none_or(|x| x != "json") {
                continue;
            }
            match fs::read(&p)
                .ok()
                .and_then(|b| serde_json::from_slice::<RunRecord>(&b).ok())
            {
                Some(r) => {
                    out.insert(r.key.clone(), r);
                }
                None => bad.push(p.display().to_string()),
            }
        }
        (out, bad)
    }
}
