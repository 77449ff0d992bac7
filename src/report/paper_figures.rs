//! The paper's figures as multi-panel PNGs (`figNN.png`) and their README: for each figure its
//! runs' parameters, the paper's caption, what the paper says of it, what the runs show (crack
//! length, trunk deflection with its resolution, branching, asymmetry) and whether that matches.
//!
//! Layout, as the paper's: Fig 6 initial-damage panels in rows of four, every panel the same
//! 24 mm window away from the notch (single pre-broken bonds show as pixels, a correlated
//! field's patches of λ = 4δ = 6 mm several times), on one damage scale 0–0.2 with one colour
//! bar; Figs 9–11 and 13–15 a row of damage snapshots over a row of uₓ snapshots of one run;
//! Figs 16–17 the same two rows for each M. Damage snapshots use the scale 0–0.5 (saturating
//! above): a crack's damage is ≈ 0.5 across a band two points wide, and shows at full colour.

use crate::common::write_atomic;
use crate::figures::{self, Panel, PanelGrid, PanelRow, Window};
use crate::record::RunMetrics;
use crate::report::ReportError;
use crate::report::snapshots::{CRACK_DAMAGE_TOP, damage_row, field};
use crate::scene::RunOutcome;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// One paper figure.
#[derive(Debug, Clone)]
pub struct Figure {
    /// The paper's number.
    pub number: u32,
    /// What it shows, in a line.
    pub title: &'static str,
}

impl Figure {
    /// Figure `number` showing `title`.
    pub fn new(number: u32, title: &'static str) -> Figure {
        Figure { number, title }
    }

    /// The paper's caption (`paper.txt`).
    fn caption(&self) -> &'static str {
        match self.number {
            6 => {
                "Figure 6: the degree of material heterogeneity and the corresponding damage index represented by the random pre-breaking of \"bonds\" (the damage is the proportion of pre-broken bonds, the initial condition, not damage by load)."
            }
            9 => {
                "Figure 9. Crack propagation process of the homogeneous three-point bending beam with pre-notch (time unit: Δt). (a) Damage nephogram during crack propagation; (b) Horizontal displacement nephogram during crack propagation."
            }
            10 => {
                "Figure 10. Crack propagation process with a heterogeneity degree of M = 2.5% (time unit: Δt). (a) Damage nephogram; (b) Horizontal displacement nephogram."
            }
            11 => {
                "Figure 11. Crack propagation process with a heterogeneity degree of M = 5% (time unit: Δt). (a) Damage nephogram; (b) Horizontal displacement nephogram."
            }
            13 => {
                "Figure 13. Crack propagation process of the homogeneous rectangular plate under a 0.5 MPa instantaneous load (time unit: Δt)."
            }
            14 => {
                "Figure 14. Crack propagation process of the homogeneous rectangular plate under a 1.0 MPa instantaneous load (time unit: Δt)."
            }
            15 => {
                "Figure 15. Crack propagation process of the homogeneous rectangular plate under a 2.0 MPa instantaneous load (time unit: Δt)."
            }
            16 => {
                "Figure 16. Crack growth process of the rectangular plate model under a 1.0 MPa instantaneous load with different degrees of heterogeneity (time unit: Δt). (a) M = 2.5% (b) M = 5%."
            }
            17 => {
                "Figure 17. Crack growth process of the rectangular plate model under a 2.0 MPa instantaneous load with different degrees of heterogeneity (time unit: Δt). (a) M = 2.5% (b) M = 5%."
            }
            _ => "",
        }
    }

    /// What the paper's text says this figure shows.
    fn claim(&self) -> &'static str {
        match self.number {
            6 => "the damage index shows the proportion of pre-broken bonds, ≈ M",
            9 => {
                "the crack runs straight along the load direction until the beam is completely fractured (mode I)"
            }
            10 => "the crack develops along the load direction but deflects about 7° to the right",
            11 => "the crack develops along the load direction but deflects about 10° to the left",
            13 => "at a small load the crack grows straight along the pre-notch, without branching",
            14 => "at a larger load the crack runs straight and branches",
            15 => {
                "at a still larger load the crack branches earlier; the homogeneous path stays symmetric"
            }
            16 => "with heterogeneity the crack no longer runs straight: the path is asymmetric",
            17 => "as the load increases, asymmetric multi-crack branching occurs",
            _ => "",
        }
    }
}

/// How the figures were made (for the README's first line).
pub struct Settings {
    /// Refinement factor of both scenes.
    pub resolution: f64,
    /// Seed index of the heterogeneous runs.
    pub seed: u64,
    /// The plate's load convention.
    pub body_force: String,
    /// The beam runs' own parameters (`--beam-set KEY=VALUE`).
    pub beam_set: Vec<String>,
}

