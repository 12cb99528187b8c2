"""Figures of a run with matplotlib (optional extra ``plot``: ``pip install "cdock[plot]"``).

The figures ``cdock plot`` draws, from a :class:`cdock.SimResult` instead of a results
folder:

=================  ==========================================================================
function           shows
=================  ==========================================================================
:func:`trajectory`  the chaser's path in the target LVLH frame, in-plane (T, R) and
                   out-of-plane (T, N), equal scales, with the start, the docking point and
                   the target sphere
:func:`error`      distance to the docking point on a log axis, with the position tolerance,
                   the ``T1 + T2`` line (and the guarantee's status) and the docking time
:func:`mass`       chaser mass with the stage separations marked
:func:`acceleration`  commanded acceleration and unsaturated demand per chaser RTN axis, with
                   the limit ``+-F_max/m(t)`` when the command comes near it
:func:`voltages`   allocated runs: chaser and target potentials (kV) with their limits, and
                   ``|V_t - V_c|`` (V, log scale) with the arcing limit and the safe
                   difference; the time the centre distance falls below the final distance
:func:`currents`   allocated runs: ``I+``, ``I-`` and ``I_max`` of each thruster (mA, one
                   panel each, titled with its direction), and the gun current with its maximum
:func:`forces`     allocated runs: Coulomb force against thrust per chaser RTN axis, and their
                   norms with the Coulomb share of ``∫|F| dt``
:func:`time_series`  any series column against time, one panel per component (residuals,
                   mass flow, ...)
=================  ==========================================================================

Each takes the result and an optional ``ax`` (an Axes; a Figure or a list of Axes for the
multi-panel figures) and returns the :class:`matplotlib.figure.Figure`. Without ``ax`` a new
Figure is made without pyplot (no global state; Jupyter still displays it); pass
``plt.figure()`` or ``plt.gca()`` to draw into an interactive window. :data:`FIGURES` lists
every figure with the series columns it needs; :func:`all_figures` draws those the result
has and :func:`save_all` writes them to files (the allocation figures only for allocated
runs, whose limits they take from ``summary["actuation"]``; their legends stand to the right
of the panels). Units: time in h, min or s (chosen from the run's length), everything else
SI with a prefix where it helps (µm/s², µN; potentials in kV, currents in mA).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
import numpy.typing as npt

try:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from matplotlib.patches import Circle
except ImportError as _e:  # pragma: no cover - exercised only without matplotlib
    raise ImportError(
        'cdock.plot needs matplotlib, which is not installed: pip install "cdock[plot]" '
        "(or pip install matplotlib)"
    ) from _e

from cdock._cdock import series_columns
from cdock._frames import component_names

if TYPE_CHECKING:
    from cdock._cdock import SimResult

__all__ = [
    "FIGURES",
    "FigureSpec",
    "acceleration",
    "all_figures",
    "currents",
    "error",
    "forces",
    "mass",
    "save_all",
    "time_series",
    "trajectory",
    "voltages",
]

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


def _time(result: SimResult, extra_s: float = 0.0) -> tuple[_F64, float, str]:
    """Time column, the unit's length in s and its name: h for runs over 3 h, min over 3 min."""
    t = _column(result, "t_s").astype(np.float64)
    t_max = max(float(t[-1]) if t.size else 1.0, extra_s, 1.0)
    if t_max > 3 * 3600.0:
        return t, 3600.0, "h"
    if t_max > 180.0:
        return t, 60.0, "min"
    return t, 1.0, "s"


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


