//! Allocation (`cdock_core::allocation`): the demanded force to potentials, gun and emitter
//! currents, one demand or a batch.

use std::sync::atomic::AtomicBool;
use std::sync::{Mutex, MutexGuard, PoisonError};

use cdock_core::allocation::Demand;
use cdock_core::allocation::{
    Allocation, AllocationStatus, Allocator, AllocatorConfig, AllocatorKind, AnyAllocator,
};
use cdock_core::sim::Actuation;
use nalgebra::Vector3;
use pyo3::prelude::*;

use crate::args::{Args, row_of};
use crate::convert::{map_rows, to_numpy};
use crate::errors::{BindError, BindResult};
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
    class PyAllocation = "Allocation", rows of Allocation {
        /// Chaser potential ``V_c``, V.
        chaser_potential_v: "_F64" = |a| a.chaser_potential_v,
        /// Target potential ``V_t``, V.
        target_potential_v: "_F64" = |a| a.target_potential_v,
        /// Chaser gun current, A.
        gun_current_a: "_F64" = |a| a.gun_current_a,
        /// ``[I+, I-]`` per emitter, A, shape (n, 2) or (N, n, 2).
        thruster_currents_a: "_F64" = |a| {
            a.thruster_currents().iter().map(|c| [c.positive_a, c.negative_a]).collect::<Vec<_>>()
        },
        /// Achieved force, N, chaser RTN.
        force_rtn_n: "_F64" = |a| a.force_rtn_n,
        /// Coulomb part, N, chaser RTN.
        coulomb_force_rtn_n: "_F64" = |a| a.coulomb_force_rtn_n,
        /// Thrust part, N, chaser RTN.
        thrust_force_rtn_n: "_F64" = |a| a.thrust_force_rtn_n,
        /// Demand minus achieved, N, chaser RTN.
        force_residual_rtn_n: "_F64" = |a| a.force_residual_rtn_n,
        /// Charge-balance residual, A.
        charge_balance_residual_a: "_F64" = |a| a.charge_balance_residual_a,
        /// Propellant flow, kg/s.
        mass_flow_kg_s: "_F64" = |a| a.mass_flow_kg_s,
        /// Objective value (A^2 or A).
        objective: "_F64" = |a| a.objective,
        /// Whether the demand was met.
        feasible: "npt.NDArray[np.bool_]" = |a| a.status == AllocationStatus::Feasible,
        /// Unmet force, N.
        residual_n: "_F64" = Allocation::residual_n,
    }
    /// The fields as a dict of arrays.
    as_dict -> "dict[str, npt.NDArray[Any]]";
}

/// The allocator of docs/model.md section 10: each demanded force on the chaser becomes the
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
        let mut a = Args::default();
        let force = a.rows::<3>("force_rtn_n", force_rtn_n)?;
        let target = a.rows::<3>("target_from_chaser_rtn_m", target_from_chaser_rtn_m)?;
        let dv = a.opt_scalars("max_potential_difference_v", max_potential_difference_v)?;
        let env = a.opt_scalars("environment_current_a", environment_current_a)?;
        let vc = a.opt_scalars("chaser_potential_v", chaser_potential_v)?;
        let n = a.rows_count()?;
        // Every row starts cold (the warm start of the previous row forgotten), so that a
        // row's result depends on that row alone, in any order and batch.
        let allocate = |allocator: &mut AnyAllocator, cancel: Option<&AtomicBool>| {
            map_rows(n, cancel, |i| {
                let demand = Demand {
                    force_rtn_n: Vector3::from(force.get(i)?),
                    target_from_chaser_rtn_m: Vector3::from(target.get(i)?),
                    max_potential_difference_v: row_of(dv.as_ref(), i)?,
                    environment_current_a: row_of(env.as_ref(), i)?.unwrap_or(0.0),
                };
                let vc = row_of(vc.as_ref(), i)?;
                allocator.reset_warm_start();
                Ok(match vc {
                    None => allocator.allocate(&demand),
                    Some(v) => allocator.allocate_at(&demand, v),
                }?)
            })
        };
        let inner = &self.inner;
        // A big batch runs where Ctrl-C can stop it; a small one is not worth a thread.
        // Either waits for the allocator (another thread's call) without the GIL.
        let out = if n.unwrap_or(1) >= INTERRUPTIBLE_ROWS {
            crate::interrupt::interruptible(py, |c| allocate(&mut lock(inner), Some(c)))??
        } else {
            py.detach(|| allocate(&mut lock(inner), None))?
        };
        Ok(PyAllocation::from_batch(py, &out)?)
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
