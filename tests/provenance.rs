//! Which code made a run (issue 34): the physics fingerprint changes with the code that makes a
//! run's numbers and not with the code that reads runs; every record and table carries it; a
//! study over runs of other physics stops with exit 2 until the user reruns or keeps them, and
//! `--rerun-stale` reruns exactly those.

use pdstudy::record::fingerprint::{fingerprint, normalize};
use pdstudy::record::{Provenance, TOOLCHAIN};
use pdstudy::table::{Column, read_parquet};
use std::path::{Path, PathBuf};
use std::process::Command;

const EXE: &str = env!("CARGO_BIN_EXE_pdstudy");
const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("pdstudy-prov-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let p = e.unwrap().path();
        let dest = to.join(p.file_name().unwrap());
        if p.is_dir() {
            copy_dir(&p, &dest);
        } else {
            std::fs::copy(&p, &dest).unwrap();
        }
    }
}

/// A copy of the crate's sources and lock file, to edit.
fn tree(name: &str) -> PathBuf {
    let d = tmp(name);
    copy_dir(&Path::new(ROOT).join("src"), &d.join("src"));
    std::fs::copy(Path::new(ROOT).join("Cargo.lock"), d.join("Cargo.lock")).unwrap();
    d
}

fn edit(root: &Path, file: &str, f: impl Fn(&str) -> String) {
    let p = root.join(file);
    let text = std::fs::read_to_string(&p).unwrap();
    let new = f(&text);
    assert_ne!(new, text, "{file}: the edit changed nothing");
    std::fs::write(&p, new).unwrap();
}

#[test]
fn the_binary_carries_the_fingerprint_of_its_sources() {
    let fp = fingerprint(Path::new(ROOT), TOOLCHAIN).unwrap();
    assert_eq!(fp, Provenance::current().physics);
    assert_eq!(fp.len(), 16);
}

