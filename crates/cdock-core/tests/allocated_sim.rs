//! Closed-loop runs with allocated actuation (docs/model.md sections 4, 10, 11): the chaser
//! feels the allocated Coulomb force and thrust, propellant lowers its mass.

use cdock_core::demo::demo;
use cdock_core::sim::{Guarantee, Outcome, simulate};

/// Issue 4: the demo with the no_std allocator (hybrid, 20 kV) docks without collision;
/// mass and charge bookkeeping close.
#[test]
fn hybrid_demo_with_the_no_std_allocator_docks_and_the_books_close() {
    let d = demo().unwrap().allocated(20e3).unwrap();
    let r = simulate(&d.config, &mut d.controller(false).unwrap()).unwrap();
    let s = &r.summary;
    println!(
        "hybrid: {:?} at {:.0} s, propellant {:.3e} kg, thruster dv {:.3e}, Coulomb impulse {:.3e} N s, peak current {:.3e} A, saturated {}",
        s.outcome,
        s.end_time_s,
        s.propellant_kg,
        s.thruster_delta_v_mps,
        s.coulomb_impulse_ns,
        s.peak_current_a,
        s.saturated_steps
    );
    assert_eq!(s.outcome, Outcome::Docked, "{s:?}");
    assert!(s.min_distance_m > 2.0);
    // Mass: m0 = final + propellant + ejected stages, to the rounding of sums of 150 kg
    // (4 EPS of it; measured 0).
    let ejected = 10.0 * s.separations.len() as f64;
    assert!(
        (150.0 - (s.final_mass_kg + s.propellant_kg + ejected)).abs() <= 4.0 * f64::EPSILON * 150.0,
        "mass books: {} + {} + {ejected}",
        s.final_mass_kg,
        s.propellant_kg
    );
    assert!(s.propellant_kg > 0.0);
    // Charge: every allocation held the potential, to the round-off of a balance of a
    // dozen currents up to the gun's 3 mA: 32 EPS of that, 2.1e-17 A (measured 7.0e-19 A
    // here, 2.7e-18 A over random demands in tests/python/test_allocation.py).
    assert!(
        s.max_charge_residual_a <= 32.0 * f64::EPSILON * 3e-3,
        "charge residual {}",
        s.max_charge_residual_a
    );
    assert!(s.coulomb_impulse_ns > 0.0);
    let _ = Guarantee::Held;
}

