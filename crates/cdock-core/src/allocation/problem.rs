//! The scaled fixed-`V_c` problem ([`VcProblem`]) that every fixed-`V_c` solver solves,
//! and the physical allocation of a solution ([`VcProblem::allocation`]); solutions are
//! polished first (`super::polish`).
//!
//! Variables `x_k in [0, 1]`: each available emitter polarity (those that can escape at
//! `V_c`) at `I = x_k I_max,j`, and the gun (if it can emit at `V_c`) at
//! `I_g = x_k I_g,max`. Forces are divided by the force scale `F_s = max(|F_demand|,
//! max_j I_max,j c_j(0))` and currents by `I_s = max_j I_max,j`, so every coefficient is
//! of order one (docs/model.md section 10: unscaled, clarabel returns "Solved" with answers
//! tens of times worse). The demand itself does not enter the scales: an unreachable
//! demand only makes the right-hand side large. The Coulomb force along `u` is a further variable `f_c` (in
//! units of `F_s`) in `[f_lo, f_hi]`, the range the model gives over the allowed `V_t`
//! interval.
//!
//! - force: `T x + u f_c = F_demand / F_s` (3 rows);
//! - charge: `a^T x = I_env / I_s`;
//! - bounds: `x >= 0`; per thruster `x_+ + x_- <= 1` (a *group*), the gun `x_g <= 1`;
//!   `f_lo <= f_c <= f_hi`;
//! - objective: `1/2 x^T diag(h) x + l^T x` (sum of squares: `h_k = 2 w_k (I_max,k /
//!   I_s)^2`, `l = 0`; total current: `h = 0`, `l_k = w_k I_max,k / I_s`), with `w_k = 1`
//!   for thrusters and `w_g` for the gun; `f_c` costs nothing.

use nalgebra::{ArrayStorage, SMatrix, SVector, Vector3};

use super::dense::{At, clamp};
use super::setup::Setup;
use super::{Allocation, AllocationError, MAX_THRUSTERS, Objective, ThrusterCurrents};
use crate::thruster::Polarity;

/// Most current variables of a fixed-`V_c` problem: two polarities per thruster and the gun.
pub(crate) const NX: usize = 2 * MAX_THRUSTERS + 1;
/// Most upper-bound groups: one per thruster and the gun.
pub(crate) const MAX_GROUPS: usize = MAX_THRUSTERS + 1;

/// What a current variable is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Var {
    /// Thruster `index` emitting ions of `polarity`.
    Thruster {
        /// The thruster, in layout order.
        index: usize,
        /// Its polarity.
        polarity: Polarity,
    },
    /// The chaser's gun.
    Gun,
}

/// An upper-bound group: `x_first (+ x_second) <= 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Group {
    /// The first variable.
    pub first: usize,
    /// The second, for a thruster with both polarities available.
    pub second: Option<usize>,
}

/// The scaled fixed-`V_c` problem (see the module docs).
#[derive(Debug, Clone, Copy)]
pub struct VcProblem {
    /// Chaser potential, V.
    pub vc_v: f64,
    /// Number of current variables.
    pub n: usize,
    /// What each variable is.
    pub vars: [Var; NX],
    /// Physical current of `x_k = 1`, A.
    pub unit_a: SVector<f64, NX>,
    /// Force of `x_k = 1` divided by `F_s`, chaser RTN (columns).
    pub thrust: SMatrix<f64, 3, NX>,
    /// Charge-balance coefficient of `x_k`, divided by `I_s`.
    pub charge: SVector<f64, NX>,
    /// Quadratic cost diagonal `h`.
    pub hess: SVector<f64, NX>,
    /// Linear cost `l`.
    pub lin: SVector<f64, NX>,
    /// Upper-bound groups.
    pub groups: [Group; MAX_GROUPS],
    /// Number of groups.
    pub n_groups: usize,
    /// Unit vector from the target to the chaser, chaser RTN.
    pub u: Vector3<f64>,
    /// Coulomb force range along `u`, divided by `F_s`: its lower end...
    pub coulomb_lo: f64,
    /// ...and its upper end.
    pub coulomb_hi: f64,
    /// `F_demand / F_s`, chaser RTN.
    pub force: Vector3<f64>,
    /// `I_env / I_s`.
    pub charge_target: f64,
    /// Whether some `x` in the bounds meets the charge balance.
    pub charge_feasible: bool,
}

