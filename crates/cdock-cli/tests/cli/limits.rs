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
            "e.toml:2:5: error: key `orbit.classical.e`: e = 1e300 must be in [0, 1)",
        ),
        (
            "e7.toml",
            "[orbit.classical]\ne = 1.2345678e300\n",
            "key `orbit.classical.e`: e = 1.23457e300 must be in [0, 1)",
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

/// f0c9851's `check` said ok to 60 000 separations (and `run --plot` wrote a 153 MB
/// `mass.svg` and a 7 MB `summary.json`). At most 100 (`staging::MAX_SEPARATIONS`):
/// `check` and `run` refuse 101 and 60 000 naming the key and the range, and a run with
/// 100 writes them all with a figure of bounded size (0.5 MB).
#[test]
fn separations_beyond_the_limit_are_refused_by_check_and_run() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    for n in [101, 60_000] {
        let m = refused_by_check_and_run(
            d,
            "many.toml",
            &format!(
                "[staging]\nseparations = {n}\nstage_mass_kg = 0.001\ninterval_s = 1.0\n\
                 [simulation]\nduration_s = 70000.0\n"
            ),
        );
        assert!(
            m.starts_with(&format!(
                "many.toml:2:15: error: key `staging.separations`: separations = {n} must be \
                 0 to 100 (0 = unstaged) (expected integer, 0 to 100 (0 = unstaged))"
            )),
            "{m}"
        );
    }
    // The most: every separation in summary.json and marked in the mass figure.
    std::fs::write(
        d.join("most.toml"),
        "[staging]\nseparations = 100\nstage_mass_kg = 0.5\ninterval_s = 10.0\n\
         [simulation]\nduration_s = 1200.0\n",
    )
    .unwrap();
    let o = cdock(&["run", "most.toml", "--out", "most", "--plot"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let s = summary(&d.join("most"));
    assert_eq!(s["summary"]["separations"].as_array().unwrap().len(), 100);
    let svg = std::fs::metadata(d.join("most/mass.svg")).unwrap().len();
    assert!(svg < 1_000_000, "mass.svg: {svg} bytes");
}

/// f0c9851 took any number of records: `control_period_s = 1e-300` passed `check`
/// (a run of 7.2e304 control steps, every 60th recorded). A run records at most 1 000 000
/// instants (`sim::MAX_RECORDS`, `duration_s / control_period_s / record_every + 2`):
/// `check` and `run` refuse more naming `simulation.record_every` with the count.
#[test]
fn records_beyond_the_limit_are_refused_by_check_and_run() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let m = refused_by_check_and_run(d, "fine.toml", "[simulation]\ncontrol_period_s = 1e-300\n");
    assert!(
        m.contains(
            "error: key `simulation.record_every`: the run would record up to 1.2e303 \
             instants (duration 72000 s / control period 1e-300 s / record_every 60, + 2); a \
             run records at most 1000000"
        ),
        "{m}"
    );
    // One more than the limit, and the limit itself (checked only: a run of 1e6 steps).
    let m = refused_by_check_and_run(
        d,
        "every.toml",
        "[simulation]\nduration_s = 999999.0\nrecord_every = 1\n",
    );
    assert!(
        m.starts_with(
            "every.toml:3:16: error: key `simulation.record_every`: the run would record up \
             to 1000001 instants"
        ),
        "{m}"
    );
    std::fs::write(
        d.join("edge.toml"),
        "[simulation]\nduration_s = 999998.0\nrecord_every = 1\n",
    )
    .unwrap();
    let o = cdock(&["check", "edge.toml"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
}

/// A results folder `d/name` with the summary of `good` (edited by `edit`) and
/// `timeseries.csv` = `csv`.
fn hand_edited(
    d: &Path,
    good: &Path,
    name: &str,
    edit: impl Fn(&mut serde_json::Value),
    csv: &str,
) -> PathBuf {
    let dir = d.join(name);
    std::fs::create_dir_all(&dir).unwrap();
    let mut s = summary(good);
    edit(&mut s);
    std::fs::write(dir.join("summary.json"), s.to_string()).unwrap();
    std::fs::write(dir.join("timeseries.csv"), csv).unwrap();
    dir
}

/// A short run's folder (its summary for the hand-edited ones).
fn short_run(d: &Path) -> PathBuf {
    std::fs::write(
        d.join("a.toml"),
        "name = \"a\"\n[simulation]\nduration_s = 600.0\n",
    )
    .unwrap();
    let o = cdock(&["run", "a.toml", "--out", "good"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    d.join("good")
}

/// A time series of `rows` rows of the error figure's two columns.
fn error_series(rows: usize) -> String {
    let mut csv = String::from("t_s,dock_error_m\n");
    for k in 0..rows {
        csv.push_str(&format!("{k},{}\n", 50.0 - (k % 1000) as f64 * 0.01));
    }
    csv
}

/// f0c9851's `cdock plot` on a summary.json with 300 000 separations ran 26 s and wrote
/// 1.4 GB of SVG (a marked line and a label each). A summary is refused with exit 2,
/// naming the file and the limit, before any figure: above 1 MiB (it is not read past
/// that), or with more separations (100), thrusters (12) or name bytes (200) than a run
/// writes (f0c9851 drew a panel per thruster and the name in every title).
#[test]
fn plot_refuses_a_summary_beyond_what_a_run_writes() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let good = short_run(d);
    let csv = std::fs::read_to_string(good.join("timeseries.csv")).unwrap();
    let seps = |n: usize| {
        move |s: &mut serde_json::Value| {
            let one = serde_json::json!({
                "n": 1, "t_s": 10.0, "mass_after_kg": 140.0, "dv_rtn_mps": [0.0, 1e-4, 0.0]
            });
            s["summary"]["separations"] = serde_json::Value::Array(vec![one; n]);
        }
    };
    type Edit = Box<dyn Fn(&mut serde_json::Value)>;
    let cases: Vec<(&str, Edit, &str)> = vec![
        (
            "huge",
            Box::new(seps(300_000)),
            "summary.json: error: more than 1048576 bytes; a run writes a summary of a few \
             kB and cdock plot reads at most 1048576 bytes",
        ),
        (
            "seps",
            Box::new(seps(101)),
            "summary.json: error: `summary.separations` lists 101 separations; a run makes \
             at most 100 (staging.separations), so this file was not written by cdock run",
        ),
        (
            "name",
            Box::new(|s: &mut serde_json::Value| {
                s["scenario"]["name"] = serde_json::json!("n".repeat(201));
            }),
            "summary.json: error: `scenario.name` has 201 bytes; a scenario name has at most \
             200",
        ),
    ];
    for (name, edit, needle) in cases {
        let dir = hand_edited(d, &good, name, edit, &csv);
        let start = Instant::now();
        let (code, e) = plot_within_deadline(&dir);
        assert_eq!(code, Some(2), "{name}: {e}");
        assert!(e.contains(needle), "{name}: {e}");
        assert!(start.elapsed() < Duration::from_secs(10), "{name}: slow");
        assert!(
            !dir.join("mass.svg").exists(),
            "{name}: a figure was written"
        );
    }
    // An allocated run's layout with a 13th thruster.
    std::fs::write(
        d.join("b.toml"),
        "name = \"b\"\n[actuator]\nlimit = \"allocated\"\n[simulation]\nduration_s = 300.0\n",
    )
    .unwrap();
    let o = cdock(&["run", "b.toml", "--out", "alloc"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let alloc = d.join("alloc");
    let alloc_csv = std::fs::read_to_string(alloc.join("timeseries.csv")).unwrap();
    let dir = hand_edited(
        d,
        &alloc,
        "thrusters",
        |s| {
            let a = &mut s["actuation"];
            a["thruster_count"] = serde_json::json!(13);
            let dirs = a["thruster_directions_body"].as_array_mut().unwrap();
            dirs.extend(dirs.clone().into_iter().take(7));
        },
        &alloc_csv,
    );
    let (code, e) = plot_within_deadline(&dir);
    assert_eq!(code, Some(2), "{e}");
    assert!(
        e.contains("summary.json: error: `actuation` has 13 thrusters; a layout has at most 12"),
        "{e}"
    );
    // The most a run writes plots.
    let dir = hand_edited(d, &good, "most", seps(100), &csv);
    let (code, e) = plot_within_deadline(&dir);
    assert_eq!(code, Some(0), "{e}");
    assert!(std::fs::metadata(dir.join("mass.svg")).unwrap().len() < 1_000_000);
}

/// f0c9851 read a time series of any length into memory and drew every row. A
/// `timeseries.csv` with more rows than a run records (1 000 000) is refused with exit 2,
/// naming the file, the line where the limit is passed and the limit.
#[test]
fn plot_refuses_a_time_series_longer_than_a_run_writes() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let good = short_run(d);
    let dir = hand_edited(d, &good, "long", |_| {}, &error_series(1_000_001));
    let (code, e) = plot_within_deadline(&dir);
    assert_eq!(code, Some(2), "{e}");
    assert!(
        e.contains(
            "timeseries.csv:1000002: error: more than 1000000 rows after the header; a run \
             records at most 1000000 instants"
        ),
        "{e}"
    );
    assert!(!dir.join("error.svg").exists());
}

/// The points of the longest line (polyline) of an SVG figure.
fn longest_line(svg: &str) -> usize {
    svg.split("<polyline")
        .skip(1)
        .filter_map(|p| p.split("points=\"").nth(1)?.split('"').next())
        .map(|points| points.split_whitespace().count())
        .max()
        .unwrap_or(0)
}

/// The longest time series a run writes (1 000 000 rows) plots, and its figures do not
/// grow with the rows: a line of more than 4000 samples is drawn through the extremes of
/// 1500 runs of them (at most 6 points each). f0c9851 drew every row: a 14 MB
/// `error.svg` for this one (240 MB of SVG for an allocated run of that length).
#[test]
fn plot_draws_the_longest_time_series_at_the_figures_resolution() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let good = short_run(d);
    let dir = hand_edited(d, &good, "longest", |_| {}, &error_series(1_000_000));
    let (code, e) = plot_within_deadline(&dir);
    assert_eq!(code, Some(0), "{e}");
    let svg = std::fs::read_to_string(dir.join("error.svg")).unwrap();
    assert!(svg.len() < 300_000, "error.svg: {} bytes", svg.len());
    let n = longest_line(&svg);
    assert!((3000..=9000).contains(&n), "{n} points");
    // A short series is drawn through every sample, as before.
    let dir = hand_edited(d, &good, "short", |_| {}, &error_series(3000));
    let (code, e) = plot_within_deadline(&dir);
    assert_eq!(code, Some(0), "{e}");
    let svg = std::fs::read_to_string(dir.join("error.svg")).unwrap();
    assert_eq!(longest_line(&svg), 3000);
}

/// f0c9851's `cdock plot` said only `timeseries.csv: error: invalid float literal` for a
/// value that is not a number. The message names the line, the column by name and field
/// number, and the value (its first 40 characters); exit 2, no figure.
#[test]
fn plot_names_the_line_and_column_of_a_value_that_is_not_a_number() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let good = short_run(d);
    let csv = std::fs::read_to_string(good.join("timeseries.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let k = header.iter().position(|h| *h == "rho_t_m").unwrap();
    let long = "9".repeat(30) + &"x".repeat(100);
    for (value, shown) in [
        ("abc", "`abc`"),
        ("1.5.2", "`1.5.2`"),
        ("", "an empty value"),
        (long.as_str(), &format!("`{}`... (130 bytes)", &long[..40])),
    ] {
        let edited: String = csv
            .lines()
            .enumerate()
            .map(|(i, l)| {
                if i == 4 {
                    let mut cells: Vec<&str> = l.split(',').collect();
                    cells[k] = value;
                    cells.join(",") + "\n"
                } else {
                    format!("{l}\n")
                }
            })
            .collect();
        let dir = hand_edited(d, &good, "bad", |_| {}, &edited);
        let (code, e) = plot_within_deadline(&dir);
        assert_eq!(code, Some(2), "{value}: {e}");
        let needle = format!(
            "timeseries.csv:5: error: column `rho_t_m` (field {}): {shown} is not a number",
            k + 1
        );
        assert!(e.contains(&needle), "{value}: {e}");
        assert!(!dir.join("error.png").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
