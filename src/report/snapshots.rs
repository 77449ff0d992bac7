//! Field figures of a run's snapshots (the paper's Figs 9–17): one multi-panel figure per run —
//! a row of damage nephograms over a row of horizontal-displacement ones, one column per
//! snapshot — cropped to where the crack runs, the notch outlined apart from the crack, titled
//! with the scene, the grid point, the seed and each panel's time or load increment; and, for
//! `pdstudy scene --out`, each snapshot's damage and uₓ nephogram of the whole specimen, and
//! VTK files for ParaView when asked.

use crate::common::{Field2D, Value};
use crate::figures::{
    self, NephogramOptions, Outline, Panel, PanelGrid, PanelRow, VtkFields, VtkLayout, Window,
};
use crate::report::ReportError;
use crate::report::present::grid_label;
use crate::scene::{NotchShape, RunOutcome, Snapshot};
use std::path::{Path, PathBuf};

/// One field of a run on its lattice.
pub(crate) fn field(o: &RunOutcome, values: &[f64], present: &[bool]) -> Field2D {
    Field2D {
        nx: o.nx,
        ny: o.ny,
        dx: o.dx,
        x0: o.x0,
        y0: o.y0,
        values: values.to_vec(),
        present: present.to_vec(),
    }
}

/// The folder of a grid point's snapshot figures: `<output>/figures/snapshots/<label>`.
pub fn grid_point_dir(output: &Path, grid: &[(String, Value)]) -> PathBuf {
    output.join("figures").join("snapshots").join(
        crate::report::groups::label(grid)
            .replace(", ", "_")
            .replace('=', "-"),
    )
}

/// The notch of a run as an outline (none for scenes without one).
pub(crate) fn notch_outline(o: &RunOutcome) -> Option<Outline> {
    Some(match o.frame?.notch {
        NotchShape::Slot(x0, x1, y0, y1) => Outline::rect(x0, y0, x1, y1),
        NotchShape::Cut(a, b) => Outline::polyline(vec![a, b]),
    })
}

/// The crop window of a run (the region where its crack runs).
pub(crate) fn view(o: &RunOutcome) -> Option<Window> {
    o.frame.map(|f| Window {
        x: (f.view.0, f.view.1),
        y: (f.view.2, f.view.3),
    })
}

/// "t = 41.3 µs (1234 Δt)" for a dynamic run, "increment 40, d = 0.080 mm" for a quasi-static one.
pub fn when(o: &RunOutcome, s: &Snapshot) -> String {
    if o.increments > 0 {
        let d = o
            .curve
            .get((s.step as usize).saturating_sub(1))
            .map_or(String::new(), |(d, _)| format!(", d = {:.3} mm", d * 1e3));
        format!("increment {}{d}", s.step)
    } else {
        format!("t = {:.1} µs ({} Δt)", s.time * 1e6, s.step)
    }
}

/// Top of the damage scale of snapshot figures: a crack's damage (≈ 0.45 across a band two
/// points wide) at full colour; damage above it saturates (the subtitle says so).
pub(crate) const CRACK_DAMAGE_TOP: f64 = 0.5;

/// A damage row on the scale 0..`top`, saturating above.
pub(crate) fn damage_row(panels: Vec<Panel>, top: f64) -> PanelRow {
    let mut row = PanelRow::damage(panels);
    row.range = figures::ValueRange::Fixed { min: 0.0, max: top };
    row.colorbar_label = "damage φ".into();
    row
}

/// When a snapshot was taken, short enough for a panel's label: the load-point displacement
/// of a quasi-static run, the time in µs and in steps Δt (the paper's unit) of a dynamic one.
pub(crate) fn short_when(o: &RunOutcome, s: &Snapshot) -> String {
    if o.increments > 0 {
        o.curve
            .get((s.step as usize).saturating_sub(1))
            .map_or_else(|| when(o, s), |(d, _)| format!("d = {:.3} mm", d * 1e3))
    } else {
        format!("{:.1} µs, {} Δt", s.time * 1e6, s.step)
    }
}

/// The panels of one run's snapshots of damage, or of uₓ in µm, tagged (a1), (a2), ...
pub(crate) fn snapshot_panels(o: &RunOutcome, tag: &str, ux: bool) -> Vec<Panel> {
    o.snapshots
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let mut f = field(o, if ux { &s.ux } else { &s.damage }, &s.present);
            if ux {
                f.values.iter_mut().for_each(|v| *v *= 1e6);
            }
            let mut p = Panel::new(f, format!("({tag}{}) {}", k + 1, short_when(o, s)));
            p.crop = view(o);
            p.outlines.extend(notch_outline(o));
            p
        })
        .collect()
}

