"""Reading polygons from files: JSON, GeoJSON, WKT and CSV (SPEC 10).

Each reader yields :class:`Item` records (an id, the source and the data, or the error met
while reading that record): a malformed record never stops the others.
"""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fingertrack.errors import FingertrackError
from fingertrack.geometry import Polygon, _exterior_of_geojson

__all__ = ["Item", "read_polygons"]


def _error_text(e: BaseException) -> str:
    return f"{type(e).__name__}: {e}"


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
