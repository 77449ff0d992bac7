//! Regressions of metrics on design parameters (issue 17 item 3): OLS against statsmodels'
//! `OLS`, logistic regression against statsmodels' `Logit`, the threshold x_p with its
//! delta-method CI against the formula evaluated in NumPy on statsmodels' covariance, and
//! separation (no MLE) with its bracket.
//!
//! Reference: statsmodels 0.15.0, SciPy 1.17.1, NumPy 2.4.6; each call is beside its
//! numbers. OLS tolerance 1e-10 relative: both solve the same least-squares problem by an
//! orthogonal factorisation (statsmodels: pinv), whose rounding is ~cond·ε ≈ 1e-13 here
//! (measured agreement: better than 1e-12). Logistic tolerance 1e-9 relative: both iterate
//! Newton to round-off (statsmodels with `tol=1e-14`), and the covariance of a fit with
//! |β| ≈ 20 is a difference of O(50) terms, ~100·ε·cond (measured agreement: better
//! than 1e-11).

use pdstudy::stats::*;

fn close(actual: f64, expected: f64, rel: f64, what: &str) {
    assert!(
        (actual - expected).abs() <= rel * expected.abs(),
        "{what}: got {actual:e}, expected {expected:e} (rel err {:e})",
        ((actual - expected) / expected).abs()
    );
}

fn close_opt(actual: Option<f64>, expected: f64, rel: f64, what: &str) {
    close(
        actual.unwrap_or_else(|| panic!("{what}: None")),
        expected,
        rel,
        what,
    );
}

// ---------------------------------------------------------------- OLS

/// 24 runs: load (Pa) and M from numpy.random.default_rng(7).uniform, rounded; y =
/// round(0.5 + 2e-7·load + 15·M + N(0, 0.4), 4).
const LOAD: [f64; 24] = [
    4125000.0, 5486000.0, 4878000.0, 2126000.0, 2501000.0, 5368000.0, 1026000.0, 5106000.0,
    4985000.0, 3340000.0, 2515000.0, 2392000.0, 2274000.0, 3225000.0, 3523000.0, 3767000.0,
    5978000.0, 4963000.0, 4111000.0, 5945000.0, 2077000.0, 1801000.0, 4063000.0, 1220000.0,
];
const M: [f64; 24] = [
    0.0036, 0.0515, 0.0466, 0.0917, 0.0629, 0.0514, 0.0497, 0.0248, 0.0012, 0.0192, 0.0692, 0.0201,
    0.037, 0.0004, 0.083, 0.0154, 0.0268, 0.088, 0.051, 0.0847, 0.064, 0.0742, 0.0091, 0.0541,
];
const Y: [f64; 24] = [
    1.4267, 2.1131, 2.9748, 2.6056, 1.464, 2.3744, 1.6814, 1.8177, 1.7882, 1.4294, 2.3079, 1.8553,
    1.2395, 1.2323, 2.2643, 1.5353, 1.6227, 2.5809, 2.0087, 3.319, 2.3335, 1.4438, 1.1312, 1.8143,
];
const REL_OLS: f64 = 1e-10;

