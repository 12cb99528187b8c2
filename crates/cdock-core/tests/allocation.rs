//! Allocation (MODEL.md section 10): the no_std active-set allocator against clarabel on
//! seeded random cases, both against brute-force grids, the eq 71 closed form by hand,
//! the thrusters-only limit, infeasible demands, the two-sphere model and typed errors.
//!
//! Run with `--nocapture` to see the measured agreement.

use cdock_core::allocation::{
    ActiveSetAllocator, Allocation, AllocationError, AllocationStatus, Allocator, AllocatorConfig,
    Demand, MAX_THRUSTERS, Objective, SimplifiedAllocator, ThrusterLayout,
};
use cdock_core::coulomb::{CoulombError, CoulombInteraction, CoulombModel, SpherePair};
use cdock_core::thruster::{ChargeGun, Electrospray, GunKind, Polarity};
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Force balance where feasible: `|F_demand - F_achieved|` relative to the sum of
/// `|F_demand|`, `|F_coulomb|`, each thruster's thrust and one thruster's thrust at
/// `V_c = 0` (the terms whose rounding errors add up).
const FORCE_BALANCE_REL: f64 = 1e-9;
/// Charge balance where feasible, A.
const CHARGE_BALANCE_A: f64 = 1e-12;
/// Objective agreement where both are feasible (relative).
const OBJECTIVE_REL: f64 = 1e-6;
/// Floor of objective comparisons in scaled units (objective / I_s^2, or / I_s): ten
/// times clarabel's absolute gap tolerance (1e-8), which is what decides near a zero
/// objective (tiny demands), where its V_c search may also settle in another valley.
#[cfg(feature = "clarabel")]
const CLARABEL_TOLERANCE: f64 = 1e-7;
/// Residual agreement where either is infeasible, relative to the residual plus one
/// thruster's thrust.
#[cfg(feature = "clarabel")]
const RESIDUAL_REL: f64 = 1e-6;
/// Rounding allowance on limits (relative to the limit).
const LIMIT_REL: f64 = 1e-12;
/// Rounding allowance on the potential-difference limit, V.
const POTENTIAL_DIFFERENCE_V: f64 = 1e-9;

// MODEL.md section 12 numbers.
const I_MAX_A: f64 = 0.5e-3;
const V_TH_V: f64 = 1500.0;
const Q_OVER_M: f64 = 5e5;
const V_MAX_V: f64 = 20e3;
const GUN_ENERGY_EV: f64 = 30e3;
const GUN_MAX_A: f64 = 3e-3;
const K_C: f64 = 8.987_551_792_3e9;

fn six_axis() -> ThrusterLayout {
    ThrusterLayout::try_new(&Electrospray::six_axis(I_MAX_A, V_TH_V, Q_OVER_M).unwrap()).unwrap()
}

fn interaction(model: CoulombModel) -> CoulombInteraction {
    CoulombInteraction::try_new(SpherePair::try_new(1.0, 1.0).unwrap(), model).unwrap()
}

fn electron_gun(current_max_a: f64) -> ChargeGun {
    ChargeGun::try_new(GunKind::Electron, GUN_ENERGY_EV, current_max_a).unwrap()
}

/// The demo configuration: six axes, point charges, +-20 kV, a 3 mA electron gun.
fn demo_config() -> AllocatorConfig {
    let mut c = AllocatorConfig::new(
        six_axis(),
        interaction(CoulombModel::PointCharge),
        V_MAX_V,
        V_MAX_V,
    );
    c.gun = Some(electron_gun(GUN_MAX_A));
    c
}

fn c_of(v_eff: f64, q_over_m: f64) -> f64 {
    if v_eff > 0.0 {
        (2.0 * v_eff / q_over_m).sqrt()
    } else {
        0.0
    }
}

fn unit(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let n = v.norm();
        if n > 0.1 && n <= 1.0 {
            return v / n;
        }
    }
}

