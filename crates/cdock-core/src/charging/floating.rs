//! Floating potentials (zero total current) and the charging time constant.
//!
//! A craft of capacitance `C` charges as `C dphi/dt = I(phi)`; it floats at the root
//! `I(phi) = 0`, found by Brent's method (the crate's [`crate::integrate`] root finder)
//! inside a bracket with a sign change, and relaxes to it with the time constant
//! `tau = C / |dI/dphi|`. With an electron beam between two craft the currents couple
//! the two potentials: [`pair_floating_potentials`] solves the pair.

use super::{ChargingError, CraftCurrents, ElectronBeam};

use crate::check::check_param;
use crate::integrate::{EventSettings, IntegrateError, brent};

/// Bracket and tolerance of the floating-potential root. Default: Basilisk's bracket
/// `[-4e5, 4e5]` V, tolerance 1e-9 V, 200 iterations.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RootSettings {
    /// Lower end of the bracket, V, finite, below `hi_v`.
    pub lo_v: f64,
    /// Upper end of the bracket, V, finite.
    pub hi_v: f64,
    /// Tolerance on the potential, V, > 0: the root lies within it of the result.
    pub tol_v: f64,
    /// Iteration limit of Brent's method, >= 1.
    pub max_iterations: u32,
}

impl Default for RootSettings {
    fn default() -> Self {
        Self {
            lo_v: -4e5,
            hi_v: 4e5,
            tol_v: 1e-9,
            max_iterations: 200,
        }
    }
}

impl RootSettings {
    /// Checks every field.
    ///
    /// # Errors
    /// [`ChargingError::BadParameter`] naming the field.
    pub fn validate(&self) -> Result<(), ChargingError> {
        check_param("bracket lower end lo_v", self.lo_v, "V", "finite", |_| true)?;
        let lo = self.lo_v;
        check_param(
            "bracket upper end hi_v",
            self.hi_v,
            "V",
            "finite and > lo_v",
            |x| x > lo,
        )?;
        check_param("root tolerance tol_v", self.tol_v, "V", "> 0", |x| x > 0.0)?;
        check_param(
            "root iteration limit",
            f64::from(self.max_iterations),
            "-",
            ">= 1",
            |x| x >= 1.0,
        )?;
        Ok(())
    }
}

/// The error of the root finder's function: the current's own error, or Brent's (whose
/// only error on a valid bracket is [`IntegrateError::EventNotConverged`]).
enum RootError {
    Charging(ChargingError),
    Brent,
}

impl From<IntegrateError> for RootError {
    fn from(_: IntegrateError) -> Self {
        Self::Brent
    }
}

fn current_at<F>(f: &mut F, phi_v: f64) -> Result<f64, ChargingError>
where
    F: FnMut(f64) -> Result<f64, ChargingError>,
{
    Ok(check_param(
        "total current",
        f(phi_v)?,
        "A",
        "finite",
        |_| true,
    )?)
}

/// The root of `current(phi)` (A, a function of the potential in V) inside
/// `settings`' bracket.
///
/// # Errors
/// [`ChargingError::NoSignChange`] when the current has the same sign at both ends, or is
/// exactly zero at one of them,
/// [`ChargingError::RootNotConverged`], [`ChargingError::BadParameter`] for bad settings
/// or a non-finite current, or `current`'s own error.
pub fn root_v<F>(mut current: F, settings: &RootSettings) -> Result<f64, ChargingError>
where
    F: FnMut(f64) -> Result<f64, ChargingError>,
{
    settings.validate()?;
    let (lo, hi) = (settings.lo_v, settings.hi_v);
    let f_lo = current_at(&mut current, lo)?;
    let f_hi = current_at(&mut current, hi)?;
    // An exactly zero current at an end is an underflowed plateau (e.g. repelled
    // electrons as the only current), not a floating potential: it counts as no change.
    if f_lo == 0.0 || f_hi == 0.0 || (f_lo > 0.0) == (f_hi > 0.0) {
        return Err(ChargingError::NoSignChange {
            lo_v: lo,
            hi_v: hi,
            current_lo_a: f_lo,
            current_hi_a: f_hi,
        });
    }
    let brent_settings = EventSettings {
        time_tol_s: settings.tol_v,
        max_iterations: settings.max_iterations,
        ..EventSettings::default()
    };
    let mut g = |phi_v: f64| current_at(&mut current, phi_v).map_err(RootError::Charging);
    match brent(&mut g, lo, f_lo, hi, f_hi, &brent_settings) {
        Ok((phi_v, _)) => Ok(phi_v),
        // The current's own error, passed through.
        Err(RootError::Charging(e)) => Err(e),
        // Brent's only other error: IntegrateError::EventNotConverged.
        Err(RootError::Brent) => Err(ChargingError::RootNotConverged {
            lo_v: lo,
            hi_v: hi,
            tol_v: settings.tol_v,
            max_iterations: settings.max_iterations,
        }),
    }
}

/// The floating potential of a single craft (no beam), V: the root of its total current.
///
/// # Errors
/// As [`root_v`].
pub fn floating_potential_v<C: CraftCurrents + ?Sized>(
    craft: &C,
    settings: &RootSettings,
) -> Result<f64, ChargingError> {
    root_v(|phi_v| craft.total_current_a(phi_v), settings)
}

