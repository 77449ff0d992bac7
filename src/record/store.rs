//! Finished runs on disk: one JSON file per run, `<output>/runs/<key>.json`, written through
//! the one atomic writer (crate::common::write_atomic), so a crash, Ctrl-C or `kill -9` loses
//! at most the runs in flight and never leaves a half-written record. A rerun reads what is
//! there and skips it.

use crate::common::{IoError, write_atomic};
use crate::record::RunRecord;
use std::collections::HashMap;
use std::fs;
use std::path::{Path, PathBuf};

/// A record that could not be written. An I/O failure, never a user error.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    /// The folder or the file could not be written.
    #[error(transparent)]
    Io(#[from] IoError),
    /// The record could not be encoded (not expected: records are plain data).
    #[error("cannot encode the record of run {key}: {source}")]
    Encode {
        /// The run key.
        key: String,
        /// The encoder's error.
        source: serde_json::Error,
    },
}

/// The records of one study (or suite case) folder.
pub struct Store {
    dir: PathBuf,
}

impl Store {
    /// Opens (creating) `<output>/runs`; fails naming the folder if it cannot be written.
    pub fn open(output: &Path) -> Result<Store, StoreError> {
        let dir = output.join("runs");
        fs::create_dir_all(&dir).map_err(|e| IoError::new("create the folder", &dir, e))?;
        let probe = dir.join(".write-test");
        fs::write(&probe, b"ok").map_err(|e| IoError::new("write in the folder", &dir, e))?;
        let _ = fs::remove_file(&probe);
        Ok(Store { dir })
    }

    fn path(&self, key: &str) -> PathBuf {
        self.dir.join(format!("{key}.json"))
    }

    /// Writes a record atomically.
    pub fn put(&self, r: &RunRecord) -> Result<(), StoreError> {
        let text = serde_json::to_vec_pretty(r).map_err(|source| StoreError::Encode {
            key: r.key.clone(),
            source,
        })?;
        Ok(write_atomic(&self.path(&r.key), &text)?)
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
