//! Embedded Dormand-Prince 5(4) with FSAL, error control and dense output
//! (Hairer, Norsett & Wanner, *Solving ODEs I*, 2nd ed., Table II.5.2, section II.6, and
//! their code `DOPRI5`: coefficients, step-size controller with Lund stabilisation, the
//! initial-step heuristic and the continuous extension are theirs).

use nalgebra::SVector;

use super::{IntegrateError, check_state, eval_rhs};
use crate::check::finite;
use crate::math;

// Nodes c_i, coupling coefficients a_ij, and the 5th-order weights (row 7 of a: FSAL).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Error weights e_i = b_i - b^_i (5th minus 4th order).
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output (Hairer's `CONTD5`, Shampine's 4th-order continuous extension).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Absolute error tolerance, in the units of each state component.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum AbsTol<const N: usize> {
    /// The same tolerance for every component.
    Scalar(f64),
    /// One tolerance per component.
    PerComponent(SVector<f64, N>),
}

impl<const N: usize> AbsTol<N> {
    /// The tolerance as one value per component.
    #[must_use]
    pub fn to_vector(&self) -> SVector<f64, N> {
        match self {
            Self::Scalar(a) => SVector::from_element(*a),
            Self::PerComponent(v) => *v,
        }
    }
}

/// Settings of the adaptive [`Dopri5`] integrator. Step sizes are magnitudes in s (the
/// direction of integration comes from the end time).
///
/// A step is accepted when the weighted RMS norm of the local error estimate,
/// `sqrt(mean_i (e_i / (atol_i + rtol max(|y0_i|, |y1_i|)))^2)`, is at most 1.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AdaptiveSettings<const N: usize> {
    /// Relative tolerance, dimensionless, in (0, 1). Default 1e-9.
    pub rtol: f64,
    /// Absolute tolerance, state units, finite and > 0. Default `Scalar(1e-9)`.
    pub atol: AbsTol<N>,
    /// First step size, s; 0 (default) chooses it automatically (Hairer's heuristic, one
    /// extra right-hand-side evaluation).
    pub h_initial_s: f64,
    /// Smallest step the error control may ask for, s, >= 0. Default 0 (only round-off
    /// limits the step). A final step shortened to land on the end time may be shorter.
    pub h_min_s: f64,
    /// Largest step, s, >= `h_min_s`; `f64::INFINITY` (default) means no limit.
    pub h_max_s: f64,
    /// Step attempts (accepted + rejected) allowed in one call, >= 1. Default 100 000.
    /// For [`Dopri5::step`] that is the attempts of one accepted step (its rejections
    /// plus one), whatever the length of the whole integration; for
    /// [`Dopri5::advance_to`] and [`integrate_adaptive`], of the whole interval.
    pub max_steps: u64,
    /// Safety factor on the optimal step, in (0, 1). Default 0.9.
    pub safety: f64,
    /// Smallest ratio new step / old step, in (0, 1). Default 0.2.
    pub factor_min: f64,
    /// Largest ratio new step / old step, > 1. Default 10.
    pub factor_max: f64,
    /// Lund stabilisation exponent of the PI step controller, in [0, 0.2]; 0 is the
    /// plain (I) controller. Default 0.04 (Hairer's).
    pub beta: f64,
}

impl<const N: usize> Default for AdaptiveSettings<N> {
    fn default() -> Self {
        Self {
            rtol: 1e-9,
            atol: AbsTol::Scalar(1e-9),
            h_initial_s: 0.0,
            h_min_s: 0.0,
            h_max_s: f64::INFINITY,
            max_steps: 100_000,
            safety: 0.9,
            factor_min: 0.2,
            factor_max: 10.0,
            beta: 0.04,
        }
    }
}

