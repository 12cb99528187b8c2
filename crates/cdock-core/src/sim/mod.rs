//! Closed-loop simulation (needs the `alloc` feature for its time series): both craft
//! propagated in MEE with the Gauss equations and their perturbations, the controller
//! sampled every control period with zero-order hold, and events located exactly: stage
//! separations (the integrator steps to `n t_s`), docking, contact and timeout (docs/model.md
//! sections 5, 9 and 11).

mod actuation;
pub mod columns;
mod engine;
pub mod horizon;
mod record;
mod settings;

pub use actuation::{
    Actuation, Allocated, AllocatorKind, AnyAllocator, FinalPotentials, TargetReaction,
};
pub use columns::{
    ACTUATOR_COLUMNS, COLUMNS, Column, ColumnType, KNOWLEDGE_COLUMNS, PLASMA_COLUMNS, RunColumn,
    columns_for,
};
pub use engine::{
    Dynamics, FIRST_PERIOD_STEPS, HeldCommand, first_step, simulate, simulate_cancellable,
    simulate_timed,
};
pub use record::{
    ActuatorRecord, Guarantee, KnowledgeRecord, KnowledgeSummary, Outcome, PlasmaRecord,
    PlasmaSummary, Record, Separation, SimResult, Summary, UncertaintySummary,
};
pub use settings::{IntegratorSettings, LYAPUNOV_DEFAULT_DURATION_S, SimulationSettings};

use crate::allocation::AllocationError;
use crate::check::Num;
use crate::control::{ControlError, DockingGeometry};
use crate::coulomb::CoulombError;
use crate::integrate::AdaptiveSettings;
use crate::integrate::IntegrateError;
use crate::math;
use crate::orbit::{Mee, OrbitError};
use crate::perturbation::PerturbationError;
use crate::perturbation::PerturbationSet;
use crate::staging::StagingError;
use crate::staging::{SeparationDirection, StageSchedule};
use crate::thruster::ThrusterError;

/// Size of the integrated state: target MEE (6), chaser MEE (6), control delta-v (1).
pub const STATE_DIM: usize = 13;

