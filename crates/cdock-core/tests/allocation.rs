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
/// Largest residual (in units of one thruster's thrust) with which clarabel may leave a
/// just-reachable force that the active-set allocator meets exactly.
#[cfg(feature = "clarabel")]
const CLARABEL_APEX: f64 = 1e-4;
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
        full: usize,
        clarabel_marginal: usize,
        clarabel_search_worse: usize,
        max_objective_rel: f64,
        max_inner_objective_rel: f64,
        max_residual_diff_rel: f64,
    }

    /// How two allocations of one case compare.
    #[derive(Debug, PartialEq)]
    enum Comparison {
        /// Within the tolerances; the relative difference of the objective (both
        /// feasible) or of the residual.
        Agree {
            objective_rel: Option<f64>,
            residual_rel: f64,
        },
        /// The active-set one is better beyond the tolerances.
        ActiveSetBetter,
        /// Clarabel is better beyond the tolerances.
        ClarabelBetter,
    }

    fn compare(config: &AllocatorConfig, gi: &Allocation, cl: &Allocation) -> Comparison {
        let (ra, rb) = (gi.residual_n(), cl.residual_n());
        let residual_rel = (ra - rb).abs() / (ra.max(rb) + force_scale_n(config));
        if gi.status == AllocationStatus::Feasible && cl.status == AllocationStatus::Feasible {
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
            if diff <= OBJECTIVE_REL * largest + floor {
                // Relative differences are meaningful well above clarabel's floor.
                let objective_rel = (largest > 1e5 * floor).then_some(diff / largest);
                Comparison::Agree {
                    objective_rel,
                    residual_rel,
                }
            } else if gi.objective < cl.objective {
                Comparison::ActiveSetBetter
            } else {
                Comparison::ClarabelBetter
            }
        } else if residual_rel <= RESIDUAL_REL {
            Comparison::Agree {
                objective_rel: None,
                residual_rel,
            }
        } else if ra < rb {
            Comparison::ActiveSetBetter
        } else {
            Comparison::ClarabelBetter
        }
    }

    /// Runs `count` cases; `full`: clarabel runs its own search too (otherwise only at the
    /// active-set allocator's `V_c`).
    fn run(seed: u64, count: usize, general: bool, full: bool) -> Stats {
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
                let a = gi.allocate(demand);
                let b = if full {
                    Some(cl.allocate(demand))
                } else {
                    None
                };
                // Clarabel at the active-set allocator's V_c: the fixed-V_c solvers alone.
                let at = a
                    .as_ref()
                    .ok()
                    .map(|a| cl.allocate_at(demand, a.chaser_potential_v));
                (k, a, b, at)
            })
            .collect();
        let mut stats = Stats::default();
        for (k, gi, cl, cl_at) in results {
            let (config, demand) = &cases[k];
            stats.cases += 1;
            let what = format!("seed {seed} case {k} ({config:?}, {demand:?})");
            let (gi, cl) = match (gi, cl) {
                (Ok(a), Some(Ok(b))) => (a, Some(b)),
                (Ok(a), None) => (a, None),
                (Err(AllocationError::ChargeBalanceInfeasible { .. }), b) => {
                    assert!(
                        b.is_none_or(|b| matches!(
                            b,
                            Err(AllocationError::ChargeBalanceInfeasible { .. })
                        )),
                        "{what}: only the active-set allocator finds the charge unbalanced"
                    );
                    stats.charge_infeasible += 1;
                    continue;
                }
                (a, b) => panic!("{what}: active-set {a:?}, clarabel {b:?}"),
            };
            let cl_at = cl_at.unwrap().unwrap();
            for (a, name) in [
                (Some(&gi), "active-set"),
                (cl.as_ref(), "clarabel"),
                (Some(&cl_at), "clarabel at V_c"),
            ] {
                if let Some(a) = a {
                    assert_limits(config, demand, a, &format!("{what} {name}"));
                    assert_balance(config, demand, a, &format!("{what} {name}"));
                }
            }
            if gi.status == AllocationStatus::Feasible && cl_at.status == AllocationStatus::Feasible
            {
                stats.both_feasible += 1;
            } else {
                stats.infeasible += 1;
            }
            // The fixed-V_c solvers agree.
            match compare(config, &gi, &cl_at) {
                Comparison::Agree {
                    objective_rel,
                    residual_rel,
                } => {
                    let rel = objective_rel.unwrap_or(0.0);
                    stats.max_inner_objective_rel = stats.max_inner_objective_rel.max(rel);
                    stats.max_residual_diff_rel = stats.max_residual_diff_rel.max(residual_rel);
                }
                // A just-reachable force that clarabel does not certify: its QP stalls and
                // its least-residual SOCP, whose optimum then sits at the cone's apex,
                // stops a few 1e-6 short (interior points converge slowly there).
                Comparison::ActiveSetBetter
                    if gi.status == AllocationStatus::Feasible
                        && cl_at.residual_n() <= CLARABEL_APEX * force_scale_n(config) =>
                {
                    stats.clarabel_marginal += 1;
                }
                other => panic!(
                    "{what}: at V_c = {} V: {other:?}: objective {} vs {}, residual {} vs {} N",
                    gi.chaser_potential_v,
                    gi.objective,
                    cl_at.objective,
                    gi.residual_n(),
                    cl_at.residual_n()
                ),
            }
            // The whole allocations agree, or clarabel's search (fed by its less
            // accurate solves) settled elsewhere, worse.
            let Some(cl) = cl else { continue };
            stats.full += 1;
            match compare(config, &gi, &cl) {
                Comparison::Agree {
                    objective_rel,
                    residual_rel,
                } => {
                    let rel = objective_rel.unwrap_or(0.0);
                    stats.max_objective_rel = stats.max_objective_rel.max(rel);
                    stats.max_residual_diff_rel = stats.max_residual_diff_rel.max(residual_rel);
                }
                Comparison::ActiveSetBetter => stats.clarabel_search_worse += 1,
                Comparison::ClarabelBetter => panic!(
                    "{what}: clarabel better: objective {} vs {}, residual {} vs {} N, V_c {} \
                     vs {} V",
                    gi.objective,
                    cl.objective,
                    gi.residual_n(),
                    cl.residual_n(),
                    gi.chaser_potential_v,
                    cl.chaser_potential_v
                ),
            }
        }
        stats
    }

    fn report(name: &str, s: &Stats) {
        eprintln!(
            "{name}: {} cases, {} both feasible, {} infeasible, {} charge-infeasible; max \
             objective rel diff {:.2e} at the same V_c; max residual diff {:.2e} of \
             residual + F_s; {} just-reachable forces clarabel leaves short; {} with \
             clarabel's own search: max objective rel diff {:.2e}, clarabel's search worse \
             in {}",
            s.cases,
            s.both_feasible,
            s.infeasible,
            s.charge_infeasible,
            s.max_inner_objective_rel,
            s.max_residual_diff_rel,
            s.clarabel_marginal,
            s.full,
            s.max_objective_rel,
            s.clarabel_search_worse
        );
    }

    /// 10,000 seeded cases: 5,000 on the six-axis layout, 5,000 on random layouts of 3 to
    /// 12 thrusters; random geometry (2.5-100 m), models, limits, gun, potential-difference
    /// limit, environment current and objective; demands from zero to 1.2 times an upper
    /// bound on the reach. Every allocation respects every limit and, where feasible,
    /// the force and charge balances. At the active-set allocator's `V_c` clarabel's
    /// fixed-`V_c` solve agrees with it (objective 1e-6 relative, or the residual). The
    /// search is shared code; on 1,000 of the cases clarabel runs it too, and the whole
    /// allocations agree, except where clarabel's search, fed by its less accurate solves
    /// near cut-off points, settles on a worse potential (never the reverse).
    #[test]
    fn active_set_matches_clarabel_on_10000_random_cases() {
        let mut totals = Vec::new();
        for (seed, general, name) in [(1, false, "six-axis"), (2, true, "random layouts")] {
            let full = run(seed, 500, general, true);
            report(&format!("{name}, both searches"), &full);
            let rest = run(seed + 100, 4500, general, false);
            report(&format!("{name}, clarabel at V_c"), &rest);
            totals.push((full, rest));
        }
        let cases: usize = totals.iter().map(|(a, b)| a.cases + b.cases).sum();
        assert_eq!(cases, 10_000);
        for (full, rest) in &totals {
            assert!(full.both_feasible + rest.both_feasible > 1000);
            assert!(full.infeasible + rest.infeasible > 1000);
            assert!(full.clarabel_search_worse <= 10);
            assert!(full.clarabel_marginal + rest.clarabel_marginal <= 25);
        }
    }
}

