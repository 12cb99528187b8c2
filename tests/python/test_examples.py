"""examples/ run as scripts (fast settings), so that they cannot rot."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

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
    assert "staged against unstaged" in out and "thrusters-only against boosted authority" in out
    assert out.count("variant  ") == 2  # two tables with their header
    rows = {line.split("  ")[0]: line for line in out.splitlines() if "  " in line}
    # The README's numbers: the demo docks at 8.84 h with 9.43e-3 m/s, guarantee held;
    # thrusters only at 10 h saturates (guarantee void); at 20 h it docks unsaturated.
    demo = rows["staged, boosted (demo)"]
    assert "docked" in demo and "8.84 h" in demo and "9.430e-03" in demo and "held" in demo
    assert "docked" in rows["unstaged, boosted"] and "8.93 h" in rows["unstaged, boosted"]
    assert "void_saturated" in rows["staged, thrusters only, T1 = T2 = 10 h"]
    twenty = rows["staged, thrusters only, T1 = T2 = 20 h"]
    assert "docked" in twenty and "0.0 %" in twenty and "held" in twenty
    pngs = sorted(p.relative_to(tmp_path).as_posix() for p in tmp_path.rglob("*.png"))
    assert "comparison_1.png" in pngs and "comparison_2.png" in pngs
    assert "variant_1/trajectory.png" in pngs
