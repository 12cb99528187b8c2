//! The Coulomb models against hand calculations and docs/model.md's claims, and their typed
//! errors.

use crate::common::*;

/// Force along u on the chaser, N, with the target at the origin and the chaser at d x_hat.
fn along(model: CoulombModel, r: f64, d: f64, v_t: f64, v_c: f64) -> f64 {
    interaction(r, r, K_C_CODATA, model)
        .force(&Vector3::zeros(), &Vector3::new(d, 0.0, 0.0), v_t, v_c)
        .expect("valid")
        .on_chaser_eci_n
        .x
}

#[test]
fn point_charge_vs_two_sphere_claims_of_model_md() {
    // docs/model.md section 3: two 1 m spheres, equal like voltages: point charge too high by
    // 96 %, 44 %, 21 % at 2.5, 5, 10 m; opposite: too low by 64 %, 36 %, 19 %.
    // By hand: equal like voltages give q = R d V/(k (d + R)), so the ratio is ((d+R)/d)^2;
    // opposite ones give q = R d V/(k (d - R)), ratio ((d-R)/d)^2.
    let r = 1.0;
    for (d, like_pct, opposite_pct) in [(2.5, 96.0, -64.0), (5.0, 44.0, -36.0), (10.0, 21.0, -19.0)]
    {
        let v = 10_000.0;
        let like = along(CoulombModel::PointCharge, r, d, v, v)
            / along(CoulombModel::TwoSphere, r, d, v, v);
        let opposite = along(CoulombModel::PointCharge, r, d, v, -v)
            / along(CoulombModel::TwoSphere, r, d, v, -v);
        assert_eq!((100.0 * (like - 1.0)).round(), like_pct, "like, d = {d} m");
        assert_eq!(
            (100.0 * (opposite - 1.0)).round(),
            opposite_pct,
            "opposite, d = {d} m"
        );
        assert_rel("like ratio", like, ((d + r) / d).powi(2), REL_TOL_FORMULA);
        assert_rel(
            "opposite ratio",
            opposite,
            ((d - r) / d).powi(2),
            REL_TOL_FORMULA,
        );
    }
}

#[test]
fn debye_tends_to_point_charge_for_long_debye_length() {
    let lambda = 1e9;
    let debye = CoulombModel::DebyeShielded {
        debye_length_m: lambda,
    };
    for (r, d, v_t, v_c) in [
        (0.25, 0.5, 2e4, 2e4),
        (0.4, 10.0, -1e3, 2e4),
        (0.25, 50.0, 1e4, 1e4),
    ] {
        let shielded = along(debye, r, d, v_t, v_c);
        let point = along(CoulombModel::PointCharge, r, d, v_t, v_c);
        // The relative difference is (1 + R/lambda)^2 exp(-x)(1 + x) - 1 with x = d/lambda,
        // = 2R/lambda - x^2/2 + ...: at most 8e-10 for these radii, so 1e-9 must hold.
        assert_rel("Debye -> point force", shielded, point, 1e-9);
        let charges = interaction(r, r, K_C_CODATA, debye)
            .charges_c(d, v_t, v_c)
            .expect("valid");
        let point_q = interaction(r, r, K_C_CODATA, CoulombModel::PointCharge)
            .charges_c(d, v_t, v_c)
            .expect("valid");
        assert_rel("q_t", charges.0, point_q.0, 1e-9);
        assert_rel("q_c", charges.1, point_q.1, 1e-9);
    }
    // The deviation is really there, at the size the formula says: R = 0.5 m, d = 1 m:
    // (1 + 0.5e-9)^2 exp(-1e-9)(1 + 1e-9) - 1 = 1e-9 + O(1e-18).
    let ratio =
        along(debye, 0.5, 1.0, 1e3, 1e3) / along(CoulombModel::PointCharge, 0.5, 1.0, 1e3, 1e3);
    assert!(
        (ratio - 1.0 - 1e-9).abs() < 1e-12,
        "ratio - 1 = {:e}",
        ratio - 1.0
    );
}

