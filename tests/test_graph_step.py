"""The step graph, robust cycles and Analysis in Python (SPEC 6, 9).

Independent references: the pairing graph (each strict pair gives two step nodes), the
definition of arcs (same sense, k != i), and for triangles Theorem 2.14 (acute: the robust
3-cycle at the incircle touch points, a lap turns by pi; obtuse or right: none).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given

import fingertrack as ft
from fingertrack import errors
from fingertrack.analysis import REASONS
from fingertrack.testing import acute_triangles, lattice_convex_polygons, obtuse_triangles

HEX = [[12, 0], [102, 0], [108, 15], [48, 90], [36, 90], [4, 10]]  # TV4 x 20


@given(lattice_convex_polygons(3, 25))
def test_step_graph_against_pairing_graph(coords: np.ndarray) -> None:
    P = ft.Polygon(coords)
    pairs = {frozenset(e) for e in ft.pairing_graph(P).edges}
    S = ft.step_graph(P)
    assert {frozenset(v) for v in S.nodes} == pairs
    assert S.number_of_nodes() == 2 * len(pairs)
    for (i, j), (j2, k), a in S.edges(data=True):
        assert j == j2 and k != i
        assert a["tracker"] == k
        assert S.nodes[i, j]["sense"] == S.nodes[j, k]["sense"]
        lo, hi = a["landing_range"]
        assert lo <= hi
    for v, a in S.nodes(data=True):
        # sense of (i, j) and (j, i) are opposite: g turns the other way about the same apex
        assert S.nodes[v[1], v[0]]["sense"] == -a["sense"]
        # the same apex (computed per order in f64, so equal up to rounding)
        np.testing.assert_allclose(S.nodes[v[1], v[0]]["apex"], a["apex"], rtol=1e-12)
        assert a["direction"] == ("ccw" if a["sense"] > 0 else "cw")
        assert 0 < a["theta"] <= math.pi / 2


def _tangent_point(v: np.ndarray, k: int) -> np.ndarray:
    """The incircle touch point on edge k of triangle v (independent formula)."""
    a, b, c = v[k], v[(k + 1) % 3], v[(k + 2) % 3]
    s = (np.linalg.norm(b - a) + np.linalg.norm(c - b) + np.linalg.norm(a - c)) / 2
    x = s - np.linalg.norm(c - b)  # tangent length from a
    return a + x * (b - a) / np.linalg.norm(b - a)


@given(acute_triangles())
def test_acute_triangle_cycle_at_incircle_touch_points(t: np.ndarray) -> None:
    P = ft.Polygon(t)
    c = ft.find_robust_cycle(P)
    assert c is not None
    assert len(c) == 3 and c.fingers == 3 and c.lap_map == "reflection"
    assert c.rotation_per_lap == pytest.approx(math.pi, abs=1e-9)
    v = np.asarray(P.vertices)
    scale = P.diameter
    for k, e in enumerate(c.edges):
        np.testing.assert_allclose(c.grip_centres[k], _tangent_point(v, e), atol=1e-9 * scale)
    assert c.slack > 0
    assert c.apexes.shape == (3, 2) and c.margins.shape == (3, 4)
    assert not c.grip_centres.flags.writeable
    # both senses exist, ccw first, then their powers (closed walks of their own)
    cycles = ft.find_robust_cycles(P)
    assert [(len(x), x.direction) for x in cycles] == [
        (3, "ccw"),
        (3, "cw"),
        (6, "ccw"),
        (6, "cw"),
        (9, "ccw"),
        (9, "cw"),
    ]
    assert [x.edges for x in cycles[2:]] == [
        c.edges * 2,
        cycles[1].edges * 2,
        c.edges * 3,
        cycles[1].edges * 3,
    ]
    a = ft.analyze(P)
    assert a.verdict == "rotatable" and a.reason == "cycle_found"
    assert a.cycle is not None and a.cycle.edges == c.edges


@given(obtuse_triangles())
def test_obtuse_triangle_has_no_cycle_with_a_proof(t: np.ndarray) -> None:
    assert ft.find_robust_cycle(t) is None
    a = ft.analyze(t)
    assert a.verdict == "not_rotatable" and a.cycle is None
    assert REASONS[a.reason] == "not_rotatable"


def test_right_triangle_none() -> None:
    assert ft.find_robust_cycle([[0, 0], [4, 0], [0, 3]]) is None


def test_tv4_certificate(vectors: dict) -> None:
    tv4 = vectors["TV4_hexagon"]
    c = ft.find_robust_cycle(tv4["vertices_ccw"])
    assert c is not None
    assert list(c.edges) == tv4["cycle_edges_CCW_rotation"]
    np.testing.assert_allclose(c.landing_distances, tv4["x"], rtol=1e-9)
    assert c.direction == "ccw"
    assert len(c.schedule) == 3
    s0 = c.schedule[0]
    assert s0.fixed[0].edge == c.edges[0] and s0.fixed[1].edge == c.edges[1]
    assert s0.tracker.edge == c.edges[2]
    np.testing.assert_allclose(s0.fixed[0].point, c.grip_centres[0], atol=1e-12)


def test_analysis_graph_is_lazy_and_to_dict_is_json() -> None:
    a = ft.analyze(HEX)
    assert a._graph is None and a._step_graph is None
    assert sorted(a.graph.edges) == [(0, 2), (0, 4), (2, 4)]
    assert a.step_graph.number_of_nodes() == 6 == a.n_nodes
    assert a.n_pairs == 3
    d = json.loads(json.dumps(a.to_dict()))
    assert d["verdict"] == "rotatable" and d["cycle"]["edges"] == [0, 4, 2]
    assert d["cost"]["expansions"] >= 0
    assert "rotatable" in repr(a)


def test_unknown_verdict_names_the_bound() -> None:
    # the TV4 hexagon's cycle has length 3: max_length 2 cannot find it, and no proof exists
    a = ft.analyze(HEX, max_length=2)
    assert a.verdict == "unknown" and a.reason == "search_bound"
    assert "at most 2" in a.reason_text
    b = ft.analyze(HEX, budget=0)
    assert b.verdict in ("unknown", "rotatable")
    if b.verdict == "unknown":
        assert b.reason == "budget_exhausted"


def test_search_argument_errors() -> None:
    with pytest.raises(errors.InvalidInputError, match=r"max_length must lie in \[1, 64\], got 65"):
        ft.analyze(HEX, max_length=65)
    with pytest.raises(errors.InvalidInputError, match="budget must be a non-negative"):
        ft.find_robust_cycles(HEX, budget=-1)
    with pytest.raises(errors.InvalidInputTypeError, match="max_length must be an int"):
        ft.find_robust_cycle(HEX, max_length=3.5)  # type: ignore[arg-type]


def test_replay_accepts_the_certificate() -> None:
    P = ft.Polygon(HEX)
    c = ft.find_robust_cycle(P)
    assert c is not None
    T = ft.replay(P, c, laps=1, samples_per_step=8)
    assert len(T.phi) == 3 * 8
    assert T.phi[-1] == pytest.approx(c.rotation_per_lap, rel=1e-9)
