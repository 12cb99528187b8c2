//! What every allocator shares: the geometry and scales of one demand ([`Setup`]), the
//! scaled fixed-`V_c` problem ([`VcProblem`]) and the physical [`Allocation`] rebuilt
//! from currents and potentials ([`Setup::allocation`]).
//!
//! ## The scaled fixed-`V_c` problem
//! Variables `x_k in [0, 1]`: each available emitter polarity (those that can escape at
//! `V_c`) at `I = x_k I_max,j`, and the gun (if it can emit at `V_c`) at
//! `I_g = x_k I_g,max`. Forces are divided by the force scale `F_s = max(|F_demand|,
//! max_j I_max,j c_j(0))` and currents by `I_s = max_j I_max,j`, so every coefficient is
//! of order one (MODEL.md section 10: unscaled, clarabel returns "Solved" with answers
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

use nalgebra::{SMatrix, SVector, Vector3};

use super::dense::At;

use super::{
    Allocation, AllocationError, AllocationStatus, AllocatorConfig, Demand, MAX_THRUSTERS,
    Objective, ThrusterCurrents,
};
use crate::coulomb::CoulombError;
use crate::thruster::{GunKind, Polarity, charge_balance_residual_a};

/// Most current variables of a fixed-`V_c` problem: two polarities per thruster and the gun.
pub(crate) const NX: usize = 2 * MAX_THRUSTERS + 1;
/// Most upper-bound groups: one per thruster and the gun.
pub(crate) const MAX_GROUPS: usize = MAX_THRUSTERS + 1;
/// Columns of the polishing step: the currents and `f_c`.
const NV_POLISH: usize = NX + 1;
/// Correction rounds of [`VcProblem::polish`] (each followed by clamping into the bounds).
const POLISH_ROUNDS: usize = 4;
/// [`VcProblem::polish`] stops when no equality residual exceeds this (scaled units).
const POLISH_DONE: f64 = 1e-16;
/// Most breakpoints of the `V_c` search: `0`, `+-V_th,j`, the gun's emission limit.
pub(crate) const MAX_BREAKPOINTS: usize = 2 * MAX_THRUSTERS + 2;

/// What a current variable is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Var {
    /// Thruster `index` emitting ions of `polarity`.
    Thruster { index: usize, polarity: Polarity },
    /// The chaser's gun.
    Gun,
}

/// An upper-bound group: `x_first (+ x_second) <= 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Group {
    pub first: usize,
    pub second: Option<usize>,
}

/// How far beyond the reach a demanded force goes into the fixed-`V_c` problems
/// ([`Setup::scaled_demand`]): up to this many times the most an allocation reaches. The
/// active-set QP fails from about 1e12 times the reach on and strays from the
/// least-residual corner by 0.5 % at 1e8 times; at 1e3 both solvers meet it to 1e-8
/// (`tests/allocation/extreme_demand.rs`).
pub(crate) const MAX_SCALED_DEMAND: f64 = 1e3;

/// Geometry, Coulomb form and scales of one demand, computed once per allocation.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Setup<'a> {
    pub config: &'a AllocatorConfig,
    pub demand: &'a Demand,
    /// Unit vector from the target to the chaser, chaser RTN.
    pub u: Vector3<f64>,
    /// Coulomb force along `u` (N, repulsive positive) as a quadratic form in the
    /// potentials: `f = q_tt V_t^2 + 2 q_tc V_t V_c + q_cc V_c^2`, coefficients in N/V^2.
    q_tt: f64,
    q_tc: f64,
    q_cc: f64,
    /// Force scale `F_s`, N.
    pub force_scale_n: f64,
    /// Current scale `I_s`, A.
    pub current_scale_a: f64,
    /// The allowed `V_c` is `[-vc_limit_v, vc_limit_v]`, V.
    pub vc_limit_v: f64,
}

impl<'a> Setup<'a> {
    /// Checks a commanded chaser potential `vc`, V, against `[-V_c,lim, V_c,lim]`.
    ///
    /// # Errors
    /// [`AllocationError::BadParameter`] for `vc` outside the limit (or not finite).
    pub(crate) fn check_commanded(&self, vc: f64) -> Result<f64, AllocationError> {
        let limit = self.vc_limit_v;
        Ok(crate::check::check_param(
            "commanded V_c",
            vc,
            "V",
            "within [-V_c,lim, V_c,lim]",
            |v| v.abs() <= limit,
        )?)
    }

