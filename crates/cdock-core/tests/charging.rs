//! Spacecraft charging (issue 13): the currents and floating potentials against the
//! Basilisk 2.12.1 reference values in `tests/data/charging/` (README there), the
//! compatibility options, the time constant against finite differences, the floating
//! potential against an independent bisection, the sunlit fraction, and every bad input.

use std::collections::HashMap;

use cdock_core::charging::{
    BASILISK_EQUILIBRIUM_ELEMENTARY_CHARGE_C, BASILISK_PROTON_MASS_KG, BeamCoupling, ChargingError,
    CraftCurrents, Currents, ElectronBeam, MaxwellianCraft, MaxwellianPlasma, Photoemission,
    RamArea, RootSettings, Spectrum, SpectrumCraft, SpectrumSettings, Surface, Yields,
    floating_potential_v, pair_floating_potentials, servicer_current, sunlit_fraction,
    target_current, time_constant_s,
};
use cdock_core::constants::{ELEMENTARY_CHARGE_C, R_EARTH_M};
use nalgebra::Vector3;

// ---------------------------------------------------------------- reference data

const CASES_CSV: &str = include_str!("../../../tests/data/charging/charging_cases.csv");
const ENERGIES: &str = include_str!("../../../tests/data/charging/particleEnergies.txt");
const ELECTRON_FLUX: &str = include_str!("../../../tests/data/charging/electronFlux.txt");
const ION_FLUX: &str = include_str!("../../../tests/data/charging/ionFlux.txt");
const YIELD_SEE_E: &str = include_str!("../../../tests/data/charging/yieldSEEelectron.txt");
const YIELD_SEE_I: &str = include_str!("../../../tests/data/charging/yieldSEEion.txt");
const YIELD_BS: &str = include_str!("../../../tests/data/charging/yieldBackscattered.txt");

/// The brief's tolerances: equilibrium (tabulated) potentials, V, and currents, relative;
/// Maxwellian steady states, V, and currents, relative.
const EQ_PHI_TOL_V: f64 = 1e-5;
const EQ_CURRENT_REL: f64 = 1e-6;
const MAX_PHI_TOL_V: f64 = 1e-6;
const MAX_CURRENT_REL: f64 = 1e-9;

fn table(text: &str) -> Vec<f64> {
    text.trim()
        .split(',')
        .map(|x| x.trim().parse().expect("a number"))
        .collect()
}

struct Row(HashMap<String, String>);

impl Row {
    fn s(&self, column: &str) -> &str {
        self.0
            .get(column)
            .unwrap_or_else(|| panic!("no column {column}"))
    }
    fn f(&self, column: &str) -> f64 {
        let t = self.s(column);
        t.parse()
            .unwrap_or_else(|e| panic!("column {column}: {t:?}: {e}"))
    }
}

fn rows(module: &str) -> Vec<Row> {
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(CASES_CSV.as_bytes());
    let header: Vec<String> = reader
        .headers()
        .expect("header")
        .iter()
        .map(str::to_owned)
        .collect();
    reader
        .records()
        .map(|r| {
            let r = r.expect("record");
            Row(header
                .iter()
                .cloned()
                .zip(r.iter().map(str::to_owned))
                .collect())
        })
        .filter(|r| r.s("module") == module)
        .collect()
}

/// `|got - want| <= rel |want|`, or both exactly zero.
fn assert_rel(what: &str, got: f64, want: f64, rel: f64) -> f64 {
    let err = if want == 0.0 {
        got.abs()
    } else {
        (got - want).abs() / want.abs()
    };
    assert!(
        if want == 0.0 { got == 0.0 } else { err <= rel },
        "{what}: got {got:e}, want {want:e}, relative error {err:e} > {rel:e}"
    );
    err
}

fn assert_abs(what: &str, got: f64, want: f64, tol: f64) -> f64 {
    let err = (got - want).abs();
    assert!(
        err <= tol,
        "{what}: got {got}, want {want}, |error| {err:e} > {tol:e}"
    );
    err
}

// ---------------------------------------------------------------- equilibrium module

struct Tables {
    energies: Vec<f64>,
    electron: Vec<f64>,
    ion: Vec<f64>,
    see_e: Vec<f64>,
    see_i: Vec<f64>,
    bs: Vec<f64>,
}

fn tables(electron_scale: f64, ion_scale: f64) -> Tables {
    Tables {
        energies: table(ENERGIES),
        electron: table(ELECTRON_FLUX)
            .iter()
            .map(|x| x * electron_scale)
            .collect(),
        ion: table(ION_FLUX).iter().map(|x| x * ion_scale).collect(),
        see_e: table(YIELD_SEE_E),
        see_i: table(YIELD_SEE_I),
        bs: table(YIELD_BS),
    }
}

