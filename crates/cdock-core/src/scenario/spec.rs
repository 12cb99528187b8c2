//! The scenario file's tables, each declared once with its keys' defaults, units, ranges
//! and docs ([`crate::param`]).
//!
//! Every table refuses unknown keys and gives a left-out key its default; the defaults are
//! the MODEL.md section 12 demo with the per-axis authority ([`crate::demo::demo`],
//! `scenarios/per_axis.toml`), so an empty file is that; the hybrid docking (the built-in
//! scenario, `scenarios/hybrid.toml`) adds `[actuator] limit = "allocated"`, whose
//! `[allocation]` defaults are the hybrid demo's. Keys whose default depends on other keys
//! are `Option`s (absent = computed, see the key's documentation); keys that only matter for
//! one choice (a glide duration, a fixed separation direction) are `Option`s that the build
//! step requires when that choice is made.
//!
//! [`tables`] walks the declarations from [`Scenario`] down; `cdock keys` prints it and
//! `docs/scenario.md` is checked against it.

use serde::{Deserialize, Serialize};

use crate::constants::{J2_EARTH, MU_EARTH_M3_S2, OMEGA_EARTH_RAD_S, R_EARTH_M, SRP_1AU_N_M2};
use crate::param::{DefaultKind, Field, Range, Settings, Table, TableInfo, choice, settings};

use DefaultKind::{Computed, Required, Value};

/// `> 0`, possibly infinite (`inf` = no limit).
const POSITIVE_OR_INF: Range = Range::new("> 0, >= h_min_s (inf = no limit)", |x| x > 0.0);
/// `(0, 1)`.
const UNIT_OPEN: Range = Range::new("(0, 1)", |x| x > 0.0 && x < 1.0);
/// `>= 1`.
const AT_LEAST_ONE: Range = Range::new(">= 1", |x| x.is_finite() && x >= 1.0);
/// Exponent `q` of `Phi`: positive (the `<= 1/m` part is checked with `m`).
const Q_EXPONENT: Range = Range::POSITIVE;
/// Not numeric: serde or the owner checks it.
const fn choice(text: &'static str) -> Range {
    Range::choice(text)
}

settings! {
    /// Top level.
    pub struct Scenario {
        /// Scenario name; `cdock run` writes to `results/<name>` by default.
        name: Option<String> = None; "-", choice("non-empty; letters, digits, `-`, `_`, `.`"), Computed("the file name's stem"),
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

/// Modified equinoctial elements of the target (all keys required).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct MeeSpec {
    /// Semi-latus rectum, m.
    pub p_m: f64,
    /// `e cos(argp + RAAN)`.
    pub f: f64,
    /// `e sin(argp + RAAN)`.
    pub g: f64,
    /// `tan(i/2) cos RAAN`.
    pub h: f64,
    /// `tan(i/2) sin RAAN`.
    pub k: f64,
    /// True longitude, deg.
    pub l_deg: f64,
}

/// The keys of [`MeeSpec`], written by hand: every one is required, so the table has no
/// `Default` for serde to fill.
const MEE_FIELDS: &[Field] = &[
    mee_field("p_m", "m", Range::POSITIVE, "Semi-latus rectum."),
    mee_field(
        "f",
        "-",
        Range::FINITE.described("f^2 + g^2 < 1"),
        "`e cos(argp + RAAN)`.",
    ),
    mee_field(
        "g",
        "-",
        Range::FINITE.described("f^2 + g^2 < 1"),
        "`e sin(argp + RAAN)`.",
    ),
    mee_field("h", "-", Range::FINITE, "`tan(i/2) cos RAAN`."),
    mee_field("k", "-", Range::FINITE, "`tan(i/2) sin RAAN`."),
    mee_field("l_deg", "deg", Range::FINITE, "True longitude."),
];

const fn mee_field(
    key: &'static str,
    unit: &'static str,
    range: Range,
    doc: &'static str,
) -> Field {
    Field {
        key,
        ty: "float",
        unit,
        range,
        default: Required,
        doc,
    }
}

impl Settings for MeeSpec {
    const DOC: &'static str = "Modified equinoctial elements of the target (all keys required).";
    const FIELDS: &'static [Field] = MEE_FIELDS;
    const TABLES: &'static [&'static str] = &[];

    fn validate(&self) -> Result<(), crate::error::BadParameter> {
        let values = [self.p_m, self.f, self.g, self.h, self.k, self.l_deg];
        MEE_FIELDS
            .iter()
            .zip(values)
            .try_for_each(|(f, v)| crate::param::CheckValue::check(&v, f))
    }
}

