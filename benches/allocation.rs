//! Criterion benches of the allocators (MODEL.md section 10) on the demo configuration
//! (MODEL.md section 12: six axes, point charges, +-20 kV, a 3 mA electron gun), over a
//! fixed set of seeded random demands: geometry 2.5-100 m in random directions, demands
//! from zero to beyond the actuators' reach. Each measurement allocates the whole set;
//! criterion reports the time per allocation (throughput in elements).
//!
//! `cargo bench -p cdock-core --features clarabel --bench allocation`

use std::hint::black_box;

use cdock_core::allocation::{
    ActiveSetAllocator, Allocator, AllocatorConfig, ClarabelAllocator, Demand, SimplifiedAllocator,
    ThrusterLayout,
};
use cdock_core::coulomb::{CoulombInteraction, CoulombModel, SpherePair};
use cdock_core::thruster::{ChargeGun, Electrospray, GunKind};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Demands in the fixed set.
const DEMANDS: usize = 64;

fn demo_config() -> AllocatorConfig {
    let thrusters = Electrospray::six_axis(0.5e-3, 1500.0, 5e5).expect("six-axis layout");
    let layout = ThrusterLayout::try_new(&thrusters).expect("layout");
    let spheres = SpherePair::try_new(1.0, 1.0).expect("spheres");
    let coulomb = CoulombInteraction::try_new(spheres, CoulombModel::PointCharge).expect("model");
    let mut config = AllocatorConfig::new(layout, coulomb, 20e3, 20e3);
    config.gun = Some(ChargeGun::try_new(GunKind::Electron, 30e3, 3e-3).expect("gun"));
    config
}

fn unit(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let n = v.norm();
        if n > 0.1 && n <= 1.0 {
            return v / n;
        }
    }
}

/// The fixed demands: force up to `fraction` times the reach (thrust box at 20 kV plus
/// the largest Coulomb force at that distance); with 1.2 some are infeasible.
fn demands(fraction: f64) -> Vec<Demand> {
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    (0..DEMANDS)
        .map(|_| {
            let d = rng.random_range(2.5..100.0);
            let reach = 3f64.sqrt() * 0.5e-3 * (2.0 * 21_500.0 / 5e5_f64).sqrt()
                + 20e3 * 20e3 / (8.987_551_792_3e9 * d * d);
            Demand::new(
                unit(&mut rng) * rng.random_range(0.0..fraction) * reach,
                unit(&mut rng) * d,
            )
        })
        .collect()
}

fn bench_one(c: &mut Criterion, name: &str, allocator: &mut dyn Allocator, demands: &[Demand]) {
    let mut group = c.benchmark_group("allocation");
    group.throughput(Throughput::Elements(demands.len() as u64));
    group.bench_function(name, |b| {
        b.iter(|| {
            for demand in demands {
                // Infeasible demands are results, not errors; nothing here fails.
                let _ = black_box(allocator.allocate(black_box(demand)));
            }
        });
    });
    group.finish();
}

fn allocation(c: &mut Criterion) {
    let config = demo_config();
    let mut active_set = ActiveSetAllocator::try_new(config).expect("active-set allocator");
    let mut clarabel = ClarabelAllocator::try_new(config).expect("clarabel allocator");
    let mut simplified = SimplifiedAllocator::try_new(config).expect("simplified allocator");
    // "reachable": up to 0.3 of the reach (all 64 met); "mixed": up to 1.2 (26 of the 64
    // cannot be met and take the least-residual path).
    for (set, fraction) in [("reachable", 0.3), ("mixed", 1.2)] {
        let demands = demands(fraction);
        bench_one(c, &format!("active_set/{set}"), &mut active_set, &demands);
        bench_one(
            c,
            &format!("simplified_eq71/{set}"),
            &mut simplified,
            &demands,
        );
        bench_one(c, &format!("clarabel/{set}"), &mut clarabel, &demands);
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = allocation
}
criterion_main!(benches);
