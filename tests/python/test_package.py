"""The package: explicit re-exports, typing marker, documented defaults and docstrings."""

from __future__ import annotations

import inspect
from importlib import metadata
from pathlib import Path

import cdock
import cdock._cdock as ext


def test_reexports_are_explicit_and_complete() -> None:
    assert sorted(cdock.__all__) == sorted(set(cdock.__all__))
    for name in cdock.__all__:
        assert hasattr(cdock, name), name
    # Everything the extension exports is re-exported, under the same object.
    for name in ext.__all__:
        assert getattr(cdock, name) is getattr(ext, name), name
    # Submodules become attributes once imported (cdock.plot, cdock.distributed).
    submodules = {"errors", "plot", "distributed", "annotations"}
    public = {n for n in dir(cdock) if not n.startswith("_")} - submodules
    assert public <= set(cdock.__all__), public - set(cdock.__all__)


def test_version_and_typing_marker() -> None:
    assert cdock.__version__ == metadata.version("cdock")
    package = Path(cdock.__file__).parent
    assert (package / "py.typed").is_file()
    assert (package / "_cdock.pyi").is_file()


def test_signature_defaults_are_the_constants() -> None:
    for f in (
        cdock.cartesian_from_mee,
        cdock.mee_from_cartesian,
        cdock.gauss_matrix,
        cdock.mee_rate,
    ):
        assert inspect.signature(f).parameters["mu"].default == cdock.MU_EARTH_M3_S2, f
    for cls in (cdock.Ptsmc, cdock.Lyapunov):
        assert inspect.signature(cls).parameters["mu"].default == cdock.MU_EARTH_M3_S2, cls
    k_c = inspect.signature(cdock.coulomb_force).parameters["k_c"].default
    assert k_c == cdock.K_COULOMB_N_M2_C2
    assert cdock.MU_EARTH_M3_S2 == 3.986004418e14
    assert cdock.K_COULOMB_N_M2_C2 == 8.9875517923e9


def test_public_callables_document_units_and_errors() -> None:
    for name in cdock.__all__:
        obj = getattr(cdock, name)
        if not callable(obj) or (isinstance(obj, type) and issubclass(obj, BaseException)):
            continue
        doc = inspect.getdoc(obj) or ""
        assert len(doc) > 40, name
    for name in (
        "mee_from_classical",
        "cartesian_from_mee",
        "coulomb_force",
        "electrospray_thrust",
    ):
        doc = inspect.getdoc(getattr(cdock, name)) or ""
        assert "Parameters" in doc and "Returns" in doc and "Raises" in doc, name
    assert "ECI" in (cdock.cartesian_from_mee.__doc__ or "")
    assert "m/s^2" in (cdock.Ptsmc.__doc__ or "")
