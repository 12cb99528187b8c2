//! The onboard library from C on the host: the system `cc` compiles the C programs of
//! `c/` against `include/cdock_onboard.h` and the static library alone, with the
//! configuration `cdock export onboard` writes for `scenarios/hybrid.toml`
//! (`cdock_onboard::export`, the CLI's code).
//!
//! - `c/replay.c` + `c/replay_main.c` replay three windows of control steps recorded from a
//!   host run of the hybrid scenario (from `t = 0`, around the first separation, across the
//!   final distance; the workspace initialised afresh at each) and print every output
//!   field's bits; each is compared with the Rust reference: the scenario's own controller
//!   and allocator (`Built`, as the simulation builds them) driven through
//!   `cdock_core::onboard::allocate_command`, as the firmware reference does. Window 0,
//!   which starts at `t = 0` as the run does, also equals the run's own records.
//! - the same program replays two windows side by side in two workspaces, each equal to
//!   its replay alone; it prints the bytes of the exported `CDOCK_CONFIG`, compared with
//!   the Rust configuration of the same scenario.
//! - `c/errors.c`: every bad configuration field, pointer, workspace, input and demand gives
//!   its documented code; `cdock_allocate` is cold whatever came before, leaves the next
//!   step cold, and its allocation is cdock-core's, bit for bit.
//!
//! The static library is the `libcdock_onboard-*.a` cargo built beside this test's rlib
//! (the newest in the deps folder: built from the current sources).

#![allow(unsafe_code)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use cdock_core::control::{ControlInput, ControlOutput, Controller as _};
use cdock_core::onboard::allocate_command;
use cdock_core::orbit::Mee;
use cdock_core::scenario::Loaded;
use cdock_core::sim::{Actuation, Record, simulate};
use cdock_onboard::cdock_config;
use cdock_onboard::export::{c_initialiser, onboard_config};
use nalgebra::{Vector3, Vector6};

/// Control steps per window.
const WINDOW: usize = 40;

fn crate_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// One recorded control instant (MEE as the run records them).
#[derive(Debug, Clone, Copy)]
struct Frame {
    window: u32,
    step: u32,
    t_s: f64,
    target_mee: [f64; 6],
    chaser_mee: [f64; 6],
    mass_kg: f64,
}

struct Setup {
    loaded: Loaded,
    config: cdock_config,
    records: Vec<Record>,
    frames: Vec<Frame>,
    replay: PathBuf,
    errors: PathBuf,
    frames_file: PathBuf,
}

/// The newest `libcdock_onboard-*.a` beside this test binary.
fn staticlib() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable");
    let deps = exe.parent().expect("deps folder");
    let mut found: Vec<(std::time::SystemTime, PathBuf)> = std::fs::read_dir(deps)
        .expect("deps folder")
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("libcdock_onboard-") && n.ends_with(".a"))
        })
        .filter_map(|p| Some((p.metadata().ok()?.modified().ok()?, p)))
        .collect();
    found.sort();
    found
        .pop()
        .unwrap_or_else(|| panic!("no libcdock_onboard-*.a in {}", deps.display()))
        .1
}

/// Compiles `sources` into `out` with the system C compiler (`$CC`, else `cc`), strict
/// C11, against the header folder, `extra_include` and the static library.
fn compile(out: &Path, sources: &[PathBuf], extra_include: &Path) {
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".to_owned());
    let lib = staticlib();
    let status = Command::new(&cc)
        .args([
            "-std=c11",
            "-O2",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
        ])
        .arg("-I")
        .arg(crate_dir().join("include"))
        .arg("-I")
        .arg(crate_dir().join("c"))
        .arg("-I")
        .arg(extra_include)
        .args(sources)
        .arg(&lib)
        .args(["-lpthread", "-ldl", "-lm", "-lrt", "-lgcc_s", "-lc"])
        .arg("-o")
        .arg(out)
        .status()
        .unwrap_or_else(|e| panic!("cannot run the C compiler {cc:?}: {e}"));
    assert!(status.success(), "{cc} failed to build {}", out.display());
}

