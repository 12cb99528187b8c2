"""cdock.distributed.sweep on a Dask LocalCluster (2 worker processes, 1 thread each)
equals the single runs and cdock.sweep exactly, in input order."""

from __future__ import annotations

import importlib
import sys
from collections.abc import Iterator
from typing import Any

import pytest

import cdock
from conftest import SCENARIOS, assert_same, same_series

distributed = pytest.importorskip("distributed")


@pytest.fixture(scope="module")
def client() -> Iterator[Any]:
    with (
        distributed.LocalCluster(
            n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as c,
    ):
        yield c


def test_dask_equals_single_runs_and_the_local_sweep(
    client: Any, cases: list[cdock.Scenario], singles: list[cdock.SimResult]
) -> None:
    import cdock.distributed

    on_dask = cdock.distributed.sweep(cases, client, keep_series=True)
    assert_same(on_dask, singles, series=True)
    local = cdock.sweep(cases, workers=2, keep_series=True)
    for a, b in zip(on_dask, local, strict=True):
        assert a.summary == b.summary and same_series(a.series, b.series)
    assert len(client.scheduler_info()["workers"]) == 2


def test_dask_takes_toml_strings_and_reports_failed_cases(
    client: Any, cases: list[cdock.Scenario], singles: list[cdock.SimResult]
) -> None:
    import cdock.distributed

    texts = [c.to_toml() for c in cases[:8]]
    results = cdock.distributed.sweep(texts, client)
    for r, s in zip(results, singles[:8], strict=True):
        # The same run; only the source differs (a TOML string has none).
        assert r.summary["scenario"]["source"] == "<string>"
        assert {k: v for k, v in r.summary.items() if k != "scenario"} == {
            k: v for k, v in s.summary.items() if k != "scenario"
        }
    bad = cdock.Scenario(SCENARIOS / "per_axis.toml").with_overrides(
        {"staging.interval_s": 10.0, "staging.v_sep_mps": 1e5}
    )
    with pytest.raises(cdock.SimulationError, match=r"^case 1: ") as e:
        cdock.distributed.sweep([cases[0], bad], client)
    assert e.value.case == 1
    out = cdock.distributed.sweep([bad, cases[0]], client, return_exceptions=True)
    assert isinstance(out[0], cdock.SimulationError) and out[0].case == 0
    assert_same(out[1:], singles[:1], series=False)
    with pytest.raises(cdock.ScenarioError, match="unknown key"):
        cdock.distributed.sweep(["[chaser]\nmas_kg = 1.0\n"], client)
    with pytest.raises(TypeError, match=r"must be a cdock\.Scenario or TOML text"):
        cdock.distributed.sweep([42], client)  # type: ignore[list-item]
    assert cdock.distributed.sweep([], client) == []


def test_dask_without_a_client_uses_a_temporary_cluster(
    cases: list[cdock.Scenario], singles: list[cdock.SimResult]
) -> None:
    import cdock.distributed

    assert_same(cdock.distributed.sweep(cases[:4]), singles[:4], series=False)


def test_missing_optional_dependencies_fail_clearly(monkeypatch: pytest.MonkeyPatch) -> None:
    for module, package in [("cdock.distributed", "distributed"), ("cdock.plot", "matplotlib")]:
        monkeypatch.delitem(sys.modules, module, raising=False)
        # The package and its already imported submodules: all unimportable.
        for name in [n for n in sys.modules if n == package or n.startswith(f"{package}.")]:
            monkeypatch.setitem(sys.modules, name, None)
        monkeypatch.setitem(sys.modules, package, None)
        with pytest.raises(ImportError, match=r"pip install \"cdock\[(dask|plot)\]\""):
            importlib.import_module(module)
    monkeypatch.setitem(sys.modules, "pandas", None)
    result = cdock.run_demo(duration_s=60.0)
    with pytest.raises(ImportError, match=r"needs pandas.*pip install \"cdock\[pandas\]\""):
        result.to_pandas()
