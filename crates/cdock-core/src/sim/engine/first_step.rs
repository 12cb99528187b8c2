//! A run's first control period without the rest of the run: what `cdock check` runs so
//! that a scenario it accepts does not fail there.

use super::run::{Run, Segment, at};
use crate::control::Controller;
use crate::sim::{RunFailure, SimConfig};

/// Most integrator steps [`first_step`] takes over the first control period: a check
/// stays quick whatever the control period (a period that needs more is checked up to
/// them, and its second control step is not taken).
pub const FIRST_PERIOD_STEPS: u32 = 64;

/// What [`super::simulate`] computes first, as it computes it: the settings, the initial
/// states, masses, perturbations and allocator, the integrator's start (the rates at
/// `t = 0`), the controller's first step with its allocation, the first control period
/// integrated with that command held (its stage separations, docking and contact
/// included, up to [`FIRST_PERIOD_STEPS`] integrator steps), and the second control step
/// at `t = dt` with its allocation. A run fails in that time exactly when this does, with
/// the same error. `controller` takes the steps (pass a clone to keep it).
///
/// # Errors
/// The error the run would fail with by its second control step, with its time.
pub fn first_step<C: Controller>(config: &SimConfig, controller: &mut C) -> Result<(), RunFailure> {
    let (mut run, mut stepper) = Run::begin(config)?;
    let step = run.control_step(controller).map_err(at(0.0))?;
    run.refresh(&mut stepper).map_err(at(0.0))?;
    if run.docked_at_start(&step).is_some() {
        return Ok(());
    }
    run.note_step(&step);
    if config.stop_on_saturation && step.saturated {
        return Ok(());
    }
    run.step_budget = Some(FIRST_PERIOD_STEPS);
    match run
        .integrate_segment(&mut stepper, &step)
        .map_err(|e| at(stepper.t_s())(e))?
    {
        Segment::Event(..) | Segment::OutOfBudget => return Ok(()),
        Segment::Done => {}
    }
    run.end_segment().map_err(at(run.t))?;
    if run.t < config.duration_s {
        run.control_step(controller).map_err(at(run.t))?;
    }
    Ok(())
}
