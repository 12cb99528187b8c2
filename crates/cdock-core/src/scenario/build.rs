//! From a [`Scenario`] to the runtime objects: [`SimConfig`] and an [`AnyController`].
//!
//! Every value goes through the core's validating constructors; their typed errors are
//! mapped to the key that holds the value ([`ScenarioError::out_of_range`]). The build
//! also runs the pre-flight check of MODEL.md section 9: the closed-form demand at
//! `t = 0` against the actuator authority.

use core::f64::consts::PI;

use nalgebra::{Vector3, Vector6};

use super::spec::{
    ActuatorSpec, AllocationSpec, AllocatorChoice, ApproachKind, ControllerKind, CoulombChoice,
    CraftPerturbationsSpec, DEFAULT_STAGE_INTERVAL_S, DirectionKind, LYAPUNOV_DEFAULT_DURATION_S,
    LYAPUNOV_DEFAULT_TIME_CONSTANT_S, LimitKind, Scenario, TargetReaction,
};
use super::{ErrorKind, ScenarioError};
use crate::allocation::{AllocationError, AllocatorConfig, ThrusterLayout};
use crate::charging::{ChargingError, PlasmaPair, PlasmaPlan, RootSettings};
use crate::check::Num;
use crate::control::{
    ActuatorLimit, AnyController, Approach, ControlError, Controller, DockingGeometry, Lyapunov,
    LyapunovParams, PhiParams, Ptsmc, Reference,
};
use crate::coulomb::{CoulombInteraction, CoulombModel, SpherePair};
use crate::orbit::frames::{RelativeState, chaser_from_lvlh};
use crate::orbit::{ClassicalElements, Mee, OrbitError};
use crate::perturbation::{
    Atmosphere, AtmosphereKind, AtmosphereLayer, BoundedDisturbance, DisturbanceParams,
    ExponentialDrag, J2Gravity, PerturbationError, PerturbationSet, SolarRadiationPressure,
};
use crate::sim::{
    Actuation, Allocated, AllocatorKind, DockingTolerance, SimConfig, SimError, Staging,
};
use crate::staging::{SeparationDirection, StageSchedule, interval_from_mission_duration};
use crate::thruster::{Electrospray, Polarity, ThrusterError};
use crate::uncertainty::Uncertainty;

/// The closed-form demand at `t = 0` against the actuator authority (MODEL.md section 9).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuthorityCheck {
    /// `gamma + (L/(tau T2)) |Phi_2(z0)|` for the initial scaled error, m/s^2 (the drift
    /// compensation, zero at rest on V-bar, is not included).
    pub initial_demand_mps2: f64,
    /// Smallest per-axis authority at the initial mass, m/s^2 (`None`: no limit).
    pub authority_mps2: Option<f64>,
    /// Whether the demand exceeds the authority (the run will saturate at the start).
    pub exceeded: bool,
}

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
    pub warnings: Vec<String>,
}

impl TryFrom<&Scenario> for Built {
    type Error = ScenarioError;

    /// The same as [`Scenario::build`].
    fn try_from(s: &Scenario) -> Result<Self, ScenarioError> {
        s.build()
    }
}

fn oor(path: &str) -> impl Fn(crate::Error) -> ScenarioError + '_ {
    move |e| ScenarioError::out_of_range(path, e)
}

fn missing(path: &str, why: &str) -> ScenarioError {
    ScenarioError::new(ErrorKind::MissingKey, path, format!("missing: {why}"))
}

fn conflict(path: &str, why: &str) -> ScenarioError {
    ScenarioError::new(ErrorKind::Conflict, path, why.to_owned())
}

fn oor_alloc(path: &str) -> impl Fn(AllocationError) -> ScenarioError + '_ {
    move |e| ScenarioError::out_of_range(path, e)
}

/// A thruster error at `[actuator.thrusters]`: each key was checked against its range, so
/// what is left is a direction of the layout that is not a unit vector.
fn thruster_error(e: ThrusterError) -> ScenarioError {
    let key = match &e {
        ThrusterError::DirectionNotUnit { .. } => "actuator.thrusters.directions_body",
        _ => "actuator.thrusters",
    };
    ScenarioError::out_of_range(key, e)
}

fn deg(x: f64) -> f64 {
    x * PI / 180.0
}

