//! Controllers against independent computations: the Phi Jacobian and the relative drift
//! by finite differences, the PTSMC input matrix `zeta = epsilon A` by finite differences
//! of sigma over the chaser MEE, and parameter validation.

use cdock_core::constants::MU_EARTH_M3_S2 as MU;
use cdock_core::control::phi::PhiParams;
use cdock_core::control::ptsmc::sigma_of_mee;
use cdock_core::control::{
    Approach, ControlError, DockingGeometry, PhiError, Ptsmc, PtsmcParams, Reference,
};
use cdock_core::orbit::frames::{relative_lvlh, rtn_axes};
use cdock_core::orbit::gauss::gauss_matrix;
use cdock_core::orbit::relative::relative_kinematics;
use cdock_core::orbit::{CartesianState, ClassicalElements, Mee};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3, Vector6};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_unit<const N: usize>(rng: &mut ChaCha8Rng) -> SVector<f64, N> {
    let v = SVector::<f64, N>::from_fn(|_, _| rng.random_range(-1.0..1.0));
    v / v.norm()
}

#[test]
fn phi_jacobian_matches_central_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(41);
    for &mq in &[0.1, 0.25, 0.45, 0.8, 1.0] {
        let phi = PhiParams::try_new(1.0, mq, 1e-4).unwrap();
        for _ in 0..200 {
            let norm = 10f64.powf(rng.random_range(-3.0..1.0));
            let x: SVector<f64, 6> = random_unit(&mut rng) * norm;
            let j = phi.jacobian(&x).unwrap();
            let h = 1e-6 * norm;
            let mut fd = SMatrix::<f64, 6, 6>::zeros();
            for k in 0..6 {
                let mut e = SVector::<f64, 6>::zeros();
                e[k] = h;
                let col = (phi.eval(&(x + e)).unwrap() - phi.eval(&(x - e)).unwrap()) / (2.0 * h);
                fd.set_column(k, &col);
            }
            assert!(
                (fd - j).norm() <= 1e-6 * j.norm(),
                "mq={mq} |x|={norm}: {fd} vs {j}"
            );
            // Together they are the same two results, to the bit.
            assert_eq!(
                phi.eval_with_jacobian(&x).unwrap(),
                (phi.eval(&x).unwrap(), j)
            );
        }
    }
}

#[test]
fn phi_is_continuous_at_the_regularisation_radius_and_zero_at_zero() {
    let phi = PhiParams::try_new(2.0, 0.2, 1e-3).unwrap();
    let u = Vector3::new(0.6, -0.8, 0.0);
    let inside = phi.eval(&(u * (1e-3 * (1.0 - 1e-12)))).unwrap();
    let outside = phi.eval(&(u * (1e-3 * (1.0 + 1e-12)))).unwrap();
    assert!((inside - outside).norm() <= 1e-9 * outside.norm());
    assert_eq!(phi.eval(&Vector3::zeros()).unwrap(), Vector3::zeros());
    // Inside the radius (dc = 0) and at zero with no radius (c = dc = 0), too.
    let x = u * 1e-4;
    assert_eq!(
        phi.eval_with_jacobian(&x).unwrap(),
        (phi.eval(&x).unwrap(), phi.jacobian(&x).unwrap())
    );
    let bare = PhiParams::try_new(1.0, 0.5, 0.0).unwrap();
    assert_eq!(bare.eval(&Vector3::zeros()).unwrap(), Vector3::zeros());
}

#[test]
fn phi_overflow_and_bad_exponents_are_typed_errors() {
    let phi = PhiParams::try_new(1.0, 1.0, 0.0).unwrap();
    assert!(matches!(
        phi.eval(&Vector3::new(4e7, 0.0, 0.0)),
        Err(PhiError::Overflow { .. })
    ));
    assert!(matches!(
        phi.eval(&Vector3::new(f64::NAN, 0.0, 0.0)),
        Err(PhiError::NonFinite { .. })
    ));
    assert!(matches!(
        PhiParams::try_new(0.5, 0.5, 0.0),
        Err(PhiError::MOutOfRange { .. })
    ));
    assert!(matches!(
        PhiParams::try_new(2.0, 0.6, 0.0),
        Err(PhiError::QOutOfRange { .. })
    ));
    assert!(matches!(
        PhiParams::try_new(1.0, 0.0, 0.0),
        Err(PhiError::QOutOfRange { .. })
    ));
    assert!(matches!(
        PhiParams::try_new(1.0, 0.5, -1.0),
        Err(PhiError::BadRadius { .. })
    ));
    let msg = PhiParams::try_new(2.0, 0.6, 0.0).unwrap_err().to_string();
    assert!(msg.contains("0.6") && msg.contains("(0, 0.5]"), "{msg}");
}

