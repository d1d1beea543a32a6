"""The pairing graph in Python (SPEC 5, 9): networkx structure, attributes, methods, errors.

Independent references: the triangle rule (strict pairs of a triangle are the adjacent
pairs at its acute vertices, decided with exact integers), and the apex, wedge angle and
intervals recomputed in numpy from the definitions.
"""

from __future__ import annotations

import math

import networkx as nx
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import fingertrack as ft
from fingertrack import errors
from fingertrack.testing import convex_polygons, lattice_convex_polygons, simple_polygons, triangles

HEX = [[12, 0], [102, 0], [108, 15], [48, 90], [36, 90], [4, 10]]  # TV4 x 20


def test_structure_and_attributes(vectors: dict) -> None:
    tv4 = vectors["TV4_hexagon_integer"]
    G = ft.pairing_graph(tv4["vertices_ccw"])
    assert isinstance(G, nx.Graph) and not G.is_directed()
    assert list(G.nodes) == list(range(6))
    np.testing.assert_allclose([G.nodes[k]["length"] for k in range(6)], tv4["edge_lengths"])
    assert sorted(G.edges) == [(0, 2), (0, 4), (2, 4)]
    assert G.graph["rule"] == "strict" and G.graph["method"] == "auto"
    assert isinstance(G.graph["polygon"], ft.Polygon)
    ref = {(p["i"], p["j"]): p for p in tv4["pairs"]}
    for i, j, attrs in G.edges(data=True):
        p = ref[(min(i, j), max(i, j))]
        assert attrs["strict"] and not attrs["parallel"] and not attrs["adjacent"]
        assert isinstance(attrs["apex"], tuple) and isinstance(attrs["theta"], float)
        np.testing.assert_allclose(attrs["apex"], p["apex"], atol=1e-12)
        np.testing.assert_allclose(attrs["rho_interval"], p["rho_interval"], rtol=1e-12)
        np.testing.assert_allclose(attrs["length_interval"], p["perp_length_interval"], rtol=1e-12)
        lo, hi = min(i, j), max(i, j)
        np.testing.assert_allclose(attrs["ranges"][lo], (p["a_i"], p["b_i"]), rtol=1e-12)
        np.testing.assert_allclose(attrs["ranges"][hi], (p["a_j"], p["b_j"]), rtol=1e-12)


def test_literal_graph_has_parallel_and_adjacent_pairs(vectors: dict) -> None:
    tv4 = vectors["TV4_hexagon_integer"]
    L = ft.pairing_graph(tv4["vertices_ccw"], rule="literal")
    ref = {(p["i"], p["j"]): p for p in tv4["pairs"] if p["literal_Def33"]}
    assert set(L.edges) == set(ref)
    for (i, j), p in ref.items():
        a = L.edges[i, j]
        assert a["parallel"] == p["parallel"] and a["adjacent"] == p["adjacent"]
        if p["parallel"]:
            assert a["apex"] is None and a["theta"] is None and a["ranges"] is None
        assert (a["rho_interval"] is None) == (p["rho_interval"] is None)
        assert a["strict"] == (p["rho_interval"] is not None)
    R = ft.pairing_graph(tv4["vertices_ccw"], rule="literal", restricted=True)
    assert set(R.edges) == {e for e, p in ref.items() if not p["parallel"]}


def test_tv5_is_literal_but_not_strict(vectors: dict) -> None:
    tv5 = vectors["TV5_prop32_counterexample"]
    i, j = tv5["edges"]
    L = ft.pairing_graph(tv5["vertices"], rule="literal")
    assert L.has_edge(i, j) and not L.edges[i, j]["strict"]
    assert L.edges[i, j]["rho_interval"] is None
    assert L.edges[i, j]["theta"] == pytest.approx(tv5["theta"], rel=1e-12)
    assert not ft.pairing_graph(tv5["vertices"]).has_edge(i, j)


@given(triangles())
def test_triangle_strict_pairs_are_the_acute_corners(t: np.ndarray) -> None:
    P = ft.Polygon(t)
    v = [tuple(int(c) for c in p) for p in P.vertices.tolist()]
    expected = set()
    for k in range(3):
        a, b, c = v[k], v[(k - 1) % 3], v[(k + 1) % 3]
        dot = (b[0] - a[0]) * (c[0] - a[0]) + (b[1] - a[1]) * (c[1] - a[1])
        if dot > 0:  # acute at v_k: edges k-1 and k meet there
            expected.add(tuple(sorted(((k - 1) % 3, k))))
    G = ft.pairing_graph(P)
    assert {tuple(sorted(e)) for e in G.edges} == expected
    for i, j, a in G.edges(data=True):
        assert a["adjacent"]
        shared = j if j == (i + 1) % 3 else i
        assert a["apex"] == tuple(P.vertices[shared].tolist())
        assert a["rho_interval"][0] == 0.0


def _line_intersection(p: np.ndarray, d: np.ndarray, q: np.ndarray, e: np.ndarray) -> np.ndarray:
    s = np.linalg.solve(np.column_stack([d, -e]), q - p)
    return p + s[0] * d


