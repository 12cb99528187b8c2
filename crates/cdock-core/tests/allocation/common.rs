//! Shared helpers, limits and imports of the allocation tests.

pub use cdock_core::allocation::{
    ActiveSetAllocator, Allocation, AllocationError, AllocationStatus, Allocator, AllocatorConfig,
    Demand, MAX_THRUSTERS, Objective, SimplifiedAllocator, ThrusterLayout,
};
pub use cdock_core::coulomb::{CoulombError, CoulombInteraction, CoulombModel, SpherePair};
pub use cdock_core::thruster::{ChargeGun, Electrospray, GunKind, Polarity};
pub use nalgebra::Vector3;
pub use rand::{RngExt, SeedableRng};
pub use rand_chacha::ChaCha8Rng;

/// Force balance where feasible: `|F_demand - F_achieved|` relative to the sum of
/// `|F_demand|`, `|F_coulomb|`, each thruster's thrust and one thruster's thrust at
/// `V_c = 0` (the terms whose rounding errors add up). Measured worst over this suite
/// (its property tests run with a fixed seed) 2.4e-11, the conditioning of the scaled
/// QPs of random layouts; ten times that.
pub const FORCE_BALANCE_REL: f64 = 2.5e-10;
/// Charge balance where feasible, A: measured worst 7.6e-14 A (currents up to tens of mA
/// in the random layouts); thirteen times that.
pub const CHARGE_BALANCE_A: f64 = 1e-12;
/// Objective agreement where both are feasible (relative).
pub const OBJECTIVE_REL: f64 = 1e-6;
/// Floor of objective comparisons in scaled units (objective / I_s^2, or / I_s): ten
/// times clarabel's absolute gap tolerance (1e-8), which is what decides near a zero
/// objective (tiny demands), where its V_c search may also settle in another valley.
#[cfg(feature = "clarabel")]
pub const CLARABEL_TOLERANCE: f64 = 1e-7;
/// Residual agreement where either is infeasible, relative to the residual plus one
/// thruster's thrust.
#[cfg(feature = "clarabel")]
pub const RESIDUAL_REL: f64 = 1e-6;
/// Largest residual (in units of one thruster's thrust) with which clarabel may leave a
/// just-reachable force that the active-set allocator meets exactly.
#[cfg(feature = "clarabel")]
pub const CLARABEL_APEX: f64 = 1e-4;
/// Rounding allowance on limits (relative to the limit).
pub const LIMIT_REL: f64 = 1e-12;
/// Rounding allowance on the potential-difference limit, V.
pub const POTENTIAL_DIFFERENCE_V: f64 = 1e-9;

// docs/model.md section 12 numbers.
pub const I_MAX_A: f64 = 0.5e-3;
pub const V_TH_V: f64 = 1500.0;
pub const Q_OVER_M: f64 = 5e5;
pub const V_MAX_V: f64 = 20e3;
pub const GUN_ENERGY_EV: f64 = 30e3;
pub const GUN_MAX_A: f64 = 3e-3;
pub const K_C: f64 = 8.987_551_792_3e9;

pub fn six_axis() -> ThrusterLayout {
    ThrusterLayout::try_new(&Electrospray::six_axis(I_MAX_A, V_TH_V, Q_OVER_M).unwrap()).unwrap()
}

pub fn interaction(model: CoulombModel) -> CoulombInteraction {
    CoulombInteraction::try_new(SpherePair::try_new(1.0, 1.0).unwrap(), model).unwrap()
}

pub fn electron_gun(current_max_a: f64) -> ChargeGun {
    ChargeGun::try_new(GunKind::Electron, GUN_ENERGY_EV, current_max_a).unwrap()
}

/// The demo configuration: six axes, point charges, +-20 kV, a 3 mA electron gun.
pub fn demo_config() -> AllocatorConfig {
    let mut c = AllocatorConfig::new(
        six_axis(),
        interaction(CoulombModel::PointCharge),
        V_MAX_V,
        V_MAX_V,
    );
    c.gun = Some(electron_gun(GUN_MAX_A));
    c
}

pub fn c_of(v_eff: f64, q_over_m: f64) -> f64 {
    if v_eff > 0.0 {
        (2.0 * v_eff / q_over_m).sqrt()
    } else {
        0.0
    }
}

pub fn unit(rng: &mut ChaCha8Rng) -> Vector3<f64> {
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
pub fn authority_n(config: &AllocatorConfig, distance_m: f64) -> f64 {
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
pub fn random_case(rng: &mut ChaCha8Rng, general: bool) -> (AllocatorConfig, Demand) {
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

/// Every limit of docs/model.md section 10 holds.
pub fn assert_limits(config: &AllocatorConfig, demand: &Demand, a: &Allocation, what: &str) {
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
pub fn assert_balance(config: &AllocatorConfig, demand: &Demand, a: &Allocation, what: &str) {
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
pub fn force_scale_n(config: &AllocatorConfig) -> f64 {
    config
        .thrusters
        .as_slice()
        .iter()
        .map(|t| t.current_max_a() * c_of(t.v_th_v(), t.q_over_m_c_per_kg()))
        .fold(0.0, f64::max)
}

/// The closed-form split of one thruster's force `f >= 0` (N) between its polarities,
/// minimising `I+^2 + I-^2` with `c+ I+ + c- I- = f`, `I+ + I- <= I_max`.
pub fn split(f: f64, c_pos: f64, c_neg: f64, i_max: f64) -> Option<(f64, f64)> {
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
pub fn brute_force_objective(config: &AllocatorConfig, demand: &Demand, n: usize) -> Option<f64> {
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
pub fn brute_force_residual(config: &AllocatorConfig, demand: &Demand, n: usize) -> (f64, f64) {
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
pub fn allocators(config: AllocatorConfig) -> Vec<(&'static str, Box<dyn Allocator + Send>)> {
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
pub fn accuracy(name: &str) -> (f64, f64) {
    if name == "active-set" {
        (1e-9, 1e-15)
    } else {
        (1e-6, 1e-7)
    }
}

/// Brute-force case: the demo configuration at a random distance and direction, with a
/// demand of the given size relative to the thrust box at `V_c,max` (`infeasible`: to
/// the largest force the thrusters and the Coulomb force could give together).
pub fn brute_case(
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