#[test]
fn debye_at_geo_hand_value() {
    // GEO, lambda_D = 200 m, two 1 m spheres at 20 kV, d = 30 m.
    let (r, d, lambda, v) = (1.0, 30.0, 200.0, 2e4);
    let debye = CoulombModel::DebyeShielded {
        debye_length_m: lambda,
    };
    let ratio = along(debye, r, d, v, v) / along(CoulombModel::PointCharge, r, d, v, v);
    // Formula with literals: charges grow by (1 + 1/200) each, the force between given
    // charges shrinks by exp(-0.15)(1 + 0.15).
    let shielding = (-0.15f64).exp() * 1.15;
    assert_rel("ratio", ratio, 1.005 * 1.005 * shielding, REL_TOL_FORMULA);
    // Calculator: exp(-0.15) * 1.15 = 0.98981417289, 1.005^2 = 1.010025 (to the printed
    // 11 digits: half a unit of the last is 5e-12).
    assert_rel("shielding by hand", shielding, 0.989_814_172_89, 1e-11);
    assert_rel("ratio by hand", ratio, 0.999_737_06, 1e-8);
    // docs/model.md section 3.2: the shielding at fixed charges is -1.02 %; at fixed
    // potentials the larger capacitance nearly cancels it (-0.026 %).
    assert!((0.009..0.011).contains(&(1.0 - shielding)));
    assert!((1.0 - ratio).abs() < 1e-3);
}

#[test]
fn debye_in_leo_kills_the_force_without_nan() {
    let leo = CoulombModel::DebyeShielded {
        debye_length_m: 1e-3,
    };
    let f = interaction(1.0, 1.0, K_C_CODATA, leo)
        .force(&Vector3::zeros(), &Vector3::new(10.0, 0.0, 0.0), 2e4, 2e4)
        .expect("valid");
    assert!(
        f.on_chaser_eci_n
            .iter()
            .all(|x| x.is_finite() && x.abs() < 1e-300)
    );
    assert!(f.charge_target_c.is_finite() && f.charge_chaser_c.is_finite());
    let beta = interaction(1.0, 1.0, K_C_CODATA, leo)
        .force_coefficient_n_per_v2(10.0)
        .expect("valid");
    assert_eq!(beta, 0.0);
    // Absurdly short Debye length: d/lambda_D overflows to infinity. Zero force or a typed
    // overflow error, never NaN.
    let absurd = CoulombModel::DebyeShielded {
        debye_length_m: 1e-310,
    };
    match interaction(1.0, 1.0, K_C_CODATA, absurd).force(
        &Vector3::zeros(),
        &Vector3::new(10.0, 0.0, 0.0),
        2e4,
        2e4,
    ) {
        Ok(f) => assert!(f.on_chaser_eci_n.iter().all(|x| *x == 0.0)),
        Err(e) => assert!(matches!(e, CoulombError::Overflow { .. }), "{e:?}"),
    }
}

#[test]
fn force_lies_on_line_of_centres_repels_like_signs_and_obeys_third_law() {
    let target = Vector3::new(4.2164e7, 1.0e3, -2.0e3);
    let offset = Vector3::new(3.0, -4.0, 12.0); // 13 m
    let chaser = target + offset;
    let u = offset / offset.norm();
    for model in [
        CoulombModel::PointCharge,
        CoulombModel::DebyeShielded {
            debye_length_m: 200.0,
        },
        CoulombModel::TwoSphere,
    ] {
        let coulomb = interaction(1.0, 0.5, K_C_CODATA, model);
        for (v_t, v_c, repulsive) in [(2e4, 1e4, true), (-2e4, -1e4, true), (2e4, -1e4, false)] {
            let f = coulomb.force(&target, &chaser, v_t, v_c).expect("valid");
            let along = f.on_chaser_eci_n.dot(&u);
            assert_eq!(along > 0.0, repulsive, "{model:?} {v_t} {v_c}");
            assert!(f.on_chaser_eci_n.cross(&u).norm() <= 1e-12 * along.abs());
            assert_eq!(f.on_target_eci_n() + f.on_chaser_eci_n, Vector3::zeros());
            assert!((f.distance_m - 13.0).abs() < 1e-8);
            // Swapping the roles reverses the force (the target feels -F).
            let swapped = interaction(0.5, 1.0, K_C_CODATA, model)
                .force(&chaser, &target, v_c, v_t)
                .expect("valid");
            assert!((swapped.on_chaser_eci_n - f.on_target_eci_n()).norm() <= 1e-9 * along.abs());
        }
    }
}

