"""Step graphs, robust cycles and the verdict (SPEC 6; Defs 3.5, 3.6, Theorem 3.7).

The search and every decision run in the Rust core, exactly (sums of square roots are
compared with a filtered exact sign). This module gives the results back as a
:class:`networkx.DiGraph` (:func:`step_graph`), frozen dataclasses (:class:`RobustCycle`,
:class:`ScheduleStep`, :class:`Contact`) and :class:`Analysis`.

Verdicts and reason codes
-------------------------
``"rotatable"`` (reason ``cycle_found``) only with a certificate; ``"not_rotatable"`` only
with a proof: ``no_strict_pairs``, ``acyclic_step_graph`` or ``empty_fixed_point``;
``"unknown"`` otherwise: ``search_bound`` (no feasible closed walk up to ``max_length``, no
proof for longer ones), ``budget_exhausted`` (the search's expansion budget ran out) or
``exact_budget_exhausted`` (an exact comparison ran out of work).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

import networkx as nx
import numpy as np
from numpy.typing import ArrayLike, NDArray

from fingertrack import _fingertrack
from fingertrack._checks import short_repr
from fingertrack.errors import InvalidInputError, InvalidInputTypeError, InvalidPolygonError
from fingertrack.geometry import Polygon, as_coordinates, as_polygon

__all__ = [
    "REASONS",
    "VERDICT_CODES",
    "Analysis",
    "BatchResult",
    "Contact",
    "RobustCycle",
    "ScheduleStep",
    "analyze",
    "analyze_batch",
    "find_robust_cycle",
    "find_robust_cycles",
    "step_graph",
]

Verdict = Literal["rotatable", "not_rotatable", "unknown"]

#: The reason codes of :attr:`Analysis.reason` and the verdict each supports.
REASONS: dict[str, str] = {
    "cycle_found": "rotatable",
    "no_strict_pairs": "not_rotatable",
    "acyclic_step_graph": "not_rotatable",
    "empty_fixed_point": "not_rotatable",
    "search_bound": "unknown",
    "budget_exhausted": "unknown",
    "exact_budget_exhausted": "unknown",
}


def _readonly(a: NDArray[Any]) -> NDArray[Any]:
    a.flags.writeable = False
    return a


def _check_int(name: str, value: object) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise InvalidInputTypeError(f"{name} must be an int, got {type(value).__name__}")
    return int(value)


def _check_search(max_length: int, budget: int | None) -> tuple[int, int | None]:
    max_length = _check_int("max_length", max_length)
    if not 1 <= max_length <= 64:
        raise InvalidInputError(f"max_length must lie in [1, 64], got {short_repr(max_length)}")
    if budget is None:
        return max_length, None
    budget = _check_int("budget", budget)
    if not 0 <= budget <= MAX_BUDGET:
        raise InvalidInputError(
            f"budget must be a non-negative number of expansions, got {short_repr(budget)}"
            " (at most 2**64 - 1, which is unbounded in practice)"
        )
    return max_length, budget


#: Largest expansion budget of the cycle search (the core counts expansions in 64 bits;
#: a search this long never ends in practice, so this is "unbounded").
MAX_BUDGET = 2**64 - 1


#: Largest number of worker threads :func:`analyze_batch` accepts.
MAX_WORKERS = 4096


def _check_workers(workers: object) -> int:
    w = _check_int("workers", workers)
    if w < 1:
        raise InvalidInputError(f"workers must be at least 1, got {w}")
    if w > MAX_WORKERS:
        raise InvalidInputError(f"workers must be at most {MAX_WORKERS}, got {short_repr(w)}")
    return w


@dataclass(frozen=True)
class Contact:
    """A finger in contact: its number, its edge and its point (the polygon's own frame)."""

    finger: int
    edge: int
    point: tuple[float, float]

    def to_dict(self) -> dict[str, Any]:
        """As a JSON-friendly dict."""
        return {"finger": self.finger, "edge": self.edge, "point": list(self.point)}


@dataclass(frozen=True)
class ScheduleStep:
    """One step of a cycle's finger schedule (SPEC 6 "Certificate").

    Attributes
    ----------
    step : int
        Step index ``k`` in the lap.
    fixed : tuple of Contact
        The fixed fingers on ``E_k`` (at the blocked grip centre ``F_k``) and on ``E_{k+1}``.
    tracker : Contact
        The tracker on ``E_{k+2}`` at the start of the step.
    place : Contact
        The finger placed on ``E_{k+3}`` for the next step's tracker (for ``m = 3`` the finger
        released, which already sits there).
    release : int
        The finger released at the end of the step (the one on ``E_k``).
    """

    step: int
    fixed: tuple[Contact, Contact]
    tracker: Contact
    place: Contact
    release: int

    def to_dict(self) -> dict[str, Any]:
        """As a JSON-friendly dict."""
        return {
            "step": self.step,
            "fixed": [c.to_dict() for c in self.fixed],
            "tracker": self.tracker.to_dict(),
            "place": self.place.to_dict(),
            "release": self.release,
        }


def _contact(t: tuple[int, int, tuple[float, float]]) -> Contact:
    return Contact(int(t[0]), int(t[1]), (float(t[2][0]), float(t[2][1])))


#: Columns of :attr:`RobustCycle.margins`.
MARGIN_COLUMNS = ("fixed_lower", "fixed_upper", "tracker_lower", "tracker_upper")


@dataclass(frozen=True, eq=False)
class RobustCycle:
    """A certified robust cycle (SPEC 6): a feasible closed walk ``E_0 .. E_{m-1}`` of the
    step graph and everything needed to run it.

    Step ``k`` has fixed fingers on ``E_k`` and ``E_{k+1}`` and the tracker on ``E_{k+2}``;
    the grip centre starts at the blocked position ``F_k`` on ``E_k`` and turns about the
    apex ``V_k = line(E_k) ∩ line(E_{k+1})`` by ``theta_k`` until it lands at ``F_{k+1}``.

    Attributes
    ----------
    edges : tuple of int
        ``E_0 .. E_{m-1}`` (canonical edge indices), the smallest first.
    direction : {"ccw", "cw"}
        Sense of the object's rotation ("ccw": the cycle runs clockwise along the boundary).
    apexes : numpy.ndarray, shape (m, 2)
        ``V_k``.
    step_angles : numpy.ndarray, shape (m,)
        ``theta_k``, the rotation of each step (positive).
    apex_distances : numpy.ndarray, shape (m,)
        ``rho_k = |V_k F_k|``, the grip centre's distance from the apex during step ``k``.
    landing_distances : numpy.ndarray, shape (m,)
        ``x_k = |V_{k-1} F_k|`` (TV4: 3.509, 2.491, 2.894).
    grip_centres : numpy.ndarray, shape (m, 2)
        ``F_k``, the blocked grip centres, in the polygon's own frame.
    rotation_per_lap : float
        ``sum theta_k`` (``m pi - 2 pi w`` for convex polygons; ``pi`` for a 3-cycle).
    slack : float
        The smallest margin of every condition divided by the polygon's diameter (exactly 0
        for an exact tie, which is still feasible).
    min_margin : float
        The smallest margin, a length.
    margins : numpy.ndarray, shape (m, 4)
        Per step, the margins of :data:`MARGIN_COLUMNS` (``inf`` where a side is unbounded).
    schedule : tuple of ScheduleStep
        The finger schedule of one lap.
    fingers : int
        Fingers needed: 3 for ``m = 3``, 4 otherwise.
    lap_map : {"reflection", "identity"}
        How a lap acts on the landing distance: ``x -> 2 x* - x`` (odd ``m``) or ``x -> x``
        (even ``m`` with alternating sum 0: a one-parameter family).
    free_range : tuple of float or None
        For ``lap_map == "identity"``: the feasible range of ``x_0`` (the certificate starts
        at its midpoint).
    """

    edges: tuple[int, ...]
    direction: str
    apexes: NDArray[np.float64]
    step_angles: NDArray[np.float64]
    apex_distances: NDArray[np.float64]
    landing_distances: NDArray[np.float64]
    grip_centres: NDArray[np.float64]
    rotation_per_lap: float
    slack: float
    min_margin: float
    margins: NDArray[np.float64] = field(repr=False)
    schedule: tuple[ScheduleStep, ...] = field(repr=False)
    fingers: int
    lap_map: str
    free_range: tuple[float, float] | None

    @classmethod
    def _from_core(cls, d: dict[str, Any]) -> RobustCycle:
        arrays = {
            k: _readonly(d[k])
            for k in (
                "apexes",
                "step_angles",
                "apex_distances",
                "landing_distances",
                "grip_centres",
                "margins",
            )
        }
        schedule = tuple(
            ScheduleStep(
                int(s["step"]),
                (_contact(s["fixed"][0]), _contact(s["fixed"][1])),
                _contact(s["tracker"]),
                _contact(s["place"]),
                int(s["release"]),
            )
            for s in d["schedule"]
        )
        free = d["free_range"]
        return cls(
            edges=tuple(int(e) for e in d["edges"]),
            direction=str(d["direction"]),
            rotation_per_lap=float(d["rotation_per_lap"]),
            slack=float(d["slack"]),
            min_margin=float(d["min_margin"]),
            schedule=schedule,
            fingers=int(d["fingers"]),
            lap_map=str(d["lap_map"]),
            free_range=None if free is None else (float(free[0]), float(free[1])),
            **arrays,
        )

    def __len__(self) -> int:
        return len(self.edges)

    def to_dict(self) -> dict[str, Any]:
        """The certificate as a JSON-friendly dict (lists and floats; ``inf`` margins as None).

        Examples
        --------
        >>> import json, fingertrack as ft
        >>> c = ft.find_robust_cycle([[0, 0], [6, 0], [2, 5]])
        >>> d = json.loads(json.dumps(c.to_dict()))
        >>> d["edges"], d["direction"], d["fingers"], len(d["schedule"])
        ([0, 2, 1], 'ccw', 3, 3)
        """

        def finite(x: float) -> float | None:
            return float(x) if np.isfinite(x) else None

        return {
            "edges": list(self.edges),
            "direction": self.direction,
            "apexes": self.apexes.tolist(),
            "step_angles": self.step_angles.tolist(),
            "apex_distances": self.apex_distances.tolist(),
            "landing_distances": self.landing_distances.tolist(),
            "grip_centres": self.grip_centres.tolist(),
            "rotation_per_lap": self.rotation_per_lap,
            "slack": self.slack,
            "min_margin": self.min_margin,
            "margins": [
                dict(zip(MARGIN_COLUMNS, map(finite, row), strict=True))
                for row in self.margins.tolist()
            ],
            "schedule": [s.to_dict() for s in self.schedule],
            "fingers": self.fingers,
            "lap_map": self.lap_map,
            "free_range": None if self.free_range is None else list(self.free_range),
        }


def _search(
    polygon: Polygon | ArrayLike, max_length: int, budget: int | None
) -> tuple[Polygon, dict[str, Any]]:
    max_length, budget = _check_search(max_length, budget)
    P = as_polygon(polygon)
    return P, _fingertrack.search_cycles(P, max_length, budget)


def find_robust_cycles(
    polygon: Polygon | ArrayLike, max_length: int = 9, *, budget: int | None = None
) -> list[RobustCycle]:
    """Every feasible closed walk of the step graph of length at most `max_length` (SPEC 6).

    Each walk appears once per (edge sequence up to rotation, direction), rotated so that
    its smallest edge comes first; a power of a shorter walk (a 3-cycle run twice) is a
    closed walk of its own, listed when its root is (docs/conventions.md). Sorted by length,
    then by decreasing slack, ccw before cw, then by edges. Feasibility is decided exactly.

    Parameters
    ----------
    polygon : Polygon or array_like
        The part.
    max_length : int, default 9
        Longest walk searched, at most 64.
    budget : int, optional
        Bound on the search's expansions, at most :data:`MAX_BUDGET` (``2**64 - 1``,
        unbounded in practice); the core's default when None. The list may be incomplete
        when it is exhausted (:func:`analyze` says so).

    Returns
    -------
    list of RobustCycle

    Raises
    ------
    InvalidInputError
        For `max_length` outside ``[1, 64]`` or a `budget` outside ``[0, 2**64 - 1]``.

    Examples
    --------
    >>> import fingertrack as ft
    >>> T = [[0, 0], [6, 0], [2, 5]]
    >>> [(c.edges, c.direction) for c in ft.find_robust_cycles(T, max_length=6)]
    [((0, 2, 1), 'ccw'), ((0, 1, 2), 'cw'),
     ((0, 2, 1, 0, 2, 1), 'ccw'), ((0, 1, 2, 0, 1, 2), 'cw')]
    >>> ft.find_robust_cycles(T, max_length=6)[2].lap_map  # the 3-cycle run twice
    'identity'
    """
    _, s = _search(polygon, max_length, budget)
    return [RobustCycle._from_core(c) for c in s["cycles"]]


def find_robust_cycle(
    polygon: Polygon | ArrayLike, max_length: int = 9, *, budget: int | None = None
) -> RobustCycle | None:
    """The first of :func:`find_robust_cycles` (shortest, then most slack, ccw first), or None.

    None for every obtuse or right triangle (Theorem 2.14).

    Examples
    --------
    >>> import fingertrack as ft
    >>> c = ft.find_robust_cycle([[12, 0], [102, 0], [108, 15], [48, 90], [36, 90], [4, 10]])
    >>> c.edges, c.direction, round(c.rotation_per_lap, 12)
    ((0, 4, 2), 'ccw', 3.14159265359)
    >>> (c.landing_distances / 20).round(3).tolist()        # TV4 (scaled by 20)
    [3.509, 2.491, 2.894]
    >>> ft.find_robust_cycle([[0, 0], [10, 0], [-2, 3]]) is None     # obtuse
    True
    """
    cycles = find_robust_cycles(polygon, max_length, budget=budget)
    return cycles[0] if cycles else None


#: The verdict of :func:`analyze` with its certificate or proof: a class of the extension
#: (built by the core's answer with no Python code per call; its fields are read from that
#: answer when accessed, the certificate, the cost dict and the graphs on first access).
#: Attributes: ``verdict``, ``reason``, ``reason_text``, ``cycle`` (:class:`RobustCycle` or
#: None), ``n_pairs``, ``n_nodes``, ``n_arcs``, ``cost``, ``polygon``, ``max_length``,
#: ``graph``, ``step_graph``; ``to_dict()``.
Analysis = _fingertrack.Analysis

_core_analyze = _fingertrack.analyze


def analyze(
    polygon: Polygon | ArrayLike, max_length: int = 9, budget: int | None = None
) -> Analysis:
    """Can `polygon` be rotated endlessly by robust finger tracking? (SPEC 6 "Verdict")

    Parameters
    ----------
    polygon : Polygon or array_like
        The part (a :class:`Polygon` is used as it is, not validated again).
    max_length : int, default 9
        Longest closed walk of the step graph searched (at most 64).
    budget : int, optional
        Bound on the search's expansions, at most :data:`MAX_BUDGET` (``2**64 - 1``,
        unbounded in practice); the core's default, 2,000,000, when None.

    Returns
    -------
    Analysis
        ``rotatable`` with a certificate, ``not_rotatable`` with a proof, or ``unknown``
        naming the bound or budget that stopped the search.

    Raises
    ------
    InvalidInputError
        For `max_length` outside ``[1, 64]`` or a `budget` outside ``[0, 2**64 - 1]``.

    Examples
    --------
    >>> import fingertrack as ft
    >>> a = ft.analyze([[0, 0], [6, 0], [2, 5]])
    >>> a.verdict, a.reason, a.cycle.edges
    ('rotatable', 'cycle_found', (0, 2, 1))
    >>> ft.analyze([[0, 0], [1, 0], [1, 1], [0, 1]]).reason       # a square
    'no_strict_pairs'
    >>> ft.analyze([[0, 0], [10, 0], [-2, 3]]).verdict              # obtuse
    'not_rotatable'
    """
    # the extension checks the options (plain ints in range directly, anything else with
    # _check_search), converts the polygon (as Polygon(polygon) does) and builds the Analysis
    return _core_analyze(polygon, max_length, budget)


def step_graph(polygon: Polygon | ArrayLike) -> nx.DiGraph:
    """The step graph (SPEC 6; Defs 3.5, 3.6) as a :class:`networkx.DiGraph`.

    A node ``(i, j)`` for each ordered strict pair: the grip centre turns about the apex
    ``V_ij`` from ``e_i`` to ``e_j``. Node attributes: ``"sense"`` (+1: the object turns
    ccw, -1: cw), ``"direction"`` ("ccw"/"cw"), ``"apex"`` ``(x, y)``, ``"theta"``,
    ``"rho_interval"`` ``(lo, hi)`` and ``"rho_lower_open"`` (the lower end 0 is excluded).
    An arc ``(i, j) -> (j, k)`` (same sense, ``k != i``, compatible) stands for step
    ``(i, j)`` with the tracker on ``e_k``: attributes ``"tracker"`` (= k) and
    ``"landing_range"`` ``(lo, hi)``, the compatible apex distances from ``V_ij`` on ``e_j``.
    Compatibility and sense are decided exactly.

    Examples
    --------
    >>> import fingertrack as ft
    >>> G = ft.step_graph([[0, 0], [6, 0], [2, 5]])
    >>> G.number_of_nodes(), G.number_of_edges()
    (6, 6)
    >>> G.nodes[0, 2]["direction"], G.edges[(0, 2), (2, 1)]["tracker"]
    ('ccw', 1)
    """
    P = as_polygon(polygon)
    c = _fingertrack.step_graph_columns(P)
    G = nx.DiGraph(polygon=P)
    nodes = list(zip(c["i"].tolist(), c["j"].tolist(), strict=True))
    sense = c["sense"].tolist()
    theta = c["theta"].tolist()
    apex = c["apex"].tolist()
    rho = c["rho_interval"].tolist()
    lower_open = c["rho_lower_open"].tolist()
    G.add_nodes_from(
        (
            node,
            {
                "sense": sense[k],
                "direction": "ccw" if sense[k] > 0 else "cw",
                "apex": tuple(apex[k]),
                "theta": theta[k],
                "rho_interval": tuple(rho[k]),
                "rho_lower_open": lower_open[k],
            },
        )
        for k, node in enumerate(nodes)
    )
    landing = c["arc_landing_range"].tolist()
    G.add_edges_from(
        (nodes[a], nodes[b], {"tracker": t, "landing_range": tuple(landing[k])})
        for k, (a, b, t) in enumerate(
            zip(
                c["arc_from"].tolist(), c["arc_to"].tolist(), c["arc_tracker"].tolist(), strict=True
            )
        )
    )
    return G


#: Verdict codes of :attr:`BatchResult.verdict` (SPEC 9); 255 marks an error row.
VERDICT_CODES: dict[int, str] = {0: "not_rotatable", 1: "rotatable", 2: "unknown", 255: "error"}


@dataclass(frozen=True, eq=False)
class BatchResult:
    """The result of :func:`analyze_batch`: numpy columns, one row per ring.

    Attributes
    ----------
    n : numpy.ndarray of int64
        Vertices of each validated polygon (-1 for an error row).
    convex : numpy.ndarray of bool
        Exact convexity (False for an error row).
    seconds : numpy.ndarray of float64
        Time spent on each ring (validation and analysis).
    verdict : numpy.ndarray of uint8
        0 not_rotatable, 1 rotatable, 2 unknown, 255 error (:data:`VERDICT_CODES`).
    cycle_offsets, cycle_edges : numpy.ndarray of int64
        The certified cycles in CSR layout: row ``r``'s cycle is
        ``cycle_edges[cycle_offsets[r]:cycle_offsets[r + 1]]`` (empty without one).
    rotation_per_lap, slack : numpy.ndarray of float64
        Of each row's certificate (NaN without one).
    n_pairs : numpy.ndarray of int64
        Strict pairs (-1 for an error row).
    error_code : numpy.ndarray of uint8
        0, or the ``code`` of the row's error class (:mod:`fingertrack.errors`).
    errors : list of (int, str, str)
        ``(row, class name, message)`` of every error row.
    """

    n: NDArray[np.int64]
    convex: NDArray[np.bool_]
    seconds: NDArray[np.float64]
    verdict: NDArray[np.uint8]
    cycle_offsets: NDArray[np.int64]
    cycle_edges: NDArray[np.int64]
    rotation_per_lap: NDArray[np.float64]
    slack: NDArray[np.float64]
    n_pairs: NDArray[np.int64]
    error_code: NDArray[np.uint8]
    errors: list[tuple[int, str, str]]

    def __len__(self) -> int:
        return int(self.verdict.shape[0])

    def cycle(self, row: int) -> tuple[int, ...]:
        """The certified cycle's edges of `row` (empty without one)."""
        lo, hi = int(self.cycle_offsets[row]), int(self.cycle_offsets[row + 1])
        return tuple(self.cycle_edges[lo:hi].tolist())

    def verdicts(self) -> list[str]:
        """The verdicts as strings (``"error"`` for error rows)."""
        return [VERDICT_CODES[v] for v in self.verdict.tolist()]

    def to_list(self) -> list[dict[str, Any]]:
        """One JSON-friendly dict per row."""
        messages = {row: (cls, msg) for row, cls, msg in self.errors}
        out = []
        for r, verdict in enumerate(self.verdicts()):
            rot, slack = float(self.rotation_per_lap[r]), float(self.slack[r])
            err = messages.get(r)
            out.append(
                {
                    "n": None if err else int(self.n[r]),
                    "convex": None if err else bool(self.convex[r]),
                    "verdict": verdict,
                    "cycle": list(self.cycle(r)) or None,
                    "rotation_per_lap": None if np.isnan(rot) else rot,
                    "slack": None if np.isnan(slack) else slack,
                    "n_pairs": None if err else int(self.n_pairs[r]),
                    "seconds": float(self.seconds[r]),
                    "error_code": int(self.error_code[r]),
                    "error": None if err is None else f"{err[0]}: {err[1]}",
                }
            )
        return out


def analyze_batch(
    coords: ArrayLike,
    offsets: ArrayLike | None = None,
    workers: int | None = None,
    *,
    max_length: int = 9,
    budget: int | None = None,
) -> BatchResult:
    """Analyse many rings at once, in parallel, without a Python object per ring (SPEC 9).

    Row ``r`` is the ring ``coords[offsets[r]:offsets[r + 1]]``; its verdict equals
    ``analyze(ring)``. A bad ring gives an error row (its class and message in
    :attr:`BatchResult.errors`), never a failed batch.

    Parameters
    ----------
    coords : array_like, shape (N, 2)
        All rings' vertices, one after the other. Without `offsets`, a sequence of rings.
    offsets : array_like of int, shape (M + 1,), optional
        Ring boundaries, non-decreasing, ``offsets[-1] <= N``.
    workers : int, optional
        Threads, from 1 to :data:`MAX_WORKERS` (all cores when None; 1 runs in the calling
        thread).
    max_length, budget
        As for :func:`analyze`.

    Returns
    -------
    BatchResult

    Raises
    ------
    InvalidInputError
        For malformed `coords` or `offsets`, or bad options (`workers` below 1, say).
    InvalidInputTypeError
        For a `workers` that is not an int (a bool or a float, say).

    Examples
    --------
    >>> import fingertrack as ft
    >>> rings = [[[0, 0], [6, 0], [2, 5]], [[0, 0], [1, 0], [1, 1], [0, 1]], [[0, 0], [1, 1]]]
    >>> b = ft.analyze_batch(rings)
    >>> b.verdicts(), b.cycle(0), b.error_code.tolist()
    (['rotatable', 'not_rotatable', 'error'], (0, 2, 1), [0, 0, 1])
    >>> b.errors
    [(2, 'TooFewVerticesError', 'polygon needs at least 3 vertices, got 2')]
    """
    max_length, budget = _check_search(max_length, budget)
    if workers is not None:
        workers = _check_workers(workers)
    if offsets is None:
        if isinstance(coords, np.ndarray):
            raise InvalidInputError("offsets are needed with a flat (N, 2) coords array")
        rings = []
        # rings whose coordinates cannot be float64 at all (an int beyond its range): an
        # error row each (the engine gets an empty ring there, and its error is replaced)
        failed: dict[int, InvalidPolygonError] = {}
        for k, r in enumerate(coords):  # type: ignore[arg-type]
            try:
                ring = as_coordinates(r, "ring")
            except InvalidPolygonError as e:
                failed[k] = e
                ring = np.zeros((0, 2))
            if ring.size and (ring.ndim != 2 or ring.shape[1] != 2):
                raise InvalidInputError(f"ring {k} must have shape (n, 2), got shape {ring.shape}")
            rings.append(ring.reshape(-1, 2))
        sizes = [len(r) for r in rings]
        flat = np.concatenate(rings) if rings else np.zeros((0, 2))
        off = np.concatenate(([0], np.cumsum(sizes))).astype(np.int64)
    else:
        failed = {}
        flat = as_coordinates(coords, "coords")
        off = _offsets(offsets)
    d = _fingertrack.analyze_batch(flat, off, max_length, budget, workers)
    errs = [(int(r), str(c), str(m)) for r, c, m in d.pop("errors")]
    if failed:
        errs = [row for row in errs if row[0] not in failed]
        errs += [(k, type(exc).__name__, str(exc)) for k, exc in failed.items()]
        errs.sort()
        for k, exc in failed.items():
            d["error_code"][k] = exc.code
    return BatchResult(**{k: _readonly(v) for k, v in d.items()}, errors=errs)


def _offsets(offsets: ArrayLike) -> NDArray[Any]:
    """The ring offsets as a numpy array (the extension checks dtype, shape and values)."""
    if isinstance(offsets, np.ndarray):
        return offsets
    try:
        return np.asarray(offsets)
    except (TypeError, ValueError, OverflowError):
        raise InvalidInputError(
            f"offsets must be a one-dimensional sequence of integers, got {short_repr(offsets)}"
        ) from None
