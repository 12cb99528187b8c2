//! `[actuator]` and `[actuator.thrusters]`: the chaser's actuator authority (a per-axis
//! force limit in N, chaser RTN, given or derived from one emitter at its largest
//! current) and the electrospray layout the allocator drives (thrust directions in the
//! chaser body frame = chaser RTN, currents in A, extraction voltage in V, specific
//! charge in C/kg).

use nalgebra::Vector3;

use super::builder::Builder;
use crate::allocation::ThrusterLayout;
use crate::control::ActuatorLimit;
use crate::scenario::ScenarioError;
use crate::scenario::spec::{ActuatorSpec, LimitKind, ThrustersSpec};
use crate::thruster::{Electrospray, Polarity, ThrusterError};

impl Builder<'_, ActuatorSpec> {
    /// `[actuator.thrusters]`.
    pub(super) fn thrusters(&self) -> Builder<'_, ThrustersSpec> {
        Builder::new(&self.spec.thrusters, "actuator.thrusters")
    }

    /// The per-axis limit of `limit = "force"` or `"thrusters"` (`None`: no limit, or
    /// allocated actuation, whose authority is the allocation's).
    pub(super) fn limit(&self) -> Result<Option<ActuatorLimit>, ScenarioError> {
        match self.spec.limit {
            LimitKind::None | LimitKind::Allocated => Ok(None),
            LimitKind::Force => {
                let f = self.spec.force_max_n.ok_or_else(|| {
                    self.missing("force_max_n", "required when actuator.limit = \"force\"")
                })?;
                ActuatorLimit::try_new(Vector3::from(f))
                    .map(Some)
                    .map_err(|e| self.out_of_range("force_max_n", crate::Error::from(e)))
            }
            LimitKind::Thrusters => self.thrusters().per_axis_limit().map(Some),
        }
    }
}

impl Builder<'_, ThrustersSpec> {
    /// A thruster error: each key was checked against its range, so what is left is a
    /// direction of the layout that is not a unit vector.
    fn error(&self, e: ThrusterError) -> ScenarioError {
        match &e {
            ThrusterError::DirectionNotUnit { .. } => self.out_of_range("directions_body", e),
            _ => self.whole(e),
        }
    }

    /// The per-axis limit of the six-axis layout: one emitter at `I_max` in its boosted
    /// polarity (the craft's potential speeds its ions up) at `chaser_voltage_v`.
    fn per_axis_limit(&self) -> Result<ActuatorLimit, ScenarioError> {
        let t = self.spec;
        let [thruster, ..] = Electrospray::six_axis(t.current_max_a, t.v_th_v, t.q_over_m_c_per_kg)
            .map_err(|e| self.error(e))?;
        let mut thrust_n = 0.0_f64;
        for polarity in [Polarity::Positive, Polarity::Negative] {
            let out = thruster
                .output(polarity, t.current_max_a, t.chaser_voltage_v)
                .map_err(|e| self.error(e))?;
            thrust_n = thrust_n.max(out.thrust_n);
        }
        ActuatorLimit::try_new(Vector3::repeat(thrust_n))
            .map_err(|e| self.whole(crate::Error::from(e)))
    }

    /// The layout of allocated runs: the emitters along `directions_body` (six-axis
    /// without it), each with its `currents_max_a` (or `current_max_a`).
    pub(super) fn layout(&self) -> Result<ThrusterLayout, ScenarioError> {
        let t = self.spec;
        let directions: Vec<Vector3<f64>> = match &t.directions_body {
            Some(d) => d.iter().map(|v| Vector3::from(*v)).collect(),
            None => Electrospray::six_axis(t.current_max_a, t.v_th_v, t.q_over_m_c_per_kg)
                .map_err(|e| self.error(e))?
                .iter()
                .map(Electrospray::direction_body)
                .collect(),
        };
        let currents = match &t.currents_max_a {
            None => vec![t.current_max_a; directions.len()],
            Some(c) if c.len() == directions.len() => c.clone(),
            Some(c) => {
                return Err(self.conflict(
                    "currents_max_a",
                    &format!(
                        "{} currents for {} emitters: give one per entry of directions_body (six-axis layout without it)",
                        c.len(),
                        directions.len()
                    ),
                ));
            }
        };
        let thrusters = directions
            .iter()
            .zip(&currents)
            .map(|(d, i_max)| Electrospray::try_new(*d, *i_max, t.v_th_v, t.q_over_m_c_per_kg))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| self.error(e))?;
        ThrusterLayout::try_new(&thrusters).map_err(|e| self.out_of_range("directions_body", e))
    }
}
