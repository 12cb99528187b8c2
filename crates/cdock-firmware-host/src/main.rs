//! Host runner of the bare-metal program `crates/cdock-firmware` (issues 11 and 23, flight
//! reuse from C):
//!
//! 1. loads `scenarios/hybrid.toml`, exports its onboard configuration as
//!    `cdock export onboard scenarios/hybrid.toml` does (`cdock_onboard::export`: the
//!    `cdock_config` and its C initialiser `config.h`) and checks that it is the scenario's
//!    own controller, allocator and potential rules; runs the scenario with every control
//!    step recorded and takes three windows of contiguous control steps from it: the first
//!    steps, the steps around the first stage separation, the steps across the final
//!    distance (the centres within 5 m: the potentials go to zero there);
//! 2. computes the host's outputs for them with std math, the simulation's sequence of
//!    calls (the allocator built afresh at each window start), and checks that over the
//!    first window, which starts at `t = 0`, they are the simulation's own, bit for bit;
//! 3. writes the board's C program's inputs into `target/firmware/program`: `config.h`,
//!    `frames.h` (the frames' ECI states as a C initialiser), and for the host reference
//!    `config.bin` (the configuration's bytes) and `frames.bin`; runs
//!    `crates/cdock-firmware-reference`, the same calls on the host with libm math;
//! 4. builds, for the Cortex-M4F (`mps2-an386`, single-precision FPU: f64 in software)
//!    and the Cortex-M7 (`mps2-an500`, double-precision FPU), the static library of
//!    `crates/cdock-onboard` and the image whose C program (`replay.c`'s loop) calls
//!    `cdock_init` and `cdock_step` from it; runs each in `qemu-system-arm` with a time
//!    limit, and fails on a panic, a hard fault, a stack overflow, a timeout or a missing
//!    report;
//! 5. checks that the configuration each board compiled is the one the reference used,
//!    byte for byte, and that every output field of every step is the reference's, bit for
//!    bit; prints the instruction counts of the C caller's calls (median and worst per
//!    `cdock_step` and per `cdock_init`), the stack peak of each phase (set-up, steps), the
//!    state and the workspace, the largest stack frames of the image (from the functions'
//!    prologues, `frames`) and the image sizes; fails when a step's stack exceeds
//!    [`STEP_STACK_LIMIT`] or the state or workspace [`STATE_LIMIT`] on either board;
//! 6. checks that no panic is reachable from the C interface's functions in the boards'
//!    build, or that the sites left are the committed, explained ones ([`panics`]; first,
//!    and alone with `--panics`);
//! 7. checks that its own failure detection works: the M7 image with an injected panic,
//!    hard fault, stack overflow and endless loop must each be reported as a failure.
//!
//! Run it with `cargo run --release -p cdock-firmware-host` (it needs `qemu-system-arm`,
//! `arm-none-eabi-gcc` and the `thumbv7em-none-eabihf` target; `scripts/test-all.sh`
//! installs them). Options: `--window N` (control steps per window, default 50),
//! `--timeout S` (seconds per QEMU run, default 240), `--panics` (only the panic check;
//! with `CDOCK_BLESS=1` it writes the list of sites).

// The wire format, shared with the firmware (each side uses a part of it).
#[allow(dead_code)]
#[path = "../../cdock-firmware-reference/src/protocol.rs"]
mod protocol;

mod board;
mod compare;
mod frames;
mod panics;
mod reference;

use std::path::PathBuf;
use std::process::ExitCode;

use board::{BOARDS, Board, BoardRun, Outcome, c_compiler_version, qemu_version};
use compare::{Comparison, compare};

/// Most stack one control step (`cdock_step`: controller step and allocation, with the
/// frames of the C loop and the Rust start-up above it) may take on either board, bytes
/// (16 KiB; issue 23).
const STEP_STACK_LIMIT: u64 = 16 * 1024;

