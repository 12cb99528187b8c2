//! Spacecraft charging (`cdock_core::charging`): plasma currents and floating potentials,
//! vectorised over rows (the Python functions and their result classes).
//!
//! Defaults are literals so that Python's signatures show them; tests/python check them
//! against the constants.

use cdock_core::charging::{
    CraftCurrents, Evaluation, MaxwellianCraft, MaxwellianPlasma, Photoemission, RamArea,
    RootSettings, Spectrum, SpectrumCraft, SpectrumSettings, Surface, Yields, floating_potential_v,
    time_constant_s,
};
use pyo3::prelude::*;

use crate::args::{Args, number, row_of};
use crate::convert::{Batch, common_rows, map_rows, rows_interruptibly, scalars};
use crate::errors::{BindError, BindResult};
use crate::interrupt::interruptible;
use crate::results::result_class;

result_class! {
/// Currents of one craft at one potential, per component (read-only); every field has the
/// broadcast shape of the inputs, () or (N,).
///
/// Attributes
/// ----------
/// electron_a, ion_a : numpy.ndarray
///     Collected plasma electrons (<= 0) and ions (>= 0), A.
/// see_electron_a, see_ion_a, backscatter_a : numpy.ndarray
///     Secondary electrons under electron and ion impact, backscattered electrons
///     (>= 0, A; zero for a Maxwellian plasma).
/// photoelectron_a : numpy.ndarray
///     Photoelectrons leaving the sunlit area (>= 0), A.
/// total_a : numpy.ndarray
///     Sum of the components, A (positive raises the potential).
/// slope_a_per_v : numpy.ndarray
///     ``dI/dphi`` of the total, A/V.
    class PyChargingCurrents = "ChargingCurrents", rows of Evaluation {
        /// Collected plasma electrons, A.
        electron_a: "_F64" = |e| e.currents.electron_a,
        /// Collected plasma ions, A.
        ion_a: "_F64" = |e| e.currents.ion_a,
        /// Secondary electrons under electron impact, A.
        see_electron_a: "_F64" = |e| e.currents.see_electron_a,
        /// Secondary electrons under ion impact, A.
        see_ion_a: "_F64" = |e| e.currents.see_ion_a,
        /// Backscattered electrons, A.
        backscatter_a: "_F64" = |e| e.currents.backscatter_a,
        /// Photoelectrons, A.
        photoelectron_a: "_F64" = |e| e.currents.photoelectron_a,
        /// Total current, A.
        total_a: "_F64" = |e| e.currents.total_a(),
        /// `dI/dphi` of the total, A/V.
        slope_a_per_v: "_F64" = |e| e.slopes.total_a(),
    }
    /// The fields as a dict of arrays.
    as_dict -> "dict[str, _F64]";
}

/// A floating potential (V), the slope of the total current there (A/V) and the time
/// constant (s) when a capacitance was given.
pub struct FloatingRow(f64, f64, Option<f64>);

result_class! {
/// A floating potential (read-only); every field has the broadcast shape of the inputs,
/// () or (N,).
///
/// Attributes
/// ----------
/// phi_v : numpy.ndarray
///     Floating potential (zero total current), V, relative to the plasma far away.
/// slope_a_per_v : numpy.ndarray
///     ``dI/dphi`` of the total current there, A/V (negative: the potential is stable).
/// tau_s : numpy.ndarray or None
///     Charging time constant ``C / |dI/dphi|``, s; ``None`` when no capacitance was given.
    class PyFloatingPotential = "FloatingPotential", rows of FloatingRow {
        /// Floating potential, V.
        phi_v: "_F64" = |r| r.0,
        /// `dI/dphi` there, A/V.
        slope_a_per_v: "_F64" = |r| r.1,
        /// `C / |dI/dphi|`, s, or `None`.
        tau_s: "_F64 | None" = |r| r.2,
    }
    /// The fields as a dict (``tau_s`` may be ``None``).
    as_dict -> "dict[str, _F64 | None]";
}

