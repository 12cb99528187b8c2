//! Atmospheric drag with an exponential atmosphere rotating with the Earth.

use nalgebra::Vector3;

use super::{
    Perturbation, PerturbationError, check_acceleration, check_area, check_mass, check_positive,
};
use crate::check::finite;
use crate::constants::{OMEGA_EARTH_RAD_S, R_EARTH_M};
use crate::math;
use crate::orbit::CartesianState;
use crate::param::{
    DefaultKind::{Computed, Value},
    Range,
};

/// One layer of a piecewise exponential atmosphere: `rho = density exp(-(h - base) / H)`
/// for altitudes `h` from `base_altitude_m` up to the next layer's base.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AtmosphereLayer {
    /// Base altitude of the layer, m.
    pub base_altitude_m: f64,
    /// Density at the base altitude, kg/m^3.
    pub density_kg_m3: f64,
    /// Scale height H, m.
    pub scale_height_m: f64,
}

/// A layer from the table's units (km, kg/m^3, km).
const fn layer(base_km: f64, density_kg_m3: f64, scale_km: f64) -> AtmosphereLayer {
    AtmosphereLayer {
        base_altitude_m: base_km * 1e3,
        density_kg_m3,
        scale_height_m: scale_km * 1e3,
    }
}

/// The exponential atmosphere of Vallado, *Fundamentals of Astrodynamics and
/// Applications*, 4th ed., Table 8-4 (CIRA-72 with the 1976 U.S. Standard Atmosphere,
/// 0 to 1000 km). The last layer is extrapolated above 1000 km, which gives a negligible
/// density at GEO (~1e-71 kg/m^3).
pub const VALLADO_TABLE: [AtmosphereLayer; 28] = [
    layer(0.0, 1.225, 7.249),
    layer(25.0, 3.899e-2, 6.349),
    layer(30.0, 1.774e-2, 6.682),
    layer(40.0, 3.972e-3, 7.554),
    layer(50.0, 1.057e-3, 8.382),
    layer(60.0, 3.206e-4, 7.714),
    layer(70.0, 8.770e-5, 6.549),
    layer(80.0, 1.905e-5, 5.799),
    layer(90.0, 3.396e-6, 5.382),
    layer(100.0, 5.297e-7, 5.877),
    layer(110.0, 9.661e-8, 7.263),
    layer(120.0, 2.438e-8, 9.473),
    layer(130.0, 8.484e-9, 12.636),
    layer(140.0, 3.845e-9, 16.149),
    layer(150.0, 2.070e-9, 22.523),
    layer(180.0, 5.464e-10, 29.740),
    layer(200.0, 2.789e-10, 37.105),
    layer(250.0, 7.248e-11, 45.546),
    layer(300.0, 2.418e-11, 53.628),
    layer(350.0, 9.518e-12, 53.298),
    layer(400.0, 3.725e-12, 58.515),
    layer(450.0, 1.585e-12, 60.828),
    layer(500.0, 6.967e-13, 63.822),
    layer(600.0, 1.454e-13, 71.835),
    layer(700.0, 3.614e-14, 88.667),
    layer(800.0, 1.170e-14, 124.64),
    layer(900.0, 5.245e-15, 181.05),
    layer(1000.0, 3.019e-15, 268.00),
];

/// Density model of [`ExponentialDrag`]. Altitude is above the sphere of the Earth's
/// equatorial radius, `h = |r| - R_E` (m); no oblateness, no solar activity.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Atmosphere {
    /// Vallado's piecewise table [`VALLADO_TABLE`] (default).
    #[default]
    ValladoTable,
    /// One layer everywhere: `rho = rho0 exp(-(h - h0) / H)`.
    SingleLayer(AtmosphereLayer),
}

impl Atmosphere {
    /// Checks a single layer's constants (the table needs no check).
    ///
    /// # Errors
    /// [`PerturbationError::NonPositive`] or [`PerturbationError::NonFinite`].
    pub fn validate(&self) -> Result<(), PerturbationError> {
        if let Self::SingleLayer(l) = self {
            finite("base altitude h0 (m)", l.base_altitude_m)?;
            check_positive("base density rho0 (kg/m^3)", l.density_kg_m3)?;
            check_positive("scale height H (m)", l.scale_height_m)?;
        }
        Ok(())
    }

    /// Density at altitude `altitude_m` (m), kg/m^3.
    ///
    /// # Errors
    /// [`PerturbationError::BelowSurface`] for a negative altitude,
    /// [`PerturbationError::NonFinite`] for a NaN/infinite one.
    pub fn density_kg_m3(&self, altitude_m: f64) -> Result<f64, PerturbationError> {
        finite("altitude (m)", altitude_m)?;
        if altitude_m < 0.0 {
            return Err(PerturbationError::BelowSurface { altitude_m });
        }
        let l = match self {
            Self::SingleLayer(l) => *l,
            // The first layer starts at 0 m, so the search always succeeds for h >= 0.
            Self::ValladoTable => VALLADO_TABLE
                .iter()
                .rev()
                .find(|l| l.base_altitude_m <= altitude_m)
                .copied()
                .unwrap_or(layer(0.0, 1.225, 7.249)),
        };
        Ok(l.density_kg_m3 * math::exp(-(altitude_m - l.base_altitude_m) / l.scale_height_m))
    }
}

