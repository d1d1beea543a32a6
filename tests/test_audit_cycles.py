"""Audit of SPEC 6 (robust cycles, certificates, find_robust_cycles ordering) and of
``replay`` (SPEC 7, 9) against independent computations.

* Every certificate field is recomputed from the edge sequence alone, in exact rationals
  where it matters (apexes, wedge rays, the sense of each step, the strict pairs) and in f64
  elsewhere: step angles, ``l_k``, the landing distances solving ``x_k + x_{k+1} = l_k``, the
  blocked grip centres, the interval margins, the tracker margins (by sampling the arc of the
  grip centre), the slack, the rotation per lap (``m pi - 2 pi w``) and the finger schedule
  (feet of the blocked grip centres, finger hand-over from step to step).
* ``replay`` is checked step by step against the world-frame simulation (fixed fingers are
  world points, the pose solves the two contact constraints, the tracker is the foot of the
  grip centre): pose, contacts, contact edges, all feet on their closed edges, the step ends
  with the grip centre on the fixed finger of ``E_{k+1}``.
* On convex polygons the set of 3-cycles is compared with SPEC 6's criterion by brute force
  over all edge triples (acute including triangle, incircle tangent lengths inside the three
  intervals).
* The order and uniqueness rules of ``find_robust_cycles``.
"""

from __future__ import annotations

import itertools
import math
from importlib import import_module
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import fingertrack as ft
from fingertrack.testing import acute_triangles, obtuse_triangles, primitive_root

ref = import_module("fingertrack_audit_ref")  # tests/test_audit_ref.py, see conftest.py


def fl(p: Any) -> tuple[float, float]:
    return (float(p[0]), float(p[1]))


def unit(u: Any) -> tuple[float, float]:
    x, y = float(u[0]), float(u[1])
    h = math.hypot(x, y)
    return (x / h, y / h)


def pair_info(v: list, a: int, b: int) -> dict | None:
    """The strict pair {a, b} with its rays keyed by edge."""
    r = ref.strict_pair(v, min(a, b), max(a, b))
    if r is None:
        return None
    rays = {min(a, b): r["ui"], max(a, b): r["uj"]}
    return {**r, "ray": rays}


def _cross2(a: Any, b: Any) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def diameter(v: list) -> float:
    return max(math.dist(fl(p), fl(q)) for p in v for q in v)


# ------------------------------------------------------------------ certificate check
def tracker_bounds(
    V: tuple[float, float],
    ua: tuple[float, float],
    ub: tuple[float, float],
    sense: int,
    vk: tuple[float, float],
    dk: tuple[float, float],
) -> tuple[float, float]:
    """Range of rho for which the foot of g = V + rho w(psi) on the tracker edge stays on
    it while w turns from ua to ub (by the step angle, in the given sense): the foot
    parameter is s(V) + rho c(psi), affine in rho, so the feasible set is an interval."""
    D = dk[0] ** 2 + dk[1] ** 2
    s0 = ((V[0] - vk[0]) * dk[0] + (V[1] - vk[1]) * dk[1]) / D
    ang = math.atan2(ua[0] * ub[1] - ua[1] * ub[0], ua[0] * ub[0] + ua[1] * ub[1])
    assert (ang > 0) == (sense > 0)
    lo, hi = 0.0, math.inf
    N = 4000
    for q in range(N + 1):
        psi = ang * q / N
        c, s = math.cos(psi), math.sin(psi)
        w = (c * ua[0] - s * ua[1], s * ua[0] + c * ua[1])
        cw = (w[0] * dk[0] + w[1] * dk[1]) / D
        # 0 <= s0 + rho cw <= 1
        if cw > 0:
            hi = min(hi, (1 - s0) / cw)
            lo = max(lo, -s0 / cw)
        elif cw < 0:
            hi = min(hi, -s0 / cw)
            lo = max(lo, (1 - s0) / cw)
    return lo, hi


