//! Numerical integration of `y' = f(t, y)` for fixed-size states (docs/model.md sections 2 and
//! 5: the dynamics of both craft, with events such as stage separations and contacts).
//!
//! - [`rk4_step`] / [`rk4_integrate`]: classical fixed-step fourth-order Runge-Kutta.
//! - [`Dopri5`] / [`integrate_adaptive`]: the embedded Dormand-Prince 5(4) pair with error
//!   control, FSAL, and the 4th-order continuous extension ([`DenseOutput`]) of Hairer,
//!   Norsett & Wanner, *Solving Ordinary Differential Equations I*, 2nd ed., section II.5
//!   and II.6 (code `DOPRI5`).
//! - [`find_event`]: the first sign change of a scalar event function inside one step,
//!   located by Brent's method on the dense output; [`find_events`] does the same for
//!   several functions sampled together.
//!
//! The state is an `SVector<f64, N>` of any dimension `N`; nothing allocates. Time is in
//! seconds; the state components have whatever units the caller's dynamics use (the
//! absolute tolerances are in those units).
//!
//! The right-hand side is any closure or function
//! `FnMut(f64, &SVector<f64, N>) -> Result<SVector<f64, N>, E>` taking the time in s and
//! the state, for any error type `E` of the caller's with `E: From<IntegrateError>` (the
//! integrators' own errors are converted into it). It may reject a state (an orbit that
//! became hyperbolic, say): its error is returned unchanged. A derivative with a NaN or infinite component is turned
//! into [`IntegrateError::NonFiniteDerivative`], so no NaN ever escapes.
//!
//! Integration runs forward or backward in time: `t1 < t0` is supported by all
//! integrators, with step sizes then negative internally (settings are magnitudes).

mod dopri5;
mod event;
mod rk4;

pub use dopri5::{AbsTol, AdaptiveSettings, DenseOutput, Dopri5, Stats, integrate_adaptive};
pub(crate) use event::brent;
pub use event::{Event, EventDirection, EventSettings, Events, find_event, find_events};
pub use rk4::{rk4_integrate, rk4_step};

use nalgebra::SVector;

use crate::check::{NonFinite, Num};

