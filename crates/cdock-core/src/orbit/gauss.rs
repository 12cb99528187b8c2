//! Gauss variational equations in modified equinoctial elements (paper eqs 11-23, docs/model.md
//! section 2): `Delta_dot = A(Delta) U + b(Delta)` with `U` the non-gravitational
//! acceleration in the spacecraft's RTN frame (m/s^2).
//!
//! Eq 13 as printed has `g` where `f` belongs in the `u3` term; matrix eq 18 is right and is
//! what [`gauss_matrix`] implements (a finite-difference Jacobian confirms it in the tests).

use nalgebra::{Matrix6x3, Vector3, Vector6};

use super::{Mee, MeeAux, OrbitError, check_mu};
use crate::math;

/// Matrix `A(Delta)` of eq 18: the rate of `(p [m], f, g, h, k, L [rad])` per unit RTN
/// acceleration, in `(m, 1, 1, 1, 1, rad)` per `(m/s^2)` per second.
///
/// # Errors
/// [`OrbitError::NonPositiveMu`] / [`OrbitError::NonFinite`] for a bad `mu_m3_s2`.
pub fn gauss_matrix(mee: &Mee, mu_m3_s2: f64) -> Result<Matrix6x3<f64>, OrbitError> {
    gauss_matrix_with(mee, &mee.aux(), mu_m3_s2)
}

/// [`gauss_matrix`] with `aux = mee.aux()` already computed.
#[inline]
fn gauss_matrix_with(mee: &Mee, a: &MeeAux, mu_m3_s2: f64) -> Result<Matrix6x3<f64>, OrbitError> {
    let mu = check_mu(mu_m3_s2)?;
    let (f, g, h, k, p) = (mee.f(), mee.g(), mee.h(), mee.k(), mee.p_m());
    let (sl, cl, w) = (a.sin_l, a.cos_l, a.w);
    let hk = h * sl - k * cl;
    let c = math::sqrt(p / mu);
    #[rustfmt::skip]
    let m = Matrix6x3::new(
        0.0, 2.0 * p / w,                  0.0,
        sl,  ((w + 1.0) * cl + f) / w,     -g * hk / w,
        -cl, ((w + 1.0) * sl + g) / w,     f * hk / w,
        0.0, 0.0,                          a.s2 * cl / (2.0 * w),
        0.0, 0.0,                          a.s2 * sl / (2.0 * w),
        0.0, 0.0,                          hk / w,
    );
    Ok(m * c)
}

/// Keplerian drift `b(Delta) = (0, 0, 0, 0, 0, sqrt(mu p) (w/p)^2)` of eq 19, in
/// `(m/s, 1/s, 1/s, 1/s, 1/s, rad/s)`.
///
/// # Errors
/// [`OrbitError::NonPositiveMu`] / [`OrbitError::NonFinite`] for a bad `mu_m3_s2`.
pub fn kepler_drift(mee: &Mee, mu_m3_s2: f64) -> Result<Vector6<f64>, OrbitError> {
    kepler_drift_with(mee, &mee.aux(), mu_m3_s2)
}

/// [`kepler_drift`] with `aux = mee.aux()` already computed.
#[inline]
fn kepler_drift_with(mee: &Mee, aux: &MeeAux, mu_m3_s2: f64) -> Result<Vector6<f64>, OrbitError> {
    let mu = check_mu(mu_m3_s2)?;
    let w = aux.w;
    let p = mee.p_m();
    let l_dot = math::sqrt(mu * p) * (w / p) * (w / p);
    Ok(Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, l_dot))
}

/// Element rates `A(Delta) u + b(Delta)` (eq 17) for an RTN acceleration `u_rtn_m_s2`
/// (m/s^2, the spacecraft's own RTN frame).
///
/// # Errors
/// As [`gauss_matrix`].
pub fn mee_rate(
    mee: &Mee,
    mu_m3_s2: f64,
    u_rtn_m_s2: &Vector3<f64>,
) -> Result<Vector6<f64>, OrbitError> {
    mee_rate_with(mee, &mee.aux(), mu_m3_s2, u_rtn_m_s2)
}

/// [`mee_rate`] with `aux = mee.aux()` already computed: the simulation's dynamics also
/// convert the elements to Cartesian, and `sin L`, `cos L` are the costly part of both.
///
/// # Errors
/// As [`gauss_matrix`].
#[inline]
pub(crate) fn mee_rate_with(
    mee: &Mee,
    aux: &MeeAux,
    mu_m3_s2: f64,
    u_rtn_m_s2: &Vector3<f64>,
) -> Result<Vector6<f64>, OrbitError> {
    Ok(
        gauss_matrix_with(mee, aux, mu_m3_s2)? * u_rtn_m_s2
            + kepler_drift_with(mee, aux, mu_m3_s2)?,
    )
}

/// Relative elements `delta = Delta_t - Delta_c` (eq 20) with the `L` difference wrapped
/// to (-pi, pi]; units `(m, 1, 1, 1, 1, rad)`.
#[must_use]
pub fn relative_mee(target: &Mee, chaser: &Mee) -> Vector6<f64> {
    let mut d = target.to_vector() - chaser.to_vector();
    d.b = math::wrap_pi(d.b);
    d
}
