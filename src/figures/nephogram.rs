//! Nephograms (filled maps of a lattice field) and sequences of them.

use std::path::Path;

use image::ImageEncoder;
use plotters::coord::Shift;
use plotters::element::BitMapElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::colormap::{BACKGROUND_COLOR, NAN_COLOR, lut_index};
use super::font::{FAMILY, ensure_font};
use super::{
    Downsample, Field2D, FigureError, ImageFormat, LengthUnit, NephogramOptions, ValueRange,
    write_atomic,
};

const MIN_WIDTH: u32 = 200;
const MAX_WIDTH: u32 = 8000;
const MAX_HEIGHT: i32 = 20_000;

/// Draws one nephogram of `field` to `path` (PNG or SVG, from the extension).
///
/// The map fills the plot with one colour per lattice cell (pixels are sampled from the
/// lattice, `opts.downsample` combines cells when the image is coarser than the lattice),
/// keeps the domain's aspect ratio, has axes in mm (or m), a colour bar with ticks and
/// label, the title and the time line. Absent cells are background, non-finite values grey.
pub fn nephogram(field: &Field2D, opts: &NephogramOptions, path: &Path) -> Result<(), FigureError> {
    let format = ImageFormat::from_path(path)?;
    super::validate_field(field)?;
    check_width(opts.width_px)?;
    let range = resolve_range(opts.range, std::iter::once(field))?;
    ensure_font()?;
    let width = opts.width_px as i32;
    let base = base_font(width);
    let layout = PanelLayout::new(
        width,
        base,
        aspect(field),
        !opts.title.is_empty(),
        subtitle(opts, field).is_some(),
        Some(Areas::measure(base, field, opts, range)),
    )?;
    let scene = SingleScene {
        field,
        opts,
        range,
        layout,
    };
    render(&scene, format, path)
}

