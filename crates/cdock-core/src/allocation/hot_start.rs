//! Hot start of the fixed-`V_c` QP (sum-of-squares objective, force met): the previous
//! solution's *working set* (which currents sit at zero, which thrusters run at their
//! limit, where the Coulomb force sits in its range) is tried first. With it the QP is an
//! equality-constrained least-norm problem, solved from its small KKT system
//! (`A H^-1 A^T mu = b`, at most 4 + the groups rows); the result is kept only if it is
//! the optimum, i.e. satisfies every KKT condition of the full QP: primal feasibility of
//! the bounds not in the working set and the sign of every multiplier of those in it.
//! Otherwise the caller runs the cold Goldfarb-Idnani solve. Consecutive control steps
//! differ by parts per million, so the working set rarely changes.

use nalgebra::{SMatrix, SVector, Vector3};

use super::bound::{Cut, CutKind};
use super::dense::{At, column, columns_times, normal_basis, weighted_least_norm};
use super::problem::{NX, Var, VcProblem};
use super::settings::Tolerances;

/// Most rows of the KKT system: three force rows, the charge row and up to four thrusters
/// at their limit (a working set with more goes to the cold solve).
const MR: usize = 8;

/// Where the Coulomb force along `u` sits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum CoulombAt {
    /// Strictly inside its range: it closes the force balance along `u`.
    Free,
    /// At the lower end of its range.
    Low,
    /// At the upper end.
    High,
    /// The range is a point.
    Fixed,
}

/// A working set of the fixed-`V_c` QP.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct WorkingSet {
    /// The variables it belongs to.
    vars: [Var; NX],
    n: usize,
    /// Currents at zero (bit `k`).
    at_zero: u32,
    /// Groups at their limit (bit `g`).
    full: u32,
    coulomb: CoulombAt,
}

impl WorkingSet {
    /// The working set of a solution `x`, `coulomb` (scaled) of `p`, read to
    /// [`Tolerances::hot_active`].
    pub fn of(p: &VcProblem, x: &SVector<f64, NX>, coulomb: f64, tolerances: &Tolerances) -> Self {
        let active = tolerances.hot_active;
        let mut at_zero = 0;
        for k in 0..p.n {
            if x.at(k, 0) <= active {
                at_zero |= 1 << k;
            }
        }
        let mut full = 0;
        for (g, grp) in p.groups().iter().enumerate() {
            let sum = x.at(grp.first, 0) + grp.second.map_or(0.0, |s| x.at(s, 0));
            if sum >= 1.0 - active {
                full |= 1 << g;
            }
        }
        let scale = active * (1.0 + p.coulomb_lo.abs().max(p.coulomb_hi.abs()));
        let coulomb = if p.coulomb_fixed() {
            CoulombAt::Fixed
        } else if coulomb - p.coulomb_lo <= scale {
            CoulombAt::Low
        } else if p.coulomb_hi - coulomb <= scale {
            CoulombAt::High
        } else {
            CoulombAt::Free
        };
        Self {
            vars: p.vars,
            n: p.n,
            at_zero,
            full,
            coulomb,
        }
    }

    /// Whether it belongs to a problem with the same variables.
    fn fits(&self, p: &VcProblem) -> bool {
        self.n == p.n
            && self
                .vars
                .iter()
                .zip(p.vars.iter())
                .take(p.n)
                .all(|(a, b)| a == b)
            && (self.coulomb == CoulombAt::Fixed) == p.coulomb_fixed()
    }

