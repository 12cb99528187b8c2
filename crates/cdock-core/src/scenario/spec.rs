//! The scenario file's tables, each declared once with its keys' defaults, units, ranges
//! and docs ([`crate::param`]).
//!
//! Every table refuses unknown keys and gives a left-out key its default; the defaults are
//! the paper's system, the hybrid docking of docs/model.md section 12 with allocated
//! actuation ([`crate::demo::hybrid`], the built-in scenario `scenarios/hybrid.toml`), so an
//! empty file is that; the per-axis idealisation (`scenarios/per_axis.toml`,
//! [`crate::demo::demo`]) sets `[actuator] limit = "thrusters"`. Keys whose default depends on other keys
//! are `Option`s (absent = computed, see the key's documentation); keys that only matter for
//! one choice (a glide duration, a fixed separation direction) are `Option`s that the build
//! step requires when that choice is made.
//!
//! [`tables`] walks the declarations from [`Scenario`] down; `cdock keys` prints it and
//! `docs/scenario.md` is checked against it.

use serde::{Deserialize, Serialize};

use crate::constants::MU_EARTH_M3_S2;
pub use crate::param::format_float;
use crate::param::{DefaultKind, Field, Range, Table, TableInfo, choice, settings};

use DefaultKind::{Computed, Required, Value};

pub use crate::charging::{
    CraftPlasmaSettings as CraftPlasmaSpec, PlasmaPreset, PlasmaSettings as PlasmaSpec,
};
pub use crate::control::lyapunov::LYAPUNOV_DEFAULT_TIME_CONSTANT_S;
pub use crate::control::lyapunov::LyapunovSettings as LyapunovSpec;
/// The tables that configure one physics model are declared next to it; their scenario
/// names stay here.
pub use crate::control::ptsmc::PtsmcSettings as PtsmcSpec;
pub use crate::perturbation::AtmosphereKind;
pub use crate::perturbation::DisturbanceSettings as DisturbanceSpec;
pub use crate::perturbation::DragSettings as DragSpec;
pub use crate::perturbation::J2Settings as J2Spec;
pub use crate::perturbation::SrpSettings as SrpSpec;
pub use crate::sim::TargetReaction;
pub use crate::sim::{
    IntegratorSettings as IntegratorSpec, LYAPUNOV_DEFAULT_DURATION_S,
    SimulationSettings as SimulationSpec,
};
pub use crate::staging::DEFAULT_STAGE_INTERVAL_S;
pub use crate::staging::DirectionKind;
pub use crate::staging::StagingSettings as StagingSpec;
pub use crate::thruster::GunChoice;
pub use crate::thruster::GunSettings as GunSpec;
pub use crate::uncertainty::UncertaintySettings as UncertaintySpec;

/// Not numeric: serde or the owner checks it.
const fn choice(text: &'static str) -> Range {
    Range::choice(text)
}

settings! {
    /// Top level.
    pub struct Scenario {
        /// Scenario name; `cdock run` writes to `results/<name>` by default.
        name: Option<String> = None; "-", choice("1 to 200 bytes; letters, digits, `-`, `_`, `.`; not starting with `.`"), Computed("the file name's stem"),
        /// Free text.
        description: Option<String> = None; "-", choice("any"), Computed("none"),
    }
    tables {
        /// The target's orbit.
        orbit: OrbitSpec,
        /// Target properties.
        target: TargetSpec,
        /// Chaser initial state and mass.
        chaser: ChaserSpec,
        /// Spheres, docking point and approach.
        geometry: GeometrySpec,
        /// Control law and gains.
        controller: ControllerSpec,
        /// Actuator authority.
        actuator: ActuatorSpec,
        /// Stage separations.
        staging: StagingSpec,
        /// Perturbations on both craft.
        perturbations: PerturbationsSpec,
        /// Run settings.
        simulation: SimulationSpec,
        /// Allocation of the demand to voltages and currents (used with
        /// `actuator.limit = "allocated"`).
        allocation: AllocationSpec,
        /// The space environment of both craft.
        environment: EnvironmentSpec,
        /// What the controller and the allocator do not know: navigation, potential-sensing and actuator errors (absent: they know the truth).
        uncertainty: Option<UncertaintySpec>,
    }
}

