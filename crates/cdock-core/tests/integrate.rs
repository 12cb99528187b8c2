//! Tests of the integrators: convergence order, conservation and analytic Kepler motion,
//! exact landing, reset, dense output, event location and every error path.

use cdock_core::Error;
use cdock_core::integrate::{
    AbsTol, AdaptiveSettings, Dopri5, EventDirection, EventSettings, IntegrateError, find_event,
    find_events, integrate_adaptive, rk4_integrate, rk4_step,
};
use cdock_core::orbit::OrbitError;
use core::f64::consts::PI;
use nalgebra::{SVector, Vector1, Vector2, Vector3, Vector6};

const MU: f64 = 3.986_004_418e14;

/// Which error variant a case expects.
type Expect = fn(&IntegrateError) -> bool;

type Rhs<const N: usize> = fn(f64, &SVector<f64, N>) -> Result<SVector<f64, N>, Error>;

/// y' = -y.
fn decay(_t: f64, y: &Vector1<f64>) -> Result<Vector1<f64>, Error> {
    Ok(-y)
}

/// Harmonic oscillator x'' = -W^2 x as (x, v).
const W: f64 = 2.0;
fn oscillator(_t: f64, y: &Vector2<f64>) -> Result<Vector2<f64>, Error> {
    Ok(Vector2::new(y.y, -W * W * y.x))
}

/// Exact oscillator state at `t` from `(x0, v0)` at `t0`.
fn oscillator_exact(t0: f64, y0: &Vector2<f64>, t: f64) -> Vector2<f64> {
    let (s, c) = (W * (t - t0)).sin_cos();
    Vector2::new(y0.x * c + y0.y / W * s, -y0.x * W * s + y0.y * c)
}

/// Cartesian two-body motion (r, v) in m, m/s.
fn two_body(_t: f64, y: &Vector6<f64>) -> Result<Vector6<f64>, Error> {
    let r = Vector3::new(y[0], y[1], y[2]);
    let a = -MU / r.norm().powi(3) * r;
    Ok(Vector6::new(y[3], y[4], y[5], a.x, a.y, a.z))
}

/// A Kepler orbit: semi-major axis, eccentricity, inclination (about ECI x, so the node
/// line is x) and argument of periapsis.
struct Kepler {
    a: f64,
    e: f64,
    i: f64,
    w: f64,
}

impl Kepler {
    fn mean_motion(&self) -> f64 {
        (MU / self.a.powi(3)).sqrt()
    }

    fn period(&self) -> f64 {
        2.0 * PI / self.mean_motion()
    }

    /// Eccentric anomaly from mean anomaly by Newton's method.
    fn eccentric_anomaly(&self, m: f64) -> f64 {
        let mut ea = if self.e < 0.8 { m } else { PI };
        for _ in 0..50 {
            let d = (ea - self.e * ea.sin() - m) / (1.0 - self.e * ea.cos());
            ea -= d;
            if d.abs() < 1e-15 {
                break;
            }
        }
        ea
    }

    /// Mean anomaly at true anomaly `nu`.
    fn mean_anomaly_at(&self, nu: f64) -> f64 {
        let ea = 2.0 * (((1.0 - self.e) / (1.0 + self.e)).sqrt() * (nu / 2.0).tan()).atan();
        ea - self.e * ea.sin()
    }

    /// ECI state at mean anomaly `m`.
    fn state(&self, m: f64) -> Vector6<f64> {
        let ea = self.eccentric_anomaly(m);
        let (s, c) = ea.sin_cos();
        let b = self.a * (1.0 - self.e * self.e).sqrt();
        let edot = self.mean_motion() / (1.0 - self.e * c);
        let r_pf = Vector3::new(self.a * (c - self.e), b * s, 0.0);
        let v_pf = Vector3::new(-self.a * s * edot, b * c * edot, 0.0);
        let rot = nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), self.i)
            * nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), self.w);
        let (r, v) = (rot * r_pf, rot * v_pf);
        Vector6::new(r.x, r.y, r.z, v.x, v.y, v.z)
    }

    fn energy(y: &Vector6<f64>) -> f64 {
        let r = Vector3::new(y[0], y[1], y[2]);
        let v = Vector3::new(y[3], y[4], y[5]);
        0.5 * v.norm_squared() - MU / r.norm()
    }

    fn angular_momentum(y: &Vector6<f64>) -> Vector3<f64> {
        Vector3::new(y[0], y[1], y[2]).cross(&Vector3::new(y[3], y[4], y[5]))
    }
}

