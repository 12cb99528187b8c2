"""Argument checks of the bindings that no other test reaches (moved here from the Rust unit
tests of crates/cdock-py): each refusal's class and message."""

from __future__ import annotations

import numpy as np
import pytest

import cdock


def test_phi_takes_one_to_six_components_and_names_the_failing_row() -> None:
    with pytest.raises(cdock.ShapeError, match=r"^x must have 1 to 6 components .*got 7$"):
        cdock.phi(np.zeros(7), 1.0, 0.5)
    # |x| = 1e7, m q = 0.5: |x|^(mq) = 3162 > 700, exp() overflows in the second row only.
    with pytest.raises(cdock.ControlError, match=r"^row 1: Phi argument \|x\| = 1e7 "):
        cdock.phi([[0.0], [1e7]], 1.0, 0.5)


def test_settling_time_needs_a_positive_time_constant() -> None:
    with pytest.raises(cdock.ControlError, match=r"^t_c_s = 0 s must be finite and > 0$"):
        cdock.settling_time(1.0, 0.0, 1.0, 0.45)


def test_the_debye_length_belongs_to_the_debye_model_only() -> None:
    pos = ([0, 0, 0], [10, 0, 0], 1.0, 1.0)
    with pytest.raises(cdock.ModelError, match=r"^Debye length lambda_D = -1 m must be > 0$"):
        cdock.coulomb_force(*pos, "debye", debye_length_m=-1.0)
    for model in ("point", "two_sphere"):
        with pytest.raises(
            cdock.ModelError, match=f"only used by model='debye', not model='{model}'"
        ):
            cdock.coulomb_force(*pos, model, debye_length_m=1.0)