/// Floating potential of `craft`, with the time constant for `capacitance_f` (F).
fn floating_row<C: CraftCurrents + ?Sized>(
    craft: &C,
    settings: &RootSettings,
    capacitance_f: Option<f64>,
) -> BindResult<FloatingRow> {
    let phi_v = floating_potential_v(craft, settings)?;
    let slope_a_per_v = craft.total_slope_a_per_v(phi_v)?;
    let tau_s = capacitance_f
        .map(|c| time_constant_s(c, slope_a_per_v))
        .transpose()?;
    Ok(FloatingRow(phi_v, slope_a_per_v, tau_s))
}

/// The bracket and tolerance of the root search, V.
fn root_settings(lo_v: f64, hi_v: f64, tol_v: f64) -> RootSettings {
    RootSettings {
        lo_v,
        hi_v,
        tol_v,
        ..RootSettings::default()
    }
}

/// The broadcast arguments of the Maxwellian functions, read in the order of their
/// signatures: `n_e, t_e, n_i, t_i` (m^-3, eV), the areas (m^2), the ion flow (m/s) and the
/// photoelectron current density (A/m^2).
struct Maxwellian {
    plasma: [Batch<f64>; 4],
    area: Batch<f64>,
    sunlit: Batch<f64>,
    ram: Option<Batch<f64>>,
    flow: Batch<f64>,
    j_ph: Batch<f64>,
    /// Photoelectron temperature (eV), ion mass (kg), the area of the ram current.
    options: (f64, f64, RamArea),
}

