"""Reading polygons from files and streams: JSON, GeoJSON, WKT and CSV (SPEC 2, 10).

Every reader is a generator of :class:`Item` records, one per polygon, produced lazily: a
WKT or CSV file is read line by line (a file of any size takes memory for one record at a
time), a JSON or GeoJSON file is parsed whole. A malformed record never stops the others:
it becomes an item whose ``error`` names the class of the error, where it is and why::

    InvalidInputError: parts.wkt:7: malformed WKT point 2: '1 x' (expected 'x y')
    InvalidInputError: parts.geojson#feature 3: GeoJSON Feature has no geometry

Formats (the file's extension chooses; other extensions, and the standard input given as
``-``, are sniffed from the first bytes):

``.json``
    One ring ``[[x, y], ...]``, a list of rings, or any GeoJSON object (below). Items are
    named ``FILE:K`` (``K`` the ring's index) and located ``FILE#ring K``.
``.geojson``
    A Polygon geometry, a Feature, a FeatureCollection or a GeometryCollection (only Polygon
    geometries; holes are an error). Ids come from ``Feature.id``, else from the property
    named by `id_field`, else ``FILE:K``; items are located ``FILE#feature K``.
``.ndjson``, ``.geojsonl``, ``.geojsons``
    JSON lines: one ring, Polygon geometry or Feature per line (GeoJSON Text Sequences
    too), read line by line; named as GeoJSON (else ``FILE:K``), located ``FILE:LINE``.
``.wkt`` (also ``.txt``)
    One ``POLYGON`` per record, a record being a line (or several lines, while its
    parentheses are open); a ``GEOMETRYCOLLECTION`` of polygons gives one item per member,
    a ``MULTIPOLYGON`` of one part is its polygon, a PostGIS ``SRID=...;`` prefix is dropped.
    Blank lines and lines starting with ``#`` are skipped. Items are named ``FILE:K`` (``K``
    counts the polygons of the file from 0) and located ``FILE:LINE`` (1-based).
``.csv``
    A header with the columns ``id``, ``x``, ``y`` (any order, other columns ignored), then
    one row per vertex. **The rows of one polygon must be contiguous** (that is what lets a
    big file stream); an id met again after another id is an error item naming the line.

Examples
--------
>>> import io
>>> from fingertrack.io import iter_csv, iter_wkt
>>> text = "id,x,y\\na,0,0\\na,6,0\\na,2,5\\nb,0,0\\nb,x,1\\n"
>>> [(it.id, it.data, it.error) for it in iter_csv(io.StringIO(text), "t.csv")]
... # doctest: +NORMALIZE_WHITESPACE
[('a', [[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]], None),
 ('b', None, "InvalidInputError: t.csv:6: x = 'x' is not a number")]
>>> lines = ["POLYGON ((0 0, 6 0, 2 5, 0 0))", "POLYGON ((0 0, 1 x))"]
>>> [(it.id, it.error) for it in iter_wkt(lines, "t.wkt")]
... # doctest: +NORMALIZE_WHITESPACE
[('t.wkt:0', None),
 ('t.wkt:1', "InvalidInputError: t.wkt:2: malformed WKT point 1: '1 x' (expected 'x y')")]
"""

from __future__ import annotations

import csv
import itertools
import json
import re
import sys
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fingertrack.errors import FingertrackError, InvalidInputError
from fingertrack.geometry import _exterior_of_geojson, _parse_wkt

__all__ = [
    "SUFFIXES",
    "Item",
    "expand_inputs",
    "iter_csv",
    "iter_file",
    "iter_geojson",
    "iter_json_lines",
    "iter_polygons",
    "iter_wkt",
    "read_polygons",
]

#: File extensions read by :func:`iter_polygons` when it expands a directory, and their format.
SUFFIXES: dict[str, str] = {
    ".json": "json",
    ".geojson": "json",
    ".ndjson": "jsonseq",
    ".geojsonl": "jsonseq",
    ".geojsons": "jsonseq",
    ".wkt": "wkt",
    ".txt": "wkt",
    ".csv": "csv",
}


