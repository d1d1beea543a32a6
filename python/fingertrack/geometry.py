"""Polygons: validation, canonical counter-clockwise form, input and output formats (SPEC 2).

The validation itself runs in the Rust core (exact orientation tests); this module converts
the caller's data (numpy arrays, lists, WKT, GeoJSON, shapely geometries) and wraps the
result.
"""

from __future__ import annotations

import contextlib
import gc
import json
import math
import re
import secrets
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fingertrack import _fingertrack
from fingertrack._checks import check_index, short_repr
from fingertrack.errors import (
    FingertrackError,
    InvalidInputError,
    InvalidInputTypeError,
    NonFiniteCoordinateError,
)

if TYPE_CHECKING:
    from typing_extensions import Self

__all__ = [
    "ExtendedShadowPolygon",
    "NormalExit",
    "Polygon",
    "Shadow",
    "arc_over_long_edge",
    "as_coordinates",
    "as_polygon",
    "edge_shadows",
    "extended_shadow_polygon",
    "pizza_slice",
    "random_convex_polygon",
]


def as_coordinates(obj: object, what: str = "vertices") -> NDArray[np.float64]:
    """Convert array_like coordinates to a float64 numpy array, without copying if possible.

    Only the conversion happens here; the shape is checked by the extension (one place for
    every shape check). The caller's array is never modified.

    Parameters
    ----------
    obj : array_like
        Coordinates, normally of shape ``(n, 2)``: a numpy array of real numbers, or nested
        sequences of numbers.
    what : str
        The name of the argument, used in error messages.

    Returns
    -------
    numpy.ndarray
        ``numpy.asarray(obj, dtype=numpy.float64)``.

    Raises
    ------
    InvalidInputTypeError
        If `obj` is None, or holds something that is not a real number (strings, complex
        numbers, booleans, in an array or in nested sequences, objects).
    NonFiniteCoordinateError
        If a coordinate cannot be a float64 at all: an integer (or a ``Fraction``) beyond the
        float64 range, a signalling NaN ``Decimal``; the message names the vertex and the
        value. (Coordinates that convert to NaN or an infinity are the polygon's check.)
    InvalidInputError
        If `obj` is a ragged nested sequence.

    Examples
    --------
    >>> as_coordinates([[0, 0], [1, 0], [0, 1]]).dtype
    dtype('float64')
    >>> as_coordinates([[0, 0], [1, "a"]])
    Traceback (most recent call last):
    ...
    fingertrack.errors.InvalidInputTypeError: vertices must hold real numbers: could not convert ...
    >>> as_coordinates([[0, 0], [10**400, 0]])
    Traceback (most recent call last):
    ...
    fingertrack.errors.NonFiniteCoordinateError: vertex 1 has a coordinate too large ...: ...
    """
    if type(obj) is np.ndarray and obj.dtype == np.float64:
        return obj  # the common case, as fast as possible
    if type(obj) is list or type(obj) is tuple:
        # nested lists of plain floats and ints: read by the extension, without numpy
        rows = _fingertrack.nested_coords(obj)
        if rows is not None:
            return rows
    return _as_coordinates_general(obj, what)


def _as_coordinates_general(obj: object, what: str) -> NDArray[np.float64]:
    """:func:`as_coordinates` for what the extension does not read itself."""
    if obj is None:
        raise InvalidInputTypeError(f"{what} must be an (n, 2) array of numbers, got None")
    if isinstance(obj, np.ndarray) and obj.dtype.kind not in "fiu":
        raise InvalidInputTypeError(
            f"{what} must hold real numbers, got an array of dtype {obj.dtype}"
        )
    if isinstance(obj, (str, bytes)):
        raise InvalidInputTypeError(
            f"{what} must be an (n, 2) array of numbers, got a {type(obj).__name__}"
            " (use Polygon.from_wkt or Polygon.from_geojson for text)"
        )
    if isinstance(obj, (list, tuple)):
        _reject_booleans(obj, what)
    try:
        return np.asarray(obj, dtype=np.float64)
    except OverflowError:
        raise _unconvertible(obj, what, OverflowError) from None
    except TypeError as e:
        raise InvalidInputTypeError(f"{what} must hold real numbers: {e}") from None
    except ValueError as e:
        text = str(e)
        if "could not convert" in text:
            raise InvalidInputTypeError(f"{what} must hold real numbers: {text}") from None
        if "sequence" not in text and "inhomogeneous" not in text:
            # not numpy's shape complaint: a number that float() refuses (Decimal('sNaN'))
            raise _unconvertible(obj, what, ValueError) from None
        raise InvalidInputError(
            f"{what} must be an (n, 2) array of numbers, got a ragged nested sequence"
        ) from None