/// Largest on-board state (what `cdock_init` writes into the caller-owned workspace) and
/// workspace (`CDOCK_WORKSPACE_SIZE`) on either board, bytes (32 KiB; issue 23).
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
    println!("C compiler: {}", c_compiler_version()?);

    let start = std::time::Instant::now();
    let rec = reference::record(&root(), o.window)?;
    println!(
        "{}: exported its onboard configuration (cdock export onboard: {} bytes, {} lines of C); recorded {} control steps ({:?} at {:.0} s) in {:.1} s; windows start at steps {:?}, {} steps each",
        reference::SCENARIO,
        rec.config.as_bytes().len(),
        rec.config_h.lines().count(),
        rec.control_steps,
        rec.outcome,
        rec.end_time_s,
        start.elapsed().as_secs_f64(),
        rec.window_starts,
        o.window
    );
    let host = reference::host_outputs(&rec)?;
    println!(
        "host with std math: window 0 (from t = 0) equals the simulation's own outputs bit for bit over {} steps",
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
    let program = dir.join("program");
    std::fs::create_dir_all(&program).map_err(|e| format!("{}: {e}", program.display()))?;
    // Written only when their content changes, so that an unchanged program is not rebuilt.
    let write = |name: &str, bytes: &[u8]| {
        let path = program.join(name);
        if std::fs::read(&path).ok().as_deref() != Some(bytes) {
            std::fs::write(&path, bytes).map_err(|e| format!("{}: {e}", path.display()))?;
        }
        Ok::<_, String>(path)
    };
    write("config.h", rec.config_h.as_bytes())?;
    write("frames.h", reference::frames_h(&rec).as_bytes())?;
    let config_bin = write("config.bin", rec.config.as_bytes())?;
    let frames_bin = write("frames.bin", &protocol::encode_frames(&rec.frames))?;
    println!(
        "program: {} frames; config.h, frames.h, config.bin, frames.bin in {}",
        rec.frames.len(),
        program.display()
    );

    let libm = board::libm_reference(&root(), &dir, &config_bin, &frames_bin)?;
    let config_hex = protocol::hex(rec.config.as_bytes());
    if libm.config_hex != config_hex {
        return Err("the host reference did not use the exported configuration".into());
    }
    let host_vs_libm = compare(&libm.steps, &host)?;

    let mut runs = Vec::new();
    for b in &BOARDS {
        let elf = b.build(&root(), &dir, &program)?;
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
        if report.config_hex.as_deref() != Some(config_hex.as_str()) {
            return Err(format!(
                "{}: the configuration the board's C program compiled (config.h) is not the one the host reference used (the exported cdock_config): bytes {:?}, want {config_hex}",
                b.name, report.config_hex
            ));
        }
        let cmp = compare(&report.steps, &libm.steps)?;
        let against_std = compare(&report.steps, &host)?;
        let sizes = board::sizes(&elf)?;
        let image = std::fs::read(&elf).map_err(|e| format!("{}: {e}", elf.display()))?;
        let frames = frames::frames(&image).map_err(|e| format!("{}: {e}", elf.display()))?;
        println!(
            "{}: {} steps run in {:.1} s of emulation, {:.4} instructions per tick (calibration); its CDOCK_CONFIG is the exported configuration, byte for byte",
            b.name,
            report.steps.len(),
            seconds,
            report.instructions_per_tick()
        );
        runs.push((b, report, cmp, against_std, sizes, frames));
    }

    println!();
    println!(
        "== the boards' C program against the host reference (cdock-firmware-reference: the same calls in Rust with the same math library, libm)"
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
        println!(
            "{}: largest relative difference from the std host {:.3e}",
            b.name,
            against_std.worst()
        );
    }
    println!();
    print_cost(&runs)?;
    print_memory(&runs);
    for (b, _, cmp, _, _, _) in &runs {
        if !cmp.bit_identical() {
            return Err(format!(
                "{}: outputs differ from the host reference's bits",
                b.name
            ));
        }
    }
    check_memory(&runs)?;

    println!();
    println!("== failure detection (M7 image with injected faults; each must fail)");
    let m7 = BOARDS.last().ok_or("no boards")?;
    let elf = m7.build(&root(), &dir, &program)?; // built above: cargo has nothing to do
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
    println!(
        "firmware: the C program's outputs are the host reference's, bit for bit, on both boards"
    );
    Ok(())
}

