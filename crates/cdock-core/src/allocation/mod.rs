//! Allocation (paper section 6, eqs 63-73; docs/model.md section 10): each control step, turn
//! the demanded force `m_n U` (N, chaser RTN) into the two craft potentials, the chaser
//! gun current and the electrospray currents.
//!
//! ## The problem
//! Chaser RTN frame = chaser body frame. Unknowns: the chaser potential `V_c` (V), the
//! target potential `V_t` (V), the gun current `I_g >= 0` (A) and, for every thruster
//! `j`, the currents `I_j+ >= 0` (positive ions, `kappa = +1`) and `I_j- >= 0` (negative
//! ions), with `I_j+ + I_j- <= I_max,j`. They must satisfy
//! - force balance: `F_coulomb(V_t, V_c) + sum_j (I_j+ c+(V_c) + I_j- c-(V_c)) d_j =
//!   F_demand`, with `c+-(V_c) = sqrt(2 (V_th +- V_c)/(q/m))` from
//!   [`Electrospray::thrust_coefficient_n_per_a`] (zero, and the current held at zero,
//!   for a polarity that cannot escape) and `F_coulomb` along the unit vector `u` from
//!   the target to the chaser, from [`CoulombInteraction`];
//! - charge balance: `sum_j (I_j+ - I_j-) + s_g I_g = I_env`
//!   ([`crate::thruster::charge_balance_residual_a`]); the gun only where it can emit
//!   ([`ChargeGun::can_emit`]);
//! - limits: `|V_c| <= V_c,lim`, `|V_t| <= V_t,max` and, per call, optionally
//!   `|V_t - V_c| <= dV`.
//!
//! They minimise [`Objective::SumOfSquares`] (`sum_j (I_j+^2 + I_j-^2) + w_g I_g^2`,
//! A^2: eq 72's `|I|_2` through its square, which has the same minimiser) or
//! [`Objective::TotalCurrent`] (`sum_j (I_j+ + I_j-) + w_g I_g`, A: propellant). The gun
//! current costs power, not propellant: its weight `w_g` is small and must be > 0.
//!
//! Without a gun, electrosprays cannot hold a potential beyond their extraction voltage
//! (docs/model.md section 4): the chaser limit is then `V_c,lim = min(V_c,max, min_j V_th,j)`
//! ([`AllocatorConfig::chaser_voltage_limit_v`]); at the limit the slowed polarity is cut
//! off and the charge balance decides what the other can still do.
//!
//! ## How it is solved
//! For fixed `V_c` the Coulomb force along `u` is a known function of `V_t` on an interval,
//! so the force it can give is an interval `[f_lo, f_hi]` (N) and any value in it is
//! reached by some `V_t`. The fixed-`V_c` problem in the currents and that force `f_c` is
//! linear except for the objective: a small convex QP. This covers all three Coulomb
//! models: for the bilinear models (a), (b) `f_c = beta V_t V_c` (docs/model.md's `P = V_t V_c`
//! scaled by `beta`); for the two-sphere model (c) `f_c` is quadratic in `V_t`, its range
//! over the interval includes the vertex of the parabola, and `V_t` is recovered from
//! `f_c` by the root of that quadratic in the interval. The force is met exactly by
//! construction for every model, with no surrogate and no correction step.
//!
//! `V_c` is found by a one-dimensional outer search shared by the active-set and clarabel
//! allocators (`search`), a branch and bound that proves its result globally optimal
//! within a relative gap of 1e-7: the interval is cut into segments at the breakpoints
//! (`0`, the cut-off points `+-V_th,j`, the gun's emission limit), a cut-off point being an
//! *open* limit [`OPEN_LIMIT_MARGIN_V`] short of which its working side ends; every
//! fixed-`V_c` solve returns the multipliers of its force and charge rows, which bound the
//! optimum from below over any piece of any segment in closed form (`bound`, weak
//! duality); pieces are split and evaluated until each is pruned by such a bound or
//! narrower than the search tolerance, and Brent's minimisation refines the valleys found.
//! The active-set allocator keeps what the last search proved and, for the next demand of
//! a run, re-checks it instead of searching again (a warm start, `certificate`, with the
//! QP itself hot-started from the previous working set, `hot_start`); it falls back to
//! the cold search whenever the proof no longer holds. The certified allocators are one
//! generic allocator, [`CertifiedAllocator`], over the one role in which they differ, the
//! fixed-`V_c` solver ([`VcSolver`]):
//! - [`ActiveSetAllocator`] = `CertifiedAllocator<`[`ActiveSetSolver`]`>` (no_std, no
//!   heap): a dense Goldfarb-Idnani active-set QP on fixed-size nalgebra matrices, any
//!   layout up to [`MAX_THRUSTERS`] thrusters;
//! - [`ClarabelAllocator`] = `CertifiedAllocator<`[`ClarabelSolver`]`>` (feature
//!   `clarabel`): the same problem through the clarabel interior-point conic solver, the
//!   reference (always cold);
//!
//! and beside them [`SimplifiedAllocator`]: the paper's per-axis closed form (eq 71),
//! six-axis layout, over the uncertified grid search of `grid`.
//!
//! When the demand cannot be met, the allocation meets it as closely as possible (least
//! `|F - F_demand|_2` over all `V_c`, then least current) and says so:
//! [`AllocationStatus::Infeasible`] with the residual. When the charge balance cannot be
//! met (an environment current beyond what the emitters and the gun can carry), it
//! carries the nearest current it can, meets the force as closely as possible with that,
//! and says so: [`AllocationStatus::ChargeUnbalanced`] with both residuals (`degrade`).
//!
//! ## The modules
//! Each imports only those above it in this list (`tests/architecture.rs` fails on a
//! circle):
//! - `dense`: the small dense linear algebra (element access, Cholesky factor and solve,
//!   the least-norm solves);
//! - `settings`: [`SearchSettings`] (the scenario's `[allocation.search]`) and every
//!   tolerance, weight and iteration cap of the solvers ([`Tolerances`], part of
//!   [`AllocatorConfig`]);
//! - `layout`: [`ThrusterLayout`] and what its geometry decides;
//! - `setup`: one demand's geometry, Coulomb form and scales, and the physical allocation;
//! - `problem`: the scaled fixed-`V_c` problem; `polish`: the least-norm clean-up of its
//!   solutions;
//! - `bound`: the cuts and the lower bounds they give over an interval of `V_c`;
//! - `traits`: the roles, [`VcSolver`] and the `Candidate` a solve
//!   returns with its merit value;
//! - `qp`, `hot_start`, `active_set`: the active-set solver; `clarabel`: the clarabel one;
//! - `certificate` (what a search proved, the warm start), `search` (the cold certified
//!   search), `grid` (the uncertified grid search), `degrade` (the charge balance that
//!   cannot be met);
//! - `driver`: [`CertifiedAllocator`]; `simplified`: eq 71; `any`: [`AnyAllocator`].
//!
//! A new fixed-`V_c` solver is a module implementing [`VcSolver`]; its allocator is
//! `CertifiedAllocator<ItsSolver>`, with no change to the search.

