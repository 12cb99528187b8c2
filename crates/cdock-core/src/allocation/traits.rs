//! The roles of the certified allocator, one trait per role (as clarabel's
//! `core/traits.rs` declares its own): the fixed-`V_c` solver ([`VcSolver`]) is the one
//! role the active-set and clarabel allocators fill differently; the driver
//! ([`super::CertifiedAllocator`]) and the search it runs are written once over it. What a
//! solve hands back to the search is a [`Candidate`], ranked by the merit value written
//! here once ([`Candidate::meeting`], [`Candidate::short`]).

use nalgebra::Vector3;

use super::bound::Cut;
use super::problem::VcProblem;
use super::setup::Setup;
use super::{Allocation, AllocationError, AllocatorConfig};

/// One fixed-`V_c` result handed back to the search.
#[derive(Debug, Clone, Copy)]
pub struct Candidate {
    /// The physical allocation.
    pub allocation: Allocation,
    /// Whether it meets the force.
    pub met: bool,
    /// The scaled value of its problem: `J` (the scaled cost) when met, else
    /// `R = 1/2 |r|^2 + delta cost`; the search ranks candidates by it.
    pub value: f64,
    /// Its multipliers, if the solver gives them.
    pub cut: Option<Cut>,
}

impl Candidate {
    /// A candidate that meets the force, of scaled cost `cost` (`J`).
    pub fn meeting(allocation: Allocation, cost: f64, cut: Option<Cut>) -> Self {
        Self {
            allocation,
            met: true,
            value: cost,
            cut,
        }
    }

    /// A candidate that falls short of the force by the scaled residual `residual`
    /// (`F - F_achieved`, units of `F_s`), of scaled current cost `cost`: its value is the
    /// least-residual objective `R = 1/2 |r|^2 + delta cost` with `delta` the
    /// least-residual weight ([`super::Tolerances::least_residual_weight`]).
    pub fn short(
        allocation: Allocation,
        residual: &Vector3<f64>,
        cost: f64,
        delta: f64,
        cut: Option<Cut>,
    ) -> Self {
        Self {
            allocation,
            met: false,
            value: 0.5 * residual.norm_squared() + delta * cost,
            cut,
        }
    }

    /// Whether `self` ranks before `other`: a candidate that meets the force before one
    /// that does not, then the smaller value, then the smaller `|V_c|`, then positive
    /// `V_c`.
    pub fn better(&self, other: &Self) -> bool {
        if self.met != other.met {
            return self.met;
        }
        if self.value != other.value {
            return self.value < other.value;
        }
        let (a, b) = (
            self.allocation.chaser_potential_v,
            other.allocation.chaser_potential_v,
        );
        if a.abs() != b.abs() {
            return a.abs() < b.abs();
        }
        a > b
    }
}

/// The fixed-`V_c` solver: at the problem's `V_c`, the least-cost currents and Coulomb
/// force that meet the demanded force or, where none does, the least-residual ones, with
/// the multipliers of the force and charge rows (the cut the search's lower bounds are
/// made of, `super::bound`). [`ActiveSetSolver`](super::ActiveSetSolver) and
/// [`ClarabelSolver`](super::ClarabelSolver) implement it; a new fixed-`V_c` solver is a
/// new module of `allocation` implementing it, and `CertifiedAllocator<TheSolver>` is its
/// certified allocator. Its arguments are the crate's own scaled problem, so it is
/// implemented inside the crate only.
pub trait VcSolver {
    /// A solver for the validated configuration `config` (the tolerances it uses are
    /// `config.tolerances`).
    ///
    /// # Errors
    /// [`AllocationError::Solver`] if the solver cannot be set up.
    fn new(config: &AllocatorConfig) -> Result<Self, AllocationError>
    where
        Self: Sized;

    /// The candidate at `problem`'s `V_c` (the problem of `setup`'s demand there, charge
    /// feasible), or `None` where the charge cannot be balanced.
    ///
    /// # Errors
    /// [`AllocationError`] for a numerical failure of the solver (never a silent wrong
    /// answer) or an invalid physical allocation.
    fn solve(
        &mut self,
        setup: &Setup<'_>,
        problem: &VcProblem,
    ) -> Result<Option<Candidate>, AllocationError>;

