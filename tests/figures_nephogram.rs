//! Nephograms of fields shaped like PD output, measured on their pixels: the crack stays
//! visible when the image is coarser than the lattice, a crop window shows the requested
//! region, an outline marks the notch in its own colour, and a panel grid (the paper's
//! multi-panel figures) carries one colour bar per row.
//!
//! Synthetic fields as PD writes them (SPEC §1.4–1.5): `damage` starts at about M with
//! pre-broken noise (the intact fraction of a point varies by √(M(1−M)/n_family), n ≈ 112
//! bonds at m = 6), and a crack is a band two points wide at damage ≈ 0.45 (each point of
//! the band loses the bonds that cross the crack, about half its family).
//!
//! Set `PDSTUDY_FIGURE_DIR` to keep the files.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use pdstudy::figures::{
    ColorMap, Field2D, FigureError, NephogramOptions, OUTLINE_COLOR, Outline, Panel, PanelGrid,
    PanelRow, Window, nephogram, panel_grid,
};

struct OutDir {
    path: PathBuf,
    keep: bool,
}

impl OutDir {
    fn new(test: &str) -> Self {
        let (path, keep) = match std::env::var_os("PDSTUDY_FIGURE_DIR") {
            Some(d) => (PathBuf::from(d), true),
            None => (
                std::env::temp_dir().join(format!("pdstudy-neph-{}-{test}", std::process::id())),
                false,
            ),
        };
        std::fs::create_dir_all(&path).expect("create test dir");
        OutDir { path, keep }
    }
    fn join(&self, name: &str) -> PathBuf {
        self.path.join(name)
    }
}

impl Drop for OutDir {
    fn drop(&mut self) {
        if !self.keep {
            let _ = std::fs::remove_dir_all(&self.path);
        }
    }
}

/// Deterministic standard-normal-ish noise: the sum of 4 uniforms, centred and scaled.
struct Noise(u64);

impl Noise {
    fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        ((0..4).map(|_| self.uniform()).sum::<f64>() - 2.0) * 3f64.sqrt()
    }
}

/// A straight crack segment from a to b (m).
type Segment = ((f64, f64), (f64, f64));

/// Distance from (x, y) to segment ab.
fn dist((x, y): (f64, f64), (a, b): Segment) -> f64 {
    let (vx, vy) = (b.0 - a.0, b.1 - a.1);
    let t = (((x - a.0) * vx + (y - a.1) * vy) / (vx * vx + vy * vy)).clamp(0.0, 1.0);
    ((x - a.0 - t * vx).powi(2) + (y - a.1 - t * vy).powi(2)).sqrt()
}

/// A damage field of nx × ny points of spacing dx: M plus pre-broken noise, and 0.45 on the
/// points within one spacing of a crack segment (a band two points wide).
fn damage_field(nx: usize, ny: usize, dx: f64, m: f64, cracks: &[Segment], seed: u64) -> Field2D {
    let sd = (m * (1.0 - m) / 112.0).sqrt();
    let mut noise = Noise(seed);
    let mut values = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let p = ((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
            let base = (m + sd * noise.normal()).clamp(0.0, 1.0);
            let on_crack = cracks.iter().any(|&s| dist(p, s) < dx);
            values.push(if on_crack { 0.45 + base } else { base });
        }
    }
    Field2D::new(nx, ny, dx, 0.5 * dx, 0.5 * dx, values)
}

/// The plate (100 mm × 50 mm, Δx = 0.25 mm, M = 5 %): the cut notch to the centre (its
/// points lose the bonds across the cut, like a crack) and a crack branching at x = 68 mm.
fn plate_damage() -> Field2D {
    let segs = [
        ((0.0, 0.025), (0.05, 0.025)),
        ((0.05, 0.025), (0.068, 0.025)),
        ((0.068, 0.025), (0.1, 0.037)),
        ((0.068, 0.025), (0.1, 0.012)),
    ];
    damage_field(400, 200, 2.5e-4, 0.05, &segs, 11)
}

/// The beam (600 mm × 100 mm, Δx = 1 mm, M = 2.5 %) with its notch slot (x 298–302 mm,
/// y < 40 mm: no points) and a crack from the slot's top, `len` long, deflected by 3°.
fn beam_damage(len: f64) -> Field2D {
    let a = 3f64.to_radians();
    let tip = (0.3 + len * a.sin(), 0.04 + len * a.cos());
    let mut f = damage_field(600, 100, 1e-3, 0.025, &[((0.3, 0.04), tip)], 5);
    f.present = (0..600 * 100)
        .map(|k| !((298..302).contains(&(k % 600)) && k / 600 < 40))
        .collect();
    f
}

