//! Warm-started allocation (issue 10): along a whole hybrid docking, every warm allocation
//! equals a cold one; the run's propellant, thruster delta-v and Coulomb impulse are the
//! integrals of its recorded currents and forces, its docking time that of the same
//! controller with ideal actuators; and a regression pin holds the run's docking time and
//! propellant.

use cdock_core::allocation::{ActiveSetAllocator, Allocation, Allocator, Demand};
use cdock_core::demo::demo;
use cdock_core::orbit::Mee;
use cdock_core::orbit::frames::rtn_axes;
use cdock_core::sim::{Actuation, FinalPotentials, Outcome, Record, SimResult, Summary, simulate};
use nalgebra::Vector3;

/// Warm and cold allocations agree to this (relative), objective and residual: measured
/// worst 2.3e-15 (the two searches land on the same `V_c`); the searches' certificates
/// only promise 1e-7 (the pruning gap), so 1e-13 checks more than they promise, that the
/// warm start finds the cold search's optimum, with room for rounding.
const WARM_EQUALS_COLD_REL: f64 = 1e-13;

/// Regression pin: the code's own output, not a reference. Docking time (s) and
/// propellant (kg) of `cdock run scenarios/hybrid.toml` as commit 6a354cc recorded them
/// (from the grid and golden-section search of commit 48d50ea, which that commit
/// replaced); bit for bit the output at commit 926fd84. The independent checks of these
/// numbers are in `hybrid_docking_totals_are_the_integrals_of_its_records` and
/// `hybrid_docks_when_the_same_controller_with_ideal_actuators_does`.
const REGRESSION_PIN_DOCKING_TIME_S: f64 = 31_820.568_461_506_21;
const REGRESSION_PIN_PROPELLANT_KG: f64 = 1.135_656_274_811_257_2e-5;
/// How far the pinned numbers may move (relative): they are reproduced to the bit; 1e-9
/// lets a change of rounding through (a sum reordered), and flags a change of the optima
/// the allocator finds (its certificate's gap is 1e-7) or of the dynamics.
const REGRESSION_PIN_REL: f64 = 1e-9;

fn mee(x: &[f64; 6]) -> Mee {
    Mee::try_new(x[0], x[1], x[2], x[3], x[4], x[5]).unwrap()
}

/// The demand the simulation handed the allocator at a record's control instant.
fn demand_of(record: &Record, mu: f64, environment_current_a: f64) -> Demand {
    let ts = mee(&record.target_mee).to_cartesian(mu).unwrap();
    let cs = mee(&record.chaser_mee).to_cartesian(mu).unwrap();
    let axes = rtn_axes(&cs).unwrap();
    let demand = nalgebra::Vector3::from(record.demand_rtn_mps2) * record.mass_kg;
    let mut d = Demand::new(demand, axes.tr_mul(&(ts.r_m - cs.r_m)));
    d.environment_current_a = environment_current_a;
    d
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(f64::MIN_POSITIVE)
}

/// The totals against the integrals of the records (relative): sums of 31 822 positive
/// terms, which a different order of summation changes by about sqrt(n) EPS = 4e-14
/// (n EPS = 7e-12 at worst); measured 0 (the same order).
const INTEGRAL_REL: f64 = 1e-12;
/// Each record's mass flow, thrust (relative to the sum of the emitters' thrust
/// magnitudes) and mass against the hand formulas: a dozen terms, measured worst 2 EPS.
const RECORD_REL: f64 = 16.0 * f64::EPSILON;
/// Docking time of the hybrid run against the ideal-actuator run of the same controller,
/// s: measured 0.108 s (what the zero-order hold of forces leaves out); 1 s is ten times
/// that, 3e-5 of the docking time.
const IDEAL_DOCKING_TIME_TOL_S: f64 = 1.0;

/// The hybrid demo with every control step recorded.
fn hybrid_run() -> (cdock_core::demo::Demo, SimResult) {
    let mut d = demo().unwrap().allocated(20e3).unwrap();
    d.config.record_every = 1;
    let run = simulate(&d.config, &mut d.controller(false).unwrap()).unwrap();
    assert_eq!(run.summary.outcome, Outcome::Docked);
    (d, run)
}

/// Regression pin (see [`REGRESSION_PIN_DOCKING_TIME_S`]): the code's own earlier output.
#[test]
fn regression_pin_hybrid_docking_time_and_propellant() {
    let (_, run) = hybrid_run();
    let s: &Summary = &run.summary;
    assert!(
        relative(s.end_time_s, REGRESSION_PIN_DOCKING_TIME_S) <= REGRESSION_PIN_REL,
        "docked at {} s, pinned {REGRESSION_PIN_DOCKING_TIME_S} s",
        s.end_time_s
    );
    assert!(
        relative(s.propellant_kg, REGRESSION_PIN_PROPELLANT_KG) <= REGRESSION_PIN_REL,
        "propellant {} kg, pinned {REGRESSION_PIN_PROPELLANT_KG} kg",
        s.propellant_kg
    );
}

