//! Every command of `docs/guide.md` runs, in order, in a fresh folder, and leaves the files and
//! table columns the guide says it does.
//!
//! What the guide's Markdown means here:
//! - a ```` ```toml ```` block right after a line ``File `PATH`:`` is written to PATH;
//! - each line `$ pdstudy ARGS` of a ```` ```console ```` block is run with the built binary
//!   (ARGS split at white space) and must exit with status 0;
//! - each line of a ```` ```text ```` block after `Files that appear:` starts with a path that
//!   must exist by then;
//! - a ```` ```text ```` block after ``Columns of `FILE`:`` lists column names FILE must have;
//! - other blocks (```` ```sh ```` for a cluster, ```` ```python ````) are not run; the test
//!   prints which.

use polars::prelude::{ParquetReader, SerReader};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// One thing the guide asks for, in the order it appears.
#[derive(Debug, PartialEq)]
enum Step {
    /// Write this file.
    File { path: String, text: String },
    /// Run `pdstudy` with these arguments.
    Run { args: Vec<String>, line: usize },
    /// These paths exist.
    Exist { paths: Vec<String>, line: usize },
    /// This Parquet file has these columns.
    Columns {
        file: String,
        names: Vec<String>,
        line: usize,
    },
    /// A block that is not run: its language and first line.
    Skip { lang: String, first: String },
}

/// The steps of a guide's Markdown.
fn steps(md: &str) -> Vec<Step> {
    let lines: Vec<&str> = md.lines().collect();
    let mut out = Vec::new();
    let mut i = 0;
    let mut before = "";
    while i < lines.len() {
        let line = lines[i];
        let Some(lang) = line.strip_prefix("```") else {
            if !line.trim().is_empty() {
                before = line.trim();
            }
            i += 1;
            continue;
        };
        let start = i + 1;
        let mut end = start;
        while end < lines.len() && !lines[end].starts_with("```") {
            end += 1;
        }
        let body = &lines[start..end];
        let file = before
            .strip_prefix("File `")
            .and_then(|r| r.strip_suffix("`:"));
        let columns = before
            .strip_prefix("Columns of `")
            .and_then(|r| r.strip_suffix("`:"));
        match (lang.trim(), file, columns) {
            ("toml", Some(path), _) => out.push(Step::File {
                path: path.to_string(),
                text: body.join("\n") + "\n",
            }),
            ("console", _, _) => {
                for (n, l) in body.iter().enumerate() {
                    if let Some(cmd) = l.strip_prefix("$ ") {
                        out.push(Step::Run {
                            args: cmd.split_whitespace().map(String::from).collect(),
                            line: start + n + 1,
                        });
                    }
                }
            }
            ("text", _, Some(file)) => out.push(Step::Columns {
                file: file.to_string(),
                names: body
                    .iter()
                    .flat_map(|l| l.split_whitespace())
                    .map(String::from)
                    .collect(),
                line: start + 1,
            }),
            ("text", _, _) if before == "Files that appear:" => out.push(Step::Exist {
                paths: body
                    .iter()
                    .filter_map(|l| l.split_whitespace().next())
                    .map(String::from)
                    .collect(),
                line: start + 1,
            }),
            (lang, _, _) => out.push(Step::Skip {
                lang: lang.to_string(),
                first: body.first().unwrap_or(&"").to_string(),
            }),
        }
        before = "";
        i = end + 1;
    }
    out
}

/// A fresh folder with the checkout's `specimens/`, which the guide's commands use.
fn workspace() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pdstudy-guide-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let specimens = dir.join("specimens");
    std::fs::create_dir_all(&specimens).unwrap();
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("specimens");
    for e in std::fs::read_dir(shipped).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), specimens.join(e.file_name())).unwrap();
    }
    dir
}

fn columns_of(path: &Path) -> Vec<String> {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let df = ParquetReader::new(file).finish().unwrap();
    df.get_column_names()
        .iter()
        .map(|c| c.to_string())
        .collect()
}

#[test]
fn every_command_of_the_guide_runs() {
    let guide = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/guide.md");
    let md = std::fs::read_to_string(&guide).unwrap();
    let steps = steps(&md);
    let dir = workspace();
    let (mut runs, mut checks, mut skipped) = (0, 0, Vec::new());
    for step in &steps {
        match step {
            Step::File { path, text } => {
                let p = dir.join(path);
                std::fs::create_dir_all(p.parent().unwrap()).unwrap();
                std::fs::write(p, text).unwrap();
            }
            Step::Run { args, line } => {
                assert_eq!(
                    args[0], "pdstudy",
                    "docs/guide.md:{line}: a console command must be pdstudy"
                );
                let started = Instant::now();
                let mut cmd = Command::new(env!("CARGO_BIN_EXE_pdstudy"));
                cmd.args(&args[1..]).current_dir(&dir);
                // A shard from the environment would run only part of each study.
                for v in [
                    "SLURM_ARRAY_TASK_ID",
                    "SLURM_ARRAY_TASK_MIN",
                    "SLURM_ARRAY_TASK_COUNT",
                ] {
                    cmd.env_remove(v);
                }
                let out = cmd.output().unwrap();
                assert!(
                    out.status.success(),
                    "docs/guide.md:{line}: `{}` exited with {}\nstdout:\n{}\nstderr:\n{}",
                    args.join(" "),
                    out.status,
                    String::from_utf8_lossy(&out.stdout),
                    String::from_utf8_lossy(&out.stderr)
                );
                eprintln!(
                    "ran `{}` in {:.1} s",
                    args.join(" "),
                    started.elapsed().as_secs_f64()
                );
                runs += 1;
            }
            Step::Exist { paths, line } => {
                for p in paths {
                    assert!(
                        dir.join(p).exists(),
                        "docs/guide.md:{line}: the guide says {p} appears; it does not"
                    );
                    checks += 1;
                }
            }
            Step::Columns { file, names, line } => {
                let have = columns_of(&dir.join(file));
                for n in names {
                    assert!(
                        have.contains(n),
                        "docs/guide.md:{line}: the guide lists column {n} of {file}; it has {have:?}"
                    );
                    checks += 1;
                }
            }
            Step::Skip { lang, first } => skipped.push(format!("```{lang} block: {first}")),
        }
    }
    for s in &skipped {
        eprintln!("skipped (not run by this test): {s}");
    }
    assert!(
        runs >= 10,
        "the guide's console blocks hold {runs} commands"
    );
    assert!(checks > 0, "the guide names no file that appears");
    assert!(
        skipped.iter().any(|s| s.contains("sbatch")),
        "the cluster commands are shown apart"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_guide_markup_is_read_as_documented() {
    let md = "File `a/b.toml`:\n\n```toml\nx = 1\n```\n\n```console\n$ pdstudy run a/b.toml\n\
              output line\n```\n\nFiles that appear:\n\n```text\nr/x.parquet  what it is\n```\n\n\
              Columns of `r/x.parquet`:\n\n```text\na b\nc\n```\n\n```sh\nsbatch x\n```\n";
    assert_eq!(
        steps(md),
        vec![
            Step::File {
                path: "a/b.toml".into(),
                text: "x = 1\n".into()
            },
            Step::Run {
                args: vec!["pdstudy".into(), "run".into(), "a/b.toml".into()],
                line: 8
            },
            Step::Exist {
                paths: vec!["r/x.parquet".into()],
                line: 15
            },
            Step::Columns {
                file: "r/x.parquet".into(),
                names: vec!["a".into(), "b".into(), "c".into()],
                line: 21
            },
            Step::Skip {
                lang: "sh".into(),
                first: "sbatch x".into()
            },
        ]
    );
}
