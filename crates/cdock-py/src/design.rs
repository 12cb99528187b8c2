//! `design_horizon`: the horizon design of a sweep file, `cdock design` in Python (the
//! core's [`cdock_core::scenario::design::design`], the same search and the same cases),
//! returning `design.json` as a dict.

use std::path::PathBuf;

use cdock_core::scenario::design::{DesignError, Unobserved, design};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::args::opt_int_arg;
use crate::convert::{json_to_py, type_name};
use crate::errors::BindError;
use crate::interrupt::interruptible;
use crate::scenario::PySweepPlan;
use crate::sim::runner;

/// The shortest predefined-time horizon ``T1 + T2`` (at the ratio ``T1 : T2`` of the
/// sweep file's ``[design]`` table) for which the guarantee holds over the sweep's cases
/// in at least the target fraction with the given confidence: the computation of
/// ``cdock design SWEEP.toml`` (docs/cli.md), with the GIL released. Every horizon runs
/// the same cases with the same draws, only ``controller.ptsmc.t1_s`` and ``t2_s`` set;
/// the search scans the grid up to the first horizon that passes and bisects below it to
/// the tolerance, reporting the bracket it is sure of.
///
/// Parameters
/// ----------
/// plan : SweepPlan or str or os.PathLike
///     The sweep (a :class:`SweepPlan`, or the path of its file).
/// workers : int, optional
///     Threads, 1 to 1024 (never more than the cases); default one per core. The result
///     does not depend on it.
///
/// Returns
/// -------
/// dict[str, object]
///     What ``cdock design`` writes to ``design.json``: ``cases``, ``settings`` (ratio,
///     target, confidence, horizon_min_s and horizon_max_s in s, scan_points,
///     tolerance_s in s), ``cases_needed``, ``held_needed``, ``found``, ``horizon`` and
///     ``failed_below`` (``horizon_s``, ``t1_s``, ``t2_s`` in s, ``phase``, ``held``,
///     ``cases``, ``lower_bound``, ``passes``; ``None`` when absent) and
///     ``evaluations`` (every horizon evaluated, in order, with its ``verdicts``).
///
/// Raises
/// ------
/// ScenarioError
///     The sweep cannot be designed on (``FILE:LINE:COLUMN: error: ...``): a Lyapunov
///     base, a parameter varying ``t1_s`` or ``t2_s``, fewer cases than the target can
///     be shown with; or an invalid sweep file.
/// TypeError
///     ``plan`` is neither a :class:`SweepPlan` nor a path.
/// ValueError
///     ``workers`` outside 1 to 1024.
/// FileNotFoundError, OSError
///     The file cannot be read.
/// KeyboardInterrupt
///     Ctrl-C: the running cases stop within a control step.
#[pyfunction]
#[pyo3(signature = (plan, *, workers = None))]
pub fn design_horizon<'py>(
    py: Python<'py>,
    plan: &Bound<'py, PyAny>,
    workers: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let workers = opt_int_arg("workers", workers)?;
    let owned;
    let plan = if let Ok(p) = plan.cast::<PySweepPlan>() {
        p.get()
    } else if let Ok(path) = plan.extract::<PathBuf>() {
        owned = PySweepPlan::file(&path)?;
        &owned
    } else {
        return Err(BindError::Type(format!(
            "plan must be a cdock.SweepPlan or a path, got {}",
            type_name(plan)
        ))
        .into());
    };
    let (sweep, source) = (plan.sweep(), plan.source());
    // Refused before any thread starts.
    sweep.design().map_err(|e| BindError::Sweep {
        label: source.to_owned(),
        error: e.clone(),
    })?;
    let runner = runner(workers, sweep.case_count().unwrap_or(0))?;
    let designed = interruptible(py, |c| design(sweep, &runner, Some(c), &mut Unobserved))?
        .map_err(|e| match e {
            DesignError::Refused(error) => BindError::Sweep {
                label: source.to_owned(),
                error,
            },
            other => BindError::Other(other.to_string()),
        })?;
    let report = designed.report(sweep);
    json_to_py(py, &report)?
        .cast_into::<PyDict>()
        .map_err(|_| BindError::Other("design report: not a dict".to_owned()).into())
}
