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
//! 3. builds the allocation sample of `cdock_core::demo::allocation_sample` (the whole
//!    docking: every phase, dispersed starts, plasma currents, the potential-difference
//!    limit inside the final distance, three layouts with and without a gun, demands at the
//!    open voltage limit) and takes [`sample::BOARD_INPUTS`] of its inputs ([`sample`]);
//!    writes the board's C program's inputs into `target/firmware/program`: `config.h`,
//!    `frames.h` (the frames' ECI states as a C initialiser), `demands.h` (the sample's
//!    layouts and demands), and for the host reference `config.bin` (the configuration's
//!    bytes), `frames.bin`, `layouts.bin` and `demands.bin`; runs
//!    `crates/cdock-firmware-reference`, the same calls on the host with libm math (and each
//!    sample input's cold allocation with the search's counters);
//! 4. builds, for the Cortex-M4F (`mps2-an386`, single-precision FPU: f64 in software)
//!    and the Cortex-M7 (`mps2-an500`, double-precision FPU), the static library of
//!    `crates/cdock-onboard` and the image whose C program (`replay.c`'s loop) calls
//!    `cdock_init` and `cdock_step` from it; runs each in `qemu-system-arm` with a time
//!    limit, and fails on a panic, a hard fault, a stack overflow, a timeout or a missing
//!    report;
//! 5. checks that the configuration and the layouts each board compiled are the ones the
//!    reference used, byte for byte, and that every output field of every step and of every
//!    cold allocation of the sample (`cdock_allocate`) is the reference's, bit for bit; prints the instruction counts of the C caller's calls (median and worst per
//!    `cdock_step` and per `cdock_init`), the stack peak of each phase (set-up, steps), the
//!    state and the workspace, the largest stack frames of the image (from the functions'
//!    prologues, `frames`) and the image sizes; fails when a step's stack exceeds
//!    [`STEP_STACK_LIMIT`] or the state or workspace [`STATE_LIMIT`] on either board;
//!    prints the median, p99 and maximum instructions of the sample's cold allocations per
//!    board and layout, and the bound on one cold allocation's instructions from the search's
//!    fixed limits (`print_allocations`: fails when an input exceeds it or the cost model it
//!    is derived from);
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
mod sample;

use std::path::PathBuf;
use std::process::ExitCode;

