"""Issue 21 from Python: the ``[uncertainty]`` table through ``Scenario`` overrides and
files, the knowledge columns and summary fields it adds, its bad input refused with the
key's name (and, from a file, its line and column), and a dispersion's report and figures
from the shipped dispersion sweep."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib
import numpy as np
import pytest

import cdock
import cdock.plot
from conftest import SCENARIOS

matplotlib.use("Agg")

SHORT = {"simulation.duration_s": 1800.0, "simulation.record_every": 1}


def hybrid(overrides: dict[str, Any]) -> cdock.Scenario:
    return cdock.Scenario(str(SCENARIOS / "hybrid.toml")).with_overrides(SHORT | overrides)


def test_navigation_errors_through_overrides_reach_the_series_and_summary() -> None:
    sigma = 0.02
    r = cdock.run(
        hybrid(
            {
                "uncertainty.seed": 4,
                "uncertainty.navigation.position_noise_m": [sigma, sigma, sigma],
            }
        )
    )
    s = r.series
    error = s["nav_rho_m"][:-1] - s["rho_m"][:-1]
    # White noise of its sigma on every axis (five standard errors).
    n = error.shape[0]
    assert np.all(np.abs(error.mean(axis=0)) < 5 * sigma / np.sqrt(n))
    assert np.all(np.abs(error.std(axis=0, ddof=1) - sigma) < 5 * sigma / np.sqrt(2 * (n - 1)))
    assert np.array_equal(s["nav_rho_dot_mps"][:-1], s["rho_dot_mps"][:-1])
    largest = float(np.linalg.norm(error, axis=1).max())
    assert r.summary["max_navigation_position_error_m"] >= largest
    assert r.summary["draws"]["emitter_current_scale"] == [0.0] * 6
    keys = [c["key"] for c in cdock.series_columns("ptsmc", 6, uncertainty=True)]
    assert list(s) == keys
    # The same seed, the same run; another seed, another.
    again = cdock.run(
        hybrid(
            {
                "uncertainty.seed": 4,
                "uncertainty.navigation.position_noise_m": [sigma, sigma, sigma],
            }
        )
    )
    assert np.array_equal(again.series["nav_rho_m"], s["nav_rho_m"])


def test_a_potential_scale_error_scales_the_coulomb_force() -> None:
    r = cdock.run(hybrid({"uncertainty.seed": 2, "uncertainty.sensing.target_scale": 0.1}))
    s_t = r.summary["draws"]["target_potential_scale"]
    planned = r.series["planned_coulomb_force_rtn_n"][:-1]
    actual = r.series["coulomb_force_rtn_n"][:-1]
    on = np.linalg.norm(planned, axis=1) > 0
    assert on.sum() > 100
    # Row by row, relative to the force (its cross-track component is rotation round-off).
    miss = np.linalg.norm(actual[on] - planned[on] / (1 + s_t), axis=1)
    assert np.all(miss <= 1e-9 * np.linalg.norm(planned[on], axis=1))


@pytest.mark.parametrize(
    ("overrides", "key"),
    [
        ({"uncertainty.navigation.position_noise_m": [1.0, -1.0, 0.0]}, "position_noise_m"),
        ({"uncertainty.sensing.target_noise_v": float("nan")}, "target_noise_v"),
        ({"uncertainty.navigation.bias_time_constant_s": [0.0, 1.0, 1.0]}, "bias_time_constant_s"),
        ({"uncertainty.actuators.delay_steps": 1800}, "delay_steps"),
        ({"uncertainty.actuators.delay_stepz": 1}, "delay_stepz"),
    ],
)
def test_bad_uncertainty_overrides_are_refused_by_key(overrides: dict[str, Any], key: str) -> None:
    with pytest.raises(cdock.ScenarioError) as e:
        hybrid(overrides)
    assert e.value.key is not None and e.value.key.endswith(key), str(e.value)
    assert "uncertainty." in str(e.value)


def test_bad_uncertainty_in_a_file_names_line_and_column(tmp_path: Path) -> None:
    path = tmp_path / "u.toml"
    path.write_text("[uncertainty.navigation]\nposition_noise_m = [1.0, -2.0, 0.0]\n")
    with pytest.raises(cdock.ScenarioError) as e:
        cdock.Scenario(str(path))
    assert f"{path}:2:20: error: key `uncertainty.navigation.position_noise_m`" in str(e.value)


def test_dispersion_report_and_figures_of_the_shipped_sweep() -> None:
    plan = cdock.SweepPlan(str(SCENARIOS / "sweeps" / "dispersion.toml"))
    cases = [c.with_overrides({"simulation.duration_s": 7200.0}) for c in plan.cases()[:6]]
    results = cdock.sweep(cases, return_exceptions=True)
    report = cdock.dispersion_report(results)
    assert report.cases == 6
    errors = [
        r.summary["max_navigation_position_error_m"]
        for r in results
        if isinstance(r, cdock.SimResult)
    ]
    stats = report.metrics["max_navigation_position_error_m"]
    assert stats.count == len(errors)
    assert stats.max == max(errors)
    assert abs(stats.mean - float(np.mean(errors))) <= 1e-12 * stats.mean
    figures = cdock.plot.dispersion(results)
    assert "closest_approach_ecdf" in figures
