"""Coulomb force against Basilisk's multi-sphere method, electrospray thrust against hand
values."""

from __future__ import annotations

import numpy as np
import pytest

import cdock
from conftest import read_reference_csv

#: Basilisk hard-codes this Coulomb constant (tests/data/README.md).
K_C_BASILISK = 8.99e9
#: The double epsilon, 2.2e-16.
EPS = float(np.finfo(np.float64).eps)
#: Agreement with Basilisk's msmForceTorque (tests/data/electrostatic_force.csv, an
#: independent code), relative: measured worst 8 EPS (q1 of the two-sphere solve, whose
#: d V_t - R_c V_c and d^2 - R_t R_c cancel near contact), 1.5 EPS for the point-charge
#: column; 64 EPS is eight times that.
REFERENCE_RTOL = 64 * EPS


@pytest.fixture(scope="module")
def msm() -> dict[str, np.ndarray]:
    return read_reference_csv("electrostatic_force.csv")


def _geometry(data: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    u = np.column_stack([data["ux"], data["uy"], data["uz"]])
    return u, u * data["d"][:, None]


def test_two_sphere_matches_basilisk_msm(msm: dict[str, np.ndarray]) -> None:
    keep = (msm["overlap"] == 0) & (msm["near_zero_force"] == 0)
    assert keep.sum() > 200, "the reference rows were skipped"
    data = {k: v[keep] for k, v in msm.items()}
    u, chaser = _geometry(data)
    out = cdock.coulomb_force(
        np.zeros(3),  # body 1 (the target) at the origin, broadcast over all rows
        chaser,
        data["V1"],
        data["V2"],
        "two_sphere",
        radius_target_m=data["R1"],
        radius_chaser_m=data["R2"],
        k_c=K_C_BASILISK,
    )
    assert out.force_eci_n.shape == (keep.sum(), 3)
    f_along = np.einsum("ij,ij->i", out.force_eci_n, u)
    np.testing.assert_allclose(f_along, data["F_along"], rtol=REFERENCE_RTOL)
    np.testing.assert_allclose(out.charge_target_c, data["q1"], rtol=REFERENCE_RTOL)
    np.testing.assert_allclose(out.charge_chaser_c, data["q2"], rtol=REFERENCE_RTOL)
    np.testing.assert_allclose(out.distance_m, data["d"], rtol=1e-15)
    f_ref = np.column_stack([data["Fx"], data["Fy"], data["Fz"]])
    err = np.linalg.norm(out.force_eci_n - f_ref, axis=1)
    assert np.all(err <= REFERENCE_RTOL * np.linalg.norm(f_ref, axis=1))


def test_point_charge_matches_codata_column(msm: dict[str, np.ndarray]) -> None:
    keep = msm["overlap"] == 0
    data = {k: v[keep] for k, v in msm.items()}
    u, chaser = _geometry(data)
    out = cdock.coulomb_force(
        [0.0, 0.0, 0.0],
        chaser,
        data["V1"],
        data["V2"],
        radius_target_m=data["R1"],
        radius_chaser_m=data["R2"],
    )
    f_along = np.einsum("ij,ij->i", out.force_eci_n, u)
    np.testing.assert_allclose(f_along, data["F_point_codata"], rtol=REFERENCE_RTOL)
    # Closed form: q = R V / k_c.
    np.testing.assert_allclose(
        out.charge_target_c, data["R1"] * data["V1"] / cdock.K_COULOMB_N_M2_C2, rtol=1e-15
    )


def test_overlapping_rows_are_refused(msm: dict[str, np.ndarray]) -> None:
    overlap = np.flatnonzero(msm["overlap"] == 1)
    assert overlap.size >= 10
    _, chaser = _geometry(msm)
    for i in overlap:
        for model in ("point", "two_sphere"):
            with pytest.raises(cdock.ModelError, match="the spheres intersect"):
                cdock.coulomb_force(
                    [0, 0, 0],
                    chaser[i],
                    msm["V1"][i],
                    msm["V2"][i],
                    model,
                    radius_target_m=msm["R1"][i],
                    radius_chaser_m=msm["R2"][i],
                )
    # In a batch, the message names the first bad row.
    with pytest.raises(cdock.ModelError, match=rf"^row {overlap[0]}: "):
        cdock.coulomb_force(
            [0, 0, 0],
            chaser,
            msm["V1"],
            msm["V2"],
            radius_target_m=msm["R1"],
            radius_chaser_m=msm["R2"],
        )


def test_model_figures_of_model_md() -> None:
    """docs/model.md section 3: point charges overestimate like-charge forces by 96 %, 44 %, 21 %
    at 2.5, 5, 10 m for two 1 m spheres, exactly ((d + R)/d)^2 - 1; Debye shielding at GEO
    (lambda_D = 200 m) costs exp(-d/lambda_D)(1 + d/lambda_D) - 1 = -1.02 % at 30 m between
    given charges, and at given potentials, where each sphere's capacitance grows by
    1 + R/lambda_D, -0.026 %."""
    d = np.array([2.5, 5.0, 10.0])
    chaser = np.column_stack([d, np.zeros(3), np.zeros(3)])
    point = cdock.coulomb_force([0, 0, 0], chaser, 1e4, 1e4).force_eci_n[:, 0]
    exact = cdock.coulomb_force([0, 0, 0], chaser, 1e4, 1e4, "two_sphere").force_eci_n[:, 0]
    # Equal like potentials: q = R d V/(k (d + R)) on each sphere, so the ratio is
    # ((d + R)/d)^2 (R = 1 m, the default radius): to 8 EPS (measured 2 EPS).
    np.testing.assert_allclose(point / exact, ((d + 1.0) / d) ** 2, rtol=8 * EPS, atol=0)
    # The figures themselves, exact in these cases (measured 7.5 EPS, from the subtraction).
    np.testing.assert_allclose(point / exact - 1, [0.96, 0.44, 0.21], rtol=64 * EPS, atol=0)
    assert np.all(point > 0), "like charges repel: the force on the chaser points away"
    at_30 = [30.0, 0.0, 0.0]
    f_point = cdock.coulomb_force([0, 0, 0], at_30, 2e4, 2e4).force_eci_n[0]
    f_debye = cdock.coulomb_force(
        [0, 0, 0], at_30, 2e4, 2e4, "debye", debye_length_m=200.0
    ).force_eci_n[0]
    # By hand, R = 1 m, V = 20 kV, d = 30 m, lambda_D = 200 m: the point force
    # k (R V/k)^2/d^2, and the Debye one that times (1 + R/lambda_D)^2 exp(-x)(1 + x),
    # x = d/lambda_D; both to 8 EPS (measured 1 and 0.5 EPS).
    k, x = cdock.K_COULOMB_N_M2_C2, 30.0 / 200.0
    point_by_hand = k * (1.0 * 2e4 / k) ** 2 / 30.0**2
    debye_factor = (1 + 1.0 / 200.0) ** 2 * np.exp(-x) * (1 + x)
    assert f_point == pytest.approx(point_by_hand, rel=8 * EPS, abs=0)
    assert f_debye == pytest.approx(point_by_hand * debye_factor, rel=8 * EPS, abs=0)
    # The tolerance resolves the effect: without shielding (factor 1) or with the
    # capacitance gain alone (1.010025) the force would be off by 2.6e-4 or 1.0e-2 of
    # itself, 10^11 times the tolerance.
    assert debye_factor == pytest.approx(0.999_737_06, rel=1e-8)
    assert abs(debye_factor - 1) > 1e9 * 8 * EPS
    leo = cdock.coulomb_force([0, 0, 0], at_30, 2e4, 2e4, "debye", debye_length_m=1e-3)
    assert leo.force_eci_n[0] == 0.0
    opposite = cdock.coulomb_force([0, 0, 0], at_30, 2e4, -2e4).force_eci_n[0]
    assert opposite == pytest.approx(-f_point, rel=1e-15)


def test_single_rows_and_as_dict() -> None:
    out = cdock.coulomb_force([1.0, 2.0, 3.0], [11.0, 2.0, 3.0], 1e3, -1e3)
    assert out.force_eci_n.shape == (3,)
    assert out.charge_target_c.shape == () and out.distance_m == 10.0
    d = out.as_dict()
    assert set(d) == {"force_eci_n", "charge_target_c", "charge_chaser_c", "distance_m"}
    assert "CoulombForce(" in repr(out)


def test_thruster_hand_values() -> None:
    # I = 0.5 mA, V_th = 1500 V, q/m = 5e5 C/kg, V_c = 0: F = I sqrt(2 V_th / (q/m)).
    out = cdock.electrospray_thrust(0.5e-3, 0.0)
    assert out.thrust_n == pytest.approx(3.8729833e-5, rel=1e-8)
    assert float(out.thrust_n) == 0.5e-3 * np.sqrt(2 * 1500 / 5e5)
    assert float(out.mass_flow_kg_s) == pytest.approx(1e-9, rel=1e-15)
    assert float(out.v_eff_v) == 1500.0 and not out.cut_off
    # Boosted polarity at V_c = +20 kV: about 147 uN (docs/model.md section 12); the slowed
    # polarity is cut off (V_eff = 1500 - 20000 < 0) and carries nothing away.
    v = cdock.electrospray_thrust([0.5e-3, 0.5e-3], [2e4, 2e4], polarity=[1, -1])
    assert v.thrust_n[0] == pytest.approx(0.5e-3 * np.sqrt(2 * 21_500 / 5e5), rel=1e-15)
    assert v.thrust_n[0] == pytest.approx(1.466e-4, abs=0.5e-7)  # to its printed digits
    assert list(v.cut_off) == [False, True]
    assert v.thrust_n[1] == 0.0 and v.mass_flow_kg_s[1] == 0.0 and v.emitted_current_a[1] == 0.0
    assert v.emitted_current_a[0] == 0.5e-3
    # Negative ions on a slightly positive craft: V_eff = V_th - V_c, current leaves as -I.
    neg = cdock.electrospray_thrust(1e-4, 500.0, polarity=-1, v_th_v=1000.0, q_over_m=1e6)
    assert float(neg.thrust_n) == pytest.approx(1e-4 * np.sqrt(2 * 500.0 / 1e6), rel=1e-15)
    assert float(neg.emitted_current_a) == -1e-4


def test_thruster_batches_match_loop_and_broadcast() -> None:
    rng = np.random.default_rng(3)
    current = rng.uniform(0, 0.5e-3, 1000)
    v_c = rng.uniform(-3e3, 3e3, 1000)
    pol = rng.choice([-1, 1], 1000)
    out = cdock.electrospray_thrust(current, v_c, polarity=pol)
    assert out.thrust_n.shape == out.cut_off.shape == (1000,)
    assert out.cut_off.dtype == np.bool_
    loop = [
        float(cdock.electrospray_thrust(i, v, polarity=k).thrust_n)
        for i, v, k in zip(current, v_c, pol, strict=True)
    ]
    assert np.array_equal(out.thrust_n, loop)
    v_eff = 1500.0 + pol * v_c
    assert np.array_equal(out.cut_off, v_eff <= 0)
    # F = I sqrt(2 V_eff/(q/m)) by hand: to 4 EPS (measured 0).
    np.testing.assert_allclose(
        out.thrust_n,
        np.where(v_eff > 0, current * np.sqrt(2 * np.clip(v_eff, 0, None) / 5e5), 0),
        rtol=4 * EPS,
        atol=0,
    )
    swept = cdock.electrospray_thrust(0.5e-3, np.linspace(-2e3, 2e3, 5))
    assert swept.thrust_n.shape == (5,)
    assert set(out.as_dict()) == {
        "thrust_n",
        "v_eff_v",
        "mass_flow_kg_s",
        "emitted_current_a",
        "cut_off",
    }
