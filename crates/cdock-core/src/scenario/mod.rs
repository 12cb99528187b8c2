//! The scenario file format (feature `scenario`): one TOML parser and validator shared by
//! the CLI and the Python package.
//!
//! - [`spec`]: the serde types (every table `deny_unknown_fields`, defaults = the MODEL.md
//!   section 12 demo with the per-axis authority, [`PER_AXIS_TOML`]) and the documentation
//!   of every key ([`spec::tables`]).
//! - [`build`]: the validated runtime objects: [`crate::sim::SimConfig`] and an
//!   [`crate::control::AnyController`], with a pre-flight check of the initial demand
//!   against the actuator authority.
//! - [`paths`]: parameter paths (`controller.ptsmc.t1_s`, `chaser.offset_lvlh_m[1]`) and
//!   [`Scenario::with_overrides`].
//! - [`sweep`]: the sweep file and its cases (per-case seeds from the case index).
//! - [`run`]: [`Scenario::run`], the one way every front end runs a case.
//! - [`output`]: the results as files: `timeseries.csv` text and the run report
//!   (`summary.json`).
//!
//! The CLI and the Python package both sit on this layer and never on each other.
//!
//! [`Scenario::from_toml_str`] parses and validates; every error is a [`ScenarioError`]
//! that names the line and column, the key path, what was expected (type, unit, allowed
//! range) and, for an unknown key, the nearest valid one. No file I/O happens here: the
//! caller reads the file and passes its text.
//!
//! ```
//! use cdock_core::scenario::{Scenario, PER_AXIS_TOML};
//! let scenario = Scenario::from_toml_str(PER_AXIS_TOML).unwrap();
//! let built = scenario.build().unwrap();
//! assert_eq!(built.config.control_period_s, 1.0);
//!
//! let err = Scenario::from_toml_str("[orbit.classical]\ninclinaton_deg = 5.0\n").unwrap_err();
//! assert_eq!(err.path, "orbit.classical.inclinaton_deg");
//! assert_eq!(err.suggestion.as_deref(), Some("inclination_deg"));
//! assert_eq!(err.location.as_ref().map(|l| (l.line, l.column)), Some((2, 1)));
//! ```

pub mod build;
pub mod output;
pub mod paths;
pub mod run;
pub mod spec;
pub mod sweep;

use core::ops::Range;

pub use build::{AuthorityCheck, Built};
pub use output::{RunReport, fmt_f64, run_warnings, timeseries_csv, timeseries_header};
pub use run::{Run, RunError};
pub use spec::Scenario;
pub use sweep::{Sweep, SweepError};

/// The built-in scenario: `cdock run` without a file, Python's `cdock.run_demo()` and a
/// sweep without a base run it. It is `scenarios/hybrid.toml`, the paper's hybrid docking
/// (allocated Coulomb force with a gun and six bipolar electrosprays, staging); building
/// it gives exactly [`crate::demo::hybrid`].
pub const BUILTIN_TOML: &str = include_str!("../../../../scenarios/hybrid.toml");

/// The MODEL.md section 12 demo with the per-axis idealised authority of one boosted
/// emitter (`scenarios/per_axis.toml`, every key at its default); building it gives
/// exactly [`crate::demo::demo`].
pub const PER_AXIS_TOML: &str = include_str!("../../../../scenarios/per_axis.toml");

/// How the CLI and the Python package name the built-in scenario's source.
pub const BUILTIN_LABEL: &str = "<built-in demo>";

/// What kind of problem a [`ScenarioError`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum ErrorKind {
    /// Not valid TOML.
    Syntax,
    /// A key that no table has.
    UnknownKey,
    /// A value of the wrong type (or an unknown choice for a string key).
    WrongType,
    /// A required key is missing.
    MissingKey,
    /// A value outside its allowed range (the core's validation).
    OutOfRange,
    /// Keys that exclude each other, or a key that another key's choice requires.
    Conflict,
}

/// Line and column (1-based, columns in characters) of the offending text, with its byte
/// span.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// Line, from 1.
    pub line: usize,
    /// Column, from 1, in characters.
    pub column: usize,
    /// Byte range in the text.
    pub span: Range<usize>,
}

