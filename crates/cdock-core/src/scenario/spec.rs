//! The scenario file's serde types and the documentation of every key.
//!
//! Every table is `deny_unknown_fields` and `default`: a key left out takes its default,
//! and the defaults are the MODEL.md section 12 demo with the per-axis authority
//! ([`crate::demo::demo`], `scenarios/per_axis.toml`), so an empty file is that; the
//! hybrid docking (the built-in scenario, `scenarios/hybrid.toml`) adds
//! `[actuator] limit = "allocated"`, whose `[allocation]` defaults are the hybrid demo's. Keys
//! whose default depends on other keys are `Option`s (absent = computed, see the key's
//! documentation); keys that only matter for one choice (a glide duration, a fixed
//! separation direction) are `Option`s that the build step requires when that choice is
//! made.
//!
//! [`tables`] documents every table and key (type, unit, default, allowed range); the
//! `cdock keys` command prints it and `docs/scenario.md` is checked against it. A unit
//! test checks that the documented keys are exactly the serde fields of each table.

use serde::{Deserialize, Serialize};

use crate::constants::{J2_EARTH, MU_EARTH_M3_S2, OMEGA_EARTH_RAD_S, R_EARTH_M, SRP_1AU_N_M2};

/// A whole scenario: the target orbit, both craft, the docking geometry, the controller,
/// the actuator, staging, perturbations and the simulation settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    /// Scenario name (results go to `results/<name>`); default: the file name's stem.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Free text.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// The target's orbit.
    pub orbit: OrbitSpec,
    /// Target properties.
    pub target: TargetSpec,
    /// Chaser initial state and mass.
    pub chaser: ChaserSpec,
    /// Spheres, docking point and approach.
    pub geometry: GeometrySpec,
    /// Control law and gains.
    pub controller: ControllerSpec,
    /// Actuator authority.
    pub actuator: ActuatorSpec,
    /// Stage separations.
    pub staging: StagingSpec,
    /// Perturbations on both craft.
    pub perturbations: PerturbationsSpec,
    /// Run settings.
    pub simulation: SimulationSpec,
    /// Allocation of the demand to voltages and currents (used with
    /// `actuator.limit = "allocated"`).
    pub allocation: AllocationSpec,
}

/// `[orbit]`: the target's initial orbit, as classical elements or MEE (one of the two
/// sub-tables; neither = the demo's classical elements).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OrbitSpec {
    /// Gravitational parameter of the truth model, m^3/s^2.
    pub mu_m3_s2: f64,
    /// Classical elements of the target.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub classical: Option<ClassicalSpec>,
    /// Modified equinoctial elements of the target.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mee: Option<MeeSpec>,
}

impl Default for OrbitSpec {
    fn default() -> Self {
        Self {
            mu_m3_s2: MU_EARTH_M3_S2,
            classical: None,
            mee: None,
        }
    }
}

/// `[orbit.classical]`: classical elements, angles in degrees.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ClassicalSpec {
    /// Semi-major axis, m.
    pub a_m: f64,
    /// Eccentricity.
    pub e: f64,
    /// Inclination, deg.
    pub inclination_deg: f64,
    /// Right ascension of the ascending node, deg.
    pub raan_deg: f64,
    /// Argument of periapsis, deg.
    pub argp_deg: f64,
    /// True anomaly, deg.
    pub true_anomaly_deg: f64,
}

impl Default for ClassicalSpec {
    fn default() -> Self {
        Self {
            a_m: 42_164e3,
            e: 0.0,
            inclination_deg: 0.05,
            raan_deg: 0.0,
            argp_deg: 0.0,
            true_anomaly_deg: 0.0,
        }
    }
}

/// `[orbit.mee]`: modified equinoctial elements; every key is required.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct MeeSpec {
    /// Semi-latus rectum, m.
    pub p_m: f64,
    /// `f = e cos(argp + RAAN)`.
    pub f: f64,
    /// `g = e sin(argp + RAAN)`.
    pub g: f64,
    /// `h = tan(i/2) cos RAAN`.
    pub h: f64,
    /// `k = tan(i/2) sin RAAN`.
    pub k: f64,
    /// True longitude, deg.
    pub l_deg: f64,
}

/// `[target]`: properties of the (uncontrolled) target.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TargetSpec {
    /// Target mass, kg (used by the target's drag and SRP).
    pub mass_kg: f64,
}

impl Default for TargetSpec {
    fn default() -> Self {
        Self { mass_kg: 150.0 }
    }
}

/// `[chaser]`: initial state relative to the target and mass.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ChaserSpec {
    /// Initial position, m, target LVLH (radial, transverse, normal).
    pub offset_lvlh_m: [f64; 3],
    /// Initial velocity in the rotating frame, m/s, target LVLH.
    pub velocity_lvlh_mps: [f64; 3],
    /// Initial mass `m_0`, kg (with the stages).
    pub mass_kg: f64,
}

impl Default for ChaserSpec {
    fn default() -> Self {
        Self {
            offset_lvlh_m: crate::demo::DEMO_OFFSET_LVLH_M,
            velocity_lvlh_mps: [0.0; 3],
            mass_kg: 150.0,
        }
    }
}

/// How the reference reaches the docking point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ApproachKind {
    /// The reference is the docking point from the start.
    #[default]
    Hold,
    /// Minimum-jerk glide from a start point to the docking point.
    Glide,
}

/// `[geometry]`: spheres, docking point and approach profile.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GeometrySpec {
    /// Target sphere radius `R_t`, m.
    pub radius_target_m: f64,
    /// Chaser sphere radius `R_c`, m.
    pub radius_chaser_m: f64,
    /// Stand-off between the spheres at the docking point, m.
    pub margin_m: f64,
    /// Docking axis, target LVLH (normalised).
    pub docking_axis_lvlh: [f64; 3],
    /// Approach profile.
    pub approach: ApproachKind,
    /// Glide duration, s (required for a glide).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub glide_duration_s: Option<f64>,
    /// Glide start point, m, target LVLH (default: the chaser's initial offset).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub glide_start_lvlh_m: Option<[f64; 3]>,
}

impl Default for GeometrySpec {
    fn default() -> Self {
        Self {
            radius_target_m: 1.0,
            radius_chaser_m: 1.0,
            margin_m: 0.5,
            docking_axis_lvlh: [0.0, -1.0, 0.0],
            approach: ApproachKind::Hold,
            glide_duration_s: None,
            glide_start_lvlh_m: None,
        }
    }
}

/// Which control law runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ControllerKind {
    /// Predefined-time sliding mode (eq 47, MODEL.md section 9).
    #[default]
    Ptsmc,
    /// Lyapunov MEE law (eq 33, MODEL.md section 7).
    Lyapunov,
}

/// `[controller]`: the law and its parameters (only the chosen law's table is used).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerSpec {
    /// The control law.
    pub kind: ControllerKind,
    /// PTSMC parameters.
    pub ptsmc: PtsmcSpec,
    /// Lyapunov parameters.
    pub lyapunov: LyapunovSpec,
}

/// `[controller.ptsmc]`: PTSMC parameters (MODEL.md sections 8, 9, 12).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PtsmcSpec {
    /// `T1`, s.
    pub t1_s: f64,
    /// `T2`, s.
    pub t2_s: f64,
    /// `m1`.
    pub m1: f64,
    /// `q1`.
    pub q1: f64,
    /// `m2`.
    pub m2: f64,
    /// `q2`.
    pub q2: f64,
    /// Length scale `L`, m (default: initial distance to the docking point).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub length_scale_m: Option<f64>,
    /// Time scale `tau`, s (default `m1 q1 T1 / e`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_scale_s: Option<f64>,
    /// Switching gain `gamma`, m/s^2.
    pub gamma_mps2: f64,
    /// Boundary layer `eps_b` (in `z`).
    pub boundary_layer: f64,
    /// Radius of the linear ball of `Phi` (scaled).
    pub phi_radius: f64,
    /// The controller's gravitational parameter, m^3/s^2 (default `orbit.mu_m3_s2`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mu_m3_s2: Option<f64>,
}

impl Default for PtsmcSpec {
    fn default() -> Self {
        Self {
            t1_s: crate::demo::DEMO_T_S,
            t2_s: crate::demo::DEMO_T_S,
            m1: 1.0,
            q1: 0.45,
            m2: 1.0,
            q2: 0.8,
            length_scale_m: None,
            time_scale_s: None,
            gamma_mps2: 1e-8,
            boundary_layer: 0.01,
            phi_radius: 1e-4,
            mu_m3_s2: None,
        }
    }
}

