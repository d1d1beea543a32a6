"""ft.plot: figures and animations (SPEC 9, issue 4).

The figures are checked against independent facts: the chords join the midpoints of the
strict pairs, the grip-centre arcs land on the next blocked grip centre, the grip circle
passes through the apex and the fixed contacts (Prop 2.1), the shadows are the core's, and
the written files are real images of the requested size and frame count.
"""

from __future__ import annotations

import math
import subprocess
import sys
import xml.etree.ElementTree as ET
from collections.abc import Iterator
from pathlib import Path

import matplotlib.animation
import numpy as np
import pytest
from PIL import Image

import fingertrack as ft
from fingertrack import plot

TV1 = [[0, 0], [6, 0], [2, 5]]
TV4 = [[12, 0], [102, 0], [108, 15], [48, 90], [36, 90], [4, 10]]
SQUARE = [[0, 0], [1, 0], [1, 1], [0, 1]]
SVG = "{http://www.w3.org/2000/svg}"


@pytest.fixture(autouse=True)
def _close_figures() -> Iterator[None]:
    yield
    import matplotlib.pyplot as plt

    plt.close("all")


def _lines(ax: object, label: str) -> list[np.ndarray]:
    out = []
    for line in ax.lines:  # type: ignore[attr-defined]
        if line.get_label() == label:
            out.append(np.column_stack(line.get_data()))
    return out


