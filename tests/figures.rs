//! Tests of the figure module: PNG/SVG nephograms, sequences, VTK files. The nephograms of
//! realistic crack fields (crop, outlines, panel grids) are in `figures_nephogram.rs`.

use std::path::{Path, PathBuf};

use pdstudy::figures::{
    BACKGROUND_COLOR, ColorMap, Field2D, FigureError, NAN_COLOR, NephogramOptions, ValueRange,
    VtkFields, VtkLayout, nephogram, sequence, write_vtk,
};

/// A fresh directory for this test's files (unique per process and test), removed when
/// dropped unless `PDSTUDY_FIGURE_DIR` names a directory to keep the files in.
struct OutDir {
    path: PathBuf,
    keep: bool,
}

impl OutDir {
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

fn out_dir(test: &str) -> OutDir {
    let (path, keep) = match std::env::var_os("PDSTUDY_FIGURE_DIR") {
        Some(d) => (PathBuf::from(d), true),
        None => (
            std::env::temp_dir().join(format!("pdstudy-figures-{}-{}", std::process::id(), test)),
            false,
        ),
    };
    std::fs::create_dir_all(&path).expect("create test dir");
    OutDir { path, keep }
}

fn field(nx: usize, ny: usize, dx: f64, mut f: impl FnMut(usize, usize) -> f64) -> Field2D {
    let mut values = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            values.push(f(i, j));
        }
    }
    Field2D::new(nx, ny, dx, 0.5 * dx, 0.5 * dx, values)
}

/// Whether `dir` holds no temporary file of the atomic writer (`.<name>.<pid>.<n>.tmp`).
fn no_temporaries(dir: &Path) -> bool {
    std::fs::read_dir(dir)
        .map(|d| {
            d.flatten()
                .all(|e| !e.file_name().to_string_lossy().ends_with(".tmp"))
        })
        .unwrap_or(false)
}

/// Width and height from the PNG signature and IHDR chunk.
fn png_size(path: &Path) -> (u32, u32) {
    let b = std::fs::read(path).expect("read png");
    assert!(b.len() > 33, "png too short");
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&b[12..16], b"IHDR");
    let w = u32::from_be_bytes([b[16], b[17], b[18], b[19]]);
    let h = u32::from_be_bytes([b[20], b[21], b[22], b[23]]);
    (w, h)
}

fn decode(path: &Path) -> image::RgbImage {
    image::open(path).expect("decode png").to_rgb8()
}

/// Pixels exactly of colour `c`: count, bounding box (x0, y0, x1, y1), mean (x, y).
fn find(img: &image::RgbImage, c: [u8; 3]) -> (usize, (u32, u32, u32, u32), (f64, f64)) {
    let (mut n, mut bb, mut sx, mut sy) = (0usize, (u32::MAX, u32::MAX, 0, 0), 0.0, 0.0);
    for (x, y, p) in img.enumerate_pixels() {
        if p.0 == c {
            n += 1;
            bb = (bb.0.min(x), bb.1.min(y), bb.2.max(x), bb.3.max(y));
            sx += x as f64;
            sy += y as f64;
        }
    }
    let m = n.max(1) as f64;
    (n, bb, (sx / m, sy / m))
}