/// Draws several nephograms as panels of one figure (`columns` per row, in order), with
/// one colour range for all (from the first panel's `range` applied to all fields) and
/// one shared horizontal colour bar (the first panel's colour map and label). The figure
/// is the first panel's `width_px` wide.
pub fn sequence(
    panels: &[(Field2D, NephogramOptions)],
    columns: usize,
    path: &Path,
) -> Result<(), FigureError> {
    let format = ImageFormat::from_path(path)?;
    let Some((_, first)) = panels.first() else {
        return Err(FigureError::InvalidOptions(
            "a sequence needs panels".into(),
        ));
    };
    if columns == 0 {
        return Err(FigureError::InvalidOptions("columns must be ≥ 1".into()));
    }
    for (field, _) in panels {
        super::validate_field(field)?;
    }
    check_width(first.width_px)?;
    let range = resolve_range(first.range, panels.iter().map(|(f, _)| f))?;
    ensure_font()?;
    let columns = columns.min(panels.len());
    let width = first.width_px as i32;
    let outer = (0.5 * base_font(width)).round() as i32;
    let cell_w = (width - 2 * outer) / columns as i32;
    let base = (cell_w as f64 / 26.0).clamp(9.0, base_font(width));
    let mut layouts = Vec::with_capacity(panels.len());
    for (field, opts) in panels {
        layouts.push(PanelLayout::new(
            cell_w,
            base,
            aspect(field),
            !opts.title.is_empty(),
            subtitle(opts, field).is_some(),
            None,
        )?);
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
    let bar_lab = Areas::measure(bar_base, &panels[0].0, first, range).bar_bottom;
    let height = bar.y + bar.h + bar_lab + outer;
    if height > MAX_HEIGHT {
        return Err(FigureError::InvalidOptions(format!(
            "figure would be {height} px high (at most {MAX_HEIGHT})"
        )));
    }
    let scene = SequenceScene {
        panels,
        layouts,
        origins,
        range,
        width,
        height,
        bar,
        bar_lab,
        bar_base,
    };
    render(&scene, format, path)
}

fn check_width(w: u32) -> Result<(), FigureError> {
    if (MIN_WIDTH..=MAX_WIDTH).contains(&w) {
        Ok(())
    } else {
        Err(FigureError::InvalidOptions(format!(
            "width_px = {w} outside {MIN_WIDTH}..={MAX_WIDTH}"
        )))
    }
}

fn base_font(width: i32) -> f64 {
    (width as f64 / 55.0).clamp(11.0, 48.0)
}

fn aspect(field: &Field2D) -> f64 {
    field.ny as f64 / field.nx as f64
}

/// The colour range for `range` over the finite values of the present points of `fields`.
pub(crate) fn resolve_range<'a>(
    range: ValueRange,
    fields: impl Iterator<Item = &'a Field2D>,
) -> Result<(f64, f64), FigureError> {
    let finite = |fields: &mut dyn Iterator<Item = &'a Field2D>, f: &mut dyn FnMut(f64)| {
        for field in fields {
            for (k, &v) in field.values.iter().enumerate() {
                if v.is_finite() && field.is_present(k) {
                    f(v);
                }
            }
        }
    };
    let mut fields = fields;
    let (lo, hi) = match range {
        ValueRange::Fixed { min, max } => {
            if !(min.is_finite() && max.is_finite()) || min > max {
                return Err(FigureError::InvalidOptions(format!(
                    "fixed range {min}..{max} must be finite with min ≤ max"
                )));
            }
            (min, max)
        }
        ValueRange::Auto => {
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            finite(&mut fields, &mut |v| {
                lo = lo.min(v);
                hi = hi.max(v);
            });
            if lo > hi { (0.0, 1.0) } else { (lo, hi) }
        }
        ValueRange::SymmetricAuto => {
            let mut a = 0.0f64;
            finite(&mut fields, &mut |v| a = a.max(v.abs()));
            if a > 0.0 { (-a, a) } else { (-1.0, 1.0) }
        }
    };
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        (lo - d, hi + d)
    };
    let span = hi - lo;
    if !span.is_finite() || span < f64::MIN_POSITIVE * 1e10 {
        return Err(FigureError::InvalidOptions(format!(
            "colour range {lo}..{hi} cannot be drawn"
        )));
    }
    Ok((lo, hi))
}

/// RGB pixels (row 0 at the top, i.e. the largest y) of `field` resampled to `w × h`.
pub(crate) fn render_field(
    field: &Field2D,
    w: u32,
    h: u32,
    (lo, hi): (f64, f64),
    lut: &[[u8; 3]],
    mode: Downsample,
) -> Vec<u8> {
    let (w, h) = (w as usize, h as usize);
    let cols = spans(field.nx, w);
    let rows = spans(field.ny, h);
    let inv = 1.0 / (hi - lo);
    let color = |v: f64| {
        lut.get(lut_index((v - lo) * inv))
            .copied()
            .unwrap_or(NAN_COLOR)
    };
    let mut out = vec![0u8; w * h * 3];
    for (py, &(t0, t1)) in rows.iter().enumerate() {
        for (px, &(i0, i1)) in cols.iter().enumerate() {
            let (mut any, mut nan, mut cnt, mut acc) = (false, false, 0usize, 0.0f64);
            let (ta, tb, ia, ib) = match mode {
                Downsample::Nearest => {
                    let (tm, im) = ((t0 + t1 - 1) / 2, (i0 + i1 - 1) / 2);
                    (tm, tm + 1, im, im + 1)
                }
                _ => (t0, t1, i0, i1),
            };
            for t in ta..tb {
                let j = field.ny - 1 - t;
                for i in ia..ib {
                    let k = j * field.nx + i;
                    if !field.is_present(k) {
                        continue;
                    }
                    let v = field.values.get(k).copied().unwrap_or(f64::NAN);
                    if !v.is_finite() {
                        nan = true;
                        continue;
                    }
                    match mode {
                        Downsample::Max => acc = if any { acc.max(v) } else { v },
                        _ => acc += v,
                    }
                    any = true;
                    cnt += 1;
                }
            }
            let rgb = if any {
                match mode {
                    Downsample::Max => color(acc),
                    _ => color(acc / cnt as f64),
                }
            } else if nan {
                NAN_COLOR
            } else {
                BACKGROUND_COLOR
            };
            let o = (py * w + px) * 3;
            out[o..o + 3].copy_from_slice(&rgb);
        }
    }
    out
}

