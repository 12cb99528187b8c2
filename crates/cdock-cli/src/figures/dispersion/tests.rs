//! The sweep figures draw the sweep's data: checked against `cases.csv` of a real sweep
//! and against brute-force counts; and they are drawn (or skipped) for any sweep.

use super::*;
use cdock_core::scenario::{Hooks, Runner};

/// 2 durations x 2 chaser radii x 3 masses (one invalid) x 2 offset draws: 24 cases,
/// 8 invalid; the short runs time out, the long ones dock.
const SWEEP: &str = r#"
[sweep]
name = "figs"
seed = 11
samples = 2

[scenario.controller.ptsmc]
t1_s = 7200.0
t2_s = 7200.0
[scenario.actuator]
limit = "none"
[scenario.geometry]
radius_target_m = 1.5

[[parameter]]
path = "simulation.duration_s"
values = [3000.0, 20000.0]

[[parameter]]
path = "geometry.radius_chaser_m"
values = [0.5, 0.25]

[[parameter]]
path = "chaser.mass_kg"
values = [150.0, 120.0, -1.0]

[[parameter]]
path = "chaser.offset_lvlh_m"
distribution = "normal"
mean = [0.0, -30.0, 0.0]
std = [1.0, 5.0, 1.0]
"#;

/// The rows of a CSV text as maps from column name to cell.
fn rows(csv_bytes: &[u8]) -> Vec<std::collections::HashMap<String, String>> {
    let mut r = csv::Reader::from_reader(csv_bytes);
    let header: Vec<String> = r.headers().unwrap().iter().map(str::to_owned).collect();
    r.records()
        .map(|rec| {
            header
                .iter()
                .cloned()
                .zip(rec.unwrap().iter().map(str::to_owned))
                .collect()
        })
        .collect()
}

fn num(row: &std::collections::HashMap<String, String>, key: &str) -> f64 {
    row[key]
        .parse()
        .unwrap_or_else(|_| panic!("{key} = {:?}", row[key]))
}

/// Seconds per unit of a time axis whose largest value is `t_max_s`, as the figures of
/// a run choose it (written out: h above 3 h, min above 3 min).
fn unit_of(t_max_s: f64) -> f64 {
    if t_max_s > 10_800.0 {
        3600.0
    } else if t_max_s > 180.0 {
        60.0
    } else {
        1.0
    }
}

/// Counts of `values` in `[edges[i], edges[i + 1])`, the last bin closed: by comparison
/// with every edge, not by index arithmetic.
fn brute_counts(values: &[f64], edges: &[f64]) -> Vec<usize> {
    let k = edges.len() - 1;
    (0..k)
        .map(|i| {
            values
                .iter()
                .filter(|&&x| x >= edges[i] && (x < edges[i + 1] || (i == k - 1 && x <= edges[k])))
                .count()
        })
        .collect()
}

/// Bin edges `lo + (hi - lo) i / k` (one unit either side of equal ends) and `k`
/// `ceil(sqrt(n))`, written out.
fn assert_histogram(values: &[f64], h: &Histogram) {
    let k = (values.len() as f64).sqrt().ceil() as usize;
    assert_eq!(
        h.counts.len(),
        k.min(MAX_BINS),
        "bins for {} values",
        values.len()
    );
    let k = h.counts.len();
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (lo, hi) = if lo == hi {
        (lo - 0.5, hi + 0.5)
    } else {
        (lo, hi)
    };
    for (i, e) in h.edges.iter().enumerate() {
        let want = lo + (hi - lo) * i as f64 / k as f64;
        assert!(
            (e - want).abs() <= 1e-12 * (hi - lo).max(lo.abs()),
            "edge {i}: {e} against {want}"
        );
    }
    assert_eq!(h.edges[0], lo);
    assert_eq!(h.edges[k], hi);
    assert_eq!(h.counts, brute_counts(values, &h.edges));
    assert_eq!(h.counts.iter().sum::<usize>(), values.len());
}

#[test]
fn histograms_count_like_a_brute_force_count() {
    // Values on the edges, equal values, one value, negative values, many values.
    let grid: Vec<f64> = (0..=40).map(|i| f64::from(i) * 0.25).collect();
    let spread: Vec<f64> = (0..997)
        .map(|i| (f64::from(i) * 0.618_033_988_749_895).fract() * 7.3 - 2.0)
        .collect();
    let many: Vec<f64> = (0..10_000).map(|i| f64::from(i % 101).powi(2)).collect();
    for values in [
        grid,
        spread,
        many,
        vec![3.0],
        vec![2.5; 7],
        vec![0.0, 0.0, 1e-9],
        vec![-1.0, 1.0],
        vec![0.1, 0.2, 0.30000000000000004, 0.3],
    ] {
        let h = Histogram::of(&values).unwrap();
        assert_histogram(&values, &h);
    }
    assert_eq!(Histogram::of(&[]), None);
    assert_eq!(Histogram::of(&[f64::NAN]), None);
    assert_eq!(bins_for(0), 1);
    assert_eq!(bins_for(16), 4);
    assert_eq!(bins_for(17), 5);
    assert_eq!(bins_for(1_000_000), MAX_BINS);
}

