//! The results folder: never lost (killed, failing and concurrent runs and sweeps), never
//! outside the chosen folder (output names from input), and `cdock plot` on damaged files.

use crate::common::*;

/// A short per-axis scenario named `name` (not docked at `duration_s`; a record every
/// 60 s, so `duration_s / 60 + 1` rows).
fn short(name: &str, duration_s: f64) -> String {
    let base = std::fs::read_to_string(repo().join("scenarios/per_axis.toml")).unwrap();
    let text = base
        .replace("name = \"per_axis\"", &format!("name = \"{name}\""))
        .replace(
            "duration_s = 72000.0",
            &format!("duration_s = {duration_s:?}"),
        );
    assert!(
        text.contains(&format!("duration_s = {duration_s:?}")) && text.contains(name),
        "per_axis.toml names itself and sets duration_s = 72000.0"
    );
    text
}

/// Spawns `cdock ARGS` in `cwd` with the test delay before each rename.
fn spawn(args: &[&str], cwd: &Path, delay_ms: u64) -> std::process::Child {
    Command::new(BIN)
        .args(args)
        .current_dir(cwd)
        .env("CDOCK_TEST_DELAY_BEFORE_RENAME_MS", delay_ms.to_string())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// The complete run in `out`: its name, after checking that summary.json parses,
/// timeseries.csv has every row and ends at the summary's end time, and scenario.toml is
/// that run's scenario (`texts`: name -> scenario text).
fn complete_run(out: &Path, texts: &[(&str, &str)]) -> String {
    let s = summary(out);
    let name = s["scenario"]["name"].as_str().unwrap().to_owned();
    let end = s["summary"]["end_time_s"].as_f64().unwrap();
    let rows = assert_complete_csv(&out.join("timeseries.csv"));
    assert_eq!(rows as f64, (end / 60.0).floor() + 1.0, "{name}: rows");
    let t = column(out, "t_s");
    assert_eq!(
        t.last().copied(),
        Some(end),
        "{name}: the CSV is of another run"
    );
    let text = texts.iter().find(|(n, _)| *n == name).unwrap().1;
    assert_eq!(
        std::fs::read_to_string(out.join("scenario.toml")).unwrap(),
        text,
        "{name}: scenario.toml is of another run"
    );
    name
}

/// Staging, old and lock entries beside `out` (none once every command into it ended:
/// a command removes its lock file when it ends, issue 24).
fn siblings(out: &Path) -> Vec<String> {
    let name = out.file_name().unwrap().to_string_lossy().into_owned();
    std::fs::read_dir(out.parent().unwrap())
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|f| f.starts_with(&format!(".{name}.cdock-")))
        .collect()
}

/// Whether the staging folder of `dir/name` holds a temporary file (a results file
/// written and waiting for its rename).
fn staged_temp_file(dir: &Path, name: &str) -> bool {
    let staging = format!(".{name}.cdock-new-");
    std::fs::read_dir(dir).is_ok_and(|entries| {
        entries.flatten().any(|e| {
            e.file_name().to_string_lossy().starts_with(&staging)
                && std::fs::read_dir(e.path()).is_ok_and(|files| {
                    files
                        .flatten()
                        .any(|f| f.file_name().to_string_lossy().starts_with(".cdock-tmp-"))
                })
        })
    })
}

