"""``fingertrack demo``: the main job on built-in example parts."""

from __future__ import annotations

import json
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import click

from fingertrack.analysis import Analysis
from fingertrack.cli._common import TABLE_COLUMNS, _jsonable, analyse_polygon, render_table
from fingertrack.geometry import Polygon, random_convex_polygon

__all__ = ["DEMO_PARTS", "demo"]

#: The built-in parts of ``fingertrack demo``: name -> coordinates (or a factory).
DEMO_PARTS: dict[str, Callable[[], Any]] = {
    # TV1 of shared/vectors: the acute triangle A(0,0), B(6,0), C(2,5)
    "TV1 triangle": lambda: [[0, 0], [6, 0], [2, 5]],
    # TV4 scaled by 20 to integers: a corner-cut triangle (exact parallels)
    "TV4 hexagon": lambda: [[12, 0], [102, 0], [108, 15], [48, 90], [36, 90], [4, 10]],
    # angle at (0, 0) about 124 degrees: no robust cycle (SPEC 3, Thm 2.14)
    "obtuse triangle": lambda: [[0, 0], [10, 0], [-2, 3]],
    "random convex (n=10, seed=2024)": lambda: random_convex_polygon(10, seed=2024),
}


def _fmt_point(p: Sequence[float]) -> str:
    return f"({p[0]:.6g}, {p[1]:.6g})"


def _certificate_text(name: str, a: Analysis) -> str:
    """A few lines describing an analysis: the verdict's reason, or the cycle and its
    finger schedule."""
    if a.cycle is None:
        return f"{name}: {a.verdict} ({a.reason}): {a.reason_text}"
    c = a.cycle
    lines = [
        f"{name}: {a.verdict}: robust {len(c)}-cycle on edges {list(c.edges)}, object turns "
        f"{c.direction}, {c.rotation_per_lap:.6g} rad per lap, slack {c.slack:.3g}, "
        f"{c.fingers} fingers"
    ]
    for k, s in enumerate(c.schedule):
        f0, f1 = s.fixed
        lines.append(
            f"  step {k}: fixed f{f0.finger} on e{f0.edge} at {_fmt_point(f0.point)}"
            f" and f{f1.finger} on e{f1.edge} at {_fmt_point(f1.point)}, tracker"
            f" f{s.tracker.finger} on e{s.tracker.edge}; turn {c.step_angles[k]:.6g} rad about"
            f" {_fmt_point(c.apexes[k])}; release f{s.release}"
        )
    return "\n".join(lines)


@click.command()
@click.option(
    "--out",
    type=click.Path(file_okay=False, path_type=Path),
    default=Path("demo-out"),
    show_default=True,
    help="Directory for the results: demo.json, demo.png and demo.gif.",
)
@click.option("--max-length", default=9, show_default=True, help="Longest cycle searched.")
def demo(out: Path, max_length: int) -> None:
    """Analyse the built-in example parts; print verdicts and certificates."""
    rows = []
    parts: dict[str, tuple[Polygon, Analysis]] = {}
    for name, make in DEMO_PARTS.items():
        P = Polygon(make())
        row, a = analyse_polygon(name, "demo", P, max_length)
        rows.append(row)
        if a is not None:
            parts[name] = (P, a)
    click.echo("Can each part be rotated robustly forever by finger tracking?\n")
    click.echo(render_table(rows, [c for c in TABLE_COLUMNS if c != "error"]))
    click.echo("\nCertificates and proofs (edges in canonical CCW order):")
    for name, (_, a) in parts.items():
        click.echo(_certificate_text(name, a))
    out.mkdir(parents=True, exist_ok=True)
    doc = {
        "rows": [{k: _jsonable(v) for k, v in r.items()} for r in rows],
        "polygons": {name: P.vertices.tolist() for name, (P, _) in parts.items()},
        "analyses": {name: a.to_dict() for name, (_, a) in parts.items()},
    }
    (out / "demo.json").write_text(json.dumps(doc, indent=2) + "\n", encoding="utf-8")
    from fingertrack import plot

    plot.draw_demo(parts, out / "demo.png", extended_shadow=True)
    first = next((k for k, (_, a) in parts.items() if a.cycle is not None), None)
    written = ["demo.json", "demo.png"]
    if first is not None:
        # one lap of the first rotatable part, with its step counter and angle
        P, a = parts[first]
        assert a.cycle is not None
        title = f"{first}: robust cycle {list(a.cycle.edges)}, one lap"
        plot.animate(P, a.cycle, out / "demo.gif", samples_per_step=16, title=title)
        written.append("demo.gif")
    click.echo(f"\nwrote {', '.join(str(out / w) for w in written)}")
    if any(r["error"] for r in rows):
        sys.exit(1)
