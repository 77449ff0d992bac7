//! Strip plot: the values of each group as a column of dots with deterministic jitter, the
//! group's mean (black bar) and median (hollow diamond), the group labels under the plot
//! (written vertically when they do not fit across) and n per group over it. A group with a
//! resolution gets a grey band of mean ± resolution behind its dots (not below 0 when no value
//! of the chart is negative): two groups of which either mean lies in the other's band differ
//! by less than the metric can tell apart (SPEC §3 revision 2).

use std::path::Path;

use plotters::coord::Shift;
use plotters::coord::ranged1d::Ranged;
use plotters::prelude::*;
use plotters::style::FontTransform;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::super::FigureError;
use super::super::font::ensure_font;
use super::super::print::px;
use super::super::render::{Renderable, draw_err, render};
use super::super::text::{ellipsize, font, text_size};
use super::axis::{Axis, AxisPlan, Scale};
use super::frame::{self, PAD, TICK};
use super::keyed::Keyed;
use super::legend::{self, Glyph, LegendEntry};
use super::style::{Marker, palette};
use super::{DEFAULT_SIZE, check_size};

/// The values of one group of a [`StripChart`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StripGroup {
    /// Label under the column, e.g. "M = 2.5 %, σ = 2 MPa".
    pub label: String,
    /// Values; non-finite values (and values ≤ 0 on a log axis) are skipped and not
    /// counted in n.
    pub values: Vec<f64>,
    /// The resolution of the values at this group, in their unit; None: no band.
    pub resolution: Option<f64>,
}

/// A strip plot of values per group.
#[derive(Debug, Clone, PartialEq)]
pub struct StripChart {
    /// Title line; empty: none.
    pub title: String,
    /// Second title line; empty: none.
    pub subtitle: String,
    /// Label of the group axis (e.g. "grid point"); empty: none.
    pub x_label: String,
    /// Value axis.
    pub y: Axis,
    /// Groups, left to right; an empty group keeps its column ("n = 0").
    pub groups: Vec<StripGroup>,
    /// Size in pixels.
    pub size: (u32, u32),
}

impl StripChart {
    /// A strip chart of the default size.
    pub fn new(title: impl Into<String>, y: Axis, groups: Vec<StripGroup>) -> Self {
        Self {
            title: title.into(),
            subtitle: String::new(),
            x_label: String::new(),
            y,
            groups,
            size: DEFAULT_SIZE,
        }
    }

    /// Draws the chart to `path` (PNG or SVG by extension), written atomically.
    pub fn write(&self, path: &Path) -> Result<(), FigureError> {
        super::super::render::ImageFormat::from_path(path)?;
        check_size(self.size)?;
        ensure_font()?;
        let values: Vec<Vec<f64>> = self
            .groups
            .iter()
            .map(|g| {
                let v = g.values.iter().copied();
                v.filter(|v| self.y.usable(*v)).collect()
            })
            .collect();
        let (w, h) = (self.size.0 as i32, self.size.1 as i32);
        let y = if self.groups.is_empty() {
            None
        } else {
            AxisPlan::new(&self.y, values.iter().flatten().copied(), 6)?
        };
        let mut legend = vec![
            LegendEntry::new("mean", Glyph::Bar(BLACK.to_rgba())),
            LegendEntry::new(
                "median",
                Glyph::Marker(Marker::Diamond, BLACK.to_rgba(), false),
            ),
        ];
        let banded = |g: &StripGroup, v: &Vec<f64>| {
            !v.is_empty() && g.resolution.is_some_and(f64::is_finite)
        };
        if self.groups.iter().zip(&values).any(|(g, v)| banded(g, v)) {
            legend.push(LegendEntry::new(
                "mean ± resolution",
                Glyph::Patch(RESOLUTION_BAND.to_rgba()),
            ));
        }
        let right = legend::width(&legend);
        let y_area = frame::y_area(
            y.iter()
                .flat_map(|p| p.major.iter().map(|(_, s)| s.as_str())),
        );
        let ng = self.groups.len().max(1);
        let slot = (w - y_area - right - PAD - PAD / 2) as f64 / ng as f64;
        let labels = GroupLabels::layout(&self.groups, slot);
        let label_h = labels.height();
        let counts: Vec<usize> = values.iter().map(Vec::len).collect();
        let n_labels = NLabels::layout(&counts, slot, |t| text_size(t, frame::SMALL).0);
        let fig = StripFigure {
            chart: self,
            values,
            y,
            labels,
            n_labels,
            legend: legend::fit(legend, h),
            right,
            y_area,
            x_area: frame::x_area(0, !self.x_label.is_empty()) + label_h,
            slot,
        };
        render(&fig, path)
    }
}

