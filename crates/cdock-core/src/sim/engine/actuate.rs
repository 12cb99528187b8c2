//! The allocation step of a control instant, in two parts kept apart: the **plan** (the
//! on-board step of `crate::onboard`, shared with the firmware, at the geometry the
//! navigation solution gives) and its **execution** (what the actuators deliver and the
//! potentials the craft actually reach, at the true geometry). With the error models off
//! the plan is executed exactly as it was planned.

use nalgebra::Vector3;

use super::{Dynamics, Error, HeldCommand, Step, outside_contact};
use crate::allocation::{
    Allocation, AllocationStatus, AnyAllocator, MAX_THRUSTERS, ThrusterCurrents,
};
use crate::charging::{Craft, CraftCurrents, CraftPlace, PlasmaPlan};
use crate::control::ControlOutput;
use crate::onboard::{EnvironmentPlanError, target_from_chaser_rtn_m};
use crate::orbit::CartesianState;
use crate::sim::SimError;
use crate::sim::actuation::Allocated;
use crate::sim::record::PlasmaRecord;
use crate::thruster::GunKind;
use crate::uncertainty::Errors;

/// A planned allocation and the environment current its plan assumed, A.
#[derive(Debug, Clone, Copy)]
pub(super) struct Plan {
    /// The allocation.
    pub allocation: Allocation,
    /// The plan's environment current on the chaser, A (the constant `I_env`, or the
    /// plasma's at the planned `V_c`).
    pub environment_current_a: f64,
}

impl Plan {
    /// What acts before the first delayed command arrives: no current, zero commanded
    /// potentials (the charge balance then leaves `-I_env` unbalanced).
    pub fn nothing(a: &Allocated) -> Self {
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
pub(super) fn plan(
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
pub(super) struct Executed {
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
pub(super) fn execute(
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