/// One run of a figure with what it measured.
pub struct PanelRun {
    /// Its label in the figure, e.g. "M = 2.5 %, σ = 1 MPa".
    pub label: String,
    /// The parameter overrides of the scene's defaults.
    pub sets: Vec<(String, String)>,
    /// Its seed index (base seed 2024).
    pub seed: u64,
    /// What it produced (with its snapshots).
    pub outcome: RunOutcome,
    /// Its metrics.
    pub metrics: RunMetrics,
}

/// Top of Fig 6's initial-damage scale: pre-broken fractions of 1–10 % show.
const INITIAL_DAMAGE_TOP: f64 = 0.2;

/// A row of one run's snapshots of damage, or of uₓ in µm.
fn snapshot_panels(r: &PanelRun, tag: &str, ux: bool) -> Vec<Panel> {
    crate::report::snapshots::snapshot_panels(&r.outcome, tag, ux)
}

/// Side of Fig 6's window, the same for every panel: 4λ of the λ = 4δ = 6 mm field (a
/// smaller window can fall between two of its patches), ≈ 100 points across at Δx = 0.25 mm.
const INITIAL_WINDOW: f64 = 24e-3;

/// The window of Fig 6, centred three quarters along the plate at its middle height, clipped
/// to the plate.
fn initial_window(r: &PanelRun) -> Window {
    let o = &r.outcome;
    let (l, h) = (o.nx as f64 * o.dx, o.ny as f64 * o.dx);
    let half = (0.5 * INITIAL_WINDOW).min(0.5 * h);
    let cx = (0.75 * l).min(l - half);
    Window {
        x: (cx - half, cx + half),
        y: (0.5 * h - half, 0.5 * h + half),
    }
}

/// Mean damage over a window (present points).
fn window_mean(o: &RunOutcome, values: &[f64], present: &[bool], w: &Window) -> f64 {
    let (mut s, mut n) = (0.0, 0usize);
    for j in 0..o.ny {
        for i in 0..o.nx {
            let (x, y) = (o.x0 + i as f64 * o.dx, o.y0 + j as f64 * o.dx);
            let k = j * o.nx + i;
            if x >= w.x.0 && x <= w.x.1 && y >= w.y.0 && y <= w.y.1 && present[k] {
                s += values[k];
                n += 1;
            }
        }
    }
    if n > 0 { s / n as f64 } else { f64::NAN }
}

/// Panels of Fig 6 a row.
const INITIAL_COLUMNS: usize = 4;

fn grid_of(fig: &Figure, runs: &[PanelRun]) -> PanelGrid {
    let ux_label = "uₓ (µm)";
    let pair = |r: &PanelRun, t: &str, tp: &str| {
        [
            damage_row(snapshot_panels(r, t, false), CRACK_DAMAGE_TOP),
            PanelRow::displacement(snapshot_panels(r, tp, true), ux_label),
        ]
    };
    let rows = match fig.number {
        6 => {
            let panels: Vec<Panel> = runs
                .iter()
                .filter_map(|r| {
                    let s = r.outcome.snapshots.first()?;
                    let mut p =
                        Panel::new(field(&r.outcome, &s.damage, &s.present), r.label.clone());
                    p.crop = Some(initial_window(r));
                    Some(p)
                })
                .collect();
            panels
                .chunks(INITIAL_COLUMNS)
                .map(|c| damage_row(c.to_vec(), INITIAL_DAMAGE_TOP))
                .collect()
        }
        16 | 17 => runs
            .iter()
            .zip([("a", "a′"), ("b", "b′")])
            .flat_map(|(r, (t, tp))| pair(r, t, tp))
            .collect(),
        _ => runs.iter().flat_map(|r| pair(r, "a", "b")).collect(),
    };
    let mut g = PanelGrid::new(format!("Fig {}: {}", fig.number, fig.title), rows);
    let seed = |r: &PanelRun| match set_value(r, "heterogeneity") {
        Some(m) if m.parse::<f64>().is_ok_and(|m| m > 0.0) => format!("; seed index {}", r.seed),
        _ => String::new(),
    };
    g.subtitle = match fig.number {
        6 => format!(
            "damage φ at t = 0 in the same {} mm window of the plate (a pixel a point); scale 0–{INITIAL_DAMAGE_TOP}, saturating above",
            INITIAL_WINDOW * 1e3
        ),
        16 | 17 => format!(
            "each run: damage φ (a, b; scale 0–{CRACK_DAMAGE_TOP}, saturating) over horizontal displacement uₓ (a′, b′){}",
            runs.first().map_or(String::new(), seed)
        ),
        _ => format!(
            "(a) damage φ (scale 0–{CRACK_DAMAGE_TOP}, saturating), (b) horizontal displacement uₓ{}",
            runs.first().map_or(String::new(), seed)
        ),
    };
    g.shared_bar = fig.number == 6;
    g
}

