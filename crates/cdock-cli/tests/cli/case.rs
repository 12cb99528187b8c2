//! `cdock run SWEEP.toml --case N`: one case of a sweep alone, with its time series, equal
//! to its row of `cases.csv` bit for bit; the refusals around it.

use cdock_core::results::fmt_f64;

use crate::common::*;

/// Per-axis base, a grid of two staging choices x 3 samples of a normal offset and a
/// uniform mass: 6 cases.
fn sweep_text() -> String {
    let base = repo().join("scenarios/per_axis.toml");
    format!(
        r#"
[sweep]
name = "small"
base = {:?}
seed = 11
samples = 3

[[parameter]]
path = "staging.separations"
values = [0, 1]

[[parameter]]
path = "chaser.offset_lvlh_m"
distribution = "normal"
mean = [0.0, -50.0, 0.0]
std = [5.0, 10.0, 5.0]

[[parameter]]
path = "chaser.mass_kg"
distribution = "uniform"
low = 120.0
high = 180.0
"#,
        base.to_str().unwrap()
    )
}

/// The text of the number (or string) of key `key` directly in the `summary` object of a
/// summary.json as cdock writes it (pretty, four spaces in), taken from the file's text so
/// that no JSON parser rounds it.
fn summary_cell(json: &str, key: &str) -> String {
    let inner = json
        .split_once("\n  \"summary\": {")
        .map(|(_, rest)| rest)
        .unwrap();
    let needle = format!("\n    \"{key}\": ");
    let (_, rest) = inner
        .split_once(&needle)
        .unwrap_or_else(|| panic!("no {key}"));
    rest.split([',', '\n'])
        .next()
        .unwrap()
        .trim_matches('"')
        .to_owned()
}

/// The CSV's outcome name of summary.json's `outcome` (written out here from docs/cli.md).
fn outcome_name(summary: &str) -> &'static str {
    match summary {
        "Docked" => "docked",
        "Timeout" => "timeout",
        "Collision" => "collision",
        "SoftContact" => "soft_contact",
        "Arcing" => "arcing",
        "StoppedSaturated" => "stopped_saturated",
        other => panic!("outcome {other}"),
    }
}

fn guarantee_name(summary: &str) -> &'static str {
    match summary {
        "Held" => "held",
        "Missed" => "missed",
        "VoidSaturated" => "void_saturated",
        "NotApplicable" => "not_applicable",
        "Undecided" => "undecided",
        other => panic!("guarantee {other}"),
    }
}

/// Whether two float texts are the same value, bit for bit (Rust's parse is exact).
fn same_bits(a: &str, b: &str) -> bool {
    let (x, y): (f64, f64) = (a.parse().unwrap(), b.parse().unwrap());
    x.to_bits() == y.to_bits()
}

/// A TOML value of the case's scenario.toml at `table.key`.
fn toml_at<'a>(t: &'a toml::Table, path: &str) -> &'a toml::Value {
    let mut parts = path.split('.');
    let mut v = t.get(parts.next().unwrap()).unwrap();
    for p in parts {
        v = v.as_table().unwrap().get(p).unwrap();
    }
    v
}

