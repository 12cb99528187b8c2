"""Shared helpers of the Python tests: reference data files and seeded random orbits."""

from __future__ import annotations

import csv
import os
import shlex
import shutil
import subprocess
import sys
import threading
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import pytest

import cdock

REPO = Path(__file__).resolve().parents[2]
DATA = REPO / "tests" / "data"
SCENARIOS = REPO / "scenarios"

#: Seed of every random data set in these tests.
SEED = 20_240_613


def read_reference_csv(name: str) -> dict[str, npt.NDArray[np.float64]]:
    """Columns of a reference CSV in tests/data (``#`` lines are comments); the ``name`` /
    ``direction`` text columns are dropped."""
    with (DATA / name).open(newline="") as f:
        lines = [line for line in f if not line.startswith("#")]
    rows = list(csv.DictReader(lines))
    assert rows, f"{name} has no rows"
    columns: dict[str, npt.NDArray[np.float64]] = {}
    for key in rows[0]:
        if key in {"name", "direction"}:
            continue
        columns[key] = np.array([float(r[key]) if r[key] != "" else np.nan for r in rows])
    return columns


def random_classical(n: int, rng: np.random.Generator) -> npt.NDArray[np.float64]:
    """``n`` closed, non-degenerate orbits ``(a [m], e, i, raan, argp, nu [rad])``: LEO to
    beyond GEO, e in [0.001, 0.9), i in [0.01, 3.1] rad (away from the conventions at
    e = 0 and i = 0, and from the MEE singularity at i = pi)."""
    return np.column_stack(
        [
            rng.uniform(6.7e6, 5.0e7, n),
            rng.uniform(1e-3, 0.9, n),
            rng.uniform(0.01, 3.1, n),
            rng.uniform(0.0, 2 * np.pi, n),
            rng.uniform(0.0, 2 * np.pi, n),
            rng.uniform(0.0, 2 * np.pi, n),
        ]
    )


