//! Study charts (SPEC §6, §7) on plotters' chart builder: a plain-data description
//! ([`Chart`]: title, two [`Axis`], [`Layer`]s) and its renderer ([`Chart::write`]), plus the
//! strip plot of values per group ([`StripChart`]) and the log–log power-law fit of
//! convergence plots ([`PowerFit`]).
//!
//! Every chart is PNG, or SVG when the path ends in `.svg`, in the embedded font. The legend
//! sits in a column right of the plot (it never covers data) and states n for every
//! interval. Non-finite values (and values ≤ 0 on a log axis) are skipped, never drawn; with
//! nothing drawable the chart is still written with its title, axis labels and "no data".

mod axis;
mod draw;
mod fit;
mod frame;
mod keyed;
mod layer;
mod legend;
mod plan;
mod strip;
mod style;

use std::path::Path;

pub use axis::{Axis, Scale};
pub use fit::{PowerFit, convergence_layers};
pub use layer::{
    Band, Color, Curve, CurveGroup, HInterval, Interval, Layer, Point, RefLine, Series,
};
pub use strip::{StripChart, StripGroup};

use super::FigureError;

/// Default chart size (px): 140 mm × 90 mm at 300 dpi (`figures::print`).
pub const DEFAULT_SIZE: (u32, u32) = (
    super::print::mm_px(super::print::CHART_WIDTH_MM),
    super::print::mm_px(super::print::CHART_HEIGHT_MM),
);

/// A chart: title lines, two axes and the layers drawn on them.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    /// Title line; empty: none.
    pub title: String,
    /// Second, smaller title line (e.g. the study, the grid point); empty: none.
    pub subtitle: String,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// Layers, in legend order (bands are drawn first, then lines, then points).
    pub layers: Vec<Layer>,
    /// Legend lines that explain a kind of mark shared by several layers (e.g. "logistic fit"
    /// for the unlabelled fit curves of every series), drawn in black after the layers'.
    pub keys: Vec<Key>,
    /// A last legend line without glyph (e.g. "error bars: 95 % CI"); empty: none.
    pub note: String,
    /// Size in pixels (width 300..=8000, height 200..=8000).
    pub size: (u32, u32),
}

impl Chart {
    /// An empty chart of the default size.
    pub fn new(title: impl Into<String>, x: Axis, y: Axis) -> Self {
        Self {
            title: title.into(),
            subtitle: String::new(),
            x,
            y,
            layers: Vec::new(),
            keys: Vec::new(),
            note: String::new(),
            size: DEFAULT_SIZE,
        }
    }

    /// The chart with one more layer.
    pub fn with(mut self, layer: Layer) -> Self {
        self.layers.push(layer);
        self
    }

    /// The chart with the given subtitle.
    pub fn subtitled(mut self, subtitle: impl Into<String>) -> Self {
        self.subtitle = subtitle.into();
        self
    }

    /// Draws the chart to `path` (PNG or SVG by extension), written atomically.
    pub fn write(&self, path: &Path) -> Result<(), FigureError> {
        draw::write(self, path)
    }
}

/// A legend line for a kind of mark (see [`Chart::keys`]).
#[derive(Debug, Clone, PartialEq)]
pub enum Key {
    /// A solid line.
    Line(String),
    /// A dashed line.
    Dashed(String),
    /// A horizontal interval with caps and a central marker.
    Interval(String),
    /// A filled patch.
    Patch(String),
}

/// Checks a figure size.
pub(crate) fn check_size((w, h): (u32, u32)) -> Result<(), FigureError> {
    if (300..=8000).contains(&w) && (200..=8000).contains(&h) {
        Ok(())
    } else {
        Err(FigureError::InvalidOptions(format!(
            "chart size {w} × {h} px outside 300..=8000 × 200..=8000"
        )))
    }
}
