//! `[environment.plasma]` in the scenario: every key checked against its range by the
//! `first_invalid` walk and named by its dotted path, the keys across each other at
//! build, the table built into the allocated actuation, `preset = "none"` building
//! exactly today's run.

use cdock_core::charging::PlasmaPreset;
use cdock_core::scenario::*;
use cdock_core::sim::Actuation;

/// The error of loading `text`: its kind, key path and line.
fn err_of(text: &str) -> (ErrorKind, String, Option<usize>) {
    let e = Loaded::from_text(text, "t.toml", "t").unwrap_err();
    (e.kind, e.path.clone(), e.location.as_ref().map(|l| l.line))
}

const ALLOCATED: &str = "[actuator]\nlimit = \"allocated\"\n";

#[test]
fn bad_plasma_keys_are_named_by_their_path() {
    let cases = [
        (
            "[environment.plasma]\npreset = \"geo_worst_case\"\nelectron_density_m3 = -1.0\n",
            ErrorKind::OutOfRange,
            "environment.plasma.electron_density_m3",
        ),
        (
            "[environment.plasma]\npreset = \"geo_moderate\"\nion_temperature_ev = nan\n",
            ErrorKind::OutOfRange,
            "environment.plasma.ion_temperature_ev",
        ),
        (
            "[environment.plasma]\npreset = \"geo_moderate\"\n[environment.plasma.target]\narea_m2 = -2.0\n",
            ErrorKind::OutOfRange,
            "environment.plasma.target.area_m2",
        ),
        (
            "[environment.plasma]\npreset = \"geo_moderate\"\n[environment.plasma.chaser]\narea_m2 = 2.0\nsunlit_area_m2 = 3.0\n",
            ErrorKind::OutOfRange,
            "environment.plasma.chaser.sunlit_area_m2",
        ),
        // The default sunlit area pi R^2 = 3.14 m^2 above a given total area.
        (
            "[environment.plasma]\npreset = \"geo_moderate\"\n[environment.plasma.chaser]\narea_m2 = 2.0\n",
            ErrorKind::OutOfRange,
            "environment.plasma.chaser.sunlit_area_m2",
        ),
        (
            "[environment.plasma]\npreset = \"geo_moderate\"\nsun_direction_eci = [0.0, 2.0, 0.0]\n",
            ErrorKind::OutOfRange,
            "environment.plasma.sun_direction_eci",
        ),
        (
            "[environment.plasma]\nelectron_temperature_ev = 10.0\n",
            ErrorKind::Conflict,
            "environment.plasma.electron_temperature_ev",
        ),
        (
            "[environment.plasma]\npreset = \"geo_worst\"\n",
            ErrorKind::WrongType,
            "environment.plasma.preset",
        ),
        (
            "[environment.plasma]\npreset = \"geo_moderate\"\nelectron_density = 1.0\n",
            ErrorKind::UnknownKey,
            "environment.plasma.electron_density",
        ),
    ];
    for (table, kind, path) in cases {
        // Checked with or without allocated actuation.
        for text in [table.to_owned(), format!("{ALLOCATED}{table}")] {
            let (k, p, line) = err_of(&text);
            assert_eq!((k, p.as_str()), (kind, path), "{text}");
            assert!(line.is_some(), "{text}: no location");
        }
    }
}

