//! Issue 14, classes 4 to 7: strict input, errors that name the key the user wrote with
//! its line and column, sizes checked before allocating, and a scenario that builds does
//! not fail at `t = 0`. Each test's doc says what main (a23fc64) did instead.

use cdock_core::scenario::sweep::MAX_CASES;
use cdock_core::scenario::*;

fn no_base(_: &str) -> Result<(String, String), String> {
    Err("no base files here".to_owned())
}

/// The error of loading `text`, with its key path and (line, column).
fn err_of(text: &str) -> (ScenarioError, String, Option<(usize, usize)>) {
    let e = Loaded::from_text(text, "t.toml", "t").unwrap_err();
    let path = e.path.clone();
    let at = e.location.as_ref().map(|l| (l.line, l.column));
    (e, path, at)
}

/// The sweep-file error of `text`: its message and (line, column).
fn sweep_err(text: &str) -> (String, Option<(usize, usize)>) {
    match Sweep::parse(text, "s.toml", "s", no_base).unwrap_err() {
        SweepError::Sweep { message, location } => (message, location.map(|l| (l.line, l.column))),
        other => panic!("not an error of the sweep file: {other}"),
    }
}

/// Fixed-length arrays take exactly their length, in a file: main read the first N
/// elements and ignored the rest (`[0.0, -50.0, 0.0, "not a number", [1], nan]` passed
/// `check`), for every `[f64; N]` key, also inside an `Option` or a list.
#[test]
fn fixed_length_arrays_in_a_file_take_exactly_their_length() {
    let cases = [
        (
            "[chaser]\noffset_lvlh_m = [0.0, -50.0, 0.0, \"not a number\", [1], nan]\n",
            "chaser.offset_lvlh_m",
            "6 elements",
        ),
        (
            "[chaser]\nvelocity_lvlh_mps = [0.0, 0.0, 0.0, 1.0]\n",
            "chaser.velocity_lvlh_mps",
            "4 elements",
        ),
        (
            "[geometry]\ndocking_axis_lvlh = [0.0, -1.0, 0.0, 0.0, 0.0]\n",
            "geometry.docking_axis_lvlh",
            "5 elements",
        ),
        (
            "[actuator]\nlimit = \"force\"\nforce_max_n = [1e-3, 1e-3, 1e-3, 1e-3]\n",
            "actuator.force_max_n",
            "4 elements",
        ),
        (
            "[controller]\nkind = \"lyapunov\"\n[controller.lyapunov]\ngains_per_s = [1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4]\n",
            "controller.lyapunov.gains_per_s",
            "7 elements",
        ),
        (
            "[perturbations.chaser.srp]\nenabled = true\nsun_direction_eci = [1.0, 0.0, 0.0, \"x\"]\n",
            "perturbations.chaser.srp.sun_direction_eci",
            "4 elements",
        ),
        (
            "[actuator]\nlimit = \"allocated\"\n[actuator.thrusters]\ndirections_body = [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 7.0], [0.0, 1.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, -1.0]]\n",
            "actuator.thrusters.directions_body",
            "4 elements",
        ),
    ];
    for (text, key, what) in cases {
        let (e, path, at) = err_of(text);
        assert_eq!(path, key, "{text}: {e}");
        assert!(e.message.contains(what), "{text}: {e}");
        assert!(e.message.contains("exactly"), "{text}: {e}");
        let last = text.lines().count();
        assert_eq!(at.map(|(l, _)| l), Some(last), "{text}: {e}");
    }
    // Too few is refused as before, the right length still reads.
    let (_, path, _) = err_of("[chaser]\noffset_lvlh_m = [0.0, -50.0]\n");
    assert_eq!(path, "chaser.offset_lvlh_m");
    let l = Loaded::from_text("[chaser]\noffset_lvlh_m = [0, -60.0, 1.0]\n", "t", "t").unwrap();
    assert_eq!(l.scenario.chaser.offset_lvlh_m, [0.0, -60.0, 1.0]);
}