/// Any error of a closed-loop run ([`simulate`], [`Dynamics`]): the module errors it can
/// meet, each converting with `?`. It converts into the crate-wide [`crate::Error`]
/// variant of the same name (so `?` from a run into `crate::Error` gives the same
/// variants as the module errors would), which is why `sim` needs no import of the
/// crate-wide error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimulateError {
    /// Invalid orbit, state or frame geometry.
    #[error(transparent)]
    Orbit(#[from] OrbitError),
    /// Invalid controller parameters or a controller failure.
    #[error(transparent)]
    Control(#[from] ControlError),
    /// Invalid sphere, Coulomb model or geometry (intersecting spheres).
    #[error(transparent)]
    Coulomb(#[from] CoulombError),
    /// Invalid thruster, gun, current or charge-balance input.
    #[error(transparent)]
    Thruster(#[from] ThrusterError),
    /// Invalid stage schedule, separation or mass.
    #[error(transparent)]
    Staging(#[from] StagingError),
    /// Invalid integrator settings, or an integration that could not proceed.
    #[error(transparent)]
    Integrate(#[from] IntegrateError),
    /// Invalid perturbation parameters, or a state a perturbation model rejects.
    #[error(transparent)]
    Perturbation(#[from] PerturbationError),
    /// Invalid allocator configuration or demand, or an allocation that failed.
    #[error(transparent)]
    Allocation(#[from] AllocationError),
    /// Invalid simulation settings or a failed run.
    #[error(transparent)]
    Sim(#[from] SimError),
}

/// Most instants a run may record (rows of `timeseries.csv`): every control step of more
/// than 11 days at the default 1 s period, or 1.9 years at the default `record_every =
/// 60`, far beyond a docking (the paper's takes 20 h: 1200 records by default). A record
/// is kept in memory until the run ends and becomes a CSV row of up to about 2 kB, so the
/// bound keeps a run's memory and files finite. `cdock plot` refuses a `timeseries.csv`
/// with more rows.
pub const MAX_RECORDS: u64 = 1_000_000;

/// The most instants a run records: every `record_every`-th of the `duration_s /
/// control_period_s` control steps from the first, and the last instant,
/// `floor(duration_s / control_period_s / record_every) + 2`.
#[must_use]
pub fn record_bound(duration_s: f64, control_period_s: f64, record_every: u32) -> f64 {
    math::floor(duration_s / control_period_s / f64::from(record_every.max(1))) + 2.0
}

/// Checks that a run records at most [`MAX_RECORDS`] instants ([`record_bound`]).
///
/// # Errors
/// [`SimError::TooManyRecords`] with the count and the settings that make it.
pub fn check_records(
    duration_s: f64,
    control_period_s: f64,
    record_every: u32,
) -> Result<(), SimError> {
    let records = record_bound(duration_s, control_period_s, record_every);
    if records <= MAX_RECORDS as f64 {
        Ok(())
    } else {
        Err(SimError::TooManyRecords {
            records,
            duration_s,
            control_period_s,
            record_every,
        })
    }
}

/// A count held as a float in a message: every digit below 1e15 (exact), else as [`Num`].
struct Count(f64);

impl core::fmt::Display for Count {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        if self.0.abs() < 1e15 {
            write!(f, "{:.0}", self.0)
        } else {
            write!(f, "{}", Num(self.0))
        }
    }
}

/// A run that failed ([`simulate_timed`], [`first_step`]): what failed and when.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{error}")]
pub struct RunFailure {
    /// The simulated time of the failure, s: the control instant of a failed control
    /// step, else the last time the integrator reached before the step that failed.
    pub t_s: f64,
    /// What failed.
    #[source]
    pub error: SimulateError,
}

/// Errors of a simulation set-up.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// A simulation setting is outside its allowed range.
    #[error("simulation setting {name} = {value} {unit} must be {}", crate::check::InRange(range), value = Num(*value))]
    BadSetting {
        /// Setting name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// Its unit.
        unit: &'static str,
        /// The allowed range, in words.
        range: &'static str,
    },
    /// The controller failed at a control instant.
    #[error("controller failed at t = {t_s} s: {source}", t_s = Num(*t_s))]
    Controller {
        /// Time of the failure, s.
        t_s: f64,
        /// What failed.
        source: ControlError,
    },
    /// The initial states are not valid orbits or frames.
    #[error(transparent)]
    Orbit(#[from] OrbitError),
    /// The allocator failed at a control instant.
    #[error("allocation failed at t = {t_s} s: {source}", t_s = Num(*t_s))]
    Allocation {
        /// Time of the failure, s.
        t_s: f64,
        /// What failed.
        source: AllocationError,
    },
    /// No potential balances a craft's currents in the plasma at a control instant (a
    /// commanded current beyond what the plasma returns inside the bracket), or the
    /// plasma's current on it could not be evaluated.
    #[error("the {craft}'s potential in the plasma failed at t = {t_s} s: {source}", t_s = Num(*t_s))]
    Plasma {
        /// Time of the failure, s.
        t_s: f64,
        /// The craft whose potential or current failed.
        craft: crate::charging::Craft,
        /// What failed.
        source: crate::charging::ChargingError,
    },
    /// The run was stopped through its cancellation flag
    /// ([`simulate_cancellable`]: Ctrl-C, SIGTERM) before it ended; it has no result.
    #[error("the run was cancelled at t = {t_s} s (simulated time)", t_s = Num(*t_s))]
    Cancelled {
        /// Simulated time of the control step at which the flag was seen, s.
        t_s: f64,
    },
    /// The run would record more than [`MAX_RECORDS`] instants.
    #[error(
        "the run would record up to {records} instants (duration {duration_s} s / control \
         period {control_period_s} s / record_every {record_every}, + 2); a run records at \
         most {MAX_RECORDS}: raise record_every, lengthen the control period or shorten \
         the run",
        records = Count(*records), duration_s = Num(*duration_s),
        control_period_s = Num(*control_period_s)
    )]
    TooManyRecords {
        /// The instants it would record ([`record_bound`]).
        records: f64,
        /// Run length, s.
        duration_s: f64,
        /// Control period, s.
        control_period_s: f64,
        /// Record every this many control steps.
        record_every: u32,
    },
    /// The propellant ran out: the chaser mass reached zero.
    #[error(
        "chaser mass {mass_kg} kg at t = {t_s} s must stay > 0 (propellant exhausted)",
        mass_kg = Num(*mass_kg), t_s = Num(*t_s)
    )]
    MassExhausted {
        /// Time, s.
        t_s: f64,
        /// Mass, kg.
        mass_kg: f64,
    },
}

/// How the run decides that the chaser has docked (docs/model.md section 11).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DockingTolerance {
    /// Distance to the docking point below which the chaser may dock, m (default 0.05).
    pub position_m: f64,
    /// Relative speed below which it may dock, m/s (default 1e-3); also the speed above
    /// which a contact of the spheres is a collision.
    pub velocity_mps: f64,
}

impl Default for DockingTolerance {
    fn default() -> Self {
        Self {
            position_m: 0.05,
            velocity_mps: 1e-3,
        }
    }
}

/// Stage separations: the schedule of eq 30 and the separation impulse (docs/model.md
/// section 5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Staging {
    /// Masses and times.
    pub schedule: StageSchedule,
    /// Ejection speed of a stage relative to the chaser, m/s (>= 0).
    pub v_sep_mps: f64,
    /// Ejection direction rule.
    pub direction: SeparationDirection,
}

/// Everything a run needs besides the controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimConfig {
    /// Gravitational parameter of the truth model, m^3/s^2.
    pub mu_m3_s2: f64,
    /// Initial target MEE.
    pub target: Mee,
    /// Initial chaser MEE.
    pub chaser: Mee,
    /// Perturbations on the target (it is not controlled: docs/model.md section 2).
    pub target_perturbations: PerturbationSet,
    /// Perturbations on the chaser (including any bounded test disturbance).
    pub chaser_perturbations: PerturbationSet,
    /// Chaser mass without staging, kg (ignored when `staging` is set).
    pub chaser_mass_kg: f64,
    /// Stage separations, if any.
    pub staging: Option<Staging>,
    /// Control period (zero-order hold), s.
    pub control_period_s: f64,
    /// Run length before a timeout, s.
    pub duration_s: f64,
    /// Docking and collision thresholds.
    pub docking: DockingTolerance,
    /// The truth geometry: the two spheres (contact when the centres are `R_t + R_c`
    /// apart) and the docking point, target LVLH, that the run's docking and contact
    /// events, records and summary use. It is the truth's own, not read from the
    /// controller's reference (which a controller may get wrong).
    pub geometry: DockingGeometry,
    /// Integrator settings for the 13-element state.
    pub integrator: AdaptiveSettings<STATE_DIM>,
    /// Record every this many control steps (>= 1); the first and last instants are always
    /// recorded.
    pub record_every: u32,
    /// How the command becomes force.
    pub actuation: Actuation,
    /// End the run at the first saturated control step (for feasibility searches, where
    /// the rest of a saturated run is of no interest). Default false.
    pub stop_on_saturation: bool,
    /// What the controller and the allocator do not know (`None`: they are given the
    /// truth; the `[uncertainty]` table).
    pub uncertainty: Option<crate::uncertainty::Uncertainty>,
}

