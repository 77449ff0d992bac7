//! Notches by bond cutting: a bond CD is cut when it crosses the segment AB (eq 20–21).
//!
//! Decided with exact arithmetic: positions are taken in lattice units (cell indices) and the
//! segment's ends are rounded to multiples of 2⁻²⁰ cells, so every cross product below is exact
//! in f64 and mirror-image bonds get mirror-image answers. The boundary rule, chosen so that
//! every bond is decided once and consistently:
//! - C and D must lie strictly on opposite sides of the line AB (a bond that ends on the notch
//!   line is not cut);
//! - the crossing point must lie in [A, B): a bond through A is cut, one through B (the notch
//!   tip) is not.

/// A straight notch from `a` to `b` (m). The tip is `b`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// One end, m.
    pub a: (f64, f64),
    /// The other end, m.
    pub b: (f64, f64),
}

/// The segment in lattice units, ready for exact tests.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LatticeSegment {
    a: (f64, f64),
    b: (f64, f64),
}

fn snap(v: f64) -> f64 {
    const S: f64 = (1u64 << 20) as f64;
    (v * S).round() / S
}

fn cross(o: (f64, f64), p: (f64, f64), q: (f64, f64)) -> f64 {
    (p.0 - o.0) * (q.1 - o.1) - (p.1 - o.1) * (q.0 - o.0)
}

impl LatticeSegment {
    /// `x0, y0`: centre of cell (0, 0); `dx`: spacing.
    pub(crate) fn new(s: &Segment, x0: f64, y0: f64, dx: f64) -> LatticeSegment {
        let f = |p: (f64, f64)| (snap((p.0 - x0) / dx), snap((p.1 - y0) / dx));
        LatticeSegment {
            a: f(s.a),
            b: f(s.b),
        }
    }

    /// Does the bond between cells c and d cross the segment?
    pub(crate) fn cuts(&self, c: (i64, i64), d: (i64, i64)) -> bool {
        let c = (c.0 as f64, c.1 as f64);
        let d = (d.0 as f64, d.1 as f64);
        // eq 20: C and D on opposite sides of AB.
        let d1 = cross(self.a, self.b, c);
        let d2 = cross(self.a, self.b, d);
        if !((d1 < 0.0 && d2 > 0.0) || (d1 > 0.0 && d2 < 0.0)) {
            return false;
        }
        // eq 21: A and B on opposite sides of CD, or A on it (crossing at A); B on it is not.
        let e1 = cross(c, d, self.a);
        let e2 = cross(c, d, self.b);
        e1 == 0.0 || (e1 < 0.0 && e2 > 0.0) || (e1 > 0.0 && e2 < 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seg(ax: f64, ay: f64, bx: f64, by: f64) -> LatticeSegment {
        LatticeSegment::new(
            &Segment {
                a: (ax, ay),
                b: (bx, by),
            },
            0.0,
            0.0,
            1.0,
        )
    }

    #[test]
    fn crossing_rules() {
        // Horizontal notch between rows 0 and 1, from x = -0.5 to the tip at x = 4.5.
        let s = seg(-0.5, 0.5, 4.5, 0.5);
        assert!(s.cuts((2, 0), (2, 1)));
        assert!(s.cuts((0, 0), (3, 2)));
        assert!(!s.cuts((2, 0), (3, 0)), "parallel bond below the notch");
        assert!(!s.cuts((6, 0), (6, 1)), "beyond the tip");
        // Through the tip exactly: (4,0)–(5,1) crosses y = 0.5 at x = 4.5 = B → not cut,
        // and so is its mirror image (4,1)–(5,0).
        assert!(!s.cuts((4, 0), (5, 1)));
        assert!(!s.cuts((4, 1), (5, 0)));
        // Through A exactly is cut.
        assert!(s.cuts((-1, 0), (0, 1)));
        // A bond that ends on the notch line is not cut.
        let t = seg(0.0, 0.0, 4.0, 0.0);
        assert!(!t.cuts((1, 0), (1, 1)));
    }
}
