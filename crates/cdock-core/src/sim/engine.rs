//! The simulation loop.

use alloc::vec::Vec;

use nalgebra::{SVector, Vector3, Vector6};

use super::record::{Guarantee, Outcome, Record, Separation, SimResult, Summary};
use super::{STATE_DIM, SimConfig, SimError};
use crate::Error;
use crate::control::{ControlInput, ControlOutput, Controller};
use crate::integrate::{Dopri5, EventDirection, EventSettings, find_event};
use crate::math::wrap_pi;
use crate::orbit::frames::{RelativeState, relative_lvlh, rtn_axes};
use crate::orbit::gauss::mee_rate;
use crate::orbit::{CartesianState, Mee};
use crate::perturbation::PerturbationSet;

type State = SVector<f64, STATE_DIM>;

/// The truth dynamics of both craft with the chaser's command held (zero-order hold):
/// the Gauss equations for target and chaser with their perturbations, plus the control
/// delta-v. State: target MEE, chaser MEE, delta-v (m/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dynamics {
    /// Gravitational parameter, m^3/s^2.
    pub mu: f64,
    /// Perturbations of the target.
    pub target: PerturbationSet,
    /// Perturbations of the chaser.
    pub chaser: PerturbationSet,
    /// Held command, m/s^2, chaser RTN.
    pub u_rtn_mps2: Vector3<f64>,
}

impl Dynamics {
    /// Rate of the 13-element state at `t_s` (s).
    ///
    /// # Errors
    /// An invalid orbit in `y` or a perturbation model's error.
    pub fn rate(&self, t_s: f64, y: &State) -> Result<State, Error> {
        let (target, chaser) = split(y)?;
        let ts = target.to_cartesian(self.mu)?;
        let cs = chaser.to_cartesian(self.mu)?;
        let a_t = self.target.acceleration_rtn(t_s, &ts)?;
        let a_c = self.chaser.acceleration_rtn(t_s, &cs)? + self.u_rtn_mps2;
        let dt = mee_rate(&target, self.mu, &a_t)?;
        let dc = mee_rate(&chaser, self.mu, &a_c)?;
        let mut out = State::zeros();
        out.fixed_rows_mut::<6>(0).copy_from(&dt);
        out.fixed_rows_mut::<6>(6).copy_from(&dc);
        out.fixed_rows_mut::<1>(12).fill(self.u_rtn_mps2.norm());
        Ok(out)
    }
}

/// Target and chaser MEE from the integrated state.
fn split(y: &State) -> Result<(Mee, Mee), Error> {
    let t: Vector6<f64> = y.fixed_rows::<6>(0).into_owned();
    let c: Vector6<f64> = y.fixed_rows::<6>(6).into_owned();
    Ok((Mee::try_from_vector(&t)?, Mee::try_from_vector(&c)?))
}

/// Chaser state relative to the target, target LVLH.
fn relative(y: &State, mu: f64) -> Result<RelativeState, Error> {
    let (t, c) = split(y)?;
    Ok(relative_lvlh(&t.to_cartesian(mu)?, &c.to_cartesian(mu)?)?)
}

fn to_array<const N: usize>(v: &SVector<f64, N>) -> [f64; N] {
    let mut a = [0.0; N];
    a.copy_from_slice(v.as_slice());
    a
}

