//! Stationary Gaussian random fields on a regular grid, sampled exactly by circulant embedding
//! (Dietrich & Newsam 1997; Kroese & Botev 2015, §2).
//!
//! The n_x × n_y grid of spacing h is embedded in an m_x × m_y torus with m ≥ 2(n − 1), so
//! that the lag between two grid points, measured the short way round the torus, is their true
//! lag: there is no periodic wrap-around within the grid. The covariance on the torus is a
//! symmetric block-circulant matrix, diagonalised by the 2D DFT: its eigenvalues are
//! Λ = DFT₂(c) with c[kx, ky] = C(h·√(min(kx, m_x−kx)² + min(ky, m_y−ky)²)). When every Λ ≥ 0,
//! Y = DFT₂(√(Λ/m_x m_y) ⊙ (Z₁ + iZ₂)) with Z₁, Z₂ independent standard normals has Re Y
//! exactly N(0, C) on the grid. The torus is enlarged until the smallest eigenvalue is ≥ 0 up to
//! rounding; what remains negative is clipped to 0 and reported ([`Embedding::clipped`]), and a
//! field whose clipping would change its variance by more than [`MAX_CLIPPED`] is refused. On
//! the paper plate (799 × 399 midpoint grid, torus 1600 × 800) no enlargement is needed up to
//! λ = 4δ for either covariance: the smallest eigenvalue is +6e-7 of the largest (exponential)
//! or −2e-16 (Gaussian, rounding; clipped 5e-15). Negative eigenvalues appear when λ nears the
//! lattice size (e.g. a 20 × 20 grid at λ = 10 cells, Gaussian: −1.6e-3 on the minimal torus).
//!
//! Random numbers (documented so that anyone can regenerate a field): ChaCha8 keyed with the
//! caller's 32-byte key, stream 0, read sequentially; torus cell (kx, ky) in order kx-major
//! (index kx·m_y + ky) takes two u64 words x₁, x₂ → u = (x >> 11)·2⁻⁵³, and Box–Muller gives
//! Z₁ + iZ₂ = √(−2 ln(1 − u₁))·e^{2πi u₂}. The FFT is rustfft's scalar planner, whose
//! algorithm choice depends only on the length (its SIMD planners pick kernels by CPU and could
//! round differently elsewhere), and it runs on one thread: a field is a pure function of
//! (grid, covariance, λ, key) on any number of threads, and across machines as far as libm's
//! exp, ln, sin and cos agree. For one key and one torus size, fields at different λ or
//! covariance are filtered from the same noise (common random numbers across λ).

use crate::model::ModelError;
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlannerScalar};
use std::sync::Arc;

/// Correlation function ρ(r) of a unit-variance isotropic field with correlation length λ.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Covariance {
    /// ρ = exp(−r/λ) (Shegufta & Zaiser's choice): rough, continuous but nowhere smooth.
    Exponential,
    /// ρ = exp(−r²/λ²): smooth.
    Gaussian,
}

// Study key `heterogeneity.covariance`.
crate::choices!(Covariance {
    Exponential = "exponential",
    Gaussian = "gaussian",
});

impl Covariance {
    /// ρ(r) for correlation length λ ≥ 0; λ = 0 is white noise (ρ = 1 at r = 0, else 0).
    pub fn correlation(self, r: f64, lambda: f64) -> f64 {
        if r == 0.0 {
            return 1.0;
        }
        if lambda == 0.0 {
            return 0.0;
        }
        let t = r / lambda;
        match self {
            Covariance::Exponential => (-t).exp(),
            Covariance::Gaussian => (-t * t).exp(),
        }
    }
}

/// The torus a field was sampled on, and how exact the sample is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Embedding {
    /// Torus size in grid cells (m_x, m_y).
    pub mx: usize,
    /// Embedding rows.
    pub my: usize,
    /// Smallest eigenvalue before clipping, relative to the largest (≥ 0 ⇔ exact).
    pub min_eigenvalue: f64,
    /// Σ|Λ⁻|/ΣΛ over the clipped negative eigenvalues: the variance the clipping adds (the
    /// sampled field has variance 1 + `clipped` and a covariance off by at most that much).
    pub clipped: f64,
}

/// One sample of a zero-mean unit-variance field on an nx × ny grid of spacing `spacing`.
#[derive(Debug, Clone, PartialEq)]
pub struct GaussianField {
    /// Columns of the field.
    pub nx: usize,
    /// Rows of the field.
    pub ny: usize,
    /// Grid spacing h, m.
    pub spacing: f64,
    /// Values, row-major: `values[j·nx + i]` at (i·h, j·h).
    pub values: Vec<f64>,
    /// The circulant embedding it was sampled on.
    pub embedding: Embedding,
}

