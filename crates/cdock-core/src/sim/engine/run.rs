//! One run between control instants: the settings it reads and the state it carries (the
//! plant, the mass book, the actuators, the error models, the records and the totals),
//! and the steps the loop takes with it: the control step at a control instant
//! (`t = k dt`, s), the integration to the next one with its stage separations and
//! events, and the summary at the end.

use alloc::vec::Vec;

use super::actuate::{Actuators, ControlInstant};
use super::events::Events;
use super::mass::MassBook;
use super::plant::{Dynamics, Plant, Seen, State, relative, relative_seen, split};
use super::step::{Step, to_array};
use super::totals::Totals;
use crate::control::{ControlInput, Controller};
use crate::integrate::{DenseOutput, Dopri5, EventDirection, EventSettings, find_events};
use crate::math::wrap_pi;
use crate::orbit::Mee;
use crate::orbit::frames::{RelativeState, chaser_from_lvlh};
use crate::sim::actuation::Actuation;
use crate::sim::record::{
    Guarantee, Outcome, Record, Separation, SimResult, Summary, UncertaintySummary,
};
use crate::sim::{RunFailure, STATE_DIM, SimConfig, SimError, SimulateError as Error, Staging};
use crate::uncertainty::Errors;

/// `error` at the simulated time `t_s`.
pub(super) fn at(t_s: f64) -> impl FnOnce(Error) -> RunFailure {
    move |error| RunFailure { t_s, error }
}

/// One integrator step towards `stop` (s) with the rate `f`, kept out of line as the
/// stepper's own function: the segment's loop around it stays small in the instruction
/// cache (inlined into it, per_axis has 16 % more instruction-cache misses, cachegrind).
#[inline(never)]
fn advance<F>(
    stepper: &mut Dopri5<STATE_DIM>,
    f: &mut F,
    stop: f64,
) -> Result<DenseOutput<STATE_DIM>, Error>
where
    F: FnMut(f64, &State) -> Result<State, Error>,
{
    stepper.step(f, stop)
}

/// How [`Run::integrate_segment`] ended.
pub(super) enum Segment {
    /// At the next control instant (or the end of the run).
    Done,
    /// At a docking or contact: the outcome, its time (s) and state.
    Event(Outcome, f64, State),
    /// Before the next control instant, its step budget ([`Run::step_budget`]) spent.
    OutOfBudget,
}

/// One run between control instants: the settings it reads and the state it carries.
pub(super) struct Run<'c> {
    /// The run's settings.
    config: &'c SimConfig,
    /// Both craft as they truly move, and the held command.
    plant: Plant,
    /// The chaser's mass.
    mass: MassBook,
    /// How the command becomes the held command.
    actuators: Actuators<'c>,
    /// The error models' draws and state (`None`: the loop knows the truth).
    errors: Option<Errors>,
    /// The events that end the run.
    events: Events,
    /// The recorded instants.
    records: Vec<Record>,
    /// What the summary reports of the steps.
    totals: Totals,
    /// Current control instant, s.
    pub(super) t: f64,
    /// Index of the current control step.
    k: u64,
    /// Integrator steps left before [`Run::integrate_segment`] gives up (`None`: no limit,
    /// as in a run; the check of the first control period sets one).
    pub(super) step_budget: Option<u32>,
}

impl<'c> Run<'c> {
    /// The run's start ([`Run::start`], after the settings' check) and its integrator,
    /// started with the rates at `t = 0`.
    pub(super) fn begin(config: &'c SimConfig) -> Result<(Self, Dopri5<STATE_DIM>), RunFailure> {
        config.validate().map_err(|e| at(0.0)(e.into()))?;
        let run = Run::start(config).map_err(at(0.0))?;
        let stepper = {
            let mut f = |t: f64, y: &State| run.plant.dynamics.rate(t, y);
            Dopri5::new(&mut f, 0.0, &run.plant.y, config.integrator).map_err(at(0.0))?
        };
        Ok((run, stepper))
    }

