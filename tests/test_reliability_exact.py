"""Exactness near degeneracy: inputs built exactly on a decision boundary from integer
coordinates, then moved by one ulp both ways (math.nextafter); the library's decision must
be what exact rational arithmetic (Python fractions) on the same floats gives.

Pairability boundaries are in tests/test_pairing_exact.py; this file covers polygon
validation (straight vertices, convexity, touching boundaries), power-of-two scaling and
the on-edge test of grips.
"""

from __future__ import annotations

import math
from fractions import Fraction as Q

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import fingertrack as ft
from fingertrack import errors as fe

coord = st.integers(-40, 40)
direction = st.tuples(st.integers(-9, 9), st.integers(-9, 9)).filter(lambda d: d != (0, 0))
nudge = st.sampled_from(["none", "x+", "x-", "y+", "y-"])


def _nudge(p: tuple[float, float], how: str) -> tuple[float, float]:
    x, y = p
    if how == "x+":
        x = math.nextafter(x, math.inf)
    elif how == "x-":
        x = math.nextafter(x, -math.inf)
    elif how == "y+":
        y = math.nextafter(y, math.inf)
    elif how == "y-":
        y = math.nextafter(y, -math.inf)
    return (x, y)


def orient(a, b, c) -> int:
    """Exact sign of det(b - a, c - a) over the floats given."""
    ax, ay, bx, by, cx, cy = (Q(v) for v in (*a, *b, *c))
    d = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    return (d > 0) - (d < 0)


def exact_convex(v) -> bool:
    n = len(v)
    s = {orient(v[i], v[(i + 1) % n], v[(i + 2) % n]) for i in range(n)}
    return len(s) == 1 and 0 not in s


@given(coord, coord, direction, st.integers(1, 9), nudge, st.booleans())
def test_straight_vertex_decision_is_exact(ax, ay, d, h, how, cw) -> None:
    """[A, A + d, A + 2d, A + d + h perp(d)]: the middle vertex is exactly straight; moved
    by one ulp it makes an exact left or right turn (a convex or a reflex vertex)."""
    A = (float(ax), float(ay))
    M = _nudge((ax + d[0], ay + d[1]), how)
    B = (float(ax + 2 * d[0]), float(ay + 2 * d[1]))
    C = (float(ax + d[0] - h * d[1]), float(ay + d[1] + h * d[0]))
    v = [A, M, B, C]
    if cw:
        v = v[::-1]
    s = orient(A, M, B)
    if s == 0:
        with pytest.raises(fe.CollinearVerticesError, match="vertex"):
            ft.Polygon(v)
        assert ft.Polygon(v, merge_collinear=True).n == 3
    else:
        P = ft.Polygon(v)
        assert P.n == 4
        assert P.is_convex == exact_convex(v)
        assert P.input_reversed == cw


@given(direction, st.integers(1, 6), nudge)
def test_touching_vertex_decision_is_exact(u, h, how) -> None:
    """[0, 2u, 2u + 2h n, T, 2h n] with T = u exactly on edge 0 (a touching boundary);
    T moved one ulp inside gives a simple notched polygon, outside a crossing."""
    ux, uy = u
    nx, ny = -uy, ux
    A, B = (0.0, 0.0), (2.0 * ux, 2.0 * uy)
    C = (2.0 * ux + 2 * h * nx, 2.0 * uy + 2 * h * ny)
    D = (2.0 * h * nx, 2.0 * h * ny)
    T = _nudge((float(ux), float(uy)), how)
    v = [A, B, C, T, D]
    s = orient(A, B, T)
    if s <= 0:
        with pytest.raises(fe.SelfIntersectionError, match="edge 0 and edge"):
            ft.Polygon(v)
    else:
        P = ft.Polygon(v)
        assert P.n == 5 and not P.is_convex and not P.input_reversed


