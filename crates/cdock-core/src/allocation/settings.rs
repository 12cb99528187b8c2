//! What the allocators are told: the scenario's search settings ([`SearchSettings`], the
//! `[allocation.search]` table) and, beside them, every tolerance, weight and iteration
//! cap of the solvers in one struct ([`Tolerances`], as clarabel keeps all of its own in
//! `DefaultSettings`). The defaults are the values the allocators were tuned and tested
//! with; the capacities of the fixed-size arrays (the search's cuts, pieces and
//! evaluations, [`super::MAX_THRUSTERS`]) are constants of the modules they size.

use crate::check::check_param;

use super::AllocationError;

crate::param::settings! {
    /// The outer search over the chaser potential `V_c`: a branch and bound over the segments between breakpoints, proved optimal within 1e-7 relative by lower bounds from each solve's multipliers (warm-started from the previous control step).
    #[derive(Copy)]
    pub struct SearchSettings {
        /// Uniform grid points over `[-V_c,lim, V_c,lim]` of the eq 71 (`simplified`) allocator's grid search, used when a potential-difference limit applies; the certified search of the other allocators needs no grid.
        grid_points: u32 = 24; "-", crate::param::Range::new("3 to 64", |n| (3.0..=64.0).contains(&n)), crate::param::DefaultKind::Value,
        /// Width below which the search stops splitting an interval of `V_c` (and Brent's and golden-section refinement stop).
        tolerance_v: f64 = 1e-3; "V", crate::param::Range::POSITIVE, crate::param::DefaultKind::Value,
    }
}

/// Most uniform grid points [`SearchSettings::grid_points`] may ask for.
pub const MAX_GRID_POINTS: usize = 64;

/// Currents (a thruster's `I_max`, the gun's `I_g,max`) below this fraction of the
/// largest thruster's `I_max` (dimensionless) are left out of the allocation: their
/// charge and thrust are below the rounding of the scaled problem, and their near-zero
/// curvature in the scaled objective can make the fixed-`V_c` solvers fail (issue 14's
/// property test met a 5 pA gun beside 10 mA emitters failing). The default of
/// [`Tolerances::negligible_current_ratio`].
pub const NEGLIGIBLE_CURRENT_RATIO: f64 = Tolerances::DEFAULT.negligible_current_ratio;

/// How far short of a cut-off point the segment on its working side ends, V: the default
/// of [`Tolerances::open_limit_margin_v`].
pub const OPEN_LIMIT_MARGIN_V: f64 = Tolerances::DEFAULT.open_limit_margin_v;

/// Default gun weight `w_g` (dimensionless): a gun ampere costs 1/1000 of a thruster
/// ampere, so the gun carries the charge wherever it can.
pub const DEFAULT_GUN_WEIGHT: f64 = 1e-3;

