//! Bare-metal run of the onboard C library on a Cortex-M (QEMU `mps2-an386`, Cortex-M4F,
//! or `mps2-an500`, Cortex-M7): the C program `c/firmware.c` runs the replay loop of
//! `crates/cdock-onboard/c/replay.c` (the one the host's C test runs) over control instants
//! recorded from a host run of the hybrid docking, calling `cdock_init` at the start of each
//! window and `cdock_step` at every instant, from the board's static library
//! `libcdock_onboard.a`, with the configuration `cdock export onboard
//! scenarios/hybrid.toml` writes (`config.h`). See `build.rs`.
//!
//! This Rust side is the start-up (cortex-m-rt), the measurements around the library's
//! calls and the output: the replay calls back [`event`] before and after each
//! `cdock_init` and before each `cdock_step`, and [`sink`] after each step. Before each call
//! the stack's unused part is repainted and SysTick read; after it SysTick and the stack's
//! high-water mark are read. Then the C program allocates every demand of its allocation
//! sample (`demands.h`: `cdock_allocate`, cold, with one of three layouts), measured in the
//! same way. Reports go to the host over semihosting: the bytes of the program's
//! `CDOCK_CONFIG` and of its three layouts, the state's size, for each `cdock_init` of the
//! replay a line `INIT` with its ticks and stack, for each step a line `T` with its ticks and
//! stack and the C program's report line `S` (every field of `cdock_output` as its bit
//! pattern), for each allocation a `T` line and an `A` line (the same fields), then
//! `ALLOCATED`, the stack peak of each phase and `END`. Any failure (a refused `cdock_init`,
//! a panic, a hard fault, a stack that reached the end of its region) prints a line naming
//! it and exits QEMU with a failure status.
//!
//! Counting: under QEMU's `-icount shift=0` every instruction advances virtual time by
//! 1 ns and SysTick, on the 25 MHz core clock of these boards, ticks once per 40
//! instructions; the firmware calibrates ticks per instruction with a delay loop of known
//! length ([`cortex_m::asm::delay`]) and reports it.
//!
//! Fault injection for the runner's self-test (semihosting command line, QEMU `-append`):
//! `fault=panic`, `fault=hardfault`, `fault=overflow` (a recursion 256 bytes past the end of the
//! stack region), `fault=hang` (never ends: the runner's time limit must stop it). And
//! `part=K/N`: only the allocations `i % N == K` of the sample, the replay in part 0 only (the
//! runner runs the parts in parallel and joins their reports).

#![no_std]
#![no_main]

use core::ffi::{c_char, c_int, c_void};
use core::fmt;
use core::hint::black_box;

use cortex_m::peripheral::SYST;
use cortex_m::peripheral::syst::SystClkSource;
use cortex_m_rt::{ExceptionFrame, entry, exception};
use cortex_m_semihosting::{debug, hprint, hprintln};

/// `cdock_replay_event` codes (`crates/cdock-onboard/c/replay.h`).
const BEFORE_INIT: c_int = 0;
/// After `cdock_init`.
const AFTER_INIT: c_int = 1;
/// Before `cdock_step`.
const BEFORE_STEP: c_int = 2;

/// `void (*)(void *ctx, int event)`.
type EventFn = unsafe extern "C" fn(*mut c_void, c_int);
/// `void (*)(void *ctx, const cdock_replay_frame *, cdock_status, const cdock_output *)`.
type SinkFn = unsafe extern "C" fn(*mut c_void, *const c_void, i32, *const c_void);
/// `void (*)(void *ctx, uint32_t layout, uint32_t index, cdock_status, const cdock_output *)`.
type AllocationSinkFn = unsafe extern "C" fn(*mut c_void, u32, u32, i32, *const c_void);