/// Issue 4: with all voltage limits zero, the hybrid run (gun on board, truth Coulomb
/// model evaluated at zero potentials) is the thrusters-only run (no gun): no Coulomb
/// force, an idle gun, and the same trajectory and currents. The two QPs differ by the gun
/// variable, so their solutions agree to the solver's rounding, not bit for bit: measured
/// 0.25 EPS of I_max for the currents, 1.4e-19 A of idle gun current, the same trajectory
/// and propellant to the bit.
#[test]
fn zero_voltage_limits_give_exactly_the_thrusters_only_run() {
    let mut base = demo().unwrap();
    // T1 = T2 = 20 h keeps the thrusters-only demand feasible: the least-current solution
    // is then unique (an infeasible step's least-residual set need not be).
    base.ptsmc =
        cdock_core::control::PtsmcParams::new(72_000.0, 72_000.0, base.ptsmc.length_scale_m);
    let mut config = base.config;
    config.duration_s = 3_000.0;
    config.record_every = 100;
    let hybrid = {
        let mut c = config;
        c.actuation = base.allocated(0.0).unwrap().config.actuation;
        simulate(&c, &mut base.controller(false).unwrap()).unwrap()
    };
    let thrusters_only = {
        let mut c = config;
        let mut a = cdock_core::demo::demo_actuation(0.0).unwrap();
        a.config.gun = None;
        c.actuation = cdock_core::sim::Actuation::Allocated(a);
        simulate(&c, &mut base.controller(false).unwrap()).unwrap()
    };
    assert_eq!(hybrid.records.len(), thrusters_only.records.len());
    for (h, t) in hybrid.records.iter().zip(&thrusters_only.records) {
        let (ha, ta) = (h.actuator.unwrap(), t.actuator.unwrap());
        assert_eq!(ha.chaser_potential_v, 0.0);
        assert_eq!(ha.target_potential_v, 0.0);
        assert_eq!(ha.coulomb_force_rtn_n, [0.0; 3]);
        // Idle to the round-off of the charge balance (32 EPS of its 3 mA limit).
        assert!(
            ha.gun_current_a <= 32.0 * f64::EPSILON * 3e-3,
            "gun {}",
            ha.gun_current_a
        );
        for (a, b) in ha
            .thruster_currents_a
            .iter()
            .flatten()
            .zip(ta.thruster_currents_a.iter().flatten())
        {
            // Two solutions, each at the solver's rounding: to 16 EPS of I_max.
            assert!(
                (a - b).abs() <= 16.0 * f64::EPSILON * 0.5e-3,
                "currents {a} vs {b}"
            );
        }
        let d = (0..3)
            .map(|i| (h.rho_m[i] - t.rho_m[i]).abs())
            .fold(0.0, f64::max);
        // Forces equal to 16 EPS move the relative position far less than its round-off
        // from inertial states at GEO, 4 EPS of 42 164 km = 37 nm.
        assert!(
            d <= 4.0 * f64::EPSILON * 42_164e3,
            "trajectories differ by {d} m at t = {}",
            h.t_s
        );
    }
    assert_eq!(hybrid.summary.saturated_steps, 0);
    assert_eq!(hybrid.summary.outcome, thrusters_only.summary.outcome);
    // Currents equal to 16 EPS of I_max (about 1e-14 of the flow): to 1e-13 (measured 0).
    assert!(
        (hybrid.summary.propellant_kg - thrusters_only.summary.propellant_kg).abs()
            <= 1e-13 * hybrid.summary.propellant_kg
    );
    assert_eq!(hybrid.summary.coulomb_impulse_ns, 0.0);
    assert!(hybrid.summary.propellant_kg > 0.0);
}

/// The bisection finds the shortest feasible T (T1 = T2 = T) for the ideal actuator with
/// per-axis limit a_max; the closed-form initial demand (docs/model.md section 9, unit scaled
/// error, z0 = 1 with tau = m1 q1 T1 / e) gives it independently:
/// gamma + L e^2 / (m1 q1 m2 q2 T^2) = a_max.
#[test]
fn bisection_finds_the_horizon_the_closed_form_predicts() {
    use cdock_core::control::PtsmcParams;
    use cdock_core::sim::horizon::shortest_feasible_horizon;
    use std::f64::consts::E;
    let base = demo().unwrap();
    let a_max = base.limit.force_max_n().x / 150.0;
    let p = base.ptsmc;
    let t_star =
        (p.length_scale_m * E * E / (p.m1 * p.q1 * p.m2 * p.q2 * (a_max - p.gamma_mps2))).sqrt();
    let run = |t: f64| -> Result<_, cdock_core::Error> {
        let mut d = base.clone();
        d.ptsmc = PtsmcParams::new(t, t, p.length_scale_m);
        d.config.duration_s = 2.0 * t;
        d.config.stop_on_saturation = true;
        d.config.staging = None;
        Ok(simulate(&d.config, &mut d.controller(true)?)?.summary)
    };
    let h = shortest_feasible_horizon(run, 1_000.0, 100_000.0, 1e-3).unwrap();
    println!(
        "horizon {:.1} s vs closed form {t_star:.1} s in {} runs",
        h.horizon_s, h.runs
    );
    assert!(
        (h.horizon_s - t_star).abs() < 0.02 * t_star,
        "{} vs {t_star}",
        h.horizon_s
    );
}

