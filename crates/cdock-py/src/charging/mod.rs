//! Spacecraft charging (`cdock_core::charging`): plasma currents and floating potentials,
//! vectorised over rows.

use cdock_core::charging::{
    CraftCurrents, Currents, MaxwellianCraft, MaxwellianPlasma, Photoemission, RamArea,
    RootSettings, Spectrum, SpectrumCraft, SpectrumSettings, Surface, Yields, floating_potential_v,
    time_constant_s,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{
    Batch, common_rows, map_broadcast_cancellable, rows_interruptibly, scalars, scalars_to_numpy,
};
use crate::errors::{BindError, BindResult};

/// A Maxwellian environment and craft surface (one row).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaxwellianRow {
    /// Electron density, m^-3.
    pub n_e: f64,
    /// Electron temperature, eV.
    pub t_e: f64,
    /// Ion density, m^-3.
    pub n_i: f64,
    /// Ion temperature, eV.
    pub t_i: f64,
    /// Total surface area, m^2.
    pub area_m2: f64,
    /// Sunlit area, m^2.
    pub sunlit_area_m2: f64,
    /// Ram area, m^2 (`None`: a quarter of the total area, a sphere's cross-section).
    pub ram_area_m2: Option<f64>,
    /// Ion flow speed relative to the craft, m/s.
    pub ion_flow_speed_m_s: f64,
    /// Photoelectron current density, A/m^2.
    pub j_ph: f64,
}

/// Settings shared by all rows of a Maxwellian call.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaxwellianOptions {
    /// Photoelectron temperature, eV.
    pub t_ph: f64,
    /// Ion mass, kg.
    pub ion_mass_kg: f64,
    /// Which area collects the ram current.
    pub ram_area: RamArea,
}

/// The ram-area option from its name (`"projected"`, `"sunlit"`).
///
/// # Errors
/// [`BindError::Model`] for another name.
pub fn ram_area(name: &str) -> BindResult<RamArea> {
    match name {
        "projected" => Ok(RamArea::Projected),
        "sunlit" => Ok(RamArea::Sunlit),
        _ => Err(BindError::Model(format!(
            "unknown ram_area '{name}': expected 'projected' (the physics) or 'sunlit' \
             (Basilisk compatibility)"
        ))),
    }
}

/// The core craft of one row.
///
/// # Errors
/// The core's errors for bad parameters (`ModelError`).
pub fn maxwellian_craft(
    row: &MaxwellianRow,
    opts: &MaxwellianOptions,
) -> BindResult<MaxwellianCraft> {
    let plasma = MaxwellianPlasma::try_new(row.n_e, row.t_e, row.n_i, row.t_i)?
        .with_ion_mass(opts.ion_mass_kg)?;
    let ram = row.ram_area_m2.unwrap_or(0.25 * row.area_m2);
    let surface = Surface::try_new(row.area_m2, row.sunlit_area_m2, ram)?;
    Ok(MaxwellianCraft::try_new(
        plasma,
        Photoemission::try_new(row.j_ph, opts.t_ph)?,
        surface,
        row.ion_flow_speed_m_s,
    )?
    .with_ram_area(opts.ram_area))
}

/// Currents of one craft at one potential and the slope of their total.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurrentsRow {
    /// The components, A.
    pub currents: Currents,
    /// `dI/dphi` of the total, A/V.
    pub slope_a_per_v: f64,
}

/// Currents of `craft` at `phi_v` (V).
///
/// # Errors
/// A non-finite potential (`ModelError`).
pub fn currents_row<C: CraftCurrents + ?Sized>(craft: &C, phi_v: f64) -> BindResult<CurrentsRow> {
    let e = craft.evaluate(phi_v)?;
    Ok(CurrentsRow {
        currents: e.currents,
        slope_a_per_v: e.slopes.total_a(),
    })
}

/// A floating potential with the slope there and the time constant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloatingRow {
    /// Floating potential, V.
    pub phi_v: f64,
    /// `dI/dphi` there, A/V.
    pub slope_a_per_v: f64,
    /// `C / |dI/dphi|`, s, when a capacitance was given.
    pub tau_s: Option<f64>,
}

/// Floating potential of `craft`, with the time constant for `capacitance_f` (F).
///
/// # Errors
/// No root in the bracket or bad settings (`ModelError`), no convergence (`CdockError`).
pub fn floating_row<C: CraftCurrents + ?Sized>(
    craft: &C,
    settings: &RootSettings,
    capacitance_f: Option<f64>,
) -> BindResult<FloatingRow> {
    let phi_v = floating_potential_v(craft, settings)?;
    let slope_a_per_v = craft.total_slope_a_per_v(phi_v)?;
    let tau_s = match capacitance_f {
        Some(c) => Some(time_constant_s(c, slope_a_per_v)?),
        None => None,
    };
    Ok(FloatingRow {
        phi_v,
        slope_a_per_v,
        tau_s,
    })
}

