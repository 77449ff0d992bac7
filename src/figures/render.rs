//! The one way a figure reaches a file: a [`Renderable`] draws itself on any plotters
//! backend; [`render`] runs it on the bitmap backend (encoded as PNG) or the SVG backend,
//! chosen by the path's extension, and writes the bytes atomically.

use std::path::Path;

use image::ImageEncoder;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::font::ensure_font;
use super::{FigureError, write_atomic};

/// A figure of known pixel size that can draw itself on any plotters backend.
pub(crate) trait Renderable {
    /// Width and height in pixels.
    fn size(&self) -> (u32, u32);
    /// Draws the whole figure on `root` (which is `size()` large).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError>;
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

/// A plotters drawing error as a [`FigureError`].
pub(crate) fn draw_err<E: std::error::Error + Send + Sync>(
    e: DrawingAreaErrorKind<E>,
) -> FigureError {
    FigureError::Draw(e.to_string())
}

/// Draws `figure` into a PNG or SVG file (by `path`'s extension), written atomically.
pub(crate) fn render<R: Renderable>(figure: &R, path: &Path) -> Result<(), FigureError> {
    let format = ImageFormat::from_path(path)?;
    ensure_font()?;
    let (w, h) = figure.size();
    match format {
        ImageFormat::Png => {
            let mut buf = vec![255u8; w as usize * h as usize * 3];
            {
                let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
                figure.draw(&root)?;
                root.present().map_err(draw_err)?;
            }
            let mut bytes = Vec::new();
            image::codecs::png::PngEncoder::new(&mut bytes)
                .write_image(&buf, w, h, image::ColorType::Rgb8)
                .map_err(|e| FigureError::Encode(e.to_string()))?;
            write_atomic(path, &bytes)
        }
        ImageFormat::Svg => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
                figure.draw(&root)?;
                root.present().map_err(draw_err)?;
            }
            // plotters-svg 0.3 writes the invalid MIME type "data:png"; strict SVG readers
            // (librsvg, Inkscape) need "data:image/png".
            let svg = svg.replace("href=\"data:png;base64,", "href=\"data:image/png;base64,");
            write_atomic(path, svg.as_bytes())
        }
    }
}
