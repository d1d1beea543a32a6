"""The reliability matrix of docs/reliability.md: one test per class of bad or degenerate input.

Each test either checks a typed error whose message names the offending index or value, or
an exact answer for a degenerate-but-valid input. Known bugs are kept as strict xfails (the
reason gives the minimal input), so that the fix flips them and CI says so.
"""

from __future__ import annotations

from fractions import Fraction as Q

import numpy as np
import pytest

import fingertrack as ft
from fingertrack import errors as fe

SQUARE = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]]
TRIANGLE = [[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]
# a non-symmetric convex pentagon with strict pairs and a certified cycle at scale 1
PENTAGON = [[0.0, 0.0], [7.0, 0.0], [9.0, 4.0], [4.0, 8.0], [-1.0, 5.0]]


def _summary(coords):
    """Verdict, strict pairs, literal pairs and convexity: the combinatorial answer."""
    P = ft.Polygon(coords)
    a = ft.analyze(P)
    cyc = None if a.cycle is None else tuple(a.cycle.edges)
    return (
        P.is_convex,
        a.verdict,
        cyc,
        sorted(ft.pairing_graph(P).edges()),
        sorted(ft.pairing_graph(P, rule="literal").edges()),
    )


# 1. clockwise input ----------------------------------------------------------------------
def test_clockwise_is_reversed_exactly() -> None:
    w = SQUARE[::-1]  # (0,4), (4,4), (4,0), (0,0): clockwise
    P = ft.Polygon(w)
    assert P.input_reversed
    # v_i = w_{(n - i) mod n}
    assert P.vertices.tolist() == [w[(4 - i) % 4] for i in range(4)]
    assert [P.input_index(i) for i in range(4)] == [(4 - 1 - i) % 4 for i in range(4)]
    assert P.area == 16.0
    assert not ft.Polygon(SQUARE).input_reversed


# 2. closing vertex repeated ----------------------------------------------------------------
def test_closing_vertex_is_dropped() -> None:
    P = ft.Polygon([*SQUARE, SQUARE[0]])
    assert P.n == 4
    assert P.vertices.tolist() == SQUARE
    # a closing vertex that leaves only two distinct vertices
    with pytest.raises(fe.TooFewVerticesError, match="got 2"):
        ft.Polygon([[0, 0], [1, 0], [0, 0]])


# 3. duplicate vertices ---------------------------------------------------------------------
def test_duplicate_vertices_are_named() -> None:
    with pytest.raises(fe.DuplicateVertexError, match=r"vertices 1 and 3 are equal: \(4, 0\)"):
        ft.Polygon([[0, 0], [4, 0], [4, 4], [4, 0], [0, 4]])
    with pytest.raises(fe.DuplicateVertexError, match=r"vertices 2 and 3 are equal: \(4, 4\)"):
        ft.Polygon([[0, 0], [4, 0], [4, 4], [4, 4], [0, 4]])
    assert issubclass(fe.DuplicateVertexError, ValueError)


# 4. collinear triple -----------------------------------------------------------------------
def test_collinear_triple_is_named_and_mergeable() -> None:
    v = [[0, 0], [2, 0], [4, 0], [4, 4], [0, 4]]
    with pytest.raises(fe.CollinearVerticesError, match=r"vertex 1 at \(2, 0\)"):
        ft.Polygon(v)
    P = ft.Polygon(v, merge_collinear=True)
    assert P.vertices.tolist() == SQUARE


# 5. fewer than 3 points --------------------------------------------------------------------
@pytest.mark.parametrize("k", [0, 1, 2])
def test_fewer_than_three_vertices(k: int) -> None:
    with pytest.raises(fe.TooFewVerticesError, match=f"got {k}"):
        ft.Polygon(np.array(SQUARE[:k], dtype=float).reshape(k, 2))


# 6. all collinear --------------------------------------------------------------------------
@pytest.mark.parametrize(
    "v", [[[0, 0], [1, 1], [2, 2], [3, 3]], [[0, 0], [2, 2], [1, 1]], [[0, 0], [5, 0], [1, 0]]]
)
def test_all_collinear_is_zero_area(v) -> None:
    with pytest.raises(fe.ZeroAreaError, match=f"all {len(v)} vertices are collinear"):
        ft.Polygon(v)


# 7. bow-tie and touching self-intersection ----------------------------------------------------
def test_bow_tie_is_self_intersecting() -> None:
    with pytest.raises(fe.SelfIntersectionError, match="edge 0 and edge 2"):
        ft.Polygon([[0, 0], [2, 2], [2, 0], [0, 2]])


def test_vertex_touching_an_edge_is_self_intersecting() -> None:
    # vertex 3 = (2, 0) lies exactly on edge 0 from (0, 0) to (4, 0)
    with pytest.raises(fe.SelfIntersectionError, match="edge 0 and edge 2"):
        ft.Polygon([[0, 0], [4, 0], [4, 4], [2, 0], [0, 4]])
    # moved up by one ulp it is a simple (non-convex) polygon
    P = ft.Polygon([[0, 0], [4, 0], [4, 4], [2, 5e-324], [0, 4]])
    assert P.n == 5 and not P.is_convex


# 8. NaN and inf ----------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("bad", "text"), [(float("nan"), "NaN"), (float("inf"), "inf"), (float("-inf"), "-inf")]
)
def test_non_finite_coordinate_is_named(bad: float, text: str) -> None:
    with pytest.raises(fe.NonFiniteCoordinateError, match=rf"vertex 2 .*\(4, {text}\)"):
        ft.Polygon([[0, 0], [4, 0], [4, bad]])


