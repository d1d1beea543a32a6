"""Junk thrown at every public function (issue 6, fuzzing).

Allowed outcomes: a result, or an exception of :mod:`fingertrack.errors` (never
``InternalError``, which is a caught Rust panic, and for non-numeric data a ``TypeError``
subclass). Never another exception, a crash, a NaN in an output, or an input numpy array
changed in place (each input is compared with a copy taken before the call).

The example counts follow the hypothesis profile of tests/conftest.py (``ci`` by default,
``HYPOTHESIS_PROFILE=thorough`` for a long run); each test here runs a multiple of the
profile's ``max_examples``.
"""

from __future__ import annotations

import json
import math
import tempfile
from pathlib import Path
from typing import Any

import networkx as nx
import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import fingertrack as ft
from fingertrack import errors as fe
from fingertrack.cli import main as cli_main
from fingertrack.testing import assert_no_nan, call_checked

BASE = settings.default.max_examples
JUNK = settings(
    max_examples=3 * BASE,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
DEEP = settings(
    max_examples=2 * BASE,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)

# -------------------------------------------------------------------------- strategies
nasty_floats = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True, allow_subnormal=True),
    st.sampled_from(
        [0.0, -0.0, 5e-324, -5e-324, 2.2e-308, 1e-300, 1e300, 1.7e308, math.nan, math.inf]
    ),
    st.integers(-10, 10).map(float),
)
scalar_junk = st.one_of(
    nasty_floats,
    st.integers(-(2**70), 2**70),
    st.booleans(),
    st.none(),
    st.text(max_size=3),
    st.just(1 + 2j),
    st.just(b"\x00"),
    st.just(object()),
)
small_int = st.integers(-12, 12)


def _simple_from_points(pts: list[tuple[int, int]]) -> list[tuple[float, float]]:
    """Points sorted by angle about their mean: a star-shaped ring (often simple)."""
    cx = sum(p[0] for p in pts) / len(pts)
    cy = sum(p[1] for p in pts) / len(pts)
    return sorted(
        {(float(x), float(y)) for x, y in pts}, key=lambda p: math.atan2(p[1] - cy, p[0] - cx)
    )


def _hull(pts: list[tuple[int, int]]) -> list[tuple[float, float]]:
    """Andrew's monotone chain (strict), in exact integers."""
    p = sorted(set(pts))
    if len(p) < 3:
        return [(float(x), float(y)) for x, y in p]

    def half(seq):
        out: list[tuple[int, int]] = []
        for q in seq:
            while len(out) >= 2:
                (ax, ay), (bx, by) = out[-2], out[-1]
                if (bx - ax) * (q[1] - ay) - (by - ay) * (q[0] - ax) > 0:
                    break
                out.pop()
            out.append(q)
        return out

    h = half(p)[:-1] + half(p[::-1])[:-1]
    return [(float(x), float(y)) for x, y in h]


int_points = st.lists(st.tuples(small_int, small_int), min_size=0, max_size=9)
scale = st.sampled_from([1.0, 1.0, 1.0, 0.5, 2.0**-30, 2.0**40, 1e-7, 0.1, 2.0**500, 2.0**-500])

plausible = st.one_of(
    st.builds(lambda p, s: np.array(_hull(p), dtype=float).reshape(-1, 2) * s, int_points, scale),
    st.builds(
        lambda p, s: (
            np.array(_simple_from_points(p), dtype=float).reshape(-1, 2) * s
            if p
            else np.zeros((0, 2))
        ),
        int_points,
        scale,
    ),
    st.builds(lambda p: np.array(p, dtype=float).reshape(-1, 2), int_points),
)

coords_junk = st.one_of(
    plausible,
    hnp.arrays(np.float64, st.tuples(st.integers(0, 7), st.just(2)), elements=nasty_floats),
    hnp.arrays(
        st.sampled_from([np.int8, np.int64, np.uint16, np.float32, np.bool_, np.complex128]),
        st.tuples(st.integers(0, 6), st.just(2)),
    ),
    hnp.arrays(np.float64, hnp.array_shapes(min_dims=0, max_dims=3, max_side=4)),
    st.lists(st.lists(scalar_junk, min_size=0, max_size=3), max_size=5),
    scalar_junk,
    st.builds(lambda a: np.asfortranarray(a), plausible),
    st.builds(lambda a: np.repeat(a, 2, axis=1)[:, ::2], plausible),  # strided view
)


