"""Grip kinematics (SPEC 3, 9): TV1 of the shared vectors, validation, and agreement with an
independent world-frame solver on random grips (acute and obtuse)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import fingertrack as ft
from fingertrack.errors import InvalidGripError, InvalidInputError
from fingertrack.testing import convex_polygons, obtuse_triangles, triangles

TOL = 1e-9


def rot(phi: float, v: Any) -> np.ndarray:
    c, s = math.cos(phi), math.sin(phi)
    v = np.asarray(v, dtype=float)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


# --------------------------------------------------------------------------------------------
# the independent world-frame solver (no reduced model)
# --------------------------------------------------------------------------------------------
class World:
    """At each rotation phi, solve for the translation t that keeps the fixed world points on
    the moving edge lines: n_m(phi) . (F_m - t - rot(phi) a_m) = 0 for both fixed contacts."""

    def __init__(self, P: ft.Polygon, fixed: list[tuple[int, Any]], tracker: int) -> None:
        self.V = P.vertices
        self.n = P.n
        self.fixed = [(e, np.asarray(p, dtype=float)) for e, p in fixed]
        self.k = tracker

    def edge(self, e: int) -> tuple[np.ndarray, np.ndarray]:
        return self.V[e], self.V[(e + 1) % self.n]

    def normal(self, e: int) -> np.ndarray:
        a, b = self.edge(e)
        d = b - a
        return np.array([-d[1], d[0]]) / np.hypot(*d)

    def solve(self, phi: float) -> dict[str, Any]:
        rows, rhs = [], []
        for e, f in self.fixed:
            nm = rot(phi, self.normal(e))
            rows.append(nm)
            rhs.append(nm @ (f - rot(phi, self.edge(e)[0])))
        t = np.linalg.solve(np.array(rows), np.array(rhs))
        obj = [rot(-phi, f - t) for _, f in self.fixed]
        # object-frame grip centre: meet of the inward normals at the object-frame contacts
        (e0, _), (e1, _) = self.fixed
        m0, m1 = self.normal(e0), self.normal(e1)
        s = np.linalg.solve(np.column_stack([m0, -m1]), obj[1] - obj[0])
        g = obj[0] + s[0] * m0
        a, b = self.edge(self.k)
        d = b - a
        m = a + d * ((g - a) @ d) / (d @ d)
        return {"t": t, "obj": [*obj, m], "g": g, "g_world": rot(phi, g) + t}

    def params(self, phi: float) -> list[float]:
        return self.params_many(np.array([phi]))[0].tolist()

    def _batch(self, phis: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Vectorised solve: translations (N,2), object contacts (N,3,2), world G (N,2)."""
        c, s = np.cos(phis), np.sin(phis)

        def R(v: np.ndarray) -> np.ndarray:  # rot(phi) v for each phi
            return np.stack([c * v[0] - s * v[1], s * v[0] + c * v[1]], axis=-1)

        rows, rhs = [], []
        for e, f in self.fixed:
            nm = R(self.normal(e))
            rows.append(nm)
            rhs.append(np.einsum("ni,ni->n", nm, f - R(self.edge(e)[0])))
        M = np.stack(rows, axis=1)  # (N, 2, 2)
        t = np.linalg.solve(M, np.stack(rhs, axis=1)[..., None])[..., 0]
        obj = []
        for _, f in self.fixed:
            d = f - t
            obj.append(np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]], axis=-1))
        (e0, _), (e1, _) = self.fixed
        m0, m1 = self.normal(e0), self.normal(e1)
        A = np.column_stack([m0, -m1])
        sol = np.linalg.solve(A, (obj[1] - obj[0]).T).T
        g = obj[0] + sol[:, :1] * m0
        a, b = self.edge(self.k)
        d = b - a
        m = a + ((g - a) @ d / (d @ d))[:, None] * d
        gw = np.stack([c * g[:, 0] - s * g[:, 1], s * g[:, 0] + c * g[:, 1]], axis=-1) + t
        return t, np.stack([obj[0], obj[1], m], axis=1), gw

    def params_many(self, phis: np.ndarray) -> np.ndarray:
        _, obj, _ = self._batch(np.asarray(phis, dtype=float))
        out = []
        for r, e in enumerate([self.fixed[0][0], self.fixed[1][0], self.k]):
            a, b = self.edge(e)
            d = b - a
            out.append((obj[:, r] - a) @ d / (d @ d))
        return np.stack(out, axis=1)

    def limit(self, sign: float, cap: float = 2 * math.pi, steps: int = 20000) -> float:
        def ok(u: np.ndarray) -> np.ndarray:
            p = self.params_many(sign * u)
            return ((p >= -1e-12) & (p <= 1 + 1e-12)).all(axis=1)

        us = np.linspace(0, cap, steps + 1)[1:]
        bad = np.flatnonzero(~ok(us))
        if len(bad) == 0:
            return math.inf
        hi = float(us[bad[0]])
        lo = float(us[bad[0] - 1]) if bad[0] > 0 else 0.0
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if ok(np.array([mid]))[0] else (lo, mid)
        return 0.5 * (lo + hi)

    def reach(self, sign: float, r: int, cap: float = 2 * math.pi, steps: int = 20000) -> float:
        """First rotation at which the world grip centre reaches fixed contact r."""
        e, f = self.fixed[r]
        n0 = self.normal(e)

        def val(u: np.ndarray) -> np.ndarray:
            phis = sign * u
            _, _, gw = self._batch(phis)
            c, s = np.cos(phis), np.sin(phis)
            n = np.stack([c * n0[0] - s * n0[1], s * n0[0] + c * n0[1]], axis=-1)
            return np.einsum("ni,ni->n", gw - f, n)

        us = np.linspace(0, cap, steps + 1)[1:]
        v = val(us)
        flips = np.flatnonzero(np.sign(v[1:]) != np.sign(v[:-1]))
        if len(flips) == 0:
            return math.inf
        lo, hi = float(us[flips[0]]), float(us[flips[0] + 1])
        s0 = np.sign(v[flips[0]])
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            if np.sign(val(np.array([mid]))[0]) == s0:
                lo = mid
            else:
                hi = mid
        return 0.5 * (lo + hi)


