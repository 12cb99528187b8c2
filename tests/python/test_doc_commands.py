"""The shell commands of README.md and docs/*.md run as written.

Every line of a ```sh block, and every inline code span that is a whole command (it starts
with ``cargo``, ``python``, ``pip``, ``maturin`` or ``bash``), is one of:

- a ``cdock`` command, ``cargo run --release -p cdock-cli -- ARGS``: run here as the
  installed ``cdock ARGS`` (the test command checks that command against the cargo build)
  from a folder that holds the repository's ``scenarios`` and ``examples``, as a reader's
  clone does; it must succeed and write what it says;
- a campaign that takes minutes to hours (``LONG``): started as written, and once it shows
  that it works (its progress), stopped by Ctrl-C, which it must answer as documented (exit
  130, no results folder) — the numbers it gives are checked by test_readme_figures.py;
- a command the test command itself runs: the line is in scripts/test-all.sh verbatim (the
  wheels, the installs) or is the test command;
- a command that only measures (``EXEMPT``, each with its reason).

A new command in the docs that is none of these fails here.
"""

from __future__ import annotations

import json
import os
import re
import shlex
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import pytest

from conftest import REPO

PAGES = [REPO / "README.md", *sorted((REPO / "docs").glob("*.md"))]
SH_BLOCK = re.compile(r"^```sh\n(.*?)^```", re.MULTILINE | re.DOTALL)
INLINE = re.compile(r"`((?:cargo|python|pip|maturin|bash) [^`]+)`")
CDOCK = "cargo run --release -p cdock-cli -- "

#: Campaigns too long for the test command (minutes to an hour on this machine).
LONG = {
    "sweep scenarios/sweeps/dispersion.toml --plot",
    "design scenarios/sweeps/dispersion.toml",
    "python examples/dispersion_classes.py",
}
#: Commands that only measure or regenerate, with why the test command does not run them.
EXEMPT = {
    "cargo bench -p cdock-core": "criterion measures for minutes (clippy builds the benches)",
    "cargo bench -p cdock-core --features clarabel --bench allocation": "as cargo bench",
    "cargo run --release -p cdock-core --example paper_claims": "its library calls are"
    " crates/cdock-core/tests/paper_claims.rs, which checks the README's table",
    "cargo run --release -p cdock-core --example allocation_worst_case": "a timing",
    "cargo run --release -p cdock-firmware-host": "scripts/test-all.sh runs the same runner"
    " built in its test profile (target/debug/cdock-firmware-host: cargo test's artefacts)",
}
#: Most a campaign may take to show its first progress, s (bounded wait, not a timing).
PATIENCE_S = 120.0


def commands() -> list[tuple[str, str]]:
    """(where, command) of every documented command line, comments stripped."""
    found = []
    for page in PAGES:
        text = page.read_text(encoding="utf-8")
        for block in SH_BLOCK.finditer(text):
            for line in block.group(1).splitlines():
                line = re.sub(r"\s+#.*$", "", line).strip()
                if line and not line.startswith("#"):
                    found.append((page.name, line))
        for m in INLINE.finditer(text):
            found.append((page.name, " ".join(m.group(1).split())))
    return found


def cdock_args(command: str) -> str | None:
    return command.removeprefix(CDOCK) if command.startswith(CDOCK) else None


def test_every_documented_command_is_covered() -> None:
    script = (REPO / "scripts" / "test-all.sh").read_text(encoding="utf-8").splitlines()
    ci = (REPO / ".ci" / "run").read_text(encoding="utf-8")
    unknown = []
    for where, command in commands():
        args = cdock_args(command)
        if args is not None or command in LONG or command in EXEMPT:
            continue
        if command == "bash scripts/test-all.sh":
            assert "bash scripts/test-all.sh" in ci.splitlines()[-1], ".ci/run must call it"
            continue
        if command.startswith(("pip ", "maturin ", "cargo ")) and command in script:
            continue
        # The test command's `cargo test --workspace --all-features` runs each member's.
        member = re.fullmatch(r"cargo test -p ([\w-]+)", command)
        if member and (REPO / "crates" / member.group(1) / "Cargo.toml").is_file():
            assert "cargo test --workspace --all-features" in script
            continue
        unknown.append(f"{where}: {command}")
    assert not unknown, (
        "documented commands that no test runs (run them in scripts/test-all.sh verbatim, "
        "or add them to this test):\n" + "\n".join(unknown)
    )
    assert len(commands()) >= 15


