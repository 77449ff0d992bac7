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
        let mut t = self.scene.to_string();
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
    let outline = notch_outline(o);
    let panel = |values: &[f64], s: &Snapshot, tag: char, k: usize| {
        let mut p = Panel::new(
            field(o, values, &s.present),
            format!("({tag}{}) {}", k + 1, when(o, s)),
        );
        p.crop = view(o);
        p.outlines.extend(outline.clone());
        p
    };
    let damage: Vec<Panel> = o
        .snapshots
        .iter()
        .enumerate()
        .map(|(k, s)| panel(&s.damage, s, 'a', k))
        .collect();
    let ux: Vec<Panel> = o
        .snapshots
        .iter()
        .enumerate()
        .map(|(k, s)| panel(&s.ux, s, 'b', k))
        .collect();
    let mut grid = PanelGrid::new(
        caption.title(),
        vec![
            PanelRow::damage(damage),
            PanelRow::displacement(ux, "uₓ (m)"),
        ],
    );
    grid.subtitle = subtitle.to_string();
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
