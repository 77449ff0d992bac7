//! The force loop: the hot path of every run.
//! (Longer than 500 lines: the band pass, its instruction-set variants and the state layout
//! they rely on are read together.)
//!
//! # Data layout (why it is fast)
//! The lattice is uniform, so the family of a point is a list of offsets, not a neighbour list:
//! the loop is a stencil. For each half-stencil offset k = (a, b) and each lattice row, the
//! pair forces of a whole row of points are computed in one straight loop over contiguous
//! arrays (displacements of row j and of row j + b shifted by a), which LLVM vectorises (AVX-512
//! or AVX2, chosen at run time). Each unordered pair is evaluated once and applied to both ends,
//! as the half-stencil reference in `shared/bench` does; there is no index array to load.
//!
//! Bond state is one byte per unordered pair (0.5 byte per directed bond), stored per band,
//! offset-major: `state[k][row][column]`, so the loop streams through it. The loop only reads
//! it: a bond whose stretch reaches s0 carries no force from that step on (eq 6), and the
//! (rare) rows where that happened are flagged and revisited by a scalar pass that flips the
//! state and books the bond's energy as dissipated. Absent points (ghost frame, deleted points)
//! are bonds in state 0, so boundaries and holes need no branches.
//!
//! # Parallelism and determinism
//! Rows are cut into bands of a fixed height that does not depend on the thread count. A band
//! writes the forces of its own rows directly and the reactions that fall into the next `r`
//! rows (r = horizon radius) into a private halo, which is added afterwards in band order. Every
//! sum is therefore taken in the same order on 1 or many threads: results are bit-identical.
//! The AVX-512, AVX2 and portable versions are this one scalar loop compiled three times
//! (`isa.rs` says why they give bit-identical results too, and how one is chosen soundly).
//!
//! # Per-pair critical stretch (Weibull strength, SPEC §1.5 revision 2)
//! Every model but `weibull` has one critical length |ξ|(1 + s0) per offset ([`PairCoef`]).
//! The Weibull model stores one per pair in [`Band::rcrit`] (f32, the layout of the state,
//! allocated only then). The loops are generic over where they read it ([`CritRows`]) and
//! monomorphised per band, so the per-offset path compiles to the code it was and stays
//! bit-identical, with no per-step cost.

use super::isa::{Isa, Level};
use super::pair_arith::{Arith, Exact, Fast};

/// Constants of one half-stencil offset (a, b).
#[derive(Debug, Clone, Copy)]
pub(crate) struct PairCoef {
    pub a: isize,
    pub b: usize,
    /// ξ components, m.
    pub ax: f64,
    pub ay: f64,
    /// |ξ|, m.
    pub len: f64,
    /// c(ξ)·v_c·Δx²/|ξ|: force density per unit of (|ξ+η| − |ξ|), eq 9 and 18.
    pub cfl: f64,
    /// |ξ|(1 + s0): the bond breaks when |ξ+η| reaches this (eq 6).
    pub rcrit: f64,
    /// ½ c(ξ) |ξ| v_c Δx⁴: pair energy per unit thickness is this × s² (eq 3).
    pub energy: f64,
    /// v_c: the weight of the bond in the damage index (eq 8).
    pub weight: f64,
}

/// Where a row of pairs reads its critical lengths |ξ|(1 + s_c).
trait Critical: Copy {
    /// The first n pairs (so that the loop's bounds checks fold away).
    fn first(self, n: usize) -> Self;
    /// The critical length of pair i of the row, m.
    fn at(self, i: usize) -> f64;
}

/// One critical length for the whole row (every pair of one offset).
#[derive(Clone, Copy)]
struct PerOffset(f64);

impl Critical for PerOffset {
    #[inline(always)]
    fn first(self, _: usize) -> Self {
        self
    }
    #[inline(always)]
    fn at(self, _: usize) -> f64 {
        self.0
    }
}

/// One critical length per pair (a row of [`Band::rcrit`]).
impl Critical for &[f32] {
    #[inline(always)]
    fn first(self, n: usize) -> Self {
        &self[..n]
    }
    #[inline(always)]
    fn at(self, i: usize) -> f64 {
        self[i] as f64
    }
}

