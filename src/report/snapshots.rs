//! Field figures of a run's snapshots (paper Figs 9–17): a damage and a horizontal-displacement
//! nephogram per snapshot, and VTK files for ParaView when asked. Used by `pdstudy scene` and by
//! the study runner (for the first seed of every grid point).

use crate::common::{Field2D, Value};
use crate::figures::{self, NephogramOptions, VtkFields, VtkLayout};
use crate::report::ReportError;
use crate::report::groups::label;
use crate::scene::RunOutcome;
use std::path::{Path, PathBuf};

/// The folder of a grid point's snapshot figures: `<output>/figures/snapshots/<label>`.
pub fn grid_point_dir(output: &Path, grid: &[(String, Value)]) -> PathBuf {
    output
        .join("figures")
        .join("snapshots")
        .join(label(grid).replace(", ", "_").replace('=', "-"))
}

fn field(o: &RunOutcome, values: &[f64], present: &[bool]) -> Field2D {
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

/// Damage and horizontal-displacement nephograms of every snapshot (paper Figs 9–17), and VTK
/// files when asked.
pub fn write(dir: &Path, name: &str, o: &RunOutcome, vtk: bool) -> Result<(), ReportError> {
    crate::report::create_dir(dir)?;
    for s in &o.snapshots {
        let tag = format!("step{:07}", s.step);
        // Dynamic runs get the time line of the figure; quasi-static ones name the increment.
        let when = if o.increments > 0 {
            format!(", load increment {}", s.step)
        } else {
            String::new()
        };
        let mut d = NephogramOptions::damage(format!("{name}: damage φ{when}"));
        let mut u = NephogramOptions::displacement(
            format!("{name}: horizontal displacement{when}"),
            "uₓ (m)",
        );
        if o.increments == 0 {
            d = d.at_time(s.step, s.time);
            u = u.at_time(s.step, s.time);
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
    Ok(())
}
