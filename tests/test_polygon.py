"""Polygon (SPEC 2, 9): canonical CCW form, index mapping, validation errors, formats.

Independent references: exact orientation with Python integers/fractions, the shoelace
formula in fractions, and brute-force simplicity checks.
"""

from __future__ import annotations

import math
import re
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import fingertrack as ft
from fingertrack import errors
from fingertrack.testing import (
    acute_triangles,
    convex_polygons,
    lattice_convex_polygons,
    obtuse_triangles,
    simple_polygons,
    triangles,
)

TRI = [[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]


def exact_area2(coords: np.ndarray) -> Fraction:
    """Twice the signed area, exactly (floats are rationals)."""
    pts = [(Fraction(x), Fraction(y)) for x, y in coords.tolist()]
    n = len(pts)
    return sum(
        (pts[i][0] * pts[(i + 1) % n][1] - pts[(i + 1) % n][0] * pts[i][1] for i in range(n)),
        Fraction(0),
    )


def exact_orient(a: tuple, b: tuple, c: tuple) -> int:
    a, b, c = ([Fraction(v) for v in p] for p in (a, b, c))
    d = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    return (d > 0) - (d < 0)


def exact_is_convex(coords: np.ndarray) -> bool:
    pts = [tuple(p) for p in coords.tolist()]
    n = len(pts)
    turns = {exact_orient(pts[i - 1], pts[i], pts[(i + 1) % n]) for i in range(n)}
    return len(turns) == 1 and 0 not in turns


# --------------------------------------------------------------------------- canonical form
def test_ccw_input_keeps_its_order() -> None:
    P = ft.Polygon(TRI)
    assert not P.input_reversed
    assert P.vertices.tolist() == TRI
    assert [P.input_index(i) for i in range(3)] == [0, 1, 2]
    assert P.n == 3 and len(P) == 3
    assert P.area == 15.0


def test_clockwise_input_is_reversed_keeping_the_first_vertex() -> None:
    w = np.array([[0, 0], [0, 2], [1, 3], [2, 2], [2, 0]], dtype=float)  # clockwise
    P = ft.Polygon(w)
    assert P.input_reversed
    n = len(w)
    # v_i = w_{(n - i) mod n}
    assert P.vertices.tolist() == [w[(n - i) % n].tolist() for i in range(n)]
    # canonical edge i is the caller's edge (n - 1 - i) mod n, with the same endpoints
    for i in range(n):
        k = P.input_index(i)
        assert k == (n - 1 - i) % n
        assert {tuple(p) for p in P.edge(i).tolist()} == {tuple(w[k]), tuple(w[(k + 1) % n])}
    assert P.input_indices.tolist() == [(n - 1 - i) % n for i in range(n)]


def test_closing_vertex_is_dropped() -> None:
    P = ft.Polygon([*TRI, TRI[0]])
    assert P.n == 3
    assert P.vertices.tolist() == TRI


def test_merge_collinear_on_request_only() -> None:
    square = [[1, 0], [2, 0], [2, 2], [0, 2], [0, 0]]  # vertex 0 = (1, 0) is straight
    with pytest.raises(errors.CollinearVerticesError, match=r"vertex 0 at \(1, 0\)"):
        ft.Polygon(square)
    P = ft.Polygon(square, merge_collinear=True)
    assert P.n == 4
    assert P.vertices.tolist() == [[2, 0], [2, 2], [0, 2], [0, 0]]
    # canonical edges map to the first input edge they cover; v_0 itself was merged away
    assert [P.input_index(i) for i in range(4)] == [1, 2, 3, 4]
    assert P.area == 4.0


def test_merge_collinear_clockwise() -> None:
    cw = [[0, 0], [0, 2], [2, 2], [2, 1], [2, 0]]  # (2, 1) is straight
    P = ft.Polygon(cw, merge_collinear=True)
    assert P.input_reversed and P.n == 4
    assert P.vertices.tolist() == [[0, 0], [2, 0], [2, 2], [0, 2]]
    # canonical edge 0 = (0,0)->(2,0) is input edge 4 = (2,0)->(0,0); canonical edge 1 =
    # (2,0)->(2,2) covers input edges 3 = (2,1)->(2,0) and 2 = (2,2)->(2,1), and maps to the
    # first of them met along the canonical edge, 3
    assert [P.input_index(i) for i in range(4)] == [4, 3, 1, 0]


def test_vertices_read_only_and_input_untouched() -> None:
    w = np.array([[0.0, 0.0], [0.0, 5.0], [6.0, 0.0]])
    before = w.copy()
    P = ft.Polygon(w)
    np.testing.assert_array_equal(w, before)
    assert w.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        P.vertices[0, 0] = 1.0
    with pytest.raises(ValueError, match="read-only"):
        P.edge_lengths[0] = 1.0
    assert not np.shares_memory(P.vertices, w)


def test_any_real_dtype_and_layout() -> None:
    base = np.array([[0, 0], [6, 0], [2, 5]], dtype=np.int32)
    for arr in (base, base.astype(np.float32), base.astype(np.uint8), base.astype(float)):
        assert ft.Polygon(arr).vertices.tolist() == TRI
    fortran = np.asfortranarray(base.astype(float))
    assert ft.Polygon(fortran).vertices.tolist() == TRI
    strided = np.zeros((3, 4))
    strided[:, ::2] = base
    assert ft.Polygon(strided[:, ::2]).vertices.tolist() == TRI
    assert ft.Polygon([(0, 0), (6, 0), (2, 5)]).vertices.tolist() == TRI


def test_polygon_is_not_revalidated() -> None:
    P = ft.Polygon(TRI)
    Q = ft.Polygon(P)
    assert Q == P and Q._core is P._core
    assert ft.geometry.as_polygon(P) is P


def test_edge_lengths_and_diameter() -> None:
    P = ft.Polygon([[0, 0], [3, 0], [3, 4]])
    assert P.edge_lengths.tolist() == [3.0, 4.0, 5.0]
    assert P.diameter == 5.0
    R = ft.Polygon([[0, 0], [4, 0], [4, 4], [2, 1], [0, 4]])  # not convex
    assert not R.is_convex
    brute = max(math.dist(a, b) for a in R.vertices.tolist() for b in R.vertices.tolist())
    assert R.diameter == pytest.approx(brute, rel=1e-15)


def test_repr() -> None:
    assert repr(ft.Polygon(TRI)) == "Polygon([[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]])"
    big = ft.random_convex_polygon(20, seed=1)
    assert re.fullmatch(r"<Polygon n=20, convex, area=[0-9.e+]+>", repr(big))


def test_input_index_out_of_range() -> None:
    P = ft.Polygon(TRI)
    with pytest.raises(errors.InvalidInputError, match="edge index 3 is out of range"):
        P.input_index(3)
    with pytest.raises(errors.InvalidInputError, match="edge index -1 is out of range"):
        P.input_index(-1)
    with pytest.raises(errors.InvalidInputError, match="edge index 5"):
        P.edge(5)


# --------------------------------------------------------------------------- errors (SPEC 2)
def test_too_few_vertices() -> None:
    with pytest.raises(errors.TooFewVerticesError, match="at least 3 vertices, got 2"):
        ft.Polygon([[0, 0], [1, 0]])
    with pytest.raises(errors.TooFewVerticesError, match="got 2"):
        ft.Polygon([[0, 0], [1, 0], [0, 0]])  # closing vertex dropped
    with pytest.raises(errors.TooFewVerticesError, match="got 0"):
        ft.Polygon([])
    with pytest.raises(errors.TooFewVerticesError, match="got 0"):
        ft.Polygon(np.zeros((0, 2)))


@pytest.mark.parametrize(
    ("bad", "text"),
    [(math.nan, "NaN"), (math.inf, "inf"), (-math.inf, "-inf")],
)
def test_non_finite_coordinate(bad: float, text: str) -> None:
    with pytest.raises(
        errors.NonFiniteCoordinateError,
        match=rf"vertex 2 has a non-finite coordinate \(1, {re.escape(text)}\)",
    ):
        ft.Polygon([[0, 0], [1, 0], [1, bad], [0, 1]])


def test_duplicate_vertex() -> None:
    with pytest.raises(errors.DuplicateVertexError, match=r"vertices 1 and 3 are equal: \(1, 0\)"):
        ft.Polygon([[0, 0], [1, 0], [1, 1], [1, 0]])


def test_collinear_vertices() -> None:
    with pytest.raises(
        errors.CollinearVerticesError,
        match=r"vertices 0, 1, 2 are collinear \(vertex 1 at \(1, 0\).*merge_collinear=True",
    ):
        ft.Polygon([[0, 0], [1, 0], [2, 0], [1, 1]])


def test_self_intersection() -> None:
    with pytest.raises(errors.SelfIntersectionError, match="edge 0 and edge 2 intersect or touch"):
        ft.Polygon([[0, 0], [1, 1], [1, 0], [0, 1]])  # bow-tie
    # self-touching: vertex 4 lies on edge 0..1
    with pytest.raises(errors.SelfIntersectionError, match=r"edge \d+ and edge \d+"):
        ft.Polygon([[0, 0], [4, 0], [4, 4], [2, 4], [2, 0.0]])


def test_spike_is_self_touching_even_with_merge() -> None:
    spike = [[0, 0], [4, 0], [2, 0], [2, 3]]  # goes out along an edge and back
    for merge in (False, True):
        with pytest.raises(errors.SelfIntersectionError, match="edge 0 and edge 1"):
            ft.Polygon(spike, merge_collinear=merge)


def test_zero_area() -> None:
    with pytest.raises(errors.ZeroAreaError, match="zero area: all 3 vertices are collinear"):
        ft.Polygon([[0, 0], [1, 1], [2, 2]])


def test_shape_errors_name_the_shape() -> None:
    with pytest.raises(errors.InvalidInputError, match=r"shape \(n, 2\), got shape \(3, 3\)"):
        ft.Polygon(np.zeros((3, 3)))
    with pytest.raises(errors.InvalidInputError, match=r"got shape \(6,\)"):
        ft.Polygon([0, 0, 1, 0, 0, 1])
    with pytest.raises(errors.InvalidInputError, match=r"got shape \(2, 3, 2\)"):
        ft.Polygon(np.zeros((2, 3, 2)))
    with pytest.raises(errors.InvalidInputError, match=r"got shape \(\)"):
        ft.Polygon(3.0)
    with pytest.raises(errors.InvalidInputError, match="ragged"):
        ft.Polygon([[0, 0], [1], [0, 1]])


def test_type_errors() -> None:
    for bad, text in [
        (None, "got None"),
        ([["a", "b"], [1, 2], [3, 4]], "could not convert string to float: 'a'"),
        (np.array([[1j, 0], [1, 0], [0, 1]]), "dtype complex128"),
        (np.array([[True, False], [False, True], [True, True]]), "dtype bool"),
        ("POLYGON ((0 0, 1 0, 0 1, 0 0))", "got a str"),
        ({"x": 1}, "real numbers"),
    ]:
        with pytest.raises(errors.InvalidInputTypeError, match=re.escape(text)):
            ft.Polygon(bad)  # type: ignore[arg-type]
        # also a TypeError and an InvalidInputError
        with pytest.raises(TypeError):
            ft.Polygon(bad)  # type: ignore[arg-type]


def test_extension_constructor_is_the_polygon_constructor() -> None:
    # ft.Polygon(...) runs the extension's constructor: the core class reads nested lists
    # itself and hands what it does not read to the Python conversion (the same typed errors)
    raw = ft._fingertrack.Polygon([[0, 0], [1, 0], [0, 1]])
    assert type(raw) is ft._fingertrack.Polygon and raw.n == 3
    assert ft.Polygon(raw).vertices.tolist() == [[0, 0], [1, 0], [0, 1]]
    with pytest.raises(errors.InvalidInputTypeError, match="dtype <U1"):
        ft._fingertrack.Polygon(np.array([["a", "b"]]))
    with pytest.raises(errors.InvalidInputTypeError, match="could not convert string"):
        ft._fingertrack.Polygon([[0, 0], [1, "a"], [0, 1]])


def test_extension_array_readers_reject_non_arrays() -> None:
    # the Rust layer checks the dtype itself, whatever the Python layer did
    with pytest.raises(errors.InvalidInputTypeError, match="must be a numpy array, got list"):
        ft._fingertrack.analyze_batch([[0, 0], [1, 0], [0, 1]], np.array([0, 3]))  # type: ignore[arg-type]
    with pytest.raises(errors.InvalidInputTypeError, match="dtype <U1"):
        ft._fingertrack.analyze_batch(np.array([["a", "b"]]), np.array([0, 1]))


def test_index_of_error_is_in_caller_numbering_for_clockwise_input() -> None:
    # clockwise square with a straight vertex at caller index 2
    with pytest.raises(errors.CollinearVerticesError, match=r"vertices 1, 2, 3 .*vertex 2"):
        ft.Polygon([[0, 0], [0, 2], [1, 2], [2, 2], [2, 0]])


# --------------------------------------------------------------------------- properties
@given(convex_polygons())
def test_convex_polygons_are_convex_and_ccw_area_exact(coords: np.ndarray) -> None:
    P = ft.Polygon(coords)
    assert P.is_convex
    area2 = exact_area2(coords)
    assert P.input_reversed == (area2 < 0)
    assert P.area == pytest.approx(float(abs(area2)) / 2, rel=1e-12)
    # the canonical order is counter-clockwise: positive exact area
    assert exact_area2(np.asarray(P.vertices)) > 0


@given(simple_polygons())
def test_is_convex_is_exact(coords: np.ndarray) -> None:
    P = ft.Polygon(coords)
    assert P.is_convex == exact_is_convex(coords)
    assert P.area == pytest.approx(float(abs(exact_area2(coords))) / 2, rel=1e-12)


def _transforms(
    coords: np.ndarray, angle: float, shift: tuple[float, float], scale_exp: int, roll: int
) -> dict[str, np.ndarray]:
    c, s = math.cos(angle), math.sin(angle)
    return {
        "rotation": coords @ np.array([[c, s], [-s, c]]),
        "translation": coords + np.array(shift),
        "scaling": coords * 2.0**scale_exp,
        "relabel": np.roll(coords, roll, axis=0),
    }


@given(
    st.one_of(convex_polygons(), simple_polygons(), lattice_convex_polygons(3, 12)),
    st.floats(0, 2 * math.pi),
    st.tuples(st.floats(-100, 100), st.floats(-100, 100)),
    st.integers(-20, 20),
    st.integers(0, 50),
)
def test_invariance_under_similarity_and_relabelling(
    coords: np.ndarray,
    angle: float,
    shift: tuple[float, float],
    scale_exp: int,
    roll: int,
) -> None:
    P = ft.Polygon(coords)
    # lattice polygons have huge coordinates: normalise to a unit box first
    scale = float(np.abs(coords).max())
    unit = coords / scale if scale > 1e3 else coords
    U = ft.Polygon(unit)
    assert U.is_convex == P.is_convex
    for name, moved in _transforms(unit, angle, shift, scale_exp, roll).items():
        Q = ft.Polygon(moved)
        assert Q.is_convex == U.is_convex, name
        assert Q.n == U.n, name
        factor = 4.0**scale_exp if name == "scaling" else 1.0
        assert Q.area == pytest.approx(U.area * factor, rel=1e-9), name
        assert Q.input_reversed == U.input_reversed, name
    # cyclic relabelling is exact: the same vertices in the same cyclic order, the same
    # edges, and input_index follows the relabelling
    R = ft.Polygon(np.roll(coords, roll, axis=0))
    n, k = P.n, roll % P.n
    assert R.area == pytest.approx(P.area, rel=1e-14)
    assert R.is_convex == P.is_convex
    start = P.vertices.tolist().index(R.vertices[0].tolist())
    assert np.array_equal(np.roll(P.vertices, -start, axis=0), R.vertices)
    for i in range(n):
        j = (i + start) % n  # the same edge in P's canonical numbering
        assert (R.input_index(i) - P.input_index(j)) % n == k


@given(triangles())
def test_input_index_maps_to_the_same_segment(t: np.ndarray) -> None:
    P = ft.Polygon(t)
    n = len(t)
    for i in range(n):
        k = P.input_index(i)
        caller_edge = {tuple(t[k]), tuple(t[(k + 1) % n])}
        assert {tuple(p) for p in P.edge(i).tolist()} == caller_edge


@given(acute_triangles())
def test_acute_triangles_are_acute(t: np.ndarray) -> None:
    v = ft.Polygon(t).vertices
    for k in range(3):
        a, b, c = v[k], v[(k + 1) % 3], v[(k + 2) % 3]
        assert np.dot(b - a, c - a) > 0


@given(obtuse_triangles())
def test_obtuse_triangles_have_an_obtuse_angle(t: np.ndarray) -> None:
    v = ft.Polygon(t).vertices
    dots = [np.dot(v[(k + 1) % 3] - v[k], v[(k + 2) % 3] - v[k]) for k in range(3)]
    assert min(dots) < 0


def test_random_convex_polygon() -> None:
    for n in (3, 4, 17, 500):
        P = ft.random_convex_polygon(n, seed=n)
        assert P.n == n and P.is_convex
        v = P.vertices
        assert (v == np.round(v)).all() and v.min() == 0
        assert exact_is_convex(np.asarray(v))
    a = ft.random_convex_polygon(30, seed=5)
    assert a == ft.random_convex_polygon(30, seed=5)
    assert a != ft.random_convex_polygon(30, seed=6)
    with pytest.raises(
        errors.InvalidInputError, match="random_convex_polygon needs at least 3 vertices, got 2"
    ):
        ft.random_convex_polygon(2)
    with pytest.raises(errors.InvalidInputError, match=r"seed must lie in \[0, 2\*\*64\)"):
        ft.random_convex_polygon(10, seed=-1)
    with pytest.raises(errors.InvalidInputTypeError, match="seed must be an int"):
        ft.random_convex_polygon(10, seed=1.5)  # type: ignore[arg-type]
    assert ft.random_convex_polygon(5).n == 5  # a fresh seed
    with pytest.raises(errors.InvalidInputError, match=r"n must be .* got n=100000000000000000000"):
        ft.random_convex_polygon(10**20)
    with pytest.raises(errors.InvalidInputError, match="at most 16777216 vertices"):
        ft.random_convex_polygon(2**30)
    with pytest.raises(errors.InvalidInputTypeError, match="n must be an int"):
        ft.random_convex_polygon(5.0)  # type: ignore[arg-type]


@pytest.mark.parametrize("make", [ft.arc_over_long_edge, ft.pizza_slice])
def test_adversarial_families(make) -> None:  # type: ignore[no-untyped-def]
    for n in (5, 12, 101):
        P = make(n)
        assert P.n == n and P.is_convex
        assert exact_is_convex(np.asarray(P.vertices))


# --------------------------------------------------------------------------- formats
def test_wkt_round_trip() -> None:
    P = ft.Polygon([[0, 0], [6, 0], [2, 5.5]])
    text = P.to_wkt()
    assert text == "POLYGON ((0 0, 6 0, 2 5.5, 0 0))"
    assert ft.Polygon.from_wkt(text) == P
    Q = ft.random_convex_polygon(40, seed=3)
    Q2 = ft.Polygon(Q.vertices / 7.0)  # non-integer floats round-trip exactly
    assert ft.Polygon.from_wkt(Q2.to_wkt()) == Q2
    assert ft.Polygon.from_wkt("polygon((0 0,1 0,0 1))").n == 3
    assert ft.Polygon.from_wkt("POLYGON ((1e0 0, 1 1.5E+1, -.5 0))").n == 3


def test_wkt_errors() -> None:
    with pytest.raises(errors.InvalidInputError, match="expected a WKT POLYGON, got 'POINT"):
        ft.Polygon.from_wkt("POINT (1 2)")
    with pytest.raises(errors.InvalidInputError, match="1 interior ring"):
        ft.Polygon.from_wkt("POLYGON ((0 0, 9 0, 0 9, 0 0), (1 1, 2 1, 1 2, 1 1))")
    with pytest.raises(errors.InvalidInputError, match="only 2-D WKT"):
        ft.Polygon.from_wkt("POLYGON Z ((0 0 0, 1 0 0, 0 1 0, 0 0 0))")
    with pytest.raises(errors.InvalidInputError, match=r"malformed WKT point 1: '1 0 3'"):
        ft.Polygon.from_wkt("POLYGON ((0 0, 1 0 3, 0 1, 0 0))")
    with pytest.raises(errors.InvalidInputError, match="malformed WKT POLYGON"):
        ft.Polygon.from_wkt("POLYGON (0 0, 1 0, 0 1)")
    with pytest.raises(errors.TooFewVerticesError, match="got 0"):
        ft.Polygon.from_wkt("POLYGON EMPTY")
    with pytest.raises(errors.NonFiniteCoordinateError, match="vertex 1"):
        ft.Polygon.from_wkt("POLYGON ((0 0, nan 0, 0 1, 0 0))")
    with pytest.raises(errors.InvalidInputTypeError, match="WKT must be a str"):
        ft.Polygon.from_wkt(b"POLYGON ((0 0, 1 0, 0 1, 0 0))")  # type: ignore[arg-type]


def test_geojson_round_trip_and_errors() -> None:
    P = ft.Polygon([[0, 0], [0, 5], [6, 0]])
    g = P.to_geojson()
    assert g["type"] == "Polygon"
    ring = g["coordinates"][0]
    assert ring[0] == ring[-1] and exact_area2(np.array(ring[:-1])) > 0  # closed, CCW
    assert ft.Polygon.from_geojson(g) == P
    import json

    assert ft.Polygon.from_geojson(json.dumps(g)) == P
    feature = {"type": "Feature", "id": 7, "properties": {}, "geometry": g}
    assert ft.Polygon.from_geojson(feature) == P
    assert P.__geo_interface__ == g
    with pytest.raises(errors.InvalidInputError, match="got type 'Point'"):
        ft.Polygon.from_geojson({"type": "Point", "coordinates": [0, 0]})
    with pytest.raises(errors.InvalidInputError, match="2 interior ring"):
        ft.Polygon.from_geojson({"type": "Polygon", "coordinates": [ring, ring, ring]})
    with pytest.raises(errors.InvalidInputError, match="invalid GeoJSON text"):
        ft.Polygon.from_geojson("{not json")
    with pytest.raises(errors.InvalidInputError, match="Feature has no geometry"):
        ft.Polygon.from_geojson({"type": "Feature", "geometry": None})
    with pytest.raises(errors.InvalidInputError, match=r"got shape \(3, 3\)"):
        ft.Polygon.from_geojson(
            {"type": "Polygon", "coordinates": [[[0, 0, 1], [1, 0, 1], [0, 1, 1]]]}
        )


def test_shapely() -> None:
    shapely = pytest.importorskip("shapely")
    P = ft.Polygon([[0, 0], [0, 5], [6, 0]])
    s = P.to_shapely()
    assert s.area == P.area
    assert ft.Polygon.from_shapely(s) == P
    assert ft.Polygon(s) == P  # via __geo_interface__
    assert ft.Polygon.from_shapely(s.exterior) == P  # a LinearRing
    holed = shapely.Polygon([(0, 0), (9, 0), (0, 9)], [[(1, 1), (2, 1), (1, 2)]])
    with pytest.raises(errors.InvalidInputError, match="1 interior ring"):
        ft.Polygon.from_shapely(holed)
    with pytest.raises(errors.InvalidInputError, match="got type 'MultiPolygon'"):
        ft.Polygon.from_shapely(shapely.MultiPolygon([s]))
    with pytest.raises(errors.InvalidInputTypeError, match="expected a shapely geometry"):
        ft.Polygon.from_shapely([[0, 0], [1, 0], [0, 1]])
    # shapely's own validity agrees on a bow-tie
    bow = [[0, 0], [1, 1], [1, 0], [0, 1]]
    assert not shapely.Polygon(bow).is_valid
    with pytest.raises(errors.SelfIntersectionError):
        ft.Polygon(shapely.Polygon(bow))


def test_golden_vectors_polygons(vectors: dict) -> None:
    tv4 = ft.Polygon(vectors["TV4_hexagon_integer"]["vertices_ccw"])
    assert not tv4.input_reversed and tv4.is_convex and tv4.n == 6
    np.testing.assert_allclose(
        tv4.edge_lengths, vectors["TV4_hexagon_integer"]["edge_lengths"], rtol=1e-12
    )
    tv4d = ft.Polygon(vectors["TV4_hexagon"]["vertices_ccw"])
    np.testing.assert_allclose(
        tv4d.edge_lengths, vectors["TV4_hexagon"]["edge_lengths"], rtol=1e-12
    )
    tv1 = vectors["TV1_triangle"]
    T = ft.Polygon([tv1["A"], tv1["B"], tv1["C"]])
    assert T.is_convex and T.area == 15.0
    tv5 = ft.Polygon(vectors["TV5_prop32_counterexample"]["vertices"])
    assert tv5.is_convex and tv5.n == 4
