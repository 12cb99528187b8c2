//! End-to-end tests of the `cdock` binary: results files, example scenarios, error
//! messages and exit codes, sweep determinism across thread counts, atomic writes under
//! SIGKILL/SIGTERM, and the generated key reference in docs/scenario.md.

#[path = "../common/mod.rs"]
mod shared;

mod case;
mod common;
mod design;
mod dispersion;
mod errors;
mod export;
mod input;
mod late;
mod limits;
mod report;
mod results;
mod runs;
mod signals;
mod sweep;
mod uncertainty;
mod user_files;
