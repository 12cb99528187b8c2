"""Issue 21: with every error model off, each shipped scenario and sweep gives exactly what
it gave before the error models existed (tests/data/off_golden.json, commit eea6aaf): every
recorded CSV column and JSON value, to the byte."""

from __future__ import annotations

import csv
import hashlib
import json
import subprocess
from pathlib import Path
from typing import Any

import pytest

from conftest import DATA, REPO

GOLDEN: dict[str, Any] = json.loads((DATA / "off_golden.json").read_text())


def column_hashes(path: Path) -> dict[str, str]:
    with path.open(newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {
        name: hashlib.sha256("\n".join(r[i] for r in body).encode()).hexdigest()
        for i, name in enumerate(header)
    }


def leaves(value: Any, prefix: str = "") -> dict[str, str]:
    if isinstance(value, dict):
        out: dict[str, str] = {}
        for k, v in value.items():
            out.update(leaves(v, f"{prefix}.{k}" if prefix else k))
        return out
    if isinstance(value, list) and value and isinstance(value[0], (dict, list)):
        out = {}
        for i, v in enumerate(value):
            out.update(leaves(v, f"{prefix}[{i}]"))
        return out
    return {prefix: json.dumps(value)}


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
        now = column_hashes(out / file) if file.endswith(".csv") else leaves(
            json.loads((out / file).read_text())
        )
        changed = [k for k, v in recorded.items() if now.get(k) != v]
        assert not changed, f"{name}/{file}: changed {changed[:8]}"
