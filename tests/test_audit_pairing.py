"""Audit of SPEC 5 (pairing) against an exact brute-force reference (tests/test_audit_ref.py).

Every pair of edges is tested with the literal rule (Def 3.3 by orthogonal projection) and
the strict rule (non-parallel, theta < pi/2, each edge on its closed wedge ray,
max(a) <= min(b) cos theta), decided exactly: the comparisons are reduced to signs of
``a + b sqrt(q)`` with rational a, b, q. The existing exact test covers lattice *convex*
polygons; this one adds non-convex lattice polygons (edges that straddle the apex or lie on
the other half of their line), float polygons, the restricted graph, every method, the
metric attributes of well-conditioned pairs, min_theta, and the step graph's nodes.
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


def reference(coords: Any) -> tuple[list, set, dict]:
    v = ref.canonical(coords)
    n = len(v)
    lit = {(i, j) for i in range(n) for j in range(i + 1, n) if ref.literal_pair(v, i, j)}
    strict = {}
    for i in range(n):
        for j in range(i + 1, n):
            r = ref.strict_pair(v, i, j)
            if r is not None:
                strict[(i, j)] = r
    return v, lit, strict


def pairs(G: Any) -> set:
    return {tuple(sorted(e)) for e in G.edges}


def close(x: float, y: float, rel: float = 1e-10) -> bool:
    return abs(x - y) <= rel * max(1.0, abs(y))


def check_pairing(coords: Any) -> None:
    P = ft.Polygon(coords)
    v, lit, strict = reference(coords)
    n = len(v)
    assert set(strict) <= lit  # SPEC 5: strict pairs are literal pairs
    methods = ["auto", "all_pairs"] + (["binary_search"] if P.is_convex else [])
    for m in methods:
        assert pairs(ft.pairing_graph(P, rule="literal", method=m)) == lit, m
        G = ft.pairing_graph(P, method=m)
        assert pairs(G) == set(strict), m
        assert sorted(G.nodes) == list(range(n))
        for (i, j), r in strict.items():
            d = G.edges[i, j]
            if r["theta"] < 1e-6:  # far apex: ill-conditioned metric values
                continue
            assert close(d["theta"], r["theta"], 1e-12)
            scale = max(1.0, abs(r["apex"][0]), abs(r["apex"][1]))
            assert abs(d["apex"][0] - r["apex"][0]) <= 1e-11 * scale
            assert abs(d["apex"][1] - r["apex"][1]) <= 1e-11 * scale
            assert all(map(close, d["rho_interval"], r["rho_interval"]))
            assert all(map(close, d["length_interval"], r["length_interval"]))
        restricted = {
            (i, j)
            for (i, j) in lit
            if ref.det(ref.sub(v[(i + 1) % n], v[i]), ref.sub(v[(j + 1) % n], v[j])) != 0
        }
        got = pairs(ft.pairing_graph(P, rule="literal", method=m, restricted=True))
        assert got == restricted, m
        assert pairs(ft.pairing_graph(P, method=m, restricted=True)) == set(strict)
    if not P.is_convex:
        with pytest.raises(ft.errors.NotConvexError):
            ft.pairing_graph(P, method="binary_search")


@settings(max_examples=120, deadline=None)
@given(lattice_star_polygons())
def test_pairing_exact_on_nonconvex_lattice_polygons(coords: list) -> None:
    check_pairing(coords)


@settings(max_examples=40, deadline=None)
@given(simple_polygons(4, 12))
def test_pairing_exact_on_float_simple_polygons(coords: np.ndarray) -> None:
    check_pairing(coords)


@settings(max_examples=40, deadline=None)
@given(convex_polygons(3, 12))
def test_pairing_exact_on_float_convex_polygons(coords: np.ndarray) -> None:
    check_pairing(coords)


@settings(max_examples=30, deadline=None)
@given(lattice_convex_polygons(3, 30), st.integers(0, 3))
def test_pairing_invariant_under_rotation_of_the_labels_and_reversal(
    coords: np.ndarray, k: int
) -> None:
    """Relabelling the input (starting at another vertex, or clockwise) permutes the pairs
    exactly as input_index says."""
    base = ft.Polygon(coords)
    n = base.n
    shifted = np.roll(np.asarray(base.vertices), -k, axis=0)
    for inp in (shifted, shifted[::-1].copy()):
        Q = ft.Polygon(inp)

        # canonical edge i of Q is caller edge input_index(i) of `inp`, which is edge
        # (input_index(i) + k) mod n of `base` (or its reverse)
        def to_base(i: int, Q: Any = Q, inp: Any = inp) -> int:
            a = tuple(np.asarray(Q.vertices)[i])
            idx = [tuple(p) for p in np.asarray(base.vertices)].index(a)
            b = tuple(np.asarray(Q.vertices)[(i + 1) % n])
            idx2 = [tuple(p) for p in np.asarray(base.vertices)].index(b)
            assert (idx2 - idx) % n == 1
            return idx

        for rule in ("strict", "literal"):
            got = {tuple(sorted(map(to_base, e))) for e in ft.pairing_graph(Q, rule=rule).edges}
            assert got == pairs(ft.pairing_graph(base, rule=rule))


def test_spec_example_exit_at_a_vertex_keeps_the_pair() -> None:
    P = [(0, 0), (1, 0), (2, 1), (1, 3)]
    assert (0, 2) in pairs(ft.pairing_graph(P, rule="literal"))
    assert (0, 2) in pairs(ft.pairing_graph(P, rule="literal", method="binary_search"))
    check_pairing(P)


def test_perpendicular_edges_are_never_strict() -> None:
    """theta = pi/2 exactly: a right angle at a vertex (adjacent) is literal, never strict.
    (Non-adjacent perpendicular edges are literal only if their lines meet on both edges,
    which a simple polygon forbids.)"""
    for P in ([(0, 0), (4, 0), (4, 3), (0, 3)], [(0, 0), (4, 0), (5, 1), (4, 3), (0, 3)]):
        _v, _lit, _strict = reference(P)
        G = ft.pairing_graph(P, rule="literal")
        assert (0, 4 if len(P) == 5 else 3) in pairs(G)
        assert all(
            not (d["strict"] and d["theta"] == pytest.approx(math.pi / 2))
            for *_, d in G.edges(data=True)
        )
        check_pairing(P)


def test_parallel_facing_edges_are_literal_only_and_not_restricted() -> None:
    P = [(0, 0), (4, 0), (5, 1), (4, 2), (0, 2)]  # e0 and e3 parallel and facing
    G = ft.pairing_graph(P, rule="literal")
    assert G.edges[0, 3]["parallel"] and not G.edges[0, 3]["strict"]
    assert G.edges[0, 3]["rho_interval"] is None and G.edges[0, 3]["length_interval"] is None
    assert (0, 3) not in pairs(ft.pairing_graph(P, rule="literal", restricted=True))
    check_pairing(P)


def test_adjacent_acute_vertex_is_strict_with_zero_lower_end_open_in_the_step_graph() -> None:
    P = [(0, 0), (4, 0), (0, 1)]
    G = ft.pairing_graph(P)
    d = G.edges[0, 1]
    assert d["adjacent"] and d["apex"] == (4.0, 0.0)
    assert d["rho_interval"][0] == 0.0 and d["rho_interval"][1] == pytest.approx(4.0)
    S = ft.step_graph(P)
    for node in ((0, 1), (1, 0)):
        assert S.nodes[node]["rho_lower_open"] is True
    # right angle at (0, 0): edges 2 and 0 are not strict
    assert (0, 2) not in pairs(G)


@pytest.mark.parametrize("min_theta", [0.5, 1.0, 1.1])
def test_min_theta_filters_strict_pairs_and_keeps_them_literal(min_theta: float) -> None:
    H = [[12, 0], [102, 0], [108, 15], [48, 90], [36, 90], [4, 10]]
    full = ft.pairing_graph(H)
    cut = ft.pairing_graph(H, min_theta=min_theta)
    expect = {e for e in pairs(full) if full.edges[e]["theta"] >= min_theta}
    assert pairs(cut) == expect
    lit = ft.pairing_graph(H, rule="literal", min_theta=min_theta)
    assert pairs(lit) == pairs(ft.pairing_graph(H, rule="literal"))
    for e in pairs(full) - expect:
        assert lit.edges[e]["strict"] is False and lit.edges[e]["rho_interval"] is None


def _landing_range(strict: dict, i: int, j: int, k: int) -> tuple[float, float]:
    """Def 3.5: points of e_j with apex distance in I_ij from V_ij and in I_jk from V_jk,
    as apex distances from V_ij (empty when lo > hi). e_j lies on a ray from each apex, so
    both distances are affine along it."""
    r1 = strict[(min(i, j), max(i, j))]
    r2 = strict[(min(j, k), max(j, k))]
    V1, V2 = r1["V"], r2["V"]
    u1 = r1["uj"] if i < j else r1["ui"]  # the ray of e_j from V_ij
    u2 = r2["ui"] if j < k else r2["uj"]  # the ray of e_j from V_jk
    n1 = math.hypot(float(u1[0]), float(u1[1]))
    # s = distance from V1 along u1; distance from V2 = s * (u1.u2)/|u1||u2| + off
    cosang = float(ref.dot(u1, u2)) / (n1 * math.hypot(float(u2[0]), float(u2[1])))
    off = float(ref.dot(ref.sub(V1, V2), u2)) / math.hypot(float(u2[0]), float(u2[1]))
    lo, hi = r1["rho_interval"]
    lo2, hi2 = r2["rho_interval"]
    if cosang > 0:
        lo, hi = max(lo, (lo2 - off) / cosang), min(hi, (hi2 - off) / cosang)
    else:
        lo, hi = max(lo, (hi2 - off) / cosang), min(hi, (lo2 - off) / cosang)
    return lo, hi


def test_step_graph_nodes_and_arcs_against_the_reference() -> None:
    """SPEC 6: a node (i, j) per ordered strict pair with sense sign det(u_i, u_j); an arc
    (i, j) -> (j, k) exactly when k != i, the senses agree and the pair is compatible
    (Def 3.5), with the compatible landing range."""
    for coords in (
        [[12, 0], [102, 0], [108, 15], [48, 90], [36, 90], [4, 10]],
        np.asarray(ft.random_convex_polygon(12, seed=3).vertices),
        np.asarray(ft.random_convex_polygon(30, seed=11).vertices),
        [(0, 0), (6, 0), (6, 4), (5, 4), (5, 1), (4, 1), (4, 4), (2, 4), (2, 1), (1, 1), (1, 4)],
    ):
        _, _, strict = reference(coords)
        S = ft.step_graph(coords)
        nodes = {}
        for (i, j), r in strict.items():
            s = ref.sign(ref.det(r["ui"], r["uj"]))
            nodes[(i, j)] = s
            nodes[(j, i)] = -s
        assert {nd: S.nodes[nd]["sense"] for nd in S.nodes} == nodes
        for nd in S.nodes:
            i, j = nd
            r = strict[(min(i, j), max(i, j))]
            assert S.nodes[nd]["direction"] == ("ccw" if S.nodes[nd]["sense"] > 0 else "cw")
            assert all(map(close, S.nodes[nd]["rho_interval"], r["rho_interval"]))
        scale = ft.Polygon(coords).diameter
        for a in S.nodes:
            for b in S.nodes:
                if a[1] != b[0] or b[1] == a[0] or nodes[a] != nodes[b]:
                    assert not S.has_edge(a, b)
                    continue
                rng = _landing_range(strict, a[0], a[1], b[1])
                if S.has_edge(a, b):
                    assert S.edges[a, b]["tracker"] == b[1]
                    assert rng[1] - rng[0] >= -1e-9 * scale, (a, b, rng)
                    got = S.edges[a, b]["landing_range"]
                    assert abs(got[0] - rng[0]) <= 1e-9 * scale
                    assert abs(got[1] - rng[1]) <= 1e-9 * scale
                else:
                    assert rng[1] - rng[0] <= 1e-9 * scale, (a, b, rng)


@pytest.mark.parametrize("make", [ft.arc_over_long_edge, ft.pizza_slice])
@pytest.mark.parametrize("n", [7, 24])
def test_adversarial_families_exits_and_pairs_exact(make: Any, n: int) -> None:
    """SPEC 4/5's adversarial families (exits that do not advance monotonically): every
    exit method and every pairing method against the exact brute force."""
    P = make(n)
    coords = P.vertices.tolist()
    v = ref.canonical(coords)
    for method in ("auto", "binary_search", "sweep", "bvh", "scan"):
        for s in ft.edge_shadows(P, method):  # type: ignore[arg-type]
            for ex, right in ((s.exit_left, False), (s.exit_right, True)):
                pt, _ = ref.endpoint_exit(v, s.edge, right)
                assert (ex.edge, ex.at_vertex) == ref.exit_edge_halfopen(v, pt), method
    check_pairing(coords)


@settings(max_examples=150, deadline=None)
@given(
    st.floats(0.05, 1.5),
    st.floats(1.0, 10.0),
    st.floats(0.1, 0.9),
    st.floats(1.2, 3.0),
    st.integers(-2, 2),
)
def test_strict_rule_at_float_near_ties(th: float, bj: float, fa: float, fb: float, k: int) -> None:
    """SPEC 5 exactness: TV5-shaped quadrilaterals built so that a_i = b_j cos(theta) up to
    rounding, then nudged by k ulps: the strict pair {0, 2} exists exactly when exact
    arithmetic on the input floats says so, for every method."""
    c, s = math.cos(th), math.sin(th)
    ai = bj * c
    for _ in range(abs(k)):
        ai = math.nextafter(ai, math.inf if k > 0 else -math.inf)
    pts = [(ai, 0.0), (ai * fb, 0.0), (bj * c, bj * s), (bj * fa * c, bj * fa * s)]
    try:
        P = ft.Polygon(pts)
    except ft.errors.InvalidPolygonError:
        assume(False)
    v = ref.canonical(pts)
    expected = ref.strict_pair(v, 0, 2) is not None if not P.input_reversed else None
    assume(expected is not None)
    for method in ("auto", "binary_search", "all_pairs"):
        assert ft.pairing_graph(P, method=method).has_edge(0, 2) == expected, method
