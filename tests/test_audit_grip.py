"""Audit of SPEC 3 and 7 (grips, one-step tracking, grip validation) against a direct
world-frame simulation written from the mechanics, not from the reduced model.

The simulation (tests/test_audit_ref.py ``world_pose``): the fixed fingers are world points
that stay fixed; at rotation phi the translation t is the solution of the two bilateral
constraints "F_k lies on the moved line of e_k"; the grip centre is the intersection of the
two world normal lines at the fingers; the tracker is the foot of the grip centre on the moved
tracker edge. One-step limits are found by scanning phi and bisecting the first instant a
foot leaves its closed edge; the block angle is the first sign change of the signed distance
of the world grip centre from a fixed finger along that finger's normal.
"""

from __future__ import annotations

import math
from importlib import import_module
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fingertrack as ft
from fingertrack.testing import convex_polygons

ref = import_module("fingertrack_audit_ref")  # tests/test_audit_ref.py, see conftest.py


def _d(v: list, e: int) -> tuple[float, float]:
    n = len(v)
    return (v[(e + 1) % n][0] - v[e][0], v[(e + 1) % n][1] - v[e][1])


def _cross(a: Any, b: Any) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def expected_validity(v: list, i: int, j: int, k: int, Fi: Any, Fj: Any) -> bool | None:
    """SPEC 7 grip validation: None when the case is too close to a boundary to call."""
    if k in (i, j):
        return False
    di, dj = _d(v, i), _d(v, j)
    if abs(_cross(di, dj)) < 1e-9 * math.hypot(*di) * math.hypot(*dj):
        return None
    _, _, G = ref.world_pose(v, [(i, Fi), (j, Fj)], 0.0)
    s = ref.foot_param(v, k, G)
    ns = [(-d[1], d[0]) for d in (di, dj, _d(v, k))]
    c = [_cross(ns[0], ns[1]), _cross(ns[1], ns[2]), _cross(ns[2], ns[0])]
    scale = max(abs(x) for x in c)
    if min(abs(x) for x in c) < 1e-9 * scale or min(abs(s), abs(s - 1)) < 1e-9:
        return None
    spans = all(x > 0 for x in c) or all(x < 0 for x in c)
    return spans and 0 <= s <= 1


def sim(v: list, fixed: list, k: int, phi: float) -> tuple[list, Any, Any, Any]:
    t, objs, Gw = ref.world_pose(v, fixed, phi)
    g_obj = ref.apply(ref.rot(-phi), (Gw[0] - t[0], Gw[1] - t[1]))
    params = [ref.foot_param(v, e, p) for (e, _), p in zip(fixed, objs, strict=True)]
    params.append(ref.foot_param(v, k, g_obj))
    return params, g_obj, t, Gw


def first_limit(v: list, fixed: list, k: int, sgn: int, phimax: float = math.pi) -> float:
    def ok(phi: float) -> bool:
        ps = sim(v, fixed, k, sgn * phi)[0]
        return all(-1e-13 <= p <= 1 + 1e-13 for p in ps)

    steps = 800
    prev = 0.0
    for q in range(1, steps + 1):
        phi = phimax * q / steps
        if not ok(phi):
            lo, hi = prev, phi
            for _ in range(60):
                m = (lo + hi) / 2
                lo, hi = (m, hi) if ok(m) else (lo, m)
            return lo
        prev = phi
    return phimax


def block_reference(v: list, fixed: list, sgn: int, limit: float) -> float | None:
    n = len(v)

    def f(phi: float, idx: int) -> float:
        _, _, Gw = ref.world_pose(v, fixed, phi)
        e, F = fixed[idx]
        d = _d(v, e)
        nr = ref.apply(ref.rot(phi), (-d[1], d[0]))
        return ((Gw[0] - F[0]) * nr[0] + (Gw[1] - F[1]) * nr[1]) / math.hypot(*d)

    del n
    best = None
    for idx in (0, 1):
        f0 = f(0.0, idx)
        if abs(f0) < 1e-12:
            continue  # G sits on this contact at pose 0: not a block
        steps = 800
        for q in range(1, steps + 1):
            if (f(sgn * limit * q / steps, idx) > 0) != (f0 > 0):
                lo, hi = limit * (q - 1) / steps, limit * q / steps
                for _ in range(60):
                    m = (lo + hi) / 2
                    lo, hi = (m, hi) if (f(sgn * m, idx) > 0) == (f0 > 0) else (lo, m)
                best = lo if best is None else min(best, lo)
                break
    return best