    /// The demanded force in units of `F_s`, its length capped at [`MAX_SCALED_DEMAND`]
    /// times the most any allocation could reach ([`Setup::reach_scaled`], at least 1). A
    /// demand beyond any reach (a controller far from its reference asks for up to 1e10 N
    /// of a 1e-4 N actuator) keeps its direction but no longer swamps the least-residual
    /// QP, whose solver fails at squared residuals of 1e28. The least-residual allocation (the point of the
    /// reachable set nearest the demand) then moves by at most about 1e-3 of the reach
    /// (none where the demand's direction meets a corner of the set); the reported
    /// residual is against the demand as given. Demands within the cap are untouched, bit
    /// for bit.
    pub(crate) fn scaled_demand(&self) -> Vector3<f64> {
        let f = self.demand.force_rtn_n / self.force_scale_n;
        // The largest component first: the norm of a 1e200 vector would overflow.
        let largest = f.amax();
        if largest <= MAX_SCALED_DEMAND {
            return f;
        }
        let direction = f / largest;
        let norm = direction.norm() * largest;
        let cap = MAX_SCALED_DEMAND * self.reach_scaled().max(1.0);
        if norm > cap {
            direction * (cap / direction.norm())
        } else {
            f
        }
    }

    /// An upper bound of the force any allocation reaches, in units of `F_s`: every
    /// emitter at its largest thrust over the polarities and `V_c = +-V_c,lim`, plus the
    /// largest Coulomb force over `V_c in {-V_c,lim, 0, V_c,lim}` (the force is quadratic
    /// in the potentials, so this is its order of magnitude, which is all the cap needs).
    fn reach_scaled(&self) -> f64 {
        let lim = self.vc_limit_v;
        let mut thrust = 0.0;
        for t in self.config.thrusters.as_slice() {
            let mut best: f64 = 0.0;
            for polarity in [Polarity::Positive, Polarity::Negative] {
                for vc in [-lim, 0.0, lim] {
                    let c = t.thrust_coefficient_n_per_a(polarity, vc).unwrap_or(0.0);
                    best = best.max(c);
                }
            }
            thrust += best * t.current_max_a();
        }
        let mut coulomb: f64 = 0.0;
        for vc in [-lim, 0.0, lim] {
            let (lo, hi) = self.coulomb_range_n(vc);
            coulomb = coulomb.max(lo.abs()).max(hi.abs());
        }
        (thrust + coulomb) / self.force_scale_n
    }

    /// Validates the demand and computes the per-demand quantities.
    pub fn new(config: &'a AllocatorConfig, demand: &'a Demand) -> Result<Self, AllocationError> {
        demand.validate()?;
        let target = demand.target_from_chaser_rtn_m;
        let origin = Vector3::zeros();
        let interaction = &config.coulomb;
        // force() checks the distance against the spheres before anything divides by it.
        let unit_force = interaction.force(&target, &origin, 1.0, 1.0)?;
        let distance_m = unit_force.distance_m;
        let u = -target / distance_m;
        // The bilinear models give beta directly; otherwise (two-sphere) the force is a
        // quadratic form in (V_t, V_c), read off by polarisation of the model's own force.
        let (q_tt, q_tc, q_cc) = match interaction.force_coefficient_n_per_v2(distance_m) {
            Ok(beta) => (0.0, 0.5 * beta, 0.0),
            Err(CoulombError::NotBilinear) => {
                let along = |v_t: f64, v_c: f64| -> Result<f64, AllocationError> {
                    Ok(interaction
                        .force(&target, &origin, v_t, v_c)?
                        .on_chaser_eci_n
                        .dot(&u))
                };
                let f_t = along(1.0, 0.0)?;
                let f_c = along(0.0, 1.0)?;
                let f_both = unit_force.on_chaser_eci_n.dot(&u);
                (f_t, 0.5 * (f_both - f_t - f_c), f_c)
            }
            Err(e) => return Err(e.into()),
        };
        let thrusters = config.thrusters.as_slice();
        let mut force_scale_n: f64 = 0.0;
        let mut current_scale_a: f64 = 0.0;
        for t in thrusters {
            let c0 = t.thrust_coefficient_n_per_a(Polarity::Positive, 0.0)?;
            force_scale_n = force_scale_n.max(c0 * t.current_max_a());
            current_scale_a = current_scale_a.max(t.current_max_a());
        }
        let mut vc_limit_v = config.chaser_voltage_limit_v();
        if let Some(dv) = demand.max_potential_difference_v {
            vc_limit_v = vc_limit_v.min(config.target_voltage_max_v + dv);
        }
        Ok(Self {
            config,
            demand,
            u,
            q_tt,
            q_tc,
            q_cc,
            force_scale_n,
            current_scale_a,
            vc_limit_v,
        })
    }

