//! Python wrappers of the charging models (registered by `lib.rs`).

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
    #[pyo3(from_py_with = crate::convert::py_f64)] t_ph: f64,
    #[pyo3(from_py_with = crate::convert::py_f64)] ion_mass_kg: f64,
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
    let out = rows_interruptibly(py, n, |i| {
        let craft = maxwellian_craft(&args.row(i)?, &opts)?;
        currents_row(&craft, phis.get(i)?)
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
    #[pyo3(from_py_with = crate::convert::py_f64)] t_ph: f64,
    #[pyo3(from_py_with = crate::convert::py_f64)] ion_mass_kg: f64,
    ram_area: &str,
    capacitance_f: Option<&Bound<'py, PyAny>>,
    #[pyo3(from_py_with = crate::convert::py_f64)] lo_v: f64,
    #[pyo3(from_py_with = crate::convert::py_f64)] hi_v: f64,
    #[pyo3(from_py_with = crate::convert::py_f64)] tol_v: f64,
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
    let out = rows_interruptibly(py, n, |i| {
        let craft = maxwellian_craft(&args.row(i)?, &opts)?;
        let c = cap.as_ref().map(|c| c.get(i)).transpose()?;
        floating_row(&craft, &settings, c)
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

/// The arguments the spectrum wrappers share: the tabulated spectra and yields
/// ([`spectrum_tables`]; `yields` = SEE by electrons, SEE by ions, backscatter; `photo` =
/// `j_ph` in A/m^2 and `T_ph` in eV) and the sunlit area, m^2 (0 when not given).
#[allow(clippy::too_many_arguments)]
fn spectrum_inputs(
    energies_ev: &Bound<'_, PyAny>,
    electron_flux: &Bound<'_, PyAny>,
    ion_flux: &Bound<'_, PyAny>,
    area_m2: f64,
    sunlit_area_m2: Option<&Bound<'_, PyAny>>,
    yields: [Option<&Bound<'_, PyAny>>; 3],
    photo: [f64; 2],
    settings: SpectrumSettings,
) -> BindResult<(SpectrumTables, Batch<f64>)> {
    let [yield_see_electron, yield_see_ion, yield_backscatter] = yields;
    let [j_ph, t_ph] = photo;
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
        settings,
    )?;
    let sunlit = match sunlit_area_m2 {
        Some(s) => scalars("sunlit_area_m2", s)?,
        None => Batch::single(0.0),
    };
    Ok((tables, sunlit))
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
    #[pyo3(from_py_with = crate::convert::py_f64)] area_m2: f64,
    sunlit_area_m2: Option<&Bound<'py, PyAny>>,
    yield_see_electron: Option<&Bound<'py, PyAny>>,
    yield_see_ion: Option<&Bound<'py, PyAny>>,
    yield_backscatter: Option<&Bound<'py, PyAny>>,
    #[pyo3(from_py_with = crate::convert::py_f64)] j_ph: f64,
    #[pyo3(from_py_with = crate::convert::py_f64)] t_ph: f64,
    #[pyo3(from_py_with = crate::convert::py_f64)] t_see: f64,
    #[pyo3(from_py_with = crate::convert::py_f64)] t_bs: f64,
    #[pyo3(from_py_with = crate::convert::py_f64)] min_energy_ev: f64,
    #[pyo3(from_py_with = crate::convert::py_u32)] trapezoids: u32,
    #[pyo3(from_py_with = crate::convert::py_f64)] elementary_charge_c: f64,
) -> PyResult<PyChargingCurrents> {
    let (tables, sunlit) = spectrum_inputs(
        energies_ev,
        electron_flux,
        ion_flux,
        area_m2,
        sunlit_area_m2,
        [yield_see_electron, yield_see_ion, yield_backscatter],
        [j_ph, t_ph],
        SpectrumSettings {
            see_temperature_ev: t_see,
            backscatter_temperature_ev: t_bs,
            min_energy_ev,
            trapezoids,
            elementary_charge_c,
        },
    )?;
    let phis = scalars("phi", phi)?;
    let n = common_rows(&[("phi", phis.rows()), ("sunlit_area_m2", sunlit.rows())])?;
    // Ctrl-C stops it before the next row (a row is at most 100 000 trapezoids).
    let out = crate::interrupt::interruptible(py, |c| {
        map_broadcast_cancellable(n, Some(c), |i| {
            with_spectrum_craft(&tables, sunlit.get(i)?, |craft| {
                currents_row(craft, phis.get(i)?)
            })
        })
    })??;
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
    #[pyo3(from_py_with = crate::convert::py_f64)] area_m2: f64,
    sunlit_area_m2: Option<&Bound<'py, PyAny>>,
    yield_see_electron: Option<&Bound<'py, PyAny>>,
    yield_see_ion: Option<&Bound<'py, PyAny>>,
    yield_backscatter: Option<&Bound<'py, PyAny>>,
    #[pyo3(from_py_with = crate::convert::py_f64)] j_ph: f64,
    #[pyo3(from_py_with = crate::convert::py_f64)] t_ph: f64,
    #[pyo3(from_py_with = crate::convert::py_f64)] t_see: f64,
    #[pyo3(from_py_with = crate::convert::py_f64)] t_bs: f64,
    #[pyo3(from_py_with = crate::convert::py_f64)] min_energy_ev: f64,
    #[pyo3(from_py_with = crate::convert::py_u32)] trapezoids: u32,
    #[pyo3(from_py_with = crate::convert::py_f64)] elementary_charge_c: f64,
    capacitance_f: Option<&Bound<'py, PyAny>>,
    #[pyo3(from_py_with = crate::convert::py_f64)] lo_v: f64,
    #[pyo3(from_py_with = crate::convert::py_f64)] hi_v: f64,
    #[pyo3(from_py_with = crate::convert::py_f64)] tol_v: f64,
) -> PyResult<PyFloatingPotential> {
    let (tables, sunlit) = spectrum_inputs(
        energies_ev,
        electron_flux,
        ion_flux,
        area_m2,
        sunlit_area_m2,
        [yield_see_electron, yield_see_ion, yield_backscatter],
        [j_ph, t_ph],
        SpectrumSettings {
            see_temperature_ev: t_see,
            backscatter_temperature_ev: t_bs,
            min_energy_ev,
            trapezoids,
            elementary_charge_c,
        },
    )?;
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
    // Ctrl-C stops it before the next row (a row is one root search).
    let out = crate::interrupt::interruptible(py, |cancel| {
        map_broadcast_cancellable(n, Some(cancel), |i| {
            let c = cap.as_ref().map(|c| c.get(i)).transpose()?;
            with_spectrum_craft(&tables, sunlit.get(i)?, |craft| {
                floating_row(craft, &settings, c)
            })
        })
    })??;
    Ok(PyFloatingPotential::from_rows(py, &out, cap.is_some())?)
}