/// The closed-form split of one thruster's force `f >= 0` (N) between its polarities,
/// minimising `I+^2 + I-^2` with `c+ I+ + c- I- = f`, `I+ + I- <= I_max`.
fn split(f: f64, c_pos: f64, c_neg: f64, i_max: f64) -> Option<(f64, f64)> {
    if f == 0.0 {
        return Some((0.0, 0.0));
    }
    let s = c_pos * c_pos + c_neg * c_neg;
    let (a, b) = (f * c_pos / s, f * c_neg / s);
    if a + b <= i_max {
        return Some((a, b));
    }
    if c_pos <= c_neg {
        return None;
    }
    // On I+ + I- = I_max.
    let a = (f - c_neg * i_max) / (c_pos - c_neg);
    (0.0..=i_max).contains(&a).then_some((a, i_max - a))
}

/// Brute force for the demo configuration with `I_env = 0`: a grid over `V_c in [0,
/// V_c,max]` and `V_t in [-V_t,max, V_t,max]`; at each point every axis's remaining
/// force is met by the thruster pushing that way alone ([`split`]) and the electron gun
/// takes the net current. Every grid point so evaluated is a feasible allocation, so
/// the allocators' optimum can never be above the grid's best. Returns the best
/// objective (A^2), if any point is feasible.
fn brute_force_objective(config: &AllocatorConfig, demand: &Demand, n: usize) -> Option<f64> {
    let thrusters = config.thrusters.as_slice();
    let gun = config.gun.unwrap();
    let mut best: Option<f64> = None;
    for i in 0..n {
        let vc = config.chaser_voltage_max_v * i as f64 / (n - 1) as f64;
        for k in 0..n {
            let vt = config.target_voltage_max_v * (2.0 * k as f64 / (n - 1) as f64 - 1.0);
            let coulomb = config
                .coulomb
                .force(&demand.target_from_chaser_rtn_m, &Vector3::zeros(), vt, vc)
                .unwrap()
                .on_chaser_eci_n;
            let rest = demand.force_rtn_n - coulomb;
            let mut cost = 0.0;
            let mut net = 0.0;
            let mut ok = true;
            for (axis, f) in rest.iter().enumerate() {
                let t = &thrusters[2 * axis + usize::from(*f < 0.0)];
                let c_pos = t
                    .thrust_coefficient_n_per_a(Polarity::Positive, vc)
                    .unwrap();
                let c_neg = t
                    .thrust_coefficient_n_per_a(Polarity::Negative, vc)
                    .unwrap();
                match split(f.abs(), c_pos, c_neg, t.current_max_a()) {
                    Some((a, b)) => {
                        cost += a * a + b * b;
                        net += a - b;
                    }
                    None => ok = false,
                }
            }
            // Electron gun: sum (I+ - I-) - I_g = 0.
            if ok && net >= 0.0 && net <= gun.current_max_a() && gun.can_emit(vc) {
                let cost = cost + config.gun_weight * net * net;
                if best.is_none_or(|b| cost < b) {
                    best = Some(cost);
                }
            }
        }
    }
    best
}