@st.composite
def grips(draw: st.DrawFn) -> tuple:
    P = ft.Polygon(draw(convex_polygons(3, 7)))
    v = [tuple(p) for p in P.vertices.tolist()]
    n = len(v)
    i, j, k = draw(st.permutations(range(n)))[:3]
    ti, tj = draw(st.floats(0.02, 0.98)), draw(st.floats(0.02, 0.98))
    Fi = (v[i][0] + ti * _d(v, i)[0], v[i][1] + ti * _d(v, i)[1])
    Fj = (v[j][0] + tj * _d(v, j)[0], v[j][1] + tj * _d(v, j)[1])
    return P, v, i, j, k, Fi, Fj


def check_grip(P: Any, v: list, i: int, j: int, k: int, Fi: Any, Fj: Any) -> None:
    fixed = [(i, Fi), (j, Fj)]
    g = ft.Grip(P, fixed=fixed, tracker=k)
    scale = P.diameter
    _, _, G0 = ref.world_pose(v, fixed, 0.0)
    assert np.allclose(g.centre, G0, rtol=0, atol=1e-12 * scale)
    di, dj = _d(v, i), _d(v, j)
    V = ref.line_intersection(ref.fr(v[i]), ref.fr(di), ref.fr(v[j]), ref.fr(dj))
    V = (float(V[0]), float(V[1]))
    assert np.allclose(g.apex, V, rtol=0, atol=1e-12 * scale)
    centre, radius = g.circle
    assert np.allclose(centre, ((V[0] + G0[0]) / 2, (V[1] + G0[1]) / 2), atol=1e-12 * scale)
    assert radius == pytest.approx(math.dist(V, G0) / 2, rel=1e-12)
    # Prop 2.1: r = |PQ| / (2 sin A), A the angle at the apex between the contacts' rays
    qa, qb = (Fi[0] - V[0], Fi[1] - V[1]), (Fj[0] - V[0], Fj[1] - V[1])
    A_ang = math.atan2(abs(_cross(qa, qb)), qa[0] * qb[0] + qa[1] * qb[1])
    if math.hypot(*qa) > 1e-9 * scale and math.hypot(*qb) > 1e-9 * scale:
        assert radius == pytest.approx(math.dist(Fi, Fj) / (2 * math.sin(A_ang)), rel=1e-9)
        # Prop 2.5: c = G - A solves c . q_i = |q_i|^2
        c25 = np.asarray(g.prop25_c)
        for q in (qa, qb):
            assert float(c25 @ q) == pytest.approx(q[0] ** 2 + q[1] ** 2, rel=1e-9, abs=1e-12)
    D, h = g.pusher_circle
    # h: distance from the apex to the tracker's line
    dk = _d(v, k)
    hk = abs(_cross(dk, (V[0] - v[k][0], V[1] - v[k][1]))) / math.hypot(*dk)
    assert h == pytest.approx(hk, rel=1e-10, abs=1e-12 * scale)
    # Prop 2.6: D is the second intersection of the circle with the line through the apex
    # parallel to the tracker edge (D = V when that line is tangent)
    assert math.dist(D, centre) == pytest.approx(radius, abs=1e-9 * scale)
    assert abs(_cross(dk, (D[0] - V[0], D[1] - V[1]))) / math.hypot(*dk) <= 1e-9 * scale
    u = (dk[0] / math.hypot(*dk), dk[1] / math.hypot(*dk))
    second = (
        V[0] + 2 * ((centre[0] - V[0]) * u[0] + (centre[1] - V[1]) * u[1]) * u[0],
        V[1] + 2 * ((centre[0] - V[0]) * u[0] + (centre[1] - V[1]) * u[1]) * u[1],
    )
    assert math.dist(D, second) <= 1e-9 * scale
    lim = g.limits()
    for name, sgn in (("ccw", 1), ("cw", -1)):
        L = first_limit(v, fixed, k, sgn)
        assert lim[name] == pytest.approx(L, abs=1e-7)
        prev_angle = None
        for f in (0.0, 0.25, 0.6, 1.0):
            phi = sgn * f * lim[name]
            params, g_obj, t, Gw = sim(v, fixed, k, phi)
            assert all(-1e-9 <= p <= 1 + 1e-9 for p in params)
            ph, tg = g.pose(phi)
            assert ph == phi
            assert np.allclose(tg, t, rtol=0, atol=1e-9 * scale)
            fk = ref.foot(v, k, g_obj)
            M = ref.apply(ref.rot(phi), fk)
            M = (M[0] + t[0], M[1] + t[1])
            assert np.allclose(g.contacts(phi), [Fi, Fj, M], rtol=0, atol=1e-9 * scale)
            assert np.allclose(g.icr(phi), Gw, rtol=0, atol=1e-9 * scale)
            # object frame: contacts, foot parameters, the grip centre g(phi)
            objs = [ref.apply(ref.rot(-phi), (p[0] - t[0], p[1] - t[1])) for p in (Fi, Fj)]
            assert np.allclose(g.contacts(phi, frame="object"), [*objs, fk], atol=1e-9 * scale)
            assert np.allclose(g.foot_parameters(phi), params, rtol=0, atol=1e-9)
            assert np.allclose(g.grip_centre_object(phi), g_obj, rtol=0, atol=1e-9 * scale)
            # Prop 2.4 (corrected), SPEC 3: A_w = V + sin(phi)/det(q1,q2) rot(phi)(|q2|^2 q1 -
            # |q1|^2 q2), q1 = P - V, q2 = Q - V, against the simulated apex rot(phi) V + t
            q1, q2 = (Fi[0] - V[0], Fi[1] - V[1]), (Fj[0] - V[0], Fj[1] - V[1])
            w = ref.apply(
                ref.rot(phi),
                (
                    (q2[0] ** 2 + q2[1] ** 2) * q1[0] - (q1[0] ** 2 + q1[1] ** 2) * q2[0],
                    (q2[0] ** 2 + q2[1] ** 2) * q1[1] - (q1[0] ** 2 + q1[1] ** 2) * q2[1],
                ),
            )
            k24 = math.sin(phi) / _cross(q1, q2)
            Rv = ref.apply(ref.rot(phi), V)
            assert (
                math.dist((V[0] + k24 * w[0], V[1] + k24 * w[1]), (Rv[0] + t[0], Rv[1] + t[1]))
                <= 1e-9 * scale
            )
            assert np.allclose(g.prop24_translation(phi), t, rtol=0, atol=1e-9 * scale)
            # Prop 2.1: the world apex stays on the fixed circle
            Aw = ref.apply(ref.rot(phi), V)
            assert math.dist((Aw[0] + t[0], Aw[1] + t[1]), centre) == pytest.approx(
                radius, abs=1e-9 * scale
            )
            # Cor 2.7: the tracker moves on circle (D, h), its angle about D advances by phi
            assert math.dist(M, D) == pytest.approx(h, abs=1e-9 * scale)
            if h > 1e-6 * scale:
                ang = math.atan2(M[1] - D[1], M[0] - D[0])
                if prev_angle is None:
                    a0 = ang
                else:
                    adv = math.remainder(ang - a0 - phi, 2 * math.pi)
                    assert abs(adv) <= 1e-8
                prev_angle = ang
        # scan a little past the limit: a block within angle_tol after the limit counts
        b = block_reference(v, fixed, sgn, lim[name] + 1e-6)
        got = g.block_angle(name)
        if b is not None and abs(b - lim[name]) < 1e-6:
            continue  # block and limit simultaneous: angle_tol decides
        assert (got is None) == (b is None), (name, got, b)
        if b is not None:
            assert got == pytest.approx(b, abs=1e-7)


