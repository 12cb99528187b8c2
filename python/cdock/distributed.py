"""The same sweep as :func:`cdock.sweep`, on a Dask cluster (optional extra ``dask``:
``pip install "cdock[dask]"``, which installs ``dask[distributed]``).

Each case is one task: ``client.map`` over the scenarios (pickled :class:`cdock.Scenario`
objects, or TOML strings), each worker runs its case through :func:`cdock.sweep` (the
Rust core, one thread per task), and the results are gathered in input order. Every case
is a pure function of its scenario (per-case seeds live inside the scenarios, e.g. from
:class:`cdock.SweepPlan`), so the results equal :func:`cdock.sweep`'s bit for bit,
whatever the number of workers or the order in which tasks run.

Workers need the same ``cdock`` installed (a ``LocalCluster`` on this machine has it).

Example::

    from dask.distributed import Client, LocalCluster
    import cdock, cdock.distributed

    plan = cdock.SweepPlan("my_sweep.toml")
    with LocalCluster(n_workers=4, threads_per_worker=1) as cluster, Client(cluster) as client:
        results = cdock.distributed.sweep(plan.cases(), client)
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterable, Iterator
from typing import Any, Literal, overload

from cdock._cdock import Scenario, SimResult, _cancel_running, run
from cdock.errors import CdockError

try:
    import distributed as _distributed
except ImportError as _e:
    raise ImportError(
        "cdock.distributed needs dask.distributed, which is not installed: "
        'pip install "cdock[dask]" (or pip install "dask[distributed]")'
    ) from _e

#: How long :func:`sweep` waits for its tasks between two looks at Ctrl-C, s.
_WAIT_SLICE_S = 0.1

__all__ = ["run_case", "sweep"]


def run_case(case: Scenario | str, keep_series: bool = False) -> SimResult:
    """Runs one case on a worker: a :class:`cdock.Scenario` or a scenario's TOML text
    (read with :meth:`cdock.Scenario.from_toml`), with :func:`cdock.run` (the computation
    :func:`cdock.sweep` makes for each case); without ``keep_series`` the result keeps only
    the summary, as a local sweep's does.

    Raises
    ------
    TypeError
        ``case`` is neither.
    CdockError
        The case's own error (a :class:`cdock.ScenarioError` for invalid TOML text, a
        :class:`cdock.SimulationError` for a failed run).
    """
    if isinstance(case, str):
        case = Scenario.from_toml(case)
    if not isinstance(case, Scenario):
        raise TypeError(f"a case must be a cdock.Scenario or TOML text, got {type(case).__name__}")
    result = run(case)
    return result if keep_series else SimResult({}, result.summary)


def _in_case(exc: BaseException, index: int) -> BaseException:
    """A cdock error as a local sweep reports it: ``case I: ...`` with ``case = I``."""
    if not isinstance(exc, CdockError):
        return exc
    try:
        tagged = type(exc)(f"case {index}: {exc}")
    except TypeError:
        return exc
    tagged.__dict__.update(exc.__dict__)
    tagged.case = index
    return tagged


@contextlib.contextmanager
def _client(client: Any) -> Iterator[Any]:
    """``client``, else the current default client, else a temporary in-process cluster."""
    if client is not None:
        yield client
        return
    try:
        yield _distributed.get_client()
        return
    except ValueError:
        pass
    with (
        # dask.distributed has no type annotations on these.
        _distributed.LocalCluster(  # type: ignore[no-untyped-call]
            processes=False, dashboard_address=None
        ) as cluster,
        _distributed.Client(cluster) as temporary,  # type: ignore[no-untyped-call]
    ):
        yield temporary


@overload
def sweep(
    scenarios: Iterable[Scenario | str],
    client: Any = None,
    *,
    keep_series: bool = False,
    return_exceptions: Literal[False] = False,
) -> list[SimResult]: ...
@overload
def sweep(
    scenarios: Iterable[Scenario | str],
    client: Any = None,
    *,
    keep_series: bool = False,
    return_exceptions: bool,
) -> list[SimResult | BaseException]: ...
def sweep(
    scenarios: Iterable[Scenario | str],
    client: Any = None,
    *,
    keep_series: bool = False,
    return_exceptions: bool = False,
) -> list[SimResult] | list[SimResult | BaseException]:
    """Runs every case on a Dask cluster; results in input order, equal to
    :func:`cdock.sweep` on the same scenarios.

    Parameters
    ----------
    scenarios : iterable of Scenario or str
        The cases: :class:`cdock.Scenario` objects (pickled to the workers) or scenario
        TOML texts (:meth:`cdock.Scenario.to_toml`; their source becomes ``"<string>"``).
    client : distributed.Client, optional
        The cluster's client; default: the current client (``distributed.get_client()``),
        or, if there is none, a temporary in-process ``LocalCluster`` for this call.
    keep_series : bool, optional
        Return each case's time series too (default False: ``series`` is ``{}``).
    return_exceptions : bool, optional
        Put a failed case's exception in its place instead of raising it.

    Returns
    -------
    list[SimResult]
        One per case, in input order (with ``return_exceptions``, the exception of a
        failed case in its place).

    Raises
    ------
    CdockError
        The first failed case in input order (``case`` holds its index), unless
        ``return_exceptions``.
    TypeError
        A case is neither a Scenario nor a string.
    KeyboardInterrupt
        Ctrl-C: the tasks are cancelled, and every cdock run of this process stops at its
        next control step (the running tasks of an in-process cluster, such as the
        temporary one); workers in other processes finish the case they run.
    """
    cases = list(scenarios)
    for i, c in enumerate(cases):
        if not isinstance(c, Scenario | str):
            raise TypeError(
                f"scenarios[{i}] must be a cdock.Scenario or TOML text, got {type(c).__name__}"
            )
    if not cases:
        return []
    with _client(client) as c:
        # pure=False: identical cases are still separate tasks (no hashing of scenarios).
        futures = c.map(run_case, cases, keep_series=keep_series, pure=False)
        try:
            # In slices: a signal that the OS hands to another thread of the process
            # reaches the main thread only when its wait returns (an unbounded wait left
            # Ctrl-C unanswered for about 4 s in one run of three).
            while True:
                try:
                    _distributed.wait(futures, timeout=_WAIT_SLICE_S)  # type: ignore[no-untyped-call]
                    break
                except TimeoutError:
                    continue
        except KeyboardInterrupt:
            # Ctrl-C: drop the tasks, and stop every cdock run of this process (an
            # in-process cluster's workers are threads here; they see no signal).
            _cancel_running()
            c.cancel(futures)
            raise
        out: list[SimResult | BaseException] = []
        for i, f in enumerate(futures):
            if f.status == "error":
                exc = f.exception()
                if isinstance(exc, BaseException):
                    exc = _in_case(exc, i)
                    if not return_exceptions:
                        raise exc
                    out.append(exc)
                    continue
            out.append(f.result())
        return out
