//! The charts a study report needs, on the chart API (`figures::chart`), with data shaped
//! like the paper-plate and paper-beam studies: metric against M (%) with CIs and exact
//! M = 0 points, P(branched) against load with a logistic fit, band and 50 % threshold,
//! a strip plot, the Monte-Carlo error against run time with a target, force–displacement
//! curves per group, convergence with fitted slopes, a scatter with a fitted line and band.
//! Each is written as PNG and SVG; the SVG is read back for the axis labels (quantity and
//! unit), the legend's n and the fitted slope.
//!
//! Set `PDSTUDY_FIG_DIR` to keep the files for inspection.

#[path = "common/fig_dir.rs"]
mod fig_dir;
use fig_dir::Dir;
use std::path::Path;

use pdstudy::figures::FigureError;

/// PNG signature and the default chart size, 1200 × 760.
fn check_png(p: &Path) {
    let b = std::fs::read(p).unwrap_or_else(|e| panic!("{p:?}: {e}"));
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "{p:?}: PNG signature");
    let w = u32::from_be_bytes([b[16], b[17], b[18], b[19]]);
    let h = u32::from_be_bytes([b[20], b[21], b[22], b[23]]);
    assert_eq!((w, h), pdstudy::figures::chart::DEFAULT_SIZE, "{p:?}: size");
}

fn check_svg(p: &Path, title: &str) {
    let s = std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{p:?}: {e}"));
    assert!(s.starts_with("<svg"), "{p:?}: not an SVG");
    assert!(s.contains(title), "{p:?}: title {title:?} missing");
    assert!(!s.contains("NaN"), "{p:?}: NaN coordinates in SVG");
}

use pdstudy::figures::chart::{
    Axis, Band, Chart, Color as ChartColor, Curve as FitCurve, CurveGroup, HInterval, Layer, Point,
    RefLine, Series, StripChart, StripGroup, convergence_layers,
};

/// Deterministic uniform numbers in [0, 1) (a 64-bit LCG; the tests need no statistics of
/// them, only the same values on every run).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Writes `chart` as PNG and SVG; returns the SVG text.
fn both(chart: &Chart, d: &Dir, name: &str) -> Result<String, FigureError> {
    chart.write(&d.path(&format!("{name}.png")))?;
    check_png(&d.path(&format!("{name}.png")));
    chart.write(&d.path(&format!("{name}.svg")))?;
    let svg = std::fs::read_to_string(d.path(&format!("{name}.svg"))).unwrap_or_default();
    check_svg(&d.path(&format!("{name}.svg")), &chart.title);
    Ok(svg)
}

fn assert_has(svg: &str, wants: &[&str]) {
    for w in wants {
        assert!(svg.contains(w), "{w:?} missing in the SVG");
    }
}