impl Maxwellian {
    #[allow(clippy::too_many_arguments)]
    fn read(
        a: &mut Args,
        [n_e, t_e, n_i, t_i]: [&Bound<'_, PyAny>; 4],
        area_m2: &Bound<'_, PyAny>,
        [sunlit, ram, flow, j_ph]: [Option<&Bound<'_, PyAny>>; 4],
        t_ph: f64,
        ion_mass_kg: f64,
        ram_area: &str,
    ) -> BindResult<Self> {
        let ram_area = match ram_area {
            "projected" => RamArea::Projected,
            "sunlit" => RamArea::Sunlit,
            _ => {
                return Err(BindError::Model(format!(
                    "unknown ram_area '{ram_area}': expected 'projected' (the physics) or \
                     'sunlit' (Basilisk compatibility)"
                )));
            }
        };
        Ok(Self {
            plasma: [
                a.scalars("n_e", n_e)?,
                a.scalars("t_e", t_e)?,
                a.scalars("n_i", n_i)?,
                a.scalars("t_i", t_i)?,
            ],
            area: a.scalars("area_m2", area_m2)?,
            sunlit: a.scalars_or("sunlit_area_m2", sunlit, 0.0)?,
            ram: a.opt_scalars("ram_area_m2", ram)?,
            flow: a.scalars_or("ion_flow_speed", flow, 0.0)?,
            j_ph: a.scalars_or("j_ph", j_ph, 2e-5)?,
            options: (t_ph, ion_mass_kg, ram_area),
        })
    }

    /// The craft of row `i` (the ram area defaults to a quarter of the total, a sphere's).
    fn craft(&self, i: usize) -> BindResult<MaxwellianCraft> {
        let [n_e, t_e, n_i, t_i] = &self.plasma;
        let (t_ph, ion_mass_kg, ram_area) = self.options;
        let plasma = MaxwellianPlasma::try_new(n_e.get(i)?, t_e.get(i)?, n_i.get(i)?, t_i.get(i)?)?
            .with_ion_mass(ion_mass_kg)?;
        let area = self.area.get(i)?;
        let ram = row_of(self.ram.as_ref(), i)?.unwrap_or(0.25 * area);
        let surface = Surface::try_new(area, self.sunlit.get(i)?, ram)?;
        let photo = Photoemission::try_new(self.j_ph.get(i)?, t_ph)?;
        Ok(
            MaxwellianCraft::try_new(plasma, photo, surface, self.flow.get(i)?)?
                .with_ram_area(ram_area),
        )
    }
}

/// The tabulated spectra and yields of the spectrum functions and the per-call settings.
struct Tables {
    /// Energy grid (eV), electron and ion differential fluxes (m^-2 s^-1 eV^-1).
    spectra: [Vec<f64>; 3],
    /// Yields `Y_e`, `Y_i`, `Y_BS` (all or none).
    yields: Option<[Vec<f64>; 3]>,
    /// Total area (m^2), photoelectron current density (A/m^2) and temperature (eV).
    area_j_t: [f64; 3],
    settings: SpectrumSettings,
}

impl Tables {
    fn read(
        [energies, electron, ion]: [&Bound<'_, PyAny>; 3],
        yields: [Option<&Bound<'_, PyAny>>; 3],
        area_j_t: [f64; 3],
        settings: SpectrumSettings,
    ) -> BindResult<Self> {
        // A 1-D table argument.
        let table = |name: &str, obj: &Bound<'_, PyAny>| -> BindResult<Vec<f64>> {
            let b = scalars(name, obj)?;
            if b.batched {
                Ok(b.items)
            } else {
                Err(BindError::Shape(format!(
                    "{name} must be a table of shape (K,), got a single number"
                )))
            }
        };
        let yields = match yields {
            [Some(e), Some(i), Some(b)] => Some([
                table("yield_see_electron", e)?,
                table("yield_see_ion", i)?,
                table("yield_backscatter", b)?,
            ]),
            [None, None, None] => None,
            _ => {
                return Err(BindError::Model(
                    "give all three yield tables (yield_see_electron, yield_see_ion, \
                     yield_backscatter) or none"
                        .to_owned(),
                ));
            }
        };
        Ok(Self {
            spectra: [
                table("energies_ev", energies)?,
                table("electron_flux", electron)?,
                table("ion_flux", ion)?,
            ],
            yields,
            area_j_t,
            settings,
        })
    }

    /// Applies `f` to the craft of these tables with the sunlit area `sunlit_area_m2`.
    fn with_craft<O>(
        &self,
        sunlit_area_m2: f64,
        f: impl FnOnce(&SpectrumCraft<'_>) -> BindResult<O>,
    ) -> BindResult<O> {
        let [energies, electron, ion] = &self.spectra;
        let spectrum = Spectrum::try_new(energies, electron, ion)?;
        let yields = match &self.yields {
            Some([e, i, b]) => Some(Yields::try_new(&spectrum, e, i, b)?),
            None => None,
        };
        let [area, j_ph, t_ph] = self.area_j_t;
        let photo = Photoemission::try_new(j_ph, t_ph)?;
        let surface = Surface::try_new(area, sunlit_area_m2, 0.0)?;
        f(&SpectrumCraft::try_new(
            spectrum,
            yields,
            photo,
            surface,
            self.settings,
        )?)
    }
}

/// The integration settings and emission temperatures of the spectrum functions.
fn spectrum_settings(
    [t_see, t_bs, min_energy_ev]: [f64; 3],
    trapezoids: u32,
    elementary_charge_c: f64,
) -> SpectrumSettings {
    SpectrumSettings {
        see_temperature_ev: t_see,
        backscatter_temperature_ev: t_bs,
        min_energy_ev,
        trapezoids,
        elementary_charge_c,
    }
}

/// Currents of a craft in a Maxwellian plasma, orbit-motion limited (Hammerl &
/// Schaub 2024, as Basilisk's ``spacecraftChargingDynamics``).
///
/// Electrons ``-I_e0 exp(phi/T_e)`` (phi <= 0) or ``-I_e0 (1 + phi/T_e)``; ions
/// ``I_i0 (1 - phi/T_i)`` (phi <= 0) or ``I_i0 exp(-phi/T_i)``, with
/// ``I_0 = A q n v / 4`` and ``v = sqrt(8 q T / (pi m))``; when the ion flow is faster
/// than ``v_i``, the ram current ``q n_i v_rel A_ram`` instead; photoelectrons
/// ``j_ph A_sun`` (phi <= 0) or ``j_ph A_sun exp(-phi/T_ph)``.
///
/// Parameters
/// ----------
/// phi : float or array_like, shape (N,)
///     Craft potential, V, relative to the plasma far away.
/// n_e, n_i : float or array_like, shape (N,)
///     Electron and ion densities, m^-3 (>= 0).
/// t_e, t_i : float or array_like, shape (N,)
///     Electron and ion temperatures, eV (> 0).
/// area_m2 : float or array_like, shape (N,)
///     Total surface area ``A``, m^2 (> 0).
/// sunlit_area_m2 : float or array_like, shape (N,), optional
///     Sunlit area ``A_sun``, m^2, in ``[0, A]`` (default 0: eclipse).
/// ram_area_m2 : float or array_like, shape (N,), optional
///     Cross-section facing the ion flow, m^2, in ``[0, A]`` (default ``A / 4``, a
///     sphere's).
/// ion_flow_speed : float or array_like, shape (N,), optional
///     Speed of the ion flow relative to the craft, m/s (>= 0, default 0).
/// j_ph : float or array_like, shape (N,), optional
///     Photoelectron current density, A/m^2 (>= 0, default 2e-5).
/// t_ph : float, optional
///     Photoelectron temperature, eV (> 0, default 2).
/// ion_mass_kg : float, optional
///     Ion mass, kg (default the CODATA 2018 proton mass; Basilisk uses
///     ``BASILISK_PROTON_MASS_KG``).
/// ram_area : {"projected", "sunlit"}, optional
///     Area of the ram current: ``"projected"`` (default, the physics) or ``"sunlit"``
///     (Basilisk compatibility).
///
/// Returns
/// -------
/// ChargingCurrents
///     Components, total and ``dI/dphi``, each of shape () or (N,).
///
/// Raises
/// ------
/// ModelError
///     A negative density, a non-positive temperature or area, an area out of range,
///     NaN, an unknown ``ram_area``.
/// ShapeError
///     Wrong shapes, or different row counts.
/// KeyboardInterrupt
///     Ctrl-C during a batch of 64 rows or more (it stops before the next row).
#[pyfunction]
#[pyo3(signature = (
    phi, *, n_e, t_e, n_i, t_i, area_m2, sunlit_area_m2 = None, ram_area_m2 = None,
    ion_flow_speed = None, j_ph = None, t_ph = 2.0, ion_mass_kg = 1.67262192369e-27,
    ram_area = "projected"
))]
#[allow(clippy::too_many_arguments)]
pub fn maxwellian_currents<'py>(
    py: Python<'py>,
    phi: &Bound<'py, PyAny>,
    n_e: &Bound<'py, PyAny>,
    t_e: &Bound<'py, PyAny>,
    n_i: &Bound<'py, PyAny>,
    t_i: &Bound<'py, PyAny>,
    area_m2: &Bound<'py, PyAny>,
    sunlit_area_m2: Option<&Bound<'py, PyAny>>,
    ram_area_m2: Option<&Bound<'py, PyAny>>,
    ion_flow_speed: Option<&Bound<'py, PyAny>>,
    j_ph: Option<&Bound<'py, PyAny>>,
    #[pyo3(from_py_with = number)] t_ph: f64,
    #[pyo3(from_py_with = number)] ion_mass_kg: f64,
    ram_area: &str,
) -> PyResult<PyChargingCurrents> {
    let mut a = Args::default();
    let optional = [sunlit_area_m2, ram_area_m2, ion_flow_speed, j_ph];
    let m = Maxwellian::read(
        &mut a,
        [n_e, t_e, n_i, t_i],
        area_m2,
        optional,
        t_ph,
        ion_mass_kg,
        ram_area,
    )?;
    let phis = a.scalars("phi", phi)?;
    let out = rows_interruptibly(py, a.rows_count()?, |i| {
        Ok(m.craft(i)?.evaluate(phis.get(i)?)?)
    })?;
    Ok(PyChargingCurrents::from_batch(py, &out)?)
}