/// Every control step of the hybrid demo, replayed: the warm allocator (as the simulation
/// ran it) reproduces the run's allocations bit for bit, and a cold allocation of the
/// same demand has the same objective and residual to [`WARM_EQUALS_COLD_REL`].
#[test]
fn warm_allocations_equal_cold_ones_along_the_hybrid_docking() {
    let (d, run) = hybrid_run();
    let s = &run.summary;

    let Actuation::Allocated(a) = d.config.actuation else {
        panic!("the hybrid demo allocates")
    };
    assert_eq!(a.final_potentials, FinalPotentials::Zero);
    let mut warm = ActiveSetAllocator::try_new(a.config).unwrap();
    let mut cold = ActiveSetAllocator::try_new(a.config).unwrap();
    let (mut searched, mut worst_objective, mut worst_residual) = (0, 0.0_f64, 0.0_f64);
    let period = d.config.control_period_s;
    // Records at control instants (the last one is the docking event, after its step).
    let steps: Vec<&Record> = run
        .records
        .iter()
        .filter(|r| (r.t_s / period).fract() == 0.0)
        .collect();
    assert_eq!(steps.len() as u64, s.control_steps);
    for record in steps {
        let demand = demand_of(record, d.config.mu_m3_s2, a.environment_current_a);
        let last_metres = demand.target_from_chaser_rtn_m.norm() < a.final_distance_m;
        let mut held = demand;
        held.max_potential_difference_v = Some(a.safe_potential_difference_v);
        let (w, c): (Allocation, Allocation) = if last_metres {
            (
                warm.allocate_at(&held, 0.0).unwrap(),
                cold.allocate_at(&held, 0.0).unwrap(),
            )
        } else {
            searched += 1;
            cold.reset_warm_start();
            (
                warm.allocate(&demand).unwrap(),
                cold.allocate(&demand).unwrap(),
            )
        };
        // The replay is the run: the same allocation, bit for bit.
        let actuator = record.actuator.unwrap();
        assert_eq!(
            w.chaser_potential_v, actuator.chaser_potential_v,
            "t = {} s",
            record.t_s
        );
        assert_eq!(
            w.gun_current_a, actuator.gun_current_a,
            "t = {} s",
            record.t_s
        );
        for (k, i) in w.thruster_currents().iter().enumerate() {
            assert_eq!(
                [i.positive_a, i.negative_a],
                actuator.thruster_currents_a[k],
                "t = {} s",
                record.t_s
            );
        }
        let (ro, rr) = (
            relative(w.objective, c.objective),
            (w.residual_n() - c.residual_n()).abs() / w.force_rtn_n.norm().max(1e-300),
        );
        assert!(
            ro <= WARM_EQUALS_COLD_REL && rr <= WARM_EQUALS_COLD_REL,
            "t = {} s: warm objective {} residual {} at {} V, cold {} {} at {} V",
            record.t_s,
            w.objective,
            w.residual_n(),
            w.chaser_potential_v,
            c.objective,
            c.residual_n(),
            c.chaser_potential_v
        );
        worst_objective = worst_objective.max(ro);
        worst_residual = worst_residual.max(rr);
    }
    assert!(searched > 20_000, "only {searched} searched steps");
    eprintln!(
        "{} control steps ({searched} searched): warm vs cold objective {worst_objective:.1e}, \
         residual {worst_residual:.1e} (relative)",
        s.control_steps
    );
}

