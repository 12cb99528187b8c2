//! Reading scenario and sweep files (the core does no file I/O): a scenario is loaded
//! (parsed, validated and built once) by the core's [`Loaded`], a sweep file by the core's
//! [`Sweep::parse`].

use std::path::Path;

use cdock_core::check::names::check_folder_name;
use cdock_core::scenario::{BUILTIN_LABEL, BUILTIN_TOML, Loaded, Location, Sweep};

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
    let text = match path {
        Some(p) => read_text(p)?,
        None => BUILTIN_TOML.to_owned(),
    };
    load_text(path, &text)
}

/// [`load`] of the text already read from `path` (`None`: the built-in demo's).
pub fn load_text(path: Option<&Path>, text: &str) -> Result<Loaded, CliError> {
    let (label, stem) = match path {
        Some(p) => (p.display().to_string(), file_stem(p, "scenario")),
        None => (BUILTIN_LABEL.to_owned(), Ok("hybrid".to_owned())),
    };
    let default_name = stem.clone().unwrap_or_else(|lossy| lossy);
    let loaded = Loaded::from_text(text, label.as_str(), default_name)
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

/// Whether `text` is a sweep file: TOML with a `[sweep]` table (no scenario has one).
pub fn is_sweep_file(text: &str) -> bool {
    toml::de::DeTable::parse(text).is_ok_and(|doc| {
        doc.get_ref()
            .get("sweep")
            .is_some_and(|v| v.get_ref().is_table())
    })
}

/// Reads and validates the sweep file at `path` (its `sweep.base` relative to it), whose
/// name (its `name` key, else the file's stem) must name a results folder; returns the
/// sweep and its number of cases. Errors are bad input (exit 2), located in the file.
pub fn load_sweep(path: &Path) -> Result<(Sweep, usize), CliError> {
    let text = read_text(path)?;
    load_sweep_text(path, &text)
}

/// [`load_sweep`] of the text already read from `path`.
pub fn load_sweep_text(path: &Path, text: &str) -> Result<(Sweep, usize), CliError> {
    let label = path.display().to_string();
    let dir = path.parent().unwrap_or(Path::new("."));
    let stem = file_stem(path, "sweep");
    let default_name = stem.clone().unwrap_or_else(|lossy| lossy);
    let sweep = Sweep::parse(text, &label, &default_name, |base| {
        let p = dir.join(base);
        let t = read_text(&p).map_err(|e| e.to_string())?;
        Ok((t, p.display().to_string()))
    })
    .map_err(|e| CliError::Input(e.display_in(&label)))?;
    if stem.is_err() && name_span(text).is_none() {
        return Err(non_utf8_stem(&label, "set `name` in [sweep]"));
    }
    check_sweep_name(text, &label, &sweep.name)?;
    let n = sweep
        .case_count()
        .ok_or_else(|| CliError::Input(format!("{label}: error: too many cases")))?;
    Ok((sweep, n))
}

/// The sweep's name (its `name` key, else the file's stem) names the results folder: one
/// folder name ([`check_folder_name`]); the error names the key and where it is.
fn check_sweep_name(text: &str, label: &str, name: &str) -> Result<(), CliError> {
    let Err(e) = check_folder_name(name) else {
        return Ok(());
    };
    Err(CliError::Input(match name_span(text) {
        Some(s) => {
            let at = Location::in_text(text, s);
            format!(
                "{label}:{}:{}: error: key `sweep.name`: {e}",
                at.line, at.column
            )
        }
        None => format!(
            "{label}: error: the file name's stem names the results folder: {e}; set `name` \
             in [sweep] or rename the file"
        ),
    }))
}

/// Where the key `sweep.name` stands in the sweep file `text`, if it is set.
fn name_span(text: &str) -> Option<std::ops::Range<usize>> {
    toml::de::DeTable::parse(text).ok().and_then(|doc| {
        let sweep = doc.get_ref().get("sweep")?.get_ref().as_table()?;
        Some(sweep.get("name")?.span())
    })
}
