//! Points held by one bond or by collinear ones: mechanisms of the small-strain stiffness.
//!
//! Why: such a point (pre-broken clusters and crack faces leave many: 70 on the correlated
//! λ = 24 mm beam of `studies/correlation-beam.toml`, seed 2) has no stiffness across its bonds'
//! line at rest, nor in the tangent when they are compressed or slack (the tangent keeps the
//! geometric term only for stretched bonds, [`super::kernel`]), but as soon as its bonds turn,
//! their forces have a part across it (∝ the bond force times the turn). No Newton correction
//! on K can remove that residual: with it in the convergence norm PCG ran to its
//! 20 000-iteration limit at every increment of that beam. Dropping it instead (holding the
//! point across its bonds) leaves reactions that reached 3 % of the beam's peak force there, a
//! spurious support.
//!
//! So the global solve works on the rest of the degrees of freedom (the residual and K's
//! products projected onto the bonds' line e at these points, [`hold`]), and each such point
//! is brought to equilibrium across its bonds by Newton steps on its own displacement with
//! its neighbours where they are ([`balance`]), on the exact tangent of its bonds across n:
//! K_n = Σ [T/r (1 − (ŷ·n)²) + c (ŷ·n)²] (T = c (r − |ξ|) the bond force, ŷ the bond's
//! direction, r its length, c the stiffness per unit of extension). In compression K_n < 0:
//! the aligned position is an equilibrium, unstable, and Newton finds it as it finds the
//! stable one. The convergence test sees the whole residual, across components included.
//!
//! Which points are mechanisms is told on the stiffness blocks now (det ≤ 10⁻⁸ tr²), which
//! [`super::pcg::Pcg::refresh`] recomputes at each Newton step while the bond set holds a point
//! by collinear bonds: a collinear point in tension is stiff across its bonds by the tension
//! term, which the global solve then handles on the exact block (refreshed, it follows the
//! load); only the ones without that tension (compressed or slack) are balanced here. Told
//! once on the blocks at rest instead (a version not landed), tensioned points were balanced
//! here too, by the local balance and the global solve in turn: Newton steps of 600–2 700 PCG
//! iterations, and four of the ten λ = 24 mm beams not done in 30 min. Their line e is re-taken
//! from the bonds' current directions at each balance (and used by [`hold`] from then on):
//! after a crack passes, the bonds of such a point turn by far more than the strain.

use crate::model::BondState;
use crate::solver::PdSystem;
use crate::solver::force::PairCoef;

/// A point whose motion along `n` has no stiffness now; `e` spans what the global solve keeps
/// of it (the bonds' line; zero for a single free component, which is `n`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Mechanism {
    /// Padded index.
    pub p: usize,
    pub e: (f64, f64),
    pub n: (f64, f64),
}

/// v ← (v·e) e at each mechanism: the global solve's share of its residual or product.
pub(crate) fn hold(ms: &[Mechanism], v: [&mut [f64]; 2]) {
    let [x, y] = v;
    for m in ms {
        let along = x[m.p] * m.e.0 + y[m.p] * m.e.1;
        x[m.p] = along * m.e.0;
        y[m.p] = along * m.e.1;
    }
}

/// Newton steps at each mechanism along n on its own displacement, its neighbours fixed,
/// until the step is below 10⁻¹² of the spacing (at most 8). One pass over each point's bonds
/// per step: ~10² points × 2·28 bonds, nothing against a force pass.
pub(crate) fn balance(sys: &mut PdSystem, ms: &mut [Mechanism]) {
    let tiny = 1e-12 * sys.lattice.dx;
    for m in ms.iter_mut() {
        // The line moves with the bonds (post-crack rotations turn them by far more than the
        // strain): balancing across the line at rest fed the global residual (9ec4c4f: 9 of 38
        // correlated beams kept unconverged equilibria after load-step cuts).
        if m.e != (0.0, 0.0)
            && let Some(e) = current_line(sys, m.p)
        {
            m.e = e;
            m.n = (-e.1, e.0);
        }
        for _ in 0..8 {
            let (f, k) = across(sys, m.p, m.n);
            // K_n = 0: a point whose bonds carry no force and lie along n (nothing to solve).
            if k == 0.0 || !k.is_finite() {
                break;
            }
            let w = f / k;
            sys.ux[m.p] += w * m.n.0;
            sys.uy[m.p] += w * m.n.1;
            if w.abs() <= tiny {
                break;
            }
        }
    }
    sys.forces_current = false;
}

/// The force on padded point `p` along `n` from its intact bonds, and its stiffness
/// −dF_n/dw against a move w n of the point alone.
fn across(sys: &PdSystem, p: usize, n: (f64, f64)) -> (f64, f64) {
    let (mut f, mut k) = (0.0, 0.0);
    intact_bonds(sys, p, |dx, dy, c| {
        let r = dx.hypot(dy);
        let t = c.cfl * (r - c.len);
        let cos = (dx * n.0 + dy * n.1) / r;
        f += t * cos;
        k += t / r * (1.0 - cos * cos) + c.cfl * cos * cos;
    });
    (f, k)
}

/// The bonds' line now: the dominant direction of Σ c ŷŷᵀ over the point's intact bonds at
/// their current directions ŷ (θ = ½ atan2(2b, a − d) of that 2×2 sum); `None` without bonds.
fn current_line(sys: &PdSystem, p: usize) -> Option<(f64, f64)> {
    let (mut a, mut b, mut d) = (0.0, 0.0, 0.0);
    intact_bonds(sys, p, |dx, dy, c| {
        let w = c.cfl / (dx * dx + dy * dy);
        a += w * dx * dx;
        b += w * dx * dy;
        d += w * dy * dy;
    });
    if a + d <= 0.0 {
        return None;
    }
    let theta = 0.5 * (2.0 * b).atan2(a - d);
    Some((theta.cos(), theta.sin()))
}

/// Calls `visit(dx, dy, coef)` for each intact bond of padded point `p`, (dx, dy) the bond's
/// current vector from p to its other end.
fn intact_bonds(sys: &PdSystem, p: usize, mut visit: impl FnMut(f64, f64, &PairCoef)) {
    let l = &sys.lattice;
    let Some((i, j)) = l.cell_of(p) else {
        return;
    };
    let (nx, ny) = (l.nx as isize, l.ny as isize);
    for (kk, c) in sys.pairs.iter().enumerate() {
        // p as the bond's first end (the other at +ξ), then as its second (the other at −ξ).
        for sign in [1isize, -1] {
            let (oi, oj) = (i as isize + sign * c.a, j as isize + sign * c.b as isize);
            if oi < 0 || oj < 0 || oi >= nx || oj >= ny {
                continue;
            }
            let (oi, oj) = (oi as usize, oj as usize);
            let (si, sj) = if sign > 0 { (i, j) } else { (oi, oj) };
            if sys.bond_state(kk, si, sj) == BondState::Broken {
                continue;
            }
            let o = l.index(oi, oj);
            let s = sign as f64;
            visit(
                s * c.ax + sys.ux[o] - sys.ux[p],
                s * c.ay + sys.uy[o] - sys.uy[p],
                c,
            );
        }
    }
}
