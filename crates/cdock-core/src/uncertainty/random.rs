//! The random streams of the error models, and the one standard normal draw of the crate
//! (the sweep's dispersions use it too).

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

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

/// A standard normal draw (`rand_distr`'s ziggurat: mostly one generator word and no
/// transcendental function per draw; the same sequence for the same stream on every
/// platform).
pub fn standard_normal(rng: &mut ChaCha8Rng) -> f64 {
    rng.sample(StandardNormal)
}

/// A standard normal draw clipped to `[-CLIP, CLIP]` ([`super::CLIP`]).
pub(crate) fn clipped_normal(rng: &mut ChaCha8Rng) -> f64 {
    standard_normal(rng).clamp(-super::CLIP, super::CLIP)
}

/// `sigma z`, and `+0` for a zero `sigma` (not `-0` for a negative draw `z`: a model that
/// is off reports zeros). The draw is taken either way, so the stream stays aligned.
pub(crate) fn scaled(sigma: f64, z: f64) -> f64 {
    if sigma == 0.0 { 0.0 } else { sigma * z }
}
