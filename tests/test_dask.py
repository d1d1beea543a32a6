"""fingertrack.dask: batches on a dask cluster equal ft.analyze_batch locally, row by row."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import fingertrack as ft

distributed = pytest.importorskip("distributed")
dask = pytest.importorskip("dask")
fdask = pytest.importorskip("fingertrack.dask")

COLUMNS = (
    "n",
    "convex",
    "verdict",
    "cycle_offsets",
    "cycle_edges",
    "rotation_per_lap",
    "slack",
    "n_pairs",
    "error_code",
)

TV4 = [[12, 0], [102, 0], [108, 15], [48, 90], [36, 90], [4, 10]]
BAD_RINGS: list[list[list[float]]] = [
    [[0, 0], [1, 1]],  # too few vertices
    [[0, 0], [2, 0], [2, 0], [0, 2]],  # duplicate vertex
    [[0, 0], [2, 2], [2, 0], [0, 2]],  # self-intersecting bow tie
    [[0, 0], [1, 0], [float("nan"), 1]],  # non-finite
]


def rings(count: int, seed: int) -> list[list[list[float]]]:
    """Random convex octagons and 12-gons, the TV4 hexagon, an acute triangle, bad rings."""
    out: list[list[list[float]]] = []
    for k in range(count):
        n = 8 if k % 3 else 12
        out.append(ft.random_convex_polygon(n, seed=seed * 1000 + k).vertices.tolist())
    out[1:1] = [TV4, [[0, 0], [6, 0], [2, 5]]]
    for k, bad in enumerate(BAD_RINGS):
        out.insert(3 + 5 * k, bad)
    return out


def flat(rs: list[list[list[float]]]) -> tuple[np.ndarray, np.ndarray]:
    sizes = [len(r) for r in rs]
    coords = np.array([p for r in rs for p in r], dtype=np.float64).reshape(-1, 2)
    offsets = np.concatenate(([0], np.cumsum(sizes))).astype(np.int64)
    return coords, offsets


def assert_same(got: ft.BatchResult, want: ft.BatchResult) -> None:
    assert len(got) == len(want)
    for name in COLUMNS:
        np.testing.assert_array_equal(getattr(got, name), getattr(want, name), err_msg=name)
    assert got.errors == want.errors
    assert [{k: v for k, v in r.items() if k != "seconds"} for r in got.to_list()] == [
        {k: v for k, v in r.items() if k != "seconds"} for r in want.to_list()
    ]


def strip_seconds(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return [{k: v for k, v in r.items() if k != "seconds"} for r in rows]


@pytest.fixture(scope="module")
def client() -> Iterator[Any]:
    # threads in one process: starts in about a second on 2 cores and runs the same
    # serialisation of arguments and results (the tasks are pure Rust calls: no GIL contention
    # worth processes)
    with (
        distributed.LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=False,
            dashboard_address=":0",
        ) as cluster,
        distributed.Client(cluster) as c,
    ):
        yield c


def test_importing_fingertrack_does_not_import_dask() -> None:
    code = (
        "import sys, fingertrack\n"
        "print(any(m.split('.')[0] in ('dask', 'distributed') for m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_map_batch_equals_analyze_batch_row_by_row(client: Any) -> None:
    chunks = [flat(rings(40, s)) for s in range(5)]
    # an empty chunk and a chunk of only bad rings are chunks too
    chunks.insert(2, (np.zeros((0, 2)), np.zeros(1, dtype=np.int64)))
    chunks.append(flat(BAD_RINGS))
    results = list(fdask.map_batch(iter(chunks), scheduler=client, max_in_flight=3))
    assert len(results) == len(chunks)
    for (coords, offsets), got in zip(chunks, results, strict=True):
        want = ft.analyze_batch(coords, offsets, workers=1)
        assert_same(got, want)
    # the bad polygons' error rows came back as error rows, with their classes
    last = results[-1]
    assert last.verdicts() == ["error"] * len(BAD_RINGS)
    assert [c for _, c, _ in last.errors] == [
        "TooFewVerticesError",
        "DuplicateVertexError",
        "SelfIntersectionError",
        "NonFiniteCoordinateError",
    ]
    # and something was rotatable (the TV4 hexagon, the triangle), so certificates compare
    assert any((r.verdict == 1).any() for r in results)


def test_map_batch_on_worker_processes() -> None:
    # the deployment case: tasks and results pickled to and from other processes
    chunks = [flat(rings(20, s)) for s in range(4)]
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
        ) as cluster,
        distributed.Client(cluster) as c,
    ):
        results = list(fdask.map_batch(chunks, scheduler=c))
        assert len({w["id"] for w in c.scheduler_info()["workers"].values()}) == 2
    for (coords, offsets), got in zip(chunks, results, strict=True):
        assert_same(got, ft.analyze_batch(coords, offsets, workers=1))


def test_map_batch_by_address_and_max_length(client: Any) -> None:
    chunks = [flat(rings(10, s)) for s in range(3)]
    got = list(
        fdask.map_batch(chunks, scheduler=client.scheduler.address, max_length=3, max_in_flight=1)
    )
    for (coords, offsets), g in zip(chunks, got, strict=True):
        assert_same(g, ft.analyze_batch(coords, offsets, workers=1, max_length=3))


def test_map_batch_budget(client: Any) -> None:
    chunk = flat(rings(30, 6))
    (got,) = fdask.map_batch([chunk], scheduler=client, budget=1)
    want = ft.analyze_batch(*chunk, workers=1, budget=1)
    assert_same(got, want)
    assert (want.verdict == 2).any()  # the budget decides something: "unknown" rows


def test_cli_batch_scheduler_equals_local(client: Any, tmp_path: Path) -> None:
    from click.testing import CliRunner

    from fingertrack.cli import main

    rs = [r for r in rings(25, 7) if all(math.isfinite(x) for p in r for x in p)]
    src = tmp_path / "parts.json"
    src.write_text(json.dumps(rs))
    outs = []
    for extra in ([], ["--scheduler", client.scheduler.address]):
        out = tmp_path / f"out{len(outs)}.jsonl"
        res = CliRunner().invoke(main, ["batch", str(src), "-o", str(out), "--quiet", *extra])
        assert res.exit_code == 1, res.output  # the bad rings failed, the others did not
        outs.append([json.loads(line) for line in out.read_text().splitlines()])
    local, remote = ([{k: v for k, v in r.items() if k != "seconds"} for r in o] for o in outs)
    assert remote == local and len(local) == len(rs)
    assert {r["verdict"] for r in local} >= {"rotatable", "not_rotatable"}
    assert any(r["error"] for r in local)  # the bad rings: error rows, same on both


def test_map_batch_reads_chunks_lazily_with_a_bounded_window(client: Any) -> None:
    read: list[int] = []
    chunk = flat(rings(5, 1))

    def chunks() -> Iterator[tuple[np.ndarray, np.ndarray]]:
        for k in range(8):
            read.append(k)
            yield chunk

    it = fdask.map_batch(chunks(), scheduler=client, max_in_flight=2)
    first = next(it)
    assert len(read) <= 3  # at most the window, and the one that filled it
    assert_same(first, ft.analyze_batch(*chunk, workers=1))
    it.close()  # cancels what is in flight
    assert len(read) <= 3


def test_map_batch_synchronous_and_errors() -> None:
    chunk = flat(rings(6, 2))
    (got,) = fdask.map_batch([chunk], scheduler="synchronous")
    assert_same(got, ft.analyze_batch(*chunk, workers=1))
    with pytest.raises(ft.InvalidInputError, match="chunk 0"):
        list(fdask.map_batch([(np.zeros((3, 3)), np.array([0, 3]))], scheduler="sync"))
    with pytest.raises(ft.InvalidInputError, match="max_in_flight"):
        list(fdask.map_batch([chunk], scheduler="sync", max_in_flight=0))
    with pytest.raises(ft.InvalidInputTypeError):
        list(fdask.map_batch([chunk], scheduler=42))  # type: ignore[arg-type]


def test_map_batch_task_errors_come_back(client: Any) -> None:
    coords, _ = flat(rings(3, 3))
    bad_offsets = np.array([0, 5, 2], dtype=np.int64)  # decreasing
    with pytest.raises(ft.InvalidInputError):
        list(fdask.map_batch([(coords, bad_offsets)], scheduler=client))


def test_analyze_bag_equals_analyze_batch(client: Any) -> None:
    db = pytest.importorskip("dask.bag")
    rs = rings(30, 4)
    rows = fdask.analyze_bag(db.from_sequence(rs, npartitions=4)).compute()
    want = ft.analyze_batch(*flat(rs), workers=1).to_list()
    assert strip_seconds(rows) == strip_seconds(want)


shapely = pytest.importorskip("shapely")


def geometry_rows() -> tuple[list[Any], list[list[list[float]] | None]]:
    """Shapely geometries and the ring each should be analysed as (None: not a ring)."""
    rs = rings(12, 5)
    geoms: list[Any] = [shapely.Polygon(r) if len(r) >= 3 else shapely.LineString(r) for r in rs]
    expect: list[list[list[float]] | None] = [r if len(r) >= 3 else None for r in rs]
    extra = [
        (shapely.Point(0, 0), None),
        (shapely.box(0, 0, 4, 4).difference(shapely.box(1, 1, 2, 2)), None),  # a hole
        (None, None),
        (shapely.Polygon([[0, 0], [1, 0], [1, 1], [0, 1]][::-1]), [[0, 0], [0, 1], [1, 1], [1, 0]]),
    ]
    for g, r in extra:
        geoms.append(g)
        expect.append(r)
    return geoms, expect


def expected_rows(expect: list[list[list[float]] | None]) -> list[dict[str, Any]]:
    """analyze_batch of the rings, with InvalidInputError rows where there is none."""
    want = ft.analyze_batch([r if r is not None else [] for r in expect], workers=1).to_list()
    for row, r in zip(want, expect, strict=True):
        if r is None:
            assert row["verdict"] == "error"
            row["error_code"] = ft.InvalidInputError.code
    return strip_seconds(want)


def compare_frame(frame: Any, want: list[dict[str, Any]]) -> None:
    assert list(frame.columns) == list(fdask.RESULT_COLUMNS)
    assert len(frame) == len(want)
    for k, row in enumerate(want):
        got = frame.iloc[k]
        assert got["verdict"] == row["verdict"], k
        assert int(got["error_code"]) == row["error_code"], k
        if row["verdict"] == "error":
            assert isinstance(got["error"], str), k
            continue
        assert not isinstance(got["error"], str), k  # None (NaN after dask's concat)
        assert int(got["n"]) == row["n"] and bool(got["convex"]) == row["convex"]
        assert int(got["n_pairs"]) == row["n_pairs"]
        cycle = got["cycle"]
        assert (list(cycle) if isinstance(cycle, (list, np.ndarray)) else None) == row["cycle"]
        rot = float(got["rotation_per_lap"])
        assert (np.isnan(rot) and row["rotation_per_lap"] is None) or rot == row["rotation_per_lap"]


@pytest.mark.filterwarnings("ignore:invalid value encountered:RuntimeWarning")
@pytest.mark.parametrize("encoding", ["wkb", "wkt"])
def test_analyze_dataframe_equals_analyze_batch(client: Any, encoding: str) -> None:
    pd = pytest.importorskip("pandas")
    dd = pytest.importorskip("dask.dataframe")
    geoms, expect = geometry_rows()
    values = [
        None if g is None else (shapely.to_wkb(g) if encoding == "wkb" else shapely.to_wkt(g))
        for g in geoms
    ]
    df = pd.DataFrame({"id": range(len(values)), "shape": pd.Series(values, dtype=object)})
    # dask would turn an object column of WKB bytes into (unicode) strings
    with dask.config.set({"dataframe.convert-string": False}):
        ddf = dd.from_pandas(df, npartitions=3)
    out = fdask.analyze_dataframe(ddf, "shape").compute()
    compare_frame(out, expected_rows(expect))
    errors = out["error"].dropna().tolist()
    assert any("not a Polygon" in e for e in errors)
    assert any("hole" in e for e in errors)
    with pytest.raises(ft.InvalidInputError):
        fdask.analyze_dataframe(ddf, "nope")


def write_geoparquet(path: Path, geoms: list[Any], layout: str) -> None:
    pa = pytest.importorskip("pyarrow")
    pq = pytest.importorskip("pyarrow.parquet")
    encoding = "WKB" if layout == "WKB" else "polygon"
    if layout == "WKB":
        col = pa.array([None if g is None else shapely.to_wkb(g) for g in geoms], pa.binary())
    else:  # GeoArrow polygon: list<list<struct<x, y>>> or list<list<fixed_size_list<2>>>
        struct = layout == "polygon-struct"
        point = (
            pa.struct([("x", pa.float64()), ("y", pa.float64())])
            if struct
            else pa.list_(pa.float64(), 2)
        )
        values: list[Any] = []
        for g in geoms:
            if g is None or g.geom_type != "Polygon":
                values.append(None if g is None else [])
                continue
            parts = [g.exterior, *g.interiors]
            values.append(
                [
                    [{"x": x, "y": y} if struct else [x, y] for x, y in shapely.get_coordinates(r)]
                    for r in parts
                ]
            )
        col = pa.array(values, pa.list_(pa.list_(point)))
    geo = {
        "version": "1.1.0",
        "primary_column": "geometry",
        "columns": {"geometry": {"encoding": encoding, "geometry_types": []}},
    }
    table = pa.table({"geometry": col}).replace_schema_metadata({"geo": json.dumps(geo)})
    pq.write_table(table, path, row_group_size=5)


@pytest.mark.filterwarnings("ignore:invalid value encountered:RuntimeWarning")
@pytest.mark.parametrize("encoding", ["WKB", "polygon-struct", "polygon-interleaved"])
def test_analyze_geoparquet(client: Any, tmp_path: Path, encoding: str) -> None:
    geoms, expect = geometry_rows()
    if encoding != "WKB":  # a GeoArrow polygon column holds polygons only
        keep = [k for k, g in enumerate(geoms) if g is None or g.geom_type == "Polygon"]
        geoms, expect = [geoms[k] for k in keep], [expect[k] for k in keep]
    path = tmp_path / "parts.parquet"
    write_geoparquet(path, geoms, encoding)
    results = list(fdask.analyze_geoparquet([path, path], scheduler=client))
    assert len(results) == 2 * -(-len(geoms) // 5)  # one per row group, both files
    rows = [r for res in results for r in res.to_list()]
    want = expected_rows(expect)
    assert strip_seconds(rows) == [
        {**r, "error": rows[k]["error"]} if r["verdict"] == "error" else r
        for k, r in enumerate(want + want)
    ]
    not_rings = [r for r, e in zip(rows, expect + expect, strict=True) if e is None]
    assert not_rings and all(r["error"].startswith("InvalidInputError: ") for r in not_rings)
