//! How the controller's command becomes force on the chaser (docs/model.md sections 4, 6, 10,
//! 11): applied ideally, or allocated to voltages and currents, in which case the chaser
//! feels exactly the allocated Coulomb force (through the truth force model) plus the
//! allocated thrust, and the propellant flow lowers its mass.

use crate::allocation::{AllocationError, AllocatorConfig};
pub use crate::allocation::{AllocatorKind, AnyAllocator};
use crate::check::check_param;
use crate::coulomb::CoulombInteraction;
pub use crate::onboard::FinalPotentials;
use crate::onboard::PotentialRules;

/// Allocated actuation: the allocator, the force model the chaser really feels, and the
/// potential rules before contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Allocated {
    /// Which allocator.
    pub kind: AllocatorKind,
    /// Thrusters, Coulomb model the allocator plans with, voltage limits, gun, objective.
    pub config: AllocatorConfig,
    /// The Coulomb model of the truth dynamics (may differ from the allocator's, e.g.
    /// two-sphere truth against a point-charge plan).
    pub truth_coulomb: CoulombInteraction,
    /// Centre distance, m, below which `|V_t - V_c|` must stay within
    /// `safe_potential_difference_v` (docs/model.md section 11).
    pub final_distance_m: f64,
    /// Largest `|V_t - V_c|`, V, allowed inside `final_distance_m`.
    pub safe_potential_difference_v: f64,
    /// Where the potentials go inside `final_distance_m`.
    pub final_potentials: FinalPotentials,
    /// A docking (or contact) with `|V_t - V_c|` above this, V, is an arcing failure.
    pub arcing_limit_v: f64,
    /// Net positive current the chaser collects from the plasma, A (the plan's model of
    /// the environment).
    pub environment_current_a: f64,
    /// The truth plasma (`None`: no plasma, the potentials are the commanded ones).
    pub plasma: Option<crate::charging::PlasmaPair>,
    /// The target's side of the Coulomb force: `None`, the target cancels the reaction on
    /// itself and stays on its natural orbit (the paper's assumption, docs/model.md section 2);
    /// `Some(m_t)`, a free target of mass `m_t` (kg, > 0) that feels `-F`, so the relative
    /// Coulomb acceleration is `F (1/m_c + 1/m_t)`.
    pub target_reaction_mass_kg: Option<f64>,
}

/// What the target does with the Coulomb reaction on itself (`target.reaction`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum TargetReaction {
    /// The target cancels it and stays on its natural orbit (the paper's assumption).
    #[default]
    Cancelled,
    /// The target feels `-F` with its own mass `target.mass_kg`.
    Free,
}
crate::param::choice!(TargetReaction);

impl Allocated {
    /// Checks the potential rules and the environment current, builds the allocator
    /// once (which validates the configuration, e.g. the simplified allocator's six-axis
    /// layout), then refuses what could never work: thrusters that push one way along a
    /// direction and never back ([`crate::allocation::ThrusterLayout::one_sided_direction`]:
    /// an overshoot could not be corrected, and inside the final distance the Coulomb
    /// force is off), and an environment current beyond what the emitters and
    /// the gun can carry at any allowed `V_c` (except for the simplified allocator, which
    /// ignores the charge balance). A run does not need these checks: it degrades
    /// (saturated steps) instead.
    ///
    /// # Errors
    /// As [`Allocated::allocator`]; [`AllocationError::OneSidedLayout`],
    /// [`AllocationError::EnvironmentCurrentOutOfReach`].
    pub fn validate(&self) -> Result<(), AllocationError> {
        let allocator = self.allocator()?;
        if let Some((index, w)) = self.config.thrusters.one_sided_direction() {
            return Err(AllocationError::OneSidedLayout {
                thruster: index + 1,
                direction_body: [w.x, w.y, w.z],
            });
        }
        if allocator.kind() != AllocatorKind::Simplified {
            let (min_a, max_a) = self.config.net_current_range_a(0.0)?;
            let i_env = self.environment_current_a;
            if !(min_a..=max_a).contains(&i_env) {
                return Err(AllocationError::EnvironmentCurrentOutOfReach {
                    environment_current_a: i_env,
                    min_a,
                    max_a,
                });
            }
        }
        Ok(())
    }

    /// The potential rules and plasma current the per-step allocation applies
    /// ([`PotentialRules::allocate`]).
    #[must_use]
    pub fn potential_rules(&self) -> PotentialRules {
        PotentialRules {
            final_distance_m: self.final_distance_m,
            safe_potential_difference_v: self.safe_potential_difference_v,
            final_potentials: self.final_potentials,
            environment_current_a: self.environment_current_a,
        }
    }

    /// The allocator of [`Allocated::kind`], after the checks of [`Allocated::validate`].
    ///
    /// # Errors
    /// [`AllocationError::BadParameter`] naming the value (`final distance`,
    /// `safe potential difference`, `arcing limit`, `environment current I_env`), or the
    /// allocator's own configuration error.
    pub fn allocator(&self) -> Result<AnyAllocator, AllocationError> {
        let non_negative = |x: f64| x >= 0.0;
        check_param(
            "final_distance_m",
            self.final_distance_m,
            "m",
            ">= 0",
            non_negative,
        )?;
        check_param(
            "safe_potential_difference_v",
            self.safe_potential_difference_v,
            "V",
            ">= 0",
            non_negative,
        )?;
        check_param(
            "arcing_limit_v",
            self.arcing_limit_v,
            "V",
            ">= 0",
            non_negative,
        )?;
        check_param(
            "environment_current_a",
            self.environment_current_a,
            "A",
            "finite",
            |_| true,
        )?;
        if let Some(m) = self.target_reaction_mass_kg {
            check_param("target_mass_kg", m, "kg", "> 0", |x| x > 0.0)?;
        }
        AnyAllocator::try_new(self.kind, self.config)
    }
}

/// How the command becomes force.
// `SimConfig` is `Copy` and built once per run: the size of the allocated variant (the
// thruster layout is a fixed array) costs nothing that boxing would save.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Actuation {
    /// The commanded acceleration is applied as it is (after the controller's own
    /// actuator limit, if any).
    Ideal,
    /// Voltages and currents from an allocator.
    Allocated(Allocated),
}
