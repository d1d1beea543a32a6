"""Finger tracking protocols (paper Sections 2.4-2.5 and 3.1, SPEC 7), as data.

Every protocol returns a :class:`Plan`: a list of one-step trackings (:class:`Step`), each with
its fixed fingers, its tracker, its signed rotation, its start and end contacts and the rule
that ended it. Plans are computed from the grip kinematics of the Rust core
(:class:`fingertrack.Grip`) and replayed by :func:`fingertrack.replay`.

* :func:`three_finger` -- Algorithm 2.1 with its index bug fixed: the tracker cycles through all
  three fingers, ``t = (t + 1) mod 3``, starting with f0 tracking on E_2, f1 on E_0, f2 on E_1.
* :func:`four_finger` -- Algorithm 2.2: the roles "push, fixed, fixed, free" rotate through the
  four fingers (the paper's ``l = (l + 1) mod 3`` never frees f3 again; the correct release is
  ``l = (l + 3) mod 4``, the finger fixed longest).
* :func:`exact_cycle` -- Lemma 2.11's exact 3-cycle for any triangle (acute or obtuse) and any
  grip centre whose feet lie on the edges; for a polygon, on any equilibrium triple (Thm 3.1).
* :func:`robust` / :func:`robust_triangle` -- the robust protocol of Theorem 2.14 (blocking
  termination only) with :func:`robust_start_interval`, its exact valid start interval.
* :func:`equilibrium_triples`, :func:`transition_graph` and :func:`polygon_rotation` --
  Algorithm 3.1: the set ``V``, the graph ``S`` (networkx) and a plan for a target rotation.
* :func:`force_closure` and :func:`equilibrium_grasp` -- the grasp tests of SPEC 3 (three
  frictionless fingers are never force closure; four can be).

Conventions: the triangle's canonical CCW vertices are ``A = v0``, ``B = v1``, ``C = v2`` and its
edges ``E0 = AB``, ``E1 = BC``, ``E2 = CA``. Contacts in a plan are object-frame points unless
the name says ``world``; the object frame is the world frame at the start of the plan.

Examples
--------
>>> import fingertrack as ft
>>> T = ft.Polygon([[0, 0], [6, 0], [2, 5]])
>>> plan = ft.protocols.robust_triangle(T, laps=1)
>>> [round(s.rotation, 12) for s in plan.steps]   # the apex angles A, C, B
[1.190289949683, 1.055247319336, 0.896055384571]
>>> round(plan.total_rotation / 3.141592653589793, 12)
1.0
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fingertrack._checks import short_repr
from fingertrack.errors import (
    InvalidGripError,
    InvalidInputError,
    InvalidInputTypeError,
    NotConvexError,
)
from fingertrack.geometry import Polygon, as_polygon
from fingertrack.grip import DEFAULT_ANGLE_TOL, Grip, LimitReason, _real, _real_array

__all__ = [
    "Failure",
    "Plan",
    "StartInterval",
    "Step",
    "equilibrium_grasp",
    "equilibrium_triples",
    "exact_cycle",
    "force_closure",
    "four_finger",
    "polygon_rotation",
    "robust",
    "robust_start_interval",
    "robust_triangle",
    "shadow_region",
    "three_finger",
    "transition_graph",
]

_TERMINATIONS = ("block", "angle", "fraction")


# ------------------------------------------------------------------------------------------
# data
# ------------------------------------------------------------------------------------------
def _listify(x: Any) -> Any:
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, dict):
        return {k: _listify(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_listify(v) for v in x]
    if isinstance(x, np.floating | np.integer):
        return x.item()
    if hasattr(x, "to_dict"):
        return x.to_dict()
    return x


@dataclass(frozen=True, eq=False)
class Step:
    """One-step finger tracking inside a plan.

    Attributes
    ----------
    index : int
        Position in the plan.
    fixed : ((finger, edge), (finger, edge))
        The fixed fingers and their edges, in role order (the rows of ``start_contacts``).
    tracker : (finger, edge)
        The tracking finger and its edge.
    free : int or None
        A finger holding nothing during the step (four-finger protocols).
    direction : "ccw" or "cw"
        The sense of the object's rotation.
    rotation : float
        Signed rotation of the object (counter-clockwise positive).
    termination : str
        What ended the step: "block" (the grip centre reached the leading fixed contact, the
        robust rule), "angle" (a prescribed rotation), "fraction" (a fraction of the exact
        one-step limit), "target" (the remaining rotation of the plan's target).
    apex : (2,) array
        The apex of the fixed edges (object frame).
    start_pose, end_pose : (phi, t)
        World pose of the object at the start and at the end of the step.
    start_contacts, end_contacts : (3, 2) arrays
        Object-frame contacts (rows fixed, fixed, tracker).
    grip_centre_start, grip_centre_end : (2,) arrays
        Object-frame grip centre (the step's grip is ``Grip.from_centre`` of the start one).
    blocked_by : str or None
        For a blocked step, the role ("fixed0"/"fixed1") of the contact the centre reached.
    handoff : dict or None
        What the hand does after the step: ``{"release": finger, "place": {"finger", "edge",
        "point"}}`` (the placed finger goes where the next step needs it).
    """

    index: int
    fixed: tuple[tuple[int, int], tuple[int, int]]
    tracker: tuple[int, int]
    free: int | None
    direction: str
    rotation: float
    termination: str
    apex: NDArray[np.float64]
    start_pose: tuple[float, NDArray[np.float64]]
    end_pose: tuple[float, NDArray[np.float64]]
    start_contacts: NDArray[np.float64]
    end_contacts: NDArray[np.float64]
    grip_centre_start: NDArray[np.float64]
    grip_centre_end: NDArray[np.float64]
    blocked_by: str | None = None
    handoff: dict[str, Any] | None = None

    @property
    def edges(self) -> tuple[int, int, int]:
        """The edges in role order (fixed, fixed, tracker)."""
        return self.fixed[0][1], self.fixed[1][1], self.tracker[1]

    def start_contacts_world(self) -> NDArray[np.float64]:
        """The start contacts in world coordinates."""
        return _apply(self.start_pose, self.start_contacts)

    def end_contacts_world(self) -> NDArray[np.float64]:
        """The end contacts in world coordinates (the fixed rows equal the start's)."""
        return _apply(self.end_pose, self.end_contacts)

    def to_dict(self) -> dict[str, Any]:
        """The step as plain data (lists and numbers)."""
        return {
            "index": self.index,
            "fixed": [{"finger": f, "edge": e} for f, e in self.fixed],
            "tracker": {"finger": self.tracker[0], "edge": self.tracker[1]},
            "free": self.free,
            "direction": self.direction,
            "rotation": self.rotation,
            "termination": self.termination,
            "apex": _listify(self.apex),
            "start_pose": {"phi": self.start_pose[0], "t": _listify(self.start_pose[1])},
            "end_pose": {"phi": self.end_pose[0], "t": _listify(self.end_pose[1])},
            "start_contacts": _listify(self.start_contacts),
            "end_contacts": _listify(self.end_contacts),
            "grip_centre_start": _listify(self.grip_centre_start),
            "grip_centre_end": _listify(self.grip_centre_end),
            "blocked_by": self.blocked_by,
            "handoff": _listify(self.handoff),
        }


@dataclass(frozen=True)
class Failure:
    """Why a protocol could not go on: at step ``step`` the rule could not be met because a
    finger would leave its edge first (``reason``) or the grip was invalid (``message``)."""

    step: int
    message: str
    reason: LimitReason | None = None

    def to_dict(self) -> dict[str, Any]:
        """The failure as plain data."""
        return {
            "step": self.step,
            "message": self.message,
            "reason": None if self.reason is None else self.reason.to_dict(),
        }


@dataclass(frozen=True, eq=False)
class Plan:
    """A finger tracking plan: the steps of a protocol, in order.

    ``failure`` is None when every requested step could be carried out; otherwise it says
    where and why the protocol stopped (the steps before it are valid). ``info`` holds the
    protocol's own quantities (start interval, cycle angles, ...).
    """

    protocol: str
    polygon: Polygon
    steps: tuple[Step, ...]
    fingers: int
    failure: Failure | None = None
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def total_rotation(self) -> float:
        """The object's net signed rotation over the plan."""
        return float(sum(s.rotation for s in self.steps))

    @property
    def ok(self) -> bool:
        """True when the protocol ran to its end without a failure."""
        return self.failure is None

    def __len__(self) -> int:
        return len(self.steps)

    def to_dict(self) -> dict[str, Any]:
        """The plan as plain data (JSON-serialisable)."""
        return {
            "protocol": self.protocol,
            "polygon": self.polygon.vertices.tolist(),
            "fingers": self.fingers,
            "total_rotation": self.total_rotation,
            "steps": [s.to_dict() for s in self.steps],
            "failure": None if self.failure is None else self.failure.to_dict(),
            "info": _listify(self.info),
        }


# ------------------------------------------------------------------------------------------
# geometry helpers
# ------------------------------------------------------------------------------------------
def _rot(phi: float, v: NDArray[np.float64]) -> NDArray[np.float64]:
    c, s = math.cos(phi), math.sin(phi)
    v = np.asarray(v, dtype=np.float64)
    return np.stack([c * v[..., 0] - s * v[..., 1], s * v[..., 0] + c * v[..., 1]], axis=-1)


def _apply(pose: tuple[float, NDArray[np.float64]], x: NDArray[np.float64]) -> NDArray[np.float64]:
    return _rot(pose[0], x) + pose[1]


def _compose(
    a: tuple[float, NDArray[np.float64]], b: tuple[float, NDArray[np.float64]]
) -> tuple[float, NDArray[np.float64]]:
    """``a ∘ b``: first b, then a."""
    return a[0] + b[0], _rot(a[0], b[1]) + a[1]


def _norm(v: NDArray[np.float64]) -> float:
    """Length of a 2-vector without under- or overflow of its square (``math.hypot``)."""
    return math.hypot(float(v[0]), float(v[1]))


def _per_len2(v: NDArray[np.float64], d: NDArray[np.float64]) -> float:
    """``v.d / |d|^2`` as ``(v/|d|).(d/|d|)``: no underflow of ``|d|^2`` (a subnormal edge)."""
    n = math.hypot(float(d[0]), float(d[1]))
    return float(np.dot(v / n, d / n))


def _foot(P: Polygon, e: int, x: NDArray[np.float64]) -> NDArray[np.float64]:
    a, b = P.edge(e)
    d = b - a
    return a + d * _per_len2(x - a, d)


def _foot_param(P: Polygon, e: int, x: NDArray[np.float64]) -> float:
    a, b = P.edge(e)
    d = b - a
    return _per_len2(x - a, d)


#: Largest count (steps, laps, cycles, samples per step) a protocol or a replay accepts: a
#: larger one is surely a mistake (a step costs microseconds to milliseconds, so this many
#: take hours already), and an error says so instead of running for ever.
MAX_COUNT = 10**9


def _count(x: Any, what: str, minimum: int, maximum: int = MAX_COUNT) -> int:
    """An integer argument in ``[minimum, maximum]`` (integral floats such as ``3.0`` are
    accepted); anything else is a typed error naming the value (never int()'s own)."""
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, (int, np.integer, float, np.floating)):
        raise InvalidInputTypeError(
            f"{what} must be an integer >= {minimum}, got {short_repr(x)} ({type(x).__name__})"
        )
    if isinstance(x, (float, np.floating)) and not (math.isfinite(x) and int(x) == x):
        raise InvalidInputError(f"{what} must be an integer >= {minimum}, got {x!r}")
    if not minimum <= x <= maximum:
        raise InvalidInputError(
            f"{what} must be an integer in [{minimum}, {maximum}], got {short_repr(x)}"
        )
    return int(x)


def _edge_arg(e: Any, n: int, what: str = "edge") -> int:
    """An edge index in ``range(n)``; non-integers are typed errors."""
    k = _count(e, what, 0)
    if k >= n:
        raise InvalidInputError(f"{what} {e!r} is out of range (the polygon has {n} edges)")
    return k


def _line_meet(P: Polygon, i: int, j: int) -> NDArray[np.float64]:
    ai, bi = P.edge(i)
    aj, bj = P.edge(j)
    di, dj = bi - ai, bj - aj
    den = di[0] * dj[1] - di[1] * dj[0]
    if den == 0:
        raise InvalidGripError(f"edges {i} and {j} are parallel: their lines do not meet")
    w = aj - ai
    s = (w[0] * dj[1] - w[1] * dj[0]) / den
    return ai + s * di


def _signed_angle(u: NDArray[np.float64], v: NDArray[np.float64]) -> float:
    return math.atan2(u[0] * v[1] - u[1] * v[0], float(np.dot(u, v)))


def _triangle(P: Polygon) -> Polygon:
    if P.n != 3:
        raise InvalidInputError(
            f"this protocol needs a triangle, got a polygon with {P.n} vertices"
        )
    return P


def _is_acute(P: Polygon) -> bool:
    """Exact: are all three angles of the triangle below pi/2?"""
    v = [(Fraction(float(x)), Fraction(float(y))) for x, y in P.vertices]
    for m in range(3):
        a, b, c = v[m], v[(m + 1) % 3], v[(m + 2) % 3]
        if (b[0] - a[0]) * (c[0] - a[0]) + (b[1] - a[1]) * (c[1] - a[1]) <= 0:
            return False
    return True


def _angles_of(P: Polygon) -> NDArray[np.float64]:
    v = P.vertices
    out = np.empty(3)
    for m in range(3):
        a, b, c = v[m], v[(m + 1) % 3], v[(m + 2) % 3]
        out[m] = abs(_signed_angle(b - a, c - a))
    return out


# ------------------------------------------------------------------------------------------
# the step engine
# ------------------------------------------------------------------------------------------
class _Runner:
    """Carries the object pose, the object-frame grip centre and the fingers' contacts
    through a sequence of one-step trackings."""

    def __init__(self, P: Polygon, g0: NDArray[np.float64], on_edge_tol: float) -> None:
        self.P = P
        self.pose: tuple[float, NDArray[np.float64]] = (0.0, np.zeros(2))
        self.g = np.asarray(g0, dtype=np.float64)
        self.steps: list[Step] = []
        self.tol = on_edge_tol

    def grip(self, e0: int, e1: int, k: int, at: NDArray[np.float64] | None = None) -> Grip:
        g = self.g if at is None else at
        return Grip.from_centre(self.P, g, (e0, e1), k, on_edge_tol=self.tol)

    def step(
        self,
        fixed: tuple[tuple[int, int], tuple[int, int]],
        tracker: tuple[int, int],
        direction: str,
        termination: str,
        value: float | None = None,
        free: int | None = None,
        remaining: float | None = None,
    ) -> Failure | None:
        """Runs one step; returns a Failure instead of raising when the rule cannot be met."""
        index = len(self.steps)
        try:
            grip = self.grip(fixed[0][1], fixed[1][1], tracker[1])
        except InvalidGripError as exc:
            return Failure(index, f"invalid grip at the start of step {index}: {exc}")
        sign = 1.0 if direction == "ccw" else -1.0
        lim = grip.limit(direction)
        grip_angle_tol = DEFAULT_ANGLE_TOL
        blocked_by = None
        if termination == "block":
            ev = grip.block_event(direction)
            if ev is None:
                cand = grip.block_candidate(direction)
                when = (
                    "" if cand is None else f" (the centre would reach it after {cand.angle:.12g})"
                )
                return Failure(
                    index,
                    f"step {index}: a finger leaves its edge after a rotation of "
                    f"{lim.angle:.12g}, before the grip centre reaches a fixed contact{when}",
                    lim.reason,
                )
            mag = ev.angle
            blocked_by = ev.role
        elif termination == "angle":
            mag = float(value if value is not None else 0.0)
        elif termination == "fraction":
            mag = float(value if value is not None else 0.5) * lim.angle
        else:  # pragma: no cover - checked by the callers
            raise InvalidInputError(f"unknown termination {termination!r}")
        rule = termination
        if remaining is not None and mag >= remaining:
            mag = remaining
            rule = "target" if termination != "angle" or mag != value else termination
            blocked_by = blocked_by if rule == "block" else None
        if mag < 0:
            raise InvalidInputError(f"a step's rotation magnitude must be >= 0, got {mag}")
        if termination != "block" and mag > lim.angle * (1 + grip_angle_tol):
            return Failure(
                index,
                f"step {index}: a rotation of {mag:.12g} exceeds the one-step limit "
                f"{lim.angle:.12g} in direction {direction}",
                lim.reason,
            )
        psi = sign * mag
        start = grip.contacts(0.0, frame="object")
        end = grip.contacts(psi, frame="object")
        g_end = grip.grip_centre_object(psi)
        gphi, gt = grip.pose(psi)
        end_pose = _compose(self.pose, (gphi, gt))
        self.steps.append(
            Step(
                index=index,
                fixed=fixed,
                tracker=tracker,
                free=free,
                direction=direction,
                rotation=psi,
                termination=rule,
                apex=grip.apex,
                start_pose=self.pose,
                end_pose=end_pose,
                start_contacts=start,
                end_contacts=end,
                grip_centre_start=self.g.copy(),
                grip_centre_end=g_end,
                blocked_by=blocked_by,
            )
        )
        self.pose = end_pose
        self.g = g_end
        return None

    def clone(self) -> _Runner:
        """A copy carrying the same motion (the steps themselves are immutable)."""
        other = _Runner(self.P, self.g.copy(), self.tol)
        other.pose = self.pose
        other.steps = list(self.steps)
        return other

    def set_handoff(self, handoff: dict[str, Any]) -> None:
        s = self.steps[-1]
        object.__setattr__(s, "handoff", handoff)


def _check_direction(direction: str) -> str:
    if direction not in ("ccw", "cw"):
        raise InvalidInputError(f'direction must be "ccw" or "cw", got {direction!r}')
    return direction


def _check_termination(termination: str, value: float | None) -> None:
    if value is not None:
        value = _real(value, termination if termination in ("angle", "fraction") else "value")
    if termination not in _TERMINATIONS:
        raise InvalidInputError(f"termination must be one of {_TERMINATIONS}, got {termination!r}")
    if termination == "angle" and (value is None or not value >= 0):
        raise InvalidInputError("termination='angle' needs angle= (a non-negative rotation)")
    if termination == "fraction" and value is not None and not 0 < value <= 1:
        raise InvalidInputError(f"fraction must be in (0, 1], got {value}")


def _step_budget(steps: int | None, target: float | None) -> tuple[int, float | None]:
    if target is not None:
        t = _real(target, "target")
        if not (t >= 0 and math.isfinite(t)):
            raise InvalidInputError(f"target must be a finite non-negative rotation, got {target}")
        return (_count(steps, "steps", 0) if steps is not None else 100000), t
    if steps is None:
        return 3, None
    return _count(steps, "steps", 0), None


def _incircle(P: Polygon) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Incentre and the tangent lengths ``x_m = s - (side opposite v_m)``."""
    v = P.vertices
    side = np.array([_norm(v[(m + 2) % 3] - v[(m + 1) % 3]) for m in range(3)])
    centre = (side[:, None] * v).sum(axis=0) / side.sum()
    s = side.sum() / 2
    return centre, s - side


def _start_point(
    P: Polygon, start: ArrayLike | None, default: NDArray[np.float64]
) -> NDArray[np.float64]:
    if start is None:
        return default
    g0 = _real_array(start, "start")
    if g0.shape != (2,) or not np.all(np.isfinite(g0)):
        raise InvalidInputError(f"start must be a finite grip centre (x, y), got {start!r}")
    return g0


# ------------------------------------------------------------------------------------------
# Algorithms 2.1 and 2.2
# ------------------------------------------------------------------------------------------
def three_finger(
    P: Polygon | ArrayLike,
    start: ArrayLike | None = None,
    *,
    steps: int | None = None,
    target: float | None = None,
    termination: str = "block",
    angle: float | None = None,
    fraction: float | None = None,
    direction: str = "cw",
    on_edge_tol: float = 1e-12,
) -> Plan:
    """Algorithm 2.1 (three fingers on a triangle), with the index bug fixed.

    Finger f0 starts tracking on E_2 with f1 fixed on E_0 and f2 fixed on E_1; after every
    step the tracker index advances ``t = (t + 1) mod 3`` (the paper's ``t = (n + 1) mod 3``
    tracks with 0, 2, 0, 1, 2, ...). The fingers never leave their edges, so the apexes come
    ``v1, v2, v0, ...``: with the robust rule this is the clockwise robust protocol.

    Parameters
    ----------
    start : (2,) array_like, optional
        Object-frame grip centre at the start; the contacts are its feet on the edges.
        Default: for ``termination="block"`` the incircle touch point on E_0 (the periodic
        robust start), else the incentre.
    steps, target : int, float
        Run ``steps`` steps (default 3), or until the rotation magnitude reaches ``target``
        (the last step then stops at the target: "While r != theta").
    termination : "block", "angle" or "fraction"
        The rule ending each step: blocking (robust), a fixed ``angle``, or ``fraction`` of the
        exact one-step limit.
    direction : "ccw" or "cw"

    Examples
    --------
    >>> import fingertrack as ft
    >>> T = ft.Polygon([[0, 0], [6, 0], [2, 5]])
    >>> plan = ft.protocols.three_finger(T, steps=6)
    >>> [s.tracker for s in plan.steps]
    [(0, 2), (1, 0), (2, 1), (0, 2), (1, 0), (2, 1)]
    >>> round(plan.total_rotation, 12)
    -6.283185307180
    """
    P = _triangle(as_polygon(P))
    _check_direction(direction)
    value = angle if termination == "angle" else fraction
    _check_termination(termination, value)
    n_steps, remaining = _step_budget(steps, target)
    incentre, x = _incircle(P)
    if start is None and termination == "block":
        # G on E0 at the tangent length from its end vertex v1 (clockwise: apex v1 first),
        # or from v0 for counter-clockwise
        v = P.vertices
        if direction == "cw":
            default = v[1] + (v[0] - v[1]) * (x[1] / _norm(v[0] - v[1]))
        else:
            default = v[1] + (v[2] - v[1]) * (x[1] / _norm(v[2] - v[1]))
    else:
        default = incentre
    g0 = _start_point(P, start, default)
    edge_of = {0: 2, 1: 0, 2: 1}  # finger -> edge
    run = _Runner(P, g0, on_edge_tol)
    failure: Failure | None = None
    t = 0
    total = 0.0
    for _ in range(n_steps):
        if remaining is not None and total >= remaining:
            break
        others = [(t + 1) % 3, (t + 2) % 3]
        fixed = ((others[0], edge_of[others[0]]), (others[1], edge_of[others[1]]))
        failure = run.step(
            fixed,
            (t, edge_of[t]),
            direction,
            termination,
            value,
            remaining=None if remaining is None else remaining - total,
        )
        if failure is not None:
            break
        total += abs(run.steps[-1].rotation)
        t = (t + 1) % 3
    return Plan(
        "three_finger",
        P,
        tuple(run.steps),
        3,
        failure,
        {"algorithm": "2.1", "tracker_update": "t = (t + 1) mod 3", "start": g0},
    )


def four_finger(
    P: Polygon | ArrayLike,
    start: ArrayLike | None = None,
    *,
    steps: int | None = None,
    target: float | None = None,
    termination: str = "block",
    angle: float | None = None,
    fraction: float | None = None,
    direction: str = "ccw",
    on_edge_tol: float = 1e-12,
) -> Plan:
    """Algorithm 2.2 (four fingers on a triangle): the roles "push, fixed, fixed, free"
    rotate through the fingers.

    f0 tracks on E_2 with f1 on E_0 and f2 on E_1 fixed and f3 free. After each step the free
    finger becomes the tracker, placed on the edge of the finger released, which is the one
    fixed longest: ``t = l; l = (l + 3) mod 4`` (the paper's ``mod 3`` never frees f3 again).
    The tracker's edge goes E_2, E_1, E_0, ..., so the apexes come ``v1, v0, v2``: with the
    robust rule this is the counter-clockwise robust protocol. Each step's ``handoff`` says
    which finger is released and where the free one is placed.

    Examples
    --------
    >>> import fingertrack as ft
    >>> T = ft.Polygon([[0, 0], [6, 0], [2, 5]])
    >>> plan = ft.protocols.four_finger(T, steps=8)
    >>> [s.tracker[0] for s in plan.steps], [s.free for s in plan.steps]
    ([0, 3, 2, 1, 0, 3, 2, 1], [3, 2, 1, 0, 3, 2, 1, 0])
    """
    P = _triangle(as_polygon(P))
    _check_direction(direction)
    value = angle if termination == "angle" else fraction
    _check_termination(termination, value)
    n_steps, remaining = _step_budget(steps, target)
    incentre, x = _incircle(P)
    v = P.vertices
    if start is None and termination == "block":
        if direction == "ccw":  # apex v1 first, G starts on E1
            default = v[1] + (v[2] - v[1]) * (x[1] / _norm(v[2] - v[1]))
        else:
            default = v[1] + (v[0] - v[1]) * (x[1] / _norm(v[0] - v[1]))
    else:
        default = incentre
    g0 = _start_point(P, start, default)
    edge_of: dict[int, int | None] = {0: 2, 1: 0, 2: 1, 3: None}
    run = _Runner(P, g0, on_edge_tol)
    failure: Failure | None = None
    t, fr = 0, 3
    total = 0.0
    for _ in range(n_steps):
        if remaining is not None and total >= remaining:
            break
        holding = [f for f in range(4) if f not in (t, fr)]
        # role order: the finger fixed longer first (the next to be released)
        holding.sort(key=lambda f: (f - fr) % 4, reverse=True)
        fixed = tuple((f, int(edge_of[f])) for f in holding)  # type: ignore[arg-type]
        tracker = (t, int(edge_of[t]))  # type: ignore[arg-type]
        failure = run.step(
            fixed,  # type: ignore[arg-type]
            tracker,
            direction,
            termination,
            value,
            free=fr,
            remaining=None if remaining is None else remaining - total,
        )
        if failure is not None:
            break
        total += abs(run.steps[-1].rotation)
        new_t, new_l = fr, (fr + 3) % 4
        released_edge = edge_of[new_l]
        assert released_edge is not None
        place_point = _foot(P, released_edge, run.g)
        run.set_handoff(
            {
                "release": new_l,
                "place": {"finger": new_t, "edge": released_edge, "point": place_point},
            }
        )
        edge_of[new_t] = released_edge
        edge_of[new_l] = None
        t, fr = new_t, new_l
    return Plan(
        "four_finger",
        P,
        tuple(run.steps),
        4,
        failure,
        {"algorithm": "2.2", "release_update": "t = l; l = (l + 3) mod 4", "start": g0},
    )


# ------------------------------------------------------------------------------------------
# Lemma 2.11 / Theorem 3.1: the exact 3-cycle
# ------------------------------------------------------------------------------------------
def _triple_triangle(
    P: Polygon, edges: Sequence[int]
) -> tuple[tuple[int, int, int], NDArray[np.float64]]:
    """Orders a triple of edges counter-clockwise by direction (as E0, E1, E2 of a triangle,
    rotated so that the smallest index comes first) and returns it with the vertices A, B, C
    of the triangle their lines bound (A = line(E2) ∩ line(E0), B = line(E0) ∩ line(E1),
    C = line(E1) ∩ line(E2))."""
    if isinstance(edges, (str, bytes)) or not isinstance(edges, Sequence):
        raise InvalidInputTypeError(f"edges must be three edge indices, got {edges!r}")
    edges = [_edge_arg(e, P.n) for e in edges]
    if len(edges) != 3 or len(set(edges)) != 3:
        raise InvalidInputError(f"edges must be three distinct edge indices, got {edges!r}")
    ang = []
    for e in edges:
        a, b = P.edge(int(e))
        ang.append(math.atan2(b[1] - a[1], b[0] - a[0]))
    order = [int(edges[m]) for m in sorted(range(3), key=lambda m: ang[m])]
    first = order.index(min(order))
    e0, e1, e2 = order[first:] + order[:first]
    A = _line_meet(P, e2, e0)
    B = _line_meet(P, e0, e1)
    C = _line_meet(P, e1, e2)
    return (e0, e1, e2), np.array([A, B, C])


def _cycle_angles(
    T: NDArray[np.float64], g0: NDArray[np.float64], alpha: float
) -> tuple[float, float, float] | None:
    A, B, C = T
    g1 = A + _rot(alpha, g0 - A)
    r1 = float(_norm(g1 - B))
    r2 = float(_norm(g0 - C))
    d = float(_norm(C - B))
    if d == 0 or r1 + r2 < d or abs(r1 - r2) > d:
        return None
    a = (r1 * r1 - r2 * r2 + d * d) / (2 * d)
    h2 = r1 * r1 - a * a
    h = math.sqrt(max(h2, 0.0))
    u = (C - B) / d
    base = B + a * u
    cands = [base + h * np.array([-u[1], u[0]]), base - h * np.array([-u[1], u[0]])]
    g2 = min(cands, key=lambda p: float(_norm(p - g1)))
    beta = _signed_angle(g1 - B, g2 - B)
    gamma = _signed_angle(g2 - C, g0 - C)
    return alpha, beta, gamma


def exact_cycle(
    P: Polygon | ArrayLike,
    g0: ArrayLike | None = None,
    alpha: float | None = None,
    *,
    edges: Sequence[int] | None = None,
    cycles: int = 1,
    on_edge_tol: float = 1e-12,
) -> Plan:
    """Lemma 2.11's exact 3-cycle (any triangle, acute or obtuse), or Theorem 3.1's on a
    triple of a polygon's edges.

    With A, B, C the vertices of the triangle (for a polygon: of the triangle bounded by the
    three edges' lines) and ``g0`` the grip centre, the steps are (1) fixed on AB and CA,
    track on BC, apex A, rotation ``alpha``: ``g1 = A + rot(alpha)(g0 - A)``; (2) fixed on AB
    and BC, track on CA, apex B, rotation ``beta``; (3) fixed on CA and BC, track on AB, apex
    C, rotation ``gamma``, where ``g2`` is the intersection of circle(B, |B g1|) and
    circle(C, |C g0|) nearest ``g1``. The grip centre returns to ``g0``, so every contact
    returns to its start; the net rotation is ``alpha + beta + gamma`` (> 0 for small
    ``alpha > 0`` and ``g0`` inside the triangle).

    Parameters
    ----------
    g0 : (2,), optional
        Object-frame grip centre; its feet on the three edges must lie on them. Default: the
        incentre for a triangle, the centroid of the three shadows' common region otherwise.
    alpha : float, optional
        First step's rotation. Default: the largest of ``0.9 * limit / 2^m`` (m = 0, 1, ...)
        for which all three steps stay within their one-step limits.
    edges : three edge indices, optional
        For a polygon: the triple to cycle on (default (0, 1, 2) for a triangle).
    cycles : int
        Repeat the 3-cycle this many times.

    Examples
    --------
    TV2 of the shared vectors:

    >>> import fingertrack as ft
    >>> T = ft.Polygon([[0, 0], [6, 0], [2, 5]])
    >>> plan = ft.protocols.exact_cycle(T, g0=(2.5, 1.61), alpha=0.1)
    >>> [round(s.rotation, 12) for s in plan.steps]
    [0.1, 0.07285048893, 0.087524936693]
    >>> bool(np.allclose(plan.steps[-1].grip_centre_end, (2.5, 1.61)))
    True
    """
    P = as_polygon(P)
    if edges is None:
        if P.n != 3:
            raise InvalidInputError("exact_cycle on a polygon needs edges=(i, j, k)")
        edges = (0, 1, 2)
    (e0, e1, e2), T = _triple_triangle(P, edges)
    if g0 is None:
        if P.n == 3:
            g0a, _ = _incircle(P)
        else:
            region = shadow_region(P, (e0, e1, e2))
            if region is None:
                raise InvalidGripError(f"the shadows of edges {(e0, e1, e2)} share no point")
            g0a = region.mean(axis=0)
    else:
        g0a = _start_point(P, g0, np.zeros(2))
    for e in (e0, e1, e2):
        s = _foot_param(P, e, g0a)
        if not -on_edge_tol <= s <= 1 + on_edge_tol:
            raise InvalidGripError(
                f"the foot of the grip centre {tuple(g0a)} on edge {e} is off the edge "
                f"(parameter {s:.6g})"
            )
    # steps: apex A = (E0, E2), tracker E1; apex B = (E0, E1), tracker E2; apex C = (E2, E1)
    roles = [((e0, e2), e1), ((e0, e1), e2), ((e2, e1), e0)]
    finger = {e0: 0, e1: 1, e2: 2}

    def attempt(a: float) -> tuple[Plan | None, tuple[float, float, float] | None]:
        angs = _cycle_angles(T, g0a, a)
        if angs is None:
            return None, None
        run = _Runner(P, g0a, on_edge_tol)
        for _ in range(_count(cycles, "cycles", 0)):
            for ((fa, fb), k), psi in zip(roles, angs, strict=True):
                d = "ccw" if psi >= 0 else "cw"
                fail = run.step(
                    ((finger[fa], fa), (finger[fb], fb)), (finger[k], k), d, "angle", abs(psi)
                )
                if fail is not None:
                    return None, angs
        info = {
            "lemma": "2.11",
            "edges": (e0, e1, e2),
            "triangle": T,
            "g0": g0a,
            "alpha": angs[0],
            "beta": angs[1],
            "gamma": angs[2],
            "net_rotation_per_cycle": float(sum(angs)),
        }
        return Plan("exact_cycle", P, tuple(run.steps), 3, None, info), angs

    if alpha is not None:
        a = _real(alpha, "alpha")
        if not math.isfinite(a):
            raise InvalidInputError(f"alpha must be a finite rotation angle, got {alpha!r}")
        plan, angs = attempt(a)
        if plan is None:
            raise InvalidGripError(
                f"alpha = {alpha} gives no valid exact cycle from g0 = {tuple(g0a)}"
                + (" (the circles do not meet)" if angs is None else " (a finger leaves its edge)")
            )
        return plan
    first = Grip.from_centre(P, g0a, (e0, e2), e1, on_edge_tol=on_edge_tol)
    a = 0.9 * first.limit("ccw").angle
    for _ in range(60):
        plan, _angs = attempt(a)
        if plan is not None:
            return plan
        a /= 2
    raise InvalidGripError(f"no valid exact cycle found from g0 = {tuple(g0a)}")


# ------------------------------------------------------------------------------------------
# Theorem 2.14: the robust triangle protocol
# ------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class StartInterval:
    """The valid start distances ``|A X0|`` of the robust triangle protocol: an interval
    from ``lo`` to ``hi`` whose ends are included when ``closed_lo`` / ``closed_hi``."""

    lo: float
    hi: float
    closed_lo: bool
    closed_hi: bool

    def __contains__(self, x: object) -> bool:
        if not isinstance(x, int | float):
            return False
        above = x >= self.lo if self.closed_lo else x > self.lo
        below = x <= self.hi if self.closed_hi else x < self.hi
        return bool(above and below)

    def to_dict(self) -> dict[str, Any]:
        """The interval as plain data."""
        return {
            "lo": self.lo,
            "hi": self.hi,
            "closed_lo": self.closed_lo,
            "closed_hi": self.closed_hi,
        }


def _robust_sequence(direction: str) -> list[tuple[int, int, int, int]]:
    """Per step: (apex vertex, edge G leaves, edge G lands on, tracker edge) for the
    triangle A=v0, B=v1, C=v2 with E0=AB, E1=BC, E2=CA, starting with G on E0."""
    if direction == "ccw":  # apexes A, C, B
        return [(0, 0, 2, 1), (2, 2, 1, 0), (1, 1, 0, 2)]
    return [(1, 0, 1, 2), (2, 1, 2, 0), (0, 2, 0, 1)]  # apexes B, C, A


def robust_start_interval(P: Polygon | ArrayLike, direction: str = "ccw") -> StartInterval | None:
    """The exact set of start distances ``x0 = |A X0|`` (G = X0 on AB) from which the robust
    triangle protocol runs forever (Theorem 2.14), or None when there is none: every obtuse
    or right triangle (at an apex angle >= pi/2 the contact G leaves reaches the vertex).

    For an acute triangle each step at apex V keeps ``rho = |VG|`` and lands G at distance
    ``rho`` from V on the other edge, so the landing distances are affine in ``x0``; one lap
    maps ``x0 -> 2x* - x0`` (``x* = s - a``, the incircle tangent length at A) and the run is
    6-periodic. It is valid iff every step of two laps has ``0 < rho <= min`` of the two
    sides at its apex. TV3: ``(0, 2x*) = (0, 4.98204056970)``.

    Examples
    --------
    >>> import fingertrack as ft
    >>> iv = ft.protocols.robust_start_interval(ft.Polygon([[0, 0], [6, 0], [2, 5]]))
    >>> round(iv.lo, 12), round(iv.hi, 11), iv.closed_lo, iv.closed_hi
    (0.0, 4.9820405697, False, False)
    """
    P = _triangle(as_polygon(P))
    _check_direction(direction)
    if not _is_acute(P):
        return None
    v = P.vertices
    L = [float(_norm(v[(e + 1) % 3] - v[e])) for e in range(3)]
    # distance of G from the apex of each step: rho = sg * x0 + c
    lo, hi = -math.inf, math.inf
    closed_lo, closed_hi = False, True
    sg, c = 1.0, 0.0  # distance of G from vertex A along E0 is x0
    seq = _robust_sequence(direction)
    # position of G on its current edge, measured from the edge's start vertex
    pos_s, pos_c = 1.0, 0.0

    def clip_lower(s: float, k: float, strict: bool) -> None:
        # s * x0 + k > 0 (strict) or >= 0
        nonlocal lo, hi, closed_lo, closed_hi
        if s > 0:
            b = -k / s
            if b > lo or (b == lo and strict):
                lo, closed_lo = b, not strict
        else:
            b = -k / s
            if b < hi or (b == hi and strict):
                hi, closed_hi = b, not strict

    for _lap in range(2):
        for apex, leave, land, _trk in seq:
            edge_len = L[leave]
            # distance of G from the apex along the leaving edge
            if apex == leave:  # apex is the edge's start vertex
                sg, c = pos_s, pos_c
            else:  # apex is the edge's end vertex
                sg, c = -pos_s, edge_len - pos_c
            m = min(L[leave], L[land])
            clip_lower(sg, c, strict=True)  # rho > 0
            clip_lower(-sg, m - c, strict=False)  # rho <= min(sides)
            # landing: at distance rho from the apex on the landing edge
            if apex == land:
                pos_s, pos_c = sg, c
            else:
                pos_s, pos_c = -sg, L[land] - c
    if lo > hi or (lo == hi and not (closed_lo and closed_hi)):
        return None
    return StartInterval(float(lo), float(hi), closed_lo, closed_hi)


def robust_triangle(
    P: Polygon | ArrayLike,
    x0: float | None = None,
    *,
    direction: str = "ccw",
    laps: int = 1,
    on_edge_tol: float = 1e-12,
) -> Plan:
    """The robust protocol of Theorem 2.14 on a triangle: blocking termination only.

    G starts at ``X0`` on AB with ``|A X0| = x0`` (default ``x* = s - a``, the incircle touch
    point: the unique 3-periodic start), the second fixed finger at the foot of X0 on the next
    edge and the tracker at its foot on the third. Each step rotates by exactly its apex
    angle; counter-clockwise the apexes come A, C, B (clockwise: B, C, A), and three fingers
    suffice (the finger released is already where the next tracker is needed). Obtuse
    triangles fail within one lap: ``plan.failure`` then says where and why.

    Examples
    --------
    >>> import fingertrack as ft
    >>> plan = ft.protocols.robust_triangle(ft.Polygon([[0, 0], [10, 0], [1, 1]]))
    >>> plan.ok, plan.failure.step <= 2
    (False, True)
    """
    P = _triangle(as_polygon(P))
    _check_direction(direction)
    laps = _count(laps, "laps", 0)
    _incentre, x = _incircle(P)
    v = P.vertices
    xs = float(x[0]) if x0 is None else _real(x0, "x0")
    cab = math.hypot(*(v[1] - v[0]))
    if not 0 <= xs <= cab:
        raise InvalidGripError(f"x0 = {xs} is not on edge AB (length {cab})")
    g0 = v[0] + (v[1] - v[0]) * (xs / cab)
    run = _Runner(P, g0, on_edge_tol)
    failure: Failure | None = None
    finger = {0: 0, 1: 1, 2: 2}  # finger m stays on edge m
    seq = _robust_sequence(direction)
    for _lap in range(int(laps)):
        for _apex, leave, land, trk in seq:
            failure = run.step(
                ((finger[leave], leave), (finger[land], land)),
                (finger[trk], trk),
                direction,
                "block",
            )
            if failure is not None:
                break
        if failure is not None:
            break
    info = {
        "theorem": "2.14",
        "x0": xs,
        "x_star": float(x[0]),
        "start_interval": robust_start_interval(P, direction),
        "apex_angles": _angles_of(P),
    }
    return Plan("robust_triangle", P, tuple(run.steps), 3, failure, info)


def _cycle_parts(P: Polygon, cycle: Any) -> tuple[list[int], str, NDArray[np.float64]]:
    """The edges, direction and first grip centre of a certified cycle (anything with the
    ``RobustCycle`` attributes), checked: typed errors naming what is wrong."""
    missing = [a for a in ("edges", "direction", "grip_centres") if not hasattr(cycle, a)]
    if missing:
        raise InvalidInputTypeError(
            "cycle must be a RobustCycle (with edges, direction and grip_centres), got "
            f"{short_repr(cycle)} ({type(cycle).__name__})"
        )
    try:
        raw = list(cycle.edges)
    except TypeError:
        raise InvalidInputTypeError(
            f"cycle.edges must be a sequence of edge indices, got {short_repr(cycle.edges)}"
        ) from None
    if len(raw) < 3:
        raise InvalidInputError(f"a cycle needs at least 3 edges, got {raw!r}")
    edges = [_edge_arg(e, P.n, "cycle edge") for e in raw]
    direction = _check_direction(cycle.direction)
    g = _real_array(cycle.grip_centres, "cycle.grip_centres")
    if g.ndim != 2 or g.shape[1] != 2 or len(g) == 0:
        raise InvalidInputError(f"cycle.grip_centres must have shape (m, 2), got shape {g.shape}")
    return edges, direction, g[0]


def robust(
    P: Polygon | ArrayLike, cycle: Any = None, *, laps: int = 1, on_edge_tol: float = 1e-12
) -> Plan:
    """The robust protocol on a certified cycle (SPEC 7): start with the grip centre at
    ``cycle.grip_centres[0]`` and repeat the cycle's steps with the robust termination only.
    Without a cycle, ``P`` must be a triangle and this is :func:`robust_triangle`.

    ``cycle`` is a :class:`fingertrack.RobustCycle` (anything with its attributes ``edges``,
    ``direction`` and ``grip_centres``). Each step has fixed fingers on ``E_k`` (where G
    sits) and ``E_{k+1}``, and the tracker on ``E_{k+2}``; for ``m > 3`` a fourth finger is
    placed on the next tracker's edge (``handoff``).
    """
    P = as_polygon(P)
    if cycle is None:
        return robust_triangle(P, laps=laps, on_edge_tol=on_edge_tol)
    edges, direction, g0 = _cycle_parts(P, cycle)
    m = len(edges)
    run = _Runner(P, g0, on_edge_tol)
    failure: Failure | None = None
    fingers = 3 if m == 3 else 4
    # finger bookkeeping: which finger is on which edge
    on_edge: dict[int, int] = {edges[0]: 0, edges[1 % m]: 1, edges[2 % m]: 2}
    spare = 3
    for _lap in range(_count(laps, "laps", 0)):
        for k in range(m):
            ek, ek1, ek2 = edges[k], edges[(k + 1) % m], edges[(k + 2) % m]
            failure = run.step(
                ((on_edge[ek], ek), (on_edge[ek1], ek1)), (on_edge[ek2], ek2), direction, "block"
            )
            if failure is not None:
                break
            ek3 = edges[(k + 3) % m]
            if ek3 != ek:
                # the next tracker's edge: place the spare finger at the foot of the grip
                # centre there (while three fingers hold), then release the finger on E_k
                released = on_edge.pop(ek)
                on_edge[ek3] = spare
                run.set_handoff(
                    {
                        "place": {"finger": spare, "edge": ek3, "point": _foot(P, ek3, run.g)},
                        "release": released,
                    }
                )
                spare = released
        if failure is not None:
            break
    info = {"cycle_edges": edges, "direction": direction}
    return Plan("robust", P, tuple(run.steps), fingers, failure, info)


# ------------------------------------------------------------------------------------------
# grasp tests (SPEC 3, FINDINGS 9)
# ------------------------------------------------------------------------------------------
def _wrenches(P: Polygon, contacts: Sequence[tuple[int, ArrayLike]]) -> list[tuple[Fraction, ...]]:
    """Exact planar wrenches ``(n, det(x, n))`` of frictionless contacts, with the unnormalised
    inward normal ``perp(d)`` (a positive scale does not change positive spanning)."""
    out: list[tuple[Fraction, ...]] = []
    for e, x in contacts:
        e = _edge_arg(e, P.n)
        a, b = P.edge(e)
        dx, dy = (
            Fraction(float(b[0])) - Fraction(float(a[0])),
            Fraction(float(b[1])) - Fraction(float(a[1])),
        )
        nx, ny = -dy, dx
        pt = _real_array(x, "contact point")
        if pt.shape != (2,) or not np.all(np.isfinite(pt)):
            raise InvalidInputError(f"a contact point must be a finite (x, y), got {x!r}")
        px, py = (Fraction(float(c)) for c in pt)
        out.append((nx, ny, px * ny - py * nx))
    return out


def _cross3(u: Sequence[Fraction], v: Sequence[Fraction]) -> tuple[Fraction, Fraction, Fraction]:
    return (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])


def _dot3(u: Sequence[Fraction], v: Sequence[Fraction]) -> Fraction:
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]


def _full_rank(ws: list[tuple[Fraction, ...]]) -> bool:
    """Do the wrenches span R^3 (some three have a non-zero triple product)?"""
    return any(_dot3(u, _cross3(v, w)) != 0 for u, v, w in itertools.combinations(ws, 3))


def force_closure(P: Polygon | ArrayLike, contacts: Sequence[tuple[int, ArrayLike]]) -> bool:
    """Is the grasp by frictionless point contacts force closure (SPEC 3)? Exact.

    ``contacts`` are ``(edge, point)`` pairs; each finger pushes along its edge's inward
    normal. The grasp is force closure iff the wrenches ``(n, x × n)`` positively span R^3.
    Closed form (no LP): they do iff they have rank 3 and, for every pair whose cross product
    ``c`` is non-zero, some wrench lies strictly on each side of the plane ``c . w = 0`` (an
    extreme ray of the dual cone is such a ``c``). Evaluated in exact rationals. Three
    contacts are never force closure (FINDINGS 9); four can be.

    Examples
    --------
    >>> import fingertrack as ft
    >>> T = ft.Polygon([[0, 0], [6, 0], [2, 5]])
    >>> three = [(0, (2.5, 0)), (2, (0.9, 2.25)), (1, (3.848780487804878, 2.689024390243903))]
    >>> ft.protocols.force_closure(T, three)
    False
    >>> ft.protocols.force_closure(T, [(0, (2.0, 0)), (0, (3.0, 0))] + three[1:])
    True
    """
    P = as_polygon(P)
    ws = _wrenches(P, contacts)
    if len(ws) < 4 or not _full_rank(ws):
        return False
    for u, v in itertools.combinations(ws, 2):
        c = _cross3(u, v)
        if all(x == 0 for x in c):
            continue
        signs = {(_dot3(c, w) > 0) - (_dot3(c, w) < 0) for w in ws}
        if not (1 in signs and -1 in signs):
            return False
    return True


def equilibrium_grasp(
    P: Polygon | ArrayLike, contacts: Sequence[tuple[int, ArrayLike]], tol: float = 0.0
) -> bool:
    """The paper's "force closure" of three fingers, correctly named (SPEC 3): the three
    normal lines are concurrent and the inward normals positively span the plane.

    Exact (rational arithmetic on the input floats) with the default ``tol = 0``; contacts
    that were rounded to floats (a computed foot) are concurrent only up to rounding: pass
    ``tol`` to accept normal lines that pass within ``tol * diameter`` of a common point
    (measured as the distance from the third line to the meeting point of the first two).

    Examples
    --------
    >>> import fingertrack as ft
    >>> T = ft.Polygon([[0, 0], [6, 0], [2, 5]])
    >>> ft.protocols.equilibrium_grasp(T, [(0, (2.5, 0)), (2, (0.9, 2.25)), (1, (4, 2.5))])
    False
    >>> R = ft.Polygon([[0, 0], [4, 0], [0, 4]])
    >>> ft.protocols.equilibrium_grasp(R, [(0, (1, 0)), (1, (2, 2)), (2, (0, 1))])
    True
    """
    P = as_polygon(P)
    if len(contacts) != 3:
        raise InvalidInputError(f"an equilibrium grasp has three contacts, got {len(contacts)}")
    ws = _wrenches(P, contacts)
    n = [(w[0], w[1]) for w in ws]

    def det2(a: tuple[Fraction, Fraction], b: tuple[Fraction, Fraction]) -> Fraction:
        return a[0] * b[1] - a[1] * b[0]

    s = [det2(n[0], n[1]), det2(n[1], n[2]), det2(n[2], n[0])]
    if not (all(x > 0 for x in s) or all(x < 0 for x in s)):
        return False
    # concurrency of the three normal lines: the 3x3 determinant of (n, x × n) vanishes
    a, b, c = ws
    if _dot3(a, _cross3(b, c)) == 0:
        return True
    if tol <= 0:
        return False
    # distance of the third normal line from the meeting point of the first two
    f = [tuple(float(x) for x in w) for w in ws]
    den = f[0][0] * f[1][1] - f[0][1] * f[1][0]
    if den == 0:
        return False
    # lines: det(x, n) = tau  <=>  n_y x - n_x y = tau
    gx = (f[0][2] * (-f[1][0]) - f[1][2] * (-f[0][0])) / (
        f[0][1] * (-f[1][0]) - f[1][1] * (-f[0][0])
    )
    gy = (f[0][1] * f[1][2] - f[1][1] * f[0][2]) / (f[0][1] * (-f[1][0]) - f[1][1] * (-f[0][0]))
    nx, ny, tau = f[2]
    dist = abs(ny * gx - nx * gy - tau) / math.hypot(nx, ny)
    return dist <= tol * P.diameter


# ------------------------------------------------------------------------------------------
# Algorithm 3.1
# ------------------------------------------------------------------------------------------
def _clip(
    poly: list[tuple[Fraction, Fraction]], a: Fraction, b: Fraction, c: Fraction
) -> list[tuple[Fraction, Fraction]]:
    """Clips a convex polygon (exact) by the closed half-plane ``a x + b y + c >= 0``."""
    out: list[tuple[Fraction, Fraction]] = []
    m = len(poly)
    for idx in range(m):
        p, q = poly[idx], poly[(idx + 1) % m]
        fp = a * p[0] + b * p[1] + c
        fq = a * q[0] + b * q[1] + c
        if fp >= 0:
            out.append(p)
        if (fp > 0 and fq < 0) or (fp < 0 and fq > 0):
            t = fp / (fp - fq)
            out.append((p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])))
    dedup: list[tuple[Fraction, Fraction]] = []
    for p in out:
        if not dedup or dedup[-1] != p:
            dedup.append(p)
    if len(dedup) > 1 and dedup[0] == dedup[-1]:
        dedup.pop()
    return dedup


def _exact_region(P: Polygon, edges: Sequence[int]) -> list[tuple[Fraction, Fraction]]:
    poly = [(Fraction(float(x)), Fraction(float(y))) for x, y in P.vertices]
    for e in edges:
        a, b = P.edge(int(e))
        ax, ay = Fraction(float(a[0])), Fraction(float(a[1]))
        dx, dy = Fraction(float(b[0])) - ax, Fraction(float(b[1])) - ay
        L2 = dx * dx + dy * dy
        # 0 <= (x - a).d <= |d|^2
        poly = _clip(poly, dx, dy, -(ax * dx + ay * dy))
        if not poly:
            return []
        poly = _clip(poly, -dx, -dy, ax * dx + ay * dy + L2)
        if not poly:
            return []
    return poly


def shadow_region(P: Polygon | ArrayLike, edges: Sequence[int]) -> NDArray[np.float64] | None:
    """The common part of the shadows of ``edges`` on a convex polygon (SPEC 4:
    ``shadow(e) = {x in P : 0 <= (x - v_e).t_e <= |e|}``), as the vertices of a convex
    polygon (possibly degenerate: a segment or a point), or None when they share no point.
    Computed exactly (rational clipping); the vertices are returned rounded to float.

    Raises
    ------
    NotConvexError
        For a non-convex polygon.
    """
    P = as_polygon(P)
    if not P.is_convex:
        raise NotConvexError("shadow_region needs a convex polygon")
    region = _exact_region(P, edges)
    if not region:
        return None
    return np.array([[float(x), float(y)] for x, y in region])


def _positively_span3(P: Polygon, i: int, j: int, k: int) -> bool:
    def d(e: int) -> tuple[Fraction, Fraction]:
        a, b = P.edge(e)
        return Fraction(float(b[0])) - Fraction(float(a[0])), Fraction(float(b[1])) - Fraction(
            float(a[1])
        )

    di, dj, dk = d(i), d(j), d(k)

    def det2(a: tuple[Fraction, Fraction], b: tuple[Fraction, Fraction]) -> Fraction:
        return a[0] * b[1] - a[1] * b[0]

    s = [det2(di, dj), det2(dj, dk), det2(dk, di)]
    return all(x > 0 for x in s) or all(x < 0 for x in s)


def equilibrium_triples(P: Polygon | ArrayLike) -> list[tuple[int, int, int]]:
    """Algorithm 3.1's set ``V`` (SPEC 7, erratum 13): the triples ``i < j < k`` of edges
    whose inward normals positively span R^2 and whose three shadows share a point (an
    equilibrium grasp of three frictionless fingers exists on them). Exact; convex polygons;
    O(n^4) (a planning tool for small parts).

    Examples
    --------
    >>> import fingertrack as ft
    >>> ft.protocols.equilibrium_triples(ft.Polygon([[0, 0], [6, 0], [2, 5]]))
    [(0, 1, 2)]
    """
    P = as_polygon(P)
    if not P.is_convex:
        raise NotConvexError("equilibrium_triples needs a convex polygon")
    out = []
    for i, j, k in itertools.combinations(range(P.n), 3):
        if _positively_span3(P, i, j, k) and _exact_region(P, (i, j, k)):
            out.append((i, j, k))
    return out


def transition_graph(
    P: Polygon | ArrayLike, V: Sequence[tuple[int, int, int]] | None = None
) -> Any:
    """Algorithm 3.1's transition graph ``S`` as a ``networkx.Graph``: a node per triple of
    ``V``, an edge between two triples that share two edges and whose four shadows share a
    point (a grip centre there lets a fourth finger take over on the new edge while the
    shared two stay fixed: Nguyen-style independent contact regions), and a self-loop at
    every node (the paper's "edge from each vertex to itself": Lemma 2.11's cycles). Edge
    attributes: ``kept`` (the two shared edges), ``handoff`` (a common point, float).

    Examples
    --------
    >>> import fingertrack as ft
    >>> sq = ft.Polygon([[0, 0], [4, 0], [5, 3], [1, 4], [-1, 2]])
    >>> S = ft.protocols.transition_graph(sq)
    >>> all(S.has_edge(v, v) for v in S.nodes)
    True
    """
    import networkx as nx

    P = as_polygon(P)
    triples = list(equilibrium_triples(P) if V is None else V)
    S = nx.Graph()
    for v in triples:
        region = _exact_region(P, v)
        S.add_node(tuple(v), region=np.array([[float(x), float(y)] for x, y in region]))
        S.add_edge(tuple(v), tuple(v), kept=tuple(v), handoff=None)
    for u, w in itertools.combinations(triples, 2):
        shared = sorted(set(u) & set(w))
        if len(shared) != 2:
            continue
        union = sorted(set(u) | set(w))
        region = _exact_region(P, union)
        if region:
            h = np.mean([[float(x), float(y)] for x, y in region], axis=0)
            S.add_edge(tuple(u), tuple(w), kept=tuple(shared), handoff=h)
    return S


def _apex_roles(e: tuple[int, int, int]) -> list[tuple[tuple[int, int], int]]:
    """For the ordered triple (E0, E1, E2) with triangle vertices A, B, C: the fixed edges and
    the tracker of a step about A, B and C (Lemma 2.11's roles)."""
    e0, e1, e2 = e
    return [((e0, e2), e1), ((e0, e1), e2), ((e2, e1), e0)]


def _move_centre(
    run: _Runner,
    P: Polygon,
    e: tuple[int, int, int],
    T: NDArray[np.float64],
    finger: dict[int, int],
    q: NDArray[np.float64],
) -> bool:
    """Moves the grip centre from ``run.g`` to ``q`` with two exact steps on the triple ``e``:
    about apex X to the meet of circle(X, |X g|) and circle(Y, |Y q|), then about Y to ``q``.
    Tries the three apex pairs and both meeting points, smallest total rotation first; on
    success the steps are appended to ``run``."""
    roles = _apex_roles(e)
    g = run.g
    options = []
    for x, y in ((0, 1), (1, 2), (2, 0), (1, 0), (2, 1), (0, 2)):
        X, Y = T[x], T[y]
        r1 = float(_norm(g - X))
        r2 = float(_norm(q - Y))
        d = float(_norm(Y - X))
        if d == 0 or r1 + r2 < d or abs(r1 - r2) > d:
            continue
        a = (r1 * r1 - r2 * r2 + d * d) / (2 * d)
        h = math.sqrt(max(r1 * r1 - a * a, 0.0))
        u = (Y - X) / d
        for sgn in (1.0, -1.0):
            g1 = X + a * u + sgn * h * np.array([-u[1], u[0]])
            alpha = _signed_angle(g - X, g1 - X)
            beta = _signed_angle(g1 - Y, q - Y)
            options.append((abs(alpha) + abs(beta), x, y, alpha, beta))
    for _cost, x, y, alpha, beta in sorted(options):
        saved = (list(run.steps), run.pose, run.g.copy())
        ok = True
        for apex, psi in ((x, alpha), (y, beta)):
            (fa, fb), k = roles[apex]
            sense = "ccw" if psi >= 0 else "cw"
            if run.step(
                ((finger[fa], fa), (finger[fb], fb)), (finger[k], k), sense, "angle", abs(psi)
            ):
                ok = False
                break
        if ok and _norm(run.g - q) <= 1e-9 * max(P.diameter, 1e-300):
            return True
        run.steps, run.pose, run.g = saved
    return False


def polygon_rotation(
    P: Polygon | ArrayLike,
    target: float,
    *,
    start: tuple[int, int, int] | None = None,
    on_edge_tol: float = 1e-12,
) -> Plan:
    """Algorithm 3.1 with Theorem 3.1's construction: a plan turning a convex polygon by the
    signed angle ``target``, on the equilibrium triples ``V`` and the transition graph ``S``.

    On one triple of ``V`` the plan repeats Lemma 2.11's exact 3-cycle (the self-loops of
    ``S``): the grip centre starts at the centroid of the triple's common shadow region and
    returns there after every cycle, so the contacts on the part repeat. Its per-cycle
    rotation ``r(v)`` is the largest found by halving the first step's rotation from 0.9
    times its one-step limit until the cycle is valid.

    With ``start`` (the triple the hand holds at the beginning), the plan may first walk a
    path of ``S`` to a better triple: for each arc ``u -> w`` two exact steps move the grip
    centre to the arc's hand-off point (whose feet lie on all four edges), then a fourth
    finger is placed on the new edge and the finger on the dropped edge released (the
    ``handoff`` of the step); two more steps bring the centre to the centroid of the last
    triple. The last cycles' first rotation is tuned so that the total is exactly
    ``target`` (the moves' own rotation included).

    "Optimal" means: the plan minimises the estimated number of tracking steps
    ``2 hops + 2 [hops > 0] + 3 ceil(|target| / r(v))`` over the triples ``v`` reachable from
    ``start`` in ``S`` (over all of ``V`` when ``start`` is None, with no hop), using shortest
    paths of ``S``. The estimate ignores the few hundredths of a radian the moves themselves
    turn; it is not a claim about all finger tracking plans.

    Examples
    --------
    >>> import fingertrack as ft
    >>> H = ft.Polygon([[0.6, 0], [5.1, 0], [5.4, 0.75], [2.4, 4.5], [1.8, 4.5], [0.2, 0.5]])
    >>> plan = ft.protocols.polygon_rotation(H, 10.0)
    >>> round(plan.total_rotation, 12), plan.info["cycles"] * 3 == len(plan.steps)
    (10.0, True)
    """

    P = as_polygon(P)
    target = _real(target, "target")
    if not math.isfinite(target):
        raise InvalidInputError(f"target must be finite, got {target}")
    S = transition_graph(P)
    if S.number_of_nodes() == 0:
        raise InvalidGripError("the polygon has no equilibrium triple of edges")
    if start is not None:
        start = tuple(sorted(_edge_arg(e, P.n) for e in start))  # type: ignore[assignment]
        if start not in S:
            raise InvalidGripError(f"start triple {start} is not an equilibrium triple of V")
    rate: dict[Any, tuple[float, Plan]] = {}
    for v in S.nodes:
        try:
            plan = exact_cycle(P, edges=v, on_edge_tol=on_edge_tol)
        except InvalidGripError:
            continue
        r = plan.info["net_rotation_per_cycle"]
        if r > 0:
            rate[v] = (r, plan)
    if not rate:
        raise InvalidGripError("no equilibrium triple admits an exact cycle")

    def estimate(v: Any, hops: int) -> int:
        r = rate[v][0]
        n = max(1, math.ceil(abs(target) / r - 1e-12)) if target != 0 else 0
        return 2 * hops + (2 if hops else 0) + 3 * n

    # candidates: (triple, runner at the start of its cycles' approach, path, fingers)
    cands: list[tuple[Any, _Runner, list[Any], dict[int, int]]] = []
    if start is None:
        for v in sorted(rate, key=lambda v: (estimate(v, 0), -rate[v][0], v)):
            fv = {e: m for m, e in enumerate(sorted(v))}
            cands.append((v, _Runner(P, rate[v][1].info["g0"], on_edge_tol), [v], fv))
    else:
        # breadth-first over S, carrying the motion: an arc is usable when two exact steps
        # (or four, via the region's centroid) bring the grip centre to its hand-off point
        run0 = _Runner(P, S.nodes[start]["region"].mean(axis=0), on_edge_tol)
        f0 = {e: m for m, e in enumerate(sorted(start))}
        reached: dict[Any, tuple[_Runner, list[Any], dict[int, int], int]] = {
            start: (run0, [start], f0, 3)
        }
        frontier = [start]
        while frontier:
            nxt = []
            for u in frontier:
                ru, pu, fu, spare_u = reached[u]
                ue, uT = _triple_triangle(P, u)
                for w in sorted(S.neighbors(u)):
                    if w in reached:
                        continue
                    h = S.edges[u, w]["handoff"]
                    rw = ru.clone()
                    ok = _move_centre(rw, P, ue, uT, fu, h)
                    if not ok:
                        c = S.nodes[u]["region"].mean(axis=0)
                        rw = ru.clone()
                        ok = _move_centre(rw, P, ue, uT, fu, c) and _move_centre(
                            rw, P, ue, uT, fu, h
                        )
                    if not ok:
                        continue
                    (new_edge,) = set(w) - set(u)
                    (old_edge,) = set(u) - set(w)
                    fw = dict(fu)
                    released = fw.pop(old_edge)
                    fw[new_edge] = spare_u
                    rw.set_handoff(
                        {
                            "place": {
                                "finger": spare_u,
                                "edge": new_edge,
                                "point": _foot(P, new_edge, rw.g),
                            },
                            "release": released,
                        }
                    )
                    reached[w] = (rw, [*pu, w], fw, released)
                    nxt.append(w)
            frontier = nxt
        order = sorted(
            (v for v in rate if v in reached),
            key=lambda v: (estimate(v, len(reached[v][1]) - 1), -rate[v][0], v),
        )
        for v in order:
            rv, pv, fv, _spare = reached[v]
            g0v = rate[v][1].info["g0"]
            if len(pv) == 1:
                cands.append((v, _Runner(P, g0v, on_edge_tol), pv, fv))
                continue
            run = rv.clone()
            ve, vT = _triple_triangle(P, v)
            if _move_centre(run, P, ve, vT, fv, g0v):
                cands.append((v, run, pv, fv))
    last = f"no triple reachable from {start} admits an exact cycle"
    for best, run, path, finger in cands:
        plan_or_msg = _finish_rotation(P, target, best, rate[best], run, path, finger, S)
        if isinstance(plan_or_msg, Plan):
            return plan_or_msg
        last = plan_or_msg
    raise InvalidGripError(last)


def _finish_rotation(
    P: Polygon,
    target: float,
    best: Any,
    rated: tuple[float, Plan],
    run: _Runner,
    path: list[Any],
    finger: dict[int, int],
    S: Any,
) -> Plan | str:
    """Appends the exact cycles on ``best`` that complete the rotation to ``target``; a
    message instead of a plan when no tuning of the cycles works."""
    r, cyc = rated
    info_best = cyc.info
    edges = info_best["edges"]
    T = info_best["triangle"]
    g_best = info_best["g0"]
    alpha_hi = info_best["alpha"]
    moved = sum(s.rotation for s in run.steps)
    remaining = target - moved
    fingers = 4 if len(path) > 1 else 3
    info: dict[str, Any] = {
        "target": target,
        "path": path,
        "V": list(S.nodes),
        "rate_per_cycle": r,
        **{k: info_best[k] for k in ("edges", "triangle", "g0")},
    }
    if remaining == 0:
        info["cycles"] = 0
        return Plan("polygon_rotation", P, tuple(run.steps), fingers, None, info)

    def net(a: float) -> float:
        angs = _cycle_angles(T, g_best, a)
        return math.nan if angs is None else float(sum(angs))

    def tuned(want: float) -> float | None:
        # the first alpha (from 0 towards +-alpha_hi) where the net rotation crosses want
        side = alpha_hi if want > 0 else -alpha_hi
        grid = [side * k / 64 for k in range(65)]
        vals = [net(a) for a in grid]
        for k in range(64):
            lo_v, hi_v = vals[k] - want, vals[k + 1] - want
            if math.isnan(lo_v) or math.isnan(hi_v) or (lo_v > 0) == (hi_v > 0):
                continue
            lo, hi = grid[k], grid[k + 1]
            for _ in range(100):
                mid = 0.5 * (lo + hi)
                if (net(mid) - want > 0) == (hi_v > 0):
                    hi = mid
                else:
                    lo = mid
            return 0.5 * (lo + hi)
        return None

    # the validity of a cycle is not monotone in alpha: if the tuned cycle leaves an edge,
    # use one cycle more (a smaller alpha)
    n0 = max(1, math.ceil(abs(remaining) / r - 1e-12))
    last = f"the exact cycles on {best} cannot complete the target rotation"
    for N in range(n0, n0 + 40):
        alpha = tuned(remaining / N)
        if alpha is None:
            continue
        angs = _cycle_angles(T, g_best, alpha)
        if angs is None:
            continue
        trial = run.clone()
        fail = None
        for _ in range(N):
            for ((fa, fb), k), psi in zip(_apex_roles(edges), angs, strict=True):
                d = "ccw" if psi >= 0 else "cw"
                fail = trial.step(
                    ((finger[fa], fa), (finger[fb], fb)), (finger[k], k), d, "angle", abs(psi)
                )
                if fail is not None:
                    break
            if fail is not None:
                break
        if fail is None:
            info.update({"cycles": N, "alpha": angs[0], "beta": angs[1], "gamma": angs[2]})
            return Plan("polygon_rotation", P, tuple(trial.steps), fingers, None, info)
        last = f"the exact cycles on {best} fail: {fail.message}"
    return last
