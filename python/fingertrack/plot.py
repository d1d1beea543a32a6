"""Figures and animations of finger tracking (SPEC 9, 10).

:func:`draw` draws a polygon with its edge numbers, shadows (Def 3.2), the extra vertices of
the extended shadow polygon (Def 3.1), the strict pairing graph (pairs as chords between
edge midpoints, coloured by the width of Prop 3.2's interval) and the certified robust cycle
(apexes, blocked grip centres, the grip centre's path, a grip circle and the fingers).
:func:`animate` replays a robust rotation (the part turning between fixed fingers, the
tracker moving, the grip centre and its circle, a step counter and the accumulated angle).
:func:`draw_file` and :func:`draw_demo` write figures; :func:`animate` writes ``.gif``,
``.html`` and ``.mp4``.

matplotlib is imported only inside these functions: ``import fingertrack`` does not import
it. Functions that write files draw on a bare :class:`matplotlib.figure.Figure` (the Agg
renderer, no pyplot, no change of backend); :func:`draw` without ``ax`` and :func:`animate`
without ``path`` create their figure with :mod:`matplotlib.pyplot`, in the user's backend.

Examples
--------
>>> import fingertrack as ft
>>> ax = ft.plot.draw([[0, 0], [6, 0], [2, 5]], shadows=[0])
>>> ax.get_title()
'rotatable: robust 3-cycle on edges [0, 2, 1] (ccw)'
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fingertrack._checks import short_repr
from fingertrack.analysis import Analysis, RobustCycle, analyze
from fingertrack.errors import FingertrackError, InvalidInputError, InvalidInputTypeError
from fingertrack.geometry import Polygon, as_polygon, edge_shadows, extended_shadow_polygon
from fingertrack.graph import pairing_graph
from fingertrack.grip import Grip
from fingertrack.replay import Trajectory, replay

if TYPE_CHECKING:
    from matplotlib.animation import FuncAnimation
    from matplotlib.axes import Axes
    from matplotlib.colors import Normalize
    from matplotlib.figure import Figure

__all__ = [
    "ANIMATION_FORMATS",
    "FIGURE_FORMATS",
    "animate",
    "draw",
    "draw_demo",
    "draw_file",
    "pair_widths",
]

#: File suffixes :func:`draw_file` writes.
FIGURE_FORMATS = (".png", ".svg", ".pdf")
#: File suffixes :func:`animate` writes (``.mp4`` needs ffmpeg).
ANIMATION_FORMATS = (".gif", ".html", ".mp4")

# A quiet palette: the part in blue-grey, the cycle in crimson, fingers dark, tracker orange.
_FACE = "#e9eff6"
_OUTLINE = "#2b3a4a"
_CYCLE = "#c0392b"
_FIXED = "#1f2d3a"
_TRACKER = "#e67e22"
_APEX = "#34495e"
_EXIT = "#7d3c98"
_SHADOW_COLOURS = ("#3498db", "#27ae60", "#f39c12", "#8e44ad", "#16a085", "#d35400")
#: Edge numbers are written when the polygon has at most this many edges.
MAX_LABELLED_EDGES = 40


# ---------------------------------------------------------------------------- helpers
def _closed(v: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.vstack([v, v[:1]])


def _midpoints(P: Polygon) -> NDArray[np.float64]:
    v = P.vertices
    return np.asarray((v + np.roll(v, -1, axis=0)) / 2.0, dtype=np.float64)


def _outward(P: Polygon) -> NDArray[np.float64]:
    """Unit outward normals of the edges (``-n_i``)."""
    v = P.vertices
    d = np.roll(v, -1, axis=0) - v
    d = d / np.hypot(d[:, 0], d[:, 1])[:, None]  # hypot: no overflow or underflow
    return np.stack([d[:, 1], -d[:, 0]], axis=1)


def _diameter(P: Polygon) -> float:
    """``P.diameter``, or (when it overflows, at coordinates near 1e300) the same computed on
    scaled coordinates; 1 for a degenerate value."""
    d = float(P.diameter)
    if math.isfinite(d) and d > 0:
        return d
    v = P.vertices
    scale = float(np.abs(v).max())
    if not math.isfinite(scale) or scale <= 0:
        return 1.0
    w = v / scale
    if len(w) <= 4000:
        diff = w[:, None, :] - w[None, :, :]
        d = float(np.hypot(diff[..., 0], diff[..., 1]).max()) * scale
    else:  # the bounding box's diagonal: within a factor sqrt(2)
        ext = w.max(axis=0) - w.min(axis=0)
        d = float(np.hypot(ext[0], ext[1])) * scale
    return d if math.isfinite(d) and d > 0 else 1.0


#: Edge numbers sit this fraction of the diameter outside their edge's midpoint.
_EDGE_LABEL_OFFSET = 0.045


def _edge_label_positions(P: Polygon, diameter: float) -> NDArray[np.float64]:
    return _midpoints(P) + _EDGE_LABEL_OFFSET * diameter * _outward(P)


def _free_direction(
    d: NDArray[np.float64],
    point: NDArray[np.float64],
    taken: NDArray[np.float64] | None,
    diameter: float,
) -> NDArray[np.float64]:
    """A unit direction for a label next to `point`: `d`, or the first of `d` turned by 90,
    -90 or 180 degrees whose label (about 3% of the diameter away) stays clear of the
    `taken` positions (the edge numbers)."""
    d = d / max(float(np.hypot(d[0], d[1])), 1e-300)
    if taken is None or not len(taken):
        return d
    options = [d, np.array([-d[1], d[0]]), np.array([d[1], -d[0]]), -d]
    clearance = []
    for c in options:
        p = point + 0.03 * diameter * c
        clearance.append(float(np.hypot(*(taken - p).T).min()))
        if clearance[-1] >= 0.06 * diameter:
            return c
    return options[int(np.argmax(clearance))]


def _shadow_edges(shadows: Any, P: Polygon, cycle: RobustCycle | None) -> list[int]:
    if shadows is None:
        return []
    if isinstance(shadows, str):
        if shadows == "all":
            return list(range(P.n))
        if shadows == "cycle":
            return [] if cycle is None else sorted(set(cycle.edges))
        raise InvalidInputError(
            f"shadows must be None, 'all', 'cycle' or edge indices, got {shadows!r}"
        )
    try:
        edges = [int(e) for e in shadows]
    except (TypeError, ValueError):
        raise InvalidInputError(
            f"shadows must be None, 'all', 'cycle' or edge indices, got {shadows!r}"
        ) from None
    for e in edges:
        if not 0 <= e < P.n:
            raise InvalidInputError(f"shadow edge {e} is out of range for n = {P.n}")
    return edges


def pair_widths(
    P: Polygon | ArrayLike, analysis: Analysis | None = None
) -> dict[tuple[int, int], float]:
    """The width of Prop 3.2's interval of every strict pair, relative to the diameter:
    ``(hi - lo) / diameter`` of the pair's ``"rho_interval"`` (the colour of its chord in
    :func:`draw`).

    Examples
    --------
    >>> w = pair_widths([[0, 0], [6, 0], [2, 5]])
    >>> sorted(w), all(0 < x < 1 for x in w.values())
    ([(0, 1), (0, 2), (1, 2)], True)
    """
    P = as_polygon(P)
    G = analysis.graph if analysis is not None else pairing_graph(P)
    diameter = _diameter(P)
    out: dict[tuple[int, int], float] = {}
    for i, j, d in G.edges(data=True):
        rho = d.get("rho_interval")
        if rho is None:
            continue
        width = (float(rho[1]) - float(rho[0])) / diameter
        if math.isfinite(width):
            out[(min(i, j), max(i, j))] = width
    return out


def _arc(
    centre: NDArray[np.float64], start: NDArray[np.float64], angle: float, samples: int = 48
) -> NDArray[np.float64]:
    """Points of the arc turning ``start`` about ``centre`` by the signed ``angle``."""
    r = start - centre
    a0 = math.atan2(float(r[1]), float(r[0]))
    s = a0 + np.linspace(0.0, angle, samples)
    rad = float(np.hypot(r[0], r[1]))
    return np.stack([centre[0] + rad * np.cos(s), centre[1] + rad * np.sin(s)], axis=1)


def _step_grip(P: Polygon, cycle: RobustCycle, k: int) -> Grip | None:
    """The grip of the cycle's step ``k`` at its start (None if it cannot be built)."""
    m = len(cycle.edges)
    e = cycle.edges
    try:
        return Grip.from_centre(P, cycle.grip_centres[k], (e[k], e[(k + 1) % m]), e[(k + 2) % m])
    except FingertrackError:
        return None