impl Location {
    /// The location of byte offset `span.start` in `text`.
    #[must_use]
    pub fn in_text(text: &str, span: Range<usize>) -> Self {
        let start = span.start.min(text.len());
        let before = text.get(..start).unwrap_or(text);
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let column = before.get(line_start..).map_or(0, |s| s.chars().count()) + 1;
        Self { line, column, span }
    }
}

/// An invalid scenario: where, which key, what is wrong and what was expected. The
/// details are boxed (the error stays one pointer wide in `Result`s) and read through
/// `Deref`: `err.path`, `err.location`, ...
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioError(Box<ErrorDetail>);

/// The details of a [`ScenarioError`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct ErrorDetail {
    /// What kind of problem.
    pub kind: ErrorKind,
    /// Dotted key path (`orbit.classical.e`); empty when the error is not about one key.
    pub path: String,
    /// Where in the text, when the scenario came from text and the place exists there.
    pub location: Option<Location>,
    /// What is wrong.
    pub message: String,
    /// What was expected: type, unit and allowed range.
    pub expected: Option<String>,
    /// The nearest valid key or choice, for a misspelt one.
    pub suggestion: Option<String>,
    /// The core's validation error behind an out-of-range value.
    pub source: Option<crate::Error>,
}

impl core::ops::Deref for ScenarioError {
    type Target = ErrorDetail;
    fn deref(&self) -> &ErrorDetail {
        &self.0
    }
}

impl core::ops::DerefMut for ScenarioError {
    fn deref_mut(&mut self) -> &mut ErrorDetail {
        &mut self.0
    }
}

impl std::error::Error for ScenarioError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.0
            .source
            .as_ref()
            .map(|e| e as &(dyn std::error::Error + 'static))
    }
}

impl core::fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        if let Some(l) = &self.location {
            write!(f, "{}:{}: ", l.line, l.column)?;
        }
        f.write_str(&self.describe())
    }
}

impl ScenarioError {
    /// An error about `path` without a location.
    #[must_use]
    pub fn new(kind: ErrorKind, path: impl Into<String>, message: impl Into<String>) -> Self {
        let path = path.into();
        Self(Box::new(ErrorDetail {
            kind,
            expected: spec::expected_text(&path),
            path,
            location: None,
            message: message.into(),
            suggestion: None,
            source: None,
        }))
    }

    /// An out-of-range value at `path`, explained by the core's error `source`.
    #[must_use]
    pub fn out_of_range(path: impl Into<String>, source: impl Into<crate::Error>) -> Self {
        let source = source.into();
        let mut e = Self::new(ErrorKind::OutOfRange, path, source.to_string());
        e.source = Some(source);
        e
    }

    /// The error without its location: `key `path`: message (expected ...); did you mean
    /// `...`?`.
    #[must_use]
    pub fn describe(&self) -> String {
        let mut s = String::new();
        if !self.path.is_empty() {
            s.push_str(&format!("key `{}`: ", self.path));
        }
        s.push_str(&self.message);
        if let Some(e) = &self.expected {
            s.push_str(&format!(" (expected {e})"));
        }
        if let Some(sugg) = &self.suggestion {
            s.push_str(&format!("; did you mean `{sugg}`?"));
        }
        s
    }

    /// The error as the CLI prints it: `file:line:column: error: key `path`: ...` (without
    /// the line and column if it has no location); `file` names the scenario's source.
    #[must_use]
    pub fn display_in(&self, file: &str) -> String {
        match &self.location {
            Some(l) => format!("{file}:{}:{}: error: {}", l.line, l.column, self.describe()),
            None => format!("{file}: error: {}", self.describe()),
        }
    }

    /// Fills the location from `text` (the TOML the scenario came from) by finding the
    /// key path in it: the value of the key if present, else its nearest table.
    #[must_use]
    pub fn located_in(mut self, text: &str) -> Self {
        if self.location.is_none() {
            if let Ok(doc) = toml::de::DeTable::parse(text) {
                let span = span_of_path(doc.get_ref(), &self.path);
                self.location = span.map(|s| Location::in_text(text, s));
            }
        }
        self
    }
}

