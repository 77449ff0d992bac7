//! Bond sweeps of the quasi-static solver, on the same stencil and band layout as the force
//! loop (`solver::force`): the internal force with a frozen bond set (no bond breaks while
//! the solver iterates), the product with the stiffness (the tangent below), and its 2×2 diagonal
//! blocks.
//!
//! Why not the force loop: it drops a bond the moment its stretch reaches s0 (eq 6), which is
//! right for dynamics but makes a quasi-static crack depend on the iteration path. Here bonds
//! only break in [`super::breaking`], between converged states.
//!
//! The stiffness of a pair is the tangent of eq 9 at the current displacements, with its
//! geometric term kept where the bond is stretched: K_b = cfl [ŷŷᵀ + g (I − ŷŷᵀ)], ŷ the bond's
//! direction in the current configuration y = ξ + η, g = max(0, 1 − |ξ|/|y|) (≈ the stretch).
//! Why the current direction and not ξ̂ (the small-strain stiffness, constant for a bond set):
//! a point or fragment held by a single bond, or by collinear ones, is a mechanism, and its
//! residual lies along its bonds' *current* directions; on K(ξ̂) that residual has a part
//! outside the range of K, CG grows the mechanism without bound and Newton swings the fragment
//! back and forth (heterogeneous beams at m = 3 hung or diverged this way). Why the geometric
//! term: across a taut chain of collinear bonds the material term leaves a stiffness of the
//! order of the chain's kink angle squared, far below the tension's f/|y|, and Newton on it
//! overshoots by that ratio and oscillates (a cracked correlated-field beam crawled at 1/16 of
//! its step this way). It is dropped for compressed bonds, where it is negative, so K stays
//! symmetric positive semi-definite and CG does not break down on a consistent system. K
//! depends on the displacements, so it is re-read at every product (a square root and a
//! division per bond, as in the residual).
//!
//! Each pair is evaluated once and applied to both ends; a band writes its own rows and a halo
//! for the `radius` rows above, added afterwards in band order: results are bit-identical on
//! any number of threads (as in the force loop).

use crate::solver::PdSystem;
use crate::solver::force::{Band, ForceLoop, Grid, PairCoef};
use crate::solver::isa::{Isa, Level};
use crate::solver::pair_arith::{Arith, Exact, Fast};
use rayon::prelude::*;
use std::marker::PhantomData;

/// Row buffers and halos of one band.
pub(crate) struct BandScratch {
    halo: [Vec<f64>; 3],
    t: [Vec<f64>; 3],
    acc: Vec<f64>,
    /// Rows (k, l) where a breakable bond reached its critical stretch.
    pub flagged: Vec<(u32, u32)>,
}

/// Scratch space of the sweeps, allocated once per driver.
pub(crate) struct Sweeps {
    grid: Grid,
    isa: Isa,
    /// The arithmetic of `solver.force_loop` ([`crate::solver::pair_arith`]).
    floop: ForceLoop,
    pub bands: Vec<BandScratch>,
}

/// What one sweep computes for a row of pairs: `t[n][i]` is added to end p and
/// `Q_SIGN · t[n][i]` to end q; `acc[i]` is summed over the band. `xp`, `xq`: the swept
/// vector at the row's p and q ends; `u`: the displacements (u_x, u_y at p, then at q), which
/// give the bonds' current directions.
trait RowOp<const N: usize>: Sync {
    const Q_SIGN: f64;
    /// Whether the sweep decides which rows the break pass examines (the residual does).
    const FLAGS: bool = false;
    /// Returns whether a breakable bond of the row reached its critical stretch.
    #[allow(clippy::too_many_arguments)]
    fn row(
        &self,
        c: &PairCoef,
        st: &[u8],
        xp: [&[f64]; 2],
        xq: [&[f64]; 2],
        u: [&[f64]; 4],
        t: &mut [Vec<f64>; 3],
        acc: &mut [f64],
    ) -> bool;
}

