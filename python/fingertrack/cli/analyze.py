"""``fingertrack analyze``: a readable table (or JSON, JSONL, CSV) of the polygons of files."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from fingertrack.cli._common import _rows, _write
from fingertrack.io import read_polygons

__all__ = ["analyze_command"]


@click.command("analyze")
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
