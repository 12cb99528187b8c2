//! The configuration (`cdock_config`): everything the onboard step needs, in SI units,
//! as fixed-size C structs, and its validation into cdock-core's runtime objects
//! ([`Parts`]): the PTSMC controller, the allocator configuration and the potential rules.
//!
//! Every field is checked against the range its documentation states; the first field out
//! of range gives its own [`cdock_status`] code. Fields that the chosen options do not use
//! (the glide of a held reference, the gun's numbers without a gun, the Debye length of
//! another Coulomb model, thruster slots past `thruster_count`) are not read.

use cdock_core::allocation::{AllocatorConfig, MAX_THRUSTERS, Objective, ThrusterLayout};
use cdock_core::control::{
    ActuatorLimit, Approach, DockingGeometry, Ptsmc, PtsmcParams, Reference,
};
use cdock_core::coulomb::{CoulombInteraction, CoulombModel, SpherePair};
use cdock_core::math::UNIT_NORM_TOLERANCE;
use cdock_core::onboard::{FinalPotentials, PotentialRules};
use cdock_core::thruster::{ChargeGun, Electrospray, GunKind};
use nalgebra::Vector3;

use crate::status::cdock_status::{self, *};

/// Capacity of `cdock_config::thrusters` (cdock-core's `MAX_THRUSTERS`).
pub const CDOCK_MAX_THRUSTERS: usize = 12;
const _: () = assert!(CDOCK_MAX_THRUSTERS == MAX_THRUSTERS);

/// Tolerance on the norm of a unit direction (`| |v| - 1 | <= 1e-9`, dimensionless;
/// cdock-core's `UNIT_NORM_TOLERANCE`): thruster directions and the docking axis.
pub const CDOCK_UNIT_TOLERANCE: f64 = 1e-9;
const _: () = assert!(CDOCK_UNIT_TOLERANCE == UNIT_NORM_TOLERANCE);

/// `cdock_reference::approach`: the reference sits at the docking point from the start.
pub const CDOCK_APPROACH_HOLD: u32 = 0;
/// `cdock_reference::approach`: a minimum-jerk glide from `glide_start_lvlh_m` at `t = 0`
/// to the docking point at `t = glide_duration_s`, held there afterwards.
pub const CDOCK_APPROACH_GLIDE: u32 = 1;

/// `cdock_coulomb::model`: isolated point charges in vacuum.
pub const CDOCK_COULOMB_POINT: u32 = 0;
/// `cdock_coulomb::model`: Debye-shielded plasma (`debye_length_m`).
pub const CDOCK_COULOMB_DEBYE: u32 = 1;
/// `cdock_coulomb::model`: two-sphere elastance (mutual induction).
pub const CDOCK_COULOMB_TWO_SPHERE: u32 = 2;

/// `cdock_allocator_settings::gun_kind`: no charge-control gun.
pub const CDOCK_GUN_NONE: u32 = 0;
/// `cdock_allocator_settings::gun_kind`: an electron gun (emitting raises the charge).
pub const CDOCK_GUN_ELECTRON: u32 = 1;
/// `cdock_allocator_settings::gun_kind`: an ion gun (emitting lowers the charge).
pub const CDOCK_GUN_ION: u32 = 2;

/// `cdock_allocator_settings::objective`: `sum_j (I_j+^2 + I_j-^2) + w_g I_g^2`, A^2.
pub const CDOCK_OBJECTIVE_SUM_OF_SQUARES: u32 = 0;
/// `cdock_allocator_settings::objective`: `sum_j (I_j+ + I_j-) + w_g I_g`, A.
pub const CDOCK_OBJECTIVE_TOTAL_CURRENT: u32 = 1;

/// `cdock_potential_rules::final_potentials`: inside the final distance the chaser is held
/// at `V_c = 0` and `|V_t|` within the safe difference.
pub const CDOCK_FINAL_POTENTIALS_ZERO: u32 = 0;
/// `cdock_potential_rules::final_potentials`: inside the final distance only
/// `|V_t - V_c|` is limited to the safe difference.
pub const CDOCK_FINAL_POTENTIALS_EQUAL: u32 = 1;