mod active_set;
#[cfg(feature = "alloc")]
mod any;
mod bound;
mod certificate;
#[cfg(feature = "clarabel")]
mod clarabel;
mod degrade;
mod dense;
mod driver;
mod grid;
mod hot_start;
mod layout;
mod polish;
mod problem;
mod qp;
mod search;
mod settings;
mod setup;
mod simplified;
mod traits;

use nalgebra::Vector3;

use crate::check::{NonFinite, Num, check_param, finite};
use crate::coulomb::{CoulombError, CoulombInteraction};
use crate::thruster::{ChargeGun, Electrospray, ThrusterError};

pub use self::active_set::{ActiveSetAllocator, ActiveSetSolver};
#[cfg(feature = "clarabel")]
pub use self::clarabel::{ClarabelAllocator, ClarabelSolver};
pub use self::driver::CertifiedAllocator;
pub use self::layout::ThrusterLayout;
pub use self::search::search_work_bound;
pub use self::settings::{
    DEFAULT_GUN_WEIGHT, MAX_GRID_POINTS, NEGLIGIBLE_CURRENT_RATIO, OPEN_LIMIT_MARGIN_V,
    SearchSettings, Tolerances,
};
pub use self::simplified::SimplifiedAllocator;
pub use self::traits::{InPlaceSolver, SearchStats, SolverWork, VcSolver};
#[cfg(feature = "alloc")]
pub use any::{AllocatorKind, AnyAllocator};

