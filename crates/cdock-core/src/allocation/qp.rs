//! A dense strictly convex QP solver on fixed-size nalgebra matrices (no heap): the
//! Goldfarb-Idnani dual active-set method, with the multipliers of the equality rows and
//! of the active inequalities kept for the allocation's lower bounds
//! ([`super::bound`]).
//!
//! `min 1/2 x^T H x + g^T x` subject to `E^T x = e` and `C^T x >= c`. The method starts
//! from the unconstrained minimum, adds violated constraints one at a time (dropping
//! those that block) and proves infeasibility when a violated constraint cannot be added.
//! At the optimum `H x + g = sum_i u_i n_i` over the active constraints (`u_i >= 0` for
//! inequalities). Every row is normalised to unit length; tolerances are in the scaled
//! units of the caller. Elements are reached through [`super::dense::At`] (no indexing
//! that could panic); loop bounds `n <= NV`, `m <= MI` keep them in range.

use nalgebra::{SMatrix, SVector, Vector3};

use super::AllocationError;
use super::dense::{At, cholesky_in_place, cholesky_solve};
use super::problem::{MAX_GROUPS, NX};
use super::settings::Tolerances;
use super::traits::SolverWork;

/// Most QP variables: the currents and the Coulomb force.
pub(crate) const NV: usize = NX + 1;
/// Most equality constraints: three force rows and the charge balance.
pub(crate) const ME: usize = 4;
/// Most inequality constraints: lower bounds, groups, two Coulomb bounds.
pub(crate) const MI: usize = NV + MAX_GROUPS + 2;
/// Active-set slots: at most `NV` active constraints and the one being added.
pub(crate) const NA: usize = NV + 1;
/// Marks an inequality whose normal is stored densely.
const DENSE: usize = usize::MAX;

const SOLVER: &str = "active-set";

/// Which constraint occupies an active-set slot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Active {
    Equality(usize),
    Inequality(usize),
}

impl Default for Active {
    fn default() -> Self {
        Self::Equality(0)
    }
}

/// A dense strictly convex QP `min 1/2 x^T H x + g^T x` subject to `E^T x = e` and
/// `C^T x >= c` (columns of `E`, `C` are the constraint normals), with the
/// Goldfarb-Idnani workspace.
#[derive(Debug, Clone)]
pub(crate) struct Qp {
    /// A constraint is violated below this slack ([`Tolerances::qp_feasibility`]).
    feasibility: f64,
    /// [`Tolerances::qp_dependence`].
    dependence: f64,
    /// A row shorter than this is treated as zero ([`Tolerances::qp_zero_row`]).
    zero_row: f64,
    pub n: usize,
    me: usize,
    mi: usize,
    pub h: SMatrix<f64, NV, NV>,
    pub g: SVector<f64, NV>,
    eq: SMatrix<f64, NV, ME>,
    eq_rhs: SVector<f64, ME>,
    ineq: SMatrix<f64, NV, MI>,
    ineq_rhs: SVector<f64, MI>,
    /// For a bound `x_k >= rhs`, `k` (its normal is the unit vector, not stored in
    /// `ineq`); `DENSE` otherwise.
    ineq_unit: SVector<usize, MI>,
    /// What the multiplier of each equality row stands for, and the row's norm before
    /// normalisation.
    eq_dual: [(Dual, f64); ME],
    /// The same for the inequality rows.
    ineq_dual: [(Dual, f64); MI],
    /// Active constraints at the solution (slots `0..n_active` of `active` and `u`).
    n_active: usize,
    // Workspace.
    pub x: SVector<f64, NV>,
    l: SMatrix<f64, NV, NV>,
    j: SMatrix<f64, NV, NV>,
    r: SMatrix<f64, NV, NV>,
    d: SVector<f64, NV>,
    z: SVector<f64, NV>,
    dual_step: SVector<f64, NV>,
    u: SVector<f64, NA>,
    active: SVector<Active, NA>,
    is_active: SVector<bool, MI>,
    slack: SVector<f64, MI>,
    r_norm: f64,
    /// Work counters since the solver last handed them over.
    pub(crate) work: SolverWork,
}

/// What a row's multiplier contributes to the allocation's multipliers ([`Qp::multipliers`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Dual {
    /// A force row along this unit axis (chaser RTN): adds `u / |row| axis` to `lambda`.
    Force(Vector3<f64>),
    /// The charge row: adds `u / |row|` to `nu`.
    Charge,
    /// A bound or group: kept in the bound's inner minimum, not dualised.
    None,
}

