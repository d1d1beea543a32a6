"""Replay of certified robust cycles and of plans (SPEC 6, 9): every certified cycle replays
with two contacts stationary per step, all three on their closed edges, concurrent and
positively spanning normals, each step ending with the grip centre on the leading fixed
contact, and each lap returning the object-frame configuration turned by rotation_per_lap.

Until the cycle search lands, the cycles of TV3 and TV4 are built here as stand-in objects
with the attributes of ``RobustCycle``; real certificates are replayed when available."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import fingertrack as ft
from fingertrack.errors import InternalError, InvalidInputError
from fingertrack.testing import acute_triangles, convex_polygons, obtuse_triangles


@dataclass(frozen=True)
class StandInCycle:
    """The attributes of fingertrack.RobustCycle that replay reads."""

    edges: tuple[int, ...]
    direction: str
    apexes: np.ndarray
    step_angles: np.ndarray
    landing_distances: np.ndarray
    grip_centres: np.ndarray
    rotation_per_lap: float
    schedule: tuple[Any, ...] = ()


def _meet(P: ft.Polygon, i: int, j: int) -> np.ndarray:
    a, b = P.edge(i)
    c, d = P.edge(j)
    u, w = b - a, d - c
    s = ((c - a)[0] * w[1] - (c - a)[1] * w[0]) / (u[0] * w[1] - u[1] * w[0])
    return a + s * u


def stand_in(P: ft.Polygon, edges: list[int], direction: str = "ccw") -> StandInCycle:
    """An odd cycle's certificate from Theorem 3.7's exact form: V_k = line(E_k) ∩ line(E_{k+1}),
    l_k = |V_{k-1} V_k|, x_j = 1/2 sum (-1)^i l_{j+i}, F_k at distance x_k from V_{k-1} on E_k."""
    m = len(edges)
    V = np.array([_meet(P, edges[k], edges[(k + 1) % m]) for k in range(m)])
    lens = np.array([np.linalg.norm(V[k] - V[k - 1]) for k in range(m)])
    x = np.array([0.5 * sum((-1) ** i * lens[(j + i) % m] for i in range(m)) for j in range(m)])
    F = np.array([V[k - 1] + x[k] * (V[k] - V[k - 1]) / lens[k] for k in range(m)])
    theta = []
    for k in range(m):
        u = F[k] - V[k]
        w = F[(k + 1) % m] - V[k]
        theta.append(abs(math.atan2(u[0] * w[1] - u[1] * w[0], u @ w)))
    return StandInCycle(tuple(edges), direction, V, np.array(theta), x, F, float(sum(theta)))


def on_edge_params(
    P: ft.Polygon, obj: np.ndarray, edges: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    V = P.vertices
    a = V[edges]
    b = V[(edges + 1) % P.n]
    d = b - a
    s = np.einsum("...i,...i->...", obj - a, d) / np.einsum("...i,...i->...", d, d)
    off = np.abs(d[..., 0] * (obj - a)[..., 1] - d[..., 1] * (obj - a)[..., 0]) / np.linalg.norm(
        d, axis=-1
    )
    return s, off


def check_cycle_replay(P: ft.Polygon, cyc: Any, laps: int = 2, k: int = 17) -> ft.Trajectory:
    tr = ft.replay(P, cyc, laps=laps, samples_per_step=k)
    m = len(cyc.edges)
    scale = P.diameter
    tol = 1e-9 * scale
    assert len(tr) == laps * m * k
    assert tr.step.tolist() == [b for b in range(laps * m) for _ in range(k)]
    obj = tr.object_contacts()
    for b in range(laps * m):
        sl = slice(b * k, (b + 1) * k)
        kk = b % m
        want = [cyc.edges[kk], cyc.edges[(kk + 1) % m], cyc.edges[(kk + 2) % m]]
        assert (tr.contact_edges[sl] == want).all()
        # two contacts stationary in the world within each step
        for r in (0, 1):
            np.testing.assert_allclose(
                tr.contacts[sl, r], np.broadcast_to(tr.contacts[sl.start, r], (k, 2)), atol=tol
            )
        # all three on their closed edges
        s, off = on_edge_params(P, obj[sl], tr.contact_edges[sl])
        assert (s >= -1e-9).all() and (s <= 1 + 1e-9).all()
        assert (off <= tol).all()
        # the start of each step: G at the certificate's blocked grip centre F_k
        g_obj = ft.protocols._rot(-tr.phi[sl.start], tr.grip_centre[sl.start] - tr.t[sl.start])
        np.testing.assert_allclose(g_obj, np.asarray(cyc.grip_centres)[kk], atol=1e-8 * scale)
        # each step turns by its certified step angle, in the cycle's direction
        sign = 1 if cyc.direction == "ccw" else -1
        assert tr.phi[sl.stop - 1] - tr.phi[sl.start] == pytest.approx(
            sign * cyc.step_angles[kk], abs=1e-9
        )
        # each step ends with the grip centre on the leading fixed contact (E_{k+1})
        np.testing.assert_allclose(
            tr.grip_centre[sl.stop - 1], tr.contacts[sl.stop - 1, 1], atol=tol
        )
        # normals concurrent (at the world grip centre) and positively spanning
        for q in range(sl.start, sl.stop, 4):
            G = tr.grip_centre[q]
            for r in range(3):
                a, bb = P.edge(int(tr.contact_edges[q, r]))
                n = ft.protocols._rot(tr.phi[q], np.array([-(bb - a)[1], (bb - a)[0]]))
                c = tr.contacts[q, r]
                assert abs(n[0] * (G - c)[1] - n[1] * (G - c)[0]) / np.linalg.norm(n) <= tol
        ds = [P.edge(int(e))[1] - P.edge(int(e))[0] for e in want]
        dets = [
            ds[0][0] * ds[1][1] - ds[0][1] * ds[1][0],
            ds[1][0] * ds[2][1] - ds[1][1] * ds[2][0],
            ds[2][0] * ds[0][1] - ds[2][1] * ds[0][0],
        ]
        assert all(x > 0 for x in dets) or all(x < 0 for x in dets)
    # each lap returns the object-frame configuration and turns by rotation_per_lap
    sign = 1 if cyc.direction == "ccw" else -1
    for lap in range(laps):
        first = lap * m * k
        last = (lap + 1) * m * k - 1
        assert tr.phi[last] - tr.phi[first] == pytest.approx(sign * cyc.rotation_per_lap, abs=1e-9)
        a, b = (
            by_edge(obj[last], tr.contact_edges[last]),
            by_edge(obj[first], tr.contact_edges[first]),
        )
        for e in set(a) & set(b):
            np.testing.assert_allclose(a[e], b[e], atol=1e-8 * scale)
        # and the next lap starts where this one started (object frame)
        if lap + 1 < laps:
            np.testing.assert_allclose(obj[last + 1], obj[first], atol=1e-8 * scale)
    return tr


def by_edge(rows: np.ndarray, edges: np.ndarray) -> dict[int, np.ndarray]:
    return {int(e): r for r, e in zip(rows, edges, strict=True)}


def test_tv3_robust_cycle_replays(vectors: dict[str, Any]) -> None:
    T = ft.Polygon(vectors["TV2_exact_3cycle"]["triangle"])
    cyc = stand_in(T, [0, 2, 1])
    tv = vectors["TV3_robust_3cycle"]
    np.testing.assert_allclose(cyc.grip_centres[0], tv["X0"], atol=1e-9)
    np.testing.assert_allclose(
        cyc.step_angles, [c["rotation"] for c in tv["blocked_configs"]], atol=1e-9
    )
    tr = check_cycle_replay(T, cyc, laps=3)
    assert cyc.rotation_per_lap == pytest.approx(math.pi, abs=1e-12)
    # the blocked configurations of TV3
    ends = [s * 17 + 16 for s in range(3)]
    for e, c in zip(ends, tv["blocked_configs"], strict=True):
        g = ft.protocols._rot(-tr.phi[e], tr.grip_centre[e] - tr.t[e])
        np.testing.assert_allclose(g, c["G_obj"], atol=1e-9)
    assert tr.phi[-1] == pytest.approx(3 * math.pi, abs=1e-9)


def test_tv4_hexagon_cycle_replays(vectors: dict[str, Any]) -> None:
    for key in ("TV4_hexagon", "TV4_hexagon_integer"):
        H = ft.Polygon(vectors[key]["vertices_ccw"])
        cyc = stand_in(H, [0, 4, 2])
        scale = 1.0 if key == "TV4_hexagon" else 20.0
        np.testing.assert_allclose(
            cyc.landing_distances / scale, [3.50897971515, 2.49102028485, 2.89414452228], atol=1e-9
        )
        check_cycle_replay(H, cyc, laps=2)


def test_clockwise_cycle_replays(vectors: dict[str, Any]) -> None:
    T = ft.Polygon(vectors["TV2_exact_3cycle"]["triangle"])
    check_cycle_replay(T, stand_in(T, [0, 1, 2], "cw"), laps=2)


@given(acute_triangles(300))
def test_every_acute_triangle_cycle_replays(coords: Any) -> None:
    T = ft.Polygon(coords)
    for edges, d in (([0, 2, 1], "ccw"), ([0, 1, 2], "cw")):
        check_cycle_replay(T, stand_in(T, edges, d), laps=2, k=5)


def test_real_certificates_replay() -> None:
    find = getattr(ft, "find_robust_cycles", None)
    if find is None:
        pytest.skip("the cycle search (ft.find_robust_cycles) is not available yet")
    rng = np.random.default_rng(3)
    shapes = [
        [[0.6, 0.0], [5.1, 0.0], [5.4, 0.75], [2.4, 4.5], [1.8, 4.5], [0.2, 0.5]],
        [[0, 0], [6, 0], [2, 5]],
    ]
    for _ in range(20):
        shapes.append(
            ft.random_convex_polygon(
                int(rng.integers(3, 9)), seed=int(rng.integers(1 << 30))
            ).vertices
        )
    replayed = 0
    for v in shapes:
        P = ft.Polygon(v)
        for cyc in find(P, max_length=6):
            check_cycle_replay(P, cyc, laps=2, k=9)
            replayed += 1
    assert replayed >= 2


@given(convex_polygons(3, 7))
def test_plan_replay_matches_the_plan(coords: Any) -> None:
    P = ft.Polygon(coords)
    V = ft.protocols.equilibrium_triples(P)
    if not V:
        return
    try:
        plan = ft.protocols.exact_cycle(P, edges=V[0])
    except ft.InvalidGripError:
        return
    tr = ft.replay(P, plan, samples_per_step=6)
    for b, s in enumerate(plan.steps):
        last = (b + 1) * 6 - 1
        assert tr.phi[last] == pytest.approx(s.end_pose[0], abs=1e-12)
        np.testing.assert_allclose(tr.t[last], s.end_pose[1], atol=1e-9 * P.diameter)
        np.testing.assert_allclose(
            tr.contacts[b * 6], s.start_contacts_world(), atol=1e-9 * P.diameter
        )


def test_plan_laps_need_a_periodic_plan(vectors: dict[str, Any]) -> None:
    T = ft.Polygon(vectors["TV2_exact_3cycle"]["triangle"])
    plan = ft.protocols.exact_cycle(T, g0=(2.5, 1.61), alpha=0.1)
    tr = ft.replay(T, plan, laps=4, samples_per_step=3)
    assert tr.phi[-1] == pytest.approx(4 * vectors["TV2_exact_3cycle"]["net_rotation"], abs=1e-9)
    obj = tr.object_contacts()
    a, b = by_edge(obj[-1], tr.contact_edges[-1]), by_edge(obj[0], tr.contact_edges[0])
    assert a.keys() == b.keys()
    for e in a:
        np.testing.assert_allclose(a[e], b[e], atol=1e-9)
    half = ft.protocols.three_finger(T, steps=2, termination="angle", angle=0.1)
    with pytest.raises(InvalidInputError, match="returns the grip centre"):
        ft.replay(T, half, laps=2)
    with pytest.raises(InvalidInputError, match="samples_per_step"):
        ft.replay(T, plan, samples_per_step=1)
    with pytest.raises(InvalidInputError, match="Plan or a RobustCycle"):
        ft.replay(T, [1, 2, 3])


def test_a_cycle_that_is_not_a_certificate_of_the_polygon_is_the_callers_error() -> None:
    # an obtuse triangle's "cycle" (no real certificate exists), and another polygon's
    # certificate: not certificates of the polygon given, so the caller's mistake
    obt = ft.Polygon([[0, 0], [10, 0], [1, 1]])
    with pytest.raises(InvalidInputError, match="not a certificate of this polygon"):
        ft.replay(obt, stand_in(obt, [0, 2, 1]))
    T = ft.Polygon([[0, 0], [6, 0], [2, 5]])
    H = ft.Polygon([[12, 0], [102, 0], [108, 15], [48, 90], [36, 90], [4, 10]])
    c = ft.find_robust_cycle(T)
    assert c is not None
    with pytest.raises(InvalidInputError, match="not a certificate") as exc:
        ft.replay(H, c)
    assert not isinstance(exc.value, InternalError)
    with pytest.raises(InvalidInputError, match="cycle edge 4 is out of range"):
        ft.replay(T, ft.find_robust_cycle(H))


def test_a_certificate_that_does_not_replay_is_an_internal_error(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # a genuine certificate of the polygon that does not replay would be a bug: simulated
    # by a robust protocol that fails at its first step
    import dataclasses
    import sys

    from fingertrack.protocols import Failure

    replay_module = sys.modules["fingertrack.replay"]  # ft.replay is the function

    T = ft.Polygon([[0, 0], [6, 0], [2, 5]])
    c = ft.find_robust_cycle(T)
    real = replay_module.robust

    def failing(*args: Any, **kwargs: Any) -> Any:
        return dataclasses.replace(real(*args, **kwargs), failure=Failure(0, "forced"))

    monkeypatch.setattr(replay_module, "robust", failing)
    with pytest.raises(InternalError, match=r"does not replay.*forced"):
        ft.replay(T, c)


def test_trajectory_to_dict() -> None:
    import json

    T = ft.Polygon([[0, 0], [6, 0], [2, 5]])
    tr = ft.replay(T, ft.protocols.robust_triangle(T), samples_per_step=3)
    d = json.loads(json.dumps(tr.to_dict()))
    assert len(d["phi"]) == 9 and len(d["contacts"][0]) == 3


@given(st.one_of(acute_triangles(300), obtuse_triangles(300), convex_polygons(3, 8)))
def test_every_certified_cycle_replays(coords: Any) -> None:
    find = getattr(ft, "find_robust_cycles", None)
    if find is None:
        pytest.skip("the cycle search (ft.find_robust_cycles) is not available yet")
    P = ft.Polygon(coords)
    cycles = find(P, max_length=6)
    if P.n == 3 and ft.protocols.robust_start_interval(P) is None:
        assert cycles == []  # obtuse and right triangles have no robust cycle
    for cyc in cycles:
        check_cycle_replay(P, cyc, laps=2, k=5)
        if P.n == 3:  # a 3-cycle turns by pi per lap, its k-th power by k pi
            assert cyc.rotation_per_lap == pytest.approx(len(cyc) // 3 * math.pi, abs=1e-12)
