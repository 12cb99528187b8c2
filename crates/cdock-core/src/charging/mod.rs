//! Spacecraft charging: the currents a craft collects from and emits into the plasma, its
//! floating potential and charging time constant (issue 13; Hammerl & Schaub 2024 and
//! Lai, *Fundamentals of Spacecraft Charging*, as implemented by Basilisk's
//! `spacecraftChargingDynamics` and `spacecraftChargingEquilibrium` modules).
//!
//! Pure functions of the craft potential `phi` (V, relative to the plasma far away) and the
//! environment: no heap, no state, `no_std`. Temperatures are in eV (`k_B T / e`), so
//! `phi / T` is dimensionless; currents are in A, positive when they raise the potential
//! (ions arriving, electrons leaving).
//!
//! | part | currents | code |
//! |---|---|---|
//! | Maxwellian plasma, orbit-motion limited | `I_e = -A q n_e v_e / 4 * {exp(phi/T_e), 1 + phi/T_e}` (phi <= 0, > 0); `I_i = A q n_i v_i / 4 * {1 - phi/T_i, exp(-phi/T_i)}`, or the ram current `q n_i v_rel A_ram` when `v_rel > v_i`; `v = sqrt(8 q T / (pi m))` | [`maxwellian`] |
//! | photoelectrons | `I_ph = j_ph A_sun * {1, exp(-phi/T_ph)}` | [`Photoemission`] |
//! | tabulated spectra with yields | `I_e = -q A INT E/(E-phi) F_e(E-phi) dE`, ions with `E+phi`; secondaries and backscatter with the yield tables, times `exp(-phi/T)` when `phi > 0` | [`spectrum`] |
//! | electron beam between two craft | `I_EB (1 - exp(-(E_EB - phi_S + phi_T)/T_EB))` on the emitter, `-alpha` times it on the collector, when `E_EB > phi_S - phi_T` | [`beam`] |
//! | floating potential, time constant | root of the total current (Brent, bracketed); `tau = C / |dI/dphi|` | [`floating`] |
//! | eclipse | sunlit area zero in the cylindrical Earth shadow | [`sunlit_fraction`] |
//! | guns holding a commanded potential | the electron gun (to raise) or the ion gun (to lower) at `I_g = -I_env(V) / (-s_g)` within `[0, I_g,max]` where the beam escapes, else the craft floats | [`hold`] |
//! | the scenario's plasma | `[environment.plasma]`: presets, overrides, each craft's areas and capacitance | [`environment`] |
//!
//! Every model implements [`CraftCurrents`]: the current components at a potential and
//! their analytic derivatives `dI/dphi` (A/V). Basilisk's quirks are reproduced only
//! through explicit options: [`maxwellian::RamArea::Sunlit`] (the ram current on the
//! sunlit area), [`floating::BeamCoupling::BasiliskSequential`] (the servicer's beam
//! current evaluated with the target at 0 V), and its constants
//! [`BASILISK_PROTON_MASS_KG`] (CODATA 2014) and
//! [`BASILISK_EQUILIBRIUM_ELEMENTARY_CHARGE_C`] (rounded). The physical constants are in
//! [`crate::constants`] (CODATA 2018 / SI 2019).

pub mod beam;
pub mod environment;
pub mod floating;
pub mod hold;
pub mod maxwellian;
pub mod spectrum;

pub use beam::{BASILISK_BEAM_TURN_ON_EV, BeamCurrents, ElectronBeam};
pub use environment::{
    CraftPlace, CraftPlasmaSettings, Illumination, PlasmaCommands, PlasmaEnvironment, PlasmaPair,
    PlasmaParameters, PlasmaPlan, PlasmaPreset, PlasmaSettings, SettledPotentials,
};
pub use floating::{
    BeamCoupling, PairPotentials, RootSettings, floating_potential_v, pair_floating_potentials,
    servicer_current, target_current, time_constant_s,
};
pub use hold::{GunHold, HoldingGunChoice, HoldingGunSettings, HoldingGuns, hold};
pub use maxwellian::{BASILISK_PROTON_MASS_KG, MaxwellianCraft, MaxwellianPlasma, RamArea};
pub use spectrum::{
    BASILISK_EQUILIBRIUM_ELEMENTARY_CHARGE_C, MAX_TRAPEZOIDS, Spectrum, SpectrumCraft,
    SpectrumSettings, Yields,
};

