//! What the flight software does at each control instant once the controller has
//! spoken (no heap, no_std): the potential rules near contact (docs/model.md section 11), the
//! allocator's [`Demand`] built from the commanded acceleration and the geometry, and the
//! choice between the `V_c` search ([`Allocator::allocate`]) and the potential held at
//! zero ([`Allocator::allocate_at`]).
//!
//! The closed-loop simulation (`sim`) and the bare-metal program of
//! `crates/cdock-firmware` both go through [`PotentialRules::allocate`], so what runs on
//! the microcontroller is what the simulation ran, call for call: the allocator is called
//! once per control step, in order, and keeps whatever state it keeps between calls.

use core::mem::MaybeUninit;

use nalgebra::Vector3;

use crate::allocation::{
    ActiveSetAllocator, Allocation, AllocationError, AllocationStatus, Allocator, AllocatorConfig,
    Demand,
};
use crate::control::{ControlError, ControlInput, ControlOutput, Controller, Ptsmc};
use crate::orbit::frames::rtn_axes;
use crate::orbit::{CartesianState, OrbitError};

/// Where the potentials go inside the final distance (docs/model.md section 11: "brought
/// together, to zero by default").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum FinalPotentials {
    /// Both to zero: the chaser is held at `V_c = 0` and `|V_t|` within the safe
    /// difference (the Coulomb force fades out; the thrusters finish the approach).
    #[default]
    Zero,
    /// Together at whatever common potential the allocator prefers: only
    /// `|V_t - V_c|` within the safe difference (the Coulomb force stays available).
    Equal,
}
crate::param::choice!(FinalPotentials);

/// The potential rules of the approach and the plasma current, as the allocation needs
/// them at every control step (docs/model.md section 11).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PotentialRules {
    /// Centre distance, m, below which `|V_t - V_c|` must stay within
    /// `safe_potential_difference_v`.
    pub final_distance_m: f64,
    /// Largest `|V_t - V_c|`, V, allowed inside `final_distance_m`.
    pub safe_potential_difference_v: f64,
    /// Where the potentials go inside `final_distance_m`.
    pub final_potentials: FinalPotentials,
    /// Net positive current the chaser collects from the plasma, A.
    pub environment_current_a: f64,
}

/// Position of the target's centre relative to the chaser's, m, chaser RTN, from the ECI
/// states of both craft.
///
/// # Errors
/// [`OrbitError`] when the chaser's RTN frame is undefined (zero radius or angular
/// momentum).
pub fn target_from_chaser_rtn_m(
    target: &CartesianState,
    chaser: &CartesianState,
) -> Result<Vector3<f64>, OrbitError> {
    Ok(rtn_axes(chaser)?.tr_mul(&(target.r_m - chaser.r_m)))
}

impl PotentialRules {
    /// Whether the centres are inside the final distance (`|d| < final_distance_m`).
    #[must_use]
    pub fn inside_final_distance(&self, target_from_chaser_rtn_m: &Vector3<f64>) -> bool {
        target_from_chaser_rtn_m.norm() < self.final_distance_m
    }

    /// The allocator's request for the demanded force `force_rtn_n` (N, chaser RTN) with
    /// the target at `target_from_chaser_rtn_m` (m, chaser RTN): the potential-difference
    /// limit applies inside the final distance only.
    #[must_use]
    pub fn demand(
        &self,
        force_rtn_n: &Vector3<f64>,
        target_from_chaser_rtn_m: &Vector3<f64>,
    ) -> Demand {
        Demand {
            force_rtn_n: *force_rtn_n,
            target_from_chaser_rtn_m: *target_from_chaser_rtn_m,
            max_potential_difference_v: self
                .inside_final_distance(target_from_chaser_rtn_m)
                .then_some(self.safe_potential_difference_v),
            environment_current_a: self.environment_current_a,
        }
    }

    /// The chaser potential the allocation must hold, V, if any: zero inside the final
    /// distance with [`FinalPotentials::Zero`], otherwise `None` (the `V_c` search).
    #[must_use]
    pub fn held_chaser_potential_v(&self, target_from_chaser_rtn_m: &Vector3<f64>) -> Option<f64> {
        match self.final_potentials {
            FinalPotentials::Zero if self.inside_final_distance(target_from_chaser_rtn_m) => {
                Some(0.0)
            }
            _ => None,
        }
    }

