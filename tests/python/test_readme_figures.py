"""The README's figures are the code's: each quoted number is recomputed here (a run, a
sweep, a shipped example) and rendered as the README prints it, and the README must hold
that text. A change to a figure's source (the model, a scenario, a default) fails here
until the README says the new number.

Figures of campaigns too long for the test command (the 1000-case dispersion, its
variants, the horizon design: minutes to an hour) are read from their recorded outputs in
``tests/data/readme/`` (how to record them: its README.md); those records are tied to the
code by rerunning a sample of their cases, bit for bit.

Timings are not figures: each says when and where it was measured.
"""

from __future__ import annotations

import csv
import json
import math
import re
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import pytest

import cdock
from conftest import REPO, SCENARIOS

README = (REPO / "README.md").read_text(encoding="utf-8")
RECORDS = REPO / "tests" / "data" / "readme"


def section(title: str) -> str:
    """The README's text from the heading ``## title`` to the next ``## `` heading."""
    start = README.index(f"\n## {title}\n")
    end = README.find("\n## ", start + 1)
    return README[start : end if end >= 0 else None]


def grouped(x: float, decimals: int = 0) -> str:
    """``x`` with its thousands set apart by a space, as the README prints them."""
    return f"{x:,.{decimals}f}".replace(",", " ")


def sig(x: float, digits: int) -> str:
    """``digits`` significant digits, exponent without its leading zero (8.4e-5)."""
    return re.sub(
        r"e([-+])0*(\d)", lambda m: f"e{m.group(1).lstrip('+')}{m.group(2)}", f"{x:.{digits}g}"
    )


def sci(x: float, digits: int) -> str:
    """Scientific notation with ``digits`` significant digits, as 8.4e-3."""
    return re.sub(
        r"e([-+])0*(\d)", lambda m: f"e{m.group(1).lstrip('+')}{m.group(2)}", f"{x:.{digits - 1}e}"
    )


def quotes(text: str, *figures: str) -> None:
    """The README ``text`` holds every one of ``figures`` (line breaks read as spaces)."""
    flat = " ".join(text.split())
    missing = [f for f in figures if " ".join(f.split()) not in flat]
    assert not missing, f"the README does not say {missing}"


# -- the hybrid demo, the equal final potentials, the free target -----------------------


@pytest.fixture(scope="module")
def demo() -> dict[str, Any]:
    return cdock.run_demo().summary


def hybrid_with(overrides: dict[str, Any]) -> dict[str, Any]:
    scenario = cdock.Scenario(str(SCENARIOS / "hybrid.toml")).with_overrides(overrides)
    return cdock.run(scenario).summary


def test_the_hybrid_demo_figures(demo: dict[str, Any]) -> None:
    intro = README[: README.index("\n## Crate map")]
    hours = demo["end_time_s"] / 3600
    quotes(
        intro,
        f"docks at {hours:.2f} h on {demo['propellant_kg'] * 1e6:.1f} mg of propellant",
        f"Coulomb impulse of {demo['coulomb_impulse_ns']:.2f} N s",
    )
    equal = hybrid_with({"allocation.final_potentials": "equal"})
    quotes(
        section("Allocation and the paper's claims"),
        f"docks at {grouped(demo['end_time_s'])} s, using {demo['propellant_kg'] * 1e6:.2f} mg",
        f"{sci(demo['thruster_delta_v_mps'], 2)} m/s of thruster delta-v",
        f"Coulomb impulse of {demo['coulomb_impulse_ns']:.2f} N s",
        f"{equal['propellant_kg'] * 1e6:.1f} mg and {equal['coulomb_impulse_ns']:.2f} N s",
    )


def test_the_free_target_figures(demo: dict[str, Any]) -> None:
    free = hybrid_with({"target.reaction": "free"})
    text = " ".join(section("The plasma: spacecraft charging in the loop").split())
    quotes(
        text,
        f"docks at {grouped(free['end_time_s'])} s on {free['propellant_kg'] * 1e6:.2f} mg "
        f"of propellant with a Coulomb impulse of {free['coulomb_impulse_ns']:.3f} N s",
        f"(cancelled: {grouped(demo['end_time_s'])} s, {demo['propellant_kg'] * 1e6:.2f} mg, "
        f"{demo['coulomb_impulse_ns']:.3f} N s)",
        f"docks {grouped(free['end_time_s'] - demo['end_time_s'])} s later",
    )


