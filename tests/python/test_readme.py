"""The README's Python example runs as written: every ```python block of README.md and
docs/*.md, executed in order in one namespace from a folder that holds the repository's
``scenarios`` and ``docs`` (the paths the example names), so a placeholder, a renamed
function or a run that no longer docks fails here."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import pytest

import cdock
from conftest import REPO

pytest.importorskip("matplotlib")
pytest.importorskip("distributed")

PAGES = [REPO / "README.md", *sorted((REPO / "docs").glob("*.md"))]
BLOCK = re.compile(r"^```python\n(.*?)^```", re.MULTILINE | re.DOTALL)


def blocks() -> list[tuple[str, str]]:
    return [
        (f"{page.name} block {i}", m.group(1))
        for page in PAGES
        for i, m in enumerate(BLOCK.finditer(page.read_text(encoding="utf-8")))
    ]


def test_there_is_an_example() -> None:
    assert [name for name, _ in blocks()][:1] == ["README.md block 0"]


def test_the_python_examples_run_as_written(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import matplotlib

    matplotlib.use("Agg")
    for name in ("scenarios", "docs"):
        (tmp_path / name).symlink_to(REPO / name, target_is_directory=True)
    monkeypatch.chdir(tmp_path)
    namespace: dict[str, Any] = {}
    for name, source in blocks():
        exec(compile(source, name, "exec"), namespace)
    runs = {k: v for k, v in namespace.items() if isinstance(v, cdock.SimResult)}
    # Every run the example keeps docks (the example shows the system working).
    assert {"hybrid", "run", "one", "r"} <= set(runs)
    assert {k: v.summary["outcome"] for k, v in runs.items()} == {k: "docked" for k in runs}
    # The figures it quotes.
    closer = cdock.run(namespace["closer"])
    assert closer.summary["guarantee"] == "held"
    assert closer.summary["docking_time_s"] == pytest.approx(22_064, abs=0.5)
    assert namespace["closer"].warnings == []
    phi = cdock.maxwellian_floating_potential(
        n_e=1.12e6, t_e=12e3, n_i=2.36e5, t_i=29.5e3, area_m2=4 * 3.141592653589793
    ).phi_v
    assert float(phi) == pytest.approx(-46_955, abs=0.5)
    assert namespace["design"]["found"] is True
    assert (tmp_path / "figures").is_dir()
