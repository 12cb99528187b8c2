"""Orbit conversions, Gauss matrix and LVLH frames: batches against per-row loops, round
trips, the Basilisk reference vectors and closed forms."""

from __future__ import annotations

import numpy as np
import pytest

import cdock
from conftest import random_classical, read_reference_csv, wrap_pi

#: Rows of the big batch (the brief: 10^5).
N_BIG = 100_000
#: The double epsilon, 2.2e-16: the tolerances below are multiples of it, each about ten
#: times the worst error measured here.
EPS = float(np.finfo(np.float64).eps)
#: Round trips, relative in p/a and absolute in the dimensionless elements and angles:
#: measured worst 23 EPS (p of rv -> MEE), f, g 14 EPS, L 16 EPS, the classical angles
#: 12 EPS.
ROUND_TRIP_TOL = 256 * EPS
#: h, k of rv -> MEE, absolute, per unit of max(1, |h|, |k|) (1 + h^2 + k^2): the
#: conversion amplifies round-off by the condition 1 + h^2 + k^2 = sec^2(i/2) (2300 at
#: i = 3.1 rad). Measured worst 2.8 EPS.
HK_COND_TOL = 32 * EPS
#: Agreement with Basilisk's elem2rv (tests/data/elements.csv, an independent code): r and
#: v per component relative to their norms, p relative, f, g, h, k and L absolute.
#: Measured worst 3.5 EPS (r, v; the MEE from the classical elements are the file's, which
#: are the same closed formulas, bit for bit).
BASILISK_TOL = 32 * EPS

MEE_COLUMNS = ["p", "f", "g", "h", "k", "L"]
COE_COLUMNS = ["a", "e", "i", "RAAN", "argp", "nu"]
RV_COLUMNS = ["rx", "ry", "rz", "vx", "vy", "vz"]


@pytest.fixture(scope="module")
def big_batch() -> dict[str, np.ndarray]:
    coe = random_classical(N_BIG, np.random.default_rng(7))
    mee = cdock.mee_from_classical(coe)
    rv = cdock.cartesian_from_mee(mee)
    return {"coe": coe, "mee": mee, "rv": rv}


def test_batches_match_a_per_row_loop_exactly(big_batch: dict[str, np.ndarray]) -> None:
    coe, mee, rv = big_batch["coe"], big_batch["mee"], big_batch["rv"]
    assert mee.shape == rv.shape == (N_BIG, 6)
    assert mee.dtype == rv.dtype == np.float64
    back_coe = cdock.classical_from_mee(mee)
    back_mee = cdock.mee_from_cartesian(rv)
    loops = {
        "mee_from_classical": (np.array([cdock.mee_from_classical(r) for r in coe]), mee),
        "cartesian_from_mee": (np.array([cdock.cartesian_from_mee(r) for r in mee]), rv),
        "classical_from_mee": (np.array([cdock.classical_from_mee(r) for r in mee]), back_coe),
        "mee_from_cartesian": (np.array([cdock.mee_from_cartesian(r) for r in rv]), back_mee),
    }
    for name, (loop, batch) in loops.items():
        assert loop.shape == (N_BIG, 6), name
        assert np.array_equal(loop, batch), f"{name}: batch differs from the per-row loop"