impl<const N: usize> AdaptiveSettings<N> {
    /// Checks every field against its documented range.
    ///
    /// # Errors
    /// The [`IntegrateError`] variant naming the first bad field.
    pub fn validate(&self) -> Result<(), IntegrateError> {
        if !(self.rtol > 0.0 && self.rtol < 1.0) {
            return Err(IntegrateError::InvalidRelTol { rtol: self.rtol });
        }
        if let Some((index, &atol)) = self
            .atol
            .to_vector()
            .iter()
            .enumerate()
            .find(|(_, a)| !(a.is_finite() && **a > 0.0))
        {
            return Err(IntegrateError::InvalidAbsTol { index, atol });
        }
        if !(self.h_initial_s.is_finite() && self.h_initial_s >= 0.0) {
            return Err(IntegrateError::InvalidInitialStep {
                h_initial_s: self.h_initial_s,
            });
        }
        if !(self.h_min_s.is_finite()
            && self.h_min_s >= 0.0
            && self.h_max_s > 0.0
            && self.h_max_s >= self.h_min_s)
        {
            return Err(IntegrateError::InvalidStepBounds {
                h_min_s: self.h_min_s,
                h_max_s: self.h_max_s,
            });
        }
        if self.max_steps == 0 {
            return Err(IntegrateError::ZeroMaxSteps);
        }
        if !(self.safety > 0.0 && self.safety < 1.0) {
            return Err(IntegrateError::InvalidSafety {
                safety: self.safety,
            });
        }
        if !(self.factor_min > 0.0
            && self.factor_min < 1.0
            && self.factor_max > 1.0
            && self.factor_max.is_finite())
        {
            return Err(IntegrateError::InvalidStepFactors {
                factor_min: self.factor_min,
                factor_max: self.factor_max,
            });
        }
        if !(0.0..=0.2).contains(&self.beta) {
            return Err(IntegrateError::InvalidBeta { beta: self.beta });
        }
        Ok(())
    }
}

/// Work counters of an adaptive integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Stats {
    /// Accepted steps.
    pub accepted_steps: u64,
    /// Steps rejected by the error control.
    pub rejected_steps: u64,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
}

/// Continuous extension of one accepted DOPRI5 step: a 4th-order polynomial in time that
/// matches the state at both ends of the step (Hairer's `CONTD5`). Its error inside the
/// step is of the same order as the step's local error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DenseOutput<const N: usize> {
    t_start_s: f64,
    t_end_s: f64,
    y_start: SVector<f64, N>,
    y_end: SVector<f64, N>,
    /// y1 - y0.
    r2: SVector<f64, N>,
    r3: SVector<f64, N>,
    r4: SVector<f64, N>,
    r5: SVector<f64, N>,
}

impl<const N: usize> DenseOutput<N> {
    /// Time at the start of the step, s.
    #[must_use]
    pub fn t_start_s(&self) -> f64 {
        self.t_start_s
    }

    /// Time at the end of the step, s (before `t_start_s` when integrating backward).
    #[must_use]
    pub fn t_end_s(&self) -> f64 {
        self.t_end_s
    }

    /// State at the start of the step.
    #[must_use]
    pub fn y_start(&self) -> SVector<f64, N> {
        self.y_start
    }

    /// State at the end of the step (the integrator's 5th-order solution).
    #[must_use]
    pub fn y_end(&self) -> SVector<f64, N> {
        self.y_end
    }

    /// Interpolated state at time `t_s` (s), which must lie inside the step (ends
    /// included). Returns the stored end states exactly at the ends.
    ///
    /// # Errors
    /// [`IntegrateError::OutsideStep`] when `t_s` is outside the step or not finite.
    pub fn eval(&self, t_s: f64) -> Result<SVector<f64, N>, IntegrateError> {
        let (lo, hi) = if self.t_start_s <= self.t_end_s {
            (self.t_start_s, self.t_end_s)
        } else {
            (self.t_end_s, self.t_start_s)
        };
        if !(t_s >= lo && t_s <= hi) {
            return Err(IntegrateError::OutsideStep {
                t_s,
                t_start_s: self.t_start_s,
                t_end_s: self.t_end_s,
            });
        }
        if t_s == self.t_start_s {
            return Ok(self.y_start);
        }
        if t_s == self.t_end_s {
            return Ok(self.y_end);
        }
        let theta = (t_s - self.t_start_s) / (self.t_end_s - self.t_start_s);
        let theta1 = 1.0 - theta;
        Ok(self.y_start
            + (self.r2 + (self.r3 + (self.r4 + self.r5 * theta1) * theta) * theta1) * theta)
    }
}

