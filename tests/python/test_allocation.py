"""cdock.Allocator: the demanded force to potentials, gun and emitter currents. Every
allocation is checked against the physics computed independently here (the bound Coulomb
and electrospray models, the charge balance written out), not against the allocator's own
numbers."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np
import pytest

import cdock

#: The hybrid demo (docs/model.md section 12), written out here.
I_MAX_A = 0.5e-3
V_TH_V = 1500.0
Q_OVER_M = 5e5
V_MAX_V = 20e3
GUN_MAX_A = 3e-3
DEBYE_M = 200.0
#: The double epsilon, 2.2e-16.
EPS = float(np.finfo(np.float64).eps)
#: Round-off of a charge balance of a dozen currents up to the gun's 3 mA, A: 32 EPS of
#: that, 2.1e-17 A (measured 2.7e-18 A over the 300 random demands below).
CHARGE_ROUND_OFF_A = 32 * EPS * GUN_MAX_A


def demands(n: int, seed: int) -> tuple[np.ndarray[Any, Any], np.ndarray[Any, Any]]:
    """n demands of ~30 uN per axis (within the ~147 uN per-axis reach of the six-axis
    layout at +20 kV) and target positions 2.5 to 60 m away in random directions (chaser
    RTN)."""
    rng = np.random.default_rng(seed)
    direction = rng.normal(size=(n, 3))
    direction /= np.linalg.norm(direction, axis=1, keepdims=True)
    target = direction * rng.uniform(2.5, 60.0, size=(n, 1))
    force = rng.normal(size=(n, 3)) * 3e-5
    return force, target


def independent_force(a: cdock.Allocation, target: np.ndarray[Any, Any]) -> np.ndarray[Any, Any]:
    """Coulomb force (Debye model at the allocated potentials) plus the thrust of every
    emitter from its currents, per row, from the separately bound physics functions."""
    n = len(target)
    coulomb = cdock.coulomb_force(
        target,
        np.zeros((n, 3)),
        a.target_potential_v,
        a.chaser_potential_v,
        "debye",
        debye_length_m=DEBYE_M,
    ).force_eci_n  # the frame is whatever the positions are in: here chaser RTN
    directions = cdock.Allocator().thruster_directions_body
    thrust = np.zeros((n, 3))
    for j in range(directions.shape[0]):
        for k, kappa in enumerate((1, -1)):
            out = cdock.electrospray_thrust(
                a.thruster_currents_a[:, j, k],
                a.chaser_potential_v,
                np.full(n, kappa),
                v_th_v=V_TH_V,
                q_over_m=Q_OVER_M,
            )
            thrust += out.thrust_n[:, None] * directions[j]
    total: np.ndarray[Any, Any] = coulomb + thrust
    return total


def test_the_default_is_the_hybrid_demo() -> None:
    a = cdock.Allocator()
    assert a.kind == "active_set"
    assert a.thruster_count == 6
    np.testing.assert_array_equal(
        a.thruster_directions_body, np.repeat(np.eye(3), 2, axis=0) * np.tile([1, -1], 3)[:, None]
    )
    assert a.chaser_voltage_limit_v == V_MAX_V and a.target_voltage_max_v == V_MAX_V


def test_allocations_meet_force_and_charge_balance_within_every_limit() -> None:
    force, target = demands(300, seed=1)
    a = cdock.Allocator().allocate(force, target)
    assert a.feasible.all()
    np.testing.assert_array_equal(a.residual_n, 0.0)
    # Force balance, recomputed from the potentials and currents.
    achieved = independent_force(a, target)
    # The same physics summed in another order: to 64 EPS of the demand (measured 3 EPS;
    # the Coulomb force and the thrust may partly cancel).
    err = np.linalg.norm(achieved - force, axis=1) / np.linalg.norm(force, axis=1)
    assert err.max() <= 64 * EPS, err.max()
    # Charge balance: emitted positive ions remove charge, negative ions and the electron
    # gun (s_g = -1) ... sum (I+ - I-) + s_g I_g = I_env = 0.
    i_plus, i_minus = a.thruster_currents_a[..., 0], a.thruster_currents_a[..., 1]
    net = i_plus.sum(axis=1) - i_minus.sum(axis=1) - a.gun_current_a
    assert np.abs(net).max() <= CHARGE_ROUND_OFF_A
    # Limits, held to rounding.
    assert (a.thruster_currents_a >= 0).all()
    assert ((i_plus + i_minus) <= I_MAX_A * (1 + 4 * EPS)).all()
    assert (np.abs(a.chaser_potential_v) <= V_MAX_V).all()
    assert (np.abs(a.target_potential_v) <= V_MAX_V).all()
    assert ((a.gun_current_a >= 0) & (a.gun_current_a <= GUN_MAX_A * (1 + 4 * EPS))).all()
    # Propellant flow = emitted current / (q/m): a sum of twelve, to 16 EPS (measured 1.5).
    np.testing.assert_allclose(
        a.mass_flow_kg_s, a.thruster_currents_a.sum(axis=(1, 2)) / Q_OVER_M, rtol=16 * EPS
    )
    # The Coulomb force is along the line of centres (to 8 EPS; measured 0.7 EPS).
    cross = np.cross(a.coulomb_force_rtn_n, target)
    size = np.linalg.norm(target, axis=1) * np.linalg.norm(a.coulomb_force_rtn_n, axis=1)
    assert (np.linalg.norm(cross, axis=1) <= 8 * EPS * size).all()


def test_a_batch_equals_a_loop_over_rows() -> None:
    force, target = demands(40, seed=2)
    alloc = cdock.Allocator()
    batch = alloc.allocate(force, target).as_dict()
    for i in range(len(force)):
        one = alloc.allocate(force[i], target[i]).as_dict()
        for key, value in one.items():
            np.testing.assert_array_equal(batch[key][i], value, err_msg=key)
    # A single target broadcasts over a batch of forces.
    fixed = alloc.allocate(force, target[0])
    np.testing.assert_array_equal(
        fixed.chaser_potential_v[3], alloc.allocate(force[3], target[0]).chaser_potential_v
    )


def test_one_allocator_shared_by_threads_gives_each_call_its_own_result() -> None:
    """Issue 24 (class 7): 8 threads share one Allocator, 2,400 calls of single rows and
    small and large (interruptible) batches; every call returns what an allocator of its
    own returns, bit for bit, and none raises. On main 600 to 1,500 of 2,400 such calls
    raised pyo3's ``RuntimeError: Already borrowed``."""
    force, target = demands(64, seed=3)
    own = cdock.Allocator()
    expected = own.allocate(force, target).as_dict()
    shared = cdock.Allocator()

    def call(k: int) -> tuple[int, dict[str, Any]]:
        i = k % len(force)
        if k % 3 == 0:  # the whole batch: 64 rows, the interruptible path
            return -1, shared.allocate(force, target).as_dict()
        return i, shared.allocate(force[i : i + 1], target[i : i + 1]).as_dict()

    with ThreadPoolExecutor(max_workers=8) as pool:
        results = list(pool.map(call, range(2_400)))
    assert len(results) == 2_400
    for i, got in results:
        for key, value in got.items():
            want = expected[key] if i < 0 else expected[key][i : i + 1]
            np.testing.assert_array_equal(value, want, err_msg=key)
    assert shared.kind == own.kind and shared.thruster_count == own.thruster_count


