//! End-to-end tests of the `cdock` binary: results files, example scenarios, error
//! messages and exit codes, sweep determinism across thread counts, atomic writes under
//! SIGKILL/SIGTERM, and the generated key reference in docs/scenario.md.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

mod common;
use common::{BIN, cdock, repo, text};

fn summary(dir: &Path) -> serde_json::Value {
    let s = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    serde_json::from_str(&s).unwrap()
}

/// Every line of a CSV has the header's number of fields and the file ends with a newline.
fn assert_complete_csv(path: &Path) -> usize {
    let s = std::fs::read_to_string(path).unwrap();
    assert!(
        s.ends_with('\n'),
        "{} does not end with a newline",
        path.display()
    );
    let mut lines = s.lines();
    let n = lines.next().unwrap().split(',').count();
    let mut rows = 0;
    for l in lines {
        assert_eq!(l.split(',').count(), n, "{}: short row {l}", path.display());
        rows += 1;
    }
    rows
}

/// A PNG of at least `min_bytes` and an SVG with text.
fn assert_figure(dir: &Path, fig: &str, min_bytes: usize) {
    let png =
        std::fs::read(dir.join(format!("{fig}.png"))).unwrap_or_else(|e| panic!("{fig}.png: {e}"));
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{fig}.png");
    assert!(png.len() > min_bytes, "{fig}.png is suspiciously small");
    let svg = std::fs::read_to_string(dir.join(format!("{fig}.svg"))).unwrap();
    assert!(
        svg.contains("<svg") && svg.contains("<text"),
        "{fig}.svg has no text"
    );
}

/// No temporary file is left behind in `dir`.
fn assert_no_stray_temp(dir: &Path) {
    for e in std::fs::read_dir(dir).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.starts_with(".cdock-tmp-"), "stray {name}");
    }
}

/// The CSV columns of an allocated six-thruster run after the base ones, as docs/cli.md
/// lists them (written out here, not taken from the code under test).
fn allocated_columns() -> Vec<String> {
    let mut c: Vec<String> = ["chaser_potential_v", "target_potential_v", "gun_current_a"]
        .map(String::from)
        .to_vec();
    for k in 1..=6 {
        c.push(format!("i_plus_{k}_a"));
        c.push(format!("i_minus_{k}_a"));
    }
    for name in [
        "coulomb_r_n",
        "coulomb_t_n",
        "coulomb_n_n",
        "thrust_r_n",
        "thrust_t_n",
        "thrust_n_n",
        "charge_residual_a",
        "force_residual_n",
        "mass_flow_kg_s",
    ] {
        c.push(name.to_owned());
    }
    c
}

/// The values of column `name` of `dir/timeseries.csv`.
fn column(dir: &Path, name: &str) -> Vec<f64> {
    let csv = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("no column {name}"));
    lines
        .map(|l| l.split(',').nth(k).unwrap().parse().unwrap())
        .collect()
}

const BASIC_FIGURES: [&str; 4] = ["trajectory", "error", "mass", "acceleration"];
const ALLOCATION_FIGURES: [&str; 3] = ["voltages", "currents", "forces"];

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
        "saturated 0.0 %",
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
    assert!(vc.iter().all(|v| v.abs() <= 20e3 * (1.0 + 1e-12)));
    assert!(column(&out, "i_plus_3_a").iter().any(|i| *i > 0.0));
    let balance = column(&out, "charge_residual_a");
    assert!(balance.iter().all(|r| r.abs() < 1e-9), "unbalanced charge");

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
    assert!(stdout.contains("saturated 0.0 %"), "{stdout}");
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
        assert_eq!(s["summary"]["guarantee"], "Held", "{p}");
    }
    assert!(n >= 5, "expected the five example scenarios, found {n}");
}

