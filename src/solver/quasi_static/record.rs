//! What the quasi-static driver records per load increment.

/// Something the driver did besides a plain converged increment.
#[derive(Debug, Clone, PartialEq)]
pub enum Event {
    /// The increment did not converge from the last equilibrium at the full step, and the
    /// step was cut: `from` → `to` (m of prescribed displacement).
    StepCut {
        /// The step tried, m.
        from: f64,
        /// The step taken, m.
        to: f64,
    },
    /// Unstable crack growth at fixed displacement: after the first equilibrium of the
    /// increment, `rounds` rounds of breaking and re-equilibrating broke `bonds` bonds and the
    /// force fell from `force_before` to `force_after` (N). No equilibrium with the shorter
    /// crack exists at this displacement (a snap-back of the force–displacement curve); the
    /// driver follows the crack at fixed displacement to the next equilibrium, and the elastic
    /// energy released beyond the bonds' own goes to the damped energy.
    UnstableGrowth {
        /// Break rounds.
        rounds: u32,
        /// Bonds broken.
        bonds: u64,
        /// Load-patch force before the jump, N.
        force_before: f64,
        /// Load-patch force after it, N.
        force_after: f64,
    },
    /// An equilibrium solve stopped at its iteration limit with this relative residual.
    Unconverged {
        /// The residual reached.
        residual: f64,
    },
    /// The stiffness was singular on a search direction (a mechanism: a point or piece held
    /// by one bond, or by collinear ones).
    Singular,
    /// Breaking cut pieces off the body: `points` points now lie on fragments that no chain
    /// of intact bonds connects to a support or the load patch (in all, this increment's
    /// included), and are held where they are ([`super::fragments`]).
    Fragments {
        /// Points held, in all.
        points: usize,
    },
}

/// One load increment, at its final equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct Increment {
    /// 1, 2, ...
    pub index: u64,
    /// Prescribed load-point displacement (m).
    pub displacement: f64,
    /// Load-patch force at the final equilibrium (N).
    pub force: f64,
    /// Load-patch force at the first equilibrium of the increment, before its bonds broke (N):
    /// the end of the elastic segment, which the external work integrates.
    pub force_elastic: f64,
    /// Force evaluations of this increment: residual passes plus stiffness products (a K
    /// product is the same stencil as a force pass and costs about as much; ADR: its
    /// iterations).
    pub force_evaluations: u64,
    /// Linear-solver iterations (Newton) or relaxation iterations (ADR).
    pub iterations: u64,
    /// Break rounds (equilibria after the first).
    pub rounds: u32,
    /// Bonds broken by this increment.
    pub bonds_broken: u64,
    /// Relative residual of the final equilibrium (‖r_free‖₁/|F_load|; ADR: its own norm).
    pub residual: f64,
    /// Energies at the final equilibrium, J: elastic U, dissipated D (bond energies at
    /// breaking), external work W = ∫F dd, and the damped energy: what left the system between
    /// equilibria at fixed displacement (U + D before a break round minus after it; for ADR
    /// also what its fictitious damping took), i.e. what a dynamic run would carry off as
    /// kinetic energy.
    pub elastic_energy: f64,
    /// D, J.
    pub dissipated_energy: f64,
    /// W, J.
    pub external_work: f64,
    /// Damped energy, J (cumulative).
    pub damped_energy: f64,
    /// Whether the damped energy was measured on its own (Newton: from the energy drops at
    /// fixed displacement), so that the balance is a check.
    pub balance_measured: bool,
    /// Step cuts, unstable growth, unconverged equilibria of this increment, in order.
    pub events: Vec<Event>,
}

impl Increment {
    /// Whether every equilibrium of the increment converged (no [`Event::Unconverged`] or
    /// [`Event::Singular`] kept).
    pub fn converged(&self) -> bool {
        !self
            .events
            .iter()
            .any(|e| matches!(e, Event::Unconverged { .. } | Event::Singular))
    }

    /// |W − (U + D + damped)| / W: the energy balance error, the damped energy kept apart.
    /// `None` for ADR, whose damped energy is the remainder W − U − D (its fictitious damping
    /// and its error cannot be told apart).
    pub fn balance_error(&self) -> Option<f64> {
        if !self.balance_measured {
            return None;
        }
        let held = self.elastic_energy + self.dissipated_energy + self.damped_energy;
        Some(if self.external_work > 0.0 {
            (self.external_work - held).abs() / self.external_work
        } else {
            held.abs()
        })
    }
}

/// What the callback returns after each increment.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Control {
    /// Go on with the next increment.
    Continue,
    /// Stop the run, with the reason (e.g. the crack reached the load patch region).
    Stop(String),
}

/// Why a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum StopReason {
    /// The callback stopped it.
    Callback(String),
    /// The force fell below this fraction of the peak after the peak.
    ForceDrop(f64),
    /// The schedule's maximum displacement was reached.
    MaxDisplacement,
    /// A residual became non-finite.
    NonFinite,
}

/// A whole run.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// Every increment, in order.
    pub increments: Vec<Increment>,
    /// Why the run ended.
    pub stop: StopReason,
    /// Over all increments (and the first solve).
    pub force_evaluations: u64,
    /// Linear-solver (or ADR) iterations over all increments.
    pub iterations: u64,
    /// Peak force (N) and its displacement (m).
    pub peak: Option<(f64, f64)>,
    /// Points held where they were at the end because they lie on fragments held by nothing
    /// ([`super::fragments`]; Newton only, ADR relaxes them with the rest).
    pub held_points: usize,
}
