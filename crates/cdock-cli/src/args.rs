//! Command-line arguments (clap derive; the doc comments are the `--help` text).

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

/// Exit codes, shown at the end of `--help` (and in docs/cli.md).
pub const EXIT_CODES_HELP: &str = "\
Exit codes:
  0  the command completed (for `run`: the run completed, docked or not)
  1  internal failure: the simulation could not be completed (e.g. a controller
     overflow or an orbit driven open), or results could not be written
  2  invalid input: a bad scenario or sweep file, a missing file, bad arguments
  130, 143  `run`, `sweep` or `design` stopped by SIGINT (Ctrl-C) or SIGTERM; no results written";

/// Coulomb-assisted staged docking: run, check, sweep and plot scenarios.
///
/// A scenario is a TOML file (reference of every key: `cdock keys`, docs/scenario.md).
/// Without a file, `cdock run` runs the built-in demo: the paper's hybrid docking
/// (scenarios/hybrid.toml: allocated Coulomb force, electron gun and electrosprays,
/// staging; docs/model.md sections 10-12).
#[derive(Debug, Parser)]
#[command(name = "cdock", version, after_help = EXIT_CODES_HELP)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a scenario and write its results folder (timeseries.csv, summary.json,
    /// scenario.toml; figures with --plot).
    #[command(after_help = EXIT_CODES_HELP)]
    Run(RunArgs),
    /// Validate a scenario file without running it.
    #[command(after_help = EXIT_CODES_HELP)]
    Check(CheckArgs),
    /// Run a Monte Carlo or grid sweep over scenario parameters, in parallel (cases.csv,
    /// stats.json; the dispersion figures with --plot).
    #[command(after_help = EXIT_CODES_HELP)]
    Sweep(SweepArgs),
    /// Find the shortest predefined-time horizon T1 + T2 (at a given T1 : T2) for which
    /// the guarantee holds over a sweep's cases at a target fraction with a confidence
    /// (design.json).
    ///
    /// Settings: the sweep file's [design] table (docs/cli.md): ratio (T1 / T2; default
    /// the base's), target (0.9973), confidence (0.9), horizon_min_s and horizon_max_s
    /// (a quarter of and 4 times the base's T1 + T2), scan_points (8), tolerance_s (600).
    /// Every horizon runs the same cases with the same draws, only T1 and T2 set. The
    /// held count need not grow with the horizon, so the scan goes up the grid to the
    /// first horizon that passes (its lower confidence bound on the held rate,
    /// Clopper-Pearson, at least the target), bisects between it and the grid point below to the tolerance, and
    /// reports that bracket: the horizon found (evaluated, passes) and the largest
    /// evaluated horizon below it (fails). A sweep with fewer cases than the target can
    /// ever be shown with is refused (99.73 % at 90 % needs 852).
    #[command(after_help = EXIT_CODES_HELP)]
    Design(DesignArgs),
    /// Draw the figures (PNG and SVG) of a results folder written by `cdock run`.
    #[command(after_help = EXIT_CODES_HELP)]
    Plot(PlotArgs),
    /// Print the reference of every scenario key (type, unit, default, allowed range) as
    /// Markdown: the generated part of docs/scenario.md.
    Keys,
    /// Export what a scenario defines for another program (`cdock export onboard`: the
    /// onboard library's configuration as a C initialiser).
    #[command(after_help = EXIT_CODES_HELP)]
    Export(ExportArgs),
}

/// `cdock export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// What to export.
    #[command(subcommand)]
    pub what: ExportWhat,
}

/// What `cdock export` writes.
#[derive(Debug, Subcommand)]
pub enum ExportWhat {
    /// The scenario's onboard configuration (crates/cdock-onboard) as a C initialiser,
    /// `static const cdock_config CDOCK_CONFIG = {...};`, every double exact (C99
    /// hexadecimal literals), headed by a comment naming the scenario. The scenario must
    /// have allocated actuation (`[actuator] limit = "allocated"`), the PTSMC controller,
    /// the active-set allocator and no `plan = "truth"` plasma.
    #[command(after_help = EXIT_CODES_HELP)]
    Onboard(ExportOnboardArgs),
}

/// `cdock export onboard`.
#[derive(Debug, Args)]
pub struct ExportOnboardArgs {
    /// Scenario file (TOML).
    pub scenario: PathBuf,
    /// Write the initialiser to FILE (atomically: complete or absent) instead of stdout.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// `cdock run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scenario file (TOML), or a sweep file with --case. Default: the built-in demo, the
    /// hybrid docking (scenarios/hybrid.toml; the per-axis idealisation is
    /// scenarios/per_axis.toml).
    pub scenario: Option<PathBuf>,
    /// Results folder. Default: results/<scenario name>; for a sweep case
    /// results/<sweep name>-case-<N>.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Run case N (from 0) of the sweep file alone, with its full time series: the
    /// scenario `cdock sweep` runs for that case, whose results equal its row of
    /// cases.csv; scenario.toml is that case's scenario.
    #[arg(long, value_name = "N")]
    pub case: Option<u64>,
    /// Also draw the figures into the results folder.
    #[arg(long)]
    pub plot: bool,
}

/// `cdock check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Scenario file (TOML), or a sweep file (checked as a sweep: its parameters, base
    /// scenario and case count).
    pub scenario: PathBuf,
}

/// `cdock sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Sweep file (TOML): a base scenario and the parameters to vary (see docs/cli.md).
    pub sweep: PathBuf,
    /// Results folder. Default: results/<sweep name>.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Worker threads, 1 to 1024 (default: one per core). The results do not depend on
    /// it.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub threads: Option<u32>,
    /// Also draw the dispersion figures into the results folder: histograms of the
    /// docking time and the propellant, time against propellant by outcome, the
    /// distribution of the closest approach, the saturated fraction per case.
    #[arg(long)]
    pub plot: bool,
}

/// `cdock design`.
#[derive(Debug, Args)]
pub struct DesignArgs {
    /// Sweep file (TOML) with an optional [design] table (see docs/cli.md).
    pub sweep: PathBuf,
    /// Results folder. Default: results/<sweep name>-design.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Worker threads, 1 to 1024 (default: one per core). The results do not depend on
    /// it.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub threads: Option<u32>,
}

/// `cdock plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// Results folder written by `cdock run`.
    pub results: PathBuf,
}