use board::{BOARDS, Board, BoardRun, Outcome, Reference, c_compiler_version, qemu_version};
use compare::{Comparison, compare};
use sample::Sample;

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

    let start = std::time::Instant::now();
    let sample = Sample::build(&rec.config)?;
    println!(
        "allocation sample: cdock_core::demo::allocation_sample({}, {}, {}), {} inputs, built in {:.1} s; the boards allocate {} of them ({}); its three layouts' cdock_config::parts are the sample's allocator configurations",
        sample::SEED,
        sample::DISPERSED,
        sample::OPEN_LIMIT,
        sample.total,
        start.elapsed().as_secs_f64(),
        sample.inputs.len(),
        sample.coverage()
    );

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
    write("demands.h", sample.demands_h().as_bytes())?;
    let layouts_bin = write("layouts.bin", &sample.layouts_bin())?;
    let demands_bin = write("demands.bin", &protocol::encode_demands(&sample.demands))?;
    println!(
        "program: {} frames, {} demands; config.h, frames.h, demands.h, config.bin, frames.bin, layouts.bin, demands.bin in {}",
        rec.frames.len(),
        sample.demands.len(),
        program.display()
    );

    let libm = board::libm_reference(
        &root(),
        &dir,
        [&config_bin, &frames_bin, &layouts_bin, &demands_bin],
    )?;
    let config_hex = protocol::hex(rec.config.as_bytes());
    if libm.config_hex != config_hex {
        return Err("the host reference did not use the exported configuration".into());
    }
    let host_vs_libm = compare(&libm.steps, &host)?;
    check_reference_sample(&sample, &libm)?;
    let layouts_hex: Vec<String> = sample
        .layouts
        .iter()
        .map(|c| protocol::hex(c.as_bytes()))
        .collect();

    let mut elves = Vec::new();
    for b in &BOARDS {
        elves.push(b.build(&root(), &dir, &program)?);
    }
    let reports = run_parts(&elves, o.timeout_s)?;
    let mut runs = Vec::new();
    for (b, (elf, (report, seconds))) in BOARDS.iter().zip(elves.iter().zip(reports)) {
        b.check_cpu(&report)?;
        if report.config_hex.as_deref() != Some(config_hex.as_str()) {
            return Err(format!(
                "{}: the configuration the board's C program compiled (config.h) is not the one the host reference used (the exported cdock_config): bytes {:?}, want {config_hex}",
                b.name, report.config_hex
            ));
        }
        if report.layouts_hex != layouts_hex {
            return Err(format!(
                "{}: the layouts the board's C program compiled (demands.h) are not the ones the host reference used (layouts.bin)",
                b.name
            ));
        }
        let n = sample.demands.len() as u64;
        if report.allocated != Some((n, n)) || report.allocations.len() as u64 != n {
            return Err(format!(
                "{}: {} allocations reported (ALLOCATED {:?}) where the sample has {n}",
                b.name,
                report.allocations.len(),
                report.allocated
            ));
        }
        let cmp = compare(&report.steps, &libm.steps)?;
        let allocations = compare(&report.allocations, &libm.allocations)
            .map_err(|e| format!("{}: the sample's allocations: {e}", b.name))?;
        let against_std = compare(&report.steps, &host)?;
        let sizes = board::sizes(elf)?;
        let image = std::fs::read(elf).map_err(|e| format!("{}: {e}", elf.display()))?;
        let frames = frames::frames(&image).map_err(|e| format!("{}: {e}", elf.display()))?;
        println!(
            "{}: {} steps and {} allocations run in {PARTS} parallel parts, the longest {:.1} s of emulation, {:.4} instructions per tick (calibration); its CDOCK_CONFIG and its three layouts are the host reference's, byte for byte",
            b.name,
            report.steps.len(),
            report.allocations.len(),
            seconds,
            report.instructions_per_tick()
        );
        runs.push((b, report, cmp, against_std, sizes, frames, allocations));
    }

    println!();
    println!(
        "== the boards' C program against the host reference (cdock-firmware-reference: the same calls in Rust with the same math library, libm)"
    );
    for (b, _, cmp, _, _, _, allocations) in &runs {
        cmp.print(b.name, true);
        allocations.print(&format!("{}, the sample's cold allocations", b.name), true);
    }
    println!();
    println!(
        "== for information: against the host with std math (the simulation's; glibc and libm differ in last bits, which the cancellation in the relative state amplifies)"
    );
    host_vs_libm.print("host with libm against host with std", false);
    for (b, _, _, against_std, _, _, _) in &runs {
        println!(
            "{}: largest relative difference from the std host {:.3e}",
            b.name,
            against_std.worst()
        );
    }
    println!();
    print_cost(&runs)?;
    print_memory(&runs);
    for (b, _, cmp, _, _, _, allocations) in &runs {
        if !cmp.bit_identical() {
            return Err(format!(
                "{}: outputs differ from the host reference's bits",
                b.name
            ));
        }
        if !allocations.bit_identical() {
            return Err(format!(
                "{}: the sample's allocations differ from the host reference's bits",
                b.name
            ));
        }
    }
    check_memory(&runs)?;
    println!();
    print_allocations(&sample, &libm, &runs)?;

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

/// Parts each board's run is split into (`part=K/N`): the parts run in parallel, on up to
/// as many threads as the machine has (the M4F's 1000 cold allocations take about 45 s of
/// emulation in one run on the development machine).
const PARTS: usize = 2;

/// One part's run: (board index, part) and its result.
type PartRun = ((usize, usize), Result<BoardRun, String>);