/// Basilisk's equilibrium-module craft: the row's spectra, yields, area and sunlit area;
/// photoelectrons 40e-6 A/m^2 at 2 eV; T_SEE = T_BS = 5 eV, 1000 trapezoids from 0.1 eV;
/// the plasma currents with the elementary charge `charge_c`.
fn spectrum_craft_q<'a>(
    t: &'a Tables,
    area_m2: f64,
    sunlit_m2: f64,
    charge_c: f64,
) -> SpectrumCraft<'a> {
    let spectrum = Spectrum::try_new(&t.energies, &t.electron, &t.ion).unwrap();
    let yields = Yields::try_new(&spectrum, &t.see_e, &t.see_i, &t.bs).unwrap();
    SpectrumCraft::try_new(
        spectrum,
        Some(yields),
        Photoemission::try_new(40e-6, 2.0).unwrap(),
        Surface::try_new(area_m2, sunlit_m2, sunlit_m2).unwrap(),
        SpectrumSettings {
            elementary_charge_c: charge_c,
            ..SpectrumSettings::default()
        },
    )
    .unwrap()
}

/// The same with the exact elementary charge.
fn spectrum_craft<'a>(t: &'a Tables, area_m2: f64, sunlit_m2: f64) -> SpectrumCraft<'a> {
    spectrum_craft_q(t, area_m2, sunlit_m2, ELEMENTARY_CHARGE_C)
}

fn compare_components(case: &str, got: &Currents, row: &Row, rel: f64) -> f64 {
    let mut worst: f64 = 0.0;
    for (name, value) in [
        ("electron_a", got.electron_a),
        ("ion_a", got.ion_a),
        ("see_electron_a", got.see_electron_a),
        ("see_ion_a", got.see_ion_a),
        ("backscatter_a", got.backscatter_a),
        ("photo_a", got.photoelectron_a),
    ] {
        let want = row.f(name);
        worst = worst.max(assert_rel(&format!("{case}: {name}"), value, want, rel));
    }
    worst
}

/// One equilibrium case (servicer row, target row) solved with `coupling` and the
/// elementary charge `charge_c`; returns the worst potential error (V) and the worst
/// current error (relative).
fn equilibrium_case(
    servicer: &Row,
    target: &Row,
    coupling: BeamCoupling,
    charge_c: f64,
) -> (f64, f64) {
    let case = servicer.s("case");
    let t = tables(
        servicer.f("electron_flux_scale"),
        servicer.f("ion_flux_scale"),
    );
    let s_craft = spectrum_craft_q(
        &t,
        servicer.f("area_m2"),
        servicer.f("sunlit_area_m2"),
        charge_c,
    );
    let t_craft = spectrum_craft_q(
        &t,
        target.f("area_m2"),
        target.f("sunlit_area_m2"),
        charge_c,
    );
    let beam = (servicer.f("beam_energy_ev") > 0.0).then(|| {
        ElectronBeam::try_new(
            servicer.f("beam_energy_ev"),
            servicer.f("beam_current_a"),
            servicer.f("beam_alpha"),
        )
        .unwrap()
    });
    let p = pair_floating_potentials(
        &s_craft,
        &t_craft,
        beam.as_ref(),
        &RootSettings::default(),
        coupling,
    )
    .unwrap();
    let mut worst_phi: f64 = 0.0;
    worst_phi = worst_phi.max(assert_abs(
        &format!("{case}: servicer phi"),
        p.servicer_v,
        servicer.f("phi_v"),
        EQ_PHI_TOL_V,
    ));
    worst_phi = worst_phi.max(assert_abs(
        &format!("{case}: target phi"),
        p.target_v,
        target.f("phi_v"),
        EQ_PHI_TOL_V,
    ));
    let mut worst_i: f64 = 0.0;
    for (row, craft, phi) in [
        (servicer, &s_craft, p.servicer_v),
        (target, &t_craft, p.target_v),
    ] {
        let who = format!("{case} / {}", row.s("craft"));
        worst_i = worst_i.max(compare_components(
            &who,
            &craft.currents(phi).unwrap(),
            row,
            EQ_CURRENT_REL,
        ));
    }
    // Beam currents: Basilisk reports the servicer's with phi_T = 0.
    let phi_t_for_servicer = match coupling {
        BeamCoupling::BasiliskSequential => 0.0,
        _ => p.target_v,
    };
    let (bs, bt) = match &beam {
        Some(b) => (
            b.currents(&t_craft, p.servicer_v, phi_t_for_servicer)
                .unwrap(),
            b.currents(&t_craft, p.servicer_v, p.target_v).unwrap(),
        ),
        None => Default::default(),
    };
    for (name, got, want) in [
        ("servicer beam_a", bs.servicer_a, servicer.f("beam_a")),
        ("target beam_a", bt.target_a, target.f("beam_a")),
        ("target beam_see_a", bt.target_see_a, target.f("beam_see_a")),
        (
            "target beam_backscatter_a",
            bt.target_backscatter_a,
            target.f("beam_backscatter_a"),
        ),
    ] {
        worst_i = worst_i.max(assert_rel(
            &format!("{case}: {name}"),
            got,
            want,
            EQ_CURRENT_REL,
        ));
    }
    // The total at the root is zero to the root's accuracy (Basilisk's is a residual of
    // its 1e-6 V bisection, so it is not compared).
    let (i_s, _) = servicer_current(
        &s_craft,
        &t_craft,
        beam.as_ref(),
        p.servicer_v,
        phi_t_for_servicer,
    )
    .unwrap();
    let (i_t, _) = target_current(&t_craft, beam.as_ref(), p.servicer_v, p.target_v).unwrap();
    let scale = servicer.f("electron_a").abs();
    assert!(i_s.abs() <= 1e-9 * scale, "{case}: servicer total {i_s:e}");
    assert!(i_t.abs() <= 1e-9 * scale, "{case}: target total {i_t:e}");
    (worst_phi, worst_i)
}

