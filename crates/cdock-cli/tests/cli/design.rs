//! `cdock design`: the shortest horizon found on the same draws meets the target when its
//! cases are run again, the bracket's lower end does not; bad `[design]` input is refused
//! with its place and nothing is written; SIGINT stops it.

use crate::common::*;
use crate::signals::{interrupt, long_scenario};

/// 12 cases of the per-axis docking with a dispersed offset, at a 5 s control period (a
/// short test); `extra` is appended (parameters, a `[design]` table).
fn sweep_text(extra: &str) -> String {
    let base = repo().join("scenarios/per_axis.toml");
    format!(
        r#"
[sweep]
name = "hdesign"
base = {:?}
seed = 3
samples = 12

[[parameter]]
path = "chaser.offset_lvlh_m"
distribution = "normal"
mean = [0.0, -50.0, 0.0]
std = [10.0, 30.0, 10.0]

[[parameter]]
path = "simulation.control_period_s"
values = [5.0]
{extra}"#,
        base.to_str().unwrap()
    )
}

const DESIGN: &str = "
[design]
target = 0.5
confidence = 0.5
horizon_min_s = 30000.0
horizon_max_s = 90000.0
scan_points = 4
tolerance_s = 2000.0
";

/// `P(X >= k)` for `X ~ Binomial(n, p)`, summed term by term: the Clopper-Pearson lower
/// bound at confidence `C` is at least `p` exactly when this is at most `1 - C`.
fn upper_tail(k: u64, n: u64, p: f64) -> f64 {
    (k..=n)
        .map(|j| {
            let choose: f64 = (0..j).map(|i| (n - i) as f64 / (j - i) as f64).product();
            choose * p.powi(j as i32) * (1.0 - p).powi((n - j) as i32)
        })
        .sum()
}

/// Runs the sweep's cases at `T1 = T2 = t1_s` with `cdock sweep` (a one-value grid of
/// both keys: the grid draws nothing, so every case keeps its index and its draws) and
/// counts the cases whose guarantee held in cases.csv.
fn held_at(d: &Path, t1_s: f64, out: &str) -> u64 {
    let grid = format!(
        "\n[[parameter]]\npaths = [\"controller.ptsmc.t1_s\", \"controller.ptsmc.t2_s\"]\nvalues = [{t1_s:?}]\n"
    );
    let file = format!("{out}.toml");
    std::fs::write(d.join(&file), sweep_text(&grid)).unwrap();
    let o = cdock(&["sweep", &file, "--out", out], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let csv = std::fs::read_to_string(d.join(out).join("cases.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let g = header.iter().position(|h| *h == "guarantee").unwrap();
    let t1 = header
        .iter()
        .position(|h| *h == "controller.ptsmc.t1_s")
        .unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 12);
    assert!(rows.iter().all(|r| r[t1].parse::<f64>().unwrap() == t1_s));
    rows.iter().filter(|r| r[g] == "held").count() as u64
}

#[test]
fn the_horizon_found_meets_the_target_on_the_same_draws_and_its_bracket_does_not() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("d.toml"), sweep_text(DESIGN)).unwrap();
    let mut files = Vec::new();
    for threads in ["1", "2"] {
        let out = format!("des{threads}");
        let o = cdock(
            &["design", "d.toml", "--threads", threads, "--out", &out],
            d,
        );
        assert!(o.status.success(), "{}", text(&o.stderr));
        let stdout = text(&o.stdout);
        assert!(stdout.contains("meets 0.5 at 0.5 confidence"), "{stdout}");
        assert!(stdout.contains("bracket: fails at T1 + T2 ="), "{stdout}");
        files.push(std::fs::read(d.join(&out).join("design.json")).unwrap());
    }
    assert!(
        files[0] == files[1],
        "design.json differs on 1 and 2 threads"
    );
    let r: serde_json::Value = serde_json::from_slice(&files[0]).unwrap();
    assert_eq!(r["cases"], 12);
    assert_eq!(r["found"], true);
    let f = &r["horizon"];
    let b = &r["failed_below"];
    let num = |v: &serde_json::Value| v.as_f64().unwrap();
    let (found_s, below_s) = (num(&f["horizon_s"]), num(&b["horizon_s"]));
    // T1 = T2 (the base's ratio), T1 + T2 = the horizon.
    assert_eq!(num(&f["t1_s"]), num(&f["t2_s"]));
    assert_eq!(num(&f["t1_s"]) + num(&f["t2_s"]), found_s);
    assert!(below_s < found_s && found_s - below_s <= 2000.0, "{r}");
    // Every evaluated horizon below the one found fails; the bracket's lower end is the
    // largest of them.
    let evals = r["evaluations"].as_array().unwrap();
    let below: Vec<f64> = evals
        .iter()
        .filter(|e| num(&e["horizon_s"]) < found_s)
        .inspect(|e| assert_eq!(e["passes"], false, "{e}"))
        .map(|e| num(&e["horizon_s"]))
        .collect();
    assert_eq!(below.iter().copied().fold(f64::MIN, f64::max), below_s);
    // The scan's grid: 30000, 50000, 70000, 90000 s from the lowest up.
    let scan: Vec<f64> = evals
        .iter()
        .filter(|e| e["phase"] == "scan")
        .map(|e| num(&e["horizon_s"]))
        .collect();
    assert_eq!(
        scan,
        [30000.0, 50000.0, 70000.0, 90000.0][..scan.len()].to_vec()
    );

    // The cases run again at the horizon found and at the bracket's lower end, by
    // `cdock sweep`: the same held counts, and the target met at one and not the other
    // (the binomial tail at the target against 1 - confidence).
    let (target, confidence) = (0.5, 0.5);
    let held_found = held_at(d, num(&f["t1_s"]), "at_found");
    let held_below = held_at(d, num(&b["t1_s"]), "at_below");
    assert_eq!(held_found, f["held"].as_u64().unwrap());
    assert_eq!(held_below, b["held"].as_u64().unwrap());
    assert!(
        upper_tail(held_found, 12, target) <= 1.0 - confidence,
        "{held_found} of 12 does not show {target}"
    );
    assert!(
        upper_tail(held_below, 12, target) > 1.0 - confidence,
        "{held_below} of 12 shows {target}"
    );
    assert!(held_below < held_found);
}

