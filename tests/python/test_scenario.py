"""cdock.Scenario: the three ways in, overrides by path, round trips, pickling; bad input
raises the documented exceptions with the CLI's messages."""

from __future__ import annotations

import math
import pickle
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import cdock
from conftest import SCENARIOS

DEMO = SCENARIOS / "per_axis.toml"  # every key at its default but actuator.limit


def test_file_string_and_dict_give_the_same_scenario() -> None:
    a = cdock.Scenario(DEMO)
    b = cdock.Scenario.from_file(str(DEMO))
    c = cdock.Scenario.from_toml(DEMO.read_text())
    d = cdock.Scenario.from_dict(a.to_dict())
    e = cdock.Scenario.from_toml("")  # the defaults are the hybrid docking
    assert a == b == c == d
    assert cdock.Scenario.from_toml(a.to_toml()) == a
    assert (a.name, a.source, a.controller) == ("per_axis", str(DEMO), "ptsmc")
    assert (c.source, d.source) == ("<string>", "<dict>")
    assert e.name == "scenario" and cdock.Scenario.from_toml("", source="x").source == "x"
    assert a.guarantee_time_s == 72_000.0 and a.duration_s == 72_000.0
    assert a.warnings == []
    pre = a.preflight
    assert pre is not None and not pre["exceeded"]
    # The README's figure, to its printed digits (the closed form is checked in
    # test_control.py).
    assert pre["initial_demand_mps2"] == pytest.approx(7.6e-7, rel=0, abs=0.05e-7)
    assert "per_axis" in repr(a)
    # The stem names a file without a name key.
    unstaged = cdock.Scenario(SCENARIOS / "unstaged.toml")
    assert unstaged.name == "unstaged" and unstaged.get("staging.separations") == 0


def test_every_example_scenario_loads_and_round_trips() -> None:
    for path in sorted(SCENARIOS.glob("*.toml")):
        s = cdock.Scenario(path)
        assert cdock.Scenario.from_toml(s.to_toml()) == s, path
        assert cdock.Scenario.from_dict(s.to_dict()) == s, path
        copy = pickle.loads(pickle.dumps(s))
        assert copy == s and copy.source == s.source and copy.name == s.name, path


def test_overrides_set_keys_elements_tables_and_remove_keys() -> None:
    demo = cdock.Scenario(DEMO)
    s = demo.with_overrides(
        {
            "controller.ptsmc.t1_s": 7200,  # an int for a float key
            "controller.ptsmc.t2_s": np.float64(7200.0),
            "chaser.offset_lvlh_m[1]": -30.0,
            "chaser.velocity_lvlh_mps": np.zeros(3),
            "simulation.duration_s": None,  # back to its computed default, T1 + T2
            "perturbations.chaser.disturbance": {"enabled": True, "seed": np.int64(7)},
        }
    )
    assert s.get("controller.ptsmc.t1_s") == 7200.0
    assert isinstance(s.get("controller.ptsmc.t1_s"), float)
    assert s.get("chaser.offset_lvlh_m") == [0.0, -30.0, 0.0]
    assert s.get("chaser.offset_lvlh_m[1]") == -30.0
    assert s.get("simulation.duration_s") is None
    assert s.duration_s == 14_400.0 and s.guarantee_time_s == 14_400.0
    assert s.get("perturbations.chaser.disturbance")["seed"] == 7
    assert s.source == f"{DEMO} with overrides"
    assert s.with_overrides({}).source == s.source  # marked once
    assert demo.get("controller.ptsmc.t1_s") == 36_000.0  # the original is unchanged
    assert s != demo
    # The same overrides through a dict scenario give the same scenario.
    d = demo.to_dict()
    d["controller"]["ptsmc"].update(t1_s=7200.0, t2_s=7200.0)
    d["chaser"]["offset_lvlh_m"][1] = -30.0
    del d["simulation"]["duration_s"]
    d["perturbations"]["chaser"]["disturbance"].update(enabled=True, seed=7)
    assert cdock.Scenario.from_dict(d) == s
    # Renaming through an override.
    assert demo.with_overrides({"name": "other"}).name == "other"


