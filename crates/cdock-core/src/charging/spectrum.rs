//! Currents from tabulated differential flux spectra, with secondary-electron and
//! backscatter yields, as Basilisk's `spacecraftChargingEquilibrium` computes them.
//!
//! `F(E)` is the one-sided differential number flux onto the surface far from the craft,
//! m^-2 s^-1 eV^-1 (for an isotropic intensity `j` per steradian, `F = pi j`), tabulated
//! on an energy grid and linearly interpolated (the end segments extrapolated, negative
//! values set to 0). A particle that lands with energy `E` had `E -+ phi` far away; the
//! flux is carried over with the Jacobian `E / (E -+ phi)` (electrons: `-`, ions: `+`):
//!
//! ```text
//! I_e     = -q A INT         E/(E-phi) F_e(E-phi) dE
//! I_i     = +q A INT         E/(E+phi) F_i(E+phi) dE
//! I_SEE,e = +q A INT Y_e(E)  E/(E-phi) F_e(E-phi) dE  [* exp(-phi/T_SEE) for phi > 0]
//! I_SEE,i = +q A INT Y_i(E)  E/(E+phi) F_i(E+phi) dE  [* exp(-phi/T_SEE) for phi > 0]
//! I_BS    = +q A INT Y_BS(E) E/(E-phi) F_e(E-phi) dE  [* exp(-phi/T_BS)  for phi > 0]
//! ```
//!
//! over landing energies `[E_min, E_max]` for repelled species and
//! `[E_min + |phi|, E_max + |phi|]` for attracted ones (`E_max` the top of the grid,
//! `E_min` 0.1 eV), by the trapezoid rule with a fixed number of trapezoids. The
//! derivatives `dI/dphi` are those of the same trapezoid sums, exactly.

use super::{
    BeamYields, ChargingError, CraftCurrents, Currents, Evaluation, Photoemission, Surface,
};
use crate::check::check_param;
use crate::constants::ELEMENTARY_CHARGE_C;
use crate::math;

/// Linear interpolation of `y(x)` on the grid `x` (strictly increasing, >= 2 points, as
/// long as `y`) with the end segments extrapolated; negative values are 0. Returns the
/// value and its slope `dy/dx` (0 where clamped).
fn interp(x: &[f64], y: &[f64], at: f64) -> (f64, f64) {
    let n = x.len().min(y.len());
    let i1 = x
        .partition_point(|&xc| xc <= at)
        .clamp(1, n.saturating_sub(1).max(1));
    match (x.get(i1 - 1), x.get(i1), y.get(i1 - 1), y.get(i1)) {
        (Some(&x0), Some(&x1), Some(&y0), Some(&y1)) => {
            let slope = (y1 - y0) / (x1 - x0);
            let value = y0 + slope * (at - x0);
            if value < 0.0 {
                (0.0, 0.0)
            } else {
                (value, slope)
            }
        }
        _ => (0.0, 0.0),
    }
}

fn check_table(
    name: &'static str,
    table: &[f64],
    expected: usize,
    unit: &'static str,
) -> Result<(), ChargingError> {
    if table.len() != expected {
        return Err(ChargingError::TableLength {
            name,
            len: table.len(),
            expected,
        });
    }
    for (index, &value) in table.iter().enumerate() {
        if !(value.is_finite() && value >= 0.0) {
            return Err(ChargingError::BadTableEntry {
                name,
                index,
                value,
                unit,
                range: ">= 0",
            });
        }
    }
    Ok(())
}

/// Electron and ion differential flux spectra on one energy grid (borrowed tables).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spectrum<'a> {
    energies_ev: &'a [f64],
    electron_flux: &'a [f64],
    ion_flux: &'a [f64],
}

