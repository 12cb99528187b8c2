//! Dense output and event location.

use crate::common::*;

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
    // The root is located to 1e-9 s on the dense output, which carries the integration's
    // error at rtol 1e-12: measured 1.4e-9 s here and 5.9e-9 s at the ascending crossing
    // below; to 5e-8 s. At the located time the interpolated y is zero to |v| 1e-9 s
    // (|v| < 10 km/s): 1e-5 m (measured 6.4e-10 m).
    const EVENT_TIME_TOL_S: f64 = 5e-8;
    let dt = (event.t_s - t_cross).abs();
    assert!(
        dt < EVENT_TIME_TOL_S,
        "event at {} s, analytic {} s, |dt| = {dt} s",
        event.t_s,
        t_cross
    );
    assert!(event.y[1].abs() < 1e-5, "y at event {} m", event.y[1]);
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
    assert!(event.rising && (event.t_s - t_asc).abs() < EVENT_TIME_TOL_S);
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