def check_certificate(coords: Any, c: Any) -> None:
    P = ft.Polygon(coords)
    v = ref.canonical(coords)
    n, m = len(v), len(c.edges)
    E = list(c.edges)
    scale = diameter(v)
    assert E[0] == min(E)
    assert c.direction in ("ccw", "cw")
    sense = 1 if c.direction == "ccw" else -1
    infos = []
    for k in range(m):
        a, b = E[k], E[(k + 1) % m]
        assert a != b and E[(k + 2) % m] != a
        info = pair_info(v, a, b)
        assert info is not None, f"step {k}: {a}-{b} is not a strict pair"
        # the step turns the object in the cycle's sense: sign det(u_a, u_b)
        assert ref.sign(ref.det(info["ray"][a], info["ray"][b])) == sense
        infos.append(info)
    V = [fl(info["V"]) for info in infos]
    assert np.allclose(c.apexes, V, rtol=1e-12, atol=1e-12 * scale)
    theta = np.array([info["theta"] for info in infos])
    assert np.allclose(c.step_angles, theta, rtol=1e-12, atol=1e-14)
    assert c.rotation_per_lap == pytest.approx(theta.sum(), rel=1e-12)
    w = (m * math.pi - c.rotation_per_lap) / (2 * math.pi)
    if P.is_convex:
        assert w == pytest.approx(round(w), abs=1e-9) and round(w) >= 1
    # l_k = |V_{k-1} V_k|, x_k + x_{k+1} = l_k
    ell = np.array([math.dist(V[k - 1], V[k]) for k in range(m)])
    x = np.asarray(c.landing_distances)
    for k in range(m):
        assert x[k] + x[(k + 1) % m] == pytest.approx(ell[k], abs=1e-10 * scale)
    if m % 2 == 1:
        xs = [0.5 * sum((-1) ** i * ell[(j + i) % m] for i in range(m)) for j in range(m)]
        assert np.allclose(x, xs, rtol=0, atol=1e-10 * scale)
        assert c.lap_map == "reflection" and c.free_range is None
    else:
        alt = sum((-1) ** i * ell[i] for i in range(m))
        assert abs(alt) <= 1e-9 * scale
        assert c.lap_map == "identity"
        lo, hi = c.free_range
        assert lo <= x[0] <= hi and x[0] == pytest.approx((lo + hi) / 2, abs=1e-10 * scale)
        # the family x_k + (-1)^k s: every interval, tracker and rho > 0 bound is an
        # interval of s; their intersection is the feasible range of x_0
        vf_ = [fl(p) for p in v]
        s_lo, s_hi = -math.inf, math.inf
        for k in range(m):
            j = (k + 1) % m
            kt = E[(k + 2) % m]
            d = (vf_[(kt + 1) % n][0] - vf_[kt][0], vf_[(kt + 1) % n][1] - vf_[kt][1])
            tl, th = tracker_bounds(
                V[k], unit(infos[k]["ray"][E[k]]), unit(infos[k]["ray"][E[j]]), sense, vf_[kt], d
            )
            ilo, ihi = infos[k]["rho_interval"]
            bound_lo, bound_hi = max(ilo, tl, 0.0), min(ihi, th)
            if j % 2 == 0:
                s_lo, s_hi = max(s_lo, bound_lo - x[j]), min(s_hi, bound_hi - x[j])
            else:
                s_lo, s_hi = max(s_lo, x[j] - bound_hi), min(s_hi, x[j] - bound_lo)
        assert lo == pytest.approx(x[0] + s_lo, rel=1e-6, abs=1e-6 * scale)
        assert hi == pytest.approx(x[0] + s_hi, rel=1e-6, abs=1e-6 * scale)
    # apex distances rho_k = |V_k F_k| = x_{k+1}
    assert np.allclose(c.apex_distances, np.roll(x, -1), rtol=0, atol=1e-10 * scale)
    # blocked grip centres: on E_k at x_k from V_{k-1} along E_k's ray from V_{k-1}
    F = np.asarray(c.grip_centres)
    for k in range(m):
        u_prev = unit(infos[k - 1]["ray"][E[k]])  # ray of E_k from V_{k-1}
        u_here = unit(infos[k]["ray"][E[k]])  # ray of E_k from V_k
        p1 = (V[k - 1][0] + x[k] * u_prev[0], V[k - 1][1] + x[k] * u_prev[1])
        p2 = (V[k][0] + x[(k + 1) % m] * u_here[0], V[k][1] + x[(k + 1) % m] * u_here[1])
        assert np.allclose(F[k], p1, rtol=0, atol=1e-9 * scale)
        assert np.allclose(F[k], p2, rtol=0, atol=1e-9 * scale)
        assert -1e-12 <= ref.foot_param([fl(p) for p in v], E[k], F[k]) <= 1 + 1e-12, (
            "blocked grip centre off its edge"
        )
    # margins: fixed interval margins exactly, tracker margins by sampling the arc
    M = np.asarray(c.margins, dtype=float)
    assert M.shape == (m, 4)
    vf = [fl(p) for p in v]
    all_margins = []
    for k in range(m):
        lo, hi = infos[k]["rho_interval"]
        rho = x[(k + 1) % m]
        assert M[k, 0] == pytest.approx(rho - lo, abs=1e-9 * scale)
        assert M[k, 1] == pytest.approx(hi - rho, abs=1e-9 * scale)
        ua = unit(infos[k]["ray"][E[k]])
        ub = unit(infos[k]["ray"][E[(k + 1) % m]])
        kt = E[(k + 2) % m]
        d = (vf[(kt + 1) % n][0] - vf[kt][0], vf[(kt + 1) % n][1] - vf[kt][1])
        tlo, thi = tracker_bounds(V[k], ua, ub, sense, vf[kt], d)
        assert tlo - 1e-9 * scale <= rho <= thi + 1e-9 * scale
        if math.isfinite(thi):
            assert M[k, 3] == pytest.approx(thi - rho, rel=1e-5, abs=1e-6 * scale)
        else:
            assert M[k, 3] == math.inf
        if tlo > 0:
            assert M[k, 2] == pytest.approx(rho - tlo, rel=1e-5, abs=1e-6 * scale)
        else:
            assert M[k, 2] == math.inf or M[k, 2] == pytest.approx(rho, rel=1e-5)
        all_margins += [rho - lo, hi - rho] + [q for q in (M[k, 2], M[k, 3]) if q != math.inf]
        # the three inward normals positively span R^2
        ns = []
        for e in (E[k], E[(k + 1) % m], kt):
            de = (vf[(e + 1) % n][0] - vf[e][0], vf[(e + 1) % n][1] - vf[e][1])
            ns.append((-de[1], de[0]))
        cr = [ns[i][0] * ns[i - 2][1] - ns[i][1] * ns[i - 2][0] for i in range(3)]
        assert all(q > 0 for q in cr) or all(q < 0 for q in cr)
    assert c.min_margin == pytest.approx(min(all_margins), rel=1e-5, abs=1e-6 * scale)
    assert c.slack == pytest.approx(c.min_margin / P.diameter, rel=1e-12)
    assert P.diameter == pytest.approx(scale, rel=1e-12)
    check_schedule(vf, c)


