//! A `[[parameter]]` of a sweep file: the scenario key paths it sets (values in the keys'
//! own units) and how their value is chosen, a grid of values or one draw per case from
//! a distribution. Each distribution has its own parser of its keys (`low` and `high`,
//! `mean` and `std`, or none) and its own draw; every message names the parameter by its
//! place in the file, located at the key behind it.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

use super::{SweepError, bad};
use crate::check::Num;
use crate::scenario::ErrorKind;
use crate::scenario::paths::{PathTarget, array_len, check_path, coerce, floats, numbers};
use crate::uncertainty::standard_normal;

/// How a random parameter is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Distribution {
    /// Uniform in `[low, high)` (floats; arrays component-wise).
    Uniform,
    /// Normal with `mean`, `std` (floats; arrays component-wise).
    Normal,
    /// Uniform integer in `[low, high]`.
    Integer,
    /// A fresh seed in `[0, 2^63)`.
    Seed,
}

/// `[[parameter]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParameterSpec {
    /// One scenario key path (`chaser.offset_lvlh_m`, or one component `...[1]`).
    pub path: Option<String>,
    /// Several key paths set to the same value.
    pub paths: Option<Vec<String>>,
    /// Grid values.
    pub values: Option<Vec<toml::Value>>,
    /// Or a distribution.
    pub distribution: Option<Distribution>,
    /// Lower bound (uniform, integer).
    pub low: Option<toml::Value>,
    /// Upper bound (uniform, integer).
    pub high: Option<toml::Value>,
    /// Mean (normal).
    pub mean: Option<toml::Value>,
    /// Standard deviation (normal).
    pub std: Option<toml::Value>,
}

/// A validated parameter.
#[derive(Debug, Clone)]
pub struct Parameter {
    /// The key paths it sets.
    pub paths: Vec<String>,
    /// Grid values or a sampler.
    pub kind: ParamKind,
    /// Number of scalar components of its value (1, or the array length).
    pub width: usize,
}

/// Grid or random.
#[derive(Debug, Clone)]
pub enum ParamKind {
    /// Grid values.
    Grid(Vec<toml::Value>),
    /// Uniform per component.
    Uniform(Vec<f64>, Vec<f64>),
    /// Normal per component.
    Normal(Vec<f64>, Vec<f64>),
    /// Integer in `[low, high]`.
    Integer(i64, i64),
    /// A random seed.
    Seed,
}

/// The span of `parameter[index].key` in the sweep text, if present.
fn param_span(text: &str, index: usize, key: &str) -> Option<core::ops::Range<usize>> {
    let doc = toml::de::DeTable::parse(text).ok()?;
    let arr = doc.get_ref().get("parameter")?.get_ref().as_array()?;
    let item = arr.get(index)?;
    let t = item.get_ref().as_table()?;
    Some(t.get(key).map_or_else(|| item.span(), |v| v.span()))
}

/// Where a parameter's messages point: the sweep file's text and the parameter's index.
#[derive(Debug, Clone, Copy)]
struct Place<'t> {
    text: &'t str,
    index: usize,
}

impl Place<'_> {
    /// `msg` about the parameter's key `key`, located there (at the parameter without it).
    fn error(&self, key: &str, msg: String) -> SweepError {
        bad(
            self.text,
            param_span(self.text, self.index, key),
            &format!("parameter {}: {msg}", self.index + 1),
        )
    }
}

/// The scenario keys a parameter sets, as their values are read: their type (as the
/// scenario key reference names it: `float`, `integer`, `array of 3 floats`, ...), its
/// number of scalar components, and the first path (for messages).
struct Keys {
    ty: String,
    width: usize,
    first: String,
}

impl Keys {
    /// Refuses `d` unless the keys take floats.
    fn need_float(&self, d: Distribution, here: &Place<'_>) -> Result<(), SweepError> {
        if self.ty == "float" || self.ty.starts_with("array of") {
            return Ok(());
        }
        Err(here.error(
            "distribution",
            format!(
                "a {d:?} distribution needs a float key, `{}` is {}",
                self.first, self.ty
            ),
        ))
    }