/// The PTSMC law (docs/model.md sections 8, 9): gains, predefined times (the horizon) and
/// scales, and the optional per-axis force limit of its command.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct cdock_ptsmc {
    /// Predefined time of the sliding phase `T1`, s (finite, > 0).
    pub t1_s: f64,
    /// Predefined time of the reaching phase `T2`, s (finite, > 0).
    pub t2_s: f64,
    /// Exponent `m1` of `Phi_1` (dimensionless, >= 1).
    pub m1: f64,
    /// Exponent `q1` of `Phi_1` (dimensionless, in `(0, 1/m1]`).
    pub q1: f64,
    /// Exponent `m2` of `Phi_2` (dimensionless, >= 1).
    pub m2: f64,
    /// Exponent `q2` of `Phi_2` (dimensionless, in `(0, 1/m2]`).
    pub q2: f64,
    /// Length scale `L`, m (finite, > 0): errors are divided by it before `Phi_1`.
    pub length_scale_m: f64,
    /// Time scale `tau`, s (finite, > 0): `Phi_2` acts on `z = tau sigma`.
    pub time_scale_s: f64,
    /// Switching gain `gamma`, m/s^2 (finite, >= 0).
    pub gamma_mps2: f64,
    /// Boundary layer `eps_b` of the switching term (dimensionless, finite, >= 0).
    pub boundary_layer: f64,
    /// Radius of the linear ball of both `Phi` (dimensionless, finite, >= 0).
    pub phi_radius: f64,
    /// Gravitational parameter of the controller's model, m^3/s^2 (finite, > 0).
    pub mu_m3_s2: f64,
    /// Per-axis force limit of the command, N, chaser RTN (each finite, > 0), used when
    /// `use_force_limit` is 1.
    pub force_limit_n: [f64; 3],
    /// 1: the command is clipped to `force_limit_n`; 0: no limit (the allocator is the
    /// limit).
    pub use_force_limit: u32,
    /// Unused; 0.
    pub reserved: u32,
}

/// The reference trajectory: where the chaser docks and how the reference gets there
/// (docs/model.md sections 9, 11).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct cdock_reference {
    /// Target sphere radius `R_t` of the docking geometry, m (finite, > 0).
    pub radius_target_m: f64,
    /// Chaser sphere radius `R_c` of the docking geometry, m (finite, > 0).
    pub radius_chaser_m: f64,
    /// Stand-off margin between the spheres at docking, m (finite, >= 0).
    pub margin_m: f64,
    /// Docking axis, target LVLH, unit vector (within `CDOCK_UNIT_TOLERANCE`): the docking
    /// point is `(R_t + R_c + margin) axis`.
    pub axis_lvlh: [f64; 3],
    /// Glide start point, m, target LVLH (finite; `CDOCK_APPROACH_GLIDE` only).
    pub glide_start_lvlh_m: [f64; 3],
    /// Glide duration, s (finite, > 0; `CDOCK_APPROACH_GLIDE` only).
    pub glide_duration_s: f64,
    /// `CDOCK_APPROACH_HOLD` or `CDOCK_APPROACH_GLIDE`.
    pub approach: u32,
    /// Unused; 0.
    pub reserved: u32,
}

/// One bipolar electrospray thruster (docs/model.md section 4).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct cdock_thruster {
    /// Direction of the force on the chaser, chaser body frame (= chaser RTN), unit vector
    /// (within `CDOCK_UNIT_TOLERANCE`).
    pub direction_body: [f64; 3],
    /// Maximum current `I_max` of each polarity, A (finite, > 0).
    pub current_max_a: f64,
    /// Extraction voltage `V_th`, V (finite, > 0).
    pub v_th_v: f64,
    /// Propellant specific charge `q/m`, C/kg (finite, > 0).
    pub q_over_m_c_per_kg: f64,
}

/// The spheres and the Coulomb model the allocator plans with (docs/model.md section 3).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct cdock_coulomb {
    /// Target sphere radius `R_t`, m (finite, > 0).
    pub radius_target_m: f64,
    /// Chaser sphere radius `R_c`, m (finite, > 0).
    pub radius_chaser_m: f64,
    /// Coulomb constant `k_c`, N m^2/C^2 (finite, > 0; CODATA 8.9875517862e9).
    pub coulomb_constant_n_m2_c2: f64,
    /// Debye length `lambda_D`, m (finite, > 0; `CDOCK_COULOMB_DEBYE` only).
    pub debye_length_m: f64,
    /// `CDOCK_COULOMB_POINT`, `CDOCK_COULOMB_DEBYE` or `CDOCK_COULOMB_TWO_SPHERE`.
    pub model: u32,
    /// Unused; 0.
    pub reserved: u32,
}

