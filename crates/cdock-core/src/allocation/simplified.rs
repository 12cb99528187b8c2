//! The paper's simplified allocation (eqs 63-72, with docs/model.md's corrections): one signed
//! current per axis of the six-axis layout, binary `chi_i` (which of the axis's two
//! thrusters) and `kappa_i` (which polarity), no charge balance, Coulomb force
//! `beta_i V_t V_c`.
//!
//! Eq 71 with the corrected eq 27 physics (docs/model.md section 3) and eq 65 read as
//! `c(V_c) = sqrt(2 (V_th + kappa_i V_c)/(q/m))` (docs/model.md section 4):
//!
//! `|I_i| = (m_n U_i - beta_i V_t V_c) / (chi_i c(V_c))`, `beta_i = beta(d) u_i =
//! R_t R_c (r_c - r_t)_i / (k_c |r_c - r_t|^3)` (point charges; the Debye model's `beta`
//! where configured), `u` the unit vector from the target to the chaser.
//!
//! `chi_i = sign(m_n U_i - beta_i V_t V_c)` keeps `|I_i| >= 0`, and `kappa_i = sign(V_c)`
//! (the polarity the craft's potential speeds up: the larger `c`) minimises `|I_i|`.
//! Eq 72 then is, for fixed `V_c` with `P = V_t V_c` in its interval,
//! `sum_i (F_i - beta_i P)^2 / c_i^2`: a convex piecewise quadratic in `P` with pieces
//! split where an axis's force changes sign; its minimum is the least of the pieces'
//! clamped stationary points, in closed form. `V_c` comes from the shared search (with no
//! potential-difference limit the optimum is `+V_c,lim`: the Coulomb interval and `c`
//! both grow with `|V_c|`). A current beyond `I_max` is clipped and the allocation
//! reported infeasible; the charge balance is not enforced (its residual is reported).

use nalgebra::Vector3;

use super::grid::grid_search;
use super::setup::Setup;
use super::{
    Allocation, AllocationError, Allocator, AllocatorConfig, Demand, MAX_THRUSTERS,
    ThrusterCurrents,
};
use crate::math::UNIT_NORM_TOLERANCE;
use crate::thruster::Polarity;

/// The simplified per-axis allocator (eq 71), for the six-axis layout.
#[derive(Debug, Clone)]
pub struct SimplifiedAllocator {
    config: AllocatorConfig,
}

impl SimplifiedAllocator {
    /// An allocator for a configuration with the six-axis layout `+R, -R, +T, -T, +N, -N`
    /// (as [`crate::thruster::Electrospray::six_axis`] builds it) and a bilinear Coulomb
    /// model.
    ///
    /// # Errors
    /// As [`AllocatorConfig::validate`]; [`AllocationError::NotSixAxis`];
    /// [`AllocationError::Coulomb`] with
    /// [`CoulombError::NotBilinear`](crate::coulomb::CoulombError::NotBilinear) for the two-sphere
    /// model.
    pub fn try_new(config: AllocatorConfig) -> Result<Self, AllocationError> {
        config.validate()?;
        let thrusters = config.thrusters.as_slice();
        if thrusters.len() != 6 {
            return Err(AllocationError::NotSixAxis {
                index: thrusters.len(),
            });
        }
        for (index, t) in thrusters.iter().enumerate() {
            let sign = if index % 2 == 0 { 1.0 } else { -1.0 };
            let expected = Vector3::ith(index / 2, sign);
            if (t.direction_body() - expected).norm() > UNIT_NORM_TOLERANCE {
                return Err(AllocationError::NotSixAxis { index });
            }
        }
        let contact = config.coulomb.spheres().contact_distance_m();
        config.coulomb.force_coefficient_n_per_v2(contact)?;
        Ok(Self { config })
    }

