//! Predefined-time sliding-mode controller (paper eq 47, Theorem 2), in the well-posed
//! form of docs/model.md section 9, implemented directly in target-LVLH coordinates.
//!
//! With `L` the declared length scale (m) and `tau` the declared time scale (s):
//! - `xi_p = (rho - rho_r)/L` (dimensionless), `xi_v = (rho_dot - rho_r_dot)/L` (1/s);
//! - `sigma = xi_v + Phi_1(xi_p)/T1` (1/s) and `z = tau sigma` (dimensionless);
//! - the demand makes `sigma_dot = -(gamma/L) z/(|z| + eps_b) - Phi_2(z)/(tau T2)`, i.e.
//!   `z_dot = -Phi_2(z)/T2 - ...`, so that `z` reaches 0 within `T2` (Lemma 2) for a
//!   matched disturbance of norm at most `gamma` (m/s^2), and then `xi_p` within `T1`:
//!
//!   `rho_ddot_des = rho_r_ddot - L DPhi_1(xi_p) xi_v / T1 - gamma z/(|z| + eps_b)
//!                   - (L/(tau T2)) Phi_2(z)`,
//!   `u = (C_t^T C_c)^T (rho_ddot_des - drift)`.
//!
//! This is eq 47 with `sigma` on the position-level error: the paper's `epsilon` (3x6,
//! `d sigma / d Delta_c`) times `A(Delta_c)` is `zeta = (1/L) C_t^T C_c` (up to the sign of
//! the convention `delta = target - chaser`), a rotation scaled by `1/L`, so `zeta^-1`
//! exists; `epsilon Pi` is the drift term. A test checks `epsilon A` against this by finite
//! differences of `sigma` with respect to the chaser MEE.
//!
//! Boundary layer: with `eps_b > 0` the switching term is continuous; the reaching
//! guarantee then holds outside `|z| <= eps_b gamma_d/(gamma - gamma_d)` for a disturbance
//! of size `gamma_d < gamma`, and inside it `z` stays in a band of that size instead of
//! reaching 0 exactly.

use core::f64::consts::E;

use nalgebra::{Vector3, Vector6};

use super::phi::PhiParams;
use super::reference::Reference;
use super::{
    ActuatorLimit, ControlError, ControlInput, ControlOutput, Controller, apply_limit, check_mass,
};
use crate::check::check_param;
use crate::orbit::relative::{RelativeKinematics, relative_kinematics};
use crate::orbit::{CartesianState, Mee};
use crate::param::{
    DefaultKind::{Computed, Value},
    Range,
};

/// Parameters of the PTSMC law. [`PtsmcParams::new`] fills the documented defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PtsmcParams {
    /// Predefined time of the sliding phase `T1`, s (> 0).
    pub t1_s: f64,
    /// Predefined time of the reaching phase `T2`, s (> 0).
    pub t2_s: f64,
    /// `m1 >= 1` of `Phi_1` (acts on `xi_p`).
    pub m1: f64,
    /// `q1` in (0, 1/m1]; `m1 q1 <= 1/2` keeps the control bounded at the settling instant.
    pub q1: f64,
    /// `m2 >= 1` of `Phi_2` (acts on `z`).
    pub m2: f64,
    /// `q2` in (0, 1/m2].
    pub q2: f64,
    /// Length scale `L`, m (> 0): errors are divided by it before `Phi_1`.
    pub length_scale_m: f64,
    /// Time scale `tau`, s (> 0): `Phi_2` acts on `z = tau sigma`.
    pub time_scale_s: f64,
    /// Switching gain `gamma`, m/s^2 (>= 0): the bound on the matched disturbance.
    pub gamma_mps2: f64,
    /// Boundary layer `eps_b` (dimensionless, in `z`, >= 0; 0 = pure `sign`).
    pub boundary_layer: f64,
    /// Radius of the linear ball of both `Phi` (dimensionless, >= 0).
    pub phi_radius: f64,
    /// Gravitational parameter of the controller's model, m^3/s^2 (> 0).
    pub mu_m3_s2: f64,
}

