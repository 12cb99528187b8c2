//! `cdock sweep`: run every case of a sweep in parallel and write cases.csv and
//! stats.json.
//!
//! Cases run on the core's [`Runner`] with `--threads` workers; each case's scenario and
//! random values depend only on its index (see [`cdock_core::scenario::sweep`], which the
//! Python package's `SweepPlan` uses too), every case is built once and run by
//! [`Sweep::run`], and results are collected in index order, so both files are
//! byte-identical for any thread count.

use std::path::PathBuf;

use cdock_core::check::Num;
use cdock_core::results::fmt_f64;
use cdock_core::scenario::report::{CONFIDENCES, DispersionReport, Rate, percentile};
use cdock_core::scenario::sweep::CaseRun;
use cdock_core::scenario::{CaseOutcome, Hooks, Runner, RunnerError, Sweep};
use cdock_core::sim::{Guarantee, KnowledgeSummary, Outcome, PlasmaSummary};
use serde::Serialize;

use crate::args::SweepArgs;
use crate::error::CliError;
use crate::figures::dispersion;
use crate::load::load_sweep;
use crate::output::{Files, NewResults, write_atomic, write_json};
use crate::progress::Progress;

/// cases.csv.
pub const CASES: &str = "cases.csv";
/// stats.json.
pub const STATS: &str = "stats.json";

/// Runs the sweep and writes its folder.
pub fn sweep(args: &SweepArgs) -> Result<(), CliError> {
    let (sweep, n) = load_sweep(&args.sweep)?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("results").join(&sweep.name));
    // The new results go to a staging folder, swapped in when complete.
    let files =
        Files::new(&[CASES, STATS], STATS).with_optional(&dispersion::file_names(), args.plot);
    let new = NewResults::begin(&out, &files)?;

    let runner = runner_for(args.threads, n)?;
    eprintln!(
        "sweep `{}`: {n} case(s) on {} thread(s), base {}",
        sweep.name,
        runner.threads(),
        sweep.base_label
    );
    let progress = Progress::new(n as u64, "cases");
    let tick = || progress.inc();
    let untouched = format!("the results in {} are unchanged", out.display());
    let runs = crate::interrupt::armed(&untouched, |cancel| {
        let hooks = Hooks {
            progress: &tick,
            cancel: Some(cancel),
        };
        sweep.run(&runner, hooks)
    });
    progress.finish();
    let runs = runs?;

    let csv = cases_csv(&sweep, &runs).map_err(|e| CliError::write(&out.join(CASES), e))?;
    write_atomic(&new.file(CASES), &csv)?;
    let stats = stats(&sweep, &runs);
    write_json(&new.file(STATS), &stats)?;
    let figures = args
        .plot
        .then(|| dispersion::draw_all(new.dir(), &sweep, &runs));
    let figures = figures.transpose()?;
    new.commit()?;
    println!(
        "sweep `{}`: {} of {} case(s) docked ({:.1} %), {} invalid, {} failed",
        sweep.name,
        stats.outcomes.docked,
        stats.cases,
        100.0 * stats.success_rate,
        stats.outcomes.invalid,
        stats.outcomes.failed
    );
    if let (Some(t), Some(dv)) = (&stats.docking_time_s, &stats.delta_v_mps) {
        println!(
            "  docking time median {:.0} s (p5 {:.0}, p95 {:.0}); delta-v median {:.4e} m/s (p95 {:.4e})",
            t.p50, t.p5, t.p95, dv.p50, dv.p95
        );
        if let Some(p) = stats.propellant_kg.as_ref().filter(|p| p.max > 0.0) {
            println!(
                "  propellant median {:.3} mg (p5 {:.3}, p95 {:.3})",
                p.p50 * 1e6,
                p.p5 * 1e6,
                p.p95 * 1e6
            );
        }
    }
    print_report(&stats.report);
    println!("  results: {} ({CASES}, {STATS})", out.display());
    figures.iter().for_each(dispersion::Drawn::print);
    Ok(())
}