@settings(max_examples=400, deadline=None)
@given(grips())
def test_grip_against_the_world_frame_simulation(args: tuple) -> None:
    P, v, i, j, k, Fi, Fj = args
    expect = expected_validity(v, i, j, k, Fi, Fj)
    if expect is None:
        return
    if not expect:
        with pytest.raises(ft.errors.InvalidGripError):
            ft.Grip(P, fixed=[(i, Fi), (j, Fj)], tracker=k)
        return
    check_grip(P, v, i, j, k, Fi, Fj)


def test_fixed_contacts_exactly_at_vertices() -> None:
    """A fixed contact exactly at a vertex is on the edge it was given for (SPEC 9): the
    TV4 hexagon's vertex (5.1, 0) as a contact of edge 0 and, separately, of edge 1."""
    H = [(0.6, 0.0), (5.1, 0.0), (5.4, 0.75), (2.4, 4.5), (1.8, 4.5), (0.2, 0.5)]
    P = ft.Polygon(H)
    Q = (1.0, 2.5)  # midpoint of edge 4
    assert expected_validity(H, 0, 4, 2, (5.1, 0.0), Q) is True
    check_grip(P, H, 0, 4, 2, (5.1, 0.0), Q)
    for tracker in (0, 2, 3):
        expect = expected_validity(H, 1, 4, tracker, (5.1, 0.0), Q)
        if expect:
            check_grip(P, H, 1, 4, tracker, (5.1, 0.0), Q)
        elif expect is False:
            with pytest.raises(ft.errors.InvalidGripError):
                ft.Grip(P, fixed=[(1, (5.1, 0.0)), (4, Q)], tracker=tracker)


