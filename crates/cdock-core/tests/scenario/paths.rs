//! Tests of `cdock_core::scenario::paths`.

#[allow(unused_imports)]
use cdock_core::scenario::paths::*;
#[allow(unused_imports)]
use cdock_core::scenario::*;
use cdock_core::scenario::{BUILTIN_TOML, PER_AXIS_TOML};

#[test]
fn a_scenario_round_trips_through_its_table_and_text() {
    for text in [
        PER_AXIS_TOML,
        BUILTIN_TOML,
        "",
        "[geometry]\napproach = \"glide\"\nglide_duration_s = 20000.0\n",
        "[controller]\nkind = \"lyapunov\"\n[simulation]\nduration_s = 0.1\n",
    ] {
        let s = Scenario::from_toml_str(text).unwrap();
        let back = Scenario::from_toml_str(&s.to_toml_string().unwrap()).unwrap();
        assert_eq!(back, s, "{text}");
        assert_eq!(back.build().unwrap(), s.build().unwrap());
        assert_eq!(
            Scenario::from_toml_table(&s.to_table().unwrap()).unwrap(),
            s
        );
    }
}

#[test]
fn overrides_set_keys_elements_and_remove_keys() {
    let demo = Scenario::from_toml_str(PER_AXIS_TOML).unwrap();
    let s = demo
        .with_overrides([
            ("controller.ptsmc.t1_s", Some(toml::Value::Integer(7200))),
            ("chaser.offset_lvlh_m[1]", Some(toml::Value::Float(-30.0))),
            ("simulation.duration_s", None),
        ])
        .unwrap();
    assert_eq!(s.controller.ptsmc.t1_s, 7200.0);
    assert_eq!(s.chaser.offset_lvlh_m, [0.0, -30.0, 0.0]);
    assert_eq!(s.simulation.duration_s, None);
    // Computed again: T1 + T2.
    assert_eq!(s.build().unwrap().config.duration_s, 7200.0 + 36_000.0);
    let same = demo.with_overrides(std::iter::empty()).unwrap();
    assert_eq!(same, demo);
}

#[test]
fn bad_overrides_name_the_path() {
    let demo = Scenario::from_toml_str(PER_AXIS_TOML).unwrap();
    let e = demo
        .with_overrides([("controller.ptsmc.t1", Some(toml::Value::Float(1.0)))])
        .unwrap_err();
    assert_eq!(e.kind, ErrorKind::UnknownKey);
    assert_eq!(e.suggestion.as_deref(), Some("controller.ptsmc.t1_s"));
    let e = demo
        .with_overrides([("chaser.mass_kg", Some(toml::Value::Float(-1.0)))])
        .unwrap_err();
    assert_eq!(
        (e.kind, e.path.as_str()),
        (ErrorKind::OutOfRange, "chaser.mass_kg")
    );
    let e = demo
        .with_overrides([(
            "staging.stage_mass_kg",
            Some(toml::Value::String("ten".into())),
        )])
        .unwrap_err();
    assert_eq!(e.kind, ErrorKind::WrongType);
    assert!(e.describe().contains("invalid type: string \"ten\""), "{e}");
    let e = demo
        .with_overrides([("chaser.offset_lvlh_m[3]", Some(toml::Value::Float(1.0)))])
        .unwrap_err();
    assert_eq!(e.kind, ErrorKind::OutOfRange);
    let e = demo
        .with_overrides([("orbit.classical", Some(toml::Value::Float(1.0)))])
        .unwrap_err();
    assert_eq!(e.kind, ErrorKind::WrongType);
}