/// Which critical lengths a band's loop reads: per offset ([`Offsets`]) or per pair ([`Pairs`]).
trait CritRows {
    type Row<'a>: Critical;
    /// The row of pairs starting at `s0` in the band's layout, along offset `c`.
    fn row<'a>(rcrit: &'a [f32], c: &PairCoef, s0: usize, nx: usize) -> Self::Row<'a>;
}

/// Every model but Weibull: |ξ|(1 + s0) of the offset.
struct Offsets;

impl CritRows for Offsets {
    type Row<'a> = PerOffset;
    #[inline(always)]
    fn row(_: &[f32], c: &PairCoef, _: usize, _: usize) -> PerOffset {
        PerOffset(c.rcrit)
    }
}

/// The Weibull model: [`Band::rcrit`].
struct Pairs;

impl CritRows for Pairs {
    type Row<'a> = &'a [f32];
    #[inline(always)]
    fn row<'a>(rcrit: &'a [f32], _: &PairCoef, s0: usize, nx: usize) -> &'a [f32] {
        &rcrit[s0..s0 + nx]
    }
}

/// Row geometry shared by all bands.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Grid {
    pub nx: usize,
    pub ny: usize,
    pub pad: usize,
    pub width: usize,
    pub radius: usize,
    pub band_rows: usize,
}

impl Grid {
    /// Padded index of the first interior cell of interior row j.
    #[inline]
    pub fn row_start(&self, j: usize) -> usize {
        (j + self.pad) * self.width + self.pad
    }
}

/// The rows [j0, j0 + rows) and the state of the pairs that start in them.
#[derive(Debug, Clone)]
pub(crate) struct Band {
    pub j0: usize,
    pub rows: usize,
    /// `state[(k·rows + l)·nx + i]` for the pair from cell (i, j0 + l) along offset k.
    pub state: Vec<u8>,
    /// Reactions on the `radius` rows above the band: `halo_x[l·width + c]`.
    pub halo_x: Vec<f64>,
    pub halo_y: Vec<f64>,
    /// Rows (k, l) where a bond reached s0 in the last force pass.
    pending: Vec<(u32, u32)>,
    /// Energy of the bonds broken in the last force pass, and their number.
    pub dissipated: f64,
    pub broken: u64,
    /// The pairs broken in the last force pass, (k, l, i), for the damage bookkeeping.
    pub broken_pairs: Vec<(u32, u32, u32)>,
    /// Scratch rows for same-row pairs, kept so the force pass allocates nothing per step.
    tx: Vec<f64>,
    ty: Vec<f64>,
    /// Per-pair critical lengths |ξ|(1 + s_c), m, in the layout of `state`; empty unless the
    /// Weibull model gives each bond its own s_c. f32 rounded up (s_c never shrinks): the
    /// relative error of s_c is below 2⁻²⁴(1 + s_c)/s_c ≈ 6e-5 at s_c = 1e-3, and the array is
    /// half the size of f64 (the loop streams it).
    pub rcrit: Vec<f32>,
}

impl Band {
    pub fn new(j0: usize, rows: usize, offsets: usize, grid: &Grid) -> Band {
        Band {
            j0,
            rows,
            state: vec![0; offsets * rows * grid.nx],
            halo_x: vec![0.0; grid.radius * grid.width],
            halo_y: vec![0.0; grid.radius * grid.width],
            pending: Vec::new(),
            dissipated: 0.0,
            broken: 0,
            broken_pairs: Vec::new(),
            tx: vec![0.0; grid.nx],
            ty: vec![0.0; grid.nx],
            rcrit: Vec::new(),
        }
    }

    #[inline]
    pub fn state_row(&self, k: usize, l: usize, nx: usize) -> &[u8] {
        let s = (k * self.rows + l) * nx;
        &self.state[s..s + nx]
    }
}

/// Which force loop a run uses (`solver.force_loop`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ForceLoop {
    /// [`super::pair_arith::Exact`]: correctly rounded √ and division; the loop every
    /// committed result was computed with.
    #[default]
    Exact,
    /// [`super::pair_arith::Fast`]: 1/|ξ+η| by Newton from an f32 seed, fused multiply-adds;
    /// equal to the exact loop to round-off, about 1.5 times as fast.
    Fast,
}

