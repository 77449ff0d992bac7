//! A Saltelli study (issue 36) through the code path of every study: the study file, the
//! plan with the seed as an input, synthetic stored runs for the plan's real keys
//! (`designs_support`), and `pdstudy collect` writing `sensitivity.parquet`, the figures and
//! the report's section.
//!
//! The synthetic runs are functions of the run's inputs mapped back to the unit cube: M over
//! [0, 0.1] and the load over [1, 3] MPa by their ranges, the seed index s by s/2²³ (its
//! Sobol coordinate, exactly). `abs_deflection` is the Ishigami function of (M, load, seed),
//! so the seed has S1 = 0 and ST = 0.244 (it acts only with M); `asymmetry_index` is
//! u_M + 2·u_σ + 3·u_seed (shares 1/14, 4/14, 9/14). Tolerances: 4 delta-method standard
//! errors of the estimator at the N used (derivation in `tests/sensitivity_stats.rs`).

mod designs_support;
mod sensitivity_support;

use designs_support::*;
use pdstudy::stats::{SaltelliOutputs, sobol_indices};
use pdstudy::study::saltelli::Block;
use pdstudy::study::{GridPoint, Plan, StudyFile};
use pdstudy::table::{Column, Table, read_parquet};
use sensitivity_support::*;

const STUDY: &str = r#"
[study]
name = "ishigami"
scene = "notched-plate"
seeds = 1
output = "OUTPUT"
[scene]
resolution = 0.25
[design]
kind = "saltelli"
points = POINTS
seed = 3
heterogeneity = [0.0, 0.1]
load = [1e6, 3e6]
[metrics]
names = ["abs_deflection", "asymmetry_index", "branching_time"]
[output]
figures = FIGURES
"#;

fn study(name: &str, points: usize, figures: bool) -> StudyFile {
    let d = tmp(name);
    study_in(
        &d,
        &STUDY
            .replace("POINTS", &points.to_string())
            .replace("FIGURES", &figures.to_string()),
    )
}

/// The unit-cube inputs of a run: (u_M, u_σ, u_seed).
fn unit(p: &GridPoint, seed: u64) -> [f64; 3] {
    [
        axis(p, "heterogeneity") / 0.1,
        (axis(p, "loading.load") - 1e6) / 2e6,
        seed as f64 / f64::from(1u32 << 23),
    ]
}

fn linear(u: &[f64]) -> f64 {
    u[0] + 2.0 * u[1] + 3.0 * u[2]
}

/// The synthetic runs: Ishigami, linear, and a branching time undefined where u_σ < 0.25.
fn outcome(p: &GridPoint, seed: u64) -> Vec<(String, Option<pdstudy::record::MetricValue>)> {
    let u = unit(p, seed);
    let mut v = vec![
        f("abs_deflection", ishigami(&u)),
        f("asymmetry_index", linear(&u)),
    ];
    if u[1] >= 0.25 {
        v.push(f("branching_time", u[1] + u[0]));
    }
    v
}

/// The outputs of `g` rebuilt from the plan's runs by their design roles.
fn rebuilt(s: &StudyFile, plan: &Plan, g: &dyn Fn(&[f64]) -> f64) -> SaltelliOutputs {
    let n = s.design.points;
    let d = s.design.inputs();
    let mut o = SaltelliOutputs {
        a: vec![0.0; n],
        b: vec![0.0; n],
        ab: vec![vec![0.0; n]; d],
        ba: Vec::new(),
    };
    for run in &plan.runs {
        let y = g(&unit(plan.point_of(run), run.seed_index));
        match s.design.saltelli_role(run.point) {
            (j, Block::A) => o.a[j] = y,
            (j, Block::B) => o.b[j] = y,
            (j, Block::AB(i)) => o.ab[i][j] = y,
            (_, Block::BA(_)) => panic!("no second order here"),
        }
    }
    o
}

fn f64s(t: &Table, c: &str) -> Vec<Option<f64>> {
    match t.column(c) {
        Some(Column::F64(v)) => v.clone(),
        other => panic!("{c}: {other:?}"),
    }
}

fn strs(t: &Table, c: &str) -> Vec<Option<String>> {
    match t.column(c) {
        Some(Column::Str(v)) => v.clone(),
        other => panic!("{c}: {other:?}"),
    }
}

fn row(t: &Table, metric: &str, input: &str) -> usize {
    let (m, i) = (strs(t, "metric"), strs(t, "input"));
    (0..t.rows())
        .find(|&k| m[k].as_deref() == Some(metric) && i[k].as_deref() == Some(input))
        .unwrap_or_else(|| panic!("{metric} × {input}"))
}