/// splitmix64: the seeded moments of the kill loop.
fn splitmix(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Runs killed (SIGKILL and SIGTERM, alternately) at seeded random moments, 24 kills of a
/// running process, alternating two scenarios of different lengths: after each, the
/// results folder holds one complete run (the previous or the new one), its summary, time
/// series and scenario copy from the same run. Every fourth run completes. The next run
/// removes what killed runs left beside the folder.
///
/// The moments are drawn over the length of the runs as timed in this test (the last
/// complete run, re-timed every fourth attempt), so the kills spread over a run's phases
/// on a fast machine, a slow one or a loaded one alike; what is asserted after a kill
/// holds whenever it lands. A kill drawn after its run ended is not counted, and 24 must
/// land within 200 attempts (with the moments drawn this way, more than half do).
///
/// On main (a23fc64) the first kill left a folder without summary.json (a run deleted the
/// previous results when it started).
#[test]
fn runs_killed_at_random_moments_leave_a_complete_run() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let (a, b) = (short("a", 3000.0), short("b", 1200.0));
    std::fs::write(d.join("a.toml"), &a).unwrap();
    std::fs::write(d.join("b.toml"), &b).unwrap();
    let texts = [("a", a.as_str()), ("b", b.as_str())];
    let out = d.join("out");
    const DELAY_MS: u64 = 40;
    // A complete run, timed: the kills fall in [0, 1.2 x the last such time].
    let timed = |file: &str| {
        let start = Instant::now();
        let mut c = spawn(&["run", file, "--out", "out"], d, DELAY_MS);
        assert!(c.wait().unwrap().success());
        start.elapsed().as_micros() as u64
    };
    let mut full_us = timed("a.toml");
    assert_eq!(complete_run(&out, &texts), "a");

    let mut rng = 0x5EED_0014_u64;
    let (mut kills, mut attempt) = (0, 0);
    while kills < 24 {
        attempt += 1;
        assert!(attempt < 200, "too few kills landed during a run");
        let file = if attempt % 2 == 0 { "a.toml" } else { "b.toml" };
        if attempt % 4 == 0 {
            full_us = timed(file);
        } else {
            let mut c = spawn(&["run", file, "--out", "out"], d, DELAY_MS);
            let at = splitmix(&mut rng) % (full_us * 6 / 5);
            std::thread::sleep(Duration::from_micros(at));
            if c.try_wait().unwrap().is_none() {
                signal(&c, if kills % 2 == 0 { "-KILL" } else { "-TERM" });
                kills += 1;
            }
            let _ = c.wait().unwrap();
        }
        complete_run(&out, &texts);
    }
    let mut c = spawn(&["run", "b.toml", "--out", "out"], d, 0);
    assert!(c.wait().unwrap().success());
    assert_eq!(complete_run(&out, &texts), "b");
    assert_eq!(
        siblings(&out),
        Vec::<String>::new(),
        "strays of killed runs"
    );
    assert_no_stray_temp(&out);
}

