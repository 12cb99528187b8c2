//! No panic on the step path (issue 23, item 6; README "No panic on the step path"):
//! builds `crates/cdock-nopanic`, a bare-metal program that calls `cdock_init`,
//! `cdock_step`, `cdock_allocate` and `cdock_status_name` with arguments the optimiser
//! cannot see, for thumbv7em-none-eabihf in the boards' profile (release, fat LTO, one codegen unit,
//! panic = abort), and
//!
//! 1. links it with cdock-onboard's link-check panic handler, which calls a symbol defined
//!    nowhere: the link succeeds only when no panic is reachable. That is the check while
//!    the committed list of sites ([`SITES`]) is empty (it is);
//! 2. when that link fails, or while the list holds sites, links it once more with the
//!    symbol defined (feature `listing`) and lists every panic site: a call, in a function
//!    of cdock-core or cdock-onboard, of a function outside them from which the handler is
//!    reachable in the image's call graph (direct `bl` / `b` / `b<c>` / `cbz` branches,
//!    decoded from the Thumb-2 code between the `$t`/`$d` mapping symbols); for core's
//!    panic functions, each check that branches to (or falls into) that call, since the
//!    optimiser merges the calls of one function that pass the same panic location. The
//!    handler keeps the location alive, so different locations stay apart. Each site is
//!    mapped through the DWARF line table to the innermost inlined frame in the
//!    workspace's sources (`file:line:col`, the function), with the function the panic
//!    comes from (`via`: the innermost frame, or the callee);
//! 3. with sites listed, fails when they differ from [`SITES`], printing both and how to
//!    update it. `CDOCK_BLESS=1` writes the file, keeping the reason of every site whose
//!    file, function and `via` are unchanged; a new site gets `TODO`, which fails until it
//!    is replaced by the reason it cannot fire;
//! 4. checks itself: with a panic injected (feature `inject-panic`), the link check must
//!    fail and the listing must find the injected line.
//!
//! Calls through function pointers are not followed (the step path has none: no trait
//! objects, no callbacks); the linked image is LTO-trimmed to what the three functions
//! reach, so every function in it is on their path.

use std::borrow::Cow;
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::process::Command;

use addr2line::gimli;
use object::{Object as _, ObjectSection as _, ObjectSymbol as _, SymbolKind};

/// The committed list of panic sites, relative to the repository root.
pub const SITES: &str = "crates/cdock-nopanic/panic-sites.txt";

/// The symbol cdock-onboard's link-check handler calls (defined only in the listing build).
const ROOT_SYMBOL: &str = "cdock_onboard_panic_is_reachable";

/// The crates whose functions hold the sites (the rest is where panics come from).
/// (cdock_nopanic: the self-test's injected panic.)
const OURS: [&str; 3] = ["cdock_core", "cdock_onboard", "cdock_nopanic"];

/// One panic site.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub struct Site {
    /// `path:line:col` in the workspace (path relative to the root).
    pub at: String,
    /// The function of the workspace the line is in (inlined or not), without hash.
    pub function: String,
    /// Where the panic comes from: the innermost inlined function (`nalgebra::...`,
    /// `core::...`) or the called function.
    pub via: String,
}

impl Site {
    fn key(&self) -> String {
        format!("{} | {} | {}", self.at, self.function, self.via)
    }
    /// The key without the line and column (used to carry reasons over when lines move).
    fn loose_key(&self) -> String {
        let file = self.at.split(':').next().unwrap_or("");
        format!("{file} | {} | {}", self.function, self.via)
    }
}

