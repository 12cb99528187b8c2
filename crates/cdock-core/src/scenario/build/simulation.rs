//! `[simulation]`: the run's settings: its length and control period (s), the docking
//! tolerances (m, m/s), the integrator's (tolerances of the 13-element state, step
//! bounds in s) and the decimation of the records; and the checks of the whole run's
//! settings ([`SimConfig::validate`], the number of records).

use super::builder::Builder;
use crate::integrate::AdaptiveSettings;
use crate::scenario::ScenarioError;
use crate::scenario::spec::{LYAPUNOV_DEFAULT_DURATION_S, SimulationSpec};
use crate::sim::{DockingTolerance, STATE_DIM, SimConfig};

impl Builder<'_, SimulationSpec> {
    /// The run's length, s: `duration_s`, else the controller's predefined time
    /// `guarantee_time_s` (s), else the Lyapunov law's default.
    pub(super) fn duration_s(&self, guarantee_time_s: Option<f64>) -> f64 {
        match (self.spec.duration_s, guarantee_time_s) {
            (Some(d), _) => d,
            (None, Some(t)) => t,
            (None, None) => LYAPUNOV_DEFAULT_DURATION_S,
        }
    }

    /// The docking and collision thresholds.
    pub(super) fn docking(&self) -> DockingTolerance {
        DockingTolerance {
            position_m: self.spec.position_tolerance_m,
            velocity_mps: self.spec.velocity_tolerance_mps,
        }
    }

    /// The integrator's settings.
    pub(super) fn integrator(&self) -> Result<AdaptiveSettings<STATE_DIM>, ScenarioError> {
        // Each key was checked against its range; what is left crosses keys: `h_min <= h_max`.
        self.spec
            .integrator
            .adaptive()
            .map_err(|e| self.out_of_range("integrator.h_max_s", e))
    }

    /// The run's settings together: each key was checked against its range and the rest
    /// is built consistently, so a failure here is the scenario as a whole.
    pub(super) fn validate(&self, config: &SimConfig) -> Result<(), ScenarioError> {
        config.validate().map_err(|e| self.whole(e))
    }

    /// The records (rows of timeseries.csv) that the run length, the period and the
    /// decimation make: at most [`crate::sim::MAX_RECORDS`].
    pub(super) fn check_records(&self, config: &SimConfig) -> Result<(), ScenarioError> {
        crate::sim::check_records(
            config.duration_s,
            config.control_period_s,
            config.record_every,
        )
        .map_err(|e| self.out_of_range("record_every", e))
    }
}
