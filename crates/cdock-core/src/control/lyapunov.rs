//! The paper's Lyapunov controller (eq 33, Theorem 1) on the MEE error, with the right
//! pseudo-inverse of `A` that docs/model.md section 7 prescribes.
//!
//! `xi = delta - delta_r` with `delta = Delta_t - Delta_c` and `delta_r = Delta_t -
//! Delta_r` where `Delta_r` are the elements of the reference point (the docking point of
//! the target LVLH frame and its motion). Then `xi = Delta_r - Delta_c`, and
//! `xi_dot = Pi - A(Delta_c) U` with `Pi = b(Delta_t) - b(Delta_c) - delta_r_dot
//! = Delta_r_dot - b(Delta_c)`, where `Delta_r_dot` follows from the Gauss equations for
//! the acceleration that keeps a point on the reference.
//!
//! `U = A^+ (Pi + P^-1 xi)`, `A^+ = (A^T W A)^-1 A^T W` with `W = diag(1/p_c^2, 1, 1, 1, 1,
//! 1)` (each row of `A` in comparable units). `V_dot = -xi^T xi` then holds only on the
//! range of `A`: the part of `xi` outside it (notably the `L` error of a near-equatorial
//! orbit, where row 6 of `A` vanishes) is not actuated.

use nalgebra::{Matrix3, Vector3, Vector6};

use super::reference::{Reference, ReferencePoint};
use super::{
    ActuatorLimit, ControlError, ControlInput, ControlOutput, Controller, apply_limit, check_mass,
};
use crate::check::check_param;
use crate::math::wrap_pi;
use crate::orbit::frames::{RelativeState, chaser_from_lvlh, rtn_angular_velocity, rtn_axes};
use crate::orbit::gauss::{gauss_matrix, kepler_drift, relative_mee};
use crate::orbit::relative::two_body_acceleration;
use crate::orbit::{CartesianState, Mee};
use crate::param::{DefaultKind::Computed, Range};

/// Parameters of the Lyapunov law.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LyapunovParams {
    /// Diagonal of `P^-1`, 1/s, for `(p, f, g, h, k, L)` (each > 0): the inverse time
    /// constants of the error decay.
    pub gain_inv_s: Vector6<f64>,
    /// Gravitational parameter, m^3/s^2 (> 0).
    pub mu_m3_s2: f64,
}

impl LyapunovParams {
    /// Equal time constant `time_constant_s` (s) on all six elements, Earth's `mu`.
    #[must_use]
    pub fn new(time_constant_s: f64) -> Self {
        Self {
            gain_inv_s: Vector6::repeat(1.0 / time_constant_s),
            mu_m3_s2: crate::constants::MU_EARTH_M3_S2,
        }
    }
}

/// The Lyapunov controller: validated parameters, the reference, an optional limit.
#[derive(Debug, Clone, PartialEq)]
pub struct Lyapunov {
    params: LyapunovParams,
    reference: Reference,
    limit: Option<ActuatorLimit>,
}