#[test]
fn a_plasma_table_builds_into_the_allocated_actuation() {
    let text = format!(
        "{ALLOCATED}[environment.plasma]\npreset = \"geo_worst_case\"\nion_density_m3 = 3e5\n[environment.plasma.target]\ncapacitance_f = 2e-10\n"
    );
    let built = Scenario::from_toml_str(&text).unwrap().build().unwrap();
    let Actuation::Allocated(a) = built.config.actuation else {
        panic!("not allocated")
    };
    let p = a.plasma.expect("a plasma");
    assert_eq!(p.environment.plasma().electron_temperature_ev(), 12e3);
    assert_eq!(p.environment.plasma().ion_density_m3(), 3e5);
    assert_eq!(p.target.capacitance_f, Some(2e-10));
    assert_eq!((p.radius_chaser_m, p.radius_target_m), (1.0, 1.0));
    assert!(
        built
            .warnings
            .iter()
            .all(|w| !w.to_string().contains("environment.plasma"))
    );

    // A file with the plasma and no other key: the defaults are allocated actuation, so
    // the plasma is used, without a warning.
    let text = "[environment.plasma]\npreset = \"geo_moderate\"\n";
    let built = Scenario::from_toml_str(text).unwrap().build().unwrap();
    let Actuation::Allocated(a) = &built.config.actuation else {
        panic!("the default actuation is allocated")
    };
    assert!(a.plasma.is_some());
    assert!(built.warnings.is_empty(), "{:?}", built.warnings);

    // Without allocated actuation it is checked, and the run says it is not used.
    let text =
        "[environment.plasma]\npreset = \"geo_moderate\"\n[actuator]\nlimit = \"thrusters\"\n";
    let built = Scenario::from_toml_str(text).unwrap().build().unwrap();
    assert!(
        built
            .warnings
            .iter()
            .any(|w| w.to_string().contains("[environment.plasma]")
                && w.to_string().contains("not used")),
        "{:?}",
        built.warnings
    );
}

#[test]
fn preset_none_builds_exactly_todays_run() {
    let today = Scenario::from_toml_str(BUILTIN_TOML).unwrap();
    assert_eq!(today.environment.plasma.preset, PlasmaPreset::None);
    let with_none = Scenario::from_toml_str(&format!(
        "{BUILTIN_TOML}\n[environment.plasma]\npreset = \"none\"\n[environment.plasma.chaser]\narea_m2 = 20.0\n"
    ))
    .unwrap();
    let (a, b) = (today.build().unwrap(), with_none.build().unwrap());
    assert_eq!(a.config, b.config);
    assert_eq!(a.warnings, b.warnings);
    let Actuation::Allocated(alloc) = a.config.actuation else {
        panic!("the built-in run is allocated")
    };
    assert_eq!(alloc.plasma, None);
}

/// The hybrid run (`limit = "allocated"` alone is the built-in scenario) for 120 s, in
/// the Earth's shadow with a Sun along -x (the GEO target starts at +x), plus `extra`.
fn eclipse_run(extra: &str) -> cdock_core::sim::SimResult {
    let text = format!("{ALLOCATED}\n[simulation]\nduration_s = 120.0\nrecord_every = 1\n{extra}");
    Loaded::from_text(&text, "t.toml", "t")
        .unwrap()
        .run()
        .unwrap()
}

const WORST_ECLIPSE: &str =
    "[environment.plasma]\npreset = \"geo_worst_case\"\nsun_direction_eci = [-1.0, 0.0, 0.0]\n";

#[test]
fn a_plan_that_ignores_the_plasma_shows_the_potential_error() {
    let r = eclipse_run(WORST_ECLIPSE);
    let summary = r.summary.plasma.expect("a plasma run reports it");
    let error = summary.max_potential_error_v;
    // I_env = 0: the emitters balance only each other, the chaser floats near -47 kV; the
    // target's guns (the default: bipolar, 3 mA) hold the commanded V_t.
    assert!(error > 20e3, "largest potential error {error} V");
    assert_eq!(summary.target_gun_short_steps, 0);
    for rec in &r.records {
        let p = rec.plasma.expect("every record of a plasma run");
        let (s, a) = (p.settled, rec.actuator.expect("allocated"));
        assert!(s.chaser_v < -40e3, "{p:?}");
        assert!((s.target_v - a.target_potential_v).abs() <= 1e-9, "{p:?}");
        let e = (s.chaser_v - a.chaser_potential_v)
            .abs()
            .max((s.target_v - a.target_potential_v).abs());
        assert!(e <= error);
        // At the roots the environment returns what the devices drive: the chaser's
        // net emitted current (its charge residual with I_env = 0); on the target what
        // its guns drive in, which is what holding V_t requires.
        assert!((s.chaser_environment_a - a.charge_residual_a).abs() < 1e-12);
        let expected = worst_case_eclipse_current_a(a.target_potential_v);
        assert!((p.target_gun.required_a + expected).abs() <= 1e-12 * expected.abs());
        assert_eq!(p.target_gun.into_craft_a, p.target_gun.required_a);
        assert!((s.target_environment_a + p.target_gun.into_craft_a).abs() <= 1e-15);
    }
    let names: Vec<&str> = cdock_core::sim::columns_for(&r.records)
        .iter()
        .map(|c| c.column.key)
        .collect();
    assert!(
        names.ends_with(&[
            "actual_potentials_v",
            "environment_currents_a",
            "target_gun_currents_a",
            "gun_powers_w"
        ]),
        "{names:?}"
    );
}

