//! The reference allocator (feature `clarabel`): the scaled fixed-`V_c` problem of
//! [`super::problem`] handed to the clarabel interior-point conic solver, for any layout,
//! inside the shared `V_c` search. The only file that touches clarabel.
//!
//! Variables `z = (x, f_c)` (currents in units of their maxima, Coulomb force along `u`
//! in units of `F_s`; `f_c` is left out when it is fixed), all of order one: docs/model.md
//! section 10 warns that the unscaled problem comes back "Solved" far from the optimum.
//!
//! 1. **Meet the force**: the QP `min 1/2 x^T diag(h) x + l^T x` with the force and charge
//!    rows in a zero cone and the bounds in a non-negative cone.
//! 2. If clarabel proves it primal infeasible: **least residual**, the SOCP `min t` with
//!    `(t, F - T x - u f_c)` in a second-order cone; then **least current** as the
//!    refinement `min cost + lambda t` (`lambda = 1e4`; the norm, not its square, is an
//!    exact penalty, so `t` exceeds the least residual `t*` only by about
//!    `t* (|grad cost| / lambda)^2 / 2`). The refinement is kept if it comes back
//!    `Solved` with `t <= t* (1 + 1e-7)`; otherwise the least-residual solution stands
//!    (it meets the first criterion exactly; a larger `lambda`, or minimising the cost
//!    within `t <= t* (1 + eps)`, makes clarabel stop at "AlmostSolved": the feasible set
//!    is then a thin cap of the achievable set).
//!
//! The interior point's equality residuals (about its tolerance) are removed by a
//! least-norm correction of the interior variables (`VcProblem::polish`); where nothing
//! free is left to close the force balance (a just-reachable demand), the allocation is
//! reported infeasible with the residual that remains.
//!
//! No solution is used unless clarabel reports it `Solved`: steps 2a and 2b both failing
//! is an error (either alone stands in for the other); step 1 proving infeasibility, or stalling (a marginally reachable force can
//! end in `NumericalError` or `MaxIterations`), hands over to step 2, which is strictly
//! feasible and decides (met when `t* <= 1e-9`, scaled); a failed refinement 2b leaves
//! the 2a solution.

use ::clarabel::algebra::CscMatrix;
use ::clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::{SVector, Vector3};

use super::bound::{Cut, CutKind};
use super::dense::At;
use super::driver::CertifiedAllocator;
use super::problem::{NX, VcProblem};
use super::settings::Tolerances;
use super::setup::Setup;
use super::traits::{Candidate, VcSolver};
use super::{Allocation, AllocationError, AllocationStatus, AllocatorConfig, Objective};

/// The reference allocator: the certified `V_c` search (always cold) over clarabel at
/// fixed `V_c` ([`ClarabelSolver`]).
pub type ClarabelAllocator = CertifiedAllocator<ClarabelSolver>;

const SOLVER: &str = "clarabel";

/// Rows `a^T z (op) b` of one cone block.
#[derive(Debug, Default)]
struct Block {
    rows: Vec<(Vec<f64>, f64)>,
}

impl Block {
    fn push(&mut self, row: Vec<f64>, rhs: f64) {
        self.rows.push((row, rhs));
    }
}

/// Most clarabel solvers kept for data updates (one per sparsity pattern met).
const MAX_CACHED_SOLVERS: usize = 8;

/// A problem's sparsity pattern: `A`'s and `P`'s column pointers and row indices, and
/// the cones (kind, size).
#[derive(Debug, Clone, PartialEq, Eq)]
struct Pattern {
    a: (Vec<usize>, Vec<usize>),
    p: (Vec<usize>, Vec<usize>),
    cones: Vec<(u8, usize)>,
}

/// A solver set up once, re-solved with new values on the same sparsity pattern.
struct CachedSolver {
    pattern: Pattern,
    solver: DefaultSolver<f64>,
}

/// The fixed-`V_c` solver of [`ClarabelAllocator`] (module docs). Its clarabel solvers are
/// set up once per sparsity pattern and then re-solved through clarabel's data updates
/// (`update_P`, `update_q`, `update_A`, `update_b`), not rebuilt per `V_c`.
pub struct ClarabelSolver {
    settings: DefaultSettings<f64>,
    solvers: Vec<CachedSolver>,
}

