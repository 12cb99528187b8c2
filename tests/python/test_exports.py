"""The exported names come from one source, the extension's registrations (lib.rs): the
extension's ``__all__``, the stub's ``__all__`` and definitions, and ``cdock.__all__`` agree."""

from __future__ import annotations

import ast
from pathlib import Path

import cdock
import cdock._cdock as ext
import cdock.errors

STUB = Path(cdock.__file__).parent / "_cdock.pyi"


def stub_names() -> tuple[list[str], set[str]]:
    """The stub's ``__all__`` and the names it defines at the top level (private aliases
    such as ``_F64`` excepted)."""
    tree = ast.parse(STUB.read_text())
    exported: list[str] = []
    defined: set[str] = set()
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(
            isinstance(t, ast.Name) and t.id == "__all__" for t in node.targets
        ):
            assert isinstance(node.value, ast.List)
            exported = [ast.literal_eval(e) for e in node.value.elts]
        elif isinstance(node, ast.FunctionDef | ast.ClassDef):
            defined.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            defined.add(node.target.id)
    return exported, {n for n in defined if not n.startswith("_") or n.startswith("__")} | (
        defined & set(exported)
    )


def test_the_stub_declares_exactly_what_the_extension_exports() -> None:
    exported, defined = stub_names()
    assert sorted(exported) == sorted(set(exported)), "duplicates in the stub's __all__"
    assert set(exported) == set(ext.__all__), set(exported) ^ set(ext.__all__)
    assert defined == set(ext.__all__), defined ^ set(ext.__all__)
    public = {n for n in dir(ext) if not n.startswith("__")} | {"__version__"}
    assert public == set(ext.__all__), public ^ set(ext.__all__)


def test_the_package_reexports_the_extension_and_the_errors() -> None:
    expected = (set(ext.__all__) - {"_cancel_running"}) | set(cdock.errors.__all__)
    assert set(cdock.__all__) == expected, set(cdock.__all__) ^ expected
    assert len(cdock.__all__) == len(set(cdock.__all__))
    for name in [*ext.__all__, *cdock.errors.__all__]:
        source = ext if name in ext.__all__ else cdock.errors
        assert getattr(cdock, name) is getattr(source, name), name