def _rows_of(obj: list[Any] | tuple[Any, ...]) -> Iterator[tuple[int, list[Any]]]:
    """``(k, values of row k)`` of a nested sequence (rows that are not sequences: one
    value); numpy arrays inside are listed by their elements."""
    for k, row in enumerate(obj):
        if isinstance(row, (list, tuple)):
            yield k, list(row)
        elif isinstance(row, np.ndarray):
            yield k, row.ravel().tolist()
        else:
            yield k, [row]


def _row_name(what: str, k: int) -> str:
    return f"vertex {k}" if what in ("vertices", "ring") else f"{what} row {k}"


def _reject_booleans(obj: list[Any] | tuple[Any, ...], what: str) -> None:
    """A bool in nested sequences is an error (numpy would read it as 0 or 1), as a bool
    array is."""
    kinds = (bool, np.bool_)
    for k, row in enumerate(obj):
        if isinstance(row, (list, tuple)):
            if any(isinstance(x, kinds) for x in row):
                values = ", ".join(short_repr(x) for x in row)
                raise InvalidInputTypeError(
                    f"{what} must hold real numbers, not booleans: {_row_name(what, k)} is"
                    f" ({values})"
                )
        elif isinstance(row, kinds) or (isinstance(row, np.ndarray) and row.dtype.kind == "b"):
            raise InvalidInputTypeError(
                f"{what} must hold real numbers, not booleans: {_row_name(what, k)} is"
                f" {short_repr(row)}"
            )


def _unconvertible(
    obj: list[Any] | tuple[Any, ...] | object, what: str, kind: type[Exception]
) -> FingertrackError:
    """The typed error for a coordinate that float() cannot convert (`kind`: OverflowError
    for a number beyond the float64 range, ValueError for a signalling NaN), naming it."""
    if isinstance(obj, (list, tuple)):
        for k, row in _rows_of(obj):
            for x in row:
                try:
                    float(x)
                except OverflowError:
                    return NonFiniteCoordinateError(
                        f"{_row_name(what, k)} has a coordinate too large for float64:"
                        f" {short_repr(x)}"
                    )
                except (TypeError, ValueError):
                    if kind is ValueError:
                        return NonFiniteCoordinateError(
                            f"{_row_name(what, k)} has a non-finite coordinate {short_repr(x)}"
                        )
    if kind is OverflowError:
        return NonFiniteCoordinateError(f"{what} hold a number too large for float64")
    return NonFiniteCoordinateError(f"{what} hold a number that is not a finite float")


def _vertices_array(vertices: object) -> NDArray[np.float64]:
    """The general conversion of :class:`Polygon`'s input (called by the extension for what
    it does not read itself: anything but a float64 numpy array or nested lists and tuples of
    floats and ints): an object with ``__geo_interface__`` gives its exterior ring, anything
    else goes through :func:`as_coordinates` (whose typed errors name the bad value)."""
    geo = getattr(vertices, "__geo_interface__", None)
    if isinstance(geo, Mapping):
        vertices = _exterior_of_geojson(geo)
        return as_coordinates(vertices)
    return _as_coordinates_general(vertices, "vertices")


