//! Physics of MODEL.md sections 3-5: Coulomb models against Basilisk reference data and
//! hand calculations, electrospray thrusters, the charge gun and charge balance, staging.

use std::collections::HashMap;

use cdock_core::coulomb::{
    CoulombError, CoulombForce, CoulombInteraction, CoulombModel, SpherePair, self_capacitance_f,
};
use cdock_core::orbit::CartesianState;
use cdock_core::staging::{
    SeparationDirection, StageSchedule, StagingError, interval_from_mission_duration,
};
use cdock_core::thruster::{
    ChargeGun, Electrospray, GunKind, Polarity, ThrusterError, charge_balance_residual_a,
    charge_rate_a, net_emitted_current_a, potential_settling_time_s,
};
use nalgebra::Vector3;

/// Basilisk's hard-coded Coulomb constant, N m^2/C^2 (tests/data/README.md).
const K_C_BASILISK: f64 = 8.99e9;
/// CODATA Coulomb constant, N m^2/C^2, typed from MODEL.md.
const K_C_CODATA: f64 = 8.987_551_792_3e9;
/// Agreement with the Basilisk file, relative (the file agrees with the formulas to ~2e-15).
const REL_TOL_REFERENCE: f64 = 1e-12;
/// Agreement of two floating-point evaluations of the same closed form, relative.
const REL_TOL_FORMULA: f64 = 1e-12;

fn rel_err(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn assert_rel(what: &str, got: f64, want: f64, tol: f64) {
    assert!(
        rel_err(got, want) <= tol,
        "{what}: got {got:e}, want {want:e}, relative error {:e} > {tol:e}",
        rel_err(got, want)
    );
}

// ---------------------------------------------------------------- reference file

const FORCE_CSV: &str = include_str!("../../../tests/data/electrostatic_force.csv");

/// One data row of the CSV, by column name.
struct Row<'a>(HashMap<&'a str, &'a str>);

impl Row<'_> {
    fn f(&self, column: &str) -> f64 {
        let text = self
            .0
            .get(column)
            .unwrap_or_else(|| panic!("no column {column}"));
        text.parse()
            .unwrap_or_else(|e| panic!("column {column}: {text:?}: {e}"))
    }
    fn flag(&self, column: &str) -> bool {
        self.f(column) != 0.0
    }
}

fn reference_rows() -> Vec<Row<'static>> {
    let mut lines = FORCE_CSV
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty());
    let header: Vec<&str> = lines.next().expect("header row").split(',').collect();
    lines
        .map(|line| {
            let fields: Vec<&str> = line.split(',').collect();
            assert_eq!(fields.len(), header.len(), "ragged row {line}");
            Row(header.iter().copied().zip(fields).collect())
        })
        .collect()
}

/// Body 1 (target) at the origin, body 2 (chaser) at d u: positions, ECI, m.
fn geometry(row: &Row) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let u = Vector3::new(row.f("ux"), row.f("uy"), row.f("uz"));
    (Vector3::zeros(), u * row.f("d"), u)
}

fn interaction(r_t: f64, r_c: f64, k_c: f64, model: CoulombModel) -> CoulombInteraction {
    let spheres = SpherePair::try_new(r_t, r_c)
        .and_then(|s| s.with_coulomb_constant(k_c))
        .expect("valid spheres");
    CoulombInteraction::try_new(spheres, model).expect("valid model")
}

fn force_of(row: &Row, k_c: f64, model: CoulombModel) -> Result<CoulombForce, CoulombError> {
    let (r_t, r_c, _) = geometry(row);
    interaction(row.f("R1"), row.f("R2"), k_c, model).force(&r_t, &r_c, row.f("V1"), row.f("V2"))
}

