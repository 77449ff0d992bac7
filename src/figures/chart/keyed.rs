//! A coordinate with the ticks the axis plan chose.
//!
//! Hand-written because plotters' own `WithKeyPoints` keeps its inner coordinate's
//! formatting marker, and `RangedCoordf64`'s (`NoDefaultFormatting`) leaves
//! `WithKeyPoints<RangedCoordf64>` without the `ValueFormatter` that `configure_mesh`
//! requires, even when every label comes from a custom formatter.

use std::ops::Range;

use plotters::coord::combinators::{IntoLogRange, LogCoord};
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::types::RangedCoordf64;

/// `inner`'s mapping with the given labelled (`bold`) and unlabelled (`light`) ticks.
pub(crate) struct Keyed<R> {
    inner: R,
    bold: Vec<f64>,
    light: Vec<f64>,
}

impl Keyed<RangedCoordf64> {
    /// A linear axis lo..hi.
    pub(crate) fn linear(lo: f64, hi: f64, bold: Vec<f64>, light: Vec<f64>) -> Self {
        Self {
            inner: (lo..hi).into(),
            bold,
            light,
        }
    }
}

impl Keyed<LogCoord<f64>> {
    /// A log axis lo..hi (both > 0).
    pub(crate) fn log(lo: f64, hi: f64, bold: Vec<f64>, light: Vec<f64>) -> Self {
        Self {
            inner: (lo..hi).log_scale().into(),
            bold,
            light,
        }
    }
}

impl<R: Ranged<ValueType = f64>> Ranged for Keyed<R> {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.bold.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.inner.range()
    }

    fn axis_pixel_range(&self, limit: (i32, i32)) -> Range<i32> {
        self.inner.axis_pixel_range(limit)
    }
}