/// How the group labels are written under the plot.
enum GroupLabels {
    /// One line each, as plotters' tick labels.
    Across(Vec<String>),
    /// Wrapped at spaces into at most three centred lines each.
    Wrapped(Vec<Vec<String>>),
    /// Vertical, reading upwards: lines side by side, each at most [`VLABEL_MAX`] long.
    Vertical(Vec<Vec<String>>),
}

impl GroupLabels {
    fn layout(groups: &[StripGroup], slot: f64) -> Self {
        let max_w = (slot - 6.0) as i32;
        if groups.iter().all(|g| text_size(&g.label, TICK).0 <= max_w) {
            return Self::Across(groups.iter().map(|g| g.label.clone()).collect());
        }
        let wrapped: Vec<Vec<String>> = groups.iter().map(|g| wrap(&g.label, max_w)).collect();
        if wrapped
            .iter()
            .all(|l| l.len() <= 3 && l.iter().all(|s| text_size(s, TICK).0 <= max_w))
        {
            return Self::Wrapped(wrapped);
        }
        // Vertical: as many lines side by side as the column holds (at most three), of
        // about equal length; what still does not fit is shortened with "…".
        let line = text_size("Ag", TICK).1.max(1) * 6 / 5;
        let max_lines = (((slot - 4.0) / line as f64).floor() as usize).clamp(1, 3);
        Self::Vertical(
            groups
                .iter()
                .map(|g| vertical_lines(&g.label, max_lines))
                .collect(),
        )
    }

    /// Height (px) of the labels under the tick marks.
    fn height(&self) -> i32 {
        let line = text_size("Ag", TICK).1;
        match self {
            Self::Across(_) => line,
            Self::Wrapped(l) => line * l.iter().map(Vec::len).max().unwrap_or(1) as i32,
            Self::Vertical(l) => l
                .iter()
                .flatten()
                .map(|s| text_size(s, TICK).0)
                .max()
                .unwrap_or(0),
        }
    }
}

/// The fewest lines (up to `max_lines`) of about equal length that hold `label` vertically.
fn vertical_lines(label: &str, max_lines: usize) -> Vec<String> {
    let total = text_size(label, TICK).0;
    for nl in 1..=max_lines {
        let w = ((total as f64 / nl as f64 * 1.1) as i32 + 4).min(VLABEL_MAX);
        let lines = wrap(label, w);
        if lines.len() <= nl && lines.iter().all(|l| text_size(l, TICK).0 <= VLABEL_MAX) {
            return lines;
        }
    }
    let mut lines = wrap(label, VLABEL_MAX);
    if lines.len() > max_lines {
        let rest = lines[max_lines - 1..].join(" ");
        lines.truncate(max_lines - 1);
        lines.push(rest);
    }
    lines
        .iter()
        .map(|l| ellipsize(l, TICK, VLABEL_MAX))
        .collect()
}

/// Greedy word wrap at spaces to `max_w` px (a longer word stays on its own line).
fn wrap(text: &str, max_w: i32) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut cur = String::new();
    for word in text.split_whitespace() {
        let trial = if cur.is_empty() {
            word.to_string()
        } else {
            format!("{cur} {word}")
        };
        if cur.is_empty() || text_size(&trial, TICK).0 <= max_w {
            cur = trial;
        } else {
            lines.push(std::mem::take(&mut cur));
            cur = word.to_string();
        }
    }
    if !cur.is_empty() || lines.is_empty() {
        lines.push(cur);
    }
    lines
}

/// The n of each group over its column: "n = 10" where it fits, else "10"; where even that is
/// wider than a column (many groups: a design's points), the labels go on two staggered rows,
/// every other group on the upper one, each with two columns' width.
#[derive(Debug, Clone, PartialEq)]
struct NLabels {
    /// Text and row (0: the one next to the plot) per group; "" where nothing fits.
    labels: Vec<(String, i32)>,
    /// 1 or 2.
    rows: i32,
}