/// Charging time constant `tau = C / |dI/dphi|`, s, from the capacitance
/// `capacitance_f` (F, > 0; an isolated sphere of radius `R` has `C = R / k_c`) and the
/// slope of the total current `slope_a_per_v` (A/V), e.g.
/// [`CraftCurrents::total_slope_a_per_v`] at the floating potential.
///
/// # Errors
/// [`ChargingError::BadParameter`] for a bad capacitance or a non-finite slope,
/// [`ChargingError::ZeroSlope`] when the slope is zero.
pub fn time_constant_s(capacitance_f: f64, slope_a_per_v: f64) -> Result<f64, ChargingError> {
    let c = check_param("capacitance C", capacitance_f, "F", "> 0", |x| x > 0.0)?;
    let s = check_param(
        "current slope dI/dphi",
        slope_a_per_v,
        "A/V",
        "finite",
        |_| true,
    )?;
    if s == 0.0 {
        return Err(ChargingError::ZeroSlope);
    }
    Ok(c / s.abs())
}

/// How the servicer's beam current sees the target's potential in
/// [`pair_floating_potentials`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum BeamCoupling {
    /// Both currents with both actual potentials: the servicer's potential is the root of
    /// `I_S(phi_S, phi_T*(phi_S))` with `phi_T*(phi_S)` the target's root at that
    /// `phi_S` (the physics).
    #[default]
    Coupled,
    /// Basilisk 2.12.1 compatibility: the servicer solved with the target at 0 V, then the
    /// target with that servicer potential.
    BasiliskSequential,
}

/// Total current on the servicer (environment plus beam emission) and its derivative
/// with respect to `phi_servicer_v`, `(A, A/V)`, at the potentials `phi_servicer_v`,
/// `phi_target_v` (V).
///
/// # Errors
/// [`ChargingError::BadParameter`] for a non-finite potential.
pub fn servicer_current<S, T>(
    servicer: &S,
    target: &T,
    beam: Option<&ElectronBeam>,
    phi_servicer_v: f64,
    phi_target_v: f64,
) -> Result<(f64, f64), ChargingError>
where
    S: CraftCurrents + ?Sized,
    T: CraftCurrents + ?Sized,
{
    let own = servicer.evaluate(phi_servicer_v)?;
    let (mut total, mut slope) = (own.currents.total_a(), own.slopes.total_a());
    check_param(
        "target potential phi_T",
        phi_target_v,
        "V",
        "finite",
        |_| true,
    )?;
    if let Some(b) = beam {
        let c = b.currents(target, phi_servicer_v, phi_target_v)?;
        total += c.servicer_a;
        slope += c.servicer_slope_a_per_v;
    }
    Ok((total, slope))
}

/// Total current on the target (environment plus the landing beam with its secondaries
/// and backscatter) and its derivative with respect to `phi_target_v`, `(A, A/V)`.
///
/// # Errors
/// [`ChargingError::BadParameter`] for a non-finite potential.
pub fn target_current<T: CraftCurrents + ?Sized>(
    target: &T,
    beam: Option<&ElectronBeam>,
    phi_servicer_v: f64,
    phi_target_v: f64,
) -> Result<(f64, f64), ChargingError> {
    let own = target.evaluate(phi_target_v)?;
    let (mut total, mut slope) = (own.currents.total_a(), own.slopes.total_a());
    check_param(
        "servicer potential phi_S",
        phi_servicer_v,
        "V",
        "finite",
        |_| true,
    )?;
    if let Some(b) = beam {
        let c = b.currents(target, phi_servicer_v, phi_target_v)?;
        total += c.target_total_a();
        slope += c.target_slope_a_per_v;
    }
    Ok((total, slope))
}

/// Floating potentials of a servicer and a target, V.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PairPotentials {
    /// Servicer (beam emitter) potential `phi_S`, V.
    pub servicer_v: f64,
    /// Target (beam collector) potential `phi_T`, V.
    pub target_v: f64,
}

/// Floating potentials of the servicer and the target with an optional beam from the
/// servicer to the target, both in `settings`' bracket. Without a beam the two are
/// independent and both couplings agree.
///
/// # Errors
/// As [`root_v`], for either craft (for [`BeamCoupling::Coupled`], also at any trial
/// servicer potential).
pub fn pair_floating_potentials<S, T>(
    servicer: &S,
    target: &T,
    beam: Option<&ElectronBeam>,
    settings: &RootSettings,
    coupling: BeamCoupling,
) -> Result<PairPotentials, ChargingError>
where
    S: CraftCurrents + ?Sized,
    T: CraftCurrents + ?Sized,
{
    let target_root = |phi_s: f64| {
        root_v(
            |phi_t| Ok(target_current(target, beam, phi_s, phi_t)?.0),
            settings,
        )
    };
    let servicer_v = match (beam, coupling) {
        (None, _) | (Some(_), BeamCoupling::BasiliskSequential) => root_v(
            |phi_s| Ok(servicer_current(servicer, target, beam, phi_s, 0.0)?.0),
            settings,
        )?,
        (Some(_), BeamCoupling::Coupled) => root_v(
            |phi_s| {
                let phi_t = target_root(phi_s)?;
                Ok(servicer_current(servicer, target, beam, phi_s, phi_t)?.0)
            },
            settings,
        )?,
    };
    Ok(PairPotentials {
        servicer_v,
        target_v: target_root(servicer_v)?,
    })
}
