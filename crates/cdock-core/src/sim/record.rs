//! What a run produces: a decimated time series and a summary.

use alloc::vec::Vec;

/// One recorded control instant. Arrays are `[x, y, z]` or the six MEE
/// `(p [m], f, g, h, k, L [rad])`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Record {
    /// Time since the start, s.
    pub t_s: f64,
    /// Target MEE.
    pub target_mee: [f64; 6],
    /// Chaser MEE.
    pub chaser_mee: [f64; 6],
    /// Chaser position relative to the target, m, target LVLH.
    pub rho_m: [f64; 3],
    /// Chaser velocity relative to the target (rotating frame), m/s, target LVLH.
    pub rho_dot_mps: [f64; 3],
    /// Distance to the docking point, m.
    pub dock_error_m: f64,
    /// Controller tracking error (see `ControlOutput::xi`).
    pub xi: [f64; 6],
    /// PTSMC sliding variable, 1/s, target LVLH (zeros for the Lyapunov law).
    pub sigma: [f64; 3],
    /// Commanded acceleration, m/s^2, chaser RTN.
    pub u_rtn_mps2: [f64; 3],
    /// Unsaturated demand, m/s^2, chaser RTN.
    pub demand_rtn_mps2: [f64; 3],
    /// Whether the command was clipped.
    pub saturated: bool,
    /// Chaser mass, kg.
    pub mass_kg: f64,
    /// Stage index `n` (separations so far).
    pub stage: u32,
    /// The allocation in force (allocated actuation only).
    pub actuator: Option<ActuatorRecord>,
    /// The potentials the craft settled at in the plasma, the environment currents there
    /// and the guns' work (allocated runs with `[environment.plasma]` only; the commanded
    /// potentials are in [`Record::actuator`]).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub plasma: Option<PlasmaRecord>,
    /// What the loop knew and planned beside the truth (runs with `[uncertainty]` only).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub knowledge: Option<KnowledgeRecord>,
}

/// What the loop knew and planned at a control instant, beside the truth of the same
/// [`Record`] (runs with `[uncertainty]` only).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct KnowledgeRecord {
    /// Navigation solution of the relative position, m, target LVLH (the truth is
    /// [`Record::rho_m`]).
    pub nav_rho_m: [f64; 3],
    /// Navigation solution of the relative velocity, m/s, target LVLH.
    pub nav_rho_dot_mps: [f64; 3],
    /// The force this step planned (allocated: Coulomb + thrust of its allocation;
    /// ideal: mass x command), N, chaser RTN.
    pub planned_force_rtn_n: [f64; 3],
    /// The force that acted at the control instant (after the delay and the actuator and
    /// sensing errors), N, chaser RTN.
    pub actual_force_rtn_n: [f64; 3],
    /// The Coulomb force this step planned, N, chaser RTN (zero for ideal actuation).
    pub planned_coulomb_force_rtn_n: [f64; 3],
    /// The potentials the acting command set, as sensed, `[V_t, V_c]`, V.
    pub sensed_potentials_v: [f64; 2],
    /// The potentials the craft actually held, `[V_t, V_c]`, V.
    pub actual_potentials_v: [f64; 2],
}

/// The largest differences between knowledge and truth over a run (runs with
/// `[uncertainty]` only).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct KnowledgeSummary {
    /// Largest `|rho_nav - rho|`, m.
    pub max_navigation_position_error_m: f64,
    /// Largest `|rho_dot_nav - rho_dot|`, m/s.
    pub max_navigation_velocity_error_mps: f64,
    /// Largest `|V_sensed - V_actual|` of either craft, V.
    pub max_potential_sensing_error_v: f64,
    /// Largest `|F_planned - F_actual|`, N.
    pub max_force_error_n: f64,
}

impl KnowledgeSummary {
    /// Takes the step `k` at the true relative state `truth` into account.
    pub fn add(&mut self, k: &KnowledgeRecord, truth: &crate::orbit::frames::RelativeState) {
        use nalgebra::Vector3;
        let nav_p = (Vector3::from(k.nav_rho_m) - truth.position_m).norm();
        let nav_v = (Vector3::from(k.nav_rho_dot_mps) - truth.velocity_mps).norm();
        let [st, sc] = k.sensed_potentials_v;
        let [at, ac] = k.actual_potentials_v;
        let force =
            (Vector3::from(k.planned_force_rtn_n) - Vector3::from(k.actual_force_rtn_n)).norm();
        self.max_navigation_position_error_m = self.max_navigation_position_error_m.max(nav_p);
        self.max_navigation_velocity_error_mps = self.max_navigation_velocity_error_mps.max(nav_v);
        self.max_potential_sensing_error_v = self
            .max_potential_sensing_error_v
            .max((st - at).abs())
            .max((sc - ac).abs());
        self.max_force_error_n = self.max_force_error_n.max(force);
    }
}