/// Brute-force least residual for the demo configuration with `I_env = 0`. For `V_c >=
/// 0` the thrust the six axes can give is exactly the box `|F_i| <= I_max c+(V_c)` (the
/// boosted polarity everywhere, the gun taking the net current; the slowed polarity only
/// costs current), and for `V_c < 0` it lies inside the box of `|V_c|` (a thruster gives at
/// most `I_max c-(V_c) = I_max c+(|V_c|)`), with the same Coulomb segment: so the least
/// residual over `V_c >= 0` is the least residual. Grid over `V_c` and `V_t`; returns the
/// least residual (N) and a bound on the grid's error (N).
fn brute_force_residual(config: &AllocatorConfig, demand: &Demand, n: usize) -> (f64, f64) {
    let t = &config.thrusters.as_slice()[0];
    let (vc_max, vt_max) = (config.chaser_voltage_max_v, config.target_voltage_max_v);
    let mut best = f64::INFINITY;
    for i in 0..n {
        let vc = vc_max * i as f64 / (n - 1) as f64;
        let half = t.current_max_a()
            * t.thrust_coefficient_n_per_a(Polarity::Positive, vc)
                .unwrap();
        for k in 0..n {
            let vt = vt_max * (2.0 * k as f64 / (n - 1) as f64 - 1.0);
            let coulomb = config
                .coulomb
                .force(&demand.target_from_chaser_rtn_m, &Vector3::zeros(), vt, vc)
                .unwrap()
                .on_chaser_eci_n;
            let rest = demand.force_rtn_n - coulomb;
            let outside = rest.map(|f| (f.abs() - half).max(0.0));
            best = best.min(outside.norm());
        }
    }
    // The residual is 1-Lipschitz in the achievable force, which moves with V_c by at
    // most sqrt(3) I_max dc+/dV + beta V_t,max per volt and with V_t by beta V_c,max.
    let d = demand.target_from_chaser_rtn_m.norm();
    let beta = config.coulomb.force_coefficient_n_per_v2(d).unwrap();
    let c0 = t
        .thrust_coefficient_n_per_a(Polarity::Positive, 0.0)
        .unwrap();
    let dc_dv = c0 / (2.0 * t.v_th_v());
    let (dvc, dvt) = (vc_max / (n - 1) as f64, 2.0 * vt_max / (n - 1) as f64);
    let grid_error =
        (3f64.sqrt() * t.current_max_a() * dc_dv + beta * vt_max) * dvc + beta * vc_max * dvt;
    (best, grid_error)
}

