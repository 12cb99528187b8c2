"""The dispersion report (cdock.dispersion_report, cdock.lower_bound): the bounds against
scipy's beta quantile and the closed form, the statistics against numpy on the per-case
values of a small sweep, the same report as `cdock sweep`'s stats.json, and stats.json's
earlier keys unchanged (tests/python/data/off_golden.json)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy import stats
from test_cli_parity import cli

import cdock
from conftest import SCENARIOS

#: The double epsilon, 2.2e-16.
EPS = float(np.finfo(np.float64).eps)
#: The bounds against scipy's beta quantile (Boost's inversion; ours is an independent
#: one), relative: measured worst 2.2e-13 (127 of 128 at 90 %, where the quantile sits
#: near 1); ten times that.
BOUND_RTOL = 2e-12
#: (successes, trials, confidence) with failures.
WITH_FAILURES = [
    (120, 128, 0.95),
    (127, 128, 0.9),
    (1, 10, 0.9),
    (5, 10, 0.5),
    (849, 852, 0.9),
    (999, 1000, 0.95),
    (3, 4, 0.99),
]


@pytest.mark.parametrize(("s", "n", "c"), WITH_FAILURES)
def test_bound_is_scipys_beta_quantile(s: int, n: int, c: float) -> None:
    expected = float(stats.beta.ppf(1 - c, s, n - s + 1))
    assert cdock.lower_bound(s, n, c) == pytest.approx(expected, rel=BOUND_RTOL, abs=0)


def test_bound_without_failure_is_the_closed_form() -> None:
    # p^852 = 0.1: 852 clean cases show 99.73 % at 90 % confidence (851 do not).
    p = cdock.lower_bound(852, 852, 0.9)
    assert p == pytest.approx(0.1 ** (1 / 852), rel=1e-15)
    assert 0.9973 <= p < 0.99731
    assert cdock.lower_bound(851, 851, 0.9) < 0.9973
    assert cdock.lower_bound(1109, 1109, 0.95) >= 0.9973
    assert cdock.lower_bound(0, 5, 0.9) == 0.0


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ((3, 5, 1.0), r"confidence must be in \(0, 1\) \(exclusive\), got 1$"),
        ((3, 5, 0.0), r"confidence must be in \(0, 1\) \(exclusive\), got 0$"),
        ((3, 5, -0.5), r"got -0\.5$"),
        ((3, 5, math.nan), r"confidence must be in \(0, 1\) \(exclusive\), got NaN$"),
        ((6, 5, 0.9), r"^successes = 6 must be at most trials = 5 \(allowed: 0 to trials\)$"),
        ((-1, 5, 0.9), r"^successes must be >= 0, got -1$"),
        ((1, -5, 0.9), r"^trials must be >= 0, got -5$"),
    ],
)
def test_bound_refuses_what_has_none(args: tuple[int, int, float], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        cdock.lower_bound(*args)


def test_bound_argument_types() -> None:
    with pytest.raises(TypeError, match="successes must be an int, got float"):
        cdock.lower_bound(1.0, 2, 0.9)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="confidence must be a float"):
        cdock.lower_bound(1, 2, "0.9")  # type: ignore[arg-type]
    with pytest.raises(cdock.IntegerOverflowError, match="trials"):
        cdock.lower_bound(1, 2**70, 0.9)


#: per_axis.toml with the offset dispersed around 50 m behind on V-bar; a run length of
#: 31,700 s (about the median docking time) makes some cases time out, a negative mass
#: makes half of the cases invalid: 16 cases, 8 of them run.
SWEEP = """
[sweep]
name = "report"
base = "per_axis.toml"
seed = 5
samples = 4

[[parameter]]
path = "simulation.duration_s"
values = [31700.0, 72000.0]

[[parameter]]
path = "chaser.mass_kg"
values = [150.0, -1.0]

