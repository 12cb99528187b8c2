"""run_demo, the built-in hybrid docking: documented shapes, a docking with the allocation's
columns, plain-Python summary, options, the GIL released. The module's one full run is
the fixture ``run``; the other tests cut the run or use ideal actuators."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import cdock
from conftest import SCENARIOS, long_hybrid, stopped_by_another_thread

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
#: The columns an allocated run with six thrusters adds (docs/cli.md).
ALLOCATED_SHAPES = {
    "potentials_v": (2,),
    "gun_current_a": (),
    "thruster_currents_a": (6, 2),
    "coulomb_force_rtn_n": (3,),
    "thrust_force_rtn_n": (3,),
    "charge_residual_a": (),
    "force_residual_n": (),
    "mass_flow_kg_s": (),
}
#: README: the hybrid demo docks at 31 821 s, using 11.36 mg of propellant, 8.4e-3 m/s of
#: thruster delta-v and a Coulomb impulse of 0.374 N s.
DOCK_TIME_S = 31_821.0
PROPELLANT_KG = 11.36e-6
THRUSTER_DV_MPS = 8.4e-3
COULOMB_IMPULSE_NS = 0.374


@pytest.fixture(scope="module")
def run() -> cdock.SimResult:
    return cdock.run_demo()


def test_series_have_the_documented_shapes(run: cdock.SimResult) -> None:
    s = run.series
    shapes = SERIES_SHAPES | ALLOCATED_SHAPES
    assert set(s) == set(shapes)
    n = s["t_s"].shape[0]
    assert n > 100
    for key, row_shape in shapes.items():
        assert s[key].shape == (n, *row_shape), key
    assert s["saturated"].dtype == np.bool_
    assert s["stage"].dtype == np.int64
    for key in set(shapes) - {"saturated", "stage"}:
        assert s[key].dtype == np.float64, key
        assert np.all(np.isfinite(s[key])), key
    assert np.all(np.diff(s["t_s"]) > 0)
    # Decimation: every 60 control steps of 1 s, plus the final instant.
    assert np.allclose(np.diff(s["t_s"])[:-1], 60.0)
    assert np.all(np.diff(s["stage"]) >= 0) and s["stage"][-1] == 3
    # The mass: the stages dropped and the propellant burnt so far, which only grows and
    # ends at the summary's.
    burnt = 150.0 - 10.0 * s["stage"] - s["mass_kg"]
    assert np.all(np.diff(burnt) >= -1e-12) and burnt[0] == 0.0
    assert burnt[-1] == pytest.approx(run.summary["propellant_kg"], abs=1e-12)
    # The relative state agrees with the recorded MEE through the Python building blocks.
    rel = cdock.relative_lvlh(
        cdock.cartesian_from_mee(s["target_mee"]), cdock.cartesian_from_mee(s["chaser_mee"])
    )
    np.testing.assert_allclose(rel[:, :3], s["rho_m"], atol=1e-6)
    np.testing.assert_allclose(rel[:, 3:], s["rho_dot_mps"], atol=1e-9)
    np.testing.assert_allclose(
        s["dock_error_m"], np.linalg.norm(s["rho_m"] - [0.0, -2.5, 0.0], axis=1), atol=1e-6
    )


def test_the_demo_is_the_hybrid_docking(run: cdock.SimResult) -> None:
    m = run.summary
    assert m["scenario"] == {"name": "hybrid", "source": "<built-in demo>", "controller": "ptsmc"}
    assert m["actuation"]["allocator"] == "active_set"
    assert m["actuation"]["thruster_count"] == 6
    assert m["warnings"] == []
    s = run.series
    # The potentials and the gun are used within their limits, the charge stays balanced,
    # and both potentials are zero at the end (inside 5 m).
    vc, vt = s["potentials_v"][:, 0], s["potentials_v"][:, 1]
    assert np.max(np.abs(vc)) > 1e3 and np.max(np.abs(vc)) <= 20e3 * (1 + 1e-12)
    assert np.max(np.abs(vt)) <= 20e3 * (1 + 1e-12)
    assert vc[-1] == 0.0 and vt[-1] == 0.0
    assert np.max(s["gun_current_a"]) > 0.0
    assert np.max(np.abs(s["charge_residual_a"])) < 1e-9
    assert np.max(s["thruster_currents_a"]) <= 0.5e-3 * (1 + 1e-12)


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
    assert m["propellant_kg"] == pytest.approx(PROPELLANT_KG, rel=0.01)
    assert m["thruster_delta_v_mps"] == pytest.approx(THRUSTER_DV_MPS, rel=0.01)
    assert m["coulomb_impulse_ns"] == pytest.approx(COULOMB_IMPULSE_NS, rel=0.01)
    # The mass books close: 150 kg = final + propellant + three 10 kg stages.
    assert m["final_mass_kg"] + m["propellant_kg"] + 30.0 == pytest.approx(150.0, abs=1e-12)
    assert [sep["t_s"] for sep in m["separations"]] == [9_000.0, 18_000.0, 27_000.0]
    after = [sep["mass_after_kg"] for sep in m["separations"]]
    np.testing.assert_allclose(after, [140.0, 130.0, 120.0], atol=PROPELLANT_KG)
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
    # Cut to 2 h: a timeout before T1 + T2, records every hour plus the first and last.
    sparse = cdock.run_demo(record_every=3_600, duration_s=7_200.0)
    assert list(sparse.series["t_s"]) == [0.0, 3_600.0, 7_200.0]
    assert sparse.summary["outcome"] == "timeout" and sparse.summary["guarantee"] == "undecided"
    assert sparse.summary["end_time_s"] == 7_200.0
    assert sparse.series["thruster_currents_a"].shape == (3, 6, 2)
    # Ideal actuators: the PTSMC's command as it is, no allocation (a fast full run).
    ideal = cdock.run_demo(limited=False, record_every=3_600)
    assert ideal.summary["outcome"] == "docked"
    assert ideal.summary["actuation"] is None and "potentials_v" not in ideal.series
    with pytest.raises(cdock.ScenarioError):
        cdock.run_demo(record_every=-1)
    with pytest.raises(cdock.ScenarioError) as e:
        cdock.run_demo(duration_s=0.0)
    assert e.value.key == "simulation.duration_s"


def test_run_demo_is_hybrid_toml() -> None:
    """run_demo is scenarios/hybrid.toml bit for bit (cut to 10 min), but for the source."""
    demo = cdock.run_demo(duration_s=600.0, record_every=7)
    file = cdock.run(
        cdock.Scenario(SCENARIOS / "hybrid.toml").with_overrides(
            {"simulation.duration_s": 600.0, "simulation.record_every": 7}
        )
    )
    assert demo.series.keys() == file.series.keys()
    for key, column in file.series.items():
        assert np.array_equal(demo.series[key], column), key
    assert file.summary["scenario"]["source"].endswith("hybrid.toml with overrides")
    assert demo.summary == file.summary | {
        "scenario": file.summary["scenario"] | {"source": "<built-in demo>"}
    }


def test_run_releases_the_gil() -> None:
    """While a run computes in another thread, this thread keeps running Python: it stops
    the run (``run_demo`` and ``run`` share the same interruptible call)."""
    long = long_hybrid()
    assert stopped_by_another_thread(lambda: cdock.run(long))