const ORBIT: Kepler = Kepler {
    a: 7_000e3,
    e: 0.5,
    i: 0.3,
    w: 0.7,
};

/// Tight settings for Kepler orbits in m and m/s.
fn kepler_settings(rtol: f64) -> AdaptiveSettings<6> {
    AdaptiveSettings {
        rtol,
        atol: AbsTol::PerComponent(Vector6::new(1e-6, 1e-6, 1e-6, 1e-9, 1e-9, 1e-9)),
        ..AdaptiveSettings::default()
    }
}

fn position_error(a: &Vector6<f64>, b: &Vector6<f64>) -> f64 {
    (a.fixed_rows::<3>(0) - b.fixed_rows::<3>(0)).norm()
}

// ---------------------------------------------------------------------------------------
// RK4

#[test]
fn rk4_converges_with_order_four_on_decay() {
    let y0 = Vector1::new(1.0);
    let t1: f64 = 2.0;
    let exact = (-t1).exp();
    let errors: Vec<f64> = [10u32, 20, 40, 80]
        .iter()
        .map(|&n| (rk4_integrate(&mut decay, 0.0, &y0, t1, n).unwrap().x - exact).abs())
        .collect();
    for pair in errors.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!(
            (14.0..18.0).contains(&ratio),
            "error ratio {ratio} when halving h, expected ~16 (errors {errors:?})"
        );
    }
}

#[test]
fn rk4_is_exact_on_cubic_polynomials() {
    // y' = 3t^2 - 4t + 1 has the cubic solution y = t^3 - 2t^2 + t + y0.
    let mut f = |t: f64, _y: &Vector1<f64>| -> Result<Vector1<f64>, Error> {
        Ok(Vector1::new(3.0 * t * t - 4.0 * t + 1.0))
    };
    let cubic = |t: f64| t * t * t - 2.0 * t * t + t + 0.5;
    let y = rk4_integrate(&mut f, -1.0, &Vector1::new(cubic(-1.0)), 2.5, 3).unwrap();
    assert!(
        (y.x - cubic(2.5)).abs() < 1e-13,
        "{} vs {}",
        y.x,
        cubic(2.5)
    );

    // A linear system with a cubic solution: x' = v, v' = 6t - 2 (x = t^3 - t^2 + 2t + 1).
    let mut g = |t: f64, y: &Vector2<f64>| -> Result<Vector2<f64>, Error> {
        Ok(Vector2::new(y.y, 6.0 * t - 2.0))
    };
    let x = |t: f64| t * t * t - t * t + 2.0 * t + 1.0;
    let v = |t: f64| 3.0 * t * t - 2.0 * t + 2.0;
    let y0 = Vector2::new(x(0.3), v(0.3));
    let y = rk4_integrate(&mut g, 0.3, &y0, 4.1, 2).unwrap();
    assert!((y.x - x(4.1)).abs() < 1e-12 && (y.y - v(4.1)).abs() < 1e-12);
    // Backward as well, with one step.
    let y = rk4_integrate(&mut g, 4.1, &Vector2::new(x(4.1), v(4.1)), 0.3, 1).unwrap();
    assert!((y.x - x(0.3)).abs() < 1e-12 && (y.y - v(0.3)).abs() < 1e-12);
}

#[test]
fn rk4_rejects_bad_input_and_propagates_rhs_errors() {
    let y0 = Vector1::new(1.0);
    assert!(matches!(
        rk4_integrate(&mut decay, 0.0, &y0, 1.0, 0),
        Err(Error::Integrate(IntegrateError::ZeroSteps))
    ));
    assert!(matches!(
        rk4_integrate(&mut decay, 0.0, &y0, f64::NAN, 4),
        Err(Error::Integrate(IntegrateError::NonFiniteTime { .. }))
    ));
    assert!(matches!(
        rk4_step(&mut decay, 0.0, &Vector1::new(f64::INFINITY), 0.1),
        Err(Error::Integrate(IntegrateError::NonFiniteState {
            index: 0,
            ..
        }))
    ));
    let mut nan_rhs = |_t: f64, _y: &Vector1<f64>| Ok(Vector1::new(f64::NAN));
    assert!(matches!(
        rk4_step(&mut nan_rhs, 0.0, &y0, 0.1),
        Err(Error::Integrate(IntegrateError::NonFiniteDerivative {
            index: 0,
            ..
        }))
    ));
    let rejected = Error::Orbit(OrbitError::NotClosed { e: 1.5 });
    let mut failing =
        |_t: f64, _y: &Vector1<f64>| -> Result<Vector1<f64>, Error> { Err(rejected.clone()) };
    assert_eq!(rk4_step(&mut failing, 0.0, &y0, 0.1), Err(rejected));
}

