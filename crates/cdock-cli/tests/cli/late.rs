//! Issue 24, classes 4 and 5 end to end: a scenario that `check` accepts either runs or
//! fails naming the key it is about, with its file, line and column and the simulated
//! time; a failure that the check can decide is refused by `check` and `run` alike
//! (exit 2), one that comes later names the key when `run` fails (exit 1). Each test's
//! doc says what the code before it did.

use crate::common::*;

/// The hybrid docking (allocated: Coulomb force, gun, emitters) with `extra` appended.
fn hybrid(extra: &str) -> String {
    let base = std::fs::read_to_string(repo().join("scenarios/hybrid.toml")).unwrap();
    format!("{base}\n{extra}")
}

/// The line (1-based) of the first line of `text` that starts with `start`.
fn line_of(text: &str, start: &str) -> usize {
    text.lines()
        .position(|l| l.starts_with(start))
        .unwrap_or_else(|| panic!("no line starts with {start:?}"))
        + 1
}

/// No number of 30 digits or more in `m` (a current once printed as a ~100-digit
/// decimal), and no advice that no key can follow.
fn assert_readable(m: &str) {
    let mut run = 0;
    for c in m.chars() {
        run = if c.is_ascii_digit() { run + 1 } else { 0 };
        assert!(run < 30, "a number of 30 digits or more: {m}");
    }
    assert!(!m.contains("widen the bracket"), "{m}");
}

/// Writes `body` to `dir/name`: `cdock check` accepts it (exit 0), `cdock run` fails with
/// exit 1 and writes no results; returns run's message.
fn accepted_then_fails(dir: &Path, name: &str, body: &str) -> String {
    text(&check_then_run(dir, name, body, (0, 1)).1.stderr)
}

/// Before: `check` said ok, and `run` exited 1 at t = 2 or 3 s with "no floating
/// potential in [-400000, 400000] V ... widen the bracket or check the environment", no
/// key, no position, one current printed as a ~100-digit decimal. Without electrons (or
/// with too few to outweigh the charge balance's rounding) the chaser's current never
/// changes sign, whatever the allocation commands: refused, naming the density.
#[test]
fn a_plasma_without_electrons_is_refused_naming_the_density() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    for n_e in ["0.0", "1e-12", "5e-324"] {
        let body = hybrid(&format!(
            "[environment.plasma]\npreset = \"geo_moderate\"\nelectron_density_m3 = {n_e}\n"
        ));
        let line = line_of(&body, "electron_density_m3");
        let m = refused_by_check_and_run(d, "ne.toml", &body);
        assert!(
            m.starts_with(&format!(
                "ne.toml:{line}:23: error: key `environment.plasma.electron_density_m3`: no run can go on in this plasma"
            )),
            "{n_e}: {m}"
        );
        assert!(
            m.contains("the chaser has no floating potential in the bracket"),
            "{m}"
        );
        assert_readable(&m);
    }
}

/// Before: `basilisk_default` with `plan = "truth"` and a density of 1e12 passed `check`
/// and failed at t = 1 s, with a chaser area of 1e12 at t = 3 s, both without a key. The
/// first now fails in the control period the check runs (refused, naming the density);
/// the second later, and `run` names the area where the file gives it, with the time.
#[test]
fn a_truth_plan_on_a_plateau_names_the_plasma_key() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let plasma = "[environment.plasma]\npreset = \"basilisk_default\"\nplan = \"truth\"\n";
    let body = hybrid(&format!("{plasma}electron_density_m3 = 1e12\n"));
    let line = line_of(&body, "electron_density_m3");
    let m = refused_by_check_and_run(d, "dense.toml", &body);
    assert!(
        m.starts_with(&format!(
            "dense.toml:{line}:23: error: key `environment.plasma.electron_density_m3`: the run would fail at t = 1 s: the chaser's potential in the plasma failed at t = 1 s"
        )),
        "{m}"
    );
    assert_readable(&m);

    let body = hybrid(&format!(
        "{plasma}[environment.plasma.chaser]\narea_m2 = 1e12\n"
    ));
    let line = line_of(&body, "area_m2");
    let m = accepted_then_fails(d, "area.toml", &body);
    assert!(
        m.starts_with(&format!(
            "area.toml:{line}:11: error: key `environment.plasma.chaser.area_m2`: the run failed at t = 3 s: the chaser's potential in the plasma failed at t = 3 s"
        )),
        "{m}"
    );
    assert_readable(&m);
}

