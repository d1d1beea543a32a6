"""Audit of SPEC 9 (public names, signatures, defaults, return shapes, error classes) and
SPEC 10 (the command line, run as a subprocess on files written here, rows compared with
``ft.analyze`` on polygons parsed independently of ``ft.io``)."""

from __future__ import annotations

import csv
import inspect
import io
import json
import math
import subprocess
import sys
from importlib import import_module
from pathlib import Path
from typing import Any

import networkx as nx
import numpy as np
import pytest

import fingertrack as ft

ref = import_module("fingertrack_audit_ref")  # tests/test_audit_ref.py, see conftest.py
TRI = [[0, 0], [6, 0], [2, 5]]
HEX = [[12, 0], [102, 0], [108, 15], [48, 90], [36, 90], [4, 10]]


def params(f: Any) -> dict[str, Any]:
    return {k: p.default for k, p in inspect.signature(f).parameters.items() if k not in ("self",)}


E = inspect.Parameter.empty


@pytest.mark.parametrize(
    ("name", "expected"),
    [
        ("Polygon", {"vertices": E, "merge_collinear": False}),
        ("edge_shadows", {"polygon": E}),
        ("extended_shadow_polygon", {"polygon": E}),
        (
            "pairing_graph",
            {"polygon": E, "rule": "strict", "method": "auto", "restricted": False},
        ),
        ("step_graph", {"polygon": E}),
        ("find_robust_cycles", {"polygon": E, "max_length": 9}),
        ("find_robust_cycle", {"polygon": E}),
        ("analyze", {"polygon": E, "max_length": 9, "budget": None}),
        ("analyze_batch", {"coords": E, "offsets": None, "workers": None}),
        ("random_convex_polygon", {"n": E, "seed": None}),
        ("replay", {"laps": 1, "samples_per_step": 64}),
    ],
)
def test_spec9_signatures_and_defaults(name: str, expected: dict) -> None:
    got = params(getattr(ft, name))
    for k, v in expected.items():
        assert k in got, (name, k)
        assert got[k] == v, (name, k, got[k])
    # SPEC order of the positional parameters
    order = [k for k in got if k in expected]
    assert order == list(expected)


def test_spec9_object_attributes() -> None:
    P = ft.Polygon(HEX)
    for a in ("vertices", "n", "is_convex", "area", "input_reversed", "input_index"):
        assert hasattr(P, a)
    for a in ("from_wkt", "from_geojson", "from_shapely", "to_geojson", "to_wkt"):
        assert callable(getattr(P, a))
    assert P.vertices.shape == (6, 2) and P.n == 6
    s = ft.edge_shadows(P)[0]
    assert {"edge", "vertices", "exit_left", "exit_right"} <= set(dir(s))
    X = ft.extended_shadow_polygon(P)
    assert len(X.parent_edge) == len(X.vertices)  # one entry per fragment (closed ring)
    G = ft.pairing_graph(P)
    assert isinstance(G, nx.Graph) and sorted(G.nodes) == list(range(6))
    v = ref.canonical(HEX)
    for i in range(6):
        d = ref.sub(v[(i + 1) % 6], v[i])
        assert G.nodes[i]["length"] == pytest.approx(math.hypot(float(d[0]), float(d[1])))
    for *_, d in G.edges(data=True):
        assert {"apex", "theta", "rho_interval", "length_interval"} <= set(d)
    S = ft.step_graph(P)
    assert isinstance(S, nx.DiGraph)
    for _, d in S.nodes(data=True):
        assert {"sense", "apex", "rho_interval"} <= set(d)
    for *_, d in S.edges(data=True):
        assert "tracker" in d
    c = ft.find_robust_cycle(P)
    m = len(c.edges)
    assert c.apexes.shape == (m, 2) and c.step_angles.shape == (m,)
    assert c.landing_distances.shape == (m,) and c.grip_centres.shape == (m, 2)
    for a in ("edges", "direction", "rotation_per_lap", "slack", "schedule", "to_dict"):
        assert hasattr(c, a)
    json.dumps(c.to_dict())
    a = ft.analyze(P)
    for x in ("verdict", "cycle", "graph", "reason", "to_dict"):
        assert hasattr(a, x)
    assert isinstance(a.graph, nx.Graph)
    json.dumps(a.to_dict())
    T = ft.replay(P, c)
    N = len(T.phi)
    assert N == m * 64  # samples_per_step=64, every step's start and end included
    assert T.t.shape == (N, 2) and T.contacts.shape == (N, 3, 2)
    assert T.contact_edges.shape == (N, 3) and T.step.shape == (N,)
    g = ft.Grip(P, fixed=[(0, (50.0, 0.0)), (4, (20.0, 50.0))], tracker=2)
    for x in ("centre", "apex", "circle", "pose", "contacts", "icr", "pusher_circle"):
        assert hasattr(g, x)
    assert set(g.limits()) == {"ccw", "cw"}
    for d in ("ccw", "cw"):
        b = g.block_angle(d)
        assert b is None or b >= 0
    assert g.contacts(0.1).shape == (3, 2)
    for f in ("three_finger", "four_finger", "polygon_rotation", "robust"):
        assert callable(getattr(ft.protocols, f))
    assert callable(ft.plot.draw) and callable(ft.plot.animate)


