"""Protocols (SPEC 7): Algorithms 2.1 and 2.2, Lemma 2.11's exact cycle (TV2, acute and
obtuse), the robust triangle protocol of Theorem 2.14 (TV3, its start interval, obtuse
failure), grasp tests, Algorithm 3.1 and target rotations."""

from __future__ import annotations

import itertools
import json
import math
from typing import Any

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

import fingertrack as ft
from fingertrack.errors import InvalidGripError, InvalidInputError, NotConvexError
from fingertrack.testing import acute_triangles, convex_polygons, obtuse_triangles, triangles

pr = ft.protocols


def world_contacts_by_finger(plan: Any) -> list[dict[int, np.ndarray]]:
    out = []
    for s in plan.steps:
        w = s.start_contacts_world()
        out.append({f: w[r] for r, (f, _e) in enumerate([*s.fixed, s.tracker])})
    return out


# --------------------------------------------------------------------------------------------
# Lemma 2.11: the exact 3-cycle
# --------------------------------------------------------------------------------------------
def test_tv2_exact_cycle(vectors: dict[str, Any]) -> None:
    v = vectors["TV2_exact_3cycle"]
    T = ft.Polygon(v["triangle"])
    plan = pr.exact_cycle(T, g0=v["g0"], alpha=v["alpha"])
    rot = [s.rotation for s in plan.steps]
    assert rot == pytest.approx([v["alpha"], v["beta"], v["gamma"]], abs=1e-9)
    assert plan.total_rotation == pytest.approx(v["net_rotation"], abs=1e-9)
    np.testing.assert_allclose(plan.steps[0].grip_centre_end, v["g1"], atol=1e-9)
    np.testing.assert_allclose(plan.steps[1].grip_centre_end, v["g2"], atol=1e-9)
    np.testing.assert_allclose(plan.steps[2].grip_centre_end, v["g0"], atol=1e-9)
    c0 = v["contacts0"]
    # step 1: fixed P (AB), Q (CA), tracker M (BC); step 2: fixed P, M, track Q; step 3: Q, M
    s0, s1, s2 = plan.steps
    assert s0.edges == (0, 2, 1) and s1.edges == (0, 1, 2) and s2.edges == (2, 1, 0)
    np.testing.assert_allclose(s0.start_contacts, [c0["P"], c0["Q"], c0["M"]], atol=1e-9)
    # every contact returns to its start (object frame)
    end = {e: p for e, p in zip(s2.edges, s2.end_contacts, strict=True)}
    start = {e: p for e, p in zip(s0.edges, s0.start_contacts, strict=True)}
    for e in range(3):
        np.testing.assert_allclose(end[e], start[e], atol=1e-9)
    # the two fixed fingers of each step stay put in the world
    for s in plan.steps:
        np.testing.assert_allclose(
            s.start_contacts_world()[:2], s.end_contacts_world()[:2], atol=1e-9
        )


@given(st.one_of(acute_triangles(500), obtuse_triangles(500)), st.floats(0.05, 0.95))
def test_exact_cycle_returns_every_contact_acute_and_obtuse(coords: Any, w: float) -> None:
    T = ft.Polygon(coords)
    inc, _ = pr._incircle(T)
    # a grip centre between the incentre and the centroid: its feet are on the edges
    g0 = w * inc + (1 - w) * T.vertices.mean(axis=0)
    assume(all(0 < pr._foot_param(T, e, g0) < 1 for e in range(3)))
    plan = pr.exact_cycle(T, g0=g0)
    scale = T.diameter
    s0, s2 = plan.steps[0], plan.steps[-1]
    end = {e: p for e, p in zip(s2.edges, s2.end_contacts, strict=True)}
    start = {e: p for e, p in zip(s0.edges, s0.start_contacts, strict=True)}
    for e in range(3):
        np.testing.assert_allclose(end[e], start[e], atol=1e-9 * scale)
    # small alpha > 0 with g0 inside: (alpha, beta, gamma) ~ barycentric coordinates of g0,
    # all positive
    small = pr.exact_cycle(T, g0=g0, alpha=plan.info["alpha"] / 100)
    assert all(s.rotation > 0 for s in small.steps)
    assert small.total_rotation > 0
    # the cycle repeats: replay 3 laps, the contacts on the part repeat
    tr = ft.replay(T, plan, laps=3, samples_per_step=4)
    assert tr.phi[-1] == pytest.approx(3 * plan.total_rotation, abs=1e-9)