@given(st.integers(3, 12), st.integers(0, 2**32), st.integers(-500, 500))
def test_power_of_two_scaling_keeps_every_decision(n, seed, k) -> None:
    """Scaling by 2**k is exact in binary, so convexity, the strict and literal pairs and
    the verdict must not move (coordinates in [2^-480, 2^480] keep every product normal)."""
    P = ft.random_convex_polygon(n, seed=seed)
    absv = np.abs(P.vertices)
    emax = math.frexp(float(absv.max()))[1]
    emin = math.frexp(float(absv[absv > 0].min()))[1]
    k = max(min(k, 480 - emax), -480 - emin)  # every coordinate stays in [2^-480, 2^480]
    Ps = ft.Polygon(P.vertices * 2.0**k)
    assert Ps.vertices.tolist() == (P.vertices * 2.0**k).tolist()
    assert Ps.is_convex == P.is_convex
    for rule in ("strict", "literal"):
        assert sorted(ft.pairing_graph(Ps, rule=rule).edges()) == sorted(
            ft.pairing_graph(P, rule=rule).edges()
        )
    a, b = ft.analyze(P), ft.analyze(Ps)
    assert a.verdict == b.verdict
    assert (a.cycle is None) == (b.cycle is None)
    if a.cycle is not None and b.cycle is not None:
        assert tuple(a.cycle.edges) == tuple(b.cycle.edges)
        assert b.cycle.rotation_per_lap == pytest.approx(a.cycle.rotation_per_lap, rel=1e-12)


@pytest.mark.parametrize(
    "v",
    [
        [(0.1, 0.3), (0.2, 0.6), (0.3, 0.9), (0.0, 1.0)],
        [(0.1, 0.7), (0.2, 1.4), (0.3, 2.1), (0.0, 3.0)],
        [(0.1, 0.1), (0.2, 0.2), (0.3, 0.3), (0.0, 1.0)],
    ],
)
def test_decimal_near_collinear_is_decided_exactly(v) -> None:
    """Decimal points on y = c x are collinear or not in binary as exact arithmetic on the
    floats says, not as a tolerance would."""
    if orient(*v[:3]) == 0:
        with pytest.raises(fe.CollinearVerticesError):
            ft.Polygon(v)
    else:
        assert ft.Polygon(v).is_convex == exact_convex(v)


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_grip_contact_one_ulp_beyond_its_edge_end_with_zero_tolerance(side: float) -> None:
    """With on_edge_tol = 0 the on-edge test is the exact closed-segment test: (6 + ulp, 0)
    is off edge 0 = [(0,0), (6,0)]."""
    P = ft.Polygon([[0, 0], [6, 0], [2, 5]])
    x = math.nextafter(6.0, 6.0 + side)
    if Q(x) > 6:
        with pytest.raises(fe.InvalidGripError, match="off edge 0"):
            ft.Grip(P, fixed=[(0, (x, 0.0)), (1, (4, 2.5))], tracker=2, on_edge_tol=0.0)
    else:
        # on the edge: whatever happens next (the tracker's foot) is not "off edge 0"
        try:
            ft.Grip(P, fixed=[(0, (x, 0.0)), (1, (4, 2.5))], tracker=2, on_edge_tol=0.0)
        except fe.InvalidGripError as e:
            assert "off edge 0" not in str(e)


@pytest.mark.parametrize("y", [1e-100, 1e-160])
def test_grip_contact_tiny_distance_off_its_edge_with_zero_tolerance(y: float) -> None:
    P = ft.Polygon([[0, 0], [6, 0], [2, 5]])
    with pytest.raises(fe.InvalidGripError, match="off edge 0"):
        ft.Grip(P, fixed=[(0, (3.0, y)), (1, (4, 2.5))], tracker=2, on_edge_tol=0.0)


@pytest.mark.parametrize("y", [1e-170, 1e-200, 5e-324, -5e-324])
def test_grip_contact_underflowing_distance_off_its_edge(y: float) -> None:
    """Fixed: the squared distance underflowed to 0 and the contact was accepted; with
    on_edge_tol = 0 the exact on-segment test decides now (distances by hypot)."""
    P = ft.Polygon([[0, 0], [6, 0], [2, 5]])
    with pytest.raises(fe.InvalidGripError, match="off edge 0"):
        ft.Grip(P, fixed=[(0, (3.0, y)), (1, (4, 2.5))], tracker=2, on_edge_tol=0.0)


def test_input_arrays_are_never_written() -> None:
    """A control for the exact tests above: the builders never mutate their input."""
    v = np.array([[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]])
    before = v.copy()
    ft.analyze(v)
    ft.pairing_graph(v, rule="literal")
    assert np.array_equal(v, before)
