"""``fingertrack batch`` and ``analyze`` over a mixed directory (SPEC 10, issue 4).

The directory mixes GeoJSON, WKT, CSV and JSON files with bad records of every kind; each
polygon's row is checked against ``ft.analyze`` on its coordinates (built here, not read
back), each bad record's error against its class and its location (file and line, or
feature), for ``--workers 1`` and ``2``, and ``--resume`` after a run cut short.
"""

from __future__ import annotations

import csv
import importlib
import io
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import fingertrack as ft
from fingertrack.cli import BATCH_FIELDS, FIELDS, main
from fingertrack.io import iter_polygons, read_polygons

TRI = [[0, 0], [6, 0], [2, 5]]  # TV1: rotatable, cycle (0, 2, 1)
SQUARE = [[0, 0], [4, 0], [4, 4], [0, 4]]  # not rotatable
TV4 = [[12, 0], [102, 0], [108, 15], [48, 90], [36, 90], [4, 10]]  # rotatable
OBTUSE = [[0, 0], [10, 0], [-2, 3]]  # not rotatable
BOWTIE = [[0, 0], [2, 2], [2, 0], [0, 2]]  # self-intersecting


def _closed(ring: list[list[float]]) -> list[list[float]]:
    return [*ring, ring[0]]


def _wkt(ring: list[list[float]]) -> str:
    return "POLYGON ((" + ", ".join(f"{x} {y}" for x, y in _closed(ring)) + "))"


def _rand(n: int, seed: int) -> list[list[float]]:
    return ft.random_convex_polygon(n, seed=seed).vertices.tolist()


