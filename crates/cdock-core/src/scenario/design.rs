//! Horizon design (`cdock design`, the Python package's `cdock.design_horizon`): the
//! shortest predefined-time horizon `T = T1 + T2`, at a given ratio `T1 : T2`, for which
//! the guarantee holds (summary `guarantee == Held`: no saturated step, docked before
//! `T1 + T2`) in at least a target fraction of a sweep's cases with a one-sided
//! confidence: [`lower_bound`](super::report::lower_bound)`(held, cases, confidence) >=
//! target` (Clopper-Pearson).
//!
//! Every horizon is evaluated on the same draws (common random numbers): the sweep's case
//! indices and their values, with only `controller.ptsmc.t1_s` and `t2_s` set on top of
//! each case's table ([`run_at`]).
//!
//! The held count need not grow with the horizon (issue 21 measured, on one 128-case
//! dispersion of the hybrid docking, 107 held at `T1 = T2 = 10 h`, 127 at 14 h and 125 at
//! 15 h), so the search
//! ([`search`]) assumes no monotonicity: it scans a grid of horizons from the lower limit
//! up, takes the first grid horizon that passes, refines between it and the grid point
//! below by bisection to a tolerance, and reports the bracket it is sure of: the horizon
//! found (evaluated, passes; no evaluated horizon below it passes) and the largest
//! evaluated horizon below it (evaluated, fails). A horizon that was not evaluated is
//! never reported as passing; a horizon between the bracket's ends, or below its lower
//! end between two evaluated ones, may pass or fail.
//!
//! The settings are the sweep file's `[design]` table ([`DesignSettings`]), validated
//! with the rest of the sweep file ([`super::Sweep::parse`]); what only the design needs
//! (a PTSMC base, `t1_s` and `t2_s` not varied by a parameter, enough cases to show the
//! target at all) is checked there too and kept for [`super::Sweep::design`].

use std::sync::atomic::{AtomicBool, Ordering};

use serde::Serialize;

use super::paths::set_path;
use super::runner::{Hooks, Runner};
use super::sweep::{CaseOutcome, CaseRun, Sweep, SweepError};
use crate::sim::Guarantee;

pub use super::design_plan::{
    DesignPlan, DesignSettings, Horizon, T1_PATH, T2_PATH, expected_text,
};
pub use super::sweep::check_designable;

/// Which part of the search evaluated a horizon.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// A grid point of the scan.
    Scan,
    /// A bisection point between a failing and a passing horizon.
    Refine,
}

/// One evaluated horizon.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Evaluation {
    /// The horizon.
    #[serde(flatten)]
    pub horizon: Horizon,
    /// Scan or refinement.
    pub phase: Phase,
    /// Cases whose guarantee held.
    pub held: u64,
    /// Cases run.
    pub cases: u64,
    /// The one-sided lower confidence bound on the held rate, in [0, 1].
    pub lower_bound: f64,
    /// `lower_bound >= target`.
    pub passes: bool,
}

/// What the search found: every evaluation in the order made, and which is which.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Search {
    /// Every horizon evaluated, in order.
    pub evaluations: Vec<Evaluation>,
    /// Index in `evaluations` of the horizon found (`None`: no grid horizon passes).
    pub found: Option<usize>,
    /// Index of the largest evaluated horizon below the one found (it fails; `None` when
    /// the first grid point passes: nothing below it was evaluated).
    pub failed_below: Option<usize>,
}

impl Search {
    /// The horizon found, if any.
    #[must_use]
    pub fn found(&self) -> Option<&Evaluation> {
        self.found.and_then(|i| self.evaluations.get(i))
    }

    /// The largest evaluated horizon below the one found.
    #[must_use]
    pub fn failed_below(&self) -> Option<&Evaluation> {
        self.failed_below.and_then(|i| self.evaluations.get(i))
    }
}