/// The beam's horizontal displacement: bending plus the opening of the crack.
fn beam_ux(len: f64) -> Field2D {
    let dx = 1e-3;
    let mut values = Vec::with_capacity(60_000);
    for j in 0..100 {
        for i in 0..600 {
            let (x, y) = ((i as f64 + 0.5) * dx - 0.3, (j as f64 + 0.5) * dx);
            let bending = -2e-5 * x / 0.3 * (y - 0.05) / 0.05;
            let open = (0.04 + len - y).max(0.0) / 0.1;
            values.push(bending + 1.5e-5 * x.signum() * (-(x.abs() / 0.01)).exp() * open);
        }
    }
    let mut f = Field2D::new(600, 100, dx, 0.5 * dx, 0.5 * dx, values);
    f.present = beam_damage(0.0).present;
    f
}

/// The texts of an SVG file (plotters writes each on its own line inside `<text>`).
fn svg_texts(path: &Path) -> Vec<String> {
    let s = std::fs::read_to_string(path).unwrap_or_default();
    s.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = t.split_once('>')?.1;
            Some(body.split_once("</text>")?.0.trim().to_string())
        })
        .collect()
}

fn decode(path: &Path) -> image::RgbImage {
    image::open(path).expect("decode png").to_rgb8()
}

/// Inverse of the turbo map: the value whose colour in the renderer's 1024-entry table is
/// `c` (the map is drawn with exactly those colours); `None` for text, frame, background
/// and outline colours.
fn turbo_value(c: [u8; 3]) -> Option<f64> {
    static TABLE: OnceLock<HashMap<[u8; 3], f64>> = OnceLock::new();
    let table = TABLE.get_or_init(|| {
        let mut m = HashMap::new();
        for k in (0..1024).rev() {
            let t = k as f64 / 1023.0;
            m.insert(ColorMap::Turbo.rgb(t), t);
        }
        m
    });
    table.get(&c).copied()
}

/// Plot frame rows (top, bottom) and the first two frame columns (left, right): black runs
/// longer than a third of the image in the plot's rows and columns.
fn plot_frame(img: &image::RgbImage) -> (u32, u32, u32, u32) {
    let (w, h) = img.dimensions();
    let black = |x: u32, y: u32| img.get_pixel(x, y).0 == [0, 0, 0];
    let long = |n: u32, f: &dyn Fn(u32) -> bool, min: u32| {
        let mut cur = 0;
        (0..n).any(|i| {
            cur = if f(i) { cur + 1 } else { 0 };
            cur > min
        })
    };
    let rows: Vec<u32> = (0..h)
        .filter(|&y| long(w, &|x| black(x, y), w / 3))
        .collect();
    // The plot's top and bottom edges: the first row, and the first one after a gap (a
    // colour bar under the plot has long frame rows of its own further down).
    let y0 = rows[0];
    let y1 = rows
        .iter()
        .copied()
        .find(|&y| y > y0 + 2)
        .unwrap_or(rows[rows.len() - 1]);
    let cols: Vec<u32> = (0..w)
        .filter(|&x| long(y1 - y0 + 1, &|y| black(x, y0 + y), (y1 - y0) * 9 / 10))
        .collect();
    // The plot's left and right edges: the first column, and the first one after a gap.
    let right = cols
        .windows(2)
        .find(|p| p[1] > p[0] + 2)
        .map(|p| p[1])
        .unwrap_or(cols[cols.len() - 1]);
    (cols[0], y0, right, y1)
}

