"""Predefined-time functions and the controllers' step against closed forms and the Rust
demo numbers."""

from __future__ import annotations

import inspect
import math
import pickle

import numpy as np
import pytest

import cdock
from conftest import SCENARIOS

# The demo of docs/model.md section 12, restated here from the model notes (not from the code).
T1_S = T2_S = 36_000.0
M1Q1, M2Q2 = 0.45, 0.8
GAMMA_MPS2 = 1e-8
BOUNDARY_LAYER = 0.01
OFFSET_LVLH_M = np.array([0.0, -50.0, 0.0])
DOCK_LVLH_M = np.array([0.0, -2.5, 0.0])  # R_t + R_c + 0.5 m behind on V-bar
LENGTH_SCALE_M = float(np.linalg.norm(OFFSET_LVLH_M - DOCK_LVLH_M))  # 47.5 m
MASS_KG = 150.0
#: The double epsilon, 2.2e-16.
EPS = float(np.finfo(np.float64).eps)
#: GEO radius of the demo target, m.
R_GEO_M = 42_164e3
#: The demo's chaser state is built through inertial states, whose last bit is EPS R_GEO
#: = 9 nm: the scaled tracking error xi = offset / L carries 4 EPS R_GEO / L = 7.9e-10
#: (measured 3.1e-10).
XI_FLOOR = 4 * EPS * R_GEO_M / LENGTH_SCALE_M
#: Step demand vs the closed form, relative: the closed form omits the drift compensation
#: (~1.4e-12 m/s^2 along R here, 1.8e-6 of the demand: second order, 2e-12, in the norm)
#: and the state's round-off XI_FLOOR moves the demand by about as much again as xi:
#: measured 3.7e-10; five times XI_FLOOR.
CLOSED_FORM_RTOL = 5 * XI_FLOOR


def phi_closed_form(x: np.ndarray, mq: float) -> np.ndarray:
    """docs/model.md section 8 with m = 1: (1/mq) exp(|x|^mq) x / |x|^mq."""
    n = np.linalg.norm(x)
    return np.asarray(np.exp(n**mq) * x / (mq * n**mq))


def demo_states() -> tuple[np.ndarray, np.ndarray]:
    """Target and chaser MEE of the demo, built here with numpy: target on the GEO orbit
    (a = 42164 km, e = 0, i = 0.05 deg), chaser 50 m behind on V-bar at rest in LVLH."""
    target_mee = cdock.mee_from_classical([42_164e3, 0.0, np.radians(0.05), 0.0, 0.0, 0.0])
    t = cdock.cartesian_from_mee(target_mee)
    r, v = t[:3], t[3:]
    h = np.cross(r, v)
    r_hat, n_hat = r / np.linalg.norm(r), h / np.linalg.norm(h)
    c_t = np.column_stack([r_hat, np.cross(n_hat, r_hat), n_hat])
    omega = h / np.dot(r, r)
    rho_eci = c_t @ OFFSET_LVLH_M
    chaser = np.concatenate([r + rho_eci, v + np.cross(omega, rho_eci)])
    return target_mee, cdock.mee_from_cartesian(chaser)


def closed_form_demand(boundary_layer: float) -> float:
    """docs/model.md section 9: |a0| = gamma |z0|/(|z0| + eps_b) + (L/(tau T2)) |Phi_2(z0)|,
    |z0| = (tau/T1) |Phi_1(xi0)|, with |xi0| = 1 (L is the initial distance)."""
    tau = M1Q1 * T1_S / math.e
    z0 = tau / T1_S * np.linalg.norm(phi_closed_form(np.array([1.0, 0, 0]), M1Q1))
    reach = (
        LENGTH_SCALE_M / (tau * T2_S) * np.linalg.norm(phi_closed_form(np.array([z0, 0, 0]), M2Q2))
    )
    return float(GAMMA_MPS2 * z0 / (z0 + boundary_layer) + reach)