use nalgebra::Vector3;

use crate::check::{Num, check_param};
use crate::perturbation::SolarRadiationPressure;

/// Errors of the charging models. Each names the parameter, its value, unit and allowed
/// range.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ChargingError {
    /// A parameter was NaN, infinite or outside its range.
    #[error("{name} = {value} {unit} is out of range: must be {}", crate::check::InRange(range), value = Num(*value))]
    BadParameter {
        /// Parameter name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// Its unit.
        unit: &'static str,
        /// The allowed range, in words.
        range: &'static str,
    },
    /// The energy grid of a spectrum has fewer than two points.
    #[error("the energy grid has {len} points; a spectrum needs at least 2")]
    TooFewEnergies {
        /// Number of grid points given.
        len: usize,
    },
    /// A table does not have one entry per grid energy.
    #[error("table {name} has {len} entries; it must have {expected}, one per grid energy")]
    TableLength {
        /// Which table.
        name: &'static str,
        /// Its length.
        len: usize,
        /// The length of the energy grid.
        expected: usize,
    },
    /// The energy grid is not strictly increasing.
    #[error(
        "energies_ev[{index}] = {value} eV must be above energies_ev[{}] = {previous} eV: \
         the grid must be strictly increasing",
        index - 1,
        value = Num(*value), previous = Num(*previous)
    )]
    EnergiesNotIncreasing {
        /// Index of the offending entry (>= 1).
        index: usize,
        /// Its energy, eV.
        value: f64,
        /// The entry before it, eV.
        previous: f64,
    },
    /// A table entry is NaN, infinite, negative (fluxes, yields) or non-positive
    /// (energies).
    #[error("{name}[{index}] = {value} {unit} must be finite and {range}", value = Num(*value))]
    BadTableEntry {
        /// Which table.
        name: &'static str,
        /// Index of the entry.
        index: usize,
        /// The entry.
        value: f64,
        /// Its unit.
        unit: &'static str,
        /// The allowed range.
        range: &'static str,
    },
    /// The total current has the same sign at both ends of the bracket: no floating
    /// potential inside it.
    #[error(
        "no floating potential in [{lo_v}, {hi_v}] V: the total current does not change \
         sign (I = {current_lo_a} A at {lo_v} V, {current_hi_a} A at {hi_v} V)",
        lo_v = Num(*lo_v),
        hi_v = Num(*hi_v),
        current_lo_a = Num(*current_lo_a),
        current_hi_a = Num(*current_hi_a)
    )]
    NoSignChange {
        /// Lower end of the bracket, V.
        lo_v: f64,
        /// Upper end, V.
        hi_v: f64,
        /// Total current at `lo_v`, A.
        current_lo_a: f64,
        /// Total current at `hi_v`, A.
        current_hi_a: f64,
    },
    /// The root finder did not reach the tolerance within its iteration limit.
    #[error(
        "floating potential not converged to {tol_v} V within {max_iterations} iterations \
         in [{lo_v}, {hi_v}] V",
        tol_v = Num(*tol_v), lo_v = Num(*lo_v), hi_v = Num(*hi_v)
    )]
    RootNotConverged {
        /// Lower end of the bracket, V.
        lo_v: f64,
        /// Upper end, V.
        hi_v: f64,
        /// Tolerance asked for, V.
        tol_v: f64,
        /// Iteration limit.
        max_iterations: u32,
    },
    /// A plasma parameter is set while `preset = "none"` (no plasma to override).
    #[error("{key} is set but preset = \"none\" (no plasma): choose a preset to override")]
    OverrideWithoutPreset {
        /// The key set.
        key: &'static str,
    },
    /// `dI/dphi = 0`: the potential does not relax, the time constant is infinite.
    #[error("dI/dphi = 0 A/V: the charging time constant C/|dI/dphi| is infinite")]
    ZeroSlope,
    /// A current of a craft in the plasma is not finite at a potential the run evaluates
    /// it at (a plasma or surface parameter that f64 cannot carry through the OML
    /// formulas: a thermal speed, a random current or their product overflows).
    #[error(
        "the {craft}'s {component} current at {phi_v} V is {} A (total {} \
         A): the plasma's currents must be finite",
        Num(*.value_a),
        Num(*.total_a)
    )]
    NonFiniteCurrent {
        /// Which craft.
        craft: Craft,
        /// Which current.
        component: Component,
        /// The potential, V.
        phi_v: f64,
        /// The component's value, A.
        value_a: f64,
        /// The total current there, A.
        total_a: f64,
    },
    /// Whatever the run commands, a craft has no floating potential in the bracket
    /// ([`PlasmaPair::preflight`]).
    #[error("{0}")]
    CannotFloat(CannotFloat),
}