impl PtsmcParams {
    /// Parameters with the defaults of [`PtsmcSettings`] (docs/model.md section 12: `m1 q1 =
    /// 0.45`, `m2 q2 = 0.8`, `tau = m1 q1 T1 / e`, `gamma = 1e-8 m/s^2`, boundary layer
    /// 0.01, `Phi` linear inside `|x| < 1e-4`) and Earth's `mu`.
    #[must_use]
    pub fn new(t1_s: f64, t2_s: f64, length_scale_m: f64) -> Self {
        PtsmcSettings {
            t1_s,
            t2_s,
            ..PtsmcSettings::default()
        }
        .params(length_scale_m, crate::constants::MU_EARTH_M3_S2)
    }

    /// The default time scale `tau = m1 q1 T1 / e`, s, for the current `m1, q1, T1`: it
    /// makes `|z| = 1` at rest with unit scaled error.
    #[must_use]
    pub fn default_time_scale_s(&self) -> f64 {
        self.m1 * self.q1 * self.t1_s / E
    }
}

/// Scaled tracking errors and sliding variable, target LVLH.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlidingState {
    /// `xi_p = (rho - rho_r)/L`, dimensionless.
    pub xi_p: Vector3<f64>,
    /// `xi_v = (rho_dot - rho_r_dot)/L`, 1/s.
    pub xi_v: Vector3<f64>,
    /// `sigma = xi_v + Phi_1(xi_p)/T1`, 1/s.
    pub sigma: Vector3<f64>,
}

/// The PTSMC controller: validated parameters, the reference, an optional actuator limit.
#[derive(Debug, Clone, PartialEq)]
pub struct Ptsmc {
    params: PtsmcParams,
    phi1: PhiParams,
    phi2: PhiParams,
    reference: Reference,
    limit: Option<ActuatorLimit>,
}

impl Ptsmc {
    /// A placeholder (not a valid controller: every field zero), only to be written in
    /// place and overwritten before use (`crate::onboard::OnboardState::init_in`).
    pub(crate) const PLACEHOLDER: Self = Self {
        params: PtsmcParams {
            t1_s: 0.0,
            t2_s: 0.0,
            m1: 0.0,
            q1: 0.0,
            m2: 0.0,
            q2: 0.0,
            length_scale_m: 0.0,
            time_scale_s: 0.0,
            gamma_mps2: 0.0,
            boundary_layer: 0.0,
            phi_radius: 0.0,
            mu_m3_s2: 0.0,
        },
        phi1: PhiParams::PLACEHOLDER,
        phi2: PhiParams::PLACEHOLDER,
        reference: Reference::PLACEHOLDER,
        limit: None,
    };

