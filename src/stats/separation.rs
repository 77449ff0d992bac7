//! Complete and quasi-complete separation of a binary outcome by a linear predictor, where
//! no logistic maximum-likelihood estimate exists (Albert & Anderson 1984).
//!
//! With s_i = +1 for an outcome 1 and −1 for 0 and z_i the design row (intercept first),
//! the data are separated when some γ ≠ 0 has s_i·z_iᵀγ ≥ 0 for every i (quasi-complete),
//! and completely separated when > 0 for every i. One predictor: decided exactly from the
//! order of the values (x separates when max x|0 ≤ min x|1 or max x|1 ≤ min x|0; strictly
//! = complete). Several: the linear programme of Konis (2007, the R package
//! `detectseparation`): maximise Σ_i s_i z_iᵀγ subject to s_i z_iᵀγ ≥ 0 and −1 ≤ γ_j ≤ 1
//! on the standardised design; a positive optimum means separation, and a second
//! programme (maximise τ subject to s_i z_iᵀγ ≥ τ) tells complete from quasi-complete.
//! Solved with `microlp` (pure Rust simplex); its answer is re-checked in f64.

use microlp::{ComparisonOp, OptimizationDirection, Problem};
use nalgebra::DMatrix;

/// Kind of separation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeparationKind {
    /// A hyperplane puts every 1 strictly on one side and every 0 strictly on the other
    /// (also: all outcomes equal).
    Complete,
    /// Separation with some observations of both outcomes on the hyperplane itself.
    QuasiComplete,
}

/// Relative feasibility slack when re-checking the programme's direction in f64 (the
/// solver's own tolerance is 1e-7 absolute on O(1) standardised rows).
const CHECK_TOL: f64 = 1e-7;

/// A separation objective above this (per observation, in standardised units) is not
/// solver round-off: a separating direction with |γ|∞ = 1 scores O(1) per observation.
const MIN_OBJECTIVE: f64 = 1e-6;

/// Separation of `outcome` (`true` = 1) by the rows of the standardised design `z`
/// (intercept first); `None` when an MLE exists (or the programme cannot decide, in which
/// case the Newton fit decides). `x1` is the first predictor in input units (used for the
/// exact one-predictor rule).
pub(crate) fn separation(
    outcome: &[bool],
    z: &DMatrix<f64>,
    x1: Option<&[f64]>,
) -> Option<SeparationKind> {
    let (n1, n0) = (
        outcome.iter().filter(|&&b| b).count(),
        outcome.iter().filter(|&&b| !b).count(),
    );
    if n1 == 0 || n0 == 0 {
        return Some(SeparationKind::Complete);
    }
    match (z.ncols(), x1) {
        (2, Some(x)) => one_predictor(outcome, x),
        _ => by_programme(outcome, z),
    }
}

/// Exact rule for one predictor.
fn one_predictor(outcome: &[bool], x: &[f64]) -> Option<SeparationKind> {
    let (mut max0, mut min0, mut max1, mut min1) = (
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
    );
    for (&y, &v) in outcome.iter().zip(x) {
        if y {
            max1 = max1.max(v);
            min1 = min1.min(v);
        } else {
            max0 = max0.max(v);
            min0 = min0.min(v);
        }
    }
    if max0 < min1 || max1 < min0 {
        Some(SeparationKind::Complete)
    } else if max0 == min1 || max1 == min0 {
        Some(SeparationKind::QuasiComplete)
    } else {
        None
    }
}

/// The rows s_i z_i with tiny standardised entries (round-off of a value at the mean)
/// set to 0, which keeps the programme's coefficients within microlp's advised 10⁶ range.
fn signed_rows(outcome: &[bool], z: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..z.nrows())
        .map(|i| {
            let s = if outcome[i] { 1.0 } else { -1.0 };
            (0..z.ncols())
                .map(|j| {
                    let v = s * z[(i, j)];
                    if v.abs() < 1e-9 { 0.0 } else { v }
                })
                .collect()
        })
        .collect()
}

/// The distinct rows, in first-seen order. A design study has many observations per design
/// point (10⁶ runs over 10⁴ points): a repeated row is the same constraint, and the simplex
/// works on the distinct ones (it slowed to a minute on 10⁶ rows).
fn distinct(rows: &[Vec<f64>]) -> Vec<&Vec<f64>> {
    let mut seen = std::collections::HashSet::new();
    rows.iter()
        .filter(|r| seen.insert(r.iter().map(|v| v.to_bits()).collect::<Vec<u64>>()))
        .collect()
}