# --------------------------------------------------------------------------------------------
# TV1
# --------------------------------------------------------------------------------------------
@pytest.fixture
def tv1(vectors: dict[str, Any]) -> tuple[dict[str, Any], ft.Polygon, ft.Grip]:
    v = vectors["TV1_triangle"]
    P = ft.Polygon([v["A"], v["B"], v["C"]])
    g = ft.Grip(P, fixed=[(0, v["P"]), (2, v["Q"])], tracker=1)
    return v, P, g


def test_tv1_prop21_centre_apex_circle(tv1: Any) -> None:
    v, _P, g = tv1
    np.testing.assert_allclose(g.centre, v["G"], atol=TOL)
    np.testing.assert_allclose(g.apex, v["A"], atol=TOL)
    c, r = g.circle
    np.testing.assert_allclose(c, v["circle_centre"], atol=TOL)
    assert r == pytest.approx(v["circle_radius"], abs=TOL)
    assert g.rho == pytest.approx(v["two_r"], abs=TOL)
    # r = |PQ| / (2 sin A): the law of sines (Prop 2.5's "cosines" is an erratum)
    assert r == pytest.approx(v["PQ"] / (2 * math.sin(v["angles_rad"]["A"])), abs=TOL)
    assert g.apex_angle == pytest.approx(v["angles_rad"]["A"], abs=TOL)
    M = g.contacts(0.0)[2]
    np.testing.assert_allclose(M, v["M"], atol=TOL)
    assert np.linalg.norm(M - np.array(v["B"])) == pytest.approx(v["M_param_from_B"], abs=TOL)


