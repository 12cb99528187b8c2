//! Generated parts of the sources: the Python defaults that are scenario keys (the
//! controllers' gains, the geometry, `mu`, the electrospray constants) come from the
//! settings declarations (`cdock_core::param`), like `cdock keys` and `docs/scenario.md`.
//!
//! Each generated region sits between `BEGIN GENERATED: <table>` and `END GENERATED:
//! <table>` comment lines: in the pyo3 signatures of `crates/cdock-py/src/{control,orbit,
//! physics}.rs` and in the stubs of `python/cdock/_cdock.pyi`. This test regenerates every region and fails if
//! one differs; `CDOCK_BLESS=1 cargo test -p cdock-cli --test generated` writes them.

use std::path::{Path, PathBuf};

use cdock_core::param::DefaultKind;
use cdock_core::scenario::spec;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `(Python keyword, scenario key)` of the keys of each table that the Python functions
/// and constructors take as keyword arguments (the others are positional there, or
/// computed).
fn python_keys(table: &str) -> &'static [(&'static str, &'static str)] {
    match table {
        "controller.ptsmc" => &[
            ("m1", "m1"),
            ("q1", "q1"),
            ("m2", "m2"),
            ("q2", "q2"),
            ("time_scale_s", "time_scale_s"),
            ("gamma_mps2", "gamma_mps2"),
            ("boundary_layer", "boundary_layer"),
            ("phi_radius", "phi_radius"),
        ],
        "geometry" => &[
            ("radius_target_m", "radius_target_m"),
            ("radius_chaser_m", "radius_chaser_m"),
            ("margin_m", "margin_m"),
        ],
        "orbit" => &[("mu", "mu_m3_s2")],
        "actuator.thrusters" => &[("v_th_v", "v_th_v"), ("q_over_m", "q_over_m_c_per_kg")],
        _ => &[],
    }
}

/// `(key, default literal, Python type)` of each keyword of `table`: a computed default
/// is `None` (the binding computes it as the scenario does).
fn keywords(table: &str) -> Vec<(String, String, &'static str)> {
    let t = spec::table(table).unwrap_or_else(|| panic!("no table [{table}]"));
    python_keys(table)
        .iter()
        .map(|(keyword, name)| {
            let k = t
                .key(name)
                .unwrap_or_else(|| panic!("no key {name} in [{table}]"));
            assert_eq!(
                k.ty, "float",
                "{table}.{name}: only float keywords are generated"
            );
            match k.default {
                DefaultKind::Value => ((*keyword).to_owned(), t.default_text(k), "float"),
                DefaultKind::Computed(_) | DefaultKind::Required => {
                    ((*keyword).to_owned(), "None".to_owned(), "float | None")
                }
            }
        })
        .collect()
}

/// The generated lines of `table` for a pyo3 signature (`rust`) or a stub.
fn region(table: &str, rust: bool, indent: &str) -> String {
    keywords(table)
        .iter()
        .map(|(key, default, ty)| {
            if rust {
                format!("{indent}{key} = {default},\n")
            } else {
                // Stubs write a long number as `...` (flake8-pyi's PYI054, as typeshed does).
                let default = if default.len() > 10 { "..." } else { default };
                format!("{indent}{key}: {ty} = {default},\n")
            }
        })
        .collect()
}

/// `text` with every generated region rewritten; `comment` is the file's line comment.
fn regenerate(text: &str, comment: &str, rust: bool) -> String {
    let begin = format!("{comment} BEGIN GENERATED: ");
    let mut out = String::new();
    let mut lines = text.split_inclusive('\n');
    while let Some(line) = lines.next() {
        out.push_str(line);
        let Some(at) = line.find(&begin) else {
            continue;
        };
        let table = line[at + begin.len()..].trim();
        let indent = &line[..at];
        let end = format!("{comment} END GENERATED: {table}");
        out.push_str(&region(table, rust, indent));
        for skipped in lines.by_ref() {
            if skipped.trim() == end {
                out.push_str(skipped);
                break;
            }
        }
    }
    out
}

#[test]
fn python_defaults_match_the_settings_declarations() {
    let bless = std::env::var_os("CDOCK_BLESS").is_some();
    for (file, comment, rust, regions) in [
        ("crates/cdock-py/src/control.rs", "//", true, 5),
        ("crates/cdock-py/src/orbit.rs", "//", true, 4),
        ("crates/cdock-py/src/physics.rs", "//", true, 1),
        ("python/cdock/_cdock.pyi", "#", false, 10),
    ] {
        let path = repo().join(file);
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(
            text.matches(" BEGIN GENERATED: ").count(),
            regions,
            "{file}: the generated regions moved"
        );
        let fresh = regenerate(&text, comment, rust);
        if bless {
            std::fs::write(&path, &fresh).unwrap();
        } else {
            assert!(
                fresh == text,
                "{file} is out of date with the settings declarations: run `CDOCK_BLESS=1 cargo test -p cdock-cli --test generated`"
            );
        }
    }
}

/// The generator itself: the demo's PTSMC gains come out as the literals docs/model.md section
/// 12 gives, and a region is rewritten in place.
#[test]
fn the_generator_writes_the_declared_defaults() {
    let kw = keywords("controller.ptsmc");
    let q1 = kw.iter().find(|(k, ..)| k == "q1").unwrap();
    assert_eq!((q1.1.as_str(), q1.2), ("0.45", "float"));
    let tau = kw.iter().find(|(k, ..)| k == "time_scale_s").unwrap();
    assert_eq!((tau.1.as_str(), tau.2), ("None", "float | None"));
    let text = "a\n  # BEGIN GENERATED: geometry\n  stale = 1,\n  # END GENERATED: geometry\nb\n";
    assert_eq!(
        regenerate(text, "#", false),
        "a\n  # BEGIN GENERATED: geometry\n  radius_target_m: float = 1.0,\n  radius_chaser_m: float = 1.0,\n  margin_m: float = 0.5,\n  # END GENERATED: geometry\nb\n"
    );
}
