//! Python objects <-> plain Rust data.
//!
//! Inputs are read as float64 arrays (`numpy.asarray(x, dtype=float64)`, so lists and
//! integer arrays work) and copied into `Vec`s of fixed-size rows, so that the pure-Rust
//! halves of the bindings never see a Python object and can run with the GIL released.
//! A "batch" is either one item (an input of shape `(K,)`, or `()` for scalars) or `N`
//! items (`(N, K)` / `(N,)`); batched and single inputs broadcast against each other
//! along the leading axis, as numpy would.

use cdock_core::check::Num;
use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{AllowTypeChange, Element, IntoPyArray, PyArrayLikeDyn};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyString};

use crate::errors::{BindError, BindResult};

/// Formats a shape as Python prints it: `()`, `(5,)`, `(3, 4)`.
#[must_use]
pub fn fmt_shape(shape: &[usize]) -> String {
    match shape {
        [] => "()".to_owned(),
        [n] => format!("({n},)"),
        _ => {
            let parts: Vec<String> = shape.iter().map(ToString::to_string).collect();
            format!("({})", parts.join(", "))
        }
    }
}

/// The name of `obj`'s Python type, for messages (`?` if it has none).
#[must_use]
pub fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map_or_else(|_| "?".to_owned(), |n| n.to_string())
}

/// `obj` as a `T` (a Python type such as `PyDict`, or a class of the bindings), else the
/// `TypeError` "`name` must be a `what`, got TYPE".
pub fn cast<'a, 'py, T: pyo3::type_object::PyTypeCheck>(
    name: &str,
    what: &str,
    obj: &'a Bound<'py, PyAny>,
) -> BindResult<&'a Bound<'py, T>> {
    (obj.cast::<T>())
        .map_err(|_| BindError::Type(format!("{name} must be a {what}, got {}", type_name(obj))))
}

/// Reads `obj` as a float64 array; `name` is the argument's name for messages.
///
/// # Errors
/// [`BindError::Type`] for `None`, strings, bytes and objects numpy cannot convert.
pub fn float_array<'py>(
    name: &str,
    obj: &Bound<'py, PyAny>,
) -> BindResult<PyArrayLikeDyn<'py, f64, AllowTypeChange>> {
    // numpy would turn None into NaN and "1.5" into 1.5: refuse both as wrong types.
    if obj.is_none() || obj.is_instance_of::<PyString>() || obj.is_instance_of::<PyBytes>() {
        return Err(BindError::Type(format!(
            "{name} must be a number or an array-like of numbers, got {}",
            type_name(obj)
        )));
    }
    obj.extract::<PyArrayLikeDyn<'py, f64, AllowTypeChange>>()
        .map_err(|e| {
            // A Python int beyond float64 (10**400): a number out of range, not a type.
            if e.is_instance_of::<pyo3::exceptions::PyOverflowError>(obj.py()) {
                return BindError::Overflow(format!(
                    "{name} holds an int too large for float64 (|x| must be below 1.8e308): {e}"
                ));
            }
            BindError::Type(format!(
                "{name} must be a number or an array-like of numbers, got {} ({e})",
                type_name(obj)
            ))
        })
}

/// A serde value (the run and design reports) as plain Python values, through Python's
/// `json` module: the same floats (JSON's shortest round-trip text), ints, strings, lists
/// and dicts (in serde's key order) as the `.json` files of the CLI.
pub fn json_to_py<'py>(py: Python<'py>, v: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v).map_err(|e| BindError::Other(format!("json: {e}")))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// A batch of items: one (`batched == false`) or many.
#[derive(Debug, Clone, PartialEq)]
pub struct Batch<T> {
    /// The items (exactly one when not batched).
    pub items: Vec<T>,
    /// Whether the input had a leading batch axis.
    pub batched: bool,
}

impl<T: Copy> Batch<T> {
    #[must_use]
    pub fn single(item: T) -> Self {
        Self {
            items: vec![item],
            batched: false,
        }
    }

    #[must_use]
    pub fn rows(&self) -> Option<usize> {
        self.batched.then_some(self.items.len())
    }