# -- examples/compare_variants.py --------------------------------------------------------


def test_the_variant_comparison_is_the_examples_output() -> None:
    done = subprocess.run(
        [sys.executable, str(REPO / "examples" / "compare_variants.py")],
        capture_output=True,
        text=True,
        check=True,
        env={"MPLBACKEND": "Agg", **__import__("os").environ},
    )
    rows: dict[str, list[str]] = {}
    for line in done.stdout.splitlines():
        cells = [c.strip() for c in re.split(r"\s{2,}", line.strip())]
        if len(cells) == 8 and cells[1] == "docked":
            rows[cells[0]] = cells
    files = {
        "hybrid, staged": " (`hybrid.toml`)",
        "thrusters only, staged, T1 = T2 = 20 h": " (`thrusters_only.toml`)",
    }
    assert len(rows) == 5, rows
    text = section("Python")
    for name, (_, _, hours, mg, impulse, _, saturated, guarantee) in rows.items():
        impulse = "0" if float(impulse) == 0 else f"{impulse} N s"
        quotes(
            text,
            f"| {name}{files.get(name, '')} | {hours} | {mg} mg | {impulse} | {saturated} "
            f"| {guarantee} |",
        )


# -- the plasma experiment (scenarios/sweeps/plasma.toml) --------------------------------


@pytest.fixture(scope="module")
def plasma(
    documented_run: Callable[[str], tuple[subprocess.CompletedProcess[str], Path]],
) -> list[dict[str, str]]:
    """The plasma experiment as the README runs it."""
    done, clone = documented_run("sweep scenarios/sweeps/plasma.toml")
    assert done.returncode == 0, done.stderr
    with (clone / "results" / "plasma" / "cases.csv").open(newline="") as f:
        return list(csv.DictReader(f))


def potential_error(v: float) -> str:
    return f"{v / 1e3:.1f} kV" if v >= 1e3 else f"{sig(v, 2)} V"


def impulse(x: float) -> str:
    return f"{x:.3g} N s" if x >= 0.01 else f"{sig(x, 2)} N s"


def plasma_row(c: dict[str, str]) -> str:
    end = float(c["end_time_s"])
    outcome = c["outcome"] + (f" ({grouped(end)})" if c["outcome"] == "timeout" else "")
    light = c["environment.plasma.illumination"]
    preset = {"geo_moderate": "moderate", "geo_worst_case": "worst case"}[
        c["environment.plasma.preset"]
    ]
    plan = {"truth": "truth", "constant": "ignores"}[c["environment.plasma.plan"]]
    gun = f"{float(c['peak_gun_current_a']) * 1e3:.2f} mA / {float(c['gun_energy_j']) / end:.1f} W"
    target_peak = sig(float(c["peak_target_gun_required_a"]) * 1e6, 2)
    target = f"{target_peak} uA / {float(c['target_gun_energy_j']) / end:.2f} W"
    return (
        f"| {light} | {preset} | {plan} | {outcome} | {grouped(end)} | "
        f"{float(c['propellant_kg']) * 1e6:.2f} mg | {impulse(float(c['coulomb_impulse_ns']))} | "
        f"{gun} | {target} | {potential_error(float(c['max_potential_error_v']))} |"
    )


