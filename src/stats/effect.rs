//! Standardised effect size: Hedges' g.

use super::describe::mean_var;
use super::dist::finite;
use statrs::function::gamma::ln_gamma;

/// Cohen's d and Hedges' g of b against a (sign: positive when mean_b > mean_a).
#[derive(Debug, Clone, PartialEq)]
pub struct HedgesG {
    /// Finite values in a.
    pub n_a: usize,
    /// Finite values in b.
    pub n_b: usize,
    /// Pooled SD √(((n_a−1)s_a² + (n_b−1)s_b²)/(n_a+n_b−2)).
    pub pooled_sd: Option<f64>,
    /// Cohen's d = (mean_b − mean_a)/pooled_sd.
    pub d: Option<f64>,
    /// Small-sample correction J(ν) = Γ(ν/2)/(√(ν/2)·Γ((ν−1)/2)), ν = n_a + n_b − 2.
    pub j: Option<f64>,
    /// Hedges' g = J·d.
    pub g: Option<f64>,
}

/// Exact bias correction J(ν) = Γ(ν/2)/(√(ν/2)·Γ((ν−1)/2)) for ν ≥ 2 (Hedges 1981).
/// The common approximation 1 − 3/(4ν − 1) = 1 − 3/(4(n_a+n_b) − 9) is 1.3 % high at
/// ν = 2, 0.04 % at ν = 10 and < 1e-4 relative from ν = 20 on.
pub fn hedges_j(df: f64) -> Option<f64> {
    if !(df.is_finite() && df >= 2.0) {
        return None;
    }
    finite((ln_gamma(df / 2.0) - ln_gamma((df - 1.0) / 2.0)).exp() / (df / 2.0).sqrt())
}

/// Hedges' g of b against a, with the exact gamma-function correction [`hedges_j`].
///
/// Non-finite values are ignored. d needs n_a, n_b ≥ 1, n_a + n_b ≥ 3 and a positive
/// pooled SD; j and g also need n_a + n_b ≥ 4 (ν ≥ 2; J(1) = 0). Otherwise `None`; zero
/// pooled variance gives `None` even when the means differ (d would be ±∞).
pub fn hedges_g(a: &[f64], b: &[f64]) -> HedgesG {
    let a: Vec<f64> = a.iter().copied().filter(|x| x.is_finite()).collect();
    let b: Vec<f64> = b.iter().copied().filter(|x| x.is_finite()).collect();
    let (na, nb) = (a.len(), b.len());
    let mut out = HedgesG {
        n_a: na,
        n_b: nb,
        pooled_sd: None,
        d: None,
        j: None,
        g: None,
    };
    if na == 0 || nb == 0 || na + nb < 3 {
        return out;
    }
    let (Some(ma), Some(mb)) = (mean_var(&a).0, mean_var(&b).0) else {
        return out;
    };
    // A group of one contributes no variance (0 × undefined = 0).
    let ss = |xs: &[f64]| match mean_var(xs).1 {
        Some(v) => v * (xs.len() as f64 - 1.0),
        None => 0.0,
    };
    let df = (na + nb - 2) as f64;
    let pooled = finite(((ss(&a) + ss(&b)) / df).sqrt());
    out.pooled_sd = pooled;
    let Some(sp) = pooled.filter(|&s| s > 0.0) else {
        return out;
    };
    out.d = finite((mb - ma) / sp);
    out.j = hedges_j(df);
    out.g = match (out.d, out.j) {
        (Some(d), Some(j)) => finite(d * j),
        _ => None,
    };
    out
}