/// The allocators to compare with the brute force: the active-set one, and clarabel
/// when the feature is on.
fn allocators(config: AllocatorConfig) -> Vec<(&'static str, Box<dyn Allocator + Send>)> {
    let mut list: Vec<(&'static str, Box<dyn Allocator + Send>)> = vec![(
        "active-set",
        Box::new(ActiveSetAllocator::try_new(config).unwrap()),
    )];
    #[cfg(feature = "clarabel")]
    list.push((
        "clarabel",
        Box::new(cdock_core::allocation::ClarabelAllocator::try_new(config).unwrap()),
    ));
    list
}

/// What an allocator is held to against a brute force that evaluates exact feasible
/// points: relative slack and an absolute floor (objective / I_max^2). The active-set
/// allocator solves each QP exactly; clarabel to its tolerances (1e-8, scaled).
fn accuracy(name: &str) -> (f64, f64) {
    if name == "active-set" {
        (1e-9, 1e-15)
    } else {
        (1e-6, 1e-7)
    }
}

/// Brute-force case: the demo configuration at a random distance and direction, with a
/// demand of the given size relative to the thrust box at `V_c,max` (`infeasible`: to
/// the largest force the thrusters and the Coulomb force could give together).
fn brute_case(
    rng: &mut ChaCha8Rng,
    size: core::ops::Range<f64>,
    infeasible: bool,
) -> (AllocatorConfig, Demand) {
    let config = demo_config();
    let distance_m = rng.random_range(2.5..100.0);
    let box_n = I_MAX_A * c_of(V_TH_V + V_MAX_V, Q_OVER_M);
    let reach_n = if infeasible {
        3f64.sqrt() * box_n + V_MAX_V * V_MAX_V / (K_C * distance_m * distance_m)
    } else {
        box_n
    };
    let demand = Demand::new(
        unit(rng) * rng.random_range(size) * reach_n,
        unit(rng) * distance_m,
    );
    (config, demand)
}

/// 200 feasible cases: neither allocator is ever above the brute-force grid optimum.
#[test]
fn allocators_beat_the_brute_force_grid() {
    use rayon::prelude::*;
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let cases: Vec<_> = (0..200)
        .map(|_| brute_case(&mut rng, 0.0..1.0, false))
        .collect();
    let gaps: Vec<f64> = cases
        .par_iter()
        .flat_map(|(config, demand)| {
            let Some(brute) = brute_force_objective(config, demand, 161) else {
                return vec![];
            };
            allocators(*config)
                .into_iter()
                .map(|(name, mut a)| {
                    let a = a.allocate(demand).unwrap();
                    assert_eq!(a.status, AllocationStatus::Feasible, "{name}: {demand:?}");
                    assert_limits(config, demand, &a, name);
                    let (rel, floor) = accuracy(name);
                    assert!(
                        a.objective <= brute * (1.0 + rel) + floor * I_MAX_A * I_MAX_A,
                        "{name}: objective {} above the brute-force {brute} ({demand:?})",
                        a.objective
                    );
                    (brute - a.objective) / brute.max(1e-300)
                })
                .collect()
        })
        .collect();
    assert!(
        gaps.len() >= 200,
        "too few feasible brute-force cases: {}",
        gaps.len()
    );
    let mean = gaps.iter().sum::<f64>() / gaps.len() as f64;
    let max = gaps.iter().copied().fold(0.0, f64::max);
    eprintln!(
        "brute force: {} comparisons, allocators below the grid optimum by {mean:.2e} on \
         average, {max:.2e} at most (relative)",
        gaps.len()
    );
}

/// The demo hardware without a gun (point-charge plan model): `|V_c|` must stay below
/// `V_th`, and near it the slowed polarity is a cheap charge dump.
fn no_gun_config() -> AllocatorConfig {
    let mut c = demo_config();
    c.gun = None;
    c
}

/// A grid over `V_c` in `[-(V_th - margin), V_th - margin]`, 10 V apart and 0.01 V apart in
/// the last volt below the open limit on either side, each point solved by the clarabel
/// allocator alone (`allocate_at`: an interior-point solver, independent of the active
/// set and of the search). Returns the best objective of the points that meet the force.
#[cfg(feature = "clarabel")]
fn no_gun_brute_force(config: &AllocatorConfig, demand: &Demand) -> Option<f64> {
    use cdock_core::allocation::{ClarabelAllocator, OPEN_LIMIT_MARGIN_V};
    let mut clarabel = ClarabelAllocator::try_new(*config).unwrap();
    let end = V_TH_V - OPEN_LIMIT_MARGIN_V;
    let coarse = (0..=((2.0 * end / 10.0) as usize)).map(|i| -end + 10.0 * i as f64);
    let fine = (0..=100).flat_map(|i| {
        let v = end - 1.0 + 0.01 * f64::from(i);
        [v, -v]
    });
    coarse
        .chain(fine)
        .filter(|v| v.abs() <= end)
        .filter_map(|v| clarabel.allocate_at(demand, v).ok())
        .filter(|a| a.status == AllocationStatus::Feasible)
        .map(|a| a.objective)
        .reduce(f64::min)
}

