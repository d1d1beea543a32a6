"""Robust cycles and verdicts, checked against the paper's theorems and an independent
re-simulation of every certificate (plain numpy, sharing no code with the library)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import fingertrack as ft

FIXTURES = Path(__file__).parent / "fixtures"


@pytest.fixture(scope="module")
def vectors():
    return json.loads((FIXTURES / "test_vectors.json").read_text())


def _cross(a, b):
    return float(a[0] * b[1] - a[1] * b[0])


def _line_meet(p, u, q, w):
    m = np.array([[u[0], -w[0]], [u[1], -w[1]]], dtype=float)
    s, _ = np.linalg.solve(m, np.asarray(q, float) - np.asarray(p, float))
    return np.asarray(p, float) + s * np.asarray(u, float)


def _foot_param(g, a, b):
    d = b - a
    return float(np.dot(g - a, d) / np.dot(d, d))


def resimulate(P, cycle, samples=400, tol=1e-9):
    """Replays the certificate from scratch: for each step k the grip centre turns about the
    apex of E_k, E_{k+1} from F_k to F_{k+1}; the feet on the two fixed edges and on the
    tracker edge E_{k+2} must stay on their closed edges, the normals must positively span,
    and the lap must close. Returns the total rotation of one lap."""
    V = np.asarray(P.vertices, float)
    n = len(V)
    E = list(cycle.edges)
    m = len(E)
    seg = lambda e: (V[e], V[(e + 1) % n])  # noqa: E731
    diam = max(np.linalg.norm(V[i] - V[j]) for i in range(n) for j in range(n))
    g = np.asarray(cycle.grip_centres[0], float)
    total = 0.0
    for k in range(m):
        ei, ej, ek = E[k], E[(k + 1) % m], E[(k + 2) % m]
        (a, b), (c, d) = seg(ei), seg(ej)
        apex = _line_meet(a, b - a, c, d - c)
        # g starts on E_k
        assert abs(_cross(b - a, g - a)) / np.linalg.norm(b - a) <= tol * diam
        # turn about the apex until g reaches line E_{k+1}
        r = g - apex
        rho = np.linalg.norm(r)
        assert rho > 0
        t_j = (d - c) / np.linalg.norm(d - c)
        # the landing point on E_{k+1} at the same distance rho from the apex, on the ray
        # that holds the edge
        side = np.sign(np.dot((c + d) / 2 - apex, t_j))
        land = apex + side * rho * t_j
        ang = math.atan2(_cross(r, land - apex), np.dot(r, land - apex))
        expected_sense = 1 if cycle.direction == "ccw" else -1
        assert np.sign(ang) == expected_sense
        total += ang
        assert abs(abs(ang) - cycle.step_angles[k]) < 1e-9
        for s in np.linspace(0.0, ang, samples):
            cs, sn = math.cos(s), math.sin(s)
            gs = apex + np.array([cs * r[0] - sn * r[1], sn * r[0] + cs * r[1]])
            for e in (ei, ej, ek):
                p0, p1 = seg(e)
                t = _foot_param(gs, p0, p1)
                assert -tol <= t <= 1 + tol, (k, e, t)
        np.testing.assert_allclose(land, cycle.grip_centres[(k + 1) % m], atol=1e-9 * diam)
        # inward normals of the three edges positively span the plane
        normals = []
        for e in (ei, ej, ek):
            p0, p1 = seg(e)
            dd = p1 - p0
            normals.append(np.array([-dd[1], dd[0]]) / np.linalg.norm(dd))
        dets = [_cross(normals[x], normals[(x + 1) % 3]) for x in range(3)]
        assert all(x > 0 for x in dets) or all(x < 0 for x in dets)
        g = land
    np.testing.assert_allclose(g, cycle.grip_centres[0], atol=1e-9 * diam)
    return total


def _incircle_touch_points(A, B, C):
    A, B, C = (np.asarray(x, float) for x in (A, B, C))
    a, b, c = np.linalg.norm(B - C), np.linalg.norm(C - A), np.linalg.norm(A - B)
    s = (a + b + c) / 2
    return {
        0: A + (s - a) * (B - A) / c,  # on AB
        1: B + (s - b) * (C - B) / a,  # on BC
        2: C + (s - c) * (A - C) / b,  # on CA
    }


def _angles(A, B, C):
    A, B, C = (np.asarray(x, float) for x in (A, B, C))

    def at(p, q, r):
        u, v = q - p, r - p
        return math.atan2(abs(_cross(u, v)), np.dot(u, v))

    return at(A, B, C), at(B, C, A), at(C, A, B)


coord = st.integers(min_value=-40, max_value=40)


@st.composite
def lattice_triangles(draw):
    pts = [(draw(coord), draw(coord)) for _ in range(3)]
    (x0, y0), (x1, y1), (x2, y2) = pts
    area2 = (x1 - x0) * (y2 - y0) - (y1 - y0) * (x2 - x0)
    assume(area2 != 0)
    if area2 < 0:
        pts[1], pts[2] = pts[2], pts[1]
    return [list(map(float, p)) for p in pts]


@settings(max_examples=200, deadline=None)
@given(lattice_triangles())
def test_acute_triangles_rotate_at_incircle_touch_points_and_obtuse_never(tri):
    P = ft.Polygon(tri)
    A, B, C = P.vertices
    ang = _angles(A, B, C)
    # exact classification on integers: a vertex is acute iff the dot product is positive
    V = [tuple(map(int, v)) for v in P.vertices]

    def dot_at(k):
        p, q, r = V[k], V[(k + 1) % 3], V[(k + 2) % 3]
        return (q[0] - p[0]) * (r[0] - p[0]) + (q[1] - p[1]) * (r[1] - p[1])

    acute = all(dot_at(k) > 0 for k in range(3))
    cycle = ft.find_robust_cycle(P)
    if not acute:
        assert cycle is None
        assert ft.analyze(P).verdict != "rotatable"
        return
    assert cycle is not None
    assert len(cycle.edges) == 3
    assert cycle.rotation_per_lap == pytest.approx(math.pi, abs=1e-9)
    touch = _incircle_touch_points(A, B, C)
    for k, e in enumerate(cycle.edges):
        np.testing.assert_allclose(cycle.grip_centres[k], touch[e], atol=1e-9 * 80)
    total = resimulate(P, cycle)
    assert abs(total) == pytest.approx(math.pi, abs=1e-9)
    assert sum(ang) == pytest.approx(math.pi)
    analysis = ft.analyze(P)
    assert analysis.verdict == "rotatable"
    assert analysis.cycle is not None


def test_tv4_cycle(vectors):
    tv4 = vectors["TV4_hexagon_integer"]
    P = ft.Polygon(tv4["vertices_ccw"])
    cycle = ft.find_robust_cycle(P)
    assert cycle is not None
    assert cycle.direction == "ccw"
    assert list(cycle.edges) == tv4["cycle_edges_CCW_rotation"]
    np.testing.assert_allclose(cycle.landing_distances, tv4["x"], rtol=1e-12)
    np.testing.assert_allclose(cycle.apexes, tv4["apexes"], atol=1e-9)
    np.testing.assert_allclose(cycle.grip_centres[0], tv4["start_G"], atol=1e-9)
    assert cycle.rotation_per_lap == pytest.approx(math.pi)
    assert resimulate(P, cycle) == pytest.approx(math.pi)
    a = ft.analyze(P)
    assert a.verdict == "rotatable" and a.reason


def test_tv4_decimal_has_the_same_certificate(vectors):
    tv4 = vectors["TV4_hexagon"]
    cycle = ft.find_robust_cycle(ft.Polygon(tv4["vertices_ccw"]))
    assert cycle is not None and list(cycle.edges) == tv4["cycle_edges_CCW_rotation"]
    np.testing.assert_allclose(cycle.landing_distances, tv4["x"], rtol=1e-9)


def test_every_reported_cycle_replays_on_random_parts():
    for seed in range(30):
        P = ft.Polygon(ft.random_convex_polygon(12 + seed % 7, seed=seed))
        for cycle in ft.find_robust_cycles(P, max_length=6):
            resimulate(P, cycle)


def test_square_is_not_rotatable_with_a_proof():
    a = ft.analyze(ft.Polygon([[0, 0], [1, 0], [1, 1], [0, 1]]))
    assert a.verdict == "not_rotatable"
    assert a.cycle is None
    assert a.reason


def test_exact_tie_quadrilateral():
    # SPEC 5: slack exactly 0 in the apex-A step: feasible in exact arithmetic
    P = ft.Polygon([[45, 0], [150, 0], [75, 100], [27, 36]])
    cycle = ft.find_robust_cycle(P)
    assert cycle is not None
    assert cycle.slack == pytest.approx(0.0, abs=1e-12)
    # its decimal version is infeasible in binary (slack -3.7e-16), though naive f64 says yes
    D = ft.Polygon([[4.5, 0], [15, 0], [7.5, 10], [2.7, 3.6]])
    assert ft.find_robust_cycle(D) is None or ft.find_robust_cycle(D).edges != cycle.edges


@pytest.mark.parametrize("k", [1, 2, 3])
def test_verdict_invariant_under_similarity_and_relabelling(k):
    base = np.array([[12, 0], [102, 0], [108, 15], [48, 90], [36, 90], [4, 10]], float)
    c0 = ft.find_robust_cycle(ft.Polygon(base))
    # cyclic relabelling by k: canonical edge e becomes e - k
    rel = np.roll(base, -k, axis=0)
    c1 = ft.find_robust_cycle(ft.Polygon(rel))
    assert sorted((e + k) % 6 for e in c1.edges) == sorted(c0.edges)
    # rotation by 90 degrees, translation and scaling by 2^k are exact in binary
    moved = base @ np.array([[0.0, 1.0], [-1.0, 0.0]]) * 2.0**k + np.array([7.0, -3.0])
    c2 = ft.find_robust_cycle(ft.Polygon(moved))
    assert list(c2.edges) == list(c0.edges)
    np.testing.assert_allclose(
        c2.landing_distances, np.asarray(c0.landing_distances) * 2.0**k, rtol=1e-12
    )
    # a general rotation keeps the verdict (a generic rotation is not exact in binary, but this
    # hexagon's cycle has slack far above rounding)
    th = 0.7
    R = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
    c3 = ft.find_robust_cycle(ft.Polygon(base @ R.T))
    assert list(c3.edges) == list(c0.edges)
