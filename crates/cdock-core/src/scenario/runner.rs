//! The parallel runner of many cases: a sweep's ([`super::Sweep::run`], `cdock sweep`) or
//! any list of scenarios (the Python package's `cdock.sweep`).
//!
//! Cases run on a local rayon pool; each case's result depends only on the case (every
//! case's inputs are fixed before the run, and nothing is shared between cases), and the
//! results are collected in case order, so they are the same, bit for bit, whatever the
//! number of threads or the order in which cases finish.

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;

/// The most worker threads a [`Runner`] starts (`cdock sweep --threads`, the Python
/// package's `workers`): far more than any machine's cores, and far below what an
/// operating system lets a process start (tens of thousands of threads exhausted the
/// memory of the 2-core, 24 GiB development machine, and hung or panicked).
pub const MAX_THREADS: usize = 1024;

/// The worker pool could not be started.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum RunnerError {
    /// A thread count outside `1..=MAX_THREADS`.
    #[error("{0} worker threads asked for; allowed: 1 to {MAX_THREADS}")]
    Threads(usize),
    /// The operating system could not start the threads.
    #[error("cannot start worker threads: {0}")]
    Start(String),
}

/// What a caller watches and steers while cases run.
#[derive(Clone, Copy)]
pub struct Hooks<'a> {
    /// Called once after each case finishes, from the worker that ran it.
    pub progress: &'a (dyn Fn() + Sync),
    /// Polled before each case starts: once it is `true`, the cases not yet started are
    /// skipped (their result is `None`). The `run` closure of [`Runner::map`] may poll it
    /// too, to stop a running case ([`super::Sweep::run`] and the Python package's sweep
    /// pass it to [`super::Loaded::run_cancellable`], which polls it every control step).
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
    /// A pool of `threads` workers (`None`: rayon's default, one per core, at most
    /// [`MAX_THREADS`]).
    ///
    /// # Errors
    /// [`RunnerError::Threads`] for a count outside `1..=MAX_THREADS`,
    /// [`RunnerError::Start`] if the threads cannot be started.
    pub fn new(threads: Option<usize>) -> Result<Self, RunnerError> {
        if let Some(n) = threads.filter(|n| !(1..=MAX_THREADS).contains(n)) {
            return Err(RunnerError::Threads(n));
        }
        let n = threads.unwrap_or_else(|| rayon::current_num_threads().min(MAX_THREADS));
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| RunnerError::Start(e.to_string()))?;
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
