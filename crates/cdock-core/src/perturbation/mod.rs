//! Perturbing accelerations on one spacecraft (docs/model.md section 2: J2, drag, solar
//! radiation pressure and a bounded test disturbance enter the Gauss equations as RTN
//! accelerations, for both craft).
//!
//! Every model implements [`Perturbation`]: the acceleration in ECI (m/s^2) from the
//! spacecraft's ECI [`CartesianState`], and the same acceleration in that spacecraft's RTN
//! frame (radial, transverse, normal; [`crate::orbit::frames::rtn_axes`]), which is what
//! the Gauss equations take. [`PerturbationSet`] sums the selected models.
//!
//! | model | acceleration | code |
//! |---|---|---|
//! | Earth oblateness | J2 zonal term, ECI z = Earth's pole | [`J2Gravity`] |
//! | solar radiation pressure | cannonball, optional cylindrical shadow | [`SolarRadiationPressure`] |
//! | drag | exponential atmosphere (Vallado table 8-4), co-rotating air | [`ExponentialDrag`] |
//! | test disturbance | seeded sum of sinusoids, norm <= declared bound, RTN | [`BoundedDisturbance`] |
//!
//! Parameter structs have public fields and a `validate()`; call it once after building
//! one ([`PerturbationSet::validate`] checks all its members). The accelerations check
//! their result and return an error rather than a NaN if a parameter was left invalid.

mod disturbance;
mod drag;
mod j2;
mod srp;

pub use disturbance::{
    BoundedDisturbance, DISTURBANCE_TERMS, DisturbanceParams, DisturbanceSettings,
};
pub use drag::{
    Atmosphere, AtmosphereKind, AtmosphereLayer, DragSettings, ExponentialDrag, VALLADO_TABLE,
};
pub use j2::{J2Gravity, J2Settings};
pub use srp::{SolarRadiationPressure, SrpSettings};

use nalgebra::{Matrix3, Vector3};

use crate::check::{NonFinite, Num, finite};
use crate::orbit::frames::{eci_to_rtn, rtn_axes, rtn_to_eci};
use crate::orbit::{CartesianState, OrbitError};

/// Errors of the perturbation models. Each names the value, with its unit, and the
/// allowed range.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PerturbationError {
    /// A number that must be finite was NaN or infinite.
    #[error(transparent)]
    NonFinite(#[from] NonFinite),
    /// A model constant that must be positive was not.
    #[error("{name} = {value} must be > 0", value = Num(*value))]
    NonPositive {
        /// Quantity with its unit.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// The spacecraft's area must be positive.
    #[error("area A = {area_m2} m^2 must be finite and > 0", area_m2 = Num(*area_m2))]
    NonPositiveArea {
        /// Area, m^2.
        area_m2: f64,
    },
    /// The spacecraft's mass must be positive.
    #[error("mass m = {mass_kg} kg must be finite and > 0", mass_kg = Num(*mass_kg))]
    NonPositiveMass {
        /// Mass, kg.
        mass_kg: f64,
    },
    /// The SRP reflectivity coefficient is outside [1, 2].
    #[error(
        "reflectivity coefficient C_R = {c_r} (dimensionless) must lie in [1, 2] (1 absorbing, 2 mirror)",
        c_r = Num(*c_r)
    )]
    ReflectivityOutOfRange {
        /// C_R given.
        c_r: f64,
    },
    /// The drag coefficient must be positive.
    #[error("drag coefficient C_D = {c_d} (dimensionless) must be finite and > 0", c_d = Num(*c_d))]
    NonPositiveDragCoefficient {
        /// C_D given.
        c_d: f64,
    },
    /// The Sun direction is not a unit vector.
    #[error(
        "Sun direction |s| = {norm} (ECI) must be a unit vector (|s| within 1e-6 of 1)",
        norm = Num(*norm)
    )]
    SunDirectionNotUnit {
        /// Norm of the vector given.
        norm: f64,
    },
    /// The spacecraft is below the Earth's surface (drag model).
    #[error(
        "altitude h = {altitude_m} m must be >= 0 (spacecraft below the Earth's surface)",
        altitude_m = Num(*altitude_m)
    )]
    BelowSurface {
        /// Altitude above the equatorial-radius sphere, m.
        altitude_m: f64,
    },
    /// The disturbance frequency band is not `0 < f_min <= f_max < inf`.
    #[error(
        "disturbance band [{f_min_hz}, {f_max_hz}] Hz must satisfy 0 < f_min <= f_max < inf",
        f_min_hz = Num(*f_min_hz), f_max_hz = Num(*f_max_hz)
    )]
    InvalidBand {
        /// Lower edge, Hz.
        f_min_hz: f64,
        /// Upper edge, Hz.
        f_max_hz: f64,
    },
    /// Invalid state or frame (e.g. no RTN frame for `r x v = 0`).
    #[error(transparent)]
    Orbit(#[from] OrbitError),
}

