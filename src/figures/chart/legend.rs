//! Chart legends: entries with a small glyph, drawn by plotters' series labels
//! (`configure_series_labels`) in a column reserved right of the plot, so a legend never
//! covers data.

use plotters::coord::Shift;
use plotters::element::{Drawable, PointCollection};
use plotters::prelude::*;
use plotters::style::RGBAColor;
use plotters_backend::{BackendCoord, DrawingErrorKind};

use super::super::FigureError;
use super::super::font::FAMILY;
use super::super::print::{self, px};
use super::super::render::draw_err;
use super::super::text::{ellipsize, text_size};
use super::style::Marker;

/// Legend text size (px).
pub(crate) const LEGEND_FONT: f64 = print::chart::LEGEND;
/// Width of the glyph column of the legend (px).
const GLYPH_W: i32 = px(17.0);
/// Inner margin of the legend box (px).
const MARGIN: i32 = px(3.5);
/// Longest legend text (px, 140 pt: about 38 characters at 7.5 pt); longer labels are
/// shortened with "…".
const TEXT_MAX: i32 = px(140.0);
/// Gap between the plot and the legend (px).
pub(crate) const GAP: i32 = px(7.0);
/// A glyph's geometry, designed on a 40-unit glyph column, in pixels.
const fn g(v: i32) -> i32 {
    v * GLYPH_W / 40
}

/// The small picture before a legend text.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Glyph {
    /// A line, optionally dashed, with an optional marker (shape, filled) and error bar.
    Line {
        color: RGBAColor,
        width: u32,
        dashed: bool,
        marker: Option<(Marker, bool)>,
        bar: bool,
    },
    /// A marker alone (shape, filled).
    Marker(Marker, RGBAColor, bool),
    /// A filled patch (a band).
    Patch(RGBAColor),
    /// A horizontal interval with end caps and a central marker.
    HInterval(RGBAColor),
    /// A short thick horizontal bar (a mean).
    Bar(RGBAColor),
    /// No glyph ("… and 3 more").
    None,
}

/// A glyph at a legend line (plotters passes the left end, vertically centred).
struct GlyphElement {
    at: BackendCoord,
    glyph: Glyph,
}

impl<'a> PointCollection<'a, BackendCoord> for &'a GlyphElement {
    type Point = &'a BackendCoord;
    type IntoIter = std::iter::Once<&'a BackendCoord>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<DB: DrawingBackend> Drawable<DB> for GlyphElement {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        mut points: I,
        b: &mut DB,
        _: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        let Some((x, y)) = points.next() else {
            return Ok(());
        };
        let mid = (x + GLYPH_W / 2 - g(2), y);
        let line = px(1.0) as u32;
        match self.glyph {
            Glyph::Line {
                color,
                width,
                dashed,
                marker,
                bar,
            } => {
                let style = color.stroke_width(width);
                let segs: &[(i32, i32)] = if dashed {
                    &[(0, 9), (14, 23), (28, 36)]
                } else {
                    &[(0, 36)]
                };
                for &(a, c) in segs {
                    b.draw_line((x + g(a), y), (x + g(c), y), &style)?;
                }
                if bar {
                    b.draw_line(
                        (mid.0, y - g(8)),
                        (mid.0, y + g(8)),
                        &color.stroke_width(line),
                    )?;
                }
                if let Some((m, filled)) = marker {
                    m.draw_on(b, mid, g(5), color, filled)?;
                }
                Ok(())
            }
            Glyph::Marker(m, color, filled) => m.draw_on(b, mid, g(6), color, filled),
            Glyph::Patch(color) => {
                b.draw_rect((x + g(2), y - g(7)), (x + g(34), y + g(7)), &color, true)
            }
            Glyph::HInterval(color) => {
                let s = color.stroke_width(line);
                b.draw_line((x + g(4), y), (x + g(32), y), &s)?;
                b.draw_line((x + g(4), y - g(6)), (x + g(4), y + g(6)), &s)?;
                b.draw_line((x + g(32), y - g(6)), (x + g(32), y + g(6)), &s)?;
                Marker::Circle.draw_on(b, mid, g(5), color, true)
            }
            Glyph::Bar(color) => b.draw_line(
                (x + g(6), y),
                (x + g(30), y),
                &color.stroke_width(px(1.4) as u32),
            ),
            Glyph::None => Ok(()),
        }
    }
}

/// One legend line.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LegendEntry {
    pub(crate) label: String,
    pub(crate) glyph: Glyph,
}

impl LegendEntry {
    pub(crate) fn new(label: &str, glyph: Glyph) -> Self {
        Self {
            label: ellipsize(label, LEGEND_FONT, TEXT_MAX),
            glyph,
        }
    }
}

/// Width (px) the legend needs right of the plot, the gap included; 0 without entries.
pub(crate) fn width(entries: &[LegendEntry]) -> i32 {
    match entries
        .iter()
        .map(|e| text_size(&e.label, LEGEND_FONT).0)
        .max()
    {
        Some(w) => GAP + 2 * MARGIN + GLYPH_W + w + px(2.0),
        None => 0,
    }
}

/// The entries that fit in `height_px`: when there are too many, the last line says how many
/// were left out.
pub(crate) fn fit(mut entries: Vec<LegendEntry>, height_px: i32) -> Vec<LegendEntry> {
    // plotters lays series labels out at 1.25 × the font size per line.
    let row = (1.25 * LEGEND_FONT).ceil() as i32;
    let max_rows = ((height_px - 2 * MARGIN) / row).max(1) as usize;
    if entries.len() > max_rows {
        let rest = entries.len() + 1 - max_rows;
        entries.truncate(max_rows - 1);
        entries.push(LegendEntry::new(&format!("… and {rest} more"), Glyph::None));
    }
    entries
}

/// Draws `entries` in `area` (the column right of the plot) with plotters' series labels,
/// on a chart of its own: plotters lays series labels out inside a chart's plotting area
/// (it clamps them to it), so the legend gets its own chart beside the plot's.
/// `top` aligns the legend with the plot's top edge.
pub(crate) fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
    top: i32,
) -> Result<(), FigureError> {
    if entries.is_empty() {
        return Ok(());
    }
    let mut chart = ChartBuilder::on(area)
        .margin_top(top)
        .margin_left(GAP - 5)
        .build_cartesian_2d(0f64..1f64, 0f64..1f64)
        .map_err(draw_err)?;
    for e in entries {
        let glyph = e.glyph;
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(draw_err)?
            .label(e.label.as_str())
            .legend(move |at| GlyphElement { at, glyph });
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .legend_area_size(GLYPH_W)
        .margin(MARGIN)
        .label_font((FAMILY, LEGEND_FONT))
        .background_style(WHITE.filled())
        .border_style(RGBColor(170, 170, 170))
        .draw()
        .map_err(draw_err)
}
