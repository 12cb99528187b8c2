//! Controllers (paper section 5, docs/model.md sections 7-9): predefined-time functions, the
//! reference trajectory, the Lyapunov MEE controller and the predefined-time sliding-mode
//! controller, behind one interface ([`Controller`]).
//!
//! A step needs no heap: measured states in ([`ControlInput`]), the commanded acceleration
//! in the chaser's RTN frame with its terms and diagnostics out ([`ControlOutput`]).

pub mod lyapunov;
pub mod phi;
pub mod ptsmc;
pub mod reference;

use nalgebra::{Vector3, Vector6};

use crate::check::{Num, check_param};
use crate::orbit::{Mee, OrbitError};
pub use lyapunov::{Lyapunov, LyapunovParams};
pub use phi::{PhiError, PhiParams};
pub use ptsmc::{Ptsmc, PtsmcParams};
pub use reference::{Approach, DockingGeometry, Reference, ReferenceError, ReferencePoint};

/// Errors of the controllers.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ControlError {
    /// A controller parameter is outside its allowed range.
    #[error("controller parameter {name} = {value} {unit} must be {}", crate::check::InRange(range), value = Num(*value))]
    BadParameter {
        /// Parameter name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// Its unit.
        unit: &'static str,
        /// The allowed range, in words.
        range: &'static str,
    },
    /// A predefined-time function failed (bad exponents or exp() overflow).
    #[error(transparent)]
    Phi(#[from] PhiError),
    /// The measured states do not form a valid geometry.
    #[error(transparent)]
    Orbit(#[from] OrbitError),
    /// The reference or geometry is invalid.
    #[error(transparent)]
    Reference(#[from] ReferenceError),
    /// The measured chaser mass must be finite and > 0.
    #[error("chaser mass {mass_kg} kg must be finite and > 0", mass_kg = Num(*mass_kg))]
    BadMass {
        /// The value given, kg.
        mass_kg: f64,
    },
}

crate::check::from_bad_parameter!(ControlError);

/// What a controller measures at one control instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlInput {
    /// Time since the start of the run, s.
    pub t_s: f64,
    /// Target MEE (p in m, L in rad).
    pub target: Mee,
    /// Chaser MEE (p in m, L in rad).
    pub chaser: Mee,
    /// Chaser mass, kg (used for the actuator-limit check).
    pub mass_kg: f64,
}

/// Per-axis force authority of the chaser's actuators, N, chaser RTN. A command whose
/// force `m |u_i|` exceeds `force_max_n[i]` is clipped to it and flagged as saturated.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ActuatorLimit {
    force_max_n: Vector3<f64>,
}

impl ActuatorLimit {
    /// A limit with per-axis force authority `force_max_n` (N, chaser RTN, each > 0).
    ///
    /// # Errors
    /// [`ControlError::BadParameter`] for a non-positive or non-finite component.
    pub fn try_new(force_max_n: Vector3<f64>) -> Result<Self, ControlError> {
        for f in force_max_n.iter() {
            check_param("actuator force limit", *f, "N", "> 0", |x| x > 0.0)?;
        }
        Ok(Self { force_max_n })
    }

    /// Per-axis force authority, N, chaser RTN.
    #[must_use]
    pub fn force_max_n(&self) -> Vector3<f64> {
        self.force_max_n
    }

    /// Clips `demand_mps2` (chaser RTN) to the authority at mass `mass_kg`; returns the
    /// command and whether any axis was clipped.
    #[must_use]
    pub fn clip(&self, demand_mps2: &Vector3<f64>, mass_kg: f64) -> (Vector3<f64>, bool) {
        let mut out = *demand_mps2;
        let mut saturated = false;
        for (u, f) in out.iter_mut().zip(self.force_max_n.iter()) {
            let a_max = f / mass_kg;
            if u.abs() > a_max {
                *u = u.signum() * a_max;
                saturated = true;
            }
        }
        (out, saturated)
    }
}

/// Applies an optional limit: the command and whether it was clipped.
pub(crate) fn apply_limit(
    limit: Option<&ActuatorLimit>,
    demand_mps2: &Vector3<f64>,
    mass_kg: f64,
) -> (Vector3<f64>, bool) {
    limit.map_or((*demand_mps2, false), |l| l.clip(demand_mps2, mass_kg))
}

