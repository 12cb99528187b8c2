"""cdock.plot's allocation figures (voltages, currents, forces) from real allocated runs
(Agg backend): panels, labels, lines, the limits of ``summary["actuation"]``, legends beside
the data; skipped for ideal runs; the same final-distance mark as the CLI's figure."""

from __future__ import annotations

import subprocess
from pathlib import Path

import matplotlib
import numpy as np
import numpy.typing as npt
import pytest

matplotlib.use("Agg")

from matplotlib.axes import Axes
from matplotlib.figure import Figure

import cdock
import cdock.plot
from cdock.plot import _direction_label, _first_below, _thruster_grid

#: The six-axis hybrid demo with allocation, 2500 s, with a final distance (49.5 m) that the
#: chaser, starting 50 m from the target's centre, crosses within the run.
ALLOCATED = (
    'name = "alloc"\n[actuator]\nlimit = "allocated"\n'
    "[allocation]\nfinal_distance_m = 49.5\n[simulation]\nduration_s = 2500.0\n"
)
#: Three thrusters in the orbital plane, no gun.
TRIANGLE = (
    'name = "tri"\n[actuator]\nlimit = "allocated"\n[actuator.thrusters]\n'
    "current_max_a = 4e-4\n"
    "directions_body = [[1, 0, 0], [-0.5, 0.8660254037844386, 0], "
    "[-0.5, -0.8660254037844386, 0]]\n"
    '[allocation.gun]\nkind = "none"\n[simulation]\nduration_s = 300.0\n'
)
SIX_AXIS = ["+R", "-R", "+T", "-T", "+N", "-N"]


@pytest.fixture(scope="module")
def alloc() -> cdock.SimResult:
    return cdock.run(cdock.Scenario.from_toml(ALLOCATED))


@pytest.fixture(scope="module")
def tri() -> cdock.SimResult:
    return cdock.run(cdock.Scenario.from_toml(TRIANGLE))


@pytest.fixture(scope="module")
def ideal() -> cdock.SimResult:
    return cdock.run(
        cdock.Scenario.from_toml('[actuator]\nlimit = "none"\n[simulation]\nduration_s = 600.0\n')
    )


def labels(ax: Axes) -> list[str]:
    """The labels of the lines that have one (matplotlib names the others ``_child<k>``)."""
    names = [str(line.get_label()) for line in ax.get_lines()]
    return [n for n in names if not n.startswith("_")]


def ydata(ax: Axes, k: int) -> npt.NDArray[np.float64]:
    """The y values of line ``k`` of ``ax``."""
    return np.asarray(ax.get_lines()[k].get_ydata(), dtype=np.float64)


def assert_legend_beside(fig: Figure, ax: Axes) -> None:
    """The Axes' legend stands wholly to the right of its plotting area (after the layout)."""
    legend = ax.get_legend()
    assert legend is not None
    fig.draw_without_rendering()
    assert legend.get_window_extent().x0 >= ax.get_window_extent().x1


def crossing(t: npt.NDArray[np.float64], d: npt.NDArray[np.float64], limit: float) -> float:
    """The first crossing of ``limit``, interpolated (written out again, as the test's own)."""
    k = next(i for i, x in enumerate(d) if x < limit)
    assert k > 0
    return float(t[k - 1] + (d[k - 1] - limit) / (d[k - 1] - d[k]) * (t[k] - t[k - 1]))


def test_helpers() -> None:
    t = np.array([0.0, 10.0, 20.0, 30.0])
    d = np.array([8.0, 6.0, 4.0, 3.0])
    assert _first_below(t, d, 5.0) == 15.0
    assert _first_below(t, d, 4.0) == 20.0
    assert _first_below(t, d, 9.0) == 0.0
    assert _first_below(t, d, 3.0) is None
    assert _first_below(t, np.array([6.0, 4.0, 7.0, 2.0]), 5.0) == 5.0
    assert [_direction_label(v) for v in np.eye(3)] == ["+R", "+T", "+N"]
    assert _direction_label([-0.0, -1.0, -0.0]) == "-T"
    s = 0.5**0.5
    assert _direction_label([s, s, 0.0]) == "(0.71, 0.71, 0) RTN"
    assert [_thruster_grid(n) for n in (1, 2, 6, 8, 9, 12)] == [
        (1, 1),
        (2, 1),
        (2, 3),
        (2, 4),
        (3, 3),
        (3, 4),
    ]


