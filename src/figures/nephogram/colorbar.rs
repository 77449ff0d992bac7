//! The labelled colour bar of a nephogram: the colour ramp as one bitmap, its value axis
//! drawn by plotters' mesh (ticks, labels, the label text with a common power of ten).

use plotters::coord::Shift;
use plotters::element::BitMapElement;
use plotters::prelude::*;

use super::super::FigureError;
use super::super::render::draw_err;
use super::super::text::{fmt_tick, font, superscript};
use super::layout::{Rect, tick_len};
use super::raster::gradient;

/// Colour-bar axis values: the range divided by a common power of ten for very small or
/// very large values, and the exponent (0 if none).
pub(crate) fn bar_scaling((lo, hi): (f64, f64)) -> (f64, f64, i32) {
    let m = lo.abs().max(hi.abs());
    if m > 0.0 && !(1e-3..1e5).contains(&m) {
        let e = m.log10().floor() as i32;
        let f = 10f64.powi(-e);
        if (lo * f).is_finite() && (hi * f).is_finite() && hi * f > lo * f {
            return (lo * f, hi * f, e);
        }
    }
    (lo, hi, 0)
}

/// A black 1 px frame just inside the pixel ranges.
pub(crate) fn frame<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    xr: &std::ops::Range<i32>,
    yr: &std::ops::Range<i32>,
) -> Result<(), FigureError> {
    root.draw(&Rectangle::new(
        [(xr.start, yr.start), (xr.end - 1, yr.end - 1)],
        BLACK.stroke_width(1),
    ))
    .map_err(draw_err)
}

/// One colour bar: the ramp in `r`, `lab` px of labels beside it (right when `vertical`,
/// below otherwise), values `range`, axis label `label`, text sized from `base`.
pub(crate) struct ColorBar<'a> {
    pub(crate) r: Rect,
    pub(crate) lab: i32,
    pub(crate) vertical: bool,
    pub(crate) range: (f64, f64),
    pub(crate) lut: &'a [[u8; 3]],
    pub(crate) label: &'a str,
    pub(crate) base: f64,
}

impl ColorBar<'_> {
    pub(crate) fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), FigureError> {
        let (r, lab, base) = (self.r, self.lab, self.base);
        let size = if self.vertical {
            ((r.w + lab) as u32, r.h as u32)
        } else {
            (r.w as u32, (r.h + lab) as u32)
        };
        let area = root.clone().shrink((r.x, r.y), size);
        let (lo, hi, exp) = bar_scaling(self.range);
        let label = match (exp, self.label.is_empty()) {
            (0, _) => self.label.to_string(),
            (_, true) => format!("×10{}", superscript(exp)),
            (_, false) => format!("{}  [×10{}]", self.label, superscript(exp)),
        };
        let along = if self.vertical { r.h } else { r.w };
        let per = if self.vertical { 2.2 } else { 4.5 };
        let n = (along as f64 / (per * base)).clamp(3.0, 11.0) as usize;
        let step = (hi - lo) / n as f64;
        let fmt = move |v: &f64| fmt_tick(*v, step);
        let mut b = ChartBuilder::on(&area);
        let mut chart = if self.vertical {
            b.right_y_label_area_size(lab)
                .build_cartesian_2d(0f64..1f64, lo..hi)
        } else {
            b.x_label_area_size(lab)
                .build_cartesian_2d(lo..hi, 0f64..1f64)
        }
        .map_err(draw_err)?;
        let (xr, yr) = chart.plotting_area().get_pixel_range();
        let (w, h) = (
            (xr.end - xr.start).max(1) as u32,
            (yr.end - yr.start).max(1) as u32,
        );
        let ramp = BitMapElement::with_owned_buffer(
            (xr.start, yr.start),
            (w, h),
            gradient(w, h, self.lut, self.vertical),
        )
        .ok_or_else(|| FigureError::Draw("bitmap size mismatch".into()))?;
        root.draw(&ramp).map_err(draw_err)?;
        let mut mesh = chart.configure_mesh();
        mesh.disable_mesh()
            .label_style(font(0.85 * base))
            .set_all_tick_mark_size(tick_len(base))
            .axis_desc_style(font(0.95 * base));
        if self.vertical {
            mesh.disable_x_axis().y_labels(n).y_label_formatter(&fmt);
            if !label.is_empty() {
                mesh.y_desc(label.as_str());
            }
        } else {
            mesh.disable_y_axis().x_labels(n).x_label_formatter(&fmt);
            if !label.is_empty() {
                mesh.x_desc(label.as_str());
            }
        }
        mesh.draw().map_err(draw_err)?;
        frame(root, &xr, &yr)
    }
}
