//! The simulation loop.

use alloc::collections::VecDeque;
use alloc::vec::Vec;
use core::sync::atomic::{AtomicBool, Ordering};

use nalgebra::{Matrix3, SVector, Vector3, Vector6};

use super::actuation::Actuation;
use super::record::{
    ActuatorRecord, Guarantee, KnowledgeRecord, KnowledgeSummary, Outcome, PlasmaRecord,
    PlasmaSummary, Record, Separation, SimResult, Summary, UncertaintySummary,
};
use super::{
    DockingTolerance, RunFailure, STATE_DIM, SimConfig, SimError, SimulateError as Error, Staging,
};
use crate::allocation::{Allocation, AllocationStatus, AnyAllocator, MAX_THRUSTERS};
use crate::control::{ControlInput, ControlOutput, Controller};
use crate::coulomb::{CoulombError, CoulombInteraction};
use crate::integrate::{Dopri5, EventDirection, EventSettings, find_events};
use crate::math::wrap_pi;
use crate::orbit::frames::{
    RelativeState, chaser_from_lvlh, eci_to_rtn, relative_lvlh, relative_lvlh_with_axes, rtn_axes,
};
use crate::orbit::gauss::mee_rate_with;
use crate::orbit::{CartesianState, Mee, OrbitError};
use crate::perturbation::{PerturbationError, PerturbationSet};
use crate::uncertainty::Errors;

mod actuate;
mod first_step;
mod quiet;

pub use first_step::{FIRST_PERIOD_STEPS, first_step};

use quiet::QuietStep;

type State = SVector<f64, STATE_DIM>;

/// The RTN axes of a craft, or why its state has none ([`rtn_axes`]).
type RtnAxes = Result<Matrix3<f64>, OrbitError>;

/// The command held over one control period (zero-order hold).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HeldCommand {
    /// An acceleration, m/s^2, chaser RTN (ideal actuation).
    Acceleration(Vector3<f64>),
    /// Allocated potentials and thrust: the Coulomb force follows the geometry through the
    /// truth model, the mass falls with the propellant flow.
    Forces {
        /// Thrust, N, chaser RTN (body = RTN).
        thrust_rtn_n: Vector3<f64>,
        /// Target potential, V.
        target_potential_v: f64,
        /// Chaser potential, V.
        chaser_potential_v: f64,
        /// Truth Coulomb model.
        coulomb: CoulombInteraction,
        /// Chaser mass at `t_start_s`, kg.
        mass_kg: f64,
        /// Propellant flow, kg/s.
        mass_flow_kg_s: f64,
        /// Start of the hold, s.
        t_start_s: f64,
        /// Target mass, kg, when the target feels the Coulomb reaction `-F` (a free
        /// target); `None` when it cancels it.
        target_reaction_mass_kg: Option<f64>,
    },
}

/// The truth dynamics of both craft with the chaser's command held (zero-order hold):
/// the Gauss equations for target and chaser with their perturbations, plus the control
/// delta-v. State: target MEE, chaser MEE, delta-v (m/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dynamics {
    /// Gravitational parameter, m^3/s^2.
    pub mu: f64,
    /// Perturbations of the target.
    pub target: PerturbationSet,
    /// Perturbations of the chaser.
    pub chaser: PerturbationSet,
    /// Held command.
    pub command: HeldCommand,
}

impl Dynamics {
    /// Non-gravitational control acceleration of the chaser, m/s^2, chaser RTN, and the
    /// Coulomb force on it, N, chaser RTN (zero for ideal actuation).
    ///
    /// # Errors
    /// The Coulomb model's error (intersecting spheres) or an exhausted mass.
    pub fn control_acceleration(
        &self,
        t_s: f64,
        target: &CartesianState,
        chaser: &CartesianState,
    ) -> Result<(Vector3<f64>, Vector3<f64>), Error> {
        let held = self.held_forces(t_s, target, chaser, &rtn_axes(target), &rtn_axes(chaser))?;
        Ok((held.control_rtn_mps2, held.coulomb_rtn_n))
    }

