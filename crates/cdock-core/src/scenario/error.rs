//! Scenario diagnostics: [`ScenarioError`] (where, which key, what is wrong, what was
//! expected, the nearest valid key), the mapping of serde's errors to key paths, and the
//! key positions of a parsed document ([`Positions`]).
//!
//! A document is parsed once per load; [`Positions`] keeps the span of every key and
//! value of that parse, so an error found later (by the build, or an override) is located
//! without parsing the text again.

use core::ops::Range;

use super::spec;
use crate::check::Num;
use crate::param::join;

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
    /// A run that the check accepted failed later ([`super::Loaded::run`]), or was
    /// cancelled: the key behind it and the time.
    RunFailed,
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

    /// Whether this is a run stopped through its cancellation flag
    /// ([`super::Loaded::run_cancellable`]): not a failure of the scenario.
    #[must_use]
    pub fn is_cancelled(&self) -> bool {
        matches!(
            self.source,
            Some(crate::Error::Sim(crate::sim::SimError::Cancelled { .. }))
        )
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

    /// Fills the location (if it has none) from the document the scenario came from: the
    /// value of the key if present, else its nearest table.
    #[must_use]
    pub fn located(mut self, positions: &Positions) -> Self {
        if self.location.is_none() {
            self.location = positions.locate(&self.path);
        }
        self
    }

    /// The same error about the key `prefix.path` (a scenario inside another file, as a
    /// sweep file's `[scenario]`), located in that file's `positions`.
    #[must_use]
    pub fn nested(mut self, prefix: &str, positions: &Positions) -> Self {
        self.path = join(prefix, &self.path);
        self.location = positions.locate(&self.path);
        self
    }

    /// A syntax error of the TOML parser, located in `text`.
    pub(crate) fn syntax(text: &str, e: &toml::de::Error) -> Self {
        let mut err = Self::new(ErrorKind::Syntax, "", first_line(e.message()));
        err.location = e.span().map(|s| Location::in_text(text, s));
        if let Some(span) = e.span().filter(|_| err.message == "duplicate key") {
            err.path = crate::param::duplicate_key_path(text, span).unwrap_or_default();
            err.message = "given twice (a key or table may be defined once)".to_owned();
        }
        err
    }

    /// A serde error of the document deserializer: the key path found from the error's
    /// span in `positions`, with the location.
    pub(crate) fn from_document(positions: &Positions, e: &toml::de::Error) -> Self {
        let span = e.span();
        let path = span
            .as_ref()
            .map(|s| positions.path_at(s.start))
            .unwrap_or_default();
        let mut err = from_serde(path, &first_line(e.message()));
        err.location = span.map(|s| Location::in_text(positions.text(), s));
        err
    }

    /// A serde error of a table's deserialization, with the key path serde tracked
    /// (elements of an array of values name the array, as in a document).
    pub(crate) fn from_table(e: &serde_path_to_error::Error<toml::de::Error>) -> Self {
        use serde_path_to_error::Segment;
        let mut path = String::new();
        let mut pending_index = String::new();
        for segment in e.path().iter() {
            match segment {
                Segment::Map { key } => {
                    path.push_str(&pending_index);
                    pending_index.clear();
                    path = join(&path, key);
                }
                Segment::Seq { index } => pending_index.push_str(&format!("[{index}]")),
                Segment::Enum { .. } | Segment::Unknown => {}
            }
        }
        from_serde(path, &first_line(e.inner().message()))
    }
}

fn first_line(message: &str) -> String {
    message.lines().next().unwrap_or(message).trim().to_owned()
}