impl Scenario {
    /// Parses and validates a scenario. Syntax, type and unknown-key errors, and the
    /// range errors found by building it ([`Scenario::build`]), come with their line and
    /// column in `text`.
    ///
    /// # Errors
    /// [`ScenarioError`] for the first problem found.
    pub fn from_toml_str(text: &str) -> Result<Self, ScenarioError> {
        let doc = toml::de::DeTable::parse(text).map_err(|e| {
            let mut err = ScenarioError::new(ErrorKind::Syntax, "", first_line(e.message()));
            err.location = e.span().map(|s| Location::in_text(text, s));
            err
        })?;
        let scenario: Self =
            toml::from_str(text).map_err(|e| serde_error(text, doc.get_ref(), &e))?;
        scenario.build().map_err(|e| e.located_in(text))?;
        Ok(scenario)
    }

    /// Validates a scenario given as a TOML table (for programmatic edits, sweeps and
    /// Python dicts); errors carry the key path but no location.
    ///
    /// # Errors
    /// As [`Scenario::from_toml_str`].
    pub fn from_toml_table(table: &toml::Table) -> Result<Self, ScenarioError> {
        let text = toml::to_string(table).map_err(|e| {
            ScenarioError::new(
                ErrorKind::WrongType,
                "",
                format!("not a scenario table: {e}"),
            )
        })?;
        Self::from_toml_str(&text).map_err(|mut e| {
            e.location = None;
            e
        })
    }
}

fn first_line(message: &str) -> String {
    message.lines().next().unwrap_or(message).trim().to_owned()
}

/// Turns a serde error of the toml deserializer into a [`ScenarioError`] with the key path
/// (found from the error's span), expectations and suggestions.
fn serde_error(text: &str, doc: &toml::de::DeTable<'_>, e: &toml::de::Error) -> ScenarioError {
    let message = first_line(e.message());
    let span = e.span();
    let mut path = span
        .as_ref()
        .map(|s| path_at(doc, s.start))
        .unwrap_or_default();
    let mut kind = ErrorKind::WrongType;
    let mut suggestion = None;
    if let Some(name) = between(&message, "unknown field `", "`") {
        kind = ErrorKind::UnknownKey;
        // The span is the key itself: the path found ends with it, its parent is the table.
        let parent = match path.rsplit_once('.') {
            Some((p, last)) if last == name => p.to_owned(),
            None if path == name => String::new(),
            _ => path.clone(),
        };
        suggestion = nearest_key(&parent, &name);
        path = join(&parent, &name);
    } else if let Some(name) = between(&message, "missing field `", "`") {
        kind = ErrorKind::MissingKey;
        path = join(&path, &name);
    } else if let Some(variant) = between(&message, "unknown variant `", "`") {
        let choices = backticked(message.split_once("expected").map_or("", |(_, r)| r));
        suggestion = nearest(&variant, choices.iter().map(String::as_str)).map(str::to_owned);
    }
    let mut err = ScenarioError::new(kind, path, message);
    if kind == ErrorKind::UnknownKey {
        // serde lists every valid key; keep the list, in words.
        if let Some((_, list)) = err.message.split_once(", expected ") {
            err.message = format!("unknown key (valid here: {list})");
        }
    } else if err.expected.is_some() {
        // The documented expectation (type, unit, range) replaces serde's Rust type.
        if let Some((head, _)) = err.message.split_once(", expected ") {
            err.message = head.to_owned();
        }
    }
    err.suggestion = suggestion;
    err.location = span.map(|s| Location::in_text(text, s));
    err
}

fn join(parent: &str, name: &str) -> String {
    if parent.is_empty() {
        name.to_owned()
    } else {
        format!("{parent}.{name}")
    }
}

/// The text between the first `open` and the following `close`.
fn between(s: &str, open: &str, close: &str) -> Option<String> {
    let (_, rest) = s.split_once(open)?;
    let (inner, _) = rest.split_once(close)?;
    Some(inner.to_owned())
}

/// Every `` `quoted` `` word of `s`.
fn backticked(s: &str) -> Vec<String> {
    s.split('`').skip(1).step_by(2).map(str::to_owned).collect()
}