/// Default time constant of the Lyapunov law when no gains are given, s.
pub const LYAPUNOV_DEFAULT_TIME_CONSTANT_S: f64 = 2_000.0;

/// `[controller.lyapunov]`: Lyapunov parameters (MODEL.md section 7).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct LyapunovSpec {
    /// One time constant for all six elements, s (default 2000 s when `gains_per_s` is
    /// absent).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_constant_s: Option<f64>,
    /// Diagonal of `P^-1`, 1/s, for `(p, f, g, h, k, L)`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gains_per_s: Option<[f64; 6]>,
    /// The controller's gravitational parameter, m^3/s^2 (default `orbit.mu_m3_s2`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mu_m3_s2: Option<f64>,
}

/// How the controller's command is limited.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum LimitKind {
    /// Ideal actuator, no limit.
    None,
    /// Ideal actuator with a per-axis force limit `force_max_n`.
    Force,
    /// Per-axis limit derived from the electrospray thrusters (`[actuator.thrusters]`).
    #[default]
    Thrusters,
    /// No limit in the controller: the allocator of `[allocation]` turns the demand into
    /// potentials and thruster currents, the chaser feels the allocated Coulomb force and
    /// thrust, and the allocator's reach is the limit (MODEL.md section 10).
    Allocated,
}

/// `[actuator]`: the chaser's actuator authority (per axis, chaser RTN).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct ActuatorSpec {
    /// How the command is limited.
    pub limit: LimitKind,
    /// Per-axis force limit, N, chaser RTN (required for `limit = "force"`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub force_max_n: Option<[f64; 3]>,
    /// Electrospray thrusters (used for `limit = "thrusters"`).
    pub thrusters: ThrustersSpec,
}

/// `[actuator.thrusters]`: the electrospray emitters of MODEL.md section 4, by default the
/// six-axis layout (+-R, +-T, +-N). The per-axis authority (`limit = "thrusters"`) is one
/// emitter at `I_max` with the polarity boosted by the chaser potential `chaser_voltage_v`;
/// an allocated run uses every emitter of the layout.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ThrustersSpec {
    /// Maximum current per emitter `I_max`, A.
    pub current_max_a: f64,
    /// Extraction voltage `V_th`, V.
    pub v_th_v: f64,
    /// Propellant specific charge `q/m`, C/kg.
    pub q_over_m_c_per_kg: f64,
    /// Chaser potential at which the authority is evaluated, V.
    pub chaser_voltage_v: f64,
    /// Thrust directions of the emitters, unit vectors, chaser body frame (= chaser RTN);
    /// absent = the six-axis layout +R, -R, +T, -T, +N, -N.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub directions_body: Option<Vec<[f64; 3]>>,
    /// Maximum current of each emitter, A, in the order of `directions_body` (absent:
    /// every emitter has `current_max_a`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub currents_max_a: Option<Vec<f64>>,
}

impl Default for ThrustersSpec {
    fn default() -> Self {
        Self {
            current_max_a: 0.5e-3,
            v_th_v: 1_500.0,
            q_over_m_c_per_kg: 5e5,
            chaser_voltage_v: crate::demo::DEMO_CHASER_VOLTAGE_V,
            directions_body: None,
            currents_max_a: None,
        }
    }
}

/// Which allocator turns the demand into potentials and currents.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum AllocatorChoice {
    /// The no_std active-set solver (flight software).
    #[default]
    ActiveSet,
    /// The clarabel conic solver (reference).
    Clarabel,
    /// The paper's per-axis closed form (eq 71; no charge balance).
    Simplified,
}

/// What the allocator minimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ObjectiveChoice {
    /// `sum (I+^2 + I-^2) + w_g I_g^2`.
    #[default]
    SumOfSquares,
    /// `sum (I+ + I-) + w_g I_g` (propellant).
    TotalCurrent,
}

/// Which Coulomb force model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum CoulombChoice {
    /// Isolated point charges in vacuum (the paper's model, eq 26 corrected).
    Point,
    /// Debye-shielded plasma with `debye_length_m`.
    #[default]
    Debye,
    /// Two-sphere elastance (mutual induction; close proximity).
    TwoSphere,
}

/// Where the potentials go inside the final distance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum FinalPotentialsChoice {
    /// Both to zero (MODEL.md section 11's default).
    #[default]
    Zero,
    /// Together at a common potential the allocator chooses.
    Equal,
}

/// The chaser's charge-control gun.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum GunChoice {
    /// No gun: the thrusters alone balance the charge, and `|V_c| <= min V_th`.
    None,
    /// An electron gun (emitting raises the craft's charge).
    #[default]
    Electron,
    /// An ion gun (emitting lowers the craft's charge).
    Ion,
}

/// `[allocation]`: the allocator, the potential limits, the Coulomb models and the
/// potential rules before contact (MODEL.md sections 6, 10, 11). Used when
/// `actuator.limit = "allocated"`; defaults are `cdock_core::demo::demo_actuation(20e3)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AllocationSpec {
    /// Which allocator.
    pub allocator: AllocatorChoice,
    /// What it minimises.
    pub objective: ObjectiveChoice,
    /// Chaser potential limit `V_c,max`, V.
    pub chaser_voltage_max_v: f64,
    /// Target potential limit `V_t,max`, V.
    pub target_voltage_max_v: f64,
    /// Weight `w_g` of the gun current in the objective.
    pub gun_weight: f64,
    /// Coulomb model the allocator plans with.
    pub coulomb_model: CoulombChoice,
    /// Debye length `lambda_D` of the plan's model, m (used by `debye`).
    pub debye_length_m: f64,
    /// Coulomb model of the truth dynamics (default: the plan's model).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub truth_coulomb_model: Option<CoulombChoice>,
    /// Debye length of the truth model, m (default: `debye_length_m`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub truth_debye_length_m: Option<f64>,
    /// Centre distance, m, inside which `|V_t - V_c|` is kept within
    /// `safe_potential_difference_v`.
    pub final_distance_m: f64,
    /// Largest `|V_t - V_c|`, V, inside `final_distance_m`.
    pub safe_potential_difference_v: f64,
    /// Where the potentials go inside `final_distance_m`.
    pub final_potentials: FinalPotentialsChoice,
    /// Contact with `|V_t - V_c|` above this, V, is an arcing failure.
    pub arcing_limit_v: f64,
    /// Net positive current the chaser collects from the plasma, A.
    pub environment_current_a: f64,
    /// The chaser's charge-control gun.
    pub gun: GunSpec,
    /// The outer search over `V_c`.
    pub search: SearchSpec,
}

impl Default for AllocationSpec {
    fn default() -> Self {
        Self {
            allocator: AllocatorChoice::ActiveSet,
            objective: ObjectiveChoice::SumOfSquares,
            chaser_voltage_max_v: crate::demo::DEMO_VOLTAGE_MAX_V,
            target_voltage_max_v: crate::demo::DEMO_VOLTAGE_MAX_V,
            gun_weight: crate::allocation::DEFAULT_GUN_WEIGHT,
            coulomb_model: CoulombChoice::Debye,
            debye_length_m: crate::demo::DEMO_DEBYE_LENGTH_M,
            truth_coulomb_model: None,
            truth_debye_length_m: None,
            final_distance_m: crate::demo::DEMO_FINAL_DISTANCE_M,
            safe_potential_difference_v: 0.0,
            final_potentials: FinalPotentialsChoice::Zero,
            arcing_limit_v: crate::demo::DEMO_ARCING_LIMIT_V,
            environment_current_a: 0.0,
            gun: GunSpec::default(),
            search: SearchSpec::default(),
        }
    }
}

/// `[allocation.gun]`: the chaser's charge-control gun (MODEL.md section 6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GunSpec {
    /// Electron, ion or none.
    pub kind: GunChoice,
    /// Beam energy `E_g`, eV (the beam's accelerating voltage, V).
    pub beam_energy_ev: f64,
    /// Maximum current `I_g,max`, A.
    pub current_max_a: f64,
}

impl Default for GunSpec {
    fn default() -> Self {
        Self {
            kind: GunChoice::Electron,
            beam_energy_ev: crate::demo::DEMO_GUN_BEAM_ENERGY_EV,
            current_max_a: crate::demo::DEMO_GUN_CURRENT_MAX_A,
        }
    }
}