/// Runs the check (see the module doc), then its self-test; prints the outcome.
pub fn check(root: &Path) -> Result<(), String> {
    let start = std::time::Instant::now();
    println!(
        "== no panic on the step path (crates/cdock-nopanic: cdock_init, cdock_step, cdock_allocate, cdock_status_name; thumbv7em-none-eabihf, release, fat LTO, codegen-units 1, panic = abort)"
    );
    let committed = read_committed(&root.join(SITES))?;
    let bless = std::env::var_os("CDOCK_BLESS").is_some_and(|v| v == "1");
    if committed.is_empty() && !bless {
        match build(root, "link-check")? {
            Ok(elf) => {
                let (functions, ours, step_bytes) = image_summary(&elf)?;
                println!(
                    "link check: linked with a panic handler that calls the undefined symbol {ROOT_SYMBOL}: no panic is reachable ({functions} functions, {ours} of cdock-core and cdock-onboard, cdock_step {step_bytes} B)"
                );
            }
            Err(stderr) => {
                let sites = list(root, "listing").unwrap_or_default();
                print_sites(&sites, &HashMap::new());
                return Err(format!(
                    "a panic is reachable from the C interface: the link check failed ({}); {} site(s) listed above. Remove them (a `get`, an iterator, a loop bound the optimiser can prove), or, when one cannot be removed, list it with the reason it cannot fire: CDOCK_BLESS=1 cargo run --release -p cdock-firmware-host -- --panics (writes {SITES}; then replace each TODO by the reason, and say it in the README's \"No panic on the step path\")",
                    stderr.trim(),
                    sites.len()
                ));
            }
        }
    } else {
        compare_listing(root, &committed, bless)?;
    }
    self_test(root)?;
    println!("panic check: {:.1} s", start.elapsed().as_secs_f64());
    Ok(())
}

/// The check must catch a panic: with one injected (feature `inject-panic` of the check
/// program: an index out of range on a marked line of its `src/main.rs`), the link check
/// must fail and the listing must give exactly that line.
fn self_test(root: &Path) -> Result<(), String> {
    if build(root, "link-check,inject-panic")?.is_ok() {
        return Err("self-test: the link check linked an image with an injected panic".into());
    }
    let sites = list(root, "listing,inject-panic")?;
    let main = root.join("crates/cdock-nopanic/src/main.rs");
    let text = std::fs::read_to_string(&main).map_err(|e| format!("{}: {e}", main.display()))?;
    let line = text
        .lines()
        .position(|l| l.contains("// INJECTED PANIC"))
        .map(|i| i + 1)
        .ok_or("self-test: no INJECTED PANIC line in crates/cdock-nopanic/src/main.rs")?;
    let want = format!("crates/cdock-nopanic/src/main.rs:{line}:");
    match &sites[..] {
        [s] if s.at.starts_with(&want) => {
            println!(
                "self-test: an injected panic fails the link check, and the listing finds it at {} ({})",
                s.at, s.via
            );
            Ok(())
        }
        _ => Err(format!(
            "self-test: with a panic injected at {want}, the listing found {} site(s): {:?}",
            sites.len(),
            sites.iter().map(Site::key).collect::<Vec<_>>()
        )),
    }
}

/// The number of functions of the image, those of cdock-core and cdock-onboard, and the
/// size of `cdock_step` (bytes): that the check saw the library's code.
fn image_summary(elf: &Path) -> Result<(usize, usize, u64), String> {
    let data = std::fs::read(elf).map_err(|e| format!("{}: {e}", elf.display()))?;
    let file = object::File::parse(&*data).map_err(|e| format!("{}: {e}", elf.display()))?;
    let mut functions = 0;
    let mut ours = 0;
    let mut step = 0;
    for sym in file.symbols() {
        if sym.kind() != SymbolKind::Text || sym.size() == 0 {
            continue;
        }
        let name = addr2line::demangle_auto(Cow::from(sym.name().unwrap_or("")), None);
        functions += 1;
        if is_ours(&name) {
            ours += 1;
        }
        if name == "cdock_step" {
            step = sym.size();
        }
    }
    if ours == 0 || step == 0 {
        return Err(format!(
            "{}: the image holds no code of cdock-core or no cdock_step: the check would see nothing",
            elf.display()
        ));
    }
    Ok((functions, ours, step))
}