/// Largest number of thrusters a layout may have.
pub const MAX_THRUSTERS: usize = 12;

/// Errors of the allocators. Each names the value with its unit and the allowed range.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AllocationError {
    /// An input was NaN or infinite.
    #[error(transparent)]
    NonFinite(#[from] NonFinite),
    /// A configuration or demand value is outside its allowed range.
    #[error("allocation parameter {name} = {value} {unit} must be {}", crate::check::InRange(range), value = Num(*value))]
    BadParameter {
        /// Parameter name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// Its unit.
        unit: &'static str,
        /// The allowed range, in words.
        range: &'static str,
    },
    /// A thruster layout had no thrusters or more than [`MAX_THRUSTERS`].
    #[error("a thruster layout needs 1 to {max} thrusters, got {count}")]
    ThrusterCount {
        /// Number of thrusters given.
        count: usize,
        /// The maximum, [`MAX_THRUSTERS`].
        max: usize,
    },
    /// The simplified (per-axis) allocator needs the six-axis layout.
    #[error(
        "the simplified allocator needs the six-axis layout (+R, -R, +T, -T, +N, -N within \
         1e-9): thruster {index} points elsewhere"
    )]
    NotSixAxis {
        /// Index of the first thruster out of place (or the count, if there are not six).
        index: usize,
    },
    /// The Coulomb model rejected the geometry or the potentials.
    #[error(transparent)]
    Coulomb(#[from] CoulombError),
    /// A thruster model rejected an input.
    #[error(transparent)]
    Thruster(#[from] ThrusterError),
    /// No allowed chaser potential lets the emitters (and gun) carry the environment
    /// current: the potential cannot be held.
    #[error(
        "the charge balance cannot be met at any allowed V_c: I_env = {environment_current_a} A \
         is beyond what the emitters and the gun can carry",
        environment_current_a = Num(*environment_current_a)
    )]
    ChargeBalanceInfeasible {
        /// The environment current of the demand, A.
        environment_current_a: f64,
    },
    /// The environment current is beyond the net current the emitters and the gun can
    /// carry at any allowed `V_c` (the interval at `V_c = 0`, which holds all others,
    /// [`AllocatorConfig::net_current_range_a`]): the charge can never be balanced.
    #[error(
        "environment_current_a = {environment_current_a} A must be within \
         [{min_a}, {max_a}] A, the net current the emitters and the gun can carry: no \
         allowed V_c can balance the charge",
        environment_current_a = Num(*environment_current_a),
        min_a = Num(*min_a),
        max_a = Num(*max_a)
    )]
    EnvironmentCurrentOutOfReach {
        /// The environment current `I_env`, A.
        environment_current_a: f64,
        /// Most negative net current, A.
        min_a: f64,
        /// Most positive net current, A.
        max_a: f64,
    },
    /// A thruster pushes along a direction that no combination of the thrusters can push
    /// back along ([`ThrusterLayout::one_sided_direction`]): an overshoot along it could
    /// never be corrected.
    #[error(
        "thruster {thruster} pushes the chaser one way and no combination of the thrusters \
         pushes back along [{x:.3}, {y:.3}, {z:.3}] (chaser body): give the layout \
         thrusters that oppose it",
        x = direction_body[0], y = direction_body[1], z = direction_body[2]
    )]
    OneSidedLayout {
        /// The thruster (1-based, in layout order).
        thruster: usize,
        /// The unit direction (chaser body) no thrust reaches: minus that thruster's.
        direction_body: [f64; 3],
    },
    /// The fixed-`V_c` solver failed (a numerical failure, never a silent wrong answer).
    #[error("the {solver} solver failed: {reason}")]
    Solver {
        /// Which solver.
        solver: &'static str,
        /// What happened (for clarabel, its status).
        reason: &'static str,
    },
}

crate::check::from_bad_parameter!(AllocationError);