def trajectory(result: SimResult, ax: _AxLike = None) -> Figure:
    """The chaser's path in the target LVLH frame, in two views with equal scales.

    Left, in-plane: along-track T (V-bar) horizontally, radial R vertically; right,
    out-of-plane: T and normal N. Each view shows the path, the start, the docking point
    (``summary["docking_point_lvlh_m"]``) and the target sphere (``radius_target_m``),
    in metres.

    Parameters
    ----------
    result : SimResult
        A run with the ``rho_m`` series.
    ax : Figure or sequence of two Axes, optional
        Where to draw (default: a new Figure).

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ValueError
        The result has no ``rho_m`` series.
    """
    rho = _column(result, "rho_m")
    s = result.summary
    dock = np.asarray(s.get("docking_point_lvlh_m", [np.nan, np.nan, np.nan]), dtype=float)
    r_t = float(s.get("radius_target_m", 0.0) or 0.0)
    fig, axes = _many_axes(ax, 2, rows=False)
    fig.suptitle(_title(result, "trajectory in the target LVLH frame"))
    views = (
        (0, "radial R (m)", "in-plane: V-bar (T) and R-bar (R)"),
        (2, "normal N (m)", "out-of-plane: V-bar (T) and N"),
    )
    for i, (a, (col, ylabel, caption)) in enumerate(zip(axes, views, strict=True)):
        x, y = rho[:, 1], rho[:, col]
        if r_t > 0:
            a.add_patch(
                Circle(
                    (0.0, 0.0),
                    r_t,
                    color=_GREY,
                    alpha=0.5,
                    label=f"target sphere (R_t = {r_t:g} m)",
                )
            )
        a.plot(x, y, color=_BLUE, lw=2, label="chaser trajectory")
        if x.size:
            a.plot(x[:1], y[:1], "o", color=_GREEN, ms=9, label="start")
        a.plot([dock[1]], [dock[col]], "x", color=_RED, ms=12, mew=3, label="docking point")
        # One metre per metre on both axes: the geometry is not distorted.
        a.set_aspect("equal", adjustable="datalim")
        a.margins(0.05)
        a.set_xlabel("along-track T (m)")
        a.set_ylabel(ylabel)
        a.set_title(caption)
        a.grid(True, alpha=0.3)
        if i == 0:
            a.legend(loc="lower left")
    return fig


def error(result: SimResult, ax: _AxLike = None) -> Figure:
    """Distance to the docking point on a log axis (m), with the position tolerance, the
    ``T1 + T2`` line (labelled with the guarantee's status) and the docking time.

    Parameters
    ----------
    result : SimResult
        A run with the ``t_s`` and ``dock_error_m`` series.
    ax : Axes or Figure, optional
        Where to draw (default: a new Figure).

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ValueError
        The result lacks one of the columns.
    """
    s = result.summary
    g = s.get("guarantee_time_s")
    t, unit_s, unit = _time(result, float(g) if g else 0.0)
    e = _column(result, "dock_error_m").astype(np.float64)
    tol = float(s.get("position_tolerance_m", 0.05) or 0.05)
    fig, a = _one_axes(ax)
    floor = max(min(float(np.min(e)) if e.size else tol, tol), 1e-9) / 3.0
    a.semilogy(t / unit_s, np.maximum(e, floor), color=_BLUE, lw=2, label="|rho - rho_dock|")
    a.axhline(tol, color=_GREEN, ls="--", lw=1.5, label=f"position tolerance {tol:g} m")
    if g is not None:
        a.axvline(
            float(g) / unit_s,
            color=_RED,
            ls="--",
            lw=2,
            label=f"T1 + T2 = {float(g) / unit_s:g} {unit} ({_guarantee_text(s)})",
        )
    td = s.get("docking_time_s")
    if td is not None:
        a.axvline(
            float(td) / unit_s,
            color="black",
            ls=":",
            lw=1.5,
            label=f"docked at {float(td) / unit_s:.2f} {unit}",
        )
    a.set_xlabel(f"time ({unit})")
    a.set_ylabel("distance to the docking point (m, log scale)")
    a.set_title(_title(result, "distance to the docking point"))
    a.grid(True, which="both", alpha=0.3)
    a.legend(loc="upper right")
    return fig