def test_phi_closed_form_and_batches() -> None:
    x = np.array([0.3, -1.2, 2.0])
    np.testing.assert_allclose(cdock.phi(x, 1.0, 0.45), phi_closed_form(x, 0.45), rtol=1e-14)
    # m q is what matters: (m, q) = (2, 0.25) equals (1, 0.5).
    np.testing.assert_allclose(cdock.phi(x, 2.0, 0.25), phi_closed_form(x, 0.5), rtol=1e-14)
    assert np.array_equal(cdock.phi(np.zeros(3), 1.0, 0.5), np.zeros(3))
    batch = np.random.default_rng(5).normal(size=(200, 6))
    out = cdock.phi(batch, 1.0, 0.8, radius=1e-4)
    assert out.shape == (200, 6)
    assert np.array_equal(out, np.array([cdock.phi(row, 1.0, 0.8, radius=1e-4) for row in batch]))
    # Inside the regularisation ball Phi is linear and matches on the sphere |x| = r.
    r = 0.1
    inside = cdock.phi([0.01, 0.0], 1.0, 0.5, radius=r)
    on_sphere = cdock.phi([r, 0.0], 1.0, 0.5, radius=r)
    np.testing.assert_allclose(inside, on_sphere * 0.1, rtol=1e-14)
    assert cdock.phi(2.0, 1.0, 0.5).shape == ()


def test_settling_time_lemma_2() -> None:
    t = cdock.settling_time(1.0, 100.0, 1.0, 0.45)
    assert isinstance(t, float)
    assert t == pytest.approx(100.0 * (1 - math.exp(-1.0)), rel=1e-15)
    norms = np.array([[0.0, 0.5], [3.0, 40.0]])
    out = cdock.settling_time(norms, 10.0, 1.0, 0.5)
    assert out.shape == (2, 2)
    np.testing.assert_allclose(out, 10.0 * (1 - np.exp(-np.sqrt(norms))), rtol=1e-15)
    assert np.all(out < 10.0)
    with pytest.raises(cdock.ModelError, match="norm_x0 = -1"):
        cdock.settling_time([1.0, -1.0], 10.0, 1.0, 0.5)


def test_ptsmc_initial_demand_matches_model_closed_form() -> None:
    ctrl = cdock.Ptsmc.demo(limited=True)
    assert ctrl.params["length_scale_m"] == pytest.approx(LENGTH_SCALE_M, rel=1e-15)
    # Without the boundary layer: the controller's own closed form, and docs/model.md's (the
    # same formula in another order: 16 EPS, measured 0).
    assert ctrl.initial_demand_mps2(1.0) == pytest.approx(closed_form_demand(0.0), rel=16 * EPS)
    # README: peak demand 7.6e-7 m/s^2 (to its printed digits), below the 147 uN / 150 kg
    # authority per axis.
    assert ctrl.initial_demand_mps2() == pytest.approx(7.6e-7, rel=0, abs=0.05e-7)

    target, chaser = demo_states()
    out = ctrl.step(0.0, target, chaser, MASS_KG)
    demand = out.demand_rtn_mps2
    want = closed_form_demand(BOUNDARY_LAYER)
    assert np.linalg.norm(demand) == pytest.approx(want, rel=CLOSED_FORM_RTOL)
    # Chaser behind the docking point on V-bar: the demand points along +T (its RTN axes
    # are the target's to 50 m / R_GEO = 1.2e-6 rad, and the drift compensation adds
    # 1.8e-6 of it along R: 1 - cos of those is 2e-12; measured 1.6e-12).
    assert demand[1] / np.linalg.norm(demand) > 1 - 1e-11
    assert not out.saturated and np.array_equal(out.accel_rtn_mps2, demand)
    # The terms add up; the tracking error is the unit scaled offset, at rest.
    total = out.equivalent_rtn_mps2 + out.switching_rtn_mps2 + out.reaching_rtn_mps2
    np.testing.assert_allclose(total, demand, rtol=1e-15, atol=1e-30)
    np.testing.assert_allclose(
        out.xi[:3], (OFFSET_LVLH_M - DOCK_LVLH_M) / LENGTH_SCALE_M, rtol=0, atol=XI_FLOOR
    )
    np.testing.assert_allclose(out.xi[3:], 0.0, atol=1e-12)
    # |z0| = 1: the switching term gamma |z0|/(|z0| + eps_b), whose sensitivity to |z0| is
    # eps_b/(1 + eps_b) = 0.01 times XI_FLOOR: 8e-12 (measured 1.4e-12).
    assert np.linalg.norm(out.switching_rtn_mps2) == pytest.approx(
        GAMMA_MPS2 / (1 + BOUNDARY_LAYER), rel=0.01 * XI_FLOOR
    )