/// Adaptive Dormand-Prince 5(4) stepper holding the current time, state, next step size
/// and the derivative at the current point (first-same-as-last).
///
/// The right-hand side is passed to every call rather than stored, so the caller may
/// change what the dynamics capture between steps; if that makes the dynamics jump (an
/// impulse, a mass drop), call [`Dopri5::reset`] at that time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dopri5<const N: usize> {
    settings: AdaptiveSettings<N>,
    atol: SVector<f64, N>,
    t_s: f64,
    y: SVector<f64, N>,
    /// f(t, y), reused as the first stage of the next step.
    k1: SVector<f64, N>,
    /// Magnitude of the next step to try, s; 0 until chosen.
    h_s: f64,
    /// Previous accepted error norm (PI controller memory).
    err_old: f64,
    last_rejected: bool,
    stats: Stats,
}

/// Stages and error norm of one attempted step.
struct Trial<const N: usize> {
    y1: SVector<f64, N>,
    k3: SVector<f64, N>,
    k4: SVector<f64, N>,
    k5: SVector<f64, N>,
    k6: SVector<f64, N>,
    k7: SVector<f64, N>,
    err: f64,
}

impl<const N: usize> Dopri5<N> {
    /// A stepper at `(t0_s, y0)`; validates `settings` and evaluates `f(t0, y0)` once.
    ///
    /// # Errors
    /// The settings' [`AdaptiveSettings::validate`] error, [`IntegrateError::NonFiniteTime`],
    /// [`IntegrateError::NonFiniteState`], or the right-hand side's error.
    pub fn new<F, E>(
        f: &mut F,
        t0_s: f64,
        y0: &SVector<f64, N>,
        settings: AdaptiveSettings<N>,
    ) -> Result<Self, E>
    where
        F: FnMut(f64, &SVector<f64, N>) -> Result<SVector<f64, N>, E>,
        E: From<IntegrateError>,
    {
        settings.validate()?;
        let mut stepper = Self {
            settings,
            atol: settings.atol.to_vector(),
            t_s: t0_s,
            y: *y0,
            k1: SVector::zeros(),
            h_s: 0.0,
            err_old: 1e-4,
            last_rejected: false,
            stats: Stats::default(),
        };
        stepper.reset(f, t0_s, y0)?;
        Ok(stepper)
    }

    /// Restarts at a new `(t_s, y)`, e.g. after an impulse, keeping the settings and the
    /// cumulative [`Stats`]. Evaluates `f(t_s, y)` once; the next step size is chosen
    /// afresh (as at construction). On error the stepper is left unchanged.
    ///
    /// # Errors
    /// [`IntegrateError::NonFiniteTime`], [`IntegrateError::NonFiniteState`], or the
    /// right-hand side's error.
    pub fn reset<F, E>(&mut self, f: &mut F, t_s: f64, y: &SVector<f64, N>) -> Result<(), E>
    where
        F: FnMut(f64, &SVector<f64, N>) -> Result<SVector<f64, N>, E>,
        E: From<IntegrateError>,
    {
        finite("t (s)", t_s).map_err(IntegrateError::from)?;
        check_state(t_s, y)?;
        let k1 = eval_rhs(f, t_s, y)?;
        self.stats.rhs_evaluations += 1;
        self.t_s = t_s;
        self.y = *y;
        self.k1 = k1;
        self.h_s = 0.0;
        self.err_old = 1e-4;
        self.last_rejected = false;
        Ok(())
    }

