//! Material constants of the bond-based model: micromodulus c(ξ) and critical stretch s0.
//!
//! Every constant is derived from two integrals of the kernel shape κ(t), t = ξ/δ:
//! - energy equivalence under isotropic strain ε (eq 3, 11): W = ¼ε² ∫ c(ξ) ξ dA
//!   = (π/2) c0 δ³ I₂ ε² with I₂ = ∫₀¹ κ(t) t² dt, set equal to the classical E* ε², where
//!   E* = E/(1−ν) in plane stress and E/((1+ν)(1−2ν)) in plane strain; so c0 = 2E*/(π δ³ I₂);
//! - fracture energy (eq 12): the inner integral ∫₀^ξ acos(z/ξ) dz equals ξ, so
//!   G0 = s0² c0 δ⁴ I₃ with I₃ = ∫₀¹ κ(t) t³ dt (SPEC §1.3; the paper's eq 13 is wrong).
//!
//! Quadratic: I₂ = 1/30, I₃ = 1/60 → c0 = 60E*/(πδ³), G0 = c0 s0² δ⁴/60 (eq 11, SPEC §1.3).
//! Constant (PMB): I₂ = 1/3, I₃ = 1/4. Conical: I₂ = 1/12, I₃ = 1/20.

use crate::model::ModelError;
use std::f64::consts::PI;

/// Radial shape κ(ξ/δ) of the micromodulus c(ξ) = c0 κ(ξ/δ).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kernel {
    /// κ = (1 − ξ/δ)², the paper's kernel (eq 10).
    Quadratic,
    /// κ = 1, the prototype micro-elastic brittle (PMB) material.
    Constant,
    /// κ = 1 − ξ/δ.
    Conical,
}

impl Kernel {
    /// κ(t) for t = ξ/δ ∈ [0, 1].
    pub fn shape(self, t: f64) -> f64 {
        match self {
            Kernel::Quadratic => (1.0 - t) * (1.0 - t),
            Kernel::Constant => 1.0,
            Kernel::Conical => 1.0 - t,
        }
    }

    /// I₂ = ∫₀¹ κ(t) t² dt (energy equivalence).
    fn moment2(self) -> f64 {
        match self {
            Kernel::Quadratic => 1.0 / 30.0,
            Kernel::Constant => 1.0 / 3.0,
            Kernel::Conical => 1.0 / 12.0,
        }
    }

    /// I₃ = ∫₀¹ κ(t) t³ dt (fracture energy).
    fn moment3(self) -> f64 {
        match self {
            Kernel::Quadratic => 1.0 / 60.0,
            Kernel::Constant => 1.0 / 4.0,
            Kernel::Conical => 1.0 / 20.0,
        }
    }
}

// Study key `material.kernel`.
crate::choices!(Kernel {
    Quadratic = "quadratic",
    Constant = "constant",
    Conical = "conical",
});

/// 2D idealisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlaneMode {
    /// Plane stress (ν = 1/3).
    Stress,
    /// Plane strain (ν = 1/4).
    Strain,
}

impl PlaneMode {
    /// The only Poisson ratio a 2D bond-based model can represent (SPEC §1.2).
    pub fn poisson_ratio(self) -> f64 {
        match self {
            PlaneMode::Stress => 1.0 / 3.0,
            PlaneMode::Strain => 0.25,
        }
    }
}

// Study key `material.plane`.
crate::choices!(PlaneMode {
    Stress = "stress",
    Strain = "strain",
});

/// How s0 is derived from G0.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CriticalStretch {
    /// From the correct fracture-energy integral (SPEC §1.3).
    Consistent,
    /// The paper's eq 14 (quadratic kernel only), to reproduce its numbers: 3.4 % lower s0.
    PaperEq14,
}

// Study key `material.critical_stretch`.
crate::choices!(CriticalStretch {
    Consistent = "consistent",
    PaperEq14 = "paper-eq14",
});

