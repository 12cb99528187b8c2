//! A seeded mutation fuzzer over the scenario and sweep files (issue 14): the shipped
//! files (`scenarios/`, `scenarios/sweeps/`) and the committed corpus
//! (`tests/fuzz/corpus/`) mutated in their values, keys, arrays, types and text, each
//! mutant through parse + build + the check of the first control period (and a short run
//! for some), asserting no panic, no hang, that every error names a key or a position,
//! and that a run the check accepted either succeeds or fails naming a key and the time.
//!
//! Mutant `i` of a run comes from a ChaCha8 generator seeded with `SEED` on stream `i`, so
//! a failure names the mutant by its index and replays exactly. The test command tries
//! the same `MUTANTS` mutants on every machine, fast or slow (`CDOCK_FUZZ_MUTANTS=N` for
//! another count); `CDOCK_FUZZ_SECONDS=N` keeps trying new ones for N seconds (at least
//! the count), for long runs. Time is only a guard: a watchdog fails the test if one
//! mutant takes longer than `HANG_S`. A failing mutant is written to the temporary
//! folder; copy it into the corpus once it is fixed.
#![cfg(feature = "scenario")]

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, mpsc};
use std::time::{Duration, Instant};

use cdock_core::scenario::{Loaded, Sweep, SweepError, sweep::MAX_CASES};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Master seed of the mutants.
const SEED: u64 = 14;
/// Mutants tried by the test command, the same ones on every machine (mutants 0 to
/// `MUTANTS - 1`; about 10 s in the test profile on the 2-core development machine,
/// where 12 s of the former timed run tried 119 386).
const MUTANTS: usize = 100_000;
/// One mutant taking longer than this is a hang, s.
const HANG_S: u64 = 60;
/// One passing mutant in this many is also run for a short while.
const RUN_EVERY: usize = 16;

#[derive(Clone)]
struct Seed {
    name: String,
    text: String,
    sweep: bool,
    /// The folder a sweep's `base` is relative to.
    dir: PathBuf,
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn toml_files(dir: &Path) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|d| d.filter_map(Result::ok).map(|e| e.path()).collect())
        .unwrap_or_default();
    out.retain(|p| p.extension().is_some_and(|e| e == "toml"));
    out.sort();
    out
}

/// The shipped files, then the corpus (`sweep_*.toml` are sweep files, their base
/// relative to `scenarios/sweeps`).
fn seeds() -> Vec<Seed> {
    let r = repo();
    let sweeps = r.join("scenarios/sweeps");
    let mut out = Vec::new();
    let mut add = |p: &Path, sweep: bool| {
        let text = std::fs::read_to_string(p).unwrap();
        let name = p.strip_prefix(&r).unwrap_or(p).display().to_string();
        out.push(Seed {
            name,
            text,
            sweep,
            dir: sweeps.clone(),
        });
    };
    for p in toml_files(&r.join("scenarios")) {
        add(&p, false);
    }
    for p in toml_files(&sweeps) {
        add(&p, true);
    }
    for p in toml_files(&r.join("crates/cdock-core/tests/fuzz/corpus")) {
        let sweep = p
            .file_name()
            .is_some_and(|n| n.to_string_lossy().starts_with("sweep_"));
        add(&p, sweep);
    }
    out
}

// ---------------------------------------------------------------------------------------
// Mutations.