/// The same from a table (a Python dict) and from overrides: main accepted the extra
/// elements here too.
#[test]
fn fixed_length_arrays_from_tables_and_overrides_take_exactly_their_length() {
    let mut chaser = toml::Table::new();
    let long = toml::Value::Array(vec![
        0.0.into(),
        (-50.0).into(),
        0.0.into(),
        "not a number".into(),
        toml::Value::Array(vec![1.into()]),
        f64::NAN.into(),
    ]);
    chaser.insert("offset_lvlh_m".into(), long.clone());
    let mut table = toml::Table::new();
    table.insert("chaser".into(), toml::Value::Table(chaser));
    let e = Loaded::from_table(table, "<dict>", "scenario").unwrap_err();
    assert_eq!(e.path, "chaser.offset_lvlh_m", "{e}");
    assert!(e.message.contains("6 elements"), "{e}");

    let base = Loaded::from_text(PER_AXIS_TOML, "per_axis.toml", "per_axis").unwrap();
    let e = base
        .with_overrides([("chaser.offset_lvlh_m", Some(long))])
        .unwrap_err();
    assert_eq!(e.path, "chaser.offset_lvlh_m", "{e}");
    let four = toml::Value::Array(vec![1.0.into(), 0.0.into(), 0.0.into(), 0.0.into()]);
    let e = base
        .with_overrides([("geometry.docking_axis_lvlh", Some(four))])
        .unwrap_err();
    assert_eq!(e.path, "geometry.docking_axis_lvlh", "{e}");
    assert!(e.message.contains("4 elements"), "{e}");
}

/// A duplicate TOML key names the key path and its line: main said only "duplicate key"
/// (with the line), naming no key.
#[test]
fn duplicate_keys_name_the_key() {
    let cases = [
        (
            "[chaser]\nmass_kg = 100.0\nmass_kg = 120.0\n",
            "chaser.mass_kg",
            3,
        ),
        (
            "chaser.mass_kg = 100.0\nchaser.mass_kg = 120.0\n",
            "chaser.mass_kg",
            2,
        ),
        (
            "[orbit.classical]\na_m = 42164e3\n[chaser]\noffset_lvlh_m = [\n  0.0,\n  -50.0,\n  0.0,\n]\n[orbit.classical]\ne = 0.1\n",
            "orbit.classical",
            9,
        ),
        (
            "chaser = { mass_kg = 100.0, mass_kg = 120.0 }\n",
            "chaser.mass_kg",
            1,
        ),
        (
            "[actuator.thrusters]\ndirections_body = [\n  [1.0, 0.0, 0.0],\n  [-1.0, 0.0, 0.0],\n]\ncurrent_max_a = 1e-3\n\"current_max_a\" = 2e-3\n",
            "actuator.thrusters.current_max_a",
            7,
        ),
    ];
    for (text, key, line) in cases {
        let (e, path, at) = err_of(text);
        assert_eq!(e.kind, ErrorKind::Syntax, "{text}: {e}");
        assert_eq!(path, key, "{text}: {e}");
        assert_eq!(at.map(|(l, _)| l), Some(line), "{text}: {e}");
        assert!(e.describe().contains("given twice"), "{e}");
    }
}

