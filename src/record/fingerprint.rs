//! The physics fingerprint: a hash of everything that can change a run's numbers, so that a
//! stored run can tell whether the binary reading it would compute the same run.
//!
//! What it covers: the source of the layers a run's numbers come from ([`PHYSICS_DIRS`]: the
//! model, the solver, the metrics, the scenes, the record that turns an outcome into metric
//! values, and what they share), with comments and layout removed ([`normalize`]), so that a
//! comment or `cargo fmt` does not make stored runs stale while any change of code does; the
//! locked versions of the crates those layers compute with ([`PHYSICS_CRATES`]); and the
//! compiler and target (floating-point code generation and the platform's maths library).
//! The study, report, figure and command layers are left out: they read runs, they do not
//! make them.
//!
//! This file is compiled twice: into the library (tests and callers) and, through `#[path]`,
//! into the build script, which stamps the binary with the fingerprint of the tree it was built
//! from. It uses nothing of the crate for that reason.

use sha2::{Digest, Sha256};
use std::io;
use std::path::{Path, PathBuf};

/// Source folders (relative to the crate root) whose code can change a run's numbers.
pub const PHYSICS_DIRS: &[&str] = &[
    "src/common",
    "src/model",
    "src/solver",
    "src/metrics",
    "src/scene",
    "src/record",
];

/// Crates (by their `Cargo.lock` names) that the physics layers compute with: the random
/// draws, the random-field FFT and its helpers, the special functions, the banded solver,
/// the thread pool.
pub const PHYSICS_CRATES: &[&str] = &[
    "rand",
    "rand_chacha",
    "rand_core",
    "rustfft",
    "num-complex",
    "num-traits",
    "primal-check",
    "strength_reduce",
    "transpose",
    "statrs",
    "nalgebra",
    "rayon",
    "rayon-core",
];

/// The fingerprint of the crate at `root` built by `toolchain` (e.g. `rustc -vV`'s text): 16
/// hex digits of a SHA-256.
pub fn fingerprint(root: &Path, toolchain: &str) -> io::Result<String> {
    let mut h = Sha256::new();
    h.update(b"pdstudy-physics-v1\n");
    for rel in physics_files(root)? {
        let text = std::fs::read_to_string(root.join(&rel))?;
        h.update(rel.to_string_lossy().replace('\\', "/").as_bytes());
        h.update(b"\0");
        h.update(normalize(&text).as_bytes());
        h.update(b"\0");
    }
    let lock = std::fs::read_to_string(root.join("Cargo.lock"))?;
    for entry in locked_entries(&lock, PHYSICS_CRATES) {
        h.update(entry.as_bytes());
        h.update(b"\0");
    }
    h.update(toolchain.trim().as_bytes());
    let digest = h.finalize();
    Ok(digest.iter().take(8).map(|b| format!("{b:02x}")).collect())
}

/// Every `.rs` file under [`PHYSICS_DIRS`], relative to `root`, sorted.
pub fn physics_files(root: &Path) -> io::Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for dir in PHYSICS_DIRS {
        collect(root, &root.join(dir), &mut out)?;
    }
    out.sort();
    Ok(out)
}

fn collect(root: &Path, dir: &Path, out: &mut Vec<PathBuf>) -> io::Result<()> {
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.is_dir() {
            collect(root, &path, out)?;
        } else if path.extension().is_some_and(|e| e == "rs") {
            let rel = path.strip_prefix(root).map_err(io::Error::other)?;
            out.push(rel.to_path_buf());
        }
    }
    Ok(())
}

/// The `[[package]]` blocks of `Cargo.lock` for the named crates (name, version, source and
/// checksum), in file order.
fn locked_entries(lock: &str, names: &[&str]) -> Vec<String> {
    lock.split("[[package]]")
        .filter(|block| {
            block.lines().any(|l| {
                l.strip_prefix("name = \"")
                    .and_then(|r| r.strip_suffix('"'))
                    .is_some_and(|n| names.contains(&n))
            })
        })
        .map(|block| {
            block
                .lines()
                .filter(|l| !l.starts_with("dependencies") && !l.starts_with(' '))
                .filter(|l| !l.trim().is_empty() && *l != "]")
                .collect::<Vec<_>>()
                .join("\n")
        })
        .collect()
}

/// Rust source without its comments and layout: comments removed, whitespace outside
/// literals dropped except one space between two word characters (`let x`), literals kept as
/// they are. Two sources with the same tokens give the same text.
pub fn normalize(src: &str) -> String {
    let c: Vec<char> = src.chars().collect();
    let mut out = String::with_capacity(src.len());
    let mut pending_space = false;
    let word = |ch: char| ch.is_alphanumeric() || ch == '_';
    let mut i = 0;
    while i < c.len() {
        let ch = c[i];
        let next = c.get(i + 1).copied();
        // Comments.
        if ch == '/' && next == Some('/') {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
            pending_space = true;
            continue;
        }
        if ch == '/' && next == Some('*') {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
            pending_space = true;
            continue;
        }
        if ch.is_whitespace() {
            pending_space = true;
            i += 1;
            continue;
        }
        if pending_space && out.chars().last().is_some_and(word) && word(ch) {
            out.push(' ');
        }
        pending_space = false;
        // Literals, copied whole.
        let start = i;
        if let Some(end) = raw_string_end(&c, i) {
            i = end;
        } else if ch == '"' {
            i += 1;
            while i < c.len() && c[i] != '"' {
                i += if c[i] == '\\' { 2 } else { 1 };
            }
            i += 1;
        } else if ch == '\'' && is_char_literal(&c, i) {
            i += 1;
            while i < c.len() && c[i] != '\'' {
                i += if c[i] == '\\' { 2 } else { 1 };
            }
            i += 1;
        } else {
            i += 1;
        }
        out.extend(&c[start..i.min(c.len())]);
    }
    out
}

/// The end (one past) of a raw string `r"..."`, `r#"..."#`, `br"..."` starting at `i`.
fn raw_string_end(c: &[char], i: usize) -> Option<usize> {
    let prev_word = i > 0 && (c[i - 1].is_alphanumeric() || c[i - 1] == '_');
    if prev_word {
        return None;
    }
    let mut j = i;
    if c.get(j) == Some(&'b') {
        j += 1;
    }
    if c.get(j) != Some(&'r') {
        return None;
    }
    j += 1;
    let mut hashes = 0;
    while c.get(j) == Some(&'#') {
        hashes += 1;
        j += 1;
    }
    if c.get(j) != Some(&'"') {
        return None;
    }
    j += 1;
    while j < c.len() {
        if c[j] == '"' && (0..hashes).all(|k| c.get(j + 1 + k) == Some(&'#')) {
            return Some(j + 1 + hashes);
        }
        j += 1;
    }
    Some(c.len())
}

/// Whether the `'` at `i` opens a character literal (`'a'`, `'\n'`, `'\u{b5}'`) rather than a
/// lifetime or a label (`'a`, `'static`).
fn is_char_literal(c: &[char], i: usize) -> bool {
    matches!(
        (c.get(i + 1), c.get(i + 2)),
        (Some('\\'), _) | (Some(_), Some('\''))
    )
}