def make_directory(root: Path) -> tuple[dict[str, Any], dict[str, str]]:
    """Write the mixed directory (GeoJSON, WKT, CSV, JSON, JSON lines, a subdirectory);
    return the expected polygons (key -> coordinates) and the
    expected errors (key -> prefix: class and location). Keys are ``source|id``."""
    good: dict[str, Any] = {}
    bad: dict[str, str] = {}
    root.mkdir()

    geo = root / "a.geojson"
    holed = {"type": "Polygon", "coordinates": [_closed(SQUARE), _closed([[1, 1], [2, 1], [1, 2]])]}
    features = [
        {"type": "Feature", "id": "g1", "properties": {}, "geometry": _geom(TRI)},
        {"type": "Feature", "properties": {"id": "g2"}, "geometry": _geom(SQUARE)},
        {"type": "Feature", "id": "holed", "properties": {}, "geometry": holed},
        {"type": "Feature", "properties": {"id": "nogeom"}, "geometry": None},
        {"type": "Feature", "id": 5, "properties": {}, "geometry": _geom(TV4)},
        {"type": "Feature", "properties": {}, "geometry": _geom(BOWTIE)},
    ]
    geo.write_text(json.dumps({"type": "FeatureCollection", "features": features}))
    good[f"{geo}|g1"] = TRI
    good[f"{geo}|g2"] = SQUARE
    bad[f"{geo}|holed"] = f"InvalidInputError: {geo}#feature 2: polygon has 1 interior ring"
    bad[f"{geo}|nogeom"] = f"InvalidInputError: {geo}#feature 3: GeoJSON Feature has no geometry"
    good[f"{geo}|5"] = TV4
    bad[f"{geo}|{geo}:5"] = f"SelfIntersectionError: {geo}#feature 5: "

    wkt = root / "b.wkt"
    r1, r2 = _rand(7, 2), _rand(9, 3)
    lines = [
        _wkt(TRI),  # line 1
        "# a comment",  # line 2
        "POLYGON ((0 0, 1 x, 2 2, 0 0))",  # line 3: a bad WKT line
        _wkt(BOWTIE),  # line 4: self-intersecting
        "",  # line 5
        f"GEOMETRYCOLLECTION ({_wkt(r1)}, {_wkt(r2)})",  # line 6: two polygons
        "POLYGON ((0 0, 4 0,",  # line 7: a polygon over two lines
        "  4 4, 0 4, 0 0))",  # line 8
        "POLYGON ((0 0, 6 0, 2 5",  # line 9: cut short (the next line starts a record)
        _wkt(OBTUSE),  # line 10
    ]
    wkt.write_text("\n".join(lines) + "\n")
    good[f"{wkt}|{wkt}:0"] = TRI
    bad[f"{wkt}|{wkt}:1"] = f"InvalidInputError: {wkt}:3: malformed WKT point 1"
    bad[f"{wkt}|{wkt}:2"] = f"SelfIntersectionError: {wkt}:4: "
    good[f"{wkt}|{wkt}:3"] = r1
    good[f"{wkt}|{wkt}:4"] = r2
    good[f"{wkt}|{wkt}:5"] = SQUARE
    bad[f"{wkt}|{wkt}:6"] = f"InvalidInputError: {wkt}:9: unbalanced parentheses"
    good[f"{wkt}|{wkt}:7"] = OBTUSE

    table = root / "c.csv"
    r3 = _rand(8, 4)
    rows = [["id", "x", "y"]]
    rows += [["p", str(x), str(y)] for x, y in TRI]
    rows += [["q", "0", "0"], ["q", "1", "zero"], ["q", "1", "1"]]  # lines 5-7: a non-number
    rows += [["r", str(x), str(y)] for x, y in r3]  # lines 8-15
    rows += [["p", "9", "9"]]  # line 16: p again, not contiguous
    table.write_text("\n".join(",".join(r) for r in rows) + "\n")
    good[f"{table}|p"] = TRI
    bad[f"{table}|q"] = f"InvalidInputError: {table}:6: y = 'zero' is not a number"
    good[f"{table}|r"] = r3
    # the second "p" is an error row of its own (same id, see below)

    lists = root / "d.json"
    rings = [OBTUSE, _rand(6, 5), BOWTIE, _rand(12, 6)]
    lists.write_text(json.dumps(rings))
    for k, ring in enumerate(rings):
        if ring is BOWTIE:
            bad[f"{lists}|{lists}:{k}"] = f"SelfIntersectionError: {lists}#ring {k}: "
        else:
            good[f"{lists}|{lists}:{k}"] = ring

    broken = root / "e.json"
    broken.write_text('[[0, 0], [1, 0],\n  [1, "')
    bad[f"{broken}|{broken}"] = f"InvalidInputError: {broken}:2: invalid JSON"

    seq = root / "g.geojsonl"  # JSON lines: a Feature or a ring per line
    seq.write_text(
        json.dumps({"type": "Feature", "id": "L1", "properties": {}, "geometry": _geom(TV4)})
        + "\n"
        + '{"type": "Feature", "id": "L2", "geometry": {"type": "Polygon", "coordinates": [[['
        + "\n"
        + json.dumps(OBTUSE)
        + "\n"
    )
    good[f"{seq}|L1"] = TV4
    bad[f"{seq}|{seq}:1"] = f"InvalidInputError: {seq}:2: invalid JSON"
    good[f"{seq}|{seq}:2"] = OBTUSE

    (root / "sub").mkdir()
    single = root / "sub" / "f.json"
    single.write_text(json.dumps(TV4))
    good[f"{single}|{single}:0"] = TV4
    (root / "notes.md").write_text("not an input")  # skipped: unknown extension
    return good, bad


def _geom(ring: list[list[float]]) -> dict[str, Any]:
    return {"type": "Polygon", "coordinates": [_closed(ring)]}


def run(*args: str) -> tuple[int, str, str]:
    result = CliRunner().invoke(main, list(args))
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        raise result.exception
    return result.exit_code, result.stdout, result.stderr


def read_rows(path: Path) -> list[dict[str, Any]]:
    text = path.read_text()
    if path.suffix == ".csv":
        return list(csv.DictReader(io.StringIO(text)))
    return [json.loads(line) for line in text.splitlines()]


