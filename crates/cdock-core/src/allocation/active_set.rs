//! The no_std allocator: the fixed-`V_c` problem solved by a dense Goldfarb-Idnani
//! active-set QP on fixed-size nalgebra matrices, with no heap and no clarabel. It handles
//! any layout up to [`MAX_THRUSTERS`](super::MAX_THRUSTERS) thrusters.
//!
//! ## The fixed-`V_c` solve (see [`super::problem`] for the scaled problem)
//! 1. **Meet the force.** The Coulomb variable costs nothing, so it is eliminated to make
//!    the QP strictly convex: along `u` the force balance gives `f_c = F_u - u^T T x`,
//!    which becomes the two inequalities `f_lo <= F_u - u^T T x <= f_hi`; the two
//!    components normal to `u` and the charge balance stay equalities. (When the Coulomb
//!    force is fixed, all three force rows are equalities.) The Goldfarb-Idnani dual
//!    method starts from the unconstrained minimum, adds violated constraints one at a
//!    time and proves infeasibility when a violated constraint cannot be added.
//!    For [`Objective::TotalCurrent`](super::Objective) the QP is a linear programme: it
//!    is solved by proximal-point iterations `min l^T x + (rho/2) |x - x_k|^2`, which
//!    reach an exact LP optimum in finitely many steps (`rho = 1e-3`, then one step
//!    with `rho = 1` for accuracy).
//! 2. **Otherwise, come as close as possible.** `min 1/2 |T x + u f_c - F|^2 +
//!    delta (1/2 x^T diag(h') x + l^T x + f_c^2 / 2)` over the bounds and the charge
//!    balance, with `delta = 1e-8` in scaled units: among near-least residuals the least
//!    current. The residual exceeds the least one by about `(delta G)^2 / (2 t*)` (`G`
//!    the cost's gradient, `t*` the least residual): negligible. The Hessian's
//!    conditioning (`1/delta`) costs accuracy in the charge balance (~1e-8 scaled), which
//!    a final least-norm correction of the interior currents removes (`VcProblem::polish`).
//!
//! Every row is normalised to unit length; tolerances are in scaled units. The QP
//! workspace lives in the allocator (about 16 kB on a 32-bit target: one 26 x 26 matrix
//! for `H`, its factor and `J`, `R` packed, the dense constraints; see `super::qp`), not
//! on the stack; a whole on-board step takes about 15 kB of stack on the Cortex-M (the
//! firmware runner measures it). No heap. Elements of the fixed-size nalgebra matrices are
//! reached through [`super::dense::At`] (no indexing that could panic); loop bounds
//! `n <= NV`, `m <= MI` keep them in range.

use nalgebra::{SMatrix, SVector, Vector3};

use super::bound::{Cut, CutKind};
use super::dense::{At, columns_times, normal_basis};
use super::driver::CertifiedAllocator;
use super::hot_start::WorkingSet;
use super::problem::{NX, VcProblem};
use super::qp::{Dual, NV, Qp};
use super::settings::Tolerances;
use super::setup::Setup;
use super::traits::{Candidate, InPlaceSolver, SolverWork, VcSolver};
use super::{AllocationError, AllocatorConfig};

/// The no_std allocator: the certified `V_c` search (warm-started from the previous
/// call's certificate) over the Goldfarb-Idnani QP at fixed `V_c`
/// ([`ActiveSetSolver`]).
pub type ActiveSetAllocator = CertifiedAllocator<ActiveSetSolver>;

impl InPlaceSolver for ActiveSetSolver {
    const BLANK: Self = Self {
        qp: Qp::BLANK,
        hot: None,
    };

    /// The QP's tolerances and no hot start: what [`VcSolver::new`] gives (the QP's
    /// matrices are rewritten by every solve before they are read).
    fn init(&mut self, config: &AllocatorConfig) -> Result<(), AllocationError> {
        self.qp.set_tolerances(&config.tolerances);
        self.hot = None;
        Ok(())
    }
}