def check_schedule(v: list, c: Any) -> None:
    """Per step: fixed fingers on E_k at F_k and on E_{k+1} at the foot of F_k, tracker on
    E_{k+2} at the foot of F_k; the finger placed for the next step is the next tracker,
    on E_{k+3} at the foot of F_{k+1}; the finger released is the one on E_k. Fingers hand
    over: step k+1's fixed fingers are step k's finger on E_{k+1} and its tracker."""
    E, m = list(c.edges), len(c.edges)
    F = np.asarray(c.grip_centres)
    sched = c.to_dict()["schedule"]
    assert len(sched) == m
    scale = diameter([ref.fr(p) for p in v])
    assert c.fingers == (3 if m == 3 else 4)
    used = set()
    for k, st_ in enumerate(sched):
        assert st_["step"] == k
        f0, f1 = st_["fixed"]
        tr, place = st_["tracker"], st_["place"]
        assert (f0["edge"], f1["edge"], tr["edge"]) == (E[k], E[(k + 1) % m], E[(k + 2) % m])
        assert np.allclose(f0["point"], F[k], atol=1e-9 * scale)
        assert np.allclose(f1["point"], ref.foot(v, E[(k + 1) % m], F[k]), atol=1e-9 * scale)
        assert np.allclose(tr["point"], ref.foot(v, E[(k + 2) % m], F[k]), atol=1e-9 * scale)
        assert place["edge"] == E[(k + 3) % m]
        nxt = F[(k + 1) % m]
        assert np.allclose(place["point"], ref.foot(v, E[(k + 3) % m], nxt), atol=1e-9 * scale)
        assert st_["release"] == f0["finger"]
        ids = {f0["finger"], f1["finger"], tr["finger"]}
        assert len(ids) == 3
        if m > 3:
            assert place["finger"] not in ids
        used |= ids | {place["finger"]}
        s2 = sched[(k + 1) % m]
        if k + 1 < m:  # within the lap
            assert s2["fixed"][0]["finger"] == f1["finger"]
            assert s2["fixed"][1]["finger"] == tr["finger"]
            assert s2["tracker"]["finger"] == place["finger"]
    assert len(used) == c.fingers


def check_equilibrium(v: list, roles: tuple, contacts: Any, phi: float) -> None:
    """What a quasi-static physics check sees: three frictionless contacts pushing along
    the world inward normals balance (force and torque) with non-negative magnitudes."""
    n = len(v)
    pts = np.asarray(contacts, dtype=float)
    ref_pt = pts.mean(axis=0)
    size = max(np.abs(pts - ref_pt).max(), 1e-300)
    cols = []
    for e, p in zip(roles, pts, strict=True):
        d = (v[(e + 1) % n][0] - v[e][0], v[(e + 1) % n][1] - v[e][1])
        h = math.hypot(*d)
        nw = ref.apply(ref.rot(phi), (-d[1] / h, d[0] / h))
        r = (p - ref_pt) / size  # torque about the contacts' centroid, in units of size
        cols.append((nw[0], nw[1], r[0] * nw[1] - r[1] * nw[0]))
    A = np.array(cols).T  # rows: fx, fy, torque; columns: contacts
    _, sv, vt = np.linalg.svd(A)
    f = vt[-1] if vt[-1].sum() > 0 else -vt[-1]
    assert sv[-1] <= 1e-7, "the three contact normals are not concurrent"
    assert (f >= -1e-7).all(), f"a contact would have to pull: {f}"


