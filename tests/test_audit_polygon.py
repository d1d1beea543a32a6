"""Audit of SPEC 2 and 9 (polygons: canonical order, merging, exact convexity and area,
input types) against an exact reference (tests/test_audit_ref.py, ``fractions``).

Not covered elsewhere: merge_collinear on random inputs with collinear points anywhere
(including the caller's first vertex, clockwise, with a closing vertex) against an
independent merge; convexity decided exactly on turns one ulp away from straight; the area
against the exact shoelace; every accepted input type giving the same polygon.
"""

from __future__ import annotations

import math
from fractions import Fraction
from importlib import import_module
from typing import Any

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import fingertrack as ft

ref = import_module("fingertrack_audit_ref")  # tests/test_audit_ref.py, see conftest.py


def merge_reference(coords: list) -> tuple[list, list, bool]:
    """SPEC 2/9 merge: drop the straight vertices; v_0 is the caller's first kept vertex;
    canonical edge i maps to the first input edge it covers in canonical order."""
    w = [ref.fr(p) for p in coords]
    if w[0] == w[-1]:
        w = w[:-1]
    n = len(w)
    rev = ref.signed_area2(w) < 0
    v = [w[(n - i) % n] for i in range(n)] if rev else w

    def caller_edge(j: int) -> int:
        return (n - 1 - j) % n if rev else j

    keep = [i for i in range(n) if ref.orient(v[i - 1], v[i], v[(i + 1) % n]) != 0]
    wkeep = [j for j in range(n) if ref.orient(w[j - 1], w[j], w[(j + 1) % n]) != 0]
    c0 = (n - wkeep[0]) % n if rev else wkeep[0]
    r = keep.index(c0)
    keep = keep[r:] + keep[:r]
    return [v[i] for i in keep], [caller_edge(k) for k in keep], rev


@st.composite
def polygons_with_collinear_points(draw: st.DrawFn) -> list:
    n = draw(st.integers(3, 8))
    base = [
        tuple(int(c) * 2 for c in p)
        for p in ft.random_convex_polygon(n, seed=draw(st.integers(0, 2**32))).vertices.tolist()
    ]
    pts: list = []
    for i, p in enumerate(base):
        pts.append(p)
        q = base[(i + 1) % n]
        if (p[0] + q[0]) % 2 == 0 and (p[1] + q[1]) % 2 == 0 and draw(st.booleans()):
            pts.append(((p[0] + q[0]) // 2, (p[1] + q[1]) // 2))
    s = draw(st.integers(0, len(pts) - 1))
    pts = pts[s:] + pts[:s]
    if draw(st.booleans()):
        pts = pts[::-1]
    if draw(st.booleans()):
        pts = [*pts, pts[0]]
    return pts


@settings(max_examples=150, deadline=None)
@given(polygons_with_collinear_points())
def test_merge_collinear_against_an_independent_merge(pts: list) -> None:
    Q = ft.Polygon(pts, merge_collinear=True)
    verts, idx, rev = merge_reference(pts)
    assert [tuple(p) for p in Q.vertices.tolist()] == [(float(a), float(b)) for a, b in verts]
    assert [Q.input_index(i) for i in range(Q.n)] == idx
    assert Q.input_reversed == rev
    assert Q.is_convex
    # without merging: an error naming a straight vertex, unless nothing is straight
    if len(verts) < len(pts) - (pts[0] == pts[-1]):
        with pytest.raises(ft.errors.CollinearVerticesError):
            ft.Polygon(pts)


@st.composite
def nearly_straight(draw: st.DrawFn) -> tuple[list, int]:
    """A quadrilateral whose vertex 1 is a straight angle nudged by k ulps in y (k in
    -3..3) at a drawn scale: convex iff the exact turn is a left turn."""
    scale = draw(st.sampled_from([1e-300, 1e-20, 1.0, 3.0, 1e20, 1e300]))
    a = (0.0, 0.0)
    c = (2.0 * scale, 2.0 * scale / 3.0)
    mid = (c[0] / 2, c[1] / 2)
    k = draw(st.integers(-3, 3))
    y = mid[1]
    for _ in range(abs(k)):
        y = math.nextafter(y, math.inf if k > 0 else -math.inf)
    b = (mid[0], y)
    d = (0.0, 2.0 * scale)
    return [a, b, c, d], k


@settings(max_examples=60, deadline=None)
@given(nearly_straight())
def test_convexity_and_straight_vertices_decided_exactly(case: tuple) -> None:
    pts, _ = case
    v = [ref.fr(p) for p in pts]
    turn = ref.orient(v[0], v[1], v[2])
    if turn == 0:
        with pytest.raises(ft.errors.CollinearVerticesError, match="vertex 1"):
            ft.Polygon(pts)
        Q = ft.Polygon(pts, merge_collinear=True)
        assert Q.n == 3 and Q.is_convex
        return
    P = ft.Polygon(pts)
    assert P.is_convex == (turn > 0) == ref.is_convex(ref.canonical(pts))
    exact = ref.signed_area2(ref.canonical(pts)) / 2
    assert exact > 0
    if exact > Fraction(np.finfo(float).max):
        assert P.area == math.inf  # overflow of the f64 metric output
    else:
        assert P.area == pytest.approx(float(exact), rel=4e-16)


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(st.integers(-(2**30), 2**30), st.integers(-(2**30), 2**30)),
        min_size=3,
        max_size=9,
        unique=True,
    )
)
def test_area_and_orientation_exact_on_large_integers(pts: list) -> None:
    pts.sort(key=lambda p: math.atan2(p[1] + 0.5, p[0] + 0.25))
    try:
        P = ft.Polygon(pts)
    except ft.errors.InvalidPolygonError:
        assume(False)
    v = ref.canonical(pts)
    assert P.input_reversed == (ref.signed_area2([ref.fr(p) for p in pts]) < 0)
    assert [tuple(p) for p in P.vertices.tolist()] == [(float(a), float(b)) for a, b in v]
    exact = Fraction(ref.signed_area2(v)) / 2
    assert P.area == pytest.approx(float(exact), rel=4e-16)
    assert P.is_convex == ref.is_convex(v)
    # input_index: canonical edge i is the caller's edge input_index(i), as a segment
    n = P.n
    for i in range(n):
        j = P.input_index(i)
        seg = {tuple(map(float, pts[j])), tuple(map(float, pts[(j + 1) % n]))}
        assert seg == {tuple(P.vertices[i]), tuple(P.vertices[(i + 1) % n])}