def test_voltages_has_potentials_limits_difference_and_the_final_distance(
    alloc: cdock.SimResult,
) -> None:
    fig = cdock.plot.voltages(alloc)
    assert isinstance(fig, Figure)
    assert fig.get_suptitle() == "alloc: chaser and target potentials"
    top, bottom = fig.axes
    assert top.get_ylabel() == "potential (kV)"
    assert bottom.get_ylabel() == "|V_t - V_c| (V, log scale)"
    assert bottom.get_yscale() == "log" and bottom.get_xlabel() == "time (min)"
    t = alloc.series["t_s"]
    x_cross = crossing(t, np.linalg.norm(alloc.series["rho_m"], axis=1), 49.5) / 60.0
    final = f"centre distance < 49.5 m\nfrom {round(x_cross, 2):g} min"
    assert labels(top) == [
        "V_c chaser",
        "V_t target",
        "±V_c,max = 20 kV",
        "±V_t,max = 20 kV",
        final,
    ]
    assert len(top.get_lines()) == 2 + 4 + 1  # each limit at + and -
    v_c = ydata(top, 0)
    np.testing.assert_allclose(v_c, alloc.series["potentials_v"][:, 0] / 1e3)
    limits = sorted(float(np.asarray(line.get_ydata())[0]) for line in top.get_lines()[2:6])
    assert limits == [-20.0, -20.0, 20.0, 20.0]
    assert labels(bottom) == [
        "|V_t - V_c|\n(below 1 V drawn at 1 V)",
        "arcing limit 100 V",
        "safe difference 0 V\n(inside 49.5 m)",
        final,
    ]
    for ax in fig.axes:
        mark = np.asarray(ax.get_lines()[-1].get_xdata())
        assert mark[0] == pytest.approx(x_cross, rel=1e-12)
        assert_legend_beside(fig, ax)
    diff = ydata(bottom, 0)
    assert diff.min() >= 1.0 and diff.max() > 1e4  # 40 kV apart at the start


def test_currents_has_a_panel_per_thruster_and_the_gun(alloc: cdock.SimResult) -> None:
    fig = cdock.plot.currents(alloc)
    assert fig.get_suptitle() == "alloc: emitter currents per thruster and gun current"
    axes = fig.axes
    assert len(axes) == 6 + 1
    assert [ax.get_title() for ax in axes] == [
        f"thruster {k + 1}: {d}" for k, d in enumerate(SIX_AXIS)
    ] + ["charge gun"]
    currents = alloc.series["thruster_currents_a"]
    for k, ax in enumerate(axes[:6]):
        assert labels(ax) == ["I+ emitter current", "I- emitter current", "I_max = 0.5 mA"]
        assert ax.get_ylabel() == "current (mA)"
        assert ax.get_ylim() == axes[0].get_ylim()  # one scale for every thruster
        np.testing.assert_allclose(ydata(ax, 0), currents[:, k, 0] * 1e3)
        np.testing.assert_allclose(ydata(ax, 1), currents[:, k, 1] * 1e3)
        assert ax.get_lines()[1].get_linestyle() == "--"
    assert axes[0].get_ylim()[1] > 0.5  # I_max is in view
    assert axes[1].get_legend() is not None and axes[0].get_legend() is None
    gun = axes[6]
    # The demo's gun peaks at 0.33 mA of 3 mA: the maximum is named, not drawn.
    assert labels(gun) == ["I_gun gun current", "I_gun,max = 3 mA\n(above the axis)"]
    assert gun.get_xlabel() == "time (min)"
    np.testing.assert_allclose(ydata(gun, 0), alloc.series["gun_current_a"] * 1e3)
    assert_legend_beside(fig, axes[1])
    assert_legend_beside(fig, gun)


def test_currents_follows_a_custom_layout_without_a_gun(tri: cdock.SimResult) -> None:
    fig = cdock.plot.currents(tri)
    assert fig.get_suptitle() == "tri: emitter currents per thruster"
    assert [ax.get_title() for ax in fig.axes] == [
        "thruster 1: +R",
        "thruster 2: (-0.5, 0.87, 0) RTN",
        "thruster 3: (-0.5, -0.87, 0) RTN",
    ]
    assert all(labels(ax)[2] == "I_max = 0.4 mA" for ax in fig.axes)
    # The bottom panel of each column carries the time label.
    assert [ax.get_xlabel() for ax in fig.axes] == ["", "time (min)", "time (min)"]
    panels = Figure().subplots(1, 3)
    assert cdock.plot.currents(tri, list(panels)).axes == list(panels)
    with pytest.raises(TypeError, match="needs 3 Axes"):
        cdock.plot.currents(tri, list(Figure().subplots(1, 4)))
    voltages = cdock.plot.voltages(tri)
    top, bottom = voltages.axes
    # Without a gun the chaser potential is limited to min V_th = 1.5 kV.
    assert "±V_c,max = 1.5 kV" in labels(top)
    assert labels(bottom)[-1] == "centre distance stays\nabove 5 m"