/// The 1-based line of `body` that starts with `start`.
fn line_of(body: &str, start: &str) -> usize {
    body.lines().position(|l| l.starts_with(start)).unwrap() + 1
}

/// Writes `body` as `bad.toml`, runs `cdock design` on it: exit 2, nothing written; the
/// message is returned.
fn refused(d: &Path, body: &str) -> String {
    std::fs::write(d.join("bad.toml"), body).unwrap();
    let o = cdock(&["design", "bad.toml", "--out", "out"], d);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(!d.join("out").exists(), "results written");
    assert!(text(&o.stdout).is_empty());
    text(&o.stderr)
}

#[test]
fn bad_design_input_is_refused_with_its_place_and_nothing_is_written() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    for (key, value, says) in [
        ("confidence", "1.5", "confidence = 1.5 must be in (0, 1)"),
        ("confidence", "0.0", "confidence = 0 must be in (0, 1)"),
        ("target", "1.0", "target = 1 must be in (0, 1)"),
        ("target", "nan", "target = NaN must be in (0, 1)"),
        ("tolerance_s", "-5.0", "tolerance_s = -5 s must be > 0"),
        ("horizon_min_s", "-1.0", "horizon_min_s = -1 s must be > 0"),
        ("ratio", "0.0", "ratio = 0 must be > 0"),
        ("scan_points", "1", "scan_points = 1 must be 2 to 1000"),
        (
            "scan_points",
            "-1",
            "integer `-1` (expected integer, 2 to 1000)",
        ),
        (
            "target",
            "\"x\"",
            "invalid type: string \"x\" (expected float, (0, 1))",
        ),
    ] {
        let body = sweep_text(&format!("\n[design]\n{key} = {value}\n"));
        let m = refused(d, &body);
        let at = format!(
            "bad.toml:{}:{}: error: key `design.{key}`: ",
            line_of(&body, key),
            key.len() + 4
        );
        assert!(m.starts_with(&at), "{key} = {value}: {m}");
        assert!(m.contains(says), "{key} = {value}: {m}");
        // `cdock sweep` refuses the same file with the same message.
        let o = cdock(&["sweep", "bad.toml", "--out", "out"], d);
        assert_eq!(o.status.code(), Some(2));
        assert_eq!(text(&o.stderr), m);
    }
    // min >= max: named at horizon_max_s, with both values.
    let body = sweep_text("\n[design]\nhorizon_min_s = 5000.0\nhorizon_max_s = 4000.0\n");
    let m = refused(d, &body);
    assert!(
        m.starts_with(&format!(
            "bad.toml:{}:17: error: key `design.horizon_max_s`: ",
            line_of(&body, "horizon_max_s")
        )) && m.contains("horizon_min_s = 5000 s must be below horizon_max_s = 4000 s"),
        "{m}"
    );
    // A default min above a given max says where the default comes from.
    let m = refused(d, &sweep_text("\n[design]\nhorizon_max_s = 100.0\n"));
    assert!(
        m.contains("horizon_min_s = 18000 s (the default, a quarter of the base's T1 + T2)"),
        "{m}"
    );
    // A misspelt key: the nearest valid one.
    let body = sweep_text("\n[design]\nconfidnce = 0.9\n");
    let m = refused(d, &body);
    assert!(
        m.starts_with(&format!(
            "bad.toml:{}:1: error: key `design.confidnce`: unknown key",
            line_of(&body, "confidnce")
        )) && m.contains("did you mean `confidence`?"),
        "{m}"
    );
    // 12 cases cannot show the default 99.73 % at 90 %: 852 are needed.
    let m = refused(d, &sweep_text(""));
    assert!(
        m.contains("key `design.target`: 12 case(s) cannot show 0.9973 at 0.9 confidence")
            && m.contains("at least 852 cases are needed"),
        "{m}"
    );
    // The design sets T1 and T2 itself: a parameter varying them is refused, located.
    let body = sweep_text(&format!(
        "{DESIGN}\n[[parameter]]\npaths = [\"controller.ptsmc.t2_s\"]\nvalues = [1000.0]\n"
    ));
    let m = refused(d, &body);
    assert!(
        m.starts_with(&format!(
            "bad.toml:{}:9: error: key `parameter[2].paths`: parameter 3 varies `controller.ptsmc.t2_s`",
            line_of(&body, "paths = [\"controller.ptsmc.t2_s")
        )),
        "{m}"
    );
    // A Lyapunov base has no horizon.
    let m = refused(
        d,
        "[sweep]\nsamples = 2\n[scenario.controller]\nkind = \"lyapunov\"\n[design]\ntarget = 0.2\n",
    );
    assert!(
        m.starts_with("bad.toml:4:8: error: key `scenario.controller.kind`: the horizon design needs the predefined-time controller"),
        "{m}"
    );
}

