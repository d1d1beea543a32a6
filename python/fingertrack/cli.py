"""The ``fingertrack`` command line (also ``python -m fingertrack``), SPEC 10.

Commands
--------
``fingertrack demo [--out DIR]``
    The main job on built-in example parts: prints a table of results (and writes them,
    as ``demo.json``, to ``DIR``).
``fingertrack analyze FILE... [--format table|json|jsonl|csv] [--id-field NAME]``
    Analyses the polygons of each file: JSON (``[[x, y], ...]`` or a list of such rings),
    GeoJSON (geometry, Feature or FeatureCollection), WKT (one ``POLYGON`` per line) or CSV
    (header ``id,x,y``). Rows of JSON lists and WKT lines are named ``FILE:INDEX``.

Exit status: 0 when every polygon was analysed, 1 when some polygon (or file) failed, 2 for
a usage error. Bad data never gives a traceback: it gives a row with its error.
"""

from __future__ import annotations

import csv
import io
import json
import math
import sys
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import click
import numpy as np
from tqdm import tqdm

from fingertrack.analysis import Analysis, analyze, analyze_batch
from fingertrack.errors import FingertrackError
from fingertrack.geometry import (
    Polygon,
    _exterior_of_geojson,
    as_coordinates,
    random_convex_polygon,
)

__all__ = ["DEMO_PARTS", "analyse_polygon", "main", "read_polygons"]

#: Row fields of ``analyze`` output, in order.
FIELDS = (
    "id",
    "source",
    "n",
    "convex",
    "verdict",
    "reason",
    "cycle",
    "direction",
    "rotation_per_lap",
    "slack",
    "n_pairs",
    "seconds",
    "error",
)

#: Columns of the text tables (``demo`` and ``analyze --format table``).
TABLE_COLUMNS = (
    "id",
    "n",
    "convex",
    "verdict",
    "reason",
    "cycle",
    "direction",
    "rotation_per_lap",
    "slack",
    "n_pairs",
    "error",
)

#: The built-in parts of ``fingertrack demo``: name -> coordinates (or a factory).
DEMO_PARTS: dict[str, Callable[[], Any]] = {
    # TV1 of shared/vectors: the acute triangle A(0,0), B(6,0), C(2,5)
    "TV1 triangle": lambda: [[0, 0], [6, 0], [2, 5]],
    # TV4 scaled by 20 to integers: a corner-cut triangle (exact parallels)
    "TV4 hexagon": lambda: [[12, 0], [102, 0], [108, 15], [48, 90], [36, 90], [4, 10]],
    # angle at (0, 0) about 124 degrees: no robust cycle (SPEC 3, Thm 2.14)
    "obtuse triangle": lambda: [[0, 0], [10, 0], [-2, 3]],
    "random convex (n=10, seed=2024)": lambda: random_convex_polygon(10, seed=2024),
}


@dataclass
class Item:
    """One polygon read from an input: its id, where it came from, and its data (or the
    error met while reading it)."""

    id: str
    source: str
    data: Any = None
    error: str | None = None


# ---------------------------------------------------------------------------- reading
def _json_items(path: Path, data: Any, id_field: str) -> Iterator[Item]:
    src = str(path)
    if isinstance(data, dict):
        if data.get("type") == "FeatureCollection":
            features = data.get("features")
            if not isinstance(features, list):
                yield Item(f"{src}:0", src, error="InvalidInputError: no 'features' list")
                return
            for k, feature in enumerate(features):
                yield _geojson_item(src, k, feature, id_field)
            return
        yield _geojson_item(src, 0, data, id_field)
        return
    if isinstance(data, list) and data and isinstance(data[0], list) and data[0]:
        if isinstance(data[0][0], list):  # a list of rings
            for k, ring in enumerate(data):
                yield Item(f"{src}:{k}", src, data=ring)
            return
    yield Item(f"{src}:0", src, data=data)


def _geojson_item(src: str, k: int, obj: Any, id_field: str) -> Item:
    ident = f"{src}:{k}"
    if isinstance(obj, dict):
        if obj.get("id") is not None:
            ident = str(obj["id"])
        else:
            props = obj.get("properties")
            if isinstance(props, dict) and props.get(id_field) is not None:
                ident = str(props[id_field])
        try:
            return Item(ident, src, data=_exterior_of_geojson(obj))
        except FingertrackError as e:
            return Item(ident, src, error=_error_text(e))
    return Item(ident, src, error="InvalidInputError: a GeoJSON object must be a JSON object")


