//! The paper's claims as an experiment anyone can rerun (issue 4): for hybrid (Coulomb +
//! thrusters, 20 kV) against thrusters only (potentials held at zero), staged against
//! unstaged, the shortest `T1 = T2 = T` for which the demo docks without saturating, and
//! the propellant, peak current and docking time at that `T` (`cdock_core::demo::claim_run`).
//!
//! `cargo run --release -p cdock-core --example paper_claims` (a few seconds) prints the
//! README's table (`tests/paper_claims.rs` checks the README against the same bisection),
//! then each variant's final bracket `[infeasible, feasible]` in s.

use cdock_core::demo::{CLAIM_VARIANTS, claim_row, claim_run, demo};
use cdock_core::sim::horizon::shortest_feasible_horizon;

fn main() -> Result<(), cdock_core::Error> {
    let base = demo()?;
    println!(
        "| variant | shortest T1 = T2 | T1 + T2 | docked at | propellant | peak total current | thruster dv | Coulomb impulse |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let mut brackets = Vec::new();
    for variant in &CLAIM_VARIANTS {
        let run = |t: f64| claim_run(&base, variant, t);
        let h = shortest_feasible_horizon(run, 2_000.0, 200_000.0, 0.01)?;
        println!("{}", claim_row(variant.name, h.horizon_s, &h.summary));
        brackets.push((variant.name, h.infeasible_below_s, h.horizon_s));
    }
    println!();
    for (name, below, at) in brackets {
        println!("bracket {name}: {below:?} {at:?}");
    }
    Ok(())
}