/// Two sweep parameters on one key are refused: main ran the sweep, the later parameter
/// silently winning (the example made 2 invalid cases).
#[test]
fn sweep_parameters_may_not_set_one_key_twice() {
    let cases = [
        (
            "[sweep]\n[[parameter]]\npath = \"chaser.mass_kg\"\nvalues = [100.0, 120.0]\n[[parameter]]\npath = \"chaser.mass_kg\"\nvalues = [130.0]\n",
            "parameter[1].path",
            6,
        ),
        (
            "[sweep]\n[[parameter]]\npath = \"chaser.offset_lvlh_m[1]\"\nvalues = [-50.0]\n[[parameter]]\npath = \"chaser.offset_lvlh_m[1]\"\ndistribution = \"uniform\"\nlow = -60.0\nhigh = -40.0\n",
            "parameter[1].path",
            6,
        ),
        (
            "[sweep]\n[[parameter]]\npaths = [\"controller.ptsmc.t1_s\", \"controller.ptsmc.t1_s\"]\nvalues = [36000.0]\n",
            "parameter[0].paths",
            3,
        ),
    ];
    for (text, key, line) in cases {
        let (message, at) = sweep_err(text);
        assert!(message.starts_with(&format!("key `{key}`")), "{message}");
        assert!(message.contains("varied once"), "{message}");
        assert_eq!(at.map(|(l, _)| l), Some(line), "{message}");
    }
    // Different elements of one array are different keys; a whole array and then one
    // of its elements vary them differently.
    let ok = "[sweep]\n[[parameter]]\npath = \"chaser.offset_lvlh_m[0]\"\nvalues = [0.0, 1.0]\n[[parameter]]\npath = \"chaser.offset_lvlh_m[2]\"\nvalues = [0.0, 1.0]\n";
    assert_eq!(
        Sweep::parse(ok, "s.toml", "s", no_base)
            .unwrap()
            .case_count(),
        Some(4)
    );
    let ok = "[sweep]\n[[parameter]]\npath = \"chaser.offset_lvlh_m\"\nvalues = [[0.0, -50.0, 0.0]]\n[[parameter]]\npath = \"chaser.offset_lvlh_m[2]\"\nvalues = [0.0, 1.0]\n";
    assert!(Sweep::parse(ok, "s.toml", "s", no_base).is_ok());
}

/// A target orbit smaller than the chaser's offset blames the orbit's key: main blamed
/// `chaser.velocity_lvlh_mps` ("eccentricity e = 125074 ...") for `a_m = 1.0`.
#[test]
fn an_orbit_too_small_for_the_offset_blames_the_orbit() {
    let (e, path, at) = err_of("[orbit.classical]\na_m = 1.0\n");
    assert_eq!(path, "orbit.classical.a_m", "{e}");
    assert_eq!(at, Some((2, 7)), "{e}");
    assert!(e.message.contains("offset"), "{e}");
    let (e, path, at) =
        err_of("[orbit.mee]\np_m = 20.0\nf = 0.0\ng = 0.0\nh = 0.0\nk = 0.0\nl_deg = 0.0\n");
    assert_eq!(path, "orbit.mee.p_m", "{e}");
    assert_eq!(at.map(|(l, _)| l), Some(2), "{e}");
    // A velocity beyond escape at a sensible orbit still blames the velocity.
    let (e, path, _) = err_of("[chaser]\nvelocity_lvlh_mps = [0.0, 1e4, 0.0]\n");
    assert_eq!(path, "chaser.velocity_lvlh_mps", "{e}");
}

/// A chaser placed at the docking point says so: main reported
/// "`controller.ptsmc.length_scale_m` = 0 m must be > 0", a key the file did not set.
#[test]
fn a_chaser_at_the_docking_point_says_so() {
    for (text, line) in [
        ("[chaser]\noffset_lvlh_m = [0.0, -2.5, 0.0]\n", 2),
        (
            "[geometry]\ndocking_axis_lvlh = [1.0, 0.0, 0.0]\nradius_target_m = 2.0\nmargin_m = 1.0\n[chaser]\noffset_lvlh_m = [4.0, 0.0, 0.0]\n",
            6,
        ),
    ] {
        let (e, path, at) = err_of(text);
        assert_eq!(path, "chaser.offset_lvlh_m", "{e}");
        assert_eq!(at.map(|(l, _)| l), Some(line), "{e}");
        assert!(e.message.contains("docking point"), "{e}");
    }
    // With its own length scale, a start at the docking point is a valid scenario.
    Loaded::from_text(
        "[chaser]\noffset_lvlh_m = [0.0, -2.5, 0.0]\n[controller.ptsmc]\nlength_scale_m = 10.0\n",
        "t",
        "t",
    )
    .unwrap();
}

