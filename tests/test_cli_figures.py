"""The figure commands (SPEC 10): draw, animate, random; sizes, frames, exit codes, errors."""

from __future__ import annotations

import json
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from PIL import Image

import fingertrack as ft
from fingertrack.cli import main

TV1 = [[0, 0], [6, 0], [2, 5]]
TV4 = [[12, 0], [102, 0], [108, 15], [48, 90], [36, 90], [4, 10]]
SQUARE = [[0, 0], [1, 0], [1, 1], [0, 1]]


def run(*args: str) -> tuple[int, str, str]:
    result = CliRunner().invoke(main, list(args))
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        raise result.exception
    assert "Traceback" not in result.stdout + result.stderr
    return result.exit_code, result.stdout, result.stderr


@pytest.fixture
def parts(tmp_path: Path) -> Path:
    f = tmp_path / "parts.json"
    f.write_text(json.dumps([TV1, TV4, SQUARE, [[0, 0], [1, 1]]]))
    return f


def test_draw_png_and_svg(tmp_path: Path, parts: Path) -> None:
    png = tmp_path / "f.png"
    code, out, err = run("draw", str(parts), "--index", "1", "-o", str(png), "--dpi", "40")
    assert code == 0 and f"wrote {png}" in out and err == ""
    with Image.open(png) as im:
        assert im.format == "PNG" and im.size == (8 * 40, 6 * 40)
    svg = tmp_path / "f.svg"
    code, _, _ = run(
        "draw", str(parts), "--index", "1", "-o", str(svg), "--size", "5", "4",
        "--shadows", "0,4", "--step", "2",
    )  # fmt: skip
    assert code == 0
    root = ET.parse(svg).getroot()
    assert root.tag == "{http://www.w3.org/2000/svg}svg"
    assert (root.get("width"), root.get("height")) == ("360pt", "288pt")
    texts = {"".join(t.itertext()).strip() for t in root.iter("{http://www.w3.org/2000/svg}text")}
    assert {f"e{i}" for i in range(6)} <= texts
    assert {"shadow of e0", "shadow of e4", "grip circle of step 2 (Prop 2.1)"} <= texts
    assert f"{parts}:1: rotatable, robust 3-cycle [0, 4, 2] (ccw)" in texts


def test_draw_chooses_the_first_with_a_note_and_by_id(tmp_path: Path, parts: Path) -> None:
    code, _, err = run("draw", str(parts), "-o", str(tmp_path / "a.png"), "--dpi", "20")
    assert code == 0 and "holds 4 polygons; using the first" in err
    geo = tmp_path / "p.geojson"
    P = ft.Polygon(TV4)
    features = [
        {"type": "Feature", "id": name, "properties": {}, "geometry": P.to_geojson()}
        for name in ("a", "b")
    ]
    geo.write_text(json.dumps({"type": "FeatureCollection", "features": features}))
    out = tmp_path / "b.svg"
    code, _, _ = run("draw", str(geo), "--id", "b", "-o", str(out), "--title", "part b")
    assert code == 0 and "part b" in out.read_text()


def test_draw_errors(tmp_path: Path, parts: Path) -> None:
    out = str(tmp_path / "x.png")
    code, _, err = run("draw", str(parts), "--index", "3", "-o", out)
    assert code == 1 and "error: " in err and "TooFewVerticesError" in err
    code, _, err = run("draw", str(parts), "--index", "9", "-o", out)
    assert code == 2 and "holds 4 polygon(s)" in err
    code, _, err = run("draw", str(parts), "--id", "zz", "-o", out)
    assert code == 2 and "no polygon with id 'zz'" in err
    code, _, err = run("draw", str(parts), "--id", "zz", "--index", "0", "-o", out)
    assert code == 2 and "not both" in err
    code, _, err = run("draw", str(parts), "-o", str(tmp_path / "x.jpg"))
    assert code == 2 and "unsupported suffix" in err
    code, _, err = run("draw", str(parts), "-o", out, "--shadows", "one")
    assert code == 2 and "--shadows" in err
    code, _, err = run("draw", str(parts), "--index", "0", "-o", out, "--shadows", "5")
    assert code == 1 and "shadow edge 5 is out of range" in err
    code, _, err = run("draw", str(parts), "--index", "0", "-o", out, "--step", "3")
    assert code == 1 and "step must be in [0, 3)" in err
    for bad in (["--size", "0", "3"], ["--max-length", "0"], ["--dpi", "5"]):
        code, _, err = run("draw", str(parts), "-o", out, *bad)
        assert code == 2 and bad[0] in err
    code, _, err = run("draw", str(tmp_path / "missing.json"), "-o", out)
    assert code == 1 and "cannot read" in err
    broken = tmp_path / "broken.json"
    broken.write_text("[[0, 0], [1,")
    code, _, err = run("draw", str(broken), "-o", out)
    assert code == 1 and "invalid JSON" in err
    assert not Path(out).exists()


