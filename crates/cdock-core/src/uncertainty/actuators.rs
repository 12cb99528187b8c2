//! Actuator errors (`[uncertainty.actuators]`): what the emitters and the gun deliver for
//! the currents the allocator commanded, and the command delay.
//!
//! Emitter `j` delivers `I_j+- (1 + e_j) (1 + n)` with a scale error `e_j` drawn per run
//! and a relative noise `n` drawn per step and per current; the gun `I_g (1 + e_g) (1 +
//! n)`. Emitter `j` pushes along its direction turned by an angle `delta_j` (drawn per
//! run) about an axis normal to it (its azimuth uniform, drawn per run). The thrust is
//! eq 29 at the delivered currents and the actual chaser potential; the propellant flow
//! and the charge balance follow the delivered currents. The delay of `k` control steps is
//! applied by the simulation loop (a command planned at step `n` acts from step `n + k`).

use nalgebra::{Rotation3, Unit, Vector3};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use super::RELATIVE_SIGMA;
use super::random::{Stream, clipped_normal, scaled, stream};
use crate::allocation::{MAX_THRUSTERS, ThrusterCurrents, ThrusterLayout};
use crate::param::{DefaultKind::Value, Range, settings};
use crate::thruster::{Polarity, ThrusterError};

/// The longest command delay, control steps.
pub const MAX_DELAY_STEPS: u32 = 10_000;

/// `[0, 0.1]` rad.
const ANGLE_SIGMA: Range = Range::new("[0, 0.1]", |x| x.is_finite() && (0.0..=0.1).contains(&x));
/// A delay.
const DELAY: Range = Range::new(
    "0 to 10000, and delay_steps * simulation.control_period_s < the run length",
    |x| (0.0..=f64::from(MAX_DELAY_STEPS)).contains(&x),
);

settings! {
    /// Actuator errors: current scale factors per emitter and for the gun (drawn per run), relative current noise (per step), a thrust-direction misalignment per emitter (drawn per run) and a command delay (all zero: exact).
    #[derive(Copy)]
    pub struct ActuatorErrorSettings {
        /// Standard deviation of each emitter's current scale error (delivered = commanded (1 + e); drawn per run, clipped at 5 sigma).
        emitter_scale: f64 = 0.0; "-", RELATIVE_SIGMA, Value,
        /// Standard deviation of the gun's current scale error (drawn per run, clipped at 5 sigma).
        gun_scale: f64 = 0.0; "-", RELATIVE_SIGMA, Value,
        /// Standard deviation of the relative noise on every delivered current (per control step, clipped at 5 sigma).
        current_noise: f64 = 0.0; "-", RELATIVE_SIGMA, Value,
        /// Standard deviation of each emitter's thrust-direction misalignment angle (drawn per run, about a random axis normal to the emitter's direction, clipped at 5 sigma).
        misalignment_rad: f64 = 0.0; "rad", ANGLE_SIGMA, Value,
        /// Command delay: a command planned at control step `n` acts from step `n + k` (before step `k`, nothing acts: zero thrust, zero commanded potentials).
        delay_steps: u32 = 0; "control steps", DELAY, Value,
    }
}

impl ActuatorErrorSettings {
    /// Whether the current or direction errors are on (the delay aside).
    #[must_use]
    pub fn errors_active(&self) -> bool {
        self.emitter_scale != 0.0
            || self.gun_scale != 0.0
            || self.current_noise != 0.0
            || self.misalignment_rad != 0.0
    }

    /// Whether any error or a delay is on.
    #[must_use]
    pub fn active(&self) -> bool {
        self.errors_active() || self.delay_steps != 0
    }
}

/// What the emitters and the gun deliver in one control step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Delivered {
    /// Delivered currents, A, layout order (unused slots zero).
    pub currents: [ThrusterCurrents; MAX_THRUSTERS],
    /// Delivered gun current, A.
    pub gun_current_a: f64,
    /// Thrust, N, chaser RTN (body = RTN).
    pub thrust_rtn_n: Vector3<f64>,
    /// Propellant flow, kg/s.
    pub mass_flow_kg_s: f64,
    /// `sum_j (I_j+ - I_j-)`, A.
    pub net_emitter_current_a: f64,
}

/// The actuator errors of one run ([`Stream::ActuatorDraws`], [`Stream::ActuatorNoise`]).
#[derive(Debug, Clone)]
pub struct Actuators {
    settings: ActuatorErrorSettings,
    gun_scale: f64,
    emitter_scale: [f64; MAX_THRUSTERS],
    misalignment_rad: [f64; MAX_THRUSTERS],
    /// Azimuth of each misalignment axis about the emitter's direction, rad.
    azimuth_rad: [f64; MAX_THRUSTERS],
    /// The turned directions of the layout of the first [`Actuators::deliver`] (a run has
    /// one layout), chaser body.
    turned: Option<[Vector3<f64>; MAX_THRUSTERS]>,
    rng: ChaCha8Rng,
}