def test_a_run_of_an_overridden_scenario_uses_the_overrides() -> None:
    s = cdock.Scenario(DEMO).with_overrides(
        {"simulation.duration_s": 600.0, "simulation.record_every": 100}
    )
    r = cdock.run(s)
    assert r.summary["outcome"] == "timeout" and r.summary["end_time_s"] == 600.0
    assert r.series["t_s"].tolist() == [0.0, 100.0, 200.0, 300.0, 400.0, 500.0, 600.0]
    assert r.summary["scenario"]["source"] == s.source


@pytest.mark.parametrize(
    ("overrides", "key", "kind", "pattern"),
    [
        (
            {"controller.ptsmc.t1": 5.0},
            "controller.ptsmc.t1",
            "unknown_key",
            "did you mean `controller.ptsmc.t1_s`",
        ),
        (
            {"chaser.mass_kg": -1.0},
            "chaser.mass_kg",
            "out_of_range",
            r"mass_kg = -1 kg must be > 0",
        ),
        ({"chaser.mass_kg": math.nan}, "chaser.mass_kg", "out_of_range", "NaN"),
        (
            {"staging.stage_mass_kg": "ten"},
            "staging.stage_mass_kg",
            "wrong_type",
            'invalid type: string "ten"',
        ),
        (
            {"chaser.offset_lvlh_m": [1.0, 2.0]},
            "chaser.offset_lvlh_m",
            "wrong_type",
            "expected array of 3 floats",
        ),
        (
            {"chaser.offset_lvlh_m[3]": 1.0},
            "chaser.offset_lvlh_m[3]",
            "out_of_range",
            "index 3 out of range",
        ),
        ({"chaser.mass_kg[0]": 1.0}, "chaser.mass_kg[0]", "unknown_key", "not an array key"),
        ({"orbit.classical": 3.0}, "orbit.classical", "wrong_type", "is a table"),
        ({"chaser.mass_kg": object()}, "chaser.mass_kg", "wrong_type", "not a scenario value"),
        ({"chaser.mass_kg": 2**70}, "chaser.mass_kg", "wrong_type", "does not fit in 64 bits"),
        (
            {
                "staging.interval_s": None,
                "staging.mission_duration_s": 5.0e3,
                "staging.separations": 5,
                "staging.stage_mass_kg": 30.0,
            },
            "staging.stage_mass_kg",
            "out_of_range",
            "m_0",
        ),
        (
            {"chaser.offset_lvlh_m[1]": None},
            "chaser.offset_lvlh_m[1]",
            "wrong_type",
            "cannot be removed",
        ),
    ],
)
def test_bad_overrides_raise_scenario_errors(
    overrides: dict[str, Any], key: str, kind: str, pattern: str
) -> None:
    with pytest.raises(cdock.ScenarioError, match=pattern) as e:
        cdock.Scenario(DEMO).with_overrides(overrides)
    assert e.value.key == key
    assert e.value.kind == kind
    assert str(e.value).startswith(f"{DEMO} with overrides: error: key `{key}`: ")
    assert isinstance(e.value, ValueError) and e.value.line is None


def test_misspelt_keys_carry_the_suggestion_and_location() -> None:
    with pytest.raises(cdock.ScenarioError) as e:
        cdock.Scenario.from_toml("[controller.ptsmc]\nt1 = 3.0\n")
    err = e.value
    assert (err.line, err.column, err.key) == (2, 1, "controller.ptsmc.t1")
    assert err.suggestion == "t1_s" and err.kind == "unknown_key" and err.file == "<string>"
    assert str(err).endswith("did you mean `t1_s`?")
    copy = pickle.loads(pickle.dumps(err))
    assert type(copy) is cdock.ScenarioError
    assert (copy.line, copy.key, copy.suggestion, str(copy)) == (2, err.key, "t1_s", str(err))
    with pytest.raises(cdock.ScenarioError) as e:
        cdock.Scenario.from_dict({"chaser": {"mas_kg": 150.0}})
    assert e.value.key == "chaser.mas_kg" and e.value.suggestion == "mass_kg"
    assert e.value.line is None and str(e.value).startswith("<dict>: error: key `chaser.mas_kg`")
    with pytest.raises(cdock.ScenarioError, match="did you mean") as e:
        cdock.Scenario(DEMO).get("staging.separation")
    assert e.value.suggestion == "staging.separations"


