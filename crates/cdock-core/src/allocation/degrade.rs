//! What the emitters and the gun can do at all, and the allocation where the charge
//! balance cannot be met (docs/model.md sections 4 and 10): instead of failing, the allocators
//! balance as much of the environment current as any allowed `V_c` can carry, meet the
//! force as closely as possible with that, and flag the result
//! [`AllocationStatus::ChargeUnbalanced`] with the charge residual.

use nalgebra::Vector3;

use super::grid::grid_search;
use super::setup::Setup;
use super::{Allocation, AllocationError, AllocationStatus, AllocatorConfig, Demand};
use super::{MAX_THRUSTERS, ThrusterCurrents};
use crate::thruster::Polarity;

impl AllocatorConfig {
    /// The net current `sum_j (I_j+ - I_j-) + s_g I_g` (A, positive = charge leaving as
    /// positive ions) that the emitters and the gun can carry at chaser potential
    /// `vc_v` (V): `(lo, hi)` with `lo <= 0 <= hi`. A polarity counts where its ions
    /// escape (`V_th +- V_c > 0`), the gun where its beam does
    /// ([`crate::thruster::ChargeGun::can_emit`]); currents the allocation leaves out as
    /// negligible ([`AllocatorConfig::carries`]) do not count. At `V_c = 0` every polarity and the
    /// gun escape, so that interval holds the intervals of every other `V_c`: an
    /// environment current `I_env` outside it cannot be balanced at any potential.
    ///
    /// # Errors
    /// [`AllocationError::Thruster`] for a non-finite `vc_v`.
    pub fn net_current_range_a(&self, vc_v: f64) -> Result<(f64, f64), AllocationError> {
        let (mut lo, mut hi) = (0.0, 0.0);
        for t in self.thrusters.as_slice() {
            if !self.carries(t.current_max_a()) {
                continue;
            }
            if t.thrust_coefficient_n_per_a(Polarity::Positive, vc_v)? > 0.0 {
                hi += t.current_max_a();
            }
            if t.thrust_coefficient_n_per_a(Polarity::Negative, vc_v)? > 0.0 {
                lo -= t.current_max_a();
            }
        }
        let gun = self
            .gun
            .filter(|g| g.can_emit(vc_v) && self.carries(g.current_max_a()));
        if let Some(gun) = gun {
            let carried = gun.kind().sign() * gun.current_max_a();
            lo += carried.min(0.0);
            hi += carried.max(0.0);
        }
        Ok((lo, hi))
    }
}

/// `allocate(demand)`, or where the charge balance cannot be met, the least-residual
/// allocation: the least charge residual is the distance from `I_env` to the nearest end
/// of the net-current interval (at `vc_v` when the potential is commanded, else at
/// `V_c = 0`, whose interval holds all others), and carrying exactly that end pins every
/// current of its sign at its limit and the others at zero ([`at_end`]); the Coulomb
/// force then meets the rest of the demand as closely as it can. Over `V_c` (no
/// commanded potential) the grid and golden-section search of `grid` picks the least
/// force residual among the potentials that reach the end. Flagged
/// [`AllocationStatus::ChargeUnbalanced`] with the residual of the true balance.
///
/// # Errors
/// Those of `allocate` other than [`AllocationError::ChargeBalanceInfeasible`], which is
/// returned only where `I_env` is inside the interval (a numerical failure of the
/// solver, never expected).
pub(crate) fn allocate_degrading(
    config: &AllocatorConfig,
    demand: &Demand,
    vc_v: Option<f64>,
    mut allocate: impl FnMut(&Demand) -> Result<Allocation, AllocationError>,
) -> Result<Allocation, AllocationError> {
    match allocate(demand) {
        Err(e @ AllocationError::ChargeBalanceInfeasible { .. }) => {
            degraded(config, demand, vc_v, e)
        }
        other => other,
    }
}

/// [`allocate_degrading`] where `allocate` found the charge balance `infeasible`: out of
/// line, so that its frame is not on the stack of every allocation.
#[inline(never)]
fn degraded(
    config: &AllocatorConfig,
    demand: &Demand,
    vc_v: Option<f64>,
    infeasible: AllocationError,
) -> Result<Allocation, AllocationError> {
    let (lo, hi) = config.net_current_range_a(vc_v.unwrap_or(0.0))?;
    let wanted = demand.environment_current_a;
    if (lo..=hi).contains(&wanted) {
        return Err(infeasible);
    }
    let upper = wanted > hi;
    let end = if upper { hi } else { lo };
    let mut nearest = *demand;
    nearest.environment_current_a = end;
    let setup = Setup::new(config, &nearest)?;
    let a = match vc_v {
        Some(vc) => {
            setup.check_commanded(vc)?;
            at_end(&setup, vc, upper, end)?.ok_or(infeasible)?
        }
        None => grid_search(&setup, |vc| at_end(&setup, vc, upper, end))?,
    };
    Ok(flag_unbalanced(a, end - wanted))
}