/// Isotropic elastic-brittle material, per unit thickness, SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    /// ρ, kg/m³.
    pub density: f64,
    /// E, Pa.
    pub youngs_modulus: f64,
    /// G0, J/m².
    pub fracture_energy: f64,
    /// ν as given by the user; must equal the plane mode's fixed value.
    pub poisson_ratio: f64,
    /// Micromodulus shape.
    pub kernel: Kernel,
    /// 2D idealisation.
    pub plane: PlaneMode,
    /// How s0 is derived from G0 (SPEC §1.3).
    pub critical_stretch: CriticalStretch,
}

/// Bond constants for one horizon δ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BondLaw {
    /// Micromodulus shape.
    pub kernel: Kernel,
    /// δ, m.
    pub horizon: f64,
    /// c0, N/m⁶ per unit thickness so that Σ c s V_j is a force density (N/m³).
    pub c0: f64,
    /// s0, dimensionless.
    pub s0: f64,
}

impl BondLaw {
    /// c(ξ) for |ξ| ≤ δ.
    pub fn micromodulus(&self, xi: f64) -> f64 {
        self.c0 * self.kernel.shape(xi / self.horizon)
    }
}

impl Material {
    /// The paper's Table 1 (three-point-bending beam).
    pub fn paper_beam() -> Material {
        Material::plane_stress(2483.0, 7.2e9, 23.0)
    }

    /// The paper's Table 2 (notched plate).
    pub fn paper_plate() -> Material {
        Material::plane_stress(2460.0, 13.3e9, 85.0)
    }

    /// Quadratic kernel, plane stress, consistent s0.
    pub fn plane_stress(density: f64, youngs_modulus: f64, fracture_energy: f64) -> Material {
        Material {
            density,
            youngs_modulus,
            fracture_energy,
            poisson_ratio: 1.0 / 3.0,
            kernel: Kernel::Quadratic,
            plane: PlaneMode::Stress,
            critical_stretch: CriticalStretch::Consistent,
        }
    }

    /// Checks every value; the error names the key and the reason.
    pub fn validate(&self) -> Result<(), ModelError> {
        positive("material.density", self.density)?;
        positive("material.youngs_modulus", self.youngs_modulus)?;
        positive("material.fracture_energy", self.fracture_energy)?;
        let nu = self.plane.poisson_ratio();
        // Accept the value written to a few digits (0.333), but nothing else.
        if !self.poisson_ratio.is_finite() || (self.poisson_ratio - nu).abs() > 5e-4 {
            let (mode, text) = match self.plane {
                PlaneMode::Stress => ("plane stress", "1/3"),
                PlaneMode::Strain => ("plane strain", "1/4"),
            };
            return Err(ModelError::invalid(
                "material.poisson_ratio",
                format!(
                    "{} is not possible: bond-based peridynamics in {mode} fixes ν = {text}",
                    self.poisson_ratio
                ),
            ));
        }
        if self.critical_stretch == CriticalStretch::PaperEq14 && self.kernel != Kernel::Quadratic {
            return Err(ModelError::invalid(
                "material.critical_stretch",
                "\"paper-eq14\" is defined only for the quadratic kernel".to_string(),
            ));
        }
        Ok(())
    }

    /// E*: the modulus that multiplies ε² in the classical isotropic strain energy.
    fn isotropic_modulus(&self) -> f64 {
        let nu = self.plane.poisson_ratio();
        match self.plane {
            PlaneMode::Stress => self.youngs_modulus / (1.0 - nu),
            PlaneMode::Strain => self.youngs_modulus / ((1.0 + nu) * (1.0 - 2.0 * nu)),
        }
    }