// The C program (c/firmware.c) and the library (cdock_onboard.h). The C structs stay
// opaque here: the C side formats them.
unsafe extern "C" {
    fn cdock_firmware_run(event: Option<EventFn>, sink: Option<SinkFn>, ctx: *mut c_void) -> i32;
    safe fn cdock_firmware_frame_count() -> usize;
    safe fn cdock_firmware_workspace_size() -> usize;
    fn cdock_firmware_config(size: *mut usize) -> *const u8;
    fn cdock_firmware_format(
        frame: *const c_void,
        status: i32,
        output: *const c_void,
        len: *mut usize,
    ) -> *const u8;
    fn cdock_firmware_allocate(
        event: Option<EventFn>,
        sink: Option<AllocationSinkFn>,
        ctx: *mut c_void,
        part: usize,
        parts: usize,
    ) -> i32;
    safe fn cdock_firmware_part_count(part: usize, parts: usize) -> usize;
    fn cdock_firmware_layout(layout: usize, size: *mut usize) -> *const u8;
    fn cdock_firmware_format_allocation(
        layout: u32,
        index: u32,
        status: i32,
        output: *const c_void,
        len: *mut usize,
    ) -> *const u8;
    safe fn cdock_state_size() -> usize;
    safe fn cdock_status_name(code: i32) -> *const c_char;
}

/// SysTick is a 24-bit down-counter.
const SYST_MASK: u32 = 0x00FF_FFFF;

/// Iterations of the calibration loop (2 instructions each).
const CALIBRATION_LOOPS: u32 = 20_000_000;

/// What can stop the run.
enum Failure {
    /// `cdock_init` refused the configuration: its status code.
    Init(i32),
    NoPeripherals,
    StackOverflow,
    Report,
    UnknownEvent(c_int),
    /// An allocation took 2^24 SysTick ticks or more (SysTick's range).
    TooLong,
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Init(code) => {
                // SAFETY: cdock_status_name returns a static NUL-terminated string, never
                // null.
                let name = unsafe { core::ffi::CStr::from_ptr(cdock_status_name(*code)) };
                write!(
                    f,
                    "cdock_init refused the configuration: status {code} {}",
                    name.to_str().unwrap_or("?")
                )
            }
            Self::NoPeripherals => write!(f, "core peripherals already taken"),
            Self::StackOverflow => write!(
                f,
                "stack overflow: the stack came within {} bytes of the end of its region ({} bytes)",
                STACK_GUARD_BYTES,
                cortex_m_stack::stack_size()
            ),
            Self::Report => write!(f, "report line too long"),
            Self::UnknownEvent(e) => write!(f, "unknown replay event {e}"),
            Self::TooLong => write!(
                f,
                "an allocation took 2^24 SysTick ticks or more, beyond what the counter measures"
            ),
        }
    }
}

/// Counter ticks between two readings of the down-counting SysTick (one wrap at most:
/// intervals shorter than 2^24 ticks, 671 million instructions).
fn ticks_between(start: u32, end: u32) -> u32 {
    start.wrapping_sub(end) & SYST_MASK
}

/// Untouched bytes at the end of the stack region below which the stack counts as
/// overflowed. The end itself is not enough: a frame that runs past it need not write the
/// word at the end (padding, unused slots), so the paint there can survive an overflow.
const STACK_GUARD_BYTES: u32 = 1024;

/// Stack bytes used since the last repaint, and whether the stack came within
/// [`STACK_GUARD_BYTES`] of the end of its region (an overflow).
fn stack_used() -> (u32, bool) {
    let painted = cortex_m_stack::stack_painted();
    (
        cortex_m_stack::stack_size() - painted,
        painted < STACK_GUARD_BYTES,
    )
}

/// The semihosting command line (QEMU: the kernel path and `-append`).
fn command_line(buf: &mut [u8; 256]) -> &str {
    let mut block = [buf.as_mut_ptr() as usize, buf.len()];
    // SAFETY: SYS_GET_CMDLINE writes at most `block[1]` bytes into `buf` and the length it
    // wrote into `block[1]`; both outlive the call.
    let status = unsafe {
        cortex_m_semihosting::syscall1(
            cortex_m_semihosting::nr::GET_CMDLINE,
            block.as_mut_ptr() as usize,
        )
    };
    let len = if status == 0 { block[1] } else { 0 };
    buf.get(..len)
        .and_then(|b| core::str::from_utf8(b).ok())
        .unwrap_or("")
}

/// Recursion until the stack pointer is below `limit` (an address).
#[inline(never)]
fn deep(limit: usize) -> u32 {
    let frame = black_box([limit as u32; 64]);
    if (cortex_m::register::msp::read() as usize) < limit {
        frame[0]
    } else {
        deep(limit).wrapping_add(black_box(frame)[63])
    }
}

