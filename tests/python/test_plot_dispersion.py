"""cdock.plot's dispersion figures (Agg backend) draw the cases they are given: bar heights
against a brute-force count, scatter offsets and ECDF steps against the summaries, the
contact line against the scenarios' radii; what is drawn when nothing docks or runs."""

from __future__ import annotations

import math
from typing import Any

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

from matplotlib.axes import Axes
from matplotlib.collections import PathCollection
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

import cdock
import cdock.plot

#: Ideal actuation, T1 = T2 = 2 h: the 3000 s runs time out, the 20 000 s ones dock;
#: R_t = 1.5 m with R_c = 0.5 or 0.25 m. 2 x 2 x 2 = 8 cases.
SWEEP = """
[sweep]
name = "pydisp"
seed = 3
samples = 2

[scenario.controller.ptsmc]
t1_s = 7200.0
t2_s = 7200.0
[scenario.actuator]
limit = "none"
[scenario.geometry]
radius_target_m = 1.5

[[parameter]]
path = "simulation.duration_s"
values = [3000.0, 20000.0]

[[parameter]]
path = "geometry.radius_chaser_m"
values = [0.5, 0.25]

[[parameter]]
path = "chaser.offset_lvlh_m"
distribution = "normal"
mean = [0.0, -30.0, 0.0]
std = [1.0, 4.0, 1.0]
"""

_Results = list[cdock.SimResult | BaseException]


@pytest.fixture(scope="module")
def plan() -> cdock.SweepPlan:
    return cdock.SweepPlan.from_toml(SWEEP)


@pytest.fixture(scope="module")
def results(plan: cdock.SweepPlan) -> _Results:
    """The sweep's results, then a failed case (as ``return_exceptions=True`` gives it)."""
    out: _Results = list(cdock.sweep(plan.cases(), return_exceptions=True))
    out.append(RuntimeError("a failed case"))
    return out


def completed(results: _Results) -> list[tuple[int, dict[str, Any]]]:
    return [(i, r.summary) for i, r in enumerate(results) if isinstance(r, cdock.SimResult)]


def docked(results: _Results) -> list[dict[str, Any]]:
    return [s for _, s in completed(results) if s["outcome"] == "docked"]


def unit_of(t_max_s: float) -> float:
    """Seconds per unit of a time axis: h above 3 h, min above 3 min (written out)."""
    return 3600.0 if t_max_s > 10_800.0 else 60.0 if t_max_s > 180.0 else 1.0


def bars(ax: Axes) -> list[Rectangle]:
    return [p for p in ax.patches if isinstance(p, Rectangle)]


def legend_texts(ax: Axes) -> list[str]:
    legend = ax.get_legend()
    assert legend is not None
    return [t.get_text() for t in legend.get_texts()]


def assert_bars_count(ax: Axes, values: list[float]) -> None:
    """The bars are ceil(sqrt(n)) bins from min to max, each as high as the values in
    [left, left + width) (the last closed), counted one by one."""
    rects = bars(ax)
    assert len(rects) == min(math.ceil(math.sqrt(len(values))), 50)
    lo, hi = min(values), max(values)
    if lo == hi:
        lo, hi = lo - 0.5, hi + 0.5
    k = len(rects)
    edges = [lo + (hi - lo) * i / k for i in range(k)] + [hi]
    for i, r in enumerate(rects):
        # The patches' ends are the edges up to the rounding of matplotlib's transforms.
        tol = 1e-12 * max(1.0, abs(hi))
        assert r.get_x() == pytest.approx(edges[i], abs=tol)
        assert r.get_x() + r.get_width() == pytest.approx(edges[i + 1], abs=tol)
        left, right, last = edges[i], edges[i + 1], i == k - 1
        n = sum(1 for v in values if left <= v and (v < right or (last and v <= right)))
        assert r.get_height() == n, f"bin {i}"
    assert sum(r.get_height() for r in rects) == len(values)


