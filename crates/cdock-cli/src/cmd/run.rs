//! `cdock run`: run one scenario and write its results folder.

use std::path::PathBuf;

use cdock_core::results::{RunReport, run_warnings, timeseries_csv};
use cdock_core::sim::{Guarantee, Outcome};

use crate::args::RunArgs;
use crate::error::CliError;
use crate::figures;
use crate::output::{Files, NewResults, ResultsDir, write_atomic};

/// Runs the scenario (the built-in demo, the hybrid docking, or one case of a sweep file
/// with `--case`), writes timeseries.csv,
/// scenario.toml and summary.json (last), the figures with `--plot`, and prints a short
/// summary. Warnings go to stderr: the pre-flight ones before the run, those of the
/// finished run (the eq 71 mode's charge balance) after it.
pub fn run(args: &RunArgs) -> Result<(), CliError> {
    // Fail (and warn) before touching the results folder.
    let input = crate::cmd::case::run_input(args)?;
    let loaded = &input.loaded;
    let out = ResultsDir {
        dir: args
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from("results").join(&input.folder)),
    };
    // Never delete or overwrite the input itself (`cdock run scenario.toml --out .`).
    let copy_is_input = args.scenario.as_ref().is_some_and(|p| {
        match (
            p.canonicalize(),
            out.file(ResultsDir::SCENARIO).canonicalize(),
        ) {
            (Ok(a), Ok(b)) => a == b,
            _ => false,
        }
    });
    let mut always = vec![ResultsDir::TIMESERIES, ResultsDir::SUMMARY];
    if !copy_is_input {
        always.push(ResultsDir::SCENARIO);
    }
    let files =
        Files::new(&always, ResultsDir::SUMMARY).with_optional(&figures::file_names(), args.plot);
    // The new results go to a staging folder, swapped in when complete.
    let new = NewResults::begin(&out.dir, &files)?;

    let untouched = format!("the results in {} are unchanged", out.dir.display());
    // A run that fails names the key behind it (`file:line:column: error: key ...: the
    // run failed at t = ... s: ...`); it passed the check, so it is exit 1, not bad input.
    let result = crate::interrupt::armed(&untouched, |c| loaded.run_cancellable(c))?
        .map_err(|e| CliError::Internal(e.display_in(&loaded.label)))?;

    for w in run_warnings(&loaded.built.config.actuation, &result.summary) {
        eprintln!("{}: warning: {w}", loaded.label);
    }
    let summary = loaded.report(&result);
    let csv = timeseries_csv(&result.records, &summary.scenario.controller);
    write_atomic(&new.file(ResultsDir::TIMESERIES), csv.as_bytes())?;
    if !copy_is_input {
        write_atomic(&new.file(ResultsDir::SCENARIO), input.text.as_bytes())?;
    }
    let json = summary
        .to_json()
        .map_err(|e| CliError::write(&out.file(ResultsDir::SUMMARY), e))?;
    write_atomic(&new.file(ResultsDir::SUMMARY), json.as_bytes())?;
    let mut written = vec![
        ResultsDir::TIMESERIES,
        ResultsDir::SUMMARY,
        ResultsDir::SCENARIO,
    ];
    if args.plot {
        figures::draw_all(new.dir())?;
        written.push("figures");
    }
    new.commit()?;
    print_summary(&summary, &out, &written);
    Ok(())
}

/// `12345 s (3.43 h)`.
fn time_text(t_s: f64) -> String {
    format!("{t_s:.0} s ({:.2} h)", t_s / 3600.0)
}

fn print_summary(f: &RunReport, out: &ResultsDir, written: &[&str]) {
    let s = &f.summary;
    let what = match s.outcome {
        Outcome::Docked => format!("docked at {}", time_text(s.end_time_s)),
        Outcome::Collision => format!("COLLISION at {}", time_text(s.end_time_s)),
        Outcome::SoftContact => format!("soft contact (not docked) at {}", time_text(s.end_time_s)),
        Outcome::Arcing => format!(
            "ARCING: docked or touched at {} with the potentials apart",
            time_text(s.end_time_s)
        ),
        Outcome::StoppedSaturated => format!(
            "stopped at the first saturated step, {}",
            time_text(s.end_time_s)
        ),
        Outcome::Timeout => format!(
            "not docked by the end of the run, {} (distance to the docking point {:.3} m)",
            time_text(s.end_time_s),
            s.final_position_error_m
        ),
    };
    println!("{}: {what}", f.scenario.name);
    println!(
        "  delta-v {:.4e} m/s; final mass {:.1} kg after {} separation(s)",
        s.delta_v_mps,
        s.final_mass_kg,
        s.separations.len()
    );
    if let Some(a) = &f.actuation {
        println!(
            "  allocated ({}): propellant {:.3} mg, thruster delta-v {:.4e} m/s, Coulomb impulse {:.3} N s, peak current {:.3} mA",
            a.allocator,
            s.propellant_kg * 1e6,
            s.thruster_delta_v_mps,
            s.coulomb_impulse_ns,
            s.peak_current_a * 1e3
        );
    }
    println!(
        "  saturated {} of {} control steps ({:.1} %); peak demand {:.3e} m/s^2",
        s.saturated_steps,
        s.control_steps,
        100.0 * s.saturated_fraction,
        s.peak_demand_mps2
    );
    let guarantee = match (s.guarantee, s.guarantee_time_s) {
        (Guarantee::Held, Some(t)) => format!("held (docked before T1 + T2 = {})", time_text(t)),
        (Guarantee::Missed, Some(t)) => {
            format!(
                "missed (no saturation, yet not docked by T1 + T2 = {})",
                time_text(t)
            )
        }
        (Guarantee::VoidSaturated, _) => "void (the actuators saturated)".to_owned(),
        (Guarantee::Undecided, Some(t)) => format!(
            "undecided (the run ended before T1 + T2 = {}, not docked yet)",
            time_text(t)
        ),
        _ => "not applicable (the Lyapunov law has no predefined time)".to_owned(),
    };
    println!("  predefined-time guarantee: {guarantee} (judged on the truth)");
    if let Some(p) = &s.plasma {
        println!(
            "  plasma: potentials off the command by at most {:.3e} V; chaser gun peak {:.3} mA, {:.4e} J",
            p.max_potential_error_v,
            p.peak_gun_current_a * 1e3,
            p.gun_energy_j
        );
        println!(
            "  plasma: target guns peak {:.3} mA (needed {:.3} mA), {:.4e} J, short in {} control step(s)",
            p.peak_target_gun_current_a * 1e3,
            p.peak_target_gun_required_a * 1e3,
            p.target_gun_energy_j,
            p.target_gun_short_steps
        );
    }
    if let Some(u) = &s.uncertainty {
        let k = &u.knowledge;
        println!(
            "  knowledge vs truth (largest): navigation {:.3e} m, {:.3e} m/s; potentials {:.3e} V; force {:.3e} N",
            k.max_navigation_position_error_m,
            k.max_navigation_velocity_error_mps,
            k.max_potential_sensing_error_v,
            k.max_force_error_n
        );
    }
    println!(
        "  closest approach {:.3} m between centres (contact at {:.3} m)",
        s.min_distance_m,
        f.radius_target_m + f.radius_chaser_m
    );
    println!("  results: {} ({})", out.dir.display(), written.join(", "));
}
