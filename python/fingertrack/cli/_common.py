"""Shared pieces of the commands: the row fields, one polygon's row, tables and writers."""

from __future__ import annotations

import csv
import json
import math
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from typing import Any, TypeVar

import click
import numpy as np

from fingertrack.analysis import Analysis, analyze
from fingertrack.errors import FingertrackError
from fingertrack.geometry import Polygon
from fingertrack.io import Item, _error_text

__all__ = ["BATCH_FIELDS", "FIELDS", "TABLE_COLUMNS", "analyse_polygon", "render_table"]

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

#: Row fields of ``batch`` output, in order (SPEC 10): the batch engine gives no ``reason``
#: nor ``direction`` (``analyze`` does).
BATCH_FIELDS = (
    "id",
    "source",
    "n",
    "convex",
    "verdict",
    "cycle",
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


# ---------------------------------------------------------------------------- analysis
def analyse_polygon(
    ident: str,
    source: str,
    data: Any,
    max_length: int = 9,
    location: str = "",
    budget: int | None = None,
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
    location : str, optional
        Where the polygon is (``FILE:LINE``, ``FILE#feature K``), named in its error.
    budget : int, optional
        Expansion budget of the cycle search (see :func:`fingertrack.analyze`).

    Returns
    -------
    row : dict
        ``error`` is None when the polygon was analysed, else
        ``"ClassName: LOCATION: message"`` (``"ClassName: message"`` without a location).
    analysis : Analysis or None
        None when the polygon failed.

    Examples
    --------
    >>> row, a = analyse_polygon("t", "-", [[0, 0], [6, 0], [2, 5]])
    >>> row["n"], row["convex"], row["verdict"], row["cycle"], row["error"]
    (3, True, 'rotatable', [0, 2, 1], None)
    >>> analyse_polygon("bad", "-", [[0, 0], [1, 1]], location="f.wkt:3")[0]["error"]
    'TooFewVerticesError: f.wkt:3: polygon needs at least 3 vertices, got 2'
    """
    row: dict[str, Any] = dict.fromkeys(FIELDS)
    row.update(id=ident, source=source)
    start = time.perf_counter()
    a = None
    try:
        P = data if isinstance(data, Polygon) else Polygon(data)
        row.update(n=P.n, convex=P.is_convex)
        a = analyze(P, max_length=max_length, budget=budget)
        row.update(verdict=a.verdict, reason=a.reason, n_pairs=a.n_pairs)
        if a.cycle is not None:
            row.update(
                cycle=list(a.cycle.edges),
                direction=a.cycle.direction,
                rotation_per_lap=a.cycle.rotation_per_lap,
                slack=a.cycle.slack,
            )
    except FingertrackError as e:
        row["error"] = _one_line(_error_text(e, location))
    row["seconds"] = time.perf_counter() - start
    return row, a


def _one_line(text: str) -> str:
    """Error texts stay on one line (one output row is one line of JSONL or CSV)."""
    return " ".join(text.splitlines())


def _rows(
    items: Iterable[Item], max_length: int, budget: int | None = None
) -> Iterator[dict[str, Any]]:
    """``analyze`` rows of items, one at a time."""
    for item in items:
        if item.error is not None:
            row: dict[str, Any] = dict.fromkeys(FIELDS)
            row.update(id=item.id, source=item.source, error=_one_line(item.error), seconds=0.0)
            yield row
        else:
            yield analyse_polygon(
                item.id, item.source, item.data, max_length, item.location, budget
            )[0]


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


def _json_row(row: dict[str, Any]) -> str:
    """One row as a line of JSON: NaN and infinities become null, numpy scalars numbers."""
    try:
        return json.dumps(row, allow_nan=False)  # the common case: plain finite values
    except (TypeError, ValueError):
        return json.dumps({k: _jsonable(v) for k, v in row.items()})


def _write(rows: Iterable[dict[str, Any]], fmt: str, out: Any) -> None:
    """Write rows as a table, a JSON list, JSON lines or CSV; JSONL and CSV rows are written
    as they come (the table and the JSON list need them all)."""
    if fmt == "table":
        out.write(render_table(list(rows), TABLE_COLUMNS) + "\n")
    elif fmt == "json":
        clean = [{k: _jsonable(v) for k, v in r.items()} for r in rows]
        out.write(json.dumps(clean, indent=2) + "\n")
    elif fmt == "jsonl":
        for r in rows:
            out.write(_json_row(r) + "\n")
    else:
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(FIELDS)
        for r in rows:
            writer.writerow(_csv_cells(r, FIELDS))


def _csv_cells(row: dict[str, Any], fields: Sequence[str] = FIELDS) -> list[Any]:
    """A row's CSV cells: empty for missing values, the cycle as space-separated edges."""
    return [
        "" if row.get(c) is None else _cell(row[c]) if c == "cycle" else _jsonable(row[c])
        for c in fields
    ]


_F = TypeVar("_F", bound=Callable[..., Any])


def analysis_options(f: _F) -> _F:
    """The options every analysing command shares: ``--id-field``, ``--max-length`` and
    ``--budget``."""
    f = click.option(
        "--budget",
        type=click.IntRange(min=1, max=2**64 - 1),
        default=None,
        help="Expansion budget of the cycle search, at most 2**64 - 1 (verdict unknown when "
        "it runs out).",
    )(f)
    f = click.option(
        "--max-length",
        type=click.IntRange(min=1),
        default=9,
        show_default=True,
        help="Longest cycle searched.",
    )(f)
    return click.option(
        "--id-field",
        default="id",
        show_default=True,
        help="GeoJSON property naming a feature that has no id (also a CSV id column).",
    )(f)
