"""Replay of plans and certified robust cycles as sampled trajectories (SPEC 9).

:func:`replay` turns a :class:`fingertrack.protocols.Plan` or a certified
:class:`fingertrack.RobustCycle` into a :class:`Trajectory`: the object's pose and the three
world contacts sampled along every step from the grip kinematics of the core.

Examples
--------
>>> import fingertrack as ft
>>> T = ft.Polygon([[0, 0], [6, 0], [2, 5]])
>>> plan = ft.protocols.robust_triangle(T)
>>> traj = ft.replay(T, plan, samples_per_step=5)
>>> traj.phi.shape, traj.contacts.shape, traj.contact_edges[0].tolist(), traj.step.tolist()[:6]
((15,), (15, 3, 2), [0, 2, 1], [0, 0, 0, 0, 0, 1])
>>> round(float(traj.phi[-1]), 12)   # pi: one lap of the robust 3-cycle
3.14159265359
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fingertrack._checks import short_repr
from fingertrack.analysis import find_robust_cycles
from fingertrack.errors import (
    FingertrackError,
    InternalError,
    InvalidInputError,
    InvalidInputTypeError,
)
from fingertrack.geometry import Polygon, as_polygon
from fingertrack.grip import DEFAULT_ON_EDGE_TOL, Grip
from fingertrack.protocols import Plan, _compose, _count, _cycle_parts, _rot, robust

__all__ = ["Trajectory", "replay"]


@dataclass(frozen=True, eq=False)
class Trajectory:
    """A sampled finger tracking motion (SPEC 9).

    Attributes
    ----------
    phi : (N,) float array
        Object rotation at each sample.
    t : (N, 2) float array
        Object translation (``x_world = rot(phi) x_obj + t``).
    contacts : (N, 3, 2) float array
        World contact points, rows in role order: fixed, fixed, tracker (for a cycle: fixed on
        ``E_k``, fixed on ``E_{k+1}``, tracker on ``E_{k+2}``).
    contact_edges : (N, 3) int array
        The edge of each contact.
    step : (N,) int array
        Step number, contiguous from 0 over all laps; each step's samples include its start
        and its end pose, so boundary poses appear twice.
    grip_centre : (N, 2) float array
        World grip centre (the instantaneous centre of rotation).
    """

    phi: NDArray[np.float64]
    t: NDArray[np.float64]
    contacts: NDArray[np.float64]
    contact_edges: NDArray[np.int64]
    step: NDArray[np.int64]
    grip_centre: NDArray[np.float64]

    def __len__(self) -> int:
        return int(self.phi.shape[0])

    def object_contacts(self) -> NDArray[np.float64]:
        """The contacts in the object frame, ``(N, 3, 2)``."""
        d = self.contacts - self.t[:, None, :]
        c, s = np.cos(self.phi)[:, None], np.sin(self.phi)[:, None]
        return np.stack([c * d[..., 0] + s * d[..., 1], -s * d[..., 0] + c * d[..., 1]], axis=-1)

    def to_dict(self) -> dict[str, Any]:
        """The trajectory as plain lists."""
        return {
            "phi": self.phi.tolist(),
            "t": self.t.tolist(),
            "contacts": self.contacts.tolist(),
            "contact_edges": self.contact_edges.tolist(),
            "step": self.step.tolist(),
            "grip_centre": self.grip_centre.tolist(),
        }


#: Largest ``samples_per_step`` :func:`replay` accepts.
MAX_SAMPLES_PER_STEP = 10**6
#: Largest number of samples one :func:`replay` produces (``laps * steps * samples_per_step``;
#: about 120 bytes each, so 8 GB of arrays).
MAX_SAMPLES = 2**26


def _is_cycle(obj: Any) -> bool:
    return all(hasattr(obj, a) for a in ("edges", "direction", "grip_centres")) and not isinstance(
        obj, Plan
    )


def _is_certificate_of(P: Polygon, cycle: Any) -> bool:
    """Is `cycle` one of the certified cycles of `P` (same edges, direction and grip
    centres)? Asked only when a cycle does not replay: a certificate of another polygon is
    the caller's mistake, a certificate of this one that does not replay is a bug."""
    edges, direction, _ = _cycle_parts(P, cycle)
    try:
        mine = find_robust_cycles(P, max_length=len(edges))
    except FingertrackError:
        return False
    g = np.asarray(cycle.grip_centres, dtype=np.float64)
    return any(
        list(c.edges) == edges
        and c.direction == direction
        and c.grip_centres.shape == g.shape
        and bool(np.allclose(c.grip_centres, g, rtol=1e-9, atol=1e-9 * P.diameter))
        for c in mine
    )