#[test]
fn a_target_whose_gun_falls_short_floats_and_the_run_says_so() {
    // Without a gun the target floats at its own root (near -47 kV in the worst-case
    // eclipse); with guns limited below what holding V_t needs, the electron gun runs at
    // its limit and it floats between; an ion gun alone cannot raise it at all.
    for (gun, floats_below_v) in [
        ("kind = \"none\"", -40e3),
        ("current_max_a = 1e-6", -20e3),
        ("kind = \"ion\"", -40e3),
    ] {
        let r = eclipse_run(&format!("[target.gun]\n{gun}\n{WORST_ECLIPSE}"));
        let summary = r.summary.plasma.unwrap();
        assert_eq!(
            summary.target_gun_short_steps, r.summary.control_steps,
            "{gun}"
        );
        assert!(summary.max_potential_error_v > 1e3, "{gun}: {summary:?}");
        for rec in &r.records {
            let p = rec.plasma.unwrap();
            assert!(p.target_gun.short, "{gun}: {p:?}");
            assert!(p.settled.target_v < floats_below_v, "{gun}: {p:?}");
            // The target floats at the root of its environment current plus what the
            // gun gives (its limit, or nothing).
            let i = worst_case_eclipse_current_a(p.settled.target_v) + p.target_gun.into_craft_a;
            let slope = (worst_case_eclipse_current_a(p.settled.target_v + 1e-3)
                - worst_case_eclipse_current_a(p.settled.target_v - 1e-3))
                / 2e-3;
            assert!((i / slope).abs() <= 1e-8, "{gun}: residual {i} A");
        }
        // The gun runs at its limit, or emits nothing.
        let limit = if gun.starts_with("current") {
            1e-6
        } else {
            0.0
        };
        for rec in &r.records {
            assert_eq!(rec.plasma.unwrap().target_gun.emitted_a, limit, "{gun}");
        }
    }
}

#[test]
fn the_gun_energies_are_the_beam_powers_over_time() {
    let r = eclipse_run(&format!("{WORST_ECLIPSE}plan = \"truth\"\n"));
    let s = r.summary.plasma.unwrap();
    // record_every = 1: every control step is recorded, each held for 1 s until the
    // end at 120 s (the last record is the end state, held for no time).
    let held = &r.records[..r.records.len() - 1];
    assert_eq!(held.len(), 120);
    let (mut gun, mut target) = (0.0, 0.0);
    for rec in held {
        let (p, a) = (rec.plasma.unwrap(), rec.actuator.unwrap());
        // The default guns: 30 keV beams.
        assert!((p.gun_power_w - a.gun_current_a * 30e3).abs() <= 1e-12 * p.gun_power_w);
        assert!((p.target_gun.power_w - p.target_gun.emitted_a * 30e3).abs() <= 1e-15);
        gun += p.gun_power_w;
        target += p.target_gun.power_w;
    }
    assert!(gun > 0.0 && target > 0.0, "{s:?}");
    assert!(
        (s.gun_energy_j - gun).abs() <= 1e-12 * gun,
        "{} vs {gun}",
        s.gun_energy_j
    );
    assert!((s.target_gun_energy_j - target).abs() <= 1e-12 * target);
    let peak = held
        .iter()
        .map(|rec| rec.actuator.unwrap().gun_current_a)
        .fold(0.0, f64::max);
    assert_eq!(s.peak_gun_current_a, peak);
}

