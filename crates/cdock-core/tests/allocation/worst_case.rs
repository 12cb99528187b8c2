//! The bounded worst case of the cold allocation (issue 23 item 5) over the seeded sample
//! of `cdock_core::demo::allocation_sample` (the whole hybrid docking from the nominal and
//! two dispersed starts, three configurations with and without a gun, plasma currents,
//! the potential-difference limit inside the final distance, and demands at the open
//! voltage limit): every cold search's counters stay within `search_work_bound`, and
//! every result is checked against an independent reference, a grid over `V_c` of the
//! fixed-`V_c` solve (`Allocator::allocate_at`, no search).

use super::common::*;
use crate::readme;
use cdock_core::allocation::search_work_bound;
use cdock_core::demo::{SampleKind, SampleLayout, allocation_sample};

/// Grid points over `[-V_c,lim, V_c,lim]` (the ends and 0 included).
const GRID: usize = 41;
/// The search's relative optimality gap (`Tolerances::gap_rel`), on the physical
/// objective A^2 (a positive multiple of the scaled one), plus the rounding of the
/// solves.
const GAP_REL: f64 = 1e-7 + 1e-9;
/// Floor of the objective comparison, A^2: the objective's rounding (currents ~1e-3 A).
const GAP_ABS: f64 = 1e-18;

/// The physical sum-of-squares objective of an allocation, A^2.
fn objective(config: &AllocatorConfig, a: &Allocation) -> f64 {
    a.thruster_currents_a
        .iter()
        .take(config.thrusters.as_slice().len())
        .map(|c| c.positive_a * c.positive_a + c.negative_a * c.negative_a)
        .sum::<f64>()
        + config.gun_weight * a.gun_current_a * a.gun_current_a
}

fn residual(a: &Allocation) -> Option<f64> {
    match a.status {
        AllocationStatus::Feasible => None,
        AllocationStatus::Infeasible { residual_n } => Some(residual_n),
        AllocationStatus::ChargeUnbalanced { residual_n, .. } => Some(residual_n),
    }
}

#[test]
fn cold_allocations_of_the_docking_sample_stay_within_the_bound_and_the_grid() {
    let sample = allocation_sample(23, 2, 200).unwrap();
    assert!(sample.len() >= 1000, "{} inputs", sample.len());
    let mut worst = [0u64; 8];
    let (mut checked, mut uncertified, mut at_open_limit) = (0, 0, 0);
    let mut layouts = [0usize; 3];
    for (i, s) in sample.iter().enumerate() {
        let bound = search_work_bound(&s.config);
        let mut allocator = ActiveSetAllocator::try_new(s.config).unwrap();
        let a = allocator.allocate(&s.demand).unwrap();
        let st = allocator.last_search_stats();
        let counters = [
            (st.evaluations, bound.evaluations, "evaluations"),
            (st.visits, bound.visits, "visits"),
            (st.bounds, bound.bounds, "bounds"),
            (
                st.brent_iterations,
                bound.brent_iterations,
                "Brent iterations",
            ),
            (st.passes, bound.passes, "passes"),
            (st.solver.qp_solves, bound.solver.qp_solves, "QP solves"),
            (st.solver.qp_steps, bound.solver.qp_steps, "QP steps"),
            (
                st.solver.max_qp_steps,
                bound.solver.max_qp_steps,
                "steps of one QP",
            ),
        ];
        for (k, (got, limit, what)) in counters.into_iter().enumerate() {
            assert!(
                got <= limit,
                "input {i} ({:?}): {got} {what} > the bound {limit}",
                s.kind
            );
            worst[k] = worst[k].max(got);
        }
        assert!(
            st.solver.hot_tries <= bound.solver.hot_tries,
            "input {i}: hot tries"
        );
        uncertified += usize::from(st.capped);
        layouts[s.layout as usize] += 1;
        let limit = s.config.chaser_voltage_limit_v();
        if s.kind == SampleKind::OpenLimit
            && (a.chaser_potential_v.abs() - (limit - 1.0)).abs() < 1e-9
        {
            at_open_limit += 1;
        }
        // The reference: the fixed-V_c solve on a grid. The certified optimum is no worse
        // than any grid point, within the gap: a point that meets the force ranks first,
        // then the least residual, then the least objective.
        let mut reference = ActiveSetAllocator::try_new(s.config).unwrap();
        for g in 0..GRID {
            let v = -limit + 2.0 * limit * g as f64 / (GRID - 1) as f64;
            // Points within the open-limit margin of a cut-off are outside the search's
            // domain (the segment ends 1 V short, docs/model.md 10.4).
            let v = v.clamp(-(limit - 1.0), limit - 1.0);
            let Ok(r) = reference.allocate_at(&s.demand, v) else {
                continue;
            };
            if matches!(r.status, AllocationStatus::ChargeUnbalanced { .. }) {
                continue;
            }
            match (residual(&a), residual(&r)) {
                (None, None) => {
                    let (j, jr) = (objective(&s.config, &a), objective(&s.config, &r));
                    let within = j <= jr * (1.0 + GAP_REL) + GAP_ABS;
                    assert!(
                        within,
                        "input {i} ({:?}, {:?}): J = {j:e} A^2 at {} V above the grid's {jr:e} at {v} V",
                        s.kind, s.layout, a.chaser_potential_v
                    );
                }
                (Some(res), None) => {
                    panic!("input {i}: residual {res:e} N, but the grid meets the force at {v} V")
                }
                (Some(res), Some(rr)) => {
                    let within = res <= rr * (1.0 + 1e-6) + 1e-15;
                    assert!(
                        within,
                        "input {i}: residual {res:e} N above the grid's {rr:e} at {v} V"
                    );
                }
                (None, Some(_)) => {}
            }
            checked += 1;
        }
    }
    let bound = search_work_bound(&sample[0].config);
    println!(
        "{} inputs ({layouts:?} hybrid/point/no gun), {checked} grid comparisons, {uncertified} capped, {at_open_limit} at the open limit",
        sample.len()
    );
    println!("worst counters {worst:?}; bound {bound:?}");
    let g = readme::grouped;
    readme::readme_says(
        "Allocation and the paper's claims",
        &format!(
            "at most {} fixed-`V_c` solves (each a hot-start KKT solve, one meet-the-force QP and \
             one least-residual QP), {} pieces visited, {} lower bounds and {} active-set steps \
             per QP. Over a seeded sample of {} inputs",
            bound.evaluations,
            g(bound.visits),
            g(bound.bounds),
            g(bound.solver.max_qp_steps),
            g(sample.len() as u64)
        ),
    );
    readme::readme_says(
        "Allocation and the paper's claims",
        &format!(
            "the largest counts are {} solves, {} visits and {} bounds",
            worst[0],
            g(worst[1]),
            g(worst[2])
        ),
    );
    assert!(
        at_open_limit > 50,
        "only {at_open_limit} optima at the open limit"
    );
    assert!(layouts.iter().all(|&n| n > 300), "layouts {layouts:?}");
    let _ = SampleLayout::Hybrid;
}
