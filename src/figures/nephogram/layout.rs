//! Pixel layout of a nephogram panel: title lines, the plot keeping the domain's aspect
//! ratio, the label areas measured with the embedded font, and the colour bar at the right
//! (when the plot is tall enough) or below.

use super::super::print;
use super::super::text::{fmt_tick, text_size};
use super::super::{Field2D, FigureError};
use super::LengthUnit;
use super::colorbar::bar_scaling;
use super::panel::length_scale;

pub(crate) const MIN_WIDTH: u32 = 200;
pub(crate) const MAX_WIDTH: u32 = 8000;
pub(crate) const MAX_HEIGHT: i32 = 20_000;

/// A pixel rectangle: top-left corner and size.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Rect {
    pub(crate) x: i32,
    pub(crate) y: i32,
    pub(crate) w: i32,
    pub(crate) h: i32,
}

/// Where a panel's colour bar goes.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Bar {
    None,
    Right(Rect),
    Bottom(Rect),
}

/// Pixel layout of one panel, relative to its top-left corner.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PanelLayout {
    pub(crate) height: i32,
    pub(crate) base: f64,
    pub(crate) title_y: Option<i32>,
    pub(crate) subtitle_y: Option<i32>,
    pub(crate) plot: Rect,
    pub(crate) ylab: i32,
    pub(crate) xlab: i32,
    pub(crate) bar: Bar,
    pub(crate) bar_lab: i32,
}

/// Sizes of the label areas (tick labels plus axis title), measured with the font.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Areas {
    pub(crate) ylab: i32,
    pub(crate) xlab: i32,
    pub(crate) bar_right: i32,
    pub(crate) bar_bottom: i32,
}

pub(crate) fn check_width(w: u32) -> Result<(), FigureError> {
    if (MIN_WIDTH..=MAX_WIDTH).contains(&w) {
        Ok(())
    } else {
        Err(FigureError::InvalidOptions(format!(
            "width_px = {w} outside {MIN_WIDTH}..={MAX_WIDTH}"
        )))
    }
}

/// Base text size (px) of a figure `width` px wide, printed a column wide
/// (`figures::print`): its tick labels (0.85 × base) are 7 pt at 85 mm. An image narrower
/// than a column at 300 dpi (a preview, not for print) keeps width/55.
pub(crate) fn base_font(width: i32) -> f64 {
    let column = print::mm_px(print::SINGLE_COLUMN_MM) as f64;
    if (width as f64) < column {
        return (width as f64 / 55.0).clamp(11.0, 48.0);
    }
    let at_column = print::pt(print::MIN_FONT_PT) / 0.85;
    (at_column * width as f64 / column).clamp(11.0, 80.0)
}

pub(crate) fn tick_len(base: f64) -> i32 {
    ((0.3 * base).round() as i32).max(3)
}

pub(crate) fn aspect(field: &Field2D) -> f64 {
    field.ny as f64 / field.nx as f64
}

/// Width of the widest likely tick label on an axis lo..hi with about `n` ticks.
fn widest_tick(lo: f64, hi: f64, n: usize, size: f64) -> i32 {
    let step = (hi - lo) / n as f64;
    [
        lo,
        hi,
        0.5 * (lo + hi),
        lo + step,
        hi - step,
        lo + 0.5 * step,
    ]
    .iter()
    .map(|&v| text_size(&fmt_tick(v, step), size).0)
    .max()
    .unwrap_or(0)
}

impl Areas {
    /// Label areas of a panel showing `field` with a colour bar over `range`.
    pub(crate) fn measure(base: f64, field: &Field2D, unit: LengthUnit, range: (f64, f64)) -> Self {
        let (bar_right, bar_bottom) = Self::bar(base, range);
        Self {
            bar_right,
            bar_bottom,
            ..Self::axes(base, field, unit)
        }
    }

    /// Label areas of a panel without colour bar.
    pub(crate) fn axes(base: f64, field: &Field2D, unit: LengthUnit) -> Self {
        let tick = tick_len(base) as f64;
        let desc = 1.3 * 0.95 * base;
        let text_h = 1.1 * 0.85 * base;
        let (scale, _) = length_scale(unit, field);
        let (_, _, y0, y1) = field.extent();
        let ylabels = widest_tick(y0 * scale, y1 * scale, 5, 0.85 * base);
        Self {
            ylab: (ylabels as f64 + 2.0 * tick + 0.5 * base + desc).round() as i32,
            xlab: (2.0 * tick + text_h + 0.4 * base + desc).round() as i32,
            bar_right: 0,
            bar_bottom: 0,
        }
    }

