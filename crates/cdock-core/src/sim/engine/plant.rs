//! The truth plant: both craft as they really move, under the chaser's held command.
//!
//! The integrated state `y` ([`State`], 13 elements) is the target's MEE (`p` in m, `f`,
//! `g`, `h`, `k`, `L` in rad), the chaser's MEE (the same), and the control delta-v, m/s.
//! Both craft follow the Gauss equations with their perturbations (docs/model.md section 2);
//! the chaser's command is held over the control period (zero-order hold): an
//! acceleration (m/s^2, chaser RTN) or the allocated potentials (V) and thrust (N, chaser
//! RTN), whose Coulomb force follows the true geometry (ECI separation, m) through the
//! truth Coulomb model. The relative state is the chaser's, target LVLH (m, m/s). What
//! the loop knows of this state (navigation, sensed potentials) is kept apart
//! (`super::actuate`).

use nalgebra::{Matrix3, SVector, Vector3, Vector6};

use crate::coulomb::{CoulombError, CoulombInteraction};
use crate::integrate::Dopri5;
use crate::math::wrap_pi;
use crate::orbit::frames::{
    RelativeState, eci_to_rtn, relative_lvlh, relative_lvlh_with_axes, rtn_axes,
};
use crate::orbit::gauss::mee_rate_with;
use crate::orbit::{CartesianState, Mee, OrbitError};
use crate::perturbation::{PerturbationError, PerturbationSet};
use crate::sim::{STATE_DIM, SimConfig, SimError, SimulateError as Error, Staging};

/// The integrated state: target MEE (6), chaser MEE (6), control delta-v (1, m/s).
pub(super) type State = SVector<f64, STATE_DIM>;

/// The RTN axes of a craft, or why its state has none ([`rtn_axes`]).
pub(super) type RtnAxes = Result<Matrix3<f64>, OrbitError>;

/// The command held over one control period (zero-order hold).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HeldCommand {
    /// An acceleration, m/s^2, chaser RTN (ideal actuation).
    Acceleration(Vector3<f64>),
    /// Allocated potentials and thrust: the Coulomb force follows the geometry through the
    /// truth model, the mass falls with the propellant flow.
    Forces {
        /// Thrust, N, chaser RTN (body = RTN).
        thrust_rtn_n: Vector3<f64>,
        /// Target potential, V.
        target_potential_v: f64,
        /// Chaser potential, V.
        chaser_potential_v: f64,
        /// Truth Coulomb model.
        coulomb: CoulombInteraction,
        /// Chaser mass at `t_start_s`, kg.
        mass_kg: f64,
        /// Propellant flow, kg/s.
        mass_flow_kg_s: f64,
        /// Start of the hold, s.
        t_start_s: f64,
        /// Target mass, kg, when the target feels the Coulomb reaction `-F` (a free
        /// target); `None` when it cancels it.
        target_reaction_mass_kg: Option<f64>,
    },
}

/// The truth dynamics of both craft with the chaser's command held (zero-order hold):
/// the Gauss equations for target and chaser with their perturbations, plus the control
/// delta-v. State: target MEE, chaser MEE, delta-v (m/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dynamics {
    /// Gravitational parameter, m^3/s^2.
    pub mu: f64,
    /// Perturbations of the target.
    pub target: PerturbationSet,
    /// Perturbations of the chaser.
    pub chaser: PerturbationSet,
    /// Held command.
    pub command: HeldCommand,
}

impl Dynamics {
    /// The truth dynamics of `config` with nothing commanded yet: its perturbations,
    /// checked, with the chaser's at the mass `mass_kg` (kg).
    pub(super) fn truth(config: &SimConfig, mass_kg: f64) -> Result<Self, Error> {
        let mut dynamics = Self {
            mu: config.mu_m3_s2,
            target: config.target_perturbations,
            chaser: config.chaser_perturbations,
            command: HeldCommand::Acceleration(Vector3::zeros()),
        };
        dynamics.target.validate()?;
        dynamics.chaser.validate()?;
        dynamics.chaser.set_mass_kg(mass_kg)?;
        Ok(dynamics)
    }

    /// Non-gravitational control acceleration of the chaser, m/s^2, chaser RTN, and the
    /// Coulomb force on it, N, chaser RTN (zero for ideal actuation).
    ///
    /// # Errors
    /// The Coulomb model's error (intersecting spheres) or an exhausted mass.
    pub fn control_acceleration(
        &self,
        t_s: f64,
        target: &CartesianState,
        chaser: &CartesianState,
    ) -> Result<(Vector3<f64>, Vector3<f64>), Error> {
        let held = self.held_forces(t_s, target, chaser, &rtn_axes(target), &rtn_axes(chaser))?;
        Ok((held.control_rtn_mps2, held.coulomb_rtn_n))
    }

