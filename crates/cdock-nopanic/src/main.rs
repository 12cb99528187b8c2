//! The panic check of the onboard library (issue 23, item 6): a bare-metal program whose
//! only code is what `cdock_init`, `cdock_step`, `cdock_allocate` and `cdock_status_name`
//! reach, with arguments the optimiser cannot see through ([`black_box`]), so every check
//! on them stays in the image. It is never run: `cdock-firmware-host` (src/panics.rs) links it
//! for thumbv7em-none-eabihf in the boards' profile (fat LTO, one codegen unit,
//! panic = abort) and
//! - with the feature `link-check`, where cdock-onboard's panic handler calls a symbol
//!   defined nowhere, the link succeeds only when no panic path is left;
//! - without it, reads the ELF and lists every call of a panic function with its source
//!   line.

#![no_std]
#![no_main]

use core::ffi::c_void;
use core::hint::black_box;
use core::mem::MaybeUninit;

use cdock_onboard::{
    CDOCK_WORKSPACE_SIZE, cdock_allocate, cdock_config, cdock_demand, cdock_init, cdock_input,
    cdock_output, cdock_status_name, cdock_step,
};

/// The workspace, 8-byte aligned as the header asks.
#[repr(C, align(8))]
struct Workspace([MaybeUninit<u8>; CDOCK_WORKSPACE_SIZE]);

/// The entry point of the image (the linker's default entry symbol): the four functions
/// with opaque pointers, sizes and codes.
#[unsafe(no_mangle)]
pub extern "C" fn _start() -> ! {
    let mut ws = Workspace([MaybeUninit::uninit(); CDOCK_WORKSPACE_SIZE]);
    let ws: *mut c_void = black_box(core::ptr::addr_of_mut!(ws).cast());
    let config: *const cdock_config = black_box(core::ptr::null());
    let input: *const cdock_input = black_box(core::ptr::null());
    let demand: *const cdock_demand = black_box(core::ptr::null());
    let output: *mut cdock_output = black_box(core::ptr::null_mut());
    // SAFETY: never run; the pointers stand for a C caller's, which the functions check
    // as documented (null, alignment, size, magic word).
    unsafe {
        black_box(cdock_init(config, ws, black_box(CDOCK_WORKSPACE_SIZE)));
        #[cfg(feature = "inject-panic")]
        black_box(injected(black_box(4)));
        loop {
            black_box(cdock_step(ws, input, output));
            black_box(cdock_allocate(ws, demand, output));
            black_box(cdock_status_name(black_box(0)));
        }
    }
}

/// The listing build (feature `listing`): the symbol the link check leaves undefined, so
/// that the image links. Every call that reaches it is a panic site.
#[cfg(feature = "listing")]
#[unsafe(no_mangle)]
#[inline(never)]
pub extern "C" fn cdock_onboard_panic_is_reachable() -> ! {
    loop {
        core::hint::spin_loop();
    }
}

/// The runner's self-test (feature `inject-panic`): one reachable panic, an index out of
/// range, which the link check must refuse and the listing must find on its line.
#[cfg(feature = "inject-panic")]
#[inline(never)]
fn injected(i: usize) -> u8 {
    let table = [1_u8, 2, 3, 4];
    table[i] // INJECTED PANIC (the self-test finds this line)
}