[[parameter]]
path = "chaser.offset_lvlh_m"
distribution = "normal"
mean = [0.0, -50.0, 0.0]
std = [5.0, 10.0, 5.0]
"""

#: The report's metrics: summary key, and the cases each is taken over (written out
#: here, independently of the code's table).
METRICS = {
    "docking_time_s": ("end_time_s", "s", "docked"),
    "propellant_kg": ("propellant_kg", "kg", "docked"),
    "delta_v_mps": ("delta_v_mps", "m/s", "docked"),
    "final_position_error_m": ("final_position_error_m", "m", "completed"),
    "min_distance_m": ("min_distance_m", "m", "completed"),
    "peak_current_a": ("peak_current_a", "A", "completed"),
    "saturated_fraction": ("saturated_fraction", "1", "completed"),
}


@pytest.fixture(scope="module")
def sweep_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    d = tmp_path_factory.mktemp("report")
    (d / "per_axis.toml").write_text((SCENARIOS / "per_axis.toml").read_text())
    (d / "s.toml").write_text(SWEEP)
    return d / "s.toml"


@pytest.fixture(scope="module")
def results(sweep_file: Path) -> list[cdock.SimResult | BaseException]:
    """One item per case: its result, or the ScenarioError of an invalid case."""
    plan = cdock.SweepPlan(sweep_file)
    assert len(plan) == 16
    out: list[cdock.SimResult | BaseException] = []
    for i in range(len(plan)):
        try:
            out.extend(cdock.sweep([plan.case(i)]))
        except cdock.ScenarioError as e:
            out.append(e)
    return out


def test_report_of_a_sweep_against_numpy(
    results: list[cdock.SimResult | BaseException],
) -> None:
    report = cdock.dispersion_report(results)
    ran = [r for r in results if isinstance(r, cdock.SimResult)]
    docked = [r for r in ran if r.summary["outcome"] == "docked"]
    held = [r for r in ran if r.summary["guarantee"] == "held"]
    assert (report.cases, report.completed, report.invalid, report.failed) == (16, 8, 8, 0)
    assert 0 < len(docked) < 8, "some cases time out"
    for rate, s in ((report.docked, len(docked)), (report.guarantee_held, len(held))):
        assert (rate.successes, rate.cases, rate.rate) == (s, 16, s / 16)
        for bound, c in ((rate.lower_90, 0.9), (rate.lower_95, 0.95)):
            expected = float(stats.beta.ppf(1 - c, s, 16 - s + 1)) if s else 0.0
            assert bound == pytest.approx(expected, rel=BOUND_RTOL, abs=0), (s, c)

    assert list(report.metrics) == list(METRICS)
    for name, (key, unit, over) in METRICS.items():
        m = report.metrics[name]
        sample = docked if over == "docked" else ran
        x = np.array([r.summary[key] for r in sample], dtype=np.float64)
        assert (m.name, m.unit, m.over, m.count) == (name, unit, over, len(x)), name
        # Sums of at most 16 values in another order (the std's two passes): 16 EPS and
        # 64 EPS (measured 1 EPS and 0); numpy's linear percentiles: 4 EPS (measured 0).
        assert m.mean == pytest.approx(np.mean(x), rel=16 * EPS, abs=1e-300), name
        std = float(np.std(x, ddof=1))
        assert m.std == pytest.approx(std, rel=64 * EPS, abs=1e-300), name
        assert m.mean_plus_3sigma == pytest.approx(np.mean(x) + 3 * std, rel=64 * EPS), name
        for got, p in ((m.p0_135, 0.135), (m.p99_865, 99.865)):
            assert got == pytest.approx(np.percentile(x, p), rel=4 * EPS, abs=1e-300), (name, p)
        assert (m.min, m.max) == (x.min(), x.max()), name
    assert report.metrics["docking_time_s"].std > 0


def test_report_is_cdock_sweeps(
    results: list[cdock.SimResult | BaseException], sweep_file: Path, cdock_bin: Path
) -> None:
    out = sweep_file.parent / "out"
    done = cli(cdock_bin, "sweep", str(sweep_file), "--out", str(out), "--threads", "2")
    assert done.returncode == 0, done.stderr
    expected = json.loads((out / "stats.json").read_text())["report"]
    assert cdock.dispersion_report(results).to_dict() == expected
    r = cdock.dispersion_report(results)
    line = (
        f"docked {r.docked.successes}/16 = {100 * r.docked.rate:.2f} % "
        f"(>= {math.floor(r.docked.lower_90 * 1e4) / 100:.2f} % at 90 %, "
    )
    assert line in done.stdout, done.stdout


def test_failed_cases_and_bad_items(results: list[cdock.SimResult | BaseException]) -> None:
    ran = [r for r in results if isinstance(r, cdock.SimResult)]
    failed = cdock.SimulationError("case 3: the simulation failed")
    report = cdock.dispersion_report([*ran[:3], failed, *ran[3:]])
    assert (report.cases, report.completed, report.failed, report.invalid) == (9, 8, 1, 0)
    assert report.docked.cases == 9
    assert cdock.dispersion_report(iter([])).cases == 0
    with pytest.raises(TypeError, match=r"results\[1\] must be a cdock\.SimResult"):
        cdock.dispersion_report([ran[0], {"outcome": "docked"}])  # type: ignore[list-item]
    partial = cdock.SimResult({}, {k: v for k, v in ran[0].summary.items() if k != "end_time_s"})
    with pytest.raises(ValueError, match=r"results\[0\]: summary: missing field `end_time_s`"):
        cdock.dispersion_report([partial])
    wrong = cdock.SimResult({}, {**ran[0].summary, "outcome": "landed"})
    with pytest.raises(ValueError, match=r"results\[0\]: summary\[\"outcome\"\] = \"landed\""):
        cdock.dispersion_report([wrong])
