//! The dispersion report of a sweep's results (`cdock.dispersion_report`) and the
//! one-sided lower confidence bound on a rate (`cdock.lower_bound`): the core's
//! [`cdock_core::scenario::report`], the code behind `stats.json["report"]` of
//! `cdock sweep`.
//!
//! A result's summary comes back from its `summary` dict (plain values, the snake_case
//! outcome and guarantee names) through serde into the core's [`Summary`], so a field the
//! core adds to the summary reaches the report without a change here.

use cdock_core::scenario::report::{
    CaseResult, DispersionReport, Metric, Rate, checked_lower_bound,
};
use cdock_core::sim::{Guarantee, Outcome, Summary};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use crate::args::{float_arg, int_arg};
use crate::convert::{json_to_py, type_name};
use crate::errors::{BindError, BindResult, ERRORS_MODULE};
use crate::results::result_class;
use crate::sim::PySimResult;

result_class! {
    #[derive(Clone, PartialEq)]
    class PyRate = "Rate" (eq), from Rate, no field docstrings {
        successes: u64 as "int" = |r| r.successes,
        cases: u64 as "int" = |r| r.cases,
        rate: f64 as "float" = |r| r.rate,
        lower_90: f64 as "float" = |r| r.lower_90,
        lower_95: f64 as "float" = |r| r.lower_95,
    }
    repr debug;
}

result_class! {
    #[derive(PartialEq)]
    class PyStatistics = "Statistics" (eq), from Metric, no field docstrings {
        name: &'static str as "str" = |m| m.name,
        unit: &'static str as "str" = |m| m.unit,
        over: &'static str as "str" = |m| m.over.name(),
        count: usize as "int" = |m| m.stats.count,
        mean: f64 as "float" = |m| m.stats.mean,
        std: f64 as "float" = |m| m.stats.std,
        mean_plus_3sigma: f64 as "float" = |m| m.stats.mean_plus_3sigma,
        p0_135: f64 as "float" = |m| m.stats.p0_135,
        p99_865: f64 as "float" = |m| m.stats.p99_865,
        min: f64 as "float" = |m| m.stats.min,
        max: f64 as "float" = |m| m.stats.max,
    }
    repr debug;
}

#[doc = py_doc!("DispersionReport")]
#[pyclass(frozen, module = "cdock._cdock", name = "DispersionReport")]
pub struct PyDispersionReport {
    report: DispersionReport,
    #[pyo3(get)]
    cases: u64,
    #[pyo3(get)]
    completed: u64,
    #[pyo3(get)]
    invalid: u64,
    #[pyo3(get)]
    failed: u64,
    #[pyo3(get)]
    cancelled: u64,
    #[pyo3(get)]
    docked: PyRate,
    #[pyo3(get)]
    guarantee_held: PyRate,
}

#[pymethods]
impl PyDispersionReport {
    #[getter]
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for m in &self.report.metrics {
            d.set_item(m.name, PyStatistics::new(py, m)?)?;
        }
        Ok(d)
    }

    #[doc = py_doc!("DispersionReport.to_dict")]
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.report)
    }

    fn __repr__(&self) -> String {
        let r = &self.report;
        format!(
            "DispersionReport(cases={}, docked={}/{}, guarantee_held={}/{}, metrics={})",
            r.cases,
            r.docked.successes,
            r.docked.cases,
            r.guarantee_held.successes,
            r.guarantee_held.cases,
            r.metrics.len()
        )
    }
}

/// A Python value (from a summary dict) as JSON; `path` names it in errors.
fn to_json(obj: &Bound<'_, PyAny>, path: &str) -> Result<serde_json::Value, String> {
    use serde_json::Value;
    if obj.is_none() {
        return Ok(Value::Null);
    }
    if let Ok(b) = obj.cast::<PyBool>() {
        return Ok(Value::Bool(b.is_true()));
    }
    if obj.is_instance_of::<PyInt>() {
        if let Ok(u) = obj.extract::<u64>() {
            return Ok(u.into());
        }
        return obj
            .extract::<i64>()
            .map(Value::from)
            .map_err(|_| format!("{path} = {obj} does not fit in 64 bits"));
    }
    if let Ok(f) = obj.cast::<PyFloat>() {
        return serde_json::Number::from_f64(f.value())
            .map(Value::Number)
            .ok_or_else(|| format!("{path} = {} is not finite", f.value()));
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(Value::String(s.to_string()));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let mut out = Vec::new();
        for (i, item) in obj.try_iter().map_err(|e| e.to_string())?.enumerate() {
            let item = item.map_err(|e| e.to_string())?;
            out.push(to_json(&item, &format!("{path}[{i}]"))?);
        }
        return Ok(Value::Array(out));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut map = serde_json::Map::new();
        for (k, v) in d.iter() {
            let key: String = k
                .extract()
                .map_err(|_| format!("{path}: keys must be strings, got {}", type_name(&k)))?;
            let value = to_json(&v, &format!("{path}.{key}"))?;
            map.insert(key, value);
        }
        return Ok(Value::Object(map));
    }
    Err(format!(
        "{path}: a {} is not a summary value",
        type_name(obj)
    ))
}