    /// Refuses `d` unless the keys take integers.
    fn need_integer(&self, d: Distribution, here: &Place<'_>) -> Result<(), SweepError> {
        if self.ty == "integer" {
            return Ok(());
        }
        Err(here.error(
            "distribution",
            format!(
                "a {d:?} distribution needs an integer key, `{}` is {}",
                self.first, self.ty
            ),
        ))
    }

    /// The numbers of the required key `key` (`v`), one per component: a number for every
    /// component, or one for each.
    fn numbers(
        &self,
        key: &str,
        v: &Option<toml::Value>,
        here: &Place<'_>,
    ) -> Result<Vec<f64>, SweepError> {
        let width = self.width;
        let v = v
            .as_ref()
            .ok_or_else(|| here.error("distribution", format!("`{key}` is required")))?;
        let n = numbers(v).ok_or_else(|| {
            here.error(
                key,
                format!("`{key}` must be a number or an array of numbers"),
            )
        })?;
        match n.as_slice() {
            [x] => Ok(vec![*x; width]),
            m if m.len() == width => Ok(n),
            m => Err(here.error(
                key,
                format!("`{key}` has {} elements, the key takes {width}", m.len()),
            )),
        }
    }
}

impl Parameter {
    /// Parameter `i` (from 0) of the sweep file `text`, `p`, on the base scenario `base`.
    pub(super) fn parse(
        p: &ParameterSpec,
        i: usize,
        text: &str,
        base: &toml::Table,
    ) -> Result<Self, SweepError> {
        // Every message names the parameter by its place in the file.
        let here = Place { text, index: i };
        let paths = match (&p.path, &p.paths) {
            (Some(one), None) => vec![one.clone()],
            (None, Some(many)) if !many.is_empty() => many.clone(),
            _ => {
                return Err(here.error("path", "give `path` or a non-empty `paths`".to_owned()));
            }
        };
        let keys = key_type(
            &paths,
            if p.path.is_some() { "path" } else { "paths" },
            base,
            &here,
        )?;
        let kind = match (&p.values, p.distribution) {
            (Some(values), None) => grid(values, &keys, &here)?,
            (None, Some(d)) => match d {
                Distribution::Uniform => uniform(p, &keys, &here)?,
                Distribution::Normal => normal(p, &keys, &here)?,
                Distribution::Integer => integer(p, &keys, &here)?,
                Distribution::Seed => seed(&keys, &here)?,
            },
            _ => {
                return Err(here.error(
                    "values",
                    "give either `values` (a grid) or `distribution`".to_owned(),
                ));
            }
        };
        Ok(Self {
            paths,
            kind,
            width: keys.width,
        })
    }

    /// The parameter's value in a case: grid value `grid_index`, or a draw from `rng`
    /// (the case's stream, parameters in file order).
    pub(super) fn value(&self, grid_index: usize, rng: &mut ChaCha8Rng) -> toml::Value {
        match &self.kind {
            ParamKind::Grid(v) => v
                .get(grid_index)
                .cloned()
                .unwrap_or(toml::Value::Float(f64::NAN)),
            ParamKind::Uniform(lo, hi) => floats(
                self.width,
                lo.iter()
                    .zip(hi)
                    .map(|(a, b)| a + (b - a) * rng.random::<f64>())
                    .collect(),
            ),
            ParamKind::Normal(m, s) => floats(
                self.width,
                m.iter()
                    .zip(s)
                    .map(|(m, s)| m + s * standard_normal(rng))
                    .collect(),
            ),
            ParamKind::Integer(lo, hi) => {
                // hi - lo + 1 values; the whole i64 range has 2^64 (every u64 draw).
                let draw = rng.random::<u64>();
                let offset = hi.abs_diff(*lo).checked_add(1).map_or(draw, |n| draw % n);
                toml::Value::Integer(lo.wrapping_add_unsigned(offset))
            }
            ParamKind::Seed => toml::Value::Integer((rng.random::<u64>() >> 1) as i64),
        }
    }
}