/// Before: `t1_s = 7.2e16` passed `check` and `run` failed at t = 1 s ("exp() overflows;
/// check the declared length/time scales") without a key. The check now runs the first
/// control period and refuses it, naming T1 (which derives tau) at its position. With
/// `t1_s = 1e12` the overflow comes at t = 3 s: `run` names T1 and the time.
#[test]
fn a_predefined_time_that_overflows_phi_names_t1() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let m = refused_by_check_and_run(d, "t1.toml", "[controller.ptsmc]\nt1_s = 7.2e16\n");
    assert!(
        m.starts_with(
            "t1.toml:2:8: error: key `controller.ptsmc.t1_s`: the run would fail at t = 1 s: controller failed at t = 1 s: Phi argument"
        ),
        "{m}"
    );
    assert!(
        m.contains("derived from controller.ptsmc.t1_s = 7.2e16 s"),
        "{m}"
    );
    let m = accepted_then_fails(
        d,
        "t1late.toml",
        "[controller.ptsmc]\nt1_s = 1e12\n[simulation]\nduration_s = 600.0\n",
    );
    assert!(
        m.starts_with(
            "t1late.toml:2:8: error: key `controller.ptsmc.t1_s`: the run failed at t = 3 s: controller failed at t = 3 s"
        ),
        "{m}"
    );
}

/// Before: `mu_m3_s2 = 1.5` passed `check` and `run` failed with "eccentricity e = 1.0012
/// must lie in [0, 1)", without a time or a key. The approach within T1 + T2 needs more
/// than the escape speed: refused, naming mu. A separation kick beyond the escape margin
/// fails later, at the separation: `run` names the separation speed and the time (was:
/// no key).
#[test]
fn an_orbit_driven_open_names_mu_or_the_separation_speed() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let m = refused_by_check_and_run(d, "mu.toml", &hybrid("[orbit]\nmu_m3_s2 = 1.5\n"));
    let line = line_of(&hybrid("[orbit]\nmu_m3_s2 = 1.5\n"), "mu_m3_s2");
    assert!(
        m.starts_with(&format!(
            "mu.toml:{line}:12: error: key `orbit.mu_m3_s2`: the approach would open the chaser's orbit"
        )),
        "{m}"
    );
    assert!(m.contains("hyperbolic"), "{m}");
    let m = accepted_then_fails(
        d,
        "sep.toml",
        "[staging]\ninterval_s = 10.0\nv_sep_mps = 1e5\n",
    );
    assert!(
        m.starts_with(
            "sep.toml:3:13: error: key `staging.v_sep_mps`: the run failed at t = 10 s: eccentricity e ="
        ),
        "{m}"
    );
    assert!(
        m.contains("derived from staging.v_sep_mps = 100000 m/s"),
        "{m}"
    );
}

/// Before: with `plan = "truth"` these were refused as "key `allocation`: ... I_env (A)
/// must be finite, got -inf" (or NaN, inf), or as `environment.plasma` (the table) with
/// a 150-digit current: the wrong key. Now the plasma key the file gives, at its
/// position.
#[test]
fn plasma_values_beyond_f64_name_their_key() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let cases = [
        ("electron_temperature_ev", "1e300", 27),
        ("ion_temperature_ev", "1e300", 22),
        ("photoelectron_current_density_a_m2", "1e308", 38),
        ("electron_temperature_ev", "5e-324", 27),
        ("ion_mass_kg", "5e-324", 15),
    ];
    for (key, value, column) in cases {
        let body = hybrid(&format!(
            "[environment.plasma]\npreset = \"geo_moderate\"\nplan = \"truth\"\n{key} = {value}\n"
        ));
        let line = line_of(&body, key);
        let m = refused_by_check_and_run(d, "p.toml", &body);
        assert!(
            m.starts_with(&format!(
                "p.toml:{line}:{column}: error: key `environment.plasma.{key}`: "
            )),
            "{key} = {value}: {m}"
        );
        assert_readable(&m);
    }
}

