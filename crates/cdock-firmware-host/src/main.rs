//! Host runner of the bare-metal program `crates/cdock-firmware` (issue 11, flight reuse):
//!
//! 1. runs the hybrid docking of the demo (`demo().allocated(20e3)`, every control step
//!    recorded) and takes three windows of contiguous control steps from it: the first
//!    steps, the steps around the first stage separation, the steps across the final
//!    distance (the centres within 5 m: the potentials go to zero there);
//! 2. computes the host's outputs for them with the same calls the firmware makes (the
//!    PTSMC step, then [`cdock_core::onboard::allocate_command`] with an allocator built
//!    afresh at each window start), and checks that over the first window, which starts at
//!    `t = 0`, they are the simulation's own, bit for bit;
//! 3. builds the image for the Cortex-M4F (`mps2-an386`, single-precision FPU: f64 in
//!    software) and the Cortex-M7 (`mps2-an500`, double-precision FPU) with the inputs
//!    embedded, runs each in `qemu-system-arm` with a time limit, and fails on a panic, a
//!    hard fault, a stack overflow, a timeout or a missing report;
//! 4. compares every output with the host's (1e-12 relative; bit identity reported per
//!    quantity) and prints the instruction counts (median and worst per controller step
//!    and per allocation), the stack peak of each phase (set-up, steps), the size of the
//!    on-board state, the largest stack frames of the image (from the functions'
//!    prologues, `frames`) and the image sizes; fails when a step's stack exceeds
//!    [`STEP_STACK_LIMIT`] or the state [`STATE_LIMIT`] on either board;
//! 5. checks that no panic is reachable from the C interface's functions in the boards'
//!    build, or that the sites left are the committed, explained ones ([`panics`]; first,
//!    and alone with `--panics`);
//! 6. checks that its own failure detection works: the M7 image with an injected panic,
//!    hard fault, stack overflow and endless loop must each be reported as a failure.
//!
//! Run it with `cargo run --release -p cdock-firmware-host` (it needs `qemu-system-arm`
//! and the `thumbv7em-none-eabihf` target; `scripts/test-all.sh` installs both). Options:
//! `--window N` (control steps per window, default 50), `--timeout S` (seconds per QEMU
//! run, default 240), `--panics` (only the panic check; with `CDOCK_BLESS=1` it writes
//! the list of sites).

// The wire format, shared with the firmware (each side uses a part of it).
#[allow(dead_code)]
#[path = "../../cdock-firmware/src/protocol.rs"]
mod protocol;

mod board;
mod compare;
mod frames;
mod panics;
mod reference;

use std::path::PathBuf;
use std::process::ExitCode;

use board::{BOARDS, Board, BoardRun, Outcome, qemu_version};
use compare::{Comparison, compare};

/// Largest relative difference allowed between the firmware's and the host's outputs.
const TOLERANCE: f64 = 1e-12;

/// Most stack one control step (controller step and allocation, with the frames of the
/// firmware's loop above them) may take on either board, bytes (16 KiB; issue 23).
const STEP_STACK_LIMIT: u64 = 16 * 1024;

/// Largest on-board state (`cdock_core::onboard::OnboardState`, what a caller-owned
/// workspace holds) on either board, bytes (32 KiB; issue 23).
const STATE_LIMIT: u64 = 32 * 1024;

/// Largest frames printed per board.
const TOP_FRAMES: usize = 12;

struct Options {
    window: usize,
    timeout_s: u64,
    /// Only the panic check (`--panics`).
    panics_only: bool,
}

