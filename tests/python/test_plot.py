"""cdock.plot draws the CLI's figures from a real run (Agg backend): the expected axes,
labels and lines; generic over the series columns."""

from __future__ import annotations

from pathlib import Path

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

from matplotlib.figure import Figure

import cdock
import cdock.plot


@pytest.fixture(scope="module")
def run() -> cdock.SimResult:
    return cdock.run(
        cdock.Scenario.from_file(Path(__file__).parents[2] / "scenarios/per_axis.toml")
    )


@pytest.fixture(scope="module")
def saturating() -> cdock.SimResult:
    """Thrusters only with T1 = T2 = 10 h: the command hits the limit (and the guarantee
    is void), so the acceleration figure draws the limit."""
    s = cdock.Scenario.from_toml(
        '[actuator]\nlimit = "thrusters"\n[actuator.thrusters]\nchaser_voltage_v = 0.0\n'
        "[simulation]\nduration_s = 7200.0\n"
    )
    return cdock.run(s)


def labels(ax: object) -> list[str]:
    return [str(line.get_label()) for line in ax.get_lines()]  # type: ignore[attr-defined]


def test_trajectory_has_two_equal_aspect_views(run: cdock.SimResult) -> None:
    fig = cdock.plot.trajectory(run)
    assert isinstance(fig, Figure)
    assert len(fig.axes) == 2
    left, right = fig.axes
    assert left.get_xlabel() == "along-track T (m)" and left.get_ylabel() == "radial R (m)"
    assert right.get_ylabel() == "normal N (m)"
    for ax in fig.axes:
        assert labels(ax) == ["chaser trajectory", "start", "docking point"]
        assert ax.get_aspect() == 1.0
        assert len(ax.patches) == 1  # the target sphere
        path = np.asarray(ax.get_lines()[0].get_xydata())
        assert len(path) == run.series["t_s"].shape[0]
    dock = np.asarray(left.get_lines()[2].get_xydata())[0]
    assert list(dock) == [-2.5, 0.0]
    assert "per_axis: trajectory" in fig.get_suptitle()


def test_error_has_the_log_axis_tolerance_guarantee_and_docking_lines(run: cdock.SimResult) -> None:
    fig = cdock.plot.error(run)
    (ax,) = fig.axes
    assert ax.get_yscale() == "log"
    assert ax.get_xlabel() == "time (h)"
    names = labels(ax)
    assert names[0] == "|rho - rho_dock|"
    assert "position tolerance 0.05 m" in names
    assert "T1 + T2 = 20 h (guarantee held)" in names
    assert any(n.startswith("docked at 8.84 h") for n in names)
    assert len(ax.get_lines()) == 4
    assert ax.get_legend() is not None


def test_mass_marks_each_separation(run: cdock.SimResult) -> None:
    fig = cdock.plot.mass(run)
    (ax,) = fig.axes
    assert ax.get_ylabel() == "chaser mass (kg)"
    assert len(ax.get_lines()) == 1 + 3  # the mass steps and three separation lines
    assert [t.get_text() for t in ax.texts] == [
        "sep. 1 -> 140.0 kg",
        "sep. 2 -> 130.0 kg",
        "sep. 3 -> 120.0 kg",
    ]


def test_acceleration_has_one_panel_per_axis_and_the_limit_when_near(
    run: cdock.SimResult, saturating: cdock.SimResult
) -> None:
    fig = cdock.plot.acceleration(run)
    assert len(fig.axes) == 3
    assert [ax.get_ylabel() for ax in fig.axes] == [
        "radial R (nm/s²)",
        "transverse T (nm/s²)",
        "normal N (nm/s²)",
    ]
    # The per-axis demo's transverse command starts at 76 % of the limit: drawn there only.
    assert [len(ax.get_lines()) for ax in fig.axes] == [2, 4, 3]
    assert labels(fig.axes[2])[:2] == ["demand (unsaturated)", "command (after the limit)"]
    assert fig.axes[2].get_legend() is not None
    sat = cdock.plot.acceleration(saturating)
    assert saturating.summary["saturated_fraction"] > 0.5
    assert any("limit +-F_max/m" in labels(ax) for ax in sat.axes)


def test_drawing_into_given_axes_and_the_generic_series_figure(run: cdock.SimResult) -> None:
    fig = Figure()
    ax = fig.add_subplot()
    assert cdock.plot.error(run, ax) is fig
    assert cdock.plot.mass(run, fig) is fig  # a Figure: its first Axes
    panels = Figure().subplots(1, 2)
    assert cdock.plot.trajectory(run, list(panels)).axes == list(panels)
    with pytest.raises(TypeError, match="needs 3 Axes"):
        cdock.plot.acceleration(run, ax)
    sigma = cdock.plot.time_series(run, "sigma")
    assert len(sigma.axes) == 3
    assert sigma.axes[0].get_ylabel() == "sigma radial R (1/s, target LVLH)"
    xi = cdock.plot.time_series(run, "xi", log=True)
    assert len(xi.axes) == 6 and xi.axes[0].get_yscale() == "log"
    assert xi.axes[5].get_ylabel().startswith("xi_5 (")
    one = cdock.plot.time_series(run, "dock_error_m")
    assert len(one.axes) == 1 and one.axes[0].get_ylabel() == "dock_error_m (m)"
    with pytest.raises(ValueError, match="no 'voltage_v' series"):
        cdock.plot.time_series(run, "voltage_v")


def test_all_figures_skip_what_the_result_lacks(run: cdock.SimResult, tmp_path: Path) -> None:
    figures = cdock.plot.all_figures(run)
    # The per-axis demo's actuation is not allocated: the allocation figures are skipped.
    assert (
        list(figures)
        == list(cdock.plot.FIGURES)[:4]
        == [
            "trajectory",
            "error",
            "mass",
            "acceleration",
        ]
    )
    written = cdock.plot.save_all(run, tmp_path / "figs", formats=("png", "svg"), dpi=40)
    assert len(written) == 8 and all(p.stat().st_size > 1000 for p in written)
    assert (tmp_path / "figs" / "error.svg").read_text().startswith("<?xml")
    partial = cdock.SimResult(
        {k: run.series[k] for k in ("t_s", "mass_kg", "dock_error_m")}, run.summary
    )
    assert list(cdock.plot.all_figures(partial)) == ["error", "mass"]
    empty = cdock.sweep([cdock.Scenario.from_toml("[simulation]\nduration_s = 60.0\n")])[0]
    assert cdock.plot.all_figures(empty) == {}
    with pytest.raises(ValueError, match="keep_series"):
        cdock.plot.error(empty)