    /// Eq 71 at fixed `V_c` (V).
    fn solve_at(
        &self,
        setup: &Setup<'_>,
        beta: f64,
        vc: f64,
    ) -> Result<Allocation, AllocationError> {
        let thrusters = self.config.thrusters.as_slice();
        let polarity = if vc >= 0.0 {
            Polarity::Positive
        } else {
            Polarity::Negative
        };
        // c of the thruster pushing +axis and -axis, N/A, per axis.
        let mut coefficient = [[0.0; 2]; 3];
        for (k, t) in thrusters.iter().enumerate() {
            if let Some(slot) = coefficient.get_mut(k / 2).and_then(|c| c.get_mut(k % 2)) {
                *slot = t.thrust_coefficient_n_per_a(polarity, vc)?;
            }
        }
        let force = setup.demand.force_rtn_n;
        let beta_i = setup.u * beta;
        let (vt_lo, vt_hi) = setup.target_interval_v(vc);
        let (p_lo, p_hi) = {
            let (a, b) = (vc * vt_lo, vc * vt_hi);
            (a.min(b), a.max(b))
        };
        let cost = |p: f64| -> f64 {
            let mut sum = 0.0;
            for ((f, b), c) in force.iter().zip(beta_i.iter()).zip(coefficient.iter()) {
                let rest = f - b * p;
                let c = if rest >= 0.0 { c[0] } else { c[1] };
                sum += if c > 0.0 {
                    rest * rest / (c * c)
                } else {
                    f64::INFINITY
                };
            }
            sum
        };
        // Candidates: the ends, the sign changes of each axis, each piece's stationary
        // point (for both sign patterns of every axis), all clamped into [p_lo, p_hi].
        let mut best_p = p_lo;
        let mut best_cost = cost(p_lo);
        let mut consider = |p: f64| {
            let p = p.clamp(p_lo, p_hi);
            let c = cost(p);
            if c < best_cost {
                best_cost = c;
                best_p = p;
            }
        };
        consider(p_hi);
        for (f, b) in force.iter().zip(beta_i.iter()) {
            if *b != 0.0 {
                consider(f / b);
            }
        }
        for pattern in 0..8_u32 {
            // Stationary point of sum_i (F_i - b_i P)^2 / c_i^2 with the given c choice.
            let (mut num, mut den) = (0.0, 0.0);
            for (i, ((f, b), c)) in force
                .iter()
                .zip(beta_i.iter())
                .zip(coefficient.iter())
                .enumerate()
            {
                let c = if pattern & (1 << i) == 0 { c[0] } else { c[1] };
                if c > 0.0 {
                    num += f * b / (c * c);
                    den += b * b / (c * c);
                }
            }
            if den > 0.0 {
                consider(num / den);
            }
        }
        let p = best_p;
        // Eq 71: |I_i| = (F_i - beta_i P) / (chi_i c_i), chi_i = sign(F_i - beta_i P).
        let mut currents = [ThrusterCurrents::default(); MAX_THRUSTERS];
        let mut met = true;
        for (axis, ((f, b), c)) in force
            .iter()
            .zip(beta_i.iter())
            .zip(coefficient.iter())
            .enumerate()
        {
            let rest = f - b * p;
            let chi: f64 = if rest >= 0.0 { 1.0 } else { -1.0 };
            let side = usize::from(chi < 0.0);
            let c = c.get(side).copied().unwrap_or(0.0);
            let magnitude = if rest == 0.0 { 0.0 } else { rest / (chi * c) };
            let k = 2 * axis + side;
            let i_max = thrusters.get(k).map_or(0.0, |t| t.current_max_a());
            let clipped = magnitude.min(i_max);
            met &= clipped == magnitude;
            if let Some(slot) = currents.get_mut(k) {
                match polarity {
                    Polarity::Positive => slot.positive_a = clipped,
                    Polarity::Negative => slot.negative_a = clipped,
                }
            }
        }
        let vt = setup.target_potential_v(beta * p, vc);
        setup.allocation(vc, vt, &currents, 0.0, met)
    }
}

impl SimplifiedAllocator {
    /// `beta` (N/V^2) of the demand's distance.
    fn beta(&self, demand: &Demand) -> Result<f64, AllocationError> {
        Ok(self
            .config
            .coulomb
            .force_coefficient_n_per_v2(demand.target_from_chaser_rtn_m.norm())?)
    }
}

impl Allocator for SimplifiedAllocator {
    /// Without a potential-difference limit the optimum is `+V_c,lim` in closed form (the
    /// Coulomb interval `[-V_t,max |V_c|, V_t,max |V_c|]` and the boosted `c` both grow
    /// with `|V_c|`, and `-V_c,lim` mirrors it with the other polarity, a tie that goes to
    /// the positive side): one evaluation. With one, the grid search of
    /// [`super::grid`].
    fn allocate(&mut self, demand: &Demand) -> Result<Allocation, AllocationError> {
        let setup = Setup::new(&self.config, demand)?;
        let beta = self.beta(demand)?;
        if demand.max_potential_difference_v.is_none() {
            return self.solve_at(&setup, beta, setup.vc_limit_v);
        }
        grid_search(&setup, |vc| self.solve_at(&setup, beta, vc).map(Some))
    }

    fn allocate_at(&mut self, demand: &Demand, vc: f64) -> Result<Allocation, AllocationError> {
        let setup = Setup::new(&self.config, demand)?;
        let beta = self.beta(demand)?;
        setup.check_commanded(vc)?;
        self.solve_at(&setup, beta, vc)
    }

    fn config(&self) -> &AllocatorConfig {
        &self.config
    }
}
