"""Batches beyond one machine: :func:`~fingertrack.analyze_batch` on a dask cluster.

Needs the ``dask`` extra (``pip install "fingertrack[dask]"``: dask with distributed and
dataframes, and pyarrow). ``import fingertrack`` never imports this module, so it never
imports dask either.

- :func:`map_batch`: chunks ``(coords, offsets)`` in, one :class:`~fingertrack.BatchResult`
  per chunk out, in input order, with a bounded number of chunks in flight (the command
  line's ``fingertrack batch --scheduler ADDRESS`` uses it);
- :func:`analyze_bag`: a dask bag of rings to a bag of result rows (one dict per ring);
- :func:`analyze_dataframe`: a dask dataframe with a geometry column (WKB bytes or WKT text,
  read with shapely) to a dataframe of result columns, partition by partition;
- :func:`analyze_geoparquet`: GeoParquet files (WKB or GeoArrow ``polygon`` encoding) read
  row group by row group with pyarrow and analysed with :func:`map_batch`.

Every result row equals :func:`fingertrack.analyze` on its ring; a bad ring gives an error
row, never a failed batch.

Examples
--------
>>> import numpy as np
>>> from fingertrack.dask import map_batch
>>> coords = np.array([[0, 0], [6, 0], [2, 5], [0, 0], [1, 0], [1, 1], [0, 1]], float)
>>> offsets = np.array([0, 3, 7])
>>> [r.verdicts() for r in map_batch([(coords, offsets)], scheduler="synchronous")]
[['rotatable', 'not_rotatable']]
"""

from __future__ import annotations

import dataclasses
from collections import deque
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from fingertrack.analysis import BatchResult, analyze_batch
from fingertrack.errors import InvalidInputError, InvalidInputTypeError

try:  # imported here, never by `import fingertrack`: a missing extra fails at this import
    import dask
    import distributed
except ImportError as e:  # pragma: no cover - depends on the environment
    raise ImportError(
        f'fingertrack.dask needs dask and distributed ({e}); pip install "fingertrack[dask]"'
    ) from e

if TYPE_CHECKING:  # pragma: no cover - typing only
    import dask.bag
    import dask.dataframe

__all__ = [
    "RESULT_COLUMNS",
    "analyze_bag",
    "analyze_dataframe",
    "analyze_geoparquet",
    "geometries_to_rings",
    "map_batch",
]

Chunk = tuple[NDArray[np.float64], NDArray[np.int64]]
#: Flat rings and the rows that are not rings (row -> reason).
_Rings = tuple[NDArray[np.float64], NDArray[np.int64], dict[int, str]]

#: Local schedulers :func:`map_batch` accepts by name besides a cluster address.
LOCAL_SCHEDULERS = ("synchronous", "sync")

#: Columns of the dataframe returned by :func:`analyze_dataframe`.
RESULT_COLUMNS = (
    "n",
    "convex",
    "verdict",
    "cycle",
    "rotation_per_lap",
    "slack",
    "n_pairs",
    "seconds",
    "error_code",
    "error",
)


def _analyze_chunk(
    coords: NDArray[np.float64],
    offsets: NDArray[np.int64],
    max_length: int,
    workers: int,
    budget: int | None = None,
) -> BatchResult:
    """The task run on a dask worker (module level so that it pickles by reference)."""
    return analyze_batch(coords, offsets, workers, max_length=max_length, budget=budget)


def _as_chunk(chunk: Any, k: int) -> Chunk:
    try:
        coords, offsets = chunk
    except (TypeError, ValueError):
        raise InvalidInputError(f"chunk {k} must be a pair (coords, offsets)") from None
    c = np.ascontiguousarray(coords, dtype=np.float64)
    o = np.ascontiguousarray(offsets, dtype=np.int64)
    if c.ndim != 2 or c.shape[1] != 2:
        raise InvalidInputError(f"chunk {k}: coords must have shape (N, 2), got {c.shape}")
    if o.ndim != 1 or o.shape[0] < 1:
        raise InvalidInputError(f"chunk {k}: offsets must have shape (M + 1,), got {o.shape}")
    return c, o


