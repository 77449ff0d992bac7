//! Crack speed fitted over a crack advance of at least 2δ (SPEC §3, revision 2).
//!
//! Input: the (time, crack_length) samples of a run, one per snapshot. The measured length
//! grows in lattice steps (Δx to √2·Δx) and, at M > 0, in jumps when the front links up with
//! damage ahead of it; a difference over a few samples is then several times the true speed
//! or zero, and the maximum over many such differences is biased high (above c_R). Hence:
//!
//! 1. **Reach.** The length is replaced by its running maximum: a crack does not heal, and a
//!    drop of the measured length (another branch becoming the main one) is not a negative
//!    advance.
//! 2. **Initiation** is the first sample at which the reach exceeds its initial value by more
//!    than `onset_length` (the pipeline: δ, beyond the damage that forms at the notch before
//!    the crack runs); **the end** is the first sample at the largest reach (a crack that
//!    arrests or reaches a boundary is not diluted by the idle time after it stopped).
//! 3. **Onsets.** Between initiation and the end, a sample at which the reach grows is an
//!    *onset*: the front crossed that length since the previous sample. Onsets lie on the
//!    true length history up to the sampling delay (0 to one interval τ) and the lattice
//!    error of the length (±Δx/2); samples on a plateau do not (the front moved on while the
//!    measured length stood still), so only onsets are fitted.
//! 4. **Windows.** From every onset, the shortest run of onsets whose reach grows by at least
//!    `min_advance` (the pipeline: 2δ) is one window; its speed is the least-squares slope of
//!    length on time over those onsets, placed at their mean time. `max_crack_speed` is the
//!    largest window speed; `mean_crack_speed` = (reach at the end − reach at initiation) /
//!    (time between them), both ends being onsets.
//!
//! Resolution: a window's onsets deviate from a straight line by a range of at most
//! 2h = v·τ + Δx (τ the longest sampling interval before an onset of the window), and a
//! least-squares slope moves by at most h·Σ|u|/Σu² (u the onset times less their mean) when
//! residuals stay within ±h; that bound is the window's `resolution`. For the mean, the two
//! end points are uncertain by Δx in length and τ in time: (Δx + v·τ)/T over the growth time
//! T. A speed difference below its resolution is not resolved by the sampling and the lattice.
//! With a length history that has no window of `min_advance` (a crack that never advanced
//! 2δ) the maximum is undefined (None).

/// Parameters of the speed fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedFit {
    /// Smallest advance of the reach over one window (m); the pipeline: 2δ.
    pub min_advance: f64,
    /// Growth of the reach beyond its initial value that marks initiation (m); the pipeline: δ.
    pub onset_length: f64,
    /// Lattice spacing Δx (m): the uncertainty of a measured length, for the resolutions.
    pub spacing: f64,
}

impl SpeedFit {
    /// The pipeline's fit for horizon δ and spacing Δx: windows of at least 2δ, initiation
    /// after δ of growth.
    pub fn for_horizon(delta: f64, dx: f64) -> Self {
        Self {
            min_advance: 2.0 * delta,
            onset_length: delta,
            spacing: dx,
        }
    }
}

/// One fitted window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedWindow {
    /// Mean time of the window's onsets (s): where the slope is the speed of a crack whose
    /// speed changes linearly.
    pub time: f64,
    /// Least-squares slope (m/s).
    pub speed: f64,
    /// Bound of the slope's error from sampling and lattice (m/s), see the module docs.
    pub resolution: f64,
    /// Advance of the reach over the window (m).
    pub advance: f64,
    /// Time from the first to the last onset of the window (s).
    pub duration: f64,
}

/// Crack speeds of a length history.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FittedSpeeds {
    /// Largest window speed (m/s); None without a window.
    pub max_crack_speed: Option<f64>,
    /// Resolution of `max_crack_speed` (m/s).
    pub max_speed_resolution: Option<f64>,
    /// Mean speed from initiation to the end (m/s); None without initiation.
    pub mean_crack_speed: Option<f64>,
    /// Resolution of `mean_crack_speed` (m/s).
    pub mean_speed_resolution: Option<f64>,
    /// Time of the initiation sample (s): the first at which the reach exceeds its initial
    /// value by more than `onset_length`.
    pub initiation_time: Option<f64>,
    /// Time of the first sample at the largest reach (s).
    pub end_time: Option<f64>,
    /// Every window, in time order (the speed history v(t)).
    pub windows: Vec<SpeedWindow>,
}