// Study key `solver.force_loop`.
crate::choices!(ForceLoop {
    Exact = "exact",
    Fast = "fast",
});

/// Pair force of one row of pairs; returns whether any breakable bond reached s0.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn pair_row<R: Critical, A: Arith>(
    ux_p: &[f64],
    uy_p: &[f64],
    ux_q: &[f64],
    uy_q: &[f64],
    st: &[u8],
    fx_p: &mut [f64],
    fy_p: &mut [f64],
    fx_q: &mut [f64],
    fy_q: &mut [f64],
    c: &PairCoef,
    rc: R,
) -> bool {
    let n = st.len();
    let rc = rc.first(n);
    let (ux_p, uy_p, ux_q, uy_q) = (&ux_p[..n], &uy_p[..n], &ux_q[..n], &uy_q[..n]);
    let (fx_p, fy_p, fx_q, fy_q) = (
        &mut fx_p[..n],
        &mut fy_p[..n],
        &mut fx_q[..n],
        &mut fy_q[..n],
    );
    let mut broke = false;
    for i in 0..n {
        let ex = c.ax + (ux_q[i] - ux_p[i]);
        let ey = c.ay + (uy_q[i] - uy_p[i]);
        let r = A::measure(ex, ey);
        let s = st[i];
        let over = r >= A::critical(rc.at(i));
        let live = (s == 2) | ((s == 1) & !over);
        broke |= (s == 1) & over;
        // c s V_j (ξ+η)/|ξ+η| with s = (r − |ξ|)/|ξ| (eq 7, 9).
        let g = A::factor(r, c);
        let g = if live { g } else { 0.0 };
        fx_p[i] = A::add(fx_p[i], g, ex);
        fy_p[i] = A::add(fy_p[i], g, ey);
        fx_q[i] = A::sub(fx_q[i], g, ex);
        fy_q[i] = A::sub(fy_q[i], g, ey);
    }
    broke
}

/// The same for pairs within one row (b = 0): the two ends overlap in memory, so the pair
/// forces go through a buffer first. `gp`: global index of the row in `ux, uy`; `lp`: local
/// index of the row in `fx, fy`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn pair_row_same<R: Critical, A: Arith>(
    ux: &[f64],
    uy: &[f64],
    gp: usize,
    st: &[u8],
    fx: &mut [f64],
    fy: &mut [f64],
    lp: usize,
    tx: &mut [f64],
    ty: &mut [f64],
    c: &PairCoef,
    rc: R,
) -> bool {
    let n = st.len();
    let rc = rc.first(n);
    let gq = (gp as isize + c.a) as usize;
    let (ux_p, uy_p, ux_q, uy_q) = (
        &ux[gp..gp + n],
        &uy[gp..gp + n],
        &ux[gq..gq + n],
        &uy[gq..gq + n],
    );
    let (tx, ty) = (&mut tx[..n], &mut ty[..n]);
    let mut broke = false;
    for i in 0..n {
        let ex = c.ax + (ux_q[i] - ux_p[i]);
        let ey = c.ay + (uy_q[i] - uy_p[i]);
        let r = A::measure(ex, ey);
        let s = st[i];
        let over = r >= A::critical(rc.at(i));
        let live = (s == 2) | ((s == 1) & !over);
        broke |= (s == 1) & over;
        let g = A::factor(r, c);
        let g = if live { g } else { 0.0 };
        tx[i] = g * ex;
        ty[i] = g * ey;
    }
    let (fxp, fyp) = (&mut fx[lp..lp + n], &mut fy[lp..lp + n]);
    for i in 0..n {
        fxp[i] += tx[i];
        fyp[i] += ty[i];
    }
    let lq = (lp as isize + c.a) as usize;
    let (fxq, fyq) = (&mut fx[lq..lq + n], &mut fy[lq..lq + n]);
    for i in 0..n {
        fxq[i] -= tx[i];
        fyq[i] -= ty[i];
    }
    broke
}

