//! Maxwellian plasma currents in the orbit-motion-limited (OML) forms for a convex
//! conducting body (Hammerl & Schaub 2024; Lai ch. 2-3), as Basilisk's
//! `spacecraftChargingDynamics` implements them.
//!
//! With the mean thermal speed `v = sqrt(8 q T / (pi m))` (T in eV) and the random
//! current `I_0 = A q n v / 4` of a species on the total area `A`:
//!
//! | species | attracted (linear in phi/T) | repelled (Boltzmann) |
//! |---|---|---|
//! | electrons, `I_e0 = A q n_e v_e / 4` | `-I_e0 (1 + phi/T_e)`, phi > 0 | `-I_e0 exp(phi/T_e)`, phi <= 0 |
//! | ions (thermal), `I_i0 = A q n_i v_i / 4` | `I_i0 (1 - phi/T_i)`, phi <= 0 | `I_i0 exp(-phi/T_i)`, phi > 0 |
//!
//! When the ion flow relative to the craft is faster than the ion thermal speed
//! (`v_rel > v_i`), the ions arrive as a beam: the ram current `I_i = q n_i v_rel A_ram`
//! on the cross-section facing the flow, independent of phi (the repulsion of ram ions
//! above `phi = m_i v_rel^2 / (2 q)` is not modelled). Basilisk puts the sunlit area in
//! place of `A_ram`; [`RamArea::Sunlit`] reproduces it.

use super::{ChargingError, CraftCurrents, Currents, Evaluation, Photoemission, Surface};
use crate::check::check_param;
use crate::constants::{ELECTRON_MASS_KG, ELEMENTARY_CHARGE_C, PROTON_MASS_KG};
use crate::math;

/// The proton mass Basilisk 2.12.1 uses for the ions, kg (CODATA 2014). It differs from
/// [`PROTON_MASS_KG`] (CODATA 2018) by 1.4e-8 relative, which moves the ion current by
/// 7e-9: pass it to [`MaxwellianPlasma::with_ion_mass`] to reproduce Basilisk's numbers.
pub const BASILISK_PROTON_MASS_KG: f64 = 1.672_621_9e-27;

/// Mean thermal speed `sqrt(8 q T / (pi m))` of a Maxwellian species of temperature
/// `temperature_ev` (eV) and particle mass `mass_kg` (kg), m/s.
#[must_use]
pub fn mean_thermal_speed_m_s(temperature_ev: f64, mass_kg: f64) -> f64 {
    math::sqrt(8.0 * ELEMENTARY_CHARGE_C * temperature_ev / (core::f64::consts::PI * mass_kg))
}

/// A Maxwellian electron-ion plasma (singly charged ions).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MaxwellianPlasma {
    electron_density_m3: f64,
    electron_temperature_ev: f64,
    ion_density_m3: f64,
    ion_temperature_ev: f64,
    ion_mass_kg: f64,
}

impl MaxwellianPlasma {
    /// Electron and ion number densities (m^-3, >= 0) and temperatures (eV, > 0), with
    /// protons as the ions ([`PROTON_MASS_KG`]; change with [`Self::with_ion_mass`]).
    /// GEO in a storm: about 1e6 m^-3 and 2 keV; LEO: 1e10 to 1e12 m^-3 and 0.1 to 0.2 eV.
    ///
    /// # Errors
    /// [`ChargingError::BadParameter`] naming the parameter.
    pub fn try_new(
        electron_density_m3: f64,
        electron_temperature_ev: f64,
        ion_density_m3: f64,
        ion_temperature_ev: f64,
    ) -> Result<Self, ChargingError> {
        let positive = |x: f64| x > 0.0;
        let non_negative = |x: f64| x >= 0.0;
        Ok(Self {
            electron_density_m3: check_param(
                "electron density n_e",
                electron_density_m3,
                "m^-3",
                ">= 0",
                non_negative,
            )?,
            electron_temperature_ev: check_param(
                "electron temperature T_e",
                electron_temperature_ev,
                "eV",
                "> 0",
                positive,
            )?,
            ion_density_m3: check_param(
                "ion density n_i",
                ion_density_m3,
                "m^-3",
                ">= 0",
                non_negative,
            )?,
            ion_temperature_ev: check_param(
                "ion temperature T_i",
                ion_temperature_ev,
                "eV",
                "> 0",
                positive,
            )?,
            ion_mass_kg: PROTON_MASS_KG,
        })
    }

    /// The same plasma with ions of mass `ion_mass_kg` (kg, > 0; e.g. 16 u for O+ in LEO,
    /// [`BASILISK_PROTON_MASS_KG`] to reproduce Basilisk).
    ///
    /// # Errors
    /// [`ChargingError::BadParameter`] for a bad mass.
    pub fn with_ion_mass(self, ion_mass_kg: f64) -> Result<Self, ChargingError> {
        Ok(Self {
            ion_mass_kg: check_param("ion mass m_i", ion_mass_kg, "kg", "> 0", |x| x > 0.0)?,
            ..self
        })
    }

    /// `n_e`, m^-3.
    #[must_use]
    pub fn electron_density_m3(&self) -> f64 {
        self.electron_density_m3
    }

    /// `T_e`, eV.
    #[must_use]
    pub fn electron_temperature_ev(&self) -> f64 {
        self.electron_temperature_ev
    }

    /// `n_i`, m^-3.
    #[must_use]
    pub fn ion_density_m3(&self) -> f64 {
        self.ion_density_m3
    }

    /// `T_i`, eV.
    #[must_use]
    pub fn ion_temperature_ev(&self) -> f64 {
        self.ion_temperature_ev
    }