/// Who a figure is about: scene, grid point, seed and why this seed.
pub struct Caption<'a> {
    /// The scene's name.
    pub scene: &'a str,
    /// The grid point (empty: none).
    pub grid: &'a [(String, Value)],
    /// The seed index, if the figure names one.
    pub seed: Option<u64>,
    /// Whether every seed is this same run (a deterministic grid point).
    pub deterministic: bool,
    /// Why this run is shown, e.g. "median |deflection| of 10 seeds".
    pub role: &'a str,
}

impl Caption<'_> {
    fn title(&self) -> String {
        let mut t = crate::report::present::scene_words(self.scene);
        if !self.grid.is_empty() {
            t += &format!(", {}", grid_label(self.grid));
        }
        if self.deterministic {
            t += " (deterministic: one run for every seed)";
        } else if let Some(s) = self.seed {
            t += &format!(", seed {s}");
        }
        if !self.role.is_empty() {
            t += &format!(" — {}", self.role);
        }
        t
    }
}

/// The run's snapshots as one multi-panel figure: (a) damage, (b) uₓ, a column per snapshot,
/// cropped to the crack's region with the notch outlined. Nothing is written without
/// snapshots.
pub fn run_figure(
    o: &RunOutcome,
    caption: &Caption,
    subtitle: &str,
    path: &Path,
) -> Result<bool, ReportError> {
    if o.snapshots.is_empty() {
        return Ok(false);
    }
    let mut grid = PanelGrid::new(
        caption.title(),
        vec![
            damage_row(snapshot_panels(o, "a", false), CRACK_DAMAGE_TOP),
            PanelRow::displacement(snapshot_panels(o, "b", true), "uₓ (µm)"),
        ],
    );
    let scales = format!(
        "(a) damage φ (scale 0–{CRACK_DAMAGE_TOP}, saturating), (b) horizontal displacement uₓ"
    );
    grid.subtitle = if subtitle.is_empty() {
        scales
    } else {
        format!("{subtitle}; {scales}")
    };
    if let Some(d) = path.parent() {
        crate::report::create_dir(d)?;
    }
    figures::panel_grid(&grid, path)?;
    Ok(true)
}

/// Damage and horizontal-displacement nephograms of every snapshot of the whole specimen
/// (with the notch outlined), a multi-panel figure of them all, and VTK files when asked:
/// what `pdstudy scene --out` writes.
pub fn write(dir: &Path, name: &str, o: &RunOutcome, vtk: bool) -> Result<(), ReportError> {
    crate::report::create_dir(dir)?;
    let outline = notch_outline(o);
    for s in &o.snapshots {
        let tag = format!("step{:07}", s.step);
        let mut d = NephogramOptions::damage(format!("{name}: damage φ"));
        let mut u =
            NephogramOptions::displacement(format!("{name}: horizontal displacement uₓ"), "uₓ (m)");
        d.subtitle = when(o, s);
        u.subtitle = when(o, s);
        if let Some(ol) = &outline {
            d = d.outlined(ol.clone());
            u = u.outlined(ol.clone());
        }
        figures::nephogram(
            &field(o, &s.damage, &s.present),
            &d,
            &dir.join(format!("damage_{tag}.png")),
        )?;
        figures::nephogram(
            &field(o, &s.ux, &s.present),
            &u,
            &dir.join(format!("ux_{tag}.png")),
        )?;
        if vtk {
            let f = VtkFields {
                title: format!("{name} step {}", s.step),
                nx: o.nx,
                ny: o.ny,
                dx: o.dx,
                x0: o.x0,
                y0: o.y0,
                present: s.present.clone(),
                scalars: vec![
                    ("damage".into(), s.damage.clone()),
                    ("load_damage".into(), s.load_damage.clone()),
                ],
                vectors: vec![(
                    "displacement".into(),
                    s.ux.iter().zip(&s.uy).map(|(a, b)| [*a, *b]).collect(),
                )],
                layout: VtkLayout::StructuredPoints,
            };
            figures::write_vtk(&f, &dir.join(format!("fields_{tag}.vtk")))?;
        }
    }
    if o.snapshots.len() > 1 {
        let caption = Caption {
            scene: name,
            grid: &[],
            seed: None,
            deterministic: false,
            role: "",
        };
        run_figure(o, &caption, "", &dir.join("sequence.png"))?;
    }
    Ok(())
}