/// Writes `body` to `dir/name` and runs `cdock check` and `cdock run` on it: both must
/// exit 2 with a message on stderr, which is returned.
fn invalid(dir: &Path, name: &str, body: &str) -> String {
    std::fs::write(dir.join(name), body).unwrap();
    let check = cdock(&["check", name], dir);
    assert_eq!(
        check.status.code(),
        Some(2),
        "check {name}: {}",
        text(&check.stdout)
    );
    let run = cdock(&["run", name, "--out", "out"], dir);
    assert_eq!(run.status.code(), Some(2), "run {name}");
    assert!(!dir.join("out/timeseries.csv").exists());
    let msg = text(&check.stderr);
    assert_eq!(
        msg,
        text(&run.stderr),
        "check and run report the same error"
    );
    msg
}

#[test]
fn invalid_scenarios_exit_2_naming_file_line_column_and_key() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();

    let m = invalid(d, "malformed.toml", "[orbit.classical\na_m = 1.0\n");
    assert!(m.starts_with("malformed.toml:1:"), "{m}");
    assert!(m.contains("error:"), "{m}");

    let m = invalid(
        d,
        "type.toml",
        "[staging]\nseparations = 3\nstage_mass_kg = \"ten\"\n",
    );
    assert!(
        m.starts_with("type.toml:3:17: error: key `staging.stage_mass_kg`"),
        "{m}"
    );
    assert!(m.contains("expected float in kg"), "{m}");

    let m = invalid(
        d,
        "range.toml",
        "[orbit.classical]\na_m = 42164e3\ne = 1.2\n",
    );
    assert!(
        m.starts_with("range.toml:3:5: error: key `orbit.classical.e`"),
        "{m}"
    );
    assert!(m.contains("[0, 1)"), "{m}");

    let m = invalid(d, "mass.toml", "[chaser]\nmass_kg = -150.0\n");
    assert!(
        m.starts_with("mass.toml:2:11: error: key `chaser.mass_kg`"),
        "{m}"
    );
    assert!(m.contains("> 0"), "{m}");

    let m = invalid(d, "t1.toml", "[controller.ptsmc]\nt1_s = 0.0\n");
    assert!(
        m.starts_with("t1.toml:2:8: error: key `controller.ptsmc.t1_s`"),
        "{m}"
    );

    let m = invalid(
        d,
        "incl.toml",
        "[orbit.classical]\ninclination_deg = 180.0\n",
    );
    assert!(
        m.contains("incl.toml:2:19: error: key `orbit.classical.inclination_deg`"),
        "{m}"
    );
    assert!(m.contains("[0, 180)"), "{m}");

    let m = invalid(d, "unknown.toml", "name = \"x\"\n[orbit]\nwobble = 1.0\n");
    assert!(
        m.starts_with("unknown.toml:3:1: error: key `orbit.wobble`"),
        "{m}"
    );
    assert!(m.contains("unknown key"), "{m}");

    let m = invalid(
        d,
        "typo.toml",
        "[orbit.classical]\na_m = 42164e3\ninclinaton_deg = 5.0\n",
    );
    assert!(
        m.starts_with("typo.toml:3:1: error: key `orbit.classical.inclinaton_deg`"),
        "{m}"
    );
    assert!(m.contains("did you mean `inclination_deg`?"), "{m}");

    let m = invalid(d, "table.toml", "[simulaton]\nduration_s = 10.0\n");
    assert!(m.contains("did you mean `simulation`?"), "{m}");

    let m = invalid(d, "choice.toml", "[controller]\nkind = \"ptsm\"\n");
    assert!(
        m.starts_with("choice.toml:2:8: error: key `controller.kind`"),
        "{m}"
    );
    assert!(m.contains("did you mean `ptsmc`?"), "{m}");

    // A misspelt allocation key: named, with the nearest valid one.
    let m = invalid(
        d,
        "allocation.toml",
        "[actuator]\nlimit = \"allocated\"\n[allocation]\nchaser_voltage_max = 2e4\n",
    );
    assert!(
        m.starts_with("allocation.toml:4:1: error: key `allocation.chaser_voltage_max`"),
        "{m}"
    );
    assert!(m.contains("did you mean `chaser_voltage_max_v`?"), "{m}");
    // An out-of-range allocation value: the key, its unit and range.
    let m = invalid(
        d,
        "voltage.toml",
        "[actuator]\nlimit = \"allocated\"\n[allocation]\nchaser_voltage_max_v = -2e4\n",
    );
    assert!(
        m.starts_with("voltage.toml:4:") && m.contains("key `allocation.chaser_voltage_max_v`"),
        "{m}"
    );
    assert!(m.contains(">= 0"), "{m}");

    // A missing file.
    let o = cdock(&["check", "nowhere.toml"], d);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("nowhere.toml"),
        "{}",
        text(&o.stderr)
    );
    let o = cdock(&["run", "nowhere.toml"], d);
    assert_eq!(o.status.code(), Some(2));

    // Bad arguments.
    let o = cdock(&["run", "--bogus"], d);
    assert_eq!(o.status.code(), Some(2));
    let o = cdock(&["sweep", "x.toml", "--threads", "0"], d);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn internal_failures_exit_1() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    // A separation impulse above escape speed drives the orbit open at t = 10 s: the
    // simulation fails (the scenario itself is valid).
    std::fs::write(
        d.join("steps.toml"),
        "[staging]\ninterval_s = 10.0\nv_sep_mps = 1e5\n",
    )
    .unwrap();
    let o = cdock(&["run", "steps.toml", "--out", "o"], d);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("the simulation failed"),
        "{}",
        text(&o.stderr)
    );
    assert!(!d.join("o/summary.json").exists());
    // A results folder that cannot be created (a file is in the way).
    std::fs::write(d.join("file"), "").unwrap();
    let o = cdock(&["run", "--out", "file/sub"], d);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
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

