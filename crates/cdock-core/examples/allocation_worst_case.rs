//! The cold allocation over the worst-case sample of issue 23 item 5
//! (`cdock_core::demo::allocation_sample`): median, p99 and maximum time per layout, with
//! the search's counters of the slowest inputs. Times are the least of three runs of each
//! input (the machine's other load aside); criterion measures the whole sample in
//! `benches/allocation.rs`.
//!
//! `cargo run --release -p cdock-core --example allocation_worst_case`

use std::time::Instant;

use cdock_core::allocation::{ActiveSetAllocator, Allocator};
use cdock_core::demo::{SampleLayout, allocation_sample};

fn main() -> Result<(), cdock_core::Error> {
    let start = Instant::now();
    let sample = allocation_sample(23, 2, 200)?;
    println!(
        "{} inputs, drawn in {:.1} s",
        sample.len(),
        start.elapsed().as_secs_f64()
    );
    for layout in [
        SampleLayout::Hybrid,
        SampleLayout::PointCharge,
        SampleLayout::NoGun,
    ] {
        let mut times = Vec::new();
        let mut allocator: Option<ActiveSetAllocator> = None;
        for (i, s) in sample
            .iter()
            .enumerate()
            .filter(|(_, s)| s.layout == layout)
        {
            let a = allocator.get_or_insert(ActiveSetAllocator::try_new(s.config)?);
            let mut best = f64::INFINITY;
            for _ in 0..3 {
                a.reset_warm_start();
                let t = Instant::now();
                let _ = std::hint::black_box(a.allocate(std::hint::black_box(&s.demand)));
                best = best.min(t.elapsed().as_secs_f64() * 1e6);
            }
            times.push((best, i, a.last_search_stats()));
        }
        times.sort_by(|a, b| a.0.total_cmp(&b.0));
        let at = |q: f64| times[((times.len() - 1) as f64 * q).round() as usize].0;
        println!(
            "{layout:?}: {} inputs, median {:.1} us, p99 {:.1} us, max {:.1} us",
            times.len(),
            at(0.5),
            at(0.99),
            at(1.0)
        );
        for (t, i, stats) in times.iter().rev().take(3) {
            println!("  {t:.1} us: input {i} {:?}: {stats:?}", sample[*i].kind);
        }
    }
    Ok(())
}
