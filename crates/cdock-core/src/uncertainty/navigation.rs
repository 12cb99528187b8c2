//! Navigation errors of the relative state (`[uncertainty.navigation]`).

use nalgebra::Vector3;
use rand_chacha::ChaCha8Rng;

use super::gauss_markov::GaussMarkov;
use super::random::{Stream, standard_normal, stream};
use crate::orbit::frames::RelativeState;
use crate::param::{DefaultKind::Value, Range, settings};

/// `>= 0` for each axis.
const SIGMAS: Range = Range::NON_NEGATIVE.described("each >= 0");
/// `> 0` for each axis.
const TIME_CONSTANTS: Range = Range::POSITIVE.described("each > 0");

settings! {
    /// Navigation errors: the relative position and velocity (target LVLH) that the controller and the allocator use are the truth plus white noise plus a first-order Gauss-Markov bias per axis, sampled at the control step (all zero: the truth).
    #[derive(Copy)]
    pub struct NavigationSettings {
        /// Standard deviation of the white noise on the relative position, per LVLH axis (radial, along-track, cross-track).
        position_noise_m: [f64; 3] = [0.0; 3]; "m", SIGMAS, Value,
        /// Standard deviation of the white noise on the relative velocity, per LVLH axis.
        velocity_noise_mps: [f64; 3] = [0.0; 3]; "m/s", SIGMAS, Value,
        /// Steady-state standard deviation of the Gauss-Markov position bias, per LVLH axis.
        position_bias_m: [f64; 3] = [0.0; 3]; "m", SIGMAS, Value,
        /// Steady-state standard deviation of the Gauss-Markov velocity bias, per LVLH axis.
        velocity_bias_mps: [f64; 3] = [0.0; 3]; "m/s", SIGMAS, Value,
        /// Time constant of both biases, per LVLH axis (autocorrelation `exp(-tau / T)`).
        bias_time_constant_s: [f64; 3] = [3600.0; 3]; "s", TIME_CONSTANTS, Value,
    }
}

impl NavigationSettings {
    /// Whether any sigma is non-zero.
    #[must_use]
    pub fn active(&self) -> bool {
        [
            self.position_noise_m,
            self.velocity_noise_mps,
            self.position_bias_m,
            self.velocity_bias_mps,
        ]
        .iter()
        .flatten()
        .any(|&s| s != 0.0)
    }
}

/// The navigation errors of one run: the two biases per axis and the white noise, drawn
/// from [`Stream::Navigation`].
#[derive(Debug, Clone)]
pub struct Navigation {
    settings: NavigationSettings,
    rng: ChaCha8Rng,
    position_bias: [GaussMarkov; 3],
    velocity_bias: [GaussMarkov; 3],
    /// Whether a sample was taken (the first is at the biases' initial values).
    started: bool,
}

impl Navigation {
    /// The errors of `settings` for a run of `seed` sampled every `dt_s` (s, > 0): the
    /// biases start from draws of their stationary law.
    #[must_use]
    pub fn new(settings: &NavigationSettings, seed: u64, dt_s: f64) -> Self {
        let mut rng = stream(seed, Stream::Navigation);
        let bias = |sigma: &[f64; 3], rng: &mut ChaCha8Rng| {
            core::array::from_fn(|i| {
                GaussMarkov::new(
                    sigma.get(i).copied().unwrap_or(0.0),
                    settings.bias_time_constant_s.get(i).copied().unwrap_or(1.0),
                    dt_s,
                    standard_normal(rng),
                )
            })
        };
        let position_bias = bias(&settings.position_bias_m, &mut rng);
        let velocity_bias = bias(&settings.velocity_bias_mps, &mut rng);
        Self {
            settings: *settings,
            rng,
            position_bias,
            velocity_bias,
            started: false,
        }
    }

    /// The error of the next control step, m and m/s, target LVLH: the biases (stepped
    /// once per call after the first) plus fresh white noise. Draw order per step:
    /// position bias innovations x, y, z, velocity bias innovations x, y, z (from the
    /// second step), then position noise x, y, z and velocity noise x, y, z.
    pub fn sample(&mut self) -> RelativeState {
        if self.started {
            for b in self
                .position_bias
                .iter_mut()
                .chain(self.velocity_bias.iter_mut())
            {
                b.step(standard_normal(&mut self.rng));
            }
        }
        self.started = true;
        let rng = &mut self.rng;
        let mut noise = |sigma: &[f64; 3]| -> Vector3<f64> {
            Vector3::from_fn(|i, _| sigma.get(i).copied().unwrap_or(0.0) * standard_normal(rng))
        };
        let pn = noise(&self.settings.position_noise_m);
        let vn = noise(&self.settings.velocity_noise_mps);
        let value = |b: &[GaussMarkov; 3]| {
            Vector3::from_fn(|i, _| b.get(i).map_or(0.0, GaussMarkov::value))
        };
        RelativeState {
            position_m: value(&self.position_bias) + pn,
            velocity_mps: value(&self.velocity_bias) + vn,
        }
    }

    /// The navigation solution of the next control step: `truth` plus [`Navigation::sample`].
    pub fn solution(&mut self, truth: &RelativeState) -> RelativeState {
        let e = self.sample();
        RelativeState {
            position_m: truth.position_m + e.position_m,
            velocity_mps: truth.velocity_mps + e.velocity_mps,
        }
    }
}