    /// c0 and s0 for horizon δ (module doc).
    pub fn bond_law(&self, horizon: f64) -> BondLaw {
        let d3 = horizon.powi(3);
        let c0 = 2.0 * self.isotropic_modulus() / (PI * d3 * self.kernel.moment2());
        let s0 = match self.critical_stretch {
            CriticalStretch::Consistent => {
                (self.fracture_energy / (c0 * horizon.powi(4) * self.kernel.moment3())).sqrt()
            }
            // eq 14 exactly as printed.
            CriticalStretch::PaperEq14 => {
                let e = self.youngs_modulus;
                let g = self.fracture_energy;
                match self.plane {
                    PlaneMode::Stress => (4.0 * PI * g / (3.0 * (PI - 1.0) * e * horizon)).sqrt(),
                    PlaneMode::Strain => (5.0 * PI * g / (4.0 * (PI - 1.0) * e * horizon)).sqrt(),
                }
            }
        };
        BondLaw {
            kernel: self.kernel,
            horizon,
            c0,
            s0,
        }
    }

    /// Plane-stress or plane-strain longitudinal (P-wave) speed, m/s.
    pub fn longitudinal_wave_speed(&self) -> f64 {
        let nu = self.plane.poisson_ratio();
        let e = self.youngs_modulus;
        let m = match self.plane {
            PlaneMode::Stress => e / (1.0 - nu * nu),
            PlaneMode::Strain => e * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu)),
        };
        (m / self.density).sqrt()
    }
}

pub(crate) fn positive(key: &str, v: f64) -> Result<(), ModelError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(ModelError::invalid(
            key,
            format!("must be a positive finite number, got {v}"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // Closed forms of SPEC §1.2–1.3 at ν = 1/3, plane stress.
    #[test]
    fn constants_match_the_closed_forms() {
        let e = 13.3e9;
        let g = 85.0;
        let d = 6.0 * 0.25e-3;
        let mut mat = Material::paper_plate();
        let q = mat.bond_law(d);
        assert!((q.c0 / (60.0 * e / (PI * d.powi(3) * (2.0 / 3.0))) - 1.0).abs() < 1e-14);
        assert!((q.s0 / (2.0 * PI * g / (3.0 * e * d)).sqrt() - 1.0).abs() < 1e-14);
        mat.kernel = Kernel::Constant;
        let c = mat.bond_law(d);
        assert!((c.c0 / (9.0 * e / (PI * d.powi(3))) - 1.0).abs() < 1e-14);
        assert!((c.s0 / (4.0 * PI * g / (9.0 * e * d)).sqrt() - 1.0).abs() < 1e-14);
        mat.kernel = Kernel::Conical;
        let k = mat.bond_law(d);
        assert!((k.c0 / (24.0 * e / (PI * d.powi(3) * (2.0 / 3.0))) - 1.0).abs() < 1e-14);
        assert!((k.s0 / (5.0 * PI * g / (9.0 * e * d)).sqrt() - 1.0).abs() < 1e-14);
    }

    // SPEC §1.3: the paper's eq 14 gives an s0 3.4 % too small.
    #[test]
    fn paper_eq14_is_3_4_percent_low() {
        let mut mat = Material::paper_plate();
        let good = mat.bond_law(1.5e-3).s0;
        mat.critical_stretch = CriticalStretch::PaperEq14;
        let paper = mat.bond_law(1.5e-3).s0;
        // s0²(eq 14)/s0²(consistent) = [4π/(3(π−1))]/[2π/3] = 2/(π−1) → ratio 0.9664.
        let ratio = paper / good;
        assert!((ratio - (2.0 / (PI - 1.0)).sqrt()).abs() < 1e-12);
        assert!((1.0 - ratio - 0.034).abs() < 0.001, "ratio {ratio}");
    }

    #[test]
    fn other_poisson_ratios_are_refused() {
        let mut mat = Material::paper_plate();
        mat.poisson_ratio = 0.2;
        let err = mat.validate().unwrap_err().to_string();
        assert!(
            err.contains("material.poisson_ratio") && err.contains("1/3"),
            "{err}"
        );
        mat.poisson_ratio = 0.333;
        assert!(mat.validate().is_ok());
        mat.plane = PlaneMode::Strain;
        assert!(mat.validate().is_err());
        mat.poisson_ratio = 0.25;
        assert!(mat.validate().is_ok());
    }
}