    /// The optimum of `p` (sum of squares, force met) if this working set is optimal
    /// there, to [`Tolerances::hot_primal`] and [`Tolerances::hot_dual`]: currents,
    /// Coulomb force (scaled) and the multipliers; `None` otherwise.
    #[inline(never)]
    pub fn solve(
        &self,
        p: &VcProblem,
        tolerances: &Tolerances,
    ) -> Option<(SVector<f64, NX>, f64, Cut)> {
        let (primal, dual) = (tolerances.hot_primal, tolerances.hot_dual);
        if !self.fits(p)
            || p.hess.iter().take(p.n).any(|&h| !(h > 0.0))
            || self.full.count_ones() as usize > MR - 4
        {
            return None;
        }
        // At most NX by construction; the `min` lets the optimiser drop the views' checks.
        let n = p.n.min(NX);
        let free = |k: usize| self.at_zero & (1 << k) == 0;
        // Rows of A (over the currents) and b: force rows first, then the charge row,
        // then the full groups.
        let mut a = SMatrix::<f64, MR, NX>::zeros();
        let mut b = SVector::<f64, MR>::zeros();
        let mut rows = 0;
        let (axes, f_bound): ([Vector3<f64>; 3], Option<f64>) = match self.coulomb {
            CoulombAt::Free => {
                let (e1, e2) = normal_basis(&p.u);
                ([e1, e2, Vector3::zeros()], None)
            }
            CoulombAt::Low | CoulombAt::Fixed => (
                [Vector3::x(), Vector3::y(), Vector3::z()],
                Some(p.coulomb_lo),
            ),
            CoulombAt::High => (
                [Vector3::x(), Vector3::y(), Vector3::z()],
                Some(p.coulomb_hi),
            ),
        };
        let force_rows = if f_bound.is_some() { 3 } else { 2 };
        let target = p.force - p.u * f_bound.unwrap_or(0.0);
        for axis in axes.iter().take(force_rows) {
            for k in (0..n).filter(|&k| free(k)) {
                a.put(rows, k, axis.dot(&column(&p.thrust, k)));
            }
            b.put(rows, 0, axis.dot(&target));
            rows += 1;
        }
        let charge_row = rows;
        for k in (0..n).filter(|&k| free(k)) {
            a.put(rows, k, p.charge.at(k, 0));
        }
        b.put(rows, 0, p.charge_target);
        rows += 1;
        let first_group_row = rows;
        for (g, grp) in p.groups().iter().enumerate() {
            if self.full & (1 << g) == 0 {
                continue;
            }
            for k in [Some(grp.first), grp.second].into_iter().flatten() {
                if free(k) {
                    a.put(rows, k, 1.0);
                }
            }
            b.put(rows, 0, 1.0);
            rows += 1;
        }
        // x = H^-1 A^T mu with (A H^-1 A^T) mu = b.
        let (x, mu) = weighted_least_norm(&a, &p.hess, &b, rows, n, free)?;
        // Primal feasibility of what is not in the working set.
        if (0..n).any(|k| free(k) && x.at(k, 0) < -primal) {
            return None;
        }
        for (g, grp) in p.groups().iter().enumerate() {
            let sum = x.at(grp.first, 0) + grp.second.map_or(0.0, |s| x.at(s, 0));
            if self.full & (1 << g) == 0 && sum > 1.0 + primal {
                return None;
            }
        }
        let thrust = columns_times(&p.thrust, &x, n);
        let coulomb = match f_bound {
            Some(f) => f,
            None => {
                let f = p.force.dot(&p.u) - thrust.dot(&p.u);
                if f < p.coulomb_lo - primal || f > p.coulomb_hi + primal {
                    return None;
                }
                f
            }
        };
        // Multipliers: force rows give lambda, the charge row nu, groups must push down.
        let mut lambda = Vector3::zeros();
        for (i, axis) in axes.iter().take(force_rows).enumerate() {
            lambda += axis * mu.at(i, 0);
        }
        let nu = mu.at(charge_row, 0);
        if (first_group_row..rows).any(|i| mu.at(i, 0) > dual) {
            return None;
        }
        // Currents at zero: their multiplier -(A^T mu)_k of x_k >= 0 must be >= 0.
        for k in (0..n).filter(|&k| !free(k)) {
            let mut pull = lambda.dot(&column(&p.thrust, k)) + nu * p.charge.at(k, 0);
            for (g, grp) in p.groups().iter().enumerate() {
                let member = grp.first == k || grp.second == Some(k);
                if member && self.full & (1 << g) != 0 {
                    let row =
                        first_group_row + (0..g).filter(|&h| self.full & (1 << h) != 0).count();
                    pull += mu.at(row, 0);
                }
            }
            if pull > dual {
                return None;
            }
        }
        // The Coulomb force at an end of its range must want to go beyond it.
        let along = lambda.dot(&p.u);
        let coulomb_ok = match self.coulomb {
            CoulombAt::Free | CoulombAt::Fixed => true,
            CoulombAt::High => along >= -dual,
            CoulombAt::Low => along <= dual,
        };
        if !coulomb_ok {
            return None;
        }
        let mut currents = SVector::<f64, NX>::zeros();
        for k in (0..n).filter(|&k| free(k)) {
            currents.put(k, 0, x.at(k, 0).max(0.0));
        }
        Some((
            currents,
            coulomb,
            Cut {
                lambda,
                nu,
                kind: CutKind::Meet,
            },
        ))
    }
}
