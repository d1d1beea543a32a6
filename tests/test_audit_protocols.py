"""Audit of SPEC 7 (protocols as data): every step of every plan is re-simulated in the
world frame (tests/test_audit_ref.py): the step's two fixed fingers are world points, the
pose at each sampled angle solves their two contact constraints, and then

* the plan's start and end poses are those of the simulation,
* every foot (both fixed fingers and the tracker at the foot of the grip centre) stays on
  its closed edge throughout the step,
* the fixed fingers do not move in the world, and the tracker starts at the foot of G,
* fingers keep their world points across step boundaries (a finger in contact never jumps),
* a finger placed by a hand-off is where the next step's tracker starts,
* the rotation of each step is the change of pose, and poses chain without gaps.

Applied to Algorithm 2.1 / 2.2, the robust triangle protocol, the robust protocol on every
certified cycle of the long-cycle fixtures (m = 5..9, four fingers), and Algorithm 3.1's
target rotations on random convex parts. The role rules (SPEC 7) are checked from the data:
Algorithm 2.1's tracker cycles through the three fingers, Algorithm 2.2 frees the finger
that has been fixed longest.
"""

from __future__ import annotations

import json
import math
from importlib import import_module
from pathlib import Path
from typing import Any

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import fingertrack as ft
from fingertrack.testing import acute_triangles

ref = import_module("fingertrack_audit_ref")  # tests/test_audit_ref.py, see conftest.py


def _world(pose: dict, p: Any) -> tuple[float, float]:
    q = ref.apply(ref.rot(pose["phi"]), p)
    return (q[0] + pose["t"][0], q[1] + pose["t"][1])


def check_equilibrium(v: list, roles: tuple, contacts: Any, phi: float) -> None:
    """Three frictionless contacts along the world inward normals balance force and
    torque with non-negative magnitudes (a quasi-static physics check)."""
    import numpy as np

    n = len(v)
    pts = np.asarray(contacts, dtype=float)
    ref_pt = pts.mean(axis=0)
    size = max(np.abs(pts - ref_pt).max(), 1e-300)
    cols = []
    for e, p in zip(roles, pts, strict=True):
        d = (v[(e + 1) % n][0] - v[e][0], v[(e + 1) % n][1] - v[e][1])
        h = math.hypot(*d)
        nw = ref.apply(ref.rot(phi), (-d[1] / h, d[0] / h))
        r = (p - ref_pt) / size
        cols.append((nw[0], nw[1], r[0] * nw[1] - r[1] * nw[0]))
    _, sv, vt = np.linalg.svd(np.array(cols).T)
    f = vt[-1] if vt[-1].sum() > 0 else -vt[-1]
    assert sv[-1] <= 1e-7, "the three contact normals are not concurrent"
    assert (f >= -1e-7).all(), f"a contact would have to pull: {f}"