def test_held_potential_and_potential_difference_limit() -> None:
    alloc = cdock.Allocator()
    force, target = np.array([2e-5, -1e-5, 0.0]), np.array([0.0, 8.0, 0.0])
    held = alloc.allocate(force, target, chaser_potential_v=5e3)
    assert held.chaser_potential_v == 5e3
    assert held.feasible
    # At -5 kV positive ions cannot leave (V_eff = V_th - 5 kV < 0) and negative ions and
    # the electron gun both raise the charge: no current can flow without unbalancing it.
    # Only the Coulomb force acts, along the line of centres (T): it meets the T component,
    # the R component is the residual.
    stuck = alloc.allocate(force, target, chaser_potential_v=-5e3)
    assert not stuck.feasible
    assert np.abs(stuck.thruster_currents_a).max() < 1e-20
    assert stuck.gun_current_a == 0.0
    # An infeasible step minimises the residual plus delta = 1e-8 (scaled) times the
    # objective (crates/cdock-core/src/allocation/active_set.rs), so the component it can
    # meet is met to about delta: measured 1.0e-8 of it; to 2e-8. The residual is then the
    # unmet R component, plus (1e-8 F_T)^2/(2 F_R) = 1e-17 of it: to 4 EPS (measured 0).
    assert stuck.coulomb_force_rtn_n[1] == pytest.approx(force[1], rel=2e-8, abs=0)
    assert stuck.residual_n == pytest.approx(abs(force[0]), rel=4 * EPS, abs=0)
    equal = alloc.allocate(force, target, max_potential_difference_v=0.0)
    assert abs(equal.target_potential_v - equal.chaser_potential_v) <= 1e-9
    assert equal.feasible
    # The physics recomputed: to 64 EPS of the demand, as above (measured 1.7e-16 of it).
    np.testing.assert_allclose(
        independent_force(
            alloc.allocate(force[None], target[None], max_potential_difference_v=0.0), target[None]
        )[0],
        force,
        rtol=0,
        atol=64 * EPS * np.linalg.norm(force),
    )


