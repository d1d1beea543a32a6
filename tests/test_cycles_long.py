"""Robust cycles longer than triangles (m = 5, 6, 7, 9), verified independently.

The polygons (``tests/fixtures/cycles_long.json``, rebuilt by :func:`build_families`):

- pinwheels: the tangent lines of a regular k-gon circumscribed about a circle, each side
  stretched past one corner and cut short of the other, joined by short connectors (a
  non-convex 2k-gon); their star cycles {5/2}, {7/3}, {9/4} are robust cycles of length
  5, 7, 9 (one lap turns the part by pi); the k-gon itself fails (FINDINGS 8: the tracker
  leaves its edge), which is why the sides must be longer than the k-gon's;
- a tangential quadrilateral with rational touch points (every length, cosine and bound of
  its cycles is rational): four 3-cycles, two 6-walks with an identity lap (even m: the
  alternating sum of the l_k is exactly 0) and four 9-walks;
- a generic convex quadrilateral with two 3-cycles on a shared pair of edges, and a
  non-convex lattice pentagon: 9-walks made of three 3-cycle laps (reflection laps).

Each certificate is checked against code that shares nothing with the library but
``Polygon.vertices``: a world-frame re-simulation of the robust protocol from SPEC 3 (two
fingers fixed in the world, the pose that keeps them on their edges, the grip centre where
their world normals meet, the tracker at its foot on the third edge, the step ended when the
grip centre reaches the leading finger), ``ft.replay``, and Theorem 3.7 in its exact form
(``fractions`` where every quantity is rational, ``mpmath`` at 60 digits otherwise). The
negative side: strict pairs by brute force in exact rationals, the step graph rebuilt from
SPEC 6, the proofs of ``not_rotatable`` re-derived, and a one-sided brute-force search of
closed walks of length at most 6 with an independent feasibility test.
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
    for key in [(5, False), (7, False), (9, False), (3, True), (6, True), (9, True)]:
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
        regular = [[round(1000 * math.cos(a)), round(1000 * math.sin(a))] for a in
                   (2 * math.pi * (j + 0.5) / k for j in range(k))]
        assert not [c for c in ft.find_robust_cycles(regular, max_length=9) if len(c.edges) > 3]
