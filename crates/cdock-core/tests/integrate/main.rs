//! Tests of the integrators: convergence order, conservation and analytic Kepler motion,
//! exact landing, reset, dense output, event location and every error path.

mod common;
mod dense;
mod dopri5;
mod errors;
mod rk4;
