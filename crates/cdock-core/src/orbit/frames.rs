//! RTN frame of a spacecraft and the target's LVLH (Hill) frame (docs/model.md section 1).
//!
//! RTN: `r_hat = r/|r|`, `n_hat = (r x v)/|r x v|`, `t_hat = n_hat x r_hat`. The matrix
//! returned by [`rtn_axes`] has these unit vectors (ECI components) as its columns, so
//! `C * x_rtn = x_eci` and `C^T * x_eci = x_rtn`. The target's LVLH frame has the target's
//! RTN axes with its origin at the target.

use nalgebra::{Matrix3, Vector3};

use super::{CartesianState, OrbitError};

/// RTN axes of `state` as the columns (ECI components) of a rotation matrix `C`:
/// `C * x_rtn = x_eci`.
///
/// # Errors
/// [`OrbitError::ZeroRadius`] for `r = 0`, [`OrbitError::ZeroAngularMomentum`] when
/// `r x v = 0` (no orbit plane).
#[inline]
pub fn rtn_axes(state: &CartesianState) -> Result<Matrix3<f64>, OrbitError> {
    let r = state.r_m.norm();
    let has_radius = r > 0.0; // false for NaN too
    if !has_radius {
        return Err(OrbitError::ZeroRadius { r_m: r });
    }
    let h = state.angular_momentum();
    let h_norm = h.norm();
    // Relative to |r||v|: below ~1e-14 the direction of r x v is round-off.
    let has_plane = h_norm > 1e-14 * r * state.v_mps.norm() && h_norm.is_finite();
    if !has_plane {
        return Err(OrbitError::ZeroAngularMomentum { h_m2_s: h_norm });
    }
    let r_hat = state.r_m / r;
    let n_hat = h / h_norm;
    let t_hat = n_hat.cross(&r_hat);
    Ok(Matrix3::from_columns(&[r_hat, t_hat, n_hat]))
}

/// Rotates a vector from ECI into the RTN frame given by `axes` (from [`rtn_axes`]).
#[must_use]
#[inline]
pub fn eci_to_rtn(axes: &Matrix3<f64>, x_eci: &Vector3<f64>) -> Vector3<f64> {
    axes.tr_mul(x_eci)
}

/// Rotates a vector from the RTN frame given by `axes` (from [`rtn_axes`]) into ECI.
#[must_use]
pub fn rtn_to_eci(axes: &Matrix3<f64>, x_rtn: &Vector3<f64>) -> Vector3<f64> {
    axes * x_rtn
}

/// Angular velocity of the RTN frame of `state`, rad/s, in ECI components, from the
/// kinematics alone: `omega = (r x v)/|r|^2`. This is the frame's exact rate for Keplerian
/// motion; a perturbing acceleration `a_n` normal to the orbit adds a radial component
/// `|r| a_n / |r x v|`, which is neglected (it is ~1e-12 rad/s for the accelerations here).
#[must_use]
#[inline]
pub fn rtn_angular_velocity(state: &CartesianState) -> Vector3<f64> {
    state.angular_momentum() / state.r_m.norm_squared()
}

/// Position and velocity of the chaser relative to the target, in the target's LVLH frame.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RelativeState {
    /// `rho = C_t^T (r_c - r_t)`, m, target LVLH (radial, transverse, normal).
    pub position_m: Vector3<f64>,
    /// Rate of `rho` seen in the rotating LVLH frame, m/s, target LVLH:
    /// `C_t^T (v_c - v_t) - omega x rho` with `omega` from [`rtn_angular_velocity`].
    pub velocity_mps: Vector3<f64>,
}

/// The chaser's position and velocity in the target's LVLH frame (docs/model.md section 1).
///
/// # Errors
/// As [`rtn_axes`] for the target state.
pub fn relative_lvlh(
    target: &CartesianState,
    chaser: &CartesianState,
) -> Result<RelativeState, OrbitError> {
    Ok(relative_lvlh_with_axes(target, &rtn_axes(target)?, chaser))
}

/// [`relative_lvlh`] with the target's RTN axes already computed (`axes` must be
/// `rtn_axes(target)`), for a caller that has them.
#[must_use]
#[inline]
pub(crate) fn relative_lvlh_with_axes(
    target: &CartesianState,
    axes: &Matrix3<f64>,
    chaser: &CartesianState,
) -> RelativeState {
    let c = axes;
    let rho = c.tr_mul(&(chaser.r_m - target.r_m));
    let omega_lvlh = c.tr_mul(&rtn_angular_velocity(target));
    let rho_dot = c.tr_mul(&(chaser.v_mps - target.v_mps)) - omega_lvlh.cross(&rho);
    RelativeState {
        position_m: rho,
        velocity_mps: rho_dot,
    }
}

/// Inverse of [`relative_lvlh`]: the chaser's ECI state from the target's ECI state and
/// the chaser's position and velocity in the target LVLH frame.
///
/// # Errors
/// As [`rtn_axes`] for the target state.
pub fn chaser_from_lvlh(
    target: &CartesianState,
    relative: &RelativeState,
) -> Result<CartesianState, OrbitError> {
    let c = rtn_axes(target)?;
    let omega_lvlh = c.tr_mul(&rtn_angular_velocity(target));
    let r = target.r_m + c * relative.position_m;
    let v = target.v_mps + c * (relative.velocity_mps + omega_lvlh.cross(&relative.position_m));
    CartesianState::try_new(r, v)
}