def mass(result: SimResult, ax: _AxLike = None) -> Figure:
    """Chaser mass (kg) as steps, with a dashed line and a label at each stage separation
    (``summary["separations"]``).

    Parameters
    ----------
    result : SimResult
        A run with the ``t_s`` and ``mass_kg`` series.
    ax : Axes or Figure, optional
        Where to draw (default: a new Figure).

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ValueError
        The result lacks one of the columns.
    """
    t, unit_s, unit = _time(result)
    m = _column(result, "mass_kg").astype(np.float64)
    fig, a = _one_axes(ax)
    a.step(t / unit_s, m, where="post", color=_BLUE, lw=2, label="chaser mass")
    seps = result.summary.get("separations") or []
    for k, sep in enumerate(seps):
        x = float(sep["t_s"]) / unit_s
        a.axvline(x, color=_ORANGE, ls="--", lw=1.5, label="stage separation" if k == 0 else None)
        a.annotate(
            f"sep. {sep['n']} -> {float(sep['mass_after_kg']):.1f} kg",
            (x, 1.0 - 0.04 * (1 + k % 2)),
            xycoords=("data", "axes fraction"),
            xytext=(4, 0),
            textcoords="offset points",
            color=_ORANGE,
        )
    if m.size:
        pad = max((float(m.max()) - float(m.min())) * 0.15, 1.0)
        a.set_ylim(float(m.min()) - pad, float(m.max()) + pad)
    a.set_xlabel(f"time ({unit})")
    a.set_ylabel("chaser mass (kg)")
    a.set_title(_title(result, "chaser mass and stage separations"))
    a.grid(True, alpha=0.3)
    a.legend(loc="lower left")
    return fig


def acceleration(result: SimResult, ax: _AxLike = None) -> Figure:
    """Commanded acceleration (after the actuator limit) and the controller's unsaturated
    demand per chaser RTN axis, one panel per axis, in m/s^2 with an SI prefix; the limit
    ``+-F_max/m(t)`` (``summary["force_max_n"]``) is drawn on an axis when the command
    comes within a factor 3 of it.

    Parameters
    ----------
    result : SimResult
        A run with the ``t_s``, ``u_rtn_mps2``, ``demand_rtn_mps2`` and ``mass_kg`` series.
    ax : Figure or sequence of three Axes, optional
        Where to draw (default: a new Figure).

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ValueError
        The result lacks one of the columns.
    """
    t, unit_s, unit = _time(result)
    u = _column(result, "u_rtn_mps2").astype(np.float64)
    d = _column(result, "demand_rtn_mps2").astype(np.float64)
    m = _column(result, "mass_kg").astype(np.float64)
    limit = result.summary.get("force_max_n")
    max_abs = float(max(np.max(np.abs(u), initial=0.0), np.max(np.abs(d), initial=0.0)))
    factor, prefix = _si_prefix(max(max_abs, 1e-30))
    fig, axes = _many_axes(ax, 3, rows=True, sharex=True)
    fig.suptitle(_title(result, "commanded acceleration per chaser RTN axis"))
    limit_drawn = False
    for i, a in enumerate(axes):
        a.plot(t / unit_s, d[:, i] * factor, color=_ORANGE, lw=4, label="demand (unsaturated)")
        a.plot(t / unit_s, u[:, i] * factor, color=_BLUE, lw=1.5, label="command (after the limit)")
        peak = float(np.max(np.abs(np.concatenate([u[:, i], d[:, i]])), initial=0.0)) * factor
        floor = 0.05 * max_abs * factor
        if limit is not None and m.size:
            a_lim = float(limit[i]) / m * factor
            if float(a_lim.max()) < 3.0 * max(peak, floor):
                a.plot(t / unit_s, a_lim, color=_RED, ls="--", lw=1.5, label="limit +-F_max/m")
                a.plot(t / unit_s, -a_lim, color=_RED, ls="--", lw=1.5)
                limit_drawn = True
        lo, hi = a.get_ylim()
        a.set_ylim(min(lo, -floor * 1.1), max(hi, floor * 1.1))
        a.set_ylabel(f"{_AXES_RTN[i]} ({prefix}m/s²)")
        a.grid(True, alpha=0.3)
    if limit_drawn and not any(line.get_label() == "limit +-F_max/m" for line in axes[2].lines):
        axes[2].plot([], [], color=_RED, ls="--", lw=1.5, label="limit +-F_max/m")
    axes[2].set_xlabel(f"time ({unit})")
    axes[2].legend(loc="upper right")
    return fig


