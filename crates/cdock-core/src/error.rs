//! The crate-wide error type: one variant per module error, each converting with `?`.
//!
//! It sits above every module (it imports their errors); no module below `sim` imports
//! it. The leaf checks that every module shares live in [`crate::check`].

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
    Parameter(#[from] crate::check::BadParameter),
    /// Bad bracket of the horizon bisection, or no feasible horizon in it.
    #[cfg(feature = "alloc")]
    #[error(transparent)]
    Horizon(#[from] crate::sim::horizon::HorizonError),
}

/// A run's error becomes the crate-wide variant of the same name.
#[cfg(feature = "alloc")]
impl From<crate::sim::SimulateError> for Error {
    fn from(e: crate::sim::SimulateError) -> Self {
        use crate::sim::SimulateError;
        match e {
            SimulateError::Orbit(e) => Self::Orbit(e),
            SimulateError::Control(e) => Self::Control(e),
            SimulateError::Coulomb(e) => Self::Coulomb(e),
            SimulateError::Thruster(e) => Self::Thruster(e),
            SimulateError::Staging(e) => Self::Staging(e),
            SimulateError::Integrate(e) => Self::Integrate(e),
            SimulateError::Perturbation(e) => Self::Perturbation(e),
            SimulateError::Allocation(e) => Self::Allocation(e),
            SimulateError::Sim(e) => Self::Sim(e),
        }
    }
}

/// An on-board step's error becomes the crate-wide variant of the same name.
impl From<crate::onboard::OnboardError> for Error {
    fn from(e: crate::onboard::OnboardError) -> Self {
        use crate::onboard::OnboardError;
        match e {
            OnboardError::Orbit(e) => Self::Orbit(e),
            OnboardError::Allocation(e) => Self::Allocation(e),
            OnboardError::Control(e) => Self::Control(e),
        }
    }
}