/// The data each figure draws are the sweep's rows of `cases.csv` (written by the
/// sweep command's own writer), recomputed here from its text: the histograms' counts
/// from `docking_time_s` and `propellant_kg` of the docked rows, the scatter's points,
/// the ECDF of `min_distance_m` of the completed rows (steps of 1/N up to 1), the
/// contact distances `R_t + R_c` the sweep file sets (1.5 m + 0.25 or 0.5 m), and the
/// saturated fraction and verdict of every case.
#[test]
fn the_plotted_data_are_the_rows_of_cases_csv() {
    let sweep = Sweep::parse(SWEEP, "figs.toml", "figs", |_| unreachable!()).unwrap();
    let runner = Runner::new(Some(1)).unwrap();
    let runs = sweep.run(&runner, Hooks::default());
    let csv = crate::cmd::sweep::cases_csv(&sweep, &runs).unwrap();
    let rows = rows(&csv);
    assert_eq!(rows.len(), 24);
    let d = SweepData::new(&sweep, &runs);
    assert_eq!(d.cases, 24);

    let outcome = |r: &std::collections::HashMap<String, String>| r["outcome"].clone();
    let docked: Vec<_> = rows.iter().filter(|r| outcome(r) == "docked").collect();
    let completed: Vec<_> = rows
        .iter()
        .filter(|r| !["invalid", "failed", "cancelled"].contains(&outcome(r).as_str()))
        .collect();
    let invalid = rows.iter().filter(|r| outcome(r) == "invalid").count();
    assert_eq!(invalid, 8);
    assert_eq!(d.invalid.len(), 8);
    assert_eq!(completed.len(), 16);
    assert!(docked.len() >= 4, "{} docked", docked.len());
    assert!(
        completed.iter().any(|r| outcome(r) == "timeout"),
        "the short runs time out"
    );

    // Docking time: the docked rows' docking_time_s in the axis unit.
    let t: Vec<f64> = docked.iter().map(|r| num(r, "docking_time_s")).collect();
    let tu = unit_of(t.iter().copied().fold(0.0, f64::max));
    let t: Vec<f64> = t.iter().map(|x| x / tu).collect();
    let (plotted, plotted_tu, _) = docking_times(&d);
    assert_eq!(plotted_tu, tu);
    assert_eq!(plotted, t);
    let h = Histogram::of(&plotted).unwrap();
    assert_histogram(&t, &h);
    assert_eq!(h.counts.iter().sum::<usize>(), docked.len());

    // Propellant (0 for ideal actuation: one unit either side).
    let p: Vec<f64> = docked
        .iter()
        .map(|r| num(r, "propellant_kg") * 1e6)
        .collect();
    assert_eq!(propellants_mg(&d), p);
    assert_histogram(&p, &Histogram::of(&p).unwrap());

    // Scatter: every completed row, its outcome, propellant and end time.
    let t_end_max = completed
        .iter()
        .map(|r| num(r, "end_time_s"))
        .fold(0.0, f64::max);
    let tu = unit_of(t_end_max);
    let (points, _, _) = scatter_points(&d);
    let want: Vec<(String, f64, f64)> = completed
        .iter()
        .map(|r| {
            (
                outcome(r),
                num(r, "propellant_kg") * 1e6,
                num(r, "end_time_s") / tu,
            )
        })
        .collect();
    let got: Vec<(String, f64, f64)> = points
        .iter()
        .map(|(o, p, t)| (o.name().to_owned(), *p, *t))
        .collect();
    assert_eq!(got, want);

    // ECDF of the closest approach: sorted values, up by 1/N, ending at 1.
    let mut md: Vec<f64> = completed.iter().map(|r| num(r, "min_distance_m")).collect();
    md.sort_by(f64::total_cmp);
    let e = ecdf(
        &d.completed
            .iter()
            .map(|c| c.min_distance_m)
            .collect::<Vec<_>>(),
    );
    assert_eq!(e.len(), md.len());
    let n = md.len() as f64;
    for (i, ((x, f), want_x)) in e.iter().zip(&md).enumerate() {
        assert_eq!(x, want_x);
        let want_f = (i + 1) as f64 / n;
        assert!((f - want_f).abs() < 1e-15, "step {i}: {f}");
        let prev = if i == 0 { 0.0 } else { e[i - 1].1 };
        assert!((f - prev - 1.0 / n).abs() < 1e-15, "step {i} rises by 1/N");
    }
    assert_eq!(e.last().unwrap().1, 1.0);
    // Contact distances: R_t = 1.5 m with R_c = 0.25 or 0.5 m.
    assert_eq!(d.contacts(), vec![1.75, 2.0]);
    for (c, row) in d.completed.iter().zip(&completed) {
        let r_c = row["geometry.radius_chaser_m"].parse::<f64>().unwrap();
        assert_eq!(c.contact_m, Some(1.5 + r_c), "case {}", c.index);
    }
    // Docked cases come no closer than the contact distance.
    for c in d.completed.iter().filter(|c| c.outcome == Outcome::Docked) {
        assert!(c.min_distance_m >= c.contact_m.unwrap(), "case {}", c.index);
    }

    // Saturated fraction per case: one stem per case at its index.
    let (st, group) = stems(&d);
    assert_eq!(group, 1);
    assert_eq!(st.len(), 24);
    for (s, row) in st.iter().zip(&rows) {
        assert_eq!(s.x, num(row, "case"));
        if completed.iter().any(|r| r["case"] == row["case"]) {
            assert_eq!(s.percent, 100.0 * num(row, "saturated_fraction"));
            assert_eq!(
                s.verdict.map(Guarantee::name),
                Some(row["guarantee"].as_str())
            );
        } else {
            assert_eq!((s.percent, s.verdict), (0.0, None));
        }
    }

    // Every figure is drawn.
    let tmp = tempfile::tempdir().unwrap();
    let drawn = draw_all(tmp.path(), &sweep, &runs).unwrap();
    assert!(drawn.skipped.is_empty(), "{:?}", drawn.skipped);
    assert_eq!(
        drawn.names,
        SweepFigure::ALL.map(SweepFigure::name).to_vec()
    );
    let svg = std::fs::read_to_string(tmp.path().join("closest_approach_ecdf.svg")).unwrap();
    assert!(has_line(&svg, "contact R_t + R_c of the cases:"));
    assert!(has_line(&svg, "1.75 m, 2 m"), "both contacts listed");
    assert!(has_line(&svg, "not docked: 8 timeout"));
}

