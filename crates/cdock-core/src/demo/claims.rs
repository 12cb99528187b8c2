//! The paper's claims as an experiment (README "Allocation and the paper's claims",
//! `examples/paper_claims.rs`). It compares hybrid (Coulomb + thrusters, 20 kV) against
//! thrusters only (potentials held at zero), and staged against unstaged. For each it finds
//! the shortest `T1 = T2 = T` for which the allocated demo docks without saturating, and
//! reports the propellant, peak current and docking time at that `T`.

use crate::Error;
use crate::control::PtsmcParams;
use crate::onboard::FinalPotentials;
use crate::sim::{Actuation, Summary, simulate};
use crate::staging::StageSchedule;

use super::Demo;

/// One variant of the experiment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClaimVariant {
    /// Its name in the README's table.
    pub name: &'static str,
    /// Potential limit of both craft, V (0: thrusters only).
    pub voltage_max_v: f64,
    /// With the demo's separations.
    pub staged: bool,
    /// The potentials inside the final distance (the demo's: both zero).
    pub final_potentials: FinalPotentials,
}

/// The variants: hybrid against thrusters only, staged against unstaged, and the hybrid
/// with its potentials held together (not at zero) inside the final distance.
pub const CLAIM_VARIANTS: [ClaimVariant; 5] = {
    const fn v(name: &'static str, voltage_max_v: f64, staged: bool) -> ClaimVariant {
        ClaimVariant {
            name,
            voltage_max_v,
            staged,
            final_potentials: FinalPotentials::Zero,
        }
    }
    [
        v("hybrid, staged", 20e3, true),
        v("hybrid, unstaged", 20e3, false),
        ClaimVariant {
            final_potentials: FinalPotentials::Equal,
            ..v(
                "hybrid, staged, potentials held together inside 5 m",
                20e3,
                true,
            )
        },
        v("thrusters only, staged", 0.0, true),
        v("thrusters only, unstaged", 0.0, false),
    ]
};

/// The allocated demo `base` as `variant` sets it (both craft's potential limit, the
/// separations, every 2.5 h as in the demo as far as the run goes, or none, the final
/// potentials), run at `T1 = T2 = t_s` (s) for `2 t_s` and stopped at its first saturated
/// step.
///
/// # Errors
/// The demo's and the run's errors.
pub fn claim_run(base: &Demo, variant: &ClaimVariant, t_s: f64) -> Result<Summary, Error> {
    let staged = variant.staged;
    let mut d = base.allocated(variant.voltage_max_v)?;
    if let Actuation::Allocated(a) = &mut d.config.actuation {
        a.final_potentials = variant.final_potentials;
    }
    d.ptsmc = PtsmcParams::new(t_s, t_s, base.ptsmc.length_scale_m);
    d.config.duration_s = 2.0 * t_s;
    d.config.stop_on_saturation = true;
    if !staged {
        d.config.staging = None;
    } else if let Some(s) = d.config.staging.as_mut() {
        s.schedule = StageSchedule::try_new(150.0, 10.0, 9_000.0, 3)?;
    }
    Ok(simulate(&d.config, &mut d.controller(false)?)?.summary)
}

/// The README's table row of a variant `name` whose shortest horizon is `horizon_s` (s)
/// with the run `s` there: `T` in s and h, `T1 + T2`, the docking time (h), propellant
/// (kg), peak total current (A), thruster delta-v (m/s) and Coulomb impulse (N s; `0`
/// for none).
#[must_use]
pub fn claim_row(name: &str, horizon_s: f64, s: &Summary) -> alloc::string::String {
    let impulse = if s.coulomb_impulse_ns == 0.0 {
        alloc::string::String::from("0")
    } else {
        alloc::format!("{:.3e} N s", s.coulomb_impulse_ns)
    };
    alloc::format!(
        "| {name} | {:.0} s ({:.2} h) | {:.2} h | {:.2} h | {:.3e} kg | {:.3e} A | {:.3e} m/s | {impulse} |",
        horizon_s,
        horizon_s / 3600.0,
        2.0 * horizon_s / 3600.0,
        s.end_time_s / 3600.0,
        s.propellant_kg,
        s.peak_current_a,
        s.thruster_delta_v_mps,
    )
}