impl GaussianField {
    /// The value at grid node (i, j).
    #[inline]
    pub fn at(&self, i: usize, j: usize) -> f64 {
        self.values[j * self.nx + i]
    }
}

/// Eigenvalues below −this × the largest are not rounding: the torus is enlarged. Rounding in
/// the DFT of c is about ε·Σ|c| ≈ 1e-16 × the largest eigenvalue (Λ_max = Σc), so 1e-10 leaves
/// six orders of margin.
const ROUNDING: f64 = 1e-10;

/// Torus enlargements tried (each ×1.5 per axis, 3.4× in all) before clipping: enough for λ up to
/// about the lattice size (a 20 × 20 grid at λ = 20 cells clips 6e-6 after three), beyond which
/// the memory grows faster than the clipping falls.
const MAX_ENLARGEMENTS: usize = 3;

/// The largest clipping accepted (the sampled variance is then within 0.1 % of 1, far below
/// what one lattice's field can resolve); beyond it λ is too long for the lattice.
pub const MAX_CLIPPED: f64 = 1e-3;

/// Samples a field with correlation `covariance`, length `lambda` (m, ≥ 0) on an nx × ny grid of
/// spacing `spacing` (m), from the ChaCha8 key `key`.
pub fn sample(
    nx: usize,
    ny: usize,
    spacing: f64,
    covariance: Covariance,
    lambda: f64,
    key: [u8; 32],
) -> Result<GaussianField, ModelError> {
    if nx == 0 || ny == 0 {
        return Err(ModelError::invalid(
            "heterogeneity.field",
            format!("needs a non-empty grid, got {nx} × {ny}"),
        ));
    }
    crate::model::material::positive("heterogeneity.field.spacing", spacing)?;
    if !(lambda.is_finite() && lambda >= 0.0) {
        return Err(ModelError::invalid(
            "heterogeneity.correlation_length",
            format!("must be a finite number ≥ 0, got {lambda}"),
        ));
    }
    let mut planner = FftPlannerScalar::<f64>::new();
    let (mut mx, mut my) = (minimal_torus(nx), minimal_torus(ny));
    let mut tries = 0;
    let (mut sqrt_lambda, embedding) = loop {
        let (eig, emb) = eigenvalues(&mut planner, mx, my, spacing, covariance, lambda);
        if emb.min_eigenvalue >= -ROUNDING || tries == MAX_ENLARGEMENTS {
            break (eig, emb);
        }
        tries += 1;
        mx = fast_size(mx + mx / 2);
        my = fast_size(my + my / 2);
    };
    if embedding.clipped > MAX_CLIPPED {
        return Err(ModelError::invalid(
            "heterogeneity.correlation_length",
            format!(
                "λ = {lambda:.4e} m is too long for a {nx} × {ny} grid of spacing {spacing:.4e} m: \
                 its circulant embedding stays indefinite (clipping would add {:.2e} to the \
                 variance)",
                embedding.clipped
            ),
        ));
    }
    // Z in the transposed (kx-major) layout the eigenvalues come in, scaled by √(Λ/m).
    let mut rng = ChaCha8Rng::from_seed(key);
    let mut buf: Vec<Complex<f64>> = sqrt_lambda
        .drain(..)
        .map(|s| {
            let u1 = unit(rng.next_u64());
            let u2 = unit(rng.next_u64());
            let r = (-2.0 * (1.0 - u1).ln()).sqrt() * s;
            let (sin, cos) = (std::f64::consts::TAU * u2).sin_cos();
            Complex::new(r * cos, r * sin)
        })
        .collect();
    // DFT over ky (rows of the transposed layout), back to [ky][kx], DFT over kx of the rows
    // that are in the grid.
    let fy = planner.plan_fft_forward(my);
    process(&fy, &mut buf);
    let mut rows = vec![Complex::new(0.0, 0.0); mx * my];
    transpose::transpose(&buf, &mut rows, my, mx);
    drop(buf);
    let fx = planner.plan_fft_forward(mx);
    let used = &mut rows[..mx * ny];
    process(&fx, used);
    let mut values = Vec::with_capacity(nx * ny);
    for row in used.chunks_exact(mx) {
        values.extend(row[..nx].iter().map(|z| z.re));
    }
    Ok(GaussianField {
        nx,
        ny,
        spacing,
        values,
        embedding,
    })
}

