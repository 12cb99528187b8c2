//! The paper's claims as an experiment anyone can rerun (issue 4): for hybrid (Coulomb +
//! thrusters, 20 kV) against thrusters only (potentials held at zero), staged against
//! unstaged, the shortest `T1 = T2 = T` for which the demo docks without saturating, and
//! the propellant, peak current and docking time at that `T`.
//!
//! `cargo run --release -p cdock-core --example paper_claims`

use cdock_core::control::PtsmcParams;
use cdock_core::demo::demo;
use cdock_core::sim::horizon::shortest_feasible_horizon;
use cdock_core::sim::simulate;

fn main() -> Result<(), cdock_core::Error> {
    let base = demo()?;
    println!(
        "| variant | shortest T1 = T2 | T1 + T2 | docked at | propellant | peak current | thruster dv | Coulomb impulse |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for (name, voltage_v, staged) in [
        ("hybrid, staged", 20e3, true),
        ("hybrid, unstaged", 20e3, false),
        ("thrusters only, staged", 0.0, true),
        ("thrusters only, unstaged", 0.0, false),
    ] {
        let variant = base.allocated(voltage_v)?;
        let run = |t: f64| -> Result<_, cdock_core::Error> {
            let mut d = variant.clone();
            d.ptsmc = PtsmcParams::new(t, t, base.ptsmc.length_scale_m);
            d.config.duration_s = 2.0 * t;
            d.config.stop_on_saturation = true;
            if !staged {
                d.config.staging = None;
            } else if let Some(s) = d.config.staging.as_mut() {
                // Separations every 2.5 h as in the demo, as far as the run goes.
                s.schedule = cdock_core::staging::StageSchedule::try_new(150.0, 10.0, 9_000.0, 3)?;
            }
            Ok(simulate(&d.config, &mut d.controller(false)?)?.summary)
        };
        let h = shortest_feasible_horizon(run, 2_000.0, 200_000.0, 0.01)?;
        let s = &h.summary;
        println!(
            "| {name} | {:.0} s ({:.2} h) | {:.2} h | {:.2} h | {:.3e} kg | {:.3e} A | {:.3e} m/s | {:.3e} N s |",
            h.horizon_s,
            h.horizon_s / 3600.0,
            2.0 * h.horizon_s / 3600.0,
            s.end_time_s / 3600.0,
            s.propellant_kg,
            s.peak_current_a,
            s.thruster_delta_v_mps,
            s.coulomb_impulse_ns
        );
    }
    Ok(())
}