    /// A controller from validated parameters.
    ///
    /// # Errors
    /// [`ControlError::BadParameter`] for `T1, T2, L, tau <= 0`, `gamma < 0`,
    /// `eps_b < 0`, `mu <= 0`; [`ControlError::Phi`] for `m < 1` or `q` outside (0, 1/m].
    pub fn try_new(
        params: PtsmcParams,
        reference: Reference,
        limit: Option<ActuatorLimit>,
    ) -> Result<Self, ControlError> {
        let pos = |x: f64| x > 0.0;
        let nonneg = |x: f64| x >= 0.0;
        check_param("t1_s", params.t1_s, "s", "> 0", pos)?;
        check_param("t2_s", params.t2_s, "s", "> 0", pos)?;
        check_param("length_scale_m", params.length_scale_m, "m", "> 0", pos)?;
        check_param("time_scale_s", params.time_scale_s, "s", "> 0", pos)?;
        check_param("gamma_mps2", params.gamma_mps2, "m/s^2", ">= 0", nonneg)?;
        check_param(
            "boundary_layer",
            params.boundary_layer,
            "(dimensionless)",
            ">= 0",
            nonneg,
        )?;
        check_param("mu_m3_s2", params.mu_m3_s2, "m^3/s^2", "> 0", pos)?;
        let phi1 = PhiParams::try_new(params.m1, params.q1, params.phi_radius)?;
        let phi2 = PhiParams::try_new(params.m2, params.q2, params.phi_radius)?;
        Ok(Self {
            params,
            phi1,
            phi2,
            reference,
            limit,
        })
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &PtsmcParams {
        &self.params
    }

    /// The actuator limit, if any.
    #[must_use]
    pub fn limit(&self) -> Option<&ActuatorLimit> {
        self.limit.as_ref()
    }

    /// Scaled errors and the sliding variable for relative kinematics `rel` at `t_s`.
    ///
    /// # Errors
    /// [`ControlError::Phi`] if `Phi_1` overflows.
    pub fn sliding_variable(
        &self,
        rel: &RelativeKinematics,
        t_s: f64,
    ) -> Result<SlidingState, ControlError> {
        let (xi_p, xi_v) = self.scaled_errors(rel, t_s);
        let sigma = self.sigma(&xi_v, &self.phi1.eval(&xi_p)?);
        Ok(SlidingState { xi_p, xi_v, sigma })
    }

    /// `xi_p` (dimensionless) and `xi_v` (1/s) of [`SlidingState`].
    fn scaled_errors(&self, rel: &RelativeKinematics, t_s: f64) -> (Vector3<f64>, Vector3<f64>) {
        let r = self.reference.at(t_s);
        let l = self.params.length_scale_m;
        let xi_p = (rel.state.position_m - r.position_m) / l;
        let xi_v = (rel.state.velocity_mps - r.velocity_mps) / l;
        (xi_p, xi_v)
    }

    /// The sliding variable, 1/s, from `xi_v` and `Phi_1(xi_p)`.
    fn sigma(&self, xi_v: &Vector3<f64>, phi1_xi_p: &Vector3<f64>) -> Vector3<f64> {
        xi_v + phi1_xi_p / self.params.t1_s
    }

    /// The control law for given ECI states of both craft (see the module docs).
    ///
    /// # Errors
    /// As [`Controller::step`].
    pub fn step_cartesian(
        &self,
        t_s: f64,
        target: &CartesianState,
        chaser: &CartesianState,
        mass_kg: f64,
    ) -> Result<ControlOutput, ControlError> {
        let mass_kg = check_mass(mass_kg)?;
        let p = &self.params;
        let rel = relative_kinematics(target, chaser, p.mu_m3_s2)?;
        // As sliding_variable, with Phi_1's Jacobian from the same gain evaluation.
        let (xi_p, xi_v) = self.scaled_errors(&rel, t_s);
        let (phi1_xi_p, phi1_jacobian) = self.phi1.eval_with_jacobian(&xi_p)?;
        let sigma = self.sigma(&xi_v, &phi1_xi_p);
        let l = p.length_scale_m;
        let z = sigma * p.time_scale_s;
        let r = self.reference.at(t_s);

        let equivalent = r.acceleration_mps2 - rel.drift_mps2 - phi1_jacobian * xi_v * (l / p.t1_s);
        let switching = -z * (p.gamma_mps2 / (z.norm() + p.boundary_layer));
        let switching = if switching.iter().all(|x| x.is_finite()) {
            switching
        } else {
            Vector3::zeros() // z = 0 with eps_b = 0: sign(0) = 0
        };
        let reaching = -self.phi2.eval(&z)? * (l / (p.time_scale_s * p.t2_s));

        let to_rtn = rel.chaser_rtn_to_lvlh.transpose();
        let equivalent_rtn = to_rtn * equivalent;
        let switching_rtn = to_rtn * switching;
        let reaching_rtn = to_rtn * reaching;
        let demand = equivalent_rtn + switching_rtn + reaching_rtn;
        let (command, saturated) = apply_limit(self.limit.as_ref(), &demand, mass_kg);
        Ok(ControlOutput {
            accel_rtn_mps2: command,
            demand_rtn_mps2: demand,
            saturated,
            xi: Vector6::new(xi_p.x, xi_p.y, xi_p.z, xi_v.x, xi_v.y, xi_v.z),
            sigma,
            equivalent_rtn_mps2: equivalent_rtn,
            switching_rtn_mps2: switching_rtn,
            reaching_rtn_mps2: reaching_rtn,
        })
    }

    /// Predicted peak demand at the start, m/s^2 (norm), from the gains in closed form for
    /// a chaser at rest relative to the reference with scaled error `|xi_p| = norm_xi0`:
    /// `gamma + (L/(tau T2)) |Phi_2(z0)|` with `|z0| = (tau/T1) |Phi_1(xi0)|`. The drift
    /// compensation (~`n^2 |rho|`) is not included.
    ///
    /// # Errors
    /// [`ControlError::Phi`] if a `Phi` overflows at these gains (the run would too).
    pub fn initial_demand_mps2(&self, norm_xi0: f64) -> Result<f64, ControlError> {
        let p = &self.params;
        let x = Vector3::new(norm_xi0, 0.0, 0.0);
        let z0 = self.phi1.eval(&x)? * (p.time_scale_s / p.t1_s);
        let phi2 = self.phi2.eval(&z0)?.norm();
        Ok(p.gamma_mps2 + phi2 * p.length_scale_m / (p.time_scale_s * p.t2_s))
    }
}

impl Controller for Ptsmc {
    fn step(&mut self, input: &ControlInput) -> Result<ControlOutput, ControlError> {
        let mu = self.params.mu_m3_s2;
        let target = input.target.to_cartesian(mu)?;
        let chaser = input.chaser.to_cartesian(mu)?;
        self.step_cartesian(input.t_s, &target, &chaser, input.mass_kg)
    }

