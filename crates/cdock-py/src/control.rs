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
/// The result of one controller step (read-only): the command and the terms it is made
/// of, ``demand = equivalent + switching + reaching`` (m/s^2, chaser RTN), the command
/// ``accel_rtn_mps2`` being the demand after the actuator limit, and the tracking errors
/// ``xi`` (6,) and ``sigma`` (3,).
    class PyControlOutput = "ControlOutput", from ControlOutput {
        /// Commanded non-gravitational acceleration, m/s^2, chaser RTN, shape (3,) (after the
        /// actuator limit, if one is set).
        accel_rtn_mps2: Py<PyAny> as "_F64" = |o| o.accel_rtn_mps2,
        /// The unsaturated demand, m/s^2, chaser RTN, shape (3,).
        demand_rtn_mps2: Py<PyAny> as "_F64" = |o| o.demand_rtn_mps2,
        /// Whether the actuator limit clipped the demand.
        saturated: bool as "bool" = |o| o.saturated,
        /// Tracking error, shape (6,). PTSMC: ``(xi_p, xi_v)``, the scaled LVLH position error
        /// (dimensionless) and its rate (1/s). Lyapunov: the MEE error ``delta - delta_r``
        /// ``(m, 1, 1, 1, 1, rad)``.
        xi: Py<PyAny> as "_F64" = |o| o.xi,
        /// PTSMC sliding variable ``sigma``, 1/s, target LVLH, shape (3,) (zeros for the
        /// Lyapunov law).
        sigma: Py<PyAny> as "_F64" = |o| o.sigma,
        /// Equivalent control (cancels the known dynamics, follows the reference), m/s^2,
        /// chaser RTN, shape (3,).
        equivalent_rtn_mps2: Py<PyAny> as "_F64" = |o| o.equivalent_rtn_mps2,
        /// Robust switching term (PTSMC: ``-gamma z/(|z| + eps_b)``), m/s^2, chaser RTN,
        /// shape (3,).
        switching_rtn_mps2: Py<PyAny> as "_F64" = |o| o.switching_rtn_mps2,
        /// Convergence term (PTSMC: the ``Phi_2`` reaching law; Lyapunov: ``A^+ P^-1 xi``),
        /// m/s^2, chaser RTN, shape (3,).
        reaching_rtn_mps2: Py<PyAny> as "_F64" = |o| o.reaching_rtn_mps2,
    }
    /// The fields as a dict (arrays and a bool).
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
    glide_start_lvlh_m: Option<&Bound<'_, PyAny>>,
    glide_duration_s: Option<f64>,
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

