//! One step's input (`cdock_input`: what navigation measured) and output (`cdock_output`:
//! the controller's command and its terms, the allocation of its force), and the request
//! of an allocation alone (`cdock_demand`).

use cdock_core::allocation::{Allocation, AllocationStatus};
use cdock_core::control::ControlOutput;

use crate::config::CDOCK_MAX_THRUSTERS;

/// `cdock_output::allocation_status`: the demanded force is met (to rounding).
pub const CDOCK_ALLOCATION_FEASIBLE: u32 = 0;
/// `cdock_output::allocation_status`: the force cannot be met within the limits; the
/// allocation meets it as closely as possible (`status_force_residual_n`).
pub const CDOCK_ALLOCATION_INFEASIBLE: u32 = 1;
/// `cdock_output::allocation_status`: the charge balance cannot be met; the allocation
/// carries the net current nearest `I_env` it can (`status_charge_residual_a`) and with it
/// meets the force as closely as possible.
pub const CDOCK_ALLOCATION_CHARGE_UNBALANCED: u32 = 2;

/// What the step is given at one control instant: the ECI states of both craft as
/// navigation knows them, the time and the chaser's mass.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct cdock_input {
    /// Time since the start of the approach, s (finite): the reference's clock.
    pub t_s: f64,
    /// Target position, m, ECI (finite, non-zero).
    pub target_r_eci_m: [f64; 3],
    /// Target velocity, m/s, ECI (finite).
    pub target_v_eci_mps: [f64; 3],
    /// Chaser position, m, ECI (finite, non-zero).
    pub chaser_r_eci_m: [f64; 3],
    /// Chaser velocity, m/s, ECI (finite).
    pub chaser_v_eci_mps: [f64; 3],
    /// Chaser mass, kg (finite, > 0): the demanded force is `mass * accel`.
    pub chaser_mass_kg: f64,
}

/// `cdock_demand::use_potential_difference_limit`: `|V_t - V_c|` is not limited.
pub const CDOCK_POTENTIAL_DIFFERENCE_FREE: u32 = 0;
/// `cdock_demand::use_potential_difference_limit`: `|V_t - V_c|` is limited to
/// `max_potential_difference_v`.
pub const CDOCK_POTENTIAL_DIFFERENCE_LIMITED: u32 = 1;

/// One allocation request for `cdock_allocate`, for flight software with its own guidance
/// law: the force to produce and the geometry, in the chaser's RTN frame.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct cdock_demand {
    /// Demanded force on the chaser, N, chaser RTN (each component finite).
    pub force_rtn_n: [f64; 3],
    /// Position of the target's centre relative to the chaser's centre, m, chaser RTN
    /// (finite; its length, the centre distance, at least `R_t + R_c` of the
    /// configuration's `coulomb` spheres).
    pub target_from_chaser_rtn_m: [f64; 3],
    /// Net positive current the chaser collects from the environment `I_env`, A (finite):
    /// the commanded currents balance it.
    pub environment_current_a: f64,
    /// Largest allowed `|V_t - V_c|`, V (finite, >= 0), used when
    /// `use_potential_difference_limit` is `CDOCK_POTENTIAL_DIFFERENCE_LIMITED`.
    pub max_potential_difference_v: f64,
    /// `CDOCK_POTENTIAL_DIFFERENCE_FREE` or `CDOCK_POTENTIAL_DIFFERENCE_LIMITED`.
    pub use_potential_difference_limit: u32,
    /// Unused; 0.
    pub reserved: u32,
}