/// Runs the images `elves` (one per board of [`BOARDS`], in order) in [`PARTS`] parts each,
/// the parts in parallel, and returns per board the joined report (`Report::join`) and the
/// longest part's wall-clock seconds; fails on any part that did not complete.
fn run_parts(elves: &[PathBuf], timeout_s: u64) -> Result<Vec<(board::Report, f64)>, String> {
    let jobs: Vec<(usize, usize)> = (0..elves.len())
        .flat_map(|b| (0..PARTS).map(move |k| (b, k)))
        .collect();
    let next = std::sync::atomic::AtomicUsize::new(0);
    let threads = std::thread::available_parallelism()
        .map_or(1, std::num::NonZero::get)
        .min(jobs.len());
    let done: std::sync::Mutex<Vec<PartRun>> = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| {
                while let Some(&(b, k)) =
                    jobs.get(next.fetch_add(1, std::sync::atomic::Ordering::Relaxed))
                {
                    let run = match (BOARDS.get(b), elves.get(b)) {
                        (Some(board), Some(elf)) => {
                            board.run(elf, &format!("part={k}/{PARTS}"), timeout_s)
                        }
                        _ => Err("no such board".into()),
                    };
                    if let Ok(mut d) = done.lock() {
                        d.push(((b, k), run));
                    }
                }
            });
        }
    });
    let mut done = done.into_inner().map_err(|_| "a QEMU run panicked")?;
    done.sort_by_key(|(job, _)| *job);
    let mut out = Vec::new();
    for (b, board) in BOARDS.iter().enumerate().take(elves.len()) {
        let mut parts = Vec::new();
        let mut seconds = 0.0_f64;
        for ((jb, k), run) in done.iter_mut().filter(|((jb, _), _)| *jb == b) {
            let run = std::mem::replace(run, Err(String::new()))?;
            if run.outcome != Outcome::Completed {
                return Err(format!(
                    "{} (part {k} of {PARTS}, board {jb}): {}\n--- last lines of the output:\n{}",
                    board.name,
                    run.outcome.describe(),
                    run.report.tail(12)
                ));
            }
            seconds = seconds.max(run.seconds);
            parts.push(run.report);
        }
        let report = board::Report::join(parts).ok_or_else(|| {
            format!(
                "{}: the parts of the run did not compile the same configuration or calibrate the same clock",
                board.name
            )
        })?;
        out.push((report, seconds));
    }
    Ok(out)
}

/// One board's run: the board, its report, the comparisons with the libm reference and
/// the std host, the image sizes, its stack frames, and the comparison of the sample's
/// allocations with the libm reference.
type Run<'a> = (
    &'a Board,
    board::Report,
    Comparison,
    Comparison,
    board::Sizes,
    Vec<frames::Frame>,
    Comparison,
);

/// The stack peak of each phase, the state and the largest frames of each board.
fn print_memory(runs: &[Run]) {
    println!();
    println!(
        "== memory (stack: painted at reset, repainted before each cdock_init and cdock_step, high-water mark read after it; frames: each function's prologue in the ELF)"
    );
    for (b, r, _, _, _, frames, _) in runs {
        println!(
            "{}: stack peak: set-up (cdock_init) {} B, steps (cdock_step) {} B, cold allocations (cdock_allocate) {} B (limit {STEP_STACK_LIMIT} B, region {} B); state {} B of the workspace's {} B (limit {STATE_LIMIT} B)",
            b.name,
            r.stack_setup,
            r.stack_steps,
            r.stack_allocations,
            r.stack_region,
            r.state_bytes,
            r.workspace_bytes
        );
        println!("  largest stack frames:");
        for f in frames.iter().take(TOP_FRAMES) {
            println!("  {:>7} B  {}", f.bytes, f.name);
        }
    }
}

/// Fails when a step's stack, the state or the workspace exceeds its limit on some board.
fn check_memory(runs: &[Run]) -> Result<(), String> {
    for (b, r, _, _, _, _, _) in runs {
        if r.stack_steps == 0
            || r.stack_allocations == 0
            || r.state_bytes == 0
            || r.workspace_bytes == 0
        {
            return Err(format!(
                "{}: the firmware reported no stack peak, state or workspace size",
                b.name
            ));
        }
        for (what, bytes) in [
            ("one step's (cdock_step)", r.stack_steps),
            (
                "one cold allocation's (cdock_allocate)",
                r.stack_allocations,
            ),
        ] {
            if bytes > STEP_STACK_LIMIT {
                return Err(format!(
                    "{}: {what} stack is {bytes} B, above the limit of {STEP_STACK_LIMIT} B (16 KiB)",
                    b.name
                ));
            }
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

/// Prints a table as the README shows it (`header`, its separator line and `rows`), and
/// fails unless README.md holds every row: its figures are this run's (the counts are
/// deterministic under `-icount`). `what` names the table in the message.
fn readme_table(what: &str, header: &str, rows: &[String]) -> Result<(), String> {
    let columns = header.matches('|').count().saturating_sub(1);
    println!("{header}\n|{}", "---|".repeat(columns));
    let readme =
        std::fs::read_to_string(root().join("README.md")).map_err(|e| format!("README.md: {e}"))?;
    let mut stale = Vec::new();
    for row in rows {
        println!("{row}");
        if !readme.contains(row.as_str()) {
            stale.push(row.as_str());
        }
    }
    if stale.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "README.md's {what} (section \"Flight reuse\") does not show this run's figures: its rows must read\n{}",
            stale.join("\n")
        ))
    }
}

