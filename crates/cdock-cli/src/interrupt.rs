//! SIGINT (Ctrl-C) and SIGTERM during `cdock run`, `cdock sweep` and `cdock design`: a
//! watcher thread (on Unix `signal_hook::iterator::Signals`; on Windows the `ctrlc`
//! crate's console handler, for Ctrl-C and Ctrl-Break, reported as SIGINT) sets the
//! core's cancellation flag, which the
//! simulation polls before every control step
//! ([`cdock_core::scenario::Loaded::run_cancellable`]), so the command stops within a
//! control step, writes nothing, and exits with `128 + signal` (130 for SIGINT, 143 for
//! SIGTERM). A second signal ends the process at once, with the same code.
//!
//! The flag is only armed while simulations run ([`armed`]); a signal at any other time
//! (writing the results, say) ends the process at once with `128 + signal`, as the
//! signal's default action would, after removing what this process made beside the
//! results folder ([`remove_on_signal`]: its staging folder and lock file). A signal
//! during the swap of the results folder ([`uninterrupted`]) waits for the swap to end,
//! so the folder holds either the previous results or the new ones.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};
use std::sync::{Mutex, MutexGuard, OnceLock, PoisonError};

#[cfg(unix)]
use signal_hook::consts::{SIGINT, SIGTERM};

/// SIGINT's number where the platform has no signals (Windows): Ctrl-C and Ctrl-Break
/// are reported as it, so the exit code is 130 on every platform.
#[cfg(not(unix))]
const SIGINT: i32 = 2;
/// SIGTERM's number where the platform has no signals (named in messages only).
#[cfg(not(unix))]
const SIGTERM: i32 = 15;

use crate::error::CliError;

/// The cancellation flag the runs poll.
static CANCEL: AtomicBool = AtomicBool::new(false);
/// Whether a simulation is running (a signal then sets [`CANCEL`]).
static ARMED: AtomicBool = AtomicBool::new(false);
/// The first signal received while armed (0: none).
static SIGNAL: AtomicI32 = AtomicI32::new(0);
/// The watcher, installed once per process.
static WATCHER: OnceLock<Result<(), String>> = OnceLock::new();

/// What a signal that ends the process removes first: this process's staging folders and
/// lock files. Held by [`uninterrupted`] while a results folder is swapped.
static REMOVE_ON_SIGNAL: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn removals() -> MutexGuard<'static, Vec<PathBuf>> {
    REMOVE_ON_SIGNAL
        .lock()
        .unwrap_or_else(PoisonError::into_inner)
}

/// Removes `path` (a folder with its contents, or a file) if a signal ends the process.
pub fn remove_on_signal(path: &Path) {
    removals().push(path.to_path_buf());
}

/// No longer removes `path` on a signal (the command removed it, or it is kept).
pub fn keep_on_signal(path: &Path) {
    removals().retain(|p| p != path);
}

/// Runs `work` with an ending signal held off until it returns (the swap of a results
/// folder: a few renames).
pub fn uninterrupted<R>(work: impl FnOnce() -> R) -> R {
    let _held = removals();
    work()
}

/// Ends the process as `signal`'s default action would (exit `128 + signal`, with a
/// message), after removing what [`remove_on_signal`] named.
fn exit_on(signal: i32) -> ! {
    let paths = removals();
    for p in paths.iter() {
        let _ = if p.is_dir() {
            std::fs::remove_dir_all(p)
        } else {
            std::fs::remove_file(p)
        };
    }
    eprintln!("interrupted by {}", name(signal));
    std::process::exit(128 + signal);
}

/// Test hook (not for users): a file that `cdock` creates once the watcher is armed,
/// just before the simulations start, so that a test signals a running simulation and
/// never one still starting (a signal before that ends the process at once).
pub const TEST_ARMED_FILE_ENV: &str = "CDOCK_TEST_ARMED_FILE";

fn name(signal: i32) -> &'static str {
    match signal {
        SIGINT => "SIGINT (Ctrl-C)",
        SIGTERM => "SIGTERM",
        _ => "a signal",
    }
}

/// Installs the watcher thread of SIGINT and SIGTERM (once per process): from then on a
/// signal stops a running simulation ([`armed`]) or ends the process cleanly.
///
/// # Errors
/// [`CliError::Internal`] if the signals cannot be watched.
pub fn install() -> Result<(), CliError> {
    WATCHER
        .get_or_init(watch)
        .clone()
        .map_err(|e| CliError::Internal(format!("error: cannot handle signals: {e}")))
}

/// What the watcher does with `signal`: the first one while a simulation runs stops it;
/// any other ends the process now, as the signal's default action would, leaving nothing
/// of this process beside the results folder.
fn on_signal(signal: i32) {
    let first = SIGNAL
        .compare_exchange(0, signal, Ordering::SeqCst, Ordering::SeqCst)
        .is_ok();
    if first && ARMED.load(Ordering::SeqCst) {
        CANCEL.store(true, Ordering::SeqCst);
    } else {
        exit_on(signal);
    }
}

/// Starts the watcher thread of SIGINT and SIGTERM.
#[cfg(unix)]
fn watch() -> Result<(), String> {
    let mut signals =
        signal_hook::iterator::Signals::new([SIGINT, SIGTERM]).map_err(|e| e.to_string())?;
    std::thread::Builder::new()
        .name("cdock-signals".to_owned())
        .spawn(move || signals.forever().for_each(on_signal))
        .map(|_| ())
        .map_err(|e| e.to_string())
}

/// Starts the watcher of Ctrl-C and Ctrl-Break (the `ctrlc` crate's handler thread).
#[cfg(not(unix))]
fn watch() -> Result<(), String> {
    ctrlc::set_handler(|| on_signal(SIGINT)).map_err(|e| e.to_string())
}

/// Runs `work(flag)` with SIGINT and SIGTERM setting `flag` (the simulation polls it and
/// stops); if one came while `work` ran, the result is dropped and the error says so,
/// with `untouched`, what was left as it was (`no results were written to DIR`).
///
/// # Errors
/// [`CliError::Interrupted`] (exit code `128 + signal`) after a signal;
/// [`CliError::Internal`] if the signals cannot be watched.
pub fn armed<R>(untouched: &str, work: impl FnOnce(&AtomicBool) -> R) -> Result<R, CliError> {
    install()?;
    ARMED.store(true, Ordering::SeqCst);
    if let Some(path) = std::env::var_os(TEST_ARMED_FILE_ENV) {
        // Best effort: a test that set the hook waits for the file and fails if it is
        // never made.
        let _ = std::fs::write(path, b"armed\n");
    }
    let r = work(&CANCEL);
    ARMED.store(false, Ordering::SeqCst);
    match SIGNAL.load(Ordering::SeqCst) {
        0 => Ok(r),
        signal => Err(CliError::Interrupted {
            signal,
            message: format!("interrupted by {}: stopped; {untouched}", name(signal)),
        }),
    }
}