def test_spec9_error_hierarchy() -> None:
    er = ft.errors
    assert issubclass(er.InvalidPolygonError, ValueError)
    assert issubclass(er.InvalidPolygonError, er.FingertrackError)
    for c in (
        "TooFewVerticesError",
        "NonFiniteCoordinateError",
        "DuplicateVertexError",
        "CollinearVerticesError",
        "SelfIntersectionError",
        "ZeroAreaError",
    ):
        assert issubclass(getattr(er, c), er.InvalidPolygonError)
    for c in ("InvalidInputError", "InvalidGripError", "NotConvexError", "InternalError"):
        assert issubclass(getattr(er, c), er.FingertrackError)
    assert issubclass(er.InvalidInputError, ValueError)
    assert issubclass(er.InvalidInputTypeError, er.InvalidInputError)
    assert issubclass(er.InvalidInputTypeError, TypeError)
    assert ft.FingertrackError is er.FingertrackError


@pytest.mark.parametrize(
    ("coords", "cls", "text"),
    [
        ([(0, 0), (1, 0)], "TooFewVerticesError", "got 2"),
        ([(0, 0), (1, math.nan), (0, 1)], "NonFiniteCoordinateError", "vertex 1"),
        ([(0, 0), (1, 0), (1, 1), (1, 0), (0, 1)], "DuplicateVertexError", "1 and 3"),
        ([(0, 0), (1, 0), (2, 0), (1, 1)], "CollinearVerticesError", "vertex 1"),
        ([(0, 0), (1, 1), (1, 0), (0, 1)], "SelfIntersectionError", "edge 0 and edge 2"),
        ([(0, 0), (1, 0), (2, 0)], "ZeroAreaError", "zero area"),
        ([(0, 0, 0), (1, 0, 0), (0, 1, 0)], "InvalidInputError", r"\(3, 3\)"),
    ],
)
def test_errors_are_typed_and_name_the_bad_value(coords: Any, cls: str, text: str) -> None:
    with pytest.raises(getattr(ft.errors, cls), match=text):
        ft.Polygon(coords)


@pytest.mark.parametrize("n", [3, 4, 7, 30, 200])
def test_random_convex_polygon_is_a_strictly_convex_lattice_polygon(n: int) -> None:
    for seed in (0, 1, 2**63 + 5):
        P = ft.random_convex_polygon(n, seed=seed)
        assert P.n == n
        v = np.asarray(P.vertices)
        assert (v == np.round(v)).all()  # integer lattice
        assert ref.is_convex([ref.fr(p) for p in v])  # strictly convex, decided exactly
        assert not P.input_reversed
        again = ft.random_convex_polygon(n, seed=seed)
        assert np.array_equal(again.vertices, v)
    assert ft.random_convex_polygon(n).n == n


# ----------------------------------------------------------------------------- CLI
def run(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "fingertrack", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=120,
    )


def _expected(coords: list) -> dict:
    a = ft.analyze(coords)
    return {
        "verdict": a.verdict,
        "cycle": list(a.cycle.edges) if a.cycle else None,
        "n_pairs": a.n_pairs,
        "n": ft.Polygon(coords).n,
        "convex": ft.Polygon(coords).is_convex,
    }


