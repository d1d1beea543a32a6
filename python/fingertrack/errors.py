"""The exceptions of fingertrack, all rooted at :class:`FingertrackError`.

Every failure of the Rust core arrives as one of these classes (the extension imports them
from here), with the core's message, which names the offending index or value. Where the
caller's input is at fault the class is also a :class:`ValueError` (or a :class:`TypeError`
for data that is not numeric at all), so generic ``except ValueError`` handlers keep
working.

Hierarchy::

    FingertrackError
    +-- InvalidPolygonError (ValueError)            a polygon that is not simple (SPEC 2)
    |   +-- TooFewVerticesError                      fewer than 3 distinct vertices
    |   +-- NonFiniteCoordinateError                 NaN or infinite coordinate
    |   +-- DuplicateVertexError                     a repeated vertex
    |   +-- CollinearVerticesError                   a straight (180-degree) vertex
    |   +-- SelfIntersectionError                    a self-intersecting/touching boundary
    |   +-- ZeroAreaError                            all vertices collinear
    +-- InvalidInputError (ValueError)               a bad shape or value of an argument
    |   +-- InvalidInputTypeError (TypeError)        non-numeric data where numbers belong
    +-- InvalidGripError (ValueError)                a grip that cannot exist
    +-- NotConvexError (ValueError)                  a convex-only method, non-convex polygon
    +-- InternalError (RuntimeError)                 a bug in fingertrack (a caught panic)

Each class has an integer ``code``: the batch error code of SPEC 9 (0 means no error),
the same numbers as the Rust core's ``Error::code``.

Examples
--------
>>> import fingertrack as ft
>>> try:
...     ft.Polygon([[0, 0], [1, 0]])
... except ft.errors.InvalidPolygonError as e:
...     print(type(e).__name__, "-", e)
TooFewVerticesError - polygon needs at least 3 vertices, got 2
>>> issubclass(ft.errors.InvalidInputTypeError, TypeError)
True
"""

from __future__ import annotations

__all__ = [
    "CollinearVerticesError",
    "DuplicateVertexError",
    "FingertrackError",
    "InternalError",
    "InvalidGripError",
    "InvalidInputError",
    "InvalidInputTypeError",
    "InvalidPolygonError",
    "NonFiniteCoordinateError",
    "NotConvexError",
    "SelfIntersectionError",
    "TooFewVerticesError",
    "ZeroAreaError",
    "error_class",
]


class FingertrackError(Exception):
    """Base class of every error raised by fingertrack."""

    code: int = 0


class InvalidPolygonError(FingertrackError, ValueError):
    """The vertices do not describe a simple polygon (SPEC 2).

    The subclasses name the defect; every message names the offending vertex or edge in the
    caller's own numbering.
    """


class TooFewVerticesError(InvalidPolygonError):
    """Fewer than three distinct vertices (after dropping a closing vertex)."""

    code = 1


class NonFiniteCoordinateError(InvalidPolygonError):
    """A coordinate is NaN or infinite."""

    code = 2


class DuplicateVertexError(InvalidPolygonError):
    """Two vertices coincide (other than a closing vertex equal to the first)."""

    code = 3


class CollinearVerticesError(InvalidPolygonError):
    """Three consecutive vertices are collinear (a straight angle).

    Pass ``merge_collinear=True`` to :class:`fingertrack.Polygon` to merge such vertices.
    """

    code = 4


class SelfIntersectionError(InvalidPolygonError):
    """Two edges of the boundary intersect or touch (the polygon is not simple)."""

    code = 5


class ZeroAreaError(InvalidPolygonError):
    """All vertices are collinear."""

    code = 6


class InvalidInputError(FingertrackError, ValueError):
    """An argument has the wrong shape or value (not a defect of a polygon).

    For example coordinates of shape ``(n, 3)``, a ragged list, an unknown option, or a
    GeoJSON object that is not a polygon.
    """

    code = 7


class InvalidInputTypeError(InvalidInputError, TypeError):
    """An argument has the wrong type: data that is not numeric where numbers belong.

    It is both an :class:`InvalidInputError` (so one ``except`` catches every bad argument)
    and a :class:`TypeError` (Python's convention for a value of the wrong type).
    It shares :class:`InvalidInputError`'s batch code.
    """


class InvalidGripError(FingertrackError, ValueError):
    """A grip that cannot exist: a contact off its edge, parallel fixed edges, ..."""

    code = 8


class NotConvexError(FingertrackError, ValueError):
    """A method that needs a convex polygon was given a non-convex one."""

    code = 9


class InternalError(FingertrackError, RuntimeError):
    """A bug in fingertrack (for example a Rust panic caught at the boundary).

    Never the caller's fault: please report it together with the input that triggered it.
    """

    code = 10


_CLASSES: dict[str, type[FingertrackError]] = {
    cls.__name__: cls
    for cls in (
        FingertrackError,
        InvalidPolygonError,
        TooFewVerticesError,
        NonFiniteCoordinateError,
        DuplicateVertexError,
        CollinearVerticesError,
        SelfIntersectionError,
        ZeroAreaError,
        InvalidInputError,
        InvalidInputTypeError,
        InvalidGripError,
        NotConvexError,
        InternalError,
    )
}


def error_class(name: str) -> type[FingertrackError]:
    """Return the error class called `name`.

    Parameters
    ----------
    name : str
        A class name of this module, e.g. ``"ZeroAreaError"`` (as in batch results).

    Returns
    -------
    type
        The class.

    Raises
    ------
    KeyError
        If there is no such class.

    Examples
    --------
    >>> error_class("ZeroAreaError").code
    6
    """
    return _CLASSES[name]