/// The hybrid scenario run with every control step recorded, and three windows of it.
fn record(loaded: &Loaded) -> (Vec<Record>, Vec<Frame>) {
    let mut config = loaded.built.config;
    config.record_every = 1;
    let mut controller = loaded.built.controller.clone();
    let result = simulate(&config, &mut controller).expect("the hybrid run");
    let steps = usize::try_from(result.summary.control_steps).expect("steps");
    let records: Vec<Record> = result.records.into_iter().take(steps).collect();
    let dt = config.control_period_s;
    for (k, r) in records.iter().enumerate() {
        assert_eq!(
            r.t_s,
            k as f64 * dt,
            "record {k} is the control step at k dt"
        );
    }
    let Actuation::Allocated(a) = &config.actuation else {
        panic!("the hybrid scenario is allocated")
    };
    let separation_s = config
        .staging
        .and_then(|s| s.schedule.separation_time_s(1).ok())
        .expect("a separation");
    let separation = (separation_s / dt) as usize;
    let crossing = records
        .iter()
        .position(|r| Vector3::from(r.rho_m).norm() < a.final_distance_m)
        .expect("the run crosses the final distance");
    let half = WINDOW / 2;
    let starts = [0, separation - half, crossing - half];
    assert!(starts[2] + WINDOW <= records.len());
    let mut frames = Vec::new();
    for (w, &start) in starts.iter().enumerate() {
        for (k, r) in records.iter().enumerate().skip(start).take(WINDOW) {
            frames.push(Frame {
                window: u32::try_from(w).expect("window"),
                step: u32::try_from(k).expect("step"),
                t_s: r.t_s,
                target_mee: r.target_mee,
                chaser_mee: r.chaser_mee,
                mass_kg: r.mass_kg,
            });
        }
    }
    (records, frames)
}

/// The frames file of `c/replay_main.c`: ECI states from the MEE with the run's `mu`.
fn frames_bytes(frames: &[Frame], mu: f64) -> Vec<u8> {
    let mut out = b"CDRP".to_vec();
    out.extend_from_slice(&1_u32.to_le_bytes());
    out.extend_from_slice(&u32::try_from(frames.len()).expect("count").to_le_bytes());
    for f in frames {
        let target = mee(&f.target_mee).to_cartesian(mu).expect("target ECI");
        let chaser = mee(&f.chaser_mee).to_cartesian(mu).expect("chaser ECI");
        out.extend_from_slice(&f.window.to_le_bytes());
        out.extend_from_slice(&f.step.to_le_bytes());
        let values = [f.t_s]
            .into_iter()
            .chain(target.r_m.iter().copied())
            .chain(target.v_mps.iter().copied())
            .chain(chaser.r_m.iter().copied())
            .chain(chaser.v_mps.iter().copied())
            .chain([f.mass_kg]);
        for x in values {
            out.extend_from_slice(&x.to_le_bytes());
        }
    }
    out
}

fn mee(v: &[f64; 6]) -> Mee {
    Mee::try_from_vector(&Vector6::from(*v)).expect("recorded MEE")
}

fn setup() -> &'static Setup {
    static SETUP: OnceLock<Setup> = OnceLock::new();
    SETUP.get_or_init(|| {
        let path = crate_dir().join("../../scenarios/hybrid.toml");
        let text = std::fs::read_to_string(&path).expect("scenarios/hybrid.toml");
        let loaded =
            Loaded::from_text(&text, "scenarios/hybrid.toml", "hybrid").expect("hybrid builds");
        let config = onboard_config(&loaded.built, loaded.name()).expect("hybrid exports");
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cdock_onboard_c_api");
        std::fs::create_dir_all(&dir).expect("tmp dir");
        std::fs::write(
            dir.join("config.h"),
            c_initialiser(&config, loaded.name(), &loaded.label),
        )
        .expect("config.h");
        let (records, frames) = record(&loaded);
        let frames_file = dir.join("frames.bin");
        std::fs::write(
            &frames_file,
            frames_bytes(&frames, loaded.built.config.mu_m3_s2),
        )
        .expect("frames file");
        let c = crate_dir().join("c");
        let replay = dir.join("replay");
        compile(
            &replay,
            &[c.join("replay.c"), c.join("replay_main.c")],
            &dir,
        );
        let errors = dir.join("errors");
        compile(&errors, &[c.join("errors.c")], &dir);
        Setup {
            loaded,
            config,
            records,
            frames,
            replay,
            errors,
            frames_file,
        }
    })
}