@st.composite
def polygons(draw) -> ft.Polygon:
    """A valid polygon (convex hull or star-shaped ring of lattice points, scaled)."""
    arr = draw(plausible)
    try:
        return ft.Polygon(arr, merge_collinear=draw(st.booleans()))
    except fe.FingertrackError:
        pass
    return draw(
        st.sampled_from(
            [
                ft.Polygon([[0, 0], [6, 0], [2, 5]]),
                ft.Polygon([[0, 0], [4, 0], [4, 4], [0, 4]]),
                ft.Polygon([[0, 0], [4, 0], [2, 1], [4, 4], [0, 4]]),
                ft.Polygon([[0, 0], [7, 0], [9, 4], [4, 8], [-1, 5]]),
            ]
        )
    )


# -------------------------------------------------------------------------- checks
# the outcome checks shared with test_reliability_junk.py (fingertrack.testing)
_no_nan = assert_no_nan
call = call_checked


# -------------------------------------------------------------------------- tests
@JUNK
@given(coords_junk, st.booleans())
def test_polygon_junk(coords: Any, merge: bool) -> None:
    out = call(ft.Polygon, coords, merge_collinear=merge)
    if isinstance(out, ft.Polygon):
        # NaN-free at every scale (the NaN area at 6e307 and the diameter overflow are fixed
        # in d0fbf47)
        _no_nan([out.vertices, out.area, out.edge_lengths, out.diameter, out.input_indices])
        assert out.area >= 0  # the exact area is > 0; its f64 may underflow (2^-1075)
        assert out.n >= 3
        assert not out.vertices.flags.writeable
        assert ft.Polygon(out.vertices).vertices.tolist() == out.vertices.tolist()
    elif isinstance(out, fe.InvalidInputError) and not isinstance(out, fe.InvalidInputTypeError):
        pass
    # non-numeric element types must come back as a TypeError subclass
    if isinstance(coords, np.ndarray) and coords.dtype.kind in "bcOUS":
        assert isinstance(out, fe.InvalidInputTypeError), repr(out)
    if isinstance(coords, (str, bytes)) or coords is None:
        assert isinstance(out, fe.InvalidInputTypeError), repr(out)


@JUNK
@given(coords_junk)
def test_polygon_readers_junk(coords: Any) -> None:
    try:
        text = json.dumps(np.asarray(coords).tolist() if isinstance(coords, np.ndarray) else coords)
    except (TypeError, ValueError):
        text = "garbage"
    call(ft.Polygon.from_geojson, '{"type": "Polygon", "coordinates": [' + text + "]}")
    call(ft.Polygon.from_geojson, {"type": "Polygon", "coordinates": [coords]})
    wkt = "POLYGON((" + text.replace("], [", ", ").replace(",", " ", 1).strip("[]") + "))"
    call(ft.Polygon.from_wkt, wkt)


rule = st.sampled_from(["strict", "literal", "strict", "loose", 3, None])
method = st.sampled_from(["auto", "binary_search", "all_pairs", "auto", "fast", None])


@DEEP
@given(polygons(), rule, method, st.booleans())
def test_pairing_graph_junk(P: ft.Polygon, r: Any, m: Any, restricted: bool) -> None:
    snap = P.vertices.copy()
    G = call(ft.pairing_graph, P, rule=r, method=m, restricted=restricted)
    if isinstance(G, nx.Graph):
        assert set(G.nodes) == set(range(P.n))
        if m != "binary_search":
            ref = ft.pairing_graph(P, rule=r, method="all_pairs", restricted=restricted)
            assert sorted(G.edges()) == sorted(ref.edges())
    else:
        assert r not in ("strict", "literal") or m not in ("auto", "all_pairs")
    t = call(ft.pairing_table, P, rule=r, method=m, restricted=restricted, nan_ok=True)
    if isinstance(t, ft.PairTable):
        assert t.pairs() == sorted(tuple(sorted(e)) for e in G.edges())
        # NaN is the documented sentinel: apex/theta for parallel pairs, intervals for
        # non-strict pairs; nowhere else
        _no_nan([t.i, t.j])
        assert not np.isnan(t.range_i[~t.parallel]).any()
        assert not np.isnan(t.range_j[~t.parallel]).any()
        assert not np.isnan(t.apex[~t.parallel]).any()
        assert not np.isnan(t.theta[~t.parallel]).any()
        assert not np.isnan(t.rho_interval[t.strict]).any()
        assert not np.isnan(t.length_interval[t.strict]).any()
    assert np.array_equal(P.vertices, snap)