/// What the callbacks measure, shared with them through the replay's `ctx` pointer.
#[derive(Default)]
struct Meter {
    /// SysTick at the end of the last `BEFORE_*` event.
    start: u32,
    /// Largest stack of a `cdock_init`, bytes.
    setup_peak: u32,
    /// Largest stack of a `cdock_step`, bytes.
    steps_peak: u32,
    /// Steps reported.
    steps: u32,
    /// Largest stack of a `cdock_allocate`, bytes.
    allocations_peak: u32,
    /// Allocations reported.
    allocations: u32,
    /// Whether each measured call starts with SysTick cleared, so that its COUNTFLAG tells
    /// a call of 2^24 ticks or more (the allocations; the replay's steps are far shorter).
    guard: bool,
    /// The first failure seen in a callback (the replay then still runs to its end).
    failure: Option<Failure>,
}

/// The `cdock_replay_event` callback: before a call, repaints the stack and reads the
/// clock; after `cdock_init`, reads both and prints the `INIT` line.
///
/// # Safety
/// `ctx` is the `&mut Meter` that [`run`] handed to `cdock_firmware_run`, used by nothing
/// else during the call.
unsafe extern "C" fn event(ctx: *mut c_void, kind: c_int) {
    // SAFETY: as the function's contract says.
    let m = unsafe { &mut *ctx.cast::<Meter>() };
    match kind {
        BEFORE_INIT | BEFORE_STEP => {
            cortex_m_stack::repaint_stack();
            if m.guard {
                // SAFETY: a write of SysTick's current-value register, which clears the
                // counter and its COUNTFLAG (no other effect; this is the only user).
                unsafe { (*SYST::PTR).cvr.write(0) };
            }
            m.start = SYST::get_current();
        }
        AFTER_INIT => {
            let end = SYST::get_current();
            let (used, overflow) = stack_used();
            if overflow {
                fail(&Failure::StackOverflow);
            }
            m.setup_peak = m.setup_peak.max(used);
            hprintln!("INIT ticks={} stack={}", ticks_between(m.start, end), used);
        }
        other => {
            m.failure.get_or_insert(Failure::UnknownEvent(other));
        }
    }
}

/// Right after a measured call, with SysTick read at `end` (the sink's first action): the
/// ticks since the `BEFORE_*` event and the stack used (a stack that came too near the end
/// of its region fails the run).
fn measure(m: &Meter, end: u32) -> (u32, u32) {
    let (used, overflow) = stack_used();
    if overflow {
        fail(&Failure::StackOverflow);
    }
    (ticks_between(m.start, end), used)
}

/// Prints the `T` line of a measured call and the C program's report `line` of it (`len`
/// bytes at `line`, 0 when it did not fit).
///
/// # Safety
/// `line` points to `len` readable bytes.
unsafe fn report(m: &mut Meter, (ticks, used): (u32, u32), line: *const u8, len: usize) {
    // SAFETY: as the function's contract says.
    let line = unsafe { core::slice::from_raw_parts(line, len) };
    match core::str::from_utf8(line) {
        Ok(text) if len > 0 => {
            hprintln!("T ticks={} stack={}", ticks, used);
            hprint!("{}", text);
        }
        _ => {
            m.failure.get_or_insert(Failure::Report);
        }
    }
}

/// The `cdock_replay_sink` callback, right after a `cdock_step`: reads the clock and the
/// stack, then prints the `T` line and the C program's `S` line of the step.
///
/// # Safety
/// As [`event`]; `frame` and `output` are the replay's, valid during the call.
unsafe extern "C" fn sink(
    ctx: *mut c_void,
    frame: *const c_void,
    status: i32,
    output: *const c_void,
) {
    let end = SYST::get_current();
    // SAFETY: as the function's contract says.
    let m = unsafe { &mut *ctx.cast::<Meter>() };
    let measured = measure(m, end);
    m.steps_peak = m.steps_peak.max(measured.1);
    m.steps += 1;
    let mut len = 0_usize;
    // SAFETY: `frame` and `output` are the replay's pointers for this step; the line is the
    // C program's static buffer of `len` bytes, valid until the next call.
    unsafe {
        let line = cdock_firmware_format(frame, status, output, &mut len);
        report(m, measured, line, len);
    }
}