/// The listing build's sites against the committed list (and, with `bless`, the list
/// written anew).
fn compare_listing(root: &Path, committed: &[(Site, String)], bless: bool) -> Result<(), String> {
    let sites = list(root, "listing")?;
    let reasons: HashMap<String, String> = committed
        .iter()
        .map(|(s, why)| (s.key(), why.clone()))
        .collect();
    if bless {
        let loose: HashMap<String, String> = committed
            .iter()
            .map(|(s, why)| (s.loose_key(), why.clone()))
            .collect();
        let rows: Vec<(Site, String)> = sites
            .iter()
            .map(|s| {
                let why = reasons
                    .get(&s.key())
                    .or_else(|| loose.get(&s.loose_key()))
                    .cloned()
                    .unwrap_or_else(|| "TODO".into());
                (s.clone(), why)
            })
            .collect();
        write_committed(&root.join(SITES), &rows)?;
        println!("CDOCK_BLESS=1: wrote {} site(s) to {SITES}", rows.len());
    }
    let committed = read_committed(&root.join(SITES))?;
    let reasons: HashMap<String, String> = committed
        .iter()
        .map(|(s, why)| (s.key(), why.clone()))
        .collect();
    print_sites(&sites, &reasons);
    let mut want: Vec<String> = committed.iter().map(|(s, _)| s.key()).collect();
    let mut got: Vec<String> = sites.iter().map(Site::key).collect();
    want.sort();
    got.sort();
    if want != got {
        let mut msg = format!(
            "the panic sites differ from {SITES} ({} listed, {} found)",
            want.len(),
            got.len()
        );
        for k in got.iter().filter(|k| !want.contains(k)) {
            msg.push_str(&format!("\n  new:  {k}"));
        }
        for k in want.iter().filter(|k| !got.contains(k)) {
            msg.push_str(&format!("\n  gone: {k}"));
        }
        msg.push_str(
            "\nA new site: remove it (a `get`, an iterator, a loop bound the optimiser can prove), or state why it cannot fire. Update the list with CDOCK_BLESS=1 cargo run --release -p cdock-firmware-host -- --panics (reasons of sites whose file, function and origin are unchanged are kept; new ones read TODO and fail until filled in), and the README's \"No panic on the step path\". With the list empty (the file removed), the link check alone decides.",
        );
        return Err(msg);
    }
    if let Some((s, _)) = committed.iter().find(|(_, why)| why.trim() == "TODO") {
        return Err(format!(
            "{SITES}: the site {} has no reason yet (TODO): state why it cannot fire",
            s.key()
        ));
    }
    println!(
        "{} panic site(s), each listed in {SITES} with the reason it cannot fire",
        sites.len()
    );
    Ok(())
}

fn print_sites(sites: &[Site], reasons: &HashMap<String, String>) {
    println!(
        "panic sites reachable from the C interface: {} (file:line:col | function | origin | why it cannot fire)",
        sites.len()
    );
    for s in sites {
        let why = reasons.get(&s.key()).map_or("(not in the list)", |w| w);
        println!("  {} | {why}", s.key());
    }
}

/// Builds the check program with `feature`; `Ok(Ok(elf))` when it links, `Ok(Err(stderr))`
/// when the link check's symbol is undefined, `Err` for any other failure.
fn build(root: &Path, feature: &str) -> Result<Result<PathBuf, String>, String> {
    let dir = root.join("crates/cdock-nopanic");
    let target_dir = root.join("target/nopanic");
    let out = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
        .current_dir(&dir)
        .args(["build", "--release", "--locked", "--quiet"])
        .args(["--target", "thumbv7em-none-eabihf", "--features", feature])
        .arg("--target-dir")
        .arg(&target_dir)
        .output()
        .map_err(|e| format!("cargo build in {}: {e}", dir.display()))?;
    if out.status.success() {
        return Ok(Ok(
            target_dir.join("thumbv7em-none-eabihf/release/cdock-nopanic")
        ));
    }
    let stderr = String::from_utf8_lossy(&out.stderr);
    let undefined = format!("undefined symbol: {ROOT_SYMBOL}");
    if feature.starts_with("link-check") && stderr.contains(&undefined) {
        let referenced: Vec<&str> = stderr
            .lines()
            .filter(|l| l.contains(&undefined) || l.contains(">>>"))
            .map(str::trim)
            .collect();
        return Ok(Err(referenced.join(" ")));
    }
    Err(format!(
        "cargo build --features {feature} in {} failed:\n{stderr}",
        dir.display()
    ))
}

/// The panic sites of the listing build with `features`, sorted.
pub fn list(root: &Path, features: &str) -> Result<Vec<Site>, String> {
    let elf = build(root, features)?.map_err(|e| e.to_string())?;
    let data = std::fs::read(&elf).map_err(|e| format!("{}: {e}", elf.display()))?;
    let root = root
        .canonicalize()
        .map_err(|e| format!("{}: {e}", root.display()))?;
    sites(&data, &root).map_err(|e| format!("{}: {e}", elf.display()))
}

/// A function of the image.
struct Function {
    name: String,
    start: u64,
    end: u64,
}

