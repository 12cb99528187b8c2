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

/// Issue 14 (class 3): a sweep's running cases stop too once the flag is set (each polls
/// it every control step), and come back `Cancelled`; on main they ran to their end (the
/// flag only skipped cases not yet started), so a cancelled sweep took as long as its
/// slowest running case. Here the flag is set before the run: every case is cancelled
/// whether or not the pool starts it.
#[test]
fn a_cancelled_sweep_stops_its_running_cases() {
    let text = "[sweep]\nname = \"c\"\nsamples = 3\n[[parameter]]\npath = \"simulation.duration_s\"\nvalues = [72000.0]\n";
    let sweep = Sweep::parse(text, "<test>", "c", |_| Err("no base file".to_owned())).unwrap();
    let cancel = AtomicBool::new(true);
    let case = sweep.case(0);
    assert_eq!(
        sweep.run_case_cancellable(&case, Some(&cancel)),
        CaseOutcome::Cancelled
    );
    let hooks = Hooks {
        cancel: Some(&cancel),
        ..Hooks::default()
    };
    let runs = sweep.run(&Runner::new(Some(2)).unwrap(), hooks);
    assert!(!runs.is_empty());
    assert!(
        runs.iter().all(|r| r.outcome == CaseOutcome::Cancelled),
        "{runs:?}"
    );
}

/// A running case sees the flag: set from another thread while the case runs, the case
/// stops long before its end.
///
/// The case is the hybrid docking with a 20 ms control period: 1.6 million control steps
/// of simulated time to docking, seconds of work even in release, against the
/// microseconds between the two threads' meeting and the flag. So the run cannot end
/// before the flag is set on any machine within orders of magnitude of this one, and
/// nothing here sleeps. If the flag were never read the run would dock, and the test
/// fails (bounded by that run's length, never a hang). The control step at which a set
/// flag stops a run is pinned exactly in `tests/sim.rs`.
///
/// Until issue 20 this test slept 100 ms before the flag on the 1 s demo, which docks in
/// under 100 ms: it failed on a quiet machine.
#[test]
fn a_flag_set_during_a_case_stops_it() {
    let text = format!("{BUILTIN_TOML}\n[simulation]\ncontrol_period_s = 0.02\n");
    let loaded = Loaded::from_text(&text, "<long hybrid>", "long").unwrap();
    let cancel = AtomicBool::new(false);
    let meet = std::sync::Barrier::new(2);
    let result = std::thread::scope(|s| {
        let run = s.spawn(|| {
            meet.wait();
            loaded.run_cancellable(&cancel)
        });
        meet.wait();
        cancel.store(true, Ordering::Relaxed);
        run.join().unwrap()
    });
    match result.map_err(|e| e.source.clone()) {
        Err(Some(cdock_core::Error::Sim(cdock_core::sim::SimError::Cancelled { t_s }))) => {
            // Cancelled at all means the running case read the flag (unread, it docks at
            // about 31 800 s and returns Ok). No bound on how soon: a loaded machine may
            // hold this thread for a while after the meeting.
            assert!(t_s < 31_000.0, "stopped at t = {t_s} s");
        }
        Ok(r) => panic!(
            "the flag was not read: the run ended, {:?} at {} s",
            r.summary.outcome, r.summary.end_time_s
        ),
        Err(other) => panic!("not cancelled: {other:?}"),
    }
}
