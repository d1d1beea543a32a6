"""Audit of SPEC 2 (canonical order) and SPEC 4 (exits, shadows, extended shadow polygon)
against an independent exact reference (tests/test_audit_ref.py).

The reference finds the first exit of each normal ray from the *closed* polygon by brute
force over every edge in ``fractions.Fraction`` arithmetic (candidate crossings, then an
exact point-in-closed-polygon test between consecutive candidates), so it needs no
convexity, and it checks the shadow of a non-convex polygon by its exact area, the integral
of the exit function ``s*`` over the edge. Inputs the existing tests do not use: non-convex
lattice polygons (many exits land exactly on vertices, normals graze reflex vertices or run
along edges, right angles at reflex vertices), plus hand-made corner cases.
"""

from __future__ import annotations

import math
from importlib import import_module
from typing import Any

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import fingertrack as ft
from fingertrack.testing import convex_polygons, lattice_convex_polygons, simple_polygons

ref = import_module("fingertrack_audit_ref")  # tests/test_audit_ref.py, see conftest.py


lattice_star_polygons = ref.lattice_star_polygons


def shoelace(a: np.ndarray) -> float:
    x, y = a[:, 0], a[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def check_exits_and_shadows(coords: Any, areas: bool = True) -> None:
    P = ft.Polygon(coords)
    v = ref.canonical(coords)
    assert [(float(a), float(b)) for a, b in v] == [tuple(p) for p in P.vertices.tolist()]
    scale = P.diameter
    shadows = ft.edge_shadows(P)
    assert [s.edge for s in shadows] == list(range(P.n))
    for s in shadows:
        for ex, right in ((s.exit_left, False), (s.exit_right, True)):
            pt, sv = ref.endpoint_exit(v, s.edge, right)
            k, at_vertex = ref.exit_edge_halfopen(v, pt)
            assert (ex.edge, ex.at_vertex) == (k, at_vertex), (s.edge, right, ex)
            assert ex.point[0] == pytest.approx(float(pt[0]), abs=1e-12 * scale)
            assert ex.point[1] == pytest.approx(float(pt[1]), abs=1e-12 * scale)
            d = ref.sub(v[(s.edge + 1) % P.n], v[s.edge])
            length = math.hypot(float(d[0]), float(d[1]))
            assert ex.distance == pytest.approx(float(sv) * length, abs=1e-12 * scale)
            if at_vertex is not None:
                assert ex.point == (float(v[at_vertex][0]), float(v[at_vertex][1]))
        if areas:
            exact = float(ref.shadow_area(v, s.edge))
            got = abs(shoelace(s.vertices)) if len(s.vertices) >= 3 else 0.0
            assert got == pytest.approx(exact, rel=1e-9, abs=1e-12 * scale * scale)


@settings(max_examples=120, deadline=None)
@given(lattice_star_polygons())
def test_exits_and_shadow_areas_exact_on_nonconvex_lattice_polygons(coords: list) -> None:
    check_exits_and_shadows(coords)


@settings(max_examples=40, deadline=None)
@given(simple_polygons(4, 12))
def test_exits_exact_on_float_simple_polygons(coords: np.ndarray) -> None:
    check_exits_and_shadows(coords, areas=False)


@settings(max_examples=40, deadline=None)
@given(lattice_star_polygons(), st.sampled_from(["bvh", "scan"]))
def test_general_exit_methods_equal_the_exact_reference(coords: list, method: str) -> None:
    P = ft.Polygon(coords)
    v = ref.canonical(coords)
    for s in ft.edge_shadows(P, method):  # type: ignore[arg-type]
        for ex, right in ((s.exit_left, False), (s.exit_right, True)):
            pt, _ = ref.endpoint_exit(v, s.edge, right)
            assert (ex.edge, ex.at_vertex) == ref.exit_edge_halfopen(v, pt)


@pytest.mark.parametrize(
    "coords",
    [
        # SPEC 5: exits exactly at a vertex (e0-e2 touch only at endpoints)
        [(0, 0), (1, 0), (2, 1), (1, 3)],
        # right angles at convex vertices (the exit is the vertex) and a reflex right angle
        [(0, 0), (4, 0), (4, 1), (2, 1), (2, 3), (0, 3)],
        # a normal from v_1 runs along edge (2,1)-(2,3) and grazes the reflex vertex
        [(0, 0), (2, 0), (2, 1), (3, 1), (3, 3), (0, 3)],
        # comb: normals graze reflex vertices exactly
        [
            (0, 0),
            (6, 0),
            (6, 4),
            (5, 4),
            (5, 1),
            (4, 1),
            (4, 4),
            (2, 4),
            (2, 1),
            (1, 1),
            (1, 4),
            (0, 4),
        ],
        # clockwise input with a closing vertex and an integer dtype
        np.array([(0, 0), (0, 3), (1, 3), (1, 1), (3, 1), (3, 0), (0, 0)], dtype=np.int32),
        # a triangle at a tiny and at a huge scale
        [(0.0, 0.0), (3e-300, 0.0), (1e-300, 2e-300)],
        [(0.0, 0.0), (3e300, 0.0), (1e300, 2e300)],
    ],
)
def test_exit_corner_cases(coords: Any) -> None:
    huge = isinstance(coords, list) and abs(coords[1][0]) > 1e100
    check_exits_and_shadows(coords, areas=not huge)


def _ref_extended(v: list) -> tuple[list, list, list]:
    """SPEC 4's extended shadow polygon from the exact exits: insert every exit, merge
    exact duplicates and exits at vertices, sort along each edge, start from v_0."""
    n = len(v)
    pts = {ref.endpoint_exit(v, i, right)[0] for i in range(n) for right in (False, True)}
    out, orig, par = [], [], []
    for k in range(n):
        a, b = v[k], v[(k + 1) % n]
        d = ref.sub(b, a)
        D = ref.dot(d, d)
        out.append(a)
        orig.append(k)
        par.append(k)
        ts = sorted(
            {
                ref.dot(ref.sub(p, a), d) / D
                for p in pts
                if p not in (a, b) and ref.on_segment(p, a, b)
            }
        )
        for t in ts:
            out.append(ref.add(a, ref.mul(t, d)))
            orig.append(-1)
            par.append(k)
    return out, orig, par


def check_extended(coords: Any) -> None:
    P = ft.Polygon(coords)
    v = ref.canonical(coords)
    X = ft.extended_shadow_polygon(P)
    out, orig, par = _ref_extended(v)
    assert len(X.vertices) == len(out) <= 3 * P.n
    assert X.original.tolist() == orig
    assert X.parent_edge.tolist() == par
    assert X.inserted.tolist() == [o < 0 for o in orig]
    ref_xy = np.array([[float(a), float(b)] for a, b in out])
    assert np.abs(ref_xy - X.vertices).max() <= 1e-12 * P.diameter
    m = len(out)
    flags = [
        any(
            out[k] != out[kk] and tuple(map(float, out[k])) == tuple(map(float, out[kk]))
            for kk in ((k - 1) % m, (k + 1) % m)
        )
        for k in range(m)
    ]
    assert X.flagged.tolist() == flags


@settings(max_examples=80, deadline=None)
@given(lattice_star_polygons())
def test_extended_shadow_polygon_exact_on_nonconvex_lattice_polygons(coords: list) -> None:
    check_extended(coords)


@settings(max_examples=30, deadline=None)
@given(convex_polygons(3, 12))
def test_extended_shadow_polygon_exact_on_float_convex_polygons(coords: np.ndarray) -> None:
    check_extended(coords)


def test_extended_shadow_polygon_merges_coincident_exits() -> None:
    # a rectangle with a symmetric roof: exits of the normals at v_1 and v_2 (right angles)
    # are the vertices themselves, the two base normals exit at the roof's vertices exactly
    coords = [(0, 0), (2, 0), (2, 1), (1, 2), (0, 1)]
    check_extended(coords)
    X = ft.extended_shadow_polygon(coords)
    # the normal at v_0=(0,0) of e0 runs to (0,1) = v_4 (a vertex: merged, no insertion)
    assert not X.inserted[X.original == 4].any()


def test_extended_shadow_polygon_flags_distinct_exits_that_round_together() -> None:
    """SPEC 4: distinct points that round to the same f64 are kept and flagged. The normals
    of e0 at (1, 0) and of e1 (rising by 2^-60) at the same vertex exit the top edge at
    x = 1 and x = 1 - 2^-60; the normal of e1 at (2, 2^-60) exits at 2 - 2^-60(1 - 2^-60),
    next to the vertex (2, 1): both pairs are one float apart from nothing."""
    e = 2.0**-60
    P = [(0, 0), (1, 0), (2, e), (2, 1), (0, 1)]
    check_extended(P)
    X = ft.extended_shadow_polygon(P)
    assert len(X.vertices) == 9
    assert X.flagged.tolist() == [False, False, False, True, True, True, True, False, False]
    check_exits_and_shadows(P)


def _convex_outline(v: list, i: int) -> list:
    """SPEC 4 for convex polygons: e_i, the normal at v_{i+1} up to v_i^R, the boundary
    chain between the exits, the exit v_i^L back down to v_i (exact points; exact
    duplicates merged)."""
    n = len(v)
    exit_l, _ = ref.endpoint_exit(v, i, False)
    exit_r, _ = ref.endpoint_exit(v, i, True)

    def pos(p: Any) -> tuple:
        k, _ = ref.exit_edge_halfopen(v, p)
        a, b = v[k], v[(k + 1) % n]
        d = ref.sub(b, a)
        return ((k - (i + 1)) % n, ref.dot(ref.sub(p, a), d) / ref.dot(d, d))

    lo, hi = pos(exit_r), pos(exit_l)
    assert lo <= hi
    between = [v[k] for k in range(n) if lo < ((k - (i + 1)) % n, 0) < hi]
    between.sort(key=lambda p: (v.index(p) - (i + 1)) % n)
    out: list = []
    for p in [v[i], v[(i + 1) % n], exit_r, *between, exit_l]:
        if not out or out[-1] != p:
            out.append(p)
    if len(out) > 1 and out[-1] == out[0]:
        out.pop()
    return out


@settings(max_examples=60, deadline=None)
@given(st.one_of(convex_polygons(3, 12), lattice_convex_polygons(3, 12)))
def test_convex_shadow_outlines_exactly(coords: Any) -> None:
    P = ft.Polygon(coords)
    assume(P.is_convex)
    v = ref.canonical(coords)
    tol = 1e-12 * P.diameter

    def squeeze(pts: np.ndarray) -> np.ndarray:
        # an exit within rounding of a vertex (the regular octagon's exits land 1e-16 past
        # a vertex) is one outline vertex in f64: merge points closer than the tolerance
        out = [p for k, p in enumerate(pts) if k == 0 or np.abs(p - pts[k - 1]).max() > tol]
        if len(out) > 1 and np.abs(out[-1] - out[0]).max() <= tol:
            out.pop()
        return np.array(out)

    for s in ft.edge_shadows(P):
        exp = squeeze(np.array([[float(a), float(b)] for a, b in _convex_outline(v, s.edge)]))
        got = squeeze(np.asarray(s.vertices))
        assert got.shape == exp.shape, (s.edge, s.vertices.tolist(), exp.tolist())
        assert np.abs(got - exp).max() <= tol


@settings(max_examples=40, deadline=None)
@given(lattice_star_polygons(5, 10), st.integers(0, 2**32))
def test_nonconvex_shadow_outline_is_the_exit_function_region(coords: list, seed: int) -> None:
    """The outline of a non-convex shadow is a valid polygon holding x + s n for
    0 < s < s*(x) and not x + s n for s > s*(x) (each point of the band has one foot x,
    so beyond the first exit is outside the shadow even where the ray re-enters)."""
    import random
    from fractions import Fraction

    shapely = pytest.importorskip("shapely")
    rnd = random.Random(seed)

    P = ft.Polygon(coords)
    v = ref.canonical(coords)
    n = len(v)
    for s in ft.edge_shadows(P):
        poly = shapely.Polygon(s.vertices)
        assert poly.is_valid, (s.edge, s.vertices.tolist())
        a, b = v[s.edge], v[(s.edge + 1) % n]
        d = ref.sub(b, a)
        nrm = ref.perp(d)
        for _ in range(4):
            o = ref.add(a, ref.mul(Fraction(rnd.random()), d))
            if any(ref.det(ref.sub(w, o), nrm) == 0 for w in v):
                continue  # the ray's line meets a vertex: a point may lie on the outline
            sv = ref.first_exit(v, o, nrm)
            if sv == 0:
                continue
            for f, inside in (
                (Fraction(1, 2), True),
                (Fraction(49, 50), True),
                (Fraction(51, 50), False),
                (Fraction(3, 2), False),
            ):
                p = ref.add(o, ref.mul(sv * f, nrm))
                pt = shapely.Point(float(p[0]), float(p[1]))
                assert poly.covers(pt) if inside else not poly.contains(pt), (s.edge, f)


@pytest.mark.parametrize("X", [4.0, 4e-200, 4e100, 3.0000000001])
@pytest.mark.parametrize("k", [-3, -1, 0, 1, 3])
def test_exit_at_a_vertex_and_one_ulp_beside_it(X: float, k: int) -> None:
    """The normal at v_1 = (X, 0) runs straight up to v_3 = (x, 3X/4); x is X moved by k
    ulps, so the exit is exactly the vertex (k = 0) or lands on e_2 / e_3 next to it:
    `edge` and `at_vertex` must be the exact answer on the input floats."""
    x = X
    for _ in range(abs(k)):
        x = math.nextafter(x, math.inf if k > 0 else -math.inf)
    s = X / 4
    pts = [(0.0, 0.0), (X, 0.0), (X + s, 2 * s), (x, 3 * s), (0.0, 3 * s)]
    check_exits_and_shadows(pts, areas=False)
    ex = ft.edge_shadows(pts)[0].exit_right
    assert (ex.at_vertex == 3) == (k == 0)