impl<'a> Spectrum<'a> {
    /// The grid `energies_ev` (eV, > 0, strictly increasing, at least 2 points) and the
    /// one-sided differential number fluxes of electrons and ions on it
    /// (m^-2 s^-1 eV^-1, finite, >= 0, one per grid energy).
    ///
    /// # Errors
    /// [`ChargingError::TooFewEnergies`], [`ChargingError::EnergiesNotIncreasing`],
    /// [`ChargingError::BadTableEntry`], [`ChargingError::TableLength`].
    pub fn try_new(
        energies_ev: &'a [f64],
        electron_flux: &'a [f64],
        ion_flux: &'a [f64],
    ) -> Result<Self, ChargingError> {
        if energies_ev.len() < 2 {
            return Err(ChargingError::TooFewEnergies {
                len: energies_ev.len(),
            });
        }
        let mut previous = 0.0;
        for (index, &value) in energies_ev.iter().enumerate() {
            if !(value.is_finite() && value > 0.0) {
                return Err(ChargingError::BadTableEntry {
                    name: "energies_ev",
                    index,
                    value,
                    unit: "eV",
                    range: "> 0",
                });
            }
            if index > 0 && value <= previous {
                return Err(ChargingError::EnergiesNotIncreasing {
                    index,
                    value,
                    previous,
                });
            }
            previous = value;
        }
        let n = energies_ev.len();
        check_table("electron_flux", electron_flux, n, "m^-2 s^-1 eV^-1")?;
        check_table("ion_flux", ion_flux, n, "m^-2 s^-1 eV^-1")?;
        Ok(Self {
            energies_ev,
            electron_flux,
            ion_flux,
        })
    }

    /// The energy grid, eV.
    #[must_use]
    pub fn energies_ev(&self) -> &'a [f64] {
        self.energies_ev
    }

    /// Highest grid energy, eV.
    #[must_use]
    pub fn max_energy_ev(&self) -> f64 {
        self.energies_ev.last().copied().unwrap_or(0.0)
    }

    /// Electron flux and its slope at `energy_ev` (interpolated, clamped at 0).
    #[must_use]
    pub fn electron_flux(&self, energy_ev: f64) -> (f64, f64) {
        interp(self.energies_ev, self.electron_flux, energy_ev)
    }

    /// Ion flux and its slope at `energy_ev` (interpolated, clamped at 0).
    #[must_use]
    pub fn ion_flux(&self, energy_ev: f64) -> (f64, f64) {
        interp(self.energies_ev, self.ion_flux, energy_ev)
    }
}

/// Yield tables on the grid of a [`Spectrum`] (dimensionless, emitted electrons per
/// incident particle, as functions of the landing energy).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Yields<'a> {
    energies_ev: &'a [f64],
    see_electron: &'a [f64],
    see_ion: &'a [f64],
    backscatter: &'a [f64],
}

impl<'a> Yields<'a> {
    /// Secondary-electron yield under electron impact `Y_e`, under ion impact `Y_i`, and
    /// the electron backscatter yield `Y_BS`, one per energy of `spectrum`'s grid (finite,
    /// >= 0).
    ///
    /// # Errors
    /// [`ChargingError::TableLength`], [`ChargingError::BadTableEntry`].
    pub fn try_new(
        spectrum: &Spectrum<'a>,
        see_electron: &'a [f64],
        see_ion: &'a [f64],
        backscatter: &'a [f64],
    ) -> Result<Self, ChargingError> {
        let n = spectrum.energies_ev.len();
        check_table("yield_see_electron", see_electron, n, "-")?;
        check_table("yield_see_ion", see_ion, n, "-")?;
        check_table("yield_backscatter", backscatter, n, "-")?;
        Ok(Self {
            energies_ev: spectrum.energies_ev,
            see_electron,
            see_ion,
            backscatter,
        })
    }

    /// `(Y_e, dY_e/dE)` at the landing energy `energy_ev` (eV).
    #[must_use]
    pub fn see_electron(&self, energy_ev: f64) -> (f64, f64) {
        interp(self.energies_ev, self.see_electron, energy_ev)
    }