def test_animate_gif_frames(tmp_path: Path, parts: Path) -> None:
    gif = tmp_path / "a.gif"
    code, out, _ = run(
        "animate", str(parts), "--index", "0", "-o", str(gif), "--samples-per-step", "3",
        "--laps", "2", "--dpi", "20", "--fps", "5",
    )  # fmt: skip
    assert code == 0 and f"wrote {gif}" in out
    with Image.open(gif) as im:
        assert im.format == "GIF" and im.size == (100, 100)  # 5 in at 20 dpi
        assert im.n_frames == 3 * 2 * (3 - 1) + 1  # steps x (samples - 1) + 1
        assert im.info["duration"] == 200


def test_animate_html_and_errors(
    tmp_path: Path, parts: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    html = tmp_path / "a.html"
    code, _, _ = run("animate", str(parts), "-o", str(html), "--samples-per-step", "2")
    assert code == 0
    assert html.read_text().count("data:image/png;base64") == 3 * (2 - 1) + 1
    code, _, err = run("animate", str(parts), "--index", "2", "-o", str(tmp_path / "s.gif"))
    assert code == 1 and "no robust cycle to animate: not_rotatable (no_strict_pairs)" in err
    assert not (tmp_path / "s.gif").exists()
    code, _, err = run("animate", str(parts), "-o", str(tmp_path / "s.png"))
    assert code == 2 and ".gif, .html, .mp4" in err
    from matplotlib import animation

    monkeypatch.setattr(animation.writers, "is_available", lambda name: False)
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)  # no fallback binary either
    code, _, err = run("animate", str(parts), "-o", str(tmp_path / "s.mp4"))
    assert code == 1 and "needs ffmpeg" in err


def test_random_writes_the_library_polygon(tmp_path: Path) -> None:
    out = tmp_path / "part.json"
    code, _, err = run("random", "--n", "12", "--seed", "7", "-o", str(out))
    assert code == 0 and "n = 12" in err
    rows = json.loads(out.read_text())
    assert len(rows) == 12 and all(isinstance(x, int) for p in rows for x in p)
    P = ft.Polygon(rows)
    assert P == ft.random_convex_polygon(12, seed=7) and P.is_convex
    # the same seed, the same polygon; another seed, another polygon
    code, again, _ = run("random", "--n", "12", "--seed", "7")
    assert code == 0 and json.loads(again) == rows
    assert json.loads(run("random", "--n", "12", "--seed", "8")[1]) != rows
    # an independent convexity check: every turn is a strict left turn
    v = np.array(rows, dtype=np.int64)
    d = np.roll(v, -1, axis=0) - v
    cross = d[:, 0] * np.roll(d, -1, axis=0)[:, 1] - d[:, 1] * np.roll(d, -1, axis=0)[:, 0]
    assert (cross > 0).all()


@pytest.mark.parametrize(
    ("family", "make"), [("arc", ft.arc_over_long_edge), ("pizza", ft.pizza_slice)]
)
def test_random_families(family: str, make: object) -> None:
    code, out, _ = run("random", "--n", "9", "--family", family)
    assert code == 0
    assert ft.Polygon(json.loads(out)) == make(9)  # type: ignore[operator]


def test_random_usage_errors() -> None:
    code, _, err = run("random", "--n", "2")
    assert code == 2 and "at least 3 vertices" in err
    assert run("random")[0] == 2
    assert run("random", "--n", "5", "--family", "star")[0] == 2
