//! The onboard step of cdock (the PTSMC command and its allocation,
//! [`cdock_core::onboard`]) behind a C interface, for flight software written in C or
//! C++: fixed-size `repr(C)` structs in SI units, a caller-owned workspace, a status code
//! for every call, no heap, no global state, no `std` on the target.
//!
//! The header `include/cdock_onboard.h` is generated from this crate by cbindgen
//! (`tests/header.rs` fails while it is stale; `CDOCK_BLESS=1 cargo test -p cdock-onboard
//! --test header` writes it). In C:
//!
//! ```c
//! _Alignas(CDOCK_WORKSPACE_ALIGN) static unsigned char ws[CDOCK_WORKSPACE_SIZE];
//! cdock_status s = cdock_init(&config, ws, sizeof ws);   /* names the bad field */
//! s = cdock_step(ws, &input, &output);                    /* once per control step */
//! s = cdock_allocate(ws, &demand, &output);               /* or a cold allocation alone */
//! ```
//!
//! - [`config`]: `cdock_config` (controller, reference, thrusters, Coulomb model,
//!   allocator settings, potential rules) and its validation, field by field;
//! - [`io`]: `cdock_input` (ECI states of both craft, time, mass), `cdock_demand` (a
//!   force and the geometry in chaser RTN, for `cdock_allocate`) and `cdock_output`
//!   (command, potentials, currents, forces, status and residuals);
//! - [`status`]: the codes;
//! - the functions `cdock_init`, `cdock_step`, `cdock_allocate`, `cdock_status_name`,
//!   `cdock_state_size`
//!   (`src/ffi.rs`, the only `unsafe` code), the workspace's state (`src/state.rs`);
//! - [`export`] (feature `scenario`): a scenario file's configuration and its C
//!   initialiser (`cdock export onboard`).
//!
//! Build for the board: `cargo build -p cdock-onboard --no-default-features --features
//! libm --target thumbv7em-none-eabihf` (`libcdock_onboard.a`).

#![no_std]

// A hosted target links std (its panic handler and unwinding); the bare-metal target has
// the handler below.
#[cfg(not(target_os = "none"))]
extern crate std;

pub mod config;
#[cfg(feature = "scenario")]
pub mod export;
mod ffi;
pub mod io;
mod state;
pub mod status;

pub use config::cdock_config;
pub use ffi::{cdock_allocate, cdock_init, cdock_state_size, cdock_status_name, cdock_step};
pub use io::{cdock_demand, cdock_input, cdock_output};
pub use state::{CDOCK_WORKSPACE_ALIGN, CDOCK_WORKSPACE_SIZE, STATE_SIZE};
pub use status::cdock_status;

#[cfg(all(target_os = "none", not(feature = "panic-link-check")))]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {
        core::hint::spin_loop();
    }
}

/// The link check (feature `panic-link-check`, crates/cdock-nopanic): the handler calls a
/// function defined nowhere, so the link fails, naming this symbol, while any panic is
/// reachable. It keeps the panic's source location alive, so that the optimiser keeps
/// every panic site apart (with the location unused, all sites of a function share one
/// call) and each maps to its own source line in the listing.
#[cfg(all(target_os = "none", feature = "panic-link-check"))]
#[panic_handler]
#[allow(unsafe_code)]
fn panic(info: &core::panic::PanicInfo) -> ! {
    unsafe extern "C" {
        fn cdock_onboard_panic_is_reachable() -> !;
    }
    core::hint::black_box(info.location());
    // SAFETY: never defined: a program that still reaches this does not link.
    unsafe { cdock_onboard_panic_is_reachable() }
}
