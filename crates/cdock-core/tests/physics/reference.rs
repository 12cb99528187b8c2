//! The Coulomb models against the Basilisk reference file.

use crate::common::*;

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
