//! Errors of the bindings and their Python exception classes.
//!
//! The classes live in the pure-Python module `cdock.errors` (a real hierarchy with
//! multiple inheritance, which `create_exception!` cannot express), whose docstring's table
//! gives each one's bases and what it is raised for; the bindings name a class by its name
//! there ([`BindError::class`]).
//!
//! Wrong Python types (a string where an array belongs) raise the built-in `TypeError`,
//! bad plain arguments (`workers=0`) the built-in `ValueError`.
//! [`classify`] is the pure-Rust half: which class a core [`Error`] maps to.
//!
//! A `ScenarioError` from a scenario carries the message the CLI prints
//! (`FILE:LINE:COLUMN: error: key `PATH`: ...`) and its parts as attributes: `file`,
//! `line`, `column`, `key`, `suggestion`, `expected`, `kind` (each `None` when unknown).
//! An error of one case of `cdock.sweep` has the case's index in `case`.

use core::fmt;

use cdock_core::Error;
use cdock_core::control::{ControlError, PhiError};
use cdock_core::scenario::{ErrorKind, Location, ScenarioError, SweepError};
use cdock_core::sim::SimError;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyModule, PyType};

/// Python module that defines the exception classes.
pub const ERRORS_MODULE: &str = "cdock.errors";

/// The class of a controller error: invalid measured states and masses are physics input
/// (`ModelError`), as is a NaN reaching `Phi`; everything else is the controller's own.
fn classify_control(e: &ControlError) -> &'static str {
    match e {
        ControlError::Orbit(_) | ControlError::BadMass { .. } => "ModelError",
        ControlError::Phi(PhiError::NonFinite { .. }) => "ModelError",
        _ => "ControlError",
    }
}

/// The Python exception class of a core error (every variant of [`Error`]), by its name in
/// `cdock.errors`.
#[must_use]
pub fn classify(e: &Error) -> &'static str {
    match e {
        Error::Orbit(_)
        | Error::Coulomb(_)
        | Error::Thruster(_)
        | Error::Staging(_)
        | Error::Perturbation(_) => "ModelError",
        Error::Control(c) => classify_control(c),
        // Bad environments, surfaces and spectra, and no floating potential in the
        // bracket, are physics input; a root finder that did not converge is not.
        Error::Charging(cdock_core::charging::ChargingError::RootNotConverged { .. }) => {
            "CdockError"
        }
        Error::Charging(_) => "ModelError",
        Error::Integrate(_) => "SimulationError",
        // A solver failure is the library's, not the caller's input.
        Error::Allocation(cdock_core::allocation::AllocationError::Solver { .. }) => "CdockError",
        Error::Allocation(_) => "ModelError",
        Error::Sim(s) => match s {
            SimError::BadSetting { .. } => "ScenarioError",
            SimError::Controller { source, .. } => classify_control(source),
            SimError::Orbit(_) => "ModelError",
            _ => "CdockError",
        },
        _ => "CdockError",
    }
}

/// An error of a binding: a core error (possibly at one row of a batch) or a problem with
/// the Python arguments themselves.
#[derive(Debug, Clone, PartialEq)]
pub enum BindError {
    /// A core error, with the row of the batch it happened at (if the input was a batch).
    Core {
        row: Option<usize>,
        error: Error,
    },
    Shape(String),
    /// An invalid argument value found by the bindings (unknown model name, NaN).
    Model(String),
    /// An invalid controller argument found by the bindings.
    Control(String),
    Type(String),
    /// A bad plain argument value (raised as the built-in `ValueError`).
    Value(String),
    /// An invalid scenario from `label` (a file, `<string>`, `<dict>`).
    Scenario {
        label: String,
        error: ScenarioError,
    },
    /// An invalid sweep file `label`.
    Sweep {
        label: String,
        error: SweepError,
    },
    /// A valid scenario whose simulation failed: the key behind it and the time
    /// ([`cdock_core::scenario::Loaded::run`]).
    Run {
        label: String,
        error: ScenarioError,
    },
    /// One case of a batch of runs failed.
    Case {
        index: usize,
        error: Box<BindError>,
    },
    /// A Python int too large for its argument (the message names the argument).
    Overflow(String),
    /// Something outside the model failed (no worker threads).
    Other(String),
}

