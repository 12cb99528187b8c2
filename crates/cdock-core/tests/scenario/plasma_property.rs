//! Issue 24: a property test over the plasma keys. The hybrid docking with random
//! `[environment.plasma]` tables (every preset, both plans, every illumination, every
//! target gun kind, each numeric key left out or given as zero, or as the preset's value
//! times a log-uniform factor of 1e-3 to 1e3, of 1e-30 to 1e30, the smallest subnormal or
//! 1e308, the craft areas likewise with their sunlit and ram parts): every combination is refused naming a key at its line and
//! column, or runs 600 s of simulated time, or fails naming a key at its line and column
//! and the time. Before, `check` accepted some (no electrons, a dense plasma with the
//! truth plan) that failed with no key, and blamed `allocation` or the table for others.
//! Fixed seed, no persistence, bounded case count.

use cdock_core::scenario::{BUILTIN_TOML, ErrorKind, Loaded, ScenarioError, all_key_paths};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

fn config(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(24),
        failure_persistence: None,
        ..Config::default()
    }
}

/// A positive factor: log-uniform within 1e-3 to 1e3 mostly, else within 1e-30 to 1e30,
/// the smallest subnormal or 1e308 over the value it multiplies.
fn factor() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => (-3.0..3.0f64).prop_map(|e| 10f64.powf(e)),
        2 => (-30.0..30.0f64).prop_map(|e| 10f64.powf(e)),
        1 => Just(5e-324),
        1 => Just(1e308),
    ]
}

/// A value for a key whose preset value is about `typical`: absent (about half the
/// time), zero (where `zero_ok`), or `typical` times a [`factor`] (clamped to 1e308).
fn value(typical: f64, zero_ok: bool) -> impl Strategy<Value = Option<f64>> {
    prop_oneof![
        10 => Just(None),
        1 => Just(Some(if zero_ok { 0.0 } else { 5e-324 })),
        9 => factor().prop_map(move |f| Some((typical * f).min(1e308))),
    ]
}

/// A craft's areas: absent (its sphere's), or a total area of `4 pi R^2` times a
/// [`factor`] with sunlit and ram areas fractions of it (so that they stay within it).
fn areas() -> impl Strategy<Value = Option<(f64, f64, f64)>> {
    prop_oneof![
        1 => Just(None),
        1 => (factor(), 0.0..=1.0f64, 0.0..=1.0f64).prop_map(|(f, s, r)| {
            let a = (4.0 * core::f64::consts::PI * f).min(1e308);
            Some((a, a * s, a * r))
        }),
    ]
}

/// One random `[environment.plasma]` table with its craft tables and the target's guns.
fn plasma_table() -> impl Strategy<Value = String> {
    let choices = (
        prop::sample::select(vec!["geo_moderate", "geo_worst_case", "basilisk_default"]),
        prop::sample::select(vec!["constant", "truth"]),
        prop::sample::select(vec!["shadow", "sunlit", "eclipse"]),
        prop::sample::select(vec!["bipolar", "electron", "ion", "none"]),
    );
    let plasma = (
        value(1e6, true),
        value(2e3, false),
        value(1e6, true),
        value(2e3, false),
        value(1.67e-27, false),
        value(4e5, true),
        value(2e-5, true),
        value(2.0, false),
    );
    (choices, plasma, (areas(), areas())).prop_map(|((preset, plan, light, gun), p, a)| {
        let mut t = format!(
            "[environment.plasma]\npreset = \"{preset}\"\nplan = \"{plan}\"\nillumination = \"{light}\"\n"
        );
        let keys = [
            ("electron_density_m3", p.0),
            ("electron_temperature_ev", p.1),
            ("ion_density_m3", p.2),
            ("ion_temperature_ev", p.3),
            ("ion_mass_kg", p.4),
            ("ion_bulk_speed_m_s", p.5),
            ("photoelectron_current_density_a_m2", p.6),
            ("photoelectron_temperature_ev", p.7),
        ];
        for (k, v) in keys {
            if let Some(v) = v {
                t.push_str(&format!("{k} = {v:e}\n"));
            }
        }
        for (craft, areas) in [("chaser", a.0), ("target", a.1)] {
            if let Some((area, sunlit, ram)) = areas {
                t.push_str(&format!(
                    "[environment.plasma.{craft}]\narea_m2 = {area:e}\nsunlit_area_m2 = {sunlit:e}\nram_area_m2 = {ram:e}\n"
                ));
            }
        }
        t.push_str(&format!("[target.gun]\nkind = \"{gun}\"\n"));
        t
    })
}

/// The error names a key (not a table: `environment.plasma`, `allocation`), located in
/// `text`.
fn names_a_located_key(e: &ScenarioError, text: &str) -> Result<(), TestCaseError> {
    prop_assert!(
        all_key_paths().contains(&e.path),
        "not a key: `{}`: {e}\n{text}",
        e.path
    );
    prop_assert!(e.location.is_some(), "no position: {e}\n{text}");
    Ok(())
}

proptest! {
    #![proptest_config(config(96))]
    #[test]
    fn every_accepted_plasma_runs_600_s_or_fails_naming_a_key(table in plasma_table()) {
        let text = format!("{BUILTIN_TOML}\n[simulation]\nduration_s = 600.0\n{table}");
        match Loaded::from_text(&text, "p.toml", "p") {
            Err(e) => names_a_located_key(&e, &text)?,
            Ok(loaded) => match loaded.run() {
                Ok(r) => prop_assert!(
                    r.summary.end_time_s > 0.0,
                    "ended at {} s\n{text}",
                    r.summary.end_time_s
                ),
                Err(e) => {
                    names_a_located_key(&e, &text)?;
                    prop_assert_eq!(e.kind, ErrorKind::RunFailed);
                    prop_assert!(e.to_string().contains("the run failed at t = "), "{}", e);
                }
            },
        }
    }
}
