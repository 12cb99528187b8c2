//! From a [`Scenario`] to the runtime objects: [`SimConfig`] and an [`AnyController`].
//!
//! One builder per table, in the file named for it (`build/builder.rs`: the table's
//! settings and its key path, with which it names its errors): `[orbit]` (`orbit.rs`),
//! `[chaser]`, `[geometry]`, `[staging]`, `[actuator]` with its thrusters (`actuator.rs`),
//! `[controller]`, `[perturbations.*]`, `[simulation]`, `[allocation]`,
//! `[environment.plasma]` (`plasma.rs`) and `[uncertainty]`. Every value goes through the
//! core's validating constructors; their typed errors are mapped to the key that holds
//! the value ([`ScenarioError::out_of_range`]). [`Scenario::build`] calls them in the
//! order of the keys' use, then finds the warnings across tables in their own pass
//! (`warnings.rs`, [`Warning`]), then runs the pre-flight checks (`preflight.rs`; docs/model.md
//! section 9's closed-form demand at `t = 0` against the actuator authority is the
//! controller's, [`AuthorityCheck`]) and the run's first control period, whose failures
//! name the key behind them (`blame.rs`).

use super::ScenarioError;
use super::spec::{ActuatorSpec, LimitKind, Scenario};
use crate::charging::PlasmaPair;
use crate::control::{ActuatorLimit, AnyController, Controller, DockingGeometry};
use crate::sim::{Actuation, SimConfig};

mod actuator;
mod allocation;
mod blame;
mod builder;
mod chaser;
mod controller;
mod geometry;
mod orbit;
mod perturbations;
mod plasma;
mod preflight;
mod simulation;
mod staging;
mod uncertainty;
mod warnings;

pub use controller::AuthorityCheck;
pub use warnings::Warning;

use builder::Builder;
use controller::Start;

/// A validated scenario: what [`crate::sim::simulate`] takes, and what to tell the user
/// before the run.
#[derive(Debug, Clone, PartialEq)]
pub struct Built {
    /// The run settings.
    pub config: SimConfig,
    /// The controller, with its actuator limit.
    pub controller: AnyController,
    /// The actuator limit (also inside the controller).
    pub limit: Option<ActuatorLimit>,
    /// The pre-flight check (PTSMC only).
    pub authority: Option<AuthorityCheck>,
    /// Things the user should know before running (loud, but not errors).
    pub warnings: Vec<Warning>,
}

impl TryFrom<&Scenario> for Built {
    type Error = ScenarioError;

    /// The same as [`Scenario::build`].
    fn try_from(s: &Scenario) -> Result<Self, ScenarioError> {
        s.build()
    }
}