/// All four cases with Basilisk's sequential beam coupling, once with Basilisk's
/// elementary charge and once with the exact one (both within the tolerances; the beam
/// case moves by 9e-6 V between the two, see `BASILISK_EQUILIBRIUM_ELEMENTARY_CHARGE_C`).
#[test]
fn equilibrium_module_reference_cases() {
    let rows = rows("spacecraftChargingEquilibrium");
    assert_eq!(rows.len(), 8);
    for (label, charge) in [
        ("Basilisk's q", BASILISK_EQUILIBRIUM_ELEMENTARY_CHARGE_C),
        ("exact q", ELEMENTARY_CHARGE_C),
    ] {
        let (mut worst_phi, mut worst_i): (f64, f64) = (0.0, 0.0);
        for pair in rows.chunks(2) {
            assert_eq!(pair[0].s("craft"), "servicer");
            assert_eq!(pair[1].s("craft"), "target");
            assert_eq!(pair[0].s("case"), pair[1].s("case"));
            let (p, i) =
                equilibrium_case(&pair[0], &pair[1], BeamCoupling::BasiliskSequential, charge);
            worst_phi = worst_phi.max(p);
            worst_i = worst_i.max(i);
        }
        println!(
            "equilibrium, {label}: worst |phi error| {worst_phi:e} V, worst current error {worst_i:e}"
        );
    }
}

/// The currents as functions, at Basilisk's own potentials (no root in between).
#[test]
fn equilibrium_currents_at_the_reference_potentials() {
    let rows = rows("spacecraftChargingEquilibrium");
    let mut worst: f64 = 0.0;
    for row in &rows {
        let t = tables(row.f("electron_flux_scale"), row.f("ion_flux_scale"));
        let craft = spectrum_craft_q(
            &t,
            row.f("area_m2"),
            row.f("sunlit_area_m2"),
            BASILISK_EQUILIBRIUM_ELEMENTARY_CHARGE_C,
        );
        let got = craft.currents(row.f("phi_v")).unwrap();
        let who = format!("{} / {}", row.s("case"), row.s("craft"));
        worst = worst.max(compare_components(&who, &got, row, 1e-12));
    }
    println!("equilibrium currents at Basilisk's potentials: worst relative error {worst:e}");
}

/// In the reference beam case the beam is saturated on the servicer whether phi_T is 0 or
/// the target's potential (E_eff = 26 keV >> T_EB), so the physical coupling reproduces
/// it too: the quirk does not show there. `beam_coupling_quirk_changes_the_servicer`
/// shows where it does.
#[test]
fn equilibrium_beam_case_coupled_agrees() {
    let rows = rows("spacecraftChargingEquilibrium");
    let beam_rows: Vec<&Row> = rows
        .iter()
        .filter(|r| r.f("beam_energy_ev") > 0.0)
        .collect();
    assert_eq!(beam_rows.len(), 2);
    equilibrium_case(
        beam_rows[0],
        beam_rows[1],
        BeamCoupling::Coupled,
        BASILISK_EQUILIBRIUM_ELEMENTARY_CHARGE_C,
    );
}

// ---------------------------------------------------------------- dynamics module

fn maxwellian_craft(row: &Row) -> MaxwellianCraft {
    let plasma = MaxwellianPlasma::try_new(
        row.f("n_e_m3"),
        row.f("t_e_ev"),
        row.f("n_i_m3"),
        row.f("t_i_ev"),
    )
    .unwrap()
    .with_ion_mass(BASILISK_PROTON_MASS_KG)
    .unwrap();
    let sunlit = row.f("sunlit_area_m2");
    MaxwellianCraft::try_new(
        plasma,
        Photoemission::try_new(row.f("j_ph_a_m2"), row.f("t_ph_ev")).unwrap(),
        Surface::try_new(row.f("area_m2"), sunlit, sunlit).unwrap(),
        (row.f("speed_mps") - row.f("ion_bulk_speed_mps")).abs(),
    )
    .unwrap()
}

