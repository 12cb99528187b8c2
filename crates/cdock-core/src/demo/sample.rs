//! A seeded sample of allocation inputs drawn from the whole hybrid docking
//! ([`allocation_sample`]): what the worst-case test and the allocation bench of issue 23
//! item 5 run the cold allocation over.
//!
//! The sample is made of
//! - **trajectory** demands: the demanded force (N, chaser RTN) and the target's position
//!   (m, chaser RTN) at every record of the hybrid docking ([`super::hybrid`]) from the
//!   nominal start and from dispersed starts (chaser position moved by up to
//!   [`START_DISPERSION_M`] per axis and velocity by up to [`START_DISPERSION_MPS`] per
//!   axis, ECI), so every phase of the approach (all three stages, the final distance) is
//!   in it; each demand is allocated with the hybrid configuration (Debye model, electron
//!   gun), the same with point charges, and with no gun (the chaser limited to `V_th`);
//!   half of them with a plasma current (a constant environment current drawn within
//!   `+-`[`PLASMA_CURRENT_A`]), as a plasma plan gives the allocator, and inside the final
//!   distance with the potential-difference limit of [`super::DEMO_FINAL_DISTANCE_M`];
//! - **open-limit** demands: without a gun, forces along a thruster axis large enough that
//!   the optimum sits at the open voltage limit `+-(V_th - 1 V)`.
//!
//! Everything is drawn from a `ChaCha8Rng` seeded by the caller: the same seed gives the
//! same sample, bit for bit.

use alloc::vec::Vec;

use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::Error;
use crate::allocation::{AllocatorConfig, Demand};
use crate::coulomb::{CoulombInteraction, CoulombModel};
use crate::orbit::Mee;
use crate::orbit::frames::rtn_axes;
use crate::sim::simulate;

/// Largest dispersion of a dispersed start's chaser position, m per ECI axis.
pub const START_DISPERSION_M: f64 = 5.0;
/// Largest dispersion of a dispersed start's chaser velocity, m/s per ECI axis.
pub const START_DISPERSION_MPS: f64 = 2e-3;
/// Largest magnitude of a drawn plasma (environment) current, A.
pub const PLASMA_CURRENT_A: f64 = 2e-5;

/// Where an input of the sample comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SampleKind {
    /// A record of a docking run: its stage (0 before the first separation).
    Trajectory {
        /// The run: 0 the nominal start, then the dispersed starts.
        run: u32,
        /// The stage at the record.
        stage: u32,
    },
    /// A demand whose optimum sits at the open voltage limit (no gun).
    OpenLimit,
}

/// Which allocator configuration an input is allocated with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SampleLayout {
    /// The hybrid scenario's configuration (Debye-shielded, electron gun).
    Hybrid,
    /// The same with point charges.
    PointCharge,
    /// Point charges and no gun (`V_c` within `+-V_th`).
    NoGun,
}

/// One allocation input of the sample.
#[derive(Debug, Clone, Copy)]
pub struct SampleInput {
    /// The allocator configuration.
    pub config: AllocatorConfig,
    /// The demand (force N and geometry m in chaser RTN, limits, environment current A).
    pub demand: Demand,
    /// Where it comes from.
    pub kind: SampleKind,
    /// Which configuration it is allocated with.
    pub layout: SampleLayout,
}

/// The allocator configurations of the sample: the hybrid scenario's, with point charges,
/// and with point charges and no gun.
///
/// # Errors
/// Never for these constants; typed for uniformity.
pub fn sample_configs() -> Result<[(SampleLayout, AllocatorConfig); 3], Error> {
    let hybrid = super::demo_allocator_config(super::DEMO_VOLTAGE_MAX_V)?;
    let mut point = hybrid;
    point.coulomb =
        CoulombInteraction::try_new(*hybrid.coulomb.spheres(), CoulombModel::PointCharge)?;
    let mut no_gun = point;
    no_gun.gun = None;
    Ok([
        (SampleLayout::Hybrid, hybrid),
        (SampleLayout::PointCharge, point),
        (SampleLayout::NoGun, no_gun),
    ])
}

/// One record of a docking: the demanded force (N), the target's position (m), both chaser
/// RTN, and the stage.
type Step = (Vector3<f64>, Vector3<f64>, u32);