/// Floating potential (zero total current) of a craft in a Maxwellian plasma, and its
/// charging time constant ``C / |dI/dphi|``; the currents as in
/// :func:`maxwellian_currents`, the root by Brent's method in ``[lo_v, hi_v]``.
///
/// Parameters
/// ----------
/// n_e, t_e, n_i, t_i, area_m2, sunlit_area_m2, ram_area_m2, ion_flow_speed, j_ph, t_ph, ion_mass_kg, ram_area
///     As :func:`maxwellian_currents`.
/// capacitance_f : float or array_like, shape (N,), optional
///     Capacitance ``C``, F (> 0; a sphere of radius ``R``: ``R / k_c``). Without it
///     ``tau_s`` is ``None``.
/// lo_v, hi_v : float, optional
///     Bracket of the root, V (default Basilisk's -4e5, 4e5).
/// tol_v : float, optional
///     Tolerance of the root, V (default 1e-9).
///
/// Returns
/// -------
/// FloatingPotential
///     ``phi_v`` (V), ``slope_a_per_v`` (A/V), ``tau_s`` (s, or ``None``), each of
///     shape () or (N,).
///
/// Raises
/// ------
/// ModelError
///     Bad parameters as :func:`maxwellian_currents`, a bad bracket or tolerance, a
///     zero slope, or no sign change of the current in the bracket (no floating
///     potential there).
/// CdockError
///     The root finder did not converge.
/// ShapeError
///     Wrong shapes, or different row counts.
/// KeyboardInterrupt
///     Ctrl-C during a batch of 64 rows or more (it stops before the next row).
#[pyfunction]
#[pyo3(signature = (
    *, n_e, t_e, n_i, t_i, area_m2, sunlit_area_m2 = None, ram_area_m2 = None,
    ion_flow_speed = None, j_ph = None, t_ph = 2.0, ion_mass_kg = 1.67262192369e-27,
    ram_area = "projected", capacitance_f = None, lo_v = -4e5, hi_v = 4e5, tol_v = 1e-9
))]
#[allow(clippy::too_many_arguments)]
pub fn maxwellian_floating_potential<'py>(
    py: Python<'py>,
    n_e: &Bound<'py, PyAny>,
    t_e: &Bound<'py, PyAny>,
    n_i: &Bound<'py, PyAny>,
    t_i: &Bound<'py, PyAny>,
    area_m2: &Bound<'py, PyAny>,
    sunlit_area_m2: Option<&Bound<'py, PyAny>>,
    ram_area_m2: Option<&Bound<'py, PyAny>>,
    ion_flow_speed: Option<&Bound<'py, PyAny>>,
    j_ph: Option<&Bound<'py, PyAny>>,
    #[pyo3(from_py_with = number)] t_ph: f64,
    #[pyo3(from_py_with = number)] ion_mass_kg: f64,
    ram_area: &str,
    capacitance_f: Option<&Bound<'py, PyAny>>,
    #[pyo3(from_py_with = number)] lo_v: f64,
    #[pyo3(from_py_with = number)] hi_v: f64,
    #[pyo3(from_py_with = number)] tol_v: f64,
) -> PyResult<PyFloatingPotential> {
    let mut a = Args::default();
    let optional = [sunlit_area_m2, ram_area_m2, ion_flow_speed, j_ph];
    let m = Maxwellian::read(
        &mut a,
        [n_e, t_e, n_i, t_i],
        area_m2,
        optional,
        t_ph,
        ion_mass_kg,
        ram_area,
    )?;
    let cap = a.opt_scalars("capacitance_f", capacitance_f)?;
    let settings = root_settings(lo_v, hi_v, tol_v);
    let out = rows_interruptibly(py, a.rows_count()?, |i| {
        floating_row(&m.craft(i)?, &settings, row_of(cap.as_ref(), i)?)
    })?;
    Ok(PyFloatingPotential::from_batch(py, &out)?)
}