#[test]
fn ols_matches_statsmodels() {
    // r = sm.OLS(Y, sm.add_constant(np.column_stack([LOAD, M]))).fit()
    let r = ols(&Y, &[&LOAD, &M], 0.95).unwrap();
    assert_eq!((r.n, r.df_resid, r.coefficients.len()), (24, 21, 3));
    let params = [
        0.6571685663758712,
        1.7126368016357188e-07,
        14.567546579457039,
    ]; // r.params
    let bse = [
        0.24344793731201367,
        5.0254629945731185e-08,
        2.6135120114341706,
    ]; // r.bse
    let tvals = [2.699421377859591, 3.407918441515052, 5.573935193610633]; // r.tvalues
    let pvals = [
        0.013427096967608852,
        0.0026483588095847286,
        1.566848758227881e-05,
    ];
    // r.conf_int(0.05)
    let ci = [
        (0.15089086547141128, 1.1634462672803312),
        (6.675345596676308e-08, 2.7577390436038066e-07),
        (9.132450817116453, 20.002642341797625),
    ];
    for (j, c) in r.coefficients.iter().enumerate() {
        close(c.estimate, params[j], REL_OLS, &format!("β{j}"));
        close(c.se, bse[j], REL_OLS, &format!("se{j}"));
        close_opt(c.stat, tvals[j], REL_OLS, &format!("t{j}"));
        close_opt(c.p, pvals[j], REL_OLS, &format!("p{j}")); // r.pvalues
        close_opt(c.ci_low, ci[j].0, REL_OLS, &format!("ci_low{j}"));
        close_opt(c.ci_high, ci[j].1, REL_OLS, &format!("ci_high{j}"));
    }
    // r.rsquared, r.rsquared_adj, sqrt(r.scale)
    close_opt(r.r_squared, 0.6405038160161947, REL_OLS, "R²");
    close_opt(r.adj_r_squared, 0.6062660842082132, REL_OLS, "adj R²");
    close(r.sigma, 0.3578003893236585, REL_OLS, "σ");
    // r.cov_params()[0, 1], [1, 2]
    close(r.cov[0][1], -1.0112390436395024e-08, REL_OLS, "cov01");
    close(r.cov[1][2], 2.176193255220907e-08, REL_OLS, "cov12");
    // r.conf_int(0.10) for the M coefficient
    let r90 = ols(&Y, &[&LOAD, &M], 0.90).unwrap();
    close_opt(
        r90.coefficients[2].ci_low,
        10.070364334368094,
        REL_OLS,
        "ci90",
    );
    // simple regression = scipy.stats.linregress(M, Y): slope 13.091804118558072,
    // intercept 1.3429203447335292, stderr 3.1381220112076496, rvalue² = 0.4416868805622307
    let s = ols(&Y, &[&M], 0.95).unwrap();
    close(
        s.coefficients[1].estimate,
        13.091804118558072,
        REL_OLS,
        "slope",
    );
    close(
        s.coefficients[0].estimate,
        1.3429203447335292,
        REL_OLS,
        "intercept",
    );
    close(
        s.coefficients[1].se,
        3.1381220112076496,
        REL_OLS,
        "slope se",
    );
    close_opt(s.r_squared, 0.4416868805622307, REL_OLS, "r²");
}

#[test]
fn ols_is_unit_invariant_and_drops_incomplete_rows() {
    // load in MPa instead of Pa: the slope scales by 1e6, everything else is unchanged
    let mpa: Vec<f64> = LOAD.iter().map(|l| l / 1e6).collect();
    let a = ols(&Y, &[&LOAD, &M], 0.95).unwrap();
    let b = ols(&Y, &[&mpa, &M], 0.95).unwrap();
    close(
        b.coefficients[1].estimate,
        a.coefficients[1].estimate * 1e6,
        1e-12,
        "slope",
    );
    close_opt(
        b.coefficients[1].p,
        a.coefficients[1].p.unwrap(),
        1e-10,
        "p",
    );
    // a row with a missing value is dropped, not counted
    let mut y = Y.to_vec();
    y.push(f64::NAN);
    let (mut l, mut m) = (LOAD.to_vec(), M.to_vec());
    l.push(3e6);
    m.push(0.05);
    let c = ols(&y, &[&l, &m], 0.95).unwrap();
    assert_eq!(c.n, 24);
    close(
        c.coefficients[2].estimate,
        14.567546579457039,
        REL_OLS,
        "β2 with a NaN row",
    );
}

