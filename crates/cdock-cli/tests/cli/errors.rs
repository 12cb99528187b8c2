//! Invalid scenarios and internal failures (exit codes 2 and 1), the help text, and
//! docs/scenario.md against the generated key reference.

use crate::common::*;

#[test]
fn invalid_scenarios_exit_2_naming_file_line_column_and_key() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();

    let m = refused_by_check_and_run(d, "malformed.toml", "[orbit.classical\na_m = 1.0\n");
    assert!(m.starts_with("malformed.toml:1:"), "{m}");
    assert!(m.contains("error:"), "{m}");

    let m = refused_by_check_and_run(
        d,
        "type.toml",
        "[staging]\nseparations = 3\nstage_mass_kg = \"ten\"\n",
    );
    assert!(
        m.starts_with("type.toml:3:17: error: key `staging.stage_mass_kg`"),
        "{m}"
    );
    assert!(m.contains("expected float in kg"), "{m}");

    let m = refused_by_check_and_run(
        d,
        "range.toml",
        "[orbit.classical]\na_m = 42164e3\ne = 1.2\n",
    );
    assert!(
        m.starts_with("range.toml:3:5: error: key `orbit.classical.e`"),
        "{m}"
    );
    assert!(m.contains("[0, 1)"), "{m}");

    let m = refused_by_check_and_run(d, "mass.toml", "[chaser]\nmass_kg = -150.0\n");
    assert!(
        m.starts_with("mass.toml:2:11: error: key `chaser.mass_kg`"),
        "{m}"
    );
    assert!(m.contains("> 0"), "{m}");

    let m = refused_by_check_and_run(d, "t1.toml", "[controller.ptsmc]\nt1_s = 0.0\n");
    assert!(
        m.starts_with("t1.toml:2:8: error: key `controller.ptsmc.t1_s`"),
        "{m}"
    );

    let m = refused_by_check_and_run(
        d,
        "incl.toml",
        "[orbit.classical]\ninclination_deg = 180.0\n",
    );
    assert!(
        m.contains("incl.toml:2:19: error: key `orbit.classical.inclination_deg`"),
        "{m}"
    );
    assert!(m.contains("[0, 180)"), "{m}");

    let m = refused_by_check_and_run(d, "unknown.toml", "name = \"x\"\n[orbit]\nwobble = 1.0\n");
    assert!(
        m.starts_with("unknown.toml:3:1: error: key `orbit.wobble`"),
        "{m}"
    );
    assert!(m.contains("unknown key"), "{m}");

    let m = refused_by_check_and_run(
        d,
        "typo.toml",
        "[orbit.classical]\na_m = 42164e3\ninclinaton_deg = 5.0\n",
    );
    assert!(
        m.starts_with("typo.toml:3:1: error: key `orbit.classical.inclinaton_deg`"),
        "{m}"
    );
    assert!(m.contains("did you mean `inclination_deg`?"), "{m}");

    let m = refused_by_check_and_run(d, "table.toml", "[simulaton]\nduration_s = 10.0\n");
    assert!(m.contains("did you mean `simulation`?"), "{m}");

    let m = refused_by_check_and_run(d, "choice.toml", "[controller]\nkind = \"ptsm\"\n");
    assert!(
        m.starts_with("choice.toml:2:8: error: key `controller.kind`"),
        "{m}"
    );
    assert!(m.contains("did you mean `ptsmc`?"), "{m}");

    // A misspelt allocation key: named, with the nearest valid one.
    let m = refused_by_check_and_run(
        d,
        "allocation.toml",
        "[actuator]\nlimit = \"allocated\"\n[allocation]\nchaser_voltage_max = 2e4\n",
    );
    assert!(
        m.starts_with("allocation.toml:4:1: error: key `allocation.chaser_voltage_max`"),
        "{m}"
    );
    assert!(m.contains("did you mean `chaser_voltage_max_v`?"), "{m}");
    // An out-of-range allocation value: the key, its unit and range.
    let m = refused_by_check_and_run(
        d,
        "voltage.toml",
        "[actuator]\nlimit = \"allocated\"\n[allocation]\nchaser_voltage_max_v = -2e4\n",
    );
    assert!(
        m.starts_with("voltage.toml:4:") && m.contains("key `allocation.chaser_voltage_max_v`"),
        "{m}"
    );
    assert!(m.contains(">= 0"), "{m}");

    // A missing file.
    let o = cdock(&["check", "nowhere.toml"], d);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("nowhere.toml"),
        "{}",
        text(&o.stderr)
    );
    let o = cdock(&["run", "nowhere.toml"], d);
    assert_eq!(o.status.code(), Some(2));

    // Bad arguments.
    let o = cdock(&["run", "--bogus"], d);
    assert_eq!(o.status.code(), Some(2));
    let o = cdock(&["sweep", "x.toml", "--threads", "0"], d);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn internal_failures_exit_1() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    // A separation impulse above escape speed drives the orbit open at t = 10 s: the
    // simulation fails (the scenario itself is valid).
    std::fs::write(
        d.join("steps.toml"),
        "[staging]\ninterval_s = 10.0\nv_sep_mps = 1e5\n",
    )
    .unwrap();
    let o = cdock(&["run", "steps.toml", "--out", "o"], d);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
    // It names the key behind it, where the file gives it, and the time (issue 24).
    assert!(
        text(&o.stderr).starts_with(
            "steps.toml:3:13: error: key `staging.v_sep_mps`: the run failed at t = 10 s"
        ),
        "{}",
        text(&o.stderr)
    );
    assert!(!d.join("o/summary.json").exists());
    // A results folder behind a file (`--out file/sub`) is a bad argument since issue 24
    // (exit 2: `user_files::an_out_path_through_a_file_is_a_bad_argument`).
}