def test_round_trips(big_batch: dict[str, np.ndarray]) -> None:
    coe, mee, rv = big_batch["coe"], big_batch["mee"], big_batch["rv"]
    back = cdock.classical_from_mee(mee)
    assert np.all(np.abs(back[:, 0] / coe[:, 0] - 1) < ROUND_TRIP_TOL)
    assert np.all(np.abs(back[:, 1] - coe[:, 1]) < ROUND_TRIP_TOL)
    assert np.all(np.abs(wrap_pi(back[:, 2:] - coe[:, 2:])) < ROUND_TRIP_TOL)

    mee2 = cdock.mee_from_cartesian(rv)
    assert np.all(np.abs(mee2[:, 0] / mee[:, 0] - 1) < ROUND_TRIP_TOL)
    assert np.all(np.abs(mee2[:, 1:3] - mee[:, 1:3]) < ROUND_TRIP_TOL)
    h, k = mee[:, 3], mee[:, 4]
    hk_tol = HK_COND_TOL * np.maximum(1, np.maximum(np.abs(h), np.abs(k))) * (1 + h**2 + k**2)
    assert np.all(np.abs(mee2[:, 3:5] - mee[:, 3:5]) <= hk_tol[:, None])
    assert np.all(np.abs(wrap_pi(mee2[:, 5] - mee[:, 5])) < ROUND_TRIP_TOL)
    # L conventions: [0, 2 pi) from classical elements, (-pi, pi] from Cartesian states.
    assert np.all((mee[:, 5] >= 0) & (mee[:, 5] < 2 * np.pi))
    assert np.all((mee2[:, 5] > -np.pi) & (mee2[:, 5] <= np.pi))


def test_basilisk_reference_vectors() -> None:
    data = read_reference_csv("elements.csv")
    coe = np.column_stack([data[c] for c in COE_COLUMNS])
    mee_ref = np.column_stack([data[c] for c in MEE_COLUMNS])
    rv_ref = np.column_stack([data[c] for c in RV_COLUMNS])
    mu = data["mu"][0]
    assert np.all(data["mu"] == mu)

    mee = cdock.mee_from_classical(coe)
    np.testing.assert_allclose(mee[:, 0], mee_ref[:, 0], rtol=BASILISK_TOL)
    np.testing.assert_allclose(mee[:, 1:5], mee_ref[:, 1:5], atol=BASILISK_TOL)
    assert np.all(np.abs(wrap_pi(mee[:, 5] - mee_ref[:, 5])) < BASILISK_TOL)

    rv = cdock.cartesian_from_mee(mee_ref, mu=mu)
    r_scale = np.linalg.norm(rv_ref[:, :3], axis=1, keepdims=True)
    v_scale = np.linalg.norm(rv_ref[:, 3:], axis=1, keepdims=True)
    assert np.all(np.abs(rv[:, :3] - rv_ref[:, :3]) <= BASILISK_TOL * r_scale)
    assert np.all(np.abs(rv[:, 3:] - rv_ref[:, 3:]) <= BASILISK_TOL * v_scale)


def test_single_rows_lists_and_odd_layouts() -> None:
    coe = [7.0e6, 0.1, 0.5, 1.0, 2.0, 3.0]
    one = cdock.mee_from_classical(coe)
    assert one.shape == (6,)
    # Integers, lists of lists, Fortran order and strided views all give the same numbers.
    rows = np.array([coe, coe])
    assert np.array_equal(cdock.mee_from_classical(rows.tolist()), np.array([one, one]))
    assert np.array_equal(cdock.mee_from_classical(np.asfortranarray(rows)), np.array([one, one]))
    wide = np.zeros((2, 12))
    wide[:, ::2] = rows
    assert np.array_equal(cdock.mee_from_classical(wide[:, ::2]), np.array([one, one]))
    ints = cdock.mee_from_classical([7_000_000, 0, 0, 0, 0, 0])
    assert ints[0] == 7.0e6
    empty = cdock.mee_from_classical(np.empty((0, 6)))
    assert empty.shape == (0, 6)


