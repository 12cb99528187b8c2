"""The package as pip installs it: the `cli` extra pins the `cdock` command's wheel to this
package's version, and the `cdock` command on PATH (the wheel's, in scripts/test-all.sh)
is that version."""

from __future__ import annotations

import shutil
import subprocess
from importlib import metadata
from pathlib import Path

import pytest
from packaging.requirements import Requirement

import cdock


def test_cli_extra_pins_the_command_to_this_version() -> None:
    requires = [Requirement(r) for r in metadata.requires("cdock") or []]
    cli = [r for r in requires if r.name == "cdock-cli"]
    assert len(cli) == 1, requires
    assert str(cli[0].specifier) == f"=={cdock.__version__}"
    assert cli[0].marker is not None
    assert cli[0].marker.evaluate({"extra": "cli"})
    assert not cli[0].marker.evaluate({"extra": ""})


def test_the_command_is_this_version(cdock_bin: Path) -> None:
    out = subprocess.run(
        [str(cdock_bin), "--version"], check=True, capture_output=True, text=True
    ).stdout
    assert out.strip() == f"cdock {cdock.__version__}"


def test_the_installed_command_is_the_one_tested(cdock_bin: Path) -> None:
    """Where `cdock` is on PATH (a pip-installed environment), the tests run that one."""
    on_path = shutil.which("cdock")
    if on_path is None:
        pytest.skip("no cdock command on PATH (an editable or source-tree run)")
    assert Path(on_path).resolve() == cdock_bin.resolve()