    /// The initial state: stage mass, perturbations, allocator and both craft, with the
    /// check that the spheres do not intersect at the start.
    fn start(config: &'c SimConfig) -> Result<Self, Error> {
        let events = Events::new(config);
        let stage_mass = match &config.staging {
            Some(s) => s.schedule.mass_kg(0.0, 0.0)?,
            None => config.chaser_mass_kg,
        };
        let dynamics = Dynamics::truth(config, stage_mass)?;
        let delay_steps = config
            .uncertainty
            .map(|u| u.actuators.delay_steps)
            .filter(|&k| k > 0);
        let actuators = Actuators::new(&config.actuation, delay_steps)?;
        let plant = Plant::start(dynamics, config, events.contact_m)?;
        Ok(Self {
            config,
            plant,
            mass: MassBook::new(stage_mass),
            actuators,
            errors: config
                .uncertainty
                .map(|u| Errors::new(&u, config.control_period_s)),
            events,
            records: Vec::new(),
            totals: Totals::new(),
            t: 0.0,
            k: 0,
            step_budget: None,
        })
    }

    /// The stepper's current state.
    pub(super) fn y(&self) -> State {
        self.plant.y
    }

    /// The control step at the current instant: the navigation solution (the truth
    /// without navigation errors), the controller's command on it, then the held command
    /// of the dynamics (the command itself, or its allocation planned at the known
    /// geometry and executed at the true one), after the command delay.
    pub(super) fn control_step<C: Controller>(
        &mut self,
        controller: &mut C,
    ) -> Result<Step, Error> {
        let t = self.t;
        let mu = self.plant.dynamics.mu;
        let (target, chaser) = split(&self.plant.y)?;
        let navigation = match self.errors.as_mut() {
            Some(e) if e.model.navigation.active() => {
                Some(e.navigation.solution(&self.plant.rel_y))
            }
            _ => None,
        };
        let ts = target.to_cartesian(mu)?;
        let cs = chaser.to_cartesian(mu)?;
        // The chaser the loop believes in: from the target and the navigation solution.
        let (chaser_known, cs_known) = match &navigation {
            Some(nav) => {
                let known = chaser_from_lvlh(&ts, nav)?;
                let mee = Mee::from_cartesian(&known, mu)?;
                // The same revolution as the truth (from_cartesian gives L in (-pi, pi]).
                let l = chaser.l_rad() + wrap_pi(mee.l_rad() - chaser.l_rad());
                (mee.with_true_longitude(l)?, known)
            }
            None => (chaser, cs),
        };
        let mass_kg = self.mass.mass_kg();
        let out = controller
            .step(&ControlInput {
                t_s: t,
                target,
                chaser: chaser_known,
                mass_kg,
            })
            .map_err(|source| SimError::Controller { t_s: t, source })?;
        let instant = ControlInstant {
            t_s: t,
            target: ts,
            chaser: cs,
            chaser_known: cs_known,
            relative_known: navigation.unwrap_or(self.plant.rel_y),
        };
        let (step, mass_flow_kg_s) = self.actuators.actuate(
            out,
            &instant,
            &mut self.plant.dynamics,
            mass_kg,
            self.errors.as_mut(),
        )?;
        self.mass.hold(t, mass_flow_kg_s);
        Ok(step)
    }

    /// After a control step of a run with error models on: the stepper's derivative at
    /// the control instant re-evaluated with the new held command ([`Dopri5::refresh`]).
    /// Without it the first stage of the next step is the old command's derivative (first
    /// same as last), which the error control absorbs by shrinking the step: free when the
    /// command changes smoothly (the runs without error models keep it, bit for bit), but
    /// with noisy commands it costs about four times the steps.
    pub(super) fn refresh(&self, stepper: &mut Dopri5<STATE_DIM>) -> Result<(), Error> {
        if self.errors.as_ref().is_some_and(|e| e.model.any_active()) {
            let mut f = |t: f64, y: &State| self.plant.dynamics.rate(t, y);
            stepper.refresh(&mut f)?;
        }
        Ok(())
    }

    /// At the first control step, the outcome of a chaser that starts inside the docking
    /// tolerances (the event search only sees them crossed from outside): docked, or an
    /// arcing failure when the potentials differ by more than the limit. The step is
    /// counted; its record is the run's last, written by [`Run::finish`].
    pub(super) fn docked_at_start(&mut self, step: &Step) -> Option<Outcome> {
        let [dock, _] = self.events.values(&self.plant.rel_y);
        if self.k != 0 || dock > 0.0 {
            return None;
        }
        self.totals
            .add_step(step, self.mass.mass_kg(), &self.plant.rel_y);
        Some(if self.events.arcing(step) {
            Outcome::Arcing
        } else {
            Outcome::Docked
        })
    }

