//! The status codes of `cdock_init`, `cdock_step` and `cdock_allocate` (`cdock_status`,
//! an `int32_t` in C) and their names (`cdock_status_name`).

/// What `cdock_init`, `cdock_step` or `cdock_allocate` did: `CDOCK_OK` (0), or why it
/// refused or failed. Codes 1-9 are the caller's pointers and workspace, 20-29 the input of
/// a step, 30-39 the demand of `cdock_allocate`, 40-49 a step or allocation that failed
/// inside, 100-199 the configuration field named by the code.
#[allow(non_camel_case_types)]
#[repr(i32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum cdock_status {
    /// Success.
    CDOCK_OK = 0,
    /// `config` is a null pointer.
    CDOCK_ERR_NULL_CONFIG = 1,
    /// `workspace` is a null pointer.
    CDOCK_ERR_NULL_WORKSPACE = 2,
    /// `input` is a null pointer.
    CDOCK_ERR_NULL_INPUT = 3,
    /// `output` is a null pointer.
    CDOCK_ERR_NULL_OUTPUT = 4,
    /// `workspace` is not a multiple of `CDOCK_WORKSPACE_ALIGN` bytes.
    CDOCK_ERR_WORKSPACE_MISALIGNED = 5,
    /// `workspace_size` is below `CDOCK_WORKSPACE_SIZE` bytes.
    CDOCK_ERR_WORKSPACE_TOO_SMALL = 6,
    /// The workspace does not hold an initialised state (no successful `cdock_init` on
    /// it, or the last `cdock_init` on it failed): its magic word is missing.
    CDOCK_ERR_WORKSPACE_UNINITIALISED = 7,
    /// `demand` (of `cdock_allocate`) is a null pointer.
    CDOCK_ERR_NULL_DEMAND = 8,

    /// `input->t_s` is not finite.
    CDOCK_ERR_INPUT_TIME = 20,
    /// The target's ECI state (`input->target_r_eci_m`, `input->target_v_eci_mps`) has a
    /// component that is not finite, or a zero position.
    CDOCK_ERR_INPUT_TARGET_STATE = 21,
    /// The chaser's ECI state (`input->chaser_r_eci_m`, `input->chaser_v_eci_mps`) has a
    /// component that is not finite, or a zero position.
    CDOCK_ERR_INPUT_CHASER_STATE = 22,
    /// `input->chaser_mass_kg` is not finite and > 0.
    CDOCK_ERR_INPUT_MASS = 23,
    /// The relative geometry is undefined: the chaser's RTN frame (zero angular momentum
    /// `r x v`) or the relative kinematics of the two states.
    CDOCK_ERR_INPUT_GEOMETRY = 24,

    /// A component of `demand->force_rtn_n` is not finite.
    CDOCK_ERR_DEMAND_FORCE = 30,
    /// A component of `demand->target_from_chaser_rtn_m` is not finite, or the centre
    /// distance is below `R_t + R_c` (the spheres of `config->coulomb` intersect).
    CDOCK_ERR_DEMAND_POSITION = 31,
    /// `demand->environment_current_a` is not finite (A).
    CDOCK_ERR_DEMAND_ENVIRONMENT_CURRENT = 32,
    /// `demand->use_potential_difference_limit` is neither
    /// `CDOCK_POTENTIAL_DIFFERENCE_FREE` (0) nor `CDOCK_POTENTIAL_DIFFERENCE_LIMITED` (1).
    CDOCK_ERR_DEMAND_USE_POTENTIAL_DIFFERENCE_LIMIT = 33,
    /// With `CDOCK_POTENTIAL_DIFFERENCE_LIMITED`, `demand->max_potential_difference_v` is
    /// not finite and >= 0 (V).
    CDOCK_ERR_DEMAND_POTENTIAL_DIFFERENCE_LIMIT = 34,

    /// The controller step failed (a `Phi` evaluation overflowed at these errors).
    CDOCK_ERR_CONTROL = 40,
    /// The allocation failed (for instance the spheres intersect at the geometry of a
    /// step, or a solver failed); the allocator keeps its state.
    CDOCK_ERR_ALLOCATION = 41,

    /// `config->ptsmc.t1_s`, the predefined time (horizon) of the sliding phase, is not
    /// finite and > 0 (s).
    CDOCK_ERR_CONFIG_T1 = 100,
    /// `config->ptsmc.t2_s`, the predefined time (horizon) of the reaching phase, is not
    /// finite and > 0 (s).
    CDOCK_ERR_CONFIG_T2 = 101,
    /// `config->ptsmc.m1` is not finite and >= 1.
    CDOCK_ERR_CONFIG_M1 = 102,
    /// `config->ptsmc.q1` is not in `(0, 1/m1]` (1e-12 relative slack).
    CDOCK_ERR_CONFIG_Q1 = 103,
    /// `config->ptsmc.m2` is not finite and >= 1.
    CDOCK_ERR_CONFIG_M2 = 104,
    /// `config->ptsmc.q2` is not in `(0, 1/m2]` (1e-12 relative slack).
    CDOCK_ERR_CONFIG_Q2 = 105,
    /// `config->ptsmc.length_scale_m` is not finite and > 0 (m).
    CDOCK_ERR_CONFIG_LENGTH_SCALE = 106,
    /// `config->ptsmc.time_scale_s` is not finite and > 0 (s).
    CDOCK_ERR_CONFIG_TIME_SCALE = 107,
    /// `config->ptsmc.gamma_mps2` is not finite and >= 0 (m/s^2).
    CDOCK_ERR_CONFIG_GAMMA = 108,
    /// `config->ptsmc.boundary_layer` is not finite and >= 0.
    CDOCK_ERR_CONFIG_BOUNDARY_LAYER = 109,
    /// `config->ptsmc.phi_radius` is not finite and >= 0.
    CDOCK_ERR_CONFIG_PHI_RADIUS = 110,
    /// `config->ptsmc.mu_m3_s2` is not finite and > 0 (m^3/s^2).
    CDOCK_ERR_CONFIG_MU = 111,
    /// `config->ptsmc.use_force_limit` is neither 0 nor 1.
    CDOCK_ERR_CONFIG_USE_FORCE_LIMIT = 112,
    /// With `use_force_limit = 1`, a component of `config->ptsmc.force_limit_n` is not
    /// finite and > 0 (N).
    CDOCK_ERR_CONFIG_FORCE_LIMIT = 113,

    /// `config->reference.radius_target_m` is not finite and > 0 (m).
    CDOCK_ERR_CONFIG_DOCKING_RADIUS_TARGET = 120,
    /// `config->reference.radius_chaser_m` is not finite and > 0 (m).
    CDOCK_ERR_CONFIG_DOCKING_RADIUS_CHASER = 121,
    /// `config->reference.margin_m` is not finite and >= 0 (m).
    CDOCK_ERR_CONFIG_DOCKING_MARGIN = 122,
    /// `config->reference.axis_lvlh` is not a unit vector within `CDOCK_UNIT_TOLERANCE`
    /// (finite, `| |axis| - 1 | <= 1e-9`).
    CDOCK_ERR_CONFIG_DOCKING_AXIS = 123,
    /// `config->reference.approach` is not `CDOCK_APPROACH_HOLD` or `CDOCK_APPROACH_GLIDE`.
    CDOCK_ERR_CONFIG_APPROACH = 124,
    /// With `CDOCK_APPROACH_GLIDE`, a component of `config->reference.glide_start_lvlh_m`
    /// is not finite (m).
    CDOCK_ERR_CONFIG_GLIDE_START = 125,
    /// With `CDOCK_APPROACH_GLIDE`, `config->reference.glide_duration_s` is not finite and
    /// > 0 (s).
    CDOCK_ERR_CONFIG_GLIDE_DURATION = 126,

    /// `config->thruster_count` is not in `1..=CDOCK_MAX_THRUSTERS` (zero emitters).
    CDOCK_ERR_CONFIG_THRUSTER_COUNT = 130,
    /// The `direction_body` of a thruster (the first of `thrusters[0..thruster_count]`
    /// that has a bad field) is not a unit vector within `CDOCK_UNIT_TOLERANCE`.
    CDOCK_ERR_CONFIG_THRUSTER_DIRECTION = 131,
    /// A thruster's `current_max_a` is not finite and > 0 (A).
    CDOCK_ERR_CONFIG_THRUSTER_CURRENT_MAX = 132,
    /// A thruster's `v_th_v` is not finite and > 0 (V).
    CDOCK_ERR_CONFIG_THRUSTER_V_TH = 133,
    /// A thruster's `q_over_m_c_per_kg` is not finite and > 0 (C/kg).
    CDOCK_ERR_CONFIG_THRUSTER_Q_OVER_M = 134,

    /// `config->coulomb.radius_target_m` is not finite and > 0 (m).
    CDOCK_ERR_CONFIG_SPHERE_RADIUS_TARGET = 140,
    /// `config->coulomb.radius_chaser_m` is not finite and > 0 (m).
    CDOCK_ERR_CONFIG_SPHERE_RADIUS_CHASER = 141,
    /// `config->coulomb.coulomb_constant_n_m2_c2` is not finite and > 0 (N m^2/C^2).
    CDOCK_ERR_CONFIG_COULOMB_CONSTANT = 142,
    /// `config->coulomb.model` is not a `CDOCK_COULOMB_*` value.
    CDOCK_ERR_CONFIG_COULOMB_MODEL = 143,
    /// With `CDOCK_COULOMB_DEBYE`, `config->coulomb.debye_length_m` is not finite and > 0
    /// (m).
    CDOCK_ERR_CONFIG_DEBYE_LENGTH = 144,

    /// `config->allocator.chaser_voltage_max_v` is not finite and >= 0 (V).
    CDOCK_ERR_CONFIG_CHASER_VOLTAGE_MAX = 150,
    /// `config->allocator.target_voltage_max_v` is not finite and >= 0 (V).
    CDOCK_ERR_CONFIG_TARGET_VOLTAGE_MAX = 151,
    /// `config->allocator.gun_kind` is not a `CDOCK_GUN_*` value.
    CDOCK_ERR_CONFIG_GUN_KIND = 152,
    /// With a gun, `config->allocator.gun_beam_energy_ev` is not finite and > 0 (eV).
    CDOCK_ERR_CONFIG_GUN_BEAM_ENERGY = 153,
    /// With a gun, `config->allocator.gun_current_max_a` is not finite and > 0 (A).
    CDOCK_ERR_CONFIG_GUN_CURRENT_MAX = 154,
    /// `config->allocator.objective` is not a `CDOCK_OBJECTIVE_*` value.
    CDOCK_ERR_CONFIG_OBJECTIVE = 155,
    /// `config->allocator.gun_weight` is not finite and > 0.
    CDOCK_ERR_CONFIG_GUN_WEIGHT = 156,
    /// `config->allocator.grid_points` is not in `3..=64`.
    CDOCK_ERR_CONFIG_GRID_POINTS = 157,
    /// `config->allocator.search_tolerance_v` is not finite and > 0 (V).
    CDOCK_ERR_CONFIG_SEARCH_TOLERANCE = 158,

    /// `config->rules.final_distance_m` is not finite and >= 0 (m).
    CDOCK_ERR_CONFIG_FINAL_DISTANCE = 160,
    /// `config->rules.safe_potential_difference_v` is not finite and >= 0 (V).
    CDOCK_ERR_CONFIG_SAFE_POTENTIAL_DIFFERENCE = 161,
    /// `config->rules.final_potentials` is not a `CDOCK_FINAL_POTENTIALS_*` value.
    CDOCK_ERR_CONFIG_FINAL_POTENTIALS = 162,
    /// `config->rules.environment_current_a` is not finite (A).
    CDOCK_ERR_CONFIG_ENVIRONMENT_CURRENT = 163,

    /// Every field is in its range but cdock-core's constructors refused the combination
    /// (a check this interface does not repeat field by field).
    CDOCK_ERR_CONFIG_REJECTED = 199,
}

