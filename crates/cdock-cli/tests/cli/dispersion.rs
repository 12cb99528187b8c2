//! `cdock sweep --plot`: the dispersion figures, their files and their legends against
//! `cases.csv`; sweeps where nothing docks or nothing runs.

use crate::common::*;

/// The figures of `cdock sweep --plot`, with their titles (after `NAME: `), as docs/cli.md
/// lists them.
const FIGURES: [(&str, &str); 5] = [
    ("docking_time_histogram", "docking time of the docked cases"),
    ("propellant_histogram", "propellant of the docked cases"),
    (
        "docking_time_vs_propellant",
        "time against propellant, by outcome",
    ),
    (
        "closest_approach_ecdf",
        "distribution of the closest approach",
    ),
    (
        "saturated_fraction_per_case",
        "saturated fraction per case and the guarantee",
    ),
];

/// Ideal actuation, T1 = T2 = 2 h: the 3000 s runs time out, the 20 000 s ones dock, the
/// negative masses are invalid; 2 x 3 x 2 = 12 cases.
const SMALL: &str = r#"
[sweep]
name = "small"
seed = 5
samples = 2

[scenario.controller.ptsmc]
t1_s = 7200.0
t2_s = 7200.0
[scenario.actuator]
limit = "none"

[[parameter]]
path = "simulation.duration_s"
values = [3000.0, 20000.0]

[[parameter]]
path = "chaser.mass_kg"
values = [150.0, 110.0, -1.0]

[[parameter]]
path = "chaser.offset_lvlh_m"
distribution = "normal"
mean = [0.0, -30.0, 0.0]
std = [1.0, 4.0, 1.0]
"#;

/// Decodes `dir/NAME.png` in full; returns its width and height.
fn png_size(dir: &Path, name: &str) -> (u32, u32) {
    let file = std::fs::File::open(dir.join(format!("{name}.png"))).unwrap();
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap_or_else(|e| panic!("{name}.png: {e}"));
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader
        .next_frame(&mut buf)
        .unwrap_or_else(|e| panic!("{name}.png: {e}"));
    // Not blank: a white page with the figure drawn on it.
    let px = &buf[..info.buffer_size()];
    assert!(px.iter().any(|&b| b < 128), "{name}.png has no dark pixel");
    (info.width, info.height)
}

fn manifest(dir: &Path) -> Vec<String> {
    std::fs::read_to_string(dir.join(".cdock-files"))
        .unwrap()
        .lines()
        .map(str::to_owned)
        .collect()
}