/// For each of `w` pixels, the half-open range of the `n` cells it covers (≥ 1 cell).
fn spans(n: usize, w: usize) -> Vec<(usize, usize)> {
    (0..w)
        .map(|p| {
            let a = ((p as u128 * n as u128) / w as u128) as usize;
            let a = a.min(n.saturating_sub(1));
            let b = (((p as u128 + 1) * n as u128) / w as u128) as usize;
            (a, b.clamp(a + 1, n))
        })
        .collect()
}

fn gradient(w: u32, h: u32, lut: &[[u8; 3]], vertical: bool) -> Vec<u8> {
    let (w, h) = (w as usize, h as usize);
    let mut out = vec![0u8; w * h * 3];
    for py in 0..h {
        for px in 0..w {
            let t = if vertical {
                1.0 - py as f64 / (h.max(2) - 1) as f64
            } else {
                px as f64 / (w.max(2) - 1) as f64
            };
            let rgb = lut.get(lut_index(t)).copied().unwrap_or(NAN_COLOR);
            let o = (py * w + px) * 3;
            out[o..o + 3].copy_from_slice(&rgb);
        }
    }
    out
}

/// "t = 1200 Δt = 41.3 µs" (parts that are known), plus a note on non-finite values.
fn subtitle(opts: &NephogramOptions, field: &Field2D) -> Option<String> {
    let secs = opts.time_seconds.filter(|s| s.is_finite());
    let time = match (opts.time_steps, secs) {
        (Some(n), Some(s)) => Some(format!("t = {n} Δt = {}", fmt_seconds(s))),
        (Some(n), None) => Some(format!("t = {n} Δt")),
        (None, Some(s)) => Some(format!("t = {}", fmt_seconds(s))),
        (None, None) => None,
    };
    let has_nan = field
        .values
        .iter()
        .enumerate()
        .any(|(k, v)| !v.is_finite() && field.is_present(k));
    match (time, has_nan) {
        (Some(t), true) => Some(format!("{t}   (grey: non-finite)")),
        (Some(t), false) => Some(t),
        (None, true) => Some("grey: non-finite values".into()),
        (None, false) => None,
    }
}

/// Seconds with an SI prefix and 3 significant digits: "41.3 µs".
pub(crate) fn fmt_seconds(s: f64) -> String {
    let a = s.abs();
    let (scale, unit) = if a == 0.0 || a >= 1.0 {
        (1.0, "s")
    } else if a < 1e-6 {
        (1e9, "ns")
    } else if a < 1e-3 {
        (1e6, "µs")
    } else {
        (1e3, "ms")
    };
    let v = s * scale;
    let prec = if v != 0.0 {
        (2 - v.abs().log10().floor() as i32).clamp(0, 3) as usize
    } else {
        0
    };
    format!("{v:.prec$} {unit}")
}

/// A tick label for `v` on an axis whose tick spacing is about `step`.
pub(crate) fn fmt_tick(v: f64, step: f64) -> String {
    let step = if step.is_finite() && step > 0.0 {
        step
    } else {
        1.0
    };
    if !v.is_finite() {
        return String::new();
    }
    if v.abs() < step * 1e-6 {
        return "0".into();
    }
    let mag = v.abs().max(step);
    let fine = (step / 2.0).log10().floor();
    if !(1e-3..1e5).contains(&mag) {
        let prec = (mag.log10().floor() - fine).clamp(0.0, 6.0) as usize;
        let s = format!("{v:.prec$e}");
        match s.split_once('e') {
            Some((m, e)) => format!("{}e{e}", trim_zeros(m)),
            None => s,
        }
    } else {
        let dec = (-fine).clamp(0.0, 8.0) as usize;
        trim_zeros(&format!("{v:.dec$}")).to_string()
    }
}

fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

#[derive(Debug, Clone, Copy)]
struct Rect {
    x: i32,
    y: i32,
    w: i32,
    h: i32,
}

#[derive(Debug, Clone, Copy)]
enum Bar {
    None,
    Right(Rect),
    Bottom(Rect),
}

/// Pixel layout of one panel, relative to its top-left corner.
#[derive(Debug, Clone, Copy)]
struct PanelLayout {
    height: i32,
    base: f64,
    title_y: Option<i32>,
    subtitle_y: Option<i32>,
    plot: Rect,
    ylab: i32,
    xlab: i32,
    bar: Bar,
    bar_lab: i32,
}

/// Sizes of the label areas (tick labels plus axis title), measured with the font.
#[derive(Debug, Clone, Copy)]
struct Areas {
    ylab: i32,
    xlab: i32,
    bar_right: i32,
    bar_bottom: i32,
}

impl Areas {
    fn measure(base: f64, field: &Field2D, opts: &NephogramOptions, range: (f64, f64)) -> Self {
        let tick = tick_len(base) as f64;
        let desc = 1.3 * 0.95 * base;
        let text_h = 1.1 * 0.85 * base;
        let (scale, _) = length_scale(opts.length_unit, field);
        let (_, _, y0, y1) = field.extent();
        let ylabels = widest_tick(y0 * scale, y1 * scale, 5, 0.85 * base);
        let (lo, hi, _) = bar_scaling(range);
        let blabels = widest_tick(lo, hi, 6, 0.85 * base);
        Self {
            ylab: (ylabels as f64 + 2.0 * tick + 0.5 * base + desc).round() as i32,
            xlab: (2.0 * tick + text_h + 0.4 * base + desc).round() as i32,
            bar_right: (blabels as f64 + 2.0 * tick + 0.6 * base + desc).round() as i32,
            bar_bottom: (2.0 * tick + text_h + 0.4 * base + desc).round() as i32,
        }
    }

    fn default_for(base: f64) -> Self {
        let tick = tick_len(base) as f64;
        let desc = 1.3 * 0.95 * base;
        Self {
            ylab: (2.0 * base + 2.0 * tick + 0.5 * base + desc).round() as i32,
            xlab: (2.0 * tick + 0.95 * base + 0.4 * base + desc).round() as i32,
            bar_right: 0,
            bar_bottom: 0,
        }
    }
}

fn tick_len(base: f64) -> i32 {
    ((0.3 * base).round() as i32).max(3)
}

fn text_width(text: &str, size: f64) -> i32 {
    (FAMILY, size)
        .into_font()
        .box_size(text)
        .map(|(w, _)| w as i32)
        .unwrap_or_else(|_| (0.6 * size * text.chars().count() as f64) as i32)
}

/// Width of the widest likely tick label on an axis lo..hi with about `n` ticks.
fn widest_tick(lo: f64, hi: f64, n: usize, size: f64) -> i32 {
    let step = (hi - lo) / n as f64;
    [
        lo,
        hi,
        0.5 * (lo + hi),
        lo + step,
        hi - step,
        lo + 0.5 * step,
    ]
    .iter()
    .map(|&v| text_width(&fmt_tick(v, step), size))
    .max()
    .unwrap_or(0)
}

