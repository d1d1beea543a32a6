"""Junk thrown at the functions of this session and at the remaining argument paths (issue 6).

The contract of tests/test_junk.py: a result, or a :mod:`fingertrack.errors` exception
(never ``InternalError``, a caught panic; a ``TypeError`` subclass for non-numeric data);
never a foreign exception, a crash, a NaN in an output, or an input array changed in place
(numpy inputs are passed read-only, ``flags.writeable = False``, and compared with a copy).

Covered here: the CLI readers ``fingertrack.io.read_polygons`` / ``iter_polygons`` on junk
files (text, bytes, bad JSON/GeoJSON/WKT/CSV, missing paths, directories), ``fingertrack
batch`` on junk files (click's CliRunner), ``ft.plot.draw`` with junk options, the grip's
scalar arguments (tolerances, angles, points, edges), ``replay``'s counts, the protocols'
options and ``force_closure``. Sizes follow the hypothesis profile (``ci`` by default).
"""

from __future__ import annotations

import functools
import json
import math
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import fingertrack as ft
from fingertrack import errors as fe
from fingertrack.cli import main as cli_main
from fingertrack.io import Item, iter_polygons, read_polygons
from fingertrack.testing import assert_no_nan, call_checked

BASE = settings.default.max_examples
SOME = settings(
    max_examples=BASE,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
FEW = settings(
    max_examples=max(10, BASE // 3),
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)

TRIANGLE = [[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]
PARTS = [
    TRIANGLE,
    [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]],
    [[0.0, 0.0], [4.0, 0.0], [2.0, 1.0], [4.0, 4.0], [0.0, 4.0]],
    [[0.0, 0.0], [7.0, 0.0], [9.0, 4.0], [4.0, 8.0], [-1.0, 5.0]],
    [[0.0, 1.0], [5e-324, 0.0], [0.0, 0.0]],
]

nasty_floats = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True, allow_subnormal=True),
    st.sampled_from([0.0, -0.0, 5e-324, 1e-300, 1e300, 1.7e308, math.nan, math.inf, -1.0]),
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
    st.lists(st.integers(-2, 2), max_size=3),
)


# -------------------------------------------------------------------------- checks
# the outcome checks shared with test_junk.py (fingertrack.testing); numpy inputs are made
# read-only first; plain records (fingertrack.io.Item: the input as read) are not walked
_no_nan = functools.partial(assert_no_nan, fields=False)
call = functools.partial(call_checked, freeze=True, fields=False)


def _non_numeric(x: Any) -> bool:
    """None, text, bytes, complex numbers, bare objects: never a number."""
    return x is None or isinstance(x, (str, bytes, complex)) or type(x) is object


# -------------------------------------------------------------------------- junk files
json_junk = st.recursive(
    st.one_of(
        st.none(),
        st.booleans(),
        st.integers(-(2**64), 2**64),
        st.floats(allow_nan=False),
        st.text(max_size=4),
    ),
    lambda c: st.one_of(
        st.lists(c, max_size=4), st.dictionaries(st.text(max_size=8), c, max_size=4)
    ),
    max_leaves=14,
)
geojson_junk = st.builds(
    lambda t, coords, extra: {"type": t, "coordinates": coords, **extra},
    st.sampled_from(["Polygon", "Feature", "FeatureCollection", "GeometryCollection", "Point", 3]),
    st.one_of(json_junk, st.sampled_from(PARTS).map(lambda p: [p])),
    st.dictionaries(
        st.sampled_from(["geometry", "features", "geometries", "id", "properties"]),
        json_junk,
        max_size=3,
    ),
)


def _csv(rows: list[tuple[Any, Any, Any]], header: str) -> str:
    return header + "\n" + "".join(f"{a},{b},{c}\n" for a, b, c in rows)


