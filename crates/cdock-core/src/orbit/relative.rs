//! Relative motion of the chaser in the target's LVLH frame under two-body gravity
//! (docs/model.md sections 1 and 9): the part of the relative acceleration that does not depend
//! on the control.
//!
//! In the rotating frame with angular velocity `omega` (target LVLH, `omega = (0, 0,
//! |h_t|/r_t^2)` for a Keplerian target, see [`super::frames::rtn_angular_velocity`]):
//! `rho_ddot = C_t^T (a_c - a_t) - 2 omega x rho_dot - omega_dot x rho - omega x (omega x
//! rho) + C_t^T C_c u_c`, with `a = -mu r / |r|^3` and `omega_dot = -2 (r_dot_t / r_t)
//! omega` (angular momentum constant).

use nalgebra::{Matrix3, Vector3};

use super::frames::{RelativeState, rtn_angular_velocity, rtn_axes};
use super::{CartesianState, OrbitError, check_mu};

/// Two-body gravitational acceleration `-mu r / |r|^3`, m/s^2, ECI.
#[must_use]
pub fn two_body_acceleration(r_m: &Vector3<f64>, mu_m3_s2: f64) -> Vector3<f64> {
    let r2 = r_m.norm_squared();
    -r_m * (mu_m3_s2 / (r2 * crate::math::sqrt(r2)))
}

/// The relative state in the target LVLH frame together with what the control needs: the
/// rotation from the chaser's RTN frame into target LVLH and the uncontrolled relative
/// acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RelativeKinematics {
    /// `rho`, `rho_dot` in target LVLH (m, m/s).
    pub state: RelativeState,
    /// `C_t^T C_c`: chaser RTN components -> target LVLH components.
    pub chaser_rtn_to_lvlh: Matrix3<f64>,
    /// Relative acceleration with no control and two-body gravity on both craft, m/s^2,
    /// target LVLH.
    pub drift_mps2: Vector3<f64>,
}

/// Relative kinematics of `chaser` with respect to `target` (both ECI) for gravitational
/// parameter `mu_m3_s2`.
///
/// # Errors
/// [`OrbitError`] for a bad `mu` or a state without an orbit plane.
pub fn relative_kinematics(
    target: &CartesianState,
    chaser: &CartesianState,
    mu_m3_s2: f64,
) -> Result<RelativeKinematics, OrbitError> {
    let mu = check_mu(mu_m3_s2)?;
    let c_t = rtn_axes(target)?;
    let c_c = rtn_axes(chaser)?;
    let omega = c_t.tr_mul(&rtn_angular_velocity(target));
    let r_t = target.r_m.norm();
    let r_dot = target.r_m.dot(&target.v_mps) / r_t;
    let omega_dot = omega * (-2.0 * r_dot / r_t);
    let rho = c_t.tr_mul(&(chaser.r_m - target.r_m));
    let rho_dot = c_t.tr_mul(&(chaser.v_mps - target.v_mps)) - omega.cross(&rho);
    let da = two_body_acceleration(&chaser.r_m, mu) - two_body_acceleration(&target.r_m, mu);
    let drift = c_t.tr_mul(&da)
        - omega.cross(&rho_dot) * 2.0
        - omega_dot.cross(&rho)
        - omega.cross(&omega.cross(&rho));
    Ok(RelativeKinematics {
        state: RelativeState {
            position_m: rho,
            velocity_mps: rho_dot,
        },
        chaser_rtn_to_lvlh: c_t.tr_mul(&c_c),
        drift_mps2: drift,
    })
}
