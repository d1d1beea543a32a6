"""The per-call fast paths of ``ft.Polygon`` and ``ft.analyze`` (SPEC 9, 12) give what the
general paths give.

``ft.Polygon(...)`` runs the extension's constructor, which reads float64 arrays and nested
lists/tuples of plain floats and ints itself and hands everything else to the Python
conversion (``fingertrack.geometry._vertices_array``: ``numpy.asarray`` with its typed
errors). ``ft.analyze`` checks plain-int options in Rust and anything else with
``_check_search``, and returns the extension's ``Analysis``. The references here are the
general paths: a list subclass (never read by the fast path) and ``numpy.asarray``; the batch
analysis (``ft.analyze_batch``, a separate binding); and ``find_robust_cycle`` (the search
binding, which builds its certificate dicts separately).
"""

from __future__ import annotations

import copy
import json
import math
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fingertrack as ft
from fingertrack import errors
from fingertrack.analysis import REASONS, VERDICT_CODES

RNG = np.random.default_rng(20261213)


class Rows(list):  # type: ignore[type-arg]
    """A list subclass: the fast path never reads it, so it takes the general conversion."""


def general(rows: Any) -> Any:
    """The same rows, as an input only the general (numpy) conversion reads."""
    return Rows(Rows(r) if isinstance(r, (list, tuple)) else r for r in rows)


def outcome(f: Any, *args: Any, **kw: Any) -> Any:
    try:
        return f(*args, **kw)
    except Exception as e:  # the outcome compared is the exception
        return (type(e).__name__, str(e))


def random_rings() -> list[np.ndarray]:
    """Convex lattice polygons, random triangles (acute ones are rotatable), star-shaped
    non-convex polygons, and the worked examples."""
    rings: list[np.ndarray] = []
    for n in range(3, 13):
        for seed in range(4):
            rings.append(ft.random_convex_polygon(n, seed=seed).vertices.copy())
    for _ in range(40):
        rings.append(RNG.integers(-20, 21, size=(3, 2)).astype(float))
    for _ in range(30):
        n = int(RNG.integers(5, 12))
        angles = np.sort(RNG.uniform(0, 2 * np.pi, n))
        radii = RNG.uniform(1, 3, n)
        rings.append(np.column_stack([radii * np.cos(angles), radii * np.sin(angles)]))
    rings.append(np.array([[12, 0], [102, 0], [108, 15], [48, 90], [36, 90], [4, 10]], float))
    rings.append(np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float))
    # degenerate triangles and stars with a gap over pi are no polygons: the error paths are
    # compared in the tests of bad input
    return [r for r in rings if isinstance(outcome(ft.Polygon, r), ft.Polygon)]


RINGS = random_rings()
assert len(RINGS) > 100


def fields(a: ft.Analysis) -> dict[str, Any]:
    c = a.cycle
    return {
        "verdict": a.verdict,
        "reason": a.reason,
        "reason_text": a.reason_text,
        "n_pairs": a.n_pairs,
        "n_nodes": a.n_nodes,
        "n_arcs": a.n_arcs,
        "max_length": a.max_length,
        "cost": dict(a.cost),
        "cycle": None if c is None else json.dumps(c.to_dict(), sort_keys=True),
        "vertices": a.polygon.vertices.tolist(),
    }


def test_analyze_of_every_input_form_equals_the_batch_row_by_row() -> None:
    coords = np.concatenate(RINGS)
    offsets = np.concatenate(([0], np.cumsum([len(r) for r in RINGS]))).astype(np.int64)
    batch = ft.analyze_batch(coords, offsets, workers=1)
    assert not batch.errors
    seen = set()
    for row, ring in enumerate(RINGS):
        want = fields(ft.analyze(ft.Polygon(general(ring.tolist()))))  # the general path
        forms = [
            ring,  # float64 array: read in place
            ring.tolist(),  # nested lists of floats
            tuple(map(tuple, ring.tolist())),  # nested tuples
            [list(map(float, r)) for r in ring.tolist()],
            np.asfortranarray(ring),  # another layout: read through the general path
            ring[::-1][::-1],  # a view with negative strides
            ft.Polygon(ring),
            [[np.float64(x), np.float64(y)] for x, y in ring.tolist()],  # numpy scalars
        ]
        if np.array_equal(ring, np.round(ring)):
            forms.append([[int(x), int(y)] for x, y in ring.tolist()])  # plain ints
            forms.append(ring.astype(np.int32))
        for form in forms:
            assert fields(ft.analyze(form)) == want
        a = ft.analyze(ring)
        assert VERDICT_CODES[int(batch.verdict[row])] == a.verdict
        assert REASONS[a.reason] == a.verdict
        assert batch.n_pairs[row] == a.n_pairs
        assert batch.cycle(row) == (() if a.cycle is None else a.cycle.edges)
        if a.cycle is not None:
            assert batch.rotation_per_lap[row] == a.cycle.rotation_per_lap
            assert batch.slack[row] == a.cycle.slack
        seen.add(a.verdict)
    assert seen == {"rotatable", "not_rotatable"}  # both kinds of answer were compared


