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
    class PyChargingCurrents = "ChargingCurrents", rows of Evaluation {
        electron_a: "_F64" = |e| e.currents.electron_a,
        ion_a: "_F64" = |e| e.currents.ion_a,
        see_electron_a: "_F64" = |e| e.currents.see_electron_a,
        see_ion_a: "_F64" = |e| e.currents.see_ion_a,
        backscatter_a: "_F64" = |e| e.currents.backscatter_a,
        photoelectron_a: "_F64" = |e| e.currents.photoelectron_a,
        total_a: "_F64" = |e| e.currents.total_a(),
        slope_a_per_v: "_F64" = |e| e.slopes.total_a(),
    }
    as_dict -> "dict[str, _F64]";
}

/// A floating potential (V), the slope of the total current there (A/V) and the time
/// constant (s) when a capacitance was given.
pub struct FloatingRow(f64, f64, Option<f64>);

result_class! {
    class PyFloatingPotential = "FloatingPotential", rows of FloatingRow {
        phi_v: "_F64" = |r| r.0,
        slope_a_per_v: "_F64" = |r| r.1,
        tau_s: "_F64 | None" = |r| r.2,
    }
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
    fn read(
        a: &mut Args,
        [n_e, t_e, n_i, t_i, area_m2]: [&Bound<'_, PyAny>; 5],
        [sunlit, ram, flow, j_ph]: [Option<&Bound<'_, PyAny>>; 4],
        (t_ph, ion_mass_kg, ram_area): (f64, f64, &str),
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
    /// The tables, `[area, j_ph, t_ph]` and the settings: `[t_see, t_bs, min_energy_ev,
    /// elementary_charge_c]` and `trapezoids`.
    fn read(
        [energies, electron, ion]: [&Bound<'_, PyAny>; 3],
        yields: [Option<&Bound<'_, PyAny>>; 3],
        area_j_t: [f64; 3],
        ([t_see, t_bs, min_energy_ev, elementary_charge_c], trapezoids): ([f64; 4], u32),
    ) -> BindResult<Self> {
        let settings = SpectrumSettings {
            see_temperature_ev: t_see,
            backscatter_temperature_ev: t_bs,
            min_energy_ev,
            trapezoids,
            elementary_charge_c,
        };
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

#[doc = py_doc!("maxwellian_currents")]
#[pyfunction]
#[pyo3(signature = (
    phi, *, n_e, t_e, n_i, t_i, area_m2, sunlit_area_m2 = None, ram_area_m2 = None,
    ion_flow_speed = None, j_ph = None, t_ph = 2.0, ion_mass_kg = 1.67262192369e-27,
    ram_area = "projected"
))]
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
    let options = (t_ph, ion_mass_kg, ram_area);
    let m = Maxwellian::read(&mut a, [n_e, t_e, n_i, t_i, area_m2], optional, options)?;
    let phis = a.scalars("phi", phi)?;
    let out = rows_interruptibly(py, a.rows_count()?, |i| {
        Ok(m.craft(i)?.evaluate(phis.get(i)?)?)
    })?;
    Ok(PyChargingCurrents::from_batch(py, &out)?)
}

#[doc = py_doc!("maxwellian_floating_potential")]
#[pyfunction]
#[pyo3(signature = (
    *, n_e, t_e, n_i, t_i, area_m2, sunlit_area_m2 = None, ram_area_m2 = None,
    ion_flow_speed = None, j_ph = None, t_ph = 2.0, ion_mass_kg = 1.67262192369e-27,
    ram_area = "projected", capacitance_f = None, lo_v = -4e5, hi_v = 4e5, tol_v = 1e-9
))]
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
    let options = (t_ph, ion_mass_kg, ram_area);
    let m = Maxwellian::read(&mut a, [n_e, t_e, n_i, t_i, area_m2], optional, options)?;
    let cap = a.opt_scalars("capacitance_f", capacitance_f)?;
    let settings = root_settings(lo_v, hi_v, tol_v);
    let out = rows_interruptibly(py, a.rows_count()?, |i| {
        floating_row(&m.craft(i)?, &settings, row_of(cap.as_ref(), i)?)
    })?;
    Ok(PyFloatingPotential::from_batch(py, &out)?)
}

#[doc = py_doc!("spectrum_currents")]
#[pyfunction]
#[pyo3(signature = (
    phi, energies_ev, electron_flux, ion_flux, *, area_m2, sunlit_area_m2 = None,
    yield_see_electron = None, yield_see_ion = None, yield_backscatter = None,
    j_ph = 4e-5, t_ph = 2.0, t_see = 5.0, t_bs = 5.0, min_energy_ev = 0.1,
    trapezoids = 1000, elementary_charge_c = 1.602176634e-19
))]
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
    let tables = [energies_ev, electron_flux, ion_flux];
    let yields = [yield_see_electron, yield_see_ion, yield_backscatter];
    let settings = (
        [t_see, t_bs, min_energy_ev, elementary_charge_c],
        trapezoids,
    );
    let tables = Tables::read(tables, yields, [area_m2, j_ph, t_ph], settings)?;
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

#[doc = py_doc!("spectrum_floating_potential")]
#[pyfunction]
#[pyo3(signature = (
    energies_ev, electron_flux, ion_flux, *, area_m2, sunlit_area_m2 = None,
    yield_see_electron = None, yield_see_ion = None, yield_backscatter = None,
    j_ph = 4e-5, t_ph = 2.0, t_see = 5.0, t_bs = 5.0, min_energy_ev = 0.1,
    trapezoids = 1000, elementary_charge_c = 1.602176634e-19, capacitance_f = None,
    lo_v = -4e5, hi_v = 4e5, tol_v = 1e-9
))]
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
    let tables = [energies_ev, electron_flux, ion_flux];
    let yields = [yield_see_electron, yield_see_ion, yield_backscatter];
    let settings = (
        [t_see, t_bs, min_energy_ev, elementary_charge_c],
        trapezoids,
    );
    let tables = Tables::read(tables, yields, [area_m2, j_ph, t_ph], settings)?;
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
