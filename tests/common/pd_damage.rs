//! Realistic synthetic `load_damage` fields for the crack-metric tests.
//!
//! A crack is a set of polylines. The field is made the way the solver makes it, on the real
//! stencil: the initial bond states come from the crate's own [`BondRules::assign`] (bonds to
//! absent points do not exist, notch bonds are cut, a fraction M of the bonds is pre-broken
//! with the solver's ChaCha8 draws, SPEC §1.5–1.6); then every bond still intact that crosses
//! a crack polyline is broken by "loading", and optionally intact bonds whose midpoint lies
//! near the crack break with a stated probability (diffuse damage). `load_damage` is
//! 1 − (intact weight)/(weight intact at t = 0), volume-weighted with the factors of
//! SPEC §1.1, exactly as `solver::damage` computes it (SPEC §1.4).
//!
//! What this gives, unlike a painted field: a clean crack between two rows of points damages
//! both rows to ≈ 0.447 (m = 6) and the next rows to ≈ 0.34, so the crack is a band two points
//! wide just above the 0.4 threshold. Pre-broken bonds add noise, since the crossing and the
//! other bonds of a point are pre-broken independently: σ ≈ p(1 − p)/(1 − M)·
//! √(M(1 − M)(1/C + 1/(N − C))) ≈ 0.024 at M = 20 % (p = 0.447, C ≈ 50 of N ≈ 112 bonds cross).
//! A crack that has opened little (`Damage::opening`) leaves long shallow bonds intact and
//! lowers the band towards the threshold, as in a quasi-static beam run (≈ 0.43).
#![allow(dead_code)]

use pdstudy::common::Field2D;
use pdstudy::model::{BondRules, BondState, HeterogeneitySeed, Horizon, Lattice, Segment};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};

/// A lattice with its horizon: which points exist and which bonds they have.
pub struct Specimen {
    pub lattice: Lattice,
    pub horizon: Horizon,
    /// Notch segments whose crossing bonds are cut at t = 0 (the plate's notch).
    pub cuts: Vec<Segment>,
}

impl Specimen {
    /// The paper's plate (SPEC §2): 400 × 200 points, Δx = 0.25 mm, m = 6, notch from the left
    /// edge along mid-height to the centre (0.05, 0.025), cut like the scene cuts it.
    pub fn plate() -> Specimen {
        let dx = 0.25e-3;
        let lattice = Lattice::new(400, 200, dx, 6).expect("plate lattice");
        Specimen {
            lattice,
            horizon: Horizon::new(6.0, dx).expect("m = 6"),
            cuts: vec![Segment {
                a: (-dx, 0.025),
                b: (0.05, 0.025),
            }],
        }
    }

    /// The paper's beam (SPEC §2): 600 × 100 points, Δx = 1 mm, m = 6, the 4 mm × 40 mm slot at
    /// mid-span removed (160 points), as the scene removes it.
    pub fn beam() -> Specimen {
        let dx = 1e-3;
        let mut lattice = Lattice::new(600, 100, dx, 6).expect("beam lattice");
        let eps = 1e-9 * dx;
        lattice.delete_where(|x, y| (x - 0.3).abs() < 0.002 - eps && y < 0.04 - eps);
        Specimen {
            lattice,
            horizon: Horizon::new(6.0, dx).expect("m = 6"),
            cuts: Vec::new(),
        }
    }

    /// Δx (m).
    pub fn dx(&self) -> f64 {
        self.lattice.dx
    }

    /// δ (m).
    pub fn delta(&self) -> f64 {
        self.horizon.delta
    }
}

/// Extra bonds broken near the crack: each intact bond whose midpoint lies within `width` (m)
/// of a crack polyline breaks with probability `probability`.
#[derive(Debug, Clone, Copy)]
pub struct Diffuse {
    pub probability: f64,
    pub width: f64,
}

/// What to break.
#[derive(Debug, Clone)]
pub struct Damage {
    /// Crack polylines (m).
    pub cracks: Vec<Vec<(f64, f64)>>,
    /// M: fraction of bonds pre-broken at t = 0.
    pub heterogeneity: f64,
    /// Seed index of the heterogeneity draws (base seed 2024, the paper-beam study's).
    pub seed: u64,
    /// Optional diffuse damage near the crack (its draws use `seed` too).
    pub diffuse: Option<Diffuse>,
    /// Crack opening over critical stretch, W = w/s0 (m); None = wide open. A bond of length ξ
    /// crossing the crack at angle θ is stretched by the opening w (normal to the crack) by
    /// about w·|sin θ|/ξ and breaks when that reaches s0, i.e. when W·|sin θ| ≥ ξ: long bonds
    /// crossing at shallow angles still bridge a crack that has opened little (near its tip, or
    /// in a quasi-static run stopped soon after the peak), so the band's damage is below the
    /// wide-open 0.447.
    pub opening: Option<f64>,
}

impl Damage {
    /// One crack polyline at heterogeneity `m`, seed index `seed`, no diffuse damage.
    pub fn crack(path: Vec<(f64, f64)>, m: f64, seed: u64) -> Damage {
        Damage {
            cracks: vec![path],
            heterogeneity: m,
            seed,
            diffuse: None,
            opening: None,
        }
    }
}

fn cross(o: (f64, f64), p: (f64, f64), q: (f64, f64)) -> f64 {
    (p.0 - o.0) * (q.1 - o.1) - (p.1 - o.1) * (q.0 - o.0)
}

