//! A grid of nephogram panels for the paper's multi-panel figures (e.g. Fig 9: a row of
//! damage snapshots over a row of uₓ snapshots): each row shares one colour range and one
//! vertical colour bar at its right; each panel has its label line ("(a) t = 50 µs"), its
//! crop window and its outlines.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::super::colormap::ColorMap;
use super::super::font::ensure_font;
use super::super::print;
use super::super::render::{ImageFormat, Renderable, draw_err, render};
use super::super::text::{ellipsize, font};
use super::super::{Field2D, FigureError, validate_field};
use super::colorbar::ColorBar;
use super::layout::{Areas, MAX_HEIGHT, PanelLayout, Rect, aspect, check_width};
use super::panel::{PanelSpec, draw_panel};
use super::raster::{crop, resolve_range};
use super::{Downsample, LengthUnit, Outline, ValueRange, Window};

/// One panel of a [`PanelGrid`].
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// The field.
    pub field: Field2D,
    /// Label line over the panel, free text, e.g. "(a) t = 50 µs". Empty: none.
    pub label: String,
    /// Crop window; `None`: the whole lattice.
    pub crop: Option<Window>,
    /// Outlines over the map (e.g. the notch).
    pub outlines: Vec<Outline>,
}

impl Panel {
    /// A panel of the whole field.
    pub fn new(field: Field2D, label: impl Into<String>) -> Self {
        Self {
            field,
            label: label.into(),
            crop: None,
            outlines: Vec::new(),
        }
    }
}

/// One row of a [`PanelGrid`]: panels sharing a colour range, map and bar.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelRow {
    /// Panels, left to right.
    pub panels: Vec<Panel>,
    /// Colour range, resolved over all panels of the row (their shown windows).
    pub range: ValueRange,
    /// Colour map.
    pub colormap: ColorMap,
    /// Label of the row's colour bar, e.g. "damage φ (-)", "uₓ (m)".
    pub colorbar_label: String,
    /// Combination of cells per pixel when downsampling.
    pub downsample: Downsample,
}

impl PanelRow {
    /// A damage row: range 0..1, turbo, max-downsampling, bar "damage φ (-)".
    pub fn damage(panels: Vec<Panel>) -> Self {
        Self {
            panels,
            range: ValueRange::Fixed { min: 0.0, max: 1.0 },
            colormap: ColorMap::Turbo,
            colorbar_label: "damage φ (-)".into(),
            downsample: Downsample::Max,
        }
    }

    /// A signed displacement row: range symmetric about 0, cool–warm, mean-downsampling.
    pub fn displacement(panels: Vec<Panel>, label: impl Into<String>) -> Self {
        Self {
            panels,
            range: ValueRange::SymmetricAuto,
            colormap: ColorMap::CoolWarm,
            colorbar_label: label.into(),
            downsample: Downsample::Mean,
        }
    }
}

/// A multi-panel figure: rows of panels (as many columns as the longest row).
#[derive(Debug, Clone, PartialEq)]
pub struct PanelGrid {
    /// Title line, free text (scene, M, load, seed). Empty: none.
    pub title: String,
    /// Subtitle line, free text. Empty: none.
    pub subtitle: String,
    /// Rows, top to bottom.
    pub rows: Vec<PanelRow>,
    /// Figure width in pixels (200..=8000); the height follows from the panels.
    pub width_px: u32,
    /// Axis unit of every panel.
    pub length_unit: LengthUnit,
    /// One colour bar for the whole grid, horizontal under it, with the first row's range,
    /// map and label (every row must then show the same quantity); `false`: one vertical bar
    /// per row.
    pub shared_bar: bool,
}

impl PanelGrid {
    /// A grid as wide as a journal page (175 mm at 300 dpi, `figures::print`) with axes in mm.
    pub fn new(title: impl Into<String>, rows: Vec<PanelRow>) -> Self {
        Self {
            title: title.into(),
            subtitle: String::new(),
            rows,
            width_px: print::mm_px(print::DOUBLE_COLUMN_MM),
            length_unit: LengthUnit::Auto,
            shared_bar: false,
        }
    }
}

