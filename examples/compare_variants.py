#!/usr/bin/env python3
"""Compare scenario variants from Python: hybrid Coulomb + electrospray actuation against
electrosprays only, and staged against unstaged.

Each variant is a base scenario file from ``scenarios/`` (``hybrid.toml``: allocated
actuation with +-20 kV potentials and an electron gun; ``thrusters_only.toml``: the same
allocator with zero potentials and no gun, T1 = T2 = 20 h) plus one dict of overrides
(``Scenario.with_overrides`` paths, the same paths as a sweep file's parameters); every
variant runs in parallel in Rust with ``cdock.sweep``. The script prints one table per
comparison (outcome, docking time, propellant, Coulomb impulse, control delta-v, fraction
of saturated control steps, predefined-time guarantee) and, with ``--figures DIR``, saves
one overlay figure per comparison and the standard figures of every variant
(``cdock.plot``).

Usage::

    python examples/compare_variants.py                 # tables
    python examples/compare_variants.py --figures out   # and figures (needs matplotlib)
    python examples/compare_variants.py --fast          # coarser series, fewer figures
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

import cdock

#: The repository's scenario files.
SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"

#: The demo's horizon, s (T1 = T2 = 10 h).
TEN_HOURS_S = 36_000.0

#: name -> (base scenario file in scenarios/, overrides). One variant = one dict.
VARIANTS: dict[str, tuple[str, dict[str, Any]]] = {
    "hybrid, staged": ("hybrid.toml", {}),
    "hybrid, unstaged": ("hybrid.toml", {"staging.separations": 0}),
    "thrusters only, staged, T1 = T2 = 10 h": (
        "thrusters_only.toml",
        {
            "controller.ptsmc.t1_s": TEN_HOURS_S,
            "controller.ptsmc.t2_s": TEN_HOURS_S,
            # Saturated, the guarantee is void: run as long as the 20 h variant.
            "simulation.duration_s": 4 * TEN_HOURS_S,
        },
    ),
    "thrusters only, staged, T1 = T2 = 20 h": ("thrusters_only.toml", {}),
    "thrusters only, unstaged, T1 = T2 = 20 h": (
        "thrusters_only.toml",
        {"staging.separations": 0},
    ),
}

#: title -> the variants it compares.
COMPARISONS: dict[str, list[str]] = {
    "hybrid against thrusters only": [
        "hybrid, staged",
        "thrusters only, staged, T1 = T2 = 10 h",
        "thrusters only, staged, T1 = T2 = 20 h",
    ],
    "staged against unstaged": [
        "hybrid, staged",
        "hybrid, unstaged",
        "thrusters only, staged, T1 = T2 = 20 h",
        "thrusters only, unstaged, T1 = T2 = 20 h",
    ],
}

#: Columns of the printed table.
HEADER = (
    "variant",
    "outcome",
    "docking time",
    "propellant (mg)",
    "Coulomb impulse (N s)",
    "delta-v (m/s)",
    "saturated",
    "guarantee",
)


def scenarios(fast: bool) -> dict[str, cdock.Scenario]:
    """Every variant's scenario; ``fast`` records the time series every 600 control steps
    (the physics is unchanged: only the decimation differs)."""
    out: dict[str, cdock.Scenario] = {}
    for name, (base, overrides) in VARIANTS.items():
        extra: dict[str, Any] = {"simulation.record_every": 600} if fast else {}
        out[name] = cdock.Scenario(SCENARIOS / base).with_overrides({**overrides, **extra})
    return out


def row(name: str, result: cdock.SimResult | BaseException) -> tuple[str, ...]:
    """One table row: the variant's outcome, docking time (h), propellant, Coulomb impulse,
    delta-v, saturation, guarantee."""
    if isinstance(result, BaseException):
        return (name, "failed", "-", "-", "-", "-", "-", str(result).splitlines()[0][:60])
    s = result.summary
    docked = s["docking_time_s"]
    when = f"{docked / 3600:.2f} h" if docked is not None else f"> {s['end_time_s'] / 3600:.1f} h"
    g = s["guarantee"]
    if s["guarantee_time_s"] is not None:
        g = f"{g} (T1 + T2 = {s['guarantee_time_s'] / 3600:g} h)"
    return (
        name,
        s["outcome"],
        when,
        f"{1e6 * s['propellant_kg']:.2f}",
        f"{s['coulomb_impulse_ns']:.3f}",
        f"{s['delta_v_mps']:.3e}",
        f"{100 * s['saturated_fraction']:.1f} %",
        g,
    )


def table(rows: list[tuple[str, ...]]) -> str:
    """A plain-text table with a header line."""
    widths = [max(len(r[i]) for r in [HEADER, *rows]) for i in range(len(HEADER))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)) for r in [HEADER, *rows]]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(line.rstrip() for line in lines)


def save_figures(
    results: dict[str, cdock.SimResult | BaseException], out: Path, fast: bool
) -> list[Path]:
    """One overlay figure per comparison (distance to the docking point, mass) and the
    standard figures of each variant in a sub-folder (``fast``: of the first variant only,
    at a low resolution)."""
    from matplotlib.figure import Figure

    import cdock.plot

    dpi = 50 if fast else 100
    out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    for k, (title, names) in enumerate(COMPARISONS.items()):
        fig = Figure(figsize=(12, 8), layout="constrained")
        err_ax, mass_ax = fig.subplots(2, 1, sharex=True)
        for name in names:
            r = results[name]
            if isinstance(r, BaseException):
                continue
            t_h = r.series["t_s"] / 3600
            err_ax.semilogy(t_h, r.series["dock_error_m"], label=name)
            mass_ax.plot(t_h, r.series["mass_kg"], label=name)
        err_ax.axhline(0.05, color="green", ls="--", lw=1, label="position tolerance")
        err_ax.set_ylabel("distance to the docking point (m)")
        mass_ax.set_ylabel("chaser mass (kg)")
        mass_ax.set_xlabel("time (h)")
        err_ax.legend(fontsize="small")
        fig.suptitle(title)
        path = out / f"comparison_{k + 1}.png"
        fig.savefig(path, dpi=dpi)
        written.append(path)
    for i, r in enumerate(results.values()):
        if fast and i > 0:
            break
        if not isinstance(r, BaseException):
            written += cdock.plot.save_all(r, out / f"variant_{i + 1}", dpi=dpi)
    return written


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--figures", type=Path, help="save figures into this folder")
    parser.add_argument(
        "--fast", action="store_true", help="coarser time series, fewer and low-dpi figures"
    )
    parser.add_argument("--workers", type=int, default=None, help="threads (default: one per core)")
    args = parser.parse_args(argv)

    cases = scenarios(args.fast)
    results = dict(
        zip(
            cases,
            cdock.sweep(
                list(cases.values()),
                args.workers,
                keep_series=args.figures is not None,
                return_exceptions=True,
            ),
            strict=True,
        )
    )
    for title, names in COMPARISONS.items():
        print(f"\n{title}\n")
        print(table([row(n, results[n]) for n in names]))
    if args.figures is not None:
        written = save_figures(results, args.figures, args.fast)
        print(f"\n{len(written)} figure(s) in {args.figures}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
