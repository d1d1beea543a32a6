"""Robust cycles longer than triangles (m = 5, 6, 7, 9, 11, 13), verified independently.

The polygons (``tests/fixtures/cycles_long.json``, rebuilt by :func:`build_families`):

- pinwheels: the tangent lines of a regular k-gon circumscribed about a circle, each side
  stretched past one corner and cut short of the other, joined by short connectors (a
  non-convex 2k-gon); their star cycles {5/2}, {7/3}, {9/4} (and {11/5}, {13/6} beyond the
  default bound) are robust cycles of length k (one lap turns the part by pi); on the
  plain k-gon the same walks fail at the tracker (FINDINGS 8), which is why the sides must
  be longer than the k-gon's;
- a tangential quadrilateral with rational touch points (every length, cosine and bound of
  its cycles is rational): four 3-cycles, two 6-walks with an identity lap (even m: the
  alternating sum of the l_k is exactly 0) and four 9-walks; the same with a reflex dent
  at a vertex the cycles do not use (even m in a non-convex polygon);
- a generic convex quadrilateral with two 3-cycles on a shared pair of edges, and a
  non-convex lattice pentagon: 9-walks made of three 3-cycle laps (reflection laps);
- a rational pinwheel whose star cycle has exact tracker ties at every step (slack exactly
  0), its 1e-8 perturbations, and its binary near-ties (divided by d).

Each certificate is checked against code that shares nothing with the library but
``Polygon.vertices``: a world-frame re-simulation of the robust protocol from SPEC 3 (two
fingers fixed in the world, the pose that keeps them on their edges, the grip centre where
their world normals meet, the tracker at its foot on the third edge, the step ended when the
grip centre reaches the leading finger), ``ft.replay``, and Theorem 3.7 in its exact form
(``fractions`` where every quantity is rational, ``mpmath`` at 60 digits otherwise: x*,
the even-m alternating sum and free range, the interval and tracker conditions and the
certificate's margins). The negative side: strict pairs by brute force in exact
rationals, the step graph rebuilt from SPEC 6, the proofs of ``not_rotatable`` re-derived,
and a one-sided brute-force search of closed walks (length <= 6, and <= 9 on small
families) with an independent feasibility test.
"""

from __future__ import annotations

import itertools
import json
import math
from fractions import Fraction
from pathlib import Path
from typing import Any

import mpmath
import networkx as nx
import numpy as np
import pytest

import fingertrack as ft
from fingertrack.testing import primitive_root

FIXTURE = Path(__file__).parent / "fixtures" / "cycles_long.json"
mpmath.mp.dps = 60

Vec = tuple[Fraction, Fraction]


# --------------------------------------------------------------------------------------
# polygon families
# --------------------------------------------------------------------------------------


def pinwheel(k: int, beta: float, gamma: float, radius: float = 1000.0) -> list[list[int]]:
    """Side j of the regular k-gon circumscribed about a circle (touch point T_j, CCW
    direction d_j) becomes the segment T_j + [-beta, gamma] * radius * d_j (beta past the
    corner before T_j, gamma short of the corner after it); rounded to integers."""
    out = []
    for j in range(k):
        ph = 2 * math.pi * j / k
        t = np.array([math.cos(ph), math.sin(ph)]) * radius
        d = np.array([-math.sin(ph), math.cos(ph)]) * radius
        out.append(t - beta * d)
        out.append(t + gamma * d)
    return [[round(float(x)), round(float(y))] for x, y in out]


def _circle_point(t: Fraction | None) -> Vec:
    """The rational point of the unit circle with tan(angle / 2) = t ((-1, 0) for None)."""
    if t is None:
        return Fraction(-1), Fraction(0)
    return (1 - t * t) / (1 + t * t), 2 * t / (1 + t * t)


def tangential_polygon(params: list[Fraction | None]) -> list[list[int]]:
    """The polygon of the tangent lines of the unit circle at rational points, scaled to
    integers (the tangents at p and q meet at (p + q) / (1 + p.q))."""
    ps = sorted((_circle_point(t) for t in params), key=lambda p: math.atan2(p[1], p[0]))
    verts = []
    for p, q in zip([ps[-1], *ps[:-1]], ps, strict=True):
        d = 1 + p[0] * q[0] + p[1] * q[1]
        verts.append(((p[0] + q[0]) / d, (p[1] + q[1]) / d))
    scale = math.lcm(*(c.denominator for v in verts for c in v))
    return [[int(c * scale) for c in v] for v in verts]


def build_families() -> dict[str, list[list[int]]]:
    pin5 = pinwheel(5, 1.05, 0.7)
    return {
        "pinwheel5": pin5,
        "pinwheel5_mirrored": [[-x, y] for x, y in reversed(pin5)],
        "pinwheel7": pinwheel(7, 0.85, 0.45),
        "pinwheel9": pinwheel(9, 0.7, 0.35),
        "tangential_quad": tangential_polygon(
            [Fraction(-2, 3), Fraction(1, 4), Fraction(2), Fraction(-2)]
        ),
        # the same lines, vertex 0 replaced by a reflex dent (edges 0-3 keep their lines and
        # the parts the cycles use; the dent edges have integer lengths too): even m in a
        # non-convex polygon, still all rational
        "dented_tangential_hexagon": [
            [-310, -30],
            [-30, -240],
            [294, -105],
            [70, 315],
            [-310, 30],
            [-270, 0],
        ],
        "two_triangle_quad": [[-903, -978], [1185, -764], [642, 974], [-903, 978]],
        "lattice_pentagon": [[695, 426], [-473, 112], [-156, -982], [114, -400], [867, -314]],
    }


def _cycle_record(c: Any) -> dict[str, Any]:
    return {
        "edges": list(c.edges),
        "direction": c.direction,
        "lap_map": c.lap_map,
        "rotation_per_lap": c.rotation_per_lap,
        "landing_distances": [float(x) for x in c.landing_distances],
    }


def write_fixture() -> None:  # pragma: no cover - run by hand to refresh the fixture
    data = {}
    for name, v in build_families().items():
        P = ft.Polygon(v)
        data[name] = {
            "vertices": v,
            "convex": P.is_convex,
            "cycles": [_cycle_record(c) for c in ft.find_robust_cycles(P, max_length=9)],
        }
    FIXTURE.write_text(json.dumps(data, indent=1) + "\n")


@pytest.fixture(scope="module")
def fixture() -> dict[str, Any]:
    return json.loads(FIXTURE.read_text())


@pytest.fixture(scope="module")
def certified(fixture: dict[str, Any]) -> list[tuple[str, ft.Polygon, Any]]:
    out = []
    for name, rec in fixture.items():
        P = ft.Polygon(rec["vertices"])
        for c in ft.find_robust_cycles(P, max_length=9):
            out.append((name, P, c))
    return out


# --------------------------------------------------------------------------------------
# the library against the fixture; lengths seen
# --------------------------------------------------------------------------------------


def test_fixture_polygons_are_rebuilt_exactly(fixture: dict[str, Any]) -> None:
    fams = build_families()
    assert set(fams) == set(fixture)
    for name, v in fams.items():
        assert fixture[name]["vertices"] == v, name
        # the input is already CCW and canonical: edge indices are the fixture's
        P = ft.Polygon(v)
        assert not P.input_reversed
        assert P.vertices.tolist() == [[float(x), float(y)] for x, y in v]


def test_cycles_of_length_5_6_7_9_are_found(fixture: dict[str, Any]) -> None:
    lengths: dict[tuple[int, bool], int] = {}
    for name, rec in fixture.items():
        P = ft.Polygon(rec["vertices"])
        got = [_cycle_record(c) for c in ft.find_robust_cycles(P, max_length=9)]
        assert [(g["edges"], g["direction"]) for g in got] == [
            (w["edges"], w["direction"]) for w in rec["cycles"]
        ], name
        for g, w in zip(got, rec["cycles"], strict=True):
            assert g["lap_map"] == w["lap_map"]
            assert g["rotation_per_lap"] == pytest.approx(w["rotation_per_lap"], abs=1e-12)
            np.testing.assert_allclose(g["landing_distances"], w["landing_distances"], rtol=1e-12)
            key = (len(g["edges"]), rec["convex"])
            lengths[key] = lengths.get(key, 0) + 1
        a = ft.analyze(P, max_length=9)
        assert a.verdict == "rotatable" and a.reason == "cycle_found"
        first = ft.find_robust_cycle(P, max_length=9)
        assert a.cycle is not None and first is not None
        assert (a.cycle.edges, a.cycle.direction) == (first.edges, first.direction)
        assert (first.edges, first.direction) == (
            tuple(rec["cycles"][0]["edges"]),
            rec["cycles"][0]["direction"],
        )
    for key in [(5, False), (6, False), (7, False), (9, False), (3, True), (6, True), (9, True)]:
        assert lengths.get(key, 0) > 0, (key, lengths)
    # never m = 4 (the normals turn by pi - theta_k in (pi/2, pi) per step, so 4 steps
    # cannot close a whole number of turns), never m = 5 or 7 in a convex polygon here
    assert not any(m == 4 for m, _ in lengths)