/// The allocator's limits, gun and settings (docs/model.md sections 4-7). Its solver
/// tolerances and iteration caps are cdock-core's defaults (`Tolerances::DEFAULT`).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct cdock_allocator_settings {
    /// Chaser potential limit `V_c,max`, V (finite, >= 0; 0 turns the Coulomb force off).
    pub chaser_voltage_max_v: f64,
    /// Target potential limit `V_t,max`, V (finite, >= 0).
    pub target_voltage_max_v: f64,
    /// Gun beam energy `E_g`, eV (finite, > 0; with a gun only).
    pub gun_beam_energy_ev: f64,
    /// Gun maximum current `I_g,max`, A (finite, > 0; with a gun only).
    pub gun_current_max_a: f64,
    /// Weight `w_g` of the gun current in the objective (dimensionless, finite, > 0).
    pub gun_weight: f64,
    /// Width below which the `V_c` search stops splitting an interval, V (finite, > 0).
    pub search_tolerance_v: f64,
    /// `CDOCK_GUN_NONE`, `CDOCK_GUN_ELECTRON` or `CDOCK_GUN_ION`.
    pub gun_kind: u32,
    /// `CDOCK_OBJECTIVE_SUM_OF_SQUARES` or `CDOCK_OBJECTIVE_TOTAL_CURRENT`.
    pub objective: u32,
    /// Uniform grid points over `[-V_c,lim, V_c,lim]` of the environment fallback and the
    /// grid searches (3 to 64).
    pub grid_points: u32,
    /// Unused; 0.
    pub reserved: u32,
}

/// The potential rules near contact and the plasma current (docs/model.md section 11).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct cdock_potential_rules {
    /// Centre distance, m (finite, >= 0), below which `|V_t - V_c|` must stay within
    /// `safe_potential_difference_v`.
    pub final_distance_m: f64,
    /// Largest `|V_t - V_c|` inside the final distance, V (finite, >= 0).
    pub safe_potential_difference_v: f64,
    /// Net positive current the chaser collects from the plasma `I_env`, A (finite).
    pub environment_current_a: f64,
    /// `CDOCK_FINAL_POTENTIALS_ZERO` or `CDOCK_FINAL_POTENTIALS_EQUAL`.
    pub final_potentials: u32,
    /// Unused; 0.
    pub reserved: u32,
}

/// Everything the onboard step needs: the controller, its reference, the thrusters, the
/// Coulomb model, the allocator's settings and the potential rules. SI units throughout.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct cdock_config {
    /// The PTSMC law.
    pub ptsmc: cdock_ptsmc,
    /// The reference trajectory.
    pub reference: cdock_reference,
    /// The thrusters `thrusters[0..thruster_count]`, in layout order (the order of the
    /// output currents); the slots past `thruster_count` are not read.
    pub thrusters: [cdock_thruster; CDOCK_MAX_THRUSTERS],
    /// Number of thrusters, 1 to `CDOCK_MAX_THRUSTERS`.
    pub thruster_count: u32,
    /// Unused; 0.
    pub reserved: u32,
    /// The Coulomb model of the plan.
    pub coulomb: cdock_coulomb,
    /// The allocator's limits, gun and settings.
    pub allocator: cdock_allocator_settings,
    /// The potential rules.
    pub rules: cdock_potential_rules,
}

/// The runtime objects a valid [`cdock_config`] describes.
#[derive(Debug, Clone, PartialEq)]
pub struct Parts {
    /// The controller.
    pub controller: Ptsmc,
    /// The allocator's configuration (validated).
    pub allocator: AllocatorConfig,
    /// The potential rules.
    pub rules: PotentialRules,
}

/// `Ok` when `ok(x)` holds (false for NaN in every range below), else `Err(code)`.
fn check(x: f64, ok: impl Fn(f64) -> bool, code: cdock_status) -> Result<f64, cdock_status> {
    if x.is_finite() && ok(x) {
        Ok(x)
    } else {
        Err(code)
    }
}

fn positive(x: f64, code: cdock_status) -> Result<f64, cdock_status> {
    check(x, |x| x > 0.0, code)
}