    /// Item `i` of the broadcast batch (the single item for every `i` when not batched).
    pub fn get(&self, i: usize) -> BindResult<T> {
        let j = if self.batched { i } else { 0 };
        self.items
            .get(j)
            .copied()
            .ok_or_else(|| BindError::Shape(format!("row {i} out of range")))
    }
}

/// Common row count of several batches: `None` if none is batched.
pub fn common_rows(args: &[(&str, Option<usize>)]) -> BindResult<Option<usize>> {
    let mut found: Option<(&str, usize)> = None;
    for &(name, rows) in args {
        let Some(n) = rows else { continue };
        match found {
            None => found = Some((name, n)),
            Some((first, m)) if m != n => {
                return Err(BindError::Shape(format!(
                    "{first} has {m} rows but {name} has {n}: batched arguments must have the same number of rows"
                )));
            }
            Some(_) => {}
        }
    }
    Ok(found.map(|(_, n)| n))
}

/// The rows of a vectorised call with the GIL released (`f(i)` for row `i` of `rows`, as
/// [`map_rows`]); a batch of [`crate::allocation::INTERRUPTIBLE_ROWS`] rows or more
/// runs where Ctrl-C stops it before the next row (a smaller one is not worth a thread).
pub fn rows_interruptibly<O: Send>(
    py: Python<'_>,
    rows: Option<usize>,
    f: impl Fn(usize) -> BindResult<O> + Sync,
) -> PyResult<Batch<O>> {
    if rows.unwrap_or(1) >= crate::allocation::INTERRUPTIBLE_ROWS {
        Ok(crate::interrupt::interruptible(py, |c| {
            map_rows(rows, Some(c), &f)
        })??)
    } else {
        Ok(py.detach(|| map_rows(rows, None, &f))?)
    }
}

/// Applies `f` to row `i` of a broadcast set of batches of common length `rows` (one row if
/// `None`), stopping before the next row once `cancel` is set (the work of
/// [`crate::interrupt::interruptible`]); a failure names its row when batched.
pub fn map_rows<O>(
    rows: Option<usize>,
    cancel: Option<&std::sync::atomic::AtomicBool>,
    mut f: impl FnMut(usize) -> BindResult<O>,
) -> BindResult<Batch<O>> {
    let n = rows.unwrap_or(1);
    let items = (0..n)
        .map(|i| {
            if cancel.is_some_and(|c| c.load(std::sync::atomic::Ordering::Relaxed)) {
                return Err(BindError::Other(format!("cancelled before row {i}")));
            }
            f(i).map_err(|e| if rows.is_some() { e.at_row(i) } else { e })
        })
        .collect::<BindResult<Vec<O>>>()?;
    Ok(Batch {
        items,
        batched: rows.is_some(),
    })
}

/// `K` numbers from `values` (which the caller checked to hold `K`).
fn fixed<const K: usize>(values: impl IntoIterator<Item = f64>) -> [f64; K] {
    let mut out = [0.0; K];
    for (x, v) in out.iter_mut().zip(values) {
        *x = v;
    }
    out
}

/// Rows of `K` numbers: shape `(K,)` (one row) or `(N, K)`.
pub fn rows<const K: usize>(name: &str, obj: &Bound<'_, PyAny>) -> BindResult<Batch<[f64; K]>> {
    let array = float_array(name, obj)?;
    let view = array.as_array();
    match view.shape() {
        &[k] if k == K => Ok(Batch::single(fixed(view.iter().copied()))),
        &[_, k] if k == K => Ok(Batch {
            items: (view.outer_iter())
                .map(|row| fixed(row.iter().copied()))
                .collect(),
            batched: true,
        }),
        shape => Err(BindError::Shape(format!(
            "{name} must have shape ({K},) or (N, {K}), got {}",
            fmt_shape(shape)
        ))),
    }
}

/// Exactly one row of `K` numbers, shape `(K,)`.
pub fn vector<const K: usize>(name: &str, obj: &Bound<'_, PyAny>) -> BindResult<[f64; K]> {
    let b = rows::<K>(name, obj)?;
    match (b.batched, b.items.first()) {
        (false, Some(row)) => Ok(*row),
        _ => Err(BindError::Shape(format!(
            "{name} must have shape ({K},), got ({}, {K})",
            b.items.len()
        ))),
    }
}