def _error_text(e: BaseException, location: str | None = None) -> str:
    """``"ClassName: LOCATION: message"`` (or ``"ClassName: message"`` without a location)."""
    if location:
        return f"{type(e).__name__}: {location}: {e}"
    return f"{type(e).__name__}: {e}"


def _located(cls: str, location: str, reason: str) -> str:
    return f"{cls}: {location}: {reason}"


@dataclass
class Item:
    """One polygon read from an input.

    Attributes
    ----------
    id : str
        The polygon's id (see the module's docs for how each format names it).
    source : str
        The file (or stream name) it came from.
    data : list of [x, y], Polygon or None
        The ring (not validated yet: the analysis validates it), or None after an error.
    error : str or None
        ``"ClassName: LOCATION: reason"`` when the record could not be read.
    location : str
        Where the record is: ``FILE:LINE``, ``FILE#feature K`` or ``FILE#ring K``.
    """

    id: str
    source: str
    data: Any = None
    error: str | None = None
    location: str = ""


# ---------------------------------------------------------------------------- GeoJSON / JSON
def _is_ring(obj: Any) -> bool:
    """Whether a JSON value is one ring (a list of points), not a list of rings."""
    return not (
        isinstance(obj, list)
        and obj
        and isinstance(obj[0], list)
        and obj[0]
        and isinstance(obj[0][0], list)
    )


def iter_geojson(obj: Any, source: str = "<data>", id_field: str = "id") -> Iterator[Item]:
    """The polygons of a parsed JSON value: GeoJSON or coordinate lists.

    Parameters
    ----------
    obj : dict, list, or an object with ``__geo_interface__``
        A GeoJSON Polygon geometry, Feature, FeatureCollection or GeometryCollection; one
        ring ``[[x, y], ...]``; a list of rings; a list of GeoJSON objects; or anything with
        a ``__geo_interface__`` (a shapely geometry, a fingertrack Polygon, a geopandas
        GeoDataFrame, which gives a FeatureCollection).
    source : str
        The name of the input, used in ids, locations and errors.
    id_field : str, default "id"
        The property naming a Feature that has no ``id``.

    Yields
    ------
    Item

    Examples
    --------
    >>> ring = [[0, 0], [6, 0], [2, 5], [0, 0]]
    >>> fc = {"type": "FeatureCollection", "features": [
    ...     {"type": "Feature", "id": 7, "geometry": {"type": "Polygon", "coordinates": [ring]}},
    ...     {"type": "Feature", "properties": {"id": "b"}, "geometry": None}]}
    >>> [(it.id, it.error) for it in iter_geojson(fc, "f.geojson")]
    ... # doctest: +NORMALIZE_WHITESPACE
    [('7', None), ('b', 'InvalidInputError: f.geojson#feature 1: GeoJSON Feature has no geometry')]
    >>> [it.id for it in iter_geojson([ring, ring], "r.json")]
    ['r.json:0', 'r.json:1']
    """
    geo = getattr(obj, "__geo_interface__", None)
    if isinstance(geo, Mapping):
        obj = geo
    elif isinstance(obj, list) and obj and hasattr(obj[0], "__geo_interface__"):
        obj = [getattr(m, "__geo_interface__", m) for m in obj]
    if isinstance(obj, Mapping):
        kind = obj.get("type")
        if kind in ("FeatureCollection", "GeometryCollection"):
            key, what = (
                ("features", "feature")
                if kind == "FeatureCollection"
                else ("geometries", "geometry")
            )
            members = obj.get(key)
            if not isinstance(members, list):
                loc = source
                yield Item(
                    source,
                    source,
                    error=_located("InvalidInputError", loc, f"a {kind} needs a {key!r} list"),
                    location=loc,
                )
                return
            for k, member in enumerate(members):
                yield _geojson_item(source, k, member, id_field, what)
            return
        yield _geojson_item(source, 0, obj, id_field, "feature")
        return
    if isinstance(obj, list) and obj and all(isinstance(m, Mapping) for m in obj):
        for k, member in enumerate(obj):
            yield _geojson_item(source, k, member, id_field, "feature")
        return
    if _is_ring(obj):
        yield Item(f"{source}:0", source, data=obj, location=f"{source}#ring 0")
        return
    for k, ring in enumerate(obj):
        yield Item(f"{source}:{k}", source, data=ring, location=f"{source}#ring {k}")


