//! A bounded, seeded, smooth test disturbance, given directly in RTN.

use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{Perturbation, PerturbationError, check_positive, spacecraft_rtn_to_eci};
use crate::check::finite;
use crate::math;
use crate::orbit::CartesianState;
use crate::param::{DefaultKind::Value, Range};

/// Sinusoids per RTN axis in a [`BoundedDisturbance`].
pub const DISTURBANCE_TERMS: usize = 4;

/// Parameters of a [`BoundedDisturbance`].
///
/// Default: seed 0, bound 1e-8 m/s^2 (the matched-disturbance bound `gamma` of the
/// docs/model.md section 12 demo), frequencies 1e-5 to 1e-3 Hz (periods of 17 min to 28 h).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DisturbanceParams {
    /// Seed of the ChaCha8 generator; the same seed gives bit-identical disturbances.
    pub seed: u64,
    /// Bound on the Euclidean norm of the acceleration, m/s^2, > 0.
    pub bound_m_s2: f64,
    /// Lowest frequency, Hz, > 0.
    pub f_min_hz: f64,
    /// Highest frequency, Hz, >= `f_min_hz`, finite.
    pub f_max_hz: f64,
}

impl Default for DisturbanceParams {
    fn default() -> Self {
        Self {
            seed: 0,
            bound_m_s2: 1e-8,
            f_min_hz: 1e-5,
            f_max_hz: 1e-3,
        }
    }
}

/// A deterministic disturbance acceleration in the spacecraft's RTN frame (m/s^2):
/// on each axis `i`, `a_i(t) = sum_k A_ik sin(omega_ik t + phi_ik)` with
/// [`DISTURBANCE_TERMS`] terms. It is smooth in time (an adaptive integrator handles it)
/// and does not depend on the state.
///
/// Drawn from `ChaCha8Rng::seed_from_u64(seed)`, per axis and term in this order: a raw
/// weight `w` uniform in [0.25, 1), a frequency log-uniform in `[f_min, f_max]`, a phase
/// uniform in [0, 2 pi). The weights of each axis are scaled so that
/// `sum_k |A_ik| = (1 - 1e-12) bound / sqrt(3)`.
///
/// Bound, by construction: `|a_i(t)| <= sum_k |A_ik| < bound / sqrt(3)` for every axis,
/// so `|a(t)|^2 = sum_i a_i^2 < 3 bound^2 / 3 = bound^2`. The factor `1 - 1e-12` absorbs
/// rounding in the sums. The bound is reached only when all twelve terms peak together;
/// sampled over 1e7 s with the default band, the largest norm is 0.8 to 0.9 of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundedDisturbance {
    bound_m_s2: f64,
    amplitude_m_s2: [[f64; DISTURBANCE_TERMS]; 3],
    omega_rad_s: [[f64; DISTURBANCE_TERMS]; 3],
    phase_rad: [[f64; DISTURBANCE_TERMS]; 3],
}

impl BoundedDisturbance {
    /// Draws a disturbance from `params`.
    ///
    /// # Errors
    /// [`PerturbationError::NonPositive`] / [`PerturbationError::NonFinite`] for the bound,
    /// [`PerturbationError::InvalidBand`] for the frequencies.
    pub fn try_new(params: &DisturbanceParams) -> Result<Self, PerturbationError> {
        let bound = check_positive("disturbance bound (m/s^2)", params.bound_m_s2)?;
        let (f_min, f_max) = (params.f_min_hz, params.f_max_hz);
        if !(f_min > 0.0 && f_max >= f_min && f_max.is_finite()) {
            return Err(PerturbationError::InvalidBand {
                f_min_hz: f_min,
                f_max_hz: f_max,
            });
        }
        let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
        let mut amplitude_m_s2 = [[0.0; DISTURBANCE_TERMS]; 3];
        let mut omega_rad_s = [[0.0; DISTURBANCE_TERMS]; 3];
        let mut phase_rad = [[0.0; DISTURBANCE_TERMS]; 3];
        let two_pi = 2.0 * core::f64::consts::PI;
        let axis_sum = (1.0 - 1e-12) * bound / math::sqrt(3.0);
        for ((amps, omegas), phases) in amplitude_m_s2
            .iter_mut()
            .zip(omega_rad_s.iter_mut())
            .zip(phase_rad.iter_mut())
        {
            for ((a, w), p) in amps
                .iter_mut()
                .zip(omegas.iter_mut())
                .zip(phases.iter_mut())
            {
                *a = 0.25 + 0.75 * rng.random::<f64>();
                *w = two_pi * f_min * math::powf(f_max / f_min, rng.random::<f64>());
                *p = two_pi * rng.random::<f64>();
            }
            let total: f64 = amps.iter().sum();
            for a in amps.iter_mut() {
                *a *= axis_sum / total;
            }
        }
        Ok(Self {
            bound_m_s2: bound,
            amplitude_m_s2,
            omega_rad_s,
            phase_rad,
        })
    }

    /// The declared bound on `|a|`, m/s^2.
    #[must_use]
    pub fn bound_m_s2(&self) -> f64 {
        self.bound_m_s2
    }

    /// The disturbance at time `t_s` (s), m/s^2, in the spacecraft's RTN frame.
    ///
    /// # Errors
    /// [`PerturbationError::NonFinite`] for a NaN/infinite time.
    pub fn acceleration_rtn_at(&self, t_s: f64) -> Result<Vector3<f64>, PerturbationError> {
        finite("time (s)", t_s)?;
        let mut a = Vector3::zeros();
        for (((ai, amps), omegas), phases) in a
            .iter_mut()
            .zip(self.amplitude_m_s2.iter())
            .zip(self.omega_rad_s.iter())
            .zip(self.phase_rad.iter())
        {
            *ai = amps
                .iter()
                .zip(omegas.iter().zip(phases.iter()))
                .map(|(amp, (w, p))| amp * math::sin(w * t_s + p))
                .sum();
        }
        Ok(a)
    }
}

impl Perturbation for BoundedDisturbance {
    /// The disturbance rotated from the RTN frame of `state` into ECI, m/s^2.
    ///
    /// # Errors
    /// As [`BoundedDisturbance::acceleration_rtn_at`], and the frame errors of a state
    /// without an RTN frame.
    fn acceleration_eci(
        &self,
        t_s: f64,
        state: &CartesianState,
    ) -> Result<Vector3<f64>, PerturbationError> {
        spacecraft_rtn_to_eci(state, &self.acceleration_rtn_at(t_s)?)
    }

    /// The disturbance at `t_s` (s), m/s^2, RTN; the state is not used.
    fn acceleration_rtn(
        &self,
        t_s: f64,
        _state: &CartesianState,
    ) -> Result<Vector3<f64>, PerturbationError> {
        self.acceleration_rtn_at(t_s)
    }
}

crate::param::settings! {
    /// Seeded, smooth test disturbance in RTN with a guaranteed norm bound.
    #[derive(Copy)]
    pub struct DisturbanceSettings {
        /// Switch the bounded test disturbance on.
        enabled: bool = false; "-", Range::choice("true or false"), Value,
        /// Seed of the generator (same seed, same disturbance).
        seed: u64 = 0; "-", Range::choice("[0, 2^63)"), Value,
        /// Bound on the disturbance's norm.
        bound_mps2: f64 = 1e-8; "m/s^2", Range::POSITIVE, Value,
        /// Lowest frequency.
        f_min_hz: f64 = 1e-5; "Hz", Range::POSITIVE, Value,
        /// Highest frequency.
        f_max_hz: f64 = 1e-3; "Hz", Range::POSITIVE.described(">= f_min_hz, finite"), Value,
    }
}
