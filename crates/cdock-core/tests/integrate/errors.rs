//! DOPRI5: its error paths.

use crate::common::*;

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
