//! Issue 14, classes 4 to 7 end to end: bad input is refused with exit 2 by `check` and
//! `run` alike, naming the file, line, column and key. Each test's doc says what main
//! (a23fc64) did instead.

use crate::common::*;

/// Main's `check` said ok for these and `run` failed at t = 0 with exit 1 (`t1_s = 1e20`:
/// "controller failed at t = 0 s: Phi argument ... exp() overflows"), or ran a scenario
/// whose array had extra elements (exit 0), or named another key.
#[test]
fn check_refuses_what_run_would_fail_on_at_t0_naming_the_key() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let m = refused_by_check_and_run(d, "t1.toml", "[controller.ptsmc]\nt1_s = 1e20\n");
    assert!(
        m.starts_with(
            "t1.toml:2:8: error: key `controller.ptsmc.t1_s`: the run would fail at t = 0"
        ),
        "{m}"
    );
    let m = refused_by_check_and_run(
        d,
        "arr.toml",
        "[chaser]\noffset_lvlh_m = [0.0, -50.0, 0.0, \"not a number\", [1], nan]\n",
    );
    assert!(
        m.starts_with("arr.toml:2:17: error: key `chaser.offset_lvlh_m`: 6 elements"),
        "{m}"
    );
    let m = refused_by_check_and_run(d, "a.toml", "[orbit.classical]\na_m = 1.0\n");
    assert!(
        m.starts_with("a.toml:2:7: error: key `orbit.classical.a_m`"),
        "{m}"
    );
    let m = refused_by_check_and_run(
        d,
        "dock.toml",
        "[chaser]\noffset_lvlh_m = [0.0, -2.5, 0.0]\n",
    );
    assert!(m.starts_with("dock.toml:2:17: error: key `chaser.offset_lvlh_m`: the chaser starts at the docking point"), "{m}");
    let m = refused_by_check_and_run(
        d,
        "dup.toml",
        "[chaser]\nmass_kg = 100.0\nmass_kg = 120.0\n",
    );
    assert!(
        m.starts_with("dup.toml:3:1: error: key `chaser.mass_kg`: given twice"),
        "{m}"
    );
}

/// Main aborted on `samples = 4294967295` ("memory allocation of 137438953440 bytes
/// failed", exit 134) and accepted `samples = 50000000`; duplicate parameter paths ran.
#[test]
fn sweeps_beyond_the_case_limit_or_with_duplicate_paths_exit_2() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    for samples in ["4294967295", "50000000"] {
        std::fs::write(
            d.join("big.toml"),
            format!("[sweep]\nsamples = {samples}\n"),
        )
        .unwrap();
        let o = cdock(&["sweep", "big.toml", "--out", "out"], d);
        assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
        let m = text(&o.stderr);
        assert!(
            m.starts_with("big.toml:2:11: error: key `sweep.samples`"),
            "{m}"
        );
        assert!(m.contains(&format!("{samples} cases")), "{m}");
        assert!(m.contains("at most 1000000 cases"), "{m}");
        assert!(!d.join("out").exists());
    }
    std::fs::write(
        d.join("dup.toml"),
        "[sweep]\n[[parameter]]\npath = \"chaser.mass_kg\"\nvalues = [100.0]\n[[parameter]]\npath = \"chaser.mass_kg\"\nvalues = [120.0]\n",
    )
    .unwrap();
    let o = cdock(&["sweep", "dup.toml", "--out", "out"], d);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    let m = text(&o.stderr);
    assert!(
        m.starts_with("dup.toml:6:8: error: key `parameter[1].path`"),
        "{m}"
    );
}