fn run(program: &Path, args: &[&Path]) -> (bool, String) {
    let out = Command::new(program)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", program.display()));
    let stdout = String::from_utf8(out.stdout).expect("UTF-8 output");
    assert!(
        out.status.code().is_some(),
        "{} was killed by a signal (a crash): {}\n{stdout}",
        program.display(),
        out.status
    );
    (out.status.success(), stdout)
}

/// One replayed step: window, step, status, and every field's bits by name.
type Step = (u32, u32, i32, BTreeMap<String, u64>);

/// The replay's output: its text, and one map of field name to bits per step, with its
/// status.
fn replay_output() -> &'static (String, Vec<Step>) {
    static OUT: OnceLock<(String, Vec<Step>)> = OnceLock::new();
    OUT.get_or_init(|| {
        let s = setup();
        let (ok, stdout) = run(&s.replay, &[&s.frames_file]);
        assert!(ok, "replay failed:\n{stdout}");
        let mut steps = Vec::new();
        for line in stdout.lines().filter(|l| l.starts_with("S ")) {
            let mut it = line.split(' ').skip(1);
            let mut int = || it.next().expect("field").parse::<i64>().expect("integer");
            let (w, k, status) = (int(), int(), int());
            let fields = line
                .split(' ')
                .skip(4)
                .map(|kv| {
                    let (name, hex) = kv.split_once('=').expect("name=hex");
                    (
                        name.to_owned(),
                        u64::from_str_radix(hex, 16).expect("hex bits"),
                    )
                })
                .collect();
            steps.push((
                u32::try_from(w).expect("window"),
                u32::try_from(k).expect("step"),
                i32::try_from(status).expect("status"),
                fields,
            ));
        }
        (stdout, steps)
    })
}

/// The Rust reference's fields for one step, named as the header names the fields of
/// `cdock_output` (arrays as `name[i]`), built here from cdock-core's types.
fn reference_fields(
    c: &ControlOutput,
    a: &cdock_core::allocation::Allocation,
) -> BTreeMap<String, u64> {
    use cdock_core::allocation::AllocationStatus;
    let mut m = BTreeMap::new();
    let mut vec = |name: &str, v: &[f64]| {
        for (i, x) in v.iter().enumerate() {
            m.insert(format!("{name}[{i}]"), x.to_bits());
        }
    };
    vec("accel_rtn_mps2", c.accel_rtn_mps2.as_slice());
    vec("demand_rtn_mps2", c.demand_rtn_mps2.as_slice());
    vec("xi", c.xi.as_slice());
    vec("sigma", c.sigma.as_slice());
    vec("equivalent_rtn_mps2", c.equivalent_rtn_mps2.as_slice());
    vec("switching_rtn_mps2", c.switching_rtn_mps2.as_slice());
    vec("reaching_rtn_mps2", c.reaching_rtn_mps2.as_slice());
    let pos: Vec<f64> = a.thruster_currents_a.iter().map(|t| t.positive_a).collect();
    let neg: Vec<f64> = a.thruster_currents_a.iter().map(|t| t.negative_a).collect();
    vec("thruster_positive_a", &pos);
    vec("thruster_negative_a", &neg);
    vec("force_rtn_n", a.force_rtn_n.as_slice());
    vec("coulomb_force_rtn_n", a.coulomb_force_rtn_n.as_slice());
    vec("thrust_force_rtn_n", a.thrust_force_rtn_n.as_slice());
    vec("force_residual_rtn_n", a.force_residual_rtn_n.as_slice());
    let (status, residual_n, charge_a) = match a.status {
        AllocationStatus::Feasible => (0_u64, 0.0, 0.0),
        AllocationStatus::Infeasible { residual_n } => (1, residual_n, 0.0),
        AllocationStatus::ChargeUnbalanced {
            residual_n,
            charge_residual_a,
        } => (2, residual_n, charge_residual_a),
    };
    for (name, x) in [
        ("chaser_potential_v", a.chaser_potential_v),
        ("target_potential_v", a.target_potential_v),
        ("gun_current_a", a.gun_current_a),
        ("charge_balance_residual_a", a.charge_balance_residual_a),
        ("mass_flow_kg_s", a.mass_flow_kg_s),
        ("objective", a.objective),
        ("status_force_residual_n", residual_n),
        ("status_charge_residual_a", charge_a),
    ] {
        m.insert(name.to_owned(), x.to_bits());
    }
    m.insert("saturated".into(), u64::from(c.saturated));
    m.insert("allocation_status".into(), status);
    m.insert(
        "thruster_count".into(),
        u64::try_from(a.thruster_count).expect("count"),
    );
    m.insert("reserved".into(), 0);
    m
}