/// Outcome of each row of `dir/cases.csv`.
fn outcomes(dir: &Path) -> Vec<String> {
    let csv = std::fs::read_to_string(dir.join("cases.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = header.iter().position(|h| *h == "outcome").unwrap();
    lines
        .map(|l| l.split(',').nth(k).unwrap().to_owned())
        .collect()
}

fn figure_files() -> Vec<String> {
    FIGURES
        .iter()
        .flat_map(|(f, _)| [format!("{f}.png"), format!("{f}.svg")])
        .collect()
}

#[test]
fn sweep_plot_writes_the_figures_and_lists_them() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("small.toml"), SMALL).unwrap();
    let o = cdock(&["sweep", "small.toml", "--plot", "--out", "out"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = d.join("out");
    let stdout = text(&o.stdout);
    assert!(
        stdout.contains(&format!(
            "  figures: {} (.png and .svg)",
            FIGURES.map(|f| f.0).join(", ")
        )),
        "{stdout}"
    );
    for (fig, title) in FIGURES {
        assert_eq!(png_size(&out, fig), (1400, 900), "{fig}.png");
        let svg = std::fs::read_to_string(out.join(format!("{fig}.svg"))).unwrap();
        assert!(svg.contains(&format!("small: {title}")), "{fig}.svg title");
        assert!(
            svg.contains(r#"width="1400" height="900""#),
            "{fig}.svg size"
        );
    }
    let mut listed = manifest(&out);
    listed.sort();
    let mut want = figure_files();
    want.extend(["cases.csv".to_owned(), "stats.json".to_owned()]);
    want.sort();
    assert_eq!(listed, want);
    assert_no_stray_temp(&out);

    // The legends count what cases.csv says.
    let o = outcomes(&out);
    assert_eq!(o.len(), 12);
    let count = |name: &str| o.iter().filter(|x| *x == name).count();
    let (docked, timeout, invalid) = (count("docked"), count("timeout"), count("invalid"));
    assert_eq!(invalid, 4);
    assert!(docked > 0 && timeout > 0, "{o:?}");
    assert_eq!(docked + timeout + invalid, 12, "{o:?}");
    let svg = |f: &str| std::fs::read_to_string(out.join(format!("{f}.svg"))).unwrap();
    let hist = svg("docking_time_histogram");
    assert!(hist.contains(&format!("docked: {docked} of 12 cases")));
    assert!(hist.contains(&format!("not docked: {timeout} timeout")));
    assert!(
        hist.contains("\nnot run: 4 invalid,\n</text>") && hist.contains("\n0 failed\n</text>")
    );
    let scatter = svg("docking_time_vs_propellant");
    assert!(scatter.contains(&format!("docked ({docked})")));
    assert!(scatter.contains(&format!("timeout ({timeout})")));
    let ecdf = svg("closest_approach_ecdf");
    let completed = docked + timeout;
    assert!(ecdf.contains(&format!("({completed} completed cases,")));
    assert!(ecdf.contains(&format!("steps of 1/{completed})")));
    // The default spheres: R_t = R_c = 1 m.
    assert!(ecdf.contains("contact R_t + R_c = 2 m"));
    // Ideal actuation models no propellant.
    assert!(svg("propellant_histogram").contains("every case used 0 mg"));

    // Without --plot: no figure, and the ones listed before are removed.
    let o = cdock(&["sweep", "small.toml", "--out", "plain"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(!text(&o.stdout).contains("figures"));
    let plain = d.join("plain");
    for f in figure_files() {
        assert!(!plain.join(&f).exists(), "{f}");
    }
    let o = cdock(&["sweep", "small.toml", "--out", "out"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    for f in figure_files() {
        assert!(!out.join(&f).exists(), "stale {f}");
    }
    let mut listed = manifest(&out);
    listed.sort();
    assert_eq!(listed, ["cases.csv", "stats.json"]);
}

/// A sweep where no case docks draws the three figures of the completed cases and says
/// why the histograms are missing; one where no case runs draws none and says why; both
/// exit 0 with their cases.csv and stats.json.
#[test]
fn sweeps_without_docked_or_completed_cases_skip_figures_with_a_note() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let short = "[sweep]\nname = \"short\"\n[scenario.simulation]\nduration_s = 120.0\n\
                 [[parameter]]\npath = \"chaser.mass_kg\"\nvalues = [150.0, 130.0, -5.0]\n";
    std::fs::write(d.join("short.toml"), short).unwrap();
    let o = cdock(&["sweep", "short.toml", "--plot", "--out", "short"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let stdout = text(&o.stdout);
    assert!(
        stdout.contains(
            "  figures: docking_time_vs_propellant, closest_approach_ecdf, \
             saturated_fraction_per_case (.png and .svg)"
        ),
        "{stdout}"
    );
    for f in ["docking_time_histogram", "propellant_histogram"] {
        assert!(
            stdout.contains(&format!("  figure skipped: {f}: no case docked")),
            "{stdout}"
        );
        assert!(!d.join(format!("short/{f}.png")).exists());
    }
    let dir = d.join("short");
    for f in ["closest_approach_ecdf", "saturated_fraction_per_case"] {
        assert_eq!(png_size(&dir, f), (1400, 900));
    }
    let sat = std::fs::read_to_string(dir.join("saturated_fraction_per_case.svg")).unwrap();
    let has_line = |line: &str| sat.contains(&format!("\n{line}\n</text>"));
    assert!(has_line("not run: invalid or failed"), "the invalid case");
    assert!(has_line("1 case, crosses at 0"));
    assert!(has_line("undecided: ended before T1 + T2") && has_line("2 cases"));

    let none = "[sweep]\nname = \"none\"\n[[parameter]]\npath = \"chaser.mass_kg\"\n\
                values = [-1.0, -2.0]\n";
    std::fs::write(d.join("none.toml"), none).unwrap();
    let o = cdock(&["sweep", "none.toml", "--plot", "--out", "none"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let stdout = text(&o.stdout);
    for (f, _) in FIGURES {
        assert!(
            stdout.contains(&format!(
                "  figure skipped: {f}: no case completed (2 invalid, 0 failed)"
            )),
            "{stdout}"
        );
    }
    assert!(d.join("none/cases.csv").is_file() && d.join("none/stats.json").is_file());
    assert_eq!(manifest(&d.join("none")).len(), 2);
}
