//! Colours and marker shapes of chart layers, and the marker as a plotters element.
//!
//! The marker is a small custom element (plotters' documented extension point, `Drawable` +
//! `PointCollection`) rather than an `EmptyElement` composition: composed elements carry
//! the backend type, and plotters' higher-ranked bounds then demand a `'static` backend,
//! which a bitmap backend over a borrowed buffer is not.

use plotters::element::{Drawable, PointCollection};
use plotters::prelude::*;
use plotters::style::{Color as _, RGBAColor};
use plotters_backend::{BackendCoord, DrawingErrorKind};

use super::super::print::px;
use super::layer::Color;

/// Tableau-10 colours (grey replaced by near-black, since grey means "no value" in the
/// nephograms).
const PALETTE: [(u8, u8, u8); 10] = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (30, 30, 30),
    (188, 189, 34),
    (23, 190, 207),
];

/// Palette entry `k` (cycled).
pub(crate) fn palette(k: usize) -> RGBColor {
    let (r, g, b) = PALETTE[k % PALETTE.len()];
    RGBColor(r, g, b)
}

/// A resolved layer colour and, for data layers, its marker.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Paint {
    pub(crate) color: RGBColor,
    pub(crate) marker: Marker,
}

impl Paint {
    pub(crate) fn rgba(&self) -> RGBAColor {
        self.color.to_rgba()
    }
}

/// Resolves [`Color`]s in layer order (see [`Color::Auto`]).
pub(crate) struct PaintBox {
    next: usize,
    last: Option<Paint>,
}

impl PaintBox {
    pub(crate) fn new() -> Self {
        Self {
            next: 0,
            last: None,
        }
    }

    pub(crate) fn resolve(&mut self, color: Color, is_data: bool) -> Paint {
        let p = match color {
            Color::Rgb([r, g, b]) => Paint {
                color: RGBColor(r, g, b),
                marker: Marker::of(self.next),
            },
            Color::Palette(k) => Paint {
                color: palette(k),
                marker: Marker::of(k),
            },
            Color::Auto if is_data => Paint {
                color: palette(self.next),
                marker: Marker::of(self.next),
            },
            Color::Auto => self.last.unwrap_or(Paint {
                color: BLACK,
                marker: Marker::Circle,
            }),
        };
        if is_data {
            if !matches!(color, Color::Palette(_)) {
                self.next += 1;
            }
            self.last = Some(p);
        }
        p
    }
}

/// Marker shapes, cycled per data layer so that series differ without colour too.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Marker {
    Circle,
    Square,
    Triangle,
    Diamond,
    TriangleDown,
}

impl Marker {
    pub(crate) fn of(k: usize) -> Self {
        [
            Marker::Circle,
            Marker::Square,
            Marker::Triangle,
            Marker::Diamond,
            Marker::TriangleDown,
        ][k % 5]
    }

    /// This marker as an element at `at` (a data or a pixel coordinate).
    pub(crate) fn at<C>(self, at: C, r: i32, color: RGBAColor, filled: bool) -> MarkerElement<C> {
        MarkerElement {
            at,
            marker: self,
            r,
            color,
            filled,
        }
    }

    /// Draws the marker of radius `r` px centred on `c`: filled, or hollow (white inside,
    /// a 0.7 pt outline in `color`).
    pub(crate) fn draw_on<DB: DrawingBackend>(
        self,
        backend: &mut DB,
        (x, y): BackendCoord,
        r: i32,
        color: RGBAColor,
        filled: bool,
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        let fill = if filled { color } else { WHITE.to_rgba() };
        let edge = color.stroke_width(if filled { px(0.35) } else { px(0.7) } as u32);
        let rf = r as f64;
        let poly = |pts: &[(f64, f64)]| -> Vec<BackendCoord> {
            pts.iter()
                .map(|(dx, dy)| (x + (dx * rf).round() as i32, y + (dy * rf).round() as i32))
                .collect()
        };
        let pts = match self {
            Marker::Circle => {
                backend.draw_circle((x, y), r.max(1) as u32, &fill.filled(), true)?;
                return backend.draw_circle((x, y), r.max(1) as u32, &edge, false);
            }
            Marker::Square => poly(&[(-0.85, -0.85), (0.85, -0.85), (0.85, 0.85), (-0.85, 0.85)]),
            Marker::Triangle => poly(&[(0.0, -1.2), (1.1, 0.8), (-1.1, 0.8)]),
            Marker::TriangleDown => poly(&[(0.0, 1.2), (1.1, -0.8), (-1.1, -0.8)]),
            Marker::Diamond => poly(&[(0.0, -1.25), (1.0, 0.0), (0.0, 1.25), (-1.0, 0.0)]),
        };
        backend.fill_polygon(pts.clone(), &fill.filled())?;
        let mut ring = pts.clone();
        ring.push(pts[0]);
        backend.draw_path(ring, &edge)
    }
}

/// A marker as a plotters element anchored at one coordinate.
pub(crate) struct MarkerElement<C> {
    at: C,
    marker: Marker,
    r: i32,
    color: RGBAColor,
    filled: bool,
}

impl<'a, C: 'a> PointCollection<'a, C> for &'a MarkerElement<C> {
    type Point = &'a C;
    type IntoIter = std::iter::Once<&'a C>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<C, DB: DrawingBackend> Drawable<DB> for MarkerElement<C> {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        mut points: I,
        backend: &mut DB,
        _: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        match points.next() {
            Some(c) => self
                .marker
                .draw_on(backend, c, self.r, self.color, self.filled),
            None => Ok(()),
        }
    }
}
