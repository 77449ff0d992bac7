//! Nephograms (SPEC §6, paper Figs 9–17): filled maps of a lattice field with axes in mm, a
//! labelled colour bar, free-text title lines, an optional crop window and outline overlays
//! (a notch drawn apart from the crack); sequences of them with one colour bar; and grids of
//! panels with one colour bar per row, for the paper's multi-panel figures.

mod colorbar;
mod grid;
mod layout;
mod outline;
mod panel;
mod raster;
mod sequence;
mod single;

pub use grid::{Panel, PanelGrid, PanelRow, panel_grid};
pub use outline::{OUTLINE_COLOR, Outline};
pub use sequence::sequence;
pub use single::nephogram;

use super::colormap::ColorMap;

/// How the colour range of a nephogram is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum ValueRange {
    /// Fixed range, e.g. damage 0..1. Values outside are clamped to the end colours.
    Fixed {
        /// Value at the bottom colour.
        min: f64,
        /// Value at the top colour.
        max: f64,
    },
    /// Minimum to maximum of the finite values of present points (of the shown window).
    #[default]
    Auto,
    /// −a..a with a the largest |value| (finite, present): for signed fields.
    SymmetricAuto,
}

/// Unit of the axes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LengthUnit {
    /// Millimetres when the domain is smaller than 5 m, metres otherwise.
    #[default]
    Auto,
    /// Metres.
    Metre,
    /// Millimetres.
    Millimetre,
}

/// How several lattice cells that fall into one image pixel are combined
/// (only matters when the image has fewer pixels than the lattice has cells).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Downsample {
    /// Largest value: keeps one-cell-wide cracks visible in damage maps.
    Max,
    /// Mean value: for smooth signed fields such as displacement.
    #[default]
    Mean,
    /// The value of the middle cell.
    Nearest,
}

/// A crop window in metres: the cells whose centres lie inside are drawn, and the axes
/// span them (e.g. the beam's ligament, the plate's crack region).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// x range (m), lower < upper.
    pub x: (f64, f64),
    /// y range (m), lower < upper.
    pub y: (f64, f64),
}

/// Options of one nephogram (one panel of a [`sequence`]).
#[derive(Debug, Clone, PartialEq)]
pub struct NephogramOptions {
    /// Title, free text (the caller names scene, M, load, seed). Empty: no title line.
    pub title: String,
    /// Subtitle, free text (e.g. "seed 3, t = 41.3 µs"). Empty: the time line from
    /// `time_steps` and `time_seconds`, if any.
    pub subtitle: String,
    /// Time in steps Δt, shown as "t = 1200 Δt" when `subtitle` is empty.
    pub time_steps: Option<u64>,
    /// Time in seconds, shown with an SI prefix ("41.3 µs") when `subtitle` is empty.
    /// Non-finite: not shown.
    pub time_seconds: Option<f64>,
    /// Colour range.
    pub range: ValueRange,
    /// Colour map.
    pub colormap: ColorMap,
    /// Colour-bar label, e.g. "damage φ (-)" or "uₓ (m)".
    pub colorbar_label: String,
    /// Image width in pixels (200..=8000); the height follows from the domain's aspect
    /// ratio. In a [`sequence`], the first panel's width is the whole figure's width.
    pub width_px: u32,
    /// Axis unit.
    pub length_unit: LengthUnit,
    /// Combination of cells per pixel when downsampling.
    pub downsample: Downsample,
    /// Crop window; `None`: the whole lattice.
    pub crop: Option<Window>,
    /// Outlines drawn over the map (e.g. the notch), clipped to the shown window.
    pub outlines: Vec<Outline>,
}

impl Default for NephogramOptions {
    fn default() -> Self {
        Self {
            title: String::new(),
            subtitle: String::new(),
            time_steps: None,
            time_seconds: None,
            range: ValueRange::Auto,
            colormap: ColorMap::Turbo,
            colorbar_label: String::new(),
            width_px: 1200,
            length_unit: LengthUnit::Auto,
            downsample: Downsample::Mean,
            crop: None,
            outlines: Vec::new(),
        }
    }
}

impl NephogramOptions {
    /// Damage map preset: range 0..1, turbo, label "damage φ (-)", max-downsampling.
    pub fn damage(title: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            range: ValueRange::Fixed { min: 0.0, max: 1.0 },
            colormap: ColorMap::Turbo,
            colorbar_label: "damage φ (-)".into(),
            downsample: Downsample::Max,
            ..Self::default()
        }
    }

    /// Signed displacement preset: range symmetric about 0, cool–warm, mean-downsampling.
    pub fn displacement(title: impl Into<String>, label: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            range: ValueRange::SymmetricAuto,
            colormap: ColorMap::CoolWarm,
            colorbar_label: label.into(),
            downsample: Downsample::Mean,
            ..Self::default()
        }
    }

    /// Sets the time in steps and seconds.
    pub fn at_time(mut self, steps: u64, seconds: f64) -> Self {
        self.time_steps = Some(steps);
        self.time_seconds = Some(seconds);
        self
    }

    /// Sets the crop window (m).
    pub fn cropped(mut self, x: (f64, f64), y: (f64, f64)) -> Self {
        self.crop = Some(Window { x, y });
        self
    }

    /// Adds an outline.
    pub fn outlined(mut self, outline: Outline) -> Self {
        self.outlines.push(outline);
        self
    }
}
