//! Crack speed from the history of the crack length: the windowed maximum of the first round,
//! **superseded** by [`super::fit_crack_speeds`] (SPEC §3 revision 2: fitted over ≥ 2δ of
//! advance). Kept, unchanged, only until the run pipeline (`measure.rs`) switches: over
//! windows of a few samples of a length quantised to about Δx its maximum is biased high,
//! above the Rayleigh speed at M > 0.
//!
//!
//! The input is a series of (time, crack_length) samples, one per snapshot; the length is the
//! main-path length of [`super::analyze_crack`], which grows in lattice steps of Δx to √2·Δx,
//! so a difference between consecutive snapshots alternates between 0 and several times the
//! true speed when snapshots are closer than Δx / v. Hence:
//!
//! - `max_crack_speed`: the largest growth rate over a window of `window` samples,
//!   max_i (L[i+w] − L[i]) / (t[i+w] − t[i]), floored at 0 (a drop of the measured length,
//!   e.g. when another branch becomes the main one, is not a negative speed). Choose
//!   `window` so that the crack advances a few Δx (ideally about a horizon) over the window;
//!   with fewer samples than `window + 1` the whole series is one window.
//! - `mean_crack_speed`: the average speed while the crack grows,
//!   (L_max − L_on) / (t_max − t_on). The onset sample "on" is the last sample before the length
//!   first exceeds its initial value by more than `onset_length` (e.g. 2·Δx, above lattice
//!   noise); "max" is the first sample at which the length reaches its largest value. A
//!   crack that arrests or reaches a boundary before the run ends is therefore not diluted by
//!   the idle time after it stopped, and the time before initiation (load build-up, wave
//!   transit) is not counted either.
//!
//! Speeds are in m/s; ratios to the Rayleigh speed use [`super::rayleigh_speed`].

/// Maximum and mean crack speed of a length history.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrackSpeeds {
    /// Largest windowed growth rate (m/s); None with fewer than two distinct sample times.
    pub max_crack_speed: Option<f64>,
    /// Average growth rate from initiation to the largest length (m/s); None when the crack
    /// never grows by more than the onset length.
    pub mean_crack_speed: Option<f64>,
    /// Time of the onset sample (s); None without initiation.
    pub initiation_time: Option<f64>,
}

/// Crack speeds of a series of (time, crack_length) samples; see the module documentation.
/// Samples with non-finite entries are ignored; the rest are taken in time order. A `window`
/// of 0 is treated as 1.
pub fn crack_speeds(history: &[(f64, f64)], window: usize, onset_length: f64) -> CrackSpeeds {
    let mut h: Vec<(f64, f64)> = history
        .iter()
        .copied()
        .filter(|(t, l)| t.is_finite() && l.is_finite())
        .collect();
    h.sort_by(|a, b| a.0.total_cmp(&b.0));
    let none = CrackSpeeds {
        max_crack_speed: None,
        mean_crack_speed: None,
        initiation_time: None,
    };
    if h.len() < 2 {
        return none;
    }
    let w = window.clamp(1, h.len() - 1);
    let mut max: Option<f64> = None;
    for i in 0..h.len() - w {
        let (t0, l0) = h[i];
        let (t1, l1) = h[i + w];
        let dt = t1 - t0;
        if dt > 0.0 {
            let v = ((l1 - l0) / dt).max(0.0);
            if v.is_finite() {
                max = Some(max.map_or(v, |m: f64| m.max(v)));
            }
        }
    }
    let onset_length = if onset_length.is_finite() {
        onset_length.max(0.0)
    } else {
        0.0
    };
    let l_init = h[0].1;
    let mut mean = None;
    let mut initiation = None;
    if let Some(first) = h.iter().position(|&(_, l)| l > l_init + onset_length) {
        let on = first.saturating_sub(1);
        let mut top = first;
        for (k, &(_, l)) in h.iter().enumerate().skip(first) {
            if l > h[top].1 {
                top = k;
            }
        }
        let dt = h[top].0 - h[on].0;
        if dt > 0.0 {
            let v = (h[top].1 - h[on].1) / dt;
            if v.is_finite() {
                mean = Some(v);
            }
        }
        initiation = Some(h[on].0);
    }
    CrackSpeeds {
        max_crack_speed: max,
        mean_crack_speed: mean,
        initiation_time: initiation,
    }
}

/// Ratio of a speed to the Rayleigh speed, when both are defined and c_R > 0.
pub fn speed_ratio(speed: Option<f64>, rayleigh: Option<f64>) -> Option<f64> {
    match (speed, rayleigh) {
        (Some(v), Some(c)) if c > 0.0 && (v / c).is_finite() => Some(v / c),
        _ => None,
    }
}
