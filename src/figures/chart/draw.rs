//! The renderer of [`Chart`]: after [`Plan`], draws with plotters' chart builder — bands (`Polygon`), reference lines (`DashedLineSeries`), curves
//! (`LineSeries`), error bars (paths; `ErrorBar` for horizontal intervals), markers, and the
//! legend (`configure_series_labels`) right of the plot.

use std::path::Path;

use plotters::coord::Shift;
use plotters::coord::ranged1d::Ranged;
use plotters::element::{Polygon, Text};
use plotters::prelude::*;
use plotters::style::RGBAColor;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::super::FigureError;
use super::super::font::ensure_font;
use super::super::print::px;
use super::super::render::{Renderable, draw_err, render};
use super::super::text::font;
use super::axis::{AxisPlan, Scale};
use super::frame::{self, LINE, PAD, THIN};
use super::keyed::Keyed;
use super::layer::{Interval, Layer, Series};
use super::legend;
use super::plan::{Plan, band_color};
use super::style::{Marker, Paint};
use super::{Chart, check_size};

/// Points above which a curve is drawn one pixel wide (see `Layer::Curves`).
const DENSE_CURVE: usize = 400;

/// Radius of point markers (px) and width of error-bar caps (px).
const MARKER_R: i32 = px(2.2);
const CAP_W: u32 = px(4.4) as u32;
/// Cap height of a horizontal interval (px); `ErrorBar` also draws a ring of half this
/// radius at the estimate, which the estimate's marker covers.
const H_CAP_W: u32 = px(5.0) as u32;

pub(super) fn write(chart: &Chart, path: &Path) -> Result<(), FigureError> {
    super::super::render::ImageFormat::from_path(path)?;
    check_size(chart.size)?;
    // Layout measures text: the embedded font must be registered first.
    ensure_font()?;
    let plan = Plan::new(chart)?;
    render(&ChartFigure { chart, plan }, path)
}

struct ChartFigure<'a> {
    chart: &'a Chart,
    plan: Plan,
}

impl Renderable for ChartFigure<'_> {
    fn size(&self) -> (u32, u32) {
        self.chart.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError> {
        root.fill(&WHITE).map_err(draw_err)?;
        let area = frame::titles(root, &self.chart.title, &self.chart.subtitle)?;
        let (w, _) = area.dim_in_pixel();
        let (area, side) = area.split_horizontally(w as i32 - self.plan.right);
        legend::draw(&side, &self.plan.legend, frame::PLOT_TOP)?;
        let Some((x, y)) = &self.plan.axes else {
            return self.no_data(root, &area);
        };
        let lin = |a: &AxisPlan| Keyed::linear(a.lo, a.hi, a.major_values(), a.minor.clone());
        let log = |a: &AxisPlan| Keyed::log(a.lo, a.hi, a.major_values(), a.minor.clone());
        match (x.scale, y.scale) {
            (Scale::Linear, Scale::Linear) => self.draw_on(root, &area, lin(x), lin(y)),
            (Scale::Linear, Scale::Log) => self.draw_on(root, &area, lin(x), log(y)),
            (Scale::Log, Scale::Linear) => self.draw_on(root, &area, log(x), lin(y)),
            (Scale::Log, Scale::Log) => self.draw_on(root, &area, log(x), log(y)),
        }
    }
}

type Ctx<'a, DB, X, Y> = ChartContext<'a, DB, Cartesian2d<Keyed<X>, Keyed<Y>>>;