def test_the_certificate_equals_the_search_bindings() -> None:
    compared = 0
    for ring in RINGS:
        for m in (3, 9):
            a = ft.analyze(ring.tolist(), m)
            c = ft.find_robust_cycle(ring, m)
            if c is None:
                assert a.cycle is None and a.verdict != "rotatable"
                continue
            compared += 1
            assert a.verdict == "rotatable" and a.reason == "cycle_found"
            assert a.cycle is not None and a.cycle.to_dict() == c.to_dict()
            assert a.cycle is a.cycle  # built once
            assert not a.cycle.apexes.flags.writeable
    assert compared >= 10


def test_analysis_fields_are_lazy_cached_and_immutable() -> None:
    a = ft.analyze([[0, 0], [6, 0], [2, 5]])
    assert repr(a) == "<Analysis rotatable (cycle_found), cycle=[0, 2, 1]>"
    assert repr(ft.analyze([[0, 0], [1, 0], [1, 1], [0, 1]])) == (
        "<Analysis not_rotatable (no_strict_pairs)>"
    )
    assert isinstance(a, ft.Analysis) and type(a).__module__ == "fingertrack.analysis"
    assert a.cost is a.cost and a.to_dict()["cost"] == a.cost
    assert a.to_dict()["cost"] is not a.cost
    assert a.polygon is a.polygon and isinstance(a.polygon, ft.Polygon)
    assert a._graph is None and a._step_graph is None
    assert a.graph is a.graph and a.step_graph is a.step_graph
    d = a.to_dict()
    assert d["max_length"] == 9 and d["cycle"]["edges"] == [0, 2, 1]
    assert list(d) == [
        "verdict",
        "reason",
        "reason_text",
        "cycle",
        "n_pairs",
        "n_nodes",
        "n_arcs",
        "max_length",
        "cost",
    ]
    for name in ("verdict", "reason", "cycle", "n_pairs", "cost", "polygon", "max_length"):
        with pytest.raises(AttributeError):
            setattr(a, name, None)
    with pytest.raises(AttributeError):
        a.anything = 1  # type: ignore[attr-defined]
    assert copy.copy(a) is a and copy.deepcopy(a) is a
    with pytest.raises(TypeError):
        ft.Analysis()


def test_the_callers_input_is_not_changed() -> None:
    ring = np.array([[0.0, 0.0], [0.0, 5.0], [6.0, 0.0]])  # clockwise: reversed inside
    before = ring.copy()
    rows = ring.tolist()
    P = ft.Polygon(ring)
    ft.analyze(ring)
    ft.analyze(rows)
    assert np.array_equal(ring, before) and ring.flags.writeable
    assert rows == before.tolist()
    assert P.input_reversed and P.vertices.tolist() == [[0, 0], [6, 0], [0, 5]]
    assert not P.vertices.flags.writeable and P.vertices is P.vertices
    assert not P.edge_lengths.flags.writeable and not P.input_indices.flags.writeable
    with pytest.raises(ValueError):
        P.vertices[0, 0] = 1.0