    /// One control step's allocation: [`PotentialRules::demand`], then
    /// [`Allocator::allocate_at`] at the held potential or [`Allocator::allocate`].
    ///
    /// # Errors
    /// The allocator's [`AllocationError`].
    pub fn allocate<A: Allocator + ?Sized>(
        &self,
        allocator: &mut A,
        force_rtn_n: &Vector3<f64>,
        target_from_chaser_rtn_m: &Vector3<f64>,
    ) -> Result<Allocation, AllocationError> {
        let demand = self.demand(force_rtn_n, target_from_chaser_rtn_m);
        match self.held_chaser_potential_v(target_from_chaser_rtn_m) {
            Some(v) => allocator.allocate_at(&demand, v),
            None => allocator.allocate(&demand),
        }
    }
}

/// Most allocations [`PotentialRules::allocate_in_environment`] makes per control step
/// before its final fixed-`V_c` solve (dimensionless).
pub const MAX_ENVIRONMENT_ITERATIONS: u32 = 8;

/// An error of [`PotentialRules::allocate_in_environment`]: the allocator's, or the
/// environment model's at a planned potential.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EnvironmentPlanError<E> {
    /// The allocator failed.
    Allocation(AllocationError),
    /// The environment current could not be evaluated.
    Environment(E),
}

impl PotentialRules {
    /// [`PotentialRules::allocate`] with the environment current a function of the
    /// chaser potential, `environment_current_a(V_c)` (A, positive raises `V_c`), in place
    /// of the constant [`PotentialRules::environment_current_a`]. Returns the allocation
    /// and the `I_env` of its charge balance, A.
    ///
    /// The allocators plan with one `I_env` per demand, so the search over `V_c` is
    /// wrapped in a fixed-point iteration: starting at `start_v` (V, clamped to the
    /// allowed `V_c`; the previous control step's commanded `V_c` in a run, so that the
    /// first search is already at the fixed point and the allocator's warm start holds,
    /// or 0), allocate with
    /// `I_env(V_c)`, take the `V_c` found, and repeat until it moves by less than the
    /// search tolerance ([`crate::allocation::SearchSettings::tolerance_v`]) or after
    /// [`MAX_ENVIRONMENT_ITERATIONS`] allocations. The last `V_c` is then solved once more
    /// at fixed potential ([`Allocator::allocate_at`]) with `I_env` evaluated there. If the
    /// iteration did not converge, or the charge cannot be balanced at that `V_c`, a
    /// uniform grid of [`crate::allocation::SearchSettings::grid_points`] potentials over
    /// `[-V_c,lim, V_c,lim]` is solved the same way, each with its own `I_env(V_c)`, and
    /// the best candidate kept (least charge residual, then least force residual, then
    /// least objective). Every candidate is solved at its own potential with its own
    /// environment current, so the commanded currents balance the environment current
    /// at the commanded potential itself (to the charge-balance rounding, or the
    /// [`AllocationStatus::ChargeUnbalanced`] residual where no allowed potential can),
    /// and a truth model equal to the plan settles exactly at the command. A converged
    /// iteration is a fixed point of the certified search; the grid fallback is not
    /// certified optimal, only the best of its candidates. Inside the final distance with
    /// [`FinalPotentials::Zero`] it is the held solve at `V_c = 0` with `I_env(0)`.
    ///
    /// # Errors
    /// [`EnvironmentPlanError::Allocation`] for the allocator's errors,
    /// [`EnvironmentPlanError::Environment`] for `environment_current_a`'s.
    pub fn allocate_in_environment<A, E, F>(
        &self,
        allocator: &mut A,
        force_rtn_n: &Vector3<f64>,
        target_from_chaser_rtn_m: &Vector3<f64>,
        start_v: f64,
        mut environment_current_a: F,
    ) -> Result<(Allocation, f64), EnvironmentPlanError<E>>
    where
        A: Allocator + ?Sized,
        F: FnMut(f64) -> Result<f64, E>,
    {
        let mut demand = self.demand(force_rtn_n, target_from_chaser_rtn_m);
        let mut at = |demand: &mut Demand, v: f64| {
            demand.environment_current_a =
                environment_current_a(v).map_err(EnvironmentPlanError::Environment)?;
            Ok::<_, EnvironmentPlanError<E>>(demand.environment_current_a)
        };
        let alloc_err = EnvironmentPlanError::Allocation;
        if let Some(v) = self.held_chaser_potential_v(target_from_chaser_rtn_m) {
            let i_env = at(&mut demand, v)?;
            let allocation = allocator.allocate_at(&demand, v).map_err(alloc_err)?;
            return Ok((allocation, i_env));
        }
        let config = *allocator.config();
        let limit_v = config.chaser_voltage_limit_v();
        // NaN (no previous command) starts at 0.
        let mut v = if start_v.is_finite() {
            start_v.clamp(-limit_v, limit_v)
        } else {
            0.0
        };
        let mut converged = false;
        for _ in 0..MAX_ENVIRONMENT_ITERATIONS {
            at(&mut demand, v)?;
            let next = allocator
                .allocate(&demand)
                .map_err(alloc_err)?
                .chaser_potential_v;
            let moved = (next - v).abs();
            v = next;
            if moved <= config.search.tolerance_v {
                converged = true;
                break;
            }
        }
        let i_env = at(&mut demand, v)?;
        let mut best = (allocator.allocate_at(&demand, v).map_err(alloc_err)?, i_env);
        if converged && !matches!(best.0.status, AllocationStatus::ChargeUnbalanced { .. }) {
            return Ok(best);
        }
        // The fixed point oscillates (e.g. I_env changes sign across the allowed V_c and
        // each search jumps to the other side) or lands where the charge cannot be
        // balanced: scan a uniform grid of V_c, each point solved with its own I_env(V_c),
        // and keep the best by rank.
        let points = config.search.grid_points.max(3);
        for k in 0..points {
            let v = (-limit_v + 2.0 * limit_v * f64::from(k) / f64::from(points - 1)).min(limit_v);
            let i_env = at(&mut demand, v)?;
            let candidate = allocator.allocate_at(&demand, v).map_err(alloc_err)?;
            if rank(&candidate) < rank(&best.0) {
                best = (candidate, i_env);
            }
        }
        Ok(best)
    }
}