#[test]
fn png_left_right_halves_match_colormap() {
    let dir = out_dir("halves");
    let path = dir.join("halves.png");
    let f = field(40, 20, 1e-3, |i, _| if i < 20 { 0.0 } else { 1.0 });
    let opts = NephogramOptions::damage("halves test").at_time(10, 1e-6);
    nephogram(&f, &opts, &path).expect("render");
    assert!(no_temporaries(&dir.path), "temporary file left behind");
    let (w, h) = png_size(&path);
    assert_eq!(w, opts.width_px);
    assert!(h > 100 && h < w, "height {h}");
    let img = decode(&path);
    assert_eq!(img.dimensions(), (w, h));
    let c0 = ColorMap::Turbo.rgb(0.0);
    let c1 = ColorMap::Turbo.rgb(1.0);
    let (n0, bb0, m0) = find(&img, c0);
    let (n1, bb1, m1) = find(&img, c1);
    // The plot is ~ 2:1, so each half is a large square-ish block.
    assert!(n0 > 50_000 && n1 > 50_000, "{n0} {n1}");
    assert!(m0.0 < m1.0, "value 0 must be left of value 1");
    // Known locations: along the plot's middle row, a run of colour(0) followed directly
    // by an equally long run of colour(1); their middles are the halves' centres.
    let y = m0.1.round() as u32;
    let row: Vec<[u8; 3]> = (0..w).map(|x| img.get_pixel(x, y).0).collect();
    let a = row.iter().position(|&p| p == c0).expect("colour 0 in row");
    let b = a + row[a..].iter().take_while(|&&p| p == c0).count();
    let c = b + row[b..].iter().take_while(|&&p| p == c1).count();
    assert!((b - a).abs_diff(c - b) <= 2, "halves {a}..{b}..{c}");
    assert!(b - a > 200, "half width {}", b - a);
    assert_eq!(img.get_pixel(((a + b) / 2) as u32, y).0, c0);
    assert_eq!(img.get_pixel(((b + c) / 2) as u32, y).0, c1);
    // Both halves share the plot's rows: the columns through their centres hold their
    // colour over the same rows (the colour bar, under the plot, is off these columns' runs).
    let rows_of = |x: u32, c: [u8; 3]| -> (u32, u32) {
        let ys: Vec<u32> = (0..h).filter(|&y| img.get_pixel(x, y).0 == c).collect();
        let y = m0.1.round() as u32;
        let top = (0..=y)
            .rev()
            .take_while(|yy| ys.contains(yy))
            .last()
            .unwrap_or(y);
        let bottom = (y..h).take_while(|yy| ys.contains(yy)).last().unwrap_or(y);
        (top, bottom)
    };
    let (t0, b0) = rows_of(((a + b) / 2) as u32, c0);
    let (t1, b1) = rows_of(((b + c) / 2) as u32, c1);
    assert!(
        t0.abs_diff(t1) <= 1 && b0.abs_diff(b1) <= 1,
        "{t0}..{b0} vs {t1}..{b1}"
    );
    let _ = (bb0, bb1);
}

#[test]
fn y_increases_upwards() {
    let dir = out_dir("updown");
    let path = dir.join("updown.png");
    let f = field(50, 50, 1e-3, |_, j| if j < 25 { 0.0 } else { 1.0 });
    let mut opts = NephogramOptions::damage("");
    opts.colormap = ColorMap::Viridis;
    nephogram(&f, &opts, &path).expect("render");
    let img = decode(&path);
    let (n0, _, m0) = find(&img, ColorMap::Viridis.rgb(0.0));
    let (n1, _, m1) = find(&img, ColorMap::Viridis.rgb(1.0));
    assert!(n0 > 10_000 && n1 > 10_000);
    assert!(m1.1 < m0.1, "j large (top) must be drawn above j small");
}

#[test]
fn absent_cells_are_background_and_nan_is_grey() {
    let dir = out_dir("absent");
    let path = dir.join("absent.png");
    let mut f = field(60, 30, 1e-3, |i, _| if i < 30 { 0.5 } else { 1.0 });
    f.present = (0..60 * 30).map(|k| k % 60 < 30).collect();
    f.values[5] = f64::NAN;
    f.values[6] = f64::INFINITY;
    let opts = NephogramOptions::damage("absent");
    nephogram(&f, &opts, &path).expect("render");
    let img = decode(&path);
    let (n_top, _, _) = find(&img, ColorMap::Turbo.rgb(1.0));
    assert!(n_top < 2_000, "absent half drawn in colour: {n_top}");
    let (n_grey, _, _) = find(&img, NAN_COLOR);
    assert!(n_grey > 0, "non-finite cells must be grey");
    let (n_white, _, _) = find(&img, BACKGROUND_COLOR);
    assert!(n_white > 100_000);
}

