//! Preconditioned conjugate gradients on the small-strain stiffness K of the free degrees of
//! freedom. Preconditioner: the 2×2 diagonal blocks of K (block Jacobi) plus, when present, the
//! coarse correction of [`super::coarse`] (additive two-level: M⁻¹ = D⁻¹ + Z A_c⁻¹ Zᵀ, SPD).

use crate::solver::PdSystem;
use crate::solver::quasi_static::coarse::Coarse;
use crate::solver::quasi_static::constraints::Constraints;
use crate::solver::quasi_static::kernel::Sweeps;
use crate::solver::quasi_static::vector::{Field, axpy, dot, xpby};

/// Work arrays and the inverse diagonal blocks of one bond set.
pub(crate) struct Pcg {
    /// Inverse 2×2 blocks (xx, xy, yy) restricted to the free components.
    inv: [Vec<f64>; 3],
    pub r: Field,
    z: Field,
    p: Field,
    q: Field,
    /// Points whose block is singular (held by one bond, or by collinear ones: a mechanism).
    loose: Vec<usize>,
    /// Their preconditioned values before the coarse correction and their residuals, which
    /// the coarse restriction does not see.
    kept: Vec<(f64, f64, f64, f64)>,
    /// K products done (each costs about one force pass).
    pub products: u64,
    pub coarse: Option<Coarse>,
}

/// Why a solve stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Stop {
    Converged,
    MaxIterations,
    /// pᵀKp ≤ 0: K is singular on the search direction (a free fragment).
    Breakdown,
}

impl Pcg {
    pub fn new(cells: usize) -> Pcg {
        Pcg {
            inv: std::array::from_fn(|_| vec![0.0; cells]),
            r: Field::zeros(cells),
            z: Field::zeros(cells),
            p: Field::zeros(cells),
            q: Field::zeros(cells),
            loose: Vec::new(),
            kept: Vec::new(),
            products: 0,
            coarse: None,
        }
    }

    /// Recomputes the inverse diagonal blocks for the current bond set.
    ///
    /// A block with det ≤ 10⁻⁸ tr² is singular to round-off: its point is held by one bond or
    /// by collinear ones, a mechanism free to swing across them. Its inverse is the
    /// pseudo-inverse B⁺ = B/tr² (B = tr ŷŷᵀ), which acts only along the bonds, and the coarse
    /// correction is kept off it: interpolated from coarse nodes, that correction has a part
    /// across the bonds, where K has no stiffness, and PCG would grow the swing without bound
    /// in the correction (seen on correlated-field beams: 20 000 iterations, a point swung by
    /// 1 mm). Kept off on both sides, M⁻¹ = D⁻¹ + S Z A_c⁻¹ Zᵀ S with S zero on these points:
    /// masking only the prolongation (the previous round's fix) left M⁻¹ unsymmetric, and on
    /// beams with many such points (correlated fields at λ ≥ δ) PCG then stalled at its
    /// iteration limit in the first increment; symmetric, it converges in ~10² iterations.
    pub fn update_diagonal(&mut self, sys: &PdSystem, sw: &mut Sweeps, c: &Constraints) {
        let [a, b, d] = &mut self.inv;
        sw.diagonal(sys, [a, b, d]);
        self.loose.clear();
        for p in 0..a.len() {
            let (fx, fy) = (c.free.x[p], c.free.y[p]);
            let (xx, xy, yy) = (a[p] * fx, b[p] * fx * fy, d[p] * fy);
            let det = xx * yy - xy * xy;
            let tr = xx + yy;
            let both = fx > 0.0 && fy > 0.0;
            let (ixx, ixy, iyy) = if both && tr > 0.0 && det <= 1e-8 * tr * tr {
                self.loose.push(p);
                let t2 = tr * tr;
                (xx / t2, xy / t2, yy / t2)
            } else if both && det > 0.0 {
                (yy / det, -xy / det, xx / det)
            } else {
                (
                    if xx > 0.0 { 1.0 / xx } else { 0.0 },
                    0.0,
                    if yy > 0.0 { 1.0 / yy } else { 0.0 },
                )
            };
            a[p] = ixx;
            b[p] = ixy;
            d[p] = iyy;
        }
    }

    fn precondition(&mut self, sys: &PdSystem, c: &Constraints) {
        let [a, b, d] = &self.inv;
        for p in 0..a.len() {
            let (rx, ry) = (self.r.x[p], self.r.y[p]);
            self.z.x[p] = a[p] * rx + b[p] * ry;
            self.z.y[p] = b[p] * rx + d[p] * ry;
        }
        if let Some(co) = self.coarse.as_mut() {
            self.kept.clear();
            self.kept.extend(
                self.loose
                    .iter()
                    .map(|&p| (self.z.x[p], self.z.y[p], self.r.x[p], self.r.y[p])),
            );
            for &p in &self.loose {
                self.r.x[p] = 0.0;
                self.r.y[p] = 0.0;
            }
            co.correct(sys, c, self.r.r(), self.z.w());
            for (&p, &(x, y, rx, ry)) in self.loose.iter().zip(&self.kept) {
                self.z.x[p] = x;
                self.z.y[p] = y;
                self.r.x[p] = rx;
                self.r.y[p] = ry;
            }
        }
    }

