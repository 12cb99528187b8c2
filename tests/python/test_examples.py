"""examples/ run as scripts (fast settings), so that they cannot rot."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import cdock
from conftest import REPO


def test_compare_variants_prints_both_comparisons_and_saves_figures(tmp_path: Path) -> None:
    done = subprocess.run(
        [
            sys.executable,
            str(REPO / "examples" / "compare_variants.py"),
            "--fast",
            "--figures",
            str(tmp_path),
        ],
        capture_output=True,
        text=True,
        check=False,
        env={**os.environ, "MPLBACKEND": "Agg"},
    )
    assert done.returncode == 0, done.stderr
    out = done.stdout
    assert "hybrid against thrusters only" in out and "staged against unstaged" in out
    assert out.count("variant  ") == 2  # two tables with their header
    rows: dict[str, list[str]] = {}
    for line in out.splitlines():
        cells = [c.strip() for c in line.split("  ") if c.strip()]
        if len(cells) == 8 and cells[0] not in ("variant",) and not cells[0].startswith("-"):
            rows[cells[0]] = cells

    def hours(name: str) -> float:
        return float(rows[name][2].removesuffix(" h"))

    def number(name: str, column: int) -> float:
        return float(rows[name][column])

    hybrid = "hybrid, staged"
    slow = "thrusters only, staged, T1 = T2 = 20 h"
    # Hybrid and the feasible thrusters-only run dock unsaturated with the guarantee held;
    # the hybrid docks sooner on less propellant, and only it uses the Coulomb force.
    for name in (hybrid, "hybrid, unstaged", slow, "thrusters only, unstaged, T1 = T2 = 20 h"):
        assert rows[name][1] == "docked" and rows[name][6] == "0.0 %", rows[name]
        assert rows[name][7].startswith("held"), rows[name]
    assert hours(hybrid) < hours(slow)
    assert number(hybrid, 3) < number(slow, 3)
    assert number(hybrid, 4) > 0.0 and number(slow, 4) == 0.0
    # Thrusters only on the demo's 10 h horizon saturates: the guarantee is void.
    assert rows["thrusters only, staged, T1 = T2 = 10 h"][7].startswith("void_saturated")
    # Staging saves propellant (the chaser is lighter after each separation).
    assert number(hybrid, 3) < number("hybrid, unstaged", 3)
    assert number(slow, 3) < number("thrusters only, unstaged, T1 = T2 = 20 h", 3)
    pngs = sorted(p.relative_to(tmp_path).as_posix() for p in tmp_path.rglob("*.png"))
    assert "comparison_1.png" in pngs and "comparison_2.png" in pngs
    assert "variant_1/trajectory.png" in pngs


def test_dispersion_classes_prints_both_tables_with_the_counts_of_the_cases() -> None:
    done = subprocess.run(
        [sys.executable, str(REPO / "examples" / "dispersion_classes.py"), "--cases", "3"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    rows = [
        line for line in done.stdout.splitlines() if line.startswith("| ") and "---" not in line
    ]
    names = [r.split("|")[1].strip() for r in rows]
    assert names == [
        "variant",
        "every error",
        "no error",
        "navigation alone",
        "sensing alone",
        "actuators alone",
        "scale error",
        "1 %",
        "2 %",
        "5 %",
        "10 %",
        "15 %",
    ]
    # The first row against a run of the same three cases here.
    plan = cdock.SweepPlan(str(REPO / "scenarios" / "sweeps" / "dispersion.toml"))
    results = cdock.sweep(plan.cases()[:3])
    docked = sum(r.summary["outcome"] == "docked" for r in results)
    held = sum(r.summary["guarantee"] == "held" for r in results)
    cells = [c.strip() for c in rows[1].split("|")]
    assert cells[2].startswith(f"{docked}/3 ") and cells[3].startswith(f"{held}/3 ")