impl Clone for ClarabelSolver {
    /// A copy with the same settings and no solvers set up yet.
    fn clone(&self) -> Self {
        Self {
            settings: self.settings.clone(),
            solvers: Vec::new(),
        }
    }
}

impl core::fmt::Debug for ClarabelSolver {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("ClarabelSolver")
            .field("cached_solvers", &self.solvers.len())
            .finish()
    }
}

impl VcSolver for ClarabelSolver {
    /// Clarabel's settings from the configuration's tolerances.
    ///
    /// # Errors
    /// [`AllocationError::Solver`] if clarabel rejects its settings.
    fn new(config: &AllocatorConfig) -> Result<Self, AllocationError> {
        let tolerances = &config.tolerances;
        let tolerance = tolerances.clarabel_tolerance;
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(tolerances.clarabel_max_iterations)
            .tol_gap_abs(tolerance)
            .tol_gap_rel(tolerance)
            .tol_feas(tolerance)
            .tol_infeas_abs(tolerance)
            .tol_infeas_rel(tolerance)
            // Data updates need the problem as given: no presolve, no dropped zeros (chordal
            // decomposition applies to semidefinite cones only).
            .presolve_enable(false)
            .input_sparse_dropzeros(false)
            .build()
            .map_err(|_| AllocationError::Solver {
                solver: SOLVER,
                reason: "settings rejected",
            })?;
        Ok(Self {
            settings,
            solvers: Vec::new(),
        })
    }

    fn solve(
        &mut self,
        setup: &Setup<'_>,
        p: &VcProblem,
    ) -> Result<Option<Candidate>, AllocationError> {
        self.solve_at(setup, p)
    }

    /// Never: the reference searches every demand cold.
    fn warm_starts(&self) -> bool {
        false
    }
}