def _wkt_items(path: Path, text: str) -> Iterator[Item]:
    src = str(path)
    k = 0
    for line in text.splitlines():
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        try:
            yield Item(f"{src}:{k}", src, data=Polygon.from_wkt(line))
        except FingertrackError as e:
            yield Item(f"{src}:{k}", src, error=_error_text(e))
        k += 1


def _csv_items(path: Path, text: str) -> Iterator[Item]:
    src = str(path)
    reader = csv.reader(io.StringIO(text))
    header = [h.strip().lower() for h in next(reader, [])]
    if header != ["id", "x", "y"]:
        yield Item(src, src, error=f"InvalidInputError: CSV header must be id,x,y, got {header}")
        return
    rings: dict[str, list[list[float]]] = {}
    bad: dict[str, str] = {}
    for line_no, row in enumerate(reader, start=2):
        if not row or all(not c.strip() for c in row):
            continue
        ident = row[0].strip()
        ring = rings.setdefault(ident, [])
        try:
            if len(row) != 3:
                raise ValueError(f"expected 3 fields, got {len(row)}")
            ring.append([float(row[1]), float(row[2])])
        except ValueError as e:
            bad.setdefault(ident, f"InvalidInputError: line {line_no}: {e}")
    for ident, ring in rings.items():
        if ident in bad:
            yield Item(ident, src, error=bad[ident])
        else:
            yield Item(ident, src, data=ring)


def read_polygons(path: Path | str, id_field: str = "id") -> list[Item]:
    """Read every polygon of one input file.

    The format follows the extension (``.json``/``.geojson``, ``.wkt``, ``.csv``); other
    files are read as JSON, else as WKT. A file that cannot be read gives one item with
    its error.

    Parameters
    ----------
    path : path-like
        The file.
    id_field : str, default "id"
        GeoJSON property naming a feature when it has no ``id``.

    Returns
    -------
    list of Item
    """
    path = Path(path)
    src = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        return [Item(src, src, error=f"cannot read {src}: {e.__class__.__name__}: {e}")]
    suffix = path.suffix.lower()
    if suffix == ".wkt":
        return list(_wkt_items(path, text))
    if suffix == ".csv":
        return list(_csv_items(path, text))
    try:
        data = json.loads(text)
    except json.JSONDecodeError as e:
        if suffix in (".json", ".geojson") or not text.lstrip().upper().startswith("POLYGON"):
            return [Item(src, src, error=f"InvalidInputError: invalid JSON in {src}: {e}")]
        return list(_wkt_items(path, text))
    return list(_json_items(path, data, id_field))


# ---------------------------------------------------------------------------- analysis
def _error_text(e: BaseException) -> str:
    return f"{type(e).__name__}: {e}"


def analyse_polygon(
    ident: str, source: str, data: Any, max_length: int = 9
) -> tuple[dict[str, Any], Analysis | None]:
    """One output row for one polygon (its fields are :data:`FIELDS`), and its analysis.

    Parameters
    ----------
    ident, source : str
        The row's id and input file.
    data : array_like or Polygon
        The polygon.
    max_length : int, default 9
        Longest cycle searched (see :func:`fingertrack.analyze`).

    Returns
    -------
    row : dict
        ``error`` is None when the polygon was analysed, else ``"ClassName: message"``.
    analysis : Analysis or None
        None when the polygon failed.

    Examples
    --------
    >>> row, a = analyse_polygon("t", "-", [[0, 0], [6, 0], [2, 5]])
    >>> row["n"], row["convex"], row["verdict"], row["cycle"], row["error"]
    (3, True, 'rotatable', [0, 2, 1], None)
    >>> analyse_polygon("bad", "-", [[0, 0], [1, 1]])[0]["error"]
    'TooFewVerticesError: polygon needs at least 3 vertices, got 2'
    """
    row: dict[str, Any] = dict.fromkeys(FIELDS)
    row.update(id=ident, source=source)
    start = time.perf_counter()
    a = None
    try:
        P = data if isinstance(data, Polygon) else Polygon(data)
        row.update(n=P.n, convex=P.is_convex)
        a = analyze(P, max_length=max_length)
        row.update(verdict=a.verdict, reason=a.reason, n_pairs=a.n_pairs)
        if a.cycle is not None:
            row.update(
                cycle=list(a.cycle.edges),
                direction=a.cycle.direction,
                rotation_per_lap=a.cycle.rotation_per_lap,
                slack=a.cycle.slack,
            )
    except FingertrackError as e:
        row["error"] = _error_text(e)
    row["seconds"] = time.perf_counter() - start
    return row, a


