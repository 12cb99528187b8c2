//! `cdock design`: the shortest predefined-time horizon `T1 + T2` that keeps the
//! guarantee over a sweep's cases at a target fraction and confidence (the core's
//! [`cdock_core::scenario::design`]: the search, the settings of the sweep file's
//! `[design]` table, every horizon run on the same draws); writes design.json.

use std::path::PathBuf;

use cdock_core::check::Num;
use cdock_core::check::names::check_folder_name;
use cdock_core::scenario::design::{
    DesignError, DesignReport, Evaluation, Horizon, Observer, Tally, design,
};

use crate::args::DesignArgs;
use crate::error::CliError;
use crate::load::load_sweep;
use crate::output::{Files, NewResults, write_json};
use crate::progress::Progress;

/// design.json.
pub const DESIGN: &str = "design.json";

/// Progress on stderr: a bar (or lines) per horizon, and a line per evaluated horizon.
struct Lines {
    progress: Option<Progress>,
    evaluated: usize,
}

impl Observer for Lines {
    fn started(&mut self, horizon: &Horizon, cases: usize) {
        eprintln!(
            "horizon {}: {}, {cases} case(s)",
            self.evaluated + 1,
            horizon_text(horizon)
        );
        self.progress = Some(Progress::new(cases as u64, "cases"));
    }

    fn case_finished(&self) {
        if let Some(p) = &self.progress {
            p.inc();
        }
    }

    fn finished(&mut self, _horizon: &Horizon, tally: &Tally, lower_bound: f64, passes: bool) {
        if let Some(p) = self.progress.take() {
            p.finish();
        }
        self.evaluated += 1;
        eprintln!(
            "  {} of {} held (void {}, missed {}, undecided {}, invalid {}, failed {}); lower bound {}: {}",
            tally.held,
            tally.cases,
            tally.void_saturated,
            tally.missed,
            tally.undecided,
            tally.invalid,
            tally.failed,
            Num(lower_bound),
            if passes { "passes" } else { "fails" }
        );
        if tally.undecided > 0 {
            eprintln!(
                "  warning: {} case(s) ended before T1 + T2 undocked (undecided, counted as not \
                 held): lengthen simulation.duration_s of the base",
                tally.undecided
            );
        }
    }
}

/// `T1 + T2 = 97200 s (27.00 h; T1 48600 s, T2 48600 s)`.
fn horizon_text(h: &Horizon) -> String {
    format!(
        "T1 + T2 = {} s ({:.2} h; T1 {} s, T2 {} s)",
        Num(h.horizon_s),
        h.horizon_s / 3600.0,
        Num(h.t1_s),
        Num(h.t2_s)
    )
}

/// Runs the design and writes its folder.
pub fn run(args: &DesignArgs) -> Result<(), CliError> {
    let (sweep, n) = load_sweep(&args.sweep)?;
    let label = args.sweep.display().to_string();
    // Refused before anything runs or is written.
    let plan = *sweep
        .design()
        .map_err(|e| CliError::Input(e.display_in(&label)))?;
    let out = match &args.out {
        Some(o) => o.clone(),
        None => {
            let folder = format!("{}-design", sweep.name);
            check_folder_name(&folder).map_err(|e| {
                CliError::Input(format!(
                    "{label}: error: the default results folder `{folder}` is not a folder \
                     name: {e}; give --out"
                ))
            })?;
            PathBuf::from("results").join(folder)
        }
    };
    let new = NewResults::begin(&out, &Files::new(&[DESIGN], DESIGN))?;
    let runner = super::sweep::runner_for(args.threads, n)?;
    eprintln!(
        "design `{}`: {n} case(s) per horizon on {} thread(s), base {}; target {} at {} \
         confidence (at least {} of {n} held); horizons {} to {} s, {} scan points, \
         tolerance {} s, T1 : T2 = {}",
        sweep.name,
        runner.threads(),
        sweep.base_label,
        Num(plan.target),
        Num(plan.confidence),
        plan.held_needed(n as u64).unwrap_or(n as u64),
        Num(plan.horizon_min_s),
        Num(plan.horizon_max_s),
        plan.scan_points,
        Num(plan.tolerance_s),
        Num(plan.ratio)
    );
    let mut lines = Lines {
        progress: None,
        evaluated: 0,
    };
    let untouched = format!("the results in {} are unchanged", out.display());
    let designed = crate::interrupt::armed(&untouched, |cancel| {
        design(&sweep, &runner, Some(cancel), &mut lines)
    })?;
    let designed = designed.map_err(|e| match e {
        DesignError::Refused(e) => CliError::Input(e.display_in(&label)),
        other => CliError::Internal(format!("{label}: error: {other}")),
    })?;
    let report = designed.report(&sweep);
    write_json(&new.file(DESIGN), &report)?;
    new.commit()?;
    print_report(&report, &out);
    Ok(())
}

fn point(e: &Evaluation) -> String {
    format!(
        "{}: {} of {} held, lower bound {}",
        horizon_text(&e.horizon),
        e.held,
        e.cases,
        Num(e.lower_bound)
    )
}

fn print_report(r: &DesignReport, out: &std::path::Path) {
    let s = &r.settings;
    let runs = r.cases * r.evaluations.len() as u64;
    match (&r.horizon, &r.failed_below) {
        (Some(found), below) => {
            println!(
                "design `{}`: {}: meets {} at {} confidence",
                r.name,
                point(found),
                Num(s.target),
                Num(s.confidence)
            );
            match below {
                Some(b) => println!("  bracket: fails at {}", point(b)),
                None => println!(
                    "  the shortest horizon tried (horizon_min_s) passes: lower \
                     design.horizon_min_s to search below it"
                ),
            }
        }
        (None, _) => {
            let best = r.evaluations.iter().max_by(|a, b| {
                a.evaluation
                    .lower_bound
                    .total_cmp(&b.evaluation.lower_bound)
            });
            println!(
                "design `{}`: no horizon from {} to {} s meets {} at {} confidence",
                r.name,
                Num(s.horizon_min_s),
                Num(s.horizon_max_s),
                Num(s.target),
                Num(s.confidence)
            );
            if let Some(b) = best {
                println!("  best: {}", point(&b.evaluation));
            }
        }
    }
    println!(
        "  {} horizon(s) evaluated on the same {} case(s) ({runs} runs); at least {} of {} must hold",
        r.evaluations.len(),
        r.cases,
        r.held_needed,
        r.cases
    );
    println!("  results: {} ({DESIGN})", out.display());
}
