//! The initial state of each bond: existing or not, cut by a notch, pre-broken by
//! heterogeneity, or protected by a no-fail zone (SPEC §1.5–1.6).
//!
//! A bond is an unordered pair of present points; its one state byte is shared by both
//! directions by construction (the solver stores pairs, not directed bonds).

use crate::model::heterogeneity::HeterogeneitySeed;
use crate::model::lattice::Lattice;
use crate::model::notch::{LatticeSegment, Segment};
use crate::model::{Horizon, ModelError};

/// Bond state byte. The values are fixed: the force loop tests them directly.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum BondState {
    /// Absent (an end point is missing), cut, pre-broken or broken by loading.
    Broken = 0,
    /// Intact; breaks when its stretch reaches s0.
    Intact = 1,
    /// Intact and never breaks (no-fail zone).
    Unbreakable = 2,
}

/// How the initial bond states are decided.
#[derive(Debug, Clone, PartialEq)]
pub struct BondRules {
    /// M ∈ [0, 1): probability that a bond is pre-broken.
    pub heterogeneity: f64,
    pub seed: HeterogeneitySeed,
    /// Per padded cell: true where bonds may neither be pre-broken nor break. A bond with an end
    /// in the zone is protected. Empty = no zone.
    pub no_fail: Vec<bool>,
    /// Notches made by cutting every bond that crosses a segment.
    pub cuts: Vec<Segment>,
}

impl BondRules {
    pub fn homogeneous() -> BondRules {
        BondRules {
            heterogeneity: 0.0,
            seed: HeterogeneitySeed {
                base_seed: 0,
                seed_index: 0,
            },
            no_fail: Vec::new(),
            cuts: Vec::new(),
        }
    }

    pub fn validate(&self, lattice: &Lattice) -> Result<(), ModelError> {
        let m = self.heterogeneity;
        if !(m.is_finite() && (0.0..1.0).contains(&m)) {
            return Err(ModelError::invalid(
                "heterogeneity",
                format!("M must lie in [0, 1), got {m}"),
            ));
        }
        if !self.no_fail.is_empty() && self.no_fail.len() != lattice.cells() {
            return Err(ModelError::invalid(
                "scene.no_fail",
                "mask does not match the lattice".to_string(),
            ));
        }
        Ok(())
    }

    /// Calls `set(k, i, j, state)` for every half-stencil offset k of every interior cell
    /// (i, j), in order of j, i, k. Absent pairs get `Broken`.
    pub fn assign(
        &self,
        lattice: &Lattice,
        horizon: &Horizon,
        mut set: impl FnMut(usize, usize, usize, BondState),
    ) {
        let cuts: Vec<LatticeSegment> = self
            .cuts
            .iter()
            .map(|s| LatticeSegment::new(s, lattice.x0, lattice.y0, lattice.dx))
            .collect();
        let nf = |idx: usize| !self.no_fail.is_empty() && self.no_fail[idx];
        let mut draws = vec![0.0; horizon.half.len()];
        let mut generator = (self.heterogeneity > 0.0).then(|| self.seed.generator());
        let w = lattice.width() as isize;
        for j in 0..lattice.ny {
            for i in 0..lattice.nx {
                let p = lattice.index(i, j);
                if let Some(g) = generator.as_mut()
                    && lattice.is_present(p)
                {
                    g.draws(i, j, &horizon.half, &mut draws);
                }
                for (k, o) in horizon.half.iter().enumerate() {
                    let q = (p as isize + o.b as isize * w + o.a as isize) as usize;
                    let state = if !lattice.is_present(p) || !lattice.is_present(q) {
                        BondState::Broken
                    } else {
                        let c = (i as i64, j as i64);
                        let d = (c.0 + o.a as i64, c.1 + o.b as i64);
                        if cuts.iter().any(|s| s.cuts(c, d)) {
                            BondState::Broken
                        } else if nf(p) || nf(q) {
                            BondState::Unbreakable
                        } else if draws[k] < self.heterogeneity {
                            BondState::Broken
                        } else {
                            BondState::Intact
                        }
                    };
                    set(k, i, j, state);
                }
            }
        }
    }
}