def test_import_does_not_load_matplotlib() -> None:
    code = (
        "import sys, fingertrack as ft, fingertrack.cli; "
        "assert ft.plot.draw and 'matplotlib' not in sys.modules, sorted(sys.modules)"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_files_keep_the_users_backend_and_skip_pyplot(tmp_path: Path) -> None:
    code = f"""
import sys, matplotlib
matplotlib.use("pdf")
import fingertrack as ft
T = ft.Polygon({TV1})
ft.plot.draw_file(T, {str(tmp_path / "a.png")!r}, size=(3, 3), dpi=30)
ft.plot.animate(T, ft.find_robust_cycle(T), {str(tmp_path / "a.gif")!r}, samples_per_step=2, dpi=20)
assert matplotlib.get_backend() == "pdf", matplotlib.get_backend()
assert "matplotlib.pyplot" not in sys.modules
"""
    subprocess.run([sys.executable, "-c", code], check=True)
    assert Image.open(tmp_path / "a.png").size == (90, 90)


def test_draw_labels_aspect_legend_colorbar() -> None:
    P = ft.Polygon(TV4)
    ax = plot.draw(P, shadows=[0, 2], extended_shadow=True)
    texts = {t.get_text() for t in ax.texts}
    assert {f"e{i}" for i in range(P.n)} <= texts
    assert {"f0", "f1", "f2", "$V_{0}$", "$F_{2}$"} <= texts
    assert ax.get_aspect() == 1.0
    assert ax.get_title() == "rotatable: robust 3-cycle on edges [0, 4, 2] (ccw)"
    fig = ax.get_figure()
    assert fig is not None
    legend = fig.legends[0]
    names = [t.get_text() for t in legend.get_texts()]
    for expected in (
        "shadow of e0",
        "shadow of e2",
        "normal exits (extended shadow polygon)",
        "strict pairs (edge midpoints)",
        "blocked grip centres $F_k$",
        "apexes $V_k$",
        "fixed fingers of step 0",
        "tracker of step 0",
        "grip circle of step 0 (Prop 2.1)",
    ):
        assert expected in names
    colorbars = [a for a in fig.axes if a is not ax]
    assert len(colorbars) == 1 and "ρ-interval" in colorbars[0].get_xlabel()
    # every part and point the figure needs is inside the view
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    c = ft.find_robust_cycle(P)
    assert c is not None
    for x, y in np.vstack([P.vertices, c.apexes]):
        assert x0 < x < x1 and y0 < y < y1


def test_pair_chords_join_midpoints_coloured_by_width() -> None:
    from matplotlib.collections import LineCollection

    P = ft.Polygon(TV4)
    ax = plot.draw(P)
    (lc,) = [c for c in ax.collections if isinstance(c, LineCollection)]
    v = P.vertices
    mid = {i: (v[i] + v[(i + 1) % P.n]) / 2 for i in range(P.n)}
    G = ft.pairing_graph(P)
    want = {}
    for i, j, d in G.edges(data=True):
        lo, hi = d["rho_interval"]
        want[frozenset((i, j))] = (hi - lo) / P.diameter
    got = {}
    for seg, w in zip(lc.get_segments(), lc.get_array(), strict=True):
        ends = [min(mid, key=lambda k, p=p: float(np.hypot(*(mid[k] - p)))) for p in seg]
        for k, p in zip(ends, seg, strict=True):
            np.testing.assert_allclose(p, mid[k])
        got[frozenset(ends)] = float(w)
    assert got.keys() == want.keys() == {frozenset(p) for p in [(0, 2), (0, 4), (2, 4)]}
    for key, w in want.items():
        assert got[key] == pytest.approx(w) and 0 < w < 1
    assert plot.pair_widths(P) == pytest.approx(
        {tuple(sorted(k)): w for k, w in want.items()}  # type: ignore[misc]
    )


@pytest.mark.parametrize("coords", [TV1, TV4])
def test_grip_centre_arcs_land_on_the_next_blocked_centre(coords: list[list[int]]) -> None:
    P = ft.Polygon(coords)
    c = ft.find_robust_cycle(P)
    assert c is not None
    ax = plot.draw(P, legend=False, colorbar=False)
    arcs = [
        np.column_stack(line.get_data())
        for line in ax.lines
        if line.get_color() == plot._CYCLE and line.get_linestyle() == "-"
    ]
    assert len(arcs) == len(c)
    m = len(c)
    for k, arc in enumerate(arcs):
        np.testing.assert_allclose(arc[0], c.grip_centres[k], atol=1e-9 * P.diameter)
        np.testing.assert_allclose(arc[-1], c.grip_centres[(k + 1) % m], atol=1e-9 * P.diameter)
        r = np.hypot(*(arc - c.apexes[k]).T)
        np.testing.assert_allclose(r, c.apex_distances[k], rtol=1e-12)


def test_grip_circle_passes_through_apex_and_fixed_contacts() -> None:
    from matplotlib.patches import Circle

    P = ft.Polygon(TV4)
    c = ft.find_robust_cycle(P)
    assert c is not None
    for step in range(len(c)):
        ax = plot.draw(P, step=step, legend=False, colorbar=False)
        (circle,) = [p for p in ax.patches if isinstance(p, Circle)]
        centre, r = np.array(circle.center), circle.radius
        s = c.schedule[step]
        for point in (c.apexes[step], s.fixed[0].point, s.fixed[1].point, c.grip_centres[step]):
            assert float(np.hypot(*(np.asarray(point) - centre))) == pytest.approx(r, rel=1e-9)
        fixed = _lines(ax, f"fixed fingers of step {step}")[0]
        np.testing.assert_allclose(fixed, [s.fixed[0].point, s.fixed[1].point])
        # the finger on E_k sits at the blocked grip centre F_k
        np.testing.assert_allclose(fixed[0], c.grip_centres[step], atol=1e-9 * P.diameter)


def test_shadows_and_exit_points_are_the_cores() -> None:
    from matplotlib.patches import Polygon as PolygonPatch

    P = ft.Polygon(TV4)
    ax = plot.draw(P, shadows="all", extended_shadow=True, pairs=False, cycle=False)
    patches = [p for p in ax.patches if isinstance(p, PolygonPatch)]
    shadows = ft.edge_shadows(P)
    assert len(patches) == 1 + P.n  # the part and one shadow per edge
    for patch, s in zip(patches[1:], shadows, strict=True):
        np.testing.assert_allclose(patch.get_xy()[: len(s.vertices)], s.vertices)
    (exits,) = _lines(ax, "normal exits (extended shadow polygon)")
    x = ft.extended_shadow_polygon(P)
    np.testing.assert_array_equal(exits, x.vertices[x.inserted])
    # each inserted exit lies on the boundary of the convex part (independent check)
    v = P.vertices
    for p in exits:
        dist = []
        for i in range(P.n):
            a, b = v[i], v[(i + 1) % P.n]
            t = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0, 1)
            dist.append(float(np.hypot(*(a + t * (b - a) - p))))
        assert min(dist) < 1e-9 * P.diameter
    assert ax.get_title().startswith("rotatable")  # the default title: the verdict
    ax = plot.draw(P, shadows=[1], pairs=False, cycle=False, title="")
    assert ax.get_title() == "" and len(ax.patches) == 2


def test_draw_on_given_axes_and_bad_arguments() -> None:
    import matplotlib.pyplot as plt

    _fig, (a, b) = plt.subplots(1, 2)
    assert plot.draw(TV1, ax=b, title="mine") is b
    assert b.get_title() == "mine" and not a.lines
    with pytest.raises(ft.InvalidInputError, match="shadow edge 7"):
        plot.draw(TV1, shadows=[7])
    with pytest.raises(ft.InvalidInputError, match="shadows must be"):
        plot.draw(TV1, shadows="some")
    with pytest.raises(ft.InvalidInputError, match="step must be in"):
        plot.draw(TV1, step=3)
    ax = plot.draw(SQUARE)
    assert ax.get_title() == "not_rotatable (no_strict_pairs)"
    assert not _lines(ax, "blocked grip centres $F_k$")


