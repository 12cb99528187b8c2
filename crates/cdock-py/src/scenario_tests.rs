//! Unit tests of the scenario binding (`scenario.rs`).

use super::*;
use cdock_core::scenario::PER_AXIS_TOML;

#[test]
fn overrides_mark_the_source_once() {
    let d = load_text(PER_AXIS_TOML, "per_axis", "per_axis.toml").unwrap();
    let o = with_overrides(
        &d,
        &[(
            "staging.separations".to_owned(),
            Some(toml::Value::Integer(0)),
        )],
    )
    .unwrap();
    assert_eq!(o.label, "per_axis.toml with overrides");
    assert_eq!(o.scenario.staging.separations, 0);
    let oo = with_overrides(&o, &[]).unwrap();
    assert_eq!(oo.label, "per_axis.toml with overrides");
    assert_eq!(oo.name(), "per_axis");
}

#[test]
fn scenario_errors_read_like_the_cli() {
    let e = load_text("[chaser]\nmass_kg = -1.0\n", "x", "x.toml").unwrap_err();
    let m = e.to_string();
    assert!(
        m.starts_with("x.toml:2:11: error: key `chaser.mass_kg`:"),
        "{m}"
    );
    let a = e.attributes();
    assert_eq!((a.line, a.column), (Some(2), Some(11)));
    assert_eq!(a.key.as_deref(), Some("chaser.mass_kg"));
    assert_eq!(a.kind, Some("out_of_range"));
}