/// The names of every field of `struct cdock_output` in the header, arrays expanded.
fn header_output_fields() -> Vec<String> {
    let header =
        std::fs::read_to_string(crate_dir().join("include/cdock_onboard.h")).expect("header");
    let start = header
        .find("typedef struct cdock_output {")
        .expect("cdock_output");
    let body = &header[start..start + header[start..].find("} cdock_output;").expect("end")];
    let mut names = Vec::new();
    for line in body.lines().skip(1).map(str::trim) {
        let Some(decl) = line.strip_suffix(';') else {
            continue;
        };
        let name = decl.split_whitespace().last().expect("field name");
        match name.split_once('[') {
            Some((base, n)) => {
                let n = n.trim_end_matches(']');
                let n: usize = if n == "CDOCK_MAX_THRUSTERS" {
                    cdock_onboard::config::CDOCK_MAX_THRUSTERS
                } else {
                    n.parse().expect("array length")
                };
                names.extend((0..n).map(|i| format!("{base}[{i}]")));
            }
            None => names.push(name.to_owned()),
        }
    }
    names
}

/// Every output field of every replayed step, from C, equals the Rust reference's bits.
#[test]
fn the_c_replay_equals_the_rust_reference_bit_for_bit() {
    let s = setup();
    let (stdout, steps) = replay_output();
    assert!(
        stdout.contains(&format!("END frames={}", s.frames.len())),
        "{stdout}"
    );
    assert_eq!(steps.len(), s.frames.len(), "one line per frame");

    // The Rust reference: the scenario's controller and allocator, the allocator built
    // afresh at each window, the firmware's sequence of calls.
    let built = &s.loaded.built;
    let Actuation::Allocated(a) = &built.config.actuation else {
        panic!("allocated")
    };
    let rules = a.potential_rules();
    let mu = built.config.mu_m3_s2;
    let mut controller = built.controller.clone();
    let mut allocator = None;
    let mut window = None;
    let header_names = header_output_fields();
    let mut compared = 0_usize;
    for (f, (w, k, status, got)) in s.frames.iter().zip(steps) {
        assert_eq!((f.window, f.step), (*w, *k));
        assert_eq!(*status, 0, "window {w} step {k}: status {status}");
        if window != Some(f.window) {
            allocator = Some(a.allocator().expect("allocator"));
            window = Some(f.window);
        }
        let input = ControlInput {
            t_s: f.t_s,
            target: mee(&f.target_mee),
            chaser: mee(&f.chaser_mee),
            mass_kg: f.mass_kg,
        };
        let command = controller.step(&input).expect("controller step");
        let allocation = allocate_command(
            allocator.as_mut().expect("allocator"),
            &rules,
            mu,
            &input,
            &command,
        )
        .expect("allocation");
        let want = reference_fields(&command, &allocation);
        let mut got_names: Vec<&String> = got.keys().collect();
        let mut header_sorted: Vec<&String> = header_names.iter().collect();
        got_names.sort();
        header_sorted.sort();
        assert_eq!(
            got_names, header_sorted,
            "the C program prints every field of cdock_output"
        );
        for (name, bits) in &want {
            let c = got
                .get(name)
                .unwrap_or_else(|| panic!("C printed no {name}"));
            assert_eq!(
                *c,
                *bits,
                "window {w} step {k} {name}: C {:e}, Rust {:e}",
                f64::from_bits(*c),
                f64::from_bits(*bits)
            );
            compared += 1;
        }
        assert_eq!(want.len(), got.len());
    }
    assert_eq!(compared, s.frames.len() * header_names.len());

    // Window 0 starts at t = 0 as the run does: the run's own records.
    for ((f, (_, _, _, got)), r) in s
        .frames
        .iter()
        .zip(steps)
        .filter(|(f, _)| f.window == 0)
        .zip(&s.records)
    {
        assert_eq!(f.t_s, r.t_s);
        let act = r.actuator.as_ref().expect("allocated record");
        let bits = |n: &str| f64::from_bits(got[n]);
        for i in 0..3 {
            assert_eq!(bits(&format!("demand_rtn_mps2[{i}]")), r.demand_rtn_mps2[i]);
            assert_eq!(bits(&format!("sigma[{i}]")), r.sigma[i]);
        }
        for i in 0..6 {
            assert_eq!(bits(&format!("xi[{i}]")), r.xi[i]);
        }
        assert_eq!(bits("chaser_potential_v"), act.chaser_potential_v);
        assert_eq!(bits("target_potential_v"), act.target_potential_v);
        assert_eq!(bits("gun_current_a"), act.gun_current_a);
        for (j, [p, n]) in act.thruster_currents_a.iter().enumerate() {
            assert_eq!(bits(&format!("thruster_positive_a[{j}]")), *p);
            assert_eq!(bits(&format!("thruster_negative_a[{j}]")), *n);
        }
    }
}