// ---------------------------------------------------------------------------------------
// DOPRI5: accuracy and conservation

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
    assert!(
        (stepper.y() - exact).norm() < 1e-9,
        "{}",
        (stepper.y() - exact).norm()
    );
    // Without the impulse the answer would differ by O(0.75 / W).
    assert!((oscillator_exact(0.0, &y0, 6.0) - exact).norm() > 0.1);
    // Cumulative statistics survive the reset; the settings still apply (h_max).
    assert!(stepper.stats().accepted_steps >= (6.0 / 0.25) as u64);
}

// ---------------------------------------------------------------------------------------
// DOPRI5: errors

#[test]
fn dopri5_rejects_invalid_settings() {
    let base = AdaptiveSettings::<2>::default();
    let cases: Vec<(AdaptiveSettings<2>, Expect)> = vec![
        (AdaptiveSettings { rtol: 0.0, ..base }, |e| {
            matches!(e, IntegrateError::InvalidRelTol { .. })
        }),
        (
            AdaptiveSettings {
                rtol: -1e-6,
                ..base
            },
            |e| matches!(e, IntegrateError::InvalidRelTol { .. }),
        ),
        (
            AdaptiveSettings {
                rtol: f64::NAN,
                ..base
            },
            |e| matches!(e, IntegrateError::InvalidRelTol { .. }),
        ),
        (
            AdaptiveSettings {
                atol: AbsTol::Scalar(0.0),
                ..base
            },
            |e| matches!(e, IntegrateError::InvalidAbsTol { .. }),
        ),
        (
            AdaptiveSettings {
                atol: AbsTol::PerComponent(Vector2::new(1e-9, -1.0)),
                ..base
            },
            |e| matches!(e, IntegrateError::InvalidAbsTol { index: 1, .. }),
        ),
        (
            AdaptiveSettings {
                h_initial_s: -1.0,
                ..base
            },
            |e| matches!(e, IntegrateError::InvalidInitialStep { .. }),
        ),
        (
            AdaptiveSettings {
                h_min_s: 2.0,
                h_max_s: 1.0,
                ..base
            },
            |e| matches!(e, IntegrateError::InvalidStepBounds { .. }),
        ),
        (
            AdaptiveSettings {
                h_max_s: 0.0,
                ..base
            },
            |e| matches!(e, IntegrateError::InvalidStepBounds { .. }),
        ),
        (
            AdaptiveSettings {
                max_steps: 0,
                ..base
            },
            |e| matches!(e, IntegrateError::ZeroMaxSteps),
        ),
        (
            AdaptiveSettings {
                safety: 1.0,
                ..base
            },
            |e| matches!(e, IntegrateError::InvalidSafety { .. }),
        ),
        (
            AdaptiveSettings {
                factor_min: 1.5,
                ..base
            },
            |e| matches!(e, IntegrateError::InvalidStepFactors { .. }),
        ),
        (
            AdaptiveSettings {
                factor_max: f64::INFINITY,
                ..base
            },
            |e| matches!(e, IntegrateError::InvalidStepFactors { .. }),
        ),
        (AdaptiveSettings { beta: 0.5, ..base }, |e| {
            matches!(e, IntegrateError::InvalidBeta { .. })
        }),
    ];
    let y0 = Vector2::new(1.0, 0.0);
    for (settings, is_expected) in cases {
        let err = integrate_adaptive(&mut oscillator, 0.0, &y0, 1.0, &settings).unwrap_err();
        match &err {
            Error::Integrate(e) => assert!(is_expected(e), "unexpected {e} for {settings:?}"),
            other => panic!("unexpected error {other}"),
        }
        assert!(!err.to_string().is_empty());
    }
    assert!(base.validate().is_ok());
}