def test_tv1_q_is_projected_onto_ac(tv1: Any) -> None:
    v, P, g = tv1
    # Q = (0.9, 2.25) is not exactly on AC in binary; it is projected (on_edge_tol)
    from fractions import Fraction as F

    a, b = ([F(float(c)) for c in p] for p in P.edge(2))
    q = [F(c) for c in v["Q"]]
    cross = (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0])
    assert cross != 0 and abs(float(cross)) / math.hypot(4, 5) < 1e-15
    np.testing.assert_allclose(g.fixed[1][1], v["Q"], atol=1e-15)
    with pytest.raises(InvalidGripError, match="off edge 2"):
        ft.Grip(P, fixed=[(0, v["P"]), (2, v["Q"])], tracker=1, on_edge_tol=0.0)


def test_tv1_pusher_icr_sense(tv1: Any) -> None:
    v, _P, g = tv1
    D, h = g.pusher_circle
    np.testing.assert_allclose(D, v["D"], atol=TOL)
    assert h == pytest.approx(v["h_A"], abs=TOL)
    np.testing.assert_allclose(g.prop25_c, v["prop25_c"], atol=TOL)
    np.testing.assert_allclose(g.icr(0.0), v["G"], atol=TOL)
    assert g.sense(v["push_point_on_BC"]) == v["push_rotation_sense"]
    # Cor 2.7: the tracker's angle about D advances by exactly phi
    phis = np.linspace(-0.9, 0.9, 7)
    M = g.contacts(phis)[:, 2]
    M0 = g.contacts(0.0)[2]
    for phi, m in zip(phis, M, strict=True):
        np.testing.assert_allclose(m - D, rot(phi, M0 - D), atol=TOL)
    # the icr moves on Prop 2.1's circle, at twice the object's rate
    c, r = g.circle
    icr = g.icr(phis)
    np.testing.assert_allclose(np.linalg.norm(icr - c, axis=1), r, atol=TOL)
    ang = np.unwrap(np.arctan2(*(icr - c).T[::-1]))
    np.testing.assert_allclose(np.diff(ang), 2 * np.diff(phis), atol=1e-9)


def test_tv1_prop24_correct_and_printed_wrong(tv1: Any) -> None:
    v, _P, g = tv1
    phi = v["prop24_phi"]
    _, t = g.pose(phi)
    np.testing.assert_allclose(t, v["prop24_t_world"], atol=TOL)
    np.testing.assert_allclose(g.prop24_translation(phi), v["prop24_t_world"], atol=TOL)
    # S = T^-1 has blocks R = rot(-phi), u = -R t
    R = np.array(v["prop24_S_rotation_block"]).reshape(2, 2)
    np.testing.assert_allclose(
        R, [[math.cos(phi), math.sin(phi)], [-math.sin(phi), math.cos(phi)]], atol=TOL
    )
    u_true = -R @ t
    np.testing.assert_allclose(u_true, v["prop24_u_S"], atol=TOL)
    np.testing.assert_allclose(g.prop24_u(phi), v["prop24_u_corrected"], atol=TOL)
    # the printed formula puts the coefficients on the wrong vectors
    q1, q2 = np.array(v["P"]), np.array(v["Q"])

    def det(a: Any, b: Any) -> float:
        return float(a[0] * b[1] - a[1] * b[0])

    d = det(q1, q2)
    printed = -det(R @ q2, q2) / d * q2 + det(R @ q1, q1) / d * q1
    np.testing.assert_allclose(printed, v["prop24_u_printed_WRONG"], atol=TOL)
    assert np.linalg.norm(printed - u_true) > 1.0