/// `[allocation.search]`: the outer search over the chaser potential.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SearchSpec {
    /// Uniform grid points over `[-V_c,lim, V_c,lim]`.
    pub grid_points: u32,
    /// Golden-section bracket width, V.
    pub tolerance_v: f64,
}

impl Default for SearchSpec {
    fn default() -> Self {
        let d = crate::allocation::SearchSettings::default();
        Self {
            // The default grid (24) is far inside u32.
            grid_points: u32::try_from(d.grid_points).unwrap_or(24),
            tolerance_v: d.tolerance_v,
        }
    }
}

/// Which way stages are ejected.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum DirectionKind {
    /// Thrown away from the target (the chaser is pushed toward it).
    #[default]
    AwayFromTarget,
    /// Ejected along `direction_rtn` (chaser RTN).
    Fixed,
}

/// Default stage interval when neither `interval_s` nor `mission_duration_s` is given, s
/// (2.5 h, MODEL.md section 12).
pub const DEFAULT_STAGE_INTERVAL_S: f64 = 9_000.0;

/// `[staging]`: stage separations (eq 30, MODEL.md section 5).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StagingSpec {
    /// Number of separations `N` (0 = unstaged).
    pub separations: u32,
    /// Mass of one stage `m_s`, kg.
    pub stage_mass_kg: f64,
    /// Interval `t_s`, s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub interval_s: Option<f64>,
    /// Mission duration from which `t_s = duration / (N + 1)`, s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mission_duration_s: Option<f64>,
    /// Ejection speed of a stage relative to the chaser, m/s.
    pub v_sep_mps: f64,
    /// Ejection direction rule.
    pub direction: DirectionKind,
    /// Fixed ejection direction, chaser RTN, unit vector (for `direction = "fixed"`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub direction_rtn: Option<[f64; 3]>,
    /// Propellant budget, kg: the schedule must keep `m_0 - N m_s - budget > 0`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub propellant_budget_kg: Option<f64>,
}

impl Default for StagingSpec {
    fn default() -> Self {
        Self {
            separations: 3,
            stage_mass_kg: 10.0,
            interval_s: None,
            mission_duration_s: None,
            v_sep_mps: 1e-3,
            direction: DirectionKind::AwayFromTarget,
            direction_rtn: None,
            propellant_budget_kg: None,
        }
    }
}

/// `[perturbations]`: the models on each craft.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct PerturbationsSpec {
    /// On the target.
    pub target: CraftPerturbationsSpec,
    /// On the chaser.
    pub chaser: CraftPerturbationsSpec,
}

/// `[perturbations.target]` / `[perturbations.chaser]`: the models on one craft.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct CraftPerturbationsSpec {
    /// Earth oblateness.
    pub j2: J2Spec,
    /// Atmospheric drag.
    pub drag: DragSpec,
    /// Solar radiation pressure.
    pub srp: SrpSpec,
    /// Bounded test disturbance.
    pub disturbance: DisturbanceSpec,
}

/// `[perturbations.*.j2]`: the J2 term.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct J2Spec {
    /// Switch.
    pub enabled: bool,
    /// J2.
    pub j2: f64,
    /// Equatorial radius, m.
    pub r_eq_m: f64,
    /// Gravitational parameter, m^3/s^2 (default `orbit.mu_m3_s2`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mu_m3_s2: Option<f64>,
}

impl Default for J2Spec {
    fn default() -> Self {
        Self {
            enabled: true,
            j2: J2_EARTH,
            r_eq_m: R_EARTH_M,
            mu_m3_s2: None,
        }
    }
}

/// Density model of the drag.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum AtmosphereKind {
    /// Vallado's piecewise exponential table (0-1000 km, extrapolated above).
    #[default]
    Vallado,
    /// One exponential layer (`layer_*` keys).
    SingleLayer,
}

/// `[perturbations.*.drag]`: exponential-atmosphere drag.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DragSpec {
    /// Switch.
    pub enabled: bool,
    /// Drag coefficient `C_D`.
    pub drag_coefficient: f64,
    /// Cross-section, m^2 (default `pi R^2` of the craft's sphere).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub area_m2: Option<f64>,
    /// Density model.
    pub atmosphere: AtmosphereKind,
    /// Single layer: base altitude, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub layer_base_altitude_m: Option<f64>,
    /// Single layer: density at the base, kg/m^3.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub layer_density_kg_m3: Option<f64>,
    /// Single layer: scale height, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub layer_scale_height_m: Option<f64>,
    /// Rotation rate of the atmosphere about ECI z, rad/s.
    pub earth_rate_rad_s: f64,
}

impl Default for DragSpec {
    fn default() -> Self {
        Self {
            enabled: false,
            drag_coefficient: 2.2,
            area_m2: None,
            atmosphere: AtmosphereKind::Vallado,
            layer_base_altitude_m: None,
            layer_density_kg_m3: None,
            layer_scale_height_m: None,
            earth_rate_rad_s: OMEGA_EARTH_RAD_S,
        }
    }
}

/// `[perturbations.*.srp]`: cannonball solar radiation pressure.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SrpSpec {
    /// Switch.
    pub enabled: bool,
    /// Reflectivity coefficient `C_R`.
    pub reflectivity: f64,
    /// Cross-section, m^2 (default `pi R^2` of the craft's sphere).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub area_m2: Option<f64>,
    /// Radiation pressure, N/m^2.
    pub pressure_n_m2: f64,
    /// Unit vector toward the Sun, ECI.
    pub sun_direction_eci: [f64; 3],
    /// Cylindrical Earth shadow.
    pub cylindrical_shadow: bool,
}

impl Default for SrpSpec {
    fn default() -> Self {
        Self {
            enabled: false,
            reflectivity: 1.3,
            area_m2: None,
            pressure_n_m2: SRP_1AU_N_M2,
            sun_direction_eci: [1.0, 0.0, 0.0],
            cylindrical_shadow: false,
        }
    }
}

/// `[perturbations.*.disturbance]`: seeded bounded test disturbance (RTN).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DisturbanceSpec {
    /// Switch.
    pub enabled: bool,
    /// Seed of the generator.
    pub seed: u64,
    /// Bound on the norm, m/s^2.
    pub bound_mps2: f64,
    /// Lowest frequency, Hz.
    pub f_min_hz: f64,
    /// Highest frequency, Hz.
    pub f_max_hz: f64,
}

impl Default for DisturbanceSpec {
    fn default() -> Self {
        Self {
            enabled: false,
            seed: 0,
            bound_mps2: 1e-8,
            f_min_hz: 1e-5,
            f_max_hz: 1e-3,
        }
    }
}

/// Default run length of the Lyapunov law (which has no predefined time), s.
pub const LYAPUNOV_DEFAULT_DURATION_S: f64 = 72_000.0;

/// `[simulation]`: run settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimulationSpec {
    /// Control period (zero-order hold), s.
    pub control_period_s: f64,
    /// Run length, s (default `T1 + T2` for PTSMC, 72000 s for Lyapunov).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub duration_s: Option<f64>,
    /// Docking position tolerance, m.
    pub position_tolerance_m: f64,
    /// Docking (and collision) speed tolerance, m/s.
    pub velocity_tolerance_mps: f64,
    /// Record every this many control steps.
    pub record_every: u32,
    /// Integrator settings.
    pub integrator: IntegratorSpec,
}

impl Default for SimulationSpec {
    fn default() -> Self {
        Self {
            control_period_s: 1.0,
            duration_s: None,
            position_tolerance_m: 0.05,
            velocity_tolerance_mps: 1e-3,
            record_every: 60,
            integrator: IntegratorSpec::default(),
        }
    }
}

/// `[simulation.integrator]`: adaptive DOPRI5 settings for the 13-element state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IntegratorSpec {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance on `p` of both craft, m.
    pub atol_p_m: f64,
    /// Absolute tolerance on `f, g, h, k` and `L` (rad) of both craft.
    pub atol_elements: f64,
    /// Absolute tolerance on the accumulated control delta-v, m/s.
    pub atol_delta_v_mps: f64,
    /// First step, s (0 = automatic).
    pub h_initial_s: f64,
    /// Smallest step, s.
    pub h_min_s: f64,
    /// Largest step, s (`inf` = no limit).
    pub h_max_s: f64,
    /// Step attempts (accepted + rejected) allowed for one integrator step: the run takes
    /// its steps one at a time ([`crate::integrate::Dopri5::step`]), so this bounds the
    /// rejections of one step, not the number of steps of the run.
    pub max_steps: u64,
    /// Step-size safety factor.
    pub safety: f64,
    /// Smallest step ratio.
    pub factor_min: f64,
    /// Largest step ratio.
    pub factor_max: f64,
    /// PI stabilisation exponent.
    pub beta: f64,
}

