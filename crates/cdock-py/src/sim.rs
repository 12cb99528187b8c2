//! Closed-loop runs (`cdock_core::sim`): the built-in demo now, `cdock.run` in phase 2.
//!
//! A run becomes a [`PySimResult`]: `series`, a dict of numpy arrays with one row per
//! recorded control instant, and `summary`, a dict of plain Python values.

use cdock_core::sim::{Guarantee, Outcome, Record, SimResult, Summary};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::to_numpy;
use crate::errors::{BindError, BindResult};

/// Columns of `series`: name, per-row width (0 for a scalar column), unit/frame.
pub const SERIES_COLUMNS: [(&str, usize, &str); 13] = [
    ("t_s", 0, "s since the start"),
    ("target_mee", 6, "p [m], f, g, h, k, L [rad]"),
    ("chaser_mee", 6, "p [m], f, g, h, k, L [rad]"),
    ("rho_m", 3, "m, target LVLH"),
    ("rho_dot_mps", 3, "m/s, target LVLH (rotating frame)"),
    ("dock_error_m", 0, "m, distance to the docking point"),
    ("xi", 6, "controller tracking error"),
    ("sigma", 3, "1/s, target LVLH"),
    ("u_rtn_mps2", 3, "m/s^2, chaser RTN (commanded)"),
    ("demand_rtn_mps2", 3, "m/s^2, chaser RTN (unsaturated)"),
    ("saturated", 0, "bool"),
    ("mass_kg", 0, "kg"),
    ("stage", 0, "separations so far (int64)"),
];

/// Python name of an outcome.
#[must_use]
pub fn outcome_name(o: Outcome) -> &'static str {
    o.name()
}

/// Python name of a guarantee verdict.
#[must_use]
pub fn guarantee_name(g: Guarantee) -> &'static str {
    g.name()
}

/// The demo run (MODEL.md section 12) with the PTSMC, limited to one boosted thruster's
/// authority per axis or ideal; `record_every` overrides the decimation.
///
/// # Errors
/// `ScenarioError` for `record_every < 1`; the run's own errors.
pub fn run_demo(limited: bool, record_every: Option<i64>) -> BindResult<SimResult> {
    let d = cdock_core::demo::demo()?;
    let mut config = d.config;
    if let Some(n) = record_every {
        config.record_every = u32::try_from(n).map_err(|_| {
            BindError::from(cdock_core::sim::SimError::BadSetting {
                name: "record_every",
                value: n as f64,
                unit: "control steps",
                range: ">= 1",
            })
        })?;
    }
    let mut controller = d.controller(limited)?;
    Ok(cdock_core::sim::simulate(&config, &mut controller)?)
}

fn column<'py, const K: usize>(
    py: Python<'py>,
    records: &[Record],
    f: impl Fn(&Record) -> [f64; K],
) -> BindResult<Bound<'py, PyAny>> {
    let flat: Vec<f64> = records.iter().flat_map(f).collect();
    to_numpy(py, &[records.len(), K], flat)
}

fn scalar_column<'py, T: numpy::Element>(
    py: Python<'py>,
    records: &[Record],
    f: impl Fn(&Record) -> T,
) -> BindResult<Bound<'py, PyAny>> {
    to_numpy(py, &[records.len()], records.iter().map(f).collect())
}

/// The time series as a dict of arrays (columns of [`SERIES_COLUMNS`]).
///
/// # Errors
/// Only a failure to build a numpy array or dict.
pub fn series_dict<'py>(py: Python<'py>, records: &[Record]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("t_s", scalar_column(py, records, |r| r.t_s)?)?;
    d.set_item("target_mee", column(py, records, |r| r.target_mee)?)?;
    d.set_item("chaser_mee", column(py, records, |r| r.chaser_mee)?)?;
    d.set_item("rho_m", column(py, records, |r| r.rho_m)?)?;
    d.set_item("rho_dot_mps", column(py, records, |r| r.rho_dot_mps)?)?;
    d.set_item(
        "dock_error_m",
        scalar_column(py, records, |r| r.dock_error_m)?,
    )?;
    d.set_item("xi", column(py, records, |r| r.xi)?)?;
    d.set_item("sigma", column(py, records, |r| r.sigma)?)?;
    d.set_item("u_rtn_mps2", column(py, records, |r| r.u_rtn_mps2)?)?;
    d.set_item(
        "demand_rtn_mps2",
        column(py, records, |r| r.demand_rtn_mps2)?,
    )?;
    d.set_item("saturated", scalar_column(py, records, |r| r.saturated)?)?;
    d.set_item("mass_kg", scalar_column(py, records, |r| r.mass_kg)?)?;
    d.set_item("stage", scalar_column(py, records, |r| i64::from(r.stage))?)?;
    Ok(d)
}

/// The summary as a dict of plain Python values.
///
/// # Errors
/// Only a failure to build a dict or list.
pub fn summary_dict<'py>(py: Python<'py>, s: &Summary) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("outcome", outcome_name(s.outcome))?;
    d.set_item("end_time_s", s.end_time_s)?;
    d.set_item("final_position_error_m", s.final_position_error_m)?;
    d.set_item("final_velocity_error_mps", s.final_velocity_error_mps)?;
    d.set_item("min_distance_m", s.min_distance_m)?;
    d.set_item("delta_v_mps", s.delta_v_mps)?;
    d.set_item("control_steps", s.control_steps)?;
    d.set_item("saturated_steps", s.saturated_steps)?;
    d.set_item("saturated_fraction", s.saturated_fraction)?;
    d.set_item("peak_demand_mps2", s.peak_demand_mps2)?;
    d.set_item("guarantee_time_s", s.guarantee_time_s)?;
    d.set_item("guarantee", guarantee_name(s.guarantee))?;
    let seps = PyList::empty(py);
    for sep in &s.separations {
        let e = PyDict::new(py);
        e.set_item("n", sep.n)?;
        e.set_item("t_s", sep.t_s)?;
        e.set_item("mass_after_kg", sep.mass_after_kg)?;
        e.set_item("dv_rtn_mps", sep.dv_rtn_mps.to_vec())?;
        seps.append(e)?;
    }
    d.set_item("separations", seps)?;
    d.set_item("final_mass_kg", s.final_mass_kg)?;
    Ok(d)
}