    /// Solves K du = r by PCG, continuing from `du` with `self.r` its residual (masked to the
    /// free set) and `df0` the sum of K du over the load points; `done(n, r, df)` decides
    /// convergence on the current residual, with df that sum now (how far the load-patch force
    /// has moved).
    #[allow(clippy::too_many_arguments)]
    pub fn solve(
        &mut self,
        sys: &PdSystem,
        sw: &mut Sweeps,
        c: &Constraints,
        du: &mut Field,
        max_iterations: u64,
        df0: (f64, f64),
        mut done: impl FnMut(u64, &Field, (f64, f64)) -> bool,
    ) -> (u64, Stop) {
        let mut df = df0;
        if done(0, &self.r, df) {
            return (0, Stop::Converged);
        }
        self.precondition(sys, c);
        self.p.x.copy_from_slice(&self.z.x);
        self.p.y.copy_from_slice(&self.z.y);
        let mut rz = dot(self.r.r(), self.z.r());
        for n in 1..=max_iterations {
            sw.product(sys, self.p.r(), self.q.w());
            self.products += 1;
            let kp = c.fixed[..c.load_points]
                .iter()
                .fold((0.0, 0.0), |(x, y), &(p, _, _)| {
                    (x + self.q.x[p], y + self.q.y[p])
                });
            c.mask(self.q.w());
            let pq = dot(self.p.r(), self.q.r());
            if pq.is_nan() || pq <= 0.0 {
                return (n, Stop::Breakdown);
            }
            let alpha = rz / pq;
            axpy(alpha, self.p.r(), du.w());
            axpy(-alpha, self.q.r(), self.r.w());
            df = (df.0 + alpha * kp.0, df.1 + alpha * kp.1);
            if done(n, &self.r, df) {
                return (n, Stop::Converged);
            }
            self.precondition(sys, c);
            let rz_new = dot(self.r.r(), self.z.r());
            xpby(self.z.r(), rz_new / rz, self.p.w());
            rz = rz_new;
        }
        (max_iterations, Stop::MaxIterations)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{BondRules, HeterogeneitySeed, Lattice, Material};
    use crate::solver::SystemSpec;
    use crate::solver::adr::Prescribed;

    /// PCG needs a symmetric preconditioner: aᵀ M⁻¹ b = bᵀ M⁻¹ a. On a lattice where 60 % of
    /// the bonds are pre-broken (m = 1.5: 8 bonds a point, so about one point in ten is held
    /// by a single bond), with the coarse correction on. Both sides are sums of ~10³ products
    /// of O(1) numbers, so round-off puts them 10⁻¹³ apart at most; masking the coarse
    /// correction on one side only (the previous round's preconditioner) puts them O(1) apart.
    #[test]
    fn the_preconditioner_is_symmetric_with_loose_points() {
        let lattice = Lattice::new(30, 20, 1e-3, 2).unwrap();
        let mut bonds = BondRules::homogeneous();
        bonds.heterogeneity = 0.6;
        bonds.seed = HeterogeneitySeed {
            base_seed: 5,
            seed_index: 0,
        };
        let sys = PdSystem::new(SystemSpec {
            lattice,
            horizon_factor: 1.5,
            material: Material::paper_plate(),
            bonds,
            loads: vec![],
            damping: 0.0,
        })
        .unwrap();
        let fixed: Vec<Prescribed> = (0..20)
            .map(|j| Prescribed {
                i: 0,
                j,
                ux: Some(0.0),
                uy: Some(0.0),
            })
            .collect();
        let c = Constraints::new(&sys, &fixed, 0);
        let mut sw = Sweeps::new(&sys);
        let cells = sys.lattice.cells();
        let mut pcg = Pcg::new(cells);
        pcg.update_diagonal(&sys, &mut sw, &c);
        pcg.coarse = Some(Coarse::new(&sys, &c, 3));
        assert!(pcg.loose.len() >= 20, "{} loose points", pcg.loose.len());
        // Two fixed pseudo-random vectors on the free set.
        let vector = |seed: u64| {
            let mut f = Field::zeros(cells);
            let mut s = seed;
            for v in f.x.iter_mut().chain(f.y.iter_mut()) {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                *v = ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5;
            }
            c.mask(f.w());
            f
        };
        let apply = |pcg: &mut Pcg, v: &Field| {
            pcg.r = v.clone();
            pcg.precondition(&sys, &c);
            pcg.z.clone()
        };
        let (a, b) = (vector(1), vector(2));
        let ma = apply(&mut pcg, &a);
        let mb = apply(&mut pcg, &b);
        let (ab, ba) = (dot(a.r(), mb.r()), dot(b.r(), ma.r()));
        let scale = dot(a.r(), ma.r()).abs().max(dot(b.r(), mb.r()).abs());
        assert!(
            (ab - ba).abs() <= 1e-12 * scale,
            "aᵀM⁻¹b = {ab:.6e}, bᵀM⁻¹a = {ba:.6e} (scale {scale:.3e})"
        );
    }
}
