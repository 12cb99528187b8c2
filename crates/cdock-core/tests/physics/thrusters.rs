//! Electrospray thrusters: thrust, flow and current by hand, polarities, eq 29, typed
//! errors.

use crate::common::*;

#[test]
fn thrust_flow_and_current_by_hand() {
    let e = demo_emitter();
    for polarity in [Polarity::Positive, Polarity::Negative] {
        let out = e.output(polarity, 0.5e-3, 0.0).expect("valid");
        // F = I sqrt(2 V_th/(q/m)) = 0.5e-3 sqrt(2 * 1500 / 5e5); calculator: 3.8729833e-5 N.
        assert_rel(
            "thrust",
            out.thrust_n,
            0.5e-3 * (2.0 * 1500.0 / 5e5f64).sqrt(),
            REL_TOL_FORMULA,
        );
        assert_rel("thrust by hand", out.thrust_n, 3.872_983_3e-5, 1e-7);
        assert_eq!(out.force_body_n, Vector3::new(out.thrust_n, 0.0, 0.0));
        // m_dot = I/(q/m) = 0.5e-3/5e5 = 1e-9 kg/s.
        assert_rel("flow", out.mass_flow_kg_s, 1e-9, REL_TOL_FORMULA);
        assert_rel(
            "flow fn",
            e.mass_flow_kg_s(0.5e-3).expect("valid"),
            1e-9,
            REL_TOL_FORMULA,
        );
        assert_eq!(out.emitted_current_a, polarity.kappa() * 0.5e-3);
        assert_eq!(out.v_eff_v, 1500.0);
        assert!(!out.cut_off);
    }
    // Craft at +800 V: positive ions see 2300 V, negative ones 700 V.
    let plus = e.output(Polarity::Positive, 0.5e-3, 800.0).expect("valid");
    let minus = e.output(Polarity::Negative, 0.5e-3, 800.0).expect("valid");
    assert_rel(
        "plus",
        plus.thrust_n,
        0.5e-3 * (2.0 * 2300.0 / 5e5f64).sqrt(),
        REL_TOL_FORMULA,
    );
    assert_rel("plus by hand", plus.thrust_n, 4.795_831_5e-5, 1e-7);
    assert_rel("minus by hand", minus.thrust_n, 2.645_751_3e-5, 1e-7);
    // docs/model.md: measured pairs lose 25-36 % at +-800 V, "in line with sqrt(V_eff/V_th)":
    // here 1 - sqrt(700/1500) = 31.7 %.
    let loss = 1.0 - minus.thrust_n / 3.872_983_346e-5;
    assert!((0.25..=0.36).contains(&loss), "loss {loss}");
}

#[test]
fn boosted_polarity_at_20_kv_and_cut_off_beam() {
    let e = demo_emitter();
    // docs/model.md section 12: ~150 uN for the boosted polarity at V_c = +20 kV.
    let boosted = e
        .output(Polarity::Positive, 0.5e-3, 20_000.0)
        .expect("valid");
    assert_eq!(boosted.v_eff_v, 21_500.0);
    // 0.5e-3 sqrt(2 * 21500 / 5e5) = 1.4662878e-4 N (calculator).
    assert_rel("boosted", boosted.thrust_n, 1.466_287_8e-4, 1e-7);
    assert!((1.4e-4..1.6e-4).contains(&boosted.thrust_n));
    // Negative ions on a +20 kV craft: V_eff = 1500 - 20000 < 0, the beam cannot escape.
    let slowed = e
        .output(Polarity::Negative, 0.5e-3, 20_000.0)
        .expect("valid");
    assert!(slowed.cut_off);
    assert_eq!(slowed.v_eff_v, -18_500.0);
    assert_eq!(
        (
            slowed.thrust_n,
            slowed.mass_flow_kg_s,
            slowed.emitted_current_a
        ),
        (0.0, 0.0, 0.0)
    );
    assert_eq!(slowed.force_body_n, Vector3::zeros());
    // V_eff exactly zero is cut off too.
    let stalled = e
        .output(Polarity::Positive, 0.5e-3, -1500.0)
        .expect("valid");
    assert!(stalled.cut_off && stalled.thrust_n == 0.0);
}