def test_grip_centre_on_a_fixed_contact_is_not_a_block_at_zero() -> None:
    """The start of a robust step: G sits on the contact on e_i; the block is the other
    contact (TV3: CCW step at apex A lands at the incircle touch point on CA)."""
    T = [(0.0, 0.0), (6.0, 0.0), (2.0, 5.0)]
    x = 2.491020284850828  # s - a
    X0 = (x, 0.0)
    # foot of X0 on CA
    Q = ref.foot(T, 2, X0)
    g = ft.Grip(T, fixed=[(0, X0), (2, Q)], tracker=1)
    assert np.allclose(g.centre, X0, atol=1e-12)
    b = g.block_angle("ccw")
    assert b == pytest.approx(1.1902899496825317, abs=1e-9)  # the apex angle A
    check_grip(ft.Polygon(T), T, 0, 2, 1, X0, tuple(Q))


def test_perpendicular_fixed_edges() -> None:
    """Fixed edges at a right angle (apex angle pi/2): the circle still has VG as diameter."""
    R = [(0.0, 0.0), (4.0, 0.0), (4.0, 1.0), (1.0, 3.0), (0.0, 3.0)]
    check_grip(ft.Polygon(R), R, 0, 4, 2, (1.5, 0.0), (0.0, 1.0))


@pytest.mark.parametrize(
    ("fixed", "tracker", "word"),
    [
        ([(0, (1.0, 0.0)), (2, (0.0, 2.0))], 0, "tracker"),  # tracker equals a fixed edge
        ([(0, (1.0, 0.0)), (2, (3.0, 4.0))], 1, "parallel"),  # e0 and e2 parallel
        ([(0, (1.0, 0.5)), (1, (4.0, 1.0))], 3, "off"),  # a contact off its edge
    ],
)
def test_invalid_grips_are_typed_errors(fixed: list, tracker: int, word: str) -> None:
    P = [(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)]
    with pytest.raises(ft.errors.InvalidGripError):
        ft.Grip(P, fixed=fixed, tracker=tracker)


def test_on_edge_tol_is_relative_to_the_edge_length() -> None:
    """SPEC 7: a contact within on_edge_tol (relative to the edge length) is projected;
    farther is an error. Checked at two scales."""
    for s in (1.0, 1e6, 1e-6):
        T = [(0.0, 0.0), (6.0 * s, 0.0), (2.0 * s, 5.0 * s)]
        Q_on = (0.8 * s, 2.0 * s)
        off = 6.0 * s * 1e-13  # well inside 1e-12 of |AB| = 6 s
        g = ft.Grip(T, fixed=[(0, (2.5 * s, off)), (2, Q_on)], tracker=1)
        assert g.contacts(0.0)[0][1] == 0.0
        with pytest.raises(ft.errors.InvalidGripError):
            ft.Grip(T, fixed=[(0, (2.5 * s, 6.0 * s * 1e-9)), (2, Q_on)], tracker=1)


