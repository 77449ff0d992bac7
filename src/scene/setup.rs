//! What every scene turns its parameters into the same way ([`Common`]: the material, the
//! lattice, the heterogeneity, Δt, the thickness), the edge traction, and the one-thread timer
//! of dry-run estimates.

use crate::common::Key;
use crate::model::{BondRules, HeterogeneitySeed, Lattice, Material, PlaneMode};
use crate::scene::heterogeneity::Heterogeneity;
use crate::scene::spec::{
    ALLOW_UNSTABLE_DT, CRITICAL_STRETCH, DENSITY, DT, DT_FACTOR, FORCE_LOOP, FRACTURE_ENERGY,
    HORIZON_FACTOR, KERNEL, PLANE, POISSON_RATIO, RESOLUTION, SAMPLE_INTERVAL, SPACING, THICKNESS,
    YOUNGS_MODULUS,
};
use crate::scene::{ParamError, Params, SetupError};
use crate::solver::{BodyLoad, ForceLoop, PdSystem, SystemSpec};

/// What every scene reads the same way, once: the lattice scale, the material, the
/// heterogeneity, the time step and the force loop.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Common {
    /// Δx = `scene.spacing` / `scene.resolution`, m.
    pub dx: f64,
    /// m = δ/Δx.
    pub horizon_factor: f64,
    /// `scene.thickness`, m (default Δx: [`Common::thickness`]).
    thickness: Option<f64>,
    /// The material, validated (ν, kernel, s0 rule).
    pub material: Material,
    /// M and the heterogeneity model.
    pub heterogeneity: Heterogeneity,
    /// `solver.dt`, if set, s.
    pub dt: Option<f64>,
    /// `solver.dt_factor`.
    pub dt_factor: f64,
    /// `solver.allow_unstable_dt`.
    pub allow_unstable_dt: bool,
    /// `solver.force_loop`.
    pub force_loop: ForceLoop,
}

impl Common {
    /// Reads the shared keys and checks the material.
    pub fn read(p: &Params) -> Result<Common, SetupError> {
        let dx = p.get(&SPACING)? / p.get(&RESOLUTION)?;
        let horizon_factor = p.get(&HORIZON_FACTOR)?;
        let material = Material {
            density: p.get(&DENSITY)?,
            youngs_modulus: p.get(&YOUNGS_MODULUS)?,
            fracture_energy: p.get(&FRACTURE_ENERGY)?,
            poisson_ratio: p.get(&POISSON_RATIO)?,
            kernel: p.get(&KERNEL)?,
            plane: p.get(&PLANE)?,
            critical_stretch: p.get(&CRITICAL_STRETCH)?,
        };
        material.validate()?;
        Ok(Common {
            dx,
            horizon_factor,
            thickness: p.opt(&THICKNESS)?,
            material,
            heterogeneity: Heterogeneity::read(p, horizon_factor * dx)?,
            dt: p.opt(&DT)?,
            dt_factor: p.get(&DT_FACTOR)?,
            allow_unstable_dt: p.get(&ALLOW_UNSTABLE_DT)?,
            force_loop: p.get(&FORCE_LOOP)?,
        })
    }

    /// δ = m·Δx, m.
    pub fn delta(&self) -> f64 {
        self.horizon_factor * self.dx
    }

    /// The thickness that turns per-thickness values into N and J: `scene.thickness`, or Δx.
    pub fn thickness(&self) -> f64 {
        self.thickness.unwrap_or(self.dx)
    }

    /// Number of cells along `extent` (the value of `key`); at least `min`.
    pub fn cells(&self, key: &Key<f64>, extent: f64, min: usize) -> Result<usize, SetupError> {
        let dx = self.dx;
        let n = (extent / dx).round();
        if n < min as f64 || n > 1e6 {
            return Err(ParamError::new(
                key.name(),
                format!("{extent} m at Δx = {dx:e} m gives {n} points; need {min} to 1e6"),
            )
            .into());
        }
        Ok(n as usize)
    }

    /// The lattice of nx × ny cells at this spacing and horizon.
    pub fn lattice(&self, nx: usize, ny: usize) -> Result<Lattice, SetupError> {
        Ok(Lattice::new(
            nx,
            ny,
            self.dx,
            self.horizon_factor.floor() as usize,
        )?)
    }

    /// Bond rules with this heterogeneity and seed, without zone or cut.
    pub fn bond_rules(&self, seed: HeterogeneitySeed) -> BondRules {
        BondRules {
            heterogeneity: self.heterogeneity.fraction,
            seed,
            model: self.heterogeneity.model.clone(),
            ..BondRules::homogeneous()
        }
    }