/// The run's totals from its records, by hand (the electrospray model): each emitter
/// polarity not cut off (`V_eff = V_th + s V_c > 0`) with current `I` burns
/// `I/(q/m)` kg/s and thrusts `I sqrt(2 V_eff/(q/m))` N along its direction (chaser body
/// = RTN); a command is held from its control instant to the next record (zero-order
/// hold), so the propellant is the sum of flow times hold, the chaser mass the stage mass
/// less the propellant so far, the thruster delta-v the sum of |thrust|/mass times hold and
/// the Coulomb impulse that of |Coulomb force| times hold.
#[test]
fn hybrid_docking_totals_are_the_integrals_of_its_records() {
    let (d, run) = hybrid_run();
    let Actuation::Allocated(a) = d.config.actuation else {
        panic!("the hybrid demo allocates")
    };
    let schedule = d.config.staging.expect("the demo stages").schedule;
    let thrusters = a.config.thrusters.as_slice();
    let (mut propellant, mut dv, mut impulse) = (0.0_f64, 0.0_f64, 0.0_f64);
    let (mut worst_flow, mut worst_thrust, mut worst_mass) = (0.0_f64, 0.0_f64, 0.0_f64);
    for pair in run.records.windows(2) {
        let (r, next) = (&pair[0], &pair[1]);
        let act = r.actuator.expect("allocated records");
        let (mut flow, mut thrust, mut thrust_size) = (0.0, Vector3::zeros(), 0.0);
        for (e, [i_pos, i_neg]) in thrusters.iter().zip(act.thruster_currents_a) {
            for (sign, current) in [(1.0, i_pos), (-1.0, i_neg)] {
                let v_eff = e.v_th_v() + sign * act.chaser_potential_v;
                if v_eff <= 0.0 {
                    assert_eq!(
                        current, 0.0,
                        "t = {} s: a cut-off emitter carries current",
                        r.t_s
                    );
                    continue;
                }
                let q_m = e.q_over_m_c_per_kg();
                let f = current * (2.0 * v_eff / q_m).sqrt();
                flow += current / q_m;
                thrust += e.direction_body() * f;
                thrust_size += f;
            }
        }
        worst_flow = worst_flow.max(relative(act.mass_flow_kg_s, flow));
        let recorded = Vector3::from(act.thrust_force_rtn_n);
        worst_thrust = worst_thrust.max((recorded - thrust).norm() / thrust_size.max(1e-300));
        let stage_mass = schedule.initial_mass_kg() - f64::from(r.stage) * schedule.stage_mass_kg();
        worst_mass = worst_mass.max((r.mass_kg - (stage_mass - propellant)).abs() / r.mass_kg);
        let hold = next.t_s - r.t_s;
        propellant += flow * hold;
        dv += recorded.norm() / r.mass_kg * hold;
        impulse += Vector3::from(act.coulomb_force_rtn_n).norm() * hold;
    }
    let s = &run.summary;
    for (what, total, by_hand) in [
        ("propellant (kg)", s.propellant_kg, propellant),
        ("thruster delta-v (m/s)", s.thruster_delta_v_mps, dv),
        ("Coulomb impulse (N s)", s.coulomb_impulse_ns, impulse),
    ] {
        assert!(
            relative(total, by_hand) <= INTEGRAL_REL,
            "{what}: summary {total:e}, integral of the records {by_hand:e}"
        );
    }
    assert!(propellant > 0.0 && dv > 0.0 && impulse > 0.0);
    assert!(
        worst_flow <= RECORD_REL && worst_thrust <= RECORD_REL && worst_mass <= RECORD_REL,
        "flow {worst_flow:e}, thrust {worst_thrust:e}, mass {worst_mass:e} (relative)"
    );
}

/// The allocator meets the PTSMC's demand exactly along the whole run (zero force
/// residual), so the hybrid docking is the ideal-actuator docking of the same controller
/// (`demo()`: no allocator, no Coulomb or thruster model, no propellant) but for what the
/// holds keep constant: the ideal run holds the acceleration over each 1 s control step,
/// the allocated one the potentials and currents, so its Coulomb force follows the
/// distance within the step and its acceleration the falling mass. The ideal run docks
/// 0.108 s earlier; both dock within the PTSMC's predefined time T1 + T2, the
/// independent bound.
#[test]
fn hybrid_docks_when_the_same_controller_with_ideal_actuators_does() {
    let (_, run) = hybrid_run();
    let ideal_demo = demo().unwrap();
    assert!(matches!(ideal_demo.config.actuation, Actuation::Ideal));
    let ideal = simulate(
        &ideal_demo.config,
        &mut ideal_demo.controller(false).unwrap(),
    )
    .unwrap();
    assert_eq!(ideal.summary.outcome, Outcome::Docked);
    let s = &run.summary;
    let guarantee = s.guarantee_time_s.expect("the PTSMC has a predefined time");
    assert!(
        (s.end_time_s - ideal.summary.end_time_s).abs() <= IDEAL_DOCKING_TIME_TOL_S,
        "hybrid docks at {} s, ideal actuators at {} s",
        s.end_time_s,
        ideal.summary.end_time_s
    );
    assert!(s.end_time_s <= guarantee && ideal.summary.end_time_s <= guarantee);
    assert!(
        run.records
            .iter()
            .all(|r| r.actuator.is_some_and(|a| a.force_residual_n == 0.0))
    );
}