#[test]
fn bilinear_coefficient_beta() {
    // beta = R_t R_c/(k_c d^2) for point charges: 1 m spheres, d = 10 m, Basilisk k_c:
    // 1/(8.99e9 * 100) = 1.1123470523e-12 N/V^2 (calculator).
    let point = interaction(1.0, 1.0, K_C_BASILISK, CoulombModel::PointCharge);
    let beta = point.force_coefficient_n_per_v2(10.0).expect("valid");
    assert_rel("beta point", beta, 1.112_347_052_3e-12, 1e-10);
    let debye = interaction(
        1.0,
        0.5,
        K_C_CODATA,
        CoulombModel::DebyeShielded {
            debye_length_m: 200.0,
        },
    );
    for (model, coulomb) in [("point", point), ("debye", debye)] {
        for (d, v_t, v_c) in [(3.0, 2e4, -5e3), (25.0, -1e3, -2e4)] {
            let f = coulomb
                .force(&Vector3::zeros(), &Vector3::new(0.0, d, 0.0), v_t, v_c)
                .expect("valid");
            let beta = coulomb.force_coefficient_n_per_v2(d).expect("valid");
            assert_rel(
                model,
                f.on_chaser_eci_n.y,
                beta * v_t * v_c,
                REL_TOL_FORMULA,
            );
        }
    }
    let two = interaction(1.0, 1.0, K_C_CODATA, CoulombModel::TwoSphere);
    assert!(matches!(
        two.force_coefficient_n_per_v2(10.0),
        Err(CoulombError::NotBilinear)
    ));
    assert!(matches!(
        point.force_coefficient_n_per_v2(1.5),
        Err(CoulombError::IntersectingSpheres { .. })
    ));
}

#[test]
fn force_rotates_into_chaser_rtn() {
    // Chaser on +y moving along -x: r_hat = y, n_hat = (r x v)/|r x v| = z,
    // t_hat = n_hat x r_hat = -x. A target 5 m along +x pushes the chaser (like signs)
    // along -x, i.e. +T.
    let chaser = CartesianState::try_new(
        Vector3::new(0.0, 7.0e6, 0.0),
        Vector3::new(-7.5e3, 0.0, 0.0),
    )
    .expect("valid state");
    let target = chaser.r_m + Vector3::new(5.0, 0.0, 0.0);
    let f = interaction(1.0, 1.0, K_C_CODATA, CoulombModel::PointCharge)
        .force(&target, &chaser.r_m, 1e4, 1e4)
        .expect("valid");
    let rtn = f.on_chaser_rtn_n(&chaser).expect("frame");
    let magnitude = f.on_chaser_eci_n.norm();
    assert!((rtn - Vector3::new(0.0, magnitude, 0.0)).norm() <= 1e-12 * magnitude);
    // Rectilinear chaser: no RTN frame, typed error.
    let falling =
        CartesianState::try_new(Vector3::new(0.0, 7.0e6, 0.0), Vector3::new(0.0, -1.0, 0.0))
            .expect("valid state");
    assert!(matches!(
        f.on_chaser_rtn_n(&falling),
        Err(CoulombError::Frame(_))
    ));
}

#[test]
fn self_capacitance_by_hand() {
    // 1 m sphere: 4 pi eps0 * 1 m = 1/8.9875517923e9 = 1.11265005544e-10 F (calculator; to
    // the printed 12 digits, half a unit of the last is 4.5e-12 relative).
    assert_rel(
        "C",
        self_capacitance_f(1.0, K_C_CODATA).expect("valid"),
        1.112_650_055_44e-10,
        1e-11,
    );
    assert!(matches!(
        self_capacitance_f(0.0, K_C_CODATA),
        Err(CoulombError::NonPositiveRadius { .. })
    ));
    assert!(matches!(
        self_capacitance_f(1.0, -1.0),
        Err(CoulombError::NonPositiveCoulombConstant { .. })
    ));
}