/// The allocation sink of `cdock_firmware_allocate`, right after a `cdock_allocate`: reads
/// the clock and the stack, then prints the `T` line and the C program's `A` line.
///
/// # Safety
/// As [`event`]; `output` is the C program's, valid during the call.
unsafe extern "C" fn sink_allocation(
    ctx: *mut c_void,
    layout: u32,
    index: u32,
    status: i32,
    output: *const c_void,
) {
    let end = SYST::get_current();
    // SAFETY: a read of SysTick's control register (its COUNTFLAG, bit 16, is then cleared;
    // nothing else reads it).
    let wrapped = unsafe { (*SYST::PTR).csr.read() } & (1 << 16) != 0;
    // SAFETY: as the function's contract says.
    let m = unsafe { &mut *ctx.cast::<Meter>() };
    if wrapped {
        fail(&Failure::TooLong);
    }
    let measured = measure(m, end);
    m.allocations_peak = m.allocations_peak.max(measured.1);
    m.allocations += 1;
    let mut len = 0_usize;
    // SAFETY: `output` is the C program's for this allocation; the line is its static buffer
    // of `len` bytes, valid until the next call.
    unsafe {
        let line = cdock_firmware_format_allocation(layout, index, status, output, &mut len);
        report(m, measured, line, len);
    }
}

/// `bytes` as lowercase hex after `prefix`, on one line.
fn print_hex(prefix: fmt::Arguments, bytes: &[u8]) {
    hprint!("{}", prefix);
    for chunk in bytes.chunks(64) {
        let mut hex = [0_u8; 128];
        for (pair, b) in hex.chunks_exact_mut(2).zip(chunk) {
            let digit = |n: u8| b"0123456789abcdef".get(usize::from(n)).copied();
            pair.copy_from_slice(&[digit(b >> 4).unwrap_or(b'?'), digit(b & 15).unwrap_or(b'?')]);
        }
        let text = hex
            .get(..2 * chunk.len())
            .and_then(|h| core::str::from_utf8(h).ok())
            .unwrap_or("");
        hprint!("{}", text);
    }
    hprintln!();
}

/// The bytes of the program's `CDOCK_CONFIG` as one `CONFIG <hex>` line, and of each of its
/// `CDOCK_LAYOUTS` as a `LAYOUT <k> <hex>` line.
fn print_config() {
    let mut size = 0_usize;
    // SAFETY: the C program returns its static configuration and writes its size.
    let bytes = unsafe { core::slice::from_raw_parts(cdock_firmware_config(&mut size), size) };
    print_hex(format_args!("CONFIG "), bytes);
    for k in 0.. {
        // SAFETY: the C program returns layout k's static configuration and writes its
        // size, or null and 0 past the last.
        let p = unsafe { cdock_firmware_layout(k, &mut size) };
        if p.is_null() || size == 0 {
            break;
        }
        // SAFETY: non-null: `size` bytes of a static.
        let bytes = unsafe { core::slice::from_raw_parts(p, size) };
        print_hex(format_args!("LAYOUT {k} "), bytes);
    }
}

