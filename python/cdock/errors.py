"""The exceptions of cdock: one base class, one subclass per kind of failure.

Every error raised by cdock is a :class:`CdockError`. The subclasses for invalid input
also subclass :class:`ValueError`, as numpy and scipy do for bad argument values, so
``except ValueError`` keeps working. A Python object of the wrong type (a string where an
array belongs) raises the built-in :class:`TypeError` instead.

========================  ==========================  ========================================
class                     bases                       raised for
========================  ==========================  ========================================
:class:`CdockError`       ``Exception``               base class of all cdock errors
:class:`ModelError`       ``CdockError, ValueError``  invalid physics input: a bad orbit
                                                      (``e >= 1``, ``p <= 0``), a negative
                                                      mass, intersecting spheres, a bad
                                                      thruster setting, a bad charging
                                                      environment or no floating potential
                                                      in the bracket, NaN or inf anywhere
:class:`ControlError`     ``CdockError, ValueError``  controller parameters or docking
                                                      geometry out of range, ``exp()``
                                                      overflow in ``Phi``
:class:`ShapeError`       ``CdockError, ValueError``  arrays of the wrong shape, or batched
                                                      arguments with different row counts
:class:`ScenarioError`    ``CdockError, ValueError``  invalid scenarios (files, TOML text,
                                                      dicts, overrides, sweep files) and
                                                      simulation settings
:class:`SimulationError`  ``CdockError, RuntimeError``  a run that could not proceed (the
                                                      integrator failed, an orbit was driven
                                                      open, a controller overflowed)
========================  ==========================  ========================================

:class:`IntegerOverflowError` (bases ``CdockError, ValueError, OverflowError``): a Python
int too large for its argument, beyond 64 bits for an integer argument (``workers``,
``record_every``, ``thrusters``, a case index) or beyond float64 (about 1.8e308) for a real
one (arrays, controller steps, ``phi``/``settling_time`` exponents); the message names the
argument.

A result that would not be finite (NaN or inf) from finite input, such as
``cartesian_from_mee([1e-300, 0, 0, 0, 0, 0])`` (a speed beyond float64), is a
:class:`ModelError` naming the row: the orbit, physics, charging, control and
allocation functions never return NaN or inf.

Messages name the offending quantity with its unit and allowed range, and the row of a
batched input (``"row 17: eccentricity e = 1.2 must lie in [0, 1) ..."``).

A :class:`ScenarioError` about a scenario has the message the ``cdock`` command prints
(``"scenario.toml:3:1: error: key `orbit.classical.inclinaton_deg`: unknown key (...); did
you mean `inclination_deg`?"``) and its parts as attributes: ``file``, ``line``,
``column``, ``key``, ``suggestion``, ``expected`` and ``kind``. An error of one case of
:func:`cdock.sweep` has the case's index in ``case``. Attributes that do not apply are
``None``. Exceptions pickle with their attributes (they cross Dask's process boundary).

Bad plain arguments (``workers=0``) raise the built-in :class:`ValueError`; files that
cannot be read raise :class:`FileNotFoundError` or another :class:`OSError`.
"""

from __future__ import annotations

__all__ = [
    "CdockError",
    "ControlError",
    "IntegerOverflowError",
    "ModelError",
    "ScenarioError",
    "ShapeError",
    "SimulationError",
]


class CdockError(Exception):
    """Base class of every error raised by cdock.

    Attributes
    ----------
    case : int or None
        Index of the failed case, for an error of one case of :func:`cdock.sweep` (or of
        :meth:`cdock.SweepPlan.case`); ``None`` otherwise.
    """

    case: int | None = None


class ModelError(CdockError, ValueError):
    """Invalid physics input: orbit, state, mass, sphere, thruster, charging environment
    (or no floating potential in the bracket), or a NaN/inf value."""


class ControlError(CdockError, ValueError):
    """Invalid controller parameters or geometry, or a controller failure."""


class ShapeError(CdockError, ValueError):
    """An array argument of the wrong shape, or inconsistent row counts."""


class ScenarioError(CdockError, ValueError):
    """An invalid scenario (file, TOML text, dict, override or sweep file), or invalid
    simulation settings.

    The message is the ``cdock`` command's: ``FILE:LINE:COLUMN: error: key `PATH`: WHAT
    (expected TYPE in UNIT, RANGE); did you mean `KEY`?`` (no line and column for a dict or
    an override).

    Attributes
    ----------
    file : str or None
        The scenario's source: the path as given, ``"<string>"``, ``"<dict>"``; with
        ``" with overrides"`` appended for :meth:`cdock.Scenario.with_overrides`.
    line, column : int or None
        Where in the text (1-based; columns in characters).
    key : str or None
        Dotted key path (``"orbit.classical.e"``).
    suggestion : str or None
        The nearest valid key (or choice) for a misspelt one.
    expected : str or None
        Type, unit and allowed range of the key.
    kind : str or None
        ``"syntax"``, ``"unknown_key"``, ``"wrong_type"``, ``"missing_key"``,
        ``"out_of_range"``, ``"conflict"`` or ``"sweep"``.
    """

    file: str | None = None
    line: int | None = None
    column: int | None = None
    key: str | None = None
    suggestion: str | None = None
    expected: str | None = None
    kind: str | None = None


class SimulationError(CdockError, RuntimeError):
    """A simulation run that could not proceed (for example, the integrator failed).

    The message names the key behind the failure and the simulated time:
    ``FILE[:LINE:COLUMN]: error: the simulation failed: key `PATH`: the run failed at
    t = T s: WHAT``.

    Attributes
    ----------
    file : str or None
        The source of the scenario whose run failed.
    line, column : int or None
        Where the key is in the text (1-based), when the scenario came from text.
    key : str or None
        Dotted path of the key behind the failure (the one given, or the one whose value
        derived the bad one).
    """

    file: str | None = None
    line: int | None = None
    column: int | None = None
    key: str | None = None


class IntegerOverflowError(CdockError, ValueError, OverflowError):
    """A Python int too large for its argument: beyond 64 bits for an integer argument
    (``workers``, ``record_every``, a case index), beyond float64 (about 1.8e308) for an
    array of reals. The message names the argument. It is also a :class:`ValueError` and
    an :class:`OverflowError`, the class Python itself raises for such ints."""