#[test]
fn dopri5_propagates_rhs_errors_and_rejects_non_finite_values() {
    let settings = AdaptiveSettings::<2>::default();
    let y0 = Vector2::new(1.0, 0.0);
    // The dynamics reject states past x < 0 (as an orbit model rejects e >= 1).
    let rejected = Error::Orbit(OrbitError::NotClosed { e: 1.2 });
    let mut picky = |t: f64, y: &Vector2<f64>| {
        if y.x < 0.0 {
            Err(rejected.clone())
        } else {
            oscillator(t, y)
        }
    };
    assert_eq!(
        integrate_adaptive(&mut picky, 0.0, &y0, 3.0, &settings).unwrap_err(),
        rejected
    );
    // A derivative that turns NaN at t > 0.5.
    let mut nan_later = |t: f64, y: &Vector2<f64>| {
        if t > 0.5 {
            Ok(Vector2::new(f64::NAN, 0.0))
        } else {
            oscillator(t, y)
        }
    };
    let err = integrate_adaptive(&mut nan_later, 0.0, &y0, 1.0, &settings).unwrap_err();
    assert!(
        matches!(err, Error::Integrate(IntegrateError::NonFiniteDerivative { index: 0, t_s, .. }) if t_s > 0.5),
        "{err:?}"
    );
    assert!(matches!(
        integrate_adaptive(
            &mut oscillator,
            0.0,
            &Vector2::new(f64::NAN, 0.0),
            1.0,
            &settings
        ),
        Err(Error::Integrate(IntegrateError::NonFiniteState {
            index: 0,
            ..
        }))
    ));
    for bad in [f64::NAN, f64::INFINITY] {
        assert!(matches!(
            integrate_adaptive(&mut oscillator, 0.0, &y0, bad, &settings),
            Err(Error::Integrate(IntegrateError::NonFiniteTime { .. }))
        ));
    }
    // The stepper refuses an empty step and keeps its point after an error.
    let mut stepper = Dopri5::new(&mut oscillator, 0.0, &y0, settings).unwrap();
    assert!(matches!(
        stepper.step(&mut oscillator, 0.0),
        Err(Error::Integrate(IntegrateError::EmptyInterval { .. }))
    ));
    assert!(stepper.step(&mut nan_later, 10.0).is_ok());
    let before = (stepper.t_s(), stepper.y());
    assert!(stepper.advance_to(&mut nan_later, 10.0).is_err());
    assert!(stepper.t_s() >= before.0 && stepper.t_s() <= 0.5 + 1e-12);
}

#[test]
fn dopri5_reports_step_budget_and_step_size_underflow() {
    let y0 = Vector2::new(1.0, 0.0);
    let settings = AdaptiveSettings {
        max_steps: 10,
        ..AdaptiveSettings::default()
    };
    assert!(matches!(
        integrate_adaptive(&mut oscillator, 0.0, &y0, 100.0, &settings),
        Err(Error::Integrate(IntegrateError::MaxStepsExceeded {
            max_steps: 10,
            ..
        }))
    ));
    // y' = 1/(1 - t) blows up at t = 1: the error control drives h to h_min.
    let mut blow_up = |t: f64, _y: &Vector1<f64>| Ok(Vector1::new(1.0 / (1.0 - t)));
    let settings = AdaptiveSettings {
        h_min_s: 1e-6,
        ..AdaptiveSettings::default()
    };
    let err =
        integrate_adaptive(&mut blow_up, 0.0, &Vector1::new(0.0), 2.0, &settings).unwrap_err();
    assert!(
        matches!(err, Error::Integrate(IntegrateError::StepSizeUnderflow { t_s, .. }) if t_s < 1.0 && t_s > 0.99),
        "{err:?}"
    );
}

// ---------------------------------------------------------------------------------------
// Dense output and events

