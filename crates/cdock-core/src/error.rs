//! The crate-wide error type: one variant per module error, each converting with `?`.

use crate::allocation::AllocationError;
use crate::charging::ChargingError;
use crate::control::ControlError;
use crate::coulomb::CoulombError;
use crate::integrate::IntegrateError;
use crate::orbit::OrbitError;
use crate::perturbation::PerturbationError;
#[cfg(feature = "alloc")]
use crate::sim::SimError;
use crate::staging::StagingError;
use crate::thruster::ThrusterError;

/// Any error of cdock-core. Module errors convert into it with `?`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Invalid orbit, state or frame geometry.
    #[error(transparent)]
    Orbit(#[from] OrbitError),
    /// Invalid controller parameters or a controller failure.
    #[error(transparent)]
    Control(#[from] ControlError),
    /// Invalid sphere, Coulomb model or geometry (intersecting spheres).
    #[error(transparent)]
    Coulomb(#[from] CoulombError),
    /// Invalid thruster, gun, current or charge-balance input.
    #[error(transparent)]
    Thruster(#[from] ThrusterError),
    /// Invalid stage schedule, separation or mass.
    #[error(transparent)]
    Staging(#[from] StagingError),
    /// Invalid integrator settings, or an integration that could not proceed.
    #[error(transparent)]
    Integrate(#[from] IntegrateError),
    /// Invalid perturbation parameters, or a state a perturbation model rejects.
    #[error(transparent)]
    Perturbation(#[from] PerturbationError),
    /// Invalid charging environment or surface, or no floating potential.
    #[error(transparent)]
    Charging(#[from] ChargingError),
    /// Invalid allocator configuration or demand, or an allocation that failed.
    #[error(transparent)]
    Allocation(#[from] AllocationError),
    /// Invalid simulation settings or a failed run.
    #[cfg(feature = "alloc")]
    #[error(transparent)]
    Sim(#[from] SimError),
    /// A settings field outside its documented range ([`crate::param::Settings::validate`]).
    #[error(transparent)]
    Parameter(#[from] BadParameter),
    /// Bad bracket of the horizon bisection, or no feasible horizon in it.
    #[cfg(feature = "alloc")]
    #[error(transparent)]
    Horizon(#[from] crate::sim::horizon::HorizonError),
}

/// Checks that `value` is finite; `name` is used in the error message.
///
/// # Errors
/// [`NonFinite`] when `value` is NaN or infinite.
pub fn finite(name: &'static str, value: f64) -> Result<f64, NonFinite> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(NonFinite { name, value })
    }
}

/// A number that had to be finite was NaN or infinite.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("{name} must be finite, got {value}")]
pub struct NonFinite {
    /// Name of the quantity (with its unit).
    pub name: &'static str,
    /// The offending value.
    pub value: f64,
}

/// A parameter outside its allowed range, with the four fields that the `BadParameter`
/// variants of [`crate::allocation::AllocationError`], [`crate::control::ControlError`] and
/// [`crate::charging::ChargingError`] carry; each module error converts it into its own variant with `?`.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("{name} = {value} {unit} must be {range}")]
pub struct BadParameter {
    /// Parameter name.
    pub name: &'static str,
    /// The value given.
    pub value: f64,
    /// Its unit.
    pub unit: &'static str,
    /// The allowed range, in words.
    pub range: &'static str,
}

/// `From<BadParameter>` for each module error with a `BadParameter { name, value, unit,
/// range }` variant, so that [`check_param`] serves them all with `?`.
macro_rules! from_bad_parameter {
    ($($error:ty),+ $(,)?) => {$(
        impl From<BadParameter> for $error {
            fn from(e: BadParameter) -> Self {
                Self::BadParameter {
                    name: e.name,
                    value: e.value,
                    unit: e.unit,
                    range: e.range,
                }
            }
        }
    )+};
}

from_bad_parameter!(AllocationError, ControlError, ChargingError);

/// Checks a parameter: finite and accepted by the predicate `ok`, else the error naming
/// it with its unit and allowed range.
///
/// # Errors
/// [`BadParameter`] when `value` is NaN, infinite or refused by `ok`.
pub(crate) fn check_param(
    name: &'static str,
    value: f64,
    unit: &'static str,
    range: &'static str,
    ok: impl Fn(f64) -> bool,
) -> Result<f64, BadParameter> {
    if value.is_finite() && ok(value) {
        Ok(value)
    } else {
        Err(BadParameter {
            name,
            value,
            unit,
            range,
        })
    }
}