def test_gauss_matrix_and_rates(rng: np.random.Generator) -> None:
    mee = cdock.mee_from_classical(random_classical(500, rng))
    a = cdock.gauss_matrix(mee)
    assert a.shape == (500, 6, 3)
    assert cdock.gauss_matrix(mee[3]).shape == (6, 3)
    assert np.array_equal(cdock.gauss_matrix(mee[3]), a[3])
    # Closed forms of eq 18: row p is (0, 2p/w, 0) sqrt(p/mu); row h is (0, 0, s2 cosL/2w) ...
    # The same few operations in another order: to 8 EPS (measured 0, and 1 EPS for the
    # rate below).
    p, f, g, h, k, ell = mee.T
    mu = cdock.MU_EARTH_M3_S2
    w = 1 + f * np.cos(ell) + g * np.sin(ell)
    c = np.sqrt(p / mu)
    np.testing.assert_allclose(a[:, 0, 1], 2 * p / w * c, rtol=8 * EPS, atol=0)
    s2 = 1 + h**2 + k**2
    np.testing.assert_allclose(a[:, 3, 2], s2 * np.cos(ell) / (2 * w) * c, rtol=8 * EPS, atol=0)
    assert np.all(a[:, 0, [0, 2]] == 0) and np.all(a[:, 3:5, :2] == 0)

    # Unforced rates: only L moves, at sqrt(mu p) (w/p)^2 (eq 19).
    rate = cdock.mee_rate(mee, [0.0, 0.0, 0.0])
    assert rate.shape == (500, 6)
    assert np.all(rate[:, :5] == 0)
    np.testing.assert_allclose(rate[:, 5], np.sqrt(mu * p) * (w / p) ** 2, rtol=8 * EPS, atol=0)
    # Forced: A u + b, per row, to 8 EPS of the sum's size |A| |u| + |b| (the round-off
    # bound of a short sum; measured 1 EPS).
    u = rng.normal(0.0, 1e-6, (500, 3))
    forced = cdock.mee_rate(mee, u)
    size = np.einsum("nij,nj->ni", np.abs(a), np.abs(u)) + np.abs(rate)
    assert np.all(np.abs(forced - (np.einsum("nij,nj->ni", a, u) + rate)) <= 8 * EPS * size)


def test_lvlh_frame_and_broadcasting() -> None:
    target = cdock.cartesian_from_mee(
        cdock.mee_from_classical([42_164e3, 0.0, np.radians(0.05), 0.0, 0.0, 0.3])
    )
    rng = np.random.default_rng(11)
    rel = np.column_stack([rng.uniform(-100, 100, (50, 3)), rng.uniform(-1e-2, 1e-2, (50, 3))])
    chasers = cdock.chaser_from_lvlh(target, rel)
    assert chasers.shape == (50, 6)
    back = cdock.relative_lvlh(target, chasers)
    # The round trip passes through inertial states, whose last bit is EPS |r_t| = 9 nm
    # and EPS |v_t| = 0.7 pm/s: to 4 and 8 of those (measured 0.37 and 0.63).
    r_t, v_t = np.linalg.norm(target[:3]), np.linalg.norm(target[3:])
    np.testing.assert_allclose(back[:, :3], rel[:, :3], rtol=0, atol=4 * EPS * r_t)
    np.testing.assert_allclose(back[:, 3:], rel[:, 3:], rtol=0, atol=8 * EPS * v_t)
    # A single target row broadcasts against a batch, and equals the per-row call.
    assert np.array_equal(back[4], cdock.relative_lvlh(target, chasers[4]))
    targets = np.repeat(target[None, :], 50, axis=0)
    assert np.array_equal(cdock.relative_lvlh(targets, chasers), back)

    # rho = C_t^T (r_c - r_t) with C_t = [r_hat, n_hat x r_hat, n_hat], computed here.
    r, v = target[:3], target[3:]
    r_hat = r / np.linalg.norm(r)
    n_hat = np.cross(r, v) / np.linalg.norm(np.cross(r, v))
    c_t = np.column_stack([r_hat, np.cross(n_hat, r_hat), n_hat])
    # The same difference and rotation: to 8 EPS of |rho| (measured 0.6).
    rho = (chasers[:, :3] - r) @ c_t
    np.testing.assert_allclose(back[:, :3], rho, rtol=0, atol=8 * EPS * np.abs(rho).max())
