//! Cannonball solar radiation pressure.

use nalgebra::Vector3;

use super::{
    Perturbation, PerturbationError, check_acceleration, check_area, check_mass, check_positive,
};
use crate::check::finite;
use crate::constants::{R_EARTH_M, SRP_1AU_N_M2};
use crate::orbit::CartesianState;
use crate::param::{
    DefaultKind::{Computed, Value},
    Range,
};

/// Cannonball solar radiation pressure:
/// `a = -(P C_R A / m) s_hat` (m/s^2, ECI), with `s_hat` the unit vector from the
/// spacecraft toward the Sun, so the acceleration points away from the Sun. The Sun is
/// taken as infinitely far (same direction for every spacecraft, pressure `P` fixed).
///
/// The Sun direction is a field: keep it constant, or update it between calls (it is not
/// re-validated in [`Perturbation::acceleration_eci`]; call [`Self::validate`] after
/// changing it).
///
/// With `cylindrical_shadow`, the spacecraft is in shadow (zero acceleration) when it is
/// on the night side (`r . s_hat < 0`) within the cylinder of radius `R_E` behind the
/// Earth (`|r - (r . s_hat) s_hat| < R_E`); off by default (no eclipse).
///
/// Default: the docs/model.md section 12 chaser, a sphere of radius 1 m (`A = pi m^2`) of
/// 150 kg, `C_R = 1.3`, `P` at 1 AU, the Sun along ECI +x (the March equinox), no shadow.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SolarRadiationPressure {
    /// Reflectivity coefficient C_R, dimensionless, in [1, 2] (1: absorbing, 2: mirror).
    pub reflectivity: f64,
    /// Cross-section area facing the Sun, m^2, > 0.
    pub area_m2: f64,
    /// Spacecraft mass, kg, > 0.
    pub mass_kg: f64,
    /// Radiation pressure at the spacecraft, N/m^2, > 0 (default: 1 AU value).
    pub pressure_n_m2: f64,
    /// Unit vector from the spacecraft toward the Sun, ECI.
    pub sun_direction_eci: Vector3<f64>,
    /// Switch the cylindrical Earth shadow on.
    pub cylindrical_shadow: bool,
}

impl Default for SolarRadiationPressure {
    fn default() -> Self {
        Self {
            reflectivity: 1.3,
            area_m2: core::f64::consts::PI,
            mass_kg: 150.0,
            pressure_n_m2: SRP_1AU_N_M2,
            sun_direction_eci: Vector3::x(),
            cylindrical_shadow: false,
        }
    }
}

impl SolarRadiationPressure {
    /// Checks every parameter.
    ///
    /// # Errors
    /// [`PerturbationError::ReflectivityOutOfRange`], [`PerturbationError::NonPositiveArea`],
    /// [`PerturbationError::NonPositiveMass`], [`PerturbationError::NonPositive`] (pressure),
    /// [`PerturbationError::NonFinite`] or [`PerturbationError::SunDirectionNotUnit`].
    pub fn validate(&self) -> Result<(), PerturbationError> {
        if !(1.0..=2.0).contains(&self.reflectivity) {
            return Err(PerturbationError::ReflectivityOutOfRange {
                c_r: self.reflectivity,
            });
        }
        check_area(self.area_m2)?;
        check_mass(self.mass_kg)?;
        check_positive("radiation pressure (N/m^2)", self.pressure_n_m2)?;
        for x in self.sun_direction_eci.iter() {
            finite("Sun direction component (ECI, dimensionless)", *x)?;
        }
        let norm = self.sun_direction_eci.norm();
        if (norm - 1.0).abs() > 1e-6 {
            return Err(PerturbationError::SunDirectionNotUnit { norm });
        }
        Ok(())
    }

    /// True when the spacecraft at ECI position `r_m` (m) is in the cylindrical shadow.
    #[must_use]
    pub fn in_shadow(&self, r_m: &Vector3<f64>) -> bool {
        let along = r_m.dot(&self.sun_direction_eci);
        along < 0.0 && (r_m - self.sun_direction_eci * along).norm() < R_EARTH_M
    }
}

impl Perturbation for SolarRadiationPressure {
    /// SRP acceleration, m/s^2, ECI; independent of time (the Sun direction is a field).
    ///
    /// # Errors
    /// [`PerturbationError::NonFinite`] if a parameter was left invalid (e.g. zero mass).
    fn acceleration_eci(
        &self,
        _t_s: f64,
        state: &CartesianState,
    ) -> Result<Vector3<f64>, PerturbationError> {
        if self.cylindrical_shadow && self.in_shadow(&state.r_m) {
            return Ok(Vector3::zeros());
        }
        let magnitude = self.pressure_n_m2 * self.reflectivity * self.area_m2 / self.mass_kg;
        check_acceleration(-self.sun_direction_eci * magnitude)
    }
}

crate::param::settings! {
    /// Cannonball solar radiation pressure, the Sun at infinity.
    #[derive(Copy)]
    pub struct SrpSettings {
        /// Switch SRP on.
        enabled: bool = false; "-", Range::choice("true or false"), Value,
        /// Reflectivity coefficient `C_R` (1 absorbing, 2 mirror).
        reflectivity: f64 = 1.3; "-", Range::new("[1, 2]", |x| (1.0..=2.0).contains(&x)), Value,
        /// Cross-section facing the Sun.
        area_m2: Option<f64> = None; "m^2", Range::POSITIVE, Computed("`pi R^2` of the craft's sphere"),
        /// Radiation pressure at the craft (default: at 1 AU).
        pressure_n_m2: f64 = SRP_1AU_N_M2; "N/m^2", Range::POSITIVE, Value,
        /// Unit vector toward the Sun, ECI.
        sun_direction_eci: [f64; 3] = [1.0, 0.0, 0.0]; "-", Range::FINITE.described("unit norm (within 1e-6)"), Value,
        /// Switch the cylindrical Earth shadow on.
        cylindrical_shadow: bool = false; "-", Range::choice("true or false"), Value,
    }
}