/// Two workspaces side by side give what each gives alone (the replay's own check), and
/// the C and Rust layouts of the structs agree.
#[test]
fn two_workspaces_are_independent_and_the_layouts_agree() {
    let (stdout, _) = replay_output();
    let line = stdout
        .lines()
        .find(|l| l.starts_with("INDEPENDENT"))
        .expect("INDEPENDENT line");
    assert_eq!(
        line,
        format!("INDEPENDENT ok steps={}", 2 * WINDOW),
        "{line}"
    );
    let sizes = stdout
        .lines()
        .find(|l| l.starts_with("SIZES"))
        .expect("SIZES line");
    assert_eq!(
        sizes,
        format!(
            "SIZES config={} input={} output={} workspace={} align={}",
            size_of::<cdock_config>(),
            size_of::<cdock_onboard::cdock_input>(),
            size_of::<cdock_onboard::cdock_output>(),
            cdock_onboard::CDOCK_WORKSPACE_SIZE,
            cdock_onboard::CDOCK_WORKSPACE_ALIGN
        )
    );
}

/// The bytes of a configuration (`cdock_config::as_bytes`; plain data with no padding:
/// its size is the sum of its fields', checked here), which `from_bytes` reads back.
fn config_bytes(c: &cdock_config) -> Vec<u8> {
    let fields = 12 * 8 + 3 * 8 + 2 * 4 // ptsmc
        + 10 * 8 + 2 * 4 // reference
        + 12 * 6 * 8 + 2 * 4 // thrusters, count, reserved
        + 4 * 8 + 2 * 4 // coulomb
        + 6 * 8 + 4 * 4 // allocator
        + 3 * 8 + 2 * 4; // rules
    assert_eq!(
        size_of::<cdock_config>(),
        fields,
        "cdock_config has no padding"
    );
    let bytes = c.as_bytes().to_vec();
    assert_eq!(bytes.len(), fields);
    assert_eq!(cdock_config::from_bytes(&bytes).as_ref(), Some(c));
    assert_eq!(cdock_config::from_bytes(&bytes[1..]), None);
    bytes
}