/// What the error models drew and did over a run (runs with `[uncertainty]` only).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct UncertaintySummary {
    /// The largest knowledge errors (their fields sit in the summary itself when
    /// serialised).
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub knowledge: KnowledgeSummary,
    /// The per-run draws.
    pub draws: crate::uncertainty::Draws,
}

/// A control instant in the plasma: where both craft settled with the commanded
/// currents, and what the guns did.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PlasmaRecord {
    /// The actual potentials (V) and the environment currents there (A).
    pub settled: crate::charging::SettledPotentials,
    /// The target's guns holding the commanded `V_t`: the current it needs, what they
    /// emit, their beam power, whether they fall short.
    pub target_gun: crate::charging::GunHold,
    /// Beam power of the chaser's gun, `I_g E_g`, W (0 without a gun).
    pub gun_power_w: f64,
}

/// What the plasma did over a run (allocated runs with `[environment.plasma]` only).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PlasmaSummary {
    /// Largest `|actual - commanded|` potential of either craft over the control steps,
    /// V.
    pub max_potential_error_v: f64,
    /// Largest chaser gun current, A.
    pub peak_gun_current_a: f64,
    /// Beam energy of the chaser's gun, integral of `I_g E_g dt`, J.
    pub gun_energy_j: f64,
    /// Largest current the target's guns needed to hold `V_t`, `|-I_env(V_t)|`, A.
    pub peak_target_gun_required_a: f64,
    /// Largest current the target's guns emitted, A.
    pub peak_target_gun_current_a: f64,
    /// Beam energy of the target's guns, J.
    pub target_gun_energy_j: f64,
    /// Control steps in which the target's guns could not hold `V_t` (no gun of the
    /// needed kind, its limit, or a trapped beam): the target floated off the command.
    pub target_gun_short_steps: u64,
}

/// The allocated voltages and currents at a control instant.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ActuatorRecord {
    /// Chaser potential `V_c`, V.
    pub chaser_potential_v: f64,
    /// Target potential `V_t`, V.
    pub target_potential_v: f64,
    /// Chaser gun current, A.
    pub gun_current_a: f64,
    /// Per thruster `[I+, I-]`, A, layout order; unused slots are zero.
    pub thruster_currents_a: [[f64; 2]; crate::allocation::MAX_THRUSTERS],
    /// Thrusters in the layout.
    pub thruster_count: usize,
    /// Coulomb force on the chaser (truth model), N, chaser RTN.
    pub coulomb_force_rtn_n: [f64; 3],
    /// Thrust, N, chaser RTN.
    pub thrust_force_rtn_n: [f64; 3],
    /// Charge-balance residual, A.
    pub charge_residual_a: f64,
    /// Force the allocation could not meet, N (0 when feasible).
    pub force_residual_n: f64,
    /// Propellant flow, kg/s.
    pub mass_flow_kg_s: f64,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Outcome {
    /// Within the docking tolerances (position and speed).
    Docked,
    /// The spheres touched faster than the velocity tolerance.
    Collision,
    /// The spheres touched slower than the velocity tolerance, before docking.
    SoftContact,
    /// Neither docked nor touched within the run length.
    Timeout,
    /// Docked or touched with `|V_t - V_c|` above the arcing limit: the craft discharge.
    Arcing,
    /// Stopped at the first saturated step (`SimConfig::stop_on_saturation`).
    StoppedSaturated,
}

impl Outcome {
    /// Every outcome.
    pub const ALL: [Self; 6] = [
        Self::Docked,
        Self::Collision,
        Self::SoftContact,
        Self::Timeout,
        Self::Arcing,
        Self::StoppedSaturated,
    ];