impl SimConfig {
    /// Checks the settings that the types do not already guarantee, and that the truth
    /// geometry agrees with the truth Coulomb model of allocated actuation: its sphere
    /// radii must equal [`SimConfig::geometry`]'s (else the force would be computed for
    /// spheres other than those whose contact ends the run). The geometry itself is
    /// valid by construction ([`DockingGeometry::try_new`]).
    ///
    /// # Errors
    /// [`SimError::BadSetting`] naming the first bad value (for a radius mismatch, the
    /// truth Coulomb model's radius). The number of records is checked by [`simulate`]
    /// ([`check_records`]).
    pub fn validate(&self) -> Result<(), SimError> {
        let check = |name, value: f64, unit, range, ok: bool| {
            if value.is_finite() && ok {
                Ok(())
            } else {
                Err(SimError::BadSetting {
                    name,
                    value,
                    unit,
                    range,
                })
            }
        };
        check("mu", self.mu_m3_s2, "m^3/s^2", "> 0", self.mu_m3_s2 > 0.0)?;
        check(
            "chaser mass",
            self.chaser_mass_kg,
            "kg",
            "> 0",
            self.chaser_mass_kg > 0.0,
        )?;
        let dt = self.control_period_s;
        check("control period", dt, "s", "> 0", dt > 0.0)?;
        check(
            "duration",
            self.duration_s,
            "s",
            "> 0",
            self.duration_s > 0.0,
        )?;
        let tol = self.docking;
        check(
            "docking position tolerance",
            tol.position_m,
            "m",
            "> 0",
            tol.position_m > 0.0,
        )?;
        check(
            "docking velocity tolerance",
            tol.velocity_mps,
            "m/s",
            "> 0",
            tol.velocity_mps > 0.0,
        )?;
        let every = f64::from(self.record_every);
        check(
            "record_every",
            every,
            "control steps",
            ">= 1",
            self.record_every >= 1,
        )?;
        if let Actuation::Allocated(a) = &self.actuation {
            let spheres = a.truth_coulomb.spheres();
            let (r_t, r_c) = (spheres.radius_target_m(), spheres.radius_chaser_m());
            check(
                "truth Coulomb target radius",
                r_t,
                "m",
                "equal to the geometry's target radius R_t",
                r_t == self.geometry.radius_target_m(),
            )?;
            check(
                "truth Coulomb chaser radius",
                r_c,
                "m",
                "equal to the geometry's chaser radius R_c",
                r_c == self.geometry.radius_chaser_m(),
            )?;
        }
        if let Some(s) = &self.staging {
            check(
                "separation speed",
                s.v_sep_mps,
                "m/s",
                ">= 0",
                s.v_sep_mps >= 0.0,
            )?;
        }
        Ok(())
    }
}
