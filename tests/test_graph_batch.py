"""analyze_batch (SPEC 9): its rows equal analyze on each ring; bad rings are error rows."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import fingertrack as ft
from fingertrack import errors
from fingertrack.testing import lattice_convex_polygons, triangles

BAD = {
    "TooFewVerticesError": [[0, 0], [1, 1]],
    "DuplicateVertexError": [[0, 0], [1, 0], [1, 1], [1, 0]],
    "ZeroAreaError": [[0, 0], [1, 1], [2, 2]],
    "SelfIntersectionError": [[0, 0], [1, 1], [1, 0], [0, 1]],
    "NonFiniteCoordinateError": [[0, 0], [1, math.nan], [0, 1]],
}


@given(st.lists(st.one_of(triangles(), lattice_convex_polygons(3, 12)), max_size=8))
def test_rows_equal_analyze(rings: list[np.ndarray]) -> None:
    b = ft.analyze_batch(rings)
    assert len(b) == len(rings)
    for r, ring in enumerate(rings):
        a = ft.analyze(ring)
        assert b.verdicts()[r] == a.verdict
        assert b.n_pairs[r] == a.n_pairs
        if a.cycle is None:
            assert b.cycle(r) == () and math.isnan(b.rotation_per_lap[r])
        else:
            assert b.cycle(r) == a.cycle.edges
            assert b.rotation_per_lap[r] == a.cycle.rotation_per_lap
            assert b.slack[r] == a.cycle.slack
    assert b.error_code.tolist() == [0] * len(rings)


def test_error_rows_and_codes() -> None:
    good = [[0, 0], [6, 0], [2, 5]]
    rings = [good, *BAD.values(), good]
    b = ft.analyze_batch(rings, workers=2)
    assert b.verdicts() == ["rotatable", *["error"] * len(BAD), "rotatable"]
    assert [cls for _, cls, _ in b.errors] == list(BAD)
    assert [row for row, _, _ in b.errors] == list(range(1, len(BAD) + 1))
    for (_, cls, msg), code in zip(b.errors, b.error_code[1:-1].tolist(), strict=True):
        assert errors.error_class(cls).code == code
        with pytest.raises(errors.error_class(cls), match=msg.split(":")[0][:20]):
            ft.Polygon(BAD[cls])
    rows = b.to_list()
    assert rows[0]["cycle"] == [0, 2, 1] and rows[1]["error"].startswith("TooFewVerticesError")


def test_flat_layout_and_workers() -> None:
    parts = [ft.random_convex_polygon(8, seed=s).vertices for s in range(40)]
    coords = np.concatenate(parts)
    offsets = np.arange(0, 8 * 41, 8)
    one = ft.analyze_batch(coords, offsets, workers=1)
    two = ft.analyze_batch(coords, offsets, workers=2)
    auto = ft.analyze_batch(coords, offsets)
    for name in ("verdict", "cycle_offsets", "cycle_edges", "n_pairs", "error_code"):
        assert np.array_equal(getattr(one, name), getattr(two, name)), name
        assert np.array_equal(getattr(one, name), getattr(auto, name)), name
    assert not one.verdict.flags.writeable
    empty = ft.analyze_batch(np.zeros((0, 2)), [0])
    assert len(empty) == 0 and empty.cycle_offsets.tolist() == [0]


def test_coordinate_layouts_give_the_same_rows() -> None:
    # a C-contiguous float64 array is read in place; other layouts and dtypes are copied
    parts = [ft.random_convex_polygon(8, seed=s).vertices for s in range(30)]
    coords = np.concatenate(parts)
    before = coords.copy()
    offsets = np.arange(0, 8 * 31, 8)
    ref = ft.analyze_batch(coords, offsets, workers=1)
    ro = coords.copy()
    ro.flags.writeable = False
    wide = np.zeros((len(coords), 3))
    wide[:, :2] = coords
    for other in (
        np.asfortranarray(coords),
        wide[:, :2],  # a strided view
        ro,  # a read-only array
        coords.astype(np.float32),  # converted (exact: lattice integers below 2^24)
        coords.astype(np.longdouble) if np.finfo(np.longdouble).bits > 64 else coords,
    ):
        b = ft.analyze_batch(other, offsets, workers=2)
        for name in ("verdict", "cycle_offsets", "cycle_edges", "n_pairs", "slack", "n"):
            assert np.array_equal(getattr(b, name), getattr(ref, name), equal_nan=True), name
    assert np.array_equal(coords, before)  # the caller's array is never modified


def test_offsets_errors() -> None:
    c = np.zeros((6, 2))
    with pytest.raises(errors.InvalidInputError, match="non-decreasing"):
        ft.analyze_batch(c, [0, 4, 2])
    with pytest.raises(errors.InvalidInputError, match="exceeds the 6 coordinate rows"):
        ft.analyze_batch(c, [0, 7])
    with pytest.raises(errors.InvalidInputError, match=r"offsets\[1\] must be non-negative"):
        ft.analyze_batch(c, [0, -1])
    with pytest.raises(errors.InvalidInputTypeError, match="offsets must hold integers"):
        ft.analyze_batch(c, [0.0, 3.0])
    with pytest.raises(errors.InvalidInputError, match="offsets are needed"):
        ft.analyze_batch(c)
    with pytest.raises(errors.InvalidInputError, match="workers must be at least 1, got 0"):
        ft.analyze_batch(c, [0, 3], workers=0)


@pytest.mark.parametrize("w", [-1, -(2**70), 0])
def test_workers_below_one_is_an_input_error(w: int) -> None:
    c = np.array([[0, 0], [6, 0], [2, 5]], dtype=float)
    with pytest.raises(errors.InvalidInputError, match=f"workers must be at least 1, got {w}"):
        ft.analyze_batch(c, [0, 3], workers=w)


@pytest.mark.parametrize("w", [True, 2.0, "2", np.float64(1.0)])
def test_workers_not_an_int_is_a_type_error(w: object) -> None:
    c = np.array([[0, 0], [6, 0], [2, 5]], dtype=float)
    with pytest.raises(errors.InvalidInputTypeError, match="workers must be an int"):
        ft.analyze_batch(c, [0, 3], workers=w)  # type: ignore[arg-type]


def test_workers_too_many_and_numpy_int() -> None:
    c = np.array([[0, 0], [6, 0], [2, 5]], dtype=float)
    with pytest.raises(errors.InvalidInputError, match="workers must be at most 4096"):
        ft.analyze_batch(c, [0, 3], workers=2**64)
    assert ft.analyze_batch(c, [0, 3], workers=np.int32(2)).verdicts() == ["rotatable"]


def test_ring_list_shape_error() -> None:
    with pytest.raises(errors.InvalidInputError, match=r"ring 1 must have shape \(n, 2\)"):
        ft.analyze_batch([[[0, 0], [1, 0], [0, 1]], [[0, 0, 0], [1, 0, 0], [0, 1, 0]]])


def test_batch_columns_n_convex_seconds() -> None:
    rings = [[[0, 0], [6, 0], [2, 5], [0, 0]], [[0, 0], [4, 0], [4, 4], [2, 1], [0, 4]], [[0, 0]]]
    b = ft.analyze_batch(rings)
    assert b.n.tolist() == [3, 5, -1]  # the closing vertex is dropped
    assert b.convex.tolist() == [True, False, False]
    assert (b.seconds >= 0).all()
    assert b.to_list()[2]["n"] is None


def _lattice_rings(count: int, seed: int) -> list[list[list[float]]]:
    """Small rings on a coarse grid (ties: parallel edges, right angles, equal lengths):
    star-shaped around the grid centre (often non-convex) or their convex hulls, some of
    them invalid (collinear or degenerate), some scaled far from 1."""
    rng = np.random.default_rng(seed)
    rings = []
    for _ in range(count):
        g = int(rng.integers(3, 10))
        pts = {(int(x), int(y)) for x, y in rng.integers(0, g, size=(int(rng.integers(3, 12)), 2))}
        c = ((g - 1) / 2, (g - 1) / 2)
        ring = sorted(pts - {c}, key=lambda p: math.atan2(p[1] - c[1], p[0] - c[0]))
        if rng.random() < 0.5 and len(ring) >= 3:
            ring = [tuple(v) for v in ft.Polygon(ring).vertices.tolist()] if _valid(ring) else ring
        s = float(rng.choice([1.0, 0.5, 2.0**-540, 2.0**900]))
        rings.append([[x * s, y * s] for x, y in ring])
    return rings


def _valid(ring: list[tuple[int, int]]) -> bool:
    try:
        ft.Polygon(ring)
    except errors.InvalidPolygonError:
        return False
    return True


@pytest.mark.parametrize("workers", [1, 2, 3])
def test_rows_equal_analyze_on_lattice_rings_with_ties(workers: int) -> None:
    rings = _lattice_rings(400, seed=workers)
    b = ft.analyze_batch(rings, workers=workers)
    messages = {row: cls for row, cls, _ in b.errors}
    n_ok = 0
    for r, ring in enumerate(rings):
        try:
            a = ft.analyze(ring)
        except errors.FingertrackError as e:
            assert b.verdict[r] == 255 and messages[r] == type(e).__name__
            continue
        n_ok += 1
        assert (b.verdicts()[r], b.n_pairs[r]) == (a.verdict, a.n_pairs), ring
        assert b.cycle(r) == (() if a.cycle is None else a.cycle.edges)
        if a.cycle is not None:
            assert b.slack[r] == a.cycle.slack
    assert n_ok > 200 and len(b.errors) > 10
