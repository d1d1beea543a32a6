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

import click

from fingertrack.cli._common import FIELDS, TABLE_COLUMNS, analyse_polygon, render_table
from fingertrack.cli.analyze import analyze_command
from fingertrack.cli.batch import batch
from fingertrack.cli.demo import DEMO_PARTS, demo
from fingertrack.io import read_polygons

__all__ = [
    "DEMO_PARTS",
    "FIELDS",
    "TABLE_COLUMNS",
    "analyse_polygon",
    "main",
    "read_polygons",
    "render_table",
]


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="fingertrack", prog_name="fingertrack")
def main() -> None:
    """fingertrack: can a polygon be rotated robustly forever by finger tracking?"""


main.add_command(demo)
main.add_command(analyze_command)
main.add_command(batch)
