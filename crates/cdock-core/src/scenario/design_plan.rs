//! The `[design]` table of a sweep file ([`DesignSettings`]): the settings of the horizon
//! design (`cdock design`, [`super::design`]), and the plan they resolve to against the
//! base scenario ([`DesignPlan`]: the ratio `T1 : T2`, the target fraction and its
//! confidence, the grid of horizons `T1 + T2` in s and the refinement's tolerance in s),
//! which splits a horizon into its `T1` and `T2` ([`Horizon`]) and judges a held count
//! ([`DesignPlan::judge`]). The sweep file is validated with it ([`super::Sweep::parse`]);
//! the design runs the sweep's cases on it.

use serde::Serialize;

use super::confidence::lower_bound;
use super::{ErrorKind, Scenario, ScenarioError};
use crate::check::Num;
use crate::param::{DefaultKind, Range, Settings, settings};

/// The key paths the design sets on every case.
pub const T1_PATH: &str = "controller.ptsmc.t1_s";
/// See [`T1_PATH`].
pub const T2_PATH: &str = "controller.ptsmc.t2_s";

/// Dimensionless fractions strictly between 0 and 1 (a NaN fails).
const OPEN_UNIT: Range = Range::new("(0, 1)", |x| x > 0.0 && x < 1.0);
/// Grid sizes.
const SCAN_POINTS: Range = Range::new("2 to 1000", |x| (2.0..=1000.0).contains(&x));

settings! {
    /// `[design]` of a sweep file: the search of `cdock design` for the shortest
    /// predefined-time horizon `T1 + T2` that keeps the guarantee.
    #[derive(Copy)]
    pub struct DesignSettings {
        /// `T1 / T2` of every horizon tried: `T2 = T / (1 + ratio)`, `T1 = T - T2`.
        ratio: Option<f64> = None; "-", Range::POSITIVE, DefaultKind::Computed("the base scenario's `controller.ptsmc.t1_s / t2_s`"),
        /// The fraction of cases in which the guarantee must hold, shown by the one-sided lower confidence bound (Clopper-Pearson) on the held rate.
        target: f64 = 0.9973; "-", OPEN_UNIT, DefaultKind::Value,
        /// The confidence of that bound.
        confidence: f64 = 0.9; "-", OPEN_UNIT, DefaultKind::Value,
        /// The shortest horizon `T1 + T2` tried (the first grid point).
        horizon_min_s: Option<f64> = None; "s", Range::POSITIVE.described("> 0, below `horizon_max_s`"), DefaultKind::Computed("a quarter of the base scenario's `T1 + T2`"),
        /// The longest horizon `T1 + T2` tried (the last grid point).
        horizon_max_s: Option<f64> = None; "s", Range::POSITIVE, DefaultKind::Computed("4 times the base scenario's `T1 + T2`"),
        /// Horizons of the scan, evenly spaced from `horizon_min_s` to `horizon_max_s`.
        scan_points: u32 = 8; "-", SCAN_POINTS, DefaultKind::Value,
        /// The refinement stops when the bracket (a failing and a passing horizon) is at most this wide.
        tolerance_s: f64 = 600.0; "s", Range::POSITIVE, DefaultKind::Value,
    }
}

/// The design's settings with every default resolved against the base scenario.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DesignPlan {
    /// `T1 / T2`, dimensionless, > 0.
    pub ratio: f64,
    /// The fraction to show, in (0, 1).
    pub target: f64,
    /// The confidence of the bound, in (0, 1).
    pub confidence: f64,
    /// The first grid horizon `T1 + T2`, s.
    pub horizon_min_s: f64,
    /// The last grid horizon, s (> `horizon_min_s`).
    pub horizon_max_s: f64,
    /// Grid points, 2 to 1000.
    pub scan_points: u32,
    /// Width at which the refinement stops, s.
    pub tolerance_s: f64,
}

/// One horizon: `T1 + T2` and its two parts, s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Horizon {
    /// `T1 + T2`, s.
    pub horizon_s: f64,
    /// `T1`, s (the sliding phase).
    pub t1_s: f64,
    /// `T2`, s (the reaching phase).
    pub t2_s: f64,
}

/// The documented type, unit and range of the `[design]` key at `path` (`design.KEY`).
#[must_use]
pub fn expected_text(path: &str) -> Option<String> {
    let key = path.strip_prefix("design.")?;
    DesignSettings::field(key).map(|f| f.expected())
}