/// Atmospheric drag: `a = -(1/2) rho C_D (A/m) |v_rel| v_rel` (m/s^2, ECI), with the
/// velocity relative to the atmosphere co-rotating with the Earth,
/// `v_rel = v - omega_E x r`, `omega_E = (0, 0, earth_rate_rad_s)` in ECI.
///
/// Default: the docs/model.md section 12 chaser, a sphere of radius 1 m (`A = pi m^2`) of
/// 150 kg, `C_D = 2.2`, Vallado's table, `omega_E = 7.292115e-5 rad/s`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ExponentialDrag {
    /// Drag coefficient C_D, dimensionless, > 0.
    pub drag_coefficient: f64,
    /// Cross-section area facing the flow, m^2, > 0.
    pub area_m2: f64,
    /// Spacecraft mass, kg, > 0.
    pub mass_kg: f64,
    /// Density model.
    pub atmosphere: Atmosphere,
    /// Rotation rate of the atmosphere about ECI z, rad/s, finite.
    pub earth_rate_rad_s: f64,
}

impl Default for ExponentialDrag {
    fn default() -> Self {
        Self {
            drag_coefficient: 2.2,
            area_m2: core::f64::consts::PI,
            mass_kg: 150.0,
            atmosphere: Atmosphere::ValladoTable,
            earth_rate_rad_s: OMEGA_EARTH_RAD_S,
        }
    }
}

impl ExponentialDrag {
    /// Checks every parameter.
    ///
    /// # Errors
    /// [`PerturbationError::NonPositiveDragCoefficient`],
    /// [`PerturbationError::NonPositiveArea`], [`PerturbationError::NonPositiveMass`],
    /// [`PerturbationError::NonFinite`] or the atmosphere's error.
    pub fn validate(&self) -> Result<(), PerturbationError> {
        if !(self.drag_coefficient.is_finite() && self.drag_coefficient > 0.0) {
            return Err(PerturbationError::NonPositiveDragCoefficient {
                c_d: self.drag_coefficient,
            });
        }
        check_area(self.area_m2)?;
        check_mass(self.mass_kg)?;
        finite("Earth rotation rate (rad/s)", self.earth_rate_rad_s)?;
        self.atmosphere.validate()
    }

    /// Velocity relative to the co-rotating atmosphere, m/s, ECI.
    #[must_use]
    pub fn relative_velocity(&self, state: &CartesianState) -> Vector3<f64> {
        let omega = Vector3::new(0.0, 0.0, self.earth_rate_rad_s);
        state.v_mps - omega.cross(&state.r_m)
    }
}

impl Perturbation for ExponentialDrag {
    /// Drag acceleration, m/s^2, ECI; independent of time.
    ///
    /// # Errors
    /// [`PerturbationError::BelowSurface`] when `|r| < R_E`, [`PerturbationError::NonFinite`]
    /// if a parameter was left invalid.
    fn acceleration_eci(
        &self,
        _t_s: f64,
        state: &CartesianState,
    ) -> Result<Vector3<f64>, PerturbationError> {
        let rho = self
            .atmosphere
            .density_kg_m3(state.r_m.norm() - R_EARTH_M)?;
        let v_rel = self.relative_velocity(state);
        let k = 0.5 * rho * self.drag_coefficient * self.area_m2 / self.mass_kg;
        check_acceleration(-v_rel * (k * v_rel.norm()))
    }
}

/// Density model of the drag.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum AtmosphereKind {
    /// Vallado's piecewise exponential table (0-1000 km, extrapolated above).
    #[default]
    Vallado,
    /// One exponential layer (`layer_*` keys).
    SingleLayer,
}

crate::param::settings! {
    /// Drag in an exponential atmosphere rotating with the Earth.
    #[derive(Copy)]
    pub struct DragSettings {
        /// Switch drag on.
        enabled: bool = false; "-", Range::choice("true or false"), Value,
        /// Drag coefficient `C_D`.
        drag_coefficient: f64 = 2.2; "-", Range::POSITIVE, Value,
        /// Cross-section facing the flow.
        area_m2: Option<f64> = None; "m^2", Range::POSITIVE, Computed("`pi R^2` of the craft's sphere"),
        /// Density model: Vallado's exponential table, or one layer from the `layer_*` keys.
        atmosphere: AtmosphereKind = AtmosphereKind::Vallado; "-", Range::choice("\"vallado\" or \"single_layer\""), Value,
        /// Single layer: base altitude `h0`.
        layer_base_altitude_m: Option<f64> = None; "m", Range::FINITE.described("finite"), Computed("required for `atmosphere = \"single_layer\"`"),
        /// Single layer: density at the base `rho0`.
        layer_density_kg_m3: Option<f64> = None; "kg/m^3", Range::POSITIVE, Computed("required for `atmosphere = \"single_layer\"`"),
        /// Single layer: scale height `H`.
        layer_scale_height_m: Option<f64> = None; "m", Range::POSITIVE, Computed("required for `atmosphere = \"single_layer\"`"),
        /// Rotation rate of the atmosphere about ECI z.
        earth_rate_rad_s: f64 = OMEGA_EARTH_RAD_S; "rad/s", Range::FINITE.described("finite"), Value,
    }
}

crate::param::choice!(AtmosphereKind);
