//! What a workspace holds between steps ([`State`]: the controller, the allocator with
//! its warm start, the potential rules, behind a magic word), the step itself and the
//! allocation alone.
//!
//! The state is written into the caller's workspace in one place,
//! [`state_init_in_place`]; everything else reaches it through `&mut State`.

use cdock_core::allocation::{ActiveSetAllocator, AllocationError, Allocator as _, Demand};
use cdock_core::control::{ControlError, Ptsmc};
use cdock_core::coulomb::CoulombError;
use cdock_core::onboard::{OnboardError, PotentialRules, allocate_command_eci};
use cdock_core::orbit::CartesianState;
use nalgebra::Vector3;

use crate::config::Parts;
use crate::io::{
    CDOCK_POTENTIAL_DIFFERENCE_FREE, CDOCK_POTENTIAL_DIFFERENCE_LIMITED, cdock_demand, cdock_input,
    cdock_output,
};
use crate::status::cdock_status::{self, *};

/// Bytes the caller provides for a workspace (at least): `size_of` of the state on every
/// target this crate builds for, checked at compile time.
pub const CDOCK_WORKSPACE_SIZE: usize = 32_768;

/// Alignment, in bytes, of a workspace's start address (a multiple of the state's
/// alignment, checked at compile time).
pub const CDOCK_WORKSPACE_ALIGN: usize = 8;

/// The first word of an initialised workspace ("CDOCKWS1" in ASCII).
pub(crate) const MAGIC: u64 = 0x4344_4F43_4B57_5331;

/// An initialised workspace.
#[repr(C)]
pub(crate) struct State {
    /// [`MAGIC`] once initialised, anything else before.
    pub magic: u64,
    /// The controller.
    controller: Ptsmc,
    /// The allocator, with the warm start it keeps from one step to the next.
    allocator: ActiveSetAllocator,
    /// The potential rules.
    rules: PotentialRules,
}

const _: () = assert!(
    core::mem::size_of::<State>() <= CDOCK_WORKSPACE_SIZE,
    "the onboard state no longer fits CDOCK_WORKSPACE_SIZE: raise it and regenerate the header"
);
const _: () = assert!(
    CDOCK_WORKSPACE_ALIGN % core::mem::align_of::<State>() == 0,
    "the onboard state's alignment does not divide CDOCK_WORKSPACE_ALIGN"
);

/// Bytes of the state on this target (at most [`CDOCK_WORKSPACE_SIZE`]).
pub const STATE_SIZE: usize = core::mem::size_of::<State>();

/// Writes the state of `parts` into `slot`, the magic word last.
///
/// This is the one place the state is built into the workspace, in place: the controller
/// and the rules are written field by field, and the allocator is set up where it lives
/// ([`cdock_core::allocation::CertifiedAllocator::init_in`]: written from a constant,
/// then initialised), so no copy of the ~30 kB state passes through the stack.
///
/// # Errors
/// [`cdock_status::CDOCK_ERR_CONFIG_REJECTED`] when the allocator refuses the
/// configuration (the magic word is then not written).
///
/// # Safety
/// `slot` must be valid for writes of a `State` and aligned for it.
#[allow(unsafe_code)]
pub(crate) unsafe fn state_init_in_place(
    slot: *mut State,
    parts: Parts,
) -> Result<(), cdock_status> {
    // SAFETY: the caller guarantees `slot` is valid and aligned for a `State`, so each
    // field's address is valid and aligned for its type; the fields are plain data without
    // drop glue, so overwriting them without dropping leaks nothing, and a
    // `MaybeUninit<ActiveSetAllocator>` has the allocator's layout.
    unsafe {
        core::ptr::addr_of_mut!((*slot).magic).write_volatile(0);
        core::ptr::addr_of_mut!((*slot).controller).write(parts.controller);
        core::ptr::addr_of_mut!((*slot).rules).write(parts.rules);
        let allocator = &mut *core::ptr::addr_of_mut!((*slot).allocator)
            .cast::<core::mem::MaybeUninit<ActiveSetAllocator>>();
        ActiveSetAllocator::init_in(allocator, &parts.allocator)
            .map_err(|_| CDOCK_ERR_CONFIG_REJECTED)?;
        core::ptr::addr_of_mut!((*slot).magic).write_volatile(MAGIC);
    }
    Ok(())
}