#[test]
fn ols_refuses_what_it_cannot_fit() {
    // a third column 2M + 1 is collinear with M and the intercept:
    // numpy.linalg.matrix_rank(add_constant([LOAD, M, 2M+1])) = 3 < 4
    let m2: Vec<f64> = M.iter().map(|m| 2.0 * m + 1.0).collect();
    assert_eq!(
        ols(&Y, &[&LOAD, &M, &m2], 0.95),
        Err(FitError::RankDeficient { rank: 3, params: 4 })
    );
    // a constant predictor
    let c = [0.05; 24];
    assert!(matches!(
        ols(&Y, &[&c], 0.95),
        Err(FitError::RankDeficient { .. })
    ));
    // n = k leaves no residual df
    assert_eq!(
        ols(&Y[..3], &[&LOAD[..3], &M[..3]], 0.95),
        Err(FitError::TooFewPoints {
            n: 3,
            params: 3,
            needed: 4
        })
    );
    assert!(matches!(
        ols(&Y, &[&LOAD[..5]], 0.95),
        Err(FitError::LengthMismatch { index: 0, .. })
    ));
    assert!(ols(&[], &[], 0.95).is_err());
    // a perfect fit: se = 0, no t or p, no NaN
    let x = [1.0, 2.0, 3.0, 4.0];
    let y: Vec<f64> = x.iter().map(|v| 2.0 + 3.0 * v).collect();
    let p = ols(&y, &[&x], 0.95).unwrap();
    close(p.coefficients[1].estimate, 3.0, 1e-12, "exact slope");
    assert!(p.coefficients[1].se < 1e-12 && p.coefficients[1].stat.is_none_or(f64::is_finite));
    // an invalid level leaves CIs out
    assert_eq!(ols(&Y, &[&M], 1.5).unwrap().coefficients[1].ci_low, None);
    // values near the f64 range: an error, never NaN
    let huge = [1e308, -1e308, 1e308, -1e308, 1e308];
    assert_eq!(ols(&Y[..5], &[&huge], 0.95), Err(FitError::NonFinite));
    assert_eq!(
        logistic(&bits("00101"), &[&huge], 0.95),
        Err(FitError::NonFinite)
    );
    let xs = [1.0, 2.0, 3.0, 4.0, 5.0];
    if let Ok(f) = ols(&huge, &[&xs], 0.95) {
        assert!(
            f.coefficients
                .iter()
                .all(|c| c.estimate.is_finite() && c.se.is_finite())
        );
    }
}

// ---------------------------------------------------------------- logistic

/// 36 runs: 9 loads (MPa) × 4 seeds; branched drawn from logit = −12 + 4.8·load with
/// numpy.random.default_rng(11) — one 1 at 2.25 and a 0 at 2.75 overlap.
fn loads() -> Vec<f64> {
    (0..36).map(|i| 1.5 + 0.25 * (i / 4) as f64).collect()
}
fn bits(s: &str) -> Vec<bool> {
    s.bytes().map(|b| b == b'1').collect()
}
const Y1: &str = "000000000000001000000111111111111111";
const REL_LOGIT: f64 = 1e-9;

