"""cdock: Coulomb-assisted staged spacecraft docking.

A Rust core (``cdock-core``) with a numpy API. SI units everywhere (m, s, kg, N, V, A, C),
angles in radians. Frames: ECI (Earth-centred inertial); RTN of a craft (radial
``r/|r|``, transverse ``n x r``, normal ``(r x v)/|r x v|``); LVLH of the target (the
target's RTN axes, origin at the target).

Array conventions: functions on states take one row of shape ``(6,)`` or a batch of
shape ``(N, 6)`` (float64; lists and integer arrays are converted) and return the same
rank. Column orders:

- MEE: ``p [m], f, g, h, k, L [rad]``
- classical elements: ``a [m], e, i [rad], raan [rad], argp [rad], nu [rad]``
- Cartesian (ECI): ``rx, ry, rz [m], vx, vy, vz [m/s]``
- relative (target LVLH): ``rho_R, rho_T, rho_N [m], rho_dot_R, rho_dot_T, rho_dot_N [m/s]``

Building blocks
---------------
Orbits: :func:`mee_from_classical`, :func:`classical_from_mee`, :func:`cartesian_from_mee`,
:func:`mee_from_cartesian`, :func:`gauss_matrix`, :func:`mee_rate`,
:func:`relative_lvlh`, :func:`chaser_from_lvlh`.
Physics: :func:`coulomb_force`, :func:`electrospray_thrust`.
Charging: :func:`maxwellian_currents`, :func:`spectrum_currents` (:class:`ChargingCurrents`),
:func:`maxwellian_floating_potential`, :func:`spectrum_floating_potential`
(:class:`FloatingPotential`).
Control: :class:`Ptsmc`, :class:`Lyapunov` (each with ``step``), :func:`phi`,
:func:`settling_time`.
Allocation: :class:`Allocator` (a scenario's ``[allocation]``, or the hybrid demo's;
``allocate`` one demand or a batch) returning :class:`Allocation`.
Runs
----
:class:`Scenario` (from a TOML file, TOML text or a dict, with the ``cdock`` command's schema
and error messages; :meth:`Scenario.with_overrides` for parameter studies),
:func:`run` (one scenario, GIL released), :func:`sweep` (many, in parallel in Rust),
:class:`SweepPlan` (the cases of a sweep file, as ``cdock sweep`` makes them; one case
alone is ``run(plan.case(N))``, as ``cdock run SWEEP.toml --case N``),
:func:`design_horizon` (the shortest ``T1 + T2`` that keeps the guarantee over a sweep's
cases, as ``cdock design``),
:class:`SimResult` (``series``: dict of numpy arrays, ``summary``: plain values,
``to_pandas()``), :func:`series_columns`, :func:`run_demo` (the built-in demo: the
hybrid docking, as ``cdock run`` without a file).
:func:`dispersion_report` (a sweep's results as :class:`DispersionReport`: the docking
and guarantee-held :class:`Rate` with their lower confidence bounds, the
:class:`Statistics` of each figure of merit; ``stats.json["report"]`` of ``cdock
sweep``) and :func:`lower_bound` (the one-sided Clopper-Pearson bound on a rate).

Optional modules: :mod:`cdock.plot` (matplotlib figures, extra ``plot``) and
:mod:`cdock.distributed` (the same sweep on a Dask cluster, extra ``dask``).
Errors: :mod:`cdock.errors` (all re-exported here).
"""

from __future__ import annotations

# One list of names: the extension's ``__all__`` (the registrations of
# crates/cdock-py/src/lib.rs, which _cdock.pyi declares) and the exception classes of
# cdock.errors, re-exported whole; tests/python/test_exports.py checks that the extension,
# its stub and ``__all__`` agree.
from cdock import _cdock, errors
from cdock._cdock import *  # noqa: F403
from cdock.errors import *  # noqa: F403

# ``_cancel_running`` (cdock.distributed stops in-process runs with it after Ctrl-C) is
# re-exported but private.
__all__ = sorted({*_cdock.__all__, *errors.__all__} - {"_cancel_running"})
