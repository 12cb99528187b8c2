//! `[environment.plasma]` in the scenario: every key checked against its range by the
//! `first_invalid` walk and named by its dotted path, the keys across each other at
//! build, the table built into the allocated actuation, `preset = "none"` building
//! exactly today's run.

use cdock_core::charging::PlasmaPreset;
use cdock_core::scenario::*;
use cdock_core::sim::Actuation;

/// The error of loading `text`: its kind, key path and line.
fn err_of(text: &str) -> (ErrorKind, String, Option<usize>) {
    let e = Loaded::from_text(text, "t.toml", "t").unwrap_err();
    (e.kind, e.path.clone(), e.location.as_ref().map(|l| l.line))
}

const ALLOCATED: &str = "[actuator]\nlimit = \"allocated\"\n";

#[test]
fn bad_plasma_keys_are_named_by_their_path() {
    let cases = [
        (
            "[environment.plasma]\npreset = \"geo_worst_case\"\nelectron_density_m3 = -1.0\n",
            ErrorKind::OutOfRange,
            "environment.plasma.electron_density_m3",
        ),
        (
            "[environment.plasma]\npreset = \"geo_moderate\"\nion_temperature_ev = nan\n",
            ErrorKind::OutOfRange,
            "environment.plasma.ion_temperature_ev",
        ),
        (
            "[environment.plasma]\npreset = \"geo_moderate\"\n[environment.plasma.target]\narea_m2 = -2.0\n",
            ErrorKind::OutOfRange,
            "environment.plasma.target.area_m2",
        ),
        (
            "[environment.plasma]\npreset = \"geo_moderate\"\n[environment.plasma.chaser]\narea_m2 = 2.0\nsunlit_area_m2 = 3.0\n",
            ErrorKind::OutOfRange,
            "environment.plasma.chaser.sunlit_area_m2",
        ),
        // The default sunlit area pi R^2 = 3.14 m^2 above a given total area.
        (
            "[environment.plasma]\npreset = \"geo_moderate\"\n[environment.plasma.chaser]\narea_m2 = 2.0\n",
            ErrorKind::OutOfRange,
            "environment.plasma.chaser.sunlit_area_m2",
        ),
        (
            "[environment.plasma]\npreset = \"geo_moderate\"\nsun_direction_eci = [0.0, 2.0, 0.0]\n",
            ErrorKind::OutOfRange,
            "environment.plasma.sun_direction_eci",
        ),
        (
            "[environment.plasma]\nelectron_temperature_ev = 10.0\n",
            ErrorKind::Conflict,
            "environment.plasma.electron_temperature_ev",
        ),
        (
            "[environment.plasma]\npreset = \"geo_worst\"\n",
            ErrorKind::WrongType,
            "environment.plasma.preset",
        ),
        (
            "[environment.plasma]\npreset = \"geo_moderate\"\nelectron_density = 1.0\n",
            ErrorKind::UnknownKey,
            "environment.plasma.electron_density",
        ),
    ];
    for (table, kind, path) in cases {
        // Checked with or without allocated actuation.
        for text in [table.to_owned(), format!("{ALLOCATED}{table}")] {
            let (k, p, line) = err_of(&text);
            assert_eq!((k, p.as_str()), (kind, path), "{text}");
            assert!(line.is_some(), "{text}: no location");
        }
    }
}

#[test]
fn a_plasma_table_builds_into_the_allocated_actuation() {
    let text = format!(
        "{ALLOCATED}[environment.plasma]\npreset = \"geo_worst_case\"\nion_density_m3 = 3e5\n[environment.plasma.target]\ncapacitance_f = 2e-10\n"
    );
    let built = Scenario::from_toml_str(&text).unwrap().build().unwrap();
    let Actuation::Allocated(a) = built.config.actuation else {
        panic!("not allocated")
    };
    let p = a.plasma.expect("a plasma");
    assert_eq!(p.environment.plasma().electron_temperature_ev(), 12e3);
    assert_eq!(p.environment.plasma().ion_density_m3(), 3e5);
    assert_eq!(p.target.capacitance_f, Some(2e-10));
    assert_eq!((p.radius_chaser_m, p.radius_target_m), (1.0, 1.0));
    assert!(
        built
            .warnings
            .iter()
            .all(|w| !w.contains("environment.plasma"))
    );

    // Without allocated actuation it is checked, and the run says it is not used.
    let text = "[environment.plasma]\npreset = \"geo_moderate\"\n";
    let built = Scenario::from_toml_str(text).unwrap().build().unwrap();
    assert!(
        built
            .warnings
            .iter()
            .any(|w| w.contains("[environment.plasma]") && w.contains("not used")),
        "{:?}",
        built.warnings
    );
}

#[test]
fn preset_none_builds_exactly_todays_run() {
    let today = Scenario::from_toml_str(BUILTIN_TOML).unwrap();
    assert_eq!(today.environment.plasma.preset, PlasmaPreset::None);
    let with_none = Scenario::from_toml_str(&format!(
        "{BUILTIN_TOML}\n[environment.plasma]\npreset = \"none\"\n[environment.plasma.chaser]\narea_m2 = 20.0\n"
    ))
    .unwrap();
    let (a, b) = (today.build().unwrap(), with_none.build().unwrap());
    assert_eq!(a.config, b.config);
    assert_eq!(a.warnings, b.warnings);
    let Actuation::Allocated(alloc) = a.config.actuation else {
        panic!("the built-in run is allocated")
    };
    assert_eq!(alloc.plasma, None);
}
