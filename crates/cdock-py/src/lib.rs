//! # cdock-py
//!
//! The extension module `cdock._cdock` of the Python package `cdock` (pyo3 0.30 + numpy
//! 0.30, built by maturin from the repository's `pyproject.toml`); the package
//! (`python/cdock`) re-exports its `__all__`, the registrations below.
//!
//! Each Python function reads its arguments into plain data ([`args`], [`convert`]), does
//! the work with the GIL released on rows of numbers and core types, and maps errors
//! ([`errors`]). Nothing here panics on user input: every core error becomes a
//! `cdock.CdockError` subclass. Long calls run on a worker thread that Ctrl-C stops
//! ([`interrupt`]). Scenarios, sweeps, the time-series columns and the run report come
//! from `cdock_core::scenario`, the layer the CLI uses, so the two front ends cannot drift
//! apart. Where a new function, result class or field goes: ARCHITECTURE.md, "Where to
//! add a Python function or a result field".
// A Python function's Rust twin takes the Python arguments one by one, however many.
#![allow(clippy::too_many_arguments)]
#![cfg_attr(
    not(test),
    deny(
        clippy::unwrap_used,
        clippy::expect_used,
        clippy::panic,
        clippy::indexing_slicing
    )
)]

/// The Python docstring of `ITEM` (a function or class `name`, a method or property
/// `Class.name`) from the stub `python/cdock/_cdock.pyi`, the one home of the docstrings:
/// `#[doc = py_doc!("ITEM")]` on the item (build.rs writes them to `OUT_DIR/doc`; an item
/// without one fails to compile, naming `doc/ITEM.txt`).
macro_rules! py_doc {
    ($($item:expr),+) => {
        include_str!(concat!(env!("OUT_DIR"), "/doc/", $($item),+, ".txt"))
    };
}

mod allocation;
mod args;
mod charging;
mod control;
mod convert;
mod design;
mod errors;
mod interrupt;
mod orbit;
mod phi;
mod physics;
mod report;
mod results;
mod scenario;
mod sim;

/// The extension module `cdock._cdock`.
#[pyo3::pymodule]
mod _cdock {
    use pyo3::prelude::*;

    #[pymodule_export]
    use crate::allocation::{PyAllocation, PyAllocator};
    #[pymodule_export]
    use crate::charging::{
        PyChargingCurrents, PyFloatingPotential, maxwellian_currents,
        maxwellian_floating_potential, spectrum_currents, spectrum_floating_potential,
    };
    #[pymodule_export]
    use crate::control::{PyControlOutput, PyLyapunov, PyPtsmc};
    #[pymodule_export]
    use crate::design::design_horizon;
    #[pymodule_export]
    use crate::orbit::{
        cartesian_from_mee, chaser_from_lvlh, classical_from_mee, gauss_matrix, mee_from_cartesian,
        mee_from_classical, mee_rate, relative_lvlh,
    };
    #[pymodule_export]
    use crate::phi::{phi, settling_time};
    #[pymodule_export]
    use crate::physics::{PyCoulombForce, PyThrusterOutput, coulomb_force, electrospray_thrust};
    #[pymodule_export]
    use crate::report::{PyDispersionReport, PyRate, PyStatistics, dispersion_report, lower_bound};
    #[pymodule_export]
    use crate::scenario::{PyScenario, PySweepPlan};
    #[pymodule_export]
    use crate::sim::{PySimResult, run, run_demo, series_columns, sweep};

    #[doc = py_doc!("_cancel_running")]
    #[pyfunction]
    fn _cancel_running() {
        crate::interrupt::cancel_running();
    }

    #[pymodule_init]
    fn init(m: &Bound<'_, PyModule>) -> PyResult<()> {
        use cdock_core::constants as c;
        crate::interrupt::init_numpy(m.py())?;
        m.add("__version__", env!("CARGO_PKG_VERSION"))?;
        m.add("MU_EARTH_M3_S2", c::MU_EARTH_M3_S2)?;
        m.add("R_EARTH_M", c::R_EARTH_M)?;
        m.add("J2_EARTH", c::J2_EARTH)?;
        m.add("K_COULOMB_N_M2_C2", c::K_COULOMB_N_M2_C2)?;
        m.add("ELEMENTARY_CHARGE_C", c::ELEMENTARY_CHARGE_C)?;
        m.add("PROTON_MASS_KG", c::PROTON_MASS_KG)?;
        m.add(
            "BASILISK_PROTON_MASS_KG",
            cdock_core::charging::BASILISK_PROTON_MASS_KG,
        )?;
        m.add(
            "BASILISK_EQUILIBRIUM_ELEMENTARY_CHARGE_C",
            cdock_core::charging::BASILISK_EQUILIBRIUM_ELEMENTARY_CHARGE_C,
        )?;
        Ok(())
    }
}
