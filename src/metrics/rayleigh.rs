//! Elastic wave speeds and the Rayleigh speed of an isotropic solid in 2D.
//!
//! Plane stress: c_L = √(E / (ρ(1 − ν²))); plane strain: c_L = √(E(1 − ν) / (ρ(1 + ν)(1 − 2ν)));
//! both: c_S = √(E / (2ρ(1 + ν))). With ξ = (c_R / c_S)² and η = (c_S / c_L)², the Rayleigh
//! equation (2 − ξ)² = 4 √(1 − ξ) √(1 − ηξ) becomes, after squaring and dividing by the
//! trivial root ξ = 0, the cubic
//!
//! g(ξ) = ξ³ − 8ξ² + (24 − 16η)ξ − 16(1 − η) = 0.
//!
//! g(0) = −16(1 − η) < 0 and g(1) = 1 > 0, so the cubic has a root in (0, 1); it is unique
//! there for every admissible η, and since both sides of the unsquared equation are
//! non-negative on (0, 1) it is the Rayleigh root, not a spurious one. It is found by
//! bisection to machine precision. Classical check: ν = 1/4 in plane strain (η = 1/3) gives
//! ξ = 2 − 2/√3, c_R / c_S = 0.919402. Plane stress ν = 1/3 has the same η = (1 − ν)/2 = 1/3,
//! hence the same ratio.

/// Longitudinal, shear and Rayleigh wave speeds (m/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveSpeeds {
    /// Longitudinal (P) wave speed c_L.
    pub longitudinal: f64,
    /// Shear (S) wave speed c_S.
    pub shear: f64,
    /// Rayleigh surface-wave speed c_R.
    pub rayleigh: f64,
}

/// Wave speeds of a material with Young's modulus `youngs_modulus` (Pa), density `density`
/// (kg/m³) and Poisson's ratio `poisson_ratio`, in plane stress or plane strain. None for
/// non-finite or non-positive E or ρ, or ν outside (−1, 1/2) (plane stress admits ν = 1/2).
pub fn wave_speeds(
    youngs_modulus: f64,
    density: f64,
    poisson_ratio: f64,
    plane_stress: bool,
) -> Option<WaveSpeeds> {
    let (e, rho, nu) = (youngs_modulus, density, poisson_ratio);
    if !(e.is_finite() && rho.is_finite() && nu.is_finite()) || e <= 0.0 || rho <= 0.0 {
        return None;
    }
    let nu_ok = if plane_stress {
        nu > -1.0 && nu <= 0.5
    } else {
        nu > -1.0 && nu < 0.5
    };
    if !nu_ok {
        return None;
    }
    let c_l2 = if plane_stress {
        e / (rho * (1.0 - nu * nu))
    } else {
        e * (1.0 - nu) / (rho * (1.0 + nu) * (1.0 - 2.0 * nu))
    };
    let c_s2 = e / (2.0 * rho * (1.0 + nu));
    let (c_l, c_s) = (c_l2.sqrt(), c_s2.sqrt());
    let ratio = rayleigh_ratio(c_s2 / c_l2)?;
    let speeds = WaveSpeeds {
        longitudinal: c_l,
        shear: c_s,
        rayleigh: ratio * c_s,
    };
    (speeds.longitudinal.is_finite() && speeds.shear.is_finite() && speeds.rayleigh.is_finite())
        .then_some(speeds)
}

/// Rayleigh speed c_R (m/s); see [`wave_speeds`].
pub fn rayleigh_speed(
    youngs_modulus: f64,
    density: f64,
    poisson_ratio: f64,
    plane_stress: bool,
) -> Option<f64> {
    wave_speeds(youngs_modulus, density, poisson_ratio, plane_stress).map(|w| w.rayleigh)
}

/// c_R / c_S as a function of η = (c_S / c_L)² ∈ (0, 1), the root of the cubic of the module
/// documentation by bisection on (0, 1). None outside that range.
pub fn rayleigh_ratio(eta: f64) -> Option<f64> {
    if !(eta.is_finite() && eta > 0.0 && eta < 1.0) {
        return None;
    }
    let g = |x: f64| ((x - 8.0) * x + (24.0 - 16.0 * eta)) * x - 16.0 * (1.0 - eta);
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if g(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some((0.5 * (lo + hi)).sqrt())
}