def time_series(
    result: SimResult,
    key: str,
    ax: _AxLike = None,
    *,
    log: bool = False,
    title: str | None = None,
) -> Figure:
    """Any series column against time: one panel for a scalar column, one panel per
    component for a vector column (labelled R, T, N for 3-vectors, else ``key_0 ..``). The
    y label gives the column's unit from :func:`cdock.series_columns`: the figure for the
    columns without a figure of their own (``sigma``, ``charge_residual_a``, ...).

    Parameters
    ----------
    result : SimResult
        A run with the ``t_s`` and ``key`` series.
    key : str
        The series column (``"sigma"``, ``"rho_dot_mps"``, ...).
    ax : Axes, Figure or sequence of Axes, optional
        Where to draw: an Axes for a scalar column, a Figure or one Axes per component for
        a vector column (default: a new Figure).
    log : bool, optional
        Logarithmic y axis (of the absolute value).
    title : str, optional
        The figure's title (default: the column's description).

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ValueError
        The result lacks the column.
    """
    t, unit_s, unit = _time(result)
    values = _column(result, key).astype(np.float64)
    meta = {c["key"]: c for c in series_columns()}.get(key, {})
    what = str(meta.get("doc", key))
    y_unit = str(meta.get("unit", ""))
    columns = values.reshape(values.shape[0], -1) if values.ndim > 1 else values[:, None]
    k = columns.shape[1]
    if k == 1:
        fig, a1 = _one_axes(ax)
        axes = [a1]
        names = [key]
    else:
        fig, axes = _many_axes(ax, k, rows=True, sharex=True)
        names = [f"{key} {axis}" for axis in _AXES_RTN] if k == 3 else component_names(key, k)
    heading = title or _title(result, what)
    if k == 1:
        axes[0].set_title(heading)
    else:
        fig.suptitle(heading)
    for a, col, name in zip(axes, columns.T, names, strict=True):
        y = np.abs(col) if log else col
        (a.semilogy if log else a.plot)(t / unit_s, y, color=_BLUE, lw=1.5, label=name)
        a.set_ylabel(f"{name}" + (f" ({y_unit})" if y_unit else ""))
        a.grid(True, alpha=0.3)
    axes[-1].set_xlabel(f"time ({unit})")
    return fig


# ---- The allocation figures ----------------------------------------------------------------

_PURPLE = "tab:purple"
#: Legend beside its Axes, to the right (never over the data).
_BESIDE: dict[str, Any] = {"loc": "upper left", "bbox_to_anchor": (1.01, 1.0), "borderaxespad": 0.0}


def _first_below(t: _F64, d: _F64, limit: float) -> float | None:
    """The first time ``d`` falls below ``limit``, interpolated linearly between the record
    before and the first record below (the first time itself when ``d`` starts below);
    ``None`` if it never does."""
    below = np.flatnonzero(d < limit)
    if below.size == 0:
        return None
    k = int(below[0])
    if k == 0:
        return float(t[0])
    t0, t1, d0, d1 = float(t[k - 1]), float(t[k]), float(d[k - 1]), float(d[k])
    return t0 + (d0 - limit) / (d0 - d1) * (t1 - t0)


