//! RK4: convergence order, exactness on cubics, bad input.

use crate::common::*;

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
