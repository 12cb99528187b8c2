//! Issue 24, classes 9 and 10 end to end: sizes that grow a file or a figure with the
//! input have limits that `check` enforces and `cdock plot` keeps on hand-edited results;
//! numbers in messages have at most 6 significant digits; `cdock plot` names the line and
//! column of a value it cannot read. Each test's doc says what the branch point (f0c9851)
//! did instead.

use crate::common::*;

/// The longest run of consecutive digits in `s`.
fn longest_digit_run(s: &str) -> usize {
    s.split(|c: char| !c.is_ascii_digit())
        .map(str::len)
        .max()
        .unwrap_or(0)
}

/// f0c9851 wrote `e = 1000...(301 digits)` for `e = 1e300` and the same 301 digits in
/// serde's "invalid type: floating point `1000...0.0`", and a final mass of
/// `-1234567800000...(301 digits) kg`.
#[test]
fn numbers_in_messages_have_at_most_six_significant_digits() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let cases = [
        // A range check (check::BadParameter).
        (
            "e.toml",
            "[orbit.classical]\ne = 1e300\n",
            "e.toml:2:5: error: key `orbit.classical.e`: e = 1e300 must be [0, 1)",
        ),
        (
            "e7.toml",
            "[orbit.classical]\ne = 1.2345678e300\n",
            "key `orbit.classical.e`: e = 1.23457e300 must be [0, 1)",
        ),
        // A core error's Display (staging::StagingError), a cross-key check of the build.
        (
            "stage.toml",
            "[staging]\nstage_mass_kg = 1.2345678e300\n",
            "key `staging.stage_mass_kg`: final mass m_0 - N m_s - propellant budget = \
             -3.7037e300 kg (after N = 3 separations) must be > 0",
        ),
        // serde's text of a float where an integer belongs.
        (
            "sep.toml",
            "[staging]\nseparations = 1e300\n",
            "key `staging.separations`: invalid type: floating point `1e300`",
        ),
        (
            "small.toml",
            "[simulation]\ncontrol_period_s = -1.2345678e-300\n",
            "key `simulation.control_period_s`: control_period_s = -1.23457e-300 s must be > 0",
        ),
    ];
    for (name, body, needle) in cases {
        let m = refused_by_check_and_run(d, name, body);
        assert!(m.contains(needle), "{name}: {m}");
        assert!(longest_digit_run(&m) <= 6, "{name}: {m}");
    }
    // A sweep's grid value that does not fit its key (TOML's text wrote every digit).
    std::fs::write(
        d.join("sw.toml"),
        "[sweep]\n[[parameter]]\npath = \"staging.separations\"\nvalues = [1.5e300]\n",
    )
    .unwrap();
    let o = cdock(&["sweep", "sw.toml", "--out", "sw"], d);
    let m = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{m}");
    assert!(
        m.contains("parameter 1: value 1.5e300 does not fit the key's type (integer)"),
        "{m}"
    );
    assert!(longest_digit_run(&m) <= 6, "{m}");
}