impl Qp {
    /// An empty QP with the tolerances `tolerances` gives it.
    pub(crate) fn new(tolerances: &Tolerances) -> Self {
        Self {
            feasibility: tolerances.qp_feasibility,
            dependence: tolerances.qp_dependence,
            zero_row: tolerances.qp_zero_row,
            n: 0,
            me: 0,
            mi: 0,
            h: SMatrix::zeros(),
            g: SVector::zeros(),
            eq: SMatrix::zeros(),
            eq_rhs: SVector::zeros(),
            ineq: SMatrix::zeros(),
            ineq_rhs: SVector::zeros(),
            ineq_unit: SVector::repeat(DENSE),
            x: SVector::zeros(),
            l: SMatrix::zeros(),
            j: SMatrix::zeros(),
            r: SMatrix::zeros(),
            d: SVector::zeros(),
            z: SVector::zeros(),
            dual_step: SVector::zeros(),
            u: SVector::zeros(),
            active: SVector::repeat(Active::Equality(0)),
            is_active: SVector::repeat(false),
            slack: SVector::zeros(),
            r_norm: 1.0,
            eq_dual: [(Dual::None, 1.0); ME],
            ineq_dual: [(Dual::None, 1.0); MI],
            n_active: 0,
            work: SolverWork::default(),
        }
    }

    /// Clears the problem for `n` variables (constraint columns are overwritten whole
    /// when pushed; only the used block of `H` needs clearing).
    pub(crate) fn reset(&mut self, n: usize) {
        self.n = n;
        self.me = 0;
        self.mi = 0;
        self.h.view_mut((0, 0), (n, n)).fill(0.0);
        self.g.fill(0.0);
    }

    /// Adds `row^T x = rhs` (normalised). `Ok(false)`: a zero row with non-zero `rhs`,
    /// i.e. an inconsistent constraint.
    pub(crate) fn push_eq(&mut self, row: &SVector<f64, NV>, rhs: f64, dual: Dual) -> bool {
        let norm = row.norm();
        if norm <= self.zero_row {
            return rhs.abs() <= self.feasibility;
        }
        if self.me < ME {
            if let Some(slot) = self.eq_dual.get_mut(self.me) {
                *slot = (dual, norm);
            }
            self.eq.set_column(self.me, &(row / norm));
            self.eq_rhs.put(self.me, 0, rhs / norm);
            self.me += 1;
        }
        true
    }

    /// Adds `row^T x >= rhs` (normalised). `Ok(false)`: a zero row that can never hold.
    pub(crate) fn push_ineq(&mut self, row: &SVector<f64, NV>, rhs: f64, dual: Dual) -> bool {
        let norm = row.norm();
        if norm <= self.zero_row {
            return rhs <= self.feasibility;
        }
        if self.mi < MI {
            if let Some(slot) = self.ineq_dual.get_mut(self.mi) {
                *slot = (dual, norm);
            }
            self.ineq.set_column(self.mi, &(row / norm));
            self.ineq_rhs.put(self.mi, 0, rhs / norm);
            self.ineq_unit.put(self.mi, 0, DENSE);
            self.mi += 1;
        }
        true
    }

    /// Adds the lower bound `x_k >= lo`.
    pub(crate) fn push_lower(&mut self, k: usize, lo: f64) {
        if self.mi < MI {
            if let Some(slot) = self.ineq_dual.get_mut(self.mi) {
                *slot = (Dual::None, 1.0);
            }
            self.ineq_rhs.put(self.mi, 0, lo);
            self.ineq_unit.put(self.mi, 0, k);
            self.mi += 1;
        }
    }

    /// `a_i^T v` for inequality `i`.
    fn ineq_dot(&self, i: usize, v: &SVector<f64, NV>) -> f64 {
        match self.ineq_unit.at(i, 0) {
            DENSE => self.ineq.view((0, i), (self.n, 1)).dot(&v.rows(0, self.n)),
            k => v[k],
        }
    }

    /// Solves the QP. `Ok(true)`: optimal, the solution in `self.x`; `Ok(false)`:
    /// infeasible.
    ///
    /// # Errors
    /// [`AllocationError::Solver`] when the Hessian is not positive definite or the
    /// iteration limit is reached.
    pub(crate) fn solve(&mut self) -> Result<bool, AllocationError> {
        let mut steps = 0;
        let result = self.solve_counted(&mut steps);
        self.work.qp_solves += 1;
        self.work.qp_steps += steps;
        self.work.max_qp_steps = self.work.max_qp_steps.max(steps);
        result
    }