    /// Whether the driver may answer a demand from the certificate of the last search
    /// (a warm start, `super::certificate`) rather than searching again. The active-set
    /// solver does; clarabel, the reference, always searches cold, so that its result
    /// depends on its demand alone.
    fn warm_starts(&self) -> bool;

    /// Forgets what earlier solves left behind (the active-set solver's hot-start
    /// working set): the next solve depends on its problem alone.
    fn reset(&mut self) {}

    /// The solver's work counters since the last call (QP solves, active-set steps, the
    /// most steps of one QP solve), zeroing them, for [`SearchStats`]; zero for a solver
    /// that does not count.
    fn take_work(&mut self) -> SolverWork {
        SolverWork::default()
    }
}

/// Work counters of a fixed-`V_c` solver (dimensionless counts) over some solves.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SolverWork {
    /// Dense QP solves (a proximal LP step, a meet-the-force or least-residual QP).
    pub qp_solves: u64,
    /// Active-set steps over all QP solves: each adds an equality, adds an inequality or
    /// drops one, at `O(n^2)` work each (`n` the QP's variables).
    pub qp_steps: u64,
    /// The most active-set steps of one QP solve.
    pub max_qp_steps: u64,
    /// Hot-start KKT solves tried (`super::hot_start`).
    pub hot_tries: u64,
}

impl SolverWork {
    /// No work (the `Default`, as a constant for in-place set-up).
    pub const ZERO: Self = Self {
        qp_solves: 0,
        qp_steps: 0,
        max_qp_steps: 0,
        hot_tries: 0,
    };
}

/// What one cold search did (dimensionless counts): the numbers its worst-case bound is
/// made of (docs/model.md section 10.4). All zero after a warm start.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SearchStats {
    /// Whether the last allocation ran the cold search (`false`: warm, degraded or at a
    /// commanded potential).
    pub cold: bool,
    /// Fixed-`V_c` solves (evaluations of `J`).
    pub evaluations: u64,
    /// Pieces taken from the branch-and-bound queue.
    pub visits: u64,
    /// Lower bounds computed (a cut over a piece).
    pub bounds: u64,
    /// Iterations of Brent's minimisation over all valleys.
    pub brent_iterations: u64,
    /// Passes of the branch and bound (1, or 2 when a point meeting the force turned up
    /// while minimising the residual).
    pub passes: u64,
    /// The solver's work during the search.
    pub solver: SolverWork,
    /// Whether a safety cap ended the search (no certificate).
    pub capped: bool,
}

impl SearchStats {
    /// Nothing done (the `Default`, as a constant for in-place set-up).
    pub const ZERO: Self = Self {
        cold: false,
        evaluations: 0,
        visits: 0,
        bounds: 0,
        brent_iterations: 0,
        passes: 0,
        solver: SolverWork::ZERO,
        capped: false,
    };
}

/// A [`VcSolver`] whose workspace can be set up where it will live, without a copy of it
/// on the stack (a flight computer's caller-owned workspace, issue 23): a constant blank
/// value is written in place ([`InPlaceSolver::BLANK`], a copy from a constant, not a value
/// built on the stack), then [`InPlaceSolver::init`] sets it up for a configuration.
/// [`ActiveSetSolver`](super::ActiveSetSolver) implements it;
/// [`CertifiedAllocator::init_in`](super::CertifiedAllocator::init_in) uses it.
pub trait InPlaceSolver: VcSolver + Sized {
    /// A solver not set up yet ([`InPlaceSolver::init`] before any solve).
    const BLANK: Self;

    /// Sets `self` up, in place, for the validated `config`: afterwards it solves as
    /// [`VcSolver::new`]`(config)` would.
    ///
    /// # Errors
    /// As [`VcSolver::new`].
    fn init(&mut self, config: &AllocatorConfig) -> Result<(), AllocationError>;
}
