"""Edge shadows and the extended shadow polygon in Python (SPEC 4; Defs 3.1, 3.2).

Independent references: a brute-force first exit of each normal ray (numpy, every edge),
and for convex polygons the shadow as the polygon clipped to the edge's band
``0 <= (x - v_i) . t_i <= |e_i|`` (shapely), compared by area.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given

import fingertrack as ft
from fingertrack import errors
from fingertrack.testing import convex_polygons, lattice_convex_polygons, simple_polygons

QUAD = [[0, 0], [4, 0], [5, 2], [1, 3]]


def brute_exit(v: np.ndarray, i: int, from_end: bool) -> float | None:
    """Distance to the first exit of the inward normal ray at v_i (or v_{i+1}) of a convex
    polygon: the nearest crossing with another edge, 0 at an acute or right vertex (None
    when the vertex is within 1e-9 of a right angle: undecidable in plain f64)."""
    n = len(v)
    a, b = v[i], v[(i + 1) % n]
    t = (b - a) / np.linalg.norm(b - a)
    normal = np.array([-t[1], t[0]])
    origin = b if from_end else a
    # acute or right vertex: the neighbouring edge runs at or outside the normal
    other = v[(i + 2) % n] - b if from_end else v[(i - 1) % n] - a
    cos = np.dot(other, -t if from_end else t) / np.linalg.norm(other)
    if abs(cos) < 1e-9:
        return None
    if cos > 0:
        return 0.0
    best = math.inf
    for k in range(n):
        if k == i:
            continue
        p, q = v[k], v[(k + 1) % n]
        d = q - p
        m = np.column_stack([normal, -d])
        if abs(np.linalg.det(m)) < 1e-300:
            continue
        s, u = np.linalg.solve(m, p - origin)
        if s > 1e-12 * np.linalg.norm(b - a) and -1e-12 <= u <= 1 + 1e-12:
            best = min(best, s)
    return best


@given(convex_polygons(3, 14))
def test_exit_distances_against_brute_force(coords: np.ndarray) -> None:
    P = ft.Polygon(coords)
    v = np.asarray(P.vertices)
    scale = P.diameter
    for s in ft.edge_shadows(P):
        for ex, end in ((s.exit_left, False), (s.exit_right, True)):
            ref = brute_exit(v, s.edge, end)
            if ref is not None:
                assert ex.distance == pytest.approx(ref, abs=1e-9 * scale)
            origin = v[(s.edge + 1) % P.n] if end else v[s.edge]
            assert np.linalg.norm(np.array(ex.point) - origin) == pytest.approx(
                ex.distance, abs=1e-9 * scale
            )
            if ex.at_vertex is not None:
                assert ex.point == tuple(v[ex.at_vertex].tolist())


@given(convex_polygons(3, 12))
def test_convex_shadow_is_the_band_clip(coords: np.ndarray) -> None:
    shapely = pytest.importorskip("shapely")
    P = ft.Polygon(coords)
    v = np.asarray(P.vertices)
    poly = shapely.Polygon(v)
    big = 10 * P.diameter
    for s in ft.edge_shadows(P):
        a, b = v[s.edge], v[(s.edge + 1) % P.n]
        t = (b - a) / np.linalg.norm(b - a)
        nrm = np.array([-t[1], t[0]])
        band = shapely.Polygon([a - big * nrm, b - big * nrm, b + big * nrm, a + big * nrm])
        expected = poly.intersection(band).area
        got = shapely.Polygon(s.vertices).area if len(s.vertices) >= 3 else 0.0
        assert got == pytest.approx(expected, rel=1e-9, abs=1e-12 * P.area)
        assert not s.vertices.flags.writeable
        assert s.vertices[0].tolist() == a.tolist() and s.vertices[1].tolist() == b.tolist()


@given(lattice_convex_polygons(3, 40))
def test_every_exit_method_agrees_on_convex_input(coords: np.ndarray) -> None:
    P = ft.Polygon(coords)
    results = [ft.edge_shadows(P, m) for m in ("auto", "binary_search", "sweep", "bvh", "scan")]
    for other in results[1:]:
        for s, t in zip(results[0], other, strict=True):
            assert s.exit_left == t.exit_left and s.exit_right == t.exit_right
            assert np.array_equal(s.vertices, t.vertices)


@given(simple_polygons(4, 14))
def test_general_methods_agree(coords: np.ndarray) -> None:
    P = ft.Polygon(coords)
    a, b = ft.edge_shadows(P, "bvh"), ft.edge_shadows(P, "scan")
    for s, t in zip(a, b, strict=True):
        assert s.exit_left == t.exit_left and s.exit_right == t.exit_right
    if not P.is_convex:
        with pytest.raises(errors.NotConvexError):
            ft.edge_shadows(P, "binary_search")


def test_adversarial_families_exits_agree() -> None:
    for P in (ft.arc_over_long_edge(300), ft.pizza_slice(300)):
        a = ft.edge_shadows(P, "sweep")
        b = ft.edge_shadows(P, "binary_search")
        assert [s.exit_left for s in a] == [s.exit_left for s in b]
        assert [s.exit_right for s in a] == [s.exit_right for s in b]


def test_method_error() -> None:
    with pytest.raises(errors.InvalidInputError, match='method must be "auto"'):
        ft.edge_shadows(QUAD, "magic")  # type: ignore[arg-type]


@given(convex_polygons())
def test_extended_shadow_polygon(coords: np.ndarray) -> None:
    P = ft.Polygon(coords)
    x = ft.extended_shadow_polygon(P)
    v = np.asarray(P.vertices)
    m = len(x.vertices)
    assert P.n <= m <= 3 * P.n
    assert x.vertices[0].tolist() == v[0].tolist()
    # the original vertices appear in order, the inserted ones are the non-vertex exits
    orig = x.original[x.original >= 0].tolist()
    assert orig == list(range(P.n))
    assert (x.inserted == (x.original < 0)).all()
    assert np.array_equal(x.vertices[x.original >= 0], v)
    exits = np.array([ex.point for s in ft.edge_shadows(P) for ex in (s.exit_left, s.exit_right)])
    scale = P.diameter
    for p in x.vertices[x.inserted]:
        assert np.linalg.norm(exits - p, axis=1).min() <= 1e-12 * scale
    # every fragment lies on its parent edge
    for k in range(m):
        e = int(x.parent_edge[k])
        a, b = v[e], v[(e + 1) % P.n]
        for p in (x.vertices[k], x.vertices[(k + 1) % m]):
            d = b - a
            assert abs(d[0] * (p - a)[1] - d[1] * (p - a)[0]) / np.linalg.norm(d) <= 1e-9 * scale