impl cdock_status {
    /// Every code, in numeric order (`tests/header.rs` checks it against the header's
    /// enumerators).
    pub const ALL: [Self; 66] = {
        use cdock_status::*;
        [
            CDOCK_OK,
            CDOCK_ERR_NULL_CONFIG,
            CDOCK_ERR_NULL_WORKSPACE,
            CDOCK_ERR_NULL_INPUT,
            CDOCK_ERR_NULL_OUTPUT,
            CDOCK_ERR_WORKSPACE_MISALIGNED,
            CDOCK_ERR_WORKSPACE_TOO_SMALL,
            CDOCK_ERR_WORKSPACE_UNINITIALISED,
            CDOCK_ERR_NULL_DEMAND,
            CDOCK_ERR_INPUT_TIME,
            CDOCK_ERR_INPUT_TARGET_STATE,
            CDOCK_ERR_INPUT_CHASER_STATE,
            CDOCK_ERR_INPUT_MASS,
            CDOCK_ERR_INPUT_GEOMETRY,
            CDOCK_ERR_DEMAND_FORCE,
            CDOCK_ERR_DEMAND_POSITION,
            CDOCK_ERR_DEMAND_ENVIRONMENT_CURRENT,
            CDOCK_ERR_DEMAND_USE_POTENTIAL_DIFFERENCE_LIMIT,
            CDOCK_ERR_DEMAND_POTENTIAL_DIFFERENCE_LIMIT,
            CDOCK_ERR_CONTROL,
            CDOCK_ERR_ALLOCATION,
            CDOCK_ERR_CONFIG_T1,
            CDOCK_ERR_CONFIG_T2,
            CDOCK_ERR_CONFIG_M1,
            CDOCK_ERR_CONFIG_Q1,
            CDOCK_ERR_CONFIG_M2,
            CDOCK_ERR_CONFIG_Q2,
            CDOCK_ERR_CONFIG_LENGTH_SCALE,
            CDOCK_ERR_CONFIG_TIME_SCALE,
            CDOCK_ERR_CONFIG_GAMMA,
            CDOCK_ERR_CONFIG_BOUNDARY_LAYER,
            CDOCK_ERR_CONFIG_PHI_RADIUS,
            CDOCK_ERR_CONFIG_MU,
            CDOCK_ERR_CONFIG_USE_FORCE_LIMIT,
            CDOCK_ERR_CONFIG_FORCE_LIMIT,
            CDOCK_ERR_CONFIG_DOCKING_RADIUS_TARGET,
            CDOCK_ERR_CONFIG_DOCKING_RADIUS_CHASER,
            CDOCK_ERR_CONFIG_DOCKING_MARGIN,
            CDOCK_ERR_CONFIG_DOCKING_AXIS,
            CDOCK_ERR_CONFIG_APPROACH,
            CDOCK_ERR_CONFIG_GLIDE_START,
            CDOCK_ERR_CONFIG_GLIDE_DURATION,
            CDOCK_ERR_CONFIG_THRUSTER_COUNT,
            CDOCK_ERR_CONFIG_THRUSTER_DIRECTION,
            CDOCK_ERR_CONFIG_THRUSTER_CURRENT_MAX,
            CDOCK_ERR_CONFIG_THRUSTER_V_TH,
            CDOCK_ERR_CONFIG_THRUSTER_Q_OVER_M,
            CDOCK_ERR_CONFIG_SPHERE_RADIUS_TARGET,
            CDOCK_ERR_CONFIG_SPHERE_RADIUS_CHASER,
            CDOCK_ERR_CONFIG_COULOMB_CONSTANT,
            CDOCK_ERR_CONFIG_COULOMB_MODEL,
            CDOCK_ERR_CONFIG_DEBYE_LENGTH,
            CDOCK_ERR_CONFIG_CHASER_VOLTAGE_MAX,
            CDOCK_ERR_CONFIG_TARGET_VOLTAGE_MAX,
            CDOCK_ERR_CONFIG_GUN_KIND,
            CDOCK_ERR_CONFIG_GUN_BEAM_ENERGY,
            CDOCK_ERR_CONFIG_GUN_CURRENT_MAX,
            CDOCK_ERR_CONFIG_OBJECTIVE,
            CDOCK_ERR_CONFIG_GUN_WEIGHT,
            CDOCK_ERR_CONFIG_GRID_POINTS,
            CDOCK_ERR_CONFIG_SEARCH_TOLERANCE,
            CDOCK_ERR_CONFIG_FINAL_DISTANCE,
            CDOCK_ERR_CONFIG_SAFE_POTENTIAL_DIFFERENCE,
            CDOCK_ERR_CONFIG_FINAL_POTENTIALS,
            CDOCK_ERR_CONFIG_ENVIRONMENT_CURRENT,
            CDOCK_ERR_CONFIG_REJECTED,
        ]
    };

