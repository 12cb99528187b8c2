//! Criterion benches of the error models (issue 21): the whole hybrid docking (the built-in
//! scenario, to docking) without `[uncertainty]`; with every model on at sigmas a
//! million times below `hybrid_uncertain.toml`'s (the same trajectory and allocator work
//! as without: what the models themselves cost, the draws, the navigation solution's
//! conversions, the delivered currents, the derivative refresh and the knowledge records);
//! and `hybrid_uncertain.toml` itself (noisy demands make the allocator's warm start fail
//! more often). Compare them as ratios within one run.

use std::hint::black_box;

use cdock_core::scenario::{BUILTIN_TOML, Scenario};
use criterion::{Criterion, criterion_group, criterion_main};

/// `hybrid_uncertain.toml`'s error models with every sigma times `k` (the delay kept).
fn errors(k: f64) -> String {
    format!(
        "[uncertainty]\nseed = 1\n\
         [uncertainty.navigation]\nposition_noise_m = [{p}, {p}, {p}]\nposition_bias_m = [{p}, {p}, {p}]\n\
         velocity_noise_mps = [{vn}, {vn}, {vn}]\nvelocity_bias_mps = [{vb}, {vb}, {vb}]\n\
         bias_time_constant_s = [600.0, 600.0, 600.0]\n\
         [uncertainty.sensing]\ntarget_scale = {s}\nchaser_scale = {s}\ntarget_noise_v = {n}\nchaser_noise_v = {n}\n\
         [uncertainty.actuators]\nemitter_scale = {e}\ngun_scale = {e}\ncurrent_noise = {c}\n\
         misalignment_rad = {m}\ndelay_steps = 1\n",
        p = 0.01 * k,
        vn = 5e-5 * k,
        vb = 2e-5 * k,
        s = 0.05 * k,
        n = 20.0 * k,
        e = 0.03 * k,
        c = 0.01 * k,
        m = 0.0044 * k,
    )
}

fn hybrid_docking(c: &mut Criterion) {
    let mut group = c.benchmark_group("uncertainty");
    group.sample_size(10);
    for (name, extra) in [
        ("hybrid_without_uncertainty", String::new()),
        ("hybrid_models_on_at_1e-6_sigma", errors(1e-6)),
        ("hybrid_uncertain", errors(1.0)),
    ] {
        let built = Scenario::from_toml_str(&format!("{BUILTIN_TOML}\n{extra}"))
            .unwrap()
            .build()
            .unwrap();
        group.bench_function(name, |b| b.iter(|| black_box(&built).simulate().unwrap()));
    }
    group.finish();
}

criterion_group!(benches, hybrid_docking);
criterion_main!(benches);
