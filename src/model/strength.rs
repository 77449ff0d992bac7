//! Random bond strength: a model that gives each bond its own critical stretch s_c = s0·X
//! (SPEC §1.5, revision 2). The solver stores one critical length per pair for such a model
//! only; it reads the factors through this trait and knows nothing of the distribution.

use crate::model::heterogeneity::HeterogeneitySeed;
use crate::model::{Horizon, Lattice};

/// A random factor X of the critical stretch per bond.
pub trait StrengthModel: std::fmt::Debug + Sync {
    /// Calls `set(k, i, j, X)` for every half-stencil offset k of every interior cell (i, j)
    /// whose pair has both ends present, in order of j, i, k.
    fn assign(
        &self,
        lattice: &Lattice,
        horizon: &Horizon,
        seed: HeterogeneitySeed,
        set: &mut dyn FnMut(usize, usize, usize, f64),
    );
}
