//! A loaded scenario: parsed once, validated and built once, kept with where it came
//! from. The CLI's `run`, `check` and `sweep` and the Python package's `Scenario` all hold
//! a [`Loaded`]; running it uses the kept [`Built`], so a scenario is built once per run.

use serde::Deserialize;

use super::error::Positions;
use super::paths::apply_overrides;
use super::{Built, ErrorKind, Scenario, ScenarioError};
use crate::control::Controller;
use std::sync::atomic::AtomicBool;

use crate::sim::{SimResult, simulate, simulate_cancellable, simulate_timed};

/// A validated scenario, its runtime objects, and its provenance.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Loaded {
    /// The spec.
    pub scenario: Scenario,
    /// What it built (the controller as it is before a run).
    pub built: Built,
    /// How messages and the run report name its source: a path as given,
    /// `<built-in demo>`, `<string>`, ...
    pub label: String,
    /// The name when the spec has no `name` key (a file's stem, `scenario`, ...).
    pub default_name: String,
    /// The text and key positions, when it was read from TOML text.
    pub positions: Option<Positions>,
}

impl Loaded {
    /// Parses TOML `text` (once), validates and builds it. Every error carries the line
    /// and column in `text`.
    ///
    /// # Errors
    /// [`ScenarioError`] for the first problem found: syntax, type, unknown key, or the
    /// range errors of [`Scenario::build`].
    pub fn from_text(
        text: &str,
        label: impl Into<String>,
        default_name: impl Into<String>,
    ) -> Result<Self, ScenarioError> {
        let doc = toml::de::DeTable::parse(text).map_err(|e| ScenarioError::syntax(text, &e))?;
        let positions = Positions::new(text, doc.get_ref());
        let scenario = Scenario::deserialize(toml::de::Deserializer::from(doc))
            .map_err(|e| ScenarioError::from_document(&positions, &e))?;
        let built = scenario.build().map_err(|e| e.located(&positions))?;
        Ok(Self {
            scenario,
            built,
            label: label.into(),
            default_name: default_name.into(),
            positions: Some(positions),
        })
    }

    /// Validates and builds a scenario given as a TOML table (programmatic edits, sweep
    /// cases, Python dicts), deserialised from the table itself; errors carry the key path
    /// but no location.
    ///
    /// # Errors
    /// As [`Loaded::from_text`].
    pub fn from_table(
        table: toml::Table,
        label: impl Into<String>,
        default_name: impl Into<String>,
    ) -> Result<Self, ScenarioError> {
        let scenario: Scenario = serde_path_to_error::deserialize(toml::Value::Table(table))
            .map_err(|e| ScenarioError::from_table(&e))?;
        let built = scenario.build()?;
        Ok(Self {
            scenario,
            built,
            label: label.into(),
            default_name: default_name.into(),
            positions: None,
        })
    }

