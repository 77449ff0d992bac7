//! Points held by one bond or by collinear ones: mechanisms of the small-strain stiffness.
//!
//! Why: such a point (pre-broken clusters and crack faces leave many: 70 on the correlated
//! λ = 24 mm beam of `studies/correlation-beam.toml`, seed 2) has no stiffness across its bonds'
//! line at rest, but as soon as its bonds turn, their forces have a part across it (∝ the bond
//! force times the turn, so ∝ d² under a load d). No Newton correction on K can remove that
//! residual: with it in the convergence norm PCG ran to its 20 000-iteration limit at every
//! increment of that beam. Dropping it instead (holding the point across its bonds) leaves
//! reactions that reached 3 % of the beam's peak force there, a spurious support.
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
//! The test is made on the blocks at rest (Σ c ξξᵀ/|ξ|²): at a displaced state the same
//! blocks are singular only to the strain (~10⁻⁶ of their trace) and the tension term of the
//! stiffness makes them regular, so the point would change class with the load.

use crate::model::BondState;
use crate::solver::PdSystem;

/// A point whose motion along `n` has no stiffness at rest; `e` spans what the global solve
/// keeps of it (the bonds' line; zero for a single free component, which is `n`).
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
pub(crate) fn balance(sys: &mut PdSystem, ms: &[Mechanism]) {
    let tiny = 1e-12 * sys.lattice.dx;
    for m in ms {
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
    let l = &sys.lattice;
    let Some((i, j)) = l.cell_of(p) else {
        return (0.0, 0.0);
    };
    let (nx, ny) = (l.nx as isize, l.ny as isize);
    let (mut f, mut k) = (0.0, 0.0);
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
            let dx = s * c.ax + sys.ux[o] - sys.ux[p];
            let dy = s * c.ay + sys.uy[o] - sys.uy[p];
            let r = dx.hypot(dy);
            let t = c.cfl * (r - c.len);
            let cos = (dx * n.0 + dy * n.1) / r;
            f += t * cos;
            k += t / r * (1.0 - cos * cos) + c.cfl * cos * cos;
        }
    }
    (f, k)
}
