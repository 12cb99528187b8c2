"""The allocation figures of :mod:`cdock.plot` (``voltages``, ``currents``, ``forces``);
import them from :mod:`cdock.plot`."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt
from matplotlib.figure import Figure

if TYPE_CHECKING:
    from cdock._cdock import SimResult

from cdock._plot_base import (
    _AXES_RTN,
    _BLUE,
    _F64,
    _GREEN,
    _ORANGE,
    _RED,
    _AxLike,
    _column,
    _many_axes,
    _new_figure,
    _si_prefix,
    _time,
    _title,
)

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
