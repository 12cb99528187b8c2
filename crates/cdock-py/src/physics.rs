//! Coulomb force (`cdock_core::coulomb`) and electrospray thrust (`cdock_core::thruster`),
//! vectorised over rows.

use cdock_core::check::Num;
use cdock_core::coulomb::{CoulombInteraction, CoulombModel, SpherePair};
use cdock_core::thruster::{Electrospray, EmitterOutput, Polarity};
use nalgebra::Vector3;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{
    Batch, common_rows, rows, rows_interruptibly, rows_to_numpy, scalars, scalars_to_numpy,
};
use crate::errors::{BindError, BindResult};

/// The Coulomb model named `model` (`"point"`, `"debye"`, `"two_sphere"`).
///
/// # Errors
/// [`BindError::Model`] for an unknown name, a Debye length given to another model, or the
/// Debye model without one; the core's errors for a bad Debye length.
pub fn coulomb_model(model: &str, debye_length_m: Option<f64>) -> BindResult<CoulombModel> {
    let m = match (model, debye_length_m) {
        ("point", None) => CoulombModel::PointCharge,
        ("two_sphere", None) => CoulombModel::TwoSphere,
        ("debye", Some(debye_length_m)) => CoulombModel::DebyeShielded { debye_length_m },
        ("debye", None) => {
            return Err(BindError::Model(
                "model='debye' needs debye_length_m (m, > 0)".to_owned(),
            ));
        }
        ("point" | "two_sphere", Some(_)) => {
            return Err(BindError::Model(format!(
                "debye_length_m is only used by model='debye', not model='{model}'"
            )));
        }
        _ => {
            return Err(BindError::Model(format!(
                "unknown Coulomb model '{model}': expected 'point', 'debye' or 'two_sphere'"
            )));
        }
    };
    m.validate()?;
    Ok(m)
}

/// One evaluation of the Coulomb force: force on the chaser (N, ECI), the charges (C) and
/// the centre distance (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoulombRow {
    /// Force on the chaser, N, ECI.
    pub force_eci_n: [f64; 3],
    /// Target charge, C.
    pub charge_target_c: f64,
    /// Chaser charge, C.
    pub charge_chaser_c: f64,
    /// Centre distance, m.
    pub distance_m: f64,
}

/// Inputs of one Coulomb evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoulombInput {
    /// Target centre, m, ECI.
    pub target_pos_m: [f64; 3],
    /// Chaser centre, m, ECI.
    pub chaser_pos_m: [f64; 3],
    /// Target potential, V.
    pub voltage_target_v: f64,
    /// Chaser potential, V.
    pub voltage_chaser_v: f64,
    /// Target sphere radius, m.
    pub radius_target_m: f64,
    /// Chaser sphere radius, m.
    pub radius_chaser_m: f64,
}

/// Coulomb force for one row.
///
/// # Errors
/// Bad radii or `k_c`, NaN, intersecting spheres, overflow (all `ModelError`).
pub fn coulomb_force(
    input: &CoulombInput,
    model: CoulombModel,
    k_c_n_m2_c2: f64,
) -> BindResult<CoulombRow> {
    let spheres = SpherePair::try_new(input.radius_target_m, input.radius_chaser_m)?
        .with_coulomb_constant(k_c_n_m2_c2)?;
    let interaction = CoulombInteraction::try_new(spheres, model)?;
    let f = interaction.force(
        &Vector3::from(input.target_pos_m),
        &Vector3::from(input.chaser_pos_m),
        input.voltage_target_v,
        input.voltage_chaser_v,
    )?;
    Ok(CoulombRow {
        force_eci_n: [
            f.on_chaser_eci_n.x,
            f.on_chaser_eci_n.y,
            f.on_chaser_eci_n.z,
        ],
        charge_target_c: f.charge_target_c,
        charge_chaser_c: f.charge_chaser_c,
        distance_m: f.distance_m,
    })
}

/// `kappa` from a number: +1 positive ions, -1 negative ions.
///
/// # Errors
/// [`BindError::Model`] for anything else.
pub fn polarity(kappa: f64) -> BindResult<Polarity> {
    if kappa == 1.0 {
        Ok(Polarity::Positive)
    } else if kappa == -1.0 {
        Ok(Polarity::Negative)
    } else {
        Err(BindError::Model(format!(
            "polarity must be +1 (positive ions) or -1 (negative ions), got {}",
            Num(kappa)
        )))
    }
}

