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
                                                      thruster setting, NaN or inf anywhere
:class:`ControlError`     ``CdockError, ValueError``  controller parameters or docking
                                                      geometry out of range, ``exp()``
                                                      overflow in ``Phi``
:class:`ShapeError`       ``CdockError, ValueError``  arrays of the wrong shape, or batched
                                                      arguments with different row counts
:class:`ScenarioError`    ``CdockError, ValueError``  invalid simulation settings; phase 2:
                                                      invalid scenario files and dicts
:class:`SimulationError`  ``CdockError, RuntimeError``  a run that could not proceed (the
                                                      integrator failed)
========================  ==========================  ========================================

Messages name the offending quantity with its unit and allowed range, and the row of a
batched input (``"row 17: eccentricity e = 1.2 must lie in [0, 1) ..."``).
"""

from __future__ import annotations

__all__ = [
    "CdockError",
    "ControlError",
    "ModelError",
    "ScenarioError",
    "ShapeError",
    "SimulationError",
]


class CdockError(Exception):
    """Base class of every error raised by cdock."""


class ModelError(CdockError, ValueError):
    """Invalid physics input: orbit, state, mass, sphere, thruster, or a NaN/inf value."""


class ControlError(CdockError, ValueError):
    """Invalid controller parameters or geometry, or a controller failure."""


class ShapeError(CdockError, ValueError):
    """An array argument of the wrong shape, or inconsistent row counts."""


class ScenarioError(CdockError, ValueError):
    """Invalid simulation settings (phase 2: invalid scenario files and dicts)."""


class SimulationError(CdockError, RuntimeError):
    """A simulation run that could not proceed (for example, the integrator failed)."""