/// The runner of `--threads` for `cases` cases: no thread without a case to run (the
/// results do not depend on the count).
pub(crate) fn runner_for(threads: Option<u32>, cases: usize) -> Result<Runner, CliError> {
    let threads = threads.map(|t| (t as usize).min(cases.max(1)));
    Runner::new(threads).map_err(|e| match e {
        RunnerError::Threads(_) => CliError::Input(format!("error: --threads: {e}")),
        RunnerError::Start(_) => CliError::Internal(format!("error: {e}")),
    })
}

/// Prints the dispersion report: the two rates with their lower bounds, then one line per
/// metric (in its unit, over its cases).
fn print_report(report: &DispersionReport) {
    println!("  {}", rate_line("docked", &report.docked));
    println!("  {}", rate_line("guarantee held", &report.guarantee_held));
    if report.metrics.is_empty() {
        return;
    }
    let width = report
        .metrics
        .iter()
        .map(|m| m.name.len())
        .max()
        .unwrap_or(6);
    println!(
        "  {:<width$} {:<5} {:<9} {:>5} {:>12} {:>12} {:>12} {:>12} {:>12}",
        "metric", "unit", "over", "n", "mean", "std", "mean+3s", "p99.865", "max"
    );
    for m in &report.metrics {
        let s = &m.stats;
        let cells: Vec<String> = [s.mean, s.std, s.mean_plus_3sigma, s.p99_865, s.max]
            .iter()
            .map(|x| format!("{:>12}", Num(*x).to_string()))
            .collect();
        println!(
            "  {:<width$} {:<5} {:<9} {:>5} {}",
            m.name,
            m.unit,
            m.over.name(),
            s.count,
            cells.join(" ")
        );
    }
}

/// `docked 128/128 = 100.00 % (>= 98.21 % at 90 %, >= 97.68 % at 95 %)`: the bounds
/// rounded down to the digits shown (a lower bound is never shown above its value).
fn rate_line(what: &str, r: &Rate) -> String {
    let floor = |p: f64| (p * 1e4).floor() / 100.0;
    let [c90, c95] = CONFIDENCES.map(|c| c * 100.0);
    format!(
        "{what} {}/{} = {:.2} % (>= {:.2} % at {c90:.0} %, >= {:.2} % at {c95:.0} %)",
        r.successes,
        r.cases,
        100.0 * r.rate,
        floor(r.lower_90),
        floor(r.lower_95),
    )
}

/// Columns after the parameters.
const OUTCOME_COLUMNS: &[&str] = &[
    "outcome",
    "docked",
    "end_time_s",
    "docking_time_s",
    "delta_v_mps",
    "saturated_fraction",
    "guarantee",
    "final_position_error_m",
    "min_distance_m",
    "peak_demand_mps2",
    "final_mass_kg",
    "propellant_kg",
    "coulomb_impulse_ns",
    "peak_current_a",
    "message",
];

/// Columns after `message` when some case ran in a plasma (`[environment.plasma]`), from
/// its summary; empty for a case without one.
const PLASMA_COLUMNS: &[&str] = &[
    "max_potential_error_v",
    "peak_gun_current_a",
    "gun_energy_j",
    "peak_target_gun_required_a",
    "target_gun_energy_j",
    "target_gun_short_steps",
];

/// Columns after the plasma's when some case ran with `[uncertainty]`: its largest
/// knowledge errors; empty for a case without the table.
const KNOWLEDGE_COLUMNS: &[&str] = &[
    "max_navigation_position_error_m",
    "max_navigation_velocity_error_mps",
    "max_potential_sensing_error_v",
    "max_force_error_n",
];

