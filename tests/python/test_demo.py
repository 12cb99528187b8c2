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
#: Regression pin: the code's own output, not a reference. The README's figures of the
#: hybrid demo (docks at 31 821 s, using 11.36 mg of propellant, 8.4e-3 m/s of thruster
#: delta-v and a Coulomb impulse of 0.374 N s; peak demand 7.6e-7 m/s^2), which are the
#: run's output at commit 926fd84 rounded, each with half a unit of its last printed digit:
#: a check that the README still describes the run. The independent checks of these
#: numbers are test_the_demo_totals_are_the_integrals_of_its_records (propellant, delta-v,
#: impulse, peak demand) and test_the_demo_docks_when_ideal_actuators_do (docking time).
README_PIN = {
    "end_time_s": (31_821.0, 0.5),
    "propellant_kg": (11.36e-6, 0.005e-6),
    "thruster_delta_v_mps": (8.4e-3, 0.05e-3),
    "coulomb_impulse_ns": (0.374, 0.0005),
    "peak_demand_mps2": (7.6e-7, 0.05e-7),
}
#: The double epsilon, 2.2e-16.
EPS = float(np.finfo(np.float64).eps)
#: Chaser mass at the start, kg: the mass book's round-off is a few EPS of it.
MASS_0_KG = 150.0
#: GEO radius, m: inertial positions (and what is computed from them) carry EPS of it.
R_GEO_M = 42_164e3
#: The demo's thrusters: q/m (C/kg) and V_th (V) (scenarios/hybrid.toml).
Q_OVER_M = 5e5
V_TH_V = 1500.0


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
    # (The subtraction from 150 kg rounds to 4 EPS of it: measured 0.1.)
    book = 4 * EPS * MASS_0_KG
    burnt = MASS_0_KG - 10.0 * s["stage"] - s["mass_kg"]
    assert np.all(np.diff(burnt) >= -book) and burnt[0] == 0.0
    assert burnt[-1] == pytest.approx(run.summary["propellant_kg"], rel=0, abs=book)
    # The relative state agrees with the recorded MEE through the Python building blocks,
    # to the round-off of inertial states at GEO, 4 EPS |r| and 8 EPS |v| as in
    # test_orbit.py (measured 0: the same functions).
    rel = cdock.relative_lvlh(
        cdock.cartesian_from_mee(s["target_mee"]), cdock.cartesian_from_mee(s["chaser_mee"])
    )
    v_geo = np.sqrt(cdock.MU_EARTH_M3_S2 / R_GEO_M)
    np.testing.assert_allclose(rel[:, :3], s["rho_m"], rtol=0, atol=4 * EPS * R_GEO_M)
    np.testing.assert_allclose(rel[:, 3:], s["rho_dot_mps"], rtol=0, atol=8 * EPS * v_geo)
    np.testing.assert_allclose(
        s["dock_error_m"],
        np.linalg.norm(s["rho_m"] - [0.0, -2.5, 0.0], axis=1),
        rtol=0,
        atol=8 * EPS * 50.0,  # a norm of a difference of vectors up to 50 m: measured 0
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
    # The active-set allocator holds its bounds to rounding (measured: exactly at 20 kV).
    assert np.max(np.abs(vc)) > 1e3 and np.max(np.abs(vc)) <= 20e3 * (1 + 4 * EPS)
    assert np.max(np.abs(vt)) <= 20e3 * (1 + 4 * EPS)
    assert vc[-1] == 0.0 and vt[-1] == 0.0
    assert np.max(s["gun_current_a"]) > 0.0
    # The balance sums a dozen currents up to the gun's 3 mA: round-off 32 EPS of that,
    # 2.1e-17 A (measured 1.6e-19 A here, 2.7e-18 A over random demands in
    # test_allocation.py).
    assert np.max(np.abs(s["charge_residual_a"])) <= 32 * EPS * 3e-3
    assert np.max(s["thruster_currents_a"]) <= 0.5e-3 * (1 + 4 * EPS)


def test_the_demo_docks(run: cdock.SimResult) -> None:
    m = run.summary
    assert m["outcome"] == "docked"
    assert m["guarantee"] == "held" and m["guarantee_time_s"] == 72_000.0
    assert m["saturated_steps"] == 0 and m["saturated_fraction"] == 0.0
    # Docked inside the 5 cm tolerance: the event is located to 1e-9 s (a few pm at the
    # final speed), the distance computed from inertial states to 4 EPS |r|.
    assert m["final_position_error_m"] <= 0.05 + 4 * EPS * R_GEO_M
    assert m["final_velocity_error_mps"] < 1e-3
    assert m["min_distance_m"] > 2.0  # never touched
    # The mass books close: 150 kg = final + propellant + three 10 kg stages (measured 0).
    book = 4 * EPS * MASS_0_KG
    assert m["final_mass_kg"] + m["propellant_kg"] + 30.0 == pytest.approx(
        MASS_0_KG, rel=0, abs=book
    )
    assert [sep["t_s"] for sep in m["separations"]] == [9_000.0, 18_000.0, 27_000.0]
    after = [sep["mass_after_kg"] for sep in m["separations"]]
    np.testing.assert_allclose(after, [140.0, 130.0, 120.0], rtol=0, atol=m["propellant_kg"])
    assert run.series["dock_error_m"][-1] == m["final_position_error_m"]
    assert "outcome=docked" in repr(run)


def test_regression_pin_the_readme_figures(run: cdock.SimResult) -> None:
    """Regression pin (README_PIN): the README's figures are the run's, to their digits."""
    for key, (figure, half_digit) in README_PIN.items():
        assert run.summary[key] == pytest.approx(figure, rel=0, abs=half_digit), key


def test_the_demo_totals_are_the_integrals_of_its_records() -> None:
    """Every control step recorded: each emitter polarity not cut off (V_eff = V_th + s V_c
    > 0) with current I burns I/(q/m) kg/s and thrusts I sqrt(2 V_eff/(q/m)) N along its
    axis (chaser body = RTN); a command is held to the next record. So the propellant is
    the sum of flow times hold, the separations leave 150 - 10 n kg less the propellant so
    far, the thruster delta-v is the sum of |thrust|/mass times hold and the Coulomb
    impulse that of |Coulomb force| times hold; the peak demand is the largest demand."""
    full = cdock.run_demo(record_every=1)
    s, m = full.series, full.summary
    assert s["t_s"].shape[0] == m["control_steps"] + 1
    v_c = s["potentials_v"][:, 0]
    currents = s["thruster_currents_a"]  # (N, 6, 2): [I+, I-] of the emitters +-x, +-y, +-z
    v_eff = V_TH_V + np.array([1.0, -1.0])[None, :] * v_c[:, None]  # (N, 2)
    on = v_eff > 0
    assert np.all(currents[~np.repeat(on[:, None, :], 6, axis=1)] == 0.0), "cut off"
    flow = np.sum(currents, axis=(1, 2)) / Q_OVER_M
    per_emitter = np.sum(currents * np.sqrt(2 * np.clip(v_eff, 0, None) / Q_OVER_M)[:, None], 2)
    thrust = per_emitter[:, 0::2] - per_emitter[:, 1::2]  # +axis minus -axis emitters
    # Per record, a dozen terms: 16 EPS (measured 2.5 EPS for the flow, 0 for the thrust).
    np.testing.assert_allclose(s["mass_flow_kg_s"], flow, rtol=16 * EPS, atol=0)
    size = np.sum(per_emitter, axis=1, keepdims=True)
    assert np.all(np.abs(s["thrust_force_rtn_n"] - thrust) <= 16 * EPS * size)
    # Sums of 31 822 positive terms: another order of summation moves them by about
    # sqrt(n) EPS = 4e-14 (n EPS = 7e-12 at worst); to 1e-12 (measured 4.6e-15, numpy
    # summing pairwise where the run sums in order; 0 for the propellant's cumsum).
    hold = np.diff(s["t_s"])
    used = np.concatenate([[0.0], np.cumsum(flow[:-1] * hold)])
    assert m["propellant_kg"] == pytest.approx(used[-1], rel=1e-12, abs=0)
    dv = np.sum(np.linalg.norm(s["thrust_force_rtn_n"][:-1], axis=1) / s["mass_kg"][:-1] * hold)
    assert m["thruster_delta_v_mps"] == pytest.approx(dv, rel=1e-12, abs=0)
    impulse = np.sum(np.linalg.norm(s["coulomb_force_rtn_n"][:-1], axis=1) * hold)
    assert m["coulomb_impulse_ns"] == pytest.approx(impulse, rel=1e-12, abs=0)
    for sep in m["separations"]:
        (k,) = np.flatnonzero(s["t_s"] == sep["t_s"])
        assert sep["mass_after_kg"] == pytest.approx(
            MASS_0_KG - 10.0 * sep["n"] - used[k], rel=0, abs=4 * EPS * MASS_0_KG
        )
    demand = np.linalg.norm(s["demand_rtn_mps2"], axis=1)
    assert m["peak_demand_mps2"] == np.max(demand[:-1]) == demand[0]


def test_the_demo_docks_when_ideal_actuators_do(run: cdock.SimResult) -> None:
    """The allocator meets the demand exactly (zero force residual), so the hybrid docking
    is the ideal-actuator docking of the same controller but for what the holds keep
    constant (the ideal run holds the acceleration over each 1 s step, the allocated one
    potentials and currents): 0.108 s apart, to 1 s. Both within T1 + T2 = 72 000 s."""
    assert np.all(run.series["force_residual_n"] == 0.0)
    ideal = cdock.run_demo(limited=False, record_every=3_600)
    assert ideal.summary["outcome"] == "docked"
    assert run.summary["end_time_s"] == pytest.approx(ideal.summary["end_time_s"], rel=0, abs=1.0)
    assert max(run.summary["end_time_s"], ideal.summary["end_time_s"]) <= 72_000.0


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
