//! Equilibrium at a fixed bond set and fixed prescribed displacements: inexact Newton steps on
//! the bond stiffness at the current directions ([`super::kernel`]), each solved by PCG
//! ([`super::pcg`]).
//!
//! Convergence (SPEC §1.7 revision 2): ‖r_free‖₁ ≤ tol · |F_load|, the sum over the free points
//! of the magnitude of their unbalanced force against the resultant on the load patch. Why the
//! 1-norm: the load-patch force of the exact equilibrium differs from the measured one by
//! Σ_i G_i · r_i, where G_i is the patch reaction to a unit force at point i, and |G_i| ≤ 1
//! for a body held by the patch and the supports (a point force is carried by them in shares
//! that sum to it); so the criterion bounds the relative error of the measured force by tol,
//! whatever the lattice size. It implies the per-point (max-norm) criterion, and unlike a
//! 2-norm over all points it cannot hide a coherent residual spread over many points.

use crate::solver::PdSystem;
use crate::solver::quasi_static::breaking::BrokenPair;
use crate::solver::quasi_static::coarse::Coarse;
use crate::solver::quasi_static::constraints::Constraints;
use crate::solver::quasi_static::kernel::Sweeps;
use crate::solver::quasi_static::mechanisms::{balance, hold};
use crate::solver::quasi_static::pcg::{Pcg, Stop};
use crate::solver::quasi_static::recycle::Recycle;
use crate::solver::quasi_static::vector::{Field, sum_points};

/// Share of the tolerance the linear solve aims at, leaving the rest to the O(strain)
/// difference between the stiffness and the exact tangent (the geometric term of compressed
/// bonds, left out).
const LINEAR_SHARE: f64 = 0.5;

/// What one equilibrium solve reached.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Equilibrium {
    pub converged: bool,
    /// ‖r_free‖₁ / reference at the end.
    pub residual: f64,
    /// Σ over the load points of the internal force density (N/m³), x and y.
    pub load_force: (f64, f64),
    /// Elastic energy per unit thickness (J/m) at the end.
    pub elastic: f64,
    /// PCG iterations (one K product each).
    pub iterations: u64,
    /// Residual sweeps (one force pass each).
    pub evaluations: u64,
    /// Whether PCG met a direction of zero stiffness (a free fragment).
    pub breakdown: bool,
}

/// Limits of one solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Limits {
    pub tolerance: f64,
    /// The reference force is at least this (N/m³ summed over the load points), so that a
    /// beam whose force has fallen to zero still has a reachable criterion.
    pub reference_floor: f64,
    pub max_iterations: u64,
    pub max_newton_steps: u32,
}

/// The solver's state for one bond set.
pub(crate) struct Newton {
    pub sw: Sweeps,
    pub pcg: Pcg,
    f: Field,
    du: Field,
    r0: Field,
    /// K du₀ of the recycled start.
    kdu: Field,
    recycle: Recycle,
    /// `f` and `elastic` hold the residual of the current displacements (set after bonds were
    /// removed from a converged state, so the next solve needs no sweep to start).
    current: Option<f64>,
    load: Vec<usize>,
}

fn load_force(c: &Constraints, f: &Field) -> (f64, f64) {
    c.fixed[..c.load_points]
        .iter()
        .fold((0.0, 0.0), |(x, y), &(p, _, _)| (x + f.x[p], y + f.y[p]))
}

fn l1(f: &Field) -> f64 {
    sum_points(f.r(), |x, y| (x * x + y * y).sqrt())
}

impl Newton {
    /// `coarse`: spacing of the coarse grid in cells (0: block Jacobi alone); `recycled`:
    /// corrections kept for the starting projection.
    pub fn new(sys: &PdSystem, c: &Constraints, coarse: usize, recycled: usize) -> Newton {
        let cells = sys.lattice.cells();
        let mut sw = Sweeps::new(sys);
        let mut pcg = Pcg::new(cells);
        pcg.update_diagonal(sys, &mut sw, c);
        if coarse > 0 {
            pcg.coarse = Some(Coarse::new(sys, c, coarse));
        }
        Newton {
            sw,
            pcg,
            f: Field::zeros(cells),
            du: Field::zeros(cells),
            r0: Field::zeros(cells),
            kdu: Field::zeros(if recycled > 0 { cells } else { 0 }),
            recycle: Recycle::new(recycled),
            current: None,
            load: c.fixed[..c.load_points].iter().map(|f| f.0).collect(),
        }
    }