@settings(max_examples=400, deadline=None)
@given(
    st.tuples(st.integers(1, 40), st.integers(1, 40), st.integers(1, 60)),
    st.floats(0.05, 0.95),
    st.floats(0.05, 0.95),
)
def test_block_angles_and_reachability_theorem(tri: tuple, s: float, u: float) -> None:
    """SPEC 3 (Prop 2.12 / Cor 2.13 corrected): with P on AB, Q on AC and triangle APQ
    acute at P and Q, CW rotation reaches G = P after pi/2 - angle(AQP) and CCW reaches
    G = Q after pi/2 - angle(APQ); the CW event is reachable iff |PQ| <= h_B and angle
    B <= pi/2 (or |PQ| = h_B), the CCW one iff |PQ| <= h_C and angle C <= pi/2."""
    b, cy, cx = tri
    A, B, C = (0.0, 0.0), (float(b), 0.0), (float(cx), float(cy))
    T = [A, B, C]
    P = (s * B[0], 0.0)
    Q = (u * C[0], u * C[1])

    def ang(o: Any, p: Any, q: Any) -> float:
        a = (p[0] - o[0], p[1] - o[1])
        c = (q[0] - o[0], q[1] - o[1])
        return math.atan2(abs(_cross(a, c)), a[0] * c[0] + a[1] * c[1])

    aqp, apq = ang(Q, A, P), ang(P, A, Q)
    if ang(A, B, C) >= math.pi / 2 - 1e-6 or max(aqp, apq) >= math.pi / 2 - 1e-6:
        return  # G not inside angle A
    pq = math.dist(P, Q)
    h_b = abs(_cross((C[0] - A[0], C[1] - A[1]), (B[0] - A[0], B[1] - A[1]))) / math.dist(A, C)
    h_c = abs(_cross((B[0] - A[0], B[1] - A[1]), (C[0] - A[0], C[1] - A[1]))) / math.dist(A, B)
    angle_b, angle_c = ang(B, A, C), ang(C, A, B)
    valid = expected_validity(T, 0, 2, 1, P, Q)
    if not valid:
        if valid is False:  # the tracker's foot is off BC at pose 0
            with pytest.raises(ft.errors.InvalidGripError):
                ft.Grip(T, fixed=[(0, P), (2, Q)], tracker=1)
        return
    g = ft.Grip(T, fixed=[(0, P), (2, Q)], tracker=1)
    for direction, h, corner, expected in (
        ("cw", h_b, angle_b, math.pi / 2 - aqp),
        ("ccw", h_c, angle_c, math.pi / 2 - apq),
    ):
        if abs(pq - h) < 1e-9 * h or abs(corner - math.pi / 2) < 1e-9:
            continue
        reachable = pq <= h and corner <= math.pi / 2
        got = g.block_angle(direction)
        lim = g.limits()[direction]
        if abs(lim - expected) < 1e-9:
            continue  # simultaneous with a limit: angle_tol decides
        assert (got is not None) == reachable, (direction, got, expected, lim)
        if got is not None:
            assert got == pytest.approx(expected, abs=1e-10)


@settings(max_examples=200, deadline=None)
@given(grips(), st.integers(0, 50), st.floats(0.0, 1.0))
def test_sense_is_prop_2_8_decided_exactly(args: tuple, e: int, s: float) -> None:
    """Prop 2.8: a push at boundary point X of edge e along its inward normal n turns the
    object with sense sign det(X - G, n), G the grip centre; decided here in exact
    rationals (G as the exact intersection of the two normal lines)."""
    P, v, i, j, k, Fi, Fj = args
    if expected_validity(v, i, j, k, Fi, Fj) is not True:
        return
    g = ft.Grip(P, fixed=[(i, Fi), (j, Fj)], tracker=k)
    n = len(v)
    e %= n
    d = _d(v, e)
    X = (v[e][0] + s * d[0], v[e][1] + s * d[1])
    if min(math.dist(X, p) for p in v) <= 1e-9 * P.diameter:
        return  # a vertex needs edge=
    vf = [ref.fr(p) for p in v]
    Xf = ref.fr(X)
    a, b = vf[e], vf[(e + 1) % n]  # X is within rounding of edge e (sense projects it)
    ni = ref.perp(ref.sub(vf[(i + 1) % n], vf[i]))
    nj = ref.perp(ref.sub(vf[(j + 1) % n], vf[j]))
    G = ref.line_intersection(ref.fr(Fi), ni, ref.fr(Fj), nj)
    expected = ref.sign(ref.det(ref.sub(Xf, G), ref.perp(ref.sub(b, a))))
    if expected == 0:
        return
    # the grip may have projected a contact onto its edge (on_edge_tol): G moves by 1e-16
    margin = abs(float(ref.det(ref.sub(Xf, G), ref.perp(ref.sub(b, a)))))
    if margin <= 1e-9 * P.diameter**2:
        return
    assert g.sense(X) == expected
    assert g.sense(X, edge=e) == expected
