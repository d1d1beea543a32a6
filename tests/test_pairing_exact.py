"""Pairability against a plain exact-rational reference (Python ``fractions``).

The reference below is written straight from the definitions of SPEC 5, with no shortcut
shared with the Rust implementation: the apex is computed as a rational point, the wedge
rays are found by testing the other edge's inner half-plane, the ranges [a, b] are apex
distances (compared through their squares) and ``max(a) <= min(b) cos(theta)`` is squared.
"""

from __future__ import annotations

import json
import math
from fractions import Fraction as Q
from itertools import combinations
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fingertrack as ft

FIXTURES = Path(__file__).parent / "fixtures"


@pytest.fixture(scope="module")
def vectors():
    return json.loads((FIXTURES / "test_vectors.json").read_text())


def _edges(verts):
    n = len(verts)
    return [(verts[i], verts[(i + 1) % n]) for i in range(n)]


def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1])


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1]


def _det(a, b):
    return a[0] * b[1] - a[1] * b[0]


def ref_literal(verts, i, j):
    """Def 3.3 by orthogonal projection, in exact rationals."""
    (a, b), (c, d) = _edges(verts)[i], _edges(verts)[j]
    di, dj = _sub(b, a), _sub(d, c)
    if _det(di, dj) == 0 and _dot(di, dj) >= 0:
        return False

    def meets(p0, p1, q0, q1):
        dd = _sub(p1, p0)
        ts = [_dot(_sub(q, p0), dd) for q in (q0, q1)]
        return max(ts) >= 0 and min(ts) <= _dot(dd, dd)

    return meets(a, b, c, d) and meets(c, d, a, b)


def ref_strict(verts, i, j):
    """The strict rule of SPEC 5, in exact rationals, from the definitions."""
    (a, b), (c, d) = _edges(verts)[i], _edges(verts)[j]
    di, dj = _sub(b, a), _sub(d, c)
    den = _det(di, dj)
    if den == 0:
        return False
    s = _det(_sub(c, a), dj) / den
    apex = (a[0] + s * di[0], a[1] + s * di[1])

    # inner half-plane of an edge: left of its direction (closed)
    def inner(p, e0, e1):
        return _det(_sub(e1, e0), _sub(p, e0)) >= 0

    # each edge must lie on the ray of its line inside the other's inner half-plane
    if not (inner(a, c, d) and inner(b, c, d) and inner(c, a, b) and inner(d, a, b)):
        return False
    # the wedge angle theta: angle between the rays; theta < pi/2 iff the rays' dot > 0
    ray_i = di if _dot(_sub(b, apex), di) + _dot(_sub(a, apex), di) > 0 else (-di[0], -di[1])
    ray_j = dj if _dot(_sub(d, apex), dj) + _dot(_sub(c, apex), dj) > 0 else (-dj[0], -dj[1])
    cos_num = _dot(ray_i, ray_j)
    if cos_num <= 0:
        return False
    cos2 = Q(cos_num * cos_num) / (_dot(ray_i, ray_i) * _dot(ray_j, ray_j))

    def d2(p):
        v = _sub(p, apex)
        return _dot(v, v)

    ai2, bi2 = sorted((d2(a), d2(b)))
    aj2, bj2 = sorted((d2(c), d2(d)))
    return max(ai2, aj2) <= min(bi2, bj2) * cos2


def exact_pairs(coords, rule):
    P = ft.Polygon(coords)
    verts = [(Q(float(x)), Q(float(y))) for x, y in P.vertices]
    test = ref_strict if rule == "strict" else ref_literal
    return {(i, j) for i, j in combinations(range(P.n), 2) if test(verts, i, j)}


def fingertrack_pairs(coords, rule, method="auto"):
    G = ft.pairing_graph(ft.Polygon(coords), rule=rule, method=method)
    return {tuple(sorted(e)) for e in G.edges}


lattice = st.integers(min_value=-12, max_value=12)


@st.composite
def lattice_convex_polygons(draw):
    pts = draw(st.lists(st.tuples(lattice, lattice), min_size=3, max_size=14, unique=True))
    hull = _hull(pts)
    if len(hull) < 3:
        from hypothesis import reject

        reject()
    return [list(map(float, p)) for p in hull]


def _hull(pts):
    pts = sorted(set(pts))
    if len(pts) < 3:
        return pts

    def half(seq):
        out = []
        for p in seq:
            while len(out) >= 2 and _det(_sub(out[-1], out[-2]), _sub(p, out[-2])) <= 0:
                out.pop()
            out.append(p)
        return out[:-1]

    return half(pts) + half(reversed(pts))


@settings(max_examples=150, deadline=None)
@given(lattice_convex_polygons(), st.sampled_from(["strict", "literal"]))
def test_pairs_equal_exact_reference_on_lattice_polygons(coords, rule):
    assert fingertrack_pairs(coords, rule) == exact_pairs(coords, rule)


