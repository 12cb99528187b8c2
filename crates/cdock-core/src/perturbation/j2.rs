//! Earth oblateness: the J2 zonal harmonic.

use nalgebra::Vector3;

use super::{Perturbation, PerturbationError, check_acceleration, check_positive};
use crate::check::finite;
use crate::constants::{J2_EARTH, MU_EARTH_M3_S2, R_EARTH_M};
use crate::orbit::{CartesianState, OrbitError, check_mu};
use crate::param::{
    DefaultKind::{Computed, Value},
    Range,
};

/// The J2 term of the central body's gravity field, about the ECI z axis (Earth's pole;
/// the difference between ECI z and the true pole, a fraction of a degree, is neglected).
///
/// With `r = |r|`, `k = -(3/2) J2 mu R_eq^2 / r^5` and `zeta = z^2 / r^2`:
/// `a = k (x (1 - 5 zeta), y (1 - 5 zeta), z (3 - 5 zeta))` (m/s^2, ECI), the gradient of
/// the potential `-(mu J2 R_eq^2 / (2 r^3)) (3 z^2 / r^2 - 1)` (Vallado 4th ed., eq 8-30).
/// At 400 km altitude over the equator it is about 0.0125 m/s^2, pointing to the Earth.
/// Default: Earth (constants of [`crate::constants`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct J2Gravity {
    /// Gravitational parameter, m^3/s^2, > 0.
    pub mu_m3_s2: f64,
    /// J2, dimensionless, finite.
    pub j2: f64,
    /// Equatorial (reference) radius, m, > 0.
    pub r_eq_m: f64,
}

impl Default for J2Gravity {
    fn default() -> Self {
        Self {
            mu_m3_s2: MU_EARTH_M3_S2,
            j2: J2_EARTH,
            r_eq_m: R_EARTH_M,
        }
    }
}

impl J2Gravity {
    /// Checks the constants.
    ///
    /// # Errors
    /// [`OrbitError::NonPositiveMu`] / [`OrbitError::NonFinite`] (as
    /// [`PerturbationError::Orbit`]) for mu, [`PerturbationError::NonPositive`] or
    /// [`PerturbationError::NonFinite`] for the others.
    pub fn validate(&self) -> Result<(), PerturbationError> {
        check_mu(self.mu_m3_s2)?;
        finite("J2 (dimensionless)", self.j2)?;
        check_positive("equatorial radius (m)", self.r_eq_m)?;
        Ok(())
    }
}

impl Perturbation for J2Gravity {
    /// J2 acceleration, m/s^2, ECI; independent of time.
    ///
    /// # Errors
    /// [`OrbitError::ZeroRadius`] (as [`PerturbationError::Orbit`]) for `r = 0`.
    #[inline]
    fn acceleration_eci(
        &self,
        _t_s: f64,
        state: &CartesianState,
    ) -> Result<Vector3<f64>, PerturbationError> {
        let r_vec = state.r_m;
        let r2 = r_vec.norm_squared();
        if r2.is_nan() || r2 <= 0.0 {
            return Err(OrbitError::ZeroRadius { r_m: r2 }.into());
        }
        let r = crate::math::sqrt(r2);
        let zeta = r_vec.z * r_vec.z / r2;
        let k = -1.5 * self.j2 * self.mu_m3_s2 * self.r_eq_m * self.r_eq_m / (r2 * r2 * r);
        check_acceleration(Vector3::new(
            k * r_vec.x * (1.0 - 5.0 * zeta),
            k * r_vec.y * (1.0 - 5.0 * zeta),
            k * r_vec.z * (3.0 - 5.0 * zeta),
        ))
    }
}

crate::param::settings! {
    /// Earth oblateness (J2).
    #[derive(Copy)]
    pub struct J2Settings {
        /// Switch J2 on.
        enabled: bool = true; "-", Range::choice("true or false"), Value,
        /// Second zonal harmonic.
        j2: f64 = J2_EARTH; "-", Range::FINITE.described("finite"), Value,
        /// Equatorial radius of the central body.
        r_eq_m: f64 = R_EARTH_M; "m", Range::POSITIVE, Value,
        /// Gravitational parameter in the J2 term.
        mu_m3_s2: Option<f64> = None; "m^3/s^2", Range::POSITIVE, Computed("`orbit.mu_m3_s2`"),
    }
}