#[test]
fn logistic_matches_statsmodels() {
    // r = sm.Logit(Y1, sm.add_constant(loads)).fit(method='newton', tol=1e-14)
    let Ok(Logistic::Fit(f)) = logistic(&bits(Y1), &[&loads()], 0.95) else {
        panic!("expected a fit");
    };
    assert_eq!((f.n, f.n_ones), (36, 16));
    let params = [-19.856700638718085, 7.56431201865562]; // r.params
    let bse = [7.59604252809913, 2.8822457919439253]; // r.bse
    let pvals = [0.008946678219873265, 0.008678885307534223]; // r.pvalues
    let ci = [
        (-34.74467041882696, -4.968730858609208),
        (1.9152140718534012, 13.213409965457839),
    ]; // r.conf_int(0.05)
    for j in 0..2 {
        let c = &f.coefficients[j];
        close(c.estimate, params[j], REL_LOGIT, &format!("β{j}"));
        close(c.se, bse[j], REL_LOGIT, &format!("se{j}"));
        close_opt(c.p, pvals[j], REL_LOGIT, &format!("p{j}"));
        close_opt(c.ci_low, ci[j].0, REL_LOGIT, &format!("ci_low{j}"));
        close_opt(c.ci_high, ci[j].1, REL_LOGIT, &format!("ci_high{j}"));
    }
    close(f.cov[0][1], -21.80362625057971, REL_LOGIT, "cov01"); // r.cov_params()
    close(f.log_likelihood, -6.945475685058385, 1e-10, "llf"); // r.llf
    // delta method on r.cov_params(): x = (logit p − b0)/b1, g = −(1, x)/b1,
    // se = sqrt(g @ cov @ g), CI x ± norm.ppf(0.975)·se
    let t = f.threshold(0.5, &[]).unwrap();
    close(t.x, 2.625050446061207, REL_LOGIT, "x50");
    close(t.se, 0.09097751068916946, REL_LOGIT, "se x50");
    close_opt(t.ci_low, 2.446737801707327, REL_LOGIT, "x50 low");
    close_opt(t.ci_high, 2.803363090415087, REL_LOGIT, "x50 high");
    let t9 = f.threshold(0.9, &[]).unwrap();
    close(t9.x, 2.9155229400457587, REL_LOGIT, "x90");
    close(t9.se, 0.14339803037067037, REL_LOGIT, "se x90");
    close_opt(t9.ci_low, 2.634467965065264, REL_LOGIT, "x90 low");
    // the fitted curve passes through p at x_p
    close_opt(f.probability(&[t9.x]), 0.9, 1e-12, "P(x90)");
    assert_eq!(f.threshold(1.0, &[]), None);
    assert_eq!(f.threshold(0.5, &[1.0]), None);
}

#[test]
fn logistic_threshold_scales_with_the_units() {
    // the same data with the load in Pa: x_p and its CI scale by 1e6 exactly
    let pa: Vec<f64> = loads().iter().map(|l| l * 1e6).collect();
    let Ok(Logistic::Fit(f)) = logistic(&bits(Y1), &[&pa], 0.95) else {
        panic!("expected a fit");
    };
    let t = f.threshold(0.5, &[]).unwrap();
    close(t.x, 2.625050446061207e6, REL_LOGIT, "x50 in Pa");
    close(t.se, 0.09097751068916946e6, REL_LOGIT, "se in Pa");
}

/// 81 runs: 9 loads × 3 M × 3 seeds, logit = −12 + 4.8·load − 30·M, rng(5).
const Y2: &str =
    "000011111000000011000001111001010111000000111000101011000000011000000111000000011";

#[test]
fn logistic_two_predictors_matches_statsmodels() {
    let l2: Vec<f64> = (0..81).map(|i| 1.5 + 0.25 * (i % 9) as f64).collect();
    let m2: Vec<f64> = (0..81).map(|i| [0.025, 0.05, 0.1][i / 27]).collect();
    // r2 = sm.Logit(Y2, sm.add_constant(np.column_stack([L2, M2])))
    //        .fit(method='newton', tol=1e-14)
    let Ok(Logistic::Fit(f)) = logistic(&bits(Y2), &[&l2, &m2], 0.95) else {
        panic!("expected a fit");
    };
    let params = [-11.76432928202733, 4.710686743713361, -24.168991455626347];
    let bse = [2.72758046862312, 1.0439307764178907, 12.756206607980927];
    for j in 0..3 {
        close(
            f.coefficients[j].estimate,
            params[j],
            REL_LOGIT,
            &format!("β{j}"),
        );
        close(f.coefficients[j].se, bse[j], REL_LOGIT, &format!("se{j}"));
    }
    close(f.cov[1][2], -5.03577153752198, REL_LOGIT, "cov12");
    close(f.log_likelihood, -23.9997963658927, 1e-10, "llf");
    // threshold load at M = 0.05: g = −(1, x, M)/b1 on r2.cov_params()
    let t = f.threshold(0.5, &[0.05]).unwrap();
    close(t.x, 2.7539039551125843, REL_LOGIT, "x50 at M=0.05");
    close(t.se, 0.08031932734601696, REL_LOGIT, "se at M=0.05");
    close_opt(t.ci_high, 2.9113269439732608, REL_LOGIT, "high at M=0.05");
    // at M = 0.1 and 90 % (norm.ppf(0.95)): (3.0104375856695413, se 0.1316904457367066,
    // 2.7938260783646633, 3.2270490929744193)
    let Ok(Logistic::Fit(f90)) = logistic(&bits(Y2), &[&l2, &m2], 0.90) else {
        panic!("expected a fit");
    };
    let t = f90.threshold(0.5, &[0.1]).unwrap();
    close(t.x, 3.0104375856695413, REL_LOGIT, "x50 at M=0.1");
    close_opt(t.ci_low, 2.7938260783646633, REL_LOGIT, "low 90 %");
    close_opt(t.ci_high, 3.2270490929744193, REL_LOGIT, "high 90 %");
}