    /// A copy with parameters set by path ([`super::paths`]): the overrides are set in
    /// the spec's table ([`Scenario::to_table`]), which is deserialised and built again;
    /// a `None` value removes the key, so that it takes its default again. The label and
    /// default name are kept; the copy has no text.
    ///
    /// # Errors
    /// [`ScenarioError`] naming the path: an unknown path (with a suggestion), a value of
    /// the wrong type, or a value the scenario's validation refuses.
    pub fn with_overrides<'a, I>(&self, overrides: I) -> Result<Self, ScenarioError>
    where
        I: IntoIterator<Item = (&'a str, Option<toml::Value>)>,
    {
        let mut table = self.scenario.to_table()?;
        apply_overrides(&mut table, overrides)?;
        Self::from_table(table, self.label.clone(), self.default_name.clone())
    }

    /// Its name: the `name` key, else the default name.
    #[must_use]
    pub fn name(&self) -> &str {
        self.scenario.name.as_deref().unwrap_or(&self.default_name)
    }

    /// The TOML text it was read from, if any.
    #[must_use]
    pub fn text(&self) -> Option<&str> {
        self.positions.as_ref().map(Positions::text)
    }

    /// Simulates the kept build (a clone of its controller runs). The same scenario always
    /// gives the same run, bit for bit (no global state, no randomness outside the seeded
    /// disturbances).
    ///
    /// # Errors
    /// [`ScenarioError`] of kind [`ErrorKind::RunFailed`] when the simulation fails (for
    /// instance a controller overflow or an orbit driven open): the key behind it (the one
    /// the text gives, or the one whose value derived the bad one, "derived from"),
    /// located in the text, the simulated time, and the simulation's error as its source.
    pub fn run(&self) -> Result<SimResult, ScenarioError> {
        self.run_with(None)
    }

    /// [`Loaded::run`] that stops when `cancel` becomes `true` (polled before every
    /// control step, [`crate::sim::simulate_cancellable`]); the same run otherwise.
    ///
    /// # Errors
    /// As [`Loaded::run`], and one without a key whose source is
    /// [`crate::sim::SimError::Cancelled`] once `cancel` is set
    /// ([`ScenarioError::is_cancelled`]).
    pub fn run_cancellable(&self, cancel: &AtomicBool) -> Result<SimResult, ScenarioError> {
        self.run_with(Some(cancel))
    }

    fn run_with(&self, cancel: Option<&AtomicBool>) -> Result<SimResult, ScenarioError> {
        let mut controller = self.built.controller.clone();
        simulate_timed(&self.built.config, &mut controller, cancel).map_err(|f| {
            let mut e = self.scenario.run_failure(&self.built, f, "the run failed");
            e.kind = ErrorKind::RunFailed;
            match &self.positions {
                Some(p) if !e.path.is_empty() => e.located(p),
                _ => e,
            }
        })
    }
}

impl Built {
    /// Simulates these runtime objects with a clone of the controller (so the same
    /// `Built` always gives the same run).
    ///
    /// # Errors
    /// The simulation's error.
    pub fn simulate(&self) -> Result<SimResult, crate::Error> {
        let mut controller = self.controller.clone();
        simulate(&self.config, &mut controller).map_err(crate::Error::from)
    }

    /// [`Built::simulate`] that stops when `cancel` becomes `true` (polled before every
    /// control step); the same run, bit for bit, until then.
    ///
    /// # Errors
    /// The simulation's error, or [`crate::sim::SimError::Cancelled`] once `cancel` is
    /// set.
    pub fn simulate_cancellable(&self, cancel: &AtomicBool) -> Result<SimResult, crate::Error> {
        let mut controller = self.controller.clone();
        simulate_cancellable(&self.config, &mut controller, cancel).map_err(crate::Error::from)
    }

    /// The controller's name: `ptsmc` or `lyapunov`.
    #[must_use]
    pub fn controller_kind(&self) -> &'static str {
        self.controller.kind()
    }

    /// The PTSMC's predefined time `T1 + T2`, s (`None` for the Lyapunov law).
    #[must_use]
    pub fn guarantee_time_s(&self) -> Option<f64> {
        self.controller.guarantee_time_s()
    }
}

impl Scenario {
    /// Parses and validates a scenario ([`Loaded::from_text`], keeping only the spec).
    /// Syntax, type and unknown-key errors, and the range errors found by building it
    /// ([`Scenario::build`]), come with their line and column in `text`.
    ///
    /// # Errors
    /// [`ScenarioError`] for the first problem found.
    pub fn from_toml_str(text: &str) -> Result<Self, ScenarioError> {
        Loaded::from_text(text, "", "").map(|l| l.scenario)
    }

    /// Validates a scenario given as a TOML table ([`Loaded::from_table`], keeping only
    /// the spec); errors carry the key path but no location.
    ///
    /// # Errors
    /// As [`Scenario::from_toml_str`].
    pub fn from_toml_table(table: &toml::Table) -> Result<Self, ScenarioError> {
        Loaded::from_table(table.clone(), "", "").map(|l| l.scenario)
    }

    /// The scenario as a TOML table with every key the spec holds (defaults included;
    /// keys whose default is computed are absent unless given).
    ///
    /// # Errors
    /// [`ScenarioError`] if the spec cannot be written as TOML (not expected).
    pub fn to_table(&self) -> Result<toml::Table, ScenarioError> {
        toml::Table::try_from(self).map_err(|e| {
            ScenarioError::new(ErrorKind::WrongType, "", format!("not a TOML table: {e}"))
        })
    }

    /// The scenario as TOML text ([`Scenario::to_table`]); [`Scenario::from_toml_str`] reads
    /// it back to an equal scenario.
    ///
    /// # Errors
    /// As [`Scenario::to_table`].
    pub fn to_toml_string(&self) -> Result<String, ScenarioError> {
        toml::to_string(&self.to_table()?).map_err(|e| {
            ScenarioError::new(ErrorKind::WrongType, "", format!("not a TOML table: {e}"))
        })
    }
}
