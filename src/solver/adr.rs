//! Adaptive dynamic relaxation (Kilic & Madenci 2010) for quasi-static runs, SPEC §1.7: the
//! reference the quasi-static driver (`solver::quasi_static`, its `Method::Adr`) is compared
//! against. What it does:
//!
//! The static equilibrium F(u) = 0 is reached as the steady state of a damped fictitious
//! dynamics with Δt = 1:
//! - fictitious diagonal density λ_i = ½ Σ_j V_j c/|ξ| (the same for x and y). This is NOT
//!   Kilic–Madenci's bound ¼ Δt² Σ_j |K_ij|: for a row of the bond stiffness matrix
//!   K = Σ c V/|ξ| ξ̂ξ̂ᵀ that bound is ¼ Σ_j c V/|ξ| (2ξ̂ₓ² + |ξ̂ₓξ̂ᵧ|), and ½ Σ c V/|ξ| is 1.62×
//!   it for an interior point (quadratic kernel, m = 6, with volume correction): safe for
//!   stability, slower by about √1.62 ≈ 1.27 in iterations;
//! - damping c_n = 2 √(uᵀ ¹K u / uᵀu) with the local diagonal stiffness
//!   ¹K_ii = −(F_iⁿ − F_iⁿ⁻¹)/(λ_i Δt v_iⁿ⁻½), computed as ONE global value per iteration from
//!   sums taken band by band in a fixed order (never per thread or chunk, so results do not
//!   change with the thread count); c_n = 0 when the ratio is ≤ 0, capped below 2. The
//!   denominator uᵀu runs over every point, the prescribed ones included (whose velocity is 0
//!   and which add nothing to the numerator), which lowers c_n when the prescribed
//!   displacements are large against the free ones;
//! - vⁿ⁺½ = ((2 − c_n Δt) vⁿ⁻½ + 2Δt Fⁿ/λ)/(2 + c_n Δt), uⁿ⁺¹ = uⁿ + Δt vⁿ⁺½.
//!
//! Each iteration is a force pass of the dynamic loop, so a bond breaks in the fictitious
//! iterations (and on an extrapolated starting state) as soon as its stretch reaches s0: the
//! crack depends on the relaxation path. The fictitious damping removes energy; a quasi-static
//! run reports it apart ("damped energy"), not as balance error.
//!
//! Prescribed displacements (load patch, supports) are held fixed; their forces are the
//! reactions. An increment is converged when ‖F_free‖₂ ≤ tol · ‖F_fixed, b‖₂: a 2-norm over all
//! free points against one over the few prescribed ones, so a residual spread coherently over N
//! points passes with √N·tol of the reactions (issue 15).
//!
//! All of this state lives here and is allocated only by quasi-static scenes: a dynamic run
//! carries none of it.

use crate::solver::PdSystem;
use rayon::prelude::*;

/// A prescribed displacement of one point: `None` leaves that component free.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prescribed {
    /// Column of the point.
    pub i: usize,
    /// Row of the point.
    pub j: usize,
    /// Prescribed u_x, m (None: free).
    pub ux: Option<f64>,
    /// Prescribed u_y, m (None: free).
    pub uy: Option<f64>,
}

/// Upper bound of c_n (SPEC §1.7: capped below 2).
const C_MAX: f64 = 1.99;

/// The ADR state of a quasi-static run.
pub struct Relaxation {
    lambda: Vec<f64>,
    fx_prev: Vec<f64>,
    fy_prev: Vec<f64>,
    /// (padded index, prescribed ux, prescribed uy).
    fixed: Vec<(usize, Option<f64>, Option<f64>)>,
    started: bool,
    /// The displacements of the last equilibrium, for [`Relaxation::predict`].
    last: Option<(Vec<f64>, Vec<f64>)>,
    /// Iterations done so far, over all increments.
    pub iterations: u64,
}

/// What one relaxed increment reached.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Relaxed {
    /// Iterations of this increment.
    pub iterations: u64,
    /// The relative residual reached.
    pub residual: f64,
    /// Whether it reached the tolerance.
    pub converged: bool,
}