def _geojson_item(source: str, k: int, obj: Any, id_field: str, what: str) -> Item:
    ident = f"{source}:{k}"
    location = f"{source}#{what} {k}"
    if not isinstance(obj, Mapping):
        if what == "feature" and isinstance(obj, list):  # a ring inside a list of features
            return Item(ident, source, data=obj, location=location)
        reason = f"a GeoJSON object must be a JSON object, got {type(obj).__name__}"
        return Item(
            ident, source, error=_located("InvalidInputError", location, reason), location=location
        )
    if obj.get("id") is not None:
        ident = str(obj["id"])
    else:
        props = obj.get("properties")
        if isinstance(props, Mapping) and props.get(id_field) is not None:
            ident = str(props[id_field])
    geometry = obj.get("geometry") if obj.get("type") == "Feature" else obj
    if isinstance(geometry, Mapping) and geometry.get("type") == "MultiPolygon":
        parts = geometry.get("coordinates")
        if not (isinstance(parts, list) and len(parts) == 1):
            count = len(parts) if isinstance(parts, list) else 0
            reason = f"a MultiPolygon of {count} parts: fingertrack needs one polygon per record"
            error = _located("InvalidInputError", location, reason)
            return Item(ident, source, error=error, location=location)
        obj = {"type": "Polygon", "coordinates": parts[0]}  # one part: that polygon
    try:
        return Item(ident, source, data=_exterior_of_geojson(obj), location=location)
    except FingertrackError as e:
        return Item(ident, source, error=_error_text(e, location), location=location)


# ---------------------------------------------------------------------------- WKT
_WKT_KEYWORD = re.compile(
    r"^\s*(?:SRID\s*=\s*\d+\s*;\s*)?"
    r"(POLYGON|MULTIPOLYGON|GEOMETRYCOLLECTION|POINT|MULTIPOINT|LINESTRING|"
    r"MULTILINESTRING|LINEARRING|TRIANGLE|TIN|POLYHEDRALSURFACE)\b",
    re.I,
)
_WKT_COLLECTION = re.compile(
    r"^\s*GEOMETRYCOLLECTION\s*(?P<dim>ZM|Z|M)?\s*(?P<body>.*?)\s*$", re.I | re.S
)


def _split_members(inner: str) -> list[str]:
    """Split the body of a GEOMETRYCOLLECTION at its top-level commas."""
    members, depth, start = [], 0, 0
    for i, ch in enumerate(inner):
        if ch == "(":
            depth += 1
        elif ch == ")":
            depth -= 1
        elif ch == "," and depth == 0:
            members.append(inner[start:i])
            start = i + 1
    members.append(inner[start:])
    return [m.strip() for m in members]


_EWKT_SRID = re.compile(r"^\s*SRID\s*=\s*\d+\s*;", re.I)
_WKT_SIMPLE = re.compile(r"^\s*POLYGON\s*\(\s*\(([^()]*)\)\s*\)\s*$", re.I)


def _fast_ring(text: str) -> list[list[float]] | None:
    """The ring of a plain ``POLYGON ((x y, ...))`` of ASCII numbers, read fast; None for
    anything else (then the full parser reads it, or names what is wrong)."""
    m = _WKT_SIMPLE.match(text)
    if m is None:
        return None
    body = m.group(1)
    if not body.isascii() or "_" in body:  # float() would take 1_0 and non-ASCII digits
        return None
    points = []
    try:
        for point in body.split(","):
            x, y = point.split()
            points.append([float(x), float(y)])
    except ValueError:
        return None
    return points


_WKT_MULTI = re.compile(r"^\s*MULTIPOLYGON\s*\((?P<inner>.*)\)\s*$", re.I | re.S)