#[test]
fn chart_gallery_of_a_study_report() -> Result<(), FigureError> {
    let d = Dir::new("gallery", "gallery");
    let mut rng = Lcg(7);

    // 1. Deflection against M (%) per load; M = 0 is one deterministic run per load.
    let mut metric = Chart::new(
        "crack deflection against heterogeneity (95 % CI)",
        Axis::linear("heterogeneity M (%)"),
        Axis::linear("deflection (°)"),
    );
    for (k, load) in [1.5, 3.0, 6.0].iter().enumerate() {
        let mut pts = vec![Point::exact(0.0, 0.2 * k as f64)];
        for m in [2.5, 5.0] {
            let mean = 0.8 * m * (1.0 + 0.3 * k as f64) + rng.next();
            let half = 1.2 + 0.2 * m;
            pts.push(Point::mean(m, mean, mean - half, mean + half, 10));
        }
        metric = metric.with(Layer::Series(Series::line(format!("σ = {load} MPa"), pts)));
    }
    let svg = both(&metric, &d, "deflection_vs_M")?;
    assert_has(
        &svg,
        &[
            "heterogeneity M (%)",
            "deflection (°)",
            "σ = 3 MPa (n = 10 runs)",
            "hollow: exact (one deterministic run)",
        ],
    );

    // 2. P(branched) against load: M = 0 exact (0 or 1), M = 2.5 % with Wilson intervals, a
    // logistic fit with its band and the 50 % threshold with its CI.
    let loads = [1.5, 2.0, 3.0, 4.5, 6.0];
    let exact = loads
        .iter()
        .map(|&l| Point::exact(l, if l >= 3.0 { 1.0 } else { 0.0 }))
        .collect();
    let p = |l: f64| 1.0 / (1.0 + (-(l - 2.8) / 0.45f64).exp());
    let wilson = loads
        .iter()
        .map(|&l| {
            let (q, n) = (p(l), 10.0);
            let z: f64 = 1.96;
            let c = (q + z * z / (2.0 * n)) / (1.0 + z * z / n);
            let h = z / (1.0 + z * z / n) * (q * (1.0 - q) / n + z * z / (4.0 * n * n)).sqrt();
            Point::mean(l, q, c - h, c + h, 10)
        })
        .collect();
    let grid: Vec<f64> = (0..=60).map(|k| 1.3 + 0.08 * k as f64).collect();
    let prob = Chart::new(
        "branching probability against load",
        Axis::linear("load σ (MPa)"),
        Axis::linear("P(branched) (-)").including(&[0.0, 1.0]),
    )
    .with(Layer::Series(Series::scatter("M = 0", exact)))
    .with(Layer::Series(Series::scatter(
        "M = 2.5 %, Wilson 95 % CI",
        wilson,
    )))
    .with(Layer::Curve(FitCurve {
        label: "logistic fit".into(),
        points: grid.iter().map(|&l| (l, p(l))).collect(),
        color: ChartColor::Auto,
        dashed: false,
    }))
    .with(Layer::Band(Band {
        label: "95 % CI of the fit".into(),
        points: grid
            .iter()
            .map(|&l| (l, (p(l) - 0.12).max(0.0), (p(l) + 0.12).min(1.0)))
            .collect(),
        n: 50,
        color: ChartColor::Auto,
    }))
    .with(Layer::HInterval(HInterval {
        label: "P = 50 % at 2.8 MPa [2.4, 3.3]".into(),
        y: 0.5,
        x: 2.8,
        low: 2.4,
        high: 3.3,
        n: 50,
        color: ChartColor::Auto,
    }));
    let svg = both(&prob, &d, "branched_vs_load")?;
    assert_has(
        &svg,
        &[
            "load σ (MPa)",
            "(n = 50 runs)",
            "M = 2.5 %, Wilson 95 % CI (n = 10 runs)",
        ],
    );

    // 3. Branching time per grid point.
    let groups: Vec<StripGroup> = [(2.5, 3.0), (5.0, 3.0), (2.5, 6.0), (5.0, 6.0)]
        .iter()
        .map(|&(m, l)| StripGroup {
            label: format!("M = {m} %, σ = {l} MPa"),
            values: (0..12)
                .map(|_| 28.0 - 2.0 * l + 0.5 * m + 3.0 * rng.next())
                .collect(),
            // The crack sampling interval, 1 µs.
            resolution: Some(1.0),
        })
        .collect();
    let mut strip = StripChart::new(
        "branching time per grid point",
        Axis::linear("branching time (µs)"),
        groups,
    );
    strip.x_label = "grid point".into();
    strip.write(&d.path("branching_time_strip.png"))?;
    check_png(&d.path("branching_time_strip.png"));
    strip.write(&d.path("branching_time_strip.svg"))?;
    let svg = std::fs::read_to_string(d.path("branching_time_strip.svg")).unwrap_or_default();
    assert_has(
        &svg,
        &["branching time (µs)", "n = 12", "M = 5 %, σ = 6 MPa"],
    );

    // 4. Monte-Carlo CI half-width against cumulative run time, with the target.
    let mut mc = Chart::new(
        "Monte-Carlo error of the deflection against run time",
        Axis::log("cumulative run time (s)"),
        Axis::log("95 % CI half-width of the deflection (°)"),
    );
    for (k, m) in [2.5, 5.0].iter().enumerate() {
        let pts = (2..=20)
            .map(|n| {
                let t = 86.0 * n as f64 * (1.0 + 0.1 * k as f64);
                Point::plain(t, 2.4 * (1.0 + 0.4 * k as f64) / (n as f64).sqrt())
            })
            .collect();
        mc = mc.with(Layer::Series(Series::line(format!("M = {m} %"), pts)));
    }
    mc = mc.with(Layer::RefLine(RefLine {
        label: "target 0.5°".into(),
        y: 0.5,
        color: ChartColor::Rgb([0, 0, 0]),
    }));
    let svg = both(&mc, &d, "deflection_mc_error")?;
    assert_has(&svg, &["cumulative run time (s)", "target 0.5°"]);

    // 5. Force against load-point displacement, ten runs per M, one legend entry per M.
    let mut fd = Chart::new(
        "beam: force against load-point displacement",
        Axis::linear("load-point displacement (mm)"),
        Axis::linear("force (N per mm of thickness)"),
    );
    for m in [0.0, 2.5, 5.0] {
        let curves = (0..10)
            .map(|_| {
                let peak = 52.0 * (1.0 - 0.02 * m) * (1.0 + 0.03 * (rng.next() - 0.5));
                (0..=80)
                    .map(|i| {
                        let u = i as f64 * 0.005;
                        let f = if u < 0.25 {
                            peak * u / 0.25
                        } else {
                            peak * (-(u - 0.25) / 0.06).exp()
                        };
                        (u, f)
                    })
                    .collect()
            })
            .collect();
        fd = fd.with(Layer::Curves(CurveGroup {
            label: format!("M = {m} %"),
            curves,
            color: ChartColor::Auto,
        }));
    }
    let svg = both(&fd, &d, "force_displacement")?;
    assert_has(
        &svg,
        &["M = 2.5 % (10 runs)", "force (N per mm of thickness)"],
    );

    // 6. Convergence: error against cost with the fitted slope.
    let mut conv = Chart::new(
        "convergence against cost",
        Axis::log("cost (bond updates)"),
        Axis::log("relative error (-)"),
    );
    for (label, order, c) in [
        ("wave speed", -0.5, 30.0),
        ("elastic displacement", -1.0, 4e3),
    ] {
        let pts: Vec<(f64, f64)> = (0..5)
            .map(|k| {
                let cost = 1e6 * 4f64.powi(k);
                (
                    cost,
                    c * cost.powf(order) * (1.0 + 0.1 * (rng.next() - 0.5)),
                )
            })
            .collect();
        conv.layers.extend(convergence_layers(label, &pts));
    }
    let svg = both(&conv, &d, "convergence")?;
    assert_has(
        &svg,
        &["wave speed (slope -0.", "elastic displacement (slope -"],
    );

    // 7. Deflection against a continuous design parameter, with a fitted line and band.
    let lam: Vec<f64> = (0..40).map(|_| 0.5 + 9.5 * rng.next()).collect();
    let defl: Vec<f64> = lam
        .iter()
        .map(|l| 1.0 + 0.6 * l + 1.5 * rng.next())
        .collect();
    let n = lam.len() as f64;
    let (mx, my) = (lam.iter().sum::<f64>() / n, defl.iter().sum::<f64>() / n);
    let sxx: f64 = lam.iter().map(|l| (l - mx).powi(2)).sum();
    let b = lam
        .iter()
        .zip(&defl)
        .map(|(l, y)| (l - mx) * (y - my))
        .sum::<f64>()
        / sxx;
    let a = my - b * mx;
    let s2 = lam
        .iter()
        .zip(&defl)
        .map(|(l, y)| (y - a - b * l).powi(2))
        .sum::<f64>()
        / (n - 2.0);
    let xs: Vec<f64> = (0..=20).map(|k| 0.5 + 0.475 * k as f64).collect();
    let se = |x: f64| (s2 * (1.0 / n + (x - mx).powi(2) / sxx)).sqrt();
    let scatter = Chart::new(
        "deflection against correlation length",
        Axis::linear("correlation length λ (mm)"),
        Axis::linear("deflection (°)"),
    )
    .with(Layer::Series(Series::scatter(
        "runs, M = 5 %",
        lam.iter()
            .zip(&defl)
            .map(|(&x, &y)| Point::plain(x, y))
            .collect(),
    )))
    .with(Layer::Curve(FitCurve {
        label: format!("least squares: {b:.2}° per mm"),
        points: xs.iter().map(|&x| (x, a + b * x)).collect(),
        color: ChartColor::Auto,
        dashed: false,
    }))
    .with(Layer::Band(Band {
        label: "± 2 s.e. of the line".into(),
        points: xs
            .iter()
            .map(|&x| (x, a + b * x - 2.0 * se(x), a + b * x + 2.0 * se(x)))
            .collect(),
        n: lam.len(),
        color: ChartColor::Auto,
    }));
    let svg = both(&scatter, &d, "deflection_vs_lambda")?;
    assert_has(&svg, &["correlation length λ (mm)", "(n = 40 runs)"]);
    Ok(())
}
