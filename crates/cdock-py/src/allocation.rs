//! Allocation (`cdock_core::allocation`): the demanded force to potentials, gun and emitter
//! currents, one demand or a batch.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, MutexGuard, PoisonError};

use cdock_core::allocation::{
    Allocation, AllocationStatus, Allocator, AllocatorConfig, AllocatorKind, AnyAllocator, Demand,
};
use cdock_core::sim::Actuation;
use nalgebra::Vector3;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{
    Batch, common_rows, rows, rows_to_numpy, scalars, scalars_to_numpy, to_numpy,
};
use crate::errors::{BindError, BindResult};
use crate::scenario::PyScenario;

/// Batches of at least this many rows run on a worker thread that Ctrl-C stops
/// ([`crate::interrupt`]); smaller ones (well under a second) with the GIL released in
/// the calling thread.
pub const INTERRUPTIBLE_ROWS: usize = 64;

/// One demand as the bindings read it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DemandRow {
    /// The core's demand.
    pub demand: Demand,
    /// A commanded chaser potential, V (`None`: the allocator searches `V_c`).
    pub chaser_potential_v: Option<f64>,
}

/// Allocates every row in order, each cold (the warm start of the previous row
/// forgotten), so that a row's result depends on that row alone, in any order and batch.
///
/// # Errors
/// The first row's error, with its index when `batched`.
pub fn allocate_rows(
    allocator: &mut AnyAllocator,
    demands: &[DemandRow],
    batched: bool,
) -> BindResult<Vec<Allocation>> {
    allocate_rows_cancellable(allocator, demands, batched, None)
}

/// [`allocate_rows`] that stops before the next row once `cancel` is set
/// ([`BindError::Other`] `cancelled`).
///
/// # Errors
/// As [`allocate_rows`], or the cancellation.
pub fn allocate_rows_cancellable(
    allocator: &mut AnyAllocator,
    demands: &[DemandRow],
    batched: bool,
    cancel: Option<&AtomicBool>,
) -> BindResult<Vec<Allocation>> {
    demands
        .iter()
        .enumerate()
        .map(|(i, d)| {
            if cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                return Err(BindError::Other(format!("cancelled before row {i}")));
            }
            allocator.reset_warm_start();
            let out = match d.chaser_potential_v {
                None => allocator.allocate(&d.demand),
                Some(v) => allocator.allocate_at(&d.demand, v),
            };
            out.map_err(|e| {
                let e = BindError::from(e);
                if batched { e.at_row(i) } else { e }
            })
        })
        .collect()
}

