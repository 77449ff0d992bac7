//! The initial state of each bond: existing or not, cut by a notch, pre-broken by
//! heterogeneity, or protected by a no-fail zone (SPEC §1.5–1.6).
//!
//! A bond is an unordered pair of present points; its one state byte is shared by both
//! directions by construction (the solver stores pairs, not directed bonds).

use crate::model::correlated::{CorrelatedField, EmpiricalCut, Quantile};
use crate::model::heterogeneity::HeterogeneitySeed;
use crate::model::lattice::Lattice;
use crate::model::notch::{LatticeSegment, Segment};
use crate::model::strength::StrengthModel;
use crate::model::weibull::WeibullStrength;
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

/// Which heterogeneity a run has (SPEC §1.5, revision 2; study key `heterogeneity.model`).
#[derive(Debug, Clone, PartialEq, Default)]
pub enum HeterogeneityModel {
    /// Independent pre-broken bonds with probability M (the paper's model).
    #[default]
    Bonds,
    /// Bonds pre-broken where a correlated Gaussian field lies below its M-quantile.
    Correlated(CorrelatedField),
    /// Weibull critical stretch per bond or point; M still pre-breaks independent bonds.
    Weibull(WeibullStrength),
}

/// Which model a study names (study key `heterogeneity.model`), without its parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelKind {
    /// [`HeterogeneityModel::Bonds`].
    Bonds,
    /// [`HeterogeneityModel::Correlated`].
    Correlated,
    /// [`HeterogeneityModel::Weibull`].
    Weibull,
}

crate::choices!(ModelKind {
    Bonds = "bonds",
    Correlated = "correlated",
    Weibull = "weibull",
});

impl HeterogeneityModel {
    /// Which model this is.
    pub fn kind(&self) -> ModelKind {
        match self {
            HeterogeneityModel::Bonds => ModelKind::Bonds,
            HeterogeneityModel::Correlated(_) => ModelKind::Correlated,
            HeterogeneityModel::Weibull(_) => ModelKind::Weibull,
        }
    }

    /// Whether a run with this model and a pre-broken fraction M draws nothing random, so that
    /// every seed gives the same run (SPEC §5: one observation, not replicates). Pre-broken
    /// bonds, independent or from a field, draw nothing at M = 0; Weibull strengths are random
    /// at any M.
    pub fn is_deterministic(&self, fraction: f64) -> bool {
        match self {
            HeterogeneityModel::Bonds | HeterogeneityModel::Correlated(_) => fraction == 0.0,
            HeterogeneityModel::Weibull(_) => false,
        }
    }
}

/// How the initial bond states are decided.
#[derive(Debug, Clone, PartialEq)]
pub struct BondRules {
    /// M ∈ [0, 1): the fraction of bonds pre-broken (a probability in `Bonds` and `Weibull`).
    pub heterogeneity: f64,
    /// Which random draws the heterogeneity makes.
    pub seed: HeterogeneitySeed,
    /// Per padded cell: true where bonds may neither be pre-broken nor break. A bond with an end
    /// in the zone is protected. Empty = no zone.
    pub no_fail: Vec<bool>,
    /// Notches made by cutting every bond that crosses a segment.
    pub cuts: Vec<Segment>,
    /// Which random pre-breaking or strength the bonds get.
    pub model: HeterogeneityModel,
}

/// What a bond is before heterogeneity is applied.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Class {
    /// An end point is missing, or a notch cuts it.
    Gone,
    /// In a no-fail zone.
    Protected,
    /// May be pre-broken.
    Open,
}

impl BondRules {
    /// No heterogeneity, no zone, no cut.
    pub fn homogeneous() -> BondRules {
        BondRules {
            heterogeneity: 0.0,
            seed: HeterogeneitySeed {
                base_seed: 0,
                seed_index: 0,
            },
            no_fail: Vec::new(),
            cuts: Vec::new(),
            model: HeterogeneityModel::Bonds,
        }
    }