    /// Points where the fixed-`V_c` problem changes form inside the allowed interval: `0`,
    /// `+-V_th,j` (a polarity cuts off) and the gun's emission limit; V. Returns the array
    /// and how many entries are used.
    pub fn breakpoints(&self) -> ([f64; MAX_BREAKPOINTS], usize) {
        let mut points = [0.0; MAX_BREAKPOINTS];
        let mut count = 1; // points[0] = 0 V
        let gun_limit = self
            .config
            .gun
            .map(|g| -g.kind().sign() * g.beam_energy_ev());
        let candidates = self
            .config
            .thrusters
            .as_slice()
            .iter()
            .flat_map(|t| [t.v_th_v(), -t.v_th_v()])
            .chain(gun_limit);
        for v in candidates {
            if v.abs() < self.vc_limit_v {
                if let Some(slot) = points.get_mut(count) {
                    *slot = v;
                    count += 1;
                }
            }
        }
        (points, count)
    }

    /// The form of the fixed-`V_c` problem at `vc` (V): a bit per thruster polarity that
    /// can emit there and one for the gun. The form is constant between breakpoints.
    pub fn form(&self, vc: f64) -> Result<u32, AllocationError> {
        let mut bits = 0_u32;
        let mut bit = 1_u32;
        for t in self.config.thrusters.as_slice() {
            for polarity in [Polarity::Positive, Polarity::Negative] {
                if t.thrust_coefficient_n_per_a(polarity, vc)? > 0.0 {
                    bits |= bit;
                }
                bit <<= 1;
            }
        }
        if self.config.gun.is_some_and(|g| g.can_emit(vc)) {
            bits |= bit;
        }
        Ok(bits)
    }

    /// A Lipschitz constant (N/V) of the ends of the Coulomb range
    /// ([`Setup::coulomb_range_n`]) in `V_c`: zero for the bilinear models (whose range
    /// over an interval is found exactly), else the largest `|df/dV_t| + |df/dV_c|` over
    /// the allowed potentials (the `V_t` interval moves at most one volt per volt).
    pub fn coulomb_lipschitz_n_per_v(&self) -> f64 {
        if self.q_tt == 0.0 && self.q_cc == 0.0 {
            return 0.0;
        }
        let (t, c) = (self.config.target_voltage_max_v, self.vc_limit_v);
        let (a, b, d) = (self.q_tt.abs(), self.q_tc.abs(), self.q_cc.abs());
        2.0 * (a * t + b * c) + 2.0 * (b * t + d * c)
    }

    /// Allowed target potentials at chaser potential `vc` (V): `[-V_t,max, V_t,max]`,
    /// narrowed to `[vc - dV, vc + dV]` when the demand limits the difference; V.
    pub fn target_interval_v(&self, vc: f64) -> (f64, f64) {
        let vt_max = self.config.target_voltage_max_v;
        let (mut lo, mut hi) = (-vt_max, vt_max);
        if let Some(dv) = self.demand.max_potential_difference_v {
            lo = lo.max(vc - dv);
            hi = hi.min(vc + dv);
        }
        // At the end of the V_c interval the two may cross by rounding.
        if lo > hi {
            let mid = 0.5 * (lo + hi);
            (mid, mid)
        } else {
            (lo, hi)
        }
    }

    /// Coulomb force along `u` (N) at potentials `V_t`, `V_c` (V), from the quadratic form.
    fn coulomb_along_u_n(&self, vt: f64, vc: f64) -> f64 {
        self.q_tt * vt * vt + 2.0 * self.q_tc * vt * vc + self.q_cc * vc * vc
    }

