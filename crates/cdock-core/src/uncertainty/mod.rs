//! What the controller and the allocator do not know: navigation, potential-sensing and
//! actuator errors (issue 21; the model is docs/model.md section 15, the scenario's
//! `[uncertainty]` table is in docs/scenario.md, "What the controller does not know").
//!
//! A run keeps two worlds apart. The **truth** is the integrated state, the potentials the
//! craft actually hold and the forces that actually act. The **knowledge** is what the
//! loop computes with: the navigation solution the controller and the allocator are given,
//! the potentials the allocator plans its Coulomb force with, and the plan itself. With
//! every model off (the default) the two are the same objects and a run is bit for bit the
//! run without this module.
//!
//! The models (each off while its sigmas are zero):
//! - [`navigation`]: the relative position and velocity, target LVLH, are the truth plus
//!   white noise plus a first-order Gauss-Markov bias per axis ([`GaussMarkov`]), sampled
//!   at the control step.
//! - [`sensing`]: each craft's potential is regulated on its sensed value
//!   `V_s = V (1 + s) + b + n` (scale `s` and bias `b` drawn per run, noise `n` per
//!   step), so a command `V_cmd` leaves the craft at `V = (V_cmd - b - n) / (1 + s)`;
//!   the truth force acts there.
//! - [`actuators`]: a current scale factor per emitter and for the gun (drawn per run),
//!   relative current noise per step, a thrust-direction misalignment per emitter (an angle
//!   drawn per run about a random axis normal to the emitter's direction), and a command
//!   delay of `k` control steps (in the simulation loop).
//!
//! Every draw comes from its own ChaCha8 stream of the one seed `uncertainty.seed`
//! ([`Stream`]), so the draws of one model do not move when another is switched on, and a
//! run is the same whatever the number of threads a sweep runs on.

pub mod actuators;
mod gauss_markov;
pub mod navigation;
mod random;
pub mod sensing;

pub use actuators::{ActuatorErrorSettings, Actuators, MAX_DELAY_STEPS};
pub use gauss_markov::GaussMarkov;
pub use navigation::{Navigation, NavigationSettings};
pub use random::{Stream, standard_normal, stream};
pub use sensing::{PotentialSensing, Sensing, SensingSettings};

use crate::check::BadParameter;
use crate::param::{DefaultKind::Value, Range, Settings, settings};

/// The largest sigma of a relative error drawn as `1 + sigma z` (scale factors, relative
/// current noise), dimensionless: with the draws `z` clipped to `[-5, 5]` ([`CLIP`]) the
/// factor stays at or above 0.25, so a current or a regulated potential never changes sign.
pub const MAX_RELATIVE_SIGMA: f64 = 0.15;

/// Standard normal draws of the error models are clipped to `[-CLIP, CLIP]`
/// (dimensionless): a change in 1.7 million draws that keeps every factor positive.
pub const CLIP: f64 = 5.0;

/// `[0, 0.15]`: a relative sigma.
pub(crate) const RELATIVE_SIGMA: Range = Range::new("[0, 0.15]", |x| {
    x.is_finite() && (0.0..=MAX_RELATIVE_SIGMA).contains(&x)
});

settings! {
    /// What the controller and the allocator do not know (every error off by default): navigation, potential-sensing and actuator errors, drawn from streams of one seed.
    pub struct UncertaintySettings {
        /// Seed of every draw of the error models (a sweep varies it with `distribution = "seed"`).
        seed: u64 = 0; "-", Range::choice("integer >= 0"), Value,
    }
    tables {
        /// Navigation errors of the relative state the controller and the allocator use.
        navigation: NavigationSettings,
        /// Errors of the potentials the allocator plans its Coulomb force with.
        sensing: SensingSettings,
        /// Errors of the emitters, the gun and the command timing.
        actuators: ActuatorErrorSettings,
    }
}

