//! End-to-end tests of the allocation figures (`voltages`, `currents`, `forces`): drawn by
//! `cdock run --plot` and `cdock plot` for allocated runs only, with the limits of the
//! `actuation` block of `summary.json`, and cleaned from a folder that an ideal run reuses.

use std::path::Path;

mod common;
use common::{cdock, column, text};

const ALLOCATION_FIGURES: [&str; 3] = ["voltages", "currents", "forces"];
const BASIC_FIGURES: [&str; 4] = ["trajectory", "error", "mass", "acceleration"];

/// Runs `body` as `NAME.toml` in `dir` into `dir/NAME` with `--plot`; returns the folder.
fn run_plotted(dir: &Path, name: &str, body: &str) -> std::path::PathBuf {
    std::fs::write(dir.join(format!("{name}.toml")), body).unwrap();
    let o = cdock(
        &["run", &format!("{name}.toml"), "--out", name, "--plot"],
        dir,
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    dir.join(name)
}

/// A PNG of at least `min_bytes` and an SVG with text; returns the SVG.
fn assert_figure(dir: &Path, fig: &str, min_bytes: usize) -> String {
    let png =
        std::fs::read(dir.join(format!("{fig}.png"))).unwrap_or_else(|e| panic!("{fig}.png: {e}"));
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{fig}.png");
    assert!(
        png.len() > min_bytes,
        "{fig}.png is suspiciously small ({} bytes)",
        png.len()
    );
    let svg = std::fs::read_to_string(dir.join(format!("{fig}.svg"))).unwrap();
    assert!(svg.contains("<svg") && svg.contains("<text"), "{fig}.svg");
    svg
}

/// The six-axis hybrid demo with allocation, short, and a final distance (49.5 m) that
/// the chaser, starting 50 m from the target's centre, crosses within the run.
const ALLOCATED: &str = "name = \"alloc\"\n[actuator]\nlimit = \"allocated\"\n\
    [allocation]\nfinal_distance_m = 49.5\n[simulation]\nduration_s = 2500.0\n";

#[test]
fn an_allocated_run_draws_the_allocation_figures_and_plot_redraws_them() {
    let tmp = tempfile::tempdir().unwrap();
    let out = run_plotted(tmp.path(), "alloc", ALLOCATED);
    for fig in BASIC_FIGURES {
        assert_figure(&out, fig, 20_000);
    }

    let voltages = assert_figure(&out, "voltages", 30_000);
    assert!(voltages.contains("alloc: chaser and target potentials"));
    for label in [
        "V_c chaser",
        "V_t target",
        "±V_c,max = 20 kV",
        "±V_t,max = 20 kV",
        "arcing limit 100 V",
        "potential (kV)",
        "time (min)",
    ] {
        assert!(voltages.contains(label), "voltages.svg lacks {label:?}");
    }
    // The crossing of 49.5 m, interpolated between the records, in minutes.
    let t = column(&out, "t_s");
    let d: Vec<f64> = ["rho_r_m", "rho_t_m", "rho_n_m"]
        .map(|c| column(&out, c))
        .iter()
        .fold(vec![0.0; t.len()], |acc, c| {
            acc.iter().zip(c).map(|(a, x)| a + x * x).collect()
        })
        .iter()
        .map(|x| x.sqrt())
        .collect();
    let k = d
        .iter()
        .position(|x| *x < 49.5)
        .expect("the run crosses 49.5 m");
    assert!(k > 0, "the run starts inside 49.5 m");
    let cross = t[k - 1] + (d[k - 1] - 49.5) / (d[k - 1] - d[k]) * (t[k] - t[k - 1]);
    let shown = format!("from {} min", (cross / 60.0 * 100.0).round() / 100.0);
    assert!(
        voltages.contains("centre distance &lt; 49.5 m") && voltages.contains(&shown),
        "voltages.svg lacks the crossing {shown:?}"
    );

    let currents = assert_figure(&out, "currents", 30_000);
    for (k, dir) in ["+R", "-R", "+T", "-T", "+N", "-N"].iter().enumerate() {
        let title = format!("thruster {}: {dir}", k + 1);
        assert!(currents.contains(&title), "currents.svg lacks {title:?}");
    }
    assert!(!currents.contains("thruster 7"));
    for label in [
        "I+ emitter current",
        "I- emitter current",
        "I_max = 0.5 mA",
        "charge gun",
        "I_gun gun current",
        "I_gun,max = 3 mA",
        "current (mA)",
    ] {
        assert!(currents.contains(label), "currents.svg lacks {label:?}");
    }

    let forces = assert_figure(&out, "forces", 30_000);
    for label in [
        "F_C Coulomb force",
        "F_thr thrust",
        "radial R (µN)",
        "transverse T (µN)",
        "normal N (µN)",
        "norm (µN)",
        "|F_C + F_thr|",
        "share of ∫|F| dt:",
    ] {
        assert!(forces.contains(label), "forces.svg lacks {label:?}");
    }

    // `cdock plot` re-creates them from the folder alone.
    for fig in ALLOCATION_FIGURES {
        for ext in ["png", "svg"] {
            std::fs::remove_file(out.join(format!("{fig}.{ext}"))).unwrap();
        }
    }
    let o = cdock(&["plot", "alloc"], tmp.path());
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).contains("acceleration, voltages, currents, forces"),
        "{}",
        text(&o.stdout)
    );
    for fig in ALLOCATION_FIGURES {
        assert_figure(&out, fig, 30_000);
    }
    assert_eq!(
        std::fs::read_to_string(out.join("voltages.svg")).unwrap(),
        voltages,
        "the redrawn figure differs"
    );
}

