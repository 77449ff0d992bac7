//! Recycled search space: the last few Newton corrections w and their products K w, updated
//! locally as bonds break (the broken bonds' terms removed). Each solve starts from the
//! Galerkin projection of the residual onto them, du₀ = W (WᵀKW)⁻¹ Wᵀ r; the products are of
//! the stiffness when they were made (K follows the bonds' current directions, `kernel`), so
//! the solver recomputes the start's residual with the current K (`newton`).
//!
//! Why: successive break rounds of a growing crack ask for similar corrections (the crack
//! opening a little further and the beam's compliance rising), and the crack-opening mode is
//! exactly what the coarse hats, which straddle the crack, cannot represent; PCG would
//! otherwise rediscover it in every round. Why it is off by default (`solver.recycled = 0`):
//! on a lattice with loose points or fragments (pre-broken bonds, the crack faces) an old
//! correction carries their swing, a direction of zero stiffness now, and the projection
//! adds it back at any size; the 2 mm heterogeneous beams diverged that way. Off, the M = 0
//! beam costs about 12 % more force evaluations.

use crate::solver::PdSystem;
use crate::solver::quasi_static::breaking::BrokenPair;
use crate::solver::quasi_static::vector::{Field, axpy, dot};

pub(crate) struct Recycle {
    capacity: usize,
    /// (w, K w), oldest first.
    pairs: Vec<(Field, Field)>,
}

impl Recycle {
    pub fn new(capacity: usize) -> Recycle {
        Recycle {
            capacity,
            pairs: Vec::new(),
        }
    }

    /// Keeps a correction and its product (both masked to the free set).
    pub fn push(&mut self, w: &Field, kw: &Field) {
        if self.capacity == 0 {
            return;
        }
        let (mut a, mut b) = if self.pairs.len() == self.capacity {
            self.pairs.remove(0)
        } else {
            (Field::zeros(w.x.len()), Field::zeros(w.x.len()))
        };
        a.x.copy_from_slice(&w.x);
        a.y.copy_from_slice(&w.y);
        b.x.copy_from_slice(&kw.x);
        b.y.copy_from_slice(&kw.y);
        self.pairs.push((a, b));
    }

    /// Whether no correction is kept.
    /// Forgets every kept pair (the free set changed under them).
    pub fn clear(&mut self) {
        self.pairs.clear();
    }

    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty()
    }

    /// K w −= ΔK w for the bonds that broke (ΔK = their terms cfl ŷŷᵀ, ŷ the direction of
    /// the force they carried), masked by `free`.
    pub fn bonds_broken(&mut self, sys: &PdSystem, free: &Field, broken: &[BrokenPair]) {
        let l = &sys.lattice;
        for (w, kw) in &mut self.pairs {
            for b in broken {
                let c = &sys.pairs[b.k as usize];
                let f = b.force.0.hypot(b.force.1);
                let (ex, ey) = if f > 0.0 {
                    (b.force.0 / f, b.force.1 / f)
                } else {
                    (c.ax / c.len, c.ay / c.len)
                };
                let p = l.index(b.i as usize, b.j as usize);
                let q = (p as isize + (c.b * l.width()) as isize + c.a) as usize;
                let proj = c.cfl * (ex * (w.x[p] - w.x[q]) + ey * (w.y[p] - w.y[q]));
                kw.x[p] -= proj * ex * free.x[p];
                kw.y[p] -= proj * ey * free.y[p];
                kw.x[q] += proj * ex * free.x[q];
                kw.y[q] += proj * ey * free.y[q];
            }
        }
    }

    /// du ← W y and r ← r − K W y with (WᵀKW) y = Wᵀr; returns (Σ over the load points of
    /// K W y) via `load`. Vectors that have become dependent are skipped.
    pub fn project(&self, r: &mut Field, du: &mut Field, load: &[usize]) -> (f64, f64) {
        let m = self.pairs.len();
        if m == 0 {
            return (0.0, 0.0);
        }
        let mut g = vec![0.0; m * m];
        let mut rhs = vec![0.0; m];
        for a in 0..m {
            rhs[a] = dot(self.pairs[a].0.r(), r.r());
            for b in 0..=a {
                let v = dot(self.pairs[a].0.r(), self.pairs[b].1.r());
                g[a * m + b] = v;
                g[b * m + a] = v;
            }
        }
        let y = solve_spd(&mut g, &rhs, m);
        let mut df = (0.0, 0.0);
        for (a, ya) in y.iter().enumerate() {
            if *ya == 0.0 {
                continue;
            }
            let (w, kw) = &self.pairs[a];
            axpy(*ya, w.r(), du.w());
            axpy(-*ya, kw.r(), r.w());
            for &p in load {
                df.0 += ya * kw.x[p];
                df.1 += ya * kw.y[p];
            }
        }
        df
    }
}

/// Solves G y = b by Cholesky, dropping pivots below 1e-10 of the diagonal (y = 0 there).
fn solve_spd(g: &mut [f64], b: &[f64], m: usize) -> Vec<f64> {
    let mut keep = vec![true; m];
    for i in 0..m {
        for j in 0..=i {
            let mut s = g[i * m + j];
            for k in 0..j {
                s -= g[i * m + k] * g[j * m + k];
            }
            if i == j {
                let d = g[i * m + i];
                if keep[i] && s > 1e-10 * d.abs() && s > 0.0 {
                    g[i * m + i] = s.sqrt();
                } else {
                    keep[i] = false;
                    g[i * m + i] = 0.0;
                }
            } else {
                let d = g[j * m + j];
                g[i * m + j] = if d > 0.0 { s / d } else { 0.0 };
            }
        }
        if !keep[i] {
            for j in 0..i {
                g[i * m + j] = 0.0;
            }
        }
    }
    let mut y = b.to_vec();
    for i in 0..m {
        let mut s = y[i];
        for k in 0..i {
            s -= g[i * m + k] * y[k];
        }
        y[i] = if keep[i] { s / g[i * m + i] } else { 0.0 };
    }
    for i in (0..m).rev() {
        let mut s = y[i];
        for k in i + 1..m {
            s -= g[k * m + i] * y[k];
        }
        y[i] = if keep[i] { s / g[i * m + i] } else { 0.0 };
    }
    y
}