/// An emitter with the given extraction voltage and specific charge; `I_max` defaults to
/// the largest current asked for (1 A if none is positive), so only `I >= 0` is checked.
///
/// # Errors
/// The core's errors for non-positive `V_th`, `q/m` or `I_max`.
pub fn emitter(
    currents_a: &[f64],
    current_max_a: Option<f64>,
    v_th_v: f64,
    q_over_m_c_per_kg: f64,
) -> BindResult<Electrospray> {
    let i_max = current_max_a.unwrap_or_else(|| {
        let largest = currents_a
            .iter()
            .copied()
            .filter(|x| x.is_finite())
            .fold(0.0, f64::max);
        if largest > 0.0 { largest } else { 1.0 }
    });
    Ok(Electrospray::try_new(
        Vector3::x(),
        i_max,
        v_th_v,
        q_over_m_c_per_kg,
    )?)
}

/// One emitter's output at current `I` (A), polarity `kappa` and craft potential `V_c`
/// (V).
///
/// # Errors
/// Bad polarity, NaN, a current outside `[0, I_max]` (all `ModelError`).
pub fn electrospray(
    e: &Electrospray,
    current_a: f64,
    v_c_v: f64,
    kappa: f64,
) -> BindResult<EmitterOutput> {
    Ok(e.output(polarity(kappa)?, current_a, v_c_v)?)
}

/// The result of :func:`coulomb_force` (read-only).
///
/// Attributes
/// ----------
/// force_eci_n : numpy.ndarray, shape (3,) or (N, 3)
///     Force on the chaser, N, ECI (the force on the target is its negative).
/// charge_target_c, charge_chaser_c : numpy.ndarray, shape () or (N,)
///     Charges ``q_t``, ``q_c`` the model implies, C.
/// distance_m : numpy.ndarray, shape () or (N,)
///     Centre distance ``d = |r_c - r_t|``, m.
#[pyclass(frozen, module = "cdock._cdock", name = "CoulombForce")]
pub struct PyCoulombForce {
    /// Force on the chaser, N, ECI, shape (3,) or (N, 3); the force on the target is its
    /// negative.
    #[pyo3(get)]
    force_eci_n: Py<PyAny>,
    /// Target charge ``q_t``, C, shape () or (N,).
    #[pyo3(get)]
    charge_target_c: Py<PyAny>,
    /// Chaser charge ``q_c``, C, shape () or (N,).
    #[pyo3(get)]
    charge_chaser_c: Py<PyAny>,
    /// Centre distance ``d = |r_c - r_t|``, m, shape () or (N,).
    #[pyo3(get)]
    distance_m: Py<PyAny>,
}

#[pymethods]
impl PyCoulombForce {
    /// The fields as a dict of arrays.
    fn as_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("force_eci_n", &self.force_eci_n)?;
        d.set_item("charge_target_c", &self.charge_target_c)?;
        d.set_item("charge_chaser_c", &self.charge_chaser_c)?;
        d.set_item("distance_m", &self.distance_m)?;
        Ok(d)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "CoulombForce(force_eci_n={}, charge_target_c={}, charge_chaser_c={}, distance_m={})",
            self.force_eci_n.bind(py).repr()?,
            self.charge_target_c.bind(py).repr()?,
            self.charge_chaser_c.bind(py).repr()?,
            self.distance_m.bind(py).repr()?,
        ))
    }
}

