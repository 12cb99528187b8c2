//! Bare-metal run of the cdock flight software on a Cortex-M (QEMU `mps2-an386`, Cortex-M4F,
//! or `mps2-an500`, Cortex-M7): for every frame of a sequence recorded from a host run of
//! the hybrid docking (embedded in the image, see `protocol`), the PTSMC step and the
//! allocation of its command by the no_std active-set allocator, called in order on
//! contiguous control steps as the simulation calls them ([`cdock_core::onboard`]),
//! with the allocator started cold at the first frame of each window.
//!
//! No heap: the on-board state ([`OnboardState`]: controller, allocator, potential rules)
//! is built in place in a static ([`cortex_m::singleton!`], [`OnboardState::init_in`]),
//! never on the stack. Reports go to the host over semihosting (`protocol`): each step's
//! outputs as f64 bit patterns with the SysTick ticks of the controller step and of the
//! allocation, the size of the state and the stack peak of each phase, then `END`.
//! Any failure (an error, a panic, a hard fault, a stack that reached the end of its
//! region) prints a line naming it and exits QEMU with a failure status.
//!
//! Counting: under QEMU's `-icount shift=0` every instruction advances virtual time by
//! 1 ns and SysTick, on the 25 MHz core clock of these boards, ticks once per 40
//! instructions; the firmware calibrates ticks per instruction with a delay loop of known
//! length ([`cortex_m::asm::delay`]) and reports it.
//!
//! Fault injection for the runner's self-test (semihosting command line, QEMU `-append`):
//! `fault=panic`, `fault=hardfault`, `fault=overflow` (a recursion 256 bytes past the end of the
//! stack region), `fault=hang` (never ends: the runner's time limit must stop it).

#![no_std]
#![no_main]

// Shared with the host runner: each side uses a part of it.
#[allow(dead_code)]
mod protocol;

use core::fmt;
use core::hint::black_box;

use core::mem::{MaybeUninit, size_of};

use cdock_core::allocation::{ActiveSetAllocator, Allocation, Allocator as _};
use cdock_core::constants::MU_EARTH_M3_S2;
use cdock_core::control::{ControlInput, ControlOutput, Controller as _, Ptsmc};
use cdock_core::demo::{demo_allocated_controller, demo_allocator_config, demo_potential_rules};
use cdock_core::onboard::{OnboardState, PotentialRules, allocate_command};
use cortex_m::peripheral::SYST;
use cortex_m::peripheral::syst::SystClkSource;
use cortex_m_rt::{ExceptionFrame, entry, exception};
use cortex_m_semihosting::{debug, hprintln};

use protocol::{StepReport, allocation_values, control_values, frames, header, write_step};

/// The recorded inputs (`build.rs`).
static INPUTS: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/inputs.bin"));

/// SysTick is a 24-bit down-counter.
const SYST_MASK: u32 = 0x00FF_FFFF;

/// Iterations of the calibration loop (2 instructions each).
const CALIBRATION_LOOPS: u32 = 20_000_000;

/// What can stop the run.
enum Failure {
    Inputs(protocol::ProtocolError),
    Core(cdock_core::Error),
    Orbit(cdock_core::orbit::OrbitError),
    NoPeripherals,
    AllocatorTaken,
    StackOverflow,
    Report,
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Inputs(e) => write!(f, "{e}"),
            Self::Core(e) => write!(f, "cdock-core: {e}"),
            Self::Orbit(e) => write!(f, "input state: {e}"),
            Self::NoPeripherals => write!(f, "core peripherals already taken"),
            Self::AllocatorTaken => write!(f, "on-board state static already taken"),
            Self::StackOverflow => write!(
                f,
                "stack overflow: the stack came within {} bytes of the end of its region ({} bytes)",
                STACK_GUARD_BYTES,
                cortex_m_stack::stack_size()
            ),
            Self::Report => write!(f, "report line too long"),
        }
    }
}

impl From<cdock_core::Error> for Failure {
    fn from(e: cdock_core::Error) -> Self {
        Self::Core(e)
    }
}

/// A line assembled on the stack and written with one semihosting call.
struct Line {
    buf: [u8; 2048],
    len: usize,
}

impl Line {
    fn new() -> Self {
        Self {
            buf: [0; 2048],
            len: 0,
        }
    }

    fn as_str(&self) -> &str {
        self.buf
            .get(..self.len)
            .and_then(|b| core::str::from_utf8(b).ok())
            .unwrap_or("")
    }
}

