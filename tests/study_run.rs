//! The study runner end to end (issue 5): a tiny study's table read back, 1 thread = 2 threads,
//! three shards + collect = one run, aborted after k records then rerun = uninterrupted, a
//! changed study is not mixed with old results, an unwritable output folder is refused.

use pdstudy::record::Provenance;
use pdstudy::table::{Column, Table, read_parquet};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

const EXE: &str = env!("CARGO_BIN_EXE_pdstudy");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("pdstudy-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A study of `seeds` × 2 × 2 small plate runs (each well under a second).
fn study(dir: &Path, seeds: u64, resolution: &str) -> PathBuf {
    let text = format!(
        "[study]\nname = \"t\"\nscene = \"notched-plate\"\nseeds = {seeds}\noutput = \"{}\"\n\
         [scene]\nresolution = {resolution}\n[loading]\nend_time = 60e-6\n\
         [grid]\nheterogeneity = [0.0, 0.05]\nload = [2e6, 4e6]\n",
        dir.join("out").display()
    );
    let p = dir.join("study.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn pdstudy(args: &[&str]) -> std::process::Output {
    Command::new(EXE).args(args).output().unwrap()
}

fn run_ok(args: &[&str]) {
    let o = pdstudy(args);
    assert!(
        o.status.success(),
        "{args:?}: {}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

/// The record files of a study's store (`runs/<first byte of the key>/<key>.json`,
/// record::Store) with their bytes, by run key: a run that is run (again) writes its record
/// anew, with its own wall time, so two of these maps tell which runs a command ran.
fn records(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir.join("out/runs"))
        .unwrap()
        .flatten()
        .filter_map(|sub| std::fs::read_dir(sub.path()).ok())
        .flat_map(|f| f.flatten())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .map(|p| {
            let key = p.file_stem().unwrap().to_string_lossy().into_owned();
            (key, std::fs::read(&p).unwrap())
        })
        .collect()
}

fn table(dir: &Path) -> (Table, Vec<(String, String)>) {
    read_parquet(&dir.join("out/runs.parquet")).unwrap()
}

/// Every stored run of the study in `dir` was made by the code these tests were built from
/// (its commit, tree state and physics fingerprint). The binary they run
/// (`CARGO_BIN_EXE_pdstudy`) is a file of the target folder, which a build of another checkout
/// sharing that folder replaces while the tests run: two tables made by different builds then
/// differ in `commit` or `tree` (or in their numbers, for other physics), no fault of the
/// runner.
fn assert_made_here(dir: &Path) {
    let here = Provenance::current();
    for (key, r) in pdstudy::pipeline::stored_runs(&dir.join("out")).iter() {
        assert_eq!(
            *r.provenance,
            here,
            "run {key} of {} was made by another build than these tests' ({EXE} was rebuilt \
             from another tree while they ran: is the target folder shared?)",
            dir.display()
        );
    }
}

/// The runs of two studies' tables are the same ([`physics`]), said column by column.
fn assert_same_runs(a: &Path, b: &Path) {
    assert_made_here(a);
    assert_made_here(b);
    assert_same_rows(&physics(&table(a).0), &physics(&table(b).0));
}

/// Two [`physics`] listings are equal; where not, which run and which columns differ.
fn assert_same_rows(a: &[(String, Vec<String>)], b: &[(String, Vec<String>)]) {
    let keys = |r: &[(String, Vec<String>)]| r.iter().map(|(k, _)| k.clone()).collect::<Vec<_>>();
    assert_eq!(keys(a), keys(b), "run keys");
    for ((key, x), (_, y)) in a.iter().zip(b) {
        let differ: Vec<(&String, &String)> = x.iter().zip(y).filter(|(u, v)| u != v).collect();
        assert!(
            differ.is_empty() && x.len() == y.len(),
            "run {key}: {differ:?} (columns {} and {})",
            x.len(),
            y.len()
        );
    }
}

/// The physics columns of a runs table, keyed by run key, as bit patterns (cost columns such as
/// wall time and threads differ between runs by nature and are left out).
fn physics(t: &Table) -> Vec<(String, Vec<String>)> {
    let Some(Column::Str(keys)) = t.column("run_key") else {
        panic!("run_key")
    };
    let cost = [
        "wall_s",
        "setup_s",
        "solver_s",
        "sampling_s",
        "snapshot_s",
        "bond_updates_per_s",
        "threads",
        "shard",
    ];
    let mut rows: Vec<(String, Vec<String>)> = keys
        .iter()
        .enumerate()
        .map(|(i, k)| {
            let vals = t
                .columns
                .iter()
                .filter(|(n, _)| !cost.contains(&n.as_str()))
                .map(|(n, c)| match c {
                    Column::F64(v) => format!("{n}={:?}", v[i].map(f64::to_bits)),
                    Column::I64(v) => format!("{n}={:?}", v[i]),
                    Column::Bool(v) => format!("{n}={:?}", v[i]),
                    Column::Str(v) => format!("{n}={:?}", v[i]),
                })
                .collect();
            (k.clone().unwrap(), vals)
        })
        .collect();
    rows.sort();
    rows
}

#[test]
fn tiny_study_table_is_typed_and_complete() {
    let d = tmp("e2e");
    let s = study(&d, 2, "0.25");
    run_ok(&["run", s.to_str().unwrap()]);
    let (t, meta) = table(&d);
    assert_eq!(t.rows(), 8);
    assert!(matches!(t.column("heterogeneity"), Some(Column::F64(_))));
    assert!(matches!(t.column("loading.load"), Some(Column::F64(_))));
    assert!(matches!(t.column("seed_index"), Some(Column::I64(_))));
    assert!(matches!(t.column("branch_count"), Some(Column::I64(_))));
    assert!(matches!(t.column("branched"), Some(Column::Bool(_))));
    let Some(Column::Str(status)) = t.column("status") else {
        panic!()
    };
    assert!(
        status.iter().all(|s| s.as_deref() == Some("ok")),
        "{status:?}"
    );
    // The beam's peak load is undefined for the plate: null, never NaN.
    let Some(Column::F64(peak)) = t.column("peak_load") else {
        panic!()
    };
    assert!(peak.iter().all(|p| p.is_none()));
    // Metadata: the study file's hash and the command line.
    let (k, v) = &meta[0];
    assert_eq!(k, "pdstudy");
    let j: serde_json::Value = serde_json::from_str(v).unwrap();
    let hash = pdstudy::common::sha256_hex(&std::fs::read(&s).unwrap());
    assert_eq!(j["study_file_sha256"], hash);
    assert!(j["command_line"].as_str().unwrap().contains("run"));
    assert_eq!(j["schema_version"], 1);
    // The seeds of an M = 0 point share one run: the second is a copy of the first (same
    // physics bit for bit, no compute time), those of M = 0.05 are runs of their own.
    let f = |name: &str| match t.column(name) {
        Some(Column::F64(v)) => v.clone(),
        other => panic!("{name}: {other:?}"),
    };
    let (m, wall, length) = (f("heterogeneity"), f("wall_s"), f("crack_length"));
    let Some(Column::I64(copy_of)) = t.column("copy_of") else {
        panic!("copy_of")
    };
    let Some(Column::I64(seed)) = t.column("seed_index") else {
        panic!()
    };
    for r in 0..t.rows() {
        let copy = m[r] == Some(0.0) && seed[r] == Some(1);
        assert_eq!(copy_of[r].is_some(), copy, "row {r}");
        if let Some(owner) = copy_of[r] {
            let o = owner as usize;
            assert_eq!((m[o], seed[o]), (Some(0.0), Some(0)));
            assert_eq!(length[r].map(f64::to_bits), length[o].map(f64::to_bits));
            assert_eq!(wall[r], Some(0.0));
        } else {
            assert!(wall[r].unwrap() > 0.0);
        }
    }
    // A rerun runs nothing (no record is written again; 8 planned runs, 6 records: the two
    // seeds of an M = 0 point share one) and rewrites the same rows.
    let stored = records(&d);
    assert_eq!(stored.len(), 6);
    run_ok(&["run", s.to_str().unwrap()]);
    assert_eq!(records(&d), stored);
    assert_made_here(&d);
    assert_same_rows(&physics(&table(&d).0), &physics(&t));
}

#[test]
fn one_thread_equals_two_threads() {
    let a = tmp("t1");
    let b = tmp("t2");
    run_ok(&[
        "--threads",
        "1",
        "run",
        study(&a, 1, "0.25").to_str().unwrap(),
    ]);
    run_ok(&[
        "--threads",
        "2",
        "run",
        study(&b, 1, "0.25").to_str().unwrap(),
    ]);
    assert_same_runs(&a, &b);
}

#[test]
fn three_shards_and_collect_equal_one_run() {
    let whole = tmp("whole");
    run_ok(&["run", study(&whole, 2, "0.25").to_str().unwrap()]);
    let sharded = tmp("sharded");
    let s = study(&sharded, 2, "0.25");
    // One shard that has runs is selected by Slurm's array variables (task 3 + j of an array
    // starting at 4: shard j), the others by --shard.
    let plan = pdstudy::study::Plan::expand(&pdstudy::study::StudyFile::load(&s).unwrap()).unwrap();
    let by_slurm = pdstudy::study::shard_of(&plan.runs[0].key, 3);
    for i in (1..=3).filter(|i| *i != by_slurm) {
        run_ok(&["run", s.to_str().unwrap(), "--shard", &format!("{i}/3")]);
    }
    let o = Command::new(EXE)
        .args(["run", s.to_str().unwrap()])
        .env("SLURM_ARRAY_TASK_ID", (3 + by_slurm).to_string())
        .env("SLURM_ARRAY_TASK_MIN", "4")
        .env("SLURM_ARRAY_TASK_COUNT", "3")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // Every record carries the shard of its key, the Slurm task's too.
    let stored = pdstudy::pipeline::stored_runs(&sharded.join("out"));
    assert_eq!(stored.len(), 6);
    for (key, r) in stored.iter() {
        let want = format!("{}/3", pdstudy::study::shard_of(&key, 3));
        assert_eq!(r.shard.as_deref(), Some(want.as_str()), "{key}");
    }
    assert!(
        !sharded.join("out/runs.parquet").exists(),
        "shards do not write the table"
    );
    run_ok(&["collect", sharded.join("out").to_str().unwrap()]);
    assert_made_here(&whole);
    assert_made_here(&sharded);
    let mut a = physics(&table(&whole).0);
    let mut b = physics(&table(&sharded).0);
    a.iter_mut()
        .chain(b.iter_mut())
        .for_each(|(_, v)| v.retain(|x| !x.starts_with("stop_reason") && !x.starts_with("study=")));
    assert_same_rows(&a, &b);
}

#[test]
fn kill_then_rerun_equals_uninterrupted() {
    let whole = tmp("nokill");
    run_ok(&[
        "--threads",
        "1",
        "run",
        study(&whole, 4, "0.5").to_str().unwrap(),
    ]);
    let d = tmp("kill");
    let s = study(&d, 4, "0.5");
    // The runner's test hook aborts the process (as abruptly as kill -9) right after its
    // third stored record: on one thread, exactly three records are on disk.
    let o = Command::new(EXE)
        .args(["--threads", "1", "run", s.to_str().unwrap()])
        .env("PDSTUDY_ABORT_AFTER_RECORDS", "3")
        .output()
        .unwrap();
    assert_eq!(
        std::os::unix::process::ExitStatusExt::signal(&o.status),
        Some(6),
        "SIGABRT expected: {:?} {}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(records(&d).len(), 3, "aborted after 3 of 10 distinct runs");
    assert!(
        !d.join("out/runs.parquet").exists(),
        "no table before the end"
    );
    run_ok(&["--threads", "1", "run", s.to_str().unwrap()]);
    assert_same_runs(&d, &whole);
}

#[test]
fn a_changed_study_is_not_mixed_with_old_results() {
    let d = tmp("changed");
    let s = study(&d, 1, "0.25");
    run_ok(&["run", s.to_str().unwrap()]);
    let old = records(&d);
    assert_eq!(old.len(), 4);
    let text = std::fs::read_to_string(&s)
        .unwrap()
        .replace("end_time = 60e-6", "end_time = 50e-6");
    std::fs::write(&s, text).unwrap();
    run_ok(&["run", s.to_str().unwrap()]);
    // None of the old runs is the new study's: its 4 runs are run now, beside the old records,
    // which are kept as they were; the table holds exactly the new runs.
    let now = records(&d);
    let new: Vec<String> = now
        .keys()
        .filter(|k| !old.contains_key(*k))
        .cloned()
        .collect();
    assert_eq!(new.len(), 4);
    for (k, bytes) in &old {
        assert_eq!(now.get(k), Some(bytes), "{k}");
    }
    let keys = |t: &Table| match t.column("run_key") {
        Some(Column::Str(v)) => {
            let mut k: Vec<String> = v.iter().flatten().cloned().collect();
            k.sort();
            k
        }
        other => panic!("run_key: {other:?}"),
    };
    assert_eq!(keys(&table(&d).0), new, "only the new study's runs");
    let kept: Vec<String> = std::fs::read_dir(d.join("out"))
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("study-") && n.ends_with(".toml"))
        .collect();
    assert_eq!(kept.len(), 1, "the earlier study file is kept: {kept:?}");
    // `collect` leaves the 4 old records out as stale.
    let c = pdstudy::pipeline::collect(&d.join("out"), "pdstudy collect").unwrap();
    assert_eq!((c.planned, c.stored, c.stale), (4, 4, 4));
    assert_eq!(keys(&table(&d).0), new);
}

#[test]
fn unwritable_output_is_refused_with_exit_2() {
    let d = tmp("unwritable");
    let blocker = d.join("file");
    std::fs::write(&blocker, "not a folder").unwrap();
    let text = format!(
        "[study]\nname = \"t\"\nscene = \"notched-plate\"\noutput = \"{}\"\n",
        blocker.join("out").display()
    );
    let s = d.join("s.toml");
    std::fs::write(&s, text).unwrap();
    let o = pdstudy(&["run", s.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    // The file, the key and the reason.
    assert!(
        err.contains(&format!(
            "{}: study.output: cannot create the folder",
            s.display()
        )) && err.contains("file/out"),
        "{err}"
    );
    let o = pdstudy(&["run", d.join("missing.toml").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("missing.toml: -: cannot read the file"));
}

// The statistics tables agree with the runs table: the summary mean of a metric is the mean of
// its values in runs.parquet (to 1e-12 relative), the CI is the t interval, and comparisons
// hold one pair and one trend row per metric and load.
#[test]
fn summary_and_comparisons_agree_with_the_runs() {
    let d = tmp("stats");
    let s = study(&d, 3, "0.25");
    run_ok(&["run", s.to_str().unwrap()]);
    let (runs, _) = table(&d);
    let (summary, meta) = read_parquet(&d.join("out/summary.parquet")).unwrap();
    assert_eq!(meta[0].0, "pdstudy");
    let (Some(Column::F64(m)), Some(Column::F64(l)), Some(Column::F64(v))) = (
        runs.column("heterogeneity"),
        runs.column("loading.load"),
        runs.column("initial_damage"),
    ) else {
        panic!("columns")
    };
    let (
        Some(Column::Str(metric)),
        Some(Column::F64(sm)),
        Some(Column::F64(sl)),
        Some(Column::F64(mean)),
        Some(Column::F64(lo)),
        Some(Column::F64(sd)),
    ) = (
        summary.column("metric"),
        summary.column("heterogeneity"),
        summary.column("loading.load"),
        summary.column("mean"),
        summary.column("ci_low"),
        summary.column("std"),
    )
    else {
        panic!("summary columns")
    };
    let (Some(Column::I64(n)), Some(Column::Bool(det))) =
        (summary.column("n"), summary.column("deterministic"))
    else {
        panic!("summary n, deterministic")
    };
    let mut checked = 0;
    for k in 0..summary.rows() {
        if metric[k].as_deref() != Some("initial_damage") {
            continue;
        }
        let vals: Vec<f64> = (0..runs.rows())
            .filter(|&i| m[i] == sm[k] && l[i] == sl[k])
            .map(|i| v[i].unwrap())
            .collect();
        assert_eq!(vals.len(), 3, "three planned seeds");
        let mu = vals.iter().sum::<f64>() / 3.0;
        assert!((mean[k].unwrap() / mu - 1.0).abs() < 1e-12);
        if sm[k] == Some(0.0) {
            // M = 0: one deterministic run, its copies not counted: n = 1, exact, no interval.
            assert_eq!((n[k], det[k]), (Some(1), Some(true)), "{k}");
            assert!(lo[k].is_none() && sd[k].is_none(), "{k}");
        } else {
            assert_eq!((n[k], det[k]), (Some(3), Some(false)), "{k}");
            // The initial damage is bounded in [0, 1]: the t interval of the mean on the logit
            // scale, back-transformed (stats::bounded). t(0.975, 2) = 4.302652729911275
            // (scipy.stats.t.ppf(0.975, 2)).
            let (mu, se) = (mean[k].unwrap(), sd[k].unwrap() / 3f64.sqrt());
            let z = (mu / (1.0 - mu)).ln() - 4.302652729911275 * se / (mu * (1.0 - mu));
            let expected = 1.0 / (1.0 + (-z).exp());
            assert!((lo[k].unwrap() - expected).abs() <= 1e-9 * expected, "{k}");
            assert!(lo[k].unwrap() > 0.0, "{k}: inside the bounds");
        }
        checked += 1;
    }
    assert_eq!(checked, 4);
    let (cmp, _) = read_parquet(&d.join("out/comparisons.parquet")).unwrap();
    let (Some(Column::Str(kind)), Some(Column::Str(test)), Some(Column::I64(na))) = (
        cmp.column("comparison"),
        cmp.column("test"),
        cmp.column("n_a"),
    ) else {
        panic!("comparison, test, n_a")
    };
    let pairs = kind.iter().filter(|k| k.as_deref() == Some("pair")).count();
    let trends = kind
        .iter()
        .filter(|k| k.as_deref() == Some("trend"))
        .count();
    assert_eq!(
        pairs, trends,
        "two M levels: one pair and one trend per metric and load"
    );
    for k in 0..cmp.rows() {
        match kind[k].as_deref() {
            // M = 0 against M = 5 %: the random runs against the exact value.
            Some("pair") => assert_eq!(test[k].as_deref(), Some("one-sample t"), "{k}"),
            // Each distinct run once: 1 (M = 0) + 3 (M = 5 %), never 6.
            _ => assert!(na[k].is_some_and(|n| n <= 4), "{k}: {:?}", na[k]),
        }
    }
    assert!(d.join("out/report.md").exists());
    // A control metric (initial damage ≈ M by construction): its figure is under figures/more/.
    assert!(d.join("out/figures/more/initial_damage_vs_M.png").exists());
}

// A per-run wall-time limit stops runs with status `timeout`; the study still finishes.
#[test]
fn runs_past_their_time_limit_are_marked_timeout() {
    let d = tmp("timeout");
    let s = study(&d, 1, "0.5");
    let text = std::fs::read_to_string(&s)
        .unwrap()
        .replace("[scene]", "run_timeout_s = 0.001\n[scene]");
    std::fs::write(&s, text).unwrap();
    run_ok(&["run", s.to_str().unwrap()]);
    let (t, _) = table(&d);
    let Some(Column::Str(status)) = t.column("status") else {
        panic!()
    };
    assert!(
        status.iter().all(|s| s.as_deref() == Some("timeout")),
        "{status:?}"
    );
}

// Snapshots requested by a study become nephograms of the first seed of every grid point.
#[test]
fn study_snapshots_become_field_figures() {
    // 2 seeds at M = 0 and 5 %, 2 loads: the study has no |deflection| or crack length metric
    // requested here, so a random point shows seed 0 and a deterministic one its one run.
    let d = tmp("snaps");
    let s = study(&d, 2, "0.25");
    let text = std::fs::read_to_string(&s).unwrap()
        + "[metrics]\nnames = [\"abs_deflection\"]\n[output]\nsnapshots = [\"30us\", \"final\"]\n";
    std::fs::write(&s, text).unwrap();
    run_ok(&["run", s.to_str().unwrap()]);
    let dir = d.join("out/figures/snapshots");
    let mut points: Vec<_> = std::fs::read_dir(&dir).unwrap().flatten().collect();
    points.sort_by_key(|e| e.file_name());
    assert_eq!(points.len(), 4, "one folder per grid point");
    for p in &points {
        let mut files: Vec<String> = std::fs::read_dir(p.path())
            .unwrap()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        files.sort();
        let name = p.file_name().to_string_lossy().into_owned();
        if name.starts_with("heterogeneity-0_") {
            // Deterministic: its one run.
            assert_eq!(files, vec!["the-seed0.png"], "{name}");
        } else {
            // The median and the largest |deflection| of two seeds: seed (n − 1)/2 = the
            // smaller and the larger one, so both seeds, unless they are equal.
            // (or the first run where no run has a crack longer than δ, hence no deflection).
            assert!(
                files
                    .iter()
                    .any(|f| f.starts_with("median-seed") || f.starts_with("seed-seed"))
                    && files.len() <= 2
                    && files.iter().all(|f| f.ends_with(".png")),
                "{name}: {files:?}"
            );
        }
    }
    // Resume: a rerun finds the figures and redoes none (their times are unchanged).
    let det = points
        .iter()
        .find(|p| {
            p.file_name()
                .to_string_lossy()
                .starts_with("heterogeneity-0_")
        })
        .expect("the M = 0 folder")
        .path()
        .join("the-seed0.png");
    let first = std::fs::metadata(&det).unwrap().modified().unwrap();
    run_ok(&["run", s.to_str().unwrap()]);
    let again = std::fs::metadata(&det).unwrap().modified().unwrap();
    assert_eq!(first, again);
    let report = std::fs::read_to_string(d.join("out/report.md")).unwrap();
    assert!(report.contains("## Field snapshots"), "{report}");
}
