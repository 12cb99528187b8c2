//! `[environment.plasma]`: the presets' numbers, the overrides, each craft's surface and
//! capacitance from its sphere, eclipse, the floating potentials of an isolated sphere in
//! eclipse against an independent bisection of the OML current balance, and bad keys
//! refused naming the key.

use cdock_core::charging::{
    CraftPlace, CraftPlasmaSettings, Illumination, PlasmaPair, PlasmaParameters, PlasmaPreset,
    PlasmaSettings,
};

use super::common::*;

/// CODATA 2018, written here independently of the crate's constants.
const Q_C: f64 = 1.602_176_634e-19;
const M_E_KG: f64 = 9.109_383_701_5e-31;
const M_P_KG: f64 = 1.672_621_923_69e-27;
const K_C: f64 = 8.987_551_792_3e9;

fn settings(preset: PlasmaPreset) -> PlasmaSettings {
    PlasmaSettings {
        preset,
        ..PlasmaSettings::default()
    }
}

fn bad_name(e: ChargingError) -> &'static str {
    match e {
        ChargingError::BadParameter { name, .. } => name,
        other => panic!("expected BadParameter, got {other:?}"),
    }
}

/// The eclipse current balance of a sphere of radius `r` in a Maxwellian plasma with
/// thermal ions (no photoemission), written from the OML equations; its root by 200
/// bisections of `[lo, hi]`.
fn bisect_eclipse_sphere(p: &PlasmaParameters, r: f64, lo: f64, hi: f64) -> f64 {
    let area = 4.0 * std::f64::consts::PI * r * r;
    let flux = |n: f64, t: f64, m: f64| {
        0.25 * area * Q_C * n * (8.0 * Q_C * t / (std::f64::consts::PI * m)).sqrt()
    };
    let (ie0, ii0) = (
        flux(p.electron_density_m3, p.electron_temperature_ev, M_E_KG),
        flux(p.ion_density_m3, p.ion_temperature_ev, p.ion_mass_kg),
    );
    let (te, ti) = (p.electron_temperature_ev, p.ion_temperature_ev);
    // Negative potentials only: electrons repelled, ions attracted.
    let current = |phi: f64| -ie0 * (phi / te).exp() + ii0 * (1.0 - phi / ti);
    let (mut a, mut b) = (lo, hi);
    assert!(current(a) > 0.0 && current(b) < 0.0, "bracket [{a}, {b}]");
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if current(m) > 0.0 { a = m } else { b = m }
    }
    0.5 * (a + b)
}

#[test]
fn presets_give_the_documented_numbers() {
    let none = settings(PlasmaPreset::None);
    assert_eq!(none.parameters().unwrap(), None);
    assert_eq!(none.resolve().unwrap(), None);
    assert_eq!(PlasmaSettings::default().preset, PlasmaPreset::None);

    let worst = PlasmaPreset::GeoWorstCase.parameters().unwrap();
    assert_eq!(
        (
            worst.electron_density_m3,
            worst.electron_temperature_ev,
            worst.ion_density_m3,
            worst.ion_temperature_ev,
            worst.ion_mass_kg,
            worst.ion_bulk_speed_m_s
        ),
        (1.12e6, 12e3, 2.36e5, 29.5e3, M_P_KG, 0.0)
    );
    let moderate = PlasmaPreset::GeoModerate.parameters().unwrap();
    assert_eq!(
        (
            moderate.electron_density_m3,
            moderate.electron_temperature_ev,
            moderate.ion_density_m3,
            moderate.ion_temperature_ev
        ),
        (1e6, 2e3, 1e6, 2e3)
    );
    for p in [worst, moderate] {
        assert_eq!(
            (
                p.photoelectron_current_density_a_m2,
                p.photoelectron_temperature_ev
            ),
            (2e-5, 2.0)
        );
    }
    // The dynamics module's defaults (refs README, table of setters).
    let b = PlasmaPreset::BasiliskDefault.parameters().unwrap();
    assert_eq!(
        (
            b.electron_density_m3,
            b.electron_temperature_ev,
            b.ion_density_m3,
            b.ion_temperature_ev,
            b.ion_mass_kg,
            b.ion_bulk_speed_m_s,
            b.photoelectron_current_density_a_m2,
            b.photoelectron_temperature_ev
        ),
        (9.5e5, 2.0, 9.5e5, 2.0, 1.672_621_9e-27, 4e5, 1e-6, 2.0)
    );

    // The resolved environment carries them, and an override replaces one value only.
    let env = settings(PlasmaPreset::GeoWorstCase)
        .resolve()
        .unwrap()
        .unwrap();
    assert_eq!(env.plasma().electron_temperature_ev(), 12e3);
    assert_eq!(env.plasma().ion_mass_kg(), M_P_KG);
    assert_eq!(env.photoemission().current_density_a_m2(), 2e-5);
    let over = PlasmaSettings {
        electron_density_m3: Some(3e6),
        ion_bulk_speed_m_s: Some(1e3),
        ..settings(PlasmaPreset::GeoWorstCase)
    };
    let p = over.parameters().unwrap().unwrap();
    assert_eq!(
        PlasmaParameters {
            electron_density_m3: 3e6,
            ion_bulk_speed_m_s: 1e3,
            ..worst
        },
        p
    );
    let env = over.resolve().unwrap().unwrap();
    assert_eq!(env.plasma().electron_density_m3(), 3e6);
    assert_eq!(env.ion_bulk_speed_m_s(), 1e3);
}

