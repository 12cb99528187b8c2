//! The demo scenario of docs/model.md section 12 as runtime types: a GEO docking from 50 m
//! behind the target on V-bar, PTSMC with `T1 = T2 = 10 h`, three stage separations.
//! Tests, benches, the scenario defaults, the Python package and the firmware start
//! from it.
//!
//! - [`demo`]: the base with the per-axis idealisation (`scenarios/per_axis.toml`, which
//!   sets `actuator.limit = "thrusters"`): the controller's command applied through the
//!   per-axis idealised authority of one boosted emitter ([`Actuation::Ideal`] clipped to
//!   [`Demo::limit`]).
//! - [`hybrid`]: the paper's system, the main job and every scenario key at its default
//!   (`scenarios/hybrid.toml`, the CLI's built-in run and Python's `run_demo`): the base
//!   with allocated actuation
//!   ([`demo_actuation`]`(`[`DEMO_VOLTAGE_MAX_V`]`)`: Coulomb force, electron gun and six
//!   bipolar electrosprays chosen by the allocator every control step, staging).
//!
//! Without the `alloc` feature only the on-board pieces are here (the target orbit, the
//! controller's parameters and reference, the allocator configuration and the potential
//! rules), which the bare-metal firmware builds its controller and allocator from;
//! [`demo`] (feature `alloc`) assembles the same pieces into a simulation.

use core::f64::consts::PI;

#[cfg(feature = "alloc")]
mod claims;
#[cfg(feature = "alloc")]
mod sample;
#[cfg(feature = "alloc")]
pub use claims::{CLAIM_VARIANTS, ClaimVariant, claim_row, claim_run};
#[cfg(feature = "alloc")]
pub use sample::{
    PLASMA_CURRENT_A, START_DISPERSION_M, START_DISPERSION_MPS, SampleInput, SampleKind,
    SampleLayout, allocation_sample, sample_configs,
};

use nalgebra::Vector3;

use crate::Error;
use crate::allocation::{AllocatorConfig, ThrusterLayout};
use crate::constants::MU_EARTH_M3_S2;
#[cfg(feature = "alloc")]
use crate::control::ActuatorLimit;
use crate::control::{Approach, ControlError, DockingGeometry, Ptsmc, PtsmcParams, Reference};
use crate::coulomb::{CoulombInteraction, CoulombModel, SpherePair};
use crate::onboard::{FinalPotentials, PotentialRules};
use crate::orbit::frames::{RelativeState, chaser_from_lvlh};
use crate::orbit::{ClassicalElements, Mee};
#[cfg(feature = "alloc")]
use crate::perturbation::{J2Gravity, PerturbationSet};
#[cfg(feature = "alloc")]
use crate::sim::{
    Actuation, Allocated, AllocatorKind, DockingTolerance, SimConfig, SimulationSettings, Staging,
};
#[cfg(feature = "alloc")]
use crate::staging::{SeparationDirection, StageSchedule};
#[cfg(feature = "alloc")]
use crate::thruster::Polarity;
use crate::thruster::{ChargeGun, Electrospray, GunKind};

/// Initial chaser offset from the target, m, target LVLH (50 m behind on V-bar).
pub const DEMO_OFFSET_LVLH_M: [f64; 3] = [0.0, -50.0, 0.0];
/// `T1 = T2` of the demo, s (10 h).
pub const DEMO_T_S: f64 = crate::control::ptsmc::DEFAULT_PREDEFINED_TIME_S;
/// Chaser sphere potential at which the demo's actuator authority is computed, V.
pub const DEMO_CHASER_VOLTAGE_V: f64 = 20_000.0;
/// Limit of both potentials in the hybrid demo, `V_c,max = V_t,max`, V.
pub const DEMO_VOLTAGE_MAX_V: f64 = 20_000.0;

#[cfg(feature = "alloc")]
/// The demo's pieces: the run settings, the controller's parameters and reference, and the
/// actuator authority.
#[derive(Debug, Clone, PartialEq)]
pub struct Demo {
    /// Run settings (no test disturbance; J2 on both craft; three separations).
    pub config: SimConfig,
    /// PTSMC parameters (docs/model.md section 12 defaults, length scale = the initial
    /// distance to the docking point).
    pub ptsmc: PtsmcParams,
    /// Docking geometry and approach (hold the docking point).
    pub reference: Reference,
    /// Per-axis authority of one thruster at `I_max = 0.5 mA` with the boosted polarity at
    /// `V_c = +20 kV`, N (about 147 uN).
    pub limit: ActuatorLimit,
}

/// Centre distance, m, inside which the demo brings the potentials together.
pub const DEMO_FINAL_DISTANCE_M: f64 = 5.0;
/// Potential difference, V, above which a contact in the demo counts as arcing.
pub const DEMO_ARCING_LIMIT_V: f64 = 100.0;
/// Debye length of the demo's plasma (GEO), m.
pub const DEMO_DEBYE_LENGTH_M: f64 = 200.0;
/// Beam energy of the demo's electron gun, eV.
pub const DEMO_GUN_BEAM_ENERGY_EV: f64 = crate::thruster::DEFAULT_GUN_BEAM_ENERGY_EV;
/// Maximum current of the demo's electron gun, A.
pub const DEMO_GUN_CURRENT_MAX_A: f64 = crate::thruster::DEFAULT_GUN_CURRENT_MAX_A;