def _exterior_of_geojson(obj: Mapping[str, Any]) -> Any:
    """The exterior ring of a GeoJSON Polygon (or Feature of one, or a LinearRing)."""
    kind = obj.get("type")
    if kind == "Feature":
        geometry = obj.get("geometry")
        if not isinstance(geometry, Mapping):
            raise InvalidInputError("GeoJSON Feature has no geometry")
        return _exterior_of_geojson(geometry)
    if kind == "LinearRing":
        return obj.get("coordinates", [])
    if kind != "Polygon":
        raise InvalidInputError(
            f"expected a GeoJSON Polygon geometry or a Feature of one, got type {kind!r}"
        )
    rings = obj.get("coordinates")
    if not isinstance(rings, (list, tuple)):
        raise InvalidInputError("GeoJSON Polygon has no list of rings in 'coordinates'")
    if len(rings) == 0:
        return []
    if len(rings) > 1:
        raise InvalidInputError(
            f"polygon has {len(rings) - 1} interior ring(s) (holes); fingertrack needs a"
            " simple polygon without holes"
        )
    return rings[0]


_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[-+]?(?:nan|inf|infinity)"
_WKT_HEAD = re.compile(r"^\s*POLYGON\s*(?P<dim>ZM|Z|M)?\s*(?P<body>.*?)\s*$", re.I | re.S)
_WKT_RING = re.compile(r"\(([^()]*)\)")


def _parse_wkt(text: str) -> list[list[float]]:
    m = _WKT_HEAD.match(text)
    if m is None:
        head = text.strip()[:30]
        raise InvalidInputError(f"expected a WKT POLYGON, got {head!r}")
    if m.group("dim"):
        raise InvalidInputError(f"only 2-D WKT is supported, got POLYGON {m.group('dim').upper()}")
    body = m.group("body")
    if body.upper() == "EMPTY":
        return []
    if not (body.startswith("(") and body.endswith(")")):
        raise InvalidInputError(f"malformed WKT POLYGON: {text.strip()[:60]!r}")
    inner = body[1:-1]
    rings = _WKT_RING.findall(inner)
    rest = _WKT_RING.sub("", inner).replace(",", "").strip()
    if not rings or rest:
        raise InvalidInputError(f"malformed WKT POLYGON: {text.strip()[:60]!r}")
    if len(rings) > 1:
        raise InvalidInputError(
            f"polygon has {len(rings) - 1} interior ring(s) (holes); fingertrack needs a"
            " simple polygon without holes"
        )
    points: list[list[float]] = []
    for k, point in enumerate(rings[0].split(",")):
        tokens = point.split()
        if len(tokens) != 2 or not all(re.fullmatch(_NUMBER, t, re.I) for t in tokens):
            raise InvalidInputError(f"malformed WKT point {k}: {point.strip()!r} (expected 'x y')")
        points.append([float(tokens[0]), float(tokens[1])])
    return points


def _wkt_number(x: float) -> str:
    if math.isfinite(x) and x == int(x) and abs(x) < 1e16:
        return str(int(x))
    return repr(x)


