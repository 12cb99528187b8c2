//! Closed-loop runs: `run` (one scenario), `sweep` (many, in parallel on the core's
//! [`Runner`], the CLI's sweep runner) and `run_demo`, all through
//! [`cdock_core::scenario::Loaded::run`] (the scenario's kept build), the function the CLI
//! runs too.
//!
//! A run becomes a [`PySimResult`]: `series`, a dict of numpy arrays built from the core's
//! column table ([`cdock_core::sim::COLUMNS`]: a column added there appears here, in
//! `timeseries.csv` and in `to_pandas()` without further changes), and `summary`, a dict
//! of plain Python values converted from the run report (`summary.json`) by serde.

use cdock_core::results::RunReport;
use cdock_core::scenario::{BUILTIN_LABEL, BUILTIN_TOML, Hooks, Loaded, MAX_THREADS, Runner};
use cdock_core::sim::{
    ACTUATOR_COLUMNS, COLUMNS, Column, ColumnType, KNOWLEDGE_COLUMNS, PLASMA_COLUMNS, Record,
    RunColumn, SimResult, columns_for,
};
use std::sync::atomic::AtomicBool;

use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::args::{number, opt_int_arg};
use crate::convert::{cast, json_to_py, to_numpy};
use crate::errors::{BindError, BindResult};
use crate::interrupt::interruptible;
use crate::scenario::{PyScenario, load_text};

/// A finished run: the core's result and its report.
#[derive(Debug, Clone, PartialEq)]
pub struct Finished {
    /// Time series (emptied when a sweep does not keep series) and summary.
    pub result: SimResult,
    /// The run report (`summary.json`).
    pub report: RunReport,
}

/// Runs one scenario (its kept build); it stops once `cancel` is set (polled every control
/// step; the error is then the core's `SimError::Cancelled`).
pub fn run_data(data: &Loaded, cancel: Option<&AtomicBool>) -> BindResult<Finished> {
    let result = match cancel {
        Some(c) => data.run_cancellable(c),
        None => data.run(),
    }
    .map_err(|error| BindError::Run {
        label: data.label.clone(),
        error,
    })?;
    let report = data.report(&result);
    Ok(Finished { result, report })
}

/// The local pool of `workers` threads (rayon's default, one per core, for `None`) for
/// `cases` cases: never more threads than cases (results do not depend on the count).
///
/// # Errors
/// [`BindError::Value`] for `workers` outside `1..=MAX_THREADS`, [`BindError::Other`] if
/// the pool cannot start.
pub fn runner(workers: Option<i64>, cases: usize) -> BindResult<Runner> {
    let threads = workers
        .map(|w| {
            usize::try_from(w)
                .ok()
                .filter(|n| (1..=MAX_THREADS).contains(n))
                .map(|n| n.min(cases.max(1)))
                .ok_or_else(|| {
                    BindError::Value(format!("workers must be in [1, {MAX_THREADS}], got {w}"))
                })
        })
        .transpose()?;
    Runner::new(threads).map_err(|e| BindError::Other(e.to_string()))
}

/// Runs every scenario on a local pool of `workers` threads (rayon's default, one per
/// core, for `None`); results in input order, each case's error at its place.
/// Deterministic: a case's result depends only on its scenario. Without `keep_series`,
/// each case's records are dropped as soon as it finishes. Once `cancel` is set, cases not
/// started are skipped and running cases stop at their next control step (both come back
/// as errors).
pub fn run_many(
    items: &[Loaded],
    workers: Option<i64>,
    keep_series: bool,
    cancel: Option<&AtomicBool>,
) -> BindResult<Vec<BindResult<Finished>>> {
    let runner = runner(workers, items.len())?;
    let run = |i: usize, d: &Loaded| {
        run_data(d, cancel)
            .map(|mut f| {
                if !keep_series {
                    f.result.records = Vec::new();
                }
                f
            })
            .map_err(|e| BindError::Case {
                index: i,
                error: Box::new(e),
            })
    };
    Ok(runner
        .map(
            items,
            run,
            Hooks {
                cancel,
                ..Hooks::default()
            },
        )
        .into_iter()
        .map(|r| r.unwrap_or_else(|| Err(BindError::Other("cancelled".to_owned()))))
        .collect())
}

/// The built-in demo (the CLI's built-in scenario, `scenarios/hybrid.toml`: the hybrid
/// docking), optionally with ideal actuators, another decimation and another run length.
pub fn demo_data(
    limited: bool,
    record_every: Option<i64>,
    duration_s: Option<f64>,
) -> BindResult<Loaded> {
    let mut overrides = Vec::new();
    if !limited {
        overrides.push((
            "actuator.limit",
            Some(toml::Value::String("none".to_owned())),
        ));
    }
    if let Some(n) = record_every {
        overrides.push(("simulation.record_every", Some(toml::Value::Integer(n))));
    }
    if let Some(d) = duration_s {
        overrides.push(("simulation.duration_s", Some(toml::Value::Float(d))));
    }
    let demo = load_text(BUILTIN_TOML, "hybrid", BUILTIN_LABEL)?;
    if overrides.is_empty() {
        return Ok(demo);
    }
    (demo.with_overrides(overrides)).map_err(BindError::invalid_scenario(BUILTIN_LABEL))
}

