"""Bugs the junk suite (tests/test_junk.py) found, kept as strict xfails with their minimal
input; see docs/reliability.md."""

from __future__ import annotations

import math
from fractions import Fraction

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


def test_pairing_graph_agrees_with_the_analysis_on_a_subnormal_vertex() -> None:
    """Fixed: pairing_graph missed (1, 2) (its f64 theta was NaN: the unit vector of the
    subnormal edge (5e-324, 0) was 0/0 in wedge.rs). Exactly (fractions) the vertex
    (5e-324, 0) is acute: the edge vectors leaving it have a positive dot product."""
    P = ft.Polygon(TINY)
    v = [tuple(Fraction(c) for c in p) for p in P.vertices.tolist()]
    a = (v[1][0] - v[2][0], v[1][1] - v[2][1])
    b = (v[0][0] - v[2][0], v[0][1] - v[2][1])
    assert a[0] * b[0] + a[1] * b[1] == Fraction(1, 2**2148)
    assert sorted(ft.pairing_graph(P).edges()) == [(0, 2), (1, 2)]
    assert ft.analyze(P).to_dict()["n_pairs"] == 2


def test_area_of_a_long_thin_triangle_is_not_nan() -> None:
    P = ft.Polygon([[3.0, 5.99231045e307], [0.0, 0.0], [0.0, 1.0]])
    assert P.area == 1.5


def test_diameter_does_not_overflow() -> None:
    P = ft.Polygon([[1e200, 1e200], [1.5e200, 1e200], [1e200, 1.5e200]])
    assert P.diameter == pytest.approx(math.hypot(0.5e200, 0.5e200), rel=1e-15)


def test_prop25_c_with_a_contact_at_the_apex_is_not_nan() -> None:
    """Fixed: the singular system (q2 = 0) gave [NaN, NaN]; c = G - A = (-1, 0) now."""
    g = ft.Grip([[-1, 0], [0, 0], [0, 1]], fixed=[(0, (-1, 0)), (1, (0, 0))], tracker=2)
    c = g.prop25_c
    c = c() if callable(c) else c
    assert not np.isnan(np.asarray(c)).any()
    assert np.asarray(c).tolist() == [-1.0, 0.0] == (g.centre - g.apex).tolist()
