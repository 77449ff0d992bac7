//! The chart API (`pdstudy::figures::chart`) measured on its pixels: error bars span the CI,
//! a deterministic point has no bar, log axes space decades equally, a horizontal interval
//! spans its CI, a strip group's band spans mean ± resolution, the legend stays right of the plot,
//! reruns give the same bytes.
//!
//! Pixel positions are compared with the linear map of the axis range onto the plot frame.
//! The axis range is known exactly: the data lie inside `include`, and the renderer pads
//! the range by 5 % of its span on each side. Tolerance 2 px everywhere: plotters rounds a
//! mapped coordinate down to a whole pixel (≤ 1 px) and strokes 2 px wide lines on one side
//! of that pixel (≤ 1 px more).
//!
//! Set `PDSTUDY_FIG_DIR` to keep the files for inspection.

#[path = "common/fig_dir.rs"]
mod fig_dir;
use fig_dir::Dir;
use std::path::Path;

use pdstudy::figures::FigureError;
use pdstudy::figures::chart::{
    Axis, Band, Chart, Color, Curve, HInterval, Interval, Layer, Point, Series, StripChart,
    StripGroup,
};

fn decode(path: &Path) -> image::RgbImage {
    image::open(path).expect("decode png").to_rgb8()
}

/// The plot frame (x0, y0, x1, y1): the outermost rows and columns holding a black run
/// longer than a third of the image (only the frame lines are that long).
fn frame(img: &image::RgbImage) -> (u32, u32, u32, u32) {
    let (w, h) = img.dimensions();
    let black = |x: u32, y: u32| img.get_pixel(x, y).0 == [0, 0, 0];
    let longest = |n: u32, f: &dyn Fn(u32) -> bool| -> u32 {
        let (mut best, mut cur) = (0, 0);
        for i in 0..n {
            cur = if f(i) { cur + 1 } else { 0 };
            best = best.max(cur);
        }
        best
    };
    let rows: Vec<u32> = (0..h)
        .filter(|&y| longest(w, &|x| black(x, y)) > w / 3)
        .collect();
    let cols: Vec<u32> = (0..w)
        .filter(|&x| longest(h, &|y| black(x, y)) > h / 3)
        .collect();
    assert!(!rows.is_empty() && !cols.is_empty(), "no plot frame found");
    (cols[0], rows[0], cols[cols.len() - 1], rows[rows.len() - 1])
}

/// Pixel of a value on a linear axis `lo..hi` drawn from pixel `p0` (value lo) to `p1`.
fn px(v: f64, (lo, hi): (f64, f64), (p0, p1): (u32, u32)) -> f64 {
    p0 as f64 + (v - lo) / (hi - lo) * (p1 as f64 - p0 as f64)
}

/// The range the renderer shows for data inside `lo..hi` (5 % padding of the span).
fn padded(lo: f64, hi: f64) -> (f64, f64) {
    let s = hi - lo;
    (lo - 0.05 * s, hi + 0.05 * s)
}

/// Pixels of exactly colour `c` in columns `x0..=x1`: (min y, max y, count).
fn rows_of(img: &image::RgbImage, c: [u8; 3], x0: u32, x1: u32) -> Option<(u32, u32, usize)> {
    let mut found: Option<(u32, u32, usize)> = None;
    for x in x0..=x1 {
        for y in 0..img.height() {
            if img.get_pixel(x, y).0 == c {
                found = Some(match found {
                    None => (y, y, 1),
                    Some((a, b, n)) => (a.min(y), b.max(y), n + 1),
                });
            }
        }
    }
    found
}

const MAGENTA: [u8; 3] = [230, 0, 120];