/// Before: a free target of 1e-30 kg was refused as "key `orbit`: ... semi-latus rectum
/// p = -2155852793150257500000 m must be > 0", with no position. The Coulomb reaction on
/// it outweighs its gravity: the mass, at its position, "derived from".
#[test]
fn a_free_target_too_light_names_its_mass() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let body = hybrid("[target]\nreaction = \"free\"\nmass_kg = 1e-30\n");
    let line = line_of(&body, "mass_kg = 1e-30");
    let m = refused_by_check_and_run(d, "free.toml", &body);
    assert!(
        m.starts_with(&format!(
            "free.toml:{line}:11: error: key `target.mass_kg`: the run would fail at t = 0 s:"
        )),
        "{m}"
    );
    assert!(m.contains("derived from target.mass_kg = 1e-30 kg"), "{m}");
}

/// Before: a margin that makes the default length scale (the initial distance to the
/// docking point) infinite was refused as "key `controller.ptsmc.length_scale_m`: ... =
/// inf m must be > 0", a key not in the file, with no position. Now the margin, at its
/// position, "derived from".
#[test]
fn an_infinite_derived_length_scale_names_the_margin() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let m = refused_by_check_and_run(d, "margin.toml", "[geometry]\nmargin_m = 1e300\n");
    assert!(
        m.starts_with("margin.toml:2:12: error: key `geometry.margin_m`: the default controller.ptsmc.length_scale_m"),
        "{m}"
    );
    assert!(
        m.contains("derived from geometry.margin_m = 1e300 m"),
        "{m}"
    );
    assert_readable(&m);
}

/// The printed run summary gives the plasma's figures of `summary.json` (`Summary::plasma`) when a
/// plasma is set, and no plasma line otherwise. Each printed number is the summary's, at
/// the printed precision.
#[test]
fn the_printed_summary_gives_the_plasma() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let plasma = "[environment.plasma]\npreset = \"geo_moderate\"\nplan = \"truth\"\n";
    let body = hybrid(&format!("{plasma}[simulation]\nduration_s = 600.0\n"));
    std::fs::write(d.join("p.toml"), &body).unwrap();
    let o = cdock(&["run", "p.toml", "--out", "out"], d);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    // `plasma` is flattened into the summary object of summary.json.
    let p = &summary(&d.join("out"))["summary"];
    let f = |k: &str| p[k].as_f64().unwrap();
    let first = format!(
        "  plasma: potentials off the command by at most {:.3e} V; chaser gun peak {:.3} mA, {:.4e} J",
        f("max_potential_error_v"),
        f("peak_gun_current_a") * 1e3,
        f("gun_energy_j")
    );
    assert!(out.contains(&first), "{first}\nnot in\n{out}");
    let second = format!(
        "  plasma: target guns peak {:.3} mA (needed {:.3} mA), {:.4e} J, short in {} control step(s)",
        f("peak_target_gun_current_a") * 1e3,
        f("peak_target_gun_required_a") * 1e3,
        f("target_gun_energy_j"),
        p["target_gun_short_steps"].as_u64().unwrap()
    );
    assert!(out.contains(&second), "{second}\nnot in\n{out}");
    // The guns worked: a positive energy, printed (not a default zero).
    assert!(
        f("gun_energy_j") > 0.0 && f("target_gun_energy_j") > 0.0,
        "{p}"
    );
    std::fs::write(
        d.join("q.toml"),
        hybrid("[simulation]\nduration_s = 600.0\n"),
    )
    .unwrap();
    let o = cdock(&["run", "q.toml", "--out", "out2"], d);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(!text(&o.stdout).contains("plasma:"));
}