#[test]
fn two_sphere_model_reproduces_basilisk_msm() {
    let (mut compared, mut overlaps, mut near_zero) = (0, 0, 0);
    for row in reference_rows() {
        let result = force_of(&row, K_C_BASILISK, CoulombModel::TwoSphere);
        if row.flag("overlap") {
            let contact = row.f("R1") + row.f("R2");
            assert!(
                matches!(result, Err(CoulombError::IntersectingSpheres { distance_m, contact_distance_m })
                    if distance_m == row.f("d") && contact_distance_m == contact),
                "overlapping row must be refused, got {result:?}"
            );
            overlaps += 1;
            continue;
        }
        let f = result.expect("valid geometry");
        let (q1, q2) = (row.f("q1"), row.f("q2"));
        if row.flag("near_zero_force") {
            // One charge is exactly zero in exact arithmetic: compare the other one, the
            // zero one and the force on the scale of the non-zero charge.
            let (q_zero, q_big, zero_want, big_want) = if q1.abs() < q2.abs() {
                (f.charge_target_c, f.charge_chaser_c, q1, q2)
            } else {
                (f.charge_chaser_c, f.charge_target_c, q2, q1)
            };
            assert_rel("non-zero charge", q_big, big_want, REL_TOL_REFERENCE);
            assert!((q_zero - zero_want).abs() <= REL_TOL_REFERENCE * big_want.abs());
            let force_scale = K_C_BASILISK * big_want * big_want / row.f("d").powi(2);
            assert!(f.on_chaser_eci_n.norm() <= REL_TOL_REFERENCE * force_scale);
            near_zero += 1;
            continue;
        }
        let (_, _, u) = geometry(&row);
        assert_rel(
            "F_along",
            f.on_chaser_eci_n.dot(&u),
            row.f("F_along"),
            REL_TOL_REFERENCE,
        );
        assert_rel("q1", f.charge_target_c, q1, REL_TOL_REFERENCE);
        assert_rel("q2", f.charge_chaser_c, q2, REL_TOL_REFERENCE);
        let want = Vector3::new(row.f("Fx"), row.f("Fy"), row.f("Fz"));
        let want_on_target = Vector3::new(row.f("F1x"), row.f("F1y"), row.f("F1z"));
        assert!((f.on_chaser_eci_n - want).norm() <= REL_TOL_REFERENCE * want.norm());
        assert!((f.on_target_eci_n() - want_on_target).norm() <= REL_TOL_REFERENCE * want.norm());
        compared += 1;
    }
    // The file has 256 rows: make sure the loop did not skip them all.
    assert!(
        compared > 200 && overlaps >= 10 && near_zero >= 5,
        "{compared} {overlaps} {near_zero}"
    );
}

#[test]
fn codata_point_and_elastance_columns() {
    let mut compared = 0;
    for row in reference_rows() {
        if row.flag("overlap") {
            for model in [CoulombModel::PointCharge, CoulombModel::TwoSphere] {
                let result = force_of(&row, K_C_CODATA, model);
                assert!(matches!(
                    result,
                    Err(CoulombError::IntersectingSpheres { .. })
                ));
            }
            continue;
        }
        let (_, _, u) = geometry(&row);
        let point = force_of(&row, K_C_CODATA, CoulombModel::PointCharge).expect("valid");
        assert_rel(
            "F_point_codata",
            point.on_chaser_eci_n.dot(&u),
            row.f("F_point_codata"),
            REL_TOL_REFERENCE,
        );
        assert_rel(
            "q1_point_codata",
            point.charge_target_c,
            row.f("q1_point_codata"),
            REL_TOL_REFERENCE,
        );
        assert_rel(
            "q2_point_codata",
            point.charge_chaser_c,
            row.f("q2_point_codata"),
            REL_TOL_REFERENCE,
        );
        if !row.flag("near_zero_force") {
            let elast = force_of(&row, K_C_CODATA, CoulombModel::TwoSphere).expect("valid");
            assert_rel(
                "F_elast_codata",
                elast.on_chaser_eci_n.dot(&u),
                row.f("F_elast_codata"),
                REL_TOL_REFERENCE,
            );
            assert_rel(
                "q1_elast_codata",
                elast.charge_target_c,
                row.f("q1_elast_codata"),
                REL_TOL_REFERENCE,
            );
            assert_rel(
                "q2_elast_codata",
                elast.charge_chaser_c,
                row.f("q2_elast_codata"),
                REL_TOL_REFERENCE,
            );
        }
        compared += 1;
    }
    assert!(compared > 200);
}

