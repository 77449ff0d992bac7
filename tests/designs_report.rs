//! The response analysis of a design (issue 17 items 1 and 3), from synthetic stored runs
//! through `pdstudy collect`'s pipeline: `thresholds.parquet` (logistic thresholds with their
//! delta-method CIs against statsmodels, brackets where the outcome is deterministic or
//! separates), `regression.parquet` (OLS and logistic coefficients against statsmodels) and
//! `seeds.parquet` (Stein's half-width reached against scipy).
//!
//! Reference: statsmodels 0.15.0, SciPy 1.17.1, NumPy 2.4.6 (the data of
//! `tests/stats_regression.rs`, laid out as a grid of runs). Tolerances: 1e-9 relative for
//! logistic fits (Newton to round-off on both sides; `tests/stats_regression.rs` measured
//! better than 1e-11), 1e-10 for OLS (orthogonal factorisations, ~cond·ε), 1e-12 for
//! closed forms.

// Reference values are quoted as Python printed them (repr), digit for digit.
#![allow(clippy::excessive_precision)]

mod designs_support;

use designs_support::*;
use pdstudy::table::{Column, Table, read_parquet};
use std::path::Path;

fn collect(dir: &Path) {
    pdstudy::pipeline::collect(dir, "test").unwrap();
}

