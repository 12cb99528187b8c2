//! Sweeps: byte-identical across thread counts, the voltage trade, invalid cases.

use crate::common::*;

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

/// Issue 24 (class 6): `--threads` above 1024 (or 0) is refused with exit 2 naming the
/// allowed range, before anything runs or is written; on main `--threads 20000` printed
/// nothing and never exited, and `100000` panicked or exited 143 without a word. 1024 on a
/// two-case sweep runs (on two threads: none is started without a case).
#[test]
fn thread_counts_beyond_the_bound_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    std::fs::write(
        d.join("q.toml"),
        "[sweep]\nname = \"q\"\n[scenario.simulation]\nduration_s = 60.0\n[[parameter]]\npath = \"simulation.control_period_s\"\nvalues = [1.0, 2.0]\n",
    )
    .unwrap();
    for n in ["0", "1025", "20000", "100000"] {
        let o = cdock(&["sweep", "q.toml", "--threads", n, "--out", "out"], d);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "--threads {n}: {err}");
        assert!(err.contains("1..=1024"), "--threads {n}: {err}");
        assert!(!d.join("out").exists(), "--threads {n} wrote results");
    }
    let o = cdock(&["sweep", "q.toml", "--threads", "1024", "--out", "out"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("on 2 thread(s)"),
        "{}",
        text(&o.stderr)
    );
    assert!(d.join("out/cases.csv").is_file());
}
