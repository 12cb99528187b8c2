//! Allocation (docs/model.md section 10): the no_std active-set allocator against clarabel on
//! seeded random cases, both against brute-force grids, the eq 71 closed form by hand,
//! the thrusters-only limit, infeasible demands, the two-sphere model and typed errors.
//!
//! Run with `--nocapture` to see the measured agreement.

#[cfg(feature = "clarabel")]
mod against_clarabel;
mod brute_force;
mod common;
mod degrade;
mod exact;
mod extreme_demand;
mod property;
mod tolerances;
mod worst_case;

#[path = "../support/readme.rs"]
mod readme;