settings! {
    /// The target's initial orbit: give `[orbit.classical]` or `[orbit.mee]` (neither: the demo's classical elements).
    pub struct OrbitSpec {
        /// Gravitational parameter of the truth model (and default of every other `mu_m3_s2`).
        mu_m3_s2: f64 = MU_EARTH_M3_S2; "m^3/s^2", Range::POSITIVE, Value,
    }
    tables {
        /// Classical elements of the target.
        classical: Option<ClassicalSpec>,
        /// Modified equinoctial elements of the target.
        mee: Option<MeeSpec>,
    }
}

settings! {
    /// Classical elements of the target, angles in degrees.
    #[derive(Copy)]
    pub struct ClassicalSpec {
        /// Semi-major axis of the target.
        a_m: f64 = 42_164e3; "m", Range::POSITIVE, Value,
        /// Eccentricity (closed orbits only).
        e: f64 = 0.0; "-", Range::new("[0, 1)", |x| (0.0..1.0).contains(&x)), Value,
        /// Inclination (MEE are singular at 180 deg).
        inclination_deg: f64 = 0.05; "deg", Range::new("[0, 180)", |x| (0.0..180.0).contains(&x)), Value,
        /// Right ascension of the ascending node.
        raan_deg: f64 = 0.0; "deg", Range::FINITE, Value,
        /// Argument of periapsis.
        argp_deg: f64 = 0.0; "deg", Range::FINITE, Value,
        /// True anomaly at the start.
        true_anomaly_deg: f64 = 0.0; "deg", Range::FINITE, Value,
    }
}

settings! {
    /// Modified equinoctial elements of the target (all keys required).
    #[required]
    #[derive(Copy)]
    pub struct MeeSpec {
        /// Semi-latus rectum.
        p_m: f64 = 0.0; "m", Range::POSITIVE, Required,
        /// `e cos(argp + RAAN)`.
        f: f64 = 0.0; "-", Range::FINITE.described("f^2 + g^2 < 1"), Required,
        /// `e sin(argp + RAAN)`.
        g: f64 = 0.0; "-", Range::FINITE.described("f^2 + g^2 < 1"), Required,
        /// `tan(i/2) cos RAAN`.
        h: f64 = 0.0; "-", Range::FINITE, Required,
        /// `tan(i/2) sin RAAN`.
        k: f64 = 0.0; "-", Range::FINITE, Required,
        /// True longitude.
        l_deg: f64 = 0.0; "deg", Range::FINITE, Required,
    }
}

settings! {
    /// The target (uncontrolled: it stays on its natural orbit, or with `reaction = "free"` feels the Coulomb reaction, docs/model.md section 2).
    #[derive(Copy)]
    pub struct TargetSpec {
        /// Target mass (the target's drag and SRP, and the Coulomb reaction with `reaction = "free"`); always checked.
        mass_kg: f64 = 150.0; "kg", Range::POSITIVE, Value,
        /// The Coulomb reaction on the target (allocated actuation): `cancelled` (the paper's assumption: the target cancels it and keeps its natural orbit) or `free` (it feels `-F` with its mass, so the relative Coulomb acceleration is `F (1/m_c + 1/m_t)`).
        reaction: TargetReaction = TargetReaction::Cancelled; "-", choice("\"cancelled\" or \"free\""), Value,
    }
    tables {
        /// The target's charge-control guns: in a plasma (`[environment.plasma]`) they drive the current that holds the commanded `V_t` against the plasma's, within their limit; where they cannot, the target floats off the command. Without a plasma `V_t` is the commanded one and the guns are not used.
        gun: crate::charging::HoldingGunSettings,
    }
}

