//! The shortest feasible predefined time: since PTSMC prescribes the convergence time,
//! "an actuator set is stronger" shows as a shorter `T1 + T2` for which a run still docks
//! without saturating. A bisection over `T` (with `T1 = T2 = T`, or any other use the
//! caller makes of it) that any user can call with their own run.

use super::record::{Outcome, Summary};
use crate::check::Num;

/// Whether a run counts as feasible: docked, never saturated.
#[must_use]
pub fn feasible(summary: &Summary) -> bool {
    summary.outcome == Outcome::Docked && summary.saturated_steps == 0
}

/// The result of [`shortest_feasible_horizon`].
#[derive(Debug, Clone, PartialEq)]
pub struct Horizon {
    /// Shortest feasible `T` found, s (the upper end of the final bracket).
    pub horizon_s: f64,
    /// Longest `T` found infeasible, s (the lower end of the final bracket).
    pub infeasible_below_s: f64,
    /// Summary of the run at `horizon_s`.
    pub summary: Summary,
    /// Runs made.
    pub runs: u32,
}

/// Errors of the bisection.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum HorizonError {
    /// The bracket must satisfy `0 < lo < hi` and `rel_tol` in (0, 1).
    #[error(
        "bisection bracket [{lo_s}, {hi_s}] s with relative tolerance {rel_tol} must satisfy 0 < lo < hi and 0 < tol < 1",
        lo_s = Num(*lo_s), hi_s = Num(*hi_s), rel_tol = Num(*rel_tol)
    )]
    BadBracket {
        /// Lower end, s.
        lo_s: f64,
        /// Upper end, s.
        hi_s: f64,
        /// Relative tolerance.
        rel_tol: f64,
    },
    /// The run is not feasible even at the upper end of the bracket.
    #[error("not feasible even at T = {hi_s} s: widen the bracket", hi_s = Num(*hi_s))]
    InfeasibleAtUpperBound {
        /// Upper end, s.
        hi_s: f64,
    },
}

/// Bisects `T` in `[lo_s, hi_s]` (s) to relative width `rel_tol` for the shortest `T`
/// whose run `run(T)` is [`feasible`], assuming feasibility is monotone in `T`. If `lo_s`
/// is already feasible it is returned.
///
/// # Errors
/// [`HorizonError`] for a bad bracket or an upper end that is not feasible; the run's own
/// errors.
pub fn shortest_feasible_horizon<F, E>(
    mut run: F,
    lo_s: f64,
    hi_s: f64,
    rel_tol: f64,
) -> Result<Horizon, E>
where
    F: FnMut(f64) -> Result<Summary, E>,
    E: From<HorizonError>,
{
    if !(lo_s > 0.0 && hi_s > lo_s && hi_s.is_finite() && rel_tol > 0.0 && rel_tol < 1.0) {
        return Err(HorizonError::BadBracket {
            lo_s,
            hi_s,
            rel_tol,
        }
        .into());
    }
    let mut runs = 1;
    let mut best = run(hi_s)?;
    if !feasible(&best) {
        return Err(HorizonError::InfeasibleAtUpperBound { hi_s }.into());
    }
    let (mut lo, mut hi) = (lo_s, hi_s);
    let at_lo = run(lo)?;
    runs += 1;
    if feasible(&at_lo) {
        return Ok(Horizon {
            horizon_s: lo,
            infeasible_below_s: lo,
            summary: at_lo,
            runs,
        });
    }
    while hi - lo > rel_tol * hi {
        // Geometric midpoint: the bracket may span decades.
        let mid = crate::math::sqrt(lo * hi);
        let s = run(mid)?;
        runs += 1;
        if feasible(&s) {
            hi = mid;
            best = s;
        } else {
            lo = mid;
        }
    }
    Ok(Horizon {
        horizon_s: hi,
        infeasible_below_s: lo,
        summary: best,
        runs,
    })
}
