//! Damage index φ (eq 8), volume-weighted, in two flavours (SPEC §1.4):
//! - `damage`: 1 − intact/all bonds of the geometric family; bonds cut by a notch or
//!   pre-broken by heterogeneity count as broken (the paper's nephograms, starting at ≈ M);
//! - `load_damage`: 1 − intact/intact-at-t = 0: only what loading broke. Crack detection uses it.
//!
//! Absent points have 0 in both fields and `false` in `present`. A present point without any
//! bond has damage 1 and load damage 0.

use crate::solver::PdSystem;

/// Fields over the interior cells, row-major (index j·nx + i).
#[derive(Debug, Clone, PartialEq)]
pub struct DamageField {
    /// Columns.
    pub nx: usize,
    /// Rows.
    pub ny: usize,
    /// `damage` per cell (pre-broken bonds count as broken), row-major.
    pub damage: Vec<f64>,
    /// `load_damage` per cell (only bonds broken by loading, relative to those intact at t = 0).
    pub load_damage: Vec<f64>,
    /// Whether each cell carries a point.
    pub present: Vec<bool>,
}

impl DamageField {
    /// Mean `damage` over present points (≈ M at t = 0, the `initial_damage` metric).
    pub fn mean_damage(&self) -> f64 {
        let (s, n) = self
            .damage
            .iter()
            .zip(&self.present)
            .filter(|(_, p)| **p)
            .fold((0.0, 0usize), |(s, n), (d, _)| (s + d, n + 1));
        if n > 0 { s / n as f64 } else { 0.0 }
    }
}

impl PdSystem {
    /// Σ v_c of the intact bonds of every interior cell.
    pub(crate) fn intact_weight(&self) -> Vec<f64> {
        let g = &self.grid;
        let mut w = vec![0.0; g.nx * g.ny];
        for band in &self.bands {
            for (k, c) in self.pairs.iter().enumerate() {
                for l in 0..band.rows {
                    let j = band.j0 + l;
                    let qj = j + c.b;
                    for (i, &s) in band.state_row(k, l, g.nx).iter().enumerate() {
                        if s != 0 {
                            // An intact pair has both ends present, hence inside the lattice.
                            let qi = (i as isize + c.a) as usize;
                            w[j * g.nx + i] += c.weight;
                            w[qj * g.nx + qi] += c.weight;
                        }
                    }
                }
            }
        }
        w
    }

    /// Both damage fields of the current state (SPEC §1.4), one pass over the points.
    pub fn damage(&self) -> DamageField {
        let w = &self.intact;
        let l = &self.lattice;
        let mut d = DamageField {
            nx: l.nx,
            ny: l.ny,
            damage: vec![0.0; w.len()],
            load_damage: vec![0.0; w.len()],
            present: vec![false; w.len()],
        };
        for j in 0..l.ny {
            for i in 0..l.nx {
                let c = j * l.nx + i;
                if !l.is_present(l.index(i, j)) {
                    continue;
                }
                d.present[c] = true;
                let all = self.family_weight[c];
                let init = self.initial_weight[c];
                d.damage[c] = if all > 0.0 { 1.0 - w[c] / all } else { 1.0 };
                d.load_damage[c] = if init > 0.0 { 1.0 - w[c] / init } else { 0.0 };
            }
        }
        d
    }
}

#[cfg(test)]
mod tests {
    use crate::model::{BondRules, HeterogeneitySeed, Lattice, Material, Segment};
    use crate::solver::{BodyLoad, PdSystem, SystemSpec};

    // The intact weights kept up to date as bonds break equal a fresh count over all bonds
    // (to round-off: the running sums subtract one weight per broken bond).
    #[test]
    fn maintained_weights_equal_a_fresh_count() {
        // A 15 mm × 7.5 mm notched plate, m = 3, 5 % pre-broken bonds, pulled by 60 MPa on its
        // three top and bottom rows: bonds break within a few hundred steps.
        let (nx, ny, dx) = (60, 30, 0.25e-3);
        let b = 60e6 / (3.0 * dx);
        let loads = (0..3)
            .chain(ny - 3..ny)
            .flat_map(|j| {
                let by = if j < 3 { -b } else { b };
                (0..nx).map(move |i| BodyLoad { i, j, bx: 0.0, by })
            })
            .collect();
        let h = ny as f64 * dx;
        let mut sys = PdSystem::new(SystemSpec {
            lattice: Lattice::new(nx, ny, dx, 3).unwrap(),
            horizon_factor: 3.0,
            material: Material::paper_plate(),
            bonds: BondRules {
                heterogeneity: 0.05,
                seed: HeterogeneitySeed {
                    base_seed: 1,
                    seed_index: 0,
                },
                no_fail: Vec::new(),
                cuts: vec![Segment {
                    a: (0.0, 0.5 * h),
                    b: (0.5 * nx as f64 * dx, 0.5 * h),
                }],
                ..BondRules::homogeneous()
            },
            loads,
            damping: 0.0,
        })
        .unwrap();
        sys.run(400).unwrap();
        assert!(sys.broken_by_load() > 100, "{}", sys.broken_by_load());
        let fresh = sys.intact_weight();
        let worst = fresh
            .iter()
            .zip(&sys.intact)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-12, "{worst}");
    }
}
