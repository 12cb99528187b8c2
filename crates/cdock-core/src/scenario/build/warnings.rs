//! The warnings of a scenario: what the user should know before a run, loud but not an
//! error, found across tables once every table is built (a table set that another
//! table's choice leaves unused, a PTSMC unbounded at its settling instant, an initial
//! demand in m/s^2 above the actuator authority).

use core::fmt;

use super::controller::AuthorityCheck;
use crate::check::Num;
use crate::control::PhiParams;
use crate::scenario::spec::{AllocationSpec, ControllerKind, LimitKind, Scenario, TargetReaction};

/// A warning of a built scenario ([`super::Built::warnings`]). Its text (`Display`) is
/// what the CLI prints (`FILE: warning: TEXT`), the Python package's `warnings` returns
/// and `summary.json` lists.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Warning {
    /// `controller.ptsmc`: `m1 q1 > 1/2`, so the control is unbounded at the settling
    /// instant (docs/model.md section 8).
    UnboundedAtSettling {
        /// `m1 q1`, dimensionless.
        m1_q1: f64,
    },
    /// `target.reaction = "free"` without allocated actuation: there is no Coulomb
    /// force, the target keeps its natural orbit.
    FreeTargetWithoutCoulomb,
    /// `[environment.plasma]` sets a plasma but the actuation is not allocated: no
    /// potentials are commanded, it is not used (it is checked all the same).
    PlasmaNotUsed,
    /// `[allocation]` is set but the actuation is not allocated: it is not used.
    AllocationNotUsed,
    /// The PTSMC's closed-form demand at `t = 0` exceeds the actuator authority
    /// ([`AuthorityCheck`]): the run will saturate and its guarantee is void.
    DemandAboveAuthority {
        /// The demand, m/s^2.
        initial_demand_mps2: f64,
        /// The smallest per-axis authority at `m_0`, m/s^2.
        authority_mps2: f64,
    },
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::UnboundedAtSettling { m1_q1 } => write!(
                f,
                "controller.ptsmc: m1 q1 = {} > 1/2: the control is unbounded at the settling instant (docs/model.md section 8)",
                Num(*m1_q1)
            ),
            Self::FreeTargetWithoutCoulomb => f.write_str(
                "target.reaction = \"free\" but actuator.limit is not \"allocated\": there is no Coulomb force, the target keeps its natural orbit",
            ),
            Self::PlasmaNotUsed => f.write_str(
                "the [environment.plasma] table sets a plasma but actuator.limit is not \"allocated\": no potentials are commanded, it is not used",
            ),
            Self::AllocationNotUsed => f.write_str(
                "the [allocation] table is set but actuator.limit is not \"allocated\": it is not used",
            ),
            Self::DemandAboveAuthority {
                initial_demand_mps2,
                authority_mps2,
            } => write!(
                f,
                "the closed-form demand at t = 0, {initial_demand_mps2:.3e} m/s^2, exceeds the actuator authority {authority_mps2:.3e} m/s^2 (smallest axis at m_0): the run will saturate, the T1 + T2 guarantee is void and the run may diverge; lengthen controller.ptsmc.t1_s / t2_s or raise the authority",
            ),
        }
    }
}

/// The warnings of `scenario`, built with the pre-flight check `authority` (PTSMC only),
/// `plasma_set` when its `[environment.plasma]` sets a plasma; in this order.
pub(super) fn warnings(
    scenario: &Scenario,
    authority: Option<&AuthorityCheck>,
    plasma_set: bool,
) -> Vec<Warning> {
    let mut out = Vec::new();
    if scenario.controller.kind == ControllerKind::Ptsmc {
        let s = &scenario.controller.ptsmc;
        // Built: valid parameters.
        if let Ok(phi1) = PhiParams::try_new(s.m1, s.q1, s.phi_radius) {
            if phi1.mq() > 0.5 + 1e-12 {
                out.push(Warning::UnboundedAtSettling { m1_q1: phi1.mq() });
            }
        }
    }
    let allocated = scenario.actuator.limit == LimitKind::Allocated;
    if !allocated && scenario.target.reaction == TargetReaction::Free {
        out.push(Warning::FreeTargetWithoutCoulomb);
    }
    if !allocated && plasma_set {
        out.push(Warning::PlasmaNotUsed);
    }
    if !allocated && scenario.allocation != AllocationSpec::default() {
        out.push(Warning::AllocationNotUsed);
    }
    if let Some(check) = authority.filter(|c| c.exceeded) {
        out.push(Warning::DemandAboveAuthority {
            initial_demand_mps2: check.initial_demand_mps2,
            authority_mps2: check.authority_mps2.unwrap_or(f64::INFINITY),
        });
    }
    out
}
