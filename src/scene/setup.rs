//! What every scene turns its parameters into the same way: the material, the lattice, Δt,
//! the edge traction, the thickness, and the homogeneous system of the validation scenes.

use crate::model::{
    BondRules, BondSampling, CorrelatedField, Covariance, CriticalStretch, HeterogeneityModel,
    Kernel, Lattice, Material, PlaneMode, Quantile, StrengthSupport, WeibullStrength,
};
use crate::scene::{ParamError, Params, RunRequest, SetupError};
use crate::solver::{BodyLoad, ForceLoop, PdSystem, SystemSpec};

pub(crate) fn material(p: &Params) -> Result<Material, SetupError> {
    let m = Material {
        density: p.f64("material.density"),
        youngs_modulus: p.f64("material.youngs_modulus"),
        fracture_energy: p.f64("material.fracture_energy"),
        poisson_ratio: p.f64("material.poisson_ratio"),
        kernel: Kernel::parse(p.text("material.kernel")).unwrap_or(Kernel::Quadratic),
        plane: if p.text("material.plane") == "strain" {
            PlaneMode::Strain
        } else {
            PlaneMode::Stress
        },
        critical_stretch: if p.text("material.critical_stretch") == "paper-eq14" {
            CriticalStretch::PaperEq14
        } else {
            CriticalStretch::Consistent
        },
    };
    m.validate()?;
    Ok(m)
}

/// Effective Δx.
pub fn spacing(p: &Params) -> f64 {
    p.f64("scene.spacing") / p.f64("scene.resolution")
}

/// The material's Rayleigh wave speed c_R, m/s, as a run's metrics compute it: the reference of
/// the crack-speed ratios. None for an invalid material.
pub fn rayleigh_speed(p: &Params) -> Option<f64> {
    let m = material(p).ok()?;
    crate::metrics::rayleigh_speed(
        m.youngs_modulus,
        m.density,
        m.plane.poisson_ratio(),
        m.plane == PlaneMode::Stress,
    )
}

/// Number of cells along an extent; the extent must hold at least `min` cells.
pub(crate) fn cells(p: &Params, key: &str, dx: f64, min: usize) -> Result<usize, SetupError> {
    let n = (p.f64(key) / dx).round();
    if n < min as f64 || n > 1e6 {
        return Err(ParamError::new(
            key,
            format!(
                "{} m at Δx = {dx:e} m gives {n} points; need {min} to 1e6",
                p.f64(key)
            ),
        )
        .into());
    }
    Ok(n as usize)
}

pub(crate) fn lattice(p: &Params, nx: usize, ny: usize, dx: f64) -> Result<Lattice, SetupError> {
    let m = p.f64("scene.horizon_factor");
    Ok(Lattice::new(nx, ny, dx, m.floor() as usize)?)
}

/// Sets Δt from solver.dt or solver.dt_factor (SPEC §1.7), and the force loop
/// (`solver.force_loop`, checked against its choices when the study was read).
pub(crate) fn time_step(sys: &mut PdSystem, p: &Params) -> Result<(), SetupError> {
    if let Some(l) = ForceLoop::parse(p.text("solver.force_loop")) {
        sys.set_force_loop(l);
    }
    let allow = p.bool("solver.allow_unstable_dt");
    let dt = match p.opt_f64("solver.dt") {
        Some(dt) => dt,
        None => {
            let f = p.f64("solver.dt_factor");
            if f > 1.0 && !allow {
                return Err(ParamError::new(
                    "solver.dt_factor",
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

pub(crate) fn thickness(p: &Params, dx: f64) -> f64 {
    p.opt_f64("scene.thickness").unwrap_or(dx)
}

/// The heterogeneity model of `heterogeneity.*` (SPEC §1.5); the correlation length defaults
/// to δ = m·Δx. The choice keys are checked by the parameter registry, so an unknown name
/// cannot reach here.
pub(crate) fn heterogeneity_model(p: &Params) -> HeterogeneityModel {
    match p.text("heterogeneity.model") {
        "correlated" => HeterogeneityModel::Correlated(CorrelatedField {
            correlation_length: p
                .opt_f64("heterogeneity.correlation_length")
                .unwrap_or_else(|| p.f64("scene.horizon_factor") * spacing(p)),
            covariance: Covariance::parse(p.text("heterogeneity.covariance"))
                .unwrap_or(Covariance::Exponential),
            sampling: BondSampling::parse(p.text("heterogeneity.sampling"))
                .unwrap_or(BondSampling::Midpoint),
            quantile: Quantile::parse(p.text("heterogeneity.quantile"))
                .unwrap_or(Quantile::Empirical),
        }),
        "weibull" => HeterogeneityModel::Weibull(WeibullStrength {
            shape: p.f64("heterogeneity.weibull_shape"),
            support: StrengthSupport::parse(p.text("heterogeneity.weibull_support"))
                .unwrap_or(StrengthSupport::Bond),
        }),
        _ => HeterogeneityModel::Bonds,
    }
}

/// A system without notch or no-fail zone (the validation scenes), with Δt set.
pub(crate) fn homogeneous_system(
    req: &RunRequest,
    nx: usize,
    ny: usize,
    dx: f64,
    loads: Vec<BodyLoad>,
) -> Result<PdSystem, SetupError> {
    let p = req.params;
    let mut sys = PdSystem::new(SystemSpec {
        lattice: lattice(p, nx, ny, dx)?,
        horizon_factor: p.f64("scene.horizon_factor"),
        material: material(p)?,
        bonds: BondRules {
            heterogeneity: p.f64("heterogeneity"),
            seed: req.seed,
            model: heterogeneity_model(p),
            ..BondRules::homogeneous()
        },
        loads,
        damping: 0.0,
    })?;
    time_step(&mut sys, p)?;
    Ok(sys)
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