#[test]
fn dense_output_is_fourth_order_inside_a_step() {
    // One step of fixed size h on the oscillator from an exact state: with loose
    // tolerances the first step is accepted at h_initial. The interpolant's local error
    // at interior points is O(h^5): halving h divides it by ~32.
    let y0 = Vector2::new(1.0, 0.3);
    let mut previous: Option<[f64; 3]> = None;
    for h in [0.1, 0.05, 0.025, 0.0125] {
        let settings = AdaptiveSettings {
            rtol: 0.5,
            atol: AbsTol::Scalar(10.0),
            h_initial_s: h,
            ..AdaptiveSettings::default()
        };
        let mut stepper = Dopri5::new(&mut oscillator, 0.0, &y0, settings).unwrap();
        let dense = stepper.step(&mut oscillator, 10.0).unwrap();
        assert_eq!(dense.t_end_s(), h);
        let errors = [0.25, 0.5, 0.75].map(|theta| {
            let t = theta * h;
            (dense.eval(t).unwrap() - oscillator_exact(0.0, &y0, t)).norm()
        });
        if let Some(prev) = previous {
            for (p, e) in prev.iter().zip(errors.iter()) {
                let ratio = p / e;
                assert!(
                    (28.0..36.0).contains(&ratio),
                    "interpolant error ratio {ratio}"
                );
            }
        }
        previous = Some(errors);
        assert_eq!(dense.eval(0.0).unwrap(), y0);
        assert_eq!(dense.eval(h).unwrap(), stepper.y());
        assert!(matches!(
            dense.eval(1.5 * h),
            Err(IntegrateError::OutsideStep { .. })
        ));
    }
}

#[test]
fn dense_output_agrees_with_a_tight_integration_inside_adaptive_steps() {
    // Over one period of the e = 0.5 orbit at rtol 1e-9, compare the dense output at
    // interior points of every step with a tight (rtol 1e-13) integration started from
    // the same step's initial state: the difference is the interpolant's own error,
    // without the global error carried in from earlier steps.
    let rtol = 1e-9;
    let y0 = ORBIT.state(0.2);
    let t_end = ORBIT.period();
    let tight = kepler_settings(1e-13);
    let mut loose = Dopri5::new(&mut two_body, 0.0, &y0, kepler_settings(rtol)).unwrap();
    let (mut worst_interior, mut worst_end) = (0.0_f64, 0.0_f64);
    while loose.t_s() < t_end {
        let dense = loose.step(&mut two_body, t_end).unwrap();
        let (t_a, t_b) = (dense.t_start_s(), dense.t_end_s());
        for theta in [0.25, 0.5, 0.75, 1.0] {
            let t = if theta == 1.0 {
                t_b
            } else {
                t_a + theta * (t_b - t_a)
            };
            let (reference, _) =
                integrate_adaptive(&mut two_body, t_a, &dense.y_start(), t, &tight).unwrap();
            let err = position_error(&dense.eval(t).unwrap(), &reference);
            if theta == 1.0 {
                worst_end = worst_end.max(err);
            } else {
                worst_interior = worst_interior.max(err);
            }
        }
    }
    // The local error of a step is controlled to ~rtol |y|; the 4th-order interpolant's
    // error inside the step is of the same order (Hairer-Norsett-Wanner II.6).
    let r_max = ORBIT.a * (1.0 + ORBIT.e);
    assert!(
        worst_end < rtol * r_max,
        "step-end local error {worst_end} m"
    );
    assert!(
        worst_interior < 10.0 * rtol * r_max,
        "interior {worst_interior} m vs local step error {worst_end} m"
    );
    eprintln!(
        "dense output, rtol 1e-9, one period: worst interior error {worst_interior:.3e} m, \
         worst step-end local error {worst_end:.3e} m, rtol*r_max = {:.3e} m",
        rtol * r_max
    );
}

