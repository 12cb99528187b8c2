//! A craft holding a commanded potential in the plasma with its charge-control gun.
//!
//! The plasma drives the environment current `I_env(phi)` (A, positive raises the
//! potential) into a craft. To hold the commanded `V` its gun must drive `-I_env(V)` into
//! it: an electron gun (`s_g = -1`) drives `+I_g`, an ion gun (`s_g = +1`) `-I_g`, with
//! `0 <= I_g <= I_g,max` and only while the beam escapes ([`ChargeGun::can_emit`]). When
//! the gun cannot (the current is beyond its limit, of the other sign, or the beam is
//! trapped) it runs at what it can and the craft floats at the root of its total current,
//! off the command.

use super::ChargingError;
use crate::check::check_param;
use crate::thruster::ChargeGun;

/// What a craft's gun does to hold a commanded potential in the plasma.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct GunHold {
    /// Current into the craft that holds the commanded potential, A: `-I_env(V)`
    /// (positive: electrons must leave, as an electron gun's; negative: ions must).
    pub required_a: f64,
    /// Current the gun emits, A (`0 <= I_g <= I_g,max`).
    pub emitted_a: f64,
    /// What the emission drives into the craft, A: `-s_g I_g` (positive raises it).
    pub into_craft_a: f64,
    /// Whether the gun falls short of `required_a` (its limit, its kind, no gun, or a
    /// beam that cannot escape at `V`): the craft then floats off the command.
    pub short: bool,
}

/// The gun's answer to holding the commanded potential `commanded_v` (V) against the
/// environment current `environment_a` (A, positive raises the potential) there: the
/// current of the gun's kind that cancels it, limited to `[0, I_g,max]` and to where the
/// beam escapes. `gun = None` (no gun) emits nothing.
///
/// # Errors
/// [`ChargingError::BadParameter`] for a non-finite potential or current.
pub fn hold(
    gun: Option<&ChargeGun>,
    commanded_v: f64,
    environment_a: f64,
) -> Result<GunHold, ChargingError> {
    let v = check_param("commanded potential", commanded_v, "V", "finite", |_| true)?;
    let required_a = -check_param("environment current", environment_a, "A", "finite", |_| {
        true
    })?;
    let emitted_a = match gun {
        Some(g) if g.can_emit(v) => {
            // The emission of this kind that drives `required_a` in: I_g = -required / s_g.
            (-required_a / g.kind().sign()).clamp(0.0, g.current_max_a())
        }
        _ => 0.0,
    };
    let into_craft_a = gun.map_or(0.0, |g| -g.kind().sign() * emitted_a);
    Ok(GunHold {
        required_a,
        emitted_a,
        into_craft_a,
        short: into_craft_a != required_a,
    })
}