def map_batch(
    chunks: Iterable[tuple[NDArray[np.float64], NDArray[np.int64]]],
    *,
    scheduler: str | distributed.Client,
    max_length: int = 9,
    budget: int | None = None,
    max_in_flight: int | None = None,
    workers_per_task: int = 1,
) -> Iterator[BatchResult]:
    """:func:`~fingertrack.analyze_batch` of each chunk on a dask cluster, in input order.

    Parameters
    ----------
    chunks : iterable of (coords, offsets)
        ``coords`` (N, 2) float64 and ``offsets`` (M + 1,) int64, as for
        :func:`~fingertrack.analyze_batch`. Read lazily: at most `max_in_flight` chunks are
        submitted and not yet yielded at any time.
    scheduler : str or distributed.Client
        A client, or the address of a scheduler (``"tcp://host:8786"``; a client is opened
        and closed here), or ``"synchronous"`` to run in this process without dask.
    max_length : int, default 9
        As for :func:`~fingertrack.analyze`.
    budget : int, optional
        As for :func:`~fingertrack.analyze` (the search's expansion bound per ring).
    max_in_flight : int, optional
        Chunks in flight (default: twice the cluster's worker threads, at least 2).
    workers_per_task : int, default 1
        Threads of :func:`~fingertrack.analyze_batch` inside each task (the cluster's
        workers give the parallelism).

    Yields
    ------
    BatchResult
        One per chunk, in input order.

    Raises
    ------
    InvalidInputError
        For a malformed chunk (when it is read) or bad options; the errors of
        :func:`~fingertrack.analyze_batch` for malformed offsets come back from the task.
    """
    if isinstance(max_in_flight, bool) or (
        max_in_flight is not None and (not isinstance(max_in_flight, int) or max_in_flight < 1)
    ):
        raise InvalidInputError(f"max_in_flight must be a positive int, got {max_in_flight!r}")
    if isinstance(scheduler, str) and scheduler in LOCAL_SCHEDULERS:
        for k, chunk in enumerate(chunks):
            c, o = _as_chunk(chunk, k)
            yield _analyze_chunk(c, o, max_length, workers_per_task, budget)
        return
    yield from _map_distributed(
        chunks, scheduler, max_length, budget, max_in_flight, workers_per_task
    )


def _map_distributed(
    chunks: Iterable[Any],
    scheduler: str | distributed.Client,
    max_length: int,
    budget: int | None,
    max_in_flight: int | None,
    workers_per_task: int,
) -> Iterator[BatchResult]:
    if isinstance(scheduler, distributed.Client):
        client, owned = scheduler, False
    elif isinstance(scheduler, str):
        client, owned = distributed.Client(scheduler), True
    else:
        raise InvalidInputTypeError(
            f"scheduler must be an address or a distributed.Client, got {type(scheduler).__name__}"
        )
    pending: deque[distributed.Future] = deque()
    try:
        if max_in_flight is None:
            threads = sum(client.nthreads().values()) or 1
            max_in_flight = max(2, 2 * threads)
        for k, chunk in enumerate(chunks):
            c, o = _as_chunk(chunk, k)
            # scatter first: large arrays travel as data, not inside the task graph
            data = client.scatter([c, o], hash=False)
            pending.append(
                client.submit(
                    _analyze_chunk, *data, max_length, workers_per_task, budget, pure=False
                )
            )
            while len(pending) >= max_in_flight:
                yield pending.popleft().result()
        while pending:
            yield pending.popleft().result()
    finally:
        if pending:
            client.cancel(list(pending))
        if owned:
            client.close()


# ---------------------------------------------------------------------------- geometries
def _geometry_error(g: Any) -> str | None:
    """Why a shapely geometry is not a single ring (None when it is one)."""
    if g is None:
        return "missing geometry"
    kind = g.geom_type
    if kind != "Polygon":
        return f"geometry is a {kind}, not a Polygon"
    if g.is_empty:
        return "geometry is an empty Polygon"
    if len(g.interiors):
        return f"Polygon has {len(g.interiors)} hole(s); fingertrack analyses simple polygons"
    return None