#[test]
fn event_location_finds_the_analytic_node_crossing() {
    // The orbit is inclined about ECI x with argument of periapsis w: y = 0 where the
    // argument of latitude w + nu is 0 or pi. Start at m0 and look for the descending
    // crossing (y from + to -), at nu = pi - w.
    let m0 = 0.1;
    let y0 = ORBIT.state(m0);
    let n = ORBIT.mean_motion();
    let m_cross = ORBIT.mean_anomaly_at(PI - ORBIT.w);
    let t_cross = (m_cross - m0).rem_euclid(2.0 * PI) / n;
    let mut stepper = Dopri5::new(&mut two_body, 0.0, &y0, kepler_settings(1e-12)).unwrap();
    let settings = EventSettings {
        time_tol_s: 1e-9,
        direction: EventDirection::Falling,
        ..EventSettings::default()
    };
    let mut g = |_t: f64, y: &Vector6<f64>| -> Result<f64, Error> { Ok(y[1]) };
    let t_end = 2.0 * ORBIT.period();
    let event = loop {
        assert!(stepper.t_s() < t_end, "no crossing found");
        let dense = stepper.step(&mut two_body, t_end).unwrap();
        if let Some(event) = find_event(&dense, &mut g, &settings).unwrap() {
            break event;
        }
    };
    assert!(!event.rising);
    let dt = (event.t_s - t_cross).abs();
    assert!(
        dt < 1e-6,
        "event at {} s, analytic {} s, |dt| = {dt} s",
        event.t_s,
        t_cross
    );
    assert!(event.y[1].abs() < 1e-3, "y at event {} m", event.y[1]);
    eprintln!("node crossing: |t_event - t_analytic| = {dt:.3e} s");

    // Rising-only search skips that crossing and finds the ascending one half an orbit on.
    let m_asc = ORBIT.mean_anomaly_at(-ORBIT.w);
    let t_asc = (m_asc - m0).rem_euclid(2.0 * PI) / n;
    let mut stepper = Dopri5::new(&mut two_body, 0.0, &y0, kepler_settings(1e-12)).unwrap();
    let rising = EventSettings {
        direction: EventDirection::Rising,
        ..settings
    };
    let event = loop {
        let dense = stepper.step(&mut two_body, t_end).unwrap();
        if let Some(event) = find_event(&dense, &mut g, &rising).unwrap() {
            break event;
        }
    };
    assert!(event.rising && (event.t_s - t_asc).abs() < 1e-6);
}

#[test]
fn events_sampled_together_are_those_found_one_by_one() {
    // Three functions over two orbits: the node (y = 0, crosses twice an orbit), x - 3000 km
    // (crosses twice an orbit, at other times) and |r| (never zero). Each component of
    // find_events must be find_event on that function alone, with the start values
    // evaluated or handed over from the previous step's end.
    let y0 = ORBIT.state(0.1);
    let mut stepper = Dopri5::new(&mut two_body, 0.0, &y0, kepler_settings(1e-10)).unwrap();
    let mut g = |_t: f64, y: &Vector6<f64>| -> Result<[f64; 3], Error> {
        Ok([y[1], y[0] - 3_000e3, y.fixed_rows::<3>(0).norm()])
    };
    let t_end = 2.0 * ORBIT.period();
    for direction in [
        EventDirection::Any,
        EventDirection::Rising,
        EventDirection::Falling,
    ] {
        let settings = EventSettings {
            direction,
            ..EventSettings::default()
        };
        let mut stepper = stepper;
        let mut carried = None;
        let mut crossings = [0; 3];
        while stepper.t_s() < t_end {
            let dense = stepper.step(&mut two_body, t_end).unwrap();
            let together = find_events(&dense, &mut g, None, &settings).unwrap();
            let handed_over = find_events(&dense, &mut g, carried, &settings).unwrap();
            assert_eq!(together, handed_over);
            for (i, first) in together.first.iter().enumerate() {
                let mut alone =
                    |t: f64, y: &Vector6<f64>| -> Result<f64, Error> { Ok(g(t, y)?[i]) };
                assert_eq!(*first, find_event(&dense, &mut alone, &settings).unwrap());
                crossings[i] += usize::from(first.is_some());
            }
            match together.g_end {
                Some(end) => {
                    assert!(together.first.iter().all(Option::is_none));
                    assert_eq!(end, g(dense.t_end_s(), &dense.y_end()).unwrap());
                }
                None => assert!(together.first.iter().any(Option::is_some)),
            }
            carried = together.g_end;
        }
        // Two node and two x crossings per orbit in either direction, none of |r|.
        let per_direction = if direction == EventDirection::Any {
            4
        } else {
            2
        };
        assert_eq!(
            crossings,
            [per_direction, per_direction, 0],
            "{direction:?}"
        );
    }
    let dense = stepper.step(&mut two_body, t_end).unwrap();
    // A non-finite value is an error for a function searched for.
    let mut nan = |_t: f64, y: &Vector6<f64>| -> Result<[f64; 2], Error> { Ok([y[0], f64::NAN]) };
    assert!(matches!(
        find_events(&dense, &mut nan, None, &EventSettings::default()),
        Err(Error::Integrate(
            IntegrateError::NonFiniteEventFunction { .. }
        ))
    ));
    assert!(matches!(
        find_events(
            &dense,
            &mut g,
            Some([0.0, f64::INFINITY, 1.0]),
            &EventSettings::default()
        ),
        Err(Error::Integrate(
            IntegrateError::NonFiniteEventFunction { .. }
        ))
    ));
}