impl NLabels {
    /// From the groups' counts, the column width `slot` (px) and a text width measure.
    fn layout(counts: &[usize], slot: f64, width: impl Fn(&str) -> i32) -> Self {
        let fit = |n: usize, room: f64| {
            [format!("n = {n}"), n.to_string()]
                .into_iter()
                .find(|t| width(t) as f64 <= room - 4.0)
        };
        let one: Vec<Option<String>> = counts.iter().map(|&n| fit(n, slot)).collect();
        if one.iter().all(Option::is_some) {
            let labels = one
                .into_iter()
                .map(|t| (t.unwrap_or_default(), 0))
                .collect();
            return Self { labels, rows: 1 };
        }
        let labels = counts
            .iter()
            .enumerate()
            .map(|(k, &n)| (fit(n, 2.0 * slot).unwrap_or_default(), (k % 2) as i32))
            .collect();
        Self { labels, rows: 2 }
    }

    /// Height (px) of the rows over the plot.
    fn height(&self) -> i32 {
        self.rows * (text_size("n = 0", frame::SMALL).1 + 2) + 6
    }
}

/// Longest vertical group label (px).
const VLABEL_MAX: i32 = px(100.0);

/// Fill of the mean ± resolution band: light enough for the dots to read over it.
const RESOLUTION_BAND: RGBColor = RGBColor(222, 222, 222);

struct StripFigure<'a> {
    chart: &'a StripChart,
    /// Drawable values per group.
    values: Vec<Vec<f64>>,
    y: Option<AxisPlan>,
    labels: GroupLabels,
    n_labels: NLabels,
    legend: Vec<LegendEntry>,
    right: i32,
    y_area: i32,
    x_area: i32,
    /// Column width (px), estimated before layout.
    slot: f64,
}

impl Renderable for StripFigure<'_> {
    fn size(&self) -> (u32, u32) {
        self.chart.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError> {
        root.fill(&WHITE).map_err(draw_err)?;
        let area = frame::titles(root, &self.chart.title, &self.chart.subtitle)?;
        let (w, _) = area.dim_in_pixel();
        let (area, side) = area.split_horizontally(w as i32 - self.right);
        legend::draw(
            &side,
            &self.legend,
            frame::PLOT_TOP + self.n_labels.height(),
        )?;
        let ng = self.chart.groups.len();
        let y = match &self.y {
            Some(y) if ng > 0 => y.clone(),
            _ => AxisPlan::empty(&self.chart.y),
        };
        let centres: Vec<f64> = (0..ng).map(|k| k as f64).collect();
        let x = Keyed::linear(-0.5, ng.max(1) as f64 - 0.5, centres, Vec::new());
        if y.scale == Scale::Log {
            let ys = Keyed::log(y.lo, y.hi, y.major_values(), y.minor.clone());
            self.draw_on(root, &area, x, ys, &y)
        } else {
            let ys = Keyed::linear(y.lo, y.hi, y.major_values(), Vec::new());
            self.draw_on(root, &area, x, ys, &y)
        }
    }
}

