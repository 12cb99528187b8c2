//! Runs and their results files: the default hybrid run, per-axis, the results folder, the
//! simplified allocator, the examples, a Lyapunov run, running into the input folder.

use crate::common::*;

/// `cdock run` without a file is the paper's hybrid docking, `scenarios/hybrid.toml`: it
/// docks with the guarantee held, writes the allocation columns and, with `--plot`, the
/// allocation figures into `results/hybrid`, and its results are those of
/// `cdock run scenarios/hybrid.toml` except `scenario.source` in summary.json, which says
/// where the scenario came from (`<built-in demo>` against the file's path). These are the
/// CLI tests' two full hybrid runs (each_example_scenario_checks_runs_and_docks does not
/// run hybrid.toml again).
#[test]
fn the_default_run_is_the_hybrid_docking() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let o = cdock(&["run", "--plot"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(text(&o.stderr).is_empty(), "warns: {}", text(&o.stderr));
    let stdout = text(&o.stdout);
    for line in [
        "hybrid: docked at",
        "allocated (active_set): propellant",
        "predefined-time guarantee: held",
        "saturated 0 of 31821 control steps (0.0 %)",
    ] {
        assert!(stdout.contains(line), "{stdout}");
    }
    let out = d.join("results/hybrid");
    assert_eq!(
        std::fs::read_to_string(out.join("scenario.toml")).unwrap(),
        std::fs::read_to_string(repo().join("scenarios/hybrid.toml")).unwrap()
    );

    let rows = assert_complete_csv(&out.join("timeseries.csv"));
    assert!(rows > 100, "{rows} rows");
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let allocated = allocated_columns();
    assert_eq!(header.len(), 38 + allocated.len(), "{header:?}");
    assert_eq!(header[38..], allocated, "the allocation columns, in order");
    // The allocator used the potentials (the Coulomb force) and the emitters, and kept the
    // chaser's charge balanced.
    let vc = column(&out, "chaser_potential_v");
    assert!(vc.iter().any(|v| v.abs() > 1e3), "V_c never above 1 kV");
    assert!(
        vc.iter()
            .all(|v| v.abs() <= 20e3 * (1.0 + 4.0 * f64::EPSILON))
    );
    assert!(column(&out, "i_plus_3_a").iter().any(|i| *i > 0.0));
    // To the round-off of a balance of a dozen currents up to the gun's 3 mA (32 EPS of
    // it, 2.1e-17 A; the CSV text round-trips the doubles).
    let balance = column(&out, "charge_residual_a");
    assert!(
        balance
            .iter()
            .all(|r| r.abs() <= 32.0 * f64::EPSILON * 3e-3),
        "unbalanced charge"
    );

    let s = summary(&out);
    assert_eq!(s["docked"], true);
    assert_eq!(s["summary"]["outcome"], "Docked");
    assert_eq!(s["summary"]["guarantee"], "Held");
    assert_eq!(s["scenario"]["name"], "hybrid");
    assert_eq!(s["scenario"]["source"], "<built-in demo>");
    assert_eq!(s["actuation"]["allocator"], "active_set");
    assert_eq!(s["actuation"]["thruster_count"], 6);
    assert_eq!(s["warnings"], serde_json::json!([]));
    assert_eq!(s["summary"]["separations"].as_array().unwrap().len(), 3);
    assert!(s["summary"]["propellant_kg"].as_f64().unwrap() > 0.0);
    assert!(s["summary"]["coulomb_impulse_ns"].as_f64().unwrap() > 0.0);

    for fig in BASIC_FIGURES {
        assert_figure(&out, fig, 20_000);
    }
    for fig in ALLOCATION_FIGURES {
        assert_figure(&out, fig, 30_000);
    }
    assert_no_stray_temp(&out);

    // The scenario file gives the same run.
    let file = repo().join("scenarios/hybrid.toml");
    let file = file.to_str().unwrap();
    let o = cdock(&["run", file, "--out", "file"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let mut from_file = summary(&d.join("file"));
    assert_eq!(from_file["scenario"]["source"], file);
    from_file["scenario"]["source"] = "<built-in demo>".into();
    assert_eq!(s, from_file, "summary.json differs beyond scenario.source");
    assert!(
        std::fs::read(out.join("timeseries.csv")).unwrap()
            == std::fs::read(d.join("file/timeseries.csv")).unwrap(),
        "timeseries.csv differs"
    );
}

/// The per-axis idealisation (`scenarios/per_axis.toml`, the former built-in demo): the
/// controller's command clipped to one boosted emitter's authority per axis.
#[test]
fn per_axis_run_writes_every_promised_file() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("per_axis");
    let scenario = repo().join("scenarios/per_axis.toml");
    let o = cdock(
        &[
            "run",
            scenario.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--plot",
        ],
        tmp.path(),
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert_eq!(o.status.code(), Some(0));
    let stdout = text(&o.stdout);
    assert!(stdout.contains("per_axis: docked at"), "{stdout}");
    assert!(
        stdout.contains("predefined-time guarantee: held"),
        "{stdout}"
    );
    assert!(
        stdout.contains("saturated 0 of 31821 control steps (0.0 %)"),
        "{stdout}"
    );
    assert!(!stdout.contains("allocated ("), "{stdout}");

    let rows = assert_complete_csv(&out.join("timeseries.csv"));
    assert!(rows > 100, "{rows} rows");
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    for col in [
        "t_s",
        "rho_t_m",
        "dock_error_m",
        "u_r_mps2",
        "mass_kg",
        "saturated",
    ] {
        assert!(header.split(',').any(|h| h == col), "missing column {col}");
    }
    assert_eq!(header.split(',').count(), 38, "no allocation columns");
    let s = summary(&out);
    assert_eq!(s["docked"], true);
    assert_eq!(s["summary"]["outcome"], "Docked");
    assert_eq!(s["summary"]["guarantee"], "Held");
    assert_eq!(s["scenario"]["name"], "per_axis");
    assert!(s["actuation"].is_null());
    assert_eq!(s["summary"]["separations"].as_array().unwrap().len(), 3);
    assert_eq!(
        std::fs::read_to_string(out.join("scenario.toml")).unwrap(),
        std::fs::read_to_string(&scenario).unwrap()
    );
    for fig in BASIC_FIGURES {
        assert_figure(&out, fig, 20_000);
    }
    for fig in ALLOCATION_FIGURES {
        assert!(!out.join(format!("{fig}.png")).exists(), "{fig}.png");
    }
    assert_no_stray_temp(&out);
}

#[test]
fn default_results_folder_is_results_slash_name_and_plot_redraws_it() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    // The `name` key, else the file's stem.
    std::fs::write(
        d.join("short.toml"),
        "name = \"named\"\n[simulation]\nduration_s = 600.0\n",
    )
    .unwrap();
    std::fs::write(d.join("stem.toml"), "[simulation]\nduration_s = 60.0\n").unwrap();
    for file in ["short.toml", "stem.toml"] {
        let o = cdock(&["run", file], d);
        assert!(o.status.success(), "{}", text(&o.stderr));
    }
    assert!(d.join("results/stem/summary.json").is_file());
    let out = d.join("results/named");
    assert!(out.join("summary.json").is_file());
    assert!(!out.join("error.png").exists(), "no figures without --plot");
    let o = cdock(&["plot", "results/named"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(out.join("error.png").is_file() && out.join("trajectory.svg").is_file());
    // A folder that is not a results folder is bad input.
    let o = cdock(&["plot", "."], d);
    assert_eq!(o.status.code(), Some(2));
}

/// The eq 71 mode (`allocator = "simplified"`) keeps no charge balance: a run of it warns,
/// on stderr after the run and in summary.json's `warnings`, with the run's largest
/// charge-balance residual, which is the largest `|charge_residual_a|` of timeseries.csv
/// (every step recorded). The same run with the charge-balanced active set, and a
/// per-axis run, do not warn.
#[test]
fn the_simplified_allocator_warns_with_its_largest_charge_residual() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let body = |allocator: &str| {
        format!(
            "[actuator]\nlimit = \"allocated\"\n[allocation]\nallocator = \"{allocator}\"\n\
             [simulation]\nduration_s = 120.0\nrecord_every = 1\n"
        )
    };
    std::fs::write(d.join("eq71.toml"), body("simplified")).unwrap();
    let o = cdock(&["run", "eq71.toml", "--out", "eq71"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let stderr = text(&o.stderr);
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{stderr}");
    let warning = lines[0]
        .strip_prefix("eq71.toml: warning: ")
        .unwrap_or_else(|| panic!("{stderr}"));
    assert!(warning.contains("keeps no charge balance"), "{warning}");
    let shown: f64 = warning
        .split("residual of this run is ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .unwrap()
        .parse()
        .unwrap();
    let from_csv = column(&d.join("eq71"), "charge_residual_a")
        .iter()
        .fold(0.0, |m: f64, r| m.max(r.abs()));
    assert!(from_csv > 1e-5, "residual {from_csv} A");
    assert_eq!(shown, from_csv, "{warning}");
    let s = summary(&d.join("eq71"));
    assert_eq!(
        s["summary"]["max_charge_residual_a"].as_f64(),
        Some(from_csv)
    );
    assert_eq!(s["warnings"], serde_json::json!([warning]));
    // `check` does not run: no residual to report.
    let o = cdock(&["check", "eq71.toml"], d);
    assert!(
        o.status.success() && o.stderr.is_empty(),
        "{}",
        text(&o.stderr)
    );

    std::fs::write(d.join("balanced.toml"), body("active_set")).unwrap();
    std::fs::write(d.join("ideal.toml"), "[simulation]\nduration_s = 120.0\n").unwrap();
    for name in ["balanced", "ideal"] {
        let file = format!("{name}.toml");
        let o = cdock(&["run", &file, "--out", name], d);
        assert!(o.status.success(), "{}", text(&o.stderr));
        assert!(o.stderr.is_empty(), "{name} warns: {}", text(&o.stderr));
        assert_eq!(summary(&d.join(name))["warnings"], serde_json::json!([]));
    }
}

#[test]
fn each_example_scenario_checks_runs_and_docks() {
    let tmp = tempfile::tempdir().unwrap();
    let mut n = 0;
    let mut entries: Vec<_> = std::fs::read_dir(repo().join("scenarios"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    entries.sort();
    for path in entries {
        let p = path.to_str().unwrap();
        let o = cdock(&["check", p], tmp.path());
        assert!(o.status.success(), "check {p}: {}", text(&o.stderr));
        assert!(text(&o.stderr).is_empty(), "{p} warns: {}", text(&o.stderr));
        // An allocated run's authority (the default) is the allocator's reach, not
        // "unlimited".
        let scenario = std::fs::read_to_string(&path).unwrap();
        let allocated = scenario
            .lines()
            .find(|l| l.starts_with("limit = "))
            .is_none_or(|l| l == "limit = \"allocated\"");
        assert_eq!(
            text(&o.stdout).contains("authority allocated (the allocator's reach"),
            allocated,
            "{p}: {}",
            text(&o.stdout)
        );
        assert!(
            !text(&o.stdout).contains("unlimited"),
            "{p}: {}",
            text(&o.stdout)
        );
        n += 1;
        if path.file_name().is_some_and(|f| f == "hybrid.toml") {
            // Run (twice) and checked by the_default_run_is_the_hybrid_docking.
            continue;
        }
        let out = tmp.path().join(path.file_stem().unwrap());
        let o = cdock(&["run", p, "--out", out.to_str().unwrap()], tmp.path());
        assert!(o.status.success(), "run {p}: {}", text(&o.stderr));
        let s = summary(&out);
        assert_eq!(s["docked"], true, "{p}: {}", text(&o.stdout));
        if path
            .file_name()
            .is_some_and(|f| f == "hybrid_uncertain.toml")
        {
            // With its errors it docks, but 15 of its 32 382 plans could not meet their
            // demand (the dispersion's guarantee-held rate is 23 %: README).
            assert_eq!(s["summary"]["guarantee"], "VoidSaturated", "{p}");
        } else {
            assert_eq!(s["summary"]["guarantee"], "Held", "{p}");
        }
    }
    assert!(n >= 5, "expected the five example scenarios, found {n}");
}

#[test]
fn a_lyapunov_run_writes_its_mee_error_columns() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    std::fs::write(
        d.join("lyap.toml"),
        "[controller]\nkind = \"lyapunov\"\n[simulation]\nduration_s = 3600.0\n",
    )
    .unwrap();
    let o = cdock(&["run", "lyap.toml", "--out", "o", "--plot"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).contains("not applicable"),
        "{}",
        text(&o.stdout)
    );
    let csv = std::fs::read_to_string(d.join("o/timeseries.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.contains(",xi_p_m,xi_f,xi_g,xi_h,xi_k,xi_l_rad,"),
        "{header}"
    );
    let s = summary(&d.join("o"));
    assert_eq!(s["summary"]["guarantee"], "NotApplicable");
    assert!(s["guarantee_time_s"].is_null());
    assert!(d.join("o/error.png").is_file());
}

#[test]
fn running_into_the_input_folder_keeps_the_input() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let body = "name = \"here\"\n[simulation]\nduration_s = 60.0\n";
    std::fs::write(d.join("scenario.toml"), body).unwrap();
    let o = cdock(&["run", "scenario.toml", "--out", "."], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert_eq!(
        std::fs::read_to_string(d.join("scenario.toml")).unwrap(),
        body
    );
    assert!(d.join("summary.json").is_file());
}

/// A one-line scenario file runs the allocated hybrid docking: its time series is the
/// built-in run's byte for byte and its summary the same but for the file's own name and
/// source (issue 25: the defaults are the paper's system).
#[test]
fn a_one_line_scenario_is_the_hybrid_docking() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("x.toml"), "name = \"x\"\n").unwrap();
    let o = cdock(&["run", "x.toml", "--out", "x"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(text(&o.stderr).is_empty(), "warns: {}", text(&o.stderr));
    let o = cdock(&["run", "--out", "builtin"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert_eq!(
        std::fs::read(d.join("x/timeseries.csv")).unwrap(),
        std::fs::read(d.join("builtin/timeseries.csv")).unwrap()
    );
    let (mut a, mut b) = (summary(&d.join("x")), summary(&d.join("builtin")));
    assert_eq!(a["scenario"]["name"], "x");
    assert_eq!(b["scenario"]["name"], "hybrid");
    for s in [&mut a, &mut b] {
        s["scenario"]
            .as_object_mut()
            .unwrap()
            .retain(|k, _| k != "name" && k != "source" && k != "description");
    }
    assert_eq!(a, b);
    assert_eq!(a["docked"], true);
    assert!(a["actuation"]["allocator"] == "active_set", "{a}");
}
