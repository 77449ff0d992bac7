//! Preconditioned conjugate gradients on the small-strain stiffness K of the free degrees of
//! freedom. Preconditioner: the 2×2 diagonal blocks of K (block Jacobi) plus, when present, the
//! coarse correction of [`super::coarse`] (additive two-level: M⁻¹ = D⁻¹ + Z A_c⁻¹ Zᵀ, SPD).

use crate::solver::PdSystem;
use crate::solver::quasi_static::coarse::Coarse;
use crate::solver::quasi_static::constraints::Constraints;
use crate::solver::quasi_static::kernel::Sweeps;
use crate::solver::quasi_static::mechanisms::{Mechanism, hold};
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
    /// The free components without stiffness now ([`super::mechanisms`]).
    pub mechanisms: Vec<Mechanism>,
    /// The blocks at rest of the bond set.
    rest: [Vec<f64>; 3],
    /// Whether some free point is held by one bond or collinear ones at rest.
    collinear: bool,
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
            mechanisms: Vec::new(),
            rest: std::array::from_fn(|_| vec![0.0; cells]),
            collinear: false,
            kept: Vec::new(),
            products: 0,
            coarse: None,
        }
    }

    /// After the bond set changed: the blocks at rest, which tell the points held by one bond or
    /// by collinear ones (det ≤ 10⁻⁸ tr² at rest, whatever the load), then [`Pcg::refresh`].
    pub fn update_diagonal(&mut self, sys: &PdSystem, sw: &mut Sweeps, c: &Constraints) {
        let [ra, rb, rd] = &mut self.rest;
        sw.rest_diagonal(sys, [ra, rb, rd]);
        self.collinear = (0..ra.len()).any(|p| {
            let (fx, fy) = (c.free.x[p], c.free.y[p]);
            let (xx, xy, yy) = (ra[p] * fx, rb[p] * fx * fy, rd[p] * fy);
            let tr = xx + yy;
            if fx > 0.0 && fy > 0.0 {
                tr > 0.0 && xx * yy - xy * xy <= 1e-8 * tr * tr
            } else {
                (fx > 0.0 && xx <= 0.0) || (fy > 0.0 && yy <= 0.0)
            }
        });
        self.refresh(sys, sw, c);
    }

    /// Whether the blocks follow the load ([`Pcg::refresh`] at each Newton step): where a point
    /// is held by collinear bonds its stiffness across them is the tension term alone,
    /// ∝ the bond force, which every load step changes. (With the blocks of the last bond-set
    /// change and the mechanisms told at rest, a version not landed, the correlated
    /// λ = 24 mm beams of `studies/correlation-beam.toml` ran Newton steps of 600–2 700 PCG
    /// iterations; refreshed, all ten finish.) Elsewhere the material term dominates and the
    /// blocks of the last bond-set change are kept: a sweep saved per Newton step, and the
    /// iterates of a preconditioner that does not depend on the load.
    pub fn follows_load(&self) -> bool {
        self.collinear
    }

    /// Recomputes the inverse diagonal blocks at the current displacements, and which points
    /// are mechanisms ([`super::mechanisms`]).
    ///
    /// A point whose block now has det ≤ 10⁻⁸ tr² is held by one bond or by collinear ones
    /// along e (its dominant direction) with no tension to stiffen it across: a mechanism. Its
    /// inverse is e eᵀ / (eᵀBe) (it acts only along the bonds), and the coarse correction is
    /// kept off it: interpolated from coarse nodes, that correction has a part across the bonds
    /// and PCG would grow the swing without bound (seen on correlated-field beams: 20 000
    /// iterations, a point swung by 1 mm). Kept off on both sides, M⁻¹ = D⁻¹ + S Z A_c⁻¹ Zᵀ S
    /// with S zero on these points, so M⁻¹ stays symmetric (masked on one side only, PCG
    /// stalled at its limit). A single free component with no stiffness at rest (a support
    /// point held by vertical bonds) is a mechanism too.
    pub fn refresh(&mut self, sys: &PdSystem, sw: &mut Sweeps, c: &Constraints) {
        let [a, b, d] = &mut self.inv;
        sw.diagonal(sys, [a, b, d]);
        let [ra, _, rd] = &self.rest;
        self.loose.clear();
        self.mechanisms.clear();
        for p in 0..a.len() {
            let (fx, fy) = (c.free.x[p], c.free.y[p]);
            let (xx, xy, yy) = (a[p] * fx, b[p] * fx * fy, d[p] * fy);
            let (det, tr) = (xx * yy - xy * xy, xx + yy);
            let both = fx > 0.0 && fy > 0.0;
            let (ixx, ixy, iyy) = if both && tr > 0.0 && det <= 1e-8 * tr * tr {
                let e = (
                    (xx / tr).max(0.0).sqrt(),
                    (yy / tr).max(0.0).sqrt().copysign(xy),
                );
                self.loose.push(p);
                self.mechanisms.push(Mechanism {
                    p,
                    e,
                    n: (-e.1, e.0),
                });
                let k = e.0 * e.0 * xx + 2.0 * e.0 * e.1 * xy + e.1 * e.1 * yy;
                let w = if k > 0.0 { 1.0 / k } else { 0.0 };
                (w * e.0 * e.0, w * e.0 * e.1, w * e.1 * e.1)
            } else if both && det > 0.0 {
                (yy / det, -xy / det, xx / det)
            } else {
                // One free component, or none: a mechanism where it has no stiffness at rest.
                let (hx, hy) = (fx > 0.0 && ra[p] <= 0.0, fy > 0.0 && rd[p] <= 0.0);
                if hx || hy {
                    self.mechanisms.push(Mechanism {
                        p,
                        e: (0.0, 0.0),
                        n: if hx { (1.0, 0.0) } else { (0.0, 1.0) },
                    });
                }
                (
                    if xx > 0.0 && !hx { 1.0 / xx } else { 0.0 },
                    0.0,
                    if yy > 0.0 && !hy { 1.0 / yy } else { 0.0 },
                )
            };
            a[p] = ixx;
            b[p] = ixy;
            d[p] = iyy;
        }
    }

    /// The global solve's share of the residual at the mechanisms ([`hold`]).
    pub fn hold_residual(&mut self) {
        hold(&self.mechanisms, self.r.w());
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
        // At a mechanism the solve lives on its line e (`hold` on r and K p), which the last
        // balance re-took from the bonds, while its block's inverse acts along the line of the
        // last refresh: projecting z keeps the search in that subspace, so PCG works on P K P
        // with P M⁻¹ P, symmetric.
        hold(&self.mechanisms, self.z.w());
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
            hold(&self.mechanisms, self.q.w());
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

    /// The points (0, 0..ny), clamped.
    fn left_column(ny: usize) -> Vec<Prescribed> {
        (0..ny)
            .map(|j| Prescribed {
                i: 0,
                j,
                ux: Some(0.0),
                uy: Some(0.0),
            })
            .collect()
    }

    /// PCG needs a symmetric preconditioner: aᵀ M⁻¹ b = bᵀ M⁻¹ a. On a lattice where 60 % of
    /// the bonds are pre-broken (m = 1.5: 8 bonds a point, so about one point in ten is held
    /// by a single bond), with the coarse correction on. Both sides are sums of ~10³ products
    /// of O(1) numbers, so round-off puts them 10⁻¹³ apart at most; masking the coarse
    /// correction on one side only (restriction or prolongation, not both) puts them O(1)
    /// apart.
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
        let fixed = left_column(20);
        let c = Constraints::new(&sys, &fixed, 0);
        let mut sw = Sweeps::new(&sys);
        let cells = sys.lattice.cells();
        let mut pcg = Pcg::new(cells);
        pcg.update_diagonal(&sys, &mut sw, &c);
        pcg.coarse = Some(Coarse::new(&sys, &c, 3));
        assert!(pcg.loose.len() >= 20, "{} loose points", pcg.loose.len());
        assert!(pcg.follows_load());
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

    /// The blocks follow the load only where some point is held by collinear bonds: on an
    /// intact lattice (δ = 2Δx, bonds in every direction) no point is, nothing is a mechanism,
    /// and the blocks of the bond set are kept (the path of such beams unchanged); two short
    /// cuts just above and below a row of points leave those held by their horizontal bonds
    /// alone, which makes them mechanisms at rest.
    #[test]
    fn the_blocks_follow_the_load_only_where_a_point_is_held_by_collinear_bonds() {
        let lattice = Lattice::new(12, 8, 1e-3, 2).unwrap();
        let fixed = left_column(8);
        let build = |cut: bool| {
            let mut bonds = BondRules::homogeneous();
            if cut {
                // Points (4..=8, 4), at ((i + ½)Δx, 4.5Δx): every bond of theirs with a vertical
                // part crosses one of these segments.
                let (x0, x1, y) = (4.0e-3, 9.0e-3, 4.5e-3);
                bonds.cuts = [y + 0.3e-3, y - 0.3e-3]
                    .map(|y| crate::model::Segment {
                        a: (x0, y),
                        b: (x1, y),
                    })
                    .to_vec();
            }
            PdSystem::new(SystemSpec {
                lattice: lattice.clone(),
                horizon_factor: 2.0,
                material: Material::paper_plate(),
                bonds,
                loads: vec![],
                damping: 0.0,
            })
            .unwrap()
        };
        for cut in [false, true] {
            let sys = build(cut);
            let c = Constraints::new(&sys, &fixed, 0);
            let mut sw = Sweeps::new(&sys);
            let mut pcg = Pcg::new(sys.lattice.cells());
            pcg.update_diagonal(&sys, &mut sw, &c);
            assert_eq!(pcg.follows_load(), cut, "cut {cut}");
            assert_eq!(
                pcg.mechanisms.is_empty(),
                !cut,
                "cut {cut}: {:?}",
                pcg.mechanisms
            );
        }
    }
}
