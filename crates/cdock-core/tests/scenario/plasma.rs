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
            .all(|w| !w.contains("environment.plasma"))
    );

    // Without allocated actuation it is checked, and the run says it is not used.
    let text = "[environment.plasma]\npreset = \"geo_moderate\"\n";
    let built = Scenario::from_toml_str(text).unwrap().build().unwrap();
    assert!(
        built
            .warnings
            .iter()
            .any(|w| w.contains("[environment.plasma]") && w.contains("not used")),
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
    let error = r
        .summary
        .max_potential_error_v
        .expect("a plasma run reports it");
    // I_env = 0: the emitters balance only each other, both craft float near -47 kV.
    assert!(error > 20e3, "largest potential error {error} V");
    for rec in &r.records {
        let p = rec.plasma.expect("every record of a plasma run");
        let a = rec.actuator.expect("allocated");
        assert!(p.chaser_v < -40e3 && p.target_v < -40e3, "{p:?}");
        let e = (p.chaser_v - a.chaser_potential_v)
            .abs()
            .max((p.target_v - a.target_potential_v).abs());
        assert!(e <= error);
        // At the roots the environment returns what the devices drive: the chaser's
        // net emitted current (its charge residual with I_env = 0), nothing on the target.
        assert!((p.chaser_environment_a - a.charge_residual_a).abs() < 1e-12);
        assert!(p.target_environment_a.abs() < 1e-12);
    }
    let names: Vec<&str> = cdock_core::sim::columns_for(&r.records)
        .iter()
        .map(|c| c.column.key)
        .collect();
    assert!(
        names.ends_with(&["actual_potentials_v", "environment_currents_a"]),
        "{names:?}"
    );
}

#[test]
fn a_plan_that_knows_the_plasma_holds_the_chaser_potential() {
    // With V_c held at 0 (no Coulomb force), the truth current at the commanded
    // potential is a constant: the plan's I_env = the OML eclipse current of the 1 m
    // sphere at 0 V, -I_e0 + I_i0, written here from the equations.
    let (q, m_e, m_p) = (1.602_176_634e-19, 9.109_383_701_5e-31, 1.672_621_923_69e-27);
    let area = 4.0 * std::f64::consts::PI;
    let flux = |n: f64, t: f64, m: f64| {
        0.25 * area * q * n * (8.0 * q * t / (std::f64::consts::PI * m)).sqrt()
    };
    let i_env = -flux(1.12e6, 12e3, m_e) + flux(2.36e5, 29.5e3, m_p);
    let plan = format!(
        "[allocation]\nchaser_voltage_max_v = 0.0\nenvironment_current_a = {i_env:e}\n{WORST_ECLIPSE}"
    );
    let r = eclipse_run(&plan);
    let mut worst = 0.0_f64;
    for rec in &r.records {
        let (p, a) = (rec.plasma.unwrap(), rec.actuator.unwrap());
        assert_eq!(a.chaser_potential_v, 0.0);
        worst = worst.max((p.chaser_v - a.chaser_potential_v).abs());
    }
    println!(
        "plan = truth: largest chaser potential error {worst:e} V over {} records",
        r.records.len()
    );
    assert!(worst <= 1e-9, "{worst:e} V");
    // The target has no plan of its plasma yet (its gun drives nothing): it floats.
    assert!(r.summary.max_potential_error_v.unwrap() > 40e3);
}

#[test]
fn runs_without_a_plasma_have_no_plasma_columns_or_summary() {
    let r = eclipse_run("");
    assert_eq!(r.summary.max_potential_error_v, None);
    assert!(r.records.iter().all(|rec| rec.plasma.is_none()));
    let names: Vec<&str> = cdock_core::sim::columns_for(&r.records)
        .iter()
        .map(|c| c.column.key)
        .collect();
    assert!(!names.contains(&"actual_potentials_v"));
    let json = serde_json::to_string(&r.summary).unwrap();
    assert!(!json.contains("potential_error"), "{json}");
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
            let (p, a) = (rec.plasma.unwrap(), rec.actuator.unwrap());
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
        .map(|rec| (rec.plasma.unwrap().chaser_v - rec.actuator.unwrap().chaser_potential_v).abs())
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