    /// [`Dynamics::control_acceleration`] and the Coulomb reaction acceleration of a
    /// free target, m/s^2, target RTN (`None` for ideal actuation or a target that
    /// cancels the reaction): `-F / m_t`. `target_axes` and `chaser_axes` are
    /// `rtn_axes(target)` and `rtn_axes(chaser)` (computed once by the caller, who needs
    /// them too); their errors are raised where the axes are used, as before.
    #[inline]
    fn held_forces(
        &self,
        t_s: f64,
        target: &CartesianState,
        chaser: &CartesianState,
        target_axes: &RtnAxes,
        chaser_axes: &RtnAxes,
    ) -> Result<HeldForces, Error> {
        match self.command {
            HeldCommand::Acceleration(u) => Ok(HeldForces {
                control_rtn_mps2: u,
                coulomb_rtn_n: Vector3::zeros(),
                target_reaction_rtn_mps2: None,
            }),
            HeldCommand::Forces {
                thrust_rtn_n,
                target_potential_v,
                chaser_potential_v,
                coulomb,
                mass_kg,
                mass_flow_kg_s,
                t_start_s,
                target_reaction_mass_kg,
            } => {
                // The force depends on the separation only (target at the origin).
                let (separation, distance) = outside_contact_with_norm(
                    chaser.r_m - target.r_m,
                    coulomb.spheres().contact_distance_m(),
                );
                let f_eci = coulomb.force_on_chaser_eci_n(
                    &separation,
                    distance,
                    target_potential_v,
                    chaser_potential_v,
                )?;
                // As `CoulombForce::on_chaser_rtn_n(chaser)`, with the axes computed once.
                let axes_c = chaser_axes.as_ref().map_err(|e| CoulombError::from(*e))?;
                let f_rtn = eci_to_rtn(axes_c, &f_eci);
                let m = mass_kg - mass_flow_kg_s * (t_s - t_start_s);
                if !(m > 0.0) {
                    return Err(SimError::MassExhausted { t_s, mass_kg: m }.into());
                }
                let reaction = match target_reaction_mass_kg {
                    Some(m_t) => {
                        let axes_t = target_axes.as_ref().map_err(|e| *e)?;
                        // `CoulombForce::on_target_eci_n`: `-F`.
                        Some(eci_to_rtn(axes_t, &-f_eci) / m_t)
                    }
                    None => None,
                };
                Ok(HeldForces {
                    control_rtn_mps2: (f_rtn + thrust_rtn_n) / m,
                    coulomb_rtn_n: f_rtn,
                    target_reaction_rtn_mps2: reaction,
                })
            }
        }
    }

    /// Rate of the 13-element state at `t_s` (s).
    ///
    /// # Errors
    /// An invalid orbit in `y`, a perturbation model's error, or as
    /// [`Dynamics::control_acceleration`].
    pub fn rate(&self, t_s: f64, y: &State) -> Result<State, Error> {
        self.rate_seen(t_s, y, |_, _, _, _| {})
    }

    /// [`Dynamics::rate`], handing `seen` the state `y`, the craft's ECI states and the
    /// target's RTN axes it computed on the way (once it has succeeded), so that the
    /// relative state at the same `y` needs no second conversion ([`relative_seen`]).
    #[inline(always)]
    fn rate_seen(
        &self,
        t_s: f64,
        y: &State,
        seen: impl FnOnce(&State, &CartesianState, &CartesianState, &RtnAxes),
    ) -> Result<State, Error> {
        let (target, chaser) = split(y)?;
        // sin L and cos L of each craft, once for the conversion and the Gauss equations.
        let (aux_t, aux_c) = (target.aux(), chaser.aux());
        let ts = target.cartesian_with_aux(&aux_t, self.mu)?;
        let cs = chaser.cartesian_with_aux(&aux_c, self.mu)?;
        // The RTN axes of each craft, once for the Coulomb force and the perturbations.
        let (axes_t, axes_c) = (rtn_axes(&ts), rtn_axes(&cs));
        let held = self.held_forces(t_s, &ts, &cs, &axes_t, &axes_c)?;
        let u = held.control_rtn_mps2;
        // As `acceleration_rtn(t_s, state)`, with the axes computed once.
        fn frame(a: &RtnAxes) -> Result<&Matrix3<f64>, PerturbationError> {
            a.as_ref().map_err(|e| PerturbationError::from(*e))
        }
        let mut a_t = self
            .target
            .acceleration_rtn_with_axes(t_s, &ts, frame(&axes_t)?)?;
        if let Some(r) = held.target_reaction_rtn_mps2 {
            a_t += r;
        }
        let a_c = self
            .chaser
            .acceleration_rtn_with_axes(t_s, &cs, frame(&axes_c)?)?
            + u;
        let dt = mee_rate_with(&target, &aux_t, self.mu, &a_t)?;
        let dc = mee_rate_with(&chaser, &aux_c, self.mu, &a_c)?;
        let mut out = State::zeros();
        out.fixed_rows_mut::<6>(0).copy_from(&dt);
        out.fixed_rows_mut::<6>(6).copy_from(&dc);
        out.fixed_rows_mut::<1>(12).fill(u.norm());
        seen(y, &ts, &cs, &axes_t);
        Ok(out)
    }
}

/// The craft states of one evaluation of [`Dynamics::rate`] at `y`.
#[derive(Clone, Copy)]
struct Seen {
    y: State,
    /// Target ECI state, `target.to_cartesian(mu)`.
    target: CartesianState,
    /// Chaser ECI state.
    chaser: CartesianState,
    /// `rtn_axes(target)`.
    target_axes: RtnAxes,
}

/// [`relative`] at `y`, from the states of the evaluation `seen` when it was at `y` to the
/// bit (the same conversions, so the same relative state).
fn relative_seen(y: &State, seen: Option<&Seen>, mu: f64) -> Result<RelativeState, Error> {
    match seen {
        Some(s)
            if s.y
                .iter()
                .zip(y.iter())
                .all(|(a, b)| a.to_bits() == b.to_bits()) =>
        {
            let axes = s.target_axes.as_ref().map_err(|e| *e)?;
            Ok(relative_lvlh_with_axes(&s.target, axes, &s.chaser))
        }
        _ => relative(y, mu),
    }
}