def test_draw_file_png_svg_sizes(tmp_path: Path) -> None:
    png = plot.draw_file(TV4, tmp_path / "f.png", size=(4, 3), dpi=50, shadows="cycle")
    with Image.open(png) as im:
        assert im.format == "PNG" and im.size == (200, 150)
        colours = im.convert("RGB").getcolors(maxcolors=1 << 16)
        assert colours is not None and len(colours) > 20  # a real picture, not a blank
    svg = plot.draw_file(TV4, tmp_path / "f.svg", size=(4, 3))
    root = ET.parse(svg).getroot()
    assert root.tag == f"{SVG}svg"
    assert (root.get("width"), root.get("height")) == ("288pt", "216pt")
    texts = {"".join(t.itertext()).strip() for t in root.iter(f"{SVG}text")}
    assert {f"e{i}" for i in range(6)} <= texts
    with pytest.raises(ft.InvalidInputError, match="use one of"):
        plot.draw_file(TV1, tmp_path / "f.jpg")


def test_draw_demo_panels_share_one_scale(tmp_path: Path) -> None:
    parts = {"TV1": TV1, "TV4": (ft.Polygon(TV4), ft.analyze(TV4)), "square": SQUARE}
    out = plot.draw_demo(parts, tmp_path / "d.png", panel=2.0, dpi=40)
    with Image.open(out) as im:
        # 2 columns x 2 rows of 2-inch panels, plus the legend column and the colour bar
        assert im.size == (round((2 * 2 + 2.6) * 40), round((2 * 2 + 0.9) * 40))
    with pytest.raises(ft.InvalidInputError):
        plot.draw_demo({}, tmp_path / "e.png")


def _expected_frames(m: int, laps: int, samples: int) -> int:
    return m * laps * (samples - 1) + 1


def test_animate_gif_frames_and_text(tmp_path: Path) -> None:
    P = ft.Polygon(TV1)
    c = ft.find_robust_cycle(P)
    assert c is not None
    out = tmp_path / "a.gif"
    anim = plot.animate(P, c, out, laps=2, samples_per_step=4, size=(4, 3.5), dpi=30, fps=10)
    with Image.open(out) as im:
        assert im.format == "GIF" and im.size == (120, 105)
        assert im.n_frames == _expected_frames(3, 2, 4) == 19
        assert im.info["duration"] == 100
    # the figure shows the last frame: two laps of a 3-cycle turn by 2 pi
    ax = anim._fig.axes[0]  # type: ignore[attr-defined]
    text = "\n".join(t.get_text() for t in ax.texts)
    assert "step 3/3, lap 2/2" in text and "+360.0°" in text
    T = ft.replay(P, c, laps=2, samples_per_step=4)
    (tracker,) = [
        ln for ln in ax.lines if ln.get_color() == plot._TRACKER and ln.get_marker() == "o"
    ]
    np.testing.assert_allclose(np.column_stack(tracker.get_data())[0], T.contacts[-1, 2])


def test_animate_frames_show_the_replayed_poses() -> None:
    from matplotlib.patches import Circle
    from matplotlib.patches import Polygon as PolygonPatch

    P = ft.Polygon(TV4)
    c = ft.find_robust_cycle(P)
    assert c is not None
    T = ft.replay(P, c, samples_per_step=5)
    anim = plot.animate(P, T)
    anim._draw_was_started = True  # type: ignore[attr-defined]  # frames drawn by hand below
    ax = anim._fig.axes[0]  # type: ignore[attr-defined]
    (part,) = [p for p in ax.patches if isinstance(p, PolygonPatch)]
    (circle,) = [p for p in ax.patches if isinstance(p, Circle)]
    frames = plot._frames(T)
    assert len(frames) == _expected_frames(3, 1, 5)
    for k in (0, 3, 7, len(frames) - 1):
        anim._func(k)  # type: ignore[attr-defined]
        i = frames[k]
        phi, t = T.phi[i], T.t[i]
        R = np.array([[math.cos(phi), -math.sin(phi)], [math.sin(phi), math.cos(phi)]])
        np.testing.assert_allclose(part.get_xy()[: P.n], P.vertices @ R.T + t, atol=1e-9)
        # Prop 2.1 in the world: the grip circle holds both fixed contacts and the grip centre
        centre, r = np.array(circle.center), circle.radius
        for p in (*T.contacts[i, :2], T.grip_centre[i]):
            assert float(np.hypot(*(p - centre))) == pytest.approx(r, rel=1e-7)


