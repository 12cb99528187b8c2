//! The command delay (`uncertainty.actuators.delay_steps`): a command planned at control
//! step `n` acts at step `n + k`, `k` control periods (s) later.

use alloc::collections::VecDeque;

/// The commands of the last `k` control steps, oldest first ([`DelayLine::pass`]); `None`
/// for the first `k` steps of a delay of `k`, before any command has come through.
#[derive(Debug, Clone)]
pub(super) struct DelayLine<T>(VecDeque<Option<T>>);

impl<T> DelayLine<T> {
    /// A delay of `steps` (>= 1) control steps, holding nothing yet.
    pub(super) fn new(steps: u32) -> Self {
        Self((0..steps).map(|_| None).collect())
    }

    /// Takes this step's command and gives the one that acts now (planned `k` steps ago),
    /// `None` while nothing has come through.
    pub(super) fn pass(&mut self, command: T) -> Option<T> {
        self.0.push_back(Some(command));
        self.0.pop_front().flatten()
    }
}
