//! Atomic writes under SIGKILL and SIGTERM: a run writes into a staging folder beside
//! `--out` (`.out.cdock-new-<pid>`), swapped in when complete; a clean stop on SIGINT and
//! SIGTERM during a run or a sweep, which keeps the previous results.

use crate::common::*;

/// Spawns `cdock run` with the test delay between each file's write and its rename,
/// waits until `ready` holds for the results folder, then sends `signal`. The delay (3 s)
/// is the window in which `ready` is seen (polled every 5 ms), not a guess at a moment.
fn kill_during_writes(signal_name: &str, ready: impl Fn(&Path) -> bool) -> PathBuf {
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
        .env("CDOCK_TEST_DELAY_BEFORE_RENAME_MS", "3000")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    wait_for(&mut child, "the kill", || ready(&out));
    signal(&child, signal_name);
    let (exit, _) = exit_within(child, signal_name);
    assert!(!exit.status.success(), "killed with {signal_name}");
    out
}

/// The staging folder of the run into `out`, if any.
fn staging(out: &Path) -> Option<PathBuf> {
    std::fs::read_dir(out.parent()?)
        .ok()?
        .flatten()
        .find(|e| {
            e.file_name()
                .to_string_lossy()
                .starts_with(".out.cdock-new-")
        })
        .map(|e| e.path())
}

/// Temporary files in the staging folder of the run into `out`.
fn staged_temp_files(out: &Path) -> Vec<String> {
    staging(out).map_or_else(Vec::new, |s| temp_files(&s))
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
    // Killed while timeseries.csv is still a temporary file in the staging folder: no
    // results folder at all.
    let out = kill_during_writes("-KILL", |d| !staged_temp_files(d).is_empty());
    assert!(!out.exists(), "a results folder from a killed first run");
    assert_eq!(
        staged_temp_files(&out).len(),
        1,
        "the interrupted temporary file"
    );

    // Killed (SIGTERM) after timeseries.csv is in place in the staging folder, while the
    // next file is being written: still no results folder.
    let out = kill_during_writes("-TERM", |d| {
        staging(d).is_some_and(|s| s.join("timeseries.csv").exists())
            && !staged_temp_files(d).is_empty()
    });
    assert!(!out.join("summary.json").exists());
    assert!(!out.join("timeseries.csv").exists());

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
        temp_files(&out).is_empty() && staging(&out).is_none(),
        "stray temporary files or staging folders were not removed"
    );
    assert!(out.join("summary.json").is_file());
    let _ = std::fs::remove_dir_all(out.parent().unwrap());
}

/// A results folder `out` holding a previous run's `summary.json` (its bytes returned).
fn previous_results(out: &Path) -> Vec<u8> {
    std::fs::create_dir(out).unwrap();
    let bytes = b"{\"previous\": true}\n".to_vec();
    std::fs::write(out.join("summary.json"), &bytes).unwrap();
    bytes
}

/// Writes `long.toml`, the hybrid docking with a 20 ms control period (1.6 million
/// control steps to docking: seconds of work even in release, against the milliseconds
/// between the simulation's start and the signal), into `dir` and returns its path.
pub(crate) fn long_scenario(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(repo().join("scenarios/hybrid.toml")).unwrap();
    let path = dir.join("long.toml");
    std::fs::write(
        &path,
        format!("{text}\n[simulation]\ncontrol_period_s = 0.02\n"),
    )
    .unwrap();
    path
}

/// Starts `cdock ARGS` in `cwd`, waits until its simulation runs (the CLI's test hook
/// `CDOCK_TEST_ARMED_FILE` makes a file once SIGINT and SIGTERM stop the simulation, just
/// before it starts), sends `signal` and returns the exit status, stderr and the time from
/// the signal to the exit. Nothing sleeps and hopes: the signal always reaches a running
/// simulation, and a command that ignored it would fail the test after [`PATIENCE`].
pub(crate) fn interrupt(
    args: &[&str],
    cwd: &Path,
    signal_name: &str,
) -> (Option<i32>, String, Duration) {
    let armed = cwd.join("armed");
    let _ = std::fs::remove_file(&armed);
    let mut child = Command::new(BIN)
        .args(args)
        .current_dir(cwd)
        .env_remove("CDOCK_TEST_DELAY_BEFORE_RENAME_MS")
        .env("CDOCK_TEST_ARMED_FILE", &armed)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_for(&mut child, "the simulation started", || armed.exists());
    signal(&child, signal_name);
    let (out, took) = exit_within(child, signal_name);
    (out.status.code(), text(&out.stderr), took)
}

/// The most a command may take from SIGINT or SIGTERM to its exit. It needs one control
/// step of work (microseconds) and its exit, a few milliseconds here; 3 s allows a
/// machine two orders of magnitude slower, or loaded, and is still "within about a
/// second" of what a user waits for.
const STOP_WITHIN: Duration = Duration::from_secs(3);