impl ClarabelSolver {
    /// The allocation at fixed `V_c`: `None` where the charge cannot be balanced.
    fn solve_at(
        &mut self,
        setup: &Setup<'_>,
        p: &VcProblem,
    ) -> Result<Option<Candidate>, AllocationError> {
        let p = *p;
        let layout = Layout::of(&p);
        let nz = layout.nz;
        let cost_p: Vec<f64> = (0..nz)
            .map(|k| if k < p.n { p.hess.at(k, 0) } else { 0.0 })
            .collect();
        let cost_q: Vec<f64> = (0..nz)
            .map(|k| if k < p.n { p.lin.at(k, 0) } else { 0.0 })
            .collect();
        let bounds = layout.bounds(&p, nz);

        // Step 1: meet the force.
        let mut zero = layout.charge(&p, nz);
        for (row, rhs) in layout.force_rows(&p, nz) {
            zero.push(row, rhs);
        }
        let tolerances = &setup.config.tolerances;
        let (status, z, duals) = self.run(&cost_p, &cost_q, &zero, &bounds, None)?;
        let proved_infeasible = match status {
            SolverStatus::Solved => {
                // Clarabel's duals y satisfy P z + q + A^T y = 0: the rows' multipliers
                // in the allocation's sign convention are -y (charge first, then force).
                let dual = |i: usize| -duals.get(i).copied().unwrap_or(0.0);
                let cut = Cut {
                    lambda: nalgebra::Vector3::new(dual(1), dual(2), dual(3)),
                    nu: dual(0),
                    kind: CutKind::Meet,
                };
                let allocation = layout.allocation(&p, setup, &z, true, tolerances)?;
                let mut x = SVector::<f64, NX>::zeros();
                for (k, v) in z.iter().take(p.n).enumerate() {
                    x.put(k, 0, *v);
                }
                let value = p.cost(&x);
                // The polish may find the force not met after all: then it ranks below
                // every candidate of its kind.
                let met = allocation.status == AllocationStatus::Feasible;
                return Ok(Some(if met {
                    Candidate::meeting(allocation, value, Some(cut))
                } else {
                    Candidate {
                        allocation,
                        met,
                        value: f64::INFINITY,
                        cut: None,
                    }
                }));
            }
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => true,
            // Marginal problems (the force just reachable) can stall the QP; step 2 is
            // strictly feasible and decides.
            _ => false,
        };

        // Step 2: min cost + lambda t with (t, F - T x - u f_c) in a second-order cone.
        let zero = layout.charge(&p, nz + 1);
        let bounds_t = layout.bounds(&p, nz + 1);
        let mut cone = Block::default();
        let mut t_row = vec![0.0; nz + 1];
        if let Some(t) = t_row.last_mut() {
            *t = -1.0;
        }
        cone.push(t_row, 0.0);
        for (row, rhs) in layout.force_rows(&p, nz + 1) {
            cone.push(row, rhs);
        }
        // Step 2a: min t, the least residual.
        let mut unit_t = vec![0.0; nz + 1];
        if let Some(t) = unit_t.last_mut() {
            *t = 1.0;
        }
        let (least_status, least, least_duals) =
            self.run(&vec![0.0; nz + 1], &unit_t, &zero, &bounds_t, Some(&cone))?;
        let t_least = least.last().copied().unwrap_or(0.0);
        // Step 2b: min cost + lambda t, kept if it is solved and as close (or if 2a
        // failed: it is a least-residual formulation of its own).
        let mut cost_p_t = cost_p;
        cost_p_t.push(0.0);
        let mut cost_q_t = cost_q;
        cost_q_t.push(tolerances.clarabel_residual_weight);
        let (status, refined, _) = self.run(&cost_p_t, &cost_q_t, &zero, &bounds_t, Some(&cone))?;
        let t_refined = refined.last().copied().unwrap_or(f64::INFINITY);
        let (z, t_least) = match (least_status, status) {
            (SolverStatus::Solved, SolverStatus::Solved)
                if t_refined
                    <= t_least * (1.0 + tolerances.clarabel_residual_slack)
                        + tolerances.clarabel_residual_floor =>
            {
                (refined, t_least)
            }
            (SolverStatus::Solved, _) => (least, t_least),
            (_, SolverStatus::Solved) => (refined, t_refined),
            (failed, _) => return Err(failure(failed)),
        };
        let met = !proved_infeasible && t_least <= tolerances.clarabel_met;
        let allocation = layout.allocation(&p, setup, &z, met, tolerances)?;
        let met = allocation.status == AllocationStatus::Feasible;
        // The residual (scaled) is the least-residual problem's multiplier of the force
        // rows; the charge multiplier of `min |r|^2 / 2` is `|r|` times that of `min |r|`
        // (step 2a, clarabel's dual of the charge row with its sign turned, as above).
        // Any multipliers give a valid bound; these make it tight.
        // Against the demand the problem was posed with: a demand far beyond any reach is
        // capped (`Setup::scaled_demand`), and its own residual would swamp the values
        // the search compares.
        let f_s = setup.force_scale_n;
        let residual = if p.force == setup.demand.force_rtn_n / f_s {
            allocation.force_residual_rtn_n / f_s
        } else {
            p.force - (allocation.thrust_force_rtn_n + allocation.coulomb_force_rtn_n) / f_s
        };
        let nu = -residual.norm() * least_duals.first().copied().unwrap_or(0.0);
        let cost = allocation.objective
            / match setup.config.objective {
                Objective::SumOfSquares => setup.current_scale_a * setup.current_scale_a,
                Objective::TotalCurrent => setup.current_scale_a,
            };
        Ok(Some(if met {
            Candidate::meeting(allocation, cost, None)
        } else {
            Candidate::short(
                allocation,
                &residual,
                cost,
                tolerances.least_residual_weight,
                Some(Cut {
                    lambda: residual,
                    nu,
                    kind: CutKind::Residual,
                }),
            )
        }))
    }