def test_polygons_are_shared_not_revalidated() -> None:
    P = ft.Polygon([[0, 0], [6, 0], [2, 5]])
    assert ft.Polygon(P) is P and ft.analyze(P).polygon is P
    assert copy.copy(P) is P and copy.deepcopy(P) is P
    core = ft._fingertrack.Polygon(np.array([[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]))
    Q = ft.Polygon(core)  # type: ignore[arg-type]
    assert type(Q) is ft.Polygon and Q == P
    a = ft.analyze(core)  # type: ignore[arg-type]
    assert type(a.polygon) is ft.Polygon and a.polygon == P

    class Sub(ft.Polygon):
        __slots__ = ()

    S = Sub(P)
    assert type(S) is Sub and S == P and type(ft.Polygon(S)) is ft.Polygon
    assert ft.analyze(S).polygon is S  # a Polygon of any class is used as it is


@settings(max_examples=300, deadline=None)
@given(
    st.lists(
        st.tuples(
            st.one_of(
                st.floats(allow_nan=True, allow_infinity=True),
                st.integers(-(2**70), 2**70),
                st.sampled_from([0, -0.0, 1e-320, 2**53 + 1, 10**400, True]),
            ),
            st.one_of(st.floats(-1e6, 1e6), st.integers(-100, 100)),
        ),
        min_size=0,
        max_size=7,
    ),
    st.booleans(),
)
def test_nested_lists_equal_the_numpy_conversion(rows: list[tuple[Any, Any]], tup: bool) -> None:
    data: Any = [tuple(r) if tup else list(r) for r in rows]
    got = outcome(ft.Polygon, data)
    want = outcome(ft.Polygon, general(data))
    if isinstance(want, ft.Polygon):
        assert isinstance(got, ft.Polygon)
        assert got.vertices.tolist() == want.vertices.tolist()
        assert got.input_reversed == want.input_reversed
        assert [got.input_index(i) for i in range(got.n)] == list(want.input_indices)
        assert fields(ft.analyze(data)) == fields(ft.analyze(want))
    else:
        assert got == want
        assert outcome(ft.analyze, data) == want


def test_int_coordinates_round_as_numpy_rounds_them() -> None:
    big = 2**53 + 1  # not a float64: rounded to nearest even
    for rows in ([[0, 0], [big, 0], [0, big]], [[0, 0], [2**60 + 3, 1], [5, 2**61 - 1]]):
        assert ft.Polygon(rows).vertices.tolist() == np.asarray(rows, dtype=float).tolist()


BAD_POLYGONS: list[tuple[Any, type[Exception], str]] = [
    (None, errors.InvalidInputTypeError, "vertices must be an (n, 2) array of numbers, got None"),
    ("POLYGON ((0 0, 1 0, 0 1, 0 0))", errors.InvalidInputTypeError, "got a str"),
    (b"abc", errors.InvalidInputTypeError, "got a bytes"),
    ([[0, 0], [1, "a"], [0, 1]], errors.InvalidInputTypeError, "could not convert string"),
    ([[0, 0], [1j, 0], [0, 1]], errors.InvalidInputTypeError, "real numbers"),
    ([[0, 0], [1], [0, 1]], errors.InvalidInputError, "ragged nested sequence"),
    ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], errors.InvalidInputError, "got shape (3, 3)"),
    ([1, 2, 3], errors.InvalidInputError, "got shape (3,)"),
    ([[]], errors.InvalidInputError, "got shape (1, 0)"),
    ([], errors.TooFewVerticesError, "at least 3 vertices, got 0"),
    ([[0, 0], [1, 0]], errors.TooFewVerticesError, "at least 3 vertices, got 2"),
    ((), errors.TooFewVerticesError, "at least 3 vertices, got 0"),
    ([[0, 0], [1, 0], [math.nan, 1]], errors.NonFiniteCoordinateError, "vertex 2"),
    ([[0, 0], [1, 0], [0, 1], [1, 0]], errors.DuplicateVertexError, "vertices 1 and 3 are equal"),
    ([[0, 0], [1, 0], [2, 0]], errors.ZeroAreaError, "zero area"),
    ([[0, 0], [1, 0], [2, 0], [1, 1]], errors.CollinearVerticesError, "0, 1, 2 are collinear"),
    ([[0, 0], [2, 2], [2, 0], [0, 2]], errors.SelfIntersectionError, "intersect"),
    (np.array([[True, False], [False, True], [True, True]]), errors.InvalidInputTypeError, "bool"),
    (np.array([["a", "b"]] * 3), errors.InvalidInputTypeError, "dtype <U1"),
    (np.zeros((3, 3)), errors.InvalidInputError, "got shape (3, 3)"),
    ({"x": 1}, errors.InvalidInputTypeError, "real numbers"),
    (
        type("G", (), {"__geo_interface__": {"type": "Point", "coordinates": [0, 0]}})(),
        errors.InvalidInputError,
        "expected a GeoJSON Polygon",
    ),
]


@pytest.mark.parametrize(("bad", "cls", "text"), BAD_POLYGONS)
def test_bad_polygons_raise_the_same_typed_errors(bad: Any, cls: type, text: str) -> None:
    with pytest.raises(cls) as info:
        ft.Polygon(bad)
    assert text in str(info.value)
    assert outcome(ft.analyze, bad) == (type(info.value).__name__, str(info.value))
    if isinstance(bad, (list, tuple)):  # the general conversion says the same
        assert outcome(ft.Polygon, general(bad)) == (type(info.value).__name__, str(info.value))


