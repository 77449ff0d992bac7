//! A scalar field on the uniform square lattice: the damage field the crack metrics measure
//! and the fields the nephograms draw are the same data, so they are one type.

/// A scalar field on the uniform square lattice.
///
/// Cell (i, j), 0 ≤ i < `nx`, 0 ≤ j < `ny`, has its centre at (`x0` + i·`dx`, `y0` + j·`dx`)
/// and its value at `values[j * nx + i]` (row-major, rows of constant y; y increases upwards).
/// Plain data: nothing validates eagerly, [`Field2D::is_consistent`] tells whether the vectors
/// and the geometry agree, and every consumer treats an inconsistent field as an error or as
/// "nothing there", never as a panic.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Field2D {
    /// Number of columns (x direction).
    pub nx: usize,
    /// Number of rows (y direction).
    pub ny: usize,
    /// Lattice spacing Δx (m).
    pub dx: f64,
    /// x of the centre of cell (0, 0) (m).
    pub x0: f64,
    /// y of the centre of cell (0, 0) (m).
    pub y0: f64,
    /// One value per cell, row-major, `nx * ny` long.
    pub values: Vec<f64>,
    /// `false` where the lattice has no point (deleted points, e.g. the beam's notch slot).
    /// Either empty (every cell present) or `nx * ny` long.
    pub present: Vec<bool>,
}

impl Field2D {
    /// A field on which every cell carries a point.
    pub fn new(nx: usize, ny: usize, dx: f64, x0: f64, y0: f64, values: Vec<f64>) -> Self {
        Self {
            nx,
            ny,
            dx,
            x0,
            y0,
            values,
            present: Vec::new(),
        }
    }

    /// A field of zeros with every cell present.
    pub fn zeros(nx: usize, ny: usize, dx: f64, x0: f64, y0: f64) -> Self {
        Self::new(nx, ny, dx, x0, y0, vec![0.0; nx.saturating_mul(ny)])
    }

    /// Centre (x, y) of cell (i, j) in metres.
    pub fn cell_centre(&self, i: usize, j: usize) -> (f64, f64) {
        (self.x0 + i as f64 * self.dx, self.y0 + j as f64 * self.dx)
    }

    /// True when the vectors have the advertised lengths, `dx` is positive and finite and the
    /// origin and the far corner are finite.
    pub fn is_consistent(&self) -> bool {
        let Some(n) = self.nx.checked_mul(self.ny) else {
            return false;
        };
        let (x1, y1) = (
            self.x0 + self.nx as f64 * self.dx,
            self.y0 + self.ny as f64 * self.dx,
        );
        self.values.len() == n
            && (self.present.is_empty() || self.present.len() == n)
            && self.dx.is_finite()
            && self.dx > 0.0
            && self.x0.is_finite()
            && self.y0.is_finite()
            && x1.is_finite()
            && y1.is_finite()
    }

    /// Whether cell k (row-major) carries a point.
    pub fn is_present(&self, k: usize) -> bool {
        self.present
            .get(k)
            .copied()
            .unwrap_or(self.present.is_empty())
    }

    /// Domain extent (x_min, x_max, y_min, y_max) in metres: cell edges, not centres.
    pub fn extent(&self) -> (f64, f64, f64, f64) {
        let h = 0.5 * self.dx;
        (
            self.x0 - h,
            self.x0 + (self.nx as f64 - 0.5) * self.dx,
            self.y0 - h,
            self.y0 + (self.ny as f64 - 0.5) * self.dx,
        )
    }
}