/// The table's index equals the one computed here from the same outputs, up to the last bits:
/// the stored runs pass through JSON text, whose default parser (serde_json without
/// `float_roundtrip`) may return a neighbour of the written double, and a relative error of
/// 10⁻¹⁵ in the outputs moves the index by about as much.
fn same(table: Option<f64>, direct: f64, what: &str) {
    let t = table.unwrap_or_else(|| panic!("{what}: no value"));
    assert!(
        (t - direct).abs() <= 1e-12 * direct.abs().max(1e-3),
        "{what}: table {t}, direct {direct}"
    );
}

#[test]
fn ishigami_and_linear_shares_through_a_study() {
    let s = study("ishigami", 1024, false);
    let (plan, _) = fill(&s, &outcome);
    assert_eq!(
        plan.runs.len(),
        1024 * 5,
        "N(d + 2) with d = 3 (M, load, seed)"
    );
    pdstudy::pipeline::collect(&s.output, "test").unwrap();
    let t = read_parquet(&s.output.join("sensitivity.parquet"))
        .unwrap()
        .0;
    let (s1, st) = (f64s(&t, "s1"), f64s(&t, "st"));
    let inputs = ["heterogeneity", "loading.load", "seed"];
    // Ishigami: the table holds what the estimator gives on the runs placed by their roles,
    // and that is the analytic value within 4 SE.
    let o = rebuilt(&s, &plan, &ishigami);
    let direct = sobol_indices(&o, 0.95, 0, 0).unwrap();
    let e1: Vec<f64> = direct.first.iter().map(|e| e.estimate).collect();
    let et: Vec<f64> = direct.total.iter().map(|e| e.estimate).collect();
    let (se1, set) = delta_se(&o, &e1, &et);
    let (want1, wantt, _) = ishigami_indices();
    for (i, input) in inputs.iter().enumerate() {
        let r = row(&t, "abs_deflection", input);
        same(s1[r], e1[i], input);
        same(st[r], et[i], input);
        within(e1[i], want1[i], se1[i], &format!("S1 {input}"));
        within(et[i], wantt[i], set[i], &format!("ST {input}"));
    }
    // Linear: shares c²/Σc².
    let o = rebuilt(&s, &plan, &linear);
    let direct = sobol_indices(&o, 0.95, 0, 0).unwrap();
    let e1: Vec<f64> = direct.first.iter().map(|e| e.estimate).collect();
    let et: Vec<f64> = direct.total.iter().map(|e| e.estimate).collect();
    let (se1, set) = delta_se(&o, &e1, &et);
    for (i, (input, c)) in inputs.iter().zip([1.0, 2.0, 3.0]).enumerate() {
        let r = row(&t, "asymmetry_index", input);
        same(s1[r], e1[i], input);
        within(e1[i], c * c / 14.0, se1[i], &format!("linear S1 {input}"));
        within(et[i], c * c / 14.0, set[i], &format!("linear ST {input}"));
        let (lo, hi) = (
            f64s(&t, "s1_low")[r].unwrap(),
            f64s(&t, "s1_high")[r].unwrap(),
        );
        assert!(lo < e1[i] && e1[i] < hi, "{input}: [{lo}, {hi}]");
    }
    // A branching time undefined where u_σ < 1/4: those base points are left out, and the
    // share of runs without a value is stated.
    let r = row(&t, "branching_time", "loading.load");
    let share = f64s(&t, "undefined_share")[r].unwrap();
    assert!((0.15..0.45).contains(&share), "undefined share {share}");
    let used = match t.column("n") {
        Some(Column::I64(v)) => v[r].unwrap(),
        _ => panic!("n"),
    };
    assert!(used < 1024 && used > 300, "base points used {used}");
    // The report names the dominant input. Linear: the seed (ST 9/14 against 4/14, a gap
    // of 0.36 against 95 % half-widths of about 0.05), set apart in bold. Ishigami: M (ST
    // 0.558 against the load's 0.442), but at N = 1024 the half-widths (about 0.08 for M,
    // 0.04 for the load) add up to more than the gap of 0.116, so the report must say the
    // two are not told apart.
    let md = std::fs::read_to_string(s.output.join("report.md")).unwrap();
    let sec = &md[md
        .find("## Which input drives each metric")
        .expect("section")..];
    let line = |label: &str| {
        sec.lines()
            .find(|l| l.starts_with(&format!("| {label}")))
            .unwrap_or_else(|| panic!("{label} in\n{sec}"))
            .to_string()
    };
    let ishi = line("|deflection|");
    assert!(
        ishi.contains("| heterogeneity M (0–10 %) (not told apart from load σ (1–3 MPa)) |"),
        "{ishi}"
    );
    let lin = line("asymmetry");
    assert!(
        lin.contains("| **the seed (the random field's draw)** |"),
        "{lin}"
    );
}

