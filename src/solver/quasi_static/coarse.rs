//! The coarse space of the two-level preconditioner: bilinear hat functions on a grid of
//! spacing H lattice cells, two components per node, and the Galerkin matrix A_c = Zᵀ K Z of
//! the free degrees of freedom, factorised by banded Cholesky ([`super::banded`]).
//!
//! Why it works: the bond-based operator with a horizon of m cells is soft only for
//! wavelengths longer than about δ (its symbol saturates for kδ ≳ π: a nonlocal operator's
//! condition number depends on L/δ, not on L/Δx). Hats of spacing H ≤ δ represent those
//! modes, so block Jacobi plus the coarse correction leaves a nearly well-conditioned
//! remainder, and PCG needs tens of iterations instead of hundreds. Hats that straddle a crack
//! cannot open it; the few crack-opening modes left are outliers that PCG removes one per
//! iteration.

use crate::solver::PdSystem;
use crate::solver::quasi_static::banded::Banded;
use crate::solver::quasi_static::breaking::BrokenPair;
use crate::solver::quasi_static::constraints::Constraints;

/// Coarse grid, its matrix and factor.
pub(crate) struct Coarse {
    h: usize,
    /// Nodes along y (the node of column I, row J is I·nyc + J).
    nyc: usize,
    /// A_c (2 dofs per node; half bandwidth 2 (reach · nyc + reach) + 1 dofs) and its factor.
    a: Banded,
    /// Coarse work vector.
    e: Vec<f64>,
    pub factorisations: u64,
    /// Bonds removed from `a` since its last factorisation.
    stale: usize,
}

/// The coarse grid has at most this many nodes across the lattice's height (its spacing grows
/// on taller lattices), so that the banded factor stays small: n_c·bw ≈ 2 n_x/H · 2·3·48
/// entries, and its factorisation n_c·bw²/2 flops (3·10⁸ at the paper's resolution, where
/// n_c = 14 070 and bw = 217).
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
            a: Banded::zeros(n, bw),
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
        for &(r, x) in v {
            for &(s, y) in v {
                if s <= r {
                    self.a.add(r, s, k * x * y);
                }
            }
        }
    }

    /// A_c = Zᵀ K Z over the intact bonds.
    fn assemble(&mut self, sys: &PdSystem, c: &Constraints) {
        self.a.clear();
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

    /// Refactorises A_c (a dof without stiffness, no free point in its hat, is decoupled).
    fn factorise(&mut self) {
        self.a.factorise();
        self.factorisations += 1;
        self.stale = 0;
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
        self.a.solve(&mut self.e);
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