def test_forces_compares_coulomb_force_and_thrust(alloc: cdock.SimResult) -> None:
    fig = cdock.plot.forces(alloc)
    assert fig.get_suptitle() == "alloc: Coulomb force and thrust on the chaser (chaser RTN)"
    axes = fig.axes
    assert [ax.get_ylabel() for ax in axes] == [
        "radial R (µN)",
        "transverse T (µN)",
        "normal N (µN)",
        "norm (µN)",
    ]
    fc = alloc.series["coulomb_force_rtn_n"]
    ft = alloc.series["thrust_force_rtn_n"]
    for k, ax in enumerate(axes[:3]):
        assert labels(ax) == ["F_C Coulomb force", "F_thr thrust"]
        np.testing.assert_allclose(ydata(ax, 0), fc[:, k] * 1e6)
        np.testing.assert_allclose(ydata(ax, 1), ft[:, k] * 1e6)
    t = alloc.series["t_s"]
    nc, nt = np.linalg.norm(fc, axis=1), np.linalg.norm(ft, axis=1)
    ic = float(np.sum(np.diff(t) * (nc[1:] + nc[:-1]) / 2))
    it = float(np.sum(np.diff(t) * (nt[1:] + nt[:-1]) / 2))
    share = 100 * ic / (ic + it)
    assert 1 < share < 99  # both carry part of it
    assert labels(axes[3]) == [
        "|F_C|",
        "|F_thr|",
        "|F_C + F_thr|",
        f"share of ∫|F| dt:\nCoulomb {share:.0f} %, thrust {100 - share:.0f} %",
    ]
    np.testing.assert_allclose(ydata(axes[3], 2), np.linalg.norm(fc + ft, axis=1) * 1e6)
    assert axes[3].get_xlabel() == "time (min)"
    assert_legend_beside(fig, axes[0])
    assert_legend_beside(fig, axes[3])


def test_all_figures_and_save_all_include_them_for_allocated_runs_only(
    alloc: cdock.SimResult, ideal: cdock.SimResult, tmp_path: Path
) -> None:
    basic = ["trajectory", "error", "mass", "acceleration"]
    allocation = ["voltages", "currents", "forces"]
    assert list(cdock.plot.FIGURES) == [*basic, *allocation, "plasma"]
    assert list(cdock.plot.all_figures(ideal)) == basic
    # The plasma figure needs a run in a plasma (tests/python/test_plasma.py).
    assert list(cdock.plot.all_figures(alloc)) == [*basic, *allocation]
    for name in ("voltages", "currents", "forces"):
        assert name in cdock.plot.__all__
        assert set(cdock.plot.FIGURES[name].needs) <= set(alloc.series)
    with pytest.raises(ValueError, match="no 'potentials_v' series"):
        cdock.plot.voltages(ideal)
    with pytest.raises(ValueError, match="no 'thruster_currents_a' series"):
        cdock.plot.currents(ideal)
    with pytest.raises(ValueError, match="no 'coulomb_force_rtn_n' series"):
        cdock.plot.forces(ideal)
    written = cdock.plot.save_all(alloc, tmp_path / "figs", formats=("png", "svg"), dpi=40)
    names = {p.name for p in written}
    for name in ("voltages", "currents", "forces"):
        assert {f"{name}.png", f"{name}.svg"} <= names
        assert (tmp_path / "figs" / f"{name}.png").stat().st_size > 5000
    assert len(written) == 14
    ideal_written = cdock.plot.save_all(ideal, tmp_path / "ideal")
    assert sorted(p.stem for p in ideal_written) == sorted(basic)


def test_the_final_distance_mark_matches_the_cli_figure(
    alloc: cdock.SimResult, cdock_bin: Path, tmp_path: Path
) -> None:
    (tmp_path / "alloc.toml").write_text(ALLOCATED)
    subprocess.run(
        [str(cdock_bin), "run", "alloc.toml", "--out", "out", "--plot"],
        cwd=tmp_path,
        check=True,
        capture_output=True,
    )
    svg = (tmp_path / "out" / "voltages.svg").read_text()
    final = labels(cdock.plot.voltages(alloc).axes[0])[-1]
    for line in final.replace("<", "&lt;").split("\n"):
        assert line in svg, line
    currents = (tmp_path / "out" / "currents.svg").read_text()
    for ax in cdock.plot.currents(alloc).axes:
        assert ax.get_title() in currents
