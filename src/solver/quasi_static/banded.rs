//! A symmetric banded matrix, its Cholesky factor L Lᵀ and the two triangular solves: the
//! coarse problem of the preconditioner ([`super::coarse`]).
//!
//! Why the loops look the way they do: every sum is a chain of subtractions whose order fixes
//! the result to the last bit, and a serial chain runs at one subtraction per FP-add latency
//! (~4 cycles). At the paper's resolution the factor has 14 070 rows of 218 entries, and the
//! plain loops took ~55 % of a beam run's time (solves 40 %, factorisations 15 %; `perf` on
//! `pdstudy scene three-point-bending`). The factorisation and the forward solve advance
//! [`LANES`] rows (or columns) at once: their chains are independent except for the last few
//! terms, which wait for the entries just computed; each chain keeps its order, so the factor
//! and the solution are bit for bit those of the plain loops (tested against them). The
//! backward solve reads a transposed copy of L row by row, instead of L's columns at a stride
//! of a whole row; its chains depend on each other at their first term, so they stay serial
//! (the copy costs the factor's size again, 24 MB at the paper's resolution). Measured: the 1 mm beam to 0.16 mm 6 % faster (319 against 340 s, side by side on a loaded
//! machine), the same curve to the last digit; the coarse solves and factorisations are still
//! ~43 % of its time (`perf`), bound by the serial backward chains and the factor's memory
//! traffic (24 MB). Reordering the sums would go further, but changes every Newton result at
//! round-off.
//!
//! Why hand-written: nodes numbered along the short side make the matrix banded by
//! construction; a sparse direct solver crate would be a large dependency for ~100 lines.

/// Chains advanced together.
const LANES: usize = 4;

/// Lower band of a symmetric n × n matrix of half bandwidth `bw` and its Cholesky factor.
pub(crate) struct Banded {
    n: usize,
    bw: usize,
    /// Entry (i, j), i − bw ≤ j ≤ i, at `a[i * (bw + 1) + (i − j)]`.
    a: Vec<f64>,
    /// The factor L, same layout.
    l: Vec<f64>,
    /// Lᵀ by rows: entry (i, k) of Lᵀ, i ≤ k ≤ i + bw, at `u[i * (bw + 1) + (k − i)]`.
    u: Vec<f64>,
}

impl Banded {
    /// A zero matrix.
    pub fn zeros(n: usize, bw: usize) -> Banded {
        let len = n * (bw + 1);
        Banded {
            n,
            bw,
            a: vec![0.0; len],
            l: vec![0.0; len],
            u: vec![0.0; len],
        }
    }

    /// Sets every entry to zero (the factor is left as it was).
    pub fn clear(&mut self) {
        self.a.fill(0.0);
    }

    /// A(r, s) += v for s ≤ r ≤ s + bw (the lower triangle; the upper is its mirror).
    #[inline]
    pub fn add(&mut self, r: usize, s: usize, v: f64) {
        self.a[r * (self.bw + 1) + (r - s)] += v;
    }

    /// L Lᵀ = A. A pivot at or below 10⁻¹² of the largest diagonal entry (a dof without
    /// stiffness, or one that lost it to round-off) gets a zero row and column: it is decoupled.
    pub fn factorise(&mut self) {
        let (n, bw, w) = (self.n, self.bw, self.bw + 1);
        let scale = (0..n).map(|i| self.a[i * w]).fold(0.0, f64::max);
        self.l.copy_from_slice(&self.a);
        let l = &mut self.l;
        for i in 0..n {
            let lo = i.saturating_sub(bw);
            let mut j0 = lo;
            while j0 <= i {
                let lanes = LANES.min(i + 1 - j0);
                // s_j = a_ij − Σ_{lo ≤ k < j} l_ik l_jk, k ascending for each j: first the
                // terms k < j0 (final entries of row i) for all j of the group together ...
                let mut s = [0.0; LANES];
                for (r, s) in s.iter_mut().enumerate().take(lanes) {
                    *s = l[i * w + (i - j0 - r)];
                }
                // (In a row's last group, lanes past i repeat column i: computed, then dropped.)
                let js: [usize; LANES] = std::array::from_fn(|r| (j0 + r).min(i));
                for k in lo..j0 {
                    let lik = l[i * w + (i - k)];
                    for (s, &j) in s.iter_mut().zip(&js) {
                        *s -= lik * l[j * w + (j - k)];
                    }
                }
                // ... then, in order, the terms j0 ≤ k < j, which need the l_ik just found.
                for (r, &s) in s.iter().enumerate().take(lanes) {
                    let j = j0 + r;
                    let mut s = s;
                    for k in j0..j {
                        s -= l[i * w + (i - k)] * l[j * w + (j - k)];
                    }
                    l[i * w + (i - j)] = if j == i {
                        if s > 1e-12 * scale { s.sqrt() } else { 0.0 }
                    } else {
                        let d = l[j * w];
                        if d > 0.0 { s / d } else { 0.0 }
                    };
                }
                j0 += lanes;
            }
        }
        for k in 0..n {
            for t in 0..=bw.min(k) {
                self.u[(k - t) * w + t] = l[k * w + t];
            }
        }
    }

