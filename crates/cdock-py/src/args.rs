//! Reading arguments: the one typed reader of plain numbers ([`number`]), the named readers
//! of ints and floats, and [`Args`], which reads the array arguments of a vectorised call
//! and broadcasts them.
//!
//! Plain number arguments (`mu`, `k_c`, `trapezoids`, ...) are read by
//! `#[pyo3(from_py_with = number)] mu: f64`: pyo3's own extraction raises a bare
//! `OverflowError` for a Python int beyond the argument's type, [`number`] the documented
//! `IntegerOverflowError` with the value and the allowed range, and leaves every other
//! error as pyo3 makes it (a `TypeError` noted with the argument's name). It is an
//! attribute and not a newtype because pyo3 evaluates a signature default (`mu =
//! 3.986004418e14`, the literal that `help()` shows) as a value of the argument's own type.

use cdock_core::check::Num;
use pyo3::prelude::*;

use crate::convert::{Batch, common_rows, rows, scalars, type_name};
use crate::errors::{BindError, BindResult};

/// A Rust number type a Python argument is read as, with its range in words.
pub trait Number: Sized + for<'a, 'py> FromPyObject<'a, 'py, Error = PyErr> {
    /// The allowed values, as the overflow message says them.
    const RANGE: &'static str;
}

macro_rules! numbers {
    ($($ty:ty: $range:literal),+ $(,)?) => {$( impl Number for $ty { const RANGE: &'static str = $range; } )+};
}

numbers! {
    f64: "below 1.8e308 in magnitude (a float64)",
    u32: "an integer from 0 to 2**32 - 1",
    u64: "an integer from 0 to 2**64 - 1",
    usize: "an integer from 0 to 2**64 - 1",
    i64: "an integer from -2**63 to 2**63 - 1",
}

/// A plain number argument (`T`, or `Option<T>` with `None` kept): see the module's docs.
pub fn number<T: Argument>(obj: &Bound<'_, PyAny>) -> PyResult<T> {
    T::read(obj)
}

/// What [`number`] reads: a [`Number`] or an optional one.
pub trait Argument: Sized {
    fn read(obj: &Bound<'_, PyAny>) -> PyResult<Self>;
}

impl<T: Number> Argument for T {
    fn read(obj: &Bound<'_, PyAny>) -> PyResult<Self> {
        obj.extract::<T>().map_err(|e| {
            if !e.is_instance_of::<pyo3::exceptions::PyOverflowError>(obj.py()) {
                return e;
            }
            // The first digits of a long int.
            let text = obj.to_string();
            let shown = match text.char_indices().nth(24) {
                Some((cut, _)) => format!("{}... ({} digits)", &text[..cut], text.len()),
                None => text,
            };
            let range = T::RANGE;
            BindError::Overflow(format!(
                "an argument = {shown} is out of range: it must be {range}"
            ))
            .into()
        })
    }
}

impl<T: Number> Argument for Option<T> {
    fn read(obj: &Bound<'_, PyAny>) -> PyResult<Self> {
        if obj.is_none() {
            Ok(None)
        } else {
            T::read(obj).map(Some)
        }
    }
}

/// Reads an integer argument `name`; a Python int beyond 64 bits is an
/// `IntegerOverflowError` naming it.
pub fn int_arg(name: &str, obj: &Bound<'_, PyAny>) -> BindResult<i64> {
    if obj.is_instance_of::<pyo3::types::PyBool>() {
        return Err(BindError::Type(format!("{name} must be an int, got bool")));
    }
    obj.extract::<i64>().map_err(|e| {
        if e.is_instance_of::<pyo3::exceptions::PyOverflowError>(obj.py()) {
            BindError::Overflow(format!(
                "{name} = {obj} does not fit in 64 bits (allowed: -2**63 to 2**63 - 1)"
            ))
        } else {
            BindError::Type(format!("{name} must be an int, got {}", type_name(obj)))
        }
    })
}

/// [`int_arg`] for an optional argument (`None` stays `None`).
pub fn opt_int_arg(name: &str, obj: Option<&Bound<'_, PyAny>>) -> BindResult<Option<i64>> {
    obj.filter(|o| !o.is_none())
        .map(|o| int_arg(name, o))
        .transpose()
}

/// Reads a real argument `name`; a Python int beyond float64 (`10**400`) is an
/// `IntegerOverflowError` naming it.
pub fn float_arg(name: &str, obj: &Bound<'_, PyAny>) -> BindResult<f64> {
    obj.extract::<f64>().map_err(|e| {
        if e.is_instance_of::<pyo3::exceptions::PyOverflowError>(obj.py()) {
            BindError::Overflow(format!(
                "{name} = {obj} is too large for float64 (|x| must be below 1.8e308)"
            ))
        } else {
            BindError::Type(format!("{name} must be a float, got {}", type_name(obj)))
        }
    })
}

/// Checks that an input number is finite (NaN and infinities are `ModelError`s naming it).
pub fn finite(name: &str, value: f64) -> BindResult<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(BindError::Model(format!(
            "{name} must be finite, got {}",
            Num(value)
        )))
    }
}

/// The array arguments of one vectorised call, each read by name; [`Args::rows`] is their
/// common row count (numpy's broadcasting along the leading axis), checked in the order they
/// were read.
#[derive(Debug, Default)]
pub struct Args {
    counts: Vec<(&'static str, Option<usize>)>,
}

impl Args {
    /// Scalars: shape `()` (one) or `(N,)`.
    pub fn scalars(
        &mut self,
        name: &'static str,
        obj: &Bound<'_, PyAny>,
    ) -> BindResult<Batch<f64>> {
        let b = scalars(name, obj)?;
        self.counts.push((name, b.rows()));
        Ok(b)
    }

    /// [`Args::scalars`], or the single `default` when the argument is absent (`None`).
    pub fn scalars_or(
        &mut self,
        name: &'static str,
        obj: Option<&Bound<'_, PyAny>>,
        default: f64,
    ) -> BindResult<Batch<f64>> {
        obj.map_or(Ok(Batch::single(default)), |o| self.scalars(name, o))
    }

    /// [`Args::scalars`] of an optional argument.
    pub fn opt_scalars(
        &mut self,
        name: &'static str,
        obj: Option<&Bound<'_, PyAny>>,
    ) -> BindResult<Option<Batch<f64>>> {
        obj.map(|o| self.scalars(name, o)).transpose()
    }

    /// Rows of `K` numbers: shape `(K,)` (one row) or `(N, K)`.
    pub fn rows<const K: usize>(
        &mut self,
        name: &'static str,
        obj: &Bound<'_, PyAny>,
    ) -> BindResult<Batch<[f64; K]>> {
        let b = rows::<K>(name, obj)?;
        self.counts.push((name, b.rows()));
        Ok(b)
    }

    /// The common row count: `None` if no argument is batched.
    pub fn rows_count(&self) -> BindResult<Option<usize>> {
        common_rows(&self.counts)
    }
}

/// Row `i` of an optional broadcast argument.
pub fn row_of(batch: Option<&Batch<f64>>, i: usize) -> BindResult<Option<f64>> {
    batch.map(|b| b.get(i)).transpose()
}