def test_non_finite_in_grip_and_angles_is_named() -> None:
    P = ft.Polygon(TRIANGLE)
    with pytest.raises(fe.InvalidGripError, match=r"\(NaN, 0\) is not finite"):
        ft.Grip(P, fixed=[(0, (float("nan"), 0)), (1, (4, 2.5))], tracker=2)
    g = ft.Grip(P, fixed=[(0, (3, 0)), (1, (4, 2.5))], tracker=2)
    with pytest.raises(fe.InvalidInputError, match="finite, got NaN"):
        g.pose(float("nan"))
    with pytest.raises(fe.InvalidInputError, match="finite, got inf"):
        g.contacts(float("inf"))
    with pytest.raises(fe.InvalidInputError, match=r"\(NaN, 0\) is not finite"):
        g.sense((float("nan"), 0))


# 9. scales by powers of two ------------------------------------------------------------------
@pytest.mark.parametrize("k", [-500, -300, -100, -20, 20, 100, 300, 500])
@pytest.mark.parametrize("coords", [TRIANGLE, PENTAGON, SQUARE], ids=["tri", "pent", "sq"])
def test_power_of_two_scale_keeps_the_answer(coords, k: int) -> None:
    s = 2.0**k
    assert _summary(np.array(coords) * s) == _summary(coords)


@pytest.mark.parametrize(
    "s",
    [2.0**-540, 2.0**-1000, 1e-300, 5e-324, 2.0**900, 2.0**1000, 1e300],
    ids=["2^-540", "2^-1000", "1e-300", "5e-324", "2^900", "2^1000", "1e300"],
)
def test_extreme_scale_polygon_is_valid(s: float) -> None:
    """Validation is exact at every scale (SPEC 8): the triangle stays a valid CCW convex
    triangle from subnormal to 1e300 coordinates (fixed in 03a0fb4; was ZeroAreaError /
    SelfIntersectionError)."""
    P = ft.Polygon(np.array(TRIANGLE) * s)
    assert P.n == 3 and P.is_convex and not P.input_reversed