/// The allocator of a scenario with `actuator.limit = "allocated"`, or of the hybrid demo
/// (`cdock_core::demo::demo_actuation(20e3)`) without one.
///
/// # Errors
/// [`BindError::Scenario`] for a scenario with ideal actuation; the allocator's
/// configuration errors.
pub fn allocator_of(scenario: Option<&PyScenario>) -> BindResult<AnyAllocator> {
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

/// The result of :meth:`Allocator.allocate` (read-only). For one demand the fields are
/// scalars (0-d arrays) and vectors of shape (3,); for N demands they gain a leading axis
/// of N.
///
/// Attributes
/// ----------
/// chaser_potential_v, target_potential_v : numpy.ndarray, shape () or (N,)
///     Potentials ``V_c``, ``V_t``, V (``V_t`` is sent to the cooperative target).
/// gun_current_a : numpy.ndarray, shape () or (N,)
///     Chaser gun current ``I_g >= 0``, A (zero without a gun).
/// thruster_currents_a : numpy.ndarray, shape (n, 2) or (N, n, 2)
///     ``[I+, I-]`` of each of the n emitters, layout order, A.
/// force_rtn_n, coulomb_force_rtn_n, thrust_force_rtn_n : numpy.ndarray, shape (3,) or (N, 3)
///     Achieved total force, its Coulomb part and its thrust part on the chaser, N,
///     chaser RTN.
/// force_residual_rtn_n : numpy.ndarray, shape (3,) or (N, 3)
///     Demand minus achieved force, N, chaser RTN (rounding-level when feasible).
/// charge_balance_residual_a : numpy.ndarray, shape () or (N,)
///     ``sum (I+ - I-) + s_g I_g - I_env``, A (rounding-level except for the simplified
///     allocator, which has no charge balance).
/// mass_flow_kg_s : numpy.ndarray, shape () or (N,)
///     Propellant flow ``sum I / (q/m)``, kg/s.
/// objective : numpy.ndarray, shape () or (N,)
///     The value minimised: A^2 (sum of squares) or A (total current).
/// feasible : numpy.ndarray of bool, shape () or (N,)
///     Whether the demand was met.
/// residual_n : numpy.ndarray, shape () or (N,)
///     ``|F_demand - F_achieved|``, N, where infeasible; zero where feasible.
#[pyclass(frozen, module = "cdock._cdock", name = "Allocation")]
pub struct PyAllocation {
    /// Chaser potential ``V_c``, V.
    #[pyo3(get)]
    chaser_potential_v: Py<PyAny>,
    /// Target potential ``V_t``, V.
    #[pyo3(get)]
    target_potential_v: Py<PyAny>,
    /// Chaser gun current, A.
    #[pyo3(get)]
    gun_current_a: Py<PyAny>,
    /// ``[I+, I-]`` per emitter, A, shape (n, 2) or (N, n, 2).
    #[pyo3(get)]
    thruster_currents_a: Py<PyAny>,
    /// Achieved force, N, chaser RTN.
    #[pyo3(get)]
    force_rtn_n: Py<PyAny>,
    /// Coulomb part, N, chaser RTN.
    #[pyo3(get)]
    coulomb_force_rtn_n: Py<PyAny>,
    /// Thrust part, N, chaser RTN.
    #[pyo3(get)]
    thrust_force_rtn_n: Py<PyAny>,
    /// Demand minus achieved, N, chaser RTN.
    #[pyo3(get)]
    force_residual_rtn_n: Py<PyAny>,
    /// Charge-balance residual, A.
    #[pyo3(get)]
    charge_balance_residual_a: Py<PyAny>,
    /// Propellant flow, kg/s.
    #[pyo3(get)]
    mass_flow_kg_s: Py<PyAny>,
    /// Objective value (A^2 or A).
    #[pyo3(get)]
    objective: Py<PyAny>,
    /// Whether the demand was met.
    #[pyo3(get)]
    feasible: Py<PyAny>,
    /// Unmet force, N.
    #[pyo3(get)]
    residual_n: Py<PyAny>,
}

/// The field names of :class:`Allocation`, in order.
const FIELDS: [&str; 13] = [
    "chaser_potential_v",
    "target_potential_v",
    "gun_current_a",
    "thruster_currents_a",
    "force_rtn_n",
    "coulomb_force_rtn_n",
    "thrust_force_rtn_n",
    "force_residual_rtn_n",
    "charge_balance_residual_a",
    "mass_flow_kg_s",
    "objective",
    "feasible",
    "residual_n",
];

impl PyAllocation {
    fn new(py: Python<'_>, out: &[Allocation], batched: bool) -> BindResult<Self> {
        let scalar = |f: fn(&Allocation) -> f64| -> BindResult<Py<PyAny>> {
            let b = Batch {
                items: out.iter().map(f).collect(),
                batched,
            };
            Ok(scalars_to_numpy(py, &b)?.unbind())
        };
        let vector = |f: fn(&Allocation) -> Vector3<f64>| -> BindResult<Py<PyAny>> {
            let b = Batch {
                items: out.iter().map(|a| f(a).into()).collect::<Vec<[f64; 3]>>(),
                batched,
            };
            Ok(rows_to_numpy(py, &b)?.unbind())
        };
        let n = out.first().map_or(0, |a| a.thruster_count);
        let currents: Vec<f64> = out
            .iter()
            .flat_map(|a| {
                a.thruster_currents()
                    .iter()
                    .flat_map(|c| [c.positive_a, c.negative_a])
            })
            .collect();
        let shape: Vec<usize> = if batched {
            vec![out.len(), n, 2]
        } else {
            vec![n, 2]
        };
        let feasible = Batch {
            items: out
                .iter()
                .map(|a| a.status == AllocationStatus::Feasible)
                .collect(),
            batched,
        };
        Ok(Self {
            chaser_potential_v: scalar(|a| a.chaser_potential_v)?,
            target_potential_v: scalar(|a| a.target_potential_v)?,
            gun_current_a: scalar(|a| a.gun_current_a)?,
            thruster_currents_a: to_numpy(py, &shape, currents)?.unbind(),
            force_rtn_n: vector(|a| a.force_rtn_n)?,
            coulomb_force_rtn_n: vector(|a| a.coulomb_force_rtn_n)?,
            thrust_force_rtn_n: vector(|a| a.thrust_force_rtn_n)?,
            force_residual_rtn_n: vector(|a| a.force_residual_rtn_n)?,
            charge_balance_residual_a: scalar(|a| a.charge_balance_residual_a)?,
            mass_flow_kg_s: scalar(|a| a.mass_flow_kg_s)?,
            objective: scalar(|a| a.objective)?,
            feasible: scalars_to_numpy(py, &feasible)?.unbind(),
            residual_n: scalar(Allocation::residual_n)?,
        })
    }

    fn fields(&self) -> [&Py<PyAny>; 13] {
        [
            &self.chaser_potential_v,
            &self.target_potential_v,
            &self.gun_current_a,
            &self.thruster_currents_a,
            &self.force_rtn_n,
            &self.coulomb_force_rtn_n,
            &self.thrust_force_rtn_n,
            &self.force_residual_rtn_n,
            &self.charge_balance_residual_a,
            &self.mass_flow_kg_s,
            &self.objective,
            &self.feasible,
            &self.residual_n,
        ]
    }
}

#[pymethods]
impl PyAllocation {
    /// The fields as a dict of arrays.
    fn as_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, value) in FIELDS.iter().zip(self.fields()) {
            d.set_item(*name, value)?;
        }
        Ok(d)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let parts = FIELDS
            .iter()
            .zip(self.fields())
            .map(|(name, value)| Ok(format!("{name}={}", value.bind(py).repr()?)))
            .collect::<PyResult<Vec<String>>>()?;
        Ok(format!("Allocation({})", parts.join(", ")))
    }
}

