"""cdock.sweep (parallel in Rust, GIL released) equals single runs
exactly, in input order, whatever the number of workers (Dask: test_distributed.py)."""

from __future__ import annotations

import pytest

import cdock
from conftest import SCENARIOS, assert_same, long_hybrid, stopped_by_another_thread


def test_the_cases_differ_and_mostly_dock(singles: list[cdock.SimResult]) -> None:
    outcomes = [s.summary["outcome"] for s in singles]
    assert outcomes.count("docked") >= 60, outcomes
    assert len({s.summary["end_time_s"] for s in singles}) == 64
    assert {s.summary["scenario"]["source"] for s in singles} == {
        f"<string> case {i}" for i in range(64)
    }


@pytest.mark.parametrize("workers", [1, 2, None])
def test_sweep_equals_single_runs_for_any_workers(
    cases: list[cdock.Scenario], singles: list[cdock.SimResult], workers: int | None
) -> None:
    assert_same(cdock.sweep(cases, workers, keep_series=True), singles, series=True)


def test_without_series_only_the_summaries_are_kept(
    cases: list[cdock.Scenario], singles: list[cdock.SimResult]
) -> None:
    results = cdock.sweep(iter(cases), workers=2)  # any iterable
    assert_same(results, singles, series=False)
    with pytest.raises(ValueError, match="keep_series=True"):
        results[0].to_pandas()


def test_failed_cases_raise_in_order_or_come_back_in_place(
    cases: list[cdock.Scenario], singles: list[cdock.SimResult]
) -> None:
    # A separation impulse above escape speed: the orbit is driven open, the run fails.
    bad = cdock.Scenario(SCENARIOS / "per_axis.toml").with_overrides(
        {"staging.interval_s": 10.0, "staging.v_sep_mps": 1e5}
    )
    mixed = [cases[0], bad, cases[1], bad]
    with pytest.raises(cdock.SimulationError, match=r"^case 1: .* the simulation failed") as e:
        cdock.sweep(mixed, workers=2)
    assert e.value.case == 1 and e.value.file == bad.source
    out = cdock.sweep(mixed, workers=2, return_exceptions=True)
    assert isinstance(out[1], cdock.SimulationError) and out[1].case == 1
    assert isinstance(out[3], cdock.SimulationError) and out[3].case == 3
    assert_same([out[0], out[2]], singles[:2], series=False)


def test_bad_arguments(cases: list[cdock.Scenario]) -> None:
    assert cdock.sweep([]) == []
    with pytest.raises(ValueError, match=r"workers must be in \[1, 1024\], got 0"):
        cdock.sweep(cases[:1], workers=0)
    with pytest.raises(TypeError, match=r"scenarios\[1\] must be a cdock.Scenario, got str"):
        cdock.sweep([cases[0], "per_axis.toml"])  # type: ignore[list-item]
    with pytest.raises(TypeError):
        cdock.sweep(42)  # type: ignore[call-overload]
    with pytest.raises(TypeError):
        cdock.sweep(cases[:1], workers=1.5)  # type: ignore[call-overload]


def test_sweep_releases_the_gil() -> None:
    """While a sweep computes in another thread, this thread keeps running Python: it
    stops the sweep."""
    long = long_hybrid()
    assert stopped_by_another_thread(lambda: cdock.sweep([long, long], workers=1))


def test_worker_counts_beyond_the_bound_are_refused(cases: list[cdock.Scenario]) -> None:
    """Issue 24 (class 6): as ``cdock sweep --threads``, at most 1024 workers."""
    for workers in (0, 1025, 100_000):
        with pytest.raises(ValueError, match=r"workers must be in \[1, 1024\]"):
            cdock.sweep(cases[:1], workers=workers)
    assert len(cdock.sweep(cases[:2], workers=1024)) == 2
