"""The ``fingertrack`` command line (also ``python -m fingertrack``), SPEC 10.

Commands (every option in ``docs/cli.md``)
------------------------------------------
``fingertrack demo [--out DIR]``
    The main job on built-in example parts: prints a table of results (and writes them,
    with figures, to ``DIR``).
``fingertrack analyze FILE... [--format table|json|jsonl|csv] [--id-field NAME]``
    Analyses the polygons of each file (or directory): JSON (``[[x, y], ...]`` or a list
    of such rings), GeoJSON (geometry, Feature, FeatureCollection), WKT (one ``POLYGON`` per
    line, or a ``GEOMETRYCOLLECTION``) or CSV (columns ``id,x,y``); see
    :mod:`fingertrack.io`.
``fingertrack batch INPUT... -o OUT.jsonl|OUT.csv [--workers N] [--resume] [--scheduler ADDR]``
    The same at scale: streamed, in parallel, one row per polygon written to ``OUT``.

Exit status: 0 when every polygon was analysed, 1 when some polygon (or file) failed, 2 for
a usage error (3 when ``batch`` stops for another reason than the data, 130 when it is
interrupted). Bad data never gives a traceback: it gives
a row with its error, ``"ClassName: FILE:LINE: reason"`` (or ``FILE#feature K``).
"""

from __future__ import annotations

import click

from fingertrack.cli._common import (
    BATCH_FIELDS,
    FIELDS,
    TABLE_COLUMNS,
    analyse_polygon,
    render_table,
)
from fingertrack.cli.analyze import analyze_command
from fingertrack.cli.batch import EXIT_ABORTED, EXIT_INTERRUPTED, batch
from fingertrack.cli.demo import DEMO_PARTS, demo
from fingertrack.cli.figures import animate_command, draw_command, random_command
from fingertrack.io import read_polygons

__all__ = [
    "BATCH_FIELDS",
    "DEMO_PARTS",
    "EXIT_ABORTED",
    "EXIT_FAILED",
    "EXIT_INTERRUPTED",
    "EXIT_OK",
    "EXIT_USAGE",
    "FIELDS",
    "TABLE_COLUMNS",
    "analyse_polygon",
    "main",
    "read_polygons",
    "render_table",
]

#: Exit statuses of every command (documented in docs/cli.md).
EXIT_OK = 0
EXIT_FAILED = 1
EXIT_USAGE = 2


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="fingertrack", prog_name="fingertrack")
def main() -> None:
    """fingertrack: can a polygon be rotated robustly forever by finger tracking?

    Exit status: 0 all polygons analysed, 1 some failed (their rows carry the error), 2 usage
    error, 3 batch stopped (output unwritable, scheduler failed), 130 interrupted.
    """


main.add_command(demo)
main.add_command(analyze_command)
main.add_command(batch)
main.add_command(draw_command)
main.add_command(animate_command)
main.add_command(random_command)