def check_plan(coords: Any, plan: Any, samples: int = 12) -> None:
    v = [tuple(map(float, p)) for p in ref.canonical(coords)]
    scale = max(math.dist(a, b) for a in v for b in v)
    tol = 1e-9 * scale
    d = plan.to_dict()
    steps = d["steps"]
    assert len(steps) == len(plan.steps)
    pos: dict[int, tuple[float, float]] = {}
    placed: dict[int, Any] = {}
    prev = None
    total = 0.0
    for s in steps:
        (f0, f1), tr = s["fixed"], s["tracker"]
        sp, ep = s["start_pose"], s["end_pose"]
        if prev is not None:
            assert sp["phi"] == prev["end_pose"]["phi"]
            assert math.dist(sp["t"], prev["end_pose"]["t"]) <= tol
        W = [_world(sp, p) for p in s["start_contacts"]]
        fixed = [(f0["edge"], W[0]), (f1["edge"], W[1])]
        for phi, pose in ((sp["phi"], sp), (ep["phi"], ep)):
            t, _, _ = ref.world_pose(v, fixed, phi)
            assert math.dist(t, pose["t"]) <= tol, (s["index"], "pose")
        assert ep["phi"] - sp["phi"] == pytest.approx(s["rotation"], abs=1e-12)
        total += s["rotation"]
        for q in range(samples + 1):
            phi = sp["phi"] + (ep["phi"] - sp["phi"]) * q / samples
            t, objs, G = ref.world_pose(v, fixed, phi)
            g = ref.apply(ref.rot(-phi), (G[0] - t[0], G[1] - t[1]))
            for e, p in ((f0["edge"], objs[0]), (f1["edge"], objs[1]), (tr["edge"], g)):
                par = ref.foot_param(v, e, p)
                assert -1e-9 <= par <= 1 + 1e-9, (s["index"], q, e, par)
            M = ref.apply(ref.rot(phi), ref.foot(v, tr["edge"], g))
            M = (M[0] + t[0], M[1] + t[1])
            check_equilibrium(v, (f0["edge"], f1["edge"], tr["edge"]), [W[0], W[1], M], phi)
            if q == 0:
                foot = ref.foot(v, tr["edge"], g)
                assert math.dist(foot, s["start_contacts"][2]) <= tol, (s["index"], "tracker")
                assert math.dist(ref.apply(ref.rot(phi), g), (G[0] - t[0], G[1] - t[1])) <= tol
                assert math.dist(g, s["grip_centre_start"]) <= tol
            if q == samples:
                assert math.dist(g, s["grip_centre_end"]) <= tol
        E = [_world(ep, p) for p in s["end_contacts"]]
        assert math.dist(E[0], W[0]) <= tol and math.dist(E[1], W[1]) <= tol
        starts = {f0["finger"]: W[0], f1["finger"]: W[1], tr["finger"]: W[2]}
        assert len(starts) == 3
        for finger, w in starts.items():
            if finger in pos:
                assert math.dist(pos[finger], w) <= tol, (s["index"], "finger jumped", finger)
            if finger in placed:
                assert math.dist(_world(sp, placed.pop(finger)), w) <= tol
        pos = {f0["finger"]: E[0], f1["finger"]: E[1], tr["finger"]: E[2]}
        h = s.get("handoff")
        if h is not None and h.get("place") is not None:
            assert h["place"]["finger"] not in pos
            placed[h["place"]["finger"]] = h["place"]["point"]
            ref_foot = ref.foot(v, h["place"]["edge"], h["place"]["point"])
            assert math.dist(ref_foot, h["place"]["point"]) <= tol  # on its edge's line
            assert -1e-9 <= ref.foot_param(v, h["place"]["edge"], h["place"]["point"]) <= 1 + 1e-9
            if h.get("release") is not None:
                pos.pop(h["release"], None)
        prev = s
    assert d["total_rotation"] == pytest.approx(total, abs=1e-12 * max(1, len(steps)))


def check_plan_replay(coords: Any, plan: Any, samples: int = 5) -> None:
    """SPEC 7: replay accepts a Plan; its trajectory is the plan, sampled: per step the
    role-ordered contact edges, the plan's start and end poses, the fixed fingers at the
    plan's world points, poses and the tracker from the world-frame simulation."""
    v = [tuple(map(float, p)) for p in ref.canonical(coords)]
    tol = 1e-9 * max(math.dist(a, b) for a in v for b in v)
    T = ft.replay(coords, plan, samples_per_step=samples)
    steps = plan.to_dict()["steps"]
    assert sorted(set(T.step.tolist())) == list(range(len(steps)))
    for b, s in enumerate(steps):
        idx = [q for q in range(len(T.step)) if T.step[q] == b]
        assert len(idx) == samples
        (f0, f1), tr = s["fixed"], s["tracker"]
        assert (T.contact_edges[idx] == [f0["edge"], f1["edge"], tr["edge"]]).all()
        assert T.phi[idx[0]] == pytest.approx(s["start_pose"]["phi"], abs=1e-12)
        assert T.phi[idx[-1]] == pytest.approx(s["end_pose"]["phi"], abs=1e-12)
        W = [_world(s["start_pose"], p) for p in s["start_contacts"]]
        fixed = [(f0["edge"], W[0]), (f1["edge"], W[1])]
        for q in idx:
            phi = float(T.phi[q])
            t, _, G = ref.world_pose(v, fixed, phi)
            assert math.dist(t, T.t[q]) <= tol
            assert math.dist(T.contacts[q][0], W[0]) <= tol
            assert math.dist(T.contacts[q][1], W[1]) <= tol
            g = ref.apply(ref.rot(-phi), (G[0] - t[0], G[1] - t[1]))
            M = ref.apply(ref.rot(phi), ref.foot(v, tr["edge"], g))
            assert math.dist(T.contacts[q][2], (M[0] + t[0], M[1] + t[1])) <= tol