/// The exported configuration, compiled by C, is the Rust configuration of the same
/// scenario bit for bit, and `cdock_init` accepts it (the errors program's first case and
/// the replay's inits); its objects are the scenario's.
#[test]
fn the_exported_hybrid_configuration_is_the_rust_one() {
    let s = setup();
    let (stdout, _) = replay_output();
    let hex = stdout
        .lines()
        .find_map(|l| l.strip_prefix("CONFIG "))
        .expect("CONFIG line");
    let want: String = config_bytes(&s.config)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    assert_eq!(
        hex, want,
        "the C initialiser's bytes are the Rust configuration's"
    );

    let parts = s
        .config
        .parts()
        .expect("the exported configuration is valid");
    let built = &s.loaded.built;
    let Actuation::Allocated(a) = &built.config.actuation else {
        panic!("allocated")
    };
    assert_eq!(parts.allocator, a.config);
    assert_eq!(parts.rules, a.potential_rules());
    match &built.controller {
        cdock_core::control::AnyController::Ptsmc(c) => assert_eq!(&parts.controller, c),
        other => panic!("{other:?}"),
    }
}

/// Every bad configuration field, pointer, workspace and input gives its documented code
/// from C, and nothing crashes.
#[test]
fn every_refusal_gives_its_code_from_c() {
    let s = setup();
    let (ok, stdout) = run(&s.errors, &[]);
    let failures: Vec<&str> = stdout.lines().filter(|l| l.ends_with("FAIL")).collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(ok, "{stdout}");
    let done = stdout
        .lines()
        .find(|l| l.starts_with("DONE"))
        .expect("DONE line");
    // Every code of the crate but CDOCK_ERR_CONFIG_REJECTED (no combination of valid fields
    // that cdock-core refuses is known) is produced by a case.
    let produced: std::collections::BTreeSet<&str> = stdout
        .lines()
        .filter_map(|l| l.strip_prefix("CASE "))
        .filter_map(|l| l.split(' ').nth(2))
        .collect();
    for code in cdock_onboard::cdock_status::ALL {
        let name = code.name().to_str().expect("ASCII");
        if name == "CDOCK_ERR_CONFIG_REJECTED" {
            continue;
        }
        assert!(produced.contains(name), "no case gives {name}:\n{stdout}");
    }
    assert!(done.ends_with("failed=0"), "{done}");
}

/// `cdock_allocate` from C (the errors program's cold allocation of 2 uN along +R and
/// -20 uN along T with the target 50 m ahead on +T) is cdock-core's own allocation, called
/// directly on a new allocator of the exported configuration, bit for bit; the C program
/// also checked that it is cold whatever came before and that the next step is cold.
#[test]
fn the_c_allocation_is_cdock_cores_bit_for_bit() {
    use cdock_core::allocation::{ActiveSetAllocator, AllocationStatus, Allocator as _, Demand};
    let s = setup();
    let (ok, stdout) = run(&s.errors, &[]);
    assert!(ok, "{stdout}");
    let line = stdout
        .lines()
        .find_map(|l| l.strip_prefix("ALLOCATION "))
        .expect("ALLOCATION line");
    let got: BTreeMap<&str, &str> = line
        .split(' ')
        .filter_map(|kv| kv.split_once('='))
        .collect();
    let parts = s.config.parts().expect("the exported configuration");
    let mut allocator = ActiveSetAllocator::try_new(parts.allocator).expect("allocator");
    let a = allocator
        .allocate(&Demand::new(
            Vector3::new(2e-6, -2e-5, 0.0),
            Vector3::new(0.0, 50.0, 0.0),
        ))
        .expect("allocation");
    assert!(allocator.last_search_stats().cold, "a cold search");
    assert_eq!(a.status, AllocationStatus::Feasible);
    let mut want: Vec<(String, f64)> = vec![
        ("chaser_potential_v".into(), a.chaser_potential_v),
        ("target_potential_v".into(), a.target_potential_v),
        ("gun_current_a".into(), a.gun_current_a),
    ];
    for (k, t) in a.thruster_currents_a.iter().take(6).enumerate() {
        want.push((format!("thruster_positive_a[{k}]"), t.positive_a));
        want.push((format!("thruster_negative_a[{k}]"), t.negative_a));
    }
    for k in 0..3 {
        want.push((format!("force_rtn_n[{k}]"), a.force_rtn_n[k]));
    }
    want.push(("objective".into(), a.objective));
    for (name, x) in &want {
        let bits = u64::from_str_radix(got.get(name.as_str()).expect(name), 16).expect("hex");
        assert_eq!(
            bits,
            x.to_bits(),
            "{name}: C {:e}, cdock-core {x:e}",
            f64::from_bits(bits)
        );
    }
    assert_eq!(got.get("allocation_status"), Some(&"0"));
    assert_eq!(got.get("thruster_count"), Some(&"6"));
    // Not a trivial allocation: a potential and currents.
    assert!(
        a.chaser_potential_v.abs() > 1.0 && a.objective > 0.0,
        "{a:?}"
    );
}