impl Default for IntegratorSpec {
    fn default() -> Self {
        Self {
            rtol: 1e-13,
            atol_p_m: 1e-6,
            atol_elements: 1e-15,
            atol_delta_v_mps: 1e-12,
            h_initial_s: 0.0,
            h_min_s: 0.0,
            h_max_s: f64::INFINITY,
            max_steps: 100_000,
            safety: 0.9,
            factor_min: 0.2,
            factor_max: 10.0,
            beta: 0.04,
        }
    }
}

// ---------------------------------------------------------------------------------------
// Documentation of every key.

/// Where a key's default comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DefaultDoc {
    /// The value in the table's `Default` (read by serialising it).
    Value,
    /// Computed from other keys (or absent), as described.
    Computed(&'static str),
    /// No default: the key must be given when its table is.
    Required,
}

/// One key of a table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct KeyDoc {
    /// Key name.
    pub name: &'static str,
    /// TOML type: `float`, `integer`, `boolean`, `string`, `array of N floats`.
    pub ty: &'static str,
    /// Unit (`-` for dimensionless).
    pub unit: &'static str,
    /// Allowed values.
    pub range: &'static str,
    /// Default.
    pub default: DefaultDoc,
    /// What it is.
    pub doc: &'static str,
}

/// One table of the scenario file.
#[derive(Debug, Clone)]
pub struct TableDoc {
    /// Dotted path (`""` for the top level).
    pub path: &'static str,
    /// What it is.
    pub doc: &'static str,
    /// Its keys.
    pub keys: &'static [KeyDoc],
    /// Names of its sub-tables.
    pub tables: &'static [&'static str],
    /// The table's `Default`, serialised (for the defaults column).
    pub defaults: toml::Table,
}

impl TableDoc {
    /// The documented default of `key` as text (`toml` syntax for values).
    #[must_use]
    pub fn default_text(&self, key: &KeyDoc) -> String {
        match key.default {
            DefaultDoc::Value => self
                .defaults
                .get(key.name)
                .map_or_else(|| "(none)".to_owned(), format_value),
            DefaultDoc::Computed(text) => text.to_owned(),
            DefaultDoc::Required => "required".to_owned(),
        }
    }

    /// The key named `name`, if any.
    #[must_use]
    pub fn key(&self, name: &str) -> Option<&'static KeyDoc> {
        self.keys.iter().find(|k| k.name == name)
    }
}

/// A TOML value as it would be written in a file.
fn format_value(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(x) => format_float(*x),
        toml::Value::Array(a) => {
            let items: Vec<String> = a.iter().map(format_value).collect();
            format!("[{}]", items.join(", "))
        }
        other => other.to_string(),
    }
}

/// A float in the shortest form that reads back exactly, with a decimal point or exponent
/// (TOML needs one to read it as a float).
fn format_float(x: f64) -> String {
    if x.is_infinite() {
        return if x > 0.0 { "inf" } else { "-inf" }.to_owned();
    }
    if x.is_nan() {
        return "nan".to_owned();
    }
    let plain = format!("{x}");
    let sci = format!("{x:e}");
    let best = if sci.len() < plain.len() { sci } else { plain };
    if best.contains(['.', 'e', 'E']) {
        best
    } else {
        format!("{best}.0")
    }
}

const FLOAT: &str = "float";
const V3: &str = "array of 3 floats";

macro_rules! key {
    ($name:literal, $ty:expr, $unit:literal, $range:literal, $doc:literal) => {
        KeyDoc {
            name: $name,
            ty: $ty,
            unit: $unit,
            range: $range,
            default: DefaultDoc::Value,
            doc: $doc,
        }
    };
    ($name:literal, $ty:expr, $unit:literal, $range:literal, $default:expr, $doc:literal) => {
        KeyDoc {
            name: $name,
            ty: $ty,
            unit: $unit,
            range: $range,
            default: $default,
            doc: $doc,
        }
    };
}

const ROOT_KEYS: &[KeyDoc] = &[
    key!(
        "name",
        "string",
        "-",
        "non-empty; letters, digits, `-`, `_`, `.`",
        DefaultDoc::Computed("the file name's stem"),
        "Scenario name; `cdock run` writes to `results/<name>` by default."
    ),
    key!(
        "description",
        "string",
        "-",
        "any",
        DefaultDoc::Computed("none"),
        "Free text."
    ),
];

const ORBIT_KEYS: &[KeyDoc] = &[key!(
    "mu_m3_s2",
    FLOAT,
    "m^3/s^2",
    "> 0",
    "Gravitational parameter of the truth model (and default of every other `mu_m3_s2`)."
)];

const CLASSICAL_KEYS: &[KeyDoc] = &[
    key!("a_m", FLOAT, "m", "> 0", "Semi-major axis of the target."),
    key!(
        "e",
        FLOAT,
        "-",
        "[0, 1)",
        "Eccentricity (closed orbits only)."
    ),
    key!(
        "inclination_deg",
        FLOAT,
        "deg",
        "[0, 180)",
        "Inclination (MEE are singular at 180 deg)."
    ),
    key!(
        "raan_deg",
        FLOAT,
        "deg",
        "any finite",
        "Right ascension of the ascending node."
    ),
    key!(
        "argp_deg",
        FLOAT,
        "deg",
        "any finite",
        "Argument of periapsis."
    ),
    key!(
        "true_anomaly_deg",
        FLOAT,
        "deg",
        "any finite",
        "True anomaly at the start."
    ),
];

const MEE_KEYS: &[KeyDoc] = &[
    key!(
        "p_m",
        FLOAT,
        "m",
        "> 0",
        DefaultDoc::Required,
        "Semi-latus rectum."
    ),
    key!(
        "f",
        FLOAT,
        "-",
        "f^2 + g^2 < 1",
        DefaultDoc::Required,
        "`e cos(argp + RAAN)`."
    ),
    key!(
        "g",
        FLOAT,
        "-",
        "f^2 + g^2 < 1",
        DefaultDoc::Required,
        "`e sin(argp + RAAN)`."
    ),
    key!(
        "h",
        FLOAT,
        "-",
        "any finite",
        DefaultDoc::Required,
        "`tan(i/2) cos RAAN`."
    ),
    key!(
        "k",
        FLOAT,
        "-",
        "any finite",
        DefaultDoc::Required,
        "`tan(i/2) sin RAAN`."
    ),
    key!(
        "l_deg",
        FLOAT,
        "deg",
        "any finite",
        DefaultDoc::Required,
        "True longitude."
    ),
];

const TARGET_KEYS: &[KeyDoc] = &[key!(
    "mass_kg",
    FLOAT,
    "kg",
    "> 0",
    "Target mass (used only by the target's drag and SRP)."
)];

const CHASER_KEYS: &[KeyDoc] = &[
    key!(
        "offset_lvlh_m",
        V3,
        "m",
        "finite; centre distance > R_t + R_c",
        "Initial chaser position relative to the target, target LVLH (radial, transverse, normal)."
    ),
    key!(
        "velocity_lvlh_mps",
        V3,
        "m/s",
        "finite",
        "Initial chaser velocity relative to the target, seen in the rotating LVLH frame."
    ),
    key!(
        "mass_kg",
        FLOAT,
        "kg",
        "> 0",
        "Initial chaser mass `m_0`, stages included."
    ),
];

const GEOMETRY_KEYS: &[KeyDoc] = &[
    key!(
        "radius_target_m",
        FLOAT,
        "m",
        "> 0",
        "Target sphere radius `R_t`."
    ),
    key!(
        "radius_chaser_m",
        FLOAT,
        "m",
        "> 0",
        "Chaser sphere radius `R_c`."
    ),
    key!(
        "margin_m",
        FLOAT,
        "m",
        ">= 0",
        "Gap between the spheres at the docking point (docking point at `R_t + R_c + margin` along the axis)."
    ),
    key!(
        "docking_axis_lvlh",
        V3,
        "-",
        "finite, non-zero (normalised)",
        "Docking axis from the target's centre, target LVLH (`[0, -1, 0]`: from behind on V-bar)."
    ),
    key!(
        "approach",
        "string",
        "-",
        "\"hold\" or \"glide\"",
        "Reference profile: hold the docking point, or a minimum-jerk glide to it."
    ),
    key!(
        "glide_duration_s",
        FLOAT,
        "s",
        "> 0",
        DefaultDoc::Computed("required for `approach = \"glide\"`"),
        "Duration of the glide."
    ),
    key!(
        "glide_start_lvlh_m",
        V3,
        "m",
        "finite",
        DefaultDoc::Computed("`chaser.offset_lvlh_m`"),
        "Start point of the glide, target LVLH."
    ),
];