const FLOATS: &[f64] = &[
    0.0,
    -0.0,
    -1.0,
    1.0,
    1e-300,
    -1e-300,
    1e300,
    -1e300,
    1e20,
    -1e20,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::NAN,
    0.5,
    1e-9,
    4294967295.0,
    // Beyond what f64 carries through a formula (issue 24): the smallest subnormal, the
    // largest power of ten, and densities or areas of a plateau.
    5e-324,
    1e308,
    1e-12,
    1e12,
];
const INTEGERS: &[i64] = &[
    0,
    -1,
    1,
    2,
    12,
    13,
    i64::MAX,
    i64::MIN,
    4_294_967_295,
    1_000_001,
    50_000_000,
];
const STRINGS: &[&str] = &[
    "",
    "..",
    "/tmp/x",
    "ptsmc",
    "lyapunov",
    "glide",
    "hold",
    "none",
    "force",
    "thrusters",
    "allocated",
    "clarabel",
    "simplified",
    "active_set",
    "total_current",
    "point",
    "two_sphere",
    "equal",
    "electron",
    "ion",
    "single_layer",
    "fixed",
    "uniform",
    "normal",
    "integer",
    "seed",
    "not a choice",
    // The plasma's, the target gun's and the free target's choices (issue 24).
    "geo_moderate",
    "geo_worst_case",
    "basilisk_default",
    "truth",
    "constant",
    "sunlit",
    "eclipse",
    "shadow",
    "bipolar",
    "free",
    "cancelled",
    "chaser.offset_lvlh_m[7]",
    "controller.ptsmc.t1_s",
    "orbit.classical",
];

fn any_value(rng: &mut ChaCha8Rng, depth: usize) -> toml::Value {
    match rng.random_range(0..if depth > 1 { 4 } else { 6 }) {
        0 => toml::Value::Float(pick(rng, FLOATS)),
        1 => toml::Value::Integer(pick(rng, INTEGERS)),
        2 => toml::Value::String(pick(rng, STRINGS).to_owned()),
        3 => toml::Value::Boolean(rng.random()),
        4 => {
            let n = rng.random_range(0..8);
            toml::Value::Array((0..n).map(|_| any_value(rng, depth + 1)).collect())
        }
        _ => {
            let mut t = toml::Table::new();
            t.insert("x".into(), any_value(rng, depth + 1));
            toml::Value::Table(t)
        }
    }
}

fn pick<T: Copy>(rng: &mut ChaCha8Rng, items: &[T]) -> T {
    items[rng.random_range(0..items.len())]
}

/// A value near `v` (scaled, negated, of another type, or extreme).
fn mutate_value(rng: &mut ChaCha8Rng, v: &toml::Value) -> toml::Value {
    match (v, rng.random_range(0..4)) {
        (toml::Value::Float(x), 0) => toml::Value::Float(x * 10f64.powi(rng.random_range(-30..30))),
        (toml::Value::Float(x), 1) => toml::Value::Float(-x),
        (toml::Value::Integer(i), 0) => {
            toml::Value::Integer(i.wrapping_mul(rng.random_range(-3..1000)))
        }
        (toml::Value::Array(a), 0 | 1) => {
            let mut a = a.clone();
            match rng.random_range(0..5) {
                0 => a.push(any_value(rng, 1)),
                1 => {
                    a.pop();
                }
                2 => a.clear(),
                3 if !a.is_empty() => {
                    let i = rng.random_range(0..a.len());
                    a[i] = any_value(rng, 1);
                }
                _ => {
                    let extra = a.clone();
                    a.extend(extra);
                }
            }
            toml::Value::Array(a)
        }
        _ => any_value(rng, 0),
    }
}

/// Every (table path, key) of `t`, arrays of tables included.
fn leaves(t: &toml::Table, prefix: &[String], out: &mut Vec<Vec<String>>) {
    for (k, v) in t {
        let mut p = prefix.to_vec();
        p.push(k.clone());
        match v {
            toml::Value::Table(sub) => leaves(sub, &p, out),
            toml::Value::Array(a) if a.iter().all(toml::Value::is_table) && !a.is_empty() => {
                for (i, item) in a.iter().enumerate() {
                    if let toml::Value::Table(sub) = item {
                        let mut q = p.clone();
                        q.push(format!("#{i}"));
                        leaves(sub, &q, out);
                    }
                }
            }
            _ => {}
        }
        out.push(p);
    }
}

