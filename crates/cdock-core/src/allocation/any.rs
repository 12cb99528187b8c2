//! The allocator chosen at run time ([`AllocatorKind`]) behind one type
//! ([`AnyAllocator`]): what the simulation, the scenario layer and the Python package
//! allocate with. Needs the `alloc` feature (the allocators are boxed).

#[cfg(feature = "clarabel")]
use super::ClarabelAllocator;
use super::{
    ActiveSetAllocator, Allocation, AllocationError, Allocator, AllocatorConfig, Demand,
    SimplifiedAllocator,
};
use alloc::boxed::Box;

/// Which allocator turns the demanded force into voltages and currents.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum AllocatorKind {
    /// The no_std active-set allocator (flight software).
    ActiveSet,
    /// The clarabel reference (feature `clarabel`).
    #[cfg(feature = "clarabel")]
    Clarabel,
    /// The paper's per-axis closed form (eq 71; no charge balance).
    Simplified,
}

/// The allocator chosen by [`AllocatorKind`], behind one type (what the simulation and
/// the Python package's `Allocator` use).
#[derive(Debug, Clone)]
pub enum AnyAllocator {
    /// The no_std active-set allocator; its workspace (~30 kB) lives on the heap, not in
    /// the caller's frame.
    ActiveSet(Box<ActiveSetAllocator>),
    /// The clarabel reference.
    #[cfg(feature = "clarabel")]
    Clarabel(Box<ClarabelAllocator>),
    /// The eq 71 closed form.
    Simplified(Box<SimplifiedAllocator>),
}

impl AnyAllocator {
    /// The allocator of `kind` for `config`.
    ///
    /// # Errors
    /// The allocator's configuration errors ([`AllocatorConfig::validate`], the
    /// simplified allocator's six-axis layout).
    pub fn try_new(kind: AllocatorKind, config: AllocatorConfig) -> Result<Self, AllocationError> {
        Ok(match kind {
            AllocatorKind::ActiveSet => {
                Self::ActiveSet(Box::new(ActiveSetAllocator::try_new(config)?))
            }
            #[cfg(feature = "clarabel")]
            AllocatorKind::Clarabel => {
                Self::Clarabel(Box::new(ClarabelAllocator::try_new(config)?))
            }
            AllocatorKind::Simplified => {
                Self::Simplified(Box::new(SimplifiedAllocator::try_new(config)?))
            }
        })
    }

    /// Which allocator it is.
    #[must_use]
    pub fn kind(&self) -> AllocatorKind {
        match self {
            Self::ActiveSet(_) => AllocatorKind::ActiveSet,
            #[cfg(feature = "clarabel")]
            Self::Clarabel(_) => AllocatorKind::Clarabel,
            Self::Simplified(_) => AllocatorKind::Simplified,
        }
    }

    fn inner(&mut self) -> &mut dyn Allocator {
        match self {
            Self::ActiveSet(a) => a.as_mut(),
            #[cfg(feature = "clarabel")]
            Self::Clarabel(a) => a.as_mut(),
            Self::Simplified(a) => a.as_mut(),
        }
    }
}

impl Allocator for AnyAllocator {
    fn allocate(&mut self, demand: &Demand) -> Result<Allocation, AllocationError> {
        self.inner().allocate(demand)
    }

    fn allocate_at(
        &mut self,
        demand: &Demand,
        chaser_potential_v: f64,
    ) -> Result<Allocation, AllocationError> {
        self.inner().allocate_at(demand, chaser_potential_v)
    }

    fn reset_warm_start(&mut self) {
        self.inner().reset_warm_start();
    }

    fn config(&self) -> &AllocatorConfig {
        match self {
            Self::ActiveSet(a) => a.config(),
            #[cfg(feature = "clarabel")]
            Self::Clarabel(a) => a.config(),
            Self::Simplified(a) => a.config(),
        }
    }
}

impl AllocatorKind {
    /// The snake_case name used in scenario files, `summary.json` and by Python
    /// (`active_set`, `clarabel`, `simplified`).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::ActiveSet => "active_set",
            #[cfg(feature = "clarabel")]
            Self::Clarabel => "clarabel",
            Self::Simplified => "simplified",
        }
    }
}
