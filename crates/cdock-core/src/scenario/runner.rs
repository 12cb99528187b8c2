//! The parallel runner of many cases: a sweep's ([`super::Sweep::run`], `cdock sweep`) or
//! any list of scenarios (the Python package's `cdock.sweep`).
//!
//! Cases run on a local rayon pool; each case's result depends only on the case (every
//! case's inputs are fixed before the run, and nothing is shared between cases), and the
//! results are collected in case order, so they are the same, bit for bit, whatever the
//! number of threads or the order in which cases finish.

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;

/// The worker pool could not be started.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("cannot start worker threads: {0}")]
pub struct RunnerError(pub String);

/// What a caller watches and steers while cases run.
#[derive(Clone, Copy)]
pub struct Hooks<'a> {
    /// Called once after each case finishes, from the worker that ran it.
    pub progress: &'a (dyn Fn() + Sync),
    /// Polled before each case starts: once it is `true`, the cases not yet started are
    /// skipped (their result is `None`); running cases finish.
    pub cancel: Option<&'a AtomicBool>,
}

fn nothing() {}

impl Default for Hooks<'_> {
    /// No progress report, no cancellation.
    fn default() -> Self {
        Self {
            progress: &nothing,
            cancel: None,
        }
    }
}

impl core::fmt::Debug for Hooks<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Hooks")
            .field("cancel", &self.cancel)
            .finish_non_exhaustive()
    }
}

/// A pool of worker threads that runs cases in parallel.
#[derive(Debug)]
pub struct Runner {
    pool: rayon::ThreadPool,
}

impl Runner {
    /// A pool of `threads` workers (`None`: rayon's default, one per core).
    ///
    /// # Errors
    /// [`RunnerError`] if the threads cannot be started.
    pub fn new(threads: Option<usize>) -> Result<Self, RunnerError> {
        let mut pool = rayon::ThreadPoolBuilder::new();
        if let Some(n) = threads {
            pool = pool.num_threads(n);
        }
        let pool = pool.build().map_err(|e| RunnerError(e.to_string()))?;
        Ok(Self { pool })
    }

    /// The number of worker threads.
    #[must_use]
    pub fn threads(&self) -> usize {
        self.pool.current_num_threads()
    }

    /// `run(index, item)` for every item, in parallel; results in item order (`None` for
    /// an item skipped after a cancellation).
    pub fn map<T, R, F>(&self, items: &[T], run: F, hooks: Hooks<'_>) -> Vec<Option<R>>
    where
        T: Sync,
        R: Send,
        F: Fn(usize, &T) -> R + Sync,
    {
        self.pool.install(|| {
            items
                .par_iter()
                .enumerate()
                .map(|(i, item)| {
                    if hooks.cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                        return None;
                    }
                    let r = run(i, item);
                    (hooks.progress)();
                    Some(r)
                })
                .collect()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::AtomicUsize;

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
}
