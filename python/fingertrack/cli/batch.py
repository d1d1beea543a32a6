"""``fingertrack batch``: many polygons, in parallel, streamed to a JSONL or CSV file."""

from __future__ import annotations

import csv
import json
import sys
from pathlib import Path
from typing import Any

import click
import numpy as np
from tqdm import tqdm

from fingertrack.analysis import analyze_batch
from fingertrack.cli._common import FIELDS, _csv_cells, _jsonable
from fingertrack.errors import FingertrackError
from fingertrack.geometry import Polygon, as_coordinates
from fingertrack.io import Item, _error_text, read_polygons

__all__ = ["batch"]


@click.command()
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