TRI = [(0.5, 0.25), (6.0, 0.0), (2.0, 5.0)]


@pytest.mark.parametrize(
    "make",
    [
        lambda: TRI,
        lambda: tuple(TRI),
        lambda: [list(p) for p in TRI],
        lambda: np.array(TRI),
        lambda: np.array(TRI, dtype=np.float32),
        lambda: np.array(TRI, dtype=np.longdouble),
        lambda: np.asfortranarray(np.array(TRI)),
        lambda: np.array([[*p, 7.0] for p in TRI])[:, :2],
        lambda: np.array([*TRI, TRI[0]]),
        lambda: [TRI[0], TRI[2], TRI[1]],  # clockwise
        lambda: [TRI[0], TRI[2], TRI[1], TRI[0]],  # clockwise, closed
        lambda: ft.Polygon(TRI),
        lambda: "POLYGON ((0.5 0.25, 6 0, 2 5, 0.5 0.25))",
    ],
)
def test_every_input_type_gives_the_same_polygon_and_verdict(make: Any) -> None:
    """All values of TRI are exact in float32, so every route gives the same floats."""
    x = make()
    P = ft.Polygon.from_wkt(x) if isinstance(x, str) else ft.Polygon(x)
    assert P.vertices.dtype == np.float64 and not P.vertices.flags.writeable
    assert P.vertices.tolist() == [list(p) for p in TRI]
    base = ft.find_robust_cycle(TRI)
    c = ft.find_robust_cycle(P if isinstance(x, str) else x)
    assert c is not None and c.edges == base.edges and c.direction == base.direction
    assert np.array_equal(c.grip_centres, base.grip_centres)
    assert [s.exit_left for s in ft.edge_shadows(x if not isinstance(x, str) else P)] == [
        s.exit_left for s in ft.edge_shadows(TRI)
    ]


def test_integer_arrays_beyond_2_53_are_rejected_or_exact() -> None:
    """int64 coordinates that are not exact doubles: the polygon is what float64 gives
    (documented in conventions as 'the binary float nearest'), never a silent wrong order."""
    pts = np.array([[0, 0], [2**60 + 1, 0], [0, 2**60 + 3]], dtype=np.int64)
    P = ft.Polygon(pts)
    assert P.vertices.tolist() == [[0.0, 0.0], [float(2**60), 0.0], [0.0, float(2**60 + 4)]]
    assert P.area == pytest.approx(float(2**60) * float(2**60 + 4) / 2, rel=1e-15)