class Polygon(_fingertrack.Polygon):
    """A simple polygon, validated and stored counter-clockwise (SPEC 1-2).

    Edge ``i`` joins ``vertices[i]`` and ``vertices[(i + 1) % n]``; its inward normal is the
    counter-clockwise quarter turn of its direction. Every edge index that fingertrack
    reports refers to this canonical order; :meth:`input_index` maps it back to the
    caller's numbering.

    Parameters
    ----------
    vertices : array_like or Polygon
        ``(n, 2)`` finite coordinates, clockwise or counter-clockwise; a closing vertex
        equal to the first is dropped. A :class:`Polygon` is taken as it is (not validated
        again); an object with ``__geo_interface__`` (e.g. a shapely Polygon) is read
        through it.
    merge_collinear : bool, default False
        Merge vertices with a straight (180-degree) angle instead of rejecting them.

    Raises
    ------
    TooFewVerticesError, NonFiniteCoordinateError, DuplicateVertexError,
    CollinearVerticesError, SelfIntersectionError, ZeroAreaError
        If the vertices do not describe a simple polygon; the message names the offending
        vertex (or edge) by its index in the input.
    InvalidInputError
        If the input does not have shape ``(n, 2)`` (the message names the shape).
    InvalidInputTypeError
        If the input is not numeric.

    Examples
    --------
    >>> import fingertrack as ft
    >>> P = ft.Polygon([[0, 0], [0, 5], [6, 0]])      # clockwise: reversed
    >>> P
    Polygon([[0.0, 0.0], [6.0, 0.0], [0.0, 5.0]])
    >>> P.input_reversed, P.is_convex, P.area
    (True, True, 15.0)
    >>> [P.input_index(i) for i in range(P.n)]       # canonical edge -> caller's edge
    [2, 1, 0]
    >>> ft.Polygon([[0, 0], [1, 0], [2, 0], [1, 1]])
    Traceback (most recent call last):
    ...
    fingertrack.errors.CollinearVerticesError: vertices 0, 1, 2 are collinear (vertex 1 ...
    >>> ft.Polygon([[0, 0], [1, 0], [2, 0], [1, 1]], merge_collinear=True).n
    3
    """

    # No state and no constructor here: ``Polygon(...)`` runs the extension's constructor
    # directly (``_fingertrack.Polygon.__new__``: the conversion of numpy arrays and nested
    # lists, the general conversion by :func:`_vertices_array` for anything else, and the
    # validation), so that building a polygon runs no Python code. A polygon passed in is
    # returned as it is (it is immutable), a core polygon is wrapped without validation.
    __slots__ = ()

    def __init__(self, vertices: ArrayLike | Polygon, merge_collinear: bool = False) -> None:
        # Nothing to do: __new__ built the polygon from the same arguments. Defined for the
        # signature (help, inspect) and for subclasses that call super().__init__(...).
        pass

    # ------------------------------------------------------------------ properties
    @property
    def vertices(self) -> NDArray[np.float64]:
        """The canonical counter-clockwise vertices, a read-only ``(n, 2)`` float64 array."""
        return self._vertices()

    @property
    def diameter(self) -> float:
        """The largest distance between two vertices.

        Examples
        --------
        >>> Polygon([[0, 0], [3, 0], [3, 4]]).diameter
        5.0
        """
        return self._diameter()

    @property
    def edge_lengths(self) -> NDArray[np.float64]:
        """Edge lengths ``|e_i|`` in canonical order, a read-only float64 array of length n.

        Examples
        --------
        >>> Polygon([[0, 0], [3, 0], [3, 4]]).edge_lengths.tolist()
        [3.0, 4.0, 5.0]
        """
        return self._edge_lengths()

    @property
    def input_indices(self) -> NDArray[np.int64]:
        """``input_index(i)`` for every canonical edge ``i``, a read-only int64 array."""
        return self._input_indices()

    def input_index(self, i: int) -> int:
        """The caller's index of canonical edge `i`.

        Counter-clockwise input keeps its numbering; for clockwise input ``w_0..w_{n-1}``
        canonical edge ``i`` is the caller's edge ``(n - 1 - i) % n``. With
        ``merge_collinear=True`` a canonical edge maps to the first input edge it covers.

        Parameters
        ----------
        i : int
            A canonical edge index, ``0 <= i < n``.

        Returns
        -------
        int
            The index of the same edge in the caller's input (edge ``k`` joins input
            vertices ``k`` and ``k + 1``).

        Raises
        ------
        InvalidInputError
            If `i` is out of range.
        InvalidInputTypeError
            If `i` is not an integer (a plain ``int`` or a numpy integer; not a bool, a
            float or a string).

        Examples
        --------
        >>> P = Polygon([[1, 0], [2, 0], [2, 2], [0, 2], [0, 0]], merge_collinear=True)
        >>> P.n, [P.input_index(i) for i in range(P.n)]
        (4, [1, 2, 3, 4])
        """
        if type(i) is not int:
            i = check_index(i, "edge index")
        try:
            return super().input_index(i)
        except OverflowError:  # beyond the extension's int64: out of range all the same
            raise InvalidInputError(
                f"edge index {short_repr(i)} is out of range for a polygon with {self.n} edges"
            ) from None

    def edge(self, i: int) -> NDArray[np.float64]:
        """The endpoints ``[v_i, v_{i+1}]`` of canonical edge `i`, a ``(2, 2)`` array.

        Raises
        ------
        InvalidInputError
            If `i` is out of range (:class:`InvalidInputTypeError` if it is not an integer,
            as for :meth:`input_index`).

        Examples
        --------
        >>> Polygon([[0, 0], [3, 0], [3, 4]]).edge(2).tolist()
        [[3.0, 4.0], [0.0, 0.0]]
        """
        n = self.n
        if type(i) is not int:
            i = check_index(i, "edge index")
        if not 0 <= i < n:
            raise InvalidInputError(
                f"edge index {short_repr(i)} is out of range for a polygon with {n} edges"
            )
        return self.vertices[[i, (i + 1) % n]]

    # ------------------------------------------------------------------ dunder
    def __repr__(self) -> str:
        if self.n <= 8:
            return f"Polygon({self.vertices.tolist()})"
        convex = "convex" if self.is_convex else "not convex"
        return f"<Polygon n={self.n}, {convex}, area={self.area:.6g}>"

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Polygon):
            return NotImplemented
        return bool(np.array_equal(self.vertices, other.vertices))

    def __hash__(self) -> int:
        return hash(self.vertices.tobytes())

    def __len__(self) -> int:
        return self.n

    # ------------------------------------------------------------------ formats
    @classmethod
    def from_wkt(cls, text: str, merge_collinear: bool = False) -> Self:
        """Read a WKT ``POLYGON`` (2-D, without holes).

        Parameters
        ----------
        text : str
            E.g. ``"POLYGON ((0 0, 6 0, 2 5, 0 0))"``.
        merge_collinear : bool, default False
            As for :class:`Polygon`.

        Returns
        -------
        Polygon

        Raises
        ------
        InvalidInputError
            For text that is not a 2-D WKT POLYGON, or one with holes.
        InvalidPolygonError
            As for :class:`Polygon`.

        Examples
        --------
        >>> Polygon.from_wkt("POLYGON ((0 0, 6 0, 2 5, 0 0))").vertices.tolist()
        [[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]
        >>> Polygon.from_wkt("POLYGON ((0 0, 9 0, 0 9, 0 0), (1 1, 2 1, 1 2, 1 1))")
        Traceback (most recent call last):
        ...
        fingertrack.errors.InvalidInputError: polygon has 1 interior ring(s) (holes); ...
        """
        if not isinstance(text, str):
            raise InvalidInputTypeError(f"WKT must be a str, got {type(text).__name__}")
        return cls(_parse_wkt(text), merge_collinear=merge_collinear)

    def to_wkt(self) -> str:
        """The polygon as WKT (counter-clockwise, closed ring; floats round-trip exactly).

        Examples
        --------
        >>> Polygon([[0, 0], [6, 0], [2, 5.5]]).to_wkt()
        'POLYGON ((0 0, 6 0, 2 5.5, 0 0))'
        """
        ring = [*self.vertices.tolist(), self.vertices[0].tolist()]
        points = ", ".join(f"{_wkt_number(x)} {_wkt_number(y)}" for x, y in ring)
        return f"POLYGON (({points}))"

    @classmethod
    def from_geojson(cls, obj: Mapping[str, Any] | str, merge_collinear: bool = False) -> Self:
        """Read a GeoJSON Polygon geometry, or a Feature whose geometry is one.

        Parameters
        ----------
        obj : dict or str
            The GeoJSON object, or its JSON text.
        merge_collinear : bool, default False
            As for :class:`Polygon`.

        Returns
        -------
        Polygon

        Raises
        ------
        InvalidInputError
            For invalid JSON, another geometry type, or a polygon with holes.
        InvalidPolygonError
            As for :class:`Polygon`.

        Examples
        --------
        >>> g = {"type": "Polygon", "coordinates": [[[0, 0], [6, 0], [2, 5], [0, 0]]]}
        >>> Polygon.from_geojson(g).n
        3
        >>> Polygon.from_geojson({"type": "Feature", "properties": {}, "geometry": g}).area
        15.0
        """
        if isinstance(obj, str):
            try:
                obj = json.loads(obj)
            except json.JSONDecodeError as e:
                raise InvalidInputError(f"invalid GeoJSON text: {e}") from None
        if not isinstance(obj, Mapping):
            raise InvalidInputTypeError(
                f"GeoJSON must be a dict or its JSON text, got {type(obj).__name__}"
            )
        return cls(_exterior_of_geojson(obj), merge_collinear=merge_collinear)

    def to_geojson(self) -> dict[str, Any]:
        """The polygon as a GeoJSON Polygon geometry (closed counter-clockwise ring).

        Examples
        --------
        >>> Polygon([[0, 0], [6, 0], [2, 5]]).to_geojson()
        {'type': 'Polygon', 'coordinates': [[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0], [0.0, 0.0]]]}
        """
        ring = [*self.vertices.tolist(), self.vertices[0].tolist()]
        return {"type": "Polygon", "coordinates": [ring]}

    @property
    def __geo_interface__(self) -> dict[str, Any]:
        """The GeoJSON geometry (the geo interface of shapely and others)."""
        return self.to_geojson()

    @classmethod
    def from_shapely(cls, geom: Any, merge_collinear: bool = False) -> Self:
        """Read a shapely ``Polygon`` or ``LinearRing`` (its exterior ring; holes are an error).

        Shapely itself is not needed by fingertrack: the geometry is read through its
        ``__geo_interface__``.

        Parameters
        ----------
        geom : shapely.Polygon or shapely.LinearRing
            The geometry.
        merge_collinear : bool, default False
            As for :class:`Polygon`.

        Returns
        -------
        Polygon

        Raises
        ------
        InvalidInputTypeError
            If `geom` has no ``__geo_interface__``.
        InvalidInputError
            For another geometry type, or a polygon with holes.
        """
        geo = getattr(geom, "__geo_interface__", None)
        if not isinstance(geo, Mapping):
            raise InvalidInputTypeError(f"expected a shapely geometry, got {type(geom).__name__}")
        return cls.from_geojson(geo, merge_collinear=merge_collinear)

    def to_shapely(self) -> Any:
        """The polygon as a ``shapely.Polygon`` (needs shapely)."""
        import shapely

        return shapely.Polygon(self.vertices)


