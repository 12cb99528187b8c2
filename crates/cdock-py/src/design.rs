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

#[doc = py_doc!("design_horizon")]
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
    let (sweep, source) = (&plan.sweep, plan.source.as_str());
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