fn run() -> Result<(), Failure> {
    let mut cmdline_buf = [0_u8; 256];
    let cmdline = command_line(&mut cmdline_buf);
    let fault = cmdline
        .split(' ')
        .find_map(|w| w.strip_prefix("fault="))
        .unwrap_or("");
    // `part=K/N`: only the sample's allocations i with i % N == K, and the replay only in
    // part 0 (the runner runs the parts in parallel); the whole program by default.
    let (part, parts) = cmdline
        .split(' ')
        .find_map(|w| w.strip_prefix("part="))
        .and_then(|p| p.split_once('/'))
        .and_then(|(k, n)| Some((k.parse::<usize>().ok()?, n.parse::<usize>().ok()?)))
        .filter(|&(k, n)| k < n)
        .unwrap_or((0, 1));

    let mut peripherals = cortex_m::Peripherals::take().ok_or(Failure::NoPeripherals)?;
    let cpuid = peripherals.CPUID.base.read();
    let syst = &mut peripherals.SYST;
    syst.set_clock_source(SystClkSource::Core);
    syst.set_reload(SYST_MASK);
    syst.clear_current();
    syst.enable_counter();
    hprintln!("BOARD cpuid={:#010x}", cpuid);

    // Calibration: a loop of 2 (CALIBRATION_LOOPS + 1) instructions.
    let t0 = SYST::get_current();
    cortex_m::asm::delay(black_box(CALIBRATION_LOOPS));
    let t1 = SYST::get_current();
    hprintln!(
        "CALIBRATION instructions={} ticks={}",
        2 * (u64::from(CALIBRATION_LOOPS) + 1),
        ticks_between(t0, t1)
    );

    match fault {
        "panic" => panic!("injected panic (fault=panic)"),
        "hardfault" => cortex_m::asm::udf(),
        "overflow" => {
            // 256 bytes past the end of the stack region, into the statics below it.
            let limit = (cortex_m_stack::stack().end as usize).saturating_sub(256);
            hprintln!(
                "OVERFLOW test: stack {:?}, recursing to {:#x}",
                cortex_m_stack::stack(),
                limit
            );
            black_box(deep(black_box(limit)));
        }
        "hang" => loop {
            cortex_m::asm::nop();
        },
        _ => {}
    }
    let (_, overflow) = stack_used();
    if overflow {
        return Err(Failure::StackOverflow);
    }

    print_config();
    hprintln!(
        "STATE bytes={} workspace={}",
        cdock_state_size(),
        cdock_firmware_workspace_size()
    );
    let mut meter = Meter::default();
    let frames = if part == 0 {
        cdock_firmware_frame_count()
    } else {
        0
    };
    let status = if part == 0 {
        // SAFETY: the callbacks get `meter` back through `ctx` and are its only users until
        // the call returns.
        unsafe {
            cdock_firmware_run(
                Some(event),
                Some(sink),
                core::ptr::from_mut(&mut meter).cast(),
            )
        }
    } else {
        0
    };
    if status != 0 {
        return Err(Failure::Init(status));
    }
    if let Some(f) = meter.failure.take() {
        return Err(f);
    }
    // The cold allocations of the sample (demands.h), each measured as a step is, with
    // SysTick cleared before each.
    meter.guard = true;
    // SAFETY: as above.
    let status = unsafe {
        cdock_firmware_allocate(
            Some(event),
            Some(sink_allocation),
            core::ptr::from_mut(&mut meter).cast(),
            part,
            parts,
        )
    };
    if status != 0 {
        return Err(Failure::Init(status));
    }
    if let Some(f) = meter.failure {
        return Err(f);
    }
    hprintln!(
        "ALLOCATED count={} expected={} part={} parts={}",
        meter.allocations,
        cdock_firmware_part_count(part, parts),
        part,
        parts
    );
    hprintln!(
        "STACK region={} setup_peak={} steps_peak={} allocations_peak={}",
        cortex_m_stack::stack_size(),
        meter.setup_peak,
        meter.steps_peak,
        meter.allocations_peak
    );
    hprintln!("END frames={} expected={}", meter.steps, frames);
    Ok(())
}

/// Prints a failure line on a freshly opened host stdout, not on the handle `hprintln!`
/// keeps in a static, which a stack overflow may have overwritten.
fn report_failure(args: fmt::Arguments) {
    use core::fmt::Write as _;
    if let Ok(mut out) = cortex_m_semihosting::hio::hstdout() {
        let _ = out.write_fmt(args);
        let _ = out.write_str("\n");
    }
}

/// Reports `f` and exits QEMU with a failure status.
fn fail(f: &Failure) -> ! {
    report_failure(format_args!("FAILURE {f}"));
    debug::exit(debug::EXIT_FAILURE);
    loop {
        cortex_m::asm::wfi();
    }
}

#[entry]
fn main() -> ! {
    match run() {
        Ok(()) => debug::exit(debug::EXIT_SUCCESS),
        Err(e) => fail(&e),
    }
    loop {
        cortex_m::asm::wfi();
    }
}

#[panic_handler]
fn panic(info: &core::panic::PanicInfo) -> ! {
    report_failure(format_args!("PANIC {info}"));
    debug::exit(debug::EXIT_FAILURE);
    loop {
        cortex_m::asm::wfi();
    }
}

#[exception]
unsafe fn HardFault(frame: &ExceptionFrame) -> ! {
    report_failure(format_args!(
        "HARDFAULT pc={:#010x} lr={:#010x}",
        frame.pc(),
        frame.lr()
    ));
    debug::exit(debug::EXIT_FAILURE);
    loop {
        cortex_m::asm::wfi();
    }
}