impl StripFigure<'_> {
    fn draw_on<DB: DrawingBackend, Y>(
        &self,
        root: &DrawingArea<DB, Shift>,
        area: &DrawingArea<DB, Shift>,
        xs: Keyed<plotters::coord::types::RangedCoordf64>,
        ys: Keyed<Y>,
        y: &AxisPlan,
    ) -> Result<(), FigureError>
    where
        Y: Ranged<ValueType = f64>,
    {
        let ng = self.chart.groups.len();
        let mut chart = ChartBuilder::on(area)
            .margin_top(frame::PLOT_TOP + if ng > 0 { self.n_labels.height() } else { 0 })
            .margin_left(PAD)
            .margin_bottom(PAD / 2)
            .margin_right(PAD / 2)
            .x_label_area_size(self.x_area)
            .y_label_area_size(self.y_area)
            .build_cartesian_2d(xs, ys)
            .map_err(draw_err)?;
        // One-line group labels are plotters' tick labels; wrapped and vertical ones are
        // drawn in `group_texts`: plotters draws one line per tick label, and centres a
        // rotated one on its tick (half of it would lie inside the plot).
        let label_of = |v: &f64| {
            let k = v.round();
            match &self.labels {
                GroupLabels::Across(l) if (v - k).abs() < 1e-9 && k >= 0.0 => {
                    l.get(k as usize).cloned().unwrap_or_default()
                }
                _ => String::new(),
            }
        };
        let yf = |v: &f64| y.tick_label(*v);
        let (_, hy) = chart.plotting_area().dim_in_pixel();
        let mut mesh = chart.configure_mesh();
        mesh.x_label_formatter(&label_of)
            .y_label_formatter(&yf)
            .label_style(font(TICK))
            .axis_desc_style(font(frame::LABEL))
            .bold_line_style(RGBColor(225, 225, 225))
            .light_line_style(RGBColor(200, 200, 200))
            .disable_x_mesh()
            .set_all_tick_mark_size(frame::TICK_LEN);
        if !self.chart.x_label.is_empty() {
            mesh.x_desc(self.chart.x_label.as_str());
        }
        if !y.label.is_empty() {
            mesh.y_desc(ellipsize(&y.label, frame::LABEL, hy as i32));
        }
        mesh.draw().map_err(draw_err)?;
        // The column separators (light mesh lines) are drawn by the mesh only when the
        // x mesh is on; draw them as paths over the y grid.
        let (lo, hi) = (
            y.t_clamped(y.lo).unwrap_or(0.0),
            y.t_clamped(y.hi).unwrap_or(1.0),
        );
        chart
            .draw_series((1..ng).map(|k| {
                let x = k as f64 - 0.5;
                PathElement::new(
                    vec![(x, lo), (x, hi)],
                    RGBColor(215, 215, 215).stroke_width(1),
                )
            }))
            .map_err(draw_err)?;
        if ng == 0 || self.y.is_none() {
            let style = font(frame::TITLE)
                .color(&RGBColor(120, 120, 120))
                .pos(Pos::new(HPos::Center, VPos::Center));
            let mid = (0.5 * (ng.max(1) as f64 - 1.0), y.mid());
            chart
                .draw_series(std::iter::once(Text::new("no data", mid, style)))
                .map_err(draw_err)?;
            self.group_texts(root, &chart)?;
            return frame::close(root, &chart);
        }
        let plot_w = chart.plotting_area().dim_in_pixel().0 as f64;
        let unit = 1.0 / (plot_w / ng as f64).max(1.0); // one pixel in column units
        let jitter = (0.55 * self.slot).min(220.0) * unit;
        let half = (0.4 * self.slot).min(165.0) * unit;
        let nonnegative = self.values.iter().flatten().all(|v| *v >= 0.0);
        for (k, vals) in self.values.iter().enumerate() {
            if vals.is_empty() {
                continue;
            }
            let cx = k as f64;
            let color = palette(k).mix(0.55);
            let r = if vals.len() > 300 { px(0.6) } else { px(1.4) };
            let mean = vals.iter().sum::<f64>() / vals.len() as f64;
            let res = self.chart.groups[k].resolution.filter(|q| q.is_finite());
            if let Some(q) = res {
                // A metric that is never negative in the chart (|deflection|, lengths) has no
                // band below 0; clamped to the axis, the band never widens the value range.
                let low = if nonnegative {
                    (mean - q).max(0.0)
                } else {
                    mean - q
                };
                if let (Some(a), Some(b)) = (y.t_clamped(low), y.t_clamped(mean + q)) {
                    chart
                        .draw_series(std::iter::once(Rectangle::new(
                            [(cx - half, a), (cx + half, b)],
                            RESOLUTION_BAND.filled(),
                        )))
                        .map_err(draw_err)?;
                }
            }
            // Golden-ratio jitter: deterministic, evenly spread, the same on every rerun.
            let dots = vals.iter().enumerate().filter_map(|(i, &v)| {
                let off = ((i as f64 * 0.618_033_988_749_895 + 0.5) % 1.0 - 0.5) * jitter;
                y.t(v)
                    .map(|c| Circle::new((cx + off, c), r, color.filled()))
            });
            chart.draw_series(dots).map_err(draw_err)?;
            if let Some(m) = y.t(mean) {
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(cx - half, m), (cx + half, m)],
                        BLACK.stroke_width(px(1.4) as u32),
                    )))
                    .map_err(draw_err)?;
            }
            if let Some(m) = y.t(median(vals)) {
                chart
                    .draw_series(std::iter::once(Marker::Diamond.at(
                        (cx, m),
                        px(2.4),
                        BLACK.to_rgba(),
                        false,
                    )))
                    .map_err(draw_err)?;
            }
        }
        self.group_texts(root, &chart)?;
        frame::close(root, &chart)
    }

    /// n over each column and, when they do not fit across, the vertical group labels under
    /// the plot (their top end at the tick marks, reading upwards).
    fn group_texts<DB: DrawingBackend, X: Ranged<ValueType = f64>, Y: Ranged<ValueType = f64>>(
        &self,
        root: &DrawingArea<DB, Shift>,
        chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
    ) -> Result<(), FigureError> {
        let (xr, yr) = chart.plotting_area().get_pixel_range();
        let ng = self.chart.groups.len();
        let col = |k: usize| {
            let w = (xr.end - xr.start) as f64;
            xr.start + ((k as f64 + 0.5) / ng.max(1) as f64 * w).round() as i32
        };
        let grey = RGBColor(70, 70, 70);
        let n_style = font(frame::SMALL)
            .color(&grey)
            .pos(Pos::new(HPos::Center, VPos::Bottom));
        let row_h = text_size("n = 0", frame::SMALL).1 + 2;
        for (k, (t, row)) in self.n_labels.labels.iter().enumerate() {
            root.draw_text(t, &n_style, (col(k), yr.start - 4 - row * row_h))
                .map_err(draw_err)?;
        }
        let line = text_size("Ag", TICK).1;
        let top = yr.end + frame::TICK_LEN + 6;
        match &self.labels {
            GroupLabels::Across(_) => {}
            GroupLabels::Wrapped(l) => {
                let style = font(TICK).pos(Pos::new(HPos::Center, VPos::Top));
                for (k, lines) in l.iter().enumerate() {
                    for (i, t) in lines.iter().enumerate() {
                        root.draw_text(t, &style, (col(k), top + i as i32 * line))
                            .map_err(draw_err)?;
                    }
                }
            }
            GroupLabels::Vertical(l) => {
                let style = font(TICK)
                    .transform(FontTransform::Rotate270)
                    .pos(Pos::new(HPos::Right, VPos::Top));
                // Lines side by side at 1.2 × the text height, centred on the column, the
                // first line leftmost.
                let step = line * 6 / 5;
                for (k, lines) in l.iter().enumerate() {
                    let nl = lines.len() as i32;
                    for (i, t) in lines.iter().enumerate() {
                        let x = col(k) - line / 2 + (2 * i as i32 - (nl - 1)) * step / 2;
                        root.draw_text(t, &style, (x, top)).map_err(draw_err)?;
                    }
                }
            }
        }
        Ok(())
    }
}