@settings(max_examples=15, deadline=None)
@given(acute_triangles(1000))
def test_triangle_algorithms_replay_in_the_world(tri: Any) -> None:
    try:
        P = ft.Polygon(tri)
    except ft.errors.InvalidPolygonError:
        assume(False)
    assume(P.area > 1e2)
    # Algorithm 2.1 is the clockwise robust protocol, 2.2 the counter-clockwise one
    # (their docstrings); Theorem 2.14: from the incircle touch point they never fail
    p3 = ft.protocols.three_finger(P, steps=6, direction="cw")
    assert p3.ok and p3.fingers == 3, p3.failure
    check_plan(tri, p3)
    # Algorithm 2.1 (fixed): the tracker goes through all three fingers in turn
    trackers = [s.tracker[0] for s in p3.steps]
    assert trackers == [0, 1, 2, 0, 1, 2]
    p4 = ft.protocols.four_finger(P, steps=8, direction="ccw")
    assert p4.ok and p4.fingers == 4, p4.failure
    check_plan(tri, p4)
    # Algorithm 2.2: roles push, fixed, fixed, free rotate; the freed finger was fixed longest
    fixed_since: dict[int, int] = {}
    for k, s in enumerate(p4.to_dict()["steps"]):
        for f in s["fixed"]:
            fixed_since.setdefault(f["finger"], k)
        released = s["handoff"]["release"]
        others = [f["finger"] for f in s["fixed"] if f["finger"] != released]
        assert released in [f["finger"] for f in s["fixed"]]
        assert all(fixed_since[released] <= fixed_since[o] for o in others)
        fixed_since.pop(released)
    assert {s.tracker[0] for s in p4.steps} == {0, 1, 2, 3}
    # the other directions are not robust protocols and may stop: the steps before the
    # failure are still valid (Plan docstring)
    for plan in (
        ft.protocols.three_finger(P, steps=6, direction="ccw"),
        ft.protocols.four_finger(P, steps=8, direction="cw"),
    ):
        check_plan(tri, plan)
        if not plan.ok:
            assert plan.failure is not None and plan.failure.step == len(plan.steps)
    pr = ft.protocols.robust(P, laps=2)
    assert pr.ok
    check_plan(tri, pr)
    for plan in (p3, p4, pr):
        check_plan_replay(tri, plan)


def test_robust_protocol_on_every_long_cycle_fixture() -> None:
    data = json.loads((Path(__file__).parent / "fixtures" / "cycles_long.json").read_text())
    seen = set()
    for rec in data.values():
        V = rec["vertices"]
        for c in ft.find_robust_cycles(V):
            plan = ft.protocols.robust(V, c, laps=2)
            assert plan.ok, (c.edges, plan.failure)
            assert plan.fingers == c.fingers
            assert plan.total_rotation == pytest.approx(
                (1 if c.direction == "ccw" else -1) * 2 * c.rotation_per_lap, rel=1e-12
            )
            check_plan(V, plan, samples=6)
            seen.add(len(c.edges))
    assert {3, 5, 6, 7, 9} <= seen


@settings(max_examples=10, deadline=None)
@given(st.integers(5, 12), st.integers(0, 2**31), st.floats(-7.0, 7.0))
def test_polygon_rotation_plans_replay_in_the_world(n: int, seed: int, target: float) -> None:
    P = ft.random_convex_polygon(n, seed=seed)
    coords = P.vertices.tolist()
    assume(abs(target) > 1e-3)
    try:
        plan = ft.protocols.polygon_rotation(P, target)
    except ft.errors.FingertrackError:
        assume(False)
    if not plan.ok:
        return
    check_plan(coords, plan, samples=6)
    check_plan_replay(coords, plan)
    assert plan.total_rotation == pytest.approx(target, abs=1e-9)


@settings(max_examples=20, deadline=None)
@given(
    st.tuples(st.integers(1, 60), st.integers(1, 60), st.integers(-60, 60)),
    st.floats(0.2, 0.8),
    st.floats(0.1, 0.6),
)
def test_exact_three_cycle_replays_and_returns_every_contact(
    tri: tuple, u: float, w: float
) -> None:
    """Lemma 2.11 (every triangle, acute or obtuse): the plan replays in the world frame
    and after the three steps every contact is back at its object-frame start."""
    b, cy, cx = tri
    T = [(0.0, 0.0), (float(b), 0.0), (float(cx), float(cy))]
    try:
        P = ft.Polygon(T)
    except ft.errors.InvalidPolygonError:
        assume(False)
    v = P.vertices
    # g0 inside: a convex combination of the vertices
    g0 = (1 - u) * ((1 - w) * v[0] + w * v[1]) + u * v[2]
    try:
        plan = ft.protocols.exact_cycle(P, g0=g0, cycles=2)
    except ft.errors.FingertrackError:
        assume(False)
    assume(plan.ok)
    check_plan(P.vertices.tolist(), plan, samples=8)
    d = plan.to_dict()["steps"]

    def by_edge(step: dict, key: str) -> dict:
        roles = [*step["fixed"], step["tracker"]]
        return {r["edge"]: p for r, p in zip(roles, step[key], strict=True)}

    start, end = by_edge(d[0], "start_contacts"), by_edge(d[2], "end_contacts")
    scale = P.diameter
    for e in range(3):
        assert math.dist(start[e], end[e]) <= 1e-9 * scale
    assert plan.total_rotation > 0