    /// [`Dynamics::control_acceleration`] and the Coulomb reaction acceleration of a
    /// free target, m/s^2, target RTN (`None` for ideal actuation or a target that
    /// cancels the reaction): `-F / m_t`. `target_axes` and `chaser_axes` are
    /// `rtn_axes(target)` and `rtn_axes(chaser)` (computed once by the caller, who needs
    /// them too); their errors are raised where the axes are used, as before.
    #[inline]
    fn held_forces(
        &self,
        t_s: f64,
        target: &CartesianState,
        chaser: &CartesianState,
        target_axes: &RtnAxes,
        chaser_axes: &RtnAxes,
    ) -> Result<HeldForces, Error> {
        match self.command {
            HeldCommand::Acceleration(u) => Ok(HeldForces {
                control_rtn_mps2: u,
                coulomb_rtn_n: Vector3::zeros(),
                target_reaction_rtn_mps2: None,
            }),
            HeldCommand::Forces {
                thrust_rtn_n,
                target_potential_v,
                chaser_potential_v,
                coulomb,
                mass_kg,
                mass_flow_kg_s,
                t_start_s,
                target_reaction_mass_kg,
            } => {
                // The force depends on the separation only (target at the origin).
                let (separation, distance) = outside_contact_with_norm(
                    chaser.r_m - target.r_m,
                    coulomb.spheres().contact_distance_m(),
                );
                let f_eci = coulomb.force_on_chaser_eci_n(
                    &separation,
                    distance,
                    target_potential_v,
                    chaser_potential_v,
                )?;
                // As `CoulombForce::on_chaser_rtn_n(chaser)`, with the axes computed once.
                let axes_c = chaser_axes.as_ref().map_err(|e| CoulombError::from(*e))?;
                let f_rtn = eci_to_rtn(axes_c, &f_eci);
                let m = mass_kg - mass_flow_kg_s * (t_s - t_start_s);
                if !(m > 0.0) {
                    return Err(SimError::MassExhausted { t_s, mass_kg: m }.into());
                }
                let reaction = match target_reaction_mass_kg {
                    Some(m_t) => {
                        let axes_t = target_axes.as_ref().map_err(|e| *e)?;
                        // `CoulombForce::on_target_eci_n`: `-F`.
                        Some(eci_to_rtn(axes_t, &-f_eci) / m_t)
                    }
                    None => None,
                };
                Ok(HeldForces {
                    control_rtn_mps2: (f_rtn + thrust_rtn_n) / m,
                    coulomb_rtn_n: f_rtn,
                    target_reaction_rtn_mps2: reaction,
                })
            }
        }
    }

    /// Rate of the 13-element state at `t_s` (s).
    ///
    /// # Errors
    /// An invalid orbit in `y`, a perturbation model's error, or as
    /// [`Dynamics::control_acceleration`].
    pub fn rate(&self, t_s: f64, y: &State) -> Result<State, Error> {
        self.rate_seen(t_s, y, |_, _, _, _| {})
    }

    /// [`Dynamics::rate`], handing `seen` the state `y`, the craft's ECI states and the
    /// target's RTN axes it computed on the way (once it has succeeded), so that the
    /// relative state at the same `y` needs no second conversion ([`relative_seen`]).
    #[inline(always)]
    pub(super) fn rate_seen(
        &self,
        t_s: f64,
        y: &State,
        seen: impl FnOnce(&State, &CartesianState, &CartesianState, &RtnAxes),
    ) -> Result<State, Error> {
        let (target, chaser) = split(y)?;
        // sin L and cos L of each craft, once for the conversion and the Gauss equations.
        let (aux_t, aux_c) = (target.aux(), chaser.aux());
        let ts = target.cartesian_with_aux(&aux_t, self.mu)?;
        let cs = chaser.cartesian_with_aux(&aux_c, self.mu)?;
        // The RTN axes of each craft, once for the Coulomb force and the perturbations.
        let (axes_t, axes_c) = (rtn_axes(&ts), rtn_axes(&cs));
        let held = self.held_forces(t_s, &ts, &cs, &axes_t, &axes_c)?;
        let u = held.control_rtn_mps2;
        // As `acceleration_rtn(t_s, state)`, with the axes computed once.
        fn frame(a: &RtnAxes) -> Result<&Matrix3<f64>, PerturbationError> {
            a.as_ref().map_err(|e| PerturbationError::from(*e))
        }
        let mut a_t = self
            .target
            .acceleration_rtn_with_axes(t_s, &ts, frame(&axes_t)?)?;
        if let Some(r) = held.target_reaction_rtn_mps2 {
            a_t += r;
        }
        let a_c = self
            .chaser
            .acceleration_rtn_with_axes(t_s, &cs, frame(&axes_c)?)?
            + u;
        let dt = mee_rate_with(&target, &aux_t, self.mu, &a_t)?;
        let dc = mee_rate_with(&chaser, &aux_c, self.mu, &a_c)?;
        let mut out = State::zeros();
        out.fixed_rows_mut::<6>(0).copy_from(&dt);
        out.fixed_rows_mut::<6>(6).copy_from(&dc);
        out.fixed_rows_mut::<1>(12).fill(u.norm());
        seen(y, &ts, &cs, &axes_t);
        Ok(out)
    }
}

