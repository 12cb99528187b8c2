//! The workspace a flight program must give the library fits the budget: at most
//! 32 KiB (32,768 B) for `CDOCK_WORKSPACE_SIZE`, and the state it holds within it. The
//! stack of a step on the boards is checked by the firmware runner
//! (`cargo run --release -p cdock-firmware-host`), which fails above 16 KiB.

use cdock_onboard::{CDOCK_WORKSPACE_ALIGN, CDOCK_WORKSPACE_SIZE, STATE_SIZE};

/// The budget of issue 23 for the caller-owned workspace, bytes.
const WORKSPACE_BUDGET_B: usize = 32 * 1024;

#[test]
fn the_workspace_fits_32_kib() {
    assert!(
        CDOCK_WORKSPACE_SIZE <= WORKSPACE_BUDGET_B,
        "CDOCK_WORKSPACE_SIZE is {CDOCK_WORKSPACE_SIZE} B, above the {WORKSPACE_BUDGET_B} B budget"
    );
    assert!(
        STATE_SIZE <= CDOCK_WORKSPACE_SIZE,
        "the state is {STATE_SIZE} B, above CDOCK_WORKSPACE_SIZE = {CDOCK_WORKSPACE_SIZE} B"
    );
    assert_eq!(CDOCK_WORKSPACE_ALIGN % 8, 0);
}