/// Errors of the integrators and of event location. Each names the value, with its unit,
/// and the allowed range.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IntegrateError {
    /// A time (start, end or step) was NaN or infinite.
    #[error(transparent)]
    NonFiniteTime(#[from] NonFinite),
    /// A state component was NaN or infinite (initial state, or a step that overflowed).
    #[error(
        "state component {index} = {value} is not finite at t = {t_s} s",
        value = Num(*value), t_s = Num(*t_s)
    )]
    NonFiniteState {
        /// Time of the state, s.
        t_s: f64,
        /// Index of the first offending component.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The right-hand side returned a NaN or infinite derivative.
    #[error(
        "the right-hand side returned derivative component {index} = {value} (not finite) at t = {t_s} s",
        value = Num(*value), t_s = Num(*t_s)
    )]
    NonFiniteDerivative {
        /// Time of the evaluation, s.
        t_s: f64,
        /// Index of the first offending component.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// A fixed-step integration was asked for zero steps.
    #[error("fixed-step integration needs steps >= 1, got 0")]
    ZeroSteps,
    /// The relative tolerance is outside (0, 1).
    #[error(
        "relative tolerance rtol = {rtol} (dimensionless) must lie in (0, 1)",
        rtol = Num(*rtol)
    )]
    InvalidRelTol {
        /// rtol given.
        rtol: f64,
    },
    /// An absolute tolerance is not finite and positive.
    #[error(
        "absolute tolerance atol[{index}] = {atol} (state units) must be finite and > 0",
        atol = Num(*atol)
    )]
    InvalidAbsTol {
        /// Component index (0 for a scalar tolerance).
        index: usize,
        /// atol given.
        atol: f64,
    },
    /// The initial step is negative or not finite.
    #[error(
        "initial step h_initial = {h_initial_s} s must be finite and >= 0 (0 = automatic)",
        h_initial_s = Num(*h_initial_s)
    )]
    InvalidInitialStep {
        /// h_initial given, s.
        h_initial_s: f64,
    },
    /// The step-size bounds are inconsistent.
    #[error(
        "step bounds h_min = {h_min_s} s, h_max = {h_max_s} s must satisfy 0 <= h_min <= h_max, h_min finite, h_max > 0 (+inf allowed)",
        h_min_s = Num(*h_min_s), h_max_s = Num(*h_max_s)
    )]
    InvalidStepBounds {
        /// h_min given, s.
        h_min_s: f64,
        /// h_max given, s.
        h_max_s: f64,
    },
    /// `max_steps` is zero.
    #[error("max_steps must be >= 1, got 0")]
    ZeroMaxSteps,
    /// The safety factor is outside (0, 1).
    #[error(
        "step-size safety factor {safety} (dimensionless) must lie in (0, 1)",
        safety = Num(*safety)
    )]
    InvalidSafety {
        /// Safety factor given.
        safety: f64,
    },
    /// The step-change limits are inconsistent.
    #[error(
        "step-change factors factor_min = {factor_min}, factor_max = {factor_max} (dimensionless) must satisfy 0 < factor_min < 1 < factor_max < inf",
        factor_min = Num(*factor_min), factor_max = Num(*factor_max)
    )]
    InvalidStepFactors {
        /// Smallest allowed ratio new/old step.
        factor_min: f64,
        /// Largest allowed ratio new/old step.
        factor_max: f64,
    },
    /// The step-control stabilisation exponent is outside [0, 0.2].
    #[error(
        "step-control stabilisation beta = {beta} (dimensionless) must lie in [0, 0.2]",
        beta = Num(*beta)
    )]
    InvalidBeta {
        /// beta given.
        beta: f64,
    },
    /// Error control asked for a step below `h_min_s` (or below round-off of `t`).
    #[error(
        "step size |h| = {h_s} s at t = {t_s} s fell below the minimum h_min = {h_min_s} s (or below round-off of t)",
        h_s = Num(*h_s), t_s = Num(*t_s), h_min_s = Num(*h_min_s)
    )]
    StepSizeUnderflow {
        /// Time at the start of the failed step, s.
        t_s: f64,
        /// Step size the controller asked for, s (magnitude).
        h_s: f64,
        /// Minimum step size, s.
        h_min_s: f64,
    },
    /// The step budget of one call ran out before reaching the end time.
    #[error(
        "more than max_steps = {max_steps} step attempts; stopped at t = {t_s} s",
        t_s = Num(*t_s)
    )]
    MaxStepsExceeded {
        /// Time reached, s.
        t_s: f64,
        /// The budget, step attempts (accepted + rejected).
        max_steps: u64,
    },
    /// A single step was requested toward the current time.
    #[error(
        "cannot step from t = {t_s} s toward itself: t_end must differ from t",
        t_s = Num(*t_s)
    )]
    EmptyInterval {
        /// Current time, s.
        t_s: f64,
    },
    /// Dense output was evaluated outside its step.
    #[error(
        "t = {t_s} s lies outside the step [{t_start_s}, {t_end_s}] s of this dense output",
        t_s = Num(*t_s), t_start_s = Num(*t_start_s), t_end_s = Num(*t_end_s)
    )]
    OutsideStep {
        /// Requested time, s.
        t_s: f64,
        /// Start of the step, s.
        t_start_s: f64,
        /// End of the step, s.
        t_end_s: f64,
    },
    /// The event time tolerance is not finite and positive.
    #[error(
        "event time tolerance {time_tol_s} s must be finite and > 0",
        time_tol_s = Num(*time_tol_s)
    )]
    InvalidEventTolerance {
        /// Tolerance given, s.
        time_tol_s: f64,
    },
    /// Event search with zero sub-intervals per step.
    #[error("event search needs samples >= 1 sub-intervals per step, got 0")]
    ZeroEventSamples,
    /// Event root finding with zero iterations allowed.
    #[error("event root finding needs max_iterations >= 1, got 0")]
    ZeroEventIterations,
    /// The event function returned NaN or an infinite value.
    #[error(
        "event function value {value} at t = {t_s} s is not finite",
        value = Num(*value), t_s = Num(*t_s)
    )]
    NonFiniteEventFunction {
        /// Time of the evaluation, s.
        t_s: f64,
        /// Value returned.
        value: f64,
    },
    /// Brent's method did not shrink the bracket to the tolerance in time.
    #[error(
        "event root not located to {time_tol_s} s within {max_iterations} iterations in [{t_lo_s}, {t_hi_s}] s",
        time_tol_s = Num(*time_tol_s), t_lo_s = Num(*t_lo_s), t_hi_s = Num(*t_hi_s)
    )]
    EventNotConverged {
        /// Bracket end, s.
        t_lo_s: f64,
        /// Other bracket end, s.
        t_hi_s: f64,
        /// Tolerance asked for, s.
        time_tol_s: f64,
        /// Iteration limit.
        max_iterations: u32,
    },
}

/// Index and value of the first non-finite component of `y`, if any.
fn first_non_finite<const N: usize>(y: &SVector<f64, N>) -> Option<(usize, f64)> {
    y.as_slice()
        .iter()
        .enumerate()
        .find(|(_, x)| !x.is_finite())
        .map(|(i, &x)| (i, x))
}

/// Checks that every component of the state `y` at `t_s` is finite.
fn check_state<const N: usize>(t_s: f64, y: &SVector<f64, N>) -> Result<(), IntegrateError> {
    match first_non_finite(y) {
        None => Ok(()),
        Some((index, value)) => Err(IntegrateError::NonFiniteState { t_s, index, value }),
    }
}

/// Evaluates the right-hand side, passing its error through and rejecting a non-finite
/// derivative.
fn eval_rhs<F, E, const N: usize>(
    f: &mut F,
    t_s: f64,
    y: &SVector<f64, N>,
) -> Result<SVector<f64, N>, E>
where
    F: FnMut(f64, &SVector<f64, N>) -> Result<SVector<f64, N>, E>,
    E: From<IntegrateError>,
{
    let dy = f(t_s, y)?;
    match first_non_finite(&dy) {
        None => Ok(dy),
        Some((index, value)) => {
            Err(IntegrateError::NonFiniteDerivative { t_s, index, value }.into())
        }
    }
}