impl VcProblem {
    /// The problem at chaser potential `vc` (V, within the allowed interval).
    #[inline]
    pub fn new(setup: &Setup<'_>, vc: f64) -> Result<Self, AllocationError> {
        let mut p = Self::EMPTY;
        p.fill(setup, vc)?;
        Ok(p)
    }

    /// Whether the charge can be balanced at `vc` ([`VcProblem::charge_feasible`] of
    /// [`VcProblem::new`]), with the problem in this function's frame only.
    ///
    /// # Errors
    /// As [`VcProblem::new`].
    #[inline(never)]
    pub(crate) fn charge_feasible_at(setup: &Setup<'_>, vc: f64) -> Result<bool, AllocationError> {
        let mut p = Self::EMPTY;
        p.fill(setup, vc)?;
        Ok(p.charge_feasible)
    }

    /// No variables, all zero (what [`VcProblem::fill`] overwrites).
    pub(crate) const EMPTY: Self = Self {
        vc_v: 0.0,
        n: 0,
        vars: [Var::Gun; NX],
        unit_a: SVector::from_array_storage(ArrayStorage([[0.0; NX]; 1])),
        thrust: SMatrix::from_array_storage(ArrayStorage([[0.0; 3]; NX])),
        charge: SVector::from_array_storage(ArrayStorage([[0.0; NX]; 1])),
        hess: SVector::from_array_storage(ArrayStorage([[0.0; NX]; 1])),
        lin: SVector::from_array_storage(ArrayStorage([[0.0; NX]; 1])),
        groups: [Group {
            first: 0,
            second: None,
        }; MAX_GROUPS],
        n_groups: 0,
        u: Vector3::new(0.0, 0.0, 0.0),
        coulomb_lo: 0.0,
        coulomb_hi: 0.0,
        force: Vector3::new(0.0, 0.0, 0.0),
        charge_target: 0.0,
        charge_feasible: false,
    };