/// Every verdict over the cases of one horizon.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct Tally {
    /// Cases.
    pub cases: u64,
    /// Guarantee held: no saturated step, docked before `T1 + T2`.
    pub held: u64,
    /// No saturation, yet not docked by `T1 + T2`.
    pub missed: u64,
    /// The actuators saturated.
    pub void_saturated: u64,
    /// The run ended before `T1 + T2`, not docked (`simulation.duration_s` too short).
    pub undecided: u64,
    /// No predefined time (Lyapunov law, set by a parameter).
    pub not_applicable: u64,
    /// The case's scenario does not validate at this horizon.
    pub invalid: u64,
    /// The simulation failed.
    pub failed: u64,
    /// Not run: cancelled.
    pub cancelled: u64,
}

impl Tally {
    /// The verdicts of `runs`.
    #[must_use]
    pub fn of(runs: &[CaseRun]) -> Self {
        let mut t = Self {
            cases: runs.len() as u64,
            ..Self::default()
        };
        for r in runs {
            let slot = match &r.outcome {
                CaseOutcome::Ran(s) => match s.guarantee {
                    Guarantee::Held => &mut t.held,
                    Guarantee::Missed => &mut t.missed,
                    Guarantee::VoidSaturated => &mut t.void_saturated,
                    Guarantee::Undecided => &mut t.undecided,
                    Guarantee::NotApplicable => &mut t.not_applicable,
                },
                CaseOutcome::Invalid(_) => &mut t.invalid,
                CaseOutcome::Cancelled => &mut t.cancelled,
                _ => &mut t.failed,
            };
            *slot += 1;
        }
        t
    }
}

/// Why a design could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DesignError {
    /// The sweep cannot be designed on (located in the sweep file: a Lyapunov base, a
    /// parameter that varies `t1_s` or `t2_s`, too few cases for the target).
    #[error("{0}")]
    Refused(SweepError),
    /// Stopped through the cancellation flag.
    #[error("the design was cancelled")]
    Cancelled,
}

/// The evaluation of `horizon` by `plan`: `held` of `cases` held.
fn evaluation(
    plan: &DesignPlan,
    horizon: Horizon,
    phase: Phase,
    held: u64,
    cases: u64,
) -> Evaluation {
    let (lower_bound, passes) = plan.judge(held, cases);
    Evaluation {
        horizon,
        phase,
        held,
        cases,
        lower_bound,
        passes,
    }
}

/// The search (see the module docs) over `cases` cases, with `held_at(horizon)` the number
/// of cases whose guarantee holds at that horizon (the same draws at every horizon). It
/// evaluates the grid from the shortest horizon up to the first that passes, then bisects
/// between it and the grid point below while they are more than `tolerance_s` apart; a
/// horizon is evaluated at most once.
///
/// # Errors
/// The evaluator's error, at once (the evaluations made so far are dropped).
pub fn search<E>(
    plan: &DesignPlan,
    cases: u64,
    mut held_at: impl FnMut(&Horizon) -> Result<u64, E>,
) -> Result<Search, E> {
    let mut evaluations: Vec<Evaluation> = Vec::new();
    // Evaluates horizon `h`: its index in `evaluations` and whether it passes.
    let mut evaluate = |h: f64, phase: Phase, evaluations: &mut Vec<Evaluation>| {
        let horizon = plan.horizon(h);
        let held = held_at(&horizon)?;
        let e = evaluation(plan, horizon, phase, held, cases);
        evaluations.push(e);
        Ok::<(usize, bool), E>((evaluations.len() - 1, e.passes))
    };
    // Scan up to the first passing grid point: (index, horizon) of it and of the one below.
    let mut below: Option<(usize, f64)> = None;
    let mut found: Option<(usize, f64)> = None;
    for h in plan.grid() {
        let (i, passes) = evaluate(h, Phase::Scan, &mut evaluations)?;
        if passes {
            found = Some((i, h));
            break;
        }
        below = Some((i, h));
    }
    let Some((mut hi, mut hi_s)) = found else {
        return Ok(Search {
            evaluations,
            found: None,
            failed_below: None,
        });
    };
    // Bisect between the failing grid point below and the passing one.
    if let Some((mut lo, mut lo_s)) = below {
        loop {
            let mid = lo_s + (hi_s - lo_s) / 2.0;
            // Stop at the tolerance, or where the floats leave nothing between.
            if hi_s - lo_s <= plan.tolerance_s || !(lo_s < mid && mid < hi_s) {
                break;
            }
            let (i, passes) = evaluate(mid, Phase::Refine, &mut evaluations)?;
            if passes {
                (hi, hi_s) = (i, mid);
            } else {
                (lo, lo_s) = (i, mid);
            }
        }
        below = Some((lo, lo_s));
    }
    Ok(Search {
        evaluations,
        found: Some(hi),
        failed_below: below.map(|(i, _)| i),
    })
}