def as_polygon(polygon: Polygon | ArrayLike) -> Polygon:
    """Return `polygon` itself if it is a :class:`Polygon`, else ``Polygon(polygon)``.

    Examples
    --------
    >>> P = Polygon([[0, 0], [1, 0], [0, 1]])
    >>> as_polygon(P) is P
    True
    """
    if isinstance(polygon, Polygon):
        return polygon
    return Polygon(polygon)


def _check_seed(seed: int | None) -> int:
    if seed is None:
        return secrets.randbits(64)
    if isinstance(seed, (bool, float)) or not isinstance(seed, (int, np.integer)):
        raise InvalidInputTypeError(f"seed must be an int, got {type(seed).__name__}")
    if not 0 <= int(seed) < 2**64:
        raise InvalidInputError(f"seed must lie in [0, 2**64), got {short_repr(seed)}")
    return int(seed)


def _check_n(n: int) -> int:
    if isinstance(n, (bool, float)) or not isinstance(n, (int, np.integer)):
        raise InvalidInputTypeError(f"n must be an int, got {type(n).__name__}")
    if not 0 <= n < 2**63:
        raise InvalidInputError(
            f"n must be a number of vertices in [0, 2**63), got n={short_repr(n)}"
        )
    return int(n)


def random_convex_polygon(n: int, seed: int | None = None) -> Polygon:
    """A random strictly convex polygon with exactly `n` vertices on the integer lattice.

    Valtr's method (1995), in the Rust core: two sets of `n` distinct random integers are
    each split at random into two monotone chains between their extremes; the chain steps,
    paired at random as the x and y components of `n` edge vectors, sum to zero, and sorted
    by angle and laid end to end they bound a convex polygon (a draw with two parallel
    vectors is redrawn). The coordinates are integers below ``2**52``, exact in float64,
    so the polygon is strictly convex in exact arithmetic. The random generator is
    SplitMix64 with integer arithmetic only: a seed gives the same polygon on every
    platform.

    Parameters
    ----------
    n : int
        Number of vertices, at least 3.
    seed : int, optional
        In ``[0, 2**64)``; a fresh random seed when None.

    Returns
    -------
    Polygon

    Raises
    ------
    InvalidInputError
        If ``n < 3`` (or too large), or `seed` is out of range.

    Examples
    --------
    >>> P = random_convex_polygon(12, seed=7)
    >>> P.n, P.is_convex
    (12, True)
    >>> bool((P.vertices == np.round(P.vertices)).all())
    True
    >>> random_convex_polygon(12, seed=7) == P
    True
    """
    return Polygon(_fingertrack.random_convex_polygon(_check_n(n), _check_seed(seed)))