fn state(r: &[f64; 3], v: &[f64; 3], code: cdock_status) -> Result<CartesianState, cdock_status> {
    CartesianState::try_new(Vector3::from(*r), Vector3::from(*v)).map_err(|_| code)
}

impl State {
    /// One control step: the PTSMC command for `input`, then the allocation of its force
    /// ([`allocate_command_eci`], the sequence the simulation and the firmware run).
    pub(crate) fn step(&mut self, input: &cdock_input) -> Result<cdock_output, cdock_status> {
        if !input.t_s.is_finite() {
            return Err(CDOCK_ERR_INPUT_TIME);
        }
        let target = state(
            &input.target_r_eci_m,
            &input.target_v_eci_mps,
            CDOCK_ERR_INPUT_TARGET_STATE,
        )?;
        let chaser = state(
            &input.chaser_r_eci_m,
            &input.chaser_v_eci_mps,
            CDOCK_ERR_INPUT_CHASER_STATE,
        )?;
        let mass_kg = input.chaser_mass_kg;
        if !(mass_kg.is_finite() && mass_kg > 0.0) {
            return Err(CDOCK_ERR_INPUT_MASS);
        }
        let command = self
            .controller
            .step_cartesian(input.t_s, &target, &chaser, mass_kg)
            .map_err(|e| match e {
                ControlError::Orbit(_) => CDOCK_ERR_INPUT_GEOMETRY,
                ControlError::BadMass { .. } => CDOCK_ERR_INPUT_MASS,
                _ => CDOCK_ERR_CONTROL,
            })?;
        let allocation = allocate_command_eci(
            &mut self.allocator,
            &self.rules,
            &target,
            &chaser,
            mass_kg,
            &command,
        )
        .map_err(|e| match e {
            OnboardError::Orbit(_) => CDOCK_ERR_INPUT_GEOMETRY,
            _ => CDOCK_ERR_ALLOCATION,
        })?;
        Ok(cdock_output::new(&command, &allocation))
    }

    /// A cold allocation of `demand` alone (`cdock_allocate`): with the workspace's
    /// allocator configuration, without the controller and the potential rules (the
    /// demand's own environment current and potential-difference limit). The allocator's
    /// warm start is dropped before and after, so the result depends on `demand` alone and
    /// the next [`State::step`] is cold too.
    pub(crate) fn allocate(&mut self, demand: &cdock_demand) -> Result<cdock_output, cdock_status> {
        let finite3 = |v: &[f64; 3]| v.iter().all(|x| x.is_finite());
        if !finite3(&demand.force_rtn_n) {
            return Err(CDOCK_ERR_DEMAND_FORCE);
        }
        if !finite3(&demand.target_from_chaser_rtn_m) {
            return Err(CDOCK_ERR_DEMAND_POSITION);
        }
        if !demand.environment_current_a.is_finite() {
            return Err(CDOCK_ERR_DEMAND_ENVIRONMENT_CURRENT);
        }
        let limit = match demand.use_potential_difference_limit {
            CDOCK_POTENTIAL_DIFFERENCE_FREE => None,
            CDOCK_POTENTIAL_DIFFERENCE_LIMITED => {
                let dv = demand.max_potential_difference_v;
                if !(dv.is_finite() && dv >= 0.0) {
                    return Err(CDOCK_ERR_DEMAND_POTENTIAL_DIFFERENCE_LIMIT);
                }
                Some(dv)
            }
            _ => return Err(CDOCK_ERR_DEMAND_USE_POTENTIAL_DIFFERENCE_LIMIT),
        };
        let request = Demand {
            force_rtn_n: Vector3::from(demand.force_rtn_n),
            target_from_chaser_rtn_m: Vector3::from(demand.target_from_chaser_rtn_m),
            max_potential_difference_v: limit,
            environment_current_a: demand.environment_current_a,
        };
        self.allocator.reset_warm_start();
        let result = self.allocator.allocate(&request);
        self.allocator.reset_warm_start();
        result
            .map(|a| cdock_output::from_allocation(&a))
            .map_err(|e| match e {
                AllocationError::Coulomb(CoulombError::IntersectingSpheres { .. }) => {
                    CDOCK_ERR_DEMAND_POSITION
                }
                _ => CDOCK_ERR_ALLOCATION,
            })
    }
}