/// Runs every case of `sweep` at `horizon` (only `t1_s` and `t2_s` set on top of each
/// case's table; the same case indices and draws as [`Sweep::run`]) on `runner`.
#[must_use]
pub fn run_at(sweep: &Sweep, horizon: &Horizon, runner: &Runner, hooks: Hooks<'_>) -> Vec<CaseRun> {
    at_horizon(sweep, horizon).run(runner, hooks)
}

/// `sweep` with `t1_s` and `t2_s` of `horizon` set in its base: where no parameter sets
/// them ([`Sweep::design`] refuses a sweep whose parameters do), every case's table is the
/// case's table of `sweep` with only those two keys set on top, and its draws are the same
/// (they depend on the seed, the case index and the parameters only).
#[must_use]
pub fn at_horizon(sweep: &Sweep, horizon: &Horizon) -> Sweep {
    let mut at = sweep.clone();
    set_path(&mut at.base, T1_PATH, toml::Value::Float(horizon.t1_s));
    set_path(&mut at.base, T2_PATH, toml::Value::Float(horizon.t2_s));
    at
}

/// What a caller watches while a design runs (the CLI's progress and lines, Python's
/// nothing): every method has an empty default.
pub trait Observer: Sync {
    /// A horizon's cases are about to run.
    fn started(&mut self, _horizon: &Horizon, _cases: usize) {}
    /// One case finished (from the worker that ran it).
    fn case_finished(&self) {}
    /// A horizon is evaluated: its verdicts, its bound and whether it passes.
    fn finished(&mut self, _horizon: &Horizon, _tally: &Tally, _lower_bound: f64, _passes: bool) {}
}

/// An [`Observer`] that watches nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct Unobserved;

impl Observer for Unobserved {}

/// A finished design: the plan, the search and the verdicts at every evaluated horizon.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Design {
    /// The settings as used.
    pub plan: DesignPlan,
    /// Cases run at every horizon.
    pub cases: u64,
    /// The fewest cases that can show the target.
    pub cases_needed: u64,
    /// The fewest held cases of `cases` that pass.
    pub held_needed: u64,
    /// The search.
    pub search: Search,
    /// The verdicts at each evaluated horizon, in the order of `search.evaluations`.
    pub tallies: Vec<Tally>,
}

/// The design of `sweep` ([`search`] with [`run_at`] as the evaluator): every horizon's
/// cases on `runner`, stopped by `cancel` (polled before every case and every control
/// step), watched by `observer`. The result is the same for any thread count.
///
/// # Errors
/// [`DesignError::Refused`] if the sweep cannot be designed on ([`Sweep::design`]),
/// [`DesignError::Cancelled`] once `cancel` is set.
pub fn design(
    sweep: &Sweep,
    runner: &Runner,
    cancel: Option<&AtomicBool>,
    observer: &mut dyn Observer,
) -> Result<Design, DesignError> {
    let plan = *sweep
        .design()
        .map_err(|e| DesignError::Refused(e.clone()))?;
    let n = sweep.case_count().unwrap_or(0);
    let cases = n as u64;
    let mut tallies = Vec::new();
    let search = search(&plan, cases, |horizon| {
        observer.started(horizon, n);
        let runs = {
            let watcher: &dyn Observer = &*observer;
            let tick = || watcher.case_finished();
            let hooks = Hooks {
                progress: &tick,
                cancel,
            };
            run_at(sweep, horizon, runner, hooks)
        };
        if cancel.is_some_and(|c| c.load(Ordering::SeqCst)) {
            return Err(DesignError::Cancelled);
        }
        let tally = Tally::of(&runs);
        let (bound, passes) = plan.judge(tally.held, cases);
        observer.finished(horizon, &tally, bound, passes);
        tallies.push(tally);
        Ok(tally.held)
    })?;
    Ok(Design {
        plan,
        cases,
        cases_needed: plan.cases_needed(),
        held_needed: plan.held_needed(cases).unwrap_or(cases),
        search,
        tallies,
    })
}

