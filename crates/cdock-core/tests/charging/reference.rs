//! The equilibrium and dynamics modules against the Basilisk reference values.

use crate::common::*;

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
        // `slopes_and_time_constant_against_finite_differences`. Measured 4.2e-8: to ten
        // times that.
        worst_tau = worst_tau.max(assert_rel(
            &format!("{case}: tau"),
            tau,
            row.f("tau_s"),
            4e-7,
        ));
    }
    println!(
        "dynamics: worst |phi error| {worst_phi:e} V, current {worst_i:e}, tau {worst_tau:e} (relative)"
    );
}
