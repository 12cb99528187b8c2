//! Errors of the bindings and their Python exception classes.
//!
//! The classes live in the pure-Python module `cdock.errors` (a real hierarchy with
//! multiple inheritance, which `create_exception!` cannot express), whose docstring's table
//! gives each one's bases and what it is raised for; [`ErrorClass`] names them here.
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

/// The Python exception class an error is raised as.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorClass {
    /// `cdock.CdockError` itself (an error the bindings do not classify further).
    Base,
    /// `cdock.ModelError`: invalid physics input.
    Model,
    /// `cdock.ControlError`: controller parameters or a controller failure.
    Control,
    /// `cdock.ShapeError`: wrong array shape.
    Shape,
    /// `cdock.ScenarioError`: invalid simulation settings.
    Scenario,
    /// `cdock.SimulationError`: a run that could not proceed.
    Simulation,
    /// `cdock.IntegerOverflowError`: a Python int too large for its argument.
    Overflow,
    /// The built-in `TypeError`: a Python object of the wrong type.
    Type,
    /// The built-in `ValueError`: a bad plain argument (not physics, not a scenario).
    Value,
}

impl ErrorClass {
    /// Name of the class in `cdock.errors` (`None` for the built-in `TypeError`).
    #[must_use]
    pub fn class_name(self) -> Option<&'static str> {
        match self {
            Self::Base => Some("CdockError"),
            Self::Model => Some("ModelError"),
            Self::Control => Some("ControlError"),
            Self::Shape => Some("ShapeError"),
            Self::Scenario => Some("ScenarioError"),
            Self::Simulation => Some("SimulationError"),
            Self::Overflow => Some("IntegerOverflowError"),
            Self::Type | Self::Value => None,
        }
    }
}

/// The class of a controller error: invalid measured states and masses are physics input
/// (`ModelError`), as is a NaN reaching `Phi`; everything else is the controller's own.
fn classify_control(e: &ControlError) -> ErrorClass {
    match e {
        ControlError::Orbit(_) | ControlError::BadMass { .. } => ErrorClass::Model,
        ControlError::Phi(PhiError::NonFinite { .. }) => ErrorClass::Model,
        _ => ErrorClass::Control,
    }
}

/// The Python exception class of a core error (every variant of [`Error`]).
#[must_use]
pub fn classify(e: &Error) -> ErrorClass {
    match e {
        Error::Orbit(_)
        | Error::Coulomb(_)
        | Error::Thruster(_)
        | Error::Staging(_)
        | Error::Perturbation(_) => ErrorClass::Model,
        Error::Control(c) => classify_control(c),
        // Bad environments, surfaces and spectra, and no floating potential in the
        // bracket, are physics input; a root finder that did not converge is not.
        Error::Charging(cdock_core::charging::ChargingError::RootNotConverged { .. }) => {
            ErrorClass::Base
        }
        Error::Charging(_) => ErrorClass::Model,
        Error::Integrate(_) => ErrorClass::Simulation,
        // A solver failure is the library's, not the caller's input.
        Error::Allocation(cdock_core::allocation::AllocationError::Solver { .. }) => {
            ErrorClass::Base
        }
        Error::Allocation(_) => ErrorClass::Model,
        Error::Sim(s) => match s {
            SimError::BadSetting { .. } => ErrorClass::Scenario,
            SimError::Controller { source, .. } => classify_control(source),
            SimError::Orbit(_) => ErrorClass::Model,
            _ => ErrorClass::Base,
        },
        _ => ErrorClass::Base,
    }
}

