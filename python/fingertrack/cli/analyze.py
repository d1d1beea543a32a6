"""``fingertrack analyze``: a readable table (or JSON, JSONL, CSV) of the polygons of files."""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import click

from fingertrack.cli._common import _rows, _write, analysis_options
from fingertrack.io import iter_polygons

__all__ = ["analyze_command"]


@click.command("analyze")
@click.argument("files", nargs=-1, required=True, type=click.Path(path_type=Path))
@click.option(
    "--format",
    "fmt",
    type=click.Choice(["table", "json", "jsonl", "csv"]),
    default="table",
    show_default=True,
    help="Output format (jsonl and csv rows are printed as they are computed).",
)
@analysis_options
def analyze_command(
    files: tuple[Path, ...], fmt: str, id_field: str, max_length: int, budget: int | None
) -> None:
    """Analyse the polygons in FILE... (JSON, GeoJSON, JSON lines, WKT or CSV files,
    directories, or - for the standard input).

    One row per polygon, with its verdict and certificate, or its error (naming the file
    and the line or feature). Exit status 0 when every polygon was analysed, 1 when some
    failed, 2 for a usage error.
    """
    counts = {"rows": 0, "failed": 0}

    def counted() -> Iterator[dict[str, Any]]:
        for row in _rows(iter_polygons(files, id_field), max_length, budget):
            counts["rows"] += 1
            counts["failed"] += row["error"] is not None
            yield row

    try:
        _write(counted(), fmt, sys.stdout)
        sys.stdout.flush()
    except BrokenPipeError:  # e.g. `fingertrack analyze big.csv | head`: stop quietly
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        sys.exit(1)
    if counts["failed"]:
        click.echo(f"{counts['failed']} of {counts['rows']} polygon(s) failed", err=True)
        sys.exit(1)
