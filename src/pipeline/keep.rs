//! The study or suite file kept beside its results, so `pdstudy collect` knows which runs
//! belong to it; a changed file never overwrites the one earlier runs belong to.

use crate::common::{IoError, sha256_hex, write_atomic};
use std::path::{Path, PathBuf};

/// The copy of the study file kept beside the results.
pub(crate) fn kept_study(folder: &Path) -> PathBuf {
    folder.join("study.toml")
}

/// The copy of a suite file kept beside its results.
pub(crate) fn kept_suite(folder: &Path) -> PathBuf {
    folder.join("suite.toml")
}

/// Copies `src` to `dst` (atomically). A different file already at `dst` is first kept as
/// `<stem>-<hash>.toml` beside it, so the tables of the runs it made can still be rebuilt
/// (`pdstudy collect` on a copy with it as `<stem>.toml`); nothing is lost. Returns a note for
/// the user when that happened.
pub(crate) fn keep_file(src: &Path, dst: &Path, stem: &str) -> Result<Option<String>, IoError> {
    let output = dst.parent().unwrap_or(Path::new("."));
    let bytes = std::fs::read(src).map_err(|e| IoError::new("read", src, e))?;
    let previous = std::fs::read(dst).ok();
    if previous.as_deref() == Some(&bytes[..]) {
        return Ok(None);
    }
    let mut note = None;
    if let Some(old) = previous {
        let hash = sha256_hex(&old);
        let keep = output.join(format!("{stem}-{}.toml", &hash[..12]));
        write_atomic(&keep, &old)?;
        note = Some(format!(
            "{} holds runs of a different version of this {stem} file; that file is kept as {}",
            output.display(),
            keep.display()
        ));
    }
    write_atomic(dst, &bytes)?;
    Ok(note)
}