impl ChartFigure<'_> {
    fn builder<'a, 'b, DB: DrawingBackend>(
        &self,
        area: &'a DrawingArea<DB, Shift>,
    ) -> ChartBuilder<'a, 'b, DB> {
        let mut b = ChartBuilder::on(area);
        b.margin_top(frame::PLOT_TOP)
            .margin_left(PAD)
            .margin_bottom(PAD / 2)
            .margin_right(PAD / 2)
            .x_label_area_size(self.plan.x_area)
            .y_label_area_size(self.plan.y_area);
        b
    }

    /// Axes, labels and "no data" in the middle of an empty frame.
    fn no_data<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<(), FigureError> {
        let (x, y) = (
            AxisPlan::empty(&self.chart.x),
            AxisPlan::empty(&self.chart.y),
        );
        let mut chart = self
            .builder(area)
            .build_cartesian_2d(
                Keyed::linear(0.0, 1.0, Vec::new(), Vec::new()),
                Keyed::linear(0.0, 1.0, Vec::new(), Vec::new()),
            )
            .map_err(draw_err)?;
        frame::mesh(&mut chart, &x, &y)?;
        let style = font(frame::TITLE)
            .color(&RGBColor(120, 120, 120))
            .pos(Pos::new(HPos::Center, VPos::Center));
        chart
            .draw_series(std::iter::once(Text::new("no data", (0.5, 0.5), style)))
            .map_err(draw_err)?;
        frame::close(root, &chart)
    }

    fn draw_on<DB: DrawingBackend, X, Y>(
        &self,
        root: &DrawingArea<DB, Shift>,
        area: &DrawingArea<DB, Shift>,
        xs: Keyed<X>,
        ys: Keyed<Y>,
    ) -> Result<(), FigureError>
    where
        X: Ranged<ValueType = f64>,
        Y: Ranged<ValueType = f64>,
    {
        let Some((xp, yp)) = &self.plan.axes else {
            return Ok(());
        };
        let mut chart = self
            .builder(area)
            .build_cartesian_2d(xs, ys)
            .map_err(draw_err)?;
        frame::mesh(&mut chart, xp, yp)?;
        let plot_w = chart.plotting_area().dim_in_pixel().0 as i32;
        let layers = &self.chart.layers;
        let ctx = Layers {
            x: xp,
            y: yp,
            plot_w: plot_w as f64,
            many_curves: layers
                .iter()
                .map(|l| match l {
                    Layer::Curves(g) => g.curves.len(),
                    _ => 0,
                })
                .sum::<usize>()
                > 10,
        };
        // Bands under everything, then lines, then points and intervals on top.
        for pass in 0..3 {
            for (k, l) in layers.iter().enumerate() {
                let paint = self.plan.paints[k];
                match (pass, l) {
                    (0, Layer::Band(_))
                    | (1, Layer::RefLine(_) | Layer::Curve(_) | Layer::Curves(_)) => {
                        ctx.draw_layer(&mut chart, l, paint, 0.0)?
                    }
                    (2, Layer::Series(_) | Layer::HInterval(_)) => {
                        ctx.draw_layer(&mut chart, l, paint, self.plan.dodge[k])?
                    }
                    _ => {}
                }
            }
        }
        frame::close(root, &chart)
    }
}

/// Drawing of layers on planned axes.
struct Layers<'a> {
    x: &'a AxisPlan,
    y: &'a AxisPlan,
    plot_w: f64,
    many_curves: bool,
}

