//! How one pair's force is computed: the arithmetic of the force loop, apart from its data
//! layout ([`super::force`]). Two versions, chosen per run by `solver.force_loop`:
//!
//! - [`Exact`]: |ξ+η| by a correctly rounded square root, the factor (r − |ξ|)/r by a correctly
//!   rounded division, separate multiplies and adds. The loop every committed result was
//!   computed with; it stays bit-identical to it.
//! - [`Fast`] (issue 19): 1/|ξ+η| from an f32 seed refined by two Newton steps in f64, the
//!   break test on |ξ+η|², fused multiply-adds. On AVX-512 the exact version spends 24 + 16
//!   cycles of the divider per 8 pairs (f64 √ and ÷, measured by `cargo bench --bench limits`);
//!   the seed costs 5.6 + 4.7 cycles (f32 √ and ÷ on 8 lanes) and the Newton steps run on the
//!   FMA ports.
//!
//! The quasi-static sweeps (`quasi_static::kernel`: residual, stiffness product, diagonal) use
//! the same two versions through [`Arith::stretch`], [`Arith::len_over`] and [`Arith::per_r2`].
//!
//! # Accuracy of the fast version
//! The seed's relative error is ≤ 3·2⁻²⁴ ≈ 1.8·10⁻⁷ (conversion, √, ÷, each one f32
//! rounding); a Newton step squares it (e ← 1.5 e²), so after two steps the error is below
//! f64 round-off and 1/|ξ+η| is within 2 ulp of the correctly rounded value (tested). The force
//! factor cfl (1 − |ξ|/|ξ+η|) then carries the exact version's cancellation error, ~10⁻¹⁶/s.
//! A bond breaks when |ξ+η|² ≥ (|ξ|(1 + s_c))², the exact test squared (it differs only where
//! the two sides are within an ulp).
//!
//! # Determinism
//! Both use only IEEE-754 operations with one rounding each (√, ÷, conversion, and in the fast
//! version fused multiply-add, which Rust never introduces on its own), in an order fixed by
//! the lattice: AVX-512, AVX2 and the portable loop give bit-identical results on 1 or many
//! threads. The two versions agree to round-off, not bit for bit.

use super::force::PairCoef;

/// The arithmetic of a pair: what the break test compares, the force factor, the update.
pub(crate) trait Arith: Copy {
    /// The measure of |ξ+η| the break test uses.
    fn measure(ex: f64, ey: f64) -> f64;
    /// The critical length |ξ|(1 + s_c) in the same measure.
    fn critical(rc: f64) -> f64;
    /// g = cfl (r − |ξ|)/r from the measure: the pair force is g (ξ+η) (eq 7, 9).
    fn factor(m: f64, c: &PairCoef) -> f64;
    /// f + g e.
    fn add(f: f64, g: f64, e: f64) -> f64;
    /// f − g e.
    fn sub(f: f64, g: f64, e: f64) -> f64;
    /// The quasi-static residual's flag: a measure at or above this may have reached the
    /// critical length (exact: the test itself; fast: |ξ+η|² against rc² lowered by 4 ulp, so
    /// that the break pass, which decides with the exact test, sees every row it must).
    fn flag_at(rc: f64) -> f64;
    /// The stretch (r − |ξ|)/|ξ| from the measure (eq 2).
    fn stretch(m: f64, c: &PairCoef) -> f64;
    /// |ξ|/|ξ+η| from r2 = |ξ+η|².
    fn len_over(r2: f64, len: f64) -> f64;
    /// x/r2.
    fn per_r2(x: f64, r2: f64) -> f64;
}

/// Correctly rounded √ and division (the loop of every committed result). Its methods are the
/// plain expressions (|ξ+η| by `sqrt`, c·s by division), so the results are those of the
/// straightforward loop, bit for bit.
#[derive(Clone, Copy)]
pub(crate) struct Exact;