impl fmt::Write for Line {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let end = self.len + s.len();
        self.buf
            .get_mut(self.len..end)
            .ok_or(fmt::Error)?
            .copy_from_slice(s.as_bytes());
        self.len = end;
        Ok(())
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

fn run() -> Result<(), Failure> {
    let mut cmdline_buf = [0_u8; 256];
    let cmdline = command_line(&mut cmdline_buf);
    let fault = cmdline
        .split(' ')
        .find_map(|w| w.strip_prefix("fault="))
        .unwrap_or("");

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

    let h = header(INPUTS).map_err(Failure::Inputs)?;
    cortex_m_stack::repaint_stack();
    let state = set_up(h.voltage_max_v)?;
    let (setup_stack, overflow) = stack_used();
    if overflow {
        return Err(Failure::StackOverflow);
    }
    hprintln!(
        "STATE bytes={} controller={} allocator={}",
        size_of::<OnboardState>(),
        size_of::<Ptsmc>(),
        size_of::<ActiveSetAllocator>()
    );
    let (rules, mu) = (*state.rules(), state.mu_m3_s2());

    let mut window = None;
    let mut steps_stack = 0_u32;
    let mut count = 0_u32;
    for frame in frames(INPUTS) {
        if window != Some(frame.window) {
            // A window starts cold (no warm start from the previous window), in place:
            // a fresh allocator would be built on the stack first.
            state.allocator_mut().reset_warm_start();
            window = Some(frame.window);
        }
        let input = frame.input().map_err(Failure::Orbit)?;
        cortex_m_stack::repaint_stack();
        let used = step(state, &rules, mu, &frame, &input)?;
        steps_stack = steps_stack.max(used);
        count += 1;
    }
    hprintln!(
        "STACK region={} setup_peak={} steps_peak={}",
        cortex_m_stack::stack_size(),
        setup_stack,
        steps_stack
    );
    hprintln!("END frames={} expected={}", count, h.frames);
    Ok(())
}

/// One control step of `frame` (the controller step and the allocation, each timed by
/// SysTick), its report printed; the stack used from the last repaint to the end of the
/// allocation, bytes. Out of line, with the report assembled in [`print_step`] after the
/// stack was read, so that the loop's frame stays small.
#[inline(never)]
fn step(
    state: &mut OnboardState,
    rules: &PotentialRules,
    mu: f64,
    frame: &protocol::Frame,
    input: &ControlInput,
) -> Result<u32, Failure> {
    let t0 = SYST::get_current();
    let command = black_box(state.controller_mut()).step(black_box(input));
    let command = black_box(command).map_err(cdock_core::Error::from)?;
    let t1 = SYST::get_current();
    let allocation = allocate_command(
        black_box(state.allocator_mut()),
        black_box(rules),
        mu,
        black_box(input),
        black_box(&command),
    );
    let allocation = black_box(allocation).map_err(cdock_core::Error::from)?;
    let t2 = SYST::get_current();

    let (used, overflow) = stack_used();
    if overflow {
        return Err(Failure::StackOverflow);
    }
    print_step(
        frame,
        ticks_between(t0, t1),
        ticks_between(t1, t2),
        &command,
        &allocation,
    )?;
    Ok(used)
}

/// The on-board state, built in place in its static: the stack holds the arguments, not
/// the state (the set-up phase's stack peak shows it).
#[inline(never)]
fn set_up(voltage_max_v: f64) -> Result<&'static mut OnboardState, Failure> {
    let controller = demo_allocated_controller()?;
    let rules = demo_potential_rules();
    let config = demo_allocator_config(voltage_max_v)?;
    let slot: &'static mut MaybeUninit<OnboardState> =
        cortex_m::singleton!(: MaybeUninit<OnboardState> = MaybeUninit::uninit())
            .ok_or(Failure::AllocatorTaken)?;
    OnboardState::init_in(slot, controller, &config, rules, MU_EARTH_M3_S2)
        .map_err(|e| Failure::Core(e.into()))
}

/// One step's report line, assembled in this frame (not in the steps' caller, whose frame
/// the steps' stack peak includes) and written with one semihosting call.
#[inline(never)]
fn print_step(
    frame: &protocol::Frame,
    control_ticks: u32,
    allocation_ticks: u32,
    command: &ControlOutput,
    allocation: &Allocation,
) -> Result<(), Failure> {
    let report = StepReport {
        window: frame.window,
        step: frame.step,
        control_ticks,
        allocation_ticks,
        control: control_values(command),
        allocation: allocation_values(allocation),
    };
    let mut line = Line::new();
    write_step(&mut line, &report).map_err(|_| Failure::Report)?;
    cortex_m_semihosting::hprint!("{}", line.as_str());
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

#[entry]
fn main() -> ! {
    match run() {
        Ok(()) => debug::exit(debug::EXIT_SUCCESS),
        Err(e) => {
            report_failure(format_args!("FAILURE {e}"));
            debug::exit(debug::EXIT_FAILURE);
        }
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
