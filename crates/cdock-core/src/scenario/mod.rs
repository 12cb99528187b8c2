//! The scenario file format (feature `scenario`): one TOML parser and validator shared by
//! the CLI and the Python package.
//!
//! - [`spec`]: the serde types (every table `deny_unknown_fields`, defaults = the docs/model.md
//!   section 12 demo with the per-axis authority, [`PER_AXIS_TOML`]) and the documentation
//!   of every key ([`spec::tables`]).
//! - [`build`]: the validated runtime objects: [`crate::sim::SimConfig`] and an
//!   [`crate::control::AnyController`], with a pre-flight check of the initial demand
//!   against the actuator authority.
//! - [`load`]: [`Loaded`], a scenario parsed, validated and built once, with its source:
//!   what the CLI and the Python package hold and run.
//! - [`error`]: [`ScenarioError`] and the diagnostics (key paths, locations from the one
//!   parse of a load, nearest valid keys).
//! - [`paths`]: parameter paths (`controller.ptsmc.t1_s`, `chaser.offset_lvlh_m[1]`) and
//!   the overrides set through them ([`Loaded::with_overrides`]).
//! - [`sweep`]: the sweep file and its cases (per-case seeds from the case index).
//! - [`design`]: the horizon design over a sweep's cases (`cdock design`).
//! - [`runner`]: the parallel runner of many cases (a sweep's, or any list of scenarios):
//!   deterministic for any thread count, with progress and cancellation hooks.
//!
//! The CLI and the Python package both sit on this layer and never on each other.
//!
//! [`Loaded::from_text`] parses and validates; every error is a [`ScenarioError`]
//! that names the line and column, the key path, what was expected (type, unit, allowed
//! range) and, for an unknown key, the nearest valid one. No file I/O happens here: the
//! caller reads the file and passes its text.
//!
//! ```
//! use cdock_core::scenario::{Scenario, PER_AXIS_TOML};
//! let scenario = Scenario::from_toml_str(PER_AXIS_TOML).unwrap();
//! let built = scenario.build().unwrap();
//! assert_eq!(built.config.control_period_s, 1.0);
//!
//! let err = Scenario::from_toml_str("[orbit.classical]\ninclinaton_deg = 5.0\n").unwrap_err();
//! assert_eq!(err.path, "orbit.classical.inclinaton_deg");
//! assert_eq!(err.suggestion.as_deref(), Some("inclination_deg"));
//! assert_eq!(err.location.as_ref().map(|l| (l.line, l.column)), Some((2, 1)));
//! ```

pub mod build;
mod confidence;
pub mod design;
mod design_plan;
pub mod error;
pub mod load;
pub mod paths;
pub mod report;
pub mod runner;
pub mod spec;
pub mod sweep;

pub use build::{AuthorityCheck, Built, Warning};
pub use error::{
    ErrorDetail, ErrorKind, Location, Positions, ScenarioError, all_key_paths, nearest_key,
    nearest_key_path,
};
pub use load::Loaded;
pub use runner::{Hooks, MAX_THREADS, Runner, RunnerError};
pub use spec::Scenario;
pub use sweep::{CaseOutcome, Sweep, SweepError};

/// The built-in scenario: `cdock run` without a file, Python's `cdock.run_demo()` and a
/// sweep without a base run it. It is `scenarios/hybrid.toml`, the paper's hybrid docking
/// (allocated Coulomb force with a gun and six bipolar electrosprays, staging); building
/// it gives exactly [`crate::demo::hybrid`].
pub const BUILTIN_TOML: &str = include_str!("../../../../scenarios/hybrid.toml");

/// The docs/model.md section 12 demo with the per-axis idealised authority of one boosted
/// emitter (`scenarios/per_axis.toml`, every key at its default); building it gives
/// exactly [`crate::demo::demo`].
pub const PER_AXIS_TOML: &str = include_str!("../../../../scenarios/per_axis.toml");

/// How the CLI and the Python package name the built-in scenario's source.
pub const BUILTIN_LABEL: &str = "<built-in demo>";
