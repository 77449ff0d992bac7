//! Logistic regression (binomial GLM, logit link) of a binary outcome such as `branched`
//! on design parameters, and the threshold at which P(outcome) = p (SPEC §5 revision 2,
//! issue 17 item 3).
//!
//! Fitted by Newton–Raphson (= IRLS for the canonical link) with step halving on the
//! standardised design ([`super::design_matrix`]), to full convergence; the covariance is
//! the inverse Fisher information (XᵀWX)⁻¹ at the MLE and the CIs are Wald intervals
//! β ± z·se — as statsmodels' `Logit(y, add_constant(X)).fit()` and its `conf_int()`.
//! Before fitting, separation is tested (module `separation`): then no MLE exists, and
//! [`Logistic::Separated`] carries the bracket of the threshold predictor instead.
//!
//! Threshold (first predictor x₁ at fixed values of the others):
//! x_p = (logit p − β₀ − Σ_{j≥2} β_j x_j)/β₁, with a **delta-method** CI x_p ± z·se,
//! se² = ∇ᵀ Σ ∇, ∇ = −(1, x_p, x₂, …)/β₁ — as R's `MASS::dose.p` (which gives the se).
//! The delta method is symmetric and leans on β₁ being well away from 0; a profile
//! likelihood interval is not computed.

use nalgebra::{DMatrix, DVector};

use super::design_matrix::{FitError, build};
use super::dist::{finite, normal_two_sided_p, z_critical};
use super::ols::{Coefficient, coefficient, rows_of};
use super::separation::{SeparationKind, separation};

/// Result of [`logistic`]: a fit, or separated data without an MLE.
#[derive(Debug, Clone, PartialEq)]
pub enum Logistic {
    /// The maximum-likelihood fit.
    Fit(LogitFit),
    /// Complete or quasi-complete separation: the likelihood has no maximum.
    Separated(Separation),
}

/// Separated data and the bracket of the threshold on the first predictor.
#[derive(Debug, Clone, PartialEq)]
pub struct Separation {
    /// Complete or quasi-complete.
    pub kind: SeparationKind,
    /// Observations used.
    pub n: usize,
    /// Observations with outcome 1.
    pub n_ones: usize,
    /// Highest first-predictor value whose outcome is 0 (`None` without zeros).
    pub highest_0: Option<f64>,
    /// Lowest first-predictor value whose outcome is 1 (`None` without ones).
    pub lowest_1: Option<f64>,
}

/// A logistic fit logit P(y = 1) = β₀ + Σ β_j x_j.
#[derive(Debug, Clone, PartialEq)]
pub struct LogitFit {
    /// Observations used.
    pub n: usize,
    /// Observations with outcome 1.
    pub n_ones: usize,
    /// Intercept first, then one per predictor; `stat` is the Wald z.
    pub coefficients: Vec<Coefficient>,
    /// Covariance of the coefficients (k × k rows), the inverse Fisher information.
    pub cov: Vec<Vec<f64>>,
    /// Maximised log-likelihood.
    pub log_likelihood: f64,
    /// Newton iterations used.
    pub iterations: usize,
    /// Confidence level of the Wald intervals (and of thresholds).
    pub level: f64,
}

/// Threshold x_p of the first predictor with its delta-method CI.
#[derive(Debug, Clone, PartialEq)]
pub struct Threshold {
    /// Probability p.
    pub p: f64,
    /// x_p.
    pub x: f64,
    /// Delta-method standard error.
    pub se: f64,
    /// x_p − z·se (`None` for an invalid level).
    pub ci_low: Option<f64>,
    /// x_p + z·se.
    pub ci_high: Option<f64>,
    /// Confidence level.
    pub level: f64,
}

/// Default probability of [`LogitFit::threshold`] callers: 50 %.
pub const DEFAULT_THRESHOLD_P: f64 = 0.5;

const MAX_ITER: usize = 200;

