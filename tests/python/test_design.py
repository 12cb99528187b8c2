"""One case of a sweep alone (``cdock run SWEEP.toml --case N`` and
``cdock.run(plan.case(N))``) and the horizon design (``cdock design`` and
``cdock.design_horizon``): Python and the CLI agree bit for bit, and the design's answer
holds when its cases are run again."""

from __future__ import annotations

import json
from fractions import Fraction
from math import comb
from pathlib import Path

import pytest
from test_cli_parity import assert_same_summary, cli, read_csv, same_bits, series_from_csv

import cdock
from conftest import SCENARIOS, stopped_by_another_thread

#: Per-axis docking, a grid of two staging choices x 3 draws of a normal offset and a
#: uniform mass: 6 cases.
CASES = """
[sweep]
name = "small"
base = "{base}"
seed = 11
samples = 3

[[parameter]]
path = "staging.separations"
values = [0, 1]

[[parameter]]
path = "chaser.offset_lvlh_m"
distribution = "normal"
mean = [0.0, -50.0, 0.0]
std = [5.0, 10.0, 5.0]

[[parameter]]
path = "chaser.mass_kg"
distribution = "uniform"
low = 120.0
high = 180.0
"""

#: 12 draws of the per-axis docking's offset at a 5 s control period, and a design at
#: 50 % shown with 50 % confidence (7 of 12 held pass, 6 do not).
DESIGN = """
[sweep]
name = "hdesign"
base = "{base}"
seed = 3
samples = 12

[[parameter]]
path = "chaser.offset_lvlh_m"
distribution = "normal"
mean = [0.0, -50.0, 0.0]
std = [10.0, 30.0, 10.0]

[[parameter]]
path = "simulation.control_period_s"
values = [5.0]

[design]
target = 0.5
confidence = 0.5
horizon_min_s = 30000.0
horizon_max_s = 90000.0
scan_points = 4
tolerance_s = 2000.0
"""


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text.format(base=SCENARIOS / "per_axis.toml"))
    return path


@pytest.mark.parametrize("case", [0, 4])
def test_a_case_alone_equals_the_cli_bit_for_bit(
    cdock_bin: Path, tmp_path: Path, case: int
) -> None:
    path = write(tmp_path, "s.toml", CASES)
    out = tmp_path / "out"
    done = cli(cdock_bin, "run", str(path), "--case", str(case), "--out", str(out))
    assert done.returncode == 0, done.stderr
    result = cdock.run(cdock.SweepPlan(path).case(case))
    header, rows = read_csv(out / "timeseries.csv")
    from_cli = series_from_csv(header, rows)
    assert set(result.series) == set(from_cli)
    for key, column in from_cli.items():
        assert same_bits(result.series[key], column), key
    summary = json.loads((out / "summary.json").read_text())
    assert summary["scenario"]["source"] == f"{path} case {case}"
    assert_same_summary(summary, result.summary)
    # And its row of the sweep's cases.csv, cell for cell as the CLI writes floats.
    done = cli(cdock_bin, "sweep", str(path), "--out", str(tmp_path / "sweep"))
    assert done.returncode == 0, done.stderr
    header, rows = read_csv(tmp_path / "sweep" / "cases.csv")
    row = dict(zip(header, rows[case], strict=True))
    s = result.summary
    assert (row["outcome"], row["guarantee"]) == (s["outcome"], s["guarantee"])
    for key in (
        "end_time_s",
        "delta_v_mps",
        "saturated_fraction",
        "final_position_error_m",
        "min_distance_m",
        "peak_demand_mps2",
        "final_mass_kg",
        "propellant_kg",
    ):
        assert float(row[key]).hex() == float(s[key]).hex(), key


