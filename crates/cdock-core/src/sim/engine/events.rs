//! The events that end a run, and how it ends at one (docs/model.md section 11): docking (the
//! chaser within the docking tolerances, m and m/s, of the docking point, target LVLH)
//! and contact of the spheres (centre distance `R_t + R_c`, m); at either, an arcing
//! failure when the held potentials differ by more than the arcing limit (V), and at
//! contact a collision above the docking speed (m/s).

use nalgebra::Vector3;

use super::plant::{State, relative};
use super::quiet::QuietStep;
use super::step::Step;
use crate::orbit::frames::RelativeState;
use crate::sim::actuation::Actuation;
use crate::sim::record::Outcome;
use crate::sim::{DockingTolerance, SimConfig, SimulateError as Error};

/// The event functions of a run and what decides its outcome at one.
#[derive(Debug, Clone, Copy)]
pub(super) struct Events {
    /// Docking point, m, target LVLH.
    pub dock_point: Vector3<f64>,
    /// Docking and collision thresholds.
    pub tolerance: DockingTolerance,
    /// Centre distance at contact of the spheres, m.
    pub contact_m: f64,
    /// Largest `|V_t - V_c|` at docking or contact, V (infinite for ideal actuation).
    arcing_limit_v: f64,
    /// The test that lets a step skip the sampling of the event functions.
    pub quiet: QuietStep,
}

impl Events {
    /// The events of `config`'s truth geometry and tolerances.
    pub(super) fn new(config: &SimConfig) -> Self {
        let dock_point = config.geometry.docking_point_m();
        let contact_m = config.geometry.contact_distance_m();
        let arcing_limit_v = match &config.actuation {
            Actuation::Allocated(a) => a.arcing_limit_v,
            Actuation::Ideal => f64::INFINITY,
        };
        Self {
            dock_point,
            tolerance: config.docking,
            contact_m,
            arcing_limit_v,
            quiet: QuietStep::new(config, dock_point, contact_m),
        }
    }

    /// The event functions at `rel`, docking then contact (one conversion to the
    /// relative state serves both): docking (position and speed within the tolerances of
    /// the docking point, dimensionless) and contact (centre distance less `R_t + R_c`,
    /// m). An event is a falling crossing of zero.
    #[inline]
    pub(super) fn values(&self, rel: &RelativeState) -> [f64; 2] {
        let tol = &self.tolerance;
        let pos = (rel.position_m - self.dock_point).norm() / tol.position_m;
        let vel = rel.velocity_mps.norm() / tol.velocity_mps;
        [pos.max(vel) - 1.0, rel.position_m.norm() - self.contact_m]
    }

    /// Whether the held potentials of `step` (the actual ones in a plasma) differ by more
    /// than the arcing limit.
    pub(super) fn arcing(&self, step: &Step) -> bool {
        if let Some(k) = &step.knowledge {
            let [t, c] = k.actual_potentials_v;
            return (t - c).abs() > self.arcing_limit_v;
        }
        if let Some(p) = &step.plasma {
            return (p.settled.target_v - p.settled.chaser_v).abs() > self.arcing_limit_v;
        }
        step.actuator.is_some_and(|r| {
            (r.target_potential_v - r.chaser_potential_v).abs() > self.arcing_limit_v
        })
    }

    /// The outcome of a run that reaches an event at the state `y` (gravitational
    /// parameter `mu`, m^3/s^2) with `step` held: arcing, docked, or at contact a
    /// collision (faster than the docking speed) or a soft contact.
    pub(super) fn outcome(
        &self,
        step: &Step,
        is_contact: bool,
        y: &State,
        mu: f64,
    ) -> Result<Outcome, Error> {
        Ok(if self.arcing(step) {
            Outcome::Arcing
        } else if !is_contact {
            Outcome::Docked
        } else if relative(y, mu)?.velocity_mps.norm() > self.tolerance.velocity_mps {
            Outcome::Collision
        } else {
            Outcome::SoftContact
        })
    }
}