def _plan_of_cycle(P: Polygon, cycle: Any, laps: int, on_edge_tol: float) -> Plan:
    plan = robust(P, cycle, laps=laps, on_edge_tol=on_edge_tol)
    if plan.failure is not None and on_edge_tol != DEFAULT_ON_EDGE_TOL:
        # a huge tolerance puts the grip centre "on" both fixed contacts, so no step blocks:
        # the caller's tolerance is at fault if the default replays the cycle
        if robust(P, cycle, laps=laps, on_edge_tol=DEFAULT_ON_EDGE_TOL).failure is None:
            raise InvalidInputError(
                f"the certified cycle does not replay with on_edge_tol = {on_edge_tol!r} "
                f"(the default {DEFAULT_ON_EDGE_TOL} replays it): {plan.failure.message}"
            )
    if plan.failure is not None:
        if not _is_certificate_of(P, cycle):
            raise InvalidInputError(
                f"the cycle on edges {list(cycle.edges)} ({cycle.direction}) is not a"
                f" certificate of this polygon (find_robust_cycles(P) does not give it), and it"
                f" does not replay on it: {plan.failure.message}"
            )
        raise InternalError(
            "the certified cycle does not replay (this is a bug; please report it with the "
            f"polygon): {plan.failure.message}"
        )
    return plan