@DEEP
@given(polygons(), st.one_of(nasty_floats, st.integers(-(2**70), 2**70)))
def test_min_theta_junk(P: ft.Polygon, min_theta: Any) -> None:
    t = call(ft.pairing_table, P, min_theta=min_theta, nan_ok=True)
    if isinstance(t, ft.PairTable):
        assert set(t.pairs()) <= set(ft.pairing_table(P).pairs())


@DEEP
@given(polygons(), st.one_of(st.integers(-3, 12), st.floats(0, 9), st.none()))
def test_cycles_and_analysis_junk(P: ft.Polygon, max_length: Any) -> None:
    call(ft.step_graph, P)
    cycles = call(ft.find_robust_cycles, P, max_length=max_length)
    one = call(ft.find_robust_cycle, P, max_length=max_length)
    a = call(ft.analyze, P, max_length=max_length, budget=2000)
    if isinstance(a, ft.Analysis):
        assert a.verdict in ("rotatable", "not_rotatable", "unknown")
        _no_nan(a.to_dict())
        if a.cycle is not None:
            T = call(ft.replay, P, a.cycle, laps=1, samples_per_step=4)
            if isinstance(T, ft.Trajectory):
                _no_nan([T.phi, T.t, T.contacts])
    if isinstance(cycles, list) and isinstance(one, ft.RobustCycle):
        assert cycles, "find_robust_cycle found a cycle that find_robust_cycles missed"


@DEEP
@given(polygons(), st.sampled_from(["auto", "binary_search", "sweep", "bvh", "scan", "x", ""]))
def test_shadows_junk(P: ft.Polygon, m: Any) -> None:
    sh = call(ft.edge_shadows, P, method=m)
    if isinstance(sh, list):
        assert len(sh) == P.n
    esp = call(ft.extended_shadow_polygon, P)
    if isinstance(esp, ft.ExtendedShadowPolygon):
        _no_nan([esp.vertices, esp.parent_edge])


@JUNK
@given(coords_junk)
def test_functions_on_junk_coordinates(coords: Any) -> None:
    """Every function that takes a polygon also takes raw (junk) coordinates."""
    for f in (ft.pairing_graph, ft.step_graph, ft.find_robust_cycles, ft.analyze):
        call(f, coords)
    call(ft.edge_shadows, coords)
    call(ft.extended_shadow_polygon, coords)


edge_junk = st.one_of(st.integers(-2, 9), st.sampled_from([0.5, "0", None, True, 2**70]))
param = st.one_of(
    st.floats(0, 1), st.sampled_from([0.0, 1.0, -1e-17, 1 + 1e-16, 2.0, math.nan, math.inf])
)


@st.composite
def grips(draw) -> tuple[ft.Polygon, Any, Any]:
    P = draw(polygons())
    V = P.vertices
    fixed = []
    for _ in range(2):
        e = draw(edge_junk)
        if isinstance(e, int) and not isinstance(e, bool) and 0 <= e < P.n:
            s = draw(param)
            a, b = V[e], V[(e + 1) % P.n]
            p: Any = tuple(a + s * (b - a)) if math.isfinite(s) else (s, 0.0)
        else:
            p = draw(
                st.one_of(
                    st.tuples(nasty_floats, nasty_floats),
                    nasty_floats,
                    hnp.arrays(np.float64, st.integers(0, 4)),
                )
            )
        fixed.append((e, p))
    junk_fixed = draw(st.sampled_from([fixed, fixed, fixed, fixed[:1], None, "xy"]))
    return P, junk_fixed, draw(edge_junk)


phi_junk = st.one_of(
    st.floats(-4, 4),
    nasty_floats,
    hnp.arrays(np.float64, st.integers(0, 4), elements=st.floats(-4, 4)),
)