fn knowledge_cells(k: Option<&KnowledgeSummary>) -> Vec<String> {
    k.map_or_else(
        || vec![String::new(); KNOWLEDGE_COLUMNS.len()],
        |k| {
            vec![
                fmt_f64(k.max_navigation_position_error_m),
                fmt_f64(k.max_navigation_velocity_error_mps),
                fmt_f64(k.max_potential_sensing_error_v),
                fmt_f64(k.max_force_error_n),
            ]
        },
    )
}

fn plasma_cells(p: Option<&PlasmaSummary>) -> Vec<String> {
    p.map_or_else(
        || vec![String::new(); PLASMA_COLUMNS.len()],
        |p| {
            vec![
                fmt_f64(p.max_potential_error_v),
                fmt_f64(p.peak_gun_current_a),
                fmt_f64(p.gun_energy_j),
                fmt_f64(p.peak_target_gun_required_a),
                fmt_f64(p.target_gun_energy_j),
                p.target_gun_short_steps.to_string(),
            ]
        },
    )
}

fn value_cell(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(x) => fmt_f64(*x),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// The outcome's name and message, for a case that did not complete.
fn not_ran(outcome: &CaseOutcome) -> Option<(&'static str, String)> {
    match outcome {
        CaseOutcome::Ran(_) => None,
        CaseOutcome::Invalid(e) => Some(("invalid", e.describe())),
        CaseOutcome::Failed(e) => Some(("failed", e.to_string())),
        CaseOutcome::Cancelled => Some(("cancelled", String::new())),
        _ => Some(("failed", format!("{outcome:?}"))),
    }
}

pub(crate) fn cases_csv(sweep: &Sweep, runs: &[CaseRun]) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["case".to_owned()];
    header.extend(sweep.parameter_columns());
    header.extend(OUTCOME_COLUMNS.iter().map(|s| (*s).to_owned()));
    let plasma = runs
        .iter()
        .any(|r| matches!(&r.outcome, CaseOutcome::Ran(s) if s.plasma.is_some()));
    if plasma {
        header.extend(PLASMA_COLUMNS.iter().map(|s| (*s).to_owned()));
    }
    let knowledge = runs
        .iter()
        .any(|r| matches!(&r.outcome, CaseOutcome::Ran(s) if s.uncertainty.is_some()));
    if knowledge {
        header.extend(KNOWLEDGE_COLUMNS.iter().map(|s| (*s).to_owned()));
    }
    w.write_record(&header)?;
    for run in runs {
        let case = &run.case;
        let mut row = vec![case.index.to_string()];
        row.extend(sweep.case_cells(case).iter().map(value_cell));
        if let CaseOutcome::Ran(s) = &run.outcome {
            let docked = s.outcome == Outcome::Docked;
            row.extend([
                s.outcome.name().to_owned(),
                u8::from(docked).to_string(),
                fmt_f64(s.end_time_s),
                if docked {
                    fmt_f64(s.end_time_s)
                } else {
                    String::new()
                },
                fmt_f64(s.delta_v_mps),
                fmt_f64(s.saturated_fraction),
                s.guarantee.name().to_owned(),
                fmt_f64(s.final_position_error_m),
                fmt_f64(s.min_distance_m),
                fmt_f64(s.peak_demand_mps2),
                fmt_f64(s.final_mass_kg),
                fmt_f64(s.propellant_kg),
                fmt_f64(s.coulomb_impulse_ns),
                fmt_f64(s.peak_current_a),
                String::new(),
            ]);
            if plasma {
                row.extend(plasma_cells(s.plasma.as_ref()));
            }
            if knowledge {
                row.extend(knowledge_cells(
                    s.uncertainty.as_ref().map(|u| &u.knowledge),
                ));
            }
        } else if let Some((name, message)) = not_ran(&run.outcome) {
            row.push(name.to_owned());
            row.push("0".to_owned());
            row.extend(std::iter::repeat_n(
                String::new(),
                OUTCOME_COLUMNS.len() - 3,
            ));
            row.push(message);
            if plasma {
                row.extend(plasma_cells(None));
            }
            if knowledge {
                row.extend(knowledge_cells(None));
            }
        }
        w.write_record(&row)?;
    }
    w.into_inner().map_err(|e| csv::Error::from(e.into_error()))
}

