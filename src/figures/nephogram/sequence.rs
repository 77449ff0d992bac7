//! A sequence of nephograms: panels in rows of `columns`, one colour range and one
//! horizontal colour bar under all of them.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::super::font::ensure_font;
use super::super::render::{ImageFormat, Renderable, draw_err, render};
use super::super::{Field2D, FigureError, validate_field};
use super::NephogramOptions;
use super::colorbar::ColorBar;
use super::layout::{Areas, MAX_HEIGHT, PanelLayout, Rect, aspect, base_font, check_width};
use super::panel::{PanelSpec, draw_panel, subtitle};
use super::raster::{crop, resolve_range};

/// Draws several nephograms as panels of one figure (`columns` per row, in order), with
/// one colour range for all (from the first panel's `range` applied to all shown fields)
/// and one shared horizontal colour bar (the first panel's colour map and label). The figure
/// is the first panel's `width_px` wide; each panel keeps its own title, subtitle, crop
/// window and outlines. For rows with a colour bar each, see [`super::panel_grid`].
pub fn sequence(
    panels: &[(Field2D, NephogramOptions)],
    columns: usize,
    path: &Path,
) -> Result<(), FigureError> {
    ImageFormat::from_path(path)?;
    let Some((_, first)) = panels.first() else {
        return Err(FigureError::InvalidOptions(
            "a sequence needs panels".into(),
        ));
    };
    if columns == 0 {
        return Err(FigureError::InvalidOptions("columns must be ≥ 1".into()));
    }
    let mut shown = Vec::with_capacity(panels.len());
    for (field, opts) in panels {
        validate_field(field)?;
        shown.push(match &opts.crop {
            Some(w) => crop(field, w)?,
            None => field.clone(),
        });
    }
    check_width(first.width_px)?;
    ensure_font()?;
    let range = resolve_range(first.range, shown.iter())?;
    let columns = columns.min(panels.len());
    let width = first.width_px as i32;
    let outer = (0.5 * base_font(width)).round() as i32;
    let cell_w = (width - 2 * outer) / columns as i32;
    let base = (cell_w as f64 / 26.0).clamp(9.0, base_font(width));
    let mut layouts = Vec::with_capacity(panels.len());
    let mut subtitles = Vec::with_capacity(panels.len());
    for ((_, opts), field) in panels.iter().zip(&shown) {
        let sub = subtitle(opts, field);
        layouts.push(PanelLayout::new(
            cell_w,
            base,
            aspect(field),
            (!opts.title.is_empty(), sub.is_some()),
            Areas::axes(base, field, opts.length_unit),
            false,
        )?);
        subtitles.push(sub);
    }
    let mut origins = Vec::with_capacity(panels.len());
    let mut y = outer;
    for row in layouts.chunks(columns) {
        for (c, _) in row.iter().enumerate() {
            origins.push((outer + c as i32 * cell_w, y));
        }
        y += row.iter().map(|l| l.height).max().unwrap_or(0);
    }
    let bar_base = base.max(11.0);
    let bar_w = (0.6 * width as f64).round() as i32;
    let bar = Rect {
        x: (width - bar_w) / 2,
        y: y + (0.5 * bar_base).round() as i32,
        w: bar_w,
        h: (0.9 * bar_base).round() as i32,
    };
    let bar_lab = Areas::bar(bar_base, range).1;
    let height = bar.y + bar.h + bar_lab + outer;
    if height > MAX_HEIGHT {
        return Err(FigureError::InvalidOptions(format!(
            "figure would be {height} px high (at most {MAX_HEIGHT})"
        )));
    }
    let fig = Sequence {
        panels,
        shown,
        subtitles,
        layouts,
        origins,
        range,
        width,
        height,
        bar,
        bar_lab,
        bar_base,
    };
    render(&fig, path)
}

struct Sequence<'a> {
    panels: &'a [(Field2D, NephogramOptions)],
    shown: Vec<Field2D>,
    subtitles: Vec<Option<String>>,
    layouts: Vec<PanelLayout>,
    origins: Vec<(i32, i32)>,
    range: (f64, f64),
    width: i32,
    height: i32,
    bar: Rect,
    bar_lab: i32,
    bar_base: f64,
}

impl Renderable for Sequence<'_> {
    fn size(&self) -> (u32, u32) {
        (self.width.max(1) as u32, self.height.max(1) as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError> {
        root.fill(&WHITE).map_err(draw_err)?;
        let Some((_, first)) = self.panels.first() else {
            return Ok(());
        };
        let lut = first.colormap.lut();
        for (k, (_, opts)) in self.panels.iter().enumerate() {
            let spec = PanelSpec {
                field: &self.shown[k],
                title: &opts.title,
                subtitle: self.subtitles[k].clone(),
                unit: opts.length_unit,
                downsample: opts.downsample,
                outlines: &opts.outlines,
                title_scale: 1.0,
            };
            draw_panel(
                root,
                self.origins[k],
                &self.layouts[k],
                &spec,
                self.range,
                &lut,
            )?;
        }
        ColorBar {
            r: self.bar,
            lab: self.bar_lab,
            vertical: false,
            range: self.range,
            lut: &lut,
            label: &first.colorbar_label,
            base: self.bar_base,
        }
        .draw(root)
    }
}
