//! The builder of one table of the scenario: the table's settings and its key path
//! (`orbit.classical`, `perturbations.chaser`), with which it names its errors
//! (`orbit.classical.a_m`), so that an error always names the key the file gives. Each
//! table's building is an `impl Builder<'_, ItsSpec>` in the file named for the table.

use crate::param::join;
use crate::scenario::{ErrorKind, ScenarioError};

/// The builder of a table: its settings and its key path, what it reads and names.
#[derive(Debug, Clone, Copy)]
pub(super) struct Builder<'s, S> {
    /// The table's settings as the file gives them (defaults filled in).
    pub spec: &'s S,
    /// The table's key path.
    pub path: &'static str,
}

impl<'s, S> Builder<'s, S> {
    /// The table `spec` at the key path `path`.
    pub(super) fn new(spec: &'s S, path: &'static str) -> Self {
        Self { spec, path }
    }

    /// The key path of `key` in this table.
    pub(super) fn key(&self, key: &str) -> String {
        join(self.path, key)
    }

    /// `e`, a value of the key `key` of this table that its model refuses.
    pub(super) fn out_of_range(&self, key: &str, e: impl Into<crate::Error>) -> ScenarioError {
        ScenarioError::out_of_range(self.key(key), e)
    }

    /// The value of the key `key` of this table refused, with `message`.
    pub(super) fn refuse(&self, key: &str, message: String) -> ScenarioError {
        ScenarioError::new(ErrorKind::OutOfRange, self.key(key), message)
    }

    /// `e`, refused of the table as a whole (its keys together).
    pub(super) fn whole(&self, e: impl Into<crate::Error>) -> ScenarioError {
        ScenarioError::out_of_range(self.path, e)
    }

    /// The key `key` of this table is required (`why`) but absent.
    pub(super) fn missing(&self, key: &str, why: &str) -> ScenarioError {
        ScenarioError::new(
            ErrorKind::MissingKey,
            self.key(key),
            format!("missing: {why}"),
        )
    }

    /// The key `key` of this table conflicts with another (`why`).
    pub(super) fn conflict(&self, key: &str, why: &str) -> ScenarioError {
        ScenarioError::new(ErrorKind::Conflict, self.key(key), why.to_owned())
    }
}