/// stats.json.
#[derive(Debug, Serialize)]
struct Stats {
    name: String,
    base: String,
    seed: u64,
    cases: usize,
    outcomes: Outcomes,
    /// Docked cases / all cases.
    success_rate: f64,
    /// Cases whose predefined-time guarantee held / all cases.
    guarantee_held_rate: f64,
    /// Over docked cases (null if none docked).
    docking_time_s: Option<Percentiles>,
    /// Over docked cases (null if none docked).
    delta_v_mps: Option<Percentiles>,
    /// Propellant used, kg, over docked cases (null if none docked; 0 for ideal
    /// actuation, which does not model propellant).
    propellant_kg: Option<Percentiles>,
    /// Over completed runs (null if none completed).
    saturated_fraction: Option<Percentiles>,
    /// How the percentiles are computed.
    percentile_method: &'static str,
    /// The dispersion report: rates with their lower confidence bounds, the statistics
    /// of each figure of merit.
    report: DispersionReport,
}

#[derive(Debug, Default, Serialize)]
struct Outcomes {
    docked: usize,
    timeout: usize,
    collision: usize,
    soft_contact: usize,
    arcing: usize,
    stopped_saturated: usize,
    invalid: usize,
    failed: usize,
}

#[derive(Debug, Serialize)]
struct Percentiles {
    count: usize,
    min: f64,
    p5: f64,
    p25: f64,
    p50: f64,
    p75: f64,
    p95: f64,
    max: f64,
    mean: f64,
}

fn percentiles(mut v: Vec<f64>) -> Option<Percentiles> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    Some(Percentiles {
        count: v.len(),
        min: v[0],
        p5: percentile(&v, 5.0),
        p25: percentile(&v, 25.0),
        p50: percentile(&v, 50.0),
        p75: percentile(&v, 75.0),
        p95: percentile(&v, 95.0),
        max: v[v.len() - 1],
        mean: v.iter().sum::<f64>() / v.len() as f64,
    })
}

fn stats(sweep: &Sweep, runs: &[CaseRun]) -> Stats {
    let mut o = Outcomes::default();
    let (mut times, mut dvs, mut sats, mut props) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut held = 0;
    for r in runs {
        match &r.outcome {
            CaseOutcome::Ran(s) => {
                sats.push(s.saturated_fraction);
                held += usize::from(s.guarantee == Guarantee::Held);
                match s.outcome {
                    Outcome::Docked => {
                        o.docked += 1;
                        times.push(s.end_time_s);
                        dvs.push(s.delta_v_mps);
                        props.push(s.propellant_kg);
                    }
                    Outcome::Timeout => o.timeout += 1,
                    Outcome::Collision => o.collision += 1,
                    Outcome::SoftContact => o.soft_contact += 1,
                    Outcome::Arcing => o.arcing += 1,
                    Outcome::StoppedSaturated => o.stopped_saturated += 1,
                }
            }
            CaseOutcome::Invalid(_) => o.invalid += 1,
            _ => o.failed += 1,
        }
    }
    let n = runs.len().max(1) as f64;
    Stats {
        name: sweep.name.clone(),
        base: sweep.base_label.clone(),
        seed: sweep.seed,
        cases: runs.len(),
        success_rate: o.docked as f64 / n,
        guarantee_held_rate: held as f64 / n,
        outcomes: o,
        docking_time_s: percentiles(times),
        delta_v_mps: percentiles(dvs),
        propellant_kg: percentiles(props),
        saturated_fraction: percentiles(sats),
        percentile_method: "linear interpolation between closest ranks (numpy default)",
        report: DispersionReport::new(runs),
    }
}