@pytest.fixture
def clone(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    for name in ("scenarios", "examples"):
        (tmp_path / name).symlink_to(REPO / name, target_is_directory=True)
    monkeypatch.chdir(tmp_path)
    return tmp_path


def quick() -> list[str]:
    return sorted({a for _, c in commands() if (a := cdock_args(c)) is not None and a not in LONG})


def test_there_are_quick_cdock_commands() -> None:
    assert "run --plot" in quick() and len(quick()) >= 5


@pytest.mark.parametrize("args", quick())
def test_the_documented_cdock_command_runs(
    args: str,
    documented_run: Callable[[str], tuple[subprocess.CompletedProcess[str], Path]],
) -> None:
    done, clone = documented_run(args)
    assert done.returncode == 0, f"cdock {args}: {done.stderr}"
    argv = shlex.split(args)
    folders = sorted(p for p in (clone / "results").iterdir())
    assert len(folders) == 1, folders
    out = folders[0]
    if argv[0] == "run":
        summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
        assert summary["docked"] is True, f"cdock {args}: {summary['outcome']}"
        assert (out / "timeseries.csv").stat().st_size > 0
    else:
        assert argv[0] == "sweep", args
        assert (out / "cases.csv").stat().st_size > 0
    if "--plot" in argv:
        assert len(list(out.glob("*.png"))) >= 4, sorted(p.name for p in out.iterdir())


def long_argv(command: str, cdock_bin: Path) -> list[str]:
    if command.startswith("python "):
        return [sys.executable, *shlex.split(command)[1:]]
    return [str(cdock_bin), *shlex.split(command)]


@pytest.mark.parametrize("command", sorted(LONG))
def test_the_documented_campaign_starts_and_answers_ctrl_c(
    command: str, clone: Path, cdock_bin: Path
) -> None:
    assert command in {c for _, c in commands()} or CDOCK + command in {c for _, c in commands()}, (
        f"{command} is no longer documented: remove it from LONG"
    )
    armed = clone / "armed"
    with subprocess.Popen(
        long_argv(command, cdock_bin),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        # Ctrl-C's default in the child, whatever this process inherited (a CI shell starts
        # background jobs with SIGINT ignored).
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
        env={**os.environ, "MPLBACKEND": "Agg", "CDOCK_TEST_ARMED_FILE": str(armed)},
    ) as proc:
        deadline = time.monotonic() + PATIENCE_S
        # Working: cdock's simulations run once it has made the armed file (docs/README
        # "What a test may assume about time"); the Python script, which prints nothing
        # until a variant is done, once it has spent CPU time in its sweep (a wrong path
        # or option would have ended it at once).
        while proc.poll() is None and time.monotonic() < deadline:
            if armed.exists() if not command.startswith("python ") else cpu_seconds(proc.pid) > 2:
                break
            time.sleep(0.02)
        assert proc.poll() is None, f"{command} ended early: {proc.communicate()[1]}"
        proc.send_signal(signal.SIGINT)
        try:
            _, err = proc.communicate(timeout=60)
        finally:
            proc.kill()
        code = proc.returncode
    if command.startswith("python "):
        assert code in (-signal.SIGINT, 130, 1) and "KeyboardInterrupt" in err, (code, err)
    else:
        assert code == 130 and "interrupted by SIGINT" in err, (code, err)
        assert not (clone / "results").exists() or not any((clone / "results").iterdir())


def cpu_seconds(pid: int) -> float:
    """User plus system CPU time of a process, s (Linux /proc)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