    /// Checks M, the no-fail mask and the model's parameters.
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
        match &self.model {
            HeterogeneityModel::Bonds => Ok(()),
            HeterogeneityModel::Correlated(c) => c.validate(lattice),
            HeterogeneityModel::Weibull(w) => w.validate(),
        }
    }

    /// The per-bond strength, when the model has one.
    pub fn strength(&self) -> Option<&dyn StrengthModel> {
        match &self.model {
            HeterogeneityModel::Weibull(w) => Some(w),
            HeterogeneityModel::Bonds | HeterogeneityModel::Correlated(_) => None,
        }
    }

    /// Calls `set(k, i, j, state)` for every half-stencil offset k of every interior cell
    /// (i, j), in order of j, i, k. Absent pairs get `Broken`.
    pub fn assign(
        &self,
        lattice: &Lattice,
        horizon: &Horizon,
        set: impl FnMut(usize, usize, usize, BondState),
    ) -> Result<(), ModelError> {
        self.validate(lattice)?;
        match &self.model {
            HeterogeneityModel::Bonds | HeterogeneityModel::Weibull(_) => {
                self.assign_independent(lattice, horizon, set);
                Ok(())
            }
            HeterogeneityModel::Correlated(c) => self.assign_correlated(c, lattice, horizon, set),
        }
    }

    /// Calls `f(i, j, classes)` for every interior cell, with the class of each of its
    /// half-stencil bonds, in order of j, i.
    fn classify(
        &self,
        lattice: &Lattice,
        horizon: &Horizon,
        mut f: impl FnMut(usize, usize, &[Class]),
    ) {
        let cuts: Vec<LatticeSegment> = self
            .cuts
            .iter()
            .map(|s| LatticeSegment::new(s, lattice.x0, lattice.y0, lattice.dx))
            .collect();
        let nf = |idx: usize| !self.no_fail.is_empty() && self.no_fail[idx];
        let mut classes = vec![Class::Gone; horizon.half.len()];
        let w = lattice.width() as isize;
        for j in 0..lattice.ny {
            for i in 0..lattice.nx {
                let p = lattice.index(i, j);
                for (o, class) in horizon.half.iter().zip(classes.iter_mut()) {
                    let q = (p as isize + o.b as isize * w + o.a as isize) as usize;
                    *class = if !lattice.is_present(p) || !lattice.is_present(q) {
                        Class::Gone
                    } else {
                        let c = (i as i64, j as i64);
                        let d = (c.0 + o.a as i64, c.1 + o.b as i64);
                        if cuts.iter().any(|s| s.cuts(c, d)) {
                            Class::Gone
                        } else if nf(p) || nf(q) {
                            Class::Protected
                        } else {
                            Class::Open
                        }
                    };
                }
                f(i, j, &classes);
            }
        }
    }

    /// Independent draws u < M (SPEC §1.5; the rule of the paper, unchanged).
    fn assign_independent(
        &self,
        lattice: &Lattice,
        horizon: &Horizon,
        mut set: impl FnMut(usize, usize, usize, BondState),
    ) {
        let mut draws = vec![0.0; horizon.half.len()];
        let mut generator = (self.heterogeneity > 0.0).then(|| self.seed.generator());
        self.classify(lattice, horizon, |i, j, classes| {
            if let Some(g) = generator.as_mut()
                && lattice.is_present(lattice.index(i, j))
            {
                g.draws(i, j, &horizon.half, &mut draws);
            }
            for (k, class) in classes.iter().enumerate() {
                let state = match class {
                    Class::Gone => BondState::Broken,
                    Class::Protected => BondState::Unbreakable,
                    Class::Open if draws[k] < self.heterogeneity => BondState::Broken,
                    Class::Open => BondState::Intact,
                };
                set(k, i, j, state);
            }
        });
    }

    /// Field values below the M-quantile (module [`crate::model::correlated`]).
    fn assign_correlated(
        &self,
        model: &CorrelatedField,
        lattice: &Lattice,
        horizon: &Horizon,
        mut set: impl FnMut(usize, usize, usize, BondState),
    ) -> Result<(), ModelError> {
        let m = self.heterogeneity;
        let field = (m > 0.0)
            .then(|| model.bond_field(lattice, horizon, self.seed))
            .transpose()?;
        let cut = match (&field, model.quantile) {
            (None, _) => None,
            (Some(f), Quantile::Empirical) => {
                let mut values = Vec::new();
                self.classify(lattice, horizon, |i, j, classes| {
                    for (k, (o, class)) in horizon.half.iter().zip(classes).enumerate() {
                        if *class == Class::Open {
                            values.push(f.value(i, j, k, o));
                        }
                    }
                });
                Some(EmpiricalCut::new(&mut values, m))
            }
            (Some(_), Quantile::Normal) => Some(EmpiricalCut {
                value: CorrelatedField::normal_threshold(m),
                ties: 0,
            }),
        };
        let mut ties = 0;
        self.classify(lattice, horizon, |i, j, classes| {
            for (k, (o, class)) in horizon.half.iter().zip(classes).enumerate() {
                let state = match class {
                    Class::Gone => BondState::Broken,
                    Class::Protected => BondState::Unbreakable,
                    Class::Open => match (&field, &cut) {
                        (Some(f), Some(c)) => {
                            let order = f.value(i, j, k, o).total_cmp(&c.value);
                            let broken = order.is_lt() || (order.is_eq() && ties < c.ties);
                            if order.is_eq() && broken {
                                ties += 1;
                            }
                            if broken {
                                BondState::Broken
                            } else {
                                BondState::Intact
                            }
                        }
                        _ => BondState::Intact,
                    },
                };
                set(k, i, j, state);
            }
        });
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `BondRules::assign` as it was before the heterogeneity models (commit 356522d),
    /// verbatim but for `self` → `rules`.
    fn assign_v1(
        rules: &BondRules,
        lattice: &Lattice,
        horizon: &Horizon,
        mut set: impl FnMut(usize, usize, usize, BondState),
    ) {
        let cuts: Vec<LatticeSegment> = rules
            .cuts
            .iter()
            .map(|s| LatticeSegment::new(s, lattice.x0, lattice.y0, lattice.dx))
            .collect();
        let nf = |idx: usize| !rules.no_fail.is_empty() && rules.no_fail[idx];
        let mut draws = vec![0.0; horizon.half.len()];
        let mut generator = (rules.heterogeneity > 0.0).then(|| rules.seed.generator());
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
                        } else if draws[k] < rules.heterogeneity {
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

    fn states(
        f: impl FnOnce(&mut dyn FnMut(usize, usize, usize, BondState)),
    ) -> Vec<(usize, usize, usize, BondState)> {
        let mut v = Vec::new();
        f(&mut |k, i, j, s| v.push((k, i, j, s)));
        v
    }

    // The default model is the paper's rule written out plainly (`old_rule` below), bond for
    // bond: the same calls in the same order with the same states, on a lattice with a hole, a
    // cut notch and a no-fail zone, at several M and seeds (and, with a Weibull strength, the
    // same pre-broken bonds).
    #[test]
    fn bonds_model_is_the_old_rule_bit_for_bit() {
        let mut lattice = Lattice::new(40, 30, 1e-3, 4).unwrap();
        lattice.delete_where(|x, y| (x - 0.01).abs() < 0.002 && (y - 0.02).abs() < 0.003);
        let horizon = Horizon::new(4.0, 1e-3).unwrap();
        let mut no_fail = vec![false; lattice.cells()];
        for j in 25..30 {
            for i in 30..40 {
                no_fail[lattice.index(i, j)] = true;
            }
        }
        for (m, seed_index) in [(0.0, 0), (0.05, 0), (0.05, 3), (0.3, 1)] {
            let mut rules = BondRules {
                heterogeneity: m,
                seed: HeterogeneitySeed {
                    base_seed: 11,
                    seed_index,
                },
                no_fail: no_fail.clone(),
                cuts: vec![Segment {
                    a: (0.0, 0.0145),
                    b: (0.02, 0.0145),
                }],
                ..BondRules::homogeneous()
            };
            let old = states(|set| assign_v1(&rules, &lattice, &horizon, set));
            let new = states(|set| rules.assign(&lattice, &horizon, set).unwrap());
            assert_eq!(old, new, "M = {m}, seed {seed_index}");
            assert!(old.iter().any(|s| s.3 == BondState::Unbreakable));
            rules.model = HeterogeneityModel::Weibull(WeibullStrength {
                shape: 3.0,
                support: crate::model::StrengthSupport::Bond,
            });
            let weibull = states(|set| rules.assign(&lattice, &horizon, set).unwrap());
            assert_eq!(old, weibull, "M = {m}, seed {seed_index}");
        }
    }
}