const CONTROLLER_KEYS: &[KeyDoc] = &[key!(
    "kind",
    "string",
    "-",
    "\"ptsmc\" or \"lyapunov\"",
    "Control law; only its table (`[controller.ptsmc]` or `[controller.lyapunov]`) is used."
)];

const PTSMC_KEYS: &[KeyDoc] = &[
    key!(
        "t1_s",
        FLOAT,
        "s",
        "> 0",
        "Predefined time of the sliding phase `T1`."
    ),
    key!(
        "t2_s",
        FLOAT,
        "s",
        "> 0",
        "Predefined time of the reaching phase `T2`."
    ),
    key!("m1", FLOAT, "-", ">= 1", "Exponent `m1` of `Phi_1`."),
    key!(
        "q1",
        FLOAT,
        "-",
        "(0, 1/m1]; m1 q1 <= 1/2 keeps the control bounded",
        "Exponent `q1` of `Phi_1`."
    ),
    key!("m2", FLOAT, "-", ">= 1", "Exponent `m2` of `Phi_2`."),
    key!("q2", FLOAT, "-", "(0, 1/m2]", "Exponent `q2` of `Phi_2`."),
    key!(
        "length_scale_m",
        FLOAT,
        "m",
        "> 0",
        DefaultDoc::Computed("initial distance to the docking point"),
        "Length scale `L`: position errors are divided by it before `Phi_1`."
    ),
    key!(
        "time_scale_s",
        FLOAT,
        "s",
        "> 0",
        DefaultDoc::Computed("`m1 q1 T1 / e`"),
        "Time scale `tau`: `Phi_2` acts on `z = tau sigma`."
    ),
    key!(
        "gamma_mps2",
        FLOAT,
        "m/s^2",
        ">= 0",
        "Switching gain `gamma`: the bound on the matched disturbance."
    ),
    key!(
        "boundary_layer",
        FLOAT,
        "-",
        ">= 0",
        "Boundary layer `eps_b` of the switching term, in `z` (0 = pure sign)."
    ),
    key!(
        "phi_radius",
        FLOAT,
        "-",
        ">= 0",
        "Radius (scaled) of the ball in which `Phi` is linear (regularisation)."
    ),
    key!(
        "mu_m3_s2",
        FLOAT,
        "m^3/s^2",
        "> 0",
        DefaultDoc::Computed("`orbit.mu_m3_s2`"),
        "Gravitational parameter of the controller's model."
    ),
];

const LYAPUNOV_KEYS: &[KeyDoc] = &[
    key!(
        "time_constant_s",
        FLOAT,
        "s",
        "> 0",
        DefaultDoc::Computed("2000.0 when `gains_per_s` is absent"),
        "One time constant for all six elements: `P^-1 = I / time_constant_s`. Give this or `gains_per_s`."
    ),
    key!(
        "gains_per_s",
        "array of 6 floats",
        "1/s",
        "each > 0",
        DefaultDoc::Computed("from `time_constant_s`"),
        "Diagonal of `P^-1` for `(p, f, g, h, k, L)`."
    ),
    key!(
        "mu_m3_s2",
        FLOAT,
        "m^3/s^2",
        "> 0",
        DefaultDoc::Computed("`orbit.mu_m3_s2`"),
        "Gravitational parameter of the controller's model."
    ),
];

const ACTUATOR_KEYS: &[KeyDoc] = &[
    key!(
        "limit",
        "string",
        "-",
        "\"none\", \"force\", \"thrusters\" or \"allocated\"",
        "Ideal actuator without limit, ideal actuator with the per-axis limit `force_max_n`, the limit derived from `[actuator.thrusters]` (a clipped command is reported as saturation), or allocated actuation: the `[allocation]` allocator turns the demand into potentials and the currents of every emitter of `[actuator.thrusters]`, and the chaser feels the allocated Coulomb force and thrust (a demand beyond its reach is reported as saturation)."
    ),
    key!(
        "force_max_n",
        V3,
        "N",
        "each > 0",
        DefaultDoc::Computed("required for `limit = \"force\"`"),
        "Per-axis force limit, chaser RTN."
    ),
];

const THRUSTERS_KEYS: &[KeyDoc] = &[
    key!(
        "current_max_a",
        FLOAT,
        "A",
        "> 0",
        "Maximum current of one emitter `I_max`."
    ),
    key!("v_th_v", FLOAT, "V", "> 0", "Extraction voltage `V_th`."),
    key!(
        "q_over_m_c_per_kg",
        FLOAT,
        "C/kg",
        "> 0",
        "Specific charge `q/m` of the propellant ions."
    ),
    key!(
        "chaser_voltage_v",
        FLOAT,
        "V",
        "finite",
        "Chaser potential `V_c` at which the per-axis authority (one emitter at `I_max`, boosted polarity) is evaluated; 0 = thrusters only. Not used by allocated runs (the allocator chooses `V_c`)."
    ),
    key!(
        "directions_body",
        "array of arrays of 3 floats",
        "-",
        "1 to 12 unit vectors",
        DefaultDoc::Computed("six-axis: +R, -R, +T, -T, +N, -N"),
        "Thrust direction of each emitter, chaser body frame (= chaser RTN); all share `v_th_v` and `q_over_m_c_per_kg`. Used by allocated runs (the per-axis limit assumes the six-axis layout)."
    ),
    key!(
        "currents_max_a",
        "array of floats",
        "A",
        "each > 0; one per emitter",
        DefaultDoc::Computed("`current_max_a` for every emitter"),
        "Maximum current `I_max` of each emitter, in layout order (allocated runs)."
    ),
];

const STAGING_KEYS: &[KeyDoc] = &[
    key!(
        "separations",
        "integer",
        "-",
        ">= 0 (0 = unstaged)",
        "Number of stage separations `N`."
    ),
    key!(
        "stage_mass_kg",
        FLOAT,
        "kg",
        "> 0; m_0 - N m_s > 0",
        "Mass of one stage `m_s`."
    ),
    key!(
        "interval_s",
        FLOAT,
        "s",
        "> 0",
        DefaultDoc::Computed("9000.0, or from `mission_duration_s`"),
        "Interval between separations `t_s` (separation n at `n t_s`). Give this or `mission_duration_s`."
    ),
    key!(
        "mission_duration_s",
        FLOAT,
        "s",
        "> 0",
        DefaultDoc::Computed("none"),
        "Mission duration: `t_s = duration / (N + 1)`."
    ),
    key!(
        "v_sep_mps",
        FLOAT,
        "m/s",
        ">= 0",
        "Ejection speed of a stage relative to the chaser; the chaser gets `(m_s / m_after) v_sep`."
    ),
    key!(
        "direction",
        "string",
        "-",
        "\"away_from_target\" or \"fixed\"",
        "Ejection direction rule."
    ),
    key!(
        "direction_rtn",
        V3,
        "-",
        "unit norm (within 1e-9)",
        DefaultDoc::Computed("required for `direction = \"fixed\"`"),
        "Fixed ejection direction of the stage, chaser RTN (the chaser is pushed the other way)."
    ),
    key!(
        "propellant_budget_kg",
        FLOAT,
        "kg",
        ">= 0; m_0 - N m_s - budget > 0",
        DefaultDoc::Computed("none"),
        "Propellant budget checked against the final mass (the run does not yet deplete propellant)."
    ),
];

const J2_KEYS: &[KeyDoc] = &[
    key!("enabled", "boolean", "-", "true or false", "Switch J2 on."),
    key!("j2", FLOAT, "-", "finite", "Second zonal harmonic."),
    key!(
        "r_eq_m",
        FLOAT,
        "m",
        "> 0",
        "Equatorial radius of the central body."
    ),
    key!(
        "mu_m3_s2",
        FLOAT,
        "m^3/s^2",
        "> 0",
        DefaultDoc::Computed("`orbit.mu_m3_s2`"),
        "Gravitational parameter in the J2 term."
    ),
];