fn options() -> Result<Options, String> {
    let mut o = Options {
        window: 50,
        timeout_s: 240,
        panics_only: false,
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = |name: &str| -> Result<u64, String> {
            args.next()
                .and_then(|v| v.parse().ok())
                .ok_or_else(|| format!("{name} needs a positive integer"))
        };
        match a.as_str() {
            "--window" => o.window = usize::try_from(value("--window")?).unwrap_or(50),
            "--timeout" => o.timeout_s = value("--timeout")?,
            "--panics" => o.panics_only = true,
            other => {
                return Err(format!(
                    "unknown argument {other:?} (--window N, --timeout S, --panics)"
                ));
            }
        }
    }
    if o.window < 2 || o.timeout_s == 0 {
        return Err("--window must be >= 2 and --timeout > 0".into());
    }
    Ok(o)
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("cdock-firmware-host: FAILED: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), String> {
    let o = options()?;
    panics::check(&root())?;
    if o.panics_only {
        return Ok(());
    }
    println!();
    println!("qemu: {}", qemu_version()?);

    let start = std::time::Instant::now();
    let rec = reference::record(o.window)?;
    println!(
        "recorded {} control steps of the hybrid docking ({:?} at {:.0} s) in {:.1} s; windows start at steps {:?}, {} steps each",
        rec.control_steps,
        rec.outcome,
        rec.end_time_s,
        start.elapsed().as_secs_f64(),
        rec.window_starts,
        o.window
    );
    let host = reference::host_outputs(&rec)?;
    println!(
        "host reference: window 0 (from t = 0) equals the simulation's own outputs bit for bit over {} steps",
        o.window
    );
    for (w, d) in reference::against_simulation(&rec, &host)?
        .iter()
        .enumerate()
    {
        println!(
            "  window {w}: largest relative difference from the simulation's (warm since t = 0) allocations: {d:.3e}"
        );
    }

    let dir = root().join("target/firmware");
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let inputs = dir.join("inputs.bin");
    let blob = protocol::encode(rec.voltage_max_v, &rec.frames);
    std::fs::write(&inputs, &blob).map_err(|e| format!("{}: {e}", inputs.display()))?;
    println!(
        "inputs: {} frames, {} bytes, {}",
        rec.frames.len(),
        blob.len(),
        inputs.display()
    );

    let libm = board::libm_reference(&root(), &dir, &inputs)?;
    let host_vs_libm = compare(&libm, &host, TOLERANCE)?;

    let mut runs = Vec::new();
    for b in &BOARDS {
        let elf = b.build(&root(), &dir, &inputs)?;
        let run = b.run(&elf, "", o.timeout_s)?;
        let BoardRun {
            outcome,
            report,
            seconds,
        } = run;
        if outcome != Outcome::Completed {
            return Err(format!(
                "{}: {}\n--- last lines of the output:\n{}",
                b.name,
                outcome.describe(),
                report.tail(12)
            ));
        }
        b.check_cpu(&report)?;
        let cmp = compare(&report.steps, &libm, TOLERANCE)?;
        let against_std = compare(&report.steps, &host, TOLERANCE)?;
        let sizes = board::sizes(&elf)?;
        let image = std::fs::read(&elf).map_err(|e| format!("{}: {e}", elf.display()))?;
        let frames = frames::frames(&image).map_err(|e| format!("{}: {e}", elf.display()))?;
        println!(
            "{}: {} steps run in {:.1} s of emulation, {:.4} instructions per tick (calibration)",
            b.name,
            report.steps.len(),
            seconds,
            report.instructions_per_tick()
        );
        runs.push((b, report, cmp, against_std, sizes, frames));
    }

    println!();
    println!(
        "== firmware against the host with libm (cdock-firmware-reference: the same code and math library; tolerance {TOLERANCE:e} relative)"
    );
    for (b, _, cmp, _, _, _) in &runs {
        cmp.print(b.name, true);
    }
    println!();
    println!(
        "== for information: against the host with std math (the simulation's; glibc and libm differ in last bits, which the cancellation in the relative state amplifies)"
    );
    host_vs_libm.print("host with libm against host with std", false);
    for (b, _, _, against_std, _, _) in &runs {
        let worst = against_std
            .quantities
            .iter()
            .map(|q| q.max_relative)
            .fold(0.0, f64::max);
        println!(
            "{}: largest relative difference from the std host {worst:.3e} ({} values beyond {TOLERANCE:e})",
            b.name,
            against_std.failures.len()
        );
    }
    println!();
    print_cost(&runs);
    print_memory(&runs);
    for (b, _, cmp, _, _, _) in &runs {
        if !cmp.failures.is_empty() {
            return Err(format!(
                "{}: outputs differ from the host's by more than {TOLERANCE:e} relative",
                b.name
            ));
        }
    }
    check_memory(&runs)?;

    println!();
    println!("== failure detection (M7 image with injected faults; each must fail)");
    let m7 = BOARDS.last().ok_or("no boards")?;
    let elf = m7.build(&root(), &dir, &inputs)?; // built above: cargo has nothing to do
    for (fault, want) in [
        ("panic", "PANIC"),
        ("hardfault", "HARDFAULT"),
        ("overflow", "FAILURE stack overflow"),
        ("hang", ""),
    ] {
        let limit = if fault == "hang" { 5 } else { o.timeout_s };
        let run = m7.run(&elf, &format!("fault={fault}"), limit)?;
        let detected = match (&run.outcome, fault) {
            (Outcome::Timeout(_), "hang") => true,
            (Outcome::Failed { message, .. }, _) => !want.is_empty() && message.contains(want),
            _ => false,
        };
        println!("  fault={fault}: {}", run.outcome.describe());
        if !detected {
            return Err(format!(
                "the injected fault={fault} was not reported as a failure ({})",
                run.outcome.describe()
            ));
        }
    }
    println!("firmware: all outputs agree with the host's on both boards");
    Ok(())
}

/// One board's run: the board, its report, the comparisons with the libm and the std
/// host, the image sizes and its stack frames.
type Run<'a> = (
    &'a Board,
    board::Report,
    Comparison,
    Comparison,
    board::Sizes,
    Vec<frames::Frame>,
);