def _new_figure(figsize: tuple[float, float], interactive: bool) -> Figure:
    """A figure: through pyplot (the user's backend) when interactive, else a bare Figure
    rendered by Agg (no pyplot, no backend change)."""
    if interactive:
        import matplotlib.pyplot as plt

        return plt.figure(figsize=figsize, layout="constrained")
    from matplotlib.figure import Figure

    return Figure(figsize=figsize, layout="constrained")


def _view(ax: Axes, points: NDArray[np.float64], core: NDArray[np.float64]) -> None:
    """Limits that hold ``core`` (the polygon) and the ``points`` near it (an apex far away
    is left out, so that a nearly parallel pair does not shrink the part to a dot)."""
    lo, hi = core.min(axis=0), core.max(axis=0)
    size = float(max(hi[0] - lo[0], hi[1] - lo[1], 1e-300))
    if len(points):
        near = points[np.all(np.isfinite(points), axis=1)]
        near = near[np.all((near > lo - 0.75 * size) & (near < hi + 0.75 * size), axis=1)]
        if len(near):
            lo, hi = np.minimum(lo, near.min(axis=0)), np.maximum(hi, near.max(axis=0))
    pad = 0.08 * float(max(hi[0] - lo[0], hi[1] - lo[1]))
    ax.set_xlim(float(lo[0] - pad), float(hi[0] + pad))
    ax.set_ylim(float(lo[1] - pad), float(hi[1] + pad))


def _default_title(a: Analysis) -> str:
    if a.cycle is None:
        return f"{a.verdict} ({a.reason})"
    c = a.cycle
    return f"{a.verdict}: robust {len(c)}-cycle on edges {list(c.edges)} ({c.direction})"


