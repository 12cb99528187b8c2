//! The firmware's per-frame loop (`crates/cdock-firmware/src/main.rs`) on the host, with
//! cdock-core built without `std`: its float functions come from the `libm` crate, as on
//! the microcontroller, so the outputs are the ones the firmware must reproduce bit for
//! bit. Reads the input blob named on the command line, prints one `S` line per frame
//! (ticks 0) and `END`.

// The wire format, shared with the firmware and the runner.
#[allow(dead_code)]
#[path = "../../cdock-firmware/src/protocol.rs"]
mod protocol;

use std::process::ExitCode;

use cdock_core::allocation::{ActiveSetAllocator, Allocator as _};
use cdock_core::constants::MU_EARTH_M3_S2;
use cdock_core::control::Controller as _;
use cdock_core::demo::{demo_allocated_controller, demo_allocator_config, demo_potential_rules};
use cdock_core::onboard::allocate_command;

use protocol::{StepReport, allocation_values, control_values, frames, header, write_step};

fn run() -> Result<(), String> {
    let path = std::env::args()
        .nth(1)
        .ok_or("usage: cdock-firmware-reference INPUTS.bin")?;
    let bytes = std::fs::read(&path).map_err(|e| format!("{path}: {e}"))?;
    let h = header(&bytes).map_err(|e| e.to_string())?;
    let core = |e: cdock_core::Error| e.to_string();
    let mut controller = demo_allocated_controller().map_err(core)?;
    let rules = demo_potential_rules();
    let config = demo_allocator_config(h.voltage_max_v).map_err(core)?;
    let mut allocator = ActiveSetAllocator::try_new(config).map_err(|e| e.to_string())?;
    let mut window = None;
    let mut out = String::new();
    let mut count = 0_u32;
    for frame in frames(&bytes) {
        if window != Some(frame.window) {
            // A window starts cold, as on the target.
            allocator.reset_warm_start();
            window = Some(frame.window);
        }
        let input = frame.input().map_err(|e| e.to_string())?;
        let command = controller.step(&input).map_err(|e| e.to_string())?;
        let allocation = allocate_command(&mut allocator, &rules, MU_EARTH_M3_S2, &input, &command)
            .map_err(|e| core(e.into()))?;
        let report = StepReport {
            window: frame.window,
            step: frame.step,
            control_ticks: 0,
            allocation_ticks: 0,
            control: control_values(&command),
            allocation: allocation_values(&allocation),
        };
        write_step(&mut out, &report).map_err(|e| e.to_string())?;
        count += 1;
    }
    print!("{out}");
    println!("END frames={count} expected={}", h.frames);
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            println!("FAILURE {e}");
            ExitCode::FAILURE
        }
    }
}