/// One board's run: the board, its report, the comparisons with the libm reference and
/// the std host, the image sizes and its stack frames.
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
        "== memory (stack: painted at reset, repainted before each cdock_init and cdock_step, high-water mark read after it; frames: each function's prologue in the ELF)"
    );
    for (b, r, _, _, _, frames) in runs {
        println!(
            "{}: stack peak: set-up (cdock_init) {} B, steps (cdock_step) {} B (limit {STEP_STACK_LIMIT} B, region {} B); state {} B of the workspace's {} B (limit {STATE_LIMIT} B)",
            b.name, r.stack_setup, r.stack_steps, r.stack_region, r.state_bytes, r.workspace_bytes
        );
        println!("  largest stack frames:");
        for f in frames.iter().take(TOP_FRAMES) {
            println!("  {:>7} B  {}", f.bytes, f.name);
        }
    }
}

/// Fails when a step's stack, the state or the workspace exceeds its limit on some board.
fn check_memory(runs: &[Run]) -> Result<(), String> {
    for (b, r, _, _, _, _) in runs {
        if r.stack_steps == 0 || r.state_bytes == 0 || r.workspace_bytes == 0 {
            return Err(format!(
                "{}: the firmware reported no stack peak, state or workspace size",
                b.name
            ));
        }
        if r.stack_steps > STEP_STACK_LIMIT {
            return Err(format!(
                "{}: one step's stack is {} B, above the limit of {STEP_STACK_LIMIT} B (16 KiB)",
                b.name, r.stack_steps
            ));
        }
        for (what, bytes) in [("state", r.state_bytes), ("workspace", r.workspace_bytes)] {
            if bytes > STATE_LIMIT {
                return Err(format!(
                    "{}: the {what} is {bytes} B, above the limit of {STATE_LIMIT} B (32 KiB)",
                    b.name
                ));
            }
        }
        if r.state_bytes > r.workspace_bytes {
            return Err(format!(
                "{}: the state ({} B) does not fit the workspace ({} B)",
                b.name, r.state_bytes, r.workspace_bytes
            ));
        }
    }
    Ok(())
}

/// `n` with its thousands set apart by a space, as the README prints integers.
fn grouped(n: f64) -> String {
    let digits = format!("{n:.0}");
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(' ');
        }
        out.push(c);
    }
    out
}

/// Prints the cost table as the README's section "Flight reuse" shows it, and fails unless
/// the README holds every row: its figures are this run's (the counts are deterministic
/// under `-icount`).
fn print_cost(runs: &[Run]) -> Result<(), String> {
    println!(
        "== cost on target of the C caller's calls (instructions = SysTick ticks x calibrated instructions/tick under -icount shift=0)"
    );
    let header = "| board | `cdock_step`, instructions (median / worst) | `cdock_init` | stack peak (steps / set-up) | state (workspace) | flash | static RAM | worst step |";
    println!("{header}\n|---|---|---|---|---|---|---|---|");
    let readme =
        std::fs::read_to_string(root().join("README.md")).map_err(|e| format!("README.md: {e}"))?;
    let mut stale = Vec::new();
    for (b, r, _, _, s, _) in runs {
        let steps = r.step_instructions();
        let worst = compare::max(&steps);
        let ms = worst / b.clock_hz * 1e3;
        let bytes = |n: u64| format!("{} B", grouped(n as f64));
        let row = format!(
            "| {} | {} / {} | {} | {} / {} | {} ({}) | {} | {} | {ms:.2} ms at {:.0} MHz: {:.3} % of the 1 s period |",
            b.name,
            grouped(compare::median(&steps)),
            grouped(worst),
            grouped(compare::max(&r.init_instructions())),
            bytes(r.stack_steps),
            bytes(r.stack_setup),
            bytes(r.state_bytes),
            bytes(r.workspace_bytes),
            bytes(s.flash),
            bytes(s.ram),
            b.clock_hz / 1e6,
            ms / 10.0
        );
        println!("{row}");
        if !readme.contains(&row) {
            stale.push(row);
        }
    }
    if stale.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "README.md's firmware table (section \"Flight reuse\") does not show this run's figures: its rows must read\n{}",
            stale.join("\n")
        ))
    }
}
