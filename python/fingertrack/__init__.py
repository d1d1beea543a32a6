"""fingertrack: finger tracking (Rus 1992) as exact computational geometry.

Can a polygonal part held by frictionless point fingers be rotated robustly forever by
finger tracking, and how? fingertrack answers with exact predicates in a Rust core and
gives the answer back as numpy arrays, networkx graphs and small dataclasses.

Examples
--------
>>> import fingertrack as ft
>>> P = ft.Polygon([[0, 0], [6, 0], [2, 5]])
>>> P.n, P.is_convex, P.area
(3, True, 15.0)
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as _version

from fingertrack import errors, io, plot, protocols
from fingertrack._fingertrack import __version__ as _core_version
from fingertrack.analysis import (
    Analysis,
    BatchResult,
    RobustCycle,
    analyze,
    analyze_batch,
    find_robust_cycle,
    find_robust_cycles,
    step_graph,
)
from fingertrack.errors import (
    FingertrackError,
    InternalError,
    InvalidGripError,
    InvalidInputError,
    InvalidInputTypeError,
    InvalidPolygonError,
    NotConvexError,
)
from fingertrack.geometry import (
    ExtendedShadowPolygon,
    NormalExit,
    Polygon,
    Shadow,
    arc_over_long_edge,
    edge_shadows,
    extended_shadow_polygon,
    pizza_slice,
    random_convex_polygon,
)
from fingertrack.graph import PairTable, pairing_graph, pairing_table
from fingertrack.grip import Grip
from fingertrack.replay import Trajectory, replay

try:
    __version__: str = _version("fingertrack")
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    __version__ = _core_version

__all__ = [
    "Analysis",
    "BatchResult",
    "ExtendedShadowPolygon",
    "FingertrackError",
    "Grip",
    "InternalError",
    "InvalidGripError",
    "InvalidInputError",
    "InvalidInputTypeError",
    "InvalidPolygonError",
    "NormalExit",
    "NotConvexError",
    "PairTable",
    "Polygon",
    "RobustCycle",
    "Shadow",
    "Trajectory",
    "__version__",
    "analyze",
    "analyze_batch",
    "arc_over_long_edge",
    "edge_shadows",
    "errors",
    "extended_shadow_polygon",
    "find_robust_cycle",
    "find_robust_cycles",
    "io",
    "pairing_graph",
    "pairing_table",
    "pizza_slice",
    "plot",
    "protocols",
    "random_convex_polygon",
    "replay",
    "step_graph",
]