/// A direct branch: its address, the function it is in and the function it goes to.
struct Call {
    at: u64,
    from: usize,
    to: usize,
}

/// The sites of the ELF `data` (see the module doc); `root` is the workspace's path.
pub fn sites(data: &[u8], root: &Path) -> Result<Vec<Site>, String> {
    let file = object::File::parse(data).map_err(|e| e.to_string())?;
    let mut functions: Vec<Function> = Vec::new();
    // Data ranges inside code: from a `$d` mapping symbol to the next `$t`.
    let mut marks: Vec<(u64, bool)> = Vec::new();
    for sym in file.symbols() {
        let name = sym.name().unwrap_or("");
        if name == "$d" || name.starts_with("$d.") {
            marks.push((sym.address(), true));
        } else if name == "$t" || name.starts_with("$t.") {
            marks.push((sym.address(), false));
        } else if sym.kind() == SymbolKind::Text && sym.size() > 0 {
            let start = sym.address() & !1;
            functions.push(Function {
                name: addr2line::demangle_auto(Cow::from(name), None).into_owned(),
                start,
                end: start + sym.size(),
            });
        }
    }
    functions.sort_by_key(|f| f.start);
    functions.dedup_by_key(|f| f.start);
    marks.sort_unstable();
    let find = |addr: u64| -> Option<usize> {
        let i = functions.partition_point(|f| f.start <= addr);
        i.checked_sub(1).filter(|&i| addr < functions[i].end)
    };

    let mut code_of: Vec<Vec<(u64, Flow)>> = Vec::new();
    let mut calls = Vec::new();
    for (from, f) in functions.iter().enumerate() {
        let section = file.sections().find(|s| {
            s.kind() == object::SectionKind::Text
                && s.address() <= f.start
                && f.end <= s.address() + s.size()
        });
        let insns = match section {
            Some(section) => {
                let code = section.data().map_err(|e| e.to_string())?;
                decode(code, section.address(), f.start, f.end, &marks)
            }
            None => Vec::new(),
        };
        for &(at, flow) in &insns {
            if let Flow::Branch { target, .. } = flow {
                if let Some(to) = find(target).filter(|&to| to != from) {
                    calls.push(Call { at, from, to });
                }
            }
        }
        code_of.push(insns);
    }
    // Without a call, the optimiser drops the function: no panic is reachable.
    let Some(root_fn) = functions.iter().position(|f| f.name == ROOT_SYMBOL) else {
        return Ok(Vec::new());
    };
    // The functions from which the handler is reachable.
    let mut callers: HashMap<usize, Vec<usize>> = HashMap::new();
    for c in &calls {
        callers.entry(c.to).or_default().push(c.from);
    }
    let mut reach = HashSet::from([root_fn]);
    let mut todo = vec![root_fn];
    while let Some(f) = todo.pop() {
        for &c in callers.get(&f).map_or(&[][..], Vec::as_slice) {
            if reach.insert(c) {
                todo.push(c);
            }
        }
    }
    let ours = |f: usize| is_ours(&functions[f].name);

    let sections = dwarf_sections(&file);
    let endian = if file.is_little_endian() {
        gimli::RunTimeEndian::Little
    } else {
        gimli::RunTimeEndian::Big
    };
    let dwarf = gimli::Dwarf::load(|id| -> Result<_, String> {
        let data = sections.get(id.name()).map_or(&[][..], |d| d);
        Ok(gimli::EndianSlice::new(data, endian))
    })?;
    let ctx = addr2line::Context::from_dwarf(dwarf).map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    for c in calls
        .iter()
        .filter(|c| ours(c.from) && !ours(c.to) && reach.contains(&c.to))
    {
        let callee = &functions[c.to].name;
        // A panic function's call is reached from the checks that branch to it; any other
        // function that can panic (a sort, an out-of-line nalgebra product) is the site.
        let at = if is_panic_function(callee) {
            entries(&code_of[c.from], c.at, &|t| find(t) == Some(c.to))
        } else {
            vec![c.at]
        };
        for at in at {
            out.push(site(&ctx, at, callee, root)?);
        }
    }
    out.sort();
    out.dedup();
    Ok(out)
}

