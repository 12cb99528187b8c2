//! The closed loop sees the errors, and a run without them is the run of before.

use cdock_core::scenario::{BUILTIN_TOML, Loaded, PER_AXIS_TOML};
use cdock_core::sim::{Outcome, SimResult};
use nalgebra::Vector3;
use toml::Value;

/// `base` with `extra` TOML appended and the overrides set.
fn run(base: &str, extra: &str, overrides: &[(&str, Value)]) -> SimResult {
    let text = format!("{base}\n{extra}");
    let loaded = Loaded::from_text(&text, "t.toml", "t").unwrap();
    let loaded = loaded
        .with_overrides(overrides.iter().map(|(k, v)| (*k, Some(v.clone()))))
        .unwrap();
    loaded.run().unwrap()
}

fn f(x: f64) -> Value {
    Value::Float(x)
}

/// A constant navigation bias `b` (a Gauss-Markov bias whose time constant is 1e15 s:
/// over the 72 000 steps of 1 s it random-walks by `sigma sqrt(2 dt / T) sqrt(72 000)`
/// = 0.4 m x 1.2e-5 = 4.8e-6 m, one sigma) makes the controller put the navigation
/// solution at the docking point, so the true chaser settles at the docking point - b.
#[test]
fn a_navigation_bias_moves_the_settling_point_by_minus_the_bias() {
    let r = run(
        PER_AXIS_TOML,
        "[uncertainty]\nseed = 3\n[uncertainty.navigation]\nposition_bias_m = [0.4, 0.0, 0.4]\nbias_time_constant_s = [1e15, 1e15, 1e15]\n",
        &[],
    );
    let first = r.records.first().unwrap();
    let k = first.knowledge.unwrap();
    let b = Vector3::from(k.nav_rho_m) - Vector3::from(first.rho_m);
    assert_eq!(b.y, 0.0);
    assert!(
        b.norm() > 0.2,
        "this seed's bias {b} is too small to tell from docking"
    );
    // The bias stays what it was (to 1e-4 m, 20 sigma of its random walk) over the run. (The last record is the end of
    // the run, with the knowledge of the control step before it.)
    let last = &r.records[r.records.len() - 2];
    let b_end = Vector3::from(last.knowledge.unwrap().nav_rho_m) - Vector3::from(last.rho_m);
    assert!((b_end - b).norm() < 1e-4, "{b} -> {b_end}");
    assert_eq!(
        r.summary.outcome,
        Outcome::Timeout,
        "the truth never reaches the point"
    );
    let dock = Vector3::new(0.0, -2.5, 0.0);
    let settled = Vector3::from(last.rho_m);
    let miss = (settled - (dock - b)).norm();
    assert!(
        miss < 1e-3,
        "settled at {settled}, expected {} (miss {miss} m)",
        dock - b
    );
    // And without the bias the same scenario docks at the point itself.
    let clean = run(PER_AXIS_TOML, "", &[]);
    assert_eq!(clean.summary.outcome, Outcome::Docked);
}

/// A potential scale error on the target only (Debye model, in which the force is linear
/// in each potential) makes the actual Coulomb force the planned one divided by
/// `1 + s_t`, `s_t` the run's draw.
#[test]
fn a_potential_scale_error_scales_the_coulomb_force_by_its_factor() {
    let r = run(
        BUILTIN_TOML,
        "[uncertainty]\nseed = 5\n[uncertainty.sensing]\ntarget_scale = 0.1\n",
        &[
            ("simulation.duration_s", f(3600.0)),
            ("simulation.record_every", Value::Integer(1)),
        ],
    );
    let s_t = r
        .summary
        .uncertainty
        .as_ref()
        .unwrap()
        .draws
        .target_potential_scale;
    assert!(s_t.abs() > 0.01, "draw {s_t}");
    let mut compared = 0;
    for rec in &r.records[..r.records.len() - 1] {
        let k = rec.knowledge.unwrap();
        let planned = Vector3::from(k.planned_coulomb_force_rtn_n);
        let actual = Vector3::from(rec.actuator.unwrap().coulomb_force_rtn_n);
        if planned.norm() == 0.0 {
            continue;
        }
        let expected = planned / (1.0 + s_t);
        assert!(
            (actual - expected).norm() <= 1e-9 * planned.norm(),
            "t = {}: actual {actual}, planned / (1 + s) = {expected}",
            rec.t_s
        );
        // The sensed (commanded) and true target potentials differ by the same factor.
        let [sensed_t, _] = k.sensed_potentials_v;
        let [true_t, _] = k.actual_potentials_v;
        assert!((true_t * (1.0 + s_t) - sensed_t).abs() <= 1e-9 * sensed_t.abs());
        compared += 1;
    }
    assert!(compared > 1000, "{compared} steps with a Coulomb force");
}

