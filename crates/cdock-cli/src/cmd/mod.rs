//! One file per subcommand.

pub mod case;
pub mod check;
pub mod design;
pub mod export;
pub mod keys;
pub mod plot;
pub mod run;
pub mod sweep;

use crate::args::{Cli, Command};
use crate::error::CliError;

/// Runs the chosen subcommand.
pub fn dispatch(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Run(a) => run::run(&a),
        Command::Check(a) => check::check(&a),
        Command::Sweep(a) => sweep::sweep(&a),
        Command::Design(a) => design::run(&a),
        Command::Plot(a) => plot::plot(&a),
        Command::Keys => keys::keys(),
        Command::Export(a) => export::export(&a),
    }
}