#[test]
fn craft_surface_and_capacitance_default_to_the_sphere() {
    let c = CraftPlasmaSettings::default();
    let s = c.surface(2.0).unwrap();
    let disc = std::f64::consts::PI * 4.0;
    assert_rel("A", s.area_m2(), 4.0 * disc, 1e-15);
    assert_rel("A_sun", s.sunlit_area_m2(), disc, 1e-15);
    assert_rel("A_ram", s.ram_area_m2(), disc, 1e-15);
    assert_rel("C", c.capacitance_f(2.0).unwrap(), 2.0 / K_C, 1e-15);
    let given = CraftPlasmaSettings {
        area_m2: Some(30.0),
        sunlit_area_m2: Some(5.0),
        ram_area_m2: Some(4.0),
        capacitance_f: Some(3e-10),
    };
    let s = given.surface(2.0).unwrap();
    assert_eq!(
        (s.area_m2(), s.sunlit_area_m2(), s.ram_area_m2()),
        (30.0, 5.0, 4.0)
    );
    assert_eq!(given.capacitance_f(2.0).unwrap(), 3e-10);

    // The ion flow past the craft is | |v| - v_bulk |: ram-limited for Basilisk's
    // 4e5 m/s bulk flow, thermal for GEO at rest.
    let env = settings(PlasmaPreset::BasiliskDefault)
        .resolve()
        .unwrap()
        .unwrap();
    assert!(env.craft(&c, 2.0, 3074.666, 1.0).unwrap().ion_ram_limited());
    let env = settings(PlasmaPreset::GeoModerate)
        .resolve()
        .unwrap()
        .unwrap();
    assert!(!env.craft(&c, 2.0, 3074.666, 1.0).unwrap().ion_ram_limited());
}

#[test]
fn eclipse_switches_the_sunlit_area() {
    let env = settings(PlasmaPreset::GeoModerate)
        .resolve()
        .unwrap()
        .unwrap();
    let c = CraftPlasmaSettings::default();
    // Sun along +x: behind the Earth on -x is the shadow, +y is lit.
    let shadow = Vector3::new(-42_164e3, 0.0, 0.0);
    let lit = Vector3::new(0.0, 42_164e3, 0.0);
    assert_eq!(env.sunlit_fraction(&shadow).unwrap(), 0.0);
    assert_eq!(env.sunlit_fraction(&lit).unwrap(), 1.0);
    let f = env.sunlit_fraction(&shadow).unwrap();
    let craft = env.craft(&c, 1.0, 3074.0, f).unwrap();
    assert_eq!(craft.surface().sunlit_area_m2(), 0.0);
    assert_eq!(craft.currents(-10.0).unwrap().photoelectron_a, 0.0);
    // Always eclipse: dark where the shadow model would light it.
    let dark = PlasmaSettings {
        illumination: Illumination::Eclipse,
        ..settings(PlasmaPreset::GeoModerate)
    }
    .resolve()
    .unwrap()
    .unwrap();
    assert_eq!(dark.sunlit_fraction(&lit).unwrap(), 0.0);
    // Always sunlit: lit where the shadow model would darken it.
    let no_shadow = PlasmaSettings {
        illumination: Illumination::Sunlit,
        ..settings(PlasmaPreset::GeoModerate)
    }
    .resolve()
    .unwrap()
    .unwrap();
    assert_eq!(no_shadow.sunlit_fraction(&shadow).unwrap(), 1.0);
    let craft = no_shadow.craft(&c, 1.0, 3074.0, 1.0).unwrap();
    assert_rel(
        "I_ph",
        craft.currents(-10.0).unwrap().photoelectron_a,
        2e-5 * std::f64::consts::PI,
        1e-15,
    );
}

