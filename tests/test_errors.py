"""The exception hierarchy (SPEC 9) and the Rust -> Python error mapping."""

from __future__ import annotations

import inspect

import pytest

import fingertrack as ft
from fingertrack import errors

POLYGON_ERRORS = [
    errors.TooFewVerticesError,
    errors.NonFiniteCoordinateError,
    errors.DuplicateVertexError,
    errors.CollinearVerticesError,
    errors.SelfIntersectionError,
    errors.ZeroAreaError,
]


def test_hierarchy() -> None:
    for cls in POLYGON_ERRORS:
        assert issubclass(cls, errors.InvalidPolygonError)
    assert issubclass(errors.InvalidPolygonError, errors.FingertrackError)
    assert issubclass(errors.InvalidPolygonError, ValueError)
    assert issubclass(errors.InvalidInputError, ValueError)
    assert issubclass(errors.InvalidInputTypeError, errors.InvalidInputError)
    assert issubclass(errors.InvalidInputTypeError, TypeError)
    assert issubclass(errors.InvalidGripError, ValueError)
    assert issubclass(errors.NotConvexError, ValueError)
    assert issubclass(errors.InternalError, RuntimeError)
    assert not issubclass(errors.InternalError, ValueError)
    for name in errors.__all__:
        obj = getattr(errors, name)
        if inspect.isclass(obj):
            assert issubclass(obj, errors.FingertrackError)
            assert obj.__doc__, name


def test_codes_follow_spec_order() -> None:
    """Batch error codes: the classes of SPEC 9 numbered in the order listed, 0 = none."""
    order = [
        *POLYGON_ERRORS,
        errors.InvalidInputError,
        errors.InvalidGripError,
        errors.NotConvexError,
        errors.InternalError,
    ]
    assert [cls.code for cls in order] == list(range(1, len(order) + 1))
    assert errors.FingertrackError.code == 0
    assert errors.InvalidInputTypeError.code == errors.InvalidInputError.code


def test_error_class_lookup() -> None:
    for name in errors.__all__:
        if name != "error_class":
            assert errors.error_class(name) is getattr(errors, name)
    with pytest.raises(KeyError):
        errors.error_class("NoSuchError")


@pytest.mark.parametrize(
    ("cls", "coords"),
    [
        (errors.TooFewVerticesError, [[0, 0], [1, 0]]),
        (errors.NonFiniteCoordinateError, [[0, 0], [1, float("nan")], [0, 1]]),
        (errors.DuplicateVertexError, [[0, 0], [1, 0], [0, 1], [1, 0]]),
        (errors.CollinearVerticesError, [[0, 0], [1, 0], [2, 0], [0, 1]]),
        (errors.SelfIntersectionError, [[0, 0], [1, 1], [1, 0], [0, 1]]),
        (errors.ZeroAreaError, [[0, 0], [1, 0], [2, 0]]),
    ],
)
def test_rust_errors_arrive_as_their_class(cls: type, coords: list) -> None:
    with pytest.raises(cls) as info:
        ft.Polygon(coords)
    # exactly that class (not a parent), carrying the core's message
    assert type(info.value) is cls
    assert str(info.value)
    assert isinstance(info.value, ValueError)


def test_panic_becomes_internal_error() -> None:
    with pytest.raises(errors.InternalError, match=r"this is a bug; please report it.*boom"):
        ft._fingertrack._debug_panic("boom")
    # the interpreter is fine afterwards
    assert ft.Polygon([[0, 0], [1, 0], [0, 1]]).n == 3
