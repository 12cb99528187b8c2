//! Classical (Keplerian) orbital elements and their link to MEE (paper eqs 1-6).

use core::f64::consts::PI;

use super::{CartesianState, Mee, OrbitError};
use crate::check::finite;
use crate::math;

/// Classical elements of a closed, non-retrograde-equatorial orbit.
///
/// Conventions where an angle is undefined: for `e = 0` the argument of periapsis is 0 and
/// `nu` is measured from the node; for `i = 0` the RAAN is 0. Angles are in [0, 2 pi).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ClassicalElements {
    /// Semi-major axis, m (> 0).
    pub a_m: f64,
    /// Eccentricity, in [0, 1).
    pub e: f64,
    /// Inclination, rad, in [0, pi).
    pub i_rad: f64,
    /// Right ascension of the ascending node, rad.
    pub raan_rad: f64,
    /// Argument of periapsis, rad.
    pub argp_rad: f64,
    /// True anomaly, rad.
    pub nu_rad: f64,
}

impl ClassicalElements {
    /// Validated classical elements (angles in rad, `a_m` in m).
    ///
    /// # Errors
    /// [`OrbitError::NonFinite`], [`OrbitError::NonPositiveSemiMajorAxis`] for `a <= 0`,
    /// [`OrbitError::NotClosed`] for `e` outside [0, 1),
    /// [`OrbitError::InclinationOutOfRange`] for `i` outside [0, pi).
    pub fn try_new(
        a_m: f64,
        e: f64,
        i_rad: f64,
        raan_rad: f64,
        argp_rad: f64,
        nu_rad: f64,
    ) -> Result<Self, OrbitError> {
        finite("a (m)", a_m)?;
        finite("e", e)?;
        finite("i (rad)", i_rad)?;
        finite("RAAN (rad)", raan_rad)?;
        finite("argp (rad)", argp_rad)?;
        finite("nu (rad)", nu_rad)?;
        if !(a_m > 0.0) {
            return Err(OrbitError::NonPositiveSemiMajorAxis { a_m });
        }
        if !(0.0..1.0).contains(&e) {
            return Err(OrbitError::NotClosed { e });
        }
        if !(0.0..PI).contains(&i_rad) {
            return Err(OrbitError::InclinationOutOfRange { i_rad });
        }
        Ok(Self {
            a_m,
            e,
            i_rad,
            raan_rad,
            argp_rad,
            nu_rad,
        })
    }

    /// ECI state for `mu_m3_s2` (m^3/s^2), through the MEE.
    ///
    /// # Errors
    /// As [`Mee::to_cartesian`].
    pub fn to_cartesian(&self, mu_m3_s2: f64) -> Result<CartesianState, OrbitError> {
        Mee::from_classical(self)?.to_cartesian(mu_m3_s2)
    }
}

impl Mee {
    /// MEE from classical elements, paper eqs 1-6 (`L` wrapped to [0, 2 pi)).
    ///
    /// # Errors
    /// As [`ClassicalElements::try_new`] (the input is re-validated) and [`Mee::try_new`].
    pub fn from_classical(c: &ClassicalElements) -> Result<Self, OrbitError> {
        let c = ClassicalElements::try_new(c.a_m, c.e, c.i_rad, c.raan_rad, c.argp_rad, c.nu_rad)?;
        let t = math::tan(0.5 * c.i_rad);
        let lon_peri = c.argp_rad + c.raan_rad;
        Self::try_new(
            c.a_m * (1.0 - c.e * c.e),
            c.e * math::cos(lon_peri),
            c.e * math::sin(lon_peri),
            t * math::cos(c.raan_rad),
            t * math::sin(c.raan_rad),
            math::wrap_two_pi(lon_peri + c.nu_rad),
        )
    }

    /// Classical elements of this orbit (conventions in [`ClassicalElements`]).
    ///
    /// # Errors
    /// [`OrbitError::NonFinite`] only if the elements overflow (not for a valid `Mee` of
    /// representable size).
    pub fn to_classical(&self) -> Result<ClassicalElements, OrbitError> {
        let e = self.eccentricity();
        let tan_half_i = math::sqrt(self.h() * self.h() + self.k() * self.k());
        let i = 2.0 * math::atan(tan_half_i);
        let raan = if tan_half_i > 0.0 {
            math::atan2(self.k(), self.h())
        } else {
            0.0
        };
        let lon_peri = if e > 0.0 {
            math::atan2(self.g(), self.f())
        } else {
            raan
        };
        ClassicalElements::try_new(
            self.p_m() / (1.0 - e * e),
            e,
            i,
            math::wrap_two_pi(raan),
            math::wrap_two_pi(lon_peri - raan),
            math::wrap_two_pi(self.l_rad() - lon_peri),
        )
    }
}