@given(st.one_of(convex_polygons(), lattice_convex_polygons(3, 40)))
def test_metrics_recomputed_from_the_definitions(coords: np.ndarray) -> None:
    P = ft.Polygon(coords)
    v = np.asarray(P.vertices, dtype=float)
    scale = P.diameter
    n = P.n
    G = ft.pairing_graph(P)
    for i, j, a in G.edges(data=True):
        pi, pj = v[i], v[j]
        di, dj = v[(i + 1) % n] - pi, v[(j + 1) % n] - pj
        ni, nj = np.array([-di[1], di[0]]), np.array([-dj[1], dj[0]])
        # the wedge angle is pi minus the angle between the inward normals
        theta = math.pi - math.atan2(abs(ni[0] * nj[1] - ni[1] * nj[0]), float(np.dot(ni, nj)))
        assert a["theta"] == pytest.approx(theta, abs=1e-12)
        assert a["theta"] <= math.pi / 2  # exactly below; f64 may round up to it
        if not 1e-3 < theta < math.pi / 2 - 1e-6:
            continue  # a far apex or a nearly right wedge: ill-conditioned in plain f64
        apex = _line_intersection(pi, di, pj, dj)
        if not a["adjacent"]:
            np.testing.assert_allclose(a["apex"], apex, atol=1e-7 * scale, rtol=1e-7)
        dist_i = sorted(np.linalg.norm(np.array([pi, pi + di]) - a["apex"], axis=1))
        dist_j = sorted(np.linalg.norm(np.array([pj, pj + dj]) - a["apex"], axis=1))
        tol = 1e-7 * max(scale, max(dist_i[1], dist_j[1]))
        lo = max(dist_i[0], dist_j[0]) / math.cos(theta)
        hi = min(dist_i[1], dist_j[1])
        assert a["rho_interval"][0] == pytest.approx(lo, abs=tol)
        assert a["rho_interval"][1] == pytest.approx(hi, abs=tol)
        assert lo <= hi + tol
        lo_l, hi_l = a["length_interval"]
        assert lo_l == pytest.approx(a["rho_interval"][0] * math.sin(theta), abs=tol)
        assert hi_l == pytest.approx(a["rho_interval"][1] * math.sin(theta), abs=tol)


@given(lattice_convex_polygons(3, 60), st.sampled_from(["strict", "literal"]), st.booleans())
def test_every_method_gives_the_same_graph(coords: np.ndarray, rule: str, restricted: bool) -> None:
    P = ft.Polygon(coords)
    a = ft.pairing_table(P, rule, "binary_search", restricted)  # type: ignore[arg-type]
    b = ft.pairing_table(P, rule, "all_pairs", restricted)  # type: ignore[arg-type]
    c = ft.pairing_table(P, rule, "auto", restricted)  # type: ignore[arg-type]
    for name in ("i", "j", "adjacent", "parallel", "strict"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
        assert np.array_equal(getattr(a, name), getattr(c, name)), name
    for name in ("apex", "theta", "rho_interval", "length_interval", "range_i", "range_j"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)


@given(simple_polygons(), st.integers(0, 40))
def test_relabelling_maps_pairs(coords: np.ndarray, roll: int) -> None:
    P = ft.Polygon(coords)
    R = ft.Polygon(np.roll(coords, roll, axis=0))
    # canonical edge i of R is canonical edge (i + shift) % n of P
    shift = P.vertices.tolist().index(R.vertices[0].tolist())
    n = P.n
    for rule in ("strict", "literal"):
        gp = {frozenset(e) for e in ft.pairing_graph(P, rule).edges}  # type: ignore[arg-type]
        gr = ft.pairing_graph(R, rule).edges  # type: ignore[arg-type]
        assert {frozenset(((i + shift) % n, (j + shift) % n)) for i, j in gr} == gp


def test_table_columns() -> None:
    t = ft.pairing_table(HEX, rule="literal")
    assert len(t) == 12
    assert t.i.dtype == np.int64 and t.strict.dtype == np.bool_
    assert t.apex.shape == (12, 2) and t.theta.shape == (12,)
    assert (t.i < t.j).all()
    assert t.pairs() == sorted(t.pairs())
    assert np.isnan(t.apex[t.parallel]).all() and not np.isnan(t.apex[~t.parallel]).any()
    assert np.isnan(t.rho_interval[~t.strict]).all()
    with pytest.raises(ValueError, match="read-only"):
        t.theta[0] = 0.0


def test_errors() -> None:
    concave = [[0, 0], [4, 0], [4, 4], [2, 1], [0, 4]]
    with pytest.raises(errors.NotConvexError, match='"binary_search" needs a convex polygon'):
        ft.pairing_graph(concave, method="binary_search")
    assert ft.pairing_graph(concave, method="all_pairs").number_of_nodes() == 5
    with pytest.raises(errors.InvalidInputError, match="rule must be"):
        ft.pairing_graph(HEX, rule="loose")  # type: ignore[arg-type]
    with pytest.raises(errors.InvalidInputError, match="method must be"):
        ft.pairing_graph(HEX, method="fast")  # type: ignore[arg-type]
    with pytest.raises(errors.InvalidInputError, match="min_theta must be a finite angle"):
        ft.pairing_graph(HEX, min_theta=-1.0)
    with pytest.raises(errors.TooFewVerticesError):
        ft.pairing_graph([[0, 0], [1, 1]])


def test_min_theta_filters_narrow_wedges() -> None:
    T = [[0, 0], [6, 0], [2, 5]]
    thetas = sorted(a["theta"] for *_, a in ft.pairing_graph(T).edges(data=True))
    G = ft.pairing_graph(T, min_theta=thetas[0] + 1e-9)
    assert sorted(a["theta"] for *_, a in G.edges(data=True)) == thetas[1:]


def test_adversarial_families_agree() -> None:
    for P in (ft.arc_over_long_edge(200), ft.pizza_slice(200)):
        a = ft.pairing_table(P, "literal", "binary_search")
        b = ft.pairing_table(P, "literal", "all_pairs")
        assert a.pairs() == b.pairs()
        assert len(a) <= 3 * P.n