/// The instructions that lead to the panic call at `at` in a function's code `insns`: the
/// call's block is the run of plain instructions before it (the panic's arguments); the
/// branches into that block and, when the instruction before the block does not leave,
/// that instruction (the check falls through into the panic). The optimiser merges the
/// calls of sites with the same panic location into one block whose line is 0, while each
/// site's branch keeps its own line. `panics(target)` tells a call of a panic function.
fn entries(insns: &[(u64, Flow)], at: u64, panics: &dyn Fn(u64) -> bool) -> Vec<u64> {
    let Some(k) = insns.iter().position(|&(a, _)| a == at) else {
        return vec![at];
    };
    let mut first = k;
    while first > 0 && insns[first - 1].1 == Flow::Other {
        first -= 1;
    }
    let block = insns[first].0..=at;
    let mut out: Vec<u64> = insns
        .iter()
        .filter(|(_, flow)| {
            matches!(flow, Flow::Branch { target, call: false, .. } if block.contains(target))
        })
        .map(|&(a, _)| a)
        .collect();
    if let Some(&(before, flow)) = first.checked_sub(1).and_then(|i| insns.get(i)) {
        let falls_through = match flow {
            Flow::Branch {
                target, call: true, ..
            } => !panics(target),
            Flow::Branch { conditional, .. } => conditional,
            Flow::Leaves => false,
            Flow::Other => true,
        };
        if falls_through {
            out.push(before);
        }
    }
    if out.is_empty() {
        out.push(at);
    }
    out.sort_unstable();
    out.dedup();
    out
}

/// Whether a demangled function name is one of core's panic functions (`core::panicking::*`,
/// `core::slice::index::*_fail`, `core::option::unwrap_failed`, ...), which never return.
fn is_panic_function(name: &str) -> bool {
    name.starts_with("core::")
        && (name.contains("::panicking::")
            || name.contains("panic")
            || name.ends_with("_fail")
            || name.ends_with("_failed"))
}

/// Whether a demangled function name belongs to one of [`OURS`].
fn is_ours(name: &str) -> bool {
    let name = name.trim_start_matches('<');
    OURS.iter()
        .any(|c| name.strip_prefix(c).is_some_and(|r| r.starts_with("::")))
}

/// The site of the call at `at` to `callee`: the innermost frame in the workspace.
fn site<R: gimli::Reader>(
    ctx: &addr2line::Context<R>,
    at: u64,
    callee: &str,
    root: &Path,
) -> Result<Site, String> {
    let mut frames = ctx
        .find_frames(at)
        .skip_all_loads()
        .map_err(|e| e.to_string())?;
    let mut chain: Vec<(String, Option<String>, u32, u32)> = Vec::new();
    while let Some(frame) = frames.next().map_err(|e| e.to_string())? {
        let function = frame
            .function
            .as_ref()
            .and_then(|n| n.demangle().ok())
            .map_or_else(|| "?".to_string(), |n| n.into_owned());
        let (file, line, col) = frame.location.map_or((None, 0, 0), |l| {
            (
                l.file.map(str::to_string),
                l.line.unwrap_or(0),
                l.column.unwrap_or(0),
            )
        });
        chain.push((function, file, line, col));
    }
    let ours = chain.iter().position(|(_, file, _, _)| {
        file.as_deref()
            .is_some_and(|f| Path::new(f).starts_with(root))
    });
    let Some(i) = ours else {
        return Err(format!(
            "the panic call at {at:#x} (to {callee}) has no frame in the workspace's sources: {chain:?}"
        ));
    };
    let (function, file, line, col) = &chain[i];
    let file = file.as_deref().unwrap_or("?");
    let rel = Path::new(file)
        .strip_prefix(root)
        .unwrap_or(Path::new(file));
    let via = if i == 0 {
        callee.to_string()
    } else {
        chain[0].0.clone()
    };
    Ok(Site {
        at: format!("{}:{line}:{col}", rel.display()),
        function: function.clone(),
        via,
    })
}

/// The DWARF sections of `file`, uncompressed, by name.
fn dwarf_sections<'a>(file: &object::File<'a>) -> HashMap<&'static str, Cow<'a, [u8]>> {
    let mut out = HashMap::new();
    for id in [
        gimli::SectionId::DebugAbbrev,
        gimli::SectionId::DebugAddr,
        gimli::SectionId::DebugAranges,
        gimli::SectionId::DebugInfo,
        gimli::SectionId::DebugLine,
        gimli::SectionId::DebugLineStr,
        gimli::SectionId::DebugRanges,
        gimli::SectionId::DebugRngLists,
        gimli::SectionId::DebugStr,
        gimli::SectionId::DebugStrOffsets,
        gimli::SectionId::DebugLoc,
        gimli::SectionId::DebugLocLists,
    ] {
        if let Some(data) = file
            .section_by_name(id.name())
            .and_then(|s| s.uncompressed_data().ok())
        {
            out.insert(id.name(), data);
        }
    }
    out
}

