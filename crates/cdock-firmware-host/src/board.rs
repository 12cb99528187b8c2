//! The emulated boards: building the image, running it in QEMU with a time limit, reading
//! its report, and the image sizes.

use std::io::Read as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use object::{Object as _, ObjectSection as _, SectionFlags};

use crate::protocol::{Step, parse_line, parse_step, parse_work};

/// One emulated board and how to build for it.
pub struct Board {
    /// Short name.
    pub name: &'static str,
    /// QEMU machine.
    pub machine: &'static str,
    /// QEMU CPU.
    pub cpu: &'static str,
    /// rustc flags beyond the linker script (the image and the static library).
    pub rustflags: &'static str,
    /// arm-none-eabi-gcc flags of the C program (beyond the `cc` crate's
    /// `-mthumb -mfloat-abi=hard -march=armv7e-m`).
    pub cflags: &'static str,
    /// Expected CPUID part number (0xC24 Cortex-M4, 0xC27 Cortex-M7).
    pub part: u32,
    /// Typical clock of a part with this core, Hz (for the time per step).
    pub clock_hz: f64,
}

/// The Cortex-M4F (single-precision FPU: f64 in software) and the Cortex-M7
/// (double-precision FPU, FPv5-D16).
pub const BOARDS: [Board; 2] = [
    Board {
        name: "M4F (mps2-an386)",
        machine: "mps2-an386",
        cpu: "cortex-m4",
        rustflags: "-C target-cpu=cortex-m4",
        cflags: "-mcpu=cortex-m4 -mfpu=fpv4-sp-d16",
        part: 0xC24,
        clock_hz: 168e6,
    },
    Board {
        name: "M7 (mps2-an500)",
        machine: "mps2-an500",
        cpu: "cortex-m7",
        // LLVM's cortex-m7 has the FPv5-D16 double-precision unit (`fp-armv8d16`): adding
        // `-C target-feature=+fp-armv8d16` gives the same instruction counts to one
        // SysTick tick, and rustc warns that it is an unstable feature.
        rustflags: "-C target-cpu=cortex-m7",
        cflags: "-mcpu=cortex-m7 -mfpu=fpv5-d16",
        part: 0xC27,
        clock_hz: 600e6,
    },
];

/// The version line of `qemu-system-arm`, or an error naming the package.
pub fn qemu_version() -> Result<String, String> {
    let missing = |e: String| {
        format!(
            "qemu-system-arm is needed to run the firmware ({e}): install the Debian package qemu-system-arm (apt-get install -y qemu-system-arm)"
        )
    };
    let out = Command::new("qemu-system-arm")
        .arg("--version")
        .output()
        .map_err(|e| missing(e.to_string()))?;
    if !out.status.success() {
        return Err(missing(format!("--version exited with {}", out.status)));
    }
    Ok(String::from_utf8_lossy(&out.stdout)
        .lines()
        .next()
        .unwrap_or("")
        .to_string())
}

/// The C cross compiler of the boards' program (`cc` crate's default for
/// `thumbv7em-none-eabihf`).
pub const C_COMPILER: &str = "arm-none-eabi-gcc";

/// The version line of [`C_COMPILER`], or an error naming the package.
pub fn c_compiler_version() -> Result<String, String> {
    let missing = |e: String| {
        format!(
            "{C_COMPILER} is needed to build the boards' C program ({e}): install the Debian package gcc-arm-none-eabi (apt-get install -y --no-install-recommends gcc-arm-none-eabi)"
        )
    };
    let out = Command::new(C_COMPILER)
        .arg("--version")
        .output()
        .map_err(|e| missing(e.to_string()))?;
    if !out.status.success() {
        return Err(missing(format!("--version exited with {}", out.status)));
    }
    Ok(String::from_utf8_lossy(&out.stdout)
        .lines()
        .next()
        .unwrap_or("")
        .to_string())
}

/// How a QEMU run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Exit status 0 and the `END` line with every frame reported.
    Completed,
    /// A failure status or a missing `END`: the firmware's message if it printed one.
    Failed {
        /// The failure line (`FAILURE`, `PANIC`, `HARDFAULT`) or what was wrong.
        message: String,
        /// QEMU's exit status.
        status: String,
    },
    /// Killed at the time limit, s.
    Timeout(u64),
}

