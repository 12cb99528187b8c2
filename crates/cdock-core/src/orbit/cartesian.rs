//! Cartesian position and velocity in ECI.

use nalgebra::Vector3;

use super::OrbitError;
use crate::check::finite;

/// Position and velocity of a spacecraft in the Earth-centred inertial frame (ECI).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CartesianState {
    /// Position, m, ECI.
    pub r_m: Vector3<f64>,
    /// Velocity, m/s, ECI.
    pub v_mps: Vector3<f64>,
}

impl CartesianState {
    /// A state with finite components and a non-zero position.
    ///
    /// # Errors
    /// [`OrbitError::NonFinite`] for NaN/infinite components, [`OrbitError::ZeroRadius`]
    /// for `r = 0`.
    pub fn try_new(r_m: Vector3<f64>, v_mps: Vector3<f64>) -> Result<Self, OrbitError> {
        for (name, x) in [
            ("rx (m)", r_m.x),
            ("ry (m)", r_m.y),
            ("rz (m)", r_m.z),
            ("vx (m/s)", v_mps.x),
            ("vy (m/s)", v_mps.y),
            ("vz (m/s)", v_mps.z),
        ] {
            finite(name, x)?;
        }
        let r = r_m.norm();
        if r > 0.0 {
            Ok(Self { r_m, v_mps })
        } else {
            Err(OrbitError::ZeroRadius { r_m: r })
        }
    }

    /// Specific angular momentum `r x v`, m^2/s, ECI.
    #[must_use]
    #[inline]
    pub fn angular_momentum(&self) -> Vector3<f64> {
        self.r_m.cross(&self.v_mps)
    }
}
