//! The run totals: what the summary reports that the control steps accumulate. Counts
//! of steps and saturated steps, peaks (demand in m/s^2, currents in A, potential errors
//! in V), integrals over the held steps (thruster delta-v in m/s, Coulomb impulse in N s,
//! gun energies in J), the closest approach (centre distance, m) and every stage
//! separation.

use alloc::vec::Vec;

use nalgebra::Vector3;

use super::step::Step;
use crate::orbit::frames::RelativeState;
use crate::sim::record::{KnowledgeSummary, PlasmaSummary, Separation};

/// Running totals over the control steps.
#[derive(Debug, Clone, Default)]
pub(super) struct Totals {
    /// Control steps taken.
    pub control_steps: u64,
    /// Of which saturated.
    pub saturated_steps: u64,
    /// Largest demand `|U|`, m/s^2.
    pub peak_demand_mps2: f64,
    /// Thrust delta-v, m/s.
    pub thruster_delta_v_mps: f64,
    /// Coulomb impulse, N s.
    pub coulomb_impulse_ns: f64,
    /// Largest total emitter current, A.
    pub peak_current_a: f64,
    /// Largest `|charge balance residual|`, A.
    pub max_charge_residual_a: f64,
    /// The plasma's totals (runs in a plasma).
    pub plasma: Option<PlasmaSummary>,
    /// The largest knowledge errors (runs with `[uncertainty]`).
    pub knowledge: Option<KnowledgeSummary>,
    /// The chaser mass of the last step counted, kg.
    mass_kg: f64,
    /// Closest centre distance at a control instant, m (infinite before the first).
    pub min_distance_m: f64,
    /// The stage separations, in order.
    pub separations: Vec<Separation>,
}

impl Totals {
    /// Nothing counted yet.
    pub(super) fn new() -> Self {
        Self {
            min_distance_m: f64::INFINITY,
            ..Self::default()
        }
    }

    /// Counts `step`, taken at the true relative state `truth` with the chaser mass
    /// `mass_kg` (kg).
    pub(super) fn add_step(&mut self, step: &Step, mass_kg: f64, truth: &RelativeState) {
        if let Some(k) = &step.knowledge {
            let s = self.knowledge.get_or_insert_with(KnowledgeSummary::default);
            s.add(k, truth);
        }
        self.control_steps += 1;
        self.saturated_steps += u64::from(step.saturated);
        self.peak_demand_mps2 = self
            .peak_demand_mps2
            .max(step.control.demand_rtn_mps2.norm());
        self.mass_kg = mass_kg;
        if let Some(a) = &step.actuator {
            let total: f64 = a.thruster_currents_a.iter().map(|[p, n]| p + n).sum();
            self.peak_current_a = self.peak_current_a.max(total);
            self.max_charge_residual_a = self.max_charge_residual_a.max(a.charge_residual_a.abs());
            if let Some(p) = &step.plasma {
                let error = (p.settled.chaser_v - a.chaser_potential_v)
                    .abs()
                    .max((p.settled.target_v - a.target_potential_v).abs());
                let s = self.plasma.get_or_insert_with(PlasmaSummary::default);
                s.max_potential_error_v = s.max_potential_error_v.max(error);
                s.peak_gun_current_a = s.peak_gun_current_a.max(a.gun_current_a);
                s.peak_target_gun_required_a = s
                    .peak_target_gun_required_a
                    .max(p.target_gun.required_a.abs());
                s.peak_target_gun_current_a =
                    s.peak_target_gun_current_a.max(p.target_gun.emitted_a);
                s.target_gun_short_steps += u64::from(p.target_gun.short);
            }
        }
    }

    /// The closest approach so far, with the centre distance `distance_m` (m).
    pub(super) fn add_distance(&mut self, distance_m: f64) {
        self.min_distance_m = self.min_distance_m.min(distance_m);
    }

    /// Accumulates the held step's thrust delta-v and Coulomb impulse over `dt_s` (the
    /// Coulomb force at the control instant; it changes by ~1e-6 of itself in a second).
    pub(super) fn add_time(&mut self, step: &Step, dt_s: f64) {
        if let Some(a) = &step.actuator {
            self.thruster_delta_v_mps +=
                Vector3::from(a.thrust_force_rtn_n).norm() / self.mass_kg * dt_s;
            self.coulomb_impulse_ns += Vector3::from(a.coulomb_force_rtn_n).norm() * dt_s;
        }
        if let (Some(p), Some(s)) = (&step.plasma, &mut self.plasma) {
            s.gun_energy_j += p.gun_power_w * dt_s;
            s.target_gun_energy_j += p.target_gun.power_w * dt_s;
        }
    }
}
