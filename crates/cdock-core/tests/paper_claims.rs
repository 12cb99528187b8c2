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
        .map(|&(name, voltage_v, staged)| {
            let run = |t: f64| claim_run(&base, voltage_v, staged, t);
            let h = shortest_feasible_horizon(run, 2_000.0, 200_000.0, 0.01).unwrap();
            // The bracket: feasible at its upper end, not at its lower (rerun both).
            assert!(feasible(&run(h.horizon_s).unwrap()), "{name}");
            assert!(!feasible(&run(h.infeasible_below_s).unwrap()), "{name}");
            claim_row(name, h.horizon_s, &h.summary)
        })
        .collect();
    for row in rows {
        readme::readme_says("Allocation and the paper's claims", &row);
    }
}