/// Row `k` of the thrust matrix projected on `axis`, padded to the QP size. Out of line:
/// inlined into `solve_meet` five times, its unrolled loop would add some 470 B to the
/// deepest stack.
#[inline(never)]
fn projected_row(p: &VcProblem, axis: &Vector3<f64>) -> SVector<f64, NV> {
    let mut row = SVector::<f64, NV>::zeros();
    for (slot, column) in row.iter_mut().zip(p.thrust.column_iter()).take(p.n) {
        *slot = column.dot(axis);
    }
    row
}

/// The fixed-`V_c` solver of [`ActiveSetAllocator`] (module docs): the QP workspace
/// (about 16 kB, no heap) and the working set of the last solve that met the force (its
/// hot start).
#[derive(Debug, Clone)]
pub struct ActiveSetSolver {
    qp: Qp,
    hot: Option<WorkingSet>,
}

impl VcSolver for ActiveSetSolver {
    fn new(config: &AllocatorConfig) -> Result<Self, AllocationError> {
        Ok(Self {
            qp: Qp::new(&config.tolerances),
            hot: None,
        })
    }

    /// The candidate at fixed `V_c`, with its multipliers: the hot start, else step 1
    /// (meet the force), else step 2 (least residual).
    #[inline(never)]
    fn solve(
        &mut self,
        setup: &Setup<'_>,
        p: &VcProblem,
    ) -> Result<Option<Candidate>, AllocationError> {
        let tolerances = &setup.config.tolerances;
        let (qp, hot) = (&mut self.qp, &mut self.hot);
        if hot.is_some() {
            qp.work.hot_tries += 1;
        }
        if let Some((x, coulomb, cut)) = hot.as_ref().and_then(|ws| ws.solve(p, tolerances)) {
            return Ok(Some(Candidate::meeting(
                p.allocation(setup, &x, coulomb, true)?,
                p.cost(&x),
                Some(cut),
            )));
        }
        if let Some((x, coulomb)) = meet_force(qp, p, tolerances)? {
            *hot = Some(WorkingSet::of(p, &x, coulomb, tolerances));
            let (lambda, nu) = qp.multipliers();
            return Ok(Some(Candidate::meeting(
                p.allocation(setup, &x, coulomb, true)?,
                p.cost(&x),
                Some(Cut {
                    lambda,
                    nu,
                    kind: CutKind::Meet,
                }),
            )));
        }
        let Some((x, coulomb, cut)) = least_residual(qp, p, tolerances)? else {
            return Ok(None);
        };
        // At most NX by construction; the `min` lets the optimiser drop the views' checks.
        let n = p.n.min(NX);
        let residual = p.force - columns_times(&p.thrust, &x, n) - p.u * coulomb;
        let cost: f64 = (0..n)
            .map(|k| {
                let (h, l) = p.least_residual_cost(k);
                0.5 * h * x.at(k, 0) * x.at(k, 0) + l * x.at(k, 0)
            })
            .sum();
        let free_coulomb = if p.coulomb_fixed() {
            0.0
        } else {
            0.5 * coulomb * coulomb
        };
        Ok(Some(Candidate::short(
            p.allocation(setup, &x, coulomb, false)?,
            &residual,
            cost + free_coulomb,
            tolerances.least_residual_weight,
            Some(cut),
        )))
    }

    fn warm_starts(&self) -> bool {
        true
    }

    /// Forgets the hot-start working set.
    fn reset(&mut self) {
        self.hot = None;
    }

    fn take_work(&mut self) -> SolverWork {
        core::mem::take(&mut self.qp.work)
    }
}

/// The currents (padded to `NX`) and the Coulomb force (units of `F_s`).
type Point = (SVector<f64, NX>, f64);

fn currents_of(x: &SVector<f64, NV>) -> SVector<f64, NX> {
    x.fixed_rows::<NX>(0).into()
}