def _single_part(text: str) -> str:
    """A ``MULTIPOLYGON`` of one part as that ``POLYGON`` (others are left as they are,
    except a MULTIPOLYGON of several parts, an error)."""
    m = _WKT_MULTI.match(text)
    if m is None:
        return text
    parts = _split_members(m.group("inner"))
    if len(parts) != 1:
        raise InvalidInputError(
            f"a MULTIPOLYGON of {len(parts)} parts: fingertrack needs one polygon per record"
        )
    return "POLYGON " + parts[0]


def _wkt_records(lines: Iterable[str]) -> Iterator[tuple[int, str, str | None]]:
    """``(first line, text, error)`` of each WKT record: a record ends when its parentheses
    close; a line starting with a WKT keyword while a record is open starts a new record
    (the open one is an error: it was cut)."""
    text: list[str] = []
    start = depth = 0
    opened = False
    for line_no, line in enumerate(lines, start=1):
        stripped = line.strip()
        if not text and (not stripped or stripped.startswith("#")):
            continue
        if text and _WKT_KEYWORD.match(stripped):
            yield start, " ".join(text), "unbalanced parentheses (the record is cut short)"
            text = []
        if not text:
            start, depth, opened = line_no, 0, False
        text.append(stripped)
        opens = stripped.count("(")
        depth += opens - stripped.count(")")
        opened = opened or opens > 0
        if depth < 0:
            yield start, " ".join(text), "unbalanced parentheses (too many ')')"
            text = []
        elif depth == 0 and (opened or stripped.upper().endswith("EMPTY")):
            yield start, " ".join(text), None
            text = []
    if text:
        yield start, " ".join(text), "unbalanced parentheses (the record is cut short)"


def iter_wkt(lines: Iterable[str], source: str = "<data>") -> Iterator[Item]:
    """The polygons of WKT text, read record by record (see the module's docs).

    Parameters
    ----------
    lines : iterable of str
        The text's lines, e.g. an open file (read lazily).
    source : str
        The name of the input, used in ids, locations and errors.

    Yields
    ------
    Item
        Named ``SOURCE:K`` (the polygon's index), located ``SOURCE:LINE``.

    Examples
    --------
    >>> gc = "GEOMETRYCOLLECTION (POLYGON ((0 0, 6 0, 2 5, 0 0)), POINT (1 2))"
    >>> for it in iter_wkt([gc], "c.wkt"):
    ...     print(it.id, it.location, it.error)
    c.wkt:0 c.wkt:1 None
    c.wkt:1 c.wkt:1 InvalidInputError: c.wkt:1: member 1: expected a WKT POLYGON, got 'POINT (1 2)'
    """
    k = 0
    for line_no, text, problem in _wkt_records(lines):
        location = f"{source}:{line_no}"
        if problem is not None:
            error = _located("InvalidInputError", location, f"{problem}: {text[:60]!r}")
            yield Item(f"{source}:{k}", source, error=error, location=location)
            k += 1
            continue
        text = _EWKT_SRID.sub("", text, count=1)  # PostGIS EWKT: SRID=4326;POLYGON ...
        m = _WKT_COLLECTION.match(text)
        if m is None:
            members: list[tuple[str, str]] = [(location, text)]
        else:
            body = m.group("body")
            if m.group("dim"):
                reason = f"only 2-D WKT is supported, got GEOMETRYCOLLECTION {m.group('dim')}"
                error = _located("InvalidInputError", location, reason)
                yield Item(f"{source}:{k}", source, error=error, location=location)
                k += 1
                continue
            if body.upper() == "EMPTY":
                continue
            inner = body[1:-1] if body.startswith("(") and body.endswith(")") else body
            members = [
                (f"{location}: member {j}", member)
                for j, member in enumerate(_split_members(inner))
            ]
        for where, member in members:
            try:
                data = _fast_ring(member) or _parse_wkt(_single_part(member))
            except FingertrackError as e:
                yield Item(f"{source}:{k}", source, error=_error_text(e, where), location=location)
            else:
                yield Item(f"{source}:{k}", source, data=data, location=location)
            k += 1