def passes(held: int, cases: int, target: float, confidence: float) -> bool:
    """Whether the Clopper-Pearson lower bound of ``held`` in ``cases`` at ``confidence``
    is at least ``target``: exactly when P(X >= held | cases, target) <= 1 - confidence
    (the tail grows with p), summed in exact rational arithmetic."""
    p = Fraction(target)
    tail = sum(comb(cases, k) * p**k * (1 - p) ** (cases - k) for k in range(held, cases + 1))
    return tail <= 1 - Fraction(confidence)


def test_design_horizon_equals_the_cli_and_holds_on_the_same_draws(
    cdock_bin: Path, tmp_path: Path
) -> None:
    path = write(tmp_path, "d.toml", DESIGN)
    done = cli(cdock_bin, "design", str(path), "--out", str(tmp_path / "out"))
    assert done.returncode == 0, done.stderr
    from_cli = json.loads((tmp_path / "out" / "design.json").read_text())
    plan = cdock.SweepPlan(path)
    report = cdock.design_horizon(plan, workers=2)
    assert report == from_cli
    assert cdock.design_horizon(str(path), workers=1) == report
    assert report["found"] is True and report["cases"] == 12
    found, below = report["horizon"], report["failed_below"]
    assert below["horizon_s"] < found["horizon_s"] <= below["horizon_s"] + 2000.0
    assert passes(found["held"], 12, 0.5, 0.5)
    assert not passes(below["held"], 12, 0.5, 0.5)
    for e in report["evaluations"]:
        assert e["passes"] == passes(e["held"], 12, 0.5, 0.5), e
        if e["horizon_s"] < found["horizon_s"]:
            assert not e["passes"], e
    # The same cases at the horizon found and at the bracket's lower end, run here.
    for point in (found, below):
        t = {"controller.ptsmc.t1_s": point["t1_s"], "controller.ptsmc.t2_s": point["t2_s"]}
        results = cdock.sweep([c.with_overrides(t) for c in plan.cases()], workers=2)
        held = sum(r.summary["guarantee"] == "held" for r in results)
        assert held == point["held"], point


def test_design_horizon_refusals(tmp_path: Path) -> None:
    # 12 cases cannot show the default 99.73 % at 90 %.
    path = write(tmp_path, "few.toml", DESIGN.split("[design]")[0])
    with pytest.raises(cdock.ScenarioError, match=r"at least 852 cases are needed") as e:
        cdock.design_horizon(path)
    assert "key `design.target`" in str(e.value) and e.value.file == str(path)
    bad = write(tmp_path, "bad.toml", DESIGN.replace("confidence = 0.5", "confidence = 2.0"))
    with pytest.raises(cdock.ScenarioError, match=r"confidence = 2 must be in \(0, 1\)") as e:
        cdock.design_horizon(bad)
    line = bad.read_text().splitlines().index("confidence = 2.0") + 1
    assert (e.value.file, e.value.line, e.value.column) == (str(bad), line, 14)
    assert "key `design.confidence`" in str(e.value)
    with pytest.raises(TypeError, match=r"plan must be a cdock.SweepPlan or a path, got int"):
        cdock.design_horizon(42)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"workers must be in \[1, 1024\], got 0"):
        cdock.design_horizon(write(tmp_path, "d.toml", DESIGN), workers=0)


def test_design_horizon_releases_the_gil_and_stops(tmp_path: Path) -> None:
    """While a design computes in another thread, this thread keeps running Python and
    stops it (``KeyboardInterrupt``, as Ctrl-C would)."""
    long = tmp_path / "long.toml"
    long.write_text(
        (SCENARIOS / "hybrid.toml").read_text() + "\n[simulation]\ncontrol_period_s = 0.02\n"
    )
    path = tmp_path / "long_design.toml"
    path.write_text(
        f'[sweep]\nbase = "{long}"\nsamples = 2\n[design]\ntarget = 0.2\nconfidence = 0.5\n'
    )
    plan = cdock.SweepPlan(path)
    assert stopped_by_another_thread(lambda: cdock.design_horizon(plan, workers=1))
