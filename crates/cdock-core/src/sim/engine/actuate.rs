//! The actuation of a control step: how the controller's command becomes the plant's
//! held command, through the command delay.
//!
//! Ideal actuation holds the commanded acceleration (m/s^2, chaser RTN). Allocated
//! actuation is the **allocation step**, in two parts kept apart: the **plan** (the
//! on-board step of `crate::onboard`, shared with the firmware, at the geometry the
//! navigation solution gives: the demand `m U` in N, chaser RTN, to potentials in V and
//! currents in A) and its **execution** (what the actuators deliver and the potentials
//! the craft actually reach, at the true geometry, ECI positions in m). With the error
//! models off the plan is executed exactly as it was planned.

use nalgebra::Vector3;

use super::delay::DelayLine;
use super::plant::{Dynamics, HeldCommand, outside_contact};
use super::step::{Step, to_array};
use crate::allocation::{
    Allocation, AllocationStatus, AnyAllocator, MAX_THRUSTERS, ThrusterCurrents,
};
use crate::charging::{Craft, CraftCurrents, CraftPlace, PlasmaPlan};
use crate::control::ControlOutput;
use crate::onboard::{EnvironmentPlanError, target_from_chaser_rtn_m};
use crate::orbit::CartesianState;
use crate::orbit::frames::RelativeState;
use crate::sim::actuation::{Actuation, Allocated};
use crate::sim::record::{KnowledgeRecord, PlasmaRecord};
use crate::sim::{SimError, SimulateError as Error};
use crate::thruster::GunKind;
use crate::uncertainty::Errors;

/// Where a control step acts: the truth and what the loop knows of it.
#[derive(Debug, Clone, Copy)]
pub(super) struct ControlInstant {
    /// The control instant, s.
    pub t_s: f64,
    /// The target's true state, ECI.
    pub target: CartesianState,
    /// The chaser's true state, ECI.
    pub chaser: CartesianState,
    /// The chaser's state as the loop knows it (the navigation solution), ECI.
    pub chaser_known: CartesianState,
    /// The relative state as the loop knows it, target LVLH.
    pub relative_known: RelativeState,
}

/// The chaser's actuators as a run drives them, with what they keep from one control
/// step to the next.
#[derive(Debug, Clone)]
pub(super) enum Actuators<'c> {
    /// The commanded acceleration is held as it is.
    Ideal {
        /// The command delay (`None`: commands act at once).
        delay: Option<DelayLine<Vector3<f64>>>,
    },
    /// The command is allocated.
    Allocated(AllocationStep<'c>),
}

impl<'c> Actuators<'c> {
    /// The actuators of `actuation`, commands delayed by `delay_steps` control steps.
    ///
    /// # Errors
    /// The allocator's configuration error.
    pub(super) fn new(actuation: &'c Actuation, delay_steps: Option<u32>) -> Result<Self, Error> {
        Ok(match actuation {
            Actuation::Ideal => Self::Ideal {
                delay: delay_steps.map(DelayLine::new),
            },
            Actuation::Allocated(a) => Self::Allocated(AllocationStep {
                settings: a,
                allocator: a.allocator()?,
                planned_chaser_v: 0.0,
                delay: delay_steps.map(DelayLine::new),
            }),
        })
    }

    /// The command `out` of the controller at `at`, given the chaser mass `mass_kg` (kg):
    /// the held command of `dynamics` set (after the delay), and the step with its
    /// knowledge record when the loop has error models (`errors`). Returns the step and
    /// the propellant flow of the held command, kg/s.
    ///
    /// # Errors
    /// The allocation's, the plasma's or the actuators' errors.
    #[inline]
    pub(super) fn actuate(
        &mut self,
        out: ControlOutput,
        at: &ControlInstant,
        dynamics: &mut Dynamics,
        mass_kg: f64,
        errors: Option<&mut Errors>,
    ) -> Result<(Step, f64), Error> {
        let knows = errors.is_some();
        match self {
            Self::Allocated(s) => s.step(out, at, dynamics, mass_kg, errors),
            Self::Ideal { delay } => {
                let u = match delay.as_mut() {
                    Some(queue) => queue
                        .pass(out.accel_rtn_mps2)
                        .unwrap_or_else(Vector3::zeros),
                    None => out.accel_rtn_mps2,
                };
                dynamics.command = HeldCommand::Acceleration(u);
                let mut step = Step::ideal(out);
                step.applied_rtn_mps2 = u;
                if knows {
                    step.knowledge = Some(knowledge(
                        &at.relative_known,
                        &(out.accel_rtn_mps2 * mass_kg),
                        &(u * mass_kg),
                        &Vector3::zeros(),
                        [0.0; 2],
                        [0.0; 2],
                    ));
                }
                Ok((step, 0.0))
            }
        }
    }
}