const DRAG_KEYS: &[KeyDoc] = &[
    key!(
        "enabled",
        "boolean",
        "-",
        "true or false",
        "Switch drag on."
    ),
    key!(
        "drag_coefficient",
        FLOAT,
        "-",
        "> 0",
        "Drag coefficient `C_D`."
    ),
    key!(
        "area_m2",
        FLOAT,
        "m^2",
        "> 0",
        DefaultDoc::Computed("`pi R^2` of the craft's sphere"),
        "Cross-section facing the flow."
    ),
    key!(
        "atmosphere",
        "string",
        "-",
        "\"vallado\" or \"single_layer\"",
        "Density model: Vallado's exponential table, or one layer from the `layer_*` keys."
    ),
    key!(
        "layer_base_altitude_m",
        FLOAT,
        "m",
        "finite",
        DefaultDoc::Computed("required for `atmosphere = \"single_layer\"`"),
        "Single layer: base altitude `h0`."
    ),
    key!(
        "layer_density_kg_m3",
        FLOAT,
        "kg/m^3",
        "> 0",
        DefaultDoc::Computed("required for `atmosphere = \"single_layer\"`"),
        "Single layer: density at the base `rho0`."
    ),
    key!(
        "layer_scale_height_m",
        FLOAT,
        "m",
        "> 0",
        DefaultDoc::Computed("required for `atmosphere = \"single_layer\"`"),
        "Single layer: scale height `H`."
    ),
    key!(
        "earth_rate_rad_s",
        FLOAT,
        "rad/s",
        "finite",
        "Rotation rate of the atmosphere about ECI z."
    ),
];

const SRP_KEYS: &[KeyDoc] = &[
    key!("enabled", "boolean", "-", "true or false", "Switch SRP on."),
    key!(
        "reflectivity",
        FLOAT,
        "-",
        "[1, 2]",
        "Reflectivity coefficient `C_R` (1 absorbing, 2 mirror)."
    ),
    key!(
        "area_m2",
        FLOAT,
        "m^2",
        "> 0",
        DefaultDoc::Computed("`pi R^2` of the craft's sphere"),
        "Cross-section facing the Sun."
    ),
    key!(
        "pressure_n_m2",
        FLOAT,
        "N/m^2",
        "> 0",
        "Radiation pressure at the craft (default: at 1 AU)."
    ),
    key!(
        "sun_direction_eci",
        V3,
        "-",
        "unit norm (within 1e-6)",
        "Unit vector toward the Sun, ECI."
    ),
    key!(
        "cylindrical_shadow",
        "boolean",
        "-",
        "true or false",
        "Switch the cylindrical Earth shadow on."
    ),
];

const DISTURBANCE_KEYS: &[KeyDoc] = &[
    key!(
        "enabled",
        "boolean",
        "-",
        "true or false",
        "Switch the bounded test disturbance on."
    ),
    key!(
        "seed",
        "integer",
        "-",
        "[0, 2^63)",
        "Seed of the generator (same seed, same disturbance)."
    ),
    key!(
        "bound_mps2",
        FLOAT,
        "m/s^2",
        "> 0",
        "Bound on the disturbance's norm."
    ),
    key!("f_min_hz", FLOAT, "Hz", "> 0", "Lowest frequency."),
    key!(
        "f_max_hz",
        FLOAT,
        "Hz",
        ">= f_min_hz, finite",
        "Highest frequency."
    ),
];

const SIMULATION_KEYS: &[KeyDoc] = &[
    key!(
        "control_period_s",
        FLOAT,
        "s",
        "> 0",
        "Control period (zero-order hold)."
    ),
    key!(
        "duration_s",
        FLOAT,
        "s",
        "> 0",
        DefaultDoc::Computed("`T1 + T2` (PTSMC), 72000.0 (Lyapunov)"),
        "Run length before a timeout."
    ),
    key!(
        "position_tolerance_m",
        FLOAT,
        "m",
        "> 0",
        "Docked when the distance to the docking point is below this..."
    ),
    key!(
        "velocity_tolerance_mps",
        FLOAT,
        "m/s",
        "> 0",
        "...and the relative speed below this; a contact faster than this is a collision."
    ),
    key!(
        "record_every",
        "integer",
        "control steps",
        ">= 1",
        "Record every this many control steps (the first and last instants always)."
    ),
];

const INTEGRATOR_KEYS: &[KeyDoc] = &[
    key!("rtol", FLOAT, "-", "(0, 1)", "Relative tolerance."),
    key!(
        "atol_p_m",
        FLOAT,
        "m",
        "> 0",
        "Absolute tolerance on `p` of both craft."
    ),
    key!(
        "atol_elements",
        FLOAT,
        "- (rad for L)",
        "> 0",
        "Absolute tolerance on `f, g, h, k, L` of both craft."
    ),
    key!(
        "atol_delta_v_mps",
        FLOAT,
        "m/s",
        "> 0",
        "Absolute tolerance on the accumulated control delta-v."
    ),
    key!(
        "h_initial_s",
        FLOAT,
        "s",
        ">= 0 (0 = automatic)",
        "First step."
    ),
    key!("h_min_s", FLOAT, "s", ">= 0", "Smallest step."),
    key!(
        "h_max_s",
        FLOAT,
        "s",
        "> 0, >= h_min_s (inf = no limit)",
        "Largest step."
    ),
    key!(
        "max_steps",
        "integer",
        "-",
        ">= 1",
        "Step attempts (accepted + rejected) allowed per integrator call; the run calls it once per step, so this bounds the rejections of one step."
    ),
    key!("safety", FLOAT, "-", "(0, 1)", "Step-size safety factor."),
    key!(
        "factor_min",
        FLOAT,
        "-",
        "(0, 1)",
        "Smallest ratio new step / old step."
    ),
    key!(
        "factor_max",
        FLOAT,
        "-",
        "> 1, finite",
        "Largest ratio new step / old step."
    ),
    key!(
        "beta",
        FLOAT,
        "-",
        "[0, 0.2]",
        "Lund stabilisation exponent of the PI step control."
    ),
];

const ALLOCATION_KEYS: &[KeyDoc] = &[
    key!(
        "allocator",
        "string",
        "-",
        "\"active_set\", \"clarabel\" or \"simplified\"",
        "The no_std active-set solver (flight software), the clarabel conic solver (reference), or the paper's per-axis closed form (eq 71; no charge balance: its runs warn with their largest charge-balance residual, in summary.json and on stderr)."
    ),
    key!(
        "objective",
        "string",
        "-",
        "\"sum_of_squares\" or \"total_current\"",
        "Minimise `sum (I+^2 + I-^2) + w_g I_g^2` (spreads the current; eq 72 squared) or `sum (I+ + I-) + w_g I_g` (propellant)."
    ),
    key!(
        "chaser_voltage_max_v",
        FLOAT,
        "V",
        ">= 0 (0 = no Coulomb force)",
        "Chaser potential limit `V_c,max`: `|V_c| <= V_c,max` (and `<= min V_th` without a gun)."
    ),
    key!(
        "target_voltage_max_v",
        FLOAT,
        "V",
        ">= 0",
        "Target potential limit `V_t,max`: `|V_t| <= V_t,max`."
    ),
    key!(
        "gun_weight",
        FLOAT,
        "-",
        "> 0",
        "Weight `w_g` of the gun current in the objective."
    ),
    key!(
        "coulomb_model",
        "string",
        "-",
        "\"point\", \"debye\" or \"two_sphere\"",
        "Coulomb model the allocator plans with: point charges in vacuum, Debye-shielded, or two-sphere elastance (MODEL.md section 3)."
    ),
    key!(
        "debye_length_m",
        FLOAT,
        "m",
        "> 0",
        "Debye length `lambda_D` of the plan's model (used by `debye`; ~200 m at GEO)."
    ),
    key!(
        "truth_coulomb_model",
        "string",
        "-",
        "as `coulomb_model`",
        DefaultDoc::Computed("`coulomb_model`"),
        "Coulomb model of the truth dynamics: the force the chaser really feels at the allocated potentials."
    ),
    key!(
        "truth_debye_length_m",
        FLOAT,
        "m",
        "> 0",
        DefaultDoc::Computed("`debye_length_m`"),
        "Debye length of the truth model."
    ),
    key!(
        "final_distance_m",
        FLOAT,
        "m",
        ">= 0",
        "Centre distance inside which `|V_t - V_c|` is brought within `safe_potential_difference_v` before contact (MODEL.md section 11)."
    ),
    key!(
        "safe_potential_difference_v",
        FLOAT,
        "V",
        ">= 0",
        "Largest `|V_t - V_c|` inside `final_distance_m`."
    ),
    key!(
        "final_potentials",
        "string",
        "-",
        "\"zero\" or \"equal\"",
        "Inside `final_distance_m`: both potentials to zero (`V_c = 0`, `|V_t|` within the safe difference; MODEL.md section 11's default), or together at a common potential the allocator chooses (the Coulomb force stays available to the end)."
    ),
    key!(
        "arcing_limit_v",
        FLOAT,
        "V",
        ">= 0",
        "Docking or contact with `|V_t - V_c|` above this is an arcing failure."
    ),
    key!(
        "environment_current_a",
        FLOAT,
        "A",
        "finite",
        "Net positive current `I_env` the chaser collects from the plasma; the allocation balances it."
    ),
];

