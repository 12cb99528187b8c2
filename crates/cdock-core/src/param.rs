//! One home per parameter: the descriptor of every settings field.
//!
//! A settings struct is declared once with [`settings!`](crate::settings): each field
//! with its type, default, unit, allowed range and doc. The macro writes the struct (serde
//! under the `serde` feature, every key optional with its default, unknown keys refused),
//! its `Default`, the table of [`Field`] descriptors ([`Settings::FIELDS`]) and
//! [`Settings::validate`], which checks every field against its range and names the field
//! by its key. The scenario file's key tables, `cdock keys`, `docs/scenario.md` and the
//! Python defaults are all read from these descriptors, so a new parameter is one field.
//!
//! This module is a leaf: it imports nothing of the crate but the leaf of checks.

use crate::check::BadParameter;

/// What values a field accepts: the text the documentation shows and the per-value part of
/// it as a predicate (a NaN fails every predicate but [`Range::ANY`]'s complement; checks
/// that involve several fields, such as `f^2 + g^2 < 1`, are in the text and in the
/// constructor that owns them).
#[derive(Debug, Clone, Copy)]
pub struct Range {
    /// The allowed values, in words (`> 0`, `[0, 1)`, ...).
    pub text: &'static str,
    /// Whether one value is allowed.
    pub ok: fn(f64) -> bool,
}

impl Range {
    /// Any finite number.
    pub const FINITE: Self = Self::new("any finite", f64::is_finite);
    /// Finite and `> 0`.
    pub const POSITIVE: Self = Self::new("> 0", |x| x.is_finite() && x > 0.0);
    /// Finite and `>= 0`.
    pub const NON_NEGATIVE: Self = Self::new(">= 0", |x| x.is_finite() && x >= 0.0);
    /// Not a number: the field is not numeric (a string choice, a switch, a count); the
    /// text says what it accepts and serde or the owner checks it.
    pub const fn choice(text: &'static str) -> Self {
        Self::new(text, |_| true)
    }

    /// A range with its text and predicate.
    #[must_use]
    pub const fn new(text: &'static str, ok: fn(f64) -> bool) -> Self {
        Self { text, ok }
    }

    /// The same predicate, documented with `text`.
    #[must_use]
    pub const fn described(self, text: &'static str) -> Self {
        Self { text, ok: self.ok }
    }
}

/// Where a field's default comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DefaultKind {
    /// The value in the struct's `Default`.
    Value,
    /// Computed from other keys when absent (an `Option` field), as described.
    Computed(&'static str),
    /// No default: the key must be given when its table is.
    Required,
}

/// The descriptor of one settings field: its key, TOML type, unit, range, default and doc.
#[derive(Debug, Clone, Copy)]
pub struct Field {
    /// The key, as the scenario file writes it (= the Rust field name).
    pub key: &'static str,
    /// TOML type: `float`, `integer`, `boolean`, `string`, `array of N floats`, ...
    pub ty: &'static str,
    /// Unit (`-` for dimensionless).
    pub unit: &'static str,
    /// Allowed values.
    pub range: Range,
    /// Where the default comes from.
    pub default: DefaultKind,
    /// What it is (the field's doc comment).
    pub doc: &'static str,
}

/// A settings struct declared with [`settings!`](crate::settings).
pub trait Settings: Default {
    /// What the table is (the struct's doc comment).
    const DOC: &'static str;
    /// Its fields, in declaration order.
    const FIELDS: &'static [Field];
    /// Names of its sub-tables.
    const TABLES: &'static [&'static str];

    /// Checks every field against its range.
    ///
    /// # Errors
    /// [`BadParameter`] naming the first field (by its key) outside its range.
    fn validate(&self) -> Result<(), BadParameter>;

    /// The descriptor of the field `key`.
    #[must_use]
    fn field(key: &str) -> Option<&'static Field> {
        Self::FIELDS.iter().find(|f| f.key == key)
    }
}