@pytest.mark.parametrize(
    ("d", "key", "pattern"),
    [
        ({"chaser": {"mass_kg": -1.0}}, "chaser.mass_kg", "must be > 0"),
        ({"chaser": {"mass_kg": math.inf}}, "chaser.mass_kg", "inf"),
        ({"chaser": {"mass_kg": None}}, "chaser.mass_kg", "None is not a value"),
        (
            {"chaser": {"offset_lvlh_m": np.array([0.0, np.nan, 0.0])}},
            "chaser.offset_lvlh_m",
            "NaN",
        ),
        ({"chaser": {"offset_lvlh_m": [0.0, 0.5, 0.0]}}, "chaser.offset_lvlh_m", "spheres"),
        (
            {"chaser": {"offset_lvlh_m": [[0.0], [1.0], [2.0]]}},
            "chaser.offset_lvlh_m",
            "invalid type",
        ),
        ({"chaser": {1: 2.0}}, "chaser", "keys must be strings"),
        ({"chaser": 5}, "chaser", "invalid type"),
        ({"controller": {"kind": "pid"}}, "controller.kind", "unknown variant"),
        ({"allocation": {"mode": "hybrid"}}, "allocation.mode", "unknown key"),
        (
            {"actuator": {"limit": "allocated"}, "allocation": {"chaser_voltage_max_v": -1.0}},
            "allocation.chaser_voltage_max_v",
            ">= 0",
        ),
        (
            {"actuator": {"limit": "allocated"}, "allocation": {"allocator": "qp"}},
            "allocation.allocator",
            "unknown variant",
        ),
    ],
)
def test_bad_dicts_raise_scenario_errors(d: dict[Any, Any], key: str, pattern: str) -> None:
    with pytest.raises(cdock.ScenarioError, match=pattern) as e:
        cdock.Scenario.from_dict(d)
    assert e.value.key == key


def test_self_referencing_values_do_not_crash() -> None:
    loop: list[Any] = []
    loop.append(loop)
    with pytest.raises(cdock.ScenarioError, match="nested more than 32 deep"):
        cdock.Scenario.from_dict({"chaser": {"offset_lvlh_m": loop}})
    table: dict[str, Any] = {}
    table["t"] = table
    with pytest.raises(cdock.ScenarioError, match="nested more than 32 deep"):
        cdock.Scenario.from_dict(table)
    with pytest.raises(cdock.ScenarioError, match="nested more than 32 deep"):
        cdock.Scenario.from_toml("").with_overrides({"chaser.offset_lvlh_m": loop})


def test_wrong_python_types_are_type_errors(tmp_path: Path) -> None:
    with pytest.raises(TypeError, match="d must be a dict, got list"):
        cdock.Scenario.from_dict([("chaser", {})])  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        cdock.Scenario.from_toml(b"name = 'x'")  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="overrides must be a dict"):
        cdock.Scenario(DEMO).with_overrides([("chaser.mass_kg", 1.0)])  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="override paths must be strings"):
        cdock.Scenario(DEMO).with_overrides({1: 2.0})  # type: ignore[dict-item]
    with pytest.raises(TypeError, match=r"scenario must be a cdock\.Scenario, got str"):
        cdock.run("scenarios/per_axis.toml")  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        cdock.Scenario(42)  # type: ignore[arg-type]
    with pytest.raises(FileNotFoundError, match="cannot read file"):
        cdock.Scenario(tmp_path / "missing.toml")
    (tmp_path / "binary.toml").write_bytes(b"\xff\xfe\x00")
    with pytest.raises(cdock.ScenarioError, match="not UTF-8"):
        cdock.Scenario(tmp_path / "binary.toml")