/// The tolerances, weights and iteration caps of the allocators, with their defaults
/// ([`Tolerances::DEFAULT`]). "Scaled" units are those of the scaled fixed-`V_c` problem
/// (`super::problem`): currents in units of their maxima (charge rows in units of
/// `I_s = max_j I_max,j`), forces in units of the force scale `F_s`, objectives in those
/// units squared (sum of squares) or plain (total current). Part of
/// [`AllocatorConfig`](super::AllocatorConfig), checked by [`Tolerances::validate`]; not a
/// scenario table (the scenario sets [`SearchSettings`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    // The problem.
    /// Currents below this fraction of the largest thruster's `I_max` are left out
    /// (dimensionless, in `[0, 1)`; [`NEGLIGIBLE_CURRENT_RATIO`]).
    pub negligible_current_ratio: f64,
    /// A demanded force enters the fixed-`V_c` problems capped at this many times the most
    /// an allocation reaches (dimensionless, >= 1): the active-set QP fails from about
    /// 1e12 times the reach on and strays from the least-residual corner by 0.5 % at 1e8
    /// times; at 1e3 both solvers meet it to 1e-8 (`tests/allocation/extreme_demand.rs`).
    pub max_scaled_demand: f64,
    /// The charge balance counts as reachable within this fraction of `1 +` the width of
    /// the net-current interval (dimensionless, scaled charge rows).
    pub charge_reach_slack: f64,

    // The certified search.
    /// How far short of a cut-off point the segment on its working side ends, V (> 0).
    pub open_limit_margin_v: f64,
    /// Relative optimality gap of the pruning test (dimensionless, >= 0).
    pub gap_rel: f64,
    /// Absolute optimality gap of the pruning test (scaled objective, >= 0).
    pub gap_abs: f64,
    /// A least-residual cut proves the force unreachable when it bounds `|r|^2 / 2` above
    /// this (scaled force squared, >= 0; the default is a residual of 1e-9 `F_s`).
    pub unreachable_residual: f64,
    /// Most pieces one search visits (a safety cap: a search that reaches it returns its
    /// best point without a certificate; >= 1).
    pub max_visits: usize,
    /// How many search tolerances inward of a segment end the final probe looks
    /// (dimensionless, > 0).
    pub end_probe_steps: f64,
    /// Iterations of Brent's minimisation in one valley (>= 1).
    pub max_brent_iterations: usize,
    /// Weight `delta` of the current in the least-residual problem (scaled, > 0); the
    /// fixed-`V_c` solvers and the lower bounds use the same.
    pub least_residual_weight: f64,

    // The polish of a solution (least-norm correction of the equality residuals).
    /// Correction rounds, each followed by clamping into the bounds (>= 1).
    pub polish_rounds: usize,
    /// The polish stops when no equality residual exceeds this (scaled, > 0).
    pub polish_done: f64,
    /// Diagonal regularisation of the polish's Gram matrix, relative to its largest
    /// diagonal entry (dimensionless, > 0).
    pub polish_regularisation: f64,

    // The active-set (Goldfarb-Idnani) QP.
    /// A constraint is violated below this slack (scaled, unit-length rows; > 0).
    pub qp_feasibility: f64,
    /// A new constraint normal is linearly dependent on the active ones when its component
    /// outside their span is below this fraction of its size (dimensionless, > 0).
    pub qp_dependence: f64,
    /// A constraint row shorter than this is treated as zero (scaled, > 0).
    pub qp_zero_row: f64,
    /// Proximal weight `rho` of the total-current LP iterations (scaled, > 0).
    pub proximal_weight: f64,
    /// Most proximal iterations of the LP (>= 1).
    pub proximal_max_iterations: usize,
    /// The proximal iterations stop when no scaled current moves by more than this (the
    /// last, unit-weight step then removes what is left; > 0).
    pub proximal_tolerance: f64,

    // The hot start of the active-set QP from the previous working set.
    /// Primal tolerance of its optimality check (scaled, > 0).
    pub hot_primal: f64,
    /// Dual tolerance of its optimality check (scaled, > 0).
    pub hot_dual: f64,
    /// A current at most this counts as at zero, a group within this of its limit as at
    /// its limit, when a working set is read off a solution (scaled, > 0).
    pub hot_active: f64,

    // The clarabel reference (feature `clarabel`).
    /// Clarabel's gap and feasibility tolerances (`tol_gap_abs`, `tol_gap_rel`,
    /// `tol_feas`, `tol_infeas_abs`, `tol_infeas_rel`; scaled, > 0).
    pub clarabel_tolerance: f64,
    /// Clarabel's iteration limit (`max_iter`, >= 1).
    pub clarabel_max_iterations: u32,
    /// Weight `lambda` of the residual norm in the least-current refinement (scaled, > 0).
    pub clarabel_residual_weight: f64,
    /// The refinement is kept when its residual exceeds the least one by at most this
    /// fraction (dimensionless, >= 0)...
    pub clarabel_residual_slack: f64,
    /// ...plus this (scaled force, >= 0).
    pub clarabel_residual_floor: f64,
    /// A solution that met the force keeps that status only if the polish brings the
    /// force residual below this (scaled force, > 0).
    pub clarabel_polished: f64,
    /// When the meet-the-force QP stalls, the force counts as met if the least residual
    /// is below this (scaled force, > 0); the polish then closes it.
    pub clarabel_met: f64,

    // The grid search of the eq 71 allocator and of the degraded allocation.
    /// Cap on golden-section iterations (>= 1; the search tolerance is normally met in
    /// about 30).
    pub golden_max_iterations: usize,
    /// The second local minimum of the grid is refined only if its grid value (residual,
    /// or objective when both meet the force) is within this fraction of the best one's
    /// (dimensionless, >= 0).
    pub valley_margin: f64,

    // The layout check (`ThrusterLayout::one_sided_direction`, which has no
    // configuration and uses the defaults).
    /// Tolerance of the cone test on unit directions: coefficients, determinants
    /// (dimensionless, > 0).
    pub cone_tolerance: f64,
    /// Largest distance of a cone combination from its target direction (dimensionless,
    /// > 0).
    pub cone_residual: f64,
}

impl Tolerances {
    /// The defaults: the values the allocators were tuned and tested with.
    pub const DEFAULT: Self = Self {
        negligible_current_ratio: 1e-9,
        max_scaled_demand: 1e3,
        charge_reach_slack: 1e-12,
        open_limit_margin_v: 1.0,
        gap_rel: 1e-7,
        gap_abs: 1e-18,
        unreachable_residual: 0.5e-18,
        max_visits: 4096,
        end_probe_steps: 10.0,
        max_brent_iterations: 60,
        least_residual_weight: 1e-8,
        polish_rounds: 4,
        polish_done: 1e-16,
        polish_regularisation: 1e-14,
        qp_feasibility: 1e-11,
        qp_dependence: 1e-12,
        qp_zero_row: 1e-14,
        proximal_weight: 1e-3,
        proximal_max_iterations: 50,
        proximal_tolerance: 1e-10,
        hot_primal: 1e-12,
        hot_dual: 1e-12,
        hot_active: 1e-12,
        clarabel_tolerance: 1e-8,
        clarabel_max_iterations: 1000,
        clarabel_residual_weight: 1e4,
        clarabel_residual_slack: 1e-7,
        clarabel_residual_floor: 1e-12,
        clarabel_polished: 1e-12,
        clarabel_met: 1e-9,
        golden_max_iterations: 200,
        valley_margin: 0.25,
        cone_tolerance: 1e-9,
        cone_residual: 1e-6,
    };

