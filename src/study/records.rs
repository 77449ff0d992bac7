//! The stored records of a plan, in plan order: what `pdstudy collect` and the suites read.
//! Records whose keys are not in the plan (an older version of the study) are counted as stale
//! and left out, never mixed in.

use crate::record::{RunRecord, Store};
use crate::study::Plan;
use std::collections::{HashMap, HashSet};

/// The records of `plan` in plan order (None where a run is missing), and how many stored
/// records belong to no planned run.
///
/// Runs that share a key (every seed of a deterministic grid point, `plan.rs`) share its
/// record: the first planned run with the key owns it, the others are copies (`copy_of`)
/// without compute time.
pub fn records(plan: &Plan, store: &Store) -> (Vec<Option<RunRecord>>, usize) {
    records_of(plan, &store.all().0)
}

/// [`records`] from records already read (`Store::all`), by key.
pub fn records_of(
    plan: &Plan,
    all: &HashMap<String, RunRecord>,
) -> (Vec<Option<RunRecord>>, usize) {
    let keys: HashSet<&str> = plan.runs.iter().map(|r| r.key.as_str()).collect();
    let stale = all.keys().filter(|k| !keys.contains(k.as_str())).count();
    let mut first: HashMap<&str, u64> = HashMap::new();
    let recs = plan
        .runs
        .iter()
        .map(|r| {
            all.get(&r.key).cloned().map(|mut rec| {
                rec.index = r.index as u64;
                rec.point = r.point as u64;
                rec.seed_index = r.seed_index;
                rec.grid = plan.point_of(r).values.clone();
                let owner = *first.entry(r.key.as_str()).or_insert(r.index as u64);
                if owner != r.index as u64 {
                    rec.copy_of = Some(owner);
                    rec.cost.clear_times();
                }
                rec
            })
        })
        .collect();
    (recs, stale)
}