impl Scenario {
    /// Validates the scenario and builds the runtime objects.
    ///
    /// # Errors
    /// [`ScenarioError`] naming the key (no location: see [`Scenario::from_toml_str`]).
    pub fn build(&self) -> Result<Built, ScenarioError> {
        if let Some(name) = &self.name {
            crate::check::names::check_scenario_name(name)
                .map_err(|e| ScenarioError::new(ErrorKind::OutOfRange, "name", e.to_string()))?;
        }
        // Every key against its documented range, named by its path.
        if let Some((path, e)) = crate::param::Table::first_invalid(self, "") {
            return Err(ScenarioError::out_of_range(path, e));
        }
        let mu = self.orbit.mu_m3_s2;
        let target = self.target_mee()?;

        // Chaser initial state, from its offset in target LVLH.
        // Finite: checked with every key above.
        let offset = Vector3::from(self.chaser.offset_lvlh_m);
        let velocity = Vector3::from(self.chaser.velocity_lvlh_mps);
        let rel = RelativeState {
            position_m: offset,
            velocity_mps: velocity,
        };
        let target_state = target
            .to_cartesian(mu)
            .map_err(|e| oor("orbit")(e.into()))?;
        let chaser = chaser_from_lvlh(&target_state, &rel)
            .and_then(|s| Mee::from_cartesian(&s, mu))
            .map_err(|e| self.chaser_state_error(e, target_state.r_m.norm()))?;

        let reference = self.reference(offset)?;
        let geometry = *reference.geometry();
        let contact = geometry.contact_distance_m();
        if offset.norm() <= contact {
            return Err(ScenarioError::out_of_range(
                "chaser.offset_lvlh_m",
                SimError::BadSetting {
                    name: "initial centre distance",
                    value: offset.norm(),
                    unit: "m",
                    range: "> R_t + R_c (spheres may not intersect)",
                },
            ));
        }

        let m0 = self.chaser.mass_kg;
        let staging = self.staging(m0)?;
        let limit = self.limit()?;
        let (controller, authority, mut warnings) =
            self.controller(mu, &reference, offset, limit, m0)?;

        let target_perturbations = craft_perturbations(
            &self.perturbations.target,
            "perturbations.target",
            mu,
            self.target.mass_kg,
            "target.mass_kg",
            geometry.radius_target_m(),
        )?;
        let chaser_perturbations = craft_perturbations(
            &self.perturbations.chaser,
            "perturbations.chaser",
            mu,
            m0,
            "chaser.mass_kg",
            geometry.radius_chaser_m(),
        )?;

        let sim = &self.simulation;
        let duration_s = match (sim.duration_s, controller.guarantee_time_s()) {
            (Some(d), _) => d,
            (None, Some(t)) => t,
            (None, None) => LYAPUNOV_DEFAULT_DURATION_S,
        };
        let config = SimConfig {
            mu_m3_s2: mu,
            target,
            chaser,
            target_perturbations,
            chaser_perturbations,
            chaser_mass_kg: staging.map_or(m0, |s| s.schedule.initial_mass_kg()),
            staging,
            control_period_s: sim.control_period_s,
            duration_s,
            docking: DockingTolerance {
                position_m: sim.position_tolerance_m,
                velocity_mps: sim.velocity_tolerance_mps,
            },
            geometry,
            // Each key was checked against its range; what is left crosses keys: `h_min <= h_max`.
            integrator: sim
                .integrator
                .adaptive()
                .map_err(|e| ScenarioError::out_of_range("simulation.integrator.h_max_s", e))?,
            record_every: sim.record_every,
            actuation: self.actuation(&geometry)?,
            stop_on_saturation: false,
            uncertainty: self.uncertainty(duration_s, sim.control_period_s)?,
        };
        // Each key was checked against its range and the rest is built consistently, so a
        // failure here is the scenario as a whole.
        config
            .validate()
            .map_err(|e| ScenarioError::out_of_range("simulation", e))?;
        if self.actuator.limit != LimitKind::Allocated
            && self.target.reaction == TargetReaction::Free
        {
            warnings.push(
                "target.reaction = \"free\" but actuator.limit is not \"allocated\": there is no Coulomb force, the target keeps its natural orbit".to_owned(),
            );
        }
        if self.actuator.limit != LimitKind::Allocated {
            // Checked all the same, so that a bad table is never silently accepted.
            if self.plasma(&geometry)?.is_some() {
                warnings.push(
                    "the [environment.plasma] table sets a plasma but actuator.limit is not \"allocated\": no potentials are commanded, it is not used"
                        .to_owned(),
                );
            }
        }
        if self.actuator.limit != LimitKind::Allocated
            && self.allocation != AllocationSpec::default()
        {
            warnings.push(
                "the [allocation] table is set but actuator.limit is not \"allocated\": it is not used"
                    .to_owned(),
            );
        }
        if let Some(check) = authority {
            if check.exceeded {
                warnings.push(format!(
                    "the closed-form demand at t = 0, {:.3e} m/s^2, exceeds the actuator authority {:.3e} m/s^2 (smallest axis at m_0): the run will saturate, the T1 + T2 guarantee is void and the run may diverge; lengthen controller.ptsmc.t1_s / t2_s or raise the authority",
                    check.initial_demand_mps2,
                    check.authority_mps2.unwrap_or(f64::INFINITY)
                ));
            }
        }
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
        // The records (rows of timeseries.csv) that the run length, the period and the
        // decimation make: at most sim::MAX_RECORDS.
        let c = &built.config;
        crate::sim::check_records(c.duration_s, c.control_period_s, c.record_every)
            .map_err(|e| ScenarioError::out_of_range("simulation.record_every", e))?;
        Ok(built)
    }