#[test]
fn an_ideal_run_draws_no_allocation_figure_and_clears_stale_ones() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let ideal = "[actuator]\nlimit = \"none\"\n[simulation]\nduration_s = 600.0\n";
    let out = run_plotted(d, "ideal", ideal);
    for fig in BASIC_FIGURES {
        assert_figure(&out, fig, 10_000);
    }
    for fig in ALLOCATION_FIGURES {
        for ext in ["png", "svg"] {
            assert!(!out.join(format!("{fig}.{ext}")).exists(), "{fig}.{ext}");
        }
    }
    let o = cdock(&["plot", "ideal"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(!text(&o.stdout).contains("voltages"), "{}", text(&o.stdout));
    assert!(!out.join("currents.png").exists());

    // An allocated run's figures, then an ideal run into the same folder: none is left.
    std::fs::write(
        d.join("short.toml"),
        "[actuator]\nlimit = \"allocated\"\n[simulation]\nduration_s = 300.0\n",
    )
    .unwrap();
    let o = cdock(&["run", "short.toml", "--out", "reused", "--plot"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    for fig in ALLOCATION_FIGURES {
        assert!(d.join(format!("reused/{fig}.svg")).is_file(), "{fig}");
    }
    std::fs::write(d.join("ideal.toml"), ideal).unwrap();
    let o = cdock(&["run", "ideal.toml", "--out", "reused"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    for fig in ALLOCATION_FIGURES {
        for ext in ["png", "svg"] {
            let p = d.join(format!("reused/{fig}.{ext}"));
            assert!(!p.exists(), "stale {}", p.display());
        }
    }
}

#[test]
fn the_currents_figure_follows_a_custom_layout_without_a_gun() {
    let tmp = tempfile::tempdir().unwrap();
    let body = "name = \"tri\"\n[actuator]\nlimit = \"allocated\"\n\
        [actuator.thrusters]\ncurrent_max_a = 4e-4\n\
        directions_body = [[1, 0, 0], [-0.5, 0.8660254037844386, 0], \
        [-0.5, -0.8660254037844386, 0]]\n\
        [allocation.gun]\nkind = \"none\"\n[simulation]\nduration_s = 300.0\n";
    let out = run_plotted(tmp.path(), "tri", body);
    let currents = assert_figure(&out, "currents", 20_000);
    for title in [
        "thruster 1: +R",
        "thruster 2: (-0.5, 0.87, 0) RTN",
        "thruster 3: (-0.5, -0.87, 0) RTN",
    ] {
        assert!(currents.contains(title), "currents.svg lacks {title:?}");
    }
    assert!(currents.contains("I_max = 0.4 mA"));
    assert!(!currents.contains("thruster 4"));
    assert!(!currents.contains("charge gun") && !currents.contains("I_gun"));
    // Without a gun the chaser potential is limited to min V_th.
    let voltages = assert_figure(&out, "voltages", 20_000);
    assert!(voltages.contains("±V_c,max = 1.5 kV"), "voltages.svg");
    assert!(voltages.contains("centre distance stays"));
    assert_figure(&out, "forces", 20_000);
}
