//! Spacecraft charging (`cdock_core::charging`): plasma currents and floating potentials,
//! vectorised over rows.

use cdock_core::charging::{
    CraftCurrents, Currents, MaxwellianCraft, MaxwellianPlasma, Photoemission, RamArea,
    RootSettings, Spectrum, SpectrumCraft, SpectrumSettings, Surface, Yields, floating_potential_v,
    time_constant_s,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{Batch, common_rows, map_broadcast, scalars, scalars_to_numpy};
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
pub mod py {
    // Defaults are literals so that Python's signatures show them; tests/python check
    // them against the constants.
    use super::*;

    /// The broadcast Maxwellian arguments.
    struct MaxwellianArgs {
        n_e: Batch<f64>,
        t_e: Batch<f64>,
        n_i: Batch<f64>,
        t_i: Batch<f64>,
        area: Batch<f64>,
        sunlit: Batch<f64>,
        ram: Option<Batch<f64>>,
        flow: Batch<f64>,
        j_ph: Batch<f64>,
    }

    impl MaxwellianArgs {
        fn row_counts(&self) -> Vec<(&'static str, Option<usize>)> {
            vec![
                ("n_e", self.n_e.rows()),
                ("t_e", self.t_e.rows()),
                ("n_i", self.n_i.rows()),
                ("t_i", self.t_i.rows()),
                ("area_m2", self.area.rows()),
                ("sunlit_area_m2", self.sunlit.rows()),
                ("ram_area_m2", self.ram.as_ref().and_then(Batch::rows)),
                ("ion_flow_speed", self.flow.rows()),
                ("j_ph", self.j_ph.rows()),
            ]
        }

        fn row(&self, i: usize) -> BindResult<MaxwellianRow> {
            Ok(MaxwellianRow {
                n_e: self.n_e.get(i)?,
                t_e: self.t_e.get(i)?,
                n_i: self.n_i.get(i)?,
                t_i: self.t_i.get(i)?,
                area_m2: self.area.get(i)?,
                sunlit_area_m2: self.sunlit.get(i)?,
                ram_area_m2: self.ram.as_ref().map(|r| r.get(i)).transpose()?,
                ion_flow_speed_m_s: self.flow.get(i)?,
                j_ph: self.j_ph.get(i)?,
            })
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn maxwellian_args(
        n_e: &Bound<'_, PyAny>,
        t_e: &Bound<'_, PyAny>,
        n_i: &Bound<'_, PyAny>,
        t_i: &Bound<'_, PyAny>,
        area_m2: &Bound<'_, PyAny>,
        sunlit_area_m2: &Bound<'_, PyAny>,
        ram_area_m2: Option<&Bound<'_, PyAny>>,
        ion_flow_speed: &Bound<'_, PyAny>,
        j_ph: &Bound<'_, PyAny>,
    ) -> BindResult<MaxwellianArgs> {
        Ok(MaxwellianArgs {
            n_e: scalars("n_e", n_e)?,
            t_e: scalars("t_e", t_e)?,
            n_i: scalars("n_i", n_i)?,
            t_i: scalars("t_i", t_i)?,
            area: scalars("area_m2", area_m2)?,
            sunlit: scalars("sunlit_area_m2", sunlit_area_m2)?,
            ram: optional("ram_area_m2", ram_area_m2)?,
            flow: scalars("ion_flow_speed", ion_flow_speed)?,
            j_ph: scalars("j_ph", j_ph)?,
        })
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
        t_ph: f64,
        ion_mass_kg: f64,
        ram_area: &str,
    ) -> PyResult<PyChargingCurrents> {
        let opts = MaxwellianOptions {
            t_ph,
            ion_mass_kg,
            ram_area: super::ram_area(ram_area)?,
        };
        let zero = pyo3::types::PyFloat::new(py, 0.0).into_any();
        let j_default = pyo3::types::PyFloat::new(py, 2e-5).into_any();
        let args = maxwellian_args(
            n_e,
            t_e,
            n_i,
            t_i,
            area_m2,
            sunlit_area_m2.unwrap_or(&zero),
            ram_area_m2,
            ion_flow_speed.unwrap_or(&zero),
            j_ph.unwrap_or(&j_default),
        )?;
        let phis = scalars("phi", phi)?;
        let mut counts = args.row_counts();
        counts.push(("phi", phis.rows()));
        let n = common_rows(&counts)?;
        let out = py.detach(|| {
            map_broadcast(n, |i| {
                let craft = maxwellian_craft(&args.row(i)?, &opts)?;
                currents_row(&craft, phis.get(i)?)
            })
        })?;
        Ok(PyChargingCurrents::from_rows(py, &out)?)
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
        t_ph: f64,
        ion_mass_kg: f64,
        ram_area: &str,
        capacitance_f: Option<&Bound<'py, PyAny>>,
        lo_v: f64,
        hi_v: f64,
        tol_v: f64,
    ) -> PyResult<PyFloatingPotential> {
        let opts = MaxwellianOptions {
            t_ph,
            ion_mass_kg,
            ram_area: super::ram_area(ram_area)?,
        };
        let zero = pyo3::types::PyFloat::new(py, 0.0).into_any();
        let j_default = pyo3::types::PyFloat::new(py, 2e-5).into_any();
        let args = maxwellian_args(
            n_e,
            t_e,
            n_i,
            t_i,
            area_m2,
            sunlit_area_m2.unwrap_or(&zero),
            ram_area_m2,
            ion_flow_speed.unwrap_or(&zero),
            j_ph.unwrap_or(&j_default),
        )?;
        let cap = optional("capacitance_f", capacitance_f)?;
        let mut counts = args.row_counts();
        counts.push(("capacitance_f", cap.as_ref().and_then(Batch::rows)));
        let n = common_rows(&counts)?;
        let settings = RootSettings {
            lo_v,
            hi_v,
            tol_v,
            ..RootSettings::default()
        };
        let out = py.detach(|| {
            map_broadcast(n, |i| {
                let craft = maxwellian_craft(&args.row(i)?, &opts)?;
                let c = cap.as_ref().map(|c| c.get(i)).transpose()?;
                floating_row(&craft, &settings, c)
            })
        })?;
        Ok(PyFloatingPotential::from_rows(py, &out, cap.is_some())?)
    }

    #[allow(clippy::too_many_arguments)]
    fn spectrum_tables(
        energies_ev: &Bound<'_, PyAny>,
        electron_flux: &Bound<'_, PyAny>,
        ion_flux: &Bound<'_, PyAny>,
        area_m2: f64,
        yield_see_electron: Option<&Bound<'_, PyAny>>,
        yield_see_ion: Option<&Bound<'_, PyAny>>,
        yield_backscatter: Option<&Bound<'_, PyAny>>,
        j_ph: f64,
        t_ph: f64,
        settings: SpectrumSettings,
    ) -> BindResult<SpectrumTables> {
        let yields = match (yield_see_electron, yield_see_ion, yield_backscatter) {
            (Some(e), Some(i), Some(b)) => Some([
                table("yield_see_electron", e)?,
                table("yield_see_ion", i)?,
                table("yield_backscatter", b)?,
            ]),
            (None, None, None) => None,
            _ => {
                return Err(BindError::Model(
                    "give all three yield tables (yield_see_electron, yield_see_ion, \
                     yield_backscatter) or none"
                        .to_owned(),
                ));
            }
        };
        Ok(SpectrumTables {
            energies_ev: table("energies_ev", energies_ev)?,
            electron_flux: table("electron_flux", electron_flux)?,
            ion_flux: table("ion_flux", ion_flux)?,
            yields,
            area_m2,
            j_ph,
            t_ph,
            settings,
        })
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
    ///     Trapezoids per integral (default 1000).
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
        area_m2: f64,
        sunlit_area_m2: Option<&Bound<'py, PyAny>>,
        yield_see_electron: Option<&Bound<'py, PyAny>>,
        yield_see_ion: Option<&Bound<'py, PyAny>>,
        yield_backscatter: Option<&Bound<'py, PyAny>>,
        j_ph: f64,
        t_ph: f64,
        t_see: f64,
        t_bs: f64,
        min_energy_ev: f64,
        trapezoids: u32,
        elementary_charge_c: f64,
    ) -> PyResult<PyChargingCurrents> {
        let tables = spectrum_tables(
            energies_ev,
            electron_flux,
            ion_flux,
            area_m2,
            yield_see_electron,
            yield_see_ion,
            yield_backscatter,
            j_ph,
            t_ph,
            SpectrumSettings {
                see_temperature_ev: t_see,
                backscatter_temperature_ev: t_bs,
                min_energy_ev,
                trapezoids,
                elementary_charge_c,
            },
        )?;
        let phis = scalars("phi", phi)?;
        let sunlit = match sunlit_area_m2 {
            Some(s) => scalars("sunlit_area_m2", s)?,
            None => Batch::single(0.0),
        };
        let n = common_rows(&[("phi", phis.rows()), ("sunlit_area_m2", sunlit.rows())])?;
        let out = py.detach(|| {
            map_broadcast(n, |i| {
                with_spectrum_craft(&tables, sunlit.get(i)?, |craft| {
                    currents_row(craft, phis.get(i)?)
                })
            })
        })?;
        Ok(PyChargingCurrents::from_rows(py, &out)?)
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
        area_m2: f64,
        sunlit_area_m2: Option<&Bound<'py, PyAny>>,
        yield_see_electron: Option<&Bound<'py, PyAny>>,
        yield_see_ion: Option<&Bound<'py, PyAny>>,
        yield_backscatter: Option<&Bound<'py, PyAny>>,
        j_ph: f64,
        t_ph: f64,
        t_see: f64,
        t_bs: f64,
        min_energy_ev: f64,
        trapezoids: u32,
        elementary_charge_c: f64,
        capacitance_f: Option<&Bound<'py, PyAny>>,
        lo_v: f64,
        hi_v: f64,
        tol_v: f64,
    ) -> PyResult<PyFloatingPotential> {
        let tables = spectrum_tables(
            energies_ev,
            electron_flux,
            ion_flux,
            area_m2,
            yield_see_electron,
            yield_see_ion,
            yield_backscatter,
            j_ph,
            t_ph,
            SpectrumSettings {
                see_temperature_ev: t_see,
                backscatter_temperature_ev: t_bs,
                min_energy_ev,
                trapezoids,
                elementary_charge_c,
            },
        )?;
        let sunlit = match sunlit_area_m2 {
            Some(s) => scalars("sunlit_area_m2", s)?,
            None => Batch::single(0.0),
        };
        let cap = optional("capacitance_f", capacitance_f)?;
        let n = common_rows(&[
            ("sunlit_area_m2", sunlit.rows()),
            ("capacitance_f", cap.as_ref().and_then(Batch::rows)),
        ])?;
        let settings = RootSettings {
            lo_v,
            hi_v,
            tol_v,
            ..RootSettings::default()
        };
        let out = py.detach(|| {
            map_broadcast(n, |i| {
                let c = cap.as_ref().map(|c| c.get(i)).transpose()?;
                with_spectrum_craft(&tables, sunlit.get(i)?, |craft| {
                    floating_row(craft, &settings, c)
                })
            })
        })?;
        Ok(PyFloatingPotential::from_rows(py, &out, cap.is_some())?)
    }
}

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
