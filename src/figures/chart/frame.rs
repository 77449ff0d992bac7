//! What every chart shares around its plot: title lines, label-area sizes measured with the
//! embedded font, the mesh (ticks, grid, axis labels) configured once, and the closed frame.

use plotters::coord::Shift;
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::prelude::*;

use super::super::FigureError;
use super::super::print::{self, px};
use super::super::render::draw_err;
use super::super::text::{ellipsize, font, text_size};
use super::axis::AxisPlan;

/// Text sizes (px) and spacing of charts, at their printed size (`figures::print`).
pub(crate) const TITLE: f64 = print::chart::TITLE;
pub(crate) const SUBTITLE: f64 = print::chart::SUBTITLE;
pub(crate) const LABEL: f64 = print::chart::LABEL;
pub(crate) const TICK: f64 = print::chart::TICK;
pub(crate) const SMALL: f64 = print::chart::SMALL;
pub(crate) const PAD: i32 = px(7.0);
pub(crate) const TICK_LEN: i32 = px(2.5);
/// Space between the title lines and the plot's top edge (px).
pub(crate) const PLOT_TOP: i32 = px(5.0);
/// Width of data lines and error bars (px): 1 pt.
pub(crate) const LINE: u32 = px(1.0) as u32;
/// Width of thin lines (dense curves, grid-like marks): 0.5 pt.
pub(crate) const THIN: u32 = px(0.5) as u32;
const GRID: RGBColor = RGBColor(215, 215, 215);
const GRID_MINOR: RGBColor = RGBColor(236, 236, 236);

/// Draws the title and subtitle lines at the top of `root`; returns the area below them.
pub(crate) fn titles<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    subtitle: &str,
) -> Result<DrawingArea<DB, Shift>, FigureError> {
    let w = root.dim_in_pixel().0 as i32 - 2 * PAD;
    let mut area = root.margin(PAD / 2, 0, 0, 0);
    if !title.is_empty() {
        area = area
            .titled(&ellipsize(title, TITLE, w), font(TITLE))
            .map_err(draw_err)?;
    }
    if !subtitle.is_empty() {
        let style = font(SUBTITLE).color(&RGBColor(60, 60, 60));
        area = area
            .titled(&ellipsize(subtitle, SUBTITLE, w), style)
            .map_err(draw_err)?;
    }
    Ok(area)
}

/// Height of the area under the plot: tick marks, `rows_of_ticks` lines of tick labels,
/// the axis label if any.
pub(crate) fn x_area(rows_of_ticks: i32, desc: bool) -> i32 {
    let desc = if desc {
        px(4.0) + text_size("Ag", LABEL).1
    } else {
        0
    };
    TICK_LEN + px(3.0) + rows_of_ticks * text_size("0", TICK).1 + desc + 4
}

/// Width of the area left of the plot for tick labels `labels` and an axis label.
pub(crate) fn y_area<'a>(labels: impl Iterator<Item = &'a str>) -> i32 {
    let wt = labels.map(|s| text_size(s, TICK).0).max().unwrap_or(0);
    TICK_LEN + px(3.0) + wt + px(4.5) + text_size("Ag", LABEL).1 + 4
}

/// How many x tick labels of width `label_w` fit along `len_px`.
pub(crate) fn tick_target(len_px: i32, label_w: i32) -> usize {
    (len_px / (label_w + px(12.0)).max(1)).clamp(2, 10) as usize
}

/// Draws grid, ticks, tick labels and axis labels with plotters' mesh, the labels taken from
/// the axis plans (ticks are the coordinates' key points).
pub(crate) fn mesh<DB: DrawingBackend, X, Y>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    x: &AxisPlan,
    y: &AxisPlan,
) -> Result<(), FigureError>
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let xf = |v: &f64| x.tick_label(*v);
    let yf = |v: &f64| y.tick_label(*v);
    let (wx, hy) = chart.plotting_area().dim_in_pixel();
    let mut mesh = chart.configure_mesh();
    mesh.x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .label_style(font(TICK))
        .axis_desc_style(font(LABEL))
        .bold_line_style(GRID)
        .light_line_style(GRID_MINOR)
        .set_all_tick_mark_size(TICK_LEN);
    if !x.label.is_empty() {
        mesh.x_desc(ellipsize(&x.label, LABEL, wx as i32));
    }
    if !y.label.is_empty() {
        mesh.y_desc(ellipsize(&y.label, LABEL, hy as i32));
    }
    mesh.draw().map_err(draw_err)
}

/// The closed black frame around the plot (plotters draws the left and bottom axes only).
pub(crate) fn close<DB: DrawingBackend, X: Ranged, Y: Ranged>(
    root: &DrawingArea<DB, Shift>,
    chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
) -> Result<(), FigureError> {
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    root.draw(&Rectangle::new(
        [(xr.start, yr.start), (xr.end - 1, yr.end - 1)],
        BLACK.stroke_width(1),
    ))
    .map_err(draw_err)
}
