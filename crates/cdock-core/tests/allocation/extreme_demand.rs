//! A demanded force far beyond any reach (a controller far from its reference asked the
//! hybrid demo's 1e-4 N actuators for 1e10 N as a chaser closed on the target at 5 cm/s)
//! is allocated at its least residual like any unreachable demand. Before the cap on the
//! scaled demand (`Setup::scaled_demand`) the least-residual QP failed from 1e9 N on and
//! the allocator returned `ChargeBalanceInfeasible` at `V_c = 0` with `I_env = 0`.
//!
//! Far from the reachable set the nearest point of it barely moves with the demand's
//! length, so the allocation of an extreme demand (capped) is checked against that of a
//! demand 1e9 times shorter along the same direction (not capped), and both against the
//! limits and the charge balance.

use cdock_core::allocation::{AllocationStatus, Demand};
use nalgebra::Vector3;

use crate::common::*;

#[test]
fn extreme_demands_get_the_least_residual_allocation_of_their_direction() {
    let config = demo_config();
    // Every component beyond the reach already at 10 N, so the nearest reachable point is
    // the same corner for every length.
    let direction = Vector3::new(-0.3, -1.0, 0.2).normalize();
    // Target 5 m ahead along +T (chaser RTN), inside the demo's final distance and not.
    for target in [Vector3::new(0.0, 5.0, 0.0), Vector3::new(1.0, 12.0, -2.0)] {
        for (name, mut allocator) in allocators(config) {
            let mut at = |magnitude_n: f64, vc: Option<f64>| {
                let demand = Demand::new(direction * magnitude_n, target);
                let a = match vc {
                    Some(v) => allocator.allocate_at(&demand, v),
                    None => allocator.allocate(&demand),
                }
                .unwrap_or_else(|e| panic!("{name}: {magnitude_n} N at {vc:?}: {e}"));
                assert!(
                    matches!(a.status, AllocationStatus::Infeasible { .. }),
                    "{name}: {magnitude_n} N: {:?}",
                    a.status
                );
                assert_limits(&config, &demand, &a, name);
                assert_balance(&config, &demand, &a, name);
                // The residual is against the demand as given.
                let delivered = a.thrust_force_rtn_n + a.coulomb_force_rtn_n;
                let residual = (demand.force_rtn_n - delivered).norm();
                assert!(
                    (a.residual_n() - residual).abs() <= 1e-9 * residual,
                    "{name}"
                );
                delivered
            };
            let mut worst: f64 = 0.0;
            for vc in [Some(0.0), None] {
                let reference = at(10.0, vc);
                for magnitude in [1e6, 1e9, 1e10, 1e14, 1e150] {
                    let delivered = at(magnitude, vc);
                    let error = (delivered - reference).norm() / reference.norm();
                    worst = worst.max(error);
                    // The same corner: active set to 1e-12, clarabel to 8e-9.
                    assert!(
                        error <= 1e-6,
                        "{name}, target {target:?}, V_c {vc:?}: {magnitude} N delivers {delivered:?}, 10 N {reference:?} ({error:e})"
                    );
                }
            }
            println!("{name}, target {target:?}: largest relative change {worst:e}");
        }
    }
}

/// With both potential limits at 0 the reachable set is the box of the six emitters'
/// thrust at `V_c = 0`, `+-I_max c0` per axis, so the least-residual allocation of any
/// demand beyond it along `(-0.3, -1, 0.2)` is exactly its corner `(-f, -f, +f)`,
/// `f = I_max c0`, each of the three emitters on the demand's side at `I+ = I- = I_max/2`
/// (the least sum of squares that balances the charge), the others and the gun idle.
#[test]
fn extreme_demands_on_thrusters_alone_get_the_exact_corner() {
    let mut config = demo_config();
    config.chaser_voltage_max_v = 0.0;
    config.target_voltage_max_v = 0.0;
    let f = I_MAX_A * c_of(V_TH_V, Q_OVER_M);
    let direction = Vector3::new(-0.3, -1.0, 0.2).normalize();
    let corner = Vector3::new(-f, -f, f);
    for magnitude in [1e-3, 1.0, 1e4, 1e8, 1e12, 1e150] {
        let demand = Demand::new(direction * magnitude, Vector3::new(0.0, 5.0, 0.0));
        for (name, mut allocator) in allocators(config) {
            let a = allocator
                .allocate(&demand)
                .unwrap_or_else(|e| panic!("{name}: {magnitude} N: {e}"));
            let delivered = a.thrust_force_rtn_n + a.coulomb_force_rtn_n;
            // The least-residual problem weighs the current too, which pulls its point
            // off the corner by about `w I / |F - y|`: 1e-8 of f at the capped length
            // (1e3 times the reach), less for longer demands below the cap.
            assert!(
                (delivered - corner).amax() <= 1e-7 * f,
                "{name}: {magnitude} N delivers {delivered:?}, corner {corner:?}"
            );
            if name != "active-set" {
                // The least-residual problem weighs the current by a small factor, which
                // clarabel's tolerances resolve to 2e-4 relative only; its corner is
                // checked above.
                continue;
            }
            let expected = 3.0 * 2.0 * (I_MAX_A / 2.0).powi(2);
            assert!(
                (a.objective - expected).abs() <= 1e-7 * expected,
                "{name}: {magnitude} N: objective {} vs {expected}",
                a.objective
            );
        }
    }
}