/// The table holding the leaf `path` (its last element is the key).
fn parent_of<'a>(t: &'a mut toml::Table, path: &[String]) -> Option<&'a mut toml::Table> {
    let (_, parents) = path.split_last()?;
    let mut cur = t;
    let mut i = 0;
    while i < parents.len() {
        let part = &parents[i];
        let next = parents.get(i + 1).and_then(|p| p.strip_prefix('#'));
        cur = match (cur.get_mut(part)?, next) {
            (toml::Value::Array(a), Some(idx)) => {
                i += 1;
                a.get_mut(idx.parse::<usize>().ok()?)?.as_table_mut()?
            }
            (toml::Value::Table(sub), _) => sub,
            _ => return None,
        };
        i += 1;
    }
    Some(cur)
}

/// Known keys to plant elsewhere (a key in the wrong table, a key of another choice).
const KEYS: &[&str] = &[
    "a_m",
    "mass_kg",
    "offset_lvlh_m",
    "t1_s",
    "limit",
    "kind",
    "separations",
    "enabled",
    "samples",
    "path",
    "values",
    "duration_s",
    "glide_duration_s",
    "directions_body",
    "preset",
    "plan",
    "electron_density_m3",
    "reaction",
];

/// A structural mutation of the parsed table, written back as TOML.
fn mutate_table(rng: &mut ChaCha8Rng, text: &str) -> Option<String> {
    let mut t: toml::Table = toml::from_str(text).ok()?;
    let mut all = Vec::new();
    leaves(&t, &[], &mut all);
    let n = rng.random_range(1..4);
    for _ in 0..n {
        let Some(path) = all.get(rng.random_range(0..all.len().max(1))).cloned() else {
            // An empty file: plant a table.
            t.insert(
                pick(rng, &["chaser", "orbit", "sweep", "x"]).into(),
                any_value(rng, 0),
            );
            continue;
        };
        let key = path.last()?.clone();
        let parent = parent_of(&mut t, &path)?;
        match rng.random_range(0..6) {
            0 | 1 => {
                if let Some(v) = parent.get(&key).cloned() {
                    parent.insert(key, mutate_value(rng, &v));
                }
            }
            2 => {
                // A typo in the key.
                if let Some(v) = parent.remove(&key) {
                    let mut k: Vec<char> = key.chars().collect();
                    if !k.is_empty() {
                        let i = rng.random_range(0..k.len());
                        match rng.random_range(0..3) {
                            0 => {
                                k.remove(i);
                            }
                            1 => k.insert(i, 'x'),
                            _ => {
                                let j = (i + 1) % k.len();
                                k.swap(i, j);
                            }
                        }
                    }
                    parent.insert(k.into_iter().collect(), v);
                }
            }
            3 => {
                parent.remove(&key);
            }
            4 => {
                parent.insert(pick(rng, KEYS).into(), any_value(rng, 0));
            }
            _ => {
                parent.insert(key, any_value(rng, 0));
            }
        }
    }
    toml::to_string(&t).ok()
}

/// A textual mutation: lines duplicated, dropped, swapped or cut, characters changed.
fn mutate_text(rng: &mut ChaCha8Rng, text: &str) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    if lines.is_empty() {
        lines.push(String::new());
    }
    let i = rng.random_range(0..lines.len());
    match rng.random_range(0..7) {
        0 => {
            let l = lines[i].clone();
            lines.insert(i, l);
        }
        1 => {
            lines.remove(i);
        }
        2 => {
            let j = rng.random_range(0..lines.len());
            lines.swap(i, j);
        }
        3 => lines.truncate(i),
        4 => {
            let header = pick(
                rng,
                &[
                    "[chaser]",
                    "[orbit.mee]",
                    "[[parameter]]",
                    "[sweep]",
                    "[scenario]",
                    "[x.y]",
                ],
            );
            lines.insert(i, header.to_owned());
        }
        5 => {
            let mut chars: Vec<char> = lines[i].chars().collect();
            if !chars.is_empty() {
                let j = rng.random_range(0..chars.len());
                chars[j] = pick(
                    rng,
                    &[
                        '=', '[', ']', '"', '.', '0', '9', 'e', '-', '#', '{', '\u{e9}',
                    ],
                );
            }
            lines[i] = chars.into_iter().collect();
        }
        _ => {
            // A number replaced in the text (keeps comments and layout).
            if let Some((k, _)) = lines[i].split_once('=') {
                let v = any_value(rng, 0);
                lines[i] = format!("{k}= {v}");
            }
        }
    }
    lines.join("\n")
}