#[test]
fn isolated_sphere_in_eclipse_floats_at_the_independent_root() {
    let c = CraftPlasmaSettings::default();
    for (preset, near_v, within_v) in [
        (PlasmaPreset::GeoWorstCase, -47e3, 1e3),
        (PlasmaPreset::GeoModerate, -5.0e3, 0.1e3),
    ] {
        let env = settings(preset).resolve().unwrap().unwrap();
        let p = preset.parameters().unwrap();
        for radius in [1.0, 2.0] {
            let craft = env.craft(&c, radius, 3074.666, 0.0).unwrap();
            let phi = floating_potential_v(&craft, &RootSettings::default()).unwrap();
            let want = bisect_eclipse_sphere(&p, radius, -4e5, 0.0);
            assert_abs("floating potential", phi, want, MAX_PHI_TOL_V);
            assert_abs("near the documented value", phi, near_v, within_v);
            println!("{preset:?} R = {radius} m: phi = {phi} V (bisection {want} V)");
        }
    }
}

#[test]
fn bad_keys_are_refused_naming_the_key() {
    let worst = settings(PlasmaPreset::GeoWorstCase);
    let cases: [(PlasmaSettings, &str); 9] = [
        (
            PlasmaSettings {
                electron_density_m3: Some(-1.0),
                ..worst
            },
            "electron_density_m3",
        ),
        (
            PlasmaSettings {
                ion_density_m3: Some(f64::NAN),
                ..worst
            },
            "ion_density_m3",
        ),
        (
            PlasmaSettings {
                electron_temperature_ev: Some(0.0),
                ..worst
            },
            "electron_temperature_ev",
        ),
        (
            PlasmaSettings {
                ion_temperature_ev: Some(-5.0),
                ..worst
            },
            "ion_temperature_ev",
        ),
        (
            PlasmaSettings {
                photoelectron_current_density_a_m2: Some(f64::INFINITY),
                ..worst
            },
            "photoelectron_current_density_a_m2",
        ),
        (
            PlasmaSettings {
                ion_mass_kg: Some(0.0),
                ..worst
            },
            "ion_mass_kg",
        ),
        (
            PlasmaSettings {
                sun_direction_eci: [2.0, 0.0, 0.0],
                ..worst
            },
            "sun_direction_eci",
        ),
        (
            PlasmaSettings {
                chaser: CraftPlasmaSettings {
                    area_m2: Some(-3.0),
                    ..CraftPlasmaSettings::default()
                },
                ..worst
            },
            "chaser.area_m2",
        ),
        (
            PlasmaSettings {
                target: CraftPlasmaSettings {
                    area_m2: Some(3.0),
                    sunlit_area_m2: Some(4.0),
                    ..CraftPlasmaSettings::default()
                },
                ..worst
            },
            "target.sunlit_area_m2",
        ),
    ];
    for (s, key) in cases {
        assert_eq!(bad_name(s.resolve().unwrap_err()), key, "{s:?}");
    }
    // An override without a plasma to override.
    let e = PlasmaSettings {
        ion_temperature_ev: Some(10.0),
        ..PlasmaSettings::default()
    }
    .resolve()
    .unwrap_err();
    assert_eq!(
        e,
        ChargingError::OverrideWithoutPreset {
            key: "ion_temperature_ev"
        }
    );
    assert!(e.to_string().contains("ion_temperature_ev"));
    // A default sunlit area pi R^2 above a given total area, found with the radius.
    let small = CraftPlasmaSettings {
        area_m2: Some(1.0),
        ..CraftPlasmaSettings::default()
    };
    assert_eq!(bad_name(small.surface(1.0).unwrap_err()), "sunlit_area_m2");
    assert_eq!(
        bad_name(
            CraftPlasmaSettings {
                capacitance_f: Some(f64::NAN),
                ..CraftPlasmaSettings::default()
            }
            .capacitance_f(1.0)
            .unwrap_err()
        ),
        "capacitance_f"
    );
    let env = worst.resolve().unwrap().unwrap();
    let c = CraftPlasmaSettings::default();
    assert_eq!(
        bad_name(env.craft(&c, 1.0, -1.0, 1.0).unwrap_err()),
        "craft speed"
    );
    assert!(env.craft(&c, 1.0, 3e3, 1.5).is_err());
    assert!(env.craft(&c, f64::NAN, 3e3, 1.0).is_err());
}