crate::check::from_bad_parameter!(ChargingError);

/// One of the two craft of a run in the plasma.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Craft {
    /// The chaser (the allocation's emitters and gun).
    Chaser,
    /// The target (its holding guns, `[target.gun]`).
    Target,
}

impl Craft {
    /// `chaser` or `target`: the craft's table under `[environment.plasma]`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Chaser => "chaser",
            Self::Target => "target",
        }
    }
}

impl core::fmt::Display for Craft {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// A current component of a craft in a Maxwellian plasma ([`Currents`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Component {
    /// Collected plasma electrons ([`Currents::electron_a`]).
    Electron,
    /// Collected plasma ions, thermal or ram ([`Currents::ion_a`]).
    Ion,
    /// Photoelectrons ([`Currents::photoelectron_a`]).
    Photoelectron,
}

impl core::fmt::Display for Component {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Self::Electron => "electron",
            Self::Ion => "ion",
            Self::Photoelectron => "photoelectron",
        })
    }
}

/// Why a craft has no floating potential in the bracket for any command the run may give
/// ([`PlasmaPair::preflight`]): the total current at the bracket's ends,
/// `current_lo_a` at `lo_v` and `current_hi_a` at `hi_v` (A), against what the devices
/// drive into it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CannotFloat {
    /// Which craft.
    pub craft: Craft,
    /// Lower end of the bracket, V.
    pub lo_v: f64,
    /// Upper end of the bracket, V.
    pub hi_v: f64,
    /// The plasma's current on the craft at `lo_v`, A.
    pub current_lo_a: f64,
    /// The plasma's current on the craft at `hi_v`, A.
    pub current_hi_a: f64,
    /// What the devices would have to balance.
    pub case: Unbalanced,
}

/// What a craft's devices drive against the plasma in [`CannotFloat`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Unbalanced {
    /// The chaser with the constant plan: its emitters and gun drive out the constant
    /// `environment_current_a` (A), to the charge balance's rounding `tolerance_a` (A).
    Constant {
        /// The plan's `I_env`, A.
        environment_current_a: f64,
        /// The rounding of the charge balance, A.
        tolerance_a: f64,
    },
    /// The chaser with the plan that knows the plasma: the devices drive out the plasma's
    /// own current at the planned `V_c` in `[-limit_v, limit_v]`, where it runs from
    /// `current_at_minus_a` to `current_at_plus_a` (A).
    Truth {
        /// The largest `|V_c|` the allocation may command, V.
        limit_v: f64,
        /// The plasma's current at `-limit_v`, A.
        current_at_minus_a: f64,
        /// The plasma's current at `+limit_v`, A.
        current_at_plus_a: f64,
        /// The rounding of the charge balance, A.
        tolerance_a: f64,
    },
    /// The target, whose guns cannot drive the current the plasma needs at any allowed
    /// `V_t` (no gun of that kind), so it floats with no device current.
    Floating,
}

