//! Finished runs on disk: one JSON file per run, `<output>/runs/<ab>/<key>.json` with `ab`
//! the key's first byte in hex, written through the one atomic writer
//! (crate::common::write_atomic), so a crash, Ctrl-C or `kill -9` loses at most the runs in
//! flight and never leaves a half-written record. A rerun reads what is there and skips it.
//!
//! The 256 subfolders keep a study of 10⁶ runs at about 4 000 files per folder (file systems
//! and `ls` slow down on millions of entries in one). Records of the earlier flat layout,
//! `<output>/runs/<key>.json`, are read as well, so old results resume without moving.
//! Reading parses the files of a folder in parallel and keeps the records compact
//! ([`StoredRuns`]).

use crate::common::{IoError, write_atomic};
use crate::record::{RunRecord, StoredRuns};
use rayon::prelude::*;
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

    /// The records of `<output>/runs` if that folder exists, without creating or writing
    /// anything (a dry run, `pdstudy status`).
    pub fn existing(output: &Path) -> Option<Store> {
        let dir = output.join("runs");
        dir.is_dir().then_some(Store { dir })
    }

    /// Where a record lives: `runs/<first byte of the key>/<key>.json`.
    pub fn path(&self, key: &str) -> PathBuf {
        let sub = key.get(..2).filter(|s| is_hex(s)).unwrap_or("xx");
        self.dir.join(sub).join(format!("{key}.json"))
    }

    /// Writes a record atomically.
    pub fn put(&self, r: &RunRecord) -> Result<(), StoreError> {
        let text = serde_json::to_vec_pretty(r).map_err(|source| StoreError::Encode {
            key: r.key.clone(),
            source,
        })?;
        let path = self.path(&r.key);
        if let Some(dir) = path.parent() {
            fs::create_dir_all(dir).map_err(|e| IoError::new("create the folder", dir, e))?;
        }
        Ok(write_atomic(&path, &text)?)
    }

    /// The record folders: the folder itself (the earlier flat layout) first, then the
    /// subfolders in order; a record in both is read from its subfolder (the later one).
    fn folders(&self) -> Vec<PathBuf> {
        let Ok(entries) = fs::read_dir(&self.dir) else {
            return Vec::new();
        };
        let mut subdirs: Vec<PathBuf> = entries
            .flatten()
            .filter(|e| {
                let name = e.file_name();
                let name = name.to_string_lossy();
                name.len() == 2 && is_hex(&name)
            })
            .map(|e| e.path())
            .filter(|p| p.is_dir())
            .collect();
        subdirs.sort();
        let mut out = vec![self.dir.clone()];
        out.extend(subdirs);
        out
    }

    /// The record files of one folder (not its subfolders).
    fn files_in(dir: &Path) -> Vec<PathBuf> {
        fs::read_dir(dir)
            .map(|r| {
                r.flatten()
                    .map(|e| e.path())
                    .filter(|p| is_record(p))
                    .collect()
            })
            .unwrap_or_default()
    }

    /// Every readable record, by key. Unreadable files (none are expected: writes are atomic)
    /// are reported in the second value.
    ///
    /// One folder at a time (about 4 000 files at 10⁶ runs): its files are read and parsed in
    /// parallel, then made compact ([`StoredRuns`]) before the next folder is read, so only
    /// one folder's full records are ever in memory.
    pub fn all(&self) -> (StoredRuns, Vec<String>) {
        let mut out = StoredRuns::default();
        let mut bad = Vec::new();
        let folders = self.folders();
        // Room for every record at once: growing a map of 10⁶ records rehashes it into
        // fresh pages twenty times (a tenth of collect's time). Entries, not only records,
        // are counted: an upper bound is enough.
        out.reserve(
            folders
                .iter()
                .map(|d| fs::read_dir(d).map_or(0, |r| r.count()))
                .sum(),
        );
        // Parse a folder's files in parallel while the previous folder's records are made
        // compact (which shares texts, so it is serial).
        let parse = |dir: &Path| -> Vec<Result<RunRecord, String>> {
            Self::files_in(dir)
                .par_iter()
                .map(|p| {
                    fs::read(p)
                        .ok()
                        .and_then(|b| serde_json::from_slice::<RunRecord>(&b).ok())
                        .ok_or_else(|| p.display().to_string())
                })
                .collect()
        };
        let mut keep = |parsed: Vec<Result<RunRecord, String>>| {
            for r in parsed {
                match r {
                    Ok(r) => out.insert(r),
                    Err(p) => bad.push(p),
                }
            }
        };
        let mut pending = Vec::new();
        for dir in &folders {
            let previous = std::mem::take(&mut pending);
            pending = rayon::join(|| parse(dir), || keep(previous)).0;
        }
        keep(pending);
        bad.sort();
        (out, bad)
    }
}

fn is_hex(s: &str) -> bool {
    s.bytes().all(|b| b.is_ascii_hexdigit())
}

/// A `*.json` file, not a writer's temporary (`.<name>.<pid>.<n>.tmp`).
fn is_record(p: &Path) -> bool {
    p.extension().is_some_and(|x| x == "json")
}
