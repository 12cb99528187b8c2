//! The simulation loop: from a [`SimConfig`] and a controller to the records and the
//! summary of the run, each control step at `t = k dt` (s) followed by the integration to
//! the next one. The rooms of the loop:
//! - [`plant`]: the truth plant ([`Dynamics`], [`HeldCommand`]): both craft in MEE, the
//!   held command, the Coulomb force at the true geometry;
//! - [`mass`]: the chaser's mass book (stage mass, propellant, flow);
//! - [`actuate`]: the actuation of a control step: ideal, or the allocation step (plan
//!   at the known geometry, execution at the true one), through the command delay
//!   ([`delay`]);
//! - [`step`]: what one control step commanded, from which the records are made;
//! - [`events`] and [`quiet`]: docking and contact, and the test that lets a step skip
//!   their search;
//! - [`totals`]: what the summary reports of the steps;
//! - [`run`]: one run between control instants, which the loop below drives, and
//!   [`first_step`] its first control period alone (`cdock check`).

use core::sync::atomic::{AtomicBool, Ordering};

use super::record::{Outcome, SimResult};
use super::{RunFailure, SimConfig, SimError, SimulateError as Error};
use crate::control::Controller;

mod actuate;
mod delay;
mod events;
mod first_step;
mod mass;
mod plant;
mod quiet;
mod run;
mod step;
mod totals;

pub use first_step::{FIRST_PERIOD_STEPS, first_step};
pub use plant::{Dynamics, HeldCommand};

use run::{Run, Segment, at};

/// Runs `controller` on the scenario `config` until docking, contact or the end of the
/// run.
///
/// # Errors
/// [`SimError`] for bad settings or a controller failure (reported with its time), and
/// the integrator's or the dynamics' errors (for instance an orbit driven open); a failed
/// run returns no partial result.
pub fn simulate<C: Controller>(config: &SimConfig, controller: &mut C) -> Result<SimResult, Error> {
    run_loop(config, controller, None).map_err(|f| f.error)
}

/// [`simulate`] that can be stopped from another thread (a Ctrl-C watcher, a signal
/// handler): `cancel` is polled before every control step, and once it is `true` the run
/// stops with [`SimError::Cancelled`] (so within one control period of simulated time,
/// which is one control step of work). Until then it is the same run as [`simulate`], bit
/// for bit (the flag is only read).
///
/// # Errors
/// As [`simulate`], and [`SimError::Cancelled`] when `cancel` was set.
pub fn simulate_cancellable<C: Controller>(
    config: &SimConfig,
    controller: &mut C,
    cancel: &AtomicBool,
) -> Result<SimResult, Error> {
    run_loop(config, controller, Some(cancel)).map_err(|f| f.error)
}

/// [`simulate`] (or [`simulate_cancellable`] with `cancel`) whose error says when the run
/// failed: the same run, bit for bit.
///
/// # Errors
/// As [`simulate_cancellable`], with the simulated time of the failure.
pub fn simulate_timed<C: Controller>(
    config: &SimConfig,
    controller: &mut C,
    cancel: Option<&AtomicBool>,
) -> Result<SimResult, RunFailure> {
    run_loop(config, controller, cancel)
}

/// The loop of [`simulate`] and [`simulate_cancellable`].
fn run_loop<C: Controller>(
    config: &SimConfig,
    controller: &mut C,
    cancel: Option<&AtomicBool>,
) -> Result<SimResult, RunFailure> {
    super::check_records(
        config.duration_s,
        config.control_period_s,
        config.record_every,
    )
    .map_err(|e| at(0.0)(e.into()))?;
    let (mut run, mut stepper) = Run::begin(config)?;
    let (outcome, t_end, y_end, last_step) = loop {
        if cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
            return Err(at(run.t)(SimError::Cancelled { t_s: run.t }.into()));
        }
        let step = run.control_step(controller).map_err(at(run.t))?;
        run.refresh(&mut stepper).map_err(at(run.t))?;
        if let Some(outcome) = run.docked_at_start(&step) {
            break (outcome, run.t, run.y(), step);
        }
        run.note_step(&step);
        if config.stop_on_saturation && step.saturated {
            break (Outcome::StoppedSaturated, run.t, run.y(), step);
        }
        match run
            .integrate_segment(&mut stepper, &step)
            .map_err(|e| at(stepper.t_s())(e))?
        {
            Segment::Event(outcome, t_event, y_event) => break (outcome, t_event, y_event, step),
            Segment::Done | Segment::OutOfBudget => {}
        }
        run.end_segment().map_err(at(run.t))?;
        if run.t >= config.duration_s {
            break (Outcome::Timeout, run.t, run.y(), step);
        }
    };
    run.finish(
        outcome,
        t_end,
        &y_end,
        &last_step,
        controller.guarantee_time_s(),
    )
    .map_err(at(t_end))
}
