//! The peak of a force–displacement curve (SPEC §3: the beam's `peak_load` and the
//! displacement at it).
//!
//! A peak is a maximum the force later leaves: the largest force of the curve counts only if
//! some later point lies at least [`PEAK_DROP`] below it. A run stopped while its force still
//! rises (at `loading.max_displacement`, or a timeout) has no peak: its largest force is the
//! force where it stopped, a lower bound of the fracture load, and reporting it as the peak
//! would mix lower bounds into the study's strength statistics (5 of the 40 correlated-field
//! beams of results/correlation/beam did so). Such a run's peak is missing, and it says why.
//!
//! Resolution: 1 % of the force. The drop must exceed the force's own error, ≤ 10⁻³ relative
//! at a Newton equilibrium (`solver.tolerance`), so a force that merely jitters within its
//! error at the end of a rising curve is not a peak; a beam that fractures falls far more (to
//! below a few per cent of the peak at complete fracture).

/// Fraction of the maximum by which the force must fall after it for the maximum to be a peak.
pub const PEAK_DROP: f64 = 0.01;

/// What the curve says about its peak.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Peak {
    /// (displacement, force) of the largest force, which the force later left.
    Reached(f64, f64),
    /// The force never fell by [`PEAK_DROP`] after its maximum: (displacement, force) there.
    StillRising(f64, f64),
    /// No positive force in the curve.
    None,
}

/// The peak of `curve` ((displacement, force) in loading order); the first of equal maxima.
pub fn peak(curve: &[(f64, f64)]) -> Peak {
    let Some((at, &(x, f))) =
        curve
            .iter()
            .enumerate()
            .fold(None, |m: Option<(usize, &(f64, f64))>, (i, p)| match m {
                Some((_, q)) if q.1 >= p.1 => m,
                _ => Some((i, p)),
            })
    else {
        return Peak::None;
    };
    if f.is_nan() || f <= 0.0 {
        return Peak::None;
    }
    if curve[at + 1..].iter().any(|p| p.1 <= (1.0 - PEAK_DROP) * f) {
        Peak::Reached(x, f)
    } else {
        Peak::StillRising(x, f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A beam-like curve in 2 µm increments: linear to 37.77 N at 0.4 mm (sample 199), then
    /// softening by 2/3 % of that per increment to 3 % of it (complete fracture), with the
    /// ±5·10⁻⁴ alternating jitter of Newton equilibria (odd samples low).
    fn fracturing(n: usize) -> Vec<(f64, f64)> {
        (0..n)
            .map(|i| {
                let x = 2e-6 * (i + 1) as f64;
                let f = if x <= 4e-4 {
                    37.77 * x / 4e-4
                } else {
                    37.77 * (1.0 - (x - 4e-4) / 3e-4).max(0.03)
                };
                (x, f * (1.0 + if i % 2 == 0 { 5e-4 } else { -5e-4 }))
            })
            .collect()
    }

    /// Quantity: the peak of a curve to complete fracture. Reference: its largest sample,
    /// sample 199 (0.4 mm, 37.77 N × (1 − 5·10⁻⁴): its neighbours lie 0.5 % lower), exactly.
    #[test]
    fn a_curve_that_falls_after_its_maximum_has_that_maximum_as_its_peak() {
        let c = fracturing(400);
        let (x, f) = c[199];
        assert!((x - 4e-4).abs() < 1e-15 && (f - 37.77 * (1.0 - 5e-4)).abs() < 1e-12);
        assert_eq!(peak(&c), Peak::Reached(x, f));
    }

    /// Quantity: the same curve cut before its maximum, one increment after it (the force
    /// 0.57 % below it, within PEAK_DROP) and two after (1.33 % below). Reference: still rising
    /// at the last sample, still rising at the maximum, then the peak at the maximum.
    #[test]
    fn a_curve_stopped_while_its_force_still_rises_has_no_peak() {
        let c = fracturing(400);
        let last = c[148];
        assert_eq!(peak(&c[..149]), Peak::StillRising(last.0, last.1));
        let top = c[199];
        assert!((1.0 - c[200].1 / top.1 - 0.0057).abs() < 1e-4);
        assert_eq!(peak(&c[..201]), Peak::StillRising(top.0, top.1));
        assert!((1.0 - c[201].1 / top.1 - 0.0133).abs() < 1e-4);
        assert_eq!(peak(&c[..202]), Peak::Reached(top.0, top.1));
        assert_eq!(peak(&[]), Peak::None);
        assert_eq!(peak(&[(1e-6, 0.0), (2e-6, -1.0)]), Peak::None);
    }
}
