//! The exported C functions: pointer, alignment, size and magic-word checks, then the
//! safe code of [`crate::config`] and [`crate::state`]. The only `unsafe` of the crate.
#![allow(unsafe_code)]

use core::ffi::{c_char, c_void};

use crate::config::cdock_config;
use crate::io::{cdock_demand, cdock_input, cdock_output};
use crate::state::{
    CDOCK_WORKSPACE_ALIGN, CDOCK_WORKSPACE_SIZE, MAGIC, STATE_SIZE, State, state_init_in_place,
};
use crate::status::cdock_status::{self, *};

/// Initialises the caller-owned `workspace` (`workspace_size` bytes, at least
/// `CDOCK_WORKSPACE_SIZE`, aligned to `CDOCK_WORKSPACE_ALIGN`) for the configuration
/// `config`, after checking every field of `config`. No heap, no global state: any number
/// of workspaces can be used side by side. Calling it again on an initialised workspace
/// starts afresh (the allocator's warm start is dropped).
///
/// Returns `CDOCK_OK`, or the first refusal in this order: `CDOCK_ERR_NULL_CONFIG`,
/// `CDOCK_ERR_NULL_WORKSPACE`, `CDOCK_ERR_WORKSPACE_MISALIGNED`,
/// `CDOCK_ERR_WORKSPACE_TOO_SMALL`, then the `CDOCK_ERR_CONFIG_*` code of the first bad
/// field in the order of the struct. When the workspace is aligned and large enough but
/// the configuration is refused, the workspace is marked uninitialised (a later
/// `cdock_step` on it returns `CDOCK_ERR_WORKSPACE_UNINITIALISED`).
///
/// # Safety
/// `config` must be null or point to a readable `cdock_config`; `workspace` must be null
/// or point to `workspace_size` writable bytes that nothing else uses during the call.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn cdock_init(
    config: *const cdock_config,
    workspace: *mut c_void,
    workspace_size: usize,
) -> cdock_status {
    if config.is_null() {
        return CDOCK_ERR_NULL_CONFIG;
    }
    let slot = match workspace_slot(workspace) {
        Ok(slot) => slot,
        Err(e) => return e,
    };
    if workspace_size < CDOCK_WORKSPACE_SIZE {
        return CDOCK_ERR_WORKSPACE_TOO_SMALL;
    }
    // SAFETY: `slot` is non-null, aligned for a `State` (CDOCK_WORKSPACE_ALIGN is a
    // multiple of its alignment) and the caller's `workspace_size >= size_of::<State>()`
    // bytes are writable.
    unsafe { core::ptr::addr_of_mut!((*slot).magic).write_volatile(0) };
    // SAFETY: non-null; the caller guarantees a readable `cdock_config` (plain data:
    // every bit pattern of its fields is a valid value). Read unaligned: C may hand any
    // address.
    let config = unsafe { core::ptr::read_unaligned(config) };
    match config.parts() {
        // SAFETY: as above, `slot` is valid and aligned for a `State`.
        Ok(parts) => match unsafe { state_init_in_place(slot, parts) } {
            Ok(()) => CDOCK_OK,
            Err(e) => e,
        },
        Err(e) => e,
    }
}

/// One control step on an initialised `workspace`: the PTSMC command for `input`, then
/// the allocation of its force, written to `*output`.
///
/// Returns `CDOCK_OK`, or the first refusal in this order: `CDOCK_ERR_NULL_WORKSPACE`,
/// `CDOCK_ERR_NULL_INPUT`, `CDOCK_ERR_NULL_OUTPUT`, `CDOCK_ERR_WORKSPACE_MISALIGNED`,
/// `CDOCK_ERR_WORKSPACE_UNINITIALISED`, the `CDOCK_ERR_INPUT_*` code of the first bad
/// input, or `CDOCK_ERR_CONTROL` / `CDOCK_ERR_ALLOCATION` for a step that failed. On any
/// status but `CDOCK_OK`, `*output` (when `output` is not null) is all zeros.
///
/// # Safety
/// `workspace` must be null or point to a workspace of at least `CDOCK_WORKSPACE_SIZE`
/// bytes that nothing else uses during the call; `input` null or pointing to a readable
/// `cdock_input`; `output` null or pointing to a writable `cdock_output`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn cdock_step(
    workspace: *mut c_void,
    input: *const cdock_input,
    output: *mut cdock_output,
) -> cdock_status {
    let result = (|| {
        if workspace.is_null() {
            return Err(CDOCK_ERR_NULL_WORKSPACE);
        }
        if input.is_null() {
            return Err(CDOCK_ERR_NULL_INPUT);
        }
        if output.is_null() {
            return Err(CDOCK_ERR_NULL_OUTPUT);
        }
        // SAFETY: as this function's contract.
        let state = unsafe { initialised_state(workspace)? };
        // SAFETY: non-null; the caller guarantees a readable `cdock_input` (plain data),
        // read unaligned.
        let input = unsafe { core::ptr::read_unaligned(input) };
        state.step(&input)
    })();
    // SAFETY: as this function's contract.
    unsafe { write_output(output, result) }
}

