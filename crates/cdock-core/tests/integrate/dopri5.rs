//! DOPRI5: accuracy and conservation, exact landing, reset.

use crate::common::*;

#[test]
fn dopri5_follows_the_harmonic_oscillator() {
    let y0 = Vector2::new(1.0, 0.5);
    for rtol in [1e-6, 1e-9, 1e-12] {
        let settings = AdaptiveSettings {
            rtol,
            atol: AbsTol::Scalar(rtol),
            ..AdaptiveSettings::default()
        };
        let t1 = 20.0; // about 6.4 periods
        let (y, stats) = integrate_adaptive(&mut oscillator, 0.0, &y0, t1, &settings).unwrap();
        let exact = oscillator_exact(0.0, &y0, t1);
        let err = (y - exact).norm();
        // Global error: at most a small multiple of rtol per period.
        assert!(err < 50.0 * rtol, "rtol {rtol}: error {err}");
        let energy = |y: &Vector2<f64>| 0.5 * (y.y * y.y + W * W * y.x * y.x);
        let rel_energy = (energy(&y) / energy(&y0) - 1.0).abs();
        assert!(
            rel_energy < 50.0 * rtol,
            "rtol {rtol}: energy drift {rel_energy}"
        );
        assert!(stats.accepted_steps > 0);
        assert_eq!(
            stats.rhs_evaluations,
            2 + 6 * (stats.accepted_steps + stats.rejected_steps)
        );
        eprintln!("oscillator rtol {rtol:e}: error {err:.3e}, energy {rel_energy:.3e}, {stats:?}");
    }
}

#[test]
fn dopri5_matches_analytic_kepler_over_ten_periods() {
    let rtol = 1e-12;
    let periods = 10.0;
    let m0 = 0.4;
    let y0 = ORBIT.state(m0);
    let t1 = periods * ORBIT.period();
    let (y, stats) =
        integrate_adaptive(&mut two_body, 0.0, &y0, t1, &kepler_settings(rtol)).unwrap();
    let exact = ORBIT.state(m0 + ORBIT.mean_motion() * t1);
    let pos_err = position_error(&y, &exact);
    // DOPRI5's global error on an e = 0.5 orbit grows to ~100 rtol a per period (mostly
    // along-track): 7.5e-3 m here. scipy's RK45 (the same method) gives 1.6e-2 m on the
    // same orbit from periapsis and DOP853 1.2e-2 m: 1e-3 m needs rtol ~ 3e-14.
    let tol_m = 150.0 * rtol * periods * ORBIT.a;
    assert!(pos_err < tol_m, "position error {pos_err} m > {tol_m} m");

    // Energy and angular momentum: like the position, their relative drift grows by a
    // small multiple of rtol per period (measured: 1.7 rtol and 0.7 rtol per period).
    let drift_tol = 10.0 * rtol * periods;
    let e0 = Kepler::energy(&y0);
    let de = (Kepler::energy(&y) / e0 - 1.0).abs();
    let h0 = Kepler::angular_momentum(&y0);
    let dh = (Kepler::angular_momentum(&y) - h0).norm() / h0.norm();
    assert!(de < drift_tol, "relative energy drift {de} > {drift_tol}");
    assert!(
        dh < drift_tol,
        "relative angular momentum drift {dh} > {drift_tol}"
    );
    eprintln!(
        "Kepler e=0.5, 10 periods, rtol 1e-12: position error {pos_err:.3e} m, energy {de:.3e}, \
         angular momentum {dh:.3e}, {stats:?}"
    );
}

#[test]
fn dopri5_reproduces_scipy_rk45_step_for_step() {
    // Reference: scipy 1.17.1 `solve_ivp(f, (0, 10 P), y0, method="RK45", rtol, atol)`
    // on this orbit (a = 7000 km, e = 0.5, planar, started at periapsis, atol 1e-6 m and
    // 1e-9 m/s). scipy's RK45 is DOPRI5 with the plain controller (beta = 0), safety 0.9,
    // factors [0.2, 10] and Hairer's initial step: the same algorithm, written
    // independently. Columns: rtol, RHS evaluations, |r(10 P) - r(0)| in m.
    const SCIPY: [(f64, u64, f64); 3] = [
        (1e-10, 13_562, 1.174_294_122_207_181_9),
        (1e-11, 20_510, 0.125_152_019_630_958_5),
        (1e-12, 29_876, 0.015_704_030_763_778_427),
    ];
    let (a, e) = (7_000e3_f64, 0.5);
    let r_p = a * (1.0 - e);
    let y0 = Vector6::new(r_p, 0.0, 0.0, 0.0, (MU * (1.0 + e) / r_p).sqrt(), 0.0);
    let t1 = 10.0 * 2.0 * PI * (a.powi(3) / MU).sqrt();
    for (rtol, evaluations, err_m) in SCIPY {
        let settings = AdaptiveSettings {
            beta: 0.0,
            ..kepler_settings(rtol)
        };
        let (y, stats) = integrate_adaptive(&mut two_body, 0.0, &y0, t1, &settings).unwrap();
        assert_eq!(stats.rhs_evaluations, evaluations, "rtol {rtol}");
        let err = position_error(&y, &y0);
        assert!(
            (err / err_m - 1.0).abs() < 1e-3,
            "rtol {rtol}: {err} m vs scipy {err_m} m"
        );
    }
}