/// A run killed while writing (SIGKILL, SIGTERM), a run that fails after it started
/// (exit 1 or, if `check` catches it, 2) and a sweep killed while writing all leave the
/// previous results as they were, byte for byte.
///
/// On main (a23fc64) each of them left the folder without the previous results: a run
/// removed them when it started.
#[test]
fn killed_or_failing_commands_keep_the_previous_results() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("a.toml"), short("a", 600.0)).unwrap();
    std::fs::write(d.join("b.toml"), short("b", 1200.0)).unwrap();
    let o = cdock(&["run", "a.toml", "--out", "out"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let before: Vec<(String, Vec<u8>)> = ["summary.json", "timeseries.csv", "scenario.toml"]
        .iter()
        .map(|f| {
            (
                (*f).to_owned(),
                std::fs::read(d.join("out").join(f)).unwrap(),
            )
        })
        .collect();
    let unchanged = |what: &str| {
        for (f, bytes) in &before {
            let now = std::fs::read(d.join("out").join(f))
                .unwrap_or_else(|e| panic!("{what}: out/{f}: {e}"));
            assert!(now == *bytes, "{what}: out/{f} changed");
        }
    };
    for sig in ["-KILL", "-TERM"] {
        // Killed while its first file waits for its rename (the delay is the window in
        // which that is seen, not a guess at a moment).
        let mut c = spawn(&["run", "b.toml", "--out", "out"], d, 10_000);
        wait_for(&mut c, "the first file was written", || {
            staged_temp_file(d, "out")
        });
        signal(&c, sig);
        assert!(!exit_within(c, sig).0.status.success());
        unchanged(sig);
    }
    // Fails at t = 0 (the controller's exponential overflows) or is refused by the checks.
    let failing = short("b", 1200.0).replace("t1_s = 36000.0", "t1_s = 1e20");
    assert!(failing.contains("t1_s = 1e20"));
    std::fs::write(d.join("fail.toml"), failing).unwrap();
    let o = cdock(&["run", "fail.toml", "--out", "out"], d);
    assert!(!o.status.success(), "{}", text(&o.stdout));
    unchanged("failing run");

    // A sweep into a folder with a previous sweep's results.
    let sweep = format!(
        "[sweep]\nname = \"s\"\nbase = {:?}\n[[parameter]]\npath = \"simulation.duration_s\"\nvalues = [600.0, 1200.0]\n",
        d.join("a.toml").to_str().unwrap()
    );
    std::fs::write(d.join("s.toml"), &sweep).unwrap();
    let o = cdock(&["sweep", "s.toml", "--out", "sw"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let stats = std::fs::read(d.join("sw/stats.json")).unwrap();
    let cases = std::fs::read(d.join("sw/cases.csv")).unwrap();
    let mut c = spawn(&["sweep", "s.toml", "--out", "sw"], d, 10_000);
    wait_for(&mut c, "the sweep's first file was written", || {
        staged_temp_file(d, "sw")
    });
    signal(&c, "-KILL");
    let _ = exit_within(c, "-KILL");
    assert!(std::fs::read(d.join("sw/stats.json")).unwrap() == stats);
    assert!(std::fs::read(d.join("sw/cases.csv")).unwrap() == cases);
    // The next sweep clears the killed one's staging folder.
    let o = cdock(&["sweep", "s.toml", "--out", "sw"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert_eq!(siblings(&d.join("sw")), Vec::<String>::new());
}

/// Three runs (three scenarios) started together into one folder: one holds the lock and
/// completes, the two others are refused with exit 2 and a message naming the lock, and
/// the folder holds the winner's complete run.
///
/// On main (a23fc64) all three ran and wrote into the folder at once; the folder could
/// end with summary.json of one scenario and timeseries.csv of another.
#[test]
fn concurrent_runs_into_one_folder_one_wins_the_others_exit_2() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let scenarios = [short("a", 600.0), short("b", 1200.0), short("c", 1800.0)];
    let texts: Vec<(&str, &str)> = ["a", "b", "c"]
        .into_iter()
        .zip(scenarios.iter().map(String::as_str))
        .collect();
    for (n, t) in &texts {
        std::fs::write(d.join(format!("{n}.toml")), t).unwrap();
    }
    // The rename delay keeps the first run holding the lock well past the others' start.
    let children: Vec<_> = ["a", "b", "c"]
        .iter()
        .map(|n| spawn(&["run", &format!("{n}.toml"), "--out", "out"], d, 600))
        .collect();
    let mut winners = Vec::new();
    for (n, c) in ["a", "b", "c"].iter().zip(children) {
        let o = c.wait_with_output().unwrap();
        match o.status.code() {
            Some(0) => winners.push(*n),
            Some(2) => {
                let e = text(&o.stderr);
                assert!(
                    e.contains("another cdock command is writing this results folder")
                        && e.contains(".out.cdock-lock"),
                    "{e}"
                );
            }
            other => panic!("{n}: exit {other:?}: {}", text(&o.stderr)),
        }
    }
    assert_eq!(winners.len(), 1, "winners {winners:?}");
    assert_eq!(complete_run(&d.join("out"), &texts), winners[0]);
    assert_eq!(siblings(&d.join("out")), Vec::<String>::new());
}

/// A folder that holds files cdock did not write (the user's notes, the input scenario)
/// is never replaced: the run's files are moved in and the others are kept; a figure the
/// new run does not draw is removed with the previous run.
#[test]
fn a_folder_with_other_files_keeps_them() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("a.toml"), short("a", 600.0)).unwrap();
    std::fs::write(d.join("b.toml"), short("b", 1200.0)).unwrap();
    let o = cdock(&["run", "a.toml", "--out", "out", "--plot"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    std::fs::write(d.join("out/notes.txt"), "mine").unwrap();
    let o = cdock(&["run", "b.toml", "--out", "out"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let texts = [("b", std::fs::read_to_string(d.join("b.toml")).unwrap())];
    let texts: Vec<(&str, &str)> = texts.iter().map(|(n, t)| (*n, t.as_str())).collect();
    assert_eq!(complete_run(&d.join("out"), &texts), "b");
    assert_eq!(
        std::fs::read_to_string(d.join("out/notes.txt")).unwrap(),
        "mine"
    );
    assert!(
        !d.join("out/error.png").exists(),
        "a figure of the previous run"
    );
    assert_eq!(siblings(&d.join("out")), Vec::<String>::new());
}

/// Output names from input that are not one folder name are refused by `check` and
/// `run` (exit 2, naming the key or the stem) before anything is written, and nothing
/// lands outside the results folder: a stem `..` (`...toml`) or `.` (`..toml`), `name`
/// keys `..`, `a/b`, an absolute path, 201 and 300 characters, a 210-character file stem.
///
/// On main (a23fc64) `cdock run ...toml` wrote into the current folder over the user's
/// summary.json, `check` said ok to every one of them, and the 300-character name made
/// `run` fail with "File name too long" (exit 1).
#[test]
fn output_names_from_scenarios_stay_one_folder_name() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let body = "[simulation]\nduration_s = 60.0\n";
    let absolute = d.join("absolute").join("x");
    let cases: Vec<(String, String, &str)> = vec![
        ("...toml".into(), body.into(), "the file name's stem"),
        ("..toml".into(), body.into(), "the file name's stem"),
        (format!("{}.toml", "s".repeat(210)), body.into(), "201 to"),
        (
            "dots.toml".into(),
            format!("name = \"..\"\n{body}"),
            "key `name`",
        ),
        (
            "sep.toml".into(),
            format!("name = \"a/b\"\n{body}"),
            "key `name`",
        ),
        (
            "abs.toml".into(),
            // An absolute path (inside this test's own folder, so that nothing else on the
            // machine can have written there).
            format!("name = \"{}\"\n{body}", absolute.display()),
            "key `name`",
        ),
        (
            "long.toml".into(),
            format!("name = \"{}\"\n{body}", "n".repeat(300)),
            "300 bytes long; at most 200",
        ),
        (
            "long201.toml".into(),
            format!("name = \"{}\"\n{body}", "n".repeat(201)),
            "201 bytes long; at most 200",
        ),
    ];
    std::fs::write(d.join("summary.json"), "{\"mine\": 1}\n").unwrap();
    for (file, text_, needle) in &cases {
        std::fs::write(d.join(file), text_).unwrap();
        let needle = if *needle == "201 to" {
            "210 bytes long; at most 200"
        } else {
            needle
        };
        for cmd in ["check", "run"] {
            let o = cdock(&[cmd, file], d);
            let e = text(&o.stderr);
            assert_eq!(o.status.code(), Some(2), "{cmd} {file}: {e}");
            assert!(e.contains(needle), "{cmd} {file}: {e}");
        }
    }
    assert_eq!(
        std::fs::read_to_string(d.join("summary.json")).unwrap(),
        "{\"mine\": 1}\n"
    );
    assert!(!d.join("timeseries.csv").exists() && !d.join("results").exists());
    assert!(!absolute.exists(), "{}", absolute.display());
    // At 200 bytes the name is fine.
    let ok = format!("name = \"{}\"\n{body}", "n".repeat(200));
    std::fs::write(d.join("ok.toml"), ok).unwrap();
    let o = cdock(&["run", "ok.toml"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        d.join("results")
            .join("n".repeat(200))
            .join("summary.json")
            .is_file()
    );
}

/// A sweep's name (`[sweep] name`, else the file's stem) is checked the same way, the
/// error with the key's line and column: `..`, an absolute path, `a/b`, 300 characters,
/// and a file `...toml` without a name.
///
/// On main (a23fc64) the name was not checked: `..` wrote cases.csv and stats.json into
/// the current folder, an absolute name wrote there.
#[test]
fn sweep_names_stay_one_folder_name() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let base = repo().join("scenarios/per_axis.toml");
    let body = format!(
        "base = {:?}\n[[parameter]]\npath = \"simulation.duration_s\"\nvalues = [60.0]\n",
        base.to_str().unwrap()
    );
    let abs = d.join("elsewhere");
    let cases: Vec<(String, String, &str)> = vec![
        (
            "dots.toml".into(),
            format!("[sweep]\nname = \"..\"\n{body}"),
            "dots.toml:2:8: error: key `sweep.name`",
        ),
        (
            "abs.toml".into(),
            format!("[sweep]\nname = {:?}\n{body}", abs.to_str().unwrap()),
            "abs.toml:2:8: error: key `sweep.name`",
        ),
        (
            "sep.toml".into(),
            format!("[sweep]\nname = \"a/b\"\n{body}"),
            "path separator",
        ),
        (
            "long.toml".into(),
            format!("[sweep]\nname = \"{}\"\n{body}", "w".repeat(300)),
            "300 bytes long",
        ),
        (
            "...toml".into(),
            format!("[sweep]\n{body}"),
            "the file name's stem",
        ),
    ];
    for (file, text_, needle) in &cases {
        std::fs::write(d.join(file), text_).unwrap();
        let o = cdock(&["sweep", file], d);
        let e = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{file}: {e}");
        assert!(e.contains(needle), "{file}: {e}");
    }
    assert!(!d.join("cases.csv").exists() && !d.join("stats.json").exists());
    assert!(!abs.exists() && !d.join("results").exists());
}

/// Writes a results folder `d/name` from a copy of `good` with `edit` applied to its
/// time-series rows (the header first).
fn damaged(d: &Path, good: &Path, name: &str, edit: impl Fn(&mut Vec<Vec<String>>)) -> PathBuf {
    let dir = d.join(name);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(good.join("summary.json"), dir.join("summary.json")).unwrap();
    let csv = std::fs::read_to_string(good.join("timeseries.csv")).unwrap();
    let mut rows: Vec<Vec<String>> = csv
        .lines()
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect();
    edit(&mut rows);
    let text: String = rows.iter().map(|r| r.join(",") + "\n").collect();
    std::fs::write(dir.join("timeseries.csv"), text).unwrap();
    dir
}

/// `cdock plot` on damaged results ends, with exit 2 and a message naming the column (or
/// summary key), the line and the value, and writes no figure: one `dock_error_m` of
/// 1e307, one of -1e307 in `rho_t_m`, an all-NaN `dock_error_m` and `mass_kg`, an `inf`
/// time, a header-only CSV, a CSV with none of the figures' columns, and a summary with
/// `position_tolerance_m` or `guarantee_time_s` of 1e307.
///
/// On main (a23fc64) the 1e307 error, the all-NaN mass and the 1e307 tolerance spun
/// forever, the header-only CSV gave exit 0 without a figure or a word, and the others
/// drew figures from the damaged values (exit 0).
#[test]
fn plot_refuses_damaged_results_and_never_hangs() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("a.toml"), short("a", 1200.0)).unwrap();
    let o = cdock(&["run", "a.toml", "--out", "good"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let good = d.join("good");
    let col = |rows: &Vec<Vec<String>>, name: &str| rows[0].iter().position(|h| h == name).unwrap();
    type Edit = Box<dyn Fn(&mut Vec<Vec<String>>)>;
    let set = |name: &'static str, row: usize, value: &'static str| -> Edit {
        Box::new(move |r: &mut Vec<Vec<String>>| {
            let k = col(r, name);
            r[row][k] = value.to_owned();
        })
    };
    let all = |name: &'static str, value: &'static str| -> Edit {
        Box::new(move |r: &mut Vec<Vec<String>>| {
            let k = col(r, name);
            for row in r.iter_mut().skip(1) {
                row[k] = value.to_owned();
            }
        })
    };
    let cases: Vec<(&str, Edit, &str)> = vec![
        (
            "big",
            set("dock_error_m", 5, "1e307"),
            "timeseries.csv:6: error: column `dock_error_m`: 1e307",
        ),
        (
            "negbig",
            set("rho_t_m", 3, "-1e307"),
            "timeseries.csv:4: error: column `rho_t_m`: -1e307",
        ),
        (
            "nan",
            all("dock_error_m", "NaN"),
            "column `dock_error_m`: NaN cannot be plotted (every value is NaN)",
        ),
        ("nanmass", all("mass_kg", "NaN"), "column `mass_kg`: NaN"),
        (
            "inf",
            set("t_s", 2, "inf"),
            "timeseries.csv:3: error: column `t_s`: inf",
        ),
        (
            "header",
            Box::new(|r: &mut Vec<Vec<String>>| r.truncate(1)),
            "no rows after the header",
        ),
        (
            "unrelated",
            Box::new(|r: &mut Vec<Vec<String>>| {
                for row in r.iter_mut() {
                    row.truncate(1);
                }
            }),
            "no figure can be drawn",
        ),
    ];
    for (name, edit, needle) in cases {
        let dir = damaged(d, &good, name, edit);
        let (code, e) = plot_within_deadline(&dir);
        assert_eq!(code, Some(2), "{name}: {e}");
        assert!(e.contains(needle), "{name}: {e}");
        assert!(
            !dir.join("error.png").exists(),
            "{name}: a figure was written"
        );
    }
    for key in ["position_tolerance_m", "guarantee_time_s"] {
        let dir = damaged(d, &good, key, |_| {});
        let mut s = summary(&dir);
        s[key] = serde_json::json!(1e307);
        std::fs::write(dir.join("summary.json"), s.to_string()).unwrap();
        let (code, e) = plot_within_deadline(&dir);
        assert_eq!(code, Some(2), "{key}: {e}");
        assert!(
            e.contains(&format!("`{key}` = 1e307 cannot be plotted")),
            "{key}: {e}"
        );
    }
    // The undamaged folder plots.
    let (code, e) = plot_within_deadline(&good);
    assert_eq!(code, Some(0), "{e}");
    assert_figure(&good, "error", 20_000);
}
