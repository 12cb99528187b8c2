"""Shared helpers of the Python tests: reference data files and seeded random orbits."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import numpy.typing as npt
import pytest

DATA = Path(__file__).resolve().parents[1] / "data"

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


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(SEED)