#[test]
fn dynamics_module_reference_steady_states() {
    let rows = rows("spacecraftChargingDynamics");
    assert_eq!(rows.len(), 3);
    let (mut worst_phi, mut worst_i, mut worst_tau): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for row in &rows {
        let case = row.s("case");
        let craft = maxwellian_craft(row);
        assert!(
            !craft.ion_ram_limited(),
            "{case}: the thermal ion branch applies"
        );
        let phi = floating_potential_v(&craft, &RootSettings::default()).unwrap();
        worst_phi = worst_phi.max(assert_abs(case, phi, row.f("phi_v"), MAX_PHI_TOL_V));
        let c = craft.currents(phi).unwrap();
        for (name, got) in [
            ("electron_a", c.electron_a),
            ("ion_a", c.ion_a),
            ("photo_a", c.photoelectron_a),
        ] {
            worst_i = worst_i.max(assert_rel(
                &format!("{case}: {name}"),
                got,
                row.f(name),
                MAX_CURRENT_REL,
            ));
        }
        let tau = time_constant_s(
            row.f("capacitance_f"),
            craft.total_slope_a_per_v(phi).unwrap(),
        )
        .unwrap();
        // The reference's slope is a finite difference (it is 4e-8 off the analytic one
        // in sunlight, where the photocurrent curves on a 2 V scale); the analytic slope
        // is checked against finite differences in
        // `slopes_and_time_constant_against_finite_differences`.
        worst_tau = worst_tau.max(assert_rel(
            &format!("{case}: tau"),
            tau,
            row.f("tau_s"),
            1e-6,
        ));
    }
    println!(
        "dynamics: worst |phi error| {worst_phi:e} V, current {worst_i:e}, tau {worst_tau:e} (relative)"
    );
}

// ---------------------------------------------------------------- compatibility options

/// Basilisk's default plasma (n = 9.5e5 m^-3, T = 2 eV) with its default 4e5 m/s ion bulk
/// speed past a craft at 3074.666 m/s: the ram branch. A sphere of R = 2 m.
fn ram_craft(sunlit: bool) -> MaxwellianCraft {
    let plasma = MaxwellianPlasma::try_new(9.5e5, 2.0, 9.5e5, 2.0)
        .unwrap()
        .with_ion_mass(BASILISK_PROTON_MASS_KG)
        .unwrap();
    let surface = Surface::sphere(2.0)
        .unwrap()
        .lit(if sunlit { 1.0 } else { 0.0 })
        .unwrap();
    MaxwellianCraft::try_new(
        plasma,
        Photoemission::try_new(1e-6, 2.0).unwrap(),
        surface,
        (3074.666_f64 - 4e5).abs(),
    )
    .unwrap()
}

#[test]
fn ram_current_on_projected_area_and_basilisk_sunlit_option() {
    // Hand values: q n v_rel A with q = 1.602176634e-19 C, A = pi (2 m)^2.
    let q = 1.602_176_634e-19;
    let v_rel = 4e5 - 3074.666;
    let disc = std::f64::consts::PI * 4.0;
    let ram = q * 9.5e5 * v_rel * disc;
    for sunlit in [true, false] {
        let physics = ram_craft(sunlit);
        assert!(physics.ion_ram_limited());
        let compat = physics.with_ram_area(RamArea::Sunlit);
        for phi in [-50.0, -1.0, 0.0, 3.0, 40.0] {
            // The physics: the cross-section facing the flow, lit or not.
            assert_rel(
                "ram, projected",
                physics.currents(phi).unwrap().ion_a,
                ram,
                1e-14,
            );
            assert_eq!(physics.evaluate(phi).unwrap().slopes.ion_a, 0.0);
            // Basilisk: the sunlit area, so no ram current at all in eclipse.
            let want = if sunlit { ram } else { 0.0 };
            assert_rel(
                "ram, Basilisk",
                compat.currents(phi).unwrap().ion_a,
                want,
                1e-14,
            );
        }
    }
    // The option changes the floating potential in eclipse: Basilisk's craft collects no
    // ions and has nothing to balance its electrons, so it has no floating potential.
    // Physics in eclipse: repelled electrons balance the ram ions,
    // I_e0 exp(phi/T_e) = I_ram, with I_e0 = A q n v_e / 4 and v_e = sqrt(8 q T_e/(pi m_e)).
    let eclipse = ram_craft(false);
    let phi = floating_potential_v(&eclipse, &RootSettings::default()).unwrap();
    let v_e = (8.0 * q * 2.0 / (std::f64::consts::PI * 9.109_383_701_5e-31)).sqrt();
    let i_e0 = 0.25 * 4.0 * disc * q * 9.5e5 * v_e;
    assert_abs("ram balance", phi, 2.0 * (ram / i_e0).ln(), 1e-9);
    let err = floating_potential_v(
        &eclipse.with_ram_area(RamArea::Sunlit),
        &RootSettings::default(),
    )
    .unwrap_err();
    assert!(matches!(err, ChargingError::NoSignChange { .. }), "{err}");
}

/// A weak 2 keV beam from a servicer at a few kV: the beam is only partly on, so whether
/// the servicer sees phi_T = 0 or the target's potential matters.
fn weak_beam_pair() -> (MaxwellianCraft, MaxwellianCraft, ElectronBeam) {
    let plasma = MaxwellianPlasma::try_new(1e6, 2000.0, 1e6, 2000.0).unwrap();
    let photo = Photoemission::try_new(2e-5, 2.0).unwrap();
    let craft = |sunlit: f64| {
        MaxwellianCraft::try_new(
            plasma,
            photo,
            Surface::sphere(2.0).unwrap().lit(sunlit).unwrap(),
            3074.666,
        )
        .unwrap()
    };
    let beam = ElectronBeam::try_new(2000.0, 20e-6, 0.8)
        .unwrap()
        .with_turn_on_energy(500.0)
        .unwrap();
    (craft(0.0), craft(0.0), beam)
}

