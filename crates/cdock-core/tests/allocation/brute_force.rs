//! Both allocators against brute-force grids: feasible, gun-less (the open limit) and
//! infeasible demands.

use crate::common::*;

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