/// The allocator configuration of docs/model.md section 12: six bipolar thrusters (+-R, +-T,
/// +-N, `I_max = 0.5 mA`, `V_th = 1.5 kV`, `q/m = 5e5 C/kg`), both potentials limited to
/// `voltage_max_v` (V; 20 kV in the demo, 0 for thrusters only), a 30 keV, 3 mA electron
/// gun on the chaser, Debye-shielded Coulomb force (`lambda_D = 200 m`).
///
/// # Errors
/// [`Error::Allocation`] / [`Error::Coulomb`] / [`Error::Thruster`] for a negative or
/// non-finite `voltage_max_v`.
pub fn demo_allocator_config(voltage_max_v: f64) -> Result<AllocatorConfig, Error> {
    let thrusters = Electrospray::six_axis(0.5e-3, 1_500.0, 5e5)?;
    let mut config = AllocatorConfig::new(
        ThrusterLayout::try_new(&thrusters)?,
        demo_coulomb()?,
        voltage_max_v,
        voltage_max_v,
    );
    config.gun = Some(ChargeGun::try_new(
        GunKind::Electron,
        DEMO_GUN_BEAM_ENERGY_EV,
        DEMO_GUN_CURRENT_MAX_A,
    )?);
    config.validate()?;
    Ok(config)
}

/// The demo's Coulomb model, for plan and truth: two 1 m spheres, Debye-shielded
/// (`lambda_D = 200 m`).
///
/// # Errors
/// Never for these constants; typed for uniformity.
pub fn demo_coulomb() -> Result<CoulombInteraction, Error> {
    Ok(CoulombInteraction::try_new(
        SpherePair::try_new(1.0, 1.0)?,
        CoulombModel::DebyeShielded {
            debye_length_m: DEMO_DEBYE_LENGTH_M,
        },
    )?)
}

/// The demo's potential rules: both potentials brought to zero inside 5 m (docs/model.md
/// section 11), no plasma current.
#[must_use]
pub fn demo_potential_rules() -> PotentialRules {
    PotentialRules {
        final_distance_m: DEMO_FINAL_DISTANCE_M,
        safe_potential_difference_v: 0.0,
        final_potentials: FinalPotentials::Zero,
        environment_current_a: 0.0,
    }
}

/// The actuation of docs/model.md section 12: [`demo_allocator_config`]`(voltage_max_v)` for
/// the no_std active-set allocator, the same Coulomb model as truth,
/// [`demo_potential_rules`], arcing above 100 V.
///
/// # Errors
/// As [`demo_allocator_config`].
#[cfg(feature = "alloc")]
pub fn demo_actuation(voltage_max_v: f64) -> Result<Allocated, Error> {
    let rules = demo_potential_rules();
    Ok(Allocated {
        kind: AllocatorKind::ActiveSet,
        config: demo_allocator_config(voltage_max_v)?,
        truth_coulomb: demo_coulomb()?,
        final_distance_m: rules.final_distance_m,
        safe_potential_difference_v: rules.safe_potential_difference_v,
        final_potentials: rules.final_potentials,
        arcing_limit_v: DEMO_ARCING_LIMIT_V,
        environment_current_a: rules.environment_current_a,
        plasma: None,
        target_reaction_mass_kg: None,
    })
}

#[cfg(feature = "alloc")]
impl Demo {
    /// The demo with allocated actuation [`demo_actuation`]`(voltage_max_v)`: run it with
    /// `controller(false)`, the allocator is the limit.
    ///
    /// # Errors
    /// As [`demo_actuation`].
    pub fn allocated(&self, voltage_max_v: f64) -> Result<Self, Error> {
        let mut d = self.clone();
        d.config.actuation = Actuation::Allocated(demo_actuation(voltage_max_v)?);
        Ok(d)
    }

    /// The PTSMC controller of the demo, with or without the actuator limit.
    ///
    /// # Errors
    /// [`Error::Control`] if the parameters were made invalid.
    pub fn controller(&self, limited: bool) -> Result<Ptsmc, Error> {
        Ok(Ptsmc::try_new(
            self.ptsmc,
            self.reference,
            limited.then_some(self.limit),
        )?)
    }
}

/// The GEO target orbit of the demo: `a = 42164 km`, `e = 0`, `i = 0.05 deg`.
///
/// # Errors
/// Never for these constants; typed for uniformity.
pub fn demo_target() -> Result<Mee, Error> {
    let coe = ClassicalElements::try_new(42_164e3, 0.0, 0.05 * PI / 180.0, 0.0, 0.0, 0.0)?;
    Ok(Mee::from_classical(&coe)?)
}

