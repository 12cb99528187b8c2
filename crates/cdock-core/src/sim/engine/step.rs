//! What one control step commanded and held over the control period: the controller's
//! output, the acceleration applied at the control instant (m/s^2, chaser RTN), whether
//! the step saturated, and for allocated runs what the actuators delivered (potentials in
//! V, currents in A, forces in N, chaser RTN), the plasma's currents and the loop's
//! knowledge; the records of `timeseries.csv` are made from it.

use nalgebra::{SVector, Vector3};

use crate::allocation::{Allocation, AllocationStatus, MAX_THRUSTERS};
use crate::control::ControlOutput;
use crate::sim::record::{ActuatorRecord, KnowledgeRecord, PlasmaRecord};

/// What one control step commanded: the controller's output, the acceleration actually
/// applied at the control instant, and the allocation, if any.
#[derive(Debug, Clone, Copy)]
pub(super) struct Step {
    /// The controller's output.
    pub control: ControlOutput,
    /// The acceleration applied at the control instant, m/s^2, chaser RTN.
    pub applied_rtn_mps2: Vector3<f64>,
    /// Whether the demand was not met (clipped, or an allocation that is not feasible).
    pub saturated: bool,
    /// What the actuators delivered (allocated runs).
    pub actuator: Option<ActuatorRecord>,
    /// The plasma's currents and the potentials the craft settled at (runs in a plasma).
    pub plasma: Option<PlasmaRecord>,
    /// What the loop knew and planned (runs with `[uncertainty]` only).
    pub knowledge: Option<KnowledgeRecord>,
}

impl Step {
    /// The step of ideal actuation: the controller's command applied as it is.
    pub(super) fn ideal(control: ControlOutput) -> Self {
        Self {
            control,
            applied_rtn_mps2: control.accel_rtn_mps2,
            saturated: control.saturated,
            actuator: None,
            plasma: None,
            knowledge: None,
        }
    }

    /// The step of allocated actuation: `a` delivered, giving the acceleration `applied`
    /// (m/s^2) with the Coulomb force `coulomb_rtn_n` (N), both chaser RTN.
    pub(super) fn allocated(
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

/// A vector as the array a record holds.
pub(super) fn to_array<const N: usize>(v: &SVector<f64, N>) -> [f64; N] {
    let mut a = [0.0; N];
    a.copy_from_slice(v.as_slice());
    a
}
