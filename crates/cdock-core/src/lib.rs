//! # cdock-core
//!
//! Physics, control and allocation for Coulomb-assisted staged docking of two spacecraft
//! with bipolar electrospray thrusters (the seed paper, "Novel Coulomb Staged-Docking with
//! Bipolar Electrospray Thrusters using Predefined-Time Sliding Mode Control", as corrected
//! in the project's `docs/model.md`).
//!
//! `#![no_std]` unless the `std` feature (default) is on; with `--no-default-features
//! --features libm` it builds for bare-metal targets such as `thumbv7em-none-eabihf`.
//! Nothing in the physics allocates: states are fixed-size nalgebra types.
//!
//! ## Units and frames
//! SI everywhere (m, s, kg, N, V, A, C), angles in radians. Frames:
//! - **ECI**: Earth-centred inertial, the frame of the Cartesian states.
//! - **RTN** of a spacecraft: radial `r/|r|`, normal `(r x v)/|r x v|`, transverse
//!   `n x r`; the Gauss equations take accelerations in the chaser's RTN frame.
//! - **LVLH** of the target: the target's RTN axes with origin at the target; the docking
//!   geometry lives there.
//!
//! ## Model map (paper equation -> code)
//! | paper | what | code |
//! |---|---|---|
//! | eqs 1-6 | modified equinoctial elements | [`orbit::Mee`], [`orbit::Mee::from_classical`] |
//! | eqs 7-10 | alpha^2, s^2, w, r | [`orbit::Mee::aux`] |
//! | eq 25 + velocity (docs/model.md §1) | MEE -> ECI position/velocity | [`orbit::Mee::to_cartesian`] |
//! | inverse of eq 25 | ECI -> MEE | [`orbit::Mee::from_cartesian`] |
//! | eq 24 (misprinted) | classical elements | [`orbit::ClassicalElements`] |
//! | RTN / LVLH (docs/model.md §1) | frames, relative state | [`orbit::frames`] |
//! | eqs 11-19 (eq 13 corrected) | Gauss equations A(Delta), b(Delta) | [`orbit::gauss`] |
//! | eqs 20-23 | relative MEE, L wrapped | [`orbit::gauss::relative_mee`] |
//! | docs/model.md §2.5: relative motion in LVLH | drift of rho under two-body gravity | [`orbit::relative`] |
//! | docs/model.md §2: perturbations as RTN accelerations | J2, exponential drag, cannonball SRP, bounded test disturbance; their sum | [`perturbation`], [`perturbation::PerturbationSet`] |
//! | eqs 26-27 (eq 27 corrected, docs/model.md §3) | Coulomb force and charges: point charge, Debye, two-sphere; `beta` | [`coulomb`] |
//! | docs/model.md §13: spacecraft charging | Maxwellian OML and tabulated-spectrum currents (secondaries, backscatter, photoelectrons), the electron beam between the craft, floating potential, time constant `C/|dI/dphi|`, sunlit fraction from the cylindrical shadow | [`charging`] |
//! | eqs 28-29, 64-69 (docs/model.md §4, 10) | electrospray thrust, `c+-(V_c)`, flow, eq 29 inverse, charge gun, charge balance | [`thruster`] |
//! | eq 30 (docs/model.md §5) | stage mass schedule, separation dv | [`staging`] |
//! | eq 31 | control acceleration in chaser RTN | [`control::ControlOutput`] |
//! | eqs 32-33 (docs/model.md §7) | Lyapunov MEE controller, right pseudo-inverse of A | [`control::lyapunov`] |
//! | eqs 41-46 (docs/model.md §8) | predefined-time functions Phi, Lemma 2 settling time | [`control::phi`] |
//! | eq 47 (docs/model.md §9, made well-posed) | PTSMC in LVLH form; zeta = epsilon A | [`control::ptsmc`] |
//! | docs/model.md §9, 11 | docking geometry and reference trajectory | [`control::reference`] |
//! | eqs 63-73 (docs/model.md §10) | allocation: voltages, gun and thruster currents; V_c search; active-set (no_std), clarabel (feature `clarabel`) and the eq 71 closed form | [`allocation`] |
//! | docs/model.md §2, 5: propagation, staging events | RK4; adaptive DOPRI5 with dense output and reset after impulses; event location | [`integrate`] |
//! | docs/model.md §5, 11 | closed-loop run: ZOH control, separations, docking/collision events | `sim` (feature `alloc`) |
//! | docs/model.md §11 | per-step allocation on board: demand, final-distance rules | [`onboard`] |
//! | docs/model.md §15: what the loop does not know | navigation (white noise + first-order Gauss-Markov bias), potential sensing (scale, bias, noise), actuator errors (current scale and noise, misalignment, delay); truth and knowledge kept apart in the loop | [`uncertainty`], `sim` |
//! | docs/model.md §12 | the demo scenario (its on-board pieces without `alloc`) | [`demo`] |
//! | docs/model.md §1-9, 11-12: every parameter from a file | TOML scenario spec, validation with key paths, build into `SimConfig` + controller | `scenario` (feature `scenario`) |
#![cfg_attr(not(feature = "std"), no_std)]
#![cfg_attr(
    not(test),
    deny(
        clippy::unwrap_used,
        clippy::expect_used,
        clippy::panic,
        clippy::indexing_slicing
    )
)]

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("cdock-core needs either the `std` or the `libm` feature for float functions");

#[cfg(feature = "alloc")]
extern crate alloc;

pub mod allocation;
pub mod charging;
pub mod check;
pub mod constants;
pub mod control;
pub mod coulomb;
pub mod demo;
pub mod error;
pub mod integrate;
pub mod math;
pub mod onboard;
pub mod orbit;
pub mod param;
pub mod perturbation;
#[cfg(feature = "scenario")]
pub mod results;
#[cfg(feature = "scenario")]
pub mod scenario;
#[cfg(feature = "alloc")]
pub mod sim;
pub mod staging;
pub mod thruster;
pub mod uncertainty;

pub use error::Error;