    /// The step's totals, the closest approach so far, and the record of every
    /// `record_every`-th step.
    pub(super) fn note_step(&mut self, step: &Step) {
        let rel = &self.plant.rel_y;
        self.totals.add_step(step, self.mass.mass_kg(), rel);
        self.totals.add_distance(rel.position_m.norm());
        if self.k % u64::from(self.config.record_every) == 0 {
            let record = self.record(self.t, &self.plant.y, rel, step, self.mass.mass_kg());
            self.records.push(record);
        }
    }

    /// The record of the state `y` (relative state `rel`) at `t_s` with `step` held.
    fn record(
        &self,
        t_s: f64,
        y: &State,
        rel: &RelativeState,
        step: &Step,
        mass_kg: f64,
    ) -> Record {
        let out = &step.control;
        Record {
            t_s,
            target_mee: to_array(&y.fixed_rows::<6>(0).into_owned()),
            chaser_mee: to_array(&y.fixed_rows::<6>(6).into_owned()),
            rho_m: to_array(&rel.position_m),
            rho_dot_mps: to_array(&rel.velocity_mps),
            dock_error_m: (rel.position_m - self.events.dock_point).norm(),
            xi: to_array(&out.xi),
            sigma: to_array(&out.sigma),
            u_rtn_mps2: to_array(&step.applied_rtn_mps2),
            demand_rtn_mps2: to_array(&out.demand_rtn_mps2),
            saturated: step.saturated,
            mass_kg,
            stage: self.mass.next_separation() - 1,
            actuator: step.actuator,
            plasma: step.plasma,
            knowledge: step.knowledge,
        }
    }

    /// Integrates to the next control instant (or the end of the run), stopping at the
    /// stage separations on the way; returns the outcome, time and state of the first
    /// docking or contact, if one comes first.
    pub(super) fn integrate_segment(
        &mut self,
        stepper: &mut Dopri5<STATE_DIM>,
        step: &Step,
    ) -> Result<Segment, Error> {
        let config = self.config;
        let mu = self.plant.dynamics.mu;
        let event_settings = EventSettings {
            direction: EventDirection::Falling,
            ..EventSettings::default()
        };
        let events = self.events;
        let mut events_g =
            |_: f64, y: &State| -> Result<[f64; 2], Error> { Ok(events.values(&relative(y, mu)?)) };
        // Control instants are k dt exactly (no accumulated round-off).
        let segment_end = ((self.k + 1) as f64 * config.control_period_s).min(config.duration_s);
        while stepper.t_s() < segment_end {
            if let Some(budget) = &mut self.step_budget {
                let Some(left) = budget.checked_sub(1) else {
                    return Ok(Segment::OutOfBudget);
                };
                *budget = left;
            }
            let sep_t = self
                .separation_time(self.mass.next_separation())
                .filter(|&ts| ts > stepper.t_s());
            let stop = sep_t.map_or(segment_end, |ts| ts.min(segment_end));
            let t_before = stepper.t_s();
            // The last evaluation of an accepted step is at its end state (FSAL); the states
            // of the evaluations at `stop` are kept (those of a step that ends there).
            let mut last = None;
            let dynamics = &self.plant.dynamics;
            let mut f = |t: f64, y: &State| {
                dynamics.rate_seen(t, y, |y, target, chaser, target_axes| {
                    if t == stop {
                        last = Some(Seen {
                            y: *y,
                            target: *target,
                            chaser: *chaser,
                            target_axes: *target_axes,
                        });
                    }
                })
            };
            let dense = advance(stepper, &mut f, stop)?;
            // Cannot fail where the step's last derivative evaluation succeeded.
            let rel_end = relative_seen(&dense.y_end(), last.as_ref(), mu)?;
            let [dock, touch] = if events.quiet.no_event_possible(
                &self.plant.y,
                &self.plant.rel_y,
                &rel_end,
                dense.t_end_s() - t_before,
            ) {
                [None, None]
            } else {
                let g_start = Some(events.values(&self.plant.rel_y));
                find_events(&dense, &mut events_g, g_start, &event_settings)?.first
            };
            let first = match (dock, touch) {
                (Some(d), Some(c)) if c.t_s < d.t_s => Some((c, true)),
                (Some(d), _) => Some((d, false)),
                (None, Some(c)) => Some((c, true)),
                (None, None) => None,
            };
            if let Some((event, is_contact)) = first {
                let outcome = events.outcome(step, is_contact, &event.y, mu)?;
                self.totals.add_time(step, event.t_s - t_before);
                return Ok(Segment::Event(outcome, event.t_s, event.y));
            }
            self.totals.add_time(step, stepper.t_s() - t_before);
            self.plant.y = stepper.y();
            self.plant.rel_y = rel_end;
            if sep_t == Some(stepper.t_s()) {
                let Some(staging) = config.staging else { break };
                self.separate(stepper, &staging)?;
            }
        }
        self.t = segment_end;
        Ok(Segment::Done)
    }