    /// `(Y_i, dY_i/dE)` at `energy_ev` (eV).
    #[must_use]
    pub fn see_ion(&self, energy_ev: f64) -> (f64, f64) {
        interp(self.energies_ev, self.see_ion, energy_ev)
    }

    /// `(Y_BS, dY_BS/dE)` at `energy_ev` (eV).
    #[must_use]
    pub fn backscatter(&self, energy_ev: f64) -> (f64, f64) {
        interp(self.energies_ev, self.backscatter, energy_ev)
    }
}

/// The elementary charge Basilisk 2.12.1's `spacecraftChargingEquilibrium` uses, C (a
/// rounding of [`ELEMENTARY_CHARGE_C`], 2.5e-9 relative below it). The plasma currents
/// scale with it, the beam and photoelectron currents do not, so it moves a floating
/// potential balanced by a beam by up to 1e-5 V: set
/// [`SpectrumSettings::elementary_charge_c`] to it to reproduce Basilisk's numbers.
pub const BASILISK_EQUILIBRIUM_ELEMENTARY_CHARGE_C: f64 = 1.602_176_63e-19;

/// The most trapezoids per integral: 100 times the default, and few enough that one
/// current evaluation takes milliseconds (so a floating-potential search stays well
/// under a second, and a vectorised call answers Ctrl-C between rows).
pub const MAX_TRAPEZOIDS: u32 = 100_000;

/// Numerical settings and emission temperatures of [`SpectrumCraft`]. Default: Basilisk's
/// (`T_SEE = T_BS = 5 eV`, `E_min = 0.1 eV`, 1000 trapezoids) with the exact elementary
/// charge.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SpectrumSettings {
    /// Temperature of the secondary electrons `T_SEE`, eV, > 0: for `phi > 0` only the
    /// fraction `exp(-phi/T_SEE)` escapes.
    pub see_temperature_ev: f64,
    /// Temperature of the backscattered electrons `T_BS`, eV, > 0.
    pub backscatter_temperature_ev: f64,
    /// Lowest landing energy integrated, eV, in `(0, top of the grid)`.
    pub min_energy_ev: f64,
    /// Number of trapezoids of each integral, 1 to [`MAX_TRAPEZOIDS`].
    pub trapezoids: u32,
    /// Charge per particle of the plasma currents `q`, C: [`ELEMENTARY_CHARGE_C`] (the
    /// default), or [`BASILISK_EQUILIBRIUM_ELEMENTARY_CHARGE_C`] for Basilisk
    /// compatibility; within 1e-6 relative of the exact value.
    pub elementary_charge_c: f64,
}

impl SpectrumSettings {
    /// Checks every field against its documented range (the upper bound of
    /// `min_energy_ev`, the top of the grid, is checked by [`SpectrumCraft::try_new`]).
    ///
    /// # Errors
    /// [`ChargingError::BadParameter`] naming the field.
    pub fn validate(&self) -> Result<(), ChargingError> {
        let settings = self;
        check_param(
            "secondary electron temperature T_SEE",
            settings.see_temperature_ev,
            "eV",
            "> 0",
            |x| x > 0.0,
        )?;
        check_param(
            "backscatter electron temperature T_BS",
            settings.backscatter_temperature_ev,
            "eV",
            "> 0",
            |x| x > 0.0,
        )?;
        check_param(
            "elementary charge q",
            settings.elementary_charge_c,
            "C",
            "within 1e-6 relative of 1.602176634e-19 (a rounding of e)",
            |x| ((x - ELEMENTARY_CHARGE_C) / ELEMENTARY_CHARGE_C).abs() <= 1e-6,
        )?;
        check_param(
            "minimum integration energy E_min",
            settings.min_energy_ev,
            "eV",
            "> 0",
            |x| x > 0.0,
        )?;
        check_param(
            "number of trapezoids",
            f64::from(settings.trapezoids),
            "-",
            "1 to 100000",
            |x| (1.0..=f64::from(MAX_TRAPEZOIDS)).contains(&x),
        )?;
        Ok(())
    }
}