fn mutant(seeds: &[Seed], index: usize) -> (Seed, String) {
    let mut rng = ChaCha8Rng::seed_from_u64(SEED);
    rng.set_stream(index as u64);
    let seed = seeds[rng.random_range(0..seeds.len())].clone();
    let mut text = seed.text.clone();
    for _ in 0..rng.random_range(1..4) {
        text = if rng.random_bool(0.6) {
            mutate_table(&mut rng, &text).unwrap_or_else(|| mutate_text(&mut rng, &text))
        } else {
            mutate_text(&mut rng, &text)
        };
    }
    (seed, text)
}

// ---------------------------------------------------------------------------------------
// The checks.

/// What a mutant did.
#[derive(Debug, Default, Clone, Copy)]
struct Tally {
    refused: usize,
    passed: usize,
    ran: usize,
    /// Short runs that failed naming a key.
    failed: usize,
}

/// Parse + build + t = 0 check (and a short run for some): the problems found.
fn check(seed: &Seed, text: &str, index: usize, tally: &mut Tally) -> Result<(), String> {
    if seed.sweep {
        let dir = seed.dir.clone();
        let r = Sweep::parse(text, "s.toml", "s", |base| {
            let p = dir.join(base);
            std::fs::read_to_string(&p)
                .map(|t| (t, p.display().to_string()))
                .map_err(|e| format!("{}: {e}", p.display()))
        });
        match r {
            Err(SweepError::Sweep { message, location }) => {
                tally.refused += 1;
                if location.is_none() && !message.contains("key `") {
                    return Err(format!("sweep error without key or position: {message}"));
                }
            }
            Err(SweepError::Base { error, .. }) => {
                tally.refused += 1;
                if error.path.is_empty() && error.location.is_none() {
                    return Err(format!("base error without key or position: {error}"));
                }
            }
            Err(SweepError::Read(m)) => {
                tally.refused += 1;
                if m.is_empty() {
                    return Err("empty read error".into());
                }
            }
            Err(other) => return Err(format!("unexpected error: {other}")),
            Ok(s) => {
                tally.passed += 1;
                let n = s.case_count().ok_or("no case count")?;
                if n == 0 || n > MAX_CASES {
                    return Err(format!("{n} cases passed the limit"));
                }
                for i in [0, n / 2, n - 1] {
                    if let Err(e) = s.case_loaded(&s.case(i), "case") {
                        if e.path.is_empty() {
                            return Err(format!("case {i}: error without key: {e}"));
                        }
                    }
                }
            }
        }
        return Ok(());
    }
    match Loaded::from_text(text, "m.toml", "m") {
        Err(e) => {
            tally.refused += 1;
            if e.path.is_empty() && e.location.is_none() {
                return Err(format!("error without key or position: {e}"));
            }
            if e.to_string().is_empty() {
                return Err("empty message".into());
            }
        }
        Ok(l) => {
            tally.passed += 1;
            if index % RUN_EVERY == 0 {
                // A short run: a few control periods.
                let dt = l.built.config.control_period_s;
                let short = l.with_overrides([(
                    "simulation.duration_s",
                    Some(toml::Value::Float(
                        (5.0 * dt).min(l.built.config.duration_s),
                    )),
                )]);
                if let Ok(short) = short {
                    tally.ran += 1;
                    match short.run() {
                        Ok(r) if r.records.iter().any(|x| !x.dock_error_m.is_finite()) => {
                            return Err("a run recorded a non-finite distance".into());
                        }
                        Ok(_) => {}
                        // What fails at t = 0 is refused by the build (`cdock check`).
                        Err(e) if e.to_string().contains("at t = 0 s") => {
                            return Err(format!("passed the check, failed at t = 0: {e}"));
                        }
                        // Check ok implies the run succeeds or names a key and the time
                        // (issue 24).
                        Err(e) if e.path.is_empty() || !e.to_string().contains("at t = ") => {
                            return Err(format!(
                                "passed the check, failed without naming a key and a time: {e}"
                            ));
                        }
                        Err(_) => tally.failed += 1,
                    }
                }
            }
        }
    }
    Ok(())
}

