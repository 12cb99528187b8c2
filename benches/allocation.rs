//! Criterion benches of the allocators (docs/model.md section 10) on the demo configuration
//! (docs/model.md section 12: six axes, point charges, +-20 kV, a 3 mA electron gun), over a
//! fixed set of seeded random demands: geometry 2.5-100 m in random directions, demands
//! from zero to beyond the actuators' reach. Each measurement allocates the whole set;
//! criterion reports the time per allocation (throughput in elements).
//!
//! The active-set allocator is measured cold (its warm start forgotten before every call)
//! over the set and on the set's median and slowest demand, and warm along the first hour
//! of the hybrid docking (the demands the simulation hands it, in order).
//!
//! The worst-case sample of issue 23 item 5 (`cdock_core::demo::allocation_sample`: the
//! whole hybrid docking from the nominal and two dispersed starts, with plasma currents and
//! the potential-difference limit, plus demands at the open voltage limit) is measured cold
//! with a gun (the hybrid configuration) and without (`docking_sample_gun`,
//! `docking_sample_no_gun`), each as a whole and on its slowest input; its median, p99 and
//! maximum per input are printed by `cargo run --release -p cdock-core --example
//! allocation_worst_case`.
//!
//! `cargo bench -p cdock-core --features clarabel --bench allocation`

use std::hint::black_box;

use cdock_core::allocation::{
    ActiveSetAllocator, Allocator, AllocatorConfig, ClarabelAllocator, Demand, SimplifiedAllocator,
    ThrusterLayout,
};
use cdock_core::coulomb::{CoulombInteraction, CoulombModel, SpherePair};
use cdock_core::demo::{SampleLayout, allocation_sample, demo};
use cdock_core::orbit::Mee;
use cdock_core::orbit::frames::rtn_axes;
use cdock_core::sim::{Actuation, simulate};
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

/// The hybrid demo's allocator configuration and the demands of its first hour, in order
/// (chaser RTN), rebuilt from its records at every control step.
fn hybrid_demands() -> (AllocatorConfig, Vec<Demand>) {
    let mut d = demo().expect("demo").allocated(20e3).expect("hybrid demo");
    d.config.duration_s = 3_600.0;
    d.config.record_every = 1;
    let run = simulate(&d.config, &mut d.controller(false).expect("controller")).expect("run");
    let Actuation::Allocated(a) = d.config.actuation else {
        unreachable!("the hybrid demo allocates")
    };
    let mee = |x: &[f64; 6]| Mee::try_new(x[0], x[1], x[2], x[3], x[4], x[5]).expect("MEE");
    let demands = run
        .records
        .iter()
        .filter(|r| r.t_s.fract() == 0.0)
        .map(|r| {
            let ts = mee(&r.target_mee)
                .to_cartesian(d.config.mu_m3_s2)
                .expect("target");
            let cs = mee(&r.chaser_mee)
                .to_cartesian(d.config.mu_m3_s2)
                .expect("chaser");
            let axes = rtn_axes(&cs).expect("axes");
            let mut demand = Demand::new(
                Vector3::from(r.demand_rtn_mps2) * r.mass_kg,
                axes.tr_mul(&(ts.r_m - cs.r_m)),
            );
            demand.environment_current_a = a.environment_current_a;
            demand
        })
        .collect();
    (a.config, demands)
}

/// The cold allocation of one demand (the warm start forgotten first).
fn cold(allocator: &mut ActiveSetAllocator, demand: &Demand) {
    allocator.reset_warm_start();
    let _ = black_box(allocator.allocate(black_box(demand)));
}

/// The active-set allocator cold over a set, and on its median and slowest demand (picked
/// by a timing pass; the pick may change between runs, the measurement is criterion's).
fn bench_cold(
    c: &mut Criterion,
    set: &str,
    allocator: &mut ActiveSetAllocator,
    demands: &[Demand],
) {
    let mut group = c.benchmark_group("allocation");
    group.throughput(Throughput::Elements(demands.len() as u64));
    group.bench_function(format!("active_set_cold/{set}"), |b| {
        b.iter(|| demands.iter().for_each(|d| cold(allocator, d)));
    });
    let mut timed: Vec<(std::time::Duration, usize)> = demands
        .iter()
        .enumerate()
        .map(|(k, d)| {
            let start = std::time::Instant::now();
            for _ in 0..50 {
                cold(allocator, d);
            }
            (start.elapsed(), k)
        })
        .collect();
    timed.sort();
    group.throughput(Throughput::Elements(1));
    for (name, pick) in [("median", timed.len() / 2), ("slowest", timed.len() - 1)] {
        let demand = demands[timed[pick].1];
        group.bench_function(format!("active_set_cold/{set}_{name}_demand"), |b| {
            b.iter(|| cold(allocator, &demand));
        });
    }
    group.finish();
}

/// The worst-case sample, cold, with a gun (the hybrid configuration) and without.
fn docking_sample(c: &mut Criterion) {
    let sample = allocation_sample(23, 2, 200).expect("sample");
    for (set, layout) in [
        ("docking_sample_gun", SampleLayout::Hybrid),
        ("docking_sample_no_gun", SampleLayout::NoGun),
    ] {
        let inputs: Vec<_> = sample.iter().filter(|s| s.layout == layout).collect();
        let mut allocator = ActiveSetAllocator::try_new(inputs[0].config).expect("allocator");
        let demands: Vec<Demand> = inputs.iter().map(|s| s.demand).collect();
        bench_cold(c, set, &mut allocator, &demands);
    }
}

fn allocation(c: &mut Criterion) {
    docking_sample(c);
    let config = demo_config();
    let (hybrid, trajectory) = hybrid_demands();
    {
        let mut warm = ActiveSetAllocator::try_new(hybrid).expect("active-set allocator");
        bench_one(
            c,
            "active_set_warm/hybrid_first_hour",
            &mut warm,
            &trajectory,
        );
    }
    let mut active_set = ActiveSetAllocator::try_new(config).expect("active-set allocator");
    let mut clarabel = ClarabelAllocator::try_new(config).expect("clarabel allocator");
    let mut simplified = SimplifiedAllocator::try_new(config).expect("simplified allocator");
    // "reachable": up to 0.3 of the reach (all 64 met); "mixed": up to 1.2 (26 of the 64
    // cannot be met and take the least-residual path).
    for (set, fraction) in [("reachable", 0.3), ("mixed", 1.2)] {
        let demands = demands(fraction);
        bench_cold(c, set, &mut active_set, &demands);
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