def test_pinwheel_star_cycles_and_the_plain_regular_polygons() -> None:
    # the star cycle needs the sides longer than the regular k-gon's: the plain k-gon has
    # none (FINDINGS 8: its star cycle satisfies the interval conditions, not the tracker's)
    for k, beta, gamma, step in [(5, 1.05, 0.7, 3), (7, 0.85, 0.45, 4), (9, 0.7, 0.35, 5)]:
        P = ft.Polygon(pinwheel(k, beta, gamma))
        cycles = ft.find_robust_cycles(P, max_length=9)
        assert [(len(c.edges), c.direction) for c in cycles] == [(k, "ccw")]
        # side j is edge 2j: the star order visits the sides j, j + step, j + 2 step, ...
        want = [(2 * step * i) % (2 * k) for i in range(k)]
        assert list(cycles[0].edges) == want
        assert cycles[0].rotation_per_lap == pytest.approx(math.pi, abs=1e-12)
        assert cycles[0].fingers == 4
        regular = [
            [round(1000 * math.cos(a)), round(1000 * math.sin(a))]
            for a in (2 * math.pi * (j + 0.5) / k for j in range(k))
        ]
        assert not [c for c in ft.find_robust_cycles(regular, max_length=9) if len(c.edges) > 3]


# --------------------------------------------------------------------------------------
# (a) an independent world-frame re-simulation of the robust protocol (SPEC 3)
# --------------------------------------------------------------------------------------


def _solve2(a11: Any, a12: Any, a21: Any, a22: Any, b1: Any, b2: Any) -> tuple[Any, Any]:
    det = a11 * a22 - a12 * a21
    return (b1 * a22 - a12 * b2) / det, (a11 * b2 - a21 * b1) / det


