"""Spacecraft charging: Basilisk 2.12.1 reference values (tests/data/charging), vectorised
calls against loops, slopes against finite differences, and the error classes."""

from __future__ import annotations

import csv

import numpy as np
import numpy.typing as npt
import pytest

import cdock
from conftest import DATA

CHARGING = DATA / "charging"


def _table(name: str) -> npt.NDArray[np.float64]:
    text = (CHARGING / name).read_text()
    return np.array([float(x) for x in text.strip().split(",")])


def _rows(module: str) -> list[dict[str, str]]:
    with (CHARGING / "charging_cases.csv").open(newline="") as f:
        lines = [line for line in f if not line.startswith("#")]
    return [r for r in csv.DictReader(lines) if r["module"] == module]


def _col(rows: list[dict[str, str]], key: str) -> npt.NDArray[np.float64]:
    return np.array([float(r[key]) for r in rows])


@pytest.fixture(scope="module")
def dynamics() -> list[dict[str, str]]:
    rows = _rows("spacecraftChargingDynamics")
    assert len(rows) == 3
    return rows


@pytest.fixture(scope="module")
def equilibrium() -> list[dict[str, str]]:
    rows = _rows("spacecraftChargingEquilibrium")
    assert len(rows) == 8
    return rows


def _maxwellian_env(rows: list[dict[str, str]]) -> dict[str, object]:
    return {
        "n_e": _col(rows, "n_e_m3"),
        "t_e": _col(rows, "t_e_ev"),
        "n_i": _col(rows, "n_i_m3"),
        "t_i": _col(rows, "t_i_ev"),
        "area_m2": _col(rows, "area_m2"),
        "sunlit_area_m2": _col(rows, "sunlit_area_m2"),
        "ion_flow_speed": np.abs(_col(rows, "speed_mps") - _col(rows, "ion_bulk_speed_mps")),
        "j_ph": _col(rows, "j_ph_a_m2"),
        "ion_mass_kg": cdock.BASILISK_PROTON_MASS_KG,
    }


def test_maxwellian_steady_states_match_basilisk(dynamics: list[dict[str, str]]) -> None:
    env = _maxwellian_env(dynamics)
    out = cdock.maxwellian_floating_potential(
        **env,  # type: ignore[arg-type]
        capacitance_f=_col(dynamics, "capacitance_f"),
    )
    assert out.phi_v.shape == (3,)
    # The reference potentials are roots to 3e-9 V (tests/data/charging/README.md): to ten
    # times that (measured 0).
    np.testing.assert_allclose(out.phi_v, _col(dynamics, "phi_v"), rtol=0, atol=3e-8)
    assert out.tau_s is not None
    # The reference slope is a finite difference (4e-8 off the analytic one in sunlight;
    # measured 4.2e-8): to ten times that.
    np.testing.assert_allclose(out.tau_s, _col(dynamics, "tau_s"), rtol=4e-7)
    currents = cdock.maxwellian_currents(out.phi_v, **env)  # type: ignore[arg-type]
    # Basilisk's currents at the same potentials: measured worst 3.9e-12 (photoelectrons),
    # 4e-13 (electrons, ions); to ten times the worst.
    rtol = 4e-11
    np.testing.assert_allclose(currents.electron_a, _col(dynamics, "electron_a"), rtol=rtol)
    np.testing.assert_allclose(currents.ion_a, _col(dynamics, "ion_a"), rtol=rtol)
    np.testing.assert_allclose(currents.photoelectron_a, _col(dynamics, "photo_a"), rtol=rtol)
    np.testing.assert_array_equal(currents.see_electron_a, 0.0)


def _spectra(scale_e: float = 1.0, scale_i: float = 1.0) -> dict[str, npt.NDArray[np.float64]]:
    return {
        "energies_ev": _table("particleEnergies.txt"),
        "electron_flux": _table("electronFlux.txt") * scale_e,
        "ion_flux": _table("ionFlux.txt") * scale_i,
        "yield_see_electron": _table("yieldSEEelectron.txt"),
        "yield_see_ion": _table("yieldSEEion.txt"),
        "yield_backscatter": _table("yieldBackscattered.txt"),
    }