/// A serde error `message` at `path` as a [`ScenarioError`] with its kind, expectations
/// and suggestions. For an unknown field, `path` may or may not end with the field.
fn from_serde(mut path: String, message: &str) -> ScenarioError {
    let message = &short_floats(message);
    let mut kind = ErrorKind::WrongType;
    let mut suggestion = None;
    if let Some(name) = between(message, "unknown field `", "`") {
        kind = ErrorKind::UnknownKey;
        // The path found ends with the key itself, or is its table.
        let parent = match path.rsplit_once('.') {
            Some((p, last)) if last == name => p.to_owned(),
            None if path == name => String::new(),
            _ => path.clone(),
        };
        // Outside the scenario's tables (a sweep file), the nearest of serde's list.
        let listed = backticked(message.split_once("expected").map_or("", |(_, r)| r));
        suggestion = nearest_key(&parent, &name)
            .or_else(|| nearest(&name, listed.iter().map(String::as_str)).map(str::to_owned));
        path = join(&parent, &name);
    } else if let Some(name) = between(message, "missing field `", "`") {
        kind = ErrorKind::MissingKey;
        path = join(&path, &name);
    } else if let Some(variant) = between(message, "unknown variant `", "`") {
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
    err
}

/// `message` with serde's floats (`` floating point `1000...0.0` ``, written in full,
/// hundreds of digits for 1e300) written as [`Num`] writes them (`1e300`).
fn short_floats(message: &str) -> String {
    const FLOAT: &str = "floating point `";
    let mut out = String::new();
    let mut rest = message;
    while let Some((head, tail)) = rest.split_once(FLOAT) {
        out.push_str(head);
        out.push_str(FLOAT);
        rest = tail;
        if let Some((number, after)) = rest.split_once('`') {
            if let Ok(x) = number.parse::<f64>() {
                out.push_str(&Num(x).to_string());
                out.push('`');
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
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
#[must_use]
pub fn nearest<'a>(word: &str, candidates: impl Iterator<Item = &'a str>) -> Option<&'a str> {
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

/// The text of a TOML document with the byte span of every key and value of its one
/// parse: what is needed to name the key at an error's offset and to locate a key path.
#[derive(Debug, Clone, PartialEq)]
pub struct Positions {
    text: String,
    /// Every key (and every table of an array of tables), children before their parent,
    /// in the parser's order.
    entries: Vec<Entry>,
}

#[derive(Debug, Clone, PartialEq)]
struct Entry {
    /// Dotted path; `key[i]` for a table of an array of tables.
    path: String,
    key: Range<usize>,
    value: Range<usize>,
    /// A table (located by its key or header).
    table: bool,
    /// A table of an array of tables (found by its span only).
    item: bool,
}

impl Entry {
    fn contains(&self, offset: usize) -> bool {
        if self.item {
            return self.key.contains(&offset);
        }
        let v = &self.value;
        self.key.contains(&offset) || v.contains(&offset) || (v.end == offset && v.start < v.end)
    }
}

fn collect(table: &toml::de::DeTable<'_>, prefix: &str, out: &mut Vec<Entry>) {
    for (k, v) in table.iter() {
        let path = join(prefix, k.get_ref());
        if let Some(t) = v.get_ref().as_table() {
            collect(t, &path, out);
        }
        for (i, item) in v.get_ref().as_array().into_iter().flatten().enumerate() {
            if let Some(t) = item.get_ref().as_table() {
                let item_path = format!("{path}[{i}]");
                collect(t, &item_path, out);
                out.push(Entry {
                    path: item_path,
                    key: item.span(),
                    value: item.span(),
                    table: true,
                    item: true,
                });
            }
        }
        out.push(Entry {
            path,
            key: k.span(),
            value: v.span(),
            table: v.get_ref().is_table(),
            item: false,
        });
    }
}

impl Positions {
    /// The positions of `doc`, parsed from `text`.
    #[must_use]
    pub fn new(text: &str, doc: &toml::de::DeTable<'_>) -> Self {
        let mut entries = Vec::new();
        collect(doc, "", &mut entries);
        Self {
            text: text.to_owned(),
            entries,
        }
    }

    /// The document's text.
    #[must_use]
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The location of the value at dotted `path`, or of the deepest existing part of it
    /// (its key, or its table's header).
    #[must_use]
    pub fn locate(&self, path: &str) -> Option<Location> {
        let mut best = None;
        let mut prefix = String::new();
        for part in path.split('.').filter(|p| !p.is_empty()) {
            prefix = join(&prefix, part);
            let Some(e) = self.entries.iter().find(|e| e.path == prefix) else {
                break;
            };
            if e.table {
                best = Some(e.key.clone());
            } else {
                best = Some(e.value.clone());
                break;
            }
        }
        best.map(|s| Location::in_text(&self.text, s))
    }

    /// The dotted key path of the innermost key whose key or value contains byte `offset`
    /// (tables defined by a `[header]` have only the header as their span, so children
    /// are searched before their table).
    #[must_use]
    pub fn path_at(&self, offset: usize) -> String {
        self.entries
            .iter()
            .find(|e| e.contains(offset))
            .map(|e| e.path.clone())
            .unwrap_or_default()
    }
}
