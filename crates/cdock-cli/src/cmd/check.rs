//! `cdock check`: validate a scenario without running it.

use cdock_core::check::Num;
use cdock_core::sim::Actuation;

use crate::args::CheckArgs;
use crate::error::CliError;
use crate::load::{is_sweep_file, load_sweep_text, load_text, read_text};

/// Parses and builds the scenario (the build also runs what the run computes in its first
/// control period, the controller's first two steps with their allocations and the
/// integration between, and refuses a plasma in which a craft cannot float or an approach
/// that must open the orbit, so a scenario that passes does not fail there, and a later
/// failure names its key); prints `ok` with a one-line description, or the error
/// (`file:line:column: error: ...`, exit code 2). A sweep file (one with a `[sweep]`
/// table) is checked as a sweep: its parameters, its base scenario and its case count,
/// and the answer says so and how to run it.
pub fn check(args: &CheckArgs) -> Result<(), CliError> {
    let path = args.scenario.as_path();
    let text = read_text(path)?;
    if is_sweep_file(&text) {
        let (sweep, n) = load_sweep_text(path, &text)?;
        let shown = path.display();
        // Each case as `cdock sweep` builds it; an invalid one is recorded `invalid` in
        // cases.csv by the sweep (a dispersion may draw one), so it is reported, not refused.
        let invalid: Vec<(usize, String)> = (0..n)
            .filter_map(|i| {
                let label = format!("{shown} case {i}");
                sweep
                    .case_loaded(&sweep.case(i), &label)
                    .err()
                    .map(|e| (i, e.display_in(&label)))
            })
            .collect();
        println!(
            "{shown}: ok: sweep file `{}` of {n} case(s); run them with `cdock sweep {shown}`, \
             or one with `cdock run {shown} --case N` (N from 0 to {})",
            sweep.name,
            n.saturating_sub(1)
        );
        if let Some((_, first)) = invalid.first() {
            println!(
                "  {} case(s) invalid (recorded `invalid` in cases.csv), the first: {first}",
                invalid.len()
            );
        }
        return Ok(());
    }
    let loaded = load_text(Some(path), &text)?;
    let built = &loaded.built;
    let c = &built.config;
    let stages = c.staging.map_or(0, |s| s.schedule.separations());
    println!(
        "{}: ok: scenario `{}`, {} controller, {} separation(s), {} s run, control every {} s{}",
        loaded.label,
        loaded.name(),
        built.controller_kind(),
        stages,
        Num(c.duration_s),
        Num(c.control_period_s),
        built
            .guarantee_time_s()
            .map_or_else(String::new, |t| format!(", T1 + T2 = {} s", Num(t)))
    );
    if let Some(a) = built.authority {
        let allocated = matches!(c.actuation, Actuation::Allocated(_));
        println!(
            "  pre-flight: closed-form demand at t = 0 {:.3e} m/s^2, authority {}",
            a.initial_demand_mps2,
            a.authority_mps2.map_or_else(
                || if allocated {
                    "allocated (the allocator's reach, found at every control step; the first \
                     control period was run)"
                        .to_owned()
                } else {
                    "unlimited".to_owned()
                },
                |x| format!(
                    "{x:.3e} m/s^2 ({})",
                    if a.exceeded {
                        "EXCEEDED: will saturate"
                    } else {
                        "ok"
                    }
                )
            )
        );
    }
    Ok(())
}