def test_exact_cycle_errors() -> None:
    T = ft.Polygon([[0, 0], [6, 0], [2, 5]])
    with pytest.raises(InvalidGripError, match="off the edge"):
        pr.exact_cycle(T, g0=(5.9, 4.0))
    with pytest.raises(InvalidInputError, match="edges="):
        pr.exact_cycle(ft.Polygon([[0, 0], [4, 0], [5, 3], [1, 4]]))
    with pytest.raises(InvalidGripError, match="alpha"):
        pr.exact_cycle(T, g0=(2.5, 1.61), alpha=3.0)


# --------------------------------------------------------------------------------------------
# Theorem 2.14: the robust triangle protocol
# --------------------------------------------------------------------------------------------
def test_tv3_robust_protocol(vectors: dict[str, Any]) -> None:
    v = vectors["TV3_robust_3cycle"]
    T = ft.Polygon(vectors["TV2_exact_3cycle"]["triangle"])
    plan = pr.robust_triangle(T, laps=2)
    assert plan.ok
    np.testing.assert_allclose(plan.steps[0].grip_centre_start, v["X0"], atol=1e-9)
    assert plan.info["x_star"] == pytest.approx(v["tangent_lengths"]["xA"], abs=1e-9)
    for s, c in zip(plan.steps, v["blocked_configs"] * 2, strict=True):
        assert s.rotation == pytest.approx(c["rotation"], abs=1e-9)
        np.testing.assert_allclose(s.grip_centre_end, c["G_obj"], atol=1e-9)
        assert s.termination == "block"
    # G lands on CA, BC, AB: the edge of the leading fixed contact
    assert [s.fixed[1][1] for s in plan.steps[:3]] == [c["G_edge"] for c in v["blocked_configs"]]
    assert plan.total_rotation == pytest.approx(2 * v["total_rotation"], abs=1e-9)
    iv = plan.info["start_interval"]
    lo, hi = v["valid_start_interval_for_AX0"]
    assert (iv.lo, iv.hi) == pytest.approx((lo, hi), abs=1e-9)
    assert not iv.closed_lo and not iv.closed_hi
    # landing distances x_{k+1} = l_k - x_k
    x = plan.info["x_star"]
    assert hi == pytest.approx(2 * x, abs=1e-9)


def test_robust_start_interval_is_sharp(vectors: dict[str, Any]) -> None:
    T = ft.Polygon(vectors["TV2_exact_3cycle"]["triangle"])
    iv = pr.robust_start_interval(T)
    for x0 in np.linspace(iv.lo, iv.hi, 9)[1:-1]:
        plan = pr.robust_triangle(T, x0=float(x0), laps=4)
        assert plan.ok, plan.failure
        # 6-periodic: x -> 2x* - x every lap
        np.testing.assert_allclose(
            plan.steps[5].grip_centre_end, plan.steps[0].grip_centre_start, atol=1e-9
        )
    # just outside the upper end the run fails within two laps
    bad = pr.robust_triangle(T, x0=iv.hi + 0.05, laps=2)
    assert not bad.ok


@given(acute_triangles(300), st.floats(0.02, 0.98), st.sampled_from(["ccw", "cw"]))
def test_robust_interval_matches_simulation(coords: Any, u: float, d: str) -> None:
    T = ft.Polygon(coords)
    iv = pr.robust_start_interval(T, d)
    assert iv is not None
    c = float(np.linalg.norm(T.vertices[1] - T.vertices[0]))
    x0 = u * c
    margin = 1e-6 * T.diameter
    assume(abs(x0 - iv.lo) > margin and abs(x0 - iv.hi) > margin)
    plan = pr.robust_triangle(T, x0=x0, direction=d, laps=2)
    assert plan.ok == (x0 in iv)
    if plan.ok:
        # each robust step rotates by exactly its apex angle; a lap turns by pi
        ang = pr._angles_of(T)
        order = [0, 2, 1] if d == "ccw" else [1, 2, 0]
        sign = 1 if d == "ccw" else -1
        for s, m in zip(plan.steps, order * 2, strict=True):
            assert s.rotation == pytest.approx(sign * ang[m], abs=1e-9)
        assert abs(plan.total_rotation) == pytest.approx(2 * math.pi, abs=1e-9)


