//! The test that lets a step of the simulation skip the sampling of its event functions.

use nalgebra::{Vector3, Vector6};

use super::plant::State;
use crate::math;
use crate::orbit::frames::RelativeState;
use crate::sim::SimConfig;

/// The test that lets a step skip the sampling of its event functions: it is done only
/// where a crossing is possible, so that the run's results are those of sampling every
/// step, to the bit.
///
/// Why it holds: within one step the command is held and gravity varies slowly, so the
/// relative acceleration is nearly constant, the relative velocity nearly affine in time,
/// and its norm at most the larger of its values at the ends (a norm of an affine function
/// peaks at an end): the chaser moves at most `h v_max`. The margin is twice that, plus
/// the dense output's error in the relative position (of the order of the step's local
/// error, bounded through the tolerances with a factor 1000: `slack_m`). A step whose ends
/// are both farther than the margin from the docking tolerance and from contact has no
/// sample at which an event function is <= 0.
#[derive(Debug, Clone, Copy)]
pub(super) struct QuietStep {
    dock_point: Vector3<f64>,
    dock_tolerance_m: f64,
    contact_m: f64,
    rtol: f64,
    /// Largest absolute tolerance of `p`, m.
    atol_p_m: f64,
    /// Largest absolute tolerance of the dimensionless elements and `L`.
    atol_elements: f64,
}

impl QuietStep {
    pub(super) fn new(config: &SimConfig, dock_point: Vector3<f64>, contact_m: f64) -> Self {
        let atol = config.integrator.atol.to_vector();
        let mut atol_p_m = 0.0_f64;
        let mut atol_elements = 0.0_f64;
        // State layout: target (p, f, g, h, k, L), chaser (same), delta-v.
        for (i, a) in atol.iter().enumerate() {
            match i {
                0 | 6 => atol_p_m = atol_p_m.max(*a),
                12 => {}
                _ => atol_elements = atol_elements.max(*a),
            }
        }
        Self {
            dock_point,
            dock_tolerance_m: config.docking.position_m,
            contact_m,
            rtol: config.integrator.rtol,
            atol_p_m,
            atol_elements,
        }
    }

    /// Bound on the dense output's error in the relative position, m, for the step from
    /// `y`: 1 mm plus 1000 times the ECI position error the tolerances allow one craft
    /// (target elements; the chaser is within metres of it).
    fn slack_m(&self, y: &State) -> f64 {
        let target: Vector6<f64> = y.fixed_rows::<6>(0).into_owned();
        let (p, l) = (target.x, target.b);
        let e = math::sqrt(target.y * target.y + target.z * target.z);
        let r_apo = p / (1.0 - e);
        let position_tol = self.atol_p_m
            + self.rtol * p
            + r_apo * (self.atol_elements + self.rtol * (1.0 + l.abs()));
        1e-3 + 1e3 * position_tol
    }

