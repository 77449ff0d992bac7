//! Space-filling designs on the unit cube [0, 1)^d (SPEC §5 revision 2, issue 17 item 2):
//! scrambled Sobol points and Latin-hypercube samples, and their map to parameter ranges.
//!
//! **Sobol**: the `sobol_burley` crate (Burley 2020, "Practical Hash-based Owen
//! Scrambling"; Kuo–Joe direction numbers): Owen-scrambled, seedable, random access by
//! index. A point depends only on (index, dimension, seed), so a design is extensible:
//! the first n points are the same whatever the total. The crate also shuffles the index
//! by a nested (Owen) scramble of its bits, which maps the first 2^k indices onto one
//! aligned block of 2^k Sobol indices; Sobol's first two dimensions form a (0, 2)-sequence
//! in base 2 and Owen scrambling keeps nets, so for n = 2^k every elementary interval of
//! area 2^−k in dimensions (0, 1) holds exactly one point, and every dimension alone has
//! one point in each interval [i/2^k, (i+1)/2^k). Limits of the crate: at most 2^16 points
//! and 256 dimensions; values are f32 (23 bits), converted exactly to f64.
//!
//! **Latin hypercube**: n points, one in each of the n strata [i/n, (i+1)/n) of every
//! dimension, uniform within the stratum. Seed derivation (documented so that a design can
//! be regenerated without this code; hand-written rather than `SliceRandom::shuffle`,
//! whose draws are not promised to stay the same across `rand` releases): ChaCha8 keyed
//! with the 32 bytes `"pdstudy-lhs-v1\0\0" ‖ seed (u64 LE) ‖ 0u64`, stream = the dimension
//! index d; in that stream the first n u64 words w₀…w_{n−1} order the strata (point i gets
//! the rank of wᵢ among them, ties by index) and the next n words give the offsets
//! uᵢ = (w >> 11)·2⁻⁵³, so xᵢ,d = (rankᵢ + uᵢ)/n.

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};
use thiserror::Error;

/// Most points a Sobol design can have (`sobol_burley`'s sequence length).
pub const SOBOL_MAX_POINTS: usize = 1 << 16;

/// Most dimensions of a Sobol design (`sobol_burley::NUM_DIMENSIONS`).
pub const SOBOL_MAX_DIMS: usize = sobol_burley::NUM_DIMENSIONS as usize;

/// Why a design could not be made.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum DesignError {
    /// A design needs at least one dimension.
    #[error("a design needs at least one dimension")]
    NoDimensions,
    /// Too many dimensions for the Sobol generator.
    #[error("{dims} dimensions requested; the Sobol generator has at most {max}")]
    TooManyDims {
        /// Dimensions requested.
        dims: usize,
        /// The limit.
        max: usize,
    },
    /// Too many points (or an index beyond the sequence).
    #[error("{points} points requested; the Sobol sequence has at most {max}")]
    TooManyPoints {
        /// Points (or index + 1) requested.
        points: usize,
        /// The limit.
        max: usize,
    },
    /// A unit point and its ranges have different lengths.
    #[error("a point with {point} coordinates for {ranges} ranges")]
    LengthMismatch {
        /// Coordinates of the point.
        point: usize,
        /// Ranges given.
        ranges: usize,
    },
    /// A range or a coordinate is not finite.
    #[error("range {index} or its coordinate is not finite")]
    NotFinite {
        /// Index of the offending dimension.
        index: usize,
    },
}

fn check_dims(dims: usize) -> Result<(), DesignError> {
    if dims == 0 {
        return Err(DesignError::NoDimensions);
    }
    if dims > SOBOL_MAX_DIMS {
        return Err(DesignError::TooManyDims {
            dims,
            max: SOBOL_MAX_DIMS,
        });
    }
    Ok(())
}

