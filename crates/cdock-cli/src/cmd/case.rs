//! What `cdock run` runs: a scenario file, the built-in demo, or one case of a sweep file
//! (`cdock run SWEEP.toml --case N`: the scenario `cdock sweep` runs for case `N`, built
//! by the same core code, [`Sweep::case`] and [`Sweep::case_loaded`], so its results equal
//! its row of `cases.csv`).

use std::path::Path;

use cdock_core::check::names::check_folder_name;
use cdock_core::scenario::sweep::Case;
use cdock_core::scenario::{Loaded, Scenario, Sweep};

use crate::args::RunArgs;
use crate::error::CliError;
use crate::load::{is_sweep_file, load, load_sweep_text, load_text, read_text};

/// A scenario ready to run, with the text that `scenario.toml` gets and the default name
/// of its results folder.
pub struct RunInput {
    /// The loaded scenario (for a sweep case: [`Sweep::case_loaded`]).
    pub loaded: Loaded,
    /// The scenario's text: the file's, or the case's scenario written out.
    pub text: String,
    /// `results/<folder>` is the default results folder.
    pub folder: String,
}

/// The scenario `args` name: the built-in demo, a scenario file, or case `--case N` of a
/// sweep file. A sweep file without `--case`, `--case` on a scenario (or the built-in
/// demo) and a case number out of range are refused as bad input (exit 2).
pub fn run_input(args: &RunArgs) -> Result<RunInput, CliError> {
    let Some(path) = args.scenario.as_deref() else {
        if let Some(n) = args.case {
            return Err(CliError::Input(format!(
                "error: --case {n} runs one case of a sweep file: give the file \
                 (`cdock run SWEEP.toml --case {n}`)"
            )));
        }
        return plain(load(None)?);
    };
    let text = read_text(path)?;
    if !is_sweep_file(&text) {
        if let Some(n) = args.case {
            return Err(CliError::Input(format!(
                "{}: error: --case {n} runs one case of a sweep file (a file with a [sweep] \
                 table); this file is a scenario: run it without --case",
                path.display()
            )));
        }
        return plain(load_text(Some(path), &text)?);
    }
    let (sweep, n) = load_sweep_text(path, &text)?;
    let shown = path.display();
    let Some(index) = args.case else {
        return Err(CliError::Input(format!(
            "{shown}: error: this is a sweep file (it has a [sweep] table) of {n} case(s): run \
             them all with `cdock sweep {shown}`, or one with `cdock run {shown} --case N` \
             (N from 0 to {})",
            n.saturating_sub(1)
        )));
    };
    let index = usize::try_from(index)
        .ok()
        .filter(|i| *i < n)
        .ok_or_else(|| {
            CliError::Input(format!(
                "{shown}: error: --case {index}: the sweep has {n} case(s), numbered 0 to {}",
                n.saturating_sub(1)
            ))
        })?;
    sweep_case(&sweep, index, path)
}

fn plain(loaded: Loaded) -> Result<RunInput, CliError> {
    Ok(RunInput {
        text: loaded.text().unwrap_or_default().to_owned(),
        folder: loaded.name().to_owned(),
        loaded,
    })
}

/// Case `index` of `sweep` (read from `path`), loaded as `cdock sweep` loads it, named
/// `PATH case N` in messages and in `summary.json`.
fn sweep_case(sweep: &Sweep, index: usize, path: &Path) -> Result<RunInput, CliError> {
    let label = format!("{} case {index}", path.display());
    let case = sweep.case(index);
    // An invalid case (`invalid` in cases.csv) is bad input here.
    let loaded = sweep
        .case_loaded(&case, &label)
        .map_err(|e| CliError::scenario(&label, &e))?;
    for w in &loaded.built.warnings {
        eprintln!("{label}: warning: {w}");
    }
    let folder = format!("{}-case-{index}", sweep.name);
    check_folder_name(&folder).map_err(|e| {
        CliError::Input(format!(
            "{label}: error: the default results folder `{folder}` is not a folder name: {e}; \
             give --out"
        ))
    })?;
    let text = case_text(sweep, &case, &loaded, path)?;
    Ok(RunInput {
        loaded,
        text,
        folder,
    })
}

/// The case's scenario as TOML text that `cdock run` reads back to the same scenario (its
/// `name` written out: the name the case ran under); checked by reading it back.
fn case_text(sweep: &Sweep, case: &Case, loaded: &Loaded, path: &Path) -> Result<String, CliError> {
    let mut table = sweep.case_table(case);
    let name = loaded.name().to_owned();
    table
        .entry("name")
        .or_insert_with(|| toml::Value::String(name.clone()));
    let internal = |why: String| {
        CliError::Internal(format!(
            "{} case {}: error: the case's scenario cannot be written as TOML that reads back \
             to it: {why}",
            path.display(),
            case.index
        ))
    };
    let body = toml::to_string(&table).map_err(|e| internal(e.to_string()))?;
    let text = format!(
        "# Case {} of the sweep `{}` ({}): its base scenario with the case's parameter \
         values set.\n# `cdock run` of this file runs the scenario of `cdock run {} --case {}`.\n\n{body}",
        case.index,
        sweep.name,
        path.display(),
        path.display(),
        case.index
    );
    let back: Scenario = toml::from_str(&text).map_err(|e| internal(e.to_string()))?;
    let mut ran = loaded.scenario.clone();
    ran.name = Some(name);
    if back != ran {
        return Err(internal("a value reads back differently".to_owned()));
    }
    Ok(text)
}
