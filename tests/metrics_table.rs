//! The table of metric definitions (`record::METRICS`, SPEC §3): every entry named once, with a
//! label, a unit and a resolution rule that names metrics of the table; the values its
//! functions give a run; and the tables of the committed studies, remade from their stored
//! records, equal to the committed ones column for column and bit for bit.

use pdstudy::metrics::{BranchDirection, CrackMetrics};
use pdstudy::model::HeterogeneitySeed;
use pdstudy::record::{
    CrackHistory, METRICS, MetricClass, MetricKind, MetricSet, MetricValue, Resolution, RunMetrics,
    Statistic, metric, metric_value,
};
use pdstudy::scene::tension::TensionPlate;
use pdstudy::scene::{RunOutcome, RunRequest, Scene};
use pdstudy::table::read_parquet;
use std::path::{Path, PathBuf};

#[test]
fn every_metric_is_named_once_with_a_label_and_a_unit() {
    let mut names: Vec<&str> = METRICS.iter().map(|m| m.name).collect();
    let n = names.len();
    names.sort();
    names.dedup();
    assert_eq!(names.len(), n, "a name used twice");
    for m in METRICS {
        assert!(
            !m.name.is_empty() && m.name.bytes().all(|b| b.is_ascii_lowercase() || b == b'_'),
            "{}: a column name is snake_case",
            m.name
        );
        assert!(!m.label.is_empty(), "{}: no label", m.name);
        assert!(!m.unit.si.is_empty(), "{}: no unit", m.name);
        assert!(m.unit.scale > 0.0 && m.unit.scale.is_finite(), "{}", m.name);
        // A scaled value is shown in another unit than the stored one, and says which.
        if m.unit.scale != 1.0 {
            assert!(
                !m.unit.shown.is_empty() && m.unit.shown != m.unit.si,
                "{}",
                m.name
            );
        }
    }
    assert_eq!(
        metric("branching_time").map(|m| m.axis_label()),
        Some("branching time (µs)".to_string())
    );
    assert_eq!(
        metric("branched").map(|m| m.axis_label()),
        Some("P(branched)".to_string())
    );
    // Every metric, in table order, is what a study without `[metrics]` records.
    assert_eq!(
        MetricSet::all().names(),
        METRICS.iter().map(|m| m.name).collect::<Vec<_>>()
    );
}

#[test]
fn every_resolution_named_is_a_resolution_metric_of_the_table() {
    for m in METRICS {
        if let Some(r) = m.resolution.carrier() {
            let c = metric(r).unwrap_or_else(|| panic!("{}: `{r}` is no metric", m.name));
            assert_eq!(c.class, MetricClass::Resolution, "{} → {r}", m.name);
            assert_eq!(c.kind, MetricKind::Float, "{r}");
            // A resolution is in the metric's unit, but a ratio's carrier is its speed's (m/s).
            match m.resolution {
                Resolution::Carried(_) => assert_eq!(c.unit, m.unit, "{} → {r}", m.name),
                _ => assert_eq!((m.unit.si, c.unit.si), ("1", "m/s"), "{}", m.name),
            }
            // Requesting the metric records its resolution, and the history both need.
            let set = MetricSet::parse([m.name]).unwrap();
            assert_eq!(set.names(), [m.name, r]);
            assert_eq!(set.needs_history(), m.needs_history || c.needs_history);
        }
        // A resolution metric resolves something, and is not itself a finding.
        if m.class == MetricClass::Resolution {
            assert!(
                METRICS
                    .iter()
                    .any(|o| o.resolution.carrier() == Some(m.name)),
                "{} resolves nothing",
                m.name
            );
            assert_eq!(m.resolution, Resolution::None, "{}", m.name);
        }
    }
}

#[test]
fn yes_no_metrics_are_proportions_and_the_others_means() {
    for m in METRICS {
        let want = match (m.kind, m.name) {
            (MetricKind::Bool, _) => Statistic::Proportion,
            // The material's c_R is a constant of the parameters, never summarised.
            (_, "rayleigh_speed") => Statistic::None,
            _ => Statistic::Mean,
        };
        assert_eq!(m.statistic, want, "{}", m.name);
    }
    let e = MetricSet::parse(["crack_lenght"]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "unknown metric `crack_lenght`; did you mean `crack_length`?"
    );
}

