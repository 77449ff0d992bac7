//! The `explicit` driver: the load patch moved at a constant velocity in velocity Verlet
//! (eq 19; undamped, or damped with the system's coefficient C), bonds breaking as they reach
//! s0 (the dynamic force loop), the force being the reaction on the patch.
//!
//! How slow is slow enough: a ramp of duration t_r on a structure whose first bending period is
//! T₁ leaves an oscillation of relative amplitude ≤ T₁/(π t_r) about the static response
//! (single-degree-of-freedom ramp response), so loading to the peak in t_r = 10 T₁ keeps the
//! elastic force within about 3 % of the quasi-static one; the crack, once unstable, runs
//! dynamically either way. Cost: t_r/Δt steps to the peak, one force pass each.

use crate::solver::PdSystem;
use crate::solver::adr::Prescribed;
use crate::solver::quasi_static::Control;

/// The loading of an explicit run.
#[derive(Debug, Clone, PartialEq)]
pub struct Ramp {
    /// Speed of the load points (m/s) along `direction`.
    pub velocity: f64,
    /// Unit direction (the beam: (0, −1)).
    pub direction: (f64, f64),
    /// Stop at this load-point displacement (m).
    pub max_displacement: f64,
    /// Stop once, past the peak, the force falls below this fraction of it (0: never).
    pub stop_force_fraction: f64,
    /// Steps between samples (callback calls).
    pub sample_every: u64,
    /// Out-of-plane thickness (m), for N and J.
    pub thickness: f64,
}

/// One sample of an explicit run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RampSample {
    /// Steps since the ramp started.
    pub step: u64,
    /// Simulated time (s).
    pub time: f64,
    /// Load-point displacement (m).
    pub displacement: f64,
    /// Reaction on the load points against the direction of motion (N).
    pub force: f64,
    /// Kinetic energy (J) and the work the load points did (J).
    pub kinetic: f64,
    /// Work of the load points so far (J), trapezoidal in time.
    pub external_work: f64,
    /// Energy of the bonds broken so far (J).
    pub dissipated: f64,
}

/// Why an explicit run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum RampStop {
    /// The callback stopped it, with its reason.
    Callback(String),
    /// The force fell below this fraction of the peak after the peak.
    ForceDrop(f64),
    /// The load points reached `max_displacement`.
    MaxDisplacement,
    /// Non-finite displacements or velocities.
    Unstable {
        /// The step.
        step: u64,
    },
}

/// A whole explicit run.
#[derive(Debug, Clone, PartialEq)]
pub struct RampRun {
    /// One per `sample_every` steps.
    pub samples: Vec<RampSample>,
    /// Why the ramp ended.
    pub stop: RampStop,
    /// Time steps (= force evaluations).
    pub steps: u64,
    /// Peak force (N) and its displacement (m), over all steps.
    pub peak: Option<(f64, f64)>,
}

/// Bad input to the explicit driver.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RampError {
    #[error("{0} must be a positive finite number")]
    /// A parameter that must be positive is not.
    NotPositive(&'static str),
    #[error("direction must be a unit vector")]
    /// The direction is not a unit vector.
    Direction,
    #[error("stop_force_fraction must lie in [0, 1)")]
    /// The stop fraction is outside [0, 1).
    Fraction,
    #[error("no load points (the first `load_points` prescribed points), or more than given")]
    /// No prescribed point is a load point.
    NoLoadPoints,
}

fn positive(name: &'static str, v: f64) -> Result<(), RampError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(RampError::NotPositive(name))
    }
}