/// Whether a field is left out when its table is written: `None` options are.
#[must_use]
pub fn is_absent<T: Absent>(value: &T) -> bool {
    value.absent()
}

/// A value that may be absent (an `Option` that is `None`); other values never are.
pub trait Absent {
    /// Whether the value is absent.
    fn absent(&self) -> bool {
        false
    }
}

impl<T> Absent for Option<T> {
    fn absent(&self) -> bool {
        self.is_none()
    }
}

macro_rules! never_absent {
    ($($t:ty),+ $(,)?) => {$( impl Absent for $t {} )+};
}
never_absent!(f64, u32, u64, bool, [f64; 3], [f64; 6]);
#[cfg(feature = "alloc")]
never_absent!(
    alloc::string::String,
    alloc::vec::Vec<f64>,
    alloc::vec::Vec<[f64; 3]>
);

/// The documentation of one table of the scenario file, found by walking the settings
/// structs from the top ([`Table::walk`]).
#[cfg(feature = "scenario")]
#[derive(Debug, Clone)]
pub struct TableInfo {
    /// Dotted path (`""` for the top level).
    pub path: String,
    /// What it is (one line).
    pub doc: String,
    /// Its keys.
    pub fields: &'static [Field],
    /// Names of its sub-tables.
    pub tables: &'static [&'static str],
    /// The table's `Default`, serialised (for the defaults column).
    pub defaults: toml::Table,
}

#[cfg(feature = "scenario")]
impl TableInfo {
    /// The table of settings struct `T` at `path`.
    #[must_use]
    pub fn of<T: Settings + serde::Serialize>(path: &str) -> Self {
        Self {
            path: path.to_owned(),
            doc: doc_text(T::DOC),
            fields: T::FIELDS,
            tables: T::TABLES,
            // Every settings struct serialises to a table; an empty one is a safe fallback.
            defaults: {
                let mut d = toml::Table::try_from(T::default()).unwrap_or_default();
                // A required key has no default to show.
                for f in T::FIELDS {
                    if matches!(f.default, DefaultKind::Required) {
                        d.remove(f.key);
                    }
                }
                d
            },
        }
    }
}

/// A doc comment as one line of text: the lines trimmed and joined by spaces (doc
/// comments keep the space after `///`).
#[cfg(feature = "alloc")]
#[must_use]
pub fn doc_text(doc: &str) -> alloc::string::String {
    let lines: alloc::vec::Vec<&str> = doc
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    lines.join(" ")
}

/// `parent.name`, or `name` at the top.
#[cfg(feature = "scenario")]
#[must_use]
pub fn join(parent: &str, name: &str) -> String {
    if parent.is_empty() {
        name.to_owned()
    } else {
        format!("{parent}.{name}")
    }
}

/// A table of the scenario file: its documentation and the validation of the tree under it.
#[cfg(feature = "scenario")]
pub trait Table {
    /// Pushes the documentation of this table at `path` and of its sub-tables.
    fn walk(path: &str, out: &mut Vec<TableInfo>);
    /// The first field (by its dotted key path under `path`) outside its range.
    fn first_invalid(&self, path: &str) -> Option<(String, BadParameter)>;
}

#[cfg(feature = "scenario")]
impl<T: Table> Table for Option<T> {
    fn walk(path: &str, out: &mut Vec<TableInfo>) {
        T::walk(path, out);
    }
    fn first_invalid(&self, path: &str) -> Option<(String, BadParameter)> {
        self.as_ref().and_then(|t| t.first_invalid(path))
    }
}

impl Field {
    /// The type, unit and range as an "expected" text (`float in m, > 0`).
    #[cfg(feature = "alloc")]
    #[must_use]
    pub fn expected(&self) -> alloc::string::String {
        if self.unit == "-" {
            alloc::format!("{}, {}", self.ty, self.range.text)
        } else {
            alloc::format!("{} in {}, {}", self.ty, self.unit, self.range.text)
        }
    }
}

