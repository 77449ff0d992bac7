//! Ordinary least squares of a metric on design parameters, with an intercept (SPEC §5
//! revision 2, issue 17 item 3): coefficients with standard errors, t-based CIs and
//! p-values, R², residual df — as statsmodels' `OLS(y, add_constant(X)).fit()`.
//!
//! Solved by a Householder QR of the standardised design ([`super::design_matrix`]),
//! never by the normal equations (which square the condition number).

use nalgebra::{DMatrix, DVector};

use super::design_matrix::{FitError, build};
use super::dist::{finite, t_critical, t_two_sided_p};

/// One fitted coefficient.
#[derive(Debug, Clone, PartialEq)]
pub struct Coefficient {
    /// Estimate in the units of the response per unit of the predictor.
    pub estimate: f64,
    /// Standard error.
    pub se: f64,
    /// Lower end of the CI at the fit's level.
    pub ci_low: Option<f64>,
    /// Upper end of the CI.
    pub ci_high: Option<f64>,
    /// estimate/se (t for OLS, z for the logistic fit; `None` when se = 0).
    pub stat: Option<f64>,
    /// Two-sided p-value of `stat` (`None` when se = 0).
    pub p: Option<f64>,
}

/// An OLS fit y = β₀ + Σ β_j x_j + ε.
#[derive(Debug, Clone, PartialEq)]
pub struct Ols {
    /// Observations used (y and every predictor finite).
    pub n: usize,
    /// Intercept first, then one per predictor in the order given.
    pub coefficients: Vec<Coefficient>,
    /// Covariance matrix of the coefficients (row-major, k × k), σ̂²(XᵀX)⁻¹.
    pub cov: Vec<Vec<f64>>,
    /// Residual degrees of freedom n − k.
    pub df_resid: usize,
    /// Residual standard error σ̂ = √(RSS/df).
    pub sigma: f64,
    /// R² = 1 − RSS/TSS (`None` when y is constant).
    pub r_squared: Option<f64>,
    /// Adjusted R² = 1 − (1 − R²)(n − 1)/df (`None` when y is constant).
    pub adj_r_squared: Option<f64>,
    /// Confidence level of the coefficient intervals.
    pub level: f64,
}

/// Least-squares fit of `y` on the `predictors` (one slice per design parameter, each with
/// one value per observation) plus an intercept, with CIs at `level`.
///
/// Observations with a non-finite response or predictor are dropped. Errors: a predictor
/// of the wrong length, fewer than k + 1 complete observations (k coefficients; at least
/// one residual df is needed for standard errors), or a rank-deficient design (a constant
/// predictor, or collinear ones). An invalid level leaves the CIs `None`. A perfect fit
/// gives se = 0 and `None` for t and p.
pub fn ols(y: &[f64], predictors: &[&[f64]], level: f64) -> Result<Ols, FitError> {
    let design = build(y.len(), predictors, |i| y[i].is_finite(), 1)?;
    let (n, k) = (design.n(), design.k());
    let yv = DVector::from_iterator(n, design.rows.iter().map(|&i| y[i]));
    let qr = design.z.clone().qr();
    let (q, r) = (qr.q(), qr.r());
    let qty = q.transpose() * &yv;
    let gamma = r
        .solve_upper_triangular(&qty)
        .ok_or(FitError::RankDeficient {
            rank: k - 1,
            params: k,
        })?;
    let r_inv =
        r.solve_upper_triangular(&DMatrix::identity(k, k))
            .ok_or(FitError::RankDeficient {
                rank: k - 1,
                params: k,
            })?;
    let resid = &yv - &design.z * &gamma;
    let rss = resid.norm_squared();
    let df = n - k;
    let sigma2 = rss / df as f64;
    let cov_g = (&r_inv * r_inv.transpose()) * sigma2;
    let beta = design.to_original(&gamma);
    let cov = design.cov_to_original(&cov_g);
    if !(beta.iter().chain(cov.iter()).all(|v| v.is_finite()) && sigma2.is_finite()) {
        return Err(FitError::NonFinite);
    }

    let mean_y = yv.mean();
    let tss: f64 = yv.iter().map(|v| (v - mean_y).powi(2)).sum();
    let (r_squared, adj_r_squared) = if tss > 0.0 {
        let r2 = 1.0 - rss / tss;
        (
            finite(r2),
            finite(1.0 - (1.0 - r2) * (n as f64 - 1.0) / df as f64),
        )
    } else {
        (None, None)
    };
    let tcrit = t_critical(level, df as f64);
    let coefficients = (0..k)
        .map(|j| {
            let se = cov[(j, j)].max(0.0).sqrt();
            coefficient(beta[j], se, tcrit, |s| t_two_sided_p(s, df as f64))
        })
        .collect();
    Ok(Ols {
        n,
        coefficients,
        cov: rows_of(&cov),
        df_resid: df,
        sigma: sigma2.sqrt(),
        r_squared,
        adj_r_squared,
        level,
    })
}

/// A coefficient from its estimate and se, with the interval estimate ± crit·se and the
/// two-sided p of estimate/se.
pub(crate) fn coefficient(
    estimate: f64,
    se: f64,
    crit: Option<f64>,
    p_of: impl Fn(f64) -> Option<f64>,
) -> Coefficient {
    let h = crit.and_then(|c| finite(c * se));
    let stat = if se > 0.0 {
        finite(estimate / se)
    } else {
        None
    };
    Coefficient {
        estimate,
        se,
        ci_low: h.and_then(|h| finite(estimate - h)),
        ci_high: h.and_then(|h| finite(estimate + h)),
        stat,
        p: stat.and_then(p_of),
    }
}

/// A square matrix as rows.
pub(crate) fn rows_of(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}