@given(obtuse_triangles(300), st.floats(0.01, 0.99), st.sampled_from(["ccw", "cw"]))
def test_obtuse_robust_run_fails_within_one_lap(coords: Any, u: float, d: str) -> None:
    T = ft.Polygon(coords)
    assert pr.robust_start_interval(T, d) is None
    c = float(np.linalg.norm(T.vertices[1] - T.vertices[0]))
    plan = pr.robust_triangle(T, x0=u * c, direction=d, laps=5)
    assert not plan.ok
    assert plan.failure.step <= 2  # within the first lap of three steps
    assert len(plan.steps) == plan.failure.step


def test_right_triangle_has_no_robust_interval() -> None:
    assert pr.robust_start_interval(ft.Polygon([[0, 0], [4, 0], [0, 3]])) is None


# --------------------------------------------------------------------------------------------
# Algorithms 2.1 and 2.2
# --------------------------------------------------------------------------------------------
def test_algorithm_21_tracks_with_every_finger_in_turn() -> None:
    T = ft.Polygon([[0, 0], [6, 0], [2, 5]])
    plan = pr.three_finger(T, steps=9)
    assert plan.ok
    assert [s.tracker[0] for s in plan.steps] == [0, 1, 2] * 3  # not 0, 2, 0, 1, 2, ...
    # each finger stays on its edge; with the robust rule the object turns clockwise by pi
    # per lap, each step by its apex angle (v1, v2, v0)
    assert {f: e for s in plan.steps for f, e in [*s.fixed, s.tracker]} == {0: 2, 1: 0, 2: 1}
    ang = pr._angles_of(T)
    assert [s.rotation for s in plan.steps[:3]] == pytest.approx(
        [-ang[1], -ang[2], -ang[0]], abs=1e-9
    )
    assert plan.total_rotation == pytest.approx(-3 * math.pi, abs=1e-9)
    # fixed fingers never move in the world during a step; the trackers take over in place
    for s in plan.steps:
        np.testing.assert_allclose(
            s.start_contacts_world()[:2], s.end_contacts_world()[:2], atol=1e-9
        )
    w = world_contacts_by_finger(plan)
    for a, s in zip(w[1:], plan.steps[:-1], strict=True):
        end = s.end_contacts_world()
        for r, (f, _e) in enumerate([*s.fixed, s.tracker]):
            np.testing.assert_allclose(a[f], end[r], atol=1e-9)
    tr = ft.replay(T, plan, samples_per_step=5)
    assert tr.phi[-1] == pytest.approx(plan.total_rotation, abs=1e-12)


def test_algorithm_21_with_a_target_and_other_rules() -> None:
    T = ft.Polygon([[0, 0], [6, 0], [2, 5]])
    plan = pr.three_finger(T, target=2.0, termination="fraction", fraction=0.5, direction="ccw")
    assert plan.ok and plan.total_rotation == pytest.approx(2.0, abs=1e-12)
    assert plan.steps[-1].termination == "target"
    plan = pr.three_finger(T, steps=4, termination="angle", angle=0.2)
    assert plan.ok and [s.rotation for s in plan.steps] == pytest.approx([-0.2] * 4)
    too_far = pr.three_finger(T, steps=1, termination="angle", angle=2.5)
    assert not too_far.ok and too_far.failure.reason is not None
    with pytest.raises(InvalidInputError, match="termination"):
        pr.three_finger(T, termination="jam")
    with pytest.raises(InvalidInputError, match="triangle"):
        pr.three_finger(ft.Polygon([[0, 0], [4, 0], [5, 3], [1, 4]]))


def test_algorithm_22_roles_rotate_through_four_fingers() -> None:
    T = ft.Polygon([[0, 0], [6, 0], [2, 5]])
    plan = pr.four_finger(T, steps=12)
    assert plan.ok and plan.fingers == 4
    roles: dict[int, list[str]] = {f: [] for f in range(4)}
    for s in plan.steps:
        roles[s.tracker[0]].append("push")
        for f, _ in s.fixed:
            roles[f].append("fixed")
        roles[s.free].append("free")
    # every finger cycles push, fixed, fixed, free (in some phase); f3 is freed again
    pattern = ["push", "fixed", "fixed", "free"]
    for f, seq in roles.items():
        k = seq.index("push")
        assert all(seq[i] == pattern[(i - k) % 4] for i in range(len(seq))), (f, seq)
    # the released finger is the one fixed longest, and the free finger is placed exactly
    # where the next step's tracker must be (the foot of the grip centre on that edge)
    for s, nxt in zip(plan.steps, plan.steps[1:], strict=False):
        h = s.handoff
        assert h["release"] == nxt.free and h["place"]["finger"] == nxt.tracker[0]
        assert h["place"]["edge"] == nxt.tracker[1]
        np.testing.assert_allclose(h["place"]["point"], nxt.start_contacts[2], atol=1e-9)
        assert s.fixed[0][0] == h["release"]
    # robust rule with this hand-off order: counter-clockwise, pi per three steps
    assert plan.total_rotation == pytest.approx(4 * math.pi, abs=1e-9)
    json.dumps(plan.to_dict())