/// Runs `check` on `text`, turning a panic into a failure that keeps the mutant.
fn guarded(seed: &Seed, text: &str, index: usize, tally: &mut Tally) -> Result<(), String> {
    let r = catch_unwind(AssertUnwindSafe(|| check(seed, text, index, tally)));
    let problem = match r {
        Ok(Ok(())) => return Ok(()),
        Ok(Err(m)) => m,
        Err(p) => {
            let msg = p
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| (*s).to_owned()))
                .unwrap_or_default();
            format!("panic: {msg}")
        }
    };
    let keep = std::env::temp_dir().join(format!("cdock-fuzz-{index}.toml"));
    let _ = std::fs::write(&keep, text);
    Err(format!(
        "mutant {index} of {} ({}): {problem}",
        seed.name,
        keep.display()
    ))
}

#[test]
fn the_corpus_and_the_seeds_pass_every_check() {
    let mut tally = Tally::default();
    for (i, s) in seeds().iter().enumerate() {
        guarded(s, &s.text, i, &mut tally).unwrap();
    }
    assert!(tally.passed >= 6, "the shipped files parse: {tally:?}");
}

#[test]
fn mutants_never_panic_hang_or_name_nothing() {
    let env = |name: &str| std::env::var(name).ok().and_then(|s| s.parse::<u64>().ok());
    let count = env("CDOCK_FUZZ_MUTANTS").map_or(MUTANTS, |n| n as usize);
    let seconds = env("CDOCK_FUZZ_SECONDS").unwrap_or(0);
    let seeds = seeds();
    assert!(!seeds.is_empty());
    let current = Arc::new(AtomicUsize::new(0));
    let (tx, rx) = mpsc::channel();
    let worker = {
        let current = Arc::clone(&current);
        std::thread::spawn(move || {
            let start = Instant::now();
            let mut tally = Tally::default();
            let mut failures = Vec::new();
            let mut i = 0;
            while i < count || start.elapsed() < Duration::from_secs(seconds) {
                current.store(i, Ordering::SeqCst);
                let (seed, text) = mutant(&seeds, i);
                if let Err(e) = guarded(&seed, &text, i, &mut tally) {
                    failures.push(e);
                }
                let _ = tx.send(i);
                i += 1;
            }
            (i, tally, failures)
        })
    };
    // The watchdog: every mutant reports; one silent for HANG_S is a hang.
    loop {
        match rx.recv_timeout(Duration::from_secs(HANG_S)) {
            Ok(_) => {}
            Err(mpsc::RecvTimeoutError::Disconnected) => break,
            Err(mpsc::RecvTimeoutError::Timeout) => {
                let i = current.load(Ordering::SeqCst);
                panic!("mutant {i} hangs (> {HANG_S} s); replay it with mutant(&seeds(), {i})");
            }
        }
    }
    let (n, tally, failures) = worker.join().unwrap();
    eprintln!("fuzz: {n} mutants, {tally:?}");
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
    assert!(tally.refused > 0 && tally.passed > 0, "{tally:?}");
}