/// One measured line of a run: crack length, trunk deflection, branching, asymmetry.
fn measured(r: &PanelRun) -> String {
    let m = &r.metrics;
    let f = |v: Option<f64>, k: f64, unit: &str| {
        v.map_or("–".into(), |x| format!("{:.2}{unit}", x * k))
    };
    format!(
        "crack {}, trunk deflection {} (resolution {}), branched {}, branching time {}, asymmetry {}, stop: {}",
        f(m.crack_length, 1e3, " mm"),
        f(m.deflection_angle, 1.0, "°"),
        f(m.deflection_resolution, 1.0, "°"),
        m.branched.map_or("–".into(), |b| b.to_string()),
        f(m.branching_time, 1e6, " µs"),
        f(m.asymmetry_index, 1.0, ""),
        r.outcome.stop_reason
    )
}

/// The value of a study key among a run's overrides.
fn set_value<'a>(r: &'a PanelRun, key: &str) -> Option<&'a str> {
    r.sets
        .iter()
        .find(|(k, _)| k == key)
        .map(|(_, v)| v.as_str())
}

/// How far the mean initial damage of a window may stray from M by chance: its standard
/// deviation. Independent pre-broken bonds (`bonds`, and `weibull`, which pre-breaks the same
/// bonds): the window's damage averages the states of ≈ points · family/2 distinct pairs, so
/// σ = √(M(1−M)/N) (exact for a mean of independent bond states, up to the pairs with one end
/// outside). A correlated field breaks whole patches of size λ: counting (side/λ)² independent
/// patches, σ = √(M(1−M)/max(1, (side/λ)²)) is an order-of-magnitude estimate (with the
/// exponential covariance's integral range 2πλ² there are fewer patches and σ is larger).
pub(crate) fn initial_damage_sigma(
    correlated: bool,
    m: f64,
    points: usize,
    family: usize,
    side: f64,
    lambda: f64,
) -> f64 {
    let n = if correlated && lambda > 0.0 {
        (side / lambda).powi(2).max(1.0)
    } else {
        (points * family) as f64 / 2.0
    };
    (m * (1.0 - m) / n).sqrt()
}

/// Fig 6: each window's mean initial damage against M, within 4 σ of what chance allows
/// ([`initial_damage_sigma`]). A window whose 4 σ is M or more cannot test the fraction at all
/// (any mean from 0 passes): it is reported as such and left out of the verdict.
fn fig6_verdict(runs: &[PanelRun]) -> String {
    let mut all_ok = true;
    let lines: Vec<String> = runs
        .iter()
        .filter_map(|r| {
            let s = r.outcome.snapshots.first()?;
            let w = initial_window(r);
            let d = window_mean(&r.outcome, &s.damage, &s.present, &w);
            let m: f64 = set_value(r, "heterogeneity")?.parse().ok()?;
            let correlated = set_value(r, "heterogeneity.model") == Some("correlated");
            let lambda = set_value(r, "heterogeneity.correlation_length")
                .and_then(|v| v.parse().ok())
                .unwrap_or(0.0);
            let hf: f64 = set_value(r, "scene.horizon_factor")
                .and_then(|v| v.parse().ok())
                .unwrap_or(6.0); // the plate's default m
            let o = &r.outcome;
            let points = (0..o.ny * o.nx)
                .filter(|&k| {
                    let (x, y) = (
                        o.x0 + (k % o.nx) as f64 * o.dx,
                        o.y0 + (k / o.nx) as f64 * o.dx,
                    );
                    x >= w.x.0 && x <= w.x.1 && y >= w.y.0 && y <= w.y.1 && s.present[k]
                })
                .count();
            let r0 = hf.floor() as i64;
            let family = (-r0..=r0)
                .flat_map(|a| (-r0..=r0).map(move |b| (a, b)))
                .filter(|&(a, b)| (a, b) != (0, 0) && ((a * a + b * b) as f64) <= hf * hf)
                .count();
            let side = w.x.1 - w.x.0;
            let sigma = initial_damage_sigma(correlated, m, points, family, side, lambda);
            if 4.0 * sigma >= m {
                let patches = if lambda > 0.0 { (side / lambda).powi(2) } else { 0.0 };
                return Some(format!(
                    "{}: mean damage {d:.4}, M {m}; about {patches:.0} patches of size λ in the window, 4σ ≈ {:.3} ≥ M: one window cannot test the fraction",
                    r.label,
                    4.0 * sigma
                ));
            }
            let ok = (d - m).abs() <= 4.0 * sigma;
            all_ok &= ok;
            Some(format!(
                "{}: mean damage {d:.4}, M {m}, σ {sigma:.4} ({}{})",
                r.label,
                if correlated {
                    "patches of size λ"
                } else {
                    "independent bonds"
                },
                if ok { "" } else { "; more than 4 σ off" }
            ))
        })
        .collect();
    format!(
        "{}: each window's mean initial damage against M, within 4 σ of the window's chance spread (independent bonds: σ² = M(1−M)/N over its N pairs; a correlated field: over its ≈ (side/λ)² patches, an order-of-magnitude estimate, so a window of a few λ shows patches, not M) ({}); the Weibull model pre-breaks the same independent bonds (its strengths, not shown, are what differs)",
        if all_ok { "matches" } else { "differs" },
        lines.join("; ")
    )
}