/// Tabulated spectra, yields and the per-call settings of a spectrum craft.
#[derive(Debug, Clone, PartialEq)]
pub struct SpectrumTables {
    /// Energy grid, eV.
    pub energies_ev: Vec<f64>,
    /// Electron differential flux, m^-2 s^-1 eV^-1.
    pub electron_flux: Vec<f64>,
    /// Ion differential flux, m^-2 s^-1 eV^-1.
    pub ion_flux: Vec<f64>,
    /// Yields `Y_e`, `Y_i`, `Y_BS` (all or none).
    pub yields: Option<[Vec<f64>; 3]>,
    /// Total area, m^2.
    pub area_m2: f64,
    /// Photoelectron current density, A/m^2.
    pub j_ph: f64,
    /// Photoelectron temperature, eV.
    pub t_ph: f64,
    /// Integration settings and emission temperatures.
    pub settings: SpectrumSettings,
}

/// Applies `f` to the spectrum craft of `tables` with the sunlit area `sunlit_area_m2`.
///
/// # Errors
/// The core's errors for bad tables or parameters (`ModelError`), or `f`'s.
pub fn with_spectrum_craft<O>(
    tables: &SpectrumTables,
    sunlit_area_m2: f64,
    f: impl FnOnce(&SpectrumCraft<'_>) -> BindResult<O>,
) -> BindResult<O> {
    let spectrum = Spectrum::try_new(&tables.energies_ev, &tables.electron_flux, &tables.ion_flux)?;
    let yields = match &tables.yields {
        Some([e, i, b]) => Some(Yields::try_new(&spectrum, e, i, b)?),
        None => None,
    };
    let craft = SpectrumCraft::try_new(
        spectrum,
        yields,
        Photoemission::try_new(tables.j_ph, tables.t_ph)?,
        Surface::try_new(tables.area_m2, sunlit_area_m2, 0.0)?,
        tables.settings,
    )?;
    f(&craft)
}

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
#[pyclass(frozen, module = "cdock._cdock", name = "ChargingCurrents")]
pub struct PyChargingCurrents {
    /// Collected plasma electrons, A.
    #[pyo3(get)]
    electron_a: Py<PyAny>,
    /// Collected plasma ions, A.
    #[pyo3(get)]
    ion_a: Py<PyAny>,
    /// Secondary electrons under electron impact, A.
    #[pyo3(get)]
    see_electron_a: Py<PyAny>,
    /// Secondary electrons under ion impact, A.
    #[pyo3(get)]
    see_ion_a: Py<PyAny>,
    /// Backscattered electrons, A.
    #[pyo3(get)]
    backscatter_a: Py<PyAny>,
    /// Photoelectrons, A.
    #[pyo3(get)]
    photoelectron_a: Py<PyAny>,
    /// Total current, A.
    #[pyo3(get)]
    total_a: Py<PyAny>,
    /// `dI/dphi` of the total, A/V.
    #[pyo3(get)]
    slope_a_per_v: Py<PyAny>,
}

const CURRENT_FIELDS: [&str; 8] = [
    "electron_a",
    "ion_a",
    "see_electron_a",
    "see_ion_a",
    "backscatter_a",
    "photoelectron_a",
    "total_a",
    "slope_a_per_v",
];

impl PyChargingCurrents {
    fn fields(&self) -> [&Py<PyAny>; 8] {
        [
            &self.electron_a,
            &self.ion_a,
            &self.see_electron_a,
            &self.see_ion_a,
            &self.backscatter_a,
            &self.photoelectron_a,
            &self.total_a,
            &self.slope_a_per_v,
        ]
    }

    fn from_rows(py: Python<'_>, out: &Batch<CurrentsRow>) -> BindResult<Self> {
        let pick = |f: fn(&CurrentsRow) -> f64| -> BindResult<Py<PyAny>> {
            let b = Batch {
                items: out.items.iter().map(f).collect(),
                batched: out.batched,
            };
            Ok(scalars_to_numpy(py, &b)?.unbind())
        };
        Ok(Self {
            electron_a: pick(|r| r.currents.electron_a)?,
            ion_a: pick(|r| r.currents.ion_a)?,
            see_electron_a: pick(|r| r.currents.see_electron_a)?,
            see_ion_a: pick(|r| r.currents.see_ion_a)?,
            backscatter_a: pick(|r| r.currents.backscatter_a)?,
            photoelectron_a: pick(|r| r.currents.photoelectron_a)?,
            total_a: pick(|r| r.currents.total_a())?,
            slope_a_per_v: pick(|r| r.slope_a_per_v)?,
        })
    }
}

#[pymethods]
impl PyChargingCurrents {
    /// The fields as a dict of arrays.
    fn as_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, value) in CURRENT_FIELDS.iter().zip(self.fields()) {
            d.set_item(name, value)?;
        }
        Ok(d)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let mut parts = Vec::new();
        for (name, value) in CURRENT_FIELDS.iter().zip(self.fields()) {
            parts.push(format!("{name}={}", value.bind(py).repr()?));
        }
        Ok(format!("ChargingCurrents({})", parts.join(", ")))
    }
}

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
#[pyclass(frozen, module = "cdock._cdock", name = "FloatingPotential")]
pub struct PyFloatingPotential {
    /// Floating potential, V.
    #[pyo3(get)]
    phi_v: Py<PyAny>,
    /// `dI/dphi` there, A/V.
    #[pyo3(get)]
    slope_a_per_v: Py<PyAny>,
    /// `C / |dI/dphi|`, s, or `None`.
    #[pyo3(get)]
    tau_s: Option<Py<PyAny>>,
}

