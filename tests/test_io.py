"""Readers of fingertrack.io and the Polygon formats (SPEC 2, 10): laziness, ids, located
errors, and never an exception for bad data."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import fingertrack as ft
from fingertrack.errors import InvalidInputError
from fingertrack.io import (
    Item,
    expand_inputs,
    iter_csv,
    iter_file,
    iter_geojson,
    iter_json_lines,
    iter_polygons,
    iter_wkt,
    read_polygons,
)

TRI = [[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]


class Lines:
    """An iterable of lines that counts how many were read."""

    def __init__(self, lines: list[str]) -> None:
        self.lines = lines
        self.read = 0

    def __iter__(self) -> Iterator[str]:
        for line in self.lines:
            self.read += 1
            yield line


# ---------------------------------------------------------------------------- laziness
def test_csv_and_wkt_are_read_lazily() -> None:
    rows = ["id,x,y\n"] + [f"{k},{x},{y}\n" for k in range(10_000) for x, y in TRI]
    lines = Lines(rows)
    items = iter_csv(lines, "big.csv")
    first = next(items)
    assert first.id == "0" and first.data == TRI
    assert lines.read <= 6  # the header, polygon 0 and the first row of polygon 1
    assert sum(1 for _ in items) == 9_999 and lines.read == len(rows)
    wkt = Lines([ft.Polygon(TRI).to_wkt() + "\n"] * 10_000)
    items = iter_wkt(wkt, "big.wkt")
    assert next(items).data == [*TRI, TRI[0]] and wkt.read == 1


def test_iter_polygons_is_lazy_over_files(tmp_path: Path) -> None:
    a = tmp_path / "a.json"
    a.write_text(json.dumps(TRI))
    b = tmp_path / "b.json"
    b.write_text(json.dumps(TRI))
    items = iter_polygons([a, b])
    assert next(items).source == str(a)
    b.unlink()  # not opened yet
    last = next(items)
    assert last.source == str(b) and last.error is not None
    assert last.error.startswith(f"FileNotFoundError: {b}: cannot read: ")


# ---------------------------------------------------------------------------- CSV
def test_csv_columns_in_any_order_and_extra_columns() -> None:
    text = ["name,y,x,id\n", "n,0,0,a\n", "n,0,6,a\n", "n,5,2,a\n", "\n", "n,1,1,b\n"]
    items = list(iter_csv(text, "t.csv"))
    assert [(i.id, i.data, i.location) for i in items] == [
        ("a", TRI, "t.csv:2"),
        ("b", [[1.0, 1.0]], "t.csv:6"),
    ]


@pytest.mark.parametrize(
    ("text", "error"),
    [
        (
            "id,x\na,1\n",
            "InvalidInputError: t.csv:1: the CSV header must have the columns id, x, y",
        ),
        ("id,x,y\na,1\n", "InvalidInputError: t.csv:2: expected 3 fields, got 2"),
        ("id,x,y\n,1,2\n", "InvalidInputError: t.csv:2: empty id"),
        ("id,x,y\na,1,2\na,1,\n", "InvalidInputError: t.csv:3: y = '' is not a number"),
    ],
)
def test_csv_errors_name_the_line(text: str, error: str) -> None:
    items = list(iter_csv(text.splitlines(keepends=True), "t.csv"))
    assert len(items) == 1 and items[0].data is None
    assert items[0].error is not None and items[0].error.startswith(error)


def test_csv_ids_must_be_contiguous() -> None:
    text = "id,x,y\na,0,0\na,1,0\nb,0,0\na,5,5\na,6,6\nc,1,1\n"
    items = list(iter_csv(text.splitlines(keepends=True), "t.csv"))
    assert [i.id for i in items] == ["a", "b", "a", "c"]
    assert items[2].error is not None and items[2].error.startswith(
        "InvalidInputError: t.csv:5: the rows of id 'a' are not contiguous"
    )
    assert items[3].data == [[1.0, 1.0]] and items[3].error is None


def test_empty_csv_has_no_polygons() -> None:
    assert list(iter_csv([], "t.csv")) == []


# ---------------------------------------------------------------------------- WKT
def test_wkt_records_lines_and_collections() -> None:
    P = ft.random_convex_polygon(7, seed=3)
    lines = [
        "# header comment",
        "POLYGON EMPTY",
        "POLYGON ((0 0,",
        "   6 0, 2 5, 0 0))",
        "GEOMETRYCOLLECTION EMPTY",
        f"GEOMETRYCOLLECTION ({P.to_wkt()}, POLYGON ((0 0, 6 0, 2 5, 0 0)))",
        "MULTIPOLYGON (((0 0, 1 0, 0 1, 0 0)), ((5 5, 6 5, 5 6, 5 5)))",
        "POLYGON ((0 0, 1 0, 0 1, 0 0)))",
        "GEOMETRYCOLLECTION Z (POLYGON Z ((0 0 0, 1 0 0, 0 1 0, 0 0 0)))",
        "POLYGON ((0 0, 1 0, 0 1, 0 0), (0.1 0.1, 0.2 0.1, 0.1 0.2, 0.1 0.1))",
    ]
    items = list(iter_wkt(lines, "t.wkt"))
    assert [i.id for i in items] == [f"t.wkt:{k}" for k in range(len(items))]
    assert [i.location for i in items] == [f"t.wkt:{n}" for n in (2, 3, 6, 6, 7, 8, 9, 10)]
    assert items[0].data == [] and items[1].data == [*TRI, TRI[0]]
    assert ft.Polygon(items[2].data) == P and items[3].data == [*TRI, TRI[0]]
    errors = [i.error for i in items[4:]]
    assert errors[0] == (
        "InvalidInputError: t.wkt:7: a MULTIPOLYGON of 2 parts: fingertrack needs one polygon"
        " per record"
    )
    assert errors[1] is not None and errors[1].startswith(
        "InvalidInputError: t.wkt:8: unbalanced parentheses (too many ')')"
    )
    assert errors[2] is not None and "only 2-D WKT" in errors[2]
    assert errors[3] is not None and errors[3].startswith(
        "InvalidInputError: t.wkt:10: polygon has 1 interior ring(s) (holes)"
    )


def test_wkt_cut_record_does_not_swallow_the_next() -> None:
    items = list(iter_wkt(["POLYGON ((0 0, 1 0", "POLYGON ((0 0, 6 0, 2 5, 0 0))"], "t"))
    assert items[0].error is not None and "cut short" in items[0].error
    assert items[1].data == [*TRI, TRI[0]] and items[1].location == "t:2"
    last = list(iter_wkt(["POLYGON ((0 0, 6 0, 2 5, 0 0))", "POLYGON ((0 0"], "t"))[-1]
    assert last.error is not None and last.error.startswith("InvalidInputError: t:2: unbalanced")


# ---------------------------------------------------------------------------- GeoJSON / JSON
def test_geojson_ids_and_kinds() -> None:
    g = ft.Polygon(TRI).to_geojson()
    fc = {
        "type": "FeatureCollection",
        "features": [
            {"type": "Feature", "id": 0, "properties": {"name": "x"}, "geometry": g},
            {"type": "Feature", "properties": {"name": "named"}, "geometry": g},
            {"type": "Feature", "properties": None, "geometry": g},
            {"type": "Feature", "geometry": {"type": "MultiPolygon", "coordinates": []}},
            17,
        ],
    }
    items = list(iter_geojson(fc, "f", id_field="name"))
    assert [i.id for i in items] == ["0", "named", "f:2", "f:3", "f:4"]
    assert [i.location for i in items] == [f"f#feature {k}" for k in range(5)]
    assert items[0].data == [*TRI, TRI[0]]
    assert items[3].error == (
        "InvalidInputError: f#feature 3: a MultiPolygon of 0 parts: fingertrack needs one"
        " polygon per record"
    )
    assert items[4].error == (
        "InvalidInputError: f#feature 4: a GeoJSON object must be a JSON object, got int"
    )
    gc = {"type": "GeometryCollection", "geometries": [g, {"type": "Point"}]}
    items = list(iter_geojson(gc, "c"))
    assert [i.location for i in items] == ["c#geometry 0", "c#geometry 1"]
    assert items[1].error is not None and items[1].error.startswith("InvalidInputError: c#geo")
    only = list(iter_geojson(g, "one"))
    assert [(i.id, i.location) for i in only] == [("one:0", "one#feature 0")]
    bad = list(iter_geojson({"type": "FeatureCollection"}, "e"))
    assert bad[0].error == "InvalidInputError: e: a FeatureCollection needs a 'features' list"
    assert [i.id for i in iter_geojson([g, g], "l")] == ["l:0", "l:1"]


def test_single_part_multipolygons_are_their_polygon() -> None:
    ring = [*TRI, TRI[0]]
    multi = {"type": "MultiPolygon", "coordinates": [[ring]]}
    feature = {"type": "Feature", "id": "m", "geometry": multi}
    assert [(i.id, i.data) for i in iter_geojson(feature, "f")] == [("m", ring)]
    two = {"type": "Feature", "geometry": {"type": "MultiPolygon", "coordinates": [[ring]] * 2}}
    (item,) = iter_geojson(two, "f")
    assert item.error is not None and "a MultiPolygon of 2 parts" in item.error
    holed = {"type": "MultiPolygon", "coordinates": [[ring, ring]]}
    (item,) = iter_geojson(holed, "f")
    assert item.error is not None and "interior ring" in item.error
    (item,) = iter_wkt(["MULTIPOLYGON (((0 0, 6 0, 2 5, 0 0)))"], "w")
    assert item.data == ring
    (item,) = iter_wkt(["MULTIPOLYGON (((0 0, 6 0, 2 5, 0 0), (1 1, 2 1, 1 2, 1 1)))"], "w")
    assert item.error is not None and "interior ring" in item.error


def test_json_rings() -> None:
    assert [(i.id, i.data) for i in iter_geojson(TRI, "s")] == [("s:0", TRI)]
    assert [i.location for i in iter_geojson([TRI, TRI], "s")] == ["s#ring 0", "s#ring 1"]
    assert [i.data for i in iter_geojson([], "s")] == [[]]


# ---------------------------------------------------------------------------- files
def test_files_sniffing_and_directories(tmp_path: Path) -> None:
    d = tmp_path / "d"
    (d / "sub").mkdir(parents=True)
    (d / ".hidden").mkdir()
    (d / "b.json").write_text(json.dumps(TRI))
    (d / "a.wkt").write_text("POLYGON ((0 0, 6 0, 2 5, 0 0))\n")
    (d / "sub" / "c.csv").write_text("id,x,y\nk,0,0\nk,6,0\nk,2,5\n")
    (d / ".hidden" / "x.json").write_text("[]")
    (d / "skip.md").write_text("#")
    assert [p.relative_to(d).as_posix() for p in expand_inputs(d)] == [
        "a.wkt",
        "b.json",
        "sub/c.csv",
    ]
    items = read_polygons(d)
    assert [i.id for i in items] == [f"{d / 'a.wkt'}:0", f"{d / 'b.json'}:0", "k"]
    for name, text in [("x.dat", json.dumps(TRI)), ("y.dat", "id,x,y\nk,0,0\n")]:
        (tmp_path / name).write_text(text)
    (tmp_path / "z.dat").write_text("POLYGON ((0 0, 6 0, 2 5, 0 0))")
    assert [i.data for i in iter_file(tmp_path / "x.dat")] == [TRI]
    assert [i.id for i in iter_file(tmp_path / "y.dat")] == ["k"]
    assert [i.id for i in iter_file(tmp_path / "z.dat")] == [f"{tmp_path / 'z.dat'}:0"]
    assert next(i.id for i in iter_file(tmp_path / "x.dat", fmt="wkt")).endswith(":0")
    w = tmp_path / "w.dat"  # JSON lines: a whole value on the first line, another after it
    w.write_text(json.dumps(TRI) + "\n" + json.dumps(TRI) + "\n")
    assert [(i.data, i.location) for i in iter_file(w)] == [(TRI, f"{w}:1"), (TRI, f"{w}:2")]
    v = tmp_path / "v.dat"  # one JSON value over several lines
    v.write_text(json.dumps([TRI, TRI], indent=1))
    assert [i.location for i in iter_file(v)] == [f"{v}#ring 0", f"{v}#ring 1"]


def test_unreadable_files_are_items(tmp_path: Path) -> None:
    bad = tmp_path / "bad.wkt"
    good = b"POLYGON ((0 0, 6 0, 2 5, 0 0))\n"
    bad.write_bytes(good + b"POLYGON ((0 0, 6 \xff0, 2 5, 0 0))\n" + good)
    items = list(iter_file(bad))  # a byte that is not UTF-8 spoils its own record only
    assert [i.error is None for i in items] == [True, False, True]
    assert items[1].error is not None and items[1].error.startswith(
        f"InvalidInputError: {bad}:2: malformed WKT point 1: '6 \ufffd0'"
    )
    bom = tmp_path / "bom.csv"  # a byte order mark and CRLF, as spreadsheets write
    bom.write_bytes(b"\xef\xbb\xbfid,x,y\r\na,0,0\r\na,6,0\r\na,2,5\r\n")
    assert [(i.id, i.data) for i in iter_file(bom)] == [("a", TRI)]
    latin = tmp_path / "latin.json"
    latin.write_bytes(b'{"a": "\xe9"}')
    (only,) = iter_file(latin)
    assert only.error is not None and only.error.startswith(f"InvalidInputError: {latin}")
    (d,) = iter_file(tmp_path, fmt="json")  # a directory is not a file
    assert d.error is not None and "cannot read" in d.error


@given(st.lists(st.text(alphabet="POLYGN()EMTY ,.0123456789-x#\t", max_size=40), max_size=8))
def test_wkt_never_raises(lines: list[str]) -> None:
    for item in iter_wkt(lines, "h"):
        assert (item.data is None) != (item.error is None)
        assert item.error is None or item.error.startswith("InvalidInputError: h:")


@given(st.lists(st.text(alphabet='abxy,"0123456789.-e \n', max_size=20), max_size=8))
def test_csv_never_raises(lines: list[str]) -> None:
    for item in iter_csv(["id,x,y\n", *lines], "h"):
        assert isinstance(item, Item) and (item.data is None) != (item.error is None)
        assert item.error is None or item.error.startswith("InvalidInputError: h:")


# ---------------------------------------------------------------------------- Polygon formats
@given(st.integers(3, 40), st.integers(0, 2**32))
def test_wkt_and_geojson_round_trip(n: int, seed: int) -> None:
    P = ft.random_convex_polygon(n, seed=seed)
    assert ft.Polygon.from_wkt(P.to_wkt()) == P
    assert ft.Polygon.from_geojson(P.to_geojson()) == P
    assert ft.Polygon.from_geojson(json.dumps(P.to_geojson())) == P
    (item,) = iter_wkt([P.to_wkt()], "s")
    assert ft.Polygon(item.data) == P


def test_shapely_input() -> None:
    shapely = pytest.importorskip("shapely")
    P = ft.Polygon(TRI)
    for geom in (shapely.Polygon(TRI), shapely.LinearRing(TRI)):
        assert ft.Polygon(geom) == P and ft.Polygon.from_shapely(geom) == P
    assert ft.Polygon.from_shapely(P.to_shapely()) == P
    holed = shapely.Polygon([[0, 0], [9, 0], [0, 9]], holes=[[[1, 1], [2, 1], [1, 2]]])
    for read in (ft.Polygon, ft.Polygon.from_shapely):
        with pytest.raises(InvalidInputError, match=r"1 interior ring\(s\) \(holes\)"):
            read(holed)
    with pytest.raises(InvalidInputError, match="got type 'MultiPolygon'"):
        ft.Polygon(shapely.MultiPolygon([shapely.Polygon(TRI)]))
    with pytest.raises(ft.errors.InvalidInputTypeError, match="expected a shapely geometry"):
        ft.Polygon.from_shapely(np.array(TRI))


_token = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(-(10**20), 10**20).map(str),
    st.sampled_from(["1_0", "x", "", "nan", "-inf", "Infinity", "1e", ".5", "+.5e-3", "٣", "0x1"]),
)


@given(st.lists(st.lists(_token, min_size=1, max_size=3), min_size=1, max_size=6))
def test_fast_wkt_ring_agrees_with_the_full_parser(points: list[list[str]]) -> None:
    from fingertrack.geometry import _parse_wkt
    from fingertrack.io import _fast_ring

    text = "POLYGON ((" + ", ".join(" ".join(p) for p in points) + "))"
    fast = _fast_ring(text)
    try:
        full = _parse_wkt(text)
    except InvalidInputError:
        assert fast is None
        return
    assert fast is None or np.array_equal(np.array(fast), np.array(full), equal_nan=True)


def test_json_lines_files(tmp_path: Path) -> None:
    g = ft.Polygon(TRI).to_geojson()
    lines = [
        json.dumps({"type": "Feature", "id": "a", "properties": {}, "geometry": g}),
        "",
        "\x1e" + json.dumps({"type": "Feature", "properties": {"name": "n"}, "geometry": g}),
        json.dumps(TRI),
        '{"type": "Feature", "geometry": {"type": "Point", "coordinates": [0, 0]}}',
        "[[0, 0], [6, 0],",
    ]
    for suffix in (".ndjson", ".geojsonl", ".geojsons"):
        f = tmp_path / f"s{suffix}"
        f.write_text("\n".join(lines) + "\n")
        items = list(iter_file(f, id_field="name"))
        assert [i.id for i in items] == ["a", "n", f"{f}:2", f"{f}:3", f"{f}:4"]
        assert [i.location for i in items] == [f"{f}:{n}" for n in (1, 3, 4, 5, 6)]
        assert items[0].data == [*TRI, TRI[0]] and items[2].data == TRI
        assert items[3].error is not None and items[3].error.startswith(
            f"InvalidInputError: {f}:5: expected a GeoJSON Polygon"
        )
        assert items[4].error is not None and items[4].error.startswith(
            f"InvalidInputError: {f}:6: invalid JSON"
        )
    lazy = Lines([json.dumps(TRI) + "\n"] * 1000)
    assert next(iter(iter_json_lines(lazy, "s"))).data == TRI and lazy.read == 1


def test_ewkt_srid_prefix_is_dropped() -> None:
    lines = [
        "SRID=4326;POLYGON ((0 0, 6 0, 2 5, 0 0))",
        "srid = 3857 ; GEOMETRYCOLLECTION (POLYGON ((0 0, 6 0, 2 5, 0 0)))",
        "SRID=4326;POLYGON ((0 0,",
        "SRID=4326;POLYGON ((0 0, 6 0, 2 5, 0 0))",
    ]
    items = list(iter_wkt(lines, "e"))
    assert [i.data == [*TRI, TRI[0]] for i in items] == [True, True, False, True]
    assert items[2].error is not None and "cut short" in items[2].error


@pytest.mark.parametrize(
    ("text", "reason"),
    [
        ("[" * 100_000 + "]" * 100_000, "invalid JSON: maximum recursion depth exceeded"),
        ("[[" + "1" * 5000 + ", 0]]", "invalid JSON: Exceeds the limit"),
    ],
)
def test_json_that_python_cannot_load_is_an_error_item(
    text: str, reason: str, tmp_path: Path
) -> None:
    f = tmp_path / "t.json"
    f.write_text(text)
    (item,) = iter_file(f)
    assert item.error is not None and item.error.startswith(f"InvalidInputError: {f}: {reason}")
    (item,) = iter_json_lines([text], "s")
    assert item.error is not None and item.error.startswith(f"InvalidInputError: s:1: {reason}")


def test_csv_id_column_chosen_by_id_field() -> None:
    text = ["part,id,x,y\n", "p,1,0,0\n", "p,2,6,0\n", "p,3,2,5\n"]
    assert [(i.id, i.data) for i in iter_csv(text, "t", id_field="part")] == [("p", TRI)]
    assert [i.id for i in iter_csv(text, "t", id_field="Part ")] == ["p"]
    assert [i.id for i in iter_csv(text, "t")] == ["1", "2", "3"]
    assert [i.id for i in iter_csv(text, "t", id_field="name")] == ["1", "2", "3"]  # no such


def test_iter_geojson_reads_geo_interfaces() -> None:
    shapely = pytest.importorskip("shapely")
    good = shapely.Polygon(TRI)
    holed = shapely.Polygon([[0, 0], [9, 0], [0, 9]], holes=[[[1, 1], [2, 1], [1, 2]]])
    items = list(iter_geojson([good, holed, ft.Polygon(TRI)], "shapes"))
    assert [i.id for i in items] == ["shapes:0", "shapes:1", "shapes:2"]
    assert ft.Polygon(items[0].data) == ft.Polygon(TRI) == ft.Polygon(items[2].data)
    assert items[1].error is not None and items[1].error.startswith(
        "InvalidInputError: shapes#feature 1: polygon has 1 interior ring(s) (holes)"
    )
    (one,) = iter_geojson(good, "g")
    assert ft.Polygon(one.data) == ft.Polygon(TRI)