# ---------------------------------------------------------------------------- draw
def draw(
    P: Polygon | ArrayLike,
    *,
    ax: Axes | None = None,
    analysis: Analysis | None = None,
    shadows: Iterable[int] | str | None = None,
    extended_shadow: bool = False,
    pairs: bool = True,
    cycle: bool = True,
    labels: bool = True,
    legend: bool = True,
    colorbar: bool = True,
    title: str | None = None,
    step: int = 0,
    width_max: float | None = None,
) -> Axes:
    """Draw a polygon with its shadows, pairing graph and certified robust cycle.

    Parameters
    ----------
    P : Polygon or array_like (n, 2)
        The part.
    ax : matplotlib Axes, optional
        Where to draw; a new figure (through :mod:`matplotlib.pyplot`) when None.
    analysis : Analysis, optional
        ``ft.analyze(P)``, computed when None and needed (pairs or cycle).
    shadows : None, "all", "cycle" or iterable of int
        Edges whose shadows (Def 3.2) are filled; "cycle" means the cycle's edges.
    extended_shadow : bool
        Mark the extra vertices of the extended shadow polygon (the normal exits, Def 3.1).
    pairs : bool
        The strict pairing graph: each pair is a chord between the edge midpoints coloured by
        the width of its Prop 3.2 interval relative to the diameter (:func:`pair_widths`).
    cycle : bool
        The certified robust cycle: apexes ``V_k`` with the edge lines extended to them,
        blocked grip centres ``F_k``, the grip centre's path (arcs about the apexes, object
        frame), the grip circle (Prop 2.1) and the fingers of step `step`.
    labels : bool
        Edge numbers ``e0, e1, ...`` (at most :data:`MAX_LABELLED_EDGES` edges) and the
        names of the cycle's points.
    legend, colorbar : bool
        A legend (outside the axes, on the right) and a colour bar for the interval width.
    title : str, optional
        The axes title; by default the verdict and the cycle; "" for none.
    step : int
        The cycle step whose grip circle and fingers are drawn.
    width_max : float, optional
        The top of the colour scale (default: the largest width drawn), to share one scale
        between panels.

    Returns
    -------
    matplotlib.axes.Axes

    Raises
    ------
    InvalidInputError
        A bad `shadows`, `step` or `width_max` (`InvalidInputTypeError` for a non-number).
    InvalidInputTypeError
        An `ax` that is not a matplotlib Axes, an `analysis` that is not an Analysis.

    Examples
    --------
    >>> import fingertrack as ft
    >>> P = ft.Polygon([[12, 0], [102, 0], [108, 15], [48, 90], [36, 90], [4, 10]])
    >>> ax = ft.plot.draw(P, shadows="cycle", extended_shadow=True, title="TV4")
    >>> ax.get_title(), ax.get_aspect()
    ('TV4', 1.0)
    >>> sorted(t.get_text() for t in ax.texts if t.get_text().startswith("e"))
    ['e0', 'e1', 'e2', 'e3', 'e4', 'e5']
    """
    from matplotlib.axes import Axes as _Axes
    from matplotlib.collections import LineCollection
    from matplotlib.colors import Normalize
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, FancyArrowPatch
    from matplotlib.patches import Polygon as PolygonPatch

    P = as_polygon(P)
    if ax is not None and not isinstance(ax, _Axes):
        raise InvalidInputTypeError(
            f"ax must be a matplotlib Axes or None, got {short_repr(ax)} ({type(ax).__name__})"
        )
    if analysis is not None and not isinstance(analysis, Analysis):
        raise InvalidInputTypeError(
            "analysis must be an Analysis (ft.analyze(P)) or None, got "
            f"{short_repr(analysis)} ({type(analysis).__name__})"
        )
    if isinstance(step, bool) or not isinstance(step, (int, np.integer)):
        raise InvalidInputTypeError(f"step must be an integer, got {step!r}")
    if width_max is not None:
        if isinstance(width_max, bool) or not isinstance(width_max, (int, float, np.number)):
            raise InvalidInputTypeError(f"width_max must be a number or None, got {width_max!r}")
        if not (math.isfinite(float(width_max)) and float(width_max) > 0):
            raise InvalidInputError(f"width_max must be finite and positive, got {width_max!r}")
    need = pairs or cycle or title is None or shadows == "cycle"
    a = analysis if analysis is not None or not need else analyze(P)
    c = a.cycle if a is not None else None
    shadow_list = _shadow_edges(shadows, P, c)
    if cycle and c is not None and not 0 <= step < len(c.edges):
        raise InvalidInputError(f"step must be in [0, {len(c.edges)}), got {step}")
    own = ax is None or bool(getattr(ax, "_fingertrack_own", False))
    if ax is None:
        ax = _new_figure((8.0, 6.0), interactive=True).add_subplot()
    fig = ax.get_figure()
    v = P.vertices
    diameter = _diameter(P)
    fs = 8.5
    extra: list[NDArray[np.float64]] = []

    # the part
    ax.add_patch(
        PolygonPatch(v, closed=True, facecolor=_FACE, edgecolor=_OUTLINE, lw=1.6, zorder=1)
    )
    ax.plot(v[:, 0], v[:, 1], "o", ms=2.5, color=_OUTLINE, zorder=2)

    # shadows
    many = len(shadow_list) > len(_SHADOW_COLOURS)
    if shadow_list:
        sh = edge_shadows(P)
        for n_drawn, e in enumerate(shadow_list):
            colour = _SHADOW_COLOURS[n_drawn % len(_SHADOW_COLOURS)]
            label = "edge shadows" if many else f"shadow of e{e}"
            ax.add_patch(
                PolygonPatch(
                    np.asarray(sh[e].vertices),
                    closed=True,
                    facecolor=colour,
                    edgecolor=colour,
                    alpha=0.1 if many else 0.16,
                    lw=1.0,
                    zorder=1.5,
                    label=label if (not many or n_drawn == 0) else None,
                )
            )

    # extended shadow polygon: the inserted exits
    if extended_shadow:
        x = extended_shadow_polygon(P)
        ins = np.asarray(x.vertices)[np.asarray(x.inserted)]
        if len(ins):
            ax.plot(
                ins[:, 0],
                ins[:, 1],
                "D",
                ms=4.5,
                mfc="white",
                mec=_EXIT,
                mew=1.3,
                zorder=6,
                label="normal exits (extended shadow polygon)",
            )

    # pairing graph
    norm: Normalize | None = None
    if pairs and a is not None:
        widths = pair_widths(P, a)
        mid = _midpoints(P)
        if widths:
            top = width_max if width_max is not None else max(widths.values())
            norm = Normalize(0.0, top if top > 0 else 1.0)
            segs = [np.stack([mid[i], mid[j]]) for (i, j) in widths]
            lc = LineCollection(
                segs, cmap=_cmap(), norm=norm, linewidths=2.4, alpha=0.9, zorder=3, capstyle="round"
            )
            lc.set_array(np.array(list(widths.values())))
            ax.add_collection(lc)
            ends = sorted({k for ij in widths for k in ij})
            ax.plot(mid[ends, 0], mid[ends, 1], "o", ms=4, color=_OUTLINE, mfc="white", zorder=4)
            # a proxy artist for the legend (a LineCollection shows as a plain line)
            ax.add_line(
                Line2D([], [], color=_cmap_mid(), lw=2.4, label="strict pairs (edge midpoints)")
            )

    # certified cycle
    if cycle and c is not None:
        m = len(c.edges)
        apex = np.asarray(c.apexes, dtype=np.float64)
        F = np.asarray(c.grip_centres, dtype=np.float64)
        sign = 1.0 if c.direction == "ccw" else -1.0
        # edge lines extended to the apexes (the triangle of a 3-cycle)
        for k in range(m):
            for e in (c.edges[k], c.edges[(k + 1) % m]):
                p, q = v[e], v[(e + 1) % P.n]
                near = p if np.hypot(*(p - apex[k])) < np.hypot(*(q - apex[k])) else q
                ax.plot(
                    [near[0], apex[k][0]],
                    [near[1], apex[k][1]],
                    ":",
                    color=_APEX,
                    lw=1.0,
                    zorder=2,
                )
        # the grip centre's path: about V_k by theta_k from F_k to F_{k+1}
        for k in range(m):
            pts = _arc(apex[k], F[k], sign * float(c.step_angles[k]))
            ax.plot(
                pts[:, 0],
                pts[:, 1],
                "-",
                color=_CYCLE,
                lw=1.8,
                zorder=5,
                label="grip-centre path (object frame)" if k == 0 else None,
            )
            h = len(pts) // 2
            ax.add_patch(
                FancyArrowPatch(
                    tuple(pts[h - 1]),
                    tuple(pts[h + 1]),
                    arrowstyle="-|>",
                    mutation_scale=12,
                    color=_CYCLE,
                    lw=0,
                    zorder=5,
                )
            )
            extra.append(pts)
        ax.plot(
            apex[:, 0],
            apex[:, 1],
            "^",
            ms=7,
            color=_APEX,
            zorder=6,
            label="apexes $V_k$",
        )
        ax.plot(
            F[:, 0],
            F[:, 1],
            "o",
            ms=7,
            color=_CYCLE,
            mec="white",
            mew=1.0,
            zorder=7,
            label="blocked grip centres $F_k$",
        )
        extra.append(apex)
        grip = _step_grip(P, c, step)
        if grip is not None:
            centre, radius = grip.circle
            ax.add_patch(
                Circle(
                    (float(centre[0]), float(centre[1])),
                    radius,
                    fill=False,
                    ls="--",
                    lw=1.1,
                    color=_CYCLE,
                    alpha=0.8,
                    zorder=4,
                    label=f"grip circle of step {step} (Prop 2.1)",
                )
            )
            extra.append(np.stack([centre - radius, centre + radius]))
        s = c.schedule[step]
        fixed = np.array([f.point for f in s.fixed])
        ax.plot(
            fixed[:, 0],
            fixed[:, 1],
            "o",
            ms=10,
            color=_FIXED,
            mec="white",
            mew=1.5,
            zorder=8,
            label=f"fixed fingers of step {step}",
        )
        tr = s.tracker.point
        ax.plot(
            [tr[0]],
            [tr[1]],
            "o",
            ms=10,
            color=_TRACKER,
            mec="white",
            mew=1.5,
            zorder=8,
            label=f"tracker of step {step}",
        )
        if labels:
            centroid = v.mean(axis=0)
            taken = _edge_label_positions(P, diameter) if P.n <= MAX_LABELLED_EDGES else None
            for k in range(m):
                for point, text, colour in (
                    (apex[k], f"$V_{{{k}}}$", _APEX),
                    (F[k], f"$F_{{{k}}}$", _CYCLE),
                ):
                    # away from the part's centroid (grip centres lie on its boundary),
                    # turned aside when an edge number sits there
                    d = _free_direction(point - centroid, point, taken, diameter)
                    ax.annotate(
                        text,
                        tuple(point),
                        xytext=(11 * d[0], 11 * d[1]),
                        textcoords="offset points",
                        ha="center",
                        va="center",
                        fontsize=fs + 0.5,
                        color=colour,
                        zorder=9,
                        bbox={
                            "boxstyle": "round,pad=0.1",
                            "fc": "white",
                            "ec": "none",
                            "alpha": 0.7,
                        },
                    )
            for f in (*s.fixed, s.tracker):
                # into the part (the finger on E_k sits on F_k, whose label points out)
                d = centroid - np.asarray(f.point)
                d = d / max(float(np.hypot(d[0], d[1])), 1e-300)
                ax.annotate(
                    f"f{f.finger}",
                    f.point,
                    xytext=(13 * d[0], 13 * d[1]),
                    va="center",
                    textcoords="offset points",
                    ha="center",
                    fontsize=fs - 0.5,
                    color=_FIXED,
                    zorder=9,
                    bbox={"boxstyle": "round,pad=0.1", "fc": "white", "ec": "none", "alpha": 0.7},
                )

    # edge numbers, outside the part
    if labels and P.n <= MAX_LABELLED_EDGES:
        mid, out = _midpoints(P), _outward(P)
        off = _EDGE_LABEL_OFFSET * diameter
        for i, (x, y) in enumerate(_edge_label_positions(P, diameter)):
            ax.text(
                x,
                y,
                f"e{i}",
                ha="center",
                va="center",
                fontsize=fs,
                color=_OUTLINE,
                zorder=9,
                bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.8},
            )
        extra.append(mid + 1.6 * off * out)

    _view(ax, np.vstack(extra) if extra else np.zeros((0, 2)), v)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    for spine in ax.spines.values():
        spine.set_visible(False)
    if title is None and a is not None:
        title = _default_title(a)
    if title:
        ax.set_title(title, fontsize=fs + 1.5)
    if colorbar and norm is not None and fig is not None:
        _colorbar(fig, norm, ax)
    if legend:
        handles, names = ax.get_legend_handles_labels()
        if handles and own and fig is not None:
            # a figure legend "outside": constrained layout makes room for it
            fig.legend(handles, names, loc="outside right upper", fontsize=fs, frameon=False)
        elif handles:
            ax.legend(
                handles,
                names,
                loc="upper left",
                bbox_to_anchor=(1.02, 1.0),
                fontsize=fs,
                frameon=False,
                borderaxespad=0.0,
            )
    return ax


