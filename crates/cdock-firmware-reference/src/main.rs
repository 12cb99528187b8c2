//! The host reference of the board's C program (`crates/cdock-firmware`): the same
//! sequence of calls on the host, in Rust, with cdock-core built without `std` (its float
//! functions from the `libm` crate, as on the microcontroller), so its outputs are the ones
//! the boards must reproduce bit for bit.
//!
//! `cdock-firmware-reference CONFIG.bin FRAMES.bin LAYOUTS.bin DEMANDS.bin` reads the
//! configuration (the bytes of the `cdock_config` that `cdock_onboard::export::onboard_config`
//! gives for the scenario, the one `cdock export onboard` writes as C), the frames, the
//! sample's layouts and its demands (`protocol`), prints `CONFIG <hex>` (the bytes it used),
//! then for every frame one `S` line, for every demand one `A` line and one `W` line, and
//! `END`. At the
//! first frame of each window it builds the controller, the allocator and the potential
//! rules afresh from the configuration (`cdock_config::parts`), as `cdock_init` does; at
//! every frame it runs the PTSMC step on the ECI states
//! (`Ptsmc::step_cartesian`) and allocates its command
//! (`cdock_core::onboard::allocate_command_eci`), the calls `cdock_step` makes. Each demand
//! of the sample it allocates with a new allocator (`ActiveSetAllocator::try_new` of its
//! layout's `cdock_config::parts`, then `Allocator::allocate`: a cold search, what
//! `cdock_allocate` does on the board) and reports the search's counters
//! (`last_search_stats`).

// The wire format, shared with the runner.
#[allow(dead_code)]
mod protocol;

use std::process::ExitCode;

use cdock_core::allocation::{ActiveSetAllocator, Allocator as _, Demand};
use cdock_core::onboard::allocate_command_eci;
use cdock_core::orbit::CartesianState;
use cdock_onboard::cdock_output;
use nalgebra::Vector3;

use protocol::{
    decode_config, decode_demands, decode_frames, decode_layouts, hex, write_line, write_step,
    write_work,
};

fn run() -> Result<(), String> {
    let mut args = std::env::args().skip(1);
    let (Some(config_path), Some(frames_path), Some(layouts_path), Some(demands_path), None) = (
        args.next(),
        args.next(),
        args.next(),
        args.next(),
        args.next(),
    ) else {
        return Err(
            "usage: cdock-firmware-reference CONFIG.bin FRAMES.bin LAYOUTS.bin DEMANDS.bin".into(),
        );
    };
    let read = |p: &str| std::fs::read(p).map_err(|e| format!("{p}: {e}"));
    let config = decode_config(&read(&config_path)?).map_err(|e| format!("{config_path}: {e}"))?;
    let frames = decode_frames(&read(&frames_path)?).map_err(|e| format!("{frames_path}: {e}"))?;
    let layouts =
        decode_layouts(&read(&layouts_path)?).map_err(|e| format!("{layouts_path}: {e}"))?;
    let demands =
        decode_demands(&read(&demands_path)?).map_err(|e| format!("{demands_path}: {e}"))?;
    let parts = config
        .parts()
        .map_err(|code| format!("{config_path}: the configuration is refused: {code:?}"))?;
    let mut out = format!("CONFIG {}\n", hex(config.as_bytes()));
    let mut window = None;
    let mut allocator = None;
    for f in &frames {
        if window != Some(f.window) {
            // A window starts from a fresh state, as after cdock_init.
            allocator =
                Some(ActiveSetAllocator::try_new(parts.allocator).map_err(|e| e.to_string())?);
            window = Some(f.window);
        }
        let alloc = allocator.as_mut().ok_or("no allocator")?;
        let i = &f.input;
        let state = |r: &[f64; 3], v: &[f64; 3]| {
            CartesianState::try_new(Vector3::from(*r), Vector3::from(*v))
                .map_err(|e| format!("window {} step {}: {e}", f.window, f.step))
        };
        let target = state(&i.target_r_eci_m, &i.target_v_eci_mps)?;
        let chaser = state(&i.chaser_r_eci_m, &i.chaser_v_eci_mps)?;
        let command = parts
            .controller
            .step_cartesian(i.t_s, &target, &chaser, i.chaser_mass_kg)
            .map_err(|e| e.to_string())?;
        let allocation = allocate_command_eci(
            alloc,
            &parts.rules,
            &target,
            &chaser,
            i.chaser_mass_kg,
            &command,
        )
        .map_err(|e| e.to_string())?;
        let output = cdock_output::new(&command, &allocation);
        write_step(&mut out, f.window, f.step, 0, &output).map_err(|e| e.to_string())?;
    }
    let mut allocators = Vec::new();
    for (k, c) in layouts.iter().enumerate() {
        let parts = c
            .parts()
            .map_err(|code| format!("{layouts_path}: layout {k} is refused: {code:?}"))?;
        allocators.push(parts.allocator);
    }
    for s in &demands {
        let config = allocators
            .get(s.layout as usize)
            .ok_or_else(|| format!("input {}: no layout {}", s.index, s.layout))?;
        let d = &s.demand;
        let demand = Demand {
            force_rtn_n: Vector3::from(d.force_rtn_n),
            target_from_chaser_rtn_m: Vector3::from(d.target_from_chaser_rtn_m),
            max_potential_difference_v: (d.use_potential_difference_limit == 1)
                .then_some(d.max_potential_difference_v),
            environment_current_a: d.environment_current_a,
        };
        let mut allocator = ActiveSetAllocator::try_new(*config).map_err(|e| e.to_string())?;
        let allocation = allocator
            .allocate(&demand)
            .map_err(|e| format!("input {}: {e}", s.index))?;
        let output = cdock_output::from_allocation(&allocation);
        write_line(&mut out, 'A', s.layout, s.index, 0, &output).map_err(|e| e.to_string())?;
        write_work(&mut out, s.layout, s.index, &allocator.last_search_stats())
            .map_err(|e| e.to_string())?;
    }
    print!("{out}");
    println!("END frames={} expected={}", frames.len(), frames.len());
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