def _rows(items: Iterable[Item], max_length: int) -> Iterator[dict[str, Any]]:
    for item in items:
        if item.error is not None:
            row: dict[str, Any] = dict.fromkeys(FIELDS)
            row.update(id=item.id, source=item.source, error=item.error, seconds=0.0)
            yield row
        else:
            yield analyse_polygon(item.id, item.source, item.data, max_length)[0]


# ---------------------------------------------------------------------------- output
def _cell(value: Any) -> str:
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.6g}" if math.isfinite(value) else str(value)
    if isinstance(value, (list, tuple)):
        return " ".join(_cell(v) for v in value)
    return str(value)


def render_table(rows: Sequence[dict[str, Any]], columns: Sequence[str]) -> str:
    """Rows as an aligned text table (``-`` for missing values).

    Examples
    --------
    >>> print(render_table([{"id": "a", "n": 3}, {"id": "bb", "n": None}], ["id", "n"]))
    id  n
    --  -
    a   3
    bb  -
    """
    cells = [[_cell(r.get(c)) for c in columns] for r in rows]
    widths = [max([len(c)] + [len(row[k]) for row in cells]) for k, c in enumerate(columns)]
    lines = ["  ".join(c.ljust(w) for c, w in zip(columns, widths, strict=True)).rstrip()]
    lines.append("  ".join("-" * w for w in widths))
    lines += [
        "  ".join(v.ljust(w) for v, w in zip(row, widths, strict=True)).rstrip() for row in cells
    ]
    return "\n".join(lines)


def _jsonable(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    return value


def _write(rows: list[dict[str, Any]], fmt: str, out: Any) -> None:
    if fmt == "table":
        out.write(render_table(rows, TABLE_COLUMNS) + "\n")
    elif fmt == "json":
        clean = [{k: _jsonable(v) for k, v in r.items()} for r in rows]
        out.write(json.dumps(clean, indent=2) + "\n")
    elif fmt == "jsonl":
        for r in rows:
            out.write(json.dumps({k: _jsonable(v) for k, v in r.items()}) + "\n")
    else:
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(FIELDS)
        for r in rows:
            writer.writerow(_csv_cells(r))


# ---------------------------------------------------------------------------- commands
@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="fingertrack", prog_name="fingertrack")
def main() -> None:
    """fingertrack: can a polygon be rotated robustly forever by finger tracking?"""


def _fmt_point(p: Sequence[float]) -> str:
    return f"({p[0]:.6g}, {p[1]:.6g})"


def _certificate_text(name: str, a: Analysis) -> str:
    """A few lines describing an analysis: the verdict's reason, or the cycle and its
    finger schedule."""
    if a.cycle is None:
        return f"{name}: {a.verdict} ({a.reason}): {a.reason_text}"
    c = a.cycle
    lines = [
        f"{name}: {a.verdict}: robust {len(c)}-cycle on edges {list(c.edges)}, object turns "
        f"{c.direction}, {c.rotation_per_lap:.6g} rad per lap, slack {c.slack:.3g}, "
        f"{c.fingers} fingers"
    ]
    for k, s in enumerate(c.schedule):
        f0, f1 = s.fixed
        lines.append(
            f"  step {k}: fixed f{f0.finger} on e{f0.edge} at {_fmt_point(f0.point)}"
            f" and f{f1.finger} on e{f1.edge} at {_fmt_point(f1.point)}, tracker"
            f" f{s.tracker.finger} on e{s.tracker.edge}; turn {c.step_angles[k]:.6g} rad about"
            f" {_fmt_point(c.apexes[k])}; release f{s.release}"
        )
    return "\n".join(lines)