def arc_over_long_edge(n: int) -> Polygon:
    """The "arc over a long edge" family (SPEC 4-5): one long edge under an arc of
    ``n - 1`` short edges, exactly `n` vertices, integer coordinates.

    Every arc edge is a literal partner of the long edge, and the exits of the normals do
    not advance monotonically: an adversarial input for shadow and pairing sweeps.

    Examples
    --------
    >>> P = arc_over_long_edge(6)
    >>> P.n, P.is_convex, P.vertices[:2].tolist()
    (6, True, [[0.0, 0.0], [20.0, 0.0]])
    """
    return Polygon(_fingertrack.arc_over_long_edge(_check_n(n)))


def pizza_slice(n: int) -> Polygon:
    """The "pizza slice" family (SPEC 5): a circular arc of long edges around a rounded tip
    of many tiny edges, exactly `n` vertices (``n >= 4``), integer coordinates.

    Every long edge's band holds the whole tip, so scanning each edge's range costs
    about ``n**2 / 4`` while the pairs stay O(n).

    Examples
    --------
    >>> P = pizza_slice(40)
    >>> P.n, P.is_convex
    (40, True)
    """
    return Polygon(_fingertrack.pizza_slice(_check_n(n)))


# ---------------------------------------------------------------------------- shadows
ExitMethod = Literal["auto", "binary_search", "sweep", "bvh", "scan"]