def test_ptsmc_step_matches_the_rust_demo_run() -> None:
    # The per-axis demo (the PTSMC limited to one boosted emitter per axis, as
    # Ptsmc.demo()): its first record, at t = 0.
    per_axis = cdock.Scenario(SCENARIOS / "per_axis.toml").with_overrides(
        {"simulation.duration_s": 60.0, "simulation.record_every": 100_000}
    )
    run = cdock.run(per_axis)  # first and last records only
    s = run.series
    ctrl = cdock.Ptsmc.demo()
    out = ctrl.step(
        float(s["t_s"][0]), s["target_mee"][0], s["chaser_mee"][0], float(s["mass_kg"][0])
    )
    assert np.array_equal(out.demand_rtn_mps2, s["demand_rtn_mps2"][0])
    assert np.array_equal(out.accel_rtn_mps2, s["u_rtn_mps2"][0])
    assert np.array_equal(out.xi, s["xi"][0]) and np.array_equal(out.sigma, s["sigma"][0])
    # The states built independently here agree with the demo's to round-off.
    target, chaser = demo_states()
    np.testing.assert_allclose(target, s["target_mee"][0], rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(chaser[:5], s["chaser_mee"][0][:5], rtol=1e-12, atol=1e-14)


def test_user_built_ptsmc_equals_the_demo_controller() -> None:
    demo = cdock.Ptsmc.demo(limited=True)
    p = demo.params
    keywords = set(inspect.signature(cdock.Ptsmc).parameters) - {"t1_s", "t2_s", "length_scale_m"}
    assert keywords <= set(p), keywords - set(p)
    mine = cdock.Ptsmc(p["t1_s"], p["t2_s"], p["length_scale_m"], **{k: p[k] for k in keywords})
    assert mine.params.keys() == p.keys()
    target, chaser = demo_states()
    a = demo.step(10.0, target, chaser, MASS_KG).as_dict()
    b = mine.step(10.0, target, chaser, MASS_KG).as_dict()
    for key in a:
        assert np.array_equal(a[key], b[key]), key
    # The defaults are the demo's except the geometry-dependent length scale and the limit.
    default = cdock.Ptsmc(T1_S, T2_S, LENGTH_SCALE_M)
    c = default.step(10.0, target, chaser, MASS_KG)
    assert np.array_equal(c.demand_rtn_mps2, a["demand_rtn_mps2"])
    assert default.force_max_n is None and default.guarantee_time_s == T1_S + T2_S
    np.testing.assert_allclose(default.docking_point_lvlh_m, DOCK_LVLH_M, atol=0)


def test_step_cartesian_and_saturation() -> None:
    target, chaser = demo_states()
    ctrl = cdock.Ptsmc(T1_S, T2_S, LENGTH_SCALE_M, force_max_n=[1e-5, 5e-5, 1e-5])
    mee_out = ctrl.step(0.0, target, chaser, MASS_KG)
    rv_out = ctrl.step_cartesian(
        0.0, cdock.cartesian_from_mee(target), cdock.cartesian_from_mee(chaser), MASS_KG
    )
    np.testing.assert_allclose(rv_out.demand_rtn_mps2, mee_out.demand_rtn_mps2, rtol=1e-12)
    # 5e-5 N / 150 kg = 3.3e-7 m/s^2 < 7.6e-7 demanded along T: clipped and flagged.
    assert mee_out.saturated
    assert mee_out.accel_rtn_mps2[1] == pytest.approx(5e-5 / MASS_KG, rel=1e-15)
    assert mee_out.demand_rtn_mps2[1] > mee_out.accel_rtn_mps2[1]
    assert "saturated=True" in repr(mee_out)


def test_glide_reference_starts_at_the_chaser() -> None:
    target, chaser = demo_states()
    ctrl = cdock.Ptsmc(
        T1_S, T2_S, LENGTH_SCALE_M, glide_start_lvlh_m=OFFSET_LVLH_M, glide_duration_s=20_000.0
    )
    out = ctrl.step(0.0, target, chaser, MASS_KG)
    # On the reference at t = 0 the error (and so the demand) is tiny.
    assert np.linalg.norm(out.xi[:3]) < 1e-9
    assert np.linalg.norm(out.demand_rtn_mps2) < 1e-9
    assert ctrl.params["glide_duration_s"] == 20_000.0


def test_lyapunov_at_the_reference_point_demands_only_the_equivalent_control() -> None:
    target, _ = demo_states()
    t_rv = cdock.cartesian_from_mee(target)
    at_dock = cdock.mee_from_cartesian(cdock.chaser_from_lvlh(t_rv, np.r_[DOCK_LVLH_M, 0, 0, 0]))
    law = cdock.Lyapunov(1 / 2000.0)
    out = law.step(0.0, target, at_dock, MASS_KG)
    # At the docking point up to the round-off of rv -> MEE (p to 4 EPS, the others 4 EPS
    # absolute, tests/python/test_orbit.py): 16 EPS (measured 0).
    assert np.all(np.abs(out.xi[1:]) <= 16 * EPS) and abs(out.xi[0]) <= 16 * EPS * R_GEO_M
    assert np.array_equal(out.sigma, np.zeros(3))
    assert np.linalg.norm(out.reaching_rtn_mps2) < 1e-12
    np.testing.assert_allclose(law.params["gain_inv_s"], np.full(6, 1 / 2000.0))
    # From the demo's start (50 m behind, only L differs) the error is all in L
    # (docs/model.md section 7): the angle between the chaser and the docking point seen
    # from the Earth's centre, atan(50 m/R) - atan(2.5 m/R) = 47.5 m/R (1 - 4.9e-13); to
    # 16 EPS (measured 0).
    _, chaser = demo_states()
    far = law.step(0.0, target, chaser, MASS_KG)
    along_l = math.atan(50.0 / R_GEO_M) - math.atan(2.5 / R_GEO_M)
    assert abs(far.xi[5]) == pytest.approx(along_l, rel=16 * EPS)
    assert np.all(np.isfinite(far.accel_rtn_mps2))


def test_controllers_pickle_to_equal_controllers() -> None:
    """Phase 2 sends controllers to Dask workers: a pickled controller steps identically."""
    target, chaser = demo_states()
    controllers: list[cdock.Ptsmc | cdock.Lyapunov] = [
        cdock.Ptsmc.demo(limited=True),
        cdock.Ptsmc(1e4, 2e4, 30.0, q2=0.5, glide_start_lvlh_m=[0, -40, 1], glide_duration_s=5e3),
        cdock.Lyapunov(np.linspace(1e-4, 6e-4, 6), force_max_n=[1e-4, 2e-4, 3e-4]),
    ]
    for ctrl in controllers:
        copy = pickle.loads(pickle.dumps(ctrl))
        assert type(copy) is type(ctrl)
        a = ctrl.step(100.0, target, chaser, MASS_KG).as_dict()
        b = copy.step(100.0, target, chaser, MASS_KG).as_dict()
        for key in a:
            assert np.array_equal(a[key], b[key]), (ctrl, key)
