//! Scenarios (`cdock_core::scenario`): `Scenario` from a TOML file, string or dict, with
//! the CLI's schema and error messages; parameter overrides by path; `SweepPlan`, the
//! cases of a sweep file as the CLI's `cdock sweep` makes them.
//!
//! The pure-Rust half is the core's [`Loaded`] (a scenario parsed, validated and built
//! once, with its name and source), a few helpers on it and the TOML <-> Python value
//! conversions; the Python classes wrap them.

use std::path::{Path, PathBuf};

use cdock_core::scenario::paths::{check_path, lookup};
use cdock_core::scenario::{ErrorKind, Loaded, ScenarioError, Sweep};
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyPermissionError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use crate::args::int_arg;
use crate::convert::{cast, type_name};
use crate::errors::{BindError, BindResult};

/// Loads TOML text (parsed, validated and built once); errors as the CLI reports them for
/// `source`, with the line and column.
pub fn load_text(text: &str, default_name: &str, source: &str) -> BindResult<Loaded> {
    Loaded::from_text(text, source, default_name).map_err(BindError::invalid_scenario(source))
}

/// A copy with parameters set by path (`None` removes a key: its default applies), built
/// once; its source gets ` with overrides` appended (once).
pub fn with_overrides(
    data: &Loaded,
    overrides: &[(String, Option<toml::Value>)],
) -> BindResult<Loaded> {
    let source = if data.label.ends_with(OVERRIDDEN) {
        data.label.clone()
    } else {
        format!("{}{OVERRIDDEN}", data.label)
    };
    let mut out = data
        .with_overrides(overrides.iter().map(|(p, v)| (p.as_str(), v.clone())))
        .map_err(BindError::invalid_scenario(&source))?;
    out.label = source;
    Ok(out)
}

/// The spec as a TOML table (defaults included; an error is not expected).
fn to_table(data: &Loaded) -> BindResult<toml::Table> {
    (data.scenario.to_table()).map_err(BindError::invalid_scenario(&data.label))
}

/// The canonical TOML text (every key, defaults included; an error is not expected).
fn to_toml_text(data: &Loaded) -> BindResult<String> {
    (data.scenario.to_toml_string()).map_err(BindError::invalid_scenario(&data.label))
}

/// What `with_overrides` appends to the source.
const OVERRIDDEN: &str = " with overrides";

/// A scenario error about `path` (no location).
fn wrong(path: &str, message: String) -> ScenarioError {
    ScenarioError::new(ErrorKind::WrongType, path, message)
}

/// How deeply values may nest (tables in tables, lists in lists): far beyond any scenario,
/// and a guard against self-referencing lists and dicts.
const MAX_DEPTH: usize = 32;

/// A Python value as a TOML value: bool, int, float, str, list/tuple, dict, and numpy
/// scalars and arrays (through `tolist()`), `depth` deep; `path` names it in errors.
///
/// # Errors
/// [`ScenarioError`] (`WrongType`) for `None`, non-string dict keys, integers beyond 64
/// bits, values nested deeper than [`MAX_DEPTH`] and objects TOML cannot hold.
fn to_toml(obj: &Bound<'_, PyAny>, path: &str, depth: usize) -> Result<toml::Value, ScenarioError> {
    if depth > MAX_DEPTH {
        return Err(wrong(
            path,
            format!("values nested more than {MAX_DEPTH} deep (a list or dict containing itself?)"),
        ));
    }
    if obj.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(obj.is_truthy().unwrap_or(false)));
    }
    if obj.is_instance_of::<PyInt>() {
        return obj.extract::<i64>().map(toml::Value::Integer).map_err(|_| {
            wrong(
                path,
                format!("integer {obj} does not fit in 64 bits (TOML integers are i64)"),
            )
        });
    }
    if let Ok(f) = obj.cast::<PyFloat>() {
        return Ok(toml::Value::Float(f.value()));
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(toml::Value::String(s.to_string()));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        return dict_to_table(d, path, depth + 1).map(toml::Value::Table);
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let mut out = Vec::new();
        for (i, item) in obj
            .try_iter()
            .map_err(|e| wrong(path, e.to_string()))?
            .enumerate()
        {
            let item = item.map_err(|e| wrong(path, e.to_string()))?;
            out.push(to_toml(&item, &format!("{path}[{i}]"), depth + 1)?);
        }
        return Ok(toml::Value::Array(out));
    }
    if obj.is_none() {
        return Err(wrong(
            path,
            "None is not a value (leave the key out for its default)".to_owned(),
        ));
    }
    // numpy scalars and arrays: their Python equivalents.
    if obj.hasattr("dtype").unwrap_or(false) && obj.hasattr("tolist").unwrap_or(false) {
        let plain = obj
            .call_method0("tolist")
            .map_err(|e| wrong(path, e.to_string()))?;
        if !plain.hasattr("dtype").unwrap_or(false) {
            return to_toml(&plain, path, depth + 1);
        }
    }
    Err(wrong(
        path,
        format!(
            "a {} is not a scenario value (expected a number, string, boolean, list or dict)",
            type_name(obj)
        ),
    ))
}