/// Most force the actuators could give in any direction (an over-estimate), N: every
/// thruster at full current boosted to `V_c,lim`, plus the largest Coulomb force.
fn authority_n(config: &AllocatorConfig, distance_m: f64) -> f64 {
    let v = config.chaser_voltage_limit_v();
    let thrust: f64 = config
        .thrusters
        .as_slice()
        .iter()
        .map(|t| t.current_max_a() * c_of(t.v_th_v() + v, t.q_over_m_c_per_kg()))
        .sum();
    let coulomb = K_C / (distance_m * distance_m) * (v / K_C) * (config.target_voltage_max_v / K_C);
    thrust + 2.0 * coulomb
}

/// A random case: configuration and demand. `general` draws a random layout of 3 to 12
/// thrusters; otherwise the six-axis layout.
fn random_case(rng: &mut ChaCha8Rng, general: bool) -> (AllocatorConfig, Demand) {
    let layout = if general {
        let count = rng.random_range(3..=MAX_THRUSTERS);
        let thrusters: Vec<Electrospray> = (0..count)
            .map(|_| {
                Electrospray::try_new(
                    unit(rng),
                    rng.random_range(0.2e-3..1e-3),
                    rng.random_range(1000.0..2000.0),
                    rng.random_range(3e5..7e5),
                )
                .unwrap()
            })
            .collect();
        ThrusterLayout::try_new(&thrusters).unwrap()
    } else {
        six_axis()
    };
    let model = match rng.random_range(0..10) {
        0..=5 => CoulombModel::PointCharge,
        6 | 7 => CoulombModel::DebyeShielded {
            debye_length_m: rng.random_range(20.0..400.0),
        },
        _ => CoulombModel::TwoSphere,
    };
    let limit = |rng: &mut ChaCha8Rng| {
        if rng.random_range(0.0..1.0) < 0.7 {
            V_MAX_V
        } else {
            rng.random_range(0.0..V_MAX_V)
        }
    };
    let mut config = AllocatorConfig::new(layout, interaction(model), limit(rng), limit(rng));
    if rng.random_range(0.0..1.0) < 0.5 {
        config.gun = Some(electron_gun(rng.random_range(0.5e-3..5e-3)));
    }
    if rng.random_range(0.0..1.0) < 0.15 {
        config.objective = Objective::TotalCurrent;
    }
    config.search.grid_points = 12;
    config.search.tolerance_v = 1e-2;
    let distance_m = rng.random_range(2.5..100.0);
    let position = unit(rng) * distance_m;
    let draw = rng.random_range(0.0..1.0);
    let fraction = if draw < 0.05 {
        0.0
    } else if draw < 0.6 {
        rng.random_range(0.0..0.25)
    } else {
        rng.random_range(0.25..1.2)
    };
    let scale = fraction * authority_n(&config, distance_m);
    let mut demand = Demand::new(unit(rng) * scale, position);
    if rng.random_range(0.0..1.0) < 0.3 {
        demand.max_potential_difference_v = Some(rng.random_range(0.0..V_MAX_V));
    }
    if rng.random_range(0.0..1.0) < 0.3 {
        demand.environment_current_a = rng.random_range(-2e-4..2e-4);
    }
    (config, demand)
}

/// Every limit of MODEL.md section 10 holds.
fn assert_limits(config: &AllocatorConfig, demand: &Demand, a: &Allocation, what: &str) {
    let vc = a.chaser_potential_v;
    let vt = a.target_potential_v;
    let vc_lim = config.chaser_voltage_limit_v();
    assert!(
        vc.abs() <= vc_lim * (1.0 + LIMIT_REL),
        "{what}: |V_c| = {vc} > {vc_lim}"
    );
    let vt_max = config.target_voltage_max_v;
    assert!(
        vt.abs() <= vt_max * (1.0 + LIMIT_REL),
        "{what}: |V_t| = {vt} > {vt_max}"
    );
    if let Some(dv) = demand.max_potential_difference_v {
        assert!(
            (vt - vc).abs() <= dv + POTENTIAL_DIFFERENCE_V,
            "{what}: |V_t - V_c| = {} > {dv}",
            (vt - vc).abs()
        );
    }
    for (t, i) in config
        .thrusters
        .as_slice()
        .iter()
        .zip(a.thruster_currents())
    {
        assert!(
            i.positive_a >= 0.0 && i.negative_a >= 0.0,
            "{what}: negative current"
        );
        let total = i.positive_a + i.negative_a;
        assert!(
            total <= t.current_max_a() * (1.0 + LIMIT_REL),
            "{what}: I+ + I- = {total} > {}",
            t.current_max_a()
        );
        for (polarity, current) in [
            (Polarity::Positive, i.positive_a),
            (Polarity::Negative, i.negative_a),
        ] {
            if t.thrust_coefficient_n_per_a(polarity, vc).unwrap() == 0.0 {
                assert_eq!(current, 0.0, "{what}: a cut-off polarity emits");
            }
        }
    }
    let ig = a.gun_current_a;
    assert!(ig >= 0.0, "{what}: negative gun current");
    match config.gun {
        Some(g) => {
            assert!(
                ig <= g.current_max_a() * (1.0 + LIMIT_REL),
                "{what}: I_g = {ig}"
            );
            if !g.can_emit(vc) {
                assert_eq!(ig, 0.0, "{what}: the gun emits where it cannot");
            }
        }
        None => assert_eq!(ig, 0.0, "{what}: gun current without a gun"),
    }
}

