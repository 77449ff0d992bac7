//! The one atomic file writer: every output file (records, tables, reports, figures, VTK)
//! goes through [`write_atomic`], so a reader sees the old file or the whole new one, and a
//! crash, Ctrl-C or `kill -9` never leaves half a file under the final name.

use std::fs::{self, File};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// A file-system operation that failed, with the path it failed on. An I/O failure, never a
/// user error (the binary exits with 1, not 2).
#[derive(Debug, thiserror::Error)]
#[error("cannot {action} {}: {source}", path.display())]
pub struct IoError {
    /// What was being done ("write", "rename into place", "create the folder", ...).
    pub action: &'static str,
    /// The path it was done on.
    pub path: PathBuf,
    /// The operating system's error.
    pub source: std::io::Error,
}

impl IoError {
    /// An error of `action` on `path`.
    pub fn new(action: &'static str, path: &Path, source: std::io::Error) -> IoError {
        IoError {
            action,
            path: path.to_path_buf(),
            source,
        }
    }
}

/// Temporary files of one process are told apart by a counter, so that two writers of the
/// same process (threads of a study) never share one, and names differing only in their
/// extension (`a.json`, `a.md`) never collide.
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// Writes `bytes` to `path` atomically: to a hidden temporary file in the same folder
/// (`.<name>.<pid>.<n>.tmp`), synced, then renamed over `path`; the folder is synced after
/// the rename where the file system allows it. On failure the temporary file is removed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), IoError> {
    write_atomic_with(path, |f| {
        f.write_all(bytes)
            .map_err(|e| IoError::new("write", path, e))
    })
}

/// [`write_atomic`] of bytes that `fill` writes, as it makes them, into the temporary file
/// (buffered): a large file (`runs.parquet` of 10⁶ runs) never has to be whole in memory.
pub fn write_atomic_with<E: From<IoError>>(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> Result<(), E>,
) -> Result<(), E> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "file".into());
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp = dir.join(format!(".{name}.{}.{n}.tmp", std::process::id()));
    // Errors name the file the caller asked for, not the temporary one.
    let write = || -> Result<(), E> {
        let f = File::create(&tmp).map_err(|e| IoError::new("write", path, e))?;
        let mut w = BufWriter::new(f);
        fill(&mut w)?;
        let f = w
            .into_inner()
            .map_err(|e| IoError::new("write", path, e.into_error()))?;
        f.sync_all().map_err(|e| IoError::new("sync", path, e))?;
        fs::rename(&tmp, path).map_err(|e| IoError::new("rename into place", path, e))?;
        Ok(())
    };
    if let Err(e) = write() {
        // Best effort: the temporary file may not exist, or its folder may be unwritable.
        let _ = fs::remove_file(&tmp);
        return Err(e);
    }
    if let Ok(d) = File::open(dir) {
        // Durability of the rename; some file systems cannot sync a folder.
        let _ = d.sync_all();
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_whole_files_and_leaves_no_temporary_behind() {
        let dir = std::env::temp_dir().join(format!("pdstudy-atomic-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let (a, b) = (dir.join("a.json"), dir.join("a.md"));
        write_atomic(&a, b"{}").unwrap();
        write_atomic(&b, b"# a").unwrap();
        write_atomic(&a, b"{\"x\": 1}").unwrap();
        assert_eq!(fs::read(&a).unwrap(), b"{\"x\": 1}");
        assert_eq!(fs::read(&b).unwrap(), b"# a");
        let left: Vec<_> = fs::read_dir(&dir)
            .unwrap()
            .flatten()
            .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
            .collect();
        assert!(left.is_empty(), "temporary files left: {left:?}");
        let bad = dir.join("missing").join("x.json");
        let e = write_atomic(&bad, b"x").unwrap_err();
        assert_eq!((e.action, e.path.as_path()), ("write", bad.as_path()));
        fs::remove_dir_all(&dir).unwrap();
    }
}
