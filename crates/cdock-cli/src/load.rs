//! Reading scenario files (the core does no file I/O).

use std::path::Path;

use cdock_core::scenario::{BUILTIN_LABEL, BUILTIN_TOML, Built, Scenario, ScenarioError};

use crate::error::CliError;

/// A parsed and validated scenario with where it came from.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The scenario.
    pub scenario: Scenario,
    /// The TOML text it was read from.
    pub text: String,
    /// How to name it in messages: the path as given, or `<built-in demo>`.
    pub label: String,
    /// Its name: `name` in the file, else the file's stem (`hybrid` for the built-in,
    /// which is `scenarios/hybrid.toml` and names itself so).
    pub name: String,
}

impl Loaded {
    /// A scenario error of this scenario, located in its text (`label:line:column`).
    pub fn error(&self, e: ScenarioError) -> CliError {
        CliError::scenario(&self.label, &e.located_in(&self.text))
    }

    /// Builds the scenario and prints its warnings on stderr (`label: warning: ...`).
    ///
    /// # Errors
    /// The build's error, as [`Loaded::error`].
    pub fn build(&self) -> Result<Built, CliError> {
        let built = self.scenario.build().map_err(|e| self.error(e))?;
        for w in &built.warnings {
            eprintln!("{}: warning: {w}", self.label);
        }
        Ok(built)
    }
}

/// Reads a file's text; a missing or unreadable file is bad input (exit 2).
pub fn read_text(path: &Path) -> Result<String, CliError> {
    std::fs::read_to_string(path)
        .map_err(|e| CliError::Input(format!("{}: error: cannot read file: {e}", path.display())))
}

/// Loads the scenario at `path`, or for `None` the built-in demo: the hybrid docking,
/// `scenarios/hybrid.toml` embedded in the binary.
pub fn load(path: Option<&Path>) -> Result<Loaded, CliError> {
    let (text, label, stem) = match path {
        Some(p) => (
            read_text(p)?,
            p.display().to_string(),
            p.file_stem().map_or_else(
                || "scenario".to_owned(),
                |s| s.to_string_lossy().into_owned(),
            ),
        ),
        None => (
            BUILTIN_TOML.to_owned(),
            BUILTIN_LABEL.to_owned(),
            "hybrid".to_owned(),
        ),
    };
    let scenario = Scenario::from_toml_str(&text).map_err(|e| CliError::scenario(&label, &e))?;
    let name = scenario.name.clone().unwrap_or(stem);
    Ok(Loaded {
        scenario,
        text,
        label,
        name,
    })
}
