//! The cold allocation over the worst-case sample of issue 23 item 5
//! (`cdock_core::demo::allocation_sample`): median, p99 and maximum time per layout, with
//! the search's counters of the slowest inputs. Times are the least of three runs of each
//! input (the machine's other load aside); criterion measures the whole sample in
//! `benches/allocation.rs`. `ONLY=<index>` allocates that input alone, once.
//!
//! `cargo run --release -p cdock-core --example allocation_worst_case`

use std::time::Instant;

use cdock_core::allocation::{ActiveSetAllocator, Allocator};
use cdock_core::demo::{SampleLayout, allocation_sample};

fn main() -> Result<(), cdock_core::Error> {
    let start = Instant::now();
    let sample = allocation_sample(23, 2, 200)?;
    let only: Option<usize> = std::env::var("ONLY").ok().and_then(|s| s.parse().ok());
    let repeats = if only.is_some() { 1 } else { 3 };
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
        for (i, s) in sample.iter().enumerate() {
            if s.layout != layout || only.is_some_and(|k| k != i) {
                continue;
            }
            let mut a = ActiveSetAllocator::try_new(s.config)?;
            if only.is_some() {
                eprintln!("START {:?}", s.demand);
            }
            let mut best = f64::INFINITY;
            for _ in 0..repeats {
                a.reset_warm_start();
                let t = Instant::now();
                let _ = std::hint::black_box(a.allocate(std::hint::black_box(&s.demand)));
                best = best.min(t.elapsed().as_secs_f64() * 1e6);
            }
            times.push((best, i, a.last_search_stats()));
        }
        // The inputs inside the final distance (a potential-difference limit: a search
        // only with `final_potentials = "equal"`) apart from the others.
        let mut limited: Vec<f64> = times
            .iter()
            .filter(|t| sample[t.1].demand.max_potential_difference_v.is_some())
            .map(|t| t.0)
            .collect();
        let mut free: Vec<f64> = times
            .iter()
            .filter(|t| sample[t.1].demand.max_potential_difference_v.is_none())
            .map(|t| t.0)
            .collect();
        free.sort_by(f64::total_cmp);
        limited.sort_by(f64::total_cmp);
        if times.is_empty() {
            continue;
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
        let mut counts: Vec<(u64, u64)> = times
            .iter()
            .map(|t| (t.2.evaluations, t.2.bounds))
            .collect();
        let capped = times.iter().filter(|t| t.2.capped).count();
        counts.sort_by_key(|c| c.0);
        let evals = (
            counts[counts.len() / 2].0,
            counts[counts.len() * 99 / 100].0,
            counts[counts.len() - 1].0,
        );
        counts.sort_by_key(|c| c.1);
        let bounds = (
            counts[counts.len() / 2].1,
            counts[counts.len() * 99 / 100].1,
            counts[counts.len() - 1].1,
        );
        println!("  evaluations (median, p99, max) {evals:?}, bounds {bounds:?}, {capped} capped");
        for (what, set) in [
            ("without a potential-difference limit", &free),
            ("with one (inside the final distance)", &limited),
        ] {
            if let (Some(&median), Some(&max)) = (set.get(set.len() / 2), set.last()) {
                let p99 = set[((set.len() - 1) as f64 * 0.99).round() as usize];
                println!(
                    "  {what}: {} inputs, median {median:.1} us, p99 {p99:.1} us, max {max:.1} us",
                    set.len()
                );
            }
        }
        for (t, i, stats) in times.iter().rev().take(3) {
            println!("  {t:.1} us: input {i} {:?}: {stats:?}", sample[*i].kind);
        }
    }
    Ok(())
}