def _parse_json(text: str | bytes, source: str, line: int | None = None) -> tuple[Any, str | None]:
    """``(value, None)``, or ``(None, error)`` for text that is not JSON (also too deep a
    nesting, an integer too long to convert, bytes that are not UTF-8), naming the line:
    the error's own, or `line` for the text of one line."""
    where = source if line is None else f"{source}:{line}"
    try:
        return json.loads(text), None
    except json.JSONDecodeError as e:
        where = f"{source}:{(line or 1) - 1 + e.lineno}"
        reason = f"invalid JSON: {e.msg} (column {e.colno})"
    except UnicodeDecodeError as e:
        reason = f"not UTF-8: {e}"
    except (ValueError, RecursionError) as e:
        reason = f"invalid JSON: {e}"
    return None, _located("InvalidInputError", where, reason)


# ---------------------------------------------------------------------------- JSON lines
def iter_json_lines(
    lines: Iterable[str], source: str = "<data>", id_field: str = "id"
) -> Iterator[Item]:
    """The polygons of JSON text sequences, one JSON value per line (newline-delimited JSON,
    GeoJSON Text Sequences: a leading record separator is dropped), read line by line.

    Each line is a ring ``[[x, y], ...]``, a GeoJSON Polygon geometry or a Feature; items
    are named by the Feature's id (or `id_field` property), else ``SOURCE:K`` (``K`` counts
    the records from 0), and located ``SOURCE:LINE``.

    Examples
    --------
    >>> lines = ['[[0, 0], [6, 0], [2, 5]]', "",
    ...          '{"type": "Feature", "id": "b", "geometry": null}', '[[0, 0], [6, 0],']
    >>> for it in iter_json_lines(lines, "s.ndjson"):
    ...     print(it.id, it.data, it.error)
    s.ndjson:0 [[0, 0], [6, 0], [2, 5]] None
    b None InvalidInputError: s.ndjson:3: GeoJSON Feature has no geometry
    s.ndjson:2 None InvalidInputError: s.ndjson:4: invalid JSON: Expecting value (column 17)
    """
    k = 0
    for line_no, line in enumerate(lines, start=1):
        text = line.strip().lstrip("\x1e").strip()
        if not text:
            continue
        location = f"{source}:{line_no}"
        value, error = _parse_json(text, source, line_no)
        if error is not None:
            yield Item(f"{source}:{k}", source, error=error, location=location)
        else:
            if isinstance(value, Mapping):
                item = _geojson_item(source, k, value, id_field, "feature")
                item.location = location
                if item.error is not None:  # name the line, not the record's index
                    item.error = item.error.replace(f"{source}#feature {k}", location, 1)
                yield item
            else:
                yield Item(f"{source}:{k}", source, data=value, location=location)
        k += 1


