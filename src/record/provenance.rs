//! Which code made a run: the git commit, whether the tree had uncommitted changes, and the
//! physics fingerprint ([`super::fingerprint`]), stamped on the binary by the build script and
//! stored in every record, so that a study folder can tell the runs this binary would compute
//! differently (stale runs) from the ones it would repeat.

use serde::{Deserialize, Serialize};
use std::fmt;

/// The code of one run.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Default, Serialize, Deserialize)]
pub struct Provenance {
    /// The git commit the binary was built from (`unknown` outside a git checkout; empty in
    /// records written before provenance was recorded).
    pub commit: String,
    /// `clean`, `dirty` (uncommitted changes to the files the binary is built from) or
    /// `unknown`.
    pub tree: String,
    /// The physics fingerprint (16 hex digits).
    pub physics: String,
}

impl Provenance {
    /// The code of this binary.
    pub fn current() -> Provenance {
        Provenance {
            commit: env!("PDSTUDY_GIT_COMMIT").to_string(),
            tree: env!("PDSTUDY_GIT_STATE").to_string(),
            physics: env!("PDSTUDY_PHYSICS").to_string(),
        }
    }

    /// Whether the record carries no provenance (written before it was recorded).
    pub fn is_unrecorded(&self) -> bool {
        self.physics.is_empty()
    }

    /// Whether this binary would compute the run as it was computed: the same physics.
    pub fn is_current(&self) -> bool {
        self.physics == env!("PDSTUDY_PHYSICS")
    }

    /// The commit with `+dirty` where the tree had uncommitted changes (`not recorded` for
    /// records from before provenance).
    pub fn commit_label(&self) -> String {
        if self.is_unrecorded() {
            return "not recorded".into();
        }
        let short: String = self.commit.chars().take(12).collect();
        match self.tree.as_str() {
            "dirty" => format!("{short}+dirty"),
            _ => short,
        }
    }
}

impl fmt::Display for Provenance {
    /// `physics 1a2b… (commit abc123…)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_unrecorded() {
            return f.write_str("physics not recorded (a record written before provenance)");
        }
        write!(
            f,
            "physics {} (commit {})",
            self.physics,
            self.commit_label()
        )
    }
}

/// The toolchain the fingerprint of this binary includes (`rustc -V` and the target).
pub const TOOLCHAIN: &str = env!("PDSTUDY_TOOLCHAIN");