/// Colour-bar axis values: the range divided by a common power of ten for very small or
/// very large values, and the exponent (0 if none).
fn bar_scaling((lo, hi): (f64, f64)) -> (f64, f64, i32) {
    let m = lo.abs().max(hi.abs());
    if m > 0.0 && !(1e-3..1e5).contains(&m) {
        let e = m.log10().floor() as i32;
        let f = 10f64.powi(-e);
        if (lo * f).is_finite() && (hi * f).is_finite() && hi * f > lo * f {
            return (lo * f, hi * f, e);
        }
    }
    (lo, hi, 0)
}

fn superscript(e: i32) -> String {
    e.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            _ => '⁹',
        })
        .collect()
}

impl PanelLayout {
    /// `areas`: measured label areas and a colour bar; `None`: a panel without bar.
    fn new(
        width: i32,
        base: f64,
        aspect: f64,
        has_title: bool,
        has_sub: bool,
        areas: Option<Areas>,
    ) -> Result<Self, FigureError> {
        let px = |f: f64| (f * base).round() as i32;
        let pad = px(0.6);
        let mut y = pad;
        let title_y = has_title.then_some(y);
        if has_title {
            y += px(1.25 * 1.45);
        }
        let subtitle_y = has_sub.then_some(y);
        if has_sub {
            y += px(1.4);
        }
        let top = y + px(0.5);
        let with_bar = areas.is_some();
        let a = areas.unwrap_or_else(|| Areas::default_for(base));
        let (ylab, xlab) = (a.ylab, a.xlab);
        let bar_thick = px(1.1);
        let bar_gap = px(1.2);
        // Fits the plot into `avail` px keeping the aspect ratio: (w, h, slack).
        let fit = |avail: i32| -> Result<(i32, i32, i32), FigureError> {
            if avail < 16 {
                return Err(FigureError::InvalidOptions(format!(
                    "image width {width} px leaves no room for the plot"
                )));
            }
            let mut w = avail;
            let mut h = (w as f64 * aspect).round() as i32;
            let max_h = 2 * width.max(400);
            if h > max_h {
                h = max_h;
                w = ((h as f64 / aspect).round() as i32).clamp(4, avail);
            }
            let h = h.max(4);
            Ok((w, h, (avail - w) / 2))
        };
        // Right colour bar if the plot is tall enough, else a horizontal one below.
        if with_bar {
            let avail = width - pad - ylab - bar_gap - bar_thick - a.bar_right - pad;
            let (w, h, slack) = fit(avail)?;
            if h as f64 >= 11.0 * base {
                let plot = Rect {
                    x: pad + ylab + slack,
                    y: top,
                    w,
                    h,
                };
                let bar = Rect {
                    x: plot.x + w + bar_gap,
                    y: top,
                    w: bar_thick,
                    h,
                };
                return Ok(Self {
                    height: top + h + xlab + pad,
                    base,
                    title_y,
                    subtitle_y,
                    plot,
                    ylab,
                    xlab,
                    bar: Bar::Right(bar),
                    bar_lab: a.bar_right,
                });
            }
        }
        let avail = width - pad - ylab - px(1.5) - pad;
        let (w, h, slack) = fit(avail)?;
        let plot = Rect {
            x: pad + ylab + slack,
            y: top,
            w,
            h,
        };
        let mut height = top + h + xlab + pad;
        let mut bar = Bar::None;
        if with_bar {
            let bw = ((0.7 * w as f64).round() as i32).max(px(12.0).min(w));
            let r = Rect {
                x: plot.x + (w - bw) / 2,
                y: top + h + xlab + px(0.3),
                w: bw,
                h: bar_thick,
            };
            height = r.y + r.h + a.bar_bottom + pad;
            bar = Bar::Bottom(r);
        }
        if height > MAX_HEIGHT {
            return Err(FigureError::InvalidOptions(format!(
                "figure would be {height} px high (at most {MAX_HEIGHT})"
            )));
        }
        Ok(Self {
            height,
            base,
            title_y,
            subtitle_y,
            plot,
            ylab,
            xlab,
            bar,
            bar_lab: a.bar_bottom,
        })
    }
}