    /// Solves L Lᵀ x = e in place with the last factor (decoupled dofs give 0).
    pub fn solve(&self, e: &mut [f64]) {
        let (n, bw, w) = (self.n, self.bw, self.bw + 1);
        let (l, u) = (&self.l, &self.u);
        let lo = |i: usize| i.saturating_sub(bw);
        // L y = e: rows i0 … i0 + LANES − 1 together; row i sums k = i − bw … i − 1 in order.
        let mut i0 = 0;
        while i0 < n {
            let lanes = LANES.min(n - i0);
            // Terms k < common are in every row's band; the group's own rows k ≥ i0 come last.
            let common = lo(i0 + lanes - 1).min(i0);
            let mut s = [0.0; LANES];
            for (r, s) in s.iter_mut().enumerate().take(lanes) {
                let i = i0 + r;
                *s = e[i];
                for k in lo(i)..common {
                    *s -= l[i * w + (i - k)] * e[k];
                }
            }
            // (In the last group, lanes past row n − 1 repeat it: computed, then dropped.)
            let is: [usize; LANES] = std::array::from_fn(|r| (i0 + r).min(n - 1));
            for (k, &ek) in e.iter().enumerate().take(i0).skip(common) {
                for (s, &i) in s.iter_mut().zip(&is) {
                    *s -= l[i * w + (i - k)] * ek;
                }
            }
            for (r, &s) in s.iter().enumerate().take(lanes) {
                let i = i0 + r;
                let mut s = s;
                for k in lo(i).max(i0)..i {
                    s -= l[i * w + (i - k)] * e[k];
                }
                let d = l[i * w];
                e[i] = if d > 0.0 { s / d } else { 0.0 };
            }
            i0 += lanes;
        }
        // Lᵀ x = y: row i of Lᵀ sums k = i + 1 … i + bw in order.
        for i in (0..n).rev() {
            let d = u[i * w];
            if d == 0.0 {
                e[i] = 0.0;
                continue;
            }
            let hi = (i + bw + 1).min(n);
            let row = &u[i * w + 1..i * w + (hi - i)];
            let mut s = e[i];
            for (uk, ek) in row.iter().zip(&e[i + 1..hi]) {
                s -= uk * ek;
            }
            e[i] = s / d;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The plain loops (one chain at a time, L read by columns in the backward solve): the
    /// reference the blocked ones must equal bit for bit. Returns the factor.
    fn plain(a: &[f64], n: usize, bw: usize, e: &mut [f64]) -> Vec<f64> {
        let w = bw + 1;
        let scale = (0..n).map(|i| a[i * w]).fold(0.0, f64::max);
        let mut l = a.to_vec();
        for i in 0..n {
            let lo = i.saturating_sub(bw);
            for j in lo..=i {
                let mut s = l[i * w + (i - j)];
                for k in lo..j {
                    s -= l[i * w + (i - k)] * l[j * w + (j - k)];
                }
                l[i * w + (i - j)] = if j == i {
                    if s > 1e-12 * scale { s.sqrt() } else { 0.0 }
                } else {
                    let d = l[j * w];
                    if d > 0.0 { s / d } else { 0.0 }
                };
            }
        }
        for i in 0..n {
            let mut s = e[i];
            for k in i.saturating_sub(bw)..i {
                s -= l[i * w + (i - k)] * e[k];
            }
            let d = l[i * w];
            e[i] = if d > 0.0 { s / d } else { 0.0 };
        }
        for i in (0..n).rev() {
            let d = l[i * w];
            if d == 0.0 {
                e[i] = 0.0;
                continue;
            }
            let mut s = e[i];
            for k in i + 1..(i + bw + 1).min(n) {
                s -= l[k * w + (k - i)] * e[k];
            }
            e[i] = s / d;
        }
        l
    }

    /// A random SPD band (B Bᵀ of a random lower band of half its width, plus 0.1 on the
    /// diagonal) with some dofs without stiffness, as the coarse matrix has where no free
    /// point is in a hat.
    fn random_band(n: usize, bw: usize, seed: u64) -> Banded {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let half = bw / 2;
        let mut b = vec![0.0; n * n];
        for i in 0..n {
            for j in i.saturating_sub(half)..=i {
                b[i * n + j] = rng.random::<f64>() - 0.5;
            }
        }
        let mut m = Banded::zeros(n, bw);
        let dead = |i: usize| i % 17 == 5;
        for i in 0..n {
            for j in i.saturating_sub(bw)..=i {
                if dead(i) || dead(j) {
                    continue;
                }
                let v: f64 = (0..n).map(|k| b[i * n + k] * b[j * n + k]).sum();
                m.add(i, j, v + if i == j { 0.1 } else { 0.0 });
            }
        }
        m
    }

    /// Quantity: the factor and the solution of the blocked loops against the plain ones, for
    /// bands narrower and wider than the lanes and sizes not a multiple of them. Reference:
    /// equal bit for bit (each sum keeps its order). Then the solution itself: |A x − e| ≤
    /// 10⁻¹⁰ max|e| (these bands have cond ≲ 10³ and rows of ≤ 83 terms, so the round-off of a
    /// backward-stable Cholesky solve is ≲ 10³ · 83 · 2.2·10⁻¹⁶ ≈ 2·10⁻¹¹).
    #[test]
    fn the_blocked_factor_and_solves_equal_the_plain_loops_bit_for_bit() {
        for (n, bw, seed) in [(1, 0, 1), (7, 2, 2), (50, 3, 3), (103, 9, 4), (230, 41, 5)] {
            let mut m = random_band(n, bw, seed);
            m.factorise();
            let mut rng = ChaCha8Rng::seed_from_u64(seed + 100);
            let e0: Vec<f64> = (0..n).map(|_| rng.random::<f64>() - 0.5).collect();
            let (mut x, mut y) = (e0.clone(), e0.clone());
            m.solve(&mut x);
            let l = plain(&m.a, n, bw, &mut y);
            let same =
                |p: &[f64], q: &[f64]| p.iter().zip(q).all(|(p, q)| p.to_bits() == q.to_bits());
            assert!(same(&l, &m.l), "factor n {n} bw {bw}");
            assert!(same(&x, &y), "solution n {n} bw {bw}");
            let w = bw + 1;
            let norm = e0.iter().map(|v| v.abs()).fold(0.0, f64::max);
            let mut worst: f64 = 0.0;
            for i in 0..n {
                if m.a[i * w] == 0.0 {
                    assert_eq!(x[i], 0.0, "a decoupled dof gets 0");
                    continue;
                }
                let mut ax = 0.0;
                let (lo, hi) = (i.saturating_sub(bw), (i + bw + 1).min(n));
                for (j, xj) in x.iter().enumerate().take(hi).skip(lo) {
                    let (r, s) = if j <= i { (i, j) } else { (j, i) };
                    ax += m.a[r * w + (r - s)] * xj;
                }
                worst = worst.max((ax - e0[i]).abs() / norm);
            }
            assert!(
                worst <= 1e-10,
                "n {n} bw {bw}: |A x − e| = {worst:e} of max|e|"
            );
        }
    }
}
