//! An electron beam fired from one craft (the servicer, the emitter) at the other (the
//! target, the collector), as in Hammerl & Schaub 2024 and Basilisk's charging modules.
//!
//! Beam electrons leave the servicer at potential `phi_S` with energy `E_EB` and land on
//! the target at `phi_T` with `E_eff = E_EB - phi_S + phi_T` (eV). They reach it when
//! `E_EB > phi_S - phi_T`; then, with the turn-on energy `T_EB` (eV, Basilisk: 20):
//!
//! ```text
//! I_EB,S = +I_EB (1 - exp(-E_eff / T_EB))            on the servicer (electrons leave)
//! I_EB,T = -alpha I_EB (1 - exp(-E_eff / T_EB))      on the target (the fraction alpha lands)
//! I_SEE,EB = Y_e(E_eff) |I_EB,T|,  I_BS,EB = Y_BS(E_eff) |I_EB,T|   (target, from its yields)
//! ```
//!
//! and all are zero otherwise (the beam is turned back).

use super::{ChargingError, CraftCurrents};
use crate::check::check_param;
use crate::math;

/// Basilisk's beam turn-on energy `T_EB`, eV (hard-coded in `spacecraftChargingDynamics`,
/// the default of `spacecraftChargingEquilibrium`).
pub const BASILISK_BEAM_TURN_ON_EV: f64 = 20.0;

/// The electron beam from the servicer to the target.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ElectronBeam {
    energy_ev: f64,
    current_a: f64,
    alpha: f64,
    turn_on_ev: f64,
}

/// The beam's currents at a pair of potentials, A, with their derivatives with respect to
/// the potential of the craft they act on (A/V).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BeamCurrents {
    /// On the servicer, `I_EB,S` (>= 0), A.
    pub servicer_a: f64,
    /// `dI_EB,S / dphi_S`, A/V.
    pub servicer_slope_a_per_v: f64,
    /// Beam electrons landing on the target, `I_EB,T` (<= 0), A.
    pub target_a: f64,
    /// Secondary electrons they release from the target (>= 0), A.
    pub target_see_a: f64,
    /// Beam electrons backscattered by the target (>= 0), A.
    pub target_backscatter_a: f64,
    /// `d(I_EB,T + I_SEE,EB + I_BS,EB) / dphi_T`, A/V.
    pub target_slope_a_per_v: f64,
}

impl BeamCurrents {
    /// Sum of the beam currents on the target, A.
    #[must_use]
    pub fn target_total_a(&self) -> f64 {
        self.target_a + self.target_see_a + self.target_backscatter_a
    }
}

impl ElectronBeam {
    /// A beam of energy `energy_ev` (eV, >= 0) and current `current_a` (A, >= 0: electrons
    /// leaving the servicer), of which the fraction `alpha` (in `[0, 1]`) lands on the
    /// target; turn-on energy [`BASILISK_BEAM_TURN_ON_EV`] (change with
    /// [`Self::with_turn_on_energy`]).
    ///
    /// # Errors
    /// [`ChargingError::BadParameter`] naming the parameter.
    pub fn try_new(energy_ev: f64, current_a: f64, alpha: f64) -> Result<Self, ChargingError> {
        Ok(Self {
            energy_ev: check_param("beam energy E_EB", energy_ev, "eV", ">= 0", |x| x >= 0.0)?,
            current_a: check_param("beam current I_EB", current_a, "A", ">= 0", |x| x >= 0.0)?,
            alpha: check_param(
                "beam landing fraction alpha",
                alpha,
                "-",
                "in [0, 1]",
                |x| (0.0..=1.0).contains(&x),
            )?,
            turn_on_ev: BASILISK_BEAM_TURN_ON_EV,
        })
    }

    /// The same beam with the turn-on energy `T_EB` (eV, > 0).
    ///
    /// # Errors
    /// [`ChargingError::BadParameter`] for a bad energy.
    pub fn with_turn_on_energy(self, turn_on_ev: f64) -> Result<Self, ChargingError> {
        Ok(Self {
            turn_on_ev: check_param("beam turn-on energy T_EB", turn_on_ev, "eV", "> 0", |x| {
                x > 0.0
            })?,
            ..self
        })
    }

    /// `E_EB`, eV.
    #[must_use]
    pub fn energy_ev(&self) -> f64 {
        self.energy_ev
    }

    /// `I_EB`, A.
    #[must_use]
    pub fn current_a(&self) -> f64 {
        self.current_a
    }

    /// `alpha`.
    #[must_use]
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// `T_EB`, eV.
    #[must_use]
    pub fn turn_on_ev(&self) -> f64 {
        self.turn_on_ev
    }

    /// Landing energy on the target `E_eff = E_EB - phi_S + phi_T`, eV.
    #[must_use]
    pub fn landing_energy_ev(&self, phi_servicer_v: f64, phi_target_v: f64) -> f64 {
        self.energy_ev - phi_servicer_v + phi_target_v
    }

    /// The beam's currents at the servicer potential `phi_servicer_v` and target potential
    /// `phi_target_v` (V); the target's secondary and backscatter yields from `target`.
    ///
    /// # Errors
    /// [`ChargingError::BadParameter`] for a non-finite potential.
    pub fn currents<T: CraftCurrents + ?Sized>(
        &self,
        target: &T,
        phi_servicer_v: f64,
        phi_target_v: f64,
    ) -> Result<BeamCurrents, ChargingError> {
        let phi_s = check_param(
            "servicer potential phi_S",
            phi_servicer_v,
            "V",
            "finite",
            |_| true,
        )?;
        let phi_t = check_param(
            "target potential phi_T",
            phi_target_v,
            "V",
            "finite",
            |_| true,
        )?;
        let e_eff = self.landing_energy_ev(phi_s, phi_t);
        if !(self.energy_ev > phi_s - phi_t) {
            return Ok(BeamCurrents::default());
        }
        let decay = math::exp(-e_eff / self.turn_on_ev);
        let on = 1.0 - decay;
        // d(on)/dE_eff; dE_eff/dphi_S = -1, dE_eff/dphi_T = +1.
        let d_on = decay / self.turn_on_ev;
        let landing = self.alpha * self.current_a * on;
        let d_landing = self.alpha * self.current_a * d_on;
        let y = target.beam_yields(e_eff)?;
        Ok(BeamCurrents {
            servicer_a: self.current_a * on,
            servicer_slope_a_per_v: -self.current_a * d_on,
            target_a: -landing,
            target_see_a: y.see * landing,
            target_backscatter_a: y.backscatter * landing,
            target_slope_a_per_v: -d_landing
                + (y.d_see_per_ev + y.d_backscatter_per_ev) * landing
                + (y.see + y.backscatter) * d_landing,
        })
    }
}