impl Scenario {
    /// Validates the scenario and builds the runtime objects.
    ///
    /// # Errors
    /// [`ScenarioError`] naming the key (no location: see [`Scenario::from_toml_str`]).
    pub fn build(&self) -> Result<Built, ScenarioError> {
        if let Some(name) = &self.name {
            crate::check::names::check_scenario_name(name).map_err(|e| {
                ScenarioError::new(super::ErrorKind::OutOfRange, "name", e.to_string())
            })?;
        }
        // Every key against its documented range, named by its path.
        if let Some((path, e)) = crate::param::Table::first_invalid(self, "") {
            return Err(ScenarioError::out_of_range(path, e));
        }
        let orbit = Builder::new(&self.orbit, "orbit");
        let mu = self.orbit.mu_m3_s2;
        let target = orbit.target_mee()?;
        let target_state = orbit.state(&target)?;
        // The chaser's initial state, from its offset in target LVLH.
        let chaser_table = Builder::new(&self.chaser, "chaser");
        let chaser = chaser_table.initial_mee(&target_state, mu, &self.orbit)?;
        let offset = chaser_table.offset();
        let reference = Builder::new(&self.geometry, "geometry").reference(offset)?;
        let geometry = *reference.geometry();
        chaser_table.outside_contact(&geometry)?;

        let m0 = self.chaser.mass_kg;
        let staging = Builder::new(&self.staging, "staging").staging(m0)?;
        let actuator = Builder::new(&self.actuator, "actuator");
        let limit = actuator.limit()?;
        let start = Start {
            offset,
            mass_kg: m0,
            geometry: &self.geometry,
        };
        let (controller, authority) = Builder::new(&self.controller, "controller")
            .controller(mu, &reference, &start, limit)?;

        let perturbations = &self.perturbations;
        let target_perturbations = Builder::new(&perturbations.target, "perturbations.target")
            .perturbations(mu, self.target.mass_kg, geometry.radius_target_m())?;
        let chaser_perturbations = Builder::new(&perturbations.chaser, "perturbations.chaser")
            .perturbations(mu, m0, geometry.radius_chaser_m())?;

        let sim = Builder::new(&self.simulation, "simulation");
        let duration_s = sim.duration_s(controller.guarantee_time_s());
        let integrator = sim.integrator()?;
        let actuation = self.actuation(&actuator, &geometry)?;
        let uncertainty = self
            .uncertainty
            .as_ref()
            .map(|spec| {
                Builder::new(spec, "uncertainty").uncertainty(
                    duration_s,
                    self.simulation.control_period_s,
                    self.actuator.limit,
                )
            })
            .transpose()?;
        let config = SimConfig {
            mu_m3_s2: mu,
            target,
            chaser,
            target_perturbations,
            chaser_perturbations,
            chaser_mass_kg: staging.map_or(m0, |s| s.schedule.initial_mass_kg()),
            staging,
            control_period_s: self.simulation.control_period_s,
            duration_s,
            docking: sim.docking(),
            geometry,
            integrator,
            record_every: self.simulation.record_every,
            actuation,
            stop_on_saturation: false,
            uncertainty,
        };
        sim.validate(&config)?;
        // A plasma the actuation does not use is checked all the same, so that a bad
        // table is never silently accepted.
        let plasma_set =
            self.actuator.limit != LimitKind::Allocated && self.plasma(&geometry)?.is_some();
        let warnings = warnings::warnings(self, authority.as_ref(), plasma_set);
        let built = Built {
            config,
            controller,
            limit,
            authority,
            warnings,
        };
        // What decides a failure later in the run, in closed form: an orbit that the
        // approach must open, a plasma in which a craft cannot float.
        self.escape_check(&built, &target_state)?;
        self.plasma_check(&built, &target_state)?;
        // What the run computes in its first control period (the controller's first two
        // steps with their allocations, the integration between), so that a scenario
        // that builds does not fail there.
        crate::sim::first_step(&built.config, &mut built.controller.clone())
            .map_err(|f| self.run_failure(&built, f, "the run would fail"))?;
        sim.check_records(&built.config)?;
        Ok(built)
    }

    /// `[environment.plasma]` with `[target.gun]` between the spheres of `geometry`.
    fn plasma(&self, geometry: &DockingGeometry) -> Result<Option<PlasmaPair>, ScenarioError> {
        Builder::new(&self.environment.plasma, "environment.plasma")
            .plasma(geometry, &self.target.gun)
    }

    /// The actuation: ideal, or for `actuator.limit = "allocated"` the `[allocation]`
    /// allocator over the thrusters of `[actuator.thrusters]`, in the plasma of
    /// `[environment.plasma]`.
    fn actuation(
        &self,
        actuator: &Builder<'_, ActuatorSpec>,
        geometry: &DockingGeometry,
    ) -> Result<Actuation, ScenarioError> {
        if self.actuator.limit != LimitKind::Allocated {
            return Ok(Actuation::Ideal);
        }
        let layout = actuator.thrusters().layout()?;
        let allocated = Builder::new(&self.allocation, "allocation").allocated(
            layout,
            geometry,
            || self.plasma(geometry),
            &self.target,
        )?;
        Ok(Actuation::Allocated(allocated))
    }
}