settings! {
    /// The chaser's initial state relative to the target and its mass.
    #[derive(Copy)]
    pub struct ChaserSpec {
        /// Initial chaser position relative to the target, target LVLH (radial, transverse, normal).
        offset_lvlh_m: [f64; 3] = crate::demo::DEMO_OFFSET_LVLH_M; "m", Range::FINITE.described("finite; centre distance > R_t + R_c"), Value,
        /// Initial chaser velocity relative to the target, seen in the rotating LVLH frame.
        velocity_lvlh_mps: [f64; 3] = [0.0; 3]; "m/s", Range::FINITE.described("finite"), Value,
        /// Initial chaser mass `m_0`, stages included.
        mass_kg: f64 = 150.0; "kg", Range::POSITIVE, Value,
    }
}

settings! {
    /// Spheres, docking point and the reference's approach profile (docs/model.md sections 9, 11).
    #[derive(Copy)]
    pub struct GeometrySpec {
        /// Target sphere radius `R_t`.
        radius_target_m: f64 = 1.0; "m", Range::POSITIVE, Value,
        /// Chaser sphere radius `R_c`.
        radius_chaser_m: f64 = 1.0; "m", Range::POSITIVE, Value,
        /// Gap between the spheres at the docking point (docking point at `R_t + R_c + margin` along the axis).
        margin_m: f64 = 0.5; "m", Range::NON_NEGATIVE, Value,
        /// Docking axis from the target's centre, target LVLH (`[0, -1, 0]`: from behind on V-bar).
        docking_axis_lvlh: [f64; 3] = [0.0, -1.0, 0.0]; "-", Range::FINITE.described("finite, non-zero (normalised)"), Value,
        /// Reference profile: hold the docking point, or a minimum-jerk glide to it.
        approach: ApproachKind = ApproachKind::Hold; "-", choice("\"hold\" or \"glide\""), Value,
        /// Duration of the glide.
        glide_duration_s: Option<f64> = None; "s", Range::POSITIVE, Computed("required for `approach = \"glide\"`"),
        /// Start point of the glide, target LVLH.
        glide_start_lvlh_m: Option<[f64; 3]> = None; "m", Range::FINITE.described("finite"), Computed("`chaser.offset_lvlh_m`"),
    }
}

settings! {
    /// The control law.
    #[derive(Copy)]
    pub struct ControllerSpec {
        /// Control law; only its table (`[controller.ptsmc]` or `[controller.lyapunov]`) is used.
        kind: ControllerKind = ControllerKind::Ptsmc; "-", choice("\"ptsmc\" or \"lyapunov\""), Value,
    }
    tables {
        /// PTSMC parameters.
        ptsmc: PtsmcSpec,
        /// Lyapunov parameters.
        lyapunov: LyapunovSpec,
    }
}

settings! {
    /// The chaser's actuator authority, per axis of the chaser RTN frame.
    pub struct ActuatorSpec {
        /// Ideal actuator without limit, ideal actuator with the per-axis limit `force_max_n`, the limit derived from `[actuator.thrusters]` (a clipped command is reported as saturation), or allocated actuation: the `[allocation]` allocator turns the demand into potentials and the currents of every emitter of `[actuator.thrusters]`, and the chaser feels the allocated Coulomb force and thrust (a demand beyond its reach is reported as saturation).
        limit: LimitKind = LimitKind::Allocated; "-", choice("\"none\", \"force\", \"thrusters\" or \"allocated\""), Value,
        /// Per-axis force limit, chaser RTN.
        force_max_n: Option<[f64; 3]> = None; "N", Range::POSITIVE.described("each > 0"), Computed("required for `limit = \"force\"`"),
    }
    tables {
        /// Electrospray thrusters (used for `limit = "thrusters"` and allocated runs).
        thrusters: ThrustersSpec,
    }
}

