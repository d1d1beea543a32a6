"""benches/bench.py (the SPEC 12 benchmark script): it runs in --quick mode and writes a
well-formed report; its pure-Python all-pairs reference agrees with the core."""

from __future__ import annotations

import importlib.util
import re
import subprocess
import sys
from pathlib import Path
from types import ModuleType

import pytest

import fingertrack as ft

SCRIPT = Path(__file__).resolve().parent.parent / "benches" / "bench.py"

pytestmark = pytest.mark.skipif(not SCRIPT.exists(), reason="benches/bench.py not in this tree")

SECTIONS = [
    "## Machine",
    "## Summary",
    "## 1. analyze vs one read pass",
    "## 2. growth of analyze",
    "## 3. binary_search vs the fastest method",
    "## 4. all_pairs vs a pure-Python reference",
    "## 5. batch throughput",
    "## 6. per-call overhead",
]


def load_script() -> ModuleType:
    spec = importlib.util.spec_from_file_location("fingertrack_bench_script", SCRIPT)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses resolve their module by name
    spec.loader.exec_module(module)
    return module


def test_quick_run_writes_a_well_formed_report(tmp_path: Path) -> None:
    out = tmp_path / "RESULTS.md"
    run = subprocess.run(
        [sys.executable, str(SCRIPT), "--quick", "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr
    text = out.read_text(encoding="utf-8")
    positions = [text.find(s) for s in SECTIONS]
    assert all(p >= 0 for p in positions), [
        s for s, p in zip(SECTIONS, positions, strict=True) if p < 0
    ]
    assert positions == sorted(positions)
    for key in (
        "CPU",
        "cores",
        "load average (1, 5, 15 min) before",
        "load average (1, 5, 15 min) after",
        "date",
        "git commit",
    ):
        assert f"| {key}" in text
    summary = text[text.index("## Summary") : text.index("## 1.")]
    rows = [r for r in summary.splitlines() if r.startswith("| ") and not r.startswith("| figure")]
    assert len(rows) >= 12
    for r in rows:
        cells = [c.strip() for c in r.strip("|").split("|")]
        assert len(cells) == 5, r
        assert cells[3] in ("met", "not met", "not measured"), r
    # every figure the SPEC names is there, with a number
    for name in (
        "analyze / read pass",
        "growth exponent",
        "binary_search / fastest",
        "all_pairs speedup",
        "analyze_batch, one worker",
        "two workers",
        "above the raw binding",
    ):
        row = next(r for r in rows if name in r)
        assert re.search(r"\d", row.split("|")[2]), row
    # the reference agreed with the core in the run
    assert re.search(r"reference agrees with all_pairs.*\| yes \|", summary)
    # the printed table too
    assert "## Summary" in run.stdout and "load average before" in run.stdout


def test_reference_all_pairs_equals_the_core() -> None:
    bench = load_script()
    tv4 = [[12, 0], [102, 0], [108, 15], [48, 90], [36, 90], [4, 10]]
    polygons = [ft.Polygon(tv4), ft.Polygon([[0, 0], [6, 0], [2, 5]])]
    polygons += [ft.random_convex_polygon(n, seed=s) for n, s in [(8, 1), (30, 2), (120, 3)]]
    polygons += [ft.arc_over_long_edge(40), ft.pizza_slice(40)]
    for P in polygons:
        want = ft.pairing_table(P, method="all_pairs").pairs()
        assert bench.reference_all_pairs(P.vertices) == want, P.n
    # TV4's strict pairs, from the worked vector
    assert bench.reference_all_pairs(ft.Polygon(tv4).vertices) == [(0, 2), (0, 4), (2, 4)]


def test_measure_group_and_sizes() -> None:
    bench = load_script()
    tm = bench.measure_group(
        {"a": lambda: None, "b": lambda: sum(range(100))}, min_time=0.001, repeats=3
    )
    assert set(tm) == {"a", "b"}
    assert all(t.best <= t.median and 3 <= t.repeats <= 9 for t in tm.values())
    assert bench.sizes(1000, 10**7) == [10**3, 10**4, 10**5, 10**6, 10**7]