impl Relaxation {
    /// The ADR state of `sys` with the prescribed points `fixed`.
    pub fn new(sys: &PdSystem, fixed: &[Prescribed]) -> Relaxation {
        let l = &sys.lattice;
        // Absent cells keep λ = 1: they carry no force and never move.
        let mut lambda = vec![1.0; l.cells()];
        for (c, s) in sys.stiffness_sums().iter().enumerate() {
            if *s > 0.0 {
                lambda[l.index(c % l.nx, c / l.nx)] = 0.5 * s;
            }
        }
        Relaxation {
            lambda,
            fx_prev: vec![0.0; l.cells()],
            fy_prev: vec![0.0; l.cells()],
            fixed: fixed
                .iter()
                .map(|p| (l.index(p.i, p.j), p.ux, p.uy))
                .collect(),
            started: false,
            last: None,
            iterations: 0,
        }
    }

    /// Starts the next increment from a linear extrapolation of the last two equilibria,
    /// u ← uⁿ + (uⁿ − uⁿ⁻¹), when `extrapolate`, and remembers uⁿ either way.
    ///
    /// Why: while the response of a displacement-controlled loading is close to linear, u is
    /// nearly proportional to the prescribed displacement, so the extrapolation is the next
    /// equilibrium up to second-order terms and ADR converges in tens of iterations instead of
    /// the ~1000 a disturbance of the load patch needs to diffuse across the body. The caller
    /// decides when that holds; the beam extrapolates while its force still rises (up to the
    /// peak, scattered bond breaks of a heterogeneous beam included) and not after it, where the
    /// crack grows and the path must be relaxed from the last equilibrium. Call it after an
    /// increment converged and before [`Relaxation::prescribe`] of the next.
    pub fn predict(&mut self, sys: &mut PdSystem, extrapolate: bool) {
        let Some((px, py)) = &mut self.last else {
            self.last = Some((sys.ux.clone(), sys.uy.clone()));
            return;
        };
        // In place: the previous equilibrium becomes uⁿ, the field 2uⁿ − uⁿ⁻¹ (or stays uⁿ).
        for (u, prev) in [(&mut sys.ux, px), (&mut sys.uy, py)] {
            for (u, prev) in u.iter_mut().zip(prev.iter_mut()) {
                let now = *u;
                if extrapolate {
                    *u = now + (now - *prev);
                }
                *prev = now;
            }
        }
        sys.forces_current = false;
    }

    /// Changes the prescribed values (same points, same components), e.g. the next increment.
    pub fn prescribe(
        &mut self,
        sys: &mut PdSystem,
        ux: impl Fn(usize) -> Option<f64>,
        uy: impl Fn(usize) -> Option<f64>,
    ) {
        for (n, f) in self.fixed.iter_mut().enumerate() {
            if f.1.is_some() {
                f.1 = ux(n);
            }
            if f.2.is_some() {
                f.2 = uy(n);
            }
        }
        self.apply(sys);
    }

    fn apply(&self, sys: &mut PdSystem) {
        for &(p, ux, uy) in &self.fixed {
            if let Some(u) = ux {
                sys.ux[p] = u;
                sys.vx[p] = 0.0;
            }
            if let Some(u) = uy {
                sys.uy[p] = u;
                sys.vy[p] = 0.0;
            }
        }
        sys.forces_current = false;
    }

    /// Sum over the prescribed points of the internal force density in y (N/m³), i.e. minus the
    /// reaction, for the points selected by `which`.
    pub fn force_y(&self, sys: &PdSystem, which: impl Fn(usize) -> bool) -> f64 {
        self.fixed
            .iter()
            .enumerate()
            .filter(|(n, _)| which(*n))
            .map(|(_, f)| sys.fy[f.0])
            .sum()
    }

    /// The same in x.
    pub fn force_x(&self, sys: &PdSystem, which: impl Fn(usize) -> bool) -> f64 {
        self.fixed
            .iter()
            .enumerate()
            .filter(|(n, _)| which(*n))
            .map(|(_, f)| sys.fx[f.0])
            .sum()
    }

    /// Iterates until the residual criterion holds or `max_iterations` is reached.
    pub fn relax(&mut self, sys: &mut PdSystem, tol: f64, max_iterations: u64) -> Relaxed {
        let mut residual = f64::INFINITY;
        for n in 0..max_iterations {
            residual = self.iterate(sys);
            if !residual.is_finite() {
                return Relaxed {
                    iterations: n + 1,
                    residual,
                    converged: false,
                };
            }
            if residual <= tol {
                return Relaxed {
                    iterations: n + 1,
                    residual,
                    converged: true,
                };
            }
        }
        Relaxed {
            iterations: max_iterations,
            residual,
            converged: false,
        }
    }