def test_docking_time_histogram_counts_the_docked_cases(results: _Results) -> None:
    d = docked(results)
    assert 0 < len(d) < len(completed(results)), "some cases dock, some time out"
    fig = cdock.plot.docking_time_histogram(results)
    assert isinstance(fig, Figure)
    (ax,) = fig.axes
    t = [float(s["end_time_s"]) for s in d]
    tu = unit_of(max(t))
    assert_bars_count(ax, [x / tu for x in t])
    assert ax.get_xlabel() == f"docking time ({'h' if tu == 3600 else 'min'})"
    assert ax.get_title() == "pydisp: docking time of the docked cases"
    texts = legend_texts(ax)
    assert f"docked: {len(d)} of {len(results)} cases" in texts
    assert "not run: 1 failed" in texts
    timeouts = sum(s["outcome"] == "timeout" for _, s in completed(results))
    assert f"not docked: {timeouts} timeout" in texts
    # The counts above the bars.
    labels = [t.get_text() for t in ax.texts]
    assert sum(int(x) for x in labels if x) == len(d)


def test_propellant_histogram_of_ideal_actuation_is_one_bin_of_zeros(
    results: _Results,
) -> None:
    (ax,) = cdock.plot.propellant_histogram(results).axes
    p = [float(s["propellant_kg"]) * 1e6 for s in docked(results)]
    assert p == [0.0] * len(p)
    assert_bars_count(ax, p)
    assert ax.get_xlabel() == "propellant (mg)"
    assert any("every case used 0 mg" in t for t in legend_texts(ax))


def test_scatter_offsets_are_each_cases_propellant_and_end_time(results: _Results) -> None:
    (ax,) = cdock.plot.docking_time_vs_propellant(results).axes
    done = completed(results)
    tu = unit_of(max(float(s["end_time_s"]) for _, s in done))
    collections = [c for c in ax.collections if isinstance(c, PathCollection)]
    seen = 0
    for c in collections:
        outcome, count = str(c.get_label()).rsplit(" (", 1)
        mine = [s for _, s in done if s["outcome"] == outcome]
        assert int(count.rstrip(")")) == len(mine)
        want = [(float(s["propellant_kg"]) * 1e6, float(s["end_time_s"]) / tu) for s in mine]
        np.testing.assert_array_equal(c.get_offsets(), np.array(want))
        seen += len(mine)
    assert seen == len(done)
    assert {str(c.get_label()).split(" (")[0] for c in collections} == {"docked", "timeout"}


def test_ecdf_steps_by_one_over_n_to_one_with_the_contact_lines(
    results: _Results, plan: cdock.SweepPlan
) -> None:
    (ax,) = cdock.plot.closest_approach_ecdf(results).axes
    done = completed(results)
    n = len(done)
    line = ax.get_lines()[0]
    x = np.asarray(line.get_xdata(), dtype=float)
    y = np.asarray(line.get_ydata(), dtype=float)
    assert y[0] == 0.0 and y[-1] == 1.0
    np.testing.assert_allclose(np.diff(y[:-1]), 1.0 / n, rtol=1e-12)
    np.testing.assert_array_equal(x[1:-1], np.sort([float(s["min_distance_m"]) for _, s in done]))
    # R_t + R_c from each case's scenario (not from the summaries): 1.75 m and 2 m.
    contacts = sorted(
        {
            plan.case(i).get("geometry.radius_target_m")
            + plan.case(i).get("geometry.radius_chaser_m")
            for i, _ in done
        }
    )
    assert contacts == [1.75, 2.0]
    vlines = [ln for ln in ax.get_lines()[1:] if ln.get_color() == "tab:red"]
    assert [np.asarray(ln.get_xdata()).tolist() for ln in vlines] == [[c, c] for c in contacts]
    assert "contact R_t + R_c of the cases: 1.75 m, 2 m" in legend_texts(ax)
    assert f"empirical distribution ({n} completed cases, steps of 1/{n})" in legend_texts(ax)


def synthetic(
    outcome: str, guarantee: str, sat: float, *, t: float = 5000.0, p: float = 2e-6
) -> cdock.SimResult:
    return cdock.SimResult(
        {},
        {
            "outcome": outcome,
            "guarantee": guarantee,
            "end_time_s": t,
            "propellant_kg": p,
            "min_distance_m": 2.6 if outcome == "docked" else 2.0,
            "saturated_fraction": sat,
            "radius_target_m": 1.0,
            "radius_chaser_m": 1.0,
            "scenario": {"name": "syn"},
        },
    )