/// Internal force density F(u) of the intact bonds (frozen: an over-stretched bond still
/// carries its force and is only flagged), and the elastic energy (½ c s² |ξ| V V, eq 3) in acc.
struct Residual<A>(PhantomData<A>);

impl<A: Arith + Sync> RowOp<2> for Residual<A> {
    const Q_SIGN: f64 = -1.0;
    const FLAGS: bool = true;
    #[inline(always)]
    fn row(
        &self,
        c: &PairCoef,
        st: &[u8],
        xp: [&[f64]; 2],
        xq: [&[f64]; 2],
        _u: [&[f64]; 4],
        t: &mut [Vec<f64>; 3],
        acc: &mut [f64],
    ) -> bool {
        let n = st.len();
        let (uxp, uyp, uxq, uyq) = (&xp[0][..n], &xp[1][..n], &xq[0][..n], &xq[1][..n]);
        let [t0, t1, _] = t;
        let (t0, t1, acc) = (&mut t0[..n], &mut t1[..n], &mut acc[..n]);
        let mut over = false;
        for i in 0..n {
            let ex = c.ax + (uxq[i] - uxp[i]);
            let ey = c.ay + (uyq[i] - uyp[i]);
            let r = A::measure(ex, ey);
            let s = st[i];
            let live = s != 0;
            over |= (s == 1) & (r >= A::flag_at(c.rcrit));
            let g = A::factor(r, c);
            let g = if live { g } else { 0.0 };
            t0[i] = g * ex;
            t1[i] = g * ey;
            let sr = A::stretch(r, c);
            acc[i] += if live { c.energy * sr * sr } else { 0.0 };
        }
        over
    }
}

/// y = K x with the stiffness at the current displacements: the pair term
/// cfl [(1 − g)(ŷ·Δ) ŷ + g Δ], Δ = x_p − x_q, g = max(0, 1 − |ξ|/|y|).
struct Product<A>(PhantomData<A>);

impl<A: Arith + Sync> RowOp<2> for Product<A> {
    const Q_SIGN: f64 = -1.0;
    #[inline(always)]
    fn row(
        &self,
        c: &PairCoef,
        st: &[u8],
        xp: [&[f64]; 2],
        xq: [&[f64]; 2],
        u: [&[f64]; 4],
        t: &mut [Vec<f64>; 3],
        _acc: &mut [f64],
    ) -> bool {
        let n = st.len();
        let (uxp, uyp, uxq, uyq) = (&u[0][..n], &u[1][..n], &u[2][..n], &u[3][..n]);
        let (xxp, xyp, xxq, xyq) = (&xp[0][..n], &xp[1][..n], &xq[0][..n], &xq[1][..n]);
        let [t0, t1, _] = t;
        let (t0, t1) = (&mut t0[..n], &mut t1[..n]);
        for i in 0..n {
            let ex = c.ax + (uxq[i] - uxp[i]);
            let ey = c.ay + (uyq[i] - uyp[i]);
            let r2 = ex * ex + ey * ey;
            let g = (1.0 - A::len_over(r2, c.len)).max(0.0);
            let (dx, dy) = (xxp[i] - xxq[i], xyp[i] - xyq[i]);
            let a = A::per_r2((1.0 - g) * (ex * dx + ey * dy), r2);
            let k = if st[i] != 0 { c.cfl } else { 0.0 };
            t0[i] = k * (a * ex + g * dx);
            t1[i] = k * (a * ey + g * dy);
        }
        false
    }
}

/// The 2×2 diagonal blocks of K at the current displacements: (Kxx, Kxy, Kyy) per point.
struct Diagonal<A>(PhantomData<A>);

