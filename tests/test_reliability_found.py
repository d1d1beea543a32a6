"""Bugs the junk suite (tests/test_junk.py) found, kept as strict xfails with their minimal
input; see docs/reliability.md."""

from __future__ import annotations

import math

import numpy as np
import pytest

import fingertrack as ft

# A valid triangle with a subnormal coordinate: exact area 2^-1075 > 0 (it rounds to 0.0),
# right angle at (0, 0), acute angles at (0, 1) and at (5e-324, 0).
TINY = [[0.0, 1.0], [5e-324, 0.0], [0.0, 0.0]]


def test_tiny_triangle_is_valid_and_convex() -> None:
    P = ft.Polygon(TINY)
    assert P.n == 3 and P.is_convex
    assert P.vertices.tolist() == [[0.0, 1.0], [0.0, 0.0], [5e-324, 0.0]]


def test_step_graph_theta_is_never_nan() -> None:
    S = ft.step_graph(TINY)
    for node, d in S.nodes(data=True):
        assert not math.isnan(d["theta"]), node
        assert 0.0 < d["theta"] < math.pi / 2, node


@pytest.mark.xfail(
    strict=True,
    reason="BUG: on ft.Polygon([[0,1],[5e-324,0],[0,0]]) ft.pairing_graph lists only the "
    "strict pair (0, 2) while ft.analyze counts n_pairs = 2 and ft.step_graph has nodes "
    "(1, 2)/(2, 1); exactly, edges 1 and 2 meet at an acute vertex (dot 2^-2148 > 0), so "
    "(1, 2) is a strict pair and pairing_graph misses it",
)
def test_pairing_graph_agrees_with_the_analysis_on_a_subnormal_vertex() -> None:
    P = ft.Polygon(TINY)
    assert sorted(ft.pairing_graph(P).edges()) == [(0, 2), (1, 2)]
    assert ft.analyze(P).to_dict()["n_pairs"] == 2


@pytest.mark.xfail(
    strict=True,
    reason="BUG: ft.Polygon([[3, 5.99231045e307], [0, 0], [0, 1]]).area is NaN (exact area "
    "1.5; the shoelace terms overflow to inf - inf); expected 1.5",
)
def test_area_of_a_long_thin_triangle_is_not_nan() -> None:
    P = ft.Polygon([[3.0, 5.99231045e307], [0.0, 0.0], [0.0, 1.0]])
    assert P.area == 1.5


@pytest.mark.xfail(
    strict=True,
    reason="BUG: ft.Polygon([[1e200, 1e200], [1.5e200, 1e200], [1e200, 1.5e200]]).diameter is "
    "inf (squared distance overflows); expected about 7.07e199 (its longest edge)",
)
def test_diameter_does_not_overflow() -> None:
    P = ft.Polygon([[1e200, 1e200], [1.5e200, 1e200], [1e200, 1.5e200]])
    assert P.diameter == pytest.approx(math.hypot(0.5e200, 0.5e200), rel=1e-15)


@pytest.mark.xfail(
    strict=True,
    reason="BUG: ft.Grip([[-1,0],[0,0],[0,1]], fixed=[(0, (-1, 0)), (1, (0, 0))], tracker=2)"
    ".prop25_c is [NaN, NaN]: the second contact is the apex (q2 = 0, Prop 2.5's system is "
    "singular) though the grip is valid; expected c = G - A = (-1, 0) or an InvalidGripError",
)
def test_prop25_c_with_a_contact_at_the_apex_is_not_nan() -> None:
    g = ft.Grip([[-1, 0], [0, 0], [0, 1]], fixed=[(0, (-1, 0)), (1, (0, 0))], tracker=2)
    c = g.prop25_c
    c = c() if callable(c) else c
    assert not np.isnan(np.asarray(c)).any()