def _cmap() -> Any:
    """viridis without its pale yellow end (readable on the light part)."""
    import matplotlib
    from matplotlib.colors import ListedColormap

    return ListedColormap(matplotlib.colormaps["viridis"](np.linspace(0.0, 0.85, 256)), "ft")


def _cmap_mid() -> Any:
    return _cmap()(0.6)


def _colorbar(fig: Any, norm: Normalize, ax: Any) -> None:
    from matplotlib.cm import ScalarMappable

    sm = ScalarMappable(norm=norm, cmap=_cmap())
    cb = fig.colorbar(sm, ax=ax, location="bottom", shrink=0.6, aspect=35, pad=0.02)
    cb.set_label("width of the pair's ρ-interval / diameter (Prop 3.2)", fontsize=8.5)
    cb.ax.tick_params(labelsize=8)


def draw_file(
    P: Polygon | ArrayLike,
    path: str | Path,
    *,
    size: tuple[float, float] = (8.0, 6.0),
    dpi: int = 150,
    **kwargs: Any,
) -> Path:
    """Draw `P` (:func:`draw`, with `kwargs`) and write the figure to `path`.

    The format follows the suffix (:data:`FIGURE_FORMATS`); the image is ``size`` inches,
    ``size * dpi`` pixels for a PNG. No pyplot figure is created.

    Raises
    ------
    InvalidInputError
        An unsupported suffix.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "tri.png"
    >>> draw_file([[0, 0], [6, 0], [2, 5]], out, size=(4, 3), dpi=50).stat().st_size > 0
    True
    """
    path = Path(path)
    if path.suffix.lower() not in FIGURE_FORMATS:
        raise InvalidInputError(
            f"cannot write a figure as {path.suffix or 'a file without suffix'!r}: "
            f"use one of {', '.join(FIGURE_FORMATS)}"
        )
    fig = _new_figure(size, interactive=False)
    ax = fig.add_subplot()
    ax._fingertrack_own = True  # type: ignore[attr-defined]  # draw may use the whole figure
    draw(P, ax=ax, **kwargs)
    _save(fig, path, dpi)
    return path