/// Whether bond c–d crosses segment a–b, with the notch rule of `model::notch`: c and d
/// strictly on opposite sides of ab, crossing point in [a, b) (so consecutive segments of a
/// polyline never both cut one bond through their shared vertex).
fn crosses(a: (f64, f64), b: (f64, f64), c: (f64, f64), d: (f64, f64)) -> bool {
    let d1 = cross(a, b, c);
    let d2 = cross(a, b, d);
    if !((d1 < 0.0 && d2 > 0.0) || (d1 > 0.0 && d2 < 0.0)) {
        return false;
    }
    let e1 = cross(c, d, a);
    let e2 = cross(c, d, b);
    e1 == 0.0 || (e1 < 0.0 && e2 > 0.0) || (e1 > 0.0 && e2 < 0.0)
}

/// Distance from p to segment a–b.
pub fn seg_dist(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (vx, vy) = (b.0 - a.0, b.1 - a.1);
    let l2 = vx * vx + vy * vy;
    let t = if l2 > 0.0 {
        (((p.0 - a.0) * vx + (p.1 - a.1) * vy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p.0 - a.0 - t * vx).hypot(p.1 - a.1 - t * vy)
}

/// The `load_damage` field of `specimen` after `damage` (see the module documentation).
pub fn load_damage(specimen: &Specimen, damage: &Damage) -> Field2D {
    let lat = &specimen.lattice;
    let hz = &specimen.horizon;
    let (nx, ny, dx) = (lat.nx, lat.ny, lat.dx);
    let rules = BondRules {
        heterogeneity: damage.heterogeneity,
        seed: HeterogeneitySeed {
            base_seed: 2024,
            seed_index: damage.seed,
        },
        no_fail: Vec::new(),
        cuts: specimen.cuts.clone(),
        ..BondRules::homogeneous()
    };
    let segments: Vec<((f64, f64), (f64, f64))> = damage
        .cracks
        .iter()
        .flat_map(|p| p.windows(2).map(|w| (w[0], w[1])))
        .collect();
    // Bounding box of the crack grown by δ plus the diffuse width: only bonds with an end in
    // it can be broken by the crack.
    let reach = hz.delta + damage.diffuse.map_or(0.0, |d| d.width) + dx;
    let (mut x_lo, mut x_hi, mut y_lo, mut y_hi) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(a, b) in &segments {
        x_lo = x_lo.min(a.0.min(b.0) - reach);
        x_hi = x_hi.max(a.0.max(b.0) + reach);
        y_lo = y_lo.min(a.1.min(b.1) - reach);
        y_hi = y_hi.max(a.1.max(b.1) + reach);
    }
    let mut diffuse_rng = ChaCha8Rng::seed_from_u64(0xD1FF_05E0 ^ damage.seed);
    let mut initial = vec![0.0f64; nx * ny];
    let mut intact = vec![0.0f64; nx * ny];
    rules
        .assign(lat, hz, |k, i, j, state| {
            if state == BondState::Broken {
                return;
            }
            let o = hz.half[k];
            let (qi, qj) = ((i as i64 + o.a as i64) as usize, j + o.b as usize);
            let w = o.volume_factor;
            let (p, q) = (j * nx + i, qj * nx + qi);
            initial[p] += w;
            initial[q] += w;
            let c = lat.position(i, j);
            let d = lat.position(qi, qj);
            let near = c.0.max(d.0) >= x_lo
                && c.0.min(d.0) <= x_hi
                && c.1.max(d.1) >= y_lo
                && c.1.min(d.1) <= y_hi;
            let opens = |a: (f64, f64), b: (f64, f64)| {
                damage.opening.is_none_or(|w| {
                    let (sx, sy) = (b.0 - a.0, b.1 - a.1);
                    let (bx, by) = (d.0 - c.0, d.1 - c.1);
                    // |ξ| |sin θ| = |s × ξ| / |s|; breaks when W |sin θ| ≥ |ξ|.
                    let normal = (sx * by - sy * bx).abs() / sx.hypot(sy);
                    w * normal >= bx.hypot(by).powi(2)
                })
            };
            let mut broken = near
                && segments
                    .iter()
                    .any(|&(a, b)| crosses(a, b, c, d) && opens(a, b));
            if near
                && !broken
                && let Some(df) = damage.diffuse
            {
                let mid = (0.5 * (c.0 + d.0), 0.5 * (c.1 + d.1));
                if segments
                    .iter()
                    .any(|&(a, b)| seg_dist(mid, a, b) <= df.width)
                {
                    let u = (diffuse_rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
                    broken = u < df.probability;
                }
            }
            if !broken {
                intact[p] += w;
                intact[q] += w;
            }
        })
        .expect("the independent-bonds model never fails");
    let mut field = Field2D::zeros(nx, ny, dx, lat.x0, lat.y0);
    field.present = vec![false; nx * ny];
    for j in 0..ny {
        for i in 0..nx {
            let c = j * nx + i;
            if !lat.is_present(lat.index(i, j)) {
                continue;
            }
            field.present[c] = true;
            field.values[c] = if initial[c] > 0.0 {
                1.0 - intact[c] / initial[c]
            } else {
                0.0
            };
        }
    }
    field
}

/// Point at distance `len` from `from` along `dir` rotated by `deg` towards `side`.
pub fn along(
    from: (f64, f64),
    dir: (f64, f64),
    side: (f64, f64),
    deg: f64,
    len: f64,
) -> (f64, f64) {
    let (c, s) = (deg.to_radians().cos(), deg.to_radians().sin());
    (
        from.0 + len * (c * dir.0 + s * side.0),
        from.1 + len * (c * dir.1 + s * side.1),
    )
}