impl PyFloatingPotential {
    fn from_rows(py: Python<'_>, out: &Batch<FloatingRow>, with_tau: bool) -> BindResult<Self> {
        let pick = |f: fn(&FloatingRow) -> f64| -> BindResult<Py<PyAny>> {
            let b = Batch {
                items: out.items.iter().map(f).collect(),
                batched: out.batched,
            };
            Ok(scalars_to_numpy(py, &b)?.unbind())
        };
        Ok(Self {
            phi_v: pick(|r| r.phi_v)?,
            slope_a_per_v: pick(|r| r.slope_a_per_v)?,
            tau_s: if with_tau {
                Some(pick(|r| r.tau_s.unwrap_or(f64::NAN))?)
            } else {
                None
            },
        })
    }
}

#[pymethods]
impl PyFloatingPotential {
    /// The fields as a dict (``tau_s`` may be ``None``).
    fn as_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("phi_v", &self.phi_v)?;
        d.set_item("slope_a_per_v", &self.slope_a_per_v)?;
        d.set_item("tau_s", &self.tau_s)?;
        Ok(d)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let tau = match &self.tau_s {
            Some(t) => t.bind(py).repr()?.to_string(),
            None => "None".to_owned(),
        };
        Ok(format!(
            "FloatingPotential(phi_v={}, slope_a_per_v={}, tau_s={tau})",
            self.phi_v.bind(py).repr()?,
            self.slope_a_per_v.bind(py).repr()?,
        ))
    }
}

/// A 1-D table argument.
fn table(name: &str, obj: &Bound<'_, PyAny>) -> BindResult<Vec<f64>> {
    let b = scalars(name, obj)?;
    if b.batched {
        Ok(b.items)
    } else {
        Err(BindError::Shape(format!(
            "{name} must be a table of shape (K,), got a single number"
        )))
    }
}

fn optional(name: &str, obj: Option<&Bound<'_, PyAny>>) -> BindResult<Option<Batch<f64>>> {
    obj.map(|o| scalars(name, o)).transpose()
}

/// Python wrappers (registered by `lib.rs`).
pub mod py;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ram_area_names() {
        assert_eq!(ram_area("projected").ok(), Some(RamArea::Projected));
        assert_eq!(ram_area("sunlit").ok(), Some(RamArea::Sunlit));
        assert!(ram_area("ram").is_err_and(|e| e.to_string().contains("'ram'")));
    }

    #[test]
    fn floating_row_without_capacitance_has_no_tau() {
        let row = MaxwellianRow {
            n_e: 1e6,
            t_e: 2000.0,
            n_i: 1e6,
            t_i: 2000.0,
            area_m2: 50.0,
            sunlit_area_m2: 0.0,
            ram_area_m2: None,
            ion_flow_speed_m_s: 0.0,
            j_ph: 2e-5,
        };
        let opts = MaxwellianOptions {
            t_ph: 2.0,
            ion_mass_kg: cdock_core::constants::PROTON_MASS_KG,
            ram_area: RamArea::Projected,
        };
        let craft = maxwellian_craft(&row, &opts).ok();
        let f = craft.and_then(|c| floating_row(&c, &RootSettings::default(), None).ok());
        assert!(f.is_some_and(|f| f.tau_s.is_none() && f.phi_v < 0.0));
    }
}