def _polygons() -> list[list]:
    out = [TRI, HEX, [[0, 0], [1, 0], [1, 1], [0, 1]]]
    out.append([[0, 0], [2, 5], [6, 0]])  # clockwise
    out.append([[0.6, 0], [5.1, 0], [5.4, 0.75], [2.4, 4.5], [1.8, 4.5], [0.2, 0.5]])
    out.append([[0, 0], [6, 0], [6, 4], [5, 4], [5, 1], [1, 1], [1, 4], [0, 4]])  # a U
    for seed in range(3):
        out.append(ft.random_convex_polygon(9, seed=seed).vertices.tolist())
    return out


def test_cli_analyze_every_format_matches_analyze(tmp_path: Path) -> None:
    polys = _polygons()
    (tmp_path / "list.json").write_text(json.dumps(polys))
    (tmp_path / "parts.wkt").write_text(
        "\n".join(
            "POLYGON ((" + ", ".join(f"{x!r} {y!r}" for x, y in [*p, p[0]]) + "))" for p in polys
        )
        + "\n"
    )
    fc = {
        "type": "FeatureCollection",
        "features": [
            {
                "type": "Feature",
                "id": f"f{k}",
                "properties": {"name": f"part-{k}"},
                "geometry": {"type": "Polygon", "coordinates": [[*p, p[0]]]},
            }
            for k, p in enumerate(polys)
        ],
    }
    (tmp_path / "parts.geojson").write_text(json.dumps(fc))
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(["id", "x", "y"])
    for k, p in enumerate(polys):
        for x, y in p:
            w.writerow([f"c{k}", repr(float(x)), repr(float(y))])
    (tmp_path / "parts.csv").write_text(buf.getvalue())
    expected = [_expected(p) for p in polys]
    ids = {
        "list.json": [f"list.json:{k}" for k in range(len(polys))],
        "parts.wkt": [f"parts.wkt:{k}" for k in range(len(polys))],
        "parts.geojson": [f"f{k}" for k in range(len(polys))],
        "parts.csv": [f"c{k}" for k in range(len(polys))],
    }
    files = list(ids)
    r = run("analyze", *files, "--format", "jsonl", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "Traceback" not in r.stderr
    rows = [json.loads(line) for line in r.stdout.splitlines() if line.strip()]
    assert [row["id"] for row in rows] == [i for f in files for i in ids[f]]
    for row, exp in zip(rows, expected * len(files), strict=True):
        for k, v in exp.items():
            assert row[k] == v, (row["id"], k, row[k], v)
        assert row["error"] is None
    # SPEC 10: Feature.id first, else the property named by --id-field (default "id")
    for f in fc["features"]:
        f["properties"]["id"] = "prop-" + f.pop("id")
    (tmp_path / "noid.geojson").write_text(json.dumps(fc))
    r = run("analyze", "noid.geojson", "--format", "json", cwd=tmp_path)
    assert r.returncode == 0
    assert [row["id"] for row in json.loads(r.stdout)] == [f"prop-f{k}" for k in range(len(polys))]
    r = run("analyze", "noid.geojson", "--format", "json", "--id-field", "name", cwd=tmp_path)
    assert r.returncode == 0
    assert [row["id"] for row in json.loads(r.stdout)] == [f"part-{k}" for k in range(len(polys))]
    # csv output: same verdicts
    r = run("analyze", "list.json", "--format", "csv", cwd=tmp_path)
    got = list(csv.DictReader(io.StringIO(r.stdout)))
    assert [g["verdict"] for g in got] == [e["verdict"] for e in expected]


def test_cli_batch_rows_fields_and_exit_status(tmp_path: Path) -> None:
    polys = _polygons()
    bad = [[[0, 0], [1, 0]], [[0, 0], [1, 1], [1, 0], [0, 1]], [[0, 0], [1, 0], "x"]]
    (tmp_path / "mixed.json").write_text(json.dumps(polys + bad))
    (tmp_path / "good.json").write_text(json.dumps(polys))
    for suffix in ("jsonl", "csv"):
        out = tmp_path / f"out.{suffix}"
        r = run("batch", "mixed.json", "-o", out.name, "--workers", "2", cwd=tmp_path)
        assert r.returncode == 1, r.stderr  # some failed
        assert "Traceback" not in r.stderr
        if suffix == "jsonl":
            rows = [json.loads(line) for line in out.read_text().splitlines()]
        else:
            rows = list(csv.DictReader(io.StringIO(out.read_text())))
        assert len(rows) == len(polys) + len(bad)
        fields = [
            "id",
            "source",
            "n",
            "convex",
            "verdict",
            "cycle",
            "rotation_per_lap",
            "slack",
            "n_pairs",
            "seconds",
            "error",
        ]
        assert set(fields) <= set(rows[0])
        rows.sort(key=lambda row: int(str(row["id"]).rsplit(":", 1)[1]))
        for k, p in enumerate(polys):
            exp = _expected(p)
            assert rows[k]["verdict"] == exp["verdict"]
            if suffix == "jsonl":
                assert rows[k]["cycle"] == exp["cycle"] and rows[k]["error"] is None
                if exp["cycle"]:
                    c = ft.find_robust_cycle(p)
                    assert rows[k]["rotation_per_lap"] == pytest.approx(c.rotation_per_lap)
                    assert rows[k]["slack"] == pytest.approx(c.slack)
        for k in range(len(polys), len(rows)):
            assert rows[k]["error"]
    r = run("batch", "good.json", "-o", "g.jsonl", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    for args in (("batch", "good.json"), ("batch", "good.json", "-o", "x.txt"), ("frobnicate",)):
        r = run(*args, cwd=tmp_path)
        assert r.returncode == 2 and "Traceback" not in r.stderr


def test_cli_bad_files_never_traceback(tmp_path: Path) -> None:
    (tmp_path / "empty.json").write_text("")
    (tmp_path / "bin.wkt").write_bytes(b"\x00\xff\xfe POLYGON ((")
    (tmp_path / "deep.json").write_text("[" * 5000 + "]" * 5000)
    (tmp_path / "nan.json").write_text("[[0, 0], [NaN, 1], [1, 0]]")
    (tmp_path / "big.json").write_text("[[0, 0], [1e400, 1], [1, 0]]")
    (tmp_path / "obj.geojson").write_text('{"type": "Feature", "geometry": {"type": "Point"}}')
    (tmp_path / "hdr.csv").write_text("x,y\n0,0\n1,0\n0,1\n")
    files = ["empty.json", "bin.wkt", "deep.json", "nan.json", "big.json", "obj.geojson", "hdr.csv"]
    r = run("analyze", *files, "--format", "jsonl", "missing.json", cwd=tmp_path)
    assert r.returncode == 1
    assert "Traceback" not in r.stderr and "Traceback" not in r.stdout
    rows = [json.loads(line) for line in r.stdout.splitlines() if line.strip()]
    assert len(rows) == len(files) + 1
    assert all(row["error"] for row in rows)


def test_cli_random_writes_the_seeded_polygon(tmp_path: Path) -> None:
    r = run("random", "--n", "9", "--seed", "5", "-o", "part.json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    got = np.array(json.loads((tmp_path / "part.json").read_text()), dtype=float)
    assert np.array_equal(got, ft.random_convex_polygon(9, seed=5).vertices)


# docs/cli.md's table of BatchResult.error_code (SPEC 9: the error classes in SPEC order)
ERROR_RINGS = [
    ([[0, 0], [1, 0]], 1, "TooFewVerticesError"),
    ([[0, 0], [1, math.inf], [0, 1]], 2, "NonFiniteCoordinateError"),
    ([[0, 0], [1, 0], [1, 1], [1, 0], [0, 1]], 3, "DuplicateVertexError"),
    ([[0, 0], [1, 0], [2, 0], [1, 1]], 4, "CollinearVerticesError"),
    ([[0, 0], [1, 1], [1, 0], [0, 1]], 5, "SelfIntersectionError"),
    ([[0, 0], [1, 0], [2, 0]], 6, "ZeroAreaError"),
]


def test_batch_rows_equal_analyze_and_error_codes_follow_spec_order() -> None:
    good = _polygons()
    rings = good + [r for r, _, _ in ERROR_RINGS]
    for flat in (False, True):
        if flat:
            coords = np.concatenate([np.asarray(r, dtype=float) for r in rings])
            offsets = np.cumsum([0] + [len(r) for r in rings])
            B = ft.analyze_batch(coords, offsets, workers=2)
        else:
            B = ft.analyze_batch(rings, workers=1)
        assert B.verdict.dtype == np.uint8
        codes = {"not_rotatable": 0, "rotatable": 1, "unknown": 2}
        for k, p in enumerate(good):
            a = ft.analyze(p)
            assert B.verdict[k] == codes[a.verdict] and B.error_code[k] == 0
            assert B.n_pairs[k] == a.n_pairs
            cyc = tuple(B.cycle_edges[B.cycle_offsets[k] : B.cycle_offsets[k + 1]].tolist())
            assert cyc == (a.cycle.edges if a.cycle else ())
            if a.cycle:
                assert B.rotation_per_lap[k] == pytest.approx(a.cycle.rotation_per_lap)
        errors = {row: (cls, msg) for row, cls, msg in B.errors}
        for j, (ring, code, cls) in enumerate(ERROR_RINGS):
            k = len(good) + j
            assert B.verdict[k] == 255 and B.error_code[k] == code
            assert errors[k][0] == cls
            with pytest.raises(getattr(ft.errors, cls)) as exc:
                ft.Polygon(ring)
            assert errors[k][1] == str(exc.value)


def test_cli_huge_json_integer_is_an_error_row(tmp_path: Path) -> None:
    big = "1" + "0" * 400
    (tmp_path / "big.json").write_text(f"[[[0, 0], [6, 0], [2, 5]], [[0, 0], [{big}, 0], [0, 1]]]")
    r = run("analyze", "big.json", "--format", "jsonl", cwd=tmp_path)
    assert "Traceback" not in r.stderr
    assert r.returncode == 1
    rows = [json.loads(line) for line in r.stdout.splitlines() if line.strip()]
    assert rows[0]["verdict"] == "rotatable" and rows[1]["error"]
    assert rows[1]["error"].startswith("NonFiniteCoordinateError: big.json#ring 1: vertex 1 ")
    assert "401 digits" in rows[1]["error"]
    r = run("batch", "big.json", "-o", "out.jsonl", cwd=tmp_path)
    assert r.returncode == 1, r.stderr
    out = [json.loads(line) for line in (tmp_path / "out.jsonl").read_text().splitlines()]
    assert len(out) == 2 and out[0]["verdict"] == "rotatable"
    assert out[1]["error"].startswith("NonFiniteCoordinateError: ")
    (tmp_path / "one.json").write_text(f"[[0, 0], [{big}, 0], [0, 1]]")
    r = run("draw", "one.json", "-o", "fig.png", cwd=tmp_path)
    assert "Traceback" not in r.stderr and r.returncode == 1
    assert "NonFiniteCoordinateError" in r.stderr
    assert not (tmp_path / "fig.png").exists()


def test_cli_json_boolean_coordinate_is_an_error_row(tmp_path: Path) -> None:
    (tmp_path / "b.json").write_text("[[0, 0], [6, 0], [2, true]]")
    r = run("analyze", "b.json", "--format", "jsonl", cwd=tmp_path)
    assert "Traceback" not in r.stderr and r.returncode == 1
    (row,) = [json.loads(line) for line in r.stdout.splitlines() if line.strip()]
    assert row["verdict"] is None
    assert row["error"].startswith("InvalidInputTypeError: ") and "not booleans" in row["error"]


_T = [(0, 0), (6, 0), (2, 5)]
_HUGE = 10**400


def _grip() -> ft.Grip:
    return ft.Grip(_T, fixed=[(0, (2.5, 0)), (2, (0.8, 2))], tracker=1)


@pytest.mark.parametrize(
    "call",
    [
        pytest.param(lambda: ft.analyze(_T, budget=2**64), id="budget=2**64"),
        pytest.param(lambda: ft.find_robust_cycles(_T, budget=2**64), id="find-budget"),
        pytest.param(
            lambda: ft.replay(_T, ft.find_robust_cycle(_T), laps=_HUGE),
            id="replay-laps",
        ),
        pytest.param(
            lambda: ft.Grip(_T, fixed=[(0, (2.5, 0)), (2, (0.8, 2))], tracker=1, on_edge_tol=_HUGE),
            id="on_edge_tol",
        ),
        pytest.param(lambda: _grip().pose(_HUGE), id="pose"),
        pytest.param(lambda: ft.Polygon(_T).input_index(_HUGE), id="input_index"),
        # the same kind of values where the wrappers already do it right
        pytest.param(lambda: ft.analyze(_T, max_length=_HUGE), id="max_length"),
        pytest.param(lambda: ft.pairing_graph(_T, min_theta=_HUGE), id="min_theta"),
        pytest.param(lambda: ft.analyze_batch([_T], workers=_HUGE), id="workers"),
        pytest.param(lambda: ft.random_convex_polygon(_HUGE), id="n"),
    ],
)
def test_huge_integer_arguments_are_typed_errors(call: Any) -> None:
    with pytest.raises(ft.errors.InvalidInputError) as exc:
        call()
    # the message names the value (huge ones shortened: "... (401 digits)")
    text = str(exc.value)
    assert any(v in text for v in ("401 digits", str(2**64), "10000000000")), text


_P = ft.Polygon(_T)
_UNTYPED = (
    "audit: {what} (SPEC 9: bad input is an InvalidInputError / InvalidInputTypeError "
    "naming the value, never a bare Python exception or a silent coercion)"
)


@pytest.mark.parametrize(
    "call",
    [
        pytest.param(
            lambda: _P.input_index(None),
            id="input_index-None",
        ),
        pytest.param(
            lambda: _P.input_index(math.nan),
            id="input_index-nan",
        ),
        pytest.param(
            lambda: _P.input_index(1.5),
            id="input_index-1.5",
        ),
        pytest.param(
            lambda: _P.edge(None),
            id="edge-None",
        ),
        pytest.param(
            lambda: ft.analyze_batch(np.array(_T, dtype=float), [0, [1]]),
            id="batch-ragged-offsets",
        ),
        pytest.param(
            lambda: ft.protocols.exact_cycle(_T, alpha=-math.inf),
            id="exact_cycle-alpha-inf",
        ),
        pytest.param(
            lambda: ft.replay(_T, ft.find_robust_cycle(_T), samples_per_step=2**63),
            id="replay-samples-2**63",
        ),
        # neighbours that are already right
        pytest.param(lambda: _P.input_index(3), id="input_index-out-of-range"),
        pytest.param(lambda: ft.protocols.exact_cycle(_T, alpha=math.nan), id="alpha-nan"),
        pytest.param(
            lambda: ft.replay(_T, ft.find_robust_cycle(_T), samples_per_step=1), id="sps-1"
        ),
    ],
)
def test_bad_arguments_are_typed_errors(call: Any) -> None:
    with pytest.raises((ft.errors.InvalidInputError, ft.errors.InvalidGripError)):
        call()


@pytest.mark.parametrize("i", [None, math.nan, 1.5, 1.0, "1", True, np.bool_(True), [1]])
def test_edge_indices_must_be_integers(i: Any) -> None:
    """Polygon.input_index / edge never truncate or coerce: a non-integer (bools too, as
    elsewhere in the package) is an InvalidInputTypeError naming the value."""
    P = ft.Polygon(_T)
    for f in (P.input_index, P.edge):
        with pytest.raises(ft.errors.InvalidInputTypeError, match="edge index must be an integer"):
            f(i)
    for k in (2, np.int64(2), np.uint8(2)):
        assert P.input_index(k) == 2 and P.edge(k).tolist() == [[2.0, 5.0], [0.0, 0.0]]
    for k in (3, -1, 10**400, np.int64(3)):
        with pytest.raises(ft.errors.InvalidInputError, match="out of range"):
            P.input_index(k)
        with pytest.raises(ft.errors.InvalidInputError, match="out of range"):
            P.edge(k)


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        pytest.param(
            ("analyze", "tri.json", "--budget", str(2**64)),
            "budget",
            id="analyze-budget-2**64",
        ),
        pytest.param(
            ("random", "--n", "5", "--seed", str(2**64), "-o", "r.json"),
            "--seed",
            id="random-seed-2**64",
        ),
        pytest.param(("random", "--n", "2", "-o", "r.json"), "--n", id="random-n-2"),
    ],
)
def test_cli_bad_option_values_are_usage_errors(tmp_path: Path, args: tuple, needle: str) -> None:
    (tmp_path / "tri.json").write_text(json.dumps(TRI))
    r = run(*args, cwd=tmp_path)
    assert "Traceback" not in r.stderr
    assert r.returncode == 2
    assert needle in r.stderr


@pytest.mark.parametrize(
    "call",
    [
        pytest.param(
            lambda: ft.protocols.robust(_T, 5),
            id="robust-cycle-5",
        ),
        pytest.param(
            lambda: ft.plot.draw(_T, analysis=5),
            id="draw-analysis-5",
        ),
        pytest.param(
            lambda: ft.plot.draw(_T, ax=5),
            id="draw-ax-5",
        ),
        pytest.param(
            lambda: ft.plot.animate(_T, ft.find_robust_cycle(_T), fps=math.nan),
            id="animate-fps-nan",
        ),
        pytest.param(lambda: ft.plot.draw(_T, step=-1), id="draw-step-typed"),
    ],
)
def test_bad_arguments_of_protocols_and_plots_are_typed_errors(call: Any) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    try:
        with pytest.raises(ft.errors.FingertrackError):
            call()
    finally:
        plt.close("all")


def test_analysis_counts_match_its_graphs() -> None:
    for P in (ft.Polygon(HEX), ft.random_convex_polygon(30, seed=4)):
        a = ft.analyze(P)
        assert a.n_pairs == a.graph.number_of_edges() == ft.pairing_graph(P).number_of_edges()
        assert a.n_nodes == a.step_graph.number_of_nodes() == ft.step_graph(P).number_of_nodes()
        assert sorted(a.step_graph.edges) == sorted(ft.step_graph(P).edges)


@pytest.mark.parametrize("seed", range(12))
def test_analysis_n_arcs_is_the_number_of_step_graph_arcs(seed: int) -> None:
    """Analysis.n_arcs counts the step graph's (compatible) arcs, also when the search proved
    acyclic_step_graph from the same-sense continuations alone (cost["compat_checked"]
    False, cost["n_arcs"] then counting the continuations, of which the arcs are a subset)."""
    P = (
        ft.random_convex_polygon(30, seed=0)
        if seed == 0
        else ft.random_convex_polygon(8 + 2 * seed, seed=seed)
    )
    a = ft.analyze(P)
    g = ft.step_graph(P)
    assert a.n_arcs == a.step_graph.number_of_edges() == g.number_of_edges()
    assert a.n_nodes == g.number_of_nodes()
    assert a.to_dict()["n_arcs"] == a.n_arcs
    if a.cost["compat_checked"]:
        assert a.cost["n_arcs"] == a.n_arcs
    else:
        assert a.cost["n_arcs"] >= a.n_arcs
    if seed == 0:
        assert (a.n_arcs, a.cost["n_arcs"], a.cost["compat_checked"]) == (4, 8, False)


def test_cli_demo_rows_equal_analyze_on_its_parts(tmp_path: Path) -> None:
    """SPEC 10 demo: verdicts and certificates of the built-in parts (TV1 triangle, TV4
    hexagon, a random convex part), and the figures, written to --out."""
    r = run("demo", "--out", "d", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    out = tmp_path / "d"
    assert (out / "demo.png").stat().st_size > 0 and (out / "demo.gif").stat().st_size > 0
    data = json.loads((out / "demo.json").read_text())
    polys = data["polygons"]
    assert polys["TV1 triangle"] == [[0, 0], [6, 0], [2, 5]]
    assert polys["TV4 hexagon"] == HEX
    for row in data["rows"]:
        a = ft.analyze(polys[row["id"]])
        assert row["verdict"] == a.verdict and row["reason"] == a.reason
        assert row["cycle"] == (list(a.cycle.edges) if a.cycle else None)
        if a.cycle:
            assert row["slack"] == pytest.approx(a.cycle.slack)
            assert row["direction"] == a.cycle.direction
    rows = {row["id"]: row for row in data["rows"]}
    assert rows["TV1 triangle"]["cycle"] == [0, 2, 1]
    assert rows["TV4 hexagon"]["cycle"] == [0, 4, 2]


@pytest.mark.parametrize(
    "call",
    [
        pytest.param(
            lambda: ft.replay(_T, cycle=ft.find_robust_cycle(_T), samples_per_step=3),
            id="replay-cycle=",
        ),
        pytest.param(
            lambda: ft.plot.animate(
                _T, trajectory=ft.replay(_T, ft.find_robust_cycle(_T), samples_per_step=3)
            ),
            id="animate-trajectory=",
        ),
        pytest.param(
            lambda: ft.replay(_T, ft.find_robust_cycle(_T), laps=1, samples_per_step=3),
            id="replay-positional",
        ),
        pytest.param(
            lambda: ft.Grip(_T, fixed=[(0, (2.5, 0)), (2, (0.8, 2))], tracker=1).block_angle("ccw"),
            id="grip-keywords",
        ),
    ],
)
def test_spec9_keyword_names(call: Any) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    try:
        call()
    finally:
        plt.close("all")


def test_spec9_names_and_their_former_aliases_agree(tmp_path: Path) -> None:
    """`replay(P, cycle=...)` equals the positional call and the former keyword
    `plan_or_cycle=`; giving both names is a typed error; `animate(P, trajectory=..., path=...)`
    writes the file."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    c = ft.find_robust_cycle(_T)
    a = ft.replay(_T, c, samples_per_step=3)
    for b in (
        ft.replay(_T, cycle=c, samples_per_step=3),
        ft.replay(_T, plan_or_cycle=c, samples_per_step=3),
    ):
        assert np.array_equal(a.phi, b.phi) and np.array_equal(a.contacts, b.contacts)
    with pytest.raises(ft.errors.InvalidInputTypeError, match="both cycle and plan_or_cycle"):
        ft.replay(_T, c, plan_or_cycle=c)
    out = tmp_path / "a.gif"
    try:
        ft.plot.animate(_T, trajectory=a, path=out, dpi=20)
        assert out.stat().st_size > 0
        with pytest.raises(ft.errors.InvalidInputTypeError, match="both trajectory"):
            ft.plot.animate(_T, a, trajectory_or_cycle=a)
        for bad in (0, -1, math.inf, 10**400):
            with pytest.raises(
                ft.errors.InvalidInputError, match="fps must be finite and positive"
            ):
                ft.plot.animate(_T, a, fps=bad)
        with pytest.raises(ft.errors.InvalidInputTypeError, match="fps must be a number"):
            ft.plot.animate(_T, a, fps="20")
    finally:
        plt.close("all")


def test_counts_are_bounded_with_a_typed_error() -> None:
    """Protocol and replay counts beyond their documented bounds are InvalidInputErrors
    naming the value (they used to run for ever or overflow)."""
    from fingertrack.protocols import MAX_COUNT
    from fingertrack.replay import MAX_SAMPLES, MAX_SAMPLES_PER_STEP

    c = ft.find_robust_cycle(_T)
    for call in (
        lambda: ft.protocols.three_finger(_T, steps=MAX_COUNT + 1),
        lambda: ft.protocols.robust(_T, c, laps=2**63),
        lambda: ft.protocols.robust_triangle(_T, laps=_HUGE),
        lambda: ft.replay(_T, c, samples_per_step=MAX_SAMPLES_PER_STEP + 1),
        lambda: ft.replay(_T, c, laps=MAX_SAMPLES // 3 + 1, samples_per_step=2),
    ):
        with pytest.raises(ft.errors.InvalidInputError, match=r"got|samples"):
            call()
    assert len(ft.protocols.robust(_T, c, laps=3).steps) == 9
    assert len(ft.replay(_T, c, laps=2.0, samples_per_step=2)) == 12  # integral floats: as before


@pytest.mark.parametrize(
    ("cycle", "cls", "text"),
    [
        (5, ft.errors.InvalidInputTypeError, "cycle must be a RobustCycle"),
        ("cycle", ft.errors.InvalidInputTypeError, "cycle must be a RobustCycle"),
    ],
)
def test_robust_checks_its_cycle(cycle: Any, cls: type, text: str) -> None:
    with pytest.raises(cls, match=text):
        ft.protocols.robust(_T, cycle)
