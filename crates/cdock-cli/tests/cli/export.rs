//! `cdock export onboard`: the C initialiser of a scenario's onboard configuration (the
//! text of `cdock_onboard::export`, whose C compilation and bits crates/cdock-onboard's
//! tests check), on stdout or written atomically to `--out`, and its refusals.

use cdock_core::scenario::Loaded;
use cdock_onboard::export::{c_initialiser, onboard_config};

use crate::common::*;

/// What the library writes for `scenarios/hybrid.toml` named as the CLI names it.
fn hybrid_text(label: &str) -> String {
    let text = std::fs::read_to_string(repo().join("scenarios/hybrid.toml")).unwrap();
    let loaded = Loaded::from_text(&text, label, "hybrid").unwrap();
    let config = onboard_config(&loaded.built, loaded.name()).unwrap();
    c_initialiser(&config, loaded.name(), label)
}

#[test]
fn export_onboard_prints_the_initialiser_of_the_hybrid_scenario() {
    let out = cdock(&["export", "onboard", "scenarios/hybrid.toml"], &repo());
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert_eq!(stdout, hybrid_text("scenarios/hybrid.toml"));
    assert!(stdout.contains("static const cdock_config CDOCK_CONFIG = {"));
    assert!(stdout.contains("scenario \"hybrid\" (scenarios/hybrid.toml)"));
    // 20 kV, exactly: 1.220703125 * 2^14.
    assert!(stdout.contains(".chaser_voltage_max_v = 0x1.388p+14, /* 20000.0 */"));
}

#[test]
fn export_onboard_out_writes_the_file_atomically_and_a_refusal_keeps_it() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("config.h");
    let hybrid = repo().join("scenarios/hybrid.toml");
    let out = cdock(
        &[
            "export",
            "onboard",
            hybrid.to_str().unwrap(),
            "--out",
            file.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(out.stdout.is_empty(), "nothing on stdout with --out");
    let written = std::fs::read_to_string(&file).unwrap();
    assert_eq!(written, hybrid_text(hybrid.to_str().unwrap()));
    // No temporary file is left beside it.
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(names.len(), 1);

    // A scenario without an allocated layout is refused and leaves the file as it was.
    let per_axis = repo().join("scenarios/per_axis.toml");
    let out = cdock(
        &[
            "export",
            "onboard",
            per_axis.to_str().unwrap(),
            "--out",
            file.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), written);
}

#[test]
fn export_onboard_refuses_a_scenario_without_an_allocated_hybrid_layout() {
    let out = cdock(&["export", "onboard", "scenarios/per_axis.toml"], &repo());
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains(
            "scenarios/per_axis.toml: error: scenario \"per_axis\" has no allocated hybrid layout"
        ) && stderr.contains("[actuator] limit = \"allocated\""),
        "{stderr}"
    );
    let out = cdock(&["export", "onboard", "no/such.toml"], &repo());
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("cannot read file"));
}