fn draw_err<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> FigureError {
    FigureError::Draw(e.to_string())
}

fn font(size: f64) -> TextStyle<'static> {
    TextStyle::from((FAMILY, size).into_font()).color(&BLACK)
}

/// Something that can be drawn on any plotters backend (nephograms and the study figures).
pub(super) trait Scene {
    fn size(&self) -> (u32, u32);
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError>;
}

/// Draws a scene into a PNG or SVG file, written atomically.
pub(super) fn render<S: Scene>(
    scene: &S,
    format: ImageFormat,
    path: &Path,
) -> Result<(), FigureError> {
    ensure_font()?;
    let (w, h) = scene.size();
    match format {
        ImageFormat::Png => {
            let mut buf = vec![255u8; w as usize * h as usize * 3];
            {
                let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
                scene.draw(&root)?;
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
                scene.draw(&root)?;
                root.present().map_err(draw_err)?;
            }
            // plotters-svg 0.3 writes the invalid MIME type "data:png"; strict SVG readers
            // (librsvg, Inkscape) need "data:image/png".
            let svg = svg.replace("href=\"data:png;base64,", "href=\"data:image/png;base64,");
            write_atomic(path, svg.as_bytes())
        }
    }
}

struct SingleScene<'a> {
    field: &'a Field2D,
    opts: &'a NephogramOptions,
    range: (f64, f64),
    layout: PanelLayout,
}

impl Scene for SingleScene<'_> {
    fn size(&self) -> (u32, u32) {
        (self.opts.width_px, self.layout.height.max(1) as u32)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError> {
        root.fill(&WHITE).map_err(draw_err)?;
        let lut = self.opts.colormap.lut();
        draw_panel(
            root,
            (0, 0),
            &self.layout,
            self.field,
            self.opts,
            self.range,
            &lut,
        )?;
        let lay = &self.layout;
        match lay.bar {
            Bar::Right(r) => draw_bar(
                root,
                r,
                lay.bar_lab,
                true,
                self.range,
                &lut,
                &self.opts.colorbar_label,
                lay.base,
            ),
            Bar::Bottom(r) => draw_bar(
                root,
                r,
                lay.bar_lab,
                false,
                self.range,
                &lut,
                &self.opts.colorbar_label,
                lay.base,
            ),
            Bar::None => Ok(()),
        }
    }
}

struct SequenceScene<'a> {
    panels: &'a [(Field2D, NephogramOptions)],
    layouts: Vec<PanelLayout>,
    origins: Vec<(i32, i32)>,
    range: (f64, f64),
    width: i32,
    height: i32,
    bar: Rect,
    bar_lab: i32,
    bar_base: f64,
}

impl Scene for SequenceScene<'_> {
    fn size(&self) -> (u32, u32) {
        (self.width.max(1) as u32, self.height.max(1) as u32)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError> {
        root.fill(&WHITE).map_err(draw_err)?;
        let Some((_, first)) = self.panels.first() else {
            return Ok(());
        };
        let lut = first.colormap.lut();
        for (((field, opts), lay), &origin) in
            self.panels.iter().zip(&self.layouts).zip(&self.origins)
        {
            draw_panel(root, origin, lay, field, opts, self.range, &lut)?;
        }
        draw_bar(
            root,
            self.bar,
            self.bar_lab,
            false,
            self.range,
            &lut,
            &first.colorbar_label,
            self.bar_base,
        )
    }
}

fn length_scale(unit: LengthUnit, field: &Field2D) -> (f64, &'static str) {
    let (x0, x1, y0, y1) = field.extent();
    match unit {
        LengthUnit::Metre => (1.0, "m"),
        LengthUnit::Millimetre => (1e3, "mm"),
        LengthUnit::Auto => {
            if (x1 - x0).max(y1 - y0) < 5.0 {
                (1e3, "mm")
            } else {
                (1.0, "m")
            }
        }
    }
}