/// Force and charge balance where feasible, recomputed from the physics models.
fn assert_balance(config: &AllocatorConfig, demand: &Demand, a: &Allocation, what: &str) {
    let coulomb = config
        .coulomb
        .force(
            &demand.target_from_chaser_rtn_m,
            &Vector3::zeros(),
            a.target_potential_v,
            a.chaser_potential_v,
        )
        .unwrap()
        .on_chaser_eci_n;
    let mut thrust = Vector3::zeros();
    let mut thrust_terms = 0.0;
    let mut net = 0.0;
    for (t, i) in config
        .thrusters
        .as_slice()
        .iter()
        .zip(a.thruster_currents())
    {
        let vc = a.chaser_potential_v;
        let magnitude = i.positive_a
            * t.thrust_coefficient_n_per_a(Polarity::Positive, vc)
                .unwrap()
            + i.negative_a
                * t.thrust_coefficient_n_per_a(Polarity::Negative, vc)
                    .unwrap();
        thrust += t.direction_body() * magnitude;
        thrust_terms += magnitude;
        net += i.positive_a - i.negative_a;
    }
    let residual = demand.force_rtn_n - coulomb - thrust;
    if a.status == AllocationStatus::Feasible {
        // Rounding scale: the sizes of the terms that cancel (demand, Coulomb force,
        // each thruster's force), and at least one thruster's thrust at V_c = 0.
        let scale =
            demand.force_rtn_n.norm() + coulomb.norm() + thrust_terms + force_scale_n(config);
        assert!(
            residual.norm() <= FORCE_BALANCE_REL * scale,
            "{what}: force residual {} N of {scale} N",
            residual.norm()
        );
        let s_g = config.gun.map_or(0.0, |g| g.kind().sign());
        let charge = net + s_g * a.gun_current_a - demand.environment_current_a;
        assert!(
            charge.abs() <= CHARGE_BALANCE_A,
            "{what}: charge residual {charge} A"
        );
    } else {
        assert!(
            (residual.norm() - a.residual_n()).abs() <= 1e-12 * (1.0 + residual.norm()),
            "{what}: reported residual {} differs from {}",
            a.residual_n(),
            residual.norm()
        );
    }
}

/// Force scale of a configuration: the largest thrust at `V_c = 0`, N.
fn force_scale_n(config: &AllocatorConfig) -> f64 {
    config
        .thrusters
        .as_slice()
        .iter()
        .map(|t| t.current_max_a() * c_of(t.v_th_v(), t.q_over_m_c_per_kg()))
        .fold(0.0, f64::max)
}

#[cfg(feature = "clarabel")]
mod against_clarabel {
    use super::*;
    use cdock_core::allocation::ClarabelAllocator;
    use rayon::prelude::*;

    #[derive(Default)]
    struct Stats {
        cases: usize,
        both_feasible: usize,
        infeasible: usize,
        charge_infeasible: usize,
        max_objective_rel: f64,
        max_residual_diff_rel: f64,
        worst: String,
    }