    /// [`Qp::solve`], counting its active-set steps in `steps`.
    fn solve_counted(&mut self, steps: &mut u64) -> Result<bool, AllocationError> {
        let n = self.n;
        let feasibility = self.feasibility;
        self.factor()?;
        // x = -H^-1 g, the unconstrained minimum.
        self.x = cholesky_solve(&self.l, &(-self.g), n);
        self.u.fill(0.0);
        self.is_active.fill(false);
        self.r_norm = 1.0;
        let mut iq = 0;

        // Equalities: full steps, never dropped.
        for i in 0..self.me {
            let normal: SVector<f64, NV> = self.eq.column(i).into();
            let violation = self.eq_rhs.at(i, 0) - normal.dot(&self.x);
            *steps += 1;
            self.step_direction(&normal, iq);
            if self.dependent(iq) {
                // In the span of the active equalities: redundant or inconsistent.
                if violation.abs() > feasibility {
                    return Ok(false);
                }
                continue;
            }
            let t = violation / self.z.dot(&normal);
            self.x += self.z * t;
            for k in 0..iq {
                self.u
                    .put(k, 0, self.u.at(k, 0) - (t * self.dual_step.at(k, 0)));
            }
            self.u.put(iq, 0, t);
            self.active.put(iq, 0, Active::Equality(i));
            self.add_constraint(&mut iq);
        }
        let n_eq = iq;

        let max_iterations = 20 * (n + self.mi + 1);
        let mut iterations = 0;
        loop {
            iterations += 1;
            if iterations > max_iterations {
                return Err(AllocationError::Solver {
                    solver: SOLVER,
                    reason: "iteration limit reached",
                });
            }
            // Step 1: the most violated inequality.
            let mut worst: Option<(usize, f64)> = None;
            for i in 0..self.mi {
                let s = self.ineq_dot(i, &self.x) - self.ineq_rhs.at(i, 0);
                self.slack.put(i, 0, s);
                if !self.is_active.at(i, 0) && s < -feasibility && worst.is_none_or(|(_, w)| s < w)
                {
                    worst = Some((i, s));
                }
            }
            let Some((p, _)) = worst else {
                self.n_active = iq;
                return Ok(true);
            };
            let unit = self.ineq_unit.at(p, 0);
            let normal: SVector<f64, NV> = if unit == DENSE {
                self.ineq.column(p).into()
            } else {
                SVector::zeros()
            };
            self.u.put(iq, 0, 0.0);
            // Step 2: move until p is satisfied, dropping constraints that block.
            loop {
                *steps += 1;
                if unit == DENSE {
                    self.step_direction(&normal, iq);
                } else {
                    self.step_direction_unit(unit, iq);
                }
                // Partial (dual) step: the first active inequality whose multiplier
                // reaches zero.
                let mut t1 = f64::INFINITY;
                let mut drop: Option<usize> = None;
                for k in n_eq..iq {
                    if self.dual_step.at(k, 0) > 0.0 {
                        let t = self.u.at(k, 0) / self.dual_step.at(k, 0);
                        if t < t1 {
                            t1 = t;
                            drop = Some(k);
                        }
                    }
                }
                // Full (primal) step.
                let t2 = if self.dependent(iq) {
                    f64::INFINITY
                } else {
                    -self.slack.at(p, 0) / self.ineq_dot(p, &self.z)
                };
                let t = t1.min(t2);
                if t == f64::INFINITY {
                    return Ok(false);
                }
                if t2 < f64::INFINITY {
                    self.x += self.z * t;
                }
                for k in 0..iq {
                    self.u
                        .put(k, 0, self.u.at(k, 0) - (t * self.dual_step.at(k, 0)));
                }
                self.u.put(iq, 0, self.u.at(iq, 0) + (t));
                if t2 <= t1 {
                    self.active.put(iq, 0, Active::Inequality(p));
                    self.is_active.put(p, 0, true);
                    self.add_constraint(&mut iq);
                    break;
                }
                if let Some(k) = drop {
                    self.drop_constraint(k, &mut iq);
                }
                self.slack
                    .put(p, 0, self.ineq_dot(p, &self.x) - self.ineq_rhs.at(p, 0));
            }
        }
    }