/// The result of :func:`electrospray_thrust` (read-only); every field has the broadcast
/// shape of the inputs, () or (N,).
///
/// Attributes
/// ----------
/// thrust_n : numpy.ndarray
///     Thrust, N (zero when cut off).
/// v_eff_v : numpy.ndarray
///     Effective accelerating voltage ``V_eff = V_th + kappa V_c``, V (may be <= 0).
/// mass_flow_kg_s : numpy.ndarray
///     Propellant flow ``I / (q/m)``, kg/s (zero when cut off).
/// emitted_current_a : numpy.ndarray
///     Signed current leaving the craft, ``kappa I``, A (zero when cut off).
/// cut_off : numpy.ndarray of bool
///     ``True`` where ``V_eff <= 0``: the beam cannot escape the craft's potential.
#[pyclass(frozen, module = "cdock._cdock", name = "ThrusterOutput")]
pub struct PyThrusterOutput {
    /// Thrust, N (zero when cut off), shape () or (N,).
    #[pyo3(get)]
    thrust_n: Py<PyAny>,
    /// Effective accelerating voltage ``V_eff = V_th + kappa V_c``, V (may be <= 0).
    #[pyo3(get)]
    v_eff_v: Py<PyAny>,
    /// Propellant mass flow ``I / (q/m)``, kg/s (zero when cut off).
    #[pyo3(get)]
    mass_flow_kg_s: Py<PyAny>,
    /// Signed current leaving the craft ``kappa I``, A (zero when cut off).
    #[pyo3(get)]
    emitted_current_a: Py<PyAny>,
    /// ``True`` where ``V_eff <= 0``: the beam cannot escape the craft's potential.
    #[pyo3(get)]
    cut_off: Py<PyAny>,
}

#[pymethods]
impl PyThrusterOutput {
    /// The fields as a dict of arrays.
    fn as_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("thrust_n", &self.thrust_n)?;
        d.set_item("v_eff_v", &self.v_eff_v)?;
        d.set_item("mass_flow_kg_s", &self.mass_flow_kg_s)?;
        d.set_item("emitted_current_a", &self.emitted_current_a)?;
        d.set_item("cut_off", &self.cut_off)?;
        Ok(d)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "ThrusterOutput(thrust_n={}, v_eff_v={}, mass_flow_kg_s={}, emitted_current_a={}, cut_off={})",
            self.thrust_n.bind(py).repr()?,
            self.v_eff_v.bind(py).repr()?,
            self.mass_flow_kg_s.bind(py).repr()?,
            self.emitted_current_a.bind(py).repr()?,
            self.cut_off.bind(py).repr()?,
        ))
    }
}

/// Python wrappers (registered by `lib.rs`).
pub mod py {
    // Defaults are written as literals so that Python's signatures show them: `k_c` is
    // checked against the constant by tests/python; those between GENERATED markers come
    // from the settings declarations (`cargo test -p cdock-cli --test generated`).
    use super::*;

