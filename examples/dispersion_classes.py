#!/usr/bin/env python3
"""Which error costs most: the shipped dispersion (``scenarios/sweeps/dispersion.toml``)
with every error model on, with none, and with each class alone; then with the
potential-sensing scale error swept from 1 to 15 %.

Every variant runs the same cases (the same dispersed initial states, masses and error
seeds: common random numbers) with the other classes' keys set to zero through
``Scenario.with_overrides``, in parallel in Rust (``cdock.sweep``), and is summarised by
``cdock.dispersion_report``: the docking and guarantee-held rates with their one-sided
lower bounds at 90 % (Clopper-Pearson), and the 3-sigma figures. It prints two Markdown
tables (the README's dispersion section).

Usage::

    python examples/dispersion_classes.py               # 1000 cases per variant
    python examples/dispersion_classes.py --cases 100   # fewer
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import cdock

#: The shipped dispersion sweep.
SWEEP = Path(__file__).resolve().parents[1] / "scenarios" / "sweeps" / "dispersion.toml"

#: The keys of each error class, each set to zero to switch the class off.
ZERO3 = [0.0, 0.0, 0.0]
OFF: dict[str, dict[str, Any]] = {
    "navigation": {
        f"uncertainty.navigation.{k}": ZERO3
        for k in ("position_noise_m", "velocity_noise_mps", "position_bias_m", "velocity_bias_mps")
    },
    "sensing": {
        f"uncertainty.sensing.{craft}_{k}": 0.0
        for craft in ("target", "chaser")
        for k in ("scale", "bias_v", "noise_v")
    },
    "actuators": {
        **{
            f"uncertainty.actuators.{k}": 0.0
            for k in ("emitter_scale", "gun_scale", "current_noise", "misalignment_rad")
        },
        "uncertainty.actuators.delay_steps": 0,
    },
}


def variants() -> dict[str, dict[str, Any]]:
    """name -> overrides: all on, none, and each class alone."""
    out: dict[str, dict[str, Any]] = {"every error": {}}
    out["no error"] = {k: v for off in OFF.values() for k, v in off.items()}
    for alone in OFF:
        out[f"{alone} alone"] = {
            k: v for name, off in OFF.items() if name != alone for k, v in off.items()
        }
    return out


def row(name: str, report: cdock.DispersionReport) -> str:
    """One Markdown row of a variant's report."""
    d, h, m = report.docked, report.guarantee_held, report.metrics

    def three_sigma(key: str, scale: float, fmt: str) -> str:
        s = m.get(key)
        return "-" if s is None else format(s.mean_plus_3sigma * scale, fmt)

    closest = m.get("min_distance_m")
    return (
        f"| {name} | {d.successes}/{d.cases} (>= {100 * d.lower_90:.2f} %) "
        f"| {h.successes}/{h.cases} (>= {100 * h.lower_90:.2f} %) "
        f"| {three_sigma('docking_time_s', 1 / 3600, '.2f')} h "
        f"| {three_sigma('propellant_kg', 1e6, '.1f')} mg "
        f"| {'-' if closest is None else format(closest.min, '.3f')} m "
        f"| {three_sigma('saturated_fraction', 100, '.2f')} % |"
    )


HEADER = (
    "| variant | docked (90 % bound) | guarantee held (90 % bound) | docking time mean+3s "
    "| propellant mean+3s | closest approach min | saturated steps mean+3s |\n"
    "|---|---|---|---|---|---|---|"
)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=1000, help="cases per variant")
    args = parser.parse_args()
    plan = cdock.SweepPlan(str(SWEEP))
    cases = plan.cases()[: args.cases]

    def report(overrides: dict[str, Any]) -> cdock.DispersionReport:
        runs = cdock.sweep([c.with_overrides(overrides) for c in cases], return_exceptions=True)
        return cdock.dispersion_report(runs)

    print(f"{len(cases)} cases of {SWEEP.name} per variant\n")
    print(HEADER)
    for name, overrides in variants().items():
        print(row(name, report(overrides)), flush=True)
    print("\npotential-sensing scale error (both craft), every other error on\n")
    print(HEADER.replace("| variant |", "| scale error |", 1))
    for scale in (0.01, 0.02, 0.05, 0.10, 0.15):
        overrides = {
            "uncertainty.sensing.target_scale": scale,
            "uncertainty.sensing.chaser_scale": scale,
        }
        print(row(f"{100 * scale:.0f} %", report(overrides)), flush=True)


if __name__ == "__main__":
    main()