def test_tv1_limits_and_blocks(tv1: Any) -> None:
    v, _P, g = tv1
    lim = g.limits()
    assert lim["ccw"] == pytest.approx(v["one_step_limit_CCW"], abs=TOL)
    assert lim["cw"] == pytest.approx(v["one_step_limit_CW"], abs=TOL)
    assert lim["ccw"] == pytest.approx(v["angle_AQP"], abs=TOL)  # P reaches A
    assert lim["cw"] == pytest.approx(v["angle_APQ"], abs=TOL)  # Q reaches A
    r = g.limit("ccw").reason
    assert (r.role, r.edge, r.end, r.vertex) == ("fixed0", 0, "start", 0)
    r = g.limit("cw").reason
    assert (r.role, r.edge, r.end, r.vertex) == ("fixed1", 2, "end", 0)
    cw, ccw = g.block_angle("cw"), g.block_angle("ccw")
    assert cw == pytest.approx(v["block_CW_rotation"], abs=TOL)
    assert ccw == pytest.approx(v["block_CCW_rotation"], abs=TOL)
    assert cw == pytest.approx(math.pi / 2 - v["angle_AQP"], abs=TOL)
    assert ccw == pytest.approx(math.pi / 2 - v["angle_APQ"], abs=TOL)
    assert g.block_event("cw").role == "fixed0" and g.block_event("ccw").role == "fixed1"
    at = v["at_CW_block"]
    phi, t = g.pose(-cw)
    assert phi == pytest.approx(at["phi"], abs=TOL)
    np.testing.assert_allclose(t, at["t"], atol=TOL)
    obj = g.contacts(-cw, frame="object")
    np.testing.assert_allclose(obj, [at["P_obj"], at["Q_obj"], at["M_obj"]], atol=TOL)
    at = v["at_CCW_block"]
    phi, t = g.pose(ccw)
    np.testing.assert_allclose(t, at["t"], atol=TOL)
    obj = g.contacts(ccw, frame="object")
    np.testing.assert_allclose(obj[:2], [at["P_obj"], at["Q_obj"]], atol=TOL)
    # at the block the world grip centre is on the leading contact
    np.testing.assert_allclose(g.icr(-cw), v["P"], atol=TOL)
    np.testing.assert_allclose(g.icr(ccw), v["Q"], atol=TOL)


def test_tv1_world_solver_agrees(tv1: Any) -> None:
    v, P, g = tv1
    w = World(P, [(0, v["P"]), (2, g.fixed[1][1])], 1)
    for phi in np.linspace(-0.9, 0.9, 13):
        s = w.solve(phi)
        np.testing.assert_allclose(g.pose(phi)[1], s["t"], atol=TOL)


# --------------------------------------------------------------------------------------------
# validation
# --------------------------------------------------------------------------------------------
def test_validation_messages() -> None:
    T = ft.Polygon([[0, 0], [6, 0], [2, 5]])
    P, Q = (2.5, 0), (0.9, 2.25)
    with pytest.raises(InvalidGripError, match="tracker edge 0 is also a fixed edge"):
        ft.Grip(T, fixed=[(0, P), (2, Q)], tracker=0)
    with pytest.raises(InvalidGripError, match="same edge 0"):
        ft.Grip(T, fixed=[(0, P), (0, (3, 0))], tracker=1)
    with pytest.raises(InvalidGripError, match="out of range"):
        ft.Grip(T, fixed=[(0, P), (7, Q)], tracker=1)
    with pytest.raises(InvalidGripError, match=r"\(2.5, 0.01\) is off edge 0"):
        ft.Grip(T, fixed=[(0, (2.5, 0.01)), (2, Q)], tracker=1)
    with pytest.raises(InvalidGripError, match="rho = 0"):
        ft.Grip(T, fixed=[(0, (0, 0)), (2, (0, 0))], tracker=1)
    R = ft.Polygon([[0, 0], [2, 0], [2, 1], [0, 1]])
    with pytest.raises(InvalidGripError, match="parallel"):
        ft.Grip(R, fixed=[(0, (1, 0)), (2, (1, 1))], tracker=1)
    with pytest.raises(InvalidGripError, match="positively span"):
        ft.Grip(R, fixed=[(0, (1, 0)), (1, (2, 0.5))], tracker=2)
    # an obtuse apex: the tracker's foot falls off the short edge
    obt = ft.Polygon([[0, 0], [10, 0], [9, 1]])
    with pytest.raises(InvalidGripError, match="foot"):
        ft.Grip(obt, fixed=[(0, (1, 0)), (2, (0.9, 0.1))], tracker=1)
    with pytest.raises(InvalidInputError, match="exactly two"):
        ft.Grip(T, fixed=[(0, P)], tracker=1)
    with pytest.raises(InvalidInputError, match="direction"):
        ft.Grip(T, fixed=[(0, P), (2, Q)], tracker=1).limit("up")  # type: ignore[arg-type]