#[cfg(all(test, feature = "scenario"))]
mod tests {
    use std::boxed::Box;

    use cdock_core::onboard::target_from_chaser_rtn_m;
    use cdock_core::scenario::Loaded;

    use super::*;

    /// A state of the exported hybrid scenario, in a heap slot (the test's workspace).
    fn hybrid_state() -> Box<core::mem::MaybeUninit<State>> {
        let text = include_str!("../../../scenarios/hybrid.toml");
        let loaded = Loaded::from_text(text, "scenarios/hybrid.toml", "hybrid").unwrap();
        let config = crate::export::onboard_config(&loaded.built, loaded.name()).unwrap();
        let mut slot = Box::new(core::mem::MaybeUninit::<State>::uninit());
        // SAFETY: the box is valid and aligned for a State.
        #[allow(unsafe_code)]
        unsafe { state_init_in_place(slot.as_mut_ptr(), config.parts().unwrap()) }.unwrap();
        slot
    }

    /// `allocate` runs the cold search even right after a warm step, and leaves the next
    /// step cold even when the certificate of its demand, the step's own, would have
    /// proved that step's optimum (which a warm step after a step shows it can).
    #[test]
    fn allocate_is_cold_and_leaves_the_next_step_cold() {
        let mut slot = hybrid_state();
        // SAFETY: initialised by hybrid_state.
        #[allow(unsafe_code)]
        let state = unsafe { slot.assume_init_mut() };
        let (r, v) = (42_164.0e3, 3_074.659_6);
        let input = cdock_input {
            t_s: 10.0,
            target_r_eci_m: [r, 0.0, 0.0],
            target_v_eci_mps: [0.0, v, 0.0],
            chaser_r_eci_m: [r, -50.0, 0.0],
            chaser_v_eci_mps: [0.0, v, 0.0],
            chaser_mass_kg: 100.0,
        };
        let cold = |s: &State| s.allocator.last_search_stats().cold;
        let first = state.step(&input).unwrap();
        assert!(cold(state), "the first step after init is cold");
        state.step(&input).unwrap();
        assert!(!cold(state), "a repeated step is warm");
        // The step's own demand, exactly as the step poses it.
        let target = CartesianState::try_new(
            Vector3::from(input.target_r_eci_m),
            Vector3::from(input.target_v_eci_mps),
        )
        .unwrap();
        let chaser = CartesianState::try_new(
            Vector3::from(input.chaser_r_eci_m),
            Vector3::from(input.chaser_v_eci_mps),
        )
        .unwrap();
        let d = target_from_chaser_rtn_m(&target, &chaser).unwrap();
        assert!(!state.rules.inside_final_distance(&d));
        let force = Vector3::from(first.accel_rtn_mps2) * input.chaser_mass_kg;
        let demand = cdock_demand {
            force_rtn_n: force.into(),
            target_from_chaser_rtn_m: d.into(),
            environment_current_a: state.rules.environment_current_a,
            ..cdock_demand::default()
        };
        let alone = state.allocate(&demand).unwrap();
        assert!(cold(state), "an allocation after a warm step is cold");
        assert_eq!(
            alone.chaser_potential_v.to_bits(),
            first.chaser_potential_v.to_bits()
        );
        assert_eq!(alone.objective.to_bits(), first.objective.to_bits());
        let next = state.step(&input).unwrap();
        assert!(cold(state), "the step after an allocation is cold");
        assert_eq!(next, first);
    }
}