/// Prints the cost table as the README's section "Flight reuse" shows it, and fails unless
/// the README holds every row ([`readme_table`]).
fn print_cost(runs: &[Run]) -> Result<(), String> {
    println!(
        "== cost on target of the C caller's calls (instructions = SysTick ticks x calibrated instructions/tick under -icount shift=0)"
    );
    let header = "| board | `cdock_step`, instructions (median / worst) | `cdock_init` | stack peak (steps / set-up) | state (workspace) | flash | static RAM | worst step |";
    let mut rows = Vec::new();
    for (b, r, _, _, s, _, _) in runs {
        let steps = r.step_instructions();
        let worst = compare::max(&steps);
        let ms = worst / b.clock_hz * 1e3;
        let bytes = |n: u64| format!("{} B", grouped(n as f64));
        rows.push(format!(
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
        ));
    }
    readme_table("firmware table", header, &rows)
}

/// Checks the host reference's answer for the sample: one allocation, status `CDOCK_OK`,
/// and one set of search counters per input, in the sample's order.
fn check_reference_sample(sample: &Sample, libm: &Reference) -> Result<(), String> {
    let order: Vec<(u32, u32)> = sample.demands.iter().map(|d| (d.layout, d.index)).collect();
    let allocated: Vec<(u32, u32)> = libm
        .allocations
        .iter()
        .map(|s| (s.window, s.step))
        .collect();
    let counted: Vec<(u32, u32)> = libm.work.iter().map(|(l, i, _)| (*l, *i)).collect();
    if allocated != order || counted != order {
        return Err(format!(
            "the host reference answered {} allocations and {} counter lines for the sample's {} inputs, or not in its order",
            allocated.len(),
            counted.len(),
            order.len()
        ));
    }
    if let Some(s) = libm.allocations.iter().find(|s| s.status != 0) {
        return Err(format!(
            "the host reference's allocation of input {} failed: status {}",
            s.step, s.status
        ));
    }
    Ok(())
}

/// Writes `target/firmware/allocations.csv`: per input of the boards' sample its layout,
/// index in the sample, kind, part of the bound's derivation, search counters and
/// instructions on each board.
fn write_allocations_csv(sample: &Sample, libm: &Reference, runs: &[Run]) -> Result<(), String> {
    let mut text = format!(
        "layout,index,kind,calibration,{}",
        protocol::WORK_COUNTERS.join(",")
    );
    for (b, _, _, _, _, _, _) in runs {
        text.push_str(&format!(",instructions {}", b.name));
    }
    text.push('\n');
    let instructions: Vec<Vec<f64>> = runs
        .iter()
        .map(|(_, r, _, _, _, _, _)| r.allocation_instructions())
        .collect();
    for (i, ((k, s), (_, _, c))) in sample.inputs.iter().zip(&libm.work).enumerate() {
        text.push_str(&format!(
            "{},{k},{:?},{}",
            s.layout as u32,
            s.kind,
            sample.calibration(i)
        ));
        for n in c {
            text.push_str(&format!(",{n}"));
        }
        for y in &instructions {
            text.push_str(&format!(",{:.0}", y.get(i).copied().unwrap_or(f64::NAN)));
        }
        text.push('\n');
    }
    let path = root().join("target/firmware/allocations.csv");
    std::fs::write(
        &path,
        text.replace("Trajectory { run: ", "run ")
            .replace(", stage: ", " stage ")
            .replace(" }", ""),
    )
    .map_err(|e| format!("{}: {e}", path.display()))
}

/// `x` with three significant digits in scientific notation, as the README prints the
/// bound (`4.12e10`).
fn sci(x: f64) -> String {
    format!("{x:.2e}").replace("e", "e+").replace("e+-", "e-")
}

