"""Audit: shared independent reference computations (no tests in this file).

Everything here is written from SPEC.md alone, in exact rational arithmetic
(``fractions.Fraction`` on the input floats, which are exact binary rationals), without
calling fingertrack: polygon canonicalisation, the first exit of a normal ray from the closed
polygon (brute force over every edge plus exact point-in-closed-polygon tests), the literal
and strict pairing rules, and a world-frame simulation of a grip (the fixed fingers are world
points; the object pose is solved from the two bilateral contact constraints).

The audit test files load this module by path (pytest runs in importlib mode, so test files
cannot import each other by name).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from fractions import Fraction as Fr
from typing import Any

from hypothesis import assume
from hypothesis import strategies as st

import fingertrack as ft

Pt = tuple[Fr, Fr]


# ----------------------------------------------------------------------------- basics
def fr(p: Sequence[float]) -> Pt:
    return (Fr(float(p[0])), Fr(float(p[1])))


def sub(a: Pt, b: Pt) -> Pt:
    return (a[0] - b[0], a[1] - b[1])


def add(a: Pt, b: Pt) -> Pt:
    return (a[0] + b[0], a[1] + b[1])


def mul(s: Fr, a: Pt) -> Pt:
    return (s * a[0], s * a[1])


def dot(a: Pt, b: Pt) -> Fr:
    return a[0] * b[0] + a[1] * b[1]


def det(a: Pt, b: Pt) -> Fr:
    return a[0] * b[1] - a[1] * b[0]


def perp(a: Pt) -> Pt:
    return (-a[1], a[0])


def orient(a: Pt, b: Pt, c: Pt) -> int:
    d = det(sub(b, a), sub(c, a))
    return (d > 0) - (d < 0)


def sign(x: Fr) -> int:
    return (x > 0) - (x < 0)


def sign_a_plus_b_sqrt(a: Fr, b: Fr, q: Fr) -> int:
    """Exact sign of a + b*sqrt(q), q >= 0."""
    sa, sb = sign(a), sign(b) if q != 0 else 0
    if sb == 0:
        return sa
    if sa == 0 or sa == sb:
        return sb if sa == 0 else sa
    # opposite signs: compare a^2 with b^2 q
    return sa * sign(a * a - b * b * q)


def signed_area2(v: Sequence[Pt]) -> Fr:
    n = len(v)
    return sum((det(v[i], v[(i + 1) % n]) for i in range(n)), Fr(0))


def canonical(coords: Any) -> list[Pt]:
    """SPEC 2/9: drop a closing vertex equal to the first, reverse clockwise input keeping
    the first vertex (v_i = w_{(n-i) mod n})."""
    w = [fr(p) for p in coords]
    if len(w) > 1 and w[0] == w[-1]:
        w = w[:-1]
    if signed_area2(w) < 0:
        n = len(w)
        w = [w[(n - i) % n] for i in range(n)]
    return w


def on_segment(p: Pt, a: Pt, b: Pt) -> bool:
    if orient(a, b, p) != 0:
        return False
    return min(a[0], b[0]) <= p[0] <= max(a[0], b[0]) and min(a[1], b[1]) <= p[1] <= max(a[1], b[1])


def in_closed_polygon(p: Pt, v: Sequence[Pt]) -> bool:
    n = len(v)
    for k in range(n):
        if on_segment(p, v[k], v[(k + 1) % n]):
            return True
    inside = False
    for k in range(n):
        a, b = v[k], v[(k + 1) % n]
        if (a[1] > p[1]) != (b[1] > p[1]):
            x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
            if x > p[0]:
                inside = not inside
    return inside


def is_convex(v: Sequence[Pt]) -> bool:
    n = len(v)
    return all(orient(v[i - 1], v[i], v[(i + 1) % n]) > 0 for i in range(n))


# ------------------------------------------------------------------ exits and shadows
def first_exit(v: Sequence[Pt], o: Pt, d: Pt) -> Fr:
    """Parameter s* >= 0 of the first exit of the ray o + s d (s >= 0) from the closed
    polygon v (o on its boundary): brute force over every edge, exact. Grazing a vertex or
    running along an edge is not an exit."""
    n = len(v)
    cand = {Fr(0)}
    for k in range(n):
        p, q = v[k], v[(k + 1) % n]
        e = sub(q, p)
        den = det(d, e)
        po = sub(p, o)
        if den != 0:
            s = det(po, e) / den
            u = det(po, d) / den
            if s >= 0 and 0 <= u <= 1:
                cand.add(s)
        elif det(po, d) == 0:
            dd = dot(d, d)
            for r in (p, q):
                s = dot(sub(r, o), d) / dd
                if s >= 0:
                    cand.add(s)
    ss = sorted(cand)
    for a, b in itertools.pairwise(ss):
        mid = add(o, mul((a + b) / 2, d))
        if not in_closed_polygon(mid, v):
            return a
    return ss[-1]


def endpoint_exit(v: Sequence[Pt], i: int, right: bool) -> tuple[Pt, Fr]:
    """Exit of the inward normal at v_i (right=False, the paper's e_i^L) or v_{i+1}
    (right=True) of edge e_i: (exact point, exact s* in units of |d_i|). SPEC 4: at an
    acute or right vertex the exit is the vertex itself."""
    n = len(v)
    a, b = v[i], v[(i + 1) % n]
    d = sub(b, a)
    nrm = perp(d)
    o = b if right else a
    other = sub(v[(i + 2) % n], b) if right else sub(v[(i - 1) % n], a)
    # convex right angle at the vertex: the neighbouring edge runs along the normal
    if dot(other, d) == 0 and det(d, other) > 0:
        return o, Fr(0)
    s = first_exit(v, o, nrm)
    return add(o, mul(s, nrm)), s


def exit_edge_halfopen(v: Sequence[Pt], p: Pt) -> tuple[int, int | None]:
    """(edge k with p on [v_k, v_{k+1}), vertex index if p is a vertex)."""
    n = len(v)
    for k in range(n):
        if p == v[k]:
            return k, k
    for k in range(n):
        if on_segment(p, v[k], v[(k + 1) % n]):
            return k, None
    raise AssertionError("exit point not on the boundary")


def shadow_area(v: Sequence[Pt], i: int) -> Fr:
    """Exact area of shadow(e_i) = integral of s*(x) over e_i (in |d_i|-scaled units times
    |d_i|^2: returns the area exactly). s* is linear between the projections of the
    vertices on e_i, so the midpoint rule on each piece is exact."""
    n = len(v)
    a, b = v[i], v[(i + 1) % n]
    d = sub(b, a)
    D = dot(d, d)
    nrm = perp(d)
    ts = {Fr(0), Fr(1)}
    for p in v:
        t = dot(sub(p, a), d) / D
        if 0 < t < 1:
            ts.add(t)
    ts_sorted = sorted(ts)
    total = Fr(0)
    for t0, t1 in itertools.pairwise(ts_sorted):
        tm = (t0 + t1) / 2
        o = add(a, mul(tm, d))
        s = first_exit(v, o, nrm)
        total += (t1 - t0) * s
    return total * D  # (t in units of |d|) * (s in units of |d|)


# ------------------------------------------------------------------------ pairing
def edges(v: Sequence[Pt]) -> list[tuple[Pt, Pt]]:
    n = len(v)
    return [(v[k], v[(k + 1) % n]) for k in range(n)]


def literal_pair(v: Sequence[Pt], i: int, j: int) -> bool:
    """Def 3.3 by orthogonal projection (closed); parallel edges only when facing."""
    (pi, qi), (pj, qj) = edges(v)[i], edges(v)[j]
    di, dj = sub(qi, pi), sub(qj, pj)

    def meets(p0: Pt, d: Pt, r0: Pt, r1: Pt) -> bool:
        D = dot(d, d)
        t0, t1 = dot(sub(r0, p0), d) / D, dot(sub(r1, p0), d) / D
        return max(min(t0, t1), 0) <= min(max(t0, t1), 1)

    if det(di, dj) == 0 and dot(perp(di), perp(dj)) >= 0:
        return False
    return meets(pi, di, pj, qj) and meets(pj, dj, pi, qi)


def line_intersection(p: Pt, d: Pt, q: Pt, e: Pt) -> Pt:
    den = det(d, e)
    s = det(sub(q, p), e) / den
    return add(p, mul(s, d))


def strict_pair(v: Sequence[Pt], i: int, j: int) -> dict[str, Any] | None:
    """SPEC 5 strict rule, exact; returns the apex, theta and the rho interval (floats) or
    None when not strictly pairable."""
    (pi, qi), (pj, qj) = edges(v)[i], edges(v)[j]
    di, dj = sub(qi, pi), sub(qj, pj)
    c = det(di, dj)
    if c == 0:
        return None
    V = line_intersection(pi, di, pj, dj)
    # ray u_i: the half of line_i inside the closed inner half-plane of e_j
    ui = mul(Fr(sign(dot(perp(dj), di))), di)
    uj = mul(Fr(sign(dot(perp(di), dj))), dj)
    gamma = dot(ui, uj)  # sign of cos theta
    if gamma <= 0:
        return None
    al = [dot(sub(p, V), ui) for p in (pi, qi)]
    be = [dot(sub(p, V), uj) for p in (pj, qj)]
    if min(al) < 0 or min(be) < 0:
        return None
    ai_, bi_ = min(al), max(al)  # times |d_i|
    aj_, bj_ = min(be), max(be)  # times |d_j|
    Di, Dj = dot(di, di), dot(dj, dj)
    # a_x <= b_y cos(theta) for all x, y (cos = gamma / (|di||dj|))
    ok = (
        sign_a_plus_b_sqrt(gamma * bi_, -ai_, Di * Dj) >= 0
        and ai_ * Dj <= bj_ * gamma
        and aj_ * Di <= bi_ * gamma
        and sign_a_plus_b_sqrt(gamma * bj_, -aj_, Di * Dj) >= 0
    )
    if not ok:
        return None
    li, lj = math.sqrt(Di), math.sqrt(Dj)
    a = max(float(ai_) / li, float(aj_) / lj)
    b = min(float(bi_) / li, float(bj_) / lj)
    cos_t = float(gamma) / (li * lj)
    theta = math.atan2(abs(float(c)) / (li * lj), cos_t)
    return {
        "apex": (float(V[0]), float(V[1])),
        "theta": theta,
        "rho_interval": (a / math.cos(theta), b),
        "length_interval": (a * math.tan(theta), b * math.sin(theta)),
        "V": V,
        "ui": ui,
        "uj": uj,
    }


# ------------------------------------------------------------- world-frame grip model
def rot(phi: float) -> tuple[tuple[float, float], tuple[float, float]]:
    c, s = math.cos(phi), math.sin(phi)
    return ((c, -s), (s, c))


def apply(R: Any, x: Sequence[float]) -> tuple[float, float]:
    return (R[0][0] * x[0] + R[0][1] * x[1], R[1][0] * x[0] + R[1][1] * x[1])


def world_pose(
    verts: Any, fixed: Sequence[tuple[int, Sequence[float]]], phi: float
) -> tuple[tuple[float, float], list[tuple[float, float]], tuple[float, float]]:
    """World-frame kinematics of a grip at rotation phi: the fixed fingers F are world
    points that must stay on the (moving) lines of their edges. Solve the two linear
    equations (R n_k) . (F_k - t) = n_k . v_k for the translation t. Returns t, the
    object-frame positions of the fixed contacts, and the world grip centre (the
    intersection of the world normal lines at the fixed fingers)."""
    R = rot(phi)
    rows, rhs = [], []
    normals = []
    for k, F in fixed:
        a, b = verts[k], verts[(k + 1) % len(verts)]
        d = (b[0] - a[0], b[1] - a[1])
        nrm = (-d[1], d[0])
        Rn = apply(R, nrm)
        normals.append(Rn)
        rows.append(Rn)
        rhs.append(Rn[0] * F[0] + Rn[1] * F[1] - (nrm[0] * a[0] + nrm[1] * a[1]))
    (a11, a12), (a21, a22) = rows
    dd = a11 * a22 - a12 * a21
    t = ((rhs[0] * a22 - a12 * rhs[1]) / dd, (a11 * rhs[1] - a21 * rhs[0]) / dd)
    Rinv = rot(-phi)
    objs = [apply(Rinv, (F[0] - t[0], F[1] - t[1])) for _, F in fixed]
    # world normal lines F_1 + s n_1, F_2 + r n_2 meet at G
    (F1, F2), (n1, n2) = [f for _, f in fixed], normals
    den = n1[0] * (-n2[1]) - n1[1] * (-n2[0])
    rx, ry = F2[0] - F1[0], F2[1] - F1[1]
    s = (rx * (-n2[1]) - ry * (-n2[0])) / den
    G = (F1[0] + s * n1[0], F1[1] + s * n1[1])
    return t, objs, G


def foot_param(verts: Any, k: int, p: Sequence[float]) -> float:
    """Parameter of the foot of object-frame point p on edge k (0..1 on the edge)."""
    a, b = verts[k], verts[(k + 1) % len(verts)]
    d = (b[0] - a[0], b[1] - a[1])
    return ((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / (d[0] ** 2 + d[1] ** 2)


def foot(verts: Any, k: int, p: Sequence[float]) -> tuple[float, float]:
    a, b = verts[k], verts[(k + 1) % len(verts)]
    s = foot_param(verts, k, p)
    return (a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]))


@st.composite
def lattice_star_polygons(draw: st.DrawFn, lo: int = 4, hi: int = 10, r: int = 6) -> list:
    """Simple, mostly non-convex lattice polygons: distinct grid points sorted by angle
    about an off-lattice centre (star-shaped, so simple unless three points are collinear
    through a straight vertex, which Polygon rejects: those draws are discarded)."""
    n = draw(st.integers(lo, hi))
    pts = draw(
        st.lists(
            st.tuples(st.integers(-r, r), st.integers(-r, r)), min_size=n, max_size=n, unique=True
        )
    )
    pts.sort(key=lambda p: math.atan2(p[1] - 0.0567, p[0] - 0.1234))
    try:
        ft.Polygon(pts)
    except ft.errors.InvalidPolygonError:
        assume(False)
    return pts