#[test]
fn event_search_reports_none_and_rejects_bad_settings() {
    let y0 = Vector2::new(1.0, 0.0);
    // One step of 0.1 s (loose tolerances accept it at h_initial).
    let settings = AdaptiveSettings {
        rtol: 0.5,
        atol: AbsTol::Scalar(10.0),
        h_initial_s: 0.1,
        ..AdaptiveSettings::default()
    };
    let mut stepper = Dopri5::new(&mut oscillator, 0.0, &y0, settings).unwrap();
    let dense = stepper.step(&mut oscillator, 1.0).unwrap();
    assert_eq!(dense.t_end_s(), 0.1);
    // x = cos(2t) stays near 1 on [0, 0.1]: no zero of x; a zero of x - 0.99 exists.
    let mut x = |_t: f64, y: &Vector2<f64>| Ok::<f64, Error>(y.x);
    assert_eq!(
        find_event(&dense, &mut x, &EventSettings::default()),
        Ok(None)
    );
    let mut shifted = |_t: f64, y: &Vector2<f64>| Ok(y.x - 0.99);
    let event = find_event(&dense, &mut shifted, &EventSettings::default())
        .unwrap()
        .unwrap();
    assert!(!event.rising);
    // x = cos(2t) = 0.99 at t = acos(0.99)/2; the one-step interpolant is good to ~1e-7.
    assert!((event.t_s - 0.99f64.acos() / 2.0).abs() < 1e-6);
    let bad: [(EventSettings, Expect); 4] = [
        (
            EventSettings {
                time_tol_s: 0.0,
                ..EventSettings::default()
            },
            |e| matches!(e, IntegrateError::InvalidEventTolerance { .. }),
        ),
        (
            EventSettings {
                time_tol_s: f64::NAN,
                ..EventSettings::default()
            },
            |e| matches!(e, IntegrateError::InvalidEventTolerance { .. }),
        ),
        (
            EventSettings {
                samples: 0,
                ..EventSettings::default()
            },
            |e| matches!(e, IntegrateError::ZeroEventSamples),
        ),
        (
            EventSettings {
                max_iterations: 0,
                ..EventSettings::default()
            },
            |e| matches!(e, IntegrateError::ZeroEventIterations),
        ),
    ];
    for (settings, is_expected) in bad {
        match find_event(&dense, &mut shifted, &settings) {
            Err(Error::Integrate(e)) => assert!(is_expected(&e), "{e}"),
            other => panic!("unexpected {other:?}"),
        }
    }
    let mut nan = |_t: f64, _y: &Vector2<f64>| Ok(f64::NAN);
    assert!(matches!(
        find_event(&dense, &mut nan, &EventSettings::default()),
        Err(Error::Integrate(
            IntegrateError::NonFiniteEventFunction { .. }
        ))
    ));
}

#[test]
fn rhs_can_be_a_plain_function_pointer() {
    let f: Rhs<1> = decay;
    let mut f = f;
    let (y, _) = integrate_adaptive(
        &mut f,
        0.0,
        &Vector1::new(1.0),
        1.0,
        &AdaptiveSettings::default(),
    )
    .unwrap();
    assert!((y.x - (-1.0f64).exp()).abs() < 1e-8);
}

/// A caller's own error type: the integrators are generic over it.
#[derive(Debug, Clone, PartialEq)]
enum CallerError {
    Integrate(IntegrateError),
    Rejected { t_s: f64 },
}

impl From<IntegrateError> for CallerError {
    fn from(e: IntegrateError) -> Self {
        Self::Integrate(e)
    }
}