/// Every field the initialiser writes reaches C exactly: a configuration with a distinct
/// value in every word (negative, tiny and huge doubles; not a valid configuration: the
/// initialiser does not check), written by `c_initialiser` and compiled, has the bytes of
/// the Rust struct. The `reserved` fields and the thruster slots past `thruster_count`,
/// which the initialiser leaves to C's zero initialisation, are zero here.
#[test]
fn every_field_of_the_initialiser_reaches_c() {
    let size = size_of::<cdock_config>();
    let mut bytes = vec![0_u8; size];
    for (i, word) in bytes.chunks_exact_mut(8).enumerate() {
        let k = i32::try_from(i).expect("word index");
        let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
        let x = sign * 10_f64.powi(k % 41 - 20) * (1.0 + f64::from(k) / 7.0);
        word.copy_from_slice(&x.to_le_bytes());
    }
    // SAFETY: `bytes` holds size_of::<cdock_config>() initialised bytes, and every bit
    // pattern is a valid cdock_config (f64 and u32 fields only).
    let mut c: cdock_config = unsafe { std::ptr::read_unaligned(bytes.as_ptr().cast()) };
    c.thruster_count = 12;
    c.reserved = 0;
    c.ptsmc.reserved = 0;
    c.reference.reserved = 0;
    c.coulomb.reserved = 0;
    c.allocator.reserved = 0;
    c.rules.reserved = 0;
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cdock_onboard_synthetic");
    std::fs::create_dir_all(&dir).expect("tmp dir");
    std::fs::write(
        dir.join("config.h"),
        c_initialiser(&c, "every */ field", "synthetic"),
    )
    .expect("config.h");
    let program = dir.join("config_bytes");
    compile(&program, &[crate_dir().join("c/config_bytes.c")], &dir);
    let (ok, stdout) = run(&program, &[]);
    assert!(ok, "{stdout}");
    let want: String = config_bytes(&c)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    assert_eq!(stdout.trim_end(), format!("CONFIG {want}"));
}

/// The replay's core (`c/replay.c`) needs no C library: it compiles freestanding with the
/// compiler's own headers only (`stddef.h`, `stdint.h`) and calls nothing but the
/// library's functions (and the `memcpy`/`memset` a freestanding compiler may emit), so
/// the same file builds for a board.
#[test]
fn the_replay_core_is_freestanding() {
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".to_owned());
    let own = Command::new(&cc)
        .arg("-print-file-name=include")
        .output()
        .expect("the C compiler runs");
    let own = String::from_utf8(own.stdout).expect("UTF-8 path");
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cdock_onboard_freestanding");
    std::fs::create_dir_all(&dir).expect("tmp dir");
    let object = dir.join("replay.o");
    let status = Command::new(&cc)
        .args(["-std=c11", "-O2", "-ffreestanding", "-nostdinc", "-isystem"])
        .arg(own.trim())
        .args(["-Wall", "-Wextra", "-Werror", "-pedantic", "-I"])
        .arg(crate_dir().join("include"))
        .arg("-c")
        .arg(crate_dir().join("c/replay.c"))
        .arg("-o")
        .arg(&object)
        .status()
        .expect("the C compiler runs");
    assert!(status.success(), "c/replay.c does not compile freestanding");
    let nm = Command::new("nm")
        .arg("--undefined-only")
        .arg(&object)
        .output()
        .expect("nm runs");
    let undefined: Vec<String> = String::from_utf8(nm.stdout)
        .expect("UTF-8")
        .lines()
        .filter_map(|l| l.split_whitespace().last().map(str::to_owned))
        .collect();
    for name in &undefined {
        assert!(
            ["cdock_init", "cdock_step", "memcpy", "memset"].contains(&name.as_str()),
            "c/replay.c calls {name}: keep host calls in c/replay_main.c"
        );
    }
    assert!(undefined.iter().any(|n| n == "cdock_step"), "{undefined:?}");
}