fn by_programme(outcome: &[bool], z: &DMatrix<f64>) -> Option<SeparationKind> {
    let all = signed_rows(outcome, z);
    let rows = distinct(&all);
    let k = z.ncols();
    let n = all.len() as f64;
    // programme 1: maximise Σ_i s_i z_iᵀγ (over every observation), s_i z_iᵀγ ≥ 0, |γ_j| ≤ 1
    let sums: Vec<f64> = (0..k).map(|j| all.iter().map(|r| r[j]).sum()).collect();
    let mut lp = Problem::new(OptimizationDirection::Maximize);
    let vars: Vec<_> = sums.iter().map(|&c| lp.add_var(c, (-1.0, 1.0))).collect();
    for &r in &rows {
        let expr: Vec<_> = vars
            .iter()
            .zip(r)
            .filter(|(_, c)| **c != 0.0)
            .map(|(v, c)| (*v, *c))
            .collect();
        if !expr.is_empty() {
            lp.add_constraint(expr.as_slice(), ComparisonOp::Ge, 0.0);
        }
    }
    let sol = lp.solve().ok()?.into_solution().ok()?;
    let gamma: Vec<f64> = vars.iter().map(|v| sol.var_value(*v)).collect();
    let margin = |r: &[f64]| -> f64 { r.iter().zip(&gamma).map(|(a, b)| a * b).sum() };
    let total: f64 = sums.iter().zip(&gamma).map(|(a, b)| a * b).sum();
    let feasible = rows
        .iter()
        .all(|r| margin(r) >= -CHECK_TOL * (1.0 + r.iter().map(|v| v.abs()).sum::<f64>()));
    if !(feasible && total > MIN_OBJECTIVE * n) {
        return None;
    }
    // programme 2: maximise τ, s_i z_iᵀγ − τ ≥ 0, |γ_j| ≤ 1, 0 ≤ τ ≤ 1
    let mut lp = Problem::new(OptimizationDirection::Maximize);
    let vars: Vec<_> = (0..k).map(|_| lp.add_var(0.0, (-1.0, 1.0))).collect();
    let tau = lp.add_var(1.0, (0.0, 1.0));
    for &r in &rows {
        let mut expr: Vec<_> = vars
            .iter()
            .zip(r)
            .filter(|(_, c)| **c != 0.0)
            .map(|(v, c)| (*v, *c))
            .collect();
        expr.push((tau, -1.0));
        lp.add_constraint(expr.as_slice(), ComparisonOp::Ge, 0.0);
    }
    let complete = lp
        .solve()
        .ok()
        .and_then(|o| o.into_solution().ok())
        .is_some_and(|s| s.var_value(tau) > MIN_OBJECTIVE);
    Some(if complete {
        SeparationKind::Complete
    } else {
        SeparationKind::QuasiComplete
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::design_matrix::build;
    use rand_chacha::ChaCha8Rng;
    use rand_chacha::rand_core::{Rng, SeedableRng};

    /// The linear programme agrees with the exact one-predictor rule on 3000 small random
    /// data sets with ties (x ∈ {0..5}), a third of them separated at a random cut, a
    /// third quasi-separated (one mixed x at the cut), a third random.
    #[test]
    fn programme_agrees_with_the_exact_rule_in_one_dimension() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let (mut seen, mut counts) = (0, [0usize; 3]);
        for case in 0..3000 {
            let n = 3 + (rng.next_u32() % 10) as usize;
            let x: Vec<f64> = (0..n).map(|_| (rng.next_u32() % 6) as f64).collect();
            let cut = (rng.next_u32() % 6) as f64;
            let y: Vec<bool> = x
                .iter()
                .map(|&v| match case % 3 {
                    0 => v > cut,
                    1 if v == cut => rng.next_u32() % 2 == 0,
                    1 => v > cut,
                    _ => rng.next_u32() % 2 == 0,
                })
                .collect();
            if y.iter().all(|&b| b) || y.iter().all(|&b| !b) {
                continue;
            }
            let Ok(design) = build(n, &[&x], |_| true, 0) else {
                continue; // constant x
            };
            let exact = one_predictor(&y, &x);
            let lp = by_programme(&y, &design.z);
            assert_eq!(lp, exact, "x = {x:?}, y = {y:?}");
            seen += 1;
            counts[match exact {
                None => 0,
                Some(SeparationKind::Complete) => 1,
                Some(SeparationKind::QuasiComplete) => 2,
            }] += 1;
        }
        // every outcome is exercised
        assert!(seen > 2000 && counts.iter().all(|&c| c > 200), "{counts:?}");
    }
}
