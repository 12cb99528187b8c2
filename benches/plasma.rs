//! Criterion benches of the plasma in the loop (issue 13): the hybrid demo's first hour
//! (3600 allocated control steps) without a plasma, in the worst-case GEO eclipse with a
//! plan that ignores the plasma (two potential roots per step), and with `plan = "truth"`
//! (the allocation's fixed point over the plasma's current, then the roots). Compare them
//! as ratios within one run.

use std::hint::black_box;

use cdock_core::scenario::Scenario;
use criterion::{Criterion, criterion_group, criterion_main};

fn first_hour(plasma: &str) -> cdock_core::scenario::Built {
    let text =
        format!("[actuator]\nlimit = \"allocated\"\n[simulation]\nduration_s = 3600.0\n{plasma}");
    Scenario::from_toml_str(&text).unwrap().build().unwrap()
}

fn hybrid_first_hour(c: &mut Criterion) {
    let mut group = c.benchmark_group("plasma");
    group.sample_size(10);
    let worst = "[environment.plasma]\npreset = \"geo_worst_case\"\nillumination = \"eclipse\"\n";
    for (name, plasma) in [
        ("hybrid_first_hour_no_plasma", String::new()),
        (
            "hybrid_first_hour_worst_eclipse_plan_constant",
            worst.to_owned(),
        ),
        (
            "hybrid_first_hour_worst_eclipse_plan_truth",
            format!("{worst}plan = \"truth\"\n"),
        ),
    ] {
        let built = first_hour(&plasma);
        group.bench_function(name, |b| b.iter(|| black_box(&built).simulate().unwrap()));
    }
    group.finish();
}

criterion_group!(benches, hybrid_first_hour);
criterion_main!(benches);
