//! The family stencil: every lattice offset within δ = m·Δx, with its partial-volume factor.
//!
//! On a uniform lattice every interior point has the same family, so the family is a list of
//! offsets (a, b) rather than a neighbour list per point. Only half of the offsets are kept
//! (b > 0, or b = 0 and a > 0): each unordered pair is then visited once, from its lower-left
//! end, and its force applied to both ends (Newton's third law, SPEC §9).

use crate::model::ModelError;

/// One half-stencil offset: the pair (i, j) – (i + a, j + b).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Offset {
    /// Offset in x, cells.
    pub a: i32,
    /// Offset in y, cells (≥ 0 in the half stencil).
    pub b: i32,
    /// |ξ|, m.
    pub length: f64,
    /// v_c of eq 17.
    pub volume_factor: f64,
}

#[derive(Debug, Clone, PartialEq)]
/// The family stencil of a horizon δ = mΔx: every offset within δ with its volume factor.
pub struct Horizon {
    /// m = δ/Δx.
    pub factor: f64,
    /// δ, m.
    pub delta: f64,
    /// ⌈m⌉: the largest |a| or |b| of any offset, and the ghost frame the lattice needs.
    pub radius: usize,
    /// Half stencil, ordered by b then a.
    pub half: Vec<Offset>,
}

/// Largest supported horizon factor (the heterogeneity draws index offsets up to this).
pub const MAX_FACTOR: f64 = 60.0;

impl Horizon {
    /// The stencil of m = `factor` at spacing `dx` (m ≥ 1, at most `MAX_FACTOR`).
    pub fn new(factor: f64, dx: f64) -> Result<Horizon, ModelError> {
        if !(factor.is_finite() && (1.0..=MAX_FACTOR).contains(&factor)) {
            return Err(ModelError::invalid(
                "scene.horizon_factor",
                format!("must lie in [1, {MAX_FACTOR}], got {factor}"),
            ));
        }
        let delta = factor * dx;
        let radius = factor.floor() as usize;
        // Work in lattice units so that ξ = δ exactly (m = 6: offset (6, 0)) is decided by
        // integer arithmetic, not by rounding of m·Δx.
        let m2 = factor * factor * (1.0 + 1e-12);
        let mut half = Vec::new();
        let r = radius as i32;
        for b in 0..=r {
            for a in -r..=r {
                if b == 0 && a <= 0 {
                    continue;
                }
                let d2 = (a * a + b * b) as f64;
                if d2 > m2 {
                    continue;
                }
                let xi = d2.sqrt(); // in units of Δx
                half.push(Offset {
                    a,
                    b,
                    length: xi * dx,
                    volume_factor: volume_factor(xi, factor),
                });
            }
        }
        Ok(Horizon {
            factor,
            delta,
            radius,
            half,
        })
    }

    /// Number of neighbours of an interior point (the full stencil).
    pub fn family_size(&self) -> usize {
        2 * self.half.len()
    }
}

/// Partial-volume factor of eq 16–17, with ξ and m in units of Δx (r_j = Δx/2).
pub fn volume_factor(xi: f64, m: f64) -> f64 {
    if xi <= m - 0.5 {
        1.0
    } else {
        (m + 0.5 - xi).clamp(0.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // SPEC §9: 112 bonds per interior point at m = 6 (Gauss circle count N(6) = 113).
    #[test]
    fn family_sizes() {
        assert_eq!(Horizon::new(6.0, 1.0).unwrap().family_size(), 112);
        assert_eq!(Horizon::new(3.0, 1.0).unwrap().family_size(), 28);
        assert_eq!(Horizon::new(1.0, 1.0).unwrap().family_size(), 4);
        assert!(Horizon::new(0.5, 1.0).is_err());
    }

    // eq 17: v_c = 1 inside δ − Δx/2, linear down to 1/2 at ξ = δ.
    #[test]
    fn volume_factors() {
        assert_eq!(volume_factor(5.5, 6.0), 1.0);
        assert!((volume_factor(6.0, 6.0) - 0.5).abs() < 1e-15);
        assert!((volume_factor(5.75, 6.0) - 0.75).abs() < 1e-15);
    }
}
