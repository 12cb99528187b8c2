//! What a workspace holds between steps ([`State`]: the controller, the allocator with
//! its warm start, the potential rules, behind a magic word) and the step itself.
//!
//! The state is written into the caller's workspace in one place,
//! [`state_init_in_place`]; everything else reaches it through `&mut State`.

use cdock_core::allocation::ActiveSetAllocator;
use cdock_core::control::{ControlError, Ptsmc};
use cdock_core::onboard::{OnboardError, PotentialRules, allocate_command_eci};
use cdock_core::orbit::CartesianState;
use nalgebra::Vector3;

use crate::config::Parts;
use crate::io::{cdock_input, cdock_output};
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
}