def test_an_unreachable_demand_is_met_as_closely_as_possible() -> None:
    force, target = np.array([5e-3, 0.0, 0.0]), np.array([0.0, 20.0, 0.0])
    a = cdock.Allocator().allocate(force, target)
    assert not a.feasible
    # The same norm of a difference: to 8 EPS (measured 0).
    assert a.residual_n == pytest.approx(np.linalg.norm(force - a.force_rtn_n), rel=8 * EPS, abs=0)
    assert a.residual_n > 4e-3


def test_allocators_from_scenarios() -> None:
    zero = cdock.Scenario.from_dict(
        {
            "actuator": {"limit": "allocated"},
            "allocation": {
                "chaser_voltage_max_v": 0.0,
                "target_voltage_max_v": 0.0,
                "gun": {"kind": "none"},
            },
        }
    )
    force = np.array([1e-5, 2e-5, -3e-5])
    a = cdock.Allocator(zero).allocate(force, [0.0, 10.0, 0.0])
    assert a.chaser_potential_v == 0.0 and a.target_potential_v == 0.0
    np.testing.assert_array_equal(a.coulomb_force_rtn_n, 0.0)
    # Thrusters only, no gun, at V_c = 0: each axis pushes with equal I+ and I- on one
    # emitter (charge balance), c0 = sqrt(2 V_th / (q/m)) per ampere.
    c0 = np.sqrt(2 * V_TH_V / Q_OVER_M)
    per_axis = np.abs(force) / (2 * c0)
    active = a.thruster_currents_a.reshape(3, 2, 2).max(axis=1)
    # To 16 EPS (measured 3 EPS).
    np.testing.assert_allclose(active, np.repeat(per_axis[:, None], 2, axis=1), rtol=16 * EPS)

    simplified = cdock.Scenario.from_dict(
        {"actuator": {"limit": "allocated"}, "allocation": {"allocator": "simplified"}}
    )
    assert cdock.Allocator(simplified).kind == "simplified"
    clarabel = cdock.Scenario.from_dict(
        {"actuator": {"limit": "allocated"}, "allocation": {"allocator": "clarabel"}}
    )
    ref = cdock.Allocator(clarabel).allocate([2e-5, 0.0, 1e-5], [0.0, 6.0, 0.0])
    ours = cdock.Allocator().allocate([2e-5, 0.0, 1e-5], [0.0, 6.0, 0.0])
    assert ref.feasible and ours.feasible
    assert float(ours.objective) <= float(ref.objective) * (1 + 1e-6)

    # The defaults are allocated (the hybrid docking); the per-axis limit has no allocator.
    with pytest.raises(cdock.ScenarioError, match=r"actuator\.limit") as e:
        cdock.Allocator(cdock.Scenario.from_dict({"actuator": {"limit": "thrusters"}}))
    assert e.value.key == "actuator.limit"