/// Whether `svg` has a text element of exactly `line` (plotters writes one per line).
fn has_line(svg: &str, line: &str) -> bool {
    svg.contains(&format!("\n{line}\n</text>"))
}

fn case(index: usize, outcome: Outcome, guarantee: Guarantee, sat: f64) -> Completed {
    Completed {
        index,
        outcome,
        guarantee,
        end_time_s: 1000.0 + 37.0 * index as f64,
        propellant_kg: 1e-6 * (index % 17) as f64,
        min_distance_m: 2.0 + 0.01 * (index % 13) as f64,
        saturated_fraction: sat,
        contact_m: Some(2.0),
    }
}

fn data(cases: usize, completed: Vec<Completed>, invalid: Vec<usize>) -> SweepData {
    let done: HashSet<usize> = completed
        .iter()
        .map(|c| c.index)
        .chain(invalid.iter().copied())
        .collect();
    SweepData {
        name: "synthetic".to_owned(),
        cases,
        completed,
        invalid,
        failed: (0..cases).filter(|i| !done.contains(i)).collect(),
    }
}

/// No docked case: the histograms are skipped with the reason, the rest drawn; no
/// completed case: every figure skipped; every outcome and verdict at once; a sweep
/// of 20 000 cases draws at most MAX_STEMS stems, each the largest of its group with its
/// worst verdict.
#[test]
fn figures_are_drawn_or_skipped_for_any_sweep() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let timeouts = data(
        3,
        (0..2)
            .map(|i| case(i, Outcome::Timeout, Guarantee::Undecided, 0.0))
            .collect(),
        vec![],
    );
    let drawn = draw_data(dir, &timeouts).unwrap();
    assert_eq!(
        drawn.names,
        [
            "docking_time_vs_propellant",
            "closest_approach_ecdf",
            "saturated_fraction_per_case"
        ]
    );
    assert_eq!(
        drawn.skipped,
        [
            "docking_time_histogram: no case docked",
            "propellant_histogram: no case docked"
        ]
    );
    assert!(!dir.join("docking_time_histogram.png").exists());
    let svg = std::fs::read_to_string(dir.join("saturated_fraction_per_case.svg")).unwrap();
    assert!(
        has_line(&svg, "not run: invalid or failed"),
        "the failed case"
    );
    assert!(has_line(&svg, "1 case, crosses at 0"));

    let none = data(2, vec![], vec![0]);
    let drawn = draw_data(dir, &none).unwrap();
    assert!(drawn.names.is_empty());
    assert_eq!(drawn.skipped.len(), 5);
    assert!(
        drawn.skipped[0].ends_with("no case completed (1 invalid, 1 failed)"),
        "{:?}",
        drawn.skipped
    );

    let outcomes = [
        (Outcome::Docked, Guarantee::Held, 0.0),
        (Outcome::Docked, Guarantee::VoidSaturated, 0.12),
        (Outcome::Timeout, Guarantee::Missed, 0.0),
        (Outcome::Collision, Guarantee::VoidSaturated, 0.3),
        (Outcome::SoftContact, Guarantee::NotApplicable, 0.0),
        (Outcome::Arcing, Guarantee::Held, 0.0),
        (Outcome::StoppedSaturated, Guarantee::VoidSaturated, 0.001),
    ];
    let all = data(
        9,
        outcomes
            .iter()
            .enumerate()
            .map(|(i, &(o, g, s))| case(i, o, g, s))
            .collect(),
        vec![8],
    );
    let drawn = draw_data(dir, &all).unwrap();
    assert_eq!(drawn.names.len(), 5, "{:?}", drawn.skipped);
    let svg = std::fs::read_to_string(dir.join("docking_time_vs_propellant.svg")).unwrap();
    for label in [
        "docked (2)",
        "timeout (1)",
        "collision (1)",
        "soft_contact (1)",
        "arcing (1)",
        "stopped_saturated (1)",
        "not run: 1 invalid,",
        "1 failed",
    ] {
        assert!(has_line(&svg, label), "{label}");
    }
    let svg = std::fs::read_to_string(dir.join("closest_approach_ecdf.svg")).unwrap();
    for label in [
        "not docked: 1 collision, 1 soft_contact,",
        "1 timeout, 1 arcing,",
        "1 stopped_saturated",
    ] {
        assert!(has_line(&svg, label), "{label}");
    }
    let svg = std::fs::read_to_string(dir.join("saturated_fraction_per_case.svg")).unwrap();
    assert!(svg.contains("in 3 of 7 completed cases"));
    assert!(has_line(&svg, "guarantee void: saturated") && has_line(&svg, "3 cases"));
    assert!(has_line(&svg, "guarantee held") && has_line(&svg, "2 cases"));

    // 20 000 cases: stems of 14 cases (the last one shorter).
    let n = 20_000;
    let many = data(
        n,
        (0..n)
            .filter(|i| i % 10 != 9)
            .map(|i| {
                let void = i % 1000 == 3;
                let g = if void {
                    Guarantee::VoidSaturated
                } else {
                    Guarantee::Held
                };
                case(i, Outcome::Docked, g, if void { 0.05 } else { 0.0 })
            })
            .collect(),
        vec![],
    );
    let (st, group) = stems(&many);
    assert_eq!(group, n.div_ceil(MAX_STEMS));
    assert_eq!(st.len(), n.div_ceil(group));
    assert!(st.len() <= MAX_STEMS);
    let void_stems: Vec<&Stem> = st
        .iter()
        .filter(|s| s.verdict == Some(Guarantee::VoidSaturated))
        .collect();
    assert_eq!(void_stems.len(), 20);
    for s in &void_stems {
        assert_eq!(s.percent, 5.0);
    }
    assert!(
        st.iter().all(|s| s.verdict.is_some()),
        "no group is all failed"
    );
    let drawn = draw_data(dir, &many).unwrap();
    assert_eq!(drawn.names.len(), 5);
    for name in drawn.names {
        let bytes = std::fs::metadata(dir.join(format!("{name}.svg")))
            .unwrap()
            .len();
        assert!(bytes < 3_000_000, "{name}.svg: {bytes} bytes");
    }
}

#[test]
fn every_sweep_figure_has_its_file_names() {
    let names = file_names();
    for fig in SweepFigure::ALL {
        for ext in ["png", "svg"] {
            let f = format!("{}.{ext}", fig.name());
            assert!(names.contains(&f.as_str()), "{f}");
        }
    }
    assert_eq!(names.len(), 2 * SweepFigure::ALL.len());
    // No name of a run's figure: a folder may hold both.
    for n in super::super::file_names() {
        assert!(!names.contains(&n), "{n}");
    }
}
