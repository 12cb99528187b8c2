//! Parameter paths: setting one key of a scenario by its dotted path.
//!
//! A path is any documented key (`controller.ptsmc.t1_s`), one element of an array key
//! (`chaser.offset_lvlh_m[1]`), or a whole documented table (`orbit.mee`). The sweep file's
//! parameters ([`super::sweep`]) and the overrides ([`apply_overrides`]: the Python
//! package's `Scenario.with_overrides`) set values through the same functions, so a path
//! means the same thing everywhere.

use super::spec::{self, DefaultDoc};
use super::{ErrorKind, Scenario, ScenarioError, nearest_key_path};

/// `path` split into the key path and an optional element index (`a.b[2]` -> `(a.b, 2)`).
///
/// # Errors
/// [`ScenarioError`] (`UnknownKey`) for a malformed index.
pub fn split_index(path: &str) -> Result<(&str, Option<usize>), ScenarioError> {
    match path.strip_suffix(']').and_then(|p| p.rsplit_once('[')) {
        Some((base, i)) => match i.parse::<usize>() {
            Ok(i) => Ok((base, Some(i))),
            Err(_) => Err(ScenarioError::new(
                ErrorKind::UnknownKey,
                path,
                format!("`{path}`: the index must be a non-negative integer"),
            )),
        },
        None => Ok((path, None)),
    }
}

/// The number of elements of a documented type (`array of 3 floats` -> 3; 1 otherwise).
#[must_use]
pub fn array_len(ty: &str) -> usize {
    ty.strip_prefix("array of ")
        .and_then(|r| r.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or(1)
}

/// The documented TOML type of a key path (with an optional `[i]` suffix: one element,
/// whose type is `float`), and the index.
#[must_use]
pub fn key_type(path: &str) -> Option<(String, Option<usize>)> {
    let (base, index) = split_index(path).ok()?;
    let (_, k) = spec::key(base)?;
    let ty = if index.is_some() {
        if !k.ty.starts_with("array of") {
            return None;
        }
        "float".to_owned()
    } else {
        k.ty.to_owned()
    };
    Some((ty, index))
}

/// A number or an array of numbers as floats.
#[must_use]
pub fn numbers(v: &toml::Value) -> Option<Vec<f64>> {
    let one = |x: &toml::Value| match x {
        toml::Value::Float(f) => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    };
    match v {
        toml::Value::Array(a) => a.iter().map(one).collect(),
        other => one(other).map(|x| vec![x]),
    }
}

/// A float (`width == 1`) or an array of floats.
#[must_use]
pub fn floats(width: usize, v: Vec<f64>) -> toml::Value {
    if width == 1 {
        toml::Value::Float(v.first().copied().unwrap_or(f64::NAN))
    } else {
        toml::Value::Array(v.into_iter().map(toml::Value::Float).collect())
    }
}

/// `v` as a value of documented type `ty` (integers are accepted for floats), or `None`
/// if it does not fit.
#[must_use]
pub fn coerce(v: &toml::Value, ty: &str) -> Option<toml::Value> {
    match (ty, v) {
        ("float", toml::Value::Float(_)) => Some(v.clone()),
        ("float", toml::Value::Integer(i)) => Some(toml::Value::Float(*i as f64)),
        ("integer", toml::Value::Integer(_))
        | ("boolean", toml::Value::Boolean(_))
        | ("string", toml::Value::String(_)) => Some(v.clone()),
        (t, toml::Value::Array(_)) if t.starts_with("array of") => {
            let n = numbers(v)?;
            (n.len() == array_len(t)).then(|| floats(n.len(), n))
        }
        _ => None,
    }
}

/// The value at dotted `path` (optionally `key[i]`) in `t`.
#[must_use]
pub fn lookup<'a>(t: &'a toml::Table, path: &str) -> Option<&'a toml::Value> {
    let (base, index) = split_index(path).ok()?;
    let mut parts = base.split('.');
    let mut v = t.get(parts.next()?)?;
    for p in parts {
        v = v.as_table()?.get(p)?;
    }
    match index {
        Some(i) => v.as_array()?.get(i),
        None => Some(v),
    }
}

/// Sets dotted `path` (optionally `key[i]`: one element of an array) in `t`, creating
/// tables on the way; the other elements of an array come from the current value or the
/// documented default (nothing is set if there is neither: [`check_path`] refuses that).
pub fn set_path(t: &mut toml::Table, path: &str, value: toml::Value) {
    let Ok((base_path, index)) = split_index(path) else {
        return;
    };
    let mut parts: Vec<&str> = base_path.split('.').collect();
    let Some(last) = parts.pop() else { return };
    let mut table = t;
    for p in parts {
        let entry = table
            .entry(p.to_owned())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        if !entry.is_table() {
            *entry = toml::Value::Table(toml::Table::new());
        }
        let toml::Value::Table(next) = entry else {
            return;
        };
        table = next;
    }
    match index {
        None => {
            table.insert(last.to_owned(), value);
        }
        Some(i) => {
            let current = table.get(last).cloned().or_else(|| {
                let (doc, k) = spec::key(base_path)?;
                doc.defaults.get(k.key).cloned()
            });
            if let Some(toml::Value::Array(mut a)) = current {
                if let Some(slot) = a.get_mut(i) {
                    *slot = value;
                }
                table.insert(last.to_owned(), toml::Value::Array(a));
            }
        }
    }
}