/// A Python dict as a TOML table (keys must be strings), as [`to_toml`].
fn dict_to_table(
    d: &Bound<'_, PyDict>,
    path: &str,
    depth: usize,
) -> Result<toml::Table, ScenarioError> {
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        let Ok(key) = k.cast::<PyString>() else {
            return Err(wrong(
                path,
                format!("keys must be strings, got {} {k}", type_name(&k)),
            ));
        };
        let key = key.to_string();
        let value = to_toml(&v, &cdock_core::param::join(path, &key), depth)?;
        t.insert(key, value);
    }
    Ok(t)
}

/// A TOML value as a plain Python object.
pub fn from_toml<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::String(s) => s.into_pyobject(py)?.into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(f) => f.into_pyobject(py)?.into_any(),
        toml::Value::Boolean(b) => b.into_pyobject(py)?.to_owned().into_any(),
        toml::Value::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
        toml::Value::Array(a) => {
            let l = PyList::empty(py);
            for x in a {
                l.append(from_toml(py, x)?)?;
            }
            l.into_any()
        }
        toml::Value::Table(t) => table_to_dict(py, t)?.into_any(),
    })
}

/// A TOML table as a Python dict.
fn table_to_dict<'py>(py: Python<'py>, t: &toml::Table) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in t {
        d.set_item(k, from_toml(py, v)?)?;
    }
    Ok(d)
}

/// Reads a file's text; I/O errors are Python's own (`FileNotFoundError`, ...) naming the
/// path, text that is not UTF-8 a `ScenarioError`.
fn read_text(path: &Path) -> PyResult<String> {
    let shown = path.display().to_string();
    std::fs::read(path)
        .map_err(|e| {
            let m = format!("{shown}: cannot read file: {e}");
            match e.kind() {
                std::io::ErrorKind::NotFound => PyFileNotFoundError::new_err(m),
                std::io::ErrorKind::PermissionDenied => PyPermissionError::new_err(m),
                _ => PyOSError::new_err(m),
            }
        })
        .and_then(|bytes| {
            String::from_utf8(bytes).map_err(|e| {
                BindError::Scenario {
                    label: shown.clone(),
                    error: ScenarioError::new(
                        ErrorKind::Syntax,
                        "",
                        format!("not UTF-8 text ({e})"),
                    ),
                }
                .into()
            })
        })
}

fn stem(path: &Path, default: &str) -> String {
    path.file_stem()
        .map_or_else(|| default.to_owned(), |s| s.to_string_lossy().into_owned())
}

#[doc = py_doc!("Scenario")]
#[pyclass(frozen, eq, module = "cdock._cdock", name = "Scenario")]
#[derive(Debug, Clone)]
pub struct PyScenario {
    pub data: Loaded,
    #[doc = py_doc!("Scenario.name")]
    #[pyo3(get)]
    name: String,
    #[doc = py_doc!("Scenario.source")]
    #[pyo3(get)]
    source: String,
    #[doc = py_doc!("Scenario.controller")]
    #[pyo3(get)]
    controller: &'static str,
    #[doc = py_doc!("Scenario.guarantee_time_s")]
    #[pyo3(get)]
    guarantee_time_s: Option<f64>,
    #[doc = py_doc!("Scenario.duration_s")]
    #[pyo3(get)]
    duration_s: f64,
    #[doc = py_doc!("Scenario.warnings")]
    #[pyo3(get)]
    warnings: Vec<String>,
}

/// Equal content and name (the source is provenance, not content).
impl PartialEq for PyScenario {
    fn eq(&self, other: &Self) -> bool {
        self.data.scenario == other.data.scenario && self.data.name() == other.data.name()
    }
}

impl From<Loaded> for PyScenario {
    fn from(data: Loaded) -> Self {
        let built = &data.built;
        Self {
            name: data.name().to_owned(),
            source: data.label.clone(),
            controller: built.controller_kind(),
            guarantee_time_s: built.guarantee_time_s(),
            duration_s: built.config.duration_s,
            warnings: built.warnings.iter().map(ToString::to_string).collect(),
            data,
        }
    }
}