/// u ∈ [0, 1) from the top 53 bits of a u64 (the same map as the bond draws).
#[inline]
fn unit(x: u64) -> f64 {
    (x >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// The smallest torus without wrap-around: m ≥ 2(n − 1), of a size the FFT likes.
fn minimal_torus(n: usize) -> usize {
    fast_size((2 * (n - 1)).max(1))
}

/// The smallest 2^a·3^b·5^c ≥ n (rustfft is fastest on these).
fn fast_size(n: usize) -> usize {
    let mut best = n.next_power_of_two();
    let mut p5 = 1;
    while p5 < best {
        let mut p35 = p5;
        while p35 < best {
            let mut p = p35;
            while p < n {
                p *= 2;
            }
            best = best.min(p);
            p35 *= 3;
        }
        p5 *= 5;
    }
    best
}

/// Forward DFT of every row of length `fft.len()` in `buf`.
fn process(fft: &Arc<dyn Fft<f64>>, buf: &mut [Complex<f64>]) {
    let mut scratch = vec![Complex::new(0.0, 0.0); fft.get_inplace_scratch_len()];
    fft.process_with_scratch(buf, &mut scratch);
}

/// √(Λ/m) in transposed layout (index kx·m_y + ky), negatives clipped, and the embedding
/// report.
fn eigenvalues(
    planner: &mut FftPlannerScalar<f64>,
    mx: usize,
    my: usize,
    h: f64,
    covariance: Covariance,
    lambda: f64,
) -> (Vec<f64>, Embedding) {
    let lag = |k: usize, m: usize| k.min(m - k) as f64;
    let mut c: Vec<Complex<f64>> = Vec::with_capacity(mx * my);
    for ky in 0..my {
        let dy = lag(ky, my);
        for kx in 0..mx {
            let r = h * (lag(kx, mx).powi(2) + dy * dy).sqrt();
            c.push(Complex::new(covariance.correlation(r, lambda), 0.0));
        }
    }
    process(&planner.plan_fft_forward(mx), &mut c);
    let mut t = vec![Complex::new(0.0, 0.0); mx * my];
    transpose::transpose(&c, &mut t, mx, my);
    drop(c);
    process(&planner.plan_fft_forward(my), &mut t);
    let (mut lo, mut hi, mut neg, mut sum) = (f64::INFINITY, 0.0f64, 0.0, 0.0);
    for z in &t {
        // c is real and even, so Λ is real; z.im is rounding.
        lo = lo.min(z.re);
        hi = hi.max(z.re);
        sum += z.re.max(0.0);
        neg -= z.re.min(0.0);
    }
    let m = (mx * my) as f64;
    let roots = t.iter().map(|z| (z.re.max(0.0) / m).sqrt()).collect();
    let emb = Embedding {
        mx,
        my,
        min_eigenvalue: lo / hi,
        clipped: neg / (sum - neg),
    };
    (roots, emb)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_sizes() {
        assert_eq!(fast_size(1), 1);
        assert_eq!(fast_size(7), 8);
        assert_eq!(fast_size(1596), 1600);
        assert_eq!(fast_size(796), 800);
        assert_eq!(fast_size(11), 12);
    }

    // The torus grows until the embedding is non-negative definite (20 × 20 grid, Gaussian,
    // λ = 10 cells: smallest eigenvalue −1.6e-3 of the largest on the minimal 40 × 40 torus,
    // −9.5e-11 on 90 × 90, numpy.fft.fft2 of the same first row); λ = 40 cells stays indefinite
    // (clipping 1.9e-2 after three enlargements) and is refused.
    #[test]
    fn torus_grows_until_non_negative_definite() {
        let k = [3u8; 32];
        let f = sample(20, 20, 1.0, Covariance::Gaussian, 10.0, k).unwrap();
        assert_eq!((f.embedding.mx, f.embedding.my), (90, 90));
        assert!(f.embedding.min_eigenvalue >= -ROUNDING && f.embedding.clipped < 1e-8);
        let err = sample(20, 20, 1.0, Covariance::Gaussian, 40.0, k).unwrap_err();
        assert_eq!(err.key, "heterogeneity.correlation_length");
        let small = sample(20, 20, 1.0, Covariance::Exponential, 5.0, k).unwrap();
        assert_eq!((small.embedding.mx, small.embedding.my), (40, 40));
        assert_eq!(small.embedding.clipped, 0.0);
    }

    #[test]
    fn bad_input_is_an_error() {
        let k = [0u8; 32];
        assert!(sample(0, 3, 1.0, Covariance::Gaussian, 1.0, k).is_err());
        assert!(sample(3, 3, 0.0, Covariance::Gaussian, 1.0, k).is_err());
        assert!(sample(3, 3, 1.0, Covariance::Gaussian, -1.0, k).is_err());
        assert!(sample(3, 3, 1.0, Covariance::Gaussian, f64::NAN, k).is_err());
        assert!(sample(1, 1, 1.0, Covariance::Exponential, 0.0, k).is_ok());
    }
}