impl Lyapunov {
    /// A controller from validated parameters.
    ///
    /// # Errors
    /// [`ControlError::BadParameter`] for non-positive gains or `mu`.
    pub fn try_new(
        params: LyapunovParams,
        reference: Reference,
        limit: Option<ActuatorLimit>,
    ) -> Result<Self, ControlError> {
        for g in params.gain_inv_s.iter() {
            check_param("Lyapunov gain P^-1", *g, "1/s", "> 0", |x| x > 0.0)?;
        }
        check_param("mu", params.mu_m3_s2, "m^3/s^2", "> 0", |x| x > 0.0)?;
        Ok(Self {
            params,
            reference,
            limit,
        })
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &LyapunovParams {
        &self.params
    }

    /// The actuator limit, if any.
    #[must_use]
    pub fn limit(&self) -> Option<&ActuatorLimit> {
        self.limit.as_ref()
    }

    /// The reference elements `Delta_r` and their rate, for the target state and the
    /// reference point.
    ///
    /// # Errors
    /// [`ControlError::Orbit`] if the reference point is not on a closed orbit.
    pub fn reference_elements(
        &self,
        target: &CartesianState,
        point: &ReferencePoint,
    ) -> Result<(Mee, Vector6<f64>), ControlError> {
        let mu = self.params.mu_m3_s2;
        let rel = RelativeState {
            position_m: point.position_m,
            velocity_mps: point.velocity_mps,
        };
        let reference = chaser_from_lvlh(target, &rel)?;
        let m_ref = Mee::from_cartesian(&reference, mu)?;
        // Inertial acceleration of a point that follows rho_r(t) in the rotating frame.
        let c_t = rtn_axes(target)?;
        let omega = c_t.tr_mul(&rtn_angular_velocity(target));
        let r_t = target.r_m.norm();
        let omega_dot = omega * (-2.0 * target.r_m.dot(&target.v_mps) / (r_t * r_t));
        let (rho, rho_dot) = (point.position_m, point.velocity_mps);
        let a_rel = point.acceleration_mps2
            + omega.cross(&rho_dot) * 2.0
            + omega_dot.cross(&rho)
            + omega.cross(&omega.cross(&rho));
        let a_required = two_body_acceleration(&target.r_m, mu) + c_t * a_rel;
        let a_ng_eci = a_required - two_body_acceleration(&reference.r_m, mu);
        let a_ng_rtn = rtn_axes(&reference)?.tr_mul(&a_ng_eci);
        let rate = gauss_matrix(&m_ref, mu)? * a_ng_rtn + kepler_drift(&m_ref, mu)?;
        Ok((m_ref, rate))
    }
}

impl Controller for Lyapunov {
    fn step(&mut self, input: &ControlInput) -> Result<ControlOutput, ControlError> {
        let mass_kg = check_mass(input.mass_kg)?;
        let mu = self.params.mu_m3_s2;
        let target = input.target.to_cartesian(mu)?;
        let point = self.reference.at(input.t_s);
        let (m_ref, m_ref_rate) = self.reference_elements(&target, &point)?;

        let mut xi =
            relative_mee(&input.target, &input.chaser) - relative_mee(&input.target, &m_ref);
        xi.b = wrap_pi(xi.b);
        let pi = m_ref_rate - kepler_drift(&input.chaser, mu)?;

        let a = gauss_matrix(&input.chaser, mu)?;
        let p = input.chaser.p_m();
        let w = Vector6::new(1.0 / (p * p), 1.0, 1.0, 1.0, 1.0, 1.0);
        let at_w = a.transpose() * nalgebra::Matrix6::from_diagonal(&w);
        let normal: Matrix3<f64> = at_w * a;
        let inv = normal.try_inverse().ok_or(ControlError::BadParameter {
            name: "A^T W A (singular: the orbit has no control authority)",
            value: normal.determinant(),
            unit: "",
            range: "non-zero",
        })?;
        let pinv = inv * at_w;
        let equivalent: Vector3<f64> = pinv * pi;
        let reaching: Vector3<f64> = pinv * self.params.gain_inv_s.component_mul(&xi);
        let demand = equivalent + reaching;
        let (command, saturated) = apply_limit(self.limit.as_ref(), &demand, mass_kg);
        Ok(ControlOutput {
            accel_rtn_mps2: command,
            demand_rtn_mps2: demand,
            saturated,
            xi,
            sigma: Vector3::zeros(),
            equivalent_rtn_mps2: equivalent,
            switching_rtn_mps2: Vector3::zeros(),
            reaching_rtn_mps2: reaching,
        })
    }

    fn reference(&self) -> &Reference {
        &self.reference
    }
}

/// Default time constant of the Lyapunov law when no gains are given, s.
pub const LYAPUNOV_DEFAULT_TIME_CONSTANT_S: f64 = 2_000.0;

crate::param::settings! {
    /// Lyapunov MEE controller with the right pseudo-inverse of A (docs/model.md section 7).
    #[derive(Copy)]
    pub struct LyapunovSettings {
        /// One time constant for all six elements: `P^-1 = I / time_constant_s`. Give this or `gains_per_s`.
        time_constant_s: Option<f64> = None; "s", Range::POSITIVE, Computed("2000.0 when `gains_per_s` is absent"),
        /// Diagonal of `P^-1` for `(p, f, g, h, k, L)`.
        gains_per_s: Option<[f64; 6]> = None; "1/s", Range::POSITIVE.described("each > 0"), Computed("from `time_constant_s`"),
        /// Gravitational parameter of the controller's model.
        mu_m3_s2: Option<f64> = None; "m^3/s^2", Range::POSITIVE, Computed("`orbit.mu_m3_s2`"),
    }
}