/// The tension plate's outcome (the cheapest scene) with a crack, a load peak and a
/// validation written in: three branches at 40°, −25° and 10° (resolutions —, 2.5°, 1°).
fn crafted() -> RunOutcome {
    let mut o = TensionPlate
        .run(RunRequest {
            params: &TensionPlate.defaults(),
            seed: HeterogeneitySeed {
                base_seed: 1,
                seed_index: 0,
            },
            snapshots: vec![],
            deadline: None,
            observer: None,
        })
        .unwrap();
    let branch = |angle: f64, res: Option<f64>| BranchDirection {
        tip: (0.0, 0.0),
        angle: Some(angle),
        angle_resolution: res,
        fit_length: None,
        lateral_offset: None,
    };
    let mut c = CrackMetrics::no_crack();
    c.crack_length = 0.031;
    c.crack_tip = Some((0.045, -0.004));
    c.lateral_offset = Some(-0.002);
    c.branch_count = 3;
    c.branch_point = Some((0.03, 0.001));
    c.branches = vec![
        branch(10.0, Some(1.0)),
        branch(-25.0, Some(2.5)),
        branch(40.0, None),
    ];
    o.crack = Some(c);
    o.peak_load = Some(12.5);
    o.energy_error = f64::NAN;
    o
}

/// A history sampled every µs: one branch up to 2 µs, two from then on; the length growing
/// 0.8 mm per µs (800 m/s).
fn history() -> CrackHistory {
    let mut h = CrackHistory::new();
    for k in 0..8 {
        let t = k as f64 * 1e-6;
        h.branch_history.push((t, if k < 2 { 1 } else { 2 }));
        h.length_history.push((t, 0.8e-3 * k as f64));
    }
    h
}

// The functions of the table on a run whose crack is known: each value as SPEC §3 defines it.
#[test]
fn the_table_gives_each_metric_its_value() {
    let o = crafted();
    let h = history();
    let m = RunMetrics::of(&o, Some(&h));
    let v = |n: &str| metric_value(&m, n);
    let f = |n: &str| match v(n) {
        Some(MetricValue::Float(x)) => x,
        other => panic!("{n}: {other:?}"),
    };
    assert_eq!(f("crack_length"), 0.031);
    assert_eq!((f("crack_tip_x"), f("crack_tip_y")), (0.045, -0.004));
    assert_eq!(
        (f("lateral_offset"), f("abs_lateral_offset")),
        (-0.002, 0.002)
    );
    assert_eq!(v("branch_count"), Some(MetricValue::Int(3)));
    assert_eq!((f("branch_point_x"), f("branch_point_y")), (0.03, 0.001));
    // The bounding branches, and the coarser resolution of the two that has one.
    assert_eq!(
        (f("branch_angle_high"), f("branch_angle_low")),
        (40.0, -25.0)
    );
    assert_eq!(f("branch_angle_resolution"), 2.5);
    assert_eq!(m.branch_angles, Some((40.0, -25.0)));
    // Branched from 2 µs on, by the history.
    assert_eq!(v("branched"), Some(MetricValue::Bool(true)));
    assert_eq!(f("branching_time"), 2e-6);
    // A straight length history: both speeds are its slope, the ratios over c_R.
    let c_r = f("rayleigh_speed");
    assert!(c_r > 500.0 && c_r < 5000.0, "{c_r}");
    for s in ["max", "mean"] {
        let speed = f(&format!("{s}_crack_speed"));
        assert!((speed - 800.0).abs() < 1e-6, "{s}: {speed}");
        assert_eq!(f(&format!("{s}_speed_ratio")), speed / c_r, "{s}");
        assert!(f(&format!("{s}_speed_resolution")) > 0.0, "{s}");
    }
    assert_eq!(f("peak_load"), 12.5);
    // Undefined, and non-finite, values are stored as none.
    assert_eq!(v("displacement_at_peak"), None);
    assert_eq!(v("energy_error"), None);
    assert_eq!(v("deflection_angle"), None);
    assert_eq!(v("non_finite"), Some(MetricValue::Bool(false)));
    let val = o.validation.as_ref().unwrap();
    assert_eq!(
        (f("validation_value"), f("validation_error")),
        (val.measured, val.error)
    );
    assert_eq!(f("dissipated_energy"), o.energies.dissipated);
    assert_eq!(v("no_such_metric"), None);

    // Without a history the history's metrics are undefined; the final crack's are not.
    let m = RunMetrics::of(&o, None);
    for n in [
        "branched",
        "branching_time",
        "max_crack_speed",
        "mean_speed_ratio",
    ] {
        assert_eq!(metric_value(&m, n), None, "{n}");
    }
    assert_eq!(
        metric_value(&m, "crack_length"),
        Some(MetricValue::Float(0.031))
    );
    // A quasi-static history is ordered by increment: it tells branching, not a time or a
    // speed.
    let mut q = o.clone();
    q.increments = 8;
    let m = RunMetrics::of(&q, Some(&h));
    assert_eq!(metric_value(&m, "branched"), Some(MetricValue::Bool(true)));
    for n in ["branching_time", "max_crack_speed", "max_speed_resolution"] {
        assert_eq!(metric_value(&m, n), None, "{n}");
    }
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            copy_dir(&p, &to.join(e.file_name()));
        } else {
            std::fs::copy(&p, to.join(e.file_name())).unwrap();
        }
    }
}

