"""The typed stubs of the extension (``python/fingertrack/_fingertrack.pyi``) against the built
module ``fingertrack._fingertrack``: the same names, kinds and parameters, both ways.

The stub is parsed with :mod:`ast`; the module is inspected at run time (pyo3 gives every
function and method a ``__text_signature__``).
"""

from __future__ import annotations

import ast
import inspect
from pathlib import Path
from typing import Any

import pytest

import fingertrack
from fingertrack import _fingertrack

STUB = Path(fingertrack.__file__).with_name("_fingertrack.pyi")
TREE = ast.parse(STUB.read_text(encoding="utf-8"))


def _decorators(node: ast.FunctionDef) -> set[str]:
    return {d.id for d in node.decorator_list if isinstance(d, ast.Name)}


def _stub_params(node: ast.FunctionDef, drop_self: bool) -> list[tuple[str, bool]]:
    """``(name, has a default)`` of a stub function's parameters (without ``self``)."""
    a = node.args
    positional = [*a.posonlyargs, *a.args]
    defaults = [False] * (len(positional) - len(a.defaults)) + [True] * len(a.defaults)
    params = [(p.arg, d) for p, d in zip(positional, defaults, strict=True)]
    params += [(p.arg, d is not None) for p, d in zip(a.kwonlyargs, a.kw_defaults, strict=True)]
    if drop_self and params and params[0][0] == "self":
        params = params[1:]
    return params


def _runtime_params(obj: Any) -> list[tuple[str, bool]]:
    """``(name, has a default)`` from the object's ``__text_signature__`` (without self)."""
    sig = inspect.signature(obj)
    return [
        (p.name, p.default is not inspect.Parameter.empty)
        for p in sig.parameters.values()
        if p.name not in ("self", "$self")
    ]


def _functions(body: list[ast.stmt]) -> dict[str, ast.FunctionDef]:
    return {n.name: n for n in body if isinstance(n, ast.FunctionDef)}


def _classes() -> dict[str, ast.ClassDef]:
    return {n.name: n for n in TREE.body if isinstance(n, ast.ClassDef)}


def _variables() -> set[str]:
    return {
        n.target.id
        for n in TREE.body
        if isinstance(n, ast.AnnAssign) and isinstance(n.target, ast.Name)
    }


def _public(names: Any) -> set[str]:
    return {n for n in names if not n.startswith("_")}


# ---------------------------------------------------------------------------- stub -> module
@pytest.mark.parametrize("name", sorted(_functions(TREE.body)))
def test_stub_function_exists_with_its_parameters(name: str) -> None:
    node = _functions(TREE.body)[name]
    obj = getattr(_fingertrack, name, None)
    assert obj is not None, f"{name} is in the stub, not in the module"
    assert inspect.isbuiltin(obj) or inspect.isfunction(obj), f"{name} is not a function"
    assert obj.__text_signature__ is not None
    assert _stub_params(node, drop_self=False) == _runtime_params(obj), name


@pytest.mark.parametrize("name", sorted(_classes()))
def test_stub_class_exists_with_its_members(name: str) -> None:
    node = _classes()[name]
    cls = getattr(_fingertrack, name, None)
    assert inspect.isclass(cls), f"{name} is in the stub but is not a class of the module"
    for member, fn in _functions(node.body).items():
        kinds = _decorators(fn)
        if member == "__init__":  # the constructor's parameters are the class's signature
            assert _stub_params(fn, drop_self=True) == _runtime_params(cls), name
            continue
        raw = inspect.getattr_static(cls, member, None)
        assert raw is not None, f"{name}.{member} is in the stub, not in the module"
        if "property" in kinds:
            assert inspect.isdatadescriptor(raw), f"{name}.{member} is not a property"
            continue
        if "staticmethod" in kinds:
            assert isinstance(raw, staticmethod), f"{name}.{member} is not a staticmethod"
            params = _stub_params(fn, drop_self=False)
        else:
            assert inspect.ismethoddescriptor(raw) and not inspect.isdatadescriptor(raw), (
                f"{name}.{member} is not a method"
            )
            params = _stub_params(fn, drop_self=True)
        assert params == _runtime_params(getattr(cls, member)), f"{name}.{member}"


def test_stub_variables_exist() -> None:
    for name in _variables():
        assert hasattr(_fingertrack, name), name
    assert isinstance(_fingertrack.__version__, str)


# ---------------------------------------------------------------------------- module -> stub
def test_every_public_name_of_the_module_is_in_the_stub() -> None:
    stubbed = set(_functions(TREE.body)) | set(_classes()) | _variables()
    exported = set(getattr(_fingertrack, "__all__", dir(_fingertrack)))
    missing = (_public(dir(_fingertrack)) | exported) - stubbed
    assert not missing, f"not in _fingertrack.pyi: {sorted(missing)}"


@pytest.mark.parametrize("name", sorted(_classes()))
def test_every_public_member_of_a_class_is_in_the_stub(name: str) -> None:
    cls = getattr(_fingertrack, name)
    stubbed = set(_functions(_classes()[name].body))
    missing = _public(vars(cls)) - stubbed
    assert not missing, f"{name}: not in _fingertrack.pyi: {sorted(missing)}"


def test_the_checks_can_fail() -> None:
    """The comparisons see a renamed parameter, a missing default and a wrong kind."""
    fn = ast.parse("def analyze(polygon, max_len=9, budget=None): ...").body[0]
    assert isinstance(fn, ast.FunctionDef)
    assert _stub_params(fn, drop_self=False) != _runtime_params(_fingertrack.analyze)
    fn = ast.parse("def analyze(polygon, max_length, budget=None): ...").body[0]
    assert isinstance(fn, ast.FunctionDef)
    assert _stub_params(fn, drop_self=False) != _runtime_params(_fingertrack.analyze)
    assert inspect.isdatadescriptor(inspect.getattr_static(_fingertrack.Polygon, "n"))
    assert not inspect.isdatadescriptor(inspect.getattr_static(_fingertrack.Polygon, "_vertices"))