# ---------------------------------------------------------------------------- CSV
def iter_csv(lines: Iterable[str], source: str = "<data>", id_field: str = "id") -> Iterator[Item]:
    """The polygons of CSV text (columns ``id``, ``x``, ``y``), read row by row.

    The rows of one polygon must be contiguous; an id that comes back after another id is
    an error item naming the line. The item of a polygon is located at its first row.

    Parameters
    ----------
    lines : iterable of str
        The text's lines, e.g. a file opened with ``newline=""`` (read lazily).
    source : str
        The name of the input, used in locations and errors.
    id_field : str, default "id"
        The column of the ids, when the header has it (else ``id``).

    Yields
    ------
    Item
    """
    reader = csv.reader(lines)
    try:
        header = next(reader)
    except StopIteration:
        return
    names = [h.strip().lower() for h in header]
    key = id_field.strip().lower() if id_field.strip().lower() in names else "id"
    try:
        col = [names.index(c) for c in (key, "x", "y")]
    except ValueError:
        reason = f"the CSV header must have the columns id, x, y; got {header}"
        yield Item(source, source, error=_located("InvalidInputError", f"{source}:1", reason))
        return
    ci, cx, cy = col
    seen: set[str] = set()
    ident: str | None = None
    ring: list[list[float]] = []
    first_line = 0
    problem: str | None = None

    def finish() -> Item:
        assert ident is not None
        location = f"{source}:{first_line}"
        if problem is not None:
            return Item(ident, source, error=problem, location=location)
        return Item(ident, source, data=ring, location=location)

    while True:
        try:
            row = next(reader)
        except StopIteration:
            break
        except csv.Error as e:  # e.g. a NUL byte, a stray newline in a quoted field
            location = f"{source}:{reader.line_num}"
            reason = f"unreadable CSV row: {e}"
            if ident is not None and problem is None:
                problem = _located("InvalidInputError", location, reason)
            elif ident is None:
                yield Item(location, source, error=_located("InvalidInputError", location, reason))
            continue
        xs: str | None
        ys: str | None
        try:
            name, xs, ys = row[ci].strip(), row[cx], row[cy]
        except IndexError:  # a short row (or a blank line)
            if not row or all(not c.strip() for c in row):
                continue
            name = row[ci].strip() if len(row) > ci else ""
            xs = ys = None
        if name != ident:
            if not name and all(not c.strip() for c in row):
                continue  # a row of empty cells
            if ident is not None:
                yield finish()
                seen.add(ident)
            line_no = reader.line_num
            ident, ring, first_line, problem = name, [], line_no, None
            if name in seen:
                problem = _located(
                    "InvalidInputError",
                    f"{source}:{line_no}",
                    f"the rows of id {name!r} are not contiguous (a polygon's rows must be"
                    " consecutive)",
                )
            elif not name:
                problem = _located("InvalidInputError", f"{source}:{line_no}", "empty id")
        if problem is not None:
            continue
        if xs is None or ys is None:
            reason = f"expected {len(header)} fields, got {len(row)}"
            problem = _located("InvalidInputError", f"{source}:{reader.line_num}", reason)
            continue
        try:
            ring.append([float(xs), float(ys)])
        except ValueError:
            for axis, cell in (("x", xs), ("y", ys)):
                try:
                    float(cell)
                except ValueError:
                    reason = f"{axis} = {cell.strip()!r} is not a number"
                    problem = _located("InvalidInputError", f"{source}:{reader.line_num}", reason)
                    break
    if ident is not None:
        yield finish()


# ---------------------------------------------------------------------------- files
def _sniff(path: Path) -> str:
    """The format of a file with an unknown extension, from its first bytes."""
    with path.open("rb") as f:
        return _sniff_text(f.read(4096).decode("utf-8", errors="replace"))


def _sniff_text(head: str) -> str:
    """JSON if the text starts with ``[`` or ``{`` (JSON lines if its first line is a whole
    JSON value and another follows); CSV if its first line has a comma and ``id``; else
    WKT."""
    head = head.lstrip().removeprefix("\ufeff").lstrip("\x1e")
    if head[:1] in ("[", "{"):
        first, _, rest = head.partition("\n")
        if rest.lstrip().lstrip("\x1e")[:1] in ("[", "{"):
            try:
                json.loads(first)
            except ValueError:
                return "json"  # a value over several lines
            return "jsonseq"  # a whole value on the first line, another after it
        return "json"
    first = head.split("\n", 1)[0].lower()
    if "," in first and "id" in first and not _WKT_KEYWORD.match(first):
        return "csv"
    return "wkt"


def _iter_stdin(id_field: str, fmt: str | None) -> Iterator[Item]:
    """The polygons of the standard input (``-``), its format sniffed from its first two
    lines that are not blank."""
    src = "<stdin>"
    stream = sys.stdin
    head: list[str] = []
    filled = 0
    while filled < 2:
        line = stream.readline()
        if not line:
            break
        head.append(line)
        filled += bool(line.strip())
    if not filled:
        return
    fmt = fmt or _sniff_text("".join(head))
    lines = itertools.chain(head, stream)
    if fmt == "json":
        data, error = _parse_json("".join(lines), src)
        if error is not None:
            yield Item(src, src, error=error, location=src)
            return
        yield from iter_geojson(data, src, id_field)
    elif fmt == "csv":
        yield from iter_csv(lines, src, id_field)
    elif fmt == "jsonseq":
        yield from iter_json_lines(lines, src, id_field)
    else:
        yield from iter_wkt(lines, src)