impl BindError {
    /// For `map_err`: a core scenario error as an invalid scenario from `label`.
    pub fn invalid_scenario(label: &str) -> impl Fn(ScenarioError) -> Self + '_ {
        move |error| Self::Scenario {
            label: label.to_owned(),
            error,
        }
    }

    /// The Python exception class this error is raised as: its name in `cdock.errors`, or the
    /// built-in `TypeError` or `ValueError`.
    #[must_use]
    pub fn class(&self) -> &'static str {
        match self {
            Self::Core { error, .. } => classify(error),
            Self::Shape(_) => "ShapeError",
            Self::Model(_) => "ModelError",
            Self::Control(_) => "ControlError",
            Self::Type(_) => "TypeError",
            Self::Value(_) => "ValueError",
            Self::Scenario { .. } | Self::Sweep { .. } => "ScenarioError",
            Self::Run { .. } => "SimulationError",
            Self::Case { error, .. } => error.class(),
            Self::Overflow(_) => "IntegerOverflowError",
            Self::Other(_) => "CdockError",
        }
    }

    /// The attributes of the Python exception besides its message: the parts of a
    /// scenario error, the case index.
    #[must_use]
    pub fn attributes(&self) -> Attributes {
        let located = |file: &str, location: Option<&Location>| Attributes {
            file: Some(file.to_owned()),
            line: location.map(|l| l.line),
            column: location.map(|l| l.column),
            ..Attributes::default()
        };
        match self {
            Self::Scenario { label, error } => Attributes {
                key: (!error.path.is_empty()).then(|| error.path.clone()),
                suggestion: error.suggestion.clone(),
                expected: error.expected.clone(),
                kind: Some(kind_name(error.kind)),
                ..located(label, error.location.as_ref())
            },
            Self::Sweep { label, error } => match error {
                SweepError::Sweep { location, .. } => Attributes {
                    kind: Some("sweep"),
                    ..located(label, location.as_ref())
                },
                SweepError::Base { label, error } => Self::Scenario {
                    label: label.clone(),
                    error: error.clone(),
                }
                .attributes(),
                _ => Attributes {
                    kind: Some("sweep"),
                    ..located(label, None)
                },
            },
            Self::Run { label, error } => Attributes {
                key: (!error.path.is_empty()).then(|| error.path.clone()),
                ..located(label, error.location.as_ref())
            },
            Self::Case { index, error } => Attributes {
                case: Some(*index),
                ..error.attributes()
            },
            _ => Attributes::default(),
        }
    }

    /// Attaches a row index to a core error.
    #[must_use]
    pub fn at_row(self, row: usize) -> Self {
        match self {
            Self::Core { error, .. } => Self::Core {
                row: Some(row),
                error,
            },
            other => other,
        }
    }
}

impl fmt::Display for BindError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Core {
                row: Some(row),
                error,
            } => write!(f, "row {row}: {error}"),
            Self::Core { row: None, error } => write!(f, "{error}"),
            Self::Shape(m)
            | Self::Model(m)
            | Self::Control(m)
            | Self::Type(m)
            | Self::Value(m)
            | Self::Overflow(m)
            | Self::Other(m) => f.write_str(m),
            Self::Scenario { label, error } => f.write_str(&error.display_in(label)),
            Self::Sweep { label, error } => f.write_str(&error.display_in(label)),
            Self::Run { label, error } => {
                let at = (error.location.as_ref()).map(|l| format!(":{}:{}", l.line, l.column));
                let (at, what) = (at.unwrap_or_default(), error.describe());
                write!(f, "{label}{at}: error: the simulation failed: {what}")
            }
            Self::Case { index, error } => write!(f, "case {index}: {error}"),
        }
    }
}

macro_rules! from_core {
    ($($t:ty),* $(,)?) => {$(
        impl From<$t> for BindError {
            fn from(e: $t) -> Self {
                Self::Core {
                    row: None,
                    error: e.into(),
                }
            }
        }
    )*};
}

from_core!(
    Error,
    cdock_core::orbit::OrbitError,
    ControlError,
    cdock_core::coulomb::CoulombError,
    cdock_core::thruster::ThrusterError,
    cdock_core::staging::StagingError,
    cdock_core::integrate::IntegrateError,
    cdock_core::perturbation::PerturbationError,
    SimError,
    cdock_core::allocation::AllocationError,
    cdock_core::charging::ChargingError,
);

impl From<PhiError> for BindError {
    fn from(e: PhiError) -> Self {
        ControlError::from(e).into()
    }
}

impl From<cdock_core::control::ReferenceError> for BindError {
    fn from(e: cdock_core::control::ReferenceError) -> Self {
        ControlError::from(e).into()
    }
}

pub type BindResult<T> = Result<T, BindError>;