    /// One ADR iteration; returns the relative residual of the forces it started from.
    fn iterate(&mut self, sys: &mut PdSystem) -> f64 {
        self.apply(sys);
        sys.compute_forces();
        // Reactions and residual: the fixed components' forces are reactions, not residual.
        let mut fixed_sq = 0.0;
        for &(p, ux, uy) in &self.fixed {
            if ux.is_some() {
                fixed_sq += sys.fx[p] * sys.fx[p];
            }
            if uy.is_some() {
                fixed_sq += sys.fy[p] * sys.fy[p];
            }
        }
        let load_sq: f64 = sys
            .loads
            .iter()
            .flatten()
            .map(|&(_, bx, by)| bx * bx + by * by)
            .sum();
        let mut fx_fixed = Vec::with_capacity(self.fixed.len());
        for &(p, ux, uy) in &self.fixed {
            fx_fixed.push((sys.fx[p], sys.fy[p]));
            if ux.is_some() {
                sys.fx[p] = 0.0;
            }
            if uy.is_some() {
                sys.fy[p] = 0.0;
            }
        }
        let g = sys.grid;
        let chunk = g.band_rows * g.width;
        let off = g.pad * g.width;
        let first = !self.started;
        // Global sums of the damping estimate and the residual, band by band in order.
        let sums: Vec<(f64, f64, f64)> = {
            let (lambda, fxp, fyp) = (&self.lambda, &self.fx_prev, &self.fy_prev);
            let (ux, uy, vx, vy, fx, fy) = (&sys.ux, &sys.uy, &sys.vx, &sys.vy, &sys.fx, &sys.fy);
            (0..sys.bands.len())
                .into_par_iter()
                .map(|b| {
                    let lo = off + b * chunk;
                    let hi = (lo + chunk).min(off + g.ny * g.width);
                    let (mut num, mut den, mut res) = (0.0, 0.0, 0.0);
                    for p in lo..hi {
                        res += fx[p] * fx[p] + fy[p] * fy[p];
                        if first {
                            continue;
                        }
                        for (u, v, f, f0) in
                            [(ux[p], vx[p], fx[p], fxp[p]), (uy[p], vy[p], fy[p], fyp[p])]
                        {
                            if v != 0.0 {
                                let k = -(f - f0) / (lambda[p] * v);
                                num += u * k * u;
                            }
                            den += u * u;
                        }
                    }
                    (num, den, res)
                })
                .collect()
        };
        let (mut num, mut den, mut res) = (0.0, 0.0, 0.0);
        for (a, b, c) in sums {
            num += a;
            den += b;
            res += c;
        }
        let cn = if den > 0.0 && num > 0.0 {
            (2.0 * (num / den).sqrt()).min(C_MAX)
        } else {
            0.0
        };
        // Velocity and displacement update, per band.
        {
            let lambda = &self.lambda;
            let (fx, fy) = (&sys.fx, &sys.fy);
            (
                PdSystem::interior(&mut sys.ux, &g).par_chunks_mut(chunk),
                PdSystem::interior(&mut sys.uy, &g).par_chunks_mut(chunk),
                PdSystem::interior(&mut sys.vx, &g).par_chunks_mut(chunk),
                PdSystem::interior(&mut sys.vy, &g).par_chunks_mut(chunk),
            )
                .into_par_iter()
                .enumerate()
                .for_each(|(b, (ux, uy, vx, vy))| {
                    let lo = off + b * chunk;
                    for k in 0..ux.len() {
                        let p = lo + k;
                        let inv = 1.0 / lambda[p];
                        if first {
                            vx[k] = 0.5 * fx[p] * inv;
                            vy[k] = 0.5 * fy[p] * inv;
                        } else {
                            vx[k] = ((2.0 - cn) * vx[k] + 2.0 * fx[p] * inv) / (2.0 + cn);
                            vy[k] = ((2.0 - cn) * vy[k] + 2.0 * fy[p] * inv) / (2.0 + cn);
                        }
                        ux[k] += vx[k];
                        uy[k] += vy[k];
                    }
                });
        }
        self.started = true;
        std::mem::swap(&mut self.fx_prev, &mut sys.fx);
        std::mem::swap(&mut self.fy_prev, &mut sys.fy);
        // sys.f* now holds stale forces (overwritten by the next force pass); keep the
        // reactions of this iteration readable at the fixed points.
        for (&(p, _, _), &(fx, fy)) in self.fixed.iter().zip(&fx_fixed) {
            sys.fx[p] = fx;
            sys.fy[p] = fy;
        }
        self.iterations += 1;
        let reference = fixed_sq + load_sq;
        if reference > 0.0 {
            (res / reference).sqrt()
        } else {
            res.sqrt()
        }
    }
}