    /// True when no event function can be <= 0 inside the step of length `h_s` (s) from
    /// the state `y` with relative states `a` and `b` at its ends. False for NaNs.
    pub(super) fn no_event_possible(
        &self,
        y: &State,
        a: &RelativeState,
        b: &RelativeState,
        h_s: f64,
    ) -> bool {
        let v_max = a.velocity_mps.norm().max(b.velocity_mps.norm());
        let margin = 2.0 * h_s.abs() * v_max + self.slack_m(y);
        [a, b].iter().all(|r| {
            let to_dock = (r.position_m - self.dock_point).norm() - self.dock_tolerance_m;
            let to_contact = r.position_m.norm() - self.contact_m;
            to_dock > margin && to_contact > margin
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::plant::{Dynamics, HeldCommand, relative};
    use super::*;
    use crate::demo::demo;
    use crate::integrate::Dopri5;
    use crate::orbit::Mee;
    use crate::orbit::frames::chaser_from_lvlh;

    /// Every step the test skips has no point (the samples, and 200 more) at which an
    /// event function is <= 0; near a crossing it does not skip. Two approaches along
    /// V-bar: from 0.1 m beyond the docking point at 0.5 mm/s (below the docking speed:
    /// it docks after ~100 s), and from 0.2 m at 1 cm/s (too fast to dock: it touches
    /// after ~70 s).
    #[test]
    fn skipped_steps_have_no_event_anywhere_inside() {
        let d = demo().unwrap();
        let config = d.config;
        let mu = config.mu_m3_s2;
        let geometry = config.geometry;
        let dock_point = geometry.docking_point_m();
        let contact_m = geometry.contact_distance_m();
        let tol = config.docking;
        let quiet = QuietStep::new(&config, dock_point, contact_m);
        let g = |y: &State| -> [f64; 2] {
            let rel = relative(y, mu).unwrap();
            let pos = (rel.position_m - dock_point).norm() / tol.position_m;
            let vel = rel.velocity_mps.norm() / tol.velocity_mps;
            [pos.max(vel) - 1.0, rel.position_m.norm() - contact_m]
        };
        let dynamics = Dynamics {
            mu,
            target: config.target_perturbations,
            chaser: config.chaser_perturbations,
            command: HeldCommand::Acceleration(Vector3::zeros()),
        };
        let target = config.target.to_cartesian(mu).unwrap();
        for (offset_m, speed_mps, duration_s, expected) in [
            (0.1, 5e-4, 150.0, [true, false]),
            (0.2, 1e-2, 100.0, [false, true]),
        ] {
            let rel = RelativeState {
                position_m: dock_point + Vector3::new(0.0, -offset_m, 0.0),
                velocity_mps: Vector3::new(0.0, speed_mps, 0.0),
            };
            let chaser =
                Mee::from_cartesian(&chaser_from_lvlh(&target, &rel).unwrap(), mu).unwrap();
            let mut y = State::zeros();
            y.fixed_rows_mut::<6>(0)
                .copy_from(&config.target.to_vector());
            y.fixed_rows_mut::<6>(6).copy_from(&chaser.to_vector());
            let mut f = |t: f64, y: &State| dynamics.rate(t, y);
            let mut stepper = Dopri5::new(&mut f, 0.0, &y, config.integrator).unwrap();
            let (mut skipped, mut searched, mut inside) = (0, 0, [false; 2]);
            while stepper.t_s() < duration_s {
                let y_start = stepper.y();
                let end = (stepper.t_s().floor() + 1.0).min(duration_s);
                let dense = stepper.step(&mut f, end).unwrap();
                let k = dense.t_end_s();
                let (a, b) = (
                    relative(&dense.y_start(), mu).unwrap(),
                    relative(&dense.y_end(), mu).unwrap(),
                );
                let h = dense.t_end_s() - dense.t_start_s();
                let lowest = (0..=200).fold([f64::INFINITY; 2], |low, i| {
                    let t = if i == 200 {
                        dense.t_end_s()
                    } else {
                        dense.t_start_s() + h * f64::from(i) / 200.0
                    };
                    let [d, c] = g(&dense.eval(t).unwrap());
                    [low[0].min(d), low[1].min(c)]
                });
                for (seen, value) in inside.iter_mut().zip(lowest) {
                    *seen |= value <= 0.0;
                }
                if quiet.no_event_possible(&y_start, &a, &b, h) {
                    skipped += 1;
                    assert!(lowest.iter().all(|&v| v > 0.0), "step to {k} s: {lowest:?}");
                } else {
                    searched += 1;
                }
            }
            assert_eq!(inside, expected, "the event must happen in the test");
            assert!(
                skipped >= 10 && searched >= 2,
                "{skipped} skipped, {searched} searched"
            );
        }
        let mut y = State::zeros();
        y.fixed_rows_mut::<6>(0)
            .copy_from(&config.target.to_vector());
        y.fixed_rows_mut::<6>(6)
            .copy_from(&config.chaser.to_vector());
        // NaN never passes.
        let nan = RelativeState {
            position_m: Vector3::repeat(f64::NAN),
            velocity_mps: Vector3::zeros(),
        };
        let far = relative(&y, mu).unwrap();
        assert!(!quiet.no_event_possible(&y, &far, &nan, 1.0));
        assert!(quiet.no_event_possible(&y, &far, &far, 1.0));
    }
}
