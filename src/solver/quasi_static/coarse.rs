//! The coarse space of the two-level preconditioner: bilinear hat functions on a grid of
//! spacing H lattice cells, two components per node, and the Galerkin matrix A_c = Zᵀ K Z of
//! the free degrees of freedom, factorised by banded Cholesky.
//!
//! Why it works: the bond-based operator with a horizon of m cells is soft only for
//! wavelengths longer than about δ (its symbol saturates for kδ ≳ π: a nonlocal operator's
//! condition number depends on L/δ, not on L/Δx). Hats of spacing H ≤ δ represent those
//! modes, so block Jacobi plus the coarse correction leaves a nearly well-conditioned
//! remainder, and PCG needs tens of iterations instead of hundreds. Hats that straddle a crack
//! cannot open it; the few crack-opening modes left are outliers that PCG removes one per
//! iteration.
//!
//! Why hand-written: the matrix is banded by construction (nodes numbered along the short
//! side), so a banded Cholesky of ~40 lines solves it exactly; a general sparse solver crate
//! would add a large dependency for no gain here.

use crate::solver::PdSystem;
use crate::solver::quasi_static::breaking::BrokenPair;
use crate::solver::quasi_static::constraints::Constraints;

/// Coarse grid, its matrix and factor.
pub(crate) struct Coarse {
    h: usize,
    /// Nodes along y (the node of column I, row J is I·nyc + J).
    nyc: usize,
    /// Coarse dofs (2 per node).
    n: usize,
    /// Half bandwidth in dofs.
    bw: usize,
    /// Lower band of A_c: `a[i * (bw + 1) + (i − j)]` for i − bw ≤ j ≤ i.
    a: Vec<f64>,
    /// Its Cholesky factor, same layout.
    l: Vec<f64>,
    /// Coarse work vector.
    e: Vec<f64>,
    pub factorisations: u64,
    /// Bonds removed from `a` since `l` was factorised.
    stale: usize,
}

/// The coarse grid has at most this many nodes across the lattice's height (its spacing grows
/// on taller lattices), so that the banded factor stays small: n_c·bw ≈ 2 n_x/H · 2·3·48
/// entries, and its factorisation n_c·bw²/2 flops (≈ 10⁸ at the paper's resolution).
const MAX_NODES_ACROSS: usize = 48;

/// A factor older than this many removed bonds is refreshed. Until then the preconditioner
/// uses the factor of a stiffer bond set: M⁻¹ = D⁻¹ + Z Ã_c⁻¹ Zᵀ stays symmetric positive
/// definite for any SPD Ã_c, so PCG stays correct and converges a little slower; a crack
/// that grows a few bonds per round then costs one factorisation per row of bonds, not one
/// per round.
const REFACTOR_BONDS: usize = 64;

impl Coarse {
    /// Its spacing in lattice cells (as used: at least the lattice's height / 48).
    pub fn spacing(&self) -> usize {
        self.h
    }

    /// A coarse space of spacing `h` cells for the current bond set.
    pub fn new(sys: &PdSystem, c: &Constraints, h: usize) -> Coarse {
        let g = sys.grid;
        let h = h.max(1).max(g.ny.div_ceil(MAX_NODES_ACROSS));
        let nxc = (g.nx - 1) / h + 2;
        let nyc = (g.ny - 1) / h + 2;
        let n = 2 * nxc * nyc;
        // Two points coupled by a bond are at most `radius` cells apart; their hats reach one
        // cell of H further on each side.
        let reach = g.radius.div_ceil(h) + 1;
        let bw = 2 * (reach * nyc + reach) + 1;
        let mut co = Coarse {
            h,
            nyc,
            n,
            bw,
            a: vec![0.0; n * (bw + 1)],
            l: vec![0.0; n * (bw + 1)],
            e: vec![0.0; n],
            factorisations: 0,
            stale: 0,
        };
        co.assemble(sys, c);
        co.factorise();
        co
    }

    /// Coarse dofs and weights of interior cell (i, j): 4 nodes × weight.
    #[inline]
    fn hats(&self, i: usize, j: usize) -> [(usize, f64); 4] {
        let h = self.h;
        let (ci, cj) = (i / h, j / h);
        let (fx, fy) = ((i % h) as f64 / h as f64, (j % h) as f64 / h as f64);
        let node = |a: usize, b: usize| (ci + a) * self.nyc + cj + b;
        [
            (node(0, 0), (1.0 - fx) * (1.0 - fy)),
            (node(1, 0), fx * (1.0 - fy)),
            (node(0, 1), (1.0 - fx) * fy),
            (node(1, 1), fx * fy),
        ]
    }

    /// v = Zᵀ(M(e_p − e_q) ⊗ ξ) of one bond as (dof, value) pairs (up to 16).
    fn bond_vector(
        &self,
        c: &Constraints,
        sys: &PdSystem,
        (i, j): (usize, usize),
        (qi, qj): (usize, usize),
        xi: (f64, f64),
        out: &mut Vec<(usize, f64)>,
    ) {
        out.clear();
        let l = &sys.lattice;
        for (sign, (a, b)) in [(1.0, (i, j)), (-1.0, (qi, qj))] {
            let p = l.index(a, b);
            let (mx, my) = (c.free.x[p], c.free.y[p]);
            for (node, w) in self.hats(a, b) {
                if w == 0.0 {
                    continue;
                }
                if mx != 0.0 {
                    out.push((2 * node, sign * w * xi.0));
                }
                if my != 0.0 {
                    out.push((2 * node + 1, sign * w * xi.1));
                }
            }
        }
    }