    /// The code's name as a NUL-terminated string (`"CDOCK_OK"`, ...).
    #[must_use]
    pub const fn name(self) -> &'static core::ffi::CStr {
        use cdock_status::*;
        match self {
            CDOCK_OK => c"CDOCK_OK",
            CDOCK_ERR_NULL_CONFIG => c"CDOCK_ERR_NULL_CONFIG",
            CDOCK_ERR_NULL_WORKSPACE => c"CDOCK_ERR_NULL_WORKSPACE",
            CDOCK_ERR_NULL_INPUT => c"CDOCK_ERR_NULL_INPUT",
            CDOCK_ERR_NULL_OUTPUT => c"CDOCK_ERR_NULL_OUTPUT",
            CDOCK_ERR_WORKSPACE_MISALIGNED => c"CDOCK_ERR_WORKSPACE_MISALIGNED",
            CDOCK_ERR_WORKSPACE_TOO_SMALL => c"CDOCK_ERR_WORKSPACE_TOO_SMALL",
            CDOCK_ERR_WORKSPACE_UNINITIALISED => c"CDOCK_ERR_WORKSPACE_UNINITIALISED",
            CDOCK_ERR_NULL_DEMAND => c"CDOCK_ERR_NULL_DEMAND",
            CDOCK_ERR_INPUT_TIME => c"CDOCK_ERR_INPUT_TIME",
            CDOCK_ERR_INPUT_TARGET_STATE => c"CDOCK_ERR_INPUT_TARGET_STATE",
            CDOCK_ERR_INPUT_CHASER_STATE => c"CDOCK_ERR_INPUT_CHASER_STATE",
            CDOCK_ERR_INPUT_MASS => c"CDOCK_ERR_INPUT_MASS",
            CDOCK_ERR_INPUT_GEOMETRY => c"CDOCK_ERR_INPUT_GEOMETRY",
            CDOCK_ERR_DEMAND_FORCE => c"CDOCK_ERR_DEMAND_FORCE",
            CDOCK_ERR_DEMAND_POSITION => c"CDOCK_ERR_DEMAND_POSITION",
            CDOCK_ERR_DEMAND_ENVIRONMENT_CURRENT => c"CDOCK_ERR_DEMAND_ENVIRONMENT_CURRENT",
            CDOCK_ERR_DEMAND_USE_POTENTIAL_DIFFERENCE_LIMIT => {
                c"CDOCK_ERR_DEMAND_USE_POTENTIAL_DIFFERENCE_LIMIT"
            }
            CDOCK_ERR_DEMAND_POTENTIAL_DIFFERENCE_LIMIT => {
                c"CDOCK_ERR_DEMAND_POTENTIAL_DIFFERENCE_LIMIT"
            }
            CDOCK_ERR_CONTROL => c"CDOCK_ERR_CONTROL",
            CDOCK_ERR_ALLOCATION => c"CDOCK_ERR_ALLOCATION",
            CDOCK_ERR_CONFIG_T1 => c"CDOCK_ERR_CONFIG_T1",
            CDOCK_ERR_CONFIG_T2 => c"CDOCK_ERR_CONFIG_T2",
            CDOCK_ERR_CONFIG_M1 => c"CDOCK_ERR_CONFIG_M1",
            CDOCK_ERR_CONFIG_Q1 => c"CDOCK_ERR_CONFIG_Q1",
            CDOCK_ERR_CONFIG_M2 => c"CDOCK_ERR_CONFIG_M2",
            CDOCK_ERR_CONFIG_Q2 => c"CDOCK_ERR_CONFIG_Q2",
            CDOCK_ERR_CONFIG_LENGTH_SCALE => c"CDOCK_ERR_CONFIG_LENGTH_SCALE",
            CDOCK_ERR_CONFIG_TIME_SCALE => c"CDOCK_ERR_CONFIG_TIME_SCALE",
            CDOCK_ERR_CONFIG_GAMMA => c"CDOCK_ERR_CONFIG_GAMMA",
            CDOCK_ERR_CONFIG_BOUNDARY_LAYER => c"CDOCK_ERR_CONFIG_BOUNDARY_LAYER",
            CDOCK_ERR_CONFIG_PHI_RADIUS => c"CDOCK_ERR_CONFIG_PHI_RADIUS",
            CDOCK_ERR_CONFIG_MU => c"CDOCK_ERR_CONFIG_MU",
            CDOCK_ERR_CONFIG_USE_FORCE_LIMIT => c"CDOCK_ERR_CONFIG_USE_FORCE_LIMIT",
            CDOCK_ERR_CONFIG_FORCE_LIMIT => c"CDOCK_ERR_CONFIG_FORCE_LIMIT",
            CDOCK_ERR_CONFIG_DOCKING_RADIUS_TARGET => c"CDOCK_ERR_CONFIG_DOCKING_RADIUS_TARGET",
            CDOCK_ERR_CONFIG_DOCKING_RADIUS_CHASER => c"CDOCK_ERR_CONFIG_DOCKING_RADIUS_CHASER",
            CDOCK_ERR_CONFIG_DOCKING_MARGIN => c"CDOCK_ERR_CONFIG_DOCKING_MARGIN",
            CDOCK_ERR_CONFIG_DOCKING_AXIS => c"CDOCK_ERR_CONFIG_DOCKING_AXIS",
            CDOCK_ERR_CONFIG_APPROACH => c"CDOCK_ERR_CONFIG_APPROACH",
            CDOCK_ERR_CONFIG_GLIDE_START => c"CDOCK_ERR_CONFIG_GLIDE_START",
            CDOCK_ERR_CONFIG_GLIDE_DURATION => c"CDOCK_ERR_CONFIG_GLIDE_DURATION",
            CDOCK_ERR_CONFIG_THRUSTER_COUNT => c"CDOCK_ERR_CONFIG_THRUSTER_COUNT",
            CDOCK_ERR_CONFIG_THRUSTER_DIRECTION => c"CDOCK_ERR_CONFIG_THRUSTER_DIRECTION",
            CDOCK_ERR_CONFIG_THRUSTER_CURRENT_MAX => c"CDOCK_ERR_CONFIG_THRUSTER_CURRENT_MAX",
            CDOCK_ERR_CONFIG_THRUSTER_V_TH => c"CDOCK_ERR_CONFIG_THRUSTER_V_TH",
            CDOCK_ERR_CONFIG_THRUSTER_Q_OVER_M => c"CDOCK_ERR_CONFIG_THRUSTER_Q_OVER_M",
            CDOCK_ERR_CONFIG_SPHERE_RADIUS_TARGET => c"CDOCK_ERR_CONFIG_SPHERE_RADIUS_TARGET",
            CDOCK_ERR_CONFIG_SPHERE_RADIUS_CHASER => c"CDOCK_ERR_CONFIG_SPHERE_RADIUS_CHASER",
            CDOCK_ERR_CONFIG_COULOMB_CONSTANT => c"CDOCK_ERR_CONFIG_COULOMB_CONSTANT",
            CDOCK_ERR_CONFIG_COULOMB_MODEL => c"CDOCK_ERR_CONFIG_COULOMB_MODEL",
            CDOCK_ERR_CONFIG_DEBYE_LENGTH => c"CDOCK_ERR_CONFIG_DEBYE_LENGTH",
            CDOCK_ERR_CONFIG_CHASER_VOLTAGE_MAX => c"CDOCK_ERR_CONFIG_CHASER_VOLTAGE_MAX",
            CDOCK_ERR_CONFIG_TARGET_VOLTAGE_MAX => c"CDOCK_ERR_CONFIG_TARGET_VOLTAGE_MAX",
            CDOCK_ERR_CONFIG_GUN_KIND => c"CDOCK_ERR_CONFIG_GUN_KIND",
            CDOCK_ERR_CONFIG_GUN_BEAM_ENERGY => c"CDOCK_ERR_CONFIG_GUN_BEAM_ENERGY",
            CDOCK_ERR_CONFIG_GUN_CURRENT_MAX => c"CDOCK_ERR_CONFIG_GUN_CURRENT_MAX",
            CDOCK_ERR_CONFIG_OBJECTIVE => c"CDOCK_ERR_CONFIG_OBJECTIVE",
            CDOCK_ERR_CONFIG_GUN_WEIGHT => c"CDOCK_ERR_CONFIG_GUN_WEIGHT",
            CDOCK_ERR_CONFIG_GRID_POINTS => c"CDOCK_ERR_CONFIG_GRID_POINTS",
            CDOCK_ERR_CONFIG_SEARCH_TOLERANCE => c"CDOCK_ERR_CONFIG_SEARCH_TOLERANCE",
            CDOCK_ERR_CONFIG_FINAL_DISTANCE => c"CDOCK_ERR_CONFIG_FINAL_DISTANCE",
            CDOCK_ERR_CONFIG_SAFE_POTENTIAL_DIFFERENCE => {
                c"CDOCK_ERR_CONFIG_SAFE_POTENTIAL_DIFFERENCE"
            }
            CDOCK_ERR_CONFIG_FINAL_POTENTIALS => c"CDOCK_ERR_CONFIG_FINAL_POTENTIALS",
            CDOCK_ERR_CONFIG_ENVIRONMENT_CURRENT => c"CDOCK_ERR_CONFIG_ENVIRONMENT_CURRENT",
            CDOCK_ERR_CONFIG_REJECTED => c"CDOCK_ERR_CONFIG_REJECTED",
        }
    }

    /// The code with numeric value `code`, if there is one.
    #[must_use]
    pub fn from_code(code: i32) -> Option<Self> {
        Self::ALL.into_iter().find(|s| *s as i32 == code)
    }
}
