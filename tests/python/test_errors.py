"""Bad input from Python: the documented exception with a clear message, never a crash."""

from __future__ import annotations

import itertools
import warnings
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import cdock

GOOD_MEE = [42_164e3, 0.0, 0.0, 4.4e-4, 0.0, 0.0]
GOOD_COE = [7.0e6, 0.1, 0.5, 1.0, 2.0, 3.0]


def test_hierarchy() -> None:
    for cls in (
        cdock.ModelError,
        cdock.ControlError,
        cdock.ShapeError,
        cdock.ScenarioError,
        cdock.SimulationError,
    ):
        assert issubclass(cls, cdock.CdockError)
    for cls in (cdock.ModelError, cdock.ControlError, cdock.ShapeError, cdock.ScenarioError):
        assert issubclass(cls, ValueError)
    assert issubclass(cdock.SimulationError, RuntimeError)
    assert not issubclass(cdock.CdockError, ValueError)
    assert cdock.ModelError.__module__ == "cdock.errors"


@pytest.mark.parametrize(
    ("bad", "shape"),
    [
        (np.zeros(5), "(5,)"),
        (np.zeros((3, 5)), "(3, 5)"),
        (np.zeros((2, 3, 6)), "(2, 3, 6)"),
        (np.float64(1.0), "()"),
    ],
)
def test_wrong_shapes(bad: Any, shape: str) -> None:
    for f in (cdock.mee_from_classical, cdock.classical_from_mee, cdock.cartesian_from_mee):
        with pytest.raises(cdock.ShapeError, match=r"must have shape \(6,\) or \(N, 6\)") as e:
            f(bad)
        assert shape in str(e.value)
    with pytest.raises(cdock.ShapeError, match=r"target_pos has 3 rows but chaser_pos has 4"):
        cdock.coulomb_force(np.ones((3, 3)) * 10, np.zeros((4, 3)), 1.0, 1.0)
    with pytest.raises(ValueError, match="shape"):  # ShapeError is a ValueError
        cdock.gauss_matrix(np.zeros(7))


def test_nan_is_a_model_error_naming_the_value() -> None:
    with pytest.raises(cdock.ModelError, match=r"^f must be finite, got NaN$"):
        cdock.cartesian_from_mee([7e6, np.nan, 0, 0, 0, 0])
    rows = np.tile(GOOD_COE, (5, 1))
    rows[3, 4] = np.inf
    with pytest.raises(cdock.ModelError, match=r"^row 3: argp \(rad\) must be finite, got inf$"):
        cdock.mee_from_classical(rows)
    with pytest.raises(cdock.ModelError, match="chaser rx"):
        cdock.coulomb_force([0, 0, 0], [np.nan, 10, 0], 1.0, 1.0)
    with pytest.raises(cdock.ModelError, match="chaser potential"):
        cdock.coulomb_force([0, 0, 0], [10, 0, 0], 1.0, np.nan)
    with pytest.raises(cdock.ModelError, match="mu"):
        cdock.cartesian_from_mee(GOOD_MEE, mu=np.nan)
    with pytest.raises(cdock.ModelError, match="t_s"):
        cdock.Ptsmc.demo().step(np.nan, GOOD_MEE, GOOD_MEE, 150.0)
    with pytest.raises(cdock.ModelError, match="Phi argument is not finite"):
        cdock.phi([np.nan, 1.0], 1.0, 0.5)
    # numpy turns None inside a list into NaN: still caught, as a NaN.
    with pytest.raises(cdock.ModelError, match="must be finite"):
        cdock.mee_from_classical([7e6, None, 0, 0, 0, 0])  # type: ignore[arg-type]