#[test]
fn help_documents_the_exit_codes() {
    let tmp = tempfile::tempdir().unwrap();
    for args in [&["--help"][..], &["run", "--help"][..]] {
        let o = cdock(args, tmp.path());
        assert!(o.status.success());
        let s = text(&o.stdout);
        assert!(
            s.contains("Exit codes:") && s.contains("2  invalid input"),
            "{s}"
        );
    }
}

#[test]
fn docs_scenario_md_matches_the_generated_key_reference() {
    let tmp = tempfile::tempdir().unwrap();
    let o = cdock(&["keys"], tmp.path());
    assert!(o.status.success());
    let generated = text(&o.stdout);
    let page = std::fs::read_to_string(repo().join("docs/scenario.md")).unwrap();
    let begin = "<!-- BEGIN GENERATED: cdock keys -->\n";
    let end = "<!-- END GENERATED: cdock keys -->";
    let start = page.find(begin).expect("begin marker") + begin.len();
    let stop = page.find(end).expect("end marker");
    assert!(
        page[start..stop] == generated,
        "docs/scenario.md is out of date: regenerate the part between the markers with `cdock keys`"
    );
    // Every documented key appears in the demo's reference.
    assert!(generated.contains("| `inclination_deg` | float | deg | 0.05 | [0, 180) |"));
}

const SWEEP: &str = r#"
[sweep]
name = "determinism"
seed = 2024
samples = 32

[scenario]
[scenario.controller.ptsmc]
t1_s = 7200.0
t2_s = 7200.0
[scenario.actuator]
limit = "none"
[scenario.staging]
separations = 1
interval_s = 3000.0
[scenario.perturbations.chaser.disturbance]
enabled = true
bound_mps2 = 5e-9

[[parameter]]
path = "staging.separations"
values = [0, 1]

[[parameter]]
path = "chaser.offset_lvlh_m"
distribution = "normal"
mean = [0.0, -30.0, 0.0]
std = [0.5, 3.0, 0.5]

[[parameter]]
path = "perturbations.chaser.disturbance.seed"
distribution = "seed"

[[parameter]]
path = "chaser.mass_kg"
distribution = "uniform"
low = 100.0
high = 200.0
"#;

