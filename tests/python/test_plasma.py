"""Runs in a plasma (``[environment.plasma]``) from Python: the environment in
:class:`cdock.Scenario` (checked keys, errors naming the path), the plasma series and
summary, the commanded potentials held with ``plan = "truth"`` and the error of a plan
that ignores the plasma, the environment currents against the vectorised charging
functions, bit-for-bit parity with the ``cdock`` command, and the ``plasma`` figure."""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

from test_cli_parity import cli, read_csv, same_bits, series_from_csv

import cdock
import cdock.plot

#: The hybrid demo for 120 s, every control step recorded, always in eclipse in the
#: NASA worst-case GEO plasma.
WORST_ECLIPSE = (
    'name = "plasma"\n[actuator]\nlimit = "allocated"\n'
    "[simulation]\nduration_s = 120.0\nrecord_every = 1\n"
    '[environment.plasma]\npreset = "geo_worst_case"\nillumination = "eclipse"\n'
)
PLASMA_KEYS = [
    "actual_potentials_v",
    "environment_currents_a",
    "target_gun_currents_a",
    "gun_powers_w",
]
SUMMARY_KEYS = {
    "max_potential_error_v",
    "peak_gun_current_a",
    "gun_energy_j",
    "peak_target_gun_required_a",
    "peak_target_gun_current_a",
    "target_gun_energy_j",
    "target_gun_short_steps",
}


@pytest.fixture(scope="module")
def truth() -> cdock.SimResult:
    return cdock.run(cdock.Scenario.from_toml(WORST_ECLIPSE + 'plan = "truth"\n'))


@pytest.fixture(scope="module")
def ignored() -> cdock.SimResult:
    return cdock.run(cdock.Scenario.from_toml(WORST_ECLIPSE))


def test_the_environment_is_part_of_the_scenario() -> None:
    s = cdock.Scenario.from_toml(WORST_ECLIPSE)
    assert s.get("environment.plasma.preset") == "geo_worst_case"
    assert s.get("environment.plasma.plan") == "constant"
    t = s.with_overrides({"environment.plasma.plan": "truth", "target.gun.current_max_a": 1e-6})
    assert t.get("environment.plasma.plan") == "truth"
    assert t.get("target.gun.current_max_a") == 1e-6
    assert s.to_dict()["environment"]["plasma"]["illumination"] == "eclipse"


@pytest.mark.parametrize(
    ("overrides", "key"),
    [
        (
            {"environment.plasma.electron_density_m3": -1.0},
            "environment.plasma.electron_density_m3",
        ),
        (
            {"environment.plasma.ion_temperature_ev": float("nan")},
            "environment.plasma.ion_temperature_ev",
        ),
        ({"environment.plasma.chaser.area_m2": 0.0}, "environment.plasma.chaser.area_m2"),
        ({"environment.plasma.illumination": "dusk"}, "environment.plasma.illumination"),
        ({"target.gun.current_max_a": -1e-3}, "target.gun.current_max_a"),
    ],
)
def test_bad_environment_values_name_their_key(overrides: dict[str, object], key: str) -> None:
    with pytest.raises(cdock.ScenarioError) as e:
        cdock.Scenario.from_toml(WORST_ECLIPSE).with_overrides(overrides)
    assert e.value.key == key, str(e.value)


def test_a_truth_plan_holds_both_commanded_potentials(truth: cdock.SimResult) -> None:
    s = truth.series
    assert list(s)[-len(PLASMA_KEYS) :] == PLASMA_KEYS
    commanded, actual = s["potentials_v"], s["actual_potentials_v"]
    assert commanded.shape == actual.shape == (121, 2)
    error = np.abs(actual - commanded).max()
    assert error <= 1e-9, error
    assert set(truth.summary) >= SUMMARY_KEYS
    assert truth.summary["max_potential_error_v"] == error
    assert truth.summary["target_gun_short_steps"] == 0
    # The target's gun emits what holding V_t needs: the plasma's current there, reversed.
    gun = s["target_gun_currents_a"]
    np.testing.assert_array_equal(gun[:, 1], gun[:, 0])
    # To 16 EPS (measured 2 EPS: the gun's current is the balance of the others).
    eps = float(np.finfo(np.float64).eps)
    np.testing.assert_allclose(s["environment_currents_a"][:, 1], -gun[:, 0], rtol=16 * eps)