def test_the_plasma_table_is_the_sweeps_output(
    plasma: list[dict[str, str]], demo: dict[str, Any]
) -> None:
    text = section("The plasma: spacecraft charging in the loop")
    assert len(plasma) == 24
    quotes(text, f"{len(plasma)} cases")
    bipolar = [c for c in plasma if c["target.gun.kind"] == "bipolar"]
    table = [line for line in text.splitlines() if re.match(r"\| (sunlit|eclipse) \|", line)]
    assert table == [plasma_row(c) for c in bipolar]
    # The prose after it.
    truth = [c for c in bipolar if c["environment.plasma.plan"] == "truth"]
    most = max(float(c["propellant_kg"]) for c in truth)
    flat = " ".join(text.split())
    quotes(
        flat,
        f"docks at {grouped(demo['end_time_s'])} s on {demo['propellant_kg'] * 1e6:.2f} mg with "
        f"{demo['coulomb_impulse_ns']:.3f} N s",
        f"({grouped(demo['end_time_s'], 2)} s, to 0.3 ms)",
        f"(up to {(most - demo['propellant_kg']) * 1e6:.2f} mg more",
    )
    assert max(abs(float(c["end_time_s"]) - demo["end_time_s"]) for c in truth) <= 0.3e-3

    def case(light: str, preset: str, plan: str, gun: str) -> dict[str, str]:
        (c,) = [
            c
            for c in plasma
            if (c["environment.plasma.illumination"], c["environment.plasma.preset"])
            == (light, preset)
            and (c["environment.plasma.plan"], c["target.gun.kind"]) == (plan, gun)
        ]
        return c

    electron = case("sunlit", "geo_moderate", "truth", "electron")
    ion = case("eclipse", "geo_worst_case", "truth", "ion")
    quotes(
        flat,
        f"electron gun: {grouped(float(electron['target_gun_short_steps']))} short steps, a "
        f"{float(electron['max_potential_error_v']) / 1e3:.0f} kV error, "
        f"{electron['outcome']} at {grouped(float(electron['end_time_s']))} s",
        f"with an ion gun: {ion['outcome']} at {grouped(float(ion['end_time_s']))} s",
    )


def test_the_floating_potentials() -> None:
    """An isolated 1 m sphere in eclipse in the presets' plasmas (moderate: 1e6 m^-3 at
    2 keV for both species; NASA-TP-2361 worst case: 1.12e6 m^-3 at 12 keV electrons,
    2.36e5 m^-3 at 29.5 keV ions)."""
    text = " ".join(section("The plasma: spacecraft charging in the loop").split())
    moderate = cdock.maxwellian_floating_potential(
        n_e=1e6, t_e=2e3, n_i=1e6, t_i=2e3, area_m2=4 * math.pi
    ).phi_v
    worst = cdock.maxwellian_floating_potential(
        n_e=1.12e6, t_e=12e3, n_i=2.36e5, t_i=29.5e3, area_m2=4 * math.pi
    ).phi_v
    quotes(
        text,
        f"floats at -{grouped(abs(float(moderate)), 2)} V in a moderate plasma",
        f"-{grouped(abs(float(worst)))} V in the NASA-TP-2361 worst case",
    )


# -- the dispersion (scenarios/sweeps/dispersion.toml, 1000 cases: a recorded campaign) --


def recorded_cases() -> list[dict[str, str]]:
    with (RECORDS / "dispersion_cases.csv").open(newline="") as f:
        return list(csv.DictReader(f))


@pytest.mark.parametrize("case", [0, 17, 999])
def test_the_recorded_dispersion_is_the_codes(case: int, tmp_path: Path, cdock_bin: Path) -> None:
    """A sample of the recorded cases rerun now (`cdock run FILE --case N`) gives the
    recorded figures bit for bit: the record is the code's, or it must be recorded again."""
    out = tmp_path / "case"
    sweep = SCENARIOS / "sweeps" / "dispersion.toml"
    subprocess.run(
        [str(cdock_bin), "run", str(sweep), "--case", str(case), "--out", str(out)],
        check=True,
        capture_output=True,
    )
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))["summary"]
    row = recorded_cases()[case]
    assert int(row["case"]) == case
    for key in (
        "end_time_s",
        "propellant_kg",
        "min_distance_m",
        "peak_current_a",
        "saturated_fraction",
        "max_navigation_position_error_m",
        "max_potential_sensing_error_v",
        "max_force_error_n",
    ):
        assert float(row[key]) == summary[key], (
            f"case {case}: {key} is {summary[key]!r} now, {row[key]} recorded: record the "
            "campaigns again (tests/data/readme/README.md) and update the README"
        )


