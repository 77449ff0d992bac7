//! The stable time step of Silling & Askari (2005), SPEC §1.7:
//! Δt_c = min_i √(2ρ / Σ_j V_j c(ξ_ij)/|ξ_ij|), over the whole geometric family of each point.

use crate::solver::PdSystem;
use crate::solver::system::for_each_present_pair;

/// Default Δt = 0.7·Δt_c.
pub const DEFAULT_FACTOR: f64 = 0.7;

impl PdSystem {
    /// Σ_j V_j c(ξ_ij)/|ξ_ij| of every interior cell over its geometric family: the diagonal
    /// stiffness bound that both Δt_c and the ADR fictitious density are built from.
    pub(crate) fn stiffness_sums(&self) -> Vec<f64> {
        let l = &self.lattice;
        let mut sum = vec![0.0; l.nx * l.ny];
        for_each_present_pair(l, &self.pairs, |p, q, c| {
            // V_j c/|ξ| is `cfl` for both ends.
            sum[p] += c.cfl;
            sum[q] += c.cfl;
        });
        sum
    }

    pub(crate) fn compute_critical_time_step(&self) -> f64 {
        let max = self.stiffness_sums().iter().cloned().fold(0.0, f64::max);
        if max > 0.0 {
            (2.0 * self.material.density / max).sqrt()
        } else {
            f64::INFINITY
        }
    }

    /// Δx / c_L, for reports.
    pub fn wave_transit_step(&self) -> f64 {
        self.lattice.dx / self.material.longitudinal_wave_speed()
    }
}

impl PdSystem {
    /// The sharp stability limit of velocity Verlet on the infinite lattice, 2/ω_max, with
    /// ω_max² the largest eigenvalue over wave vectors k of the linearised dynamical matrix
    /// D(k) = (1/ρ) Σ_j V_j c(ξ)/|ξ| (1 − cos k·ξ) e⊗e (e = ξ/|ξ|), found by scanning k over
    /// the Brillouin zone. Silling & Askari's Δt_c bounds (1 − cos) by 2 and e⊗e by 1 at once,
    /// so it is smaller than this limit (by about 1.7× for the quadratic kernel at m = 6): it
    /// stays the default's basis (SPEC §1.7), this one tells where runs really blow up.
    pub fn sharp_stability_limit(&self) -> f64 {
        let n = 160;
        let mut max: f64 = 0.0;
        for ix in 0..=n {
            for iy in 0..=n {
                // k·Δx over [0, π] × [−π, π] (D(k) = D(−k), so half the zone suffices).
                let kx = std::f64::consts::PI * ix as f64 / n as f64;
                let ky = std::f64::consts::PI * (2.0 * iy as f64 / n as f64 - 1.0);
                let (mut dxx, mut dxy, mut dyy) = (0.0, 0.0, 0.0);
                for c in &self.pairs {
                    let (a, b) = (c.a as f64, c.b as f64);
                    let w = 2.0 * c.cfl * (1.0 - (kx * a + ky * b).cos()) / (a * a + b * b);
                    dxx += w * a * a;
                    dxy += w * a * b;
                    dyy += w * b * b;
                }
                let tr = dxx + dyy;
                let det = dxx * dyy - dxy * dxy;
                let lmax = 0.5 * tr + (0.25 * tr * tr - det).max(0.0).sqrt();
                max = max.max(lmax);
            }
        }
        // Each half-stencil pair stands for ±ξ: the factor 2 above; ω² = λ/ρ.
        2.0 / (max / self.material.density).sqrt()
    }
}
