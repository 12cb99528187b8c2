//! `[allocation]` (with `actuator.limit = "allocated"`): the allocation of the demanded
//! force (N, chaser RTN) to the chaser and target potentials (V), the gun current and
//! the emitters' currents (A) over the thruster layout (docs/model.md section 10), the Coulomb
//! models it plans with and the truth feels (Debye lengths in m), and the potential rules
//! before contact (distances in m, potential differences in V, docs/model.md section 11).

use super::builder::Builder;
use crate::allocation::{AllocationError, AllocatorConfig, ThrusterLayout};
use crate::charging::{PlasmaPair, PlasmaPlan};
use crate::control::DockingGeometry;
use crate::coulomb::{CoulombInteraction, CoulombModel, SpherePair};
use crate::scenario::ScenarioError;
use crate::scenario::spec::{
    AllocationSpec, AllocatorChoice, CoulombChoice, TargetReaction, TargetSpec,
};
use crate::sim::{Allocated, AllocatorKind};

impl Builder<'_, AllocationSpec> {
    /// The allocated actuation over `layout` between the spheres of `geometry`, in the
    /// plasma `plasma` gives (built when its turn comes, so that its errors come in the
    /// order of the keys' use), with the Coulomb reaction on the `target` if it is free.
    pub(super) fn allocated(
        &self,
        layout: ThrusterLayout,
        geometry: &DockingGeometry,
        plasma: impl FnOnce() -> Result<Option<PlasmaPair>, ScenarioError>,
        target: &TargetSpec,
    ) -> Result<Allocated, ScenarioError> {
        let a = self.spec;
        let spheres =
            SpherePair::try_new(geometry.radius_target_m(), geometry.radius_chaser_m())
                .map_err(|e| ScenarioError::out_of_range("geometry", crate::Error::from(e)))?;
        let model = |choice: CoulombChoice, debye_length_m: f64, key: &str| {
            let m = match choice {
                CoulombChoice::Point => CoulombModel::PointCharge,
                CoulombChoice::Debye => CoulombModel::DebyeShielded { debye_length_m },
                CoulombChoice::TwoSphere => CoulombModel::TwoSphere,
            };
            CoulombInteraction::try_new(spheres, m)
                .map_err(|e| self.out_of_range(key, crate::Error::from(e)))
        };
        let plan = model(a.coulomb_model, a.debye_length_m, "debye_length_m")?;
        let truth = model(
            a.truth_coulomb_model.unwrap_or(a.coulomb_model),
            a.truth_debye_length_m.unwrap_or(a.debye_length_m),
            if a.truth_debye_length_m.is_some() {
                "truth_debye_length_m"
            } else {
                "debye_length_m"
            },
        )?;

        let mut config =
            AllocatorConfig::new(layout, plan, a.chaser_voltage_max_v, a.target_voltage_max_v);
        // Both keys were checked against their ranges.
        config.gun = a.gun.gun().map_err(|e| self.out_of_range("gun", e))?;
        config.objective = a.objective;
        config.gun_weight = a.gun_weight;
        config.search = a.search;
        let kind = match a.allocator {
            AllocatorChoice::ActiveSet => AllocatorKind::ActiveSet,
            #[cfg(feature = "clarabel")]
            AllocatorChoice::Clarabel => AllocatorKind::Clarabel,
            #[cfg(not(feature = "clarabel"))]
            AllocatorChoice::Clarabel => {
                return Err(self.conflict(
                    "allocator",
                    "allocator = \"clarabel\" needs cdock-core built with its `clarabel` feature (the cdock command and the Python package have it)",
                ));
            }
            AllocatorChoice::Simplified => AllocatorKind::Simplified,
        };
        let plasma = plasma()?;
        if a.environment_current_a != 0.0
            && plasma.is_some_and(|p| p.environment.plan() == PlasmaPlan::Truth)
        {
            return Err(self.conflict(
                "environment_current_a",
                "is the constant plan's I_env: with environment.plasma.plan = \"truth\" the allocation takes the plasma's current on the chaser at the planned V_c instead (remove the key)",
            ));
        }
        let allocated = Allocated {
            kind,
            config,
            truth_coulomb: truth,
            final_distance_m: a.final_distance_m,
            safe_potential_difference_v: a.safe_potential_difference_v,
            final_potentials: a.final_potentials,
            arcing_limit_v: a.arcing_limit_v,
            environment_current_a: a.environment_current_a,
            plasma,
            target_reaction_mass_kg: (target.reaction == TargetReaction::Free)
                .then_some(target.mass_kg),
        };
        allocated.validate().map_err(|e| self.validation_error(e))?;
        Ok(allocated)
    }

    /// An error of [`Allocated::validate`], named by its key (the search's live in their
    /// sub-table, the layout's in `[actuator.thrusters]`).
    fn validation_error(&self, e: AllocationError) -> ScenarioError {
        let path = match &e {
            AllocationError::BadParameter { name, .. } => match *name {
                "grid_points" | "tolerance_v" => self.key(&format!("search.{name}")),
                name => self.key(name),
            },
            AllocationError::NotSixAxis { .. } => self.key("allocator"),
            AllocationError::ThrusterCount { .. } | AllocationError::OneSidedLayout { .. } => {
                "actuator.thrusters.directions_body".to_owned()
            }
            AllocationError::EnvironmentCurrentOutOfReach { .. } => {
                self.key("environment_current_a")
            }
            _ => self.path.to_owned(),
        };
        ScenarioError::out_of_range(path, e)
    }
}
