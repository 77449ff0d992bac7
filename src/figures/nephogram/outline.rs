//! Outlines drawn over a nephogram (a notch slot, a cut segment, a region of interest) in a
//! colour that no colour map uses, so the notch reads apart from the crack.

/// Default outline colour: magenta, which none of the colour maps (turbo, viridis,
/// cool–warm) contains, and which differs from the white of absent points.
pub const OUTLINE_COLOR: [u8; 3] = [255, 0, 255];

/// A polyline (or closed polygon) in metres over a nephogram.
#[derive(Debug, Clone, PartialEq)]
pub struct Outline {
    /// Vertices (m).
    pub points: Vec<(f64, f64)>,
    /// Join the last vertex to the first.
    pub closed: bool,
    /// Line colour.
    pub color: [u8; 3],
    /// Line width (px, 1..=20).
    pub width: u32,
}

impl Outline {
    /// The closed rectangle with corners (x0, y0) and (x1, y1), e.g. the beam's notch slot.
    pub fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Self {
        Self {
            points: vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1)],
            closed: true,
            color: OUTLINE_COLOR,
            width: 2,
        }
    }

    /// An open polyline, e.g. the plate's cut segment AB.
    pub fn polyline(points: Vec<(f64, f64)>) -> Self {
        Self {
            points,
            closed: false,
            color: OUTLINE_COLOR,
            width: 2,
        }
    }

    /// The parts of the outline inside the box `(x0, x1, y0, y1)`, scaled by `scale`
    /// (metres to the axis unit). Non-finite vertices break the line.
    pub(crate) fn clipped(
        &self,
        (x0, x1, y0, y1): (f64, f64, f64, f64),
        scale: f64,
    ) -> Vec<Vec<(f64, f64)>> {
        let mut pts = self.points.clone();
        if self.closed && pts.len() > 2 {
            pts.push(pts[0]);
        }
        let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
        let mut cur: Vec<(f64, f64)> = Vec::new();
        for w in pts.windows(2) {
            let seg = clip_segment(w[0], w[1], (x0, x1, y0, y1));
            match seg {
                Some((a, b)) => {
                    let (a, b) = ((a.0 * scale, a.1 * scale), (b.0 * scale, b.1 * scale));
                    if cur.last() != Some(&a) && !cur.is_empty() {
                        out.push(std::mem::take(&mut cur));
                    }
                    if cur.is_empty() {
                        cur.push(a);
                    }
                    cur.push(b);
                }
                None => {
                    if !cur.is_empty() {
                        out.push(std::mem::take(&mut cur));
                    }
                }
            }
        }
        if !cur.is_empty() {
            out.push(cur);
        }
        out
    }
}

/// Liang–Barsky clip of segment ab to the box. Hand-written: plotters draws elements
/// wherever their coordinates map, it does not clip them to the plotting area.
fn clip_segment(
    a: (f64, f64),
    b: (f64, f64),
    (x0, x1, y0, y1): (f64, f64, f64, f64),
) -> Option<((f64, f64), (f64, f64))> {
    if ![a.0, a.1, b.0, b.1].iter().all(|v| v.is_finite()) {
        return None;
    }
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - x0),
        (dx, x1 - a.0),
        (-dy, a.1 - y0),
        (dy, y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return None;
            }
        }
    }
    Some((
        (a.0 + t0 * dx, a.1 + t0 * dy),
        (a.0 + t1 * dx, a.1 + t1 * dy),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_keeps_the_inside() {
        let b = (0.0, 10.0, 0.0, 10.0);
        let o = Outline::polyline(vec![(-5.0, 5.0), (5.0, 5.0), (15.0, 5.0)]);
        assert_eq!(
            o.clipped(b, 1.0),
            vec![vec![(0.0, 5.0), (5.0, 5.0), (10.0, 5.0)]]
        );
        let far = Outline::polyline(vec![(-5.0, -5.0), (-1.0, -1.0)]);
        assert!(far.clipped(b, 1.0).is_empty());
        // A rectangle crossing the box's right edge: its inside part, as one open path.
        let r = Outline::rect(8.0, 2.0, 12.0, 4.0);
        let parts = r.clipped(b, 1.0);
        assert_eq!(parts.len(), 2);
        assert!(parts.iter().flatten().all(|p| p.0 <= 10.0));
    }
}