/// The stack peak of each phase, the state and the largest frames of each board.
fn print_memory(runs: &[Run]) {
    println!();
    println!(
        "== memory (stack: painted at reset, repainted before the set-up and before every step, high-water mark read after it; frames: each function's prologue in the ELF)"
    );
    for (b, r, _, _, _, frames) in runs {
        println!(
            "{}: stack peak: set-up {} B, steps {} B (limit {STEP_STACK_LIMIT} B, region {} B); on-board state {} B (limit {STATE_LIMIT} B: controller {} B, allocator {} B)",
            b.name,
            r.stack_setup,
            r.stack_steps,
            r.stack_region,
            r.state_bytes,
            r.state_parts.0,
            r.state_parts.1
        );
        println!("  largest stack frames:");
        for f in frames.iter().take(TOP_FRAMES) {
            println!("  {:>7} B  {}", f.bytes, f.name);
        }
    }
}

/// Fails when a step's stack or the state exceeds its limit on some board.
fn check_memory(runs: &[Run]) -> Result<(), String> {
    for (b, r, _, _, _, _) in runs {
        if r.stack_steps == 0 || r.state_bytes == 0 {
            return Err(format!(
                "{}: the firmware reported no stack peak or state size",
                b.name
            ));
        }
        if r.stack_steps > STEP_STACK_LIMIT {
            return Err(format!(
                "{}: one step's stack is {} B, above the limit of {STEP_STACK_LIMIT} B (16 KiB)",
                b.name, r.stack_steps
            ));
        }
        if r.state_bytes > STATE_LIMIT {
            return Err(format!(
                "{}: the on-board state is {} B, above the limit of {STATE_LIMIT} B (32 KiB)",
                b.name, r.state_bytes
            ));
        }
    }
    Ok(())
}

fn print_cost(runs: &[Run]) {
    println!(
        "== cost on target (instructions = SysTick ticks x calibrated instructions/tick under -icount shift=0)"
    );
    println!(
        "| board | controller step: median / worst | allocation: median / worst | stack peak (steps / set-up) | on-board state | flash | static RAM | worst step + allocation at clock |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for (b, r, _, _, s, _) in runs {
        let c = r.control_instructions();
        let a = r.allocation_instructions();
        let worst_total = r.worst_total_instructions();
        let ms = worst_total / b.clock_hz * 1e3;
        println!(
            "| {} | {:.0} / {:.0} | {:.0} / {:.0} | {} B / {} B | {} B | {} B | {} B | {:.2} ms at {:.0} MHz ({:.3} % of the 1 s period) |",
            b.name,
            compare::median(&c),
            compare::max(&c),
            compare::median(&a),
            compare::max(&a),
            r.stack_steps,
            r.stack_setup,
            r.state_bytes,
            s.flash,
            s.ram,
            ms,
            b.clock_hz / 1e6,
            ms / 10.0
        );
    }
}
