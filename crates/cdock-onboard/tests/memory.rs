//! The workspace a flight program must give the library fits the budget: the
//! header's `CDOCK_WORKSPACE_SIZE` (what a C caller reserves) is at most 32 KiB
//! (32,768 B), and the state fits it on this target (the crate also asserts it at compile
//! time, for every target it builds for). The stack of a step on the boards is checked by
//! the firmware runner (`cargo run --release -p cdock-firmware-host`), which fails above
//! 16 KiB.

use cdock_onboard::{CDOCK_WORKSPACE_SIZE, STATE_SIZE};

/// The budget of issue 23 for the caller-owned workspace, bytes.
const WORKSPACE_BUDGET_B: usize = 32 * 1024;

/// `#define NAME value` of the committed header.
fn header_define(name: &str) -> usize {
    let header = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("include/cdock_onboard.h"),
    )
    .unwrap();
    let prefix = format!("#define {name} ");
    let line = header
        .lines()
        .find(|l| l.starts_with(&prefix))
        .unwrap_or_else(|| panic!("no {prefix}in the header"));
    line[prefix.len()..].trim().parse().unwrap()
}

#[test]
fn the_workspace_fits_32_kib() {
    let size = header_define("CDOCK_WORKSPACE_SIZE");
    assert_eq!(size, CDOCK_WORKSPACE_SIZE, "the header is stale");
    assert!(
        size <= WORKSPACE_BUDGET_B,
        "CDOCK_WORKSPACE_SIZE is {size} B, above the {WORKSPACE_BUDGET_B} B budget"
    );
    let state = std::hint::black_box(STATE_SIZE);
    assert!(
        state <= size,
        "the state is {state} B, above CDOCK_WORKSPACE_SIZE = {size} B"
    );
    assert_eq!(header_define("CDOCK_WORKSPACE_ALIGN") % 8, 0);
}