    /// The PTSMC's approach must not open the chaser's orbit: it brings the chaser the
    /// distance `d` to the docking point (less the docking tolerance) within `T1 + T2`
    /// when it does not saturate (the pre-flight authority check), so at some instant the
    /// relative speed is at least `d / (T1 + T2)`; the chaser's ECI speed is then at
    /// least that less the target's speed `v_t` and the frame's rotation `|omega| |rho|`,
    /// and if that is above the escape speed `sqrt(2 mu / (r_t - |rho|))` the orbit opens
    /// (the run fails with `e >= 1`).
    fn escape_check(
        &self,
        built: &Built,
        target: &crate::orbit::CartesianState,
    ) -> Result<(), ScenarioError> {
        let (Some(t_h), Some(check)) = (built.guarantee_time_s(), built.authority) else {
            return Ok(());
        };
        if check.exceeded {
            return Ok(());
        }
        let c = &built.config;
        let mu = c.mu_m3_s2;
        let offset = Vector3::from(self.chaser.offset_lvlh_m);
        let rho = offset.norm();
        let d = (offset - c.geometry.docking_point_m()).norm() - c.docking.position_m;
        let r_t = target.r_m.norm();
        let v_t = target.v_mps.norm();
        let omega = target.r_m.cross(&target.v_mps).norm() / (r_t * r_t);
        let need = d / t_h;
        let v_esc = crate::math::sqrt(2.0 * mu / (r_t - rho));
        if need > v_t + omega * rho + v_esc {
            let f = |x: f64| Num(x).to_string();
            let key = match (&self.orbit.mee, &self.orbit.classical) {
                _ if self.orbit.mu_m3_s2 != crate::constants::MU_EARTH_M3_S2 => "orbit.mu_m3_s2",
                (Some(_), _) => "orbit.mee.p_m",
                (None, Some(_)) => "orbit.classical.a_m",
                (None, None) => "orbit.mu_m3_s2",
            };
            return Err(ScenarioError::new(
                ErrorKind::OutOfRange,
                key,
                format!(
                    "the approach would open the chaser's orbit: it must cover {} m to the docking point within T1 + T2 = {} s, at {} m/s on average, while the target moves at {} m/s and the escape speed is {} m/s (mu = {} m^3/s^2 at r = {} m): the chaser's orbit would turn hyperbolic (e >= 1) during the run",
                    f(d),
                    f(t_h),
                    f(need),
                    f(v_t),
                    f(v_esc),
                    f(mu),
                    f(r_t)
                ),
            ));
        }
        Ok(())
    }

    /// The plasma's conditions for any floating potential
    /// ([`crate::charging::PlasmaPair::preflight`]), with both craft where they start and
    /// what the allocation may command; a refusal names the plasma key behind it.
    fn plasma_check(
        &self,
        built: &Built,
        target: &crate::orbit::CartesianState,
    ) -> Result<(), ScenarioError> {
        let Actuation::Allocated(a) = &built.config.actuation else {
            return Ok(());
        };
        let Some(pair) = &a.plasma else {
            return Ok(());
        };
        let mu = built.config.mu_m3_s2;
        let chaser = built
            .config
            .chaser
            .to_cartesian(mu)
            .map_err(|e| oor("orbit")(e.into()))?;
        let place = |s: &crate::orbit::CartesianState| crate::charging::CraftPlace {
            r_eci_m: s.r_m,
            speed_m_s: s.v_mps.norm(),
        };
        // The charge balance's residual is a sum of roundings of the emitters' currents:
        // half an ulp of the largest one they may carry is its typical size (along the
        // hybrid docking in the GEO plasmas the residual's median is 1.4e-20 to 2.7e-20
        // A, half an ulp of 0.5 mA is 5.6e-20 A; its largest, 1.4e-18 A).
        let largest_a = a
            .config
            .thrusters
            .as_slice()
            .iter()
            .map(|t| t.current_max_a())
            .fold(0.0_f64, f64::max);
        let commands = crate::charging::PlasmaCommands {
            chaser_limit_v: a.config.chaser_voltage_limit_v(),
            target_limit_v: a.config.target_voltage_max_v,
            environment_current_a: a.environment_current_a,
            charge_rounding_a: 0.5 * f64::EPSILON * largest_a,
        };
        pair.preflight(&place(&chaser), &place(target), &commands)
            .map_err(|e| {
                let (craft, component) = match &e {
                    ChargingError::NonFiniteCurrent {
                        craft, component, ..
                    } => (Some(*craft), Some(*component)),
                    ChargingError::CannotFloat(c) => (Some(c.craft), None),
                    _ => (None, None),
                };
                let blame = self.plasma_blame(built, craft, component, Some(&e));
                let mut err = ScenarioError::out_of_range(blame.key, e);
                err.message = match blame.note {
                    Some(note) => {
                        format!("no run can go on in this plasma: {} ({note})", err.message)
                    }
                    None => format!("no run can go on in this plasma: {}", err.message),
                };
                err
            })
    }

    /// The chaser's initial orbit is not closed: an orbit too small for the offset (the
    /// orbit's key is blamed), else the initial velocity or offset.
    fn chaser_state_error(&self, e: OrbitError, target_radius_m: f64) -> ScenarioError {
        let offset_m = Vector3::from(self.chaser.offset_lvlh_m).norm();
        if 2.0 * offset_m < target_radius_m {
            let key = if self.chaser.velocity_lvlh_mps == [0.0; 3] {
                "chaser.offset_lvlh_m"
            } else {
                "chaser.velocity_lvlh_mps"
            };
            return oor(key)(e.into());
        }
        let key = if self.orbit.mee.is_some() {
            "orbit.mee.p_m"
        } else {
            "orbit.classical.a_m"
        };
        let mut err = oor(key)(e.into());
        err.message = format!(
            "the target's orbit radius at the start, {} m, is not large against the chaser's offset, |chaser.offset_lvlh_m| = {} m, so the chaser's orbit is not closed ({})",
            Num(target_radius_m),
            Num(offset_m),
            err.message
        );
        err
    }