    /// Range `[f_lo, f_hi]` (N) of the Coulomb force along `u` over the allowed `V_t` at
    /// chaser potential `vc` (V): the ends of the interval and, for the two-sphere model,
    /// the vertex of the parabola when it lies inside.
    pub fn coulomb_range_n(&self, vc: f64) -> (f64, f64) {
        let (lo, hi) = self.target_interval_v(vc);
        let f_lo = self.coulomb_along_u_n(lo, vc);
        let f_hi = self.coulomb_along_u_n(hi, vc);
        let (mut min, mut max) = (f_lo.min(f_hi), f_lo.max(f_hi));
        if self.q_tt != 0.0 {
            let vertex = -self.q_tc * vc / self.q_tt;
            if vertex > lo && vertex < hi {
                let f_v = self.coulomb_along_u_n(vertex, vc);
                min = min.min(f_v);
                max = max.max(f_v);
            }
        }
        (min, max)
    }

    /// The target potential (V) in the allowed interval that gives Coulomb force `f` (N,
    /// along `u`, within [`Setup::coulomb_range_n`]) at chaser potential `vc` (V). Solves
    /// `q_tt V_t^2 + 2 q_tc vc V_t + q_cc vc^2 = f`; of two admissible roots the one of
    /// smaller `|V_t|`. When `f` does not depend on `V_t` (`V_c = 0` for the bilinear
    /// models, or no Coulomb force at all), the admissible `V_t` closest to zero.
    pub fn target_potential_v(&self, f: f64, vc: f64) -> f64 {
        let (lo, hi) = self.target_interval_v(vc);
        let clamp = |v: f64| v.clamp(lo, hi);
        let a = self.q_tt;
        let b = 2.0 * self.q_tc * vc;
        let c = self.q_cc * vc * vc - f;
        if a == 0.0 {
            return if b == 0.0 { clamp(0.0) } else { clamp(-c / b) };
        }
        let disc = b * b - 4.0 * a * c;
        if disc <= 0.0 {
            // At (or, by rounding, beyond) the vertex.
            return clamp(-b / (2.0 * a));
        }
        // Numerically stable pair of roots.
        let q = -0.5 * (b + b.signum() * crate::math::sqrt(disc));
        let (r1, r2) = if q == 0.0 { (0.0, 0.0) } else { (q / a, c / q) };
        let distance = |r: f64| (r - clamp(r)).abs();
        // The root that needs the least clamping; on a tie the smaller |V_t|.
        let first =
            distance(r1) < distance(r2) || (distance(r1) == distance(r2) && r1.abs() <= r2.abs());
        clamp(if first { r1 } else { r2 })
    }

    /// The physical allocation for chaser potential `vc` (V), target potential `vt` (V),
    /// thruster currents (A) and gun current (A): forces from the thruster and Coulomb
    /// models, residuals, flow and objective. `met` says whether the solver met the force
    /// (the status); otherwise the status carries the residual.
    pub fn allocation(
        &self,
        vc: f64,
        vt: f64,
        currents: &[ThrusterCurrents; MAX_THRUSTERS],
        gun_current_a: f64,
        met: bool,
    ) -> Result<Allocation, AllocationError> {
        let config = self.config;
        let thrusters = config.thrusters.as_slice();
        let coulomb = config
            .coulomb
            .force(
                &self.demand.target_from_chaser_rtn_m,
                &Vector3::zeros(),
                vt,
                vc,
            )?
            .on_chaser_eci_n;
        let mut thrust = Vector3::zeros();
        let mut mass_flow = 0.0;
        let mut net_current = 0.0;
        let mut objective = 0.0;
        for (t, i) in thrusters.iter().zip(currents.iter()) {
            let c_pos = t.thrust_coefficient_n_per_a(Polarity::Positive, vc)?;
            let c_neg = t.thrust_coefficient_n_per_a(Polarity::Negative, vc)?;
            thrust += t.direction_body() * (i.positive_a * c_pos + i.negative_a * c_neg);
            mass_flow += (i.positive_a + i.negative_a) / t.q_over_m_c_per_kg();
            net_current += i.positive_a - i.negative_a;
            objective += match config.objective {
                Objective::SumOfSquares => {
                    i.positive_a * i.positive_a + i.negative_a * i.negative_a
                }
                Objective::TotalCurrent => i.positive_a + i.negative_a,
            };
        }
        objective += config.gun_weight
            * match config.objective {
                Objective::SumOfSquares => gun_current_a * gun_current_a,
                Objective::TotalCurrent => gun_current_a,
            };
        let gun_kind = config.gun.map_or(GunKind::Electron, |g| g.kind());
        let charge_balance_residual_a = charge_balance_residual_a(
            net_current,
            gun_current_a,
            gun_kind,
            self.demand.environment_current_a,
        )?;
        let force = coulomb + thrust;
        let residual = self.demand.force_rtn_n - force;
        let status = if met {
            AllocationStatus::Feasible
        } else {
            AllocationStatus::Infeasible {
                residual_n: residual.norm(),
            }
        };
        Ok(Allocation {
            chaser_potential_v: vc,
            target_potential_v: vt,
            gun_current_a,
            thruster_currents_a: *currents,
            thruster_count: thrusters.len(),
            force_rtn_n: force,
            coulomb_force_rtn_n: coulomb,
            thrust_force_rtn_n: thrust,
            force_residual_rtn_n: residual,
            charge_balance_residual_a,
            mass_flow_kg_s: mass_flow,
            objective,
            status,
        })
    }
}

