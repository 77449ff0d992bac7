//! Input types: the geometry a crack is measured against, and the padded cell grid the
//! analysis walks on. The damage field itself is a [`Field2D`] (`load_damage` values).
//!
//! Plain data. Nothing here validates eagerly: an inconsistent field (wrong vector lengths,
//! non-positive spacing, non-finite coordinates) is reported by [`Field2D::is_consistent`] and
//! analysed as a field without a crack, so a bad run can never make the metrics panic.

use crate::common::Field2D;

/// Default `load_damage` threshold for a crack point (SPEC §3).
pub const DEFAULT_CRACK_THRESHOLD: f64 = 0.4;

/// The mirror axis for the asymmetry index.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MirrorAxis {
    /// The vertical line x = `x` (beam: x = L/2).
    Vertical {
        /// Position of the axis (m).
        x: f64,
    },
    /// The horizontal line y = `y` (plate: y = H, the mid-height of a plate of height 2H).
    Horizontal {
        /// Position of the axis (m).
        y: f64,
    },
}

/// Where the crack starts, which way it is expected to run, and the scales used to clean it.
#[derive(Debug, Clone, PartialEq)]
pub struct CrackGeometry {
    /// Notch tip (x, y) in metres; it may lie between lattice points.
    pub notch_tip: (f64, f64),
    /// Half-width (m) of the notch end (beam slot: 2 mm; a bond-cut notch: 0). Crack points
    /// within `notch_half_width + 2·dx` of the notch tip seed the crack.
    pub notch_half_width: f64,
    /// Nominal crack direction, a unit vector (beam: (0, 1) up; plate: (1, 0) along +x).
    pub direction: (f64, f64),
    /// Unit vector, normal to `direction`, towards which a deflection counts as positive
    /// (beam: (1, 0), "to the right"; plate: (0, 1), towards +y).
    pub positive_side: (f64, f64),
    /// Mirror axis of the asymmetry index.
    pub mirror_axis: MirrorAxis,
    /// Horizon δ (m): sets the spur-pruning length 2δ, the largest hole that is filled and the
    /// shortest chord for which a deflection angle is defined.
    pub horizon: f64,
    /// Crack-point threshold on `load_damage` (default [`DEFAULT_CRACK_THRESHOLD`]).
    pub threshold: f64,
}

impl CrackGeometry {
    /// Three-point-bending beam of length `length` with a notch slot of width `notch_width`
    /// and depth `notch_depth` at mid-span of the bottom edge (y = 0): tip (L/2, depth),
    /// nominal direction up, positive deflection towards +x, mirror axis x = L/2.
    pub fn beam(length: f64, notch_depth: f64, notch_width: f64, horizon: f64) -> Self {
        Self {
            notch_tip: (0.5 * length, notch_depth),
            notch_half_width: 0.5 * notch_width,
            direction: (0.0, 1.0),
            positive_side: (1.0, 0.0),
            mirror_axis: MirrorAxis::Vertical { x: 0.5 * length },
            horizon,
            threshold: DEFAULT_CRACK_THRESHOLD,
        }
    }

    /// Plate of height 2H (`half_height` = H) with a notch from the left edge along mid-height
    /// to x = `notch_tip_x`: tip (x, H), nominal direction +x, positive deflection towards +y,
    /// mirror axis y = H.
    pub fn plate(notch_tip_x: f64, half_height: f64, horizon: f64) -> Self {
        Self {
            notch_tip: (notch_tip_x, half_height),
            notch_half_width: 0.0,
            direction: (1.0, 0.0),
            positive_side: (0.0, 1.0),
            mirror_axis: MirrorAxis::Horizontal { y: half_height },
            horizon,
            threshold: DEFAULT_CRACK_THRESHOLD,
        }
    }
}

/// The field's lattice with one layer of padding cells around it, so that every cell of the
/// field has all eight neighbours in the padded array (padding cells are never crack).
#[derive(Debug, Clone)]
pub(crate) struct CellGrid {
    pub nx: usize,
    pub ny: usize,
    /// Padded width nx + 2.
    pub w: usize,
    /// Padded length (nx + 2)(ny + 2).
    pub len: usize,
    pub dx: f64,
    pub x0: f64,
    pub y0: f64,
}

/// Ring of the eight neighbours, counter-clockwise from east: E, NE, N, NW, W, SW, S, SE.
pub(crate) const RING: [(isize, isize); 8] = [
    (1, 0),
    (1, 1),
    (0, 1),
    (-1, 1),
    (-1, 0),
    (-1, -1),
    (0, -1),
    (1, -1),
];

impl CellGrid {
    /// The padded lattice of a consistent field (None otherwise).
    pub fn of(field: &Field2D) -> Option<Self> {
        if !field.is_consistent() || field.nx == 0 || field.ny == 0 {
            return None;
        }
        let w = field.nx.checked_add(2)?;
        let h = field.ny.checked_add(2)?;
        let len = w.checked_mul(h)?;
        // Padded indices are handled as isize offsets and skeleton points are numbered with
        // u32: lattices beyond 4·10⁹ points are refused (analysed as "no crack").
        if len > u32::MAX as usize - 1 {
            return None;
        }
        Some(Self {
            nx: field.nx,
            ny: field.ny,
            w,
            len,
            dx: field.dx,
            x0: field.x0,
            y0: field.y0,
        })
    }

    /// Padded index of field cell (i, j).
    pub fn pad(&self, i: usize, j: usize) -> usize {
        (j + 1) * self.w + i + 1
    }

    /// Field cell (i, j) of an interior padded index.
    pub fn unpad(&self, p: usize) -> (usize, usize) {
        (
            (p % self.w).saturating_sub(1),
            (p / self.w).saturating_sub(1),
        )
    }

    /// Row-major field index of an interior padded index.
    pub fn field_index(&self, p: usize) -> usize {
        let (i, j) = self.unpad(p);
        j * self.nx + i
    }

    /// Centre (x, y) of the cell at padded index p.
    pub fn centre(&self, p: usize) -> (f64, f64) {
        let (i, j) = self.unpad(p);
        (self.x0 + i as f64 * self.dx, self.y0 + j as f64 * self.dx)
    }

    /// Padded-index offsets of the eight neighbours in [`RING`] order.
    pub fn ring(&self) -> [isize; 8] {
        let w = self.w as isize;
        RING.map(|(di, dj)| dj * w + di)
    }

    /// Neighbour of padded index p at offset o. Only called on interior cells (whose
    /// neighbours all exist) or on padding cells with an inward offset.
    pub fn step(p: usize, o: isize) -> usize {
        p.wrapping_add_signed(o)
    }

    /// Whether padded index p is a padding cell (outside the field).
    pub fn is_padding(&self, p: usize) -> bool {
        let (c, r) = (p % self.w, p / self.w);
        c == 0 || r == 0 || c == self.nx + 1 || r == self.ny + 1
    }
}