#[test]
fn crack_stays_visible_when_downsampled() -> Result<(), FigureError> {
    let dir = OutDir::new("visible");
    let f = plate_damage();
    // 500 px wide: the plot is narrower than the 400 cells, several cells per pixel.
    let mut opts = NephogramOptions::damage("plate, M = 5 %, σ = 3 MPa, seed 0");
    opts.subtitle = "t = 41.3 µs".into();
    opts.width_px = 500;
    let path = dir.join("plate_small.png");
    nephogram(&f, &opts, &path)?;
    let img = decode(&path);
    let (x0, y0, x1, y1) = plot_frame(&img);
    assert!(x1 - x0 < 400, "plot {} px wide: downsampled", x1 - x0);
    let px = |x: f64| x0 as f64 + x / 0.1 * (x1 - x0) as f64;
    let py = |y: f64| y1 as f64 - y / 0.05 * (y1 - y0) as f64;
    // Along the unbranched crack (x 52..66 mm), every pixel column holds the crack's colour
    // (damage ≥ 0.35: 0.45 minus four noise s.d. of 0.02) within 2 px of y = 25 mm; 10 mm
    // away from it no pixel reaches 0.2 (M + 7 s.d.).
    let yc = py(0.025).round() as u32;
    let yf = py(0.015).round() as u32;
    for x in px(0.052).round() as u32..=px(0.066).round() as u32 {
        let on = (yc - 2..=yc + 2).filter_map(|y| turbo_value(img.get_pixel(x, y).0));
        let top = on.fold(0.0f64, f64::max);
        assert!(top >= 0.35, "column {x}: crack colour {top:.2} < 0.35");
        let off = turbo_value(img.get_pixel(x, yf).0).unwrap_or(1.0);
        assert!(off < 0.2, "column {x}, 10 mm off the crack: {off:.2}");
    }
    let svg = dir.join("plate_small.svg");
    nephogram(&f, &opts, &svg)?;
    let text = std::fs::read_to_string(&svg).unwrap_or_default();
    assert!(text.contains("plate, M = 5 %, σ = 3 MPa, seed 0") && text.contains("t = 41.3 µs"));
    assert!(text.contains("damage φ"), "the colour bar is labelled");
    Ok(())
}

#[test]
fn crop_shows_the_requested_region() -> Result<(), FigureError> {
    let dir = OutDir::new("crop");
    // A damage step at x = 30 mm on a 100 mm × 50 mm lattice of 1 mm: 0.45 right of it.
    let f = damage_field(100, 50, 1e-3, 0.0, &[], 1);
    let mut f = f;
    for j in 0..50 {
        for i in 30..100 {
            f.values[j * 100 + i] = 0.45;
        }
    }
    // Crop x 20..40 mm, y 10..30 mm: a square plot with the step in its middle.
    let opts = NephogramOptions::damage("crop").cropped((0.02, 0.04), (0.01, 0.03));
    let path = dir.join("crop.png");
    nephogram(&f, &opts, &path)?;
    let img = decode(&path);
    let (x0, y0, x1, y1) = plot_frame(&img);
    let (w, h) = ((x1 - x0) as f64, (y1 - y0) as f64);
    assert!(
        (w - h).abs() <= 2.0,
        "20 mm × 20 mm window: plot {w} × {h} px"
    );
    let row = (y0 + y1) / 2;
    let high: Vec<u32> = (x0 + 1..x1)
        .filter(|&x| turbo_value(img.get_pixel(x, row).0).is_some_and(|t| t > 0.3))
        .collect();
    // The step at (30 − 20)/(40 − 20) = 1/2 of the width, to 2 px (pixel rounding of the
    // cell edges).
    let edge = high.first().copied().unwrap_or(x1) as f64;
    assert!(
        (edge - (x0 as f64 + 0.5 * w)).abs() <= 2.0,
        "step at {edge} px, expected {:.1}",
        x0 as f64 + 0.5 * w
    );
    assert_eq!(high.len() as f64, (x1 - 1 - edge as u32 + 1) as f64);
    // The axes span the window: a tick at 40 mm, none at 60 or 100 mm (the whole plate's).
    let svg = dir.join("crop.svg");
    nephogram(&f, &opts, &svg)?;
    let texts = svg_texts(&svg);
    assert!(texts.iter().any(|t| t == "40"), "tick 40: {texts:?}");
    assert!(!texts.iter().any(|t| t == "60" || t == "100"), "{texts:?}");
    // A window outside the lattice, or empty, is an error.
    for w in [
        Window {
            x: (0.2, 0.3),
            y: (0.0, 0.01),
        },
        Window {
            x: (0.03, 0.02),
            y: (0.0, 0.01),
        },
        Window {
            x: (f64::NAN, 0.02),
            y: (0.0, 0.01),
        },
    ] {
        let o = NephogramOptions {
            crop: Some(w),
            ..opts.clone()
        };
        assert!(matches!(
            nephogram(&f, &o, &path),
            Err(FigureError::InvalidOptions(_))
        ));
    }
    Ok(())
}