@settings(
    max_examples=4 * BASE,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
@given(grips(), phi_junk, st.sampled_from(["ccw", "cw", "up", None]), st.data())
def test_grip_junk(g_args: Any, phi: Any, d: Any, data: st.DataObject) -> None:
    P, fixed, tracker = g_args
    g = call(ft.Grip, P, fixed=fixed, tracker=tracker)
    if isinstance(g, fe.FingertrackError):
        return
    c25 = g.prop25_c  # a method in older builds, a property now
    c25 = c25() if callable(c25) else c25
    _no_nan([g.centre, g.apex, g.circle, g.pusher_circle, g.rho, g.apex_angle])
    _no_nan(c25)  # also with a contact at the apex (fixed: tests/test_reliability_found.py)
    for f in (g.pose, g.contacts, g.icr, g.grip_centre_object, g.foot_parameters):
        call(f, phi)
    call(g.limits)
    call(g.limit, d)
    call(g.block_angle, d)
    call(g.block_event, d)
    # sense at a boundary point (or junk)
    e = data.draw(st.integers(0, P.n - 1))
    s = data.draw(param)
    a, b = P.vertices[e], P.vertices[(e + 1) % P.n]
    x = a + s * (b - a) if math.isfinite(s) else np.array([s, 0.0])
    out = call(g.sense, x)
    if isinstance(out, int):
        assert out in (-1, 0, 1)
    # the same grip from its centre
    call(ft.Grip.from_centre, P, g.centre, (g.edges[0], g.edges[1]), g.tracker)


@JUNK
@given(
    st.one_of(st.integers(-5, 40), st.sampled_from([2**64, 2**70, 3.0, "5", None, True])),
    st.one_of(st.none(), st.integers(-3, 2**64 + 3), st.sampled_from([1.5, "s", -(2**70)])),
)
def test_random_convex_polygon_junk(n: Any, seed: Any) -> None:
    try:
        out = call(ft.random_convex_polygon, n, seed=seed)
    except OverflowError:  # fixed in 527d81f; kept for an older installed build
        assert isinstance(n, int) and n >= 2**63
        return
    if isinstance(out, ft.Polygon):
        assert out.n == n and out.is_convex
    if not isinstance(n, int) or isinstance(n, bool):
        assert isinstance(out, fe.InvalidInputTypeError)


@st.composite
def batches(draw) -> tuple[Any, Any]:
    rings = draw(st.lists(plausible, max_size=5))
    coords: Any = np.concatenate([np.zeros((0, 2)), *rings]) if rings else np.zeros((0, 2))
    offsets: Any = np.cumsum([0] + [len(r) for r in rings]).astype(np.int64)
    kind = draw(st.integers(0, 9))
    if kind == 0:
        offsets = draw(hnp.arrays(np.int64, st.integers(0, 5), elements=st.integers(-3, 40)))
    elif kind == 1:
        coords = draw(coords_junk)
    elif kind == 2:
        offsets = offsets.astype(draw(st.sampled_from([np.float64, np.int32, np.uint8, object])))
    elif kind == 3:
        offsets = list(offsets)
    elif kind == 4:
        coords = np.asfortranarray(coords)
    return coords, offsets


@JUNK
@given(batches(), st.sampled_from([None, 1, 2, 0, 2.0, "2"]))
def test_analyze_batch_junk(b: Any, workers: Any) -> None:
    coords, offsets = b
    r = call(ft.analyze_batch, coords, offsets, workers=workers, nan_ok=True)
    if isinstance(r, ft.BatchResult):
        # NaN is the documented "no certificate" sentinel of these two columns only
        has = np.diff(r.cycle_offsets) > 0
        for col in (r.rotation_per_lap, r.slack):
            assert not np.isnan(col[has]).any()
        _no_nan([r.n, r.convex, r.verdict, r.cycle_edges, r.n_pairs, r.error_code, r.errors])
        assert set(r.verdict.tolist()) <= {0, 1, 2, 255}
        assert (r.error_code[r.verdict == 255] > 0).all()
        assert len(r.errors) == int((r.verdict == 255).sum())
        codes = {cls.code for cls in vars(fe).values() if isinstance(cls, type)}
        assert set(r.error_code.tolist()) <= codes | {0}
        assert fe.InternalError.code not in r.error_code.tolist(), r.errors


file_text = st.one_of(
    st.text(max_size=60),
    st.builds(
        json.dumps,
        st.recursive(
            scalar_junk.filter(lambda x: isinstance(x, (int, float, str, bool, type(None)))),
            lambda c: st.lists(c, max_size=4),
            max_leaves=12,
        ),
    ),
    st.builds(lambda p: json.dumps(np.asarray(p).tolist()), plausible),
    st.builds(
        lambda p: "id,x,y\n" + "".join(f"a,{x},{y}\n" for x, y in np.asarray(p).tolist()), plausible
    ),
    st.builds(
        lambda p: "POLYGON((" + ", ".join(f"{x} {y}" for x, y in np.asarray(p).tolist()) + "))\n",
        plausible,
    ),
    st.binary(max_size=40).map(lambda b: b.decode("latin-1")),
)


@settings(max_examples=BASE, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    file_text,
    st.sampled_from([".json", ".geojson", ".wkt", ".csv", ".txt"]),
    st.sampled_from(["json", "jsonl", "csv", "table"]),
)
def test_cli_analyze_junk_files(text: str, suffix: str, fmt: str) -> None:
    with tempfile.TemporaryDirectory() as d:
        f = Path(d) / f"junk{suffix}"
        f.write_text(text, encoding="utf-8", errors="surrogatepass")
        result = CliRunner().invoke(cli_main, ["analyze", str(f), "--format", fmt])
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(
        result.exception
    )
    assert result.exit_code in (0, 1), (result.exit_code, result.output)
    assert "Traceback" not in result.output
    if fmt == "jsonl":
        for line in result.stdout.splitlines():
            row = json.loads(line)
            assert "InternalError" not in str(row.get("error"))
            _no_nan(row)


@pytest.mark.parametrize("fmt", ["json", "csv"])
def test_cli_rows_never_nan(fmt: str, tmp_path: Path) -> None:
    """A non-junk control: the rows of a good and a bad polygon carry no NaN."""
    f = tmp_path / "two.json"
    f.write_text(json.dumps([[[0, 0], [6, 0], [2, 5]], [[0, 0], [1, 1]]]))
    result = CliRunner().invoke(cli_main, ["analyze", str(f), "--format", fmt])
    assert result.exit_code == 1
    if fmt == "json":
        rows = json.loads(result.stdout)
        assert len(rows) == 2 and rows[0]["error"] is None and rows[1]["error"]
        _no_nan(rows)
    else:
        cells = [c for line in result.stdout.splitlines()[1:] for c in line.split(",")]
        assert "nan" not in [c.strip().lower() for c in cells]


# ------------------------------------------------------- junk the suite found (bugs)
@pytest.mark.parametrize("m", [None, ""])
def test_min_theta_non_numeric_is_typed(m: Any) -> None:
    """Fixed (was a plain TypeError / ValueError from float() in graph.py)."""
    with pytest.raises(fe.InvalidInputTypeError, match="min_theta"):
        ft.pairing_table([[0, 0], [6, 0], [2, 5]], min_theta=m)


def test_edge_shadows_non_string_method_is_typed() -> None:
    """Fixed (was pyo3's TypeError "'int' object cannot be converted to 'PyString'")."""
    with pytest.raises(fe.InvalidInputTypeError, match="method"):
        ft.edge_shadows([[0, 0], [6, 0], [2, 5]], method=1)


def test_analyze_batch_negative_workers_is_typed() -> None:
    with pytest.raises(fe.InvalidInputError, match="workers must be at least 1, got -1"):
        ft.analyze_batch(np.array([[0, 0], [6, 0], [2, 5]], dtype=float), [0, 3], workers=-1)


@pytest.mark.parametrize("x", [1 + 2j, "", None])
def test_grip_non_numeric_coordinate_is_typed(x: Any) -> None:
    """Fixed (was a plain TypeError / ValueError from float() in grip._point)."""
    with pytest.raises(fe.InvalidInputTypeError, match=r"fixed\[0\] point"):
        ft.Grip([[0, 0], [6, 0], [2, 5]], fixed=[(0, (x, 0)), (1, (4, 2.5))], tracker=2)