def _draw_demo(path: Path, parts: dict[str, tuple[Polygon, Analysis]]) -> None:
    """One panel per part: the polygon, its strict pairs (chords between edge midpoints)
    and the certified cycle (grip centres and apexes)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(parts), figsize=(4 * len(parts), 4))
    for ax, (name, (P, a)) in zip(np.atleast_1d(axes), parts.items(), strict=True):
        v = np.vstack([P.vertices, P.vertices[:1]])
        ax.fill(v[:, 0], v[:, 1], color="#dde6f0", edgecolor="#334", linewidth=1.2)
        mid = (P.vertices + np.roll(P.vertices, -1, axis=0)) / 2
        for i, j in a.graph.edges:
            ax.plot(*zip(mid[i], mid[j], strict=True), color="#999", linewidth=0.8, ls="--")
        if a.cycle is not None:
            g = np.vstack([a.cycle.grip_centres, a.cycle.grip_centres[:1]])
            ax.plot(g[:, 0], g[:, 1], "o-", color="#c33", markersize=4, linewidth=1)
            ax.plot(a.cycle.apexes[:, 0], a.cycle.apexes[:, 1], "x", color="#36c")
        ax.set_title(f"{name}\n{a.verdict}", fontsize=9)
        ax.set_aspect("equal")
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _animate_demo(path: Path, P: Polygon, a: Analysis) -> None:
    """A GIF of one lap of the certified cycle, replayed (world frame)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation, PillowWriter

    from fingertrack.replay import replay

    assert a.cycle is not None
    T = replay(P, a.cycle, laps=1, samples_per_step=12)
    fig, ax = plt.subplots(figsize=(4, 4))
    c, s = np.cos(T.phi), np.sin(T.phi)
    world = (
        np.einsum(
            "nij,kj->nki", np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], 1), P.vertices
        )
        + T.t[:, None, :]
    )
    lo, hi = world.reshape(-1, 2).min(0), world.reshape(-1, 2).max(0)
    pad = 0.1 * float((hi - lo).max())
    (outline,) = ax.plot([], [], color="#334")
    (fingers,) = ax.plot([], [], "o", color="#c33")
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_aspect("equal")
    ax.axis("off")

    def frame(k: int) -> tuple[Any, ...]:
        w = np.vstack([world[k], world[k][:1]])
        outline.set_data(w[:, 0], w[:, 1])
        fingers.set_data(T.contacts[k][:, 0], T.contacts[k][:, 1])
        return outline, fingers

    anim = FuncAnimation(fig, frame, frames=len(T.phi), blit=True)
    anim.save(path, writer=PillowWriter(fps=12))
    plt.close(fig)


@main.command()
@click.option(
    "--out",
    type=click.Path(file_okay=False, path_type=Path),
    default=None,
    help="Directory for the results: demo.json, demo.png and demo.gif.",
)
@click.option("--max-length", default=9, show_default=True, help="Longest cycle searched.")
def demo(out: Path | None, max_length: int) -> None:
    """Analyse the built-in example parts; print verdicts and certificates."""
    rows = []
    parts: dict[str, tuple[Polygon, Analysis]] = {}
    for name, make in DEMO_PARTS.items():
        P = Polygon(make())
        row, a = analyse_polygon(name, "demo", P, max_length)
        rows.append(row)
        if a is not None:
            parts[name] = (P, a)
    click.echo("Can each part be rotated robustly forever by finger tracking?\n")
    click.echo(render_table(rows, [c for c in TABLE_COLUMNS if c != "error"]))
    click.echo("\nCertificates and proofs (edges in canonical CCW order):")
    for name, (_, a) in parts.items():
        click.echo(_certificate_text(name, a))
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        doc = {
            "rows": [{k: _jsonable(v) for k, v in r.items()} for r in rows],
            "polygons": {name: P.vertices.tolist() for name, (P, _) in parts.items()},
            "analyses": {name: a.to_dict() for name, (_, a) in parts.items()},
        }
        (out / "demo.json").write_text(json.dumps(doc, indent=2) + "\n", encoding="utf-8")
        _draw_demo(out / "demo.png", parts)
        first = next(((P, a) for P, a in parts.values() if a.cycle is not None), None)
        written = ["demo.json", "demo.png"]
        if first is not None:
            _animate_demo(out / "demo.gif", *first)
            written.append("demo.gif")
        click.echo(f"\nwrote {', '.join(str(out / w) for w in written)}")
    if any(r["error"] for r in rows):
        sys.exit(1)


