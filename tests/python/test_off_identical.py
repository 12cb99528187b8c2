"""Issue 21: with every error model off, each shipped scenario and sweep gives exactly what
it gave before the error models existed (tests/data/off_golden.json, commit eea6aaf): every
recorded CSV column and JSON value, to the byte."""

from __future__ import annotations

import importlib.util
import json
import subprocess
from pathlib import Path
from typing import Any

import pytest

from conftest import DATA, REPO

GOLDEN: dict[str, Any] = json.loads((DATA / "off_golden.json").read_text())


def _golden_module() -> Any:
    """tests/data/make_off_golden.py, whose flattening (CSV column hashes, JSON leaves) the
    comparison uses: one implementation for writing and checking."""
    spec = importlib.util.spec_from_file_location("make_off_golden", DATA / "make_off_golden.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


MAKE = _golden_module()


def command(name: str) -> list[str]:
    if name == "builtin":
        return ["run"]
    if name.startswith("sweep_"):
        return ["sweep", f"scenarios/sweeps/{name.removeprefix('sweep_')}.toml"]
    return ["run", f"scenarios/{name}.toml"]


@pytest.mark.parametrize("name", sorted(GOLDEN))
def test_shipped_outputs_are_unchanged(name: str, cdock_bin: Path, tmp_path: Path) -> None:
    out = tmp_path / name
    # From the repository root, as the golden files were written (summary.json names the
    # scenario file by its relative path).
    subprocess.run(
        [str(cdock_bin), *command(name), "--out", str(out)],
        cwd=REPO,
        check=True,
        capture_output=True,
    )
    for file, recorded in GOLDEN[name].items():
        now = (
            MAKE.column_hashes(out / file)
            if file.endswith(".csv")
            else MAKE.leaves(json.loads((out / file).read_text()))
        )
        changed = [k for k, v in recorded.items() if now.get(k) != v]
        assert not changed, f"{name}/{file}: changed {changed[:8]}"
