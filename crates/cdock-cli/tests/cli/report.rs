//! The dispersion report of `cdock sweep` (`stats.json["report"]`, the printed report)
//! against `cases.csv`, recomputed here.

use crate::common::*;

/// `scenarios/per_axis.toml` with the chaser's offset dispersed around 50 m behind on
/// V-bar (sigma 5/10/5 m), `samples` cases; `extra` is appended (more parameters).
fn write_sweep(dir: &Path, samples: u32, extra: &str) {
    let base = repo().join("scenarios/per_axis.toml");
    let sweep = format!(
        "[sweep]\nname = \"report\"\nbase = {:?}\nseed = 7\nsamples = {samples}\n\n\
         [[parameter]]\npath = \"chaser.offset_lvlh_m\"\ndistribution = \"normal\"\n\
         mean = [0.0, -50.0, 0.0]\nstd = [5.0, 10.0, 5.0]\n{extra}",
        base.to_str().unwrap()
    );
    std::fs::write(dir.join("sweep.toml"), sweep).unwrap();
}

/// The rows of `cases.csv` as maps column -> cell.
fn rows(path: &Path) -> Vec<std::collections::BTreeMap<String, String>> {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(str::to_owned).collect();
    r.records()
        .map(|rec| {
            header
                .iter()
                .cloned()
                .zip(rec.unwrap().iter().map(str::to_owned))
                .collect()
        })
        .collect()
}

fn num(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn report_agrees_with_cases_csv_and_the_closed_form_bound() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    write_sweep(d, 8, "");
    let o = cdock(
        &["sweep", "sweep.toml", "--threads", "2", "--out", "out"],
        d,
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let rows = rows(&d.join("out/cases.csv"));
    assert_eq!(rows.len(), 8);
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("out/stats.json")).unwrap()).unwrap();
    let report = &stats["report"];
    assert_eq!(report["cases"], 8);
    assert_eq!(report["completed"], 8);

    // Every case docks here; the counts and rates from the rows.
    let docked = rows.iter().filter(|r| r["outcome"] == "docked").count();
    let held = rows.iter().filter(|r| r["guarantee"] == "held").count();
    assert_eq!(docked, 8, "every case docks: {rows:?}");
    assert_eq!(report["docked"]["successes"], docked);
    assert_eq!(report["docked"]["cases"], 8);
    assert_eq!(num(&report["docked"]["rate"]), 1.0);
    assert_eq!(report["guarantee_held"]["successes"], held);
    assert_eq!(num(&report["guarantee_held"]["rate"]), held as f64 / 8.0);

    // No failure in n = 8: the bound p solves p^8 = 1 - C.
    for (key, c) in [("lower_90", 0.9_f64), ("lower_95", 0.95)] {
        let closed = ((1.0 - c).ln() / 8.0).exp();
        let got = num(&report["docked"][key]);
        assert!((got - closed).abs() < 1e-15, "{key}: {got} vs {closed}");
    }
    // 0.1^(1/8) = 0.74989..., 0.05^(1/8) = 0.68766...: printed rounded down.
    let out = text(&o.stdout);
    assert!(
        out.contains("docked 8/8 = 100.00 % (>= 74.98 % at 90 %, >= 68.76 % at 95 %)"),
        "{out}"
    );
    assert!(out.contains("guarantee held "), "{out}");

    // A mean and a max of the rows' values, in case order.
    let col = |name: &str| -> Vec<f64> {
        rows.iter()
            .map(|r| r[name].parse::<f64>().unwrap())
            .collect()
    };
    let metrics = &report["metrics"];
    for (name, over) in [
        ("docking_time_s", "docked"),
        ("min_distance_m", "completed"),
        ("delta_v_mps", "docked"),
    ] {
        let v = col(name);
        let m = &metrics[name];
        assert_eq!(m["over"], over);
        assert_eq!(m["count"], 8);
        let mean = v.iter().sum::<f64>() / 8.0;
        let got = num(&m["mean"]);
        // Eight values summed in another order: 16 EPS.
        assert!(
            (got - mean).abs() <= 16.0 * f64::EPSILON * mean.abs(),
            "{name}: {got} vs {mean}"
        );
        let max = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(num(&m["max"]), max, "{name}");
        let min = v.iter().copied().fold(f64::INFINITY, f64::min);
        assert_eq!(num(&m["min"]), min, "{name}");
        // The sample standard deviation (n - 1), two passes.
        let std = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 7.0).sqrt();
        let got = num(&m["std"]);
        // The same two passes in another order: 64 EPS.
        assert!(
            (got - std).abs() <= 64.0 * f64::EPSILON * std,
            "{name}: std {got} vs {std}"
        );
        assert!(
            out.contains(&format!("  {name} ")),
            "{name} not printed: {out}"
        );
    }
    assert_eq!(metrics["docking_time_s"]["unit"], "s");
    assert_eq!(metrics["min_distance_m"]["unit"], "m");
    // The keys that were there before the report, unchanged in meaning.
    assert_eq!(num(&stats["success_rate"]), 1.0);
    assert_eq!(
        stats["docking_time_s"]["mean"], metrics["docking_time_s"]["mean"],
        "one mean for both"
    );
}

/// Invalid cases count as not docked and not held, and are counted.
#[test]
fn invalid_cases_count_against_the_rates() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    write_sweep(
        d,
        2,
        "\n[[parameter]]\npath = \"chaser.mass_kg\"\nvalues = [150.0, -1.0]\n",
    );
    let o = cdock(&["sweep", "sweep.toml", "--out", "out"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let rows = rows(&d.join("out/cases.csv"));
    let invalid = rows.iter().filter(|r| r["outcome"] == "invalid").count();
    let docked = rows.iter().filter(|r| r["outcome"] == "docked").count();
    assert_eq!((rows.len(), invalid, docked), (4, 2, 2));
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("out/stats.json")).unwrap()).unwrap();
    let report = &stats["report"];
    assert_eq!(report["cases"], 4);
    assert_eq!(report["completed"], 2);
    assert_eq!(report["invalid"], 2);
    assert_eq!(report["docked"]["successes"], 2);
    assert_eq!(report["docked"]["cases"], 4);
    assert_eq!(num(&report["docked"]["rate"]), 0.5);
    assert_eq!(report["metrics"]["docking_time_s"]["count"], 2);
    // 2 of 4 at 90 %: the bound p solves P(X >= 2 | 4, p) = 0.1, i.e.
    // 1 - (1 - p)^4 - 4 p (1 - p)^3 = 0.1 (written out here).
    let p = num(&report["docked"]["lower_90"]);
    let tail = 1.0 - (1.0 - p).powi(4) - 4.0 * p * (1.0 - p).powi(3);
    assert!((tail - 0.1).abs() < 1e-12, "{p}: tail {tail}");
    assert!(
        text(&o.stdout).contains("docked 2/4 = 50.00 % (>= "),
        "{}",
        text(&o.stdout)
    );
}
