//! Atomic writes under SIGKILL and SIGTERM.

use crate::common::*;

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