// Each committed study's tables, remade from its stored records by `collect`, equal the
// committed ones: the same columns in the same order, every value the same bits (a float's
// Debug text is its shortest round-trip form). paper-beam has the quasi-static metrics, a
// deterministic level and both pair tests; paper-plate the history's metrics, the branch
// angles and the speed ratio's resolution over c_R.
#[test]
fn the_committed_studies_tables_are_remade_unchanged() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("results");
    for study in ["paper-beam", "paper-plate"] {
        let src = root.join(study);
        let dir: PathBuf = std::env::temp_dir().join(format!(
            "pdstudy-metrics-table-{study}-{}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        // Figures are not compared, and drawing them is most of the time: left out (no
        // output option is part of a run's key, so every record stays the study's).
        let text = std::fs::read_to_string(src.join("study.toml")).unwrap();
        assert!(text.contains("\n[output]\n"), "{study}");
        let text = text.replace("\n[output]\n", "\n[output]\nfigures = false\n");
        std::fs::write(dir.join("study.toml"), text).unwrap();
        copy_dir(&src.join("runs"), &dir.join("runs"));
        let c = pdstudy::pipeline::collect(&dir, "metrics_table test").unwrap();
        assert_eq!(
            (c.missing, c.stale),
            (0, 0),
            "{study}: every planned run is stored"
        );
        for table in ["runs", "summary", "comparisons"] {
            let file = format!("{table}.parquet");
            let (want, _) = read_parquet(&src.join(&file)).unwrap();
            let (got, _) = read_parquet(&dir.join(&file)).unwrap();
            // Which code and instruction set made each run: columns of runs.parquet that
            // tables collected before they were recorded lack (null for those runs).
            let later = ["commit", "tree", "physics", "isa"];
            let kept = |t: &pdstudy::table::Table| -> Vec<(String, String)> {
                t.columns
                    .iter()
                    .filter(|c| !(want.column(&c.0).is_none() && later.contains(&c.0.as_str())))
                    .map(|c| (c.0.clone(), format!("{:?}", c.1)))
                    .collect()
            };
            let (g_cols, w_cols) = (kept(&got), kept(&want));
            let names =
                |c: &[(String, String)]| -> Vec<String> { c.iter().map(|c| c.0.clone()).collect() };
            assert_eq!(names(&g_cols), names(&w_cols), "{study}/{file}: columns");
            for (g, w) in g_cols.iter().zip(&w_cols) {
                assert!(g.1 == w.1, "{study}/{file}: column {} differs", g.0);
            }
            assert_eq!(got.rows(), want.rows(), "{study}/{file}");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