/// Removes dotted `path` from `t` (the key takes its default again); absent is fine.
pub fn remove_path(t: &mut toml::Table, path: &str) {
    let mut parts: Vec<&str> = path.split('.').collect();
    let Some(last) = parts.pop() else { return };
    let mut table = t;
    for p in parts {
        match table.get_mut(p) {
            Some(toml::Value::Table(next)) => table = next,
            _ => return,
        }
    }
    table.remove(last);
}

/// What a valid path names.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PathTarget {
    /// A key of documented type `ty` (`float` for one element of an array key).
    Key {
        /// The documented type.
        ty: String,
        /// The element index, for `key[i]`.
        index: Option<usize>,
    },
    /// A whole table.
    Table,
}

/// Checks that `path` names a documented key, one element of an array key, or a table;
/// for an element, that the index is in range and that `base` (the table the path will
/// be set in) or the documented default has the other elements.
///
/// # Errors
/// [`ScenarioError`]: `UnknownKey` (with the nearest key path as the suggestion) or
/// `OutOfRange` for an index past the end.
pub fn check_path(path: &str, base: &toml::Table) -> Result<PathTarget, ScenarioError> {
    let (base_path, index) = split_index(path)?;
    if index.is_none() && !base_path.is_empty() && spec::table(base_path).is_some() {
        return Ok(PathTarget::Table);
    }
    let Some((ty, index)) = key_type(path) else {
        let mut e = ScenarioError::new(
            ErrorKind::UnknownKey,
            path,
            if index.is_some() && spec::key(base_path).is_some() {
                "not an array key: give the whole value".to_owned()
            } else {
                "not a scenario key".to_owned()
            },
        );
        if spec::key(base_path).is_none() {
            e.suggestion = nearest_key_path(base_path);
        }
        return Err(e);
    };
    if let Some(i) = index {
        let (table, k) = spec::key(base_path)
            .ok_or_else(|| ScenarioError::new(ErrorKind::UnknownKey, path, "not a scenario key"))?;
        let n = array_len(k.ty);
        if i >= n {
            return Err(ScenarioError::new(
                ErrorKind::OutOfRange,
                path,
                format!("index {i} out of range (the array has {n} elements)"),
            ));
        }
        if lookup(base, base_path).is_none()
            && (k.default != DefaultDoc::Value || !table.defaults.contains_key(k.key))
        {
            return Err(ScenarioError::new(
                ErrorKind::MissingKey,
                path,
                format!(
                    "the scenario has no `{base_path}` to take the other elements from; set the whole array"
                ),
            ));
        }
    }
    Ok(PathTarget::Key { ty, index })
}

/// Sets `overrides` (path, value) in `table`, in order: a `None` value removes the key
/// (it takes its default, or its computed default, again); integers are accepted for
/// floats. A value of the wrong type is set as it is, for the schema to report with the
/// message a file gets.
///
/// # Errors
/// [`ScenarioError`] naming the path: an unknown path (with a suggestion), an element
/// index past the end, one element of an array removed, or a table given a non-table.
pub fn apply_overrides<'a, I>(table: &mut toml::Table, overrides: I) -> Result<(), ScenarioError>
where
    I: IntoIterator<Item = (&'a str, Option<toml::Value>)>,
{
    for (path, value) in overrides {
        let target = check_path(path, table)?;
        match value {
            None => {
                if matches!(target, PathTarget::Key { index: Some(_), .. }) {
                    return Err(ScenarioError::new(
                        ErrorKind::WrongType,
                        path,
                        "one element of an array cannot be removed",
                    ));
                }
                remove_path(table, path);
            }
            Some(v) => {
                let v = match &target {
                    PathTarget::Key { ty, .. } => coerce(&v, ty).unwrap_or(v),
                    PathTarget::Table if !v.is_table() => {
                        return Err(ScenarioError::new(
                            ErrorKind::WrongType,
                            path,
                            format!("`{path}` is a table: give a table of its keys"),
                        ));
                    }
                    PathTarget::Table => v,
                };
                set_path(table, path, v);
            }
        }
    }
    Ok(())
}

impl Scenario {
    /// A copy with parameters set by path ([`apply_overrides`] on the spec's table, which
    /// is then deserialised and validated like a file: [`super::Loaded::with_overrides`]
    /// keeping only the spec).
    ///
    /// # Errors
    /// [`ScenarioError`] naming the path: an unknown path (with a suggestion), a value of
    /// the wrong type, or a value the scenario's validation refuses.
    pub fn with_overrides<'a, I>(&self, overrides: I) -> Result<Self, ScenarioError>
    where
        I: IntoIterator<Item = (&'a str, Option<toml::Value>)>,
    {
        let mut table = self.to_table()?;
        apply_overrides(&mut table, overrides)?;
        Self::from_toml_table(&table)
    }
}
