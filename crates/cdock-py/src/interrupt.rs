//! Long calls that Ctrl-C stops: the work runs on a worker thread, without the GIL, while
//! the calling thread waits for it in slices of [`POLL`] and, between slices, lets Python
//! run its signal handlers ([`Python::check_signals`]). When a handler raises (Ctrl-C's
//! `KeyboardInterrupt`), the work's cancellation flag is set, the worker is joined (the
//! simulation polls the flag every control step, the allocator every row, so it stops
//! within a step) and the handler's exception is raised in place of the result.
//!
//! Python runs signal handlers only in the main thread: a call from another thread (a
//! Dask worker thread, say) is stopped only by [`cancel_running`], which stops every
//! call running in the process (`cdock.distributed.sweep` uses it for its in-process
//! cluster after Ctrl-C).

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Condvar, Mutex, MutexGuard, PoisonError};
use std::time::Duration;

use pyo3::prelude::*;

use crate::errors::BindError;

/// How long the calling thread waits for the work between two looks at Python's signals.
pub const POLL: Duration = Duration::from_millis(50);

/// Bumped by [`cancel_running`]: a call started before the bump stops.
static GENERATION: AtomicU64 = AtomicU64::new(0);

/// Stops every interruptible call running in this process, on any thread: each raises
/// `KeyboardInterrupt` within [`POLL`] plus a control step.
pub fn cancel_running() {
    GENERATION.fetch_add(1, Ordering::SeqCst);
}

/// Where the worker leaves its result.
struct Slot<T> {
    value: Mutex<Option<T>>,
    ready: Condvar,
}

/// The value of `m`, even if a thread that held it panicked (the allocator's rows start
/// cold, a slot holds a whole result or none).
pub fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Runs `work(cancel)` on a worker thread with the GIL released, and returns its result;
/// a signal handler's exception (Ctrl-C: `KeyboardInterrupt`) is returned instead within
/// [`POLL`] plus the time `work` takes to see `cancel` (it must poll it).
///
/// # Errors
/// The exception a signal handler raised while `work` ran, or a `CdockError` if the
/// worker thread could not start or stopped without a result.
pub fn interruptible<T, F>(py: Python<'_>, work: F) -> PyResult<T>
where
    T: Send,
    F: FnOnce(&AtomicBool) -> T + Send,
{
    let cancel = AtomicBool::new(false);
    let generation = GENERATION.load(Ordering::SeqCst);
    let slot = Slot {
        value: Mutex::new(None),
        ready: Condvar::new(),
    };
    std::thread::scope(|s| {
        let (cancel, slot) = (&cancel, &slot);
        let worker = std::thread::Builder::new()
            .name("cdock-work".to_owned())
            .spawn_scoped(s, move || {
                let v = work(cancel);
                *lock(&slot.value) = Some(v);
                slot.ready.notify_all();
            })
            .map_err(|e| BindError::Other(format!("cannot start a worker thread: {e}")))?;
        loop {
            let got = py.detach(|| {
                let guard = lock(&slot.value);
                let (mut guard, _) = slot
                    .ready
                    .wait_timeout_while(guard, POLL, |v| v.is_none())
                    .unwrap_or_else(PoisonError::into_inner);
                guard.take()
            });
            if let Some(v) = got {
                let _ = py.detach(|| worker.join());
                return Ok(v);
            }
            if worker.is_finished() {
                // Finished between the wait and this look, or stopped without a result.
                let _ = py.detach(|| worker.join());
                return lock(&slot.value).take().ok_or_else(|| {
                    BindError::Other("internal error: the worker stopped without a result".into())
                        .into()
                });
            }
            let signalled = py.check_signals().err().or_else(|| {
                (GENERATION.load(Ordering::SeqCst) != generation).then(|| {
                    pyo3::exceptions::PyKeyboardInterrupt::new_err(
                        "cancelled: every running cdock call in this process was stopped",
                    )
                })
            });
            if let Some(e) = signalled {
                cancel.store(true, Ordering::Relaxed);
                let _ = py.detach(|| worker.join());
                return Err(e);
            }
        }
    })
}

/// Makes numpy's C API ready (imports numpy, reads its API capsule and sets up the
/// `numpy` crate's shared borrow checker) while nothing can go wrong, at module import:
/// the `numpy` crate does both on first use and panics if that fails, and a first use
/// right after Ctrl-C failed with the pending `KeyboardInterrupt` ("Failed to access
/// NumPy array API capsule"), a `PanicException`.
///
/// # Errors
/// The import's error, or an `ImportError` if the capsule cannot be read.
pub fn init_numpy(py: Python<'_>) -> PyResult<()> {
    py.check_signals()?;
    numpy::get_array_module(py)?;
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        use numpy::PyArrayMethods;
        // The first array reads the API capsule, the first borrow sets up the checker.
        drop(numpy::PyArray1::<f64>::zeros(py, [0], false).readonly());
    }))
    .map_err(|_| {
        pyo3::exceptions::PyImportError::new_err("cdock: cannot read numpy's C API capsule")
    })
}