def test_spectrum_currents_match_basilisk_at_its_potentials(
    equilibrium: list[dict[str, str]],
) -> None:
    for row in equilibrium:
        t = _spectra(float(row["electron_flux_scale"]), float(row["ion_flux_scale"]))
        c = cdock.spectrum_currents(
            float(row["phi_v"]),
            t["energies_ev"],
            t["electron_flux"],
            t["ion_flux"],
            yield_see_electron=t["yield_see_electron"],
            yield_see_ion=t["yield_see_ion"],
            yield_backscatter=t["yield_backscatter"],
            area_m2=float(row["area_m2"]),
            sunlit_area_m2=float(row["sunlit_area_m2"]),
            elementary_charge_c=cdock.BASILISK_EQUILIBRIUM_ELEMENTARY_CHARGE_C,
        )
        for ours, theirs in [
            ("electron_a", "electron_a"),
            ("ion_a", "ion_a"),
            ("see_electron_a", "see_electron_a"),
            ("see_ion_a", "see_ion_a"),
            ("backscatter_a", "backscatter_a"),
            ("photoelectron_a", "photo_a"),
        ]:
            # The same trapezoid sums as Basilisk's: measured 2 EPS; to 64 EPS.
            np.testing.assert_allclose(
                getattr(c, ours),
                float(row[theirs]),
                rtol=64 * np.finfo(np.float64).eps,
                err_msg=f"{row['case']} {ours}",
            )


def test_spectrum_floating_potentials_without_beam(equilibrium: list[dict[str, str]]) -> None:
    # The no-beam cases: the servicer and target float independently (the beam case needs
    # the pair solve, which is Rust-only; crates/cdock-core/tests/charging.rs).
    rows = [r for r in equilibrium if float(r["beam_energy_ev"]) == 0.0]
    assert len(rows) == 6
    for row in rows:
        t = _spectra(float(row["electron_flux_scale"]), float(row["ion_flux_scale"]))
        out = cdock.spectrum_floating_potential(
            t["energies_ev"],
            t["electron_flux"],
            t["ion_flux"],
            yield_see_electron=t["yield_see_electron"],
            yield_see_ion=t["yield_see_ion"],
            yield_backscatter=t["yield_backscatter"],
            area_m2=float(row["area_m2"]),
            sunlit_area_m2=float(row["sunlit_area_m2"]),
        )
        assert out.tau_s is None
        # Basilisk bisects to 1e-6 V (servicer) and 1e-8 V (target): to ten times the
        # coarser (measured 4.3e-7 V).
        assert abs(float(out.phi_v) - float(row["phi_v"])) <= 1e-5, row["case"]


def test_vectorised_equals_a_loop() -> None:
    phi = np.linspace(-8000.0, 30.0, 41)
    sunlit = np.where(np.arange(41) % 3 == 0, 0.0, 12.566)
    env = {"n_e": 1e6, "t_e": 2000.0, "n_i": 1e6, "t_i": 2000.0, "area_m2": 50.27}
    batch = cdock.maxwellian_currents(phi, sunlit_area_m2=sunlit, **env)  # type: ignore[arg-type]
    assert batch.total_a.shape == (41,)
    for k in range(41):
        one = cdock.maxwellian_currents(phi[k], sunlit_area_m2=sunlit[k], **env)  # type: ignore[arg-type]
        assert one.total_a.shape == ()
        for name, value in one.as_dict().items():
            assert getattr(batch, name)[k] == value, (name, k)
    t = _spectra()
    tables = (t["energies_ev"], t["electron_flux"], t["ion_flux"])
    sb = cdock.spectrum_currents(phi[:5], *tables, area_m2=50.264, sunlit_area_m2=sunlit[:5])
    for k in range(5):
        s1 = cdock.spectrum_currents(phi[k], *tables, area_m2=50.264, sunlit_area_m2=sunlit[k])
        assert sb.total_a[k] == s1.total_a
        assert sb.slope_a_per_v[k] == s1.slope_a_per_v


def test_slope_against_finite_differences() -> None:
    env = {"n_e": 1e6, "t_e": 2000.0, "n_i": 1e6, "t_i": 2000.0, "area_m2": 50.27}
    phi = np.array([-5000.0, -3.0, 0.7, 2.9, 400.0])
    h = 1e-4 * (1.0 + np.abs(phi))
    hi = cdock.maxwellian_currents(phi + h, sunlit_area_m2=12.566, **env).total_a  # type: ignore[arg-type]
    lo = cdock.maxwellian_currents(phi - h, sunlit_area_m2=12.566, **env).total_a  # type: ignore[arg-type]
    slope = cdock.maxwellian_currents(phi, sunlit_area_m2=12.566, **env).slope_a_per_v  # type: ignore[arg-type]
    # The central difference's truncation (h/T_e)^2/6 is at most 1e-8 (h = 0.5 V at -5 kV,
    # T_e = 2 keV; measured 8.1e-9), its round-off EPS T_e/h = 1e-12: to 1e-7.
    np.testing.assert_allclose(slope, (hi - lo) / (2 * h), rtol=1e-7)


