//! Scale (issue 17 item 4): synthetic stored runs of a large study, to time `pdstudy collect`
//! and `pdstudy status` outside the test suite (no timing in tests):
//!
//! ```sh
//! PDSTUDY_SCALE_DIR=/var/tmp/big PDSTUDY_SCALE_POINTS=2500 \
//!   cargo test --release --test designs_scale -- --ignored
//! /usr/bin/time -v pdstudy collect /var/tmp/big
//! ```
//!
//! writes `study.toml` (4 M levels × a Sobol design of POINTS loads × 100 seeds: 10⁶ runs at
//! 2 500 points) and one realistic record per run (the demo's metrics, plausible values) into
//! the store's layout, without the atomic writer's syncs (what is timed is reading them).
//! The test that always runs does the same for 10⁴ runs and checks the tables' row counts.

mod designs_support;

use pdstudy::record::{Cost, MetricValue, Store};
use pdstudy::study::{Plan, StudyFile};
use pdstudy::table::read_parquet;
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};
use rayon::prelude::*;
use std::path::Path;

const BIG: &str = r#"
[study]
name = "big"
scene = "notched-plate"
seeds = SEEDS
base_seed = 2024
[scene]
resolution = 0.5
[loading]
end_time = 200e-6
[grid]
heterogeneity = [0.025, 0.05, 0.075, 0.1]
[design]
kind = "sobol"
points = POINTS
load = [1e6, 6e6]
[metrics]
names = ["crack_length", "deflection_angle", "abs_deflection", "branch_count", "branched",
         "branching_time", "asymmetry_index", "max_crack_speed", "mean_crack_speed",
         "mean_speed_ratio", "dissipated_energy", "energy_error", "initial_damage"]
[output]
figures = FIGURES
"#;

/// A uniform in [0, 1) from the generator.
fn u(r: &mut ChaCha8Rng) -> f64 {
    (r.next_u64() >> 11) as f64 / (1u64 << 53) as f64
}

/// Writes the study and a record for every run of its plan into `dir`; returns the runs.
fn synthesize(dir: &Path, points: usize, seeds: usize, figures: bool) -> usize {
    std::fs::create_dir_all(dir).unwrap();
    let text = BIG
        .replace("SEEDS", &seeds.to_string())
        .replace("POINTS", &points.to_string())
        .replace("FIGURES", &figures.to_string());
    let path = dir.join("study.toml");
    std::fs::write(&path, text).unwrap();
    let mut study = StudyFile::load(&path).unwrap();
    study.output = dir.to_path_buf();
    let plan = Plan::expand(&study).unwrap();
    let store = Store::open(dir).unwrap();
    plan.runs.par_iter().for_each(|run| {
        let p = plan.point_of(run);
        let number = |k: &str| p.params.value(k).and_then(|v| v.as_f64()).unwrap();
        let m = number("heterogeneity");
        let load = number("loading.load");
        let mut r = ChaCha8Rng::seed_from_u64(run.index as u64);
        // P(branched) rises from 0 to 1 around 3.5 MPa; times, speeds and lengths around the
        // paper plate's (results/paper-plate).
        let branched = u(&mut r) < 1.0 / (1.0 + (-(load - 3.5e6) / 2e5).exp());
        let speed = 900.0 + 400.0 * u(&mut r);
        let defl = 2.0 * (u(&mut r) - 0.5);
        let vals: Vec<(&str, Option<MetricValue>)> = vec![
            (
                "crack_length",
                Some(MetricValue::Float(0.045 + 0.005 * u(&mut r))),
            ),
            ("deflection_angle", Some(MetricValue::Float(defl))),
            ("abs_deflection", Some(MetricValue::Float(defl.abs()))),
            (
                "branch_count",
                Some(MetricValue::Int(1 + i64::from(branched))),
            ),
            ("branched", Some(MetricValue::Bool(branched))),
            (
                "branching_time",
                branched.then(|| MetricValue::Float(6e-5 + 3e-5 * u(&mut r))),
            ),
            ("asymmetry_index", Some(MetricValue::Float(u(&mut r)))),
            ("max_crack_speed", Some(MetricValue::Float(speed))),
            ("mean_crack_speed", Some(MetricValue::Float(0.7 * speed))),
            (
                "mean_speed_ratio",
                Some(MetricValue::Float(0.7 * speed / 1309.0)),
            ),
            (
                "dissipated_energy",
                Some(MetricValue::Float(1e-3 * (1.0 + u(&mut r)))),
            ),
            ("energy_error", Some(MetricValue::Float(1e-6 * u(&mut r)))),
            (
                "initial_damage",
                Some(MetricValue::Float(m + 1e-3 * (u(&mut r) - 0.5))),
            ),
        ];
        let vals: Vec<(String, Option<MetricValue>)> =
            vals.into_iter().map(|(k, v)| (k.to_string(), v)).collect();
        let mut rec = designs_support::record(&study, &plan, run.index, &vals);
        rec.stop_reason = "crack reached a boundary".into();
        rec.cost = Cost::none(2);
        rec.cost.wall_s = 1.0 + u(&mut r);
        rec.cost.steps = 2000;
        rec.cost.points = 20_000;
        rec.cost.bonds = 2_000_000;
        let path = store.path(&rec.key);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, serde_json::to_vec_pretty(&rec).unwrap()).unwrap();
    });
    plan.runs.len()
}