def _save(fig: Figure, path: Path, dpi: int) -> None:
    """Write `fig`; an SVG keeps its text as text (searchable, editable)."""
    import matplotlib

    with matplotlib.rc_context({"svg.fonttype": "none"}):
        fig.savefig(path, dpi=dpi)


def draw_demo(
    parts: Mapping[str, Polygon | ArrayLike | tuple[Polygon, Analysis]],
    path: str | Path,
    *,
    ncols: int | None = None,
    panel: float = 4.2,
    dpi: int = 110,
    **kwargs: Any,
) -> Path:
    """One panel per part (:func:`draw`), a shared legend and one colour scale; written to
    `path`.

    Parameters
    ----------
    parts : mapping
        Title -> polygon, or title -> ``(polygon, analysis)``.
    path : path-like
        ``.png``, ``.svg`` or ``.pdf``.
    ncols : int, optional
        Panels per row (default: 2 for up to 4 parts, else 3).
    panel : float
        Size of a panel in inches.
    dpi : int
        Resolution of a PNG.
    kwargs
        Passed on to :func:`draw` (``shadows``, ``extended_shadow``, ...).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "demo.png"
    >>> parts = {"triangle": [[0, 0], [6, 0], [2, 5]], "square": [[0, 0], [1, 0], [1, 1], [0, 1]]}
    >>> draw_demo(parts, out, panel=2, dpi=40).exists()
    True
    """
    path = Path(path)
    if path.suffix.lower() not in FIGURE_FORMATS:
        raise InvalidInputError(
            f"cannot write a figure as {path.suffix!r}: use one of {', '.join(FIGURE_FORMATS)}"
        )
    if not parts:
        raise InvalidInputError("draw_demo needs at least one part")
    from matplotlib.colors import Normalize

    done: list[tuple[str, Polygon, Analysis]] = []
    for name, item in parts.items():
        if isinstance(item, tuple) and len(item) == 2 and isinstance(item[1], Analysis):
            Pk, ak = as_polygon(item[0]), item[1]
        else:
            Pk = as_polygon(item)
            ak = analyze(Pk)
        done.append((name, Pk, ak))
    widths = [w for _, Pk, ak in done for w in pair_widths(Pk, ak).values()]
    top = max(widths) if widths and max(widths) > 0 else 1.0
    cols = ncols if ncols is not None else (2 if len(done) <= 4 else 3)
    cols = max(1, min(cols, len(done)))
    rows = -(-len(done) // cols)
    fig = _new_figure((panel * cols + 2.6, panel * rows + 0.9), interactive=False)
    axes = fig.subplots(rows, cols, squeeze=False)
    seen: dict[str, Any] = {}
    for k, ax in enumerate(axes.flat):
        if k >= len(done):
            ax.set_axis_off()
            continue
        name, Pk, ak = done[k]
        verdict = _default_title(ak)
        draw(
            Pk,
            ax=ax,
            analysis=ak,
            legend=False,
            colorbar=False,
            title=f"{name}\n{verdict}",
            width_max=top,
            **kwargs,
        )
        for h, label in zip(*ax.get_legend_handles_labels(), strict=True):
            seen.setdefault(label, h)
    if seen:
        fig.legend(
            list(seen.values()),
            list(seen.keys()),
            loc="outside right upper",
            fontsize=9,
            frameon=False,
        )
    if widths:
        _colorbar(fig, Normalize(0.0, top), axes)
    _save(fig, path, dpi)
    return path


# ---------------------------------------------------------------------------- animate
def _trajectory(P: Polygon, what: Any, laps: int, samples_per_step: int) -> Trajectory:
    if isinstance(what, Trajectory):
        return what
    if isinstance(what, Analysis):
        if what.cycle is None:
            raise InvalidInputError(
                f"the polygon has no robust cycle to animate ({what.verdict}, {what.reason}): "
                f"{what.reason_text}"
            )
        what = what.cycle
    if what is None:
        raise InvalidInputError("no robust cycle to animate (got None)")
    return replay(P, what, laps=laps, samples_per_step=samples_per_step)


def _positive(x: Any, what: str) -> float:
    """A finite positive number (fps, dpi, sizes), with typed errors naming the value."""
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, (int, float, np.integer, np.floating)):
        raise InvalidInputTypeError(
            f"{what} must be a number, got {short_repr(x)} ({type(x).__name__})"
        )
    try:
        v = float(x)
    except OverflowError:
        v = math.inf
    if not (math.isfinite(v) and v > 0):
        raise InvalidInputError(f"{what} must be finite and positive, got {short_repr(x)}")
    return v


