//! Staging (eq 30, the separation impulse), and the modules' errors in the crate error.

use crate::common::*;

/// docs/model.md section 12: 150 kg, 3 separations of 10 kg every 2.5 h.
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

/// At most `MAX_SEPARATIONS` (100) separations: the 101st is refused (f0c9851 took
/// 60 000), and the scenario key's documented range says the same number.
#[test]
fn schedules_have_at_most_max_separations() {
    use cdock_core::param::Settings;
    use cdock_core::staging::{MAX_SEPARATIONS, StagingSettings};
    assert_eq!(MAX_SEPARATIONS, 100);
    let most = StageSchedule::try_new(150.0, 1.0, 60.0, MAX_SEPARATIONS).expect("valid");
    assert_eq!(most.separations(), 100);
    for n in [MAX_SEPARATIONS + 1, 60_000, u32::MAX] {
        assert_eq!(
            StageSchedule::try_new(150.0, 1e-9, 60.0, n),
            Err(StagingError::TooManySeparations { separations: n })
        );
    }
    let e = StageSchedule::try_new(150.0, 1e-9, 60.0, 60_000).unwrap_err();
    assert_eq!(
        e.to_string(),
        "N = 60000 separations; a schedule may have at most 100"
    );
    let key = StagingSettings::field("separations").expect("a key");
    assert_eq!(key.range.text, "0 to 100 (0 = unstaged)");
    assert!((key.range.ok)(100.0) && (key.range.ok)(0.0) && !(key.range.ok)(101.0));
    let bad = StagingSettings {
        separations: 60_000,
        ..StagingSettings::default()
    };
    let e = bad.validate().unwrap_err();
    assert_eq!((e.name, e.value), ("separations", 60_000.0));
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