def test_paper_release_index_mod_3_never_frees_f3_again() -> None:
    free = 3
    freed = []
    for _ in range(12):
        free = (free + 1) % 3  # the printed Algorithm 2.2: t = l; l = (l + 1) mod 3
        freed.append(free)
    assert 3 not in freed
    free = 3
    freed = []
    for _ in range(12):
        free = (free + 3) % 4  # the fix
        freed.append(free)
    assert set(freed) == {0, 1, 2, 3}


# --------------------------------------------------------------------------------------------
# grasps
# --------------------------------------------------------------------------------------------
@given(triangles(200), st.lists(st.floats(0.01, 0.99), min_size=4, max_size=4))
def test_three_fingers_never_force_closure_four_can_be(coords: Any, s: list[float]) -> None:
    T = ft.Polygon(coords)

    def at(e: int, u: float) -> np.ndarray:
        a, b = T.edge(e)
        return a + u * (b - a)

    three = [(0, at(0, s[0])), (1, at(1, s[1])), (2, at(2, s[2]))]
    assert not pr.force_closure(T, three)
    four = [*three, (0, at(0, s[3]))]
    fc = pr.force_closure(T, four)
    lp = _lp_force_closure(T, four)
    if lp is not None:
        assert fc == lp


def _lp_force_closure(P: ft.Polygon, contacts: list[Any]) -> bool | None:
    """Independent check with scipy's LP (skipped without scipy): the wrenches positively
    span R^3 iff lambda >= 1 with W lambda = 0 is feasible and W has rank 3."""
    try:
        from scipy.optimize import linprog
    except ImportError:
        return None
    W = []
    for e, x in contacts:
        a, b = P.edge(e)
        d = b - a
        n = np.array([-d[1], d[0]]) / np.hypot(*d)
        W.append([n[0], n[1], x[0] * n[1] - x[1] * n[0]])
    W = np.array(W).T
    if np.linalg.matrix_rank(W, tol=1e-9) < 3:
        return False
    res = linprog(np.zeros(W.shape[1]), A_eq=W, b_eq=np.zeros(3), bounds=[(1, None)] * W.shape[1])
    return bool(res.status == 0)


def test_force_closure_two_on_one_edge_straddling_the_foot() -> None:
    T = ft.Polygon([[0, 0], [6, 0], [2, 5]])
    g = ft.Grip(T, fixed=[(0, (2.5, 0)), (2, (0.9, 2.25))], tracker=1)
    P, Q, M = g.contacts(0.0)
    assert pr.equilibrium_grasp(T, [(0, P), (2, Q), (1, M)], tol=1e-12)
    assert not pr.force_closure(T, [(0, P), (2, Q), (1, M)])
    assert pr.force_closure(T, [(0, (2.0, 0)), (0, (3.0, 0)), (2, Q), (1, M)])


def test_equilibrium_grasp_exact() -> None:
    R = ft.Polygon([[0, 0], [4, 0], [0, 4]])
    assert pr.equilibrium_grasp(R, [(0, (1, 0)), (1, (2, 2)), (2, (0, 1))])
    assert not pr.equilibrium_grasp(R, [(0, (1.5, 0)), (1, (2, 2)), (2, (0, 1))])


# --------------------------------------------------------------------------------------------
# Algorithm 3.1
# --------------------------------------------------------------------------------------------
def test_equilibrium_triples_and_transition_graph(vectors: dict[str, Any]) -> None:
    T = ft.Polygon([[0, 0], [6, 0], [2, 5]])
    assert pr.equilibrium_triples(T) == [(0, 1, 2)]
    H = ft.Polygon(vectors["TV4_hexagon_integer"]["vertices_ccw"])
    V = pr.equilibrium_triples(H)
    assert (0, 2, 4) in V
    S = pr.transition_graph(H)
    assert set(S.nodes) == set(V)
    for u, w, data in S.edges(data=True):
        if u != w:
            assert len(set(u) & set(w)) == 2 and tuple(sorted(set(u) & set(w))) == data["kept"]
            # the hand-off point has its feet on all four edges
            for e in set(u) | set(w):
                assert -1e-9 <= pr._foot_param(H, e, data["handoff"]) <= 1 + 1e-9
    with pytest.raises(NotConvexError):
        pr.equilibrium_triples(ft.Polygon([[0, 0], [4, 0], [4, 4], [2, 1], [0, 4]]))


