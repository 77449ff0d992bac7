//! One nephogram with its own colour bar.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::super::font::ensure_font;
use super::super::render::{ImageFormat, Renderable, draw_err, render};
use super::super::{Field2D, FigureError, validate_field};
use super::NephogramOptions;
use super::colorbar::ColorBar;
use super::layout::{Areas, Bar, PanelLayout, aspect, base_font, check_width};
use super::panel::{PanelSpec, draw_panel, subtitle};
use super::raster::{crop, resolve_range};

/// Draws one nephogram of `field` to `path` (PNG or SVG, from the extension).
///
/// The map fills the plot with one colour per lattice cell (pixels are sampled from the
/// lattice, `opts.downsample` combines cells when the image is coarser than the lattice),
/// keeps the shown window's aspect ratio (the crop window's, else the domain's), has axes in
/// mm (or m), a colour bar with ticks and label, the title and subtitle lines, and the
/// outlines. Absent cells are background, non-finite values grey.
pub fn nephogram(field: &Field2D, opts: &NephogramOptions, path: &Path) -> Result<(), FigureError> {
    ImageFormat::from_path(path)?;
    validate_field(field)?;
    check_width(opts.width_px)?;
    ensure_font()?;
    let shown = match &opts.crop {
        Some(w) => crop(field, w)?,
        None => field.clone(),
    };
    let range = resolve_range(opts.range, std::iter::once(&shown))?;
    let width = opts.width_px as i32;
    let base = base_font(width);
    let sub = subtitle(opts, &shown);
    let layout = PanelLayout::new(
        width,
        base,
        aspect(&shown),
        (!opts.title.is_empty(), sub.is_some()),
        Areas::measure(base, &shown, opts.length_unit, range),
        true,
    )?;
    let fig = Single {
        field: &shown,
        opts,
        subtitle: sub,
        range,
        layout,
    };
    render(&fig, path)
}

struct Single<'a> {
    field: &'a Field2D,
    opts: &'a NephogramOptions,
    subtitle: Option<String>,
    range: (f64, f64),
    layout: PanelLayout,
}

impl Renderable for Single<'_> {
    fn size(&self) -> (u32, u32) {
        (self.opts.width_px, self.layout.height.max(1) as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError> {
        root.fill(&WHITE).map_err(draw_err)?;
        let lut = self.opts.colormap.lut();
        let spec = PanelSpec {
            field: self.field,
            title: &self.opts.title,
            subtitle: self.subtitle.clone(),
            unit: self.opts.length_unit,
            downsample: self.opts.downsample,
            outlines: &self.opts.outlines,
            title_scale: 1.25,
        };
        let lay = &self.layout;
        draw_panel(root, (0, 0), lay, &spec, self.range, &lut)?;
        let (r, vertical) = match lay.bar {
            Bar::Right(r) => (r, true),
            Bar::Bottom(r) => (r, false),
            Bar::None => return Ok(()),
        };
        ColorBar {
            r,
            lab: lay.bar_lab,
            vertical,
            range: self.range,
            lut: &lut,
            label: &self.opts.colorbar_label,
            base: lay.base,
        }
        .draw(root)
    }
}