/// Extra attributes of a raised exception (`None`: not set, the class default applies).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Attributes {
    pub file: Option<String>,
    pub line: Option<usize>,
    pub column: Option<usize>,
    pub key: Option<String>,
    pub suggestion: Option<String>,
    pub expected: Option<String>,
    pub kind: Option<&'static str>,
    pub case: Option<usize>,
}

/// The snake_case name of a scenario error kind.
#[must_use]
pub fn kind_name(kind: ErrorKind) -> &'static str {
    match kind {
        ErrorKind::Syntax => "syntax",
        ErrorKind::UnknownKey => "unknown_key",
        ErrorKind::WrongType => "wrong_type",
        ErrorKind::MissingKey => "missing_key",
        ErrorKind::OutOfRange => "out_of_range",
        ErrorKind::Conflict => "conflict",
        ErrorKind::RunFailed => "run_failed",
        _ => "other",
    }
}

/// The Python exception for `e`, of the class [`BindError::class`] says.
pub fn to_pyerr(py: Python<'_>, e: &BindError) -> PyErr {
    static MODULE: PyOnceLock<Py<PyModule>> = PyOnceLock::new();
    let message = e.to_string();
    let name = e.class();
    match name {
        "TypeError" => return PyTypeError::new_err(message),
        "ValueError" => return PyValueError::new_err(message),
        _ => {}
    }
    let ty = MODULE
        .get_or_try_init(py, || py.import(ERRORS_MODULE).map(Bound::unbind))
        .and_then(|m| Ok(m.bind(py).getattr(name)?.cast_into::<PyType>()?));
    let ty = match ty {
        Ok(ty) => ty,
        // Only if `cdock.errors` cannot be imported (a broken installation): still a
        // ValueError with the message, never a panic.
        Err(import_error) => {
            return PyValueError::new_err(format!(
                "{message} (and {ERRORS_MODULE} failed: {import_error})"
            ));
        }
    };
    let a = e.attributes();
    if a == Attributes::default() {
        return PyErr::from_type(ty, message);
    }
    // Instantiate now to set the attributes (pickled with the exception's __dict__).
    fn set<'py, T: IntoPyObject<'py>>(
        v: &Bound<'py, PyAny>,
        k: &str,
        x: Option<T>,
    ) -> PyResult<()> {
        x.map_or(Ok(()), |x| v.setattr(k, x))
    }
    let with_attributes = || -> PyResult<PyErr> {
        let v = ty.call1((message.clone(),))?;
        set(&v, "file", a.file.as_deref())?;
        set(&v, "line", a.line)?;
        set(&v, "column", a.column)?;
        set(&v, "key", a.key.as_deref())?;
        set(&v, "suggestion", a.suggestion.as_deref())?;
        set(&v, "expected", a.expected.as_deref())?;
        set(&v, "kind", a.kind)?;
        set(&v, "case", a.case)?;
        Ok(PyErr::from_value(v))
    };
    with_attributes().unwrap_or_else(|err| err)
}

impl From<BindError> for PyErr {
    fn from(e: BindError) -> Self {
        Python::attach(|py| to_pyerr(py, &e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cdock_core::integrate::IntegrateError;
    use cdock_core::orbit::OrbitError;

    #[test]
    fn core_errors_map_to_their_documented_classes() {
        // Errors Python can reach are tested there (tests/python/test_errors.py); these it
        // cannot reach, or not cheaply.
        let integ = Error::from(IntegrateError::ZeroSteps);
        assert_eq!(classify(&integ), "SimulationError");
        let setting = Error::from(SimError::BadSetting {
            name: "duration",
            value: -1.0,
            unit: "s",
            range: "> 0",
        });
        assert_eq!(classify(&setting), "ScenarioError");
        let in_run = Error::from(SimError::Controller {
            t_s: 3.0,
            source: ControlError::Orbit(OrbitError::NotClosed { e: 1.0 }),
        });
        assert_eq!(classify(&in_run), "ModelError");
        use cdock_core::allocation::AllocationError;
        let balance = Error::from(AllocationError::ChargeBalanceInfeasible {
            environment_current_a: 1.0,
        });
        assert_eq!(classify(&balance), "ModelError");
        let solver = Error::from(AllocationError::Solver {
            solver: "clarabel",
            reason: "max iterations",
        });
        assert_eq!(classify(&solver), "CdockError");
        use cdock_core::charging::ChargingError;
        let not_converged = Error::from(ChargingError::RootNotConverged {
            lo_v: -1.0,
            hi_v: 1.0,
            tol_v: 1e-9,
            max_iterations: 2,
        });
        assert_eq!(classify(&not_converged), "CdockError");
    }
}
