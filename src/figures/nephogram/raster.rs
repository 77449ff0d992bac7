//! From a lattice field to pixels: the shown window (crop), the colour range, and the
//! resampling of cells to an RGB raster (one colour per cell, or several cells per pixel
//! combined by [`Downsample`]).

use super::super::colormap::{BACKGROUND_COLOR, NAN_COLOR, lut_index};
use super::super::{Field2D, FigureError};
use super::{Downsample, ValueRange, Window};

/// The part of `field` inside `window`: the cells whose centres lie in it. An error when
/// the window is not finite, is empty or holds no cell.
pub(crate) fn crop(field: &Field2D, window: &Window) -> Result<Field2D, FigureError> {
    let Window {
        x: (wx0, wx1),
        y: (wy0, wy1),
    } = *window;
    if !([wx0, wx1, wy0, wy1].iter().all(|v| v.is_finite()) && wx0 < wx1 && wy0 < wy1) {
        return Err(FigureError::InvalidOptions(format!(
            "crop window x {wx0}..{wx1}, y {wy0}..{wy1} must be finite and non-empty"
        )));
    }
    // First and last index with the centre inside [lo, hi] (tolerance: rounding of lo/dx).
    let range = |lo: f64, hi: f64, origin: f64, n: usize| -> Option<(usize, usize)> {
        let a = ((lo - origin) / field.dx - 1e-9).ceil().max(0.0);
        let b = ((hi - origin) / field.dx + 1e-9)
            .floor()
            .min(n as f64 - 1.0);
        (a <= b).then_some((a as usize, b as usize))
    };
    let (Some((i0, i1)), Some((j0, j1))) = (
        range(wx0, wx1, field.x0, field.nx),
        range(wy0, wy1, field.y0, field.ny),
    ) else {
        return Err(FigureError::InvalidOptions(format!(
            "crop window x {wx0}..{wx1} m, y {wy0}..{wy1} m holds no lattice cell"
        )));
    };
    let (nx, ny) = (i1 - i0 + 1, j1 - j0 + 1);
    let mut values = Vec::with_capacity(nx * ny);
    let mut present = Vec::new();
    for j in j0..=j1 {
        let row = j * field.nx;
        values.extend_from_slice(&field.values[row + i0..=row + i1]);
        if !field.present.is_empty() {
            present.extend_from_slice(&field.present[row + i0..=row + i1]);
        }
    }
    let (x0, y0) = field.cell_centre(i0, j0);
    Ok(Field2D {
        nx,
        ny,
        dx: field.dx,
        x0,
        y0,
        values,
        present,
    })
}

/// The colour range for `range` over the finite values of the present points of `fields`.
pub(crate) fn resolve_range<'a>(
    range: ValueRange,
    fields: impl Iterator<Item = &'a Field2D>,
) -> Result<(f64, f64), FigureError> {
    let finite = fields.flat_map(|f| {
        f.values
            .iter()
            .enumerate()
            .filter(|&(k, v)| v.is_finite() && f.is_present(k))
            .map(|(_, v)| *v)
    });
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
            let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
            if lo > hi { (0.0, 1.0) } else { (lo, hi) }
        }
        ValueRange::SymmetricAuto => {
            let a = finite.fold(0.0f64, |a, v| a.max(v.abs()));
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

/// A `w × h` RGB colour ramp of `lut`: bottom to top when `vertical`, else left to right.
pub(crate) fn gradient(w: u32, h: u32, lut: &[[u8; 3]], vertical: bool) -> Vec<u8> {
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

#[cfg(test)]
mod tests {
    use super::*;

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

    #[test]
    fn crop_keeps_the_cells_inside() -> Result<(), FigureError> {
        // 10 × 5 cells of 1 mm, centres at 0.5, 1.5, ... mm; value = column index.
        let values = (0..50).map(|k| (k % 10) as f64).collect();
        let f = Field2D::new(10, 5, 1e-3, 0.5e-3, 0.5e-3, values);
        let c = crop(
            &f,
            &Window {
                x: (2e-3, 6e-3),
                y: (0.0, 2e-3),
            },
        )?;
        // Centres 2.5, 3.5, 4.5, 5.5 mm in x; 0.5, 1.5 mm in y.
        assert_eq!((c.nx, c.ny), (4, 2));
        assert_eq!(c.values, vec![2.0, 3.0, 4.0, 5.0, 2.0, 3.0, 4.0, 5.0]);
        assert!((c.x0 - 2.5e-3).abs() < 1e-15);
        let outside = Window {
            x: (1.0, 2.0),
            y: (0.0, 1.0),
        };
        assert!(crop(&f, &outside).is_err());
        Ok(())
    }
}