#[test]
fn coulomb_invalid_inputs_are_typed_errors() {
    assert!(matches!(
        SpherePair::try_new(1.0, -1.0),
        Err(CoulombError::NonPositiveRadius { name: "R_c", radius_m }) if radius_m == -1.0
    ));
    assert_eq!(
        SpherePair::try_new(1.0, -1.0).unwrap_err().to_string(),
        "sphere radius R_c = -1 m must be > 0"
    );
    assert!(matches!(
        SpherePair::try_new(0.0, 1.0),
        Err(CoulombError::NonPositiveRadius { name: "R_t", .. })
    ));
    assert!(matches!(
        SpherePair::try_new(f64::NAN, 1.0),
        Err(CoulombError::NonFinite(_))
    ));
    assert!(matches!(
        SpherePair::try_new(1.0, f64::INFINITY),
        Err(CoulombError::NonFinite(_))
    ));
    let spheres = SpherePair::try_new(1.0, 1.0).expect("valid");
    assert_eq!(spheres.k_c_n_m2_c2(), K_C_CODATA);
    assert!(matches!(
        spheres.with_coulomb_constant(0.0),
        Err(CoulombError::NonPositiveCoulombConstant { .. })
    ));
    assert!(matches!(
        spheres.with_coulomb_constant(f64::NAN),
        Err(CoulombError::NonFinite(_))
    ));
    for (lambda, nonfinite) in [
        (0.0, false),
        (-5.0, false),
        (f64::NAN, true),
        (f64::INFINITY, true),
    ] {
        let result = CoulombInteraction::try_new(
            spheres,
            CoulombModel::DebyeShielded {
                debye_length_m: lambda,
            },
        );
        if nonfinite {
            assert!(
                matches!(result, Err(CoulombError::NonFinite(_))),
                "{lambda}"
            );
        } else {
            assert!(
                matches!(result, Err(CoulombError::NonPositiveDebyeLength { .. })),
                "{lambda}"
            );
        }
    }
    let coulomb = CoulombInteraction::try_new(spheres, CoulombModel::TwoSphere).expect("valid");
    let origin = Vector3::zeros();
    let err = coulomb
        .force(&origin, &Vector3::new(1.9, 0.0, 0.0), 1e3, 1e3)
        .unwrap_err();
    assert!(matches!(
        err,
        CoulombError::IntersectingSpheres { distance_m, contact_distance_m }
            if distance_m == 1.9 && contact_distance_m == 2.0
    ));
    assert!(err.to_string().contains("d = 1.9 m") && err.to_string().contains("R_t + R_c = 2 m"));
    // Touching (d = R_t + R_c) is a valid geometry.
    assert!(
        coulomb
            .force(&origin, &Vector3::new(2.0, 0.0, 0.0), 1e3, 1e3)
            .is_ok()
    );
    // Coincident centres.
    assert!(matches!(
        coulomb.force(&origin, &origin, 1e3, 1e3),
        Err(CoulombError::IntersectingSpheres { .. })
    ));
    let far = Vector3::new(10.0, 0.0, 0.0);
    assert!(matches!(
        coulomb.force(&origin, &far, f64::NAN, 1e3),
        Err(CoulombError::NonFinite(_))
    ));
    assert!(matches!(
        coulomb.force(&origin, &far, 1e3, f64::INFINITY),
        Err(CoulombError::NonFinite(_))
    ));
    assert!(matches!(
        coulomb.force(&Vector3::new(0.0, f64::NAN, 0.0), &far, 1e3, 1e3),
        Err(CoulombError::NonFinite(_))
    ));
    assert!(matches!(
        coulomb.charges_c(f64::NAN, 1e3, 1e3),
        Err(CoulombError::NonFinite(_))
    ));
    assert!(matches!(
        coulomb.force(&origin, &far, 1e200, 1e200),
        Err(CoulombError::Overflow { .. })
    ));
}