const GUN_KEYS: &[KeyDoc] = &[
    key!(
        "kind",
        "string",
        "-",
        "\"electron\", \"ion\" or \"none\"",
        "The chaser's charge-control gun (electrons raise the craft's charge, ions lower it)."
    ),
    key!(
        "beam_energy_ev",
        FLOAT,
        "eV",
        "> 0",
        "Beam energy `E_g` (the beam's accelerating voltage): the gun cannot emit against a potential beyond it."
    ),
    key!(
        "current_max_a",
        FLOAT,
        "A",
        "> 0",
        "Maximum gun current `I_g,max`."
    ),
];

const SEARCH_KEYS: &[KeyDoc] = &[
    key!(
        "grid_points",
        "integer",
        "-",
        "3 to 64",
        "Uniform grid points over `[-V_c,lim, V_c,lim]` of the eq 71 (`simplified`) allocator's grid search, used when a potential-difference limit applies; the certified search of the other allocators needs no grid."
    ),
    key!(
        "tolerance_v",
        FLOAT,
        "V",
        "> 0",
        "Width below which the search stops splitting an interval of `V_c` (and its valley refinement stops)."
    ),
];

const ALLOCATION_DOC: &str = "Allocation of the demanded force to the chaser and target potentials, the gun and the thruster currents with least current (MODEL.md section 10), and the potential rules before contact (section 11). Used when `actuator.limit = \"allocated\"`; the defaults are the hybrid demo (`cdock_core::demo::demo_actuation(20e3)`).";

fn serialized<T: Serialize>(value: &T) -> toml::Table {
    // Every spec type serialises to a table; an empty one is a safe fallback.
    toml::Table::try_from(value).unwrap_or_default()
}

/// Every table of the scenario file, parents before children.
#[must_use]
pub fn tables() -> Vec<TableDoc> {
    let craft = |path: &'static str, doc: &'static str| TableDoc {
        path,
        doc,
        keys: &[],
        tables: &["j2", "drag", "srp", "disturbance"],
        defaults: toml::Table::new(),
    };
    let mut out = vec![
        TableDoc {
            path: "",
            doc: "Top level.",
            keys: ROOT_KEYS,
            tables: &[
                "orbit",
                "target",
                "chaser",
                "geometry",
                "controller",
                "actuator",
                "staging",
                "perturbations",
                "simulation",
                "allocation",
            ],
            defaults: toml::Table::new(),
        },
        TableDoc {
            path: "orbit",
            doc: "The target's initial orbit: give `[orbit.classical]` or `[orbit.mee]` (neither: the demo's classical elements).",
            keys: ORBIT_KEYS,
            tables: &["classical", "mee"],
            defaults: serialized(&OrbitSpec::default()),
        },
        TableDoc {
            path: "orbit.classical",
            doc: "Classical elements of the target, angles in degrees.",
            keys: CLASSICAL_KEYS,
            tables: &[],
            defaults: serialized(&ClassicalSpec::default()),
        },
        TableDoc {
            path: "orbit.mee",
            doc: "Modified equinoctial elements of the target (all keys required).",
            keys: MEE_KEYS,
            tables: &[],
            defaults: toml::Table::new(),
        },
        TableDoc {
            path: "target",
            doc: "The target (uncontrolled; it stays on its natural orbit, MODEL.md section 2).",
            keys: TARGET_KEYS,
            tables: &[],
            defaults: serialized(&TargetSpec::default()),
        },
        TableDoc {
            path: "chaser",
            doc: "The chaser's initial state relative to the target and its mass.",
            keys: CHASER_KEYS,
            tables: &[],
            defaults: serialized(&ChaserSpec::default()),
        },
        TableDoc {
            path: "geometry",
            doc: "Spheres, docking point and the reference's approach profile (MODEL.md sections 9, 11).",
            keys: GEOMETRY_KEYS,
            tables: &[],
            defaults: serialized(&GeometrySpec::default()),
        },
        TableDoc {
            path: "controller",
            doc: "The control law.",
            keys: CONTROLLER_KEYS,
            tables: &["ptsmc", "lyapunov"],
            defaults: serialized(&ControllerSpec::default()),
        },
        TableDoc {
            path: "controller.ptsmc",
            doc: "Predefined-time sliding mode controller (MODEL.md sections 8, 9; defaults of section 12).",
            keys: PTSMC_KEYS,
            tables: &[],
            defaults: serialized(&PtsmcSpec::default()),
        },
        TableDoc {
            path: "controller.lyapunov",
            doc: "Lyapunov MEE controller with the right pseudo-inverse of A (MODEL.md section 7).",
            keys: LYAPUNOV_KEYS,
            tables: &[],
            defaults: serialized(&LyapunovSpec::default()),
        },
        TableDoc {
            path: "actuator",
            doc: "The chaser's actuator authority, per axis of the chaser RTN frame.",
            keys: ACTUATOR_KEYS,
            tables: &["thrusters"],
            defaults: serialized(&ActuatorSpec::default()),
        },
        TableDoc {
            path: "actuator.thrusters",
            doc: "Six-axis bipolar electrospray layout (+-R, +-T, +-N; MODEL.md section 4).",
            keys: THRUSTERS_KEYS,
            tables: &[],
            defaults: serialized(&ThrustersSpec::default()),
        },
        TableDoc {
            path: "staging",
            doc: "Stage separations (eq 30, MODEL.md section 5).",
            keys: STAGING_KEYS,
            tables: &[],
            defaults: serialized(&StagingSpec::default()),
        },
        TableDoc {
            path: "perturbations",
            doc: "Perturbations on each craft (RTN accelerations in the Gauss equations, MODEL.md section 2).",
            keys: &[],
            tables: &["target", "chaser"],
            defaults: toml::Table::new(),
        },
    ];
    for (craft_path, j2, drag, srp, dist) in [
        (
            "perturbations.target",
            "perturbations.target.j2",
            "perturbations.target.drag",
            "perturbations.target.srp",
            "perturbations.target.disturbance",
        ),
        (
            "perturbations.chaser",
            "perturbations.chaser.j2",
            "perturbations.chaser.drag",
            "perturbations.chaser.srp",
            "perturbations.chaser.disturbance",
        ),
    ] {
        out.push(craft(craft_path, "The models acting on this craft."));
        out.push(TableDoc {
            path: j2,
            doc: "Earth oblateness (J2).",
            keys: J2_KEYS,
            tables: &[],
            defaults: serialized(&J2Spec::default()),
        });
        out.push(TableDoc {
            path: drag,
            doc: "Drag in an exponential atmosphere rotating with the Earth.",
            keys: DRAG_KEYS,
            tables: &[],
            defaults: serialized(&DragSpec::default()),
        });
        out.push(TableDoc {
            path: srp,
            doc: "Cannonball solar radiation pressure, the Sun at infinity.",
            keys: SRP_KEYS,
            tables: &[],
            defaults: serialized(&SrpSpec::default()),
        });
        out.push(TableDoc {
            path: dist,
            doc: "Seeded, smooth test disturbance in RTN with a guaranteed norm bound.",
            keys: DISTURBANCE_KEYS,
            tables: &[],
            defaults: serialized(&DisturbanceSpec::default()),
        });
    }
    out.push(TableDoc {
        path: "simulation",
        doc: "Run settings and docking tolerances (MODEL.md section 11).",
        keys: SIMULATION_KEYS,
        tables: &["integrator"],
        defaults: serialized(&SimulationSpec::default()),
    });
    out.push(TableDoc {
        path: "simulation.integrator",
        doc: "Adaptive DOPRI5 settings for the 13-element state (both MEE sets and the delta-v).",
        keys: INTEGRATOR_KEYS,
        tables: &[],
        defaults: serialized(&IntegratorSpec::default()),
    });
    out.push(TableDoc {
        path: "allocation",
        doc: ALLOCATION_DOC,
        keys: ALLOCATION_KEYS,
        tables: &["gun", "search"],
        defaults: serialized(&AllocationSpec::default()),
    });
    out.push(TableDoc {
        path: "allocation.gun",
        doc: "The chaser's charge-control gun (MODEL.md section 6).",
        keys: GUN_KEYS,
        tables: &[],
        defaults: serialized(&GunSpec::default()),
    });
    out.push(TableDoc {
        path: "allocation.search",
        doc: "The outer search over the chaser potential `V_c`: a branch and bound over the segments between breakpoints, proved optimal within 1e-7 relative by lower bounds from each solve's multipliers (warm-started from the previous control step).",
        keys: SEARCH_KEYS,
        tables: &[],
        defaults: serialized(&SearchSpec::default()),
    });
    out
}