fn non_negative(v: f64) -> f64 {
    if v.is_finite() { v.max(0.0) } else { 0.0 }
}

/// Crack speeds of `history` (time s, crack length m); see the module documentation. Samples
/// with a non-finite entry are ignored, the others taken in time order.
pub fn fit_crack_speeds(history: &[(f64, f64)], fit: &SpeedFit) -> FittedSpeeds {
    let mut h: Vec<(f64, f64)> = history
        .iter()
        .copied()
        .filter(|(t, l)| t.is_finite() && l.is_finite())
        .collect();
    h.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (min_advance, onset_length, dx) = (
        non_negative(fit.min_advance),
        non_negative(fit.onset_length),
        non_negative(fit.spacing),
    );
    if h.len() < 2 {
        return FittedSpeeds::default();
    }
    let mut reach = Vec::with_capacity(h.len());
    let mut top_len = f64::NEG_INFINITY;
    for &(_, l) in &h {
        top_len = top_len.max(l);
        reach.push(top_len);
    }
    let t = |k: usize| h[k].0;
    let Some(first) = reach.iter().position(|&l| l > reach[0] + onset_length) else {
        return FittedSpeeds::default();
    };
    let end = reach
        .iter()
        .position(|&l| l == top_len)
        .unwrap_or(h.len() - 1);
    let gap = |k: usize| t(k) - t(k - 1);
    let onsets: Vec<usize> = (first..=end).filter(|&k| reach[k] > reach[k - 1]).collect();

    let growth_time = t(end) - t(first);
    let (mean, mean_res) = if growth_time > 0.0 {
        let v = (reach[end] - reach[first]) / growth_time;
        let tau = gap(first).max(gap(end));
        (Some(v), Some((dx + v * tau) / growth_time))
    } else {
        (None, None)
    };

    let mut windows = Vec::new();
    for a in 0..onsets.len() {
        let start = onsets[a];
        let Some(b) = (a + 1..onsets.len())
            .find(|&b| reach[onsets[b]] - reach[start] >= min_advance * (1.0 - 1e-12))
        else {
            break;
        };
        if let Some(w) = window(&onsets[a..=b], &h, &reach, dx) {
            windows.push(w);
        }
    }
    let best = windows
        .iter()
        .copied()
        .reduce(|m, w| if w.speed > m.speed { w } else { m });
    let finite = |v: Option<f64>| v.filter(|x| x.is_finite());
    FittedSpeeds {
        max_crack_speed: best.map(|w| w.speed),
        max_speed_resolution: best.map(|w| w.resolution),
        mean_crack_speed: finite(mean),
        mean_speed_resolution: finite(mean_res),
        initiation_time: Some(t(first)),
        end_time: Some(t(end)),
        windows,
    }
}

/// Least-squares slope of reach on time over the onset samples `ks` (indices into `h`).
fn window(ks: &[usize], h: &[(f64, f64)], reach: &[f64], dx: f64) -> Option<SpeedWindow> {
    let n = ks.len() as f64;
    let t_mean = ks.iter().map(|&k| h[k].0).sum::<f64>() / n;
    let l_mean = ks.iter().map(|&k| reach[k]).sum::<f64>() / n;
    let (mut suu, mut sul, mut sabs) = (0.0, 0.0, 0.0);
    for &k in ks {
        let u = h[k].0 - t_mean;
        suu += u * u;
        sul += u * (reach[k] - l_mean);
        sabs += u.abs();
    }
    if suu.is_nan() || suu <= 0.0 {
        return None;
    }
    let speed = sul / suu;
    // Sampling delay of each onset: the interval since the sample before it.
    let tau = ks.iter().map(|&k| h[k].0 - h[k - 1].0).fold(0.0, f64::max);
    let resolution = 0.5 * (dx + speed.abs() * tau) * sabs / suu;
    let (first, last) = (ks[0], ks[ks.len() - 1]);
    let w = SpeedWindow {
        time: t_mean,
        speed,
        resolution,
        advance: reach[last] - reach[first],
        duration: h[last].0 - h[first].0,
    };
    (w.speed.is_finite() && w.resolution.is_finite() && w.time.is_finite()).then_some(w)
}

/// Ratio of a speed to the Rayleigh speed, when both are defined and c_R > 0.
pub fn speed_ratio(speed: Option<f64>, rayleigh: Option<f64>) -> Option<f64> {
    match (speed, rayleigh) {
        (Some(v), Some(c)) if c > 0.0 && (v / c).is_finite() => Some(v / c),
        _ => None,
    }
}