/// What one step commands: the controller's acceleration and its terms, then the
/// allocation of the demanded force to potentials, gun and thruster currents.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct cdock_output {
    /// Commanded acceleration, m/s^2, chaser RTN (after the force limit, if one is set).
    pub accel_rtn_mps2: [f64; 3],
    /// The unlimited demand, m/s^2, chaser RTN.
    pub demand_rtn_mps2: [f64; 3],
    /// Scaled tracking errors `xi = (xi_p, xi_v)`: `xi_p` dimensionless, `xi_v` in 1/s,
    /// target LVLH.
    pub xi: [f64; 6],
    /// Sliding variable `sigma`, 1/s, target LVLH.
    pub sigma: [f64; 3],
    /// Equivalent-control term of the demand, m/s^2, chaser RTN.
    pub equivalent_rtn_mps2: [f64; 3],
    /// Switching term, m/s^2, chaser RTN.
    pub switching_rtn_mps2: [f64; 3],
    /// Reaching term, m/s^2, chaser RTN.
    pub reaching_rtn_mps2: [f64; 3],
    /// Commanded chaser potential `V_c`, V.
    pub chaser_potential_v: f64,
    /// Commanded target potential `V_t`, V (sent to the cooperative target).
    pub target_potential_v: f64,
    /// Gun current `I_g`, A (zero without a gun).
    pub gun_current_a: f64,
    /// Positive-ion current `I_j+` of each thruster, A, in layout order (zero past
    /// `thruster_count`).
    pub thruster_positive_a: [f64; CDOCK_MAX_THRUSTERS],
    /// Negative-ion current `I_j-` of each thruster, A, in layout order (zero past
    /// `thruster_count`).
    pub thruster_negative_a: [f64; CDOCK_MAX_THRUSTERS],
    /// Achieved total force on the chaser, N, chaser RTN.
    pub force_rtn_n: [f64; 3],
    /// Achieved Coulomb force on the chaser, N, chaser RTN.
    pub coulomb_force_rtn_n: [f64; 3],
    /// Achieved thrust, N, chaser RTN.
    pub thrust_force_rtn_n: [f64; 3],
    /// Demanded minus achieved force, N, chaser RTN.
    pub force_residual_rtn_n: [f64; 3],
    /// Charge-balance residual `sum_j (I_j+ - I_j-) + s_g I_g - I_env`, A.
    pub charge_balance_residual_a: f64,
    /// Propellant mass flow `sum I / (q/m)`, kg/s.
    pub mass_flow_kg_s: f64,
    /// Value of the objective: A^2 (sum of squares) or A (total current).
    pub objective: f64,
    /// `|F_demand - F_achieved|`, N, of an infeasible or charge-unbalanced allocation
    /// (zero when feasible).
    pub status_force_residual_n: f64,
    /// Charge-balance residual of a charge-unbalanced allocation, A (zero otherwise).
    pub status_charge_residual_a: f64,
    /// 1 when the force limit clipped the demand, else 0.
    pub saturated: u32,
    /// `CDOCK_ALLOCATION_FEASIBLE`, `CDOCK_ALLOCATION_INFEASIBLE` or
    /// `CDOCK_ALLOCATION_CHARGE_UNBALANCED`.
    pub allocation_status: u32,
    /// Number of thrusters in the layout.
    pub thruster_count: u32,
    /// Unused; 0.
    pub reserved: u32,
}

impl cdock_output {
    /// The output of a controller command `c` and its allocation `a`.
    #[must_use]
    pub fn new(c: &ControlOutput, a: &Allocation) -> Self {
        Self {
            accel_rtn_mps2: c.accel_rtn_mps2.into(),
            demand_rtn_mps2: c.demand_rtn_mps2.into(),
            xi: c.xi.into(),
            sigma: c.sigma.into(),
            equivalent_rtn_mps2: c.equivalent_rtn_mps2.into(),
            switching_rtn_mps2: c.switching_rtn_mps2.into(),
            reaching_rtn_mps2: c.reaching_rtn_mps2.into(),
            saturated: u32::from(c.saturated),
            ..Self::from_allocation(a)
        }
    }

    /// The output of an allocation `a` alone (`cdock_allocate`): the controller's fields
    /// (`accel_rtn_mps2` to `reaching_rtn_mps2`, `saturated`) are zero.
    #[must_use]
    pub fn from_allocation(a: &Allocation) -> Self {
        let (allocation_status, status_force_residual_n, status_charge_residual_a) = match a.status
        {
            AllocationStatus::Feasible => (CDOCK_ALLOCATION_FEASIBLE, 0.0, 0.0),
            AllocationStatus::Infeasible { residual_n } => {
                (CDOCK_ALLOCATION_INFEASIBLE, residual_n, 0.0)
            }
            AllocationStatus::ChargeUnbalanced {
                residual_n,
                charge_residual_a,
            } => (
                CDOCK_ALLOCATION_CHARGE_UNBALANCED,
                residual_n,
                charge_residual_a,
            ),
        };
        Self {
            chaser_potential_v: a.chaser_potential_v,
            target_potential_v: a.target_potential_v,
            gun_current_a: a.gun_current_a,
            thruster_positive_a: a.thruster_currents_a.map(|t| t.positive_a),
            thruster_negative_a: a.thruster_currents_a.map(|t| t.negative_a),
            force_rtn_n: a.force_rtn_n.into(),
            coulomb_force_rtn_n: a.coulomb_force_rtn_n.into(),
            thrust_force_rtn_n: a.thrust_force_rtn_n.into(),
            force_residual_rtn_n: a.force_residual_rtn_n.into(),
            charge_balance_residual_a: a.charge_balance_residual_a,
            mass_flow_kg_s: a.mass_flow_kg_s,
            objective: a.objective,
            status_force_residual_n,
            status_charge_residual_a,
            allocation_status,
            thruster_count: u32::try_from(a.thruster_count).unwrap_or(u32::MAX),
            ..Self::default()
        }
    }
}