    /// [`VcProblem::new`] written into `self` (no copy of the problem on the stack); on
    /// an error `self` holds a partial problem.
    ///
    /// # Errors
    /// As [`VcProblem::new`].
    #[inline(never)]
    pub fn fill(&mut self, setup: &Setup<'_>, vc: f64) -> Result<(), AllocationError> {
        let config = setup.config;
        let negligible = config.tolerances.negligible_current_ratio;
        let (f_s, i_s) = (setup.force_scale_n, setup.current_scale_a);
        let p = self;
        *p = Self {
            vc_v: vc,
            n: 0,
            vars: [Var::Gun; NX],
            unit_a: SVector::zeros(),
            thrust: SMatrix::zeros(),
            charge: SVector::zeros(),
            hess: SVector::zeros(),
            lin: SVector::zeros(),
            groups: [Group {
                first: 0,
                second: None,
            }; MAX_GROUPS],
            n_groups: 0,
            u: setup.u,
            coulomb_lo: 0.0,
            coulomb_hi: 0.0,
            force: setup.scaled_demand(),
            charge_target: setup.demand.environment_current_a / i_s,
            charge_feasible: false,
        };
        for (index, t) in config.thrusters.as_slice().iter().enumerate() {
            let mut group: Option<Group> = None;
            let counts = t.current_max_a() >= negligible * i_s;
            for polarity in [Polarity::Positive, Polarity::Negative] {
                let c = t.thrust_coefficient_n_per_a(polarity, vc)?;
                if c > 0.0 && counts {
                    let k = p.push(
                        Var::Thruster { index, polarity },
                        t.current_max_a(),
                        t.direction_body() * (c * t.current_max_a() / f_s),
                        polarity.kappa() * t.current_max_a() / i_s,
                        1.0,
                        config.objective,
                        i_s,
                    );
                    group = Some(match group {
                        None => Group {
                            first: k,
                            second: None,
                        },
                        Some(g) => Group {
                            first: g.first,
                            second: Some(k),
                        },
                    });
                }
            }
            if let Some(g) = group {
                p.push_group(g);
            }
        }
        let gun_counts = |g: &crate::thruster::ChargeGun| {
            g.can_emit(vc) && g.current_max_a() >= negligible * i_s
        };
        if let Some(gun) = config.gun.filter(gun_counts) {
            let k = p.push(
                Var::Gun,
                gun.current_max_a(),
                Vector3::zeros(),
                gun.kind().sign() * gun.current_max_a() / i_s,
                config.gun_weight,
                config.objective,
                i_s,
            );
            p.push_group(Group {
                first: k,
                second: None,
            });
        }
        let (f_lo, f_hi) = setup.coulomb_range_n(vc);
        p.coulomb_lo = f_lo / f_s;
        p.coulomb_hi = f_hi / f_s;
        p.charge_feasible = p.charge_reachable(config.tolerances.charge_reach_slack);
        if p.charge_pinned() {
            // Every current carries charge of one sign and none may flow: the only
            // feasible currents are zero (e.g. below -V_th with an electron gun, where
            // only negative ions escape). Without them the problem keeps the Coulomb
            // force alone; the lower bounds of `bound` see the same.
            p.n = 0;
            p.n_groups = 0;
        }
        Ok(())
    }

    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        var: Var,
        unit_a: f64,
        thrust: Vector3<f64>,
        charge: f64,
        weight: f64,
        objective: Objective,
        i_s: f64,
    ) -> usize {
        let k = self.n;
        if let Some(slot) = self.vars.get_mut(k) {
            *slot = var;
            self.unit_a.put(k, 0, unit_a);
            self.thrust.set_column(k, &thrust);
            self.charge.put(k, 0, charge);
            let ratio = unit_a / i_s;
            match objective {
                Objective::SumOfSquares => self.hess.put(k, 0, 2.0 * weight * ratio * ratio),
                Objective::TotalCurrent => self.lin.put(k, 0, weight * ratio),
            }
            self.n += 1;
        }
        k
    }

    fn push_group(&mut self, group: Group) {
        if let Some(slot) = self.groups.get_mut(self.n_groups) {
            *slot = group;
            self.n_groups += 1;
        }
    }

    /// The same problem for another demand of the same allocator at the same `V_c`: only
    /// the demand's terms change (force, charge target, direction `u`, Coulomb range);
    /// the currents' coefficients depend on `V_c` and the configuration alone. `false`
    /// (and nothing changed) when the new charge target pins the currents at zero, or the
    /// old one did, since the variables then differ.
    pub fn refresh_demand(&mut self, setup: &Setup<'_>) -> bool {
        let (f_s, i_s) = (setup.force_scale_n, setup.current_scale_a);
        let charge_target = setup.demand.environment_current_a / i_s;
        if self.n == 0 || charge_target == 0.0 && self.charge_pinned() {
            return false;
        }
        self.charge_target = charge_target;
        self.force = setup.scaled_demand();
        self.u = setup.u;
        let (f_lo, f_hi) = setup.coulomb_range_n(self.vc_v);
        self.coulomb_lo = f_lo / f_s;
        self.coulomb_hi = f_hi / f_s;
        self.charge_feasible = self.charge_reachable(setup.config.tolerances.charge_reach_slack);
        true
    }

    /// The upper-bound groups in use.
    pub fn groups(&self) -> &[Group] {
        self.groups.get(..self.n_groups).unwrap_or(&[])
    }

    /// Whether the Coulomb force is fixed at this `V_c` (`f_lo = f_hi`, e.g. `V_c = 0` for
    /// the bilinear models).
    pub fn coulomb_fixed(&self) -> bool {
        self.coulomb_hi <= self.coulomb_lo
    }

    /// The scaled cost `J = 1/2 x^T diag(h) x + l^T x` of currents `x`.
    pub fn cost(&self, x: &SVector<f64, NX>) -> f64 {
        (0..self.n)
            .map(|k| {
                let xk = x.at(k, 0);
                0.5 * self.hess.at(k, 0) * xk * xk + self.lin.at(k, 0) * xk
            })
            .sum::<f64>()
    }

    /// The curvature and slope `(h'_k, l'_k)` of current `k` in the cost of the
    /// least-residual problem: the problem's own `(h_k, 0)` for a sum of squares, and
    /// `(1, l_k)` for total current (a linear cost made strictly convex).
    pub fn least_residual_cost(&self, k: usize) -> (f64, f64) {
        if self.hess.at(k, 0) > 0.0 {
            (self.hess.at(k, 0), 0.0)
        } else {
            (1.0, self.lin.at(k, 0))
        }
    }

    /// Whether `a^T x = I_env / I_s` has a solution within the bounds: each group adds
    /// `[min(0, a_k), max(0, a_k)]` over its members (to `slack` times `1 +` the
    /// interval's width, scaled).
    fn charge_reachable(&self, slack: f64) -> bool {
        let (mut lo, mut hi) = (0.0, 0.0);
        for g in self.groups() {
            let a1 = self.charge.at(g.first, 0);
            let a2 = g.second.map_or(0.0, |k| self.charge.at(k, 0));
            lo += a1.min(a2).min(0.0);
            hi += a1.max(a2).max(0.0);
        }
        let slack = slack * (1.0 + hi - lo);
        self.charge_target >= lo - slack && self.charge_target <= hi + slack
    }

    /// Whether the charge balance can only be met with every current at zero: all
    /// charge coefficients of one sign (or zero) and `I_env = 0`.
    fn charge_pinned(&self) -> bool {
        let coefficients = self.charge.iter().take(self.n);
        let all_non_negative = coefficients.clone().all(|&a| a >= 0.0);
        let all_non_positive = self.charge.iter().take(self.n).all(|&a| a <= 0.0);
        self.n > 0 && self.charge_target == 0.0 && (all_non_negative || all_non_positive)
    }

    /// `|T x + u f_c - F|`, scaled units.
    #[cfg(feature = "clarabel")]
    pub fn force_residual(&self, x: &SVector<f64, NX>, coulomb: f64) -> f64 {
        let n = self.n;
        (self.thrust.columns(0, n) * x.rows(0, n) + self.u * coulomb - self.force).norm()
    }

    /// The physical allocation for scaled currents `x` and Coulomb force `f_c` (units of
    /// `F_s`): currents clamped into their bounds (a rounding-level change), `V_t` from
    /// the Coulomb model. Out of line, so that its arrays are not in every caller's frame.
    #[inline(never)]
    pub fn allocation(
        &self,
        setup: &Setup<'_>,
        x: &SVector<f64, NX>,
        coulomb: f64,
        met: bool,
    ) -> Result<Allocation, AllocationError> {
        let mut currents = [ThrusterCurrents::default(); MAX_THRUSTERS];
        let mut gun = 0.0;
        for (k, var) in self.vars.iter().take(self.n).enumerate() {
            let current = x.at(k, 0).clamp(0.0, 1.0) * self.unit_a.at(k, 0);
            match *var {
                Var::Thruster { index, polarity } => {
                    if let Some(c) = currents.get_mut(index) {
                        match polarity {
                            Polarity::Positive => c.positive_a = current,
                            Polarity::Negative => c.negative_a = current,
                        }
                    }
                }
                Var::Gun => gun = current,
            }
        }
        // x_+ + x_- <= 1 may be exceeded by rounding: scale the pair back into the limit.
        for (c, t) in currents
            .iter_mut()
            .zip(setup.config.thrusters.as_slice().iter())
        {
            let total = c.positive_a + c.negative_a;
            if total > t.current_max_a() {
                let factor = t.current_max_a() / total;
                c.positive_a *= factor;
                c.negative_a *= factor;
            }
        }
        let f_c = clamp(
            coulomb,
            self.coulomb_lo,
            self.coulomb_hi.max(self.coulomb_lo),
        ) * setup.force_scale_n;
        let vt = setup.target_potential_v(f_c, self.vc_v);
        setup.allocation(self.vc_v, vt, &currents, gun, met)
    }
}