/// Currents of a craft in a plasma given by tabulated differential flux spectra, with
/// optional secondary-electron (electron- and ion-induced) and backscatter yields, as
/// Basilisk's ``spacecraftChargingEquilibrium`` computes them: ``I = -+ q A INT
/// Y(E) E/(E -+ phi) F(E -+ phi) dE`` by the trapezoid rule, emissions times
/// ``exp(-phi/T)`` for ``phi > 0``, photoelectrons as :func:`maxwellian_currents`.
///
/// Parameters
/// ----------
/// phi : float or array_like, shape (N,)
///     Craft potential, V.
/// energies_ev : array_like, shape (K,)
///     Energy grid, eV (> 0, strictly increasing, K >= 2).
/// electron_flux, ion_flux : array_like, shape (K,)
///     One-sided differential number fluxes far from the craft, m^-2 s^-1 eV^-1
///     (>= 0; ``pi`` times an isotropic intensity per steradian).
/// area_m2 : float
///     Total surface area, m^2 (> 0).
/// sunlit_area_m2 : float or array_like, shape (N,), optional
///     Sunlit area, m^2, in ``[0, A]`` (default 0).
/// yield_see_electron, yield_see_ion, yield_backscatter : array_like, shape (K,), optional
///     Yields on the grid (all three or none; none: no secondaries, no backscatter).
/// j_ph : float, optional
///     Photoelectron current density, A/m^2 (default Basilisk's 4e-5).
/// t_ph, t_see, t_bs : float, optional
///     Photo-, secondary and backscattered electron temperatures, eV (default 2, 5, 5).
/// min_energy_ev : float, optional
///     Lowest landing energy integrated, eV (default 0.1).
/// trapezoids : int, optional
///     Trapezoids per integral, 1 to 100 000 (default 1000).
/// elementary_charge_c : float, optional
///     Charge of the plasma currents, C (default exact;
///     ``BASILISK_EQUILIBRIUM_ELEMENTARY_CHARGE_C`` reproduces Basilisk).
///
/// Returns
/// -------
/// ChargingCurrents
///     Components, total and ``dI/dphi``, each of shape () or (N,).
///
/// Raises
/// ------
/// ModelError
///     Bad tables (lengths, order, negative entries), parameters out of range, NaN.
/// ShapeError
///     Wrong shapes, or different row counts.
/// KeyboardInterrupt
///     Ctrl-C (it stops before the next row).
#[pyfunction]
#[pyo3(signature = (
    phi, energies_ev, electron_flux, ion_flux, *, area_m2, sunlit_area_m2 = None,
    yield_see_electron = None, yield_see_ion = None, yield_backscatter = None,
    j_ph = 4e-5, t_ph = 2.0, t_see = 5.0, t_bs = 5.0, min_energy_ev = 0.1,
    trapezoids = 1000, elementary_charge_c = 1.602176634e-19
))]
#[allow(clippy::too_many_arguments)]
pub fn spectrum_currents<'py>(
    py: Python<'py>,
    phi: &Bound<'py, PyAny>,
    energies_ev: &Bound<'py, PyAny>,
    electron_flux: &Bound<'py, PyAny>,
    ion_flux: &Bound<'py, PyAny>,
    #[pyo3(from_py_with = number)] area_m2: f64,
    sunlit_area_m2: Option<&Bound<'py, PyAny>>,
    yield_see_electron: Option<&Bound<'py, PyAny>>,
    yield_see_ion: Option<&Bound<'py, PyAny>>,
    yield_backscatter: Option<&Bound<'py, PyAny>>,
    #[pyo3(from_py_with = number)] j_ph: f64,
    #[pyo3(from_py_with = number)] t_ph: f64,
    #[pyo3(from_py_with = number)] t_see: f64,
    #[pyo3(from_py_with = number)] t_bs: f64,
    #[pyo3(from_py_with = number)] min_energy_ev: f64,
    #[pyo3(from_py_with = number)] trapezoids: u32,
    #[pyo3(from_py_with = number)] elementary_charge_c: f64,
) -> PyResult<PyChargingCurrents> {
    let tables = Tables::read(
        [energies_ev, electron_flux, ion_flux],
        [yield_see_electron, yield_see_ion, yield_backscatter],
        [area_m2, j_ph, t_ph],
        spectrum_settings(
            [t_see, t_bs, min_energy_ev],
            trapezoids,
            elementary_charge_c,
        ),
    )?;
    let sunlit = sunlit_area_m2.map_or(Ok(Batch::single(0.0)), |s| scalars("sunlit_area_m2", s))?;
    let phis = scalars("phi", phi)?;
    let n = common_rows(&[("phi", phis.rows()), ("sunlit_area_m2", sunlit.rows())])?;
    // Ctrl-C stops it before the next row (a row is at most 100 000 trapezoids).
    let out = interruptible(py, |c| {
        map_rows(n, Some(c), |i| {
            tables.with_craft(sunlit.get(i)?, |craft| Ok(craft.evaluate(phis.get(i)?)?))
        })
    })??;
    Ok(PyChargingCurrents::from_batch(py, &out)?)
}

