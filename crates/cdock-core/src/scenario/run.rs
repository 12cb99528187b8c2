//! Running a scenario in one call: build it, simulate it ([`Built::simulate`]), keep both
//! for the report. The CLI and the Python package hold a [`super::Loaded`] instead, which
//! runs its kept build ([`super::Loaded::run`]): the same simulation, bit for bit.

use core::fmt;

use super::output::RunReport;
use super::{Built, Scenario, ScenarioError};
use crate::sim::SimResult;

/// Why a scenario produced no run.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum RunError {
    /// The scenario does not validate (in a sweep: an `invalid` case).
    Scenario(ScenarioError),
    /// The simulation could not be completed (in a sweep: a `failed` case).
    Simulation(crate::Error),
}

impl fmt::Display for RunError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Scenario(e) => write!(f, "{}", e.describe()),
            Self::Simulation(e) => write!(f, "the simulation failed: {e}"),
        }
    }
}

impl std::error::Error for RunError {}

/// A completed run: what was built and what came out.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// The runtime objects the scenario built (the controller as it was before the run).
    pub built: Built,
    /// The time series and the summary.
    pub result: SimResult,
}

impl Run {
    /// The run report (`summary.json`) of this run, for a scenario `name` from `source`.
    #[must_use]
    pub fn report(&self, name: &str, source: &str) -> RunReport {
        RunReport::new(name, source, &self.built, &self.result)
    }
}

impl Scenario {
    /// Builds and simulates the scenario. The same scenario always gives the same run, bit
    /// for bit (no global state, no randomness outside the seeded disturbances).
    ///
    /// # Errors
    /// [`RunError::Scenario`] if it does not build; [`RunError::Simulation`] if the run
    /// fails (for instance a controller overflow or an orbit driven open).
    pub fn run(&self) -> Result<Run, RunError> {
        let built = self.build().map_err(RunError::Scenario)?;
        let result = built.simulate().map_err(RunError::Simulation)?;
        Ok(Run { built, result })
    }
}