fn non_negative(x: f64, code: cdock_status) -> Result<f64, cdock_status> {
    check(x, |x| x >= 0.0, code)
}

/// A unit vector within [`CDOCK_UNIT_TOLERANCE`].
fn unit(v: &[f64; 3], code: cdock_status) -> Result<Vector3<f64>, cdock_status> {
    let v = Vector3::from(*v);
    let norm = v.norm();
    if norm.is_finite() && (norm - 1.0).abs() <= CDOCK_UNIT_TOLERANCE {
        Ok(v)
    } else {
        Err(code)
    }
}

/// `q` in `(0, 1/m]` with the 1e-12 relative slack of cdock-core's `PhiParams`.
fn exponent_q(q: f64, m: f64, code: cdock_status) -> Result<f64, cdock_status> {
    check(q, |q| q > 0.0 && q <= (1.0 / m) * (1.0 + 1e-12), code)
}

impl cdock_ptsmc {
    fn params(&self) -> Result<(PtsmcParams, Option<ActuatorLimit>), cdock_status> {
        let t1_s = positive(self.t1_s, CDOCK_ERR_CONFIG_T1)?;
        let t2_s = positive(self.t2_s, CDOCK_ERR_CONFIG_T2)?;
        let m1 = check(self.m1, |m| m >= 1.0, CDOCK_ERR_CONFIG_M1)?;
        let q1 = exponent_q(self.q1, m1, CDOCK_ERR_CONFIG_Q1)?;
        let m2 = check(self.m2, |m| m >= 1.0, CDOCK_ERR_CONFIG_M2)?;
        let q2 = exponent_q(self.q2, m2, CDOCK_ERR_CONFIG_Q2)?;
        let params = PtsmcParams {
            t1_s,
            t2_s,
            m1,
            q1,
            m2,
            q2,
            length_scale_m: positive(self.length_scale_m, CDOCK_ERR_CONFIG_LENGTH_SCALE)?,
            time_scale_s: positive(self.time_scale_s, CDOCK_ERR_CONFIG_TIME_SCALE)?,
            gamma_mps2: non_negative(self.gamma_mps2, CDOCK_ERR_CONFIG_GAMMA)?,
            boundary_layer: non_negative(self.boundary_layer, CDOCK_ERR_CONFIG_BOUNDARY_LAYER)?,
            phi_radius: non_negative(self.phi_radius, CDOCK_ERR_CONFIG_PHI_RADIUS)?,
            mu_m3_s2: positive(self.mu_m3_s2, CDOCK_ERR_CONFIG_MU)?,
        };
        let limit = match self.use_force_limit {
            0 => None,
            1 => {
                for f in self.force_limit_n {
                    positive(f, CDOCK_ERR_CONFIG_FORCE_LIMIT)?;
                }
                Some(
                    ActuatorLimit::try_new(Vector3::from(self.force_limit_n))
                        .map_err(|_| CDOCK_ERR_CONFIG_FORCE_LIMIT)?,
                )
            }
            _ => return Err(CDOCK_ERR_CONFIG_USE_FORCE_LIMIT),
        };
        Ok((params, limit))
    }
}

impl cdock_reference {
    fn reference(&self) -> Result<Reference, cdock_status> {
        let geometry = DockingGeometry::try_new(
            positive(self.radius_target_m, CDOCK_ERR_CONFIG_DOCKING_RADIUS_TARGET)?,
            positive(self.radius_chaser_m, CDOCK_ERR_CONFIG_DOCKING_RADIUS_CHASER)?,
            non_negative(self.margin_m, CDOCK_ERR_CONFIG_DOCKING_MARGIN)?,
            unit(&self.axis_lvlh, CDOCK_ERR_CONFIG_DOCKING_AXIS)?,
        )
        .map_err(|_| CDOCK_ERR_CONFIG_REJECTED)?;
        let approach = match self.approach {
            CDOCK_APPROACH_HOLD => Approach::Hold,
            CDOCK_APPROACH_GLIDE => {
                for x in self.glide_start_lvlh_m {
                    check(x, |_| true, CDOCK_ERR_CONFIG_GLIDE_START)?;
                }
                Approach::Glide {
                    start_lvlh_m: Vector3::from(self.glide_start_lvlh_m),
                    duration_s: positive(self.glide_duration_s, CDOCK_ERR_CONFIG_GLIDE_DURATION)?,
                }
            }
            _ => return Err(CDOCK_ERR_CONFIG_APPROACH),
        };
        Reference::try_new(geometry, approach).map_err(|_| CDOCK_ERR_CONFIG_REJECTED)
    }
}