/// What the held command does at one instant ([`Dynamics::held_forces`]).
struct HeldForces {
    /// Control acceleration of the chaser, m/s^2, chaser RTN.
    control_rtn_mps2: Vector3<f64>,
    /// Coulomb force on the chaser, N, chaser RTN (zero for ideal actuation).
    coulomb_rtn_n: Vector3<f64>,
    /// `-F / m_t` on a free target, m/s^2, target RTN.
    target_reaction_rtn_mps2: Option<Vector3<f64>>,
}

/// Target and chaser MEE from the integrated state.
#[inline]
fn split(y: &State) -> Result<(Mee, Mee), Error> {
    let t: Vector6<f64> = y.fixed_rows::<6>(0).into_owned();
    let c: Vector6<f64> = y.fixed_rows::<6>(6).into_owned();
    Ok((Mee::try_from_vector(&t)?, Mee::try_from_vector(&c)?))
}

/// Chaser state relative to the target, target LVLH.
fn relative(y: &State, mu: f64) -> Result<RelativeState, Error> {
    let (t, c) = split(y)?;
    Ok(relative_lvlh(&t.to_cartesian(mu)?, &c.to_cartesian(mu)?)?)
}

fn to_array<const N: usize>(v: &SVector<f64, N>) -> [f64; N] {
    let mut a = [0.0; N];
    a.copy_from_slice(v.as_slice());
    a
}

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

/// `error` at the simulated time `t_s`.
fn at(t_s: f64) -> impl FnOnce(Error) -> RunFailure {
    move |error| RunFailure { t_s, error }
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
            break (outcome, run.t, run.y, step);
        }
        run.note_step(&step);
        if config.stop_on_saturation && step.saturated {
            break (Outcome::StoppedSaturated, run.t, run.y, step);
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
            break (Outcome::Timeout, run.t, run.y, step);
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

/// A command on its way to the actuators (the command delay).
// The line holds `k` of these by value (no allocation per step); most are allocations.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy)]
enum Pending {
    /// Nothing yet: the first `k` steps of a delay of `k`.
    Nothing,
    /// An acceleration, m/s^2, chaser RTN (ideal actuation).
    Acceleration(Vector3<f64>),
    /// A planned allocation.
    Allocation(actuate::Plan),
}

/// The commands of the last `k` control steps, oldest first: a command planned at step
/// `n` acts at step `n + k` ([`DelayLine::pass`]).
#[derive(Debug, Clone)]
struct DelayLine(VecDeque<Pending>);

impl DelayLine {
    /// A delay of `steps` (>= 1) control steps, holding nothing yet.
    fn new(steps: u32) -> Self {
        Self((0..steps).map(|_| Pending::Nothing).collect())
    }

    /// Takes this step's command and gives the one that acts now (planned `k` steps ago).
    fn pass(&mut self, command: Pending) -> Pending {
        self.0.push_back(command);
        self.0.pop_front().unwrap_or(Pending::Nothing)
    }
}

/// How [`Run::integrate_segment`] ended.
enum Segment {
    /// At the next control instant (or the end of the run).
    Done,
    /// At a docking or contact: the outcome, its time (s) and state.
    Event(Outcome, f64, State),
    /// Before the next control instant, its step budget ([`Run::step_budget`]) spent.
    OutOfBudget,
}

/// Propellant used by `t_s`, kg: `base` at `start` plus the held flow since.
fn propellant_at(t_s: f64, base: f64, flow: f64, start: f64) -> f64 {
    base + flow * (t_s - start)
}

/// One run between control instants: the settings it reads and the state it carries.
struct Run<'c> {
    config: &'c SimConfig,
    mu: f64,
    /// Docking point, m, target LVLH.
    dock_point: Vector3<f64>,
    /// Centre distance at contact of the spheres, m.
    contact_m: f64,
    /// Largest `|V_t - V_c|` at docking or contact, V (infinite for ideal actuation).
    arcing_limit_v: f64,
    // Chaser mass = stage mass (eq 30) - propellant used; propellant flows at the held
    // allocation's rate, so it is exact under zero-order hold.
    stage_mass: f64,
    propellant_kg: f64,
    /// Propellant flow of the held command, kg/s.
    mass_flow: f64,
    /// Start of the held command (or of its part after a separation), s.
    hold_start: f64,
    mass: f64,
    dynamics: Dynamics,
    allocator: Option<AnyAllocator>,
    /// The chaser potential the last allocation commanded, V (0 before the first): where
    /// the next plan in a plasma starts its fixed point.
    planned_chaser_v: f64,
    /// The stepper's current state.
    y: State,
    /// The relative state at the stepper's current point, kept from the step that ended
    /// there (the dense output's end state is the stepper's new state, to the bit).
    rel_y: RelativeState,
    next_separation: u32,
    separations: Vec<Separation>,
    quiet: QuietStep,
    records: Vec<Record>,
    totals: Totals,
    min_distance: f64,
    /// Current control instant, s.
    t: f64,
    /// Index of the current control step.
    k: u64,
    /// The error models' draws and state (`None`: the loop knows the truth).
    errors: Option<Errors>,
    /// The command delay (`None`: commands act at once).
    delay: Option<DelayLine>,
    /// Integrator steps left before [`Run::integrate_segment`] gives up (`None`: no limit,
    /// as in a run; the check of the first control period sets one).
    step_budget: Option<u32>,
}