/// The demo's initial chaser MEE: 50 m behind the target on V-bar, at rest in LVLH.
///
/// # Errors
/// Never for these constants; typed for uniformity.
pub fn demo_chaser() -> Result<Mee, Error> {
    let mu = MU_EARTH_M3_S2;
    let target = demo_target()?;
    let rel = RelativeState {
        position_m: Vector3::from(DEMO_OFFSET_LVLH_M),
        velocity_mps: Vector3::zeros(),
    };
    Ok(Mee::from_cartesian(
        &chaser_from_lvlh(&target.to_cartesian(mu)?, &rel)?,
        mu,
    )?)
}

/// The demo's docking geometry (1 m spheres, 0.5 m margin, docking along -T of the
/// target LVLH) and reference (hold the docking point).
///
/// # Errors
/// Never for these constants; typed for uniformity.
pub fn demo_reference() -> Result<Reference, Error> {
    let geometry = DockingGeometry::try_new(1.0, 1.0, 0.5, Vector3::new(0.0, -1.0, 0.0))
        .map_err(ControlError::from)?;
    Ok(Reference::try_new(geometry, Approach::Hold).map_err(ControlError::from)?)
}

/// The demo's PTSMC parameters: `T1 = T2 = 10 h`, docs/model.md section 12 defaults, length
/// scale = the initial distance to the docking point, m.
///
/// # Errors
/// Never for these constants; typed for uniformity.
pub fn demo_ptsmc_params() -> Result<PtsmcParams, Error> {
    let offset = Vector3::from(DEMO_OFFSET_LVLH_M);
    let length_scale = (offset - demo_reference()?.geometry().docking_point_m()).norm();
    Ok(PtsmcParams::new(DEMO_T_S, DEMO_T_S, length_scale))
}

/// The controller of the allocated demo (no actuator limit: the allocator is the limit),
/// `Demo::controller(false)`.
///
/// # Errors
/// Never for these constants; typed for uniformity.
pub fn demo_allocated_controller() -> Result<Ptsmc, Error> {
    Ok(Ptsmc::try_new(
        demo_ptsmc_params()?,
        demo_reference()?,
        None,
    )?)
}

/// The hybrid docking of docs/model.md sections 10-12, the main job: [`demo`] with allocated
/// actuation [`demo_actuation`]`(`[`DEMO_VOLTAGE_MAX_V`]`)`. Run it with
/// `controller(false)`: the allocator is the limit. `scenarios/hybrid.toml` (the CLI's
/// built-in scenario) builds exactly this.
///
/// # Errors
/// Never for these constants; typed for uniformity.
#[cfg(feature = "alloc")]
pub fn hybrid() -> Result<Demo, Error> {
    demo()?.allocated(DEMO_VOLTAGE_MAX_V)
}

/// Builds the demo scenario of docs/model.md section 12 with the per-axis idealised authority
/// (`scenarios/per_axis.toml`: the scenario defaults with `actuator.limit = "thrusters"`).
/// The paper's system, whose keys are the scenario defaults, is [`hybrid`].
///
/// # Errors
/// Never for these constants; typed for uniformity.
#[cfg(feature = "alloc")]
pub fn demo() -> Result<Demo, Error> {
    let mu = MU_EARTH_M3_S2;
    let target = demo_target()?;
    let chaser = demo_chaser()?;
    let reference = demo_reference()?;
    let ptsmc = demo_ptsmc_params()?;

    let [thruster, ..] = Electrospray::six_axis(0.5e-3, 1_500.0, 5e5)?;
    let boosted = thruster.output(Polarity::Positive, 0.5e-3, DEMO_CHASER_VOLTAGE_V)?;
    let limit = ActuatorLimit::try_new(Vector3::repeat(boosted.thrust_n))?;

    let schedule = StageSchedule::try_new(150.0, 10.0, 9_000.0, 3)?;
    let j2 = PerturbationSet {
        j2: Some(J2Gravity::default()),
        ..PerturbationSet::default()
    };
    // The scenario defaults of `[simulation]`: element tolerances p to 1 um, f..k and L to
    // 1e-15 (4e-8 m at GEO), a 1 s control period, a record every 60 steps.
    let run = SimulationSettings::default();
    let config = SimConfig {
        mu_m3_s2: mu,
        target,
        chaser,
        target_perturbations: j2,
        chaser_perturbations: j2,
        chaser_mass_kg: schedule.initial_mass_kg(),
        staging: Some(Staging {
            schedule,
            v_sep_mps: 1e-3,
            direction: SeparationDirection::AwayFromTarget,
        }),
        control_period_s: run.control_period_s,
        duration_s: 2.0 * DEMO_T_S,
        docking: DockingTolerance {
            position_m: run.position_tolerance_m,
            velocity_mps: run.velocity_tolerance_mps,
        },
        geometry: *reference.geometry(),
        integrator: run.integrator.adaptive()?,
        record_every: run.record_every,
        actuation: Actuation::Ideal,
        stop_on_saturation: false,
        uncertainty: None,
    };
    Ok(Demo {
        config,
        ptsmc,
        reference,
        limit,
    })
}