/// The validated error models of one run (see the module docs); `Copy`, so a run's
/// configuration stays a plain value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Uncertainty {
    /// Seed of every stream.
    pub seed: u64,
    /// Navigation errors.
    pub navigation: NavigationSettings,
    /// Potential-sensing errors.
    pub sensing: SensingSettings,
    /// Actuator errors and delay.
    pub actuators: ActuatorErrorSettings,
}

impl Uncertainty {
    /// Checks every key against its range (a scenario names the key by its whole path,
    /// `uncertainty.navigation.position_noise_m`, from its own check of the tables).
    ///
    /// # Errors
    /// [`BadParameter`] naming the first bad key of its table.
    pub fn try_new(settings: &UncertaintySettings) -> Result<Self, BadParameter> {
        settings.navigation.validate()?;
        settings.sensing.validate()?;
        settings.actuators.validate()?;
        Ok(Self {
            seed: settings.seed,
            navigation: settings.navigation,
            sensing: settings.sensing,
            actuators: settings.actuators,
        })
    }

    /// Whether any model is on.
    #[must_use]
    pub fn any_active(&self) -> bool {
        self.navigation.active() || self.sensing.active() || self.actuators.active()
    }
}

/// Per-run draws and per-step samples of every model of one run (the state the loop
/// carries; created at the start of a run from [`Uncertainty`]).
#[derive(Debug, Clone)]
pub struct Errors {
    /// The models.
    pub model: Uncertainty,
    /// Navigation errors.
    pub navigation: Navigation,
    /// Potential sensing.
    pub sensing: Sensing,
    /// Actuator errors (the delay is the loop's).
    pub actuators: Actuators,
}

impl Errors {
    /// The draws of a run of `model` over control periods of `control_period_s` (s).
    #[must_use]
    pub fn new(model: &Uncertainty, control_period_s: f64) -> Self {
        Self {
            model: *model,
            navigation: Navigation::new(&model.navigation, model.seed, control_period_s),
            sensing: Sensing::new(&model.sensing, model.seed),
            actuators: Actuators::new(&model.actuators, model.seed),
        }
    }
}

/// What a run drew once (per run) of its error models: the values a reviewer checks and a
/// re-run reproduces.
#[cfg(feature = "alloc")]
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Draws {
    /// Scale error of the target's sensed potential, dimensionless.
    pub target_potential_scale: f64,
    /// Bias of the target's sensed potential, V.
    pub target_potential_bias_v: f64,
    /// Scale error of the chaser's sensed potential, dimensionless.
    pub chaser_potential_scale: f64,
    /// Bias of the chaser's sensed potential, V.
    pub chaser_potential_bias_v: f64,
    /// Current scale error of the gun, dimensionless (delivered = commanded (1 + e)).
    pub gun_current_scale: f64,
    /// Current scale error per emitter, layout order, dimensionless.
    pub emitter_current_scale: alloc::vec::Vec<f64>,
    /// Thrust-direction misalignment per emitter, layout order, rad (the angle between the
    /// nominal and the actual direction).
    pub emitter_misalignment_rad: alloc::vec::Vec<f64>,
}

#[cfg(feature = "alloc")]
impl Errors {
    /// The per-run draws of a layout of `thrusters` emitters.
    #[must_use]
    pub fn draws(&self, thrusters: usize) -> Draws {
        let s = &self.sensing;
        let a = &self.actuators;
        let n = thrusters.min(crate::allocation::MAX_THRUSTERS);
        Draws {
            target_potential_scale: s.target.scale,
            target_potential_bias_v: s.target.bias_v,
            chaser_potential_scale: s.chaser.scale,
            chaser_potential_bias_v: s.chaser.bias_v,
            gun_current_scale: a.gun_scale(),
            emitter_current_scale: (0..n).map(|j| a.emitter_scale(j)).collect(),
            emitter_misalignment_rad: (0..n).map(|j| a.misalignment_rad(j)).collect(),
        }
    }
}