file_text = st.one_of(
    st.text(max_size=80),
    st.builds(json.dumps, json_junk),
    st.builds(json.dumps, geojson_junk),
    st.sampled_from(PARTS).map(json.dumps),
    st.builds(
        _csv,
        st.lists(
            st.tuples(st.sampled_from(["a", "b", "", "1"]), scalar_junk, scalar_junk), max_size=8
        ),
        st.sampled_from(["id,x,y", "x,y,id", "id,x", "", "id,x,y,z"]),
    ),
    st.builds(
        lambda p, junk: "POLYGON((" + ", ".join(f"{x} {y}" for x, y in p) + junk + "))\n",
        st.sampled_from(PARTS),
        st.sampled_from(["", ", 0 0", ", x y", ")(", ", 1e999 0", ", nan 1", "((", ", 1 2 3"]),
    ),
    st.builds(
        lambda parts: (
            "GEOMETRYCOLLECTION("
            + ", ".join("POLYGON((" + ", ".join(f"{x} {y}" for x, y in p) + "))" for p in parts)
            + ")"
        ),
        st.lists(st.sampled_from(PARTS), max_size=3),
    ),
    st.sampled_from(
        ["\ufeff[[0,0],[6,0],[2,5]]", "# comment\n\nPOLYGON((0 0, 1 0, 0 1))", "\x00\x01"]
    ),
)
suffixes = st.sampled_from([".json", ".geojson", ".wkt", ".txt", ".csv", ".dat", ""])


def _check_items(items: Any) -> None:
    assert isinstance(items, list)
    for it in items:
        assert isinstance(it, Item)
        assert isinstance(it.id, str) and isinstance(it.source, str)
        if it.error is not None:
            assert isinstance(it.error, str) and it.error
            cls = it.error.split(":", 1)[0]
            # a fingertrack error class, or an OSError subclass for a file that cannot be read
            builtin = (
                getattr(__builtins__, cls, None)
                if not isinstance(__builtins__, dict)
                else (__builtins__.get(cls))
            )
            if not (isinstance(builtin, type) and issubclass(builtin, OSError)):
                fe.error_class(cls)
            assert cls != "InternalError", it.error
            assert it.data is None


def _write(d: str, text: str | bytes, suffix: str) -> Path:
    f = Path(d) / f"junk{suffix}"
    if isinstance(text, bytes):
        f.write_bytes(text)
    else:
        f.write_text(text, encoding="utf-8", errors="surrogatepass")
    return f


@SOME
@given(st.one_of(file_text, st.binary(max_size=60)), suffixes)
def test_io_readers_on_junk_files(text: str | bytes, suffix: str) -> None:
    with tempfile.TemporaryDirectory() as d:
        f = _write(d, text, suffix)
        items = call(read_polygons, f)
        if not isinstance(items, fe.FingertrackError):
            _check_items(items)
            again = call(lambda: list(iter_polygons([f])))
            assert [(i.id, i.error) for i in again] == [(i.id, i.error) for i in items]
            # each good item analyses to a verdict or an error row, never a foreign exception
            for it in items[:3]:
                if it.error is None:
                    call(ft.analyze, it.data, budget=500)
        # the directory itself, and a mixture of paths
        call(lambda: list(iter_polygons(d)))
        call(lambda: list(iter_polygons([str(f), f])))


@pytest.mark.parametrize(
    "path", ["/nonexistent/x.json", "/dev/null", "missing.wkt", "/proc/self/nonexistent"], ids=repr
)
def test_io_readers_on_bad_paths(path: str) -> None:
    for f in (read_polygons, lambda p: list(iter_polygons(p)), lambda p: list(iter_polygons([p]))):
        out = call(f, path)
        if not isinstance(out, fe.FingertrackError):
            _check_items(out)


@FEW
@given(
    st.lists(
        st.tuples(st.one_of(file_text, st.binary(max_size=40)), suffixes), min_size=1, max_size=3
    ),
    st.sampled_from([".jsonl", ".csv"]),
    st.sampled_from(
        [[], ["--workers", "1"], ["--max-length", "3"], ["--budget", "5"], ["--chunk", "1"]]
    ),
)
def test_cli_batch_on_junk_files(
    files: list[tuple[Any, str]], out_suffix: str, opts: list[str]
) -> None:
    with tempfile.TemporaryDirectory() as d:
        paths = []
        for k, (text, suffix) in enumerate(files):
            sub = Path(d) / str(k)
            sub.mkdir()
            paths.append(str(_write(str(sub), text, suffix)))
        out = Path(d) / f"out{out_suffix}"
        result = CliRunner().invoke(cli_main, ["batch", *paths, "-o", str(out), "-q", *opts])
        assert result.exception is None or isinstance(result.exception, SystemExit), repr(
            result.exception
        )
        assert result.exit_code in (0, 1), (result.exit_code, result.output)
        assert "Traceback" not in result.output
        if out_suffix == ".jsonl" and out.exists():
            for line in out.read_text(encoding="utf-8").splitlines():
                row = json.loads(line)
                assert "InternalError" not in str(row.get("error"))
                _no_nan(row)
        elif out.exists():
            text = out.read_text(encoding="utf-8")
            cells = [c.strip().lower() for line in text.splitlines()[1:] for c in line.split(",")]
            assert "nan" not in cells