def test_ram_area_option() -> None:
    # Basilisk's default plasma and 4e5 m/s ion flow: the ram branch; in eclipse its
    # sunlit-area ram current vanishes, the projected one does not.
    env = {"n_e": 9.5e5, "t_e": 2.0, "n_i": 9.5e5, "t_i": 2.0, "area_m2": 16 * np.pi}
    flow = 4e5 - 3074.666
    ram = 1.602176634e-19 * 9.5e5 * flow * 4 * np.pi
    phys = cdock.maxwellian_currents(0.0, ion_flow_speed=flow, ram_area_m2=4 * np.pi, **env)  # type: ignore[arg-type]
    bsk = cdock.maxwellian_currents(0.0, ion_flow_speed=flow, ram_area="sunlit", **env)
    np.testing.assert_allclose(phys.ion_a, ram, rtol=1e-14)
    assert bsk.ion_a == 0.0


def test_defaults_are_the_constants() -> None:
    import inspect

    m = inspect.signature(cdock.maxwellian_currents).parameters["ion_mass_kg"].default
    assert m == cdock.PROTON_MASS_KG == 1.67262192369e-27
    q = inspect.signature(cdock.spectrum_currents).parameters["elementary_charge_c"].default
    assert q == cdock.ELEMENTARY_CHARGE_C == 1.602176634e-19
    assert cdock.BASILISK_PROTON_MASS_KG == 1.6726219e-27
    assert cdock.BASILISK_EQUILIBRIUM_ELEMENTARY_CHARGE_C == 1.60217663e-19


def test_bad_inputs_raise_the_documented_classes() -> None:
    env = {"t_e": 2.0, "n_i": 1e6, "t_i": 2.0, "area_m2": 10.0}
    with pytest.raises(cdock.ModelError, match=r"electron density n_e = -1 m\^-3"):
        cdock.maxwellian_currents(0.0, n_e=-1.0, **env)  # type: ignore[arg-type]
    with pytest.raises(cdock.ModelError, match=r"row 1: .*ion temperature T_i"):
        cdock.maxwellian_currents(0.0, n_e=1e6, t_e=2.0, n_i=1e6, t_i=[2.0, np.nan], area_m2=1.0)
    with pytest.raises(cdock.ModelError, match="sunlit area A_sun"):
        cdock.maxwellian_currents(0.0, n_e=1e6, sunlit_area_m2=11.0, **env)  # type: ignore[arg-type]
    with pytest.raises(cdock.ModelError, match="craft potential phi"):
        cdock.maxwellian_currents(np.nan, n_e=1e6, **env)  # type: ignore[arg-type]
    with pytest.raises(cdock.ModelError, match="unknown ram_area 'ram'"):
        cdock.maxwellian_currents(0.0, n_e=1e6, ram_area="ram", **env)  # type: ignore[arg-type]
    with pytest.raises(cdock.ShapeError):
        cdock.maxwellian_currents(np.zeros(3), n_e=np.ones(4) * 1e6, **env)  # type: ignore[arg-type]
    with pytest.raises(cdock.ModelError, match="no floating potential in"):
        cdock.maxwellian_floating_potential(n_e=1e6, lo_v=0.0, hi_v=10.0, **env)  # type: ignore[arg-type]
    with pytest.raises(cdock.ModelError, match="capacitance C"):
        cdock.maxwellian_floating_potential(n_e=1e6, capacitance_f=-1.0, **env)  # type: ignore[arg-type]
    t = _spectra()
    with pytest.raises(cdock.ModelError, match="all three yield tables"):
        cdock.spectrum_currents(
            0.0, t["energies_ev"], t["electron_flux"], t["ion_flux"],
            area_m2=50.0, yield_see_ion=t["yield_see_ion"],
        )  # fmt: skip
    with pytest.raises(cdock.ModelError, match="strictly increasing"):
        cdock.spectrum_currents(0.0, [1.0, 1.0], [1.0, 1.0], [1.0, 1.0], area_m2=1.0)
    with pytest.raises(cdock.ModelError, match="electron_flux"):
        cdock.spectrum_currents(0.0, [1.0, 2.0], [1.0], [1.0, 1.0], area_m2=1.0)
    with pytest.raises(cdock.ShapeError):
        cdock.spectrum_currents(0.0, 1.0, [1.0, 1.0], [1.0, 1.0], area_m2=1.0)
    # Issue 24 (class 8): a documented bound on the work of one integral (on main 10^9
    # trapezoids were accepted, and one call answered Ctrl-C after 16.9 s).
    too_many = r"number of trapezoids.*1 to 100000"
    with pytest.raises(cdock.ModelError, match=too_many):
        cdock.spectrum_currents(
            0.0, [1.0, 2.0], [1.0, 1.0], [1.0, 1.0], area_m2=1.0, trapezoids=100_001
        )
    with pytest.raises(cdock.ModelError, match=too_many):
        cdock.spectrum_floating_potential(
            [1.0, 2.0], [1.0, 1.0], [1.0, 1.0], area_m2=1.0, trapezoids=100_001
        )
    assert (
        cdock.spectrum_currents(
            0.0, [1.0, 2.0], [1.0, 1.0], [1.0, 1.0], area_m2=1.0, trapezoids=100_000
        ).total_a.shape
        == ()
    )