#[cfg(feature = "scenario")]
impl TableInfo {
    /// The documented default of `key` as text (`toml` syntax for values).
    #[must_use]
    pub fn default_text(&self, key: &Field) -> String {
        match key.default {
            DefaultKind::Value => self
                .defaults
                .get(key.key)
                .map_or_else(|| "(none)".to_owned(), format_value),
            DefaultKind::Computed(text) => text.to_owned(),
            DefaultKind::Required => "required".to_owned(),
        }
    }

    /// The key named `name`, if any.
    #[must_use]
    pub fn key(&self, name: &str) -> Option<&'static Field> {
        self.fields.iter().find(|k| k.key == name)
    }
}

/// A TOML value as it would be written in a file.
#[cfg(feature = "scenario")]
fn format_value(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(x) => format_float(*x),
        toml::Value::Array(a) => {
            let items: Vec<String> = a.iter().map(format_value).collect();
            format!("[{}]", items.join(", "))
        }
        other => other.to_string(),
    }
}

/// A float in the shortest form that reads back exactly, with a decimal point or exponent
/// (TOML needs one to read it as a float).
#[cfg(feature = "scenario")]
#[must_use]
pub fn format_float(x: f64) -> String {
    if x.is_infinite() {
        return if x > 0.0 { "inf" } else { "-inf" }.to_owned();
    }
    if x.is_nan() {
        return "nan".to_owned();
    }
    let plain = format!("{x}");
    let sci = format!("{x:e}");
    let best = if sci.len() < plain.len() { sci } else { plain };
    if best.contains(['.', 'e', 'E']) {
        best
    } else {
        format!("{best}.0")
    }
}

/// The dotted path of the duplicate TOML key whose last part is at `span` in `text` (a TOML
/// parse error names no key): a `[table]` header, a key of an inline table, or a
/// (dotted) key of the last header above it.
#[cfg(feature = "scenario")]
#[must_use]
pub fn duplicate_key_path(text: &str, span: core::ops::Range<usize>) -> Option<String> {
    let clean = |s: &str| -> String {
        let parts: Vec<&str> = s
            .split('.')
            .map(|p| p.trim().trim_matches(['"', '\'']))
            .collect();
        parts.join(".")
    };
    let line_start = text.get(..span.start)?.rfind('\n').map_or(0, |i| i + 1);
    let line = text.get(line_start..span.end)?.trim_start();
    if let Some(header) = line.strip_prefix('[') {
        return Some(clean(header.trim_start_matches('[')));
    }
    let key = clean(text.get(span)?);
    if let Some((outer, _)) = line.split_once('{') {
        let outer = outer.trim_end().trim_end_matches('=');
        return Some(join(&clean(outer), &key));
    }
    // A header line: `[name]` or `[[name]]`, a key's first character after the brackets
    // (the rows of a multi-line array start with a number or a bracket).
    let header = text.get(..line_start)?.lines().rev().find_map(|l| {
        let inner = l.trim().strip_prefix('[')?.trim_start_matches('[');
        let first = inner.trim_start().chars().next()?;
        (first.is_alphabetic() || matches!(first, '_' | '"' | '\''))
            .then(|| inner.split(']').next().map(clean))
            .flatten()
    });
    Some(join(&header.unwrap_or_default(), &clean(line)))
}