@given(convex_polygons(3, 6))
def test_equilibrium_triples_match_brute_force(coords: Any) -> None:
    """V (exact clipping) against a float grid search for a common point of the shadows."""
    P = ft.Polygon(coords)
    V = set(pr.equilibrium_triples(P))
    v = P.vertices
    lo, hi = v.min(axis=0), v.max(axis=0)
    xs = np.linspace(lo[0], hi[0], 60)
    ys = np.linspace(lo[1], hi[1], 60)
    X, Y = np.meshgrid(xs, ys)
    pts = np.c_[X.ravel(), Y.ravel()]
    inside = np.ones(len(pts), bool)
    for e in range(P.n):
        a, b = P.edge(e)
        d = b - a
        inside &= (d[0] * (pts[:, 1] - a[1]) - d[1] * (pts[:, 0] - a[0])) >= 0
    pts = pts[inside]

    def slab(e: int) -> np.ndarray:
        a, b = P.edge(e)
        d = b - a
        s = (pts - a) @ d / (d @ d)
        return (s >= 0) & (s <= 1)

    slabs = [slab(e) for e in range(P.n)]
    for t in V:
        assert pr._positively_span3(P, *t)
    for i in range(P.n):
        for j in range(i + 1, P.n):
            for k in range(j + 1, P.n):
                if (slabs[i] & slabs[j] & slabs[k]).any() and pr._positively_span3(P, i, j, k):
                    assert (i, j, k) in V


@pytest.mark.parametrize("target", [0.7, 3.0, 10.0, -2.0])
def test_polygon_rotation_reaches_the_target(vectors: dict[str, Any], target: float) -> None:
    H = ft.Polygon(vectors["TV4_hexagon"]["vertices_ccw"])
    plan = pr.polygon_rotation(H, target)
    assert plan.ok
    assert plan.total_rotation == pytest.approx(target, abs=1e-9)
    assert len(plan.steps) == 3 * plan.info["cycles"]
    tr = ft.replay(H, plan, samples_per_step=4)
    assert tr.phi[-1] == pytest.approx(target, abs=1e-9)
    # the grip centre returns after every cycle: the contacts on the part repeat
    g0 = plan.steps[0].grip_centre_start
    for s in plan.steps[2::3]:
        np.testing.assert_allclose(s.grip_centre_end, g0, atol=1e-9)
    json.dumps(plan.to_dict())


@pytest.mark.parametrize("start", [(0, 2, 5), (1, 2, 4), (1, 3, 4), (1, 3, 5)])
def test_polygon_rotation_walks_the_transition_graph(
    vectors: dict[str, Any], start: tuple[int, int, int]
) -> None:
    H = ft.Polygon(vectors["TV4_hexagon"]["vertices_ccw"])
    S = pr.transition_graph(H)
    plan = pr.polygon_rotation(H, 4.0, start=start)
    path = plan.info["path"]
    assert path[0] == start and len(path) > 1 and plan.fingers == 4
    assert all(S.has_edge(u, w) for u, w in itertools.pairwise(path))
    assert plan.total_rotation == pytest.approx(4.0, abs=1e-9)
    # every step's grip is on the current triple; the hand-offs place the fourth finger on
    # the new edge at the foot of the grip centre and release the finger of the dropped edge
    handoffs = [s for s in plan.steps if s.handoff]
    assert len(handoffs) == len(path) - 1
    for s, (u, w) in zip(handoffs, itertools.pairwise(path), strict=True):
        h = s.handoff
        (new_edge,) = set(w) - set(u)
        assert h["place"]["edge"] == new_edge
        assert -1e-9 <= pr._foot_param(H, new_edge, s.grip_centre_end) <= 1 + 1e-9
        np.testing.assert_allclose(
            h["place"]["point"], pr._foot(H, new_edge, s.grip_centre_end), atol=1e-12
        )
    hop = 0
    for s in plan.steps:
        assert set(s.edges) == set(path[hop])
        if s.handoff:
            hop += 1
    assert hop == len(path) - 1
    tr = ft.replay(H, plan, samples_per_step=3)
    assert tr.phi[-1] == pytest.approx(4.0, abs=1e-9)
    json.dumps(plan.to_dict())