def geometries_to_rings(geoms: Sequence[Any]) -> _Rings:
    """Flat ``(coords, offsets)`` of shapely Polygons' exterior rings (closing vertex
    dropped), and the rows that are not a Polygon without holes with the reason.

    Such rows get an empty ring (so :func:`~fingertrack.analyze_batch` makes them error rows,
    relabelled by :func:`_relabel`).

    Examples
    --------
    >>> import shapely
    >>> c, o, bad = geometries_to_rings([shapely.box(0, 0, 1, 1), shapely.Point(0, 0)])
    >>> c.shape, o.tolist(), bad
    ((4, 2), [0, 4, 4], {1: 'geometry is a Point, not a Polygon'})
    """
    import shapely

    parts: list[NDArray[np.float64]] = []
    sizes = np.zeros(len(geoms), dtype=np.int64)
    bad: dict[int, str] = {}
    for r, g in enumerate(geoms):
        why = _geometry_error(g)
        if why is not None:
            bad[r] = why
            continue
        xy = shapely.get_coordinates(g.exterior)
        if len(xy) > 1 and np.array_equal(xy[0], xy[-1]):
            xy = xy[:-1]
        parts.append(xy)
        sizes[r] = len(xy)
    coords = np.concatenate(parts) if parts else np.zeros((0, 2))
    offsets = np.concatenate(([0], np.cumsum(sizes))).astype(np.int64)
    return np.ascontiguousarray(coords, dtype=np.float64), offsets, bad


def _relabel(result: BatchResult, bad: dict[int, str]) -> BatchResult:
    """Error rows of non-polygon geometries get :class:`InvalidInputError` and the reason."""
    if not bad:
        return result
    code = np.array(result.error_code, copy=True)
    code[list(bad)] = InvalidInputError.code
    code.flags.writeable = False
    errors = [(r, c, m) for r, c, m in result.errors if r not in bad]
    errors += [(r, "InvalidInputError", m) for r, m in bad.items()]
    errors.sort()
    return dataclasses.replace(result, error_code=code, errors=errors)


def _decode(values: Sequence[Any], encoding: str) -> list[Any]:
    import shapely

    if encoding == "auto":
        first = next((v for v in values if v is not None), None)
        encoding = "wkt" if isinstance(first, str) else "wkb"
    out: list[Any] = []
    for v in values:
        if v is None or (isinstance(v, float) and np.isnan(v)):
            out.append(None)
            continue
        try:
            if encoding == "wkt":
                out.append(shapely.from_wkt(v))
            elif encoding == "wkb":
                out.append(shapely.from_wkb(v))
            else:
                out.append(v)  # already shapely geometries
        except shapely.errors.ShapelyError:
            out.append(None)
    return out


def _check_encoding(encoding: str) -> None:
    if encoding not in ("auto", "wkb", "wkt", "shapely"):
        raise InvalidInputError(
            f'encoding must be "auto", "wkb", "wkt" or "shapely", got {encoding!r}'
        )


# ---------------------------------------------------------------------------- dask bag
def _analyze_rings_partition(rings: Iterable[Any], max_length: int) -> list[dict[str, Any]]:
    rs = [np.asarray(r, dtype=np.float64).reshape(-1, 2) for r in rings]
    if not rs:
        return []
    sizes = [len(r) for r in rs]
    coords = np.concatenate(rs)
    offsets = np.concatenate(([0], np.cumsum(sizes))).astype(np.int64)
    return analyze_batch(coords, offsets, 1, max_length=max_length).to_list()


def analyze_bag(bag: dask.bag.Bag, *, max_length: int = 9) -> dask.bag.Bag:
    """The result rows of a dask bag of rings (each an ``(n, 2)`` array_like), lazily.

    One :func:`~fingertrack.analyze_batch` call per partition; the returned bag holds one
    dict per ring (the rows of :meth:`~fingertrack.BatchResult.to_list`), in the same order.

    Examples
    --------
    >>> import dask.bag as db
    >>> rings = [[[0, 0], [6, 0], [2, 5]], [[0, 0], [1, 0], [1, 1], [0, 1]], [[0, 0], [1, 1]]]
    >>> rows = analyze_bag(db.from_sequence(rings, npartitions=2)).compute(scheduler="sync")
    >>> [r["verdict"] for r in rows]
    ['rotatable', 'not_rotatable', 'error']
    """
    return bag.map_partitions(_analyze_rings_partition, max_length)