/// The time series as a dict of arrays, one per column of the run
/// ([`columns_for`]: [`COLUMNS`], and the actuator columns of an allocated run): `(N,)`
/// for a scalar column, `(N, k)` for a vector, `(N, n, 2)` for the per-thruster currents;
/// float64, bool or int64 as the column says.
pub fn series_dict<'py>(py: Python<'py>, records: &[Record]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let mut v = Vec::new();
    for c in columns_for(records) {
        v.clear();
        for r in records {
            (c.column.values)(r, &mut v);
        }
        let shape = c.shape(records.len());
        let array = match c.column.ty {
            ColumnType::Float => to_numpy(py, &shape, v.clone())?,
            ColumnType::Bool => to_numpy(py, &shape, v.iter().map(|x| *x != 0.0).collect())?,
            // Counts are exact integers in f64.
            ColumnType::Integer => to_numpy(py, &shape, v.iter().map(|x| *x as i64).collect())?,
        };
        d.set_item(c.column.key, array)?;
    }
    Ok(d)
}

/// The summary as a dict of plain Python values: the core's summary (as
/// `summary.json["summary"]`, with the snake_case outcome and guarantee names), then the
/// rest of the run report (as the top level of `summary.json`). Converted by serde, so
/// fields added to the core's summary or report appear here unchanged.
pub fn summary_dict<'py>(py: Python<'py>, report: &RunReport) -> PyResult<Bound<'py, PyDict>> {
    let err = |e: serde_json::Error| BindError::Other(format!("summary: {e}"));
    let mut top = match serde_json::to_value(report).map_err(err)? {
        serde_json::Value::Object(o) => o,
        _ => serde_json::Map::new(),
    };
    let mut summary = match top.remove("summary") {
        Some(serde_json::Value::Object(o)) => o,
        _ => serde_json::Map::new(),
    };
    summary.insert("outcome".into(), report.summary.outcome.name().into());
    summary.insert("guarantee".into(), report.summary.guarantee.name().into());
    for (k, v) in top {
        summary.entry(k).or_insert(v);
    }
    Ok(json_to_py(py, &summary)?.cast_into::<PyDict>()?)
}

#[doc = py_doc!("SimResult")]
#[pyclass(frozen, module = "cdock._cdock", name = "SimResult")]
pub struct PySimResult {
    #[doc = py_doc!("SimResult.series")]
    #[pyo3(get)]
    series: Py<PyDict>,
    #[doc = py_doc!("SimResult.summary")]
    #[pyo3(get)]
    summary: Py<PyDict>,
}

impl PySimResult {
    /// Converts a finished run; without `series`, the series dict is empty.
    pub fn from_finished(py: Python<'_>, f: &Finished, series: bool) -> PyResult<Self> {
        Ok(Self {
            series: if series {
                series_dict(py, &f.result.records)?.unbind()
            } else {
                PyDict::new(py).unbind()
            },
            summary: summary_dict(py, &f.report)?.unbind(),
        })
    }
}

#[pymethods]
impl PySimResult {
    /// A result from its two dicts (what pickling uses; runs create results themselves).
    #[new]
    fn new(series: Bound<'_, PyDict>, summary: Bound<'_, PyDict>) -> Self {
        Self {
            series: series.unbind(),
            summary: summary.unbind(),
        }
    }

    #[doc = py_doc!("SimResult.__getnewargs__")]
    fn __getnewargs__(&self, py: Python<'_>) -> (Py<PyDict>, Py<PyDict>) {
        (self.series.clone_ref(py), self.summary.clone_ref(py))
    }

    #[doc = py_doc!("SimResult.to_pandas")]
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("cdock._frames")?
            .call_method1("series_frame", (self.series.bind(py),))
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let s = self.summary.bind(py);
        let get = |k: &str| -> PyResult<String> {
            Ok(match s.get_item(k)? {
                Some(v) => v.str()?.to_string(),
                None => "?".to_owned(),
            })
        };
        let rows = match self.series.bind(py).get_item("t_s")? {
            Some(t) => t.len()?,
            None => 0,
        };
        Ok(format!(
            "SimResult(outcome={}, end_time_s={}, rows={rows})",
            get("outcome")?,
            get("end_time_s")?
        ))
    }
}

#[doc = py_doc!("run_demo")]
#[pyfunction]
#[pyo3(signature = (*, limited = true, record_every = None, duration_s = None))]
pub fn run_demo(
    py: Python<'_>,
    limited: bool,
    record_every: Option<&Bound<'_, PyAny>>,
    #[pyo3(from_py_with = number)] duration_s: Option<f64>,
) -> PyResult<PySimResult> {
    let record_every = opt_int_arg("record_every", record_every)?;
    let data = demo_data(limited, record_every, duration_s)?;
    let finished = interruptible(py, |c| run_data(&data, Some(c)))??;
    PySimResult::from_finished(py, &finished, true)
}