/// The predefined-time sliding-mode controller (paper eq 47 made well-posed, docs/model.md
/// section 9), in target-LVLH form.
///
/// ``xi_p = (rho - rho_r)/L``, ``xi_v = (rho_dot - rho_r_dot)/L``,
/// ``sigma = xi_v + Phi_1(xi_p)/T1``, ``z = tau sigma``; the command makes ``z`` reach 0
/// within ``T2`` and then ``xi_p`` within ``T1`` (absent saturation, for a matched
/// disturbance below ``gamma``).
///
/// Parameters
/// ----------
/// t1_s, t2_s : float
///     Predefined times ``T1`` (sliding phase) and ``T2`` (reaching phase), s (> 0).
/// length_scale_m : float
///     Length scale ``L``, m (> 0): position errors are divided by it before ``Phi_1``.
/// m1, q1, m2, q2 : float, optional
///     Exponents of ``Phi_1`` (on ``xi_p``) and ``Phi_2`` (on ``z``): ``m >= 1``,
///     ``0 < q <= 1/m``; defaults ``m1 q1 = 0.45``, ``m2 q2 = 0.8``. ``m1 q1 <= 1/2``
///     keeps the control bounded at the settling instant.
/// time_scale_s : float, optional
///     ``tau``, s (> 0); default ``m1 q1 T1 / e``.
/// gamma_mps2 : float, optional
///     Switching gain, m/s^2 (>= 0, default 1e-8): the matched-disturbance bound.
/// boundary_layer : float, optional
///     ``eps_b`` in ``z`` (>= 0, default 0.01; 0 is a pure sign function).
/// phi_radius : float, optional
///     Radius of the linear ball of both ``Phi`` (dimensionless, default 1e-4).
/// mu : float, optional
///     Gravitational parameter of the controller's model, m^3/s^2 (default Earth).
/// radius_target_m, radius_chaser_m, margin_m : float, optional
///     Docking geometry, m (defaults 1, 1, 0.5): the docking point lies at
///     ``R_t + R_c + margin`` along ``docking_axis_lvlh``.
/// docking_axis_lvlh : array_like, shape (3,), optional
///     Docking axis in target LVLH (normalised); default ``(0, -1, 0)``, V-bar behind.
/// glide_start_lvlh_m : array_like, shape (3,), optional
///     Start of a minimum-jerk glide of the reference, m, target LVLH (with
///     ``glide_duration_s``, s); default: hold the docking point.
/// glide_duration_s : float, optional
///     Duration of the glide, s.
/// force_max_n : float or array_like, shape (3,), optional
///     Per-axis actuator authority, N, chaser RTN: demands above it are clipped and
///     flagged ``saturated``. Default: no limit.
///
/// Raises
/// ------
/// ControlError
///     A parameter outside its range (the message names it, with unit and range).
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
    #[allow(clippy::too_many_arguments)]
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
        let (reference, limit) = reference_and_limit(
            [radius_target_m, radius_chaser_m, margin_m],
            docking_axis_lvlh,
            glide_start_lvlh_m,
            glide_duration_s,
            force_max_n,
        )?;
        let params = settings.params(length_scale_m, mu);
        let inner = Ptsmc::try_new(params, reference, limit).map_err(BindError::from)?;
        Ok(Self { inner })
    }

    /// The demo scenario's controller (docs/model.md section 12): ``T1 = T2 = 10 h``,
    /// ``L`` = the initial distance to the docking point (47.5 m), V-bar docking behind
    /// the target; with ``limited=True`` the per-axis authority of one boosted thruster
    /// at ``V_c = +20 kV`` (about 147 uN).
    #[staticmethod]
    #[pyo3(signature = (limited = true))]
    fn demo(limited: bool) -> PyResult<Self> {
        let d = cdock_core::demo::demo().map_err(BindError::from)?;
        let inner = d.controller(limited).map_err(BindError::from)?;
        Ok(Self { inner })
    }

    /// One control step from both craft's MEE.
    ///
    /// Parameters
    /// ----------
    /// t_s : float
    ///     Time since the start of the run, s (the reference depends on it).
    /// target_mee, chaser_mee : array_like, shape (6,)
    ///     MEE ``p [m], f, g, h, k, L [rad]`` of target and chaser.
    /// mass_kg : float
    ///     Chaser mass, kg (> 0; used by the actuator limit).
    ///
    /// Returns
    /// -------
    /// ControlOutput
    ///
    /// Raises
    /// ------
    /// ModelError
    ///     Invalid states or mass, NaN, or a command that would not be finite.
    /// IntegerOverflowError
    ///     ``t_s`` or ``mass_kg`` an int beyond float64.
    /// ControlError
    ///     ``exp()`` in ``Phi`` would overflow (errors far outside the declared scales).
    /// ShapeError
    ///     A state not of shape (6,).
    fn step(
        &self,
        t_s: &Bound<'_, PyAny>,
        target_mee: &Bound<'_, PyAny>,
        chaser_mee: &Bound<'_, PyAny>,
        mass_kg: &Bound<'_, PyAny>,
    ) -> PyResult<PyControlOutput> {
        step(&self.inner, [t_s, target_mee, chaser_mee, mass_kg])
    }

    /// One control step from both craft's ECI states ``r [m], v [m/s]`` (shape (6,)).
    ///
    /// Same as :meth:`step` without the MEE -> Cartesian conversion.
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

    /// Predicted demand norm at the start, m/s^2, in closed form for a chaser at rest
    /// relative to the reference with scaled error ``|xi_p| = norm_xi0``:
    /// ``gamma + (L/(tau T2)) |Phi_2(z0)|``, ``|z0| = (tau/T1) |Phi_1(xi0)|`` (no drift
    /// compensation, no boundary layer).
    #[pyo3(signature = (norm_xi0 = 1.0))]
    fn initial_demand_mps2(&self, #[pyo3(from_py_with = number)] norm_xi0: f64) -> PyResult<f64> {
        let x = finite("norm_xi0", norm_xi0)?;
        Ok(self.inner.initial_demand_mps2(x).map_err(BindError::from)?)
    }

    /// ``T1 + T2``, s: the predefined convergence time.
    #[getter]
    fn guarantee_time_s(&self) -> f64 {
        self.inner.guarantee_time_s().unwrap_or(f64::NAN)
    }

    /// The docking point this controller steers to (its reference's), m, target LVLH, shape (3,).
    #[getter]
    fn docking_point_lvlh_m(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        array(py, self.inner.reference().geometry().docking_point_m())
    }

    /// Per-axis actuator authority, N, chaser RTN, shape (3,), or ``None``.
    #[getter]
    fn force_max_n(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        force_max(py, self.inner.limit())
    }

    /// The parameters and the reference, as a dict of the constructor's keywords.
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

    /// Pickle support (e.g. to send a controller to Dask workers): the constructor's
    /// arguments, rebuilt and re-validated by ``__new__``.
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