/// The order of [`PotentialRules::allocate_in_environment`]'s candidates (smaller is
/// better, compared lexicographically): the charge-balance residual (A, zero unless
/// [`AllocationStatus::ChargeUnbalanced`]), the force residual (N), the objective.
fn rank(a: &Allocation) -> (f64, f64, f64) {
    let charge_a = match a.status {
        AllocationStatus::ChargeUnbalanced {
            charge_residual_a, ..
        } => charge_residual_a.abs(),
        _ => 0.0,
    };
    (charge_a, a.residual_n(), a.objective)
}

/// An error of [`allocate_command`]: a measured state that is not an orbit, or the
/// allocator's error. Converts into the crate-wide [`crate::Error`] variant of the same
/// name.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OnboardError {
    /// Invalid orbit, state or frame geometry.
    #[error(transparent)]
    Orbit(#[from] OrbitError),
    /// Invalid allocator configuration or demand, or an allocation that failed.
    #[error(transparent)]
    Allocation(#[from] AllocationError),
    /// The controller's step failed ([`OnboardState::step`]).
    #[error(transparent)]
    Control(#[from] ControlError),
}

/// The allocation of one controller command, from what the controller measured: the ECI
/// states from `input`'s MEE (gravitational parameter `mu_m3_s2`, m^3/s^2), the demanded
/// force `m U` from `command`'s acceleration and `input`'s mass, then
/// [`PotentialRules::allocate`]. This is the simulation's per-step sequence.
///
/// # Errors
/// [`OnboardError::Orbit`] for states that are not orbits, [`OnboardError::Allocation`]
/// for the allocator's errors.
#[inline(never)]
pub fn allocate_command<A: Allocator + ?Sized>(
    allocator: &mut A,
    rules: &PotentialRules,
    mu_m3_s2: f64,
    input: &ControlInput,
    command: &ControlOutput,
) -> Result<Allocation, OnboardError> {
    let target = input.target.to_cartesian(mu_m3_s2)?;
    let chaser = input.chaser.to_cartesian(mu_m3_s2)?;
    allocate_command_eci(allocator, rules, &target, &chaser, input.mass_kg, command)
}

/// [`allocate_command`] from the ECI states of both craft (positions in m, velocities
/// in m/s) and the chaser mass `mass_kg` (kg): the target's position in chaser RTN, the
/// demanded force `m U` (N, chaser RTN) from `command`'s acceleration, then
/// [`PotentialRules::allocate`]. The C interface (`crates/cdock-onboard`) takes ECI
/// states and calls this.
///
/// # Errors
/// [`OnboardError::Orbit`] when the chaser's RTN frame is undefined,
/// [`OnboardError::Allocation`] for the allocator's errors.
pub fn allocate_command_eci<A: Allocator + ?Sized>(
    allocator: &mut A,
    rules: &PotentialRules,
    target: &CartesianState,
    chaser: &CartesianState,
    mass_kg: f64,
    command: &ControlOutput,
) -> Result<Allocation, OnboardError> {
    let d = target_from_chaser_rtn_m(target, chaser)?;
    let force = command.accel_rtn_mps2 * mass_kg;
    Ok(rules.allocate(allocator, &force, &d)?)
}

/// Everything the flight computer keeps from one control step to the next: the PTSMC
/// controller, the no_std allocator (its configuration, QP workspace and certificate) and
/// the potential rules; `size_of::<OnboardState>()` bytes (the firmware runner prints it
/// for the Cortex-M). Set up in the caller's memory with [`OnboardState::init_in`], then
/// one [`OnboardState::step`] per control instant. No heap.
#[derive(Debug)]
pub struct OnboardState {
    controller: Ptsmc,
    allocator: ActiveSetAllocator,
    rules: PotentialRules,
    /// Gravitational parameter of the central body, m^3/s^2.
    mu_m3_s2: f64,
}

impl OnboardState {
    /// The on-board state built in place in `slot` (a static, a caller-owned workspace):
    /// written there from a constant (not built on the stack and copied, so setting up
    /// takes a few hundred bytes of stack), then the allocator set up in place for
    /// `config` (validated here, [`crate::allocation::CertifiedAllocator::init`]), the controller, the potential rules and the gravitational
    /// parameter `mu_m3_s2` (m^3/s^2) of [`allocate_command`]. On an error `slot` is left
    /// uninitialised.
    ///
    /// # Errors
    /// [`OnboardError::Allocation`] for an invalid allocator configuration.
    pub fn init_in<'a>(
        slot: &'a mut MaybeUninit<Self>,
        controller: Ptsmc,
        config: &AllocatorConfig,
        rules: PotentialRules,
        mu_m3_s2: f64,
    ) -> Result<&'a mut Self, OnboardError> {
        config.validate()?;
        let this = slot.write(Self::BLANK);
        this.allocator.init(config)?;
        this.controller = controller;
        this.rules = rules;
        this.mu_m3_s2 = mu_m3_s2;
        Ok(this)
    }

    /// A state not set up yet (placeholders), as a constant: what
    /// [`OnboardState::init_in`] writes in place before setting each part up.
    const BLANK: Self = Self {
        controller: Ptsmc::PLACEHOLDER,
        allocator: ActiveSetAllocator::BLANK,
        rules: PotentialRules {
            final_distance_m: 0.0,
            safe_potential_difference_v: 0.0,
            final_potentials: FinalPotentials::Zero,
            environment_current_a: 0.0,
        },
        mu_m3_s2: 0.0,
    };

    /// One control step, as the simulation runs it: the controller's command for
    /// `input`, then its allocation ([`allocate_command`]).
    ///
    /// # Errors
    /// [`OnboardError::Control`] for the controller's errors, the others as
    /// [`allocate_command`].
    pub fn step(
        &mut self,
        input: &ControlInput,
    ) -> Result<(ControlOutput, Allocation), OnboardError> {
        let command = self.controller.step(input)?;
        let allocation = allocate_command(
            &mut self.allocator,
            &self.rules,
            self.mu_m3_s2,
            input,
            &command,
        )?;
        Ok((command, allocation))
    }

    /// The controller.
    pub fn controller_mut(&mut self) -> &mut Ptsmc {
        &mut self.controller
    }

    /// The allocator (for example to [`Allocator::reset_warm_start`]).
    pub fn allocator_mut(&mut self) -> &mut ActiveSetAllocator {
        &mut self.allocator
    }

    /// The potential rules.
    #[must_use]
    pub fn rules(&self) -> &PotentialRules {
        &self.rules
    }

    /// The gravitational parameter of [`allocate_command`], m^3/s^2.
    #[must_use]
    pub fn mu_m3_s2(&self) -> f64 {
        self.mu_m3_s2
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::allocation::{ActiveSetAllocator, AllocatorConfig, ThrusterLayout};
    use crate::coulomb::{CoulombInteraction, CoulombModel, SpherePair};
    use crate::thruster::Electrospray;

    fn allocator() -> ActiveSetAllocator {
        let thrusters = Electrospray::six_axis(0.5e-3, 1_500.0, 5e5).unwrap();
        let coulomb = CoulombInteraction::try_new(
            SpherePair::try_new(1.0, 1.0).unwrap(),
            CoulombModel::PointCharge,
        )
        .unwrap();
        let config = AllocatorConfig::new(
            ThrusterLayout::try_new(&thrusters).unwrap(),
            coulomb,
            1_000.0,
            20_000.0,
        );
        ActiveSetAllocator::try_new(config).unwrap()
    }

    fn rules(final_potentials: FinalPotentials) -> PotentialRules {
        PotentialRules {
            final_distance_m: 5.0,
            safe_potential_difference_v: 10.0,
            final_potentials,
            environment_current_a: 1e-6,
        }
    }

    /// Outside the final distance: no limit, the search; inside: the safe difference and,
    /// with `Zero`, the potential held at zero; with `Equal`, the search under the limit.
    /// Each compared with the allocator called directly on the demand built by hand.
    #[test]
    fn the_rules_choose_the_limit_and_the_call() {
        let force = Vector3::new(2e-5, -3e-5, 1e-6);
        let far = Vector3::new(0.0, -10.0, 0.0);
        let near = Vector3::new(0.0, -4.0, 0.5);
        let by_hand = |d: Vector3<f64>, limit: Option<f64>| Demand {
            force_rtn_n: force,
            target_from_chaser_rtn_m: d,
            max_potential_difference_v: limit,
            environment_current_a: 1e-6,
        };
        for mode in [FinalPotentials::Zero, FinalPotentials::Equal] {
            let r = rules(mode);
            assert_eq!(r.demand(&force, &far), by_hand(far, None));
            assert_eq!(r.demand(&force, &near), by_hand(near, Some(10.0)));
            assert_eq!(r.held_chaser_potential_v(&far), None);
            let got_far = r.allocate(&mut allocator(), &force, &far).unwrap();
            let want_far = allocator().allocate(&by_hand(far, None)).unwrap();
            assert_eq!(got_far, want_far);
            let got_near = r.allocate(&mut allocator(), &force, &near).unwrap();
            let want_near = match mode {
                FinalPotentials::Zero => allocator()
                    .allocate_at(&by_hand(near, Some(10.0)), 0.0)
                    .unwrap(),
                FinalPotentials::Equal => allocator().allocate(&by_hand(near, Some(10.0))).unwrap(),
            };
            assert_eq!(got_near, want_near);
            if mode == FinalPotentials::Zero {
                assert_eq!(got_near.chaser_potential_v, 0.0);
                assert!(got_near.target_potential_v.abs() <= 10.0);
            }
        }
        // Exactly at the final distance is outside (`<`).
        let at = Vector3::new(0.0, 0.0, 5.0);
        assert!(!rules(FinalPotentials::Zero).inside_final_distance(&at));
    }

    /// The geometry: `R_c^T (r_t - r_c)` with the RTN axes built independently here.
    #[test]
    fn target_position_in_chaser_rtn() {
        let chaser = CartesianState::try_new(
            Vector3::new(7.0e6, 1.0e5, -2.0e4),
            Vector3::new(-10.0, 7.5e3, 30.0),
        )
        .unwrap();
        let target =
            CartesianState::try_new(chaser.r_m + Vector3::new(3.0, -4.0, 12.0), chaser.v_mps)
                .unwrap();
        let r_hat = chaser.r_m.normalize();
        let n_hat = chaser.r_m.cross(&chaser.v_mps).normalize();
        let t_hat = n_hat.cross(&r_hat);
        let dr = target.r_m - chaser.r_m;
        let want = Vector3::new(dr.dot(&r_hat), dr.dot(&t_hat), dr.dot(&n_hat));
        let got = target_from_chaser_rtn_m(&target, &chaser).unwrap();
        assert!((got - want).norm() < 1e-12 * dr.norm());
        assert!((got.norm() - 13.0).abs() < 1e-12);
    }
}
