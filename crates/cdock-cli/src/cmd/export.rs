//! `cdock export onboard`: a scenario's configuration of the onboard C library
//! (crates/cdock-onboard) as a C initialiser. The conversion and the text are the onboard
//! crate's ([`cdock_onboard::export`]), the ones its tests check against the Rust
//! reference.

use cdock_onboard::export::{c_initialiser, onboard_config};

use crate::args::{ExportArgs, ExportOnboardArgs, ExportWhat};
use crate::error::CliError;
use crate::load::load;
use crate::output::write_atomic;

/// Runs `cdock export WHAT`.
pub fn export(args: &ExportArgs) -> Result<(), CliError> {
    match &args.what {
        ExportWhat::Onboard(a) => onboard(a),
    }
}

/// Loads the scenario, converts it and prints the initialiser (or writes it atomically to
/// `--out`); a scenario the onboard library does not run is bad input (exit 2), naming
/// the key to change.
fn onboard(args: &ExportOnboardArgs) -> Result<(), CliError> {
    let loaded = load(Some(&args.scenario))?;
    let config = onboard_config(&loaded.built, loaded.name())
        .map_err(|e| CliError::Input(format!("{}: error: {e}", loaded.label)))?;
    let text = c_initialiser(&config, loaded.name(), &loaded.label);
    match &args.out {
        Some(path) => write_atomic(path, text.as_bytes()),
        None => {
            print!("{text}");
            Ok(())
        }
    }
}