/// The allocation at chaser potential `vc` (V) that carries the net current `end_a` (A),
/// the upper (`upper`) or lower end of the interval at `V_c = 0`: every current of that
/// sign (emitters whose ions of it escape, the gun if its beam escapes and carries it)
/// at its limit, the others zero, and the Coulomb force along `u` nearest the demand
/// less that thrust, within its range at `vc`. `None` where `vc` does not reach the end.
fn at_end(
    setup: &Setup<'_>,
    vc: f64,
    upper: bool,
    end_a: f64,
) -> Result<Option<Allocation>, AllocationError> {
    let config = setup.config;
    let (lo, hi) = config.net_current_range_a(vc)?;
    if (if upper { hi } else { lo }) != end_a {
        return Ok(None);
    }
    let mut currents = [ThrusterCurrents::default(); MAX_THRUSTERS];
    let mut thrust = Vector3::zeros();
    for (slot, t) in currents.iter_mut().zip(config.thrusters.as_slice()) {
        let polarity = if upper {
            Polarity::Positive
        } else {
            Polarity::Negative
        };
        let c = t.thrust_coefficient_n_per_a(polarity, vc)?;
        if c > 0.0 && config.carries(t.current_max_a()) {
            match polarity {
                Polarity::Positive => slot.positive_a = t.current_max_a(),
                Polarity::Negative => slot.negative_a = t.current_max_a(),
            }
            thrust += t.direction_body() * (c * t.current_max_a());
        }
    }
    let gun_a = config
        .gun
        .filter(|g| {
            g.can_emit(vc) && config.carries(g.current_max_a()) && (g.kind().sign() > 0.0) == upper
        })
        .map_or(0.0, |g| g.current_max_a());
    let (f_lo, f_hi) = setup.coulomb_range_n(vc);
    let f_c = setup
        .u
        .dot(&(setup.demand.force_rtn_n - thrust))
        .max(f_lo)
        .min(f_hi.max(f_lo));
    let vt = setup.target_potential_v(f_c, vc);
    Ok(Some(setup.allocation(vc, vt, &currents, gun_a, false)?))
}

/// `a`, allocated for an environment current `offset_a` (A) away from the true one,
/// with the true charge residual and flagged [`AllocationStatus::ChargeUnbalanced`].
fn flag_unbalanced(mut a: Allocation, offset_a: f64) -> Allocation {
    let charge_residual_a = a.charge_balance_residual_a + offset_a;
    a.charge_balance_residual_a = charge_residual_a;
    a.status = AllocationStatus::ChargeUnbalanced {
        residual_n: a.residual_n(),
        charge_residual_a,
    };
    a
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::allocation::{ActiveSetAllocator, Allocator, ThrusterLayout};

    /// The net emitted current of `currents` (A) plus the gun's `s_g I_g`: the left side
    /// of the charge balance.
    fn net_current_a(currents: &[ThrusterCurrents], gun_a: f64) -> f64 {
        currents
            .iter()
            .map(|c| c.positive_a - c.negative_a)
            .sum::<f64>()
            + gun_a
    }
    use crate::coulomb::{CoulombInteraction, CoulombModel, SpherePair};
    use crate::thruster::{ChargeGun, Electrospray, GunKind};

    fn layout(dirs: &[[f64; 3]]) -> ThrusterLayout {
        let t: Vec<Electrospray> = dirs
            .iter()
            .map(|d| Electrospray::try_new(Vector3::from(*d), 0.5e-3, 1_500.0, 5e5).unwrap())
            .collect();
        ThrusterLayout::try_new(&t).unwrap()
    }

    /// The interval by hand: six emitters of 0.5 mA and a 3 mA electron gun at 0 V
    /// (all escape), at +15 kV (negative ions stopped; the gun's 30 keV beam escapes) and
    /// at -15 kV (positive ions stopped).
    #[test]
    fn the_net_current_range_counts_what_escapes() {
        let six = [
            [1., 0., 0.],
            [-1., 0., 0.],
            [0., 1., 0.],
            [0., -1., 0.],
            [0., 0., 1.],
            [0., 0., -1.],
        ];
        let coulomb = CoulombInteraction::try_new(
            SpherePair::try_new(1.0, 1.0).unwrap(),
            CoulombModel::PointCharge,
        )
        .unwrap();
        let mut config = AllocatorConfig::new(layout(&six), coulomb, 20e3, 20e3);
        config.gun = Some(ChargeGun::try_new(GunKind::Electron, 30e3, 3e-3).unwrap());
        let r = |v| config.net_current_range_a(v).unwrap();
        let close =
            |(a, b): (f64, f64), (c, d): (f64, f64)| (a - c).abs() < 1e-15 && (b - d).abs() < 1e-15;
        assert!(close(r(0.0), (-6e-3, 3e-3)), "{:?}", r(0.0));
        assert!(close(r(15e3), (-3e-3, 3e-3)), "{:?}", r(15e3));
        assert!(close(r(-15e3), (-6e-3, 0.0)), "{:?}", r(-15e3));
        // An environment current beyond every interval degrades: the nearest is carried.
        let mut alloc = ActiveSetAllocator::try_new(config).unwrap();
        let mut demand = Demand::new(Vector3::new(1e-5, 0.0, 0.0), Vector3::new(0.0, -10.0, 0.0));
        demand.environment_current_a = 5e-3;
        let a = alloc.allocate(&demand).unwrap();
        let AllocationStatus::ChargeUnbalanced {
            charge_residual_a, ..
        } = a.status
        else {
            panic!("{:?}", a.status)
        };
        let net = net_current_a(a.thruster_currents(), -a.gun_current_a);
        assert!((net - 3e-3).abs() < 1e-12, "net {net}");
        assert!((charge_residual_a - (net - 5e-3)).abs() < 1e-12);
        assert_eq!(a.charge_balance_residual_a, charge_residual_a);
    }
}