#[test]
fn code_that_makes_runs_changes_the_fingerprint_and_code_that_reads_them_does_not() {
    let root = tree("edits");
    let fp = || fingerprint(&root, TOOLCHAIN).unwrap();
    let base = fp();
    // Comments and layout are not physics.
    edit(&root, "src/solver/verlet.rs", |t| {
        // Every line indented once more, but those that continue a string literal.
        let mut out = String::from("// a comment\n");
        let mut in_string = false;
        for line in t.lines() {
            if !in_string {
                out.push_str("  ");
            }
            out.push_str(line);
            out.push('\n');
            in_string = line.ends_with('\\') || line.matches('"').count() % 2 == 1;
        }
        out + "\n/* and another */\n"
    });
    assert_eq!(fp(), base, "comments and indentation");
    // The code that reads runs: report, figures, study layer, commands.
    for file in [
        "src/report/markdown.rs",
        "src/figures/colormap.rs",
        "src/study/plan.rs",
        "src/cli/run.rs",
    ] {
        edit(&root, file, |t| format!("{t}\nconst _PROBE: u8 = 1;\n"));
        assert_eq!(fp(), base, "{file}");
    }
    // A crate the physics does not use.
    edit(&root, "Cargo.lock", |t| {
        t.replacen(
            "name = \"polars\"\nversion = \"",
            "name = \"polars\"\nversion = \"9",
            1,
        )
    });
    assert_eq!(fp(), base, "Cargo.lock: polars");
    // Every layer a run's numbers come from, one token each.
    let mut last = base.clone();
    for file in [
        "src/solver/verlet.rs",
        "src/model/material.rs",
        "src/scene/plate.rs",
        "src/metrics/crack.rs",
        "src/record/values.rs",
        "src/common/field.rs",
    ] {
        edit(&root, file, |t| format!("{t}\nconst _PROBE: u8 = 1;\n"));
        let now = fp();
        assert_ne!(now, last, "{file}");
        last = now;
    }
    // A number in the solver: one digit.
    edit(&root, "src/scene/spec.rs", |t| {
        t.replacen("DT_FACTOR.with(0.7)", "DT_FACTOR.with(0.75)", 1)
    });
    let now = fp();
    assert_ne!(now, last, "the default Δt factor");
    last = now;
    // A crate the physics computes with.
    edit(&root, "Cargo.lock", |t| {
        t.replacen(
            "name = \"rand_chacha\"\nversion = \"",
            "name = \"rand_chacha\"\nversion = \"9",
            1,
        )
    });
    assert_ne!(fp(), last, "Cargo.lock: rand_chacha");
    // The compiler.
    assert_ne!(
        fingerprint(&root, "rustc 0.0.0").unwrap(),
        fp(),
        "toolchain"
    );
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn normalizing_keeps_literals_and_drops_only_comments_and_layout() {
    let a = "fn f<'a>(x: &'a str) -> char {\n    let s = \"// not a comment\"; /* c /* nested */ */\n    let r = r#\"a \"quoted\" // b\"#;\n    'x' // tail\n}\n";
    let n = normalize(a);
    assert!(n.contains("\"// not a comment\""), "{n}");
    assert!(n.contains("r#\"a \"quoted\" // b\"#"), "{n}");
    assert!(n.contains("'x'"), "{n}");
    assert!(n.contains("fn f<'a>(x:&'a str)->char{"), "{n}");
    assert!(!n.contains("nested") && !n.contains("tail"), "{n}");
    // Words stay apart; a changed literal changes the text.
    assert!(normalize("let  x\n=\t1;").starts_with("let x=1;"));
    assert_ne!(
        normalize("let s = \"a b\";"),
        normalize("let s = \"a  b\";")
    );
    assert_eq!(normalize("a + b // x"), normalize("a+b"));
}

/// A study of 2 M × 2 seeds of a small plate (well under a second a run).
fn study(dir: &Path) -> PathBuf {
    let text = format!(
        "[study]\nname = \"prov\"\nscene = \"notched-plate\"\nseeds = 2\noutput = \"{}\"\n\
         [scene]\nresolution = 0.25\n[loading]\nend_time = 40e-6\n\
         [grid]\nheterogeneity = [0.02, 0.05]\n",
        dir.join("out").display()
    );
    let p = dir.join("study.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn pdstudy(args: &[&str]) -> std::process::Output {
    Command::new(EXE)
        .args(["--threads", "2"])
        .args(args)
        .output()
        .unwrap()
}

fn records(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for sub in std::fs::read_dir(dir.join("out/runs")).unwrap() {
        let sub = sub.unwrap().path();
        if sub.is_dir() {
            for f in std::fs::read_dir(&sub).unwrap() {
                out.push(f.unwrap().path());
            }
        }
    }
    out.sort();
    out
}

/// The bytes of each record file: a run that is run again writes its record anew (with its
/// own wall time), so comparing them tells which runs a command ran.
fn bytes(recs: &[PathBuf]) -> Vec<Vec<u8>> {
    recs.iter().map(|r| std::fs::read(r).unwrap()).collect()
}

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

#[test]
fn a_study_over_runs_of_other_physics_stops_and_reruns_exactly_them() {
    let dir = tmp("study");
    let file = study(&dir);
    let f = file.to_str().unwrap();
    let o = pdstudy(&["run", f]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let recs = records(&dir);
    assert_eq!(recs.len(), 4);
    let current = Provenance::current();
    for r in &recs {
        let p: Provenance = serde_json::from_value(json(r)["provenance"].clone()).unwrap();
        assert_eq!(p, current);
    }
    // The tables carry the code of every run: columns, and the metadata's list.
    let (t, meta) = read_parquet(&dir.join("out/runs.parquet")).unwrap();
    let Some(Column::Str(physics)) = t.column("physics") else {
        panic!("no physics column")
    };
    assert!(
        physics
            .iter()
            .all(|p| p.as_deref() == Some(current.physics.as_str()))
    );
    let Some(Column::Str(commits)) = t.column("commit") else {
        panic!("no commit column")
    };
    assert!(
        commits
            .iter()
            .all(|c| c.as_deref() == Some(current.commit.as_str()))
    );
    let meta: serde_json::Value =
        serde_json::from_str(&meta.iter().find(|(k, _)| k == "pdstudy").unwrap().1).unwrap();
    let prov = &meta["runs_provenance"];
    assert_eq!(prov["runs_of_other_physics"], 0);
    assert_eq!(prov["by_code"][0]["runs"], 4);
    assert_eq!(prov["by_code"][0]["physics"], current.physics.as_str());
    assert_eq!(meta["physics"], current.physics.as_str());

    // Two runs made by other physics (one with another fingerprint, one from before
    // provenance was recorded): the study stops before running, exit 2.
    let metrics_before = json(&recs[0])["metrics"].clone();
    let mut a = json(&recs[0]);
    a["provenance"]["physics"] = "00000000deadbeef".into();
    std::fs::write(&recs[0], a.to_string()).unwrap();
    let mut b = json(&recs[1]);
    b.as_object_mut().unwrap().remove("provenance");
    std::fs::write(&recs[1], b.to_string()).unwrap();
    let o = pdstudy(&["run", f]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("2 of the 4 stored runs"), "{err}");
    assert!(
        err.contains("00000000deadbeef") && err.contains("not recorded"),
        "{err}"
    );
    assert!(
        err.contains("--rerun-stale") && err.contains("--keep-stale"),
        "{err}"
    );
    assert_eq!(json(&recs[0])["provenance"]["physics"], "00000000deadbeef");

    // Kept: nothing runs (no record is written), the tables say which runs are of other
    // physics.
    let before = bytes(&recs);
    let o = pdstudy(&["run", f, "--keep-stale"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert_eq!(records(&dir), recs);
    assert!(bytes(&recs) == before, "a record was written");
    let (_, meta) = read_parquet(&dir.join("out/summary.parquet")).unwrap();
    let meta: serde_json::Value =
        serde_json::from_str(&meta.iter().find(|(k, _)| k == "pdstudy").unwrap().1).unwrap();
    assert_eq!(meta["runs_provenance"]["runs_of_other_physics"], 2);
    // The count `pdstudy run --keep-stale` and `collect` report.
    let c = pdstudy::pipeline::collect(&dir.join("out"), "pdstudy collect").unwrap();
    assert_eq!((c.stored, c.other_physics), (4, 2));

    // Rerun: exactly those two, with this binary, to the same numbers.
    let o = pdstudy(&["run", f, "--rerun-stale"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert_eq!(records(&dir), recs);
    let after = bytes(&recs);
    for (i, r) in recs.iter().enumerate() {
        assert_eq!(after[i] != before[i], i < 2, "rewritten: {}", r.display());
    }
    for r in &recs {
        let p: Provenance = serde_json::from_value(json(r)["provenance"].clone()).unwrap();
        assert_eq!(p, current, "{}", r.display());
    }
    assert_eq!(json(&recs[0])["metrics"], metrics_before);
    // Both flags at once make no sense.
    let o = pdstudy(&["run", f, "--rerun-stale", "--keep-stale"]);
    assert_eq!(o.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn status_lists_the_code_of_the_stored_runs() {
    let dir = tmp("status");
    let file = study(&dir);
    let o = pdstudy(&["run", file.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = pdstudy(&["status", dir.join("out").to_str().unwrap()]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{out}");
    let current = Provenance::current();
    let st = pdstudy::pipeline::status(&dir.join("out"), None).unwrap();
    assert_eq!(st.code, vec![(current.clone(), 4)]);
    assert_eq!(st.other_physics, 0);
    // What `pdstudy status` prints of it.
    assert!(out.contains(&format!("4 runs by {current}")), "{out}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_provenance_page_counts_each_folders_runs_by_the_code_that_made_them() {
    let dir = tmp("page");
    let file = study(&dir);
    let o = pdstudy(&["run", file.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // One record as if an older binary had made it.
    let recs = records(&dir);
    assert_eq!(recs.len(), 4);
    let mut old = json(&recs[0]);
    old["provenance"]["commit"] = "0123456789abcdef0123456789abcdef01234567".into();
    old["provenance"]["physics"] = "ffffffffffffffff".into();
    std::fs::write(&recs[0], serde_json::to_vec(&old).unwrap()).unwrap();
    let report = pdstudy::pipeline::provenance(&dir).unwrap();
    assert_eq!(report.folders.len(), 1, "{report:?}");
    let (folder, codes) = &report.folders[0];
    assert_eq!(folder, Path::new("out"));
    let current = Provenance::current();
    let counts: Vec<(String, usize, usize)> = codes
        .iter()
        .map(|c| (c.provenance.physics.clone(), c.runs, c.ok))
        .collect();
    assert_eq!(
        counts,
        vec![
            (current.physics.clone(), 3, 3),
            ("ffffffffffffffff".to_string(), 1, 1)
        ]
    );
    let md = pdstudy::pipeline::provenance_markdown(&dir, &report);
    // The commit shortened to 12 digits, `+dirty` when the test binary's tree is.
    assert!(
        md.contains("| `out` | 1 | 1 | 0.1.0 | `0123456789ab")
            && md.contains("| `ffffffffffffffff` |"),
        "{md}"
    );
    // A root that is no folder is the user's error.
    let o = pdstudy(&["provenance", dir.join("nothing").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("nothing: not a folder"));
    let _ = std::fs::remove_dir_all(&dir);
}