/// The allocator of MODEL.md section 10: each demanded force on the chaser becomes the
/// chaser and target potentials, the chaser's gun current and the currents of every
/// emitter, with least current, force balance, charge balance and every limit (the same
/// code the simulation runs each control step).
///
/// Parameters
/// ----------
/// scenario : Scenario, optional
///     A scenario with ``actuator.limit = "allocated"``: its ``[allocation]`` table,
///     ``[actuator.thrusters]`` and sphere radii (``[geometry]``). Default: the hybrid
///     demo (+-20 kV, 30 keV electron gun, six bipolar emitters, Debye length 200 m, the
///     no_std active-set allocator).
///
/// Raises
/// ------
/// ScenarioError
///     The scenario does not use allocated actuation.
/// ModelError
///     An allocator that does not accept the configuration (e.g. the simplified one on a
///     layout other than six-axis).
///
/// Notes
/// -----
/// One ``Allocator`` may be shared by threads: their calls take turns (each waits, with
/// the GIL released, for the one before), and every row starts cold, so each result is
/// the same as from an allocator of its own.
#[pyclass(frozen, module = "cdock._cdock", name = "Allocator")]
pub struct PyAllocator {
    /// The allocator: its warm start is state, so calls from several threads take turns.
    inner: Mutex<AnyAllocator>,
    /// Its configuration and kind, read without waiting for a running call.
    config: AllocatorConfig,
    kind: AllocatorKind,
}

/// The allocator of `m`, even if a call that held it panicked (every row starts cold).
fn lock(m: &Mutex<AnyAllocator>) -> MutexGuard<'_, AnyAllocator> {
    m.lock().unwrap_or_else(PoisonError::into_inner)
}

#[pymethods]
impl PyAllocator {
    #[new]
    #[pyo3(signature = (scenario = None))]
    fn py_new(scenario: Option<PyRef<'_, PyScenario>>) -> PyResult<Self> {
        let inner = allocator_of(scenario.as_deref())?;
        Ok(Self {
            config: *inner.config(),
            kind: inner.kind(),
            inner: Mutex::new(inner),
        })
    }