impl PyScenario {
    fn file(path: &Path) -> PyResult<Self> {
        let text = read_text(path)?;
        Ok(load_text(&text, &stem(path, "scenario"), &path.display().to_string())?.into())
    }
}

#[pymethods]
impl PyScenario {
    #[new]
    fn py_new(path: PathBuf) -> PyResult<Self> {
        Self::file(&path)
    }

    #[doc = py_doc!("Scenario.from_file")]
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        Self::file(&path)
    }

    #[doc = py_doc!("Scenario.from_toml")]
    #[staticmethod]
    #[pyo3(signature = (text, *, source = "<string>"))]
    fn from_toml(text: &str, source: &str) -> PyResult<Self> {
        Ok(load_text(text, "scenario", source)?.into())
    }

    #[doc = py_doc!("Scenario.from_dict")]
    #[staticmethod]
    #[pyo3(signature = (d, *, source = "<dict>"))]
    fn from_dict(d: &Bound<'_, PyAny>, source: &str) -> PyResult<Self> {
        let d = cast::<PyDict>("d", "dict", d)?;
        let invalid = BindError::invalid_scenario(source);
        let table = dict_to_table(d, "", 0).map_err(&invalid)?;
        Ok(Loaded::from_table(table, source, "scenario")
            .map_err(invalid)?
            .into())
    }

    #[doc = py_doc!("Scenario.with_overrides")]
    fn with_overrides(&self, overrides: &Bound<'_, PyAny>) -> PyResult<Self> {
        let d = cast::<PyDict>("overrides", "dict of path -> value", overrides)?;
        let label = format!(
            "{}{OVERRIDDEN}",
            self.data.label.trim_end_matches(OVERRIDDEN)
        );
        let mut list = Vec::new();
        for (k, v) in d.iter() {
            let path: String = k.extract().map_err(|_| {
                PyTypeError::new_err(format!(
                    "override paths must be strings, got {}",
                    type_name(&k)
                ))
            })?;
            let value = if v.is_none() {
                None
            } else {
                Some(to_toml(&v, &path, 0).map_err(BindError::invalid_scenario(&label))?)
            };
            list.push((path, value));
        }
        Ok(with_overrides(&self.data, &list)?.into())
    }

    #[doc = py_doc!("Scenario.get")]
    fn get<'py>(&self, py: Python<'py>, path: &str) -> PyResult<Bound<'py, PyAny>> {
        let table = to_table(&self.data)?;
        check_path(path, &table).map_err(BindError::invalid_scenario(&self.data.label))?;
        match lookup(&table, path) {
            Some(v) => from_toml(py, v),
            None => Ok(py.None().into_bound(py)),
        }
    }

    #[doc = py_doc!("Scenario.to_toml")]
    fn to_toml(&self) -> PyResult<String> {
        Ok(to_toml_text(&self.data)?)
    }

    #[doc = py_doc!("Scenario.to_dict")]
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let table = to_table(&self.data)?;
        table_to_dict(py, &table)
    }

    #[doc = py_doc!("Scenario.preflight")]
    #[getter]
    fn preflight<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.data
            .built
            .authority
            .map(|a| {
                let d = PyDict::new(py);
                d.set_item("initial_demand_mps2", a.initial_demand_mps2)?;
                d.set_item("authority_mps2", a.authority_mps2)?;
                d.set_item("exceeded", a.exceeded)?;
                Ok(d)
            })
            .transpose()
    }

    #[doc = py_doc!("Scenario.__reduce__")]
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (String, String, String))> {
        let me = slf.get();
        let restore = slf.get_type().getattr("_restore")?;
        Ok((
            restore,
            (
                to_toml_text(&me.data)?,
                me.data.default_name.clone(),
                me.data.label.clone(),
            ),
        ))
    }

    #[doc = py_doc!("Scenario._restore")]
    #[staticmethod]
    fn _restore(text: &str, default_name: &str, source: &str) -> PyResult<Self> {
        Ok(load_text(text, default_name, source)?.into())
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario(name={:?}, source={:?}, controller={:?})",
            self.data.name(),
            self.data.label,
            self.data.built.controller_kind()
        )
    }
}