/// What an instruction does to the control flow.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Flow {
    /// A direct branch to `target`: `bl` (`call`), `b` / `b.w` (unconditional), `b<c>`,
    /// `cbz` / `cbnz` (`conditional`).
    Branch {
        target: u64,
        call: bool,
        conditional: bool,
    },
    /// `bx`, `blx` and `pop`, `ldr` or `mov` into pc, `tbb` / `tbh`: control goes
    /// elsewhere (a return or an indirect jump).
    Leaves,
    /// Anything else.
    Other,
}

/// The instructions of the code of one function `[start, end)` in a section at `base`,
/// skipping data (`marks`: mapping symbols, true for `$d`), as (address, flow).
fn decode(code: &[u8], base: u64, start: u64, end: u64, marks: &[(u64, bool)]) -> Vec<(u64, Flow)> {
    let half = |addr: u64| -> Option<u32> {
        let i = usize::try_from(addr.checked_sub(base)?).ok()?;
        let b = code.get(i..i + 2)?;
        Some(u32::from(u16::from_le_bytes([b[0], b[1]])))
    };
    let in_data = |addr: u64| -> bool {
        let i = marks.partition_point(|m| m.0 <= addr);
        i.checked_sub(1).is_some_and(|i| marks[i].1)
    };
    let mut out = Vec::new();
    let mut pc = start;
    while pc + 2 <= end {
        if in_data(pc) {
            pc += 2;
            continue;
        }
        let Some(hw1) = half(pc) else { break };
        if matches!(hw1 >> 11, 0b11101..=0b11111) {
            let Some(hw2) = half(pc + 2) else { break };
            out.push((pc, wide_flow(pc, hw1, hw2)));
            pc += 4;
        } else {
            out.push((pc, narrow_flow(pc, hw1)));
            pc += 2;
        }
    }
    out
}

/// The flow of a 32-bit instruction at `pc`.
fn wide_flow(pc: u64, hw1: u32, hw2: u32) -> Flow {
    if let Some((offset, call, conditional)) = wide_branch(hw1, hw2) {
        return Flow::Branch {
            target: pc.wrapping_add(4).wrapping_add_signed(offset),
            call,
            conditional,
        };
    }
    let pop_w_pc = hw1 == 0xE8BD && hw2 & 0x8000 != 0;
    // LDR pc, [...] (T3, T4: Rt = pc).
    let ldr_pc = (hw1 & 0xFFF0 == 0xF850 || hw1 & 0xFFF0 == 0xF8D0) && hw2 & 0xF000 == 0xF000;
    let tb = hw1 & 0xFFF0 == 0xE8D0 && hw2 & 0xFFE0 == 0xF000;
    if pop_w_pc || ldr_pc || tb {
        Flow::Leaves
    } else {
        Flow::Other
    }
}

/// The flow of a 16-bit instruction at `pc`.
fn narrow_flow(pc: u64, hw1: u32) -> Flow {
    let branch = |offset: i64, conditional: bool| Flow::Branch {
        target: pc.wrapping_add(4).wrapping_add_signed(offset),
        call: false,
        conditional,
    };
    if hw1 & 0xF800 == 0xE000 {
        // B (T2).
        branch(sign_extend((hw1 & 0x7FF) << 1, 12), false)
    } else if hw1 & 0xF000 == 0xD000 && (hw1 >> 9) & 0x7 != 0x7 {
        // B<c> (T1).
        branch(sign_extend((hw1 & 0xFF) << 1, 9), true)
    } else if hw1 & 0xF500 == 0xB100 {
        // CBZ / CBNZ: i:imm5:0, forward.
        branch(
            i64::from((((hw1 >> 9) & 1) << 6) | (((hw1 >> 3) & 0x1F) << 1)),
            true,
        )
    } else if hw1 & 0xFF00 == 0x4700 || hw1 & 0xFF00 == 0xBD00 || hw1 & 0xFF87 == 0x4687 {
        // BX / BLX register, POP {..., pc}, MOV pc, Rm.
        Flow::Leaves
    } else {
        Flow::Other
    }
}