    fn reference(&self) -> &Reference {
        &self.reference
    }

    fn guarantee_time_s(&self) -> Option<f64> {
        Some(self.params.t1_s + self.params.t2_s)
    }
}

/// The sliding variable as a function of the chaser MEE, for the finite-difference check
/// of `zeta = epsilon A` (docs/model.md section 9).
///
/// # Errors
/// As [`Ptsmc::sliding_variable`].
pub fn sigma_of_mee(
    controller: &Ptsmc,
    t_s: f64,
    target: &Mee,
    chaser: &Mee,
) -> Result<Vector3<f64>, ControlError> {
    let mu = controller.params.mu_m3_s2;
    let rel = relative_kinematics(&target.to_cartesian(mu)?, &chaser.to_cartesian(mu)?, mu)?;
    Ok(controller.sliding_variable(&rel, t_s)?.sigma)
}

/// Default predefined times `T1 = T2`, s (10 h, docs/model.md section 12).
pub const DEFAULT_PREDEFINED_TIME_S: f64 = 36_000.0;

crate::param::settings! {
    /// Predefined-time sliding mode controller (docs/model.md sections 8, 9; defaults of section 12).
    #[derive(Copy)]
    pub struct PtsmcSettings {
        /// Predefined time of the sliding phase `T1`.
        t1_s: f64 = DEFAULT_PREDEFINED_TIME_S; "s", Range::POSITIVE, Value,
        /// Predefined time of the reaching phase `T2`.
        t2_s: f64 = DEFAULT_PREDEFINED_TIME_S; "s", Range::POSITIVE, Value,
        /// Exponent `m1` of `Phi_1`.
        m1: f64 = 1.0; "-", Range::new(">= 1", |x| x.is_finite() && x >= 1.0), Value,
        /// Exponent `q1` of `Phi_1`.
        q1: f64 = 0.45; "-", Range::POSITIVE.described("(0, 1/m1]; m1 q1 <= 1/2 keeps the control bounded"), Value,
        /// Exponent `m2` of `Phi_2`.
        m2: f64 = 1.0; "-", Range::new(">= 1", |x| x.is_finite() && x >= 1.0), Value,
        /// Exponent `q2` of `Phi_2`.
        q2: f64 = 0.8; "-", Range::POSITIVE.described("(0, 1/m2]"), Value,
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

impl PtsmcSettings {
    /// The law's parameters: `L` and `mu` as given, else `default_length_scale_m` (m) and
    /// `default_mu_m3_s2` (m^3/s^2); `tau` as given, else `m1 q1 T1 / e`.
    #[must_use]
    pub fn params(&self, default_length_scale_m: f64, default_mu_m3_s2: f64) -> PtsmcParams {
        let mut p = PtsmcParams {
            t1_s: self.t1_s,
            t2_s: self.t2_s,
            m1: self.m1,
            q1: self.q1,
            m2: self.m2,
            q2: self.q2,
            length_scale_m: self.length_scale_m.unwrap_or(default_length_scale_m),
            time_scale_s: 0.0,
            gamma_mps2: self.gamma_mps2,
            boundary_layer: self.boundary_layer,
            phi_radius: self.phi_radius,
            mu_m3_s2: self.mu_m3_s2.unwrap_or(default_mu_m3_s2),
        };
        p.time_scale_s = self.time_scale_s.unwrap_or(p.default_time_scale_s());
        p
    }
}