    /// The key behind an exp() overflow of a PTSMC `Phi` at the start, for the scaled
    /// initial error `xi0`: `Phi_1` acts on the position error over `L` (1 unless `L` is
    /// given), `Phi_2` on `z = tau sigma` (`tau = m1 q1 T1 / e` unless given).
    pub(crate) fn phi_overflow_key(&self, xi0: f64) -> &'static str {
        let s = &self.controller.ptsmc;
        let phi1 = crate::math::powf(xi0, s.m1 * s.q1) > crate::control::phi::MAX_EXPONENT;
        match (s.length_scale_m, s.time_scale_s) {
            (Some(_), _) if phi1 => "controller.ptsmc.length_scale_m",
            (_, Some(_)) => "controller.ptsmc.time_scale_s",
            (Some(_), None) => "controller.ptsmc.length_scale_m",
            (None, None) => "controller.ptsmc.t1_s",
        }
    }

    /// The default length scale, the initial distance to the docking point `dock` (m,
    /// target LVLH), overflows: the key of the largest of the lengths it is derived from
    /// (the chaser's offset, or the radii and margin that place the docking point).
    fn infinite_length_scale(&self, dock: Vector3<f64>) -> ScenarioError {
        let g = &self.geometry;
        let offset_m = Vector3::from(self.chaser.offset_lvlh_m).norm();
        let lengths = [
            ("chaser.offset_lvlh_m", offset_m),
            ("geometry.margin_m", g.margin_m),
            ("geometry.radius_target_m", g.radius_target_m),
            ("geometry.radius_chaser_m", g.radius_chaser_m),
        ];
        let f = |x: f64| Num(x).to_string();
        let (key, value) = lengths
            .iter()
            .fold(lengths[0], |best, &l| if l.1 > best.1 { l } else { best });
        ScenarioError::new(
            ErrorKind::OutOfRange,
            key,
            format!(
                "the default controller.ptsmc.length_scale_m, the initial distance to the docking point [{}, {}, {}] m, would be inf m (derived from {key} = {} m): it must be finite; give smaller lengths or controller.ptsmc.length_scale_m",
                f(dock.x),
                f(dock.y),
                f(dock.z),
                f(value)
            ),
        )
    }

    fn target_mee(&self) -> Result<Mee, ScenarioError> {
        match (&self.orbit.classical, &self.orbit.mee) {
            (Some(_), Some(_)) => Err(conflict(
                "orbit.mee",
                "give either [orbit.classical] or [orbit.mee], not both",
            )),
            (classical, None) => {
                let c = classical.unwrap_or_default();
                let p = "orbit.classical";
                let key = |e: &OrbitError| match e {
                    OrbitError::NonPositiveSemiMajorAxis { .. } => "a_m",
                    OrbitError::NotClosed { .. } => "e",
                    OrbitError::InclinationOutOfRange { .. } => "inclination_deg",
                    _ => "a_m",
                };
                ClassicalElements::try_new(
                    c.a_m,
                    c.e,
                    deg(c.inclination_deg),
                    deg(c.raan_deg),
                    deg(c.argp_deg),
                    deg(c.true_anomaly_deg),
                )
                .and_then(|coe| Mee::from_classical(&coe))
                .map_err(|e| ScenarioError::out_of_range(format!("{p}.{}", key(&e)), e))
            }
            (None, Some(m)) => {
                let key = |e: &OrbitError| match e {
                    OrbitError::NonPositiveSemiLatusRectum { .. } => "p_m",
                    OrbitError::NotClosed { .. } => {
                        if m.f.abs() >= m.g.abs() {
                            "f"
                        } else {
                            "g"
                        }
                    }
                    _ => "p_m",
                };
                Mee::try_new(m.p_m, m.f, m.g, m.h, m.k, deg(m.l_deg))
                    .map_err(|e| ScenarioError::out_of_range(format!("orbit.mee.{}", key(&e)), e))
            }
        }
    }

    fn reference(&self, offset: Vector3<f64>) -> Result<Reference, ScenarioError> {
        let g = &self.geometry;
        let axis = Vector3::from(g.docking_axis_lvlh);
        // Each key was checked against its range: what is left is a zero docking axis.
        let geometry =
            DockingGeometry::try_new(g.radius_target_m, g.radius_chaser_m, g.margin_m, axis)
                .map_err(|e| {
                    ScenarioError::out_of_range("geometry.docking_axis_lvlh", ControlError::from(e))
                })?;
        let approach = match g.approach {
            ApproachKind::Hold => Approach::Hold,
            ApproachKind::Glide => Approach::Glide {
                start_lvlh_m: g.glide_start_lvlh_m.map_or(offset, Vector3::from),
                duration_s: g.glide_duration_s.ok_or_else(|| {
                    missing(
                        "geometry.glide_duration_s",
                        "required when geometry.approach = \"glide\"",
                    )
                })?,
            },
        };
        // Both glide keys were checked against their ranges (finite start, duration > 0).
        Reference::try_new(geometry, approach)
            .map_err(|e| ScenarioError::out_of_range("geometry", ControlError::from(e)))
    }

    fn staging(&self, m0: f64) -> Result<Option<Staging>, ScenarioError> {
        let s = &self.staging;
        if s.separations == 0 {
            return Ok(None);
        }
        let interval = match (s.interval_s, s.mission_duration_s) {
            (Some(_), Some(_)) => {
                return Err(conflict(
                    "staging.mission_duration_s",
                    "give either staging.interval_s or staging.mission_duration_s, not both",
                ));
            }
            (Some(t), None) => t,
            (None, Some(d)) => interval_from_mission_duration(d, s.separations)
                .map_err(|e| oor("staging.mission_duration_s")(e.into()))?,
            (None, None) => DEFAULT_STAGE_INTERVAL_S,
        };
        // Each key was checked against its range (masses, interval and budget positive and
        // finite); what is left crosses keys: the mass after the drops, then the budget.
        let mut schedule = StageSchedule::try_new(m0, s.stage_mass_kg, interval, s.separations)
            .map_err(|e| ScenarioError::out_of_range("staging.stage_mass_kg", e))?;
        if let Some(budget) = s.propellant_budget_kg {
            schedule = schedule
                .with_propellant_budget(budget)
                .map_err(|e| ScenarioError::out_of_range("staging.propellant_budget_kg", e))?;
        }
        let direction = match s.direction {
            DirectionKind::AwayFromTarget => SeparationDirection::AwayFromTarget,
            DirectionKind::Fixed => {
                let d = s.direction_rtn.ok_or_else(|| {
                    missing(
                        "staging.direction_rtn",
                        "required when staging.direction = \"fixed\"",
                    )
                })?;
                SeparationDirection::fixed(Vector3::from(d))
                    .map_err(|e| oor("staging.direction_rtn")(e.into()))?
            }
        };
        Ok(Some(Staging {
            schedule,
            v_sep_mps: s.v_sep_mps,
            direction,
        }))
    }

    fn limit(&self) -> Result<Option<ActuatorLimit>, ScenarioError> {
        let ActuatorSpec {
            limit,
            force_max_n,
            thrusters: t,
        } = &self.actuator;
        match limit {
            LimitKind::None => Ok(None),
            LimitKind::Force => {
                let f = force_max_n.ok_or_else(|| {
                    missing(
                        "actuator.force_max_n",
                        "required when actuator.limit = \"force\"",
                    )
                })?;
                ActuatorLimit::try_new(Vector3::from(f))
                    .map(Some)
                    .map_err(|e| oor("actuator.force_max_n")(e.into()))
            }
            LimitKind::Allocated => Ok(None),
            LimitKind::Thrusters => {
                let err = thruster_error;
                let [thruster, ..] =
                    Electrospray::six_axis(t.current_max_a, t.v_th_v, t.q_over_m_c_per_kg)
                        .map_err(err)?;
                // The boosted polarity: the craft's potential speeds its ions up.
                let mut thrust_n = 0.0_f64;
                for polarity in [Polarity::Positive, Polarity::Negative] {
                    let out = thruster
                        .output(polarity, t.current_max_a, t.chaser_voltage_v)
                        .map_err(err)?;
                    thrust_n = thrust_n.max(out.thrust_n);
                }
                ActuatorLimit::try_new(Vector3::repeat(thrust_n))
                    .map(Some)
                    .map_err(|e| oor("actuator.thrusters")(e.into()))
            }
        }
    }

    /// `[environment.plasma]`: the keys across each other (each was checked against its
    /// range), then both craft's surfaces with their sphere radii, and the target's guns
    /// (`[target.gun]`) that hold its commanded potential; `None` for `preset = "none"`.
    /// The error models of `[uncertainty]`, if the table is given (every key was checked
    /// against its range): the delay must end within the run (`duration_s`, s, in control
    /// periods of `period_s`, s), and the sensing and current errors need potentials and
    /// currents (`actuator.limit = "allocated"`).
    fn uncertainty(
        &self,
        duration_s: f64,
        period_s: f64,
    ) -> Result<Option<Uncertainty>, ScenarioError> {
        let Some(spec) = &self.uncertainty else {
            return Ok(None);
        };
        let u = Uncertainty::try_new(spec)
            .map_err(|e| ScenarioError::out_of_range("uncertainty", e))?;
        let k = u.actuators.delay_steps;
        if f64::from(k) * period_s >= duration_s {
            return Err(ScenarioError::new(
                ErrorKind::OutOfRange,
                "uncertainty.actuators.delay_steps",
                format!(
                    "a delay of {k} control steps of {} s is {} s, which is not shorter than the run ({} s): no command would ever act",
                    Num(period_s),
                    Num(f64::from(k) * period_s),
                    Num(duration_s)
                ),
            ));
        }
        if self.actuator.limit != LimitKind::Allocated {
            let s = &u.sensing;
            let a = &u.actuators;
            let needs_allocation = [
                ("sensing.target_scale", s.target_scale),
                ("sensing.target_bias_v", s.target_bias_v),
                ("sensing.target_noise_v", s.target_noise_v),
                ("sensing.chaser_scale", s.chaser_scale),
                ("sensing.chaser_bias_v", s.chaser_bias_v),
                ("sensing.chaser_noise_v", s.chaser_noise_v),
                ("actuators.emitter_scale", a.emitter_scale),
                ("actuators.gun_scale", a.gun_scale),
                ("actuators.current_noise", a.current_noise),
                ("actuators.misalignment_rad", a.misalignment_rad),
            ];
            if let Some((key, _)) = needs_allocation.iter().find(|(_, v)| *v != 0.0) {
                return Err(ScenarioError::new(
                    ErrorKind::Conflict,
                    format!("uncertainty.{key}"),
                    "potential-sensing and current errors need potentials and currents: set actuator.limit = \"allocated\" (navigation errors and the delay work with any actuator)",
                ));
            }
        }
        Ok(Some(u))
    }

    fn plasma(&self, geometry: &DockingGeometry) -> Result<Option<PlasmaPair>, ScenarioError> {
        let table = "environment.plasma";
        let error = |e: ChargingError| match e {
            ChargingError::BadParameter { name, .. } => {
                ScenarioError::out_of_range(format!("{table}.{name}"), e)
            }
            ChargingError::OverrideWithoutPreset { key } => {
                ScenarioError::new(ErrorKind::Conflict, format!("{table}.{key}"), e.to_string())
            }
            other => ScenarioError::out_of_range(table, other),
        };
        let p = &self.environment.plasma;
        let Some(environment) = p.resolve().map_err(error)? else {
            return Ok(None);
        };
        let pair = PlasmaPair::try_new(
            environment,
            p.chaser,
            p.target,
            geometry.radius_chaser_m(),
            geometry.radius_target_m(),
            RootSettings::default(),
        )
        .map_err(error)?;
        let target_guns = self
            .target
            .gun
            .guns()
            .map_err(|e| ScenarioError::out_of_range("target.gun", e))?;
        Ok(Some(pair.with_target_guns(target_guns)))
    }

    /// The actuation: ideal, or the `[allocation]` allocator over the thrusters of
    /// `[actuator.thrusters]` for `actuator.limit = "allocated"`.
    fn actuation(&self, geometry: &DockingGeometry) -> Result<Actuation, ScenarioError> {
        if self.actuator.limit != LimitKind::Allocated {
            return Ok(Actuation::Ideal);
        }
        let a = &self.allocation;
        let t = &self.actuator.thrusters;
        let directions: Vec<Vector3<f64>> = match &t.directions_body {
            Some(d) => d.iter().map(|v| Vector3::from(*v)).collect(),
            None => Electrospray::six_axis(t.current_max_a, t.v_th_v, t.q_over_m_c_per_kg)
                .map_err(thruster_error)?
                .iter()
                .map(Electrospray::direction_body)
                .collect(),
        };
        let currents = match &t.currents_max_a {
            None => vec![t.current_max_a; directions.len()],
            Some(c) if c.len() == directions.len() => c.clone(),
            Some(c) => {
                return Err(conflict(
                    "actuator.thrusters.currents_max_a",
                    &format!(
                        "{} currents for {} emitters: give one per entry of directions_body (six-axis layout without it)",
                        c.len(),
                        directions.len()
                    ),
                ));
            }
        };
        let thrusters = directions
            .iter()
            .zip(&currents)
            .map(|(d, i_max)| Electrospray::try_new(*d, *i_max, t.v_th_v, t.q_over_m_c_per_kg))
            .collect::<Result<Vec<_>, _>>()
            .map_err(thruster_error)?;
        let layout = ThrusterLayout::try_new(&thrusters)
            .map_err(oor_alloc("actuator.thrusters.directions_body"))?;

        let spheres = SpherePair::try_new(geometry.radius_target_m(), geometry.radius_chaser_m())
            .map_err(|e| oor("geometry")(e.into()))?;
        let model = |choice: CoulombChoice, debye_length_m: f64, path: &str| {
            let m = match choice {
                CoulombChoice::Point => CoulombModel::PointCharge,
                CoulombChoice::Debye => CoulombModel::DebyeShielded { debye_length_m },
                CoulombChoice::TwoSphere => CoulombModel::TwoSphere,
            };
            CoulombInteraction::try_new(spheres, m).map_err(|e| oor(path)(e.into()))
        };
        let plan = model(
            a.coulomb_model,
            a.debye_length_m,
            "allocation.debye_length_m",
        )?;
        let truth = model(
            a.truth_coulomb_model.unwrap_or(a.coulomb_model),
            a.truth_debye_length_m.unwrap_or(a.debye_length_m),
            if a.truth_debye_length_m.is_some() {
                "allocation.truth_debye_length_m"
            } else {
                "allocation.debye_length_m"
            },
        )?;

        let mut config =
            AllocatorConfig::new(layout, plan, a.chaser_voltage_max_v, a.target_voltage_max_v);
        // Both keys were checked against their ranges.
        config.gun = a
            .gun
            .gun()
            .map_err(|e| ScenarioError::out_of_range("allocation.gun", e))?;
        config.objective = a.objective;
        config.gun_weight = a.gun_weight;
        config.search = a.search;
        let kind = match a.allocator {
            AllocatorChoice::ActiveSet => AllocatorKind::ActiveSet,
            #[cfg(feature = "clarabel")]
            AllocatorChoice::Clarabel => AllocatorKind::Clarabel,
            #[cfg(not(feature = "clarabel"))]
            AllocatorChoice::Clarabel => {
                return Err(conflict(
                    "allocation.allocator",
                    "allocator = \"clarabel\" needs cdock-core built with its `clarabel` feature (the cdock command and the Python package have it)",
                ));
            }
            AllocatorChoice::Simplified => AllocatorKind::Simplified,
        };
        let plasma = self.plasma(geometry)?;
        if a.environment_current_a != 0.0
            && plasma.is_some_and(|p| p.environment.plan() == PlasmaPlan::Truth)
        {
            return Err(conflict(
                "allocation.environment_current_a",
                "is the constant plan's I_env: with environment.plasma.plan = \"truth\" the allocation takes the plasma's current on the chaser at the planned V_c instead (remove the key)",
            ));
        }
        let allocated = Allocated {
            kind,
            config,
            truth_coulomb: truth,
            final_distance_m: a.final_distance_m,
            safe_potential_difference_v: a.safe_potential_difference_v,
            final_potentials: a.final_potentials,
            arcing_limit_v: a.arcing_limit_v,
            environment_current_a: a.environment_current_a,
            plasma,
            target_reaction_mass_kg: (self.target.reaction == TargetReaction::Free)
                .then_some(self.target.mass_kg),
        };
        allocated.validate().map_err(|e| {
            // Parameters are named by their key (the search's live in their sub-table).
            let path = match &e {
                AllocationError::BadParameter { name, .. } => match *name {
                    "grid_points" | "tolerance_v" => format!("allocation.search.{name}"),
                    name => format!("allocation.{name}"),
                },
                AllocationError::NotSixAxis { .. } => "allocation.allocator".to_owned(),
                AllocationError::ThrusterCount { .. } | AllocationError::OneSidedLayout { .. } => {
                    "actuator.thrusters.directions_body".to_owned()
                }
                AllocationError::EnvironmentCurrentOutOfReach { .. } => {
                    "allocation.environment_current_a".to_owned()
                }
                _ => "allocation".to_owned(),
            };
            ScenarioError::out_of_range(path, e)
        })?;
        Ok(Actuation::Allocated(allocated))
    }

    fn controller(
        &self,
        orbit_mu: f64,
        reference: &Reference,
        offset: Vector3<f64>,
        limit: Option<ActuatorLimit>,
        m0: f64,
    ) -> Result<(AnyController, Option<AuthorityCheck>, Vec<String>), ScenarioError> {
        let mut warnings = Vec::new();
        match self.controller.kind {
            ControllerKind::Ptsmc => {
                let s = &self.controller.ptsmc;
                let p = "controller.ptsmc";
                // m, q and the radius were checked against their ranges: what is left
                // crosses keys, q <= 1/m.
                let phi = |m: f64, q: f64, qk: &str| {
                    PhiParams::try_new(m, q, s.phi_radius).map_err(|e| {
                        ScenarioError::out_of_range(format!("{p}.{qk}"), ControlError::from(e))
                    })
                };
                let phi1 = phi(s.m1, s.q1, "q1")?;
                phi(s.m2, s.q2, "q2")?;
                let rho_r0 = reference.at(0.0).position_m;
                let initial_error_m = (offset - rho_r0).norm();
                let dock = reference.geometry().docking_point_m();
                let distance_m = (offset - dock).norm();
                if s.length_scale_m.is_none() && distance_m.is_infinite() {
                    return Err(self.infinite_length_scale(dock));
                }
                if s.length_scale_m.is_none() && !(distance_m > 0.0) {
                    return Err(ScenarioError::new(
                        ErrorKind::OutOfRange,
                        "chaser.offset_lvlh_m",
                        format!(
                            "the chaser starts at the docking point [{}, {}, {}] m: the default length scale controller.ptsmc.length_scale_m (the initial distance to the docking point) would be 0; start the chaser elsewhere or give length_scale_m",
                            Num(dock.x),
                            Num(dock.y),
                            Num(dock.z)
                        ),
                    ));
                }
                let params = s.params(distance_m, orbit_mu);
                let ctrl = Ptsmc::try_new(params, *reference, limit).map_err(|e| {
                    let key = match e {
                        // tau computed from T1 when not given.
                        ControlError::BadParameter {
                            name: "time_scale_s",
                            ..
                        } if s.time_scale_s.is_none() => "t1_s",
                        ControlError::BadParameter { name, .. } => name,
                        _ => "",
                    };
                    let path = if key.is_empty() {
                        p.to_owned()
                    } else {
                        format!("{p}.{key}")
                    };
                    ScenarioError::out_of_range(path, e)
                })?;
                if phi1.mq() > 0.5 + 1e-12 {
                    warnings.push(format!(
                        "controller.ptsmc: m1 q1 = {} > 1/2: the control is unbounded at the settling instant (MODEL.md section 8)",
                        Num(phi1.mq())
                    ));
                }
                let xi0 = initial_error_m / params.length_scale_m;
                let a0 = ctrl.initial_demand_mps2(xi0).map_err(|e| {
                    let mut err = ScenarioError::out_of_range(self.phi_overflow_key(xi0), e);
                    err.message = format!(
                        "the demand at t = 0 overflows exp() in Phi at these gains ({}); check t1_s, t2_s, length_scale_m and time_scale_s",
                        err.message
                    );
                    err
                })?;
                let authority = limit.map(|l| l.force_max_n().min() / m0);
                let check = AuthorityCheck {
                    initial_demand_mps2: a0,
                    authority_mps2: authority,
                    exceeded: authority.is_some_and(|a| a0 > a),
                };
                Ok((AnyController::Ptsmc(ctrl), Some(check), warnings))
            }
            ControllerKind::Lyapunov => {
                let s = &self.controller.lyapunov;
                let p = "controller.lyapunov";
                let (gains, key) = match (s.time_constant_s, s.gains_per_s) {
                    (Some(_), Some(_)) => {
                        return Err(conflict(
                            "controller.lyapunov.gains_per_s",
                            "give either time_constant_s or gains_per_s, not both",
                        ));
                    }
                    (None, Some(g)) => (Vector6::from(g), "gains_per_s"),
                    // Checked against its range (> 0), or the positive default.
                    (t, None) => (
                        Vector6::repeat(1.0 / t.unwrap_or(LYAPUNOV_DEFAULT_TIME_CONSTANT_S)),
                        "time_constant_s",
                    ),
                };
                let params = LyapunovParams {
                    gain_inv_s: gains,
                    mu_m3_s2: s.mu_m3_s2.unwrap_or(orbit_mu),
                };
                // The gains and mu were checked against their ranges (> 0).
                let ctrl = Lyapunov::try_new(params, *reference, limit)
                    .map_err(|e| ScenarioError::out_of_range(format!("{p}.{key}"), e))?;
                Ok((AnyController::Lyapunov(ctrl), None, warnings))
            }
        }
    }
}