def _world(P: Polygon, T: Trajectory) -> NDArray[np.float64]:
    """World vertices of every sample, ``(N, n, 2)``."""
    c, s = np.cos(T.phi)[:, None], np.sin(T.phi)[:, None]
    x, y = P.vertices[:, 0][None, :], P.vertices[:, 1][None, :]
    return np.stack([c * x - s * y, s * x + c * y], axis=-1) + T.t[:, None, :]


def _apex_object(P: Polygon, i: int, j: int) -> NDArray[np.float64]:
    """Where the lines of edges i and j meet (NaN when they are parallel in f64)."""
    v = P.vertices
    p, q = v[i], v[j]
    d, e = v[(i + 1) % P.n] - p, v[(j + 1) % P.n] - q
    det = d[0] * (-e[1]) - d[1] * (-e[0])
    if det == 0.0:
        return np.array([np.nan, np.nan])
    r = q - p
    s = (r[0] * (-e[1]) - r[1] * (-e[0])) / det
    return np.asarray(p + s * d, dtype=np.float64)


def _frames(T: Trajectory) -> NDArray[np.int64]:
    """The samples shown: every sample but the end of each step that the next step's start
    repeats."""
    n = len(T)
    if n == 0:
        return np.zeros(0, dtype=np.int64)
    keep = np.ones(n, dtype=bool)
    keep[:-1] = T.step[1:] == T.step[:-1]
    return np.flatnonzero(keep).astype(np.int64)