impl<'c> Run<'c> {
    /// The run's start ([`Run::start`], after the settings' check) and its integrator,
    /// started with the rates at `t = 0`.
    fn begin(config: &'c SimConfig) -> Result<(Self, Dopri5<STATE_DIM>), RunFailure> {
        config.validate().map_err(|e| at(0.0)(e.into()))?;
        let run = Run::start(config).map_err(at(0.0))?;
        let stepper = {
            let mut f = |t: f64, y: &State| run.dynamics.rate(t, y);
            Dopri5::new(&mut f, 0.0, &run.y, config.integrator).map_err(at(0.0))?
        };
        Ok((run, stepper))
    }

    /// The initial state: stage mass, perturbations, allocator and both craft, with the
    /// check that the spheres do not intersect at the start.
    fn start(config: &'c SimConfig) -> Result<Self, Error> {
        let mu = config.mu_m3_s2;
        let dock_point = config.geometry.docking_point_m();
        let contact_m = config.geometry.contact_distance_m();
        let arcing_limit_v = match &config.actuation {
            Actuation::Allocated(a) => a.arcing_limit_v,
            Actuation::Ideal => f64::INFINITY,
        };
        let stage_mass = match &config.staging {
            Some(s) => s.schedule.mass_kg(0.0, 0.0)?,
            None => config.chaser_mass_kg,
        };
        let mass = stage_mass;
        let mut dynamics = Dynamics {
            mu,
            target: config.target_perturbations,
            chaser: config.chaser_perturbations,
            command: HeldCommand::Acceleration(Vector3::zeros()),
        };
        dynamics.target.validate()?;
        dynamics.chaser.validate()?;
        dynamics.chaser.set_mass_kg(mass)?;
        let allocator = match &config.actuation {
            Actuation::Ideal => None,
            Actuation::Allocated(a) => Some(a.allocator()?),
        };

        let mut y = State::zeros();
        y.fixed_rows_mut::<6>(0)
            .copy_from(&config.target.to_vector());
        y.fixed_rows_mut::<6>(6)
            .copy_from(&config.chaser.to_vector());
        let rel0 = relative(&y, mu)?;
        if rel0.position_m.norm() <= contact_m {
            return Err(SimError::BadSetting {
                name: "initial centre distance",
                value: rel0.position_m.norm(),
                unit: "m",
                range: "> R_t + R_c (spheres may not intersect)",
            }
            .into());
        }
        Ok(Self {
            config,
            mu,
            dock_point,
            contact_m,
            arcing_limit_v,
            stage_mass,
            propellant_kg: 0.0,
            // Both set by the first control step, before they are read.
            mass_flow: 0.0,
            hold_start: 0.0,
            mass,
            dynamics,
            allocator,
            planned_chaser_v: 0.0,
            y,
            rel_y: rel0,
            next_separation: 1,
            separations: Vec::new(),
            quiet: QuietStep::new(config, dock_point, contact_m),
            errors: config
                .uncertainty
                .map(|u| Errors::new(&u, config.control_period_s)),
            delay: config
                .uncertainty
                .map(|u| u.actuators.delay_steps)
                .filter(|&k| k > 0)
                .map(DelayLine::new),
            step_budget: None,
            records: Vec::new(),
            totals: Totals::default(),
            min_distance: f64::INFINITY,
            t: 0.0,
            k: 0,
        })
    }