def test_sense_needs_edge_at_a_vertex() -> None:
    T = ft.Polygon([[0, 0], [6, 0], [2, 5]])
    g = ft.Grip(T, fixed=[(0, (2.5, 0)), (2, (0.9, 2.25))], tracker=1)
    with pytest.raises(InvalidInputError, match="vertex"):
        g.sense((6, 0))
    assert g.sense((6, 0), edge=1) == -1  # B side of the foot on BC: clockwise
    assert g.sense((2, 5), edge=1) == 1  # C side: counter-clockwise
    assert g.sense((2.5, 0), edge=0) == 0  # the push passes through G
    with pytest.raises(InvalidInputError, match="on no edge"):
        g.sense((3, 1))


def test_grip_centre_may_sit_on_a_fixed_contact() -> None:
    T = ft.Polygon([[0, 0], [6, 0], [2, 5]])
    x0 = np.array([2.491020284850828, 0.0])
    a, b = T.edge(2)
    foot = a + (b - a) * ((x0 - a) @ (b - a)) / ((b - a) @ (b - a))
    g = ft.Grip(T, fixed=[(0, x0), (2, foot)], tracker=1)
    assert g.sits_on("fixed0") and not g.sits_on("fixed1")
    assert g.block_event("ccw").role == "fixed1"
    assert g.block_angle("ccw") == pytest.approx(1.1902899496825317, abs=TOL)


# --------------------------------------------------------------------------------------------
# random grips against the world solver
# --------------------------------------------------------------------------------------------
@st.composite
def grips(draw: st.DrawFn, polys: st.SearchStrategy[Any]) -> tuple[ft.Polygon, list[Any], int]:
    """A random grip: a random grip centre g inside the polygon, a random triple of edges on
    which all its feet lie and whose inward normals positively span, the fixed contacts at
    its feet (roles in random order)."""
    P = ft.Polygon(draw(polys))
    V = P.vertices
    n = P.n
    wts = np.array([draw(st.floats(0.05, 1.0)) for _ in range(n)])
    g = (wts[:, None] * V).sum(axis=0) / wts.sum()

    def foot(e: int) -> tuple[np.ndarray, float]:
        a, b = P.edge(e)
        s = float((g - a) @ (b - a) / ((b - a) @ (b - a)))
        return a + s * (b - a), s

    on = [e for e in range(n) if 0.0 <= foot(e)[1] <= 1.0]
    triples = []
    for i in on:
        for j in on:
            for k in on:
                if len({i, j, k}) == 3:
                    triples.append((i, j, k))
    assume(triples)
    i, j, k = triples[draw(st.integers(0, len(triples) - 1))]
    fixed = [(i, foot(i)[0]), (j, foot(j)[0])]
    try:
        ft.Grip(P, fixed=fixed, tracker=k)
    except InvalidGripError:
        assume(False)
    return P, fixed, k


any_polys = st.one_of(triangles(200), obtuse_triangles(200), convex_polygons(3, 7))


