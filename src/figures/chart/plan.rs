//! The renderer's plan of a [`Chart`], made before drawing: the axes (ranges, ticks, label
//! areas), the colour of every layer, the legend entries (with n for every interval) and the
//! horizontal offsets that keep the error bars of series sharing an x apart.

use plotters::prelude::*;
use plotters::style::RGBAColor;

use super::super::FigureError;
use super::super::print::px;
use super::super::text::text_size;
use super::axis::{AxisPlan, Scale};
use super::frame::{self, PAD, TICK};
use super::layer::{Interval, Layer, Series};
use super::legend::{self, Glyph, LegendEntry};
use super::style::{Marker, Paint, PaintBox};
use super::{Chart, Key};

/// What the renderer decided before drawing.
pub(super) struct Plan {
    /// The axes; `None` when nothing is drawable.
    pub(super) axes: Option<(AxisPlan, AxisPlan)>,
    pub(super) paints: Vec<Paint>,
    pub(super) legend: Vec<LegendEntry>,
    /// Horizontal offset (px) per layer, so that error bars of series sharing x stay apart.
    pub(super) dodge: Vec<f64>,
    pub(super) x_area: i32,
    pub(super) y_area: i32,
    pub(super) right: i32,
}

/// " (n = 10 runs)", " (n = 6–10 runs)", or "" when no count is stated.
pub(super) fn n_suffix(ns: impl Iterator<Item = usize>) -> String {
    let (mut lo, mut hi) = (usize::MAX, 0);
    for n in ns.filter(|n| *n > 0) {
        lo = lo.min(n);
        hi = hi.max(n);
    }
    match (lo, hi) {
        (usize::MAX, _) => String::new(),
        (a, b) if a == b => format!(" (n = {a} runs)"),
        (a, b) => format!(" (n = {a}–{b} runs)"),
    }
}

fn with_n(label: &str, suffix: &str) -> String {
    match (label.is_empty(), suffix.is_empty()) {
        (_, true) => label.to_string(),
        (true, false) => suffix.trim_start().trim_matches(['(', ')']).to_string(),
        (false, false) => format!("{label}{suffix}"),
    }
}

/// Whether a series draws intervals or exact points: those are dodged apart.
fn dodged(s: &Series) -> bool {
    s.points
        .iter()
        .any(|p| matches!(p.interval, Interval::Ci { .. } | Interval::Exact))
}

fn has_ci(s: &Series) -> bool {
    s.points
        .iter()
        .any(|p| matches!(p.interval, Interval::Ci { .. }))
}

impl Plan {
    pub(super) fn new(chart: &Chart) -> Result<Self, FigureError> {
        let (w, h) = (chart.size.0 as i32, chart.size.1 as i32);
        let mut pb = PaintBox::new();
        let paints: Vec<Paint> = chart
            .layers
            .iter()
            .map(|l| pb.resolve(l.color(), l.is_data()))
            .collect();
        let legend = legend_entries(chart, &paints);
        // Drawable coordinates: both must be usable on their axes.
        let mut xs = Vec::new();
        let mut ys = Vec::new();
        for l in &chart.layers {
            match l {
                Layer::RefLine(r) => ys.push(r.y),
                _ => {
                    for (x, y) in l.extent_points() {
                        if chart.x.usable(x) && chart.y.usable(y) {
                            xs.push(x);
                            ys.push(y);
                        }
                    }
                }
            }
        }
        let title_h = [
            (&chart.title, frame::TITLE),
            (&chart.subtitle, frame::SUBTITLE),
        ]
        .iter()
        .filter(|(t, _)| !t.is_empty())
        .map(|(_, s)| text_size("Ag", *s).1 + px(2.5))
        .sum::<i32>();
        let x_area = frame::x_area(1, !chart.x.label.is_empty());
        let plot_h = h - title_h - x_area - 2 * PAD;
        let y_target = (plot_h / px(17.0)).clamp(3, 8) as usize;
        let y_plan = if xs.is_empty() {
            None
        } else {
            AxisPlan::new(&chart.y, ys.iter().copied(), y_target)?
        };
        let y_area = frame::y_area(
            y_plan
                .iter()
                .flat_map(|p| p.major.iter().map(|(_, s)| s.as_str())),
        );
        let legend = legend::fit(legend, plot_h);
        let right = legend::width(&legend).max(PAD);
        let plot_w = w - y_area - right - PAD - PAD / 2;
        let axes = match y_plan {
            None => None,
            Some(yp) => {
                // Fewer x ticks until their labels have room.
                let mut target = 10;
                loop {
                    let xp = AxisPlan::new(&chart.x, xs.iter().copied(), target)?;
                    let Some(xp) = xp else { break None };
                    let lw = xp
                        .major
                        .iter()
                        .map(|(_, s)| text_size(s, TICK).0)
                        .max()
                        .unwrap_or(0);
                    if target <= 2 || frame::tick_target(plot_w, lw) >= xp.major.len() {
                        break Some((xp, yp));
                    }
                    target -= 1;
                }
            }
        };
        let dodge = dodge(chart, axes.as_ref().map(|a| &a.0), plot_w);
        Ok(Self {
            axes,
            paints,
            legend,
            dodge,
            x_area,
            y_area,
            right,
        })
    }
}

