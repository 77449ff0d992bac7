//! How every figure is printed, in one place: the printed width, the resolution, and the
//! text and line sizes at that width. Figures are drawn at [`DPI`] for a journal page, so one
//! image pixel is 1/300 inch on paper and a size in points maps to pixels by [`px`].
//!
//! - Study charts (`chart`) print at [`CHART_WIDTH_MM`] = 140 mm (a 1.5-column figure; the
//!   legend sits beside the plot), 1654 × 1063 px.
//! - Multi-panel nephograms (`panel_grid`, the paper's figures) print at the full page width
//!   [`DOUBLE_COLUMN_MM`] = 175 mm, 2067 px; single nephograms at [`SINGLE_COLUMN_MM`] = 85 mm.
//!
//! Every text is at least [`MIN_FONT_PT`] = 7 pt at that width (ticks, legends, colour-bar
//! labels); titles are 9 pt, one step above the axis labels, not a headline.

/// Resolution of every raster figure (dots per inch).
pub const DPI: f64 = 300.0;
/// A journal's single column (mm).
pub const SINGLE_COLUMN_MM: f64 = 85.0;
/// The printed width of a study chart (mm): 1.5 columns.
pub const CHART_WIDTH_MM: f64 = 140.0;
/// The printed height of a study chart (mm).
pub const CHART_HEIGHT_MM: f64 = 90.0;
/// A journal's full page width, two columns (mm).
pub const DOUBLE_COLUMN_MM: f64 = 175.0;
/// The smallest text on any figure at its printed width (pt).
pub const MIN_FONT_PT: f64 = 7.0;

/// Pixels of a length of `mm` millimetres at [`DPI`].
pub const fn mm_px(mm: f64) -> u32 {
    (mm / 25.4 * DPI + 0.5) as u32
}

/// Pixels of `pt` points (1/72 inch) at [`DPI`], unrounded (a font size).
pub const fn pt(points: f64) -> f64 {
    points * DPI / 72.0
}

/// Pixels of `pt` points at [`DPI`], rounded (a spacing, a line width, a marker).
pub const fn px(points: f64) -> i32 {
    (points * DPI / 72.0 + 0.5) as i32
}

/// Text sizes of charts (px at [`DPI`]).
pub mod chart {
    use super::pt;
    /// Title line: 9 pt.
    pub const TITLE: f64 = pt(9.0);
    /// Subtitle line: 8 pt.
    pub const SUBTITLE: f64 = pt(8.0);
    /// Axis labels: 8 pt.
    pub const LABEL: f64 = pt(8.0);
    /// Tick labels: 7.5 pt.
    pub const TICK: f64 = pt(7.5);
    /// Legend text: 7.5 pt.
    pub const LEGEND: f64 = pt(7.5);
    /// Small annotations (n over a strip): 7 pt.
    pub const SMALL: f64 = pt(super::MIN_FONT_PT);
}

/// The size (pt) of the smallest text of a figure whose text scale is `base` px per pt·…:
/// what a test checks against [`MIN_FONT_PT`].
pub fn points_of_px(px: f64) -> f64 {
    px * 72.0 / DPI
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn print_geometry() {
        assert_eq!(mm_px(CHART_WIDTH_MM), 1654);
        assert_eq!(mm_px(DOUBLE_COLUMN_MM), 2067);
        assert_eq!(mm_px(SINGLE_COLUMN_MM), 1004);
        // 7 pt at 300 dpi is 29.2 px.
        assert!((pt(7.0) - 29.1667).abs() < 1e-3);
        for s in [chart::TICK, chart::LEGEND, chart::SMALL, chart::LABEL] {
            assert!(points_of_px(s) >= MIN_FONT_PT - 1e-9);
        }
        assert!(chart::TITLE <= pt(9.0));
    }
}