/// What the loop knew and planned at a step: the relative state it knew (target LVLH),
/// the force it planned and the force that acted (N, chaser RTN), the Coulomb part of
/// the plan (N), and the potentials sensed and reached (V, `[target, chaser]`).
fn knowledge(
    known: &RelativeState,
    planned_force_rtn_n: &Vector3<f64>,
    actual_force_rtn_n: &Vector3<f64>,
    planned_coulomb_force_rtn_n: &Vector3<f64>,
    sensed_potentials_v: [f64; 2],
    actual_potentials_v: [f64; 2],
) -> KnowledgeRecord {
    KnowledgeRecord {
        nav_rho_m: to_array(&known.position_m),
        nav_rho_dot_mps: to_array(&known.velocity_mps),
        planned_force_rtn_n: to_array(planned_force_rtn_n),
        actual_force_rtn_n: to_array(actual_force_rtn_n),
        planned_coulomb_force_rtn_n: to_array(planned_coulomb_force_rtn_n),
        sensed_potentials_v,
        actual_potentials_v,
    }
}

/// The allocation step's state from one control step to the next.
#[derive(Debug, Clone)]
pub(super) struct AllocationStep<'c> {
    /// The allocated actuation's settings.
    settings: &'c Allocated,
    /// The allocator (with its warm start).
    allocator: AnyAllocator,
    /// The chaser potential the last allocation commanded, V (0 before the first): where
    /// the next plan in a plasma starts its fixed point.
    planned_chaser_v: f64,
    /// The command delay (`None`: commands act at once).
    delay: Option<DelayLine<Plan>>,
}

impl AllocationStep<'_> {
    /// One allocation step ([`Actuators::actuate`]): planned at the known geometry,
    /// through the delay, executed at the true one.
    fn step(
        &mut self,
        out: ControlOutput,
        at: &ControlInstant,
        dynamics: &mut Dynamics,
        mass_kg: f64,
        errors: Option<&mut Errors>,
    ) -> Result<(Step, f64), Error> {
        let a = self.settings;
        let knows = errors.is_some();
        let planned = plan(
            a,
            &mut self.allocator,
            &out,
            &at.target,
            &at.chaser_known,
            at.t_s,
            mass_kg,
            self.planned_chaser_v,
        )?;
        self.planned_chaser_v = planned.allocation.chaser_potential_v;
        let acting = match self.delay.as_mut() {
            Some(queue) => queue.pass(planned).unwrap_or_else(|| Plan::nothing(a)),
            None => planned,
        };
        let executed = execute(
            dynamics, a, out, &acting, &at.target, &at.chaser, at.t_s, mass_kg, errors,
        )?;
        let mut step = executed.step;
        if knows {
            // Saturation is the plan's: this step's demand met or not.
            step.saturated =
                out.saturated || planned.allocation.status != AllocationStatus::Feasible;
            let actual = step.actuator.map_or(Vector3::zeros(), |r| {
                Vector3::from(r.coulomb_force_rtn_n) + Vector3::from(r.thrust_force_rtn_n)
            });
            step.knowledge = Some(knowledge(
                &at.relative_known,
                &planned.allocation.force_rtn_n,
                &actual,
                &planned.allocation.coulomb_force_rtn_n,
                executed.sensed_v,
                executed.actual_v,
            ));
        }
        Ok((step, executed.mass_flow_kg_s))
    }
}

/// A planned allocation and the environment current its plan assumed, A.
#[derive(Debug, Clone, Copy)]
struct Plan {
    /// The allocation.
    pub allocation: Allocation,
    /// The plan's environment current on the chaser, A (the constant `I_env`, or the
    /// plasma's at the planned `V_c`).
    pub environment_current_a: f64,
}