def test_saturated_fraction_per_case_is_coloured_by_verdict() -> None:
    results: _Results = [
        synthetic("docked", "held", 0.0),
        synthetic("docked", "void_saturated", 0.125, p=3e-6),
        ValueError("failed"),
        synthetic("collision", "void_saturated", 0.25, t=900.0),
        synthetic("timeout", "missed", 0.0),
        synthetic("arcing", "held", 0.0),
    ]
    (ax,) = cdock.plot.saturated_fraction_per_case(results).axes
    by_label = {str(c.get_label()): c for c in ax.collections if isinstance(c, PathCollection)}
    assert set(by_label) == {
        "guarantee held (2 cases)",
        "guarantee void: saturated (2 cases)",
        "guarantee missed (1 case)",
        "not run: failed (1 case)",
    }
    np.testing.assert_array_equal(
        by_label["guarantee void: saturated (2 cases)"].get_offsets(), [[1, 12.5], [3, 25.0]]
    )
    np.testing.assert_array_equal(
        by_label["guarantee held (2 cases)"].get_offsets(), [[0, 0], [5, 0]]
    )
    np.testing.assert_array_equal(by_label["not run: failed (1 case)"].get_offsets(), [[2, 0]])
    assert "guarantee void (saturated > 0) in 2 of 5 completed cases" in legend_texts(ax)
    assert ax.get_xlim() == (-0.5, 5.5)

    (ax,) = cdock.plot.docking_time_vs_propellant(results).axes
    labels = {str(c.get_label()) for c in ax.collections}
    assert labels == {"docked (2)", "collision (1)", "timeout (1)", "arcing (1)"}
    assert ax.get_title() == "syn: time against propellant, by outcome"
    # One contact distance: one line, at R_t + R_c = 2 m.
    (ax,) = cdock.plot.closest_approach_ecdf(results, name="given").axes
    assert ax.get_title() == "given: distribution of the closest approach"
    (contact,) = [ln for ln in ax.get_lines() if ln.get_color() == "tab:red"]
    assert np.asarray(contact.get_xdata()).tolist() == [2.0, 2.0]
    assert "contact R_t + R_c = 2 m" in legend_texts(ax)


def test_dispersion_returns_the_figures_with_data() -> None:
    results: _Results = [synthetic("docked", "held", 0.0), synthetic("timeout", "undecided", 0.0)]
    figs = cdock.plot.dispersion(results)
    assert (
        list(figs)
        == list(cdock.plot.DISPERSION_FIGURES)
        == [
            "docking_time_histogram",
            "propellant_histogram",
            "docking_time_vs_propellant",
            "closest_approach_ecdf",
            "saturated_fraction_per_case",
        ]
    )
    assert all(isinstance(f, Figure) for f in figs.values())
    # Nothing docked: the histograms are left out (and refused when asked for).
    none_docked: _Results = [synthetic("timeout", "undecided", 0.0), RuntimeError("x")]
    assert list(cdock.plot.dispersion(none_docked)) == [
        "docking_time_vs_propellant",
        "closest_approach_ecdf",
        "saturated_fraction_per_case",
    ]
    with pytest.raises(ValueError, match="no case docked"):
        cdock.plot.docking_time_histogram(none_docked)
    # Nothing completed: no figure.
    failed: _Results = [RuntimeError("x"), RuntimeError("y")]
    assert cdock.plot.dispersion(failed) == {}
    with pytest.raises(ValueError, match=r"no case completed \(2 of 2 failed\)"):
        cdock.plot.closest_approach_ecdf(failed)
    with pytest.raises(TypeError, match=r"list of cdock\.SimResult"):
        cdock.plot.dispersion(synthetic("docked", "held", 0.0))  # type: ignore[arg-type]
    with pytest.raises(TypeError, match=r"results\[1\] must be a cdock\.SimResult"):
        cdock.plot.dispersion([synthetic("docked", "held", 0.0), 3])  # type: ignore[list-item]
    # Into a given Axes.
    fig = Figure()
    ax = fig.add_subplot()
    assert cdock.plot.docking_time_histogram(results, ax) is fig
    assert cdock.plot.bins_for(16) == 4 and cdock.plot.bins_for(17) == 5
    assert cdock.plot.bins_for(0) == 1 and cdock.plot.bins_for(10**6) == 50