/// docs/model.md section 11: without bringing the potentials together before contact, the
/// hybrid demo docks with the craft at different potentials, which is an arcing failure.
#[test]
fn docking_with_the_potentials_apart_is_reported_as_arcing() {
    let mut d = demo().unwrap().allocated(20e3).unwrap();
    if let cdock_core::sim::Actuation::Allocated(a) = &mut d.config.actuation {
        a.final_distance_m = 0.0;
    }
    let s = simulate(&d.config, &mut d.controller(false).unwrap())
        .unwrap()
        .summary;
    assert_eq!(s.outcome, Outcome::Arcing, "{:?}", s.outcome);
}

/// docs/model.md section 11: inside the final distance the potentials are brought together, to
/// zero by default (`FinalPotentials::Zero`: V_c held at 0, V_t within the safe difference
/// of it) or to a common value the allocator picks (`Equal`). A final distance the chaser
/// crosses early (49.5 m, it starts 50 m out) keeps the runs short.
#[test]
fn inside_the_final_distance_the_potentials_go_to_zero_or_together() {
    use cdock_core::sim::{Actuation, FinalPotentials};
    let run = |mode: FinalPotentials| {
        let mut d = demo().unwrap().allocated(20e3).unwrap();
        d.config.duration_s = 1_500.0;
        d.config.record_every = 1;
        if let Actuation::Allocated(a) = &mut d.config.actuation {
            a.final_distance_m = 49.5;
            a.final_potentials = mode;
        }
        simulate(&d.config, &mut d.controller(false).unwrap()).unwrap()
    };
    let inside = |r: &cdock_core::sim::SimResult| -> Vec<cdock_core::sim::ActuatorRecord> {
        r.records
            .iter()
            .filter(|rec| (nalgebra::Vector3::from(rec.rho_m)).norm() < 49.5 - 1e-3)
            .filter_map(|rec| rec.actuator)
            .collect()
    };
    let zero = run(FinalPotentials::Zero);
    let z = inside(&zero);
    assert!(z.len() > 100, "{} records inside", z.len());
    for a in &z {
        assert_eq!(a.chaser_potential_v, 0.0);
        assert!(
            a.target_potential_v.abs() <= 1e-9,
            "{}",
            a.target_potential_v
        );
        assert!(a.coulomb_force_rtn_n.iter().all(|f| f.abs() < 1e-15));
    }
    let equal = run(FinalPotentials::Equal);
    let e = inside(&equal);
    assert!(e.len() > 100);
    for a in &e {
        assert!((a.target_potential_v - a.chaser_potential_v).abs() <= 1e-9);
    }
    // Held together at a common potential, not at zero: the chaser keeps a potential.
    assert!(e.iter().any(|a| a.chaser_potential_v.abs() > 100.0));
}