#[test]
fn thrust_coefficient_per_polarity() {
    let e = demo_emitter();
    for v_c in [-3000.0, -1500.0, -200.0, 0.0, 700.0, 1500.0, 20_000.0] {
        let plus = e
            .thrust_coefficient_n_per_a(Polarity::Positive, v_c)
            .expect("valid");
        let minus = e
            .thrust_coefficient_n_per_a(Polarity::Negative, v_c)
            .expect("valid");
        let want = |arg: f64| {
            if arg > 0.0 {
                (2.0 * arg / 5e5).sqrt()
            } else {
                0.0
            }
        };
        assert_eq!(plus, want(1500.0 + v_c), "c+ at {v_c}");
        assert_eq!(minus, want(1500.0 - v_c), "c- at {v_c}");
        // The output's thrust is I times the coefficient.
        let out = e.output(Polarity::Positive, 0.2e-3, v_c).expect("valid");
        assert_eq!(out.thrust_n, 0.2e-3 * plus);
    }
    assert!(matches!(
        e.thrust_coefficient_n_per_a(Polarity::Positive, f64::NAN),
        Err(ThrusterError::NonFinite(_))
    ));
}

#[test]
fn eq29_inverse_round_trips() {
    let e = demo_emitter();
    let limit_v = 20_000.0;
    for polarity in [Polarity::Positive, Polarity::Negative] {
        for current_a in [1e-5, 0.2e-3, 0.5e-3] {
            for v_c in [-1400.0, -300.0, 0.0, 1000.0, 1400.0] {
                let thrust = e.output(polarity, current_a, v_c).expect("valid").thrust_n;
                let back = e
                    .chaser_voltage_for_thrust_v(thrust, current_a, polarity, limit_v)
                    .expect("reachable");
                assert!(
                    (back - v_c).abs() <= 1e-9 * 1500.0,
                    "{polarity:?} {current_a} {v_c}: {back}"
                );
            }
        }
    }
    // Boosted thrust 1.4662878e-4 N at 0.5 mA needs V_c = +20 kV (positive) or -20 kV
    // (negative ions on a negative craft).
    let f = 0.5e-3 * (2.0 * 21_500.0 / 5e5f64).sqrt();
    let v = e
        .chaser_voltage_for_thrust_v(f, 0.5e-3, Polarity::Negative, 25_000.0)
        .expect("reachable");
    assert!((v + 20_000.0).abs() < 1e-8);
    assert!(matches!(
        e.chaser_voltage_for_thrust_v(f, 0.5e-3, Polarity::Positive, 10_000.0),
        Err(ThrusterError::VoltageOutOfRange { v_c_max_v, .. }) if v_c_max_v == 10_000.0
    ));
    assert!(matches!(
        e.chaser_voltage_for_thrust_v(f, 0.0, Polarity::Positive, limit_v),
        Err(ThrusterError::NonPositiveCurrent { .. })
    ));
    assert!(matches!(
        e.chaser_voltage_for_thrust_v(f, 1e-3, Polarity::Positive, limit_v),
        Err(ThrusterError::CurrentOutOfRange { .. })
    ));
    assert!(matches!(
        e.chaser_voltage_for_thrust_v(0.0, 0.5e-3, Polarity::Positive, limit_v),
        Err(ThrusterError::NonPositiveThrust { .. })
    ));
    assert!(matches!(
        e.chaser_voltage_for_thrust_v(f, 0.5e-3, Polarity::Positive, 0.0),
        Err(ThrusterError::NonPositiveVoltageLimit { .. })
    ));
    assert!(matches!(
        e.chaser_voltage_for_thrust_v(f64::NAN, 0.5e-3, Polarity::Positive, limit_v),
        Err(ThrusterError::NonFinite(_))
    ));
}