#[doc = py_doc!("SweepPlan")]
#[pyclass(frozen, module = "cdock._cdock", name = "SweepPlan")]
pub struct PySweepPlan {
    pub(crate) sweep: Sweep,
    /// How messages name the sweep file.
    pub(crate) source: String,
    #[doc = py_doc!("SweepPlan.name")]
    #[pyo3(get)]
    name: String,
    #[doc = py_doc!("SweepPlan.seed")]
    #[pyo3(get)]
    seed: u64,
    #[doc = py_doc!("SweepPlan.samples")]
    #[pyo3(get)]
    samples: u32,
    #[doc = py_doc!("SweepPlan.base")]
    #[pyo3(get)]
    base: String,
    #[doc = py_doc!("SweepPlan.parameter_columns")]
    #[pyo3(get)]
    parameter_columns: Vec<String>,
}

impl PySweepPlan {
    fn parse(text: &str, source: &str, stem: &str, dir: &Path) -> PyResult<Self> {
        let sweep = Sweep::parse(text, source, stem, |base| {
            let p = dir.join(base);
            let shown = p.display().to_string();
            let t = std::fs::read_to_string(&p)
                .map_err(|e| format!("{shown}: error: cannot read file: {e}"))?;
            Ok((t, shown))
        })
        .map_err(|error| BindError::Sweep {
            label: source.to_owned(),
            error,
        })?;
        Ok(Self {
            name: sweep.name.clone(),
            seed: sweep.seed,
            samples: sweep.samples,
            base: sweep.base_label.clone(),
            parameter_columns: sweep.parameter_columns(),
            sweep,
            source: source.to_owned(),
        })
    }

    /// Reads the sweep file at `path` (its `sweep.base` relative to it).
    pub fn file(path: &Path) -> PyResult<Self> {
        let text = read_text(path)?;
        let dir = path.parent().unwrap_or(Path::new("."));
        Self::parse(
            &text,
            &path.display().to_string(),
            &stem(path, "sweep"),
            dir,
        )
    }

    fn case_data(&self, index: usize) -> BindResult<Loaded> {
        let case = self.sweep.case(index);
        let source = format!("{} case {index}", self.source);
        self.sweep
            .case_loaded(&case, &source)
            .map_err(|error| BindError::Case {
                index,
                error: Box::new(BindError::Scenario {
                    label: source.clone(),
                    error,
                }),
            })
    }

    fn checked(&self, index: i64) -> PyResult<usize> {
        let n = self.sweep.case_count().unwrap_or(0);
        let i = if index < 0 {
            index.saturating_add(i64::try_from(n).unwrap_or(i64::MAX))
        } else {
            index
        };
        usize::try_from(i).ok().filter(|i| *i < n).ok_or_else(|| {
            pyo3::exceptions::PyIndexError::new_err(format!(
                "case {index} out of range ({n} cases)"
            ))
        })
    }
}

#[pymethods]
impl PySweepPlan {
    #[new]
    fn py_new(path: PathBuf) -> PyResult<Self> {
        Self::file(&path)
    }

    #[doc = py_doc!("SweepPlan.from_file")]
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        Self::file(&path)
    }

    #[doc = py_doc!("SweepPlan.from_toml")]
    #[staticmethod]
    #[pyo3(signature = (text, *, base_dir = None, source = "<string>"))]
    fn from_toml(text: &str, base_dir: Option<PathBuf>, source: &str) -> PyResult<Self> {
        let dir = base_dir.unwrap_or_else(|| PathBuf::from("."));
        Self::parse(text, source, "sweep", &dir)
    }

    fn __len__(&self) -> usize {
        self.sweep.case_count().unwrap_or(0)
    }

    #[doc = py_doc!("SweepPlan.case")]
    fn case(&self, index: &Bound<'_, PyAny>) -> PyResult<PyScenario> {
        let i = self.checked(int_arg("index", index)?)?;
        Ok(self.case_data(i)?.into())
    }

    #[doc = py_doc!("SweepPlan.cases")]
    fn cases(&self) -> PyResult<Vec<PyScenario>> {
        (0..self.__len__())
            .map(|i| Ok(self.case_data(i)?.into()))
            .collect()
    }

    #[doc = py_doc!("SweepPlan.case_values")]
    fn case_values<'py>(
        &self,
        py: Python<'py>,
        index: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let i = self.checked(int_arg("index", index)?)?;
        let case = self.sweep.case(i);
        let d = PyDict::new(py);
        for (col, v) in self
            .sweep
            .parameter_columns()
            .iter()
            .zip(self.sweep.case_cells(&case))
        {
            d.set_item(col, from_toml(py, &v)?)?;
        }
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "SweepPlan(name={:?}, cases={}, base={:?})",
            self.sweep.name,
            self.__len__(),
            self.sweep.base_label
        )
    }
}
