"""The helpers of :mod:`cdock.plot`'s figures: figure and axes set-up, columns, time units,
titles (private)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt
from matplotlib.axes import Axes
from matplotlib.figure import Figure

if TYPE_CHECKING:
    from cdock._cdock import SimResult


#: Size of a new figure, inches (the CLI's 1400 x 900 px at 100 dpi).
FIGSIZE = (14.0, 9.0)
_BLUE, _ORANGE, _GREEN, _RED, _GREY = "tab:blue", "tab:orange", "green", "tab:red", "0.6"
#: Axis names of 3-vector columns in target LVLH / chaser RTN.
_AXES_RTN = ("radial R", "transverse T", "normal N")

_F64 = npt.NDArray[np.float64]
_AxLike = Axes | Figure | Sequence[Axes] | None


def _column(result: SimResult, key: str) -> npt.NDArray[Any]:
    try:
        return np.asarray(result.series[key])
    except KeyError:
        have = ", ".join(result.series) or "none (a cdock.sweep result without keep_series?)"
        raise ValueError(f"the result has no {key!r} series (columns: {have})") from None


def _time_unit(t_max_s: float) -> tuple[float, str]:
    """The unit of a time axis up to ``t_max_s``: its length in s and its name (h over 3 h,
    min over 3 min, else s)."""
    if t_max_s > 3 * 3600.0:
        return 3600.0, "h"
    if t_max_s > 180.0:
        return 60.0, "min"
    return 1.0, "s"


def _time(result: SimResult, extra_s: float = 0.0) -> tuple[_F64, float, str]:
    """Time column, the unit's length in s and its name (:func:`_time_unit`)."""
    t = _column(result, "t_s").astype(np.float64)
    t_max = max(float(t[-1]) if t.size else 1.0, extra_s, 1.0)
    return (t, *_time_unit(t_max))


def _si_prefix(max_abs: float) -> tuple[float, str]:
    for factor, prefix in ((1.0, ""), (1e3, "m"), (1e6, "µ"), (1e9, "n"), (1e12, "p")):
        if max_abs * factor >= 1.0:
            return factor, prefix
    return 1e12, "p"


def _title(result: SimResult, what: str) -> str:
    scenario = result.summary.get("scenario")
    name = scenario.get("name") if isinstance(scenario, dict) else None
    return f"{name}: {what}" if name else what


def _guarantee_text(summary: dict[str, Any]) -> str:
    g = summary.get("guarantee")
    if g == "held":
        return "guarantee held"
    if g == "missed":
        return "guarantee missed"
    if g == "void_saturated":
        fraction = 100 * summary.get("saturated_fraction", 0.0)
        return f"guarantee void: saturated {fraction:.1f} % of steps"
    if g == "undecided":
        return "guarantee undecided (run ended before T1 + T2)"
    return "no guarantee"


def _new_figure() -> Figure:
    return Figure(figsize=FIGSIZE, layout="constrained")


def _one_axes(ax: _AxLike) -> tuple[Figure, Axes]:
    """The Axes to draw in: ``ax`` itself, the first Axes of a Figure (made if none)."""
    if isinstance(ax, Axes):
        parent = ax.get_figure()
        if not isinstance(parent, Figure):
            raise TypeError("ax is not in a Figure")
        return parent, ax
    if isinstance(ax, Figure):
        return ax, (ax.axes[0] if ax.axes else ax.add_subplot())
    if ax is None:
        fig = _new_figure()
        return fig, fig.add_subplot()
    raise TypeError(f"ax must be a matplotlib Axes or Figure, got {type(ax).__name__}")


def _many_axes(
    ax: _AxLike, n: int, *, rows: bool, sharex: bool = False
) -> tuple[Figure, list[Axes]]:
    """``n`` Axes to draw in: a Figure (given or new) split in ``n`` rows or columns, or a
    sequence of ``n`` Axes."""
    if ax is None or isinstance(ax, Figure):
        fig = ax if isinstance(ax, Figure) else _new_figure()
        if len(fig.axes) >= n:
            return fig, list(fig.axes[:n])
        shape = (n, 1) if rows else (1, n)
        made = fig.subplots(*shape, sharex=sharex, squeeze=False)
        return fig, list(made.ravel())
    if isinstance(ax, Axes):
        raise TypeError(f"this figure needs {n} Axes: pass a Figure or a list of {n} Axes")
    axes = list(ax)
    if len(axes) != n or not all(isinstance(a, Axes) for a in axes):
        raise TypeError(f"this figure needs {n} Axes, got {len(axes)}")
    parent = axes[0].get_figure()
    if not isinstance(parent, Figure):
        raise TypeError("the Axes are not in a Figure")
    return parent, axes