    /// The multipliers of the solution in the allocation's terms: `lambda` (force rows,
    /// chaser RTN) and `nu` (charge row), from `H x + g = sum_i u_i n_i` over the active
    /// rows, each normal `n_i` being its row divided by the row's norm.
    pub(crate) fn multipliers(&self) -> (Vector3<f64>, f64) {
        let mut lambda = Vector3::zeros();
        let mut nu = 0.0;
        for slot in 0..self.n_active {
            let (dual, norm) = match self.active.at(slot, 0) {
                Active::Equality(i) => self.eq_dual.get(i),
                Active::Inequality(i) => self.ineq_dual.get(i),
            }
            .copied()
            .unwrap_or((Dual::None, 1.0));
            let m = self.u.at(slot, 0) / norm;
            match dual {
                Dual::Force(axis) => lambda += axis * m,
                Dual::Charge => nu += m,
                Dual::None => {}
            }
        }
        (lambda, nu)
    }

    /// Cholesky factor `H = L L^T` and `J = L^-T`.
    fn factor(&mut self) -> Result<(), AllocationError> {
        let n = self.n;
        // Only the leading n x n blocks are read; L's upper part never.
        self.j.view_mut((0, 0), (n, n)).fill(0.0);
        let diagonal = (0..n).all(|i| (0..i).all(|k| self.h.at(i, k) == 0.0));
        if diagonal {
            self.l.view_mut((0, 0), (n, n)).fill(0.0);
            for i in 0..n {
                let h = self.h.at(i, i);
                if !(h > 0.0) {
                    return Err(AllocationError::Solver {
                        solver: SOLVER,
                        reason: "the Hessian is not positive definite",
                    });
                }
                self.l.put(i, i, crate::math::sqrt(h));
                self.j.put(i, i, 1.0 / self.l.at(i, i));
            }
            return Ok(());
        }
        self.l
            .view_mut((0, 0), (n, n))
            .copy_from(&self.h.view((0, 0), (n, n)));
        if !cholesky_in_place(&mut self.l, n) {
            return Err(AllocationError::Solver {
                solver: SOLVER,
                reason: "the Hessian is not positive definite",
            });
        }
        // Column i of J solves L^T z = e_i (upper triangular).
        for i in 0..n {
            for k in (0..=i).rev() {
                let mut s = if k == i { 1.0 } else { 0.0 };
                for m in k + 1..=i {
                    s -= self.l.at(m, k) * self.j.at(m, i);
                }
                self.j.put(k, i, s / self.l.at(k, k));
            }
        }
        Ok(())
    }

    /// `d = J^T n`, primal step `z = J_2 d_2`, dual step `r = R^-1 d_1` for `iq` active.
    fn step_direction(&mut self, normal: &SVector<f64, NV>, iq: usize) {
        let n = self.n;
        for i in 0..n {
            let mut s = 0.0;
            for k in 0..n {
                s += self.j.at(k, i) * normal.at(k, 0);
            }
            self.d.put(i, 0, s);
        }
        self.steps_from_d(iq);
    }

    /// [`Qp::step_direction`] for the unit normal `e_k`: `d` is row `k` of `J`.
    fn step_direction_unit(&mut self, k: usize, iq: usize) {
        for i in 0..self.n {
            self.d.put(i, 0, self.j.at(k, i));
        }
        self.steps_from_d(iq);
    }

    /// `z` and `r` from `d`.
    fn steps_from_d(&mut self, iq: usize) {
        let n = self.n;
        for i in 0..n {
            let mut s = 0.0;
            for k in iq..n {
                s += self.j.at(i, k) * self.d.at(k, 0);
            }
            self.z.put(i, 0, s);
        }
        for i in (0..iq).rev() {
            let mut s = self.d.at(i, 0);
            for k in i + 1..iq {
                s -= self.r.at(i, k) * self.dual_step.at(k, 0);
            }
            self.dual_step.put(i, 0, s / self.r.at(i, i));
        }
    }

    /// Whether the last normal passed to [`Qp::step_direction`] lies in the span of the
    /// `iq` active normals.
    fn dependent(&self, iq: usize) -> bool {
        let n = self.n;
        let mut outside = 0.0;
        let mut total = 0.0;
        for k in 0..n {
            let dk = self.d.at(k, 0) * self.d.at(k, 0);
            total += dk;
            if k >= iq {
                outside += dk;
            }
        }
        crate::math::sqrt(outside) <= self.dependence * self.r_norm.max(crate::math::sqrt(total))
    }