/// What the allocation minimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum Objective {
    /// `sum_j (I_j+^2 + I_j-^2) + w_g I_g^2`, A^2 (eq 72, squared): spreads the current.
    #[default]
    SumOfSquares,
    /// `sum_j (I_j+ + I_j-) + w_g I_g`, A: total emitted current, i.e. propellant flow
    /// times `q/m`.
    TotalCurrent,
}
crate::param::choice!(Objective);

/// Everything the allocators need to know about the two craft. Validate with
/// [`AllocatorConfig::validate`] (the allocators' constructors do).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AllocatorConfig {
    /// The chaser's thrusters (chaser body frame = chaser RTN).
    pub thrusters: ThrusterLayout,
    /// Spheres and Coulomb model.
    pub coulomb: CoulombInteraction,
    /// Chaser potential limit `V_c,max`, V (>= 0; zero turns the Coulomb force off).
    pub chaser_voltage_max_v: f64,
    /// Target potential limit `V_t,max`, V (>= 0): `V_t` in `[-V_t,max, V_t,max]`.
    pub target_voltage_max_v: f64,
    /// The chaser's charge-control gun, if it has one.
    pub gun: Option<ChargeGun>,
    /// What to minimise.
    pub objective: Objective,
    /// Weight `w_g` of the gun current in the objective (dimensionless, finite, > 0).
    pub gun_weight: f64,
    /// The outer search over `V_c`.
    pub search: SearchSettings,
    /// The solvers' tolerances, weights and iteration caps.
    pub tolerances: Tolerances,
}

impl AllocatorConfig {
    /// A placeholder (not a valid configuration: every field zero, no thrusters), only to be written in
    /// place and overwritten before use (`crate::onboard::OnboardState::init_in`).
    pub(crate) const PLACEHOLDER: Self = Self {
        thrusters: ThrusterLayout::PLACEHOLDER,
        coulomb: CoulombInteraction::PLACEHOLDER,
        chaser_voltage_max_v: 0.0,
        target_voltage_max_v: 0.0,
        gun: None,
        objective: Objective::SumOfSquares,
        gun_weight: 0.0,
        search: SearchSettings {
            grid_points: 0,
            tolerance_v: 0.0,
        },
        tolerances: Tolerances::DEFAULT,
    };

    /// A configuration without gun, with [`Objective::SumOfSquares`],
    /// [`DEFAULT_GUN_WEIGHT`], the default search and the default tolerances; limits in V.
    #[must_use]
    pub fn new(
        thrusters: ThrusterLayout,
        coulomb: CoulombInteraction,
        chaser_voltage_max_v: f64,
        target_voltage_max_v: f64,
    ) -> Self {
        Self {
            thrusters,
            coulomb,
            chaser_voltage_max_v,
            target_voltage_max_v,
            gun: None,
            objective: Objective::default(),
            gun_weight: DEFAULT_GUN_WEIGHT,
            search: SearchSettings::default(),
            tolerances: Tolerances::DEFAULT,
        }
    }

    /// Checks the limits, the gun weight, the search settings and the tolerances
    /// (thrusters, gun and Coulomb model are validated by their own constructors).
    ///
    /// # Errors
    /// [`AllocationError::BadParameter`] or [`AllocationError::ThrusterCount`].
    pub fn validate(&self) -> Result<(), AllocationError> {
        let non_negative = |x: f64| x >= 0.0;
        check_param(
            "chaser_voltage_max_v",
            self.chaser_voltage_max_v,
            "V",
            ">= 0",
            non_negative,
        )?;
        check_param(
            "target_voltage_max_v",
            self.target_voltage_max_v,
            "V",
            ">= 0",
            non_negative,
        )?;
        check_param(
            "gun_weight",
            self.gun_weight,
            "(dimensionless)",
            "> 0",
            |x| x > 0.0,
        )?;
        crate::param::Settings::validate(&self.search)?;
        self.tolerances.validate()?;
        if self.thrusters.is_empty() {
            return Err(AllocationError::ThrusterCount {
                count: 0,
                max: MAX_THRUSTERS,
            });
        }
        Ok(())
    }

