//! `pdstudy status FOLDER`: how far a study is, for Slurm users watching an array: distinct
//! runs done, failed and remaining (per shard when sharded), what the stored runs do not
//! decide yet (Stein's second stages, bisection), and an ETA from the stored runs' wall
//! times. Reads the folder only; runs and writes nothing.
//!
//! ETA: each remaining run is expected to take the mean wall time of the stored runs of its
//! grid point, or of all stored runs where its point has none; a shard runs `threads` runs
//! at a time (its records' thread count), and the shards of an array run side by side, so
//! the study's ETA is its slowest shard's. Runs the stored ones have not planned yet (a
//! second stage, the next bisection point) are not in it: the status says so.

use crate::pipeline::Error;
use crate::pipeline::study::{kept, waiting_text};
use crate::record::{Provenance, Store, StoredRuns};
use crate::scene::Status as RunStatus;
use crate::study::{Plan, shard_of};
use std::collections::{HashMap, HashSet};
use std::path::Path;

/// One shard's (or the whole study's) counts.
#[derive(Debug, Clone, PartialEq)]
pub struct Counts {
    /// Shard `i` of the study's shard count (None: the whole study).
    pub shard: Option<u64>,
    /// Distinct runs planned now.
    pub planned: usize,
    /// Stored, status ok.
    pub ok: usize,
    /// Stored, status failed or unstable (they are not run again).
    pub failed: usize,
    /// Not stored, or stored as `timeout` (run again by the next `pdstudy run`).
    pub remaining: usize,
    /// Estimated seconds to run the remaining runs, when the stored runs tell.
    pub eta_s: Option<f64>,
}

/// What `pdstudy status` prints.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyStatus {
    /// The study's name.
    pub study: String,
    /// The whole study.
    pub total: Counts,
    /// Shard count (given, or read from the stored records' `shard` labels).
    pub shards: Option<u64>,
    /// Per shard, when sharded.
    pub per_shard: Vec<Counts>,
    /// Mean wall time of a stored run, s.
    pub mean_wall_s: Option<f64>,
    /// Runs at a time per shard (the stored records' threads).
    pub threads: u64,
    /// What the stored runs do not decide yet.
    pub waiting: Vec<String>,
    /// Stored records of no planned run (an older study file).
    pub stale: usize,
    /// Which code made the stored runs of the plan: each (commit, physics) with its number
    /// of distinct runs, this binary's physics first.
    pub code: Vec<(Provenance, usize)>,
    /// Of the stored runs of the plan, those of other physics than this binary's.
    pub other_physics: usize,
}

/// The most common shard count among stored records (`shard = "i/N"`).
fn shard_count(stored: &StoredRuns) -> Option<u64> {
    let mut counts: HashMap<u64, usize> = HashMap::new();
    for r in stored.values() {
        if let Some(n) = r
            .shard
            .as_deref()
            .and_then(|s| s.split_once('/'))
            .and_then(|(_, n)| n.parse::<u64>().ok())
        {
            *counts.entry(n).or_default() += 1;
        }
    }
    counts
        .into_iter()
        .max_by_key(|(n, c)| (*c, *n))
        .map(|(n, _)| n)
}

/// The status of the study in `folder`; `shards` overrides the shard count read from the
/// records.
pub fn status(folder: &Path, shards: Option<u64>) -> Result<StudyStatus, Error> {
    let study = kept(folder)?;
    let stored = Store::existing(folder)
        .map(|s| s.all().0)
        .unwrap_or_default();
    let plan = Plan::resolve(&study, &stored)?;
    let shards = shards.filter(|n| *n > 0).or_else(|| shard_count(&stored));
    // Wall times of the stored runs: per grid point and overall.
    let mut point_wall: HashMap<usize, (f64, usize)> = HashMap::new();
    let mut seen = HashSet::new();
    let (mut wall, mut walls) = (0.0, 0usize);
    let mut threads: HashMap<u64, usize> = HashMap::new();
    for r in &plan.runs {
        if !seen.insert(r.key.as_str()) {
            continue;
        }
        if let Some(rec) = stored.get(&r.key)
            && rec.cost.wall_s > 0.0
            && rec.cost.wall_s.is_finite()
        {
            let e = point_wall.entry(r.point).or_default();
            e.0 += rec.cost.wall_s;
            e.1 += 1;
            wall += rec.cost.wall_s;
            walls += 1;
            *threads.entry(rec.cost.threads.max(1)).or_default() += 1;
        }
    }
    let mean_wall = (walls > 0).then(|| wall / walls as f64);
    let threads = threads
        .into_iter()
        .max_by_key(|(t, c)| (*c, *t))
        .map_or(1, |(t, _)| t);
    let estimate = |point: usize| -> Option<f64> {
        point_wall
            .get(&point)
            .map(|(w, n)| w / *n as f64)
            .or(mean_wall)
    };
    let n_shards = shards.unwrap_or(1);
    let mut per: Vec<Counts> = (1..=n_shards)
        .map(|i| Counts {
            shard: shards.map(|_| i),
            planned: 0,
            ok: 0,
            failed: 0,
            remaining: 0,
            eta_s: Some(0.0),
        })
        .collect();
    let mut seen = HashSet::new();
    let mut found = 0;
    for r in &plan.runs {
        if !seen.insert(r.key.as_str()) {
            continue;
        }
        let c = &mut per[(shard_of(&r.key, n_shards) - 1) as usize];
        c.planned += 1;
        let status = stored.get(&r.key).map(|x| x.status);
        found += usize::from(status.is_some());
        match status {
            Some(RunStatus::Ok) => c.ok += 1,
            Some(RunStatus::Timeout) | None => {
                c.remaining += 1;
                c.eta_s = c.eta_s.zip(estimate(r.point)).map(|(a, b)| a + b);
            }
            Some(_) => c.failed += 1,
        }
    }
    for c in &mut per {
        c.eta_s = c.eta_s.map(|s| s / threads as f64);
    }
    // Stored keys are distinct: the stale records are those no planned key found.
    let stale = stored.len() - found;
    let mut code: HashMap<Provenance, usize> = HashMap::new();
    let mut seen = HashSet::new();
    for r in &plan.runs {
        if seen.insert(r.key.as_str())
            && let Some(rec) = stored.get(&r.key)
        {
            *code.entry((*rec.provenance).clone()).or_default() += 1;
        }
    }
    let mut code: Vec<(Provenance, usize)> = code.into_iter().collect();
    code.sort_by(|a, b| (!a.0.is_current(), &a.0).cmp(&(!b.0.is_current(), &b.0)));
    let other_physics = code
        .iter()
        .filter(|(p, _)| !p.is_current())
        .map(|(_, n)| n)
        .sum();
    let sum = |f: &dyn Fn(&Counts) -> usize| per.iter().map(f).sum::<usize>();
    let total = Counts {
        shard: None,
        planned: sum(&|c| c.planned),
        ok: sum(&|c| c.ok),
        failed: sum(&|c| c.failed),
        remaining: sum(&|c| c.remaining),
        // Shards run side by side: the slowest one decides.
        eta_s: per
            .iter()
            .map(|c| c.eta_s)
            .try_fold(0.0f64, |m, e| e.map(|e| m.max(e))),
    };
    Ok(StudyStatus {
        study: study.name.clone(),
        total,
        shards,
        per_shard: if shards.is_some() { per } else { Vec::new() },
        mean_wall_s: mean_wall,
        threads,
        waiting: waiting_text(&plan),
        stale,
        code,
        other_physics,
    })
}