/// The type of the scenario keys at `paths` (given by the parameter's key `key_of`) in
/// `base`: keys, not tables, all of one type.
fn key_type(
    paths: &[String],
    key_of: &str,
    base: &toml::Table,
    here: &Place<'_>,
) -> Result<Keys, SweepError> {
    let mut ty: Option<String> = None;
    for path in paths {
        let t = match check_path(path, base) {
            Ok(PathTarget::Key { ty, .. }) => ty,
            Ok(PathTarget::Table) => {
                return Err(
                    here.error(key_of, format!("`{path}` is a table; vary one of its keys"))
                );
            }
            Err(e) if e.kind == ErrorKind::UnknownKey => {
                let hint = e
                    .suggestion
                    .as_ref()
                    .map_or_else(String::new, |s| format!("; did you mean `{s}`?"));
                return Err(here.error(key_of, format!("`{path}` is not a scenario key{hint}")));
            }
            Err(e) => return Err(here.error(key_of, format!("`{path}`: {}", e.message))),
        };
        if ty.as_ref().is_some_and(|prev| *prev != t) {
            return Err(here.error(key_of, "the paths have different types".to_owned()));
        }
        ty = Some(t);
    }
    let ty = ty.unwrap_or_default();
    Ok(Keys {
        width: array_len(&ty),
        ty,
        first: paths.first().cloned().unwrap_or_default(),
    })
}

/// A grid: `values`, each of the keys' type.
fn grid(values: &[toml::Value], keys: &Keys, here: &Place<'_>) -> Result<ParamKind, SweepError> {
    if values.is_empty() {
        return Err(here.error("values", "`values` is empty".to_owned()));
    }
    let ty = &keys.ty;
    let mut out = Vec::new();
    for v in values {
        out.push(coerce(v, ty).ok_or_else(|| {
            here.error(
                "values",
                format!("value {} does not fit the key's type ({ty})", shown(v)),
            )
        })?);
    }
    Ok(ParamKind::Grid(out))
}

/// `distribution = "uniform"`: finite `low <= high` per component, float keys.
fn uniform(p: &ParameterSpec, keys: &Keys, here: &Place<'_>) -> Result<ParamKind, SweepError> {
    keys.need_float(Distribution::Uniform, here)?;
    let (lo, hi) = (
        keys.numbers("low", &p.low, here)?,
        keys.numbers("high", &p.high, here)?,
    );
    if lo
        .iter()
        .zip(&hi)
        .any(|(a, b)| !(a <= b && a.is_finite() && b.is_finite()))
    {
        return Err(here.error("high", "need finite low <= high".to_owned()));
    }
    Ok(ParamKind::Uniform(lo, hi))
}

/// `distribution = "normal"`: finite `mean` and `std >= 0` per component, float keys.
fn normal(p: &ParameterSpec, keys: &Keys, here: &Place<'_>) -> Result<ParamKind, SweepError> {
    keys.need_float(Distribution::Normal, here)?;
    let (m, s) = (
        keys.numbers("mean", &p.mean, here)?,
        keys.numbers("std", &p.std, here)?,
    );
    if s.iter().chain(&m).any(|x| !x.is_finite()) || s.iter().any(|x| *x < 0.0) {
        return Err(here.error("std", "need finite mean and std >= 0".to_owned()));
    }
    Ok(ParamKind::Normal(m, s))
}

/// `distribution = "integer"`: integers `low <= high`, integer keys.
fn integer(p: &ParameterSpec, keys: &Keys, here: &Place<'_>) -> Result<ParamKind, SweepError> {
    keys.need_integer(Distribution::Integer, here)?;
    let int = |key: &str, v: &Option<toml::Value>| match v {
        Some(toml::Value::Integer(x)) => Ok(*x),
        _ => Err(here.error(key, format!("`{key}` must be an integer"))),
    };
    let (lo, hi) = (int("low", &p.low)?, int("high", &p.high)?);
    if lo > hi {
        return Err(here.error("high", "need low <= high".to_owned()));
    }
    Ok(ParamKind::Integer(lo, hi))
}

/// `distribution = "seed"`: integer keys, no other key.
fn seed(keys: &Keys, here: &Place<'_>) -> Result<ParamKind, SweepError> {
    keys.need_integer(Distribution::Seed, here)?;
    Ok(ParamKind::Seed)
}

/// A TOML value in a message: floats as [`Num`] writes them (TOML's own text writes every
/// digit of `1e300`), arrays element by element.
fn shown(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(x) => Num(*x).to_string(),
        toml::Value::Array(a) => {
            let items: Vec<String> = a.iter().map(shown).collect();
            format!("[{}]", items.join(", "))
        }
        other => other.to_string(),
    }
}