/// Two-body Cartesian propagation written here (RK4, small steps), independent of cdock.
fn two_body_rk4(s: &CartesianState, t: f64, steps: usize) -> CartesianState {
    let f = |y: &Vector6<f64>| {
        let r = Vector3::new(y[0], y[1], y[2]);
        let a = -r * MU / r.norm().powi(3);
        Vector6::new(y[3], y[4], y[5], a.x, a.y, a.z)
    };
    let mut y = Vector6::new(s.r_m.x, s.r_m.y, s.r_m.z, s.v_mps.x, s.v_mps.y, s.v_mps.z);
    let h = t / steps as f64;
    for _ in 0..steps {
        let k1 = f(&y);
        let k2 = f(&(y + k1 * (h / 2.0)));
        let k3 = f(&(y + k2 * (h / 2.0)));
        let k4 = f(&(y + k3 * h));
        y += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    }
    CartesianState::try_new(
        Vector3::new(y[0], y[1], y[2]),
        Vector3::new(y[3], y[4], y[5]),
    )
    .unwrap()
}

/// The uncontrolled relative acceleration in LVLH equals the time derivative of the
/// relative velocity of two freely flying craft (central difference over +-2 s).
#[test]
fn relative_drift_is_the_rate_of_the_lvlh_velocity() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for case in 0..40 {
        let a = if case % 2 == 0 { 6.9e6 } else { 4.2164e7 };
        let e = rng.random_range(0.0..0.3);
        let target = ClassicalElements::try_new(
            a,
            e,
            rng.random_range(0.0..1.5),
            0.3,
            1.1,
            rng.random_range(0.0..6.0),
        )
        .unwrap()
        .to_cartesian(MU)
        .unwrap();
        let axes = rtn_axes(&target).unwrap();
        let rho: Vector3<f64> = random_unit(&mut rng) * rng.random_range(20.0..1000.0);
        let rho_dot: Vector3<f64> = random_unit(&mut rng) * rng.random_range(0.0..0.5);
        let chaser =
            CartesianState::try_new(target.r_m + axes * rho, target.v_mps + axes * rho_dot)
                .unwrap();
        let k = relative_kinematics(&target, &chaser, MU).unwrap();
        let dt = 2.0;
        let at = |t: f64| {
            relative_lvlh(&two_body_rk4(&target, t, 40), &two_body_rk4(&chaser, t, 40)).unwrap()
        };
        let fd = (at(dt).velocity_mps - at(-dt).velocity_mps) / (2.0 * dt);
        // Truncation O(dt^2 n^2) relative; round-off ~1e-12 m/s over 4 s.
        let tol = 1e-5 * k.drift_mps2.norm() + 1e-12;
        assert!(
            (fd - k.drift_mps2).norm() <= tol,
            "case {case}: fd {fd} vs {}",
            k.drift_mps2
        );
        // And the LVLH state agrees with the one from frames.
        assert!((k.state.position_m - rho).norm() < 1e-6);
    }
}

fn demo_reference() -> Reference {
    let geometry = DockingGeometry::try_new(1.0, 1.0, 0.5, Vector3::new(0.0, -1.0, 0.0)).unwrap();
    Reference::try_new(geometry, Approach::Hold).unwrap()
}

