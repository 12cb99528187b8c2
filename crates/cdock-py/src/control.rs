//! Controllers (`cdock_core::control`): the PTSMC and the Lyapunov law with a `step` a
//! user can call from their own simulator, and its result `ControlOutput`.
//!
//! The PTSMC is built from its settings table, [`PtsmcSettings`] (the scenario's
//! `[controller.ptsmc]`): the defaults between the GENERATED markers come from the settings
//! declarations (`PtsmcSettings`, `GeometrySpec`, `OrbitSpec`; `cargo test -p cdock-cli
//! --test generated` fails when they are stale and rewrites them with `CDOCK_BLESS=1`), the
//! struct literal does not compile without a new field, and `params` lists the fields.

use cdock_core::control::ptsmc::PtsmcSettings;
use cdock_core::control::{
    ActuatorLimit, Approach, ControlInput, ControlOutput, Controller, DockingGeometry, Lyapunov,
    LyapunovParams, Ptsmc, Reference,
};
use cdock_core::orbit::Mee;
use cdock_core::param::Settings;
use nalgebra::{Vector3, Vector6};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::args::{finite, float_arg, number};
use crate::convert::{number_or_vector, vector};
use crate::errors::{BindError, BindResult};
use crate::orbit::cartesian;
use crate::results::{Store, result_class};
use crate::scenario::from_toml;

result_class! {
    class PyControlOutput = "ControlOutput", from ControlOutput {
        accel_rtn_mps2: Py<PyAny> as "_F64" = |o| o.accel_rtn_mps2,
        demand_rtn_mps2: Py<PyAny> as "_F64" = |o| o.demand_rtn_mps2,
        saturated: bool as "bool" = |o| o.saturated,
        xi: Py<PyAny> as "_F64" = |o| o.xi,
        sigma: Py<PyAny> as "_F64" = |o| o.sigma,
        equivalent_rtn_mps2: Py<PyAny> as "_F64" = |o| o.equivalent_rtn_mps2,
        switching_rtn_mps2: Py<PyAny> as "_F64" = |o| o.switching_rtn_mps2,
        reaching_rtn_mps2: Py<PyAny> as "_F64" = |o| o.reaching_rtn_mps2,
    }
    as_dict -> "dict[str, Any]";
    repr = |s: &Self, py: Python<'_>| {
        let [x, y, z]: [f64; 3] = s.accel_rtn_mps2.extract(py)?;
        let saturated = if s.saturated { "True" } else { "False" };
        Ok(format!("ControlOutput(accel_rtn_mps2=[{x:e}, {y:e}, {z:e}], saturated={saturated})"))
    };
}

