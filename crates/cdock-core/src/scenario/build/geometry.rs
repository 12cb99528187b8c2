//! `[geometry]`: the two spheres (radii in m), the docking point (at `R_t + R_c + margin`,
//! m, along the docking axis, target LVLH) and the reference's approach profile to it
//! (hold, or a minimum-jerk glide of a duration in s from a start point in m, target
//! LVLH).

use nalgebra::Vector3;

use super::builder::Builder;
use crate::control::{Approach, ControlError, DockingGeometry, Reference};
use crate::scenario::ScenarioError;
use crate::scenario::spec::{ApproachKind, GeometrySpec};

impl Builder<'_, GeometrySpec> {
    /// The reference, for a chaser starting at `offset` (m, target LVLH: the glide's
    /// default start).
    pub(super) fn reference(&self, offset: Vector3<f64>) -> Result<Reference, ScenarioError> {
        let g = self.spec;
        let axis = Vector3::from(g.docking_axis_lvlh);
        // Each key was checked against its range: what is left is a zero docking axis.
        let geometry =
            DockingGeometry::try_new(g.radius_target_m, g.radius_chaser_m, g.margin_m, axis)
                .map_err(|e| self.out_of_range("docking_axis_lvlh", ControlError::from(e)))?;
        let approach = match g.approach {
            ApproachKind::Hold => Approach::Hold,
            ApproachKind::Glide => Approach::Glide {
                start_lvlh_m: g.glide_start_lvlh_m.map_or(offset, Vector3::from),
                duration_s: g.glide_duration_s.ok_or_else(|| {
                    self.missing(
                        "glide_duration_s",
                        "required when geometry.approach = \"glide\"",
                    )
                })?,
            },
        };
        // Both glide keys were checked against their ranges (finite start, duration > 0).
        Reference::try_new(geometry, approach).map_err(|e| self.whole(ControlError::from(e)))
    }
}