/// The scaled fixed-`V_c` problem (see the module docs).
#[derive(Debug, Clone, Copy)]
pub(crate) struct VcProblem {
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
    /// Coulomb force range along `u`, divided by `F_s`.
    pub coulomb_lo: f64,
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
    #[inline(never)]
    pub fn new(setup: &Setup<'_>, vc: f64) -> Result<Self, AllocationError> {
        let config = setup.config;
        let (f_s, i_s) = (setup.force_scale_n, setup.current_scale_a);
        let mut p = Self {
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
            let counts = t.current_max_a() >= super::NEGLIGIBLE_CURRENT_RATIO * i_s;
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
            g.can_emit(vc) && g.current_max_a() >= super::NEGLIGIBLE_CURRENT_RATIO * i_s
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
        p.charge_feasible = p.charge_reachable();
        if p.charge_pinned() {
            // Every current carries charge of one sign and none may flow: the only
            // feasible currents are zero (e.g. below -V_th with an electron gun, where
            // only negative ions escape). Without them the problem keeps the Coulomb
            // force alone; the lower bounds of `bound` see the same.
            p.n = 0;
            p.n_groups = 0;
        }
        Ok(p)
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
        self.charge_feasible = self.charge_reachable();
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

    /// Whether `a^T x = I_env / I_s` has a solution within the bounds: each group adds
    /// `[min(0, a_k), max(0, a_k)]` over its members.
    fn charge_reachable(&self) -> bool {
        let (mut lo, mut hi) = (0.0, 0.0);
        for g in self.groups() {
            let a1 = self.charge.at(g.first, 0);
            let a2 = g.second.map_or(0.0, |k| self.charge.at(k, 0));
            lo += a1.min(a2).min(0.0);
            hi += a1.max(a2).max(0.0);
        }
        let slack = 1e-12 * (1.0 + hi - lo);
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

    /// Moves a solution into the bounds, then removes what is left of the equality
    /// residuals (the charge balance and, when `force_rows`, the force balance) by the
    /// least-norm change of the
    /// variables strictly inside their bounds (`x` scaled currents, `coulomb` = `f_c`,
    /// units of `F_s`), clamping into the bounds after each of a few rounds.
    pub fn polish(&self, x: &mut SVector<f64, NX>, coulomb: &mut f64, force_rows: bool) {
        self.clamp_into_bounds(x, coulomb);
        for _ in 0..POLISH_ROUNDS {
            if !self.correct(x, coulomb, force_rows) {
                break;
            }
            self.clamp_into_bounds(x, coulomb);
        }
    }

    /// Moves `x` into `[0, 1]` and the groups, `coulomb` into its range.
    fn clamp_into_bounds(&self, x: &mut SVector<f64, NX>, coulomb: &mut f64) {
        for k in 0..self.n {
            x[k] = x[k].clamp(0.0, 1.0);
        }
        for g in self.groups() {
            if let Some(second) = g.second {
                let total = x[g.first] + x[second];
                if total > 1.0 {
                    x[g.first] /= total;
                    x[second] /= total;
                }
            }
        }
        *coulomb = coulomb.clamp(self.coulomb_lo, self.coulomb_hi.max(self.coulomb_lo));
    }

    /// One least-norm correction of the equality residuals over the variables strictly
    /// inside their bounds; `false` when there is nothing (left) to correct.
    fn correct(&self, x: &mut SVector<f64, NX>, coulomb: &mut f64, force_rows: bool) -> bool {
        let n = self.n;
        let mut residual = nalgebra::Vector4::<f64>::zeros();
        residual.put(
            0,
            0,
            self.charge.rows(0, n).dot(&x.rows(0, n)) - self.charge_target,
        );
        if force_rows {
            let force = self.thrust.columns(0, n) * x.rows(0, n) + self.u * *coulomb - self.force;
            for i in 0..3 {
                residual.put(i + 1, 0, force.at(i, 0));
            }
        }
        if residual.amax() <= POLISH_DONE {
            return false;
        }
        // Free: strictly inside its own bounds and its group's.
        let mut free = SVector::<bool, NX>::repeat(false);
        for g in self.groups() {
            let spare = 1.0 - x[g.first] - g.second.map_or(0.0, |k| x[k]);
            for k in [Some(g.first), g.second].into_iter().flatten() {
                free.put(k, 0, spare > 0.0 && x.at(k, 0) > 0.0 && x.at(k, 0) < 1.0);
            }
        }
        let coulomb_free = force_rows && *coulomb > self.coulomb_lo && *coulomb < self.coulomb_hi;
        // Rows: charge, then force; columns: the currents, then f_c.
        let rows = if force_rows { 4 } else { 1 };
        let mut a = SMatrix::<f64, 4, NV_POLISH>::zeros();
        for k in (0..n).filter(|&k| free.at(k, 0)) {
            a.put(0, k, self.charge.at(k, 0));
            if force_rows {
                for i in 0..3 {
                    a.put(i + 1, k, self.thrust.at(i, k));
                }
            }
        }
        if coulomb_free {
            for i in 0..3 {
                a.put(i + 1, NX, self.u.at(i, 0));
            }
        }
        // Rows past `rows` are zero: give them a unit diagonal so the factor exists.
        let mut gram = a * a.transpose();
        for i in rows..4 {
            gram.put(i, i, 1.0);
        }
        let regularised = gram + nalgebra::Matrix4::identity() * (1e-14 * gram.diagonal().amax());
        let Some(cholesky) = regularised.cholesky() else {
            return false;
        };
        let step = a.transpose() * cholesky.solve(&residual);
        for k in 0..n {
            x.put(k, 0, x.at(k, 0) - (step.at(k, 0)));
        }
        *coulomb -= step.at(NX, 0);
        true
    }

    /// The physical allocation for scaled currents `x` and Coulomb force `f_c` (units of
    /// `F_s`): currents clamped into their bounds (a rounding-level change), `V_t` from
    /// the Coulomb model.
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
        let f_c = coulomb.clamp(self.coulomb_lo, self.coulomb_hi.max(self.coulomb_lo))
            * setup.force_scale_n;
        let vt = setup.target_potential_v(f_c, self.vc_v);
        setup.allocation(self.vc_v, vt, &currents, gun, met)
    }
}

/// The allocation at a commanded chaser potential `vc` (V): no search, one fixed-`V_c`
/// solve.
///
/// # Errors
/// [`AllocationError::BadParameter`] for `vc` outside `[-V_c,lim, V_c,lim]`;
/// [`AllocationError::ChargeBalanceInfeasible`] where the charge cannot be balanced at
/// `vc`; errors of `solve`.
pub(crate) fn at_potential(
    setup: &Setup<'_>,
    vc: f64,
    solve: &mut super::search::Solve<'_>,
) -> Result<Allocation, AllocationError> {
    setup.check_commanded(vc)?;
    let p = VcProblem::new(setup, vc)?;
    let candidate = if p.charge_feasible { solve(&p)? } else { None };
    candidate
        .map(|c| c.allocation)
        .ok_or(AllocationError::ChargeBalanceInfeasible {
            environment_current_a: setup.demand.environment_current_a,
        })
}
