//! The in-place set-up of issue 23 (a caller-owned workspace): an allocator built with
//! `CertifiedAllocator::init_in` or set up again with `init` allocates, call for call and
//! bit for bit, as one made by `try_new`, and `OnboardState::step` is the controller's step
//! followed by `allocate_command`, as the simulation calls them.

use std::mem::MaybeUninit;

use cdock_core::allocation::{
    ActiveSetAllocator, AllocationError, Allocator, AllocatorConfig, Demand,
};
use cdock_core::constants::MU_EARTH_M3_S2;
use cdock_core::control::{ControlInput, Controller};
use cdock_core::demo::{demo_allocated_controller, demo_allocator_config, demo_potential_rules};
use cdock_core::onboard::{OnboardState, allocate_command};
use cdock_core::orbit::{CartesianState, Mee};
use nalgebra::Vector3;

/// A run of demands that drift by parts per million from step to step (warm starts),
/// jump every ten steps (cold searches), with a commanded potential every seventh step.
fn demands() -> Vec<(Demand, Option<f64>)> {
    let mut out = Vec::new();
    let mut force = Vector3::new(2e-5, -3e-5, 1e-6);
    let mut position = Vector3::new(0.5, -20.0, 0.3);
    for k in 0..60_u32 {
        let s = f64::from(k);
        if k % 10 == 9 {
            force = Vector3::new((0.7 * s).sin(), (1.3 * s).cos(), 0.2) * 4e-5;
        }
        force += Vector3::new(1e-11 * s, -2e-11, 3e-12);
        position += Vector3::new(0.0, 0.05, 0.0);
        let held = (k % 7 == 3).then_some(-2_000.0 + 100.0 * s);
        out.push((Demand::new(force, position), held));
    }
    out
}

fn run(
    allocator: &mut ActiveSetAllocator,
) -> Vec<Result<cdock_core::allocation::Allocation, AllocationError>> {
    demands()
        .iter()
        .enumerate()
        .map(|(k, (d, held))| {
            if k == 30 {
                allocator.reset_warm_start();
            }
            match held {
                Some(v) => allocator.allocate_at(d, *v),
                None => allocator.allocate(d),
            }
        })
        .collect()
}

fn config() -> AllocatorConfig {
    demo_allocator_config(20e3).unwrap()
}

#[test]
fn init_in_allocates_as_try_new() {
    let want = run(&mut ActiveSetAllocator::try_new(config()).unwrap());
    assert!(want.iter().filter(|r| r.is_ok()).count() >= 50);
    let mut slot = Box::new(MaybeUninit::<ActiveSetAllocator>::uninit());
    let allocator = ActiveSetAllocator::init_in(&mut slot, &config()).unwrap();
    assert_eq!(run(allocator), want);
}

/// A used allocator set up again for another configuration allocates as a fresh one of
/// that configuration (no warm start, no hot start carried over), and back. (With
/// `Objective::TotalCurrent` a used allocator differs from a fresh one in the last bits
/// even after `reset_warm_start`, as on main: the proximal LP iterations of the QP read
/// entries of its workspace beyond the problem's variables that an earlier, larger
/// problem left.)
#[test]
fn init_sets_a_used_allocator_up_afresh() {
    let mut other = config();
    other.gun_weight = 0.1;
    other.chaser_voltage_max_v = 5e3;
    let want_other = run(&mut ActiveSetAllocator::try_new(other).unwrap());
    let want = run(&mut ActiveSetAllocator::try_new(config()).unwrap());
    assert_ne!(want_other, want);
    let mut allocator = ActiveSetAllocator::try_new(config()).unwrap();
    run(&mut allocator);
    allocator.init(&other).unwrap();
    assert_eq!(run(&mut allocator), want_other);
    allocator.init(&config()).unwrap();
    assert_eq!(run(&mut allocator), want);
}