/// Errors of the sweep file name the key path with the line and column: main gave raw
/// serde text (`invalid type: string "x", expected u32`, `unknown field `valus``) without
/// the key path, `sweep.samples must be >= 1` without a line, and an inline
/// `[scenario]`'s errors without a line.
#[test]
fn sweep_file_errors_name_the_key_and_its_place() {
    let (m, at) = sweep_err("[sweep]\nsamples = \"x\"\n");
    assert!(m.starts_with("key `sweep.samples`"), "{m}");
    assert!(m.ends_with("expected an integer >= 1"), "{m}");
    assert_eq!(at, Some((2, 11)));
    let (m, at) = sweep_err("[sweep]\nsamples = 0\n");
    assert!(m.starts_with("key `sweep.samples`"), "{m}");
    assert_eq!(at, Some((2, 11)));
    let (m, at) = sweep_err("[sweep]\n[[parameter]]\npath = \"chaser.mass_kg\"\nvalus = [1.0]\n");
    assert!(m.starts_with("key `parameter[0].valus`"), "{m}");
    assert!(m.contains("did you mean `values`?"), "{m}");
    assert_eq!(at, Some((4, 1)));
    let (m, at) = sweep_err("[sweep]\nsed = 3\n");
    assert!(m.starts_with("key `sweep.sed`"), "{m}");
    assert!(m.contains("did you mean `seed`?"), "{m}");
    assert_eq!(at, Some((2, 1)));
    let (m, at) = sweep_err("[sweep]\nname = \"a\"\nname = \"b\"\n");
    assert!(m.starts_with("key `sweep.name`"), "{m}");
    assert_eq!(at.map(|(l, _)| l), Some(3));
    let (m, _) = sweep_err("samples = 3\n");
    assert!(m.contains("`sweep`"), "{m}");

    let inline = "[sweep]\nsamples = 2\n[scenario.chaser]\nmass_kg = -5.0\n";
    match Sweep::parse(inline, "s.toml", "s", no_base).unwrap_err() {
        SweepError::Base { label, error } => {
            assert_eq!(label, "s.toml");
            assert_eq!(error.path, "scenario.chaser.mass_kg");
            let l = error.location.as_ref().map(|l| (l.line, l.column));
            assert_eq!(l, Some((4, 11)), "{error}");
            assert!(
                error
                    .display_in(&label)
                    .starts_with("s.toml:4:11: error: key `scenario.chaser.mass_kg`")
            );
        }
        other => panic!("{other}"),
    }
}

/// A sweep's case count is checked before any case is made: main aborted on
/// `samples = 4294967295` ("memory allocation of 137438953440 bytes failed"), panicked
/// with "capacity overflow" on a large grid, and accepted 5e7 samples.
#[test]
fn sweeps_beyond_the_case_limit_are_refused_naming_the_numbers() {
    for samples in [4_294_967_295_u64, 50_000_000, MAX_CASES as u64 + 1] {
        let (m, at) = sweep_err(&format!("[sweep]\nsamples = {samples}\n"));
        assert!(m.starts_with("key `sweep.samples`"), "{m}");
        assert!(m.contains(&format!("{samples} cases")), "{m}");
        assert!(m.contains(&MAX_CASES.to_string()), "{m}");
        assert_eq!(at, Some((2, 11)));
    }
    // A grid of 8 parameters of 10 values: 10^8 cases.
    let mut grid = String::from("[sweep]\n");
    let values = "values = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]\n";
    for key in [
        "raan_deg",
        "argp_deg",
        "true_anomaly_deg",
        "inclination_deg",
    ] {
        grid.push_str(&format!(
            "[[parameter]]\npath = \"orbit.classical.{key}\"\n{values}"
        ));
    }
    for i in 0..3 {
        grid.push_str(&format!(
            "[[parameter]]\npath = \"chaser.offset_lvlh_m[{i}]\"\n{values}"
        ));
    }
    grid.push_str(&format!(
        "[[parameter]]\npath = \"chaser.mass_kg\"\n{values}"
    ));
    let (m, _) = sweep_err(&grid);
    assert!(
        m.contains("100000000 cases (100000000 grid point(s) x 1 sample(s))"),
        "{m}"
    );
    // At the limit: accepted, and nothing is made before the cases are run.
    let s = Sweep::parse(
        &format!("[sweep]\nsamples = {MAX_CASES}\n"),
        "s.toml",
        "s",
        no_base,
    )
    .unwrap();
    assert_eq!(s.case_count(), Some(MAX_CASES));
}