@settings(max_examples=60, deadline=None)
@given(
    st.integers(3, 14),
    st.integers(0, 2**32),
    st.sampled_from([1e-300, 1e-150, 1e-8, 1.0, 3.7e9, 1e150, 1e300]),
)
def test_diameter_and_edge_lengths_against_exact_values(n: int, seed: int, s: float) -> None:
    """`diameter` (the slack's unit) and `edge_lengths` within 2 ulps of the exact values
    of the input floats (mpmath at 40 digits on exact squared distances)."""
    import itertools

    import mpmath

    with mpmath.workdps(40):  # local: a global precision would leak into other tests
        v = (np.asarray(ft.random_convex_polygon(n, seed=seed).vertices) * s).tolist()
        P = ft.Polygon(v)
        vv = P.vertices.tolist()

        def dist(a: Any, b: Any) -> Any:
            q = (Fraction(a[0]) - Fraction(b[0])) ** 2 + (Fraction(a[1]) - Fraction(b[1])) ** 2
            return mpmath.sqrt(mpmath.mpf(q.numerator) / q.denominator)

        d = max(dist(a, b) for a, b in itertools.combinations(vv, 2))
        assert abs(P.diameter - d) <= 4.5e-16 * d
        for i in range(P.n):
            e = dist(vv[i], vv[(i + 1) % P.n])
            assert abs(P.edge_lengths[i] - e) <= 4.5e-16 * e


HUGE_INT = 10**400  # a valid JSON number; beyond the f64 range, like 1e400


@pytest.mark.parametrize(
    "coords",
    [
        [(0, 0), (HUGE_INT, 0), (0, 1)],
        [(Fraction(0), Fraction(0)), (Fraction(HUGE_INT), Fraction(0)), (Fraction(0), 1)],
    ],
)
def test_out_of_range_integer_coordinates_are_a_typed_error(coords: list) -> None:
    # 1e400 as a float literal becomes inf: NonFiniteCoordinateError naming vertex 1 (the
    # CSV and WKT readers give the same class for the same digits)
    with pytest.raises(ft.errors.NonFiniteCoordinateError, match=r"^vertex 1 .*too large"):
        ft.Polygon(coords)
    geo = {"type": "Polygon", "coordinates": [[list(p) for p in coords]]}
    with pytest.raises(ft.errors.NonFiniteCoordinateError, match=r"^vertex 1 .*401 digits"):
        ft.Polygon.from_geojson(geo)


def test_out_of_range_integer_coordinates_like_the_wkt_reader() -> None:
    """The same digits as WKT text are read as inf: the same error class."""
    with pytest.raises(ft.errors.NonFiniteCoordinateError, match="vertex 1"):
        ft.Polygon.from_wkt(f"POLYGON ((0 0, {HUGE_INT} 0, 0 1, 0 0))")
    with pytest.raises(ft.errors.NonFiniteCoordinateError, match="vertex 1"):
        ft.Polygon([(0, 0), (HUGE_INT, 0), (0, 1)])


def test_out_of_range_integer_ring_is_a_batch_error_row() -> None:
    B = ft.analyze_batch([[(0, 0), (6, 0), (2, 5)], [(0, 0), (HUGE_INT, 0), (0, 1)]])
    assert B.verdicts() == ["rotatable", "error"]
    code = ft.errors.NonFiniteCoordinateError.code
    assert B.error_code.tolist() == [0, code]
    with pytest.raises(ft.errors.NonFiniteCoordinateError) as exc:
        ft.Polygon([(0, 0), (HUGE_INT, 0), (0, 1)])
    assert B.errors == [(1, "NonFiniteCoordinateError", str(exc.value))]


def test_signalling_nan_decimal_is_named() -> None:
    """Observation: Decimal('sNaN') was reported as "a ragged nested sequence"."""
    from decimal import Decimal

    with pytest.raises(ft.errors.NonFiniteCoordinateError, match=r"vertex 2 .*sNaN"):
        ft.Polygon([(0, 0), (6, 0), (2, Decimal("sNaN"))])
    assert ft.Polygon([(0, 0), (6, 0), (2, Decimal("5"))]).area == 15.0


@pytest.mark.parametrize(
    "coords",
    [[(0, 0), (6, 0), (2, True)], [[False, False], [6, 0], [2, 5]]],
)
def test_booleans_in_coordinate_lists_are_rejected(coords: list) -> None:
    with pytest.raises(ft.errors.InvalidInputTypeError, match="not booleans"):
        ft.Polygon(coords)
    with pytest.raises(ft.errors.InvalidInputTypeError, match="not booleans"):
        ft.Polygon(
            [[np.bool_(x) if isinstance(x, bool) else np.float64(x) for x in p] for p in coords]
        )
    with pytest.raises(ft.errors.InvalidInputTypeError, match="not booleans"):
        ft.analyze_batch([coords])


def test_boolean_arrays_are_rejected() -> None:
    with pytest.raises(ft.errors.InvalidInputTypeError, match="bool"):
        ft.Polygon(np.array([[0, 0], [1, 0], [0, 1]], dtype=bool))
