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
:func:`plasma`     runs in a plasma: commanded against actual potentials (kV), the plasma
                   current on each craft, and the target gun's needed and emitted current
                   with the chaser's gun current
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

The figures of ``cdock sweep --plot``, from the list :func:`cdock.sweep` returns (one
result per case, in case order; exceptions are failed cases; no series needed):

================================  ==========================================================
function                          shows
================================  ==========================================================
:func:`docking_time_histogram`    docking time of the docked cases (s, min or h)
:func:`propellant_histogram`      propellant of the docked cases (mg)
:func:`docking_time_vs_propellant`  each completed case's end time against its propellant,
                                  coloured by outcome
:func:`closest_approach_ecdf`     empirical distribution of the closest approach (m) with
                                  the contact distance ``R_t + R_c`` marked
:func:`saturated_fraction_per_case`  saturated fraction (%) per case, coloured by the
                                  guarantee's verdict
:func:`dispersion`                all five as a dict by name (those with data)
================================  ==========================================================

Histograms have :func:`bins_for` bins (``ceil(sqrt(n))``, at most 50), as the CLI's.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

try:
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

from cdock._plot_allocation import _direction_label as _direction_label
from cdock._plot_allocation import _first_below as _first_below
from cdock._plot_allocation import _thruster_grid as _thruster_grid
from cdock._plot_allocation import (
    currents,
    forces,
    voltages,
)
from cdock._plot_base import (
    _AXES_RTN,
    _BLUE,
    _GREEN,
    _GREY,
    _ORANGE,
    _RED,
    _AxLike,
    _column,
    _guarantee_text,
    _many_axes,
    _one_axes,
    _si_prefix,
    _time,
    _title,
)
from cdock._plot_dispersion import (
    DISPERSION_FIGURES,
    bins_for,
    closest_approach_ecdf,
    dispersion,
    docking_time_histogram,
    docking_time_vs_propellant,
    propellant_histogram,
    saturated_fraction_per_case,
)
from cdock._plot_plasma import plasma

__all__ = [
    "DISPERSION_FIGURES",
    "FIGURES",
    "FigureSpec",
    "acceleration",
    "all_figures",
    "bins_for",
    "closest_approach_ecdf",
    "currents",
    "dispersion",
    "docking_time_histogram",
    "docking_time_vs_propellant",
    "error",
    "forces",
    "mass",
    "plasma",
    "propellant_histogram",
    "saturated_fraction_per_case",
    "save_all",
    "time_series",
    "trajectory",
    "voltages",
]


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


class FigureSpec(NamedTuple):
    """A figure: the function drawing it and the series columns it needs."""

    draw: Callable[[SimResult], Figure]
    needs: tuple[str, ...]


#: Every figure of ``cdock plot`` by file stem, with the columns it needs (a figure whose
#: columns a result lacks is skipped by :func:`all_figures`: the allocation figures
#: ``voltages``, ``currents`` and ``forces`` need the actuator columns of an allocated run,
#: ``plasma`` those of a run in a plasma).
FIGURES: dict[str, FigureSpec] = {
    "trajectory": FigureSpec(trajectory, ("rho_m",)),
    "error": FigureSpec(error, ("t_s", "dock_error_m")),
    "mass": FigureSpec(mass, ("t_s", "mass_kg")),
    "acceleration": FigureSpec(acceleration, ("t_s", "u_rtn_mps2", "demand_rtn_mps2", "mass_kg")),
    "voltages": FigureSpec(voltages, ("t_s", "rho_m", "potentials_v")),
    "currents": FigureSpec(currents, ("t_s", "thruster_currents_a", "gun_current_a")),
    "forces": FigureSpec(forces, ("t_s", "coulomb_force_rtn_n", "thrust_force_rtn_n")),
    "plasma": FigureSpec(
        plasma,
        (
            "t_s",
            "potentials_v",
            "actual_potentials_v",
            "environment_currents_a",
            "target_gun_currents_a",
            "gun_current_a",
        ),
    ),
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