def test_open_orbits_are_refused() -> None:
    with pytest.raises(cdock.ModelError, match=r"eccentricity e = 1 must lie in \[0, 1\)"):
        cdock.mee_from_classical([7e6, 1.0, 0.1, 0, 0, 0])
    with pytest.raises(cdock.ModelError, match=r"eccentricity e = 1.5"):
        cdock.mee_from_classical([7e6, 1.5, 0.1, 0, 0, 0])
    with pytest.raises(cdock.ModelError, match=r"eccentricity e = 1.25"):
        cdock.classical_from_mee([7e6, 1.0, 0.75, 0, 0, 0])
    # A hyperbolic Cartesian state (well above escape speed).
    with pytest.raises(cdock.ModelError, match="closed orbits only"):
        cdock.mee_from_cartesian([7e6, 0, 0, 0, 20e3, 0])
    with pytest.raises(cdock.ModelError, match="semi-latus rectum p = -1 m"):
        cdock.cartesian_from_mee([-1.0, 0, 0, 0, 0, 0])
    with pytest.raises(cdock.ModelError, match="MEE are singular"):
        cdock.mee_from_cartesian([7e6, 0, 0, 0, -7.5e3, 0])  # retrograde equatorial
    with pytest.raises(cdock.ModelError, match="rectilinear"):
        cdock.mee_from_cartesian([7e6, 0, 0, 1e3, 0, 0])


def test_negative_mass_and_physics_limits() -> None:
    ctrl = cdock.Ptsmc.demo()
    chaser = np.array(GOOD_MEE)
    chaser[5] = -1e-6
    with pytest.raises(cdock.ModelError, match=r"chaser mass -1 kg must be finite and > 0"):
        ctrl.step(0.0, GOOD_MEE, chaser, -1.0)
    with pytest.raises(cdock.ModelError, match="chaser mass"):
        cdock.Lyapunov(1 / 2000).step(0.0, GOOD_MEE, chaser, 0.0)
    with pytest.raises(cdock.ModelError, match="the spheres intersect"):
        cdock.coulomb_force([0, 0, 0], [1.9, 0, 0], 1e3, 1e3)
    with pytest.raises(cdock.ModelError, match="R_t = -1 m must be > 0"):
        cdock.coulomb_force([0, 0, 0], [10, 0, 0], 1e3, 1e3, radius_target_m=-1.0)
    with pytest.raises(cdock.ModelError, match="unknown Coulomb model 'magic'"):
        cdock.coulomb_force([0, 0, 0], [10, 0, 0], 1e3, 1e3, "magic")
    with pytest.raises(cdock.ModelError, match="needs debye_length_m"):
        cdock.coulomb_force([0, 0, 0], [10, 0, 0], 1e3, 1e3, "debye")
    with pytest.raises(cdock.ModelError, match=r"emitter current I = -0.001 A"):
        cdock.electrospray_thrust(-1e-3, 0.0)
    with pytest.raises(cdock.ModelError, match=r"row 1: emitter current I = 0.002 A"):
        cdock.electrospray_thrust([1e-3, 2e-3], 0.0, current_max_a=1e-3)
    with pytest.raises(cdock.ModelError, match=r"polarity must be \+1"):
        cdock.electrospray_thrust(1e-3, 0.0, polarity=0)
    with pytest.raises(cdock.ModelError, match="extraction voltage"):
        cdock.electrospray_thrust(1e-3, 0.0, v_th_v=-5.0)


def test_controller_parameter_errors() -> None:
    with pytest.raises(cdock.ControlError, match=r"t1_s = -1 s must be > 0"):
        cdock.Ptsmc(-1.0, 10.0, 1.0)
    with pytest.raises(cdock.ControlError, match=r"q = 2 must lie in \(0, 1/m\]"):
        cdock.Ptsmc(10.0, 10.0, 1.0, q1=2.0)
    with pytest.raises(cdock.ControlError, match="given together"):
        cdock.Ptsmc(10.0, 10.0, 1.0, glide_duration_s=5.0)
    with pytest.raises(cdock.ControlError, match="docking axis"):
        cdock.Ptsmc(10.0, 10.0, 1.0, docking_axis_lvlh=[0, 0, 0])
    with pytest.raises(cdock.ControlError, match="actuator force limit"):
        cdock.Ptsmc(10.0, 10.0, 1.0, force_max_n=0.0)
    with pytest.raises(cdock.ShapeError, match="force_max_n"):
        cdock.Ptsmc(10.0, 10.0, 1.0, force_max_n=[1.0, 2.0])
    with pytest.raises(cdock.ControlError, match="Lyapunov gain"):
        cdock.Lyapunov([1.0, 1.0, 1.0, 1.0, 1.0, -1.0])
    with pytest.raises(cdock.ControlError, match="exp\\(\\) overflows"):
        cdock.phi([1e4, 0.0], 1.0, 1.0)
    with pytest.raises(cdock.ControlError, match="Phi exponent m"):
        cdock.settling_time(1.0, 10.0, 0.5, 1.0)
    with pytest.raises(cdock.ScenarioError, match="record_every"):
        cdock.run_demo(record_every=0)