    /// Re-evaluates the derivative at the current point, keeping the step size: for a
    /// right-hand side that changed there (a new command held from this instant), so that
    /// the next step's first stage is the new right-hand side's and not the last stage of
    /// the step before (first same as last). Evaluates `f` once.
    ///
    /// # Errors
    /// The right-hand side's error ([`IntegrateError::NonFiniteDerivative`] included); the
    /// stepper is then unchanged.
    pub fn refresh<F, E>(&mut self, f: &mut F) -> Result<(), E>
    where
        F: FnMut(f64, &SVector<f64, N>) -> Result<SVector<f64, N>, E>,
        E: From<IntegrateError>,
    {
        let k1 = eval_rhs(f, self.t_s, &self.y)?;
        self.stats.rhs_evaluations += 1;
        self.k1 = k1;
        Ok(())
    }

    /// Current time, s.
    #[must_use]
    pub fn t_s(&self) -> f64 {
        self.t_s
    }

    /// Current state.
    #[must_use]
    pub fn y(&self) -> SVector<f64, N> {
        self.y
    }

    /// Magnitude of the next step to be tried, s (0 before the first step after
    /// construction or reset).
    #[must_use]
    pub fn next_step_s(&self) -> f64 {
        self.h_s
    }

    /// Work counters since construction.
    #[must_use]
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// The settings in use.
    #[must_use]
    pub fn settings(&self) -> &AdaptiveSettings<N> {
        &self.settings
    }

    /// Takes one accepted step toward `t_end_s` (s, either side of the current time),
    /// never beyond it: when `t_end_s` is closer than the proposed step (or up to 1 %
    /// farther, within `h_max_s`), the step lands on it exactly. Returns the step's dense
    /// output.
    ///
    /// # Errors
    /// [`IntegrateError::EmptyInterval`] when `t_end_s` equals the current time,
    /// [`IntegrateError::NonFiniteTime`], [`IntegrateError::StepSizeUnderflow`],
    /// [`IntegrateError::MaxStepsExceeded`] (more than `max_steps` attempts in this step),
    /// [`IntegrateError::NonFiniteState`], [`IntegrateError::NonFiniteDerivative`], or the
    /// right-hand side's error. After an error the stepper stays at its last accepted
    /// point.
    pub fn step<F, E>(&mut self, f: &mut F, t_end_s: f64) -> Result<DenseOutput<N>, E>
    where
        F: FnMut(f64, &SVector<f64, N>) -> Result<SVector<f64, N>, E>,
        E: From<IntegrateError>,
    {
        let mut budget = self.settings.max_steps;
        self.step_with_budget(f, t_end_s, &mut budget)
    }

    /// Steps until the current time is exactly `t_end_s` (s); does nothing if it already
    /// is. At most `max_steps` step attempts in this call.
    ///
    /// # Errors
    /// As [`Dopri5::step`], with the budget counted over the whole call.
    pub fn advance_to<F, E>(&mut self, f: &mut F, t_end_s: f64) -> Result<(), E>
    where
        F: FnMut(f64, &SVector<f64, N>) -> Result<SVector<f64, N>, E>,
        E: From<IntegrateError>,
    {
        finite("t_end (s)", t_end_s).map_err(IntegrateError::from)?;
        let mut budget = self.settings.max_steps;
        while self.t_s != t_end_s {
            self.step_with_budget(f, t_end_s, &mut budget)?;
        }
        Ok(())
    }