/// Issue 11: the on-board sequence the firmware runs (the no_std demo pieces, the PTSMC
/// step, `onboard::allocate_command` on one allocator called in order) replays the
/// simulation's first 40 control steps bit for bit: the simulation's per-step allocation
/// is that sequence.
#[test]
fn the_on_board_sequence_replays_the_simulation() {
    use cdock_core::allocation::ActiveSetAllocator;
    use cdock_core::control::{ControlInput, Controller as _};
    use cdock_core::demo::{
        demo_allocated_controller, demo_allocator_config, demo_potential_rules,
    };
    use cdock_core::onboard::allocate_command;
    use cdock_core::orbit::Mee;
    use cdock_core::sim::Actuation;
    use nalgebra::{Vector3, Vector6};

    let d = demo().unwrap().allocated(20e3).unwrap();
    let mut config = d.config;
    config.record_every = 1;
    config.duration_s = 40.0;
    let r = simulate(&config, &mut d.controller(false).unwrap()).unwrap();
    let Actuation::Allocated(a) = config.actuation else {
        panic!("not allocated")
    };
    assert_eq!(a.potential_rules(), demo_potential_rules());
    let mut controller = demo_allocated_controller().unwrap();
    let mut allocator = ActiveSetAllocator::try_new(demo_allocator_config(20e3).unwrap()).unwrap();
    let steps = r.summary.control_steps as usize;
    assert_eq!(steps, 40);
    for rec in r.records.iter().take(steps) {
        let input = ControlInput {
            t_s: rec.t_s,
            target: Mee::try_from_vector(&Vector6::from(rec.target_mee)).unwrap(),
            chaser: Mee::try_from_vector(&Vector6::from(rec.chaser_mee)).unwrap(),
            mass_kg: rec.mass_kg,
        };
        let out = controller.step(&input).unwrap();
        let alloc = allocate_command(
            &mut allocator,
            &a.potential_rules(),
            config.mu_m3_s2,
            &input,
            &out,
        )
        .unwrap();
        let act = rec.actuator.unwrap();
        let bits = |x: f64| x.to_bits();
        assert_eq!(
            out.demand_rtn_mps2.map(bits),
            Vector3::from(rec.demand_rtn_mps2).map(bits),
            "t = {}",
            rec.t_s
        );
        assert_eq!(bits(alloc.chaser_potential_v), bits(act.chaser_potential_v));
        assert_eq!(bits(alloc.target_potential_v), bits(act.target_potential_v));
        assert_eq!(bits(alloc.gun_current_a), bits(act.gun_current_a));
        assert_eq!(bits(alloc.mass_flow_kg_s), bits(act.mass_flow_kg_s));
        for (c, [p, n]) in alloc
            .thruster_currents()
            .iter()
            .zip(act.thruster_currents_a)
        {
            assert_eq!((bits(c.positive_a), bits(c.negative_a)), (bits(p), bits(n)));
        }
    }
}

/// Issue 14 class 8: an environment current of 10 mA, beyond the 3 mA the six emitters
/// can carry at any potential, saturates every control step (recorded in the
/// `saturated` column and counted in `saturated_steps`, with the charge residual of
/// the nearest current carried, +3 mA - 10 mA), and the run goes on to its end instead
/// of failing; `Allocated::validate` (what `check` runs) refuses the configuration with
/// the numbers. On main the run failed at t = 0 ("allocation failed at t = 0 s: the
/// charge balance cannot be met at any allowed V_c") and validate accepted it.
#[test]
fn an_unbalanceable_environment_current_saturates_every_step_and_the_run_goes_on() {
    use cdock_core::allocation::AllocationError;
    use cdock_core::sim::Actuation;
    for i_env in [1e-2, -2e-2] {
        let mut d = demo().unwrap().allocated(20e3).unwrap();
        d.config.duration_s = 120.0;
        let Actuation::Allocated(a) = &mut d.config.actuation else {
            panic!("allocated")
        };
        a.environment_current_a = i_env;
        let (lo, hi) = a.config.net_current_range_a(0.0).unwrap();
        // Six 0.5 mA emitters and the 3 mA electron gun (s_g = -1).
        assert!((lo + 6e-3).abs() < 1e-15 && (hi - 3e-3).abs() < 1e-15);
        assert!(matches!(
            a.validate(),
            Err(AllocationError::EnvironmentCurrentOutOfReach { environment_current_a, min_a, max_a })
                if environment_current_a == i_env && min_a == lo && max_a == hi
        ));
        let r = simulate(&d.config, &mut d.controller(false).unwrap()).unwrap();
        let s = &r.summary;
        assert_eq!(s.outcome, Outcome::Timeout, "{s:?}");
        assert_eq!(s.end_time_s, 120.0);
        assert!(s.control_steps >= 120, "{s:?}");
        assert_eq!(s.saturated_steps, s.control_steps, "{s:?}");
        assert_eq!(s.guarantee, Guarantee::VoidSaturated);
        let expected = i_env.clamp(lo, hi) - i_env;
        assert!(
            (s.max_charge_residual_a - expected.abs()).abs() < 1e-12,
            "{} A, expected {expected} A",
            s.max_charge_residual_a
        );
        for rec in &r.records {
            assert!(rec.saturated, "t = {} s", rec.t_s);
            let act = rec.actuator.unwrap();
            assert!((act.charge_residual_a - expected).abs() < 1e-12, "{act:?}");
        }
    }
}