/// Draws `grid` to `path` (PNG or SVG, from the extension).
pub fn panel_grid(grid: &PanelGrid, path: &Path) -> Result<(), FigureError> {
    ImageFormat::from_path(path)?;
    check_width(grid.width_px)?;
    ensure_font()?;
    let columns = grid.rows.iter().map(|r| r.panels.len()).max().unwrap_or(0);
    if columns == 0 {
        return Err(FigureError::InvalidOptions(
            "a panel grid needs at least one panel".into(),
        ));
    }
    let mut shown: Vec<Vec<Field2D>> = Vec::with_capacity(grid.rows.len());
    let mut ranges = Vec::with_capacity(grid.rows.len());
    for row in &grid.rows {
        let mut fields = Vec::with_capacity(row.panels.len());
        for p in &row.panels {
            validate_field(&p.field)?;
            fields.push(match &p.crop {
                Some(w) => crop(&p.field, w)?,
                None => p.field.clone(),
            });
        }
        ranges.push(resolve_range(row.range, fields.iter())?);
        shown.push(fields);
    }
    if grid.shared_bar {
        let all = resolve_range(grid.rows[0].range, shown.iter().flatten())?;
        ranges.iter_mut().for_each(|r| *r = all);
    }
    let width = grid.width_px as i32;
    // Text at its printed size (`figures::print`): a 9 pt title, an 8 pt subtitle, panel
    // text from a base whose tick labels (0.85 × base) are 7 pt, smaller only when the
    // columns are too narrow for it.
    let (title_size, subtitle_size) = (print::pt(9.0), print::pt(8.0));
    let big = title_size;
    let outer = print::px(3.0);
    let mut top = outer;
    let title_y = (!grid.title.is_empty()).then_some(top);
    if title_y.is_some() {
        top += (1.45 * title_size).round() as i32;
    }
    let subtitle_y = (!grid.subtitle.is_empty()).then_some(top);
    if subtitle_y.is_some() {
        top += (1.45 * subtitle_size).round() as i32;
    }
    let base = (print::pt(print::MIN_FONT_PT) / 0.85)
        .min((width - 2 * outer) as f64 / columns as f64 / 11.0)
        .max(9.0);
    let (bar_thick, bar_gap, bar_lab) = if grid.shared_bar {
        (0, 0, 0)
    } else {
        (
            (1.1 * base).round() as i32,
            (0.8 * base).round() as i32,
            ranges
                .iter()
                .map(|&r| Areas::bar(base, r).0)
                .max()
                .unwrap_or(0),
        )
    };
    let cell_w = (width - 2 * outer - bar_gap - bar_thick - bar_lab) / columns as i32;
    let mut rows = Vec::with_capacity(grid.rows.len());
    let mut y = top;
    for (row, fields) in grid.rows.iter().zip(&shown) {
        let mut panels = Vec::with_capacity(fields.len());
        for (c, (p, f)) in row.panels.iter().zip(fields).enumerate() {
            let has_nan = (0..f.values.len()).any(|k| !f.values[k].is_finite() && f.is_present(k));
            let lay = PanelLayout::new(
                cell_w,
                base,
                aspect(f),
                (!p.label.is_empty(), has_nan),
                Areas::axes(base, f, grid.length_unit),
                false,
            )?;
            panels.push(((outer + c as i32 * cell_w, y), lay, has_nan));
        }
        let plot_top = panels.iter().map(|(_, l, _)| l.plot.y).min().unwrap_or(0);
        let plot_bottom = panels
            .iter()
            .map(|(_, l, _)| l.plot.y + l.plot.h)
            .max()
            .unwrap_or(0);
        let bar = Rect {
            x: outer + columns as i32 * cell_w + bar_gap,
            y: y + plot_top,
            w: bar_thick,
            h: (plot_bottom - plot_top).max(4),
        };
        let height = panels.iter().map(|(_, l, _)| l.height).max().unwrap_or(0);
        rows.push(RowPlan { panels, bar });
        y += height;
    }
    let shared = grid.shared_bar.then(|| {
        let w = (0.5 * (columns as i32 * cell_w) as f64).round() as i32;
        let r = Rect {
            x: outer + (columns as i32 * cell_w - w) / 2,
            y: y + (0.3 * base).round() as i32,
            w,
            h: (1.0 * base).round() as i32,
        };
        (r, Areas::bar(base, ranges[0]).1)
    });
    if let Some((r, lab)) = shared {
        y = r.y + r.h + lab;
    }
    let height = y + outer;
    if height > MAX_HEIGHT {
        return Err(FigureError::InvalidOptions(format!(
            "figure would be {height} px high (at most {MAX_HEIGHT})"
        )));
    }
    let fig = GridFigure {
        grid,
        shown,
        ranges,
        rows,
        width,
        height,
        title_y,
        subtitle_y,
        big,
        subtitle_size,
        bar_lab,
        base,
        shared,
    };
    render(&fig, path)
}