fn draw_panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    (ox, oy): (i32, i32),
    lay: &PanelLayout,
    field: &Field2D,
    opts: &NephogramOptions,
    range: (f64, f64),
    lut: &[[u8; 3]],
) -> Result<(), FigureError> {
    let base = lay.base;
    let p = lay.plot;
    let cx = ox + p.x + p.w / 2;
    let top_center = Pos::new(HPos::Center, VPos::Top);
    if let Some(y) = lay.title_y {
        root.draw_text(
            &opts.title,
            &font(1.25 * base).pos(top_center),
            (cx, oy + y),
        )
        .map_err(draw_err)?;
    }
    if let (Some(y), Some(text)) = (lay.subtitle_y, subtitle(opts, field)) {
        root.draw_text(&text, &font(0.95 * base).pos(top_center), (cx, oy + y))
            .map_err(draw_err)?;
    }

    let (scale, unit) = length_scale(opts.length_unit, field);
    let (x0, x1, y0, y1) = field.extent();
    let (x0, x1, y0, y1) = (x0 * scale, x1 * scale, y0 * scale, y1 * scale);
    let area = root.clone().shrink(
        (ox + p.x - lay.ylab, oy + p.y),
        ((lay.ylab + p.w) as u32, (p.h + lay.xlab) as u32),
    );
    let mut chart = ChartBuilder::on(&area)
        .x_label_area_size(lay.xlab)
        .y_label_area_size(lay.ylab)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(draw_err)?;
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    let (pw, ph) = (
        (xr.end - xr.start).max(1) as u32,
        (yr.end - yr.start).max(1) as u32,
    );
    let pixels = render_field(field, pw, ph, range, lut, opts.downsample);
    let elem = BitMapElement::with_owned_buffer((xr.start, yr.start), (pw, ph), pixels)
        .ok_or_else(|| FigureError::Draw("bitmap size mismatch".into()))?;
    root.draw(&elem).map_err(draw_err)?;

    let nxl = (p.w as f64 / (5.0 * base)).clamp(2.0, 12.0) as usize;
    let nyl = (p.h as f64 / (2.2 * base)).clamp(2.0, 12.0) as usize;
    let xstep = (x1 - x0) / nxl as f64;
    let ystep = (y1 - y0) / nyl as f64;
    let xfmt = move |v: &f64| fmt_tick(*v, xstep);
    let yfmt = move |v: &f64| fmt_tick(*v, ystep);
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(nxl)
        .y_labels(nyl)
        .x_label_formatter(&xfmt)
        .y_label_formatter(&yfmt)
        .label_style(font(0.85 * base))
        .axis_desc_style(font(0.95 * base))
        .set_all_tick_mark_size(tick_len(base))
        .x_desc(format!("x ({unit})"))
        .y_desc(format!("y ({unit})"))
        .draw()
        .map_err(draw_err)?;
    frame(root, &xr, &yr)
}

fn frame<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    xr: &std::ops::Range<i32>,
    yr: &std::ops::Range<i32>,
) -> Result<(), FigureError> {
    root.draw(&Rectangle::new(
        [(xr.start, yr.start), (xr.end - 1, yr.end - 1)],
        BLACK.stroke_width(1),
    ))
    .map_err(draw_err)
}