/// Forces of one band: `fx, fy` are the band's rows of the padded force arrays (`rows·width`),
/// `ux, uy` the whole padded displacement arrays.
#[inline(always)]
fn band_forces_impl<C: CritRows, A: Arith>(
    grid: &Grid,
    pairs: &[PairCoef],
    ux: &[f64],
    uy: &[f64],
    band: &mut Band,
    fx: &mut [f64],
    fy: &mut [f64],
) {
    let (nx, w, rows, j0) = (grid.nx, grid.width, band.rows, band.j0);
    let Band {
        state,
        halo_x,
        halo_y,
        pending,
        tx,
        ty,
        rcrit,
        ..
    } = band;
    fx.fill(0.0);
    fy.fill(0.0);
    halo_x.fill(0.0);
    halo_y.fill(0.0);
    pending.clear();
    for (k, c) in pairs.iter().enumerate() {
        for l in 0..rows {
            let gp = grid.row_start(j0 + l);
            let s0 = (k * rows + l) * nx;
            let st = &state[s0..s0 + nx];
            let lp = l * w + grid.pad;
            let rc = C::row(rcrit, c, s0, nx);
            let broke = if c.b == 0 {
                pair_row_same::<_, A>(ux, uy, gp, st, fx, fy, lp, tx, ty, c, rc)
            } else {
                let gq = (gp as isize + (c.b * w) as isize + c.a) as usize;
                let (uxp, uyp) = (&ux[gp..gp + nx], &uy[gp..gp + nx]);
                let (uxq, uyq) = (&ux[gq..gq + nx], &uy[gq..gq + nx]);
                let lq = l + c.b;
                let cq = (grid.pad as isize + c.a) as usize;
                if lq < rows {
                    let (fxl, fxh) = fx.split_at_mut(lq * w);
                    let (fyl, fyh) = fy.split_at_mut(lq * w);
                    pair_row::<_, A>(
                        uxp,
                        uyp,
                        uxq,
                        uyq,
                        st,
                        &mut fxl[lp..lp + nx],
                        &mut fyl[lp..lp + nx],
                        &mut fxh[cq..cq + nx],
                        &mut fyh[cq..cq + nx],
                        c,
                        rc,
                    )
                } else {
                    let h = (lq - rows) * w + cq;
                    pair_row::<_, A>(
                        uxp,
                        uyp,
                        uxq,
                        uyq,
                        st,
                        &mut fx[lp..lp + nx],
                        &mut fy[lp..lp + nx],
                        &mut halo_x[h..h + nx],
                        &mut halo_y[h..h + nx],
                        c,
                        rc,
                    )
                }
            };
            if broke {
                pending.push((k as u32, l as u32));
            }
        }
    }
}

// The features of `isa::AVX512_FEATURES`, which `Isa::avx512` checks (`isa::tests` compares).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512bw,avx512dq,avx512vl,avx2,fma,bmi2")]
fn band_forces_avx512<C: CritRows, A: Arith>(
    grid: &Grid,
    pairs: &[PairCoef],
    ux: &[f64],
    uy: &[f64],
    band: &mut Band,
    fx: &mut [f64],
    fy: &mut [f64],
) {
    band_forces_impl::<C, A>(grid, pairs, ux, uy, band, fx, fy)
}

// The features of `isa::AVX2_FEATURES`, which `Isa::avx2` checks.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma,bmi2")]
fn band_forces_avx2<C: CritRows, A: Arith>(
    grid: &Grid,
    pairs: &[PairCoef],
    ux: &[f64],
    uy: &[f64],
    band: &mut Band,
    fx: &mut [f64],
    fy: &mut [f64],
) {
    band_forces_impl::<C, A>(grid, pairs, ux, uy, band, fx, fy)
}

/// Forces of one band, then the state flips and dissipated energy of the bonds that broke.
#[allow(clippy::too_many_arguments)]
pub(crate) fn band_forces(
    isa: Isa,
    floop: ForceLoop,
    grid: &Grid,
    pairs: &[PairCoef],
    ux: &[f64],
    uy: &[f64],
    band: &mut Band,
    fx: &mut [f64],
    fy: &mut [f64],
) {
    let per_offset = band.rcrit.is_empty();
    match (floop, per_offset) {
        (ForceLoop::Exact, true) => {
            dispatch::<Offsets, Exact>(isa, grid, pairs, ux, uy, band, fx, fy)
        }
        (ForceLoop::Exact, false) => {
            dispatch::<Pairs, Exact>(isa, grid, pairs, ux, uy, band, fx, fy)
        }
        (ForceLoop::Fast, true) => {
            dispatch::<Offsets, Fast>(isa, grid, pairs, ux, uy, band, fx, fy)
        }
        (ForceLoop::Fast, false) => dispatch::<Pairs, Fast>(isa, grid, pairs, ux, uy, band, fx, fy),
    }
    settle_breaks(floop, grid, pairs, ux, uy, band);
}