impl Default for SpectrumSettings {
    fn default() -> Self {
        Self {
            see_temperature_ev: 5.0,
            backscatter_temperature_ev: 5.0,
            min_energy_ev: 0.1,
            trapezoids: 1000,
            elementary_charge_c: ELEMENTARY_CHARGE_C,
        }
    }
}

/// One craft in a plasma given by tabulated spectra: electron and ion collection,
/// secondary electrons (electron- and ion-induced) and backscatter when yields are given,
/// and photoemission.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpectrumCraft<'a> {
    spectrum: Spectrum<'a>,
    yields: Option<Yields<'a>>,
    photoemission: Photoemission,
    surface: Surface,
    settings: SpectrumSettings,
}

/// Trapezoid sums of one species: plain flux and the two yield-weighted ones, with their
/// derivatives.
#[derive(Default)]
struct Sums {
    flux: f64,
    first: f64,
    second: f64,
    d_flux: f64,
    d_first: f64,
    d_second: f64,
}

impl<'a> SpectrumCraft<'a> {
    /// The craft's `surface` (total area for the plasma currents, sunlit area for
    /// photoemission; the ram area is not used) in `spectrum`, with optional `yields`.
    ///
    /// # Errors
    /// [`ChargingError::BadParameter`] for bad `settings`; [`ChargingError::TableLength`]
    /// when the yields are on another grid.
    pub fn try_new(
        spectrum: Spectrum<'a>,
        yields: Option<Yields<'a>>,
        photoemission: Photoemission,
        surface: Surface,
        settings: SpectrumSettings,
    ) -> Result<Self, ChargingError> {
        settings.validate()?;
        let top = spectrum.max_energy_ev();
        check_param(
            "minimum integration energy E_min",
            settings.min_energy_ev,
            "eV",
            "in (0, top of the energy grid)",
            |x| x > 0.0 && x < top,
        )?;
        if let Some(y) = &yields {
            if y.energies_ev != spectrum.energies_ev {
                return Err(ChargingError::TableLength {
                    name: "yields (grid differs from the spectrum's)",
                    len: y.energies_ev.len(),
                    expected: spectrum.energies_ev.len(),
                });
            }
        }
        Ok(Self {
            spectrum,
            yields,
            photoemission,
            surface,
            settings,
        })
    }

    /// The trapezoid sums of the electron-like (`sign = -1`, yields `Y_e`, `Y_BS`) or
    /// ion-like (`sign = +1`, yield `Y_i`) integrals at `phi_v`.
    fn sums(&self, phi_v: f64, sign: f64) -> Sums {
        let e_min = self.settings.min_energy_ev;
        let e_max = self.spectrum.max_energy_ev();
        // Attracted when sign * phi < 0: the landing energies shift up by |phi|. The ion
        // branch includes phi = 0 in the shifted one, the electron branch in the fixed
        // one (both coincide there).
        let attracted = if sign < 0.0 {
            phi_v >= 0.0
        } else {
            phi_v <= 0.0
        };
        let (a, b) = if attracted {
            (e_min + phi_v.abs(), e_max + phi_v.abs())
        } else {
            (e_min, e_max)
        };
        // dE/dphi of a node, and du/dphi of the far-away energy u = E + sign phi.
        let de = if attracted { -sign } else { 0.0 };
        let du = de + sign;
        let n = self.settings.trapezoids;
        let h = (b - a) / f64::from(n);
        let node = |energy: f64| -> [f64; 6] {
            let u = energy + sign * phi_v;
            let (f, df) = if sign < 0.0 {
                self.spectrum.electron_flux(u)
            } else {
                self.spectrum.ion_flux(u)
            };
            let jac = energy / u;
            let base = jac * f;
            let d_base = (de / u - energy * du / (u * u)) * f + jac * df * du;
            let ((y1, dy1), (y2, dy2)) = match (&self.yields, sign < 0.0) {
                (Some(y), true) => (y.see_electron(energy), y.backscatter(energy)),
                (Some(y), false) => (y.see_ion(energy), (0.0, 0.0)),
                (None, _) => ((0.0, 0.0), (0.0, 0.0)),
            };
            [
                base,
                y1 * base,
                y2 * base,
                d_base,
                dy1 * de * base + y1 * d_base,
                dy2 * de * base + y2 * d_base,
            ]
        };
        let mut inner = [0.0; 6];
        for i in 1..n {
            let v = node(a + f64::from(i) * h);
            for (s, x) in inner.iter_mut().zip(v) {
                *s += x;
            }
        }
        let (fa, fb) = (node(a), node(b));
        let mut out = [0.0; 6];
        for (((o, s), xa), xb) in out.iter_mut().zip(inner).zip(fa).zip(fb) {
            *o = h * (0.5 * xa + s + 0.5 * xb);
        }
        let [flux, first, second, d_flux, d_first, d_second] = out;
        Sums {
            flux,
            first,
            second,
            d_flux,
            d_first,
            d_second,
        }
    }
}