/// One control step from Python MEE rows (shape (6,)), as the classes' ``step``.
fn step<C: Controller + Clone>(
    controller: &C,
    [t_s, target_mee, chaser_mee, mass_kg]: [&Bound<'_, PyAny>; 4],
) -> PyResult<PyControlOutput> {
    let (t_s, mass_kg) = (float_arg("t_s", t_s)?, float_arg("mass_kg", mass_kg)?);
    let t = vector::<6>("target_mee", target_mee)?;
    let c = vector::<6>("chaser_mee", chaser_mee)?;
    let input = ControlInput {
        t_s: finite("t_s (s)", t_s)?,
        target: Mee::try_from(t).map_err(BindError::from)?,
        chaser: Mee::try_from(c).map_err(BindError::from)?,
        mass_kg,
    };
    // `step` takes `&mut self` for stateful laws; these two are stateless, so a copy keeps
    // the Python objects immutable (and shareable between threads).
    let out = controller.clone().step(&input).map_err(BindError::from)?;
    PyControlOutput::new(target_mee.py(), &out)
}

/// The reference and the actuator limit from the keywords both controller classes share
/// (checked in that order): the radii and margin (m), the docking axis (target LVLH), the
/// glide's start (m, target LVLH) and duration (s), the per-axis authority (N, chaser RTN).
fn reference_and_limit(
    [radius_target_m, radius_chaser_m, margin_m]: [f64; 3],
    docking_axis_lvlh: Option<&Bound<'_, PyAny>>,
    (glide_start_lvlh_m, glide_duration_s): (Option<&Bound<'_, PyAny>>, Option<f64>),
    force_max_n: Option<&Bound<'_, PyAny>>,
) -> BindResult<(Reference, Option<ActuatorLimit>)> {
    let axis = match docking_axis_lvlh {
        Some(a) => vector::<3>("docking_axis_lvlh", a)?,
        None => [0.0, -1.0, 0.0],
    };
    let approach = match (glide_start_lvlh_m, glide_duration_s) {
        (None, None) => None,
        (Some(start), Some(duration)) => {
            Some((vector::<3>("glide_start_lvlh_m", start)?, duration))
        }
        _ => {
            return Err(BindError::Control(
                "glide_start_lvlh_m and glide_duration_s must be given together".to_owned(),
            ));
        }
    };
    let geometry =
        DockingGeometry::try_new(radius_target_m, radius_chaser_m, margin_m, axis.into())?;
    let approach = match approach {
        None => Approach::Hold,
        Some((start, duration_s)) => Approach::Glide {
            start_lvlh_m: Vector3::from(start),
            duration_s,
        },
    };
    let reference = Reference::try_new(geometry, approach)?;
    let limit = match force_max_n {
        Some(f) => Some(ActuatorLimit::try_new(Vector3::from(
            number_or_vector::<3>("force_max_n", f)?,
        ))?),
        None => None,
    };
    Ok((reference, limit))
}

/// A vector output as a numpy array (refused when not finite).
fn array<const K: usize>(py: Python<'_>, v: nalgebra::SVector<f64, K>) -> PyResult<Py<PyAny>> {
    v.store(py)
}

/// The ``params`` keys both classes share: the reference's and ``force_max_n``.
fn reference_params(
    d: &Bound<'_, PyDict>,
    reference: &Reference,
    limit: Option<&ActuatorLimit>,
) -> PyResult<()> {
    let py = d.py();
    let g = reference.geometry();
    d.set_item("radius_target_m", g.radius_target_m())?;
    d.set_item("radius_chaser_m", g.radius_chaser_m())?;
    d.set_item("margin_m", g.margin_m())?;
    d.set_item("docking_axis_lvlh", array(py, g.axis_lvlh())?)?;
    let (start, duration) = match reference.approach() {
        Approach::Hold => (None, None),
        Approach::Glide {
            start_lvlh_m,
            duration_s,
        } => (Some(array(py, *start_lvlh_m)?), Some(*duration_s)),
    };
    d.set_item("glide_start_lvlh_m", start)?;
    d.set_item("glide_duration_s", duration)?;
    d.set_item("force_max_n", force_max(py, limit)?)
}

/// The ``force_max_n`` property: the limit's per-axis authority, shape (3,), or ``None``.
fn force_max(py: Python<'_>, limit: Option<&ActuatorLimit>) -> PyResult<Option<Py<PyAny>>> {
    limit.map(|l| array(py, l.force_max_n())).transpose()
}

#[doc = py_doc!("Ptsmc")]
#[pyclass(frozen, module = "cdock._cdock", name = "Ptsmc")]
pub struct PyPtsmc {
    inner: Ptsmc,
}

#[pymethods]
impl PyPtsmc {
    #[new]
    #[pyo3(signature = (
        t1_s, t2_s, length_scale_m, *,
        // BEGIN GENERATED: controller.ptsmc
        m1 = 1.0,
        q1 = 0.45,
        m2 = 1.0,
        q2 = 0.8,
        time_scale_s = None,
        gamma_mps2 = 1e-8,
        boundary_layer = 0.01,
        phi_radius = 1e-4,
        // END GENERATED: controller.ptsmc
        // BEGIN GENERATED: orbit
        mu = 3.986004418e14,
        // END GENERATED: orbit
        // BEGIN GENERATED: geometry
        radius_target_m = 1.0,
        radius_chaser_m = 1.0,
        margin_m = 0.5,
        // END GENERATED: geometry
        docking_axis_lvlh = None,
        glide_start_lvlh_m = None, glide_duration_s = None, force_max_n = None
    ))]
    fn new(
        #[pyo3(from_py_with = number)] t1_s: f64,
        #[pyo3(from_py_with = number)] t2_s: f64,
        #[pyo3(from_py_with = number)] length_scale_m: f64,
        #[pyo3(from_py_with = number)] m1: f64,
        #[pyo3(from_py_with = number)] q1: f64,
        #[pyo3(from_py_with = number)] m2: f64,
        #[pyo3(from_py_with = number)] q2: f64,
        #[pyo3(from_py_with = number)] time_scale_s: Option<f64>,
        #[pyo3(from_py_with = number)] gamma_mps2: f64,
        #[pyo3(from_py_with = number)] boundary_layer: f64,
        #[pyo3(from_py_with = number)] phi_radius: f64,
        #[pyo3(from_py_with = number)] mu: f64,
        #[pyo3(from_py_with = number)] radius_target_m: f64,
        #[pyo3(from_py_with = number)] radius_chaser_m: f64,
        #[pyo3(from_py_with = number)] margin_m: f64,
        docking_axis_lvlh: Option<&Bound<'_, PyAny>>,
        glide_start_lvlh_m: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = number)] glide_duration_s: Option<f64>,
        force_max_n: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let settings = PtsmcSettings {
            t1_s,
            t2_s,
            m1,
            q1,
            m2,
            q2,
            length_scale_m: Some(length_scale_m),
            time_scale_s,
            gamma_mps2,
            boundary_layer,
            phi_radius,
            mu_m3_s2: Some(mu),
        };
        let geometry = [radius_target_m, radius_chaser_m, margin_m];
        let glide = (glide_start_lvlh_m, glide_duration_s);
        let (reference, limit) =
            reference_and_limit(geometry, docking_axis_lvlh, glide, force_max_n)?;
        let params = settings.params(length_scale_m, mu);
        let inner = Ptsmc::try_new(params, reference, limit).map_err(BindError::from)?;
        Ok(Self { inner })
    }

    #[doc = py_doc!("Ptsmc.demo")]
    #[staticmethod]
    #[pyo3(signature = (limited = true))]
    fn demo(limited: bool) -> PyResult<Self> {
        let d = cdock_core::demo::demo().map_err(BindError::from)?;
        let inner = d.controller(limited).map_err(BindError::from)?;
        Ok(Self { inner })
    }

    #[doc = py_doc!("Ptsmc.step")]
    fn step(
        &self,
        t_s: &Bound<'_, PyAny>,
        target_mee: &Bound<'_, PyAny>,
        chaser_mee: &Bound<'_, PyAny>,
        mass_kg: &Bound<'_, PyAny>,
    ) -> PyResult<PyControlOutput> {
        step(&self.inner, [t_s, target_mee, chaser_mee, mass_kg])
    }

    #[doc = py_doc!("Ptsmc.step_cartesian")]
    fn step_cartesian(
        &self,
        t_s: &Bound<'_, PyAny>,
        target_rv: &Bound<'_, PyAny>,
        chaser_rv: &Bound<'_, PyAny>,
        mass_kg: &Bound<'_, PyAny>,
    ) -> PyResult<PyControlOutput> {
        let (t_s, mass_kg) = (float_arg("t_s", t_s)?, float_arg("mass_kg", mass_kg)?);
        let t = cartesian(&vector::<6>("target_rv", target_rv)?)?;
        let c = cartesian(&vector::<6>("chaser_rv", chaser_rv)?)?;
        let t_s = finite("t_s (s)", t_s)?;
        let out = self
            .inner
            .step_cartesian(t_s, &t, &c, mass_kg)
            .map_err(BindError::from)?;
        PyControlOutput::new(target_rv.py(), &out)
    }

    #[doc = py_doc!("Ptsmc.initial_demand_mps2")]
    #[pyo3(signature = (norm_xi0 = 1.0))]
    fn initial_demand_mps2(&self, #[pyo3(from_py_with = number)] norm_xi0: f64) -> PyResult<f64> {
        let x = finite("norm_xi0", norm_xi0)?;
        Ok(self.inner.initial_demand_mps2(x).map_err(BindError::from)?)
    }

    #[doc = py_doc!("Ptsmc.guarantee_time_s")]
    #[getter]
    fn guarantee_time_s(&self) -> f64 {
        self.inner.guarantee_time_s().unwrap_or(f64::NAN)
    }

    #[doc = py_doc!("Ptsmc.docking_point_lvlh_m")]
    #[getter]
    fn docking_point_lvlh_m(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        array(py, self.inner.reference().geometry().docking_point_m())
    }

    #[doc = py_doc!("Ptsmc.force_max_n")]
    #[getter]
    fn force_max_n(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        force_max(py, self.inner.limit())
    }

    #[doc = py_doc!("Ptsmc.params")]
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        // The settings table's keys in the constructor's order (the positional three
        // first), with the law's values; the settings' `mu_m3_s2` is the keyword `mu`.
        let values = toml::Table::try_from(self.inner.params())
            .map_err(|e| BindError::Other(format!("params: {e}")))?;
        let positional = ["t1_s", "t2_s", "length_scale_m"];
        let keys = PtsmcSettings::FIELDS
            .iter()
            .map(|f| f.key)
            .filter(|k| !positional.contains(k));
        let d = PyDict::new(py);
        for key in positional.into_iter().chain(keys) {
            let value = values.get(key).map(|v| from_toml(py, v)).transpose()?;
            d.set_item(if key == "mu_m3_s2" { "mu" } else { key }, value)?;
        }
        reference_params(&d, self.inner.reference(), self.inner.limit())?;
        Ok(d)
    }

    #[doc = py_doc!("Ptsmc.__getnewargs_ex__")]
    fn __getnewargs_ex__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<((f64, f64, f64), Bound<'py, PyDict>)> {
        let d = self.params(py)?;
        let p = self.inner.params();
        for key in ["t1_s", "t2_s", "length_scale_m"] {
            d.del_item(key)?;
        }
        Ok(((p.t1_s, p.t2_s, p.length_scale_m), d))
    }

    fn __repr__(&self) -> String {
        let p = self.inner.params();
        format!(
            "Ptsmc(t1_s={}, t2_s={}, length_scale_m={}, ...)",
            p.t1_s, p.t2_s, p.length_scale_m
        )
    }
}