// ---------------------------------------------------------------- Coulomb models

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
    // MODEL.md section 3: two 1 m spheres, equal like voltages: point charge too high by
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
    // Calculator: exp(-0.15) * 1.15 = 0.98981417289, 1.005^2 = 1.010025.
    assert_rel("shielding by hand", shielding, 0.989_814_172_89, 1e-10);
    assert_rel("ratio by hand", ratio, 0.999_737_06, 1e-8);
    // MODEL.md's "~1 % at 30 m" is the shielding at fixed charges (-1.02 %); at fixed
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
    // 1 m sphere: 4 pi eps0 * 1 m = 1/8.9875517923e9 = 1.112650056e-10 F (calculator).
    assert_rel(
        "C",
        self_capacitance_f(1.0, K_C_CODATA).expect("valid"),
        1.112_650_056e-10,
        1e-9,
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

// ---------------------------------------------------------------- thrusters

/// The demo emitter of MODEL.md section 12: I_max = 0.5 mA, V_th = 1.5 kV, q/m = 5e5 C/kg.
fn demo_emitter() -> Electrospray {
    Electrospray::try_new(Vector3::x(), 0.5e-3, 1500.0, 5e5).expect("valid emitter")
}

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
    // MODEL.md: measured pairs lose 25-36 % at +-800 V, "in line with sqrt(V_eff/V_th)":
    // here 1 - sqrt(700/1500) = 31.7 %.
    let loss = 1.0 - minus.thrust_n / 3.872_983_346e-5;
    assert!((0.25..=0.36).contains(&loss), "loss {loss}");
}

