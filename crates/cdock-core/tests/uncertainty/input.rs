//! Bad `[uncertainty]` input is refused with the key's whole path and its position.

use cdock_core::scenario::{ErrorKind, Loaded};

fn refused(text: &str) -> cdock_core::scenario::ScenarioError {
    match Loaded::from_text(text, "u.toml", "u") {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e,
    }
}

#[test]
fn bad_values_name_the_key_and_where_it_is() {
    let cases: &[(&str, &str, ErrorKind, (usize, usize))] = &[
        (
            "[uncertainty.navigation]\nposition_noise_m = [1.0, -2.0, 0.0]\n",
            "uncertainty.navigation.position_noise_m",
            ErrorKind::OutOfRange,
            (2, 20),
        ),
        (
            "[uncertainty.sensing]\ntarget_noise_v = nan\n",
            "uncertainty.sensing.target_noise_v",
            ErrorKind::OutOfRange,
            (2, 18),
        ),
        (
            "[uncertainty.navigation]\nbias_time_constant_s = [0.0, 1.0, 1.0]\n",
            "uncertainty.navigation.bias_time_constant_s",
            ErrorKind::OutOfRange,
            (2, 24),
        ),
        (
            "[uncertainty.sensing]\ntarget_scale = 0.5\n",
            "uncertainty.sensing.target_scale",
            ErrorKind::OutOfRange,
            (2, 16),
        ),
        (
            "[uncertainty.actuators]\ndelay_steps = 20000\n",
            "uncertainty.actuators.delay_steps",
            ErrorKind::OutOfRange,
            (2, 15),
        ),
        (
            "[uncertainty.actuators]\ndelay_steps = 3000\n[simulation]\nduration_s = 3000.0\n",
            "uncertainty.actuators.delay_steps",
            ErrorKind::OutOfRange,
            (2, 15),
        ),
        (
            "[uncertainty.actuators]\ndelay_stepz = 1\n",
            "uncertainty.actuators.delay_stepz",
            ErrorKind::UnknownKey,
            (2, 1),
        ),
        (
            // Actuator errors need allocated actuation (the default; here the per-axis one).
            "[uncertainty.actuators]\nemitter_scale = 0.01\n[actuator]\nlimit = \"thrusters\"\n",
            "uncertainty.actuators.emitter_scale",
            ErrorKind::Conflict,
            (2, 17),
        ),
    ];
    for (text, path, kind, (line, column)) in cases {
        let e = refused(text);
        assert_eq!(
            (&e.path, e.kind),
            (&(*path).to_owned(), *kind),
            "{text}: {e}"
        );
        let at = e
            .location
            .as_ref()
            .unwrap_or_else(|| panic!("{text}: no position: {e}"));
        assert_eq!((at.line, at.column), (*line, *column), "{text}: {e}");
    }
    // A delay beyond the run names the run length; the misspelt key the nearest one.
    let e =
        refused("[uncertainty.actuators]\ndelay_steps = 3000\n[simulation]\nduration_s = 3000.0\n");
    assert!(
        e.to_string()
            .contains("3000 s, which is not shorter than the run (3000 s)"),
        "{e}"
    );
    let e = refused("[uncertainty.actuators]\ndelay_stepz = 1\n");
    assert_eq!(e.suggestion.as_deref(), Some("delay_steps"));
}
