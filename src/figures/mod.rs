//! Figures: study charts on plotters' chart builder ([`chart`]), damage and displacement
//! nephograms with crop windows, outlines and multi-panel grids, and legacy VTK output for
//! ParaView. PNG or SVG, in an embedded font (no system font library).
//!
//! Plain data in, files out: this module imports only [`crate::common`] and knows nothing
//! of studies, records or scenes. Coordinates are SI (m); y increases upwards in every
//! figure. Lattice values are row-major, index `j * nx + i`, with cell (i, j) centred at
//! `(x0 + i·dx, y0 + j·dx)`. No function panics on bad input; every file is written
//! atomically.

pub mod chart;
mod colormap;
mod font;
mod nephogram;
pub mod print;
mod render;
mod text;
mod vtk;

pub use crate::common::Field2D;
use std::path::{Path, PathBuf};

pub use colormap::{BACKGROUND_COLOR, ColorMap, NAN_COLOR};
pub use nephogram::{
    Downsample, LengthUnit, NephogramOptions, OUTLINE_COLOR, Outline, Panel, PanelGrid, PanelRow,
    ValueRange, Window, nephogram, panel_grid, sequence,
};
pub use vtk::{VtkFields, VtkLayout, write_vtk};

/// Errors of the figure module (no function of this module panics on bad input).
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// The lattice field is inconsistent (sizes, spacing, origin).
    #[error("invalid field: {0}")]
    InvalidField(String),
    /// The options are unusable (image size, value range, crop window, columns, …).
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

/// Writes `bytes` to `path` atomically (crate::common::write_atomic).
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), FigureError> {
    crate::common::write_atomic(path, bytes).map_err(|e| FigureError::Io {
        path: e.path,
        source: e.source,
    })
}