fn table(dir: &Path, name: &str) -> Table {
    read_parquet(&dir.join(name)).unwrap().0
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

fn i64s(t: &Table, c: &str) -> Vec<Option<i64>> {
    match t.column(c) {
        Some(Column::I64(v)) => v.clone(),
        other => panic!("{c}: {other:?}"),
    }
}

fn bools(t: &Table, c: &str) -> Vec<Option<bool>> {
    match t.column(c) {
        Some(Column::Bool(v)) => v.clone(),
        other => panic!("{c}: {other:?}"),
    }
}

/// The row of `t` where every (column, value) matches.
fn row(t: &Table, want: &[(&str, &str)]) -> usize {
    let cols: Vec<(Vec<String>, &str)> = want
        .iter()
        .map(|(c, v)| {
            let col: Vec<String> = match t.column(c) {
                Some(Column::Str(x)) => x.iter().map(|s| s.clone().unwrap_or_default()).collect(),
                Some(Column::F64(x)) => x
                    .iter()
                    .map(|s| format!("{:?}", s.unwrap_or(f64::NAN)))
                    .collect(),
                other => panic!("{c}: {other:?}"),
            };
            (col, *v)
        })
        .collect();
    let hits: Vec<usize> = (0..t.rows())
        .filter(|&i| cols.iter().all(|(c, v)| c[i] == *v))
        .collect();
    assert_eq!(hits.len(), 1, "{want:?}: rows {hits:?}");
    hits[0]
}

fn bits(s: &str) -> Vec<bool> {
    s.bytes().map(|b| b == b'1').collect()
}

/// 9 loads 1.5..3.5 MPa (0.25 MPa apart) × 4 seeds at M = 5 %: the 36 runs of
/// `tests/stats_regression.rs` (`Y1`, logit = −12 + 4.8·load, numpy.random.default_rng(11)).
const Y1: &str = "000000000000001000000111111111111111";

const LOGIT: &str = r#"
[study]
name = "logit"
scene = "notched-plate"
seeds = SEEDS
output = "OUTPUT"
[scene]
resolution = 0.25
[grid]
heterogeneity = MS
load = [1.5e6, 1.75e6, 2.0e6, 2.25e6, 2.5e6, 2.75e6, 3.0e6, 3.25e6, 3.5e6]
[metrics]
names = ["branched"]
[output]
threshold_probability = 0.9
"#;

fn load_index(p: &pdstudy::study::GridPoint) -> usize {
    ((axis(p, "loading.load") - 1.5e6) / 0.25e6).round() as usize
}

#[test]
fn logistic_threshold_matches_statsmodels() {
    let d = tmp("logit1");
    let s = study_in(&d, &LOGIT.replace("SEEDS", "4").replace("MS", "[0.05]"));
    let y = bits(Y1);
    fill(&s, &|p, seed| {
        vec![b("branched", y[load_index(p) * 4 + seed as usize])]
    });
    collect(&d);
    let t = table(&d, "thresholds.parquet");
    assert_eq!(t.rows(), 2);
    // r = sm.Logit(Y1, sm.add_constant(loads)).fit(method='newton', tol=1e-14); delta method
    // on r.cov_params(): x = (logit p − b0)/b1, g = −(1, x)/b1, se = √(gᵀΣg),
    // CI x ± norm.ppf(0.975)·se; loads in MPa there, Pa here (× 1e6).
    let (thr, lo, hi, se) = (
        f64s(&t, "threshold"),
        f64s(&t, "ci_low"),
        f64s(&t, "ci_high"),
        f64s(&t, "se"),
    );
    let r = row(&t, &[("probability", "0.5")]);
    assert_eq!(strs(&t, "kind")[r].as_deref(), Some("logistic"));
    close(thr[r].unwrap(), 2.625050446061207e6, 1e-9, "x50");
    close(se[r].unwrap(), 0.09097751068916946e6, 1e-9, "se x50");
    close(lo[r].unwrap(), 2.446737801707327e6, 1e-9, "x50 low");
    close(hi[r].unwrap(), 2.803363090415087e6, 1e-9, "x50 high");
    assert_eq!(
        (i64s(&t, "n")[r], i64s(&t, "n_ones")[r]),
        (Some(36), Some(16))
    );
    let r = row(&t, &[("probability", "0.9")]);
    close(thr[r].unwrap(), 2.9155229400457587e6, 1e-9, "x90");
    close(se[r].unwrap(), 0.14339803037067037e6, 1e-9, "se x90");
    close(lo[r].unwrap(), 2.634467965065264e6, 1e-9, "x90 low");
    assert_eq!(f64s(&t, "heterogeneity")[r], Some(0.05));
    // The same fit in regression.parquet: r.params = (−19.856700638718085,
    // 7.56431201865562 per MPa), r.bse = (7.59604252809913, 2.8822457919439253),
    // r.conf_int(0.05)[1] = (1.9152140718534012, 13.213409965457839) per MPa.
    let g = table(&d, "regression.parquet");
    let (est, bse, clo) = (f64s(&g, "estimate"), f64s(&g, "se"), f64s(&g, "ci_low"));
    let i = row(&g, &[("metric", "branched"), ("term", "intercept")]);
    close(est[i].unwrap(), -19.856700638718085, 1e-9, "b0");
    close(bse[i].unwrap(), 7.59604252809913, 1e-9, "se b0");
    let i = row(&g, &[("metric", "branched"), ("term", "loading.load")]);
    close(est[i].unwrap(), 7.56431201865562e-6, 1e-9, "b1");
    close(bse[i].unwrap(), 2.8822457919439253e-6, 1e-9, "se b1");
    close(clo[i].unwrap(), 1.9152140718534012e-6, 1e-9, "b1 low");
    assert_eq!(strs(&g, "model")[i].as_deref(), Some("logistic"));
    assert!(d.join("figures/branched_threshold.png").exists());
}

/// 9 loads × 3 seeds at each of M = 2.5, 5, 10 %: `Y2` of `tests/stats_regression.rs`
/// (logit = −12 + 4.8·load − 30·M, rng(5)), index 27·m + 9·seed + load.
const Y2: &str =
    "000011111000000011000001111001010111000000111000101011000000011000000111000000011";

#[test]
fn per_level_thresholds_and_the_joint_regression_match_statsmodels() {
    let d = tmp("logit2");
    let s = study_in(
        &d,
        &LOGIT
            .replace("SEEDS", "3")
            .replace("MS", "[0.025, 0.05, 0.1]"),
    );
    let y = bits(Y2);
    fill(&s, &|p, seed| {
        let m = [0.025, 0.05, 0.1]
            .iter()
            .position(|m| *m == axis(p, "heterogeneity"))
            .unwrap();
        vec![b("branched", y[27 * m + 9 * seed as usize + load_index(p)])]
    });
    collect(&d);
    let t = table(&d, "thresholds.parquet");
    let (thr, lo, hi, se) = (
        f64s(&t, "threshold"),
        f64s(&t, "ci_low"),
        f64s(&t, "ci_high"),
        f64s(&t, "se"),
    );
    // Per M level: sm.Logit(y[s], sm.add_constant(load[s] in Pa)).fit(method='newton',
    // tol=1e-14), then the delta method as above: (x, se, low, high).
    let refs = [
        (
            "0.025",
            "0.5",
            2708955.6488353685,
            118854.45342264725,
            2476005.2007247866,
            2941906.0969459503,
        ),
        (
            "0.025",
            "0.9",
            3079757.8950785757,
            191350.68257426214,
            2704717.448815866,
            3454798.3413412855,
        ),
        (
            "0.05",
            "0.5",
            2633068.0863059787,
            170226.2704767251,
            2299430.7269490235,
            2966705.445662934,
        ),
        (
            "0.05",
            "0.9",
            3345756.7379471078,
            316008.11431699124,
            2726392.2150633885,
            3965121.260830827,
        ),
    ];
    for (m, p, x, s_e, l, h) in refs {
        let r = row(&t, &[("heterogeneity", m), ("probability", p)]);
        assert_eq!(strs(&t, "kind")[r].as_deref(), Some("logistic"));
        close(thr[r].unwrap(), x, 1e-9, &format!("x{p} at M = {m}"));
        close(se[r].unwrap(), s_e, 1e-9, "se");
        close(lo[r].unwrap(), l, 1e-9, "low");
        close(hi[r].unwrap(), h, 1e-9, "high");
    }
    // M = 10 %: both outcomes at 3 MPa and nowhere else mixed — quasi-complete separation,
    // no MLE (statsmodels: "Maximum Likelihood optimization failed to converge"): the share
    // of ones is below ½ at 3 MPa and ½ or more at the next load run, 3.25 MPa, so P = ½ is
    // crossed in [3, 3.25] MPa (not at 3, where the last zero and the first one both fall),
    // without a confidence level (it holds for these seeds only).
    let r = row(&t, &[("heterogeneity", "0.1"), ("probability", "0.5")]);
    assert_eq!(strs(&t, "kind")[r].as_deref(), Some("bracket"));
    assert_eq!(
        (lo[r], hi[r], thr[r]),
        (Some(3e6), Some(3.25e6), Some(3.125e6))
    );
    assert_eq!(f64s(&t, "level")[r], None);
    assert!(
        strs(&t, "note")[r]
            .as_ref()
            .unwrap()
            .contains("QuasiComplete")
    );
    // regression.parquet: branched on (M, load) together,
    // sm.Logit(Y2, sm.add_constant(np.column_stack([M, load in Pa]))).fit(method='newton',
    // tol=1e-14): params (−11.764329282027331, −24.168991455626337, 4.710686743713361e-06),
    // bse (2.727580468623063, 12.756206607980927, 1.0439307764178715e-06), pvalues[1] =
    // 0.05813416549517172.
    let g = table(&d, "regression.parquet");
    let (est, bse, p) = (f64s(&g, "estimate"), f64s(&g, "se"), f64s(&g, "p"));
    for (term, e, s_e) in [
        ("intercept", -11.764329282027331, 2.727580468623063),
        ("heterogeneity", -24.168991455626337, 12.756206607980927),
        (
            "loading.load",
            4.710686743713361e-06,
            1.0439307764178715e-06,
        ),
    ] {
        let i = row(&g, &[("metric", "branched"), ("term", term)]);
        close(est[i].unwrap(), e, 1e-9, term);
        close(bse[i].unwrap(), s_e, 1e-9, term);
    }
    let i = row(&g, &[("metric", "branched"), ("term", "heterogeneity")]);
    close(p[i].unwrap(), 0.05813416549517172, 1e-9, "p M");
}

#[test]
fn ols_regression_matches_statsmodels() {
    // y = round(0.03 + 0.05·M + 2e-9·load + N(0, 0.002), 5) on M ∈ {2.5, 5, 10 %} × load ∈
    // {2, 3, 4 MPa} × 3 seeds, numpy.random.default_rng(3), in plan order (M, load, seed).
    let y = [
        0.03933, 0.03014, 0.03609, 0.03611, 0.03634, 0.03682, 0.03521, 0.03879, 0.03752, 0.04315,
        0.03695, 0.03579, 0.03794, 0.03716, 0.03639, 0.03972, 0.04146, 0.04002, 0.04092, 0.0386,
        0.03905, 0.04409, 0.04209, 0.03999, 0.04263, 0.04408, 0.04687,
    ];
    let d = tmp("ols");
    let text = r#"
[study]
name = "ols"
scene = "notched-plate"
seeds = 3
output = "OUTPUT"
[scene]
resolution = 0.25
[grid]
heterogeneity = [0.025, 0.05, 0.1]
load = [2e6, 3e6, 4e6]
[metrics]
names = ["crack_length"]
"#;
    let s = study_in(&d, text);
    fill(&s, &|p, seed| {
        let m = [0.025, 0.05, 0.1]
            .iter()
            .position(|m| *m == axis(p, "heterogeneity"))
            .unwrap();
        let l = ((axis(p, "loading.load") - 2e6) / 1e6).round() as usize;
        vec![f("crack_length", y[9 * m + 3 * l + seed as usize])]
    });
    collect(&d);
    let g = table(&d, "regression.parquet");
    // r = sm.OLS(y, sm.add_constant(np.column_stack([M, load / 1e6]))).fit(): r.params,
    // r.bse, r.conf_int(0.05), r.pvalues, the load's per MPa (× 1e-6 per Pa here);
    // r.rsquared = 0.5946503226713792, r.df_resid = 24. (With the load in Pa statsmodels'
    // pinv is off by 1e-9 relative; the exact rational solution of the normal equations is
    // 0.03022888888888889, 0.07543492063492066, 1.46e-09, as these.)
    let refs = [
        (
            "intercept",
            0.03022888888888876,
            0.0018854462324847305,
            0.026337519121636548,
            0.034120258656140975,
            2.5252053946629463e-14,
        ),
        (
            "heterogeneity",
            0.07543492063492072,
            0.014252633832966414,
            0.04601893016765042,
            0.10485091110219101,
            1.9840568402559063e-05,
        ),
        (
            "loading.load",
            0.0014599999999999934e-6,
            0.0005442814449338098e-6,
            0.00033665830868028043e-6,
            0.0025833416913197066e-6,
            0.013019972544385219,
        ),
    ];
    let (est, bse, lo, hi, p, r2) = (
        f64s(&g, "estimate"),
        f64s(&g, "se"),
        f64s(&g, "ci_low"),
        f64s(&g, "ci_high"),
        f64s(&g, "p"),
        f64s(&g, "r_squared"),
    );
    for (term, e, s_e, l, h, pv) in refs {
        let i = row(&g, &[("metric", "crack_length"), ("term", term)]);
        close(est[i].unwrap(), e, 1e-10, term);
        close(bse[i].unwrap(), s_e, 1e-10, term);
        close(lo[i].unwrap(), l, 1e-10, term);
        close(hi[i].unwrap(), h, 1e-10, term);
        close(p[i].unwrap(), pv, 1e-9, term);
        close(r2[i].unwrap(), 0.5946503226713792, 1e-10, "R²");
        assert_eq!(i64s(&g, "df_resid")[i], Some(24));
        assert_eq!(strs(&g, "model")[i].as_deref(), Some("ols"));
    }
}

#[test]
fn a_deterministic_bracket_holds_the_threshold_for_sure() {
    // Outcomes turn on above 2.37 MPa for every seed; M = 0 is bisected to 0.1 MPa
    // (tests/designs_plan.rs), M = 5 % is not (random: its separation holds for its seeds).
    let d = tmp("bracket");
    let text = r#"
[study]
name = "bis"
scene = "notched-plate"
seeds = 3
output = "OUTPUT"
[scene]
resolution = 0.25
[grid]
heterogeneity = [0.0, 0.05]
load = [1e6, 2e6, 3e6, 4e6]
[design]
bisection = { key = "load", tolerance = 0.1e6 }
[metrics]
names = ["branched"]
"#;
    let s = study_in(&d, text);
    fill(&s, &|p, _| {
        vec![b("branched", axis(p, "loading.load") > 2.37e6)]
    });
    collect(&d);
    let t = table(&d, "thresholds.parquet");
    let (thr, lo, hi, lvl) = (
        f64s(&t, "threshold"),
        f64s(&t, "ci_low"),
        f64s(&t, "ci_high"),
        f64s(&t, "level"),
    );
    let r = row(&t, &[("heterogeneity", "0.0"), ("probability", "0.5")]);
    assert_eq!(strs(&t, "kind")[r].as_deref(), Some("bracket"));
    assert_eq!((lo[r], hi[r]), (Some(2.3125e6), Some(2.375e6)));
    assert_eq!((thr[r], lvl[r]), (Some(2.34375e6), Some(1.0)));
    assert!(lo[r].unwrap() < 2.37e6 && 2.37e6 < hi[r].unwrap());
    assert!(hi[r].unwrap() - lo[r].unwrap() <= 0.1e6);
    // Distinct runs at M = 0: 4 grid loads + 4 bisection loads, one run each.
    assert_eq!(i64s(&t, "n")[r], Some(8));
    let r = row(&t, &[("heterogeneity", "0.05"), ("probability", "0.5")]);
    assert_eq!((lo[r], hi[r], lvl[r]), (Some(2e6), Some(3e6), None));
    assert!(
        strs(&t, "note")[r]
            .as_ref()
            .unwrap()
            .starts_with("separated")
    );
    // The runs table has the bisection loads as values of the load column.
    let runs = table(&d, "runs.parquet");
    let loads: std::collections::BTreeSet<u64> = f64s(&runs, "loading.load")
        .iter()
        .map(|l| l.unwrap() as u64)
        .collect();
    assert!(loads.contains(&2_312_500) && loads.contains(&2_375_000));
}

#[test]
fn seeds_table_reports_steins_half_width_reached() {
    let d = tmp("seeds");
    let text = r#"
[study]
name = "seeds"
scene = "notched-plate"
seeds = { pilot = 4, max = 8 }
output = "OUTPUT"
[scene]
resolution = 0.25
[grid]
heterogeneity = [0.0, 0.05]
load = [3e6]
[metrics]
names = ["crack_length", "initial_damage"]
[output]
target_ci = { crack_length = 0.002, initial_damage = 0.01 }
"#;
    let s = study_in(&d, text);
    let crack = [0.040, 0.042, 0.041, 0.045, 0.043, 0.039, 0.044, 0.046];
    fill(&s, &|_, seed| {
        vec![
            f("crack_length", crack[seed as usize]),
            f("initial_damage", 0.05 + seed as f64 * 1e-4),
        ]
    });
    collect(&d);
    let t = table(&d, "seeds.parquet");
    assert_eq!(t.rows(), 4);
    let (hw, lo, mean, s0) = (
        f64s(&t, "half_width"),
        f64s(&t, "ci_low"),
        f64s(&t, "mean"),
        f64s(&t, "pilot_std"),
    );
    let (reached, capped, det) = (
        bools(&t, "reached"),
        bools(&t, "capped"),
        bools(&t, "deterministic"),
    );
    let (needed, planned, run) = (
        i64s(&t, "seeds_needed"),
        i64s(&t, "seeds_planned"),
        i64s(&t, "seeds_run"),
    );
    // crack_length at M = 5 %: s₀ = std(pilot, ddof=1) = 0.0021602468994692853,
    // t = scipy.stats.t.ppf(0.975, 3) = 3.1824463052837078, (t·s₀/h)² = 11.815958567016226 →
    // 12 > max = 8: capped at 8 runs; half-width t·s₀/√8 = 0.002430633514849187 > 0.002,
    // mean of all 8 = 0.0425, low = 0.04006936648515081.
    let r = row(&t, &[("heterogeneity", "0.05"), ("metric", "crack_length")]);
    close(s0[r].unwrap(), 0.0021602468994692853, 1e-12, "s0");
    assert_eq!(
        (needed[r], planned[r], run[r]),
        (Some(12), Some(8), Some(8))
    );
    close(hw[r].unwrap(), 0.002430633514849187, 1e-12, "hw");
    close(mean[r].unwrap(), 0.0425, 1e-12, "mean");
    close(lo[r].unwrap(), 0.04006936648515081, 1e-12, "low");
    assert_eq!((reached[r], capped[r]), (Some(false), Some(true)));
    // initial_damage: s₀ = 1.290994448735807e-4, need 0.0017 → the pilot would do; the
    // point runs 8 for crack_length, so n = 8: t·s₀/√8 = 1.452581357877384e-4 ≤ 0.01.
    let r = row(
        &t,
        &[("heterogeneity", "0.05"), ("metric", "initial_damage")],
    );
    close(hw[r].unwrap(), 1.452581357877384e-4, 1e-12, "hw");
    close(mean[r].unwrap(), 0.05035, 1e-12, "mean");
    assert_eq!(
        (needed[r], reached[r], capped[r]),
        (Some(4), Some(true), Some(false))
    );
    // M = 0: one exact run, no interval, the target met.
    let r = row(&t, &[("heterogeneity", "0.0"), ("metric", "crack_length")]);
    assert_eq!(
        (det[r], reached[r], hw[r], run[r]),
        (Some(true), Some(true), None, Some(1))
    );
    assert_eq!(strs(&t, "stage")[r].as_deref(), Some("complete"));
}
