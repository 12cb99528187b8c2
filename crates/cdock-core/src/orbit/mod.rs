//! Orbital states, conversions, frames and the Gauss variational equations
//! (paper eqs 1-25, docs/model.md sections 1-2).

pub mod cartesian;
pub mod classical;
pub mod frames;
pub mod gauss;
pub mod mee;
pub mod relative;

pub use cartesian::CartesianState;
pub use classical::ClassicalElements;
pub use frames::RelativeState;
pub use mee::{Mee, MeeAux};

use crate::check::{NonFinite, Num, finite};

/// Errors of orbital states and frames. Each names the value and the allowed range.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OrbitError {
    /// A number that must be finite was NaN or infinite.
    #[error(transparent)]
    NonFinite(#[from] NonFinite),
    /// The gravitational parameter must be positive.
    #[error(
        "gravitational parameter mu = {mu_m3_s2} m^3/s^2 must be > 0",
        mu_m3_s2 = Num(*mu_m3_s2)
    )]
    NonPositiveMu {
        /// mu, m^3/s^2.
        mu_m3_s2: f64,
    },
    /// Semi-latus rectum p must be positive.
    #[error("semi-latus rectum p = {p_m} m must be > 0", p_m = Num(*p_m))]
    NonPositiveSemiLatusRectum {
        /// p, m.
        p_m: f64,
    },
    /// Semi-major axis a must be positive (closed orbits only).
    #[error("semi-major axis a = {a_m} m must be > 0 (closed orbits only)", a_m = Num(*a_m))]
    NonPositiveSemiMajorAxis {
        /// a, m.
        a_m: f64,
    },
    /// The orbit is not closed: eccentricity must lie in [0, 1).
    #[error("eccentricity e = {e} must lie in [0, 1) (closed orbits only)", e = Num(*e))]
    NotClosed {
        /// Eccentricity, dimensionless.
        e: f64,
    },
    /// Inclination outside [0, pi); MEE are singular at i = 180 deg.
    #[error(
        "inclination i = {i_rad} rad must lie in [0, pi) (MEE are singular at i = 180 deg)",
        i_rad = Num(*i_rad)
    )]
    InclinationOutOfRange {
        /// Inclination, rad.
        i_rad: f64,
    },
    /// Position vector too short to define a frame or an orbit.
    #[error("position |r| = {r_m} m must be > 0", r_m = Num(*r_m))]
    ZeroRadius {
        /// |r|, m.
        r_m: f64,
    },
    /// Angular momentum is (numerically) zero: rectilinear motion has no orbit plane.
    #[error(
        "angular momentum |r x v| = {h_m2_s} m^2/s must be > 0 (rectilinear motion)",
        h_m2_s = Num(*h_m2_s)
    )]
    ZeroAngularMomentum {
        /// |r x v|, m^2/s.
        h_m2_s: f64,
    },
}

/// Validates a gravitational parameter, m^3/s^2.
#[inline]
pub(crate) fn check_mu(mu_m3_s2: f64) -> Result<f64, OrbitError> {
    finite("mu (m^3/s^2)", mu_m3_s2)?;
    if mu_m3_s2 > 0.0 {
        Ok(mu_m3_s2)
    } else {
        Err(OrbitError::NonPositiveMu { mu_m3_s2 })
    }
}