/// docs/model.md section 9: `zeta = epsilon A(Delta_c)` with `epsilon = d sigma / d delta`
/// (3x6) is `-(1/L) C_t^T C_c`: invertible, a rotation scaled by 1/L.
#[test]
fn ptsmc_input_matrix_epsilon_a_is_a_scaled_rotation() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let length = 47.5;
    let ctrl = Ptsmc::try_new(
        PtsmcParams::new(36_000.0, 36_000.0, length),
        demo_reference(),
        None,
    )
    .unwrap();
    for _ in 0..30 {
        let target_coe = ClassicalElements::try_new(
            rng.random_range(7e6..4.3e7),
            rng.random_range(0.0..0.2),
            rng.random_range(0.01..1.5),
            rng.random_range(0.0..6.0),
            rng.random_range(0.0..6.0),
            rng.random_range(0.0..6.0),
        )
        .unwrap();
        let target = Mee::from_classical(&target_coe).unwrap();
        let ts = target.to_cartesian(MU).unwrap();
        let axes = rtn_axes(&ts).unwrap();
        let rho: Vector3<f64> = random_unit(&mut rng) * rng.random_range(5.0..100.0);
        let cs = CartesianState::try_new(
            ts.r_m + axes * rho,
            ts.v_mps + axes * (random_unit::<3>(&mut rng) * 0.01),
        )
        .unwrap();
        let chaser = Mee::from_cartesian(&cs, MU).unwrap();
        let x0 = chaser.to_vector();
        let steps = [1e-3, 1e-9, 1e-9, 1e-9, 1e-9, 1e-10];
        let mut eps = SMatrix::<f64, 3, 6>::zeros();
        for i in 0..6 {
            let mut d = Vector6::zeros();
            d[i] = steps[i];
            let sp = sigma_of_mee(
                &ctrl,
                0.0,
                &target,
                &Mee::try_from_vector(&(x0 + d)).unwrap(),
            )
            .unwrap();
            let sm = sigma_of_mee(
                &ctrl,
                0.0,
                &target,
                &Mee::try_from_vector(&(x0 - d)).unwrap(),
            )
            .unwrap();
            // delta = target - chaser: d sigma / d delta = -d sigma / d Delta_c.
            eps.set_column(i, &(-(sp - sm) / (2.0 * steps[i])));
        }
        let zeta = eps * gauss_matrix(&chaser, MU).unwrap();
        let expected: Matrix3<f64> = -(axes.transpose() * rtn_axes(&cs).unwrap()) / length;
        assert!(
            (zeta - expected).norm() <= 1e-4 * expected.norm(),
            "{zeta} vs {expected}"
        );
    }
}

#[test]
fn bad_ptsmc_parameters_are_typed_errors() {
    let base = PtsmcParams::new(36_000.0, 36_000.0, 47.5);
    let cases: [(&str, PtsmcParams); 9] = [
        ("T1", PtsmcParams { t1_s: 0.0, ..base }),
        ("T2", PtsmcParams { t2_s: -1.0, ..base }),
        (
            "length",
            PtsmcParams {
                length_scale_m: 0.0,
                ..base
            },
        ),
        (
            "tau",
            PtsmcParams {
                time_scale_s: f64::NAN,
                ..base
            },
        ),
        (
            "gamma",
            PtsmcParams {
                gamma_mps2: -1e-9,
                ..base
            },
        ),
        ("m1", PtsmcParams { m1: 0.5, ..base }),
        ("q1", PtsmcParams { q1: 1.5, ..base }),
        ("q2", PtsmcParams { q2: 0.0, ..base }),
        (
            "layer",
            PtsmcParams {
                boundary_layer: -0.1,
                ..base
            },
        ),
    ];
    for (what, p) in cases {
        let err = Ptsmc::try_new(p, demo_reference(), None).unwrap_err();
        assert!(
            matches!(
                err,
                ControlError::BadParameter { .. } | ControlError::Phi(_)
            ),
            "{what}: {err:?}"
        );
        assert!(!err.to_string().is_empty());
    }
    let err =
        Ptsmc::try_new(PtsmcParams { t1_s: 0.0, ..base }, demo_reference(), None).unwrap_err();
    assert!(err.to_string().contains("t1_s = 0 s must be > 0"), "{err}");
}