    /// Checks every field against the range its documentation states.
    ///
    /// # Errors
    /// [`AllocationError::BadParameter`] naming the first field out of range (or not
    /// finite).
    pub fn validate(&self) -> Result<(), AllocationError> {
        const SCALED: &str = "(scaled units)";
        const NONE: &str = "(dimensionless)";
        check_param(
            "tolerances.negligible_current_ratio",
            self.negligible_current_ratio,
            NONE,
            "in [0, 1)",
            |x| (0.0..1.0).contains(&x),
        )?;
        check_param(
            "tolerances.max_scaled_demand",
            self.max_scaled_demand,
            NONE,
            ">= 1",
            |x| x >= 1.0,
        )?;
        for (name, value, unit) in [
            (
                "tolerances.open_limit_margin_v",
                self.open_limit_margin_v,
                "V",
            ),
            ("tolerances.end_probe_steps", self.end_probe_steps, NONE),
            (
                "tolerances.least_residual_weight",
                self.least_residual_weight,
                SCALED,
            ),
            ("tolerances.polish_done", self.polish_done, SCALED),
            (
                "tolerances.polish_regularisation",
                self.polish_regularisation,
                NONE,
            ),
            ("tolerances.qp_feasibility", self.qp_feasibility, SCALED),
            ("tolerances.qp_dependence", self.qp_dependence, NONE),
            ("tolerances.qp_zero_row", self.qp_zero_row, SCALED),
            ("tolerances.proximal_weight", self.proximal_weight, SCALED),
            (
                "tolerances.proximal_tolerance",
                self.proximal_tolerance,
                SCALED,
            ),
            ("tolerances.hot_primal", self.hot_primal, SCALED),
            ("tolerances.hot_dual", self.hot_dual, SCALED),
            ("tolerances.hot_active", self.hot_active, SCALED),
            (
                "tolerances.clarabel_tolerance",
                self.clarabel_tolerance,
                SCALED,
            ),
            (
                "tolerances.clarabel_residual_weight",
                self.clarabel_residual_weight,
                SCALED,
            ),
            (
                "tolerances.clarabel_polished",
                self.clarabel_polished,
                SCALED,
            ),
            ("tolerances.clarabel_met", self.clarabel_met, SCALED),
            ("tolerances.cone_tolerance", self.cone_tolerance, NONE),
            ("tolerances.cone_residual", self.cone_residual, NONE),
        ] {
            check_param(name, value, unit, "> 0", |x| x > 0.0)?;
        }
        for (name, value, unit) in [
            (
                "tolerances.charge_reach_slack",
                self.charge_reach_slack,
                NONE,
            ),
            ("tolerances.gap_rel", self.gap_rel, NONE),
            ("tolerances.gap_abs", self.gap_abs, SCALED),
            (
                "tolerances.unreachable_residual",
                self.unreachable_residual,
                SCALED,
            ),
            (
                "tolerances.clarabel_residual_slack",
                self.clarabel_residual_slack,
                NONE,
            ),
            (
                "tolerances.clarabel_residual_floor",
                self.clarabel_residual_floor,
                SCALED,
            ),
            ("tolerances.valley_margin", self.valley_margin, NONE),
        ] {
            check_param(name, value, unit, ">= 0", |x| x >= 0.0)?;
        }
        for (name, count) in [
            ("tolerances.max_visits", self.max_visits),
            ("tolerances.max_brent_iterations", self.max_brent_iterations),
            ("tolerances.polish_rounds", self.polish_rounds),
            (
                "tolerances.proximal_max_iterations",
                self.proximal_max_iterations,
            ),
            (
                "tolerances.clarabel_max_iterations",
                self.clarabel_max_iterations as usize,
            ),
            (
                "tolerances.golden_max_iterations",
                self.golden_max_iterations,
            ),
        ] {
            // A count is reported as a float, the error's value type (exact below 2^53).
            #[allow(clippy::cast_precision_loss)]
            let value = count as f64;
            check_param(name, value, "(count)", ">= 1", |x| x >= 1.0)?;
        }
        Ok(())
    }
}

impl Default for Tolerances {
    fn default() -> Self {
        Self::DEFAULT
    }
}