/// Step 1 of the module docs: the least-cost currents that meet the force exactly, or
/// `None` if no currents within the limits do.
#[inline(never)]
fn meet_force(
    qp: &mut Qp,
    p: &VcProblem,
    tolerances: &Tolerances,
) -> Result<Option<Point>, AllocationError> {
    let is_lp = p.hess.iter().take(p.n).all(|&h| h == 0.0);
    let x = if is_lp {
        // Proximal point: small steps reach an LP optimum (in practice in one or two
        // iterations, since a small weight is an exact regularisation); a last step with
        // a unit weight from there recovers full accuracy (the small weight scales the
        // unconstrained minimum up by 1/rho).
        let mut center = SVector::<f64, NV>::zeros();
        for _ in 0..tolerances.proximal_max_iterations {
            if !solve_meet(qp, p, Some((tolerances.proximal_weight, &center)))? {
                return Ok(None);
            }
            let moved = (qp.x - center).amax();
            center = qp.x;
            if moved <= tolerances.proximal_tolerance {
                break;
            }
        }
        if !solve_meet(qp, p, Some((1.0, &center)))? {
            return Ok(None);
        }
        qp.x
    } else {
        if !solve_meet(qp, p, None)? {
            return Ok(None);
        }
        qp.x
    };
    // The Coulomb force that closes the force balance along u.
    let coulomb = if p.coulomb_fixed() {
        p.coulomb_lo
    } else {
        p.force.dot(&p.u) - projected_row(p, &p.u).dot(&x)
    };
    Ok(Some((currents_of(&x), coulomb)))
}

/// One QP of step 1: the cost `1/2 x^T diag(h) x + l^T x`, or with `prox = (rho,
/// center)` the proximal LP step `l^T x + rho/2 |x - center|^2`. `Ok(false)`: infeasible.
fn solve_meet(
    qp: &mut Qp,
    p: &VcProblem,
    prox: Option<(f64, &SVector<f64, NV>)>,
) -> Result<bool, AllocationError> {
    let n = p.n;
    qp.reset(n);
    for k in 0..n {
        match prox {
            Some((rho, center)) => {
                qp.h.put(k, k, rho);
                qp.g.put(k, 0, p.lin.at(k, 0) - rho * center.at(k, 0));
            }
            None => {
                qp.h.put(k, k, p.hess.at(k, 0));
                qp.g.put(k, 0, p.lin.at(k, 0));
            }
        }
    }
    let u = p.u;
    let mut consistent = true;
    if p.coulomb_fixed() {
        let target = p.force - u * p.coulomb_lo;
        for (axis, f) in [Vector3::x(), Vector3::y(), Vector3::z()]
            .iter()
            .zip(target.iter())
        {
            consistent &= qp.push_eq(&projected_row(p, axis), *f, Dual::Force(*axis));
        }
    } else {
        let (e1, e2) = normal_basis(&u);
        consistent &= qp.push_eq(&projected_row(p, &e1), p.force.dot(&e1), Dual::Force(e1));
        consistent &= qp.push_eq(&projected_row(p, &e2), p.force.dot(&e2), Dual::Force(e2));
        let along_u = projected_row(p, &u);
        let f_u = p.force.dot(&u);
        // f_lo <= F_u - u^T T x <= f_hi
        consistent &= qp.push_ineq(&along_u, f_u - p.coulomb_hi, Dual::Force(u));
        consistent &= qp.push_ineq(&(-along_u), p.coulomb_lo - f_u, Dual::Force(-u));
    }
    push_charge_and_bounds(qp, p);
    Ok(consistent && qp.solve()?)
}