/// A scenario that builds does not fail at `t = 0`: main's `check` said ok for
/// `t1_s = 1e20` (or `time_scale_s = 1e20`, or a huge SRP area) and `run` failed at t = 0
/// ("controller failed at t = 0 s: Phi argument ... exp() overflows", "step size |h| = 0
/// s at t = 0 s").
#[test]
fn a_scenario_that_builds_does_not_fail_at_t0() {
    let (e, path, at) = err_of("[controller.ptsmc]\nt1_s = 1e20\n");
    assert_eq!(path, "controller.ptsmc.t1_s", "{e}");
    assert_eq!(at, Some((2, 8)), "{e}");
    assert!(e.message.contains("t = 0"), "{e}");
    assert!(e.message.contains("exp() overflows"), "{e}");
    let (e, path, _) = err_of("[controller.ptsmc]\nt1_s = 1e20\nt2_s = 1e20\n");
    assert_eq!(path, "controller.ptsmc.t1_s", "{e}");
    let (e, path, _) = err_of("[controller.ptsmc]\nt1_s = 1e16\ntime_scale_s = 1e19\n");
    assert_eq!(path, "controller.ptsmc.time_scale_s", "{e}");
    let (e, path, _) = err_of("[perturbations.chaser.srp]\nenabled = true\narea_m2 = 1e300\n");
    assert!(
        path.starts_with("simulation") || path.starts_with("perturbations"),
        "{e}"
    );
    assert!(e.message.contains("t = 0"), "{e}");
    // The shipped scenarios build (and so pass their first control period).
    for text in [BUILTIN_TOML, PER_AXIS_TOML] {
        Loaded::from_text(text, "t", "t").unwrap();
    }
}

/// `[controller.lyapunov]` with both `time_constant_s` and `gains_per_s` is refused,
/// located at `gains_per_s`, whether the Lyapunov law is chosen or the table is unused
/// (the PTSMC runs): before, the unused table's conflict passed while a negative value in
/// it was refused, so the file broke only when its `kind` changed.
#[test]
fn conflicting_lyapunov_keys_are_refused_even_in_an_unused_table() {
    let table = "[controller.lyapunov]\ntime_constant_s = 1000.0\ngains_per_s = [1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 1e-3]\n";
    for kind in ["lyapunov", "ptsmc"] {
        let text = format!("[controller]\nkind = \"{kind}\"\n{table}");
        let (e, path, at) = err_of(&text);
        assert_eq!(e.kind, ErrorKind::Conflict, "{kind}: {e}");
        assert_eq!(path, "controller.lyapunov.gains_per_s", "{kind}");
        assert_eq!(at, Some((5, 15)), "{kind}: {e}");
        assert!(e.to_string().contains("not both"), "{kind}: {e}");
    }
    // One of the two is accepted, in the unused table as in the used one.
    for kind in ["lyapunov", "ptsmc"] {
        let text = format!(
            "[controller]\nkind = \"{kind}\"\n[controller.lyapunov]\ntime_constant_s = 1000.0\n"
        );
        Loaded::from_text(&text, "t.toml", "t").unwrap();
    }
}