#[test]
fn nan_empty_and_tiny_fields_do_not_panic() {
    let dir = out_dir("degenerate");
    let all_nan = field(30, 10, 1e-3, |_, _| f64::NAN);
    for range in [
        ValueRange::Auto,
        ValueRange::SymmetricAuto,
        ValueRange::Fixed { min: 0.0, max: 1.0 },
    ] {
        let opts = NephogramOptions {
            range,
            ..NephogramOptions::default()
        };
        nephogram(&all_nan, &opts, &dir.join("nan.png")).expect("all-NaN field renders");
    }
    let mixed = field(30, 10, 1e-3, |i, j| {
        if (i + j) % 3 == 0 {
            f64::NAN
        } else if i == 4 {
            f64::NEG_INFINITY
        } else {
            i as f64
        }
    });
    nephogram(&mixed, &NephogramOptions::default(), &dir.join("mixed.png")).expect("mixed");
    let one = field(1, 1, 1e-3, |_, _| 0.3);
    nephogram(&one, &NephogramOptions::damage("1×1"), &dir.join("one.png")).expect("1×1");
    let one_svg = dir.join("one.svg");
    nephogram(&one, &NephogramOptions::default(), &one_svg).expect("1×1 svg");
    let empty = Field2D::default();
    let r = nephogram(&empty, &NephogramOptions::default(), &dir.join("empty.png"));
    assert!(matches!(r, Err(FigureError::InvalidField(_))), "{r:?}");
    let tall = field(2, 500, 1e-3, |_, j| j as f64);
    nephogram(&tall, &NephogramOptions::default(), &dir.join("tall.png")).expect("tall");
    let (w, h) = png_size(&dir.join("tall.png"));
    assert!(w == 1200 && h <= 20_000, "{w}×{h}");
    let wide = field(3000, 1, 1e-4, |i, _| i as f64);
    nephogram(&wide, &NephogramOptions::default(), &dir.join("wide.png")).expect("wide");
    let constant = field(10, 10, 1e-3, |_, _| 7.0);
    nephogram(&constant, &NephogramOptions::default(), &dir.join("c.png")).expect("constant");
    let tiny = field(10, 10, 1e-9, |i, _| i as f64 * 1e-15);
    nephogram(&tiny, &NephogramOptions::default(), &dir.join("tiny.png")).expect("tiny");
    let huge = field(10, 10, 10.0, |i, _| i as f64 * 1e200);
    nephogram(&huge, &NephogramOptions::default(), &dir.join("huge.png")).expect("huge");
}

#[test]
fn bad_inputs_are_errors() {
    let dir = out_dir("bad");
    let good = field(10, 5, 1e-3, |i, _| i as f64);
    let p = dir.join("x.png");
    let mut short = good.clone();
    short.values.pop();
    assert!(nephogram(&short, &NephogramOptions::default(), &p).is_err());
    let mut bad_present = good.clone();
    bad_present.present = vec![true; 3];
    assert!(nephogram(&bad_present, &NephogramOptions::default(), &p).is_err());
    for dx in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let mut g = good.clone();
        g.dx = dx;
        assert!(nephogram(&g, &NephogramOptions::default(), &p).is_err());
    }
    let mut g = good.clone();
    g.x0 = f64::NAN;
    assert!(nephogram(&g, &NephogramOptions::default(), &p).is_err());
    let narrow = NephogramOptions {
        width_px: 10,
        ..NephogramOptions::default()
    };
    assert!(nephogram(&good, &narrow, &p).is_err());
    for (min, max) in [(f64::NAN, 1.0), (1.0, 0.0), (0.0, f64::INFINITY)] {
        let o = NephogramOptions {
            range: ValueRange::Fixed { min, max },
            ..NephogramOptions::default()
        };
        assert!(nephogram(&good, &o, &p).is_err());
    }
    let r = nephogram(&good, &NephogramOptions::default(), &dir.join("x.jpg"));
    assert!(matches!(r, Err(FigureError::UnsupportedFormat(_))));
    let r = nephogram(&good, &NephogramOptions::default(), &dir.join("x"));
    assert!(matches!(r, Err(FigureError::UnsupportedFormat(_))));
    let r = nephogram(
        &good,
        &NephogramOptions::default(),
        &dir.join("no-such-dir").join("x.png"),
    );
    assert!(matches!(r, Err(FigureError::Io { .. })), "{r:?}");
    let overflow = Field2D::new(f64::MAX as usize, 3, 1.0, 0.0, 0.0, vec![]);
    assert!(nephogram(&overflow, &NephogramOptions::default(), &p).is_err());
    let opposite = field(4, 4, 1e-3, |i, _| if i < 2 { -1e308 } else { 1e308 });
    assert!(nephogram(&opposite, &NephogramOptions::default(), &p).is_err());
}