/// Step 2 of the module docs: the least force residual, then the least current.
#[inline(never)]
fn least_residual(
    qp: &mut Qp,
    p: &VcProblem,
    tolerances: &Tolerances,
) -> Result<Option<(SVector<f64, NX>, f64, Cut)>, AllocationError> {
    let delta = tolerances.least_residual_weight;
    // At most NX by construction; the `min` lets the optimiser drop the views' checks.
    let n = p.n.min(NX);
    let free_coulomb = !p.coulomb_fixed();
    let nv = if free_coulomb { n + 1 } else { n };
    qp.reset(nv);
    // Columns of M = [T, u] and the target F' (F less a fixed Coulomb force).
    let mut m = SMatrix::<f64, 3, NV>::zeros();
    for k in 0..n {
        m.set_column(k, &p.thrust.column(k));
    }
    let target = if free_coulomb {
        m.set_column(n, &p.u);
        p.force
    } else {
        p.force - p.u * p.coulomb_lo
    };
    // H = M^T M and g = -M^T F' into the workspace, as nalgebra's products form them
    // (`gemv` over the columns of M^T: `y = m_0 x_0`, then `y = m_k x_k + y`), without a
    // temporary matrix on the stack.
    for j in 0..NV {
        for i in 0..NV {
            let mut sum = m.at(0, i) * m.at(0, j);
            for k in 1..3 {
                sum += m.at(k, i) * m.at(k, j);
            }
            qp.h.put(i, j, sum);
        }
    }
    for i in 0..NV {
        let mut sum = m.at(0, i) * target.at(0, 0);
        for k in 1..3 {
            sum += m.at(k, i) * target.at(k, 0);
        }
        qp.g.put(i, 0, -sum);
    }
    for k in 0..n {
        let (h, l) = p.least_residual_cost(k);
        qp.h.put(k, k, qp.h.at(k, k) + (delta * h));
        qp.g.put(k, 0, qp.g.at(k, 0) + (delta * l));
    }
    if free_coulomb {
        qp.h.put(n, n, qp.h.at(n, n) + (delta));
        qp.push_lower(n, p.coulomb_lo);
        let mut row = SVector::<f64, NV>::zeros();
        row.put(n, 0, -1.0);
        qp.push_ineq(&row, -p.coulomb_hi, Dual::None);
    }
    push_charge_and_bounds(qp, p);
    if !qp.solve()? {
        return Ok(None);
    }
    let mut x = currents_of(&qp.x);
    let mut coulomb = if free_coulomb {
        qp.x.at(n, 0)
    } else {
        p.coulomb_lo
    };
    // The multipliers: lambda = r (the residual, which the dualised r = F - T x - u f_c
    // makes the force rows' multiplier), nu from the charge row.
    let cut = Cut {
        lambda: p.force - columns_times(&p.thrust, &x, n) - p.u * coulomb,
        nu: qp.multipliers().1,
        kind: CutKind::Residual,
    };
    p.polish(&mut x, &mut coulomb, false, tolerances);
    Ok(Some((x, coulomb, cut)))
}

