//! Bond breaking between converged states: the bonds whose stretch has reached s0 at an
//! equilibrium are broken all at once (Peridigm's rule: damage from the last converged state,
//! committed at equilibrium), their energy booked as dissipated (SPEC §1.8).

use crate::solver::PdSystem;
use crate::solver::quasi_static::kernel::Sweeps;

/// One broken pair: half-stencil offset k and its lower-end interior cell (i, j).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct BrokenPair {
    pub k: u32,
    pub i: u32,
    pub j: u32,
    /// The force density the bond exerted on its lower end when it broke (the upper end had
    /// the opposite), N/m³.
    pub force: (f64, f64),
    /// Its energy when it broke (J/m), booked as dissipated.
    pub energy: f64,
}

/// Breaks every breakable bond at or beyond its critical stretch in the rows the last residual
/// sweep flagged (at the displacements it saw); returns the pairs, in band, offset, row and
/// column order, and the energy they held (J/m).
pub(crate) fn break_flagged(sys: &mut PdSystem, sw: &Sweeps) -> (Vec<BrokenPair>, f64) {
    let g = sys.grid;
    let mut out = Vec::new();
    let mut energy = 0.0;
    for (b, s) in sw.bands.iter().enumerate() {
        for &(k, l) in &s.flagged {
            let (ku, lu) = (k as usize, l as usize);
            let c = sys.pairs[ku];
            let band = &mut sys.bands[b];
            let j = band.j0 + lu;
            let gp = g.row_start(j);
            let gq = (gp as isize + (c.b * g.width) as isize + c.a) as usize;
            let s0 = (ku * band.rows + lu) * g.nx;
            for i in 0..g.nx {
                if band.state[s0 + i] != 1 {
                    continue;
                }
                // Same arithmetic as the residual sweep, so it finds exactly the bonds it flagged.
                let ex = c.ax + (sys.ux[gq + i] - sys.ux[gp + i]);
                let ey = c.ay + (sys.uy[gq + i] - sys.uy[gp + i]);
                let r = (ex * ex + ey * ey).sqrt();
                // The pair's own critical length where the model has one (Weibull), f32 rounded
                // up as the force loop reads it.
                let rcrit = match band.rcrit.is_empty() {
                    true => c.rcrit,
                    false => band.rcrit[s0 + i] as f64,
                };
                if r >= rcrit {
                    band.state[s0 + i] = 0;
                    let st = (r - c.len) / c.len;
                    let e = c.energy * st * st;
                    energy += e;
                    let g = c.cfl * (r - c.len) / r;
                    out.push(BrokenPair {
                        k,
                        i: i as u32,
                        j: j as u32,
                        force: (g * ex, g * ey),
                        energy: e,
                    });
                }
            }
        }
    }
    let nx = g.nx;
    for p in &out {
        let c = &sys.pairs[p.k as usize];
        let (i, j) = (p.i as usize, p.j as usize);
        let q = (j + c.b) * nx + (i as isize + c.a) as usize;
        sys.intact[j * nx + i] -= c.weight;
        sys.intact[q] -= c.weight;
    }
    sys.dissipated += energy;
    sys.broken_by_load += out.len() as u64;
    sys.forces_current = false;
    (out, energy)
}

/// Undoes [`break_flagged`] for these pairs (a failed attempt): intact again, their energy
/// taken back from the dissipated energy.
pub(crate) fn restore_bonds(sys: &mut PdSystem, pairs: &[BrokenPair]) {
    let g = sys.grid;
    let nx = g.nx;
    for p in pairs.iter().rev() {
        let c = sys.pairs[p.k as usize];
        let (i, j) = (p.i as usize, p.j as usize);
        let b = j / g.band_rows;
        let band = &mut sys.bands[b];
        let idx = (p.k as usize * band.rows + j - band.j0) * nx + i;
        band.state[idx] = 1;
        sys.dissipated -= p.energy;
        let q = (j + c.b) * nx + (i as isize + c.a) as usize;
        sys.intact[j * nx + i] += c.weight;
        sys.intact[q] += c.weight;
    }
    sys.broken_by_load -= pairs.len() as u64;
    sys.forces_current = false;
}