/// An error of a binding: a core error (possibly at one row of a batch) or a problem with
/// the Python arguments themselves.
#[derive(Debug, Clone, PartialEq)]
pub enum BindError {
    /// A core error, with the row of the batch it happened at (if the input was a batch).
    Core {
        /// Row index of a batched input, `None` for a single input.
        row: Option<usize>,
        /// What the core said.
        error: Error,
    },
    /// An argument of the wrong shape.
    Shape(String),
    /// An invalid argument value found by the bindings (unknown model name, NaN).
    Model(String),
    /// An invalid controller argument found by the bindings.
    Control(String),
    /// A Python object of the wrong type.
    Type(String),
    /// A bad plain argument value (raised as the built-in `ValueError`).
    Value(String),
    /// An invalid scenario from `label` (a file, `<string>`, `<dict>`).
    Scenario {
        /// The scenario's source, as the CLI names it in messages.
        label: String,
        /// What is wrong, where.
        error: ScenarioError,
    },
    /// An invalid sweep file `label`.
    Sweep {
        /// The sweep file's name in messages.
        label: String,
        /// What is wrong.
        error: SweepError,
    },
    /// A valid scenario whose simulation failed: the key behind it and the time
    /// ([`cdock_core::scenario::Loaded::run`]).
    Run {
        /// The scenario's source.
        label: String,
        /// What the core said.
        error: ScenarioError,
    },
    /// One case of a batch of runs failed.
    Case {
        /// The case's index in the input.
        index: usize,
        /// Its error.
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

    /// The Python exception class this error is raised as.
    #[must_use]
    pub fn class(&self) -> ErrorClass {
        match self {
            Self::Core { error, .. } => classify(error),
            Self::Shape(_) => ErrorClass::Shape,
            Self::Model(_) => ErrorClass::Model,
            Self::Control(_) => ErrorClass::Control,
            Self::Type(_) => ErrorClass::Type,
            Self::Value(_) => ErrorClass::Value,
            Self::Scenario { .. } | Self::Sweep { .. } => ErrorClass::Scenario,
            Self::Run { .. } => ErrorClass::Simulation,
            Self::Case { error, .. } => error.class(),
            Self::Overflow(_) => ErrorClass::Overflow,
            Self::Other(_) => ErrorClass::Base,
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
            Self::Run { label, error } => match &error.location {
                Some(l) => write!(
                    f,
                    "{label}:{}:{}: error: the simulation failed: {}",
                    l.line,
                    l.column,
                    error.describe()
                ),
                None => write!(
                    f,
                    "{label}: error: the simulation failed: {}",
                    error.describe()
                ),
            },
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

/// Result of a binding.
pub type BindResult<T> = Result<T, BindError>;

/// Extra attributes of a raised exception (`None`: not set, the class default applies).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Attributes {
    /// The scenario's (or sweep file's) source.
    pub file: Option<String>,
    /// Line, from 1.
    pub line: Option<usize>,
    /// Column, from 1.
    pub column: Option<usize>,
    /// Dotted key path.
    pub key: Option<String>,
    /// The nearest valid key or choice.
    pub suggestion: Option<String>,
    /// Expected type, unit and range.
    pub expected: Option<String>,
    /// The kind of scenario problem (`unknown_key`, `wrong_type`, ...).
    pub kind: Option<&'static str>,
    /// Index of the failed case in a batch.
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
    let class = e.class();
    let Some(name) = class.class_name() else {
        return if class == ErrorClass::Value {
            PyValueError::new_err(message)
        } else {
            PyTypeError::new_err(message)
        };
    };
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
        // What Python reaches is tested there (tests/python/test_errors.py): these not.
        let integ = Error::from(IntegrateError::ZeroSteps);
        assert_eq!(classify(&integ), ErrorClass::Simulation);
        let setting = Error::from(SimError::BadSetting {
            name: "duration",
            value: -1.0,
            unit: "s",
            range: "> 0",
        });
        assert_eq!(classify(&setting), ErrorClass::Scenario);
        let in_run = Error::from(SimError::Controller {
            t_s: 3.0,
            source: ControlError::Orbit(OrbitError::NotClosed { e: 1.0 }),
        });
        assert_eq!(classify(&in_run), ErrorClass::Model);
        use cdock_core::allocation::AllocationError;
        let balance = Error::from(AllocationError::ChargeBalanceInfeasible {
            environment_current_a: 1.0,
        });
        assert_eq!(classify(&balance), ErrorClass::Model);
        let solver = Error::from(AllocationError::Solver {
            solver: "clarabel",
            reason: "max iterations",
        });
        assert_eq!(classify(&solver), ErrorClass::Base);
        use cdock_core::charging::ChargingError;
        let not_converged = Error::from(ChargingError::RootNotConverged {
            lo_v: -1.0,
            hi_v: 1.0,
            tol_v: 1e-9,
            max_iterations: 2,
        });
        assert_eq!(classify(&not_converged), ErrorClass::Base);
    }
}