def moments(x: npt.NDArray[np.float64]) -> dict[str, float]:
    """The report's figures: mean, sample std, mean + 3 std, the 0.135 and 99.865 %
    quantiles (numpy's linear interpolation) and the largest value."""
    mean, std = float(x.mean()), float(x.std(ddof=1))
    low, high = np.quantile(x, [0.00135, 0.99865])
    return {
        "mean": mean,
        "std": std,
        "m3s": mean + 3 * std,
        "low": float(low),
        "high": float(high),
        "max": float(x.max()),
    }


def test_the_dispersion_report_is_the_recorded_campaigns() -> None:
    cases = recorded_cases()
    docked = [c for c in cases if c["docked"] == "1"]
    held = sum(c["guarantee"] == "held" for c in cases)
    n = len(cases)
    text = section("Dispersion: what the controller does not know")

    def pct(p: float) -> str:  # a lower bound: rounded down
        return f"{math.floor(p * 1e4) / 100:.2f} %"

    quotes(
        text,
        f"over {n} cases",
        f"**docked {len(docked)}/{n}**: the docking rate is at least "
        f"{pct(cdock.lower_bound(len(docked), n, 0.90))} at 90 % confidence "
        f"({pct(cdock.lower_bound(len(docked), n, 0.95))} at",
        f"**guarantee held {held}/{n}** (>= {pct(cdock.lower_bound(held, n, 0.90))} at 90 %): "
        f"in {n - held} cases",
    )

    def figures(key: str, scale: float) -> dict[str, float]:
        return moments(np.array([float(c[key]) for c in docked]) * scale)

    def row(label: str, key: str, scale: float, unit: str, decimals: int) -> str:
        """mean, std, mean + 3 std, 0.135 %, 99.865 %, max, to ``decimals`` in ``unit``
        (a std that rounds to 0 at them: to one significant digit)."""
        m = figures(key, scale)
        cells = [
            f"{m[k]:.{decimals}f} {unit}" for k in ("mean", "std", "m3s", "low", "high", "max")
        ]
        if round(m["std"], decimals) == 0:
            cells[1] = f"{sci(m['std'], 1)} {unit}"
        return f"| {label} | " + " | ".join(cells) + " |"

    nav = figures("max_navigation_position_error_m", 100)
    nav_v = figures("max_navigation_velocity_error_mps", 1e3)
    nav_cells = [
        f"{nav[k]:.1f} cm" + (f", {nav_v[k]:.2f} mm/s" if k in ("mean", "m3s", "max") else "")
        for k in ("mean", "std", "m3s", "low", "high", "max")
    ]
    table = [
        row("docking time", "docking_time_s", 1 / 3600, "h", 2),
        row("propellant", "propellant_kg", 1e6, "mg", 1),
        row("final miss (at docking)", "final_position_error_m", 1, "m", 3),
        row("closest approach (centres; contact 2 m)", "min_distance_m", 1, "m", 3),
        row("peak total current", "peak_current_a", 1e3, "mA", 2),
        row("saturated steps", "saturated_fraction", 100, "%", 2),
        "| largest navigation error | " + " | ".join(nav_cells) + " |",
        row("largest potential-sensing error", "max_potential_sensing_error_v", 1e-3, "kV", 2),
        row("largest force error (planned - actual)", "max_force_error_n", 1e6, "uN", 0),
    ]
    lines = text.splitlines()
    start = lines.index("| figure | mean | std | mean + 3 sigma | 0.135 % | 99.865 % | max |")
    assert lines[start + 2 : start + 2 + len(table)] == table


#: Cases per variant of the rerun of examples/dispersion_classes.py (its record beside the
#: full one, made by the same script: tests/data/readme/README.md).
PROBE_CASES = 5