@settings(max_examples=100, deadline=None)
@given(lattice_convex_polygons())
def test_binary_search_equals_all_pairs(coords):
    for rule in ("strict", "literal"):
        assert fingertrack_pairs(coords, rule, "binary_search") == fingertrack_pairs(
            coords, rule, "all_pairs"
        )


# The wedge with apex at the origin, u_0 along x and u_2 along (3, 4)/5 (cos theta = 3/5):
# e_0 from (a0, 0) to (5, 0), e_2 from (3, 4) (distance 5) back to (1.5, 2) (distance 2.5).
# With a0 = 3: max(a) = 3 = min(b) cos theta exactly.
def _boundary_wedge(a0):
    return [[a0, 0.0], [5.0, 0.0], [3.0, 4.0], [1.5, 2.0]]


def test_boundary_max_a_equals_min_b_cos_theta_is_strict():
    coords = _boundary_wedge(3.0)
    assert (0, 2) in fingertrack_pairs(coords, "strict")
    assert (0, 2) in exact_pairs(coords, "strict")
    G = ft.pairing_graph(ft.Polygon(coords))
    lo, hi = G.edges[0, 2]["rho_interval"]
    assert lo == pytest.approx(5.0) and hi == pytest.approx(5.0)  # a single point: I = [5, 5]


@pytest.mark.parametrize("direction, expected", [(+1, False), (-1, True)])
def test_one_ulp_off_the_boundary(direction, expected):
    a0 = math.nextafter(3.0, 3.0 + direction)
    coords = _boundary_wedge(a0)
    assert ((0, 2) in fingertrack_pairs(coords, "strict")) is expected
    assert ((0, 2) in exact_pairs(coords, "strict")) is expected


def test_theta_exactly_right_angle_is_not_strict():
    # a right trapezoid: edges 0 and 3 meet at a right angle at the origin
    coords = [[0.0, 0.0], [4.0, 0.0], [3.0, 3.0], [0.0, 3.0]]
    assert (0, 3) not in fingertrack_pairs(coords, "strict")
    assert (0, 3) in fingertrack_pairs(coords, "literal")  # adjacent: always literal
    # moving the top-left vertex right by 1e-300 makes the corner acute: a strict pair
    acute = [[0.0, 0.0], [4.0, 0.0], [3.0, 3.0], [1e-300, 3.0]]
    assert (0, 3) in fingertrack_pairs(acute, "strict")
    assert exact_pairs(acute, "strict") == fingertrack_pairs(acute, "strict")
    # and left by the smallest subnormal makes it obtuse
    obtuse = [[0.0, 0.0], [4.0, 0.0], [3.0, 3.0], [-math.ulp(0.0), 3.0]]
    assert (0, 3) not in fingertrack_pairs(obtuse, "strict")


def test_tv5_literal_not_strict(vectors):
    tv5 = vectors["TV5_prop32_counterexample"]
    coords = tv5["vertices"]
    assert (0, 2) in fingertrack_pairs(coords, "literal")
    assert (0, 2) not in fingertrack_pairs(coords, "strict")
    assert exact_pairs(coords, "literal") == fingertrack_pairs(coords, "literal")


def test_tv4_integer_pairs_and_intervals(vectors):
    tv4 = vectors["TV4_hexagon_integer"]
    G = ft.pairing_graph(ft.Polygon(tv4["vertices_ccw"]))
    strict = {(p["i"], p["j"]): p for p in tv4["pairs"] if p["rho_interval"] is not None}
    assert {tuple(sorted(e)) for e in G.edges} == set(strict)
    for (i, j), p in strict.items():
        attrs = G.edges[i, j]
        np.testing.assert_allclose(attrs["rho_interval"], p["rho_interval"], rtol=1e-12)
        np.testing.assert_allclose(attrs["length_interval"], p["perp_length_interval"], rtol=1e-12)
        np.testing.assert_allclose(attrs["apex"], p["apex"], rtol=1e-12, atol=1e-12)
        assert attrs["theta"] == pytest.approx(p["theta"], rel=1e-12)
    L = ft.pairing_graph(ft.Polygon(tv4["vertices_ccw"]), rule="literal")
    literal = {(p["i"], p["j"]) for p in tv4["pairs"] if p["literal_Def33"]}
    assert {tuple(sorted(e)) for e in L.edges} == literal
    R = ft.pairing_graph(ft.Polygon(tv4["vertices_ccw"]), rule="literal", restricted=True)
    parallel = {(p["i"], p["j"]) for p in tv4["pairs"] if p["parallel"]}
    assert {tuple(sorted(e)) for e in R.edges} == literal - parallel