/// A cold allocation of `demand` (a force and the geometry, chaser RTN; the environment
/// current; an optional potential-difference limit) with the allocator configuration of
/// the initialised `workspace`, written to `*output`: for flight software that runs its own
/// guidance law and needs only the allocation. The controller's fields of `*output`
/// (`accel_rtn_mps2` to `reaching_rtn_mps2`, `saturated`) are zero. The configuration's
/// potential rules do not apply: the demand's own limit and current do.
///
/// The allocation is cold (the certified search over `V_c`, whatever came before: the
/// result depends on `demand` alone), and it leaves the workspace without a warm start:
/// the next `cdock_step` on it is cold too, as after `cdock_init`.
///
/// Returns `CDOCK_OK`, or the first refusal in this order: `CDOCK_ERR_NULL_WORKSPACE`,
/// `CDOCK_ERR_NULL_DEMAND`, `CDOCK_ERR_NULL_OUTPUT`, `CDOCK_ERR_WORKSPACE_MISALIGNED`,
/// `CDOCK_ERR_WORKSPACE_UNINITIALISED`, the `CDOCK_ERR_DEMAND_*` code of the first bad
/// field of `demand`, or `CDOCK_ERR_ALLOCATION` for an allocation that failed. On any
/// status but `CDOCK_OK`, `*output` (when `output` is not null) is all zeros.
///
/// # Safety
/// `workspace` must be null or point to a workspace of at least `CDOCK_WORKSPACE_SIZE`
/// bytes that nothing else uses during the call; `demand` null or pointing to a readable
/// `cdock_demand`; `output` null or pointing to a writable `cdock_output`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn cdock_allocate(
    workspace: *mut c_void,
    demand: *const cdock_demand,
    output: *mut cdock_output,
) -> cdock_status {
    let result = (|| {
        if workspace.is_null() {
            return Err(CDOCK_ERR_NULL_WORKSPACE);
        }
        if demand.is_null() {
            return Err(CDOCK_ERR_NULL_DEMAND);
        }
        if output.is_null() {
            return Err(CDOCK_ERR_NULL_OUTPUT);
        }
        // SAFETY: as this function's contract.
        let state = unsafe { initialised_state(workspace)? };
        // SAFETY: non-null; the caller guarantees a readable `cdock_demand` (plain data),
        // read unaligned.
        let demand = unsafe { core::ptr::read_unaligned(demand) };
        state.allocate(&demand)
    })();
    // SAFETY: as this function's contract.
    unsafe { write_output(output, result) }
}

/// The state of the non-null `workspace`, if it is aligned and initialised.
///
/// # Safety
/// `workspace` must point to at least `CDOCK_WORKSPACE_SIZE` bytes that nothing else uses
/// while the returned reference lives.
unsafe fn initialised_state<'a>(workspace: *mut c_void) -> Result<&'a mut State, cdock_status> {
    let slot = workspace_slot(workspace)?;
    // SAFETY: `slot` is non-null and aligned; the caller guarantees at least
    // CDOCK_WORKSPACE_SIZE >= size_of::<State>() bytes, so the magic word (the first
    // field) is readable. Read as a volatile u64: any bit pattern is a valid u64.
    let magic = unsafe { core::ptr::addr_of!((*slot).magic).read_volatile() };
    if magic != MAGIC {
        return Err(CDOCK_ERR_WORKSPACE_UNINITIALISED);
    }
    // SAFETY: the magic word is only written by `state_init_in_place`, after the whole
    // state, so the workspace holds a valid `State`; the caller guarantees no other use of
    // it.
    Ok(unsafe { &mut *slot })
}

