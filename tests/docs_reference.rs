//! The generated documentation (`docs/reference.md`, `docs/metrics.md`) matches the code: the
//! library's Markdown equals the committed files, and `pdstudy docs` writes exactly that.

use std::path::Path;
use std::process::Command;

/// The first line where `committed` and `generated` differ, as a message naming the file.
fn drift(name: &str, committed: &str, generated: &str) -> Option<String> {
    if committed == generated {
        return None;
    }
    let (a, b): (Vec<&str>, Vec<&str>) = (committed.lines().collect(), generated.lines().collect());
    let n = (0..a.len().max(b.len()))
        .find(|&i| a.get(i) != b.get(i))
        .unwrap_or(a.len().min(b.len()));
    Some(format!(
        "docs/{name} differs from the code at line {}:\n  committed: {}\n  generated: {}\n\
         run `pdstudy docs` to regenerate",
        n + 1,
        a.get(n).unwrap_or(&"(end of file)"),
        b.get(n).unwrap_or(&"(end of file)"),
    ))
}

#[test]
fn committed_docs_match_the_code() {
    let docs = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs");
    let mut problems = Vec::new();
    for (name, generated) in pdstudy::pipeline::generated_docs() {
        let committed = std::fs::read_to_string(docs.join(name))
            .unwrap_or_else(|e| format!("(cannot read docs/{name}: {e})"));
        problems.extend(drift(name, &committed, &generated));
    }
    assert!(problems.is_empty(), "{}", problems.join("\n\n"));
}

#[test]
fn the_docs_command_writes_the_generated_files() {
    let dir = std::env::temp_dir().join(format!("pdstudy-docs-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = Command::new(env!("CARGO_BIN_EXE_pdstudy"))
        .args(["docs", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for (name, generated) in pdstudy::pipeline::generated_docs() {
        let written = std::fs::read_to_string(dir.join(name)).unwrap();
        assert_eq!(written, generated, "{name}");
        assert!(
            String::from_utf8_lossy(&out.stdout).contains(name),
            "the command names {name}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_drift_names_the_file_and_the_first_differing_line() {
    let m = drift("reference.md", "a\nb\nc\n", "a\nB\nc\n").unwrap();
    assert!(m.contains("docs/reference.md"), "{m}");
    assert!(m.contains("line 2"), "{m}");
    assert!(
        m.contains("committed: b") && m.contains("generated: B"),
        "{m}"
    );
    assert!(m.contains("pdstudy docs"), "{m}");
    let end = drift("metrics.md", "a\n", "a\nb\n").unwrap();
    assert!(
        end.contains("line 2") && end.contains("(end of file)"),
        "{end}"
    );
    assert!(drift("x", "same", "same").is_none());
}