#[test]
fn svg_is_well_formed_and_has_title() {
    let dir = out_dir("svg");
    let path = dir.join("damage.svg");
    let f = field(80, 40, 2.5e-4, |i, j| ((i + j) % 7) as f64 / 6.0);
    let opts = NephogramOptions::damage("damage M 5 pct").at_time(1200, 41.3e-6);
    nephogram(&f, &opts, &path).expect("svg");
    let s = std::fs::read_to_string(&path).expect("read svg");
    let head = s.trim_start();
    assert!(
        head.starts_with("<svg") || head.starts_with("<?xml"),
        "{}",
        &s[..60]
    );
    assert!(s.trim_end().ends_with("</svg>"));
    assert!(s.contains("damage M 5 pct"));
    assert!(s.contains("t = 1200 Δt = 41.3 µs"));
    assert!(
        s.contains("data:image/png;base64"),
        "field embedded as one image"
    );
    assert!(s.len() < 2_000_000, "svg size {}", s.len());
}

#[test]
fn sequence_shares_range() {
    let dir = out_dir("sequence");
    let path = dir.join("seq.png");
    let panels: Vec<_> = (0..5)
        .map(|k| {
            let f = field(100, 50, 1e-3, move |i, _| {
                (i as f64 / 100.0) * (k + 1) as f64
            });
            let mut o = NephogramOptions::displacement(format!("panel {k}"), "uₓ (m)");
            o.range = ValueRange::Auto;
            o.time_steps = Some(100 * k as u64);
            o.time_seconds = Some(k as f64 * 3.4e-6);
            (f, o)
        })
        .collect();
    sequence(&panels, 3, &path).expect("sequence");
    let (w, h) = png_size(&path);
    assert_eq!(w, 1200);
    assert!(h > 300, "{h}");
    // Shared range 0..5: the last panel reaches the top colour, the first does not.
    let img = decode(&path);
    let (n_top, _, _) = find(&img, ColorMap::CoolWarm.rgb(1.0));
    assert!(n_top > 0);
    sequence(&panels, 10, &dir.join("seq.svg")).expect("svg sequence");
    assert!(sequence(&panels, 0, &path).is_err());
    assert!(sequence(&[], 2, &path).is_err());
}

/// Minimal legacy-VTK reader: header keywords and counts, skipping binary blocks.
fn parse_vtk(bytes: &[u8]) -> Vec<(String, usize)> {
    let mut pos = 0;
    let line = |pos: &mut usize| -> Option<String> {
        let rest = bytes.get(*pos..)?;
        let end = rest.iter().position(|&b| b == b'\n')?;
        let s = String::from_utf8_lossy(&rest[..end]).to_string();
        *pos += end + 1;
        Some(s)
    };
    assert_eq!(
        line(&mut pos).as_deref(),
        Some("# vtk DataFile Version 3.0")
    );
    let _title = line(&mut pos);
    assert_eq!(line(&mut pos).as_deref(), Some("BINARY"));
    let mut found = Vec::new();
    let mut npoints = 0usize;
    while let Some(l) = line(&mut pos) {
        let w: Vec<&str> = l.split_whitespace().collect();
        let skip = match w.first().copied() {
            Some("DIMENSIONS") => {
                npoints = w[1..].iter().map(|s| s.parse::<usize>().unwrap()).product();
                0
            }
            Some("POINTS") => {
                npoints = w[1].parse().unwrap();
                npoints * 24
            }
            Some("VERTICES") => w[2].parse::<usize>().unwrap() * 4,
            Some("POINT_DATA") => {
                assert_eq!(w[1].parse::<usize>().unwrap(), npoints);
                0
            }
            Some("SCALARS") => {
                let size = if w[2] == "double" { 8 } else { 1 };
                let lt = line(&mut pos).unwrap();
                assert_eq!(lt, "LOOKUP_TABLE default");
                npoints * size
            }
            Some("VECTORS") => npoints * 24,
            _ => 0,
        };
        found.push((w.first().copied().unwrap_or("").to_string(), npoints));
        if w.first() == Some(&"SCALARS") || w.first() == Some(&"VECTORS") {
            found.push((w[1].to_string(), npoints));
        }
        if skip > 0 {
            pos += skip;
            assert_eq!(
                bytes.get(pos),
                Some(&b'\n'),
                "block of {l} has the wrong size"
            );
            pos += 1;
        }
    }
    assert_eq!(pos, bytes.len());
    found
}

