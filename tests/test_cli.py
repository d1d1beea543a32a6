"""The command line (SPEC 10): demo, analyze, exit codes, formats, no tracebacks."""

from __future__ import annotations

import csv
import io
import json
import math
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

import fingertrack as ft
from fingertrack.cli import BATCH_FIELDS, DEMO_PARTS, FIELDS, main

TRI = [[0, 0], [6, 0], [2, 5]]


def run(*args: str) -> tuple[int, str, str]:
    result = CliRunner().invoke(main, list(args))
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        raise result.exception
    return result.exit_code, result.stdout, result.stderr


def test_demo_without_options_writes_its_figures_to_demo_out(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The README's first line is `pip install . && fingertrack demo`: with no option the
    demo writes the table's JSON, the PNG and the GIF (into ./demo-out)."""
    from PIL import Image

    monkeypatch.chdir(tmp_path)
    code, out, _ = run("demo")
    assert code == 0
    assert "wrote" in out
    with Image.open(tmp_path / "demo-out" / "demo.png") as im:
        assert im.format == "PNG" and im.size[0] > 400
    with Image.open(tmp_path / "demo-out" / "demo.gif") as im:
        assert im.format == "GIF" and im.n_frames > 10
    assert json.loads((tmp_path / "demo-out" / "demo.json").read_text())["rows"]


def test_demo_prints_verdicts_and_certificates(tmp_path: Path) -> None:
    code, out, _ = run("demo", "--out", str(tmp_path / "o"))
    assert code == 0
    for name in DEMO_PARTS:
        assert name in out
    assert "robust 3-cycle on edges [0, 2, 1]" in out  # TV1 (SPEC 3, Thm 2.14)
    assert "robust 3-cycle on edges [0, 4, 2]" in out  # TV4
    assert "obtuse triangle: not_rotatable" in out
    doc = json.loads((tmp_path / "o" / "demo.json").read_text())
    assert [r["id"] for r in doc["rows"]] == list(DEMO_PARTS)
    assert doc["polygons"]["TV1 triangle"] == [[0, 0], [6, 0], [2, 5]]
    rows = {r["id"]: r for r in doc["rows"]}
    tv4 = rows["TV4 hexagon"]
    assert tv4["n"] == 6 and tv4["convex"] is True and tv4["error"] is None
    assert tv4["verdict"] == "rotatable" and tv4["cycle"] == [0, 4, 2]
    assert tv4["rotation_per_lap"] == pytest.approx(math.pi)
    assert rows["obtuse triangle"]["verdict"] == "not_rotatable"
    x = doc["analyses"]["TV4 hexagon"]["cycle"]["landing_distances"]
    assert [round(v / 20, 3) for v in x] == [3.509, 2.491, 2.894]
    for figure in ("demo.png", "demo.gif"):
        data = (tmp_path / "o" / figure).read_bytes()
        assert data[:4] in (b"\x89PNG", b"GIF8") and len(data) > 1000


def test_analyze_json_single_and_list(tmp_path: Path) -> None:
    one = tmp_path / "one.json"
    one.write_text(json.dumps(TRI))
    many = tmp_path / "many.json"
    many.write_text(json.dumps([TRI, [[0, 0], [1, 0], [1, 1], [0, 1]]]))
    code, out, _ = run("analyze", str(one), str(many), "--format", "jsonl")
    assert code == 0
    rows = [json.loads(line) for line in out.splitlines()]
    assert [r["id"] for r in rows] == [f"{one}:0", f"{many}:0", f"{many}:1"]
    assert [r["n"] for r in rows] == [3, 3, 4]
    assert rows[2]["convex"] is True and rows[2]["verdict"] == "not_rotatable"  # a square
    assert rows[0]["verdict"] == "rotatable" and rows[0]["cycle"] == [0, 2, 1]
    assert rows[0]["direction"] == "ccw" and rows[0]["slack"] > 0 and rows[0]["n_pairs"] == 3
    assert all(r["error"] is None and r["source"] and r["seconds"] >= 0 for r in rows)
    assert set(rows[0]) == set(FIELDS)


def test_analyze_bad_data_is_a_row_and_exit_1(tmp_path: Path) -> None:
    f = tmp_path / "bad.json"
    f.write_text(json.dumps([TRI, [[0, 0], [1, 1]], [[0, 0], [1, 1], [1, 0], [0, 1]], "x"]))
    code, out, err = run("analyze", str(f), "--format", "json")
    assert code == 1
    rows = json.loads(out)
    assert rows[0]["error"] is None
    # every error names its class, then where the polygon is (FILE#ring K), then why
    assert rows[1]["error"].startswith(f"TooFewVerticesError: {f}#ring 1: ")
    assert rows[2]["error"].startswith(
        f"SelfIntersectionError: {f}#ring 2: the boundary is not simple: edge 0 and edge 2"
    )
    assert rows[3]["error"].startswith(f"InvalidInputTypeError: {f}#ring 3: ")
    assert "3 of 4 polygon(s) failed" in err
    assert "Traceback" not in out + err


def test_analyze_unreadable_and_invalid_files(tmp_path: Path) -> None:
    broken = tmp_path / "broken.json"
    broken.write_text("[[0, 0], [1,")
    code, out, _ = run("analyze", str(broken), str(tmp_path / "missing.json"))
    assert code == 1
    assert "invalid JSON" in out and "cannot read" in out and "FileNotFoundError" in out
    code, out, _ = run("analyze", str(broken), "--format", "jsonl")
    assert json.loads(out)["error"].startswith(f"InvalidInputError: {broken}:1: invalid JSON")


def test_usage_errors_exit_2(tmp_path: Path) -> None:
    assert run("analyze")[0] == 2
    f = tmp_path / "t.json"
    f.write_text(json.dumps(TRI))
    assert run("analyze", str(f), "--format", "xml")[0] == 2
    assert run("no-such-command")[0] == 2


def test_table_and_csv(tmp_path: Path) -> None:
    f = tmp_path / "t.json"
    f.write_text(json.dumps([TRI, [[0, 0], [1, 0]]]))
    code, out, _ = run("analyze", str(f))
    assert code == 1
    lines = out.splitlines()
    assert lines[0].split()[:4] == ["id", "n", "convex", "verdict"]
    assert "TooFewVerticesError" in lines[-1]
    code, out, _ = run("analyze", str(f), "--format", "csv")
    rows = list(csv.DictReader(io.StringIO(out)))
    assert rows[0]["n"] == "3" and rows[0]["error"] == "" and rows[0]["cycle"] == "0 2 1"
    assert rows[1]["n"] == "" and rows[1]["error"].startswith("TooFewVerticesError")


def test_other_input_formats(tmp_path: Path) -> None:
    wkt = tmp_path / "p.wkt"
    wkt.write_text("POLYGON ((0 0, 6 0, 2 5, 0 0))\n\n# comment\nPOLYGON ((0 0, 1 0))\n")
    geo = tmp_path / "p.geojson"
    P = ft.Polygon(TRI)
    geo.write_text(
        json.dumps(
            {
                "type": "FeatureCollection",
                "features": [
                    {"type": "Feature", "id": "a", "properties": {}, "geometry": P.to_geojson()},
                    {"type": "Feature", "properties": {"name": "b"}, "geometry": P.to_geojson()},
                    {"type": "Feature", "properties": {}, "geometry": {"type": "Point"}},
                ],
            }
        )
    )
    table = tmp_path / "p.csv"
    table.write_text("id,x,y\nq,0,0\nq,6,0\nq,2,5\nr,0,0\nr,x,1\n")
    code, out, _ = run(
        "analyze", str(wkt), str(geo), str(table), "--format", "jsonl", "--id-field", "name"
    )
    assert code == 1
    rows = {r["id"]: r for r in map(json.loads, out.splitlines())}
    assert rows[f"{wkt}:0"]["n"] == 3
    assert rows[f"{wkt}:1"]["error"].startswith(f"TooFewVerticesError: {wkt}:4: ")
    assert rows["a"]["n"] == 3 and rows["b"]["n"] == 3
    assert rows[f"{geo}:2"]["error"].startswith(f"InvalidInputError: {geo}#feature 2: ")
    assert rows["q"]["n"] == 3 and rows["q"]["verdict"] == "rotatable"
    assert rows["r"]["error"] == f"InvalidInputError: {table}:6: x = 'x' is not a number"


def test_python_m_and_console_script(tmp_path: Path) -> None:
    f = tmp_path / "t.json"
    f.write_text(json.dumps([[0, 0], [1, 0]]))
    proc = subprocess.run(
        [sys.executable, "-m", "fingertrack", "analyze", str(f)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 1
    assert "TooFewVerticesError" in proc.stdout
    assert "Traceback" not in proc.stderr
    proc = subprocess.run(
        [sys.executable, "-m", "fingertrack", "--version"],
        capture_output=True,
        text=True,
        check=True,
    )
    assert ft.__version__ in proc.stdout


def test_max_length_option(tmp_path: Path) -> None:
    f = tmp_path / "t.json"
    f.write_text(json.dumps([[12, 0], [102, 0], [108, 15], [48, 90], [36, 90], [4, 10]]))
    code, out, _ = run("analyze", str(f), "--format", "jsonl", "--max-length", "2")
    row = json.loads(out)
    assert code == 0 and row["verdict"] == "unknown" and row["reason"] == "search_bound"


@pytest.mark.parametrize("fmt", ["table", "json", "jsonl", "csv"])
def test_every_format_parses_nan_free(tmp_path: Path, fmt: str) -> None:
    f = tmp_path / "t.json"
    f.write_text(json.dumps([TRI]))
    code, out, _ = run("analyze", str(f), "--format", fmt)
    assert code == 0 and out.strip()
    if fmt == "json":
        json.loads(out)


@pytest.mark.parametrize("suffix", [".jsonl", ".csv"])
def test_batch_streams_rows_and_never_stops(tmp_path: Path, suffix: str) -> None:
    f = tmp_path / "many.json"
    rings = [TRI, [[0, 0], [1, 1]], [[0, 0, 1], [1, 0, 1], [0, 1, 1]], [[0, 0], [1, 0], [1, 1]]]
    f.write_text(json.dumps(rings))
    broken = tmp_path / "broken.json"
    broken.write_text("{")
    out = tmp_path / f"out{suffix}"
    code, _, err = run("batch", str(f), str(broken), "-o", str(out), "--workers", "2")
    assert code == 1
    assert "2 of 5 polygon(s) analysed" in err
    if suffix == ".jsonl":
        rows = [json.loads(line) for line in out.read_text().splitlines()]
    else:
        rows = list(csv.DictReader(io.StringIO(out.read_text())))
    assert len(rows) == 5 and [r["id"] for r in rows][:4] == [f"{f}:{k}" for k in range(4)]
    first = rows[0]
    assert set(first) == set(BATCH_FIELDS)
    if suffix == ".jsonl":
        assert first["verdict"] == "rotatable" and first["cycle"] == [0, 2, 1]
        assert first["n"] == 3 and first["convex"] is True and first["error"] is None
        assert rows[1]["error"].startswith(f"TooFewVerticesError: {f}#ring 1: ")
        assert rows[2]["error"].startswith(
            f"InvalidInputError: {f}#ring 2: vertices must have shape (n, 2)"
        )
        assert rows[3]["verdict"] == "not_rotatable"  # a right triangle
        assert rows[4]["error"].startswith(f"InvalidInputError: {broken}:1: invalid JSON")
    else:
        assert first["verdict"] == "rotatable" and first["cycle"] == "0 2 1"
        assert rows[1]["verdict"] == "" and rows[1]["error"].startswith("TooFewVerticesError")
    # the batch agrees with analyze, row by row
    code, out_a, _ = run("analyze", str(f), "--format", "jsonl")
    analysed = [json.loads(line) for line in out_a.splitlines()]
    if suffix == ".jsonl":
        for a, b in zip(analysed, rows[:4], strict=True):
            for key in ("n", "convex", "verdict", "cycle", "rotation_per_lap", "n_pairs"):
                assert a[key] == b[key], key


def test_batch_output_suffix_is_a_usage_error(tmp_path: Path) -> None:
    f = tmp_path / "t.json"
    f.write_text(json.dumps(TRI))
    assert run("batch", str(f), "-o", str(tmp_path / "out.txt"))[0] == 2
    assert run("batch", str(f))[0] == 2


# ---------------------------------------------------------------------------- docs
ROOT = Path(__file__).resolve().parents[1]


def test_readme_python_snippets_run(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The README's tour runs as written (REPL transcripts with >>> show errors: skipped)."""
    pytest.importorskip("shapely")
    import re

    text = (ROOT / "README.md").read_text(encoding="utf-8")
    blocks = [b for b in re.findall(r"```python\n(.*?)```", text, re.S) if ">>>" not in b]
    assert len(blocks) >= 5
    monkeypatch.chdir(tmp_path)
    namespace: dict[str, object] = {}
    for k, block in enumerate(blocks):
        exec(compile(block, f"README.md python block {k}", "exec"), namespace)


def test_readme_quick_start_is_two_lines() -> None:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text.split("## Quick start", 1)[1]
    block = section.split("```bash\n", 1)[1].split("```", 1)[0]
    lines = block.splitlines()
    assert len(lines) == 2 and lines[0] == "pip install . && fingertrack demo"


def test_docs_cli_covers_every_command_option_field_and_status() -> None:
    import click

    from fingertrack.cli import EXIT_ABORTED, EXIT_FAILED, EXIT_INTERRUPTED, EXIT_OK, EXIT_USAGE

    text = (ROOT / "docs" / "cli.md").read_text(encoding="utf-8")
    sections = {s.split("\n", 1)[0].strip(): s for s in text.split("\n## ")[1:]}
    for name, command in main.commands.items():
        assert name in sections, f"docs/cli.md has no section '## {name}'"
        for param in command.params:
            if isinstance(param, click.Option) and param.name != "help":
                for flag in param.opts + param.secondary_opts:
                    assert f"`{flag}" in sections[name] or f" {flag}" in sections[name], (
                        f"docs/cli.md, ## {name}: option {flag} is not documented"
                    )
    for field in set(FIELDS) | set(BATCH_FIELDS):
        assert f"`{field}`" in text, field
    for status in (EXIT_OK, EXIT_FAILED, EXIT_USAGE, EXIT_ABORTED, EXIT_INTERRUPTED):
        assert f"| {status} |" in sections["Exit statuses"], status
    for cls in ("TooFewVerticesError", "SelfIntersectionError", "InternalError"):
        code = getattr(ft.errors, cls).code
        assert f"| {code} | `{cls}`" in sections["Errors"], cls


@pytest.mark.parametrize(
    ("text", "ids"),
    [
        ("\n" + json.dumps([TRI, TRI]), ["<stdin>:0", "<stdin>:1"]),
        ("id,x,y\na,0,0\na,6,0\na,2,5\n", ["a"]),
        ("POLYGON ((0 0, 6 0, 2 5, 0 0))\nPOLYGON ((0 0, 1 x))\n", ["<stdin>:0", "<stdin>:1"]),
        ("[[0, 0], [1,", ["<stdin>"]),
        (json.dumps(TRI) + "\n" + json.dumps(TRI) + "\n", ["<stdin>:0", "<stdin>:1"]),
        ("", []),
    ],
)
def test_standard_input(text: str, ids: list[str], tmp_path: Path) -> None:
    """``-`` reads the standard input, its format sniffed: ``random | analyze -`` works."""
    result = CliRunner().invoke(main, ["analyze", "-", "--format", "jsonl"], input=text)
    rows = [json.loads(line) for line in result.stdout.splitlines()]
    assert [r["id"] for r in rows] == ids and all(r["source"] == "<stdin>" for r in rows)
    assert result.exit_code == (1 if any(r["error"] for r in rows) else 0)
    if ids and ids[0] != "<stdin>":
        assert rows[0]["verdict"] == "rotatable"
    out = tmp_path / "o.jsonl"
    result = CliRunner().invoke(main, ["batch", "-", "-o", str(out)], input=text)
    assert [r["id"] for r in map(json.loads, out.read_text().splitlines())] == ids
    piped = CliRunner().invoke(main, ["random", "--n", "9", "--seed", "3"]).stdout
    result = CliRunner().invoke(main, ["analyze", "-", "--format", "json"], input=piped)
    row = json.loads(result.stdout)[0]
    assert row["n"] == 9 and row["verdict"] == ft.analyze(json.loads(piped)).verdict