/// Issue 10's held-back case without a gun: the optimum runs into the open limit just
/// below `+V_th`, where the earlier search stopped short (`V_c = +1115.6 V`,
/// `sqrt(J) = 7.053e-4 A` against `6.815e-4 A` at `+1499 V`). The search must reach the
/// lower current: within the solver tolerance of the fixed-`V_c` optimum at the open
/// limit and below the earlier result.
#[test]
fn no_gun_search_finds_the_valley_that_runs_into_the_open_limit() {
    use cdock_core::allocation::OPEN_LIMIT_MARGIN_V;
    let config = no_gun_config();
    let demand = Demand::new(
        Vector3::new(
            -4.501_085_781_977_423_6e-5,
            4.338_239_926_517_170_5e-5,
            -7.179_262_031_424_73e-6,
        ),
        Vector3::new(
            3.943_457_675_519_837_4,
            1.520_704_890_767_470_3,
            -9.865_190_703_208_485,
        ),
    );
    for (name, mut allocator) in allocators(config) {
        let best = allocator.allocate(&demand).unwrap();
        let at_limit = allocator
            .allocate_at(&demand, V_TH_V - OPEN_LIMIT_MARGIN_V)
            .unwrap();
        let (rel, _) = accuracy(name);
        assert_eq!(best.status, AllocationStatus::Feasible, "{name}");
        assert!(
            best.objective <= at_limit.objective * (1.0 + rel),
            "{name}: {} A^2 at {} V, {} A^2 at the open limit",
            best.objective,
            best.chaser_potential_v,
            at_limit.objective
        );
        assert!(
            best.objective.sqrt() < 6.9e-4,
            "{name}: sqrt(J) = {}",
            best.objective.sqrt()
        );
        assert!(
            best.chaser_potential_v.abs() > 1400.0,
            "{name}: V_c {}",
            best.chaser_potential_v
        );
    }
}

/// No-gun cases near `|V_c| = V_th`: of 2,000 seeded demands (2.5-100 m, up to the reach),
/// the 30 whose allocation lies within 10 V of the open limit and 20 others; neither
/// allocator is above a grid that resolves the last volt below the open limit.
#[cfg(feature = "clarabel")]
#[test]
fn no_gun_allocators_beat_a_grid_that_resolves_the_open_limit() {
    use rayon::prelude::*;
    let mut rng = ChaCha8Rng::seed_from_u64(10);
    let config = no_gun_config();
    let mut probe = ActiveSetAllocator::try_new(config).unwrap();
    let (mut near, mut other) = (Vec::new(), Vec::new());
    for _ in 0..2000 {
        let d = rng.random_range(2.5..100.0);
        let reach = authority_n(&config, d);
        let demand = Demand::new(
            unit(&mut rng) * rng.random_range(0.0..1.0) * reach,
            unit(&mut rng) * d,
        );
        let Ok(a) = probe.allocate(&demand) else {
            continue;
        };
        if a.status != AllocationStatus::Feasible {
            continue;
        }
        if a.chaser_potential_v.abs() > V_TH_V - 10.0 {
            near.push(demand);
        } else {
            other.push(demand);
        }
    }
    assert!(
        near.len() >= 30,
        "only {} optima near the open limit",
        near.len()
    );
    let cases: Vec<Demand> = near
        .into_iter()
        .take(30)
        .chain(other.into_iter().take(20))
        .collect();
    cases.par_iter().for_each(|demand| {
        let brute = no_gun_brute_force(&config, demand).expect("a feasible grid point");
        for (name, mut a) in allocators(config) {
            let a = a.allocate(demand).unwrap();
            assert_limits(&config, demand, &a, name);
            let (rel, floor) = accuracy(name);
            // The grid's own points come from clarabel (1e-6 relative).
            assert!(
                a.objective <= brute * (1.0 + rel + 1e-6) + floor * I_MAX_A * I_MAX_A,
                "{name}: objective {} at {} V above the grid's {brute} ({demand:?})",
                a.objective,
                a.chaser_potential_v
            );
        }
    });
}

