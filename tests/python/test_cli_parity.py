"""Python and the ``cdock`` command agree bit for bit: the same scenario gives the same
time series (timeseries.csv), the same summary (summary.json), the same error messages,
and the same sweep cases (cases.csv)."""

from __future__ import annotations

import csv
import json
import re
import subprocess
from decimal import Decimal
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import cdock
from conftest import REPO

#: summary.json's serde names of the enums -> the Python (and cases.csv) names.
ENUM_NAMES = {
    "Docked": "docked",
    "Collision": "collision",
    "SoftContact": "soft_contact",
    "Timeout": "timeout",
    "Arcing": "arcing",
    "StoppedSaturated": "stopped_saturated",
    "Held": "held",
    "Missed": "missed",
    "VoidSaturated": "void_saturated",
    "NotApplicable": "not_applicable",
    "Undecided": "undecided",
}

#: The CSV header of a PTSMC run, written out here (docs/cli.md) rather than taken from
#: the code under test, with the series column and component each CSV column holds.
PTSMC_CSV = {
    "t_s": ("t_s", None),
    "rho_r_m": ("rho_m", 0),
    "rho_t_m": ("rho_m", 1),
    "rho_n_m": ("rho_m", 2),
    "rho_dot_r_mps": ("rho_dot_mps", 0),
    "rho_dot_t_mps": ("rho_dot_mps", 1),
    "rho_dot_n_mps": ("rho_dot_mps", 2),
    "dock_error_m": ("dock_error_m", None),
    "u_r_mps2": ("u_rtn_mps2", 0),
    "u_t_mps2": ("u_rtn_mps2", 1),
    "u_n_mps2": ("u_rtn_mps2", 2),
    "demand_r_mps2": ("demand_rtn_mps2", 0),
    "demand_t_mps2": ("demand_rtn_mps2", 1),
    "demand_n_mps2": ("demand_rtn_mps2", 2),
    "saturated": ("saturated", None),
    "mass_kg": ("mass_kg", None),
    "stage": ("stage", None),
    "sigma_r_per_s": ("sigma", 0),
    "sigma_t_per_s": ("sigma", 1),
    "sigma_n_per_s": ("sigma", 2),
    "xi_p_r": ("xi", 0),
    "xi_p_t": ("xi", 1),
    "xi_p_n": ("xi", 2),
    "xi_v_r_per_s": ("xi", 3),
    "xi_v_t_per_s": ("xi", 4),
    "xi_v_n_per_s": ("xi", 5),
    **{
        f"target_{e}": ("target_mee", i) for i, e in enumerate(["p_m", "f", "g", "h", "k", "l_rad"])
    },
    **{
        f"chaser_{e}": ("chaser_mee", i) for i, e in enumerate(["p_m", "f", "g", "h", "k", "l_rad"])
    },
}
LYAPUNOV_XI = ["xi_p_m", "xi_f", "xi_g", "xi_h", "xi_k", "xi_l_rad"]

#: The actuator columns an allocated run with six thrusters adds after PTSMC_CSV (docs/cli.md),
#: with the series key and index each holds.
ALLOCATED_CSV = {
    "chaser_potential_v": ("potentials_v", (0,)),
    "target_potential_v": ("potentials_v", (1,)),
    "gun_current_a": ("gun_current_a", ()),
    **{
        f"i_{sign}_{k + 1}_a": ("thruster_currents_a", (k, j))
        for k in range(6)
        for j, sign in enumerate(["plus", "minus"])
    },
    **{f"coulomb_{a}_n": ("coulomb_force_rtn_n", (i,)) for i, a in enumerate("rtn")},
    **{f"thrust_{a}_n": ("thrust_force_rtn_n", (i,)) for i, a in enumerate("rtn")},
    "charge_residual_a": ("charge_residual_a", ()),
    "force_residual_n": ("force_residual_n", ()),
    "mass_flow_kg_s": ("mass_flow_kg_s", ()),
}


def cli(binary: Path, *args: str, cwd: Path = REPO) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [str(binary), *args], cwd=cwd, capture_output=True, text=True, check=False
    )


