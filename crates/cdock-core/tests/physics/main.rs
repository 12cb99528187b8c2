//! Physics of docs/model.md sections 3-5: Coulomb models against Basilisk reference data and
//! hand calculations, electrospray thrusters, the charge gun and charge balance, staging.

mod charge;
mod common;
mod coulomb;
mod reference;
mod staging;
mod thrusters;