    /// Electrostatic force between the two spherical craft (paper eqs 26-27, eq 27
    /// corrected; MODEL.md section 3).
    ///
    /// Parameters
    /// ----------
    /// target_pos, chaser_pos : array_like, shape (3,) or (N, 3)
    ///     Sphere centres, m, ECI.
    /// v_t, v_c : float or array_like, shape (N,)
    ///     Target and chaser potentials, V, relative to the surrounding plasma.
    /// model : {"point", "debye", "two_sphere"}, optional
    ///     ``"point"`` (default): isolated point charges ``q = R V / k_c``, the paper's
    ///     model; ``"debye"``: Debye-shielded plasma, needs ``debye_length_m``;
    ///     ``"two_sphere"``: the two-sphere elastance (mutual capacitance) model for close
    ///     proximity, which equals Basilisk's multi-sphere method with one sphere each.
    /// radius_target_m, radius_chaser_m : float or array_like, shape (N,), optional
    ///     Sphere radii, m (default 1).
    /// debye_length_m : float, optional
    ///     Debye length, m, for ``model="debye"`` only (about 200 m at GEO).
    /// k_c : float, optional
    ///     Coulomb constant, N m^2/C^2 (default CODATA 8.9875517923e9; Basilisk uses
    ///     8.99e9).
    ///
    /// Returns
    /// -------
    /// CoulombForce
    ///     ``force_eci_n`` (3,) or (N, 3), N, ECI, on the chaser (like signs repel);
    ///     ``charge_target_c``, ``charge_chaser_c`` (C) and ``distance_m`` (m), shape ()
    ///     or (N,). Arguments given per row broadcast against single values.
    ///
    /// Raises
    /// ------
    /// ModelError
    ///     Intersecting spheres (``d < R_t + R_c``), non-positive radii, ``k_c`` or Debye
    ///     length, NaN, overflow, or an unknown ``model``.
    /// ShapeError
    ///     Wrong shapes, or different row counts.
    #[pyfunction]
    #[pyo3(signature = (
        target_pos, chaser_pos, v_t, v_c, model = "point", *,
        radius_target_m = None, radius_chaser_m = None, debye_length_m = None,
        k_c = 8.9875517923e9
    ))]
    #[allow(clippy::too_many_arguments)]
    pub fn coulomb_force<'py>(
        py: Python<'py>,
        target_pos: &Bound<'py, PyAny>,
        chaser_pos: &Bound<'py, PyAny>,
        v_t: &Bound<'py, PyAny>,
        v_c: &Bound<'py, PyAny>,
        model: &str,
        radius_target_m: Option<&Bound<'py, PyAny>>,
        radius_chaser_m: Option<&Bound<'py, PyAny>>,
        #[pyo3(from_py_with = crate::convert::py_opt_f64)] debye_length_m: Option<f64>,
        #[pyo3(from_py_with = crate::convert::py_f64)] k_c: f64,
    ) -> PyResult<PyCoulombForce> {
        let model = coulomb_model(model, debye_length_m)?;
        let tp = rows::<3>("target_pos", target_pos)?;
        let cp = rows::<3>("chaser_pos", chaser_pos)?;
        let vt = scalars("v_t", v_t)?;
        let vc = scalars("v_c", v_c)?;
        let rt = match radius_target_m {
            Some(r) => scalars("radius_target_m", r)?,
            None => Batch::single(1.0),
        };
        let rc = match radius_chaser_m {
            Some(r) => scalars("radius_chaser_m", r)?,
            None => Batch::single(1.0),
        };
        let n = common_rows(&[
            ("target_pos", tp.rows()),
            ("chaser_pos", cp.rows()),
            ("v_t", vt.rows()),
            ("v_c", vc.rows()),
            ("radius_target_m", rt.rows()),
            ("radius_chaser_m", rc.rows()),
        ])?;
        let out = rows_interruptibly(py, n, |i| {
            let input = CoulombInput {
                target_pos_m: tp.get(i)?,
                chaser_pos_m: cp.get(i)?,
                voltage_target_v: vt.get(i)?,
                voltage_chaser_v: vc.get(i)?,
                radius_target_m: rt.get(i)?,
                radius_chaser_m: rc.get(i)?,
            };
            super::coulomb_force(&input, model, k_c)
        })?;
        let pick = |f: fn(&CoulombRow) -> f64| Batch {
            items: out.items.iter().map(f).collect(),
            batched: out.batched,
        };
        let force = Batch {
            items: out.items.iter().map(|r| r.force_eci_n).collect(),
            batched: out.batched,
        };
        Ok(PyCoulombForce {
            force_eci_n: rows_to_numpy(py, &force)?.unbind(),
            charge_target_c: scalars_to_numpy(py, &pick(|r| r.charge_target_c))?.unbind(),
            charge_chaser_c: scalars_to_numpy(py, &pick(|r| r.charge_chaser_c))?.unbind(),
            distance_m: scalars_to_numpy(py, &pick(|r| r.distance_m))?.unbind(),
        })
    }

    /// Thrust of one bipolar electrospray emitter (paper eqs 28-29; MODEL.md section 4).
    ///
    /// ``V_eff = V_th + kappa V_c`` and ``F = I sqrt(2 V_eff / (q/m))``; a positively
    /// charged craft speeds positive ions up and slows negative ones. Where
    /// ``V_eff <= 0`` the beam cannot escape: thrust, flow and emitted current are zero.
    ///
    /// Parameters
    /// ----------
    /// current_a : float or array_like, shape (N,)
    ///     Emitter current ``I``, A (>= 0).
    /// v_c : float or array_like, shape (N,)
    ///     Chaser potential ``V_c``, V.
    /// polarity : int or array_like, shape (N,), optional
    ///     ``kappa``: +1 (default) emits positive ions, -1 negative ions.
    /// v_th_v : float, optional
    ///     Extraction voltage ``V_th``, V (default 1500).
    /// q_over_m : float, optional
    ///     Propellant specific charge ``q/m``, C/kg (default 5e5, ionic-liquid ions).
    /// current_max_a : float, optional
    ///     Emitter current limit ``I_max``, A; currents above it are refused. Default: no
    ///     limit.
    ///
    /// Returns
    /// -------
    /// ThrusterOutput
    ///     ``thrust_n`` (N), ``v_eff_v`` (V), ``mass_flow_kg_s`` (kg/s),
    ///     ``emitted_current_a`` (A) and ``cut_off`` (bool), each of shape () or (N,).
    ///
    /// Raises
    /// ------
    /// ModelError
    ///     Negative current (or above ``current_max_a``), a polarity other than +-1,
    ///     non-positive ``v_th_v`` or ``q_over_m``, NaN.
    /// ShapeError
    ///     Wrong shapes, or different row counts.
    #[pyfunction]
    #[pyo3(signature = (
        current_a, v_c, polarity = None, *,
        // BEGIN GENERATED: actuator.thrusters
        v_th_v = 1500.0,
        q_over_m = 5e5,
        // END GENERATED: actuator.thrusters
        current_max_a = None
    ))]
    pub fn electrospray_thrust<'py>(
        py: Python<'py>,
        current_a: &Bound<'py, PyAny>,
        v_c: &Bound<'py, PyAny>,
        polarity: Option<&Bound<'py, PyAny>>,
        #[pyo3(from_py_with = crate::convert::py_f64)] v_th_v: f64,
        #[pyo3(from_py_with = crate::convert::py_f64)] q_over_m: f64,
        #[pyo3(from_py_with = crate::convert::py_opt_f64)] current_max_a: Option<f64>,
    ) -> PyResult<PyThrusterOutput> {
        let i = scalars("current_a", current_a)?;
        let v = scalars("v_c", v_c)?;
        let k = match polarity {
            Some(p) => scalars("polarity", p)?,
            None => Batch::single(1.0),
        };
        let n = common_rows(&[
            ("current_a", i.rows()),
            ("v_c", v.rows()),
            ("polarity", k.rows()),
        ])?;
        let e = emitter(&i.items, current_max_a, v_th_v, q_over_m)?;
        let out = rows_interruptibly(py, n, |r| {
            super::electrospray(&e, i.get(r)?, v.get(r)?, k.get(r)?)
        })?;
        let pick = |f: fn(&EmitterOutput) -> f64| Batch {
            items: out.items.iter().map(f).collect(),
            batched: out.batched,
        };
        let cut = Batch {
            items: out.items.iter().map(|o| o.cut_off).collect(),
            batched: out.batched,
        };
        Ok(PyThrusterOutput {
            thrust_n: scalars_to_numpy(py, &pick(|o| o.thrust_n))?.unbind(),
            v_eff_v: scalars_to_numpy(py, &pick(|o| o.v_eff_v))?.unbind(),
            mass_flow_kg_s: scalars_to_numpy(py, &pick(|o| o.mass_flow_kg_s))?.unbind(),
            emitted_current_a: scalars_to_numpy(py, &pick(|o| o.emitted_current_a))?.unbind(),
            cut_off: scalars_to_numpy(py, &cut)?.unbind(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thrust_hand_value() {
        // I = 0.5 mA, V_th = 1500 V, q/m = 5e5 C/kg, V_c = 0: F = I sqrt(2 V_th/(q/m)).
        let e = emitter(&[0.5e-3], None, 1500.0, 5e5).ok();
        let out = e.and_then(|e| electrospray(&e, 0.5e-3, 0.0, 1.0).ok());
        let f = out.map_or(f64::NAN, |o| o.thrust_n);
        assert!((f - 3.872_983_346_207_417e-5).abs() < 1e-18, "{f}");
        assert!(polarity(0.0).is_err());
    }

    #[test]
    fn model_names() {
        assert!(coulomb_model("point", None).is_ok());
        assert!(coulomb_model("debye", None).is_err());
        assert!(coulomb_model("debye", Some(-1.0)).is_err());
        assert!(coulomb_model("two_sphere", Some(1.0)).is_err());
        assert!(coulomb_model("nope", None).is_err_and(|e| e.to_string().contains("'nope'")));
    }

    #[test]
    fn intersecting_spheres_are_refused() {
        let input = CoulombInput {
            target_pos_m: [0.0; 3],
            chaser_pos_m: [1.5, 0.0, 0.0],
            voltage_target_v: 1e3,
            voltage_chaser_v: 1e3,
            radius_target_m: 1.0,
            radius_chaser_m: 1.0,
        };
        let r = coulomb_force(&input, CoulombModel::TwoSphere, 8.99e9);
        assert!(r.is_err_and(|e| e.to_string().contains("intersect")));
    }
}