def replay(
    P: Polygon | ArrayLike,
    cycle: Any = None,
    laps: int = 1,
    samples_per_step: int = 64,
    *,
    on_edge_tol: float = 1e-12,
    plan_or_cycle: Any = None,
) -> Trajectory:
    """Sample a plan or a certified robust cycle from the grip kinematics (SPEC 9).

    Parameters
    ----------
    P : Polygon
        The polygon the plan or cycle is for.
    cycle : RobustCycle or Plan
        A certified cycle (anything with the ``RobustCycle`` attributes ``edges``,
        ``direction`` and ``grip_centres``): it is run with the robust termination only,
        starting with the grip centre at ``grip_centres[0]``, for ``laps`` laps. Or a
        :class:`~fingertrack.protocols.Plan`, sampled as it is.
    laps : int
        Laps of a cycle; for a plan, repetitions of the whole plan, allowed only when the plan
        returns the object-frame configuration to its start (a cycle).
    samples_per_step : int
        Samples per step (at least 2, at most :data:`MAX_SAMPLES_PER_STEP`), both ends
        included; the whole trajectory has at most :data:`MAX_SAMPLES` samples.
    on_edge_tol : float
        As for :class:`~fingertrack.Grip`.
    plan_or_cycle : RobustCycle or Plan, optional
        The former name of `cycle` (keyword only); give one of the two.

    Raises
    ------
    InternalError
        A certificate of `P` that does not replay (a bug).
    InvalidInputError
        ``laps > 1`` for a plan that is not periodic; bad ``laps`` or ``samples_per_step``
        (:data:`fingertrack.protocols.MAX_COUNT` laps at most); a cycle that is not a
        certificate of `P` (another polygon's, say) and does not replay on it.
    InvalidInputTypeError
        `cycle` and `plan_or_cycle` both given, or neither a cycle nor a plan.

    Examples
    --------
    >>> import fingertrack as ft
    >>> T = ft.Polygon([[0, 0], [6, 0], [2, 5]])
    >>> traj = ft.replay(T, cycle=ft.find_robust_cycle(T), samples_per_step=4)
    >>> len(traj), traj.step.tolist()[::4]
    (12, [0, 1, 2])
    """
    if plan_or_cycle is not None:
        if cycle is not None:
            raise InvalidInputTypeError(
                "replay got both cycle and plan_or_cycle (the former name of cycle): give one"
            )
        cycle = plan_or_cycle
    P = as_polygon(P)
    laps = _count(laps, "laps", 0)
    k = _count(samples_per_step, "samples_per_step", 2, MAX_SAMPLES_PER_STEP)
    if _is_cycle(cycle):
        n_steps = laps * len(_cycle_parts(P, cycle)[0])
        _check_samples(n_steps, k)
        plan = _plan_of_cycle(P, cycle, laps, on_edge_tol)
        repeats = 1
    elif isinstance(cycle, Plan):
        plan = cycle
        repeats = laps
        _check_samples(repeats * len(plan.steps), k)
        if laps > 1 and plan.steps:
            # every contact is a foot of the grip centre: the configuration repeats iff the
            # grip centre returns (to rounding: 1e-9 of the diameter)
            first, last = plan.steps[0], plan.steps[-1]
            scale = max(P.diameter, 1e-300)
            gap = float(np.linalg.norm(first.grip_centre_start - last.grip_centre_end))
            if gap > 1e-9 * scale:
                raise InvalidInputError(
                    "laps > 1 needs a plan that returns the grip centre to its start"
                )
    else:
        raise InvalidInputTypeError(
            f"replay needs a Plan or a RobustCycle, got {short_repr(cycle)}"
            f" ({type(cycle).__name__})"
        )
    phis, ts, cs, es, ss, gs = [], [], [], [], [], []
    lap_pose: tuple[float, NDArray[np.float64]] = (0.0, np.zeros(2))
    net = plan.steps[-1].end_pose if plan.steps else (0.0, np.zeros(2))
    index = 0
    for _ in range(repeats):
        for s in plan.steps:
            e0, e1, e2 = s.edges
            grip = Grip.from_centre(P, s.grip_centre_start, (e0, e1), e2, on_edge_tol=on_edge_tol)
            psi = np.linspace(0.0, s.rotation, k)
            _, tg = grip.pose(psi)
            start = _compose(lap_pose, s.start_pose)
            phi = start[0] + psi
            t = _rot(start[0], tg) + start[1]
            c = _rot(start[0], grip.contacts(psi)) + start[1]
            g = _rot(start[0], grip.icr(psi)) + start[1]
            phis.append(phi)
            ts.append(t)
            cs.append(c)
            gs.append(g)
            es.append(np.tile(np.array([e0, e1, e2], dtype=np.int64), (k, 1)))
            ss.append(np.full(k, index, dtype=np.int64))
            index += 1
        lap_pose = _compose(lap_pose, net)
    if not phis:
        empty = np.zeros((0,))
        return Trajectory(
            empty,
            np.zeros((0, 2)),
            np.zeros((0, 3, 2)),
            np.zeros((0, 3), dtype=np.int64),
            np.zeros((0,), dtype=np.int64),
            np.zeros((0, 2)),
        )
    return Trajectory(
        np.concatenate(phis),
        np.concatenate(ts),
        np.concatenate(cs),
        np.concatenate(es),
        np.concatenate(ss),
        np.concatenate(gs),
    )


def _check_samples(steps: int, k: int) -> None:
    if steps * k > MAX_SAMPLES:
        raise InvalidInputError(
            f"the trajectory would have {steps} steps x {k} samples = {steps * k} samples,"
            f" more than MAX_SAMPLES = {MAX_SAMPLES}: use fewer laps or samples_per_step"
        )