# -------------------------------------------------------------------- replay check
def check_replay(coords: Any, c: Any, laps: int = 1, samples: int = 9) -> None:
    v = [fl(p) for p in ref.canonical(coords)]
    _n, m = len(v), len(c.edges)
    E = list(c.edges)
    scale = diameter([ref.fr(p) for p in v])
    T = ft.replay(coords, c, laps=laps, samples_per_step=samples)
    steps = np.asarray(T.step)
    assert sorted(set(steps.tolist())) == list(range(laps * m))
    assert (np.diff(steps) >= 0).all()
    sense = 1 if c.direction == "ccw" else -1
    phi = np.asarray(T.phi)
    t = np.asarray(T.t)
    C = np.asarray(T.contacts)
    CE = np.asarray(T.contact_edges)
    assert phi[0] == 0.0 and np.allclose(t[0], 0.0)
    F0 = np.asarray(c.grip_centres)[0]
    for b in range(laps * m):
        k = b % m
        idx = np.flatnonzero(steps == b)
        a, e1, e2 = E[k], E[(k + 1) % m], E[(k + 2) % m]
        assert (CE[idx] == [a, e1, e2]).all()
        # start and end poses are included; the step turns by sense * theta_k
        assert phi[idx[-1]] - phi[idx[0]] == pytest.approx(sense * c.step_angles[k], abs=1e-12)
        fixed = [(a, tuple(C[idx[0], 0])), (e1, tuple(C[idx[0], 1]))]
        for q in idx:
            # the fixed fingers stay fixed in the world during the step
            assert np.allclose(C[q, :2], C[idx[0], :2], rtol=0, atol=1e-12 * scale)
            tt, objs, Gw = ref.world_pose(v, fixed, float(phi[q]))
            assert np.allclose(t[q], tt, rtol=0, atol=1e-9 * scale), (b, q)
            g_obj = ref.apply(ref.rot(-phi[q]), (Gw[0] - tt[0], Gw[1] - tt[1]))
            M = ref.apply(ref.rot(phi[q]), ref.foot(v, e2, g_obj))
            assert np.allclose(C[q, 2], (M[0] + tt[0], M[1] + tt[1]), atol=1e-9 * scale)
            for e, p in ((a, objs[0]), (e1, objs[1]), (e2, g_obj)):
                assert -1e-9 <= ref.foot_param(v, e, p) <= 1 + 1e-9, (b, q, e)
            check_equilibrium(v, (a, e1, e2), C[q], float(phi[q]))
            # the world grip centre (the instantaneous centre of rotation)
            assert math.dist(Gw, T.grip_centre[q]) <= 1e-9 * scale
        # at the start G sits on the finger on E_k, at the end on the finger on E_{k+1}
        _, _, G_start = ref.world_pose(v, fixed, float(phi[idx[0]]))
        _, _, G_end = ref.world_pose(v, fixed, float(phi[idx[-1]]))
        assert math.dist(G_start, C[idx[0], 0]) <= 1e-9 * scale
        assert math.dist(G_end, C[idx[0], 1]) <= 1e-9 * scale
        if b == 0:
            assert math.dist(G_start, F0) <= 1e-9 * scale
        if b + 1 < laps * m:
            nxt = np.flatnonzero(steps == b + 1)[0]
            assert phi[nxt] == phi[idx[-1]] and np.allclose(t[nxt], t[idx[-1]])
    # object-frame contacts: rot(-phi) (world - t)
    oc = np.asarray(T.object_contacts())
    for q in range(len(phi)):
        for r in range(3):
            w = ref.apply(ref.rot(-phi[q]), (C[q, r, 0] - t[q, 0], C[q, r, 1] - t[q, 1]))
            assert math.dist(w, oc[q, r]) <= 1e-9 * scale
    # a lap turns by rotation_per_lap
    assert phi[-1] == pytest.approx(sense * laps * c.rotation_per_lap, abs=1e-11 * laps)


