//! `[uncertainty]`: what the controller and the allocator do not know (navigation
//! errors in m and m/s, target LVLH; potential-sensing errors in V; current errors,
//! dimensionless scales, misalignments in rad) and the command delay (control steps).

use super::builder::Builder;
use crate::check::Num;
use crate::scenario::ScenarioError;
use crate::scenario::spec::{LimitKind, UncertaintySpec};
use crate::uncertainty::Uncertainty;

impl Builder<'_, UncertaintySpec> {
    /// The error models (every key was checked against its range): the delay must end
    /// within the run (`duration_s`, s, in control periods of `period_s`, s), and the
    /// sensing and current errors need potentials and currents (`limit` allocated).
    pub(super) fn uncertainty(
        &self,
        duration_s: f64,
        period_s: f64,
        limit: LimitKind,
    ) -> Result<Uncertainty, ScenarioError> {
        let u = Uncertainty::try_new(self.spec).map_err(|e| self.whole(e))?;
        let k = u.actuators.delay_steps;
        if f64::from(k) * period_s >= duration_s {
            return Err(self.refuse(
                "actuators.delay_steps",
                format!(
                    "a delay of {k} control steps of {} s is {} s, which is not shorter than the run ({} s): no command would ever act",
                    Num(period_s),
                    Num(f64::from(k) * period_s),
                    Num(duration_s)
                ),
            ));
        }
        if limit != LimitKind::Allocated {
            let s = &u.sensing;
            let a = &u.actuators;
            let needs_allocation = [
                ("sensing.target_scale", s.target_scale),
                ("sensing.target_bias_v", s.target_bias_v),
                ("sensing.target_noise_v", s.target_noise_v),
                ("sensing.chaser_scale", s.chaser_scale),
                ("sensing.chaser_bias_v", s.chaser_bias_v),
                ("sensing.chaser_noise_v", s.chaser_noise_v),
                ("actuators.emitter_scale", a.emitter_scale),
                ("actuators.gun_scale", a.gun_scale),
                ("actuators.current_noise", a.current_noise),
                ("actuators.misalignment_rad", a.misalignment_rad),
            ];
            if let Some((key, _)) = needs_allocation.iter().find(|(_, v)| *v != 0.0) {
                return Err(self.conflict(
                    key,
                    "potential-sensing and current errors need potentials and currents: set actuator.limit = \"allocated\" (navigation errors and the delay work with any actuator)",
                ));
            }
        }
        Ok(u)
    }
}
