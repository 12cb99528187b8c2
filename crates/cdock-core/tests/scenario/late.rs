//! Issue 24, classes 4 and 5 in the core: a run that fails after the check names the key
//! (located in the text, or only named for a table without text) and the time, as a
//! typed [`ScenarioError`] of kind `RunFailed` with the simulation's error as its source;
//! the check refuses the plasmas in which a craft cannot float whatever the run commands,
//! each of its conditions on its own.

use cdock_core::Error;
use cdock_core::charging::{CannotFloat, ChargingError, Craft, Unbalanced};
use cdock_core::control::{ControlError, PhiError};
use cdock_core::scenario::{BUILTIN_TOML, ErrorKind, Loaded};
use cdock_core::sim::SimError;

/// Before: `Loaded::run` returned the simulation's error alone ("controller failed at
/// t = 3 s: Phi argument ..."), with no key and no position.
#[test]
fn a_late_failure_is_a_located_run_failed_error_with_the_time() {
    let text = "[controller.ptsmc]\nt1_s = 1e12\n[simulation]\nduration_s = 600.0\n";
    let loaded = Loaded::from_text(text, "t.toml", "t").unwrap();
    let e = loaded.run().unwrap_err();
    assert_eq!(e.kind, ErrorKind::RunFailed);
    assert_eq!(e.path, "controller.ptsmc.t1_s");
    let l = e.location.as_ref().expect("located");
    assert_eq!((l.line, l.column), (2, 8));
    assert!(
        matches!(
            e.source,
            Some(Error::Sim(SimError::Controller {
                t_s: 3.0,
                source: ControlError::Phi(PhiError::Overflow { .. })
            }))
        ),
        "{:?}",
        e.source
    );
    assert!(
        e.display_in("t.toml").starts_with(
            "t.toml:2:8: error: key `controller.ptsmc.t1_s`: the run failed at t = 3 s: "
        ),
        "{e}"
    );
    // Through overrides (no text): the same key and time, no position.
    let o = Loaded::from_text("", "e.toml", "e")
        .unwrap()
        .with_overrides([
            ("controller.ptsmc.t1_s", Some(toml::Value::Float(1e12))),
            ("simulation.duration_s", Some(toml::Value::Float(600.0))),
        ])
        .unwrap();
    let e = o.run().unwrap_err();
    assert_eq!(
        (e.kind, e.path.as_str(), e.location.is_none()),
        (ErrorKind::RunFailed, "controller.ptsmc.t1_s", true)
    );
    assert!(e.to_string().contains("the run failed at t = 3 s"), "{e}");
}

/// The chaser floats with the truth plan (its devices drive out the plasma's own current
/// at the planned V_c), but a target without guns floats with no device current: without
/// electrons its current never changes sign. Before: `check` ok, the run failed at t = 0
/// or later naming `environment.plasma`.
#[test]
fn a_floating_target_that_cannot_float_is_refused_naming_the_density() {
    let text = format!(
        "{BUILTIN_TOML}\n[environment.plasma]\npreset = \"geo_moderate\"\nplan = \"truth\"\nelectron_density_m3 = 0.0\n[target.gun]\nkind = \"none\"\n"
    );
    let e = Loaded::from_text(&text, "t.toml", "t").unwrap_err();
    assert_eq!(e.path, "environment.plasma.electron_density_m3", "{e}");
    assert!(e.location.is_some());
    match e.source.clone() {
        Some(Error::Charging(ChargingError::CannotFloat(CannotFloat {
            craft: Craft::Target,
            case: Unbalanced::Floating,
            current_lo_a,
            current_hi_a,
            ..
        }))) => assert!(current_lo_a > 0.0 && current_hi_a > 0.0),
        other => panic!("{other:?}: {e}"),
    }
    // With its bipolar guns it holds V_t against the same plasma: accepted.
    let held = text.replace("kind = \"none\"", "kind = \"bipolar\"");
    Loaded::from_text(&held, "t.toml", "t").unwrap();
}

/// A plasma that carries no current at all (no electrons, no ions, no photoelectrons):
/// no allowed V_c has a current off both ends' by more than the charge balance's
/// rounding, and the truth plan cannot float the chaser.
#[test]
fn a_truth_plan_in_a_plasma_without_current_is_refused() {
    let text = format!(
        "{BUILTIN_TOML}\n[environment.plasma]\npreset = \"geo_moderate\"\nplan = \"truth\"\nelectron_density_m3 = 0.0\nion_density_m3 = 0.0\nphotoelectron_current_density_a_m2 = 0.0\n"
    );
    let e = Loaded::from_text(&text, "t.toml", "t").unwrap_err();
    assert_eq!(e.path, "environment.plasma.electron_density_m3", "{e}");
    assert!(
        matches!(
            e.source,
            Some(Error::Charging(ChargingError::CannotFloat(CannotFloat {
                craft: Craft::Chaser,
                case: Unbalanced::Truth { .. },
                ..
            })))
        ),
        "{e}"
    );
    assert!(
        e.to_string().contains("at the allowed chaser potentials"),
        "{e}"
    );
}

/// The constant plan within the charge balance's rounding: 1e-12 electrons per m^3 give
/// -3e-21 A at +400 kV, below the rounding of the charge balance (half an ulp of the
/// 0.5 mA emitters, 5.6e-20 A); the root then exists only while the rounding has one sign
/// (before: failed at t = 3 s). A density of 1 m^-3 (-3e-9 A) is well beyond it:
/// accepted.
#[test]
fn the_constant_plan_needs_a_crossing_beyond_the_rounding() {
    let table = |n_e: &str| {
        format!(
            "{BUILTIN_TOML}\n[environment.plasma]\npreset = \"geo_moderate\"\nelectron_density_m3 = {n_e}\n"
        )
    };
    let e = Loaded::from_text(&table("1e-12"), "t.toml", "t").unwrap_err();
    match e.source.clone() {
        Some(Error::Charging(ChargingError::CannotFloat(CannotFloat {
            craft: Craft::Chaser,
            current_hi_a,
            case: Unbalanced::Constant { tolerance_a, .. },
            ..
        }))) => {
            assert!(current_hi_a < 0.0 && current_hi_a > -tolerance_a, "{e}");
        }
        other => panic!("{other:?}: {e}"),
    }
    Loaded::from_text(&table("1.0"), "t.toml", "t").unwrap();
}

/// A current beyond f64 is named by its component's key, even when the check could
/// evaluate the others. Before: "key `allocation`: ... I_env (A) must be finite, got
/// -inf".
#[test]
fn a_non_finite_current_names_its_component() {
    let text = format!(
        "{BUILTIN_TOML}\n[environment.plasma]\npreset = \"geo_moderate\"\nplan = \"truth\"\nion_density_m3 = 2e6\nelectron_temperature_ev = 1e300\n"
    );
    let e = Loaded::from_text(&text, "t.toml", "t").unwrap_err();
    assert_eq!(e.path, "environment.plasma.electron_temperature_ev", "{e}");
    assert!(
        matches!(
            e.source,
            Some(Error::Charging(ChargingError::NonFiniteCurrent {
                craft: Craft::Chaser,
                component: cdock_core::charging::Component::Electron,
                ..
            }))
        ),
        "{e}"
    );
}