#[test]
fn outline_marks_the_notch_in_its_own_colour() -> Result<(), FigureError> {
    let dir = OutDir::new("outline");
    let f = beam_damage(0.02);
    // The ligament region: x 270..330 mm, y 0..60 mm; the slot outlined.
    let opts = NephogramOptions::damage("beam, M = 2.5 %, seed 0")
        .cropped((0.27, 0.33), (0.0, 0.06))
        .outlined(Outline::rect(0.298, 0.0, 0.302, 0.04));
    let path = dir.join("notch.png");
    nephogram(&f, &opts, &path)?;
    let img = decode(&path);
    let (x0, y0, x1, y1) = plot_frame(&img);
    let px = |x: f64| x0 as f64 + (x - 0.27) / 0.06 * (x1 - x0) as f64;
    let py = |y: f64| y1 as f64 - y / 0.06 * (y1 - y0) as f64;
    // No colour map contains the outline colour: its pixels are the outline's.
    let mut bb = (u32::MAX, u32::MAX, 0, 0);
    for (x, y, p) in img.enumerate_pixels() {
        if p.0 == OUTLINE_COLOR {
            bb = (bb.0.min(x), bb.1.min(y), bb.2.max(x), bb.3.max(y));
        }
    }
    // Its box is the slot's, to 2 px (rounding plus the 2 px stroke); the bottom edge lies
    // on the plot's bottom edge (y = 0).
    let want = (px(0.298), py(0.04), px(0.302), py(0.0));
    for (got, want, what) in [
        (bb.0, want.0, "left"),
        (bb.1, want.1, "top"),
        (bb.2, want.2, "right"),
        (bb.3, want.3, "bottom"),
    ] {
        assert!(
            (got as f64 - want).abs() <= 2.0,
            "{what} edge of the outline at {got} px, slot at {want:.1} px"
        );
    }
    // At the notch's left edge, half-way up, the outline colour; inside the slot the
    // background of absent points; the crack above the slot in the crack's colour.
    let (ex, ey) = (px(0.298).round() as u32, py(0.02).round() as u32);
    assert!(
        (ex - 1..=ex + 1).any(|x| img.get_pixel(x, ey).0 == OUTLINE_COLOR),
        "outline colour at the notch edge"
    );
    let centre = img.get_pixel(px(0.3).round() as u32, ey).0;
    assert_eq!(centre, [255, 255, 255], "the slot has no points");
    let (cx, cy) = (px(0.3005).round() as u32, py(0.05).round() as u32);
    let crack = (cx - 2..=cx + 2)
        .filter_map(|x| turbo_value(img.get_pixel(x, cy).0))
        .fold(0.0f64, f64::max);
    assert!(crack >= 0.35, "crack above the notch: {crack:.2}");
    Ok(())
}