/// Lemma 2: `x_dot = -Phi_{m,q}(x)/T_c` reaches 0 at `T_c (1 - exp(-|x0|^{mq}))`, never
/// after `T_c`. Integrated with the adaptive DOPRI5 until `|x|` falls below a threshold
/// `eps` from which, by the lemma, at most 1e-3 of the settling time remains
/// (`eps^{mq} = 1e-3 T_s / T_c`), so the crossing time must lie within 1 % of `T_s`.
#[test]
fn lemma_2_settling_time_over_1000_random_initial_conditions() {
    use cdock_core::integrate::{
        AbsTol, AdaptiveSettings, Dopri5, EventDirection, EventSettings, find_event,
    };
    let mut rng = ChaCha8Rng::seed_from_u64(2022);
    let mqs = [0.1, 0.25, 0.45, 1.0];
    let mut worst = 0.0_f64;
    for case in 0..1000 {
        let mq = mqs[case % 4];
        // m = 1 and m = 2 alternate: only the product mq matters.
        let m = if case % 8 < 4 {
            1.0
        } else {
            2.0_f64.min(1.0 / mq)
        };
        let phi = PhiParams::try_new(m, mq / m, 0.0).unwrap();
        let norm0 = 10f64.powf(rng.random_range(-3.0..1.0));
        let t_c = 10f64.powf(rng.random_range(0.0..4.0));
        let t_s = phi.settling_time_s(norm0, t_c);
        let eps = (1e-3 * t_s / t_c).powf(1.0 / mq);
        let settle = |x0: &[f64]| -> f64 {
            fn run<const N: usize>(
                phi: &PhiParams,
                x0: SVector<f64, N>,
                t_c: f64,
                eps: f64,
                t_s: f64,
            ) -> f64 {
                let mut f = |_t: f64, x: &SVector<f64, N>| -> Result<_, cdock_core::Error> {
                    Ok(-phi.eval(x).map_err(ControlError::from)? / t_c)
                };
                let settings = AdaptiveSettings::<N> {
                    rtol: 1e-10,
                    atol: AbsTol::Scalar(1e-300),
                    max_steps: 1_000_000,
                    ..AdaptiveSettings::default()
                };
                let mut stepper = Dopri5::new(&mut f, 0.0, &x0, settings).unwrap();
                let events = EventSettings {
                    direction: EventDirection::Falling,
                    time_tol_s: 1e-12 * t_s,
                    ..EventSettings::default()
                };
                loop {
                    let dense = stepper.step(&mut f, 2.0 * t_c).unwrap();
                    if let Some(e) = find_event(
                        &dense,
                        &mut |_, x: &SVector<f64, N>| {
                            Ok::<_, cdock_core::Error>(x.norm().ln() - eps.ln())
                        },
                        &events,
                    )
                    .unwrap()
                    {
                        return e.t_s;
                    }
                    assert!(stepper.t_s() < 2.0 * t_c, "never settled");
                }
            }
            match x0.len() {
                3 => run(
                    &phi,
                    SVector::<f64, 3>::from_column_slice(x0),
                    t_c,
                    eps,
                    t_s,
                ),
                _ => run(
                    &phi,
                    SVector::<f64, 6>::from_column_slice(x0),
                    t_c,
                    eps,
                    t_s,
                ),
            }
        };
        let x0: Vec<f64> = if case % 2 == 0 {
            (random_unit::<3>(&mut rng) * norm0)
                .iter()
                .copied()
                .collect()
        } else {
            (random_unit::<6>(&mut rng) * norm0)
                .iter()
                .copied()
                .collect()
        };
        let t_hit = settle(&x0);
        let rel = (t_hit - t_s).abs() / t_s;
        worst = worst.max(rel);
        assert!(
            rel <= 0.01,
            "case {case}: mq={mq} |x0|={norm0} T_c={t_c}: reached eps at {t_hit}, lemma says {t_s}"
        );
        assert!(t_hit <= t_c, "case {case}: settled after T_c");
    }
    println!("Lemma 2: worst relative settling-time error {worst:.2e}");
}

/// The glide reference: its rate and acceleration are the time derivatives of its
/// position (central differences), it starts at the start point and ends at the docking
/// point at rest.
#[test]
fn glide_reference_derivatives_match_finite_differences() {
    let geometry = DockingGeometry::try_new(1.0, 1.5, 0.5, Vector3::new(0.0, -1.0, 0.0)).unwrap();
    let start = Vector3::new(3.0, -50.0, 1.0);
    let r = Reference::try_new(
        geometry,
        Approach::Glide {
            start_lvlh_m: start,
            duration_s: 20_000.0,
        },
    )
    .unwrap();
    assert_eq!(r.at(0.0).position_m, start);
    assert!((r.at(20_000.0).position_m - Vector3::new(0.0, -3.0, 0.0)).norm() < 1e-12);
    assert_eq!(r.at(30_000.0).velocity_mps, Vector3::zeros());
    let h = 1.0;
    for &t in &[10.0, 5_000.0, 10_000.0, 19_990.0] {
        let fd_v = (r.at(t + h).position_m - r.at(t - h).position_m) / (2.0 * h);
        let fd_a = (r.at(t + h).velocity_mps - r.at(t - h).velocity_mps) / (2.0 * h);
        assert!((fd_v - r.at(t).velocity_mps).norm() < 1e-9, "t={t}");
        assert!((fd_a - r.at(t).acceleration_mps2).norm() < 1e-12, "t={t}");
    }
    assert!(matches!(
        Reference::try_new(
            geometry,
            Approach::Glide {
                start_lvlh_m: start,
                duration_s: 0.0
            }
        ),
        Err(cdock_core::control::ReferenceError::BadDuration { .. })
    ));
    assert!(DockingGeometry::try_new(-1.0, 1.0, 0.5, Vector3::y()).is_err());
    assert!(DockingGeometry::try_new(1.0, 1.0, 0.5, Vector3::zeros()).is_err());
}