    /// Adds the constraint whose `d` was last computed: Givens rotations zero `d` below
    /// position `iq`, and `d_1` becomes column `iq` of `R`.
    fn add_constraint(&mut self, iq: &mut usize) {
        let n = self.n;
        for jj in (*iq + 1..n).rev() {
            let (cc, ss) = (self.d.at(jj - 1, 0), self.d.at(jj, 0));
            let h = crate::math::sqrt(cc * cc + ss * ss);
            if h == 0.0 {
                continue;
            }
            self.d.put(jj, 0, 0.0);
            let (mut cc, mut ss) = (cc / h, ss / h);
            if cc < 0.0 {
                cc = -cc;
                ss = -ss;
                self.d.put(jj - 1, 0, -h);
            } else {
                self.d.put(jj - 1, 0, h);
            }
            let xny = ss / (1.0 + cc);
            for k in 0..n {
                let t1 = self.j.at(k, jj - 1);
                let t2 = self.j.at(k, jj);
                let new = t1 * cc + t2 * ss;
                self.j.put(k, jj - 1, new);
                self.j.put(k, jj, xny * (t1 + new) - t2);
            }
        }
        for i in 0..n {
            self.r
                .put(i, *iq, if i <= *iq { self.d.at(i, 0) } else { 0.0 });
        }
        self.r_norm = self.r_norm.max(self.d.at(*iq, 0).abs());
        *iq += 1;
    }

    /// Drops the active constraint in slot `slot` (an inequality) and restores the
    /// triangular `R` with Givens rotations, applied to `J` as well.
    fn drop_constraint(&mut self, slot: usize, iq: &mut usize) {
        let n = self.n;
        if let Active::Inequality(i) = self.active.at(slot, 0) {
            self.is_active.put(i, 0, false);
        }
        // Shift the later slots (and the pending multiplier at iq) down by one.
        for i in slot..*iq {
            self.active.put(i, 0, self.active.at(i + 1, 0));
            self.u.put(i, 0, self.u.at(i + 1, 0));
            for k in 0..n {
                self.r.put(
                    k,
                    i,
                    if i + 1 < *iq {
                        self.r.at(k, i + 1)
                    } else {
                        0.0
                    },
                );
            }
        }
        self.u.put(*iq, 0, 0.0);
        *iq -= 1;
        for jj in slot..*iq {
            let (cc, ss) = (self.r.at(jj, jj), self.r.at(jj + 1, jj));
            let h = crate::math::sqrt(cc * cc + ss * ss);
            if h == 0.0 {
                continue;
            }
            let (mut cc, mut ss) = (cc / h, ss / h);
            self.r.put(jj + 1, jj, 0.0);
            if cc < 0.0 {
                self.r.put(jj, jj, -h);
                cc = -cc;
                ss = -ss;
            } else {
                self.r.put(jj, jj, h);
            }
            let xny = ss / (1.0 + cc);
            for k in jj + 1..*iq {
                let t1 = self.r.at(jj, k);
                let t2 = self.r.at(jj + 1, k);
                let new = t1 * cc + t2 * ss;
                self.r.put(jj, k, new);
                self.r.put(jj + 1, k, xny * (t1 + new) - t2);
            }
            for k in 0..n {
                let t1 = self.j.at(k, jj);
                let t2 = self.j.at(k, jj + 1);
                let new = t1 * cc + t2 * ss;
                self.j.put(k, jj, new);
                self.j.put(k, jj + 1, xny * (new + t1) - t2);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// min 1/2 |x|^2 - x_1 - x_2 s.t. x_1 + x_2 = 1, x_1 >= 0.8: x = (0.8, 0.2).
    #[test]
    fn small_qp() {
        let mut qp = Qp::new(&Tolerances::DEFAULT);
        qp.reset(2);
        qp.h[(0, 0)] = 1.0;
        qp.h[(1, 1)] = 1.0;
        qp.g[0] = -1.0;
        qp.g[1] = -1.0;
        let mut row = SVector::<f64, NV>::zeros();
        row[0] = 1.0;
        row[1] = 1.0;
        assert!(qp.push_eq(&row, 1.0, Dual::Charge));
        qp.push_lower(0, 0.8);
        assert!(qp.solve().unwrap());
        assert!((qp.x[0] - 0.8).abs() < 1e-14 && (qp.x[1] - 0.2).abs() < 1e-14);
    }

    /// x >= 1 and -x >= 0 cannot both hold.
    #[test]
    fn detects_infeasibility() {
        let mut qp = Qp::new(&Tolerances::DEFAULT);
        qp.reset(1);
        qp.h[(0, 0)] = 1.0;
        qp.push_lower(0, 1.0);
        let mut row = SVector::<f64, NV>::zeros();
        row[0] = -1.0;
        qp.push_ineq(&row, 0.0, Dual::None);
        assert!(!qp.solve().unwrap());
    }
}