#[test]
fn error_bars_span_the_ci_and_an_exact_point_has_none() -> Result<(), FigureError> {
    let d = Dir::new("charts", "bars");
    // Means with 95 % CIs at x = 1, 2 and one exact value (M = 0 style) at x = 3.
    let pts = vec![
        Point::mean(1.0, 5.0, 3.0, 7.0, 12),
        Point::mean(2.0, 4.0, 3.5, 4.5, 12),
        Point::exact(3.0, 6.0),
    ];
    let mut s = Series::scatter("σ = 2 MPa", pts);
    s.color = Color::Rgb(MAGENTA);
    let chart = Chart::new(
        "bars",
        Axis::linear("M (%)").including(&[0.0, 4.0]),
        Axis::linear("deflection (°)").including(&[0.0, 10.0]),
    )
    .with(Layer::Series(s));
    let png = d.path("bars.png");
    chart.write(&png)?;
    let img = decode(&png);
    let (fx0, fy0, fx1, fy1) = frame(&img);
    let (xr, yr) = (padded(0.0, 4.0), padded(0.0, 10.0));
    let x_of = |v: f64| px(v, xr, (fx0, fx1));
    let y_of = |v: f64| px(v, yr, (fy1, fy0));
    for (x, low, high) in [(1.0, 3.0, 7.0), (2.0, 3.5, 4.5)] {
        let c = x_of(x).round() as u32;
        let (top, bottom, _) = rows_of(&img, MAGENTA, c - 1, c + 1).expect("bar drawn");
        assert!(
            // A 1 pt (4 px) cap reaches 2 px past its value.
            (top as f64 - y_of(high)).abs() <= 3.0,
            "upper end at x = {x}: {top} px, CI {high} maps to {:.1} px",
            y_of(high)
        );
        assert!(
            (bottom as f64 - y_of(low)).abs() <= 3.0,
            "lower end at x = {x}: {bottom} px, CI {low} maps to {:.1} px",
            y_of(low)
        );
    }
    // The exact point: only its marker (radius 10 px, 3 px outline) in its column, hollow.
    let c = x_of(3.0).round() as u32;
    let (top, bottom, _) = rows_of(&img, MAGENTA, c - 1, c + 1).expect("marker drawn");
    assert!(
        bottom - top <= 2 * 10 + 4,
        "exact point spans {top}..{bottom} px: a bar was drawn"
    );
    let centre = (c, y_of(6.0).round() as u32);
    assert_eq!(
        img.get_pixel(centre.0, centre.1).0,
        [255, 255, 255],
        "exact point must be hollow"
    );
    // The legend: n of the intervals, the exact point explained; right of the frame.
    let svg = d.path("bars.svg");
    chart.write(&svg)?;
    let text = std::fs::read_to_string(&svg).unwrap_or_default();
    assert!(text.contains("σ = 2 MPa (n = 12 runs)"), "n in the legend");
    assert!(text.contains("hollow: exact (one deterministic run)"));
    // The legend box's top and bottom edges: runs of its border colour longer than 100 px
    // (anti-aliased text may hit that grey on single pixels, never in long runs).
    let border = [170, 170, 170];
    let mut edges = Vec::new();
    for y in 0..img.height() {
        let mut run = 0;
        for x in 0..img.width() {
            run = if img.get_pixel(x, y).0 == border {
                run + 1
            } else {
                0
            };
            if run == 100 {
                edges.push(x - 99);
            }
        }
    }
    assert!(edges.len() >= 2, "legend box edges found: {edges:?}");
    assert!(
        edges.iter().all(|&x| x > fx1),
        "legend box must lie right of the plot frame (x > {fx1}): {edges:?}"
    );
    Ok(())
}

// A strip group with a resolution q gets a band from mean − q to mean + q behind its dots
// (grey 222); a group without one gets none. Values 1, 2, 3 (mean 2) with q = 0.5: the band
// spans 1.5..2.5 on an axis that includes 0..4.
#[test]
fn a_strip_group_shows_its_mean_plus_minus_resolution() -> Result<(), FigureError> {
    let d = Dir::new("charts", "strip");
    let groups = vec![
        StripGroup {
            label: "M = 2.5 %".into(),
            values: vec![1.0, 2.0, 3.0],
            resolution: Some(0.5),
        },
        StripGroup {
            label: "M = 5 %".into(),
            values: vec![1.0, 2.0, 3.0],
            resolution: None,
        },
    ];
    let chart = StripChart::new(
        "strip",
        Axis::linear("deflection (°)").including(&[0.0, 4.0]),
        groups,
    );
    let png = d.path("strip.png");
    chart.write(&png)?;
    let img = decode(&png);
    let (fx0, fy0, fx1, fy1) = frame(&img);
    let y_of = |v: f64| px(v, padded(0.0, 4.0), (fy1, fy0));
    let band = [222, 222, 222];
    let mid = (fx0 + fx1) / 2;
    // Inside the frame only (anti-aliased text outside it may hit the same grey).
    let inside = image::RgbImage::from_fn(img.width(), img.height(), |x, y| {
        if y > fy0 && y < fy1 {
            *img.get_pixel(x, y)
        } else {
            image::Rgb([255, 255, 255])
        }
    });
    let img = inside;
    let (top, bottom, n) = rows_of(&img, band, fx0 + 1, mid).expect("band drawn");
    assert!(n > 1000, "band of {n} px");
    assert!(
        (top as f64 - y_of(2.5)).abs() <= 2.0,
        "band top {top} px, mean + q maps to {:.1} px",
        y_of(2.5)
    );
    assert!(
        (bottom as f64 - y_of(1.5)).abs() <= 2.0,
        "band bottom {bottom} px, mean − q maps to {:.1} px",
        y_of(1.5)
    );
    assert!(
        rows_of(&img, band, mid + 1, fx1 - 1).is_none(),
        "no band for the group without a resolution"
    );
    Ok(())
}

