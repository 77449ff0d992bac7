//! Warnings a user wants before spending hours on a run that is legal but probably not what
//! they meant (issue 7). They never stop a run; `pdstudy scene` and `pdstudy run` print them.

use crate::scene::run::setup;
use crate::scene::{Params, SceneKind};

/// Static checks of one run's parameters.
pub fn warnings(kind: SceneKind, p: &Params) -> Vec<String> {
    let mut w = Vec::new();
    let m = p.f64("scene.horizon_factor");
    let dx = setup::spacing(p);
    if m < 2.0 {
        let n = crate::model::Horizon::new(m, 1.0).map_or(0, |h| h.family_size());
        w.push(format!(
            "scene.horizon_factor = {m}: {n} neighbours per point; bond-based PD is a poor \
             discretisation below m = 2 (fracture energy and stiffness errors of tens of %)"
        ));
    }
    let f = p.f64("solver.dt_factor");
    if p.opt_f64("solver.dt").is_none() && f < 0.1 {
        w.push(format!(
            "solver.dt_factor = {f}: Δt far below the critical step makes the run {:.0}× slower \
             than the default 0.7 for no accuracy a user can see",
            0.7 / f
        ));
    }
    if kind == SceneKind::ThreePointBending {
        let width = p.f64("scene.notch_width");
        if width > 0.0 && m * dx > width {
            w.push(format!(
                "the horizon δ = {:.3e} m is wider than the notch slot ({width:.3e} m): bonds \
                 span the slot and tie its faces together (weakly, through the kernel's tail)",
                m * dx
            ));
        }
    }
    if kind == SceneKind::NotchedPlate && p.f64("scene.notch_length") > 0.0 {
        let rows = (p.f64("scene.height") / dx).round();
        if rows % 2.0 == 1.0 {
            w.push(format!(
                "scene.height / Δx gives {rows} rows, an odd number: the notch at mid-height runs \
                 through the middle row of points, whose bonds to both sides are not cut (a bond \
                 is cut only when it crosses the notch), so the notch is much weaker; choose Δx \
                 so that the plate has an even number of rows"
            ));
        }
    }
    if let (SceneKind::NotchedPlate, Ok(mat)) = (kind, setup::material(p)) {
        let transit = p.f64("scene.length") / mat.longitudinal_wave_speed();
        let end = p.f64("loading.end_time");
        if end < transit {
            w.push(format!(
                "loading.end_time = {end:.3e} s is shorter than one longitudinal wave transit \
                 of the specimen ({transit:.3e} s): the load has not reached the whole plate"
            ));
        }
    }
    w
}

/// A grid whose estimated cost is huge (more than `limit` bond updates).
pub fn cost_warning(total_bond_updates: f64, threads: usize, limit: f64) -> Option<String> {
    (total_bond_updates > limit).then(|| {
        let hours = total_bond_updates / (1e9 * threads as f64) / 3600.0;
        format!(
            "the study's estimated cost is {total_bond_updates:.2e} bond updates, about {hours:.1} h on \
             {threads} threads at 1e9 bond updates/s per thread: consider fewer seeds, a coarser \
             `scene.resolution`, or shards on a cluster (`--shard`, studies/slurm/)"
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_scenes_warn_only_where_they_should() {
        // The paper's beam: δ = 6 mm is wider than its 4 mm slot.
        let beam = warnings(
            SceneKind::ThreePointBending,
            &SceneKind::ThreePointBending.defaults(),
        );
        assert_eq!(beam.len(), 1, "{beam:?}");
        assert!(beam[0].contains("wider than the notch slot"));
        // The plate's defaults are fine.
        assert!(warnings(SceneKind::NotchedPlate, &SceneKind::NotchedPlate.defaults()).is_empty());
        let mut p = SceneKind::NotchedPlate.defaults();
        p.set_text("scene.horizon_factor", "1.5").unwrap();
        p.set_text("solver.dt_factor", "0.01").unwrap();
        p.set_text("loading.end_time", "1e-6").unwrap();
        let w = warnings(SceneKind::NotchedPlate, &p);
        assert_eq!(w.len(), 3, "{w:?}");
        assert!(w[0].contains("8 neighbours"));
        assert!(w[1].contains("70× slower"));
        assert!(w[2].contains("shorter than one longitudinal wave transit"));
        assert!(cost_warning(1e15, 2, 1e14).unwrap().contains("138.9 h"));
        assert!(cost_warning(1e12, 2, 1e14).is_none());
    }
}