#[test]
fn sweep_of_64_cases_is_byte_identical_with_1_and_2_threads() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("sweep.toml"), SWEEP).unwrap();
    let mut outputs = Vec::new();
    for threads in ["1", "2"] {
        let out = format!("out{threads}");
        let o = cdock(
            &["sweep", "sweep.toml", "--threads", threads, "--out", &out],
            d,
        );
        assert!(o.status.success(), "{}", text(&o.stderr));
        // Not a terminal: plain progress lines on stderr, nothing on stdout but the summary.
        assert!(
            text(&o.stderr).contains("64/64 cases done"),
            "{}",
            text(&o.stderr)
        );
        let cases = std::fs::read(d.join(&out).join("cases.csv")).unwrap();
        let stats = std::fs::read(d.join(&out).join("stats.json")).unwrap();
        outputs.push((cases, stats));
    }
    assert!(
        outputs[0].0 == outputs[1].0,
        "cases.csv differs between 1 and 2 threads"
    );
    assert!(
        outputs[0].1 == outputs[1].1,
        "stats.json differs between 1 and 2 threads"
    );
    let rows = assert_complete_csv(&d.join("out1/cases.csv"));
    assert_eq!(rows, 64);
    let csv = text(&outputs[0].0);
    let header = csv.lines().next().unwrap();
    assert!(
        header.starts_with("case,staging.separations,chaser.offset_lvlh_m[0],"),
        "{header}"
    );
    assert!(
        header.contains(",outcome,docked,end_time_s,docking_time_s,delta_v_mps,"),
        "{header}"
    );
    // Cases differ from each other (the draws depend on the case index).
    let offsets: std::collections::BTreeSet<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(3).unwrap())
        .collect();
    assert_eq!(offsets.len(), 64);
    let stats: serde_json::Value = serde_json::from_slice(&outputs[0].1).unwrap();
    assert_eq!(stats["cases"], 64);
    let rate = stats["success_rate"].as_f64().unwrap();
    assert!(rate > 0.9, "success rate {rate}");
    let p50 = stats["docking_time_s"]["p50"].as_f64().unwrap();
    assert!(p50 > 0.0 && p50 < 14_400.0, "median docking time {p50}");
    assert!(stats["delta_v_mps"]["p95"].as_f64().unwrap() > 0.0);
}