/// Whether the runs show what the paper says, with the reason.
fn verdict(fig: &Figure, runs: &[PanelRun], all: &[(Figure, Vec<PanelRun>)]) -> String {
    let m = |k: usize| runs.get(k).map(|r| &r.metrics);
    let resolved = |m: &RunMetrics| match (m.deflection_angle, m.deflection_resolution) {
        (Some(a), Some(r)) => a.abs() > r,
        _ => false,
    };
    match fig.number {
        6 => fig6_verdict(runs),
        9 | 13 => match m(0) {
            Some(x) if !resolved(x) && x.branched != Some(true) => {
                "matches: the trunk's deflection is below the lattice resolution and the crack does not branch".to_string()
            }
            Some(x) => format!(
                "differs: deflection {:?}° (resolution {:?}°), branched {:?}",
                x.deflection_angle, x.deflection_resolution, x.branched
            ),
            None => "no run".into(),
        },
        10 | 11 => {
            let (lo, hi, side) = if fig.number == 10 {
                (4.0, 10.0, "right (+x)")
            } else {
                (-14.0, -6.0, "left (−x)")
            };
            match m(0).and_then(|x| x.deflection_angle.map(|a| (a, x.deflection_resolution))) {
                Some((a, _)) if a >= lo && a <= hi => {
                    format!("matches: the trunk deflects {a:.2}° to the {side}")
                }
                Some((a, r)) => format!(
                    "differs: the trunk deflects {a:.2}° (resolution {:.2}°), the paper about {}° to the {side}; the side of a heterogeneous beam's deflection is random (`results/paper-beam`)",
                    r.unwrap_or(f64::NAN),
                    if fig.number == 10 { 7 } else { 10 }
                ),
                None => "differs: no deflection measured (the crack is shorter than δ)".into(),
            }
        }
        14 => match m(0) {
            Some(x) if x.branched == Some(true) => "matches: the homogeneous crack branches".into(),
            Some(_) => "differs: the crack does not branch at this load".into(),
            None => "no run".into(),
        },
        15 => {
            let t14 = all
                .iter()
                .find(|(f, _)| f.number == 14)
                .and_then(|(_, r)| r.first())
                .and_then(|r| r.metrics.branching_time);
            match (m(0).and_then(|x| x.branching_time), t14) {
                (Some(a), Some(b)) if a < b => format!(
                    "matches: it branches at {:.1} µs, earlier than at 1 MPa ({:.1} µs), with asymmetry {:.3}",
                    a * 1e6,
                    b * 1e6,
                    m(0).and_then(|x| x.asymmetry_index).unwrap_or(f64::NAN)
                ),
                (Some(a), None) => format!(
                    "partly: it branches at {:.1} µs; at 1 MPa it does not branch",
                    a * 1e6
                ),
                (Some(a), Some(b)) => format!(
                    "differs: it branches at {:.1} µs, not earlier than at 1 MPa ({:.1} µs)",
                    a * 1e6,
                    b * 1e6
                ),
                (None, _) => "differs: the crack does not branch at this load".into(),
            }
        }
        16 | 17 => {
            let each: Vec<String> = runs
                .iter()
                .map(|r| {
                    let x = &r.metrics;
                    let asym = x.asymmetry_index.unwrap_or(0.0) > 0.1 || resolved(x);
                    let branched = x.branched == Some(true);
                    let ok = if fig.number == 16 { asym } else { asym && branched };
                    format!(
                        "{}: {} (asymmetry {:.3}, deflection {:.2}° with resolution {:.2}°, branched {})",
                        r.label,
                        if ok { "matches" } else { "differs" },
                        x.asymmetry_index.unwrap_or(f64::NAN),
                        x.deflection_angle.unwrap_or(f64::NAN),
                        x.deflection_resolution.unwrap_or(f64::NAN),
                        branched
                    )
                })
                .collect();
            each.join("; ")
        }
        _ => String::new(),
    }
}

