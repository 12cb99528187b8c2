//! Progress on stderr: a bar (indicatif) on a terminal, plain lines otherwise (CI logs,
//! pipes), never on stdout.

use std::io::IsTerminal;
use std::sync::atomic::{AtomicU64, Ordering};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Counts finished items; safe to share between worker threads.
pub struct Progress {
    bar: Option<ProgressBar>,
    what: String,
    total: u64,
    every: u64,
    done: AtomicU64,
}

impl Progress {
    /// Progress over `total` items called `what` (e.g. "cases").
    pub fn new(total: u64, what: &str) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
            if let Ok(style) = ProgressStyle::with_template(
                "{bar:40} {pos}/{len} {msg} [{elapsed_precise}, ETA {eta}]",
            ) {
                bar.set_style(style);
            }
            bar.set_message(what.to_owned());
            bar
        });
        Self {
            bar,
            what: what.to_owned(),
            total,
            every: (total / 10).max(1),
            done: AtomicU64::new(0),
        }
    }

    /// One more item finished.
    pub fn inc(&self) {
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        match &self.bar {
            Some(bar) => bar.inc(1),
            None => {
                if done % self.every == 0 || done == self.total {
                    eprintln!("{done}/{} {} done", self.total, self.what);
                }
            }
        }
    }

    /// Clears the bar.
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
