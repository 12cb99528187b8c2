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
//!
//! Memory (the allocator keeps one [`Qp`] in its workspace; issue 23 item 4): the
//! Hessian, its Cholesky factor `L` and the Goldfarb-Idnani matrix `J` share one `NV x NV`
//! matrix ([`Qp::h`]: `H` as given, `L` in its lower triangle after the factorisation,
//! `J` from the first step on; `L`'s diagonal is kept apart while `J` is formed), only
//! the inequalities with a dense normal store it (bounds `x_k >= lo` are unit normals),
//! and `R` (upper triangular, one subdiagonal while a constraint is dropped) is stored
//! packed by columns. Every entry is computed by the same operations in the same order as
//! with separate full matrices: only where the numbers live changed.

use nalgebra::{ArrayStorage, SMatrix, SVector, Vector3};

use super::AllocationError;
use super::dense::{At, cholesky_in_place, cholesky_solve, column};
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
/// Most inequalities with a dense normal: one per group and the two Coulomb bounds (the
/// others are the lower bounds, unit normals).
pub(crate) const MD: usize = MAX_GROUPS + 2;
/// Entries of `R` stored packed: column `k` holds rows `0..=k+1` (upper triangle and one
/// subdiagonal).
const NR: usize = NV * (NV + 3) / 2;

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