    fn step_with_budget<F, E>(
        &mut self,
        f: &mut F,
        t_end_s: f64,
        budget: &mut u64,
    ) -> Result<DenseOutput<N>, E>
    where
        F: FnMut(f64, &SVector<f64, N>) -> Result<SVector<f64, N>, E>,
        E: From<IntegrateError>,
    {
        finite("t_end (s)", t_end_s).map_err(IntegrateError::from)?;
        let span = t_end_s - self.t_s;
        if span == 0.0 {
            return Err(IntegrateError::EmptyInterval { t_s: self.t_s }.into());
        }
        let dir = if span > 0.0 { 1.0 } else { -1.0 };
        if self.h_s == 0.0 {
            self.h_s = self.initial_step(f, dir, span.abs())?;
        }
        let s = self.settings;
        let expo = 0.2 - 0.75 * s.beta;
        loop {
            if *budget == 0 {
                return Err(IntegrateError::MaxStepsExceeded {
                    t_s: self.t_s,
                    max_steps: s.max_steps,
                }
                .into());
            }
            *budget -= 1;
            let h_proposed = self.h_s.min(s.h_max_s);
            let remaining = (t_end_s - self.t_s).abs();
            // Land on t_end when it is within 1 % beyond the proposed step (but never
            // beyond h_max), so that no sliver of a step is left over.
            let last = remaining <= (1.01 * h_proposed).min(s.h_max_s);
            let h_mag = if last { remaining } else { h_proposed };
            if !last && (h_mag < s.h_min_s || h_mag <= 10.0 * f64::EPSILON * self.t_s.abs()) {
                return Err(IntegrateError::StepSizeUnderflow {
                    t_s: self.t_s,
                    h_s: h_mag,
                    h_min_s: s.h_min_s,
                }
                .into());
            }
            let t_new = if last {
                t_end_s
            } else {
                self.t_s + dir * h_mag
            };
            let trial = self.attempt(f, dir * h_mag, t_new)?;
            let err_factor = math::powf(trial.err, expo);
            if trial.err <= 1.0 {
                // Accepted: PI controller (Hairer's DOPRI5), step ratio in [factor_min, factor_max].
                let fac = (err_factor / math::powf(self.err_old, s.beta) / s.safety)
                    .clamp(1.0 / s.factor_max, 1.0 / s.factor_min);
                let mut h_next = h_mag / fac;
                if self.last_rejected {
                    h_next = h_next.min(h_mag);
                }
                if last && h_mag < h_proposed {
                    // A step shortened to land says nothing against the proposed size.
                    h_next = h_next.max(h_proposed);
                }
                let dense = self.dense_output(t_new, dir * h_mag, &trial);
                self.err_old = trial.err.max(1e-4);
                self.last_rejected = false;
                self.stats.accepted_steps += 1;
                self.t_s = t_new;
                self.y = trial.y1;
                self.k1 = trial.k7;
                self.h_s = h_next;
                return Ok(dense);
            }
            self.stats.rejected_steps += 1;
            self.last_rejected = true;
            self.h_s = h_mag / (err_factor / s.safety).min(1.0 / s.factor_min);
        }
    }

    /// The six new stages of one step of signed size `h` ending at `t_new`, and the error
    /// norm.
    fn attempt<F, E>(&mut self, f: &mut F, h: f64, t_new: f64) -> Result<Trial<N>, E>
    where
        F: FnMut(f64, &SVector<f64, N>) -> Result<SVector<f64, N>, E>,
        E: From<IntegrateError>,
    {
        let (t, y, k1) = (self.t_s, self.y, self.k1);
        self.stats.rhs_evaluations += 6;
        let k2 = eval_rhs(f, t + C2 * h, &(y + k1 * (A21 * h)))?;
        let k3 = eval_rhs(f, t + C3 * h, &(y + (k1 * A31 + k2 * A32) * h))?;
        let k4 = eval_rhs(f, t + C4 * h, &(y + (k1 * A41 + k2 * A42 + k3 * A43) * h))?;
        let k5 = eval_rhs(
            f,
            t + C5 * h,
            &(y + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * h),
        )?;
        let k6 = eval_rhs(
            f,
            t_new,
            &(y + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * h),
        )?;
        let y1 = y + (k1 * A71 + k3 * A73 + k4 * A74 + k5 * A75 + k6 * A76) * h;
        check_state(t_new, &y1)?;
        let k7 = eval_rhs(f, t_new, &y1)?;
        let e = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * h;
        let rtol = self.settings.rtol;
        // Over slices: nalgebra's matrix iterators (which handle strides) made this loop
        // a tenth of the step's cost.
        let sum: f64 = e
            .as_slice()
            .iter()
            .zip(
                y.as_slice()
                    .iter()
                    .zip(y1.as_slice())
                    .zip(self.atol.as_slice()),
            )
            .map(|(ei, ((y0i, y1i), atol))| {
                let scale = atol + rtol * y0i.abs().max(y1i.abs());
                (ei / scale) * (ei / scale)
            })
            .sum();
        Ok(Trial {
            y1,
            k3,
            k4,
            k5,
            k6,
            k7,
            err: math::sqrt(sum / dim_f64::<N>()),
        })
    }

