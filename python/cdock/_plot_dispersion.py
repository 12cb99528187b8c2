"""The dispersion figures of :mod:`cdock.plot` (the figures of ``cdock sweep --plot``, from
what :func:`cdock.sweep` returns); import them from :mod:`cdock.plot`."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
from matplotlib.container import BarContainer
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from cdock._cdock import SimResult

from cdock._plot_base import _BLUE, _F64, _GREEN, _ORANGE, _RED, _AxLike, _one_axes, _time_unit

#: Most bins of a histogram (as ``cdock sweep --plot``).
MAX_BINS = 50
#: Most contact distances marked one by one; beyond, the smallest only.
_MAX_CONTACT_LINES = 4
_PURPLE = "tab:purple"
_NOT_RUN = "0.45"
#: Outcomes in legend order with their colours (``cases.csv``'s names).
_OUTCOMES = {
    "docked": _GREEN,
    "collision": _RED,
    "soft_contact": _PURPLE,
    "timeout": _ORANGE,
    "arcing": _BLUE,
    "stopped_saturated": "black",
}
#: Guarantee verdicts in legend order: (colour, words).
_VERDICTS = {
    "held": (_GREEN, "guarantee held"),
    "void_saturated": (_RED, "guarantee void: saturated"),
    "missed": (_ORANGE, "guarantee missed"),
    "undecided": (_PURPLE, "undecided: ended before T1 + T2"),
    "not_applicable": (_BLUE, "no guarantee: Lyapunov law"),
}
#: Legend beside its Axes, to the right (never over the data).
_BESIDE: dict[str, Any] = {"loc": "upper left", "bbox_to_anchor": (1.01, 1.0), "borderaxespad": 0.0}

_Results = Sequence["SimResult | BaseException"]


class _Case(NamedTuple):
    """A completed case as the figures draw it (SI units)."""

    case: int
    outcome: str
    guarantee: str
    end_time_s: float
    propellant_kg: float
    min_distance_m: float
    saturated_fraction: float
    contact_m: float | None


class _Cases(NamedTuple):
    name: str
    total: int
    completed: list[_Case]
    #: Indices of the results that are exceptions (failed cases).
    failed: list[int]

    def docked(self) -> list[_Case]:
        return [c for c in self.completed if c.outcome == "docked"]

    def title(self, what: str) -> str:
        return f"{self.name}: {what}" if self.name else what

    def contacts(self) -> list[float]:
        """The distinct ``R_t + R_c`` of the completed cases, m, ascending."""
        return sorted({c.contact_m for c in self.completed if c.contact_m is not None})


def _cases(results: _Results, name: str | None) -> _Cases:
    if isinstance(results, (str, bytes)) or not isinstance(results, Sequence):
        raise TypeError(
            "results must be a list of cdock.SimResult (what cdock.sweep returns), "
            f"got {type(results).__name__}"
        )
    completed: list[_Case] = []
    failed: list[int] = []
    found = ""
    for i, r in enumerate(results):
        if isinstance(r, BaseException):
            failed.append(i)
            continue
        s = getattr(r, "summary", None)
        if not isinstance(s, dict):
            raise TypeError(
                f"results[{i}] must be a cdock.SimResult or an exception, got {type(r).__name__}"
            )
        r_t, r_c = s.get("radius_target_m"), s.get("radius_chaser_m")
        completed.append(
            _Case(
                case=i,
                outcome=str(s.get("outcome")),
                guarantee=str(s.get("guarantee")),
                end_time_s=float(s["end_time_s"]),
                propellant_kg=float(s.get("propellant_kg", 0.0)),
                min_distance_m=float(s["min_distance_m"]),
                saturated_fraction=float(s["saturated_fraction"]),
                contact_m=float(r_t) + float(r_c) if r_t is not None and r_c is not None else None,
            )
        )
        scenario = s.get("scenario")
        if not found and isinstance(scenario, dict):
            found = str(scenario.get("name") or "")
    return _Cases(name if name is not None else found, len(results), completed, failed)


def _need(cases: _Cases, docked: bool) -> None:
    if not cases.completed:
        raise ValueError(
            f"no case completed ({len(cases.failed)} of {cases.total} failed): nothing to plot"
        )
    if docked and not cases.docked():
        raise ValueError("no case docked: the docking-time and propellant histograms need one")


def bins_for(n: int) -> int:
    """Bins of a histogram of ``n`` values: ``ceil(sqrt(n))``, 1 to :data:`MAX_BINS` (the
    rule of ``cdock sweep --plot``)."""
    return min(max(math.ceil(math.sqrt(n)), 1), MAX_BINS)


def _text_entry(ax: Axes, text: str) -> None:
    """A legend line of text only."""
    ax.plot([], [], " ", label=text)


def _breakdown(ax: Axes, cases: _Cases) -> None:
    others = [
        f"{n} {o}"
        for o in _OUTCOMES
        if o != "docked" and (n := sum(c.outcome == o for c in cases.completed))
    ]
    if others:
        _text_entry(ax, "not docked: " + ", ".join(others))
    if cases.failed:
        _text_entry(ax, f"not run: {len(cases.failed)} failed")


def _histogram(
    ax: _AxLike, cases: _Cases, values: _F64, x_label: str, unit: str, what: str
) -> tuple[Figure, Axes]:
    fig, a = _one_axes(ax)
    k = bins_for(values.size)
    counts, edges, bars = a.hist(
        values, bins=k, color=_BLUE, alpha=0.55, edgecolor=_BLUE, label="cases per bin"
    )
    if isinstance(bars, BarContainer):
        a.bar_label(bars, labels=[f"{int(c)}" if c else "" for c in counts])
    _text_entry(a, f"docked: {values.size} of {cases.total} cases")
    _text_entry(a, f"{k} bins of {edges[1] - edges[0]:.4g} {unit}")
    _breakdown(a, cases)
    a.set_xlabel(x_label)
    a.set_ylabel("cases")
    a.yaxis.set_major_locator(MaxNLocator(integer=True))
    a.set_title(cases.title(what))
    a.grid(True, alpha=0.3)
    return fig, a


def docking_time_histogram(
    results: _Results, ax: _AxLike = None, *, name: str | None = None
) -> Figure:
    """Histogram of the docking time of the docked cases, in s, min or h (chosen from the
    longest), each bar labelled with its count.

    Parameters
    ----------
    results : list of SimResult (or exceptions)
        What :func:`cdock.sweep` returns (with ``return_exceptions=True``, an exception
        is a failed case); the series are not needed.
    ax : Axes or Figure, optional
        Where to draw (default: a new Figure).
    name : str, optional
        The title's name (default: the scenario name of the first completed case).

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ValueError
        No case docked.
    TypeError
        ``results`` is not a list of results.

    Notes
    -----
    ``ceil(sqrt(n))`` bins (at most :data:`MAX_BINS`) of equal width from the smallest to
    the largest value, as ``cdock sweep --plot``.
    """
    cases = _cases(results, name)
    _need(cases, docked=True)
    t = np.array([c.end_time_s for c in cases.docked()], dtype=np.float64)
    unit_s, unit = _time_unit(max(float(t.max()), 1.0))
    fig, a = _histogram(
        ax, cases, t / unit_s, f"docking time ({unit})", unit, "docking time of the docked cases"
    )
    a.legend(**_BESIDE)
    return fig


def propellant_histogram(
    results: _Results, ax: _AxLike = None, *, name: str | None = None
) -> Figure:
    """Histogram of the propellant used by the docked cases, mg (0 for ideal actuation,
    which models none). Parameters, returns and bins as :func:`docking_time_histogram`."""
    cases = _cases(results, name)
    _need(cases, docked=True)
    p = np.array([c.propellant_kg * 1e6 for c in cases.docked()], dtype=np.float64)
    fig, a = _histogram(ax, cases, p, "propellant (mg)", "mg", "propellant of the docked cases")
    if float(p.max()) == 0.0:
        _text_entry(a, "every case used 0 mg: ideal actuation models no propellant")
    a.legend(**_BESIDE)
    return fig


def docking_time_vs_propellant(
    results: _Results, ax: _AxLike = None, *, name: str | None = None
) -> Figure:
    """The time of each completed case's end (docking, contact, stop or the end of the run;
    s, min or h) against its propellant (mg), one dot per case coloured by outcome
    (docked, collision, soft contact, timeout, arcing, stopped saturated), with the count
    of each in the legend.

    Parameters, returns: as :func:`docking_time_histogram`; raises ``ValueError`` when no
    case completed.
    """
    cases = _cases(results, name)
    _need(cases, docked=False)
    fig, a = _one_axes(ax)
    t_max = max(max(c.end_time_s for c in cases.completed), 1.0)
    unit_s, unit = _time_unit(t_max)
    for outcome, colour in _OUTCOMES.items():
        mine = [c for c in cases.completed if c.outcome == outcome]
        if mine:
            a.scatter(
                [c.propellant_kg * 1e6 for c in mine],
                [c.end_time_s / unit_s for c in mine],
                color=colour,
                alpha=0.8,
                s=30,
                label=f"{outcome} ({len(mine)})",
            )
    _text_entry(a, "one dot per completed case")
    if cases.failed:
        _text_entry(a, f"not run: {len(cases.failed)} failed")
    a.set_xlabel("propellant (mg)")
    a.set_ylabel(f"time of the end ({unit})")
    a.set_title(cases.title("time against propellant, by outcome"))
    a.grid(True, alpha=0.3)
    a.legend(**_BESIDE)
    return fig


def closest_approach_ecdf(
    results: _Results, ax: _AxLike = None, *, name: str | None = None
) -> Figure:
    """The empirical distribution function of the closest approach between the centres
    (``summary["min_distance_m"]``, m) of the completed cases: the fraction of them at or
    below each distance, a step of ``1/N`` at each case, from 0 to 1. The contact distance
    ``R_t + R_c`` (``radius_target_m + radius_chaser_m`` of each summary) is a dashed
    vertical line: each distinct value up to four, else the smallest (the legend says
    which).

    Parameters, returns: as :func:`docking_time_histogram`; raises ``ValueError`` when no
    case completed.
    """
    cases = _cases(results, name)
    _need(cases, docked=False)
    fig, a = _one_axes(ax)
    x = np.sort(np.array([c.min_distance_m for c in cases.completed], dtype=np.float64))
    n = x.size
    contacts = cases.contacts()
    marked = contacts if len(contacts) <= _MAX_CONTACT_LINES else contacts[:1]
    lo = min([float(x[0]), *marked])
    hi = max([float(x[-1]), *marked])
    pad = 0.05 * (hi - lo) if hi > lo else 0.5
    xs = np.concatenate([[lo - pad], x, [hi + pad]])
    ys = np.concatenate([[0.0], np.arange(1, n + 1) / n, [1.0]])
    a.step(
        xs,
        ys,
        where="post",
        color=_BLUE,
        lw=2.5,
        label=f"empirical distribution ({n} completed cases, steps of 1/{n})",
    )
    if not contacts:
        _text_entry(a, "contact R_t + R_c unknown")
    for i, c in enumerate(marked):
        if len(contacts) == 1:
            label = f"contact R_t + R_c = {c:g} m"
        elif len(marked) == len(contacts):
            label = "contact R_t + R_c of the cases: " + ", ".join(f"{v:g} m" for v in contacts)
        else:
            label = (
                f"contact R_t + R_c: the smallest, {c:g} m "
                f"(of {len(contacts)} values up to {contacts[-1]:g} m)"
            )
        a.axvline(c, color=_RED, ls="--", lw=1.5, label=label if i == 0 else None)
    _breakdown(a, cases)
    a.set_xlim(lo - pad, hi + pad)
    a.set_ylim(-0.02, 1.05)
    a.set_xlabel("closest approach between the centres (m)")
    a.set_ylabel("fraction of the completed cases at or below")
    a.set_title(cases.title("distribution of the closest approach"))
    a.grid(True, alpha=0.3)
    a.legend(**_BESIDE)
    return fig


def saturated_fraction_per_case(
    results: _Results, ax: _AxLike = None, *, name: str | None = None
) -> Figure:
    """The saturated fraction of each case (% of its control steps) against its index, a
    stem per case coloured by the predefined-time guarantee's verdict (held, void:
    saturated, missed, undecided, not applicable); failed cases are grey crosses at 0. The
    legend counts each verdict and the cases whose guarantee is void.

    Parameters, returns: as :func:`docking_time_histogram`; raises ``ValueError`` when no
    case completed.
    """
    cases = _cases(results, name)
    _need(cases, docked=False)
    fig, a = _one_axes(ax)
    for verdict, (colour, words) in _VERDICTS.items():
        mine = [c for c in cases.completed if c.guarantee == verdict]
        if not mine:
            continue
        idx = [c.case for c in mine]
        pct = [100.0 * c.saturated_fraction for c in mine]
        a.vlines(idx, 0.0, pct, colors=colour, lw=1.5)
        n = len(mine)
        label = f"{words} ({n} case{'s' * (n != 1)})"
        a.scatter(idx, pct, color=colour, s=18, zorder=3, label=label)
    if cases.failed:
        n = len(cases.failed)
        a.scatter(
            cases.failed,
            [0.0] * n,
            marker="x",
            color=_NOT_RUN,
            zorder=3,
            label=f"not run: failed ({n} case{'s' * (n != 1)})",
        )
    void = sum(c.guarantee == "void_saturated" for c in cases.completed)
    _text_entry(
        a, f"guarantee void (saturated > 0) in {void} of {len(cases.completed)} completed cases"
    )
    top = max(100.0 * c.saturated_fraction for c in cases.completed)
    a.set_ylim(-0.03 * (top * 1.12 if top > 0 else 1.0), top * 1.12 if top > 0 else 1.0)
    a.set_xlim(-0.5, max(cases.total, 1) - 0.5)
    a.xaxis.set_major_locator(MaxNLocator(integer=True))
    a.set_xlabel("case")
    a.set_ylabel("saturated control steps (%)")
    a.set_title(cases.title("saturated fraction per case and the guarantee"))
    a.grid(True, alpha=0.3)
    a.legend(**_BESIDE)
    return fig


#: The dispersion figures by file stem (the names of ``cdock sweep --plot``), each with
#: whether it needs a docked case (else a completed one).
DISPERSION_FIGURES: dict[str, tuple[Callable[..., Figure], bool]] = {
    "docking_time_histogram": (docking_time_histogram, True),
    "propellant_histogram": (propellant_histogram, True),
    "docking_time_vs_propellant": (docking_time_vs_propellant, False),
    "closest_approach_ecdf": (closest_approach_ecdf, False),
    "saturated_fraction_per_case": (saturated_fraction_per_case, False),
}


def dispersion(results: _Results, *, name: str | None = None) -> dict[str, Figure]:
    """The five dispersion figures of a sweep, by name, as ``cdock sweep --plot`` draws them:
    :func:`docking_time_histogram`, :func:`propellant_histogram`,
    :func:`docking_time_vs_propellant`, :func:`closest_approach_ecdf` and
    :func:`saturated_fraction_per_case`. A figure without data is left out (the histograms
    when no case docked; every figure when none completed).

    Parameters
    ----------
    results : list of SimResult (or exceptions)
        What :func:`cdock.sweep` returns, in case order (``cdock.sweep(plan.cases(),
        return_exceptions=True)`` for a :class:`cdock.SweepPlan`: an exception is a failed
        case); the series are not needed.
    name : str, optional
        The titles' name (default: the scenario name of the first completed case).

    Returns
    -------
    dict[str, matplotlib.figure.Figure]

    Examples
    --------
    >>> plan = cdock.SweepPlan("scenarios/sweeps/voltages.toml")  # doctest: +SKIP
    >>> figs = cdock.plot.dispersion(cdock.sweep(plan.cases()))  # doctest: +SKIP
    >>> figs["closest_approach_ecdf"].savefig("ecdf.png")  # doctest: +SKIP
    """
    cases = _cases(results, name)
    out: dict[str, Figure] = {}
    for key, (draw, needs_docked) in DISPERSION_FIGURES.items():
        if not cases.completed or (needs_docked and not cases.docked()):
            continue
        out[key] = draw(results, name=name)
    return out


__all__ = [
    "DISPERSION_FIGURES",
    "bins_for",
    "closest_approach_ecdf",
    "dispersion",
    "docking_time_histogram",
    "docking_time_vs_propellant",
    "propellant_histogram",
    "saturated_fraction_per_case",
]