/// The table at `path`, if it exists.
#[must_use]
pub fn table(path: &str) -> Option<TableDoc> {
    tables().into_iter().find(|t| t.path == path)
}

/// The documentation of the key at dotted `path` (e.g. `orbit.classical.e`), if it is one.
#[must_use]
pub fn key(path: &str) -> Option<(TableDoc, &'static KeyDoc)> {
    let (parent, name) = path.rsplit_once('.').unwrap_or(("", path));
    let t = table(parent)?;
    let k = t.key(name)?;
    Some((t, k))
}

/// The type, unit and range of the key at `path`, as an "expected" text.
#[must_use]
pub fn expected_text(path: &str) -> Option<String> {
    key(path).map(|(_, k)| {
        if k.unit == "-" {
            format!("{}, {}", k.ty, k.range)
        } else {
            format!("{} in {}, {}", k.ty, k.unit, k.range)
        }
    })
}

/// Markdown reference of every key, as `docs/scenario.md` includes it between its
/// markers.
#[must_use]
pub fn reference_markdown() -> String {
    let mut s = String::new();
    for t in tables() {
        let header = if t.path.is_empty() {
            "Top level".to_owned()
        } else {
            format!("`[{}]`", t.path)
        };
        s.push_str(&format!("### {header}\n\n{}\n\n", t.doc));
        if !t.tables.is_empty() {
            let subs: Vec<String> = t
                .tables
                .iter()
                .map(|n| {
                    if t.path.is_empty() {
                        format!("`[{n}]`")
                    } else {
                        format!("`[{}.{n}]`", t.path)
                    }
                })
                .collect();
            s.push_str(&format!("Sub-tables: {}.\n\n", subs.join(", ")));
        }
        if !t.keys.is_empty() {
            s.push_str("| key | type | unit | default | allowed | meaning |\n");
            s.push_str("|---|---|---|---|---|---|\n");
            for k in t.keys {
                s.push_str(&format!(
                    "| `{}` | {} | {} | {} | {} | {} |\n",
                    k.name,
                    k.ty,
                    k.unit,
                    escape_cell(&t.default_text(k)),
                    escape_cell(k.range),
                    escape_cell(k.doc)
                ));
            }
            s.push('\n');
        }
    }
    s
}

fn escape_cell(text: &str) -> String {
    text.replace('|', "\\|")
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::de::{self, Deserializer, Visitor};

    /// A deserializer that records the field names serde asks for and then fails: the
    /// serde side of each table's key list.
    struct Fields(Vec<&'static str>);

    #[derive(Debug)]
    struct Stop;
    impl core::fmt::Display for Stop {
        fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
            f.write_str("stop")
        }
    }
    impl std::error::Error for Stop {}
    impl de::Error for Stop {
        fn custom<T: core::fmt::Display>(_: T) -> Self {
            Stop
        }
    }

    impl<'de> Deserializer<'de> for &mut Fields {
        type Error = Stop;
        fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Stop> {
            Err(Stop)
        }
        fn deserialize_struct<V: Visitor<'de>>(
            self,
            _: &'static str,
            fields: &'static [&'static str],
            _: V,
        ) -> Result<V::Value, Stop> {
            self.0 = fields.to_vec();
            Err(Stop)
        }
        serde::forward_to_deserialize_any! {
            bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes
            byte_buf option unit unit_struct newtype_struct seq tuple tuple_struct map enum
            identifier ignored_any
        }
    }

    fn fields<T: for<'de> Deserialize<'de>>() -> Vec<&'static str> {
        let mut f = Fields(Vec::new());
        let _ = T::deserialize(&mut f);
        let mut v = f.0;
        v.sort_unstable();
        v
    }

    fn documented(path: &str) -> Vec<&'static str> {
        let t = table(path).unwrap();
        let mut v: Vec<&str> = t
            .keys
            .iter()
            .map(|k| k.name)
            .chain(t.tables.iter().copied())
            .collect();
        v.sort_unstable();
        v
    }

    #[test]
    fn documented_keys_are_exactly_the_serde_fields() {
        let cases: Vec<(&str, Vec<&str>)> = vec![
            ("", fields::<Scenario>()),
            ("orbit", fields::<OrbitSpec>()),
            ("orbit.classical", fields::<ClassicalSpec>()),
            ("orbit.mee", fields::<MeeSpec>()),
            ("target", fields::<TargetSpec>()),
            ("chaser", fields::<ChaserSpec>()),
            ("geometry", fields::<GeometrySpec>()),
            ("controller", fields::<ControllerSpec>()),
            ("controller.ptsmc", fields::<PtsmcSpec>()),
            ("controller.lyapunov", fields::<LyapunovSpec>()),
            ("actuator", fields::<ActuatorSpec>()),
            ("actuator.thrusters", fields::<ThrustersSpec>()),
            ("staging", fields::<StagingSpec>()),
            ("perturbations", fields::<PerturbationsSpec>()),
            ("perturbations.target", fields::<CraftPerturbationsSpec>()),
            ("perturbations.chaser", fields::<CraftPerturbationsSpec>()),
            ("perturbations.target.j2", fields::<J2Spec>()),
            ("perturbations.chaser.j2", fields::<J2Spec>()),
            ("perturbations.target.drag", fields::<DragSpec>()),
            ("perturbations.chaser.drag", fields::<DragSpec>()),
            ("perturbations.target.srp", fields::<SrpSpec>()),
            ("perturbations.chaser.srp", fields::<SrpSpec>()),
            (
                "perturbations.target.disturbance",
                fields::<DisturbanceSpec>(),
            ),
            (
                "perturbations.chaser.disturbance",
                fields::<DisturbanceSpec>(),
            ),
            ("simulation", fields::<SimulationSpec>()),
            ("simulation.integrator", fields::<IntegratorSpec>()),
            ("allocation", fields::<AllocationSpec>()),
            ("allocation.gun", fields::<GunSpec>()),
            ("allocation.search", fields::<SearchSpec>()),
        ];
        for (path, serde_fields) in &cases {
            assert_eq!(&documented(path), serde_fields, "table [{path}]");
        }
        // Every documented table is covered above (plus the reserved allocation table).
        let covered: Vec<&str> = cases
            .iter()
            .map(|(p, _)| *p)
            .chain(["allocation"])
            .collect();
        for t in tables() {
            assert!(
                covered.contains(&t.path),
                "table [{}] is not checked",
                t.path
            );
        }
    }

    #[test]
    fn every_value_default_is_present_and_of_the_documented_type() {
        for t in tables() {
            for k in t.keys {
                if k.default != DefaultDoc::Value {
                    continue;
                }
                let v = t
                    .defaults
                    .get(k.name)
                    .unwrap_or_else(|| panic!("[{}] {} has no default", t.path, k.name));
                let ty = match v {
                    toml::Value::Float(_) => "float".to_owned(),
                    toml::Value::Integer(_) => "integer".to_owned(),
                    toml::Value::Boolean(_) => "boolean".to_owned(),
                    toml::Value::String(_) => "string".to_owned(),
                    toml::Value::Array(a) => format!("array of {} floats", a.len()),
                    other => other.type_str().to_owned(),
                };
                assert_eq!(ty, k.ty, "[{}] {}", t.path, k.name);
            }
        }
    }

    #[test]
    fn floats_are_written_so_that_toml_reads_them_back_as_floats() {
        for x in [
            0.0,
            1.0,
            36_000.0,
            42_164e3,
            1e-13,
            0.45,
            3.986_004_418e14,
            f64::INFINITY,
        ] {
            let s = format_float(x);
            let v: toml::Table = toml::from_str(&format!("x = {s}")).unwrap();
            assert_eq!(v["x"].as_float(), Some(x), "{s}");
        }
    }
}