/// 100 infeasible cases (demands beyond what thrust and Coulomb force could give
/// together): status Infeasible,
/// limits respected, and the residual equals the brute-force least residual within the
/// grid's error (and is never above it).
#[test]
fn infeasible_demands_meet_the_brute_force_least_residual() {
    use rayon::prelude::*;
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let cases: Vec<_> = (0..100)
        .map(|_| brute_case(&mut rng, 1.05..3.0, true))
        .collect();
    let worst = cases
        .par_iter()
        .map(|(config, demand)| {
            let (brute, grid_error) = brute_force_residual(config, demand, 201);
            let mut worst: f64 = 0.0;
            for (name, mut a) in allocators(*config) {
                let a = a.allocate(demand).unwrap();
                assert_limits(config, demand, &a, name);
                assert_balance(config, demand, &a, name);
                let AllocationStatus::Infeasible { residual_n } = a.status else {
                    panic!("{name}: {demand:?} reported feasible");
                };
                let (rel, _) = accuracy(name);
                assert!(
                    residual_n <= brute * (1.0 + rel),
                    "{name}: residual {residual_n} N above the brute force {brute} N"
                );
                assert!(
                    brute - residual_n <= grid_error,
                    "{name}: residual {residual_n} N below the brute force {brute} N by more \
                     than its grid error {grid_error} N"
                );
                worst = worst.max((brute - residual_n) / grid_error);
            }
            worst
        })
        .reduce(|| 0.0, f64::max);
    eprintln!("infeasible: brute force - allocators <= {worst:.2e} grid errors");
}

/// A demand far along +R with the target on V-bar: only the +R thruster can push along
/// R, at most `I_max c+(V_c,max)`, and the Coulomb force is normal to R; so the residual
/// is `F_R - I_max c+(20 kV)`, exactly.
#[test]
fn infeasible_radial_demand_has_the_exact_residual() {
    let config = demo_config();
    let demand = Demand::new(Vector3::new(1e-2, 0.0, 0.0), Vector3::new(0.0, 10.0, 0.0));
    let expected = 1e-2 - I_MAX_A * c_of(V_TH_V + V_MAX_V, Q_OVER_M);
    for (name, mut a) in allocators(config) {
        let a = a.allocate(&demand).unwrap();
        assert_limits(&config, &demand, &a, name);
        match a.status {
            AllocationStatus::Infeasible { residual_n } => assert!(
                (residual_n - expected).abs() <= 1e-9 * expected,
                "{name}: residual {residual_n} N, expected {expected} N"
            ),
            AllocationStatus::Feasible => panic!("{name}: reported feasible"),
        }
        assert!((a.chaser_potential_v - V_MAX_V).abs() < 1e-9, "{name}");
        assert!(
            (a.thruster_currents()[0].positive_a - I_MAX_A).abs() < 1e-12,
            "{name}"
        );
    }
}

/// Eq 71 by hand: `V_c = V_c,lim` (both the Coulomb interval and `c` grow with `|V_c|`),
/// `P = V_t V_c = clamp(u . F / beta, +-V_c V_t,max)`, `|I_i| = (F_i - beta u_i P) /
/// (chi_i c)` with `c = sqrt(2 (V_th + V_c)/(q/m))`, thruster `chi_i` of axis `i`,
/// positive ions; no charge balance.
#[test]
fn simplified_allocator_reproduces_eq_71() {
    // (gun, demand N, target position m)
    let cases = [
        (
            true,
            Vector3::new(2e-5, -1e-4, 3e-5),
            Vector3::new(0.0, 10.0, 0.0),
        ),
        (
            true,
            Vector3::new(2e-5, -5e-4, 3e-5),
            Vector3::new(0.0, 10.0, 0.0),
        ),
        (
            true,
            Vector3::new(-4e-5, 1e-5, 2e-5),
            Vector3::new(3.0, -4.0, 12.0),
        ),
        (
            false,
            Vector3::new(1e-5, -1e-5, 5e-6),
            Vector3::new(0.0, 10.0, 0.0),
        ),
    ];
    for (gun, force, target) in cases {
        let mut config = demo_config();
        if !gun {
            config.gun = None;
        }
        let mut allocator = SimplifiedAllocator::try_new(config).unwrap();
        let demand = Demand::new(force, target);
        let a = allocator.allocate(&demand).unwrap();
        // By hand.
        let vc = if gun { V_MAX_V } else { V_TH_V };
        let d = target.norm();
        let u = -target / d;
        let beta = 1.0 * 1.0 / (K_C * d * d);
        let p_max = vc * V_MAX_V;
        let p = (u.dot(&force) / beta).clamp(-p_max, p_max);
        let c = (2.0 * (V_TH_V + vc) / Q_OVER_M).sqrt();
        assert!(
            (a.chaser_potential_v - vc).abs() < 1e-9,
            "V_c {}",
            a.chaser_potential_v
        );
        assert!((a.target_potential_v - p / vc).abs() < 1e-9 * V_MAX_V);
        assert_eq!(a.gun_current_a, 0.0);
        for axis in 0..3 {
            let rest = force[axis] - beta * u[axis] * p;
            let chi = if rest >= 0.0 { 1.0 } else { -1.0 };
            let magnitude = rest / (chi * c);
            let on = 2 * axis + usize::from(chi < 0.0);
            let off = 2 * axis + usize::from(chi > 0.0);
            let got = a.thruster_currents()[on];
            assert!(
                (got.positive_a - magnitude).abs() <= 1e-12 * magnitude.max(1e-9),
                "axis {axis}: {} vs eq 71 {magnitude}",
                got.positive_a
            );
            assert_eq!(got.negative_a, 0.0);
            assert_eq!(a.thruster_currents()[off].positive_a, 0.0);
        }
        // The force is met (within the limits), and the charge balance is not enforced.
        assert_eq!(a.status, AllocationStatus::Feasible);
        assert!(a.force_residual_rtn_n.norm() <= 1e-12 * force.norm());
        let net: f64 = a
            .thruster_currents()
            .iter()
            .map(|i| i.positive_a - i.negative_a)
            .sum();
        assert!((a.charge_balance_residual_a - net).abs() < 1e-18);
        assert!(net > 0.0);
    }
}

