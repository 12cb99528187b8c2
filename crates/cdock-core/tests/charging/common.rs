//! Shared helpers, limits and imports of the charging tests.

pub use std::collections::HashMap;

pub use cdock_core::charging::{
    BASILISK_EQUILIBRIUM_ELEMENTARY_CHARGE_C, BASILISK_PROTON_MASS_KG, BeamCoupling, ChargingError,
    CraftCurrents, Currents, ElectronBeam, MaxwellianCraft, MaxwellianPlasma, Photoemission,
    RamArea, RootSettings, Spectrum, SpectrumCraft, SpectrumSettings, Surface, Yields,
    floating_potential_v, pair_floating_potentials, servicer_current, sunlit_fraction,
    target_current, time_constant_s,
};
pub use cdock_core::constants::{ELEMENTARY_CHARGE_C, R_EARTH_M};
pub use nalgebra::Vector3;

// ---------------------------------------------------------------- reference data

pub const CASES_CSV: &str = include_str!("../../../../tests/data/charging/charging_cases.csv");
pub const ENERGIES: &str = include_str!("../../../../tests/data/charging/particleEnergies.txt");
pub const ELECTRON_FLUX: &str = include_str!("../../../../tests/data/charging/electronFlux.txt");
pub const ION_FLUX: &str = include_str!("../../../../tests/data/charging/ionFlux.txt");
pub const YIELD_SEE_E: &str = include_str!("../../../../tests/data/charging/yieldSEEelectron.txt");
pub const YIELD_SEE_I: &str = include_str!("../../../../tests/data/charging/yieldSEEion.txt");
pub const YIELD_BS: &str = include_str!("../../../../tests/data/charging/yieldBackscattered.txt");

/// Equilibrium (tabulated spectra) potentials against Basilisk, V: its bisection stops at
/// 1e-6 V (servicer), and with the exact elementary charge instead of Basilisk's the roots
/// move by up to 8.8e-6 V (measured; 4.3e-7 V with Basilisk's charge).
pub const EQ_PHI_TOL_V: f64 = 1e-5;
/// Equilibrium currents at those potentials, relative: measured worst 1.1e-7 (the
/// potentials' 1e-6 V on the steep electron current).
pub const EQ_CURRENT_REL: f64 = 1e-6;
/// Maxwellian steady states, V: the references are roots to 3e-9 V (and the independent
/// bisections of these tests to 1e-11 V), the code's to 1e-9 V; ten times the reference's
/// (measured 0 and one ulp).
pub const MAX_PHI_TOL_V: f64 = 3e-8;
/// Maxwellian currents against Basilisk's at the steady states, relative: measured worst
/// 3.9e-12 (the photocurrent); ten times that.
pub const MAX_CURRENT_REL: f64 = 4e-11;

pub fn table(text: &str) -> Vec<f64> {
    text.trim()
        .split(',')
        .map(|x| x.trim().parse().expect("a number"))
        .collect()
}

pub struct Row(HashMap<String, String>);

impl Row {
    pub fn s(&self, column: &str) -> &str {
        self.0
            .get(column)
            .unwrap_or_else(|| panic!("no column {column}"))
    }
    pub fn f(&self, column: &str) -> f64 {
        let t = self.s(column);
        t.parse()
            .unwrap_or_else(|e| panic!("column {column}: {t:?}: {e}"))
    }
}

pub fn rows(module: &str) -> Vec<Row> {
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
pub fn assert_rel(what: &str, got: f64, want: f64, rel: f64) -> f64 {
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

pub fn assert_abs(what: &str, got: f64, want: f64, tol: f64) -> f64 {
    let err = (got - want).abs();
    assert!(
        err <= tol,
        "{what}: got {got}, want {want}, |error| {err:e} > {tol:e}"
    );
    err
}

pub struct Tables {
    energies: Vec<f64>,
    electron: Vec<f64>,
    ion: Vec<f64>,
    see_e: Vec<f64>,
    see_i: Vec<f64>,
    bs: Vec<f64>,
}

pub fn tables(electron_scale: f64, ion_scale: f64) -> Tables {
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
pub fn spectrum_craft_q<'a>(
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
pub fn spectrum_craft<'a>(t: &'a Tables, area_m2: f64, sunlit_m2: f64) -> SpectrumCraft<'a> {
    spectrum_craft_q(t, area_m2, sunlit_m2, ELEMENTARY_CHARGE_C)
}

pub fn compare_components(case: &str, got: &Currents, row: &Row, rel: f64) -> f64 {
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
pub fn equilibrium_case(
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

pub fn maxwellian_craft(row: &Row) -> MaxwellianCraft {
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

/// Basilisk's default plasma (n = 9.5e5 m^-3, T = 2 eV) with its default 4e5 m/s ion bulk
/// speed past a craft at 3074.666 m/s: the ram branch. A sphere of R = 2 m.
pub fn ram_craft(sunlit: bool) -> MaxwellianCraft {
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

/// A weak 2 keV beam from a servicer at a few kV: the beam is only partly on, so whether
/// the servicer sees phi_T = 0 or the target's potential matters.
pub fn weak_beam_pair() -> (MaxwellianCraft, MaxwellianCraft, ElectronBeam) {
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
pub fn bisect(mut f: impl FnMut(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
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

pub fn central_difference(f: impl Fn(f64) -> f64, x: f64, h: f64) -> f64 {
    (f(x + h) - f(x - h)) / (2.0 * h)
}

pub fn bad(result: Result<impl std::fmt::Debug, ChargingError>, name: &str) {
    let err = result.unwrap_err();
    let msg = err.to_string();
    assert!(
        matches!(err, ChargingError::BadParameter { .. }),
        "{name}: {err:?}"
    );
    assert!(msg.contains(name), "message {msg:?} does not name {name:?}");
}
