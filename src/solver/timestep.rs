//! The stable time step of Silling & Askari (2005), SPEC §1.7:
//! Δt_c = min_i √(2ρ / Σ_j V_j c(ξ_ij)/|ξ_ij|), over the whole geometric family of each point.

use crate::solver::PdSystem;

/// Default Δt = 0.7·Δt_c.
pub const DEFAULT_FACTOR: f64 = 0.7;

impl PdSystem {
    pub(crate) fn compute_critical_time_step(&self) -> f64 {
        let l = &self.lattice;
        let mut sum = vec![0.0; l.nx * l.ny];
        for j in 0..l.ny {
            for i in 0..l.nx {
                if !l.is_present(l.index(i, j)) {
                    continue;
                }
                for c in &self.pairs {
                    let (qi, qj) = (i as isize + c.a, j + c.b);
                    if qi < 0 || qi as usize >= l.nx || qj >= l.ny {
                        continue;
                    }
                    if l.is_present(l.index(qi as usize, qj)) {
                        // V_j c/|ξ| = cfl (PairCoef) for both ends.
                        sum[j * l.nx + i] += c.cfl;
                        sum[qj * l.nx + qi as usize] += c.cfl;
                    }
                }
            }
        }
        let max = sum.iter().cloned().fold(0.0, f64::max);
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