impl core::fmt::Display for CannotFloat {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let Self {
            craft,
            lo_v,
            hi_v,
            current_lo_a,
            current_hi_a,
            case,
        } = *self;
        write!(
            f,
            "the plasma's current on the {craft} is {} A at {lo_v} V and {} A at {hi_v} V; ",
            Num(current_lo_a),
            Num(current_hi_a)
        )?;
        match case {
            Unbalanced::Constant {
                environment_current_a,
                tolerance_a,
            } => write!(
                f,
                "it must cross the plan's constant environment current I_env = \
                 {} A by more than the charge balance's rounding {} A (above it at {lo_v} \
                 V, below it at {hi_v} V)",
                Num(environment_current_a),
                Num(tolerance_a)
            )?,
            Unbalanced::Truth {
                limit_v,
                current_at_minus_a,
                current_at_plus_a,
                tolerance_a,
            } => write!(
                f,
                "at the allowed chaser potentials [-{limit_v}, {limit_v}] V it runs from \
                 {} A to {} A, and no potential there \
                 has a current both below the one at {lo_v} V and above the one at {hi_v} V by \
                 more than the charge balance's rounding {} A",
                Num(current_at_minus_a),
                Num(current_at_plus_a),
                Num(tolerance_a)
            )?,
            Unbalanced::Floating => f.write_str(
                "its guns cannot drive the current it needs at any allowed V_t, so it floats, \
                 and the current must then change sign between the two ends",
            )?,
        }
        write!(
            f,
            ": the {craft} has no floating potential in the bracket whatever the run commands"
        )
    }
}

/// The current components of one craft at one potential, A (positive: raises the
/// potential). Components a model does not have are zero. Also used for their
/// derivatives with respect to the craft's own potential, A/V.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Currents {
    /// Collected plasma electrons (<= 0), A.
    pub electron_a: f64,
    /// Collected plasma ions, thermal or ram (>= 0), A.
    pub ion_a: f64,
    /// Secondary electrons emitted under electron impact (>= 0), A.
    pub see_electron_a: f64,
    /// Secondary electrons emitted under ion impact (>= 0), A.
    pub see_ion_a: f64,
    /// Backscattered electrons (>= 0), A.
    pub backscatter_a: f64,
    /// Photoelectrons (>= 0), A.
    pub photoelectron_a: f64,
}

impl Currents {
    /// Sum of the components, A (or A/V for slopes).
    #[must_use]
    pub fn total_a(&self) -> f64 {
        self.electron_a
            + self.ion_a
            + self.see_electron_a
            + self.see_ion_a
            + self.backscatter_a
            + self.photoelectron_a
    }
}

/// Currents and their derivatives at one potential.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Evaluation {
    /// The current components, A.
    pub currents: Currents,
    /// Their derivatives with respect to the craft's potential, A/V (in the fields named
    /// `*_a`).
    pub slopes: Currents,
}

/// Secondary-electron and backscatter yields of a surface for an electron landing with a
/// given energy (used for the beam electrons arriving on the collector), dimensionless,
/// with their derivatives per eV.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BeamYields {
    /// Secondary electrons per incident electron.
    pub see: f64,
    /// Backscattered electrons per incident electron.
    pub backscatter: f64,
    /// `d see / dE`, 1/eV.
    pub d_see_per_ev: f64,
    /// `d backscatter / dE`, 1/eV.
    pub d_backscatter_per_ev: f64,
}

/// A charging model of one craft in its environment: the environmental (non-beam)
/// currents as functions of the craft's potential.
pub trait CraftCurrents {
    /// Current components and their derivatives at the potential `phi_v` (V).
    ///
    /// # Errors
    /// [`ChargingError::BadParameter`] when `phi_v` is not finite.
    fn evaluate(&self, phi_v: f64) -> Result<Evaluation, ChargingError>;

