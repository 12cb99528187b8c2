//! The pre-flight checks of a built scenario: what decides a failure later in the run,
//! in closed form. An approach that must open the chaser's orbit (speeds in m/s against
//! the escape speed at the target's radius, m), and a plasma in which a craft cannot
//! float whatever the allocation commands (currents in A, potential limits in V).

use nalgebra::Vector3;

use super::Built;
use super::builder::Builder;
use crate::charging::ChargingError;
use crate::check::Num;
use crate::scenario::spec::Scenario;
use crate::scenario::{ErrorKind, ScenarioError};
use crate::sim::Actuation;

impl Scenario {
    /// The PTSMC's approach must not open the chaser's orbit: it brings the chaser the
    /// distance `d` to the docking point (less the docking tolerance) within `T1 + T2`
    /// when it does not saturate (the pre-flight authority check), so at some instant the
    /// relative speed is at least `d / (T1 + T2)`; the chaser's ECI speed is then at
    /// least that less the target's speed `v_t` and the frame's rotation `|omega| |rho|`,
    /// and if that is above the escape speed `sqrt(2 mu / (r_t - |rho|))` the orbit opens
    /// (the run fails with `e >= 1`).
    pub(super) fn escape_check(
        &self,
        built: &Built,
        target: &crate::orbit::CartesianState,
    ) -> Result<(), ScenarioError> {
        let (Some(t_h), Some(check)) = (built.guarantee_time_s(), built.authority) else {
            return Ok(());
        };
        if check.exceeded {
            return Ok(());
        }
        let c = &built.config;
        let mu = c.mu_m3_s2;
        let offset = Vector3::from(self.chaser.offset_lvlh_m);
        let rho = offset.norm();
        let d = (offset - c.geometry.docking_point_m()).norm() - c.docking.position_m;
        let r_t = target.r_m.norm();
        let v_t = target.v_mps.norm();
        let omega = target.r_m.cross(&target.v_mps).norm() / (r_t * r_t);
        let need = d / t_h;
        let v_esc = crate::math::sqrt(2.0 * mu / (r_t - rho));
        if need > v_t + omega * rho + v_esc {
            let f = |x: f64| Num(x).to_string();
            let key = match (&self.orbit.mee, &self.orbit.classical) {
                _ if self.orbit.mu_m3_s2 != crate::constants::MU_EARTH_M3_S2 => "orbit.mu_m3_s2",
                (Some(_), _) => "orbit.mee.p_m",
                (None, Some(_)) => "orbit.classical.a_m",
                (None, None) => "orbit.mu_m3_s2",
            };
            return Err(ScenarioError::new(
                ErrorKind::OutOfRange,
                key,
                format!(
                    "the approach would open the chaser's orbit: it must cover {} m to the docking point within T1 + T2 = {} s, at {} m/s on average, while the target moves at {} m/s and the escape speed is {} m/s (mu = {} m^3/s^2 at r = {} m): the chaser's orbit would turn hyperbolic (e >= 1) during the run",
                    f(d),
                    f(t_h),
                    f(need),
                    f(v_t),
                    f(v_esc),
                    f(mu),
                    f(r_t)
                ),
            ));
        }
        Ok(())
    }

    /// The plasma's conditions for any floating potential
    /// ([`crate::charging::PlasmaPair::preflight`]), with both craft where they start and
    /// what the allocation may command; a refusal names the plasma key behind it.
    pub(super) fn plasma_check(
        &self,
        built: &Built,
        target: &crate::orbit::CartesianState,
    ) -> Result<(), ScenarioError> {
        let Actuation::Allocated(a) = &built.config.actuation else {
            return Ok(());
        };
        let Some(pair) = &a.plasma else {
            return Ok(());
        };
        let chaser = Builder::new(&self.orbit, "orbit").state(&built.config.chaser)?;
        let place = |s: &crate::orbit::CartesianState| crate::charging::CraftPlace {
            r_eci_m: s.r_m,
            speed_m_s: s.v_mps.norm(),
        };
        // The charge balance's residual is a sum of roundings of the emitters' currents:
        // half an ulp of the largest one they may carry is its typical size (along the
        // hybrid docking in the GEO plasmas the residual's median is 1.4e-20 to 2.7e-20
        // A, half an ulp of 0.5 mA is 5.6e-20 A; its largest, 1.4e-18 A).
        let largest_a = a
            .config
            .thrusters
            .as_slice()
            .iter()
            .map(|t| t.current_max_a())
            .fold(0.0_f64, f64::max);
        let commands = crate::charging::PlasmaCommands {
            chaser_limit_v: a.config.chaser_voltage_limit_v(),
            target_limit_v: a.config.target_voltage_max_v,
            environment_current_a: a.environment_current_a,
            charge_rounding_a: 0.5 * f64::EPSILON * largest_a,
        };
        pair.preflight(&place(&chaser), &place(target), &commands)
            .map_err(|e| {
                let (craft, component) = match &e {
                    ChargingError::NonFiniteCurrent {
                        craft, component, ..
                    } => (Some(*craft), Some(*component)),
                    ChargingError::CannotFloat(c) => (Some(c.craft), None),
                    _ => (None, None),
                };
                let blame = self.plasma_blame(built, craft, component, Some(&e));
                let mut err = ScenarioError::out_of_range(blame.key, e);
                err.message = match blame.note {
                    Some(note) => {
                        format!("no run can go on in this plasma: {} ({note})", err.message)
                    }
                    None => format!("no run can go on in this plasma: {}", err.message),
                };
                err
            })
    }
}
