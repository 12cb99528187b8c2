//! `[environment.plasma]` with `[target.gun]`: the plasma whose currents (A) set each
//! craft's floating potential (V) on its sphere (radius in m), and the target's
//! charge-control guns that hold its commanded potential against them (docs/model.md
//! sections 13 and 14).

use super::builder::Builder;
use crate::charging::{ChargingError, HoldingGunSettings, PlasmaPair, RootSettings};
use crate::control::DockingGeometry;
use crate::scenario::ScenarioError;
use crate::scenario::spec::PlasmaSpec;

impl Builder<'_, PlasmaSpec> {
    /// A plasma error, named by the key behind it.
    fn error(&self, e: ChargingError) -> ScenarioError {
        match e {
            ChargingError::BadParameter { name, .. } => self.out_of_range(name, e),
            ChargingError::OverrideWithoutPreset { key } => self.conflict(key, &e.to_string()),
            other => self.whole(other),
        }
    }

    /// The keys across each other (each was checked against its range), then both
    /// craft's surfaces with the sphere radii of `geometry`, and the target's guns
    /// (`target_gun`, `[target.gun]`) that hold its commanded potential; `None` for
    /// `preset = "none"`.
    pub(super) fn plasma(
        &self,
        geometry: &DockingGeometry,
        target_gun: &HoldingGunSettings,
    ) -> Result<Option<PlasmaPair>, ScenarioError> {
        let p = self.spec;
        let Some(environment) = p.resolve().map_err(|e| self.error(e))? else {
            return Ok(None);
        };
        let pair = PlasmaPair::try_new(
            environment,
            p.chaser,
            p.target,
            geometry.radius_chaser_m(),
            geometry.radius_target_m(),
            RootSettings::default(),
        )
        .map_err(|e| self.error(e))?;
        let target_guns = target_gun
            .guns()
            .map_err(|e| ScenarioError::out_of_range("target.gun", e))?;
        Ok(Some(pair.with_target_guns(target_guns)))
    }
}