#[test]
fn dopri5_integrates_backward_and_returns_to_the_start() {
    let y0 = Vector2::new(0.3, -1.0);
    let settings = AdaptiveSettings::<2>::default();
    let (y, _) = integrate_adaptive(&mut oscillator, 5.0, &y0, -3.0, &settings).unwrap();
    let exact = oscillator_exact(5.0, &y0, -3.0);
    assert!(
        (y - exact).norm() < 1e-7,
        "backward error {}",
        (y - exact).norm()
    );

    // Kepler: one period forward, then back to the start.
    let k0 = ORBIT.state(1.0);
    let settings = kepler_settings(1e-12);
    let t1 = 0.37 * ORBIT.period();
    let (k1, _) = integrate_adaptive(&mut two_body, 0.0, &k0, t1, &settings).unwrap();
    let (back, _) = integrate_adaptive(&mut two_body, t1, &k1, 0.0, &settings).unwrap();
    assert!(
        position_error(&back, &k0) < 1e-4,
        "{}",
        position_error(&back, &k0)
    );
}

#[test]
fn dopri5_lands_exactly_on_the_end_time() {
    let y0 = Vector2::new(1.0, 0.0);
    let settings = AdaptiveSettings::<2>::default();
    for t1 in [0.1, 1.0 / 3.0, 7.123_456_789, 1e-9, -2.2] {
        let mut stepper = Dopri5::new(&mut oscillator, 0.0, &y0, settings).unwrap();
        let mut last_end = 0.0;
        while stepper.t_s() != t1 {
            let dense = stepper.step(&mut oscillator, t1).unwrap();
            // Never beyond t1.
            assert!((dense.t_end_s() - t1) * t1.signum() <= 0.0);
            last_end = dense.t_end_s();
        }
        assert_eq!(last_end.to_bits(), t1.to_bits());
        assert_eq!(stepper.t_s().to_bits(), t1.to_bits());
        let exact = oscillator_exact(0.0, &y0, t1);
        assert!((stepper.y() - exact).norm() < 1e-7);
        // The same through integrate_adaptive, and t1 == t0 is a no-op.
        let (y, _) = integrate_adaptive(&mut oscillator, 0.0, &y0, t1, &settings).unwrap();
        assert_eq!(y, stepper.y());
    }
    let (y, stats) = integrate_adaptive(&mut oscillator, 2.0, &y0, 2.0, &settings).unwrap();
    assert_eq!((y, stats.accepted_steps), (y0, 0));
}

#[test]
fn dopri5_reset_after_an_impulse() {
    let y0 = Vector2::new(1.0, 0.0);
    let settings = AdaptiveSettings {
        rtol: 1e-11,
        atol: AbsTol::Scalar(1e-12),
        h_max_s: 0.25,
        ..AdaptiveSettings::default()
    };
    let mut stepper = Dopri5::new(&mut oscillator, 0.0, &y0, settings).unwrap();
    let t_kick = 1.3;
    stepper.advance_to(&mut oscillator, t_kick).unwrap();
    let kicked = stepper.y() + Vector2::new(0.0, 0.75);
    stepper.reset(&mut oscillator, t_kick, &kicked).unwrap();
    assert_eq!((stepper.t_s(), stepper.y()), (t_kick, kicked));
    assert_eq!(stepper.settings(), &settings);
    stepper.advance_to(&mut oscillator, 6.0).unwrap();
    let at_kick = oscillator_exact(0.0, &y0, t_kick) + Vector2::new(0.0, 0.75);
    let exact = oscillator_exact(t_kick, &at_kick, 6.0);
    // The global error of rtol = 1e-11 over these two periods: measured 1.3e-11 (the
    // oscillator above: about 20 rtol over six periods); to ten rtol.
    assert!(
        (stepper.y() - exact).norm() < 1e-10,
        "{}",
        (stepper.y() - exact).norm()
    );
    // Without the impulse the answer would differ by O(0.75 / W).
    assert!((oscillator_exact(0.0, &y0, 6.0) - exact).norm() > 0.1);
    // Cumulative statistics survive the reset; the settings still apply (h_max).
    assert!(stepper.stats().accepted_steps >= (6.0 / 0.25) as u64);
}
