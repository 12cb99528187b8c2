//! The result classes, each declared once with [`result_class!`]: the declaration gives the
//! `#[pyclass]` struct, one read-only property per field, `as_dict`, `__repr__` and the
//! class's lines in `python/cdock/_cdock.pyi` (a test fails when they differ from the
//! stub; `CDOCK_BLESS=1 cargo test -p cdock-py stub` rewrites them).
//!
//! Two kinds of class:
//! - `rows of ROW`: every field is a numpy array, one value per row of a batch of `ROW`s
//!   (the field's closure picks the value of one row; [`Column`] makes the array), built by
//!   `from_batch`;
//! - `from SOURCE`: every field is a Rust value of the declared type, picked from one
//!   `SOURCE` (a vector becomes a numpy array through [`Store`]), built by `new`.
//!
//! A field is one line: `name: "stub type" = |row| value,` (`name: Type as "stub type" = ...`
//! for `from`); its docstring, and the class's, are in the stub (the docstrings' home,
//! [`py_doc!`]), which a `from` class declared `from SOURCE, no field docstrings` does
//! without for its fields.

use nalgebra::{SVector, Vector3};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{Batch, batch_to_numpy, finite_outputs, to_numpy};
use crate::errors::BindResult;

/// A value of one row that becomes one numpy array for the batch: shape `()` / `(N,)` for a
/// number, `(k,)` / `(N, k)` for `k` numbers; a NaN or an infinity is refused
/// ([`finite_outputs`]).
pub trait Column: Sized {
    /// The array (or `None`) of `items`, with a leading axis when `batched`.
    fn column(py: Python<'_>, items: Vec<Self>, batched: bool) -> BindResult<Py<PyAny>>;
}

macro_rules! scalar_columns {
    ($($t:ty),+) => {$(
        impl Column for $t {
            fn column(py: Python<'_>, items: Vec<Self>, batched: bool) -> BindResult<Py<PyAny>> {
                let b = Batch { items, batched };
                Ok(batch_to_numpy(py, &b, &[], b.items.clone())?.unbind())
            }
        }
    )+};
}
scalar_columns!(f64, bool);

impl<const K: usize> Column for [f64; K] {
    fn column(py: Python<'_>, items: Vec<Self>, batched: bool) -> BindResult<Py<PyAny>> {
        let b = Batch { items, batched };
        Ok(batch_to_numpy(py, &b, &[K], b.items.concat())?.unbind())
    }
}

impl Column for Vector3<f64> {
    fn column(py: Python<'_>, items: Vec<Self>, batched: bool) -> BindResult<Py<PyAny>> {
        Column::column(
            py,
            items.iter().map(|v| (*v).into()).collect::<Vec<[f64; 3]>>(),
            batched,
        )
    }
}

/// A value that only some calls have (all rows or none): `None` when no row has it.
impl Column for Option<f64> {
    fn column(py: Python<'_>, items: Vec<Self>, batched: bool) -> BindResult<Py<PyAny>> {
        if items.iter().all(Option::is_none) {
            return Ok(py.None());
        }
        Column::column(
            py,
            items.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect(),
            batched,
        )
    }
}

/// `n` pairs per row (the `[I+, I-]` of each emitter): shape `(n, 2)` or `(N, n, 2)`.
impl Column for Vec<[f64; 2]> {
    fn column(py: Python<'_>, items: Vec<Self>, batched: bool) -> BindResult<Py<PyAny>> {
        let n = items.first().map_or(0, Vec::len);
        let shape = if batched {
            vec![items.len(), n, 2]
        } else {
            vec![n, 2]
        };
        Ok(to_numpy(py, &shape, items.into_iter().flatten().flatten().collect())?.unbind())
    }
}

/// A value as a field of type `S` of a `from` class: itself, or a vector as a numpy array
/// (refused when not finite).
pub trait Store<S> {
    fn store(self, py: Python<'_>) -> PyResult<S>;
}

impl<T> Store<T> for T {
    fn store(self, _: Python<'_>) -> PyResult<T> {
        Ok(self)
    }
}

impl<const K: usize> Store<Py<PyAny>> for SVector<f64, K> {
    fn store(self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let mut row = [0.0; K];
        row.copy_from_slice(self.as_slice());
        finite_outputs(&Batch::single(row))?;
        Ok(to_numpy(py, &[K], row.to_vec())?.unbind())
    }
}

/// `f(source)`: gives the field closures of a `from` class their argument type.
pub fn pick<S, R>(source: &S, f: impl FnOnce(&S) -> R) -> R {
    f(source)
}

/// The `__repr__` of a class whose fields are Python objects: `Name(a=<repr>, b=<repr>)`.
pub fn python_repr(name: &str, fields: &Bound<'_, PyDict>) -> PyResult<String> {
    let parts = (fields.iter())
        .map(|(k, v)| Ok(format!("{k}={}", v.repr()?)))
        .collect::<PyResult<Vec<String>>>()?;
    Ok(format!("{name}({})", parts.join(", ")))
}

/// A docstring as the stub writes it, its lines after the first indented by `indent`.
#[cfg(test)]
fn docstring(text: &str, indent: &str) -> String {
    let mut lines = text.split('\n');
    let mut s = format!("{indent}\"\"\"{}", lines.next().unwrap_or_default());
    if text.contains('\n') {
        for line in lines {
            s.push('\n');
            if !line.is_empty() {
                s.push_str(indent);
                s.push_str(line);
            }
        }
        s.push('\n');
        s.push_str(indent);
    }
    s + "\"\"\"\n"
}

/// A member of a class in the stub: `def ...: ...`, or with its docstring as the body.
#[cfg(test)]
fn member(signature: &str, doc: Option<&str>) -> String {
    match doc {
        None => format!("    {signature}: ...\n"),
        Some(doc) => format!("    {signature}:\n{}", docstring(doc, "        ")),
    }
}

/// The class's lines of `_cdock.pyi`: `@final`, the class and its docstring, a property
/// per field (`(name, type, docstring)`), `as_dict` (`(type, docstring)`) and, for a class
/// with `==`, `__hash__ = None` and `__eq__`.
#[cfg(test)]
#[must_use]
pub fn stub(
    [name, doc]: [&str; 2],
    eq: bool,
    fields: &[(&str, &str, Option<&str>)],
    as_dict: Option<[&str; 2]>,
) -> String {
    let mut s = format!("@final\nclass {name}:\n{}", docstring(doc, "    "));
    if eq {
        s.push_str("\n    __hash__: ClassVar[None]  # type: ignore[assignment]\n");
    }
    for (field, ty, doc) in fields {
        s += &member(&format!("@property\n    def {field}(self) -> {ty}"), *doc);
    }
    if let Some([ty, doc]) = as_dict {
        s += &member(&format!("def as_dict(self) -> {ty}"), Some(doc));
    }
    if eq {
        s.push_str("    def __eq__(self, value: object, /) -> bool: ...\n");
    }
    s
}

/// Declares a result class (see the module's docs).
macro_rules! result_class {
    (
        class $py:ident = $name:literal, rows of $row:ty {
            $( $field:ident: $stub:literal = $init:expr, )+
        }
        as_dict -> $dict:literal;
    ) => {
        $crate::results::result_class!(@struct [] $py $name [] [$( $field: Py<PyAny> ),+] []);

        impl $py {
            pub(crate) fn from_batch(
                py: Python<'_>,
                b: &$crate::convert::Batch<$row>,
            ) -> $crate::errors::BindResult<Self> {
                use $crate::results::Column;
                Ok(Self { $( $field: Column::column(py, b.items.iter().map($init).collect(), b.batched)?, )+ })
            }
        }

        $crate::results::result_class!(@common $py, $name, [$($field: $stub),+], false, [$dict],
            [python], []);
    };
    (
        $(#[derive($($derive:ident),+)])?
        class $py:ident = $name:literal $(($eq:ident))?, from $source:ty
            $(, $no:ident field docstrings)? {
            $( $field:ident: $ty:ty as $stub:literal = $init:expr, )+
        }
        $( as_dict -> $dict:literal; )?
        repr $($repr:tt)+
    ) => {
        $crate::results::result_class!(@struct [$($eq)?] $py $name [$($($derive),+)?]
            [$( $field: $ty ),+] [$($no)?]);

        impl $py {
            pub(crate) fn new(py: Python<'_>, source: &$source) -> PyResult<Self> {
                use $crate::results::{Store, pick};
                Ok(Self { $( $field: Store::<$ty>::store(pick(source, $init), py)?, )+ })
            }
        }

        $crate::results::result_class!(@common $py, $name, [$($field: $stub),+],
            false $(|| stringify!($eq) == "eq")?, [$($dict)?], [$($repr)+], [$($no)?]);
    };
    (@struct $eq:tt $py:ident $name:literal $derive:tt [$( $field:ident: $ty:ty ),+] []) => {
        $crate::results::result_class!(@struct $eq $py $name $derive
            [$( [py_doc!($name, ".", stringify!($field))] $field: $ty ),+]);
    };
    (@struct $eq:tt $py:ident $name:literal $derive:tt [$( $field:ident: $ty:ty ),+] [no]) => {
        $crate::results::result_class!(@struct $eq $py $name $derive [$( [] $field: $ty ),+]);
    };
    (@struct [] $py:ident $name:literal [$($derive:ident),*]
        [$( [$($fdoc:expr)?] $field:ident: $ty:ty ),+]) => {
        #[doc = py_doc!($name)]
        #[derive($($derive),*)]
        #[pyclass(frozen, module = "cdock._cdock", name = $name)]
        pub struct $py { $( $(#[doc = $fdoc])? #[pyo3(get)] $field: $ty, )+ }
    };
    (@struct [eq] $py:ident $name:literal [$($derive:ident),*]
        [$( [$($fdoc:expr)?] $field:ident: $ty:ty ),+]) => {
        #[doc = py_doc!($name)]
        #[derive($($derive),*)]
        #[pyclass(frozen, eq, module = "cdock._cdock", name = $name)]
        pub struct $py { $( $(#[doc = $fdoc])? #[pyo3(get)] $field: $ty, )+ }
    };
    (@doc $name:literal $field:ident []) => { Some(py_doc!($name, ".", stringify!($field))) };
    (@doc $name:literal $field:ident [no]) => { None };
    (@repr [debug;] $name:literal [$($field:ident),+]) => {
        |s: &Self, _: Python<'_>| Ok($crate::results::debug_repr($name,
            &[$( (stringify!($field), &s.$field as &dyn core::fmt::Debug) ),+]))
    };
    (@repr [python] $name:literal [$($field:ident),+]) => {
        |s: &Self, py: Python<'_>| $crate::results::python_repr($name, &s.fields_dict(py)?)
    };
    (@repr [= $repr:expr;] $name:literal [$($field:ident),+]) => { $repr };
    (@common $py:ident, $name:literal, [$($field:ident: $stub:literal),+], $eq:expr,
        [$($dict:literal)?], [$($repr:tt)+], $docs:tt) => {
        impl $py {
            #[allow(dead_code, reason = "as_dict and the Python repr use it")]
            fn fields_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
                let d = pyo3::types::PyDict::new(py);
                $( d.set_item(stringify!($field), &self.$field)?; )+
                Ok(d)
            }

            #[cfg(test)]
            pub(crate) fn stub() -> String {
                let fields = [$(
                    (stringify!($field), $stub, $crate::results::result_class!(@doc $name $field $docs)),
                )+];
                let dict = None $(.or(Some([$dict, py_doc!($name, ".as_dict")])))?;
                $crate::results::stub([$name, py_doc!($name)], $eq, &fields, dict)
            }
        }

        #[pymethods]
        impl $py {
            $(
                #[doc = py_doc!($name, ".as_dict")]
                fn as_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
                    let _: &str = $dict;
                    self.fields_dict(py)
                }
            )?

            fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
                let repr: fn(&Self, Python<'_>) -> PyResult<String> =
                    $crate::results::result_class!(@repr [$($repr)+] $name [$($field),+]);
                repr(self, py)
            }
        }
    };
}
pub(crate) use result_class;

/// The `__repr__` of a class of Rust values: `Name(a=<Debug>, b=<Debug>)`.
#[must_use]
pub fn debug_repr(name: &str, fields: &[(&str, &dyn core::fmt::Debug)]) -> String {
    let parts: Vec<String> = fields.iter().map(|(k, v)| format!("{k}={v:?}")).collect();
    format!("{name}({})", parts.join(", "))
}

#[cfg(test)]
mod tests {
    /// The stub's lines of every result class are the declarations' (`CDOCK_BLESS=1`
    /// rewrites them).
    #[test]
    fn stub_classes_are_the_declarations() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../python/cdock/_cdock.pyi");
        let text = std::fs::read_to_string(path).unwrap();
        let mut fixed = text.clone();
        for class in [
            crate::physics::PyCoulombForce::stub(),
            crate::physics::PyThrusterOutput::stub(),
            crate::charging::PyChargingCurrents::stub(),
            crate::charging::PyFloatingPotential::stub(),
            crate::control::PyControlOutput::stub(),
            crate::allocation::PyAllocation::stub(),
            crate::report::PyRate::stub(),
            crate::report::PyStatistics::stub(),
        ] {
            let header = class.lines().take(2).collect::<Vec<_>>().join("\n") + "\n";
            let start = fixed
                .find(&header)
                .unwrap_or_else(|| panic!("{header} not in {path}"));
            let body = &fixed[start + header.len()..];
            // The indented lines, and blank lines between them (after a docstring).
            let lines: Vec<&str> = body.split_inclusive('\n').collect();
            let len = (lines.iter().enumerate())
                .take_while(|(i, l)| {
                    let next = lines.get(i + 1).copied().unwrap_or_default();
                    l.starts_with("    ") || (**l == "\n" && next.starts_with("    "))
                })
                .map(|(_, l)| l.len())
                .sum::<usize>();
            fixed.replace_range(start..start + header.len() + len, &class);
        }
        if std::env::var_os("CDOCK_BLESS").is_some() {
            std::fs::write(path, &fixed).unwrap();
        }
        assert!(
            text == fixed,
            "{path}: the result classes differ from their declarations in crates/cdock-py (CDOCK_BLESS=1 cargo test -p cdock-py stub rewrites them)"
        );
    }
}