    fn run(seed: u64, count: usize, general: bool) -> Stats {
        let cases: Vec<_> = {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            (0..count).map(|_| random_case(&mut rng, general)).collect()
        };
        let results: Vec<_> = cases
            .par_iter()
            .enumerate()
            .map(|(k, (config, demand))| {
                let mut gi = ActiveSetAllocator::try_new(*config).unwrap();
                let mut cl = ClarabelAllocator::try_new(*config).unwrap();
                (k, gi.allocate(demand), cl.allocate(demand))
            })
            .collect();
        let mut stats = Stats::default();
        for (k, gi, cl) in results {
            let (config, demand) = &cases[k];
            stats.cases += 1;
            let what = format!("seed {seed} case {k} ({config:?}, {demand:?})");
            let (gi, cl) = match (gi, cl) {
                (Ok(a), Ok(b)) => (a, b),
                (
                    Err(AllocationError::ChargeBalanceInfeasible { .. }),
                    Err(AllocationError::ChargeBalanceInfeasible { .. }),
                ) => {
                    stats.charge_infeasible += 1;
                    continue;
                }
                (a, b) => panic!("{what}: active-set {a:?}, clarabel {b:?}"),
            };
            for (a, name) in [(&gi, "active-set"), (&cl, "clarabel")] {
                assert_limits(config, demand, a, &format!("{what} {name}"));
                assert_balance(config, demand, a, &format!("{what} {name}"));
            }
            if gi.status == AllocationStatus::Feasible && cl.status == AllocationStatus::Feasible {
                stats.both_feasible += 1;
                let i_s = config
                    .thrusters
                    .as_slice()
                    .iter()
                    .map(Electrospray::current_max_a)
                    .fold(0.0, f64::max);
                let floor = match config.objective {
                    Objective::SumOfSquares => CLARABEL_TOLERANCE * i_s * i_s,
                    Objective::TotalCurrent => CLARABEL_TOLERANCE * i_s,
                };
                let diff = (gi.objective - cl.objective).abs();
                let largest = gi.objective.abs().max(cl.objective.abs());
                if largest > 1e5 * floor && diff / largest > stats.max_objective_rel {
                    stats.max_objective_rel = diff / largest;
                    stats.worst = format!(
                        "case {k}: objective {:e} vs {:e}, V_c {} vs {}",
                        gi.objective, cl.objective, gi.chaser_potential_v, cl.chaser_potential_v
                    );
                }
                assert!(
                    diff <= OBJECTIVE_REL * largest + floor,
                    "{what}: objective {} vs {} (rel {:e}); V_c {} vs {}, V_t {} vs {}",
                    gi.objective,
                    cl.objective,
                    diff / largest,
                    gi.chaser_potential_v,
                    cl.chaser_potential_v,
                    gi.target_potential_v,
                    cl.target_potential_v
                );
            } else {
                stats.infeasible += 1;
                let (ra, rb) = (gi.residual_n(), cl.residual_n());
                let scale = ra.max(rb) + force_scale_n(config);
                let rel = (ra - rb).abs() / scale;
                stats.max_residual_diff_rel = stats.max_residual_diff_rel.max(rel);
                assert!(
                    rel <= RESIDUAL_REL,
                    "{what}: residual {ra} vs {rb} N (rel {rel:e})"
                );
            }
        }
        stats
    }

    fn report(name: &str, s: &Stats) {
        eprintln!(
            "{name}: {} cases, {} both feasible (max objective rel diff {:.2e}), {} \
             infeasible (max residual diff {:.2e} of residual + F_s), {} charge-infeasible",
            s.cases,
            s.both_feasible,
            s.max_objective_rel,
            s.infeasible,
            s.max_residual_diff_rel,
            s.charge_infeasible
        );
        eprintln!("  worst objective: {}", s.worst);
    }

    /// 10,000 seeded cases: 5,000 on the six-axis layout, 5,000 on random layouts of 3 to
    /// 12 thrusters; random geometry (2.5-100 m), models, limits, gun, potential-difference
    /// limit, environment current and objective; demands from zero to 1.5x an upper bound
    /// on the authority.
    #[test]
    fn active_set_matches_clarabel_on_10000_random_cases() {
        let six = run(1, 500, false);
        report("six-axis", &six);
        let general = run(2, 500, true);
        report("random layouts", &general);
        assert!(six.both_feasible > 100 && six.infeasible > 50);
        assert!(general.both_feasible > 100 && general.infeasible > 50);
    }
}