class NormalExit(NamedTuple):
    """Where the inward normal ray at an end of an edge first leaves the polygon (Def 3.1).

    Attributes
    ----------
    point : tuple of float
        The exit point (exactly the vertex when `at_vertex` is set).
    edge : int
        The edge holding the exit, half-open: ``k`` when it lies on ``[v_k, v_{k+1})`` (an
        exit exactly at ``v_k`` is on ``e_{k-1}`` too).
    at_vertex : int or None
        ``k`` when the exit is exactly the vertex ``v_k`` (decided exactly).
    distance : float
        ``s*``, the distance from the ray's origin to the exit.
    """

    point: tuple[float, float]
    edge: int
    at_vertex: int | None
    distance: float


class Shadow(NamedTuple):
    """The shadow of one edge (Def 3.2; SPEC 4).

    A named tuple (cheap to build for a million edges); compare `vertices` with
    ``numpy.array_equal``, not ``==``.

    Attributes
    ----------
    edge : int
        The edge ``i``.
    vertices : numpy.ndarray, shape (k, 2)
        Outline of the shadow region, counter-clockwise from ``v_i, v_{i+1}`` (read-only).
        For a convex polygon: ``v_i, v_{i+1}``, the exit ``v_i^R``, the vertices between
        the exits, the exit ``v_i^L``.
    exit_left : NormalExit
        Exit of the normal at ``v_i`` (the paper's ``e_i^L``).
    exit_right : NormalExit
        Exit of the normal at ``v_{i+1}`` (``e_i^R``).
    """

    edge: int
    vertices: NDArray[np.float64]
    exit_left: NormalExit
    exit_right: NormalExit


@dataclass(frozen=True, eq=False)
class ExtendedShadowPolygon:
    """The polygon with every normal exit inserted as a vertex (Def 3.1; SPEC 4).

    Attributes
    ----------
    vertices : numpy.ndarray, shape (m, 2)
        Counter-clockwise from ``v_0``, inserted points sorted along each edge; exits
        exactly equal to each other or to a vertex are merged (``m <= 3 n``).
    parent_edge : numpy.ndarray of int64, shape (m,)
        Fragment ``k`` joins ``vertices[k]`` and ``vertices[(k + 1) % m]`` and lies on
        original edge ``parent_edge[k]``.
    original : numpy.ndarray of int64, shape (m,)
        The original vertex index of each vertex, -1 for an inserted exit point.
    inserted : numpy.ndarray of bool, shape (m,)
        Whether each vertex is an inserted exit point.
    flagged : numpy.ndarray of bool, shape (m,)
        Exactly distinct from a neighbour, but with the same float64 coordinates.
    """

    vertices: NDArray[np.float64]
    parent_edge: NDArray[np.int64]
    original: NDArray[np.int64]
    inserted: NDArray[np.bool_]
    flagged: NDArray[np.bool_]