impl Arith for Exact {
    #[inline(always)]
    fn measure(ex: f64, ey: f64) -> f64 {
        (ex * ex + ey * ey).sqrt()
    }
    #[inline(always)]
    fn critical(rc: f64) -> f64 {
        rc
    }
    #[inline(always)]
    fn factor(r: f64, c: &PairCoef) -> f64 {
        c.cfl * (r - c.len) / r
    }
    #[inline(always)]
    fn add(f: f64, g: f64, e: f64) -> f64 {
        f + g * e
    }
    #[inline(always)]
    fn sub(f: f64, g: f64, e: f64) -> f64 {
        f - g * e
    }
    #[inline(always)]
    fn flag_at(rc: f64) -> f64 {
        rc
    }
    #[inline(always)]
    fn stretch(r: f64, c: &PairCoef) -> f64 {
        (r - c.len) / c.len
    }
    #[inline(always)]
    fn len_over(r2: f64, len: f64) -> f64 {
        len / r2.sqrt()
    }
    #[inline(always)]
    fn per_r2(x: f64, r2: f64) -> f64 {
        x / r2
    }
}

/// 1/|ξ+η| by Newton from an f32 seed, fused multiply-adds.
#[derive(Clone, Copy)]
pub(crate) struct Fast;

impl Arith for Fast {
    #[inline(always)]
    fn measure(ex: f64, ey: f64) -> f64 {
        ex.mul_add(ex, ey * ey)
    }
    #[inline(always)]
    fn critical(rc: f64) -> f64 {
        rc * rc
    }
    #[inline(always)]
    fn factor(r2: f64, c: &PairCoef) -> f64 {
        // cfl (1 − |ξ| / |ξ+η|)
        (-c.cfl * c.len).mul_add(inv_len(r2), c.cfl)
    }
    #[inline(always)]
    fn add(f: f64, g: f64, e: f64) -> f64 {
        g.mul_add(e, f)
    }
    #[inline(always)]
    fn sub(f: f64, g: f64, e: f64) -> f64 {
        (-g).mul_add(e, f)
    }
    #[inline(always)]
    fn flag_at(rc: f64) -> f64 {
        rc * rc * (1.0 - 4.0 * f64::EPSILON)
    }
    #[inline(always)]
    fn stretch(r2: f64, c: &PairCoef) -> f64 {
        // r/|ξ| − 1 with r = r2 · (1/r).
        (r2 * inv_len(r2)).mul_add(1.0 / c.len, -1.0)
    }
    #[inline(always)]
    fn len_over(r2: f64, len: f64) -> f64 {
        len * inv_len(r2)
    }
    #[inline(always)]
    fn per_r2(x: f64, r2: f64) -> f64 {
        let y = inv_len(r2);
        x * (y * y)
    }
}

/// 1/√r2: an f32 seed refined by two Newton steps y ← y (3/2 − ½ r2 y²).
#[inline(always)]
pub(crate) fn inv_len(r2: f64) -> f64 {
    let y = (1.0 / (r2 as f32).sqrt()) as f64;
    let h = 0.5 * r2;
    let y = y * (-h * y).mul_add(y, 1.5);
    y * (-h * y).mul_add(y, 1.5)
}

#[cfg(test)]
mod tests {
    use super::inv_len;

    #[test]
    fn the_inverse_length_is_within_two_ulp_of_the_correctly_rounded_one() {
        // |ξ+η|² of bonds from 0.1 mm to 30 mm (the scenes' spacings times m), 2 000 values
        // per decade: the f32 seed's error varies across its binade.
        let mut worst = 0.0f64;
        for e in -8..=-3 {
            for j in 0..2000 {
                let r = 10f64.powi(e) * (1.0 + j as f64 / 2000.0 * 9.0);
                let r2 = r * r;
                let exact = 1.0 / r2.sqrt();
                let ulp = exact.next_up() - exact;
                worst = worst.max((inv_len(r2) - exact).abs() / ulp);
            }
        }
        assert!(worst <= 2.0, "worst error {worst} ulp");
    }
}