/// The paper's Lyapunov controller on the MEE error (eq 33, docs/model.md section 7), with
/// the weighted right pseudo-inverse of ``A``: ``U = A^+ (Pi + P^-1 xi)``.
///
/// ``V_dot = -xi^T xi`` holds only on the range of ``A``: the part of ``xi`` outside it
/// (notably the ``L`` error of a near-equatorial orbit) is not actuated.
///
/// Parameters
/// ----------
/// gain_inv_s : float or array_like, shape (6,)
///     Diagonal of ``P^-1``, 1/s (each > 0), for ``p, f, g, h, k, L``; a number applies to
///     all six (e.g. ``1/2000``).
/// mu : float, optional
///     Gravitational parameter, m^3/s^2 (default Earth).
/// radius_target_m, radius_chaser_m, margin_m, docking_axis_lvlh, glide_start_lvlh_m,
/// glide_duration_s, force_max_n
///     As for :class:`Ptsmc`.
///
/// Raises
/// ------
/// ControlError
///     A non-positive gain or ``mu``, or a bad geometry.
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
    #[allow(clippy::too_many_arguments)]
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
        let (reference, limit) = reference_and_limit(
            [radius_target_m, radius_chaser_m, margin_m],
            docking_axis_lvlh,
            glide_start_lvlh_m,
            glide_duration_s,
            force_max_n,
        )?;
        let inner = Lyapunov::try_new(params, reference, limit).map_err(BindError::from)?;
        Ok(Self { inner })
    }

    /// One control step from both craft's MEE; arguments and errors as
    /// :meth:`Ptsmc.step`.
    fn step(
        &self,
        t_s: &Bound<'_, PyAny>,
        target_mee: &Bound<'_, PyAny>,
        chaser_mee: &Bound<'_, PyAny>,
        mass_kg: &Bound<'_, PyAny>,
    ) -> PyResult<PyControlOutput> {
        step(&self.inner, [t_s, target_mee, chaser_mee, mass_kg])
    }

    /// The docking point this controller steers to (its reference's), m, target LVLH, shape (3,).
    #[getter]
    fn docking_point_lvlh_m(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        array(py, self.inner.reference().geometry().docking_point_m())
    }

    /// The parameters and the reference, as a dict of the constructor's keywords.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("gain_inv_s", array(py, self.inner.params().gain_inv_s)?)?;
        d.set_item("mu", self.inner.params().mu_m3_s2)?;
        reference_params(&d, self.inner.reference(), self.inner.limit())?;
        Ok(d)
    }

    /// Pickle support: the constructor's arguments, rebuilt and re-validated by
    /// ``__new__``.
    fn __getnewargs_ex__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<((Py<PyAny>,), Bound<'py, PyDict>)> {
        let d = self.params(py)?;
        let gains = array(py, self.inner.params().gain_inv_s)?;
        d.del_item("gain_inv_s")?;
        Ok(((gains,), d))
    }

    /// Per-axis actuator authority, N, chaser RTN, shape (3,), or ``None``.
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