impl Plan {
    /// What acts before the first delayed command arrives: no current, zero commanded
    /// potentials (the charge balance then leaves `-I_env` unbalanced).
    fn nothing(a: &Allocated) -> Self {
        let i_env = a.environment_current_a;
        Self {
            allocation: Allocation {
                chaser_potential_v: 0.0,
                target_potential_v: 0.0,
                gun_current_a: 0.0,
                thruster_currents_a: [ThrusterCurrents::default(); MAX_THRUSTERS],
                thruster_count: a.config.thrusters.len(),
                force_rtn_n: Vector3::zeros(),
                coulomb_force_rtn_n: Vector3::zeros(),
                thrust_force_rtn_n: Vector3::zeros(),
                force_residual_rtn_n: Vector3::zeros(),
                charge_balance_residual_a: -i_env,
                mass_flow_kg_s: 0.0,
                objective: 0.0,
                status: AllocationStatus::Feasible,
            },
            environment_current_a: i_env,
        }
    }
}

/// A craft's place for its charging.
fn place(s: &CartesianState) -> CraftPlace {
    CraftPlace {
        r_eci_m: s.r_m,
        speed_m_s: s.v_mps.norm(),
    }
}

/// The plan: the demand `m U` of `out` allocated at the geometry of the known states
/// `target` and `chaser` (ECI), starting a plasma plan's fixed point at
/// `previous_chaser_v` (V).
#[allow(clippy::too_many_arguments)]
fn plan(
    a: &Allocated,
    alloc: &mut AnyAllocator,
    out: &ControlOutput,
    ts: &CartesianState,
    cs: &CartesianState,
    t_s: f64,
    mass_kg: f64,
    previous_chaser_v: f64,
) -> Result<Plan, Error> {
    let force_rtn_n = out.accel_rtn_mps2 * mass_kg;
    let d = outside_contact(
        target_from_chaser_rtn_m(ts, cs)?,
        a.truth_coulomb.spheres().contact_distance_m(),
    );
    let plasma_error = |craft, source| SimError::Plasma { t_s, craft, source };
    // The plan's environment current: the constant I_env, or the plasma's current on the
    // chaser at each planned V_c (`plan = "truth"`).
    let (allocation, environment_current_a) = match &a.plasma {
        Some(pair) if pair.environment.plan() == PlasmaPlan::Truth => {
            let (chaser_craft, _) = pair
                .crafts(&place(cs), &place(ts))
                .map_err(|e| plasma_error(Craft::Chaser, e))?;
            a.potential_rules()
                .allocate_in_environment(alloc, &force_rtn_n, &d, previous_chaser_v, |v| {
                    chaser_craft.total_current_a(v)
                })
                .map_err(|e| match e {
                    EnvironmentPlanError::Allocation(source) => {
                        SimError::Allocation { t_s, source }
                    }
                    EnvironmentPlanError::Environment(source) => {
                        plasma_error(Craft::Chaser, source)
                    }
                })?
        }
        _ => (
            a.potential_rules()
                .allocate(alloc, &force_rtn_n, &d)
                .map_err(|source| SimError::Allocation { t_s, source })?,
            a.environment_current_a,
        ),
    };
    Ok(Plan {
        allocation,
        environment_current_a,
    })
}

/// What the execution of a plan did besides the step: the potentials the craft were
/// commanded (as sensed) and actually reached, V, `[target, chaser]`.
#[derive(Debug, Clone, Copy)]
struct Executed {
    /// The step (its actuator record holds what the actuators delivered).
    pub step: Step,
    /// Propellant flow, kg/s.
    pub mass_flow_kg_s: f64,
    /// Commanded (= sensed) potentials, V.
    pub sensed_v: [f64; 2],
    /// Actual potentials, V.
    pub actual_v: [f64; 2],
}

