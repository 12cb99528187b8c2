//! The chaser's mass book: its mass at every instant of a run, kg.
//!
//! The mass is the stage mass (eq 30: the initial mass less the stages dropped, docs/model.md
//! section 5) less the propellant used since the start. The propellant flows at the held
//! allocation's rate (kg/s, constant over a control period), so under zero-order hold the
//! book is exact: the propellant used by `t` is the amount at the start of the hold plus
//! the flow times the time since. Times are the run's simulated time, s.

use crate::sim::{SimError, SimulateError as Error};
use crate::staging::StageSchedule;

/// The mass book of one run.
#[derive(Debug, Clone, Copy)]
pub(super) struct MassBook {
    /// The chaser's mass with the stages dropped so far and no propellant used, kg.
    stage_mass_kg: f64,
    /// Propellant used from the start to `hold_start_s`, kg.
    propellant_kg: f64,
    /// Propellant flow of the held command, kg/s.
    mass_flow_kg_s: f64,
    /// Start of the held command (or of its part after a separation), s.
    hold_start_s: f64,
    /// The chaser's mass at the current control instant, kg.
    mass_kg: f64,
    /// The number of the next stage separation (1 before the first).
    next_separation: u32,
}

impl MassBook {
    /// The book at the start: the stage mass `stage_mass_kg` (kg), nothing used.
    pub(super) fn new(stage_mass_kg: f64) -> Self {
        Self {
            stage_mass_kg,
            propellant_kg: 0.0,
            // Both set by the first control step, before they are read.
            mass_flow_kg_s: 0.0,
            hold_start_s: 0.0,
            mass_kg: stage_mass_kg,
            next_separation: 1,
        }
    }

    /// The chaser's mass at the current control instant, kg.
    pub(super) fn mass_kg(&self) -> f64 {
        self.mass_kg
    }

    /// The number of the next stage separation (1 before the first); the stage the
    /// chaser is in is one less.
    pub(super) fn next_separation(&self) -> u32 {
        self.next_separation
    }

    /// Propellant used by `t_s` (s), kg: the amount at the start of the hold plus the held
    /// flow since.
    fn propellant_at(&self, t_s: f64) -> f64 {
        self.propellant_kg + self.mass_flow_kg_s * (t_s - self.hold_start_s)
    }

    /// A command held from `t_s` (s) with the propellant flow `mass_flow_kg_s` (kg/s).
    pub(super) fn hold(&mut self, t_s: f64, mass_flow_kg_s: f64) {
        self.mass_flow_kg_s = mass_flow_kg_s;
        self.hold_start_s = t_s;
    }

    /// The next stage separation at `t_s` (s), by `schedule`: the stage dropped, the
    /// flow going on from there. Returns its number and the propellant used by then, kg.
    ///
    /// # Errors
    /// The schedule's error for the mass after the separation.
    pub(super) fn separate(
        &mut self,
        t_s: f64,
        schedule: &StageSchedule,
    ) -> Result<(u32, f64), Error> {
        let n = self.next_separation;
        let used = self.propellant_at(t_s);
        self.mass_kg = schedule.mass_after_separation_kg(n, used)?;
        self.stage_mass_kg = self.mass_kg + used;
        self.propellant_kg = used;
        self.hold_start_s = t_s;
        self.next_separation += 1;
        Ok((n, used))
    }

    /// The next control instant `t_s` (s): the propellant used over the segment and the
    /// mass it leaves.
    ///
    /// # Errors
    /// [`SimError::MassExhausted`] when the mass is no longer positive.
    pub(super) fn end_segment(&mut self, t_s: f64) -> Result<(), Error> {
        self.propellant_kg = self.propellant_at(t_s);
        self.hold_start_s = t_s;
        self.mass_kg = self.stage_mass_kg - self.propellant_kg;
        if !(self.mass_kg > 0.0) {
            return Err(SimError::MassExhausted {
                t_s,
                mass_kg: self.mass_kg,
            }
            .into());
        }
        Ok(())
    }

    /// The propellant used by the end of the run at `t_s` (s) and the mass it leaves, kg.
    pub(super) fn at_end(&self, t_s: f64) -> (f64, f64) {
        let propellant = self.propellant_at(t_s);
        (propellant, self.stage_mass_kg - propellant)
    }
}