class World:
    """Finger kinematics in the world frame, from SPEC 3's definitions only.

    Two fingers are fixed world points P (on e_i) and Q (on e_j). At rotation phi the
    pose ``x_world = rot(phi) x_obj + t`` keeps P on the world image of line e_i and Q on
    that of line e_j (two linear equations in t); the grip centre G is where the world
    inward normals at P and Q meet; the tracker sits at the foot of G on e_k."""

    def __init__(self, vertices: Any) -> None:
        self.V = np.asarray(vertices, float)
        self.n = len(self.V)
        d = self.V[:, None, :] - self.V[None, :, :]
        self.diam = float(np.sqrt((d**2).sum(-1)).max())

    def edge(self, e: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
        a, b = self.V[e % self.n], self.V[(e + 1) % self.n]
        length = float(np.hypot(*(b - a)))
        t = (b - a) / length
        return a, t, np.array([-t[1], t[0]]), length

    def margin(self, x: np.ndarray, e: int) -> np.ndarray:
        """Distance of the feet of object-frame points x (N, 2) on line e from the ends of
        edge e (negative: off the closed edge)."""
        a, t, _, length = self.edge(e)
        s = (x - a) @ t
        return np.minimum(s, length - s)

    def offset(self, x: np.ndarray, e: int) -> np.ndarray:
        a, _, nrm, _ = self.edge(e)
        return (x - a) @ nrm

    def apex(self, ei: int, ej: int) -> np.ndarray:
        ai, ti, _, _ = self.edge(ei)
        aj, tj, _, _ = self.edge(ej)
        s, _ = _solve2(ti[0], -tj[0], ti[1], -tj[1], *(aj - ai))
        return ai + s * ti

    def states(
        self, phi: np.ndarray, P: np.ndarray, Q: np.ndarray, ei: int, ej: int, ek: int
    ) -> dict[str, np.ndarray]:
        phi = np.atleast_1d(np.asarray(phi, float))
        c, s = np.cos(phi), np.sin(phi)

        def rot(v: np.ndarray) -> np.ndarray:  # rot(phi) v, rows
            v = np.broadcast_to(v, (len(phi), 2))
            return np.stack([c * v[:, 0] - s * v[:, 1], s * v[:, 0] + c * v[:, 1]], -1)

        def unrot(x: np.ndarray) -> np.ndarray:  # rot(-phi) x, rows
            return np.stack([c * x[:, 0] + s * x[:, 1], -s * x[:, 0] + c * x[:, 1]], -1)

        ai, _, ni, _ = self.edge(ei)
        aj, _, nj, _ = self.edge(ej)
        ak, tk, _, _ = self.edge(ek)
        wi, wj = rot(ni), rot(nj)
        # P on the world line i: wi . (P - t) = ni . ai (and Q on the world line j)
        tx, ty = _solve2(wi[:, 0], wi[:, 1], wj[:, 0], wj[:, 1], wi @ P - ni @ ai, wj @ Q - nj @ aj)
        t = np.stack([tx, ty], -1)
        # the grip centre: P + lam wi = Q + mu wj
        lam, mu = _solve2(wi[:, 0], -wj[:, 0], wi[:, 1], -wj[:, 1], *(Q - P))
        G = P + lam[:, None] * wi
        g = unrot(G - t)
        foot = ak + ((g - ak) @ tk)[:, None] * tk
        return {
            "t": t,
            "G": G,
            "mu": mu,
            "p": unrot(P - t),
            "q": unrot(Q - t),
            "g": g,
            "tracker": rot(np.zeros(2))
            + np.stack([c * foot[:, 0] - s * foot[:, 1], s * foot[:, 0] + c * foot[:, 1]], -1)
            + t,
            "apex": rot(self.apex(ei, ej)) + t,
        }

    def run(
        self, edges: list[int], sense: int, F0: Any, laps: int = 1, samples: int = 257
    ) -> list[dict[str, Any]]:
        """The robust protocol from the grip centre at F0 on E_0 (pose 0): each step keeps
        the fingers on E_k, E_{k+1} fixed in the world and turns the part in the direction
        `sense` until the grip centre reaches the finger on E_{k+1} (the first root of mu);
        then that finger and the tracker (now fixed) grip, the finger on E_k is released
        and a finger is placed at the foot of the grip centre on E_{k+3}."""
        m = len(edges)
        phi, t = 0.0, np.zeros(2)
        P = np.asarray(F0, float)
        out = []
        for b in range(m * laps):
            ei, ej, ek = edges[b % m], edges[(b + 1) % m], edges[(b + 2) % m]
            c, s = math.cos(phi), math.sin(phi)
            R = np.array([[c, -s], [s, c]])
            aj, tj, _, _ = self.edge(ej)
            p_obj = R.T @ (P - t)
            Q = R @ (aj + ((p_obj - aj) @ tj) * tj) + t
            grid = np.linspace(0.0, math.pi / 2, 1025)
            mu = self.states(phi + sense * grid, P, Q, ei, ej, ek)["mu"]
            assert abs(mu[0]) > 1e-9 * self.diam  # the grip centre starts at P, not at Q
            change = np.nonzero(np.sign(mu[1:]) != np.sign(mu[0]))[0]
            assert len(change), f"step {b}: the grip centre never reaches the leading finger"
            # mu = 0 iff the world normal at P passes through Q: rot(phi) n_i parallel to Q - P
            _, _, ni, _ = self.edge(ei)
            d = Q - P
            alpha = math.atan2(ni[0] * d[1] - ni[1] * d[0], ni @ d)
            roots = [sense * (alpha + j * math.pi - phi) for j in range(-40, 41)]
            end = min(r for r in roots if r > 1e-12)
            assert grid[change[0]] <= end <= grid[change[0] + 1]
            assert (
                abs(self.states(phi + sense * end, P, Q, ei, ej, ek)["mu"][0]) <= 1e-9 * self.diam
            )
            ds = np.linspace(0.0, end, samples)
            st = self.states(phi + sense * ds, P, Q, ei, ej, ek)
            centre = 0.5 * (st["apex"] + st["G"])  # the circle of Prop 2.1 (VG a diameter)
            out.append(
                {
                    "edges": (ei, ej, ek),
                    "phi": phi + sense * ds,
                    "angle": end,
                    "states": st,
                    "start": st["g"][0],
                    "land": st["q"][-1],
                    "margin": min(
                        self.margin(st["p"], ei).min(),
                        self.margin(st["q"], ej).min(),
                        self.margin(st["g"], ek).min(),
                    ),
                    "circle_drift": float(np.ptp(centre, axis=0).max()),
                    "P": P,
                    "Q": Q,
                }
            )
            # next grip: Q stays, the tracker (at the foot of G = Q) becomes fixed
            P, phi, t = Q, phi + sense * end, st["t"][-1]
        return out


def _positively_span(normals: list[tuple[int, int]]) -> bool:
    d = [
        normals[x][0] * normals[(x + 1) % 3][1] - normals[x][1] * normals[(x + 1) % 3][0]
        for x in range(3)
    ]
    return all(x > 0 for x in d) or all(x < 0 for x in d)


@pytest.fixture(scope="module")
def simulated(certified: list[Any]) -> list[tuple[str, ft.Polygon, Any, World, list[Any]]]:
    out = []
    for name, P, c in certified:
        W = World(P.vertices)
        sense = 1 if c.direction == "ccw" else -1
        out.append((name, P, c, W, W.run(list(c.edges), sense, c.grip_centres[0], laps=2)))
    return out


def test_certificates_resimulated_in_the_world_frame(simulated: list[Any]) -> None:
    # 38 primitive walks and 32 powers of them (listed as walks of their own)
    assert len(simulated) == 70
    assert sum(primitive_root(c.edges) == tuple(c.edges) for _, _, c, _, _ in simulated) == 38
    for name, P, c, W, steps in simulated:
        tol = 1e-9 * W.diam
        m = len(c.edges)
        F = np.asarray(c.grip_centres, float)
        assert len(steps) == 2 * m
        V = [tuple(map(int, v)) for v in P.vertices]
        for b, st in enumerate(steps):
            k = b % m
            ei, ej, ek = st["edges"]
            # the step starts with the grip centre at F_k on E_k and lands at F_{k+1}
            np.testing.assert_allclose(st["start"], F[k], atol=tol)
            assert abs(W.offset(F[k][None], ei)[0]) <= tol
            np.testing.assert_allclose(st["land"], F[(k + 1) % m], atol=1e-8 * W.diam)
            # every finger on its closed edge during the whole step
            assert st["margin"] >= -tol, (name, c.edges, b, st["margin"])
            # the rotation is the certified step angle; the world circle stays put
            assert st["angle"] == pytest.approx(c.step_angles[k], abs=1e-9)
            assert st["circle_drift"] <= tol
            # the landing distance x_{k+1} = |V_k F_{k+1}| and the apex
            apex = W.apex(ei, ej)
            np.testing.assert_allclose(apex, c.apexes[k], atol=tol)
            assert np.linalg.norm(F[(k + 1) % m] - apex) == pytest.approx(
                c.landing_distances[(k + 1) % m], abs=tol
            )
            assert np.linalg.norm(F[k] - apex) == pytest.approx(c.apex_distances[k], abs=tol)
            # the tracker can balance the fixed fingers (exact, integer coordinates)
            nrm = [
                (V[e][1] - V[(e + 1) % P.n][1], V[(e + 1) % P.n][0] - V[e][0]) for e in (ei, ej, ek)
            ]
            assert _positively_span(nrm)
        total = sum(st["angle"] for st in steps[:m])
        assert total == pytest.approx(c.rotation_per_lap, abs=1e-9)
        assert total == pytest.approx(sum(c.step_angles), abs=1e-12)
        # the lap closes: after m steps the grip centre is back at F_0 (and lap 2 repeats)
        np.testing.assert_allclose(steps[m - 1]["land"], F[0], atol=1e-8 * W.diam)
        np.testing.assert_allclose(steps[-1]["land"], F[0], atol=1e-8 * W.diam)
        # Sum theta_k = m pi - 2 pi w with w the whole turns of the inward normals
        w = (m * math.pi - total) / (2 * math.pi)
        assert w == pytest.approx(round(w), abs=1e-9) and 1 <= round(w) < m / 2


def test_certificates_against_replay(simulated: list[Any]) -> None:
    for _name, P, c, W, steps2 in simulated:
        tol = 1e-8 * W.diam
        m = len(c.edges)
        k = 9
        T = ft.replay(P, c, laps=1, samples_per_step=k)
        steps = steps2[:m]
        assert T.step.tolist() == [b for b in range(m) for _ in range(k)]
        assert T.phi[0] == 0.0 and np.allclose(T.t[0], 0.0)
        for b, st in enumerate(steps):
            sl = slice(b * k, (b + 1) * k)
            assert T.contact_edges[sl].tolist() == [list(st["edges"])] * k
            mine = W.states(T.phi[sl], st["P"], st["Q"], *st["edges"])
            np.testing.assert_allclose(
                T.contacts[sl, 0], np.broadcast_to(st["P"], (k, 2)), atol=tol
            )
            np.testing.assert_allclose(
                T.contacts[sl, 1], np.broadcast_to(st["Q"], (k, 2)), atol=tol
            )
            np.testing.assert_allclose(T.contacts[sl, 2], mine["tracker"], atol=tol)
            np.testing.assert_allclose(T.t[sl], mine["t"], atol=tol)
            np.testing.assert_allclose(T.grip_centre[sl], mine["G"], atol=tol)
            assert T.phi[sl][-1] == pytest.approx(st["phi"][-1], abs=1e-9)


# --------------------------------------------------------------------------------------
# (c) Theorem 3.7 in its exact form (SPEC 6, errata 11.12)
# --------------------------------------------------------------------------------------


def _isqrt_exact(q: int) -> int | None:
    r = math.isqrt(q)
    return r if r * r == q else None


class ExactGeometry:
    """Edge lines of a polygon (its exact binary coordinates) with exact apexes
    (Fractions). Lengths are exact Fractions when every edge used (`edges`, default all)
    has a rational length (then its unit direction is rational), else 60-digit mpmath."""

    def __init__(self, vertices: Any, edges: Any = None) -> None:
        self.V = [(Fraction(float(x)), Fraction(float(y))) for x, y in vertices]
        assert all(
            float(a) == v[0] and float(b) == v[1]
            for (a, b), v in zip(self.V, vertices, strict=True)
        )
        self.n = len(self.V)
        # exact when the edges used (default: all) have integer lengths
        used = range(self.n) if edges is None else edges
        sq = [self.d(e)[0] ** 2 + self.d(e)[1] ** 2 for e in used]
        self.exact = all(
            _isqrt_exact(q.numerator) is not None and _isqrt_exact(q.denominator) is not None
            for q in sq
        )

    def num(self, q: Fraction) -> Any:
        return q if self.exact else mpmath.mpf(q.numerator) / q.denominator

    def sqrt(self, q: Fraction) -> Any:
        if self.exact:
            r = (_isqrt_exact(q.numerator), _isqrt_exact(q.denominator))
            assert r[0] is not None and r[1] is not None
            return Fraction(r[0], r[1])
        return mpmath.sqrt(self.num(q))

    def d(self, e: int) -> Vec:
        a, b = self.V[e % self.n], self.V[(e + 1) % self.n]
        return b[0] - a[0], b[1] - a[1]

    def apex(self, i: int, j: int) -> Vec:
        (a, di), (b, dj) = (self.V[i], self.d(i)), (self.V[j], self.d(j))
        det = di[0] * dj[1] - di[1] * dj[0]
        s = ((b[0] - a[0]) * dj[1] - (b[1] - a[1]) * dj[0]) / det
        return a[0] + s * di[0], a[1] + s * di[1]

    def ray(self, V: Vec, e: int) -> tuple[Any, Any]:
        """Unit direction from V along line e toward edge e (the edge on the closed ray)."""
        a, b, d = self.V[e], self.V[(e + 1) % self.n], self.d(e)
        sa = (a[0] - V[0]) * d[0] + (a[1] - V[1]) * d[1]
        sb = (b[0] - V[0]) * d[0] + (b[1] - V[1]) * d[1]
        assert (sa >= 0 and sb >= 0) or (sa <= 0 and sb <= 0), "edge straddles the apex"
        sign = 1 if sa + sb > 0 else -1
        length = self.sqrt(d[0] ** 2 + d[1] ** 2)
        return sign * self.num(d[0]) / length, sign * self.num(d[1]) / length

    def along(self, V: Vec, u: tuple[Any, Any], x: Vec) -> Any:
        return self.num(x[0] - V[0]) * u[0] + self.num(x[1] - V[1]) * u[1]

    def dist(self, p: Vec, q: Vec) -> Any:
        return self.sqrt((p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2)


def theorem_3_7(geo: ExactGeometry, edges: list[int]) -> dict[str, Any]:
    """The landing distances of a closed walk by Theorem 3.7 (exact) and every feasibility
    condition of SPEC 6 at them, as margins (exact, or 60 digits)."""
    m = len(edges)
    V = [geo.apex(edges[k], edges[(k + 1) % m]) for k in range(m)]
    ls = []
    for k in range(m):
        # on line E_k: V_{k-1} and V_k, the edge between their rays pointing at each other
        u_prev = geo.ray(V[k - 1], edges[k])
        u_here = geo.ray(V[k], edges[k])
        assert u_prev[0] * u_here[0] + u_prev[1] * u_here[1] == -1 or not geo.exact
        lk = geo.dist(V[k - 1], V[k])
        assert (
            geo.along(V[k], u_here, V[k - 1]) == pytest.approx(lk)
            if not geo.exact
            else (geo.along(V[k], u_here, V[k - 1]) == lk)
        )
        ls.append(lk)
    alt = sum((-1) ** i * ls[i] for i in range(m))
    out: dict[str, Any] = {"l": ls, "alternating_sum": alt, "apexes": V}
    if m % 2 == 1:
        x = [sum((-1) ** i * ls[(j + i) % m] for i in range(m)) / 2 for j in range(m)]
        for k in range(m):  # x_k + x_{k+1} = l_k
            assert x[k] + x[(k + 1) % m] - ls[k] == 0 or abs(x[k] + x[(k + 1) % m] - ls[k]) < 1e-50
        out["x"] = x
    return out


def step_margins(geo: ExactGeometry, edges: list[int], x: list[Any]) -> list[dict[str, Any]]:
    """SPEC 6's conditions for step k at rho_k = x_{k+1}: rho_k in I_k (both fixed fingers
    on their edges for the whole step), rho_k > 0, and the tracker's foot on E_{k+2} at
    both ends of the step and where the rotating ray is parallel to E_{k+2}."""
    m = len(edges)
    out = []
    for k in range(m):
        ei, ej, ek = edges[k], edges[(k + 1) % m], edges[(k + 2) % m]
        Vk = geo.apex(ei, ej)
        ui, uj = geo.ray(Vk, ei), geo.ray(Vk, ej)
        cos = ui[0] * uj[0] + ui[1] * uj[1]
        assert cos > 0  # theta_k < pi / 2
        ai, bi = sorted(geo.along(Vk, ui, geo.V[q % geo.n]) for q in (ei, ei + 1))
        aj, bj = sorted(geo.along(Vk, uj, geo.V[q % geo.n]) for q in (ej, ej + 1))
        rho = x[(k + 1) % m]
        lower = max(ai, aj) / cos
        # the tracker: coordinate of the foot of G along E_k+2 from its start vertex
        a = geo.V[ek]
        dk = geo.d(ek)
        length = geo.sqrt(dk[0] ** 2 + dk[1] ** 2)
        tk = (geo.num(dk[0]) / length, geo.num(dk[1]) / length)

        dirs = [ui, uj]
        cross = ui[0] * uj[1] - ui[1] * uj[0]
        for w in (tk, (-tk[0], -tk[1])):
            c1 = ui[0] * w[1] - ui[1] * w[0]
            c2 = w[0] * uj[1] - w[1] * uj[0]
            if (
                c1 * cross > 0
                and c2 * cross > 0
                and w[0] * (ui[0] + uj[0]) + w[1] * (ui[1] + uj[1]) > 0
            ):
                dirs.append(w)
        # G = V_k + rho w; its foot's coordinate along E_{k+2}
        gx0, gy0 = geo.num(Vk[0] - a[0]), geo.num(Vk[1] - a[1])
        feet = [(gx0 + rho * w[0]) * tk[0] + (gy0 + rho * w[1]) * tk[1] for w in dirs]
        out.append(
            {
                "rho": rho,
                "fixed_lower": rho - lower,
                "fixed_upper": min(bi, bj) - rho,
                "tracker": min(min(feet), length - max(feet)),
            }
        )
    return out


def tracker_bounds(geo: ExactGeometry, edges: list[int], k: int) -> tuple[Any, Any]:
    """The apex distances rho for which step k's tracker stays on E_{k+2} throughout the
    step, as (lower, upper) (None: no bound): its foot's coordinate along E_{k+2} is
    c0 + rho c(psi), c = w(psi) . t_{k+2}, extreme at the ends of the sector or where w is
    parallel to the edge (c = +-1); 0 <= c0 + rho c <= L for every c in [c_min, c_max]."""
    m = len(edges)
    ei, ej, ek = edges[k], edges[(k + 1) % m], edges[(k + 2) % m]
    Vk = geo.apex(ei, ej)
    ui, uj = geo.ray(Vk, ei), geo.ray(Vk, ej)
    a, dk = geo.V[ek], geo.d(ek)
    length = geo.sqrt(dk[0] ** 2 + dk[1] ** 2)
    tk = (geo.num(dk[0]) / length, geo.num(dk[1]) / length)
    c0 = geo.num(Vk[0] - a[0]) * tk[0] + geo.num(Vk[1] - a[1]) * tk[1]
    cs = [ui[0] * tk[0] + ui[1] * tk[1], uj[0] * tk[0] + uj[1] * tk[1]]
    cross = ui[0] * uj[1] - ui[1] * uj[0]
    for w, val in ((tk, 1), ((-tk[0], -tk[1]), -1)):
        c1 = ui[0] * w[1] - ui[1] * w[0]
        c2 = w[0] * uj[1] - w[1] * uj[0]
        if c1 * cross > 0 and c2 * cross > 0:
            cs.append(val)
    cmin, cmax = min(cs), max(cs)
    lo, hi = [], []
    if cmin > 0:
        lo.append(-c0 / cmin)
    elif cmin < 0:
        hi.append(-c0 / cmin)
    if cmax > 0:
        hi.append((length - c0) / cmax)
    elif cmax < 0:
        lo.append((length - c0) / cmax)
    return (max(lo) if lo else None, min(hi) if hi else None)


def test_theorem_3_7_linear_system_on_tv6() -> None:
    tv = json.loads((Path(__file__).parent / "fixtures" / "test_vectors.json").read_text())
    tv6 = tv["TV6_linear_system"]
    for key in ("odd", "odd5"):
        ls = [Fraction(v) for v in tv6[key]["l"]]
        m = len(ls)
        x = [sum((-1) ** i * ls[(j + i) % m] for i in range(m)) / 2 for j in range(m)]
        assert x == [Fraction(v) for v in tv6[key]["x"]]
    ls = [Fraction(v) for v in tv6["even_unsolvable"]["l"]]
    assert sum((-1) ** i * v for i, v in enumerate(ls)) == tv6["even_unsolvable"]["alternating_sum"]


def test_certificates_satisfy_theorem_3_7_exactly(certified: list[Any]) -> None:
    n_exact = n_even = 0
    roots = {(name, c.edges, c.direction): c for name, _, c in certified}
    for name, P, c in certified:
        edges = list(c.edges)
        m = len(edges)
        root = primitive_root(edges)
        if len(root) < m:
            # a power: the root's certificate repeated (the root is checked below); its
            # alternating sum is structurally 0 and its midpoint is the root's start
            r = roots[(name, root, c.direction)]
            reps = m // len(root)
            np.testing.assert_allclose(c.landing_distances, list(r.landing_distances) * reps)
            np.testing.assert_allclose(c.apexes, np.vstack([r.apexes] * reps))
            assert c.slack == pytest.approx(r.slack, rel=1e-12)
            assert c.lap_map == ("identity" if m % 2 == 0 else "reflection")
            continue
        geo = ExactGeometry(P.vertices)
        th = theorem_3_7(geo, edges)
        for k in range(m):
            np.testing.assert_allclose(
                [float(q) for q in th["apexes"][k]], c.apexes[k], rtol=1e-13, atol=1e-12
            )
        if m % 2 == 1:
            assert c.lap_map == "reflection"
            x = th["x"]
        else:
            # even m: solvable only with alternating sum exactly 0; then a one-parameter
            # family x_{k+1} = l_k - x_k from the free x_0 (the midpoint of its range)
            assert c.lap_map == "identity"
            assert geo.exact and th["alternating_sum"] == 0, name
            lo, hi = c.free_range
            assert lo < c.landing_distances[0] < hi
            assert c.landing_distances[0] == pytest.approx(0.5 * (lo + hi), rel=1e-12)
            n_even += 1
            x0 = Fraction(c.landing_distances[0])
            x = [x0]
            for k in range(m - 1):
                x.append(th["l"][k] - x[-1])
            assert th["l"][m - 1] - x[-1] == x0
            # both ends of the free range are feasible (closed), just beyond them not
            for q, ok in (
                (lo, True),
                (hi, True),
                (lo * (1 - 1e-9), False),
                (hi * (1 + 1e-9), False),
            ):
                xs = [Fraction(q)]
                for k in range(m - 1):
                    xs.append(th["l"][k] - xs[-1])
                worst = min(min(s.values()) for s in step_margins(geo, edges, xs))
                assert (worst >= -1e-9 * P.diameter) if ok else (worst < 0), (name, q)
        np.testing.assert_allclose([float(v) for v in x], c.landing_distances, rtol=1e-12)
        margins = step_margins(geo, edges, x)
        worst = min(min(s.values()) for s in margins)
        assert worst >= 0, (name, edges, margins)
        # the certificate's slack is its smallest margin (library margins are apex distances)
        lib = float(np.min(np.asarray(c.margins)[:, :2]))
        mine = min(min(float(s["fixed_lower"]), float(s["fixed_upper"])) for s in margins)
        assert mine == pytest.approx(lib, rel=1e-9, abs=1e-9 * P.diameter)
        # the tracker margins: distances of rho_k from the tracker's rho-bounds (inf: none)
        for k in range(m):
            lo, hi = tracker_bounds(geo, edges, k)
            rho = x[(k + 1) % m]
            want = [
                math.inf if lo is None else float(rho - lo),
                math.inf if hi is None else float(hi - rho),
            ]
            assert min(want) >= 0
            np.testing.assert_allclose(
                np.asarray(c.margins)[k, 2:], want, rtol=1e-9, atol=1e-9 * P.diameter
            )
        n_exact += geo.exact
    assert n_exact == 20 and n_even == 4


def test_the_checks_reject_the_regular_pentagons_star_cycle() -> None:
    # FINDINGS 8: the star cycle of the regular pentagon meets every interval condition
    # and all x_j > 0, yet its tracker leaves the edge: both independent checks see it
    v = [
        [round(1000 * math.cos(a)), round(1000 * math.sin(a))]
        for a in (2 * math.pi * j / 5 for j in range(5))
    ]
    P = ft.Polygon(v)
    edges = [0, 3, 1, 4, 2]
    geo = ExactGeometry(P.vertices)
    x = theorem_3_7(geo, edges)["x"]
    assert all(q > 0 for q in x)
    margins = step_margins(geo, edges, x)
    assert all(s["fixed_lower"] >= 0 and s["fixed_upper"] >= 0 for s in margins)
    assert all(s["tracker"] < -0.05 * P.diameter for s in margins)
    W = World(P.vertices)
    apex = W.apex(2, 0)
    u = (W.V[0] - apex) / np.linalg.norm(W.V[0] - apex)
    F0 = apex + float(x[0]) * u
    steps = W.run(edges, 1, F0)
    assert len(steps) == 5 and all(st["margin"] < -0.05 * W.diam for st in steps)
    np.testing.assert_allclose(steps[-1]["land"], F0, atol=1e-8 * W.diam)
    assert sum(st["angle"] for st in steps) == pytest.approx(math.pi, abs=1e-9)
    assert ft.find_robust_cycles(P, max_length=9) == []


# --------------------------------------------------------------------------------------
# 3. the negative side: pairs, step graph, proofs, brute-force walks
# --------------------------------------------------------------------------------------


def strict_pairs(V: list[tuple[int, int]]) -> dict[tuple[int, int], dict[str, Any]]:
    """SPEC 5's strict rule by brute force in exact rationals: non-parallel, theta < pi/2,
    each edge on its closed ray of the wedge, max(a) <= min(b) cos(theta) (squared)."""
    n = len(V)
    d = [(V[(e + 1) % n][0] - V[e][0], V[(e + 1) % n][1] - V[e][1]) for e in range(n)]
    out = {}
    for i, j in itertools.combinations(range(n), 2):
        di, dj = d[i], d[j]
        det = di[0] * dj[1] - di[1] * dj[0]
        dot = di[0] * dj[0] + di[1] * dj[1]
        if det == 0 or dot >= 0:  # parallel, or theta >= pi/2 (n_i . n_j = d_i . d_j)
            continue
        s = Fraction((V[j][0] - V[i][0]) * dj[1] - (V[j][1] - V[i][1]) * dj[0], det)
        apex = (V[i][0] + s * di[0], V[i][1] + s * di[1])
        cos2 = Fraction(dot * dot, (di[0] ** 2 + di[1] ** 2) * (dj[0] ** 2 + dj[1] ** 2))
        ranges, rays, ok = [], {}, True
        for e, other in ((i, dj), (j, di)):
            de = d[e]
            # the ray of the wedge on line e: the side where the other inner half-plane is
            sigma = 1 if (-other[1] * de[0] + other[0] * de[1]) > 0 else -1
            alpha = [
                sigma * ((V[q % n][0] - apex[0]) * de[0] + (V[q % n][1] - apex[1]) * de[1])
                for q in (e, e + 1)
            ]
            if min(alpha) < 0:
                ok = False
                break
            sq = de[0] ** 2 + de[1] ** 2
            ranges.append((min(alpha) ** 2 / sq, max(alpha) ** 2 / sq))  # a^2, b^2
            rays[e] = (sigma * de[0], sigma * de[1])
        if not ok:
            continue
        if max(r[0] for r in ranges) <= min(r[1] for r in ranges) * cos2:
            ui, uj = rays[i], rays[j]
            out[(i, j)] = {
                "apex": apex,
                "rays": rays,
                "a2b2": ranges,
                "cos2": cos2,
                "sense_ij": 1 if ui[0] * uj[1] - ui[1] * uj[0] > 0 else -1,
            }
    return out


def _mp(q: Fraction) -> Any:
    return mpmath.mpf(q.numerator) / q.denominator


def own_step_graph(V: list[tuple[int, int]]) -> tuple[nx.DiGraph, set[Any]]:
    """SPEC 6's step graph from :func:`strict_pairs`: a node (i, j) per ordered strict pair
    with the sense sign det(u_i, u_j); an arc (i, j) -> (j, k) for k != i, the same sense
    and Def 3.5's compatibility (a point of e_j at an apex distance in I_ij from V_ij and
    in I_jk from V_jk; 60 digits; a lower end rho = 0 is open). Returns the graph and the
    arcs that only touch (compatible by the closed ends, but decided in 60 digits only)."""
    n = len(V)
    pairs = strict_pairs(V)
    G = nx.DiGraph()
    segs = {}
    for (i, j), p in pairs.items():
        for a, b in ((i, j), (j, i)):
            G.add_node((a, b), sense=p["sense_ij"] if a == i else -p["sense_ij"])
            # the landing range of (a, b) on line b and the take-off range on line a, as
            # coordinates along the edge from its start vertex
            a2 = max(r[0] for r in p["a2b2"])
            lo = mpmath.sqrt(_mp(a2 / p["cos2"]))
            hi = mpmath.sqrt(_mp(min(r[1] for r in p["a2b2"])))
            for e in (a, b):
                u = p["rays"][e]
                de = (V[(e + 1) % n][0] - V[e][0], V[(e + 1) % n][1] - V[e][1])
                ln = mpmath.sqrt(de[0] ** 2 + de[1] ** 2)
                s0 = _mp((p["apex"][0] - V[e][0]) * de[0] + (p["apex"][1] - V[e][1]) * de[1]) / ln
                sg = 1 if u[0] * de[0] + u[1] * de[1] > 0 else -1
                ends = sorted([s0 + sg * lo, s0 + sg * hi])
                # where the lower end is rho = 0 (the apex is a vertex) it is open
                segs[((a, b), e)] = (*ends, s0 if a2 == 0 else None)
    ties = set()
    for i, j in list(G.nodes):
        for j2, k in list(G.nodes):
            if j2 != j or k == i or G.nodes[(i, j)]["sense"] != G.nodes[(j, k)]["sense"]:
                continue
            s1, s2 = segs[((i, j), j)], segs[((j, k), j)]
            gap = min(s1[1], s2[1]) - max(s1[0], s2[0])
            eps = mpmath.mpf(10) ** -40
            if abs(gap) < eps:
                # the ranges touch at one point: compatible unless it is an open end
                touch = max(s1[0], s2[0])
                if any(s[2] is not None and abs(s[2] - touch) < eps for s in (s1, s2)):
                    continue
                ties.add(((i, j), (j, k)))
            if gap >= 0 or abs(gap) < eps:
                G.add_edge((i, j), (j, k), tracker=k)
    return G, ties


def walk_margin(W: World, edges: list[int]) -> float | None:
    """An independent feasibility test of a closed walk (reduced model, SPEC 3 and 6): the
    grip centre turns about each apex from its edge to the next at a constant distance; one
    lap maps the start (its apex distance on E_0) affinely; at the periodic start (fixed
    point of a reflection lap, or the best of a scan of a zero-drift lap) the smallest
    margin of every foot on its closed edge over every step, sampled (None: no periodic
    start, i.e. drift)."""
    m = len(edges)
    apex = [W.apex(edges[k], edges[(k + 1) % m]) for k in range(m)]

    def ray(V: np.ndarray, e: int) -> np.ndarray:
        a, t, _, length = W.edge(e)
        return t if (a + 0.5 * length * t - V) @ t > 0 else -t

    rays = [(ray(apex[k], edges[k]), ray(apex[k], edges[(k + 1) % m])) for k in range(m)]

    def lap(r0: float) -> float:
        r = r0
        for k in range(m):
            land = apex[k] + r * rays[k][1]
            r = float((land - apex[(k + 1) % m]) @ rays[(k + 1) % m][0])
        return r

    def margin(r0: float) -> float:
        worst, r = math.inf, r0
        for k in range(m):
            ui, uj = rays[k]
            worst = min(worst, r)
            ang = math.atan2(ui[0] * uj[1] - ui[1] * uj[0], ui @ uj)
            psi = np.linspace(0.0, ang, 97)
            _, tk, _, _ = W.edge(edges[(k + 2) % m])
            for w in (tk, -tk):  # where the rotating ray is parallel to the tracker edge
                a = math.atan2(ui[0] * w[1] - ui[1] * w[0], ui @ w)
                if 0 < a / ang < 1:
                    psi = np.append(psi, a)
            c, s = np.cos(psi), np.sin(psi)
            g = apex[k] + r * np.stack([c * ui[0] - s * ui[1], s * ui[0] + c * ui[1]], -1)
            for e in (edges[k], edges[(k + 1) % m], edges[(k + 2) % m]):
                worst = min(worst, float(W.margin(g, e).min()))
            land = apex[k] + r * uj
            r = float((land - apex[(k + 1) % m]) @ rays[(k + 1) % m][0])
        return worst

    b = lap(0.0)
    slope = lap(1.0) - b
    if slope < 0:
        return margin(b / (1 - slope))
    if abs(b) > 1e-9 * W.diam:
        return None
    starts = list(np.linspace(0, 2 * W.diam, 401)[1:])
    root = primitive_root(edges)
    if len(root) < m:
        # a power of a shorter walk (listed as a walk of its own): its lap is the root's lap
        # repeated, so the root's periodic start is a periodic start of it too
        p = len(root)

        def part(r0: float) -> float:
            r = r0
            for k in range(p):
                land = apex[k] + r * rays[k][1]
                r = float((land - apex[(k + 1) % m]) @ rays[(k + 1) % m][0])
            return r

        b1, s1 = part(0.0), part(1.0) - part(0.0)
        if s1 < 0:
            starts.append(b1 / (1 - s1))
    return max(margin(r) for r in starts)


def closed_walks(G: nx.DiGraph, max_length: int) -> list[tuple[int, ...]]:
    """Closed walks of the step graph as edge sequences, smallest edge first, canonical
    rotation (powers of shorter walks included, as find_robust_cycles lists them)."""
    out = set()

    def rec(path: list[tuple[int, int]]) -> None:
        if len(path) >= 3 and G.has_edge(path[-1], path[0]) and path[0][1] == path[1][0]:
            seq = tuple(node[0] for node in path)
            m = len(seq)
            # canonical rotation: the smallest edge first (lexicographically least)
            rots = [seq[r:] + seq[:r] for r in range(m)]
            if seq == min(rots):
                out.add(seq)
        if len(path) == max_length:
            return
        for nxt in G.successors(path[-1]):
            if nxt[1] >= path[0][0] or nxt[0] == path[0][0]:
                rec([*path, nxt])

    for node in G.nodes:
        rec([node])
    return sorted(out)


def _random_lattice_polygons(count: int, seed: int, max_n: int) -> list[ft.Polygon]:
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < count:
        n = int(rng.integers(3, max_n + 1))
        if len(out) % 3 == 0:
            v = ft.random_convex_polygon(n, seed=int(rng.integers(1 << 30))).vertices
        else:  # star-shaped about the origin, mostly not convex
            ang = np.sort(rng.uniform(0, 2 * math.pi, n))
            rad = rng.uniform(0.3, 1.0, n) * 60
            v = np.round(np.stack([rad * np.cos(ang), rad * np.sin(ang)], 1))
        try:
            out.append(ft.Polygon(v))
        except ft.errors.InvalidPolygonError:
            continue
    return out


def _two_triangle_quadrilaterals(count: int, seed: int) -> list[ft.Polygon]:
    """Convex quadrilaterals whose normals a = 0, b in (95, 150) degrees and c, d in the
    window (b + 90, 270) let both triangles (a, b, c) and (a, b, d) be acute: two 3-cycles
    on the shared pair (a, b) and their compositions (6-walks drift, 9-walks reflect)."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < count:
        g = rng.uniform(95, 150)
        angs = np.radians([0.0, g, *np.sort(g + 90 + rng.uniform(0, 180 - g, 2))])
        offs = 1 + rng.uniform(-0.3, 0.3, 4)
        nrm = np.stack([np.cos(angs), np.sin(angs)], 1)
        # vertex i: the lines i - 1 and i (n . x = -off, inward normal n)
        v = [np.linalg.solve(nrm[[i - 1, i]], -offs[[i - 1, i]]) for i in range(4)]
        try:
            P = ft.Polygon(np.round(np.array(v) * 1000))
        except ft.errors.InvalidPolygonError:
            continue
        if P.n == 4 and P.is_convex:
            out.append(P)
    return out


def _ints(P: ft.Polygon) -> list[tuple[int, int]]:
    V = [(int(x), int(y)) for x, y in P.vertices]
    assert np.array_equal(np.array(V, float), P.vertices)
    return V


def test_strict_pairs_and_step_graph_equal_a_brute_force() -> None:
    n_arcs = 0
    for P in _random_lattice_polygons(250, 11, 8):
        V = _ints(P)
        mine = strict_pairs(V)
        assert set(mine) == {tuple(sorted(e)) for e in ft.pairing_graph(P).edges}, V
        G, _ = own_step_graph(V)
        L = ft.step_graph(P)
        assert set(G.nodes) == set(L.nodes), V
        for node in G.nodes:
            assert G.nodes[node]["sense"] == L.nodes[node]["sense"], (V, node)
        assert set(G.edges) == set(L.edges), V
        for arc in G.edges:
            assert L.edges[arc]["tracker"] == arc[1][1]
        n_arcs += G.number_of_edges()
    assert n_arcs > 300


def test_compatibility_that_touches_only_at_an_open_end() -> None:
    # e_7's landing range of the step (6, 7) (apex: vertex 7, rho > 0) and the take-off
    # range of (7, 5) meet only at vertex 7 itself (rho = 0, excluded): not compatible, so
    # the step graph is acyclic; with rho = 0 admitted it would hold two 3-cycles
    V = [(41, 15), (31, 38), (30, 46), (-29, 27), (-51, 26), (-17, 9), (-21, 8), (-11, -15)]
    P = ft.Polygon(V)
    G, _ = own_step_graph(V)
    L = ft.step_graph(P)
    assert ((6, 7), (7, 5)) not in L.edges and ((6, 7), (7, 5)) not in G.edges
    assert set(G.edges) == set(L.edges) and nx.is_directed_acyclic_graph(G)
    a = ft.analyze(P)
    assert (a.verdict, a.reason) == ("not_rotatable", "acyclic_step_graph")


def _brute_force_check(P: ft.Polygon, max_length: int = 6) -> dict[str, int]:
    """The one-sided cross-check of the search and the verdict on one polygon."""
    V = _ints(P)
    W = World(P.vertices)
    G, _ = own_step_graph(V)
    walks = closed_walks(G, max_length)
    lib = {(c.edges, c.direction) for c in ft.find_robust_cycles(P, max_length=max_length)}
    a = ft.analyze(P, max_length=9)
    counts = {"walks": len(walks), "feasible": 0}
    if a.reason == "no_strict_pairs":
        assert not strict_pairs(V), V
    if a.reason == "acyclic_step_graph":
        assert nx.is_directed_acyclic_graph(G), V
    for w in walks:
        mg = walk_margin(W, list(w))
        d = "ccw" if G.nodes[(w[0], w[1])]["sense"] > 0 else "cw"
        if mg is not None and mg > 1e-6 * W.diam:
            # a walk feasible with margin must be found, and the verdict must say so
            assert (w, d) in lib, ("missed", V, w, d, mg)
            assert a.verdict == "rotatable", (V, w, a.reason)
            counts["feasible"] += 1
        if (w, d) in lib:
            assert mg is not None and mg >= -1e-9 * W.diam, ("infeasible", V, w, mg)
    assert {e for e, _ in lib} <= set(walks), V
    if a.verdict == "not_rotatable":
        assert not lib
    return counts


def test_search_and_verdicts_against_brute_force_walks() -> None:
    total = {"walks": 0, "feasible": 0}
    reasons: dict[str, int] = {}
    for P in _random_lattice_polygons(600, 12, 11) + _two_triangle_quadrilaterals(60, 5):
        for k, v in _brute_force_check(P).items():
            total[k] += v
        r = ft.analyze(P).reason
        reasons[r] = reasons.get(r, 0) + 1
    assert total["walks"] > 300 and total["feasible"] > 120, total
    for r in ("acyclic_step_graph", "empty_fixed_point", "cycle_found"):
        assert reasons.get(r, 0) > 10, reasons


def test_fixture_polygons_against_brute_force_walks(fixture: dict[str, Any]) -> None:
    seen = {}
    for name, rec in fixture.items():
        c = _brute_force_check(ft.Polygon(rec["vertices"]))
        seen[name] = c["feasible"]
    # m <= 6 here: the pinwheel's 5-cycle, the 3-cycles, the tangential 6-walks, and the
    # 3-cycles run twice (powers, walks of their own)
    assert seen["pinwheel5"] == 1 and seen["pinwheel5_mirrored"] == 1
    assert seen["tangential_quad"] == 6 + 4 and seen["dented_tangential_hexagon"] == 6 + 4
    assert seen["two_triangle_quad"] == 4 + 4


def _exact_verdict(P: ft.Polygon, edges: list[int]) -> float | None:
    """Theorem 3.7 + SPEC 6 at x* (odd m), to 60 digits: the smallest margin of every
    condition, or None if the walk is not even a walk of same-sense strict pairs (or too
    close to call)."""
    geo = ExactGeometry(P.vertices)
    m = len(edges)
    V = _ints(P)
    try:
        x = theorem_3_7(geo, edges)["x"]
        margins = step_margins(geo, edges, x)
    except (AssertionError, ZeroDivisionError):
        return None
    for k in range(m):
        nrm = [
            (V[e][1] - V[(e + 1) % P.n][1], V[(e + 1) % P.n][0] - V[e][0])
            for e in (edges[k], edges[(k + 1) % m], edges[(k + 2) % m])
        ]
        if not _positively_span(nrm):
            return -math.inf
    worst = min(min(s.values()) for s in margins)
    return None if abs(worst) < 1e-30 else float(worst)


def test_star_walks_across_the_feasibility_boundary() -> None:
    # sweep the pinwheels' side lengths across the boundary of feasibility: the library
    # lists the star walk exactly when Theorem 3.7's x* meets every condition (60 digits)
    seen = {True: 0, False: 0}
    for k, step, b0, g0 in [(5, 3, 1.05, 0.7), (7, 4, 0.85, 0.45), (9, 5, 0.7, 0.35)]:
        walk = [(2 * step * i) % (2 * k) for i in range(k)]
        top = math.tan(math.pi / k)
        for beta in np.linspace(0.6 * b0, 1.4 * b0, 9):
            for gamma in np.linspace(0.6 * g0, 0.995 * top, 7):
                P = ft.Polygon(pinwheel(k, float(beta), float(gamma)))
                mine = _exact_verdict(P, walk)
                got = tuple(walk) in {c.edges for c in ft.find_robust_cycles(P, max_length=9)}
                if mine is None:
                    assert not got or _exact_verdict(P, walk) is None
                    continue
                assert got == (mine >= 0), (k, beta, gamma, mine)
                seen[got] += 1
    assert seen[True] > 20 and seen[False] > 40, seen


def test_jittered_pinwheels_and_length_9_walks_against_brute_force() -> None:
    # the one-sided brute force with walks up to 9 (the star cycles 7 and 9, the 9-walks
    # of the two-triangle quadrilaterals) on perturbed copies of the families
    rng = np.random.default_rng(21)
    polys = _two_triangle_quadrilaterals(40, 8)
    while len(polys) < 100:
        k = int(rng.choice([5, 7, 9]))
        b0, g0 = {5: (1.05, 0.7), 7: (0.85, 0.45), 9: (0.7, 0.35)}[k]
        gamma = min(g0 * rng.uniform(0.85, 1.1), 0.99 * math.tan(math.pi / k))
        v = np.array(pinwheel(k, b0 * rng.uniform(0.85, 1.15), gamma), float)
        v += np.round(rng.normal(0.0, 4.0, v.shape))
        try:
            polys.append(ft.Polygon(v))
        except ft.errors.InvalidPolygonError:
            continue
    total = {"walks": 0, "feasible": 0}
    for P in polys:
        for key, val in _brute_force_check(P, 9).items():
            total[key] += val
    assert total["walks"] > 200 and total["feasible"] > 40, total


#: Rational points of the unit circle near 0, 72, 144, 216 and 288 degrees: their tangent
#: lines have rational unit directions, so every quantity of the star walk is rational.
_CIRCLE5 = [
    (Fraction(1), Fraction(0)),
    (Fraction(12, 37), Fraction(35, 37)),
    (Fraction(-4, 5), Fraction(3, 5)),
    (Fraction(-4, 5), Fraction(-3, 5)),
    (Fraction(12, 37), Fraction(-35, 37)),
]
#: Side starts making the tracker's foot reach exactly the start vertex of its edge in
#: every step (found by solving the exact tracker margin for beta_j).
_TIGHT_BETA = [
    Fraction(35, 37),
    Fraction(35, 37),
    Fraction(176, 185),
    Fraction(24, 25),
    Fraction(176, 185),
]


def rational_pinwheel(beta: list[Fraction], gamma: Fraction) -> list[list[int]]:
    """The pinwheel on the tangents at `_CIRCLE5`, side j from T_j - beta_j d_j to
    T_j + gamma d_j, scaled exactly to integers."""
    V = []
    for (px, py), b in zip(_CIRCLE5, beta, strict=True):
        dx, dy = -py, px
        V += [(px - b * dx, py - b * dy), (px + gamma * dx, py + gamma * dy)]
    scale = math.lcm(*(c.denominator for v in V for c in v))
    return [[int(c * scale) for c in v] for v in V]


def test_star_cycle_with_exact_tracker_ties() -> None:
    walk = [0, 6, 2, 8, 4]
    P = ft.Polygon(rational_pinwheel(_TIGHT_BETA, Fraction(7, 10)))
    assert np.abs(P.vertices).max() < 2**53
    geo = ExactGeometry(P.vertices, walk)
    assert geo.exact
    margins = step_margins(geo, walk, theorem_3_7(geo, walk)["x"])
    # exactly 0 at every step (the closed end), every other condition with room
    assert [s["tracker"] for s in margins] == [0] * 5
    assert all(s["fixed_lower"] > 0 and s["fixed_upper"] > 0 for s in margins)
    cycles = ft.find_robust_cycles(P, max_length=9)
    assert [c.edges for c in cycles] == [tuple(walk)]
    assert cycles[0].slack == 0.0 and cycles[0].min_margin == 0.0
    W = World(P.vertices)
    steps = W.run(walk, 1, cycles[0].grip_centres[0], laps=1)
    assert all(-1e-9 * W.diam <= st["margin"] <= 1e-6 * W.diam for st in steps)
    a = ft.analyze(P)
    assert a.verdict == "rotatable" and a.cost["exact_fallbacks"] > 0
    # one side start 1e-8 (of the radius) shorter: that step's tracker leaves its edge
    for j in range(5):
        beta = list(_TIGHT_BETA)
        beta[j] -= Fraction(1, 10**8)
        Q = ft.Polygon(rational_pinwheel(beta, Fraction(7, 10)))
        assert np.abs(Q.vertices).max() < 2**53
        geo = ExactGeometry(Q.vertices, walk)
        tr = [s["tracker"] for s in step_margins(geo, walk, theorem_3_7(geo, walk)["x"])]
        assert sorted(x < 0 for x in tr) == [False] * 4 + [True], tr
        assert ft.find_robust_cycles(Q, max_length=9) == []
        assert ft.analyze(Q).verdict == "not_rotatable"


def test_star_cycle_near_ties_in_binary() -> None:
    # the tight pinwheel divided by d (not a power of 2) is off by rounding: each tracker
    # margin becomes about +-1e-17 of the size, its sign decided by the binary coordinates.
    # The library lists the walk exactly when every margin of those exact binary
    # coordinates is >= 0 (60 digits), where f64 evaluation cannot tell
    walk = [0, 6, 2, 8, 4]
    base = np.array(rational_pinwheel(_TIGHT_BETA, Fraction(7, 10)), float)
    seen = {True: 0, False: 0}
    for div in range(3, 100):
        if div & (div - 1) == 0:
            continue
        P = ft.Polygon(base / div)
        geo = ExactGeometry(P.vertices, walk)
        margins = step_margins(geo, walk, theorem_3_7(geo, walk)["x"])
        worst = min(min(s.values()) for s in margins)
        assert abs(worst) < 1e-15 * P.diameter and abs(worst) > 1e-40 * P.diameter
        got = tuple(walk) in {c.edges for c in ft.find_robust_cycles(P, max_length=9)}
        assert got == (worst >= 0), (div, worst)
        seen[got] += 1
    assert seen[True] >= 3 and seen[False] >= 60, seen


def test_identity_laps_need_an_exactly_zero_alternating_sum() -> None:
    # the tangential quadrilateral scaled by 2^-k keeps its exact incircle: the 6-walks
    # stay; divided by d (not a power of 2) its binary coordinates are only nearly
    # tangential, the alternating sum is about 1e-16 of the size, and every lap would
    # drift: the 6-walks must go while the 3- and 9-walks (reflections) stay
    base = np.array(build_families()["tangential_quad"], float)
    seen = {True: 0, False: 0}
    for div in [*range(3, 40), 2.0, 4.0, 0.125, 1024.0]:
        P = ft.Polygon(base / div)
        cycles = ft.find_robust_cycles(P, max_length=9)
        # the primitive walks (the powers of the 3-walks are listed too: 4 6-walks, 4 9-walks)
        lengths = [len(c.edges) for c in cycles if primitive_root(c.edges) == tuple(c.edges)]
        assert sum(primitive_root(c.edges) != tuple(c.edges) for c in cycles) == 8
        assert lengths.count(3) == 4 and lengths.count(9) == 4, (div, lengths)
        geo = ExactGeometry(P.vertices)
        alt = theorem_3_7(geo, [0, 3, 2, 1, 3, 2])["alternating_sum"]
        zero = alt == 0
        assert zero or 1e-50 * P.diameter < abs(alt) < 1e-14 * P.diameter
        assert (lengths.count(6) == 2) == zero and lengths.count(6) in (0, 2), (div, alt)
        seen[zero] += 1
    assert seen[True] >= 4 and seen[False] >= 30, seen


def test_max_length_prefixes_and_search_bound(fixture: dict[str, Any]) -> None:
    # below its shortest cycle a rotatable polygon is "unknown" (search_bound), never
    # "not_rotatable" (its fixed point is not empty); each bound lists the prefix
    for name, rec in fixture.items():
        full = [(c["edges"], c["direction"]) for c in rec["cycles"]]
        shortest = min(len(e) for e, _ in full)
        for k in range(1, 10):
            got = [(list(c.edges), c.direction) for c in ft.find_robust_cycles(rec["vertices"], k)]
            assert got == [(e, d) for e, d in full if len(e) <= k], (name, k)
            a = ft.analyze(rec["vertices"], max_length=k)
            if k < shortest:
                assert (a.verdict, a.reason) == ("unknown", "search_bound"), (name, k)
            else:
                assert a.verdict == "rotatable", (name, k)


def test_star_cycles_of_length_11_and_13() -> None:
    # {11/5} and {13/6}: beyond the default bound 9 the verdict is "unknown", at m found
    for k, beta, gamma in [(11, 0.7, 0.29), (13, 0.7, 0.244)]:
        P = ft.Polygon(pinwheel(k, beta, gamma, radius=10000.0))
        a = ft.analyze(P)
        assert (a.verdict, a.reason) == ("unknown", "search_bound")
        cycles = ft.find_robust_cycles(P, max_length=k)
        assert len(cycles) == 1 and len(cycles[0].edges) == k
        c = cycles[0]
        assert ft.analyze(P, max_length=k).verdict == "rotatable"
        W = World(P.vertices)
        steps = W.run(list(c.edges), 1 if c.direction == "ccw" else -1, c.grip_centres[0])
        assert all(st["margin"] >= -1e-9 * W.diam for st in steps)
        np.testing.assert_allclose(steps[-1]["land"], c.grip_centres[0], atol=1e-8 * W.diam)
        assert sum(st["angle"] for st in steps) == pytest.approx(math.pi, abs=1e-9)
        geo = ExactGeometry(P.vertices)
        x = theorem_3_7(geo, list(c.edges))["x"]
        np.testing.assert_allclose([float(v) for v in x], c.landing_distances, rtol=1e-12)
        assert min(min(s.values()) for s in step_margins(geo, list(c.edges), x)) >= 0


def test_long_cycles_under_mirroring_and_quarter_turns(fixture: dict[str, Any]) -> None:
    # the mirror image (x -> -x, listed CCW again) maps edge e to n - 2 - e and swaps the
    # directions; a quarter turn plus a translation (exact on integers) changes nothing
    for name, rec in fixture.items():
        v = rec["vertices"]
        n = len(v)
        want = {(tuple(c["edges"]), c["direction"]): c for c in rec["cycles"]}
        mirrored = [[-x, y] for x, y in reversed(v)]
        got = {}
        for c in ft.find_robust_cycles(mirrored, max_length=9):
            edges = [(n - 2 - e) % n for e in c.edges]
            # canonical rotation: the smallest edge first (lexicographically least)
            rots = [
                tuple(edges[q:] + edges[:q]) for q in range(len(edges)) if edges[q] == min(edges)
            ]
            key = (min(rots), "cw" if c.direction == "ccw" else "ccw")
            got[key] = c
        assert set(got) == set(want), name
        for key, c in got.items():
            assert c.rotation_per_lap == pytest.approx(want[key]["rotation_per_lap"], abs=1e-12)
        turned = [[-y + 7, x - 3] for x, y in v]
        same = [(list(c.edges), c.direction) for c in ft.find_robust_cycles(turned, max_length=9)]
        assert same == [(c["edges"], c["direction"]) for c in rec["cycles"]], name


def test_analyze_batch_rows_equal_analyze_on_long_cycles(fixture: dict[str, Any]) -> None:
    rings = [rec["vertices"] for rec in fixture.values()]
    rings.append(pinwheel(11, 0.7, 0.29, radius=10000.0))
    tight = np.array(rational_pinwheel(_TIGHT_BETA, Fraction(7, 10)), float)
    rings += [tight, tight / 3, tight / 43, tight / 5]  # exact tie, near-ties both ways
    coords = np.concatenate([np.asarray(r, float) for r in rings])
    offsets = np.cumsum([0] + [len(r) for r in rings])
    for max_length in (5, 9):
        B = ft.analyze_batch(coords, offsets, max_length=max_length)
        for row, ring in enumerate(rings):
            a = ft.analyze(ring, max_length=max_length)
            assert B.verdicts()[row] == a.verdict, (row, max_length)
            assert B.n_pairs[row] == a.n_pairs
            if a.cycle is None:
                assert B.cycle(row) == ()
            else:
                assert B.cycle(row) == a.cycle.edges
                assert B.rotation_per_lap[row] == a.cycle.rotation_per_lap


def test_small_budgets_never_prove_a_rotatable_polygon_not_rotatable(
    fixture: dict[str, Any],
) -> None:
    rings = [rec["vertices"] for rec in fixture.values()]
    rings.append(pinwheel(11, 0.7, 0.29, radius=10000.0))
    reasons = set()
    for ring in rings:
        for budget in (0, 1, 2, 3, 5, 8, 13, 30, 100):
            for max_length in (5, 9, 11):
                a = ft.analyze(ring, max_length=max_length, budget=budget)
                assert a.verdict != "not_rotatable", (ring, budget, max_length)
                reasons.add(a.reason)
                if a.verdict == "rotatable":
                    full = {c.edges for c in ft.find_robust_cycles(ring, max_length)}
                    assert a.cycle is not None and a.cycle.edges in full
    assert reasons == {"cycle_found", "budget_exhausted", "search_bound"}


def test_not_rotatable_proofs_on_rectilinear_and_regular_polygons() -> None:
    # right angles only (no strict pair: theta = pi/2 is not strict, facing edges are
    # parallel), and regular k-gons (their acute-triangle intervals degenerate or miss the
    # touch points: an acyclic step graph)
    rectilinear = [
        [[0, 0], [1, 0], [1, 1], [0, 1]],
        [[0, 0], [5, 0], [5, 2], [0, 2]],
        [[0, 0], [4, 0], [4, 1], [1, 1], [1, 3], [0, 3]],
        [
            [1, 0],
            [2, 0],
            [2, 1],
            [3, 1],
            [3, 2],
            [2, 2],
            [2, 3],
            [1, 3],
            [1, 2],
            [0, 2],
            [0, 1],
            [1, 1],
        ],
    ]
    for v in rectilinear:
        a = ft.analyze(v)
        assert (a.verdict, a.reason) == ("not_rotatable", "no_strict_pairs")
        assert strict_pairs(_ints(ft.Polygon(v))) == {}
    for k in (4, 6, 8, 12, 20):
        v = [
            [
                round(1000 * math.cos(2 * math.pi * j / k)),
                round(1000 * math.sin(2 * math.pi * j / k)),
            ]
            for j in range(k)
        ]
        P = ft.Polygon(v)
        a = ft.analyze(P)
        G, _ = own_step_graph(_ints(P))
        assert a.verdict == "not_rotatable"
        if a.reason == "no_strict_pairs":
            assert G.number_of_nodes() == 0
        else:
            assert a.reason == "acyclic_step_graph" and nx.is_directed_acyclic_graph(G)
        _brute_force_check(P)


Intervals = list[tuple[float, float]]


def _merge(iv: Intervals, eps: float) -> Intervals:
    out: Intervals = []
    for a, b in sorted(x for x in iv if x[1] >= x[0] - eps):
        if out and a <= out[-1][1] + eps:
            out[-1] = (out[-1][0], max(out[-1][1], b))
        else:
            out.append((a, b))
    return out


def _intersect(A: Intervals, B: Intervals, eps: float) -> Intervals:
    out = []
    for a, b in A:
        for c, d in B:
            lo, hi = max(a, c), min(b, d)
            if hi >= lo - eps:
                out.append((lo, max(lo, hi)))
    return _merge(out, eps)


def own_fixed_point(P: ft.Polygon, iters: int = 3000) -> tuple[dict[Any, Intervals], bool]:
    """The greatest fixed point of the feasibility map on (step, apex distance) states,
    from :func:`own_step_graph`, :func:`tracker_bounds` and the landing rule
    rho' = l_j - rho (f64 intervals, merged within 1e-12 of the diameter)."""
    V = _ints(P)
    W = World(P.vertices)
    eps = 1e-12 * W.diam
    G, _ = own_step_graph(V)
    geo = ExactGeometry(P.vertices)
    rho_range = {}
    for (i, j), p in strict_pairs(V).items():
        lo = math.sqrt(max(r[0] for r in p["a2b2"]) / p["cos2"])
        hi = math.sqrt(min(r[1] for r in p["a2b2"]))
        rho_range[(i, j)] = rho_range[(j, i)] = (lo, hi)
    arcs: dict[Any, list[Any]] = {}
    for src, dst in G.edges:
        (i, j), k = src, dst[1]
        nrm = [(V[e][1] - V[(e + 1) % P.n][1], V[(e + 1) % P.n][0] - V[e][0]) for e in (i, j, k)]
        if not _positively_span(nrm):
            continue
        t_lo, t_hi = tracker_bounds(geo, [i, j, k], 0)
        lo, hi = rho_range[src]
        lo = max(lo, -math.inf if t_lo is None else float(t_lo))
        hi = min(hi, math.inf if t_hi is None else float(t_hi))
        if hi >= lo:
            length = float(np.linalg.norm(W.apex(i, j) - W.apex(j, k)))
            arcs.setdefault(src, []).append((dst, (lo, hi), length))
    X = {node: [rho_range[node]] for node in G.nodes}
    for _ in range(iters):
        new = {}
        for node in G.nodes:
            acc: Intervals = []
            for dst, S, length in arcs.get(node, []):
                acc += _intersect([S], [(length - d, length - c) for c, d in X[dst]], eps)
            new[node] = _intersect(X[node], _merge(acc, eps), eps)
        if new == X:
            return X, True
        X = new
    return X, False


def test_greatest_fixed_point_agrees_with_the_verdicts(fixture: dict[str, Any]) -> None:
    # X(i, j) = the start distances of step (i, j) from which some continuation (j, k)
    # is feasible (fixed fingers in I_ij, the tracker in its rho-bounds, normals spanning)
    # and lands in X(j, k) (rho' = l_j - rho); iterated down from I_ij. Empty iff every
    # run stops: "empty_fixed_point" and "acyclic_step_graph" must leave it empty, and a
    # non-empty X (an endless run exists) must never be called not_rotatable
    polys = _random_lattice_polygons(200, 5, 10) + _two_triangle_quadrilaterals(30, 3)
    polys += [ft.Polygon(rec["vertices"]) for rec in fixture.values()]
    seen: dict[tuple[str, bool], int] = {}
    for P in polys:
        a = ft.analyze(P)
        X, converged = own_fixed_point(P)
        assert converged
        W = World(P.vertices)
        robust = any(b - lo > 1e-9 * W.diam for v in X.values() for lo, b in v)
        empty = not any(X.values())
        if a.verdict == "not_rotatable":
            assert empty, (_ints(P), a.reason, X)
        if robust:
            assert a.verdict != "not_rotatable", _ints(P)
        if a.verdict == "rotatable":
            assert not empty
        seen[(a.reason, empty)] = seen.get((a.reason, empty), 0) + 1
    for key in [("empty_fixed_point", True), ("acyclic_step_graph", True), ("cycle_found", False)]:
        assert seen.get(key, 0) >= 8, seen