/// Executes `plan` from `t_s` at the true states `ts`, `cs` (ECI): the actuators deliver
/// the commanded currents (with their errors, if any), the craft settle at their actual
/// potentials (the commanded ones, through the sensing errors, or in a plasma where the
/// currents leave them), and the truth Coulomb force acts there; the held command of
/// `dynamics` is set.
#[allow(clippy::too_many_arguments)]
fn execute(
    dynamics: &mut Dynamics,
    a: &Allocated,
    out: ControlOutput,
    plan: &Plan,
    ts: &CartesianState,
    cs: &CartesianState,
    t_s: f64,
    mass_kg: f64,
    errors: Option<&mut Errors>,
) -> Result<Executed, Error> {
    let plasma_error = |craft, source| SimError::Plasma { t_s, craft, source };
    let commanded = &plan.allocation;
    let (mut sensing, mut actuators) = (None, None);
    if let Some(e) = errors {
        if e.model.sensing.active() {
            sensing = Some(&mut e.sensing);
        }
        if e.model.actuators.errors_active() {
            actuators = Some(&mut e.actuators);
        }
    }
    // The potentials each craft is regulated to: the command, moved by the sensing error.
    let sensed_v = [commanded.target_potential_v, commanded.chaser_potential_v];
    let regulated_v = match sensing {
        Some(s) => {
            let [n_t, n_c] = s.noise_v();
            [
                s.target.actual_v(sensed_v[0], n_t),
                s.chaser.actual_v(sensed_v[1], n_c),
            ]
        }
        None => sensed_v,
    };
    // What the actuators deliver: the commanded allocation, or its currents through their
    // errors (eq 29 at the regulated chaser potential, the planned one in a plasma).
    let mut delivered = *commanded;
    if let Some(act) = actuators {
        let v_c = if a.plasma.is_some() {
            commanded.chaser_potential_v
        } else {
            regulated_v[1]
        };
        let d = act.deliver(
            &a.config.thrusters,
            commanded.thruster_currents(),
            commanded.gun_current_a,
            v_c,
        )?;
        let gun_sign = a.config.gun.map_or(GunKind::Electron, |g| g.kind()).sign();
        delivered.thruster_currents_a = d.currents;
        delivered.gun_current_a = d.gun_current_a;
        delivered.thrust_force_rtn_n = d.thrust_rtn_n;
        delivered.mass_flow_kg_s = d.mass_flow_kg_s;
        delivered.charge_balance_residual_a =
            d.net_emitter_current_a + gun_sign * d.gun_current_a - plan.environment_current_a;
    }
    let mass_flow = delivered.mass_flow_kg_s;
    // In a plasma the craft settle at the roots of their total currents with the
    // delivered currents: on the chaser the emitters and gun drive out the net current
    // `sum_j (I_j+ - I_j-) + s_g I_g` (= the residual + the plan's I_env); the target's
    // gun drives what holds its regulated V_t, within its limit (`charging::hold`).
    let settled = match &a.plasma {
        None => None,
        Some(pair) => {
            let net_emitted_a = delivered.charge_balance_residual_a + plan.environment_current_a;
            let target_gun = pair
                .hold_target(&place(ts), regulated_v[0])
                .map_err(|e| plasma_error(Craft::Target, e))?;
            let settled = pair
                .settle_per_craft(
                    &place(cs),
                    &place(ts),
                    -net_emitted_a,
                    target_gun.into_craft_a,
                )
                .map_err(|(craft, e)| plasma_error(craft, e))?;
            Some(PlasmaRecord {
                settled,
                target_gun,
                gun_power_w: a
                    .config
                    .gun
                    .map_or(0.0, |g| delivered.gun_current_a * g.beam_energy_ev()),
            })
        }
    };
    let actual_v = settled.map_or(regulated_v, |p| [p.settled.target_v, p.settled.chaser_v]);
    dynamics.command = HeldCommand::Forces {
        thrust_rtn_n: delivered.thrust_force_rtn_n,
        target_potential_v: actual_v[0],
        chaser_potential_v: actual_v[1],
        coulomb: a.truth_coulomb,
        mass_kg,
        mass_flow_kg_s: mass_flow,
        t_start_s: t_s,
        target_reaction_mass_kg: a.target_reaction_mass_kg,
    };
    let (u, coulomb) = dynamics.control_acceleration(t_s, ts, cs)?;
    let mut step = Step::allocated(out, u, coulomb, &delivered);
    step.plasma = settled;
    Ok(Executed {
        step,
        mass_flow_kg_s: mass_flow,
        sensed_v,
        actual_v,
    })
}
