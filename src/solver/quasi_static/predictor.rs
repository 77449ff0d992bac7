//! The starting guess of an increment, from the last equilibria.
//!
//! For a fixed bond set and supports at rest, the equilibrium is an analytic function of the
//! prescribed displacement d through u(0) = 0: u(d) = a d + b d² + O(d³), the d² term from the
//! geometric nonlinearity of eq 9 (of relative size ≈ strain). With two equilibria of the same
//! bond set the quadratic through the origin is fitted, which leaves an O(d³) error; with one
//! (bonds broke at the last increment) the last equilibrium is scaled by d/d_n, exact for the
//! small-strain response. The guess only sets where Newton starts: equilibrium and breaking
//! are decided at the converged state, not here.

use crate::solver::PdSystem;
use crate::solver::quasi_static::vector::Field;

pub(crate) struct Predictor {
    /// The last equilibrium and its displacement.
    last: Option<(f64, Field)>,
    /// The one before, when it had the same bond set as `last`.
    before: Option<(f64, Field)>,
    spare: Option<Field>,
}

impl Predictor {
    pub fn new() -> Predictor {
        Predictor {
            last: None,
            before: None,
            spare: None,
        }
    }

    /// Remembers the equilibrium at `d`; `same_bonds`: no bond broke since the last one.
    pub fn record(&mut self, sys: &PdSystem, d: f64, same_bonds: bool) {
        let mut f = self
            .spare
            .take()
            .unwrap_or_else(|| Field::zeros(sys.ux.len()));
        f.x.copy_from_slice(&sys.ux);
        f.y.copy_from_slice(&sys.uy);
        let old = self.last.replace((d, f));
        let dropped = if same_bonds {
            std::mem::replace(&mut self.before, old)
        } else {
            self.before.take().or(old)
        };
        if let Some((_, f)) = dropped {
            self.spare = Some(f);
        }
    }

    /// Writes the last equilibrium back (zero before the first).
    pub fn restore(&self, sys: &mut PdSystem) {
        match &self.last {
            Some((_, u)) => {
                sys.ux.copy_from_slice(&u.x);
                sys.uy.copy_from_slice(&u.y);
            }
            None => {
                sys.ux.fill(0.0);
                sys.uy.fill(0.0);
            }
        }
        sys.forces_current = false;
    }

    /// Writes the guess for displacement `d` into the system.
    pub fn predict(&self, sys: &mut PdSystem, d: f64) {
        match (&self.last, &self.before) {
            (Some((d2, u2)), Some((d1, u1))) => {
                // u(d) = a d + b d² through (d1, u1) and (d2, u2).
                let (d1, d2) = (*d1, *d2);
                let c1 = d * (d - d2) / (d1 * (d1 - d2));
                let c2 = d * (d - d1) / (d2 * (d2 - d1));
                for (u, (a, b)) in sys.ux.iter_mut().zip(u1.x.iter().zip(&u2.x)) {
                    *u = c1 * a + c2 * b;
                }
                for (u, (a, b)) in sys.uy.iter_mut().zip(u1.y.iter().zip(&u2.y)) {
                    *u = c1 * a + c2 * b;
                }
            }
            (Some((d2, u2)), None) => {
                let k = d / d2;
                for (u, a) in sys.ux.iter_mut().zip(&u2.x) {
                    *u = k * a;
                }
                for (u, a) in sys.uy.iter_mut().zip(&u2.y) {
                    *u = k * a;
                }
            }
            _ => {}
        }
        sys.forces_current = false;
    }
}