#[doc = py_doc!("run")]
#[pyfunction]
pub fn run(py: Python<'_>, scenario: &Bound<'_, PyAny>) -> PyResult<PySimResult> {
    let data = cast::<PyScenario>("scenario", "cdock.Scenario", scenario)?;
    let data = data.get().data.clone();
    let finished = interruptible(py, |c| run_data(&data, Some(c)))??;
    PySimResult::from_finished(py, &finished, true)
}

#[doc = py_doc!("sweep")]
#[pyfunction]
#[pyo3(signature = (scenarios, workers = None, *, keep_series = false, return_exceptions = false))]
pub fn sweep<'py>(
    py: Python<'py>,
    scenarios: &Bound<'py, PyAny>,
    workers: Option<&Bound<'py, PyAny>>,
    keep_series: bool,
    return_exceptions: bool,
) -> PyResult<Vec<Bound<'py, PyAny>>> {
    let workers = opt_int_arg("workers", workers)?;
    let mut items = Vec::new();
    for (i, item) in scenarios.try_iter()?.enumerate() {
        let item = item?;
        let s = cast::<PyScenario>(&format!("scenarios[{i}]"), "cdock.Scenario", &item)?;
        items.push(s.get().data.clone());
    }
    let results = interruptible(py, |c| run_many(&items, workers, keep_series, Some(c)))??;
    let mut out = Vec::with_capacity(results.len());
    for r in results {
        match r {
            Ok(f) => {
                let r = PySimResult::from_finished(py, &f, keep_series)?;
                out.push(Bound::new(py, r)?.into_any());
            }
            Err(e) if return_exceptions => {
                out.push(
                    crate::errors::to_pyerr(py, &e)
                        .into_value(py)
                        .into_bound(py)
                        .into_any(),
                );
            }
            Err(e) => return Err(e.into()),
        }
    }
    Ok(out)
}

#[doc = py_doc!("series_columns")]
#[pyfunction]
#[pyo3(signature = (controller = "ptsmc", thrusters = None, *, plasma = false, uncertainty = false))]
pub fn series_columns<'py>(
    py: Python<'py>,
    controller: &str,
    thrusters: Option<&Bound<'py, PyAny>>,
    plasma: bool,
    uncertainty: bool,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let thrusters = opt_int_arg("thrusters", thrusters)?;
    if !matches!(controller, "ptsmc" | "lyapunov") {
        return Err(BindError::Value(format!(
            "controller must be \"ptsmc\" or \"lyapunov\", got {controller:?}"
        ))
        .into());
    }
    let max = cdock_core::allocation::MAX_THRUSTERS;
    let thrusters = thrusters
        .map(|n| {
            usize::try_from(n)
                .ok()
                .filter(|k| (1..=max).contains(k))
                .ok_or_else(|| BindError::Value(format!("thrusters must be in 1..={max}, got {n}")))
        })
        .transpose()?;
    if plasma && thrusters.is_none() {
        return Err(BindError::Value(
            "plasma = True needs thrusters: only allocated runs have the plasma columns".to_owned(),
        )
        .into());
    }
    // Each group of columns, whether the run has it, and its `*_only` flags.
    let groups: [(&[Column], bool, [bool; 3]); 4] = [
        (COLUMNS, true, [false, false, false]),
        (ACTUATOR_COLUMNS, thrusters.is_some(), [true, false, false]),
        (PLASMA_COLUMNS, plasma, [true, true, false]),
        (KNOWLEDGE_COLUMNS, uncertainty, [false, false, true]),
    ];
    (groups.into_iter())
        .filter(|(_, on, _)| *on)
        .flat_map(|(columns, _, only)| columns.iter().map(move |c| (c, only)))
        .map(|(c, [allocated_only, plasma_only, uncertainty_only])| {
            let d = PyDict::new(py);
            let width = match thrusters {
                Some(n) if c.per_thruster => 2 * n,
                _ => c.width(),
            };
            let run_column = RunColumn { column: c, width };
            d.set_item("key", c.key)?;
            d.set_item("csv", run_column.csv_names(controller).to_vec())?;
            let shape = run_column.shape(1);
            d.set_item(
                "shape",
                pyo3::types::PyTuple::new(py, shape.get(1..).unwrap_or(&[]))?,
            )?;
            d.set_item("allocated_only", allocated_only)?;
            d.set_item("plasma_only", plasma_only)?;
            d.set_item("uncertainty_only", uncertainty_only)?;
            d.set_item(
                "dtype",
                match c.ty {
                    ColumnType::Float => "float64",
                    ColumnType::Bool => "bool",
                    ColumnType::Integer => "int64",
                },
            )?;
            d.set_item("unit", c.unit)?;
            d.set_item("doc", c.doc)?;
            Ok(d)
        })
        .collect()
}