impl PdSystem {
    /// Runs the ramp from the current state: `fixed` are the prescribed points, the first
    /// `load_points` of them moved by the ramp (their prescribed components), the others held
    /// at their values. `callback` sees the state every `sample_every` steps.
    pub fn run_ramp(
        &mut self,
        fixed: &[Prescribed],
        load_points: usize,
        ramp: &Ramp,
        mut callback: impl FnMut(&PdSystem, &RampSample) -> Control,
    ) -> Result<RampRun, RampError> {
        positive("velocity", ramp.velocity)?;
        positive("max_displacement", ramp.max_displacement)?;
        positive("thickness", ramp.thickness)?;
        if ramp.sample_every == 0 {
            return Err(RampError::NotPositive("sample_every"));
        }
        if ((ramp.direction.0.hypot(ramp.direction.1)) - 1.0).abs() > 1e-9 {
            return Err(RampError::Direction);
        }
        if !(0.0..1.0).contains(&ramp.stop_force_fraction) {
            return Err(RampError::Fraction);
        }
        if load_points == 0 || load_points > fixed.len() {
            return Err(RampError::NoLoadPoints);
        }
        let l = &self.lattice;
        // (padded index, ux, uy, moving): prescribed values at t = 0.
        let pts: Vec<(usize, Option<f64>, Option<f64>, bool)> = fixed
            .iter()
            .enumerate()
            .filter(|(_, p)| p.i < l.nx && p.j < l.ny && l.is_present(l.index(p.i, p.j)))
            .map(|(k, p)| (l.index(p.i, p.j), p.ux, p.uy, k < load_points))
            .collect();
        let (dt, rho, c) = (self.time_step(), self.material.density, self.damping());
        let dir = ramp.direction;
        let v = ramp.velocity;
        let a = self.lattice.dx * self.lattice.dx * ramp.thickness;
        let prescribe = |sys: &mut PdSystem, t: f64| {
            for &(p, ux, uy, moving) in &pts {
                let (d, s) = if moving { (v * t, v) } else { (0.0, 0.0) };
                if let Some(u) = ux {
                    sys.ux[p] = u + d * dir.0;
                    sys.vx[p] = s * dir.0;
                }
                if let Some(u) = uy {
                    sys.uy[p] = u + d * dir.1;
                    sys.vy[p] = s * dir.1;
                }
            }
        };
        let force = |sys: &PdSystem| -> f64 {
            let (mut fx, mut fy) = (0.0, 0.0);
            for &(p, _, _, moving) in &pts {
                if moving {
                    fx += sys.fx[p];
                    fy += sys.fy[p];
                }
            }
            -(fx * dir.0 + fy * dir.1) * a
        };
        let mut run = RampRun {
            samples: Vec::new(),
            stop: RampStop::MaxDisplacement,
            steps: 0,
            peak: None,
        };
        let start = self.steps();
        let t0 = self.time();
        prescribe(self, 0.0);
        self.compute_forces();
        let mut f_prev = force(self);
        let mut work = 0.0;
        // eq 19 with the prescribed points overwritten after each half step.
        let (ka, kh) = ((rho - 0.5 * c * dt) / rho, 0.5 * dt / rho);
        let (kb, kd) = (rho / (rho + 0.5 * c * dt), 0.5 * dt / (rho + 0.5 * c * dt));
        loop {
            let n = self.steps() - start + 1;
            let t = n as f64 * dt;
            for (u, (vv, f)) in self.ux.iter_mut().zip(self.vx.iter_mut().zip(&self.fx)) {
                *vv = ka * *vv + kh * f;
                *u += dt * *vv;
            }
            for (u, (vv, f)) in self.uy.iter_mut().zip(self.vy.iter_mut().zip(&self.fy)) {
                *vv = ka * *vv + kh * f;
                *u += dt * *vv;
            }
            prescribe(self, t);
            self.compute_forces();
            for (vv, f) in self.vx.iter_mut().zip(&self.fx) {
                *vv = kb * *vv + kd * f;
            }
            for (vv, f) in self.vy.iter_mut().zip(&self.fy) {
                *vv = kb * *vv + kd * f;
            }
            prescribe(self, t);
            self.advance_clock();
            run.steps += 1;
            let f = force(self);
            work += 0.5 * (f + f_prev) * v * dt;
            f_prev = f;
            let d = v * t;
            if !f.is_finite() {
                run.stop = RampStop::Unstable { step: n };
                break;
            }
            if run.peak.is_none_or(|p| f > p.0) {
                run.peak = Some((f, d));
            }
            if n.is_multiple_of(ramp.sample_every) {
                let s = RampSample {
                    step: n,
                    time: t0 + t,
                    displacement: d,
                    force: f,
                    kinetic: self.kinetic_energy() * ramp.thickness,
                    external_work: work,
                    dissipated: self.dissipated * ramp.thickness,
                };
                if !s.kinetic.is_finite() {
                    run.stop = RampStop::Unstable { step: n };
                    break;
                }
                run.samples.push(s);
                if let Control::Stop(reason) = callback(self, &s) {
                    run.stop = RampStop::Callback(reason);
                    break;
                }
            }
            if let Some((peak, d_peak)) = run.peak
                && d > d_peak
                && ramp.stop_force_fraction > 0.0
                && f < ramp.stop_force_fraction * peak
            {
                run.stop = RampStop::ForceDrop(ramp.stop_force_fraction);
                break;
            }
            if d >= ramp.max_displacement * (1.0 - 1e-12) {
                run.stop = RampStop::MaxDisplacement;
                break;
            }
        }
        Ok(run)
    }
}