@contextlib.contextmanager
def _gc_paused() -> Iterator[None]:
    """Pause the cyclic garbage collector while building many small objects (they hold no
    cycles; the collector's repeated passes would double the cost)."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def _exits(c: dict[str, Any], side: str) -> list[NormalExit]:
    points = map(tuple, c[f"{side}_point"].tolist())
    vertices = [None if v < 0 else v for v in c[f"{side}_vertex"].tolist()]
    edges, distances = c[f"{side}_edge"].tolist(), c[f"{side}_distance"].tolist()
    return list(map(NormalExit, points, edges, vertices, distances))


def edge_shadows(polygon: Polygon | ArrayLike, method: ExitMethod = "auto") -> list[Shadow]:
    """The shadow of every edge (Def 3.2; SPEC 4), in canonical edge order.

    ``shadow(e_i)`` is the set swept by the inward normal segments from the points of
    ``e_i`` up to their first exit from the closed polygon (grazing a vertex or running
    along an edge is not an exit).

    Parameters
    ----------
    polygon : Polygon or array_like
        The polygon.
    method : {"auto", "binary_search", "sweep", "bvh", "scan"}, default "auto"
        How the exits are found; all give the same result. ``binary_search`` and ``sweep``
        (a galloping sweep, O(n log n) on the adversarial families too) need a convex
        polygon; ``bvh`` (ray queries against a bounding-volume hierarchy) and ``scan``
        work on any simple polygon.

    Returns
    -------
    list of Shadow

    Raises
    ------
    NotConvexError
        For a convex-only method on a non-convex polygon.
    InvalidInputError
        For an unknown method.

    Examples
    --------
    >>> import fingertrack as ft
    >>> s = ft.edge_shadows([[0, 0], [4, 0], [5, 2], [1, 3]])[0]
    >>> s.edge, s.exit_left.at_vertex     # acute at v_0: the normal leaves at once
    (0, 0)
    >>> s.exit_right.edge, s.exit_right.point    # the normal at (4, 0) exits on edge 2
    (2, (4.0, 2.25))
    >>> s.vertices[:2].tolist()
    [[0.0, 0.0], [4.0, 0.0]]
    """
    if not isinstance(method, str):
        raise InvalidInputTypeError(f"method must be a str, got {method!r}")
    P = as_polygon(polygon)
    c = _fingertrack.shadow_columns(P, method)
    outline = _readonly_array(c["outline"])
    offsets = c["offsets"].tolist()
    left, right = _exits(c, "left"), _exits(c, "right")
    return [Shadow(i, outline[offsets[i] : offsets[i + 1]], left[i], right[i]) for i in range(P.n)]


def extended_shadow_polygon(polygon: Polygon | ArrayLike) -> ExtendedShadowPolygon:
    """The extended shadow polygon (Def 3.1; SPEC 4): every exit point inserted as a vertex.

    Examples
    --------
    >>> import fingertrack as ft
    >>> x = ft.extended_shadow_polygon([[0, 0], [4, 0], [5, 2], [1, 3]])
    >>> x.vertices[0].tolist(), len(x.vertices) == len(x.parent_edge) <= 3 * 4
    ([0.0, 0.0], True)
    >>> int(x.inserted.sum()) == int((x.original < 0).sum())
    True
    """
    P = as_polygon(polygon)
    c = _fingertrack.extended_shadow_columns(P)
    return ExtendedShadowPolygon(**{k: _readonly_array(v) for k, v in c.items()})


def _readonly_array(a: NDArray[Any]) -> NDArray[Any]:
    a.flags.writeable = False
    return a