def test_the_loop_uses_the_plasma_of_the_charging_functions(truth: cdock.SimResult) -> None:
    # The worst-case Maxwellian on the 1 m spheres (4 pi m^2), no sunlight, at rest.
    n_e, t_e, n_i, t_i, m_p = 1.12e6, 12e3, 2.36e5, 29.5e3, 1.67262192369e-27
    actual = truth.series["actual_potentials_v"]
    for craft in (0, 1):
        expected = cdock.maxwellian_currents(
            actual[:, craft], n_e=n_e, t_e=t_e, n_i=n_i, t_i=t_i, area_m2=4 * np.pi, ion_mass_kg=m_p
        ).total_a
        # The same formulas: to 16 EPS (measured 0).
        np.testing.assert_allclose(
            truth.series["environment_currents_a"][:, craft],
            expected,
            rtol=16 * float(np.finfo(np.float64).eps),
        )
    # Uncontrolled, a sphere floats near -47 kV there.
    floating = cdock.maxwellian_floating_potential(
        n_e=n_e, t_e=t_e, n_i=n_i, t_i=t_i, area_m2=4 * np.pi, ion_mass_kg=m_p
    ).phi_v
    assert -48e3 < float(floating) < -46e3


def test_a_plan_that_ignores_the_plasma_reports_its_error(ignored: cdock.SimResult) -> None:
    s = ignored.series
    error = np.abs(s["actual_potentials_v"] - s["potentials_v"]).max()
    assert error > 20e3
    assert ignored.summary["max_potential_error_v"] == error
    # The chaser floats near the sphere's eclipse potential; the target's gun holds V_t.
    assert (s["actual_potentials_v"][:, 0] < -40e3).all()
    assert np.abs(s["actual_potentials_v"][:, 1] - s["potentials_v"][:, 1]).max() <= 1e-9


def test_runs_without_a_plasma_have_no_plasma_series_or_summary() -> None:
    r = cdock.run(
        cdock.Scenario.from_toml(
            WORST_ECLIPSE.replace("geo_worst_case", "none").replace(
                'illumination = "eclipse"\n', ""
            )
        )
    )
    assert not set(PLASMA_KEYS) & set(r.series)
    assert not SUMMARY_KEYS & set(r.summary)


def test_series_columns_lists_the_plasma_columns(truth: cdock.SimResult) -> None:
    cols = cdock.series_columns("ptsmc", 6, plasma=True)
    assert [c["key"] for c in cols] == list(truth.series)
    plasma = [c for c in cols if c["plasma_only"]]
    assert [c["key"] for c in plasma] == PLASMA_KEYS
    assert plasma[0]["csv"] == ["actual_chaser_potential_v", "actual_target_potential_v"]
    assert all(c["allocated_only"] for c in plasma)
    with pytest.raises(ValueError, match="needs thrusters"):
        cdock.series_columns(plasma=True)


def test_a_plasma_run_equals_the_cli_bit_for_bit(
    truth: cdock.SimResult, cdock_bin: Path, tmp_path: Path
) -> None:
    path = tmp_path / "plasma.toml"
    path.write_text(WORST_ECLIPSE + 'plan = "truth"\n')
    done = cli(cdock_bin, "run", str(path), "--out", str(tmp_path / "out"))
    assert done.returncode == 0, done.stderr
    header, rows = read_csv(tmp_path / "out" / "timeseries.csv")
    assert header[-8:] == [
        "actual_chaser_potential_v",
        "actual_target_potential_v",
        "chaser_environment_a",
        "target_environment_a",
        "target_gun_required_a",
        "target_gun_current_a",
        "gun_power_w",
        "target_gun_power_w",
    ]
    from_cli = series_from_csv(header, rows)
    assert set(from_cli) == set(truth.series)
    for key, column in from_cli.items():
        assert same_bits(truth.series[key], column), key
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())["summary"]
    for key in SUMMARY_KEYS:
        assert summary[key] == truth.summary[key], key


def test_the_plasma_figure_draws_the_series(truth: cdock.SimResult) -> None:
    fig = cdock.plot.plasma(truth)
    top, middle, bottom = fig.axes[:3]
    seconds = truth.series["t_s"]  # 120 s: the axis is in s
    lines = {line.get_label(): line for line in top.get_lines()}
    np.testing.assert_allclose(
        np.asarray(lines["V_c chaser, actual"].get_ydata(), dtype=np.float64),
        truth.series["actual_potentials_v"][:, 0] / 1e3,
    )
    np.testing.assert_allclose(
        np.asarray(lines["V_t target, commanded"].get_xdata(), dtype=np.float64), seconds
    )
    assert middle.get_ylabel().startswith("environment current (")
    assert bottom.get_ylabel().startswith("gun current (")
    labels = [line.get_label() for line in bottom.get_lines()]
    assert labels[:3] == ["target gun: needed", "target gun: emitted", "chaser gun"]
    assert "plasma" in cdock.plot.all_figures(truth)


def test_the_plasma_figure_needs_a_run_in_a_plasma() -> None:
    r = cdock.run(
        cdock.Scenario.from_toml(
            '[actuator]\nlimit = "allocated"\n[simulation]\nduration_s = 5.0\n'
        )
    )
    assert "plasma" not in cdock.plot.all_figures(r)
    with pytest.raises(ValueError, match="no 'actual_potentials_v' series"):
        cdock.plot.plasma(r)