impl cdock_thruster {
    fn electrospray(&self) -> Result<Electrospray, cdock_status> {
        Electrospray::try_new(
            unit(&self.direction_body, CDOCK_ERR_CONFIG_THRUSTER_DIRECTION)?,
            positive(self.current_max_a, CDOCK_ERR_CONFIG_THRUSTER_CURRENT_MAX)?,
            positive(self.v_th_v, CDOCK_ERR_CONFIG_THRUSTER_V_TH)?,
            positive(self.q_over_m_c_per_kg, CDOCK_ERR_CONFIG_THRUSTER_Q_OVER_M)?,
        )
        .map_err(|_| CDOCK_ERR_CONFIG_REJECTED)
    }
}

impl cdock_coulomb {
    fn interaction(&self) -> Result<CoulombInteraction, cdock_status> {
        let radius_target_m =
            positive(self.radius_target_m, CDOCK_ERR_CONFIG_SPHERE_RADIUS_TARGET)?;
        let radius_chaser_m =
            positive(self.radius_chaser_m, CDOCK_ERR_CONFIG_SPHERE_RADIUS_CHASER)?;
        let k_c = positive(
            self.coulomb_constant_n_m2_c2,
            CDOCK_ERR_CONFIG_COULOMB_CONSTANT,
        )?;
        let spheres = SpherePair::try_new(radius_target_m, radius_chaser_m)
            .and_then(|s| s.with_coulomb_constant(k_c))
            .map_err(|_| CDOCK_ERR_CONFIG_REJECTED)?;
        let model = match self.model {
            CDOCK_COULOMB_POINT => CoulombModel::PointCharge,
            CDOCK_COULOMB_DEBYE => CoulombModel::DebyeShielded {
                debye_length_m: positive(self.debye_length_m, CDOCK_ERR_CONFIG_DEBYE_LENGTH)?,
            },
            CDOCK_COULOMB_TWO_SPHERE => CoulombModel::TwoSphere,
            _ => return Err(CDOCK_ERR_CONFIG_COULOMB_MODEL),
        };
        CoulombInteraction::try_new(spheres, model).map_err(|_| CDOCK_ERR_CONFIG_REJECTED)
    }
}