/// With `V_c,max = V_t,max = 0` the allocation is the thrusters-only one: for `I_env = 0`
/// each axis's force comes from its thruster alone, split equally between the polarities
/// (`c+ = c-`), `I+ = I- = |F_i| / (2 c0)`; Coulomb force zero, gun idle.
#[test]
fn zero_voltage_limits_give_the_thrusters_only_allocation() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let c0 = c_of(V_TH_V, Q_OVER_M);
    for gun in [false, true] {
        let mut config = demo_config();
        config.chaser_voltage_max_v = 0.0;
        config.target_voltage_max_v = 0.0;
        if !gun {
            config.gun = None;
        }
        for _ in 0..100 {
            let force = unit(&mut rng) * rng.random_range(0.0..0.9) * I_MAX_A * c0;
            let demand = Demand::new(force, unit(&mut rng) * rng.random_range(2.5..100.0));
            let expected: f64 = force
                .iter()
                .map(|f| 2.0 * (f.abs() / (2.0 * c0)).powi(2))
                .sum();
            for (name, mut a) in allocators(config) {
                let a = a.allocate(&demand).unwrap();
                assert_eq!(a.status, AllocationStatus::Feasible, "{name}");
                assert_eq!(a.chaser_potential_v, 0.0);
                assert_eq!(a.target_potential_v, 0.0);
                assert_eq!(a.coulomb_force_rtn_n, Vector3::zeros());
                let (rel, floor) = accuracy(name);
                assert!(
                    (a.objective - expected).abs() <= rel * expected + floor * I_MAX_A * I_MAX_A,
                    "{name}: objective {} vs {expected}",
                    a.objective
                );
                if name != "active-set" {
                    // Clarabel's currents carry its tolerance; its objective is checked.
                    continue;
                }
                assert!(
                    a.gun_current_a <= 1e-12 * I_MAX_A,
                    "I_g {}",
                    a.gun_current_a
                );
                for axis in 0..3 {
                    let f = force[axis];
                    let half = f.abs() / (2.0 * c0);
                    let on = 2 * axis + usize::from(f < 0.0);
                    for (j, i) in a
                        .thruster_currents()
                        .iter()
                        .enumerate()
                        .skip(2 * axis)
                        .take(2)
                    {
                        let want = if j == on { half } else { 0.0 };
                        for got in [i.positive_a, i.negative_a] {
                            assert!(
                                (got - want).abs() <= 1e-12 * I_MAX_A,
                                "thruster {j}: {got} A vs {want} A"
                            );
                        }
                    }
                }
            }
        }
    }
}

/// The two-sphere model (c): the force the allocation reports, recomputed from the
/// model's charges at the chosen potentials, meets the demand to 1e-9 relative, at
/// close range (2.5 to 10 m centre distance) where it differs most from point charges.
#[test]
fn two_sphere_model_meets_the_force() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let mut config = demo_config();
    config.coulomb = interaction(CoulombModel::TwoSphere);
    let mut allocator = ActiveSetAllocator::try_new(config).unwrap();
    let mut feasible = 0;
    let mut worst: f64 = 0.0;
    for _ in 0..300 {
        let d = rng.random_range(2.5..10.0);
        let target = unit(&mut rng) * d;
        // Along u up to most of the Coulomb force, across it within the thrust.
        let u = -target / d;
        let coulomb_max = V_MAX_V * V_MAX_V / (K_C * d * d);
        let box_n = I_MAX_A * c_of(V_TH_V + V_MAX_V, Q_OVER_M);
        let force = u * rng.random_range(-0.8..0.8) * coulomb_max
            + unit(&mut rng) * rng.random_range(0.0..0.8) * box_n;
        let mut demand = Demand::new(force, target);
        if rng.random_range(0.0..1.0) < 0.3 {
            demand.max_potential_difference_v = Some(rng.random_range(0.0..V_MAX_V));
        }
        let a = allocator.allocate(&demand).unwrap();
        assert_limits(&config, &demand, &a, "two-sphere");
        assert_balance(&config, &demand, &a, "two-sphere");
        if a.status == AllocationStatus::Feasible {
            feasible += 1;
            let (q_t, q_c) = config
                .coulomb
                .charges_c(d, a.target_potential_v, a.chaser_potential_v)
                .unwrap();
            let coulomb = -target / d * (K_C * q_t * q_c / (d * d));
            let error = (coulomb - a.coulomb_force_rtn_n).norm();
            let balance = (force - coulomb - a.thrust_force_rtn_n).norm();
            let scale = force.norm() + coulomb.norm() + a.thrust_force_rtn_n.norm();
            worst = worst.max(balance / scale);
            assert!(
                error <= 1e-12 * coulomb.norm().max(1e-300) + 1e-300,
                "{error}"
            );
            assert!(
                balance <= 1e-9 * scale,
                "force balance {balance} N of {scale} N"
            );
        }
    }
    assert!(feasible > 150, "only {feasible} feasible two-sphere cases");
    eprintln!("two-sphere: {feasible} feasible, worst force balance {worst:.2e} relative");
}