/// Returns `value` if it is finite and > 0.
fn check_positive(name: &'static str, value: f64) -> Result<f64, PerturbationError> {
    finite(name, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(PerturbationError::NonPositive { name, value })
    }
}

/// Validates a spacecraft area, m^2.
fn check_area(area_m2: f64) -> Result<f64, PerturbationError> {
    if area_m2.is_finite() && area_m2 > 0.0 {
        Ok(area_m2)
    } else {
        Err(PerturbationError::NonPositiveArea { area_m2 })
    }
}

/// Validates a spacecraft mass, kg.
fn check_mass(mass_kg: f64) -> Result<f64, PerturbationError> {
    if mass_kg.is_finite() && mass_kg > 0.0 {
        Ok(mass_kg)
    } else {
        Err(PerturbationError::NonPositiveMass { mass_kg })
    }
}

/// Returns the acceleration if all its components are finite.
#[inline]
fn check_acceleration(a_m_s2: Vector3<f64>) -> Result<Vector3<f64>, PerturbationError> {
    for x in a_m_s2.iter() {
        finite("acceleration (m/s^2)", *x)?;
    }
    Ok(a_m_s2)
}

/// Rotates an ECI acceleration (m/s^2) into the RTN frame of `state`.
///
/// # Errors
/// [`OrbitError::ZeroRadius`] / [`OrbitError::ZeroAngularMomentum`] (as
/// [`PerturbationError::Orbit`]) when `state` defines no RTN frame.
pub fn eci_to_spacecraft_rtn(
    state: &CartesianState,
    a_eci_m_s2: &Vector3<f64>,
) -> Result<Vector3<f64>, PerturbationError> {
    Ok(eci_to_rtn(&rtn_axes(state)?, a_eci_m_s2))
}

/// Rotates an acceleration (m/s^2) in the RTN frame of `state` into ECI.
///
/// # Errors
/// As [`eci_to_spacecraft_rtn`].
pub fn spacecraft_rtn_to_eci(
    state: &CartesianState,
    a_rtn_m_s2: &Vector3<f64>,
) -> Result<Vector3<f64>, PerturbationError> {
    Ok(rtn_to_eci(&rtn_axes(state)?, a_rtn_m_s2))
}

/// A perturbing acceleration on a spacecraft.
pub trait Perturbation {
    /// Acceleration at time `t_s` (s) on the spacecraft in ECI state `state`, m/s^2, ECI.
    ///
    /// # Errors
    /// A [`PerturbationError`] for a state the model rejects or an invalid parameter.
    fn acceleration_eci(
        &self,
        t_s: f64,
        state: &CartesianState,
    ) -> Result<Vector3<f64>, PerturbationError>;

    /// The same acceleration, m/s^2, in the RTN frame of `state`.
    ///
    /// # Errors
    /// As [`Perturbation::acceleration_eci`], and [`eci_to_spacecraft_rtn`]'s frame errors.
    fn acceleration_rtn(
        &self,
        t_s: f64,
        state: &CartesianState,
    ) -> Result<Vector3<f64>, PerturbationError> {
        eci_to_spacecraft_rtn(state, &self.acceleration_eci(t_s, state)?)
    }
}