/// What a controller step returns: the command and the terms it is made of.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlOutput {
    /// Commanded non-gravitational acceleration, m/s^2, chaser RTN (after the actuator
    /// limit, if one is set).
    pub accel_rtn_mps2: Vector3<f64>,
    /// The unsaturated demand, m/s^2, chaser RTN.
    pub demand_rtn_mps2: Vector3<f64>,
    /// Whether the actuator limit clipped the demand.
    pub saturated: bool,
    /// Tracking error. PTSMC: `(xi_p, xi_v)`, the scaled LVLH position error
    /// (dimensionless) and its rate (1/s). Lyapunov: the MEE error `delta - delta_r`
    /// (m, 1, 1, 1, 1, rad).
    pub xi: Vector6<f64>,
    /// PTSMC sliding variable `sigma`, 1/s, target LVLH (zero for the Lyapunov law).
    pub sigma: Vector3<f64>,
    /// The part of the demand that cancels the known dynamics and follows the reference,
    /// m/s^2, chaser RTN.
    pub equivalent_rtn_mps2: Vector3<f64>,
    /// The robust switching term (PTSMC: `gamma sigma/|sigma|`), m/s^2, chaser RTN.
    pub switching_rtn_mps2: Vector3<f64>,
    /// The convergence term (PTSMC: `Phi_2` reaching law; Lyapunov: `P^-1 xi`), m/s^2,
    /// chaser RTN.
    pub reaching_rtn_mps2: Vector3<f64>,
}

/// One interface for the controllers.
pub trait Controller {
    /// The command for the measured states `input`.
    ///
    /// # Errors
    /// [`ControlError`] for invalid measured states or a numerical failure (such as an
    /// overflow of `exp` in `Phi`), never a silent NaN.
    fn step(&mut self, input: &ControlInput) -> Result<ControlOutput, ControlError>;

    /// The reference trajectory (and so the docking geometry) the controller tracks.
    fn reference(&self) -> &Reference;

    /// The predefined convergence time (`T1 + T2` for PTSMC), s, if the law has one.
    fn guarantee_time_s(&self) -> Option<f64> {
        None
    }
}

/// Either controller behind one type, for code that chooses the law at run time (the
/// scenario layer, the CLI, the Python package). Every call delegates.
#[derive(Debug, Clone, PartialEq)]
pub enum AnyController {
    /// The predefined-time sliding mode controller.
    Ptsmc(Ptsmc),
    /// The Lyapunov MEE controller.
    Lyapunov(Lyapunov),
}

impl AnyController {
    /// The actuator limit, if any.
    #[must_use]
    pub fn limit(&self) -> Option<&ActuatorLimit> {
        match self {
            Self::Ptsmc(c) => c.limit(),
            Self::Lyapunov(c) => c.limit(),
        }
    }

    /// `"ptsmc"` or `"lyapunov"` (the scenario file's `controller.kind`).
    #[must_use]
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Ptsmc(_) => "ptsmc",
            Self::Lyapunov(_) => "lyapunov",
        }
    }
}

impl Controller for AnyController {
    fn step(&mut self, input: &ControlInput) -> Result<ControlOutput, ControlError> {
        match self {
            Self::Ptsmc(c) => c.step(input),
            Self::Lyapunov(c) => c.step(input),
        }
    }

    fn reference(&self) -> &Reference {
        match self {
            Self::Ptsmc(c) => c.reference(),
            Self::Lyapunov(c) => c.reference(),
        }
    }

    fn guarantee_time_s(&self) -> Option<f64> {
        match self {
            Self::Ptsmc(c) => c.guarantee_time_s(),
            Self::Lyapunov(c) => c.guarantee_time_s(),
        }
    }
}

impl From<Ptsmc> for AnyController {
    fn from(c: Ptsmc) -> Self {
        Self::Ptsmc(c)
    }
}

impl From<Lyapunov> for AnyController {
    fn from(c: Lyapunov) -> Self {
        Self::Lyapunov(c)
    }
}

/// Checks a measured mass.
pub(crate) fn check_mass(mass_kg: f64) -> Result<f64, ControlError> {
    if mass_kg.is_finite() && mass_kg > 0.0 {
        Ok(mass_kg)
    } else {
        Err(ControlError::BadMass { mass_kg })
    }
}