    /// Whether a current limit `current_max_a` (A) counts: at least
    /// [`Tolerances::negligible_current_ratio`] (by default [`NEGLIGIBLE_CURRENT_RATIO`])
    /// of the largest thruster's `I_max`.
    #[must_use]
    pub fn carries(&self, current_max_a: f64) -> bool {
        let scale = self
            .thrusters
            .as_slice()
            .iter()
            .map(Electrospray::current_max_a)
            .fold(0.0, f64::max);
        current_max_a >= self.tolerances.negligible_current_ratio * scale
    }

    /// The chaser potential limit actually used, V: `V_c,max` with a gun, and
    /// `min(V_c,max, min_j V_th,j)` without one (electrosprays alone cannot hold more,
    /// docs/model.md section 4).
    #[must_use]
    pub fn chaser_voltage_limit_v(&self) -> f64 {
        match self.gun {
            Some(_) => self.chaser_voltage_max_v,
            None => self
                .thrusters
                .as_slice()
                .iter()
                .map(Electrospray::v_th_v)
                .fold(self.chaser_voltage_max_v, f64::min),
        }
    }
}

/// One control step's request.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Demand {
    /// Demanded force on the chaser `m_n U`, N, chaser RTN.
    pub force_rtn_n: Vector3<f64>,
    /// Position of the target's centre relative to the chaser's centre, m, chaser RTN.
    /// Its length is the centre distance `d` (must be `>= R_t + R_c`); the Coulomb force
    /// on the chaser acts along `u = -target_from_chaser / d`.
    pub target_from_chaser_rtn_m: Vector3<f64>,
    /// Largest allowed `|V_t - V_c|`, V (>= 0), e.g. to avoid arcing before contact;
    /// `None` for no limit.
    pub max_potential_difference_v: Option<f64>,
    /// Net positive current the chaser collects from the environment `I_env`, A.
    pub environment_current_a: f64,
}

impl Demand {
    /// A demand with no potential-difference limit and no environment current.
    #[must_use]
    pub fn new(force_rtn_n: Vector3<f64>, target_from_chaser_rtn_m: Vector3<f64>) -> Self {
        Self {
            force_rtn_n,
            target_from_chaser_rtn_m,
            max_potential_difference_v: None,
            environment_current_a: 0.0,
        }
    }

    /// Checks that every number is finite and the potential-difference limit is >= 0
    /// (the distance is checked against the spheres by the Coulomb model).
    ///
    /// # Errors
    /// [`AllocationError::NonFinite`], [`AllocationError::BadParameter`].
    pub fn validate(&self) -> Result<(), AllocationError> {
        for (name, x) in [
            ("demanded force F_R (N)", self.force_rtn_n.x),
            ("demanded force F_T (N)", self.force_rtn_n.y),
            ("demanded force F_N (N)", self.force_rtn_n.z),
            ("target position R (m)", self.target_from_chaser_rtn_m.x),
            ("target position T (m)", self.target_from_chaser_rtn_m.y),
            ("target position N (m)", self.target_from_chaser_rtn_m.z),
            ("environment current I_env (A)", self.environment_current_a),
        ] {
            finite(name, x)?;
        }
        if let Some(dv) = self.max_potential_difference_v {
            check_param("max |V_t - V_c|", dv, "V", ">= 0", |x| x >= 0.0)?;
        }
        Ok(())
    }
}

/// Currents of one bipolar thruster, A.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ThrusterCurrents {
    /// Positive-ion current `I_j+ >= 0`, A.
    pub positive_a: f64,
    /// Negative-ion current `I_j- >= 0`, A.
    pub negative_a: f64,
}

/// Whether the demand was met.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum AllocationStatus {
    /// The force is met (to rounding).
    Feasible,
    /// The force cannot be met within the limits; the allocation meets it as closely as
    /// possible.
    Infeasible {
        /// `|F_demand - F_achieved|`, N.
        residual_n: f64,
    },
    /// The charge balance cannot be met (at any allowed `V_c`, or at the commanded one):
    /// the allocation carries the net current nearest `I_env` that it can, and with it
    /// meets the force as closely as possible.
    ChargeUnbalanced {
        /// `|F_demand - F_achieved|`, N (zero if the force is met).
        residual_n: f64,
        /// Charge-balance residual, A (non-zero; the same as
        /// [`Allocation::charge_balance_residual_a`]).
        charge_residual_a: f64,
    },
}