/// Writes `result`'s output (all zeros on an error) to `output` unless it is null, and
/// returns its status.
///
/// # Safety
/// `output` must be null or point to a writable `cdock_output`.
unsafe fn write_output(
    output: *mut cdock_output,
    result: Result<cdock_output, cdock_status>,
) -> cdock_status {
    let (status, out) = match result {
        Ok(out) => (CDOCK_OK, out),
        Err(e) => (e, cdock_output::default()),
    };
    if !output.is_null() {
        // SAFETY: non-null; the caller guarantees a writable `cdock_output` (written
        // unaligned).
        unsafe { core::ptr::write_unaligned(output, out) };
    }
    status
}

/// The name of status `code` (`"CDOCK_OK"`, `"CDOCK_ERR_CONFIG_T1"`, ...) as a static,
/// NUL-terminated string; `"CDOCK_UNKNOWN_STATUS"` for a number that is no code. Never
/// null.
#[unsafe(no_mangle)]
pub extern "C" fn cdock_status_name(code: i32) -> *const c_char {
    cdock_status::from_code(code)
        .map_or(c"CDOCK_UNKNOWN_STATUS", cdock_status::name)
        .as_ptr()
}

/// Bytes of the fields of a `cdock_config`, summed by hand: its size, so it has no padding
/// (checked below at compile time) and all its bytes are initialised.
const CONFIG_FIELD_BYTES: usize = (12 * 8 + 3 * 8 + 2 * 4) // ptsmc
    + (10 * 8 + 2 * 4) // reference
    + (12 * 6 * 8 + 2 * 4) // thrusters, count, reserved
    + (4 * 8 + 2 * 4) // coulomb
    + (6 * 8 + 4 * 4) // allocator
    + (3 * 8 + 2 * 4); // rules

const _: () = assert!(
    core::mem::size_of::<cdock_config>() == CONFIG_FIELD_BYTES,
    "cdock_config has padding or its fields changed: update CONFIG_FIELD_BYTES"
);

impl cdock_config {
    /// The configuration's bytes as C lays the struct out on this target (native byte
    /// order, no padding): a configuration table in binary, as flight software uploads
    /// one, and what `cdock-firmware-host` compares with the bytes the board's C program
    /// compiled from `cdock export onboard`'s initialiser.
    #[must_use]
    pub fn as_bytes(&self) -> &[u8] {
        // SAFETY: `self` is a valid reference for `size_of::<Self>()` bytes, all of them
        // initialised (no padding: asserted above).
        unsafe {
            core::slice::from_raw_parts(
                core::ptr::from_ref(self).cast::<u8>(),
                core::mem::size_of::<Self>(),
            )
        }
    }

    /// The configuration whose bytes ([`cdock_config::as_bytes`]) are `bytes`; `None`
    /// unless `bytes.len()` is the struct's size. Not validated: `cdock_init` (or
    /// [`cdock_config::parts`]) checks the fields.
    #[must_use]
    pub fn from_bytes(bytes: &[u8]) -> Option<Self> {
        if bytes.len() != core::mem::size_of::<Self>() {
            return None;
        }
        // SAFETY: `bytes` holds size_of::<cdock_config>() initialised bytes, and every bit
        // pattern is a valid cdock_config (f64 and u32 fields only); read unaligned.
        Some(unsafe { core::ptr::read_unaligned(bytes.as_ptr().cast::<Self>()) })
    }
}

/// Bytes of a workspace that the state occupies on this target (at most
/// `CDOCK_WORKSPACE_SIZE`; the rest of the workspace is not used): for a caller that checks
/// or reports its memory budget.
#[unsafe(no_mangle)]
pub extern "C" fn cdock_state_size() -> usize {
    STATE_SIZE
}

/// `workspace` as a state pointer, if non-null and aligned.
fn workspace_slot(workspace: *mut c_void) -> Result<*mut State, cdock_status> {
    if workspace.is_null() {
        Err(CDOCK_ERR_NULL_WORKSPACE)
    } else if (workspace as usize) % CDOCK_WORKSPACE_ALIGN != 0 {
        Err(CDOCK_ERR_WORKSPACE_MISALIGNED)
    } else {
        Ok(workspace.cast::<State>())
    }
}