@pytest.mark.parametrize(
    "s", [2.0**-540, 2.0**-1000, 2.0**900, 2.0**1000], ids=["2^-540", "2^-1000", "2^900", "2^1000"]
)
def test_extreme_power_of_two_scale_keeps_the_answer(s: float) -> None:
    """Far from scale 1 the analysis runs on an exactly rescaled copy (a power of two):
    the same answer, and the metric outputs are those of scale 1 times s."""
    assert _summary(np.array(TRIANGLE) * s) == _summary(TRIANGLE)
    one, far = ft.analyze(TRIANGLE), ft.analyze(np.array(TRIANGLE) * s)
    assert far.cycle.slack == pytest.approx(one.cycle.slack, rel=1e-12)
    np.testing.assert_allclose(far.cycle.landing_distances / s, one.cycle.landing_distances)
    t1, tf = ft.pairing_table(TRIANGLE), ft.pairing_table(np.array(TRIANGLE) * s)
    np.testing.assert_allclose(tf.theta, t1.theta, rtol=1e-12)
    np.testing.assert_allclose(tf.rho_interval / s, t1.rho_interval, rtol=1e-12)


def test_area_overflow_is_inf_not_nan() -> None:
    """At 2**500 every decision works; the area 15 * 2**1000 is still finite, its square is
    not: metric outputs overflow to inf, never to NaN."""
    P = ft.Polygon(np.array(TRIANGLE) * 2.0**500)
    assert P.area == 15.0 * 2.0**1000
    assert np.isfinite(P.edge_lengths).all()


# 10. exact perpendicular edges ---------------------------------------------------------------
def test_right_angles_are_not_strict_pairs() -> None:
    """theta exactly pi/2 is not a strict pair (SPEC 5): the square has none and cannot
    rotate; the literal rule keeps adjacent and facing edges."""
    assert sorted(ft.pairing_graph(SQUARE).edges()) == []
    assert sorted(ft.pairing_graph(SQUARE, rule="literal").edges()) == [
        (0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)
    ]  # fmt: skip
    a = ft.analyze(SQUARE)
    assert (a.verdict, a.reason) == ("not_rotatable", "no_strict_pairs")
    # a right triangle: never an endless robust run (SPEC 9)
    assert ft.find_robust_cycle([[0, 0], [3, 0], [0, 4]]) is None


# 11. exact parallel edges --------------------------------------------------------------------
def test_parallel_edges_are_excluded_by_restricted() -> None:
    trap = [[0, 0], [8, 0], [6, 4], [2, 4]]  # edges 0 and 2 are parallel and face each other
    assert (0, 2) in ft.pairing_graph(trap, rule="literal").edges()
    assert (0, 2) not in ft.pairing_graph(trap, rule="literal", restricted=True).edges()
    assert (0, 2) not in ft.pairing_graph(trap).edges()  # strict: never parallel
    assert sorted(ft.pairing_graph(trap).edges()) == [(0, 1), (0, 3), (1, 3)]


# 12. a finger exactly at a vertex --------------------------------------------------------------
def test_finger_exactly_at_a_vertex() -> None:
    """Contact (6, 0) is vertex 1, on edge 0 as given; the grip centre is the exact
    intersection of the normals x = 6 and (5.2, 1) + s (5, 4): (6, 1.64)."""
    P = ft.Polygon(TRIANGLE)
    g = ft.Grip(P, fixed=[(0, (6, 0)), (1, (5.2, 1))], tracker=2)
    # exact centre from the floats given
    fx, fy = Q(5.2), Q(1)
    s = (Q(6) - fx) / 5
    exact = (Q(6), fy + 4 * s)
    assert tuple(g.centre) == (float(exact[0]), float(exact[1]))
    assert g.contacts(0.0)[0].tolist() == [6.0, 0.0]
    assert g.apex.tolist() == [6.0, 0.0]
    lim = g.limits()
    assert lim["cw"] == 0.0 and lim["ccw"] > 0.0


