"""Grips and one-step finger tracking (paper Section 2, SPEC 3 and 9).

A grip holds a polygon with two fixed frictionless fingers (world points that never move
during a step) and a tracking finger. Everything is computed by the Rust core from the
*reduced model*: in the object frame the grip centre turns about the apex of the two fixed
edges by the object's own rotation, and the three contacts are its feet on the edge lines.

Angles are radians, counter-clockwise positive; ``pose(phi)`` maps object points to the
world as ``x_world = rot(phi) x_obj + t``, and the object frame is the world frame at pose 0.

Examples
--------
TV1 of the shared test vectors: triangle A(0,0), B(6,0), C(2,5); fixed fingers P on AB
(edge 0) and Q on CA (edge 2); the tracker on BC (edge 1).

>>> import fingertrack as ft
>>> P = ft.Polygon([[0, 0], [6, 0], [2, 5]])
>>> g = ft.Grip(P, fixed=[(0, (2.5, 0)), (2, (0.9, 2.25))], tracker=1)
>>> g.centre
array([2.5 , 1.61])
>>> round(g.block_angle("cw"), 12), round(g.block_angle("ccw"), 12)
(0.572145723747, 0.618144225935)
>>> {k: round(v, 12) for k, v in g.limits().items()}
{'ccw': 0.998650603048, 'cw': 0.95265210086}
>>> g.limit("ccw").reason
LimitReason(role='fixed0', edge=0, end='start', vertex=0)
>>> g.sense((5.375304952445576, 0.7808688094430304))
-1
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fingertrack import _fingertrack
from fingertrack._checks import first_too_large, short_repr
from fingertrack.errors import InvalidInputError, InvalidInputTypeError
from fingertrack.geometry import Polygon, as_polygon

__all__ = [
    "DEFAULT_ANGLE_TOL",
    "DEFAULT_ON_EDGE_TOL",
    "BlockEvent",
    "Grip",
    "LimitReason",
    "OneStepLimit",
]

#: Default relative tolerance (a multiple of the edge length) within which a contact that is
#: not exactly on its edge is projected onto it (SPEC 7).
DEFAULT_ON_EDGE_TOL = 1e-12
#: Default relative tolerance within which a blocking event and a one-step limit count as
#: simultaneous (the block is then reached, the limiting contact at the end of its edge).
DEFAULT_ANGLE_TOL = 1e-12

_ROLES = ("fixed0", "fixed1", "tracker")

# the extension class; typed loosely here so that this module does not depend on the exact
# signature in the stubs (_fingertrack.pyi) of its optional arguments
_CoreGrip: Any = _fingertrack.Grip


@dataclass(frozen=True)
class LimitReason:
    """Why a one-step rotation must stop: the finger in ``role`` ("fixed0", "fixed1" or
    "tracker") would leave ``edge`` through its ``end`` ("start" = vertex ``edge``, "end" =
    vertex ``edge + 1``), the polygon vertex ``vertex``."""

    role: str
    edge: int
    end: str
    vertex: int

    def to_dict(self) -> dict[str, Any]:
        """The reason as a plain dict."""
        return {"role": self.role, "edge": self.edge, "end": self.end, "vertex": self.vertex}


@dataclass(frozen=True)
class OneStepLimit:
    """The largest rotation magnitude in one direction that keeps all three contacts on
    their closed edges, and its reason (None, with an infinite angle, only if no contact
    ever leaves, which cannot happen on a simple polygon)."""

    angle: float
    reason: LimitReason | None

    def to_dict(self) -> dict[str, Any]:
        """The limit as a plain dict."""
        return {
            "angle": self.angle,
            "reason": None if self.reason is None else self.reason.to_dict(),
        }


@dataclass(frozen=True)
class BlockEvent:
    """The robust termination of a step: after a rotation of magnitude ``angle`` the grip
    centre reaches the fixed contact of ``role`` ("fixed0" or "fixed1") on ``edge``."""

    angle: float
    role: str
    edge: int

    def to_dict(self) -> dict[str, Any]:
        """The event as a plain dict."""
        return {"angle": self.angle, "role": self.role, "edge": self.edge}


def _direction(d: str) -> str:
    if d not in ("ccw", "cw"):
        raise InvalidInputError(f'direction must be "ccw" or "cw", got {d!r}')
    return d


def _real_array(x: Any, what: str) -> NDArray[np.float64]:
    """``x`` as a float64 array; non-numeric data (None, strings, bytes, complex numbers,
    object or boolean arrays) is an :class:`InvalidInputTypeError` naming ``what``, a
    ragged sequence or a number beyond the float64 range (``10**400``) an
    :class:`InvalidInputError` (never numpy's own exceptions)."""
    if x is None or isinstance(x, (str, bytes, complex, np.complexfloating)):
        raise InvalidInputTypeError(f"{what} must hold real numbers, got {x!r}")
    if isinstance(x, np.ndarray):
        if x.dtype.kind not in "fiu":
            raise InvalidInputTypeError(
                f"{what} must hold real numbers, got an array of dtype {x.dtype}"
            )
    elif isinstance(x, (list, tuple)):
        for v in x:
            if isinstance(v, (list, tuple, np.ndarray)):
                continue  # nested: numpy decides (ragged or not)
            if not isinstance(v, (int, float, np.integer, np.floating)):
                raise InvalidInputTypeError(f"{what} must hold real numbers, got {v!r}")
    elif not isinstance(x, (int, float, np.integer, np.floating)) and not (
        hasattr(x, "__len__") or hasattr(x, "__array__")
    ):
        raise InvalidInputTypeError(f"{what} must hold real numbers, got {x!r}")
    try:
        return np.asarray(x, dtype=np.float64)
    except OverflowError:
        raise InvalidInputError(
            f"{what} holds a number too large for float64: {short_repr(first_too_large(x))}"
        ) from None
    except TypeError as e:
        raise InvalidInputTypeError(f"{what} must hold real numbers: {e}") from None
    except ValueError as e:
        if "could not convert" in str(e):
            raise InvalidInputTypeError(f"{what} must hold real numbers: {e}") from None
        raise InvalidInputError(f"{what} is a ragged nested sequence") from None


def _real(x: Any, what: str) -> float:
    """``x`` as a Python float (a real scalar), with typed errors as :func:`_real_array`."""
    a = _real_array(x, what)
    if a.shape != ():
        raise InvalidInputError(f"{what} must be a number, got shape {a.shape}")
    return float(a)


def _angles(phi: ArrayLike) -> tuple[NDArray[np.float64], bool]:
    a = _real_array(phi, "rotation angle")
    if a.ndim > 1:
        raise InvalidInputError(f"rotation angles must be a scalar or 1-d, got shape {a.shape}")
    return np.ascontiguousarray(a.reshape(-1)), a.ndim == 0


def _point(p: ArrayLike, what: str) -> tuple[float, float]:
    a = _real_array(p, what)
    if a.shape != (2,):
        raise InvalidInputError(f"{what} must be a point (x, y), got shape {a.shape}")
    return float(a[0]), float(a[1])


class Grip:
    """A grip: two fixed contacts and a tracker edge on a polygon (SPEC 3, 9).

    Parameters
    ----------
    polygon : Polygon or array_like (n, 2)
        The object; edge indices refer to its canonical counter-clockwise order.
    fixed : [(i, p_i), (j, p_j)]
        The fixed fingers' edges and world points at pose 0 (on the closed edges; the grip
        centre may sit exactly on one of them, as at the start of a robust step).
    tracker : int
        The tracking finger's edge; it sits at the foot of the grip centre.
    on_edge_tol : float
        A contact within ``on_edge_tol * |edge|`` of its edge is projected onto it; farther
        is an error. The same tolerance decides whether the grip centre sits on a contact.
    angle_tol : float
        A blocking event later than the one-step limit by at most ``angle_tol`` (relative)
        is still reached (events that f64 cannot order, as in a cycle whose tracker runs
        exactly from vertex to vertex).

    Raises
    ------
    InvalidGripError
        Tracker edge equal to a fixed edge, parallel fixed edges, inward normals that do not
        positively span the plane, a contact off its edge, the tracker's foot off its edge at
        pose 0, or ``rho = 0``.

    Examples
    --------
    >>> import fingertrack as ft
    >>> P = ft.Polygon([[0, 0], [6, 0], [2, 5]])
    >>> g = ft.Grip(P, fixed=[(0, (2.5, 0)), (2, (0.9, 2.25))], tracker=1)
    >>> c, r = g.circle
    >>> round(r, 12)
    1.486783440855
    >>> phi, t = g.pose(0.3)
    >>> [round(float(x), 12) for x in t]
    [0.672867672446, -0.565198261746]
    >>> g.contacts([0.0, 0.1]).shape
    (2, 3, 2)
    """

    __slots__ = ("_core", "_polygon")

    def __init__(
        self,
        polygon: Polygon | ArrayLike,
        fixed: Any,
        tracker: int,
        on_edge_tol: float = DEFAULT_ON_EDGE_TOL,
        angle_tol: float = DEFAULT_ANGLE_TOL,
    ) -> None:
        P = as_polygon(polygon)
        try:
            pairs = list(fixed)
        except TypeError:
            raise InvalidInputError("fixed must be a list of two (edge, point) pairs") from None
        if len(pairs) != 2:
            raise InvalidInputError(
                f"fixed must list exactly two (edge, point) contacts, got {len(pairs)}"
            )
        spec = []
        for m, pair in enumerate(pairs):
            try:
                e, p = pair
            except (TypeError, ValueError):
                raise InvalidInputError(
                    f"fixed[{m}] must be an (edge, point) pair, got {pair!r}"
                ) from None
            spec.append((_edge_index(e, P.n, f"fixed[{m}] edge"), _point(p, f"fixed[{m}] point")))
        k = _edge_index(tracker, P.n, "tracker edge")
        self._polygon = P
        self._core = _CoreGrip(
            P._core, spec, k, _real(on_edge_tol, "on_edge_tol"), _real(angle_tol, "angle_tol")
        )

    @classmethod
    def from_centre(
        cls,
        polygon: Polygon | ArrayLike,
        centre: ArrayLike,
        fixed_edges: tuple[int, int],
        tracker: int,
        on_edge_tol: float = DEFAULT_ON_EDGE_TOL,
        angle_tol: float = DEFAULT_ANGLE_TOL,
    ) -> Grip:
        """The grip with grip centre ``centre`` (pose 0) on the given edges: the fixed
        contacts are the centre's feet on ``fixed_edges`` and the tracker sits at its foot
        on ``tracker``. This is how a protocol carries a grip from one step to the next (the
        reduced model's state is the grip centre); unlike two given contacts, it stays
        well-conditioned when the fixed edges are nearly parallel.

        Raises
        ------
        InvalidGripError
            As the constructor; a foot off its edge by more than ``on_edge_tol``.

        Examples
        --------
        >>> import fingertrack as ft
        >>> T = ft.Polygon([[0, 0], [6, 0], [2, 5]])
        >>> g = ft.Grip.from_centre(T, (2.491020284850828, 0.0), (0, 2), 1)
        >>> round(g.block_angle("ccw"), 12)   # the apex angle A (TV3)
        1.190289949683
        """
        P = as_polygon(polygon)
        try:
            i, j = fixed_edges
        except (TypeError, ValueError):
            raise InvalidInputError(
                f"fixed_edges must be two edge indices, got {fixed_edges!r}"
            ) from None
        self = cls.__new__(cls)
        self._polygon = P
        self._core = _CoreGrip.from_centre(
            P._core,
            _point(centre, "centre"),
            (_edge_index(i, P.n, "first fixed edge"), _edge_index(j, P.n, "second fixed edge")),
            _edge_index(tracker, P.n, "tracker edge"),
            _real(on_edge_tol, "on_edge_tol"),
            _real(angle_tol, "angle_tol"),
        )
        return self

    # -- the grip ---------------------------------------------------------------------------
    @property
    def polygon(self) -> Polygon:
        """The gripped polygon."""
        return self._polygon

    @property
    def edges(self) -> tuple[int, int, int]:
        """``(i, j, k)``: the fixed edges, then the tracker's edge."""
        i, j, k = self._core.edges()
        return int(i), int(j), int(k)

    @property
    def tracker(self) -> int:
        """The tracker's edge."""
        return self.edges[2]

    @property
    def fixed(self) -> tuple[tuple[int, NDArray[np.float64]], tuple[int, NDArray[np.float64]]]:
        """The validated fixed contacts ``((i, p_i), (j, p_j))`` (points projected onto their
        edges when they were within the tolerance)."""
        pts = self._core.fixed_points()
        i, j, _ = self.edges
        return (i, pts[0]), (j, pts[1])

    @property
    def centre(self) -> NDArray[np.float64]:
        """The grip centre ``G`` at pose 0: where the inward normals at the fixed contacts
        meet."""
        return np.array(self._core.centre())

    @property
    def apex(self) -> NDArray[np.float64]:
        """The apex ``V`` where the fixed edges' lines meet (the vertex ``A`` of Prop 2.1)."""
        return np.array(self._core.apex())

    @property
    def rho(self) -> float:
        """``|VG|``, constant during a step (``2r``)."""
        return float(self._core.rho())

    @property
    def apex_angle(self) -> float:
        """The angle at the apex between the rays carrying the fixed contacts."""
        return float(self._core.apex_angle())

    @property
    def circle(self) -> tuple[NDArray[np.float64], float]:
        """Prop 2.1's circle through ``V``, the fixed contacts and ``G`` (``VG`` a diameter):
        ``(centre, radius)``."""
        c, r = self._core.circle()
        return np.array(c), float(r)

    @property
    def pusher_circle(self) -> tuple[NDArray[np.float64], float]:
        """Prop 2.6's circle ``(D, h)`` on which the tracker's world point moves; its angle
        about ``D`` advances by exactly the object's rotation (Cor 2.7)."""
        d, h = self._core.pusher_circle()
        return np.array(d), float(h)

    # -- kinematics -------------------------------------------------------------------------
    @overload
    def pose(self, phi: float) -> tuple[float, NDArray[np.float64]]: ...
    @overload
    def pose(self, phi: ArrayLike) -> tuple[Any, NDArray[np.float64]]: ...
    def pose(self, phi: ArrayLike) -> tuple[Any, NDArray[np.float64]]:
        """The object pose ``(phi, t)`` at the signed rotation ``phi`` (a float, or an array
        of angles giving ``(phi (N,), t (N, 2))``)."""
        a, scalar = _angles(phi)
        t = self._core.translations(a)
        if scalar:
            return float(a[0]), t[0]
        return a.copy(), t

    def contacts(self, phi: ArrayLike, frame: str = "world") -> NDArray[np.float64]:
        """The contacts at rotation ``phi``: ``(3, 2)`` (or ``(N, 3, 2)`` for an array of
        angles), rows fixed, fixed, tracker. ``frame="world"`` (default) gives world points
        (the fixed rows never move); ``frame="object"`` the points on the object's edges."""
        if frame not in ("world", "object"):
            raise InvalidInputError(f'frame must be "world" or "object", got {frame!r}')
        a, scalar = _angles(phi)
        c = self._core.contacts(a, frame)
        return c[0] if scalar else c

    def icr(self, phi: ArrayLike) -> NDArray[np.float64]:
        """The instantaneous centre of rotation (Props 2.3, 2.5) in world coordinates: the
        world grip centre, which moves on Prop 2.1's circle at twice the object's rate."""
        a, scalar = _angles(phi)
        c = self._core.icr(a)
        return c[0] if scalar else c

    def grip_centre_object(self, phi: ArrayLike) -> NDArray[np.float64]:
        """The object-frame grip centre ``g(phi) = V + rot(phi)(G - V)``."""
        a, scalar = _angles(phi)
        c = self._core.g_object(a)
        return c[0] if scalar else c

    def foot_parameters(self, phi: ArrayLike) -> NDArray[np.float64]:
        """Edge parameters of the three contacts (0 at an edge's start vertex, 1 at its end):
        the configuration is valid while all lie in ``[0, 1]``."""
        a, scalar = _angles(phi)
        c = self._core.foot_parameters(a)
        return c[0] if scalar else c

    def prop24_translation(self, phi: ArrayLike) -> NDArray[np.float64]:
        """Prop 2.4's corrected closed form of the translation (an independent check of
        :meth:`pose`): ``t = A_w - rot(phi) V`` with
        ``A_w = V + sin(phi)/det(q1,q2) rot(phi)(|q2|^2 q1 - |q1|^2 q2)``."""
        a, scalar = _angles(phi)
        c = self._core.prop24_translations(a)
        return c[0] if scalar else c

    def prop24_u(self, phi: ArrayLike) -> NDArray[np.float64]:
        """Prop 2.4's ``u(R)``, corrected (the translation block of ``S = T^-1`` in the
        apex frame): ``-det(Rq2,q2)/det(q1,q2) q1 + det(Rq1,q1)/det(q1,q2) q2``."""
        a, scalar = _angles(phi)
        c = self._core.prop24_u(a)
        return c[0] if scalar else c

    @property
    def prop25_c(self) -> NDArray[np.float64]:
        """Prop 2.5's ``c = G - A``, the solution of ``c . q_i = |q_i|^2``."""
        return np.array(self._core.prop25_c())

    def sense(self, x: ArrayLike, edge: int | None = None) -> int:
        """Prop 2.8: the sense of rotation of a push at the boundary point ``x`` (pose 0)
        along its edge's inward normal: +1 counter-clockwise, -1 clockwise, 0 none (the push
        passes through the grip centre). Exact. ``edge`` is needed when ``x`` is a vertex."""
        e = None if edge is None else _edge_index(edge, self._polygon.n, "edge")
        return int(self._core.sense(_point(x, "x"), e))

    def limit(self, direction: str) -> OneStepLimit:
        """The exact one-step limit in ``direction`` with its reason."""
        angle, reason = self._core.limit(_direction(direction))
        r = (
            None
            if reason is None
            else LimitReason(reason[0], int(reason[1]), reason[2], int(reason[3]))
        )
        return OneStepLimit(float(angle), r)

    def limits(self) -> dict[str, float]:
        """The largest rotation magnitudes ``{"ccw": ..., "cw": ...}`` keeping all three
        contacts on their closed edges (see :meth:`limit` for the reasons)."""
        return {d: self.limit(d).angle for d in ("ccw", "cw")}

    def block_event(self, direction: str) -> BlockEvent | None:
        """The robust termination event in ``direction`` (see :meth:`block_angle`)."""
        ev = self._core.block_angle(_direction(direction))
        return None if ev is None else BlockEvent(float(ev[0]), ev[1], int(ev[2]))

    def block_candidate(self, direction: str) -> BlockEvent | None:
        """The first event of :meth:`block_event` ignoring the ends of the edges (when the
        grip centre would reach a fixed contact if the edges were whole lines)."""
        ev = self._core.block_candidate(_direction(direction))
        return None if ev is None else BlockEvent(float(ev[0]), ev[1], int(ev[2]))

    def block_angle(self, direction: str) -> float | None:
        """The robust termination angle (SPEC 3 "blocking"): the first rotation magnitude
        in ``direction`` at which the grip centre reaches a fixed contact other than one it
        sits on at pose 0, or None if a contact leaves its edge first."""
        ev = self.block_event(direction)
        return None if ev is None else ev.angle

    def sits_on(self, role: str) -> bool:
        """Does the grip centre sit on the fixed contact ``role`` ("fixed0"/"fixed1") at
        pose 0 (exactly, or within ``on_edge_tol`` of the edge length)?"""
        if role not in _ROLES:
            raise InvalidInputError(f"role must be one of {_ROLES}, got {role!r}")
        return bool(self._core.sits_on(role))

    def __repr__(self) -> str:
        i, j, k = self.edges
        c = self.centre
        return f"Grip(fixed edges ({i}, {j}), tracker {k}, centre ({c[0]:.12g}, {c[1]:.12g}))"


def _edge_index(e: Any, n: int, what: str) -> int:
    if e is None or isinstance(e, (str, bytes, complex)):
        raise InvalidInputTypeError(f"{what} must be an integer, got {e!r}")
    try:
        k = int(e)
    except (TypeError, ValueError, OverflowError):
        raise InvalidInputTypeError(f"{what} must be an integer, got {e!r}") from None
    if k != e or not 0 <= k < n:
        from fingertrack.errors import InvalidGripError

        raise InvalidGripError(f"{what} {e!r} is out of range (the polygon has {n} edges)")
    return k
