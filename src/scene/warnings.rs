//! Warnings a user wants before spending hours on a run that is legal but probably not what
//! they meant (issue 7). They never stop a run; `pdstudy scene` and `pdstudy run` print them.
//! The checks every scene shares live here; a scene adds its own in [`crate::scene::Scene::warnings`].

use crate::scene::Params;
use crate::scene::setup::Common;

/// The checks every scene shares: a horizon too small for bond-based PD, a Δt far below the
/// critical one.
pub(crate) fn common(p: &Params) -> Vec<String> {
    let mut w = Vec::new();
    let Ok(c) = Common::read(p) else {
        // A refused parameter is the run's error, not a warning.
        return w;
    };
    let m = c.horizon_factor;
    if m < 2.0 {
        let n = crate::model::Horizon::new(m, 1.0).map_or(0, |h| h.family_size());
        w.push(format!(
            "scene.horizon_factor = {m}: {n} neighbours per point; bond-based PD is a poor \
             discretisation below m = 2 (fracture energy and stiffness errors of tens of %)"
        ));
    }
    let f = c.dt_factor;
    if c.dt.is_none() && f < 0.1 {
        w.push(format!(
            "solver.dt_factor = {f}: Δt far below the critical step makes the run {:.0}× slower \
             than the default 0.7 for no accuracy a user can see",
            0.7 / f
        ));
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
    use crate::scene::{Scene, beam::ThreePointBending, plate::NotchedPlate, warnings};

    #[test]
    fn the_paper_scenes_warn_only_where_they_should() {
        // The paper's beam: δ = 6 mm is wider than its 4 mm slot. The default cuts the bonds
        // that cross the slot, so only the uncut variant warns.
        assert!(warnings(&ThreePointBending, &ThreePointBending.defaults()).is_empty());
        let mut uncut = ThreePointBending.defaults();
        uncut.set_text("scene.cut_slot_bonds", "false").unwrap();
        let beam = warnings(&ThreePointBending, &uncut);
        assert_eq!(beam.len(), 1, "{beam:?}");
        assert!(beam[0].contains("wider than the notch slot"));
        // The plate's defaults are fine.
        assert!(warnings(&NotchedPlate, &NotchedPlate.defaults()).is_empty());
        let mut p = NotchedPlate.defaults();
        p.set_text("scene.horizon_factor", "1.5").unwrap();
        p.set_text("solver.dt_factor", "0.01").unwrap();
        p.set_text("loading.end_time", "1e-6").unwrap();
        let w = warnings(&NotchedPlate, &p);
        assert_eq!(w.len(), 3, "{w:?}");
        assert!(w[0].contains("8 neighbours"));
        assert!(w[1].contains("70× slower"));
        assert!(w[2].contains("shorter than one longitudinal wave transit"));
        assert!(cost_warning(1e15, 2, 1e14).unwrap().contains("138.9 h"));
        assert!(cost_warning(1e12, 2, 1e14).is_none());
    }
}
