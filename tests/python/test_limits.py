"""Issue 24, classes 9 and 10 from Python: sizes beyond the documented limits (docs/cli.md,
Limits) are ScenarioErrors naming the key, the value and the range, as the CLI's, and the
numbers in messages have at most 6 significant digits (f0c9851 printed 1e300 as 301
digits and took 60 000 separations)."""

from __future__ import annotations

import re
from collections.abc import Callable

import pytest

import cdock


def longest_digit_run(text: str) -> int:
    return max((len(run) for run in re.findall(r"[0-9]+", text)), default=0)


def test_separations_beyond_the_limit_are_scenario_errors() -> None:
    for n in (101, 60_000):
        with pytest.raises(cdock.ScenarioError) as e:
            cdock.Scenario.from_toml(
                f"[staging]\nseparations = {n}\nstage_mass_kg = 0.001\ninterval_s = 1.0\n"
            )
        assert e.value.key == "staging.separations"
        assert (e.value.line, e.value.column) == (2, 15)
        assert f"separations = {n} must be 0 to 100 (0 = unstaged)" in str(e.value)
    base = cdock.Scenario.from_toml("")
    with pytest.raises(cdock.ScenarioError, match="must be 0 to 100") as e:
        base.with_overrides({"staging.separations": 101})
    assert e.value.key == "staging.separations"
    most = base.with_overrides({"staging.separations": 100, "staging.stage_mass_kg": 1.0})
    assert most.to_dict()["staging"]["separations"] == 100


def test_runs_beyond_the_record_limit_are_scenario_errors() -> None:
    with pytest.raises(cdock.ScenarioError) as e:
        cdock.run_demo(record_every=1, duration_s=999_999.0)
    assert e.value.key == "simulation.record_every"
    assert "the run would record up to 1000001 instants" in str(e.value)
    assert "a run records at most 1000000" in str(e.value)
    with pytest.raises(cdock.ScenarioError, match=r"up to 1\.2e303 instants") as e:
        cdock.Scenario.from_toml("[simulation]\ncontrol_period_s = 1e-300\n")
    assert e.value.key == "simulation.record_every"


def test_numbers_in_messages_have_at_most_six_significant_digits() -> None:
    cases: list[tuple[type[Exception], str, Callable[[], object]]] = [
        (
            cdock.ScenarioError,
            "e = 1.23457e300 must be in [0, 1)",
            lambda: cdock.Scenario.from_toml("[orbit.classical]\ne = 1.2345678e300\n"),
        ),
        (
            cdock.ScenarioError,
            "invalid type: floating point `1e300`",
            lambda: cdock.Scenario.from_toml("").with_overrides({"staging.separations": 1e300}),
        ),
        (
            cdock.ModelError,
            "norm_x0 = -1.23457e300 (dimensionless)",
            lambda: cdock.settling_time(-1.2345678e300, 10.0, 1.0, 0.5),
        ),
        (
            cdock.ModelError,
            "eccentricity e = 1.23457e300 must lie in [0, 1)",
            lambda: cdock.mee_from_classical([7e6, 1.2345678e300, 0.0, 0.0, 0.0, 0.0]),
        ),
        (
            cdock.ModelError,
            "the result is not finite ([1.23457e-300, 0, 0, NaN, inf, NaN])",
            lambda: cdock.cartesian_from_mee([1.23456789e-300, 0.0, 0.0, 0.0, 0.0, 0.0]),
        ),
    ]
    for error, needle, call in cases:
        with pytest.raises(error) as e:
            call()
        assert needle in str(e.value), str(e.value)
        assert longest_digit_run(str(e.value)) <= 6, str(e.value)