struct RowPlan {
    /// Origin, layout and "has non-finite values" of each panel.
    panels: Vec<((i32, i32), PanelLayout, bool)>,
    bar: Rect,
}

struct GridFigure<'a> {
    grid: &'a PanelGrid,
    shown: Vec<Vec<Field2D>>,
    ranges: Vec<(f64, f64)>,
    rows: Vec<RowPlan>,
    width: i32,
    height: i32,
    title_y: Option<i32>,
    subtitle_y: Option<i32>,
    big: f64,
    subtitle_size: f64,
    bar_lab: i32,
    base: f64,
    /// The one horizontal colour bar and its label height, when shared.
    shared: Option<(Rect, i32)>,
}

impl Renderable for GridFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (self.width.max(1) as u32, self.height.max(1) as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError> {
        root.fill(&WHITE).map_err(draw_err)?;
        let top_center = Pos::new(HPos::Center, VPos::Top);
        let max_w = self.width - 2 * (0.5 * self.big) as i32;
        for (y, text, size) in [
            (self.title_y, &self.grid.title, self.big),
            (self.subtitle_y, &self.grid.subtitle, self.subtitle_size),
        ] {
            if let Some(y) = y {
                let text = ellipsize(text, size, max_w);
                root.draw_text(&text, &font(size).pos(top_center), (self.width / 2, y))
                    .map_err(draw_err)?;
            }
        }
        for (r, row) in self.grid.rows.iter().enumerate() {
            let lut = row.colormap.lut();
            let plan = &self.rows[r];
            for (c, panel) in row.panels.iter().enumerate() {
                let (origin, lay, has_nan) = &plan.panels[c];
                let spec = PanelSpec {
                    field: &self.shown[r][c],
                    title: &panel.label,
                    subtitle: has_nan.then(|| "grey: non-finite values".to_string()),
                    unit: self.grid.length_unit,
                    downsample: row.downsample,
                    outlines: &panel.outlines,
                    title_scale: 1.0,
                };
                draw_panel(root, *origin, lay, &spec, self.ranges[r], &lut)?;
            }
            if self.shared.is_none() {
                ColorBar {
                    r: plan.bar,
                    lab: self.bar_lab,
                    vertical: true,
                    range: self.ranges[r],
                    lut: &lut,
                    label: &row.colorbar_label,
                    base: self.base,
                }
                .draw(root)?;
            }
        }
        if let Some((r, lab)) = self.shared {
            let row = &self.grid.rows[0];
            ColorBar {
                r,
                lab,
                vertical: false,
                range: self.ranges[0],
                lut: &row.colormap.lut(),
                label: &row.colorbar_label,
                base: self.base,
            }
            .draw(root)?;
        }
        Ok(())
    }
}