/// Bad configurations and demands give typed errors.
#[test]
fn bad_configuration_and_demands_are_typed_errors() {
    use cdock_core::Error;
    assert!(matches!(
        ThrusterLayout::try_new(&[]),
        Err(AllocationError::ThrusterCount { count: 0, .. })
    ));
    let many = [Electrospray::six_axis(I_MAX_A, V_TH_V, Q_OVER_M).unwrap()[0]; 13];
    assert!(matches!(
        ThrusterLayout::try_new(&many),
        Err(AllocationError::ThrusterCount { count: 13, .. })
    ));
    assert!(Electrospray::try_new(Vector3::x(), 0.0, V_TH_V, Q_OVER_M).is_err());
    assert!(ChargeGun::try_new(GunKind::Electron, GUN_ENERGY_EV, -1.0).is_err());

    let bad = |edit: fn(&mut AllocatorConfig)| {
        let mut c = demo_config();
        edit(&mut c);
        ActiveSetAllocator::try_new(c).err()
    };
    for (edit, name) in [
        (
            (|c| c.chaser_voltage_max_v = -1.0) as fn(&mut AllocatorConfig),
            "chaser_voltage_max_v",
        ),
        (
            |c| c.target_voltage_max_v = f64::NAN,
            "target_voltage_max_v",
        ),
        (|c| c.gun_weight = 0.0, "gun_weight"),
        (|c| c.search.grid_points = 2, "grid_points"),
        (|c| c.search.tolerance_v = 0.0, "tolerance_v"),
    ] {
        match bad(edit) {
            Some(AllocationError::BadParameter { name: got, .. }) => assert_eq!(got, name),
            other => panic!("{name}: {other:?}"),
        }
    }

    let mut allocator = ActiveSetAllocator::try_new(demo_config()).unwrap();
    let good = Demand::new(Vector3::new(1e-5, 0.0, 0.0), Vector3::new(0.0, 10.0, 0.0));
    let mut nan = good;
    nan.force_rtn_n.y = f64::NAN;
    assert!(matches!(
        allocator.allocate(&nan),
        Err(AllocationError::NonFinite(_))
    ));
    let mut touching = good;
    touching.target_from_chaser_rtn_m = Vector3::new(0.0, 1.5, 0.0);
    assert!(matches!(
        allocator.allocate(&touching),
        Err(AllocationError::Coulomb(
            CoulombError::IntersectingSpheres { .. }
        ))
    ));
    let mut negative = good;
    negative.max_potential_difference_v = Some(-1.0);
    assert!(matches!(
        allocator.allocate(&negative),
        Err(AllocationError::BadParameter { .. })
    ));
    // 1 A from the environment: far beyond what 3 mA of emitters can shed.
    let mut flooded = good;
    flooded.environment_current_a = 1.0;
    let err = allocator.allocate(&flooded).unwrap_err();
    assert!(matches!(
        err,
        AllocationError::ChargeBalanceInfeasible { .. }
    ));
    assert!(matches!(Error::from(err), Error::Allocation(_)));

    // The simplified allocator: six-axis layout and a bilinear model only.
    let mut four = demo_config();
    four.thrusters =
        ThrusterLayout::try_new(&Electrospray::six_axis(I_MAX_A, V_TH_V, Q_OVER_M).unwrap()[..4])
            .unwrap();
    assert!(matches!(
        SimplifiedAllocator::try_new(four),
        Err(AllocationError::NotSixAxis { index: 4 })
    ));
    let mut two_sphere = demo_config();
    two_sphere.coulomb = interaction(CoulombModel::TwoSphere);
    assert!(matches!(
        SimplifiedAllocator::try_new(two_sphere),
        Err(AllocationError::Coulomb(CoulombError::NotBilinear))
    ));
}