    /// `m_i`, kg.
    #[must_use]
    pub fn ion_mass_kg(&self) -> f64 {
        self.ion_mass_kg
    }

    /// Electron mean thermal speed `v_e`, m/s.
    #[must_use]
    pub fn electron_thermal_speed_m_s(&self) -> f64 {
        mean_thermal_speed_m_s(self.electron_temperature_ev, ELECTRON_MASS_KG)
    }

    /// Ion mean thermal speed `v_i`, m/s.
    #[must_use]
    pub fn ion_thermal_speed_m_s(&self) -> f64 {
        mean_thermal_speed_m_s(self.ion_temperature_ev, self.ion_mass_kg)
    }
}

/// Which area collects the ram ion current.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum RamArea {
    /// The cross-section facing the flow, [`Surface::ram_area_m2`] (the physics).
    #[default]
    Projected,
    /// The sunlit area, [`Surface::sunlit_area_m2`]: Basilisk 2.12.1 compatibility (its
    /// ram current vanishes in eclipse).
    Sunlit,
}

/// One craft in a Maxwellian plasma: OML electron and ion currents and photoemission.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MaxwellianCraft {
    plasma: MaxwellianPlasma,
    photoemission: Photoemission,
    surface: Surface,
    ion_flow_speed_m_s: f64,
    ram_area: RamArea,
}

impl MaxwellianCraft {
    /// The craft's `surface` in `plasma`, emitting photoelectrons per `photoemission` from
    /// its sunlit area, with the ions flowing past it at `ion_flow_speed_m_s` (m/s, >= 0:
    /// the speed of the ion bulk flow relative to the craft, `|v_craft - v_ion|`; Basilisk
    /// uses the difference of the two speeds `| |v_craft| - v_bulk |`). The ram current
    /// is collected on [`RamArea::Projected`].
    ///
    /// # Errors
    /// [`ChargingError::BadParameter`] for a bad flow speed.
    pub fn try_new(
        plasma: MaxwellianPlasma,
        photoemission: Photoemission,
        surface: Surface,
        ion_flow_speed_m_s: f64,
    ) -> Result<Self, ChargingError> {
        Ok(Self {
            plasma,
            photoemission,
            surface,
            ion_flow_speed_m_s: check_param(
                "ion flow speed relative to the craft",
                ion_flow_speed_m_s,
                "m/s",
                ">= 0",
                |x| x >= 0.0,
            )?,
            ram_area: RamArea::Projected,
        })
    }

    /// The same craft with the ram current on `ram_area` ([`RamArea::Sunlit`] for
    /// Basilisk compatibility).
    #[must_use]
    pub fn with_ram_area(self, ram_area: RamArea) -> Self {
        Self { ram_area, ..self }
    }

    /// The plasma.
    #[must_use]
    pub fn plasma(&self) -> &MaxwellianPlasma {
        &self.plasma
    }

    /// The surface.
    #[must_use]
    pub fn surface(&self) -> &Surface {
        &self.surface
    }

    /// True when the ions arrive as a ram flow (`v_rel > v_i`), false for the thermal
    /// (OML) ion current.
    #[must_use]
    pub fn ion_ram_limited(&self) -> bool {
        self.plasma.ion_thermal_speed_m_s() < self.ion_flow_speed_m_s
    }

    fn electron(&self, phi_v: f64) -> (f64, f64) {
        let p = &self.plasma;
        let i0 = 0.25
            * self.surface.area_m2
            * ELEMENTARY_CHARGE_C
            * p.electron_density_m3
            * p.electron_thermal_speed_m_s();
        let t = p.electron_temperature_ev;
        if phi_v <= 0.0 {
            let i = -i0 * math::exp(phi_v / t);
            (i, i / t)
        } else {
            (-i0 * (1.0 + phi_v / t), -i0 / t)
        }
    }

    fn ion(&self, phi_v: f64) -> (f64, f64) {
        let p = &self.plasma;
        let v_i = p.ion_thermal_speed_m_s();
        if v_i >= self.ion_flow_speed_m_s {
            let i0 = 0.25 * self.surface.area_m2 * ELEMENTARY_CHARGE_C * p.ion_density_m3 * v_i;
            let t = p.ion_temperature_ev;
            if phi_v <= 0.0 {
                (i0 * (1.0 - phi_v / t), -i0 / t)
            } else {
                let i = i0 * math::exp(-phi_v / t);
                (i, -i / t)
            }
        } else {
            let area = match self.ram_area {
                RamArea::Projected => self.surface.ram_area_m2,
                RamArea::Sunlit => self.surface.sunlit_area_m2,
            };
            (
                area * ELEMENTARY_CHARGE_C * p.ion_density_m3 * self.ion_flow_speed_m_s,
                0.0,
            )
        }
    }
}

impl CraftCurrents for MaxwellianCraft {
    fn evaluate(&self, phi_v: f64) -> Result<Evaluation, ChargingError> {
        let phi_v = check_param("craft potential phi", phi_v, "V", "finite", |_| true)?;
        let (e, de) = self.electron(phi_v);
        let (i, di) = self.ion(phi_v);
        let (ph, dph) = self
            .photoemission
            .current_and_slope(self.surface.sunlit_area_m2, phi_v);
        Ok(Evaluation {
            currents: Currents {
                electron_a: e,
                ion_a: i,
                photoelectron_a: ph,
                ..Currents::default()
            },
            slopes: Currents {
                electron_a: de,
                ion_a: di,
                photoelectron_a: dph,
                ..Currents::default()
            },
        })
    }
}