def wrap_pi(x: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """Angles wrapped to (-pi, pi]."""
    return np.asarray(np.pi - np.mod(np.pi - x, 2 * np.pi))


def long_hybrid() -> cdock.Scenario:
    """The hybrid docking with a 20 ms control period (seconds of work per run)."""
    return cdock.Scenario(str(SCENARIOS / "hybrid.toml")).with_overrides(
        {"simulation.control_period_s": 0.02}
    )


def stopped_by_another_thread(call: Callable[[], object]) -> bool:
    """Runs ``call`` (an interruptible ``cdock`` call that works for seconds) in a worker
    thread while this thread, whenever it holds the GIL, stops every running ``cdock``
    call (``cdock._cancel_running``). Python switches threads here only when the running
    one blocks (the switch interval is set to 1000 s meanwhile), so this thread runs
    while the call works only if the call released the GIL; then the call raises
    ``KeyboardInterrupt``, and this returns ``True``. A call that held the GIL would run
    to its end and return: ``False``. No clock is read: the outcome is the event."""
    outcome: dict[str, bool] = {}
    failed: list[BaseException] = []

    def worker() -> None:
        try:
            call()
            outcome["stopped"] = False
        except KeyboardInterrupt:
            outcome["stopped"] = True
        except BaseException as e:  # raised again in the calling thread
            failed.append(e)

    interval = sys.getswitchinterval()
    sys.setswitchinterval(1000.0)
    try:
        thread = threading.Thread(target=worker)
        thread.start()
        while thread.is_alive():
            cdock._cancel_running()
            thread.join(0.005)
    finally:
        sys.setswitchinterval(interval)
    if failed:
        raise failed[0]
    return outcome["stopped"]


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(SEED)


@pytest.fixture(scope="session")
def cdock_bin() -> Path:
    """The ``cdock`` command: ``$CDOCK_BIN`` if set, else ``target/release/cdock`` brought up
    to date with ``cargo build --release -p cdock-cli`` (a no-op when scripts/test-all.sh
    has just built it), so the comparison never runs against a stale binary."""
    given = os.environ.get("CDOCK_BIN")
    if given:
        return Path(given)
    binary = REPO / "target" / "release" / "cdock"
    cargo = shutil.which("cargo")
    if cargo is not None:
        subprocess.run(
            [cargo, "build", "--quiet", "--release", "-p", "cdock-cli"], cwd=REPO, check=True
        )
    if not binary.is_file():
        pytest.fail("no cdock binary: set CDOCK_BIN or run cargo build --release -p cdock-cli")
    return binary


@pytest.fixture(scope="session")
def documented_run(
    cdock_bin: Path, tmp_path_factory: pytest.TempPathFactory
) -> Callable[[str], tuple[subprocess.CompletedProcess[str], Path]]:
    """``cdock ARGS`` of the docs, run as written from a folder that holds the repository's
    ``scenarios`` and ``examples`` (as a reader's clone does), once per session: the
    finished process and that folder (the results are in its ``results/``)."""
    done: dict[str, tuple[subprocess.CompletedProcess[str], Path]] = {}

    def run(args: str) -> tuple[subprocess.CompletedProcess[str], Path]:
        if args not in done:
            clone = tmp_path_factory.mktemp("clone")
            for name in ("scenarios", "examples"):
                (clone / name).symlink_to(REPO / name, target_is_directory=True)
            argv = [str(cdock_bin), *shlex.split(args)]
            proc = subprocess.run(argv, cwd=clone, capture_output=True, text=True, check=False)
            done[args] = (proc, clone)
        return done[args]

    return run


#: 2 grid points x 32 draws: per-case offsets, masses and disturbance seeds from the
#: sweep's master seed (cases that depend only on their index). Short runs: T1 = T2 =
#: 30 min, ideal actuators, so a case takes ~10 ms.
SWEEP_64 = """
[sweep]
name = "sixty-four"
seed = 2024
samples = 32

[scenario.controller.ptsmc]
t1_s = 1800.0
t2_s = 1800.0
[scenario.actuator]
limit = "none"
[scenario.staging]
separations = 1
interval_s = 1200.0
[scenario.simulation]
record_every = 300
[scenario.perturbations.chaser.disturbance]
enabled = true
bound_mps2 = 5e-9

[[parameter]]
path = "staging.separations"
values = [0, 1]

[[parameter]]
path = "chaser.offset_lvlh_m"
distribution = "normal"
mean = [0.0, -10.0, 0.0]
std = [0.5, 1.0, 0.5]

[[parameter]]
path = "perturbations.chaser.disturbance.seed"
distribution = "seed"

[[parameter]]
path = "chaser.mass_kg"
distribution = "uniform"
low = 100.0
high = 200.0
"""


@pytest.fixture(scope="session")
def cases() -> list[cdock.Scenario]:
    plan = cdock.SweepPlan.from_toml(SWEEP_64)
    assert len(plan) == 64
    return plan.cases()


@pytest.fixture(scope="session")
def singles(cases: list[cdock.Scenario]) -> list[cdock.SimResult]:
    return [cdock.run(c) for c in cases]


def same_series(a: dict[str, Any], b: dict[str, Any]) -> bool:
    """The same columns with the same dtypes and values."""
    return a.keys() == b.keys() and all(
        a[k].dtype == b[k].dtype and np.array_equal(a[k], b[k]) for k in a
    )


def assert_same(results: list[Any], singles: list[cdock.SimResult], series: bool) -> None:
    """``results`` are SimResults with the summaries (and, with ``series``, the series) of
    ``singles``; without ``series`` their series are empty."""
    assert len(results) == len(singles)
    for i, (r, s) in enumerate(zip(results, singles, strict=True)):
        assert isinstance(r, cdock.SimResult), (i, r)
        assert r.summary == s.summary, i
        if series:
            assert same_series(r.series, s.series), i
        else:
            assert r.series == {}, i