/// A bad configuration is refused with `try_new`'s error, and `init` leaves the
/// allocator as it was.
#[test]
fn a_bad_configuration_is_refused_in_place() {
    let mut bad = config();
    bad.chaser_voltage_max_v = f64::NAN;
    // The error names the NaN value: compared as text (NaN != NaN).
    let want = format!("{:?}", ActiveSetAllocator::try_new(bad).unwrap_err());
    assert!(want.contains("chaser_voltage_max_v"), "{want}");
    let mut slot = MaybeUninit::<ActiveSetAllocator>::uninit();
    let refused = ActiveSetAllocator::init_in(&mut slot, &bad).map(|_| ());
    assert_eq!(format!("{:?}", refused.unwrap_err()), want);
    let mut allocator = ActiveSetAllocator::try_new(config()).unwrap();
    assert_eq!(format!("{:?}", allocator.init(&bad).unwrap_err()), want);
    assert_eq!(allocator.config().chaser_voltage_max_v, 20e3);
    assert_eq!(
        run(&mut allocator),
        run(&mut ActiveSetAllocator::try_new(config()).unwrap())
    );
    let mut state = MaybeUninit::<OnboardState>::uninit();
    let refused = OnboardState::init_in(
        &mut state,
        demo_allocated_controller().unwrap(),
        &bad,
        demo_potential_rules(),
        MU_EARTH_M3_S2,
    );
    assert_eq!(
        format!("{:?}", refused.map(|_| ()).unwrap_err()),
        format!("Allocation({want})")
    );
}

/// Chaser states around a GEO target: 50 m behind on V-bar closing to 2.42 m (inside the
/// final distance, where the potential is held at zero), as MEE.
fn inputs() -> Vec<ControlInput> {
    let r = 42_164_000.0;
    let v = (MU_EARTH_M3_S2 / r).sqrt();
    let target =
        CartesianState::try_new(Vector3::new(r, 0.0, 0.0), Vector3::new(0.0, v, 0.0)).unwrap();
    (0..40_u32)
        .map(|k| {
            let behind = 50.0 - 1.22 * f64::from(k);
            let chaser = CartesianState::try_new(
                Vector3::new(r, -behind, 0.1),
                Vector3::new(0.0, v + 1e-3, 0.0),
            )
            .unwrap();
            ControlInput {
                t_s: 10.0 * f64::from(k),
                target: Mee::from_cartesian(&target, MU_EARTH_M3_S2).unwrap(),
                chaser: Mee::from_cartesian(&chaser, MU_EARTH_M3_S2).unwrap(),
                mass_kg: 100.0,
            }
        })
        .collect()
}

#[test]
fn onboard_step_is_the_controller_then_allocate_command() {
    let mut controller = demo_allocated_controller().unwrap();
    let mut allocator = ActiveSetAllocator::try_new(config()).unwrap();
    let rules = demo_potential_rules();
    let mut slot = Box::new(MaybeUninit::<OnboardState>::uninit());
    let state = OnboardState::init_in(
        &mut slot,
        demo_allocated_controller().unwrap(),
        &config(),
        rules,
        MU_EARTH_M3_S2,
    )
    .unwrap();
    assert_eq!(*state.rules(), rules);
    assert_eq!(state.mu_m3_s2(), MU_EARTH_M3_S2);
    let mut held = 0;
    for input in inputs() {
        let command = controller.step(&input).unwrap();
        let allocation =
            allocate_command(&mut allocator, &rules, MU_EARTH_M3_S2, &input, &command).unwrap();
        let (got_command, got_allocation) = state.step(&input).unwrap();
        assert_eq!(got_command, command);
        assert_eq!(got_allocation, allocation);
        if allocation.chaser_potential_v == 0.0 {
            held += 1;
        }
    }
    // The last steps are inside the final distance (5 m): the potential held at zero.
    assert!(held >= 3, "{held} steps at V_c = 0");
}