impl DesignSettings {
    /// The plan: every default resolved against `base`, every key checked (named by its
    /// path `design.KEY`, with its allowed range).
    ///
    /// # Errors
    /// [`ScenarioError`] of kind [`ErrorKind::OutOfRange`] naming the key: a value outside
    /// its range, `horizon_min_s >= horizon_max_s` (either resolved), or a default that is
    /// not finite.
    pub fn resolve(&self, base: &Scenario) -> Result<DesignPlan, ScenarioError> {
        let key = |name: &str| format!("design.{name}");
        let expected = |name: &str| expected_text(&key(name));
        if let Err(e) = self.validate() {
            let mut err = ScenarioError::out_of_range(key(e.name), e);
            err.expected = expected(e.name);
            return Err(err);
        }
        let out_of_range = |name: &str, message: String| {
            let mut err = ScenarioError::new(ErrorKind::OutOfRange, key(name), message);
            err.expected = expected(name);
            err
        };
        let ptsmc = &base.controller.ptsmc;
        let base_total = ptsmc.t1_s + ptsmc.t2_s;
        let ratio = self.ratio.unwrap_or(ptsmc.t1_s / ptsmc.t2_s);
        if !(ratio.is_finite() && ratio > 0.0) {
            return Err(out_of_range(
                "ratio",
                format!(
                    "the base scenario's T1 / T2 = {} / {} is not a finite ratio > 0; set `ratio`",
                    Num(ptsmc.t1_s),
                    Num(ptsmc.t2_s)
                ),
            ));
        }
        let min = self.horizon_min_s.unwrap_or(base_total / 4.0);
        let max = self.horizon_max_s.unwrap_or(4.0 * base_total);
        let shown = |given: Option<f64>, x: f64, default: &str| match given {
            Some(_) => format!("{} s", Num(x)),
            None => format!("{} s (the default, {default})", Num(x)),
        };
        if !(min.is_finite() && max.is_finite() && min < max) {
            let (name, other) = if self.horizon_max_s.is_some() {
                ("horizon_max_s", "horizon_min_s")
            } else {
                ("horizon_min_s", "horizon_max_s")
            };
            return Err(out_of_range(
                name,
                format!(
                    "horizon_min_s = {} must be below horizon_max_s = {} (finite); set `{other}` too",
                    shown(self.horizon_min_s, min, "a quarter of the base's T1 + T2"),
                    shown(self.horizon_max_s, max, "4 times the base's T1 + T2"),
                ),
            ));
        }
        Ok(DesignPlan {
            ratio,
            target: self.target,
            confidence: self.confidence,
            horizon_min_s: min,
            horizon_max_s: max,
            scan_points: self.scan_points,
            tolerance_s: self.tolerance_s,
        })
    }
}

impl DesignPlan {
    /// The horizon `T1 + T2 = horizon_s` split at the plan's ratio.
    #[must_use]
    pub fn horizon(&self, horizon_s: f64) -> Horizon {
        let t2_s = horizon_s / (1.0 + self.ratio);
        Horizon {
            horizon_s,
            t1_s: horizon_s - t2_s,
            t2_s,
        }
    }

    /// The scan's horizons, s: `scan_points` evenly spaced from `horizon_min_s` to
    /// `horizon_max_s` (both included), increasing.
    #[must_use]
    pub fn grid(&self) -> Vec<f64> {
        let n = self.scan_points.max(2);
        let (lo, hi) = (self.horizon_min_s, self.horizon_max_s);
        (0..n)
            .map(|i| {
                if i + 1 == n {
                    hi
                } else {
                    lo + (hi - lo) * f64::from(i) / f64::from(n - 1)
                }
            })
            .collect()
    }

    /// The lower confidence bound of `held` in `cases`, and whether it meets the target.
    #[must_use]
    pub fn judge(&self, held: u64, cases: u64) -> (f64, bool) {
        let bound = lower_bound(held, cases, self.confidence);
        (bound, bound >= self.target)
    }

    /// The fewest cases with which the target can be shown at all (every case held:
    /// `(1 - confidence)^(1/n) >= target`); 852 for 99.73 % at 90 %.
    #[must_use]
    pub fn cases_needed(&self) -> u64 {
        // n >= ln(1 - C) / ln(target), then settled on lower_bound itself.
        let estimate = (crate::math::ln(1.0 - self.confidence) / crate::math::ln(self.target))
            .ceil()
            .clamp(1.0, 1e18);
        let mut n = estimate as u64;
        while n > 1 && self.judge(n - 1, n - 1).1 {
            n -= 1;
        }
        while !self.judge(n, n).1 && n < u64::MAX / 2 {
            n += 1;
        }
        n
    }

    /// The fewest held cases of `cases` that pass (`None`: not even all of them).
    #[must_use]
    pub fn held_needed(&self, cases: u64) -> Option<u64> {
        if !self.judge(cases, cases).1 {
            return None;
        }
        // The bound grows with the held count: the smallest passing count by bisection.
        let (mut lo, mut hi) = (0_u64, cases);
        while lo < hi {
            let mid = lo + (hi - lo) / 2;
            if self.judge(mid, cases).1 {
                hi = mid;
            } else {
                lo = mid + 1;
            }
        }
        Some(hi)
    }
}