def test_the_recorded_error_classes_are_the_examples() -> None:
    """examples/dispersion_classes.py on its first cases gives its recorded output, line for
    line: the full record (1000 cases per variant) was made by the same code."""
    done = subprocess.run(
        [
            sys.executable,
            str(REPO / "examples" / "dispersion_classes.py"),
            "--cases",
            str(PROBE_CASES),
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    recorded = (RECORDS / f"dispersion_classes_{PROBE_CASES}.txt").read_text(encoding="utf-8")
    assert done.stdout == recorded, (
        "examples/dispersion_classes.py prints otherwise than recorded: record the campaigns "
        "again (tests/data/readme/README.md) and update the README"
    )


def test_the_error_class_tables_are_the_recorded_campaign() -> None:
    recorded = (RECORDS / "dispersion_classes.txt").read_text(encoding="utf-8")
    rows = [line for line in recorded.splitlines() if line.startswith("| ") and "---" not in line]
    text = section("Dispersion: what the controller does not know")
    readme_rows = [
        line
        for line in text.splitlines()
        if re.match(r"\| (every error|no error|\w+ alone|\d+ %) \|", line)
    ]
    assert readme_rows == [r for r in rows if not r.startswith(("| variant", "| scale error"))]
    assert f"{len(recorded_cases())} cases of dispersion.toml per variant" in recorded

    def held(name: str) -> float:
        (row,) = [r for r in rows if r.startswith(f"| {name} |")]
        return int(row.split("|")[3].split("/")[0]) / len(recorded_cases())

    rates = (round(100 * held("no error")), round(100 * held("navigation alone")))
    quotes(text, "alone it takes the held rate from {} % to {} %".format(*rates))


def test_the_horizon_design_is_the_recorded_campaign() -> None:
    """`cdock design scenarios/sweeps/dispersion.toml`'s recorded design.json, rendered as
    the README's table; its first horizon is the dispersion's own (T1 + T2 = 20 h), whose
    recorded held and saturated counts are those of the recorded (and rerun) cases."""
    design = json.loads((RECORDS / "design.json").read_text(encoding="utf-8"))
    cases = recorded_cases()
    text = section("Dispersion: what the controller does not know")
    evaluations = sorted(design["evaluations"], key=lambda e: e["horizon_s"])
    first = design["evaluations"][0]
    assert first["horizon_s"] == 72_000.0
    assert first["held"] == sum(c["guarantee"] == "held" for c in cases)
    hours = [f"{e['horizon_s'] / 3600:.4g} h" for e in evaluations]
    quotes(
        text,
        "| T1 + T2 | " + " | ".join(hours) + " |",
        "| held of 1000 | " + " | ".join(str(e["held"]) for e in evaluations) + " |",
        f"**T1 + T2 = {design['horizon']['horizon_s'] / 3600:.2f} h**",
        f"{len(evaluations)} horizons on the same {design['cases']} cases, "
        f"{len(evaluations) * design['cases']} runs",
        "[{:.2f} h, {:.2f} h]".format(
            design["failed_below"]["horizon_s"] / 3600, design["horizon"]["horizon_s"] / 3600
        ),
        "| failures | " + " | ".join(failures(e["verdicts"]) for e in evaluations) + " |",
    )


def failures(verdicts: dict[str, int]) -> str:
    """A horizon's cases whose guarantee did not hold, by why ("-": none)."""
    kinds = {"void_saturated": "saturated", "missed": "missed", "undecided": "undecided"}
    said = [f"{verdicts[k]} {name}" for k, name in kinds.items() if verdicts[k]]
    assert verdicts["held"] + sum(verdicts[k] for k in kinds) == verdicts["cases"], verdicts
    return ", ".join(said) or "-"


def test_the_per_axis_ptsmc_figures() -> None:
    per_axis = cdock.Scenario(str(SCENARIOS / "per_axis.toml"))
    s = cdock.run(per_axis).summary
    horizon = 72_000.0  # T1 + T2 of per_axis.toml
    text = section("What the controllers achieve (demo scenario, per-axis authority)")
    assert s["guarantee"] == "held" and s["saturated_fraction"] == 0.0
    quotes(
        text,
        f"**docks at {grouped(s['end_time_s'])} s ({s['end_time_s'] / 3600:.1f} h, "
        f"{s['end_time_s'] / horizon:.0%} of T1 + T2)**".replace("%", " %"),
        f"(peak demand {sci(s['peak_demand_mps2'], 2)} m/s^2",
        f"control delta-v {sci(s['delta_v_mps'], 3)} m/s, guarantee held",
    )
    short = cdock.run(
        per_axis.with_overrides({"controller.ptsmc.t1_s": 3600.0, "controller.ptsmc.t2_s": 3600.0})
    ).summary
    assert short["saturated_fraction"] > 0 and short["guarantee"] == "void_saturated"
    quotes(
        text,
        "With `T1 = T2 = 1 h` the same authority saturates and the run reports the guarantee void",
    )


def test_a_plan_that_ignores_the_sunlit_plasma(demo: dict[str, Any]) -> None:
    """Sunlit, moderate plasma, `plan = "constant"` (I_env = 0): the chaser floats where
    the photoelectrons balance the plasma, the Coulomb impulse is a sliver of the planned
    (vacuum) one, and the chaser meets the target at the speed of its last record."""
    ignores = cdock.run(
        cdock.Scenario(str(SCENARIOS / "hybrid.toml")).with_overrides(
            {
                "environment.plasma.preset": "geo_moderate",
                "environment.plasma.illumination": "sunlit",
                "environment.plasma.plan": "constant",
            }
        )
    )
    chaser = ignores.series["actual_potentials_v"][:, 0]
    assert np.ptp(chaser) < 1e-9  # one floating potential throughout
    speed = float(np.linalg.norm(ignores.series["rho_dot_mps"][-1]))
    share = ignores.summary["coulomb_impulse_ns"] / demo["coulomb_impulse_ns"]
    assert ignores.summary["outcome"] == "collision"
    quotes(
        section("The plasma: spacecraft charging in the loop"),
        f"In sunlight the chaser floats at +{chaser[0]:.1f} V",
        f"({sci(share, 2)} of the planned impulse)",
        f"meets the target at {speed * 1e3:.1f} mm/s, a collision",
    )


def test_a_velocity_bias_on_a_long_horizon_docks_late() -> None:
    """hybrid_uncertain.toml at T1 = T2 = 20 h, with its velocity bias and with 5e-5 m/s:
    the larger bias holds the position error near the tolerance for longer."""
    long = cdock.Scenario(str(SCENARIOS / "hybrid_uncertain.toml")).with_overrides(
        {"controller.ptsmc.t1_s": 72_000.0, "controller.ptsmc.t2_s": 72_000.0}
    )
    own = cdock.run(long).summary
    biased = cdock.run(
        long.with_overrides({"uncertainty.navigation.velocity_bias_mps": [5e-5, 5e-5, 5e-5]})
    ).summary
    assert own["outcome"] == biased["outcome"] == "docked"
    quotes(
        section("Dispersion: what the controller does not know"),
        f"at T1 = T2 = 20 h (T1 + T2 = 40 h) `hybrid_uncertain.toml` docks at "
        f"{own['end_time_s'] / 3600:.2f} h with its 2e-5 m/s of bias and at "
        f"{biased['end_time_s'] / 3600:.2f} h with 5e-5 m/s",
    )


def test_the_python_examples_comments() -> None:
    """The figures in the README's Python example's comments."""
    demo = cdock.Scenario(str(SCENARIOS / "per_axis.toml"))
    fast = demo.with_overrides(
        {
            "controller.ptsmc.t1_s": 7200,
            "controller.ptsmc.t2_s": 7200,
            "simulation.duration_s": None,
            "chaser.offset_lvlh_m[1]": -30.0,
        }
    )
    (warning,) = fast.warnings
    demand, authority = (float(x) for x in re.findall(r"(\d\.\d+e-\d+) m/s\^2", warning))
    assert cdock.run(fast).summary["outcome"] == "collision"
    # The per-axis authority: that of one boosted thruster on the 150 kg chaser.
    quotes(
        section("What the controllers achieve (demo scenario, per-axis authority)"),
        f"thruster ({authority * 150.0 * 1e6:.0f} uN at `V_c = +20 kV`",
    )
    quotes(
        section("Python"),
        f"(T1 = T2 = 2 h from 30 m asks {demand / authority:.0f}x the authority: "
        "closer.warnings says so, and it collides)",
        f"cdock.lower_bound(852, 852, 0.90) # {cdock.lower_bound(852, 852, 0.9):.5f}...: "
        "852 clean cases show 99.73 %",
    )
