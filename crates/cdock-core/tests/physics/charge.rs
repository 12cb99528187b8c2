//! The charge gun and the charge balance.

use crate::common::*;

#[test]
fn gun_escape_rules() {
    let electron = ChargeGun::try_new(GunKind::Electron, 30_000.0, 3e-3).expect("valid");
    // Electrons leaving a craft at +V_c climb V_c: escape iff V_c < 30 kV.
    for (v_c, escapes) in [
        (-50_000.0, true),
        (0.0, true),
        (20_000.0, true),
        (30_000.0, false),
        (31_000.0, false),
    ] {
        assert_eq!(electron.can_emit(v_c), escapes, "electron gun at {v_c} V");
    }
    let ion = ChargeGun::try_new(GunKind::Ion, 30_000.0, 3e-3).expect("valid");
    // Positive ions climb -V_c: escape iff -V_c < 30 kV.
    for (v_c, escapes) in [
        (50_000.0, true),
        (0.0, true),
        (-20_000.0, true),
        (-30_000.0, false),
        (-31_000.0, false),
    ] {
        assert_eq!(ion.can_emit(v_c), escapes, "ion gun at {v_c} V");
    }
    assert!(!electron.can_emit(f64::NAN));
    assert_eq!(
        electron.escaping_current_a(2e-3, 20_000.0).expect("valid"),
        2e-3
    );
    assert_eq!(
        electron.escaping_current_a(2e-3, 35_000.0).expect("valid"),
        0.0
    );
    assert!(matches!(
        electron.escaping_current_a(4e-3, 0.0),
        Err(ThrusterError::CurrentOutOfRange { .. })
    ));
    assert!(matches!(
        electron.escaping_current_a(-1e-3, 0.0),
        Err(ThrusterError::CurrentOutOfRange { .. })
    ));
    assert!(matches!(
        electron.escaping_current_a(1e-3, f64::NAN),
        Err(ThrusterError::NonFinite(_))
    ));
    assert!(matches!(
        ChargeGun::try_new(GunKind::Electron, 0.0, 3e-3),
        Err(ThrusterError::NonPositiveBeamEnergy { .. })
    ));
    assert!(matches!(
        ChargeGun::try_new(GunKind::Ion, 30_000.0, -1.0),
        Err(ThrusterError::NonPositiveMaxCurrent { .. })
    ));
    assert_eq!((GunKind::Electron.sign(), GunKind::Ion.sign()), (-1.0, 1.0));
    assert_eq!(
        (Polarity::Positive.kappa(), Polarity::Negative.kappa()),
        (1.0, -1.0)
    );
}

#[test]
fn charge_balance_sign_conventions_by_hand() {
    const TOL_A: f64 = 1e-18;
    // Electron gun alone, 1 mA: electrons leave, the craft gains +1 mA of charge.
    let rate = charge_rate_a(0.0, 1e-3, GunKind::Electron, 0.0).expect("valid");
    assert!((rate - 1e-3).abs() < TOL_A);
    // Ion gun alone, 1 mA: positive ions leave, -1 mA.
    let rate = charge_rate_a(0.0, 1e-3, GunKind::Ion, 0.0).expect("valid");
    assert!((rate + 1e-3).abs() < TOL_A);
    // Positive ions from the thrusters, 1 mA net: -1 mA; the environment adds +0.2 mA.
    let rate = charge_rate_a(1e-3, 0.0, GunKind::Electron, 0.2e-3).expect("valid");
    assert!((rate + 0.8e-3).abs() < TOL_A);
    // Held potential with an electron gun: sum (I+ - I-) = I_env + I_g.
    // Thrusters 1.2 mA positive, 0.1 mA negative: +1.1 mA; gun 1.0 mA; I_env 0.1 mA.
    let thrusters =
        net_emitted_current_a(&[(Polarity::Positive, 1.2e-3), (Polarity::Negative, 0.1e-3)])
            .expect("valid");
    let residual =
        charge_balance_residual_a(thrusters, 1.0e-3, GunKind::Electron, 0.1e-3).expect("valid");
    assert!(residual.abs() < TOL_A, "residual {residual:e}");
    let rate = charge_rate_a(thrusters, 1.0e-3, GunKind::Electron, 0.1e-3).expect("valid");
    assert!(rate.abs() < TOL_A);
    // Halve the gun: residual 1.1 - 0.5 - 0.1 = +0.5 mA, so the charge falls at 0.5 mA.
    let residual =
        charge_balance_residual_a(thrusters, 0.5e-3, GunKind::Electron, 0.1e-3).expect("valid");
    assert!((residual - 0.5e-3).abs() < TOL_A);
    let rate = charge_rate_a(thrusters, 0.5e-3, GunKind::Electron, 0.1e-3).expect("valid");
    assert!((rate + 0.5e-3).abs() < TOL_A);
    assert!(matches!(
        charge_rate_a(0.0, -1e-3, GunKind::Electron, 0.0),
        Err(ThrusterError::CurrentOutOfRange { .. })
    ));
    assert!(matches!(
        charge_balance_residual_a(f64::NAN, 0.0, GunKind::Ion, 0.0),
        Err(ThrusterError::NonFinite(_))
    ));
}

#[test]
fn potential_settles_in_milliseconds() {
    // C = 1.1126500554e-10 F (1 m), 20 kV at 0.1 mA: tau = C V/I = 2.2253001e-2 s (calculator).
    let c = self_capacitance_f(1.0, K_C_CODATA).expect("valid");
    let tau = potential_settling_time_s(c, 20_000.0, 1e-4).expect("valid");
    assert_rel("tau", tau, 2.225_300_1e-2, 1e-7);
    assert_eq!(
        potential_settling_time_s(c, -20_000.0, 1e-4).expect("valid"),
        tau
    );
    assert!(matches!(
        potential_settling_time_s(c, 1.0, 0.0),
        Err(ThrusterError::NonPositiveCurrent { .. })
    ));
    assert!(matches!(
        potential_settling_time_s(0.0, 1.0, 1e-4),
        Err(ThrusterError::NonPositiveCapacitance { .. })
    ));
    assert!(matches!(
        potential_settling_time_s(c, f64::NAN, 1e-4),
        Err(ThrusterError::NonFinite(_))
    ));
}