fn vtk_fields(layout: VtkLayout) -> VtkFields {
    let (nx, ny) = (12, 5);
    let n = nx * ny;
    VtkFields {
        title: "beam\nstep 10".into(),
        nx,
        ny,
        dx: 1e-3,
        x0: 5e-4,
        y0: 5e-4,
        present: (0..n).map(|k| !(k % nx == 6 && k / nx < 2)).collect(),
        scalars: vec![
            (
                "damage".into(),
                (0..n).map(|k| k as f64 / n as f64).collect(),
            ),
            ("load damage".into(), vec![f64::NAN; n]),
        ],
        vectors: vec![("displacement".into(), vec![[1e-6, -2e-6]; n])],
        layout,
    }
}

#[test]
fn vtk_structured_points_counts() {
    let dir = out_dir("vtk");
    let path = dir.join("field.vtk");
    write_vtk(&vtk_fields(VtkLayout::StructuredPoints), &path).expect("vtk");
    assert!(no_temporaries(&dir.path), "temporary file left behind");
    let bytes = std::fs::read(&path).unwrap();
    let found = parse_vtk(&bytes);
    let names: Vec<&str> = found.iter().map(|(s, _)| s.as_str()).collect();
    for want in [
        "DATASET",
        "DIMENSIONS",
        "POINT_DATA",
        "present",
        "damage",
        "load_damage",
        "displacement",
    ] {
        assert!(names.contains(&want), "{want} missing in {names:?}");
    }
    assert!(found.iter().all(|(k, n)| k == "DATASET" || *n == 60));
    let text = String::from_utf8_lossy(&bytes);
    assert!(text.contains("DATASET STRUCTURED_POINTS\nDIMENSIONS 12 5 1\n"));
    assert!(text.starts_with("# vtk DataFile Version 3.0\nbeam step 10\n"));
}

#[test]
fn vtk_polydata_has_only_present_points() {
    let dir = out_dir("vtkpoly");
    let path = dir.join("field.vtk");
    write_vtk(&vtk_fields(VtkLayout::PolyData), &path).expect("vtk");
    let bytes = std::fs::read(&path).unwrap();
    let found = parse_vtk(&bytes);
    let pd = found.iter().find(|(k, _)| k == "POINT_DATA").unwrap();
    assert_eq!(pd.1, 58);
    assert!(String::from_utf8_lossy(&bytes).contains("VERTICES 58 116\n"));
    // Errors, not panics.
    let mut bad = vtk_fields(VtkLayout::PolyData);
    bad.scalars[0].1.pop();
    assert!(write_vtk(&bad, &path).is_err());
    let mut dup = vtk_fields(VtkLayout::StructuredPoints);
    dup.scalars[1].0 = "damage".into();
    assert!(write_vtk(&dup, &path).is_err());
    let mut present = vtk_fields(VtkLayout::StructuredPoints);
    present.scalars[1].0 = "present".into();
    assert!(write_vtk(&present, &path).is_err());
    assert!(write_vtk(&VtkFields::default(), &path).is_err());
}
