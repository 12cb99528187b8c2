//! The scenario layer (`cdock_core::scenario`, feature `scenario`): the key docs, the
//! diagnostics, loading and overrides, results files, the runner and sweeps, the plasma,
//! the free target, and contact ending a run.
#![cfg(feature = "scenario")]

mod contact;
mod error;
mod input;
mod late;
mod load;
mod names;
mod output;
mod paths;
mod plasma;
mod plasma_property;
mod reaction;
mod runner;
mod spec;
mod sweep;