#[allow(clippy::too_many_arguments)]
fn draw_bar<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: Rect,
    lab: i32,
    vertical: bool,
    (lo, hi): (f64, f64),
    lut: &[[u8; 3]],
    label: &str,
    base: f64,
) -> Result<(), FigureError> {
    let size = if vertical {
        ((r.w + lab) as u32, r.h as u32)
    } else {
        (r.w as u32, (r.h + lab) as u32)
    };
    let area = root.clone().shrink((r.x, r.y), size);
    let (lo, hi, exp) = bar_scaling((lo, hi));
    let label = if exp == 0 {
        label.to_string()
    } else if label.is_empty() {
        format!("×10{}", superscript(exp))
    } else {
        format!("{label}  [×10{}]", superscript(exp))
    };
    let along = if vertical { r.h } else { r.w };
    let n = (along as f64 / (if vertical { 2.2 } else { 4.5 } * base)).clamp(2.0, 11.0) as usize;
    let step = (hi - lo) / n as f64;
    let fmt = move |v: &f64| fmt_tick(*v, step);
    let ticks = font(0.85 * base);
    let desc = font(0.95 * base);
    if vertical {
        let mut chart = ChartBuilder::on(&area)
            .right_y_label_area_size(lab)
            .build_cartesian_2d(0f64..1f64, lo..hi)
            .map_err(draw_err)?;
        let (xr, yr) = chart.plotting_area().get_pixel_range();
        blit_gradient(root, &xr, &yr, lut, true)?;
        let mut mesh = chart.configure_mesh();
        mesh.disable_mesh()
            .disable_x_axis()
            .y_labels(n)
            .y_label_formatter(&fmt)
            .label_style(ticks)
            .set_all_tick_mark_size(tick_len(base))
            .axis_desc_style(desc);
        if !label.is_empty() {
            mesh.y_desc(label.as_str());
        }
        mesh.draw().map_err(draw_err)?;
        frame(root, &xr, &yr)
    } else {
        let mut chart = ChartBuilder::on(&area)
            .x_label_area_size(lab)
            .build_cartesian_2d(lo..hi, 0f64..1f64)
            .map_err(draw_err)?;
        let (xr, yr) = chart.plotting_area().get_pixel_range();
        blit_gradient(root, &xr, &yr, lut, false)?;
        let mut mesh = chart.configure_mesh();
        mesh.disable_mesh()
            .disable_y_axis()
            .x_labels(n)
            .x_label_formatter(&fmt)
            .label_style(ticks)
            .set_all_tick_mark_size(tick_len(base))
            .axis_desc_style(desc);
        if !label.is_empty() {
            mesh.x_desc(label.as_str());
        }
        mesh.draw().map_err(draw_err)?;
        frame(root, &xr, &yr)
    }
}

fn blit_gradient<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    xr: &std::ops::Range<i32>,
    yr: &std::ops::Range<i32>,
    lut: &[[u8; 3]],
    vertical: bool,
) -> Result<(), FigureError> {
    let (w, h) = (
        (xr.end - xr.start).max(1) as u32,
        (yr.end - yr.start).max(1) as u32,
    );
    let elem = BitMapElement::with_owned_buffer(
        (xr.start, yr.start),
        (w, h),
        gradient(w, h, lut, vertical),
    )
    .ok_or_else(|| FigureError::Draw("bitmap size mismatch".into()))?;
    root.draw(&elem).map_err(draw_err)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels() {
        assert_eq!(fmt_tick(0.2, 0.2), "0.2");
        assert_eq!(fmt_tick(1.0, 0.2), "1");
        assert_eq!(fmt_tick(-0.0, 0.2), "0");
        assert_eq!(fmt_tick(100.0, 20.0), "100");
        assert_eq!(fmt_tick(1.5e-5, 5e-6), "1.5e-5");
        assert_eq!(fmt_seconds(41.3e-6), "41.3 µs");
        assert_eq!(fmt_seconds(2.5e-3), "2.50 ms");
    }

    #[test]
    fn spans_cover_all_cells() {
        for (n, w) in [(400, 900), (600, 300), (1, 50), (7, 3)] {
            let s = spans(n, w);
            assert_eq!(s.len(), w);
            assert_eq!(s[0].0, 0);
            assert_eq!(s[w - 1].1, n);
            assert!(s.iter().all(|&(a, b)| a < b && b <= n));
        }
    }
}