#[doc = py_doc!("Lyapunov")]
#[pyclass(frozen, module = "cdock._cdock", name = "Lyapunov")]
pub struct PyLyapunov {
    inner: Lyapunov,
}

#[pymethods]
impl PyLyapunov {
    #[new]
    #[pyo3(signature = (
        gain_inv_s, *,
        // BEGIN GENERATED: orbit
        mu = 3.986004418e14,
        // END GENERATED: orbit
        // BEGIN GENERATED: geometry
        radius_target_m = 1.0,
        radius_chaser_m = 1.0,
        margin_m = 0.5,
        // END GENERATED: geometry
        docking_axis_lvlh = None,
        glide_start_lvlh_m = None, glide_duration_s = None, force_max_n = None
    ))]
    fn new(
        gain_inv_s: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = number)] mu: f64,
        #[pyo3(from_py_with = number)] radius_target_m: f64,
        #[pyo3(from_py_with = number)] radius_chaser_m: f64,
        #[pyo3(from_py_with = number)] margin_m: f64,
        docking_axis_lvlh: Option<&Bound<'_, PyAny>>,
        glide_start_lvlh_m: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = number)] glide_duration_s: Option<f64>,
        force_max_n: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let params = LyapunovParams {
            gain_inv_s: Vector6::from(number_or_vector::<6>("gain_inv_s", gain_inv_s)?),
            mu_m3_s2: mu,
        };
        let geometry = [radius_target_m, radius_chaser_m, margin_m];
        let glide = (glide_start_lvlh_m, glide_duration_s);
        let (reference, limit) =
            reference_and_limit(geometry, docking_axis_lvlh, glide, force_max_n)?;
        let inner = Lyapunov::try_new(params, reference, limit).map_err(BindError::from)?;
        Ok(Self { inner })
    }

    #[doc = py_doc!("Lyapunov.step")]
    fn step(
        &self,
        t_s: &Bound<'_, PyAny>,
        target_mee: &Bound<'_, PyAny>,
        chaser_mee: &Bound<'_, PyAny>,
        mass_kg: &Bound<'_, PyAny>,
    ) -> PyResult<PyControlOutput> {
        step(&self.inner, [t_s, target_mee, chaser_mee, mass_kg])
    }

    #[doc = py_doc!("Lyapunov.docking_point_lvlh_m")]
    #[getter]
    fn docking_point_lvlh_m(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        array(py, self.inner.reference().geometry().docking_point_m())
    }

    #[doc = py_doc!("Lyapunov.params")]
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("gain_inv_s", array(py, self.inner.params().gain_inv_s)?)?;
        d.set_item("mu", self.inner.params().mu_m3_s2)?;
        reference_params(&d, self.inner.reference(), self.inner.limit())?;
        Ok(d)
    }

    #[doc = py_doc!("Lyapunov.__getnewargs_ex__")]
    fn __getnewargs_ex__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<((Py<PyAny>,), Bound<'py, PyDict>)> {
        let d = self.params(py)?;
        let gains = array(py, self.inner.params().gain_inv_s)?;
        d.del_item("gain_inv_s")?;
        Ok(((gains,), d))
    }

    #[doc = py_doc!("Lyapunov.force_max_n")]
    #[getter]
    fn force_max_n(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        force_max(py, self.inner.limit())
    }

    fn __repr__(&self) -> String {
        format!(
            "Lyapunov(gain_inv_s={:?}, ...)",
            self.inner.params().gain_inv_s.as_slice()
        )
    }
}
