//! `cdock keys`: the reference of every scenario key, generated from the code.

use crate::error::CliError;

/// Prints the Markdown reference (what docs/scenario.md has between its `BEGIN GENERATED`
/// and `END GENERATED` markers; a test checks the page against it).
pub fn keys() -> Result<(), CliError> {
    print!("{}", cdock_core::scenario::spec::reference_markdown());
    Ok(())
}