#[test]
fn log_axes_space_decades_equally() -> Result<(), FigureError> {
    let d = Dir::new("charts", "log");
    // y = 0.1 / x at x = 1, 10, 100: on log–log axes the markers lie on a straight line,
    // one decade apart in both directions.
    let pts = [1.0, 10.0, 100.0]
        .iter()
        .map(|&x| Point::plain(x, 0.1 / x))
        .collect();
    let mut s = Series::scatter("", pts);
    s.color = Color::Rgb(MAGENTA);
    let chart = Chart::new(
        "log",
        Axis::log("cumulative run time (s)"),
        Axis::log("CI half-width (°)"),
    )
    .with(Layer::Series(s));
    let png = d.path("log.png");
    chart.write(&png)?;
    let img = decode(&png);
    // Marker centres: mean position of the colour in each of three clusters.
    let mut pts: Vec<(f64, f64)> = Vec::new();
    for (x, y, p) in img.enumerate_pixels() {
        if p.0 == MAGENTA {
            pts.push((x as f64, y as f64));
        }
    }
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut clusters: Vec<Vec<(f64, f64)>> = Vec::new();
    for p in pts {
        match clusters.last_mut() {
            Some(c) if p.0 - c[c.len() - 1].0 <= 3.0 => c.push(p),
            _ => clusters.push(vec![p]),
        }
    }
    assert_eq!(clusters.len(), 3, "three markers");
    let centre = |c: &Vec<(f64, f64)>| {
        let n = c.len() as f64;
        (
            c.iter().map(|p| p.0).sum::<f64>() / n,
            c.iter().map(|p| p.1).sum::<f64>() / n,
        )
    };
    let c: Vec<(f64, f64)> = clusters.iter().map(centre).collect();
    let (dx1, dx2) = (c[1].0 - c[0].0, c[2].0 - c[1].0);
    let (dy1, dy2) = (c[1].1 - c[0].1, c[2].1 - c[1].1);
    assert!(
        (dx1 - dx2).abs() <= 2.0,
        "decades along x: {dx1:.1} px, {dx2:.1} px"
    );
    assert!(
        (dy1 - dy2).abs() <= 2.0,
        "decades along y: {dy1:.1} px, {dy2:.1} px"
    );
    assert!(dx1 > 100.0 && dy1 > 100.0, "decades are wide: {dx1} {dy1}");
    Ok(())
}

#[test]
fn threshold_interval_and_fit_band() -> Result<(), FigureError> {
    let d = Dir::new("charts", "threshold");
    // P(branched) at loads 1..3 MPa, a logistic curve through them with a band, and the
    // 50 % threshold 2.0 MPa with its CI 1.7..2.3 MPa (n = 60 runs).
    let logistic = |x: f64| 1.0 / (1.0 + (-(x - 2.0) / 0.25f64).exp());
    let loads = [1.0, 1.5, 2.0, 2.5, 3.0];
    let pts = loads
        .iter()
        .map(|&x| {
            let p = logistic(x);
            Point::mean(x, p, (p - 0.1).max(0.0), (p + 0.1).min(1.0), 12)
        })
        .collect();
    let grid: Vec<f64> = (0..=40).map(|k| 1.0 + 0.05 * k as f64).collect();
    let curve = Curve {
        label: "logistic fit".into(),
        points: grid.iter().map(|&x| (x, logistic(x))).collect(),
        color: Color::Auto,
        dashed: false,
    };
    let band = Band {
        label: "95 % CI of the fit".into(),
        points: grid
            .iter()
            .map(|&x| {
                (
                    x,
                    (logistic(x) - 0.06).max(0.0),
                    (logistic(x) + 0.06).min(1.0),
                )
            })
            .collect(),
        n: 60,
        color: Color::Auto,
    };
    let threshold = HInterval {
        label: "threshold [1.7, 2.3]".into(),
        y: 0.5,
        x: 2.0,
        low: 1.7,
        high: 2.3,
        n: 60,
        color: Color::Rgb(MAGENTA),
    };
    let chart = Chart::new(
        "threshold",
        Axis::linear("load σ (MPa)").including(&[0.8, 3.2]),
        Axis::linear("P(branched) (-)").including(&[0.0, 1.0]),
    )
    .with(Layer::Series(Series::line("M = 2.5 %", pts)))
    .with(Layer::Curve(curve))
    .with(Layer::Band(band))
    .with(Layer::HInterval(threshold));
    let png = d.path("threshold.png");
    chart.write(&png)?;
    let img = decode(&png);
    let (fx0, fy0, fx1, fy1) = frame(&img);
    let xr = padded(0.8, 3.2);
    let yr = padded(0.0, 1.0);
    let x_of = |v: f64| px(v, xr, (fx0, fx1));
    let y_row = px(0.5, yr, (fy1, fy0)).round() as u32;
    // The horizontal interval's pixels on its row: from its low to its high end.
    let xs: Vec<u32> = (fx0..fx1)
        .filter(|&x| (y_row - 1..=y_row + 1).any(|y| img.get_pixel(x, y).0 == MAGENTA))
        .collect();
    let (lo, hi) = (xs[0] as f64, xs[xs.len() - 1] as f64);
    assert!(
        (lo - x_of(1.7)).abs() <= 2.0 && (hi - x_of(2.3)).abs() <= 2.0,
        "interval {lo}..{hi} px, CI maps to {:.1}..{:.1} px",
        x_of(1.7),
        x_of(2.3)
    );
    // The band is translucent blue over white at x = 1.25 MPa, between the fit ± 0.06.
    let bx = x_of(1.25).round() as u32;
    let y_mid = px(logistic(1.25) + 0.03, yr, (fy1, fy0)).round() as u32;
    let p = img.get_pixel(bx, y_mid).0;
    assert!(
        p[2] > p[0] && p[0] < 250 && p[0] > 150,
        "band colour at the fit + 0.03: {p:?}"
    );
    let svg = d.path("threshold.svg");
    chart.write(&svg)?;
    let text = std::fs::read_to_string(&svg).unwrap_or_default();
    for want in [
        "M = 2.5 % (n = 12 runs)",
        "95 % CI of the fit (n = 60 runs)",
        "[1.7, 2.3] (n = 60 runs)",
        "load σ (MPa)",
    ] {
        assert!(text.contains(want), "{want:?} missing in the SVG");
    }
    Ok(())
}