    /// Yields for electrons landing with `energy_ev` (eV); zero for a model without yield
    /// tables.
    ///
    /// # Errors
    /// [`ChargingError::BadParameter`] when `energy_ev` is not finite.
    fn beam_yields(&self, energy_ev: f64) -> Result<BeamYields, ChargingError> {
        check_param("landing energy", energy_ev, "eV", "finite", |_| true)?;
        Ok(BeamYields::default())
    }

    /// The current components at `phi_v` (V), A.
    ///
    /// # Errors
    /// As [`CraftCurrents::evaluate`].
    fn currents(&self, phi_v: f64) -> Result<Currents, ChargingError> {
        Ok(self.evaluate(phi_v)?.currents)
    }

    /// Total current at `phi_v` (V), A.
    ///
    /// # Errors
    /// As [`CraftCurrents::evaluate`].
    fn total_current_a(&self, phi_v: f64) -> Result<f64, ChargingError> {
        Ok(self.evaluate(phi_v)?.currents.total_a())
    }

    /// `dI/dphi` of the total current at `phi_v` (V), A/V.
    ///
    /// # Errors
    /// As [`CraftCurrents::evaluate`].
    fn total_slope_a_per_v(&self, phi_v: f64) -> Result<f64, ChargingError> {
        Ok(self.evaluate(phi_v)?.slopes.total_a())
    }
}

/// Photoelectron emission of the sunlit surface: `I_ph = j_ph A_sun` for `phi <= 0`
/// (every photoelectron escapes), `j_ph A_sun exp(-phi / T_ph)` for `phi > 0` (only those
/// above the barrier escape).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Photoemission {
    current_density_a_m2: f64,
    temperature_ev: f64,
}

impl Photoemission {
    /// Saturated photoelectron current density `j_ph` (A/m^2 of sunlit area, >= 0; about
    /// 1e-5 to 4e-5 at 1 AU) and the photoelectron temperature `T_ph` (eV, > 0; about 2).
    ///
    /// # Errors
    /// [`ChargingError::BadParameter`] naming the parameter.
    pub fn try_new(current_density_a_m2: f64, temperature_ev: f64) -> Result<Self, ChargingError> {
        Ok(Self {
            current_density_a_m2: check_param(
                "photoelectron current density j_ph",
                current_density_a_m2,
                "A/m^2",
                ">= 0",
                |x| x >= 0.0,
            )?,
            temperature_ev: check_param(
                "photoelectron temperature T_ph",
                temperature_ev,
                "eV",
                "> 0",
                |x| x > 0.0,
            )?,
        })
    }

    /// `j_ph`, A/m^2.
    #[must_use]
    pub fn current_density_a_m2(&self) -> f64 {
        self.current_density_a_m2
    }

    /// `T_ph`, eV.
    #[must_use]
    pub fn temperature_ev(&self) -> f64 {
        self.temperature_ev
    }

    /// Photoelectron current (A) from the sunlit area `sunlit_area_m2` (m^2) at `phi_v`
    /// (V), and its derivative (A/V).
    #[must_use]
    pub fn current_and_slope(&self, sunlit_area_m2: f64, phi_v: f64) -> (f64, f64) {
        let saturated = self.current_density_a_m2 * sunlit_area_m2;
        if phi_v > 0.0 {
            let i = saturated * crate::math::exp(-phi_v / self.temperature_ev);
            (i, -i / self.temperature_ev)
        } else {
            (saturated, 0.0)
        }
    }
}

/// The surface of one craft as the charging models see it (a conducting body at one
/// potential).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Surface {
    area_m2: f64,
    sunlit_area_m2: f64,
    ram_area_m2: f64,
}