/// `s * exp(-phi/T)` for `phi > 0`, else `s`, and its derivative given `ds/dphi`.
fn escaping(s: f64, ds: f64, phi_v: f64, t_ev: f64) -> (f64, f64) {
    if phi_v > 0.0 {
        let k = math::exp(-phi_v / t_ev);
        (s * k, (ds - s / t_ev) * k)
    } else {
        (s, ds)
    }
}

impl CraftCurrents for SpectrumCraft<'_> {
    fn evaluate(&self, phi_v: f64) -> Result<Evaluation, ChargingError> {
        let phi_v = check_param("craft potential phi", phi_v, "V", "finite", |_| true)?;
        let qa = self.settings.elementary_charge_c * self.surface.area_m2();
        let e = self.sums(phi_v, -1.0);
        let i = self.sums(phi_v, 1.0);
        let t_see = self.settings.see_temperature_ev;
        let t_bs = self.settings.backscatter_temperature_ev;
        let (see_e, d_see_e) = escaping(qa * e.first, qa * e.d_first, phi_v, t_see);
        let (bs, d_bs) = escaping(qa * e.second, qa * e.d_second, phi_v, t_bs);
        let (see_i, d_see_i) = escaping(qa * i.first, qa * i.d_first, phi_v, t_see);
        let (ph, d_ph) = self
            .photoemission
            .current_and_slope(self.surface.sunlit_area_m2(), phi_v);
        Ok(Evaluation {
            currents: Currents {
                electron_a: -qa * e.flux,
                ion_a: qa * i.flux,
                see_electron_a: see_e,
                see_ion_a: see_i,
                backscatter_a: bs,
                photoelectron_a: ph,
            },
            slopes: Currents {
                electron_a: -qa * e.d_flux,
                ion_a: qa * i.d_flux,
                see_electron_a: d_see_e,
                see_ion_a: d_see_i,
                backscatter_a: d_bs,
                photoelectron_a: d_ph,
            },
        })
    }

    fn beam_yields(&self, energy_ev: f64) -> Result<BeamYields, ChargingError> {
        let energy_ev = check_param("landing energy", energy_ev, "eV", "finite", |_| true)?;
        Ok(match &self.yields {
            Some(y) => {
                let (see, d_see_per_ev) = y.see_electron(energy_ev);
                let (backscatter, d_backscatter_per_ev) = y.backscatter(energy_ev);
                BeamYields {
                    see,
                    backscatter,
                    d_see_per_ev,
                    d_backscatter_per_ev,
                }
            }
            None => BeamYields::default(),
        })
    }
}