impl Outcome {
    /// In words.
    pub fn describe(&self) -> String {
        match self {
            Self::Completed => "completed".into(),
            Self::Failed { message, status } => format!("failed ({status}): {message}"),
            Self::Timeout(s) => format!("emulator timeout: killed after {s} s"),
        }
    }
}

/// What the firmware printed.
#[derive(Debug, Clone, Default)]
pub struct Report {
    /// All lines.
    pub lines: Vec<String>,
    /// The `S` lines, each with the ticks and stack of the `T` line before it.
    pub steps: Vec<Step>,
    /// The `A` lines (the allocation sample's `cdock_allocate` calls: `window` is the
    /// layout, `step` the input's index), each with the ticks and stack of the `T` line
    /// before it.
    pub allocations: Vec<Step>,
    /// The search counters of each allocation (`W` lines; the host reference only): layout,
    /// index, counters in the order of `protocol::WORK_COUNTERS`.
    pub work: Vec<(u32, u32, [u64; 10])>,
    /// The `ALLOCATED` line: allocations reported and expected.
    pub allocated: Option<(u64, u64)>,
    /// The ticks and stack of each `cdock_init` (`INIT` lines).
    pub inits: Vec<(u32, u32)>,
    /// The bytes of the program's `CDOCK_CONFIG`, hex (`CONFIG` line).
    pub config_hex: Option<String>,
    /// The bytes of each of the program's `CDOCK_LAYOUTS`, hex (`LAYOUT` lines), in order.
    pub layouts_hex: Vec<String>,
    /// CPUID register.
    pub cpuid: Option<u32>,
    /// Calibration: instructions and ticks.
    pub calibration: Option<(f64, f64)>,
    /// Peak stack of the control steps (`cdock_step`), bytes.
    pub stack_steps: u64,
    /// Peak stack of the set-up (`cdock_init`, the state built in place in the
    /// workspace), bytes.
    pub stack_setup: u64,
    /// Peak stack of the sample's allocations (`cdock_allocate`), bytes.
    pub stack_allocations: u64,
    /// Bytes of the workspace the state occupies (`cdock_state_size()` on the board).
    pub state_bytes: u64,
    /// Bytes of the workspace the program gives the library (`CDOCK_WORKSPACE_SIZE`).
    pub workspace_bytes: u64,
    /// Size of the stack region, bytes.
    pub stack_region: u64,
}

fn field(line: &str, key: &str) -> Option<u64> {
    line.split(' ')
        .find_map(|w| w.strip_prefix(key)?.strip_prefix('='))
        .and_then(|v| v.parse().ok())
}

impl Report {
    fn parse(text: &str) -> Self {
        let mut r = Self::default();
        let mut pending = (0_u32, 0_u32);
        let small = |x: Option<u64>| x.and_then(|v| u32::try_from(v).ok()).unwrap_or(0);
        for line in text.lines() {
            let line = line.trim_end();
            if let Some(mut s) = parse_step(line) {
                (s.ticks, s.stack) = pending;
                pending = (0, 0);
                r.steps.push(s);
            } else if let Some(mut s) = parse_line('A', line) {
                (s.ticks, s.stack) = pending;
                pending = (0, 0);
                r.allocations.push(s);
            } else if let Some(w) = parse_work(line) {
                r.work.push(w);
            } else if line.starts_with("ALLOCATED ") {
                r.allocated = field(line, "count").zip(field(line, "expected"));
            } else if let Some(rest) = line.strip_prefix("LAYOUT ") {
                if let Some((_, hex)) = rest.split_once(' ') {
                    r.layouts_hex.push(hex.to_owned());
                }
            } else if line.starts_with("T ") {
                pending = (small(field(line, "ticks")), small(field(line, "stack")));
            } else if line.starts_with("INIT ") {
                r.inits
                    .push((small(field(line, "ticks")), small(field(line, "stack"))));
            } else if let Some(hex) = line.strip_prefix("CONFIG ") {
                r.config_hex = Some(hex.to_owned());
            } else if let Some(hex) = line.strip_prefix("BOARD cpuid=0x") {
                r.cpuid = u32::from_str_radix(hex, 16).ok();
            } else if line.starts_with("CALIBRATION") {
                if let (Some(i), Some(t)) = (field(line, "instructions"), field(line, "ticks")) {
                    r.calibration = Some((i as f64, t as f64));
                }
            } else if line.starts_with("STATE") {
                r.state_bytes = field(line, "bytes").unwrap_or(0);
                r.workspace_bytes = field(line, "workspace").unwrap_or(0);
            } else if line.starts_with("STACK") {
                r.stack_steps = field(line, "steps_peak").unwrap_or(0);
                r.stack_setup = field(line, "setup_peak").unwrap_or(0);
                r.stack_allocations = field(line, "allocations_peak").unwrap_or(0);
                r.stack_region = field(line, "region").unwrap_or(0);
            }
            r.lines.push(line.to_string());
        }
        r
    }

