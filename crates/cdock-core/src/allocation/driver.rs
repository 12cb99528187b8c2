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
use super::traits::{InPlaceSolver, SearchStats, VcSolver};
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

    /// What the last allocation's cold search did (all zero when it was warm, degraded
    /// or at a commanded potential): the counters the worst-case bound of docs/model.md
    /// section 10.4 is stated in.
    #[must_use]
    pub fn last_search_stats(&self) -> SearchStats {
        self.certificate.stats
    }
}

/// The allocation of `demand` as posed, warm or cold (an error where the charge cannot be
/// balanced), with the allocator's parts borrowed apart (so that the configuration is not
/// copied).
#[inline(never)]
fn allocate_exact<S: VcSolver>(
    config: &AllocatorConfig,
    solver: &mut S,
    certificate: &mut Certificate,
    demand: &Demand,
) -> Result<Allocation, AllocationError> {
    certificate.stats = SearchStats::ZERO;
    let setup = Setup::new(config, demand)?;
    if solver.warm_starts() {
        if let Some(allocation) = warm(&setup, solver, certificate)? {
            return Ok(allocation);
        }
    }
    search(&setup, solver, certificate)
}

impl<S: InPlaceSolver> CertifiedAllocator<S> {
    /// An allocator for `config` (validated here) built in place in `slot`, the
    /// caller's memory (a static, a caller-owned workspace): it is written there from a
    /// constant ([`InPlaceSolver::BLANK`] for the solver), not built on the stack and
    /// copied, then set up in place ([`CertifiedAllocator::init`]), so setting it up takes a few hundred bytes of stack whatever
    /// the allocator's size (`size_of::<Self>()`, bytes). Allocates as
    /// [`CertifiedAllocator::try_new`]`(config)` would. On an error `slot` is left
    /// uninitialised.
    ///
    /// # Errors
    /// As [`CertifiedAllocator::try_new`].
    pub fn init_in<'a>(
        slot: &'a mut core::mem::MaybeUninit<Self>,
        config: &AllocatorConfig,
    ) -> Result<&'a mut Self, AllocationError> {
        config.validate()?;
        let this = slot.write(Self::BLANK);
        this.init(config)?;
        Ok(this)
    }

    /// An allocator not set up yet (a placeholder configuration, a blank solver, an
    /// empty certificate), as a constant: what [`CertifiedAllocator::init_in`] writes
    /// in place before [`CertifiedAllocator::init`].
    pub(crate) const BLANK: Self = Self {
        config: AllocatorConfig::PLACEHOLDER,
        solver: S::BLANK,
        certificate: Certificate::BLANK,
    };

    /// Sets `self` up again, in place, for `config` (validated here): afterwards it
    /// allocates as [`CertifiedAllocator::try_new`]`(config)` would (no warm start).
    /// On an error `self` is unchanged.
    ///
    /// # Errors
    /// As [`CertifiedAllocator::try_new`].
    pub fn init(&mut self, config: &AllocatorConfig) -> Result<(), AllocationError> {
        config.validate()?;
        self.solver.init(config)?;
        self.config = *config;
        self.certificate = Certificate::BLANK;
        Ok(())
    }
}

/// The allocation of `demand` at the commanded `vc` (V) as posed: no search, one
/// fixed-`V_c` solve.
///
/// # Errors
/// [`AllocationError::BadParameter`] for `vc` outside `[-V_c,lim, V_c,lim]`;
/// [`AllocationError::ChargeBalanceInfeasible`] where the charge cannot be balanced at
/// `vc`; errors of the solver.
#[inline(never)]
fn allocate_exact_at<S: VcSolver>(
    config: &AllocatorConfig,
    solver: &mut S,
    demand: &Demand,
    vc: f64,
) -> Result<Allocation, AllocationError> {
    let setup = Setup::new(config, demand)?;
    setup.check_commanded(vc)?;
    let mut p = VcProblem::EMPTY;
    p.fill(&setup, vc)?;
    let candidate = if p.charge_feasible {
        solver.solve(&setup, &p)?
    } else {
        None
    };
    candidate
        .map(|c| c.allocation)
        .ok_or(AllocationError::ChargeBalanceInfeasible {
            environment_current_a: setup.demand.environment_current_a,
        })
}

impl<S: VcSolver> Allocator for CertifiedAllocator<S> {
    fn allocate(&mut self, demand: &Demand) -> Result<Allocation, AllocationError> {
        let Self {
            config,
            solver,
            certificate,
        } = self;
        allocate_degrading(config, demand, None, |d| {
            allocate_exact(config, solver, certificate, d)
        })
    }

    fn allocate_at(&mut self, demand: &Demand, vc: f64) -> Result<Allocation, AllocationError> {
        self.certificate.stats = SearchStats::ZERO;
        let Self { config, solver, .. } = self;
        allocate_degrading(config, demand, Some(vc), |d| {
            allocate_exact_at(config, solver, d, vc)
        })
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
