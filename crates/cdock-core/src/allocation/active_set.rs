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
//! workspace lives in the allocator (about 34 kB: four 26 x 26 matrices and the
//! constraints), not on the stack; one allocation uses a few kB of stack (about 12 kB in
//! the least-residual path). No heap. Elements of the fixed-size nalgebra matrices are
//! reached through [`super::dense::At`] (no indexing that could panic); loop bounds
//! `n <= NV`, `m <= MI` keep them in range.

use nalgebra::{SMatrix, SVector, Vector3};

use super::dense::At;
use super::problem::{NX, Setup, VcProblem};
use super::search::{at_potential, search};
use super::{Allocation, AllocationError, Allocator, AllocatorConfig, Demand};

/// Most QP variables: the currents and the Coulomb force.
const NV: usize = NX + 1;
/// Most equality constraints: three force rows and the charge balance.
const ME: usize = 4;
/// Most inequality constraints: lower bounds, groups, two Coulomb bounds.
const MI: usize = NV + super::problem::MAX_GROUPS + 2;
/// Active-set slots: at most `NV` active constraints and the one being added.
const NA: usize = NV + 1;
/// Marks an inequality whose normal is stored densely.
const DENSE: usize = usize::MAX;

/// Weight of the current objective against the squared force residual when the force
/// cannot be met (scaled units).
const LEAST_RESIDUAL_WEIGHT: f64 = 1e-8;
/// Proximal weight `rho` of the LP iterations (scaled units).
const PROXIMAL_WEIGHT: f64 = 1e-3;
/// Most proximal iterations of the LP.
const MAX_PROXIMAL_ITERATIONS: usize = 50;
/// Proximal iterations stop when no scaled current moves by more than this (the last,
/// unit-weight step then removes what is left).
const PROXIMAL_TOLERANCE: f64 = 1e-10;
/// A constraint is violated below this slack (scaled units, unit-length rows).
const FEASIBILITY_TOLERANCE: f64 = 1e-11;
/// A new constraint normal is linearly dependent on the active ones when its component
/// outside their span is below this fraction of its size.
const DEPENDENCE_TOLERANCE: f64 = 1e-12;
/// A row shorter than this is treated as zero.
const ZERO_ROW: f64 = 1e-14;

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
struct Qp {
    n: usize,
    me: usize,
    mi: usize,
    h: SMatrix<f64, NV, NV>,
    g: SVector<f64, NV>,
    eq: SMatrix<f64, NV, ME>,
    eq_rhs: SVector<f64, ME>,
    ineq: SMatrix<f64, NV, MI>,
    ineq_rhs: SVector<f64, MI>,
    /// For a bound `x_k >= rhs`, `k` (its normal is the unit vector, not stored in
    /// `ineq`); `DENSE` otherwise.
    ineq_unit: SVector<usize, MI>,
    // Workspace.
    x: SVector<f64, NV>,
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
}

impl Qp {
    fn new() -> Self {
        Self {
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
        }
    }

    /// Clears the problem for `n` variables (constraint columns are overwritten whole
    /// when pushed; only the used block of `H` needs clearing).
    fn reset(&mut self, n: usize) {
        self.n = n;
        self.me = 0;
        self.mi = 0;
        self.h.view_mut((0, 0), (n, n)).fill(0.0);
        self.g.fill(0.0);
    }

    /// Adds `row^T x = rhs` (normalised). `Ok(false)`: a zero row with non-zero `rhs`,
    /// i.e. an inconsistent constraint.
    fn push_eq(&mut self, row: &SVector<f64, NV>, rhs: f64) -> bool {
        let norm = row.norm();
        if norm <= ZERO_ROW {
            return rhs.abs() <= FEASIBILITY_TOLERANCE;
        }
        if self.me < ME {
            self.eq.set_column(self.me, &(row / norm));
            self.eq_rhs.put(self.me, 0, rhs / norm);
            self.me += 1;
        }
        true
    }

    /// Adds `row^T x >= rhs` (normalised). `Ok(false)`: a zero row that can never hold.
    fn push_ineq(&mut self, row: &SVector<f64, NV>, rhs: f64) -> bool {
        let norm = row.norm();
        if norm <= ZERO_ROW {
            return rhs <= FEASIBILITY_TOLERANCE;
        }
        if self.mi < MI {
            self.ineq.set_column(self.mi, &(row / norm));
            self.ineq_rhs.put(self.mi, 0, rhs / norm);
            self.ineq_unit.put(self.mi, 0, DENSE);
            self.mi += 1;
        }
        true
    }