# ------------------------------------------------------------ 3-cycles by brute force
def three_cycles_reference(coords: Any) -> dict:
    """SPEC 6 for convex polygons: edges a, b, c give a robust 3-cycle iff their lines
    bound an acute triangle T containing the polygon and T's incircle tangent lengths lie
    in the three intervals. Returns {(frozenset, direction): touch points} (None when a
    margin is within rounding of a tie)."""
    v = ref.canonical(coords)
    n = len(v)
    out: dict = {}
    scale = diameter(v)
    for tri in itertools.combinations(range(n), 3):
        infos = [pair_info(v, tri[i], tri[(i + 1) % 3]) for i in range(3)]
        # the inward normals positively span: the half-planes bound a triangle
        ns = [ref.perp(ref.sub(v[(e + 1) % n], v[e])) for e in tri]
        cr = [ref.det(ns[i], ns[(i + 1) % 3]) for i in range(3)]
        if not (all(q > 0 for q in cr) or all(q < 0 for q in cr)):
            continue
        Vs = [
            ref.line_intersection(
                v[tri[i]],
                ref.sub(v[(tri[i] + 1) % n], v[tri[i]]),
                v[tri[(i + 1) % 3]],
                ref.sub(v[(tri[(i + 1) % 3] + 1) % n], v[tri[(i + 1) % 3]]),
            )
            for i in range(3)
        ]
        # acute triangle
        acute = all(
            ref.dot(ref.sub(Vs[i - 1], Vs[i]), ref.sub(Vs[(i + 1) % 3], Vs[i])) > 0
            for i in range(3)
        )
        if not acute or any(info is None for info in infos):
            continue
        # Vs[i] = apex of pair (tri[i], tri[i+1]); tangent length at Vs[i]
        P3 = [fl(p) for p in Vs]
        side = [math.dist(P3[i], P3[(i + 1) % 3]) for i in range(3)]
        s = sum(side) / 2
        tangent = [s - math.dist(P3[(i + 1) % 3], P3[(i + 2) % 3]) for i in range(3)]
        margins = []
        for i in range(3):
            lo, hi = infos[i]["rho_interval"]
            margins += [tangent[i] - lo, hi - tangent[i]]
        if min(abs(q) for q in margins) <= 1e-9 * scale:
            out[frozenset(tri)] = None
        elif min(margins) > 0:
            # touch point on each edge line
            touch = {}
            for i in range(3):
                e = tri[(i + 1) % 3]  # E between apex i and apex i+1
                u = unit(ref.sub(Vs[(i + 1) % 3], Vs[i]))
                touch[e] = (P3[i][0] + tangent[i] * u[0], P3[i][1] + tangent[i] * u[1])
            out[frozenset(tri)] = touch
    return out


def check_three_cycles(coords: Any) -> None:
    expected = three_cycles_reference(coords)
    cycles = ft.find_robust_cycles(coords, max_length=3)
    got = {}
    for c in cycles:
        assert len(c.edges) == 3
        got.setdefault(frozenset(c.edges), set()).add(c.direction)
        touch = expected.get(frozenset(c.edges))
        if touch is not None:
            for e, F in zip(c.edges, np.asarray(c.grip_centres), strict=True):
                assert np.allclose(F, touch[e], atol=1e-9 * ft.Polygon(coords).diameter)
            assert c.rotation_per_lap == pytest.approx(math.pi, abs=1e-12)
    for key, touch in expected.items():
        if touch is None:
            continue  # a tie within f64: the exact search decides
        assert got.get(key) == {"ccw", "cw"}, (sorted(key), got.get(key))
    for key in got:
        assert key in expected, sorted(key)


