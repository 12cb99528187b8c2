//! The random streams of the error models, and the one standard normal draw of the crate
//! (the sweep's dispersions use it too).

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::math::{cos, ln, sqrt};

/// The stream of each error model: a ChaCha8 generator seeded with the run's seed on its
/// own stream number, so switching one model on leaves the draws of the others unchanged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stream {
    /// Per-run draws of the sensing errors (scale and bias of each craft).
    SensingDraws = 1,
    /// Per-step potential-sensing noise.
    SensingNoise = 2,
    /// Per-run draws of the actuator errors (scale factors, misalignments).
    ActuatorDraws = 3,
    /// Per-step current noise.
    ActuatorNoise = 4,
    /// Navigation: the initial biases, then per step the white noise and the bias
    /// innovations.
    Navigation = 5,
}

/// The generator of `stream` for `seed`.
#[must_use]
pub fn stream(seed: u64, stream: Stream) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream as u64);
    rng
}

/// A standard normal draw (Box-Muller, cosine branch; two uniforms per draw, so a stream's
/// sequence of draws is fixed).
pub fn standard_normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>(); // (0, 1]
    let u2: f64 = rng.random::<f64>();
    sqrt(-2.0 * ln(u1)) * cos(2.0 * core::f64::consts::PI * u2)
}

/// A standard normal draw clipped to `[-CLIP, CLIP]` ([`super::CLIP`]).
pub(crate) fn clipped_normal(rng: &mut ChaCha8Rng) -> f64 {
    standard_normal(rng).clamp(-super::CLIP, super::CLIP)
}
