"""Writes off_golden.json: what the shipped scenarios and sweeps gave before the error
models existed (commit eea6aaf), so that a run with every error model off can be checked
against it bit for bit.

For every results file it keeps the SHA-256 of each CSV column's text (header and cells,
joined by newlines) and the JSON summary's leaves (key path -> value as text). New columns
and keys may be added later; the ones recorded here must stay identical.

Usage: python make_off_golden.py RESULTS_ROOT > off_golden.json, where RESULTS_ROOT holds
one folder per scenario (`cdock run scenarios/X.toml --out ROOT/X`, and `builtin` for
`cdock run` without a file) and per sweep (`cdock sweep scenarios/sweeps/X.toml --out
ROOT/sweep_X`).
"""

from __future__ import annotations

import csv
import hashlib
import json
import sys
from pathlib import Path
from typing import Any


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


def main(root: Path) -> None:
    golden: dict[str, Any] = {}
    for folder in sorted(p for p in root.iterdir() if p.is_dir()):
        entry: dict[str, Any] = {}
        for name in ("timeseries.csv", "cases.csv"):
            if (folder / name).exists():
                entry[name] = column_hashes(folder / name)
        for name in ("summary.json", "stats.json"):
            if (folder / name).exists():
                entry[name] = leaves(json.loads((folder / name).read_text()))
        golden[folder.name] = entry
    json.dump(golden, sys.stdout, indent=1, sort_keys=True)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main(Path(sys.argv[1]))