def check_order(coords: Any, max_length: int = 9) -> list:
    cycles = ft.find_robust_cycles(coords, max_length=max_length)
    keys = []
    for c in cycles:
        E = list(c.edges)
        assert len(E) <= max_length
        assert E[0] == min(E)
        rots = {tuple(E[i:] + E[:i]) for i in range(len(E))}
        keys.append((frozenset(rots), c.direction))
    assert len(set(keys)) == len(keys), "a cycle reported twice"
    # a power of a shorter walk is listed exactly when its root is, with the same slack
    # (feasible iff the root is: docs/conventions.md, "Powers of a cycle")
    by_key = {(tuple(c.edges), c.direction): c for c in cycles}
    for c in cycles:
        root = primitive_root(c.edges)
        if root != tuple(c.edges):
            r = by_key[(root, c.direction)]
            assert c.slack == pytest.approx(r.slack, rel=1e-9, abs=1e-12)
            reps = len(c.edges) // len(root)
            assert c.rotation_per_lap == pytest.approx(reps * r.rotation_per_lap, abs=1e-9)
    for root, d in by_key:
        for k in range(2, max_length // len(root) + 1):
            if primitive_root(root) == root:
                assert (root * k, d) in by_key, ("power not listed", root, k, d)
    diam = ft.Polygon(coords).diameter
    for a, b in itertools.pairwise(cycles):
        ka = (len(a.edges), -a.slack, a.direction != "ccw", a.edges)
        kb = (len(b.edges), -b.slack, b.direction != "ccw", b.edges)
        if len(a.edges) != len(b.edges):
            assert len(a.edges) < len(b.edges)
        elif abs(a.slack - b.slack) * diam > 1e-9 * diam:
            assert a.slack > b.slack
        else:  # equal slack on the resolution grid: ccw first, then edges
            assert (ka[2], ka[3]) <= (kb[2], kb[3]) or abs(a.slack - b.slack) > 1e-13
    first = ft.find_robust_cycle(coords, max_length=max_length)
    if cycles:
        assert first is not None and first.edges == cycles[0].edges
        assert first.direction == cycles[0].direction
        an = ft.analyze(coords, max_length=max_length)
        assert an.verdict == "rotatable" and an.cycle is not None
        assert an.cycle.edges == cycles[0].edges and an.cycle.direction == cycles[0].direction
    else:
        assert first is None
    return cycles


# ------------------------------------------------------------------- input families
@st.composite
def corner_cut_triangles(draw: st.DrawFn) -> np.ndarray:
    """An acute triangle with some corners cut off (TV4-style parts)."""
    tri = np.asarray(draw(acute_triangles(1000)), dtype=float)
    assume(abs(_cross2(tri[1] - tri[0], tri[2] - tri[0])) > 1e3)
    pts = []
    for i in range(3):
        a, b, c = tri[i - 1], tri[i], tri[(i + 1) % 3]
        if draw(st.booleans()):
            f1, f2 = draw(st.floats(0.03, 0.3)), draw(st.floats(0.03, 0.3))
            pts.append(b + f1 * (a - b))
            pts.append(b + f2 * (c - b))
        else:
            pts.append(b)
    return np.array(pts)


@settings(max_examples=40, deadline=None)
@given(acute_triangles(1000))
def test_acute_triangle_certificates(tri: Any) -> None:
    tri = np.asarray(tri, dtype=float)
    assume(abs(_cross2(tri[1] - tri[0], tri[2] - tri[0])) > 1e2)
    cycles = check_order(tri)
    assert [len(c.edges) for c in cycles] == [3, 3, 6, 6, 9, 9]
    assert {c.direction for c in cycles} == {"ccw", "cw"}
    for c in cycles:
        check_certificate(tri, c)
    check_replay(tri, cycles[0], laps=2, samples=5)
    check_three_cycles(tri)


@settings(max_examples=30, deadline=None)
@given(obtuse_triangles(1000))
def test_obtuse_triangles_have_no_cycle(tri: Any) -> None:
    assert ft.find_robust_cycles(tri) == []
    an = ft.analyze(tri)
    assert an.verdict == "not_rotatable" and an.cycle is None


@pytest.mark.parametrize(
    "tri",
    [
        [(0, 0), (4, 0), (0, 3)],
        [(0, 0), (2, 1), (1, 3)],  # right angle at (2, 1), lattice, rotated
        [(0.0, 0.0), (1e-300, 0.0), (0.0, 3e-300)],
        [(5, 5), (5, 1), (8, 5)],
    ],
)
def test_right_triangles_have_no_cycle(tri: Any) -> None:
    v = ref.canonical(tri)
    assert any(
        ref.dot(ref.sub(v[i - 1], v[i]), ref.sub(v[(i + 1) % 3], v[i])) == 0 for i in range(3)
    )
    assert ft.find_robust_cycle(tri) is None
    assert ft.analyze(tri).verdict == "not_rotatable"


@settings(max_examples=40, deadline=None)
@given(corner_cut_triangles())
def test_corner_cut_triangle_certificates_and_three_cycles(coords: np.ndarray) -> None:
    try:
        ft.Polygon(coords)
    except ft.errors.InvalidPolygonError:
        assume(False)
    check_three_cycles(coords)
    cycles = check_order(coords)
    for c in cycles[:4]:
        check_certificate(coords, c)
    if cycles:
        check_replay(coords, cycles[0], laps=1, samples=5)


@settings(max_examples=25, deadline=None)
@given(st.integers(4, 14), st.integers(0, 2**31))
def test_random_convex_polygons(n: int, seed: int) -> None:
    coords = np.asarray(ft.random_convex_polygon(n, seed=seed).vertices)
    check_three_cycles(coords)
    cycles = check_order(coords)
    for c in cycles[:4]:
        check_certificate(coords, c)
    if cycles:
        check_replay(coords, cycles[0], laps=1, samples=5)


def test_tv4_certificate_and_replay(vectors: dict) -> None:
    tv = vectors["TV4_hexagon_integer"]
    H = tv["vertices_ccw"]
    c = ft.find_robust_cycle(H)
    assert c is not None and list(c.edges) == [0, 4, 2] and c.direction == "ccw"
    assert np.allclose(c.landing_distances, tv["x"], rtol=1e-12)
    assert np.allclose(c.apexes, tv["apexes"], atol=1e-12)
    check_certificate(H, c)
    check_replay(H, c, laps=3, samples=7)
    for cc in ft.find_robust_cycles(H):
        check_certificate(H, cc)
        check_replay(H, cc, laps=1, samples=4)


def test_clockwise_input_cycles_are_the_canonical_ones() -> None:
    H = np.array([[12, 0], [102, 0], [108, 15], [48, 90], [36, 90], [4, 10]], dtype=float)
    W = H[::-1].copy()
    P = ft.Polygon(W)
    assert P.input_reversed
    c = ft.find_robust_cycle(W)
    assert c is not None
    check_certificate(W, c)
    check_replay(W, c, laps=1, samples=5)
    # the same segments as the CCW input's certificate
    segs = {tuple(map(tuple, np.asarray(P.vertices)[[e, (e + 1) % 6]].tolist())) for e in c.edges}
    c0 = ft.find_robust_cycle(H)
    segs0 = {tuple(map(tuple, H[[e, (e + 1) % 6]].tolist())) for e in c0.edges}
    assert {frozenset(s) for s in segs} == {frozenset(s) for s in segs0}


@pytest.mark.parametrize("scale", [1e-300, 1e-150, 1.0, 1e150, 1e300])
def test_certificate_scales_with_the_polygon(scale: float) -> None:
    """SPEC 8: coordinates from 1e-300 to 1e300 work; a similarity scales the certificate."""
    H = np.array([[12, 0], [102, 0], [108, 15], [48, 90], [36, 90], [4, 10]], dtype=float)
    c1 = ft.find_robust_cycle(H)
    cs = ft.find_robust_cycle(H * scale)
    assert cs is not None and cs.edges == c1.edges and cs.direction == c1.direction
    assert np.allclose(np.asarray(cs.landing_distances) / scale, c1.landing_distances, rtol=1e-12)
    assert np.allclose(np.asarray(cs.grip_centres) / scale, c1.grip_centres, rtol=1e-12)
    assert np.allclose(cs.step_angles, c1.step_angles, rtol=1e-12)
    assert cs.slack == pytest.approx(c1.slack, rel=1e-12)
    T = ft.replay(H * scale, cs, samples_per_step=4)
    assert np.isfinite(np.asarray(T.t)).all() and np.isfinite(np.asarray(T.contacts)).all()
    T1 = ft.replay(H, c1, samples_per_step=4)
    assert np.allclose(np.asarray(T.t) / scale, T1.t, rtol=1e-9, atol=1e-9)
    assert np.allclose(T.phi, T1.phi, rtol=1e-12, atol=1e-12)


def test_long_cycle_fixtures_certificates_order_and_replay() -> None:
    """The m = 5, 6, 7, 9 walks of tests/fixtures/cycles_long.json (pinwheels, tangential
    quadrilaterals with identity laps, 9-walks with repeated edges) through the same
    independent certificate, schedule (4 fingers), order and replay checks."""
    import json

    data = json.loads((Path(__file__).parent / "fixtures" / "cycles_long.json").read_text())
    lengths = set()
    for rec in data.values():
        V = rec["vertices"]
        cycles = check_order(V)
        assert [(list(c.edges), c.direction) for c in cycles] == [
            (c["edges"], c["direction"]) for c in rec["cycles"]
        ]
        for c in cycles:
            lengths.add(len(c.edges))
            check_certificate(V, c)
            check_replay(V, c, laps=2, samples=3)
    assert {5, 6, 7, 9} <= lengths


# ----------------------------------------------- closed walks by brute force (any polygon)
def walk_feasible(v: list, E: list, scale: float) -> tuple[bool | None, str | None]:
    """Independent feasibility of an odd closed walk (SPEC 6, exact form of Thm 3.7): x*
    from the alternating sums, x_{k+1} in I_k (rho > 0), the tracker's foot on E_{k+2}
    throughout step k, the three inward normals positively spanning. (None, None) for a
    margin within 1e-7 of zero (left to the exact search)."""
    m, n = len(E), len(v)
    infos = []
    for k in range(m):
        a, b = E[k], E[(k + 1) % m]
        info = pair_info(v, a, b) if a != b and E[(k + 2) % m] != a else None
        if info is None:
            return False, None
        infos.append(info)
    senses = {
        ref.sign(ref.det(infos[k]["ray"][E[k]], infos[k]["ray"][E[(k + 1) % m]])) for k in range(m)
    }
    if len(senses) != 1:
        return False, None
    sense = senses.pop()
    V = [fl(i["V"]) for i in infos]
    ell = [math.dist(V[k - 1], V[k]) for k in range(m)]
    x = [0.5 * sum((-1) ** i * ell[(j + i) % m] for i in range(m)) for j in range(m)]
    vf = [fl(p) for p in v]
    margins = []
    for k in range(m):
        lo, hi = infos[k]["rho_interval"]
        rho = x[(k + 1) % m]
        margins += [rho - lo, hi - rho, rho]
        ua = unit(infos[k]["ray"][E[k]])
        ub = unit(infos[k]["ray"][E[(k + 1) % m]])
        kt = E[(k + 2) % m]
        d = (vf[(kt + 1) % n][0] - vf[kt][0], vf[(kt + 1) % n][1] - vf[kt][1])
        tlo, thi = tracker_bounds(V[k], ua, ub, sense, vf[kt], d)
        margins += [rho - tlo, thi - rho]
        ns = [ref.perp(ref.sub(v[(e + 1) % n], v[e])) for e in (E[k], E[(k + 1) % m], kt)]
        cr = [ref.det(ns[i], ns[i - 2]) for i in range(3)]
        if not (all(q > 0 for q in cr) or all(q < 0 for q in cr)):
            return False, None
    if min(abs(q) for q in margins) <= 1e-7 * scale:
        return None, None
    return min(margins) > 0, ("ccw" if sense > 0 else "cw")


def odd_walks_by_brute_force(coords: Any, max_length: int = 5) -> tuple[set, int]:
    v = ref.canonical(coords)
    n = len(v)
    scale = diameter(v)
    nbr = {i: [j for j in range(n) if j != i and pair_info(v, i, j)] for i in range(n)}
    found, ties = set(), 0

    def canon(E: list) -> tuple:
        return min(tuple(E[j:] + E[:j]) for j in range(len(E)) if E[j] == min(E))

    def walk(path: list) -> None:
        nonlocal ties
        if len(path) % 2 == 1 and len(path) >= 3 and path[0] in nbr[path[-1]]:
            ok, direction = walk_feasible(v, path, scale)
            if ok is None:
                ties += 1
            elif ok:
                found.add((canon(path), direction))
        if len(path) < max_length:
            for j in nbr[path[-1]]:
                if len(path) < 2 or j != path[-2]:
                    walk([*path, j])

    for s in range(n):
        walk([s])
    return found, ties


@st.composite
def lattice_star_polygons(draw: st.DrawFn) -> list:
    n = draw(st.integers(5, 9))
    pts = draw(
        st.lists(
            st.tuples(st.integers(-8, 8), st.integers(-8, 8)), min_size=n, max_size=n, unique=True
        )
    )
    pts.sort(key=lambda p: math.atan2(p[1] - 0.0567, p[0] - 0.1234))
    try:
        ft.Polygon(pts)
    except ft.errors.InvalidPolygonError:
        assume(False)
    return pts


@settings(max_examples=40, deadline=None)
@given(lattice_star_polygons())
def test_odd_walks_equal_a_brute_force_on_lattice_polygons(pts: list) -> None:
    """Every feasible closed walk of odd length <= 5 found by brute force over the strict
    pairs (with the independent feasibility test) is reported, and nothing else; a
    not_rotatable verdict never meets a feasible walk of length <= 7."""
    found, ties = odd_walks_by_brute_force(pts, 5)
    got = {
        (tuple(c.edges), c.direction)
        for c in ft.find_robust_cycles(pts, max_length=5)
        if len(c.edges) % 2 == 1
    }
    if ties == 0:
        assert got == found
    a = ft.analyze(pts)
    if a.verdict == "not_rotatable":
        assert not odd_walks_by_brute_force(pts, 7)[0]
    if found:
        assert a.verdict == "rotatable"


def test_powers_of_a_cycle_are_reported_as_closed_walks() -> None:
    """SPEC 6 lists each feasible closed walk once per edge sequence up to rotation: the
    powers of TV3's 3-cycles too. The doubled walk is even with an exactly zero alternating
    sum, so its lap is the identity and its free range is the set of 6-periodic starts,
    |A X0| in (0, 2 x*) (FINDINGS, TV3: 2 x* = 4.98204056970); its certificate sits at the
    midpoint x*, the root's fixed point, with the root's slack."""
    T = [(0, 0), (6, 0), (2, 5)]
    cycles = ft.find_robust_cycles(T, max_length=9)
    by = {(c.edges, c.direction): c for c in cycles}
    assert list(by) == [
        ((0, 2, 1), "ccw"),
        ((0, 1, 2), "cw"),
        ((0, 2, 1, 0, 2, 1), "ccw"),
        ((0, 1, 2, 0, 1, 2), "cw"),
        ((0, 2, 1) * 3, "ccw"),
        ((0, 1, 2) * 3, "cw"),
    ]
    for d, root in [("ccw", (0, 2, 1)), ("cw", (0, 1, 2))]:
        r, two, three = by[(root, d)], by[(root * 2, d)], by[(root * 3, d)]
        assert (r.lap_map, two.lap_map, three.lap_map) == ("reflection", "identity", "reflection")
        np.testing.assert_allclose(two.landing_distances, list(r.landing_distances) * 2)
        np.testing.assert_allclose(three.grip_centres, np.vstack([r.grip_centres] * 3))
        assert two.slack == pytest.approx(r.slack) and three.slack == pytest.approx(r.slack)
        assert two.rotation_per_lap == pytest.approx(2 * math.pi)
        lo, hi = two.free_range
        assert hi - lo == pytest.approx(4.98204056970, abs=1e-9)
        assert two.landing_distances[0] == pytest.approx(0.5 * (lo + hi))
        ft.replay(T, two, laps=1)
    lo, hi = by[((0, 1, 2, 0, 1, 2), "cw")].free_range
    assert lo == pytest.approx(0.0, abs=1e-12) and hi == pytest.approx(4.98204056970, abs=1e-9)
