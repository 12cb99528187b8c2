//! The geometry, Coulomb form and scales of one demand ([`Setup`]), computed once per
//! allocation, and the physical [`Allocation`] rebuilt from potentials and currents
//! ([`Setup::allocation`]).
//!
//! For fixed `V_c` the Coulomb force along the unit vector `u` (from the target to the
//! chaser) is a quadratic form in the potentials, `f = q_tt V_t^2 + 2 q_tc V_t V_c +
//! q_cc V_c^2` (bilinear, `q_tt = q_cc = 0`, for the point-charge and Debye models): its
//! range over the allowed `V_t` interval ([`Setup::coulomb_range_n`]) and the `V_t` that
//! gives a force in it ([`Setup::target_potential_v`]) are closed forms. The scales `F_s`
//! and `I_s` make the fixed-`V_c` problem of `super::problem` of order one; the
//! breakpoints ([`Setup::breakpoints`]) are where that problem changes form.

use nalgebra::Vector3;

use super::{
    Allocation, AllocationError, AllocationStatus, AllocatorConfig, Demand, MAX_THRUSTERS,
    Objective, ThrusterCurrents,
};
use crate::coulomb::CoulombError;
use crate::thruster::{GunKind, Polarity, charge_balance_residual_a};

/// Most breakpoints of the `V_c` search: `0`, `+-V_th,j`, the gun's emission limit.
pub(crate) const MAX_BREAKPOINTS: usize = 2 * MAX_THRUSTERS + 2;

/// Geometry, Coulomb form and scales of one demand, computed once per allocation.
#[derive(Debug, Clone, Copy)]
pub struct Setup<'a> {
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

    /// The demanded force in units of `F_s`, its length capped at
    /// [`Tolerances::max_scaled_demand`](super::Tolerances::max_scaled_demand) times the
    /// most any allocation could reach ([`Setup::reach_scaled`], at least 1). A demand
    /// beyond any reach (a controller far from its reference asks for up to 1e10 N of a
    /// 1e-4 N actuator) keeps its direction but no longer swamps the least-residual QP,
    /// whose solver fails at squared residuals of 1e28. The least-residual allocation (the
    /// point of the reachable set nearest the demand) then moves by at most about 1e-3 of
    /// the reach (none where the demand's direction meets a corner of the set); the
    /// reported residual is against the demand as given. Demands within the cap are
    /// untouched, bit for bit.
    pub(crate) fn scaled_demand(&self) -> Vector3<f64> {
        let f = self.demand.force_rtn_n / self.force_scale_n;
        // The largest component first: the norm of a 1e200 vector would overflow.
        let largest = f.amax();
        if largest <= self.config.tolerances.max_scaled_demand {
            return f;
        }
        let direction = f / largest;
        let norm = direction.norm() * largest;
        let cap = self.config.tolerances.max_scaled_demand * self.reach_scaled().max(1.0);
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

    /// The largest second derivative in `V_c` of either end of the Coulomb range
    /// ([`Setup::coulomb_range_n`]) for the bilinear models, N/V^2, between the kinks of
    /// the target interval ([`Setup::target_interval_v`]): each end is `2 q_tc V_t V_c`
    /// with `V_t` a constant or `V_c +- dV`, so at most `4 |q_tc|` (0 without a
    /// potential-difference limit).
    pub fn coulomb_curvature_n_per_v2(&self) -> f64 {
        if self.demand.max_potential_difference_v.is_some() {
            4.0 * self.q_tc.abs()
        } else {
            0.0
        }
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
        let clamp = |v: f64| super::dense::clamp(v, lo, hi);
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
