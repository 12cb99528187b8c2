//! Allocation (`cdock_core::allocation`): the demanded force to potentials, gun and emitter
//! currents, one demand or a batch.

use std::sync::Mutex;

use cdock_core::allocation::Demand;
use cdock_core::allocation::{
    Allocation, AllocationStatus, Allocator, AllocatorConfig, AnyAllocator,
};
use cdock_core::sim::Actuation;
use nalgebra::Vector3;
use pyo3::prelude::*;

use crate::args::{Args, row_of};
use crate::convert::{rows_interruptibly, to_numpy};
use crate::errors::{BindError, BindResult};
use crate::interrupt::lock;
use crate::results::result_class;
use crate::scenario::PyScenario;

/// Batches of at least this many rows run on a worker thread that Ctrl-C stops
/// ([`crate::interrupt`]); smaller ones (well under a second) with the GIL released in
/// the calling thread.
pub const INTERRUPTIBLE_ROWS: usize = 64;

/// The allocator of a scenario with `actuator.limit = "allocated"`, or of the hybrid demo
/// (`cdock_core::demo::demo_actuation(20e3)`) without one.
fn allocator_of(scenario: Option<&PyScenario>) -> BindResult<AnyAllocator> {
    let allocated = match scenario {
        None => cdock_core::demo::demo_actuation(20e3)?,
        Some(s) => match &s.data.built.config.actuation {
            Actuation::Allocated(a) => *a,
            Actuation::Ideal => {
                return Err(BindError::Scenario {
                    label: s.data.label.clone(),
                    error: cdock_core::scenario::ScenarioError::new(
                        cdock_core::scenario::ErrorKind::Conflict,
                        "actuator.limit",
                        "an allocator needs actuator.limit = \"allocated\" (its [allocation] table and [actuator.thrusters])",
                    ),
                });
            }
        },
    };
    Ok(allocated.allocator()?)
}

result_class! {
    class PyAllocation = "Allocation", rows of Allocation {
        chaser_potential_v: "_F64" = |a| a.chaser_potential_v,
        target_potential_v: "_F64" = |a| a.target_potential_v,
        gun_current_a: "_F64" = |a| a.gun_current_a,
        thruster_currents_a: "_F64" = |a| {
            a.thruster_currents().iter().map(|c| [c.positive_a, c.negative_a]).collect::<Vec<_>>()
        },
        force_rtn_n: "_F64" = |a| a.force_rtn_n,
        coulomb_force_rtn_n: "_F64" = |a| a.coulomb_force_rtn_n,
        thrust_force_rtn_n: "_F64" = |a| a.thrust_force_rtn_n,
        force_residual_rtn_n: "_F64" = |a| a.force_residual_rtn_n,
        charge_balance_residual_a: "_F64" = |a| a.charge_balance_residual_a,
        mass_flow_kg_s: "_F64" = |a| a.mass_flow_kg_s,
        objective: "_F64" = |a| a.objective,
        feasible: "npt.NDArray[np.bool_]" = |a| a.status == AllocationStatus::Feasible,
        residual_n: "_F64" = Allocation::residual_n,
    }
    as_dict -> "dict[str, npt.NDArray[Any]]";
}

#[doc = py_doc!("Allocator")]
#[pyclass(frozen, module = "cdock._cdock", name = "Allocator")]
pub struct PyAllocator {
    /// The allocator: its warm start is state, so calls from several threads take turns.
    inner: Mutex<AnyAllocator>,
    /// Its configuration and the values below, read without waiting for a running call.
    config: AllocatorConfig,
    #[doc = py_doc!("Allocator.kind")]
    #[pyo3(get)]
    kind: &'static str,
    #[doc = py_doc!("Allocator.thruster_count")]
    #[pyo3(get)]
    thruster_count: usize,
    #[doc = py_doc!("Allocator.chaser_voltage_limit_v")]
    #[pyo3(get)]
    chaser_voltage_limit_v: f64,
    #[doc = py_doc!("Allocator.target_voltage_max_v")]
    #[pyo3(get)]
    target_voltage_max_v: f64,
}

#[pymethods]
impl PyAllocator {
    #[new]
    #[pyo3(signature = (scenario = None))]
    fn py_new(scenario: Option<PyRef<'_, PyScenario>>) -> PyResult<Self> {
        let inner = allocator_of(scenario.as_deref())?;
        let config = *inner.config();
        Ok(Self {
            config,
            kind: inner.kind().name(),
            thruster_count: config.thrusters.as_slice().len(),
            chaser_voltage_limit_v: config.chaser_voltage_limit_v(),
            target_voltage_max_v: config.target_voltage_max_v,
            inner: Mutex::new(inner),
        })
    }

    #[doc = py_doc!("Allocator.thruster_directions_body")]
    #[getter]
    fn thruster_directions_body<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let t = self.config.thrusters.as_slice();
        let flat: Vec<f64> = t
            .iter()
            .flat_map(|e| {
                let d = e.direction_body();
                [d.x, d.y, d.z]
            })
            .collect();
        Ok(to_numpy(py, &[t.len(), 3], flat)?)
    }

    #[doc = py_doc!("Allocator.allocate")]
    #[pyo3(signature = (
        force_rtn_n, target_from_chaser_rtn_m, *, max_potential_difference_v = None,
        environment_current_a = None, chaser_potential_v = None
    ))]
    fn allocate(
        &self,
        py: Python<'_>,
        force_rtn_n: &Bound<'_, PyAny>,
        target_from_chaser_rtn_m: &Bound<'_, PyAny>,
        max_potential_difference_v: Option<&Bound<'_, PyAny>>,
        environment_current_a: Option<&Bound<'_, PyAny>>,
        chaser_potential_v: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyAllocation> {
        let mut a = Args::default();
        let force = a.rows::<3>("force_rtn_n", force_rtn_n)?;
        let target = a.rows::<3>("target_from_chaser_rtn_m", target_from_chaser_rtn_m)?;
        let dv = a.opt_scalars("max_potential_difference_v", max_potential_difference_v)?;
        let env = a.opt_scalars("environment_current_a", environment_current_a)?;
        let vc = a.opt_scalars("chaser_potential_v", chaser_potential_v)?;
        let n = a.rows_count()?;
        // Every row starts cold (the warm start of the previous row forgotten), so that a
        // row's result depends on that row alone, in any order and batch, and whatever
        // another thread's call did with the allocator between two rows.
        let out = rows_interruptibly(py, n, |i| {
            let demand = Demand {
                force_rtn_n: Vector3::from(force.get(i)?),
                target_from_chaser_rtn_m: Vector3::from(target.get(i)?),
                max_potential_difference_v: row_of(dv.as_ref(), i)?,
                environment_current_a: row_of(env.as_ref(), i)?.unwrap_or(0.0),
            };
            let vc = row_of(vc.as_ref(), i)?;
            let mut allocator = lock(&self.inner);
            allocator.reset_warm_start();
            Ok(match vc {
                None => allocator.allocate(&demand),
                Some(v) => allocator.allocate_at(&demand, v),
            }?)
        })?;
        Ok(PyAllocation::from_batch(py, &out)?)
    }

    fn __repr__(&self) -> String {
        format!(
            "Allocator(kind={:?}, thrusters={}, chaser_voltage_limit_v={}, target_voltage_max_v={})",
            self.kind, self.thruster_count, self.chaser_voltage_limit_v, self.target_voltage_max_v
        )
    }
}