    /// Adds the lower bound `x_k >= lo`.
    fn push_lower(&mut self, k: usize, lo: f64) {
        if self.mi < MI {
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
    fn solve(&mut self) -> Result<bool, AllocationError> {
        let n = self.n;
        self.factor()?;
        // x = -H^-1 g, the unconstrained minimum.
        for i in 0..n {
            let mut s = -self.g.at(i, 0);
            for k in 0..i {
                s -= self.l.at(i, k) * self.x.at(k, 0);
            }
            self.x.put(i, 0, s / self.l.at(i, i));
        }
        for i in (0..n).rev() {
            let mut s = self.x.at(i, 0);
            for k in i + 1..n {
                s -= self.l.at(k, i) * self.x.at(k, 0);
            }
            self.x.put(i, 0, s / self.l.at(i, i));
        }
        for i in n..NV {
            self.x.put(i, 0, 0.0);
        }
        self.u.fill(0.0);
        self.is_active.fill(false);
        self.r_norm = 1.0;
        let mut iq = 0;

        // Equalities: full steps, never dropped.
        for i in 0..self.me {
            let normal: SVector<f64, NV> = self.eq.column(i).into();
            let violation = self.eq_rhs.at(i, 0) - normal.dot(&self.x);
            self.step_direction(&normal, iq);
            if self.dependent(iq) {
                // In the span of the active equalities: redundant or inconsistent.
                if violation.abs() > FEASIBILITY_TOLERANCE {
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
                if !self.is_active.at(i, 0)
                    && s < -FEASIBILITY_TOLERANCE
                    && worst.is_none_or(|(_, w)| s < w)
                {
                    worst = Some((i, s));
                }
            }
            let Some((p, _)) = worst else {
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
        for i in 0..n {
            for k in 0..=i {
                let mut s = self.h.at(i, k);
                for m in 0..k {
                    s -= self.l.at(i, m) * self.l.at(k, m);
                }
                if i == k {
                    if !(s > 0.0) {
                        return Err(AllocationError::Solver {
                            solver: SOLVER,
                            reason: "the Hessian is not positive definite",
                        });
                    }
                    self.l.put(i, i, crate::math::sqrt(s));
                } else {
                    self.l.put(i, k, s / self.l.at(k, k));
                }
            }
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
        crate::math::sqrt(outside)
            <= DEPENDENCE_TOLERANCE * self.r_norm.max(crate::math::sqrt(total))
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

/// Two unit vectors completing `u` to an orthonormal basis.
fn normal_basis(u: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let seed = if u.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let e1 = (seed - u * seed.dot(u)).normalize();
    (e1, u.cross(&e1))
}

/// Row `k` of the thrust matrix projected on `axis`, padded to the QP size.
fn projected_row(p: &VcProblem, axis: &Vector3<f64>) -> SVector<f64, NV> {
    let mut row = SVector::<f64, NV>::zeros();
    for k in 0..p.n {
        row.put(k, 0, p.thrust.column(k).dot(axis));
    }
    row
}

/// The no_std allocator: shared `V_c` search, Goldfarb-Idnani QP at fixed `V_c`.
#[derive(Debug, Clone)]
pub struct ActiveSetAllocator {
    config: AllocatorConfig,
    qp: Qp,
}

impl ActiveSetAllocator {
    /// An allocator for a configuration (validated here).
    ///
    /// # Errors
    /// As [`AllocatorConfig::validate`].
    pub fn try_new(config: AllocatorConfig) -> Result<Self, AllocationError> {
        config.validate()?;
        Ok(Self {
            config,
            qp: Qp::new(),
        })
    }

    /// The allocation at fixed `V_c`: `None` where the charge cannot be balanced.
    fn solve_at(
        qp: &mut Qp,
        setup: &Setup<'_>,
        vc: f64,
    ) -> Result<Option<Allocation>, AllocationError> {
        let p = VcProblem::new(setup, vc)?;
        if !p.charge_feasible {
            return Ok(None);
        }
        let (x, coulomb, met) = match meet_force(qp, &p)? {
            Some((x, coulomb)) => (x, coulomb, true),
            None => match least_residual(qp, &p)? {
                Some((x, coulomb)) => (x, coulomb, false),
                None => return Ok(None),
            },
        };
        p.allocation(setup, &x, coulomb, met).map(Some)
    }
}

impl Allocator for ActiveSetAllocator {
    fn allocate(&mut self, demand: &Demand) -> Result<Allocation, AllocationError> {
        let config = self.config;
        let setup = Setup::new(&config, demand)?;
        let qp = &mut self.qp;
        search(&setup, |vc| Self::solve_at(qp, &setup, vc))
    }

    fn allocate_at(&mut self, demand: &Demand, vc: f64) -> Result<Allocation, AllocationError> {
        let config = self.config;
        let setup = Setup::new(&config, demand)?;
        let qp = &mut self.qp;
        at_potential(&setup, vc, |v| Self::solve_at(qp, &setup, v))
    }

    fn config(&self) -> &AllocatorConfig {
        &self.config
    }
}

/// The currents (padded to `NX`) and the Coulomb force (units of `F_s`).
type Point = (SVector<f64, NX>, f64);

fn currents_of(x: &SVector<f64, NV>) -> SVector<f64, NX> {
    x.fixed_rows::<NX>(0).into()
}

/// Step 1 of the module docs: the least-cost currents that meet the force exactly, or
/// `None` if no currents within the limits do.
fn meet_force(qp: &mut Qp, p: &VcProblem) -> Result<Option<Point>, AllocationError> {
    let is_lp = p.hess.iter().take(p.n).all(|&h| h == 0.0);
    let x = if is_lp {
        // Proximal point: small steps reach an LP optimum (in practice in one or two
        // iterations, since a small weight is an exact regularisation); a last step with
        // a unit weight from there recovers full accuracy (the small weight scales the
        // unconstrained minimum up by 1/rho).
        let mut center = SVector::<f64, NV>::zeros();
        for _ in 0..MAX_PROXIMAL_ITERATIONS {
            if !solve_meet(qp, p, Some((PROXIMAL_WEIGHT, &center)))? {
                return Ok(None);
            }
            let moved = (qp.x - center).amax();
            center = qp.x;
            if moved <= PROXIMAL_TOLERANCE {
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
            consistent &= qp.push_eq(&projected_row(p, axis), *f);
        }
    } else {
        let (e1, e2) = normal_basis(&u);
        consistent &= qp.push_eq(&projected_row(p, &e1), p.force.dot(&e1));
        consistent &= qp.push_eq(&projected_row(p, &e2), p.force.dot(&e2));
        let along_u = projected_row(p, &u);
        let f_u = p.force.dot(&u);
        // f_lo <= F_u - u^T T x <= f_hi
        consistent &= qp.push_ineq(&along_u, f_u - p.coulomb_hi);
        consistent &= qp.push_ineq(&(-along_u), p.coulomb_lo - f_u);
    }
    push_charge_and_bounds(qp, p);
    Ok(consistent && qp.solve()?)
}

/// Step 2 of the module docs: the least force residual, then the least current.
fn least_residual(qp: &mut Qp, p: &VcProblem) -> Result<Option<Point>, AllocationError> {
    let n = p.n;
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
    qp.h = m.transpose() * m;
    qp.g = -(m.transpose() * target);
    for k in 0..n {
        let (h, l) = if p.hess.at(k, 0) > 0.0 {
            (p.hess.at(k, 0), 0.0)
        } else {
            (1.0, p.lin.at(k, 0))
        };
        qp.h.put(k, k, qp.h.at(k, k) + (LEAST_RESIDUAL_WEIGHT * h));
        qp.g.put(k, 0, qp.g.at(k, 0) + (LEAST_RESIDUAL_WEIGHT * l));
    }
    if free_coulomb {
        qp.h.put(n, n, qp.h.at(n, n) + (LEAST_RESIDUAL_WEIGHT));
        qp.push_lower(n, p.coulomb_lo);
        let mut row = SVector::<f64, NV>::zeros();
        row.put(n, 0, -1.0);
        qp.push_ineq(&row, -p.coulomb_hi);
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
    p.polish(&mut x, &mut coulomb, false);
    Ok(Some((x, coulomb)))
}

/// The charge balance, `x >= 0` and the group limits, for the current variables.
fn push_charge_and_bounds(qp: &mut Qp, p: &VcProblem) {
    let n = p.n;
    let mut charge = SVector::<f64, NV>::zeros();
    for k in 0..n {
        charge.put(k, 0, p.charge.at(k, 0));
    }
    qp.push_eq(&charge, p.charge_target);
    for k in 0..n {
        qp.push_lower(k, 0.0);
    }
    for g in p.groups() {
        let mut row = SVector::<f64, NV>::zeros();
        row.put(g.first, 0, -1.0);
        if let Some(second) = g.second {
            row.put(second, 0, -1.0);
        }
        qp.push_ineq(&row, -1.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// min 1/2 |x|^2 - x_1 - x_2 s.t. x_1 + x_2 = 1, x_1 >= 0.8: x = (0.8, 0.2).
    #[test]
    fn small_qp() {
        let mut qp = Qp::new();
        qp.reset(2);
        qp.h[(0, 0)] = 1.0;
        qp.h[(1, 1)] = 1.0;
        qp.g[0] = -1.0;
        qp.g[1] = -1.0;
        let mut row = SVector::<f64, NV>::zeros();
        row[0] = 1.0;
        row[1] = 1.0;
        assert!(qp.push_eq(&row, 1.0));
        qp.push_lower(0, 0.8);
        assert!(qp.solve().unwrap());
        assert!((qp.x[0] - 0.8).abs() < 1e-14 && (qp.x[1] - 0.2).abs() < 1e-14);
    }

    /// x >= 1 and -x >= 0 cannot both hold.
    #[test]
    fn detects_infeasibility() {
        let mut qp = Qp::new();
        qp.reset(1);
        qp.h[(0, 0)] = 1.0;
        qp.push_lower(0, 1.0);
        let mut row = SVector::<f64, NV>::zeros();
        row[0] = -1.0;
        qp.push_ineq(&row, 0.0);
        assert!(!qp.solve().unwrap());
    }
}