def _check_animation_path(path: Path) -> str:
    suffix = path.suffix.lower()
    if suffix not in ANIMATION_FORMATS:
        raise InvalidInputError(
            f"cannot write an animation as {path.suffix or 'a file without suffix'!r}: "
            f"use one of {', '.join(ANIMATION_FORMATS)}"
        )
    if suffix == ".mp4" and _ffmpeg_path() is None:
        raise InvalidInputError(
            "writing .mp4 needs ffmpeg, which was not found (neither matplotlib's "
            "rcParams['animation.ffmpeg_path'] nor the imageio-ffmpeg package); install "
            'ffmpeg or `pip install "fingertrack[mp4]"`, or write a .gif or .html'
        )
    return suffix


def _ffmpeg_path() -> str | None:
    """The ffmpeg executable to write ``.mp4`` with: matplotlib's own setting
    (``rcParams['animation.ffmpeg_path']``, found on ``PATH``) when it works, else the binary
    shipped by the optional ``imageio-ffmpeg`` package (``fingertrack[mp4]``), else None.
    The user's rcParams are never changed."""
    import matplotlib
    from matplotlib import animation

    if animation.writers.is_available("ffmpeg"):
        return str(matplotlib.rcParams["animation.ffmpeg_path"])
    try:
        import imageio_ffmpeg
    except ImportError:
        return None
    try:
        exe = str(imageio_ffmpeg.get_ffmpeg_exe())
    except (RuntimeError, OSError):
        return None
    return exe if Path(exe).is_file() else None