@main.command()
@click.argument("inputs", nargs=-1, required=True, type=click.Path(path_type=Path))
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    required=True,
    help="Output file: .jsonl or .csv (one row per polygon).",
)
@click.option("--workers", type=click.IntRange(min=1), default=None, help="Threads (all cores).")
@click.option("--id-field", default="id", show_default=True, help="GeoJSON id property.")
@click.option("--max-length", default=9, show_default=True, help="Longest cycle searched.")
@click.option("--chunk", default=10000, show_default=True, help="Polygons per parallel batch.")
def batch(
    inputs: tuple[Path, ...],
    output: Path,
    workers: int | None,
    id_field: str,
    max_length: int,
    chunk: int,
) -> None:
    """Analyse every polygon of INPUT... at scale; stream one row per polygon to OUTPUT.

    A bad polygon never stops the batch: its row carries the error.
    """
    suffix = output.suffix.lower()
    if suffix not in (".jsonl", ".csv"):
        raise click.UsageError(f"the output must end in .jsonl or .csv, got {output.name!r}")
    items = [item for path in inputs for item in read_polygons(path, id_field)]
    failed = 0
    with output.open("w", encoding="utf-8", newline="") as out:
        writer = None
        if suffix == ".csv":
            writer = csv.writer(out, lineterminator="\n")
            writer.writerow(FIELDS)
        bar = tqdm(total=len(items), unit="polygon", disable=not sys.stderr.isatty())
        for start in range(0, len(items), max(1, chunk)):
            rows = _batch_rows(items[start : start + max(1, chunk)], workers, max_length)
            for row in rows:
                failed += row["error"] is not None
                if writer is None:
                    out.write(json.dumps({k: _jsonable(v) for k, v in row.items()}) + "\n")
                else:
                    writer.writerow(_csv_cells(row))
            bar.update(len(rows))
        bar.close()
    click.echo(
        f"{len(items) - failed} of {len(items)} polygon(s) analysed; wrote {output}", err=True
    )
    if failed:
        sys.exit(1)


def _batch_rows(items: list[Item], workers: int | None, max_length: int) -> list[dict[str, Any]]:
    """Rows of one chunk: the readable rings go to :func:`fingertrack.analyze_batch`."""
    rings: list[np.ndarray] = []
    slots: list[int] = []
    rows: list[dict[str, Any]] = []
    for item in items:
        row: dict[str, Any] = dict.fromkeys(FIELDS)
        row.update(id=item.id, source=item.source, error=item.error)
        if item.error is None:
            data = item.data.vertices if isinstance(item.data, Polygon) else item.data
            try:
                ring = as_coordinates(data)
            except FingertrackError as e:
                row["error"] = _error_text(e)
            else:
                if (ring.ndim == 2 and ring.shape[1] == 2) or ring.size == 0:
                    slots.append(len(rows))
                    rings.append(ring.reshape(-1, 2))
                else:  # a bad shape would spoil the whole chunk: the extension names it
                    row["error"] = _shape_error(ring)
        if row["error"] is not None:
            row["seconds"] = 0.0
        rows.append(row)
    if rings:
        b = analyze_batch(rings, workers=workers, max_length=max_length)
        for k, cell in zip(slots, b.to_list(), strict=True):
            rows[k].update(
                n=cell["n"],
                convex=cell["convex"],
                verdict=None if cell["error"] else cell["verdict"],
                cycle=cell["cycle"],
                rotation_per_lap=cell["rotation_per_lap"],
                slack=cell["slack"],
                n_pairs=cell["n_pairs"],
                seconds=cell["seconds"],
                error=cell["error"],
            )
    return rows


def _shape_error(ring: np.ndarray) -> str:
    try:
        Polygon(ring)
    except FingertrackError as e:
        return _error_text(e)
    return "InvalidInputError: not an (n, 2) array"  # pragma: no cover - Polygon raised


def _csv_cells(row: dict[str, Any]) -> list[Any]:
    return ["" if row.get(c) is None else _cell(row[c]) if c == "cycle" else row[c] for c in FIELDS]


@main.command("analyze")
@click.argument("files", nargs=-1, required=True, type=click.Path(path_type=Path))
@click.option(
    "--format",
    "fmt",
    type=click.Choice(["table", "json", "jsonl", "csv"]),
    default="table",
    show_default=True,
    help="Output format.",
)
@click.option(
    "--id-field",
    default="id",
    show_default=True,
    help="GeoJSON property naming a feature that has no id.",
)
@click.option("--max-length", default=9, show_default=True, help="Longest cycle searched.")
def analyze_command(files: tuple[Path, ...], fmt: str, id_field: str, max_length: int) -> None:
    """Analyse the polygons in FILE... (JSON, GeoJSON, WKT or CSV)."""
    items = [item for path in files for item in read_polygons(path, id_field)]
    rows = list(_rows(items, max_length))
    out = click.get_text_stream("stdout")
    _write(rows, fmt, out)
    failed = sum(1 for r in rows if r["error"])
    if failed:
        click.echo(f"{failed} of {len(rows)} polygon(s) failed", err=True)
        sys.exit(1)