/// The OML eclipse current (no photoemission) of a sphere of radius `r` at any potential,
/// thermal ions, written from the equations.
fn eclipse_current(p: &PlasmaParameters, r: f64, phi: f64) -> f64 {
    let area = 4.0 * std::f64::consts::PI * r * r;
    let flux = |n: f64, t: f64, m: f64| {
        0.25 * area * Q_C * n * (8.0 * Q_C * t / (std::f64::consts::PI * m)).sqrt()
    };
    let ie0 = flux(p.electron_density_m3, p.electron_temperature_ev, M_E_KG);
    let ii0 = flux(p.ion_density_m3, p.ion_temperature_ev, p.ion_mass_kg);
    let (te, ti) = (p.electron_temperature_ev, p.ion_temperature_ev);
    if phi <= 0.0 {
        -ie0 * (phi / te).exp() + ii0 * (1.0 - phi / ti)
    } else {
        -ie0 * (1.0 + phi / te) + ii0 * (-phi / ti).exp()
    }
}

#[test]
fn settled_potentials_hold_the_plan_only_when_the_plan_knows_the_plasma() {
    let preset = PlasmaPreset::GeoWorstCase;
    let p = preset.parameters().unwrap();
    let env = settings(preset).resolve().unwrap().unwrap();
    let (r_c, r_t) = (1.0, 1.5);
    let root = RootSettings::default();
    let pair = PlasmaPair::try_new(
        env,
        CraftPlasmaSettings::default(),
        CraftPlasmaSettings::default(),
        r_c,
        r_t,
        root,
    )
    .unwrap();
    // Both in the Earth's shadow (Sun along +x), at GEO speed.
    let chaser = CraftPlace {
        r_eci_m: Vector3::new(-42_164e3, 30.0, 0.0),
        speed_m_s: 3074.66,
    };
    let target = CraftPlace {
        r_eci_m: Vector3::new(-42_164e3, 0.0, 0.0),
        speed_m_s: 3074.66,
    };
    for (cmd_c, cmd_t) in [(20e3, -20e3), (-15e3, 5e3), (0.0, 0.0)] {
        // Plan = truth: the devices drive exactly what the plasma returns at the
        // commanded potentials.
        let plan = pair
            .settle(
                &chaser,
                &target,
                -eclipse_current(&p, r_c, cmd_c),
                -eclipse_current(&p, r_t, cmd_t),
            )
            .unwrap();
        assert_abs("chaser holds", plan.chaser_v, cmd_c, root.tol_v);
        assert_abs("target holds", plan.target_v, cmd_t, root.tol_v);
        assert_rel(
            "chaser environment current",
            plan.chaser_environment_a,
            eclipse_current(&p, r_c, cmd_c),
            1e-9,
        );
        // A plan that ignores the plasma (I_env = 0, balanced devices): both float at
        // the plasma's own potential, far from the commanded ones.
        let ignore = pair.settle(&chaser, &target, 0.0, 0.0).unwrap();
        let float_c = bisect_eclipse_sphere(&p, r_c, -4e5, 0.0);
        let float_t = bisect_eclipse_sphere(&p, r_t, -4e5, 0.0);
        assert_abs("chaser floats", ignore.chaser_v, float_c, MAX_PHI_TOL_V);
        assert_abs("target floats", ignore.target_v, float_t, MAX_PHI_TOL_V);
        assert!((ignore.chaser_v - cmd_c).abs() > 25e3);
        assert!(ignore.chaser_environment_a.abs() < 1e-15);
    }
    // In sunlight the photoelectrons lift the floating potential to a few volts.
    let lit = CraftPlace {
        r_eci_m: Vector3::new(0.0, 42_164e3, 0.0),
        speed_m_s: 3074.66,
    };
    let sunlit = pair.settle(&lit, &lit, 0.0, 0.0).unwrap();
    assert!(
        sunlit.chaser_v > 0.0 && sunlit.chaser_v < 50.0,
        "{sunlit:?}"
    );
    // A device current beyond what the plasma can return in the bracket: a clear error.
    assert!(matches!(
        pair.settle(&chaser, &target, 1.0, 0.0),
        Err(ChargingError::NoSignChange { .. })
    ));
    assert!(pair.settle(&chaser, &target, f64::NAN, 0.0).is_err());
}