def animate(
    P: Polygon | ArrayLike,
    trajectory: Any = None,
    path: str | Path | None = None,
    *,
    fps: int = 20,
    laps: int = 1,
    samples_per_step: int = 24,
    size: tuple[float, float] = (5.0, 5.0),
    dpi: int = 90,
    title: str | None = None,
    trajectory_or_cycle: Any = None,
) -> FuncAnimation:
    """Animate a robust rotation: the part turning in the world between fixed fingers.

    Each frame shows the part at its pose, the two fixed fingers (dark) and the tracker
    (orange) with its path so far, the grip centre (the instantaneous centre of rotation)
    and the grip circle (Prop 2.1: through the apex, the fixed contacts and the grip centre;
    it stays put in the world during a step), a step counter and the accumulated rotation.

    Parameters
    ----------
    P : Polygon or array_like
        The part.
    trajectory : Trajectory, RobustCycle, Analysis or Plan
        A sampled motion, or something :func:`fingertrack.replay` samples (``laps`` laps,
        ``samples_per_step`` samples per step).
    path : path-like, optional
        Write the animation: ``.gif`` (Pillow), ``.html`` (a self-contained JavaScript
        player) or ``.mp4`` (needs ffmpeg).
    fps : int or float
        Frames per second (finite, positive).
    laps, samples_per_step : int
        For a cycle or plan: see :func:`fingertrack.replay`.
    size, dpi : figure size in inches and resolution (a GIF is ``size * dpi`` pixels).
    title : str, optional
        Default: the cycle's edges and direction.
    trajectory_or_cycle : optional
        The former name of `trajectory` (keyword only); give one of the two.

    Returns
    -------
    matplotlib.animation.FuncAnimation
        One frame per sample, except that a step's end, repeated as the next step's start,
        is shown once: ``steps * (samples_per_step - 1) + 1`` frames for a replayed cycle.

    Raises
    ------
    InvalidInputError
        No robust cycle (an :class:`~fingertrack.Analysis` without one, or None), an empty
        trajectory, an unsupported suffix, ``.mp4`` without ffmpeg, or an `fps`, `dpi` or
        `size` that is not finite and positive (:class:`InvalidInputTypeError` for a
        non-number, or for both `trajectory` and `trajectory_or_cycle`).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> import fingertrack as ft
    >>> T = ft.Polygon([[0, 0], [6, 0], [2, 5]])
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "spin.gif"
    >>> anim = ft.plot.animate(T, ft.find_robust_cycle(T), out, samples_per_step=3, dpi=30)
    >>> out.exists()
    True
    """
    from matplotlib.animation import FuncAnimation, PillowWriter
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle
    from matplotlib.patches import Polygon as PolygonPatch

    if trajectory_or_cycle is not None:
        if trajectory is not None:
            raise InvalidInputTypeError(
                "animate got both trajectory and trajectory_or_cycle (the former name of"
                " trajectory): give one"
            )
        trajectory = trajectory_or_cycle
    P = as_polygon(P)
    _positive(fps, "fps")
    _positive(dpi, "dpi")
    try:
        width, height = size
    except (TypeError, ValueError):
        raise InvalidInputError(f"size must be (width, height) in inches, got {size!r}") from None
    _positive(width, "size width")
    _positive(height, "size height")
    out = Path(path) if path is not None else None
    suffix = _check_animation_path(out) if out is not None else ""
    T = _trajectory(P, trajectory, laps, samples_per_step)
    if len(T) == 0:
        raise InvalidInputError("the trajectory is empty: nothing to animate")
    frames = _frames(T)
    world = _world(P, T)
    steps = int(T.step.max()) + 1
    apexes = {
        int(b): _apex_object(P, int(T.contact_edges[i, 0]), int(T.contact_edges[i, 1]))
        for b, i in zip(*np.unique(T.step, return_index=True), strict=True)
    }
    cs, sn = np.cos(T.phi), np.sin(T.phi)
    va = np.array([apexes[int(b)] for b in T.step])
    apex_w = np.stack([cs * va[:, 0] - sn * va[:, 1], sn * va[:, 0] + cs * va[:, 1]], 1) + T.t
    circ_c = (apex_w + T.grip_centre) / 2.0
    circ_r = np.hypot(*(apex_w - T.grip_centre).T) / 2.0

    fig = _new_figure(size, interactive=out is None)
    ax = fig.add_subplot()
    core = np.vstack([world.reshape(-1, 2), T.contacts.reshape(-1, 2), T.grip_centre])
    _view(ax, np.zeros((0, 2)), core)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    for spine in ax.spines.values():
        spine.set_visible(False)
    if title is None:
        c = trajectory
        c = c.cycle if isinstance(c, Analysis) else c
        if isinstance(c, RobustCycle):
            title = f"robust {len(c)}-cycle on edges {list(c.edges)}, object turns {c.direction}"
        else:
            title = "finger tracking"
    ax.set_title(title, fontsize=10)

    part = PolygonPatch(world[0], closed=True, fc=_FACE, ec=_OUTLINE, lw=1.8, zorder=1)
    ax.add_patch(part)
    (mark,) = ax.plot([], [], "s", ms=5, color=_OUTLINE, zorder=2)
    circle = Circle((0, 0), 1.0, fill=False, ls="--", lw=1.1, color=_CYCLE, alpha=0.8, zorder=3)
    ax.add_patch(circle)
    (trail,) = ax.plot([], [], "-", color=_TRACKER, lw=1.2, alpha=0.6, zorder=3)
    (centre,) = ax.plot([], [], "o", ms=6, color=_CYCLE, mec="white", zorder=5)
    (fixed,) = ax.plot([], [], "o", ms=11, color=_FIXED, mec="white", mew=1.5, zorder=6)
    (tracker,) = ax.plot([], [], "o", ms=11, color=_TRACKER, mec="white", mew=1.5, zorder=6)
    counter = ax.text(
        0.02,
        0.98,
        "",
        transform=ax.transAxes,
        va="top",
        fontsize=10,
        family="monospace",
        zorder=10,
        bbox={"boxstyle": "round,pad=0.3", "fc": "white", "ec": "#cccccc", "alpha": 0.85},
    )
    fig.legend(
        [
            Line2D([], [], ls="", marker="o", ms=9, color=_FIXED),
            Line2D([], [], ls="", marker="o", ms=9, color=_TRACKER),
            Line2D([], [], ls="", marker="o", ms=6, color=_CYCLE),
            Line2D([], [], ls="--", color=_CYCLE),
            Line2D([], [], ls="-", color=_TRACKER, alpha=0.6),
            Line2D([], [], ls="", marker="s", ms=5, color=_OUTLINE),
        ],
        ["fixed fingers", "tracker", "grip centre", "grip circle", "tracker path", "vertex v0"],
        loc="outside lower center",
        ncol=3,
        fontsize=9,
        frameon=False,
    )
    phi0 = float(T.phi[0])
    m = None
    c0 = trajectory.cycle if isinstance(trajectory, Analysis) else None
    if isinstance(trajectory, RobustCycle):
        m = len(trajectory)
    elif c0 is not None:
        m = len(c0)

    def update(k: int) -> tuple[Any, ...]:
        i = int(frames[k])
        part.set_xy(world[i])
        mark.set_data([world[i, 0, 0]], [world[i, 0, 1]])
        if math.isfinite(float(circ_r[i])):
            circle.set_center((float(circ_c[i, 0]), float(circ_c[i, 1])))
            circle.set_radius(float(circ_r[i]))
            circle.set_visible(True)
        else:
            circle.set_visible(False)
        b = int(T.step[i])
        first = int(np.searchsorted(T.step, b))
        trail.set_data(T.contacts[first : i + 1, 2, 0], T.contacts[first : i + 1, 2, 1])
        centre.set_data([T.grip_centre[i, 0]], [T.grip_centre[i, 1]])
        fixed.set_data(T.contacts[i, :2, 0], T.contacts[i, :2, 1])
        tracker.set_data([T.contacts[i, 2, 0]], [T.contacts[i, 2, 1]])
        turned = math.degrees(float(T.phi[i]) - phi0)
        if m:
            where = f"step {b % m + 1}/{m}, lap {b // m + 1}/{-(-steps // m)}"
        else:
            where = f"step {b + 1}/{steps}"
        counter.set_text(f"{where}\nrotation {turned:+7.1f}°")
        return part, mark, circle, trail, centre, fixed, tracker, counter

    # lay the figure out once (on the first frame), not again for every frame
    update(0)
    fig.draw_without_rendering()
    fig.set_layout_engine("none")
    anim = FuncAnimation(fig, update, frames=len(frames), interval=1000.0 / fps, blit=False)
    if out is not None:
        if suffix == ".gif":
            anim.save(str(out), writer=PillowWriter(fps=fps), dpi=dpi)
        elif suffix == ".html":
            out.write_text(anim.to_jshtml(fps=fps, default_mode="loop"), encoding="utf-8")
        else:
            import matplotlib
            from matplotlib.animation import FFMpegWriter

            exe = _ffmpeg_path()
            # the ffmpeg found above, for this save only (the user's rcParams stay as they are)
            with matplotlib.rc_context({"animation.ffmpeg_path": exe}):
                anim.save(str(out), writer=FFMpegWriter(fps=fps), dpi=dpi)
    return anim