/// The candidate closest to `word` (normalised Damerau-Levenshtein similarity >= 0.6,
/// or a prefix/suffix match).
fn nearest<'a>(word: &str, candidates: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    let mut best: Option<(&str, f64)> = None;
    for c in candidates {
        let mut score = strsim::normalized_damerau_levenshtein(word, c);
        // A prefix is most likely a key with its unit suffix left out (`t1` for `t1_s`).
        if word.len() >= 2 && c.starts_with(word) {
            score = score.max(0.9);
        } else if word.starts_with(c) {
            score = score.max(0.6);
        }
        if score >= 0.6 && best.is_none_or(|(_, s)| score > s) {
            best = Some((c, score));
        }
    }
    best.map(|(c, _)| c)
}

/// The valid key or sub-table of table `parent` nearest to `name`.
#[must_use]
pub fn nearest_key(parent: &str, name: &str) -> Option<String> {
    let t = spec::table(parent)?;
    let names = t
        .fields
        .iter()
        .map(|k| k.key)
        .chain(t.tables.iter().copied());
    nearest(name, names).map(str::to_owned)
}

/// Every documented key path (`orbit.classical.e`, ...), tables excluded.
#[must_use]
pub fn all_key_paths() -> Vec<String> {
    spec::tables()
        .iter()
        .flat_map(|t| t.fields.iter().map(move |k| join(&t.path, k.key)))
        .collect()
}

/// The documented key path nearest to `path` (for sweep parameters and other tools).
#[must_use]
pub fn nearest_key_path(path: &str) -> Option<String> {
    // Within the table first (when it exists), then among every key path.
    let (parent, name) = path.rsplit_once('.').unwrap_or(("", path));
    if let Some(k) = nearest_key(parent, name) {
        return Some(join(parent, &k));
    }
    let all = all_key_paths();
    nearest(path, all.iter().map(String::as_str)).map(str::to_owned)
}

/// The dotted key path of the innermost key whose key or value contains byte `offset`
/// (tables defined by a `[header]` have only the header as their span, so every table is
/// searched, children first).
fn path_at(doc: &toml::de::DeTable<'_>, offset: usize) -> String {
    find_path(doc, offset, "").unwrap_or_default()
}

fn find_path(table: &toml::de::DeTable<'_>, offset: usize, prefix: &str) -> Option<String> {
    for (k, v) in table.iter() {
        let path = join(prefix, k.get_ref());
        if let Some(t) = v.get_ref().as_table() {
            if let Some(p) = find_path(t, offset, &path) {
                return Some(p);
            }
        }
        if let Some(a) = v.get_ref().as_array() {
            for (i, item) in a.iter().enumerate() {
                if let Some(t) = item.get_ref().as_table() {
                    let item_path = format!("{path}[{i}]");
                    if let Some(p) = find_path(t, offset, &item_path) {
                        return Some(p);
                    }
                    if item.span().contains(&offset) {
                        return Some(item_path);
                    }
                }
            }
        }
        let vs = v.span();
        if k.span().contains(&offset)
            || vs.contains(&offset)
            || (vs.end == offset && vs.start < vs.end)
        {
            return Some(path);
        }
    }
    None
}

/// The span of the value at dotted `path` in `doc`, or of the deepest existing part of it
/// (its key, or its table's header).
fn span_of_path(doc: &toml::de::DeTable<'_>, path: &str) -> Option<Range<usize>> {
    let mut table = doc;
    let mut best = None;
    for part in path.split('.').filter(|p| !p.is_empty()) {
        let Some((k, v)) = table.iter().find(|(k, _)| k.get_ref() == part) else {
            break;
        };
        best = Some(if v.get_ref().is_table() {
            k.span()
        } else {
            v.span()
        });
        match v.get_ref().as_table() {
            Some(t) => table = t,
            None => break,
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locations_are_one_based_in_characters() {
        let text = "a = 1\nbé = 2\n";
        let l = Location::in_text(text, 12..13);
        assert_eq!((l.line, l.column), (2, 6));
        let l = Location::in_text(text, 0..1);
        assert_eq!((l.line, l.column), (1, 1));
    }

    #[test]
    fn nearest_finds_typos_and_refuses_strangers() {
        let c = ["inclination_deg", "raan_deg", "argp_deg"];
        assert_eq!(
            nearest("inclinaton_deg", c.iter().copied()),
            Some("inclination_deg")
        );
        assert_eq!(nearest("incl", c.iter().copied()), Some("inclination_deg"));
        assert_eq!(nearest("zzzzzz", c.iter().copied()), None);
    }
}
