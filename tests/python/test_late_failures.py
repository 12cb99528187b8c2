"""Issue 24, classes 4 and 5, from Python: a scenario that the checks accept either runs or
fails naming the key the user set (``ScenarioError.key``), never a bare simulation error
about another key (on main: ``orbit`` for a tiny free-target mass, ``allocation`` for an
extreme plasma temperature, no key at all for ``mu`` or an overflowing ``t1_s``)."""

from __future__ import annotations

from typing import Any

import pytest

import cdock
from conftest import SCENARIOS

PLASMA = {"environment.plasma.preset": "geo_moderate"}


@pytest.mark.parametrize(
    ("overrides", "key"),
    [
        ({"orbit.mu_m3_s2": 1.5}, "orbit.mu_m3_s2"),
        ({"controller.ptsmc.t1_s": 7.2e16}, "controller.ptsmc.t1_s"),
        ({"target.reaction": "free", "target.mass_kg": 1e-30}, "target.mass_kg"),
        (
            PLASMA | {"environment.plasma.electron_density_m3": 0.0},
            "environment.plasma.electron_density_m3",
        ),
        (
            PLASMA
            | {
                "environment.plasma.plan": "truth",
                "environment.plasma.electron_temperature_ev": 1e300,
            },
            "environment.plasma.electron_temperature_ev",
        ),
    ],
)
def test_a_failure_names_the_key_that_causes_it(overrides: dict[str, Any], key: str) -> None:
    with pytest.raises(cdock.ScenarioError) as e:
        cdock.run(cdock.Scenario(str(SCENARIOS / "hybrid.toml")).with_overrides(overrides))
    assert e.value.key == key, str(e.value)
    assert f"key `{key}`" in str(e.value)
    # Numbers in the message have at most 6 significant digits (issue 24, class 10).
    assert "0000000" not in str(e.value), str(e.value)