/// SIGINT stops `cdock design` while a horizon's cases run: exit 130, the message, no
/// design.json, the previous results kept.
#[test]
fn a_design_stops_cleanly_on_sigint() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let out = d.join("out");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("design.json"), b"{\"previous\": true}\n").unwrap();
    long_scenario(d);
    std::fs::write(
        d.join("long_design.toml"),
        "[sweep]\nname = \"long\"\nbase = \"long.toml\"\nsamples = 2\n[design]\ntarget = 0.2\nconfidence = 0.5\n",
    )
    .unwrap();
    let (status, stderr, _) = interrupt(
        &[
            "design",
            "long_design.toml",
            "--threads",
            "2",
            "--out",
            "out",
        ],
        d,
        "-INT",
    );
    assert_eq!(status, Some(130), "{stderr}");
    assert!(
        stderr.contains("interrupted by SIGINT") && stderr.contains("are unchanged"),
        "{stderr}"
    );
    assert_eq!(
        std::fs::read(out.join("design.json")).unwrap(),
        b"{\"previous\": true}\n"
    );
    let strays: Vec<String> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".cdock-"))
        .collect();
    assert!(strays.is_empty(), "{strays:?}");
}

/// docs/cli.md documents every `[design]` key as the code declares it (type, unit,
/// default, range, meaning): the table generated from `DesignSettings`, as docs/scenario.md
/// is generated for the scenario's tables.
#[test]
fn the_design_keys_are_documented_as_declared() {
    use cdock_core::param::{TableInfo, markdown};
    use cdock_core::scenario::design::DesignSettings;
    let generated = markdown(&[TableInfo::of::<DesignSettings>("design")]);
    // Under the docs' own heading.
    let (_, table) = generated.split_once('\n').unwrap();
    let doc = std::fs::read_to_string(repo().join("docs/cli.md")).unwrap();
    assert!(
        doc.contains(table),
        "docs/cli.md lacks the [design] table as the code declares it:\n{table}"
    );
}