/// Markdown reference of every key of `tables`, as `docs/scenario.md` includes it between
/// its markers (`cdock keys` prints it).
#[cfg(feature = "scenario")]
#[must_use]
pub fn markdown(tables: &[TableInfo]) -> String {
    let mut s = String::new();
    for t in tables {
        let header = if t.path.is_empty() {
            "Top level".to_owned()
        } else {
            format!("`[{}]`", t.path)
        };
        s.push_str(&format!("### {header}\n\n{}\n\n", t.doc));
        if !t.tables.is_empty() {
            let subs: Vec<String> = t
                .tables
                .iter()
                .map(|n| format!("`[{}]`", join(&t.path, n)))
                .collect();
            s.push_str(&format!("Sub-tables: {}.\n\n", subs.join(", ")));
        }
        if !t.fields.is_empty() {
            s.push_str("| key | type | unit | default | allowed | meaning |\n");
            s.push_str("|---|---|---|---|---|---|\n");
            for k in t.fields {
                s.push_str(&format!(
                    "| `{}` | {} | {} | {} | {} | {} |\n",
                    k.key,
                    k.ty,
                    k.unit,
                    escape_cell(&t.default_text(k)),
                    escape_cell(k.range.text),
                    escape_cell(&doc_text(k.doc))
                ));
            }
            s.push('\n');
        }
    }
    s
}

#[cfg(feature = "scenario")]
fn escape_cell(text: &str) -> String {
    text.replace('|', "\\|").replace('\n', " ")
}

/// The TOML type of a settings field, for the documentation.
pub trait KeyType {
    /// `float`, `integer`, `boolean`, `string`, `array of 3 floats`, ...
    const TY: &'static str;
}

macro_rules! key_type {
    ($($t:ty => $ty:literal),+ $(,)?) => {$(
        impl KeyType for $t {
            const TY: &'static str = $ty;
        }
    )+};
}

key_type!(
    f64 => "float",
    u32 => "integer",
    u64 => "integer",
    bool => "boolean",
    [f64; 3] => "array of 3 floats",
    [f64; 6] => "array of 6 floats",
);

#[cfg(feature = "alloc")]
key_type!(
    alloc::string::String => "string",
    alloc::vec::Vec<f64> => "array of floats",
    alloc::vec::Vec<[f64; 3]> => "array of arrays of 3 floats",
);

impl<T: KeyType> KeyType for Option<T> {
    const TY: &'static str = T::TY;
}

#[cfg(feature = "serde")]
pub mod strict;

/// A settings field's value checked against its descriptor.
pub trait CheckValue {
    /// Checks the value (each element of an array) against `field.range`.
    ///
    /// # Errors
    /// [`BadParameter`] naming `field.key` with the first value outside the range.
    fn check(&self, field: &Field) -> Result<(), BadParameter>;
}

fn check_one(x: f64, field: &Field) -> Result<(), BadParameter> {
    if (field.range.ok)(x) {
        Ok(())
    } else {
        Err(BadParameter {
            name: field.key,
            value: x,
            unit: field.unit,
            range: field.range.text,
        })
    }
}

impl CheckValue for f64 {
    fn check(&self, field: &Field) -> Result<(), BadParameter> {
        check_one(*self, field)
    }
}

impl<const N: usize> CheckValue for [f64; N] {
    fn check(&self, field: &Field) -> Result<(), BadParameter> {
        self.iter().try_for_each(|x| check_one(*x, field))
    }
}

impl<T: CheckValue> CheckValue for Option<T> {
    fn check(&self, field: &Field) -> Result<(), BadParameter> {
        self.as_ref().map_or(Ok(()), |v| v.check(field))
    }
}

#[cfg(feature = "alloc")]
impl<T: CheckValue> CheckValue for alloc::vec::Vec<T> {
    fn check(&self, field: &Field) -> Result<(), BadParameter> {
        self.iter().try_for_each(|v| v.check(field))
    }
}

/// Fields whose values serde already restricts (switches, counts, strings, choices).
macro_rules! unchecked {
    ($($t:ty),+ $(,)?) => {$(
        impl CheckValue for $t {
            fn check(&self, _field: &Field) -> Result<(), BadParameter> {
                Ok(())
            }
        }
    )+};
}

unchecked!(bool);

/// Counts are checked against the range's predicate as floats (exact below 2^53, and
/// ranges of counts are far below that).
macro_rules! count {
    ($($t:ty),+ $(,)?) => {$(
        impl CheckValue for $t {
            #[allow(clippy::cast_precision_loss)]
            fn check(&self, field: &Field) -> Result<(), BadParameter> {
                check_one(*self as f64, field)
            }
        }
    )+};
}