impl cdock_config {
    /// The controller, the allocator configuration and the potential rules, after checking
    /// every field in the order of the struct.
    ///
    /// # Errors
    /// The [`cdock_status`] code of the first field out of its range;
    /// [`cdock_status::CDOCK_ERR_CONFIG_REJECTED`] when cdock-core refuses a combination
    /// of valid fields.
    pub fn parts(&self) -> Result<Parts, cdock_status> {
        let (params, limit) = self.ptsmc.params()?;
        let reference = self.reference.reference()?;
        let controller =
            Ptsmc::try_new(params, reference, limit).map_err(|_| CDOCK_ERR_CONFIG_REJECTED)?;

        let count = usize::try_from(self.thruster_count).unwrap_or(usize::MAX);
        let used = self
            .thrusters
            .get(..count)
            .filter(|t| !t.is_empty())
            .ok_or(CDOCK_ERR_CONFIG_THRUSTER_COUNT)?;
        let fallback = Electrospray::try_new(Vector3::x(), 1.0, 1.0, 1.0)
            .map_err(|_| CDOCK_ERR_CONFIG_REJECTED)?;
        let mut emitters = [fallback; CDOCK_MAX_THRUSTERS];
        for (slot, t) in emitters.iter_mut().zip(used) {
            *slot = t.electrospray()?;
        }
        let layout = ThrusterLayout::try_new(emitters.get(..count).unwrap_or(&[]))
            .map_err(|_| CDOCK_ERR_CONFIG_THRUSTER_COUNT)?;

        let coulomb = self.coulomb.interaction()?;
        let a = &self.allocator;
        let mut config = AllocatorConfig::new(
            layout,
            coulomb,
            non_negative(a.chaser_voltage_max_v, CDOCK_ERR_CONFIG_CHASER_VOLTAGE_MAX)?,
            non_negative(a.target_voltage_max_v, CDOCK_ERR_CONFIG_TARGET_VOLTAGE_MAX)?,
        );
        let gun_kind = match a.gun_kind {
            CDOCK_GUN_NONE => None,
            CDOCK_GUN_ELECTRON => Some(GunKind::Electron),
            CDOCK_GUN_ION => Some(GunKind::Ion),
            _ => return Err(CDOCK_ERR_CONFIG_GUN_KIND),
        };
        config.gun = match gun_kind {
            None => None,
            Some(kind) => Some(
                ChargeGun::try_new(
                    kind,
                    positive(a.gun_beam_energy_ev, CDOCK_ERR_CONFIG_GUN_BEAM_ENERGY)?,
                    positive(a.gun_current_max_a, CDOCK_ERR_CONFIG_GUN_CURRENT_MAX)?,
                )
                .map_err(|_| CDOCK_ERR_CONFIG_REJECTED)?,
            ),
        };
        config.objective = match a.objective {
            CDOCK_OBJECTIVE_SUM_OF_SQUARES => Objective::SumOfSquares,
            CDOCK_OBJECTIVE_TOTAL_CURRENT => Objective::TotalCurrent,
            _ => return Err(CDOCK_ERR_CONFIG_OBJECTIVE),
        };
        config.gun_weight = positive(a.gun_weight, CDOCK_ERR_CONFIG_GUN_WEIGHT)?;
        if !(3..=64).contains(&a.grid_points) {
            return Err(CDOCK_ERR_CONFIG_GRID_POINTS);
        }
        config.search.grid_points = a.grid_points;
        config.search.tolerance_v =
            positive(a.search_tolerance_v, CDOCK_ERR_CONFIG_SEARCH_TOLERANCE)?;
        config.validate().map_err(|_| CDOCK_ERR_CONFIG_REJECTED)?;

        let r = &self.rules;
        let rules = PotentialRules {
            final_distance_m: non_negative(r.final_distance_m, CDOCK_ERR_CONFIG_FINAL_DISTANCE)?,
            safe_potential_difference_v: non_negative(
                r.safe_potential_difference_v,
                CDOCK_ERR_CONFIG_SAFE_POTENTIAL_DIFFERENCE,
            )?,
            final_potentials: match r.final_potentials {
                CDOCK_FINAL_POTENTIALS_ZERO => FinalPotentials::Zero,
                CDOCK_FINAL_POTENTIALS_EQUAL => FinalPotentials::Equal,
                _ => return Err(CDOCK_ERR_CONFIG_FINAL_POTENTIALS),
            },
            environment_current_a: check(
                r.environment_current_a,
                |_| true,
                CDOCK_ERR_CONFIG_ENVIRONMENT_CURRENT,
            )?,
        };
        Ok(Parts {
            controller,
            allocator: config,
            rules,
        })
    }