/// Plain bisection, written here independently of the crate's Brent solver.
fn bisect(mut f: impl FnMut(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let mut f_lo = f(lo);
    assert!(f_lo * f(hi) < 0.0, "no sign change in [{lo}, {hi}]");
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        let f_mid = f(mid);
        if (f_mid > 0.0) == (f_lo > 0.0) {
            lo = mid;
            f_lo = f_mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-11 {
            break;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn beam_coupling_quirk_changes_the_servicer() {
    let (s, t, beam) = weak_beam_pair();
    let settings = RootSettings::default();
    let seq = pair_floating_potentials(
        &s,
        &t,
        Some(&beam),
        &settings,
        BeamCoupling::BasiliskSequential,
    )
    .unwrap();
    let coupled =
        pair_floating_potentials(&s, &t, Some(&beam), &settings, BeamCoupling::Coupled).unwrap();
    // Independent solutions by nested bisection on the currents.
    let i_s = |ps: f64, pt: f64| servicer_current(&s, &t, Some(&beam), ps, pt).unwrap().0;
    let i_t = |ps: f64, pt: f64| target_current(&t, Some(&beam), ps, pt).unwrap().0;
    let target_root = |ps: f64| bisect(|pt| i_t(ps, pt), -4e5, 4e5);
    let seq_s = bisect(|ps| i_s(ps, 0.0), -4e5, 4e5);
    let seq_t = target_root(seq_s);
    let cpl_s = bisect(|ps| i_s(ps, target_root(ps)), -4e5, 4e5);
    let cpl_t = target_root(cpl_s);
    assert_abs("sequential servicer", seq.servicer_v, seq_s, 1e-7);
    assert_abs("sequential target", seq.target_v, seq_t, 1e-7);
    assert_abs("coupled servicer", coupled.servicer_v, cpl_s, 1e-7);
    assert_abs("coupled target", coupled.target_v, cpl_t, 1e-7);
    // Each satisfies its own current balance...
    assert!(i_s(coupled.servicer_v, coupled.target_v).abs() < 1e-15);
    assert!(i_t(coupled.servicer_v, coupled.target_v).abs() < 1e-15);
    assert!(i_s(seq.servicer_v, 0.0).abs() < 1e-15);
    // ... and the quirk leaves the sequential servicer unbalanced at the real phi_T.
    let residual = i_s(seq.servicer_v, seq.target_v);
    assert!(residual.abs() > 1e-8, "quirk residual {residual:e}");
    assert!(
        (seq.servicer_v - coupled.servicer_v).abs() > 10.0,
        "sequential {seq:?} vs coupled {coupled:?}"
    );
    println!("weak beam: sequential {seq:?}, coupled {coupled:?}");
}

// ---------------------------------------------------------------- time constant, roots

fn central_difference(f: impl Fn(f64) -> f64, x: f64, h: f64) -> f64 {
    (f(x + h) - f(x - h)) / (2.0 * h)
}

#[test]
fn slopes_and_time_constant_against_finite_differences() {
    // Maxwellian: every branch (attracted/repelled, thermal/ram, sunlit/eclipse).
    let rows = rows("spacecraftChargingDynamics");
    let mut crafts: Vec<MaxwellianCraft> = rows.iter().map(maxwellian_craft).collect();
    crafts.push(ram_craft(true));
    for craft in &crafts {
        let phi0 = floating_potential_v(craft, &RootSettings::default()).unwrap();
        for phi in [phi0, -3000.0, -7.3, -0.4, 0.6, 4.1, 2500.0] {
            let h = 1e-4 * (1.0 + phi.abs()).min(100.0);
            let fd = central_difference(|p| craft.total_current_a(p).unwrap(), phi, h);
            let slope = craft.total_slope_a_per_v(phi).unwrap();
            let c = 2.2e-10;
            if fd == 0.0 {
                // Ram ions, photoemission saturated, electrons repelled beyond exp(-1500).
                assert_eq!(slope, 0.0);
                assert!(matches!(
                    time_constant_s(c, slope),
                    Err(ChargingError::ZeroSlope)
                ));
                continue;
            }
            assert_rel(&format!("Maxwellian slope at {phi}"), slope, fd, 1e-6);
            assert_rel(
                "tau",
                time_constant_s(c, slope).unwrap(),
                c / fd.abs(),
                1e-6,
            );
        }
    }
    // Tabulated spectrum, each component, both signs of phi; and the beam terms.
    let t = tables(1.0, 1.0);
    let craft = spectrum_craft(&t, 50.264, 12.566);
    for phi in [
        -26297.19_f64,
        -5123.4,
        -47.3,
        -0.37,
        0.41,
        2.93,
        17.2,
        2211.0,
    ] {
        let h = 1e-5 * (1.0 + phi.abs());
        let slopes = craft.evaluate(phi).unwrap().slopes;
        let at = |p: f64| craft.currents(p).unwrap();
        for (name, f, s) in [
            (
                "electron",
                (|c: Currents| c.electron_a) as fn(Currents) -> f64,
                slopes.electron_a,
            ),
            ("ion", |c| c.ion_a, slopes.ion_a),
            ("see electron", |c| c.see_electron_a, slopes.see_electron_a),
            ("see ion", |c| c.see_ion_a, slopes.see_ion_a),
            ("backscatter", |c| c.backscatter_a, slopes.backscatter_a),
            ("photo", |c| c.photoelectron_a, slopes.photoelectron_a),
        ] {
            let fd = central_difference(|p| f(at(p)), phi, h);
            let scale = slopes.electron_a.abs();
            assert!(
                (s - fd).abs() <= 1e-5 * fd.abs() + 1e-9 * scale,
                "spectrum {name} slope at {phi}: {s:e} vs finite difference {fd:e}"
            );
        }
    }
    let beam = ElectronBeam::try_new(3000.0, 5e-6, 0.7)
        .unwrap()
        .with_turn_on_energy(200.0)
        .unwrap();
    for (ps, pt) in [(-1500.0, -2000.0), (100.0, -2500.0), (-300.0, 200.0)] {
        let h = 1e-3;
        let (_, ds) = servicer_current(&craft, &craft, Some(&beam), ps, pt).unwrap();
        let fd_s = central_difference(
            |p| {
                servicer_current(&craft, &craft, Some(&beam), p, pt)
                    .unwrap()
                    .0
            },
            ps,
            h,
        );
        assert_rel("servicer slope with beam", ds, fd_s, 1e-6);
        let (_, dt) = target_current(&craft, Some(&beam), ps, pt).unwrap();
        let fd_t = central_difference(
            |p| target_current(&craft, Some(&beam), ps, p).unwrap().0,
            pt,
            h,
        );
        assert_rel("target slope with beam", dt, fd_t, 1e-6);
    }
}

#[test]
fn floating_potential_against_independent_bisection() {
    let t = tables(1.0, 1.0);
    let mut crafts: Vec<Box<dyn CraftCurrents + '_>> = rows("spacecraftChargingDynamics")
        .iter()
        .map(|r| Box::new(maxwellian_craft(r)) as Box<dyn CraftCurrents>)
        .collect();
    crafts.push(Box::new(ram_craft(true)));
    crafts.push(Box::new(spectrum_craft(&t, 50.264, 0.0)));
    crafts.push(Box::new(spectrum_craft(&t, 50.264, 12.566)));
    for craft in &crafts {
        let phi = floating_potential_v(craft.as_ref(), &RootSettings::default()).unwrap();
        let want = bisect(|p| craft.total_current_a(p).unwrap(), -4e5, 4e5);
        assert_abs("floating potential", phi, want, 1e-8);
        // A narrower bracket around the root finds the same root.
        let narrow = RootSettings {
            lo_v: want - 1.0,
            hi_v: want + 3.0,
            ..RootSettings::default()
        };
        assert_abs(
            "narrow bracket",
            floating_potential_v(craft.as_ref(), &narrow).unwrap(),
            want,
            1e-8,
        );
    }
}

#[test]
fn no_root_is_a_clear_error_never_nan() {
    let row = &rows("spacecraftChargingDynamics")[0];
    let craft = maxwellian_craft(row); // floats at -5007.7 V
    let settings = RootSettings {
        lo_v: -100.0,
        hi_v: 100.0,
        ..RootSettings::default()
    };
    let err = floating_potential_v(&craft, &settings).unwrap_err();
    match err {
        ChargingError::NoSignChange {
            lo_v,
            hi_v,
            current_lo_a,
            current_hi_a,
        } => {
            assert_eq!((lo_v, hi_v), (-100.0, 100.0));
            assert!(current_lo_a < 0.0 && current_hi_a < 0.0);
        }
        other => panic!("{other}"),
    }
    let msg = err.to_string();
    assert!(
        msg.contains("no floating potential in [-100, 100] V"),
        "{msg}"
    );
    // A pair whose target cannot balance inside the bracket reports it, too.
    let (s, t, beam) = weak_beam_pair();
    let err = pair_floating_potentials(&s, &t, Some(&beam), &settings, BeamCoupling::Coupled)
        .unwrap_err();
    assert!(matches!(err, ChargingError::NoSignChange { .. }), "{err}");
    // An iteration limit too small to converge.
    let tight = RootSettings {
        max_iterations: 2,
        tol_v: 1e-12,
        ..RootSettings::default()
    };
    let err = floating_potential_v(&craft, &tight).unwrap_err();
    assert!(
        matches!(err, ChargingError::RootNotConverged { .. }),
        "{err}"
    );
    // A NaN potential is refused, not propagated.
    let err = craft.currents(f64::NAN).unwrap_err();
    assert!(err.to_string().contains("craft potential phi"), "{err}");
    // Zero slope: the potential would not relax.
    let err = time_constant_s(1e-10, 0.0).unwrap_err();
    assert!(matches!(err, ChargingError::ZeroSlope), "{err}");
}

// ---------------------------------------------------------------- eclipse

#[test]
fn sunlit_fraction_switches_photoemission_along_an_orbit() {
    let sun = Vector3::x();
    let r = R_EARTH_M + 500e3;
    let plasma = MaxwellianPlasma::try_new(1e6, 2000.0, 1e6, 2000.0).unwrap();
    let photo = Photoemission::try_new(2e-5, 2.0).unwrap();
    let full = Surface::sphere(2.0).unwrap();
    let mut lit_count = 0;
    for k in 0..72 {
        let angle = f64::from(k) * 5f64.to_radians();
        let pos = Vector3::new(r * angle.cos(), r * angle.sin(), 0.0);
        let fraction = sunlit_fraction(&pos, &sun).unwrap();
        // Independent geometry: behind the Earth (x < 0) and within R_E of the x axis.
        let shadow = pos.x < 0.0 && pos.y.abs() < R_EARTH_M;
        assert_eq!(fraction, if shadow { 0.0 } else { 1.0 }, "angle {angle}");
        let craft =
            MaxwellianCraft::try_new(plasma, photo, full.lit(fraction).unwrap(), 0.0).unwrap();
        let phi = floating_potential_v(&craft, &RootSettings::default()).unwrap();
        let photo_a = craft.currents(phi).unwrap().photoelectron_a;
        if shadow {
            assert_eq!(photo_a, 0.0);
            assert!(phi < -1000.0, "eclipse at {angle}: {phi} V");
        } else {
            lit_count += 1;
            assert!(photo_a > 0.0);
            assert!(phi > 0.0 && phi < 10.0, "sunlit at {angle}: {phi} V");
        }
    }
    assert!(lit_count > 36 && lit_count < 72, "{lit_count} lit of 72");
    let err =
        sunlit_fraction(&Vector3::new(r, 0.0, 0.0), &Vector3::new(2.0, 0.0, 0.0)).unwrap_err();
    assert!(err.to_string().contains("Sun direction"), "{err}");
    let err = sunlit_fraction(&Vector3::new(f64::NAN, 0.0, 0.0), &sun).unwrap_err();
    assert!(err.to_string().contains("position"), "{err}");
}

// ---------------------------------------------------------------- bad parameters

fn bad(result: Result<impl std::fmt::Debug, ChargingError>, name: &str) {
    let err = result.unwrap_err();
    let msg = err.to_string();
    assert!(
        matches!(err, ChargingError::BadParameter { .. }),
        "{name}: {err:?}"
    );
    assert!(msg.contains(name), "message {msg:?} does not name {name:?}");
}

#[test]
fn bad_environment_parameters_are_typed_errors() {
    bad(
        MaxwellianPlasma::try_new(-1.0, 2.0, 1e6, 2.0),
        "electron density n_e",
    );
    bad(
        MaxwellianPlasma::try_new(1e6, 0.0, 1e6, 2.0),
        "electron temperature T_e",
    );
    bad(
        MaxwellianPlasma::try_new(1e6, 2.0, f64::NAN, 2.0),
        "ion density n_i",
    );
    bad(
        MaxwellianPlasma::try_new(1e6, 2.0, 1e6, -3.0),
        "ion temperature T_i",
    );
    bad(
        MaxwellianPlasma::try_new(1e6, 2.0, 1e6, 2.0)
            .unwrap()
            .with_ion_mass(0.0),
        "ion mass m_i",
    );
    bad(
        Photoemission::try_new(-1e-6, 2.0),
        "photoelectron current density j_ph",
    );
    bad(
        Photoemission::try_new(1e-6, f64::INFINITY),
        "photoelectron temperature T_ph",
    );
    bad(Surface::try_new(0.0, 0.0, 0.0), "surface area A");
    bad(Surface::try_new(10.0, 11.0, 1.0), "sunlit area A_sun");
    bad(Surface::try_new(10.0, 1.0, -1.0), "ram area A_ram");
    bad(Surface::sphere(-2.0), "sphere radius R");
    bad(Surface::sphere(1.0).unwrap().lit(1.5), "sunlit fraction");
    let plasma = MaxwellianPlasma::try_new(1e6, 2.0, 1e6, 2.0).unwrap();
    let photo = Photoemission::try_new(1e-6, 2.0).unwrap();
    let surface = Surface::sphere(1.0).unwrap();
    bad(
        MaxwellianCraft::try_new(plasma, photo, surface, -1.0),
        "ion flow speed",
    );
    bad(ElectronBeam::try_new(-1.0, 1e-6, 1.0), "beam energy E_EB");
    bad(ElectronBeam::try_new(1e3, -1e-6, 1.0), "beam current I_EB");
    bad(
        ElectronBeam::try_new(1e3, 1e-6, 1.2),
        "beam landing fraction alpha",
    );
    bad(
        ElectronBeam::try_new(1e3, 1e-6, 1.0)
            .unwrap()
            .with_turn_on_energy(0.0),
        "beam turn-on energy T_EB",
    );
    bad(time_constant_s(0.0, 1e-6), "capacitance C");
    bad(time_constant_s(1e-10, f64::NAN), "current slope");
    let craft = MaxwellianCraft::try_new(plasma, photo, surface, 0.0).unwrap();
    for (settings, name) in [
        (
            RootSettings {
                lo_v: 5.0,
                hi_v: 5.0,
                ..RootSettings::default()
            },
            "bracket upper end",
        ),
        (
            RootSettings {
                lo_v: f64::NAN,
                ..RootSettings::default()
            },
            "bracket lower end",
        ),
        (
            RootSettings {
                tol_v: 0.0,
                ..RootSettings::default()
            },
            "root tolerance",
        ),
        (
            RootSettings {
                max_iterations: 0,
                ..RootSettings::default()
            },
            "root iteration limit",
        ),
    ] {
        bad(floating_potential_v(&craft, &settings), name);
    }
    // The message names the value, unit and range.
    let msg = MaxwellianPlasma::try_new(-1.0, 2.0, 1e6, 2.0)
        .unwrap_err()
        .to_string();
    assert_eq!(
        msg,
        "electron density n_e = -1 m^-3 is out of range: must be >= 0"
    );
}

#[test]
fn bad_spectra_and_yields_are_typed_errors() {
    let e = [1.0, 10.0, 100.0];
    let f = [1.0, 2.0, 3.0];
    assert!(matches!(
        Spectrum::try_new(&e[..1], &f[..1], &f[..1]),
        Err(ChargingError::TooFewEnergies { len: 1 })
    ));
    let err = Spectrum::try_new(&[1.0, 10.0, 10.0], &f, &f).unwrap_err();
    assert!(
        matches!(err, ChargingError::EnergiesNotIncreasing { index: 2, .. }),
        "{err}"
    );
    assert!(err.to_string().contains("energies_ev[2] = 10 eV"), "{err}");
    let err = Spectrum::try_new(&[0.0, 10.0, 100.0], &f, &f).unwrap_err();
    assert!(matches!(
        err,
        ChargingError::BadTableEntry {
            name: "energies_ev",
            index: 0,
            ..
        }
    ));
    let err = Spectrum::try_new(&e, &[1.0, -2.0, 3.0], &f).unwrap_err();
    assert!(matches!(
        err,
        ChargingError::BadTableEntry {
            name: "electron_flux",
            index: 1,
            ..
        }
    ));
    assert!(err.to_string().contains("electron_flux[1] = -2"), "{err}");
    let err = Spectrum::try_new(&e, &f, &[1.0, f64::NAN, 3.0]).unwrap_err();
    assert!(matches!(
        err,
        ChargingError::BadTableEntry {
            name: "ion_flux",
            ..
        }
    ));
    let err = Spectrum::try_new(&e, &f[..2], &f).unwrap_err();
    assert!(matches!(
        err,
        ChargingError::TableLength {
            name: "electron_flux",
            len: 2,
            expected: 3
        }
    ));
    let s = Spectrum::try_new(&e, &f, &f).unwrap();
    let err = Yields::try_new(&s, &f, &f, &[0.1, 0.2]).unwrap_err();
    assert!(matches!(
        err,
        ChargingError::TableLength {
            name: "yield_backscatter",
            ..
        }
    ));
    let err = Yields::try_new(&s, &[0.0, -0.1, 0.0], &f, &f).unwrap_err();
    assert!(matches!(
        err,
        ChargingError::BadTableEntry {
            name: "yield_see_electron",
            ..
        }
    ));
    let photo = Photoemission::try_new(1e-6, 2.0).unwrap();
    let surface = Surface::sphere(1.0).unwrap();
    for (settings, name) in [
        (
            SpectrumSettings {
                see_temperature_ev: 0.0,
                ..SpectrumSettings::default()
            },
            "secondary electron temperature T_SEE",
        ),
        (
            SpectrumSettings {
                backscatter_temperature_ev: -1.0,
                ..SpectrumSettings::default()
            },
            "backscatter electron temperature T_BS",
        ),
        (
            SpectrumSettings {
                min_energy_ev: 100.0,
                ..SpectrumSettings::default()
            },
            "minimum integration energy",
        ),
        (
            SpectrumSettings {
                trapezoids: 0,
                ..SpectrumSettings::default()
            },
            "number of trapezoids",
        ),
        (
            SpectrumSettings {
                elementary_charge_c: 1.7e-19,
                ..SpectrumSettings::default()
            },
            "elementary charge q",
        ),
    ] {
        bad(
            SpectrumCraft::try_new(s, None, photo, surface, settings),
            name,
        );
    }
}

#[test]
fn charging_errors_convert_into_the_crate_error() {
    fn f() -> Result<f64, cdock_core::Error> {
        Ok(time_constant_s(-1.0, 1.0)?)
    }
    let err = f().unwrap_err();
    assert!(matches!(err, cdock_core::Error::Charging(_)), "{err:?}");
    assert!(err.to_string().contains("capacitance C"));
}
