"""The plasma figure of :mod:`cdock.plot` (``plasma``); import it from :mod:`cdock.plot`."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from cdock._plot_allocation import _BESIDE
from cdock._plot_base import (
    _BLUE,
    _GREEN,
    _ORANGE,
    _RED,
    _AxLike,
    _column,
    _many_axes,
    _si_prefix,
    _time,
    _title,
)

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from cdock._cdock import SimResult


def plasma(result: SimResult, ax: _AxLike = None) -> Figure:
    """Potentials and currents of an allocated run in a plasma (``[environment.plasma]``),
    in three panels.

    Top: the commanded ``V_c`` and ``V_t`` (kV, dashed) and the potentials the craft
    settled at (solid). Middle: the plasma and photoelectron current on each craft at its
    actual potential (positive raises it). Bottom: the current the target's gun needs to
    hold ``V_t`` (``-I_env(V_t)``; positive: electrons must leave), the current it emits,
    and the chaser's gun current. Currents share one SI prefix per panel (µA, mA, ...).

    Parameters
    ----------
    result : SimResult
        A run in a plasma, with the ``potentials_v``, ``actual_potentials_v``,
        ``environment_currents_a``, ``target_gun_currents_a`` and ``gun_current_a``
        series.
    ax : Figure or sequence of three Axes, optional
        Where to draw (default: a new Figure).

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ValueError
        The result lacks one of the columns (a run without a plasma has no
        ``actual_potentials_v``).
    """
    t, unit_s, unit = _time(result)
    x = t / unit_s
    commanded = _column(result, "potentials_v").astype(np.float64)
    actual = _column(result, "actual_potentials_v").astype(np.float64)
    env = _column(result, "environment_currents_a").astype(np.float64)
    target_gun = _column(result, "target_gun_currents_a").astype(np.float64)
    gun = _column(result, "gun_current_a").astype(np.float64)
    fig, axes = _many_axes(ax, 3, rows=True, sharex=True)
    fig.suptitle(_title(result, "potentials and currents in the plasma"))
    top, middle, bottom = axes

    for i, (name, color) in enumerate((("V_c chaser", _BLUE), ("V_t target", _ORANGE))):
        top.plot(x, actual[:, i] / 1e3, color=color, lw=2, label=f"{name}, actual")
        top.plot(x, commanded[:, i] / 1e3, color=color, ls="--", lw=1.5, label=f"{name}, commanded")
    top.set_ylabel("potential (kV)")

    def _scaled(*values: np.ndarray) -> tuple[float, str]:
        finite = np.concatenate([np.abs(v[np.isfinite(v)]) for v in values])
        return _si_prefix(float(finite.max()) if finite.size and finite.max() > 0 else 1.0)

    factor, prefix = _scaled(env)
    middle.plot(x, env[:, 0] * factor, color=_BLUE, lw=2, label="on the chaser")
    middle.plot(x, env[:, 1] * factor, color=_ORANGE, lw=2, label="on the target")
    middle.axhline(0.0, color="black", lw=0.8)
    middle.set_ylabel(f"environment current ({prefix}A)")

    factor, prefix = _scaled(target_gun, gun)
    bottom.plot(x, target_gun[:, 0] * factor, color=_RED, lw=2, label="target gun: needed")
    bottom.plot(
        x, target_gun[:, 1] * factor, color=_ORANGE, ls="--", lw=1.5, label="target gun: emitted"
    )
    bottom.plot(x, gun * factor, color=_GREEN, lw=1.5, label="chaser gun")
    bottom.axhline(0.0, color="black", lw=0.8)
    bottom.set_ylabel(f"gun current ({prefix}A)")
    bottom.set_xlabel(f"time ({unit})")
    for a in axes:
        a.grid(True, alpha=0.3)
        a.legend(**_BESIDE)
    return fig
