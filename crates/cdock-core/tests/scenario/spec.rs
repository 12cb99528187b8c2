//! Tests of `cdock_core::scenario::spec`.

use cdock_core::param::DefaultKind::Value;
use cdock_core::param::{Settings, Table};
#[allow(unused_imports)]
use cdock_core::scenario::spec::*;
#[allow(unused_imports)]
use cdock_core::scenario::*;
use serde::Deserialize;
use serde::de::{self, Deserializer, Visitor};

/// A deserializer that records the field names serde asks for and then fails: the
/// serde side of each table's key list.
struct Fields(Vec<&'static str>);

#[derive(Debug)]
struct Stop;
impl core::fmt::Display for Stop {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("stop")
    }
}
impl std::error::Error for Stop {}
impl de::Error for Stop {
    fn custom<T: core::fmt::Display>(_: T) -> Self {
        Stop
    }
}

impl<'de> Deserializer<'de> for &mut Fields {
    type Error = Stop;
    fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Stop> {
        Err(Stop)
    }
    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        fields: &'static [&'static str],
        _: V,
    ) -> Result<V::Value, Stop> {
        self.0 = fields.to_vec();
        Err(Stop)
    }
    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes
        byte_buf option unit unit_struct newtype_struct seq tuple tuple_struct map enum
        identifier ignored_any
    }
}

fn fields<T: for<'de> Deserialize<'de>>() -> Vec<&'static str> {
    let mut f = Fields(Vec::new());
    let _ = T::deserialize(&mut f);
    let mut v = f.0;
    v.sort_unstable();
    v
}

fn documented<T: Settings>() -> Vec<&'static str> {
    let mut v: Vec<&str> = T::FIELDS
        .iter()
        .map(|k| k.key)
        .chain(T::TABLES.iter().copied())
        .collect();
    v.sort_unstable();
    v
}

/// The hand-written table (`[orbit.mee]`) lists exactly its serde fields; the
/// declared ones do by construction, checked here for two of them.
#[test]
fn documented_keys_are_exactly_the_serde_fields() {
    assert_eq!(documented::<MeeSpec>(), fields::<MeeSpec>());
    assert_eq!(documented::<Scenario>(), fields::<Scenario>());
    assert_eq!(documented::<AllocationSpec>(), fields::<AllocationSpec>());
    let paths: Vec<String> = tables().into_iter().map(|t| t.path).collect();
    // 34 + [uncertainty] and its navigation, sensing and actuators tables.
    assert_eq!(paths.len(), 38, "{paths:?}");
    assert!(paths.contains(&"environment.plasma.target".to_owned()));
    assert!(paths.contains(&"target.gun".to_owned()));
    assert!(paths.contains(&"perturbations.chaser.disturbance".to_owned()));
}

#[test]
fn every_value_default_is_present_and_of_the_documented_type() {
    for t in tables() {
        for k in t.fields {
            if k.default != Value {
                continue;
            }
            let v = t
                .defaults
                .get(k.key)
                .unwrap_or_else(|| panic!("[{}] {} has no default", t.path, k.key));
            let ty = match v {
                toml::Value::Float(_) => "float".to_owned(),
                toml::Value::Integer(_) => "integer".to_owned(),
                toml::Value::Boolean(_) => "boolean".to_owned(),
                toml::Value::String(_) => "string".to_owned(),
                toml::Value::Array(a) => format!("array of {} floats", a.len()),
                other => other.type_str().to_owned(),
            };
            assert_eq!(ty, k.ty, "[{}] {}", t.path, k.key);
        }
    }
}

/// Every default lies in its own documented range.
#[test]
fn the_defaults_are_valid() {
    assert_eq!(Scenario::default().first_invalid(""), None);
}

#[test]
fn floats_are_written_so_that_toml_reads_them_back_as_floats() {
    for x in [
        0.0,
        1.0,
        36_000.0,
        42_164e3,
        1e-13,
        0.45,
        3.986_004_418e14,
        f64::INFINITY,
    ] {
        let s = format_float(x);
        let v: toml::Table = toml::from_str(&format!("x = {s}")).unwrap();
        assert_eq!(v["x"].as_float(), Some(x), "{s}");
    }
}