#[test]
fn a_plan_that_knows_the_plasma_holds_the_chaser_potential() {
    // With V_c held at 0 (no Coulomb force), the truth current at the commanded
    // potential is a constant: the plan's I_env = the OML eclipse current of the 1 m
    // sphere at 0 V, -I_e0 + I_i0, written here from the equations.
    let i_env = worst_case_eclipse_current_a(0.0);
    let plan = format!(
        "[allocation]\nchaser_voltage_max_v = 0.0\nenvironment_current_a = {i_env:e}\n{WORST_ECLIPSE}"
    );
    let r = eclipse_run(&plan);
    let mut worst = 0.0_f64;
    for rec in &r.records {
        let (p, a) = (rec.plasma.unwrap().settled, rec.actuator.unwrap());
        assert_eq!(a.chaser_potential_v, 0.0);
        worst = worst.max((p.chaser_v - a.chaser_potential_v).abs());
    }
    println!(
        "plan = truth: largest chaser potential error {worst:e} V over {} records",
        r.records.len()
    );
    assert!(worst <= 1e-9, "{worst:e} V");
    // The target's gun holds V_t too: both craft are where they were commanded.
    let s = r.summary.plasma.unwrap();
    assert!(s.max_potential_error_v <= 1e-9, "{s:?}");
    assert_eq!(s.target_gun_short_steps, 0);
}

#[test]
fn runs_without_a_plasma_have_no_plasma_columns_or_summary() {
    let r = eclipse_run("");
    assert_eq!(r.summary.plasma, None);
    assert!(r.records.iter().all(|rec| rec.plasma.is_none()));
    let names: Vec<&str> = cdock_core::sim::columns_for(&r.records)
        .iter()
        .map(|c| c.column.key)
        .collect();
    assert!(!names.contains(&"actual_potentials_v"));
    let json = serde_json::to_string(&r.summary).unwrap();
    for key in ["potential_error", "gun_energy", "target_gun"] {
        assert!(!json.contains(key), "{json}");
    }
}

/// The OML eclipse current (A) on a 1 m sphere at `phi` (V) in the worst-case GEO
/// Maxwellian, written here from the equations: electrons attracted (linear) above 0 V,
/// repelled (exponential) below; ions the mirror image.
fn worst_case_eclipse_current_a(phi: f64) -> f64 {
    let (q, m_e, m_p) = (1.602_176_634e-19, 9.109_383_701_5e-31, 1.672_621_923_69e-27);
    let area = 4.0 * std::f64::consts::PI;
    let flux = |n: f64, t: f64, m: f64| {
        0.25 * area * q * n * (8.0 * q * t / (std::f64::consts::PI * m)).sqrt()
    };
    let (t_e, t_i) = (12e3, 29.5e3);
    let (i_e0, i_i0) = (flux(1.12e6, t_e, m_e), flux(2.36e5, t_i, m_p));
    if phi > 0.0 {
        -i_e0 * (1.0 + phi / t_e) + i_i0 * (-phi / t_i).exp()
    } else {
        -i_e0 * (phi / t_e).exp() + i_i0 * (1.0 - phi / t_i)
    }
}