/// What the held command does at one instant ([`Dynamics::held_forces`]).
struct HeldForces {
    /// Control acceleration of the chaser, m/s^2, chaser RTN.
    control_rtn_mps2: Vector3<f64>,
    /// Coulomb force on the chaser, N, chaser RTN (zero for ideal actuation).
    coulomb_rtn_n: Vector3<f64>,
    /// `-F / m_t` on a free target, m/s^2, target RTN.
    target_reaction_rtn_mps2: Option<Vector3<f64>>,
}

/// The plant as the run carries it: the truth dynamics with the held command, the
/// stepper's current state and the relative state there.
#[derive(Debug, Clone, Copy)]
pub(super) struct Plant {
    /// The truth dynamics and the held command.
    pub dynamics: Dynamics,
    /// The stepper's current state.
    pub y: State,
    /// The relative state at the stepper's current point, target LVLH, kept from the
    /// step that ended there (the dense output's end state is the stepper's new state,
    /// to the bit).
    pub rel_y: RelativeState,
}

impl Plant {
    /// Both craft at the initial states of `config` under `dynamics`, with the check that
    /// the spheres (in contact at the centre distance `contact_m`, m) do not intersect.
    pub(super) fn start(
        dynamics: Dynamics,
        config: &SimConfig,
        contact_m: f64,
    ) -> Result<Self, Error> {
        let mut y = State::zeros();
        y.fixed_rows_mut::<6>(0)
            .copy_from(&config.target.to_vector());
        y.fixed_rows_mut::<6>(6)
            .copy_from(&config.chaser.to_vector());
        let rel0 = relative(&y, dynamics.mu)?;
        if rel0.position_m.norm() <= contact_m {
            return Err(SimError::BadSetting {
                name: "initial centre distance",
                value: rel0.position_m.norm(),
                unit: "m",
                range: "> R_t + R_c (spheres may not intersect)",
            }
            .into());
        }
        Ok(Self {
            dynamics,
            y,
            rel_y: rel0,
        })
    }

    /// The chaser's new mass `mass_kg` (kg) from `t_s` (s) on, after a stage separation:
    /// in its perturbations and in a held allocation (whose propellant flow restarts
    /// there).
    pub(super) fn set_chaser_mass(&mut self, mass_kg: f64, t_s: f64) -> Result<(), Error> {
        self.dynamics.chaser.set_mass_kg(mass_kg)?;
        if let HeldCommand::Forces {
            mass_kg: held_mass,
            t_start_s,
            ..
        } = &mut self.dynamics.command
        {
            *held_mass = mass_kg;
            *t_start_s = t_s;
        }
        Ok(())
    }