#[test]
fn invalid_currents_and_emitters_are_typed_errors() {
    let e = demo_emitter();
    for bad in [-1e-6, 0.6e-3] {
        assert!(matches!(
            e.output(Polarity::Positive, bad, 0.0),
            Err(ThrusterError::CurrentOutOfRange { .. })
        ));
        assert!(matches!(
            e.mass_flow_kg_s(bad),
            Err(ThrusterError::CurrentOutOfRange { .. })
        ));
    }
    assert!(matches!(
        e.output(Polarity::Positive, f64::NAN, 0.0),
        Err(ThrusterError::NonFinite(_))
    ));
    assert!(matches!(
        e.output(Polarity::Positive, 1e-4, f64::NAN),
        Err(ThrusterError::NonFinite(_))
    ));
    assert_eq!(
        e.check_current(0.6e-3).unwrap_err().to_string(),
        "emitter current I = 0.0006 A must lie in [0, 0.0005] A"
    );
    // Limits are inclusive.
    assert!(
        e.output(Polarity::Negative, 0.0, 0.0).is_ok()
            && e.output(Polarity::Negative, 0.5e-3, 0.0).is_ok()
    );

    assert!(matches!(
        Electrospray::try_new(Vector3::new(2.0, 0.0, 0.0), 1e-3, 1500.0, 5e5),
        Err(ThrusterError::DirectionNotUnit { norm }) if norm == 2.0
    ));
    assert!(matches!(
        Electrospray::try_new(Vector3::zeros(), 1e-3, 1500.0, 5e5),
        Err(ThrusterError::DirectionNotUnit { .. })
    ));
    let nearly = Electrospray::try_new(Vector3::new(0.0, 1.0 + 5e-10, 0.0), 1e-3, 1500.0, 5e5)
        .expect("within 1e-9");
    assert_eq!(nearly.direction_body(), Vector3::y());
    assert!(matches!(
        Electrospray::try_new(Vector3::x(), 0.0, 1500.0, 5e5),
        Err(ThrusterError::NonPositiveMaxCurrent { .. })
    ));
    assert!(matches!(
        Electrospray::try_new(Vector3::x(), 1e-3, -1.0, 5e5),
        Err(ThrusterError::NonPositiveExtractionVoltage { .. })
    ));
    assert!(matches!(
        Electrospray::try_new(Vector3::x(), 1e-3, 1500.0, 0.0),
        Err(ThrusterError::NonPositiveSpecificCharge { .. })
    ));
    assert!(matches!(
        Electrospray::try_new(Vector3::x(), f64::NAN, 1500.0, 5e5),
        Err(ThrusterError::NonFinite(_))
    ));
}

#[test]
fn net_current_and_six_axis_layout() {
    // kappa I: +0.3 - 0.1 + 0.05 = +0.25 mA.
    let net = net_emitted_current_a(&[
        (Polarity::Positive, 0.3e-3),
        (Polarity::Negative, 0.1e-3),
        (Polarity::Positive, 0.05e-3),
    ])
    .expect("valid");
    assert!((net - 0.25e-3).abs() < 1e-18);
    assert_eq!(net_emitted_current_a(&[]).expect("valid"), 0.0);
    assert!(matches!(
        net_emitted_current_a(&[(Polarity::Positive, -1e-4)]),
        Err(ThrusterError::CurrentOutOfRange { .. })
    ));
    let six = Electrospray::six_axis(0.5e-3, 1500.0, 5e5).expect("valid");
    let sum: Vector3<f64> = six.iter().map(Electrospray::direction_body).sum();
    assert_eq!(sum, Vector3::zeros());
    assert_eq!(six[2].direction_body(), Vector3::y());
    assert_eq!(six[5].direction_body(), -Vector3::z());
}