def test_geo_interface_and_bools_in_lists_take_the_general_path() -> None:
    geo = type(
        "G",
        (),
        {
            "__geo_interface__": {
                "type": "Polygon",
                "coordinates": [[[0, 0], [6, 0], [2, 5], [0, 0]]],
            }
        },
    )()
    assert ft.Polygon(geo).vertices.tolist() == [[0, 0], [6, 0], [2, 5]]
    assert ft.analyze(geo).cycle is not None
    # bools in a list are not coordinates (numpy.asarray would read them as 0/1): the fast
    # path leaves them to the general one, which rejects them, as it does a bool array
    with pytest.raises(ft.errors.InvalidInputTypeError, match="not booleans: vertex 0"):
        ft.Polygon([[True, False], [False, True], [True, True]])
    assert ft.Polygon([[0, 0], [1, 0], [1, 1], [0, 1]], merge_collinear=None).n == 4  # type: ignore[arg-type]
    P = ft.Polygon([[0, 0], [1, 0], [2, 0], [1, 1]], merge_collinear=np.bool_(True))  # type: ignore[arg-type]
    assert P.n == 3


SQUARE = [[0, 0], [1, 0], [1, 1], [0, 1]]
HEX = [[12, 0], [102, 0], [108, 15], [48, 90], [36, 90], [4, 10]]


@pytest.mark.parametrize(
    ("kw", "cls", "text"),
    [
        ({"max_length": True}, errors.InvalidInputTypeError, "max_length must be an int, got bool"),
        ({"max_length": 1.5}, errors.InvalidInputTypeError, "got float"),
        ({"max_length": "9"}, errors.InvalidInputTypeError, "got str"),
        ({"max_length": None}, errors.InvalidInputTypeError, "got NoneType"),
        ({"max_length": 0}, errors.InvalidInputError, r"[1, 64], got 0"),
        ({"max_length": 65}, errors.InvalidInputError, r"[1, 64], got 65"),
        ({"max_length": 2**70}, errors.InvalidInputError, "got 1180591620717411303424"),
        ({"max_length": -(2**70)}, errors.InvalidInputError, "got -1180591620717411303424"),
        ({"budget": -1}, errors.InvalidInputError, "non-negative number of expansions, got -1"),
        ({"budget": 1.0}, errors.InvalidInputTypeError, "budget must be an int, got float"),
        ({"budget": False}, errors.InvalidInputTypeError, "got bool"),
        ({"budget": np.int64(-3)}, errors.InvalidInputError, "got -3"),
    ],
)
def test_bad_options_raise_typed_errors_before_the_polygon(
    kw: dict[str, Any], cls: type, text: str
) -> None:
    with pytest.raises(cls) as info:
        ft.analyze(SQUARE, **kw)
    assert text in str(info.value)
    # the options are checked first: a bad polygon as well gives the option's error
    assert outcome(ft.analyze, None, **kw) == (type(info.value).__name__, str(info.value))
    # as the search functions check them (they use _check_search only)
    assert outcome(ft.find_robust_cycles, SQUARE, **kw) == outcome(ft.analyze, SQUARE, **kw)


def test_numpy_and_plain_int_options_agree() -> None:
    for m in (1, 2, 3, 9, 64):
        want = fields(ft.analyze(HEX, m))
        assert fields(ft.analyze(HEX, np.int64(m))) == want
        assert fields(ft.analyze(HEX, max_length=np.int32(m), budget=None)) == want
        assert ft.analyze(HEX, m).max_length == m
    for b in (0, 1, 5, 10**6):
        assert fields(ft.analyze(HEX, 9, b)) == fields(ft.analyze(HEX, 9, np.uint64(b)))
    assert fields(ft.analyze(HEX)) == fields(ft.analyze(HEX, 9, None))
    # the core's budget is a u64: 2**64 - 1 is the largest (unbounded in practice), beyond
    # is a typed error naming the value (not the binding's OverflowError)
    assert fields(ft.analyze(HEX, 9, 2**64 - 1)) == fields(ft.analyze(HEX, 9, np.uint64(2**64 - 1)))
    for b in (2**64, np.float64(2.0**64)):
        with pytest.raises(errors.InvalidInputError):
            ft.analyze(HEX, 9, b)
    with pytest.raises(
        errors.InvalidInputError, match=r"got 18446744073709551616 \(at most 2\*\*64 - 1"
    ):
        ft.analyze(HEX, 9, 2**64)


def test_polygon_signature_and_subclass_init_are_kept() -> None:
    import inspect

    sig = inspect.signature(ft.Polygon)
    assert list(sig.parameters) == ["vertices", "merge_collinear"]
    assert sig.parameters["merge_collinear"].default is False

    class Named(ft.Polygon):
        def __init__(self, vertices: Any, name: str = "") -> None:
            super().__init__(vertices)
            self.name = name

    N = Named([[0, 0], [6, 0], [2, 5]])
    N.name = "t"
    assert N == ft.Polygon([[0, 0], [6, 0], [2, 5]]) and isinstance(N, ft.Polygon)
    assert ft.analyze(N).polygon is N