/// Logistic regression of `outcome` on the `predictors` (one slice per design parameter,
/// one value per observation) plus an intercept, with Wald CIs at `level`.
///
/// Observations with a non-finite predictor are dropped. Errors: a predictor of the wrong
/// length, fewer observations than coefficients, a rank-deficient design, or a Newton
/// iteration that does not converge. Separated data (including all outcomes equal) give
/// [`Logistic::Separated`], never huge coefficients.
pub fn logistic(outcome: &[bool], predictors: &[&[f64]], level: f64) -> Result<Logistic, FitError> {
    let design = build(outcome.len(), predictors, |_| true, 0)?;
    let y: Vec<bool> = design.rows.iter().map(|&i| outcome[i]).collect();
    let n_ones = y.iter().filter(|&&b| b).count();
    let x1: Option<Vec<f64>> = predictors
        .first()
        .map(|c| design.rows.iter().map(|&i| c[i]).collect());
    if let Some(kind) = separation(&y, &design.z, x1.as_deref()) {
        let (mut highest_0, mut lowest_1) = (None::<f64>, None::<f64>);
        if let Some(x) = &x1 {
            for (&b, &v) in y.iter().zip(x) {
                if b {
                    lowest_1 = Some(lowest_1.map_or(v, |m| m.min(v)));
                } else {
                    highest_0 = Some(highest_0.map_or(v, |m| m.max(v)));
                }
            }
        }
        return Ok(Logistic::Separated(Separation {
            kind,
            n: y.len(),
            n_ones,
            highest_0,
            lowest_1,
        }));
    }
    let (gamma, ll, iterations) = newton(&design.z, &y)?;
    let info = fisher(&design.z, &gamma);
    let cov_g = info
        .cholesky()
        .ok_or(FitError::NotConverged("logistic information matrix"))?
        .inverse();
    let beta = design.to_original(&gamma);
    let cov = design.cov_to_original(&cov_g);
    if !(beta.iter().chain(cov.iter()).all(|v| v.is_finite()) && ll.is_finite()) {
        return Err(FitError::NonFinite);
    }
    let zcrit = z_critical(level);
    let coefficients = (0..design.k())
        .map(|j| {
            coefficient(
                beta[j],
                cov[(j, j)].max(0.0).sqrt(),
                zcrit,
                normal_two_sided_p,
            )
        })
        .collect();
    Ok(Logistic::Fit(LogitFit {
        n: y.len(),
        n_ones,
        coefficients,
        cov: rows_of(&cov),
        log_likelihood: ll,
        iterations,
        level,
    }))
}

/// ln(1 + eᵗ) without overflow.
fn softplus(t: f64) -> f64 {
    t.max(0.0) + (-t.abs()).exp().ln_1p()
}

/// The logistic function 1/(1 + e⁻ᵗ) without overflow.
fn sigmoid(t: f64) -> f64 {
    if t >= 0.0 {
        1.0 / (1.0 + (-t).exp())
    } else {
        let e = t.exp();
        e / (1.0 + e)
    }
}

fn log_likelihood(z: &DMatrix<f64>, y: &[bool], g: &DVector<f64>) -> f64 {
    let eta = z * g;
    eta.iter()
        .zip(y)
        .map(|(&e, &b)| if b { e } else { 0.0 } - softplus(e))
        .sum()
}

/// Fisher information ZᵀWZ, W = π(1 − π).
fn fisher(z: &DMatrix<f64>, g: &DVector<f64>) -> DMatrix<f64> {
    let eta = z * g;
    let mut zw = z.clone();
    for (i, e) in eta.iter().enumerate() {
        let p = sigmoid(*e);
        let w = (p * (1.0 - p)).sqrt();
        zw.row_mut(i).scale_mut(w);
    }
    zw.tr_mul(&zw)
}

