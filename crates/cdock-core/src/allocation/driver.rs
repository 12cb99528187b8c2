//! The certified allocator, written once over its fixed-`V_c` solver
//! ([`CertifiedAllocator`], as clarabel's `core/solver.rs` is one generic solver holding
//! one object per role): each demand is allocated
//! 1. **degraded** where the charge balance cannot be met (`super::degrade`: the nearest
//!    current that can be carried, flagged
//!    [`AllocationStatus::ChargeUnbalanced`](super::AllocationStatus::ChargeUnbalanced));
//! 2. **warm**, from the certificate of the last search when it still proves its optimum
//!    (`super::certificate`), for solvers that allow it ([`VcSolver::warm_starts`]);
//! 3. **cold**, by the certified search over `V_c` (`super::search`).
//!
//! At a commanded potential ([`Allocator::allocate_at`]) the fixed-`V_c` solve stands
//! alone. [`ActiveSetAllocator`](super::ActiveSetAllocator) and
//! [`ClarabelAllocator`](super::ClarabelAllocator) are its two instances.

use super::certificate::{Certificate, warm};
use super::degrade::allocate_degrading;
use super::problem::VcProblem;
use super::search::search;
use super::setup::Setup;
use super::traits::{SearchStats, VcSolver};
use super::{Allocation, AllocationError, Allocator, AllocatorConfig, Demand};

/// The certified allocator over the fixed-`V_c` solver `S` (module docs): the validated
/// configuration, the solver and what the last search proved.
#[derive(Clone)]
pub struct CertifiedAllocator<S> {
    config: AllocatorConfig,
    solver: S,
    certificate: Certificate,
}

impl<S: core::fmt::Debug> core::fmt::Debug for CertifiedAllocator<S> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("CertifiedAllocator")
            .field("config", &self.config)
            .field("solver", &self.solver)
            .finish_non_exhaustive()
    }
}

impl<S: VcSolver> CertifiedAllocator<S> {
    /// An allocator for a configuration (validated here).
    ///
    /// # Errors
    /// As [`AllocatorConfig::validate`]; the solver's set-up errors
    /// ([`AllocationError::Solver`]).
    pub fn try_new(config: AllocatorConfig) -> Result<Self, AllocationError> {
        config.validate()?;
        Ok(Self {
            solver: S::new(&config)?,
            config,
            certificate: Certificate::default(),
        })
    }

    /// The allocation of `demand` as posed, warm or cold (an error where the charge
    /// cannot be balanced).
    fn allocate_exact(&mut self, demand: &Demand) -> Result<Allocation, AllocationError> {
        self.certificate.stats = SearchStats::default();
        let setup = Setup::new(&self.config, demand)?;
        if self.solver.warm_starts() {
            if let Some(allocation) = warm(&setup, &mut self.solver, &mut self.certificate)? {
                return Ok(allocation);
            }
        }
        search(&setup, &mut self.solver, &mut self.certificate)
    }

    /// What the last allocation's cold search did (all zero when it was warm, degraded
    /// or at a commanded potential): the counters the worst-case bound of docs/model.md
    /// section 10.4 is stated in.
    #[must_use]
    pub fn last_search_stats(&self) -> SearchStats {
        self.certificate.stats
    }

    /// The allocation of `demand` at the commanded `vc` (V) as posed: no search, one
    /// fixed-`V_c` solve.
    ///
    /// # Errors
    /// [`AllocationError::BadParameter`] for `vc` outside `[-V_c,lim, V_c,lim]`;
    /// [`AllocationError::ChargeBalanceInfeasible`] where the charge cannot be balanced at
    /// `vc`; errors of the solver.
    fn allocate_exact_at(
        &mut self,
        demand: &Demand,
        vc: f64,
    ) -> Result<Allocation, AllocationError> {
        self.certificate.stats = SearchStats::default();
        let setup = Setup::new(&self.config, demand)?;
        setup.check_commanded(vc)?;
        let p = VcProblem::new(&setup, vc)?;
        let candidate = if p.charge_feasible {
            self.solver.solve(&setup, &p)?
        } else {
            None
        };
        candidate
            .map(|c| c.allocation)
            .ok_or(AllocationError::ChargeBalanceInfeasible {
                environment_current_a: setup.demand.environment_current_a,
            })
    }
}

impl<S: VcSolver> Allocator for CertifiedAllocator<S> {
    fn allocate(&mut self, demand: &Demand) -> Result<Allocation, AllocationError> {
        let config = self.config;
        allocate_degrading(&config, demand, None, |d| self.allocate_exact(d))
    }

    fn allocate_at(&mut self, demand: &Demand, vc: f64) -> Result<Allocation, AllocationError> {
        let config = self.config;
        allocate_degrading(&config, demand, Some(vc), |d| self.allocate_exact_at(d, vc))
    }

    fn config(&self) -> &AllocatorConfig {
        &self.config
    }

    /// Forgets the certificate and what the solver kept (the active-set solver's
    /// hot-start working set).
    fn reset_warm_start(&mut self) {
        self.certificate.invalidate();
        self.solver.reset();
    }
}
