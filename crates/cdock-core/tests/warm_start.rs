//! Warm-started allocation (issue 10): along a whole hybrid docking, every warm allocation
//! equals a cold one, and the run docks as the earlier, independent search made it dock.

use cdock_core::allocation::{ActiveSetAllocator, Allocation, Allocator, Demand};
use cdock_core::demo::demo;
use cdock_core::orbit::Mee;
use cdock_core::orbit::frames::rtn_axes;
use cdock_core::sim::{Actuation, FinalPotentials, Outcome, Record, simulate};

/// Warm and cold allocations agree to this (relative), objective and residual.
const WARM_EQUALS_COLD_REL: f64 = 1e-9;
/// The run's docking time and propellant agree with the earlier search's to this
/// (relative): the search changed, the optimum it finds did not.
const SAME_RUN_REL: f64 = 1e-6;
/// Docking time (s) and propellant (kg) of `cdock run scenarios/hybrid.toml` with the grid
/// and golden-section search this search replaced (commit 48d50ea): an independent
/// algorithm reaching the same optima.
const EARLIER_DOCKING_TIME_S: f64 = 31_820.568_461_506_21;
const EARLIER_PROPELLANT_KG: f64 = 1.135_656_274_811_257_2e-5;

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

/// Every control step of the hybrid demo, replayed: the warm allocator (as the simulation
/// ran it) reproduces the run's allocations bit for bit, and a cold allocation of the
/// same demand has the same objective and residual to 1e-9 relative. The run docks at
/// the earlier search's time and with its propellant to 1e-6.
#[test]
fn warm_allocations_equal_cold_ones_along_the_hybrid_docking() {
    let mut d = demo().unwrap().allocated(20e3).unwrap();
    d.config.record_every = 1;
    let run = simulate(&d.config, &mut d.controller(false).unwrap()).unwrap();
    let s = &run.summary;
    assert_eq!(s.outcome, Outcome::Docked);
    assert!(
        relative(s.end_time_s, EARLIER_DOCKING_TIME_S) <= SAME_RUN_REL,
        "docked at {} s, the earlier search at {EARLIER_DOCKING_TIME_S} s",
        s.end_time_s
    );
    assert!(
        relative(s.propellant_kg, EARLIER_PROPELLANT_KG) <= SAME_RUN_REL,
        "propellant {} kg, the earlier search {EARLIER_PROPELLANT_KG} kg",
        s.propellant_kg
    );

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