/// The ```c blocks of a documentation page (README.md or docs/*.md), in order.
fn doc_c_blocks(page: &str) -> Vec<String> {
    let text = std::fs::read_to_string(crate_dir().join("../..").join(page)).expect("page");
    text.split("```c\n")
        .skip(1)
        .map(|b| b.split("```").next().expect("block").to_owned())
        .collect()
}

/// The README's C example runs as written: its lines, inside a `main` that gives them the
/// exported hybrid configuration (`config.h`, as `cdock export onboard` writes it) and the
/// first recorded control instant as `input`, step the library and name the status.
#[test]
fn the_readme_c_example_runs_as_written() {
    let s = setup();
    let blocks = doc_c_blocks("README.md");
    let [snippet] = blocks.as_slice() else {
        panic!(
            "README.md has {} C examples, this test runs one",
            blocks.len()
        )
    };
    let f = &s.frames[0];
    let mu = s.loaded.built.config.mu_m3_s2;
    let (target, chaser) = (
        mee(&f.target_mee).to_cartesian(mu).expect("target ECI"),
        mee(&f.chaser_mee).to_cartesian(mu).expect("chaser ECI"),
    );
    let v3 = |v: &nalgebra::Vector3<f64>| format!("{{{:e}, {:e}, {:e}}}", v[0], v[1], v[2]);
    let program = format!(
        "#include <stdio.h>\n#include \"cdock_onboard.h\"\n#include \"config.h\"\n\n\
         int main(void) {{\n\
         static const cdock_input input = {{ {:e}, {}, {}, {}, {}, {:e} }};\n\
         cdock_output output;\n\
         {snippet}\
         printf(\"%s %d %.17g\\n\", name, (int)s, output.chaser_potential_v);\n\
         return s == CDOCK_OK ? 0 : 1;\n}}\n",
        f.t_s,
        v3(&target.r_m),
        v3(&target.v_mps),
        v3(&chaser.r_m),
        v3(&chaser.v_mps),
        f.mass_kg
    );
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cdock_onboard_c_api");
    let source = dir.join("readme_example.c");
    std::fs::write(&source, program).expect("readme_example.c");
    let exe = dir.join("readme_example");
    compile(&exe, &[source], &dir);
    let (ok, stdout) = run(&exe, &[]);
    assert!(ok, "the README's C example: {stdout}");
    // The step's chaser potential is the simulation's at that instant.
    let words: Vec<&str> = stdout.split_whitespace().collect();
    assert_eq!(words[..2], ["CDOCK_OK", "0"], "{stdout}");
    let v_c: f64 = words[2].parse().expect("V_c");
    let recorded = s.records[usize::try_from(f.step).expect("step")]
        .actuator
        .as_ref()
        .expect("allocated records")
        .chaser_potential_v;
    assert_eq!(
        v_c.to_bits(),
        recorded.to_bits(),
        "V_c {v_c} V, simulated {recorded} V"
    );
}

/// docs/cli.md's excerpt of `cdock export onboard scenarios/hybrid.toml` is that output:
/// its lines appear in it in order (a line ending in `...` up to the dots; a line of `...`
/// alone stands for what is left out).
#[test]
fn the_documented_export_excerpt_is_the_export() {
    let s = setup();
    let output = c_initialiser(&s.config, s.loaded.name(), &s.loaded.label);
    let blocks = doc_c_blocks("docs/cli.md");
    let [excerpt] = blocks.as_slice() else {
        panic!(
            "docs/cli.md has {} C blocks, this test reads one",
            blocks.len()
        )
    };
    let mut lines = output.lines();
    for want in excerpt.lines().filter(|l| l.trim() != "...") {
        let prefix = want.trim_end_matches(" */").trim_end_matches("...");
        assert!(
            lines.any(|l| l.starts_with(prefix)),
            "docs/cli.md's export excerpt line `{want}` is not in the export, in order:\n{output}"
        );
    }
}