# ---------------------------------------------------------------------------- dataframes
def _result_frame(result: BatchResult, index: Any) -> Any:
    import pandas as pd

    messages = {r: f"{c}: {m}" for r, c, m in result.errors}
    n = len(result)
    cycles = [list(result.cycle(r)) or None for r in range(n)]
    return pd.DataFrame(
        {
            "n": result.n,
            "convex": result.convex,
            "verdict": pd.Series(result.verdicts(), dtype=object).to_numpy(),
            "cycle": pd.Series(cycles, dtype=object).to_numpy(),
            "rotation_per_lap": result.rotation_per_lap,
            "slack": result.slack,
            "n_pairs": result.n_pairs,
            "seconds": result.seconds,
            "error_code": result.error_code,
            "error": pd.Series([messages.get(r) for r in range(n)], dtype=object).to_numpy(),
        },
        index=index,
    )


def _analyze_frame_partition(df: Any, geometry: str, encoding: str, max_length: int) -> Any:
    geoms = _decode(list(df[geometry]), encoding)
    coords, offsets, bad = geometries_to_rings(geoms)
    result = _relabel(analyze_batch(coords, offsets, 1, max_length=max_length), bad)
    return _result_frame(result, df.index)


def _meta() -> Any:
    import pandas as pd

    return pd.DataFrame(
        {
            "n": pd.Series([], dtype="int64"),
            "convex": pd.Series([], dtype="bool"),
            "verdict": pd.Series([], dtype=object),
            "cycle": pd.Series([], dtype=object),
            "rotation_per_lap": pd.Series([], dtype="float64"),
            "slack": pd.Series([], dtype="float64"),
            "n_pairs": pd.Series([], dtype="int64"),
            "seconds": pd.Series([], dtype="float64"),
            "error_code": pd.Series([], dtype="uint8"),
            "error": pd.Series([], dtype=object),
        }
    )


def analyze_dataframe(
    ddf: dask.dataframe.DataFrame,
    geometry: str = "geometry",
    *,
    encoding: str = "auto",
    max_length: int = 9,
) -> dask.dataframe.DataFrame:
    """The result columns (:data:`RESULT_COLUMNS`) of a dask dataframe's geometry column,
    lazily, with the input's index.

    Parameters
    ----------
    ddf : dask.dataframe.DataFrame
        The input; its `geometry` column holds WKB bytes, WKT strings or shapely
        geometries.
    geometry : str, default "geometry"
        The column.
    encoding : {"auto", "wkb", "wkt", "shapely"}, default "auto"
        How the column is read (``auto``: WKT for text, else WKB).
    max_length : int, default 9
        As for :func:`~fingertrack.analyze`.

    Rows whose geometry is missing, unreadable, not a Polygon or has holes are error rows
    (``InvalidInputError``); every other row equals :func:`~fingertrack.analyze` on the
    exterior ring (its closing vertex dropped).
    """
    _check_encoding(encoding)
    if geometry not in ddf.columns:
        raise InvalidInputError(f"no column {geometry!r} in the dataframe")
    return ddf.map_partitions(
        _analyze_frame_partition, geometry, encoding, max_length, meta=_meta()
    )