/// Runs `controller` on the scenario `config` until docking, contact or the end of the
/// run.
///
/// # Errors
/// [`SimError`] for bad settings or a controller failure (reported with its time), and
/// the integrator's or the dynamics' errors (for instance an orbit driven open); a failed
/// run returns no partial result.
pub fn simulate<C: Controller>(config: &SimConfig, controller: &mut C) -> Result<SimResult, Error> {
    config.validate()?;
    let mu = config.mu_m3_s2;
    let geometry = *controller.reference().geometry();
    let dock_point = geometry.docking_point_m();
    let contact_m = geometry.contact_distance_m();
    let tol = config.docking;
    let dt = config.control_period_s;

    let mass_at = |t_s: f64| -> Result<f64, Error> {
        match &config.staging {
            Some(s) => Ok(s.schedule.mass_kg(t_s, 0.0)?),
            None => Ok(config.chaser_mass_kg),
        }
    };
    let mut mass = mass_at(0.0)?;
    let mut dynamics = Dynamics {
        mu,
        target: config.target_perturbations,
        chaser: config.chaser_perturbations,
        u_rtn_mps2: Vector3::zeros(),
    };
    dynamics.target.validate()?;
    dynamics.chaser.validate()?;
    dynamics.chaser.set_mass_kg(mass)?;

    let mut y = State::zeros();
    y.fixed_rows_mut::<6>(0)
        .copy_from(&config.target.to_vector());
    y.fixed_rows_mut::<6>(6)
        .copy_from(&config.chaser.to_vector());
    let rel0 = relative(&y, mu)?;
    if rel0.position_m.norm() <= contact_m {
        return Err(SimError::BadSetting {
            name: "initial centre distance",
            value: rel0.position_m.norm(),
            unit: "m",
            range: "> R_t + R_c (spheres may not intersect)",
        }
        .into());
    }

    let separation_time = |n: u32| -> Option<f64> {
        let s = config.staging?;
        s.schedule.separation_time_s(n).ok()
    };
    let mut next_separation = 1_u32;
    let mut separations = Vec::new();

    let event_settings = EventSettings {
        direction: EventDirection::Falling,
        ..EventSettings::default()
    };
    let dock_g = |y: &State| -> Result<f64, Error> {
        let rel = relative(y, mu)?;
        let pos = (rel.position_m - dock_point).norm() / tol.position_m;
        let vel = rel.velocity_mps.norm() / tol.velocity_mps;
        Ok(pos.max(vel) - 1.0)
    };
    let contact_g =
        |y: &State| -> Result<f64, Error> { Ok(relative(y, mu)?.position_m.norm() - contact_m) };

    let mut stepper = {
        let mut f = |t: f64, y: &State| dynamics.rate(t, y);
        Dopri5::new(&mut f, 0.0, &y, config.integrator)?
    };
    let mut records = Vec::new();
    let mut control_steps = 0_u64;
    let mut saturated_steps = 0_u64;
    let mut peak_demand = 0.0_f64;
    let mut min_distance = f64::INFINITY;
    let mut t = 0.0_f64;
    let mut k = 0_u64;

    let record = |t_s: f64,
                  y: &State,
                  out: &ControlOutput,
                  mass_kg: f64,
                  stage: u32|
     -> Result<Record, Error> {
        let rel = relative(y, mu)?;
        Ok(Record {
            t_s,
            target_mee: to_array(&y.fixed_rows::<6>(0).into_owned()),
            chaser_mee: to_array(&y.fixed_rows::<6>(6).into_owned()),
            rho_m: to_array(&rel.position_m),
            rho_dot_mps: to_array(&rel.velocity_mps),
            dock_error_m: (rel.position_m - dock_point).norm(),
            xi: to_array(&out.xi),
            sigma: to_array(&out.sigma),
            u_rtn_mps2: to_array(&out.accel_rtn_mps2),
            demand_rtn_mps2: to_array(&out.demand_rtn_mps2),
            saturated: out.saturated,
            mass_kg,
            stage,
        })
    };

    let (outcome, t_end, y_end, last_out) = 'run: loop {
        let (target, chaser) = split(&y)?;
        let out = controller
            .step(&ControlInput {
                t_s: t,
                target,
                chaser,
                mass_kg: mass,
            })
            .map_err(|source| SimError::Controller { t_s: t, source })?;
        control_steps += 1;
        saturated_steps += u64::from(out.saturated);
        peak_demand = peak_demand.max(out.demand_rtn_mps2.norm());
        min_distance = min_distance.min(relative(&y, mu)?.position_m.norm());
        if k % u64::from(config.record_every) == 0 {
            records.push(record(t, &y, &out, mass, next_separation - 1)?);
        }
        dynamics.u_rtn_mps2 = out.accel_rtn_mps2;

        // Control instants are k dt exactly (no accumulated round-off).
        let segment_end = ((k + 1) as f64 * dt).min(config.duration_s);
        while stepper.t_s() < segment_end {
            let sep_t = separation_time(next_separation).filter(|&ts| ts > stepper.t_s());
            let stop = sep_t.map_or(segment_end, |ts| ts.min(segment_end));
            let dense = {
                let mut f = |t: f64, y: &State| dynamics.rate(t, y);
                stepper.step(&mut f, stop)?
            };
            let dock = find_event(&dense, &mut |_, y: &State| dock_g(y), &event_settings)?;
            let touch = find_event(&dense, &mut |_, y: &State| contact_g(y), &event_settings)?;
            let first = match (dock, touch) {
                (Some(d), Some(c)) if c.t_s < d.t_s => Some((c, true)),
                (Some(d), _) => Some((d, false)),
                (None, Some(c)) => Some((c, true)),
                (None, None) => None,
            };
            if let Some((event, is_contact)) = first {
                let outcome = if !is_contact {
                    Outcome::Docked
                } else if relative(&event.y, mu)?.velocity_mps.norm() > tol.velocity_mps {
                    Outcome::Collision
                } else {
                    Outcome::SoftContact
                };
                break 'run (outcome, event.t_s, event.y, out);
            }
            y = stepper.y();
            if sep_t == Some(stepper.t_s()) {
                let Some(staging) = config.staging else { break };
                // Mass drop and separation impulse (MODEL.md section 5).
                mass = staging
                    .schedule
                    .mass_after_separation_kg(next_separation, 0.0)?;
                dynamics.chaser.set_mass_kg(mass)?;
                let (target, chaser) = split(&y)?;
                let ts = target.to_cartesian(mu)?;
                let cs = chaser.to_cartesian(mu)?;
                let axes = rtn_axes(&cs)?;
                let toward_target_rtn = axes.tr_mul(&(ts.r_m - cs.r_m));
                let dv_rtn = staging.schedule.separation_dv_vector_mps(
                    next_separation,
                    staging.v_sep_mps,
                    0.0,
                    &staging.direction,
                    &toward_target_rtn,
                )?;
                let kicked = CartesianState::try_new(cs.r_m, cs.v_mps + axes * dv_rtn)?;
                let new = Mee::from_cartesian(&kicked, mu)?;
                // Keep L continuous (from_cartesian returns it in (-pi, pi]).
                let l = chaser.l_rad() + wrap_pi(new.l_rad() - chaser.l_rad());
                let new = new.with_true_longitude(l)?;
                y.fixed_rows_mut::<6>(6).copy_from(&new.to_vector());
                let mut f = |t: f64, y: &State| dynamics.rate(t, y);
                stepper.reset(&mut f, stepper.t_s(), &y)?;
                separations.push(Separation {
                    n: next_separation,
                    t_s: stepper.t_s(),
                    mass_after_kg: mass,
                    dv_rtn_mps: to_array(&dv_rtn),
                });
                next_separation += 1;
            }
        }
        t = segment_end;
        k += 1;
        if t >= config.duration_s {
            break 'run (Outcome::Timeout, t, y, out);
        }
    };

    records.push(record(t_end, &y_end, &last_out, mass, next_separation - 1)?);
    let rel = relative(&y_end, mu)?;
    min_distance = min_distance.min(rel.position_m.norm());
    let guarantee_time_s = controller.guarantee_time_s();
    let guarantee = match guarantee_time_s {
        None => Guarantee::NotApplicable,
        Some(_) if saturated_steps > 0 => Guarantee::VoidSaturated,
        Some(limit) if outcome == Outcome::Docked && t_end <= limit => Guarantee::Held,
        Some(_) => Guarantee::Missed,
    };
    let summary = Summary {
        outcome,
        end_time_s: t_end,
        final_position_error_m: (rel.position_m - dock_point).norm(),
        final_velocity_error_mps: rel.velocity_mps.norm(),
        min_distance_m: min_distance,
        delta_v_mps: y_end.fixed_rows::<1>(12).x,
        control_steps,
        saturated_steps,
        saturated_fraction: saturated_steps as f64 / control_steps as f64,
        peak_demand_mps2: peak_demand,
        guarantee_time_s,
        guarantee,
        separations,
        final_mass_kg: mass,
    };
    Ok(SimResult { records, summary })
}
