//! The expanded plan: the full factorial of the grid × seeds, each run with a stable key.
//!
//! A run's key is the SHA-256 of a canonical text of everything that determines its result:
//! the pdstudy version, the scene, every resolved parameter (sorted), the seed, the requested
//! metrics and snapshots. Changing any of them gives new keys, so results of a changed study
//! are never mixed with old ones; an unchanged run keeps its key and is not run again.
//!
//! Common random numbers: every grid point uses the same seed indices 0..seeds, so runs that
//! differ only in M or load share their random field (SPEC §1.5) and are paired.

use crate::common::Value;
use crate::common::sha256_hex;
use crate::model::HeterogeneitySeed;
use crate::scene::Params;
use crate::study::StudyFile;

#[derive(Debug, Clone)]
pub struct PlannedRun {
    /// Position in the plan (grid order, then seed).
    pub index: usize,
    /// Index of the grid point.
    pub point: usize,
    pub grid_values: Vec<(String, Value)>,
    pub seed_index: u64,
    pub seed: HeterogeneitySeed,
    pub params: Params,
    /// 64 hex digits.
    pub key: String,
}

impl PlannedRun {
    /// 1-based shard of this run among `count` (by its key, so independent of plan order).
    pub fn shard(&self, count: u64) -> u64 {
        let h = u64::from_str_radix(&self.key[..16], 16).unwrap_or(0);
        h % count + 1
    }
}

#[derive(Debug, Clone)]
pub struct Plan {
    pub runs: Vec<PlannedRun>,
    pub points: usize,
}

impl Plan {
    pub fn expand(study: &StudyFile) -> Result<Plan, crate::study::StudyError> {
        let mut combos: Vec<Vec<(String, Value)>> = vec![Vec::new()];
        for (key, values) in &study.grid {
            let mut next = Vec::with_capacity(combos.len() * values.len());
            for c in &combos {
                for v in values {
                    let mut c = c.clone();
                    c.push((key.clone(), v.clone()));
                    next.push(c);
                }
            }
            combos = next;
        }
        let mut runs = Vec::new();
        for (point, combo) in combos.iter().enumerate() {
            let mut params = study.params.clone();
            for (k, v) in combo {
                params
                    .set(k, v.clone())
                    .map_err(|e| crate::study::StudyError {
                        file: study.path.display().to_string(),
                        key: format!("grid.{k}"),
                        reason: e.reason,
                    })?;
            }
            preflight(study, &params)?;
            // With M = 0 nothing is drawn, so every seed gives the same run bit for bit: all
            // seeds share the key of seed 0 and it runs once (the records of the other seeds
            // are copies, see collect::records).
            let random = params.f64("heterogeneity") > 0.0;
            for seed_index in 0..study.seeds {
                let seed = HeterogeneitySeed {
                    base_seed: study.base_seed,
                    seed_index,
                };
                let key_seed = if random {
                    seed
                } else {
                    HeterogeneitySeed {
                        seed_index: 0,
                        ..seed
                    }
                };
                let key = run_key(study, &params, key_seed);
                runs.push(PlannedRun {
                    index: runs.len(),
                    point,
                    grid_values: combo.clone(),
                    seed_index,
                    seed,
                    params: params.clone(),
                    key,
                });
            }
        }
        Ok(Plan {
            runs,
            points: combos.len(),
        })
    }
}

fn run_key(study: &StudyFile, params: &Params, seed: HeterogeneitySeed) -> String {
    let mut text = format!(
        "pdstudy-run v{}\nscene={}\nbase_seed={}\nseed_index={}\n",
        env!("CARGO_PKG_VERSION"),
        study.scene.name(),
        seed.base_seed,
        seed.seed_index
    );
    for (k, v) in params.iter() {
        text += &format!("{k}={v}\n");
    }
    text += &format!("metrics={:?}\n", study.metrics.names());
    text += &format!("snapshots={:?}\n", study.output_options.snapshots);
    text += &format!("timeout={:?}\n", study.run_timeout);
    sha256_hex(text.as_bytes())
}

/// Checks that need the resolved parameters of a grid point: the material (ν, kernel/s0 rule)
/// and a Δt factor above 1 without opting in. Errors name the grid point.
fn preflight(study: &StudyFile, params: &Params) -> Result<(), crate::study::StudyError> {
    let err = |key: &str, reason: String| crate::study::StudyError {
        file: study.path.display().to_string(),
        key: key.to_string(),
        reason,
    };
    crate::scene::run::setup::material(params).map_err(|e| match e {
        crate::scene::run::SetupError::Model(m) => err(&m.key, m.reason),
        other => err("material", other.to_string()),
    })?;
    let f = params.f64("solver.dt_factor");
    if f > 1.0 && !params.bool("solver.allow_unstable_dt") {
        return Err(err(
            "solver.dt_factor",
            format!(
                "{f} puts Δt above the critical time step Δt_c (Silling & Askari); set \
                 solver.allow_unstable_dt = true to run it anyway"
            ),
        ));
    }
    Ok(())
}
