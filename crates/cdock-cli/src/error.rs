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

    /// An invalid scenario in `file`: `file:line:column: error: key ...` (the core's
    /// [`ScenarioError::display_in`], which the Python package uses too).
    pub fn scenario(file: &str, e: &ScenarioError) -> Self {
        Self::Input(e.display_in(file))
    }

    /// An I/O failure while writing results.
    pub fn write(path: &Path, e: impl std::fmt::Display) -> Self {
        Self::Internal(format!("error: cannot write {}: {e}", path.display()))
    }
}