@settings(max_examples=300)
@given(grips(any_polys), st.lists(st.floats(-2.5, 2.5), min_size=1, max_size=6))
def test_pose_agrees_with_world_solver(spec: Any, phis: list[float]) -> None:
    P, fixed, k = spec
    g = ft.Grip(P, fixed=fixed, tracker=k)
    w = World(P, fixed, k)
    scale = max(P.diameter, g.rho, float(np.linalg.norm(g.apex)))
    phi, t = g.pose(np.array(phis))
    assert phi.tolist() == phis
    obj = g.contacts(np.array(phis), frame="object")
    world = g.contacts(np.array(phis))
    icr = g.icr(np.array(phis))
    t24 = g.prop24_translation(np.array(phis))
    for m, p in enumerate(phis):
        s = w.solve(p)
        np.testing.assert_allclose(t[m], s["t"], atol=1e-9 * scale)
        np.testing.assert_allclose(t24[m], s["t"], atol=1e-9 * scale)
        np.testing.assert_allclose(obj[m], np.array(s["obj"]), atol=1e-9 * scale)
        np.testing.assert_allclose(icr[m], s["g_world"], atol=1e-9 * scale)
        # world contacts = pose applied to object contacts; fixed rows never move
        np.testing.assert_allclose(world[m, :2], [fixed[0][1], fixed[1][1]], atol=1e-12 * scale)
        np.testing.assert_allclose(world[m, 2], rot(p, obj[m, 2]) + t[m], atol=1e-9 * scale)


@settings(max_examples=150)
@given(grips(st.one_of(triangles(100), obtuse_triangles(100), convex_polygons(3, 6))))
def test_limits_and_blocks_agree_with_world_root_find(spec: Any) -> None:
    P, fixed, k = spec
    # the numerical world solver is ill-conditioned when the fixed edges are nearly
    # parallel (the apex far away: a singular Jacobian, block angles of 1e-16 it cannot
    # resolve); the library's exact answers there are covered by the exact grip tests
    (a0, b0), (a1, b1) = P.edge(fixed[0][0]), P.edge(fixed[1][0])
    d0, d1 = b0 - a0, b1 - a1
    assume(abs(d0[0] * d1[1] - d0[1] * d1[0]) > 1e-3 * np.linalg.norm(d0) * np.linalg.norm(d1))
    g = ft.Grip(P, fixed=fixed, tracker=k)
    w = World(P, fixed, k)
    for d, sign in (("ccw", 1.0), ("cw", -1.0)):
        lim = g.limit(d)
        num = w.limit(sign)
        assert lim.angle == pytest.approx(num, abs=1e-7)
        r = lim.reason
        assert r is not None
        # the named finger is exactly at the named end of its edge at the limit
        roles = {"fixed0": 0, "fixed1": 1, "tracker": 2}
        s = g.foot_parameters(sign * lim.angle)[roles[r.role]]
        assert s == pytest.approx(0.0 if r.end == "start" else 1.0, abs=1e-9)
        assert r.vertex == (r.edge if r.end == "start" else (r.edge + 1) % P.n)
        reach = min(
            (w.reach(sign, m) for m in range(2) if not g.sits_on(("fixed0", "fixed1")[m])),
            default=math.inf,
        )
        b = g.block_angle(d)
        if reach <= num - 1e-7:
            assert b == pytest.approx(reach, abs=1e-7)
        elif reach > num + 1e-7:
            assert b is None


@given(grips(st.one_of(triangles(100), convex_polygons(3, 6))), st.floats(0.01, 0.99))
def test_sense_matches_the_direction_that_brings_the_foot_to_the_push(spec: Any, s: float) -> None:
    """Prop 2.8 (FINDINGS 5): pushing at a fixed object point X of the tracker's edge turns
    the object until the foot of G reaches X; the sense is the one that moves the foot
    toward X (checked with the world solver's numerical derivative)."""
    P, fixed, k = spec
    g = ft.Grip(P, fixed=fixed, tracker=k)
    a, b = P.edge(k)
    x = a + s * (b - a)
    w = World(P, fixed, k)
    foot0 = w.params(0.0)[2]
    h = 1e-6
    rate = (w.params(h)[2] - w.params(-h)[2]) / (2 * h)
    assume(abs(rate) > 1e-6 and abs(s - foot0) > 1e-6)
    assert g.sense(x, edge=k) == int(np.sign(rate) * np.sign(s - foot0))


