//! Criterion benches of the hot paths: one PTSMC step, one truth-dynamics evaluation,
//! and a whole demo docking run (docs/model.md section 12).

use std::hint::black_box;

use cdock_core::control::{ControlInput, Controller};
use cdock_core::demo::demo;
use cdock_core::sim::{Dynamics, HeldCommand, STATE_DIM, simulate};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{SVector, Vector3};

fn controller_step(c: &mut Criterion) {
    let d = demo().unwrap();
    let mut ctrl = d.controller(true).unwrap();
    let input = ControlInput {
        t_s: 100.0,
        target: d.config.target,
        chaser: d.config.chaser,
        mass_kg: 150.0,
    };
    c.bench_function("ptsmc_step", |b| {
        b.iter(|| ctrl.step(black_box(&input)).unwrap())
    });
}

fn dynamics_evaluation(c: &mut Criterion) {
    let d = demo().unwrap();
    let dynamics = Dynamics {
        mu: d.config.mu_m3_s2,
        target: d.config.target_perturbations,
        chaser: d.config.chaser_perturbations,
        command: HeldCommand::Acceleration(Vector3::new(1e-7, -2e-7, 3e-8)),
    };
    let mut y = SVector::<f64, STATE_DIM>::zeros();
    y.fixed_rows_mut::<6>(0)
        .copy_from(&d.config.target.to_vector());
    y.fixed_rows_mut::<6>(6)
        .copy_from(&d.config.chaser.to_vector());
    c.bench_function("dynamics_rate_two_craft_j2", |b| {
        b.iter(|| dynamics.rate(black_box(10.0), black_box(&y)).unwrap())
    });
}

fn demo_run(c: &mut Criterion) {
    let d = demo().unwrap();
    let mut group = c.benchmark_group("demo");
    group.sample_size(10);
    group.bench_function("ptsmc_limited_docking_run", |b| {
        b.iter(|| simulate(black_box(&d.config), &mut d.controller(true).unwrap()).unwrap())
    });
    // The hybrid demo (every control step allocated by the no_std active set), its first
    // hour: 3600 allocations, the run's cost per simulated hour.
    let mut hybrid = d.allocated(20e3).unwrap();
    hybrid.config.duration_s = 3_600.0;
    group.bench_function("hybrid_allocated_first_hour", |b| {
        b.iter(|| {
            simulate(
                black_box(&hybrid.config),
                &mut hybrid.controller(false).unwrap(),
            )
            .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, controller_step, dynamics_evaluation, demo_run);
criterion_main!(benches);
