//! Stored runs of other physics: a record whose physics fingerprint differs from this binary's
//! (or that carries none) would not be computed the same way by this binary, so a study never
//! resumes over it silently. [`OtherPhysics`] is what the user chose: stop and say so (the
//! default), run exactly those runs again, or keep them (the tables then record it).

use crate::record::{Provenance, StoredRuns};
use crate::scene::Status;
use crate::study::Plan;
use std::collections::{BTreeMap, HashSet};
use std::fmt;

/// What to do with stored runs made by other physics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum OtherPhysics {
    /// Stop before running anything and say how many there are (`pdstudy run`).
    #[default]
    Refuse,
    /// Treat them as not stored: run them again with this binary (`--rerun-stale`).
    Rerun,
    /// Keep them as they are (`--keep-stale`); the tables record which runs they are.
    Keep,
}

/// The stored runs of a plan made by other physics than this binary's.
#[derive(Debug, Clone, PartialEq)]
pub struct PhysicsCheck {
    /// The study's output folder, for the message.
    pub folder: String,
    /// Distinct planned runs with a stored record (timeouts aside, they are rerun anyway).
    pub stored: usize,
    /// Of those, made by other physics.
    pub other: usize,
    /// The other physics, each with its number of runs.
    pub by: Vec<(Provenance, usize)>,
}

impl PhysicsCheck {
    /// The distinct planned runs of `plan` stored in `stored`, and which of them are of other
    /// physics.
    pub fn of(plan: &Plan, stored: &StoredRuns, folder: &str) -> PhysicsCheck {
        let mut seen = HashSet::new();
        let mut by: BTreeMap<Provenance, usize> = BTreeMap::new();
        let mut n = 0;
        for run in &plan.runs {
            if !seen.insert(run.key.as_str()) {
                continue;
            }
            let Some(r) = stored.get(&run.key) else {
                continue;
            };
            if r.status == Status::Timeout {
                continue;
            }
            n += 1;
            if !r.provenance.is_current() {
                *by.entry((*r.provenance).clone()).or_default() += 1;
            }
        }
        PhysicsCheck {
            folder: folder.to_string(),
            stored: n,
            other: by.values().sum(),
            by: by.into_iter().collect(),
        }
    }
}

impl fmt::Display for PhysicsCheck {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let by: Vec<String> = self.by.iter().map(|(p, n)| format!("{n} by {p}")).collect();
        write!(
            f,
            "{}: {} of the {} stored runs of this study were made by other physics than this \
             binary's ({}): {}. Run again with --rerun-stale to run exactly those runs with this \
             binary, or with --keep-stale to keep them (the tables then record which runs they \
             are)",
            self.folder,
            self.other,
            self.stored,
            Provenance::current(),
            by.join("; ")
        )
    }
}

impl std::error::Error for PhysicsCheck {}

/// Drops the records of other physics (for [`OtherPhysics::Rerun`]: they are then planned and
/// run like missing ones, and their files overwritten).
pub fn drop_other_physics(stored: &mut StoredRuns) {
    stored.retain(|r| r.provenance.is_current());
}