settings! {
    /// Six-axis bipolar electrospray layout (+-R, +-T, +-N; docs/model.md section 4).
    pub struct ThrustersSpec {
        /// Maximum current of one emitter `I_max`.
        current_max_a: f64 = 0.5e-3; "A", Range::POSITIVE, Value,
        /// Extraction voltage `V_th`.
        v_th_v: f64 = 1_500.0; "V", Range::POSITIVE, Value,
        /// Specific charge `q/m` of the propellant ions.
        q_over_m_c_per_kg: f64 = 5e5; "C/kg", Range::POSITIVE, Value,
        /// Chaser potential `V_c` at which the per-axis authority (one emitter at `I_max`, boosted polarity) is evaluated; 0 = thrusters only. Not used by allocated runs (the allocator chooses `V_c`).
        chaser_voltage_v: f64 = crate::demo::DEMO_CHASER_VOLTAGE_V; "V", Range::FINITE.described("finite"), Value,
        /// Thrust direction of each emitter, chaser body frame (= chaser RTN); all share `v_th_v` and `q_over_m_c_per_kg`. Used by allocated runs (the per-axis limit assumes the six-axis layout).
        directions_body: Option<Vec<[f64; 3]>> = None; "-", Range::FINITE.described("1 to 12 unit vectors"), Computed("six-axis: +R, -R, +T, -T, +N, -N"),
        /// Maximum current `I_max` of each emitter, in layout order (allocated runs).
        currents_max_a: Option<Vec<f64>> = None; "A", Range::POSITIVE.described("each > 0; one per emitter"), Computed("`current_max_a` for every emitter"),
    }
}

settings! {
    /// Allocation of the demanded force to the chaser and target potentials, the gun and the thruster currents with least current (docs/model.md section 10), and the potential rules before contact (section 11). Used when `actuator.limit = "allocated"`; the defaults are the hybrid demo (`cdock_core::demo::demo_actuation(20e3)`).
    #[derive(Copy)]
    pub struct AllocationSpec {
        /// The no_std active-set solver (flight software), the clarabel conic solver (reference), or the paper's per-axis closed form (eq 71; no charge balance: its runs warn with their largest charge-balance residual, in summary.json and on stderr).
        allocator: AllocatorChoice = AllocatorChoice::ActiveSet; "-", choice("\"active_set\", \"clarabel\" or \"simplified\""), Value,
        /// Minimise `sum (I+^2 + I-^2) + w_g I_g^2` (spreads the current; eq 72 squared) or `sum (I+ + I-) + w_g I_g` (propellant).
        objective: crate::allocation::Objective = crate::allocation::Objective::SumOfSquares; "-", choice("\"sum_of_squares\" or \"total_current\""), Value,
        /// Chaser potential limit `V_c,max`: `|V_c| <= V_c,max` (and `<= min V_th` without a gun).
        chaser_voltage_max_v: f64 = crate::demo::DEMO_VOLTAGE_MAX_V; "V", Range::NON_NEGATIVE.described(">= 0 (0 = no Coulomb force)"), Value,
        /// Target potential limit `V_t,max`: `|V_t| <= V_t,max`.
        target_voltage_max_v: f64 = crate::demo::DEMO_VOLTAGE_MAX_V; "V", Range::NON_NEGATIVE, Value,
        /// Weight `w_g` of the gun current in the objective.
        gun_weight: f64 = crate::allocation::DEFAULT_GUN_WEIGHT; "-", Range::POSITIVE, Value,
        /// Coulomb model the allocator plans with: point charges in vacuum, Debye-shielded, or two-sphere elastance (docs/model.md section 3).
        coulomb_model: CoulombChoice = CoulombChoice::Debye; "-", choice("\"point\", \"debye\" or \"two_sphere\""), Value,
        /// Debye length `lambda_D` of the plan's model (used by `debye`; ~200 m at GEO).
        debye_length_m: f64 = crate::demo::DEMO_DEBYE_LENGTH_M; "m", Range::POSITIVE, Value,
        /// Coulomb model of the truth dynamics: the force the chaser really feels at the allocated potentials.
        truth_coulomb_model: Option<CoulombChoice> = None; "-", choice("as `coulomb_model`"), Computed("`coulomb_model`"),
        /// Debye length of the truth model.
        truth_debye_length_m: Option<f64> = None; "m", Range::POSITIVE, Computed("`debye_length_m`"),
        /// Centre distance inside which `|V_t - V_c|` is brought within `safe_potential_difference_v` before contact (docs/model.md section 11).
        final_distance_m: f64 = crate::demo::DEMO_FINAL_DISTANCE_M; "m", Range::NON_NEGATIVE, Value,
        /// Largest `|V_t - V_c|` inside `final_distance_m`.
        safe_potential_difference_v: f64 = 0.0; "V", Range::NON_NEGATIVE, Value,
        /// Inside `final_distance_m`: both potentials to zero (`V_c = 0`, `|V_t|` within the safe difference; docs/model.md section 11's default), or together at a common potential the allocator chooses (the Coulomb force stays available to the end).
        final_potentials: crate::onboard::FinalPotentials = crate::onboard::FinalPotentials::Zero; "-", choice("\"zero\" or \"equal\""), Value,
        /// Docking or contact with `|V_t - V_c|` above this is an arcing failure.
        arcing_limit_v: f64 = crate::demo::DEMO_ARCING_LIMIT_V; "V", Range::NON_NEGATIVE, Value,
        /// Net positive current `I_env` the chaser collects from the plasma; the allocation balances it.
        environment_current_a: f64 = 0.0; "A", Range::FINITE.described("finite"), Value,
    }
    tables {
        /// The chaser's charge-control gun.
        gun: GunSpec,
        /// The outer search over `V_c`.
        search: crate::allocation::SearchSettings,
    }
}

