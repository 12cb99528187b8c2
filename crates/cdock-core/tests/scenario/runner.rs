//! Tests of `cdock_core::scenario::runner`.

#[allow(unused_imports)]
use cdock_core::scenario::runner::*;
#[allow(unused_imports)]
use cdock_core::scenario::*;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

#[test]
fn results_are_in_item_order_for_any_thread_count() {
    let items: Vec<u64> = (0..64).collect();
    // A case whose cost varies, so that cases finish out of order.
    let work = |i: usize, x: &u64| (0..(x % 7) * 1000).fold(i as u64, |a, b| a ^ (b * x));
    let serial: Vec<Option<u64>> = items
        .iter()
        .enumerate()
        .map(|(i, x)| Some(work(i, x)))
        .collect();
    for threads in [Some(1), Some(2), Some(5), None] {
        let done = AtomicUsize::new(0);
        let count = || {
            done.fetch_add(1, Ordering::Relaxed);
        };
        let hooks = Hooks {
            progress: &count,
            cancel: None,
        };
        let runner = Runner::new(threads).unwrap();
        assert_eq!(runner.map(&items, work, hooks), serial, "{threads:?}");
        assert_eq!(done.load(Ordering::Relaxed), items.len());
    }
}

#[test]
fn a_cancelled_run_skips_the_cases_not_started() {
    let cancel = AtomicBool::new(false);
    let hooks = Hooks {
        cancel: Some(&cancel),
        ..Hooks::default()
    };
    let items: Vec<usize> = (0..32).collect();
    // One worker: cases start in order, and case 3 cancels the rest.
    let out = Runner::new(Some(1)).unwrap().map(
        &items,
        |i, _| {
            if i == 3 {
                cancel.store(true, Ordering::Relaxed);
            }
            i
        },
        hooks,
    );
    let ran: Vec<usize> = out.iter().flatten().copied().collect();
    assert_eq!(ran, [0, 1, 2, 3]);
    assert_eq!(out.len(), items.len());
}
