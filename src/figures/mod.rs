//! Figures: damage and displacement nephograms (PNG or SVG, embedded font, no system
//! font library), paper-style sequences of panels, and legacy VTK output for ParaView.
//!
//! Coordinates are SI (m); y increases upwards in every figure. Lattice values are
//! row-major, index `j * nx + i`, with cell (i, j) centred at `(x0 + i·dx, y0 + j·dx)`.

mod colormap;
mod font;
mod nephogram;
pub mod study;
mod vtk;

pub use crate::common::Field2D;
use std::path::{Path, PathBuf};

pub use colormap::{BACKGROUND_COLOR, ColorMap, NAN_COLOR};
pub use nephogram::{nephogram, sequence};
pub use study::{
    CiPoint, CiSeries, Curve, Group, McSeries, curves, loglog_error, loglog_slope, mc_error,
    metric_vs_m, probability_vs_load, strip_plot,
};
pub use vtk::{VtkFields, VtkLayout, write_vtk};

/// Errors of the figure module (no function of this module panics on bad input).
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// The lattice field is inconsistent (sizes, spacing, origin).
    #[error("invalid field: {0}")]
    InvalidField(String),
    /// The options are unusable (image width, value range, columns, …).
    #[error("invalid figure options: {0}")]
    InvalidOptions(String),
    /// The output path's extension names no supported format.
    #[error("unsupported figure format for {0:?}: use .png or .svg")]
    UnsupportedFormat(PathBuf),
    /// The embedded font could not be registered.
    #[error("the embedded font could not be registered")]
    Font,
    /// The plotting library failed while drawing.
    #[error("drawing failed: {0}")]
    Draw(String),
    /// PNG encoding failed.
    #[error("image encoding failed: {0}")]
    Encode(String),
    /// Writing the output file failed.
    #[error("cannot write {path:?}: {source}")]
    Io {
        /// The file being written.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
}

/// Checks a field's sizes, spacing and origin before drawing it.
pub(crate) fn validate_field(field: &Field2D) -> Result<(), FigureError> {
    let n = validate_grid(
        field.nx,
        field.ny,
        field.dx,
        field.x0,
        field.y0,
        field.present.len(),
    )?;
    if field.values.len() == n {
        Ok(())
    } else {
        Err(FigureError::InvalidField(format!(
            "{} values for {} × {} = {n} cells",
            field.values.len(),
            field.nx,
            field.ny
        )))
    }
}

/// Checks a lattice description; returns the number of cells.
pub(crate) fn validate_grid(
    nx: usize,
    ny: usize,
    dx: f64,
    x0: f64,
    y0: f64,
    present_len: usize,
) -> Result<usize, FigureError> {
    if nx == 0 || ny == 0 {
        return Err(FigureError::InvalidField(format!(
            "empty lattice ({nx} × {ny} cells)"
        )));
    }
    let n = nx
        .checked_mul(ny)
        .ok_or_else(|| FigureError::InvalidField(format!("{nx} × {ny} cells overflow")))?;
    if !(dx.is_finite() && dx > 0.0) {
        return Err(FigureError::InvalidField(format!(
            "spacing dx = {dx} must be finite and > 0"
        )));
    }
    let x1 = x0 + nx as f64 * dx;
    let y1 = y0 + ny as f64 * dx;
    if !(x0.is_finite() && y0.is_finite() && x1.is_finite() && y1.is_finite()) {
        return Err(FigureError::InvalidField(format!(
            "origin ({x0}, {y0}) or extent is not finite"
        )));
    }
    if present_len != 0 && present_len != n {
        return Err(FigureError::InvalidField(format!(
            "{present_len} presence flags for {n} cells"
        )));
    }
    Ok(n)
}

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
    /// Minimum to maximum of the finite values of present points.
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

/// Options of one nephogram (one panel of a [`sequence`]).
#[derive(Debug, Clone, PartialEq)]
pub struct NephogramOptions {
    /// Title, e.g. "damage, M = 5 %, σ = 2 MPa". Empty: no title line.
    pub title: String,
    /// Time in steps Δt, shown as "t = 1200 Δt".
    pub time_steps: Option<u64>,
    /// Time in seconds, shown with an SI prefix ("41.3 µs"). Non-finite: not shown.
    pub time_seconds: Option<f64>,
    /// Colour range.
    pub range: ValueRange,
    /// Colour map.
    pub colormap: ColorMap,
    /// Colour-bar label, e.g. "damage φ" or "uₓ (m)".
    pub colorbar_label: String,
    /// Image width in pixels (200..=8000); the height follows from the domain's aspect
    /// ratio. In a [`sequence`], the first panel's width is the whole figure's width.
    pub width_px: u32,
    /// Axis unit.
    pub length_unit: LengthUnit,
    /// Combination of cells per pixel when downsampling.
    pub downsample: Downsample,
}

impl Default for NephogramOptions {
    fn default() -> Self {
        Self {
            title: String::new(),
            time_steps: None,
            time_seconds: None,
            range: ValueRange::Auto,
            colormap: ColorMap::Turbo,
            colorbar_label: String::new(),
            width_px: 1200,
            length_unit: LengthUnit::Auto,
            downsample: Downsample::Mean,
        }
    }
}

impl NephogramOptions {
    /// Damage map preset: range 0..1, turbo, label "damage φ", max-downsampling.
    pub fn damage(title: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            range: ValueRange::Fixed { min: 0.0, max: 1.0 },
            colormap: ColorMap::Turbo,
            colorbar_label: "damage φ".into(),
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
}

/// Output format, from the path's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ImageFormat {
    Png,
    Svg,
}

impl ImageFormat {
    pub(crate) fn from_path(path: &Path) -> Result<Self, FigureError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase());
        match ext.as_deref() {
            Some("png") => Ok(ImageFormat::Png),
            Some("svg") => Ok(ImageFormat::Svg),
            _ => Err(FigureError::UnsupportedFormat(path.to_path_buf())),
        }
    }
}

/// Writes `bytes` to `path` atomically (crate::common::write_atomic).
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), FigureError> {
    crate::common::write_atomic(path, bytes).map_err(|e| FigureError::Io {
        path: e.path,
        source: e.source,
    })
}
