//! The expanded plan: the full factorial of the grid × seeds, each run with a stable key.
//!
//! A run's key is the SHA-256 of a canonical text of everything that determines its result:
//! the pdstudy version, the scene, every resolved parameter (sorted), the seed, the requested
//! metrics and the time limit. Changing any of them gives new keys, so results of a changed study
//! are never mixed with old ones; an unchanged run keeps its key and is not run again.
//!
//! Common random numbers: every grid point uses the same seed indices 0..seeds, so runs that
//! differ only in M or load share their random field (SPEC §1.5) and are paired.
//!
//! A grid point whose runs cannot depend on the seed ([`crate::scene::Scene::is_deterministic`],
//! e.g. M = 0) is one run: all its seeds share the key of seed 0, it runs once, and the other
//! seeds' records are marked as copies (`copy_of`), never counted as replicates (SPEC §5).
//!
//! The parameters live once per grid point, not per run, so a plan of many runs stays small.

use crate::common::{Value, sha256_hex};
use crate::model::HeterogeneitySeed;
use crate::scene::Params;
use crate::study::{StudyError, StudyFile};

/// One grid point: its axis values and resolved parameters.
#[derive(Debug, Clone)]
pub struct GridPoint {
    /// Index in the plan's grid order.
    pub index: usize,
    /// (axis key, value), in the grid's axis order.
    pub values: Vec<(String, Value)>,
    /// The study's parameters with this point's values set.
    pub params: Params,
    /// Whether its runs cannot depend on the seed (one run for all its seeds).
    pub deterministic: bool,
}

/// One planned run.
#[derive(Debug, Clone)]
pub struct PlannedRun {
    /// Position in the plan (grid order, then seed).
    pub index: usize,
    /// Index of the grid point.
    pub point: usize,
    /// Seed index (0..seeds).
    pub seed_index: u64,
    /// The heterogeneity seed.
    pub seed: HeterogeneitySeed,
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

/// Every grid point and every run of a study.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The grid points, in grid order.
    pub points: Vec<GridPoint>,
    /// The runs, grid point by grid point, seed by seed.
    pub runs: Vec<PlannedRun>,
}

impl Plan {
    /// The full factorial of the study's grid × its seeds.
    pub fn expand(study: &StudyFile) -> Result<Plan, StudyError> {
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
        let mut points = Vec::with_capacity(combos.len());
        let mut runs = Vec::new();
        for (index, values) in combos.into_iter().enumerate() {
            let mut params = study.params.clone();
            for (k, v) in &values {
                params.set(k, v.clone()).map_err(|e| StudyError {
                    file: study.path.display().to_string(),
                    key: format!("grid.{k}"),
                    reason: e.reason,
                })?;
            }
            preflight(study, &params)?;
            let deterministic = study.scene.is_deterministic(&params);
            for seed_index in 0..study.seeds {
                let seed = HeterogeneitySeed {
                    base_seed: study.base_seed,
                    seed_index,
                };
                let key_seed = if deterministic {
                    HeterogeneitySeed {
                        seed_index: 0,
                        ..seed
                    }
                } else {
                    seed
                };
                runs.push(PlannedRun {
                    index: runs.len(),
                    point: index,
                    seed_index,
                    seed,
                    key: run_key(study, &params, key_seed),
                });
            }
            points.push(GridPoint {
                index,
                values,
                params,
                deterministic,
            });
        }
        Ok(Plan { points, runs })
    }

    /// The grid point of a run.
    pub fn point_of(&self, run: &PlannedRun) -> &GridPoint {
        &self.points[run.point]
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
    text += &format!("timeout={:?}\n", study.run_timeout);
    sha256_hex(text.as_bytes())
}

/// Checks that need the resolved parameters of a grid point (the material, Δt above Δt_c
/// without opting in); errors name the key.
fn preflight(study: &StudyFile, params: &Params) -> Result<(), StudyError> {
    crate::scene::preflight(params).map_err(|e| StudyError {
        file: study.path.display().to_string(),
        key: e.key,
        reason: e.reason,
    })
}