/// Pixel offsets of the series with intervals or exact points, symmetric about the true x,
/// at most 9 px apart and never more than half the smallest gap between x positions.
fn dodge(chart: &Chart, x: Option<&AxisPlan>, plot_w: i32) -> Vec<f64> {
    let mut out = vec![0.0; chart.layers.len()];
    let Some(x) = x else { return out };
    let ci: Vec<usize> = (0..chart.layers.len())
        .filter(|&k| matches!(&chart.layers[k], Layer::Series(s) if dodged(s)))
        .collect();
    if ci.len() < 2 {
        return out;
    }
    let span = |c: f64| match x.scale {
        Scale::Linear => (c - x.lo) / (x.hi - x.lo),
        Scale::Log => (c / x.lo).ln() / (x.hi / x.lo).ln(),
    };
    let mut px: Vec<f64> = ci
        .iter()
        .filter_map(|&k| match &chart.layers[k] {
            Layer::Series(s) => Some(s),
            _ => None,
        })
        .flat_map(|s| s.points.iter().filter_map(|p| x.t(p.x)))
        .map(|c| span(c) * plot_w as f64)
        .collect();
    px.sort_by(f64::total_cmp);
    let min_gap = px
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| *d > 1.0)
        .fold(plot_w as f64, f64::min);
    let ns = ci.len() as f64;
    let step = (0.5 * min_gap / ns).min(9.0);
    for (slot, &k) in ci.iter().enumerate() {
        out[k] = (slot as f64 - 0.5 * (ns - 1.0)) * step;
    }
    out
}

fn legend_entries(chart: &Chart, paints: &[Paint]) -> Vec<LegendEntry> {
    let mut out = Vec::new();
    let mut any_exact = false;
    for (l, p) in chart.layers.iter().zip(paints) {
        let c = p.rgba();
        // A layer that draws nothing gets no legend entry.
        let drawable = |l: &Layer| match l {
            Layer::RefLine(r) => chart.y.usable(r.y),
            _ => l
                .extent_points()
                .iter()
                .any(|&(x, y)| chart.x.usable(x) && chart.y.usable(y)),
        };
        if !drawable(l) {
            continue;
        }
        match l {
            Layer::Series(s) => {
                any_exact |= s.points.iter().any(|q| q.interval == Interval::Exact);
                let suffix = n_suffix(
                    s.points
                        .iter()
                        .filter(|q| q.interval != Interval::Exact)
                        .map(|q| q.n),
                );
                let label = with_n(&s.label, &suffix);
                if label.is_empty() {
                    continue;
                }
                // A series of exact values only shows its marker hollow, as drawn.
                let filled = s.points.iter().any(|q| q.interval != Interval::Exact);
                let glyph = if s.join {
                    Glyph::Line {
                        color: c,
                        width: frame::LINE,
                        dashed: false,
                        marker: Some((p.marker, filled)),
                        bar: has_ci(s),
                    }
                } else {
                    Glyph::Marker(p.marker, c, filled)
                };
                out.push(LegendEntry::new(&label, glyph));
            }
            Layer::Curve(cv) if !cv.label.is_empty() => {
                let glyph = Glyph::Line {
                    color: c,
                    width: frame::LINE,
                    dashed: cv.dashed,
                    marker: None,
                    bar: false,
                };
                out.push(LegendEntry::new(&cv.label, glyph));
            }
            Layer::Curves(g) if !g.label.is_empty() => {
                let k = g.curves.len();
                let label = format!("{} ({k} run{})", g.label, if k == 1 { "" } else { "s" });
                let glyph = Glyph::Line {
                    color: c,
                    width: frame::LINE,
                    dashed: false,
                    marker: None,
                    bar: false,
                };
                out.push(LegendEntry::new(&label, glyph));
            }
            Layer::Band(b) if !b.label.is_empty() || b.n > 0 => {
                let label = with_n(&b.label, &n_suffix(std::iter::once(b.n)));
                out.push(LegendEntry::new(&label, Glyph::Patch(band_color(c))));
            }
            Layer::RefLine(r) if !r.label.is_empty() => {
                let glyph = Glyph::Line {
                    color: c,
                    width: frame::LINE,
                    dashed: true,
                    marker: None,
                    bar: false,
                };
                out.push(LegendEntry::new(&r.label, glyph));
            }
            Layer::HInterval(hi) if !hi.label.is_empty() || hi.n > 0 => {
                let label = with_n(&hi.label, &n_suffix(std::iter::once(hi.n)));
                out.push(LegendEntry::new(&label, Glyph::HInterval(c)));
            }
            _ => {}
        }
    }
    let black = BLACK.to_rgba();
    for k in &chart.keys {
        let line = |label: &str, dashed: bool| {
            LegendEntry::new(
                label,
                Glyph::Line {
                    color: black,
                    width: frame::LINE,
                    dashed,
                    marker: None,
                    bar: false,
                },
            )
        };
        out.push(match k {
            Key::Line(l) => line(l, false),
            Key::Dashed(l) => line(l, true),
            Key::Interval(l) => LegendEntry::new(l, Glyph::HInterval(black)),
            Key::Patch(l) => LegendEntry::new(l, Glyph::Patch(band_color(black))),
        });
    }
    if any_exact {
        out.push(LegendEntry::new(
            "hollow: exact (one deterministic run)",
            Glyph::Marker(Marker::Circle, BLACK.to_rgba(), false),
        ));
    }
    if !chart.note.is_empty() {
        out.push(LegendEntry::new(&chart.note, Glyph::None));
    }
    out
}

pub(super) fn band_color(c: RGBAColor) -> RGBAColor {
    RGBAColor(c.0, c.1, c.2, 0.22)
}