#[test]
fn integrators_take_the_callers_error_type() {
    let y0 = Vector2::new(1.0, 0.0);
    // The same right-hand side with three error types gives the same bits.
    let mut with_crate_error = oscillator;
    let mut with_caller_error = |_t: f64, y: &Vector2<f64>| -> Result<Vector2<f64>, CallerError> {
        Ok(Vector2::new(y.y, -W * W * y.x))
    };
    let mut with_integrate_error =
        |_t: f64, y: &Vector2<f64>| -> Result<Vector2<f64>, IntegrateError> {
            Ok(Vector2::new(y.y, -W * W * y.x))
        };
    let settings = AdaptiveSettings::<2>::default();
    let (a, stats_a) = integrate_adaptive(&mut with_crate_error, 0.0, &y0, 3.0, &settings).unwrap();
    let (b, stats_b) =
        integrate_adaptive(&mut with_caller_error, 0.0, &y0, 3.0, &settings).unwrap();
    let (c, stats_c) =
        integrate_adaptive(&mut with_integrate_error, 0.0, &y0, 3.0, &settings).unwrap();
    assert_eq!((a, stats_a), (b, stats_b));
    assert_eq!((a, stats_a), (c, stats_c));
    // And an independent check that this is the oscillator's solution.
    assert!((a - oscillator_exact(0.0, &y0, 3.0)).norm() < 1e-5);
    let rk_a = rk4_integrate(&mut with_crate_error, 0.0, &y0, 3.0, 300).unwrap();
    let rk_b = rk4_integrate(&mut with_caller_error, 0.0, &y0, 3.0, 300).unwrap();
    assert_eq!(rk_a, rk_b);

    // The integrators' own errors arrive converted into the caller's type ...
    assert_eq!(
        rk4_integrate(&mut with_caller_error, 0.0, &y0, f64::NAN, 4)
            .map_err(|e| matches!(e, CallerError::Integrate(IntegrateError::NonFiniteTime(_)))),
        Err(true)
    );
    assert_eq!(
        rk4_integrate(&mut with_caller_error, 0.0, &y0, 1.0, 0),
        Err(CallerError::Integrate(IntegrateError::ZeroSteps))
    );
    // ... and the right-hand side's own error passes through unchanged.
    let mut failing = |t: f64, _y: &Vector2<f64>| -> Result<Vector2<f64>, CallerError> {
        Err(CallerError::Rejected { t_s: t })
    };
    assert_eq!(
        rk4_step(&mut failing, 0.25, &y0, 0.1),
        Err(CallerError::Rejected { t_s: 0.25 })
    );
    assert_eq!(
        Dopri5::new(&mut failing, 0.5, &y0, settings).map(|s| s.t_s()),
        Err(CallerError::Rejected { t_s: 0.5 })
    );

    // Event location: the same event with either error type, and its errors converted.
    // One step of 1 s (loose tolerances accept it at h_initial) holds the zero of
    // x = cos(2t) at t = pi/4.
    let one_step = AdaptiveSettings {
        rtol: 0.5,
        atol: AbsTol::Scalar(10.0),
        h_initial_s: 1.0,
        ..AdaptiveSettings::default()
    };
    let mut stepper = Dopri5::new(&mut with_caller_error, 0.0, &y0, one_step).unwrap();
    let dense = stepper.step(&mut with_caller_error, 3.0).unwrap();
    assert_eq!(dense.t_end_s(), 1.0);
    let mut x_caller = |_t: f64, y: &Vector2<f64>| -> Result<f64, CallerError> { Ok(y.x) };
    let mut x_crate = |_t: f64, y: &Vector2<f64>| -> Result<f64, Error> { Ok(y.x) };
    let events = EventSettings::default();
    let e_caller = find_event(&dense, &mut x_caller, &events).unwrap();
    let e_crate = find_event(&dense, &mut x_crate, &events).unwrap();
    assert_eq!(e_caller, e_crate);
    assert!(e_caller.is_some_and(|e| (e.t_s - PI / 4.0).abs() < 0.05));
    let mut nan_event = |_t: f64, _y: &Vector2<f64>| -> Result<f64, CallerError> { Ok(f64::NAN) };
    assert!(matches!(
        find_event(&dense, &mut nan_event, &events),
        Err(CallerError::Integrate(
            IntegrateError::NonFiniteEventFunction { .. }
        ))
    ));
}