    /// After bonds broke at the last converged state (elastic energy `elastic` there, the
    /// broken bonds' share `energy`): the residual without them, and the preconditioner and
    /// recycled products of the new bond set. `free_changed`: the breaking cut off a fragment,
    /// so the free set shrank and the coarse space and recycled products are rebuilt on it.
    pub fn bonds_changed(
        &mut self,
        sys: &PdSystem,
        c: &Constraints,
        broken: &[BrokenPair],
        (elastic, energy): (f64, f64),
        free_changed: bool,
    ) {
        let l = &sys.lattice;
        for b in broken {
            let pc = &sys.pairs[b.k as usize];
            let p = l.index(b.i as usize, b.j as usize);
            let q = (p as isize + (pc.b * l.width()) as isize + pc.a) as usize;
            self.f.x[p] -= b.force.0;
            self.f.y[p] -= b.force.1;
            self.f.x[q] += b.force.0;
            self.f.y[q] += b.force.1;
        }
        self.current = Some(elastic - energy);
        self.pcg.update_diagonal(sys, &mut self.sw, c);
        if free_changed {
            if let Some(co) = self.pcg.coarse.as_mut() {
                *co = Coarse::new(sys, c, co.spacing());
            }
            self.recycle.clear();
            return;
        }
        if let Some(co) = self.pcg.coarse.as_mut() {
            co.remove(sys, c, broken);
        }
        self.recycle.bonds_broken(sys, &c.free, broken);
    }

    /// Forgets the residual kept by [`Newton::bonds_changed`] (the displacements changed).
    pub fn displacements_changed(&mut self) {
        self.current = None;
    }

    /// Iterates from the current displacements (prescribed values applied) to equilibrium.
    /// The last residual sweep is at the returned state, so its flags tell which bonds are
    /// over-stretched there.
    pub fn solve(&mut self, sys: &mut PdSystem, c: &Constraints, lim: &Limits) -> Equilibrium {
        c.apply(sys);
        let mut out = Equilibrium {
            converged: false,
            residual: f64::INFINITY,
            load_force: (0.0, 0.0),
            elastic: 0.0,
            iterations: 0,
            evaluations: 0,
            breakdown: false,
        };
        for step in 0..=lim.max_newton_steps {
            match self.current.take() {
                Some(e) if step == 0 => out.elastic = e,
                _ => {
                    out.elastic = self.sw.residual(sys, self.f.w());
                    out.evaluations += 1;
                }
            }
            out.load_force = load_force(c, &self.f);
            let reference = lim
                .reference_floor
                .max(out.load_force.0.hypot(out.load_force.1));
            self.pcg.r.x.copy_from_slice(&self.f.x);
            self.pcg.r.y.copy_from_slice(&self.f.y);
            c.mask(self.pcg.r.w());
            let norm = l1(&self.pcg.r);
            out.residual = if reference > 0.0 {
                norm / reference
            } else {
                norm
            };
            if !out.residual.is_finite() {
                return out;
            }
            if out.residual <= lim.tolerance {
                out.converged = true;
                return out;
            }
            if step == lim.max_newton_steps || out.iterations >= lim.max_iterations {
                return out;
            }
            if step > 0 && self.pcg.follows_load() {
                self.pcg.refresh(sys, &mut self.sw, c);
                out.evaluations += 1;
            }
            // The mechanisms' residual across their bonds is theirs to balance (after the
            // update below), not the global solve's.
            self.pcg.hold_residual();
            // K du = r; the load force moves by −(K du) on the load points, tracked in PCG.
            self.du.fill(0.0);
            self.r0.x.copy_from_slice(&self.pcg.r.x);
            self.r0.y.copy_from_slice(&self.pcg.r.y);
            let mut df0 = self
                .recycle
                .project(&mut self.pcg.r, &mut self.du, &self.load);
            if !self.recycle.is_empty() {
                // The recycled products are of earlier stiffnesses (K follows the bonds'
                // directions): the projected start's residual with the current one, one
                // product.
                self.sw.product(sys, self.du.r(), self.kdu.w());
                out.iterations += 1;
                df0 = load_force(c, &self.kdu);
                c.mask(self.kdu.w());
                hold(&self.pcg.mechanisms, self.kdu.w());
                for (r, (a, b)) in [
                    (&mut self.pcg.r.x, (&self.r0.x, &self.kdu.x)),
                    (&mut self.pcg.r.y, (&self.r0.y, &self.kdu.y)),
                ] {
                    for ((r, a), b) in r.iter_mut().zip(a).zip(b) {
                        *r = a - b;
                    }
                }
            }
            let target = LINEAR_SHARE * lim.tolerance;
            let budget = lim.max_iterations - out.iterations;
            let (n, stop) = self.pcg.solve(
                sys,
                &mut self.sw,
                c,
                &mut self.du,
                budget,
                df0,
                |_, r, df| {
                    let f = (out.load_force.0 - df.0, out.load_force.1 - df.1);
                    l1(r) <= target * lim.reference_floor.max(f.0.hypot(f.1))
                },
            );
            out.iterations += n;
            out.breakdown |= stop == Stop::Breakdown;
            // K du = r0 − r (the recursive residual of the linear model).
            for (a, b) in [
                (&mut self.r0.x, &self.pcg.r.x),
                (&mut self.r0.y, &self.pcg.r.y),
            ] {
                for (a, b) in a.iter_mut().zip(b) {
                    *a -= b;
                }
            }
            self.recycle.push(&self.du, &self.r0);
            for (u, d) in [(&mut sys.ux, &self.du.x), (&mut sys.uy, &self.du.y)] {
                for (u, d) in u.iter_mut().zip(d) {
                    *u += d;
                }
            }
            balance(sys, &mut self.pcg.mechanisms);
            sys.forces_current = false;
        }
        out
    }
}
