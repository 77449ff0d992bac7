//! Random pre-broken bonds (the paper's §3.1, SPEC §1.5) with common random numbers.
//!
//! Every bond gets one uniform draw u ∈ [0, 1) and is pre-broken when u < M. The draw is a
//! pure function of (base seed, seed index, bond identity), so that
//! - results do not depend on thread count, run order or any other parameter;
//! - for one seed index the bonds broken at M₁ are a subset of those broken at M₂ > M₁, and
//!   runs that differ only in M or load are paired (common random numbers).
//!
//! Derivation (documented so that anyone can regenerate the draws):
//! - key: ChaCha8 with the 32-byte seed `"pdstudy-M-v1\0\0\0\0" ‖ base_seed (u64 LE) ‖
//!   seed_index (u64 LE)`;
//! - stream: the bond's lower-left end point (i, j) (the point from which the half stencil
//!   reaches the other end) as `(j << 32) | i`;
//! - position: offset (a, b) has the canonical index c = b·(2·60 + 1) + (a + 60), and its draw
//!   is the u64 at 32-bit word position 2c of that stream, mapped to u = (x >> 11)·2⁻⁵³.
//!
//! The other models use the same key layout with another 12-byte tag, so their random numbers
//! are independent of these draws and of each other: `pdstudy-W-v1` (per-bond Weibull
//! strength, same streams and positions as above), `pdstudy-P-v1` (per-point Weibull strength:
//! stream (j << 32) | i, the first u64) and `pdstudy-G-v1` (the Gaussian field, stream 0, see
//! [`crate::model::random_field`]).

use crate::model::horizon::{MAX_FACTOR, Offset};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};

/// Which random field of pre-broken bonds a run uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct HeterogeneitySeed {
    /// The study's base seed.
    pub base_seed: u64,
    /// The seed index within the study (common random numbers across grid points).
    pub seed_index: u64,
}

const AMAX: i64 = MAX_FACTOR as i64;
const ROW: i64 = 2 * AMAX + 1;

impl HeterogeneitySeed {
    /// The ChaCha8 key `tag ‖ 0⁴ ‖ base_seed (LE) ‖ seed_index (LE)`.
    pub fn key(&self, tag: &[u8; 12]) -> [u8; 32] {
        let mut k = [0u8; 32];
        k[..12].copy_from_slice(tag);
        k[16..24].copy_from_slice(&self.base_seed.to_le_bytes());
        k[24..32].copy_from_slice(&self.seed_index.to_le_bytes());
        k
    }

    /// A generator of the pre-broken draws for this seed; reuse it across points (re-keying
    /// is the costly part).
    pub fn generator(&self) -> BondDraws {
        BondDraws {
            rng: ChaCha8Rng::from_seed(self.key(b"pdstudy-M-v1")),
        }
    }

    /// A generator of per-bond strength draws (independent of [`Self::generator`]).
    pub fn strength_draws(&self) -> BondDraws {
        BondDraws {
            rng: ChaCha8Rng::from_seed(self.key(b"pdstudy-W-v1")),
        }
    }

    /// A generator of per-point strength draws.
    pub fn point_draws(&self) -> PointDraws {
        PointDraws {
            rng: ChaCha8Rng::from_seed(self.key(b"pdstudy-P-v1")),
        }
    }

    /// The key of this seed's Gaussian random field.
    pub fn field_key(&self) -> [u8; 32] {
        self.key(b"pdstudy-G-v1")
    }
}

/// One uniform per lattice point.
pub struct PointDraws {
    rng: ChaCha8Rng,
}

impl PointDraws {
    /// The draw u ∈ [0, 1) of cell (i, j).
    pub fn draw(&mut self, i: usize, j: usize) -> f64 {
        self.rng.set_stream(((j as u64) << 32) | i as u64);
        self.rng.set_word_pos(0);
        (self.rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// One uniform per bond, in the layout described at the top of this file.
pub struct BondDraws {
    rng: ChaCha8Rng,
}

impl BondDraws {
    /// The draws of the bonds from cell (i, j) along `offsets` (half stencil, ordered by b then
    /// a, as [`crate::model::Horizon`] gives them), written to `out`.
    pub fn draws(&mut self, i: usize, j: usize, offsets: &[Offset], out: &mut [f64]) {
        debug_assert_eq!(offsets.len(), out.len());
        self.rng.set_stream(((j as u64) << 32) | i as u64);
        let mut next_pos: i64 = -1;
        for (o, u) in offsets.iter().zip(out.iter_mut()) {
            let c = o.b as i64 * ROW + o.a as i64 + AMAX;
            if c != next_pos {
                self.rng.set_word_pos(2 * c as u128);
            }
            *u = (self.rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
            next_pos = c + 1;
        }
    }
}