/// Floating potential and time constant of a craft in tabulated spectra (the currents
/// of :func:`spectrum_currents`), vectorised over the sunlit area and capacitance.
///
/// Parameters
/// ----------
/// energies_ev, electron_flux, ion_flux, area_m2, sunlit_area_m2, yield_see_electron, yield_see_ion, yield_backscatter, j_ph, t_ph, t_see, t_bs, min_energy_ev, trapezoids, elementary_charge_c
///     As :func:`spectrum_currents`.
/// capacitance_f : float or array_like, shape (N,), optional
///     Capacitance, F (> 0). Without it ``tau_s`` is ``None``.
/// lo_v, hi_v, tol_v : float, optional
///     Bracket and tolerance of the root, V (default -4e5, 4e5, 1e-9).
///
/// Returns
/// -------
/// FloatingPotential
///     ``phi_v`` (V), ``slope_a_per_v`` (A/V), ``tau_s`` (s, or ``None``).
///
/// Raises
/// ------
/// ModelError
///     Bad tables or parameters, or no floating potential in the bracket.
/// CdockError
///     The root finder did not converge.
/// ShapeError
///     Wrong shapes, or different row counts.
/// KeyboardInterrupt
///     Ctrl-C (it stops before the next row).
#[pyfunction]
#[pyo3(signature = (
    energies_ev, electron_flux, ion_flux, *, area_m2, sunlit_area_m2 = None,
    yield_see_electron = None, yield_see_ion = None, yield_backscatter = None,
    j_ph = 4e-5, t_ph = 2.0, t_see = 5.0, t_bs = 5.0, min_energy_ev = 0.1,
    trapezoids = 1000, elementary_charge_c = 1.602176634e-19, capacitance_f = None,
    lo_v = -4e5, hi_v = 4e5, tol_v = 1e-9
))]
#[allow(clippy::too_many_arguments)]
pub fn spectrum_floating_potential<'py>(
    py: Python<'py>,
    energies_ev: &Bound<'py, PyAny>,
    electron_flux: &Bound<'py, PyAny>,
    ion_flux: &Bound<'py, PyAny>,
    #[pyo3(from_py_with = number)] area_m2: f64,
    sunlit_area_m2: Option<&Bound<'py, PyAny>>,
    yield_see_electron: Option<&Bound<'py, PyAny>>,
    yield_see_ion: Option<&Bound<'py, PyAny>>,
    yield_backscatter: Option<&Bound<'py, PyAny>>,
    #[pyo3(from_py_with = number)] j_ph: f64,
    #[pyo3(from_py_with = number)] t_ph: f64,
    #[pyo3(from_py_with = number)] t_see: f64,
    #[pyo3(from_py_with = number)] t_bs: f64,
    #[pyo3(from_py_with = number)] min_energy_ev: f64,
    #[pyo3(from_py_with = number)] trapezoids: u32,
    #[pyo3(from_py_with = number)] elementary_charge_c: f64,
    capacitance_f: Option<&Bound<'py, PyAny>>,
    #[pyo3(from_py_with = number)] lo_v: f64,
    #[pyo3(from_py_with = number)] hi_v: f64,
    #[pyo3(from_py_with = number)] tol_v: f64,
) -> PyResult<PyFloatingPotential> {
    let tables = Tables::read(
        [energies_ev, electron_flux, ion_flux],
        [yield_see_electron, yield_see_ion, yield_backscatter],
        [area_m2, j_ph, t_ph],
        spectrum_settings(
            [t_see, t_bs, min_energy_ev],
            trapezoids,
            elementary_charge_c,
        ),
    )?;
    let mut a = Args::default();
    let sunlit = a.scalars_or("sunlit_area_m2", sunlit_area_m2, 0.0)?;
    let cap = a.opt_scalars("capacitance_f", capacitance_f)?;
    let n = a.rows_count()?;
    let settings = root_settings(lo_v, hi_v, tol_v);
    // Ctrl-C stops it before the next row (a row is one root search).
    let out = interruptible(py, |cancel| {
        map_rows(n, Some(cancel), |i| {
            let c = row_of(cap.as_ref(), i)?;
            tables.with_craft(sunlit.get(i)?, |craft| floating_row(craft, &settings, c))
        })
    })??;
    Ok(PyFloatingPotential::from_batch(py, &out)?)
}