    /// The snake_case name used in `cases.csv` and by the Python package (`docked`,
    /// `collision`, `soft_contact`, `timeout`, `arcing`, `stopped_saturated`).
    /// `summary.json` uses the serde variant names (`Docked`, ...).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Docked => "docked",
            Self::Collision => "collision",
            Self::SoftContact => "soft_contact",
            Self::Timeout => "timeout",
            Self::Arcing => "arcing",
            Self::StoppedSaturated => "stopped_saturated",
        }
    }
}

/// Whether the predefined-time guarantee `T1 + T2` held (docs/model.md section 9).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Guarantee {
    /// Never saturated and docked before `T1 + T2`.
    Held,
    /// Never saturated, yet not docked by `T1 + T2` (a disturbance above `gamma`, the
    /// boundary layer or the regularisation can do this).
    Missed,
    /// The actuators saturated: the theorem's premise failed, the bound is void.
    VoidSaturated,
    /// The controller makes no time guarantee (Lyapunov law).
    NotApplicable,
    /// The run ended (timeout) before `T1 + T2`, undocked and never saturated: too short
    /// to tell.
    Undecided,
}

impl Guarantee {
    /// Every verdict.
    pub const ALL: [Self; 5] = [
        Self::Held,
        Self::Missed,
        Self::VoidSaturated,
        Self::NotApplicable,
        Self::Undecided,
    ];

    /// The snake_case name used in `cases.csv` and by the Python package (`held`,
    /// `missed`, `void_saturated`, `not_applicable`, `undecided`).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Held => "held",
            Self::Missed => "missed",
            Self::VoidSaturated => "void_saturated",
            Self::NotApplicable => "not_applicable",
            Self::Undecided => "undecided",
        }
    }
}

/// One stage separation as it happened.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Separation {
    /// Separation number `n` (1-based).
    pub n: u32,
    /// Time, s.
    pub t_s: f64,
    /// Chaser mass just after, kg.
    pub mass_after_kg: f64,
    /// Chaser velocity change, m/s, chaser RTN.
    pub dv_rtn_mps: [f64; 3],
}

/// Summary of a run.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Summary {
    /// How the run ended.
    pub outcome: Outcome,
    /// Time of the ending event (docking, contact) or of the timeout, s.
    pub end_time_s: f64,
    /// Distance to the docking point at the end, m.
    pub final_position_error_m: f64,
    /// Relative speed at the end, m/s.
    pub final_velocity_error_mps: f64,
    /// Smallest centre distance over the run (at control instants and the end), m.
    pub min_distance_m: f64,
    /// Control delta-v, integral of |u| dt, m/s.
    pub delta_v_mps: f64,
    /// Control steps taken.
    pub control_steps: u64,
    /// Control steps whose demand was clipped.
    pub saturated_steps: u64,
    /// `saturated_steps / control_steps`.
    pub saturated_fraction: f64,
    /// Largest demanded acceleration norm, m/s^2.
    pub peak_demand_mps2: f64,
    /// `T1 + T2` of the controller, s, if it has one.
    pub guarantee_time_s: Option<f64>,
    /// Whether the predefined-time guarantee held.
    pub guarantee: Guarantee,
    /// The stage separations.
    pub separations: Vec<Separation>,
    /// Propellant used, kg.
    pub propellant_kg: f64,
    /// Delta-v from the thrusters alone, integral of |F_thrust|/m dt, m/s.
    pub thruster_delta_v_mps: f64,
    /// Coulomb impulse, integral of |F_coulomb| dt, N s.
    pub coulomb_impulse_ns: f64,
    /// Largest total thruster current, sum over thrusters of `I+ + I-`, A.
    pub peak_current_a: f64,
    /// Largest charge-balance residual, A.
    pub max_charge_residual_a: f64,
    /// Chaser mass at the end, kg.
    pub final_mass_kg: f64,
    /// What the plasma did: the largest potential error, the guns' currents and energy
    /// (allocated runs with `[environment.plasma]` only; its fields sit in the summary
    /// itself when serialised).
    #[cfg_attr(feature = "serde", serde(flatten, default))]
    pub plasma: Option<PlasmaSummary>,
    /// What the error models drew and the largest knowledge errors (runs with
    /// `[uncertainty]` only; the errors sit in the summary itself when serialised, the
    /// draws under `draws`).
    #[cfg_attr(feature = "serde", serde(flatten, default))]
    pub uncertainty: Option<UncertaintySummary>,
}

/// A complete run: time series and summary.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SimResult {
    /// Decimated records, in time order.
    pub records: Vec<Record>,
    /// The summary.
    pub summary: Summary,
}