    /// The system of these bond rules and loads (no damping), with Δt and the force loop set.
    pub fn system(
        &self,
        lattice: Lattice,
        bonds: BondRules,
        loads: Vec<BodyLoad>,
        damping: f64,
    ) -> Result<PdSystem, SetupError> {
        let mut sys = PdSystem::new(SystemSpec {
            lattice,
            horizon_factor: self.horizon_factor,
            material: self.material.clone(),
            bonds,
            loads,
            damping,
        })?;
        self.set_time_step(&mut sys)?;
        Ok(sys)
    }

    /// Sets Δt from solver.dt or solver.dt_factor (SPEC §1.7), and the force loop.
    fn set_time_step(&self, sys: &mut PdSystem) -> Result<(), SetupError> {
        sys.set_force_loop(self.force_loop);
        let allow = self.allow_unstable_dt;
        let dt = match self.dt {
            Some(dt) => dt,
            None => {
                let f = self.dt_factor;
                if f > 1.0 && !allow {
                    return Err(ParamError::new(
                        DT_FACTOR.name(),
                        format!(
                            "{f} puts Δt = {:.4e} s above the critical Δt_c = {:.4e} s \
                             (set solver.allow_unstable_dt = true to run it anyway)",
                            f * sys.critical_time_step(),
                            sys.critical_time_step()
                        ),
                    )
                    .into());
                }
                f * sys.critical_time_step()
            }
        };
        sys.set_time_step(dt, allow)?;
        Ok(())
    }

    /// The material's Rayleigh wave speed c_R, m/s, as a run's metrics compute it.
    pub fn rayleigh_speed(&self) -> Option<f64> {
        let m = &self.material;
        crate::metrics::rayleigh_speed(
            m.youngs_modulus,
            m.density,
            m.plane.poisson_ratio(),
            m.plane == PlaneMode::Stress,
        )
    }
}

/// The scales that set the resolution of a run's metrics (SPEC §3 revision 2), as the report
/// needs them without running anything.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scales {
    /// Δx, m.
    pub spacing: f64,
    /// m = δ/Δx.
    pub horizon_factor: f64,
    /// The thickness that turns per-thickness values into N and J, m.
    pub thickness: f64,
    /// The crack-sample interval of a dynamic scene, s (none for quasi-static scenes).
    pub sample_interval: Option<f64>,
}

impl Scales {
    /// The scales of a scene's parameters.
    pub fn of(p: &Params) -> Result<Scales, ParamError> {
        let spacing = p.get(&SPACING)? / p.get(&RESOLUTION)?;
        Ok(Scales {
            spacing,
            horizon_factor: p.get(&HORIZON_FACTOR)?,
            thickness: p.opt(&THICKNESS)?.unwrap_or(spacing),
            sample_interval: if p.declares(&SAMPLE_INTERVAL) {
                p.opt(&SAMPLE_INTERVAL)?
            } else {
                None
            },
        })
    }
}

/// Effective Δx of a scene's parameters, m.
pub fn spacing(p: &Params) -> Result<f64, ParamError> {
    Ok(p.get(&SPACING)? / p.get(&RESOLUTION)?)
}

/// The material's Rayleigh wave speed c_R, m/s, as a run's metrics compute it: the reference of
/// the crack-speed ratios. None for an invalid material.
pub fn rayleigh_speed(p: &Params) -> Option<f64> {
    Common::read(p).ok()?.rayleigh_speed()
}

/// A traction σ pulling the top and bottom edges outward, as the body force σ/(rows·Δx)
/// on the `rows` outermost rows at each end (SPEC §2), so the force per unit length of edge
/// is σ.
pub(crate) fn edge_traction(
    nx: usize,
    ny: usize,
    rows: usize,
    sigma: f64,
    dx: f64,
) -> Vec<BodyLoad> {
    let b = sigma / (rows as f64 * dx);
    let mut loads = Vec::with_capacity(2 * rows * nx);
    for j in 0..rows {
        for i in 0..nx {
            loads.push(BodyLoad {
                i,
                j,
                bx: 0.0,
                by: -b,
            });
            loads.push(BodyLoad {
                i,
                j: ny - 1 - j,
                bx: 0.0,
                by: b,
            });
        }
    }
    loads
}

/// Seconds of one call of `f` on a one-thread pool (a study runs each run on about one thread):
/// the best of `rounds` after one warm-up call (0: a single call), for a dry run's estimate of
/// the time a run takes on this machine at this lattice size.
pub(crate) fn time_one_thread(rounds: usize, mut f: impl FnMut() + Send) -> f64 {
    let pool = match rayon::ThreadPoolBuilder::new().num_threads(1).build() {
        Ok(p) => p,
        Err(_) => return f64::NAN,
    };
    pool.install(|| {
        if rounds > 0 {
            f();
        }
        (0..rounds.max(1))
            .map(|_| {
                let t = std::time::Instant::now();
                f();
                t.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min)
    })
}