def read_csv(path: Path) -> tuple[list[str], list[list[str]]]:
    with path.open(newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def assert_shortest(cell: str) -> float:
    """The cell reads back to a float whose shortest text (Python's repr) has as many
    significant digits: the CLI wrote a shortest round-trip representation. (Not always
    the same digits: for a value exactly halfway, e.g. -8.8214874267578125e-5, both
    ...812e-5 and ...813e-5 are shortest and read back to it.)"""
    x = float(cell)
    if np.isfinite(x) and x != 0.0:
        ours = Decimal(cell).normalize().as_tuple().digits
        shortest = Decimal(repr(x)).normalize().as_tuple().digits
        assert len(ours) == len(shortest), (cell, repr(x))
    return x


def same_bits(a: np.ndarray[Any, Any], b: np.ndarray[Any, Any]) -> bool:
    """Equal element for element, bit for bit (-0.0 differs from 0.0, NaN equals NaN)."""
    a, b = np.ascontiguousarray(a), np.ascontiguousarray(b)
    if a.dtype != b.dtype or a.shape != b.shape:
        return False
    if a.dtype == np.float64:
        return bool(np.array_equal(a.view(np.uint64), b.view(np.uint64)))
    return bool(np.array_equal(a, b))


def series_from_csv(header: list[str], rows: list[list[str]]) -> dict[str, np.ndarray[Any, Any]]:
    """The CSV columns regrouped into the Python series' arrays (cdock.series_columns)."""
    controller = "lyapunov" if "xi_p_m" in header else "ptsmc"
    thrusters = sum(name.startswith("i_plus_") for name in header) or None
    plasma = "actual_chaser_potential_v" in header
    index = {name: j for j, name in enumerate(header)}
    out: dict[str, np.ndarray[Any, Any]] = {}
    for col in cdock.series_columns(controller, thrusters, plasma=plasma):
        cells = [[row[index[name]] for name in col["csv"]] for row in rows]
        if col["dtype"] == "float64":
            values = np.array([[assert_shortest(c) for c in r] for r in cells], dtype=np.float64)
        elif col["dtype"] == "bool":
            assert {c for r in cells for c in r} <= {"0", "1"}
            values = np.array([[c == "1" for c in r] for r in cells], dtype=np.bool_)
        else:
            values = np.array([[int(c) for c in r] for r in cells], dtype=np.int64)
        out[col["key"]] = values.reshape(len(rows), *col["shape"])
    return out


def assert_same_summary(cli_json: dict[str, Any], py: dict[str, Any]) -> None:
    core = dict(cli_json.pop("summary"))
    for key in ("outcome", "guarantee"):
        core[key] = ENUM_NAMES[core[key]]
    expected = {**cli_json, **core}
    assert set(py) == set(expected)
    for key, value in expected.items():
        assert py[key] == value, key
        assert type(py[key]) is type(value), key


def test_per_axis_run_equals_the_cli_bit_for_bit(cdock_bin: Path, tmp_path: Path) -> None:
    out = tmp_path / "per_axis"
    done = cli(cdock_bin, "run", "scenarios/per_axis.toml", "--out", str(out))
    assert done.returncode == 0, done.stderr

    header, rows = read_csv(out / "timeseries.csv")
    assert header == list(PTSMC_CSV)
    from_cli = series_from_csv(header, rows)
    assert len(rows) > 500

    result = cdock.run(cdock.Scenario.from_file("scenarios/per_axis.toml"))
    assert set(result.series) == set(from_cli)
    for key, column in from_cli.items():
        assert same_bits(result.series[key], column), key
    # Column by column through the hand-written mapping (independent of series_columns).
    for name, (key, i) in PTSMC_CSV.items():
        ours = result.series[key] if i is None else result.series[key][:, i]
        theirs = [row[header.index(name)] for row in rows]
        if key == "saturated":
            assert [str(int(x)) for x in ours] == theirs
        elif key == "stage":
            assert [str(x) for x in ours] == theirs
        else:
            assert same_bits(ours, np.array([float(x) for x in theirs])), name

    summary = json.loads((out / "summary.json").read_text())
    assert summary["scenario"]["source"] == "scenarios/per_axis.toml"
    assert_same_summary(summary, result.summary)


@pytest.mark.parametrize(
    ("base", "overrides"),
    [
        ("hybrid.toml", "[simulation]\nduration_s = 2400.0\nrecord_every = 20\n"),
        ("thrusters_only.toml", ""),
    ],
)
def test_allocated_runs_equal_the_cli_bit_for_bit(
    cdock_bin: Path, tmp_path: Path, base: str, overrides: str
) -> None:
    path = tmp_path / base
    path.write_text((REPO / "scenarios" / base).read_text() + overrides)
    done = cli(cdock_bin, "run", str(path), "--out", str(tmp_path / "out"))
    assert done.returncode == 0, done.stderr
    header, rows = read_csv(tmp_path / "out" / "timeseries.csv")
    assert header == list(PTSMC_CSV) + list(ALLOCATED_CSV)
    result = cdock.run(cdock.Scenario.from_file(path))
    from_cli = series_from_csv(header, rows)
    assert set(result.series) == set(from_cli)
    for key, column in from_cli.items():
        assert same_bits(result.series[key], column), key
    # The actuator columns through the hand-written mapping.
    for name, (key, i) in ALLOCATED_CSV.items():
        dims = result.series[key].shape[1:]
        ours = result.series[key].reshape(len(rows), -1)[
            :, int(np.ravel_multi_index(i, dims)) if i else 0
        ]
        theirs = np.array([float(row[header.index(name)]) for row in rows])
        assert same_bits(ours, theirs), name
    assert result.series["thruster_currents_a"].shape == (len(rows), 6, 2)
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["actuation"]["thruster_count"] == 6
    assert_same_summary(summary, result.summary)
    if base == "hybrid.toml":
        # The built-in demo of both (`cdock run` without a file, run_demo) is hybrid.toml:
        # run_demo with the same cuts gives the CLI's numbers under the built-in's name.
        demo = cdock.run_demo(duration_s=2400.0, record_every=20)
        assert set(demo.series) == set(from_cli)
        for key, column in from_cli.items():
            assert same_bits(demo.series[key], column), key
        summary = json.loads((tmp_path / "out" / "summary.json").read_text())
        summary["scenario"]["source"] = "<built-in demo>"
        assert_same_summary(summary, demo.summary)


def test_the_eq71_warning_equals_the_cli(cdock_bin: Path, tmp_path: Path) -> None:
    """A run of the eq 71 mode warns alike in both: the CLI's stderr line after the run,
    summary.json's warnings and Python's summary["warnings"] (the largest charge-balance
    residual of the run, to the bit)."""
    path = tmp_path / "eq71.toml"
    path.write_text(
        '[actuator]\nlimit = "allocated"\n[allocation]\nallocator = "simplified"\n'
        "[simulation]\nduration_s = 120.0\n"
    )
    done = cli(cdock_bin, "run", str(path), "--out", "out", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    result = cdock.run(cdock.Scenario(path))
    [warning] = result.summary["warnings"]
    assert "keeps no charge balance" in warning
    assert done.stderr == f"{path}: warning: {warning}\n"
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["warnings"] == [warning]
    assert_same_summary(summary, result.summary)


def test_a_lyapunov_run_equals_the_cli(cdock_bin: Path, tmp_path: Path) -> None:
    text = (
        "[orbit.mee]\np_m = 42164e3\nf = 0.0\ng = 0.0\nh = 0.0\nk = 0.0\nl_deg = 10.0\n"
        '[controller]\nkind = "lyapunov"\n[simulation]\nduration_s = 1800.0\nrecord_every = 7\n'
    )
    path = tmp_path / "lyap.toml"
    path.write_text(text)
    done = cli(cdock_bin, "run", str(path), "--out", str(tmp_path / "out"))
    assert done.returncode == 0, done.stderr
    header, rows = read_csv(tmp_path / "out" / "timeseries.csv")
    assert header[20:26] == LYAPUNOV_XI
    result = cdock.run(cdock.Scenario(path))
    assert result.summary["scenario"]["controller"] == "lyapunov"
    for key, column in series_from_csv(header, rows).items():
        assert same_bits(result.series[key], column), key
    assert_same_summary(json.loads((tmp_path / "out" / "summary.json").read_text()), result.summary)


BAD = {
    "typo.toml": "[orbit.classical]\na_m = 42164e3\ninclinaton_deg = 5.0\n",
    "range.toml": "[orbit.classical]\ne = 1.2\n",
    "type.toml": '[staging]\nseparations = 3\nstage_mass_kg = "ten"\n',
    "syntax.toml": "[chaser\nmass_kg = 1.0\n",
    "negative_mass.toml": "[chaser]\nmass_kg = -5.0\n",
    "allocation_key.toml": "[allocation]\nchaser_voltage_max = 1\n",
    "allocation_range.toml": (
        '[actuator]\nlimit = "allocated"\n[allocation.gun]\ncurrent_max_a = 0.0\n'
    ),
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_error_messages_equal_the_cli(cdock_bin: Path, tmp_path: Path, name: str) -> None:
    (tmp_path / name).write_text(BAD[name])
    done = cli(cdock_bin, "check", name, cwd=tmp_path)
    assert done.returncode == 2
    message = done.stderr.strip()
    with pytest.raises(cdock.ScenarioError) as e:
        cdock.Scenario.from_file(tmp_path / name)
    ours = str(e.value).replace(str(tmp_path / name), name)
    assert ours == message
    m = re.match(rf"{re.escape(name)}:(\d+):(\d+): error: key `([^`]+)`", message)
    if m is not None:
        assert (e.value.line, e.value.column, e.value.key) == (int(m[1]), int(m[2]), m[3])
    assert e.value.file == str(tmp_path / name)
    # From a string: the same message under the name <string>.
    with pytest.raises(cdock.ScenarioError) as s:
        cdock.Scenario.from_toml(BAD[name])
    assert str(s.value) == message.replace(name, "<string>", 1)


SWEEP = """
[sweep]
name = "parity"
seed = 11
samples = 4

[scenario.controller.ptsmc]
t1_s = 1800.0
t2_s = 1800.0
[scenario.actuator]
limit = "none"
[scenario.staging]
separations = 1
interval_s = 900.0
[scenario.simulation]
record_every = 600
[scenario.perturbations.chaser.disturbance]
enabled = true
bound_mps2 = 5e-9

[[parameter]]
path = "staging.separations"
values = [0, 1]

[[parameter]]
path = "chaser.offset_lvlh_m"
distribution = "normal"
mean = [0.0, -10.0, 0.0]
std = [0.5, 1.0, 0.5]

[[parameter]]
path = "perturbations.chaser.disturbance.seed"
distribution = "seed"

[[parameter]]
path = "chaser.mass_kg"
values = [150.0, -1.0]
"""


def test_sweep_plan_and_sweep_equal_cdock_sweep(cdock_bin: Path, tmp_path: Path) -> None:
    (tmp_path / "s.toml").write_text(SWEEP)
    done = cli(cdock_bin, "sweep", "s.toml", "--out", "out", "--threads", "2", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    header, rows = read_csv(tmp_path / "out" / "cases.csv")
    plan = cdock.SweepPlan(tmp_path / "s.toml")
    assert len(plan) == len(rows) == 16
    assert (plan.name, plan.seed, plan.samples) == ("parity", 11, 4)
    assert header[1 : 1 + len(plan.parameter_columns)] == plan.parameter_columns
    valid: list[int] = []
    for i, row in enumerate(rows):
        values = plan.case_values(i)
        cells = row[1 : 1 + len(values)]
        for (col, v), cell in zip(values.items(), cells, strict=True):
            assert type(v)(cell) == v, (i, col)
        if row[header.index("outcome")] == "invalid":
            with pytest.raises(cdock.ScenarioError, match=r"chaser\.mass_kg") as e:
                plan.case(i)
            assert e.value.case == i and e.value.key == "chaser.mass_kg"
        else:
            valid.append(i)
    assert len(valid) == 8
    results = cdock.sweep([plan.case(i) for i in valid], workers=2)
    for i, r in zip(valid, results, strict=True):
        by_name = dict(zip(header, rows[i], strict=True))
        s = r.summary
        assert by_name["outcome"] == s["outcome"]
        assert by_name["guarantee"] == s["guarantee"]
        for key in (
            "end_time_s",
            "delta_v_mps",
            "saturated_fraction",
            "final_position_error_m",
            "min_distance_m",
            "peak_demand_mps2",
            "final_mass_kg",
            "propellant_kg",
            "coulomb_impulse_ns",
            "peak_current_a",
        ):
            assert float(by_name[key]) == s[key], (i, key)
