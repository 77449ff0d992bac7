//! The resolution of each metric at a grid point (SPEC §3 revision 2): the smallest effect the
//! lattice and the sampling can tell apart. A difference below it is "below resolution", never
//! a finding. Which rule a metric follows is its table entry's
//! ([`crate::record::Resolution`]):
//!
//! - angles and speeds: their resolution depends on the run (the fitted length, the sampling),
//!   so it is a metric of its own; a grid point's resolution is the mean over its runs; a
//!   speed ratio's is its speed's over c_R;
//! - lengths, positions and lateral offsets: the lattice spacing Δx;
//! - branching times: the crack sampling interval;
//! - the load-point displacement at the peak load: the curve's sample interval at its peak
//!   (one load increment of a quasi-static run, one sampling interval of an explicit one), the
//!   mean over the grid point's runs. The peak lies somewhere within that interval, so two
//!   levels closer than it are not told apart.
//!
//! Counts, proportions, indices, energies and loads have no lattice resolution here (None).
//!
//! Why the mean of the runs' resolutions, not their median: the comparisons are of means
//! (Welch's difference, `comparisons.rs`), and a mean of values each known to ±r_i is known to
//! ±mean(r_i). A single poorly resolved run (the largest crack speed of a run whose crack
//! jumped: one grid point of results/correlation/plate has a mean max-speed resolution of
//! 7.4 km/s against a median of 463 m/s) moves its group's mean by up to r_i/n, so it must
//! widen the group's resolution by as much; the median would call a difference resolved that
//! such a run alone can make.

use crate::record::{self, Resolution};
use crate::report::groups::Group;

/// The resolution of `metric` at grid point `g`, in the metric's unit, if it has one.
pub fn resolution(metric: &str, g: &Group) -> Option<f64> {
    match record::metric(metric)?.resolution {
        Resolution::None => None,
        Resolution::Carried(r) => mean(&g.values(r)),
        // A speed ratio v/c_R carries its speed's resolution (m/s) over c_R.
        Resolution::CarriedOverRayleigh(r) => {
            mean(&g.values(r)).zip(g.rayleigh_speed).map(|(q, c)| q / c)
        }
        Resolution::Spacing => Some(g.spacing),
        Resolution::SampleInterval => g.sample_interval,
        Resolution::PeakInterval => {
            let v: Vec<f64> = g
                .distinct()
                .filter_map(|r| peak_interval(r.curve(), r.value(metric)?))
                .collect();
            mean(&v)
        }
    }
}

/// The mean of a grid point's per-run resolutions; None without runs.
fn mean(v: &[f64]) -> Option<f64> {
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// The coarser of the two sample intervals next to the sample of a force curve at the peak's
/// displacement `at` (the run's `displacement_at_peak`: the scene, not this, decides which
/// sample is the peak), m; None for a curve of fewer than two points. A peak at the first or
/// last sample has one neighbour (the curves start at the first load increment's displacement,
/// not at the origin; a peak at the last sample is a run stopped on the rise).
fn peak_interval(curve: &[(f64, f64)], at: f64) -> Option<f64> {
    let (i, _) = curve
        .iter()
        .enumerate()
        .map(|(i, &(d, _))| (i, (d - at).abs()))
        .min_by(|a, b| a.1.total_cmp(&b.1))?;
    let before = i.checked_sub(1).map(|h| curve[i].0 - curve[h].0);
    let after = curve.get(i + 1).map(|q| q.0 - curve[i].0);
    match (before, after) {
        (Some(x), Some(y)) => Some(x.max(y)),
        (x, y) => x.or(y),
    }
}

/// The resolution of a comparison of two grid points, from theirs: the coarser of the two
/// (an effect must exceed both to be resolved).
pub fn coarser(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(x), Some(y)) => Some(x.max(y)),
        (x, y) => x.or(y),
    }
}

#[cfg(test)]
mod tests {
    use super::peak_interval;

    // Displacements in µm: the interval is read next to the sample at the peak's displacement.
    #[test]
    fn the_peak_interval_is_the_coarser_neighbour_of_the_peak_sample() {
        let um = |c: &[f64]| -> Vec<(f64, f64)> { c.iter().map(|&d| (d * 1e-6, 1.0)).collect() };
        let near = |c: &[f64], at: f64, want: f64| {
            let got = peak_interval(&um(c), at * 1e-6).unwrap();
            assert!((got - want * 1e-6).abs() < 1e-18, "{c:?} at {at}: {got}");
        };
        // Of two samples the one at the peak: 1 µm either side, not 1 before and 3 after.
        near(&[1.0, 2.0, 3.0, 6.0], 2.0, 1.0);
        near(&[1.0, 2.0, 3.0, 6.0], 3.0, 3.0);
        // A cut-back after the peak: the coarser interval, before it.
        near(&[2.0, 4.0, 4.5], 4.0, 2.0);
        // A peak at the first or the last sample has one neighbour.
        near(&[2.0, 5.0], 2.0, 3.0);
        near(&[2.0, 3.5], 3.5, 1.5);
        assert_eq!(peak_interval(&um(&[2.0]), 2e-6), None);
        assert_eq!(peak_interval(&[], 2e-6), None);
    }
}
