//! Potential-sensing errors (`[uncertainty.sensing]`).
//!
//! The sensed potential of a craft is `V_s = V (1 + s) + b + n`: a scale error `s` and a
//! bias `b` drawn once per run, and a noise `n` drawn every control step. The target's is
//! sensed from the chaser (touchless sensing), the chaser's on board. A craft whose
//! potential is regulated on its sensed value to the command `V_cmd` (a charge-control
//! loop, or the target's guns holding `V_t`) settles where `V_s = V_cmd`:
//! `V = (V_cmd - b - n) / (1 + s)` ([`PotentialSensing::actual_v`]). The allocator plans
//! its Coulomb force with `V_cmd` (what it believes), the truth force acts at `V`.

use rand_chacha::ChaCha8Rng;

use super::RELATIVE_SIGMA;
use super::random::{Stream, clipped_normal, scaled, standard_normal, stream};
use crate::param::{DefaultKind::Value, Range, settings};

settings! {
    /// Potential-sensing errors: the sensed potential of each craft is `V (1 + s) + b + n` (scale `s` and bias `b` drawn per run, noise `n` per control step); each craft is regulated on its sensed value, so the truth force acts at `(V_cmd - b - n) / (1 + s)` while the allocator plans with `V_cmd` (all zero: exact).
    #[derive(Copy)]
    pub struct SensingSettings {
        /// Standard deviation of the target potential's scale error `s_t` (drawn per run; draws clipped at 5 sigma).
        target_scale: f64 = 0.0; "-", RELATIVE_SIGMA, Value,
        /// Standard deviation of the target potential's bias `b_t` (drawn per run).
        target_bias_v: f64 = 0.0; "V", Range::NON_NEGATIVE, Value,
        /// Standard deviation of the target potential's noise (per control step).
        target_noise_v: f64 = 0.0; "V", Range::NON_NEGATIVE, Value,
        /// Standard deviation of the chaser potential's scale error `s_c` (drawn per run; draws clipped at 5 sigma).
        chaser_scale: f64 = 0.0; "-", RELATIVE_SIGMA, Value,
        /// Standard deviation of the chaser potential's bias `b_c` (drawn per run).
        chaser_bias_v: f64 = 0.0; "V", Range::NON_NEGATIVE, Value,
        /// Standard deviation of the chaser potential's noise (per control step).
        chaser_noise_v: f64 = 0.0; "V", Range::NON_NEGATIVE, Value,
    }
}

impl SensingSettings {
    /// Whether any sigma is non-zero.
    #[must_use]
    pub fn active(&self) -> bool {
        [
            self.target_scale,
            self.target_bias_v,
            self.target_noise_v,
            self.chaser_scale,
            self.chaser_bias_v,
            self.chaser_noise_v,
        ]
        .iter()
        .any(|&s| s != 0.0)
    }
}

/// The sensing error of one craft in one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PotentialSensing {
    /// Scale error `s`, dimensionless (drawn per run).
    pub scale: f64,
    /// Bias `b`, V (drawn per run).
    pub bias_v: f64,
    /// Standard deviation of the noise per step, V.
    pub noise_sigma_v: f64,
}

impl PotentialSensing {
    /// The potential, V, at which a craft regulated on its sensed value to `commanded_v`
    /// (V) settles, with this step's noise `noise_v` (V): `(V_cmd - b - n) / (1 + s)`.
    #[must_use]
    pub fn actual_v(&self, commanded_v: f64, noise_v: f64) -> f64 {
        (commanded_v - self.bias_v - noise_v) / (1.0 + self.scale)
    }

    /// The sensed value of an actual potential `actual_v` (V) with noise `noise_v` (V):
    /// `V (1 + s) + b + n`.
    #[must_use]
    pub fn sensed_v(&self, actual_v: f64, noise_v: f64) -> f64 {
        actual_v * (1.0 + self.scale) + self.bias_v + noise_v
    }
}

/// The sensing errors of both craft in one run ([`Stream::SensingDraws`] for the per-run
/// draws, [`Stream::SensingNoise`] for the noise).
#[derive(Debug, Clone)]
pub struct Sensing {
    /// The target's (sensed from the chaser).
    pub target: PotentialSensing,
    /// The chaser's.
    pub chaser: PotentialSensing,
    rng: ChaCha8Rng,
}

impl Sensing {
    /// The draws of `settings` for a run of `seed`: in order the target's scale and bias,
    /// then the chaser's (each a standard normal times its sigma; the scale draws clipped
    /// at 5 sigma).
    #[must_use]
    pub fn new(settings: &SensingSettings, seed: u64) -> Self {
        let mut draws = stream(seed, Stream::SensingDraws);
        let mut craft = |scale: f64, bias: f64, noise: f64| PotentialSensing {
            scale: scaled(scale, clipped_normal(&mut draws)),
            bias_v: scaled(bias, standard_normal(&mut draws)),
            noise_sigma_v: noise,
        };
        let target = craft(
            settings.target_scale,
            settings.target_bias_v,
            settings.target_noise_v,
        );
        let chaser = craft(
            settings.chaser_scale,
            settings.chaser_bias_v,
            settings.chaser_noise_v,
        );
        Self {
            target,
            chaser,
            rng: stream(seed, Stream::SensingNoise),
        }
    }

    /// This control step's noise of the target and the chaser, V (two draws per step, in
    /// that order).
    pub fn noise_v(&mut self) -> [f64; 2] {
        let t = self.target.noise_sigma_v * standard_normal(&mut self.rng);
        let c = self.chaser.noise_sigma_v * standard_normal(&mut self.rng);
        [t, c]
    }
}