/// Replaces the snake_case name (`name`) at `key` by the variant's serde form (`serde`).
fn variant<T: Copy + serde::Serialize>(
    map: &mut serde_json::Map<String, serde_json::Value>,
    key: &str,
    all: &[T],
    name: fn(T) -> &'static str,
) -> Result<(), String> {
    let Some(serde_json::Value::String(given)) = map.get(key) else {
        return Err(format!("summary[{key:?}] is missing or not a string"));
    };
    let v = all.iter().find(|v| name(**v) == given).ok_or_else(|| {
        let names: Vec<&str> = all.iter().map(|v| name(*v)).collect();
        format!(
            "summary[{key:?}] = {given:?} is not one of {}",
            names.join(", ")
        )
    })?;
    let serde_name = serde_json::to_value(v).map_err(|e| e.to_string())?;
    map.insert(key.to_owned(), serde_name);
    Ok(())
}

/// The core's summary from a result's `summary` dict.
fn summary_of(dict: &Bound<'_, PyAny>) -> Result<Summary, String> {
    let serde_json::Value::Object(mut map) = to_json(dict, "summary")? else {
        return Err(format!("summary must be a dict, got {}", type_name(dict)));
    };
    variant(&mut map, "outcome", &Outcome::ALL, Outcome::name)?;
    variant(&mut map, "guarantee", &Guarantee::ALL, Guarantee::name)?;
    serde_json::from_value(serde_json::Value::Object(map)).map_err(|e| format!("summary: {e}"))
}

/// What became of one item of the results: a run, or an exception in its place.
enum Item {
    Ran(Box<Summary>),
    Invalid,
    Failed,
}

fn item(obj: &Bound<'_, PyAny>, i: usize) -> BindResult<Item> {
    let py = obj.py();
    if obj.is_instance_of::<PySimResult>() {
        let summary = obj
            .getattr("summary")
            .map_err(|e| BindError::Other(e.to_string()))?;
        return summary_of(&summary)
            .map(|s| Item::Ran(Box::new(s)))
            .map_err(|m| BindError::Value(format!("results[{i}]: {m}")));
    }
    if obj.is_instance_of::<pyo3::exceptions::PyBaseException>() {
        let scenario_error = py
            .import(ERRORS_MODULE)
            .and_then(|m| m.getattr("ScenarioError"))
            .map_err(|e| BindError::Other(e.to_string()))?;
        let invalid = obj
            .is_instance(&scenario_error)
            .map_err(|e| BindError::Other(e.to_string()))?;
        return Ok(if invalid { Item::Invalid } else { Item::Failed });
    }
    Err(BindError::Type(format!(
        "results[{i}] must be a cdock.SimResult or an exception (a failed case), got {}",
        type_name(obj)
    )))
}

#[doc = py_doc!("dispersion_report")]
#[pyfunction]
pub fn dispersion_report(results: &Bound<'_, PyAny>) -> PyResult<PyDispersionReport> {
    let mut items = Vec::new();
    for (i, obj) in results.try_iter()?.enumerate() {
        items.push(item(&obj?, i)?);
    }
    let report = DispersionReport::from_results(items.iter().map(|it| match it {
        Item::Ran(s) => CaseResult::Ran(s),
        Item::Invalid => CaseResult::Invalid,
        Item::Failed => CaseResult::Failed,
    }));
    Ok(PyDispersionReport {
        cases: report.cases,
        completed: report.completed,
        invalid: report.invalid,
        failed: report.failed,
        cancelled: report.cancelled,
        docked: PyRate::new(results.py(), &report.docked)?,
        guarantee_held: PyRate::new(results.py(), &report.guarantee_held)?,
        report,
    })
}

#[doc = py_doc!("lower_bound")]
#[pyfunction]
pub fn lower_bound(
    successes: &Bound<'_, PyAny>,
    trials: &Bound<'_, PyAny>,
    confidence: &Bound<'_, PyAny>,
) -> PyResult<f64> {
    let count = |name: &str, obj: &Bound<'_, PyAny>| -> BindResult<u64> {
        let n = int_arg(name, obj)?;
        u64::try_from(n).map_err(|_| BindError::Value(format!("{name} must be >= 0, got {n}")))
    };
    let s = count("successes", successes)?;
    let n = count("trials", trials)?;
    let c = float_arg("confidence", confidence)?;
    checked_lower_bound(s, n, c).map_err(|e| BindError::Value(e.to_string()).into())
}