/// Newton–Raphson with step halving from γ = (logit ȳ, 0, …); returns γ, the
/// log-likelihood and the iterations.
fn newton(z: &DMatrix<f64>, y: &[bool]) -> Result<(DVector<f64>, f64, usize), FitError> {
    let k = z.ncols();
    let ybar = y.iter().filter(|&&b| b).count() as f64 / y.len() as f64;
    let mut g = DVector::<f64>::zeros(k);
    g[0] = (ybar / (1.0 - ybar)).ln();
    let mut ll = log_likelihood(z, y, &g);
    let mut previous = f64::INFINITY;
    for it in 1..=MAX_ITER {
        let eta = z * &g;
        let resid = DVector::from_iterator(
            y.len(),
            eta.iter()
                .zip(y)
                // y − π without cancellation: 1 − σ(η) = σ(−η)
                .map(|(&e, &b)| if b { sigmoid(-e) } else { -sigmoid(e) }),
        );
        let grad = z.tr_mul(&resid);
        let chol = fisher(z, &g)
            .cholesky()
            .ok_or(FitError::NotConverged("logistic Newton iteration"))?;
        let step = chol.solve(&grad);
        let decrement = grad.dot(&step); // Newton decrement λ², ≥ 0
        if !decrement.is_finite() {
            return Err(FitError::NotConverged("logistic Newton iteration"));
        }
        // Quadratic convergence: once λ² is at round-off level the MLE is reached. Near the
        // MLE λ² falls as its square each step; when it stops falling (by half) it is the
        // round-off floor of the gradient, a sum of n terms (8·10⁻¹⁴ at n = 2.5·10⁵, far
        // above 10⁻²⁴|ℓ|): the step is then ~10⁻⁷ of a standard error and the fit is done.
        if decrement <= 1e-24 * (1.0 + ll.abs()) || (decrement < 1e-8 && decrement > 0.5 * previous)
        {
            return Ok((g, ll, it));
        }
        previous = decrement;
        let mut t = 1.0;
        loop {
            let cand = &g + &step * t;
            let ll_c = log_likelihood(z, y, &cand);
            if ll_c >= ll - 1e-14 * ll.abs() {
                g = cand;
                ll = ll_c;
                break;
            }
            t *= 0.5;
            if t < 1e-12 {
                return Ok((g, ll, it)); // no ascent left: at the optimum to round-off
            }
        }
    }
    Err(FitError::NotConverged("logistic Newton iteration"))
}

impl LogitFit {
    /// Fitted P(y = 1) at predictor values `x` (one per predictor; `None` on a length
    /// mismatch or non-finite input).
    pub fn probability(&self, x: &[f64]) -> Option<f64> {
        if x.len() + 1 != self.coefficients.len() || !x.iter().all(|v| v.is_finite()) {
            return None;
        }
        let eta = self.coefficients[0].estimate
            + self.coefficients[1..]
                .iter()
                .zip(x)
                .map(|(c, v)| c.estimate * v)
                .sum::<f64>();
        finite(sigmoid(eta))
    }

    /// Threshold x_p of the first predictor where P(y = 1) = `p`, with the other
    /// predictors at `others` (one value each, in order), and its delta-method CI at the
    /// fit's level. `None` when there is no predictor, `p ∉ (0, 1)`, `others` has the
    /// wrong length or a non-finite value, or β₁ = 0.
    pub fn threshold(&self, p: f64, others: &[f64]) -> Option<Threshold> {
        let k = self.coefficients.len();
        if k < 2 || others.len() != k - 2 || !(p > 0.0 && p < 1.0) {
            return None;
        }
        if !others.iter().all(|v| v.is_finite()) {
            return None;
        }
        let b: Vec<f64> = self.coefficients.iter().map(|c| c.estimate).collect();
        if b[1] == 0.0 {
            return None;
        }
        let logit = (p / (1.0 - p)).ln();
        let rest: f64 = b[2..].iter().zip(others).map(|(c, v)| c * v).sum();
        let x = finite((logit - b[0] - rest) / b[1])?;
        // ∇ of x_p with respect to (β₀, β₁, β₂, …)
        let mut grad = vec![-1.0 / b[1], -x / b[1]];
        grad.extend(others.iter().map(|v| -v / b[1]));
        let mut var = 0.0;
        for (i, gi) in grad.iter().enumerate() {
            for (j, gj) in grad.iter().enumerate() {
                var += gi * self.cov[i][j] * gj;
            }
        }
        let se = finite(var.max(0.0).sqrt())?;
        let h = z_critical(self.level).and_then(|z| finite(z * se));
        Some(Threshold {
            p,
            x,
            se,
            ci_low: h.and_then(|h| finite(x - h)),
            ci_high: h.and_then(|h| finite(x + h)),
            level: self.level,
        })
    }
}
