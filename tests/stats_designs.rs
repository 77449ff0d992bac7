//! Space-filling designs on the unit cube (issue 17 item 2): Latin-hypercube strata,
//! the scrambled Sobol points' (0, k, 2)-net property and 1-D stratification, extension
//! keeping the first points, determinism from the seed, and the documented LHS seed
//! derivation regenerated independently.

use pdstudy::stats::*;
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};

/// Stratum ⌊x·n⌋ of a coordinate, checked to lie in [0, 1).
fn stratum(x: f64, n: usize) -> usize {
    assert!((0.0..1.0).contains(&x), "coordinate {x} outside [0, 1)");
    (x * n as f64).floor() as usize
}

#[test]
fn latin_hypercube_has_one_point_per_stratum_in_every_dimension() {
    for (n, dims) in [(1, 1), (2, 3), (7, 4), (100, 5), (1000, 3), (4096, 2)] {
        let pts = latin_hypercube(n, dims, 42).unwrap();
        assert_eq!(pts.len(), n);
        for d in 0..dims {
            let mut hits = vec![0usize; n];
            for p in &pts {
                hits[stratum(p[d], n)] += 1;
            }
            assert!(hits.iter().all(|&h| h == 1), "n = {n}, dimension {d}");
        }
    }
    assert!(latin_hypercube(0, 3, 1).unwrap().is_empty());
    assert_eq!(latin_hypercube(5, 0, 1), Err(DesignError::NoDimensions));
}

/// The offset within each stratum is uniform: over n·d = 5000 offsets their mean is
/// 0.5 within 4.5 SDs of the mean of U(0, 1), 4.5·√(1/12/5000) = 0.0184, and the strata
/// of two dimensions are not aligned (the rank correlation of a random permutation pair
/// has SD 1/√(n−1) ≈ 0.032; |ρ| < 0.15 is 4.7 SDs).
#[test]
fn latin_hypercube_offsets_are_uniform_and_dimensions_independent() {
    let (n, dims) = (1000, 5);
    let pts = latin_hypercube(n, dims, 9).unwrap();
    let offsets: Vec<f64> = pts
        .iter()
        .flat_map(|p| p.iter().map(|&x| x * n as f64 - (x * n as f64).floor()))
        .collect();
    let mean = offsets.iter().sum::<f64>() / offsets.len() as f64;
    assert!((mean - 0.5).abs() < 0.0184, "mean offset {mean}");
    let pairs: Vec<(f64, f64)> = pts.iter().map(|p| (p[0], p[1])).collect();
    let rho = spearman(&pairs).rho.unwrap();
    assert!(rho.abs() < 0.15, "ρ(dim 0, dim 1) = {rho}");
}

/// The module docs' derivation, written out independently: ChaCha8 keyed with
/// "pdstudy-lhs-v1\0\0" ‖ seed LE ‖ 0u64, stream d, n words ranking the strata, then n
/// offsets (w >> 11)·2⁻⁵³.
#[test]
fn latin_hypercube_follows_its_documented_seed_derivation() {
    let (n, dims, seed) = (6usize, 3usize, 0xDEAD_BEEF_u64);
    let mut key = [0u8; 32];
    key[..14].copy_from_slice(b"pdstudy-lhs-v1");
    key[16..24].copy_from_slice(&seed.to_le_bytes());
    let pts = latin_hypercube(n, dims, seed).unwrap();
    for d in 0..dims {
        let mut rng = ChaCha8Rng::from_seed(key);
        rng.set_stream(d as u64);
        let w: Vec<u64> = (0..n).map(|_| rng.next_u64()).collect();
        for (i, p) in pts.iter().enumerate() {
            let rank = w.iter().filter(|&&v| v < w[i]).count();
            let u = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
            assert_eq!(
                p[d],
                (rank as f64 + u) / n as f64,
                "point {i}, dimension {d}"
            );
        }
    }
    // deterministic: the same seed gives the same design, another seed another one
    assert_eq!(latin_hypercube(50, 4, 7), latin_hypercube(50, 4, 7));
    assert_ne!(latin_hypercube(50, 4, 7), latin_hypercube(50, 4, 8));
}

