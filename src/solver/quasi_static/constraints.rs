//! Prescribed degrees of freedom and the free set the solver works on.

use crate::solver::PdSystem;
use crate::solver::adr::Prescribed;
use crate::solver::quasi_static::vector::Field;

/// The prescribed points, resolved to padded indices, and the free mask.
#[derive(Debug, Clone)]
pub(crate) struct Constraints {
    /// (padded index, prescribed ux, prescribed uy); `None` leaves a component free.
    pub fixed: Vec<(usize, Option<f64>, Option<f64>)>,
    /// The first `load_points` entries of `fixed` are the load patch.
    pub load_points: usize,
    /// 1 where a component is free, 0 where it is prescribed, absent, or carries no stiffness
    /// (a point whose bonds are all broken: no force acts on it, it stays where it is).
    pub free: Field,
}

impl Constraints {
    pub fn new(sys: &PdSystem, fixed: &[Prescribed], load_points: usize) -> Constraints {
        let l = &sys.lattice;
        let fixed: Vec<_> = fixed
            .iter()
            .map(|p| (l.index(p.i, p.j), p.ux, p.uy))
            .collect();
        let mut free = Field::zeros(l.cells());
        for (p, &present) in l.presence().iter().enumerate() {
            if present {
                free.x[p] = 1.0;
                free.y[p] = 1.0;
            }
        }
        for &(p, ux, uy) in &fixed {
            if ux.is_some() {
                free.x[p] = 0.0;
            }
            if uy.is_some() {
                free.y[p] = 0.0;
            }
        }
        Constraints {
            fixed,
            load_points,
            free,
        }
    }

    /// New prescribed values for the same points and components.
    pub fn set_prescribed(&mut self, fixed: &[Prescribed]) {
        for (f, p) in self.fixed.iter_mut().zip(fixed) {
            f.1 = p.ux;
            f.2 = p.uy;
        }
    }

    /// Writes the prescribed values into the displacement field.
    pub fn apply(&self, sys: &mut PdSystem) {
        for &(p, ux, uy) in &self.fixed {
            if let Some(u) = ux {
                sys.ux[p] = u;
            }
            if let Some(u) = uy {
                sys.uy[p] = u;
            }
        }
        sys.forces_current = false;
    }

    /// Zeroes the components that are not free.
    pub fn mask(&self, v: [&mut [f64]; 2]) {
        let [x, y] = v;
        for (v, m) in x.iter_mut().zip(&self.free.x) {
            *v *= m;
        }
        for (v, m) in y.iter_mut().zip(&self.free.y) {
            *v *= m;
        }
    }
}