/// The charge balance, `x >= 0` and the group limits, for the current variables.
fn push_charge_and_bounds(qp: &mut Qp, p: &VcProblem) {
    let n = p.n;
    let mut charge = SVector::<f64, NV>::zeros();
    for k in 0..n {
        charge.put(k, 0, p.charge.at(k, 0));
    }
    qp.push_eq(&charge, p.charge_target, Dual::Charge);
    for k in 0..n {
        qp.push_lower(k, 0.0);
    }
    for g in p.groups() {
        let mut row = SVector::<f64, NV>::zeros();
        row.put(g.first, 0, -1.0);
        if let Some(second) = g.second {
            row.put(second, 0, -1.0);
        }
        qp.push_ineq(&row, -1.0, Dual::None);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::allocation::bound::{Target, lower_bound};
    use crate::allocation::{Demand, ThrusterLayout};

    const LEAST_RESIDUAL_WEIGHT: f64 = Tolerances::DEFAULT.least_residual_weight;

    /// The cold solve at `p` (no hot start).
    fn cold_solve(
        solver: &mut ActiveSetSolver,
        setup: &Setup<'_>,
        p: &VcProblem,
    ) -> Result<Option<Candidate>, AllocationError> {
        solver.reset();
        solver.solve(setup, p)
    }
    use crate::coulomb::{CoulombInteraction, CoulombModel, SpherePair};
    use crate::thruster::{ChargeGun, Electrospray, GunKind};
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn config(model: CoulombModel, gun: bool) -> AllocatorConfig {
        let thrusters = Electrospray::six_axis(0.5e-3, 1500.0, 5e5).unwrap();
        let layout = ThrusterLayout::try_new(&thrusters).unwrap();
        let spheres = SpherePair::try_new(1.0, 1.0).unwrap();
        let coulomb = CoulombInteraction::try_new(spheres, model).unwrap();
        let mut config = AllocatorConfig::new(layout, coulomb, 20e3, 20e3);
        if gun {
            config.gun = Some(ChargeGun::try_new(GunKind::Electron, 30e3, 3e-3).unwrap());
        }
        config
    }

    fn unit(rng: &mut ChaCha8Rng) -> Vector3<f64> {
        loop {
            let v = Vector3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            );
            if v.norm() > 0.1 && v.norm() <= 1.0 {
                return v.normalize();
            }
        }
    }

    /// Weak and strong duality of the cuts: a cut bounds the value from below at every
    /// potential of an interval (checked against solves on a grid), and equals it at its
    /// own potential, for both problems, all three Coulomb models and with and without
    /// gun and potential-difference limit.
    #[test]
    fn cuts_bound_the_value_and_are_tight_at_their_potential() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut checked = 0;
        for case in 0..120 {
            let model = match case % 3 {
                0 => CoulombModel::PointCharge,
                1 => CoulombModel::DebyeShielded {
                    debye_length_m: 200.0,
                },
                _ => CoulombModel::TwoSphere,
            };
            let config = config(model, case % 2 == 0);
            let d = rng.random_range(2.5..60.0);
            let size = rng.random_range(0.0..3e-4);
            let mut demand = Demand::new(unit(&mut rng) * size, unit(&mut rng) * d);
            if case % 4 == 1 {
                demand.max_potential_difference_v = Some(rng.random_range(0.0..20e3));
            }
            let setup = Setup::new(&config, &demand).unwrap();
            let mut solver = ActiveSetSolver::new(&config).unwrap();
            let limit = setup.vc_limit_v;
            let (breaks, n) = setup.breakpoints();
            let v0 = rng.random_range(-limit..limit);
            // The piece of the segment of v0 that lies within 2 kV of it.
            // Inside the open limits at +-limit (no gun: +-V_th, where a polarity stops).
            let mut lo = (v0 - 2e3).max(-limit + 1.0);
            let mut hi = (v0 + 2e3).min(limit - 1.0);
            for &b in breaks.iter().take(n) {
                if b < v0 {
                    lo = lo.max(b + 1.0);
                } else {
                    hi = hi.min(b - 1.0);
                }
            }
            if lo > v0 || hi < v0 {
                continue;
            }
            let p0 = VcProblem::new(&setup, v0).unwrap();
            if !p0.charge_feasible {
                continue;
            }
            let Some(c0) = cold_solve(&mut solver, &setup, &p0).unwrap() else {
                continue;
            };
            let cut = c0.cut.unwrap();
            let own = lower_bound(&cut, Target::Value, LEAST_RESIDUAL_WEIGHT, &setup, &p0, &p0);
            // A residual cut leaves out the delta f_c^2 / 2 of its problem (a valid
            // lower bound): tight to delta times the scaled force squared.
            let scale = c0.value.abs().max(1e-12);
            let slack = if c0.met {
                1e-8 * scale
            } else {
                1e-8 * scale + LEAST_RESIDUAL_WEIGHT * 1e3
            };
            assert!(
                own <= c0.value + 1e-12 * scale && c0.value - own <= slack,
                "case {case}: bound {own} at its own V_c vs value {} (met {})",
                c0.value,
                c0.met
            );
            let p_lo = VcProblem::new(&setup, lo).unwrap();
            let p_hi = VcProblem::new(&setup, hi).unwrap();
            let bound = lower_bound(
                &cut,
                Target::Value,
                LEAST_RESIDUAL_WEIGHT,
                &setup,
                &p_lo,
                &p_hi,
            );
            for i in 0..=40 {
                let v = lo + (hi - lo) * f64::from(i) / 40.0;
                let p = VcProblem::new(&setup, v).unwrap();
                let Some(c) = cold_solve(&mut solver, &setup, &p).unwrap() else {
                    continue;
                };
                // A meet cut bounds J where the force is met; a residual cut bounds R.
                if c.met == c0.met {
                    assert!(
                        bound <= c.value + 1e-12 * c.value.abs(),
                        "case {case}: bound {bound} above the value {} at {v} V",
                        c.value
                    );
                    checked += 1;
                }
            }
        }
        assert!(checked > 2000, "only {checked} comparisons");
    }

    /// The hot start returns the cold solve's optimum or nothing: for random demands,
    /// the working set of the cold solution, applied to the same demand and to demands
    /// perturbed by 1e-6 and 1e-2 (relative), gives the cold optimum of each to 1e-10
    /// (scaled currents, multipliers) whenever it gives anything.
    #[test]
    fn hot_start_gives_the_cold_optimum_or_nothing() {
        let mut rng = ChaCha8Rng::seed_from_u64(12);
        let tolerances = Tolerances::DEFAULT;
        let mut qp = Qp::new(&tolerances);
        let (mut hits, mut tries) = (0, 0);
        for case in 0..300 {
            let model = match case % 3 {
                0 => CoulombModel::PointCharge,
                1 => CoulombModel::DebyeShielded {
                    debye_length_m: 200.0,
                },
                _ => CoulombModel::TwoSphere,
            };
            let config = config(model, case % 2 == 0);
            let force = unit(&mut rng) * rng.random_range(0.0..2e-4);
            let position = unit(&mut rng) * rng.random_range(2.5..60.0);
            let vc = rng.random_range(-1.0..1.0) * config.chaser_voltage_limit_v();
            let base = Demand::new(force, position);
            let setup = Setup::new(&config, &base).unwrap();
            let p = VcProblem::new(&setup, vc).unwrap();
            if !p.charge_feasible {
                continue;
            }
            let Some((x, coulomb)) = meet_force(&mut qp, &p, &tolerances).unwrap() else {
                continue;
            };
            let ws = WorkingSet::of(&p, &x, coulomb, &tolerances);
            for scale in [0.0, 1e-6, 1e-2] {
                let mut demand = base;
                demand.force_rtn_n += unit(&mut rng) * (scale * force.norm());
                let setup = Setup::new(&config, &demand).unwrap();
                let p = VcProblem::new(&setup, vc).unwrap();
                let cold = meet_force(&mut qp, &p, &tolerances).unwrap();
                let (lambda, nu) = qp.multipliers();
                tries += 1;
                let Some((xh, ch, cut)) = ws.solve(&p, &tolerances) else {
                    assert!(
                        scale > 0.0 || cold.is_none(),
                        "case {case}: no hot start on its own demand"
                    );
                    continue;
                };
                let (xc, cc) = cold.expect("the hot start found an optimum the cold solve did not");
                hits += 1;
                let n = p.n;
                assert!(
                    (xh.rows(0, n) - xc.rows(0, n)).amax() <= 1e-10,
                    "case {case} scale {scale}: currents"
                );
                assert!(
                    (ch - cc).abs() <= 1e-10 * (1.0 + cc.abs()),
                    "case {case}: Coulomb"
                );
                let size = 1.0 + lambda.norm() + nu.abs();
                assert!(
                    (cut.lambda - lambda).norm() <= 1e-8 * size,
                    "case {case}: lambda"
                );
                assert!((cut.nu - nu).abs() <= 1e-8 * size, "case {case}: nu");
            }
        }
        assert!(hits > tries / 2, "hot start used in {hits} of {tries}");
    }
}