    /// The reports of the parts of one image's run (`part=K/N`, part 0 first) as one: part
    /// 0's, with every part's allocations in the sample's order (layout, then index), their
    /// counts summed and the stack peak of the allocations the largest; `None` unless every
    /// part compiled the same configuration and layouts and calibrated the same clock.
    pub fn join(parts: Vec<Self>) -> Option<Self> {
        let mut it = parts.into_iter();
        let mut r = it.next()?;
        for p in it {
            if p.config_hex != r.config_hex
                || p.layouts_hex != r.layouts_hex
                || p.calibration != r.calibration
            {
                return None;
            }
            r.allocations.extend(p.allocations);
            r.stack_allocations = r.stack_allocations.max(p.stack_allocations);
            r.allocated = match (r.allocated, p.allocated) {
                (Some((a, b)), Some((c, d))) => Some((a + c, b + d)),
                _ => None,
            };
        }
        r.allocations.sort_by_key(|s| (s.window, s.step));
        Some(r)
    }

    /// The last `n` lines (step lines shortened).
    pub fn tail(&self, n: usize) -> String {
        let skip = self.lines.len().saturating_sub(n);
        self.lines
            .iter()
            .skip(skip)
            .map(|l| {
                if l.len() > 120 {
                    format!("{}...", l.get(..120).unwrap_or(l))
                } else {
                    l.clone()
                }
            })
            .collect::<Vec<_>>()
            .join("\n")
    }

    /// Instructions per SysTick tick, from the calibration loop (NaN without one).
    pub fn instructions_per_tick(&self) -> f64 {
        self.calibration.map_or(f64::NAN, |(i, t)| i / t)
    }

    /// Instructions of each `cdock_step` (the controller step and the allocation).
    pub fn step_instructions(&self) -> Vec<f64> {
        let k = self.instructions_per_tick();
        self.steps.iter().map(|s| f64::from(s.ticks) * k).collect()
    }

    /// Instructions of each `cdock_allocate` of the sample.
    pub fn allocation_instructions(&self) -> Vec<f64> {
        let k = self.instructions_per_tick();
        self.allocations
            .iter()
            .map(|s| f64::from(s.ticks) * k)
            .collect()
    }

    /// Instructions of each `cdock_init`.
    pub fn init_instructions(&self) -> Vec<f64> {
        let k = self.instructions_per_tick();
        self.inits.iter().map(|(t, _)| f64::from(*t) * k).collect()
    }

    fn failure(&self) -> Option<String> {
        self.lines
            .iter()
            .find(|l| {
                ["FAILURE", "PANIC", "HARDFAULT", "qemu: fatal"]
                    .iter()
                    .any(|p| l.starts_with(p))
            })
            .cloned()
    }

    fn completed(&self) -> bool {
        self.lines.iter().any(|l| {
            matches!(
                (field(l, "frames"), field(l, "expected")),
                (Some(a), Some(b)) if l.starts_with("END") && a == b && a as usize == self.steps.len()
            )
        })
    }
}

/// A run's outcome, report and wall time.
pub struct BoardRun {
    /// How it ended.
    pub outcome: Outcome,
    /// What it printed.
    pub report: Report,
    /// Wall-clock seconds of the emulation.
    pub seconds: f64,
}

/// Runs a cargo `command` for the board `board` without the caller's target settings
/// (`CARGO_TARGET_DIR`, `CARGO_BUILD_TARGET`); `what` names it in errors, `hint` says what
/// a failure usually means.
fn run_cargo(mut command: Command, board: &str, what: &str, hint: &str) -> Result<(), String> {
    let status = command
        .env_remove("CARGO_TARGET_DIR")
        .env_remove("CARGO_BUILD_TARGET")
        .status()
        .map_err(|e| format!("{board}: {what}: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{board}: {what} failed ({status}); {hint}"))
    }
}

