//! The run's settings as a scenario declares them: `[simulation]` (control period,
//! duration, docking tolerances, recording) and `[simulation.integrator]` (the adaptive
//! DOPRI5 of the 13-element state), declared once with their units, ranges and defaults
//! ([`crate::param`]).

use super::STATE_DIM;
use crate::integrate::{AbsTol, AdaptiveSettings, IntegrateError};
use crate::param::DefaultKind::{Computed, Value};
use crate::param::{Range, settings};

/// `> 0`, possibly infinite (`inf` = no limit).
const POSITIVE_OR_INF: Range = Range::new("> 0, >= h_min_s (inf = no limit)", |x| x > 0.0);
/// `(0, 1)`.
const UNIT_OPEN: Range = Range::new("(0, 1)", |x| x > 0.0 && x < 1.0);
/// `>= 1`.
const AT_LEAST_ONE: Range = Range::new(">= 1", |x| x.is_finite() && x >= 1.0);

/// `>= 1`, and at most [`super::MAX_RECORDS`] records (checked with the run length).
const RECORD_EVERY: Range = AT_LEAST_ONE
    .described(">= 1; at most 1000000 records: duration_s / control_period_s / record_every + 2");

/// Default run length of the Lyapunov law (which has no predefined time), s.
pub const LYAPUNOV_DEFAULT_DURATION_S: f64 = 72_000.0;

settings! {
    /// Run settings and docking tolerances (docs/model.md section 11).
    #[derive(Copy)]
    pub struct SimulationSettings {
        /// Control period (zero-order hold).
        control_period_s: f64 = 1.0; "s", Range::POSITIVE, Value,
        /// Run length before a timeout.
        duration_s: Option<f64> = None; "s", Range::POSITIVE, Computed("`T1 + T2` (PTSMC), 72000.0 (Lyapunov)"),
        /// Docked when the distance to the docking point is below this...
        position_tolerance_m: f64 = 0.05; "m", Range::POSITIVE, Value,
        /// ...and the relative speed below this; a contact faster than this is a collision.
        velocity_tolerance_mps: f64 = 1e-3; "m/s", Range::POSITIVE, Value,
        /// Record every this many control steps (the first and last instants always).
        record_every: u32 = 60; "control steps", RECORD_EVERY, Value,
    }
    tables {
        /// Integrator settings.
        integrator: IntegratorSettings,
    }
}

settings! {
    /// Adaptive DOPRI5 settings for the 13-element state (both MEE sets and the delta-v).
    #[derive(Copy)]
    pub struct IntegratorSettings {
        /// Relative tolerance.
        rtol: f64 = 1e-13; "-", UNIT_OPEN, Value,
        /// Absolute tolerance on `p` of both craft.
        atol_p_m: f64 = 1e-6; "m", Range::POSITIVE, Value,
        /// Absolute tolerance on `f, g, h, k, L` of both craft.
        atol_elements: f64 = 1e-15; "- (rad for L)", Range::POSITIVE, Value,
        /// Absolute tolerance on the accumulated control delta-v.
        atol_delta_v_mps: f64 = 1e-12; "m/s", Range::POSITIVE, Value,
        /// First step.
        h_initial_s: f64 = 0.0; "s", Range::NON_NEGATIVE.described(">= 0 (0 = automatic)"), Value,
        /// Smallest step.
        h_min_s: f64 = 0.0; "s", Range::NON_NEGATIVE, Value,
        /// Largest step.
        h_max_s: f64 = f64::INFINITY; "s", POSITIVE_OR_INF, Value,
        /// Step attempts (accepted + rejected) allowed per integrator call; the run calls it once per step, so this bounds the rejections of one step.
        max_steps: u64 = 100_000; "-", AT_LEAST_ONE, Value,
        /// Step-size safety factor.
        safety: f64 = 0.9; "-", UNIT_OPEN, Value,
        /// Smallest ratio new step / old step.
        factor_min: f64 = 0.2; "-", UNIT_OPEN, Value,
        /// Largest ratio new step / old step.
        factor_max: f64 = 10.0; "-", Range::new("> 1, finite", |x| x.is_finite() && x > 1.0), Value,
        /// Lund stabilisation exponent of the PI step control.
        beta: f64 = 0.04; "-", Range::new("[0, 0.2]", |x| (0.0..=0.2).contains(&x)), Value,
    }
}

impl IntegratorSettings {
    /// The integrator of the run's state ([`STATE_DIM`] elements: the target's MEE, the
    /// chaser's MEE, the accumulated delta-v), with `atol_p_m` on both `p`,
    /// `atol_elements` on `f, g, h, k, L` of both craft and `atol_delta_v_mps` on the
    /// delta-v.
    ///
    /// # Errors
    /// [`IntegrateError`] if a setting is out of its range or `h_min_s > h_max_s` (the
    /// one check across keys).
    pub fn adaptive(&self) -> Result<AdaptiveSettings<STATE_DIM>, IntegrateError> {
        let (p, e, dv) = (self.atol_p_m, self.atol_elements, self.atol_delta_v_mps);
        let atol = AbsTol::PerComponent(nalgebra::SVector::from_column_slice(&[
            p, e, e, e, e, e, p, e, e, e, e, e, dv,
        ]));
        let settings = AdaptiveSettings {
            rtol: self.rtol,
            atol,
            h_initial_s: self.h_initial_s,
            h_min_s: self.h_min_s,
            h_max_s: self.h_max_s,
            max_steps: self.max_steps,
            safety: self.safety,
            factor_min: self.factor_min,
            factor_max: self.factor_max,
            beta: self.beta,
        };
        settings.validate()?;
        Ok(settings)
    }
}
