//! The compatibility options: the ram current's area, Basilisk's sunlit option, the beam-
//! coupling quirk.

use crate::common::*;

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