impl Board {
    /// Builds the board's static library of `crates/cdock-onboard` into
    /// `dir/<machine>/onboard` (`cargo rustc --crate-type staticlib`, so that fat LTO
    /// applies as in the image's own profile) and returns its path.
    fn build_library(&self, root: &Path, dir: &Path) -> Result<PathBuf, String> {
        let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
        let target_dir = dir.join(self.machine).join("onboard");
        let mut command = Command::new(cargo);
        command
            .current_dir(root)
            .args([
                "rustc",
                "--release",
                "--locked",
                "-p",
                "cdock-onboard",
                "--lib",
            ])
            .args(["--crate-type", "staticlib", "--no-default-features"])
            .args(["--features", "libm", "--target", "thumbv7em-none-eabihf"])
            .args(["--config", "profile.release.lto=\"fat\""])
            .args(["--config", "profile.release.codegen-units=1"])
            .args(["--config", "profile.release.debug=true"])
            .args(["--config", "profile.release.panic=\"abort\""])
            .arg("--target-dir")
            .arg(&target_dir)
            .env("RUSTFLAGS", self.rustflags);
        run_cargo(
            command,
            self.name,
            "building libcdock_onboard.a (cargo rustc -p cdock-onboard)",
            "is the rustup target thumbv7em-none-eabihf installed?",
        )?;
        Ok(target_dir.join("thumbv7em-none-eabihf/release/libcdock_onboard.a"))
    }

    /// Builds the board's static library and the image with the C program of `program`
    /// (the folder holding `config.h` and `frames.h`) into `dir/<machine>`; returns the
    /// ELF.
    pub fn build(&self, root: &Path, dir: &Path, program: &Path) -> Result<PathBuf, String> {
        let lib = self.build_library(root, dir)?;
        let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
        let target_dir = dir.join(self.machine);
        let crate_dir = root.join("crates/cdock-firmware");
        // From the crate's directory, so that its .cargo/config.toml applies too.
        let mut command = Command::new(cargo);
        command
            .current_dir(&crate_dir)
            .args(["build", "--release", "--locked"])
            .args(["--target", "thumbv7em-none-eabihf", "--target-dir"])
            .arg(&target_dir)
            .env(
                "RUSTFLAGS",
                format!("-C link-arg=-Tlink.x {}", self.rustflags),
            )
            .env("CDOCK_FIRMWARE_PROGRAM", program)
            .env("CDOCK_ONBOARD_LIB", &lib)
            .env("CDOCK_FIRMWARE_CFLAGS", self.cflags);
        run_cargo(
            command,
            self.name,
            "building the firmware (cargo build)",
            &format!("are the rustup target thumbv7em-none-eabihf and {C_COMPILER} installed?"),
        )?;
        Ok(target_dir.join("thumbv7em-none-eabihf/release/cdock-firmware"))
    }

    /// Runs `elf` in QEMU with `append` on the semihosting command line, killed after
    /// `timeout_s` seconds.
    pub fn run(&self, elf: &Path, append: &str, timeout_s: u64) -> Result<BoardRun, String> {
        let mut cmd = Command::new("qemu-system-arm");
        cmd.args(["-machine", self.machine, "-cpu", self.cpu])
            .args(["-nographic", "-monitor", "none", "-serial", "none"])
            .args(["-semihosting-config", "enable=on,target=native"])
            .args(["-icount", "shift=0"])
            .arg("-kernel")
            .arg(elf);
        if !append.is_empty() {
            cmd.args(["-append", append]);
        }
        let mut child = cmd
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| format!("{}: qemu-system-arm: {e}", self.name))?;
        let read = |pipe: Option<Box<dyn std::io::Read + Send>>| {
            std::thread::spawn(move || {
                let mut s = String::new();
                if let Some(mut p) = pipe {
                    let _ = p.read_to_string(&mut s);
                }
                s
            })
        };
        let out = read(child.stdout.take().map(|p| Box::new(p) as _));
        let err = read(child.stderr.take().map(|p| Box::new(p) as _));
        let start = Instant::now();
        let limit = Duration::from_secs(timeout_s);
        let status = loop {
            if let Some(s) = child.try_wait().map_err(|e| e.to_string())? {
                break Some(s);
            }
            if start.elapsed() > limit {
                let _ = child.kill();
                let _ = child.wait();
                break None;
            }
            std::thread::sleep(Duration::from_millis(20));
        };
        let seconds = start.elapsed().as_secs_f64();
        let text = out.join().unwrap_or_default() + &err.join().unwrap_or_default();
        let report = Report::parse(&text);
        let outcome = match status {
            None => Outcome::Timeout(timeout_s),
            Some(s) => match report.failure() {
                Some(message) => Outcome::Failed {
                    message,
                    status: s.to_string(),
                },
                None if s.success() && report.completed() => Outcome::Completed,
                None => Outcome::Failed {
                    message: "no END line with every frame reported".into(),
                    status: s.to_string(),
                },
            },
        };
        Ok(BoardRun {
            outcome,
            report,
            seconds,
        })
    }

    /// Checks that QEMU emulated the core this board stands for.
    pub fn check_cpu(&self, report: &Report) -> Result<(), String> {
        let part = report.cpuid.map(|c| (c >> 4) & 0xFFF);
        if part == Some(self.part) {
            Ok(())
        } else {
            Err(format!(
                "{}: CPUID {:x?} is not part {:#x}",
                self.name, report.cpuid, self.part
            ))
        }
    }
}