    /// The control step at the current instant: the navigation solution (the truth
    /// without navigation errors), the controller's command on it, then the held command
    /// of the dynamics (the command itself, or its allocation planned at the known
    /// geometry and executed at the true one), after the command delay.
    fn control_step<C: Controller>(&mut self, controller: &mut C) -> Result<Step, Error> {
        let t = self.t;
        let mu = self.mu;
        let (target, chaser) = split(&self.y)?;
        let navigation = match self.errors.as_mut() {
            Some(e) if e.model.navigation.active() => Some(e.navigation.solution(&self.rel_y)),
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
        let out = controller
            .step(&ControlInput {
                t_s: t,
                target,
                chaser: chaser_known,
                mass_kg: self.mass,
            })
            .map_err(|source| SimError::Controller { t_s: t, source })?;
        let step = match (&self.config.actuation, self.allocator.as_mut()) {
            (Actuation::Allocated(a), Some(alloc)) => {
                let planned = actuate::plan(
                    a,
                    alloc,
                    &out,
                    &ts,
                    &cs_known,
                    t,
                    self.mass,
                    self.planned_chaser_v,
                )?;
                self.planned_chaser_v = planned.allocation.chaser_potential_v;
                let acting = match self.delay.as_mut() {
                    Some(queue) => queue.pass(Pending::Allocation(planned)),
                    None => Pending::Allocation(planned),
                };
                let acting = match acting {
                    Pending::Allocation(p) => p,
                    _ => actuate::Plan::nothing(a),
                };
                let executed = actuate::execute(
                    &mut self.dynamics,
                    a,
                    out,
                    &acting,
                    &ts,
                    &cs,
                    t,
                    self.mass,
                    self.errors.as_mut(),
                )?;
                self.mass_flow = executed.mass_flow_kg_s;
                let mut step = executed.step;
                if self.errors.is_some() {
                    // Saturation is the plan's: this step's demand met or not.
                    step.saturated =
                        out.saturated || planned.allocation.status != AllocationStatus::Feasible;
                    let actual = step.actuator.map_or(Vector3::zeros(), |r| {
                        Vector3::from(r.coulomb_force_rtn_n) + Vector3::from(r.thrust_force_rtn_n)
                    });
                    step.knowledge = Some(KnowledgeRecord {
                        nav_rho_m: to_array(
                            &navigation.map_or(self.rel_y.position_m, |n| n.position_m),
                        ),
                        nav_rho_dot_mps: to_array(
                            &navigation.map_or(self.rel_y.velocity_mps, |n| n.velocity_mps),
                        ),
                        planned_force_rtn_n: to_array(&planned.allocation.force_rtn_n),
                        actual_force_rtn_n: to_array(&actual),
                        planned_coulomb_force_rtn_n: to_array(
                            &planned.allocation.coulomb_force_rtn_n,
                        ),
                        sensed_potentials_v: executed.sensed_v,
                        actual_potentials_v: executed.actual_v,
                    });
                }
                step
            }
            _ => {
                self.mass_flow = 0.0;
                let acting = match self.delay.as_mut() {
                    Some(queue) => queue.pass(Pending::Acceleration(out.accel_rtn_mps2)),
                    None => Pending::Acceleration(out.accel_rtn_mps2),
                };
                let u = match acting {
                    Pending::Acceleration(u) => u,
                    _ => Vector3::zeros(),
                };
                self.dynamics.command = HeldCommand::Acceleration(u);
                let mut step = Step::ideal(out);
                step.applied_rtn_mps2 = u;
                if self.errors.is_some() {
                    step.knowledge = Some(KnowledgeRecord {
                        nav_rho_m: to_array(
                            &navigation.map_or(self.rel_y.position_m, |n| n.position_m),
                        ),
                        nav_rho_dot_mps: to_array(
                            &navigation.map_or(self.rel_y.velocity_mps, |n| n.velocity_mps),
                        ),
                        planned_force_rtn_n: to_array(&(out.accel_rtn_mps2 * self.mass)),
                        actual_force_rtn_n: to_array(&(u * self.mass)),
                        planned_coulomb_force_rtn_n: [0.0; 3],
                        sensed_potentials_v: [0.0; 2],
                        actual_potentials_v: [0.0; 2],
                    });
                }
                step
            }
        };
        self.hold_start = t;
        Ok(step)
    }

    /// After a control step of a run with error models on: the stepper's derivative at
    /// the control instant re-evaluated with the new held command ([`Dopri5::refresh`]).
    /// Without it the first stage of the next step is the old command's derivative (first
    /// same as last), which the error control absorbs by shrinking the step: free when the
    /// command changes smoothly (the runs without error models keep it, bit for bit), but
    /// with noisy commands it costs about four times the steps.
    fn refresh(&self, stepper: &mut Dopri5<STATE_DIM>) -> Result<(), Error> {
        if self.errors.as_ref().is_some_and(|e| e.model.any_active()) {
            let mut f = |t: f64, y: &State| self.dynamics.rate(t, y);
            stepper.refresh(&mut f)?;
        }
        Ok(())
    }

    /// At the first control step, the outcome of a chaser that starts inside the docking
    /// tolerances (the event search only sees them crossed from outside): docked, or an
    /// arcing failure when the potentials differ by more than the limit. The step is
    /// counted; its record is the run's last, written by [`Run::finish`].
    fn docked_at_start(&mut self, step: &Step) -> Option<Outcome> {
        let tol = self.config.docking;
        let [dock, _] = event_values(&self.rel_y, self.dock_point, &tol, self.contact_m);
        if self.k != 0 || dock > 0.0 {
            return None;
        }
        self.totals.add_step(step, self.mass, &self.rel_y);
        Some(if self.arcing(step) {
            Outcome::Arcing
        } else {
            Outcome::Docked
        })
    }

    /// Whether the held potentials of `step` (the actual ones in a plasma) differ by more
    /// than the arcing limit.
    fn arcing(&self, step: &Step) -> bool {
        if let Some(k) = &step.knowledge {
            let [t, c] = k.actual_potentials_v;
            return (t - c).abs() > self.arcing_limit_v;
        }
        if let Some(p) = &step.plasma {
            return (p.settled.target_v - p.settled.chaser_v).abs() > self.arcing_limit_v;
        }
        step.actuator.is_some_and(|r| {
            (r.target_potential_v - r.chaser_potential_v).abs() > self.arcing_limit_v
        })
    }

    /// The step's totals, the closest approach so far, and the record of every
    /// `record_every`-th step.
    fn note_step(&mut self, step: &Step) {
        self.totals.add_step(step, self.mass, &self.rel_y);
        self.min_distance = self.min_distance.min(self.rel_y.position_m.norm());
        if self.k % u64::from(self.config.record_every) == 0 {
            let record = self.record(self.t, &self.y, &self.rel_y, step, self.mass);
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
            dock_error_m: (rel.position_m - self.dock_point).norm(),
            xi: to_array(&out.xi),
            sigma: to_array(&out.sigma),
            u_rtn_mps2: to_array(&step.applied_rtn_mps2),
            demand_rtn_mps2: to_array(&out.demand_rtn_mps2),
            saturated: step.saturated,
            mass_kg,
            stage: self.next_separation - 1,
            actuator: step.actuator,
            plasma: step.plasma,
            knowledge: step.knowledge,
        }
    }

    /// Integrates to the next control instant (or the end of the run), stopping at the
    /// stage separations on the way; returns the outcome, time and state of the first
    /// docking or contact, if one comes first.
    fn integrate_segment(
        &mut self,
        stepper: &mut Dopri5<STATE_DIM>,
        step: &Step,
    ) -> Result<Segment, Error> {
        let config = self.config;
        let mu = self.mu;
        let event_settings = EventSettings {
            direction: EventDirection::Falling,
            ..EventSettings::default()
        };
        let (dock_point, tol, contact_m) = (self.dock_point, config.docking, self.contact_m);
        let mut events_g = |_: f64, y: &State| -> Result<[f64; 2], Error> {
            Ok(event_values(&relative(y, mu)?, dock_point, &tol, contact_m))
        };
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
                .separation_time(self.next_separation)
                .filter(|&ts| ts > stepper.t_s());
            let stop = sep_t.map_or(segment_end, |ts| ts.min(segment_end));
            let t_before = stepper.t_s();
            // The last evaluation of an accepted step is at its end state (FSAL); the states
            // of the evaluations at `stop` are kept (those of a step that ends there).
            let mut last = None;
            let dynamics = &self.dynamics;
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
            let dense = stepper.step(&mut f, stop)?;
            // Cannot fail where the step's last derivative evaluation succeeded.
            let rel_end = relative_seen(&dense.y_end(), last.as_ref(), mu)?;
            let [dock, touch] = if self.quiet.no_event_possible(
                &self.y,
                &self.rel_y,
                &rel_end,
                dense.t_end_s() - t_before,
            ) {
                [None, None]
            } else {
                let g_start = Some(event_values(&self.rel_y, dock_point, &tol, contact_m));
                find_events(&dense, &mut events_g, g_start, &event_settings)?.first
            };
            let first = match (dock, touch) {
                (Some(d), Some(c)) if c.t_s < d.t_s => Some((c, true)),
                (Some(d), _) => Some((d, false)),
                (None, Some(c)) => Some((c, true)),
                (None, None) => None,
            };
            if let Some((event, is_contact)) = first {
                let outcome = if self.arcing(step) {
                    Outcome::Arcing
                } else if !is_contact {
                    Outcome::Docked
                } else if relative(&event.y, mu)?.velocity_mps.norm() > tol.velocity_mps {
                    Outcome::Collision
                } else {
                    Outcome::SoftContact
                };
                self.totals.add_time(step, event.t_s - t_before);
                return Ok(Segment::Event(outcome, event.t_s, event.y));
            }
            self.totals.add_time(step, stepper.t_s() - t_before);
            self.y = stepper.y();
            self.rel_y = rel_end;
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
    /// impulse (MODEL.md section 5), the stepper restarted from the kicked state.
    fn separate(
        &mut self,
        stepper: &mut Dopri5<STATE_DIM>,
        staging: &Staging,
    ) -> Result<(), Error> {
        let mu = self.mu;
        let t_sep = stepper.t_s();
        let n = self.next_separation;
        let used = propellant_at(t_sep, self.propellant_kg, self.mass_flow, self.hold_start);
        self.mass = staging.schedule.mass_after_separation_kg(n, used)?;
        self.stage_mass = self.mass + used;
        self.dynamics.chaser.set_mass_kg(self.mass)?;
        if let HeldCommand::Forces {
            mass_kg, t_start_s, ..
        } = &mut self.dynamics.command
        {
            *mass_kg = self.mass;
            *t_start_s = t_sep;
        }
        self.propellant_kg = used;
        self.hold_start = t_sep;
        let (target, chaser) = split(&self.y)?;
        let ts = target.to_cartesian(mu)?;
        let cs = chaser.to_cartesian(mu)?;
        let axes = rtn_axes(&cs)?;
        let toward_target_rtn = axes.tr_mul(&(ts.r_m - cs.r_m));
        let dv_rtn = staging.schedule.separation_dv_vector_mps(
            n,
            staging.v_sep_mps,
            used,
            &staging.direction,
            &toward_target_rtn,
        )?;
        let kicked = CartesianState::try_new(cs.r_m, cs.v_mps + axes * dv_rtn)?;
        let new = Mee::from_cartesian(&kicked, mu)?;
        // Keep L continuous (from_cartesian returns it in (-pi, pi]).
        let l = chaser.l_rad() + wrap_pi(new.l_rad() - chaser.l_rad());
        let new = new.with_true_longitude(l)?;
        self.y.fixed_rows_mut::<6>(6).copy_from(&new.to_vector());
        let mut f = |t: f64, y: &State| self.dynamics.rate(t, y);
        stepper.reset(&mut f, t_sep, &self.y)?;
        self.rel_y = relative(&self.y, mu)?;
        self.separations.push(Separation {
            n,
            t_s: t_sep,
            mass_after_kg: self.mass,
            dv_rtn_mps: to_array(&dv_rtn),
        });
        self.next_separation += 1;
        Ok(())
    }

    /// The next control instant: the propellant used over the segment and the mass it
    /// leaves.
    ///
    /// # Errors
    /// [`SimError::MassExhausted`] when the mass is no longer positive.
    fn end_segment(&mut self) -> Result<(), Error> {
        self.k += 1;
        self.propellant_kg =
            propellant_at(self.t, self.propellant_kg, self.mass_flow, self.hold_start);
        self.hold_start = self.t;
        self.mass = self.stage_mass - self.propellant_kg;
        if !(self.mass > 0.0) {
            return Err(SimError::MassExhausted {
                t_s: self.t,
                mass_kg: self.mass,
            }
            .into());
        }
        Ok(())
    }

    /// The outcome: the last record (at `t_end`, state `y_end`, `last_step` held), the
    /// guarantee's verdict and the summary.
    fn finish(
        mut self,
        outcome: Outcome,
        t_end: f64,
        y_end: &State,
        last_step: &Step,
        guarantee_time_s: Option<f64>,
    ) -> Result<SimResult, Error> {
        let propellant_end =
            propellant_at(t_end, self.propellant_kg, self.mass_flow, self.hold_start);
        let mass_end = self.stage_mass - propellant_end;
        let rel = relative(y_end, self.mu)?;
        let record = self.record(t_end, y_end, &rel, last_step, mass_end);
        self.records.push(record);
        let min_distance = self.min_distance.min(rel.position_m.norm());
        let totals = &self.totals;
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
            final_position_error_m: (rel.position_m - self.dock_point).norm(),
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
            separations: self.separations,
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

/// A centre separation (m, any frame) as the force models and the allocator take it:
/// `separation` itself, or, where the spheres would overlap (`|separation| < R_t + R_c =
/// contact_m`), the separation at contact along the same line. The contact event ends a
/// run at the crossing (located on the dense output, on the LVLH distance), so only two
/// states can be there: a trial stage of the step that crosses contact, and a state within
/// round-off of contact (the ECI difference of two GEO positions carries ~1e-8 m of
/// round-off). This continuous extension lets both go on instead of failing; it never
/// moves an accepted state by more than that round-off.
fn outside_contact(separation: Vector3<f64>, contact_m: f64) -> Vector3<f64> {
    outside_contact_with_norm(separation, contact_m).0
}

/// [`outside_contact`] and the norm of the separation it returns, m (computed on the way).
#[inline]
fn outside_contact_with_norm(separation: Vector3<f64>, contact_m: f64) -> (Vector3<f64>, f64) {
    let d = separation.norm();
    if !(d < contact_m && d > 0.0) {
        return (separation, d);
    }
    let mut at_contact = separation * (contact_m / d);
    // The scaled norm may round below contact_m; a few ulps out settles it.
    let mut norm = at_contact.norm();
    while norm < contact_m {
        at_contact *= 1.0 + f64::EPSILON;
        norm = at_contact.norm();
    }
    (at_contact, norm)
}

/// The event functions at `rel`, docking then contact (one conversion to the relative
/// state serves both): docking (position and speed within `tol` of the docking
/// point `dock_point`, dimensionless) and contact (centre distance less `contact_m`, m).
fn event_values(
    rel: &RelativeState,
    dock_point: Vector3<f64>,
    tol: &DockingTolerance,
    contact_m: f64,
) -> [f64; 2] {
    let pos = (rel.position_m - dock_point).norm() / tol.position_m;
    let vel = rel.velocity_mps.norm() / tol.velocity_mps;
    [pos.max(vel) - 1.0, rel.position_m.norm() - contact_m]
}

/// What one control step commanded: the controller's output, the acceleration actually
/// applied at the control instant, and the allocation, if any.
#[derive(Debug, Clone, Copy)]
struct Step {
    control: ControlOutput,
    applied_rtn_mps2: Vector3<f64>,
    saturated: bool,
    actuator: Option<ActuatorRecord>,
    plasma: Option<PlasmaRecord>,
    /// What the loop knew and planned (runs with `[uncertainty]` only).
    knowledge: Option<KnowledgeRecord>,
}

impl Step {
    fn ideal(control: ControlOutput) -> Self {
        Self {
            control,
            applied_rtn_mps2: control.accel_rtn_mps2,
            saturated: control.saturated,
            actuator: None,
            plasma: None,
            knowledge: None,
        }
    }

    fn allocated(
        control: ControlOutput,
        applied: Vector3<f64>,
        coulomb_rtn_n: Vector3<f64>,
        a: &Allocation,
    ) -> Self {
        let mut currents = [[0.0; 2]; MAX_THRUSTERS];
        for (slot, c) in currents.iter_mut().zip(a.thruster_currents()) {
            *slot = [c.positive_a, c.negative_a];
        }
        // An unmet force or an unbalanced charge: both saturate the step.
        let infeasible = a.status != AllocationStatus::Feasible;
        Self {
            control,
            applied_rtn_mps2: applied,
            saturated: control.saturated || infeasible,
            actuator: Some(ActuatorRecord {
                chaser_potential_v: a.chaser_potential_v,
                target_potential_v: a.target_potential_v,
                gun_current_a: a.gun_current_a,
                thruster_currents_a: currents,
                thruster_count: a.thruster_count,
                coulomb_force_rtn_n: to_array(&coulomb_rtn_n),
                thrust_force_rtn_n: to_array(&a.thrust_force_rtn_n),
                charge_residual_a: a.charge_balance_residual_a,
                force_residual_n: a.residual_n(),
                mass_flow_kg_s: a.mass_flow_kg_s,
            }),
            plasma: None,
            knowledge: None,
        }
    }
}

/// Running totals over the control steps.
#[derive(Debug, Clone, Copy, Default)]
struct Totals {
    control_steps: u64,
    saturated_steps: u64,
    peak_demand_mps2: f64,
    thruster_delta_v_mps: f64,
    coulomb_impulse_ns: f64,
    peak_current_a: f64,
    max_charge_residual_a: f64,
    plasma: Option<PlasmaSummary>,
    knowledge: Option<KnowledgeSummary>,
    mass_kg: f64,
}

impl Totals {
    /// Counts `step`, taken at the true relative state `truth`.
    fn add_step(&mut self, step: &Step, mass_kg: f64, truth: &RelativeState) {
        if let Some(k) = &step.knowledge {
            let s = self.knowledge.get_or_insert_with(KnowledgeSummary::default);
            s.add(k, truth);
        }
        self.control_steps += 1;
        self.saturated_steps += u64::from(step.saturated);
        self.peak_demand_mps2 = self
            .peak_demand_mps2
            .max(step.control.demand_rtn_mps2.norm());
        self.mass_kg = mass_kg;
        if let Some(a) = &step.actuator {
            let total: f64 = a.thruster_currents_a.iter().map(|[p, n]| p + n).sum();
            self.peak_current_a = self.peak_current_a.max(total);
            self.max_charge_residual_a = self.max_charge_residual_a.max(a.charge_residual_a.abs());
            if let Some(p) = &step.plasma {
                let error = (p.settled.chaser_v - a.chaser_potential_v)
                    .abs()
                    .max((p.settled.target_v - a.target_potential_v).abs());
                let s = self.plasma.get_or_insert_with(PlasmaSummary::default);
                s.max_potential_error_v = s.max_potential_error_v.max(error);
                s.peak_gun_current_a = s.peak_gun_current_a.max(a.gun_current_a);
                s.peak_target_gun_required_a = s
                    .peak_target_gun_required_a
                    .max(p.target_gun.required_a.abs());
                s.peak_target_gun_current_a =
                    s.peak_target_gun_current_a.max(p.target_gun.emitted_a);
                s.target_gun_short_steps += u64::from(p.target_gun.short);
            }
        }
    }

    /// Accumulates the held step's thrust delta-v and Coulomb impulse over `dt_s` (the
    /// Coulomb force at the control instant; it changes by ~1e-6 of itself in a second).
    fn add_time(&mut self, step: &Step, dt_s: f64) {
        if let Some(a) = &step.actuator {
            self.thruster_delta_v_mps +=
                Vector3::from(a.thrust_force_rtn_n).norm() / self.mass_kg * dt_s;
            self.coulomb_impulse_ns += Vector3::from(a.coulomb_force_rtn_n).norm() * dt_s;
        }
        if let (Some(p), Some(s)) = (&step.plasma, &mut self.plasma) {
            s.gun_energy_j += p.gun_power_w * dt_s;
            s.target_gun_energy_j += p.target_gun.power_w * dt_s;
        }
    }
}