/// The trajectory records of one hybrid docking from the start `chaser`.
fn docking(chaser: Option<Mee>) -> Result<Vec<Step>, Error> {
    let mut d = super::hybrid()?;
    if let Some(c) = chaser {
        d.config.chaser = c;
    }
    let mu = d.config.mu_m3_s2;
    let run = simulate(&d.config, &mut d.controller(false)?)?;
    let mut out = Vec::with_capacity(run.records.len());
    for r in &run.records {
        let mee = |x: &[f64; 6]| Mee::try_new(x[0], x[1], x[2], x[3], x[4], x[5]);
        let ts = mee(&r.target_mee)?.to_cartesian(mu)?;
        let cs = mee(&r.chaser_mee)?.to_cartesian(mu)?;
        let axes = rtn_axes(&cs)?;
        out.push((
            Vector3::from(r.demand_rtn_mps2) * r.mass_kg,
            axes.tr_mul(&(ts.r_m - cs.r_m)),
            r.stage,
        ));
    }
    Ok(out)
}

/// The sample (module docs): the records of the nominal docking and of `dispersed` dispersed
/// starts, each allocated with the three configurations of [`sample_configs`], then
/// `open_limit` open-limit demands; drawn from `seed`.
///
/// # Errors
/// The simulation's errors (none for the demo's constants and these dispersions).
pub fn allocation_sample(
    seed: u64,
    dispersed: u32,
    open_limit: usize,
) -> Result<Vec<SampleInput>, Error> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let configs = sample_configs()?;
    let nominal = super::hybrid()?;
    let mu = nominal.config.mu_m3_s2;
    let final_distance = super::DEMO_FINAL_DISTANCE_M;
    let mut out = Vec::new();
    for run in 0..=dispersed {
        let start = if run == 0 {
            None
        } else {
            let mut s = nominal.config.chaser.to_cartesian(mu)?;
            for (r, v) in s.r_m.iter_mut().zip(s.v_mps.iter_mut()) {
                *r += rng.random_range(-START_DISPERSION_M..START_DISPERSION_M);
                *v += rng.random_range(-START_DISPERSION_MPS..START_DISPERSION_MPS);
            }
            Some(Mee::from_cartesian(&s, mu)?)
        };
        for (force, position, stage) in docking(start)? {
            for &(layout, config) in &configs {
                let mut demand = Demand::new(force, position);
                if rng.random_range(0.0..1.0) < 0.5 {
                    demand.environment_current_a =
                        rng.random_range(-PLASMA_CURRENT_A..PLASMA_CURRENT_A);
                }
                if position.norm() < final_distance {
                    demand.max_potential_difference_v = Some(rng.random_range(0.0..100.0));
                }
                out.push(SampleInput {
                    config,
                    demand,
                    kind: SampleKind::Trajectory { run, stage },
                    layout,
                });
            }
        }
    }
    let (_, no_gun) = configs[2];
    for _ in 0..open_limit {
        // Along a thruster axis, beyond what the slowed side can give at V_c = 0: the
        // boosted polarity at the open limit is the cheapest (or only) way.
        let axis = rng.random_range(0..6usize);
        let sign = if axis % 2 == 0 { 1.0 } else { -1.0 };
        let direction = match axis / 2 {
            0 => Vector3::x(),
            1 => Vector3::y(),
            _ => Vector3::z(),
        } * sign;
        // The six-axis layout's thrusters are alike.
        let Some(&thruster) = no_gun.thrusters.as_slice().first() else {
            break;
        };
        let at_limit = thruster.current_max_a()
            * thruster.thrust_coefficient_n_per_a(
                crate::thruster::Polarity::Positive,
                no_gun.chaser_voltage_limit_v() - 1.0,
            )?;
        let force = direction * (at_limit * rng.random_range(0.75..0.999));
        let distance = rng.random_range(3.0..60.0);
        let mut position = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        if position.norm() < 1e-3 {
            position = Vector3::x();
        }
        let mut demand = Demand::new(force, position.normalize() * distance);
        if rng.random_range(0.0..1.0) < 0.5 {
            demand.environment_current_a = rng.random_range(-PLASMA_CURRENT_A..PLASMA_CURRENT_A);
        }
        out.push(SampleInput {
            config: no_gun,
            demand,
            kind: SampleKind::OpenLimit,
            layout: SampleLayout::NoGun,
        });
    }
    Ok(out)
}