#[test]
fn panel_grid_has_one_colour_bar_per_row() -> Result<(), FigureError> {
    let dir = OutDir::new("grid");
    // Fig 9 of the paper in shape: damage (top) and uₓ (bottom) at three stages.
    let stages = [(0.01, "50"), (0.03, "120"), (0.055, "200")];
    let crop = Window {
        x: (0.25, 0.35),
        y: (0.0, 0.1),
    };
    let notch = Outline::rect(0.298, 0.0, 0.302, 0.04);
    let panel = |f: Field2D, k: usize, t: &str| Panel {
        field: f,
        label: format!("({}) increment {t}", ['a', 'b', 'c', 'd', 'e', 'f'][k]),
        crop: Some(crop),
        outlines: vec![notch.clone()],
    };
    let damage = stages
        .iter()
        .enumerate()
        .map(|(k, &(len, t))| panel(beam_damage(len), k, t))
        .collect();
    let ux = stages
        .iter()
        .enumerate()
        .map(|(k, &(len, t))| panel(beam_ux(len), k + 3, t))
        .collect();
    let mut grid = PanelGrid::new(
        "three-point bending, M = 2.5 %, seed 0: damage and horizontal displacement",
        vec![
            PanelRow::damage(damage),
            PanelRow::displacement(ux, "uₓ (m)"),
        ],
    );
    grid.subtitle = "ligament region x 250–350 mm; notch outlined in magenta".into();
    let path = dir.join("fig9.png");
    panel_grid(&grid, &path)?;
    let img = decode(&path);
    assert_eq!(img.width(), grid.width_px);
    // The bar column: the first with damage colours above 0.9 (the panels reach 0.5).
    let half = img.height() / 2;
    let bar_x = (0..img.width())
        .find(|&x| (0..half).any(|y| turbo_value(img.get_pixel(x, y).0).is_some_and(|t| t > 0.9)))
        .unwrap_or(0);
    assert!(bar_x > img.width() * 3 / 4, "bar column at {bar_x} px");
    // The damage row: the crack's colour in each of the three panels (thirds of the width
    // left of the bar), the outline in each.
    let third = bar_x / 3;
    for k in 0..3 {
        let xs = k * third + 10..(k + 1) * third;
        let crack = xs.clone().any(|x| {
            (0..half).any(|y| turbo_value(img.get_pixel(x, y).0).is_some_and(|t| t > 0.4))
        });
        let outline = xs
            .clone()
            .any(|x| (0..half).any(|y| img.get_pixel(x, y).0 == OUTLINE_COLOR));
        assert!(
            crack && outline,
            "panel {k}: crack {crack}, outline {outline}"
        );
    }
    // One colour bar per row in that column: cool–warm's blue end only in the bottom half.
    let blue = ColorMap::CoolWarm.rgb(0.02);
    let near = |p: [u8; 3]| (0..3).all(|i| p[i].abs_diff(blue[i]) <= 3);
    let has_blue = |ys: std::ops::Range<u32>| {
        (bar_x..img.width()).any(|x| ys.clone().any(|y| near(img.get_pixel(x, y).0)))
    };
    assert!(has_blue(half..img.height()), "uₓ bar in the bottom row");
    assert!(!has_blue(0..half), "no uₓ colours in the damage row's bar");
    let svg = dir.join("fig9.svg");
    panel_grid(&grid, &svg)?;
    let text = std::fs::read_to_string(&svg).unwrap_or_default();
    for want in [
        "(a) increment 50",
        "(f) increment 200",
        "damage φ (-)",
        "uₓ (m)",
        "notch outlined",
    ] {
        assert!(text.contains(want), "{want:?} missing");
    }
    // Errors, not panics.
    assert!(panel_grid(&PanelGrid::new("empty", vec![]), &path).is_err());
    let mut bad = grid.clone();
    bad.rows[0].panels[0].crop = Some(Window {
        x: (1.0, 2.0),
        y: (0.0, 0.1),
    });
    assert!(panel_grid(&bad, &path).is_err());
    Ok(())
}

#[test]
fn plate_notch_outline_stops_where_the_crack_begins() -> Result<(), FigureError> {
    let dir = OutDir::new("plate-notch");
    // The plate's notch is a cut (bonds across y = 25 mm removed for x < 50 mm): its band
    // looks like the crack's. The outline along the cut tells them apart.
    let f = plate_damage();
    let opts = NephogramOptions::damage("plate, M = 5 %, σ = 3 MPa, seed 0: damage φ")
        .cropped((0.03, 0.1), (0.005, 0.045))
        .outlined(Outline::polyline(vec![(0.0, 0.025), (0.05, 0.025)]));
    let opts = NephogramOptions {
        subtitle: "t = 41.3 µs; notch (cut) in magenta".into(),
        ..opts
    };
    let path = dir.join("plate_notch.png");
    nephogram(&f, &opts, &path)?;
    let img = decode(&path);
    let (x0, y0, x1, y1) = plot_frame(&img);
    let px = |x: f64| x0 as f64 + (x - 0.03) / 0.07 * (x1 - x0) as f64;
    let py = |y: f64| y1 as f64 - (y - 0.005) / 0.04 * (y1 - y0) as f64;
    let magenta: Vec<(u32, u32)> = img
        .enumerate_pixels()
        .filter(|(_, _, p)| p.0 == OUTLINE_COLOR)
        .map(|(x, y, _)| (x, y))
        .collect();
    let (lo, hi) = magenta
        .iter()
        .fold((u32::MAX, 0), |(a, b), &(x, _)| (a.min(x), b.max(x)));
    // From the window's left edge (the cut continues outside it, clipped) to x = 50 mm.
    assert!(
        lo.abs_diff(x0) <= 2,
        "outline starts at {lo}, window at {x0}"
    );
    assert!(
        (hi as f64 - px(0.05)).abs() <= 2.0,
        "outline ends at {hi} px, the notch tip at {:.1} px",
        px(0.05)
    );
    let yc = py(0.025);
    assert!(magenta.iter().all(|&(_, y)| (y as f64 - yc).abs() <= 2.0));
    Ok(())
}