/// The offset of a 32-bit `bl` (T1), `b.w` (T4) or `b<c>.w` (T3) from the instruction's
/// address + 4 (ARMv7-M ARM A7.7.12, A7.7.18), whether it links (`bl`) and whether it is
/// conditional.
fn wide_branch(hw1: u32, hw2: u32) -> Option<(i64, bool, bool)> {
    if hw1 & 0xF800 != 0xF000 || hw2 & 0x8000 == 0 {
        return None;
    }
    let s = (hw1 >> 10) & 1;
    let j1 = (hw2 >> 13) & 1;
    let j2 = (hw2 >> 11) & 1;
    let imm11 = hw2 & 0x7FF;
    match hw2 & 0x5000 {
        // BL (T1) and B.W (T4): I1 = !(J1 ^ S), I2 = !(J2 ^ S).
        0x5000 | 0x1000 => {
            let i1 = !(j1 ^ s) & 1;
            let i2 = !(j2 ^ s) & 1;
            let imm = (s << 24) | (i1 << 23) | (i2 << 22) | ((hw1 & 0x3FF) << 12) | (imm11 << 1);
            Some((sign_extend(imm, 25), hw2 & 0x4000 != 0, false))
        }
        // B<c>.W (T3), cond not 111x.
        0x0000 if (hw1 >> 7) & 0x7 != 0x7 => {
            let imm = (s << 20) | (j2 << 19) | (j1 << 18) | ((hw1 & 0x3F) << 12) | (imm11 << 1);
            Some((sign_extend(imm, 21), false, true))
        }
        _ => None,
    }
}

fn sign_extend(value: u32, bits: u32) -> i64 {
    let shift = 64 - bits;
    (i64::from(value) << shift) >> shift
}

/// The committed sites and their reasons (`at | function | via | why` per line; `#`
/// comments).
fn read_committed(path: &Path) -> Result<Vec<(Site, String)>, String> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(format!("{}: {e}", path.display())),
    };
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let parts: Vec<&str> = line.splitn(4, " | ").collect();
        let [at, function, via, why] = parts[..] else {
            return Err(format!(
                "{}:{}: expected `file:line:col | function | origin | why`, got {line:?}",
                path.display(),
                n + 1
            ));
        };
        out.push((
            Site {
                at: at.into(),
                function: function.into(),
                via: via.into(),
            },
            why.into(),
        ));
    }
    Ok(out)
}

