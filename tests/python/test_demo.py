"""run_demo: documented shapes, a docking, plain-Python summary, the GIL released."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import cdock
from conftest import ticks_during

#: Column -> per-row shape of SimResult.series (documented in its docstring).
SERIES_SHAPES = {
    "t_s": (),
    "target_mee": (6,),
    "chaser_mee": (6,),
    "rho_m": (3,),
    "rho_dot_mps": (3,),
    "dock_error_m": (),
    "xi": (6,),
    "sigma": (3,),
    "u_rtn_mps2": (3,),
    "demand_rtn_mps2": (3,),
    "saturated": (),
    "mass_kg": (),
    "stage": (),
}
#: README: the demo docks at 31 820 s.
DOCK_TIME_S = 31_820.0


@pytest.fixture(scope="module")
def run() -> cdock.SimResult:
    return cdock.run_demo()


def test_series_have_the_documented_shapes(run: cdock.SimResult) -> None:
    s = run.series
    assert set(s) == set(SERIES_SHAPES)
    n = s["t_s"].shape[0]
    assert n > 100
    for key, row_shape in SERIES_SHAPES.items():
        assert s[key].shape == (n, *row_shape), key
    assert s["saturated"].dtype == np.bool_
    assert s["stage"].dtype == np.int64
    for key in set(SERIES_SHAPES) - {"saturated", "stage"}:
        assert s[key].dtype == np.float64, key
        assert np.all(np.isfinite(s[key])), key
    assert np.all(np.diff(s["t_s"]) > 0)
    # Decimation: every 60 control steps of 1 s, plus the final instant.
    assert np.allclose(np.diff(s["t_s"])[:-1], 60.0)
    assert np.all(np.diff(s["stage"]) >= 0) and s["stage"][-1] == 3
    np.testing.assert_allclose(s["mass_kg"], 150.0 - 10.0 * s["stage"])
    # The relative state agrees with the recorded MEE through the Python building blocks.
    rel = cdock.relative_lvlh(
        cdock.cartesian_from_mee(s["target_mee"]), cdock.cartesian_from_mee(s["chaser_mee"])
    )
    np.testing.assert_allclose(rel[:, :3], s["rho_m"], atol=1e-6)
    np.testing.assert_allclose(rel[:, 3:], s["rho_dot_mps"], atol=1e-9)
    np.testing.assert_allclose(
        s["dock_error_m"], np.linalg.norm(s["rho_m"] - [0.0, -2.5, 0.0], axis=1), atol=1e-6
    )


def test_the_demo_docks(run: cdock.SimResult) -> None:
    m = run.summary
    assert m["outcome"] == "docked"
    assert m["end_time_s"] == pytest.approx(DOCK_TIME_S, abs=5.0)
    assert m["guarantee"] == "held" and m["guarantee_time_s"] == 72_000.0
    assert m["saturated_steps"] == 0 and m["saturated_fraction"] == 0.0
    assert m["final_position_error_m"] <= 0.05 + 1e-6
    assert m["final_velocity_error_mps"] < 1e-3
    assert m["min_distance_m"] > 2.0  # never touched
    assert m["peak_demand_mps2"] == pytest.approx(7.6e-7, rel=0.01)
    assert m["delta_v_mps"] == pytest.approx(9.43e-3, rel=0.01)
    assert m["final_mass_kg"] == 120.0
    assert [sep["t_s"] for sep in m["separations"]] == [9_000.0, 18_000.0, 27_000.0]
    assert [sep["mass_after_kg"] for sep in m["separations"]] == [140.0, 130.0, 120.0]
    assert run.series["dock_error_m"][-1] == pytest.approx(m["final_position_error_m"], abs=1e-6)
    assert "outcome=docked" in repr(run)


def test_summary_holds_plain_python_values(run: cdock.SimResult) -> None:
    plain = (str, float, int, bool, list, dict, type(None))
    for key, value in run.summary.items():
        assert type(value) in plain, (key, type(value))
    for sep in run.summary["separations"]:
        assert type(sep["n"]) is int and type(sep["t_s"]) is float
        assert [type(x) for x in sep["dv_rtn_mps"]] == [float, float, float]
    assert type(run.summary["control_steps"]) is int


def test_results_pickle(run: cdock.SimResult) -> None:
    copy = pickle.loads(pickle.dumps(run))
    assert copy.summary == run.summary
    assert copy.series.keys() == run.series.keys()
    for key, column in run.series.items():
        assert np.array_equal(copy.series[key], column), key


def test_options() -> None:
    sparse = cdock.run_demo(record_every=3_600)
    assert sparse.series["t_s"].shape[0] < 12
    ideal = cdock.run_demo(limited=False, record_every=3_600)
    assert ideal.summary["outcome"] == "docked"
    with pytest.raises(cdock.ScenarioError):
        cdock.run_demo(record_every=-1)


def test_run_releases_the_gil() -> None:
    """While a run computes in another thread, this thread keeps running Python."""
    inside, seconds = ticks_during(lambda: cdock.run_demo(record_every=10_000))
    # Holding the GIL for the ~0.1-2 s run would leave (almost) no ticks inside it.
    assert inside > 1_000, (inside, seconds)