/// The perturbations acting on one spacecraft; `None` switches a model off. Call
/// [`PerturbationSet::validate`] once after building it. Default: all off.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PerturbationSet {
    /// Earth oblateness (J2).
    pub j2: Option<J2Gravity>,
    /// Atmospheric drag.
    pub drag: Option<ExponentialDrag>,
    /// Solar radiation pressure.
    pub srp: Option<SolarRadiationPressure>,
    /// Bounded test disturbance (valid by construction).
    pub disturbance: Option<BoundedDisturbance>,
}

impl PerturbationSet {
    /// Validates every selected model.
    ///
    /// # Errors
    /// The first model's [`PerturbationError`].
    pub fn validate(&self) -> Result<(), PerturbationError> {
        if let Some(j2) = &self.j2 {
            j2.validate()?;
        }
        if let Some(drag) = &self.drag {
            drag.validate()?;
        }
        if let Some(srp) = &self.srp {
            srp.validate()?;
        }
        Ok(())
    }

    /// Sets the spacecraft mass, kg, of the mass-dependent models (drag and SRP), e.g.
    /// after a stage separation.
    ///
    /// # Errors
    /// [`PerturbationError::NonPositiveMass`]; the set is then unchanged.
    pub fn set_mass_kg(&mut self, mass_kg: f64) -> Result<(), PerturbationError> {
        check_mass(mass_kg)?;
        if let Some(drag) = &mut self.drag {
            drag.mass_kg = mass_kg;
        }
        if let Some(srp) = &mut self.srp {
            srp.mass_kg = mass_kg;
        }
        Ok(())
    }

    /// Sum of the ECI-native models (J2, drag, SRP), m/s^2, ECI.
    #[inline]
    fn sum_eci(&self, t_s: f64, state: &CartesianState) -> Result<Vector3<f64>, PerturbationError> {
        let mut a = Vector3::zeros();
        if let Some(j2) = &self.j2 {
            a += j2.acceleration_eci(t_s, state)?;
        }
        if let Some(drag) = &self.drag {
            a += drag.acceleration_eci(t_s, state)?;
        }
        if let Some(srp) = &self.srp {
            a += srp.acceleration_eci(t_s, state)?;
        }
        Ok(a)
    }

    /// Total perturbing acceleration at `t_s` (s), m/s^2, ECI.
    ///
    /// # Errors
    /// Any selected model's [`PerturbationError`].
    pub fn acceleration_eci(
        &self,
        t_s: f64,
        state: &CartesianState,
    ) -> Result<Vector3<f64>, PerturbationError> {
        let mut a = self.sum_eci(t_s, state)?;
        if let Some(d) = &self.disturbance {
            a += d.acceleration_eci(t_s, state)?;
        }
        Ok(a)
    }

    /// Total perturbing acceleration at `t_s` (s), m/s^2, in the RTN frame of `state`:
    /// what the Gauss equations take. The RTN axes are computed once.
    ///
    /// # Errors
    /// Any selected model's error, or the frame error of a state without an RTN frame (as
    /// [`PerturbationError::Orbit`]).
    pub fn acceleration_rtn(
        &self,
        t_s: f64,
        state: &CartesianState,
    ) -> Result<Vector3<f64>, PerturbationError> {
        self.acceleration_rtn_with_axes(t_s, state, &rtn_axes(state)?)
    }

    /// [`PerturbationSet::acceleration_rtn`] with the RTN axes of `state` already computed
    /// (`axes` must be `rtn_axes(state)`), for a caller that also needs them.
    ///
    /// # Errors
    /// Any selected model's error.
    #[inline]
    pub(crate) fn acceleration_rtn_with_axes(
        &self,
        t_s: f64,
        state: &CartesianState,
        axes: &Matrix3<f64>,
    ) -> Result<Vector3<f64>, PerturbationError> {
        let mut a = eci_to_rtn(axes, &self.sum_eci(t_s, state)?);
        if let Some(d) = &self.disturbance {
            a += d.acceleration_rtn_at(t_s)?;
        }
        Ok(a)
    }
}
