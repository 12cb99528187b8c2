//! Leaf checks shared by every module: [`finite`] and its error [`NonFinite`], and
//! `check_param` with its error [`BadParameter`] (the error of every settings field,
//! [`crate::param::Settings::validate`]).
//!
//! [`Num`] is how every message prints a float (at most 6 significant digits).
//!
//! [`names`] (with `alloc`) checks that a name given for a results folder is one path
//! component.
//!
//! This module imports nothing of the crate, so that every module, physics included, may
//! use it without an import cycle. Each module error that carries a `BadParameter
//! { name, value, unit, range }` variant gets its `From<BadParameter>` from the
//! `from_bad_parameter!` macro, invoked in that module's own file.

#[cfg(feature = "alloc")]
pub mod names;
mod num;

pub use num::Num;

/// Checks that `value` is finite; `name` is used in the error message.
///
/// # Errors
/// [`NonFinite`] when `value` is NaN or infinite.
pub fn finite(name: &'static str, value: f64) -> Result<f64, NonFinite> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(NonFinite { name, value })
    }
}

/// A number that had to be finite was NaN or infinite.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("{name} must be finite, got {value}", value = Num(*value))]
pub struct NonFinite {
    /// Name of the quantity (with its unit).
    pub name: &'static str,
    /// The offending value.
    pub value: f64,
}

/// A parameter outside its allowed range, with the four fields that the `BadParameter`
/// variants of the module errors (allocation, control, charging) carry; each module error
/// converts it into its own variant with `?` (see `from_bad_parameter!`).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("{name} = {value}{} must be {}", Unit(unit), InRange(range), value = Num(*value))]
pub struct BadParameter {
    /// Parameter name.
    pub name: &'static str,
    /// The value given.
    pub value: f64,
    /// Its unit.
    pub unit: &'static str,
    /// The allowed range, in words.
    pub range: &'static str,
}

/// A range in a message: an interval reads `in [0, 1)`, a bound `> 0` as it is.
pub(crate) struct InRange<'a>(pub(crate) &'a str);

impl core::fmt::Display for InRange<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        if self.0.starts_with(['[', '(']) {
            f.write_str("in ")?;
        }
        f.write_str(self.0)
    }
}

/// A unit in a message: ` unit`, or nothing for a dimensionless value (`-`).
struct Unit<'a>(&'a str);

impl core::fmt::Display for Unit<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        if self.0 == "-" {
            Ok(())
        } else {
            write!(f, " {}", self.0)
        }
    }
}

/// `From<BadParameter>` for each module error with a `BadParameter { name, value, unit,
/// range }` variant, so that [`check_param`] serves them all with `?`. Invoke it in the
/// module that defines the error.
macro_rules! from_bad_parameter {
    ($($error:ty),+ $(,)?) => {$(
        impl From<$crate::check::BadParameter> for $error {
            fn from(e: $crate::check::BadParameter) -> Self {
                Self::BadParameter {
                    name: e.name,
                    value: e.value,
                    unit: e.unit,
                    range: e.range,
                }
            }
        }
    )+};
}
pub(crate) use from_bad_parameter;

/// Checks a parameter: finite and accepted by the predicate `ok`, else the error naming
/// it with its unit and allowed range.
///
/// # Errors
/// [`BadParameter`] when `value` is NaN, infinite or refused by `ok`.
pub(crate) fn check_param(
    name: &'static str,
    value: f64,
    unit: &'static str,
    range: &'static str,
    ok: impl Fn(f64) -> bool,
) -> Result<f64, BadParameter> {
    if value.is_finite() && ok(value) {
        Ok(value)
    } else {
        Err(BadParameter {
            name,
            value,
            unit,
            range,
        })
    }
}