impl Table for MeeSpec {
    fn walk(path: &str, out: &mut Vec<TableInfo>) {
        let mut t = TableInfo::of::<Self>(path);
        t.defaults = toml::Table::new();
        out.push(t);
    }
    fn first_invalid(&self, path: &str) -> Option<(String, crate::error::BadParameter)> {
        self.validate()
            .err()
            .map(|e| (crate::param::join(path, e.name), e))
    }
}

settings! {
    /// The target (uncontrolled; it stays on its natural orbit, MODEL.md section 2).
    #[derive(Copy)]
    pub struct TargetSpec {
        /// Target mass (used only by the target's drag and SRP).
        mass_kg: f64 = 150.0; "kg", Range::POSITIVE, Value,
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
    /// Spheres, docking point and the reference's approach profile (MODEL.md sections 9, 11).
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
    /// Predefined-time sliding mode controller (MODEL.md sections 8, 9; defaults of section 12).
    #[derive(Copy)]
    pub struct PtsmcSpec {
        /// Predefined time of the sliding phase `T1`.
        t1_s: f64 = crate::demo::DEMO_T_S; "s", Range::POSITIVE, Value,
        /// Predefined time of the reaching phase `T2`.
        t2_s: f64 = crate::demo::DEMO_T_S; "s", Range::POSITIVE, Value,
        /// Exponent `m1` of `Phi_1`.
        m1: f64 = 1.0; "-", AT_LEAST_ONE, Value,
        /// Exponent `q1` of `Phi_1`.
        q1: f64 = 0.45; "-", Q_EXPONENT.described("(0, 1/m1]; m1 q1 <= 1/2 keeps the control bounded"), Value,
        /// Exponent `m2` of `Phi_2`.
        m2: f64 = 1.0; "-", AT_LEAST_ONE, Value,
        /// Exponent `q2` of `Phi_2`.
        q2: f64 = 0.8; "-", Q_EXPONENT.described("(0, 1/m2]"), Value,
        /// Length scale `L`: position errors are divided by it before `Phi_1`.
        length_scale_m: Option<f64> = None; "m", Range::POSITIVE, Computed("initial distance to the docking point"),
        /// Time scale `tau`: `Phi_2` acts on `z = tau sigma`.
        time_scale_s: Option<f64> = None; "s", Range::POSITIVE, Computed("`m1 q1 T1 / e`"),
        /// Switching gain `gamma`: the bound on the matched disturbance.
        gamma_mps2: f64 = 1e-8; "m/s^2", Range::NON_NEGATIVE, Value,
        /// Boundary layer `eps_b` of the switching term, in `z` (0 = pure sign).
        boundary_layer: f64 = 0.01; "-", Range::NON_NEGATIVE, Value,
        /// Radius (scaled) of the ball in which `Phi` is linear (regularisation).
        phi_radius: f64 = 1e-4; "-", Range::NON_NEGATIVE, Value,
        /// Gravitational parameter of the controller's model.
        mu_m3_s2: Option<f64> = None; "m^3/s^2", Range::POSITIVE, Computed("`orbit.mu_m3_s2`"),
    }
}

/// Default time constant of the Lyapunov law when no gains are given, s.
pub const LYAPUNOV_DEFAULT_TIME_CONSTANT_S: f64 = 2_000.0;

settings! {
    /// Lyapunov MEE controller with the right pseudo-inverse of A (MODEL.md section 7).
    #[derive(Copy)]
    pub struct LyapunovSpec {
        /// One time constant for all six elements: `P^-1 = I / time_constant_s`. Give this or `gains_per_s`.
        time_constant_s: Option<f64> = None; "s", Range::POSITIVE, Computed("2000.0 when `gains_per_s` is absent"),
        /// Diagonal of `P^-1` for `(p, f, g, h, k, L)`.
        gains_per_s: Option<[f64; 6]> = None; "1/s", Range::POSITIVE.described("each > 0"), Computed("from `time_constant_s`"),
        /// Gravitational parameter of the controller's model.
        mu_m3_s2: Option<f64> = None; "m^3/s^2", Range::POSITIVE, Computed("`orbit.mu_m3_s2`"),
    }
}

settings! {
    /// The chaser's actuator authority, per axis of the chaser RTN frame.
    pub struct ActuatorSpec {
        /// Ideal actuator without limit, ideal actuator with the per-axis limit `force_max_n`, the limit derived from `[actuator.thrusters]` (a clipped command is reported as saturation), or allocated actuation: the `[allocation]` allocator turns the demand into potentials and the currents of every emitter of `[actuator.thrusters]`, and the chaser feels the allocated Coulomb force and thrust (a demand beyond its reach is reported as saturation).
        limit: LimitKind = LimitKind::Thrusters; "-", choice("\"none\", \"force\", \"thrusters\" or \"allocated\""), Value,
        /// Per-axis force limit, chaser RTN.
        force_max_n: Option<[f64; 3]> = None; "N", Range::POSITIVE.described("each > 0"), Computed("required for `limit = \"force\"`"),
    }
    tables {
        /// Electrospray thrusters (used for `limit = "thrusters"` and allocated runs).
        thrusters: ThrustersSpec,
    }
}

settings! {
    /// Six-axis bipolar electrospray layout (+-R, +-T, +-N; MODEL.md section 4).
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
    /// Allocation of the demanded force to the chaser and target potentials, the gun and the thruster currents with least current (MODEL.md section 10), and the potential rules before contact (section 11). Used when `actuator.limit = "allocated"`; the defaults are the hybrid demo (`cdock_core::demo::demo_actuation(20e3)`).
    #[derive(Copy)]
    pub struct AllocationSpec {
        /// The no_std active-set solver (flight software), the clarabel conic solver (reference), or the paper's per-axis closed form (eq 71; no charge balance: its runs warn with their largest charge-balance residual, in summary.json and on stderr).
        allocator: AllocatorChoice = AllocatorChoice::ActiveSet; "-", choice("\"active_set\", \"clarabel\" or \"simplified\""), Value,
        /// Minimise `sum (I+^2 + I-^2) + w_g I_g^2` (spreads the current; eq 72 squared) or `sum (I+ + I-) + w_g I_g` (propellant).
        objective: ObjectiveChoice = ObjectiveChoice::SumOfSquares; "-", choice("\"sum_of_squares\" or \"total_current\""), Value,
        /// Chaser potential limit `V_c,max`: `|V_c| <= V_c,max` (and `<= min V_th` without a gun).
        chaser_voltage_max_v: f64 = crate::demo::DEMO_VOLTAGE_MAX_V; "V", Range::NON_NEGATIVE.described(">= 0 (0 = no Coulomb force)"), Value,
        /// Target potential limit `V_t,max`: `|V_t| <= V_t,max`.
        target_voltage_max_v: f64 = crate::demo::DEMO_VOLTAGE_MAX_V; "V", Range::NON_NEGATIVE, Value,
        /// Weight `w_g` of the gun current in the objective.
        gun_weight: f64 = crate::allocation::DEFAULT_GUN_WEIGHT; "-", Range::POSITIVE, Value,
        /// Coulomb model the allocator plans with: point charges in vacuum, Debye-shielded, or two-sphere elastance (MODEL.md section 3).
        coulomb_model: CoulombChoice = CoulombChoice::Debye; "-", choice("\"point\", \"debye\" or \"two_sphere\""), Value,
        /// Debye length `lambda_D` of the plan's model (used by `debye`; ~200 m at GEO).
        debye_length_m: f64 = crate::demo::DEMO_DEBYE_LENGTH_M; "m", Range::POSITIVE, Value,
        /// Coulomb model of the truth dynamics: the force the chaser really feels at the allocated potentials.
        truth_coulomb_model: Option<CoulombChoice> = None; "-", choice("as `coulomb_model`"), Computed("`coulomb_model`"),
        /// Debye length of the truth model.
        truth_debye_length_m: Option<f64> = None; "m", Range::POSITIVE, Computed("`debye_length_m`"),
        /// Centre distance inside which `|V_t - V_c|` is brought within `safe_potential_difference_v` before contact (MODEL.md section 11).
        final_distance_m: f64 = crate::demo::DEMO_FINAL_DISTANCE_M; "m", Range::NON_NEGATIVE, Value,
        /// Largest `|V_t - V_c|` inside `final_distance_m`.
        safe_potential_difference_v: f64 = 0.0; "V", Range::NON_NEGATIVE, Value,
        /// Inside `final_distance_m`: both potentials to zero (`V_c = 0`, `|V_t|` within the safe difference; MODEL.md section 11's default), or together at a common potential the allocator chooses (the Coulomb force stays available to the end).
        final_potentials: FinalPotentialsChoice = FinalPotentialsChoice::Zero; "-", choice("\"zero\" or \"equal\""), Value,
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
    /// The chaser's charge-control gun (MODEL.md section 6).
    #[derive(Copy)]
    pub struct GunSpec {
        /// The chaser's charge-control gun (electrons raise the craft's charge, ions lower it).
        kind: GunChoice = GunChoice::Electron; "-", choice("\"electron\", \"ion\" or \"none\""), Value,
        /// Beam energy `E_g` (the beam's accelerating voltage): the gun cannot emit against a potential beyond it.
        beam_energy_ev: f64 = crate::demo::DEMO_GUN_BEAM_ENERGY_EV; "eV", Range::POSITIVE, Value,
        /// Maximum gun current `I_g,max`.
        current_max_a: f64 = crate::demo::DEMO_GUN_CURRENT_MAX_A; "A", Range::POSITIVE, Value,
    }
}

/// Default stage interval when neither `interval_s` nor `mission_duration_s` is given, s
/// (2.5 h, MODEL.md section 12).
pub const DEFAULT_STAGE_INTERVAL_S: f64 = 9_000.0;

settings! {
    /// Stage separations (eq 30, MODEL.md section 5).
    #[derive(Copy)]
    pub struct StagingSpec {
        /// Number of stage separations `N`.
        separations: u32 = 3; "-", choice(">= 0 (0 = unstaged)"), Value,
        /// Mass of one stage `m_s`.
        stage_mass_kg: f64 = 10.0; "kg", Range::POSITIVE.described("> 0; m_0 - N m_s > 0"), Value,
        /// Interval between separations `t_s` (separation n at `n t_s`). Give this or `mission_duration_s`.
        interval_s: Option<f64> = None; "s", Range::POSITIVE, Computed("9000.0, or from `mission_duration_s`"),
        /// Mission duration: `t_s = duration / (N + 1)`.
        mission_duration_s: Option<f64> = None; "s", Range::POSITIVE, Computed("none"),
        /// Ejection speed of a stage relative to the chaser; the chaser gets `(m_s / m_after) v_sep`.
        v_sep_mps: f64 = 1e-3; "m/s", Range::NON_NEGATIVE, Value,
        /// Ejection direction rule.
        direction: DirectionKind = DirectionKind::AwayFromTarget; "-", choice("\"away_from_target\" or \"fixed\""), Value,
        /// Fixed ejection direction of the stage, chaser RTN (the chaser is pushed the other way).
        direction_rtn: Option<[f64; 3]> = None; "-", Range::FINITE.described("unit norm (within 1e-9)"), Computed("required for `direction = \"fixed\"`"),
        /// Propellant budget checked against the final mass (the run does not yet deplete propellant).
        propellant_budget_kg: Option<f64> = None; "kg", Range::NON_NEGATIVE.described(">= 0; m_0 - N m_s - budget > 0"), Computed("none"),
    }
}

settings! {
    /// Perturbations on each craft (RTN accelerations in the Gauss equations, MODEL.md section 2).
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

settings! {
    /// Earth oblateness (J2).
    #[derive(Copy)]
    pub struct J2Spec {
        /// Switch J2 on.
        enabled: bool = true; "-", choice("true or false"), Value,
        /// Second zonal harmonic.
        j2: f64 = J2_EARTH; "-", Range::FINITE.described("finite"), Value,
        /// Equatorial radius of the central body.
        r_eq_m: f64 = R_EARTH_M; "m", Range::POSITIVE, Value,
        /// Gravitational parameter in the J2 term.
        mu_m3_s2: Option<f64> = None; "m^3/s^2", Range::POSITIVE, Computed("`orbit.mu_m3_s2`"),
    }
}

settings! {
    /// Drag in an exponential atmosphere rotating with the Earth.
    #[derive(Copy)]
    pub struct DragSpec {
        /// Switch drag on.
        enabled: bool = false; "-", choice("true or false"), Value,
        /// Drag coefficient `C_D`.
        drag_coefficient: f64 = 2.2; "-", Range::POSITIVE, Value,
        /// Cross-section facing the flow.
        area_m2: Option<f64> = None; "m^2", Range::POSITIVE, Computed("`pi R^2` of the craft's sphere"),
        /// Density model: Vallado's exponential table, or one layer from the `layer_*` keys.
        atmosphere: AtmosphereKind = AtmosphereKind::Vallado; "-", choice("\"vallado\" or \"single_layer\""), Value,
        /// Single layer: base altitude `h0`.
        layer_base_altitude_m: Option<f64> = None; "m", Range::FINITE.described("finite"), Computed("required for `atmosphere = \"single_layer\"`"),
        /// Single layer: density at the base `rho0`.
        layer_density_kg_m3: Option<f64> = None; "kg/m^3", Range::POSITIVE, Computed("required for `atmosphere = \"single_layer\"`"),
        /// Single layer: scale height `H`.
        layer_scale_height_m: Option<f64> = None; "m", Range::POSITIVE, Computed("required for `atmosphere = \"single_layer\"`"),
        /// Rotation rate of the atmosphere about ECI z.
        earth_rate_rad_s: f64 = OMEGA_EARTH_RAD_S; "rad/s", Range::FINITE.described("finite"), Value,
    }
}

settings! {
    /// Cannonball solar radiation pressure, the Sun at infinity.
    #[derive(Copy)]
    pub struct SrpSpec {
        /// Switch SRP on.
        enabled: bool = false; "-", choice("true or false"), Value,
        /// Reflectivity coefficient `C_R` (1 absorbing, 2 mirror).
        reflectivity: f64 = 1.3; "-", Range::new("[1, 2]", |x| (1.0..=2.0).contains(&x)), Value,
        /// Cross-section facing the Sun.
        area_m2: Option<f64> = None; "m^2", Range::POSITIVE, Computed("`pi R^2` of the craft's sphere"),
        /// Radiation pressure at the craft (default: at 1 AU).
        pressure_n_m2: f64 = SRP_1AU_N_M2; "N/m^2", Range::POSITIVE, Value,
        /// Unit vector toward the Sun, ECI.
        sun_direction_eci: [f64; 3] = [1.0, 0.0, 0.0]; "-", Range::FINITE.described("unit norm (within 1e-6)"), Value,
        /// Switch the cylindrical Earth shadow on.
        cylindrical_shadow: bool = false; "-", choice("true or false"), Value,
    }
}

settings! {
    /// Seeded, smooth test disturbance in RTN with a guaranteed norm bound.
    #[derive(Copy)]
    pub struct DisturbanceSpec {
        /// Switch the bounded test disturbance on.
        enabled: bool = false; "-", choice("true or false"), Value,
        /// Seed of the generator (same seed, same disturbance).
        seed: u64 = 0; "-", choice("[0, 2^63)"), Value,
        /// Bound on the disturbance's norm.
        bound_mps2: f64 = 1e-8; "m/s^2", Range::POSITIVE, Value,
        /// Lowest frequency.
        f_min_hz: f64 = 1e-5; "Hz", Range::POSITIVE, Value,
        /// Highest frequency.
        f_max_hz: f64 = 1e-3; "Hz", Range::POSITIVE.described(">= f_min_hz, finite"), Value,
    }
}

/// Default run length of the Lyapunov law (which has no predefined time), s.
pub const LYAPUNOV_DEFAULT_DURATION_S: f64 = 72_000.0;

settings! {
    /// Run settings and docking tolerances (MODEL.md section 11).
    #[derive(Copy)]
    pub struct SimulationSpec {
        /// Control period (zero-order hold).
        control_period_s: f64 = 1.0; "s", Range::POSITIVE, Value,
        /// Run length before a timeout.
        duration_s: Option<f64> = None; "s", Range::POSITIVE, Computed("`T1 + T2` (PTSMC), 72000.0 (Lyapunov)"),
        /// Docked when the distance to the docking point is below this...
        position_tolerance_m: f64 = 0.05; "m", Range::POSITIVE, Value,
        /// ...and the relative speed below this; a contact faster than this is a collision.
        velocity_tolerance_mps: f64 = 1e-3; "m/s", Range::POSITIVE, Value,
        /// Record every this many control steps (the first and last instants always).
        record_every: u32 = 60; "control steps", AT_LEAST_ONE, Value,
    }
    tables {
        /// Integrator settings.
        integrator: IntegratorSpec,
    }
}

settings! {
    /// Adaptive DOPRI5 settings for the 13-element state (both MEE sets and the delta-v).
    #[derive(Copy)]
    pub struct IntegratorSpec {
        /// Relative tolerance.
        rtol: f64 = 1e-13; "-", UNIT_OPEN, Value,
        /// Absolute tolerance on `p` of both craft.
        atol_p_m: f64 = 1e-6; "m", Range::POSITIVE, Value,
        /// Absolute tolerance on `f, g, h, k, L` of both craft.
        atol_elements: f64 = 1e-15; "- (rad for L)", Range::POSITIVE, Value,
        /// Absolute tolerance on the accumulated control delta-v.
        atol_delta_v_mps: f64 = 1e-12; "m/s", Range::POSITIVE, Value,
        /// First step.
        h_initial_s: f64 = 0.0; "s", Range::NON_NEGATIVE.described(">= 0 (0 = automatic)"), Value,
        /// Smallest step.
        h_min_s: f64 = 0.0; "s", Range::NON_NEGATIVE, Value,
        /// Largest step.
        h_max_s: f64 = f64::INFINITY; "s", POSITIVE_OR_INF, Value,
        /// Step attempts (accepted + rejected) allowed per integrator call; the run calls it once per step, so this bounds the rejections of one step.
        max_steps: u64 = 100_000; "-", AT_LEAST_ONE, Value,
        /// Step-size safety factor.
        safety: f64 = 0.9; "-", UNIT_OPEN, Value,
        /// Smallest ratio new step / old step.
        factor_min: f64 = 0.2; "-", UNIT_OPEN, Value,
        /// Largest ratio new step / old step.
        factor_max: f64 = 10.0; "-", Range::new("> 1, finite", |x| x.is_finite() && x > 1.0), Value,
        /// Lund stabilisation exponent of the PI step control.
        beta: f64 = 0.04; "-", Range::new("[0, 0.2]", |x| (0.0..=0.2).contains(&x)), Value,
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
    /// Predefined-time sliding mode (eq 47, MODEL.md section 9).
    #[default]
    Ptsmc,
    /// Lyapunov MEE law (eq 33, MODEL.md section 7).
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
    /// thrust, and the allocator's reach is the limit (MODEL.md section 10).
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

choice!(
    ApproachKind,
    ControllerKind,
    LimitKind,
    AllocatorChoice,
    ObjectiveChoice,
    CoulombChoice,
    FinalPotentialsChoice,
    GunChoice,
    DirectionKind,
    AtmosphereKind,
);

// ---------------------------------------------------------------------------------------
// Documentation of every key, read from the declarations above.

/// The documentation of one table (see [`TableInfo`]).
pub type TableDoc = TableInfo;
/// The documentation of one key (see [`Field`]).
pub type KeyDoc = Field;
/// Where a key's default comes from (see [`DefaultKind`]).
pub type DefaultDoc = DefaultKind;

impl TableInfo {
    /// The documented default of `key` as text (`toml` syntax for values).
    #[must_use]
    pub fn default_text(&self, key: &Field) -> String {
        match key.default {
            Value => self
                .defaults
                .get(key.key)
                .map_or_else(|| "(none)".to_owned(), format_value),
            Computed(text) => text.to_owned(),
            Required => "required".to_owned(),
        }
    }

    /// The key named `name`, if any.
    #[must_use]
    pub fn key(&self, name: &str) -> Option<&'static Field> {
        self.fields.iter().find(|k| k.key == name)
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
    key(path).map(|(_, k)| {
        if k.unit == "-" {
            format!("{}, {}", k.ty, k.range.text)
        } else {
            format!("{} in {}, {}", k.ty, k.unit, k.range.text)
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
                .map(|n| format!("`[{}]`", crate::param::join(&t.path, n)))
                .collect();
            s.push_str(&format!("Sub-tables: {}.\n\n", subs.join(", ")));
        }
        if !t.fields.is_empty() {
            s.push_str("| key | type | unit | default | allowed | meaning |\n");
            s.push_str("|---|---|---|---|---|---|\n");
            for k in t.fields {
                s.push_str(&format!(
                    "| `{}` | {} | {} | {} | {} | {} |\n",
                    k.key,
                    k.ty,
                    k.unit,
                    escape_cell(&t.default_text(k)),
                    escape_cell(k.range.text),
                    escape_cell(&crate::param::doc_text(k.doc))
                ));
            }
            s.push('\n');
        }
    }
    s
}

fn escape_cell(text: &str) -> String {
    text.replace('|', "\\|").replace('\n', " ")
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

    fn documented<T: Settings>() -> Vec<&'static str> {
        let mut v: Vec<&str> = T::FIELDS
            .iter()
            .map(|k| k.key)
            .chain(T::TABLES.iter().copied())
            .collect();
        v.sort_unstable();
        v
    }

    /// The hand-written table (`[orbit.mee]`) lists exactly its serde fields; the
    /// declared ones do by construction, checked here for two of them.
    #[test]
    fn documented_keys_are_exactly_the_serde_fields() {
        assert_eq!(documented::<MeeSpec>(), fields::<MeeSpec>());
        assert_eq!(documented::<Scenario>(), fields::<Scenario>());
        assert_eq!(documented::<AllocationSpec>(), fields::<AllocationSpec>());
        let paths: Vec<String> = tables().into_iter().map(|t| t.path).collect();
        assert_eq!(paths.len(), 29, "{paths:?}");
        assert!(paths.contains(&"perturbations.chaser.disturbance".to_owned()));
    }

    #[test]
    fn every_value_default_is_present_and_of_the_documented_type() {
        for t in tables() {
            for k in t.fields {
                if k.default != Value {
                    continue;
                }
                let v = t
                    .defaults
                    .get(k.key)
                    .unwrap_or_else(|| panic!("[{}] {} has no default", t.path, k.key));
                let ty = match v {
                    toml::Value::Float(_) => "float".to_owned(),
                    toml::Value::Integer(_) => "integer".to_owned(),
                    toml::Value::Boolean(_) => "boolean".to_owned(),
                    toml::Value::String(_) => "string".to_owned(),
                    toml::Value::Array(a) => format!("array of {} floats", a.len()),
                    other => other.type_str().to_owned(),
                };
                assert_eq!(ty, k.ty, "[{}] {}", t.path, k.key);
            }
        }
    }

    /// Every default lies in its own documented range.
    #[test]
    fn the_defaults_are_valid() {
        assert_eq!(Scenario::default().first_invalid(""), None);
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