#[test]
fn help_documents_the_exit_codes() {
    let tmp = tempfile::tempdir().unwrap();
    for args in [&["--help"][..], &["run", "--help"][..]] {
        let o = cdock(args, tmp.path());
        assert!(o.status.success());
        let s = text(&o.stdout);
        assert!(
            s.contains("Exit codes:") && s.contains("2  invalid input"),
            "{s}"
        );
    }
}

#[test]
fn docs_scenario_md_matches_the_generated_key_reference() {
    let tmp = tempfile::tempdir().unwrap();
    let o = cdock(&["keys"], tmp.path());
    assert!(o.status.success());
    let generated = text(&o.stdout);
    let page = std::fs::read_to_string(repo().join("docs/scenario.md")).unwrap();
    let begin = "<!-- BEGIN GENERATED: cdock keys -->\n";
    let end = "<!-- END GENERATED: cdock keys -->";
    let start = page.find(begin).expect("begin marker") + begin.len();
    let stop = page.find(end).expect("end marker");
    assert!(
        page[start..stop] == generated,
        "docs/scenario.md is out of date: regenerate the part between the markers with `cdock keys`"
    );
    // Every documented key appears in the demo's reference.
    assert!(generated.contains("| `inclination_deg` | float | deg | 0.05 | [0, 180) |"));
}

/// The pages whose examples are run: docs/*.md and README.md, in order.
fn doc_pages() -> Vec<std::path::PathBuf> {
    let mut pages: Vec<_> = std::fs::read_dir(repo().join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    pages.push(repo().join("README.md"));
    pages.sort();
    pages
}

/// Every `$ cdock ...` line of a fenced block in docs/*.md and README.md runs as written in
/// docs/examples/ (the files it names are shipped there) and prints exactly the lines that
/// follow it, up to the next `$` line or the block's end (a `# ...` after the command is a
/// comment for the reader). A message that changes fails here until the docs show it.
#[test]
fn the_documented_cdock_sessions_print_what_the_docs_show() {
    let examples = repo().join("docs/examples");
    let mut sessions = 0;
    for page in doc_pages() {
        let body = std::fs::read_to_string(&page).unwrap();
        let mut in_block = false;
        let mut current: Option<(String, Vec<String>)> = None;
        let mut done = Vec::new();
        for line in body.lines() {
            if line.starts_with("```") {
                in_block = !in_block;
                done.extend(current.take());
                continue;
            }
            if !in_block {
                continue;
            }
            if let Some(cmd) = line.strip_prefix("$ cdock ") {
                done.extend(current.take());
                let cmd = cmd.split(" #").next().unwrap().trim().to_owned();
                current = Some((cmd, Vec::new()));
            } else if let Some((_, out)) = current.as_mut() {
                out.push(line.to_owned());
            }
        }
        for (cmd, expected) in done {
            let args: Vec<&str> = cmd.split_whitespace().collect();
            let o = cdock(&args, &examples);
            let printed = format!("{}{}", text(&o.stdout), text(&o.stderr));
            assert_eq!(
                printed.lines().collect::<Vec<_>>(),
                expected,
                "{}: `cdock {cmd}` printed otherwise",
                page.display()
            );
            sessions += 1;
        }
    }
    assert!(sessions >= 3, "found {sessions} documented sessions");
}

/// Every ```toml block of docs/*.md and README.md that is a sweep file (a `[sweep]` table)
/// is one as written: `cdock check` accepts it, beside the scenario files it names, and
/// every case builds (no invalid case, no warning).
#[test]
fn the_documented_sweep_files_are_valid() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    for s in std::fs::read_dir(repo().join("scenarios")).unwrap() {
        let s = s.unwrap().path();
        if s.extension().is_some_and(|e| e == "toml") {
            std::fs::copy(&s, d.join(s.file_name().unwrap())).unwrap();
        }
    }
    let mut checked = 0;
    for page in doc_pages() {
        let body = std::fs::read_to_string(&page).unwrap();
        for (i, block) in body.split("```toml\n").skip(1).enumerate() {
            let block = block.split("```").next().unwrap();
            if !block.contains("[sweep]") {
                continue;
            }
            let name = format!("doc-{i}.toml");
            std::fs::write(d.join(&name), block).unwrap();
            let o = cdock(&["check", &name], d);
            let out = text(&o.stdout);
            assert_eq!(
                o.status.code(),
                Some(0),
                "{}: {}",
                page.display(),
                text(&o.stderr)
            );
            assert!(out.contains(": ok: sweep file"), "{out}");
            assert!(!out.contains("invalid"), "{}: {out}", page.display());
            assert!(text(&o.stderr).is_empty(), "{}", text(&o.stderr));
            checked += 1;
        }
    }
    assert!(checked >= 1, "no documented sweep file found");
}