    fn dense_output(&self, t_new: f64, h: f64, trial: &Trial<N>) -> DenseOutput<N> {
        let y_diff = trial.y1 - self.y;
        let b_spline = self.k1 * h - y_diff;
        DenseOutput {
            t_start_s: self.t_s,
            t_end_s: t_new,
            y_start: self.y,
            y_end: trial.y1,
            r2: y_diff,
            r3: b_spline,
            r4: y_diff - trial.k7 * h - b_spline,
            r5: (self.k1 * D1
                + trial.k3 * D3
                + trial.k4 * D4
                + trial.k5 * D5
                + trial.k6 * D6
                + trial.k7 * D7)
                * h,
        }
    }

    /// Hairer's initial step heuristic (`HINIT`), limited to the interval length, `h_max`
    /// and at least `h_min`. Returns a magnitude, s.
    fn initial_step<F, E>(&mut self, f: &mut F, dir: f64, span_s: f64) -> Result<f64, E>
    where
        F: FnMut(f64, &SVector<f64, N>) -> Result<SVector<f64, N>, E>,
        E: From<IntegrateError>,
    {
        let s = self.settings;
        let h_cap = s.h_max_s.min(span_s);
        if s.h_initial_s > 0.0 {
            return Ok(s.h_initial_s.min(h_cap).max(s.h_min_s));
        }
        let scale: SVector<f64, N> = self.atol + self.y.abs() * s.rtol;
        let rms = |v: &SVector<f64, N>| {
            math::sqrt(v.component_div(&scale).norm_squared() / dim_f64::<N>())
        };
        let d_f = rms(&self.k1);
        let d_y = rms(&self.y);
        let h0 = if d_f <= 1e-5 || d_y <= 1e-5 {
            1e-6
        } else {
            0.01 * d_y / d_f
        }
        .min(h_cap);
        let f1 = eval_rhs(f, self.t_s + dir * h0, &(self.y + self.k1 * (dir * h0)))?;
        self.stats.rhs_evaluations += 1;
        let d2 = rms(&(f1 - self.k1)) / h0;
        let d12 = d2.max(d_f);
        let h1 = if d12 <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            math::powf(0.01 / d12, 0.2)
        };
        Ok((100.0 * h0).min(h1).min(h_cap).max(s.h_min_s))
    }
}

/// `N` as a float (state dimensions are small, so the conversion is exact).
fn dim_f64<const N: usize>() -> f64 {
    N.max(1) as f64
}

/// Integrates `y' = f(t, y)` from `(t0_s, y0)` to exactly `t1_s` (s; `t1_s < t0_s`
/// integrates backward) with the adaptive [`Dopri5`]. Returns the state at `t1_s` and the
/// work counters. `t1_s == t0_s` returns `y0`.
///
/// # Errors
/// As [`Dopri5::new`] and [`Dopri5::advance_to`]; [`IntegrateError::NonFiniteTime`] for a
/// NaN/infinite `t0_s` or `t1_s`.
pub fn integrate_adaptive<F, E, const N: usize>(
    f: &mut F,
    t0_s: f64,
    y0: &SVector<f64, N>,
    t1_s: f64,
    settings: &AdaptiveSettings<N>,
) -> Result<(SVector<f64, N>, Stats), E>
where
    F: FnMut(f64, &SVector<f64, N>) -> Result<SVector<f64, N>, E>,
    E: From<IntegrateError>,
{
    finite("t1 (s)", t1_s).map_err(IntegrateError::from)?;
    let mut stepper = Dopri5::new(f, t0_s, y0, *settings)?;
    stepper.advance_to(f, t1_s)?;
    Ok((stepper.y, stepper.stats))
}