impl Actuators {
    /// The per-run draws of `settings` for `seed`: the gun's scale, then for every one of
    /// the [`MAX_THRUSTERS`] slots its scale, misalignment angle and axis azimuth (all
    /// slots drawn, so the draws do not depend on the layout).
    #[must_use]
    pub fn new(settings: &ActuatorErrorSettings, seed: u64) -> Self {
        let mut draws = stream(seed, Stream::ActuatorDraws);
        let gun_scale = scaled(settings.gun_scale, clipped_normal(&mut draws));
        let mut emitter_scale = [0.0; MAX_THRUSTERS];
        let mut misalignment_rad = [0.0; MAX_THRUSTERS];
        let mut azimuth_rad = [0.0; MAX_THRUSTERS];
        for ((e, m), a) in emitter_scale
            .iter_mut()
            .zip(misalignment_rad.iter_mut())
            .zip(azimuth_rad.iter_mut())
        {
            *e = scaled(settings.emitter_scale, clipped_normal(&mut draws));
            *m = scaled(settings.misalignment_rad, clipped_normal(&mut draws)).abs();
            *a = core::f64::consts::TAU * draws.random::<f64>();
        }
        Self {
            settings: *settings,
            gun_scale,
            emitter_scale,
            misalignment_rad,
            azimuth_rad,
            turned: None,
            rng: stream(seed, Stream::ActuatorNoise),
        }
    }

    /// The gun's current scale error, dimensionless.
    #[must_use]
    pub fn gun_scale(&self) -> f64 {
        self.gun_scale
    }

    /// Emitter `j`'s current scale error, dimensionless (0 past the slots).
    #[must_use]
    pub fn emitter_scale(&self, j: usize) -> f64 {
        self.emitter_scale.get(j).copied().unwrap_or(0.0)
    }

    /// Emitter `j`'s misalignment angle, rad (0 past the slots).
    #[must_use]
    pub fn misalignment_rad(&self, j: usize) -> f64 {
        self.misalignment_rad.get(j).copied().unwrap_or(0.0)
    }

    /// Emitter `j`'s actual thrust direction for the nominal unit `direction` (chaser
    /// body): turned by its misalignment angle about the axis normal to `direction` at
    /// its azimuth (measured from `direction x e`, `e` the basis vector least aligned with
    /// `direction`).
    #[must_use]
    pub fn direction(&self, j: usize, direction: &Vector3<f64>) -> Vector3<f64> {
        let angle = self.misalignment_rad(j);
        if angle == 0.0 {
            return *direction;
        }
        let least = direction.iamin();
        let e = Vector3::from_fn(|i, _| if i == least { 1.0 } else { 0.0 });
        let e1 = direction.cross(&e).normalize();
        let e2 = direction.cross(&e1);
        let (s, c) = crate::math::sin_cos(self.azimuth_rad.get(j).copied().unwrap_or(0.0));
        let axis = Unit::new_normalize(e1 * c + e2 * s);
        Rotation3::from_axis_angle(&axis, angle) * direction
    }

    /// What the emitters of `layout` (the same layout at every call of a run: its turned
    /// directions are computed at the first) and the gun deliver for the commanded `currents` (A)
    /// and gun current `gun_a` (A) on a craft at the actual potential `chaser_v` (V); draws
    /// this step's noise (`2 n + 1` draws: `I+`, `I-` per emitter in order, then the gun).
    ///
    /// # Errors
    /// [`ThrusterError::NonFinite`] for a non-finite potential.
    pub fn deliver(
        &mut self,
        layout: &ThrusterLayout,
        currents: &[ThrusterCurrents],
        gun_a: f64,
        chaser_v: f64,
    ) -> Result<Delivered, ThrusterError> {
        let turned = match self.turned {
            Some(t) => t,
            None => {
                let mut t = [Vector3::zeros(); MAX_THRUSTERS];
                for (j, (slot, e)) in t.iter_mut().zip(layout.as_slice()).enumerate() {
                    *slot = self.direction(j, &e.direction_body());
                }
                self.turned = Some(t);
                t
            }
        };
        let noise = self.settings.current_noise;
        let factor =
            |scale: f64, rng: &mut ChaCha8Rng| (1.0 + scale) * (1.0 + noise * clipped_normal(rng));
        let mut out = Delivered {
            currents: [ThrusterCurrents::default(); MAX_THRUSTERS],
            gun_current_a: 0.0,
            thrust_rtn_n: Vector3::zeros(),
            mass_flow_kg_s: 0.0,
            net_emitter_current_a: 0.0,
        };
        for (j, ((t, i), slot)) in layout
            .as_slice()
            .iter()
            .zip(currents)
            .zip(out.currents.iter_mut())
            .enumerate()
        {
            let scale = self.emitter_scale(j);
            let positive_a = i.positive_a * factor(scale, &mut self.rng);
            let negative_a = i.negative_a * factor(scale, &mut self.rng);
            let c_pos = t.thrust_coefficient_n_per_a(Polarity::Positive, chaser_v)?;
            let c_neg = t.thrust_coefficient_n_per_a(Polarity::Negative, chaser_v)?;
            // As the allocator counts them (`allocation::problem`): eq 29 per polarity,
            // the flow and the net current of both currents.
            let along = turned.get(j).copied().unwrap_or_else(Vector3::zeros);
            out.thrust_rtn_n += along * (positive_a * c_pos + negative_a * c_neg);
            out.mass_flow_kg_s += (positive_a + negative_a) / t.q_over_m_c_per_kg();
            out.net_emitter_current_a += positive_a - negative_a;
            *slot = ThrusterCurrents {
                positive_a,
                negative_a,
            };
        }
        out.gun_current_a = gun_a * factor(self.gun_scale, &mut self.rng);
        Ok(out)
    }
}