/// The result of one allocation: the command and its terms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Allocation {
    /// Chaser potential `V_c`, V.
    pub chaser_potential_v: f64,
    /// Target potential `V_t`, V (sent to the cooperative target).
    pub target_potential_v: f64,
    /// Chaser gun current `I_g`, A (zero without gun).
    pub gun_current_a: f64,
    /// Per thruster `(I+, I-)`, A, in layout order; entries past the layout are zero.
    pub thruster_currents_a: [ThrusterCurrents; MAX_THRUSTERS],
    /// Number of thrusters in the layout.
    pub thruster_count: usize,
    /// Achieved total force on the chaser, N, chaser RTN.
    pub force_rtn_n: Vector3<f64>,
    /// Achieved Coulomb force on the chaser, N, chaser RTN.
    pub coulomb_force_rtn_n: Vector3<f64>,
    /// Achieved thrust, N, chaser RTN.
    pub thrust_force_rtn_n: Vector3<f64>,
    /// `F_demand - F_achieved`, N, chaser RTN (rounding-level when feasible).
    pub force_residual_rtn_n: Vector3<f64>,
    /// Charge-balance residual `sum_j (I_j+ - I_j-) + s_g I_g - I_env`, A
    /// ([`crate::thruster::charge_balance_residual_a`]); rounding-level, except for the
    /// simplified allocator, which ignores the charge balance.
    pub charge_balance_residual_a: f64,
    /// Total propellant mass flow `sum I / (q/m)`, kg/s.
    pub mass_flow_kg_s: f64,
    /// Value of the objective ([`Objective`]): A^2 for sums of squares, A for total
    /// current.
    pub objective: f64,
    /// Whether the demand was met.
    pub status: AllocationStatus,
}

impl Allocation {
    /// The thruster currents of the layout, A, in layout order.
    #[must_use]
    pub fn thruster_currents(&self) -> &[ThrusterCurrents] {
        self.thruster_currents_a
            .get(..self.thruster_count)
            .unwrap_or(&[])
    }

    /// `|F_demand - F_achieved|`, N, when infeasible; zero when feasible.
    #[must_use]
    pub fn residual_n(&self) -> f64 {
        match self.status {
            AllocationStatus::Feasible => 0.0,
            AllocationStatus::Infeasible { residual_n }
            | AllocationStatus::ChargeUnbalanced { residual_n, .. } => residual_n,
        }
    }
}

/// One interface for the allocators.
pub trait Allocator {
    /// Voltages and currents for one demand.
    ///
    /// # Errors
    /// [`AllocationError`] for an invalid demand (NaN, intersecting spheres) or a solver
    /// failure; never a silent wrong answer. An unreachable force is not an error: it
    /// gives [`AllocationStatus::Infeasible`]; nor is a charge balance no potential can
    /// meet: [`AllocationStatus::ChargeUnbalanced`].
    fn allocate(&mut self, demand: &Demand) -> Result<Allocation, AllocationError>;

    /// The allocation at a commanded chaser potential (V, within
    /// `[-V_c,lim, V_c,lim]`): the fixed-`V_c` solve alone, without the search (e.g. to
    /// hold the potential, or to compare fixed-`V_c` solvers).
    ///
    /// # Errors
    /// As [`Allocator::allocate`]; [`AllocationError::BadParameter`] for a potential
    /// outside the limit. Where the charge cannot be balanced at it, the nearest current
    /// that can is carried: [`AllocationStatus::ChargeUnbalanced`].
    fn allocate_at(
        &mut self,
        demand: &Demand,
        chaser_potential_v: f64,
    ) -> Result<Allocation, AllocationError>;

    /// The validated configuration.
    fn config(&self) -> &AllocatorConfig;

    /// Forgets what earlier calls left behind (the warm start of
    /// [`ActiveSetAllocator`]): the next call is cold, and its result depends on its
    /// demand alone. A warm call returns the cold call's optimum to the solver tolerance;
    /// allocators without state do nothing.
    fn reset_warm_start(&mut self) {}
}