impl<A: Arith + Sync> RowOp<3> for Diagonal<A> {
    const Q_SIGN: f64 = 1.0;
    #[inline(always)]
    fn row(
        &self,
        c: &PairCoef,
        st: &[u8],
        _xp: [&[f64]; 2],
        _xq: [&[f64]; 2],
        u: [&[f64]; 4],
        t: &mut [Vec<f64>; 3],
        _acc: &mut [f64],
    ) -> bool {
        let n = st.len();
        let (uxp, uyp, uxq, uyq) = (&u[0][..n], &u[1][..n], &u[2][..n], &u[3][..n]);
        let [t0, t1, t2] = t;
        let (t0, t1, t2) = (&mut t0[..n], &mut t1[..n], &mut t2[..n]);
        for i in 0..n {
            let ex = c.ax + (uxq[i] - uxp[i]);
            let ey = c.ay + (uyq[i] - uyp[i]);
            let r2 = ex * ex + ey * ey;
            let g = (1.0 - A::len_over(r2, c.len)).max(0.0);
            let k = if st[i] != 0 { c.cfl } else { 0.0 };
            let a = A::per_r2(1.0 - g, r2);
            t0[i] = k * (a * ex * ex + g);
            t1[i] = k * a * ex * ey;
            t2[i] = k * (a * ey * ey + g);
        }
        false
    }
}

/// The 2×2 diagonal blocks of the stiffness at rest, Σ c ξξᵀ/|ξ|² over the intact bonds: they
/// depend on the bond set alone, so they tell which points are held by collinear bonds (a
/// mechanism) whatever the displacements (at a displaced state the same blocks are singular
/// only to the strain, ~10⁻⁶ of their trace, and the tension term hides them).
struct RestDiagonal;

impl RowOp<3> for RestDiagonal {
    const Q_SIGN: f64 = 1.0;
    #[inline(always)]
    fn row(
        &self,
        c: &PairCoef,
        st: &[u8],
        _xp: [&[f64]; 2],
        _xq: [&[f64]; 2],
        _u: [&[f64]; 4],
        t: &mut [Vec<f64>; 3],
        _acc: &mut [f64],
    ) -> bool {
        let n = st.len();
        let k = c.cfl / (c.len * c.len);
        let (xx, xy, yy) = (k * c.ax * c.ax, k * c.ax * c.ay, k * c.ay * c.ay);
        let [t0, t1, t2] = t;
        for (i, &s) in st.iter().enumerate().take(n) {
            let on = if s != 0 { 1.0 } else { 0.0 };
            t0[i] = on * xx;
            t1[i] = on * xy;
            t2[i] = on * yy;
        }
        false
    }
}

impl Sweeps {
    pub fn new(sys: &PdSystem) -> Sweeps {
        let g = sys.grid;
        let bands = sys
            .bands
            .iter()
            .map(|_| BandScratch {
                halo: std::array::from_fn(|_| vec![0.0; g.radius * g.width]),
                t: std::array::from_fn(|_| vec![0.0; g.nx]),
                acc: vec![0.0; g.nx],
                flagged: Vec::new(),
            })
            .collect();
        Sweeps {
            grid: g,
            isa: sys.isa(),
            floop: sys.force_loop(),
            bands,
        }
    }

    /// F(u) + b into `f` (padded arrays) with the bond set frozen; returns the elastic energy
    /// per unit thickness (J/m) and leaves in `bands[..].flagged` the rows with a breakable bond
    /// at or beyond its critical stretch.
    pub fn residual(&mut self, sys: &PdSystem, mut f: [&mut [f64]; 2]) -> f64 {
        let u = [&sys.ux[..], &sys.uy[..]];
        let e = match self.floop {
            ForceLoop::Exact => self.sweep(sys, &Residual::<Exact>(PhantomData), u, &mut f),
            ForceLoop::Fast => self.sweep(sys, &Residual::<Fast>(PhantomData), u, &mut f),
        };
        for &(p, bx, by) in sys.loads.iter().flatten() {
            f[0][p] += bx;
            f[1][p] += by;
        }
        e
    }

    /// y = K x (the stiffness of the intact bonds at the current displacements).
    pub fn product(&mut self, sys: &PdSystem, x: [&[f64]; 2], mut y: [&mut [f64]; 2]) {
        match self.floop {
            ForceLoop::Exact => self.sweep(sys, &Product::<Exact>(PhantomData), x, &mut y),
            ForceLoop::Fast => self.sweep(sys, &Product::<Fast>(PhantomData), x, &mut y),
        };
    }

