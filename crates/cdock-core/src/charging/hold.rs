//! A craft holding a commanded potential in the plasma with its charge-control guns.
//!
//! The plasma drives the environment current `I_env(phi)` (A, positive raises the
//! potential) into a craft. To hold the commanded `V` its guns must drive `-I_env(V)` into
//! it: an electron gun (`s_g = -1`) drives `+I_g`, an ion gun (`s_g = +1`) `-I_g`, with
//! `0 <= I_g <= I_g,max` and only while the beam escapes ([`ChargeGun::can_emit`]). A
//! craft may carry either gun or both ([`HoldingGuns`]). When the gun the current needs is
//! missing, at its limit, or its beam is trapped, it runs at what it can and the craft
//! floats at the root of its total current, off the command.

use super::ChargingError;
use crate::check::check_param;
use crate::thruster::{ChargeGun, GunKind};

/// The guns a craft holds its potential with: an electron gun (raises it), an ion gun
/// (lowers it), either, both or none.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HoldingGuns {
    /// The electron gun, if any (its kind must be [`GunKind::Electron`]).
    pub electron: Option<ChargeGun>,
    /// The ion gun, if any (its kind must be [`GunKind::Ion`]).
    pub ion: Option<ChargeGun>,
}

impl HoldingGuns {
    /// The guns of kind `kinds`, each of beam energy `E_g` (eV) and maximum current
    /// `I_g,max` (A).
    ///
    /// # Errors
    /// As [`ChargeGun::try_new`].
    pub fn try_new(
        kinds: &[GunKind],
        beam_energy_ev: f64,
        current_max_a: f64,
    ) -> Result<Self, crate::thruster::ThrusterError> {
        let mut guns = Self::default();
        for &kind in kinds {
            let gun = Some(ChargeGun::try_new(kind, beam_energy_ev, current_max_a)?);
            match kind {
                GunKind::Electron => guns.electron = gun,
                GunKind::Ion => guns.ion = gun,
            }
        }
        Ok(guns)
    }
}

/// What a craft's guns do to hold a commanded potential in the plasma.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct GunHold {
    /// Current into the craft that holds the commanded potential, A: `-I_env(V)`
    /// (positive: electrons must leave, as an electron gun's; negative: ions must).
    pub required_a: f64,
    /// Current the gun in use emits, A (`0 <= I_g <= I_g,max`).
    pub emitted_a: f64,
    /// What the emission drives into the craft, A: `-s_g I_g` (positive raises it).
    pub into_craft_a: f64,
    /// Beam power of the emission, `I_g E_g`, W.
    pub power_w: f64,
    /// Whether the guns fall short of `required_a` (no gun of the needed kind, its limit,
    /// or a beam that cannot escape at `V`): the craft then floats off the command.
    pub short: bool,
}

/// The guns' answer to holding the commanded potential `commanded_v` (V) against the
/// environment current `environment_a` (A, positive raises the potential) there: the gun
/// of the kind that cancels it (electron when it must rise, ion when it must fall) runs at
/// that current, limited to `[0, I_g,max]` and to where its beam escapes.
///
/// # Errors
/// [`ChargingError::BadParameter`] for a non-finite potential or current.
pub fn hold(
    guns: &HoldingGuns,
    commanded_v: f64,
    environment_a: f64,
) -> Result<GunHold, ChargingError> {
    let v = check_param("commanded potential", commanded_v, "V", "finite", |_| true)?;
    let required_a = -check_param("environment current", environment_a, "A", "finite", |_| {
        true
    })?;
    let gun = if required_a > 0.0 {
        guns.electron
    } else if required_a < 0.0 {
        guns.ion
    } else {
        None
    };
    let (emitted_a, into_craft_a, power_w) = match gun {
        Some(g) if g.can_emit(v) => {
            // The emission of this kind that drives `required_a` in: I_g = -required / s_g.
            let s_g = g.kind().sign();
            let i_g = (-required_a / s_g).clamp(0.0, g.current_max_a());
            (i_g, -s_g * i_g, i_g * g.beam_energy_ev())
        }
        _ => (0.0, 0.0, 0.0),
    };
    Ok(GunHold {
        required_a,
        emitted_a,
        into_craft_a,
        power_w,
        short: into_craft_a != required_a,
    })
}

/// Which guns a craft holds its potential with (`[target.gun] kind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum HoldingGunChoice {
    /// An electron gun and an ion gun: it can raise and lower its potential.
    #[default]
    Bipolar,
    /// An electron gun only: it can only raise its potential.
    Electron,
    /// An ion gun only: it can only lower it.
    Ion,
    /// No gun: it floats.
    None,
}

crate::param::choice!(HoldingGunChoice);

crate::param::settings! {
    /// A craft's guns holding its commanded potential in a plasma (`[target.gun]`).
    #[derive(Copy)]
    pub struct HoldingGunSettings {
        /// The guns: `bipolar` (an electron gun to raise the potential and an ion gun to lower it), `electron`, `ion` or `none` (the craft floats).
        kind: HoldingGunChoice = HoldingGunChoice::Bipolar; "-", crate::param::Range::choice("\"bipolar\", \"electron\", \"ion\" or \"none\""), crate::param::DefaultKind::Value,
        /// Beam energy `E_g` of each gun: a beam cannot leave against a potential beyond it.
        beam_energy_ev: f64 = crate::thruster::DEFAULT_GUN_BEAM_ENERGY_EV; "eV", crate::param::Range::POSITIVE, crate::param::DefaultKind::Value,
        /// Maximum current `I_g,max` of each gun.
        current_max_a: f64 = crate::thruster::DEFAULT_GUN_CURRENT_MAX_A; "A", crate::param::Range::POSITIVE, crate::param::DefaultKind::Value,
    }
}

impl HoldingGunSettings {
    /// The guns these settings describe.
    ///
    /// # Errors
    /// As [`ChargeGun::try_new`] (a beam energy or maximum current out of range).
    pub fn guns(&self) -> Result<HoldingGuns, crate::thruster::ThrusterError> {
        let kinds: &[GunKind] = match self.kind {
            HoldingGunChoice::Bipolar => &[GunKind::Electron, GunKind::Ion],
            HoldingGunChoice::Electron => &[GunKind::Electron],
            HoldingGunChoice::Ion => &[GunKind::Ion],
            HoldingGunChoice::None => &[],
        };
        HoldingGuns::try_new(kinds, self.beam_energy_ev, self.current_max_a)
    }
}