@pytest.mark.parametrize(
    "args",
    [
        ["batch"],
        ["batch", "-o", "x.jsonl"],
        ["batch", "missing.json", "-o", "out.jsonl"],
        ["batch", "{in}", "-o", "out.txt"],
        ["batch", "{in}", "-o", "out.jsonl", "--workers", "0"],
        ["batch", "{in}", "-o", "out.jsonl", "--workers", "-1"],
        ["batch", "{in}", "-o", "out.jsonl", "--max-length", "x"],
        ["batch", "{in}", "-o", "{in}"],
    ],
    ids=lambda a: " ".join(a),
)
def test_cli_batch_usage_errors_are_not_tracebacks(
    args: list[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    src = tmp_path / "in.json"
    src.write_text(json.dumps(TRIANGLE))
    argv = [a.replace("{in}", str(src)) for a in args]
    monkeypatch.chdir(tmp_path)  # out.jsonl lands in the test's directory
    result = CliRunner().invoke(cli_main, argv)
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(
        result.exception
    )
    assert result.exit_code in (0, 1, 2), result.output
    assert "Traceback" not in result.output


# -------------------------------------------------------------------------- plot.draw
@pytest.fixture(scope="module")
def plt() -> Any:
    mpl = pytest.importorskip("matplotlib")
    mpl.use("Agg")
    import matplotlib.pyplot as plt

    return plt


@FEW
@given(
    st.sampled_from([*PARTS, [[0, 0], [1, 1]], "junk", None, [[0, 0], [2, 0], [1, 1e-300]]]),
    st.sampled_from([None, "all", "cycle", [0, 99], [-1], "x", 3, [0.5]]),
    st.sampled_from([0, 1, -1, 7, 2**70]),  # 0.5, "a", None: the xfails below
    st.sampled_from([None, 1.0, 0.0, -1.0, math.nan, math.inf]),  # "w": below
    st.booleans(),
)
def test_plot_draw_junk(
    plt: Any, part: Any, shadows: Any, step: Any, width_max: Any, ext: bool
) -> None:
    if not hasattr(ft, "plot") or not hasattr(ft.plot, "draw"):
        pytest.skip("ft.plot.draw not available")
    try:
        out = call(
            ft.plot.draw,
            np.array(part, dtype=float) if isinstance(part, list) else part,
            shadows=shadows,
            step=step,
            width_max=width_max,
            extended_shadow=ext,
        )
        if not isinstance(out, fe.FingertrackError):
            assert hasattr(out, "figure")
        elif not isinstance(part, list) or isinstance(step, str):
            pass
    finally:
        plt.close("all")


# -------------------------------------------------------------------------- grips
def _grip() -> ft.Grip:
    return ft.Grip(TRIANGLE, fixed=[(0, (2.5, 0)), (2, (0.9, 2.25))], tracker=1)


@SOME
@given(scalar_junk, scalar_junk)
def test_grip_scalar_arguments_junk(tol: Any, angle_tol: Any) -> None:
    out = call(
        ft.Grip,
        TRIANGLE,
        fixed=[(0, (2.5, 0)), (2, (0.9, 2.25))],
        tracker=1,
        on_edge_tol=tol,
        angle_tol=angle_tol,
    )
    if _non_numeric(tol) or (isinstance(tol, (int, float)) and _non_numeric(angle_tol)):
        assert isinstance(out, fe.InvalidInputTypeError), (tol, angle_tol, out)
    call(ft.Grip.from_centre, TRIANGLE, (2.5, 1.61), (0, 2), 1, on_edge_tol=tol)


@SOME
@given(st.one_of(scalar_junk, st.tuples(scalar_junk, scalar_junk)), scalar_junk)
def test_grip_methods_junk(x: Any, e: Any) -> None:
    g = _grip()
    for f in (g.pose, g.contacts, g.icr, g.grip_centre_object, g.foot_parameters):
        out = call(f, x)
        if _non_numeric(x):
            assert isinstance(out, fe.InvalidInputTypeError), (f, x, out)
    call(g.sense, x)
    call(g.sense, (2.5, 0.0), edge=e)
    for f in (g.limit, g.block_angle, g.block_event, g.block_candidate, g.sits_on):
        call(f, e)
    call(g.contacts, 0.1, frame=e)
    out = call(ft.Grip, TRIANGLE, fixed=[(e, (2.5, 0)), (2, (0.9, 2.25))], tracker=1)
    if _non_numeric(e):
        assert isinstance(out, fe.InvalidInputTypeError), (e, out)
    out = call(ft.Grip, TRIANGLE, fixed=[(0, x), (2, (0.9, 2.25))], tracker=1)
    if isinstance(x, tuple) and any(_non_numeric(v) for v in x):
        assert isinstance(out, fe.InvalidInputTypeError), (x, out)


# -------------------------------------------------------------------------- replay, protocols
@FEW
@given(scalar_junk, scalar_junk, scalar_junk)
def test_replay_junk_counts(laps: Any, samples: Any, tol: Any) -> None:
    P = ft.Polygon(TRIANGLE)
    c = ft.find_robust_cycle(P)
    assert c is not None
    if isinstance(laps, int) and not isinstance(laps, bool) and laps > 3:
        laps = 3
    if isinstance(samples, int) and not isinstance(samples, bool) and samples > 8:
        samples = 8
    call(ft.replay, P, c, laps=laps, samples_per_step=samples)
    call(ft.replay, P, c, laps=1, samples_per_step=4, on_edge_tol=tol)
    call(ft.replay, P, laps, laps=1, samples_per_step=4)  # a junk cycle


@FEW
@given(
    st.sampled_from(PARTS),
    st.one_of(scalar_junk, st.tuples(scalar_junk, scalar_junk)),
    st.sampled_from([None, 1, 3, 0, -1, 2.5, "x"]),
    st.sampled_from(["block", "angle", "fraction", "x", None]),
    st.sampled_from([None, 0.1, -1.0, math.nan, "a"]),
    st.sampled_from(["ccw", "cw", "up", None, 1]),
)
def test_protocols_junk(
    part: Any, start: Any, steps: Any, termination: Any, value: Any, direction: Any
) -> None:
    P = np.array(part)
    pr = ft.protocols
    kw = {"steps": steps, "termination": termination, "direction": direction}
    for f in (pr.three_finger, pr.four_finger):
        call(f, P, start, angle=value, **kw)
        call(f, P, None, fraction=value, **kw)
    call(pr.robust_start_interval, P, direction=direction)
    call(pr.robust_triangle, P, value, direction=direction, laps=steps)
    call(pr.exact_cycle, P, start, value)
    c = ft.find_robust_cycle(P)
    if c is not None:
        call(pr.robust, P, c, laps=steps if steps != 3 else 1)
    call(pr.polygon_rotation, P, value)
    call(pr.force_closure, P, [(0, start), (1, (0.5, 0.5)), (2, start)])


@pytest.mark.parametrize(
    "kw", [{"step": "a"}, {"step": None}, {"step": 0.5}, {"width_max": "w"}], ids=repr
)
def test_plot_draw_bad_option_types_are_typed(plt: Any, kw: dict[str, Any]) -> None:
    if not hasattr(ft, "plot") or not hasattr(ft.plot, "draw"):
        pytest.skip("ft.plot.draw not available")
    try:
        with pytest.raises(fe.InvalidInputError):
            ft.plot.draw(TRIANGLE, **kw)
    finally:
        plt.close("all")


def test_certificate_of_a_long_triangle_is_finite() -> None:
    """Found by test_junk.py's thorough profile, fixed by batch-perf in d9b391b: the grip
    centre was (-inf, inf) and the schedule points NaN."""
    c = ft.find_robust_cycle([[0.0, 0.0], [0.0, 1.0], [1.99584031e292, 5e-324]])
    assert c is not None
    _no_nan(c.to_dict())
    assert np.isfinite(c.grip_centres).all()
