//! The predefined-time functions of `cdock_core::control::phi` (paper eqs 41-46, docs/model.md
//! section 8) for Python: `Phi_{m,q}` on rows of numbers and Lemma 2's settling time.

use cdock_core::check::Num;
use cdock_core::control::PhiParams;
use nalgebra::SVector;
use pyo3::prelude::*;

use crate::args::{float_arg, number};
use crate::convert::{Batch, finite_outputs, float_array, map_rows, to_numpy};
use crate::errors::{BindError, BindResult};

/// `Phi_{m,q}` of each row of `d` numbers (`flat` is row-major, `d` in 1..=6).
///
/// # Errors
/// [`BindError::Shape`] for another `d`; NaN (`ModelError`) or an `exp()` overflow
/// (`ControlError`) in a row, named by its index when `batched`.
fn phi_rows(params: &PhiParams, d: usize, flat: &[f64], batched: bool) -> BindResult<Vec<f64>> {
    fn eval<const N: usize>(p: &PhiParams, flat: &[f64], batched: bool) -> BindResult<Vec<f64>> {
        let mut out = Vec::with_capacity(flat.len());
        for (i, chunk) in flat.chunks_exact(N).enumerate() {
            let x = SVector::<f64, N>::from_column_slice(chunk);
            let y = p.eval(&x).map_err(|e| {
                let e = BindError::from(e);
                if batched { e.at_row(i) } else { e }
            })?;
            out.extend_from_slice(y.as_slice());
        }
        Ok(out)
    }
    match d {
        1 => eval::<1>(params, flat, batched),
        2 => eval::<2>(params, flat, batched),
        3 => eval::<3>(params, flat, batched),
        4 => eval::<4>(params, flat, batched),
        5 => eval::<5>(params, flat, batched),
        6 => eval::<6>(params, flat, batched),
        _ => Err(BindError::Shape(format!(
            "x must have 1 to 6 components (its last axis), got {d}"
        ))),
    }
}

/// Lemma 2's settling time `T_c (1 - exp(-|x0|^{mq}))`, s, after checking the inputs.
fn settling_time_s(params: &PhiParams, norm_x0: f64, t_c_s: f64) -> BindResult<f64> {
    if !(norm_x0.is_finite() && norm_x0 >= 0.0) {
        return Err(BindError::Model(format!(
            "norm_x0 = {} (dimensionless) must be finite and >= 0",
            Num(norm_x0)
        )));
    }
    if !(t_c_s.is_finite() && t_c_s > 0.0) {
        return Err(BindError::Control(format!(
            "t_c_s = {} s must be finite and > 0",
            Num(t_c_s)
        )));
    }
    Ok(params.settling_time_s(norm_x0, t_c_s))
}

#[doc = py_doc!("phi")]
#[pyfunction]
#[pyo3(signature = (x, m, q, *, radius = 0.0))]
pub fn phi<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    m: &Bound<'py, PyAny>,
    q: &Bound<'py, PyAny>,
    #[pyo3(from_py_with = number)] radius: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let (m, q) = (float_arg("m", m)?, float_arg("q", q)?);
    let params = PhiParams::try_new(m, q, radius).map_err(BindError::from)?;
    let array = float_array("x", x)?;
    let view = array.as_array();
    let shape = view.shape().to_vec();
    let (d, batched) = match shape.as_slice() {
        [] => (1, false),
        [d] => (*d, false),
        [_, d] => (*d, true),
        other => {
            return Err(BindError::Shape(format!(
                "x must have shape (d,) or (N, d), got {}",
                crate::convert::fmt_shape(other)
            ))
            .into());
        }
    };
    let flat: Vec<f64> = view.iter().copied().collect();
    let out = py.detach(|| phi_rows(&params, d, &flat, batched))?;
    finite_outputs(&Batch {
        items: out.clone(),
        batched: true,
    })?;
    Ok(to_numpy(py, &shape, out)?)
}

#[doc = py_doc!("settling_time")]
#[pyfunction]
pub fn settling_time<'py>(
    py: Python<'py>,
    norm_x0: &Bound<'py, PyAny>,
    t_c_s: &Bound<'py, PyAny>,
    m: &Bound<'py, PyAny>,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let t_c_s = float_arg("t_c_s", t_c_s)?;
    let (m, q) = (float_arg("m", m)?, float_arg("q", q)?);
    let params = PhiParams::try_new(m, q, 0.0).map_err(BindError::from)?;
    let array = float_array("norm_x0", norm_x0)?;
    let view = array.as_array();
    let shape = view.shape().to_vec();
    let input = Batch {
        items: view.iter().copied().collect(),
        batched: !shape.is_empty(),
    };
    let out = map_rows(input.rows(), None, |i| {
        settling_time_s(&params, input.get(i)?, t_c_s)
    })?;
    finite_outputs(&out)?;
    if shape.is_empty() {
        let t = out.items.first().copied().unwrap_or(f64::NAN);
        return Ok(t.into_pyobject(py)?.into_any());
    }
    Ok(to_numpy(py, &shape, out.items)?)
}
