//! Reading scenario files (the core does no file I/O): a scenario is loaded (parsed,
//! validated and built once) by the core's [`Loaded`].

use std::path::Path;

use cdock_core::check::names::check_folder_name;
use cdock_core::scenario::{BUILTIN_LABEL, BUILTIN_TOML, Loaded};

use crate::error::CliError;

/// Reads a file's text; a missing or unreadable file is bad input (exit 2).
pub fn read_text(path: &Path) -> Result<String, CliError> {
    std::fs::read_to_string(path)
        .map_err(|e| CliError::Input(format!("{}: error: cannot read file: {e}", path.display())))
}

/// The stem of `path`, the default name of its results folder (`fallback` for a path
/// without one); `Err` with its lossy form where it is not valid UTF-8 (converted, two
/// names that differ in their invalid bytes would name one folder).
pub fn file_stem(path: &Path, fallback: &str) -> Result<String, String> {
    match path.file_stem() {
        None => Ok(fallback.to_owned()),
        Some(s) => s
            .to_str()
            .map(str::to_owned)
            .ok_or_else(|| s.to_string_lossy().into_owned()),
    }
}

/// The refusal of a stem that is not valid UTF-8 where it would name the results folder;
/// `set` says how to name it instead.
pub fn non_utf8_stem(label: &str, set: &str) -> CliError {
    CliError::Input(format!(
        "{label}: error: the file name's stem names the results folder and is not valid \
         UTF-8; {set} or rename the file"
    ))
}

/// Loads the scenario at `path`, or for `None` the built-in demo: the hybrid docking,
/// `scenarios/hybrid.toml` embedded in the binary. Its label is the path as given (or
/// `<built-in demo>`), its default name the file's stem (`hybrid` for the built-in, which
/// is `scenarios/hybrid.toml` and names itself so). Prints the build's warnings on stderr
/// (`label: warning: ...`).
pub fn load(path: Option<&Path>) -> Result<Loaded, CliError> {
    let (text, label, stem) = match path {
        Some(p) => (
            read_text(p)?,
            p.display().to_string(),
            file_stem(p, "scenario"),
        ),
        None => (
            BUILTIN_TOML.to_owned(),
            BUILTIN_LABEL.to_owned(),
            Ok("hybrid".to_owned()),
        ),
    };
    let default_name = stem.clone().unwrap_or_else(|lossy| lossy);
    let loaded = Loaded::from_text(&text, label.as_str(), default_name)
        .map_err(|e| CliError::scenario(&label, &e))?;
    // Without a `name` key the stem names the results folder: one folder name, never `..`
    // (from `...toml`), never converted from bytes that are not UTF-8, and not longer
    // than a file system allows.
    if loaded.scenario.name.is_none() {
        let stem = stem.map_err(|_| non_utf8_stem(&label, "set the key `name` in the file"))?;
        check_folder_name(&stem).map_err(|e| {
            CliError::Input(format!(
                "{label}: error: the file name's stem names the results folder: {e}; set the \
                 key `name` in the file or rename it"
            ))
        })?;
    }
    for w in &loaded.built.warnings {
        eprintln!("{label}: warning: {w}");
    }
    Ok(loaded)
}