def _direction_label(direction: npt.ArrayLike) -> str:
    """A thrust direction in the chaser RTN frame as text: ``+R``, ``-T``, ... for an axis,
    else its components."""
    d = [float(x) for x in np.asarray(direction, dtype=np.float64).reshape(3)]
    for i, axis in enumerate("RTN"):
        others_zero = all(abs(d[j]) < 1e-9 for j in range(3) if j != i)
        if others_zero and abs(abs(d[i]) - 1.0) < 1e-9:
            return ("+" if d[i] > 0 else "-") + axis
    return "(" + ", ".join(f"{round(x, 2):g}" for x in d) + ") RTN"


def _thruster_grid(n: int) -> tuple[int, int]:
    """Columns and rows of the grid of ``n`` thruster panels."""
    cols = 1 if n <= 1 else 2 if n <= 8 else 3
    return cols, -(-max(n, 1) // cols)


def _integral(t: _F64, y: _F64) -> float:
    """Integral of ``y`` over ``t`` by the trapezoidal rule (0 for fewer than two points)."""
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(t)))


def _time_text(t_s: float, unit_s: float, unit: str) -> str:
    return f"{round(t_s / unit_s, 2):g} {unit}"


def _actuation(result: SimResult) -> dict[str, Any] | None:
    a = result.summary.get("actuation")
    return a if isinstance(a, dict) else None


def voltages(result: SimResult, ax: _AxLike = None) -> Figure:
    """Chaser and target potentials of an allocated run, in two panels.

    Top: ``V_c`` and ``V_t`` (kV) with the limits ``+-V_c,max`` and ``+-V_t,max``
    (``summary["actuation"]``, dashed). Bottom: ``|V_t - V_c|`` (V, log scale; values
    below 1 % of the arcing limit are drawn at that floor) with the arcing limit and the
    safe potential difference. Both mark the time the centre distance ``|rho|`` first falls
    below ``final_distance_m`` (interpolated between records), if it does.

    Parameters
    ----------
    result : SimResult
        An allocated run with the ``t_s``, ``rho_m`` and ``potentials_v`` series.
    ax : Figure or sequence of two Axes, optional
        Where to draw (default: a new Figure).

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ValueError
        The result lacks one of the columns (an ideal run has no ``potentials_v``).
    """
    t, unit_s, unit = _time(result)
    v = _column(result, "potentials_v").astype(np.float64)
    dist = np.linalg.norm(_column(result, "rho_m").astype(np.float64), axis=1)
    act = _actuation(result)
    fig, axes = _many_axes(ax, 2, rows=True, sharex=True)
    fig.suptitle(_title(result, "chaser and target potentials"))
    top, bottom = axes
    x = t / unit_s
    t_final = None
    final_label = None
    if act is not None:
        fd = float(act["final_distance_m"])
        t_final = _first_below(t, dist, fd)
        if t_final is not None:
            final_label = f"centre distance < {fd:g} m\nfrom {_time_text(t_final, unit_s, unit)}"

    # V_c wide under V_t narrow: both stay visible where they are equal (near contact).
    top.plot(x, v[:, 0] / 1e3, color=_BLUE, lw=5, label="V_c chaser")
    top.plot(x, v[:, 1] / 1e3, color=_ORANGE, lw=1.5, label="V_t target")
    if act is not None:
        c_max, t_max = float(act["chaser_voltage_limit_v"]), float(act["target_voltage_max_v"])
        for lim, color, ls, name in (
            (c_max, _BLUE, "--", "V_c,max"),
            (t_max, _ORANGE, ":", "V_t,max"),
        ):
            top.axhline(lim / 1e3, color=color, ls=ls, lw=1.5, label=f"±{name} = {lim / 1e3:g} kV")
            top.axhline(-lim / 1e3, color=color, ls=ls, lw=1.5)
    top.set_ylabel("potential (kV)")

    diff = np.abs(v[:, 1] - v[:, 0])
    positive = diff[diff > 0]
    if act is not None and float(act["arcing_limit_v"]) > 0:
        floor = float(act["arcing_limit_v"]) / 100.0
    elif positive.size:
        floor = float(positive.min()) / 3.0
    else:
        floor = 1.0
    bottom.semilogy(
        x,
        np.maximum(diff, floor),
        color=_PURPLE,
        lw=2,
        label=f"|V_t - V_c|\n(below {floor:g} V drawn at {floor:g} V)",
    )
    if act is not None:
        arc = float(act["arcing_limit_v"])
        safe = float(act["safe_potential_difference_v"])
        fd = float(act["final_distance_m"])
        bottom.axhline(arc, color=_RED, ls="--", lw=1.5, label=f"arcing limit {arc:g} V")
        safe_label = f"safe difference {safe:g} V\n(inside {fd:g} m)"
        if safe > floor:
            bottom.axhline(safe, color=_GREEN, ls="--", lw=1.5, label=safe_label)
        else:
            bottom.plot([], [], " ", label=safe_label)
        marks = max(arc, safe)
    else:
        marks = 0.0
    hi = float(positive.max()) if positive.size else floor
    bottom.set_ylim(floor, max(hi, marks, floor) * 3.0)
    bottom.set_ylabel("|V_t - V_c| (V, log scale)")
    bottom.set_xlabel(f"time ({unit})")
    for a in axes:
        if t_final is not None:
            a.axvline(t_final / unit_s, color="black", ls=":", lw=2, label=final_label)
        elif act is not None:
            fd = float(act["final_distance_m"])
            a.plot([], [], " ", label=f"centre distance stays\nabove {fd:g} m")
        a.grid(True, which="both", alpha=0.3)
        a.legend(**_BESIDE)
    return fig