    /// ``"active_set"``, ``"clarabel"`` or ``"simplified"``.
    #[getter]
    fn kind(&self) -> &'static str {
        self.kind.name()
    }

    /// Number of emitters in the layout.
    #[getter]
    fn thruster_count(&self) -> usize {
        self.config.thrusters.as_slice().len()
    }

    /// Thrust direction of each emitter, shape (n, 3), chaser body frame (= chaser RTN).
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

    /// Chaser potential limit in use, V: ``V_c,max``, or ``min V_th`` without a gun.
    #[getter]
    fn chaser_voltage_limit_v(&self) -> f64 {
        self.config.chaser_voltage_limit_v()
    }

    /// Target potential limit ``V_t,max``, V.
    #[getter]
    fn target_voltage_max_v(&self) -> f64 {
        self.config.target_voltage_max_v
    }

    /// Allocates one demand (arrays of shape (3,)) or N demands (shape (N, 3); scalars
    /// broadcast), in order, with the GIL released.
    ///
    /// Parameters
    /// ----------
    /// force_rtn_n : array_like, shape (3,) or (N, 3)
    ///     Demanded force on the chaser ``m U``, N, chaser RTN.
    /// target_from_chaser_rtn_m : array_like, shape (3,) or (N, 3)
    ///     Position of the target's centre relative to the chaser's, m, chaser RTN; its
    ///     length is the centre distance (at least ``R_t + R_c``).
    /// max_potential_difference_v : float or array_like, shape (N,), optional
    ///     Largest allowed ``|V_t - V_c|``, V (>= 0), e.g. inside the final distance
    ///     before contact. Default: no limit.
    /// environment_current_a : float or array_like, shape (N,), optional
    ///     Net current the chaser collects from the plasma ``I_env``, A (default 0).
    /// chaser_potential_v : float or array_like, shape (N,), optional
    ///     Hold the chaser at this potential, V (within the limit) instead of searching
    ///     for the best one.
    ///
    /// Returns
    /// -------
    /// Allocation
    ///
    /// Raises
    /// ------
    /// ModelError
    ///     NaN, intersecting spheres, a negative potential-difference limit, a commanded
    ///     potential outside the limit, or a charge balance no potential can meet (the
    ///     row is named for a batch).
    /// ShapeError
    ///     Wrong shapes, or batches of different lengths.
    /// IntegerOverflowError
    ///     An int beyond float64 in an argument.
    /// KeyboardInterrupt
    ///     Ctrl-C during a batch of 64 rows or more (it stops before the next row).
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
        let force = rows::<3>("force_rtn_n", force_rtn_n)?;
        let target = rows::<3>("target_from_chaser_rtn_m", target_from_chaser_rtn_m)?;
        let optional =
            |name: &str, x: Option<&Bound<'_, PyAny>>| -> BindResult<Option<Batch<f64>>> {
                x.map(|v| scalars(name, v)).transpose()
            };
        let dv = optional("max_potential_difference_v", max_potential_difference_v)?;
        let env = optional("environment_current_a", environment_current_a)?;
        let vc = optional("chaser_potential_v", chaser_potential_v)?;
        let n = common_rows(&[
            ("force_rtn_n", force.rows()),
            ("target_from_chaser_rtn_m", target.rows()),
            (
                "max_potential_difference_v",
                dv.as_ref().and_then(Batch::rows),
            ),
            ("environment_current_a", env.as_ref().and_then(Batch::rows)),
            ("chaser_potential_v", vc.as_ref().and_then(Batch::rows)),
        ])?;
        let pick = |b: &Option<Batch<f64>>, i: usize| b.as_ref().map(|b| b.get(i)).transpose();
        let demands = (0..n.unwrap_or(1))
            .map(|i| {
                Ok(DemandRow {
                    demand: Demand {
                        force_rtn_n: Vector3::from(force.get(i)?),
                        target_from_chaser_rtn_m: Vector3::from(target.get(i)?),
                        max_potential_difference_v: pick(&dv, i)?,
                        environment_current_a: pick(&env, i)?.unwrap_or(0.0),
                    },
                    chaser_potential_v: pick(&vc, i)?,
                })
            })
            .collect::<BindResult<Vec<DemandRow>>>()?;
        let inner = &self.inner;
        let batched = n.is_some();
        // A big batch runs where Ctrl-C can stop it; a small one is not worth a thread.
        // Either waits for the allocator (another thread's call) without the GIL.
        let out = if demands.len() >= INTERRUPTIBLE_ROWS {
            crate::interrupt::interruptible(py, |c| {
                allocate_rows_cancellable(&mut lock(inner), &demands, batched, Some(c))
            })??
        } else {
            py.detach(|| allocate_rows(&mut lock(inner), &demands, batched))?
        };
        Ok(PyAllocation::new(py, &out, n.is_some())?)
    }

    fn __repr__(&self) -> String {
        format!(
            "Allocator(kind={:?}, thrusters={}, chaser_voltage_limit_v={}, target_voltage_max_v={})",
            self.kind(),
            self.thruster_count(),
            self.chaser_voltage_limit_v(),
            self.target_voltage_max_v()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_allocated_in_order_and_errors_name_their_row() {
        let mut a = allocator_of(None).unwrap();
        let ok = DemandRow {
            demand: Demand::new(Vector3::new(1e-5, 0.0, 0.0), Vector3::new(0.0, 10.0, 0.0)),
            chaser_potential_v: None,
        };
        let bad = DemandRow {
            demand: Demand::new(Vector3::new(1e-5, 0.0, 0.0), Vector3::new(0.0, 1.0, 0.0)),
            chaser_potential_v: None,
        };
        let out = allocate_rows(&mut a, &[ok, ok], true).unwrap();
        assert_eq!(out[0], out[1]);
        let err = allocate_rows(&mut a, &[ok, bad], true).unwrap_err();
        assert!(err.to_string().starts_with("row 1: "), "{err}");
    }
}