/// Writes `figNN.png` for every figure and the README.
pub fn write_figures(
    out: &Path,
    done: &[(Figure, Vec<PanelRun>)],
    settings: &Settings,
) -> Result<Vec<PathBuf>, ReportError> {
    let args = settings;
    crate::report::create_dir(out)?;
    let mut written = Vec::new();
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# The paper's figures\n\nRegenerated by `pdstudy paper-figures --out {} --resolution {} --seed {} --body-force {}{}` \
         (pdstudy {}, {}). Every run is the scene's defaults (the paper's Tables 1 and 2) with the \
         overrides listed; heterogeneous runs use base seed 2024 and the seed index above; the \
         plate's load convention is `{}` (SPEC §2). Snapshots are at the first increment or sample where the crack reaches or passes a \
         quarter, a half, three quarters and all of its final length. The notch is outlined in \
         magenta. Verdicts are computed from the runs' metrics, each with its resolution.\n",
        out.display(),
        args.resolution,
        args.seed,
        args.body_force,
        args.beam_set
            .iter()
            .map(|kv| format!(" --beam-set {kv}"))
            .collect::<String>(),
        env!("CARGO_PKG_VERSION"),
        env!("PDSTUDY_GIT_COMMIT"),
        args.body_force
    );
    for (fig, runs) in done {
        let path = out.join(format!("fig{:02}.png", fig.number));
        figures::panel_grid(&grid_of(fig, runs), &path)?;
        written.push(path);
        let _ = writeln!(md, "## Fig {}: {}\n", fig.number, fig.title);
        let _ = writeln!(md, "![Fig {}](fig{:02}.png)\n", fig.number, fig.number);
        let _ = writeln!(md, "- paper's caption: {}", fig.caption());
        let _ = writeln!(md, "- the paper says: {}", fig.claim());
        for r in runs {
            let sets: Vec<String> = r.sets.iter().map(|(k, v)| format!("{k}={v}")).collect();
            let _ = writeln!(
                md,
                "- run {} (seed {}): `{}`; {}",
                r.label,
                r.seed,
                sets.join(" "),
                measured(r)
            );
        }
        let _ = writeln!(md, "- verdict: {}\n", verdict(fig, runs, done));
    }
    let readme = out.join("README.md");
    write_atomic(&readme, md.as_bytes())?;
    written.push(readme);
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::initial_damage_sigma;

    // Fig 6's rule on the plate's windows: Δx = 0.25 mm, m = 6 (112 neighbours), a 10 mm
    // window of 41 × 41 points, M = 5 %. Independent bonds: σ = √(0.0475/(1681·56)) ≈ 7.1e-4,
    // so a mean of 0.0502 matches M and 0.0242 does not; a correlated field with λ = δ = 1.5 mm
    // has ≈ 44 patches in the window, σ ≈ 0.033, and 0.0242 is within its spread.
    #[test]
    fn fig6_tells_independent_bonds_from_patches() {
        let bonds = initial_damage_sigma(false, 0.05, 1681, 112, 0.010, 0.0);
        assert!((bonds - (0.0475f64 / (1681.0 * 56.0)).sqrt()).abs() < 1e-15);
        assert!((0.0502f64 - 0.05).abs() <= 4.0 * bonds);
        assert!((0.0242f64 - 0.05).abs() > 4.0 * bonds);
        let patches = initial_damage_sigma(true, 0.05, 1681, 112, 0.010, 0.0015);
        let n = (0.010f64 / 0.0015).powi(2);
        assert!((patches - (0.0475 / n).sqrt()).abs() < 1e-15);
        assert!((0.0242f64 - 0.05).abs() <= 4.0 * patches);
        // A window smaller than one patch holds one: σ = √(M(1−M)).
        let one = initial_damage_sigma(true, 0.05, 1681, 112, 0.010, 0.02);
        assert!((one - 0.0475f64.sqrt()).abs() < 1e-15);
    }
}