# 13. a contact off its edge ------------------------------------------------------------------
def test_contact_off_its_edge_is_named() -> None:
    P = ft.Polygon(TRIANGLE)
    with pytest.raises(fe.InvalidGripError, match=r"\(7, 0\) is off edge 0"):
        ft.Grip(P, fixed=[(0, (7, 0)), (1, (4, 2.5))], tracker=2)
    with pytest.raises(fe.InvalidGripError, match=r"\(3, 0.5\) is off edge 0"):
        ft.Grip(P, fixed=[(0, (3, 0.5)), (1, (4, 2.5))], tracker=2)
    with pytest.raises(fe.InvalidGripError, match="lies off tracker edge 2"):
        ft.Grip(P, fixed=[(0, (6, 0)), (1, (4, 2.5))], tracker=2)
    with pytest.raises(fe.InvalidGripError, match="edge 5 is out of range"):
        ft.Grip(P, fixed=[(5, (3, 0)), (1, (4, 2.5))], tracker=2)
    with pytest.raises(fe.InvalidGripError, match="tracker edge 1 is also a fixed edge"):
        ft.Grip(P, fixed=[(0, (3, 0)), (1, (4, 2.5))], tracker=1)
    with pytest.raises(fe.InvalidGripError, match="same edge 0"):
        ft.Grip(P, fixed=[(0, (3, 0)), (0, (4, 0))], tracker=2)


# 14. parallel fixed edges ----------------------------------------------------------------------
def test_parallel_fixed_edges_have_no_grip() -> None:
    with pytest.raises(fe.InvalidGripError, match="fixed edges 0 and 2 are parallel"):
        ft.Grip(ft.Polygon(SQUARE), fixed=[(0, (2, 0)), (2, (2, 4))], tracker=1)


# 15. wrong array shape, dtype, non-contiguous and read-only arrays ---------------------------
@pytest.mark.parametrize(
    ("arr", "text"),
    [(np.zeros((4, 3)), r"got shape \(4, 3\)"), (np.zeros(8), r"got shape \(8,\)")],
)
def test_wrong_shape_is_named(arr, text: str) -> None:
    with pytest.raises(fe.InvalidInputError, match=text):
        ft.Polygon(arr)


def test_ragged_input() -> None:
    with pytest.raises(fe.InvalidInputError, match="ragged"):
        ft.Polygon([[0, 0], [1], [0, 1]])


@pytest.mark.parametrize("dtype", [object, complex, bool])
def test_wrong_dtype_is_a_type_error(dtype) -> None:
    arr = np.array([[0, 0], [1, 0], [0, 1]], dtype=dtype)
    with pytest.raises(fe.InvalidInputTypeError, match=f"dtype {np.dtype(dtype).name}"):
        ft.Polygon(arr)
    with pytest.raises(TypeError):
        ft.Polygon(arr)


def test_strings_and_none_are_type_errors() -> None:
    with pytest.raises(fe.InvalidInputTypeError, match="'a'"):
        ft.Polygon([["a", "b"], [1, 0], [0, 1]])
    with pytest.raises(fe.InvalidInputTypeError, match="got None"):
        ft.Polygon(None)
    with pytest.raises(fe.InvalidInputTypeError, match="from_wkt"):
        ft.Polygon("POLYGON((0 0, 1 0, 0 1, 0 0))")


@pytest.mark.parametrize("dtype", [np.int32, np.int64, np.float32, np.float64])
def test_numeric_dtypes_are_accepted(dtype) -> None:
    P = ft.Polygon(np.array(SQUARE, dtype=dtype))
    assert P.vertices.dtype == np.float64 and P.vertices.tolist() == SQUARE


def test_non_contiguous_fortran_and_read_only_inputs() -> None:
    wide = np.array([[x, y, 99.0] for x, y in SQUARE])
    views = {
        "strided": wide[:, :2],
        "fortran": np.asfortranarray(np.array(SQUARE)),
        "reversed-rows": np.array(SQUARE[::-1])[::-1],
    }
    ro = np.array(SQUARE)
    ro.setflags(write=False)
    views["read-only"] = ro
    for name, arr in views.items():
        before = arr.copy()
        P = ft.Polygon(arr)
        assert P.vertices.tolist() == SQUARE, name
        assert np.array_equal(arr, before), name
        assert _summary(arr) == _summary(SQUARE), name
    # outputs are read-only views: a caller cannot corrupt the polygon
    P = ft.Polygon(SQUARE)
    assert not P.vertices.flags.writeable
    with pytest.raises(ValueError):
        P.vertices[0, 0] = 1.0