    /// Runs clarabel on `min 1/2 z^T diag(p_diag) z + q^T z` with the zero-cone rows,
    /// the non-negative rows and an optional second-order cone; returns the status and
    /// `z`.
    fn run(
        &mut self,
        p_diag: &[f64],
        q: &[f64],
        zero: &Block,
        nonneg: &Block,
        soc: Option<&Block>,
    ) -> Result<(SolverStatus, Vec<f64>, Vec<f64>), AllocationError> {
        let n = q.len();
        let mut rows: Vec<&(Vec<f64>, f64)> = Vec::new();
        let mut cones = Vec::new();
        for (block, cone) in [
            (
                Some(zero),
                SupportedConeT::ZeroConeT as fn(usize) -> SupportedConeT<f64>,
            ),
            (Some(nonneg), SupportedConeT::NonnegativeConeT),
            (soc, SupportedConeT::SecondOrderConeT),
        ] {
            if let Some(block) = block.filter(|b| !b.rows.is_empty()) {
                rows.extend(block.rows.iter());
                cones.push(cone(block.rows.len()));
            }
        }
        let m = rows.len();
        // Dense to compressed sparse column, skipping zeros.
        let (mut colptr, mut rowval, mut nzval) = (vec![0], Vec::new(), Vec::new());
        for col in 0..n {
            for (i, (row, _)) in rows.iter().enumerate() {
                if let Some(&v) = row.get(col).filter(|v| **v != 0.0) {
                    rowval.push(i);
                    nzval.push(v);
                }
            }
            colptr.push(rowval.len());
        }
        let a = CscMatrix::new(m, n, colptr, rowval, nzval);
        let b: Vec<f64> = rows.iter().map(|(_, rhs)| *rhs).collect();
        let (mut pcol, mut prow, mut pval) = (vec![0], Vec::new(), Vec::new());
        for (k, &h) in p_diag.iter().enumerate() {
            if h != 0.0 {
                prow.push(k);
                pval.push(h);
            }
            pcol.push(prow.len());
        }
        let cone_key: Vec<(u8, usize)> = cones
            .iter()
            .map(|c| match c {
                SupportedConeT::ZeroConeT(k) => (0, *k),
                SupportedConeT::NonnegativeConeT(k) => (1, *k),
                SupportedConeT::SecondOrderConeT(k) => (2, *k),
                _ => (3, 0),
            })
            .collect();
        let pattern = Pattern {
            a: (a.colptr.clone(), a.rowval.clone()),
            p: (pcol.clone(), prow.clone()),
            cones: cone_key,
        };
        let p = CscMatrix::new(n, n, pcol, prow, pval);
        let settings = self.settings.clone();
        let solvers = &mut self.solvers;
        let updated = solvers
            .iter_mut()
            .position(|c| c.pattern == pattern)
            .filter(|&i| {
                solvers
                    .get_mut(i)
                    .is_some_and(|c| c.solver.update_data(&p, &q.to_vec(), &a, &b).is_ok())
            });
        let index = match updated {
            Some(i) => i,
            None => {
                let solver =
                    DefaultSolver::new(&p, q, &a, &b, &cones, settings).map_err(|_| rejected())?;
                if solvers.len() >= MAX_CACHED_SOLVERS {
                    solvers.remove(0);
                }
                solvers.push(CachedSolver { pattern, solver });
                solvers.len() - 1
            }
        };
        let solver = &mut solvers.get_mut(index).ok_or(rejected())?.solver;
        solver.solve();
        Ok((
            solver.solution.status,
            solver.solution.x.clone(),
            solver.solution.z.clone(),
        ))
    }
}

/// Where the variables sit in `z`.
#[derive(Debug, Clone, Copy)]
struct Layout {
    /// Number of variables (currents, then `f_c` unless fixed).
    nz: usize,
    /// Whether `f_c` is a variable.
    free_coulomb: bool,
}

impl Layout {
    fn of(p: &VcProblem) -> Self {
        let free_coulomb = !p.coulomb_fixed();
        Self {
            nz: p.n + usize::from(free_coulomb),
            free_coulomb,
        }
    }