/// The band's force pass on the chosen instruction set.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn dispatch<C: CritRows, A: Arith>(
    isa: Isa,
    grid: &Grid,
    pairs: &[PairCoef],
    ux: &[f64],
    uy: &[f64],
    band: &mut Band,
    fx: &mut [f64],
    fy: &mut [f64],
) {
    match isa.level() {
        // SAFETY: an `Isa` of this level exists only where `Isa::avx512` saw every feature of
        // `isa::AVX512_FEATURES` on this CPU, the kernel's `target_feature` list.
        #[cfg(target_arch = "x86_64")]
        Level::Avx512 => unsafe { band_forces_avx512::<C, A>(grid, pairs, ux, uy, band, fx, fy) },
        // SAFETY: likewise `Isa::avx2` and `isa::AVX2_FEATURES`.
        #[cfg(target_arch = "x86_64")]
        Level::Avx2 => unsafe { band_forces_avx2::<C, A>(grid, pairs, ux, uy, band, fx, fy) },
        _ => band_forces_impl::<C, A>(grid, pairs, ux, uy, band, fx, fy),
    }
}

/// Flips to broken the bonds that reached s_c in the rows the force pass flagged, and books
/// their energy at the moment of breaking as dissipated (SPEC §1.8). Same arithmetic as
/// [`pair_row`] (exact or fast, [`ForceLoop`]), so it finds exactly the bonds the force pass
/// dropped.
fn settle_breaks(
    floop: ForceLoop,
    grid: &Grid,
    pairs: &[PairCoef],
    ux: &[f64],
    uy: &[f64],
    band: &mut Band,
) {
    band.dissipated = 0.0;
    band.broken = 0;
    band.broken_pairs.clear();
    let nx = grid.nx;
    let pending = std::mem::take(&mut band.pending);
    for &(k, l) in &pending {
        let (k, l) = (k as usize, l as usize);
        let c = &pairs[k];
        let gp = grid.row_start(band.j0 + l);
        let gq = (gp as isize + (c.b * grid.width) as isize + c.a) as usize;
        let mut energy = 0.0;
        let mut count = 0;
        let Band {
            state,
            rows,
            broken_pairs,
            rcrit,
            ..
        } = band;
        let s0 = (k * *rows + l) * nx;
        // Per pair for the Weibull model, else per offset (as in the force pass).
        let rc = |i: usize| match rcrit.is_empty() {
            true => c.rcrit,
            false => rcrit[s0 + i] as f64,
        };
        for (i, s) in state[s0..s0 + nx].iter_mut().enumerate() {
            if *s != 1 {
                continue;
            }
            let ex = c.ax + (ux[gq + i] - ux[gp + i]);
            let ey = c.ay + (uy[gq + i] - uy[gp + i]);
            let over = match floop {
                ForceLoop::Exact => Exact::measure(ex, ey) >= Exact::critical(rc(i)),
                ForceLoop::Fast => Fast::measure(ex, ey) >= Fast::critical(rc(i)),
            };
            if over {
                let r = (ex * ex + ey * ey).sqrt();
                *s = 0;
                broken_pairs.push((k as u32, l as u32, i as u32));
                let st = (r - c.len) / c.len;
                energy += c.energy * st * st;
                count += 1;
            }
        }
        band.dissipated += energy;
        band.broken += count;
    }
    band.pending = pending;
    band.pending.clear();
}

/// Adds the halo of the band below to the first rows of a band (`fx, fy`: its rows).
pub(crate) fn add_halo(below: &Band, fx: &mut [f64], fy: &mut [f64]) {
    let n = below.halo_x.len().min(fx.len());
    for (f, h) in fx[..n].iter_mut().zip(&below.halo_x[..n]) {
        *f += h;
    }
    for (f, h) in fy[..n].iter_mut().zip(&below.halo_y[..n]) {
        *f += h;
    }
}