# 16. the batch engine: empty batch, bad offsets, bad rings -----------------------------------
def test_empty_batch() -> None:
    r = ft.analyze_batch(np.zeros((0, 2)), np.array([0]))
    assert len(r) == 0 and r.to_list() == [] and r.errors == []
    assert r.cycle_offsets.tolist() == [0]


def test_batch_bad_offsets_are_named() -> None:
    with pytest.raises(fe.InvalidInputError, match="at least one entry"):
        ft.analyze_batch(np.zeros((0, 2)), np.array([], dtype=np.int64))
    with pytest.raises(fe.InvalidInputError, match=r"offsets\[-1\] = 5 exceeds the 3"):
        ft.analyze_batch(np.zeros((3, 2)), np.array([0, 5]))
    with pytest.raises(fe.InvalidInputError, match=r"offsets\[2\] = 2 < offsets\[1\] = 3"):
        ft.analyze_batch(np.zeros((3, 2)), np.array([0, 3, 2]))


def test_batch_bad_ring_is_a_row_not_an_exception() -> None:
    coords = np.array([*SQUARE, [0, 0], [1, 0], [2, 0], *TRIANGLE], dtype=float)
    before = coords.copy()
    r = ft.analyze_batch(coords, np.array([0, 4, 7, 10]))
    assert np.array_equal(coords, before)
    assert r.verdict.tolist() == [0, 255, 1]
    assert r.error_code.tolist() == [0, fe.ZeroAreaError.code, 0]
    assert [(row, name) for row, name, _ in r.errors] == [(1, "ZeroAreaError")]
    assert r.to_list()[2]["verdict"] == ft.analyze(TRIANGLE).verdict


# 17. other arguments: options, counts, seeds, directions ---------------------------------------
def test_bad_options_are_named() -> None:
    P = ft.Polygon(TRIANGLE)
    with pytest.raises(fe.InvalidInputError, match="got 'x'"):
        ft.pairing_graph(P, rule="x")
    with pytest.raises(fe.InvalidInputError, match="got 'x'"):
        ft.pairing_graph(P, method="x")
    with pytest.raises(fe.NotConvexError, match="binary_search"):
        ft.pairing_graph([[0, 0], [4, 0], [2, 1], [4, 4], [0, 4]], method="binary_search")
    for m in (0, -1, 65):
        with pytest.raises(fe.InvalidInputError, match=rf"\[1, 64\], got {m}"):
            ft.find_robust_cycles(P, max_length=m)
    with pytest.raises(fe.InvalidInputTypeError, match="got float"):
        ft.find_robust_cycles(P, max_length=2.5)
    with pytest.raises(fe.InvalidInputError, match="got -1"):
        ft.analyze(P, budget=-1)
    assert ft.analyze(P, budget=0).verdict == "unknown"
    g = ft.Grip(P, fixed=[(0, (3, 0)), (1, (4, 2.5))], tracker=2)
    with pytest.raises(fe.InvalidInputError, match="got 'up'"):
        g.block_angle("up")
    with pytest.raises(fe.InvalidInputError, match=r"\(10, 10\) is on no edge"):
        g.sense((10, 10))
    with pytest.raises(fe.InvalidInputError, match="at least 3 vertices, got 2"):
        ft.random_convex_polygon(2)
    with pytest.raises(fe.InvalidInputError, match="got -1"):
        ft.random_convex_polygon(5, seed=-1)
    with pytest.raises(fe.InvalidInputTypeError, match="got bool"):
        ft.random_convex_polygon(True)


def test_grip_non_numeric_point_is_a_type_error() -> None:
    """Fixed (was a plain ValueError from float('a') in grip._point)."""
    with pytest.raises(fe.InvalidInputTypeError, match=r"fixed\[0\]"):
        ft.Grip(ft.Polygon(TRIANGLE), fixed=[(0, ("a", 0)), (1, (4, 2.5))], tracker=2)


def test_random_convex_polygon_huge_n_is_typed() -> None:
    """Fixed in 527d81f (was OverflowError)."""
    with pytest.raises(fe.InvalidInputError, match="n"):
        ft.random_convex_polygon(10**20)