    /// Rows `T x + u f_c = F` (or `T x = F - u f_lo`), padded to `width`.
    fn force_rows(&self, p: &VcProblem, width: usize) -> Vec<(Vec<f64>, f64)> {
        let target: Vector3<f64> = if self.free_coulomb {
            p.force
        } else {
            p.force - p.u * p.coulomb_lo
        };
        (0..3)
            .map(|axis| {
                let mut row = vec![0.0; width];
                for (k, slot) in row.iter_mut().enumerate().take(p.n) {
                    *slot = p.thrust.at(axis, k);
                }
                if self.free_coulomb {
                    if let Some(slot) = row.get_mut(p.n) {
                        *slot = p.u.at(axis, 0);
                    }
                }
                (row, target.at(axis, 0))
            })
            .collect()
    }

    /// The charge-balance row, padded to `width`.
    fn charge(&self, p: &VcProblem, width: usize) -> Block {
        let mut row = vec![0.0; width];
        for (k, slot) in row.iter_mut().enumerate().take(p.n) {
            *slot = p.charge.at(k, 0);
        }
        let mut block = Block::default();
        block.push(row, p.charge_target);
        block
    }

    /// `x >= 0`, the groups and the Coulomb bounds as rows `a^T z <= b`, padded to `width`.
    fn bounds(&self, p: &VcProblem, width: usize) -> Block {
        let mut block = Block::default();
        let unit = |k: usize, v: f64| {
            let mut row = vec![0.0; width];
            if let Some(slot) = row.get_mut(k) {
                *slot = v;
            }
            row
        };
        for k in 0..p.n {
            block.push(unit(k, -1.0), 0.0);
        }
        for g in p.groups() {
            let mut row = unit(g.first, 1.0);
            if let Some(slot) = g.second.and_then(|k| row.get_mut(k)) {
                *slot = 1.0;
            }
            block.push(row, 1.0);
        }
        if self.free_coulomb {
            block.push(unit(p.n, 1.0), p.coulomb_hi);
            block.push(unit(p.n, -1.0), -p.coulomb_lo);
        }
        block
    }

    /// The physical allocation of a solution `z`.
    fn allocation(
        &self,
        p: &VcProblem,
        setup: &Setup<'_>,
        z: &[f64],
        met: bool,
        tolerances: &Tolerances,
    ) -> Result<Allocation, AllocationError> {
        let mut x = SVector::<f64, NX>::zeros();
        for (k, v) in z.iter().take(p.n).enumerate() {
            x.put(k, 0, *v);
        }
        let mut coulomb = if self.free_coulomb {
            z.get(p.n).copied().unwrap_or(p.coulomb_lo)
        } else {
            p.coulomb_lo
        };
        // The interior point leaves equality residuals of about its tolerance (1e-8
        // scaled, i.e. ~1e-12 A in the charge balance): remove them.
        p.polish(&mut x, &mut coulomb, met, tolerances);
        // A marginal force (a thruster at its limit and the Coulomb force at its bound)
        // can leave the tolerance's residual with nothing free to close it: then it was
        // not met, and the status says so.
        let met = met && p.force_residual(&x, coulomb) <= tolerances.clarabel_polished;
        p.allocation(setup, &x, coulomb, met)
    }
}

/// Clarabel refused the problem data.
fn rejected() -> AllocationError {
    AllocationError::Solver {
        solver: SOLVER,
        reason: "problem data rejected",
    }
}

fn failure(status: SolverStatus) -> AllocationError {
    let reason = match status {
        SolverStatus::Unsolved => "Unsolved",
        SolverStatus::Solved => "Solved",
        SolverStatus::PrimalInfeasible => "PrimalInfeasible",
        SolverStatus::DualInfeasible => "DualInfeasible",
        SolverStatus::AlmostSolved => "AlmostSolved",
        SolverStatus::AlmostPrimalInfeasible => "AlmostPrimalInfeasible",
        SolverStatus::AlmostDualInfeasible => "AlmostDualInfeasible",
        SolverStatus::MaxIterations => "MaxIterations",
        SolverStatus::MaxTime => "MaxTime",
        SolverStatus::NumericalError => "NumericalError",
        SolverStatus::InsufficientProgress => "InsufficientProgress",
        SolverStatus::CallbackTerminated => "CallbackTerminated",
    };
    AllocationError::Solver {
        solver: SOLVER,
        reason,
    }
}
