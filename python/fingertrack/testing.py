"""Hypothesis strategies for polygons (needs ``hypothesis``, from the ``test`` extra), and
the outcome checks of the junk suites (:func:`call_checked`, :func:`assert_no_nan`).

Every strategy draws coordinates as a float64 ``(n, 2)`` numpy array (not a
:class:`~fingertrack.Polygon`), so that tests can also feed it to the validation. The
polygons are well conditioned: exactly representable, integer coordinates (triangles,
lattice polygons) or points of a circle with angular gaps of at least ``min_gap``; so their
combinatorial properties survive rotation and rescaling in floating point.

Examples
--------
>>> from hypothesis import given
>>> import fingertrack as ft
>>> @given(acute_triangles())
... def test_acute(t):
...     assert ft.Polygon(t).is_convex
>>> test_acute()
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from typing import Any

import numpy as np
from hypothesis import strategies as st
from numpy.typing import NDArray

__all__ = [
    "acute_triangles",
    "assert_no_nan",
    "call_checked",
    "convex_polygons",
    "lattice_convex_polygons",
    "obtuse_triangles",
    "primitive_root",
    "simple_polygons",
    "triangles",
]

Coords = NDArray[np.float64]


def primitive_root(edges: Any) -> tuple[int, ...]:
    """The shortest walk whose power is `edges` (itself when `edges` is primitive).

    ``find_robust_cycles`` lists a power of a feasible cycle (the triangle's 6-walk
    ``(0, 2, 1, 0, 2, 1)``) as a closed walk of its own (docs/conventions.md, "Powers of a
    cycle"); checks that speak of primitive walks only filter with this.

    >>> primitive_root((0, 2, 1, 0, 2, 1)), primitive_root([0, 2, 0, 3])
    ((0, 2, 1), (0, 2, 0, 3))
    """
    e = tuple(int(x) for x in edges)
    m = len(e)
    for p in range(1, m):
        if m % p == 0 and e == e[:p] * (m // p):
            return e[:p]
    return e


def _orient(a: tuple[int, int], b: tuple[int, int], c: tuple[int, int]) -> int:
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def _angle_signs(t: list[tuple[int, int]]) -> list[int]:
    """Sign of the dot product at each vertex (+ acute, 0 right, - obtuse), exact."""
    signs = []
    for k in range(3):
        a, b, c = t[k], t[(k + 1) % 3], t[(k + 2) % 3]
        d = (b[0] - a[0]) * (c[0] - a[0]) + (b[1] - a[1]) * (c[1] - a[1])
        signs.append((d > 0) - (d < 0))
    return signs


def _integer_triangles(bound: int) -> st.SearchStrategy[list[tuple[int, int]]]:
    coord = st.integers(-bound, bound)
    return st.lists(st.tuples(coord, coord), min_size=3, max_size=3, unique=True).filter(
        lambda t: _orient(t[0], t[1], t[2]) != 0
    )


def triangles(bound: int = 1000) -> st.SearchStrategy[Coords]:
    """Non-degenerate triangles with integer coordinates in ``[-bound, bound]``, in either
    orientation.

    Examples
    --------
    >>> from hypothesis import given
    >>> @given(triangles())
    ... def check(t):
    ...     assert t.shape == (3, 2)
    >>> check()
    """
    return _integer_triangles(bound).map(lambda t: np.array(t, dtype=np.float64))


def acute_triangles(bound: int = 1000) -> st.SearchStrategy[Coords]:
    """Triangles whose three angles are strictly acute (decided exactly)."""
    return (
        _integer_triangles(bound)
        .filter(lambda t: all(s > 0 for s in _angle_signs(t)))
        .map(lambda t: np.array(t, dtype=np.float64))
    )


def obtuse_triangles(bound: int = 1000) -> st.SearchStrategy[Coords]:
    """Triangles with one strictly obtuse angle (decided exactly)."""
    return (
        _integer_triangles(bound)
        .filter(lambda t: any(s < 0 for s in _angle_signs(t)))
        .map(lambda t: np.array(t, dtype=np.float64))
    )


@st.composite
def _circle_angles(draw: st.DrawFn, min_n: int, max_n: int, min_gap: float) -> list[float]:
    n = draw(st.integers(min_n, max_n))
    gap = min(min_gap, 2 * math.pi / (2 * n))
    # n positive weights -> gaps summing to 2 pi, each at least `gap`
    weights = draw(st.lists(st.floats(1.0, 10.0), min_size=n, max_size=n))
    free = 2 * math.pi - n * gap
    total = sum(weights)
    start = draw(st.floats(0.0, 2 * math.pi))
    angles, a = [], start
    for w in weights:
        angles.append(a)
        a += gap + free * w / total
    return angles


def convex_polygons(
    min_vertices: int = 3,
    max_vertices: int = 12,
    *,
    min_gap: float = 0.05,
    ccw: bool | None = None,
) -> st.SearchStrategy[Coords]:
    """Strictly convex polygons: points of an ellipse with angular gaps >= `min_gap` (rad).

    Parameters
    ----------
    min_vertices, max_vertices : int
        Range of the number of vertices.
    min_gap : float
        Smallest angle between consecutive vertices, seen from the centre (capped at
        ``pi / n``); keeps every turn well away from a straight angle.
    ccw : bool, optional
        Orientation of the vertex order; both when None.

    Examples
    --------
    >>> import fingertrack as ft
    >>> from hypothesis import given
    >>> @given(convex_polygons(ccw=True))
    ... def check(v):
    ...     P = ft.Polygon(v)
    ...     assert P.is_convex and not P.input_reversed
    >>> check()
    """

    @st.composite
    def build(draw: st.DrawFn) -> Coords:
        angles = np.array(draw(_circle_angles(min_vertices, max_vertices, min_gap)))
        a = draw(st.floats(0.5, 4.0))
        b = draw(st.floats(0.5, 4.0))
        tilt = draw(st.floats(0.0, math.pi))
        cx, cy = draw(st.floats(-10.0, 10.0)), draw(st.floats(-10.0, 10.0))
        x, y = a * np.cos(angles), b * np.sin(angles)
        c, s = math.cos(tilt), math.sin(tilt)
        pts = np.stack([cx + c * x - s * y, cy + s * x + c * y], axis=1)
        reverse = draw(st.booleans()) if ccw is None else not ccw
        return pts[::-1].copy() if reverse else pts

    return build()


def lattice_convex_polygons(
    min_vertices: int = 3, max_vertices: int = 30
) -> st.SearchStrategy[Coords]:
    """Strictly convex polygons with integer coordinates
    (:func:`fingertrack.random_convex_polygon` with a drawn `n` and seed)."""

    def build(args: tuple[int, int]) -> Coords:
        from fingertrack.geometry import random_convex_polygon

        n, seed = args
        return np.array(random_convex_polygon(n, seed=seed).vertices)

    return st.tuples(st.integers(min_vertices, max_vertices), st.integers(0, 2**32 - 1)).map(build)


def simple_polygons(
    min_vertices: int = 3, max_vertices: int = 16, *, min_gap: float = 0.05
) -> st.SearchStrategy[Coords]:
    """Simple polygons, convex or not: star-shaped around a centre, with vertex angles
    (seen from the centre) at least `min_gap` apart and radii in ``[0.3, 3]``.

    Radii are chosen so that no three consecutive vertices are collinear; the polygon is
    simple because it is star-shaped with strictly increasing angles.
    """

    @st.composite
    def build(draw: st.DrawFn) -> Coords:
        from fingertrack.errors import InvalidPolygonError
        from fingertrack.geometry import Polygon

        angles = np.array(draw(_circle_angles(min_vertices, max_vertices, min_gap)))
        radii = np.array(
            draw(st.lists(st.floats(0.3, 3.0), min_size=len(angles), max_size=len(angles)))
        )
        pts = np.stack([radii * np.cos(angles), radii * np.sin(angles)], axis=1)
        try:
            Polygon(pts)
        except InvalidPolygonError:
            # a straight angle by chance (probability zero for floats, but possible)
            from hypothesis import reject

            reject()
        return pts

    return build()


# ---------------------------------------------------------------- outcome checks (junk)
def assert_no_nan(
    obj: Any, path: str = "out", *, fields: bool = True, _seen: set[int] | None = None
) -> None:
    """Fail on any NaN inside an output: floats, numpy arrays and scalars, containers,
    networkx graphs (node and edge attributes), objects with ``to_dict()`` (the
    certificates) and, with ``fields=True``, the fields of other dataclasses.

    Examples
    --------
    >>> assert_no_nan({"a": [1.0, np.array([2.0])]})
    >>> assert_no_nan([0.0, float("nan")])
    Traceback (most recent call last):
    ...
    AssertionError: NaN at out[1]
    """
    import networkx as nx

    seen = set() if _seen is None else _seen
    if id(obj) in seen:
        return
    seen.add(id(obj))
    if isinstance(obj, float):
        assert not math.isnan(obj), f"NaN at {path}"
    elif isinstance(obj, np.ndarray):
        if obj.dtype.kind in "fc":
            assert not np.isnan(obj).any(), f"NaN in array at {path}"
        elif obj.dtype == object:
            for k, v in enumerate(obj.ravel()):
                assert_no_nan(v, f"{path}[{k}]", fields=fields, _seen=seen)
    elif isinstance(obj, np.floating):
        assert not np.isnan(obj), f"NaN at {path}"
    elif isinstance(obj, dict):
        for k, v in obj.items():
            assert_no_nan(v, f"{path}[{k!r}]", fields=fields, _seen=seen)
    elif isinstance(obj, (list, tuple)):
        for k, v in enumerate(obj):
            assert_no_nan(v, f"{path}[{k}]", fields=fields, _seen=seen)
    elif isinstance(obj, nx.Graph):
        for n, d in obj.nodes(data=True):
            assert_no_nan(d, f"{path}.nodes[{n!r}]", fields=fields, _seen=seen)
        for u, v, d in obj.edges(data=True):
            assert_no_nan(d, f"{path}.edges[{u!r},{v!r}]", fields=fields, _seen=seen)
    elif callable(getattr(obj, "to_dict", None)):
        assert_no_nan(obj.to_dict(), f"{path}.to_dict()", fields=fields, _seen=seen)
    elif fields and dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        assert_no_nan(dataclasses.asdict(obj), path, fields=fields, _seen=seen)


def call_checked(
    f: Callable[..., Any],
    *args: Any,
    freeze: bool = False,
    nan_ok: bool = False,
    fields: bool = True,
    **kwargs: Any,
) -> Any:
    """Call ``f(*args, **kwargs)`` and check the allowed outcomes of any public function:
    a result free of NaN (unless ``nan_ok``) or a ``fingertrack.errors`` exception with a
    message (returned, not raised); never an ``InternalError`` (a caught panic) or another
    exception, and no numpy input changed in place. ``freeze=True`` also makes the numpy
    inputs read-only first; ``fields`` is passed to :func:`assert_no_nan`.

    Examples
    --------
    >>> import fingertrack as ft
    >>> call_checked(ft.Polygon, [[0, 0], [1, 1]]).__class__.__name__
    'TooFewVerticesError'
    >>> call_checked(ft.Polygon, np.array([[0.0, 0], [1, 0], [0, 1]]), freeze=True).n
    3
    """
    from fingertrack import errors as fe

    snap: list[tuple[NDArray[Any], NDArray[Any]]] = []

    def walk(a: Any, depth: int = 0) -> None:
        if isinstance(a, np.ndarray):
            snap.append((a, a.copy()))
            if freeze:
                a.flags.writeable = False
        elif isinstance(a, (list, tuple)) and depth < 4:
            for x in a:
                walk(x, depth + 1)

    def unchanged() -> None:
        for a, before in snap:
            assert a.shape == before.shape and a.dtype == before.dtype
            assert np.array_equal(a, before, equal_nan=a.dtype.kind in "fc"), "input changed"

    walk((args, tuple(kwargs.values())))
    try:
        out = f(*args, **kwargs)
    except fe.InternalError as e:  # a caught panic is a bug
        raise AssertionError(f"InternalError (caught panic): {e}") from e
    except fe.FingertrackError as e:
        unchanged()
        assert str(e), "an error without a message"
        return e
    unchanged()
    if not nan_ok:
        assert_no_nan(out, fields=fields)
    return out