/// For n = 2^k, every elementary interval [i/2^a, (i+1)/2^a) × [j/2^(k−a), (j+1)/2^(k−a))
/// of dimensions (0, 1) holds exactly one point: Sobol's first two dimensions are a
/// (0, 2)-sequence, the index shuffle of `sobol_burley` keeps an aligned block and Owen
/// scrambling keeps nets (module docs of `stats::sampling`). Checked for k = 0..=12 and
/// three seeds.
#[test]
fn sobol_first_two_dimensions_form_a_net() {
    for seed in [0u32, 1, 12345] {
        for k in 0..=12u32 {
            let n = 1usize << k;
            let pts = sobol_points(n, 2, seed).unwrap();
            for a in 0..=k {
                let (nx, ny) = (1usize << a, 1usize << (k - a));
                let mut hits = vec![0u8; n];
                for p in &pts {
                    hits[stratum(p[0], nx) * ny + stratum(p[1], ny)] += 1;
                }
                assert!(
                    hits.iter().all(|&h| h == 1),
                    "seed {seed}, n = 2^{k}, intervals 2^-{a} × 2^-{}",
                    k - a
                );
            }
        }
    }
}

/// Every dimension alone is stratified: the first 2^k points have one point in each of
/// the 2^k intervals of length 2^−k (each Sobol coordinate is a (0, 1)-sequence), here
/// for all 256 dimensions at k = 8 and 16 dimensions at k = 14.
#[test]
fn sobol_every_dimension_is_stratified() {
    for (k, dims) in [(8u32, SOBOL_MAX_DIMS), (14, 16)] {
        let n = 1usize << k;
        let pts = sobol_points(n, dims, 3).unwrap();
        for d in 0..dims {
            let mut hits = vec![0u8; n];
            for p in &pts {
                hits[stratum(p[d], n)] += 1;
            }
            assert!(hits.iter().all(|&h| h == 1), "dimension {d}, n = 2^{k}");
        }
    }
}

#[test]
fn sobol_extends_and_is_deterministic() {
    // extending from n to 2n keeps the first n points (any n, not only powers of two)
    for n in [5usize, 64, 300] {
        let short = sobol_points(n, 3, 77).unwrap();
        let long = sobol_points(2 * n, 3, 77).unwrap();
        assert_eq!(short[..], long[..n]);
    }
    // random access equals the sequence, and fewer dimensions are a prefix of more
    let pts = sobol_points(40, 5, 77).unwrap();
    assert_eq!(sobol_point(37, 5, 77).unwrap(), pts[37]);
    assert_eq!(sobol_point(37, 2, 77).unwrap()[..], pts[37][..2]);
    // the seed decides the scramble: the same seed reproduces, another one differs
    assert_eq!(sobol_points(64, 3, 5), sobol_points(64, 3, 5));
    assert_ne!(sobol_points(64, 3, 5), sobol_points(64, 3, 6));
    // the same numbers from two threads
    let other = std::thread::spawn(|| sobol_points(256, 4, 11).unwrap())
        .join()
        .unwrap();
    assert_eq!(other, sobol_points(256, 4, 11).unwrap());
}

#[test]
fn designs_refuse_what_they_cannot_make() {
    assert_eq!(
        sobol_points(SOBOL_MAX_POINTS + 1, 2, 0),
        Err(DesignError::TooManyPoints {
            points: SOBOL_MAX_POINTS + 1,
            max: SOBOL_MAX_POINTS
        })
    );
    assert!(sobol_point(SOBOL_MAX_POINTS, 2, 0).is_err());
    assert!(sobol_point(SOBOL_MAX_POINTS - 1, 2, 0).is_ok());
    assert_eq!(sobol_points(4, 0, 0), Err(DesignError::NoDimensions));
    assert!(matches!(
        sobol_points(4, SOBOL_MAX_DIMS + 1, 0),
        Err(DesignError::TooManyDims { .. })
    ));
    // map to ranges: M ∈ [0, 0.1], load ∈ [1e6, 6e6]
    let x = to_ranges(&[0.5, 0.25], &[(0.0, 0.1), (1e6, 6e6)]).unwrap();
    assert_eq!(x, vec![0.05, 2.25e6]);
    assert!(matches!(
        to_ranges(&[0.5], &[(0.0, 1.0), (0.0, 1.0)]),
        Err(DesignError::LengthMismatch { .. })
    ));
    assert!(matches!(
        to_ranges(&[0.5], &[(0.0, f64::INFINITY)]),
        Err(DesignError::NotFinite { index: 0 })
    ));
}
