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
    class PyCoulombForce = "CoulombForce", rows of CoulombForce {
        /// Force on the chaser, N, ECI, shape (3,) or (N, 3); the force on the target is its
        /// negative.
        force_eci_n: "_F64" = |f| f.on_chaser_eci_n,
        /// Target charge ``q_t``, C, shape () or (N,).
        charge_target_c: "_F64" = |f| f.charge_target_c,
        /// Chaser charge ``q_c``, C, shape () or (N,).
        charge_chaser_c: "_F64" = |f| f.charge_chaser_c,
        /// Centre distance ``d = |r_c - r_t|``, m, shape () or (N,).
        distance_m: "_F64" = |f| f.distance_m,
    }
    /// The fields as a dict of arrays.
    as_dict -> "dict[str, _F64]";
}

result_class! {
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
    class PyThrusterOutput = "ThrusterOutput", rows of EmitterOutput {
        /// Thrust, N (zero when cut off), shape () or (N,).
        thrust_n: "_F64" = |o| o.thrust_n,
        /// Effective accelerating voltage ``V_eff = V_th + kappa V_c``, V (may be <= 0).
        v_eff_v: "_F64" = |o| o.v_eff_v,
        /// Propellant mass flow ``I / (q/m)``, kg/s (zero when cut off).
        mass_flow_kg_s: "_F64" = |o| o.mass_flow_kg_s,
        /// Signed current leaving the craft ``kappa I``, A (zero when cut off).
        emitted_current_a: "_F64" = |o| o.emitted_current_a,
        /// ``True`` where ``V_eff <= 0``: the beam cannot escape the craft's potential.
        cut_off: "npt.NDArray[np.bool_]" = |o| o.cut_off,
    }
    /// The fields as a dict of arrays.
    as_dict -> "dict[str, npt.NDArray[Any]]";
}

/// Electrostatic force between the two spherical craft (paper eqs 26-27, eq 27
/// corrected; docs/model.md section 3).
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

/// Thrust of one bipolar electrospray emitter (paper eqs 28-29; docs/model.md section 4).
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn model_names_and_polarities() {
        assert!(coulomb_model("point", None).is_ok());
        assert!(coulomb_model("debye", None).is_err());
        assert!(coulomb_model("debye", Some(-1.0)).is_err());
        assert!(coulomb_model("two_sphere", Some(1.0)).is_err());
        assert!(coulomb_model("nope", None).is_err_and(|e| e.to_string().contains("'nope'")));
        assert!(polarity(0.0).is_err() && polarity(-1.0).is_ok());
    }
}