    /// The 2×2 diagonal blocks of K (at the current displacements) into (xx, xy, yy).
    pub fn diagonal(&mut self, sys: &PdSystem, mut d: [&mut [f64]; 3]) {
        let z: &[f64] = &sys.ux;
        match self.floop {
            ForceLoop::Exact => self.sweep(sys, &Diagonal::<Exact>(PhantomData), [z, z], &mut d),
            ForceLoop::Fast => self.sweep(sys, &Diagonal::<Fast>(PhantomData), [z, z], &mut d),
        };
    }

    /// The blocks of [`RestDiagonal`] into (xx, xy, yy).
    pub fn rest_diagonal(&mut self, sys: &PdSystem, mut d: [&mut [f64]; 3]) {
        let z: &[f64] = &sys.ux;
        self.sweep(sys, &RestDiagonal, [z, z], &mut d);
    }

    /// Whether the last residual sweep flagged any bond at its critical stretch.
    pub fn any_flagged(&self) -> bool {
        self.bands.iter().any(|b| !b.flagged.is_empty())
    }

    fn sweep<const N: usize, O: RowOp<N>>(
        &mut self,
        sys: &PdSystem,
        op: &O,
        x: [&[f64]; 2],
        out: &mut [&mut [f64]; N],
    ) -> f64 {
        let g = self.grid;
        let chunk = g.band_rows * g.width;
        let (lo, hi) = (g.pad * g.width, (g.pad + g.ny) * g.width);
        // Rows outside the interior (ghost frame) are never written: keep them zero.
        let mut iters = out.each_mut().map(|o| o[lo..hi].chunks_mut(chunk));
        let mut work = Vec::with_capacity(sys.bands.len());
        for (b, s) in sys.bands.iter().zip(self.bands.iter_mut()) {
            let o: [&mut [f64]; N] =
                std::array::from_fn(|n| iters[n].next().expect("one chunk per band"));
            work.push((b, s, o));
        }
        let (isa, pairs) = (self.isa, &sys.pairs);
        let u: [&[f64]; 2] = [&sys.ux, &sys.uy];
        let sums: Vec<f64> = work
            .par_iter_mut()
            .map(|(band, s, o)| band_sweep(isa, &g, pairs, op, x, u, band, s, o))
            .collect();
        // Halos in band order: band b's halo lands on the first rows of band b + 1 (a band is
        // at least `radius` rows high).
        for b in 1..work.len() {
            let (below, here) = work.split_at_mut(b);
            let (halo, o) = (&below[b - 1].1.halo, &mut here[0].2);
            for n in 0..N {
                let len = halo[n].len().min(o[n].len());
                for (y, h) in o[n][..len].iter_mut().zip(&halo[n][..len]) {
                    *y += h;
                }
            }
        }
        sums.iter().sum()
    }
}

/// One band of a sweep: zero its rows, visit every pair row, scatter to both ends.
#[allow(clippy::too_many_arguments)]
fn band_sweep<const N: usize, O: RowOp<N>>(
    isa: Isa,
    g: &Grid,
    pairs: &[PairCoef],
    op: &O,
    x: [&[f64]; 2],
    u: [&[f64]; 2],
    band: &Band,
    s: &mut BandScratch,
    out: &mut [&mut [f64]; N],
) -> f64 {
    match isa.level() {
        // SAFETY: an `Isa` of this level exists only where `Isa::avx512` saw every feature of
        // `isa::AVX512_FEATURES` on this CPU, the kernel's `target_feature` list.
        #[cfg(target_arch = "x86_64")]
        Level::Avx512 => unsafe { band_sweep_avx512(g, pairs, op, x, u, band, s, out) },
        // SAFETY: likewise `Isa::avx2` and `isa::AVX2_FEATURES`.
        #[cfg(target_arch = "x86_64")]
        Level::Avx2 => unsafe { band_sweep_avx2(g, pairs, op, x, u, band, s, out) },
        _ => band_sweep_impl(g, pairs, op, x, u, band, s, out),
    }
}