def test_vectorised_shapes() -> None:
    T = ft.Polygon([[0, 0], [6, 0], [2, 5]])
    g = ft.Grip(T, fixed=[(0, (2.5, 0)), (2, (0.9, 2.25))], tracker=1)
    phis = np.linspace(-0.5, 0.5, 11)
    assert g.pose(phis)[1].shape == (11, 2)
    assert g.contacts(phis).shape == (11, 3, 2)
    assert g.icr(phis).shape == (11, 2)
    assert g.foot_parameters(phis).shape == (11, 3)
    phi, t = g.pose(0.25)
    assert isinstance(phi, float) and t.shape == (2,)
    with pytest.raises(InvalidInputError, match="finite"):
        g.pose(np.array([0.0, np.nan]))
    with pytest.raises(InvalidInputError, match="1-d"):
        g.pose(np.zeros((2, 2)))


def test_from_centre_is_the_grip_of_its_feet(tv1: Any) -> None:
    _v, P, g = tv1
    h = ft.Grip.from_centre(P, g.centre, (0, 2), 1)
    phis = np.linspace(-0.9, 0.9, 7)
    np.testing.assert_allclose(h.pose(phis)[1], g.pose(phis)[1], atol=1e-12)
    np.testing.assert_allclose(h.contacts(phis), g.contacts(phis), atol=1e-12)
    assert h.block_angle("cw") == pytest.approx(g.block_angle("cw"), abs=1e-12)
    with pytest.raises(InvalidGripError, match=r"foot of the grip centre .* off edge 0"):
        ft.Grip.from_centre(P, (7.0, 1.0), (0, 2), 1)
    with pytest.raises(InvalidInputError, match="fixed_edges"):
        ft.Grip.from_centre(P, (2.5, 1.61), 0, 1)  # type: ignore[arg-type]


def test_far_apex_of_nearly_parallel_edges() -> None:
    """The unit square through cos/sin of multiples of pi/2: opposite edges are only nearly
    parallel in binary (apex ~1e16 away). A robust step on (E2, E0) turns by 1.2e-16: the
    part hardly moves, but the grip centre (on the common normal of the two facing edges)
    runs from (-0.5, -0.5) to (0.5, 0.5)."""
    sq = ft.Polygon([[math.cos(k * math.pi / 2), math.sin(k * math.pi / 2)] for k in range(4)])
    g = ft.Grip.from_centre(sq, (-0.5000000000000002, -0.5), (2, 0), 3)
    assert np.linalg.norm(g.apex) > 1e15
    b = g.block_event("ccw")
    assert b is not None and b.role == "fixed1" and 0 < b.angle < 1e-15
    np.testing.assert_allclose(g.grip_centre_object(b.angle), (0.5, 0.5), atol=1e-9)
    _, t = g.pose(b.angle)
    np.testing.assert_allclose(t, (0.0, 0.0), atol=1e-9)
    np.testing.assert_allclose(
        g.contacts(b.angle, frame="object")[:2], g.contacts(0.0)[:2], atol=1e-9
    )
    # the same event a hair beyond the one-step limit is still reached (angle_tol)
    lim = g.limit("ccw")
    assert abs(b.angle - lim.angle) <= 1e-12 * b.angle or b.angle <= lim.angle
    strict = ft.Grip.from_centre(sq, (-0.5000000000000002, -0.5), (2, 0), 3, angle_tol=0.0)
    if b.angle > lim.angle:
        assert strict.block_angle("ccw") is None
