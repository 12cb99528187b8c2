//! The demo docking run of docs/model.md section 12 (GEO, 50 m behind on V-bar, PTSMC with
//! T1 = T2 = 10 h, three stage separations, one boosted thruster's authority per axis).
//!
//! `cargo run --release -p cdock-core --example demo`

use cdock_core::demo::demo;
use cdock_core::sim::simulate;

fn main() -> Result<(), cdock_core::Error> {
    let d = demo()?;
    let mut controller = d.controller(true)?;
    let result = simulate(&d.config, &mut controller)?;
    let s = &result.summary;
    println!(
        "outcome            {:?} at t = {:.0} s ({:.2} h)",
        s.outcome,
        s.end_time_s,
        s.end_time_s / 3600.0
    );
    println!(
        "T1 + T2            {:.0} s; guarantee {:?}",
        s.guarantee_time_s.unwrap_or(f64::NAN),
        s.guarantee
    );
    println!(
        "final errors       {:.4} m, {:.2e} m/s",
        s.final_position_error_m, s.final_velocity_error_mps
    );
    println!(
        "closest approach   {:.3} m (contact at 2 m)",
        s.min_distance_m
    );
    println!("control delta-v    {:.4e} m/s", s.delta_v_mps);
    println!("peak demand        {:.3e} m/s^2", s.peak_demand_mps2);
    println!(
        "saturated          {} of {} control steps",
        s.saturated_steps, s.control_steps
    );
    for sep in &s.separations {
        println!(
            "separation {}       t = {:.0} s, mass after {:.1} kg",
            sep.n, sep.t_s, sep.mass_after_kg
        );
    }
    println!(
        "final mass         {:.1} kg; {} records",
        s.final_mass_kg,
        result.records.len()
    );
    Ok(())
}
