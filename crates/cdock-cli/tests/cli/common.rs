//! Shared helpers, limits and imports of the cli tests.

pub use std::path::{Path, PathBuf};
pub use std::process::{Command, Stdio};
pub use std::time::{Duration, Instant};

pub use crate::shared::{BIN, cdock, column, repo, text};

pub fn summary(dir: &Path) -> serde_json::Value {
    let s = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    serde_json::from_str(&s).unwrap()
}

/// Every line of a CSV has the header's number of fields and the file ends with a newline.
pub fn assert_complete_csv(path: &Path) -> usize {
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
pub fn assert_figure(dir: &Path, fig: &str, min_bytes: usize) {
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
pub fn assert_no_stray_temp(dir: &Path) {
    for e in std::fs::read_dir(dir).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.starts_with(".cdock-tmp-"), "stray {name}");
    }
}

/// The CSV columns of an allocated six-thruster run after the base ones, as docs/cli.md
/// lists them (written out here, not taken from the code under test).
pub fn allocated_columns() -> Vec<String> {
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

pub const BASIC_FIGURES: [&str; 4] = ["trajectory", "error", "mass", "acceleration"];
pub const ALLOCATION_FIGURES: [&str; 3] = ["voltages", "currents", "forces"];

/// Writes `body` to `dir/name`, runs `cdock check` and `cdock run --out out` on it and
/// asserts their exit codes (`check_code`, `run_code`) and that the run wrote no results;
/// returns both outputs.
pub fn check_then_run(
    dir: &Path,
    name: &str,
    body: &str,
    (check_code, run_code): (i32, i32),
) -> (std::process::Output, std::process::Output) {
    std::fs::write(dir.join(name), body).unwrap();
    let check = cdock(&["check", name], dir);
    assert_eq!(
        check.status.code(),
        Some(check_code),
        "check {name}: {}{}",
        text(&check.stdout),
        text(&check.stderr)
    );
    let run = cdock(&["run", name, "--out", "out"], dir);
    assert_eq!(
        run.status.code(),
        Some(run_code),
        "run {name}: {}{}",
        text(&run.stdout),
        text(&run.stderr)
    );
    assert!(!dir.join("out/timeseries.csv").exists());
    (check, run)
}

/// Writes `body` to `dir/name` and runs `cdock check` and `cdock run` on it: both must
/// exit 2 with the same message on stderr (and write no results), which is returned.
pub fn refused_by_check_and_run(dir: &Path, name: &str, body: &str) -> String {
    let (check, run) = check_then_run(dir, name, body, (2, 2));
    let msg = text(&check.stderr);
    assert_eq!(
        msg,
        text(&run.stderr),
        "check and run report the same error"
    );
    msg
}

/// `cdock plot` with a deadline: (exit code, stderr); a run past 60 s is a hang.
pub fn plot_within_deadline(dir: &Path) -> (Option<i32>, String) {
    let mut c = Command::new(BIN)
        .args(["plot", dir.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while c.try_wait().unwrap().is_none() {
        if start.elapsed() > Duration::from_secs(60) {
            let _ = c.kill();
            panic!("cdock plot {} hangs", dir.display());
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let o = c.wait_with_output().unwrap();
    (o.status.code(), text(&o.stderr))
}

/// How long a test waits for a state of a command it watches (armed, a file written) or
/// for its exit after a signal, before it fails: a guard against a hang, not a measure.
/// The command needs milliseconds for each on the 2-core development machine.
pub const PATIENCE: Duration = Duration::from_secs(60);

/// Polls `ready` every 5 ms until it holds. Panics naming `what` if `child` ends first or
/// after [`PATIENCE`] (killing the child).
pub fn wait_for(child: &mut std::process::Child, what: &str, ready: impl Fn() -> bool) {
    let start = Instant::now();
    while !ready() {
        if let Some(status) = child.try_wait().unwrap() {
            panic!("the command ended ({status}) before {what}");
        }
        if start.elapsed() > PATIENCE {
            let _ = child.kill();
            panic!("{what}: not within {PATIENCE:?}");
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Waits for `child` to exit, at most [`PATIENCE`] (then kills it and panics naming
/// `what`); returns its output and how long it took to exit.
pub fn exit_within(child: std::process::Child, what: &str) -> (std::process::Output, Duration) {
    let start = Instant::now();
    let mut child = child;
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > PATIENCE {
            let _ = child.kill();
            panic!("{what}: still running {PATIENCE:?} after the signal");
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let took = start.elapsed();
    (child.wait_with_output().unwrap(), took)
}

/// Sends `sig` (`-KILL`, `-TERM`, `-INT`) to `child`.
pub fn signal(child: &std::process::Child, sig: &str) {
    let s = Command::new("kill")
        .args([sig, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(s.success(), "kill {sig}");
}