# ---------------------------------------------------------------------------- GeoParquet
def _geoarrow_polygons(
    column: Any,
) -> tuple[NDArray[np.float64], NDArray[np.int64], dict[int, str]]:
    """Exterior rings of a GeoArrow ``polygon`` column (list<list<xy>>), closing vertex
    dropped; rows with holes or none are reported as bad."""
    import pyarrow as pa

    arr = column.combine_chunks() if isinstance(column, pa.ChunkedArray) else column
    m = len(arr)
    poly_off = np.asarray(arr.offsets, dtype=np.int64)
    rings = arr.values
    ring_off = np.asarray(rings.offsets, dtype=np.int64)
    points = rings.values
    if pa.types.is_struct(points.type):
        xy = np.column_stack(
            [
                np.asarray(points.field("x"), dtype=np.float64),
                np.asarray(points.field("y"), dtype=np.float64),
            ]
        )
    else:  # interleaved fixed_size_list<double>[2 or more]
        width = points.type.list_size
        xy = np.asarray(points.values, dtype=np.float64).reshape(-1, width)[:, :2]
    bad: dict[int, str] = {}
    parts: list[NDArray[np.float64]] = []
    sizes = np.zeros(m, dtype=np.int64)
    valid = np.ones(m, dtype=bool) if arr.null_count == 0 else ~np.asarray(arr.is_null())
    for r in range(m):
        lo, hi = int(poly_off[r]), int(poly_off[r + 1])
        if not valid[r] or hi == lo:
            bad[r] = "missing geometry" if not valid[r] else "geometry is an empty Polygon"
            continue
        if hi - lo > 1:
            bad[r] = f"Polygon has {hi - lo - 1} hole(s); fingertrack analyses simple polygons"
            continue
        a, b = int(ring_off[lo]), int(ring_off[lo + 1])
        ring = xy[a:b]
        if len(ring) > 1 and np.array_equal(ring[0], ring[-1]):
            ring = ring[:-1]
        parts.append(ring)
        sizes[r] = len(ring)
    coords = np.concatenate(parts) if parts else np.zeros((0, 2))
    offsets = np.concatenate(([0], np.cumsum(sizes))).astype(np.int64)
    return np.ascontiguousarray(coords, dtype=np.float64), offsets, bad


def _geometry_encoding(schema: Any, column: str) -> str:
    """The GeoParquet ``encoding`` of `column` from the file's ``geo`` metadata ("WKB" when
    absent)."""
    import json

    meta = schema.metadata or {}
    raw = meta.get(b"geo")
    if raw is None:
        return "WKB"
    geo = json.loads(raw)
    return str(geo.get("columns", {}).get(column, {}).get("encoding", "WKB"))


def _geoparquet_chunks(
    paths: Sequence[Path | str], geometry: str, bad_rows: deque[dict[int, str]]
) -> Iterator[Chunk]:
    import pyarrow.parquet as pq
    import shapely

    for path in paths:
        f = pq.ParquetFile(path)
        enc = _geometry_encoding(f.schema_arrow, geometry).lower()
        for g in range(f.num_row_groups):
            col = f.read_row_group(g, columns=[geometry]).column(geometry)
            if enc == "polygon":
                coords, offsets, bad = _geoarrow_polygons(col)
            elif enc in ("wkb", "wkt"):
                values = col.to_pylist()
                geoms: list[Any] = []
                for v in values:
                    try:
                        geoms.append(
                            None
                            if v is None
                            else shapely.from_wkb(v)
                            if enc == "wkb"
                            else shapely.from_wkt(v)
                        )
                    except shapely.errors.ShapelyError:
                        geoms.append(None)
                coords, offsets, bad = geometries_to_rings(geoms)
            else:
                raise InvalidInputError(
                    f"{path}: geometry encoding {enc!r} is not supported (WKB, WKT or polygon)"
                )
            bad_rows.append(bad)
            yield coords, offsets


def analyze_geoparquet(
    paths: Path | str | Iterable[Path | str],
    *,
    scheduler: str | distributed.Client,
    geometry: str = "geometry",
    max_length: int = 9,
    max_in_flight: int | None = None,
) -> Iterator[BatchResult]:
    """Analyse GeoParquet files row group by row group on a dask cluster.

    Each row group of each file (in order) becomes one chunk of :func:`map_batch`; its
    :class:`~fingertrack.BatchResult` is yielded in order. The geometry column is read with
    pyarrow in its GeoParquet encoding (``geo`` metadata): WKB (the default), WKT, or
    GeoArrow ``polygon`` (nested lists of x/y structs or interleaved coordinates). Rows that
    are not a Polygon without holes become ``InvalidInputError`` rows.
    """
    if isinstance(paths, (str, Path)):
        paths = [paths]
    plist = list(paths)
    bad_rows: deque[dict[int, str]] = deque()
    chunks = _geoparquet_chunks(plist, geometry, bad_rows)
    for result in map_batch(
        chunks, scheduler=scheduler, max_length=max_length, max_in_flight=max_in_flight
    ):
        yield _relabel(result, bad_rows.popleft())