impl AxisPlan {
    fn mid(&self) -> f64 {
        match self.scale {
            Scale::Linear => 0.5 * (self.lo + self.hi),
            Scale::Log => (self.lo * self.hi).sqrt(),
        }
    }
}

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    }
}

#[cfg(test)]
mod tests {
    use super::{NLabels, median};

    // Widths of a 6 px-per-character font: "n = 10" is 36 px, "10" 12 px.
    fn width(t: &str) -> i32 {
        6 * t.chars().count() as i32
    }

    #[test]
    fn every_group_gets_its_n_on_one_row_or_two() {
        // Wide columns: "n = 10" on one row.
        let l = NLabels::layout(&[10, 3], 60.0, width);
        assert_eq!(l.rows, 1);
        assert_eq!(l.labels, vec![("n = 10".into(), 0), ("n = 3".into(), 0)]);
        // 14 px columns: "9" fits one (6 ≤ 10) but "10" does not (12 > 10), so all go on two
        // staggered rows with 24 px each: every group is labelled, none is left blank.
        let l = NLabels::layout(&[1, 10, 9, 10], 14.0, width);
        assert_eq!(l.rows, 2);
        let texts: Vec<&str> = l.labels.iter().map(|(t, _)| t.as_str()).collect();
        assert_eq!(texts, ["1", "10", "9", "10"]);
        let rows: Vec<i32> = l.labels.iter().map(|&(_, r)| r).collect();
        assert_eq!(rows, [0, 1, 0, 1]);
    }

    #[test]
    fn median_of_even_and_odd() {
        assert_eq!(median(&[3.0, 1.0, 2.0, 10.0]), 2.5);
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert!(median(&[]).is_nan());
    }
}
