"""examples/tour.ipynb runs top to bottom in a real Jupyter kernel (nbclient, ipykernel)
from examples/, as a reader opens it, and leaves its figures as outputs."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from conftest import REPO

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")

TOUR = REPO / "examples" / "tour.ipynb"


def test_the_tour_runs_and_draws_its_figures(tmp_path: Path) -> None:
    nb = nbformat.read(TOUR, as_version=4)
    assert all(not c.get("outputs") for c in nb.cells if c.cell_type == "code"), (
        "the committed notebook carries outputs: clear them (Jupyter: Edit > Clear outputs)"
    )
    client = nbclient.NotebookClient(
        nb,
        timeout=600,
        kernel_name="python3",
        resources={"metadata": {"path": str(TOUR.parent)}},
    )
    client.execute()  # raises CellExecutionError, naming the cell, on any error
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    figures = [o for o in outputs if "image/png" in o.get("data", {})]
    # Trajectory, error, potentials, plasma, dispersion and allocation: six figures.
    assert len(figures) >= 6, [o.output_type for o in outputs]
    text = "".join(o.get("text", "") for o in outputs if o.output_type == "stream")
    assert "outcome docked" in text, text
    (tmp_path / "tour.executed.ipynb").write_text(json.dumps(nb), encoding="utf-8")