/// One evaluated horizon with every verdict of its cases (an element of
/// [`DesignReport::evaluations`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EvaluatedHorizon {
    /// The horizon, its held count and bound.
    #[serde(flatten)]
    pub evaluation: Evaluation,
    /// Every verdict of its cases.
    pub verdicts: Tally,
}

/// What `cdock design` writes to `design.json` and the Python package's
/// `cdock.design_horizon` returns (as a dict): the sweep, the settings as used, the
/// horizon found and the bracket, and every horizon evaluated.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignReport {
    /// Version of cdock that wrote it.
    pub cdock_version: String,
    /// The sweep's name.
    pub name: String,
    /// The sweep's base scenario (its file, `FILE [scenario]` or `<built-in demo>`).
    pub base: String,
    /// The sweep's master seed.
    pub seed: u64,
    /// Cases run at every horizon (the same draws).
    pub cases: u64,
    /// The settings as used (`[design]` with its defaults resolved).
    pub settings: DesignPlan,
    /// The fewest cases that can show the target (all held).
    pub cases_needed: u64,
    /// The fewest held cases of `cases` that pass.
    pub held_needed: u64,
    /// Whether a horizon passed.
    pub found: bool,
    /// The horizon found: the shortest evaluated horizon that passes (`null`: none).
    pub horizon: Option<Evaluation>,
    /// The largest evaluated horizon below it, which fails (`null`: none was evaluated
    /// below, the first grid point passes; or none was found).
    pub failed_below: Option<Evaluation>,
    /// Every horizon evaluated, in order.
    pub evaluations: Vec<EvaluatedHorizon>,
}