/// A design study's threshold fit (`pdstudy collect` of 10⁶ synthetic records): 2.5·10⁵
/// runs at 2 500 loads in [1, 6] MPa, 100 seeds each, P(branched) = σ((load − 3.5 MPa)/0.2 MPa).
/// The fit must converge (it did not: round-off noise in ℓ and its gradient, summed over
/// 2.5·10⁵ terms, kept the Newton decrement at 8·10⁻¹⁴, far above the old stop at
/// 10⁻²⁴·|ℓ|), in Newton's few steps, and recover the true slope 1/(0.2 MPa) and the true
/// x₅₀ = 3.5 MPa within 4 of its standard errors (a 6·10⁻⁵ chance of a false alarm for a
/// correct fit; the data are fixed by the seed).
#[test]
fn a_large_design_fit_converges_to_the_truth() {
    use rand_chacha::ChaCha8Rng;
    use rand_chacha::rand_core::{Rng, SeedableRng};
    let mut r = ChaCha8Rng::seed_from_u64(1);
    let mut u = || (r.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    let loads: Vec<f64> = (0..2500).map(|_| 1e6 + 5e6 * u()).collect();
    let x: Vec<f64> = (0..250_000).map(|i| loads[i / 100]).collect();
    let y: Vec<bool> = x
        .iter()
        .map(|&l| u() < 1.0 / (1.0 + (-(l - 3.5e6) / 2e5).exp()))
        .collect();
    let Ok(Logistic::Fit(f)) = logistic(&y, &[&x], 0.95) else {
        panic!("no fit")
    };
    assert!(f.iterations <= 20, "{} Newton iterations", f.iterations);
    let b1 = &f.coefficients[1];
    assert!(
        (b1.estimate - 5e-6).abs() < 4.0 * b1.se,
        "slope {:e} ± {:e}, true 5e-6",
        b1.estimate,
        b1.se
    );
    let t = f.threshold(0.5, &[]).unwrap();
    assert!(
        (t.x - 3.5e6).abs() < 4.0 * t.se,
        "x50 {:e} ± {:e}",
        t.x,
        t.se
    );
}

fn separated(y: &[bool], xs: &[&[f64]]) -> Separation {
    match logistic(y, xs, 0.95) {
        Ok(Logistic::Separated(s)) => s,
        other => panic!("expected separation, got {other:?}"),
    }
}

/// statsmodels warns "Perfect separation or prediction detected" on these and then
/// reports a non-converged fit with huge coefficients; we report the separation instead.
#[test]
fn separation_is_detected_with_its_bracket() {
    // deterministic in the load (M = 0): complete separation between 2.5 and 3 MPa
    let x = [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0];
    let s = separated(&bits("0000111"), &[&x]);
    assert_eq!(s.kind, SeparationKind::Complete);
    assert_eq!(
        (s.highest_0, s.lowest_1, s.n, s.n_ones),
        (Some(2.5), Some(3.0), 7, 3)
    );
    // both outcomes at 2.5 MPa and nowhere else mixed: quasi-complete, bracket of width 0
    let x = [1.0, 2.0, 2.5, 2.5, 3.0, 4.0];
    let s = separated(&bits("000111"), &[&x]);
    assert_eq!(s.kind, SeparationKind::QuasiComplete);
    assert_eq!((s.highest_0, s.lowest_1), (Some(2.5), Some(2.5)));
    // decreasing: outcome 1 at low x — still separated, the bracket shows it reversed
    let s = separated(&bits("1100"), &[&[1.0, 2.0, 3.0, 4.0]]);
    assert_eq!((s.highest_0, s.lowest_1), (Some(4.0), Some(1.0)));
    // every run branched: no MLE, only a lower end
    let s = separated(&bits("1111"), &[&[1.0, 2.0, 3.0, 4.0]]);
    assert_eq!((s.highest_0, s.lowest_1), (None, Some(1.0)));

    // two predictors, separated by x1 + x2 = 5 while both marginals overlap
    let x1 = [1.0, 2.0, 3.0, 4.0, 0.5, 3.0, 4.0, 2.0, 1.0, 5.0];
    let x2 = [3.0, 2.0, 1.0, 0.5, 4.0, 3.0, 2.0, 4.0, 5.0, 1.0];
    let y = bits("0000011111");
    assert_eq!(separated(&y, &[&x1, &x2]).kind, SeparationKind::Complete);
    // add alternating outcomes 1, 0, 1, 0 on the line x1 + x2 = 5: no line splits them,
    // so the separation is quasi-complete
    let mut x1q = x1.to_vec();
    let mut x2q = x2.to_vec();
    x1q.extend([2.0, 2.5, 3.0, 3.5]);
    x2q.extend([3.0, 2.5, 2.0, 1.5]);
    let mut yq = y.clone();
    yq.extend(bits("1010"));
    assert_eq!(
        separated(&yq, &[&x1q, &x2q]).kind,
        SeparationKind::QuasiComplete
    );
    // one more 0 beyond the line on the 1 side (at (4, 4)) breaks the separation: an MLE
    x1q.push(4.0);
    x2q.push(4.0);
    yq.push(false);
    assert!(matches!(
        logistic(&yq, &[&x1q, &x2q], 0.95),
        Ok(Logistic::Fit(_))
    ));
}

#[test]
fn logistic_refuses_what_it_cannot_fit() {
    let x = loads();
    let c = vec![1.0; 36];
    assert!(matches!(
        logistic(&bits(Y1), &[&x, &c], 0.95),
        Err(FitError::RankDeficient { .. })
    ));
    assert!(matches!(
        logistic(&bits(Y1), &[&x[..10]], 0.95),
        Err(FitError::LengthMismatch { .. })
    ));
    assert!(matches!(
        logistic(&[true], &[&[1.0]], 0.95),
        Err(FitError::TooFewPoints { .. })
    ));
    // non-finite predictors drop their rows
    let mut xn = x.clone();
    xn[0] = f64::NAN;
    let Ok(Logistic::Fit(f)) = logistic(&bits(Y1), &[&xn], 0.95) else {
        panic!("expected a fit");
    };
    assert_eq!(f.n, 35);
    // no predictor: the intercept alone is logit(ȳ) = ln(16/20)
    let Ok(Logistic::Fit(f0)) = logistic(&bits(Y1), &[], 0.95) else {
        panic!("expected a fit");
    };
    close(
        f0.coefficients[0].estimate,
        (16.0f64 / 20.0).ln(),
        1e-12,
        "β0 alone",
    );
    assert_eq!(f0.threshold(0.5, &[]), None);
}