/// Issue 14: SIGINT (Ctrl-C) and SIGTERM stop a long `cdock run` within a control step, with a message, exit code 130 / 143 and
/// no results files. On main both signals killed the process outright (no exit code, no
/// message).
#[test]
fn a_run_stops_cleanly_on_sigint_and_sigterm() {
    for (signal, code, name) in [("-INT", 130, "SIGINT"), ("-TERM", 143, "SIGTERM")] {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("out");
        let previous = previous_results(&out);
        let scenario = long_scenario(tmp.path());
        let (status, stderr, took) = interrupt(
            &[
                "run",
                scenario.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ],
            tmp.path(),
            signal,
        );
        assert_eq!(status, Some(code), "{signal}: {stderr}");
        assert!(took < STOP_WITHIN, "{signal}: stopped after {took:?}");
        assert!(
            stderr.contains(&format!("interrupted by {name}")) && stderr.contains("are unchanged"),
            "{signal}: {stderr}"
        );
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert_eq!(std::fs::read(out.join("summary.json")).unwrap(), previous);
        for f in ["timeseries.csv", "scenario.toml"] {
            assert!(!out.join(f).exists(), "{signal}: {f} written");
        }
        assert!(
            staging(&out).is_none(),
            "{signal}: the staging folder was left"
        );
    }
}

/// Issue 14: SIGINT stops a `cdock sweep` (four long cases on two threads) within a
/// control step of its running cases, with exit code 130 and no
/// cases.csv or stats.json. On main the process was killed outright.
#[test]
fn a_sweep_stops_cleanly_on_sigint() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("stats.json"), b"{\"previous\": true}\n").unwrap();
    long_scenario(tmp.path());
    let sweep = tmp.path().join("long_sweep.toml");
    std::fs::write(
        &sweep,
        "[sweep]\nname = \"long\"\nbase = \"long.toml\"\nsamples = 2\n\n[[parameter]]\npath = \"simulation.position_tolerance_m\"\nvalues = [0.05, 0.04]\n",
    )
    .unwrap();
    let (status, stderr, took) = interrupt(
        &[
            "sweep",
            sweep.to_str().unwrap(),
            "--threads",
            "2",
            "--out",
            out.to_str().unwrap(),
        ],
        tmp.path(),
        "-INT",
    );
    assert_eq!(status, Some(130), "{stderr}");
    assert!(took < STOP_WITHIN, "stopped after {took:?}");
    assert!(
        stderr.contains("interrupted by SIGINT") && stderr.contains("are unchanged"),
        "{stderr}"
    );
    assert!(!out.join("cases.csv").exists());
    assert_eq!(
        std::fs::read(out.join("stats.json")).unwrap(),
        b"{\"previous\": true}\n"
    );
    assert!(staging(&out).is_none(), "the staging folder was left");
}

/// Issue 24 (class 3): SIGTERM or SIGINT while the results are being written ends the
/// command (exit 143 / 130, with a message) without leaving its staging folder or its
/// lock file beside the results folder, and the previous results stay. And no command
/// leaves a lock file when it ends: after a run, a sweep, `cdock plot`, a failing run and
/// a refused one, the parent folder holds only the results folders and the inputs. On
/// main the staging folder stayed (hidden; 630-736 MB with every step recorded), and
/// every lock file stayed for ever.
#[test]
fn a_signal_while_writing_or_a_finished_command_leaves_nothing_beside_the_results() {
    let beside = |dir: &Path| -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.contains(".cdock-"))
            .collect();
        v.sort();
        v
    };
    let scenario = repo().join("scenarios/per_axis.toml");
    for (sig, code) in [("-TERM", 143), ("-INT", 130)] {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("out");
        let previous = previous_results(&out);
        let mut child = Command::new(BIN)
            .args(["run", scenario.to_str().unwrap(), "--out", "out"])
            .current_dir(tmp.path())
            .env("CDOCK_TEST_DELAY_BEFORE_RENAME_MS", "10000")
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        wait_for(&mut child, "a results file was written", || {
            !staged_temp_files(&out).is_empty()
        });
        signal(&child, sig);
        let (o, _) = exit_within(child, sig);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(code), "{sig}: {err}");
        assert!(err.contains("interrupted by"), "{sig}: {err}");
        assert_eq!(beside(tmp.path()), Vec::<String>::new(), "{sig}");
        assert_eq!(std::fs::read(out.join("summary.json")).unwrap(), previous);
    }

    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let per_axis = std::fs::read_to_string(&scenario).unwrap();
    let short = per_axis.replace("duration_s = 72000.0", "duration_s = 600.0");
    assert_ne!(short, per_axis, "per_axis.toml sets duration_s = 72000.0");
    std::fs::write(d.join("a.toml"), &short).unwrap();
    std::fs::write(
        d.join("fail.toml"),
        short.replace("t1_s = 36000.0", "t1_s = 1e20"),
    )
    .unwrap();
    std::fs::write(d.join("bad.toml"), "[simulation]\nduration_s = -1.0\n").unwrap();
    std::fs::write(
        d.join("s.toml"),
        "[sweep]\nbase = \"a.toml\"\n[[parameter]]\npath = \"simulation.duration_s\"\nvalues = [60.0, 120.0]\n",
    )
    .unwrap();
    for (args, ok) in [
        (&["run", "a.toml", "--out", "out"][..], true),
        (&["plot", "out"][..], true),
        (&["sweep", "s.toml", "--out", "sw"][..], true),
        (&["run", "fail.toml", "--out", "out"][..], false),
        (&["run", "bad.toml", "--out", "out"][..], false),
    ] {
        let o = cdock(args, d);
        assert_eq!(o.status.success(), ok, "{args:?}: {}", text(&o.stderr));
        assert_eq!(beside(d), Vec::<String>::new(), "after {args:?}");
    }
}