/// The normal of an inequality row: the unit vector `e_k` of a bound `x_k >= rhs`, or
/// column `c` of the dense normals.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Normal {
    Unit(usize),
    Dense(usize),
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
    /// Inequalities with a dense normal (columns of `ineq`).
    n_dense: usize,
    /// The Hessian `H` (leading `n x n` block, symmetric) as the caller sets it; the
    /// solve factors it in place and then keeps `J` here (module docs).
    pub h: SMatrix<f64, NV, NV>,
    pub g: SVector<f64, NV>,
    eq: SMatrix<f64, NV, ME>,
    eq_rhs: SVector<f64, ME>,
    /// The dense inequality normals.
    ineq: SMatrix<f64, NV, MD>,
    ineq_rhs: SVector<f64, MI>,
    /// The normal of each inequality row.
    ineq_normal: [Normal; MI],
    /// What the multiplier of each equality row stands for, and the row's norm before
    /// normalisation.
    eq_dual: [(Dual, f64); ME],
    /// The same for the dense inequality rows (a bound's is `(Dual::None, 1.0)`).
    ineq_dual: [(Dual, f64); MD],
    /// Active constraints at the solution (slots `0..n_active` of `active` and `u`).
    n_active: usize,
    // Workspace.
    pub x: SVector<f64, NV>,
    /// The diagonal of the Cholesky factor `L`, kept while `J` overwrites it.
    l_diag: SVector<f64, NV>,
    /// `R` packed by columns (`r_at`, `r_put`).
    r: [f64; NR],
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
        let mut qp = Self::BLANK;
        qp.set_tolerances(tolerances);
        qp
    }

    /// An empty QP without tolerances (all zero: [`Qp::set_tolerances`] before use), as a
    /// constant, so that a workspace can be set up in place (written from this constant,
    /// not built on the stack).
    pub(crate) const BLANK: Self = Self {
        feasibility: 0.0,
        dependence: 0.0,
        zero_row: 0.0,
        n: 0,
        me: 0,
        mi: 0,
        n_dense: 0,
        h: SMatrix::from_array_storage(ArrayStorage([[0.0; NV]; NV])),
        g: SVector::from_array_storage(ArrayStorage([[0.0; NV]; 1])),
        eq: SMatrix::from_array_storage(ArrayStorage([[0.0; NV]; ME])),
        eq_rhs: SVector::from_array_storage(ArrayStorage([[0.0; ME]; 1])),
        ineq: SMatrix::from_array_storage(ArrayStorage([[0.0; NV]; MD])),
        ineq_rhs: SVector::from_array_storage(ArrayStorage([[0.0; MI]; 1])),
        ineq_normal: [Normal::Unit(0); MI],
        x: SVector::from_array_storage(ArrayStorage([[0.0; NV]; 1])),
        l_diag: SVector::from_array_storage(ArrayStorage([[0.0; NV]; 1])),
        r: [0.0; NR],
        d: SVector::from_array_storage(ArrayStorage([[0.0; NV]; 1])),
        z: SVector::from_array_storage(ArrayStorage([[0.0; NV]; 1])),
        dual_step: SVector::from_array_storage(ArrayStorage([[0.0; NV]; 1])),
        u: SVector::from_array_storage(ArrayStorage([[0.0; NA]; 1])),
        active: SVector::from_array_storage(ArrayStorage([[Active::Equality(0); NA]; 1])),
        is_active: SVector::from_array_storage(ArrayStorage([[false; MI]; 1])),
        slack: SVector::from_array_storage(ArrayStorage([[0.0; MI]; 1])),
        r_norm: 1.0,
        eq_dual: [(Dual::None, 1.0); ME],
        ineq_dual: [(Dual::None, 1.0); MD],
        n_active: 0,
        work: SolverWork::ZERO,
    };

    /// Takes the tolerances `tolerances` gives the QP.
    pub(crate) fn set_tolerances(&mut self, tolerances: &Tolerances) {
        self.feasibility = tolerances.qp_feasibility;
        self.dependence = tolerances.qp_dependence;
        self.zero_row = tolerances.qp_zero_row;
    }

    /// Element `(i, k)` of `R` (zero below the subdiagonal).
    #[inline]
    fn r_at(&self, i: usize, k: usize) -> f64 {
        if i > k + 1 {
            return 0.0;
        }
        self.r.get(k * (k + 3) / 2 + i).copied().unwrap_or_default()
    }

    /// Sets element `(i, k)` of `R`; below the subdiagonal only zeros are written, and
    /// they are not stored.
    #[inline]
    fn r_put(&mut self, i: usize, k: usize, value: f64) {
        if i > k + 1 {
            return;
        }
        if let Some(entry) = self.r.get_mut(k * (k + 3) / 2 + i) {
            *entry = value;
        }
    }

    /// Clears the problem for `n` variables (constraint columns are overwritten whole
    /// when pushed; only the used block of `H` needs clearing).
    pub(crate) fn reset(&mut self, n: usize) {
        self.n = n;
        self.me = 0;
        self.mi = 0;
        self.n_dense = 0;
        // At most NV by construction; the `min` lets the optimiser drop the view's checks.
        let n = n.min(NV);
        self.h.view_mut((0, 0), (n, n)).fill(0.0);
        self.g.fill(0.0);
    }

    /// Adds `row^T x = rhs` (normalised). `Ok(false)`: a zero row with non-zero `rhs`,
    /// i.e. an inconsistent constraint.
    ///
    /// Out of line (as the optimiser chose before): inlined into `solve_meet`, its
    /// normalised row would add 472 B to the deepest stack.
    #[inline(never)]
    pub(crate) fn push_eq(&mut self, row: &SVector<f64, NV>, rhs: f64, dual: Dual) -> bool {
        let norm = row.norm();
        if norm <= self.zero_row {
            return rhs.abs() <= self.feasibility;
        }
        let me = self.me;
        if me < ME {
            if let Some(slot) = self.eq_dual.get_mut(me) {
                *slot = (dual, norm);
            }
            self.eq.set_column(me, &(row / norm));
            self.eq_rhs.put(me, 0, rhs / norm);
            self.me = me + 1;
        }
        true
    }

    /// Adds `row^T x >= rhs` (normalised). `Ok(false)`: a zero row that can never hold.
    pub(crate) fn push_ineq(&mut self, row: &SVector<f64, NV>, rhs: f64, dual: Dual) -> bool {
        let norm = row.norm();
        if norm <= self.zero_row {
            return rhs <= self.feasibility;
        }
        if self.mi < MI && self.n_dense < MD {
            let c = self.n_dense;
            if let Some(slot) = self.ineq_dual.get_mut(c) {
                *slot = (dual, norm);
            }
            self.ineq.set_column(c, &(row / norm));
            self.ineq_rhs.put(self.mi, 0, rhs / norm);
            if let Some(slot) = self.ineq_normal.get_mut(self.mi) {
                *slot = Normal::Dense(c);
            }
            self.n_dense += 1;
            self.mi += 1;
        }
        true
    }

    /// Adds the lower bound `x_k >= lo`.
    pub(crate) fn push_lower(&mut self, k: usize, lo: f64) {
        if self.mi < MI {
            self.ineq_rhs.put(self.mi, 0, lo);
            if let Some(slot) = self.ineq_normal.get_mut(self.mi) {
                *slot = Normal::Unit(k);
            }
            self.mi += 1;
        }
    }

    /// `a_i^T v` for inequality `i`.
    fn ineq_dot(&self, i: usize, v: &SVector<f64, NV>) -> f64 {
        match self.normal(i) {
            // At most NV by construction; the `min` lets the optimiser drop the views'
            // checks. `c < MD` (`push_ineq`); a column out of range would count as zero.
            Normal::Dense(c) => {
                let n = self.n.min(NV);
                self.ineq
                    .column_iter()
                    .nth(c)
                    .map_or(0.0, |col| col.rows(0, n).dot(&v.rows(0, n)))
            }
            Normal::Unit(k) => v.at(k, 0),
        }
    }

    /// The normal of inequality `i`.
    fn normal(&self, i: usize) -> Normal {
        self.ineq_normal.get(i).copied().unwrap_or(Normal::Unit(0))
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
        let diagonal = self.factor()?;
        // x = -H^-1 g, the unconstrained minimum.
        self.x = cholesky_solve(&self.h, &(-self.g), n);
        self.form_j(diagonal);
        self.u.fill(0.0);
        self.is_active.fill(false);
        self.r_norm = 1.0;
        let mut iq = 0;

        // Equalities: full steps, never dropped.
        // At most ME by construction (`push_eq`); the `min` lets the optimiser drop the
        // column checks.
        for i in 0..self.me.min(ME) {
            let normal = column(&self.eq, i);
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
            let row = self.normal(p);
            let normal: SVector<f64, NV> = match row {
                Normal::Dense(c) => column(&self.ineq, c),
                Normal::Unit(_) => SVector::zeros(),
            };
            self.u.put(iq, 0, 0.0);
            // Step 2: move until p is satisfied, dropping constraints that block.
            loop {
                *steps += 1;
                match row {
                    Normal::Dense(_) => self.step_direction(&normal, iq),
                    Normal::Unit(k) => self.step_direction_unit(k, iq),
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
                Active::Inequality(i) => match self.normal(i) {
                    Normal::Dense(c) => self.ineq_dual.get(c),
                    Normal::Unit(_) => None,
                },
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

    /// Cholesky factor `H = L L^T`, in place (`L` in the lower triangle of `h`, its
    /// upper triangle left as it was); `L`'s diagonal also in `l_diag`. A diagonal `H`
    /// gives the diagonal `L` with exact zeros below the diagonal. `Ok(true)` for a
    /// diagonal `H`.
    fn factor(&mut self) -> Result<bool, AllocationError> {
        let n = self.n;
        // Only the leading n x n block is read; L's upper part never.
        let diagonal = (0..n).all(|i| (0..i).all(|k| self.h.at(i, k) == 0.0));
        if diagonal {
            for i in 0..n {
                let h = self.h.at(i, i);
                if !(h > 0.0) {
                    return Err(AllocationError::Solver {
                        solver: SOLVER,
                        reason: "the Hessian is not positive definite",
                    });
                }
                for k in i + 1..n {
                    self.h.put(k, i, 0.0);
                }
                self.h.put(i, i, crate::math::sqrt(h));
            }
        } else if !cholesky_in_place(&mut self.h, n) {
            return Err(AllocationError::Solver {
                solver: SOLVER,
                reason: "the Hessian is not positive definite",
            });
        }
        for i in 0..n {
            self.l_diag.put(i, 0, self.h.at(i, i));
        }
        Ok(diagonal)
    }

    /// `J = L^-T` over the factor in `h` (upper triangular, written over `L`'s upper
    /// triangle and diagonal, from `L`'s strictly lower triangle and `l_diag`), then the
    /// lower triangle cleared: `h` holds `J` from here on. For a `diagonal` factor, the
    /// diagonal `J` directly.
    fn form_j(&mut self, diagonal: bool) {
        // At most NV by construction; the `min` lets the optimiser drop the views' checks.
        let n = self.n.min(NV);
        if diagonal {
            self.h.view_mut((0, 0), (n, n)).fill(0.0);
            for i in 0..n {
                self.h.put(i, i, 1.0 / self.l_diag.at(i, 0));
            }
            return;
        }
        // Column i of J solves L^T z = e_i (upper triangular). It reads L(m, k), m > k,
        // and J(m, i), m <= i: entries column i has already written.
        for i in 0..n {
            for k in (0..=i).rev() {
                let mut s = if k == i { 1.0 } else { 0.0 };
                for m in k + 1..=i {
                    s -= self.h.at(m, k) * self.h.at(m, i);
                }
                self.h.put(k, i, s / self.l_diag.at(k, 0));
            }
        }
        for i in 0..n {
            for k in i + 1..n {
                self.h.put(k, i, 0.0);
            }
        }
    }

    /// `d = J^T n`, primal step `z = J_2 d_2`, dual step `r = R^-1 d_1` for `iq` active.
    fn step_direction(&mut self, normal: &SVector<f64, NV>, iq: usize) {
        let n = self.n;
        for i in 0..n {
            let mut s = 0.0;
            for k in 0..n {
                s += self.h.at(k, i) * normal.at(k, 0);
            }
            self.d.put(i, 0, s);
        }
        self.steps_from_d(iq);
    }

    /// [`Qp::step_direction`] for the unit normal `e_k`: `d` is row `k` of `J`.
    fn step_direction_unit(&mut self, k: usize, iq: usize) {
        for i in 0..self.n {
            self.d.put(i, 0, self.h.at(k, i));
        }
        self.steps_from_d(iq);
    }

    /// `z` and `r` from `d`.
    fn steps_from_d(&mut self, iq: usize) {
        let n = self.n;
        for i in 0..n {
            let mut s = 0.0;
            for k in iq..n {
                s += self.h.at(i, k) * self.d.at(k, 0);
            }
            self.z.put(i, 0, s);
        }
        for i in (0..iq).rev() {
            let mut s = self.d.at(i, 0);
            for k in i + 1..iq {
                s -= self.r_at(i, k) * self.dual_step.at(k, 0);
            }
            self.dual_step.put(i, 0, s / self.r_at(i, i));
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
                let t1 = self.h.at(k, jj - 1);
                let t2 = self.h.at(k, jj);
                let new = t1 * cc + t2 * ss;
                self.h.put(k, jj - 1, new);
                self.h.put(k, jj, xny * (t1 + new) - t2);
            }
        }
        for i in 0..n {
            self.r_put(i, *iq, if i <= *iq { self.d.at(i, 0) } else { 0.0 });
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
                self.r_put(
                    k,
                    i,
                    if i + 1 < *iq {
                        self.r_at(k, i + 1)
                    } else {
                        0.0
                    },
                );
            }
        }
        self.u.put(*iq, 0, 0.0);
        *iq -= 1;
        for jj in slot..*iq {
            let (cc, ss) = (self.r_at(jj, jj), self.r_at(jj + 1, jj));
            let h = crate::math::sqrt(cc * cc + ss * ss);
            if h == 0.0 {
                continue;
            }
            let (mut cc, mut ss) = (cc / h, ss / h);
            self.r_put(jj + 1, jj, 0.0);
            if cc < 0.0 {
                self.r_put(jj, jj, -h);
                cc = -cc;
                ss = -ss;
            } else {
                self.r_put(jj, jj, h);
            }
            let xny = ss / (1.0 + cc);
            for k in jj + 1..*iq {
                let t1 = self.r_at(jj, k);
                let t2 = self.r_at(jj + 1, k);
                let new = t1 * cc + t2 * ss;
                self.r_put(jj, k, new);
                self.r_put(jj + 1, k, xny * (t1 + new) - t2);
            }
            for k in 0..n {
                let t1 = self.h.at(k, jj);
                let t2 = self.h.at(k, jj + 1);
                let new = t1 * cc + t2 * ss;
                self.h.put(k, jj, new);
                self.h.put(k, jj + 1, xny * (new + t1) - t2);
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