    /// Time of separation `n`, s, if the run has stages and that one.
    fn separation_time(&self, n: u32) -> Option<f64> {
        let s = self.config.staging?;
        s.schedule.separation_time_s(n).ok()
    }

    /// The stage separation at the stepper's current time: mass drop and separation
    /// impulse (docs/model.md section 5), the stepper restarted from the kicked state.
    fn separate(
        &mut self,
        stepper: &mut Dopri5<STATE_DIM>,
        staging: &Staging,
    ) -> Result<(), Error> {
        let t_sep = stepper.t_s();
        let (n, used) = self.mass.separate(t_sep, &staging.schedule)?;
        let mass_after_kg = self.mass.mass_kg();
        self.plant.set_chaser_mass(mass_after_kg, t_sep)?;
        let dv_rtn = self.plant.separation_kick(stepper, staging, n, used)?;
        self.totals.separations.push(Separation {
            n,
            t_s: t_sep,
            mass_after_kg,
            dv_rtn_mps: to_array(&dv_rtn),
        });
        Ok(())
    }

    /// The next control instant: the propellant used over the segment and the mass it
    /// leaves.
    ///
    /// # Errors
    /// [`SimError::MassExhausted`] when the mass is no longer positive.
    pub(super) fn end_segment(&mut self) -> Result<(), Error> {
        self.k += 1;
        self.mass.end_segment(self.t)
    }

    /// The outcome: the last record (at `t_end`, state `y_end`, `last_step` held), the
    /// guarantee's verdict and the summary.
    pub(super) fn finish(
        mut self,
        outcome: Outcome,
        t_end: f64,
        y_end: &State,
        last_step: &Step,
        guarantee_time_s: Option<f64>,
    ) -> Result<SimResult, Error> {
        let (propellant_end, mass_end) = self.mass.at_end(t_end);
        let rel = relative(y_end, self.plant.dynamics.mu)?;
        let record = self.record(t_end, y_end, &rel, last_step, mass_end);
        self.records.push(record);
        let totals = self.totals;
        let min_distance = totals.min_distance_m.min(rel.position_m.norm());
        let saturated_steps = totals.saturated_steps;
        let control_steps = totals.control_steps;
        let guarantee = match guarantee_time_s {
            None => Guarantee::NotApplicable,
            Some(_) if saturated_steps > 0 => Guarantee::VoidSaturated,
            Some(limit) if outcome == Outcome::Docked && t_end <= limit => Guarantee::Held,
            Some(limit) if outcome == Outcome::Timeout && t_end < limit => Guarantee::Undecided,
            Some(_) => Guarantee::Missed,
        };
        let summary = Summary {
            outcome,
            end_time_s: t_end,
            final_position_error_m: (rel.position_m - self.events.dock_point).norm(),
            final_velocity_error_mps: rel.velocity_mps.norm(),
            min_distance_m: min_distance,
            delta_v_mps: y_end.fixed_rows::<1>(12).x,
            control_steps,
            saturated_steps,
            saturated_fraction: saturated_steps as f64 / control_steps as f64,
            peak_demand_mps2: totals.peak_demand_mps2,
            propellant_kg: propellant_end,
            thruster_delta_v_mps: totals.thruster_delta_v_mps,
            coulomb_impulse_ns: totals.coulomb_impulse_ns,
            peak_current_a: totals.peak_current_a,
            max_charge_residual_a: totals.max_charge_residual_a,
            guarantee_time_s,
            guarantee,
            separations: totals.separations,
            final_mass_kg: mass_end,
            plasma: totals.plasma,
            uncertainty: self.errors.as_ref().map(|e| UncertaintySummary {
                knowledge: totals.knowledge.unwrap_or_default(),
                draws: e.draws(match &self.config.actuation {
                    Actuation::Allocated(a) => a.config.thrusters.len(),
                    Actuation::Ideal => 0,
                }),
            }),
        };
        Ok(SimResult {
            records: self.records,
            summary,
        })
    }
}