def _norm(value: Any) -> Any:
    """A cell as a string (CSV cells are strings; JSONL cells are typed)."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, list):
        return " ".join(map(str, value))
    return str(value)


def check_rows(rows: list[dict[str, Any]], good: dict[str, Any], bad: dict[str, str]) -> None:
    table = next(k for k in good if k.endswith("|p")).split("|")[0]
    keyed: dict[str, dict[str, Any]] = {}
    second_p = []
    for row in rows:
        key = f"{row['source']}|{row['id']}"
        if key in keyed:
            assert key == f"{table}|p", key  # the only repeated id
            second_p.append(row)
            continue
        keyed[key] = row
    assert set(keyed) == set(good) | set(bad)
    assert len(rows) == len(good) + len(bad) + 1
    assert second_p[0]["error"] == (
        f"InvalidInputError: {table}:16: the rows of id 'p' are not contiguous (a polygon's rows"
        " must be consecutive)"
    )
    for key, ring in good.items():
        row = keyed[key]
        assert set(row) == set(BATCH_FIELDS)
        assert row["error"] in (None, ""), (key, row["error"])
        a = ft.analyze(ring)
        P = ft.Polygon(ring)
        cycle = list(a.cycle.edges) if a.cycle is not None else None
        assert _norm(row["verdict"]) == a.verdict, key
        assert _norm(row["cycle"]) == _norm(cycle), key
        assert _norm(row["n"]) == str(P.n) and _norm(row["convex"]) in ("yes", "True", "true")
        assert _norm(row["n_pairs"]) == str(a.n_pairs)
        if a.cycle is not None:
            assert float(row["rotation_per_lap"]) == pytest.approx(a.cycle.rotation_per_lap)
            assert float(row["slack"]) == pytest.approx(a.cycle.slack)
        else:
            assert _norm(row["rotation_per_lap"]) == "" and _norm(row["slack"]) == ""
        assert float(row["seconds"]) >= 0
    for key, prefix in bad.items():
        row = keyed[key]
        assert row["error"].startswith(prefix), (key, row["error"])
        assert _norm(row["verdict"]) == "", key


@pytest.fixture
def mixed(tmp_path: Path) -> tuple[Path, dict[str, Any], dict[str, str]]:
    root = tmp_path / "in"
    good, bad = make_directory(root)
    return root, good, bad


@pytest.mark.parametrize("suffix", [".jsonl", ".csv"])
@pytest.mark.parametrize("workers", ["1", "2"])
def test_batch_mixed_directory(
    mixed: tuple[Path, dict[str, Any], dict[str, str]], tmp_path: Path, workers: str, suffix: str
) -> None:
    root, good, bad = mixed
    out = tmp_path / f"out{suffix}"
    code, _, err = run("batch", str(root), "-o", str(out), "--workers", workers, "--chunk", "3")
    assert code == 1  # some polygons failed
    total = len(good) + len(bad) + 1
    assert f"{len(good)} of {total} polygon(s) analysed; wrote {out}" in err
    assert "Traceback" not in err
    rows = read_rows(out)
    check_rows(rows, good, bad)
    # the rows are in input order: files sorted, records in file order
    sources = [r["source"] for r in rows]
    assert sources == sorted(sources, key=lambda s: (Path(s).parent != root, s))


def test_batch_rows_do_not_depend_on_workers_or_chunks(
    mixed: tuple[Path, dict[str, Any], dict[str, str]], tmp_path: Path
) -> None:
    root, _, _ = mixed
    runs = []
    for k, opts in enumerate([["--workers", "1", "--chunk", "1"], ["--workers", "2"]]):
        out = tmp_path / f"o{k}.jsonl"
        assert run("batch", str(root), "-o", str(out), *opts)[0] == 1
        runs.append([{f: v for f, v in r.items() if f != "seconds"} for r in read_rows(out)])
    assert runs[0] == runs[1]


@pytest.mark.parametrize("suffix", [".jsonl", ".csv"])
def test_batch_resume_after_a_killed_run(
    mixed: tuple[Path, dict[str, Any], dict[str, str]], tmp_path: Path, suffix: str
) -> None:
    root, good, bad = mixed
    full = tmp_path / f"full{suffix}"
    assert run("batch", str(root), "-o", str(full))[0] == 1
    text = full.read_text()
    lines = text.splitlines(keepends=True)
    assert len(lines) > 12

    def strip(rows: list[dict[str, Any]]) -> list[tuple[Any, ...]]:
        return sorted(tuple(_norm(r[f]) for f in BATCH_FIELDS if f != "seconds") for r in rows)

    want = strip(read_rows(full))
    for cut in (0, 1, 7, len(lines) - 1):
        part = tmp_path / f"part{cut}{suffix}"
        # a run killed after `cut` lines, in the middle of writing the next one
        part.write_text("".join(lines[:cut]) + lines[cut][: len(lines[cut]) // 2])
        code, _, err = run("batch", str(root), "-o", str(part), "--resume", "--workers", "2")
        assert code == 1, err
        rows = read_rows(part)
        assert strip(rows) == want
        check_rows(rows, good, bad)
        if cut > 1:
            done = cut - 1 if suffix == ".csv" else cut
            assert f"({done} already in {part})" in err
    # resuming a finished output adds nothing (and still reports the failures)
    code, _, err = run("batch", str(root), "-o", str(full), "--resume")
    assert code == 1 and full.read_text() == text


def test_batch_resume_rejects_a_foreign_file(tmp_path: Path) -> None:
    f = tmp_path / "t.json"
    f.write_text(json.dumps(TRI))
    other = tmp_path / "other.csv"
    other.write_text("a,b\n1,2\n")
    code, _, err = run("batch", str(f), "-o", str(other), "--resume")
    assert code == 2 and "cannot resume" in err and other.read_text() == "a,b\n1,2\n"
    junk = tmp_path / "junk.jsonl"
    junk.write_text("not json\n")
    assert run("batch", str(f), "-o", str(junk), "--resume")[0] == 2


def test_batch_all_good_exits_0_and_quiet(tmp_path: Path) -> None:
    f = tmp_path / "t.wkt"
    f.write_text(_wkt(TRI) + "\n" + _wkt(SQUARE) + "\n")
    out = tmp_path / "o.jsonl"
    code, _, err = run("batch", str(f), "-o", str(out))
    assert code == 0 and "2 of 2 polygon(s) analysed" in err
    assert "polygons/s" not in err  # no progress bar when stderr is not a terminal
    code, _, err = run("batch", str(f), "-o", str(out), "--quiet")
    assert code == 0 and err == ""
    assert [r["verdict"] for r in read_rows(out)] == ["rotatable", "not_rotatable"]


def test_batch_chunks_are_bounded(
    mixed: tuple[Path, dict[str, Any], dict[str, str]],
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    batch_module = importlib.import_module("fingertrack.cli.batch")  # (the command hides it)
    sizes: list[int] = []
    real = batch_module.analyze_batch

    def spy(coords: Any, offsets: Any, workers: Any = None, **kw: Any) -> Any:
        sizes.append(len(offsets) - 1)
        assert np.asarray(coords).dtype == np.float64 and np.asarray(offsets).dtype == np.int64
        return real(coords, offsets, workers, **kw)

    monkeypatch.setattr(batch_module, "analyze_batch", spy)
    root, good, bad = mixed
    out = tmp_path / "o.jsonl"
    assert run("batch", str(root), "-o", str(out), "--chunk", "4")[0] == 1
    assert max(sizes) <= 4 and len(sizes) >= (len(good) + len(bad)) // 4
    check_rows(read_rows(out), good, bad)


def test_batch_scheduler_without_dask_is_a_usage_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "fingertrack.dask", None)  # import fails
    f = tmp_path / "t.json"
    f.write_text(json.dumps(TRI))
    out = tmp_path / "o.jsonl"
    code, _, err = run("batch", str(f), "-o", str(out), "--scheduler", "tcp://127.0.0.1:1")
    assert code == 2 and 'pip install "fingertrack[dask]"' in err and not out.exists()


def test_batch_never_reads_its_own_output(tmp_path: Path) -> None:
    root = tmp_path / "d"
    root.mkdir()
    (root / "t.csv").write_text("id,x,y\na,0,0\na,6,0\na,2,5\n")
    out = root / "out.csv"
    assert run("batch", str(root), "-o", str(out))[0] == 0
    assert run("batch", str(root), "-o", str(out))[0] == 0
    assert [r["id"] for r in read_rows(out)] == ["a"]


def test_analyze_mixed_directory(mixed: tuple[Path, dict[str, Any], dict[str, str]]) -> None:
    root, good, bad = mixed
    code, out, err = run("analyze", str(root), "--format", "jsonl")
    assert code == 1
    total = len(good) + len(bad) + 1
    assert f"{len(bad) + 1} of {total} polygon(s) failed" in err
    rows = [json.loads(line) for line in out.splitlines()]
    assert all(set(r) == set(FIELDS) for r in rows)
    check_rows([{k: r[k] for k in BATCH_FIELDS} for r in rows], good, bad)
    for r in rows:
        if r["verdict"] == "rotatable":
            assert r["reason"] == "cycle_found" and r["direction"] in ("ccw", "cw")
    # the same through the batch engine
    code, table, _ = run("analyze", str(root))
    assert code == 1
    lines = table.splitlines()
    assert lines[0].split()[:4] == ["id", "n", "convex", "verdict"]
    assert len(lines) == 2 + total
    assert any(line.startswith("g1 ") and "rotatable" in line for line in lines)


def test_budget_option_matches_analyze(
    mixed: tuple[Path, dict[str, Any], dict[str, str]], tmp_path: Path
) -> None:
    root, good, _ = mixed
    out = tmp_path / "o.jsonl"
    assert run("batch", str(root), "-o", str(out), "--budget", "1")[0] == 1
    code, text, _ = run("analyze", str(root), "--format", "jsonl", "--budget", "1")
    assert code == 1
    batch_rows: dict[str, Any] = {}
    analyze_rows: dict[str, Any] = {}
    for rows, keyed in (
        (read_rows(out), batch_rows),
        (map(json.loads, text.splitlines()), analyze_rows),
    ):
        for r in rows:
            keyed.setdefault(f"{r['source']}|{r['id']}", r)  # the first "p" of c.csv
    verdicts = {key: ft.analyze(ring, budget=1).verdict for key, ring in good.items()}
    assert "unknown" in verdicts.values()
    for key, verdict in verdicts.items():
        assert batch_rows[key]["verdict"] == analyze_rows[key]["verdict"] == verdict, key
    bad = run("batch", str(root), "-o", str(out), "--budget", "1", "--scheduler", "synchronous")
    assert bad[0] == 2
    bad = run("batch", str(root), "-o", str(out), "--workers", "2", "--scheduler", "synchronous")
    assert bad[0] == 2 and "--workers" in bad[2]


def test_batch_progress_bar_on_a_terminal(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    batch_module = importlib.import_module("fingertrack.cli.batch")
    monkeypatch.setattr(batch_module, "_stderr_is_terminal", lambda: True)
    f = tmp_path / "t.json"
    f.write_text(json.dumps([TRI, SQUARE, [[0, 0], [1, 1]]]))
    out = tmp_path / "o.jsonl"
    g = tmp_path / "t.wkt"
    g.write_text(_wkt(TRI) + "\n")
    code, _, err = run("batch", str(f), str(g), "-o", str(out))
    assert code == 1 and "4 polygons" in err and "failed=1" in err and "file 2/2" in err
    code, _, err = run("batch", str(f), "-o", str(out), "--quiet")
    assert code == 1 and err == ""


def test_batch_interrupted_exits_130_and_resumes(
    mixed: tuple[Path, dict[str, Any], dict[str, str]],
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    batch_module = importlib.import_module("fingertrack.cli.batch")
    real = batch_module._local_results

    def interrupted(*args: Any) -> Any:
        for k, rows in enumerate(real(*args)):
            if k == 2:
                raise KeyboardInterrupt
            yield rows

    monkeypatch.setattr(batch_module, "_local_results", interrupted)
    root, good, bad = mixed
    out = tmp_path / "o.csv"
    code, _, err = run("batch", str(root), "-o", str(out), "--chunk", "3")
    assert code == 130 and "interrupted after 6 new row(s)" in err and "--resume" in err
    assert len(read_rows(out)) == 6  # two whole chunks, flushed
    monkeypatch.setattr(batch_module, "_local_results", real)
    assert run("batch", str(root), "-o", str(out), "--resume")[0] == 1
    check_rows(read_rows(out), good, bad)


def test_batch_unwritable_output_is_a_usage_error(tmp_path: Path) -> None:
    f = tmp_path / "t.json"
    f.write_text(json.dumps(TRI))
    code, _, err = run("batch", str(f), "-o", str(tmp_path / "no" / "such" / "o.jsonl"))
    assert code == 2 and "cannot write" in err


def test_batch_memory_does_not_grow_with_the_input(tmp_path: Path) -> None:
    """Streaming: the peak of Python allocations is the same for 400 and 2000 polygons (all
    2000 items read at once take several times more)."""
    import tracemalloc

    lines = [ft.random_convex_polygon(8, seed=s).to_wkt() for s in range(50)]
    peaks = {}
    for n in (100, 400, 2000):  # the first run warms up (imports, caches)
        f = tmp_path / f"m{n}.wkt"
        f.write_text("".join(lines[k % 50] + "\n" for k in range(n)))
        tracemalloc.start()
        try:
            code = run("batch", str(f), "-o", str(tmp_path / f"m{n}.jsonl"), "--chunk", "100")[0]
            peaks[n] = tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()
        assert code == 0
    tracemalloc.start()
    try:
        everything = read_polygons(tmp_path / "m2000.wkt")
        loaded = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert len(everything) == 2000 and len(read_rows(tmp_path / "m2000.jsonl")) == 2000
    assert peaks[2000] < 1.5 * peaks[400] and peaks[2000] < loaded / 3, (peaks, loaded)


# ---------------------------------------------------------------------------- property
_point = st.tuples(st.integers(-3, 3), st.integers(-3, 3)).map(list)
_junk = st.lists(_point, min_size=3, max_size=6)
_convex = st.builds(lambda n, s: _rand(n, s), st.integers(3, 12), st.integers(0, 10**6))
_records = st.lists(
    st.tuples(st.one_of(_convex, _junk), st.sampled_from(["json", "wkt", "csv", "geojson"])),
    min_size=1,
    max_size=12,
)


@settings(
    max_examples=15, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(_records, st.integers(1, 5), st.sampled_from(["1", "2"]))
def test_batch_rows_equal_analyze_on_random_inputs(
    tmp_path_factory: pytest.TempPathFactory,
    records: list[tuple[list[list[int]], str]],
    chunk: int,
    workers: str,
) -> None:
    """Random valid and junk rings, spread over the four formats: each row is
    ``ft.analyze`` of the ring as written (a closed ring for WKT and GeoJSON)."""
    root = tmp_path_factory.mktemp("random")
    by_format: dict[str, list[list[list[int]]]] = {}
    for ring, fmt in records:
        by_format.setdefault(fmt, []).append(ring)
    expected: dict[str, Any] = {}
    for fmt, rings in by_format.items():
        f = root / f"p.{fmt}"
        if fmt == "json":
            f.write_text(json.dumps(rings))
            keys = [f"{f}|{f}:{k}" for k in range(len(rings))]
            written = rings
        elif fmt == "wkt":
            f.write_text("".join(_wkt(r) + "\n" for r in rings))
            keys = [f"{f}|{f}:{k}" for k in range(len(rings))]
            written = [_closed(r) for r in rings]
        elif fmt == "geojson":
            feats = [
                {"type": "Feature", "id": f"f{k}", "properties": {}, "geometry": _geom(r)}
                for k, r in enumerate(rings)
            ]
            f.write_text(json.dumps({"type": "FeatureCollection", "features": feats}))
            keys = [f"{f}|f{k}" for k in range(len(rings))]
            written = [_closed(r) for r in rings]
        else:
            rows = [f"c{k},{x},{y}\n" for k, r in enumerate(rings) for x, y in r]
            f.write_text("id,x,y\n" + "".join(rows))
            keys = [f"{f}|c{k}" for k in range(len(rings))]
            written = rings
        expected.update(zip(keys, written, strict=True))
    out = root / "out.jsonl"
    code, _, _ = run(
        "batch", str(root), "-o", str(out), "--chunk", str(chunk), "--workers", workers
    )
    rows = {f"{r['source']}|{r['id']}": r for r in read_rows(out)}
    assert set(rows) == set(expected)
    failed = False
    for key, ring in expected.items():
        row = rows[key]
        try:
            a = ft.analyze(ring)
        except ft.errors.FingertrackError as e:
            failed = True
            assert row["error"] is not None and row["error"].startswith(type(e).__name__ + ": ")
            assert row["verdict"] is None
            continue
        assert row["error"] is None, (key, row["error"])
        assert row["verdict"] == a.verdict and row["n_pairs"] == a.n_pairs
        assert row["cycle"] == (list(a.cycle.edges) if a.cycle is not None else None)
    assert code == (1 if failed else 0)


def test_batch_stopped_by_the_environment_exits_3_and_resumes(
    mixed: tuple[Path, dict[str, Any], dict[str, str]],
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    batch_module = importlib.import_module("fingertrack.cli.batch")
    real_results, real_writer = batch_module._local_results, batch_module._writer

    def failing(*args: Any) -> Any:  # e.g. a dask scheduler that goes away
        for k, rows in enumerate(real_results(*args)):
            if k == 1:
                raise TimeoutError("Timed out trying to connect to tcp://127.0.0.1:1")
            yield rows

    monkeypatch.setattr(batch_module, "_local_results", failing)
    root, good, bad = mixed
    out = tmp_path / "o.jsonl"
    code, _, err = run("batch", str(root), "-o", str(out), "--chunk", "4")
    assert code == 3 and "the analysis stopped: TimeoutError: Timed out" in err
    assert "4 new row(s) written are complete" in err and len(read_rows(out)) == 4
    monkeypatch.setattr(batch_module, "_local_results", real_results)

    def full_disk(out_: Any, suffix: str, header: bool) -> Any:
        write = real_writer(out_, suffix, header)
        written = []

        def write_some(row: dict[str, Any]) -> None:
            if len(written) == 3:
                raise OSError(28, "No space left on device")
            written.append(row)
            write(row)

        return write_some

    monkeypatch.setattr(batch_module, "_writer", full_disk)
    code, _, err = run("batch", str(root), "-o", str(out), "--resume", "--chunk", "4")
    assert code == 3 and "cannot write the output: [Errno 28] No space left" in err
    monkeypatch.setattr(batch_module, "_writer", real_writer)
    assert run("batch", str(root), "-o", str(out), "--resume")[0] == 1
    check_rows(read_rows(out), good, bad)


def test_resume_reads_out_along_with_the_inputs(
    mixed: tuple[Path, dict[str, Any], dict[str, str]], tmp_path: Path
) -> None:
    """In input order, OUT is matched row by row (no table of keys); in another order, the
    remaining keys are matched by (source, id)."""
    batch_module = importlib.import_module("fingertrack.cli.batch")
    root, good, bad = mixed
    full = tmp_path / "full.jsonl"
    assert run("batch", str(root), "-o", str(full))[0] == 1
    lines = full.read_text().splitlines(keepends=True)
    items = list(iter_polygons(root))
    part = tmp_path / "part.jsonl"
    part.write_text("".join(lines[:10]))
    previous = batch_module._Previous(part, ".jsonl")
    assert [previous.skip(item) for item in items[:12]] == [True] * 10 + [False] * 2
    assert previous._rest is None and previous._file is None and previous.skipped == 10
    # the same inputs in another order: the rest of OUT is matched by key
    files = sorted({Path(item.source) for item in items}, reverse=True)
    code, _, err = run("batch", *map(str, files), "-o", str(part), "--resume")
    assert code == 1 and "(10 already in" in err
    check_rows(read_rows(part), good, bad)


def test_resume_stops_on_a_corrupt_row_before_writing(tmp_path: Path) -> None:
    f = tmp_path / "t.json"
    f.write_text(json.dumps([TRI, SQUARE, TRI]))
    out = tmp_path / "o.jsonl"
    assert run("batch", str(f), "-o", str(out))[0] == 0
    lines = out.read_text().splitlines(keepends=True)
    out.write_text(lines[0] + "garbage\n")
    code, _, err = run("batch", str(f), "-o", str(out), "--resume")
    assert code == 2 and "line 2" in err and out.read_text() == lines[0] + "garbage\n"
    cut = tmp_path / "o.csv"  # killed while writing the CSV header
    cut.write_text("id,source,n,con")
    assert run("batch", str(f), "-o", str(cut), "--resume")[0] == 0
    rows = read_rows(cut)
    assert [r["verdict"] for r in rows] == ["rotatable", "not_rotatable", "rotatable"]