def test_animate_html_and_errors(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    P = ft.Polygon(TV1)
    c = ft.find_robust_cycle(P)
    html = tmp_path / "a.html"
    plot.animate(P, ft.analyze(P), html, samples_per_step=2, dpi=20)
    text = html.read_text()
    assert "<script" in text and text.count("data:image/png;base64") == _expected_frames(3, 1, 2)
    with pytest.raises(ft.InvalidInputError, match="no robust cycle"):
        plot.animate(SQUARE, ft.analyze(SQUARE), tmp_path / "b.gif")
    with pytest.raises(ft.InvalidInputError, match="use one of"):
        plot.animate(P, c, tmp_path / "b.avi")
    from matplotlib import animation

    monkeypatch.setattr(animation.writers, "is_available", lambda name: False)
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)  # no fallback binary either
    with pytest.raises(ft.InvalidInputError, match="needs ffmpeg"):
        plot.animate(P, c, tmp_path / "b.mp4")
    assert not (tmp_path / "b.mp4").exists()


def test_animate_mp4(tmp_path: Path) -> None:
    """An .mp4 through ffmpeg (the system's, or imageio-ffmpeg's from the test extra): an ISO
    media file (`ftyp` box) whose frame count, read back by ffmpeg itself, is the animation's;
    the user's rcParams are left as they were."""
    pytest.importorskip("imageio_ffmpeg")
    import subprocess

    P = ft.Polygon(TV1)
    out = tmp_path / "a.mp4"
    before = dict(matplotlib.rcParams)
    plot.animate(P, ft.find_robust_cycle(P), out, samples_per_step=2, dpi=30)
    assert dict(matplotlib.rcParams) == before
    head = out.read_bytes()[:12]
    assert head[4:8] == b"ftyp"
    exe = plot._ffmpeg_path()
    assert exe is not None
    probe = subprocess.run(
        [exe, "-i", str(out), "-map", "0:v:0", "-c", "copy", "-f", "null", "-"],
        capture_output=True,
        text=True,
        check=True,
    )
    frames = [line for line in probe.stderr.splitlines() if line.startswith("frame=")]
    n_frames = int(frames[-1].split("frame=")[1].split()[0])
    assert n_frames == _expected_frames(3, 1, 2)


@pytest.mark.parametrize("scale", [1e-300, 1e-12, 1e12, 1e300])
def test_draw_extreme_scales_without_warnings(tmp_path: Path, scale: float) -> None:
    import warnings

    P = ft.Polygon(np.array(TV1, dtype=float) * scale)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no overflow, underflow or NaN on the way
        ax = plot.draw(P)
    texts = {t.get_text(): t.get_position() for t in ax.texts}
    for i in range(3):
        x, y = texts[f"e{i}"]
        assert math.isfinite(x) and math.isfinite(y)
    x0, x1 = ax.get_xlim()
    assert x0 < 0 < 6 * scale < x1


def test_draw_non_convex_polygon() -> None:
    P = ft.Polygon([[0, 0], [10, 0], [10, 10], [5, 3], [0, 10]])
    assert not P.is_convex
    ax = plot.draw(P, shadows="all", extended_shadow=True)
    assert {f"e{i}" for i in range(5)} <= {t.get_text() for t in ax.texts}
    assert ax.get_title().startswith(ft.analyze(P).verdict)


@pytest.mark.parametrize("coords", [TV1, TV4])
def test_labels_do_not_overlap(coords: list[list[int]]) -> None:
    """Readable labels: the edge numbers and the names of the apexes and blocked grip centres
    have disjoint boxes in the rendered figure."""
    fig = plot._new_figure((8, 6), interactive=False)
    ax = fig.add_subplot()
    plot.draw(coords, ax=ax)
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig)
    canvas.draw()  # lays out and renders the text
    renderer = canvas.get_renderer()
    boxes = [
        (t.get_text(), t.get_window_extent(renderer))
        for t in ax.texts
        if t.get_text().startswith(("e", "$F", "$V"))
    ]
    assert len(boxes) == len(coords) + 2 * 3
    for k, (a, box_a) in enumerate(boxes):
        for b, box_b in boxes[k + 1 :]:
            assert not box_a.overlaps(box_b), (a, b)


def test_animate_a_protocol_plan(tmp_path: Path) -> None:
    T = ft.Polygon(TV1)
    plan = ft.protocols.robust_triangle(T)
    out = tmp_path / "plan.gif"
    anim = plot.animate(T, plan, out, samples_per_step=3, dpi=20)
    with Image.open(out) as im:
        assert im.n_frames == len(plan.steps) * (3 - 1) + 1
    text = "\n".join(t.get_text() for t in anim._fig.axes[0].texts)  # type: ignore[attr-defined]
    turned = math.degrees(sum(s.rotation for s in plan.steps))
    assert f"step {len(plan.steps)}/{len(plan.steps)}" in text and f"{turned:+7.1f}°" in text