// The features of `isa::AVX512_FEATURES`, which `Isa::avx512` checks (`isa::tests` compares).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512bw,avx512dq,avx512vl,avx2,fma,bmi2")]
#[allow(clippy::too_many_arguments)]
fn band_sweep_avx512<const N: usize, O: RowOp<N>>(
    g: &Grid,
    pairs: &[PairCoef],
    op: &O,
    x: [&[f64]; 2],
    u: [&[f64]; 2],
    band: &Band,
    s: &mut BandScratch,
    out: &mut [&mut [f64]; N],
) -> f64 {
    band_sweep_impl(g, pairs, op, x, u, band, s, out)
}

// The features of `isa::AVX2_FEATURES`, which `Isa::avx2` checks.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma,bmi2")]
#[allow(clippy::too_many_arguments)]
fn band_sweep_avx2<const N: usize, O: RowOp<N>>(
    g: &Grid,
    pairs: &[PairCoef],
    op: &O,
    x: [&[f64]; 2],
    u: [&[f64]; 2],
    band: &Band,
    s: &mut BandScratch,
    out: &mut [&mut [f64]; N],
) -> f64 {
    band_sweep_impl(g, pairs, op, x, u, band, s, out)
}

#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn band_sweep_impl<const N: usize, O: RowOp<N>>(
    g: &Grid,
    pairs: &[PairCoef],
    op: &O,
    x: [&[f64]; 2],
    u: [&[f64]; 2],
    band: &Band,
    s: &mut BandScratch,
    out: &mut [&mut [f64]; N],
) -> f64 {
    let (nx, w, rows, j0) = (g.nx, g.width, band.rows, band.j0);
    for o in out.iter_mut() {
        o.fill(0.0);
    }
    for h in s.halo.iter_mut().take(N) {
        h.fill(0.0);
    }
    s.acc.fill(0.0);
    s.flagged.clear();
    for (k, c) in pairs.iter().enumerate() {
        for l in 0..rows {
            let gp = g.row_start(j0 + l);
            let gq = (gp as isize + (c.b * w) as isize + c.a) as usize;
            let st = band.state_row(k, l, nx);
            let xp = [&x[0][gp..gp + nx], &x[1][gp..gp + nx]];
            let xq = [&x[0][gq..gq + nx], &x[1][gq..gq + nx]];
            let up = [
                &u[0][gp..gp + nx],
                &u[1][gp..gp + nx],
                &u[0][gq..gq + nx],
                &u[1][gq..gq + nx],
            ];
            // With a critical length per pair (the Weibull model, `Band::rcrit`) the per-offset
            // test of the row cannot tell: every row of the band is examined by the break pass
            // (once per equilibrium, not per iteration), which reads each pair's own length.
            let over = op.row(c, st, xp, xq, up, &mut s.t, &mut s.acc);
            if over || (!band.rcrit.is_empty() && O::FLAGS) {
                s.flagged.push((k as u32, l as u32));
            }
            let lp = l * w + g.pad;
            let lq = l + c.b;
            let cq = (g.pad as isize + c.a) as usize;
            for (n, o) in out.iter_mut().enumerate() {
                let t = &s.t[n][..nx];
                let yp = &mut o[lp..lp + nx];
                for (y, t) in yp.iter_mut().zip(t) {
                    *y += t;
                }
                let yq = if lq < rows {
                    &mut o[lq * w + cq..lq * w + cq + nx]
                } else {
                    let h = (lq - rows) * w + cq;
                    &mut s.halo[n][h..h + nx]
                };
                for (y, t) in yq.iter_mut().zip(t) {
                    *y += O::Q_SIGN * t;
                }
            }
        }
    }
    s.acc.iter().sum()
}
