//! The CLI's error: which exit code, and the message to print.

use std::path::Path;
use std::process::ExitCode;

use cdock_core::scenario::ScenarioError;

/// Why a command failed.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Bad input: exit code 2.
    #[error("{0}")]
    Input(String),
    /// Internal failure (simulation, I/O of results): exit code 1.
    #[error("{0}")]
    Internal(String),
}

impl CliError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> ExitCode {
        match self {
            Self::Input(_) => ExitCode::from(2),
            Self::Internal(_) => ExitCode::from(1),
        }
    }

    /// An invalid scenario in `file`: `file:line:column: error: key ...`.
    pub fn scenario(file: &str, e: &ScenarioError) -> Self {
        Self::Input(scenario_message(file, e))
    }

    /// An I/O failure while writing results.
    pub fn write(path: &Path, e: impl std::fmt::Display) -> Self {
        Self::Internal(format!("error: cannot write {}: {e}", path.display()))
    }
}

/// `file:line:column: error: key `path`: ...` (without the location if it has none).
pub fn scenario_message(file: &str, e: &ScenarioError) -> String {
    match &e.location {
        Some(l) => format!("{file}:{}:{}: error: {}", l.line, l.column, e.describe()),
        None => format!("{file}: error: {}", e.describe()),
    }
}