#[test]
fn reruns_give_the_same_bytes_and_bad_input_is_an_error() -> Result<(), FigureError> {
    let d = Dir::new("charts", "rerun");
    let pts: Vec<Point> = (0..30)
        .map(|k| {
            let x = k as f64 * 0.1;
            Point::mean(x, x.sin(), x.sin() - 0.1, x.sin() + 0.1, 8)
        })
        .collect();
    let chart = Chart::new("rerun", Axis::linear("x (-)"), Axis::linear("y (-)"))
        .with(Layer::Series(Series::line("a", pts)));
    chart.write(&d.path("a.png"))?;
    chart.write(&d.path("b.png"))?;
    let (a, b) = (
        std::fs::read(d.path("a.png")).unwrap_or_default(),
        std::fs::read(d.path("b.png")).unwrap_or_default(),
    );
    assert!(
        !a.is_empty() && a == b,
        "the same chart twice: the same bytes"
    );
    // Errors, never panics, and no file left behind.
    let bad = d.path("a.jpg");
    assert!(matches!(
        chart.write(&bad),
        Err(FigureError::UnsupportedFormat(_))
    ));
    assert!(!bad.exists());
    let mut tiny = chart.clone();
    tiny.size = (10, 10);
    assert!(matches!(
        tiny.write(&d.path("tiny.png")),
        Err(FigureError::InvalidOptions(_))
    ));
    let huge =
        Chart::new("huge", Axis::linear("x"), Axis::linear("y")).with(Layer::Series(Series::line(
            "",
            vec![Point::plain(0.0, -1e308), Point::plain(1.0, 1e308)],
        )));
    assert!(matches!(
        huge.write(&d.path("huge.png")),
        Err(FigureError::InvalidOptions(_))
    ));
    // Degenerate data: a figure with "no data", or what is drawable.
    let degenerate = Chart::new("nothing", Axis::log("x (s)"), Axis::log("y (-)"))
        .with(Layer::Series(Series::line(
            "non-positive on log axes",
            vec![
                Point::plain(0.0, 1.0),
                Point::plain(-1.0, 2.0),
                Point::plain(1.0, f64::NAN),
            ],
        )))
        .with(Layer::Band(Band::default()))
        .with(Layer::HInterval(HInterval {
            x: f64::NAN,
            ..HInterval::default()
        }));
    degenerate.write(&d.path("nothing.svg"))?;
    let text = std::fs::read_to_string(d.path("nothing.svg")).unwrap_or_default();
    assert!(text.contains("no data") && !text.contains("NaN"));
    let one =
        Chart::new("one", Axis::linear("x"), Axis::log("y")).with(Layer::Series(Series::line(
            "",
            vec![Point {
                x: 1.0,
                y: 2.0,
                interval: Interval::Ci {
                    low: -1.0,
                    high: f64::INFINITY,
                },
                n: 3,
            }],
        )));
    one.write(&d.path("one.png"))?;
    Ok(())
}
