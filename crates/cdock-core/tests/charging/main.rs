//! Spacecraft charging (issue 13): the currents and floating potentials against the
//! Basilisk 2.12.1 reference values in `tests/data/charging/` (README there), the
//! compatibility options, the time constant against finite differences, the floating
//! potential against an independent bisection, the sunlit fraction, and every bad input.

mod common;
mod compatibility;
mod environment;
mod errors;
mod hold;
mod reference;
mod roots;