/// Point number `index` (0-based) of the scrambled Sobol sequence with `dims` dimensions
/// and scramble `seed`, in [0, 1)^dims. The same (index, dims, seed) always gives the same
/// point, and the first dimensions do not depend on `dims`.
pub fn sobol_point(index: usize, dims: usize, seed: u32) -> Result<Vec<f64>, DesignError> {
    check_dims(dims)?;
    if index >= SOBOL_MAX_POINTS {
        return Err(DesignError::TooManyPoints {
            points: index + 1,
            max: SOBOL_MAX_POINTS,
        });
    }
    Ok((0..dims)
        .map(|d| f64::from(sobol_burley::sample(index as u32, d as u32, seed)))
        .collect())
}

/// The first `n` points of the scrambled Sobol sequence ([`sobol_point`] for indices
/// 0..n). For the net property use n = 2^k.
pub fn sobol_points(n: usize, dims: usize, seed: u32) -> Result<Vec<Vec<f64>>, DesignError> {
    check_dims(dims)?;
    if n > SOBOL_MAX_POINTS {
        return Err(DesignError::TooManyPoints {
            points: n,
            max: SOBOL_MAX_POINTS,
        });
    }
    (0..n).map(|i| sobol_point(i, dims, seed)).collect()
}

fn lhs_key(seed: u64) -> [u8; 32] {
    let mut k = [0u8; 32];
    k[..14].copy_from_slice(b"pdstudy-lhs-v1");
    k[16..24].copy_from_slice(&seed.to_le_bytes());
    k
}

/// A Latin-hypercube sample of `n` points in [0, 1)^dims from `seed` (derivation in the
/// module docs). n = 0 gives an empty design.
pub fn latin_hypercube(n: usize, dims: usize, seed: u64) -> Result<Vec<Vec<f64>>, DesignError> {
    if dims == 0 {
        return Err(DesignError::NoDimensions);
    }
    let mut out = vec![vec![0.0; dims]; n];
    let mut rng = ChaCha8Rng::from_seed(lhs_key(seed));
    let scale = 1.0 / (1u64 << 53) as f64;
    for d in 0..dims {
        rng.set_stream(d as u64);
        rng.set_word_pos(0);
        let keys: Vec<u64> = (0..n).map(|_| rng.next_u64()).collect();
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| keys[a].cmp(&keys[b]).then(a.cmp(&b)));
        let mut rank = vec![0usize; n];
        for (r, &i) in order.iter().enumerate() {
            rank[i] = r;
        }
        for (i, point) in out.iter_mut().enumerate() {
            let u = (rng.next_u64() >> 11) as f64 * scale;
            point[d] = in_stratum((rank[i] as f64 + u) / n as f64, rank[i], n);
        }
    }
    Ok(out)
}

/// `x` moved down by round-off where needed so that ⌊x·n⌋ = `stratum` (the division
/// (r + u)/n can round up to (r + 1)/n when u is within 2⁻⁵³ of 1).
fn in_stratum(mut x: f64, stratum: usize, n: usize) -> f64 {
    while x > 0.0 && (x * n as f64).floor() as usize > stratum {
        x = x.next_down();
    }
    x
}

/// Map a unit-cube point to parameter ranges: x_d = lo_d + u_d·(hi_d − lo_d) (a range
/// may be given either way round; lo = hi gives that constant).
pub fn to_ranges(unit: &[f64], ranges: &[(f64, f64)]) -> Result<Vec<f64>, DesignError> {
    if unit.len() != ranges.len() {
        return Err(DesignError::LengthMismatch {
            point: unit.len(),
            ranges: ranges.len(),
        });
    }
    unit.iter()
        .zip(ranges)
        .enumerate()
        .map(|(index, (&u, &(lo, hi)))| {
            let x = lo + u * (hi - lo);
            if x.is_finite() && lo.is_finite() && hi.is_finite() {
                Ok(x)
            } else {
                Err(DesignError::NotFinite { index })
            }
        })
        .collect()
}