count!(u32, u64);

#[cfg(feature = "alloc")]
unchecked!(alloc::string::String);

/// A string choice (a unit-only enum serialised in `snake_case`): its TOML type is
/// `string` and serde restricts its values.
macro_rules! choice {
    ($($t:ty),+ $(,)?) => {$(
        impl $crate::param::KeyType for $t {
            const TY: &'static str = "string";
        }
        impl $crate::param::Absent for $t {}
        #[cfg(feature = "serde")]
        $crate::param::strict::plain!($t);
        impl $crate::param::CheckValue for $t {
            fn check(
                &self,
                _field: &$crate::param::Field,
            ) -> Result<(), $crate::check::BadParameter> {
                Ok(())
            }
        }
    )+};
}
pub(crate) use choice;

/// Declares a settings struct once: fields with their default, unit, range and doc, and
/// its sub-tables.
///
/// ```text
/// settings! {
///     /// What the table is.
///     #[derive(Copy, Eq)]            // extra derives (Debug, Clone, PartialEq are given)
///     pub struct Name {
///         /// What the field is.
///         field_name: f64 = 1.0; "unit", Range::POSITIVE, DefaultKind::Value,
///     }
///     tables {                        // optional: sub-tables, each a settings struct
///         /// What the sub-table is.
///         sub: SubName,
///     }
/// }
/// ```
/// `Option` fields are keys whose default is computed (or that are required for one
/// choice): their default is `None` and their [`DefaultKind`] says what happens then.
macro_rules! settings {
    // A table whose keys are all required: `#[required]` before the struct (serde fills
    // nothing; the `= default` values only make `Default` and are not documented).
    (
        $(#[doc = $sdoc:literal])*
        #[required]
        $($rest:tt)*
    ) => {
        $crate::param::settings! { @table [deny_unknown_fields] $(#[doc = $sdoc])* $($rest)* }
    };
    (
        @table [$($serde:tt)*]
        $(#[doc = $sdoc:literal])*
        $(#[derive($($derive:ident),*)])?
        $vis:vis struct $name:ident {
            $(
                $(#[doc = $doc:literal])*
                $field:ident : $ty:ty = $default:expr ; $unit:literal, $range:expr, $dflt:expr
            ),* $(,)?
        }
        $(tables {
            $(
                $(#[doc = $tdoc:literal])*
                $tfield:ident : $tty:ty
            ),* $(,)?
        })?
    ) => {
        $(#[doc = $sdoc])*
        #[derive(Debug, Clone, PartialEq $($(, $derive)*)?)]
        #[cfg_attr(
            feature = "serde",
            derive(serde::Serialize, serde::Deserialize),
            serde($($serde)*)
        )]
        $vis struct $name {
            $(
                $(#[doc = $doc])*
                #[doc = ""]
                #[doc = concat!("Unit: ", $unit, ".")]
                #[cfg_attr(feature = "serde", serde(skip_serializing_if = "crate::param::is_absent"))]
                #[cfg_attr(feature = "serde", serde(deserialize_with = "crate::param::strict::deserialize"))]
                pub $field: $ty,
            )*
            $($(
                $(#[doc = $tdoc])*
                pub $tfield: $tty,
            )*)?
        }

        impl Default for $name {
            fn default() -> Self {
                Self {
                    $($field: $default,)*
                    $($($tfield: Default::default(),)*)?
                }
            }
        }

        impl $crate::param::Settings for $name {
            const DOC: &'static str = concat!($($sdoc, "\n"),*);
            const FIELDS: &'static [$crate::param::Field] = &[$(
                $crate::param::Field {
                    key: stringify!($field),
                    ty: <$ty as $crate::param::KeyType>::TY,
                    unit: $unit,
                    range: $range,
                    default: $dflt,
                    doc: concat!($($doc, "\n"),*),
                }
            ),*];
            const TABLES: &'static [&'static str] = &[$($(stringify!($tfield)),*)?];

            #[allow(unused_variables, unused_mut)]
            fn validate(&self) -> Result<(), $crate::check::BadParameter> {
                let mut fields = Self::FIELDS.iter();
                $(
                    if let Some(f) = fields.next() {
                        $crate::param::CheckValue::check(&self.$field, f)?;
                    }
                )*
                Ok(())
            }
        }

        #[cfg(feature = "scenario")]
        impl $crate::param::Table for $name {
            fn walk(path: &str, out: &mut Vec<$crate::param::TableInfo>) {
                out.push($crate::param::TableInfo::of::<Self>(path));
                $($(
                    <$tty as $crate::param::Table>::walk(
                        &$crate::param::join(path, stringify!($tfield)),
                        out,
                    );
                )*)?
            }

            fn first_invalid(&self, path: &str) -> Option<(String, $crate::check::BadParameter)> {
                if let Err(e) = $crate::param::Settings::validate(self) {
                    return Some(($crate::param::join(path, e.name), e));
                }
                $($(
                    if let Some(bad) = $crate::param::Table::first_invalid(
                        &self.$tfield,
                        &$crate::param::join(path, stringify!($tfield)),
                    ) {
                        return Some(bad);
                    }
                )*)?
                None
            }
        }
    };
    ($($rest:tt)*) => {
        $crate::param::settings! { @table [deny_unknown_fields, default] $($rest)* }
    };
}
pub(crate) use settings;

#[cfg(test)]
mod tests {
    use super::*;

    settings! {
        /// A test table.
        #[derive(Copy)]
        pub struct Example {
            /// A positive length.
            length_m: f64 = 2.0; "m", Range::POSITIVE, DefaultKind::Value,
            /// An optional gain.
            gain: Option<f64> = None; "-", Range::NON_NEGATIVE, DefaultKind::Computed("from the length"),
            /// A vector.
            axis: [f64; 3] = [0.0, 1.0, 0.0]; "-", Range::FINITE, DefaultKind::Value,
            /// A count.
            count: u32 = 3; "-", Range::choice(">= 0"), DefaultKind::Value,
        }
    }

    #[test]
    fn descriptors_follow_the_declaration() {
        let keys: Vec<&str> = Example::FIELDS.iter().map(|f| f.key).collect();
        assert_eq!(keys, ["length_m", "gain", "axis", "count"]);
        assert_eq!(Example::FIELDS[0].ty, "float");
        assert_eq!(Example::FIELDS[2].ty, "array of 3 floats");
        assert_eq!(Example::FIELDS[3].ty, "integer");
        assert_eq!(
            Example::FIELDS[1].default,
            DefaultKind::Computed("from the length")
        );
        assert!(Example::FIELDS[0].doc.contains("A positive length."));
        assert!(Example::DOC.contains("A test table."));
        assert_eq!(Example::default().length_m, 2.0);
        assert_eq!(Example::default().gain, None);
    }

    #[test]
    fn validate_names_the_field_and_its_range() {
        assert!(Example::default().validate().is_ok());
        let e = Example {
            length_m: -1.0,
            ..Example::default()
        }
        .validate()
        .unwrap_err();
        assert_eq!(
            (e.name, e.value, e.unit, e.range),
            ("length_m", -1.0, "m", "> 0")
        );
        let e = Example {
            gain: Some(f64::NAN),
            ..Example::default()
        }
        .validate()
        .unwrap_err();
        assert_eq!(e.name, "gain");
        assert!(e.value.is_nan());
        let e = Example {
            axis: [0.0, f64::INFINITY, 0.0],
            ..Example::default()
        }
        .validate()
        .unwrap_err();
        assert_eq!((e.name, e.value), ("axis", f64::INFINITY));
        assert!(
            Example {
                gain: None,
                ..Example::default()
            }
            .validate()
            .is_ok()
        );
    }
}