    /// Label widths of a vertical (right) and a horizontal (bottom) colour bar.
    pub(crate) fn bar(base: f64, range: (f64, f64)) -> (i32, i32) {
        let tick = tick_len(base) as f64;
        let desc = 1.3 * 0.95 * base;
        let text_h = 1.1 * 0.85 * base;
        let (lo, hi, _) = bar_scaling(range);
        let blabels = widest_tick(lo, hi, 6, 0.85 * base);
        (
            (blabels as f64 + 2.0 * tick + 0.6 * base + desc).round() as i32,
            (2.0 * tick + text_h + 0.4 * base + desc).round() as i32,
        )
    }
}

impl PanelLayout {
    /// Layout of a panel `width` px wide; `areas` are its label areas, `with_bar` whether it
    /// carries its own colour bar.
    pub(crate) fn new(
        width: i32,
        base: f64,
        aspect: f64,
        (has_title, has_sub): (bool, bool),
        areas: Areas,
        with_bar: bool,
    ) -> Result<Self, FigureError> {
        let px = |f: f64| (f * base).round() as i32;
        let pad = px(0.6);
        let mut y = pad;
        let title_y = has_title.then_some(y);
        if has_title {
            y += px(1.25 * 1.45);
        }
        let subtitle_y = has_sub.then_some(y);
        if has_sub {
            y += px(1.4);
        }
        let top = y + px(0.5);
        let (ylab, xlab) = (areas.ylab, areas.xlab);
        let bar_thick = px(1.1);
        let bar_gap = px(1.2);
        // Fits the plot into `avail` px keeping the aspect ratio: (w, h, slack).
        let fit = |avail: i32| -> Result<(i32, i32, i32), FigureError> {
            if avail < 16 {
                return Err(FigureError::InvalidOptions(format!(
                    "image width {width} px leaves no room for the plot"
                )));
            }
            let mut w = avail;
            let mut h = (w as f64 * aspect).round() as i32;
            let max_h = 2 * width.max(400);
            if h > max_h {
                h = max_h;
                w = ((h as f64 / aspect).round() as i32).clamp(4, avail);
            }
            let h = h.max(4);
            Ok((w, h, (avail - w) / 2))
        };
        // Right colour bar if the plot is tall enough, else a horizontal one below.
        if with_bar {
            let avail = width - pad - ylab - bar_gap - bar_thick - areas.bar_right - pad;
            let (w, h, slack) = fit(avail)?;
            if h as f64 >= 11.0 * base {
                let plot = Rect {
                    x: pad + ylab + slack,
                    y: top,
                    w,
                    h,
                };
                let bar = Rect {
                    x: plot.x + w + bar_gap,
                    y: top,
                    w: bar_thick,
                    h,
                };
                return Ok(Self {
                    height: top + h + xlab + pad,
                    base,
                    title_y,
                    subtitle_y,
                    plot,
                    ylab,
                    xlab,
                    bar: Bar::Right(bar),
                    bar_lab: areas.bar_right,
                });
            }
        }
        let avail = width - pad - ylab - px(1.5) - pad;
        let (w, h, slack) = fit(avail)?;
        let plot = Rect {
            x: pad + ylab + slack,
            y: top,
            w,
            h,
        };
        let mut height = top + h + xlab + pad;
        let mut bar = Bar::None;
        if with_bar {
            let bw = ((0.7 * w as f64).round() as i32).max(px(12.0).min(w));
            let r = Rect {
                x: plot.x + (w - bw) / 2,
                y: top + h + xlab + px(0.3),
                w: bw,
                h: bar_thick,
            };
            height = r.y + r.h + areas.bar_bottom + pad;
            bar = Bar::Bottom(r);
        }
        if height > MAX_HEIGHT {
            return Err(FigureError::InvalidOptions(format!(
                "figure would be {height} px high (at most {MAX_HEIGHT})"
            )));
        }
        Ok(Self {
            height,
            base,
            title_y,
            subtitle_y,
            plot,
            ylab,
            xlab,
            bar,
            bar_lab: areas.bar_bottom,
        })
    }
}