#[test]
fn rows_take_their_seed_from_the_design_and_keep_their_keys() {
    let s = study("keys", 64, false);
    let plan = Plan::expand(&s).unwrap();
    assert_eq!(plan.runs.len(), 64 * 5);
    for run in &plan.runs {
        assert_eq!(plan.point_of(run).seeds, 1);
    }
    // Within a base point, A and A_B^(M), A_B^(σ) share the seed (common random numbers);
    // B and A_B^(seed) share B's.
    for j in 0..64 {
        let seed = |b: usize| plan.runs[j * 5 + b].seed_index;
        assert_eq!((seed(2), seed(3)), (seed(0), seed(0)));
        assert_eq!(seed(4), seed(1));
        assert_ne!(seed(0), seed(1));
    }
    // Same keys on a re-plan, and raising N keeps the first rows (extensible base).
    let again = Plan::expand(&s).unwrap();
    let keys = |p: &Plan| p.runs.iter().map(|r| r.key.clone()).collect::<Vec<_>>();
    assert_eq!(keys(&plan), keys(&again));
    let bigger = Plan::expand(&study("keys2", 128, false)).unwrap();
    // Another folder, the same study otherwise: the keys depend on neither.
    assert_eq!(keys(&bigger)[..64 * 5], keys(&plan)[..]);
    // Shards split the runs by key, so every run is in exactly one shard.
    let mut per = [0usize; 3];
    for r in &plan.runs {
        per[(r.shard(3) - 1) as usize] += 1;
    }
    assert_eq!(per.iter().sum::<usize>(), plan.runs.len());
    assert!(per.iter().all(|&n| n > 0));
}

#[test]
fn the_figure_is_written_and_the_study_resumes() {
    let s = study("figure", 32, true);
    let (plan, _) = fill(&s, &outcome);
    pdstudy::pipeline::collect(&s.output, "test").unwrap();
    let png = s
        .output
        .join("figures")
        .join("abs_deflection_sensitivity.png");
    assert!(std::fs::metadata(&png).unwrap().len() > 10_000);
    // No chart against M or a design axis: the design's points are single runs, one series
    // of n = 1 each.
    let charts: Vec<String> = std::fs::read_dir(s.output.join("figures"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("_vs_") || n.contains("_strip") || n.contains("threshold"))
        .collect();
    assert!(charts.is_empty(), "{charts:?}");
    let first = std::fs::read(s.output.join("sensitivity.parquet")).unwrap();
    // A rerun finds every run stored: nothing to do, and the same table.
    let (again, rounds) = fill(&s, &outcome);
    assert_eq!(rounds, 1);
    assert_eq!(again.runs.len(), plan.runs.len());
    pdstudy::pipeline::collect(&s.output, "test").unwrap();
    let t1 = read_parquet(&s.output.join("sensitivity.parquet"))
        .unwrap()
        .0;
    let dir = tmp("figure-copy");
    std::fs::write(dir.join("first.parquet"), first).unwrap();
    let t0 = read_parquet(&dir.join("first.parquet")).unwrap().0;
    assert_eq!(
        f64s(&t0, "s1_low"),
        f64s(&t1, "s1_low"),
        "the bootstrap is seeded"
    );
}

#[test]
fn bad_saltelli_files_are_refused_with_file_key_and_reason() {
    let base = STUDY
        .replace("POINTS", "16")
        .replace("FIGURES", "false")
        .replace("OUTPUT", "/tmp/none");
    let err = |text: &str| StudyFile::parse(text, "s.toml").unwrap_err();
    let e = err(&base.replace("seeds = 1", "seeds = 4"));
    assert_eq!((e.file.as_str(), e.key.as_str()), ("s.toml", "study.seeds"));
    assert!(
        e.reason.contains("seed is one of its inputs"),
        "{}",
        e.reason
    );
    let e = err(&format!(
        "{base}[grid]\n\"heterogeneity.correlation_length\" = [1e-3, 2e-3]\n"
    ));
    assert_eq!(e.key, "grid.heterogeneity.correlation_length");
    let e = err(&base.replace(
        "kind = \"saltelli\"",
        "kind = \"sobol\"\nsecond_order = true",
    ));
    assert_eq!(e.key, "design.second_order");
    let e = err(&base.replace("seed = 3", "seed = 3\nstable_width = 2"));
    assert_eq!(e.key, "design.stable_width");
    let e = err(&base.replace("points = 16", "points = 1"));
    assert_eq!(e.key, "design.points");
}
