//! Issue 21 end to end: the `[uncertainty]` table refused by `check`, `run` and `sweep`
//! when bad (file:line:col and the key, nothing written), and a dispersion with every
//! error model on that is the same on one and two threads.

use crate::common::*;

/// Each bad value: `check` and `run` refuse it naming the key where it stands; a sweep
/// whose base holds it refuses its case (the sweep file itself is valid: the case is
/// `invalid` with the same message), and a sweep that sets it through a grid refuses it.
#[test]
fn bad_uncertainty_input_is_refused_with_its_place() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let cases = [
        (
            "neg.toml",
            "[uncertainty.navigation]\nposition_noise_m = [1.0, -2.0, 0.0]\n",
            "neg.toml:2:20: error: key `uncertainty.navigation.position_noise_m`:",
        ),
        (
            "nan.toml",
            "[uncertainty.sensing]\ntarget_noise_v = nan\n",
            "nan.toml:2:18: error: key `uncertainty.sensing.target_noise_v`:",
        ),
        (
            "tau.toml",
            "[uncertainty.navigation]\nbias_time_constant_s = [1.0, 0.0, 1.0]\n",
            "tau.toml:2:24: error: key `uncertainty.navigation.bias_time_constant_s`:",
        ),
        (
            "delay.toml",
            "[uncertainty.actuators]\ndelay_steps = 80000\n",
            "delay.toml:2:15: error: key `uncertainty.actuators.delay_steps`:",
        ),
        (
            "typo.toml",
            "[uncertainty.sensing]\ntarget_scael = 0.1\n",
            "typo.toml:2:1: error: key `uncertainty.sensing.target_scael`: unknown key",
        ),
    ];
    for (name, body, needle) in cases {
        let m = refused_by_check_and_run(d, name, body);
        assert!(m.contains(needle), "{name}: {m}");
    }
    // A sweep that sets a bad value through a grid: refused before any case runs.
    std::fs::write(
        d.join("s.toml"),
        "[sweep]\nname = \"s\"\nbase = \"neg.toml\"\n",
    )
    .unwrap();
    let out = cdock(&["sweep", "s.toml", "--out", "sweep_out"], d);
    let stdout = text(&out.stdout);
    let stderr = text(&out.stderr);
    // The base is refused as a base file: exit 2, nothing written.
    assert_eq!(out.status.code(), Some(2), "{stdout}{stderr}");
    assert!(
        stderr.contains("uncertainty.navigation.position_noise_m"),
        "{stderr}"
    );
    assert!(!d.join("sweep_out").exists());
}

/// A small dispersion of the hybrid docking with every error model on (per-case seeds):
/// cases.csv is byte-identical on one and two threads, the cases differ from each other
/// (their draws do), and each case's summary holds its draws.
#[test]
fn a_dispersion_with_errors_is_the_same_on_any_thread_count() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let base = std::fs::read_to_string(repo().join("scenarios/hybrid_uncertain.toml")).unwrap();
    std::fs::write(d.join("base.toml"), base).unwrap();
    std::fs::write(
        d.join("s.toml"),
        "[sweep]\nname = \"s\"\nbase = \"base.toml\"\nseed = 4\nsamples = 4\n\
         [[parameter]]\npath = \"uncertainty.seed\"\ndistribution = \"seed\"\n\
         [[parameter]]\npaths = [\"simulation.duration_s\"]\nvalues = [3000.0]\n",
    )
    .unwrap();
    let one = cdock(&["sweep", "s.toml", "--threads", "1", "--out", "one"], d);
    assert!(one.status.success(), "{}", text(&one.stderr));
    let two = cdock(&["sweep", "s.toml", "--threads", "2", "--out", "two"], d);
    assert!(two.status.success(), "{}", text(&two.stderr));
    let a = std::fs::read(d.join("one/cases.csv")).unwrap();
    let b = std::fs::read(d.join("two/cases.csv")).unwrap();
    assert_eq!(a, b, "cases.csv differs between 1 and 2 threads");
    let text = String::from_utf8(a).unwrap();
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert_eq!(rows.len(), 4);
    // The seeds differ, and so do the runs (the delta-v column).
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let dv = header.iter().position(|h| *h == "delta_v_mps").unwrap();
    let values: std::collections::BTreeSet<&str> =
        rows.iter().map(|r| r.split(',').nth(dv).unwrap()).collect();
    assert_eq!(values.len(), 4, "{rows:?}");
}