def currents(result: SimResult, ax: _AxLike = None) -> Figure:
    """Emitter and gun currents of an allocated run (mA), one panel per thruster.

    Each thruster's panel is titled with its thrust direction in the chaser RTN frame
    (``+R``, ``-T``, ... or its components; ``summary["actuation"]
    ["thruster_directions_body"]``) and shows ``I+`` (solid), ``I-`` (dashed) and
    ``I_max`` (``thruster_current_max_a``), on the same scale in every panel; the panels
    stand in 2 columns (1 for one thruster, 3 from 9 thrusters). A last, full-width panel
    shows the gun current with its maximum ``gun_current_max_a`` (drawn if the current
    comes within a factor 3 of it, else named in the legend); a run without a gun has no
    gun panel.

    Parameters
    ----------
    result : SimResult
        An allocated run with the ``t_s``, ``thruster_currents_a`` (N, n, 2) and
        ``gun_current_a`` series.
    ax : Figure or sequence of Axes, optional
        Where to draw: a Figure (default: a new one), or ``n`` Axes (one per thruster)
        plus one for the gun if the run has a gun.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ValueError
        The result lacks one of the columns (an ideal run has no ``thruster_currents_a``).
    TypeError
        ``ax`` is a single Axes or the wrong number of Axes.
    """
    t, unit_s, unit = _time(result)
    x = t / unit_s
    i = _column(result, "thruster_currents_a").astype(np.float64) * 1e3
    gun = _column(result, "gun_current_a").astype(np.float64) * 1e3
    n = int(i.shape[1]) if i.ndim == 3 else 0
    act = _actuation(result) or {}
    directions = act.get("thruster_directions_body") or []
    i_max = [float(m) * 1e3 for m in act.get("thruster_current_max_a") or []]
    gun_max = act.get("gun_current_max_a")
    has_gun = not act or gun_max is not None
    cols, rows = _thruster_grid(n)
    count = n + int(has_gun)
    if ax is None or (isinstance(ax, Figure) and len(ax.axes) < count):
        fig = ax if isinstance(ax, Figure) else _new_figure()
        grid = fig.add_gridspec(rows + int(has_gun), cols)
        axes = [fig.add_subplot(grid[k // cols, k % cols]) for k in range(n)]
        if has_gun:
            axes.append(fig.add_subplot(grid[rows, :]))
        for a in axes[1:]:
            a.sharex(axes[0])
    else:
        fig, axes = _many_axes(ax, count, rows=True)
    what = "emitter currents per thruster" + (" and gun current" if has_gun else "")
    fig.suptitle(_title(result, what))
    peak = max(float(np.max(np.abs(i), initial=0.0)), max(i_max, default=0.0))
    y_top = peak * 1.12 if peak > 0 else 1.0
    same_max = len(set(i_max)) == 1
    for k in range(n):
        a = axes[k]
        name = _direction_label(directions[k]) if k < len(directions) else f"thruster {k + 1}"
        a.set_title(f"thruster {k + 1}: {name}" if k < len(directions) else name)
        a.plot(x, i[:, k, 0], color=_BLUE, lw=1.5, label="I+ emitter current")
        a.plot(x, i[:, k, 1], color=_ORANGE, ls="--", lw=1.5, label="I- emitter current")
        if k < len(i_max):
            lim_label = f"I_max = {i_max[k]:g} mA" if same_max else "I_max of each thruster"
            a.axhline(i_max[k], color=_RED, ls="--", lw=1.5, label=lim_label)
        a.set_ylim(-0.04 * y_top, y_top)
        a.set_ylabel("current (mA)")
        a.grid(True, alpha=0.3)
    if n:
        axes[min(cols, n) - 1].legend(
            title="panel titles: thrust direction\nin the chaser RTN frame", **_BESIDE
        )
    if has_gun:
        a = axes[n]
        a.set_title("charge gun")
        a.plot(x, gun, color=_GREEN, lw=1.5, label="I_gun gun current")
        g_peak = float(np.max(np.abs(gun), initial=0.0))
        if gun_max is not None:
            m = float(gun_max) * 1e3
            if g_peak > 0 and m < 3.0 * g_peak:
                a.axhline(m, color=_RED, ls="--", lw=1.5, label=f"I_gun,max = {m:g} mA")
            else:
                a.plot([], [], " ", label=f"I_gun,max = {m:g} mA\n(above the axis)")
            shown = m if g_peak > 0 and m < 3.0 * g_peak else 0.0
        else:
            shown = 0.0
        top = max(g_peak, shown)
        top = top * 1.12 if top > 0 else 1.0
        a.set_ylim(-0.04 * top, top)
        a.set_ylabel("current (mA)")
        a.grid(True, alpha=0.3)
        a.legend(**_BESIDE)
    bottom_row = [axes[n]] if has_gun else axes[max(n - cols, 0) : n]
    for a in bottom_row:
        a.set_xlabel(f"time ({unit})")
    return fig


def forces(result: SimResult, ax: _AxLike = None) -> Figure:
    """Coulomb force against thrust on the chaser of an allocated run.

    One panel per chaser RTN axis with the Coulomb force ``F_C`` and the thrust ``F_thr``
    (N with an SI prefix, e.g. µN; each axis spans at least +-5 % of the largest value),
    and a last panel with ``|F_C|``, ``|F_thr|`` and ``|F_C + F_thr|``, whose legend gives
    the Coulomb and thrust shares of ``∫|F| dt`` (trapezoidal rule): how much of the work
    the Coulomb force carries.

    Parameters
    ----------
    result : SimResult
        An allocated run with the ``t_s``, ``coulomb_force_rtn_n`` and
        ``thrust_force_rtn_n`` series.
    ax : Figure or sequence of four Axes, optional
        Where to draw (default: a new Figure).

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ValueError
        The result lacks one of the columns (an ideal run has no ``coulomb_force_rtn_n``).
    """
    t, unit_s, unit = _time(result)
    x = t / unit_s
    fc = _column(result, "coulomb_force_rtn_n").astype(np.float64)
    ft = _column(result, "thrust_force_rtn_n").astype(np.float64)
    nc, nt = np.linalg.norm(fc, axis=1), np.linalg.norm(ft, axis=1)
    total = np.linalg.norm(fc + ft, axis=1)
    max_abs = float(
        max(
            np.max(np.abs(fc), initial=0.0), np.max(np.abs(ft), initial=0.0), total.max(initial=0.0)
        )
    )
    factor, prefix = _si_prefix(max(max_abs, 1e-30))
    fig, axes = _many_axes(ax, 4, rows=True, sharex=True)
    fig.suptitle(_title(result, "Coulomb force and thrust on the chaser (chaser RTN)"))
    floor = 0.05 * max_abs * factor
    for k, a in enumerate(axes[:3]):
        a.plot(x, fc[:, k] * factor, color=_BLUE, lw=2.5, zorder=3, label="F_C Coulomb force")
        a.plot(x, ft[:, k] * factor, color=_ORANGE, lw=1.5, zorder=2, label="F_thr thrust")
        lo, hi = a.get_ylim()
        a.set_ylim(min(lo, -floor * 1.1), max(hi, floor * 1.1))
        a.set_ylabel(f"{_AXES_RTN[k]} ({prefix}N)")
        a.grid(True, alpha=0.3)
    axes[0].legend(**_BESIDE)
    a = axes[3]
    a.plot(x, nc * factor, color=_BLUE, lw=2.5, zorder=3, label="|F_C|")
    a.plot(x, nt * factor, color=_ORANGE, lw=1.5, zorder=2, label="|F_thr|")
    a.plot(x, total * factor, color="black", lw=0.8, zorder=4, label="|F_C + F_thr|")
    ic, it = _integral(t, nc), _integral(t, nt)
    if ic + it > 0:
        share = 100.0 * ic / (ic + it)
        a.plot(
            [],
            [],
            " ",
            label=f"share of ∫|F| dt:\nCoulomb {share:.0f} %, thrust {100 - share:.0f} %",
        )
    a.set_ylabel(f"norm ({prefix}N)")
    a.set_xlabel(f"time ({unit})")
    a.grid(True, alpha=0.3)
    a.legend(**_BESIDE)
    return fig


class FigureSpec(NamedTuple):
    """A figure: the function drawing it and the series columns it needs."""

    draw: Callable[[SimResult], Figure]
    needs: tuple[str, ...]


#: Every figure of ``cdock plot`` by file stem, with the columns it needs (a figure whose
#: columns a result lacks is skipped by :func:`all_figures`: the allocation figures
#: ``voltages``, ``currents`` and ``forces`` need the actuator columns of an allocated run).
FIGURES: dict[str, FigureSpec] = {
    "trajectory": FigureSpec(trajectory, ("rho_m",)),
    "error": FigureSpec(error, ("t_s", "dock_error_m")),
    "mass": FigureSpec(mass, ("t_s", "mass_kg")),
    "acceleration": FigureSpec(acceleration, ("t_s", "u_rtn_mps2", "demand_rtn_mps2", "mass_kg")),
    "voltages": FigureSpec(voltages, ("t_s", "rho_m", "potentials_v")),
    "currents": FigureSpec(currents, ("t_s", "thruster_currents_a", "gun_current_a")),
    "forces": FigureSpec(forces, ("t_s", "coulomb_force_rtn_n", "thrust_force_rtn_n")),
}


def all_figures(result: SimResult) -> dict[str, Figure]:
    """Every figure of :data:`FIGURES` whose columns the result has, by name."""
    have = {k for k, v in result.series.items() if np.asarray(v).shape[0] > 0}
    return {name: spec.draw(result) for name, spec in FIGURES.items() if set(spec.needs) <= have}


def save_all(
    result: SimResult,
    directory: str | Path,
    formats: Sequence[str] = ("png",),
    *,
    dpi: float = 100.0,
) -> list[Path]:
    """Draws :func:`all_figures` and writes each as ``directory/NAME.FORMAT`` (the folder is
    made if needed); returns the paths written."""
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    for name, fig in all_figures(result).items():
        for fmt in formats:
            path = out / f"{name}.{fmt}"
            fig.savefig(path, dpi=dpi)
            written.append(path)
    return written