/// What the host reference printed: its steps, its allocations of the sample with their
/// search counters, and the bytes of the configuration it used (hex).
pub struct Reference {
    /// One per frame.
    pub steps: Vec<Step>,
    /// One per input of the sample.
    pub allocations: Vec<Step>,
    /// The search counters of each allocation (as [`Report::work`]).
    pub work: Vec<(u32, u32, [u64; 10])>,
    /// The `CONFIG` line.
    pub config_hex: String,
}

/// Builds `crates/cdock-firmware-reference` (the board program's sequence of calls on the
/// host in Rust, cdock-core without std: libm math) into `dir/reference` and runs it on
/// the files `inputs` (configuration, frames, the sample's layouts and demands): the outputs
/// the boards must reproduce bit for bit.
pub fn libm_reference(root: &Path, dir: &Path, inputs: [&Path; 4]) -> Result<Reference, String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let target_dir = dir.join("reference");
    let status = Command::new(cargo)
        .current_dir(root.join("crates/cdock-firmware-reference"))
        .args(["build", "--release", "--locked", "--target-dir"])
        .arg(&target_dir)
        .env_remove("CARGO_TARGET_DIR")
        .env_remove("RUSTFLAGS")
        .status()
        .map_err(|e| format!("cdock-firmware-reference: cargo build: {e}"))?;
    if !status.success() {
        return Err(format!(
            "building cdock-firmware-reference failed ({status})"
        ));
    }
    let out = Command::new(target_dir.join("release/cdock-firmware-reference"))
        .args(inputs)
        .output()
        .map_err(|e| format!("cdock-firmware-reference: {e}"))?;
    let report = Report::parse(&String::from_utf8_lossy(&out.stdout));
    if !out.status.success() || !report.completed() {
        return Err(format!(
            "cdock-firmware-reference failed ({}):\n{}",
            out.status,
            report.tail(5)
        ));
    }
    Ok(Reference {
        steps: report.steps,
        allocations: report.allocations,
        work: report.work,
        config_hex: report.config_hex.unwrap_or_default(),
    })
}

/// Image sizes, bytes.
#[derive(Debug, Clone, Copy)]
pub struct Sizes {
    /// Flash: allocated sections in the code region plus the initial values of `.data`.
    pub flash: u64,
    /// Static RAM: `.data`, `.bss`, `.uninit` (without the stack).
    pub ram: u64,
}

/// RAM starts here on both boards (`crates/cdock-firmware/memory.x`).
const RAM_ORIGIN: u64 = 0x2000_0000;

/// Flash and static RAM of the ELF image, from its allocated sections.
pub fn sizes(elf: &Path) -> Result<Sizes, String> {
    let data = std::fs::read(elf).map_err(|e| format!("{}: {e}", elf.display()))?;
    let file = object::File::parse(&*data).map_err(|e| format!("{}: {e}", elf.display()))?;
    let mut s = Sizes { flash: 0, ram: 0 };
    for sec in file.sections() {
        let alloc = matches!(sec.flags(), SectionFlags::Elf { sh_flags } if sh_flags & u64::from(object::elf::SHF_ALLOC) != 0);
        if !alloc || sec.size() == 0 {
            continue;
        }
        let name = sec.name().unwrap_or("");
        if sec.address() >= RAM_ORIGIN {
            s.ram += sec.size();
            if name == ".data" {
                s.flash += sec.size();
            }
        } else {
            s.flash += sec.size();
        }
    }
    Ok(s)
}
