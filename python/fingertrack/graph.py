"""Pairing graphs (SPEC 5; Defs 3.3, 3.4, 3.6, Prop 3.2) as networkx graphs or numpy columns.

The pairs are computed in the Rust core (which pairs exist is decided exactly); the metric
quantities are float64. :func:`pairing_table` gives them as numpy columns (no Python object
per pair); :func:`pairing_graph` builds a :class:`networkx.Graph` from them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

import networkx as nx
import numpy as np
from numpy.typing import ArrayLike, NDArray

from fingertrack import _fingertrack
from fingertrack._checks import short_repr
from fingertrack.errors import InvalidInputError, InvalidInputTypeError
from fingertrack.geometry import Polygon, _gc_paused, as_polygon

__all__ = ["PairTable", "pairing_graph", "pairing_table"]

Rule = Literal["strict", "literal"]
Method = Literal["auto", "binary_search", "all_pairs"]


@dataclass(frozen=True, eq=False)
class PairTable:
    """The pairs of a pairing graph as numpy columns, one row per pair ``i < j``, sorted.

    Attributes
    ----------
    i, j : numpy.ndarray of int64
        The two edges of each pair (canonical indices, ``i < j``).
    adjacent, parallel, strict : numpy.ndarray of bool
        Whether the edges share a vertex; are (exactly) parallel; form a strict pair.
    apex : numpy.ndarray, shape (k, 2)
        ``V = line_i ∩ line_j`` (NaN for parallel edges; the shared vertex for adjacent ones).
    theta : numpy.ndarray, shape (k,)
        Wedge angle in ``(0, pi)`` (NaN for parallel edges).
    range_i, range_j : numpy.ndarray, shape (k, 2)
        ``(a, b)``: apex distances of the near and far ends of each edge along its ray.
    rho_interval : numpy.ndarray, shape (k, 2)
        Prop 3.2 (corrected), strict pairs only (NaN otherwise): grip-centre apex distances
        ``[max(a_i, a_j) / cos theta, min(b_i, b_j)]``.
    length_interval : numpy.ndarray, shape (k, 2)
        Strict pairs only: the perpendicular lengths ``rho sin theta`` of that interval.
    rule, method : str
        The options the table was computed with.
    restricted : bool
        Def 3.6's restricted graph (no pairs of parallel edges).
    """

    i: NDArray[np.int64]
    j: NDArray[np.int64]
    adjacent: NDArray[np.bool_]
    parallel: NDArray[np.bool_]
    strict: NDArray[np.bool_]
    apex: NDArray[np.float64]
    theta: NDArray[np.float64]
    range_i: NDArray[np.float64]
    range_j: NDArray[np.float64]
    rho_interval: NDArray[np.float64]
    length_interval: NDArray[np.float64]
    rule: str
    method: str
    restricted: bool

    def __len__(self) -> int:
        return int(self.i.shape[0])

    def pairs(self) -> list[tuple[int, int]]:
        """The pairs ``(i, j)`` as a list of tuples."""
        return list(zip(self.i.tolist(), self.j.tolist(), strict=True))


def _check_options(rule: str, method: str) -> None:
    if rule not in ("strict", "literal"):
        raise InvalidInputError(f'rule must be "strict" or "literal", got {rule!r}')
    if method not in ("auto", "binary_search", "all_pairs"):
        raise InvalidInputError(
            f'method must be "auto", "binary_search" or "all_pairs", got {method!r}'
        )


def _min_theta(x: Any) -> float:
    """``min_theta`` as a float; a non-number is an InvalidInputTypeError (the core checks
    the value)."""
    if isinstance(x, (str, bytes)) or x is None:
        raise InvalidInputTypeError(f"min_theta must be a number, got {x!r}")
    try:
        return float(x)
    except (TypeError, ValueError):
        raise InvalidInputTypeError(f"min_theta must be a number, got {x!r}") from None
    except OverflowError:
        raise InvalidInputError(
            f"min_theta must be a finite angle >= 0, got {short_repr(x)}"
        ) from None


def pairing_table(
    polygon: Polygon | ArrayLike,
    rule: Rule = "strict",
    method: Method = "auto",
    restricted: bool = False,
    *,
    min_theta: float = 0.0,
) -> PairTable:
    """The pairing graph of `polygon` as numpy columns (see :func:`pairing_graph`).

    Parameters
    ----------
    polygon : Polygon or array_like
        The polygon (validated if it is not a :class:`~fingertrack.Polygon`).
    rule : {"strict", "literal"}, default "strict"
        The strict rule of SPEC 5, or the literal rule of the paper's Def 3.3 (orthogonal
        projection; includes adjacent and facing parallel edges).
    method : {"auto", "binary_search", "all_pairs"}, default "auto"
        How the pairs are listed; every method gives the same pairs. ``binary_search`` is
        the convex O(n log n + k) method, ``all_pairs`` works on any simple polygon, and
        ``auto`` picks the first for convex polygons.
    restricted : bool, default False
        Def 3.6's restricted graph: no pairs of parallel (or collinear) edges.
    min_theta : float, default 0.0
        Pairs with a wedge angle below `min_theta` (radians) are not strict (a user filter
        for nearly parallel facing edges with a far apex; 0 keeps the exact answer).

    Returns
    -------
    PairTable

    Raises
    ------
    NotConvexError
        For ``method="binary_search"`` on a non-convex polygon.
    InvalidInputError
        For an unknown `rule` or `method`, or a negative or non-finite `min_theta`.

    Examples
    --------
    >>> import fingertrack as ft
    >>> hexagon = [[12, 0], [102, 0], [108, 15], [48, 90], [36, 90], [4, 10]]  # TV4 x 20
    >>> t = ft.pairing_table(hexagon)
    >>> t.pairs()
    [(0, 2), (0, 4), (2, 4)]
    >>> t.rho_interval[1].round(6).tolist()
    [32.310989, 96.932967]
    >>> len(ft.pairing_table(hexagon, rule="literal"))
    12
    >>> len(ft.pairing_table(hexagon, rule="literal", restricted=True))  # no parallel pairs
    9
    """
    _check_options(rule, method)
    P = as_polygon(polygon)
    cols = _fingertrack.pairing_columns(P, rule, method, bool(restricted), _min_theta(min_theta))
    for a in cols.values():
        a.flags.writeable = False
    return PairTable(**cols, rule=rule, method=method, restricted=bool(restricted))


def _pair(row: list[float]) -> tuple[float, float] | None:
    lo, hi = row
    return None if math.isnan(lo) else (lo, hi)


def pairing_graph(
    polygon: Polygon | ArrayLike,
    rule: Rule = "strict",
    method: Method = "auto",
    restricted: bool = False,
    *,
    min_theta: float = 0.0,
) -> nx.Graph:
    """The pairing graph of `polygon` (SPEC 5) as a :class:`networkx.Graph`.

    Nodes are the canonical edges ``0..n-1`` with attribute ``"length"``; each pair is a
    graph edge with attributes

    - ``"apex"``: ``(x, y)`` of ``V = line_i ∩ line_j``, or None for parallel edges;
    - ``"theta"``: the wedge angle, or None for parallel edges;
    - ``"rho_interval"``: ``(lo, hi)``, Prop 3.2's interval of grip-centre apex distances
      (strict pairs only, else None); ``"length_interval"`` likewise in perpendicular length;
    - ``"ranges"``: ``{i: (a_i, b_i), j: (a_j, b_j)}``, the apex distances of each edge's ends
      (None for parallel edges);
    - ``"adjacent"``, ``"parallel"``, ``"strict"``: booleans.

    ``G.graph`` holds ``"polygon"``, ``"rule"``, ``"method"``, ``"restricted"`` and
    ``"min_theta"``. Parameters, errors: as :func:`pairing_table`.

    Returns
    -------
    networkx.Graph

    Examples
    --------
    >>> import fingertrack as ft
    >>> G = ft.pairing_graph([[12, 0], [102, 0], [108, 15], [48, 90], [36, 90], [4, 10]])
    >>> sorted(G.edges)
    [(0, 2), (0, 4), (2, 4)]
    >>> e = G.edges[0, 4]
    >>> e["apex"], round(e["theta"], 12), e["strict"], e["adjacent"]
    ((0.0, 0.0), 1.190289949683, True, False)
    >>> [round(x, 9) for x in e["rho_interval"]]
    [32.310988843, 96.932966528]
    >>> G.nodes[0]["length"]
    90.0
    """
    P = as_polygon(polygon)
    t = pairing_table(P, rule, method, restricted, min_theta=min_theta)
    G = nx.Graph(
        polygon=P,
        rule=rule,
        method=method,
        restricted=bool(restricted),
        min_theta=_min_theta(min_theta),
    )
    with _gc_paused():
        G.add_nodes_from(
            (k, {"length": length}) for k, length in enumerate(P.edge_lengths.tolist())
        )
        i_list, j_list = t.i.tolist(), t.j.tolist()
        adjacent, parallel, strict = t.adjacent.tolist(), t.parallel.tolist(), t.strict.tolist()
        theta, apex = t.theta.tolist(), t.apex.tolist()
        rho, length = t.rho_interval.tolist(), t.length_interval.tolist()
        range_i, range_j = t.range_i.tolist(), t.range_j.tolist()
        edges: list[tuple[int, int, dict[str, Any]]] = []
        for k, (i, j) in enumerate(zip(i_list, j_list, strict=True)):
            par = parallel[k]
            attrs: dict[str, Any] = {
                "apex": None if par else tuple(apex[k]),
                "theta": None if par else theta[k],
                "rho_interval": _pair(rho[k]),
                "length_interval": _pair(length[k]),
                "ranges": None if par else {i: _pair(range_i[k]), j: _pair(range_j[k])},
                "adjacent": adjacent[k],
                "parallel": par,
                "strict": strict[k],
            }
            edges.append((i, j, attrs))
        G.add_edges_from(edges)
    return G