impl Layers<'_> {
    /// The drawable runs of a polyline (split where a point cannot be drawn).
    fn runs(&self, pts: impl Iterator<Item = (f64, f64)>) -> Vec<Vec<(f64, f64)>> {
        let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
        let mut cur = Vec::new();
        for (x, y) in pts {
            match (self.x.t(x), self.y.t(y)) {
                (Some(a), Some(b)) => cur.push((a, b)),
                _ if !cur.is_empty() => out.push(std::mem::take(&mut cur)),
                _ => {}
            }
        }
        if !cur.is_empty() {
            out.push(cur);
        }
        out
    }

    fn polyline<DB: DrawingBackend, X, Y>(
        &self,
        chart: &mut Ctx<'_, DB, X, Y>,
        run: Vec<(f64, f64)>,
        style: ShapeStyle,
        dashed: bool,
    ) -> Result<(), FigureError>
    where
        X: Ranged<ValueType = f64>,
        Y: Ranged<ValueType = f64>,
    {
        if run.len() == 1 {
            // An isolated point (between two gaps) stays visible as a dot.
            let r = (style.stroke_width as i32 + 2).max(px(1.0));
            chart
                .draw_series(std::iter::once(Circle::new(
                    run[0],
                    r,
                    style.color.filled(),
                )))
                .map_err(draw_err)?;
        } else if dashed {
            chart
                .draw_series(DashedLineSeries::new(
                    run,
                    px(3.5) as u32,
                    px(2.0) as u32,
                    style,
                ))
                .map_err(draw_err)?;
        } else {
            chart
                .draw_series(LineSeries::new(run, style))
                .map_err(draw_err)?;
        }
        Ok(())
    }

    fn draw_layer<DB: DrawingBackend, X, Y>(
        &self,
        chart: &mut Ctx<'_, DB, X, Y>,
        layer: &Layer,
        paint: Paint,
        dodge_px: f64,
    ) -> Result<(), FigureError>
    where
        X: Ranged<ValueType = f64>,
        Y: Ranged<ValueType = f64>,
    {
        let c = paint.rgba();
        match layer {
            Layer::Band(b) => {
                for run in self.band_runs(&b.points) {
                    chart
                        .draw_series(std::iter::once(Polygon::new(run, band_color(c).filled())))
                        .map_err(draw_err)?;
                }
            }
            Layer::RefLine(r) => {
                if let Some(y) = self.y.t(r.y) {
                    let run = vec![(self.x.lo, y), (self.x.hi, y)];
                    self.polyline(chart, run, c.stroke_width(LINE), true)?;
                }
            }
            Layer::Curve(cv) => {
                for run in self.runs(cv.points.iter().copied()) {
                    self.polyline(chart, run, c.stroke_width(LINE), cv.dashed)?;
                }
            }
            Layer::Curves(g) => {
                let (color, width) = if self.many_curves {
                    (RGBAColor(c.0, c.1, c.2, 0.75), THIN)
                } else {
                    (c, LINE)
                };
                for curve in &g.curves {
                    // A wide line's joins overshoot at sharp reversals, far past the data on a
                    // dense oscillating curve (an undamped explicit beam drew spikes outside the
                    // frame): such curves are drawn one pixel wide.
                    let width = if curve.len() > DENSE_CURVE { 1 } else { width };
                    for run in self.runs(curve.iter().copied()) {
                        self.polyline(chart, run, color.stroke_width(width), false)?;
                    }
                }
            }
            Layer::Series(s) => self.series(chart, s, paint, dodge_px)?,
            Layer::HInterval(h) => {
                let (Some(y), Some(x)) = (self.y.t(h.y), self.x.t(h.x)) else {
                    return Ok(());
                };
                let lo = self.x.t_clamped(h.low).unwrap_or(x);
                let hi = self.x.t_clamped(h.high).unwrap_or(x);
                chart
                    .draw_series(std::iter::once(ErrorBar::new_horizontal(
                        y,
                        lo,
                        x,
                        hi,
                        c.stroke_width(LINE),
                        H_CAP_W,
                    )))
                    .map_err(draw_err)?;
                chart
                    .draw_series(std::iter::once(Marker::Circle.at(
                        (x, y),
                        H_CAP_W as i32 / 2 + 1,
                        c,
                        true,
                    )))
                    .map_err(draw_err)?;
            }
        }
        Ok(())
    }

    /// Closed polygons (upper edge forward, lower edge back) of the drawable runs of a band.
    fn band_runs(&self, pts: &[(f64, f64, f64)]) -> Vec<Vec<(f64, f64)>> {
        let mut out = Vec::new();
        let mut cur: Vec<(f64, f64, f64)> = Vec::new();
        for &(x, lo, hi) in pts {
            match (self.x.t(x), self.y.t_clamped(lo), self.y.t_clamped(hi)) {
                (Some(a), Some(l), Some(h)) if lo.is_finite() && hi.is_finite() => {
                    cur.push((a, l, h))
                }
                _ => out.push(std::mem::take(&mut cur)),
            }
        }
        out.push(cur);
        out.into_iter()
            .filter(|r| r.len() >= 2)
            .map(|r| {
                let mut poly: Vec<(f64, f64)> = r.iter().map(|&(x, _, h)| (x, h)).collect();
                poly.extend(r.iter().rev().map(|&(x, l, _)| (x, l)));
                poly
            })
            .collect()
    }

    fn series<DB: DrawingBackend, X, Y>(
        &self,
        chart: &mut Ctx<'_, DB, X, Y>,
        s: &Series,
        paint: Paint,
        dodge_px: f64,
    ) -> Result<(), FigureError>
    where
        X: Ranged<ValueType = f64>,
        Y: Ranged<ValueType = f64>,
    {
        let c = paint.rgba();
        let shift = |x: f64| self.x.shift(x, dodge_px, self.plot_w);
        let mut pts: Vec<_> = s.points.iter().filter(|p| p.x.is_finite()).collect();
        pts.sort_by(|a, b| a.x.total_cmp(&b.x));
        if s.join {
            for run in self.runs(pts.iter().map(|p| (p.x, p.y))) {
                let run = run.into_iter().map(|(x, y)| (shift(x), y)).collect();
                self.polyline(chart, run, c.stroke_width(LINE), false)?;
            }
        }
        for p in &pts {
            let (Some(x), Some(y)) = (self.x.t(p.x), self.y.t(p.y)) else {
                continue;
            };
            let x = shift(x);
            if let Interval::Ci { low, high } = p.interval {
                let lo = self.y.t_clamped(low).unwrap_or(y);
                let hi = self.y.t_clamped(high).unwrap_or(y);
                // The bar and its caps as paths: plotters' `ErrorBar` always draws a circle
                // at the mean, which would show around square and triangular markers.
                let half = 0.5 * CAP_W as f64;
                let (xa, xb) = (
                    self.x.shift(x, -half, self.plot_w),
                    self.x.shift(x, half, self.plot_w),
                );
                let style = c.stroke_width(LINE);
                let mut paths = vec![vec![(x, lo.min(y)), (x, hi.max(y))]];
                for end in [lo, hi] {
                    if end != y {
                        paths.push(vec![(xa, end), (xb, end)]);
                    }
                }
                chart
                    .draw_series(paths.into_iter().map(|p| PathElement::new(p, style)))
                    .map_err(draw_err)?;
            }
            let filled = p.interval != Interval::Exact;
            let r = if filled { MARKER_R } else { MARKER_R + 1 };
            chart
                .draw_series(std::iter::once(paint.marker.at((x, y), r, c, filled)))
                .map_err(draw_err)?;
        }
        Ok(())
    }
}