#[test]
fn boosted_polarity_at_20_kv_and_cut_off_beam() {
    let e = demo_emitter();
    // MODEL.md section 12: ~150 uN for the boosted polarity at V_c = +20 kV.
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

// ---------------------------------------------------------------- gun and charge balance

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

// ---------------------------------------------------------------- staging

/// MODEL.md section 12: 150 kg, 3 separations of 10 kg every 2.5 h.
fn demo_schedule() -> StageSchedule {
    StageSchedule::try_new(150.0, 10.0, 9000.0, 3).expect("valid schedule")
}

/// The largest double below `t` (t > 0).
fn just_below(t: f64) -> f64 {
    f64::from_bits(t.to_bits() - 1)
}

#[test]
fn mass_schedule_around_separations() {
    let s = demo_schedule();
    assert_eq!(s.mass_kg(0.0, 0.0).expect("valid"), 150.0);
    for (n, mass_after) in [(1, 140.0), (2, 130.0), (3, 120.0)] {
        let t = s.separation_time_s(n).expect("valid");
        assert_eq!(t, 9000.0 * f64::from(n));
        assert_eq!(s.stage_index(t).expect("valid"), n);
        assert_eq!(s.stage_index(just_below(t)).expect("valid"), n - 1);
        assert_eq!(s.mass_kg(t, 0.0).expect("valid"), mass_after);
        assert_eq!(
            s.mass_kg(just_below(t), 0.0).expect("valid"),
            mass_after + 10.0
        );
        assert_eq!(s.mass_kg(t - 1.0, 0.0).expect("valid"), mass_after + 10.0);
    }
    // After the last separation the mass stays at m_0 - N m_s.
    assert_eq!(s.stage_index(1e12).expect("valid"), 3);
    assert_eq!(s.mass_kg(1e12, 0.0).expect("valid"), 120.0);
    // Propellant used comes off too: 150 - 2*10 - 0.75 = 129.25 kg.
    assert_eq!(s.mass_kg(20_000.0, 0.75).expect("valid"), 129.25);
    // An interval that is not a binary fraction: index and separation times agree.
    let odd = StageSchedule::try_new(100.0, 1.0, 0.1, 60).expect("valid");
    for n in 1..=60 {
        let t = odd.separation_time_s(n).expect("valid");
        assert_eq!(odd.stage_index(t).expect("valid"), n, "n = {n}");
        assert_eq!(
            odd.stage_index(just_below(t)).expect("valid"),
            n - 1,
            "n = {n}"
        );
    }
}

#[test]
fn separation_dv_by_hand() {
    let s = demo_schedule();
    // First separation: m_after = 140 kg, dv = 10/140 * 2 mm/s = 1.4285714e-4 m/s.
    assert_rel(
        "dv 1",
        s.separation_dv_mps(1, 2e-3, 0.0).expect("valid"),
        1.428_571_4e-4,
        1e-7,
    );
    // Third, after 2 kg of propellant: m_after = 150 - 30 - 2 = 118 kg,
    // dv = 10/118 * 1 mm/s = 8.4745763e-5 m/s.
    let dv3 = s.separation_dv_mps(3, 1e-3, 2.0).expect("valid");
    assert_rel("dv 3", dv3, 8.474_576_3e-5, 1e-7);
    assert_eq!(s.mass_after_separation_kg(3, 2.0).expect("valid"), 118.0);
    // Away from the target: the target is 50 m ahead (+T) of the chaser, the chaser is
    // pushed toward it.
    let target_from_chaser = Vector3::new(0.0, 50.0, 0.0);
    let toward = s
        .separation_dv_vector_mps(
            3,
            1e-3,
            2.0,
            &SeparationDirection::AwayFromTarget,
            &target_from_chaser,
        )
        .expect("valid");
    assert!((toward - Vector3::new(0.0, dv3, 0.0)).norm() < 1e-18);
    // Fixed ejection along +R: the chaser moves along -R.
    let fixed = SeparationDirection::fixed(Vector3::x()).expect("unit");
    let dv = s
        .separation_dv_vector_mps(3, 1e-3, 2.0, &fixed, &target_from_chaser)
        .expect("valid");
    assert!((dv - Vector3::new(-dv3, 0.0, 0.0)).norm() < 1e-18);
    let oblique = SeparationDirection::AwayFromTarget
        .chaser_dv_direction(&Vector3::new(3.0, 0.0, -4.0))
        .expect("valid");
    assert!((oblique - Vector3::new(0.6, 0.0, -0.8)).norm() < 1e-15);
    assert_eq!(s.separation_dv_mps(1, 0.0, 0.0).expect("valid"), 0.0);
}

#[test]
fn schedules_that_empty_the_chaser_are_errors() {
    assert!(matches!(
        StageSchedule::try_new(30.0, 10.0, 100.0, 3),
        Err(StagingError::FinalMassNonPositive { final_mass_kg, separations: 3 }) if final_mass_kg == 0.0
    ));
    assert!(matches!(
        StageSchedule::try_new(30.0, 10.0, 100.0, 4),
        Err(StagingError::FinalMassNonPositive { final_mass_kg, .. }) if final_mass_kg == -10.0
    ));
    let s = demo_schedule();
    assert!(matches!(
        s.with_propellant_budget(120.0),
        Err(StagingError::FinalMassNonPositive { final_mass_kg, .. }) if final_mass_kg == 0.0
    ));
    let budgeted = s.with_propellant_budget(20.0).expect("valid");
    assert_eq!(budgeted.propellant_budget_kg(), Some(20.0));
    assert_eq!(budgeted.mass_kg(1e9, 20.0).expect("valid"), 100.0);
    assert!(matches!(
        budgeted.mass_kg(1e9, 20.5),
        Err(StagingError::PropellantOverBudget { .. })
    ));
    // Without a budget the mass is checked when asked for.
    assert!(matches!(
        s.mass_kg(1e9, 120.0),
        Err(StagingError::MassNonPositive { mass_kg, stage: 3 }) if mass_kg == 0.0
    ));
    assert!(matches!(
        s.separation_dv_mps(2, 1e-3, 200.0),
        Err(StagingError::MassNonPositive { .. })
    ));
    // One separation at zero: N = 0 is a valid, unstaged schedule.
    let unstaged = StageSchedule::try_new(150.0, 10.0, 100.0, 0).expect("valid");
    assert_eq!(unstaged.mass_kg(1e6, 0.0).expect("valid"), 150.0);
}

#[test]
fn interval_from_mission_duration_splits_into_n_plus_one_stages() {
    assert_eq!(
        interval_from_mission_duration(36_000.0, 3).expect("valid"),
        9000.0
    );
    assert_eq!(
        interval_from_mission_duration(36_000.0, 0).expect("valid"),
        36_000.0
    );
    assert!(matches!(
        interval_from_mission_duration(0.0, 3),
        Err(StagingError::NonPositiveDuration { .. })
    ));
    assert!(matches!(
        interval_from_mission_duration(f64::NAN, 3),
        Err(StagingError::NonFinite(_))
    ));
}

#[test]
fn staging_invalid_inputs_are_typed_errors() {
    assert!(matches!(
        StageSchedule::try_new(0.0, 10.0, 9000.0, 3),
        Err(StagingError::NonPositiveMass {
            name: "initial mass m_0",
            ..
        })
    ));
    assert!(matches!(
        StageSchedule::try_new(150.0, -1.0, 9000.0, 3),
        Err(StagingError::NonPositiveMass {
            name: "stage mass m_s",
            ..
        })
    ));
    assert!(matches!(
        StageSchedule::try_new(f64::NAN, 10.0, 9000.0, 3),
        Err(StagingError::NonFinite(_))
    ));
    assert!(matches!(
        StageSchedule::try_new(150.0, 10.0, 0.0, 3),
        Err(StagingError::NonPositiveInterval { .. })
    ));
    assert!(matches!(
        StageSchedule::try_new(150.0, 10.0, f64::INFINITY, 3),
        Err(StagingError::NonFinite(_))
    ));
    let s = demo_schedule();
    assert!(matches!(
        s.with_propellant_budget(-1.0),
        Err(StagingError::NegativePropellant { .. })
    ));
    assert!(matches!(
        s.stage_index(-1.0),
        Err(StagingError::NegativeTime { .. })
    ));
    assert!(matches!(
        s.mass_kg(f64::NAN, 0.0),
        Err(StagingError::NonFinite(_))
    ));
    assert!(matches!(
        s.mass_kg(10.0, -0.1),
        Err(StagingError::NegativePropellant { .. })
    ));
    for n in [0, 4] {
        assert!(matches!(
            s.separation_time_s(n),
            Err(StagingError::SeparationOutOfRange { separations: 3, .. })
        ));
        assert!(matches!(
            s.separation_dv_mps(n, 1e-3, 0.0),
            Err(StagingError::SeparationOutOfRange { .. })
        ));
    }
    assert!(matches!(
        s.separation_dv_mps(1, -1e-3, 0.0),
        Err(StagingError::NegativeSeparationSpeed { .. })
    ));
    assert!(matches!(
        SeparationDirection::fixed(Vector3::new(1.0, 1.0, 0.0)),
        Err(StagingError::DirectionNotUnit { .. })
    ));
    assert!(matches!(
        SeparationDirection::AwayFromTarget.chaser_dv_direction(&Vector3::zeros()),
        Err(StagingError::CoincidentCraft { .. })
    ));
    assert!(matches!(
        SeparationDirection::AwayFromTarget.chaser_dv_direction(&Vector3::new(f64::NAN, 0.0, 0.0)),
        Err(StagingError::NonFinite(_))
    ));
    assert_eq!(
        StageSchedule::try_new(30.0, 10.0, 100.0, 4)
            .unwrap_err()
            .to_string(),
        "final mass m_0 - N m_s - propellant budget = -10 kg (after N = 4 separations) must be > 0"
    );
}

#[test]
fn module_errors_convert_into_the_crate_error() {
    fn coulomb() -> Result<(), cdock_core::Error> {
        SpherePair::try_new(-1.0, 1.0)?;
        Ok(())
    }
    fn thruster() -> Result<(), cdock_core::Error> {
        demo_emitter().check_current(1.0)?;
        Ok(())
    }
    fn staging() -> Result<(), cdock_core::Error> {
        demo_schedule().separation_time_s(0)?;
        Ok(())
    }
    assert!(matches!(
        coulomb(),
        Err(cdock_core::Error::Coulomb(
            CoulombError::NonPositiveRadius { .. }
        ))
    ));
    assert!(matches!(
        thruster(),
        Err(cdock_core::Error::Thruster(
            ThrusterError::CurrentOutOfRange { .. }
        ))
    ));
    assert!(matches!(
        staging(),
        Err(cdock_core::Error::Staging(
            StagingError::SeparationOutOfRange { .. }
        ))
    ));
}
