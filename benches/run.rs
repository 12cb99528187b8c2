//! Criterion benches of whole scenario runs, as `cdock run` does them (the CLI adds only
//! the parsing of its arguments and the writing of the results): the built-in hybrid
//! docking (`scenarios/hybrid.toml`, 31,823 allocated control steps) and
//! `scenarios/per_axis.toml` (ideal actuation), each from its parsed scenario to the
//! in-memory result. Compare the runs of one sitting (the machine is shared).

use std::hint::black_box;

use cdock_core::scenario::{BUILTIN_TOML, Loaded, PER_AXIS_TOML};
use criterion::{Criterion, criterion_group, criterion_main};

fn whole_runs(c: &mut Criterion) {
    let mut group = c.benchmark_group("run");
    group.sample_size(20);
    for (name, text) in [
        ("hybrid_builtin", BUILTIN_TOML),
        ("per_axis", PER_AXIS_TOML),
    ] {
        let loaded = Loaded::from_text(text, name, name).unwrap();
        group.bench_function(name, |b| b.iter(|| black_box(&loaded).run().unwrap()));
    }
    group.finish();
}

criterion_group!(benches, whole_runs);
criterion_main!(benches);