#[test]
fn each_case_run_alone_equals_its_row_of_cases_csv() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("s.toml"), sweep_text()).unwrap();
    let mut csvs = Vec::new();
    for threads in ["1", "2"] {
        let out = format!("sweep{threads}");
        let o = cdock(&["sweep", "s.toml", "--threads", threads, "--out", &out], d);
        assert!(o.status.success(), "{}", text(&o.stderr));
        csvs.push(std::fs::read(d.join(out).join("cases.csv")).unwrap());
    }
    assert!(csvs[0] == csvs[1], "cases.csv differs on 1 and 2 threads");
    let csv = text(&csvs[0]);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 6);
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    };
    // The float cells of a ran case, by their summary.json key.
    let floats = [
        "end_time_s",
        "delta_v_mps",
        "saturated_fraction",
        "final_position_error_m",
        "min_distance_m",
        "peak_demand_mps2",
        "final_mass_kg",
        "propellant_kg",
        "coulomb_impulse_ns",
        "peak_current_a",
    ];
    for (n, row) in rows.iter().enumerate() {
        assert_eq!(row[col("case")], n.to_string());
        let out = format!("case{n}");
        let o = cdock(
            &["run", "s.toml", "--case", &n.to_string(), "--out", &out],
            d,
        );
        assert!(o.status.success(), "case {n}: {}", text(&o.stderr));
        let json = std::fs::read_to_string(d.join(&out).join("summary.json")).unwrap();
        let outcome = summary_cell(&json, "outcome");
        assert_eq!(outcome_name(&outcome), row[col("outcome")], "case {n}");
        assert_eq!(
            guarantee_name(&summary_cell(&json, "guarantee")),
            row[col("guarantee")],
            "case {n}"
        );
        for key in floats {
            let (cell, value) = (row[col(key)], summary_cell(&json, key));
            assert!(same_bits(cell, &value), "case {n} {key}: {cell} vs {value}");
            assert_eq!(fmt_f64(value.parse().unwrap()), cell, "case {n} {key}");
        }
        let docked = outcome == "Docked";
        assert_eq!(row[col("docked")], if docked { "1" } else { "0" });
        if docked {
            assert_eq!(row[col("docking_time_s")], row[col("end_time_s")]);
        }
        // The case's scenario holds the row's parameter values, bit for bit.
        let scenario: toml::Table =
            toml::from_str(&std::fs::read_to_string(d.join(&out).join("scenario.toml")).unwrap())
                .unwrap();
        let mass = toml_at(&scenario, "chaser.mass_kg").as_float().unwrap();
        assert!(same_bits(&mass.to_string(), row[col("chaser.mass_kg")]));
        let offset = toml_at(&scenario, "chaser.offset_lvlh_m")
            .as_array()
            .unwrap();
        for (i, x) in offset.iter().enumerate() {
            let cell = row[col(&format!("chaser.offset_lvlh_m[{i}]"))];
            assert!(
                same_bits(&x.as_float().unwrap().to_string(), cell),
                "case {n}"
            );
        }
        let seps = toml_at(&scenario, "staging.separations")
            .as_integer()
            .unwrap();
        assert_eq!(seps.to_string(), row[col("staging.separations")]);
        assert!(d.join(&out).join("timeseries.csv").is_file());
        assert!(json.contains(&format!("\"source\": \"s.toml case {n}\"")));
    }
    // The written scenario.toml reproduces the case: the same time series, and the same
    // summary but for its source.
    let o = cdock(&["run", "case4/scenario.toml", "--out", "again"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let series = |dir: &str| std::fs::read(d.join(dir).join("timeseries.csv")).unwrap();
    assert!(series("case4") == series("again"), "timeseries.csv differs");
    let without_source = |dir: &str| {
        let s = std::fs::read_to_string(d.join(dir).join("summary.json")).unwrap();
        s.lines()
            .filter(|l| !l.contains("\"source\""))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(without_source("case4"), without_source("again"));
    // The default results folder.
    let o = cdock(&["run", "s.toml", "--case", "0"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(d.join("results/small-case-0/summary.json").is_file());
}

#[test]
fn case_refusals_name_the_cases_and_write_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("s.toml"), sweep_text()).unwrap();
    let refused = |args: &[&str]| {
        let o = cdock(args, d);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o.stderr));
        assert!(!d.join("out").exists(), "{args:?} wrote results");
        text(&o.stderr)
    };
    let m = refused(&["run", "s.toml", "--out", "out"]);
    assert!(
        m.starts_with("s.toml: error: this is a sweep file")
            && m.contains("`cdock sweep s.toml`")
            && m.contains("--case N")
            && m.contains("6 case(s)"),
        "{m}"
    );
    for n in ["6", "100"] {
        let m = refused(&["run", "s.toml", "--case", n, "--out", "out"]);
        assert!(
            m.contains(&format!(
                "--case {n}: the sweep has 6 case(s), numbered 0 to 5"
            )),
            "{m}"
        );
    }
    let per_axis = repo().join("scenarios/per_axis.toml");
    let m = refused(&[
        "run",
        per_axis.to_str().unwrap(),
        "--case",
        "0",
        "--out",
        "out",
    ]);
    assert!(m.contains("--case 0 runs one case of a sweep file"), "{m}");
    let m = refused(&["run", "--case", "0", "--out", "out"]);
    assert!(m.contains("--case 0 runs one case of a sweep file"), "{m}");
    // An invalid case (a dispersed mass below zero) is bad input, named by its key.
    std::fs::write(
        d.join("bad.toml"),
        "[sweep]\n[scenario.simulation]\nduration_s = 60.0\n[[parameter]]\npath = \"chaser.mass_kg\"\nvalues = [150.0, -1.0]\n",
    )
    .unwrap();
    let m = refused(&["run", "bad.toml", "--case", "1", "--out", "out"]);
    assert!(
        m.starts_with("bad.toml case 1: error: key `chaser.mass_kg`"),
        "{m}"
    );
    // A sweep file's own error, located.
    std::fs::write(d.join("typo.toml"), "[sweep]\nsampels = 2\n").unwrap();
    let m = refused(&["run", "typo.toml", "--case", "0", "--out", "out"]);
    assert!(m.starts_with("typo.toml:2:1: error:"), "{m}");
}

/// `cdock check` on a sweep file checks it as a sweep (not as a scenario, whose keys it
/// does not have) and says how to run it; a sweep's own error is located as `sweep` and
/// `run --case` locate it.
#[test]
fn check_of_a_sweep_file_checks_the_sweep() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("s.toml"), sweep_text()).unwrap();
    let o = cdock(&["check", "s.toml"], d);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    // 3 samples x 2 values of `staging.separations` (the file's grid) = 6 cases.
    assert_eq!(
        out.trim_end(),
        "s.toml: ok: sweep file `small` of 6 case(s); run them with `cdock sweep s.toml`, \
         or one with `cdock run s.toml --case N` (N from 0 to 5)"
    );
    std::fs::write(d.join("typo.toml"), "[sweep]\nsampels = 2\n").unwrap();
    let o = cdock(&["check", "typo.toml"], d);
    assert_eq!(o.status.code(), Some(2));
    let m = text(&o.stderr);
    assert!(m.starts_with("typo.toml:2:1: error:"), "{m}");
    assert!(!m.contains("unknown key `parameter"), "{m}");
    // A case the sweep would record `invalid` (a mass below zero) is reported, not refused,
    // as `cdock sweep` runs the others.
    std::fs::write(
        d.join("bad.toml"),
        "[sweep]\n[scenario.simulation]\nduration_s = 60.0\n[[parameter]]\npath = \"chaser.mass_kg\"\nvalues = [150.0, -1.0]\n",
    )
    .unwrap();
    let o = cdock(&["check", "bad.toml"], d);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(
        out.contains("\n  1 case(s) invalid (recorded `invalid` in cases.csv), the first: bad.toml case 1: error: key `chaser.mass_kg`"),
        "{out}"
    );
}