    /// The separation impulse of stage separation `n` at the stepper's current time
    /// (docs/model.md section 5), `used` kg of propellant spent by then: the chaser's velocity
    /// kicked, the stepper restarted from the kicked state. Returns the kick, m/s, chaser
    /// RTN.
    pub(super) fn separation_kick(
        &mut self,
        stepper: &mut Dopri5<STATE_DIM>,
        staging: &Staging,
        n: u32,
        used: f64,
    ) -> Result<Vector3<f64>, Error> {
        let mu = self.dynamics.mu;
        let t_sep = stepper.t_s();
        let (target, chaser) = split(&self.y)?;
        let ts = target.to_cartesian(mu)?;
        let cs = chaser.to_cartesian(mu)?;
        let axes = rtn_axes(&cs)?;
        let toward_target_rtn = axes.tr_mul(&(ts.r_m - cs.r_m));
        let dv_rtn = staging.schedule.separation_dv_vector_mps(
            n,
            staging.v_sep_mps,
            used,
            &staging.direction,
            &toward_target_rtn,
        )?;
        let kicked = CartesianState::try_new(cs.r_m, cs.v_mps + axes * dv_rtn)?;
        let new = Mee::from_cartesian(&kicked, mu)?;
        // Keep L continuous (from_cartesian returns it in (-pi, pi]).
        let l = chaser.l_rad() + wrap_pi(new.l_rad() - chaser.l_rad());
        let new = new.with_true_longitude(l)?;
        self.y.fixed_rows_mut::<6>(6).copy_from(&new.to_vector());
        let dynamics = &self.dynamics;
        let mut f = |t: f64, y: &State| dynamics.rate(t, y);
        stepper.reset(&mut f, t_sep, &self.y)?;
        self.rel_y = relative(&self.y, mu)?;
        Ok(dv_rtn)
    }
}

/// The craft states of one evaluation of [`Dynamics::rate`] at `y`.
#[derive(Clone, Copy)]
pub(super) struct Seen {
    /// The state evaluated.
    pub y: State,
    /// Target ECI state, `target.to_cartesian(mu)`.
    pub target: CartesianState,
    /// Chaser ECI state.
    pub chaser: CartesianState,
    /// `rtn_axes(target)`.
    pub target_axes: RtnAxes,
}

/// [`relative`] at `y`, from the states of the evaluation `seen` when it was at `y` to the
/// bit (the same conversions, so the same relative state).
pub(super) fn relative_seen(
    y: &State,
    seen: Option<&Seen>,
    mu: f64,
) -> Result<RelativeState, Error> {
    match seen {
        Some(s)
            if s.y
                .iter()
                .zip(y.iter())
                .all(|(a, b)| a.to_bits() == b.to_bits()) =>
        {
            let axes = s.target_axes.as_ref().map_err(|e| *e)?;
            Ok(relative_lvlh_with_axes(&s.target, axes, &s.chaser))
        }
        _ => relative(y, mu),
    }
}

/// Target and chaser MEE from the integrated state.
#[inline(always)]
pub(super) fn split(y: &State) -> Result<(Mee, Mee), Error> {
    let t: Vector6<f64> = y.fixed_rows::<6>(0).into_owned();
    let c: Vector6<f64> = y.fixed_rows::<6>(6).into_owned();
    Ok((Mee::try_from_vector(&t)?, Mee::try_from_vector(&c)?))
}

/// Chaser state relative to the target, target LVLH (m, m/s), from the state `y` with
/// the gravitational parameter `mu` (m^3/s^2).
pub(super) fn relative(y: &State, mu: f64) -> Result<RelativeState, Error> {
    let (t, c) = split(y)?;
    Ok(relative_lvlh(&t.to_cartesian(mu)?, &c.to_cartesian(mu)?)?)
}

/// A centre separation (m, any frame) as the force models and the allocator take it:
/// `separation` itself, or, where the spheres would overlap (`|separation| < R_t + R_c =
/// contact_m`), the separation at contact along the same line. The contact event ends a
/// run at the crossing (located on the dense output, on the LVLH distance), so only two
/// states can be there: a trial stage of the step that crosses contact, and a state within
/// round-off of contact (the ECI difference of two GEO positions carries ~1e-8 m of
/// round-off). This continuous extension lets both go on instead of failing; it never
/// moves an accepted state by more than that round-off.
pub(super) fn outside_contact(separation: Vector3<f64>, contact_m: f64) -> Vector3<f64> {
    outside_contact_with_norm(separation, contact_m).0
}

/// [`outside_contact`] and the norm of the separation it returns, m (computed on the way).
#[inline]
fn outside_contact_with_norm(separation: Vector3<f64>, contact_m: f64) -> (Vector3<f64>, f64) {
    let d = separation.norm();
    if !(d < contact_m && d > 0.0) {
        return (separation, d);
    }
    let mut at_contact = separation * (contact_m / d);
    // The scaled norm may round below contact_m; a few ulps out settles it.
    let mut norm = at_contact.norm();
    while norm < contact_m {
        at_contact *= 1.0 + f64::EPSILON;
        norm = at_contact.norm();
    }
    (at_contact, norm)
}
