//! One nephogram panel: title lines, the field as one bitmap in plotters' chart (axes in mm
//! or m from the chart builder's mesh), the outlines over it, and the frame.

use plotters::coord::Shift;
use plotters::element::BitMapElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::super::render::draw_err;
use super::super::text::{fmt_seconds, fmt_tick, font};
use super::super::{Field2D, FigureError};
use super::colorbar::frame;
use super::layout::{PanelLayout, tick_len};
use super::raster::render_field;
use super::{Downsample, LengthUnit, NephogramOptions, Outline};

/// Axis scale and unit name for a field.
pub(crate) fn length_scale(unit: LengthUnit, field: &Field2D) -> (f64, &'static str) {
    let (x0, x1, y0, y1) = field.extent();
    match unit {
        LengthUnit::Metre => (1.0, "m"),
        LengthUnit::Millimetre => (1e3, "mm"),
        LengthUnit::Auto => {
            if (x1 - x0).max(y1 - y0) < 5.0 {
                (1e3, "mm")
            } else {
                (1.0, "m")
            }
        }
    }
}

/// The subtitle of a nephogram: the caller's text, else "t = 1200 Δt = 41.3 µs" (the parts
/// that are known), plus a note when grey non-finite points are shown.
pub(crate) fn subtitle(opts: &NephogramOptions, field: &Field2D) -> Option<String> {
    let secs = opts.time_seconds.filter(|s| s.is_finite());
    let line = if !opts.subtitle.is_empty() {
        Some(opts.subtitle.clone())
    } else {
        match (opts.time_steps, secs) {
            (Some(n), Some(s)) => Some(format!("t = {n} Δt = {}", fmt_seconds(s))),
            (Some(n), None) => Some(format!("t = {n} Δt")),
            (None, Some(s)) => Some(format!("t = {}", fmt_seconds(s))),
            (None, None) => None,
        }
    };
    let has_nan = field
        .values
        .iter()
        .enumerate()
        .any(|(k, v)| !v.is_finite() && field.is_present(k));
    match (line, has_nan) {
        (Some(t), true) => Some(format!("{t}   (grey: non-finite)")),
        (Some(t), false) => Some(t),
        (None, true) => Some("grey: non-finite values".into()),
        (None, false) => None,
    }
}

/// What one panel shows.
pub(crate) struct PanelSpec<'a> {
    /// The field (already cropped).
    pub(crate) field: &'a Field2D,
    pub(crate) title: &'a str,
    pub(crate) subtitle: Option<String>,
    pub(crate) unit: LengthUnit,
    pub(crate) downsample: Downsample,
    pub(crate) outlines: &'a [Outline],
    /// Title size over the base text size: 1.25 for a figure's own title, 1 for a panel's
    /// label in a grid (never larger than the grid's title).
    pub(crate) title_scale: f64,
}

/// Draws a panel at `(ox, oy)` of `root` with layout `lay`, colours `range` through `lut`.
pub(crate) fn draw_panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    (ox, oy): (i32, i32),
    lay: &PanelLayout,
    spec: &PanelSpec<'_>,
    range: (f64, f64),
    lut: &[[u8; 3]],
) -> Result<(), FigureError> {
    let (base, p, field) = (lay.base, lay.plot, spec.field);
    let cx = ox + p.x + p.w / 2;
    let top_center = Pos::new(HPos::Center, VPos::Top);
    if let Some(y) = lay.title_y {
        root.draw_text(
            spec.title,
            &font(spec.title_scale * base).pos(top_center),
            (cx, oy + y),
        )
        .map_err(draw_err)?;
    }
    if let (Some(y), Some(text)) = (lay.subtitle_y, &spec.subtitle) {
        root.draw_text(text, &font(0.95 * base).pos(top_center), (cx, oy + y))
            .map_err(draw_err)?;
    }

    let (scale, unit) = length_scale(spec.unit, field);
    let (ex0, ex1, ey0, ey1) = field.extent();
    let (x0, x1, y0, y1) = (ex0 * scale, ex1 * scale, ey0 * scale, ey1 * scale);
    let area = root.clone().shrink(
        (ox + p.x - lay.ylab, oy + p.y),
        ((lay.ylab + p.w) as u32, (p.h + lay.xlab) as u32),
    );
    let mut chart = ChartBuilder::on(&area)
        .x_label_area_size(lay.xlab)
        .y_label_area_size(lay.ylab)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(draw_err)?;
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    let (pw, ph) = (
        (xr.end - xr.start).max(1) as u32,
        (yr.end - yr.start).max(1) as u32,
    );
    // The field is one bitmap of exactly the plot's pixels: plotters has no raster series.
    let pixels = render_field(field, pw, ph, range, lut, spec.downsample);
    let elem = BitMapElement::with_owned_buffer((xr.start, yr.start), (pw, ph), pixels)
        .ok_or_else(|| FigureError::Draw("bitmap size mismatch".into()))?;
    root.draw(&elem).map_err(draw_err)?;

    let nxl = (p.w as f64 / (3.5 * base)).clamp(2.0, 12.0) as usize;
    let nyl = (p.h as f64 / (2.2 * base)).clamp(2.0, 12.0) as usize;
    let xstep = (x1 - x0) / nxl as f64;
    let ystep = (y1 - y0) / nyl as f64;
    let xfmt = move |v: &f64| fmt_tick(*v, xstep);
    let yfmt = move |v: &f64| fmt_tick(*v, ystep);
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(nxl)
        .y_labels(nyl)
        .x_label_formatter(&xfmt)
        .y_label_formatter(&yfmt)
        .label_style(font(0.85 * base))
        .axis_desc_style(font(0.95 * base))
        .set_all_tick_mark_size(tick_len(base))
        .x_desc(format!("x ({unit})"))
        .y_desc(format!("y ({unit})"))
        .draw()
        .map_err(draw_err)?;
    for o in spec.outlines {
        let [r, g, b] = o.color;
        let style = RGBColor(r, g, b).stroke_width(o.width.clamp(1, 20));
        for part in o.clipped((ex0, ex1, ey0, ey1), scale) {
            chart
                .draw_series(std::iter::once(PathElement::new(part, style)))
                .map_err(draw_err)?;
        }
    }
    frame(root, &xr, &yr)
}