def iter_file(path: Path | str, id_field: str = "id", fmt: str | None = None) -> Iterator[Item]:
    """The polygons of one file, lazily (see the module's docs for the formats).

    A file that cannot be read (missing, not UTF-8, not JSON) gives one error item.

    Parameters
    ----------
    path : path-like
        The file; ``-`` reads the standard input (source ``<stdin>``, format sniffed).
    id_field : str, default "id"
        GeoJSON property naming a feature that has no ``id``.
    fmt : {"json", "wkt", "csv"}, optional
        The format; by default from the extension (:data:`SUFFIXES`), else sniffed.

    Yields
    ------
    Item
    """
    if str(path) == "-":
        yield from _iter_stdin(id_field, fmt)
        return
    path = Path(path)
    src = str(path)
    try:
        if fmt is None:
            fmt = SUFFIXES.get(path.suffix.lower()) or _sniff(path)
        if fmt == "json":
            raw = path.read_bytes()
        else:
            # UTF-8, a byte order mark dropped; a byte that is not UTF-8 becomes U+FFFD and
            # spoils its own record only; line ends are kept (the csv module wants them)
            handle = path.open(encoding="utf-8-sig", errors="replace", newline="")
    except OSError as e:
        error = _located(type(e).__name__, src, f"cannot read: {e}")
        yield Item(src, src, error=error, location=src)
        return
    if fmt == "json":
        data, problem = _parse_json(raw, src)
        if problem is not None:
            yield Item(src, src, error=problem, location=src)
            return
        yield from iter_geojson(data, src, id_field)
        return
    with handle:
        if fmt == "csv":
            reader = iter_csv(handle, src, id_field)
        elif fmt == "jsonseq":
            reader = iter_json_lines(handle, src, id_field)
        else:
            reader = iter_wkt(handle, src)
        try:
            yield from reader
        except OSError as e:
            reason = f"cannot read further: {type(e).__name__}: {e}"
            yield Item(src, src, error=_located("InvalidInputError", src, reason), location=src)


def expand_inputs(inputs: Iterable[Path | str] | Path | str) -> Iterator[Path]:
    """The files of `inputs`: files as given, directories expanded to the files with a known
    extension (:data:`SUFFIXES`) below them, recursively, in sorted order (hidden files and
    directories skipped)."""
    if isinstance(inputs, (str, Path)):
        inputs = [inputs]
    for item in inputs:
        path = Path(item)
        if path.is_dir():
            found = [
                p
                for p in path.rglob("*")
                if p.suffix.lower() in SUFFIXES
                and not any(part.startswith(".") for part in p.relative_to(path).parts)
                and p.is_file()
            ]
            yield from sorted(found)
        else:
            yield path


def iter_polygons(
    inputs: Iterable[Path | str] | Path | str, id_field: str = "id"
) -> Iterator[Item]:
    """The polygons of any number of files and directories, lazily, in order.

    Parameters
    ----------
    inputs : path-like or iterable of path-like
        Files, or directories (expanded by :func:`expand_inputs`).
    id_field : str, default "id"
        GeoJSON property naming a feature that has no ``id``.

    Yields
    ------
    Item
        One per polygon; a malformed record, or a file that cannot be read, is an item with
        its ``error`` set.
    """
    for path in expand_inputs(inputs):
        yield from iter_file(path, id_field)


def read_polygons(path: Path | str, id_field: str = "id") -> list[Item]:
    """Every polygon of one file (or directory), as a list: ``list(iter_polygons(path))``.

    Examples
    --------
    >>> import json, tempfile, os
    >>> d = tempfile.mkdtemp()
    >>> p = os.path.join(d, "t.json")
    >>> with open(p, "w") as f:
    ...     json.dump([[[0, 0], [6, 0], [2, 5]], [[0, 0], [1, 1]]], f)
    >>> [item.data for item in read_polygons(p)]
    [[[0, 0], [6, 0], [2, 5]], [[0, 0], [1, 1]]]
    """
    return list(iter_polygons(path, id_field))
