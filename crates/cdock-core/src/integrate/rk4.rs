//! Classical fixed-step fourth-order Runge-Kutta.

use nalgebra::SVector;

use super::{IntegrateError, check_state, eval_rhs};
use crate::check::finite;

/// One classical RK4 step of size `h_s` (s, negative to go backward) from state `y` at
/// time `t_s` (s). Returns the state at `t_s + h_s`.
///
/// # Errors
/// [`IntegrateError::NonFiniteTime`] for a NaN/infinite `t_s` or `h_s`,
/// [`IntegrateError::NonFiniteState`] for a non-finite `y` or result,
/// [`IntegrateError::NonFiniteDerivative`], or the right-hand side's own error.
pub fn rk4_step<F, E, const N: usize>(
    f: &mut F,
    t_s: f64,
    y: &SVector<f64, N>,
    h_s: f64,
) -> Result<SVector<f64, N>, E>
where
    F: FnMut(f64, &SVector<f64, N>) -> Result<SVector<f64, N>, E>,
    E: From<IntegrateError>,
{
    finite("t (s)", t_s).map_err(IntegrateError::from)?;
    finite("step h (s)", h_s).map_err(IntegrateError::from)?;
    check_state(t_s, y)?;
    let half = 0.5 * h_s;
    let k1 = eval_rhs(f, t_s, y)?;
    let k2 = eval_rhs(f, t_s + half, &(y + k1 * half))?;
    let k3 = eval_rhs(f, t_s + half, &(y + k2 * half))?;
    let k4 = eval_rhs(f, t_s + h_s, &(y + k3 * h_s))?;
    let y_next = y + (k1 + (k2 + k3) * 2.0 + k4) * (h_s / 6.0);
    check_state(t_s + h_s, &y_next)?;
    Ok(y_next)
}

/// Integrates from `(t0_s, y0)` to `t1_s` (s; `t1_s < t0_s` integrates backward) with
/// `steps` equal RK4 steps. The step times are `t0 + i (t1 - t0)/steps`, computed by
/// multiplication so that round-off does not accumulate; the result is the state at `t1_s`.
///
/// # Errors
/// [`IntegrateError::ZeroSteps`] for `steps = 0`, [`IntegrateError::NonFiniteTime`] for a
/// NaN/infinite `t0_s` or `t1_s`, and the errors of [`rk4_step`].
pub fn rk4_integrate<F, E, const N: usize>(
    f: &mut F,
    t0_s: f64,
    y0: &SVector<f64, N>,
    t1_s: f64,
    steps: u32,
) -> Result<SVector<f64, N>, E>
where
    F: FnMut(f64, &SVector<f64, N>) -> Result<SVector<f64, N>, E>,
    E: From<IntegrateError>,
{
    finite("t0 (s)", t0_s).map_err(IntegrateError::from)?;
    finite("t1 (s)", t1_s).map_err(IntegrateError::from)?;
    if steps == 0 {
        return Err(IntegrateError::ZeroSteps.into());
    }
    let span = t1_s - t0_s;
    let n = f64::from(steps);
    let mut y = *y0;
    for i in 0..steps {
        let t_a = t0_s + span * (f64::from(i) / n);
        let t_b = if i + 1 == steps {
            t1_s
        } else {
            t0_s + span * (f64::from(i + 1) / n)
        };
        y = rk4_step(f, t_a, &y, t_b - t_a)?;
    }
    Ok(y)
}