/// The sample's cold allocations on the boards (README "The cold allocation on the boards"):
/// the instructions of each `cdock_allocate` per board and layout (median, p99, max), and
/// the bound on one cold allocation's instructions. Fails when an input's search counters
/// exceed `search_work_bound`, when an input of the checked part needs more instructions
/// than the cost model calibrated on the other part allows, when an input exceeds the bound,
/// or unless the README holds both tables' rows.
fn print_allocations(sample: &Sample, libm: &Reference, runs: &[Run]) -> Result<(), String> {
    let bound = sample.bound;
    let limits = protocol::work_counters(&bound);
    for (l, i, c) in &libm.work {
        for ((name, got), limit) in protocol::WORK_COUNTERS.iter().zip(c).zip(limits) {
            if got > &limit {
                return Err(format!(
                    "input {i} (layout {l}): {got} {name}, above search_work_bound's {limit}"
                ));
            }
        }
    }
    let terms: Vec<[f64; sample::TERMS]> =
        libm.work.iter().map(|(_, _, c)| sample::terms(c)).collect();
    let at_limit = sample::bound_terms(&bound);
    let calibration = (0..terms.len()).filter(|&i| sample.calibration(i)).count();
    println!(
        "== the cold allocation on the boards: cdock_allocate of {} inputs of the allocation sample per board (instructions as above); every search's counters within search_work_bound (at most {} solves, {} visits, {} lower bounds, {} QP solves, {} active-set steps); the bound's per-unit costs calibrated on the {calibration} inputs of the nominal docking, checked on the other {}",
        sample.inputs.len(),
        bound.evaluations,
        bound.visits,
        bound.bounds,
        bound.solver.qp_solves,
        bound.solver.qp_steps,
        terms.len() - calibration
    );
    write_allocations_csv(sample, libm, runs)?;
    let header = "| board | layout | inputs | median | p99 | max |";
    let mut rows = Vec::new();
    let mut bound_rows = Vec::new();
    for (b, r, _, _, _, _, _) in runs {
        let y = r.allocation_instructions();
        let mut groups: Vec<(&str, Vec<f64>)> = sample::LAYOUTS
            .iter()
            .map(|(layout, name)| {
                let v = sample
                    .inputs
                    .iter()
                    .zip(&y)
                    .filter(|((_, s), _)| s.layout == *layout)
                    .map(|(_, x)| *x)
                    .collect();
                (*name, v)
            })
            .collect();
        groups.push(("all", y.clone()));
        for (name, v) in &groups {
            rows.push(format!(
                "| {} | {name} | {} | {} | {} | {} |",
                b.name,
                grouped(v.len() as f64),
                grouped(compare::median(v)),
                grouped(compare::quantile(v, 0.99)),
                grouped(compare::max(v))
            ));
        }
        let data: Vec<([f64; sample::TERMS], f64)> = terms
            .iter()
            .zip(&y)
            .enumerate()
            .filter(|(i, _)| sample.calibration(*i))
            .map(|(_, (t, y))| (*t, *y))
            .collect();
        let model = sample::CostModel::fit(&data)
            .ok_or_else(|| format!("{}: no cost model fits the calibration part", b.name))?;
        let limit = model.predict(&at_limit);
        let mut checked_worst = 0.0_f64;
        for (i, (t, y)) in terms.iter().zip(&y).enumerate() {
            let (k, s) = sample.inputs.get(i).ok_or("input")?;
            if *y > limit {
                return Err(format!(
                    "{}: input {k} ({:?}, {:?}) took {y:.0} instructions, above the bound {limit:.0}",
                    b.name, s.kind, s.layout
                ));
            }
            if sample.calibration(i) {
                continue;
            }
            let predicted = model.predict(t);
            checked_worst = checked_worst.max(y / predicted);
            if *y > predicted {
                return Err(format!(
                    "{}: input {k} ({:?}, {:?}) took {y:.0} instructions, more than the {predicted:.0} the cost model calibrated on the nominal docking gives for its counters {:?}: the per-unit costs do not bound it",
                    b.name,
                    s.kind,
                    s.layout,
                    libm.work.get(i).map(|w| w.2)
                ));
            }
        }
        let worst = compare::max(&y);
        println!(
            "{}: per-unit costs {}",
            b.name,
            sample::TERM_NAMES
                .iter()
                .zip(model.cost)
                .map(|(n, c)| format!("{c:.1} {n}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
        bound_rows.push(format!(
            "| {} | {} | {} ({:.0} s at {:.0} MHz) | {} | {} | {:.3} |",
            b.name,
            model
                .cost
                .iter()
                .map(|c| grouped(*c))
                .collect::<Vec<_>>()
                .join(" / "),
            sci(limit),
            limit / b.clock_hz,
            b.clock_hz / 1e6,
            grouped(worst),
            sci(limit / worst),
            checked_worst
        ));
    }
    readme_table("table of the cold allocation on the boards", header, &rows)?;
    println!();
    let header = "| board | per-unit instructions: allocation / solve / visit / lower bound / QP / active-set step | bound on one cold allocation | worst input | bound / worst | checked inputs: largest measured / model |";
    readme_table("table of the cold allocation's bound", header, &bound_rows)
}