fn write_committed(path: &Path, rows: &[(Site, String)]) -> Result<(), String> {
    let mut text = String::from(
        "# The panic sites still reachable from cdock_init / cdock_step / cdock_allocate /\n\
         # cdock_status_name in the boards' build (crates/cdock-nopanic, checked by\n\
         # cdock-firmware-host, src/panics.rs), one a line:\n\
         # file:line:col | function | origin | why it cannot fire.\n\
         # Written by CDOCK_BLESS=1 cargo run --release -p cdock-firmware-host -- --panics,\n\
         # which keeps the reasons; the README's \"No panic on the step path\" explains them.\n",
    );
    for (s, why) in rows {
        text.push_str(&format!("{} | {why}\n", s.key()));
    }
    std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Hand-assembled branches (ARMv7-M ARM encodings): `bl` +0x25f8a and -0x24924 (as
    /// llvm-objdump printed them for the check image), `b.w` -4, `beq.w` +0x100, `b` -0x58
    /// (16-bit), `bne` +8 (16-bit), `cbz` +0x42; returns and others.
    #[test]
    fn decodes_branches() {
        let at = 0x1000;
        let to = |offset: i64, call: bool, conditional: bool| Flow::Branch {
            target: (at + 4_i64 + offset) as u64,
            call,
            conditional,
        };
        let at = at as u64;
        // bl with imm = 0x25f8a: S=0, I1=I2=0 -> J1=J2=1; imm10 = 0x25, imm11 = 0x7c5.
        assert_eq!(
            wide_flow(at, 0xF000 | 0x25, 0xD000 | 0x2800 | 0x7C5),
            to(0x25F8A, true, false)
        );
        // The bytes llvm-objdump shows for `bl 0x532a0` at 0x2d312 (imm = 0x25f8a).
        assert_eq!(
            wide_flow(0x2d312, 0xF025, 0xFFC5),
            Flow::Branch {
                target: 0x532a0,
                call: true,
                conditional: false
            }
        );
        // bl with imm = -0x24924: S=1, I1=I2=1 -> J1=J2=1.
        let imm = (-0x24924_i64 as u32) & 0x1FF_FFFF;
        let hw1 = 0xF000 | (1 << 10) | ((imm >> 12) & 0x3FF);
        let hw2 = 0xD000 | 0x2800 | ((imm >> 1) & 0x7FF);
        assert_eq!(wide_flow(at, hw1, hw2), to(-0x24924, true, false));
        // b.w -4: S=1, J1=J2=1, imm10 = 0x3ff, imm11 = 0x7fe.
        assert_eq!(wide_flow(at, 0xF7FF, 0xBFFE), to(-4, false, false));
        // beq.w +0x100: cond 0, S=0, J1=J2=0, imm6 = 0, imm11 = 0x80.
        assert_eq!(wide_flow(at, 0xF000, 0x8080), to(0x100, false, true));
        // b -0x58 (T2): imm11 = (-0x58 >> 1) & 0x7ff = 0x7d4.
        assert_eq!(narrow_flow(at, 0xE7D4), to(-0x58, false, false));
        // bne +8 (T1): cond 1, imm8 = 4.
        assert_eq!(narrow_flow(at, 0xD104), to(8, false, true));
        // cbz r2, +0x42: i = 1 (0x40), imm5 = 1 (2), Rn = 2.
        assert_eq!(
            narrow_flow(at, 0xB100 | 0x0200 | (1 << 3) | 2),
            to(0x42, false, true)
        );
        // push {r7, lr}; svc 0; udf #0: no branches.
        for hw in [0xB580, 0xDF00, 0xDE00] {
            assert_eq!(narrow_flow(at, hw), Flow::Other);
        }
        // pop {r4-r7, pc}, bx lr, pop.w {r8-r11, pc}: control leaves.
        assert_eq!(narrow_flow(at, 0xBDF0), Flow::Leaves);
        assert_eq!(narrow_flow(at, 0x4770), Flow::Leaves);
        assert_eq!(wide_flow(at, 0xE8BD, 0x8F00), Flow::Leaves);
    }

    /// A panic block (plain instructions, then the call) reached by two conditional
    /// branches, the second of which also falls through into it; a block after a return
    /// has only its branches.
    #[test]
    fn entries_of_a_panic_block() {
        let b = |target, conditional| Flow::Branch {
            target,
            call: false,
            conditional,
        };
        let call = Flow::Branch {
            target: 0x9000,
            call: true,
            conditional: false,
        };
        let insns = [
            (0x100, b(0x110, true)),
            (0x104, Flow::Other),
            (0x106, b(0x10c, true)),
            (0x108, Flow::Other),
            (0x10c, Flow::Other), // movw r0, #loc
            (0x110, Flow::Other), // movt r0, #loc
            (0x114, call),
        ];
        let panics = |t: u64| t == 0x9000;
        assert_eq!(entries(&insns, 0x114, &panics), vec![0x100, 0x106]);
        let insns = [
            (0x100, b(0x108, true)),
            (0x104, Flow::Leaves),
            (0x108, Flow::Other),
            (0x10c, call),
        ];
        assert_eq!(entries(&insns, 0x10c, &panics), vec![0x100]);
    }

    #[test]
    fn our_functions_by_name() {
        assert!(is_ours("cdock_core::allocation::qp::Qp::solve"));
        assert!(is_ours(
            "<cdock_core::allocation::active_set::ActiveSetSolver as cdock_core::allocation::traits::VcSolver>::solve"
        ));
        assert!(!is_ours(
            "nalgebra::base::ops::<impl core::ops::arith::Mul<&nalgebra::Matrix> for &nalgebra::Matrix>::mul"
        ));
        assert!(!is_ours("core::panicking::panic_fmt"));
        assert!(!is_ours("cdock_corex::f"));
        assert!(is_panic_function("core::panicking::panic_fmt"));
        assert!(is_panic_function(
            "core::slice::index::slice_end_index_len_fail"
        ));
        assert!(is_panic_function("core::option::unwrap_failed"));
        assert!(!is_panic_function("core::slice::sort::unstable::ipnsort"));
    }
}