/// The result of a closed-loop run.
///
/// Attributes
/// ----------
/// series : dict[str, numpy.ndarray]
///     One row per recorded control instant (N rows; the first and last instants are
///     always recorded), SI units:
///     ``t_s`` (N,) s; ``target_mee``, ``chaser_mee`` (N, 6) ``p [m], f, g, h, k,
///     L [rad]``; ``rho_m`` (N, 3) m and ``rho_dot_mps`` (N, 3) m/s, chaser relative to
///     the target in target LVLH (rate in the rotating frame); ``dock_error_m`` (N,) m,
///     distance to the docking point; ``xi`` (N, 6) tracking error (PTSMC: scaled LVLH
///     position error and its rate, 1/s); ``sigma`` (N, 3) 1/s; ``u_rtn_mps2`` (N, 3)
///     commanded and ``demand_rtn_mps2`` (N, 3) unsaturated acceleration, m/s^2, chaser
///     RTN; ``saturated`` (N,) bool; ``mass_kg`` (N,) kg; ``stage`` (N,) int64,
///     separations so far.
/// summary : dict[str, object]
///     ``outcome`` ("docked", "collision", "soft_contact", "timeout"), ``end_time_s``,
///     ``final_position_error_m``, ``final_velocity_error_mps``, ``min_distance_m``,
///     ``delta_v_mps``, ``control_steps``, ``saturated_steps``, ``saturated_fraction``,
///     ``peak_demand_mps2``, ``guarantee_time_s`` (float or None), ``guarantee``
///     ("held", "missed", "void_saturated", "not_applicable"), ``separations`` (list of
///     dicts ``n, t_s, mass_after_kg, dv_rtn_mps``), ``final_mass_kg``.
#[pyclass(frozen, module = "cdock._cdock", name = "SimResult")]
pub struct PySimResult {
    /// The time series, a dict of numpy arrays.
    #[pyo3(get)]
    series: Py<PyDict>,
    /// The summary, a dict of plain Python values.
    #[pyo3(get)]
    summary: Py<PyDict>,
}

impl PySimResult {
    /// Converts a core result.
    ///
    /// # Errors
    /// Only a failure to build the arrays or dicts.
    pub fn from_core(py: Python<'_>, r: &SimResult) -> PyResult<Self> {
        Ok(Self {
            series: series_dict(py, &r.records)?.unbind(),
            summary: summary_dict(py, &r.summary)?.unbind(),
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

    /// Pickle support (e.g. to return results from Dask workers).
    fn __getnewargs__(&self, py: Python<'_>) -> (Py<PyDict>, Py<PyDict>) {
        (self.series.clone_ref(py), self.summary.clone_ref(py))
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

/// Python wrappers (registered by `lib.rs`).
pub mod py {
    use super::*;

    /// Runs the built-in demo docking (MODEL.md section 12) with the GIL released.
    ///
    /// GEO (``a = 42164 km``, ``e = 0``, ``i = 0.05 deg``), chaser 50 m behind the target
    /// on V-bar at rest, docking point 2.5 m behind the target, 1 m spheres, chaser 150 kg
    /// with three 10 kg separations every 2.5 h, control period 1 s, J2 on both craft,
    /// PTSMC ``T1 = T2 = 10 h``. It docks at about 8.8 h (93 ms of compute in a release
    /// build). A preview of phase 2's ``cdock.run``.
    ///
    /// Parameters
    /// ----------
    /// limited : bool, optional
    ///     Clip the command to one boosted thruster's authority per axis (default True);
    ///     False: ideal actuators.
    /// record_every : int, optional
    ///     Record every this many control steps (>= 1; the demo's default is 60).
    ///
    /// Returns
    /// -------
    /// SimResult
    ///     ``series`` (dict of arrays, N rows) and ``summary`` (dict of plain values).
    ///
    /// Raises
    /// ------
    /// ScenarioError
    ///     ``record_every < 1``.
    /// SimulationError
    ///     The integrator could not proceed.
    #[pyfunction]
    #[pyo3(signature = (*, limited = true, record_every = None))]
    pub fn run_demo(
        py: Python<'_>,
        limited: bool,
        record_every: Option<i64>,
    ) -> PyResult<PySimResult> {
        let result = py.detach(|| super::run_demo(limited, record_every))?;
        PySimResult::from_core(py, &result)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_snake_case() {
        assert_eq!(outcome_name(Outcome::SoftContact), "soft_contact");
        assert_eq!(guarantee_name(Guarantee::VoidSaturated), "void_saturated");
    }

    #[test]
    fn record_every_zero_is_a_scenario_error() {
        let e = run_demo(true, Some(0)).err();
        assert!(e.is_some_and(|e| e.class() == crate::errors::ErrorClass::Scenario));
        let e = run_demo(true, Some(-3)).err();
        assert!(e.is_some_and(|e| e.to_string().contains("record_every")));
    }
}