settings! {
    /// The space environment of both craft (issue 13).
    #[derive(Copy)]
    pub struct EnvironmentSpec {}
    tables {
        /// The plasma: its currents set each craft's potential.
        plasma: PlasmaSpec,
    }
}

settings! {
    /// Perturbations on each craft (RTN accelerations in the Gauss equations, docs/model.md section 2).
    #[derive(Copy)]
    pub struct PerturbationsSpec {}
    tables {
        /// On the target.
        target: CraftPerturbationsSpec,
        /// On the chaser.
        chaser: CraftPerturbationsSpec,
    }
}

settings! {
    /// The models acting on this craft.
    #[derive(Copy)]
    pub struct CraftPerturbationsSpec {}
    tables {
        /// Earth oblateness.
        j2: J2Spec,
        /// Atmospheric drag.
        drag: DragSpec,
        /// Solar radiation pressure.
        srp: SrpSpec,
        /// Bounded test disturbance.
        disturbance: DisturbanceSpec,
    }
}

// ---------------------------------------------------------------------------------------
// String choices.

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

/// Which control law runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ControllerKind {
    /// Predefined-time sliding mode (eq 47, docs/model.md section 9).
    #[default]
    Ptsmc,
    /// Lyapunov MEE law (eq 33, docs/model.md section 7).
    Lyapunov,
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
    /// thrust, and the allocator's reach is the limit (docs/model.md section 10).
    Allocated,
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

choice!(
    ApproachKind,
    ControllerKind,
    LimitKind,
    AllocatorChoice,
    CoulombChoice,
);

// ---------------------------------------------------------------------------------------
// Documentation of every key, read from the declarations above.

/// The documentation of one table (see [`TableInfo`]).
pub type TableDoc = TableInfo;
/// The documentation of one key (see [`Field`]).
pub type KeyDoc = Field;
/// Where a key's default comes from (see [`DefaultKind`]).
pub type DefaultDoc = DefaultKind;

/// Every table of the scenario file, parents before children, walked from [`Scenario`].
#[must_use]
pub fn tables() -> Vec<TableInfo> {
    let mut out = Vec::new();
    <Scenario as Table>::walk("", &mut out);
    out
}

/// The table at `path`, if it exists.
#[must_use]
pub fn table(path: &str) -> Option<TableInfo> {
    tables().into_iter().find(|t| t.path == path)
}

/// The documentation of the key at dotted `path` (e.g. `orbit.classical.e`), if it is one.
#[must_use]
pub fn key(path: &str) -> Option<(TableInfo, &'static Field)> {
    let (parent, name) = path.rsplit_once('.').unwrap_or(("", path));
    let t = table(parent)?;
    let k = t.key(name)?;
    Some((t, k))
}

/// The type, unit and range of the key at `path`, as an "expected" text.
#[must_use]
pub fn expected_text(path: &str) -> Option<String> {
    key(path).map(|(_, k)| k.expected())
}

/// Markdown reference of every key, as `docs/scenario.md` includes it between its
/// markers.
#[must_use]
pub fn reference_markdown() -> String {
    crate::param::markdown(&tables())
}
