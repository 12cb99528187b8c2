"""The docstrings of the extension live in its stub, ``_cdock.pyi`` (crates/cdock-py/build.rs
hands them to the compiled items): each docstring of the stub is the ``__doc__`` of its item,
and every item of the extension with a docstring has it in the stub."""

from __future__ import annotations

import ast
import inspect
import types
from pathlib import Path

import cdock
import cdock._cdock as ext

STUB = Path(cdock.__file__).parent / "_cdock.pyi"


def stub_docstrings() -> dict[str, str]:
    """``name`` or ``Class.name`` -> the docstring as ``__doc__`` holds it: the body's
    indentation taken off the lines after the first, the line of the closing quotes dropped
    (the rule of build.rs)."""
    docs: dict[str, str] = {}

    def add(key: str, node: ast.FunctionDef | ast.ClassDef) -> None:
        first = node.body[0]
        if not (isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant)):
            return
        if not isinstance(first.value.value, str):  # the body `...` of a stub
            return
        lines = first.value.value.split("\n")
        indent = " " * first.col_offset
        text = [lines[0], *(line.removeprefix(indent) for line in lines[1:])]
        if len(lines) > 1 and not lines[-1].strip():
            text.pop()
        assert key not in docs, f"{key}: two docstrings"
        docs[key] = "\n".join(text)

    for node in ast.parse(STUB.read_text()).body:
        if isinstance(node, ast.FunctionDef | ast.ClassDef):
            add(node.name, node)
        if isinstance(node, ast.ClassDef):
            for member in node.body:
                if isinstance(member, ast.FunctionDef):
                    add(f"{node.name}.{member.name}", member)
    return docs


def extension_docstrings() -> dict[str, str]:
    """The ``__doc__`` of every function, class, method and property of the extension that
    has one of its own (not the ones Python gives ``__new__``, ``__eq__``, ``__repr__``)."""
    docs: dict[str, str] = {}
    own = (
        types.BuiltinFunctionType,
        types.MethodDescriptorType,
        types.GetSetDescriptorType,
        types.MemberDescriptorType,
    )
    for name in ext.__all__:
        obj = getattr(ext, name)
        if inspect.isclass(obj):
            members = vars(obj)
            for member, value in members.items():
                value = value.__func__ if isinstance(value, staticmethod) else value
                if isinstance(value, own) and member != "__new__" and value.__doc__:
                    docs[f"{name}.{member}"] = value.__doc__
        if (inspect.isclass(obj) or callable(obj)) and obj.__doc__:
            docs[name] = obj.__doc__
    return docs


def test_every_docstring_is_in_the_stub_and_is_the_items() -> None:
    stub, built = stub_docstrings(), extension_docstrings()
    assert set(stub) == set(built), set(stub) ^ set(built)
    for key, text in stub.items():
        assert built[key] == text, key