#[test]
#[ignore = "writes 10⁶ files: run by hand to time collect (see the module docs)"]
fn synthetic_records_of_a_large_study() {
    let Some(dir) = std::env::var_os("PDSTUDY_SCALE_DIR") else {
        eprintln!("set PDSTUDY_SCALE_DIR");
        return;
    };
    let points = std::env::var("PDSTUDY_SCALE_POINTS")
        .ok()
        .and_then(|p| p.parse().ok())
        .unwrap_or(2500);
    let figures = std::env::var_os("PDSTUDY_SCALE_FIGURES").is_some();
    let n = synthesize(Path::new(&dir), points, 100, figures);
    eprintln!("{n} records in {}", Path::new(&dir).display());
}

#[test]
fn collect_reads_every_synthetic_record() {
    // 4 M levels × 25 loads × 100 seeds = 10⁴ runs in 256 subfolders.
    let dir = std::env::temp_dir().join(format!("pdstudy-designs-scale-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let n = synthesize(&dir, 25, 100, false);
    assert_eq!(n, 10_000);
    let subfolders = std::fs::read_dir(dir.join("runs")).unwrap().count();
    assert_eq!(subfolders, 256, "one folder per first key byte");
    let c = pdstudy::pipeline::collect(&dir, "test").unwrap();
    assert_eq!(
        (c.planned, c.stored, c.missing, c.stale),
        (10_000, 10_000, 0, 0)
    );
    let runs = read_parquet(&dir.join("runs.parquet")).unwrap().0;
    assert_eq!(runs.rows(), 10_000);
    let summary = read_parquet(&dir.join("summary.parquet")).unwrap().0;
    let Some(pdstudy::table::Column::Str(metric)) = summary.column("metric") else {
        panic!("metric")
    };
    let kinds: std::collections::HashSet<&Option<String>> = metric.iter().collect();
    assert_eq!(
        summary.rows(),
        100 * kinds.len(),
        "one row per grid point and metric"
    );
    let st = pdstudy::pipeline::status(&dir, None).unwrap();
    assert_eq!((st.total.ok, st.total.remaining), (10_000, 0));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A Sobol design of 12 loads × 4 M levels: one series per load would be 12 lines on the
/// metric-against-M figure, more than `MAX_SERIES` (8), so each metric is drawn against the
/// load instead, one series per M; a yes/no metric keeps only its `_vs_load` figure.
#[test]
fn a_crowded_design_is_drawn_against_its_range() {
    let dir = std::env::temp_dir().join(format!("pdstudy-designs-figs-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    synthesize(&dir, 12, 3, true);
    pdstudy::pipeline::collect(&dir, "test").unwrap();
    let fig = |n: &str| dir.join("figures").join(n).exists();
    assert!(fig("crack_length_vs_load.png") && !fig("crack_length_vs_M.png"));
    assert!(fig("branched_vs_load.png") && !fig("branched_vs_M.png"));
    // 48 grid points (≤ 100): the runs of each are still drawn.
    assert!(fig("crack_length_strip.png"));
    // The report shows the main figures.
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(
        report.contains("](figures/crack_length_vs_load.png)"),
        "not in report.md"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