def test_a_failing_run_is_a_simulation_error() -> None:
    # A separation impulse above escape speed drives the orbit open at t = 10 s: the
    # scenario is valid, its simulation fails (the CLI exits 1 on it).
    s = cdock.Scenario(DEMO).with_overrides({"staging.interval_s": 10.0, "staging.v_sep_mps": 1e5})
    with pytest.raises(cdock.SimulationError, match="the simulation failed") as e:
        cdock.run(s)
    assert str(e.value).startswith(f"{DEMO} with overrides: error: the simulation failed: ")
    assert e.value.file == s.source
    assert isinstance(e.value, RuntimeError)


def test_sweep_plans_report_bad_files_like_the_cli(tmp_path: Path) -> None:
    text = '[sweep]\n[[parameter]]\npath = "controller.ptsmc.t1"\nvalues = [1.0]\n'
    with pytest.raises(cdock.ScenarioError) as e:
        cdock.SweepPlan.from_toml(text, source="s.toml")
    assert str(e.value).startswith("s.toml:3:8: error: parameter 1: `controller.ptsmc.t1`")
    assert str(e.value).endswith("did you mean `controller.ptsmc.t1_s`?")
    assert (e.value.line, e.value.column, e.value.kind) == (3, 8, "sweep")
    (tmp_path / "bad_base.toml").write_text("[chaser]\nmass_kg = -1.0\n")
    (tmp_path / "s.toml").write_text('[sweep]\nbase = "bad_base.toml"\n')
    with pytest.raises(cdock.ScenarioError, match=r"bad_base\.toml:2:11: error: key `chaser") as e:
        cdock.SweepPlan(tmp_path / "s.toml")
    assert e.value.key == "chaser.mass_kg"
    (tmp_path / "m.toml").write_text('[sweep]\nbase = "missing.toml"\n')
    with pytest.raises(cdock.ScenarioError, match="cannot read file"):
        cdock.SweepPlan(tmp_path / "m.toml")
    with pytest.raises(FileNotFoundError):
        cdock.SweepPlan(tmp_path / "none.toml")


def test_sweep_plan_cases_and_values() -> None:
    text = f"""
[sweep]
base = "{(SCENARIOS / "per_axis.toml").as_posix()}"
seed = 3
samples = 2
[[parameter]]
paths = ["controller.ptsmc.t1_s", "controller.ptsmc.t2_s"]
values = [7200, 10800.0]
[[parameter]]
path = "perturbations.chaser.disturbance.seed"
distribution = "integer"
low = -9223372036854775808
high = 9223372036854775807
"""
    plan = cdock.SweepPlan.from_toml(text)
    assert len(plan) == 4 and plan.base.endswith("per_axis.toml")
    assert plan.parameter_columns == [
        "controller.ptsmc.t1_s",
        "controller.ptsmc.t2_s",
        "perturbations.chaser.disturbance.seed",
    ]
    values = [plan.case_values(i) for i in range(4)]
    assert [v["controller.ptsmc.t1_s"] for v in values] == [7200.0, 7200.0, 10800.0, 10800.0]
    assert isinstance(values[0]["controller.ptsmc.t1_s"], float)
    assert plan.case_values(-1) == values[3]
    with pytest.raises(IndexError):
        plan.case(4)
    # The full integer range draws without overflow; negative seeds make invalid cases.
    seeds = [v["perturbations.chaser.disturbance.seed"] for v in values]
    assert len(set(seeds)) == 4
    for i, seed in enumerate(seeds):
        if seed < 0:
            with pytest.raises(cdock.ScenarioError) as e:
                plan.case(i)
            assert e.value.case == i
        else:
            assert plan.case(i).get("perturbations.chaser.disturbance.seed") == seed
