//! The stored records of a plan, in plan order: what `pdstudy collect` and the suites read.
//! Records whose keys are not in the plan (an older version of the study) are counted as stale
//! and left out, never mixed in.
//!
//! Runs that share a key (every seed of a deterministic grid point, `plan.rs`) share its
//! record: the first planned run with the key owns it, the others are copies (`copy_of`)
//! without compute time.

use crate::common::Value;
use crate::record::{CompactRecord, Cost, MetricValue, Provenance, RunRecord, Store, StoredRuns};
use crate::scene::Status;
use crate::study::{Plan, PlannedRun};
use std::collections::HashMap;

/// A stored record in its place in the plan: the planned run (key, grid point, seed) and the
/// record, without a copy of either (a study of 10⁶ runs holds one of these per run).
#[derive(Clone, Copy)]
pub struct PlacedRecord<'a> {
    /// The planned run.
    pub run: &'a PlannedRun,
    /// Its stored record.
    pub record: &'a CompactRecord,
    /// The plan index of the run that was done, when this run is a copy of it (or as
    /// stored).
    pub copy_of: Option<u64>,
    /// Whether this run is a copy of an earlier planned run with its key.
    copy: bool,
}

impl<'a> PlacedRecord<'a> {
    /// `record` as planned run `run`; `copy_of` names the run it is a copy of (then its
    /// times are zero), None for the run that was done.
    pub fn new(run: &'a PlannedRun, record: &'a CompactRecord, copy_of: Option<u64>) -> Self {
        PlacedRecord {
            run,
            record,
            copy_of: copy_of.or(record.copy_of),
            copy: copy_of.is_some(),
        }
    }

    /// The run key.
    pub fn key(&self) -> &'a str {
        &self.run.key
    }

    /// Position in the plan.
    pub fn index(&self) -> u64 {
        self.run.index as u64
    }

    /// Grid point index.
    pub fn point(&self) -> usize {
        self.run.point
    }

    /// Seed index.
    pub fn seed_index(&self) -> u64 {
        self.run.seed_index
    }

    /// How the run ended.
    pub fn status(&self) -> Status {
        self.record.status
    }

    /// Whether the run ended `ok`.
    pub fn is_ok(&self) -> bool {
        self.record.is_ok()
    }

    /// The run's cost; a copy's times are zero (a copy of a shared run costs nothing).
    pub fn cost(&self) -> Cost {
        let mut c = self.record.cost.clone();
        if self.copy {
            c.clear_times();
        }
        c
    }

    /// The stored value of a metric, if defined.
    pub fn metric(&self, name: &str) -> Option<MetricValue> {
        self.record.metric(name)
    }

    /// A metric's value usable in statistics (see [`RunRecord::value`]).
    pub fn value(&self, metric: &str) -> Option<f64> {
        self.record.value(metric)
    }

    /// A yes/no metric of an `ok` run.
    pub fn flag(&self, metric: &str) -> Option<bool> {
        self.record.flag(metric)
    }

    /// Quasi-static runs: (displacement m, force N).
    pub fn curve(&self) -> &'a [(f64, f64)] {
        &self.record.curve
    }

    /// The study's name.
    pub fn study(&self) -> &'a str {
        &self.record.study
    }

    /// The code that ran it.
    pub fn provenance(&self) -> &'a Provenance {
        &self.record.provenance
    }

    /// The pdstudy version that ran it.
    pub fn version(&self) -> &'a str {
        &self.record.version
    }

    /// Why the run ended.
    pub fn stop_reason(&self) -> &'a str {
        &self.record.stop_reason
    }

    /// The error or warning message.
    pub fn message(&self) -> Option<&'a str> {
        self.record.message.as_deref()
    }

    /// The shard that ran it (`i/N`), if sharded.
    pub fn shard(&self) -> Option<&'a str> {
        self.record.shard.as_deref()
    }

    /// The full record, with the plan's grid values.
    pub fn to_record(&self, grid: &[(String, Value)]) -> RunRecord {
        let mut r = self.record.to_record(
            self.key(),
            (self.index(), self.point() as u64, self.seed_index()),
            grid,
        );
        r.copy_of = self.copy_of;
        r.cost = self.cost();
        r
    }
}

/// The records of `plan` in plan order (None where a run is missing), and how many stored
/// records belong to no planned run.
pub fn records(plan: &Plan, store: &Store) -> (Vec<Option<RunRecord>>, usize) {
    let (all, _) = store.all();
    let (placed, stale) = records_of(plan, &all);
    let recs = placed
        .iter()
        .map(|p| p.map(|p| p.to_record(&plan.point_of(p.run).values)))
        .collect();
    (recs, stale)
}

/// [`records`] from records already read (`Store::all`), placed without copying them.
pub fn records_of<'a>(
    plan: &'a Plan,
    all: &'a StoredRuns,
) -> (Vec<Option<PlacedRecord<'a>>>, usize) {
    let mut first: HashMap<&str, u64> = HashMap::new();
    let recs = plan
        .runs
        .iter()
        .map(|r| {
            all.get(&r.key).map(|record| {
                let owner = *first.entry(r.key.as_str()).or_insert(r.index as u64);
                let copy = owner != r.index as u64;
                PlacedRecord {
                    run: r,
                    record,
                    copy_of: if copy { Some(owner) } else { record.copy_of },
                    copy,
                }
            })
        })
        .collect();
    // Stored keys are distinct: the stale records are those no planned run found.
    let stale = all.len() - first.len();
    (recs, stale)
}
