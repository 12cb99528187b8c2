//! The active-set allocator against clarabel on seeded random cases.

use crate::common::*;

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
        if gi.status == AllocationStatus::Feasible && cl_at.status == AllocationStatus::Feasible {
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
