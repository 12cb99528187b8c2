//! `[staging]`: the stage separations of eq 30 (docs/model.md section 5): the schedule of
//! masses (kg) and times (s) from the initial mass `m_0`, the separation speed (m/s) and
//! its direction (away from the target, or fixed in chaser RTN).

use nalgebra::Vector3;

use super::builder::Builder;
use crate::scenario::ScenarioError;
use crate::scenario::spec::{DEFAULT_STAGE_INTERVAL_S, DirectionKind, StagingSpec};
use crate::sim::Staging;
use crate::staging::{SeparationDirection, StageSchedule, interval_from_mission_duration};

impl Builder<'_, StagingSpec> {
    /// The separations of a chaser of initial mass `m0` (kg); `None` without any.
    pub(super) fn staging(&self, m0: f64) -> Result<Option<Staging>, ScenarioError> {
        let s = self.spec;
        if s.separations == 0 {
            return Ok(None);
        }
        let interval = match (s.interval_s, s.mission_duration_s) {
            (Some(_), Some(_)) => {
                return Err(self.conflict(
                    "mission_duration_s",
                    "give either staging.interval_s or staging.mission_duration_s, not both",
                ));
            }
            (Some(t), None) => t,
            (None, Some(d)) => interval_from_mission_duration(d, s.separations)
                .map_err(|e| self.out_of_range("mission_duration_s", crate::Error::from(e)))?,
            (None, None) => DEFAULT_STAGE_INTERVAL_S,
        };
        // Each key was checked against its range (masses, interval and budget positive and
        // finite); what is left crosses keys: the mass after the drops, then the budget.
        let mut schedule = StageSchedule::try_new(m0, s.stage_mass_kg, interval, s.separations)
            .map_err(|e| self.out_of_range("stage_mass_kg", e))?;
        if let Some(budget) = s.propellant_budget_kg {
            schedule = schedule
                .with_propellant_budget(budget)
                .map_err(|e| self.out_of_range("propellant_budget_kg", e))?;
        }
        let direction = match s.direction {
            DirectionKind::AwayFromTarget => SeparationDirection::AwayFromTarget,
            DirectionKind::Fixed => {
                let d = s.direction_rtn.ok_or_else(|| {
                    self.missing(
                        "direction_rtn",
                        "required when staging.direction = \"fixed\"",
                    )
                })?;
                SeparationDirection::fixed(Vector3::from(d))
                    .map_err(|e| self.out_of_range("direction_rtn", crate::Error::from(e)))?
            }
        };
        Ok(Some(Staging {
            schedule,
            v_sep_mps: s.v_sep_mps,
            direction,
        }))
    }
}