impl Design {
    /// The report of this design of `sweep`.
    #[must_use]
    pub fn report(&self, sweep: &Sweep) -> DesignReport {
        DesignReport {
            cdock_version: env!("CARGO_PKG_VERSION").to_owned(),
            name: sweep.name.clone(),
            base: sweep.base_label.clone(),
            seed: sweep.seed,
            cases: self.cases,
            settings: self.plan,
            cases_needed: self.cases_needed,
            held_needed: self.held_needed,
            found: self.search.found.is_some(),
            horizon: self.search.found().copied(),
            failed_below: self.search.failed_below().copied(),
            evaluations: self
                .search
                .evaluations
                .iter()
                .zip(&self.tallies)
                .map(|(e, t)| EvaluatedHorizon {
                    evaluation: *e,
                    verdicts: *t,
                })
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::report::lower_bound;

    fn plan(min: f64, max: f64, points: u32, tolerance: f64) -> DesignPlan {
        DesignPlan {
            ratio: 1.0,
            target: 0.9973,
            confidence: 0.9,
            horizon_min_s: min,
            horizon_max_s: max,
            scan_points: points,
            tolerance_s: tolerance,
        }
    }

    /// Every horizon the search evaluated, and the answer, checked against the rules
    /// (the found horizon passes, nothing evaluated below it passes, the bracket's lower
    /// end is the largest evaluated horizon below it and fails).
    fn assert_sound(p: &DesignPlan, s: &Search, passes: impl Fn(f64) -> bool) {
        for e in &s.evaluations {
            assert_eq!(e.passes, passes(e.horizon.horizon_s), "{e:?}");
        }
        if let Some(f) = s.found() {
            assert!(f.passes);
            for e in &s.evaluations {
                if e.horizon.horizon_s < f.horizon.horizon_s {
                    assert!(!e.passes, "{e:?} below the found {f:?} passes");
                }
            }
            if let Some(b) = s.failed_below() {
                assert!(!b.passes && b.horizon.horizon_s < f.horizon.horizon_s);
                assert!(f.horizon.horizon_s - b.horizon.horizon_s <= p.tolerance_s);
                let largest = s
                    .evaluations
                    .iter()
                    .map(|e| e.horizon.horizon_s)
                    .filter(|h| *h < f.horizon.horizon_s)
                    .fold(f64::NEG_INFINITY, f64::max);
                assert_eq!(b.horizon.horizon_s, largest);
            }
        }
        // No horizon evaluated twice.
        let mut hs: Vec<f64> = s.evaluations.iter().map(|e| e.horizon.horizon_s).collect();
        hs.sort_by(f64::total_cmp);
        hs.dedup();
        assert_eq!(hs.len(), s.evaluations.len());
    }

    /// Issue 21's measured held counts of 128 cases (T1 = T2, in hours of T1), with a
    /// target between the bounds of 126 and 127 held of 128, so that 127 passes and 126
    /// and 125 do not.
    #[test]
    fn the_issue_s_non_monotone_counts_give_the_first_passing_horizon() {
        // Held count at T1 = h hours (piecewise constant between the measured points, as
        // a real dispersion would be up to the next change).
        let measured = [
            (10.0, 107),
            (11.0, 120),
            (12.0, 123),
            (13.0, 126),
            (14.0, 127),
            (15.0, 125),
            (17.0, 128),
            (20.0, 128),
        ];
        let held = |t1_h: f64| -> u64 {
            measured
                .iter()
                .rev()
                .find(|(h, _)| t1_h >= *h - 1e-9)
                .map_or(0, |(_, n)| *n)
        };
        // Target: 127 of 128 passes, 126 does not (bounds by Clopper-Pearson at 90 %:
        // 127/128 -> 0.9698..., 126/128 -> 0.9590...; computed here from the same formula
        // the report module's test checks against the binomial tail).
        let mut p = plan(20.0 * 3600.0, 40.0 * 3600.0, 11, 600.0);
        let b127 = lower_bound(127, 128, 0.9);
        let b126 = lower_bound(126, 128, 0.9);
        let b125 = lower_bound(125, 128, 0.9);
        assert!(b126 < b127 && b125 < b126);
        p.target = (b126 + b127) / 2.0;
        // Horizon T = 2 T1: grid every 2 h of T from 20 h (T1 = 10 h) to 40 h (20 h).
        let passes = |h: f64| held(h / 7200.0) >= 127;
        let s = search(&p, 128, |h| Ok::<u64, ()>(held(h.t1_s / 3600.0))).unwrap();
        assert_sound(&p, &s, passes);
        // T1 = 14 h passes (127), 15 h dips (125) and fails, 17 h passes again; the first
        // passing horizon is T1 = 14 h exactly (the count changes there), bracketed from
        // below within 600 s by a failing T1 < 14 h (126 held at 13 h).
        let f = s.found().unwrap();
        assert!(
            f.horizon.t1_s >= 14.0 * 3600.0 && f.horizon.t1_s < 14.0 * 3600.0 + 300.0,
            "{f:?}"
        );
        assert_eq!(f.held, 127);
        let b = s.failed_below().unwrap();
        assert!(b.horizon.t1_s < 14.0 * 3600.0 && b.held == 126, "{b:?}");
        assert!(f.horizon.horizon_s - b.horizon.horizon_s <= 600.0);
        assert_eq!(f.horizon.t1_s, f.horizon.t2_s);
        assert_eq!(f.horizon.t1_s + f.horizon.t2_s, f.horizon.horizon_s);
    }

    /// Held counts that pass in a window below the first passing grid point and dip again
    /// above it: the answer is the shortest evaluated passing horizon and its bracket, never
    /// a horizon that was not evaluated. The bisection steps are worked by hand.
    #[test]
    fn a_window_below_the_first_passing_grid_point() {
        let p = plan(1000.0, 9000.0, 9, 10.0);
        // Passes on [4400, 4600) and from 5000. Scan: 1000 ... 4000 fail, 5000 passes.
        // Bisection of (4000, 5000): 4500 P, 4250 F, 4375 F, 4437.5 P, 4406.25 P,
        // 4390.625 F, 4398.4375 F; width 7.8125 <= 10.
        let passes = |h: f64| (4400.0..4600.0).contains(&h) || h >= 5000.0;
        let held = |h: &Horizon| Ok::<u64, ()>(if passes(h.horizon_s) { 1000 } else { 0 });
        let s = search(&p, 1000, held).unwrap();
        assert_sound(&p, &s, passes);
        assert_eq!(s.evaluations.len(), 5 + 7);
        assert_eq!(s.found().unwrap().horizon.horizon_s, 4406.25);
        assert_eq!(s.failed_below().unwrap().horizon.horizon_s, 4398.4375);
        // Between 4600 and 5000 (inside the scan's bracket) it fails again, and 4500
        // passed: the bracket reported is the one around 4406.25.
        assert!(
            s.evaluations
                .iter()
                .any(|e| e.horizon.horizon_s == 4500.0 && e.passes)
        );

        // A window the bisection does not visit ([4300, 4400): 4500 fails first): the
        // answer is 5000, bracketed by 4992.1875; the window is neither found nor
        // reported (the search is sure of its bracket only).
        let passes = |h: f64| (4300.0..4400.0).contains(&h) || h >= 5000.0;
        let held = |h: &Horizon| Ok::<u64, ()>(if passes(h.horizon_s) { 1000 } else { 0 });
        let s = search(&p, 1000, held).unwrap();
        assert_sound(&p, &s, passes);
        assert_eq!(s.found().unwrap().horizon.horizon_s, 5000.0);
        assert_eq!(s.failed_below().unwrap().horizon.horizon_s, 4992.1875);
        assert_eq!(s.evaluations.len(), 5 + 7);
    }

    #[test]
    fn a_monotone_step_is_found_to_the_tolerance() {
        let p = plan(3600.0, 36000.0, 5, 60.0);
        let edge = 20_123.0;
        let passes = |h: f64| h >= edge;
        let s = search(&p, 900, |h| {
            Ok::<u64, ()>(if passes(h.horizon_s) { 900 } else { 850 })
        })
        .unwrap();
        assert_sound(&p, &s, passes);
        let f = s.found().unwrap().horizon.horizon_s;
        let b = s.failed_below().unwrap().horizon.horizon_s;
        assert!(b < edge && edge <= f && f - b <= 60.0, "{b} {f}");
        // 5 grid points up to 27900 (the first passing), then bisection of 8100 s to 60 s:
        // 8 halvings (8100 / 2^7 = 63 > 60, / 2^8 = 31.6).
        assert_eq!(s.evaluations.len(), 4 + 8);
    }

    #[test]
    fn the_first_grid_point_passing_has_no_bracket_and_none_passing_is_none() {
        let mut p = plan(100.0, 200.0, 3, 1.0);
        // 10 of 10 show 0.1^(1/10) = 0.794 at 90 %, 9 of 10 less.
        p.target = 0.79;
        let s = search(&p, 10, |_| Ok::<u64, ()>(10)).unwrap();
        assert_eq!(s.evaluations.len(), 1);
        assert_eq!(s.found().unwrap().horizon.horizon_s, 100.0);
        assert!(s.failed_below().is_none());
        let s = search(&p, 10, |_| Ok::<u64, ()>(9)).unwrap();
        assert_eq!(s.evaluations.len(), 3);
        assert!(s.found().is_none() && s.failed_below().is_none());
        // The evaluator's error stops the search.
        let mut calls = 0;
        let r = search(&p, 10, |_| {
            calls += 1;
            if calls == 2 { Err("stop") } else { Ok(0) }
        });
        assert_eq!(r, Err("stop"));
        assert_eq!(calls, 2);
    }

    #[test]
    fn cases_needed_and_held_needed_match_the_closed_form() {
        let p = plan(1.0, 2.0, 2, 1.0);
        // (1 - 0.9)^(1/n) >= 0.9973  <=>  n >= ln 0.1 / ln 0.9973 = 851.67...
        assert_eq!((0.1_f64.ln() / 0.9973_f64.ln()).ceil(), 852.0);
        assert_eq!(p.cases_needed(), 852);
        assert_eq!(p.held_needed(852), Some(852));
        assert_eq!(p.held_needed(851), None);
        // With 2000 cases a few failures are allowed: the smallest k whose bound passes.
        let k = p.held_needed(2000).unwrap();
        assert!(p.judge(k, 2000).1 && !p.judge(k - 1, 2000).1 && k < 2000);
    }

    fn no_base(_: &str) -> Result<(String, String), String> {
        Err("no base file".to_owned())
    }

    /// The defaults come from the base; at a horizon every case's table is the case's own
    /// with only `t1_s` and `t2_s` set, and its drawn values are the same.
    #[test]
    fn defaults_from_the_base_and_common_random_numbers() {
        let text = "[sweep]\nseed = 5\nsamples = 900\n[scenario.controller.ptsmc]\nt1_s = 30000.0\nt2_s = 10000.0\n[[parameter]]\npath = \"chaser.mass_kg\"\ndistribution = \"uniform\"\nlow = 100.0\nhigh = 200.0\n[[parameter]]\npath = \"perturbations.chaser.disturbance.seed\"\ndistribution = \"seed\"\n";
        let sweep = Sweep::parse(text, "s.toml", "s", no_base).unwrap();
        let p = *sweep.design().unwrap();
        assert_eq!(p.ratio, 3.0);
        assert_eq!((p.horizon_min_s, p.horizon_max_s), (10_000.0, 160_000.0));
        assert_eq!(
            (p.target, p.confidence, p.scan_points, p.tolerance_s),
            (0.9973, 0.9, 8, 600.0)
        );
        let h = p.horizon(8000.0);
        assert_eq!((h.t1_s, h.t2_s), (6000.0, 2000.0));
        let at = at_horizon(&sweep, &h);
        for i in [0, 1, 899] {
            let (a, b) = (sweep.case(i), at.case(i));
            assert_eq!(a, b);
            let mut expected = sweep.case_table(&a);
            set_path(&mut expected, T1_PATH, toml::Value::Float(6000.0));
            set_path(&mut expected, T2_PATH, toml::Value::Float(2000.0));
            assert_eq!(at.case_table(&b), expected);
            let s = at.case_scenario(&b).unwrap();
            assert_eq!(
                (s.controller.ptsmc.t1_s, s.controller.ptsmc.t2_s),
                (6000.0, 2000.0)
            );
        }
        // 851 cases cannot show the default target: the sweep parses (cdock sweep runs
        // it), its design is refused, naming design.target.
        let short = text.replace("samples = 900", "samples = 851");
        let sweep = Sweep::parse(&short, "s.toml", "s", no_base).unwrap();
        let e = sweep.design().unwrap_err().display_in("s.toml");
        assert!(
            e.contains("key `design.target`: 851 case(s) cannot show"),
            "{e}"
        );
    }

    #[test]
    fn the_horizon_splits_at_the_ratio() {
        let mut p = plan(1.0, 2.0, 2, 1.0);
        p.ratio = 3.0;
        let h = p.horizon(40_000.0);
        assert_eq!((h.t1_s, h.t2_s), (30_000.0, 10_000.0));
        assert_eq!(p.grid(), vec![1.0, 2.0]);
        let p = plan(10.0, 20.0, 5, 1.0);
        assert_eq!(p.grid(), vec![10.0, 12.5, 15.0, 17.5, 20.0]);
    }
}