#[test]
fn a_truth_plan_holds_the_varying_chaser_potential_to_the_root_tolerance() {
    // The allocator puts V_c at different places with different environment currents:
    // at the gun's +20 kV limit (the demo), at the -1499 V open limit without a gun, at
    // 5 kV, and with a 60 kV limit (beyond the -47 kV floating potential, where I_env
    // changes sign across the allowed V_c, the fixed point oscillates and the grid
    // fallback decides).
    let (mut worst, mut commanded) = (0.0_f64, Vec::new());
    for allocation in [
        "",
        "[allocation.gun]\nkind = \"none\"\n",
        "[allocation]\nchaser_voltage_max_v = 5e3\n",
        "[allocation]\nchaser_voltage_max_v = 60e3\n",
    ] {
        let r = eclipse_run(&format!("{allocation}{WORST_ECLIPSE}plan = \"truth\"\n"));
        for rec in &r.records {
            let (p, a) = (rec.plasma.unwrap().settled, rec.actuator.unwrap());
            let v_c = a.chaser_potential_v;
            if !commanded.contains(&v_c) {
                commanded.push(v_c);
            }
            worst = worst.max((p.chaser_v - v_c).abs());
            // The plan balanced the environment current at the commanded potential.
            assert!(a.charge_residual_a.abs() < 1e-15, "{allocation}: {a:?}");
            let expected = worst_case_eclipse_current_a(v_c);
            assert!(
                (p.chaser_environment_a - expected).abs() <= 1e-9 * expected.abs(),
                "{allocation}: I_env({v_c} V) = {} A, expected {expected} A",
                p.chaser_environment_a
            );
        }
    }
    commanded.sort_by(f64::total_cmp);
    println!(
        "plan = truth, worst-case eclipse: commanded V_c {commanded:?} V, largest chaser potential error {worst:e} V"
    );
    assert!(commanded.len() >= 4, "{commanded:?}");
    assert!(worst <= 1e-9, "{worst:e} V");

    // The same run planned with I_env = 0 floats far from its command.
    let ignored = eclipse_run(WORST_ECLIPSE);
    let chaser_error = ignored
        .records
        .iter()
        .map(|rec| {
            (rec.plasma.unwrap().settled.chaser_v - rec.actuator.unwrap().chaser_potential_v).abs()
        })
        .fold(0.0, f64::max);
    println!("plan = constant (I_env = 0): largest chaser potential error {chaser_error:.1} V");
    assert!(chaser_error > 20e3, "{chaser_error} V");
}

#[test]
fn a_truth_plan_needs_a_plasma_and_no_constant_current() {
    let (k, p, _) = err_of("[environment.plasma]\nplan = \"truth\"\n");
    assert_eq!(
        (k, p.as_str()),
        (ErrorKind::Conflict, "environment.plasma.plan")
    );
    let (k, p, line) = err_of(&format!(
        "{ALLOCATED}[allocation]\nenvironment_current_a = 1e-6\n[environment.plasma]\npreset = \"geo_moderate\"\nplan = \"truth\"\n"
    ));
    assert_eq!(
        (k, p.as_str(), line),
        (
            ErrorKind::Conflict,
            "allocation.environment_current_a",
            Some(4)
        )
    );
    let (k, p, _) = err_of("[environment.plasma]\npreset = \"geo_moderate\"\nplan = \"exact\"\n");
    assert_eq!(
        (k, p.as_str()),
        (ErrorKind::WrongType, "environment.plasma.plan")
    );
}

#[test]
fn a_plasma_that_cannot_return_the_commanded_current_is_refused_at_the_start() {
    // The constant plan's I_env = 1 mA is more than the worst-case eclipse plasma returns
    // to a 1 m sphere anywhere in +-400 kV: no root, refused by the check, naming the key
    // (the plasma alone, with I_env = 0, would let the chaser float).
    let (k, p, line) = err_of(&format!(
        "{ALLOCATED}[allocation]\nenvironment_current_a = 1e-3\n{WORST_ECLIPSE}"
    ));
    assert_eq!(
        (k, p.as_str(), line),
        (
            ErrorKind::OutOfRange,
            "allocation.environment_current_a",
            Some(4)
        )
    );
    let e = Loaded::from_text(
        &format!("{ALLOCATED}[allocation]\nenvironment_current_a = 1e-3\n{WORST_ECLIPSE}"),
        "t.toml",
        "t",
    )
    .unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("no floating potential in the bracket whatever the run commands")
            && text.contains("I_env = 0.001 A"),
        "{text}"
    );
    assert!(!text.contains("widen"), "{text}");
    assert!(!text.contains("NaN"), "{text}");
}
