//! Uniform square lattice with a ghost frame.
//!
//! Cell (i, j), 0 ≤ i < nx, 0 ≤ j < ny, carries a point at its centre (x0 + i·Δx, y0 + j·Δx)
//! with area Δx² (SPEC §1.1). Arrays are stored over a padded grid of width nx + 2·pad and
//! height ny + 2·pad, row-major, so that every neighbour offset of the horizon stays in bounds
//! and the force loop needs no boundary branches: ghost cells are absent points whose bonds
//! never exist.

use crate::model::ModelError;

#[derive(Debug, Clone, PartialEq)]
/// The uniform square lattice of points with a ghost frame of `pad` cells.
pub struct Lattice {
    /// Interior columns.
    pub nx: usize,
    /// Interior rows.
    pub ny: usize,
    /// Δx, m.
    pub dx: f64,
    /// Centre of cell (0, 0), m.
    pub x0: f64,
    /// y of the centre of cell (0, 0), m.
    pub y0: f64,
    /// Ghost frame width in cells (≥ the horizon radius in cells).
    pub pad: usize,
    present: Vec<bool>,
}

impl Lattice {
    /// An nx × ny lattice covering [0, nx·Δx] × [0, ny·Δx], every point present.
    pub fn new(nx: usize, ny: usize, dx: f64, pad: usize) -> Result<Lattice, ModelError> {
        if nx == 0 || ny == 0 {
            return Err(ModelError::invalid(
                "scene.spacing",
                format!("gives an empty lattice ({nx} × {ny} points)"),
            ));
        }
        crate::model::material::positive("scene.spacing", dx)?;
        let w = nx + 2 * pad;
        let h = ny + 2 * pad;
        let mut present = vec![false; w * h];
        for j in 0..ny {
            let row = (j + pad) * w + pad;
            present[row..row + nx].fill(true);
        }
        Ok(Lattice {
            nx,
            ny,
            dx,
            x0: 0.5 * dx,
            y0: 0.5 * dx,
            pad,
            present,
        })
    }

    /// Padded row length.
    pub fn width(&self) -> usize {
        self.nx + 2 * self.pad
    }

    /// Padded column height.
    pub fn height(&self) -> usize {
        self.ny + 2 * self.pad
    }

    /// Padded array length.
    pub fn cells(&self) -> usize {
        self.width() * self.height()
    }

    /// Padded index of interior cell (i, j).
    #[inline]
    pub fn index(&self, i: usize, j: usize) -> usize {
        (j + self.pad) * self.width() + i + self.pad
    }

    /// Interior cell of a padded index, if it is inside the lattice.
    pub fn cell_of(&self, idx: usize) -> Option<(usize, usize)> {
        let w = self.width();
        let (r, c) = (idx / w, idx % w);
        if r < self.pad || c < self.pad || r >= self.pad + self.ny || c >= self.pad + self.nx {
            return None;
        }
        Some((c - self.pad, r - self.pad))
    }

    /// Coordinates of the centre of cell (i, j), m.
    #[inline]
    pub fn position(&self, i: usize, j: usize) -> (f64, f64) {
        (self.x0 + i as f64 * self.dx, self.y0 + j as f64 * self.dx)
    }

    #[inline]
    /// Whether padded cell `idx` carries a point (the ghost frame and deleted points do not).
    pub fn is_present(&self, idx: usize) -> bool {
        self.present[idx]
    }

    /// Presence over the padded grid.
    pub fn presence(&self) -> &[bool] {
        &self.present
    }

    /// Deletes every point whose centre satisfies `inside`; returns how many were deleted.
    pub fn delete_where(&mut self, inside: impl Fn(f64, f64) -> bool) -> usize {
        let mut n = 0;
        for j in 0..self.ny {
            for i in 0..self.nx {
                let (x, y) = self.position(i, j);
                let idx = self.index(i, j);
                if self.present[idx] && inside(x, y) {
                    self.present[idx] = false;
                    n += 1;
                }
            }
        }
        n
    }

    /// Number of present points.
    pub fn point_count(&self) -> usize {
        self.present.iter().filter(|&&p| p).count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // The paper's beam: 600 × 100 at Δx = 1 mm, a 4 mm × 40 mm slot removes 160 points.
    #[test]
    fn beam_notch_deletes_160_points() {
        let mut l = Lattice::new(600, 100, 1e-3, 6).unwrap();
        let n = l.delete_where(|x, y| (x - 0.3).abs() < 0.002 && y < 0.04);
        assert_eq!(n, 160);
        assert_eq!(l.point_count(), 59_840);
    }

    #[test]
    fn index_round_trips() {
        let l = Lattice::new(7, 5, 1.0, 3).unwrap();
        for j in 0..5 {
            for i in 0..7 {
                assert_eq!(l.cell_of(l.index(i, j)), Some((i, j)));
            }
        }
        assert_eq!(l.cell_of(0), None);
    }
}