    fn add_bond(&mut self, v: &[(usize, f64)], k: f64) {
        let w = self.bw + 1;
        for &(r, x) in v {
            for &(s, y) in v {
                if s <= r {
                    self.a[r * w + (r - s)] += k * x * y;
                }
            }
        }
    }

    /// A_c = Zᵀ K Z over the intact bonds.
    fn assemble(&mut self, sys: &PdSystem, c: &Constraints) {
        self.a.fill(0.0);
        let g = sys.grid;
        let mut v = Vec::with_capacity(16);
        for band in &sys.bands {
            for (k, pc) in sys.pairs.iter().enumerate() {
                let kl = pc.cfl / (pc.len * pc.len);
                for l in 0..band.rows {
                    let j = band.j0 + l;
                    for (i, &s) in band.state_row(k, l, g.nx).iter().enumerate() {
                        if s == 0 {
                            continue;
                        }
                        let q = ((i as isize + pc.a) as usize, j + pc.b);
                        self.bond_vector(c, sys, (i, j), q, (pc.ax, pc.ay), &mut v);
                        self.add_bond(&v, kl);
                    }
                }
            }
        }
    }

    /// Removes broken bonds from A_c (exactly the terms they added); refactorises once
    /// [`REFACTOR_BONDS`] have been removed since the last factorisation.
    pub fn remove(&mut self, sys: &PdSystem, c: &Constraints, broken: &[BrokenPair]) {
        let mut v = Vec::with_capacity(16);
        for b in broken {
            let pc = sys.pairs[b.k as usize];
            let kl = pc.cfl / (pc.len * pc.len);
            let (i, j) = (b.i as usize, b.j as usize);
            let q = ((i as isize + pc.a) as usize, j + pc.b);
            self.bond_vector(c, sys, (i, j), q, (pc.ax, pc.ay), &mut v);
            self.add_bond(&v, -kl);
        }
        self.stale += broken.len();
        if self.stale >= REFACTOR_BONDS {
            self.factorise();
        }
    }

    /// Banded Cholesky; a dof without stiffness (no free point in its hat) is decoupled.
    fn factorise(&mut self) {
        let (n, bw, w) = (self.n, self.bw, self.bw + 1);
        // A dof's scale, to decide when a pivot has lost all its stiffness to round-off.
        let scale = (0..n).map(|i| self.a[i * w]).fold(0.0, f64::max);
        self.l.copy_from_slice(&self.a);
        for i in 0..n {
            let lo = i.saturating_sub(bw);
            for j in lo..=i {
                let mut s = self.l[i * w + (i - j)];
                let lo2 = lo.max(j.saturating_sub(bw));
                for k in lo2..j {
                    s -= self.l[i * w + (i - k)] * self.l[j * w + (j - k)];
                }
                if j == i {
                    let d = if s > 1e-12 * scale { s.sqrt() } else { 0.0 };
                    self.l[i * w] = d;
                } else {
                    let d = self.l[j * w];
                    self.l[i * w + (i - j)] = if d > 0.0 { s / d } else { 0.0 };
                }
            }
        }
        self.factorisations += 1;
        self.stale = 0;
    }

    /// Solves L Lᵀ e = e in place (decoupled dofs give 0).
    fn solve(&mut self) {
        let (n, bw, w) = (self.n, self.bw, self.bw + 1);
        let e = &mut self.e;
        for i in 0..n {
            let lo = i.saturating_sub(bw);
            let mut s = e[i];
            for (k, ek) in e[lo..i].iter().enumerate() {
                s -= self.l[i * w + (i - lo - k)] * ek;
            }
            let d = self.l[i * w];
            e[i] = if d > 0.0 { s / d } else { 0.0 };
        }
        for i in (0..n).rev() {
            let d = self.l[i * w];
            if d == 0.0 {
                e[i] = 0.0;
                continue;
            }
            let hi = (i + bw + 1).min(n);
            let mut s = e[i];
            for (k, ek) in e[i + 1..hi].iter().enumerate() {
                let k = i + 1 + k;
                s -= self.l[k * w + (k - i)] * ek;
            }
            e[i] = s / d;
        }
    }

    /// z += M Z A_c⁻¹ Zᵀ M r (padded fields).
    pub fn correct(&mut self, sys: &PdSystem, c: &Constraints, r: [&[f64]; 2], z: [&mut [f64]; 2]) {
        let l = &sys.lattice;
        self.e.fill(0.0);
        for j in 0..l.ny {
            for i in 0..l.nx {
                let p = l.index(i, j);
                let (rx, ry) = (r[0][p] * c.free.x[p], r[1][p] * c.free.y[p]);
                if rx == 0.0 && ry == 0.0 {
                    continue;
                }
                for (node, w) in self.hats(i, j) {
                    self.e[2 * node] += w * rx;
                    self.e[2 * node + 1] += w * ry;
                }
            }
        }
        self.solve();
        let [zx, zy] = z;
        for j in 0..l.ny {
            for i in 0..l.nx {
                let p = l.index(i, j);
                let (mut ex, mut ey) = (0.0, 0.0);
                for (node, w) in self.hats(i, j) {
                    ex += w * self.e[2 * node];
                    ey += w * self.e[2 * node + 1];
                }
                zx[p] += ex * c.free.x[p];
                zy[p] += ey * c.free.y[p];
            }
        }
    }
}
