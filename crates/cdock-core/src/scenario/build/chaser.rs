//! `[chaser]`: the chaser's initial state, from its offset (m) and velocity (m/s)
//! relative to the target in the target's LVLH frame (radial, transverse, normal), as
//! MEE (`p` in m, `L` in rad); its mass (kg) is read by the other tables' builders.

use nalgebra::Vector3;

use super::builder::Builder;
use crate::check::Num;
use crate::control::DockingGeometry;
use crate::orbit::frames::{RelativeState, chaser_from_lvlh};
use crate::orbit::{CartesianState, Mee, OrbitError};
use crate::scenario::ScenarioError;
use crate::scenario::spec::{ChaserSpec, OrbitSpec};
use crate::sim::SimError;

impl Builder<'_, ChaserSpec> {
    /// The offset from the target, m, target LVLH.
    pub(super) fn offset(&self) -> Vector3<f64> {
        Vector3::from(self.spec.offset_lvlh_m)
    }

    /// The chaser's initial MEE beside the target at `target` (ECI), under `mu`
    /// (m^3/s^2), whose orbit is `orbit`'s.
    pub(super) fn initial_mee(
        &self,
        target: &CartesianState,
        mu: f64,
        orbit: &OrbitSpec,
    ) -> Result<Mee, ScenarioError> {
        // Finite: checked with every key.
        let rel = RelativeState {
            position_m: self.offset(),
            velocity_mps: Vector3::from(self.spec.velocity_lvlh_mps),
        };
        chaser_from_lvlh(target, &rel)
            .and_then(|s| Mee::from_cartesian(&s, mu))
            .map_err(|e| self.state_error(e, target.r_m.norm(), orbit))
    }

    /// The chaser's initial orbit is not closed: an orbit too small for the offset (the
    /// orbit's key is blamed), else the initial velocity or offset.
    fn state_error(&self, e: OrbitError, target_radius_m: f64, orbit: &OrbitSpec) -> ScenarioError {
        let offset_m = self.offset().norm();
        if 2.0 * offset_m < target_radius_m {
            let key = if self.spec.velocity_lvlh_mps == [0.0; 3] {
                "offset_lvlh_m"
            } else {
                "velocity_lvlh_mps"
            };
            return self.out_of_range(key, e);
        }
        let key = if orbit.mee.is_some() {
            "orbit.mee.p_m"
        } else {
            "orbit.classical.a_m"
        };
        let mut err = ScenarioError::out_of_range(key, e);
        err.message = format!(
            "the target's orbit radius at the start, {} m, is not large against the chaser's offset, |chaser.offset_lvlh_m| = {} m, so the chaser's orbit is not closed ({})",
            Num(target_radius_m),
            Num(offset_m),
            err.message
        );
        err
    }

    /// The spheres of `geometry` must not intersect at the start.
    pub(super) fn outside_contact(&self, geometry: &DockingGeometry) -> Result<(), ScenarioError> {
        let offset = self.offset();
        if offset.norm() <= geometry.contact_distance_m() {
            return Err(self.out_of_range(
                "offset_lvlh_m",
                SimError::BadSetting {
                    name: "initial centre distance",
                    value: offset.norm(),
                    unit: "m",
                    range: "> R_t + R_c (spheres may not intersect)",
                },
            ));
        }
        Ok(())
    }
}