/// `scenarios/sweeps/voltages.toml` as shipped, cut to 3000 s per case: the Coulomb
/// impulse is zero without potentials and grows with the voltage limit, and the
/// propellant falls as the Coulomb force and the potential boost take over.
#[test]
fn voltage_sweep_trades_propellant_for_coulomb_force() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let shipped = std::fs::read_to_string(repo().join("scenarios/sweeps/voltages.toml")).unwrap();
    let hybrid = repo().join("scenarios/hybrid.toml");
    let cut = shipped.replace(
        "base = \"../hybrid.toml\"",
        &format!("base = {:?}", hybrid.to_str().unwrap()),
    ) + "\n[[parameter]]\npath = \"simulation.duration_s\"\nvalues = [3000.0]\n";
    assert_ne!(cut, shipped);
    std::fs::write(d.join("v.toml"), cut).unwrap();
    let o = cdock(&["sweep", "v.toml", "--out", "out"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let csv = std::fs::read_to_string(d.join("out/cases.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (volts, seps) = (
        col("allocation.chaser_voltage_max_v"),
        col("staging.separations"),
    );
    let (prop, coulomb) = (col("propellant_kg"), col("coulomb_impulse_ns"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 8);
    for staged in ["3", "0"] {
        let series: Vec<(f64, f64, f64)> = rows
            .iter()
            .filter(|r| r[seps] == staged)
            .map(|r| {
                let f = |i: usize| r[i].parse::<f64>().unwrap();
                (f(volts), f(prop), f(coulomb))
            })
            .collect();
        assert_eq!(series.len(), 4);
        assert_eq!(series[0].0, 0.0);
        assert_eq!(series[0].2, 0.0, "no Coulomb impulse at 0 V");
        for w in series.windows(2) {
            assert!(w[1].0 > w[0].0);
            assert!(
                w[1].2 > w[0].2,
                "Coulomb impulse grows with the voltage: {series:?}"
            );
            assert!(
                w[1].1 < w[0].1,
                "propellant falls with the voltage: {series:?}"
            );
        }
    }
}

#[test]
fn sweep_reports_invalid_cases_and_rejects_unknown_paths() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let sweep = r#"
[sweep]
[scenario.simulation]
duration_s = 60.0
[[parameter]]
path = "chaser.mass_kg"
values = [150.0, -1.0]
"#;
    std::fs::write(d.join("s.toml"), sweep).unwrap();
    let o = cdock(&["sweep", "s.toml", "--out", "o"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let csv = std::fs::read_to_string(d.join("o/cases.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert!(rows[1].starts_with("0,150,timeout,"), "{}", rows[1]);
    assert!(rows[2].starts_with("1,-1,invalid,0,"), "{}", rows[2]);
    assert!(rows[2].contains("chaser.mass_kg"), "{}", rows[2]);

    std::fs::write(
        d.join("bad.toml"),
        "[sweep]\n[[parameter]]\npath = \"controller.ptsmc.t1\"\nvalues = [1.0]\n",
    )
    .unwrap();
    let o = cdock(&["sweep", "bad.toml"], d);
    assert_eq!(o.status.code(), Some(2));
    let m = text(&o.stderr);
    assert!(m.starts_with("bad.toml:3:8: error:"), "{m}");
    assert!(m.contains("did you mean `controller.ptsmc.t1_s`?"), "{m}");
}

/// Spawns `cdock run` with the test delay between each file's write and its rename,
/// waits until `ready` holds for the results folder, then sends `signal`.
fn kill_during_writes(signal: &str, ready: impl Fn(&Path) -> bool) -> PathBuf {
    let tmp = tempfile::tempdir().unwrap().keep();
    let out = tmp.join("out");
    let scenario = repo().join("scenarios/per_axis.toml");
    let mut child = Command::new(BIN)
        .args([
            "run",
            scenario.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .current_dir(&tmp)
        .env("CDOCK_TEST_DELAY_BEFORE_RENAME_MS", "1500")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while !ready(&out) {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "the run never got there"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before the kill"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    let status = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let exit = child.wait().unwrap();
    assert!(!exit.success(), "killed with {signal}");
    out
}

fn temp_files(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .map(|r| {
            r.flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.starts_with(".cdock-tmp-"))
                .collect()
        })
        .unwrap_or_default()
}

#[test]
fn a_run_killed_while_writing_leaves_no_partial_results_file() {
    // Killed while timeseries.csv is still a temporary file: no results file at all.
    let out = kill_during_writes("-KILL", |d| !temp_files(d).is_empty());
    assert!(!out.join("timeseries.csv").exists());
    assert!(!out.join("summary.json").exists());
    assert_eq!(temp_files(&out).len(), 1, "the interrupted temporary file");

    // Killed (SIGTERM) after timeseries.csv is in place, while the next file is being
    // written: timeseries.csv is complete, summary.json absent.
    let out = kill_during_writes("-TERM", |d| {
        d.join("timeseries.csv").exists() && !temp_files(d).is_empty()
    });
    let rows = assert_complete_csv(&out.join("timeseries.csv"));
    assert!(rows > 100);
    assert!(!out.join("summary.json").exists());

    // The next run into the same folder clears the leftovers and completes.
    let scenario = repo().join("scenarios/per_axis.toml");
    let o = cdock(
        &[
            "run",
            scenario.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        out.parent().unwrap(),
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        temp_files(&out).is_empty(),
        "stray temporary files were not removed"
    );
    assert!(out.join("summary.json").is_file());
    let _ = std::fs::remove_dir_all(out.parent().unwrap());
}