/// A delay of k steps: the command planned at step n acts at step n + k, exactly; before
/// step k nothing acts. Ideal actuation: the applied acceleration at step n is the
/// planned force of step n - k over its mass, to the bit.
#[test]
fn a_delay_shifts_the_commands_by_exactly_k_steps() {
    let k = 3;
    let r = run(
        PER_AXIS_TOML,
        &format!("[uncertainty.actuators]\ndelay_steps = {k}\n"),
        &[
            ("simulation.duration_s", f(600.0)),
            ("simulation.record_every", Value::Integer(1)),
        ],
    );
    let rows = &r.records[..r.records.len() - 1];
    assert_eq!(rows.len(), 600);
    for (n, rec) in rows.iter().enumerate() {
        if n < k {
            assert_eq!(rec.u_rtn_mps2, [0.0; 3], "step {n}");
            continue;
        }
        let then = &rows[n - k];
        let planned = then.knowledge.unwrap().planned_force_rtn_n;
        for (i, (u, p)) in rec.u_rtn_mps2.iter().zip(planned).enumerate() {
            assert_eq!(u * then.mass_kg, p, "step {n}, axis {i}");
        }
    }
    // Allocated: the thrust acting at step n is the thrust planned at n - k.
    let k = 2;
    let r = run(
        BUILTIN_TOML,
        &format!("[uncertainty.actuators]\ndelay_steps = {k}\n"),
        &[
            ("simulation.duration_s", f(300.0)),
            ("simulation.record_every", Value::Integer(1)),
        ],
    );
    let rows = &r.records[..r.records.len() - 1];
    for (n, rec) in rows.iter().enumerate() {
        let acting = rec.actuator.unwrap();
        if n < k {
            assert_eq!(acting.thrust_force_rtn_n, [0.0; 3]);
            assert_eq!(
                (acting.chaser_potential_v, acting.target_potential_v),
                (0.0, 0.0)
            );
            continue;
        }
        let then = rows[n - k].knowledge.unwrap();
        let planned_thrust = Vector3::from(then.planned_force_rtn_n)
            - Vector3::from(then.planned_coulomb_force_rtn_n);
        let got = Vector3::from(acting.thrust_force_rtn_n);
        assert!(
            (got - planned_thrust).norm() <= 1e-12 * Vector3::from(then.planned_force_rtn_n).norm(),
            "step {n}: {got} vs {planned_thrust}"
        );
    }
}

/// Every model off: a table of zeros is the run without the table (records and summary
/// field by field; the table only adds the knowledge columns, equal to the truth).
#[test]
fn every_model_off_is_the_run_without_them() {
    let zeros = "[uncertainty]\nseed = 99\n[uncertainty.navigation]\nposition_noise_m = [0.0, 0.0, 0.0]\n[uncertainty.sensing]\ntarget_scale = 0.0\n[uncertainty.actuators]\ndelay_steps = 0\n";
    for base in [PER_AXIS_TOML, BUILTIN_TOML] {
        let without = run(base, "", &[]);
        let with = run(base, zeros, &[]);
        assert_eq!(without.records.len(), with.records.len());
        let n = with.records.len();
        for (i, (a, b)) in without.records.iter().zip(&with.records).enumerate() {
            let k = b.knowledge.expect("knowledge recorded");
            // The last record (the run's end) holds the knowledge of the step before.
            if i + 1 < n {
                assert_eq!(k.nav_rho_m, b.rho_m);
                assert_eq!(k.nav_rho_dot_mps, b.rho_dot_mps);
            }
            let mut b = *b;
            b.knowledge = None;
            assert_eq!(*a, b);
        }
        let mut s = with.summary.clone();
        let u = s.uncertainty.take().unwrap();
        assert_eq!(u.knowledge.max_navigation_position_error_m, 0.0);
        assert_eq!(u.knowledge.max_potential_sensing_error_v, 0.0);
        assert_eq!(s, without.summary);
    }
}
