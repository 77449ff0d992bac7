//! Prescribed degrees of freedom and the free set the solver works on.

use crate::solver::PdSystem;
use crate::solver::adr::Prescribed;
use crate::solver::quasi_static::fragments::unheld;
use crate::solver::quasi_static::vector::Field;

/// The prescribed points, resolved to padded indices, and the free mask.
#[derive(Debug, Clone)]
pub(crate) struct Constraints {
    /// (padded index, prescribed ux, prescribed uy); `None` leaves a component free.
    pub fixed: Vec<(usize, Option<f64>, Option<f64>)>,
    /// The first `load_points` entries of `fixed` are the load patch.
    pub load_points: usize,
    /// 1 where a component is free, 0 where it is prescribed, absent, or on a fragment held by
    /// nothing (a point whose bonds are all broken is one; see [`super::fragments`]): no load
    /// reaches it, it stays where it is.
    pub free: Field,
    /// Present points on fragments held by nothing (points whose bonds all broke included).
    pub held: usize,
}

impl Constraints {
    pub fn new(sys: &PdSystem, fixed: &[Prescribed], load_points: usize) -> Constraints {
        let l = &sys.lattice;
        let fixed: Vec<_> = fixed
            .iter()
            .map(|p| (l.index(p.i, p.j), p.ux, p.uy))
            .collect();
        let mut c = Constraints {
            fixed,
            load_points,
            free: Field::zeros(l.cells()),
            held: 0,
        };
        c.hold_fragments(sys);
        c
    }

    /// Recomputes the free set for the current bond set: present points, less the prescribed
    /// components and the points of fragments held by nothing; returns whether it changed.
    pub fn hold_fragments(&mut self, sys: &PdSystem) -> bool {
        self.held = 0;
        let prescribed: Vec<usize> = self.fixed.iter().map(|f| f.0).collect();
        let unheld = unheld(sys, &prescribed);
        let mut free = Field::zeros(sys.lattice.cells());
        for (p, &present) in sys.lattice.presence().iter().enumerate() {
            if present && !unheld[p] {
                free.x[p] = 1.0;
                free.y[p] = 1.0;
            } else if present {
                self.held += 1;
            }
        }
        for &(p, ux, uy) in &self.fixed {
            if ux.is_some() {
                free.x[p] = 0.0;
            }
            if uy.is_some() {
                free.y[p] = 0.0;
            }
        }
        let changed = free.x != self.free.x || free.y != self.free.y;
        self.free = free;
        changed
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