    /// The configuration of `controller`, `allocator` and `rules` (the inverse of
    /// [`cdock_config::parts`]: `parts()` of the result gives back equal objects). Unused
    /// fields are zero.
    ///
    /// # Errors
    /// [`ConfigError`] for what the C configuration cannot hold.
    pub fn from_parts(
        controller: &Ptsmc,
        allocator: &AllocatorConfig,
        rules: &PotentialRules,
    ) -> Result<Self, ConfigError> {
        use cdock_core::control::Controller as _;
        let p = controller.params();
        let (use_force_limit, force_limit_n) = match controller.limit() {
            Some(l) => (1, l.force_max_n().into()),
            None => (0, [0.0; 3]),
        };
        let reference = controller.reference();
        let g = reference.geometry();
        let (approach, glide_start_lvlh_m, glide_duration_s) = match *reference.approach() {
            Approach::Hold => (CDOCK_APPROACH_HOLD, [0.0; 3], 0.0),
            Approach::Glide {
                start_lvlh_m,
                duration_s,
            } => (CDOCK_APPROACH_GLIDE, start_lvlh_m.into(), duration_s),
        };
        let mut thrusters = [cdock_thruster::default(); CDOCK_MAX_THRUSTERS];
        let layout = allocator.thrusters.as_slice();
        if layout.len() > CDOCK_MAX_THRUSTERS {
            return Err(ConfigError::TooManyThrusters {
                count: layout.len(),
            });
        }
        for (slot, t) in thrusters.iter_mut().zip(layout) {
            *slot = cdock_thruster {
                direction_body: t.direction_body().into(),
                current_max_a: t.current_max_a(),
                v_th_v: t.v_th_v(),
                q_over_m_c_per_kg: t.q_over_m_c_per_kg(),
            };
        }
        let spheres = allocator.coulomb.spheres();
        let (model, debye_length_m) = match allocator.coulomb.model() {
            CoulombModel::PointCharge => (CDOCK_COULOMB_POINT, 0.0),
            CoulombModel::DebyeShielded { debye_length_m } => (CDOCK_COULOMB_DEBYE, debye_length_m),
            CoulombModel::TwoSphere => (CDOCK_COULOMB_TWO_SPHERE, 0.0),
        };
        let (gun_kind, gun_beam_energy_ev, gun_current_max_a) = match &allocator.gun {
            None => (CDOCK_GUN_NONE, 0.0, 0.0),
            Some(gun) => (
                match gun.kind() {
                    GunKind::Electron => CDOCK_GUN_ELECTRON,
                    GunKind::Ion => CDOCK_GUN_ION,
                },
                gun.beam_energy_ev(),
                gun.current_max_a(),
            ),
        };
        if allocator.tolerances != cdock_core::allocation::Tolerances::DEFAULT {
            return Err(ConfigError::Tolerances);
        }
        Ok(Self {
            ptsmc: cdock_ptsmc {
                t1_s: p.t1_s,
                t2_s: p.t2_s,
                m1: p.m1,
                q1: p.q1,
                m2: p.m2,
                q2: p.q2,
                length_scale_m: p.length_scale_m,
                time_scale_s: p.time_scale_s,
                gamma_mps2: p.gamma_mps2,
                boundary_layer: p.boundary_layer,
                phi_radius: p.phi_radius,
                mu_m3_s2: p.mu_m3_s2,
                force_limit_n,
                use_force_limit,
                reserved: 0,
            },
            reference: cdock_reference {
                radius_target_m: g.radius_target_m(),
                radius_chaser_m: g.radius_chaser_m(),
                margin_m: g.margin_m(),
                axis_lvlh: g.axis_lvlh().into(),
                glide_start_lvlh_m,
                glide_duration_s,
                approach,
                reserved: 0,
            },
            thrusters,
            thruster_count: u32::try_from(layout.len()).unwrap_or(u32::MAX),
            reserved: 0,
            coulomb: cdock_coulomb {
                radius_target_m: spheres.radius_target_m(),
                radius_chaser_m: spheres.radius_chaser_m(),
                coulomb_constant_n_m2_c2: spheres.k_c_n_m2_c2(),
                debye_length_m,
                model,
                reserved: 0,
            },
            allocator: cdock_allocator_settings {
                chaser_voltage_max_v: allocator.chaser_voltage_max_v,
                target_voltage_max_v: allocator.target_voltage_max_v,
                gun_beam_energy_ev,
                gun_current_max_a,
                gun_weight: allocator.gun_weight,
                search_tolerance_v: allocator.search.tolerance_v,
                gun_kind,
                objective: match allocator.objective {
                    Objective::SumOfSquares => CDOCK_OBJECTIVE_SUM_OF_SQUARES,
                    Objective::TotalCurrent => CDOCK_OBJECTIVE_TOTAL_CURRENT,
                },
                grid_points: allocator.search.grid_points,
                reserved: 0,
            },
            rules: cdock_potential_rules {
                final_distance_m: rules.final_distance_m,
                safe_potential_difference_v: rules.safe_potential_difference_v,
                environment_current_a: rules.environment_current_a,
                final_potentials: match rules.final_potentials {
                    FinalPotentials::Zero => CDOCK_FINAL_POTENTIALS_ZERO,
                    FinalPotentials::Equal => CDOCK_FINAL_POTENTIALS_EQUAL,
                },
                reserved: 0,
            },
        })
    }
}

/// What a [`cdock_config`] cannot hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ConfigError {
    /// More thrusters than `CDOCK_MAX_THRUSTERS`.
    #[error("{count} thrusters: the onboard configuration holds at most {CDOCK_MAX_THRUSTERS}")]
    TooManyThrusters {
        /// The layout's count.
        count: usize,
    },
    /// Solver tolerances other than cdock-core's defaults (the onboard configuration
    /// does not carry them).
    #[error(
        "the allocator's solver tolerances differ from cdock-core's defaults, which the onboard library uses"
    )]
    Tolerances,
}
