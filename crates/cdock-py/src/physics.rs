//! Coulomb force (`cdock_core::coulomb`) and electrospray thrust (`cdock_core::thruster`),
//! vectorised over rows (the Python functions and their result classes).
//!
//! Defaults are written as literals so that Python's signatures show them: `k_c` is checked
//! against the constant by tests/python; those between GENERATED markers come from the
//! settings declarations (`cargo test -p cdock-cli --test generated`).

use cdock_core::check::Num;
use cdock_core::coulomb::{CoulombForce, CoulombInteraction, CoulombModel, SpherePair};
use cdock_core::thruster::{Electrospray, EmitterOutput, Polarity};
use nalgebra::Vector3;
use pyo3::prelude::*;

use crate::args::{Args, number};
use crate::convert::rows_interruptibly;
use crate::errors::{BindError, BindResult};
use crate::results::result_class;

/// The Coulomb model named `model` (`"point"`, `"debye"`, `"two_sphere"`).
fn coulomb_model(model: &str, debye_length_m: Option<f64>) -> BindResult<CoulombModel> {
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

/// `kappa` from a number: +1 positive ions, -1 negative ions.
fn polarity(kappa: f64) -> BindResult<Polarity> {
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

result_class! {
    class PyCoulombForce = "CoulombForce", rows of CoulombForce {
        force_eci_n: "_F64" = |f| f.on_chaser_eci_n,
        charge_target_c: "_F64" = |f| f.charge_target_c,
        charge_chaser_c: "_F64" = |f| f.charge_chaser_c,
        distance_m: "_F64" = |f| f.distance_m,
    }
    as_dict -> "dict[str, _F64]";
}

result_class! {
    class PyThrusterOutput = "ThrusterOutput", rows of EmitterOutput {
        thrust_n: "_F64" = |o| o.thrust_n,
        v_eff_v: "_F64" = |o| o.v_eff_v,
        mass_flow_kg_s: "_F64" = |o| o.mass_flow_kg_s,
        emitted_current_a: "_F64" = |o| o.emitted_current_a,
        cut_off: "npt.NDArray[np.bool_]" = |o| o.cut_off,
    }
    as_dict -> "dict[str, npt.NDArray[Any]]";
}

#[doc = py_doc!("coulomb_force")]
#[pyfunction]
#[pyo3(signature = (
    target_pos, chaser_pos, v_t, v_c, model = "point", *,
    radius_target_m = None, radius_chaser_m = None, debye_length_m = None,
    k_c = 8.9875517923e9
))]
pub fn coulomb_force<'py>(
    py: Python<'py>,
    target_pos: &Bound<'py, PyAny>,
    chaser_pos: &Bound<'py, PyAny>,
    v_t: &Bound<'py, PyAny>,
    v_c: &Bound<'py, PyAny>,
    model: &str,
    radius_target_m: Option<&Bound<'py, PyAny>>,
    radius_chaser_m: Option<&Bound<'py, PyAny>>,
    #[pyo3(from_py_with = number)] debye_length_m: Option<f64>,
    #[pyo3(from_py_with = number)] k_c: f64,
) -> PyResult<PyCoulombForce> {
    let model = coulomb_model(model, debye_length_m)?;
    let mut a = Args::default();
    let tp = a.rows::<3>("target_pos", target_pos)?;
    let cp = a.rows::<3>("chaser_pos", chaser_pos)?;
    let vt = a.scalars("v_t", v_t)?;
    let vc = a.scalars("v_c", v_c)?;
    let rt = a.scalars_or("radius_target_m", radius_target_m, 1.0)?;
    let rc = a.scalars_or("radius_chaser_m", radius_chaser_m, 1.0)?;
    let out = rows_interruptibly(py, a.rows_count()?, |i| {
        let spheres = SpherePair::try_new(rt.get(i)?, rc.get(i)?)?.with_coulomb_constant(k_c)?;
        let (t, c) = (Vector3::from(tp.get(i)?), Vector3::from(cp.get(i)?));
        let interaction = CoulombInteraction::try_new(spheres, model)?;
        Ok(interaction.force(&t, &c, vt.get(i)?, vc.get(i)?)?)
    })?;
    Ok(PyCoulombForce::from_batch(py, &out)?)
}

#[doc = py_doc!("electrospray_thrust")]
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
    #[pyo3(from_py_with = number)] v_th_v: f64,
    #[pyo3(from_py_with = number)] q_over_m: f64,
    #[pyo3(from_py_with = number)] current_max_a: Option<f64>,
) -> PyResult<PyThrusterOutput> {
    let mut a = Args::default();
    let i = a.scalars("current_a", current_a)?;
    let v = a.scalars("v_c", v_c)?;
    let k = a.scalars_or("polarity", polarity, 1.0)?;
    let n = a.rows_count()?;
    // `I_max` defaults to the largest current asked for (1 A if none is positive), so that
    // only `I >= 0` is checked.
    let i_max = current_max_a.unwrap_or_else(|| {
        let largest = i
            .items
            .iter()
            .copied()
            .filter(|x| x.is_finite())
            .fold(0.0, f64::max);
        if largest > 0.0 { largest } else { 1.0 }
    });
    let e =
        Electrospray::try_new(Vector3::x(), i_max, v_th_v, q_over_m).map_err(BindError::from)?;
    let out = rows_interruptibly(py, n, |r| {
        Ok(e.output(self::polarity(k.get(r)?)?, i.get(r)?, v.get(r)?)?)
    })?;
    Ok(PyThrusterOutput::from_batch(py, &out)?)
}