fn craft_perturbations(
    spec: &CraftPerturbationsSpec,
    prefix: &str,
    orbit_mu: f64,
    mass_kg: f64,
    mass_key: &str,
    radius_m: f64,
) -> Result<PerturbationSet, ScenarioError> {
    // `key` is relative to `prefix`, except the craft's mass, which lives elsewhere.
    let at = |key: &str, e: PerturbationError| {
        let path = if key == mass_key {
            key.to_owned()
        } else {
            format!("{prefix}.{key}")
        };
        ScenarioError::out_of_range(path, e)
    };
    let mut set = PerturbationSet::default();
    let j = &spec.j2;
    if j.enabled {
        let j2 = J2Gravity {
            mu_m3_s2: j.mu_m3_s2.unwrap_or(orbit_mu),
            j2: j.j2,
            r_eq_m: j.r_eq_m,
        };
        // Each key was checked against its range; what is left is the model's own check.
        j2.validate().map_err(|e| at("j2", e))?;
        set.j2 = Some(j2);
    }
    let area = |a: Option<f64>| a.unwrap_or(PI * radius_m * radius_m);
    let d = &spec.drag;
    if d.enabled {
        let atmosphere = match d.atmosphere {
            AtmosphereKind::Vallado => Atmosphere::ValladoTable,
            AtmosphereKind::SingleLayer => {
                let need = |v: Option<f64>, key: &str| {
                    v.ok_or_else(|| {
                        missing(
                            &format!("{prefix}.drag.{key}"),
                            "required when atmosphere = \"single_layer\"",
                        )
                    })
                };
                Atmosphere::SingleLayer(AtmosphereLayer {
                    base_altitude_m: need(d.layer_base_altitude_m, "layer_base_altitude_m")?,
                    density_kg_m3: need(d.layer_density_kg_m3, "layer_density_kg_m3")?,
                    scale_height_m: need(d.layer_scale_height_m, "layer_scale_height_m")?,
                })
            }
        };
        let drag = ExponentialDrag {
            drag_coefficient: d.drag_coefficient,
            area_m2: area(d.area_m2),
            mass_kg,
            atmosphere,
            earth_rate_rad_s: d.earth_rate_rad_s,
        };
        drag.validate().map_err(|e| at("drag", e))?;
        set.drag = Some(drag);
    }
    let s = &spec.srp;
    if s.enabled {
        let srp = SolarRadiationPressure {
            reflectivity: s.reflectivity,
            area_m2: area(s.area_m2),
            mass_kg,
            pressure_n_m2: s.pressure_n_m2,
            sun_direction_eci: Vector3::from(s.sun_direction_eci),
            cylindrical_shadow: s.cylindrical_shadow,
        };
        // The one check across keys: the Sun direction has unit norm.
        srp.validate().map_err(|e| at("srp.sun_direction_eci", e))?;
        set.srp = Some(srp);
    }
    let w = &spec.disturbance;
    if w.enabled {
        let params = DisturbanceParams {
            seed: w.seed,
            bound_m_s2: w.bound_mps2,
            f_min_hz: w.f_min_hz,
            f_max_hz: w.f_max_hz,
        };
        // The one check across keys: `f_min <= f_max`.
        let dist =
            BoundedDisturbance::try_new(&params).map_err(|e| at("disturbance.f_max_hz", e))?;
        set.disturbance = Some(dist);
    }
    Ok(set)
}