impl Surface {
    /// Total surface area `A` exposed to the plasma (m^2, > 0), sunlit area `A_sun` (m^2,
    /// in `[0, A]`: the area photoemission comes from, 0 in eclipse) and the ram area
    /// `A_ram` (m^2, in `[0, A]`: the cross-section facing the ion flow, for the ram ion
    /// current). A sphere of radius `R`: `A = 4 pi R^2`, `A_sun = A_ram = pi R^2`.
    ///
    /// # Errors
    /// [`ChargingError::BadParameter`] naming the area.
    pub fn try_new(
        area_m2: f64,
        sunlit_area_m2: f64,
        ram_area_m2: f64,
    ) -> Result<Self, ChargingError> {
        let area_m2 = check_param("surface area A", area_m2, "m^2", "> 0", |x| x > 0.0)?;
        Ok(Self {
            area_m2,
            sunlit_area_m2: check_param(
                "sunlit area A_sun",
                sunlit_area_m2,
                "m^2",
                "in [0, A] (the total surface area)",
                |x| (0.0..=area_m2).contains(&x),
            )?,
            ram_area_m2: check_param(
                "ram area A_ram",
                ram_area_m2,
                "m^2",
                "in [0, A] (the total surface area)",
                |x| (0.0..=area_m2).contains(&x),
            )?,
        })
    }

    /// A sphere of radius `radius_m` (m, > 0): `A = 4 pi R^2`, `A_sun = A_ram = pi R^2`.
    ///
    /// # Errors
    /// [`ChargingError::BadParameter`] for a bad radius.
    pub fn sphere(radius_m: f64) -> Result<Self, ChargingError> {
        let r = check_param("sphere radius R", radius_m, "m", "> 0", |x| x > 0.0)?;
        let disc = core::f64::consts::PI * r * r;
        Self::try_new(4.0 * disc, disc, disc)
    }

    /// The same surface lit by the fraction `sunlit_fraction` (in `[0, 1]`, e.g. from
    /// [`sunlit_fraction`]) of full sunlight: the sunlit area scaled by it.
    ///
    /// # Errors
    /// [`ChargingError::BadParameter`] for a fraction outside `[0, 1]`.
    pub fn lit(self, sunlit_fraction: f64) -> Result<Self, ChargingError> {
        let f = check_param("sunlit fraction", sunlit_fraction, "-", "in [0, 1]", |x| {
            (0.0..=1.0).contains(&x)
        })?;
        Ok(Self {
            sunlit_area_m2: self.sunlit_area_m2 * f,
            ..self
        })
    }

    /// Total area `A`, m^2.
    #[must_use]
    pub fn area_m2(&self) -> f64 {
        self.area_m2
    }

    /// Sunlit area `A_sun`, m^2.
    #[must_use]
    pub fn sunlit_area_m2(&self) -> f64 {
        self.sunlit_area_m2
    }

    /// Ram area `A_ram`, m^2.
    #[must_use]
    pub fn ram_area_m2(&self) -> f64 {
        self.ram_area_m2
    }
}

/// Fraction of full sunlight on a craft at ECI position `r_eci_m` (m), from the
/// cylindrical Earth shadow of [`SolarRadiationPressure::in_shadow`]: 0 inside the
/// cylinder of radius `R_E` behind the Earth, 1 outside. `sun_direction_eci` is the unit
/// vector toward the Sun (ECI, Sun infinitely far). Multiply the sunlit area with it
/// ([`Surface::lit`]) so that photoemission switches off in eclipse.
///
/// # Errors
/// [`ChargingError::BadParameter`] for a non-finite position or a Sun direction whose norm
/// is not 1 (within 1e-9).
pub fn sunlit_fraction(
    r_eci_m: &Vector3<f64>,
    sun_direction_eci: &Vector3<f64>,
) -> Result<f64, ChargingError> {
    for x in r_eci_m.iter() {
        check_param("position component (ECI)", *x, "m", "finite", |_| true)?;
    }
    let sun = crate::math::unit_direction(sun_direction_eci).map_err(|norm| {
        ChargingError::BadParameter {
            name: "norm of the Sun direction (ECI)",
            value: norm,
            unit: "-",
            range: "1 (a unit vector, within 1e-9)",
        }
    })?;
    let shadow = SolarRadiationPressure {
        sun_direction_eci: sun.into_inner(),
        cylindrical_shadow: true,
        ..SolarRadiationPressure::default()
    };
    Ok(if shadow.in_shadow(r_eci_m) { 0.0 } else { 1.0 })
}