@pytest.mark.parametrize(
    ("kwargs", "error", "pattern"),
    [
        ({"force_rtn_n": [np.nan, 0.0, 0.0]}, cdock.ModelError, "finite"),
        ({"target_from_chaser_rtn_m": [0.0, 1.5, 0.0]}, cdock.ModelError, "intersect"),
        ({"force_rtn_n": [1.0, 2.0]}, cdock.ShapeError, r"shape \(3,\) or \(N, 3\)"),
        (
            {"force_rtn_n": np.zeros((2, 3)), "target_from_chaser_rtn_m": np.ones((3, 3)) * 9},
            cdock.ShapeError,
            "same number of rows",
        ),
        ({"max_potential_difference_v": -1.0}, cdock.ModelError, ">= 0"),
        ({"chaser_potential_v": 3e4}, cdock.ModelError, "V_c"),
        ({"force_rtn_n": "north"}, TypeError, "force_rtn_n"),
    ],
)
def test_bad_input_raises_the_documented_exception(
    kwargs: dict[str, Any], error: type[Exception], pattern: str
) -> None:
    args: dict[str, Any] = {"force_rtn_n": [1e-5, 0.0, 0.0], "target_from_chaser_rtn_m": [0, 9, 0]}
    args.update(kwargs)
    with pytest.raises(error, match=pattern):
        cdock.Allocator().allocate(**args)


def test_the_eq71_mode_warns_with_its_largest_charge_residual() -> None:
    """allocator = "simplified" keeps no charge balance: its run summary warns with the
    run's largest charge-balance residual, which is the largest net current into the chaser
    recomputed here from the recorded currents (every step recorded); the charge-balanced
    allocators and ideal actuation do not warn."""
    text = (
        '[actuator]\nlimit = "allocated"\n[allocation]\nallocator = "{}"\n'
        "[simulation]\nduration_s = 120.0\nrecord_every = 1\n"
    )
    scenario = cdock.Scenario.from_toml(text.format("simplified"))
    assert scenario.warnings == []  # nothing to report before the run
    eq71 = cdock.run(scenario)
    s = eq71.series
    i_plus, i_minus = s["thruster_currents_a"][..., 0], s["thruster_currents_a"][..., 1]
    net = i_plus.sum(axis=1) - i_minus.sum(axis=1) - s["gun_current_a"]
    largest = float(np.abs(net).max())
    assert largest > 1e-5  # far from balanced
    # A sum of thirteen currents in another order: to 16 EPS (measured 0).
    assert eq71.summary["max_charge_residual_a"] == pytest.approx(largest, rel=16 * EPS, abs=0)
    [warning] = eq71.summary["warnings"]
    assert 'allocator = "simplified"' in warning and "keeps no charge balance" in warning
    shown = warning.split("residual of this run is ")[1].split(" ")[0]
    assert float(shown) == eq71.summary["max_charge_residual_a"]
    for allocator in ("active_set", "clarabel"):
        balanced = cdock.run(cdock.Scenario.from_toml(text.format(allocator)))
        assert balanced.summary["warnings"] == [], allocator
    assert cdock.run_demo(limited=False, duration_s=60.0).summary["warnings"] == []