def test_wrong_types_are_type_errors() -> None:
    bad_values: list[Any] = ["abc", "7e6", b"xyz", None, {"p": 1.0}, object()]
    for bad in bad_values:
        with pytest.raises(TypeError, match="coe must be a number or an array-like"):
            cdock.mee_from_classical(bad)
    with pytest.raises(TypeError):
        cdock.cartesian_from_mee(GOOD_MEE, mu="earth")  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        cdock.Ptsmc("10", 10.0, 1.0)  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        cdock.coulomb_force([0, 0, 0], [10, 0, 0], 1.0, 1.0, model=3)  # type: ignore[arg-type]


def _hostile_values() -> list[Any]:
    big = 1e308
    return [
        np.zeros(6),
        np.full(6, np.inf),
        np.full(6, -np.inf),
        np.full(6, big),
        np.full(6, -big),
        np.full(6, 1e-320),
        np.full((2, 6), np.nan),
        np.empty((0, 6)),
        np.empty((0, 3)),
        np.array([1 + 2j] * 6),
        np.array(["1"] * 6),
        np.ones((1, 1, 6)),
        [[1, 2, 3], [4, 5]],
        [],
        3,
        -0.0,
        True,
    ]


def test_hostile_inputs_raise_or_return_but_never_crash() -> None:
    """Every combination either returns or raises a CdockError/TypeError: a Rust panic
    would surface as pyo3's PanicException (a BaseException) and fail this test; a crash
    would take pytest down."""
    calls: list[Callable[[Any], object]] = [
        cdock.mee_from_classical,
        cdock.classical_from_mee,
        cdock.cartesian_from_mee,
        cdock.mee_from_cartesian,
        cdock.gauss_matrix,
        lambda x: cdock.mee_rate(x, x),
        lambda x: cdock.relative_lvlh(x, x),
        lambda x: cdock.chaser_from_lvlh(x, x),
        lambda x: cdock.coulomb_force(x, x, x, x),
        lambda x: cdock.coulomb_force([0, 0, 0], x, 1.0, 1.0, "two_sphere"),
        lambda x: cdock.electrospray_thrust(x, x),
        lambda x: cdock.phi(x, 1.0, 0.5),
        lambda x: cdock.settling_time(x, 1.0, 1.0, 0.5),
        lambda x: cdock.Ptsmc.demo().step(0.0, x, x, 150.0),
        lambda x: cdock.Ptsmc.demo().step_cartesian(0.0, x, x, 150.0),
        lambda x: cdock.Lyapunov(x),
        lambda x: cdock.Ptsmc(1.0, 1.0, 1.0, force_max_n=x),
    ]
    outcomes = {"returned": 0, "raised": 0}
    for call, value in itertools.product(calls, _hostile_values()):
        try:
            # numpy warns when it drops the imaginary part of a complex input.
            with np.errstate(all="ignore"), warnings.catch_warnings():
                warnings.simplefilter("ignore")
                call(value)
        except (cdock.CdockError, TypeError):
            outcomes["raised"] += 1
        else:
            outcomes["returned"] += 1
    assert outcomes["raised"] > 100 and outcomes["returned"] > 5, outcomes


def test_every_class_the_bindings_name_is_an_exception_class() -> None:
    """The bindings name the class of each error by its name in ``cdock.errors`` (or a
    built-in's); a misspelt name there would degrade to a plain ValueError at run time."""
    import builtins
    import re

    import cdock.errors
    from conftest import REPO

    sources = (REPO / "crates" / "cdock-py" / "src").glob("*.rs")
    names = {n for s in sources for n in re.findall(r'"([A-Z]\w*Error)"', s.read_text())}
    assert {"ModelError", "ScenarioError", "TypeError"} <= names
    for name in names:
        cls = getattr(cdock.errors, name, None) or getattr(builtins, name)
        assert issubclass(cls, Exception), name
