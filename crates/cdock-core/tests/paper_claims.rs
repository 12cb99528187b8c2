//! The README's table of the paper's claims is the code's: the bisection of
//! `examples/paper_claims.rs` for every variant, each row as the README prints it.

#[path = "support/readme.rs"]
mod readme;

use cdock_core::demo::{CLAIM_VARIANTS, claim_row, claim_run, demo};
use cdock_core::sim::horizon::{feasible, shortest_feasible_horizon};
use rayon::prelude::*;

#[test]
fn the_readme_quotes_the_paper_claims_experiment() {
    let base = demo().unwrap();
    let rows: Vec<_> = CLAIM_VARIANTS
        .par_iter()
        .map(|variant| {
            let name = variant.name;
            let run = |t: f64| claim_run(&base, variant, t);
            let h = shortest_feasible_horizon(run, 2_000.0, 200_000.0, 0.01).unwrap();
            // The bracket: feasible at its upper end, not at its lower (rerun both).
            assert!(feasible(&run(h.horizon_s).unwrap()), "{name}");
            assert!(!feasible(&run(h.infeasible_below_s).unwrap()), "{name}");
            (claim_row(name, h.horizon_s, &h.summary), h)
        })
        .collect();
    let section = "Allocation and the paper's claims";
    for (row, _) in &rows {
        readme::readme_says(section, row);
    }
    // The prose under the table: the Coulomb force halves the horizon and cuts the
    // propellant (staged hybrid, and held together, against staged thrusters only);
    // staging docks earlier and saves propellant.
    let [hybrid, unstaged, together, thrusters, thrusters_unstaged] =
        [0, 1, 2, 3, 4].map(|i| &rows[i].1);
    readme::readme_says(
        section,
        &format!(
            "halves the shortest feasible horizon, {:.1} h against {:.1} h, and cuts the propellant \
             by a factor of {:.1} ({:.1} with the potentials held together instead of at zero in \
             the last 5 m)",
            hybrid.horizon_s / 3600.0,
            thrusters.horizon_s / 3600.0,
            thrusters.summary.propellant_kg / hybrid.summary.propellant_kg,
            thrusters.summary.propellant_kg / together.summary.propellant_kg,
        ),
    );
    let saving = |staged: &cdock_core::sim::horizon::Horizon,
                  not: &cdock_core::sim::horizon::Horizon| {
        100.0 * (1.0 - staged.summary.propellant_kg / not.summary.propellant_kg)
    };
    let (s_hybrid, s_thrusters) = (
        saving(hybrid, unstaged),
        saving(thrusters, thrusters_unstaged),
    );
    readme::readme_says(
        section,
        &format!(
            "only docks slightly earlier ({:.1} h thrusters only) and saves {:.0}-{:.0} % propellant",
            (thrusters_unstaged.summary.end_time_s - thrusters.summary.end_time_s) / 3600.0,
            s_hybrid.min(s_thrusters),
            s_hybrid.max(s_thrusters),
        ),
    );
}