/// `K` numbers from a number (the same for all `K`) or an array of shape `(K,)`.
pub fn number_or_vector<const K: usize>(
    name: &str,
    obj: &Bound<'_, PyAny>,
) -> BindResult<[f64; K]> {
    let array = float_array(name, obj)?;
    let view = array.as_array();
    match view.shape() {
        [] => Ok([view.iter().next().copied().unwrap_or(f64::NAN); K]),
        &[k] if k == K => Ok(fixed(view.iter().copied())),
        shape => Err(BindError::Shape(format!(
            "{name} must be a number or have shape ({K},), got {}",
            fmt_shape(shape)
        ))),
    }
}

/// Scalars: shape `()` (one) or `(N,)`.
pub fn scalars(name: &str, obj: &Bound<'_, PyAny>) -> BindResult<Batch<f64>> {
    let array = float_array(name, obj)?;
    let view = array.as_array();
    match view.ndim() {
        0 => Ok(Batch::single(
            view.iter().next().copied().unwrap_or(f64::NAN),
        )),
        1 => Ok(Batch {
            items: view.iter().copied().collect(),
            batched: true,
        }),
        _ => Err(BindError::Shape(format!(
            "{name} must be a number or have shape (N,), got {}",
            fmt_shape(view.shape())
        ))),
    }
}

/// A numpy array of `shape` from row-major `flat` data.
pub fn to_numpy<'py, T: Element>(
    py: Python<'py>,
    shape: &[usize],
    flat: Vec<T>,
) -> BindResult<Bound<'py, PyAny>> {
    let array = ArrayD::from_shape_vec(IxDyn(shape), flat)
        .map_err(|e| BindError::Shape(format!("internal shape error: {e}")))?;
    Ok(array.into_pyarray(py).into_any())
}

/// An output value that may be non-finite (floats) or not (bools, integers).
pub trait Output: Copy {
    fn is_finite_output(&self) -> bool;
    fn shown(&self) -> String;
}

impl Output for f64 {
    fn is_finite_output(&self) -> bool {
        self.is_finite()
    }
    fn shown(&self) -> String {
        Num(*self).to_string()
    }
}

impl Output for bool {
    fn is_finite_output(&self) -> bool {
        true
    }
    fn shown(&self) -> String {
        self.to_string()
    }
}

impl<T: Output, const K: usize> Output for [T; K] {
    fn is_finite_output(&self) -> bool {
        self.iter().all(Output::is_finite_output)
    }
    fn shown(&self) -> String {
        let items: Vec<String> = self.iter().map(Output::shown).collect();
        format!("[{}]", items.join(", "))
    }
}

/// Refuses a result that is not finite (a NaN or an infinity from finite input, such as
/// `cartesian_from_mee([1e-300, 0, 0, 0, 0, 0])`, whose speed overflows): every array the
/// physics, orbit, charging and allocation functions return passes here.
///
/// # Errors
/// [`BindError::Model`] (`cdock.ModelError`) naming the row of a batch and the values.
pub fn finite_outputs<T: Output>(batch: &Batch<T>) -> BindResult<()> {
    match batch.items.iter().position(|x| !x.is_finite_output()) {
        None => Ok(()),
        Some(i) => {
            let value = batch.items.get(i).map(Output::shown).unwrap_or_default();
            let row = if batch.batched {
                format!("row {i}: ")
            } else {
                String::new()
            };
            Err(BindError::Model(format!(
                "{row}the result is not finite ({value}): the input is outside the range \
                 this function can compute in float64"
            )))
        }
    }
}

/// A batch as one array of the items' `flat` data: `row` is one item's shape, behind a
/// leading axis when batched; refused when not finite ([`finite_outputs`]).
pub fn batch_to_numpy<'py, T: Output, E: Element>(
    py: Python<'py>,
    batch: &Batch<T>,
    row: &[usize],
    flat: Vec<E>,
) -> BindResult<Bound<'py, PyAny>> {
    finite_outputs(batch)?;
    let shape = match batch.batched {
        true => [&[batch.items.len()], row].concat(),
        false => row.to_vec(),
    };
    to_numpy(py, &shape, flat)
}
