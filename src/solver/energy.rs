//! Energies per unit thickness (J/m), SPEC §1.8: kinetic K, elastic U (½ Σ bond energies,
//! eq 3), external work W_ext and dissipated D (bond energy at the moment of breaking).
//! Their balance K + U + D = K₀ + U₀ + W_ext is the accuracy monitor of every run.

use crate::solver::PdSystem;
use rayon::prelude::*;

#[derive(Debug, Clone, Copy, PartialEq)]
/// The energies of a run (SPEC §1.8), per unit thickness (J/m) or in J.
pub struct Energies {
    /// Kinetic energy K.
    pub kinetic: f64,
    /// Elastic energy U (½ Σ bond energies).
    pub elastic: f64,
    /// Work of the loads W.
    pub external_work: f64,
    /// Energy of the bonds at the moment they broke, D.
    pub dissipated: f64,
}

impl Energies {
    /// |W_ext + E₀ − (K + U + D)| relative to the energy put in (W_ext + E₀, E₀ = K₀ + U₀).
    pub fn balance_error(&self, start: f64) -> f64 {
        let input = self.external_work + start;
        let held = self.kinetic + self.elastic + self.dissipated;
        if input.abs() > 0.0 {
            (input - held).abs() / input.abs()
        } else {
            held.abs()
        }
    }
}

impl PdSystem {
    /// ½ ρ Δx² Σ |v|².
    pub fn kinetic_energy(&self) -> f64 {
        let a = self.lattice.dx * self.lattice.dx;
        let s: f64 = self
            .vx
            .iter()
            .zip(&self.vy)
            .map(|(x, y)| x * x + y * y)
            .sum();
        0.5 * self.material.density * a * s
    }

    /// Σ over intact pairs of ½ c s² |ξ| V_i V_j (eq 3), summed band by band in order.
    pub fn elastic_energy(&self) -> f64 {
        let per_band: Vec<f64> = self
            .bands
            .par_iter()
            .map(|band| {
                let mut e = 0.0;
                for (k, c) in self.pairs.iter().enumerate() {
                    for l in 0..band.rows {
                        let gp = self.grid.row_start(band.j0 + l);
                        let gq = (gp as isize + (c.b * self.grid.width) as isize + c.a) as usize;
                        for (i, &s) in band.state_row(k, l, self.grid.nx).iter().enumerate() {
                            if s != 0 {
                                let st = self.stretch(c, gp + i, gq + i);
                                e += c.energy * st * st;
                            }
                        }
                    }
                }
                e
            })
            .collect();
        per_band.iter().sum()
    }

    fn stretch(&self, c: &crate::solver::force::PairCoef, p: usize, q: usize) -> f64 {
        let ex = c.ax + (self.ux[q] - self.ux[p]);
        let ey = c.ay + (self.uy[q] - self.uy[p]);
        ((ex * ex + ey * ey).sqrt() - c.len) / c.len
    }

    /// Strain-energy density W_i = ½ Σ_j ½ c s² |ξ| V_j (eq 3) of interior cell (i, j), J/m³.
    pub fn strain_energy_density(&self, i: usize, j: usize) -> f64 {
        let p = self.lattice.index(i, j);
        let w = self.grid.width as isize;
        let area = self.lattice.dx * self.lattice.dx;
        let mut e = 0.0;
        for (k, c) in self.pairs.iter().enumerate() {
            let shift = c.b as isize * w + c.a;
            // Forward pair (i, j) → (i + a, j + b), stored at (i, j).
            if self.bond_state(k, i, j) as u8 != 0 {
                let st = self.stretch(c, p, (p as isize + shift) as usize);
                e += c.energy * st * st;
            }
            // Backward pair (i − a, j − b) → (i, j), stored at (i − a, j − b).
            let (bi, bj) = (i as isize - c.a, j as isize - c.b as isize);
            if bi >= 0
                && bj >= 0
                && (bi as usize) < self.lattice.nx
                && self.bond_state(k, bi as usize, bj as usize) as u8 != 0
            {
                let st = self.stretch(c, (p as isize - shift) as usize, p);
                e += c.energy * st * st;
            }
        }
        // Each pair energy is shared by its two ends; per unit area of the point.
        0.5 * e / area
    }

    /// All four energies now.
    pub fn energies(&self) -> Energies {
        Energies {
            kinetic: self.kinetic_energy(),
            elastic: self.elastic_energy(),
            external_work: self.external_work,
            dissipated: self.dissipated,
        }
    }
}

impl PdSystem {
    /// Energy per unit length (J/m² per unit thickness) of the intact bonds that cross the line
    /// between interior rows `j` and `j + 1`, each taken at the critical stretch s0: the
    /// discrete counterpart of eq 12, which must equal G0 (SPEC §1.3). Counted over the pairs
    /// whose lower end is in column `i`, i.e. per Δx of a cut far from the side edges.
    pub fn cut_energy_at_critical_stretch(&self, i: usize, j: usize) -> f64 {
        let s0 = self.law.s0;
        let mut e = 0.0;
        for (k, c) in self.pairs.iter().enumerate() {
            // Pairs from (i, jl) with jl ≤ j < jl + b cross the line.
            for jl in (j + 1).saturating_sub(c.b)..=j {
                if jl + c.b > j && self.bond_state(k, i, jl) as u8 != 0 {
                    e += c.energy * s0 * s0;
                }
            }
        }
        e / self.lattice.dx
    }
}
