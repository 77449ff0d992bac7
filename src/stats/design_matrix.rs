//! The design matrix of a regression on design parameters, shared by [`super::ols()`] and
//! [`super::logistic()`]: input checks, row cleaning, standardisation and the rank test.
//!
//! Predictors are standardised, z_j = (x_j − mean_j)/sd_j, beside an intercept column of
//! ones before any factorisation: design parameters differ by many orders of magnitude
//! (a load of 10⁶ Pa beside M = 0.05), and a column with a large mean and a small spread is
//! nearly parallel to the intercept. Coefficients and covariances are mapped back to the
//! original units exactly (β = A·γ, Cov β = A·Cov γ·Aᵀ). The rank test is numpy's
//! `matrix_rank` rule on the standardised matrix (σᵢ > σ_max·max(n, k)·ε), which makes
//! it independent of the units.

use nalgebra::{DMatrix, DVector};
use thiserror::Error;

/// Why a regression could not be fitted.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum FitError {
    /// A predictor column does not have one value per observation.
    #[error("predictor {index} has {got} values, expected {expected} (one per observation)")]
    LengthMismatch {
        /// Index of the predictor column.
        index: usize,
        /// Its length.
        got: usize,
        /// The number of observations.
        expected: usize,
    },
    /// Too few complete observations for the number of coefficients.
    #[error("{n} complete observations for {params} coefficients (need at least {needed})")]
    TooFewPoints {
        /// Complete (all finite) observations.
        n: usize,
        /// Coefficients, intercept included.
        params: usize,
        /// Observations needed.
        needed: usize,
    },
    /// The design matrix does not have full column rank (a constant or collinear predictor).
    #[error(
        "design matrix has rank {rank} < {params} coefficients (constant or collinear predictor)"
    )]
    RankDeficient {
        /// Numerical rank of the standardised design matrix.
        rank: usize,
        /// Coefficients, intercept included.
        params: usize,
    },
    /// The numerical method did not converge (not expected for a valid design).
    #[error("{0} did not converge")]
    NotConverged(&'static str),
    /// The fit overflowed (values near the f64 range).
    #[error("the fit is not finite (values too large)")]
    NonFinite,
}

/// A standardised design: the matrix Z = [1, z₁, …, z_p] and the map back to β.
#[derive(Debug, Clone)]
pub(crate) struct Design {
    /// Indices of the complete observations used, in input order.
    pub rows: Vec<usize>,
    /// Standardised n × (p + 1) matrix, intercept first.
    pub z: DMatrix<f64>,
    /// β = a·γ maps standardised coefficients γ to coefficients in the input units.
    pub a: DMatrix<f64>,
}

impl Design {
    /// Number of observations used.
    pub fn n(&self) -> usize {
        self.z.nrows()
    }

    /// Number of coefficients (intercept included).
    pub fn k(&self) -> usize {
        self.z.ncols()
    }

    /// Coefficients in input units from standardised ones.
    pub fn to_original(&self, gamma: &DVector<f64>) -> DVector<f64> {
        &self.a * gamma
    }

    /// Covariance in input units from the standardised one.
    pub fn cov_to_original(&self, cov: &DMatrix<f64>) -> DMatrix<f64> {
        &self.a * cov * self.a.transpose()
    }
}

/// Build the standardised design from `predictors` (each one value per observation) for
/// the observations where `keep(i)` holds and every predictor is finite. `min_extra` is
/// how many observations beyond the number of coefficients are required.
pub(crate) fn build(
    n_obs: usize,
    predictors: &[&[f64]],
    keep: impl Fn(usize) -> bool,
    min_extra: usize,
) -> Result<Design, FitError> {
    for (index, col) in predictors.iter().enumerate() {
        if col.len() != n_obs {
            return Err(FitError::LengthMismatch {
                index,
                got: col.len(),
                expected: n_obs,
            });
        }
    }
    let rows: Vec<usize> = (0..n_obs)
        .filter(|&i| keep(i) && predictors.iter().all(|c| c[i].is_finite()))
        .collect();
    let n = rows.len();
    let k = predictors.len() + 1;
    let needed = k + min_extra;
    if n < needed {
        return Err(FitError::TooFewPoints {
            n,
            params: k,
            needed,
        });
    }
    let mut z = DMatrix::<f64>::from_element(n, k, 1.0);
    let mut a = DMatrix::<f64>::identity(k, k);
    for (j, col) in predictors.iter().enumerate() {
        let xs: Vec<f64> = rows.iter().map(|&i| col[i]).collect();
        let (mean, var) = super::describe::mean_var(&xs);
        // n ≥ k + min_extra ≥ 2 here, so a missing mean or variance is an overflow
        let (Some(m), Some(v)) = (mean, var) else {
            return Err(FitError::NonFinite);
        };
        let s = v.sqrt();
        if !(s > 0.0 && s.is_finite()) {
            // a constant predictor is collinear with the intercept
            return Err(FitError::RankDeficient {
                rank: k - 1,
                params: k,
            });
        }
        for (r, x) in xs.iter().enumerate() {
            z[(r, j + 1)] = (x - m) / s;
        }
        // β_j = γ_j / s_j and β₀ = γ₀ − Σ γ_j m_j / s_j
        a[(j + 1, j + 1)] = 1.0 / s;
        a[(0, j + 1)] = -m / s;
    }
    let rank = rank(&z).ok_or(FitError::NotConverged("singular value decomposition"))?;
    if rank < k {
        return Err(FitError::RankDeficient { rank, params: k });
    }
    Ok(Design { rows, z, a })
}

/// Numerical rank of `z` (n ≥ k) by numpy's `matrix_rank` tolerance.
fn rank(z: &DMatrix<f64>) -> Option<usize> {
    let svd = z.clone().try_svd(false, false, f64::EPSILON, 10_000)?;
    let sv = &svd.singular_values;
    let max = sv.iter().copied().fold(0.0, f64::max);
    let tol = max * (z.nrows().max(z.ncols()) as f64) * f64::EPSILON;
    Some(sv.iter().filter(|&&s| s > tol).count())
}
